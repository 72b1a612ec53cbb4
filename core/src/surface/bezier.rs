//! Bicubic Bezier patches tessellated into grids of triangles, positions
//! and normals in exact integer arithmetic (one rounding each).
//!
//! # Patches
//!
//! A patch is 16 indices into a table of control points (`I16F16`, as the
//! Utah teapot's data, [`super::TEAPOT_PATCHES`]): `patch[4 r + c]` is the
//! control point `P[r][c]`, row `r`, column `c`. The surface is
//! `S(u, v) = sum B_c(u) B_r(v) P[r][c]` with the cubic Bernstein
//! polynomials `B_0(t) = (1 - t)^3`, `B_1 = 3 t (1 - t)^2`,
//! `B_2 = 3 t^2 (1 - t)`, `B_3 = t^3`: `u` runs along a row (column index),
//! `v` along a column (row index).
//!
//! # Tessellation
//!
//! With `n` segments a side each patch becomes a grid of `(n + 1)^2`
//! vertices at `u = j / n`, `v = i / n`, stored row by row (vertex
//! `patch (n + 1)^2 + i (n + 1) + j`), and `2 n^2` triangles, two a grid
//! quad, counter-clockwise seen from the side `S_u x S_v` points to. For
//! the teapot that is the outside (away from the material) on every patch.
//! Patches keep their own vertices: a vertex on a seam appears once in
//! each patch, bit-identical (below), so the mesh draws watertight.
//!
//! # Exact evaluation, symmetric by construction
//!
//! At `t = k / n` the weights `n^3 B_c(t)` are the integers `(n - k)^3`,
//! `3 (n - k)^2 k`, `3 (n - k) k^2`, `k^3`. A grid point is the exact
//! rational `sum w_c(j) w_r(i) P[r][c] / n^6`, summed in `i128` and rounded
//! once to the nearest `I16F16` (ties towards +infinity). Its bits
//! therefore depend only on the exact point of the surface, not on the way
//! it was reached: the boundary curve `S(u, 0)` is the cubic of row 0
//! alone (the other rows have weight 0), and a neighbouring patch that
//! holds the same four control points, in the same or the reversed order,
//! as a row or a column, yields the same rational at the same point
//! (`B_c(t) = B_(3 - c)(1 - t)` exactly, since `k -> n - k` swaps the
//! integer weights) and so the same bits.
//!
//! Bounds: the vertex limit of a mesh (65,536) means `(n + 1)^2 <= 65536`,
//! `n <= 255`; the weights are below `n^3 < 2^24`, a product of two below
//! `2^48`, times a coordinate (`|P| <= 2^31` raw) below `2^79`, and the 16
//! terms below `2^83`, far inside `i128`. [`bezier_point`] accepts
//! denominators up to 4096: weights below `2^36`, terms below `2^107`.
//! Position error: at most 1/2 LSB of `I16F16` (2^-17) from the exact
//! point.
//!
//! # Normals
//!
//! The partial derivatives are exact rationals as well (weights
//! `n^2 B'_c(k / n)`: `-3 (n - k)^2`, `3 (n - k)(n - 3 k)`, `3 k (2 n - 3 k)`,
//! `3 k^2`). Each is scaled by a power of two into 31 bits (a relative
//! change below 2^-30 of its largest component), their cross product taken
//! exactly in `i128` and normalized by [`crate::num::normalize_wide`]. The
//! normal is, in order of the first rule that gives a non-zero vector:
//!
//! 1. `S_u x S_v`;
//! 2. at a collapsed boundary (a whole boundary row or column of control
//!    points equal, as at the teapot's lid knob and bottom center), where
//!    `S_u = 0` on `v = 0` or `v = 1` (or `S_v = 0` on `u = 0` or `u = 1`),
//!    the limit of the normal approaching the boundary along the grid
//!    line: `S_u(u, v) = (v - v0) S_uv + O((v - v0)^2)`, so the normal is
//!    `+-S_uv x S_v` (`+-S_u x S_uv`), `+` at `v0 = 0` (`u0 = 0`), `-` at 1;
//! 3. the sum of the face normals of the grid triangles of the (up to
//!    four) grid quads around the vertex;
//! 4. the normal of the patch's control net (the sum of
//!    `(P[r][c + 1] - P[r + 1][c]) x (P[r + 1][c + 1] - P[r][c])` over its
//!    nine quads), which [`bezier_mesh`] checks is non-zero before writing.
//!
//! So no vertex gets a zero normal. Error bound against the exact normal
//! of the fixed-point patch, where rule 1 or 2 applies, per component:
//! `3 + 3.5 / sin(theta)` LSB of `I2F30`, `theta` the angle between the two
//! vectors crossed. The partials are exact; cutting each to 31 bits changes
//! it by less than `sqrt(3) 2^-30` relative, which turns the cross product
//! by at most `2 sqrt(3) 2^-30 / sin(theta)`; the normalization adds 3 LSB.
//! Measured in `host-tests/tests/patches.rs`: the teapot at 1 to 44
//! segments, max 2.97 LSB, mean 0.15 to 0.69 LSB; random patches max
//! 43.5 LSB where `sin(theta)` is small, `(error - 3) sin(theta)` at most
//! 1.16 against the 3.5 of the bound. Positions: max 0.500 LSB of `I16F16`.

