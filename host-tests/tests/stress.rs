//! Stress cases at the edges of every range, against the f64 oracle.
//!
//! Each case is one small scene drawn by the core (exact and fast modes)
//! and by the oracle through `scene3d::compare`, and asserts what the
//! contract asks: coverage identical, Z identical in exact mode (within 1
//! in fast mode), colors within 1 LSB (flat, Gouraud) or 2 LSB (Phong)
//! of the oracle's unrounded values, projected vertices within a subpixel
//! unit. Inputs beyond a range must give the typed error of ARCHITECTURE.md,
//! "Input ranges", and never panic; the workspace's `release-checked`
//! profile runs the same cases with overflow checks in an optimized build:
//!
//! ```text
//! cargo test -p fixel-host-tests --test stress --profile release-checked
//! ```

use fixel::camera::{CameraError, Projection as CoreProjection};
use fixel::fixed::types::{I16F16, I2F30, I32F32};
use fixel::geom::Affine;
use fixel::light::{
    Light as CoreLight, LightError, Lights, Material as CoreMaterial, Viewer as CoreViewer,
    MAX_EXPONENT,
};
use fixel::mesh::{Mesh as CoreMesh, MeshError, MAX_VERTICES};
use fixel::pipeline::{
    draw_mesh, draw_mesh_cached, Camera as CoreCamera, DrawError, MeshDraw, MeshPass, Method,
};
use fixel::{
    Cull as CoreCull, Exact, Fast, FrameBuf, RasterError, Rasterizer, Rgba, RgbaZ, ScreenVertex,
    Shading as Shading2d,
};
use fixel_host_tests::oracle3d::{Camera, Cull, Light, Mesh, Projection, Scene, Shading, Viewer};
use fixel_host_tests::scene3d::{compare, material, Comparison, Scene3d, LIGHTS};
use glam::DVec3;

const METHODS: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];

/// A scene of `width x height`, camera at the origin looking down -z.
fn scene(width: u16, height: u16, projection: Projection, lights: Vec<Light>) -> Scene {
    Scene {
        width,
        height,
        subpixel_bits: 4,
        camera: Camera {
            eye: DVec3::ZERO,
            target: DVec3::NEG_Z,
            up: DVec3::Y,
            projection,
        },
        ambient: DVec3::splat(0.2),
        lights,
        viewer: Viewer::Local,
    }
}

/// A scene of one mesh (see [`scene`]).
fn one(width: u16, height: u16, projection: Projection, lights: Vec<Light>, mesh: Mesh) -> Scene3d {
    Scene3d::new(scene(width, height, projection, lights), vec![mesh])
}

/// Vertex normals tilted apart, for the triangles of several cases.
const TILTED: [DVec3; 3] = [
    DVec3::Z,
    DVec3::new(0.6, 0.0, 0.8),
    DVec3::new(0.0, 0.6, 0.8),
];

fn perspective(near: f64, far: f64) -> Projection {
    Projection::Perspective {
        fov_y_deg: 60.0,
        near,
        far,
    }
}

fn sun() -> Light {
    Light::Directional {
        direction: DVec3::new(-0.3, -0.4, -1.0),
        color: DVec3::ONE,
    }
}

fn lamp(position: DVec3, attenuation: [f64; 3]) -> Light {
    Light::Point {
        position,
        color: DVec3::new(0.9, 0.8, 0.7),
        attenuation,
    }
}

/// One triangle (or more, from `indices`) with per-vertex normals.
fn mesh(p: Vec<DVec3>, n: Vec<DVec3>, indices: Vec<[u32; 3]>, shading: Shading, nexp: u32) -> Mesh {
    let m = material(0.3, 0.6, 0.7, nexp, DVec3::new(0.9, 0.5, 0.3));
    Mesh::new(p, n, indices, m, shading, Cull::None)
}

/// What the cases measured, over both modes.
#[derive(Default)]
struct Seen {
    covered: usize,
    colors: [f64; 3],
    max_z: u16,
}

/// Compares `s` in both modes and asserts the contract's bounds.
fn check(name: &str, s: &Scene3d) -> (Comparison, Seen) {
    let exact = compare::<Exact>(s);
    let fast = compare::<Fast>(s);
    let mut seen = Seen::default();
    for (mode, c) in [("exact", &exact), ("fast", &fast)] {
        let what = format!("{name} ({mode})");
        assert_eq!(c.primitive_mismatches, 0, "{what}: primitives");
        assert_eq!(c.coverage_mismatches, 0, "{what}: coverage");
        assert_eq!(c.alpha_mismatches, 0, "{what}: alpha");
        assert_eq!(c.z_unexplained, 0, "{what}: a Z no fragment explains");
        c.assert_projection_rounds_to_nearest(&what);
        if mode == "exact" {
            assert_eq!(c.z_mismatches, 0, "{what}: Z");
        }
        assert!(c.max_z <= 1, "{what}: Z off by {}", c.max_z);
        for (k, m) in c.colors.iter().enumerate() {
            let bound = if k == 2 { 2.0 } else { 1.0 };
            assert!(m.max <= bound, "{what}: method {k} color error {}", m.max);
            seen.colors[k] = seen.colors[k].max(m.max);
        }
        seen.max_z = seen.max_z.max(c.max_z);
    }
    seen.covered = exact.covered;
    println!(
        "{name}: covered {}, {:?}, colors max {:.3?}, fast Z max {}",
        exact.covered, exact.stats, seen.colors, seen.max_z
    );
    (exact, seen)
}

