//! Uniform bicubic B-spline surfaces tessellated into grids of triangles,
//! positions and normals in exact integer arithmetic (one rounding each).
//!
//! # Control net and parameters
//!
//! A net of `rows x cols` control points (`I16F16`), row-major:
//! `points[r cols + c]` is `P[r][c]`. The surface is
//! `S(u, v) = sum N_c(u) N_r(v) P[r][c]` with the uniform cubic B-spline
//! basis: on each span, at `t` in [0, 1],
//! `6 N = ((1 - t)^3, 3 t^3 - 6 t^2 + 4, -3 t^3 + 3 t^2 + 3 t + 1, t^3)`
//! over four consecutive control points. `u` runs along a row (column
//! index), `v` along a column (row index).
//!
//! A direction is open (non-periodic: `k >= 4` control points make
//! `k - 3` spans, and the surface does not reach the boundary control
//! points) or, for one of the two, periodic ([`BsplineWrap`]: `k >= 4`
//! points make `k` spans, the last ones wrapping to the first points, so a
//! row or column of control points around an axis gives a closed surface
//! of revolution).
//!
//! # Tessellation
//!
//! With `s` segments a span, an open direction of `k` points has
//! `(k - 3) s + 1` grid lines, a periodic one `k s` (the seam is stored
//! once and the last quads join the first line). Vertices are row-major
//! (`v` grid line times the `u` count plus the `u` grid line), triangles
//! two a grid quad, counter-clockwise seen from the side `S_u x S_v`
//! points to. Each grid point is evaluated once; a point on a span
//! boundary is the exact rational of both spans anyway (the basis
//! functions of neighbouring spans agree there exactly), rounded once.
//!
//! # Exact evaluation and bounds
//!
//! At `t = i / s` the weights `6 s^3 N` are the integers `(s - i)^3`,
//! `3 i^3 - 6 i^2 s + 4 s^3`, `-3 i^3 + 3 i^2 s + 3 i s^2 + s^3`, `i^3`
//! (sum `6 s^3`), and the derivative weights `2 s^2 N'` are
//! `-(s - i)^2`, `3 i^2 - 4 i s`, `-3 i^2 + 2 i s + s^2`, `i^2` (sum 0). A
//! grid point is `sum w_c w_r P[r][c] / (36 s^6)`, summed exactly in
//! `i128` and rounded once to the nearest `I16F16` (ties towards
//! +infinity): error at most 1/2 LSB (2^-17). The mesh's vertex limit
//! (65,536) gives `(s + 1)^2 <= 65536`, `s <= 255`: weights below
//! `6 s^3 < 2^27`, products of two below `2^54`, times a coordinate
//! (`2^31`) and 16 terms below `2^89`.
//!
//! # Normals
//!
//! As for Bezier patches ([`super::bezier_mesh`]): the exact partials,
//! each cut to 31 bits, crossed exactly and normalized; where `S_u` (or
//! `S_v`) is exactly zero on the first or last grid line of an open
//! direction (a collapsed row, e.g. three equal rows of control points at
//! an axis) the limit `+-S_uv x S_v` (`+-S_u x S_uv`); else the sum of the
//! face normals of the grid triangles around the vertex, or, when its
//! whole grid line is collapsed to one point (a pole made of three equal
//! rows of control points, where the first two derivatives across vanish
//! too), of the whole fan of triangles around that point. A vertex where
//! none of these gives a direction (the surface collapsed to a curve or a
//! point around it) is an error, found before anything is written. Error
//! where the first rules apply: `3 + 3.5 / sin(theta)` LSB of `I2F30`,
//! `theta` the angle between the two vectors crossed (derived in
//! `host-tests/tests/patches.rs`, which measures it).

use fixed::types::{I16F16, I2F30};

use super::average::cross;
use super::bezier::{round_div, unit_cross};
use super::{Counts, MeshBuf, SurfaceError};
use crate::num::normalize_wide;

/// Which direction of a B-spline net, if any, is periodic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BsplineWrap {
    /// Open (non-periodic) in both directions.
    Open,
    /// Periodic along `u` (each row of control points is a closed loop).
    U,
    /// Periodic along `v` (each column of control points is a closed loop).
    V,
}