use fixed::types::{I16F16, I2F30};

use super::average::cross;
use super::{Counts, MeshBuf, SurfaceError};
use crate::num::normalize_wide;

/// The largest denominator [`bezier_point`] accepts (keeps its `i128` sums
/// below `2^107`).
pub const MAX_DENOMINATOR: u16 = 4096;

/// Vertices and triangles of `patches` patches of `n` segments a side:
/// `patches (n + 1)^2` and `patches 2 n^2` (saturating at `usize::MAX`).
pub const fn bezier_counts(patches: usize, n: u16) -> Counts {
    let side = n as usize + 1;
    let n = n as usize;
    Counts {
        vertices: patches.saturating_mul(side.saturating_mul(side)),
        triangles: patches.saturating_mul(n.saturating_mul(n).saturating_mul(2)),
    }
}

/// The point of the patch `control` (row-major `P[r][c]`, see the module
/// docs) at `u = j / den`, `v = i / den`, rounded once to the nearest
/// `I16F16` (ties towards +infinity); `None` unless `0 < den <=`
/// [`MAX_DENOMINATOR`], `i <= den` and `j <= den`.
///
/// ```
/// use fixel::fixed::types::I16F16;
/// use fixel::surface::bezier_point;
///
/// // A flat patch over the unit square: S(u, v) = (u, v, 0).
/// let mut control = [[I16F16::ZERO; 3]; 16];
/// for (k, p) in control.iter_mut().enumerate() {
///     p[0] = I16F16::from_num((k % 4) as i32) / 3;
///     p[1] = I16F16::from_num((k / 4) as i32) / 3;
/// }
/// let p = bezier_point(&control, 1, 2, 4).unwrap(); // v = 1/4, u = 1/2
/// assert_eq!(p[0].to_bits(), 0x8000);
/// assert!((p[1].to_bits() - 0x4000).abs() <= 1);
/// ```
pub fn bezier_point(control: &[[I16F16; 3]; 16], i: u16, j: u16, den: u16) -> Option<[I16F16; 3]> {
    if den == 0 || den > MAX_DENOMINATOR || i > den || j > den {
        return None;
    }
    let p = raw(control);
    let s = sum(&p, &bernstein(j, den), &bernstein(i, den));
    let d = i128::from(den).pow(6);
    Some(s.map(|c| I16F16::from_bits(round_div(c, d))))
}