// ---------------------------------------------------------------- geometry

#[test]
fn slivers_and_needles_with_area_tending_to_zero() {
    // A needle 6 units long at depth 5, its apex 2^-k off the base line,
    // down to one LSB of I16F16: every one covers what the oracle covers
    // (eventually nothing), with no error beyond the bounds.
    let mut covered = Vec::new();
    for k in [0, 2, 4, 6, 8, 10, 12, 14, 16] {
        let h = (-f64::from(k)).exp2();
        for shading in METHODS {
            let p = vec![
                DVec3::new(-3.0, 0.125, -5.0),
                DVec3::new(3.0, -0.125, -5.0),
                DVec3::new(0.0, h, -5.0),
            ];
            let n = TILTED.to_vec();
            let s = one(
                64,
                48,
                perspective(1.0, 20.0),
                vec![sun(), lamp(DVec3::new(0.0, 0.0, -4.0), [1.0, 0.1, 0.1])],
                mesh(p, n, vec![[0, 1, 2]], shading, 32),
            );
            let (_, seen) = check(&format!("sliver 2^-{k} {shading:?}"), &s);
            covered.push(seen.covered);
        }
    }
    // The widest covers something, the thinnest (one LSB) nothing.
    assert!(covered[0] > 0);
    assert_eq!(*covered.last().unwrap(), 0);
}

#[test]
fn collinear_and_coincident_vertices_cover_nothing() {
    let cases: [(&str, [DVec3; 3]); 4] = [
        (
            "collinear",
            [
                DVec3::new(-2.0, -1.0, -5.0),
                DVec3::new(0.0, 0.0, -5.0),
                DVec3::new(2.0, 1.0, -5.0),
            ],
        ),
        (
            "two coincident",
            [
                DVec3::new(-2.0, -1.0, -5.0),
                DVec3::new(-2.0, -1.0, -5.0),
                DVec3::new(2.0, 1.0, -5.0),
            ],
        ),
        ("three coincident", [DVec3::new(1.0, 1.0, -5.0); 3]),
        (
            "collinear in depth",
            [
                DVec3::new(0.0, 0.0, -2.0),
                DVec3::new(0.0, 0.0, -5.0),
                DVec3::new(0.0, 0.0, -9.0),
            ],
        ),
    ];
    for (name, p) in cases {
        for shading in METHODS {
            let s = one(
                32,
                24,
                perspective(1.0, 20.0),
                vec![sun()],
                mesh(p.to_vec(), vec![DVec3::Z; 3], vec![[0, 1, 2]], shading, 8),
            );
            let (c, _) = check(&format!("{name} {shading:?}"), &s);
            assert_eq!(c.covered, 0, "{name}");
            assert_eq!(c.stats.drawn, 0, "{name}");
        }
    }
}

/// An orthographic camera one unit a pixel on a `width x height` target.
fn pixel_camera(width: u16, height: u16) -> Projection {
    let _ = width;
    Projection::Orthographic {
        height: f64::from(height),
        near: 0.0,
        far: 100.0,
    }
}

#[test]
fn triangles_as_large_as_the_guard_band_and_spans_of_2048_pixels() {
    // The largest target S = 4 admits is 2048 wide: the guard band is the
    // target's width. A triangle reaching far beyond it on every side is
    // clipped to the band and its rows are spans of 2,048 pixels.
    let (w, h) = (2048u16, 6u16);
    for shading in METHODS {
        let p = vec![
            DVec3::new(-5000.0, -3000.0, -10.0),
            DVec3::new(5000.0, -3000.0, -60.0),
            DVec3::new(0.0, 5000.0, -90.0),
        ];
        let n = vec![
            DVec3::Z,
            DVec3::new(0.3, 0.3, 0.9),
            DVec3::new(-0.5, 0.1, 0.8),
        ];
        let s = one(
            w,
            h,
            pixel_camera(w, h),
            vec![sun(), lamp(DVec3::new(100.0, 2.0, -5.0), [1.0, 0.0, 1e-4])],
            mesh(p, n, vec![[0, 1, 2]], shading, 16),
        );
        let (c, _) = check(&format!("beyond the band {shading:?}"), &s);
        assert_eq!(c.stats.clipped, 1);
        assert_eq!(c.covered, usize::from(w) * usize::from(h));
    }
    // Exactly as large as the band: the vertices on its extreme grid
    // points, one unit a pixel, centred on the target's centre (1024, 3).
    for shading in METHODS {
        let (lo, hi) = (-1024.0, 1024.0 - 1.0 / 16.0);
        let p = vec![
            DVec3::new(lo, lo, -1.0),
            DVec3::new(hi, lo, -50.0),
            DVec3::new(lo, hi, -99.0),
            DVec3::new(hi, hi, -20.0),
        ];
        let n = vec![
            DVec3::Z,
            DVec3::new(0.3, 0.3, 0.9),
            DVec3::new(-0.5, 0.1, 0.8),
            DVec3::Y,
        ];
        let s = one(
            w,
            h,
            pixel_camera(w, h),
            vec![sun()],
            mesh(p, n, vec![[0, 1, 2], [1, 3, 2]], shading, 64),
        );
        let (c, _) = check(&format!("the band itself {shading:?}"), &s);
        assert_eq!(c.covered, usize::from(w) * usize::from(h));
    }
}

