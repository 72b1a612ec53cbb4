//! The Mach-band analysis on frames of the core and of the oracle: slope
//! changes fall on the mesh's polygon edges, Phong's bands are well below
//! Gouraud's, and the highlight Gouraud loses shrinks as the mesh gets
//! finer.

use fixel_host_tests::mach::{
    cylinder_scene, diffuse, edges, gradient_magnitude, highlight, mach_band_strength, mach_bands,
    oracle, sphere_scene, Channel, Image, LogKernel, Mask, Perception, Profile, ScreenEdge, Shot,
    SlopeChange, TURNS,
};
use fixel_host_tests::oracle3d::Shading;

/// The row the profiles are taken along (any row of the cylinder gives
/// the same profile: its edges are vertical on the screen).
const ROW: usize = 120;

/// The smallest slope change (steps a pixel) the profiles report.
const MIN_CHANGE: f64 = 0.3;

/// The cylinders' slice counts.
const SLICES: [u32; 6] = [8, 10, 16, 24, 32, 48];

/// An edge's place on the profile and the slope change Gouraud's
/// interpolation makes there, from the oracle's vertex intensities: along
/// a row, the intensity is linear between consecutive edges.
#[derive(Clone, Copy, Debug)]
struct Expected {
    x: f64,
    change: Option<f64>,
    /// The distance to the nearest other edge.
    clearance: f64,
}

fn expected(edges: &[ScreenEdge]) -> Vec<Expected> {
    let mut points: Vec<(f64, f64)> = edges
        .iter()
        .map(|e| {
            assert!((e.a.x - e.b.x).abs() <= 1.0 / 16.0, "{e:?} is not vertical");
            assert!((e.intensity[0] - e.intensity[1]).abs() < 1e-9, "{e:?}");
            (e.a.x, e.intensity[0])
        })
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    (0..points.len())
        .map(|i| {
            let (x, v) = points[i];
            let slope = |a: (f64, f64), b: (f64, f64)| (b.1 - a.1) / (b.0 - a.0);
            // The outermost edges' facets reach the silhouette, which is
            // no polygon edge: their outer slope is unknown.
            let change = (i > 0 && i + 1 < points.len())
                .then(|| slope((x, v), points[i + 1]) - slope(points[i - 1], (x, v)));
            let left = if i > 0 {
                x - points[i - 1].0
            } else {
                f64::INFINITY
            };
            let right = points.get(i + 1).map_or(f64::INFINITY, |p| p.0 - x);
            Expected {
                x,
                change,
                clearance: left.min(right),
            }
        })
        .collect()
}

fn nearest(edges: &[Expected], x: f64) -> Expected {
    *edges
        .iter()
        .min_by(|a, b| (a.x - x).abs().total_cmp(&(b.x - x).abs()))
        .expect("edges")
}

fn profile(image: &Image, mask: &Mask) -> Profile {
    Profile::covered_row(image, mask, ROW).expect("the row crosses the cylinder")
}

/// Whether a slope change at `x` may be reported on `p`: the window fits
/// and `2 sigma` more (see [`Profile::slope_changes`]).
fn reportable(p: &Profile, k: &LogKernel, x: f64) -> bool {
    let margin = (k.radius() + (2.0 * k.sigma()).ceil() as usize + 1) as f64;
    x >= p.x0 as f64 + margin && x <= (p.x0 + p.values.len()) as f64 - margin
}