/// Tessellates bicubic Bezier `patches` (16 indices each into `points`,
/// see the module docs) with `n` segments a side into `out`; returns the
/// counts written ([`bezier_counts`]).
///
/// # Errors
///
/// Nothing is written on error.
/// - [`SurfaceError::Parameter`]`("n")` for `n = 0`;
/// - [`SurfaceError::TooManyVertices`] beyond 65,536 vertices, or
///   [`SurfaceError::TooSmall`];
/// - [`SurfaceError::Parameter`]`("patches")` for an index not below
///   `points.len()`, or a patch whose control net has no normal (all its
///   points on one line).
pub fn bezier_mesh(
    points: &[[I16F16; 3]],
    patches: &[[u16; 16]],
    n: u16,
    out: MeshBuf<'_>,
) -> Result<Counts, SurfaceError> {
    if n == 0 {
        return Err(SurfaceError::Parameter("n"));
    }
    let needed = bezier_counts(patches.len(), n);
    out.check(needed)?;
    for patch in patches {
        let control = gather(points, patch).ok_or(SurfaceError::Parameter("patches"))?;
        if net_normal(&raw(&control)) == [0; 3] {
            return Err(SurfaceError::Parameter("patches"));
        }
    }
    let side = usize::from(n) + 1;
    let per = side * side;
    let den = i128::from(n).pow(6);
    let weights = |k: u16| (bernstein(k, n), derivative(k, n));
    for (index, patch) in patches.iter().enumerate() {
        let p = raw(&gather(points, patch).ok_or(SurfaceError::Parameter("patches"))?);
        let base = index * per;
        let positions = out
            .positions
            .get_mut(base..base + per)
            .ok_or(SurfaceError::TooSmall { needed })?;
        for i in 0..=n {
            let bv = bernstein(i, n);
            for j in 0..=n {
                let s = sum(&p, &bernstein(j, n), &bv);
                if let Some(q) = positions.get_mut(usize::from(i) * side + usize::from(j)) {
                    *q = s.map(|c| I16F16::from_bits(round_div(c, den)));
                }
            }
        }
        let net = net_normal(&p);
        let normals = out
            .normals
            .get_mut(base..base + per)
            .ok_or(SurfaceError::TooSmall { needed })?;
        for i in 0..=n {
            let (bv, dv) = weights(i);
            for j in 0..=n {
                let (bu, du) = weights(j);
                let su = sum(&p, &du, &bv);
                let sv = sum(&p, &bu, &dv);
                let mut normal = unit_cross(su, sv);
                if normal.is_none() && su == [0; 3] && (i == 0 || i == n) {
                    let suv = sum(&p, &du, &dv);
                    normal = unit_cross(suv, sv).map(|u| flip(u, i == n));
                }
                if normal.is_none() && sv == [0; 3] && (j == 0 || j == n) {
                    let suv = sum(&p, &du, &dv);
                    normal = unit_cross(su, suv).map(|u| flip(u, j == n));
                }
                let normal = normal
                    .or_else(|| grid_faces(positions, side, usize::from(i), usize::from(j)))
                    .or_else(|| normalize_wide(net))
                    .unwrap_or([0; 3]);
                if let Some(m) = normals.get_mut(usize::from(i) * side + usize::from(j)) {
                    *m = normal.map(I2F30::from_bits);
                }
            }
        }
        grid_triangles(
            out.indices,
            index * usize::from(n) * usize::from(n) * 2,
            base,
            usize::from(n),
            usize::from(n),
            false,
        );
    }
    Ok(needed)
}

/// Writes the `2 rows cols` triangles of a grid of `rows + 1` rows of
/// `cols + 1` vertices (or `cols` when `wrap`: the last column joins the
/// first) starting at vertex `base`, into `indices[first..]`,
/// counter-clockwise around `S_u x S_v` (`u` along a row). The caller has
/// checked that the indices fit `u16` and the slice is long enough.
pub(super) fn grid_triangles(
    indices: &mut [[u16; 3]],
    first: usize,
    base: usize,
    rows: usize,
    cols: usize,
    wrap: bool,
) {
    let stride = if wrap { cols } else { cols + 1 };
    // Every vertex index is below the mesh's vertex count, checked to be at
    // most 65,536: the conversion cannot fail.
    let at = |i: usize, j: usize| {
        let j = if wrap && j == cols { 0 } else { j };
        u16::try_from(base + i * stride + j).unwrap_or(u16::MAX)
    };
    let mut k = first;
    for i in 0..rows {
        for j in 0..cols {
            let (a, b) = (at(i, j), at(i, j + 1));
            let (c, d) = (at(i + 1, j), at(i + 1, j + 1));
            for t in [[a, b, d], [a, d, c]] {
                if let Some(slot) = indices.get_mut(k) {
                    *slot = t;
                }
                k += 1;
            }
        }
    }
}

/// The sum of the face normals of the grid triangles of the grid quads
/// around vertex `(i, j)` of a `side x side` grid stored row by row,
/// normalized (rule 3 of the module docs).
fn grid_faces(positions: &[[I16F16; 3]], side: usize, i: usize, j: usize) -> Option<[i32; 3]> {
    let at = |i: usize, j: usize| {
        positions
            .get(i * side + j)
            .map_or([0i128; 3], |p| p.map(|c| i128::from(c.to_bits())))
    };
    let mut total = [0i128; 3];
    for qi in i.saturating_sub(1)..(i + 1).min(side - 1) {
        for qj in j.saturating_sub(1)..(j + 1).min(side - 1) {
            let (a, b) = (at(qi, qj), at(qi, qj + 1));
            let (c, d) = (at(qi + 1, qj), at(qi + 1, qj + 1));
            for [p0, p1, p2] in [[a, b, d], [a, d, c]] {
                // Differences of I16F16 below 2^32, products below 2^64:
                // at most 8 faces of 2^65 each.
                let f = cross(sub(p1, p0), sub(p2, p0));
                for (t, c) in total.iter_mut().zip(f) {
                    *t += c;
                }
            }
        }
    }
    normalize_wide(total)
}