#[test]
fn vertices_at_the_limits_of_i16f16() {
    // Positions at the ends of I16F16 (-32768 and 32768 - 2^-16), seen
    // from far enough for the whole triangle to show: far / near = 10^5.
    let (lo, hi) = (-32768.0, 32768.0 - (-16f64).exp2());
    for shading in METHODS {
        let p = vec![
            DVec3::new(lo, lo, lo),
            DVec3::new(hi, lo, lo),
            DVec3::new(0.0, hi, lo),
        ];
        let n = vec![DVec3::Z; 3];
        // Near 1000, far 200,000: Z keeps about 400 steps over the
        // triangle (with near 1 its Z would round to 65535, the far plane).
        let mut sc = scene(64, 48, perspective(1000.0, 200_000.0), vec![sun()]);
        sc.camera.eye = DVec3::new(0.0, 0.0, 60000.0);
        sc.camera.target = DVec3::new(0.0, 0.0, 0.0);
        let s = Scene3d::new(sc, vec![mesh(p, n, vec![[0, 1, 2]], shading, 1)]);
        let (c, _) = check(&format!("I16F16 extremes {shading:?}"), &s);
        assert!(c.covered > 400, "{}", c.covered);
    }
}

#[test]
fn transforms_beyond_i32f32_are_out_of_range_not_wrapped() {
    // A model scale of 2^16 on positions near 2^15 leaves I32F32 (2^31):
    // the triangle is DrawError::OutOfRange, the ones before it drawn.
    let big = I16F16::from_bits(i32::MAX);
    let positions = [
        [I16F16::ZERO; 3],
        [I16F16::ONE, I16F16::ZERO, I16F16::ZERO],
        [big; 3],
    ];
    let small = [
        [I16F16::ZERO; 3],
        [I16F16::ONE, I16F16::ZERO, I16F16::ZERO],
        [I16F16::ZERO, I16F16::ONE, I16F16::ZERO],
    ];
    let all: Vec<[I16F16; 3]> = small.iter().chain(&positions).copied().collect();
    let mesh = CoreMesh::new(&all, None, &[[0, 1, 2], [3, 4, 5]]).unwrap();
    let s = I32F32::from_num(65536);
    let z = I32F32::ZERO;
    let model = Affine::from_rows([[s, z, z, z], [z, s, z, z], [z, z, s, I32F32::from_num(-10)]]);
    let (camera, lights) = core_camera_and_lights();
    let draw = MeshDraw {
        mesh,
        model,
        material: core_material(8),
        method: Method::Flat,
        cull: CoreCull::None,
    };
    let mut px = vec![RgbaZ::cleared(Rgba::BLACK); 32 * 24];
    let mut frame = FrameBuf::new(&mut px, 32, 24).unwrap();
    let r = draw_mesh(
        &Rasterizer::<Exact, 4>::new(),
        &mut frame,
        &camera,
        &lights,
        &draw,
    );
    assert_eq!(r, Err(DrawError::OutOfRange { triangle: 1 }));
    // Entries near 2^31 map every vertex out of I32F32: the first
    // triangle is OutOfRange.
    let huge = I32F32::from_bits(i64::MAX);
    let model = Affine::from_rows([[huge, z, z, huge], [z, huge, z, huge], [z, z, huge, huge]]);
    let draw = MeshDraw { model, ..draw };
    let r = draw_mesh(
        &Rasterizer::<Exact, 4>::new(),
        &mut frame,
        &camera,
        &lights,
        &draw,
    );
    assert_eq!(r, Err(DrawError::OutOfRange { triangle: 0 }));
    // A composed model-view beyond I32F32 is refused before drawing.
    let two = I32F32::from_num(2);
    let view = Affine::from_rows([[two, z, z, z], [z, two, z, z], [z, z, two, z]]);
    let camera = CoreCamera { view, ..camera };
    let r = draw_mesh(
        &Rasterizer::<Exact, 4>::new(),
        &mut frame,
        &camera,
        &lights,
        &draw,
    );
    assert_eq!(r, Err(DrawError::Camera(CameraError::OutOfRange)));
}

