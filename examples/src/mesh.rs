//! Meshes built on the host in `f64` and converted to the core's
//! [`fixel::mesh::Mesh`] formats.
//!
//! - [`uv_sphere`]: a closed UV sphere with shared poles and analytic normals
//!   (the layout of the core's [`fixel::surface::uv_sphere`], which scenes
//!   use; this one is its `f64` reference);
//! - [`averaged_normals`]: area-weighted vertex normals (ARCHITECTURE.md,
//!   "Illumination": for surfaces without an analytic normal);
//! - [`MeshData`]: owned `I16F16` positions, `I2F30` unit normals and `u16`
//!   index triples, lent to the core as a [`Mesh`].

use fixel::fixed::types::{I16F16, I2F30};
use fixel::mesh::{Mesh, MeshError, MAX_VERTICES};

/// A mesh in `f64`: positions, one unit normal per position, and
/// counter-clockwise (seen from the front) index triples.
#[derive(Clone, Debug, PartialEq)]
pub struct F64Mesh {
    /// Vertex positions.
    pub positions: Vec<[f64; 3]>,
    /// One unit normal per position.
    pub normals: Vec<[f64; 3]>,
    /// Index triples into `positions`.
    pub indices: Vec<[u32; 3]>,
}

/// The number of vertices of [`uv_sphere`]: two poles and `stacks - 1`
/// rings of `slices` vertices.
pub fn uv_sphere_vertices(stacks: u32, slices: u32) -> u64 {
    2 + u64::from(stacks.saturating_sub(1)) * u64::from(slices)
}

/// The number of triangles of [`uv_sphere`]: `2 * stacks * slices - 2 *
/// slices` (one triangle, not two, per cell touching a pole).
pub fn uv_sphere_triangles(stacks: u32, slices: u32) -> u64 {
    2 * u64::from(stacks.saturating_sub(1)) * u64::from(slices)
}

/// A closed UV sphere of `stacks` bands (`>= 2`) and `slices` sectors
/// (`>= 3`), the poles on the y axis.
///
/// # Vertex layout
///
/// With the polar angle `theta_i = pi i / stacks` measured from +y and the
/// azimuth `phi_j = 2 pi j / slices` measured from +z towards +x, the unit
/// direction is `d(i, j) = (sin theta sin phi, cos theta, sin theta cos phi)`
/// and the position `center + radius d`:
///
/// - vertex 0 is the north pole `d = (0, 1, 0)`;
/// - vertex `1 + (i - 1) slices + j` is ring `i` (`1..stacks`), sector `j`
///   (`0..slices`); the seam `j = slices` is sector 0 again, not a copy;
/// - the last vertex, `1 + (stacks - 1) slices`, is the south pole.
///
/// Triangles: the north cap (`slices` triangles), then for each band between
/// rings `i` and `i + 1` two triangles a sector, then the south cap; all
/// counter-clockwise as seen from outside. Normals are analytic: `d` itself.
///
/// # Panics
///
/// If `stacks < 2` or `slices < 3` (the scene checks refuse those first).
pub fn uv_sphere(center: [f64; 3], radius: f64, stacks: u32, slices: u32) -> F64Mesh {
    assert!(
        stacks >= 2 && slices >= 3,
        "a sphere needs stacks >= 2 and slices >= 3"
    );
    let mut directions = Vec::with_capacity(uv_sphere_vertices(stacks, slices) as usize);
    directions.push([0.0, 1.0, 0.0]);
    for i in 1..stacks {
        let theta = std::f64::consts::PI * f64::from(i) / f64::from(stacks);
        let (st, ct) = theta.sin_cos();
        for j in 0..slices {
            let phi = std::f64::consts::TAU * f64::from(j) / f64::from(slices);
            let (sp, cp) = phi.sin_cos();
            directions.push([st * sp, ct, st * cp]);
        }
    }
    directions.push([0.0, -1.0, 0.0]);
    let ring = |i: u32, j: u32| 1 + (i - 1) * slices + j % slices;
    let south = 1 + (stacks - 1) * slices;
    let mut indices = Vec::with_capacity(uv_sphere_triangles(stacks, slices) as usize);
    for j in 0..slices {
        indices.push([0, ring(1, j), ring(1, j + 1)]);
    }
    for i in 1..stacks - 1 {
        for j in 0..slices {
            let (a, b) = (ring(i, j), ring(i, j + 1));
            let (c, d) = (ring(i + 1, j), ring(i + 1, j + 1));
            indices.push([a, c, d]);
            indices.push([a, d, b]);
        }
    }
    for j in 0..slices {
        indices.push([south, ring(stacks - 1, j + 1), ring(stacks - 1, j)]);
    }
    let positions = directions
        .iter()
        .map(|d| [0, 1, 2].map(|k| center[k] + radius * d[k]))
        .collect();
    F64Mesh {
        positions,
        normals: directions,
        indices,
    }
}

/// `a - b`.
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a x b`.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a . b`.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `v / |v|`, or `None` when `v` is zero (or not finite).
pub fn normalize(v: [f64; 3]) -> Option<[f64; 3]> {
    let len = dot(v, v).sqrt();
    (len > 0.0 && len.is_finite()).then(|| v.map(|c| c / len))
}

