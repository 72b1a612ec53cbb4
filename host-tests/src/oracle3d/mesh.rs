//! Meshes: indexed triangles with per-vertex normals, a material, a shading
//! method and a culling rule.

use glam::{DMat4, DVec3};

use super::light::Material;

/// How a mesh is shaded (ARCHITECTURE.md, "Illumination").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shading {
    /// One face normal per triangle (the normalized cross product of its
    /// view-space edges), lit once at the centroid.
    Flat,
    /// The model evaluated and clamped at each vertex, the intensities
    /// interpolated in screen space.
    Gouraud,
    /// The unnormalized normal and the view-space position interpolated in
    /// screen space, the normal renormalized, the model evaluated per sample.
    Phong,
}

/// Which faces are dropped. Front faces are counter-clockwise as seen by the
/// camera.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cull {
    /// Drop back faces.
    Back,
    /// Drop front faces.
    Front,
    /// Draw both.
    None,
}

/// A triangle mesh in model space.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// One normal per position (unit length in model space).
    pub normals: Vec<DVec3>,
    /// Triangles as index triples into `positions` and `normals`.
    pub indices: Vec<[u32; 3]>,
    /// Model-to-world transform (identity when the scene gives none).
    pub model: DMat4,
    /// The material.
    pub material: Material,
    /// The shading method.
    pub shading: Shading,
    /// The culling rule.
    pub cull: Cull,
}

impl Mesh {
    /// A mesh with the identity model transform.
    ///
    /// # Panics
    ///
    /// If `normals` and `positions` differ in length or an index is out of
    /// range.
    pub fn new(
        positions: Vec<DVec3>,
        normals: Vec<DVec3>,
        indices: Vec<[u32; 3]>,
        material: Material,
        shading: Shading,
        cull: Cull,
    ) -> Self {
        assert_eq!(positions.len(), normals.len(), "one normal per position");
        for t in &indices {
            for &i in t {
                assert!((i as usize) < positions.len(), "index {i} out of range");
            }
        }
        Self {
            positions,
            normals,
            indices,
            model: DMat4::IDENTITY,
            material,
            shading,
            cull,
        }
    }
}
