//! The vertex stage: model, view and projection transforms, normals to view
//! space, per-vertex lighting for Gouraud.

use glam::{DMat3, DMat4, DVec3, DVec4};

use super::light::ViewLights;
use super::mesh::{Mesh, Shading};
use super::scene::Scene;

/// A vertex after the vertex stage, with everything later stages
/// interpolate. Near-plane and guard-band clipping make new ones by
/// interpolating every field linearly in clip space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex {
    /// Clip-space position `P V M p`.
    pub clip: DVec4,
    /// View-space position `V M p`.
    pub view: DVec3,
    /// View-space normal: unit at mesh vertices, an unnormalized interpolant
    /// at clipped ones.
    pub normal: DVec3,
    /// Gouraud only: the clamped intensity R, G, B in `[0, 1]` (zero for the
    /// other methods).
    pub intensity: DVec3,
}

impl ClipVertex {
    /// `self + t (other - self)`, field by field.
    pub fn lerp(&self, other: &Self, t: f64) -> Self {
        Self {
            clip: self.clip.lerp(other.clip, t),
            view: self.view.lerp(other.view, t),
            normal: self.normal.lerp(other.normal, t),
            intensity: self.intensity.lerp(other.intensity, t),
        }
    }
}

/// The matrices of one mesh in one scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transforms {
    /// `V M`: model to view space.
    pub model_view: DMat4,
    /// `P`: view to clip space.
    pub projection: DMat4,
    /// The inverse transpose of `V M`'s upper 3 x 3: normals to view space.
    pub normal: DMat3,
}

impl Transforms {
    /// The matrices for `mesh` drawn in `scene`.
    pub fn new(scene: &Scene, mesh: &Mesh) -> Self {
        let model_view = scene.camera.view() * mesh.model;
        Self {
            model_view,
            projection: scene.camera.projection(scene.aspect()),
            normal: DMat3::from_mat4(model_view).inverse().transpose(),
        }
    }

    /// Mesh vertex `i` through the vertex stage; its normal is transformed
    /// and renormalized, and lit when the mesh is Gouraud shaded.
    pub fn vertex(&self, mesh: &Mesh, lights: &ViewLights, i: u32) -> ClipVertex {
        let i = i as usize;
        let view = self.model_view.transform_point3(mesh.positions[i]);
        // A zero normal (or one a singular transform maps to zero) stays
        // zero and is lit by the ambient term only, as in the core.
        let normal = (self.normal * mesh.normals[i]).normalize_or_zero();
        let intensity = match mesh.shading {
            Shading::Gouraud => lights.intensity(&mesh.material, normal, view),
            Shading::Flat | Shading::Phong => DVec3::ZERO,
        };
        ClipVertex {
            clip: self.projection * view.extend(1.0),
            view,
            normal,
            intensity,
        }
    }
}
