//! The LoG kernel as a surface: its negated weights (the "Mexican hat")
//! as a height field, for the core to draw with Phong shading.

use fixel_host_tests::mach::LogKernel;
use fixel_host_tests::oracle3d::{
    averaged_normals, Camera, Cull, Light, Mesh, Projection, Scene, Shading, Viewer,
};
use fixel_host_tests::scene3d::{material, Scene3d};
use glam::DVec3;

/// The frame's size.
pub const SIZE: (u16, u16) = (320, 240);

/// The distance between neighbouring samples in the scene's units: the
/// 27-sample window spans 2.6.
pub const SPACING: f64 = 0.1;

/// The hat's height at the centre: about a third of the window's side, so
/// that the dip of the ring (13.5% of the centre) still shows.
pub const PEAK: f64 = 0.9;

/// The camera's elevation above the base plane, in degrees.
pub const ELEVATION: f64 = 35.0;

/// The height field of `-kernel` sampled at its `window x window` offsets:
/// vertex `(i, j)` at `x = (i - h) SPACING`, `z = (j - h) SPACING`, height
/// `-w PEAK / max(-w)`, two triangles a cell, counter-clockwise seen from
/// above, with area-averaged vertex normals.
pub fn hat_mesh(kernel: &LogKernel) -> Mesh {
    let n = kernel.window();
    let h = kernel.radius() as isize;
    let top = kernel.weights().iter().fold(0.0f64, |m, w| m.max(-w));
    let scale = PEAK / top;
    let mut positions = Vec::with_capacity(n * n);
    for dy in -h..=h {
        for dx in -h..=h {
            positions.push(DVec3::new(
                dx as f64 * SPACING,
                -kernel.weight(dx, dy) * scale,
                dy as f64 * SPACING,
            ));
        }
    }
    let at = |i: usize, j: usize| u32::try_from(j * n + i).expect("a small grid");
    let mut indices = Vec::with_capacity(2 * (n - 1) * (n - 1));
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            // Seen from above (+y) with x to the right, +z points down the
            // page: (i, j), (i, j + 1), (i + 1, j + 1) turns counter-clockwise.
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
            indices.push([a, c, d]);
            indices.push([a, d, b]);
        }
    }
    let normals = averaged_normals(&positions, &indices);
    let m = material(0.15, 0.75, 0.55, 24, DVec3::new(0.95, 0.6, 0.25));
    Mesh::new(positions, normals, indices, m, Shading::Phong, Cull::None)
}

/// The hat seen from the front at [`ELEVATION`] degrees above its base,
/// lit by one white light from the upper left front, local viewer.
pub fn hat_scene(kernel: &LogKernel) -> Scene3d {
    let e = ELEVATION.to_radians();
    let distance = 3.9;
    let scene = Scene {
        width: SIZE.0,
        height: SIZE.1,
        subpixel_bits: 4,
        camera: Camera {
            eye: DVec3::new(0.0, distance * e.sin(), distance * e.cos()),
            target: DVec3::new(0.0, 0.1, 0.0),
            up: DVec3::Y,
            projection: Projection::Perspective {
                fov_y_deg: 40.0,
                near: 1.0,
                far: 10.0,
            },
        },
        ambient: DVec3::ONE,
        lights: vec![Light::Directional {
            direction: DVec3::new(0.6, -1.0, -0.5),
            color: DVec3::ONE,
        }],
        viewer: Viewer::Local,
    };
    Scene3d::new(scene, vec![hat_mesh(kernel)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hat_peaks_at_the_centre_and_faces_up() {
        let k = LogKernel::classic();
        let m = hat_mesh(&k);
        assert_eq!(m.positions.len(), 27 * 27);
        assert_eq!(m.indices.len(), 2 * 26 * 26);
        let centre = m.positions[13 * 27 + 13];
        assert_eq!((centre.x, centre.z), (0.0, 0.0));
        assert!((centre.y - PEAK).abs() < 1e-12);
        assert!(m.positions.iter().all(|p| p.y <= PEAK + 1e-12));
        for t in &m.indices {
            let p = t.map(|i| m.positions[i as usize]);
            assert!((p[1] - p[0]).cross(p[2] - p[0]).y > 0.0, "{t:?} faces down");
        }
    }
}
