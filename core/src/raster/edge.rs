//! Edge functions and the top-left fill rule.

use super::snap::SubPoint;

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
    // stays below 2^31 in magnitude. Each product alone can reach 2^30 and
    // their difference could pass an i32 on the way, so both are formed
    // modulo 2^32 (wrapping): the exact difference lies in i32, so the
    // residue is the difference itself. Two 32-bit multiplies (MULS on
    // the M0), no 64-bit product.
    (b.x - a.x)
        .wrapping_mul(p.y - a.y)
        .wrapping_sub((b.y - a.y).wrapping_mul(p.x - a.x))
}

/// Twice the signed area of the triangle `(a, b, c)`: positive when the
/// vertices run clockwise on screen (y down). Below `2^30` in magnitude inside
/// the guard band.
pub(crate) fn area2(a: SubPoint, b: SubPoint, c: SubPoint) -> i32 {
    eval(a, b, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::snap::GUARD;

    /// The wrapping products give the exact edge function for points of
    /// the guard band widened by one pixel (`2^8` units at most), at its
    /// corners and inside.
    #[test]
    fn edge_functions_are_exact_in_the_widened_band() {
        let lo = -GUARD - (1 << 8);
        let hi = GUARD - 1 + (1 << 8);
        let ends = [lo, lo + 1, -1, 0, 1, hi - 1, hi];
        let wide = |a: SubPoint, b: SubPoint, p: SubPoint| {
            i64::from(b.x - a.x) * i64::from(p.y - a.y)
                - i64::from(b.y - a.y) * i64::from(p.x - a.x)
        };
        let mut rng = crate::test_rng::Rng(0x0123_4567_89ab_cdef);
        let mut pick = move || {
            let r = rng.next();
            if r % 2 == 0 {
                ends[(r >> 8) as usize % ends.len()]
            } else {
                lo + ((r >> 8) % (hi - lo + 1) as u64) as i32
            }
        };
        for _ in 0..200_000 {
            let mut point = || SubPoint {
                x: pick(),
                y: pick(),
            };
            let (a, b, p) = (point(), point(), point());
            let e = wide(a, b, p);
            // Twice the area of a triangle in the widened band: below 2^31.
            assert!(e.unsigned_abs() < 1 << 31, "{a:?} {b:?} {p:?}");
            assert_eq!(i64::from(eval(a, b, p)), e, "{a:?} {b:?} {p:?}");
        }
    }
}