/// The unit vector of `a x b` after scaling each into 31 bits, or `None`
/// when it is zero.
pub(super) fn unit_cross(a: [i128; 3], b: [i128; 3]) -> Option<[i32; 3]> {
    // fit() leaves components below 2^31: products below 2^62.
    normalize_wide(cross(fit(a), fit(b)))
}

/// `v` shifted right (rounding towards -infinity) by the least `k` that
/// brings every component below `2^31` in magnitude. A non-zero `v` stays
/// non-zero (its largest component keeps at least 30 bits); the direction
/// moves by less than 2^-30 relative.
pub(super) fn fit(v: [i128; 3]) -> [i128; 3] {
    let bits = v
        .iter()
        .map(|c| 128 - c.unsigned_abs().leading_zeros())
        .max()
        .unwrap_or(0);
    let k = bits.saturating_sub(31);
    v.map(|c| c >> k)
}

/// `a - b` for components below 2^126 in magnitude.
fn sub(a: [i128; 3], b: [i128; 3]) -> [i128; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `-u` when `negate`.
fn flip(u: [i32; 3], negate: bool) -> [i32; 3] {
    // Unit components lie in [-2^30, 2^30]: negation cannot overflow.
    if negate {
        u.map(|c| -c)
    } else {
        u
    }
}

/// `round(s / d)` for `d > 0`, ties towards +infinity, as `i32`
/// (clipped: for a convex combination of `I16F16` values the quotient is
/// within their range, so the clip never acts).
pub(super) fn round_div(s: i128, d: i128) -> i32 {
    // floor((2 s + d) / (2 d)); |s| < 2^110, so 2 s + d fits.
    let q = (2 * s + d).div_euclid(2 * d);
    q.clamp(i128::from(i32::MIN), i128::from(i32::MAX)) as i32
}

/// The integer weights `den^3 B_c(k / den)`, summing to `den^3`.
fn bernstein(k: u16, den: u16) -> [i128; 4] {
    let (t, s) = (i128::from(k), i128::from(den) - i128::from(k));
    [s * s * s, 3 * s * s * t, 3 * s * t * t, t * t * t]
}

/// The integer weights `den^2 B'_c(k / den)`, summing to 0.
fn derivative(k: u16, den: u16) -> [i128; 4] {
    let (t, n) = (i128::from(k), i128::from(den));
    let s = n - t;
    [
        -3 * s * s,
        3 * s * (n - 3 * t),
        3 * t * (2 * n - 3 * t),
        3 * t * t,
    ]
}

/// `sum wu[c] wv[r] P[r][c]` exactly (bounds in the module docs).
fn sum(p: &[[i128; 3]; 16], wu: &[i128; 4], wv: &[i128; 4]) -> [i128; 3] {
    let mut s = [0i128; 3];
    for (r, wr) in wv.iter().enumerate() {
        for (c, wc) in wu.iter().enumerate() {
            let w = wr * wc;
            if let Some(q) = p.get(4 * r + c) {
                for (a, b) in s.iter_mut().zip(q) {
                    *a += w * b;
                }
            }
        }
    }
    s
}

/// The control points of a patch, or `None` for an index out of range.
fn gather(points: &[[I16F16; 3]], patch: &[u16; 16]) -> Option<[[I16F16; 3]; 16]> {
    let mut out = [[I16F16::ZERO; 3]; 16];
    for (o, &i) in out.iter_mut().zip(patch) {
        *o = *points.get(usize::from(i))?;
    }
    Some(out)
}

/// Raw `I16F16` values widened.
fn raw(control: &[[I16F16; 3]; 16]) -> [[i128; 3]; 16] {
    control.map(|p| p.map(|c| i128::from(c.to_bits())))
}

/// The normal of the control net (rule 4 of the module docs), unnormalized:
/// nine terms below `2^65`.
fn net_normal(p: &[[i128; 3]; 16]) -> [i128; 3] {
    let mut total = [0i128; 3];
    for r in 0..3 {
        for c in 0..3 {
            let at = |r: usize, c: usize| p.get(4 * r + c).copied().unwrap_or([0; 3]);
            let f = cross(
                sub(at(r, c + 1), at(r + 1, c)),
                sub(at(r + 1, c + 1), at(r, c)),
            );
            for (t, x) in total.iter_mut().zip(f) {
                *t += x;
            }
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A patch of integer-ish control points, deterministic.
    fn control(seed: u32) -> [[I16F16; 3]; 16] {
        let mut x = seed;
        let mut out = [[I16F16::ZERO; 3]; 16];
        for p in out.iter_mut().flatten() {
            x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            *p = I16F16::from_bits((x >> 8) as i32 - (1 << 23));
        }
        out
    }

    #[test]
    fn evaluation_is_symmetric_under_reversal_and_transposition() {
        for seed in 0..20 {
            let c = control(seed);
            let mut rev = c;
            let mut tr = c;
            for r in 0..4 {
                for k in 0..4 {
                    rev[4 * r + k] = c[4 * r + 3 - k];
                    tr[4 * r + k] = c[4 * k + r];
                }
            }
            for den in [1u16, 3, 7, 8, 255] {
                for i in 0..=den {
                    for j in [0, 1, den / 2, den] {
                        let p = bezier_point(&c, i, j, den).unwrap();
                        assert_eq!(bezier_point(&rev, i, den - j, den), Some(p));
                        assert_eq!(bezier_point(&tr, j, i, den), Some(p));
                    }
                }
            }
        }
    }

    #[test]
    fn corners_are_control_points_and_ranges_are_checked() {
        let c = control(7);
        assert_eq!(bezier_point(&c, 0, 0, 5), Some(c[0]));
        assert_eq!(bezier_point(&c, 0, 5, 5), Some(c[3]));
        assert_eq!(bezier_point(&c, 5, 0, 5), Some(c[12]));
        assert_eq!(bezier_point(&c, 5, 5, 5), Some(c[15]));
        assert_eq!(bezier_point(&c, 6, 0, 5), None);
        assert_eq!(bezier_point(&c, 0, 0, 0), None);
        assert_eq!(bezier_point(&c, 0, 0, MAX_DENOMINATOR + 1), None);
        assert!(bezier_point(&c, 4096, 4096, MAX_DENOMINATOR).is_some());
    }

    #[test]
    fn weights_sum_exactly() {
        for n in [1u16, 2, 5, 255, 4096] {
            for k in 0..=n {
                assert_eq!(bernstein(k, n).iter().sum::<i128>(), i128::from(n).pow(3));
                assert_eq!(derivative(k, n).iter().sum::<i128>(), 0);
            }
        }
    }

    #[test]
    fn errors_write_nothing() {
        let points = control(3);
        let patch: [u16; 16] = core::array::from_fn(|k| k as u16);
        let mut pos = [[I16F16::ONE; 3]; 18];
        let mut nor = [[I2F30::ONE; 3]; 18];
        let mut idx = [[9u16; 3]; 8];
        macro_rules! buf {
            () => {
                MeshBuf {
                    positions: &mut pos,
                    normals: &mut nor,
                    indices: &mut idx,
                }
            };
        }
        let needed = bezier_counts(1, 4);
        assert_eq!(
            bezier_mesh(&points, &[patch], 4, buf!()),
            Err(SurfaceError::TooSmall { needed })
        );
        assert_eq!(
            bezier_mesh(&points, &[patch], 0, buf!()),
            Err(SurfaceError::Parameter("n"))
        );
        let mut bad = patch;
        bad[5] = 16;
        assert_eq!(
            bezier_mesh(&points, &[bad], 2, buf!()),
            Err(SurfaceError::Parameter("patches"))
        );
        let line = [[I16F16::ONE; 3]; 16];
        assert_eq!(
            bezier_mesh(&line, &[patch], 2, buf!()),
            Err(SurfaceError::Parameter("patches"))
        );
        assert_eq!(pos, [[I16F16::ONE; 3]; 18]);
        assert_eq!(nor, [[I2F30::ONE; 3]; 18]);
        assert_eq!(idx, [[9u16; 3]; 8]);
        assert_eq!(
            bezier_mesh(&points, &[patch], 2, buf!()),
            Ok(Counts {
                vertices: 9,
                triangles: 8
            })
        );
    }
}