/// One direction of a net: `k` control points, periodic or not, `s`
/// segments a span.
#[derive(Clone, Copy)]
struct Axis {
    k: usize,
    periodic: bool,
    s: u16,
}

impl Axis {
    /// Grid quads along this direction.
    const fn quads(self) -> usize {
        let spans = if self.periodic {
            self.k
        } else {
            self.k.saturating_sub(3)
        };
        spans.saturating_mul(self.s as usize)
    }

    /// Grid lines (stored vertices) along this direction.
    const fn lines(self) -> usize {
        if self.periodic {
            self.quads()
        } else {
            self.quads().saturating_add(1)
        }
    }

    /// The first control point and the step `i` in `0..=s` of grid line
    /// `g` (the last line of an open direction ends the last span).
    fn locate(self, g: usize) -> (usize, u16) {
        let s = usize::from(self.s);
        let span = (g / s).min(if self.periodic {
            self.k - 1
        } else {
            self.k - 4
        });
        // g - span s <= s, which fits u16.
        (span, u16::try_from(g - span * s).unwrap_or(self.s))
    }

    /// Control point `m` (0..4) of the span starting at `first`.
    fn control(self, first: usize, m: usize) -> usize {
        if self.periodic {
            (first + m) % self.k
        } else {
            first + m
        }
    }

    /// The grid line after (`+1`) or before (`-1`) `g`, wrapping when
    /// periodic.
    fn step(self, g: usize, forward: bool) -> Option<usize> {
        let n = self.lines();
        match (forward, self.periodic) {
            (true, true) => Some((g + 1) % n),
            (false, true) => Some((g + n - 1) % n),
            (true, false) => (g + 1 < n).then_some(g + 1),
            (false, false) => g.checked_sub(1),
        }
    }

    /// On the first or last grid line of an open direction: `Some(true)`
    /// for the last.
    fn boundary(self, g: usize) -> Option<bool> {
        if self.periodic {
            None
        } else if g == 0 {
            Some(false)
        } else if g + 1 == self.lines() {
            Some(true)
        } else {
            None
        }
    }
}

fn axes(rows: usize, cols: usize, wrap: BsplineWrap, s: u16) -> (Axis, Axis) {
    (
        Axis {
            k: cols,
            periodic: matches!(wrap, BsplineWrap::U),
            s,
        },
        Axis {
            k: rows,
            periodic: matches!(wrap, BsplineWrap::V),
            s,
        },
    )
}

/// Vertices and triangles of a `rows x cols` net with `s` segments a span
/// (saturating at `usize::MAX`; nets with fewer than 4 rows or columns
/// count an open direction as 0 spans).
pub const fn bspline_counts(rows: usize, cols: usize, wrap: BsplineWrap, s: u16) -> Counts {
    let u = Axis {
        k: cols,
        periodic: matches!(wrap, BsplineWrap::U),
        s,
    };
    let v = Axis {
        k: rows,
        periodic: matches!(wrap, BsplineWrap::V),
        s,
    };
    Counts {
        vertices: u.lines().saturating_mul(v.lines()),
        triangles: u.quads().saturating_mul(v.quads()).saturating_mul(2),
    }
}

