//! Area-weighted vertex normals of any indexed triangle mesh (ARCHITECTURE.md,
//! "Illumination": where no analytic normal is known).
//!
//! A vertex's normal is the sum of the unnormalized face normals
//! `(p1 - p0) x (p2 - p0)` of the triangles it belongs to (each as long as
//! twice its triangle's area, so the weighting by area is implicit),
//! normalized to a unit `I2F30` vector by [`crate::num::normalize_wide`].
//!
//! # Formats and bounds
//!
//! - Positions are `I16F16` raw `i32`: a coordinate difference lies in
//!   `(-2^32, 2^32)` and is held in an `i64`.
//! - A product of two differences is below `2^64` in magnitude and a cross
//!   product component (the difference of two products) below `2^65`: it is
//!   computed in `i128`, exactly, in units of `2^-32` (square `I16F16`
//!   units).
//! - The sums are `i128`: a slice of `[u16; 3]` triangles has fewer than
//!   `2^61` elements (each is 6 bytes of a `2^64`-byte address space), so a
//!   vertex collects fewer than `2^61` terms below `2^65`: the sum stays
//!   below `2^126 < 2^127`. The sums are exact, so the result does not
//!   depend on the order of the triangles.
//! - The result is within 3 LSB of `I2F30` (`3 * 2^-30`) per component of
//!   the exact normalized sum of the fixed-point face normals (the bound of
//!   [`crate::num::normalize_wide`]).
//!
//! A vertex that belongs to no triangle, or whose face normals cancel
//! exactly (a sum of zero, e.g. only zero-area triangles), gets the zero
//! normal `[0, 0, 0]`, as in the f64 oracle; the lighting then treats it as
//! facing nowhere (no diffuse or specular term).
//!
//! # Two paths
//!
//! [`average_normals_scratch`] is the fast path: one pass over the
//! triangles adds each face normal into a caller-provided accumulator
//! `[[i128; 3]]` of one entry a vertex (48 bytes a vertex: 3 MiB for the
//! largest mesh of 65,536 vertices), then one pass normalizes. Cost
//! `O(V + T)`.
//!
//! [`average_normals`] needs no scratch: for every vertex it walks all
//! triangles and sums the faces that contain it, `O(V T)` cross products
//! (for a 1,000-vertex mesh about 2 million). It is for small meshes or
//! builds that cannot spare the accumulator; both give bit-identical
//! results, since the sums are exact.

use fixed::types::{I16F16, I2F30};

use super::{Counts, SurfaceError};
use crate::num::normalize_wide;

/// Area-weighted unit normals of the mesh `positions`/`indices`, one for
/// each position, written into `out[..positions.len()]`; no scratch
/// storage, `O(V T)` time (see the module docs).
///
/// # Errors
///
/// Nothing is written on error.
/// - [`SurfaceError::Parameter`]`("indices")` when an index is not below
///   `positions.len()`.
/// - [`SurfaceError::TooSmall`] when `out` is shorter than `positions`
///   (`needed.vertices` is `positions.len()`, `needed.triangles` is
///   `indices.len()`).
///
/// ```
/// use fixel::fixed::types::{I16F16, I2F30};
/// use fixel::surface::average_normals;
///
/// let p = |x: i32, y: i32, z: i32| [x, y, z].map(I16F16::from_num);
/// // A unit right triangle in z = 0 and one of area 2 in x = 0: vertex 0's
/// // sum is (4, 0, 1) before normalizing.
/// let positions = [p(0, 0, 0), p(1, 0, 0), p(0, 1, 0), p(0, 2, 0), p(0, 0, 2)];
/// let mut out = [[I2F30::ZERO; 3]; 5];
/// average_normals(&positions, &[[0, 1, 2], [0, 3, 4]], &mut out)?;
/// assert_eq!(out[1], [I2F30::ZERO, I2F30::ZERO, I2F30::ONE]);
/// // (4, 0, 1) / sqrt(17) = (0.97014..., 0, 0.24253...) is 2^-30 times
/// // (1041682577.6, 0, 260420644.4); 3 LSB at most.
/// let want = [1_041_682_578, 0, 260_420_644];
/// for (got, want) in out[0].iter().zip(want) {
///     assert!((got.to_bits() - want).abs() <= 3);
/// }
/// # Ok::<(), fixel::surface::SurfaceError>(())
/// ```
pub fn average_normals(
    positions: &[[I16F16; 3]],
    indices: &[[u16; 3]],
    out: &mut [[I2F30; 3]],
) -> Result<(), SurfaceError> {
    check(positions, indices, out.len(), usize::MAX)?;
    for (v, n) in out.iter_mut().take(positions.len()).enumerate() {
        let mut sum = [0i128; 3];
        for t in indices {
            if t.iter().any(|&i| usize::from(i) == v) {
                // A triangle that names v twice counts twice, as in the
                // accumulating path.
                let times = t.iter().filter(|&&i| usize::from(i) == v).count();
                let f = face(positions, t);
                for _ in 0..times {
                    add(&mut sum, f);
                }
            }
        }
        *n = unit(sum);
    }
    Ok(())
}

/// [`average_normals`] in `O(V + T)`, accumulating in `scratch`, which
/// must hold at least `positions.len()` entries (its contents on entry do
/// not matter; on return they hold the unnormalized sums in units of
/// `2^-32`).
///
/// # Errors
///
/// As [`average_normals`]; a `scratch` shorter than `positions` is
/// [`SurfaceError::TooSmall`] too. Nothing is written on error.
pub fn average_normals_scratch(
    positions: &[[I16F16; 3]],
    indices: &[[u16; 3]],
    scratch: &mut [[i128; 3]],
    out: &mut [[I2F30; 3]],
) -> Result<(), SurfaceError> {
    check(positions, indices, out.len(), scratch.len())?;
    let scratch = scratch.get_mut(..positions.len()).unwrap_or_default();
    scratch.fill([0; 3]);
    for t in indices {
        let f = face(positions, t);
        for &i in t {
            if let Some(s) = scratch.get_mut(usize::from(i)) {
                add(s, f);
            }
        }
    }
    for (n, s) in out.iter_mut().zip(scratch.iter()) {
        *n = unit(*s);
    }
    Ok(())
}