// ---------------------------------------------------------------- depth

#[test]
fn near_plane_crossings_with_w_tending_to_zero() {
    // One vertex in front of the camera, two at or behind it: w at the
    // hidden vertices is 2^-k below 0, exactly 0, or 2^-k above 0 (in
    // front of the eye but behind the near plane).
    let near = 0.5;
    for k in [1, 8, 16, 24, 31] {
        let e = (-f64::from(k)).exp2();
        for wz in [e, 0.0, -e] {
            for shading in METHODS {
                let p = vec![
                    DVec3::new(0.0, -0.3, -4.0),
                    DVec3::new(-1.0, -0.5, wz),
                    DVec3::new(1.0, 0.4, wz),
                ];
                let n = vec![
                    DVec3::Z,
                    DVec3::new(0.0, 0.6, 0.8),
                    DVec3::new(0.6, 0.0, 0.8),
                ];
                let s = one(
                    48,
                    32,
                    perspective(near, 50.0),
                    vec![sun(), lamp(DVec3::new(0.0, 1.0, -1.0), [1.0, 0.5, 0.0])],
                    mesh(p, n, vec![[0, 1, 2]], shading, 20),
                );
                let (c, _) = check(&format!("w 2^-{k} z {wz:e} {shading:?}"), &s);
                // Behind the near plane (z = -0.5 is on it, inside).
                assert_eq!(c.stats.clipped, usize::from(wz > -near));
                assert!(c.covered > 0);
            }
        }
    }
}

#[test]
fn near_close_to_far_and_far_over_near_up_to_100000() {
    // (near, far, depth of the triangle's vertices)
    let ranges: [(f64, f64, [f64; 3]); 7] = [
        (
            1.0,
            1.0 + (-20f64).exp2(),
            [
                1.0 + (-22f64).exp2(),
                1.0 + (-21f64).exp2(),
                1.0 + 3.0 * (-22f64).exp2(),
            ],
        ),
        (1.0, 1.001, [1.0002, 1.0005, 1.0009]),
        (0.01, 1000.0, [0.02, 10.0, 900.0]),
        (1.0, 100_000.0, [1.5, 1000.0, 90_000.0]),
        (0.001, 100.0, [0.002, 1.0, 99.0]),
        (1.0, 100_000.0, [2.0, 2.0, 99_999.0]),
        // Across the far plane, which is not clipped: Z saturates at 65535.
        (1.0, 10.0, [2.0, 5.0, 30.0]),
    ];
    for (near, far, d) in ranges {
        for shading in METHODS {
            // A triangle across the view, its vertices at the given depths,
            // scaled with depth so each stays on screen.
            let p = vec![
                DVec3::new(-0.4 * d[0], -0.3 * d[0], -d[0]) / 4.0,
                DVec3::new(0.5 * d[1], -0.2 * d[1], -d[1]) / 4.0,
                DVec3::new(0.0, 0.4 * d[2], -d[2]) / 4.0,
            ];
            let n = TILTED.to_vec();
            // A quarter of the size and a model scaling by 4, so that
            // depths to 10^5 fit I16F16.
            let mut tri = mesh(p, n, vec![[0, 1, 2]], shading, 4);
            tri.model = glam::DMat4::from_scale(DVec3::splat(4.0));
            let s = one(64, 48, perspective(near, far), vec![sun()], tri);
            let (c, _) = check(&format!("near {near} far {far} {shading:?}"), &s);
            assert!(c.covered > 100, "{}", c.covered);
        }
    }
}

#[test]
fn depth_ranges_beyond_i32f32_are_camera_errors() {
    let persp = |near: I32F32, far: I32F32| CoreProjection::Perspective {
        focal: I32F32::ONE,
        near,
        far,
    };
    // far = near + 2^-32: a = -(f + n) / (f - n) is about 2^33.
    let n = I32F32::ONE;
    assert_eq!(
        persp(n, n + I32F32::DELTA).clip_map(8, 8),
        Err(CameraError::OutOfRange)
    );
    assert_eq!(persp(n, n).clip_map(8, 8), Err(CameraError::DepthRange));
    assert_eq!(
        persp(I32F32::ZERO, n).clip_map(8, 8),
        Err(CameraError::DepthRange)
    );
    assert_eq!(persp(-n, n).clip_map(8, 8), Err(CameraError::DepthRange));
    // The largest far over the smallest near still maps.
    assert!(persp(I32F32::DELTA, I32F32::MAX).clip_map(8, 8).is_ok());
}

// ---------------------------------------------------------------- normals

