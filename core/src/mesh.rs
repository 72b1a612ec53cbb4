//! Indexed triangle meshes read from slices, so a mesh can live in flash.

use fixed::types::{I16F16, I2F30};

/// The most vertices a mesh may have: indices are `u16`.
pub const MAX_VERTICES: usize = 1 << 16;

/// An indexed triangle mesh borrowed from slices, checked once on creation.
///
/// Positions are model-space `I16F16` (range `-32768..32768`, resolution
/// `2^-16`); normals, when given, one per position, are unit vectors in
/// `I2F30` (range `-2..2`, resolution `2^-30`; the 30 fraction bits are what
/// a specular exponent of 1024 needs). Each index triple names one triangle,
/// counter-clockwise as seen from its front.
///
/// All three slices may be `static` data in flash: nothing is copied.
///
/// ```
/// use fixel::fixed::types::I16F16;
/// use fixel::mesh::{Mesh, MeshError};
///
/// const fn p(x: i32, y: i32, z: i32) -> [I16F16; 3] {
///     [I16F16::from_bits(x << 16), I16F16::from_bits(y << 16), I16F16::from_bits(z << 16)]
/// }
/// static POSITIONS: [[I16F16; 3]; 3] = [p(0, 0, 0), p(1, 0, 0), p(0, 1, 0)];
/// static TRIANGLES: [[u16; 3]; 1] = [[0, 1, 2]];
///
/// let mesh = Mesh::new(&POSITIONS, None, &TRIANGLES)?;
/// assert_eq!(mesh.triangle(0), Some([POSITIONS[0], POSITIONS[1], POSITIONS[2]]));
/// assert_eq!(
///     Mesh::new(&POSITIONS, None, &[[0, 1, 3]]),
///     Err(MeshError::IndexOutOfRange { triangle: 0, index: 3 })
/// );
/// # Ok::<(), MeshError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mesh<'a> {
    positions: &'a [[I16F16; 3]],
    normals: Option<&'a [[I2F30; 3]]>,
    indices: &'a [[u16; 3]],
}

/// Why a mesh was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshError {
    /// More than [`MAX_VERTICES`] positions.
    TooManyVertices {
        /// The number of positions given.
        count: usize,
    },
    /// The normals are not one per position.
    NormalCount {
        /// Positions given.
        positions: usize,
        /// Normals given.
        normals: usize,
    },
    /// A triangle names a vertex that does not exist.
    IndexOutOfRange {
        /// The triangle's position in the index slice.
        triangle: usize,
        /// The index it names.
        index: u16,
    },
}

impl core::fmt::Display for MeshError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::TooManyVertices { count } => {
                write!(f, "{count} vertices, at most {MAX_VERTICES} allowed")
            }
            Self::NormalCount { positions, normals } => {
                write!(f, "{normals} normals for {positions} positions")
            }
            Self::IndexOutOfRange { triangle, index } => {
                write!(
                    f,
                    "triangle {triangle} names vertex {index}, which does not exist"
                )
            }
        }
    }
}

impl core::error::Error for MeshError {}

impl<'a> Mesh<'a> {
    /// A mesh of `positions`, optional per-vertex `normals` and triangles
    /// `indices`, after checking every index once.
    pub fn new(
        positions: &'a [[I16F16; 3]],
        normals: Option<&'a [[I2F30; 3]]>,
        indices: &'a [[u16; 3]],
    ) -> Result<Self, MeshError> {
        if positions.len() > MAX_VERTICES {
            return Err(MeshError::TooManyVertices {
                count: positions.len(),
            });
        }
        if let Some(n) = normals {
            if n.len() != positions.len() {
                return Err(MeshError::NormalCount {
                    positions: positions.len(),
                    normals: n.len(),
                });
            }
        }
        // The largest index first, by one pass of maxima (no branch a
        // triangle; vectorized where the core can): the triangles are
        // searched for the first bad index only when there is one.
        let largest = indices.as_flattened().iter().copied().max();
        if largest.is_some_and(|i| usize::from(i) >= positions.len()) {
            for (triangle, tri) in indices.iter().enumerate() {
                if let Some(&index) = tri.iter().find(|&&i| usize::from(i) >= positions.len()) {
                    return Err(MeshError::IndexOutOfRange { triangle, index });
                }
            }
        }
        Ok(Self {
            positions,
            normals,
            indices,
        })
    }

    /// The vertex positions.
    pub fn positions(&self) -> &'a [[I16F16; 3]] {
        self.positions
    }

    /// The per-vertex unit normals, if given.
    pub fn normals(&self) -> Option<&'a [[I2F30; 3]]> {
        self.normals
    }

    /// The index triples, one per triangle.
    pub fn indices(&self) -> &'a [[u16; 3]] {
        self.indices
    }

    /// The number of triangles.
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// Whether the mesh has no triangles.
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// The positions of triangle `k`, or `None` past the last triangle.
    pub fn triangle(&self, k: usize) -> Option<[[I16F16; 3]; 3]> {
        // Every index was checked against the positions in `new`.
        self.indices
            .get(k)
            .map(|t| t.map(|i| self.positions[usize::from(i)]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const fn p(x: i32) -> [I16F16; 3] {
        [I16F16::from_bits(x << 16), I16F16::ZERO, I16F16::ZERO]
    }

    const UP: [I2F30; 3] = [I2F30::ZERO, I2F30::ZERO, I2F30::from_bits(1 << 30)];

    #[test]
    fn accepts_a_valid_mesh_and_reads_it_back() {
        let pos = [p(0), p(1), p(2), p(3)];
        let normals = [UP; 4];
        let idx = [[0, 1, 2], [2, 1, 3]];
        let mesh = Mesh::new(&pos, Some(&normals), &idx).unwrap();
        assert_eq!(mesh.len(), 2);
        assert!(!mesh.is_empty());
        assert_eq!(mesh.triangle(1), Some([p(2), p(1), p(3)]));
        assert_eq!(mesh.triangle(2), None);
        assert_eq!(mesh.normals(), Some(&normals[..]));
    }

    #[test]
    fn names_the_first_bad_index() {
        let pos = [p(0), p(1), p(2)];
        assert_eq!(
            Mesh::new(&pos, None, &[[0, 1, 2], [2, 3, 0], [9, 0, 1]]),
            Err(MeshError::IndexOutOfRange {
                triangle: 1,
                index: 3
            })
        );
        assert_eq!(
            Mesh::new(&[], None, &[[0, 0, 0]]),
            Err(MeshError::IndexOutOfRange {
                triangle: 0,
                index: 0
            })
        );
        assert_eq!(Mesh::new(&[], None, &[]).map(|m| m.is_empty()), Ok(true));
    }

    #[test]
    fn refuses_normals_that_do_not_match() {
        let pos = [p(0), p(1), p(2)];
        assert_eq!(
            Mesh::new(&pos, Some(&[UP; 2]), &[[0, 1, 2]]),
            Err(MeshError::NormalCount {
                positions: 3,
                normals: 2
            })
        );
    }

    #[test]
    fn refuses_more_vertices_than_u16_indices_reach() {
        static MANY: [[I16F16; 3]; MAX_VERTICES + 1] = [[I16F16::ZERO; 3]; MAX_VERTICES + 1];
        assert_eq!(
            Mesh::new(&MANY, None, &[]),
            Err(MeshError::TooManyVertices {
                count: MAX_VERTICES + 1
            })
        );
        assert!(Mesh::new(&MANY[..MAX_VERTICES], None, &[[65535, 0, 1]]).is_ok());
    }
}
