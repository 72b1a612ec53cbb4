//! 3D scenes rendered by the core's pipeline: the reference sphere covers
//! the area its camera projects it to, the three shading methods differ
//! where they should, and `fixel-render` writes what the library renders.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use fixel::{Target, Z_FAR};
use fixel_examples::mesh::{uv_sphere, F64Mesh};
use fixel_examples::png_out::{color_png, depth_png};
use fixel_examples::render::{render_world, Mode, Rendered};
use fixel_examples::scene::{ProjectionSpec, World};

fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

fn load(name: &str) -> World {
    let text = fs::read_to_string(scene_path(name)).expect("read a shipped scene");
    World::from_json(&text).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn rendered(name: &str, mode: Mode) -> Rendered {
    render_world(&load(name), mode).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The pixels the mesh covers (written Z), and those whose color is not
/// the background's.
fn covered(frame: &Rendered, background: [u8; 4]) -> (usize, usize) {
    let px = frame.pixels();
    (
        px.iter().filter(|p| p.z < Z_FAR).count(),
        px.iter()
            .filter(|p| p.color.to_array() != background)
            .count(),
    )
}

/// The reference camera, in f64: eye (0, 0, 4) looking at the origin, y up,
/// `gluPerspective(fov, 320 / 240, ...)`; screen coordinates of a world
/// point.
fn project(p: [f64; 3], focal: f64, w: f64, h: f64) -> [f64; 2] {
    let depth = 4.0 - p[2]; // distance in front of the eye, -z_view
    let x_ndc = focal * h / w * p[0] / depth;
    let y_ndc = focal * p[1] / depth;
    [(x_ndc + 1.0) / 2.0 * w, (1.0 - y_ndc) / 2.0 * h]
}

/// The area of the convex hull of `points` (Andrew's monotone chain).
fn hull_area(mut points: Vec<[f64; 2]>) -> f64 {
    points.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    let n = hull.len();
    (0..n)
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % n]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum::<f64>()
        .abs()
        / 2.0
}

#[test]
fn the_reference_sphere_covers_its_projected_silhouette() {
    let world = load("reference-gouraud.json");
    let ProjectionSpec::Perspective { fov_y_deg, .. } = world.camera.projection else {
        panic!("perspective")
    };
    assert_eq!(world.camera.eye, [0.0, 0.0, 4.0]);
    let focal = ProjectionSpec::focal(fov_y_deg);
    let (w, h) = (f64::from(world.width), f64::from(world.height));
    // The true sphere (radius 1, 4 from the eye) is seen under the half
    // angle asin(1/4); on screen it is a circle of radius
    // focal tan(asin(1/4)) h / 2 pixels.
    let radius_px = focal * (1.0 / 15f64.sqrt()) * h / 2.0;
    let circle = std::f64::consts::PI * radius_px * radius_px;
    // The mesh is inscribed: its silhouette is the convex hull of its
    // projected vertices, a little smaller than the circle.
    let mesh = uv_sphere([0.0; 3], 1.0, 16, 32);
    let hull = hull_area(
        mesh.positions
            .iter()
            .map(|&p| project(p, focal, w, h))
            .collect(),
    );
    println!("circle radius {radius_px:.3} px, area {circle:.1}; mesh hull {hull:.1}");
    assert!(hull < circle && hull > 0.985 * circle, "{hull} vs {circle}");
    for name in [
        "reference-flat.json",
        "reference-gouraud.json",
        "reference-phong.json",
    ] {
        for mode in [Mode::Exact, Mode::Fast] {
            let frame = rendered(name, mode);
            let (drawn, lit) = covered(&frame, world.background.to_array());
            println!("{name} {mode}: {drawn} pixels covered");
            // Ambient light keeps every covered pixel off the background.
            assert_eq!(drawn, lit, "{name} {mode}");
            // Sampling at pixel centers misses or adds a fraction of the
            // boundary pixels (perimeter 2 pi 74.8 = 470 px): within 0.5 %
            // (87 px) of the hull, 2 % of the true circle. Measured: 17432
            // against 17423.3 (hull) and 17578.1 (circle).
            let hull_error = (drawn as f64 - hull).abs() / hull;
            let circle_error = (drawn as f64 - circle).abs() / circle;
            assert!(hull_error < 0.005, "{name} {mode}: {drawn} vs hull {hull}");
            assert!(
                circle_error < 0.02,
                "{name} {mode}: {drawn} vs circle {circle}"
            );
        }
    }
}

/// The brightest pixel, by the sum of its channels.
fn peak(frame: &Rendered) -> u32 {
    frame
        .pixels()
        .iter()
        .filter(|p| p.z < Z_FAR)
        .map(|p| {
            let [r, g, b, _] = p.color.to_array();
            u32::from(r) + u32::from(g) + u32::from(b)
        })
        .max()
        .unwrap_or(0)
}

#[test]
fn flat_gouraud_and_phong_cover_the_same_samples_and_shade_them_differently() {
    for mode in [Mode::Exact, Mode::Fast] {
        let flat = rendered("reference-flat.json", mode);
        let gouraud = rendered("reference-gouraud.json", mode);
        let phong = rendered("reference-phong.json", mode);
        let differ = |a: &Rendered, b: &Rendered| {
            a.pixels()
                .iter()
                .zip(b.pixels())
                .filter(|(p, q)| p.color != q.color)
                .count()
        };
        // Same geometry, same depth everywhere.
        for other in [&gouraud, &phong] {
            assert!(flat
                .pixels()
                .iter()
                .zip(other.pixels())
                .all(|(p, q)| p.z == q.z));
        }
        let (fg, fp, gp) = (
            differ(&flat, &gouraud),
            differ(&flat, &phong),
            differ(&gouraud, &phong),
        );
        println!("{mode}: flat/gouraud differ in {fg}, flat/phong {fp}, gouraud/phong {gp} pixels");
        // Flat is constant per facet, the others vary across it: they
        // differ nearly everywhere. Gouraud and Phong differ at least
        // around the highlight, which Gouraud spreads over whole triangles.
        assert!(fg > 5_000 && fp > 5_000, "{fg} {fp}");
        assert!(gp > 500, "{gp}");
        let (pg, pp) = (peak(&gouraud), peak(&phong));
        println!(
            "{mode}: peak channel sum: gouraud {pg}, phong {pp}, flat {}",
            peak(&flat)
        );
        assert!(pp >= pg, "phong {pp} < gouraud {pg}");
    }
}

/// The Phong model of the contract (ARCHITECTURE.md) in f64 at the point of the reference sphere
/// (radius 1 at the origin) seen through `pixel`, or `None` off the
/// sphere: the highest value any pixel can show.
fn reference_phong_f64(pixel: [f64; 2], world: &World) -> Option<[f64; 3]> {
    let ProjectionSpec::Perspective { fov_y_deg, .. } = world.camera.projection else {
        return None;
    };
    let focal = ProjectionSpec::focal(fov_y_deg);
    let (w, h) = (f64::from(world.width), f64::from(world.height));
    let x_ndc = 2.0 * pixel[0] / w - 1.0;
    let y_ndc = 1.0 - 2.0 * pixel[1] / h;
    // The ray from the eye (0, 0, 4) through the pixel: direction
    // (x_ndc w / (focal h), y_ndc / focal, -1).
    let d = [x_ndc * w / (focal * h), y_ndc / focal, -1.0];
    let e = [0.0, 0.0, 4.0];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (a, b, c) = (dot(d, d), 2.0 * dot(d, e), dot(e, e) - 1.0);
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let t = (-b - disc.sqrt()) / (2.0 * a);
    let p = [e[0] + t * d[0], e[1] + t * d[1], e[2] + t * d[2]];
    // The normal is unit: on the unit sphere.
    Some(phong_model_f64(p, p, world))
}

/// The contract's Phong model in f64 for the reference scene (one
/// directional light travelling (-1, -1, -1), a local viewer at (0, 0, 4))
/// at world point `p` with unit normal `n`, on the 8-bit scale.
fn phong_model_f64(p: [f64; 3], n: [f64; 3], world: &World) -> [f64; 3] {
    let e = [0.0, 0.0, 4.0];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let unit = |v: [f64; 3]| {
        let l = dot(v, v).sqrt();
        v.map(|c| c / l)
    };
    let vl = unit([1.0, 1.0, 1.0]); // the light travels (-1, -1, -1)
    let ve = unit([e[0] - p[0], e[1] - p[1], e[2] - p[2]]);
    let m = world.meshes[0].material;
    let cos_a = dot(n, vl).max(0.0);
    let vr = [0, 1, 2].map(|k| 2.0 * dot(n, vl) * n[k] - vl[k]);
    let cos_p = if cos_a > 0.0 {
        dot(vr, ve).max(0.0)
    } else {
        0.0
    };
    [0, 1, 2].map(|k| {
        (world.ambient[k] * m.ka * m.ambient_color[k]
            + m.kd * m.diffuse_color[k] * cos_a
            + m.ks * m.specular_color[k] * cos_p.powi(m.n as i32))
        .clamp(0.0, 1.0)
            * 255.0
    })
}

/// The reference mesh (16 stacks, 32 slices) as the contract shades it
/// with Phong's method, in f64: at the sample `pixel`, the nearest
/// triangle covering it on screen (vertices projected and snapped to the
/// 1/16-pixel grid), its vertex normals and positions interpolated
/// linearly in screen space, the normal renormalized, the model evaluated
/// there. `None` where no triangle covers the sample.
fn mesh_phong_f64(
    pixel: [f64; 2],
    world: &World,
    mesh: &F64Mesh,
    screen: &[[f64; 2]],
) -> Option<[f64; 3]> {
    let edge = |a: [f64; 2], b: [f64; 2], p: [f64; 2]| {
        (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    };
    let mut best: Option<(f64, [f64; 3])> = None;
    for t in &mesh.indices {
        let [a, b, c] = t.map(|i| screen[i as usize]);
        let area = edge(a, b, c);
        if area == 0.0 {
            continue;
        }
        let w = [edge(b, c, pixel), edge(c, a, pixel), edge(a, b, pixel)].map(|e| e / area);
        if w.iter().any(|&x| x < 0.0) {
            continue;
        }
        let lerp =
            |v: [[f64; 3]; 3]| [0, 1, 2].map(|k| w[0] * v[0][k] + w[1] * v[1][k] + w[2] * v[2][k]);
        let p = lerp(t.map(|i| mesh.positions[i as usize]));
        // Nearest to the eye at (0, 0, 4), looking down -z.
        let depth = 4.0 - p[2];
        if best.is_some_and(|(d, _)| d <= depth) {
            continue;
        }
        let n = lerp(t.map(|i| mesh.normals[i as usize]));
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        best = Some((depth, phong_model_f64(p, n.map(|c| c / l), world)));
    }
    best.map(|(_, rgb)| rgb)
}

#[test]
fn the_phong_highlight_matches_the_model_at_its_peak() {
    let world = load("reference-phong.json");
    let frame = render_world(&world, Mode::Exact).unwrap();
    let ProjectionSpec::Perspective { fov_y_deg, .. } = world.camera.projection else {
        panic!("perspective")
    };
    let focal = ProjectionSpec::focal(fov_y_deg);
    let (w, h) = (f64::from(world.width), f64::from(world.height));
    let mesh = uv_sphere([0.0; 3], 1.0, 16, 32);
    // Snapped to the 1/16-pixel grid, round to nearest (ARCHITECTURE.md, "Screen space").
    let screen: Vec<[f64; 2]> = mesh
        .positions
        .iter()
        .map(|&p| project(p, focal, w, h).map(|c| (c * 16.0 + 0.5).floor() / 16.0))
        .collect();
    let mut best_f64: f64 = 0.0;
    let mut max_error: f64 = 0.0;
    let mut sum_error = 0.0;
    let mut count = 0usize;
    let mut mesh_max: f64 = 0.0;
    let mut mesh_count = 0usize;
    for y in 0..frame.height() {
        for x in 0..frame.width() {
            let p = frame.pixel(x, y).unwrap();
            let center = [f64::from(x) + 0.5, f64::from(y) + 0.5];
            let (Some(model), true) = (reference_phong_f64(center, &world), p.z < Z_FAR) else {
                continue;
            };
            let sum: f64 = model.iter().sum();
            best_f64 = best_f64.max(sum);
            // Compare inside the silhouette, away from its polygonal rim,
            // where the mesh's surface is within 0.2 % of the sphere's.
            let [r, g, b, _] = p.color.to_array();
            let err = [r, g, b]
                .iter()
                .zip(model)
                .map(|(&c, m)| (f64::from(c) - m).abs())
                .fold(0.0, f64::max);
            if let Some(on_mesh) = mesh_phong_f64(center, &world, &mesh, &screen) {
                let err = [r, g, b]
                    .iter()
                    .zip(on_mesh)
                    .map(|(&c, m)| (f64::from(c) - m).abs())
                    .fold(0.0, f64::max);
                mesh_max = mesh_max.max(err);
                mesh_count += 1;
            }
            let dx = center[0] - 160.0;
            let dy = center[1] - 120.0;
            if (dx * dx + dy * dy).sqrt() < 60.0 {
                max_error = max_error.max(err);
                sum_error += err;
                count += 1;
            }
        }
    }
    let peak = f64::from(peak(&frame));
    println!(
        "phong peak {peak} (f64 model on the true sphere {best_f64:.1}); inner disc: \
         max {max_error:.2}, mean {:.3} per channel over {count} pixels",
        sum_error / count as f64
    );
    // At its maximum the model is stationary, so the small deviation of
    // the interpolated, renormalized normal from the sphere's (the facets
    // span 11.25 degrees) moves the peak by a fraction of a step: within
    // the contract's 2 LSB per channel summed over R, G, B, less the
    // rounding (measured: 683 against 683.1).
    assert!((peak - best_f64).abs() <= 3.0, "{peak} vs {best_f64}");
    // Against the true sphere the frame is not bounded by the contract:
    // the mesh's normals, interpolated over facets of 11.25 degrees, lean
    // away from the sphere's at the same pixel by a fraction of a degree,
    // and the specular term (n = 32, k_s = 0.6) changes by several steps a
    // degree on the highlight's flanks (measured: max 6.14, mean 0.61 in
    // the disc). Against the same model on the mesh as the contract
    // shades it (screen-space interpolation of the normals and positions
    // of the snapped vertices, in f64) the contract's bound for Phong
    // shading holds, 2 LSB per channel (ARCHITECTURE.md, "Accuracy"), at every
    // covered pixel.
    println!("mesh model: max {mesh_max:.3} per channel over {mesh_count} pixels");
    assert!(count > 10_000, "only {count} pixels in the disc");
    assert!(mesh_count > 17_000, "only {mesh_count} pixels on the mesh");
    assert!(
        mesh_max <= PHONG_BOUND,
        "error {mesh_max} against the mesh's model, beyond {PHONG_BOUND} LSB"
    );
    // And within the accuracy the README quotes, measured against the
    // host's oracle on random scenes (`host-tests/tests/pipeline3d.rs`,
    // `MEASURED_MAX`): the final rounding and a hundredth (measured
    // 0.504 here, the f64 mesh's positions being a little off the core's
    // `I16F16` ones).
    assert!(
        mesh_max <= STATED_ACCURACY,
        "error {mesh_max} against the mesh's model, beyond {STATED_ACCURACY}"
    );
}

/// The colour accuracy against the f64 oracle that the README states.
const STATED_ACCURACY: f64 = 0.51;

/// The contract's bound for Phong shading, per channel, in 8-bit steps.
const PHONG_BOUND: f64 = 2.0;

#[test]
fn fixel_render_writes_what_the_library_renders() {
    let dir = std::env::temp_dir().join(format!("fixel-render3d-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    for name in [
        "design",
        "reference-flat",
        "reference-gouraud",
        "reference-phong",
    ] {
        for mode in [Mode::Exact, Mode::Fast] {
            let color = dir.join(format!("{name}-{mode}.png"));
            let depth = dir.join(format!("{name}-{mode}-depth.png"));
            let out = Command::new(env!("CARGO_BIN_EXE_fixel-render"))
                .arg(scene_path(&format!("{name}.json")))
                .arg("--color")
                .arg(&color)
                .arg("--depth")
                .arg(&depth)
                .arg(format!("--mode={mode}"))
                .output()
                .expect("run fixel-render");
            assert_eq!(
                out.status.code(),
                Some(0),
                "{name}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let frame = rendered(&format!("{name}.json"), mode);
            assert!(fs::read(&color).unwrap() == color_png(&frame).unwrap());
            assert!(fs::read(&depth).unwrap() == depth_png(&frame).unwrap());
        }
    }
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn exact_and_fast_modes_agree_on_coverage() {
    for name in [
        "design.json",
        "reference-flat.json",
        "reference-gouraud.json",
        "reference-phong.json",
    ] {
        let exact = rendered(name, Mode::Exact);
        let fast = rendered(name, Mode::Fast);
        let mut max_color = 0;
        let mut max_z = 0;
        for (e, f) in exact.pixels().iter().zip(fast.pixels()) {
            assert_eq!(e.z == Z_FAR, f.z == Z_FAR, "{name}");
            let channels = e.color.to_array().into_iter().zip(f.color.to_array());
            max_color = channels
                .map(|(a, b)| a.abs_diff(b))
                .fold(max_color, u8::max);
            max_z = max_z.max(e.z.abs_diff(f.z));
        }
        println!("{name}: fast vs exact at most {max_color} per channel, {max_z} in Z");
        // The fast steppers are within 1 of the exact ones (ARCHITECTURE.md,
        // "Interpolation"): Z, and Gouraud's 8.8 intensities, whose bytes
        // are within one of the correctly rounded value in both modes
        // (`fixel::raster`, "Bound"). Flat colors are one value a primitive
        // and Phong lights the exact numerators in both modes, and each of
        // these scenes is one sphere culled to its front faces, one
        // fragment a pixel (the design scene's Gouraud triangle lies inside
        // its sphere, hidden by thousands of Z units): the same colors.
        assert!(max_z <= 1, "{name}: {max_z}");
        let bound = if name.contains("gouraud") { 1 } else { 0 };
        assert!(
            max_color <= bound,
            "{name}: fast vs exact {max_color} beyond {bound}"
        );
    }
}