#[test]
fn zero_tiny_and_opposite_normals() {
    let p = vec![
        DVec3::new(-2.0, -1.5, -5.0),
        DVec3::new(2.0, -1.0, -5.5),
        DVec3::new(0.0, 1.8, -4.5),
    ];
    let tiny = (-30f64).exp2();
    let cases: [(&str, [DVec3; 3]); 5] = [
        ("zero", [DVec3::ZERO; 3]),
        ("one zero", [DVec3::ZERO, DVec3::Z, DVec3::Y]),
        (
            "tiny",
            [
                DVec3::new(0.0, 0.0, tiny),
                DVec3::new(tiny, 0.0, tiny),
                DVec3::new(0.0, tiny, 0.0),
            ],
        ),
        ("opposite", [DVec3::Z, DVec3::NEG_Z, DVec3::Z]),
        (
            "almost opposite",
            [
                DVec3::new(0.0, 0.001, 1.0),
                DVec3::new(0.0, 0.0, -1.0),
                DVec3::new(0.001, 0.0, -1.0),
            ],
        ),
    ];
    for (name, n) in cases {
        for shading in METHODS {
            let s = one(
                48,
                32,
                perspective(1.0, 20.0),
                vec![sun(), lamp(DVec3::new(0.5, 0.5, -3.0), [1.0, 0.0, 0.2])],
                mesh(p.clone(), n.to_vec(), vec![[0, 1, 2]], shading, 50),
            );
            let (c, _) = check(&format!("{name} normals {shading:?}"), &s);
            assert!(c.covered > 100, "{}", c.covered);
        }
    }
}

#[test]
fn averages_that_cancel_and_normals_across_opposite_directions() {
    // A strip of quads whose vertex normals turn from +z through the
    // screen plane to almost -z: Phong interpolates across directions
    // 180 degrees apart less 2^-k, so the interpolated normal passes
    // within 2^-k of zero inside a triangle.
    for k in [1, 4, 10, 20, 28] {
        let e = (-f64::from(k)).exp2();
        for shading in [Shading::Gouraud, Shading::Phong] {
            let p = vec![
                DVec3::new(-2.0, -1.0, -5.0),
                DVec3::new(2.0, -1.0, -5.0),
                DVec3::new(-2.0, 1.0, -5.0),
                DVec3::new(2.0, 1.0, -5.0),
            ];
            let a = DVec3::new(e, 0.0, 1.0).normalize();
            let b = DVec3::new(e, 0.0, -1.0).normalize();
            let n = vec![a, b, a, b];
            let s = one(
                48,
                32,
                perspective(1.0, 20.0),
                vec![
                    sun(),
                    Light::Directional {
                        direction: DVec3::new(1.0, 0.0, -0.2),
                        color: DVec3::ONE,
                    },
                ],
                mesh(p, n, vec![[0, 1, 2], [1, 3, 2]], shading, 200),
            );
            let (c, _) = check(&format!("opposite 2^-{k} {shading:?}"), &s);
            assert!(c.covered > 200, "{}", c.covered);
        }
    }
}

// ---------------------------------------------------------------- lighting

/// A quad facing the camera at depth 4, two triangles.
fn quad(shading: Shading, m: fixel_host_tests::oracle3d::Material) -> Mesh {
    let p = vec![
        DVec3::new(-2.0, -1.5, -4.0),
        DVec3::new(2.0, -1.5, -4.0),
        DVec3::new(-2.0, 1.5, -4.0),
        DVec3::new(2.0, 1.5, -4.0),
    ];
    let n = vec![
        DVec3::Z,
        DVec3::new(0.2, 0.1, 0.97).normalize(),
        DVec3::new(-0.1, 0.3, 0.95).normalize(),
        DVec3::Z,
    ];
    Mesh::new(p, n, vec![[0, 1, 2], [1, 3, 2]], m, shading, Cull::Back)
}

#[test]
fn exponents_zero_one_and_the_maximum() {
    for nexp in [0, 1, 2, MAX_EXPONENT - 1, MAX_EXPONENT] {
        for shading in METHODS {
            let m = material(0.1, 0.5, 1.0, nexp, DVec3::new(0.4, 0.6, 0.9));
            let s = one(
                48,
                32,
                perspective(1.0, 20.0),
                vec![
                    Light::Directional {
                        direction: DVec3::new(0.0, 0.0, -1.0),
                        color: DVec3::ONE,
                    },
                    lamp(DVec3::new(0.3, 0.2, -1.0), [1.0, 0.0, 0.0]),
                ],
                quad(shading, m),
            );
            check(&format!("n = {nexp} {shading:?}"), &s);
        }
    }
}

#[test]
fn lights_on_the_surface() {
    // A point light 2^-k in front of the quad, and one exactly on it
    // (at a vertex and inside a triangle): d tends to zero.
    let lamps = [
        DVec3::new(0.3, 0.2, -4.0 + 0.25),
        DVec3::new(0.3, 0.2, -4.0 + (-8f64).exp2()),
        DVec3::new(0.3, 0.2, -4.0 + (-16f64).exp2()),
        DVec3::new(0.3, 0.2, -4.0),
        DVec3::new(-2.0, -1.5, -4.0),
    ];
    for at in lamps {
        for shading in METHODS {
            let m = material(0.1, 0.7, 0.6, 30, DVec3::new(0.8, 0.6, 0.4));
            let s = one(
                48,
                32,
                perspective(1.0, 20.0),
                vec![lamp(at, [1.0, 0.0, 0.0]), lamp(at, [0.0, 0.0, 0.0])],
                quad(shading, m),
            );
            check(&format!("light at {at} {shading:?}"), &s);
        }
    }
}

