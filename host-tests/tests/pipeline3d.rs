//! The core's 3D pipeline against the f64 oracle on random lit scenes:
//! spheres and triangle soups under random cameras (a third of them close
//! enough for triangles to cross the near plane, some soups large enough
//! to cross the screen edges and the guard band), one to four directional
//! and point lights, local and infinite viewers, exponents 1 to 1024, 4 to
//! 8 subpixel bits, targets from 16 x 12 up to 1024 x 768.
//!
//! Bounds (ARCHITECTURE.md, "Accuracy" and "Snapping"): each
//! snapped vertex the f64 projection rounded to nearest (within `1/2 +`
//! `POSITION_EPSILON` subpixel units, and equal to its rounding away from
//! ties), vertex Z likewise; coverage identical; flat and Gouraud colors
//! within 1 LSB, Phong within 2 LSB, of the oracle's unrounded values, and
//! every method within [`MEASURED_MAX`], the measured maximum rounded up to
//! a hundredth of a step, the accuracy the README quotes.

use fixel::{Exact, Fast, Interpolation};
use fixel_host_tests::oracle3d::Shading;
use fixel_host_tests::scene3d::{compare, largest_side, random_scene, Comparison, LARGEST_TARGET};
use rand::SeedableRng;
use rand_pcg::Pcg64;

/// Scenes per method in exact mode, and in fast mode: 3 x 1,000 + 3 x 300
/// = 3,900 scenes.
const EXACT_SCENES: usize = 1000;
const FAST_SCENES: usize = 300;

/// The contract's bounds, flat, Gouraud, Phong, in 8-bit steps against
/// the oracle's unrounded values.
const CONTRACT: [f64; 3] = [1.0, 1.0, 2.0];

/// The largest color error measured on these scenes (either mode, every
/// covered pixel, fast mode's pixels whose Z is off by one included),
/// rounded up to a hundredth of a step: flat, Gouraud, Phong. The final
/// rounding alone reaches 1/2; the rest is the lighting's and the
/// steppers' error (ARCHITECTURE.md, "Accuracy").
const MEASURED_MAX: [f64; 3] = [0.51, 0.51, 0.51];

/// Counts of the scenes drawn, by subpixel bits (index `S - 4`), and the
/// largest target.
#[derive(Default)]
struct Reach {
    by_bits: [usize; 5],
    largest: (u16, u16),
    at_largest: usize,
}

