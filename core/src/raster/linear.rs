//! Exact linear numerators: the stepper behind per-pixel lighting.
//!
//! For values `a0, a1, a2` at the vertices (in the caller's order) the
//! numerator at sample `p` is `L(p) = E12(p) a0 + E20(p) a1 + E01(p) a2`, the
//! edge functions opposite each vertex of the clockwise-wound triangle, so
//! that `L(p) / D` is the barycentric interpolant and `D` twice the area
//! (`0 < D <= 2^30`). `L` is affine in `p` and is stepped by exact `i64`
//! additions: no division and no multiply per pixel.
//!
//! Bounds. Values are clipped to `|a| <= LINEAR_MAX = 2^30 - 1`. Every point
//! the traversal evaluates (the samples of the rectangle and the one step
//! past a span's end) lies in the triangle's bounding box widened by one
//! pixel, a square of side below `2^15 + 2^8` subpixel units, and twice the
//! area of a triangle in a square of side `s` is at most `s^2`, so
//! `|E| < (2^15 + 2^8)^2 < 2^30 + 2^24 + 2^17`. Each term is then below
//! `2^60 + 2^55`, and `|L| < 3 * (2^60 + 2^55) < 2^62`. A step changes `E`
//! by at most `2^23` (a coordinate difference below `2^15` times `2^S <=
//! 2^8`), so a step of `L` is below `3 * 2^53`. The difference of two
//! numerators, and so `k` steps along a row, stays below `2^63`.

use super::interp::{Attributes, Stepper};
use super::lit::LINEAR_MAX;
use super::Setup;
use crate::num::mul_i32;

/// `N` numerators stepped together, exactly, in `i64`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Linear<const N: usize> {
    /// `L` at the current sample, one per component.
    pub v: [i64; N],
    dx: [i64; N],
    dy: [i64; N],
}

impl<const N: usize> Linear<N> {
    /// Zero numerators with zero steps, for [`Linear::set`] to write over.
    pub const ZERO: Self = Self {
        v: [0; N],
        dx: [0; N],
        dy: [0; N],
    };

    /// Sets these to the numerators of `values` (one `[i32; N]` a vertex,
    /// in the caller's order), each component clipped to `±LINEAR_MAX`,
    /// at the first sample of `setup`'s traversal. In place: the pixel
    /// loops step them where they lie, with no copy of their `24 N` bytes
    /// on the stack (returned by value, they would be one). Never inlined:
    /// once a triangle, one copy in flash for each `N`.
    #[inline(never)]
    pub fn set(&mut self, setup: &Setup, values: &[[i32; N]; 3]) {
        // Winding position k holds the caller's vertex order[k], whose weight
        // is the edge function opposite position k.
        let a = setup
            .winding(*values)
            .map(|v| v.map(|c| c.clamp(-LINEAR_MAX, LINEAR_MAX)));
        let e0 = setup.e0;
        let ex = setup.edges.map(|e| e.step_x);
        let ey = setup.edges.map(|e| e.step_y);
        // |e0| < 2^31, |a| < 2^30: each product below 2^61, their sum below
        // 3 * 2^61 < 2^63 (and below 2^62 by the module's bounds). Steps are
        // below 2^23 * 2^30 each.
        let combine = |e: [i32; 3], i: usize| dot3(e, [a[0][i], a[1][i], a[2][i]]);
        // Moved down to the first visited row: `skip * dy` is the difference
        // of two numerators inside the rectangle, below 2^63 (module docs),
        // and exact, so the numerators are the full frame's.
        let skip = i64::from(setup.skip);
        for i in 0..N {
            let dy = combine(ey, i);
            self.v[i] = combine(e0, i) + skip * dy;
            self.dx[i] = combine(ex, i);
            self.dy[i] = dy;
        }
    }
}

/// `e . a` for edge values or steps `e` (below `2^31`) and values `a`
/// (within `LINEAR_MAX`): each product below `2^61`, the sum below `3 *
/// 2^61 < 2^63`. Never inlined: three 32 x 32 -> 64-bit products, a dozen
/// instructions each on a Cortex-M0, called `3 N` times a triangle.
#[inline(never)]
fn dot3(e: [i32; 3], a: [i32; 3]) -> i64 {
    mul_i32(e[0], a[0]) + mul_i32(e[1], a[1]) + mul_i32(e[2], a[2])
}

impl<Z: Stepper, const N: usize> Attributes for (Z, Linear<N>) {
    /// `N` numerators and their steps in 64-bit words: on the stack either
    /// way, and moved back by one product each.
    const STEPS_COPY: bool = false;
    #[inline(always)]
    fn step_x(&mut self) {
        self.0.step_x();
        // Every numerator the traversal forms is below 2^62 (module docs).
        for (v, d) in self.1.v.iter_mut().zip(&self.1.dx) {
            *v += d;
        }
    }
    #[inline(always)]
    fn step_y(&mut self) {
        self.0.step_y();
        for (v, d) in self.1.v.iter_mut().zip(&self.1.dy) {
            *v += d;
        }
    }
    /// Once per row, not per pixel: `k dx` is the difference of two
    /// numerators inside the rectangle, below `2^63` (module docs).
    #[inline(always)]
    fn advance(&mut self, k: i32) {
        self.0.advance(k);
        let k = i64::from(k);
        for (v, d) in self.1.v.iter_mut().zip(&self.1.dx) {
            *v += k * d;
        }
    }
}