/// Tessellates the uniform bicubic B-spline surface of the `rows x cols`
/// net `points` (row-major, see the module docs) with `s` segments a span
/// into `out`; returns the counts written ([`bspline_counts`]).
///
/// # Errors
///
/// Nothing is written on error.
/// - [`SurfaceError::Parameter`]: `"s"` for `s = 0`; `"rows"` or `"cols"`
///   for fewer than 4; `"points"` unless `points.len() == rows cols`;
///   `"net"` when a vertex has no normal (module docs);
/// - [`SurfaceError::TooManyVertices`] beyond 65,536 vertices, or
///   [`SurfaceError::TooSmall`].
///
/// ```
/// use fixel::fixed::types::{I16F16, I2F30};
/// use fixel::surface::{bspline_counts, bspline_mesh, BsplineWrap, MeshBuf};
///
/// // A 5 x 4 net on the plane z = 0: 2 x 1 spans.
/// let points: [[I16F16; 3]; 20] = core::array::from_fn(|k| {
///     [I16F16::from_num(k % 4), I16F16::from_num(k / 4), I16F16::ZERO]
/// });
/// const C: fixel::surface::Counts = bspline_counts(5, 4, BsplineWrap::Open, 3);
/// assert_eq!((C.vertices, C.triangles), (4 * 7, 2 * 3 * 6));
/// let mut positions = [[I16F16::ZERO; 3]; C.vertices];
/// let mut normals = [[I2F30::ZERO; 3]; C.vertices];
/// let mut indices = [[0u16; 3]; C.triangles];
/// let out = MeshBuf { positions: &mut positions, normals: &mut normals, indices: &mut indices };
/// bspline_mesh(&points, 5, 4, BsplineWrap::Open, 3, out)?;
/// // Linear data is reproduced: the surface starts at (1, 1, 0).
/// assert_eq!(positions[0], [I16F16::ONE, I16F16::ONE, I16F16::ZERO]);
/// assert_eq!(normals[0], [I2F30::ZERO, I2F30::ZERO, I2F30::ONE]);
/// # Ok::<(), fixel::surface::SurfaceError>(())
/// ```
pub fn bspline_mesh(
    points: &[[I16F16; 3]],
    rows: usize,
    cols: usize,
    wrap: BsplineWrap,
    s: u16,
    out: MeshBuf<'_>,
) -> Result<Counts, SurfaceError> {
    if s == 0 {
        return Err(SurfaceError::Parameter("s"));
    }
    if rows < 4 {
        return Err(SurfaceError::Parameter("rows"));
    }
    if cols < 4 {
        return Err(SurfaceError::Parameter("cols"));
    }
    if rows.checked_mul(cols) != Some(points.len()) {
        return Err(SurfaceError::Parameter("points"));
    }
    let needed = bspline_counts(rows, cols, wrap, s);
    out.check(needed)?;
    let net = Net {
        points,
        cols,
        axes: axes(rows, cols, wrap, s),
    };
    let (u, v) = net.axes;
    // First pass: every vertex has a normal, or nothing is written.
    for gv in 0..v.lines() {
        for gu in 0..u.lines() {
            net.normal(gu, gv).ok_or(SurfaceError::Parameter("net"))?;
        }
    }
    for gv in 0..v.lines() {
        for gu in 0..u.lines() {
            let at = gv * u.lines() + gu;
            if let Some(p) = out.positions.get_mut(at) {
                *p = net.position(gu, gv).map(I16F16::from_bits);
            }
            if let (Some(n), Some(m)) = (out.normals.get_mut(at), net.normal(gu, gv)) {
                *n = m.map(I2F30::from_bits);
            }
        }
    }
    let vertex = |gu: usize, gv: usize| {
        let gu = if gu == u.lines() { 0 } else { gu };
        let gv = if gv == v.lines() { 0 } else { gv };
        // Below the vertex count, checked to be at most 65,536.
        u16::try_from(gv * u.lines() + gu).unwrap_or(u16::MAX)
    };
    let mut k = 0;
    for i in 0..v.quads() {
        for j in 0..u.quads() {
            let (a, b) = (vertex(j, i), vertex(j + 1, i));
            let (c, d) = (vertex(j, i + 1), vertex(j + 1, i + 1));
            for t in [[a, b, d], [a, d, c]] {
                if let Some(slot) = out.indices.get_mut(k) {
                    *slot = t;
                }
                k += 1;
            }
        }
    }
    Ok(needed)
}

/// A checked net.
struct Net<'a> {
    points: &'a [[I16F16; 3]],
    cols: usize,
    axes: (Axis, Axis),
}