fn run<M: Interpolation + 'static>(seed: u64, count: usize, shading: Shading) -> Comparison {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut t = Comparison::default();
    let mut reach = Reach::default();
    for i in 0..count {
        let scene = random_scene(&mut rng, shading);
        let (w, h, s) = (
            scene.scene.width,
            scene.scene.height,
            scene.scene.subpixel_bits,
        );
        reach.by_bits[s as usize - 4] += 1;
        if u32::from(w) * u32::from(h) > u32::from(reach.largest.0) * u32::from(reach.largest.1) {
            reach.largest = (w, h);
        }
        let side = largest_side(s);
        if (w, h) == (side.min(LARGEST_TARGET.0), side.min(LARGEST_TARGET.1)) {
            reach.at_largest += 1;
        }
        let c: Comparison = compare::<M>(&scene);
        let what = format!("scene {i} ({w} x {h}, S = {s})");
        assert_eq!(c.primitive_mismatches, 0, "{what}: primitives differ");
        assert_eq!(c.coverage_mismatches, 0, "{what}: coverage differs");
        assert_eq!(c.alpha_mismatches, 0, "{what}: alpha differs");
        assert_eq!(c.z_unexplained, 0, "{what}: a Z no fragment explains");
        c.assert_projection_rounds_to_nearest(&what);
        t.merge(&c);
    }
    let k = shading_index(shading);
    let colors = t.colors[k];
    let off = t.z_mismatch_colors[k];
    println!(
        "{shading:?} ({count} scenes, by subpixel bits 4..=8 {:?}, largest target {:?}, \
         {} at the largest the bits allow; {} primitives, {} pixels): \
         color max {:.4} mean {:.4} LSB over {} channel values; \
         vertices {}: position max {:.4} subpixel units, {} coordinates off the rounding \
         (at most {:.2e} from a tie), vertex Z max {:.4}, {} off (at most {:.2e} from a tie); \
         pixel Z max difference {} at {} pixels (allowance {:.1}), their colors max {:.4} \
         mean {:.4} over {} values; {} pixels with more than one possible winner, \
         {} flipped at the far plane",
        reach.by_bits,
        reach.largest,
        reach.at_largest,
        t.primitives,
        t.covered,
        colors.max,
        colors.mean(),
        colors.samples,
        t.vertices,
        t.max_position,
        t.position_misrounded,
        t.position_misrounded_tie,
        t.max_vertex_z,
        t.vertex_z_misrounded,
        t.vertex_z_misrounded_tie,
        t.max_z,
        t.z_mismatches,
        t.z_mismatch_allowance,
        off.max,
        off.mean(),
        off.samples,
        t.ambiguous,
        t.far_plane_flips,
    );
    assert!(t.covered > 20 * count, "too few pixels covered to judge");
    // Every precision and the largest targets were drawn.
    assert!(
        reach.by_bits.iter().all(|&n| n * 16 > count),
        "subpixel bits reached: {:?}",
        reach.by_bits
    );
    assert!(reach.at_largest > 0, "no scene at the largest target");
    assert_eq!(reach.largest, LARGEST_TARGET);
    t.assert_projection_rounds_to_nearest(&format!("{shading:?}"));
    assert!(
        colors.max <= CONTRACT[k],
        "{shading:?}: color error {} beyond the contract's {}",
        colors.max,
        CONTRACT[k]
    );
    assert!(
        colors.max <= MEASURED_MAX[k],
        "{shading:?}: color error {} beyond the stated {}",
        colors.max,
        MEASURED_MAX[k]
    );
    t
}

fn shading_index(s: Shading) -> usize {
    fixel_host_tests::scene3d::method_index(s)
}

fn exact(seed: u64, shading: Shading) {
    let t = run::<Exact>(seed, EXACT_SCENES, shading);
    // Exact interpolation of the same vertex Z: the same Z everywhere.
    assert_eq!(t.z_mismatches, 0);
    assert_eq!(t.max_z, 0);
}

fn fast(seed: u64, shading: Shading) {
    let t = run::<Fast>(seed, FAST_SCENES, shading);
    // Fast Z is within 1 of the exact value, and differs from it only
    // where the unrounded value lies within the stepper's error of a tie
    // (checked pixel by pixel in `compare`): about twice that error of the
    // pixels, if the values' fractions spread evenly.
    assert!(t.max_z <= 1);
    assert!(
        ((t.z_mismatches + t.far_plane_flips) as f64) <= t.z_mismatch_allowance,
        "{} pixels with Z off by one and {} at the far plane, more than the {:.1} expected",
        t.z_mismatches,
        t.far_plane_flips,
        t.z_mismatch_allowance
    );
    // Their colors were judged with the others, against the fragment
    // their Z belongs to; at least some such pixels were.
    assert!(t.z_mismatch_colors[shading_index(shading)].samples > 0);
}

#[test]
fn flat_exact_matches_the_oracle() {
    exact(1, Shading::Flat);
}

#[test]
fn gouraud_exact_matches_the_oracle() {
    exact(2, Shading::Gouraud);
}

#[test]
fn phong_exact_matches_the_oracle() {
    exact(3, Shading::Phong);
}

#[test]
fn flat_fast_matches_the_oracle() {
    fast(4, Shading::Flat);
}

#[test]
fn gouraud_fast_matches_the_oracle() {
    fast(5, Shading::Gouraud);
}