#[test]
fn zero_and_huge_attenuation_and_saturating_intensities() {
    let near = DVec3::new(0.5, 0.3, -2.0);
    let max_c = 32768.0 - (-16f64).exp2();
    let cases: [(&str, Vec<Light>, f64); 5] = [
        ("zero attenuation", vec![lamp(near, [0.0, 0.0, 0.0])], 0.2),
        (
            "huge attenuation",
            vec![lamp(near, [max_c, max_c, max_c])],
            0.2,
        ),
        ("huge linear only", vec![lamp(near, [0.0, max_c, 0.0])], 0.2),
        (
            "saturating",
            vec![
                Light::Directional {
                    direction: DVec3::NEG_Z,
                    color: DVec3::splat(255.0),
                },
                Light::Point {
                    position: near,
                    color: DVec3::splat(255.99),
                    attenuation: [0.0, 0.0, 1.0],
                },
            ],
            255.0,
        ),
        (
            "one channel saturated",
            vec![Light::Directional {
                direction: DVec3::new(0.1, 0.0, -1.0),
                color: DVec3::new(200.0, 0.5, 0.0),
            }],
            0.0,
        ),
    ];
    for (name, lights, ambient) in cases {
        for shading in METHODS {
            let m = material(0.4, 0.7, 0.8, 12, DVec3::new(0.8, 0.6, 0.4));
            let mut sc = scene(48, 32, perspective(1.0, 20.0), lights.clone());
            sc.ambient = DVec3::splat(ambient);
            let s = Scene3d::new(sc, vec![quad(shading, m)]);
            check(&format!("{name} {shading:?}"), &s);
        }
    }
}

#[test]
fn the_full_capacity_of_lights() {
    // LIGHTS lights of every kind, bright enough to add up past 1 in
    // places; one more is LightError::TooManyLights.
    let lights: Vec<Light> = (0..LIGHTS)
        .map(|i| {
            let a = i as f64 * 0.7;
            if i % 2 == 0 {
                Light::Directional {
                    direction: DVec3::new(a.cos(), a.sin(), -2.0),
                    color: DVec3::new(0.3, 0.25, 0.2),
                }
            } else {
                lamp(DVec3::new(a.cos(), a.sin(), -3.0), [1.0, 0.1, 0.3])
            }
        })
        .collect();
    assert_eq!(lights.len(), LIGHTS);
    for shading in METHODS {
        let m = material(0.1, 0.6, 0.5, 40, DVec3::new(0.8, 0.6, 0.4));
        let s = one(
            48,
            32,
            perspective(1.0, 20.0),
            lights.clone(),
            quad(shading, m),
        );
        check(&format!("{LIGHTS} lights {shading:?}"), &s);
    }
    let mut more = lights.clone();
    more.push(sun());
    let s = Scene3d::new(scene(48, 32, perspective(1.0, 20.0), more), vec![]);
    let camera = s.camera().unwrap();
    assert_eq!(s.lights(&camera), Err(LightError::TooManyLights));
}

// ---------------------------------------------------------------- errors

fn core_material(n: u32) -> CoreMaterial {
    let h = I16F16::from_num(0.5);
    CoreMaterial {
        ka: h,
        kd: h,
        ks: h,
        n,
        ambient_color: [h; 3],
        diffuse_color: [h; 3],
        specular_color: [h; 3],
        alpha: 255,
    }
}

fn core_camera_and_lights() -> (CoreCamera, Lights<2>) {
    let camera = CoreCamera {
        view: Affine::IDENTITY,
        projection: CoreProjection::Perspective {
            focal: I32F32::ONE,
            near: I32F32::ONE,
            far: I32F32::from_num(100),
        },
    };
    let sun = CoreLight::Directional {
        direction: [0, 0, -1].map(I32F32::from_num),
        color: [I16F16::ONE; 3],
    };
    let lights = Lights::<2>::new(
        [I16F16::ZERO; 3],
        &[sun],
        CoreViewer::Infinite,
        &camera.view,
    )
    .unwrap();
    (camera, lights)
}

