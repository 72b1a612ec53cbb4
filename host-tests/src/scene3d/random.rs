//! Seeded random lit scenes: spheres and triangle soups under random
//! cameras, lights and materials, some crossing the near plane or the
//! screen edges, at every subpixel precision the core takes (4 to 8 bits)
//! and on targets up to 1024 x 768 where the guard band allows them.

use glam::{DMat4, DQuat, DVec3};
use rand::Rng;

use super::sphere::uv_sphere;
use super::Scene3d;
use crate::oracle3d::{Camera, Cull, Light, Material, Mesh, Projection, Scene, Shading, Viewer};

const EXPONENTS: [u32; 9] = [1, 2, 5, 16, 32, 100, 256, 500, 1024];

fn unit(rng: &mut impl Rng) -> DVec3 {
    loop {
        let v = DVec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let l = v.length();
        if l > 0.1 && l <= 1.0 {
            return v / l;
        }
    }
}

fn color(rng: &mut impl Rng, lo: f64) -> DVec3 {
    DVec3::new(
        rng.random_range(lo..=1.0),
        rng.random_range(lo..=1.0),
        rng.random_range(lo..=1.0),
    )
}

fn material(rng: &mut impl Rng) -> Material {
    Material {
        ka: rng.random_range(0.0..=0.4),
        kd: rng.random_range(0.0..=1.0),
        ks: if rng.random_bool(0.8) {
            rng.random_range(0.0..=1.0)
        } else {
            0.0
        },
        n: EXPONENTS[rng.random_range(0..EXPONENTS.len())],
        ambient_color: color(rng, 0.0),
        diffuse_color: color(rng, 0.0),
        specular_color: color(rng, 0.3),
        alpha: rng.random_range(0.2..=1.0),
    }
}

fn light(rng: &mut impl Rng) -> Light {
    if rng.random_bool(0.5) {
        Light::Directional {
            direction: unit(rng),
            color: color(rng, 0.2),
        }
    } else {
        let attenuation = if rng.random_bool(0.3) {
            [0.0, 0.0, 0.0]
        } else {
            [
                rng.random_range(0.5..=1.5),
                rng.random_range(0.0..=0.5),
                rng.random_range(0.0..=0.2),
            ]
        };
        Light::Point {
            position: unit(rng) * rng.random_range(0.5..=6.0),
            color: color(rng, 0.2),
            attenuation,
        }
    }
}

/// A random rigid motion with a scale (uniform, or per axis now and then).
fn model(rng: &mut impl Rng, spread: f64) -> DMat4 {
    let rot = DQuat::from_axis_angle(unit(rng), rng.random_range(0.0..std::f64::consts::TAU));
    let scale = if rng.random_bool(0.2) {
        DVec3::new(
            rng.random_range(0.5..=2.0),
            rng.random_range(0.5..=2.0),
            rng.random_range(0.5..=2.0),
        )
    } else {
        DVec3::splat(rng.random_range(0.5..=1.5))
    };
    let t = DVec3::new(
        rng.random_range(-spread..=spread),
        rng.random_range(-spread..=spread),
        rng.random_range(-spread..=spread),
    );
    DMat4::from_scale_rotation_translation(scale, rot, t)
}

/// A soup of `count` random triangles in a cube of half side `size`, with
/// random unit vertex normals.
fn soup(rng: &mut impl Rng, count: usize, size: f64, m: Material, shading: Shading) -> Mesh {
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut indices = Vec::new();
    for t in 0..count {
        let c = DVec3::new(
            rng.random_range(-size..=size),
            rng.random_range(-size..=size),
            rng.random_range(-size..=size),
        );
        let extent = rng.random_range(0.05..=1.0) * size;
        for _ in 0..3 {
            positions.push(c + unit(rng) * extent);
            normals.push(unit(rng));
        }
        let k = 3 * t as u32;
        indices.push([k, k + 1, k + 2]);
    }
    let cull = [Cull::Back, Cull::Front, Cull::None][rng.random_range(0..3)];
    Mesh::new(positions, normals, indices, m, shading, cull)
}

