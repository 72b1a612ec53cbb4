//! From clip space to the subpixel grid: perspective divide, viewport,
//! snapping and vertex depth.

use fixed::types::I16F16;

use crate::num::{recip_u64, Recip};
use crate::raster::Position;

/// `round(x 2^-right)`, ties towards +infinity, for `right >= 1`.
fn shift_round(x: i128, right: u32) -> i128 {
    if right >= 127 {
        return 0;
    }
    (x + (1 << (right - 1))) >> right
}

/// `round(k x / w)` from the reciprocal of `w`: `k x m 2^(e - 31)`.
///
/// `|k| < 2^19`, `|x| < 2^64`, the mantissa `m < 2^32`: the product is
/// below `2^115`.
fn scaled_ratio(k: i64, x: i128, r: Recip) -> i128 {
    let p = i128::from(k) * x * i128::from(r.mantissa().to_bits());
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
    let xs = i128::from(kx) + scaled_ratio(kx, x.into(), r);
    let ys = i128::from(ky) - scaled_ratio(ky, y.into(), r);
    // 65535 (z + w) / (2 w); z + w is below 2^64.
    let zw = i128::from(z) + i128::from(w);
    let zs = shift_round(
        i128::from(65535) * zw * i128::from(r.mantissa().to_bits()),
        (32 - r.exp()) as u32,
    );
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