impl Net<'_> {
    /// `sum wu[c] wv[r] P` over the 4 x 4 window of grid point
    /// `(gu, gv)`, with the weights `fu`, `fv` of its steps.
    fn sum(
        &self,
        gu: usize,
        gv: usize,
        fu: fn(u16, u16) -> [i128; 4],
        fv: fn(u16, u16) -> [i128; 4],
    ) -> [i128; 3] {
        let (u, v) = self.axes;
        let ((cu, iu), (cv, iv)) = (u.locate(gu), v.locate(gv));
        let (wu, wv) = (fu(iu, u.s), fv(iv, v.s));
        let mut total = [0i128; 3];
        for (r, wr) in wv.iter().enumerate() {
            for (c, wc) in wu.iter().enumerate() {
                let index = v.control(cv, r) * self.cols + u.control(cu, c);
                let p = self.points.get(index).copied().unwrap_or([I16F16::ZERO; 3]);
                // Bounds in the module docs: below 2^89.
                let w = wr * wc;
                for (t, x) in total.iter_mut().zip(p) {
                    *t += w * i128::from(x.to_bits());
                }
            }
        }
        total
    }

    /// The grid point, `I16F16` raw.
    fn position(&self, gu: usize, gv: usize) -> [i32; 3] {
        let d = 36 * i128::from(self.axes.0.s).pow(6);
        self.sum(gu, gv, basis, basis).map(|c| round_div(c, d))
    }

    /// The unit normal (module docs), `I2F30` raw.
    fn normal(&self, gu: usize, gv: usize) -> Option<[i32; 3]> {
        let su = self.sum(gu, gv, derivative, basis);
        let sv = self.sum(gu, gv, basis, derivative);
        let mut n = unit_cross(su, sv);
        if n.is_none() && su == [0; 3] {
            if let Some(last) = self.axes.1.boundary(gv) {
                let suv = self.sum(gu, gv, derivative, derivative);
                n = unit_cross(suv, sv).map(|m| m.map(|c| if last { -c } else { c }));
            }
        }
        if n.is_none() && sv == [0; 3] {
            if let Some(last) = self.axes.0.boundary(gu) {
                let suv = self.sum(gu, gv, derivative, derivative);
                n = unit_cross(su, suv).map(|m| m.map(|c| if last { -c } else { c }));
            }
        }
        n.or_else(|| self.faces(gu, gv))
    }

    /// The normalized sum of the face normals of the grid triangles of the
    /// grid quads around `(gu, gv)`; when the vertex's whole grid line is
    /// collapsed to one point (a pole), of all the quads on both sides of
    /// that line (the whole fan around the point).
    fn faces(&self, gu: usize, gv: usize) -> Option<[i32; 3]> {
        let (u, v) = self.axes;
        let here = self.position(gu, gv);
        let mut total = [0i128; 3];
        let mut add = |u0: Option<usize>, v0: Option<usize>| {
            if let (Some(u0), Some(v0)) = (u0, v0) {
                if let Some(f) = self.quad(u0, v0) {
                    for (t, x) in total.iter_mut().zip(f) {
                        *t += x;
                    }
                }
            }
        };
        if (0..u.lines()).all(|g| self.position(g, gv) == here) {
            for u0 in 0..u.lines() {
                add(Some(u0), Some(gv));
                add(Some(u0), v.step(gv, false));
            }
        } else if (0..v.lines()).all(|g| self.position(gu, g) == here) {
            for v0 in 0..v.lines() {
                add(Some(gu), Some(v0));
                add(u.step(gu, false), Some(v0));
            }
        } else {
            for u0 in [Some(gu), u.step(gu, false)] {
                for v0 in [Some(gv), v.step(gv, false)] {
                    add(u0, v0);
                }
            }
        }
        normalize_wide(total)
    }

    /// The sum of the two face normals of the grid quad with lower corner
    /// `(u0, v0)`, or `None` past the end of an open direction. Each face
    /// below `2^65` (I16F16 differences below 2^32); a fan of up to 2^17
    /// quads sums below 2^83.
    fn quad(&self, u0: usize, v0: usize) -> Option<[i128; 3]> {
        let (u, v) = self.axes;
        let (u1, v1) = (u.step(u0, true)?, v.step(v0, true)?);
        let at = |gu: usize, gv: usize| self.position(gu, gv).map(i128::from);
        let (a, b, c, d) = (at(u0, v0), at(u1, v0), at(u0, v1), at(u1, v1));
        let mut total = [0i128; 3];
        for [p0, p1, p2] in [[a, b, d], [a, d, c]] {
            let f = cross(sub(p1, p0), sub(p2, p0));
            for (t, x) in total.iter_mut().zip(f) {
                *t += x;
            }
        }
        Some(total)
    }
}

