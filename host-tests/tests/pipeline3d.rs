//! The core's 3D pipeline against the f64 oracle on random lit scenes:
//! spheres and triangle soups under random cameras (a third of them close
//! enough for triangles to cross the near plane, some soups large enough
//! to cross the screen edges and the guard band), one to four directional
//! and point lights, local and infinite viewers, exponents 1 to 1024.
//!
//! Bounds (ARCHITECTURE.md, "Accuracy"): each snapped vertex within one subpixel
//! unit of the f64 projection, vertex Z within 1 of the f64 depth;
//! coverage identical; flat and Gouraud colors within 1 LSB, Phong within
//! 2 LSB, of the oracle's unrounded values.

use fixel::{Exact, Fast, Interpolation};
use fixel_host_tests::oracle3d::Shading;
use fixel_host_tests::scene3d::{compare, random_scene, Comparison, MethodErrors};
use rand::SeedableRng;
use rand_pcg::Pcg64;

/// Scenes per method in exact mode, and in fast mode.
const EXACT_SCENES: usize = 1000;
const FAST_SCENES: usize = 300;

struct Totals {
    primitives: usize,
    covered: usize,
    z_mismatches: usize,
    max_z: u16,
    max_position: f64,
    max_vertex_z: f64,
    colors: MethodErrors,
}

fn run<M: Interpolation>(seed: u64, count: usize, shading: Shading) -> Totals {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut t = Totals {
        primitives: 0,
        covered: 0,
        z_mismatches: 0,
        max_z: 0,
        max_position: 0.0,
        max_vertex_z: 0.0,
        colors: MethodErrors::default(),
    };
    for i in 0..count {
        let scene = random_scene(&mut rng, shading);
        let c: Comparison = compare::<M>(&scene);
        assert_eq!(c.primitive_mismatches, 0, "scene {i}: primitives differ");
        assert_eq!(c.coverage_mismatches, 0, "scene {i}: coverage differs");
        assert_eq!(c.alpha_mismatches, 0, "scene {i}: alpha differs");
        t.primitives += c.primitives;
        t.covered += c.covered;
        t.z_mismatches += c.z_mismatches;
        t.max_z = t.max_z.max(c.max_z);
        t.max_position = t.max_position.max(c.max_position);
        t.max_vertex_z = t.max_vertex_z.max(c.max_vertex_z);
        for m in &c.colors {
            t.colors.merge(m);
        }
    }
    println!(
        "{shading:?} ({count} scenes, {} primitives, {} pixels): color max {:.4} mean {:.4} LSB; \
         vertex position max {:.4} subpixel units, vertex Z max {:.4}; \
         pixel Z max difference {} at {} pixels",
        t.primitives,
        t.covered,
        t.colors.max,
        t.colors.mean(),
        t.max_position,
        t.max_vertex_z,
        t.max_z,
        t.z_mismatches,
    );
    assert!(t.covered > 20 * count, "too few pixels covered to judge");
    assert!(
        t.max_position <= 1.0,
        "vertex {} subpixel units off",
        t.max_position
    );
    assert!(t.max_vertex_z <= 1.0, "vertex Z {} off", t.max_vertex_z);
    t
}

fn bound(shading: Shading) -> f64 {
    match shading {
        Shading::Flat | Shading::Gouraud => 1.0,
        Shading::Phong => 2.0,
    }
}

fn exact(seed: u64, shading: Shading) {
    let t = run::<Exact>(seed, EXACT_SCENES, shading);
    // Exact interpolation of the same vertex Z: the same Z everywhere.
    assert_eq!(t.z_mismatches, 0);
    assert!(
        t.colors.max <= bound(shading),
        "{shading:?}: color error {}",
        t.colors.max
    );
}

fn fast(seed: u64, shading: Shading) {
    let t = run::<Fast>(seed, FAST_SCENES, shading);
    // Fast Z is within 1 of the exact value.
    assert!(t.max_z <= 1);
    assert!(
        t.colors.max <= bound(shading),
        "{shading:?}: color error {}",
        t.colors.max
    );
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
            assert!(c.max_position <= 1.0 && c.max_vertex_z <= 1.0, "{name}");
            // The sphere covers pi (240 / 2 / tan(22.5) / sqrt(15))^2 px.
            assert!(c.covered > 12_000, "{name}: {} pixels", c.covered);
            if !fast_mode {
                assert_eq!(c.z_mismatches, 0, "{name}");
            }
            for (k, m) in c.colors.iter().enumerate() {
                let bound = if k == 2 { 2.0 } else { 1.0 };
                assert!(m.max <= bound, "{name}: method {k} error {}", m.max);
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
