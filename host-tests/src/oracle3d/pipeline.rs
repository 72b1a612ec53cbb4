//! The whole pipeline for one mesh: vertex stage, clipping, screen mapping,
//! shading.

use glam::DVec3;

use super::clip::clip_triangle;
use super::light::{Material, ViewLights};
use super::mesh::Mesh;
use super::scene::Scene;
use super::screen::ScreenVertex;
use super::shade::{shade, Fragment, Shader};
use super::vertex::Transforms;
use crate::oracle::{target_fits, Reject};

/// One triangle ready for the pixel stage: a mesh triangle or a piece of
/// one cut by clipping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    /// Index of the mesh triangle it comes from.
    pub triangle: usize,
    /// Its vertices, in the mesh triangle's winding.
    pub vertices: [ScreenVertex; 3],
    /// Flat shading: the clamped intensity of the mesh triangle (its face
    /// normal lit at its centroid), shared by all its pieces.
    pub flat: DVec3,
}

/// The clamped flat intensity of the triangle with view-space vertices `p`:
/// normal `normalize((p1 - p0) x (p2 - p0))`, lit at `(p0 + p1 + p2) / 3`.
///
/// The normal points towards the viewer for a front face; a back face drawn
/// without culling is lit from behind (no two-sided lighting). A degenerate
/// triangle has a zero normal and gets the ambient term only.
pub fn flat_intensity(lights: &ViewLights, m: &Material, p: [DVec3; 3]) -> DVec3 {
    let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
    lights.intensity(m, n, (p[0] + p[1] + p[2]) / 3.0)
}

/// Every primitive of `mesh` in `scene`, in triangle order, the pieces of
/// one triangle in fan order.
///
/// # Errors
///
/// [`Reject::TargetTooLarge`] when the target does not fit the guard band.
pub fn project(scene: &Scene, mesh: &Mesh) -> Result<Vec<Primitive>, Reject> {
    let cfg = scene.config();
    if !target_fits(&cfg) {
        return Err(Reject::TargetTooLarge);
    }
    let lights = scene.view_lights();
    let tf = Transforms::new(scene, mesh);
    let mut out = Vec::new();
    for (k, idx) in mesh.indices.iter().enumerate() {
        let tri = idx.map(|i| tf.vertex(mesh, &lights, i));
        let flat = flat_intensity(&lights, &mesh.material, tri.map(|v| v.view));
        for piece in clip_triangle(tri, &cfg) {
            out.push(Primitive {
                triangle: k,
                vertices: piece.map(|v| ScreenVertex::new(&v, &cfg)),
                flat,
            });
        }
    }
    Ok(out)
}

/// Every fragment of `mesh` in `scene`, in drawing order (primitive by
/// primitive, each row-major), before any depth test.
///
/// # Errors
///
/// [`Reject::TargetTooLarge`] when the target does not fit the guard band.
pub fn render_mesh(scene: &Scene, mesh: &Mesh) -> Result<Vec<Fragment>, Reject> {
    let cfg = scene.config();
    let lights = scene.view_lights();
    let mut out = Vec::new();
    for prim in project(scene, mesh)? {
        let shader = Shader {
            shading: mesh.shading,
            cull: mesh.cull,
            material: &mesh.material,
            lights: &lights,
            flat: prim.flat,
        };
        // Clipping keeps every snapped vertex inside the guard band.
        let frags = shade(&prim.vertices, &shader, &cfg)
            .expect("guard-band clipping keeps snapped vertices in the band");
        out.extend(frags);
    }
    Ok(out)
}
