//! The fixed scenes: the benchmark sphere that fixel is compared with other
//! renderers on, and the 3D example scene of the contract.

use glam::{DMat4, DVec3};

use super::sphere::uv_sphere;
use super::{material, Scene3d};
use crate::oracle3d::{Camera, Cull, Light, Material, Mesh, Projection, Scene, Shading, Viewer};

/// The camera both scenes share: from `(0, 0, 4)` towards the origin, y
/// up, `gluPerspective(45, 4 / 3, 1, 10)`.
fn camera() -> Camera {
    Camera {
        eye: DVec3::new(0.0, 0.0, 4.0),
        target: DVec3::ZERO,
        up: DVec3::Y,
        projection: Projection::Perspective {
            fov_y_deg: 45.0,
            near: 1.0,
            far: 10.0,
        },
    }
}

/// The benchmark sphere: a UV sphere of 32 slices and 16 stacks (960
/// triangles, radius 1, at the origin), 320 x 240, seen from `(0, 0, 4)`
/// with a 45-degree field of view, one white directional light travelling
/// along `(-1, -1, -1)`, ambient + diffuse + specular with `n = 32`, an
/// infinite viewer, back faces culled, an orange material; shaded with
/// `shading` (the benchmarks' default is Gouraud).
///
/// It is not the reference scene of `examples/scenes/reference-*.json`
/// (the same sphere and camera, a local viewer and a teal material), which
/// the firmware draws and the Cortex-M counts are taken on.
pub fn benchmark_sphere(shading: Shading) -> Scene3d {
    let scene = Scene {
        width: 320,
        height: 240,
        subpixel_bits: 4,
        camera: camera(),
        ambient: DVec3::ONE,
        lights: vec![Light::Directional {
            direction: DVec3::new(-1.0, -1.0, -1.0),
            color: DVec3::ONE,
        }],
        viewer: Viewer::Infinite,
    };
    let m = material(0.2, 0.7, 0.5, 32, DVec3::new(0.9, 0.3, 0.2));
    Scene3d::new(scene, vec![uv_sphere(1.0, 16, 32, m, shading)])
}

/// the contract's 3D example: a red sphere (16 stacks, 32 slices) shaded
/// Phong and one Gouraud triangle, under a directional and a point light,
/// local viewer, 320 x 240.
pub fn design_scene() -> Scene3d {
    let scene = Scene {
        width: 320,
        height: 240,
        subpixel_bits: 4,
        camera: camera(),
        ambient: DVec3::ONE,
        lights: vec![
            Light::Directional {
                direction: DVec3::new(-1.0, -1.0, -1.0),
                color: DVec3::ONE,
            },
            Light::Point {
                position: DVec3::new(2.0, 2.0, 2.0),
                color: DVec3::ONE,
                attenuation: [1.0, 0.1, 0.01],
            },
        ],
        viewer: Viewer::Local,
    };
    let red = Material {
        ka: 0.2,
        kd: 0.7,
        ks: 0.5,
        n: 32,
        ambient_color: DVec3::X,
        diffuse_color: DVec3::X,
        specular_color: DVec3::ONE,
        alpha: 1.0,
    };
    let sphere = uv_sphere(1.0, 16, 32, red, Shading::Phong);
    let mut triangle = Mesh::new(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y],
        vec![DVec3::Z; 3],
        vec![[0, 1, 2]],
        red,
        Shading::Gouraud,
        Cull::None,
    );
    triangle.model = DMat4::IDENTITY;
    Scene3d::new(scene, vec![sphere, triangle])
}
