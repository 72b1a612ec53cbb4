//! Snapping vertex positions to the subpixel grid, and the guard band.

use fixed::types::I16F16;

/// The guard band, in subpixel units on either side of the target's center:
/// every snapped vertex must satisfy `-GUARD <= x - cx < GUARD` (and the same
/// for y), where `cx` is the center pixel corner `(width / 2) << S`.
///
/// Where the number comes from: it keeps every vertex and every sample point
/// in a square of side `2^15` subpixel units, so an edge function (twice the
/// signed area of a triangle inside that square) stays below `2^30` in
/// magnitude, comfortably inside `i32`, and twice a triangle's area, the
/// denominator of every interpolant, is at most `2^30`. In pixels the band is
/// `2^(14 - S)`: 1024 for 4 subpixel bits, 256 for 6, 64 for 8.
pub(crate) const GUARD: i32 = 1 << 14;

/// A vertex position on the subpixel grid, relative to the target's center.
///
/// Range: both coordinates in `-GUARD..GUARD`; resolution `2^-S` pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct SubPoint {
    pub x: i32,
    pub y: i32,
}

/// `v` in units of `2^-s` pixel, rounded to nearest with ties towards
/// positive infinity: `floor(v * 2^s + 1/2)`.
///
/// `s` is in `4..=8`; the result is below `2^23` in magnitude. In `i32`:
/// `floor((b + 2^(k-1)) / 2^k) = floor((floor(b / 2^(k-1)) + 1) / 2)`, and
/// the floor by `2^(k-1)` (at least `2^7`) leaves room for the one added,
/// where the half-unit addition itself could overflow at the top of the
/// `I16F16` range (a 64-bit sum and shift are library calls on the M0).
#[inline(always)]
pub(crate) fn snap(v: I16F16, s: u32) -> i32 {
    let shift = 16 - s;
    ((v.to_bits() >> (shift - 1)) + 1) >> 1
}

/// Snaps `(x, y)` and moves it relative to the center `(cx, cy)` (subpixel
/// units), or `None` if the result lies outside the guard band.
#[inline(always)]
pub(crate) fn snap_point(x: I16F16, y: I16F16, s: u32, cx: i32, cy: i32) -> Option<SubPoint> {
    let x = snap(x, s) - cx;
    let y = snap(y, s) - cy;
    let inside = |v: i32| (-GUARD..GUARD).contains(&v);
    (inside(x) && inside(y)).then_some(SubPoint { x, y })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fx(v: f32) -> I16F16 {
        I16F16::from_num(v)
    }

    /// The `i32` form is the widened sum's, at the ends of the range and
    /// around every tie.
    #[test]
    fn snaps_in_i32_as_in_i64() {
        for s in 4..=8 {
            let shift = 16 - s;
            let check = |b: i32| {
                let want = ((i64::from(b) + (1 << (shift - 1))) >> shift) as i32;
                assert_eq!(snap(I16F16::from_bits(b), s), want, "{b} s={s}");
            };
            for b in [i32::MIN, i32::MIN + 1, -1, 0, 1, i32::MAX - 1, i32::MAX] {
                check(b);
            }
            for k in -4096..4096 {
                let tie = (k << shift) + (1 << (shift - 1));
                for d in -1..=1 {
                    check(tie + d);
                }
            }
        }
    }

    #[test]
    fn rounds_to_nearest_with_ties_up() {
        assert_eq!(snap(fx(1.0), 4), 16);
        assert_eq!(snap(fx(1.03125), 4), 17); // 16.5 units: tie goes up
        assert_eq!(snap(fx(1.03), 4), 16);
        assert_eq!(snap(fx(-1.03125), 4), -16); // -16.5: tie goes up
        assert_eq!(snap(fx(-1.04), 4), -17);
        assert_eq!(snap(I16F16::MAX, 4), 1 << 19);
        assert_eq!(snap(I16F16::MIN, 8), -(1 << 23));
    }

    #[test]
    fn guard_band_is_half_open() {
        // S = 4: the band is 1024 pixels on either side of the center.
        assert!(snap_point(fx(-1024.0), fx(0.0), 4, 0, 0).is_some());
        assert!(snap_point(fx(-1024.04), fx(0.0), 4, 0, 0).is_none());
        assert!(snap_point(fx(1023.9375), fx(0.0), 4, 0, 0).is_some());
        assert!(snap_point(fx(1024.0), fx(0.0), 4, 0, 0).is_none());
        assert!(snap_point(fx(0.0), fx(1030.0), 4, 0, 16 * 10).is_some());
    }
}
