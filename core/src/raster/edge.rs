//! Edge functions and the top-left fill rule.

use super::snap::SubPoint;
use crate::num::mul_i32;

/// The edge function of the directed edge `a -> b`, biased by the fill rule
/// and ready to step across pixels.
///
/// `E(p) = (b.x - a.x) (p.y - a.y) - (b.y - a.y) (p.x - a.x)`, twice the
/// signed area of `(a, b, p)`, in subpixel units squared. For a triangle whose
/// vertices run so that its area is positive, every edge function is positive
/// inside. With all points inside the guard band (a square of side `2^15`
/// units, widened by one pixel for the step past the last sample), `|E|` stays
/// below `2^31`: twice the area of a triangle in a square of side `s` is at
/// most `s^2`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge {
    /// `E(p0) + bias` at the first sample of the traversal.
    pub value: i32,
    /// Change of `E` one pixel to the right: `-(b.y - a.y) * 2^S`.
    pub step_x: i32,
    /// Change of `E` one pixel down: `(b.x - a.x) * 2^S`.
    pub step_y: i32,
}

impl Edge {
    /// Sets up the edge `a -> b` at sample point `p0`, for `s` subpixel bits.
    ///
    /// The bias folds the top-left rule into the sign test: a sample is
    /// inside when `E > 0`, or `E == 0` on a top or left edge, which for
    /// integers is `E + bias >= 0` with bias 0 on top-left edges and -1
    /// elsewhere. With y down and positive area, a top edge runs exactly
    /// horizontally to the right (the third vertex lies below it) and a left
    /// edge runs upwards.
    ///
    /// `e` is the unbiased `E(p0)`, [`eval`]`(a, b, p0)`, which setup needs
    /// too and so computes once.
    pub fn new(a: SubPoint, b: SubPoint, e: i32, s: u32) -> Self {
        let dx = b.x - a.x;
        let dy = b.y - a.y;
        let top_left = (dy == 0 && dx > 0) || dy < 0;
        Self {
            value: e - i32::from(!top_left),
            step_x: -(dy << s),
            step_y: dx << s,
        }
    }
}

/// The unbiased edge function `E(p)` of `a -> b`.
pub(crate) fn eval(a: SubPoint, b: SubPoint, p: SubPoint) -> i32 {
    // All three points lie in the guard band widened by one pixel, so `E` is
    // twice the area of a triangle in a square of side below 2^15 + 2^8 and
    // stays below 2^31. Each product alone can reach 2^30 and their difference 2^31, so they are
    // formed in i64 and the exact difference narrowed.
    let e = mul_i32(b.x - a.x, p.y - a.y) - mul_i32(b.y - a.y, p.x - a.x);
    e as i32
}

/// Twice the signed area of the triangle `(a, b, c)`: positive when the
/// vertices run clockwise on screen (y down). Below `2^30` in magnitude inside
/// the guard band.
pub(crate) fn area2(a: SubPoint, b: SubPoint, c: SubPoint) -> i32 {
    eval(a, b, c)
}
