//! The pipeline's skips of work a scene does not need: each exact skip
//! draws the general path's frame bit for bit (R, G, B, A and Z), Phong
//! triangles shaded with Gouraud stay within Phong's error bound, and the
//! pixel operations a scene allows (no depth test for one convex mesh, no
//! alpha for an opaque target) change nothing.

use fixel::pipeline::{DrawOptions, Skips};
use fixel::raster::DepthMode;
use fixel::{Exact, Fast, Interpolation, Rgba, RgbaZ};
use fixel_host_tests::oracle3d::{Cull, Light, Projection, Shading, Viewer};
use fixel_host_tests::scene3d::{
    benchmark_sphere, compare_with, design_scene, random_scene, render, uv_sphere, Scene3d,
};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

const CLEAR: Rgba = Rgba::new(10, 20, 30, 40);
const METHODS: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];

/// The general path: no skip, the contract's pixel stage.
const GENERAL: DrawOptions = DrawOptions {
    depth: DepthMode::Test,
    write_alpha: true,
    skips: Skips::NONE,
};

fn with_skips(skips: Skips) -> DrawOptions {
    DrawOptions { skips, ..GENERAL }
}

/// The exact skips one at a time, then together.
fn exact_skips() -> Vec<(&'static str, Skips)> {
    let none = Skips::NONE;
    vec![
        (
            "kernels",
            Skips {
                kernels: true,
                ..none
            },
        ),
        (
            "early_reject",
            Skips {
                early_reject: true,
                ..none
            },
        ),
        (
            "pixel_loops",
            Skips {
                pixel_loops: true,
                ..none
            },
        ),
        ("all exact", Skips::EXACT),
    ]
}

fn assert_same(got: &[RgbaZ], want: &[RgbaZ], width: u16, what: &str) {
    if let Some(i) = got.iter().zip(want).position(|(a, b)| a != b) {
        let w = usize::from(width);
        panic!(
            "{what}: pixel ({}, {}) is {:?}, the general path drew {:?}",
            i % w,
            i / w,
            got[i],
            want[i]
        );
    }
    assert_eq!(got.len(), want.len(), "{what}");
}

/// A random scene, reshaped now and then so every kernel is reached: all
/// lights directional, no specular term, either viewer.
fn varied_scene(rng: &mut Pcg64, shading: Shading) -> Scene3d {
    let mut s = random_scene(rng, shading);
    if rng.random_bool(0.5) {
        for l in &mut s.scene.lights {
            if let Light::Point {
                position, color, ..
            } = *l
            {
                *l = Light::Directional {
                    direction: -position.normalize_or(DVec3::Z),
                    color,
                };
            }
        }
    }
    if rng.random_bool(0.4) {
        for m in &mut s.meshes {
            m.mesh.material.ks = 0.0;
        }
    }
    s.scene.viewer = if rng.random_bool(0.5) {
        Viewer::Local
    } else {
        Viewer::Infinite
    };
    s
}

fn exact_skips_on<M: Interpolation>(s: &Scene3d, what: &str) -> usize {
    let general = render::<M, 4>(s, GENERAL, CLEAR);
    for (name, skips) in exact_skips() {
        let got = render::<M, 4>(s, with_skips(skips), CLEAR);
        assert_same(
            &got.pixels,
            &general.pixels,
            s.scene.width,
            &format!("{what}, {name}"),
        );
    }
    general.pixels.iter().filter(|p| p.z < u16::MAX).count()
}

#[test]
fn exact_skips_draw_the_general_frame() {
    let mut covered = 0;
    for shading in METHODS {
        covered += exact_skips_on::<Exact>(&benchmark_sphere(shading), "benchmark sphere");
        covered += exact_skips_on::<Fast>(&benchmark_sphere(shading), "benchmark sphere, fast");
    }
    covered += exact_skips_on::<Exact>(&design_scene(), "design");
    let mut rng = Pcg64::seed_from_u64(0x5c1f);
    for i in 0..120 {
        let shading = METHODS[i % 3];
        let s = varied_scene(&mut rng, shading);
        covered += exact_skips_on::<Exact>(&s, &format!("random scene {i} ({shading:?})"));
        covered += exact_skips_on::<Fast>(&s, &format!("random scene {i} ({shading:?}), fast"));
    }
    println!("{covered} covered pixels compared under 4 skip sets");
    assert!(covered > 100_000, "too few pixels compared: {covered}");
}

/// A finely tessellated sphere filling most of a 320 x 240 frame, under a
/// directional light and the infinite viewer, with a tight highlight: most
/// of its triangles qualify.
fn highlight_sphere(rng: &mut Pcg64, stacks: u32, n: u32) -> Scene3d {
    let mut s = random_scene(rng, Shading::Phong);
    s.scene.viewer = Viewer::Infinite;
    s.scene.lights = vec![Light::Directional {
        direction: DVec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            -1.0,
        ),
        color: DVec3::splat(0.9),
    }];
    s.scene.width = 320;
    s.scene.height = 240;
    let mut material = s.meshes[0].mesh.material;
    material.n = n;
    material.ks = 0.5;
    material.kd = 0.6;
    material.ka = 0.1;
    s.scene.camera.eye = DVec3::new(0.0, 0.0, 2.6);
    s.scene.camera.projection = Projection::Perspective {
        fov_y_deg: 45.0,
        near: 1.0,
        far: 10.0,
    };
    s.scene.camera.target = DVec3::ZERO;
    s.scene.camera.up = DVec3::Y;
    let mesh = uv_sphere(1.0, stacks, 2 * stacks, material, Shading::Phong);
    Scene3d::new(s.scene, vec![mesh])
}