fn sub(a: [i128; 3], b: [i128; 3]) -> [i128; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// The integer weights `6 s^3 N_m(i / s)`, summing to `6 s^3`.
fn basis(i: u16, s: u16) -> [i128; 4] {
    let (i, s) = (i128::from(i), i128::from(s));
    let t = s - i;
    [
        t * t * t,
        3 * i * i * i - 6 * i * i * s + 4 * s * s * s,
        -3 * i * i * i + 3 * i * i * s + 3 * i * s * s + s * s * s,
        i * i * i,
    ]
}

/// The integer weights `2 s^2 N'_m(i / s)`, summing to 0.
fn derivative(i: u16, s: u16) -> [i128; 4] {
    let (i, s) = (i128::from(i), i128::from(s));
    let t = s - i;
    [
        -t * t,
        3 * i * i - 4 * i * s,
        -3 * i * i + 2 * i * s + s * s,
        i * i,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_exactly_and_spans_agree() {
        for s in [1u16, 2, 7, 255] {
            for i in 0..=s {
                let b = basis(i, s);
                assert_eq!(b.iter().sum::<i128>(), 6 * i128::from(s).pow(3));
                assert_eq!(derivative(i, s).iter().sum::<i128>(), 0);
            }
            // The end of a span is the start of the next, shifted by one
            // control point: (w0, w1, w2, w3) at i = s is (0, w0', w1', w2')
            // at i = 0.
            let (end, start) = (basis(s, s), basis(0, s));
            assert_eq!(
                [end[0], end[1], end[2], end[3]],
                [0, start[0], start[1], start[2]]
            );
            let (end, start) = (derivative(s, s), derivative(0, s));
            assert_eq!(end, [0, start[0], start[1], start[2]]);
        }
    }

    #[test]
    fn counts() {
        assert_eq!(
            bspline_counts(4, 4, BsplineWrap::Open, 2),
            Counts {
                vertices: 9,
                triangles: 8
            }
        );
        assert_eq!(
            bspline_counts(5, 6, BsplineWrap::U, 2),
            Counts {
                vertices: 12 * 5,
                triangles: 2 * 12 * 4
            }
        );
        assert_eq!(
            bspline_counts(5, 6, BsplineWrap::V, 2),
            Counts {
                vertices: 7 * 10,
                triangles: 2 * 6 * 10
            }
        );
        assert_eq!(bspline_counts(2, 6, BsplineWrap::Open, 2).triangles, 0);
    }

    #[test]
    fn errors_write_nothing() {
        let points = [[I16F16::ONE; 3]; 16];
        let mut pos = [[I16F16::ZERO; 3]; 16];
        let mut nor = [[I2F30::ZERO; 3]; 16];
        let mut idx = [[0u16; 3]; 18];
        macro_rules! buf {
            () => {
                MeshBuf {
                    positions: &mut pos,
                    normals: &mut nor,
                    indices: &mut idx,
                }
            };
        }
        let e = |s| Err(SurfaceError::Parameter(s));
        assert_eq!(
            bspline_mesh(&points, 4, 4, BsplineWrap::Open, 0, buf!()),
            e("s")
        );
        assert_eq!(
            bspline_mesh(&points, 3, 4, BsplineWrap::Open, 1, buf!()),
            e("rows")
        );
        assert_eq!(
            bspline_mesh(&points, 4, 3, BsplineWrap::Open, 1, buf!()),
            e("cols")
        );
        assert_eq!(
            bspline_mesh(&points, 4, 5, BsplineWrap::Open, 1, buf!()),
            e("points")
        );
        // All points equal: no normal anywhere.
        assert_eq!(
            bspline_mesh(&points, 4, 4, BsplineWrap::Open, 3, buf!()),
            e("net")
        );
        let needed = bspline_counts(4, 4, BsplineWrap::Open, 4);
        assert_eq!(
            bspline_mesh(&points, 4, 4, BsplineWrap::Open, 4, buf!()),
            Err(SurfaceError::TooSmall { needed })
        );
        assert_eq!(pos, [[I16F16::ZERO; 3]; 16]);
        assert_eq!(nor, [[I2F30::ZERO; 3]; 16]);
        assert_eq!(idx, [[0u16; 3]; 18]);
    }
}
