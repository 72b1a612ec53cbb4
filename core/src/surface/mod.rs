//! Curved surfaces tessellated into indexed triangle meshes, without alloc.
//!
//! Every generator writes into storage the caller provides (a
//! [`MeshBuf`] over three slices, which may be `static` arrays sized by
//! the generator's `const fn` counts), returns the [`Counts`] it wrote, and
//! gives a typed [`SurfaceError`] when the storage is too small or a
//! parameter is out of range; nothing is written then. The written prefix
//! of the slices is what [`crate::mesh::Mesh::new`] takes.
//!
//! Positions are `I16F16` (the mesh format), normals unit `I2F30`, and
//! triangles are counter-clockwise seen from outside (the side the normals
//! point to). Vertices shared by several parts of a surface (seams, poles)
//! are stored once, so the meshes are watertight.

/// How many vertices and triangles a surface has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Counts {
    /// Vertices (positions and normals).
    pub vertices: usize,
    /// Triangles.
    pub triangles: usize,
}

/// Why a surface could not be generated. Nothing is written then.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SurfaceError {
    /// The storage is smaller than the surface needs.
    TooSmall {
        /// What the surface needs.
        needed: Counts,
    },
    /// The surface would have more vertices than a mesh indexes
    /// ([`crate::mesh::MAX_VERTICES`]).
    TooManyVertices {
        /// What the surface needs.
        needed: Counts,
    },
    /// A parameter is out of its documented range; the name says which.
    Parameter(&'static str),
}

impl core::fmt::Display for SurfaceError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::TooSmall { needed } => write!(
                f,
                "the storage holds fewer than {} vertices or {} triangles",
                needed.vertices, needed.triangles
            ),
            Self::TooManyVertices { needed } => {
                write!(
                    f,
                    "{} vertices are more than a mesh indexes",
                    needed.vertices
                )
            }
            Self::Parameter(name) => write!(f, "{name} is out of range"),
        }
    }
}

impl core::error::Error for SurfaceError {}

/// Storage a generator writes into: positions, normals (one a position)
/// and triangles.
#[derive(Debug)]
pub struct MeshBuf<'a> {
    /// Vertex positions.
    pub positions: &'a mut [[fixed::types::I16F16; 3]],
    /// Vertex normals, unit `I2F30`.
    pub normals: &'a mut [[fixed::types::I2F30; 3]],
    /// Triangles as index triples.
    pub indices: &'a mut [[u16; 3]],
}

impl MeshBuf<'_> {
    /// `Ok` when the storage holds `needed` and a mesh can index it.
    ///
    /// # Errors
    ///
    /// [`SurfaceError::TooManyVertices`] or [`SurfaceError::TooSmall`].
    pub fn check(&self, needed: Counts) -> Result<(), SurfaceError> {
        if needed.vertices > crate::mesh::MAX_VERTICES {
            return Err(SurfaceError::TooManyVertices { needed });
        }
        if self.positions.len() < needed.vertices
            || self.normals.len() < needed.vertices
            || self.indices.len() < needed.triangles
        {
            return Err(SurfaceError::TooSmall { needed });
        }
        Ok(())
    }
}

mod average;
pub use average::{average_normals, average_normals_scratch};

mod cone;
mod cylinder;
mod sphere;
mod torus;
pub use cone::{cone, cone_counts};
pub use cylinder::{cylinder, cylinder_counts};
pub use sphere::{uv_sphere, uv_sphere_counts, MAX_LENGTH};
pub use torus::{torus, torus_counts};

mod bezier;
mod teapot;
pub use bezier::{bezier_counts, bezier_mesh, bezier_point, MAX_DENOMINATOR};
pub use teapot::{
    teapot, teapot_counts, TEAPOT_MAX_SEGMENTS, TEAPOT_PARTS, TEAPOT_PATCHES, TEAPOT_POINTS,
};

mod bspline;
pub use bspline::{bspline_counts, bspline_mesh, BsplineWrap};
