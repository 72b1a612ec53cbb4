//! The analysis scenes: a cylinder lit from the side for the Mach bands,
//! a sphere with a highlight for the highlight error, both at 320 x 240
//! and at any tessellation.

use glam::{DMat4, DVec3};

use crate::oracle3d::{Camera, Light, Projection, Scene, Shading, Viewer};
use crate::scene3d::{cylinder, material, uv_sphere, Scene3d};

/// The frame's width.
pub const WIDTH: u16 = 320;
/// The frame's height.
pub const HEIGHT: u16 = 240;

fn scene(eye: DVec3, direction: DVec3, viewer: Viewer) -> Scene {
    Scene {
        width: WIDTH,
        height: HEIGHT,
        subpixel_bits: 4,
        camera: Camera {
            eye,
            target: DVec3::ZERO,
            up: DVec3::Y,
            projection: Projection::Perspective {
                fov_y_deg: 45.0,
                near: 1.0,
                far: 10.0,
            },
        },
        ambient: DVec3::ONE,
        lights: vec![Light::Directional {
            direction,
            color: DVec3::ONE,
        }],
        viewer,
    }
}

/// A grey cylinder of `slices` sectors (radius 1, height 1.6, one stack,
/// turned about y by [`cylinder_turn`]`(slices, turn)`, so that no edge
/// faces the camera squarely),
/// seen from `(0, 0, 3.5)` at eye level, lit by one white directional
/// light along [`FRONT_LIGHT`]; ambient 0.12 and diffuse 0.88, no
/// specular term, so the intensity across it is `cos` of the angle to the
/// light and every slope change on a scanline is an edge's (the light
/// reaches all but the last 19 degrees of the visible side, where the
/// terminator's own slope change lies within the filter's radius of the
/// silhouette).
///
/// At eye level the vertical edges stay vertical on the screen, and along
/// a row Gouraud's intensity is linear within each facet.
pub fn cylinder_scene(slices: u32, shading: Shading, turn: u32) -> Scene3d {
    let s = scene(DVec3::new(0.0, 0.0, 3.5), FRONT_LIGHT, Viewer::Infinite);
    let m = material(0.12, 0.88, 0.0, 1, DVec3::ONE);
    let mut mesh = cylinder(1.0, 1.6, slices, 1, m, shading);
    mesh.model = DMat4::from_rotation_y(cylinder_turn(slices, turn).to_radians());
    Scene3d::new(s, vec![mesh])
}

/// The cylinder's turn about y for orientation `turn`, in degrees: 7, then
/// steps of an eighth of a sector (`360 / (8 slices)`), so that
/// [`TURNS`] turns place its edges at every eighth of a sector.
pub fn cylinder_turn(slices: u32, turn: u32) -> f64 {
    7.0 + 360.0 * f64::from(turn) / f64::from(slices * TURNS)
}

/// The sphere's slices for `stacks`: twice as many, so its quads are
/// about square at the equator.
pub fn sphere_slices(stacks: u32) -> u32 {
    2 * stacks
}

/// How many orientations of the sphere and the cylinder the sweep averages
/// over.
pub const TURNS: u32 = 8;

/// The sphere's rotation for orientation `turn`: about x by
/// `11 + 23.9 turn` degrees, then about y by `17 + 37.3 turn`, so that the
/// highlight falls on a different place of the mesh each time (between
/// vertices, on an edge, near one), never aligned with the grid.
pub fn sphere_turn(turn: u32) -> DMat4 {
    let t = f64::from(turn);
    DMat4::from_rotation_y((17.0 + 37.3 * t).to_radians())
        * DMat4::from_rotation_x((11.0 + 23.9 * t).to_radians())
}

/// A UV sphere of `stacks` stacks and [`sphere_slices`] slices (radius 1,
/// turned by [`sphere_turn`]`(turn)`) seen from `(0, 0, 3.2)`, one white
/// directional light from the upper left, local viewer, exponent `n`. The
/// ambient and diffuse colours have no red and the specular colour is
/// white, so the red channel holds the specular term alone (`k_s = 0.9`).
pub fn sphere_scene(stacks: u32, n: u32, shading: Shading, turn: u32) -> Scene3d {
    let s = scene(
        DVec3::new(0.0, 0.0, 3.2),
        DVec3::new(0.8, -0.9, -1.0),
        Viewer::Local,
    );
    let m = material(0.15, 0.7, 0.9, n, DVec3::new(0.0, 0.4, 0.8));
    let mut mesh = uv_sphere(1.0, stacks, sphere_slices(stacks), m, shading);
    mesh.model = sphere_turn(turn);
    Scene3d::new(s, vec![mesh])
}

/// The direction the light of the Mach-band scenes travels: from the upper
/// left, behind the camera, so that the terminator (where `N . L` crosses
/// 0, a slope change of the true shading that every method draws) lies
/// within the filter's radius of the silhouette.
pub const FRONT_LIGHT: DVec3 = DVec3::new(0.35, -0.3, -1.0);

/// `s` as its Mach bands are measured: every mesh grey (ambient and
/// diffuse colours white) without the specular term (`k_s = 0`), lit by
/// one white directional light along [`FRONT_LIGHT`].
pub fn diffuse(s: &Scene3d) -> Scene3d {
    let meshes = s
        .meshes
        .iter()
        .map(|m| {
            let mut mesh = m.mesh.clone();
            let material = &mut mesh.material;
            material.ks = 0.0;
            material.ambient_color = DVec3::ONE;
            material.diffuse_color = DVec3::ONE;
            mesh
        })
        .collect();
    let mut scene = s.oracle().clone();
    scene.lights = vec![Light::Directional {
        direction: FRONT_LIGHT,
        color: DVec3::ONE,
    }];
    Scene3d::new(scene, meshes)
}

/// `s` with every mesh shaded by `shading`.
pub fn shaded(s: &Scene3d, shading: Shading) -> Scene3d {
    let meshes = s
        .meshes
        .iter()
        .map(|m| {
            let mut mesh = m.mesh.clone();
            mesh.shading = shading;
            mesh
        })
        .collect();
    Scene3d::new(s.oracle().clone(), meshes)
}