#[test]
fn phong_fast_matches_the_oracle() {
    fast(6, Shading::Phong);
}

#[test]
fn the_reference_and_design_scenes_match_the_oracle() {
    use fixel_host_tests::scene3d::{benchmark_sphere, design_scene};
    let mut scenes: Vec<(String, _)> = [Shading::Flat, Shading::Gouraud, Shading::Phong]
        .into_iter()
        .map(|s| (format!("reference {s:?}"), benchmark_sphere(s)))
        .collect();
    scenes.push(("contract example".into(), design_scene()));
    for (name, scene) in &scenes {
        for fast_mode in [false, true] {
            let c = if fast_mode {
                compare::<Fast>(scene)
            } else {
                compare::<Exact>(scene)
            };
            println!(
                "{name} ({}): {} primitives, {} pixels, colors max {:?}, Z differences {}",
                if fast_mode { "fast" } else { "exact" },
                c.primitives,
                c.covered,
                c.colors.map(|m| (m.max * 1e4).round() / 1e4),
                c.z_mismatches
            );
            assert_eq!(c.primitive_mismatches, 0, "{name}");
            assert_eq!(c.coverage_mismatches, 0, "{name}");
            assert_eq!(c.alpha_mismatches, 0, "{name}");
            assert_eq!(c.z_unexplained, 0, "{name}");
            c.assert_projection_rounds_to_nearest(name);
            // The sphere covers pi (240 / 2 / tan(22.5) / sqrt(15))^2 px.
            assert!(c.covered > 12_000, "{name}: {} pixels", c.covered);
            if !fast_mode {
                assert_eq!(c.z_mismatches, 0, "{name}");
            }
            for (k, m) in c.colors.iter().enumerate() {
                assert!(m.max <= CONTRACT[k], "{name}: method {k} error {}", m.max);
                assert!(
                    m.max <= MEASURED_MAX[k],
                    "{name}: method {k} error {}",
                    m.max
                );
            }
        }
    }
}

#[test]
fn the_vertex_cache_changes_nothing() {
    use fixel::pipeline::{draw_mesh, draw_mesh_cached, VertexSlot};
    use fixel::{FrameBuf, Rasterizer, Rgba, RgbaZ};
    let mut rng = Pcg64::seed_from_u64(7);
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        for _ in 0..100 {
            let s = random_scene(&mut rng, shading);
            if s.scene.subpixel_bits != 4 {
                continue;
            }
            let (w, h) = (s.scene.width, s.scene.height);
            let camera = s.camera().unwrap();
            let lights = s.lights(&camera).unwrap();
            let raster = Rasterizer::<Exact, 4>::new();
            let clear = RgbaZ::cleared(Rgba::BLACK);
            let mut plain = vec![clear; usize::from(w) * usize::from(h)];
            let mut cached = plain.clone();
            for k in 0..s.meshes.len() {
                let storage = s.meshes[k].storage();
                let draw = s.draw(k, &storage).unwrap();
                let mut a = FrameBuf::new(&mut plain, w, h).unwrap();
                let sa = draw_mesh(&raster, &mut a, &camera, &lights, &draw).unwrap();
                let mut b = FrameBuf::new(&mut cached, w, h).unwrap();
                let n = storage.positions.len();
                // A cache too small is refused, one too large is fine.
                let mut slots = vec![VertexSlot::EMPTY; n - 1];
                let refused =
                    draw_mesh_cached(&raster, &mut b, &camera, &lights, &draw, &mut slots);
                assert_eq!(
                    refused,
                    Err(fixel::pipeline::DrawError::CacheTooSmall { needed: n })
                );
                slots.resize(n + 3, VertexSlot::EMPTY);
                let sb =
                    draw_mesh_cached(&raster, &mut b, &camera, &lights, &draw, &mut slots).unwrap();
                assert_eq!(sa, sb);
            }
            assert!(plain == cached, "cached frame differs");
        }
    }
}