#[test]
fn on_the_unrounded_frame_the_slope_changes_fall_on_the_polygon_edges() {
    let k = LogKernel::classic();
    let mut checked = 0;
    for slices in SLICES {
        let s = cylinder_scene(slices, Shading::Gouraud, 0);
        let want = expected(&edges(&s));
        let (image, mask) = oracle(&s, Channel::Luma);
        let p = profile(&image, &mask);
        let found = p.slope_changes(&k, MIN_CHANGE);
        for f in &found {
            let e = nearest(&want, f.x);
            assert!((f.x - e.x).abs() < 0.01, "{slices} slices: {f:?} off {e:?}");
            // An outermost edge's slope change is not known here.
            if let Some(change) = e.change {
                assert!(
                    (f.change / change - 1.0).abs() < 0.01,
                    "{slices}: {f:?}, {e:?}"
                );
            }
        }
        // Every edge with a clear slope change, room for the filter and no
        // other edge within 2 sigma is found.
        for e in &want {
            let Some(change) = e.change else { continue };
            if change.abs() >= 1.5 * MIN_CHANGE
                && e.clearance >= 2.0 * k.sigma()
                && reportable(&p, &k, e.x)
            {
                assert!(
                    found.iter().any(|f| (f.x - e.x).abs() < 0.01),
                    "{slices} slices: {e:?} not found in {found:?}"
                );
                checked += 1;
            }
        }
    }
    // The six cylinders have 18 such edges.
    assert!(checked >= 15, "only {checked} edges checked");
}

#[test]
fn on_the_cores_frame_the_slope_changes_fall_on_the_edges_within_the_rounding() {
    let k = LogKernel::classic();
    for slices in SLICES {
        let s = cylinder_scene(slices, Shading::Gouraud, 0);
        let want = expected(&edges(&s));
        let shot = Shot::core(&s);
        let (truth, mask) = oracle(&s, Channel::Luma);
        assert_eq!(shot.mask, mask, "coverage");
        let found = profile(&shot.image(Channel::Luma), &shot.mask).slope_changes(&k, MIN_CHANGE);
        let exact = profile(&truth, &mask).slope_changes(&k, MIN_CHANGE);
        // The frame rounds each sample to a step: a hinge of slope change
        // `c` moved by `d` pixels moves samples by `|c| d`, so the fit
        // cannot tell places `1 / |c|` apart (half a step of rounding
        // either way).
        let within = |f: &SlopeChange, x: f64| (f.x - x).abs() <= 1.0 / f.change.abs();
        for f in &found {
            let e = nearest(&want, f.x);
            assert!(within(f, e.x), "{slices} slices: {f:?} off {e:?}");
        }
        for t in &exact {
            if t.change.abs() >= 1.5 * MIN_CHANGE {
                assert!(
                    found.iter().any(|f| within(f, t.x)),
                    "{slices} slices: {t:?} not found in {found:?}"
                );
            }
        }
    }
}

/// The Mach-band strength of the core's frame of the cylinder.
fn cylinder_strength(slices: u32, shading: Shading) -> f64 {
    let s = cylinder_scene(slices, shading, 0);
    mach_bands(&s, &Shot::core(&s), &LogKernel::classic())
        .expect("edges inside")
        .mean
}

#[test]
fn phong_bands_are_well_below_gouraud_and_flat_steps_above_on_cylinders_and_spheres() {
    for slices in [8, 10, 16] {
        let flat = cylinder_strength(slices, Shading::Flat);
        let gouraud = cylinder_strength(slices, Shading::Gouraud);
        let phong = cylinder_strength(slices, Shading::Phong);
        assert!(
            phong < gouraud / 2.5,
            "{slices} slices: Phong {phong}, Gouraud {gouraud}"
        );
        assert!(
            flat > 3.0 * gouraud,
            "{slices}: flat {flat}, Gouraud {gouraud}"
        );
    }
    // The sphere, grey and lit from the front: its strength, like the
    // sweep's, is the mean over the orientations (one alone varies by
    // about 10%).
    for stacks in [4, 8] {
        let strength = |shading| {
            let sum: f64 = (0..TURNS)
                .map(|turn| {
                    let s = diffuse(&sphere_scene(stacks, 1, shading, turn));
                    mach_bands(&s, &Shot::core(&s), &LogKernel::classic())
                        .expect("edges inside")
                        .mean
                })
                .sum();
            sum / f64::from(TURNS)
        };
        let (gouraud, phong) = (strength(Shading::Gouraud), strength(Shading::Phong));
        assert!(
            phong < gouraud / 2.5,
            "{stacks} stacks: Phong {phong}, Gouraud {gouraud}"
        );
    }
}

