//! Inputs the fuzz targets (`fuzz/`) found crashing, each pinned with the
//! exact values the fuzzer gave and the result the contract asks for.

use fixel::camera::{look_at, Projection};
use fixel::fixed::types::{I16F16, I2F30, I32F32};
use fixel::geom::Affine;
use fixel::light::{Lights, Material, Viewer};
use fixel::mesh::Mesh;
use fixel::pipeline::{draw_mesh, Camera, MeshDraw, Method};
use fixel::{Cull, Exact, Fast, FrameBuf, Rasterizer, Rgba, RgbaZ, Target, Z_FAR};

/// `Small(v)` of the pipeline target: `v / 256` in `I32F32`.
fn small(v: i64) -> I32F32 {
    I32F32::from_bits(v << 24)
}

fn grey() -> Material {
    let one = I16F16::ONE;
    Material {
        ka: one,
        kd: I16F16::ZERO,
        ks: I16F16::ZERO,
        n: 1,
        ambient_color: [one; 3],
        diffuse_color: [one; 3],
        specular_color: [one; 3],
        alpha: 255,
    }
}

/// `fuzz/artifacts/pipeline/crash-fc832f9e…`: a perspective whose
/// `2 far near 2^32` lies in `[2^126, 2^127)` overflowed while the clip
/// map rounded `b = 2 f n / (n - f)` (it doubled the numerator).
#[test]
fn clip_map_of_a_far_plane_times_near_plane_near_2_pow_94() {
    let projection = Projection::Perspective {
        focal: I32F32::from_bits(6_872_316_419_625_648_128),
        near: small(24415),
        far: I32F32::from_bits(26_905_712_349_220_865),
    };
    assert!(projection.clip_map(1, 1).is_ok());
    // The whole input: an empty mesh, seen by that camera, into a 0 x 0
    // target (the pass is prepared for 1 x 1).
    let view = look_at(
        [small(24415), small(24415), small(24415)],
        [small(24415), small(24411), small(24415)],
        [I32F32::ZERO, I32F32::ZERO, small(24415)],
    )
    .unwrap();
    let camera = Camera { view, projection };
    let one = I16F16::ONE;
    let lights = Lights::<2>::new([one; 3], &[], Viewer::Local, &view).unwrap();
    let normals: [[I2F30; 3]; 0] = [];
    let mesh = Mesh::new(&[], Some(&normals), &[]).unwrap();
    let material = Material {
        ka: I16F16::ZERO,
        n: 95,
        ambient_color: [I16F16::ZERO, one, one],
        specular_color: [one, I16F16::ZERO, one],
        alpha: 95,
        ..grey()
    };
    let draw = MeshDraw {
        mesh,
        model: Affine::IDENTITY,
        material: Material {
            kd: one,
            ks: one,
            ..material
        },
        method: Method::Flat,
        cull: Cull::Back,
    };
    let mut frame = FrameBuf::new(&mut [], 0, 0).unwrap();
    let stats = draw_mesh(
        &Rasterizer::<Fast, 4>::new(),
        &mut frame,
        &camera,
        &lights,
        &draw,
    );
    assert_eq!(stats.map(|s| s.drawn), Ok(0));
}

/// The same overflow with round numbers: near 12288 and far 65536 give
/// `2 f n 2^32 = 3 2^126` in raw units, which the old rounding doubled
/// past `i128`; the clip map now holds, and the depth of a plane facing
/// the camera is the contract's within 1.
#[test]
fn depth_with_near_12288_and_far_65536() {
    let (near, far, z) = (12288.0f64, 65536.0f64, -16384.0f64);
    let projection = Projection::Perspective {
        focal: I32F32::ONE,
        near: I32F32::from_num(near),
        far: I32F32::from_num(far),
    };
    assert!(projection.clip_map(32, 24).is_ok());
    let camera = Camera {
        view: Affine::IDENTITY,
        projection,
    };
    let p = |x: f64, y: f64| [x, y, z].map(I16F16::from_num);
    let positions = [p(-8192.0, -8192.0), p(8192.0, -8192.0), p(0.0, 8192.0)];
    let mesh = Mesh::new(&positions, None, &[[0, 1, 2]]).unwrap();
    let lights =
        Lights::<1>::new([I16F16::ONE; 3], &[], Viewer::Infinite, &Affine::IDENTITY).unwrap();
    let draw = MeshDraw {
        mesh,
        model: Affine::IDENTITY,
        material: grey(),
        method: Method::Flat,
        cull: Cull::None,
    };
    let mut pixels = vec![RgbaZ::cleared(Rgba::BLACK); 32 * 24];
    let mut frame = FrameBuf::new(&mut pixels, 32, 24).unwrap();
    let stats = draw_mesh(
        &Rasterizer::<Exact, 4>::new(),
        &mut frame,
        &camera,
        &lights,
        &draw,
    );
    assert_eq!(stats.map(|s| s.drawn), Ok(1));
    // z_ndc = (a z + b) / -z with a = -(f + n) / (f - n), b = -2 f n / (f - n).
    let (a, b) = (
        -(far + near) / (far - near),
        -2.0 * far * near / (far - near),
    );
    let z_ndc = (a * z + b) / -z;
    let expected = ((z_ndc + 1.0) / 2.0 * 65535.0).round();
    let centre = frame.pixel(16, 12).unwrap();
    assert_ne!(centre.z, Z_FAR);
    assert!(
        (f64::from(centre.z) - expected).abs() <= 1.0,
        "depth {} against {expected}",
        centre.z
    );
    assert_eq!(centre.color, Rgba::new(255, 255, 255, 255));
}