/// One normal per position: the sum of the unnormalized face normals
/// `(p1 - p0) x (p2 - p0)` of the triangles around each vertex (each as long
/// as twice its triangle's area, so the sum is area-weighted), normalized.
/// `None` for a vertex in no triangle or whose faces cancel.
///
/// # Panics
///
/// If an index is out of range.
pub fn averaged_normals(positions: &[[f64; 3]], indices: &[[u32; 3]]) -> Vec<Option<[f64; 3]>> {
    let mut sum = vec![[0.0; 3]; positions.len()];
    for t in indices {
        let p = t.map(|i| positions[i as usize]);
        let face = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        for &i in t {
            let s = &mut sum[i as usize];
            for k in 0..3 {
                s[k] += face[k];
            }
        }
    }
    sum.into_iter().map(normalize).collect()
}

/// A mesh in the core's formats, owned, lent to the core by [`MeshData::mesh`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshData {
    /// Positions, `I16F16` (range `-32768..32768`, resolution `2^-16`).
    pub positions: Vec<[I16F16; 3]>,
    /// One unit normal per position, `I2F30` (range `-2..2`, resolution
    /// `2^-30`).
    pub normals: Vec<[I2F30; 3]>,
    /// Index triples, counter-clockwise seen from the front.
    pub indices: Vec<[u16; 3]>,
}

/// Why an [`F64Mesh`] does not convert to [`MeshData`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ConvertError {
    /// A position coordinate is outside `I16F16` (or not finite).
    Position {
        /// The vertex.
        vertex: usize,
        /// The coordinate, 0 to 2 for x, y, z.
        axis: usize,
        /// Its value.
        value: f64,
    },
    /// A normal is zero or not finite.
    Normal {
        /// The vertex.
        vertex: usize,
    },
    /// The core refuses the mesh.
    Mesh(MeshError),
}

impl std::fmt::Display for ConvertError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::Position {
                vertex,
                axis,
                value,
            } => write!(
                f,
                "vertex {vertex}: {} = {value} is outside the range of positions \
                 (I16F16): -32768 <= {} < 32768",
                AXES[axis], AXES[axis]
            ),
            Self::Normal { vertex } => write!(f, "vertex {vertex}: the normal is zero"),
            Self::Mesh(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ConvertError {}

/// The names of the axes in messages.
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// `round(x 2^30)` as `I2F30`, `x` in `[-1, 1]` (a unit vector's component;
/// rounding excess is clipped to ±1).
fn unit_component(x: f64) -> I2F30 {
    let one = f64::from(1u32 << 30);
    // |x| <= 1 after the clamp: the product is at most 2^30, exact in i32.
    I2F30::from_bits((x.clamp(-1.0, 1.0) * one).round() as i32)
}

/// `round(x 2^16)` as `I16F16`, or `None` outside its range.
pub fn position(x: f64) -> Option<I16F16> {
    let bits = (x * 65536.0).round();
    // Finite and within i32: -2^31 <= bits < 2^31.
    (-2_147_483_648.0..2_147_483_648.0)
        .contains(&bits)
        .then(|| I16F16::from_bits(bits as i32))
}

impl MeshData {
    /// Rounds every position to the nearest `I16F16` and normalizes every
    /// normal to the nearest `I2F30` components.
    ///
    /// # Errors
    ///
    /// A position outside `I16F16`, a zero normal, or what [`Mesh::new`]
    /// refuses (too many vertices, an index out of range); more than
    /// [`MAX_VERTICES`] vertices are refused before any index is narrowed.
    pub fn from_f64(mesh: &F64Mesh) -> Result<Self, ConvertError> {
        if mesh.positions.len() > MAX_VERTICES {
            return Err(ConvertError::Mesh(MeshError::TooManyVertices {
                count: mesh.positions.len(),
            }));
        }
        let positions = mesh
            .positions
            .iter()
            .enumerate()
            .map(|(vertex, p)| {
                let c = |axis: usize| {
                    position(p[axis]).ok_or(ConvertError::Position {
                        vertex,
                        axis,
                        value: p[axis],
                    })
                };
                Ok([c(0)?, c(1)?, c(2)?])
            })
            .collect::<Result<Vec<_>, _>>()?;
        let normals = mesh
            .normals
            .iter()
            .enumerate()
            .map(|(vertex, n)| {
                normalize(*n)
                    .map(|u| u.map(unit_component))
                    .ok_or(ConvertError::Normal { vertex })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let indices = mesh
            .indices
            .iter()
            .enumerate()
            .map(|(triangle, t)| {
                // Any index beyond u16 is beyond MAX_VERTICES, checked above.
                let narrow = |i: u32| {
                    u16::try_from(i).map_err(|_| {
                        ConvertError::Mesh(MeshError::IndexOutOfRange {
                            triangle,
                            index: u16::MAX,
                        })
                    })
                };
                Ok([narrow(t[0])?, narrow(t[1])?, narrow(t[2])?])
            })
            .collect::<Result<Vec<_>, _>>()?;
        let data = Self {
            positions,
            normals,
            indices,
        };
        data.mesh().map_err(ConvertError::Mesh)?;
        Ok(data)
    }

    /// The mesh as the core reads it.
    ///
    /// # Errors
    ///
    /// What [`Mesh::new`] refuses; never for data from [`MeshData::from_f64`].
    pub fn mesh(&self) -> Result<Mesh<'_>, MeshError> {
        Mesh::new(&self.positions, Some(&self.normals), &self.indices)
    }
}