#[test]
fn every_range_limit_is_a_typed_error() {
    let o = I16F16::ONE;
    let id = Affine::IDENTITY;
    let sun = |color: [I16F16; 3]| CoreLight::Directional {
        direction: [0, 0, -1].map(I32F32::from_num),
        color,
    };
    let ok = Lights::<2>::new([o; 3], &[sun([o; 3])], CoreViewer::Local, &id).unwrap();
    // Light colors and ambient: [0, 256).
    let c256 = I16F16::from_num(256);
    let below = I16F16::from_bits((256 << 16) - 1);
    assert!(Lights::<2>::new([below; 3], &[sun([below; 3])], CoreViewer::Local, &id).is_ok());
    assert_eq!(
        Lights::<2>::new([o; 3], &[sun([c256, o, o])], CoreViewer::Local, &id),
        Err(LightError::OutOfRange)
    );
    assert_eq!(
        Lights::<2>::new([c256; 3], &[], CoreViewer::Local, &id),
        Err(LightError::OutOfRange)
    );
    assert_eq!(
        Lights::<2>::new([-o, o, o], &[], CoreViewer::Local, &id),
        Err(LightError::OutOfRange)
    );
    // Directions: any nonzero length; zero is ZeroDirection.
    let dir = |d: [i64; 3]| CoreLight::Directional {
        direction: d.map(I32F32::from_bits),
        color: [o; 3],
    };
    assert!(Lights::<2>::new(
        [o; 3],
        &[dir([1, 0, 0]), dir([i64::MAX, i64::MIN, i64::MAX])],
        CoreViewer::Local,
        &id
    )
    .is_ok());
    assert_eq!(
        Lights::<2>::new([o; 3], &[dir([0; 3])], CoreViewer::Local, &id),
        Err(LightError::ZeroDirection)
    );
    // Attenuation: [0, 2^15); negative is OutOfRange.
    let point = |att: [I16F16; 3], position: [I32F32; 3]| CoreLight::Point {
        position,
        color: [o; 3],
        attenuation: att,
    };
    let origin = [I32F32::ZERO; 3];
    assert!(Lights::<2>::new(
        [o; 3],
        &[point([I16F16::MAX; 3], origin)],
        CoreViewer::Local,
        &id
    )
    .is_ok());
    assert_eq!(
        Lights::<2>::new(
            [o; 3],
            &[point([o, -I16F16::DELTA, o], origin)],
            CoreViewer::Local,
            &id
        ),
        Err(LightError::OutOfRange)
    );
    // Positions: any I32F32 that the view keeps in I32F32.
    let far = [I32F32::MAX; 3];
    assert!(Lights::<2>::new([o; 3], &[point([o; 3], far)], CoreViewer::Local, &id).is_ok());
    let shift = Affine::from_rows([
        [I32F32::ONE, I32F32::ZERO, I32F32::ZERO, I32F32::ONE],
        [I32F32::ZERO, I32F32::ONE, I32F32::ZERO, I32F32::ZERO],
        [I32F32::ZERO, I32F32::ZERO, I32F32::ONE, I32F32::ZERO],
    ]);
    assert_eq!(
        Lights::<2>::new([o; 3], &[point([o; 3], far)], CoreViewer::Local, &shift),
        Err(LightError::OutOfRange)
    );
    // Capacity.
    assert_eq!(
        Lights::<2>::new([o; 3], &[sun([o; 3]); 3], CoreViewer::Local, &id),
        Err(LightError::TooManyLights)
    );
    // Material: coefficients and colors in [0, 1], n <= MAX_EXPONENT.
    assert!(ok.shader(&core_material(MAX_EXPONENT)).is_ok());
    assert_eq!(
        ok.shader(&core_material(MAX_EXPONENT + 1)),
        Err(LightError::ExponentTooLarge)
    );
    assert_eq!(
        ok.shader(&core_material(u32::MAX)),
        Err(LightError::ExponentTooLarge)
    );
    let over = I16F16::ONE + I16F16::DELTA;
    assert_eq!(
        ok.shader(&CoreMaterial {
            kd: over,
            ..core_material(1)
        }),
        Err(LightError::OutOfRange)
    );
    assert_eq!(
        ok.shader(&CoreMaterial {
            ks: -I16F16::DELTA,
            ..core_material(1)
        }),
        Err(LightError::OutOfRange)
    );
    assert_eq!(
        ok.shader(&CoreMaterial {
            specular_color: [o, o, over],
            ..core_material(1)
        }),
        Err(LightError::OutOfRange)
    );
    // Meshes: at most 2^16 vertices (u16 indices), indices in range, one
    // normal per position.
    let many = vec![[I16F16::ZERO; 3]; MAX_VERTICES + 1];
    assert_eq!(
        CoreMesh::new(&many, None, &[]),
        Err(MeshError::TooManyVertices {
            count: MAX_VERTICES + 1
        })
    );
    assert!(CoreMesh::new(&many[..MAX_VERTICES], None, &[[u16::MAX, 0, 1]]).is_ok());
    assert_eq!(
        CoreMesh::new(&many[..3], None, &[[0, 1, 3]]),
        Err(MeshError::IndexOutOfRange {
            triangle: 0,
            index: 3
        })
    );
    // The first bad index in mesh order, not the largest.
    assert_eq!(
        CoreMesh::new(&many[..3], None, &[[0, 1, 2], [0, 4, 1], [9, 0, 0]]),
        Err(MeshError::IndexOutOfRange {
            triangle: 1,
            index: 4
        })
    );
    let normals = [[I2F30::ZERO; 3]; 2];
    assert_eq!(
        CoreMesh::new(&many[..3], Some(&normals), &[]),
        Err(MeshError::NormalCount {
            positions: 3,
            normals: 2
        })
    );
    // Targets: at most 2 GUARD_BAND pixels a side, for the rasterizer and
    // the pipeline; a zero-sized one draws nothing.
    let (camera, lights) = core_camera_and_lights();
    let tri = [
        [I16F16::ZERO, I16F16::ZERO, -o],
        [o, I16F16::ZERO, -o],
        [I16F16::ZERO, o, -o],
    ];
    let mesh = CoreMesh::new(&tri, None, &[[0, 1, 2]]).unwrap();
    let draw = MeshDraw {
        mesh,
        model: id,
        material: core_material(8),
        method: Method::Flat,
        cull: CoreCull::None,
    };
    for (w, h, want) in [(2049u16, 1u16, false), (1, 2049, false), (2048, 2048, true)] {
        let mut px = vec![RgbaZ::cleared(Rgba::BLACK); usize::from(w) * usize::from(h)];
        let mut frame = FrameBuf::new(&mut px, w, h).unwrap();
        let r = draw_mesh(
            &Rasterizer::<Fast, 4>::new(),
            &mut frame,
            &camera,
            &lights,
            &draw,
        );
        if want {
            assert!(r.is_ok(), "{w} x {h}");
        } else {
            assert_eq!(
                r,
                Err(DrawError::Raster(RasterError::TargetTooLarge)),
                "{w} x {h}"
            );
        }
    }
    let mut px = vec![RgbaZ::cleared(Rgba::BLACK); 8];
    let mut frame = FrameBuf::new(&mut px[..0], 0, 8).unwrap();
    assert_eq!(
        draw_mesh(
            &Rasterizer::<Fast, 4>::new(),
            &mut frame,
            &camera,
            &lights,
            &draw
        )
        .map(|s| s.drawn),
        Ok(0)
    );
    // The vertex cache and the row bins: one entry a vertex, a triangle.
    let raster = Rasterizer::<Fast, 4>::new();
    let mut frame = FrameBuf::new(&mut px, 4, 2).unwrap();
    assert_eq!(
        draw_mesh_cached(&raster, &mut frame, &camera, &lights, &draw, &mut []),
        Err(DrawError::CacheTooSmall { needed: 3 })
    );
    let pass = MeshPass::new(&raster, &camera, &lights, &draw, 4, 2).unwrap();
    assert_eq!(
        pass.bin(&mut []),
        Err(DrawError::BinsTooSmall { needed: 1 })
    );
    // Gouraud and Phong need normals.
    let gouraud = MeshDraw {
        method: Method::Gouraud,
        ..draw
    };
    let mut frame = FrameBuf::new(&mut px, 4, 2).unwrap();
    assert_eq!(
        draw_mesh(
            &Rasterizer::<Fast, 4>::new(),
            &mut frame,
            &camera,
            &lights,
            &gouraud
        ),
        Err(DrawError::MissingNormals)
    );
    // Screen space: snapped vertices within the guard band, half-open.
    let v = |x: f64, y: f64| {
        ScreenVertex::new(
            I16F16::from_num(x),
            I16F16::from_num(y),
            10,
            Rgba::new(255, 255, 255, 255),
        )
    };
    let mut px = vec![RgbaZ::cleared(Rgba::BLACK); 64];
    let mut frame = FrameBuf::new(&mut px, 8, 8).unwrap();
    let r = Rasterizer::<Exact, 4>::new();
    let edge = 4.0 + 1024.0 - 1.0 / 16.0;
    assert_eq!(
        r.draw(
            &mut frame,
            &[v(0.0, 0.0), v(edge, 0.0), v(0.0, edge)],
            Shading2d::Gouraud
        ),
        Ok(())
    );
    assert_eq!(
        r.draw(
            &mut frame,
            &[v(0.0, 0.0), v(edge + 1.0 / 16.0, 0.0), v(0.0, 3.0)],
            Shading2d::Gouraud
        ),
        Err(RasterError::OutsideGuardBand)
    );
    assert_eq!(
        r.draw(
            &mut frame,
            &[v(4.0 - 1024.0 - 1.0 / 16.0, 0.0), v(3.0, 0.0), v(0.0, 3.0)],
            Shading2d::Gouraud
        ),
        Err(RasterError::OutsideGuardBand)
    );
    // Cameras.
    let ortho = CoreProjection::Orthographic {
        height: I32F32::ZERO,
        near: I32F32::ZERO,
        far: I32F32::ONE,
    };
    assert_eq!(ortho.clip_map(4, 4), Err(CameraError::NotPositive));
    let persp = CoreProjection::Perspective {
        focal: -I32F32::DELTA,
        near: I32F32::ONE,
        far: I32F32::MAX,
    };
    assert_eq!(persp.clip_map(4, 4), Err(CameraError::NotPositive));
}
