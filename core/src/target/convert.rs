//! Conversion of the frame's colors to display formats.
//!
//! The frame stores 8-bit R, G, B (`0..=255`, 255 = full intensity). A display
//! takes one of the embedded-graphics colors; [`DisplayColor`] converts to
//! each of them, integer only:
//!
//! | display color | conversion | error against the exact value |
//! |---|---|---|
//! | [`Rgb888`] | identity | 0 |
//! | [`Rgb565`] | each channel `v` to `round(v M / 255)`, `M` = 31, 63, 31 | below 1/2 step (no ties occur) |
//! | [`Gray8`] | Rec. 601 luma, [`luma`] | 1/2 LSB, ties up |
//! | [`Gray4`] | the 8-bit luma to `round(Y 15 / 255)` | below 1/2 step of the 8-bit luma's 4-bit value |
//!
//! **Luma** is ITU-R BT.601's `Y = 0.299 R + 0.587 G + 0.114 B`, with the
//! standard's three-decimal weights taken exactly: `Y = (299 R + 587 G + 114 B)
//! / 1000` rounded to nearest, ties up. The weights sum to 1000, so a grey
//! `R = G = B = v` has luma exactly `v`. (The common `(77 R + 150 G + 29 B +
//! 128) >> 8` is 0.45 LSB off the standard at worst before its rounding; the
//! exact form costs one more multiply.) [`Gray4`] is quantized from the rounded
//! 8-bit luma, so a grey keeps the same 4-bit level as its channel would, and
//! the ordered dither works on the same 8-bit value for every format.
//!
//! **Rounding.** [`Conversion::Nearest`] rounds `x = v M / 255` to the nearest
//! level `M`-step; since 255 is odd and `v M` an integer, `x` is never exactly
//! halfway, so there are no ties. [`Conversion::Ordered`] adds the threshold
//! `(t + 1/2) / 16` of the 4 x 4 Bayer matrix ([`bayer4`], `t` in `0..=15`)
//! and takes the floor: `q = floor(x + (t + 1/2) / 16)`. Over a 4 x 4 tile every
//! `t` occurs once, so the mean of a flat color is `floor(x) + round(16 frac(x))
//! / 16`, within 1/32 of a step of `x`; `x = M` (input 255) stays `M` and `x = 0`
//! stays 0, so full and empty channels are never dithered. The matrix is
//! indexed by the pixel's frame coordinates (`x & 3`, `y & 3`), so a band
//! flushed at its row offset dithers exactly like the same rows of a full frame.
//! [`Rgb888`] and [`Gray8`] have nothing to dither: they take the 8-bit value
//! (or the rounded luma) under either conversion.
//!
//! [`flush_as`] and [`flush_at`] send a target through one of these conversions
//! in one `fill_contiguous` call.

use embedded_graphics_core::pixelcolor::{Gray4, Gray8, PixelColor, Rgb565, Rgb888};

use crate::color::Rgba;

pub use super::flush::{flush_as, flush_at};

/// How an 8-bit channel is reduced to the display's depth.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Conversion {
    /// Round to the nearest level (error below 1/2 step, no dithering).
    #[default]
    Nearest,
    /// Ordered dither with the 4 x 4 Bayer matrix, indexed by frame
    /// coordinates (a flat color's mean over a 4 x 4 tile within 1/32 step).
    Ordered,
}

/// The 4 x 4 Bayer (ordered dither) matrix, `BAYER4[y & 3][x & 3]`, values
/// `0..=15`: each appears once, and each 2 x 2 sub-tile holds one of each
/// residue class mod 4, so any 2 x 2 block is already balanced to 1/4.
/// (Bayer, "An optimum method for two-level rendition of continuous-tone
/// pictures", 1973; the recursive `M_4` from `M_2 = [[0, 2], [3, 1]]`.)
pub const BAYER4: [[u8; 4]; 4] = [[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]];

/// The Bayer threshold index `0..=15` at frame coordinates `(x, y)`.
#[inline]
pub const fn bayer4(x: u16, y: u16) -> u8 {
    // `& 3` keeps both indices in 0..=3, so the indexing cannot panic.
    BAYER4[(y & 3) as usize][(x & 3) as usize]
}

