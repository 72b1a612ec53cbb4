//! The gallery: every panel parses and renders in both modes, figures are
//! composed exactly, and the highlight figure shows what it claims.

use std::fs;

use fixel::{RgbaZ, Target, Z_FAR};
use fixel_examples::gallery::{
    compose, panel, peak_red, render_figure, render_panel, scenes_dir, GalleryError, FIGURES, GAP,
    GAP_COLOR, HIGHLIGHT,
};
use fixel_examples::render::{render_world, Mode, Rendered};
use fixel_examples::scene::World;

#[test]
fn every_gallery_scene_parses_and_renders_in_both_modes() {
    let mut names: Vec<String> = fs::read_dir(scenes_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(!names.is_empty());
    for name in &names {
        let world = panel(name).unwrap_or_else(|e| panic!("{e}"));
        for mode in [Mode::Exact, Mode::Fast] {
            let frame = render_world(&world, mode).unwrap_or_else(|e| panic!("{name}: {e}"));
            // Something is drawn: the mesh is in view.
            let covered = frame.pixels().iter().filter(|p| p.z < Z_FAR).count();
            assert!(covered > 1000, "{name} ({mode}): {covered} pixels");
            assert!(frame.width() <= 320 && frame.height() <= 240);
        }
    }
    // Every panel of every figure is one of the files, and every file is in
    // a figure.
    let mut used: Vec<String> = FIGURES
        .iter()
        .flat_map(|f| f.rows.iter().flat_map(|r| r.iter()))
        .map(|n| n.to_string())
        .collect();
    used.sort();
    assert_eq!(used, names);
}

#[test]
fn figures_are_their_panels_side_by_side() {
    for figure in FIGURES {
        let composed = render_figure(figure, Mode::Exact).unwrap();
        let mut top = 0;
        for row in figure.rows {
            let mut left = 0;
            let mut height = 0;
            for name in *row {
                let frame = render_panel(name, Mode::Exact).unwrap();
                for y in 0..frame.height() {
                    let got =
                        &composed.row(top + y)[usize::from(left)..][..usize::from(frame.width())];
                    assert!(got == frame.row(y), "{} {name} row {y}", figure.name);
                }
                // The gap to the right is the gap color.
                if left + frame.width() < composed.width() {
                    let gap = composed.pixel(left + frame.width(), top).unwrap();
                    assert_eq!((gap.color, gap.z), (GAP_COLOR, Z_FAR));
                }
                left += frame.width() + GAP;
                height = frame.height();
            }
            top += height + GAP;
        }
        assert_eq!(top - GAP, composed.height(), "{}", figure.name);
    }
}

#[test]
fn compose_refuses_rows_of_different_heights_and_empty_figures() {
    let frame = |w, h| {
        Rendered::from_pixels(
            w,
            h,
            vec![RgbaZ::cleared(GAP_COLOR); usize::from(w) * usize::from(h)],
        )
        .unwrap()
    };
    assert!(matches!(
        compose(&[vec![frame(4, 3), frame(4, 2)]]),
        Err(GalleryError::Layout(_))
    ));
    assert!(matches!(compose(&[]), Err(GalleryError::Layout(_))));
    assert!(matches!(compose(&[vec![]]), Err(GalleryError::Layout(_))));
    // A narrower row is padded.
    let c = compose(&[vec![frame(4, 3), frame(2, 3)], vec![frame(3, 1)]]).unwrap();
    assert_eq!((c.width(), c.height()), (4 + GAP + 2, 3 + GAP + 1));
    assert!(Rendered::from_pixels(2, 2, vec![RgbaZ::cleared(GAP_COLOR); 3]).is_none());
}

/// The peak of the specular term `255 ks cos(psi)^n` over the vertices of
/// a `stacks x slices` unit sphere at the origin, in f64, seen from
/// `(0, 0, 4)` under a light travelling along `(-1, -1, -1)`: with
/// `V_l = (1, 1, 1) / sqrt 3`, `V_e` the unit vector to the eye and `N` the
/// vertex's normal, `cos(psi) = 2 (N . V_l)(N . V_e) - V_l . V_e`, clamped
/// at 0, and no specular term where `N . V_l <= 0`. Gouraud interpolates
/// between vertices, so no pixel is brighter than this (give or take the
/// pipeline's rounding).
fn vertex_peak(stacks: u32, slices: u32, ks: f64, n: i32) -> f64 {
    let l = [1.0 / 3f64.sqrt(); 3];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let mut best = 0.0f64;
    for i in 1..stacks {
        let theta = std::f64::consts::PI * f64::from(i) / f64::from(stacks);
        for j in 0..slices {
            let phi = std::f64::consts::TAU * f64::from(j) / f64::from(slices);
            let normal = [
                theta.sin() * phi.sin(),
                theta.cos(),
                theta.sin() * phi.cos(),
            ];
            let to_eye = [-normal[0], -normal[1], 4.0 - normal[2]];
            let len = dot(to_eye, to_eye).sqrt();
            let v = to_eye.map(|c| c / len);
            if dot(normal, l) <= 0.0 || dot(normal, v) <= 0.0 {
                continue;
            }
            let cos_psi = (2.0 * dot(normal, l) * dot(normal, v) - dot(l, v)).max(0.0);
            best = best.max(255.0 * ks * cos_psi.powi(n));
        }
    }
    best
}

/// The highlight of exponent 256: Gouraud samples it at the vertices only,
/// so on the coarse sphere no vertex comes near it and it is lost; finer
/// spheres bring vertices closer to its peak; Phong lights every pixel and
/// finds it on the coarse sphere. The red channel is the specular term
/// alone (the material has no red in its ambient and diffuse colors),
/// `255 ks cos(psi)^n` with `ks = 0.9`: at most 229.5.
#[test]
fn gouraud_loses_the_highlight_that_subdivision_and_phong_restore() {
    let spheres = [(9, 13), (16, 32), (48, 96)];
    let reference: Vec<f64> = spheres
        .iter()
        .map(|&(stacks, slices)| vertex_peak(stacks, slices, 0.9, 256))
        .collect();
    println!("f64 peak at the vertices of {spheres:?}: {reference:.3?}");
    for mode in [Mode::Exact, Mode::Fast] {
        let peaks: Vec<u8> = HIGHLIGHT
            .iter()
            .map(|name| peak_red(&render_panel(name, mode).unwrap()))
            .collect();
        println!("{mode}: peak specular (red) of {HIGHLIGHT:?}: {peaks:?}");
        let [g208, g960, g9024, p208] = peaks[..] else {
            panic!("four panels");
        };
        // Coarse Gouraud < fine Gouraud <= Phong on the coarse mesh (+ one
        // 8-bit step of rounding).
        assert!(g208 <= g960 && g960 <= g9024, "{peaks:?}");
        assert!(g208 < g9024, "{peaks:?}");
        assert!(g9024 <= p208 + 1, "{peaks:?}");
        // Gouraud is never brighter than its brightest vertex, and a pixel
        // next to that vertex comes within a few steps of it.
        for (g, r) in [g208, g960, g9024].into_iter().zip(&reference) {
            assert!(f64::from(g) <= r + 1.0, "{g} vs {r}");
            assert!(f64::from(g) >= r - 6.0, "{g} vs {r}");
        }
        // Phong within 3 steps of 229.5, the peak of the term (reached where
        // the interpolated normal mirrors the light into the eye, inside the
        // visible sphere).
        assert!((227..=230).contains(&p208), "{peaks:?}");
    }
}

/// The facets of the middle row of the flat cylinder: runs of covered
/// pixels of one color, as `(first, last)` columns, at least 4 wide.
fn facets(flat: &Rendered, y: u16) -> Vec<(usize, usize)> {
    let row = flat.row(y);
    let mut runs = Vec::new();
    let mut start = None;
    for x in 0..row.len() {
        let covered = row[x].z < Z_FAR;
        let same = x > 0 && covered && row[x - 1].z < Z_FAR && row[x].color == row[x - 1].color;
        match (start, covered, same) {
            (None, true, _) => start = Some(x),
            (Some(s), true, false) => {
                runs.push((s, x - 1));
                start = Some(x);
            }
            (Some(s), false, _) => {
                runs.push((s, x - 1));
                start = None;
            }
            _ => {}
        }
    }
    runs.retain(|(a, b)| b - a >= 3);
    runs
}

/// The largest distance of the green channel from the line through its
/// values at the ends of `span`, and the line's slope.
fn bend(frame: &Rendered, y: u16, (a, b): (usize, usize)) -> (f64, f64) {
    let g = |x: usize| f64::from(frame.row(y)[x].color.g);
    let slope = (g(b) - g(a)) / (b - a) as f64;
    let worst = (a..=b)
        .map(|x| (g(x) - (g(a) + slope * (x - a) as f64)).abs())
        .fold(0.0, f64::max);
    (worst, slope)
}

/// A gallery panel seen through an orthographic camera of the same eye:
/// each facet of the cylinder then projects to a parallelogram, so the two
/// triangles of its quad share one linear interpolant. (In perspective the
/// quad is a trapezoid and the shared diagonal bends the interpolant too.)
fn orthographic(name: &str) -> Rendered {
    let path = scenes_dir().join(format!("{name}.json"));
    let mut json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap();
    let camera = json["camera"].as_object_mut().unwrap();
    camera.remove("perspective");
    camera.insert(
        "orthographic".into(),
        serde_json::json!({ "height": 3.2, "near": 1, "far": 12 }),
    );
    render_world(&World::from_json(&json.to_string()).unwrap(), Mode::Exact).unwrap()
}

/// Gouraud interpolates intensities linearly across each facet, so along a
/// row of the 10-slice cylinder its brightness is piecewise linear: straight
/// within each facet (the flat panel shows where they are), with a change
/// of slope at every edge, which the eye exaggerates into creases (Mach
/// bands). Phong's brightness bends within the facets.
#[test]
fn gouraud_on_the_cylinder_is_piecewise_linear_with_creases_at_the_edges() {
    let y = 90;
    let flat = orthographic("cylinder-10-flat");
    let gouraud = orthographic("cylinder-10-gouraud");
    let phong = orthographic("cylinder-10-phong");
    let spans = facets(&flat, y);
    // Of the 10 facets, those facing the camera widely enough.
    assert!(spans.len() >= 4, "{spans:?}");
    let g: Vec<(f64, f64)> = spans.iter().map(|&s| bend(&gouraud, y, s)).collect();
    let p: Vec<(f64, f64)> = spans.iter().map(|&s| bend(&phong, y, s)).collect();
    println!("facets on row {y}: {spans:?}");
    println!("Gouraud (bend, slope): {g:.2?}");
    println!("Phong   (bend, slope): {p:.2?}");
    for (span, (bend, _)) in spans.iter().zip(&g) {
        // Straight within a facet, up to the rounding of 8-bit channels.
        assert!(*bend <= 1.0, "Gouraud bends by {bend} in {span:?}");
    }
    // The slope changes at every edge between neighbouring facets.
    for (pair, w) in g.windows(2).zip(spans.windows(2)) {
        if w[0].1 + 1 == w[1].0 {
            assert!((pair[0].1 - pair[1].1).abs() > 0.1, "{pair:?} at {w:?}");
        }
    }
    // Phong bends by more than rounding in some facet.
    assert!(p.iter().any(|(bend, _)| *bend >= 2.0), "{p:?}");
}