#[test]
fn the_response_near_the_edges_is_all_the_strength_reads() {
    let k = LogKernel::classic();
    for s in [
        cylinder_scene(16, Shading::Gouraud, 3),
        diffuse(&sphere_scene(6, 1, Shading::Flat, 2)),
    ] {
        let shot = Shot::core(&s);
        let full = mach_band_strength(
            &k.apply(&shot.image(Channel::Luma)),
            &shot.mask.eroded(k.radius()),
            &edges(&s),
            k.sigma(),
        );
        assert_eq!(mach_bands(&s, &shot, &k), full);
    }
}

#[test]
fn the_strength_measures_the_edges_not_the_rounding() {
    // The same cylinder unrounded (the oracle) and in 8-bit steps (the
    // core): the band is the same within 5%.
    let k = LogKernel::classic();
    for slices in [8, 16, 32] {
        let s = cylinder_scene(slices, Shading::Gouraud, 0);
        let shot = Shot::core(&s);
        let rounded = mach_bands(&s, &shot, &k).expect("edges").mean;
        let (truth, mask) = oracle(&s, Channel::Luma);
        let unrounded = mach_band_strength(
            &k.apply(&truth),
            &mask.eroded(k.radius()),
            &edges(&s),
            k.sigma(),
        )
        .expect("edges")
        .mean;
        assert!(
            (rounded / unrounded - 1.0).abs() < 0.05,
            "{slices} slices: {rounded} rounded, {unrounded} unrounded"
        );
    }
}

/// The peak specular lost by the core's frame of the sphere of `stacks`,
/// exponent `n`, shaded `shading`, the mean over the first `turns` turns.
fn highlight_lost(stacks: u32, n: u32, shading: Shading, turns: u32) -> f64 {
    let sum: f64 = (0..turns)
        .map(|turn| {
            let s = sphere_scene(stacks, n, shading, turn);
            highlight(&s, &Shot::core(&s)).expect("a highlight").lost
        })
        .sum();
    sum / f64::from(turns)
}

#[test]
fn the_highlight_error_falls_as_the_tessellation_gets_finer() {
    // Doubling stacks and slices: each mesh's vertices are among the
    // next's, so the nearest vertex to the highlight only comes closer.
    let stacks = [4, 8, 16, 32];
    for n in [8, 128] {
        let gouraud: Vec<f64> = stacks
            .iter()
            .map(|&k| highlight_lost(k, n, Shading::Gouraud, 4))
            .collect();
        for w in gouraud.windows(2) {
            assert!(w[1] < w[0], "n = {n}: Gouraud loses {gouraud:?}");
        }
        assert!(gouraud[0] > 150.0, "n = {n}: {gouraud:?}");
        // Phong lights every pixel: within the contract's 2 steps of the
        // oracle's per-pixel peak at every level.
        for &k in &stacks {
            let l = highlight_lost(k, n, Shading::Phong, 1);
            assert!(l.abs() <= 2.0, "n = {n}, {k} stacks: Phong loses {l}");
        }
    }
}

#[test]
fn the_perceived_image_has_a_band_of_s_sigma_at_each_slope_change() {
    // Where the profile bends down (a negative slope change `s`), the eye
    // sees a bright band about `|s| sigma` steps above the intensity, where
    // it bends up a dark one: the default weights' meaning.
    let p = Perception::classic();
    let sigma = p.kernel.sigma();
    let mut bands = 0;
    for slices in [8, 10, 16] {
        let s = cylinder_scene(slices, Shading::Gouraud, 0);
        let shot = Shot::core(&s);
        let image = shot.image(Channel::Luma);
        let seen = p.perceive(&image);
        let gradient = gradient_magnitude(&image);
        for f in profile(&image, &shot.mask).slope_changes(&p.kernel, 1.0) {
            let x = f.x.floor() as usize;
            let band =
                seen.get(x, ROW) - image.get(x, ROW) - p.gradient_weight * gradient.get(x, ROW);
            let want = -f.change * sigma;
            // Off by the shading's own curvature, `b I''` (under a step
            // here), and the pixel centre's offset from the edge.
            assert!(
                (band / want - 1.0).abs() < 0.25,
                "{slices} slices at {f:?}: band {band}, want {want}"
            );
            bands += 1;
        }
    }
    assert!(bands >= 5, "only {bands} bands");
}