/// Every index in range and the storage large enough.
fn check(
    positions: &[[I16F16; 3]],
    indices: &[[u16; 3]],
    out: usize,
    scratch: usize,
) -> Result<(), SurfaceError> {
    if indices
        .iter()
        .flatten()
        .any(|&i| usize::from(i) >= positions.len())
    {
        return Err(SurfaceError::Parameter("indices"));
    }
    if out < positions.len() || scratch < positions.len() {
        return Err(SurfaceError::TooSmall {
            needed: Counts {
                vertices: positions.len(),
                triangles: indices.len(),
            },
        });
    }
    Ok(())
}

/// `(p1 - p0) x (p2 - p0)` exactly, in units of `2^-32`; each component
/// below `2^65` in magnitude (see the module docs). Indices are checked
/// before; an index out of range would count as the origin.
fn face(positions: &[[I16F16; 3]], t: &[u16; 3]) -> [i128; 3] {
    let p = t.map(|i| {
        positions
            .get(usize::from(i))
            .map_or([0i64; 3], |q| q.map(|c| i64::from(c.to_bits())))
    });
    // Differences of two i32 lie in (-2^32, 2^32): no i64 overflow.
    let a = [0, 1, 2].map(|k| i128::from(p[1][k] - p[0][k]));
    let b = [0, 1, 2].map(|k| i128::from(p[2][k] - p[0][k]));
    cross(a, b)
}

/// The cross product of two `i128` triples whose components are below
/// `2^63` in magnitude: each product is below `2^126`, their difference
/// below `2^127`.
pub(super) fn cross(a: [i128; 3], b: [i128; 3]) -> [i128; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Adds a face normal into a sum (cannot overflow: module docs).
fn add(sum: &mut [i128; 3], f: [i128; 3]) {
    for (s, c) in sum.iter_mut().zip(f) {
        *s += c;
    }
}

/// The unit vector of a sum, or zero for a zero sum.
fn unit(sum: [i128; 3]) -> [I2F30; 3] {
    normalize_wide(sum).map_or([I2F30::ZERO; 3], |u| u.map(I2F30::from_bits))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: i32, y: i32, z: i32) -> [I16F16; 3] {
        [x, y, z].map(I16F16::from_num)
    }

    #[test]
    fn weights_faces_by_area_and_both_paths_agree() {
        let positions = [
            p(0, 0, 0),
            p(1, 0, 0),
            p(0, 1, 0),
            p(0, 2, 0),
            p(0, 0, 2),
            p(5, 5, 5),
        ];
        let indices = [[0, 1, 2], [0, 3, 4]];
        let mut a = [[I2F30::ZERO; 3]; 6];
        let mut b = [[I2F30::ONE; 3]; 6];
        let mut scratch = [[7i128; 3]; 6];
        average_normals(&positions, &indices, &mut a).unwrap();
        average_normals_scratch(&positions, &indices, &mut scratch, &mut b).unwrap();
        assert_eq!(a, b);
        assert_eq!(scratch[0], [4 << 32, 0, 1 << 32]);
        assert_eq!(a[1], [I2F30::ZERO, I2F30::ZERO, I2F30::ONE]);
        assert_eq!(a[3], [I2F30::ONE, I2F30::ZERO, I2F30::ZERO]);
        // Vertex 5 is in no triangle.
        assert_eq!(a[5], [I2F30::ZERO; 3]);
    }

    #[test]
    fn extreme_coordinates_are_exact() {
        let (lo, hi) = (I16F16::MIN, I16F16::MAX);
        let positions = [[lo, lo, lo], [hi, lo, lo], [lo, hi, lo]];
        let mut out = [[I2F30::ZERO; 3]; 3];
        let mut scratch = [[0i128; 3]; 3];
        average_normals_scratch(&positions, &[[0, 1, 2]; 4], &mut scratch, &mut out).unwrap();
        let d = (1i128 << 32) - 1;
        assert_eq!(scratch[0], [0, 0, 4 * d * d]);
        assert_eq!(out[2], [I2F30::ZERO, I2F30::ZERO, I2F30::ONE]);
    }

    #[test]
    fn errors_write_nothing() {
        let positions = [p(0, 0, 0), p(1, 0, 0), p(0, 1, 0)];
        let mut out = [[I2F30::ONE; 3]; 3];
        assert_eq!(
            average_normals(&positions, &[[0, 1, 3]], &mut out),
            Err(SurfaceError::Parameter("indices"))
        );
        assert_eq!(out, [[I2F30::ONE; 3]; 3]);
        let mut short = [[I2F30::ONE; 3]; 2];
        let needed = Counts {
            vertices: 3,
            triangles: 1,
        };
        assert_eq!(
            average_normals(&positions, &[[0, 1, 2]], &mut short),
            Err(SurfaceError::TooSmall { needed })
        );
        let mut scratch = [[0i128; 3]; 2];
        assert_eq!(
            average_normals_scratch(&positions, &[[0, 1, 2]], &mut scratch, &mut out),
            Err(SurfaceError::TooSmall { needed })
        );
        assert_eq!(short, [[I2F30::ONE; 3]; 2]);
        assert_eq!(out, [[I2F30::ONE; 3]; 3]);
    }
}