/// A random lit scene whose meshes are all shaded with `shading`.
///
/// The subpixel bits of the random scenes, drawn uniformly from this list:
/// the contract's minimum 4 half the time, each of 5 to 8 an eighth.
pub const SUBPIXEL_BITS: [u32; 8] = [4, 4, 4, 4, 5, 6, 7, 8];

/// The largest target of the random scenes, where the guard band allows
/// it: a target side is at most `2^(15 - S)` pixels (ARCHITECTURE.md,
/// "Guard band"), 2048 at `S = 4`, 1024 at 5, 128 at 8.
pub const LARGEST_TARGET: (u16, u16) = (1024, 768);

/// The largest target side the core takes at `s` subpixel bits.
pub fn largest_side(s: u32) -> u16 {
    1 << (15 - s)
}

/// A random lit scene whose meshes are all shaded with `shading`.
///
/// About a third of the cameras stand close to or inside the geometry, so
/// triangles cross the near plane; soups are large enough now and then to
/// cross the screen edges and the guard band. The subpixel bits come from
/// [`SUBPIXEL_BITS`]; most targets are small (16 to 80 x 12 to 64 pixels),
/// one in 32 is the largest the bits allow up to [`LARGEST_TARGET`], and one
/// in 16 lies between a quarter of that and it.
pub fn random_scene(rng: &mut impl Rng, shading: Shading) -> Scene3d {
    let subpixel_bits = SUBPIXEL_BITS[rng.random_range(0..SUBPIXEL_BITS.len())];
    let side = largest_side(subpixel_bits);
    let (wmax, hmax) = (side.min(LARGEST_TARGET.0), side.min(LARGEST_TARGET.1));
    let (width, height) = match rng.random_range(0..32) {
        0 => (wmax, hmax),
        1 | 2 => (
            rng.random_range(wmax / 4..=wmax),
            rng.random_range(hmax / 4..=hmax),
        ),
        _ => (rng.random_range(16..=80), rng.random_range(12..=64)),
    };
    let close = rng.random_bool(0.3);
    let distance = if close {
        rng.random_range(0.8..=2.5)
    } else {
        rng.random_range(3.0..=8.0)
    };
    let target = DVec3::new(
        rng.random_range(-0.5..=0.5),
        rng.random_range(-0.5..=0.5),
        rng.random_range(-0.5..=0.5),
    );
    let dir = unit(rng);
    let mut up = unit(rng);
    while up.cross(dir).length() < 0.2 {
        up = unit(rng);
    }
    let projection = if rng.random_bool(0.75) {
        let near = rng.random_range(0.2..=1.0);
        Projection::Perspective {
            fov_y_deg: rng.random_range(25.0..=100.0),
            near,
            far: near * rng.random_range(8.0..=100.0),
        }
    } else {
        Projection::Orthographic {
            height: rng.random_range(2.0..=6.0),
            near: rng.random_range(-1.0..=0.5),
            far: rng.random_range(10.0..=20.0),
        }
    };
    let lights = (0..rng.random_range(1..=4)).map(|_| light(rng)).collect();
    let scene = Scene {
        width,
        height,
        subpixel_bits,
        camera: Camera {
            eye: target + dir * distance,
            target,
            up,
            projection,
        },
        ambient: color(rng, 0.0),
        lights,
        viewer: if rng.random_bool(0.5) {
            Viewer::Local
        } else {
            Viewer::Infinite
        },
    };
    let meshes = (0..rng.random_range(1..=3))
        .map(|_| {
            let m = material(rng);
            let mut mesh = if rng.random_bool(0.5) {
                uv_sphere(
                    rng.random_range(0.4..=1.2),
                    rng.random_range(3..=10),
                    rng.random_range(4..=16),
                    m,
                    shading,
                )
            } else {
                let size = if rng.random_bool(0.15) { 30.0 } else { 1.5 };
                let count = rng.random_range(2..=16);
                soup(rng, count, size, m, shading)
            };
            mesh.model = model(rng, 1.0);
            mesh
        })
        .collect();
    Scene3d::new(scene, meshes)
}