/// `n / 255` for `n <= 65534`, without a division.
///
/// With `n = 255 q + r`, `0 <= r <= 254`: `n + (n >> 8) + 1 = 256 q + r + 1 +
/// (n >> 8) - q`, and `n >> 8` is `q` or `q - 1` (`n / 256 = q - (q - r) / 256`
/// lies in `[q - 1, q + 1)` for `q <= 256`), `q - 1` exactly when `r < q`; so the sum is `256 q + r + 1` or `256
/// q + r`, both in `[256 q, 256 q + 255]` for `n < 65535`. Checked for every
/// `n` in the tests below.
#[inline]
const fn div255(n: u32) -> u32 {
    (n + (n >> 8) + 1) >> 8
}

/// The largest level of a `bits`-bit channel, `2^bits - 1`, with `bits`
/// clamped to `1..=8`.
#[inline]
const fn max_level(bits: u8) -> u32 {
    let bits = if bits < 1 {
        1
    } else if bits > 8 {
        8
    } else {
        bits
    };
    (1u32 << bits) - 1
}

/// The 8-bit `value` reduced to `bits` bits, rounded to the nearest level:
/// `round(value (2^bits - 1) / 255)`, never a tie. `bits` is clamped to
/// `1..=8`; `bits = 8` returns `value`.
///
/// ```
/// use fixel::target::convert::quantize;
/// assert_eq!(quantize(128, 5), 16); // 15.56
/// assert_eq!(quantize(255, 6), 63);
/// assert_eq!(quantize(200, 8), 200);
/// ```
#[inline]
pub const fn quantize(value: u8, bits: u8) -> u8 {
    let m = max_level(bits);
    // value * m + 127 <= 255 * 255 + 127 = 65152: within div255's range.
    // The quotient is at most m <= 255, so the cast is lossless.
    div255(value as u32 * m + 127) as u8
}

/// The 8-bit `value` reduced to `bits` bits with the ordered-dither
/// `threshold` `t` (`0..=15`, from [`bayer4`]; larger values are taken mod
/// 16): `floor(value (2^bits - 1) / 255 + (t + 1/2) / 16)`. `bits` is clamped
/// to `1..=8`. The result never exceeds `2^bits - 1`: below 255 the exact value
/// is at most `M - M / 255 < M - 1/32`, and 255 gives `M + (t + 1/2) / 16 < M +
/// 1`.
///
/// ```
/// use fixel::target::convert::quantize_dithered;
/// // 128 -> 15.56 in 5 bits: 16 where t >= 7, 15 below.
/// assert_eq!(quantize_dithered(128, 5, 6), 15);
/// assert_eq!(quantize_dithered(128, 5, 7), 16);
/// assert_eq!(quantize_dithered(255, 5, 15), 31);
/// ```
#[inline]
pub const fn quantize_dithered(value: u8, bits: u8, threshold: u8) -> u8 {
    let m = max_level(bits);
    let t = (threshold & 15) as u32;
    // floor((32 v M + 255 (2 t + 1)) / (32 * 255)); the numerator is at most
    // 32 * 255 * 255 + 255 * 31 = 2,088,705 (fits u32 by far), and shifting
    // out the 32 first is exact for a floor of a floor. After the shift it is
    // at most 65,272, within div255's range.
    let n = (32 * value as u32 * m + 255 * (2 * t + 1)) >> 5;
    div255(n) as u8
}

/// ITU-R BT.601 luma of 8-bit R, G, B: `(299 R + 587 G + 114 B) / 1000`
/// rounded to nearest, ties up, in `0..=255`; a grey `(v, v, v)` gives `v`.
///
/// ```
/// use fixel::target::convert::luma;
/// assert_eq!(luma(255, 255, 255), 255);
/// assert_eq!(luma(255, 0, 0), 76); // 76.245
/// assert_eq!(luma(0, 255, 0), 150); // 149.685
/// assert_eq!(luma(0, 0, 255), 29); // 29.07
/// ```
#[inline]
pub const fn luma(r: u8, g: u8, b: u8) -> u8 {
    // At most 1000 * 255 + 500 = 255,500: the weighted sum plus one half.
    let n = 299 * r as u32 + 587 * g as u32 + 114 * b as u32 + 500;
    // n / 1000 = (n >> 3) / 125 (a floor of a floor), and (n >> 3) / 125 =
    // ((n >> 3) * 33555) >> 22 for n >> 3 < 59,074: 125 * 33555 = 2^22 + 71,
    // so the product overshoots k / 125 by k * 71 / (125 * 2^22), below the
    // 1/125 that separates k / 125 from the next integer while k * 71 < 2^22.
    // Here k <= 31,937, and k * 33555 <= 1,071,646,035 < 2^32.
    (((n >> 3) * 33555) >> 22) as u8
}