#[test]
fn phong_shaded_as_gouraud_stays_within_the_phong_bound() {
    let mut rng = Pcg64::seed_from_u64(0x6007);
    let (mut swapped, mut drawn, mut worst) = (0, 0, 0.0f64);
    for (stacks, n) in [(32, 256), (48, 1024), (64, 64), (24, 512)] {
        let s = highlight_sphere(&mut rng, stacks, n);
        let all = render::<Exact, 4>(&s, with_skips(Skips::ALL), CLEAR);
        swapped += all.swapped;
        drawn += all.drawn;
        let c = compare_with::<Exact, 4, 3, 0>(&s, with_skips(Skips::ALL));
        assert_eq!(c.coverage_mismatches, 0, "{stacks} stacks, n = {n}");
        let phong = &c.colors[2];
        assert!(
            phong.max <= 2.0,
            "{stacks} stacks, n = {n}: Phong error {} with {} of {} primitives swapped",
            phong.max,
            all.swapped,
            all.drawn
        );
        worst = worst.max(phong.max);
    }
    println!("{swapped} of {drawn} Phong primitives shaded with Gouraud, max error {worst:.3}");
    assert!(
        swapped * 2 > drawn,
        "the bound should let most primitives of a fine sphere swap: {swapped} of {drawn}"
    );
}

/// One UV sphere, back faces culled, from a random camera.
fn convex_scene(rng: &mut Pcg64, shading: Shading) -> Scene3d {
    let s = random_scene(rng, shading);
    let material = s.meshes[0].mesh.material;
    let stacks = rng.random_range(3..=16);
    let mut mesh = uv_sphere(
        rng.random_range(0.5..=1.5),
        stacks,
        rng.random_range(3..=2 * stacks),
        material,
        shading,
    );
    mesh.cull = Cull::Back;
    Scene3d::new(s.scene, vec![mesh])
}

#[test]
fn one_convex_mesh_needs_no_depth_test() {
    let mut rng = Pcg64::seed_from_u64(0xc0e);
    let (mut covered, mut far_scenes) = (0, 0);
    for i in 0..150 {
        let shading = METHODS[i % 3];
        let s = convex_scene(&mut rng, shading);
        let what = format!("convex scene {i} ({shading:?})");
        let test = render::<Exact, 4>(&s, DrawOptions::DEFAULT, CLEAR);
        let write = DrawOptions {
            depth: DepthMode::Write,
            ..DrawOptions::DEFAULT
        };
        let got = render::<Exact, 4>(&s, write, CLEAR);
        assert_same(&got.pixels, &test.pixels, s.scene.width, &what);
        // Without depth at all the colors are the same wherever the test
        // drew, and Z keeps its clear value. Elsewhere only a primitive
        // reaching the far plane, which the test never draws there, may
        // show.
        let off = DrawOptions {
            depth: DepthMode::Off,
            ..DrawOptions::DEFAULT
        };
        let got = render::<Fast, 4>(&s, off, CLEAR);
        let test_fast = render::<Fast, 4>(&s, DrawOptions::DEFAULT, CLEAR);
        let mut beyond = 0;
        for (j, (g, t)) in got.pixels.iter().zip(&test_fast.pixels).enumerate() {
            if t.z < u16::MAX {
                assert_eq!(g.color, t.color, "{what}, depth off, pixel {j}");
            } else if g.color != t.color {
                beyond += 1;
            }
            assert_eq!(g.z, u16::MAX, "{what}, depth off, pixel {j}");
        }
        assert!(
            beyond == 0 || got.at_far_plane > 0,
            "{what}, depth off: {beyond} pixels the test left, with no primitive at the far plane"
        );
        far_scenes += usize::from(got.at_far_plane > 0);
        covered += test.pixels.iter().filter(|p| p.z < u16::MAX).count();
    }
    println!("{covered} covered pixels of single convex meshes, {far_scenes} scenes reaching the far plane");
    assert!(covered > 20_000, "too few pixels compared: {covered}");
}

#[test]
fn opaque_targets_need_no_alpha_writes() {
    let opaque = Rgba::new(10, 20, 30, 255);
    let no_alpha = DrawOptions {
        write_alpha: false,
        ..DrawOptions::DEFAULT
    };
    let mut rng = Pcg64::seed_from_u64(0xa1fa);
    let mut covered = 0;
    for i in 0..60 {
        let shading = METHODS[i % 3];
        let mut s = random_scene(&mut rng, shading);
        for m in &mut s.meshes {
            m.mesh.material.alpha = 1.0;
        }
        let what = format!("opaque scene {i} ({shading:?})");
        let want = render::<Exact, 4>(&s, DrawOptions::DEFAULT, opaque);
        let got = render::<Exact, 4>(&s, no_alpha, opaque);
        assert_same(&got.pixels, &want.pixels, s.scene.width, &what);
        covered += want.pixels.iter().filter(|p| p.z < u16::MAX).count();
    }
    assert!(covered > 5_000, "too few pixels compared: {covered}");
}
