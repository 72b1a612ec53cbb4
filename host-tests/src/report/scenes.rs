//! The report's fixed scene set, each drawn in every shading method.

use glam::DVec3;

use crate::oracle3d::{Cull, Light, Mesh, Scene, Shading, Viewer};
use crate::scene3d::{benchmark_sphere, design_scene, material, uv_sphere, Scene3d};

/// The report's scenes, by name, each with all its meshes shaded with
/// `method`:
///
/// - `benchmark sphere`: the benchmark sphere (960-triangle UV sphere, 320 x 240,
///   orange, infinite viewer: not the scene files' teal reference scene);
/// - `design`: the contract's 3D example (a sphere and a triangle, a point
///   light, local viewer);
/// - `highlight`: the benchmark sphere with `n = 1024` and `ks = 1`, a
///   highlight a few pixels wide;
/// - `small`: a UV sphere of 64 x 128 (16,128 triangles), most of a pixel
///   or two each;
/// - `large`: two triangles filling most of the screen, normals fanned out
///   like a curved surface's, under a point light;
/// - `tri100`: a wall of 768 triangles of 100 pixels each (the figure of
///   merit's triangles).
pub fn scene_set(method: Shading) -> Vec<(&'static str, Scene3d)> {
    vec![
        ("benchmark sphere", benchmark_sphere(method)),
        ("design", shaded(design_scene(), method)),
        ("highlight", highlight(method)),
        ("small", small_triangles(method)),
        ("large", large_triangles(method)),
        ("tri100", triangles_of_100(method)),
    ]
}

/// `s` with every mesh shaded with `method`.
fn shaded(mut s: Scene3d, method: Shading) -> Scene3d {
    for m in &mut s.meshes {
        m.mesh.shading = method;
    }
    s
}

/// The benchmark sphere's camera and light with another sphere: `stacks x slices`, material
/// `(ks, n)`.
fn sphere_scene(method: Shading, stacks: u32, slices: u32, ks: f64, n: u32) -> Scene3d {
    let base = benchmark_sphere(method);
    let m = material(0.2, 0.7, ks, n, DVec3::new(0.9, 0.3, 0.2));
    Scene3d::new(base.scene, vec![uv_sphere(1.0, stacks, slices, m, method)])
}

fn highlight(method: Shading) -> Scene3d {
    sphere_scene(method, 16, 32, 1.0, 1024)
}

fn small_triangles(method: Shading) -> Scene3d {
    sphere_scene(method, 64, 128, 0.5, 32)
}

/// The benchmark sphere's camera and lights with a point light added.
fn base_scene() -> Scene {
    let mut scene = benchmark_sphere(Shading::Gouraud).scene;
    scene.lights.push(Light::Point {
        position: DVec3::new(0.5, 0.5, 2.0),
        color: DVec3::splat(0.8),
        attenuation: [1.0, 0.2, 0.05],
    });
    scene.viewer = Viewer::Local;
    scene
}

fn large_triangles(method: Shading) -> Scene3d {
    // The view at z = 0 is 3.31 high and 4.42 wide: a quad of 4 x 3.
    let (x, y) = (2.0, 1.5);
    let positions = vec![
        DVec3::new(-x, -y, 0.0),
        DVec3::new(x, -y, 0.0),
        DVec3::new(x, y, 0.0),
        DVec3::new(-x, y, 0.0),
    ];
    let normals = positions
        .iter()
        .map(|p| DVec3::new(p.x * 0.3, p.y * 0.3, 1.0).normalize())
        .collect();
    let m = material(0.2, 0.7, 0.5, 16, DVec3::new(0.3, 0.6, 0.9));
    let quad = Mesh::new(
        positions,
        normals,
        vec![[0, 1, 2], [0, 2, 3]],
        m,
        method,
        Cull::Back,
    );
    Scene3d::new(base_scene(), vec![quad])
}

/// Columns and rows of the `tri100` wall's cells; each cell is two
/// triangles.
pub const WALL: (u32, u32) = (24, 16);

fn triangles_of_100(method: Shading) -> Scene3d {
    // 320 x 240 pixels over 4.418 x 3.314 units at z = 0 (72.4 px a unit):
    // cells of 13.3 x 15 px hold two triangles of 100 px; the wall fills
    // the screen. A gentle bulge in the normals keeps the lighting
    // varying.
    let (cols, rows) = WALL;
    let (w, h) = (4.418, 3.314);
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for j in 0..=rows {
        for i in 0..=cols {
            let x = -w / 2.0 + w * f64::from(i) / f64::from(cols);
            let y = -h / 2.0 + h * f64::from(j) / f64::from(rows);
            positions.push(DVec3::new(x, y, 0.0));
            normals.push(DVec3::new(0.2 * x, 0.2 * y, 1.0).normalize());
        }
    }
    let at = |i: u32, j: u32| j * (cols + 1) + i;
    let mut indices = Vec::new();
    for j in 0..rows {
        for i in 0..cols {
            indices.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            indices.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    let m = material(0.2, 0.7, 0.5, 16, DVec3::new(0.8, 0.8, 0.3));
    let wall = Mesh::new(positions, normals, indices, m, method, Cull::Back);
    Scene3d::new(base_scene(), vec![wall])
}