/// A display color the frame's R, G, B convert to, integer only.
///
/// `(x, y)` are the pixel's frame coordinates (not a band's or a display's),
/// which index the ordered dither. Implemented for [`Rgb888`], [`Rgb565`],
/// [`Gray8`] and [`Gray4`]; see the [module docs](self) for each rule.
pub trait DisplayColor: PixelColor {
    /// The display color of `color` (alpha ignored) at frame pixel `(x, y)`.
    fn from_frame(color: Rgba, x: u16, y: u16, conversion: Conversion) -> Self;
}

impl DisplayColor for Rgb888 {
    /// Exact: the 8-bit channels as they are.
    #[inline]
    fn from_frame(color: Rgba, _x: u16, _y: u16, _conversion: Conversion) -> Self {
        Rgb888::new(color.r, color.g, color.b)
    }
}

impl DisplayColor for Rgb565 {
    /// 5, 6 and 5 bits by [`quantize`] or [`quantize_dithered`] (the same
    /// threshold for the three channels). The nearest conversion equals
    /// embedded-graphics' own `From<Rgb888>`.
    #[inline]
    fn from_frame(color: Rgba, x: u16, y: u16, conversion: Conversion) -> Self {
        match conversion {
            Conversion::Nearest => Rgb565::new(
                quantize(color.r, 5),
                quantize(color.g, 6),
                quantize(color.b, 5),
            ),
            Conversion::Ordered => {
                let t = bayer4(x, y);
                Rgb565::new(
                    quantize_dithered(color.r, 5, t),
                    quantize_dithered(color.g, 6, t),
                    quantize_dithered(color.b, 5, t),
                )
            }
        }
    }
}

impl DisplayColor for Gray8 {
    /// The Rec. 601 [`luma`], under either conversion.
    #[inline]
    fn from_frame(color: Rgba, _x: u16, _y: u16, _conversion: Conversion) -> Self {
        Gray8::new(luma(color.r, color.g, color.b))
    }
}

impl DisplayColor for Gray4 {
    /// The 8-bit [`luma`] reduced to 4 bits by [`quantize`] or
    /// [`quantize_dithered`].
    #[inline]
    fn from_frame(color: Rgba, x: u16, y: u16, conversion: Conversion) -> Self {
        let l = luma(color.r, color.g, color.b);
        Gray4::new(match conversion {
            Conversion::Nearest => quantize(l, 4),
            Conversion::Ordered => quantize_dithered(l, 4, bayer4(x, y)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn div255_is_exact_over_its_range() {
        for n in 0..=65534u32 {
            assert_eq!(div255(n), n / 255, "{n}");
        }
    }

    #[test]
    fn luma_matches_the_division_by_1000() {
        // Every weighted sum the channels can produce is below 255,501.
        for n in 0..=255_500u32 {
            assert_eq!(((n >> 3) * 33555) >> 22, n / 1000, "{n}");
        }
        for v in 0..=255u8 {
            assert_eq!(luma(v, v, v), v);
        }
    }

    #[test]
    fn bayer4_holds_each_threshold_once() {
        let mut seen = [false; 16];
        for y in 0..4 {
            for x in 0..4 {
                let t = usize::from(bayer4(x, y));
                assert!(!seen[t]);
                seen[t] = true;
            }
        }
        assert_eq!(bayer4(5, 6), bayer4(1, 2));
    }

    #[test]
    fn bits_are_clamped() {
        assert_eq!(quantize(255, 0), 1);
        assert_eq!(quantize(255, 9), 255);
        assert_eq!(quantize_dithered(255, 12, 3), 255);
    }
}
