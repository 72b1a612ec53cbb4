//! From clip space to the subpixel grid: perspective divide, viewport,
//! snapping and vertex depth.

use fixed::types::I16F16;

use crate::num::{mul_i64, mul_u32, recip_u64, Recip};
use crate::raster::Position;

/// `round(x 2^-right)`, ties towards +infinity, for `right >= 1`.
fn shift_round(x: i128, right: u32) -> i128 {
    if right >= 127 {
        return 0;
    }
    (x + (1 << (right - 1))) >> right
}

/// `k m`, exactly, for `|k| < 2^32` and a mantissa `m < 2^32` (`|k m| <
/// 2^64`; the callers' `|k| < 2^19` keep it below `2^51`).
fn times_mantissa(k: i64, r: Recip) -> i64 {
    // |k| < 2^19 here: a u32; the product below 2^51 is an i64.
    let m = mul_u32(k.unsigned_abs() as u32, r.mantissa().to_bits()) as i64;
    if k < 0 {
        -m
    } else {
        m
    }
}

/// `round(k x / w)` from the reciprocal of `w`: `k x m 2^(e - 31)`.
///
/// `|k| < 2^19`, `|x| < 2^63`, the mantissa `m < 2^32`: `k m` is below
/// `2^51` and the product below `2^114`.
fn scaled_ratio(k: i64, x: i64, r: Recip) -> i128 {
    let p = mul_i64(times_mantissa(k, r), x);
    // 1 / w = m 2^(exp - 31): shift right by 31 - exp, in 31..=94.
    shift_round(p, (31 - r.exp()) as u32)
}

/// The screen position, on the grid of `2^-s` pixel, of clip-space `c` (raw `I32F32`, `w > 0`) on a
/// `width x height` target with `s` subpixel bits, or `None` when `w <= 0`
/// or the position is off the grid's `I16F16` range (which guard-band
/// clipping excludes).
///
/// `X = round(K (x / w + 1))` with `K = W 2^(s-1)`, in subpixel units from
/// the left edge, and `Y = round(K_y (1 - y / w))`; Z is
/// `round(65535 (z / w + 1) / 2)` saturated to `0..=65535`. The reciprocal
/// of `w` is good to `2^-30` relative, so `X` and `Y` are within `2^-15`
/// units of the exact values before their rounding (below `2^15` units from
/// the origin), and Z within `2^-14`.
pub(crate) fn snap(c: &[i64; 4], width: u16, height: u16, s: u32) -> Option<Position> {
    let [x, y, z, w] = *c;
    if w <= 0 {
        return None;
    }
    let r = recip_u64(w as u64)?;
    let (kx, ky) = (i64::from(width) << (s - 1), i64::from(height) << (s - 1));
    let xs = i128::from(kx) + scaled_ratio(kx, x, r);
    let ys = i128::from(ky) - scaled_ratio(ky, y, r);
    // 65535 (z + w) m / 2^(32 - e), the product taken as 65535 m z +
    // 65535 m w (z + w may pass 2^63): each term below 2^48 2^63.
    let c = times_mantissa(65535, r);
    let zs = shift_round(mul_i64(c, z) + mul_i64(c, w), (32 - r.exp()) as u32);
    let grid = |v: i128| {
        // On the grid of 2^-s pixel, as I16F16: shift left by 16 - s.
        i32::try_from(v)
            .ok()
            .and_then(|v| v.checked_mul(1 << (16 - s)))
            .map(I16F16::from_bits)
    };
    Some(Position::new(
        grid(xs)?,
        grid(ys)?,
        zs.clamp(0, 65535) as u16,
    ))
}

/// [`snap`] for a vertex made by guard-band or near-plane clipping, its
/// position then clamped into the guard band's grid range: `floor(W/2) -
/// 2^(14-s)` to `floor(W/2) + 2^(14-s) - 2^-s` pixels in x (the same in y),
/// the planes [`super::clip::guard_band_planes`] clip to.
///
/// The exact crossing lies inside that range (on a plane, for a vertex the
/// clipping made); the rounding of its clip coordinates, divided by a small
/// `w`, can carry the snapped position past the plane, where the
/// rasterizer would refuse the whole triangle (`OutsideGuardBand`).
/// Clamping moves it back towards its exact position, by at most that
/// rounding, far outside every sample centre of the target.
pub(crate) fn snap_in_band(c: &[i64; 4], width: u16, height: u16, s: u32) -> Option<Position> {
    let p = snap(c, width, height, s)?;
    // In I16F16 raw units: the band's edges are integers of pixels times
    // 2^16 (below 2^31: 2^(14-s) + 2^15 pixels at most), the grid step 2^(16-s).
    let band = |side: u16| {
        let centre = i32::from(side / 2);
        let g = 1i32 << (14 - s);
        ((centre - g) << 16, ((centre + g) << 16) - (1 << (16 - s)))
    };
    let (xl, xh) = band(width);
    let (yl, yh) = band(height);
    let x = I16F16::from_bits(p.x.to_bits().clamp(xl, xh));
    let y = I16F16::from_bits(p.y.to_bits().clamp(yl, yh));
    Some(Position::new(x, y, p.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A vertex a little past the right guard-band plane of a 320 x 240
    /// target at 4 subpixel bits (its last grid column: 160 + 1024 - 1/16 =
    /// 1183.9375 px) snaps one unit past it; clamped, it lies on it.
    #[test]
    fn clipped_vertices_are_clamped_into_the_band() {
        // X = K (x / w + 1) with K = 2560 units; X = 18943.75 units is
        // x / w = 65535 / 10240 for w = 1 (I32F32 raw 2^32).
        let w = 1i64 << 32;
        let x = ((65_535i128 << 32) / 10_240) as i64;
        let c = [x, 0, 0, w];
        let plain = snap(&c, 320, 240, 4).unwrap();
        assert_eq!(plain.x, I16F16::from_bits(1184 << 16));
        let clamped = snap_in_band(&c, 320, 240, 4).unwrap();
        assert_eq!(clamped.x, I16F16::from_bits((1184 << 16) - (1 << 12)));
        assert_eq!((clamped.y, clamped.z), (plain.y, plain.z));
        // The left edge: 160 - 1024 = -864 px, included; y / w = -9 is
        // Y = K_y (1 + 9) = 19,200 units, past the bottom edge 120 + 1024 -
        // 1/16 px (screen y runs down).
        let c = [-x, -9 * w, 0, w];
        let clamped = snap_in_band(&c, 320, 240, 4).unwrap();
        assert!(clamped.x >= I16F16::from_bits(-864 << 16));
        assert_eq!(clamped.y, I16F16::from_bits((1144 << 16) - (1 << 12)));
        // Inside the band nothing moves.
        let c = [w / 2, w / 3, 0, w];
        assert_eq!(snap_in_band(&c, 320, 240, 4), snap(&c, 320, 240, 4));
    }
}
