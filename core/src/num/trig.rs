//! Sine and cosine of an angle in binary turns, without a divider or float.
//!
//! An angle is a `u32` fraction of a full turn: `turns / 2^32`, resolution
//! 2^-32 turn (about 1.5 x 10^-9 radian). Angles wrap for free (`u32`
//! wrapping addition is addition of angles modulo one turn), negation is
//! `wrapping_neg`, and `j / n` of a turn is exact whenever `n` divides 2^32
//! (a power of two); other fractions are correctly rounded to the nearest
//! `u32` angle by [`turn_fraction`].
//!
//! # Method
//!
//! The two top bits of the angle pick the quadrant; the other 30 bits `r`
//! give `x = r / 2^30` in [0, 1) of a quarter turn. One function
//! `f(r) = sin(x pi / 2)` serves the whole circle: sine and cosine in
//! quadrant 0 are `f(r)` and `f(2^30 - r)`, and the other quadrants swap and
//! negate them. `f` is the odd polynomial
//! `x + x g(x^2)`, with `g` a degree-5 polynomial in `z = x^2` (so `sin` is
//! of degree 11), fitted to `sin(pi x / 2) / x - 1` at Chebyshev points with
//! the error weighted by `x`: its approximation error is below 2.7 x 10^-11
//! (0.03 LSB of `I2F30`). `g` is evaluated by Horner's rule in unsigned
//! `U0F32` (every partial sum lies in [0, 1)), one rounded 32 x 32 -> 64-bit
//! product per coefficient: seven such products for `f`, fourteen for a
//! sine-cosine pair, no division and no table.
//!
//! # Guarantees
//!
//! - The result is `I2F30` (range [-2, 2), resolution 2^-30) and lies in
//!   [-1, 1].
//! - Error: at most 2 LSB of `I2F30` (2 x 2^-30) against the exact sine and
//!   cosine of the `u32` angle, for every angle; the host tests check 2^24
//!   angles on a grid (every 256th angle) and all `j / n` of a turn for
//!   `n <= 1024`, and measure the maximum at 1 LSB (see `ARCHITECTURE.md`).
//!   It follows that `|sin^2 + cos^2 - 1| <= 2 sqrt(2) x 2 x 2^-30 + 2^-59`,
//!   below 6 x 2^-30.
//! - Exact: at 0, 1/4, 1/2 and 3/4 turn the pair is (0, 1), (1, 0), (0, -1)
//!   and (-1, 0) exactly.
//! - Exact symmetry, bit for bit: `sin(-a) = -sin(a)`, `cos(-a) = cos(a)`,
//!   `cos(a) = sin(a + 1/4 turn)`, `sin(a + 1/2 turn) = -sin(a)`, so
//!   mirrored vertices of a tessellation are exact mirrors.

use fixed::types::I2F30;

use super::recip_u64;
use super::wide::mul_u32;

/// A quarter turn as a `u32` angle: `2^30` of the `2^32` of a full turn.
pub const QUARTER_TURN: u32 = 1 << 30;

/// A half turn as a `u32` angle.
pub const HALF_TURN: u32 = 1 << 31;

/// The coefficients of `g(z) = A1 - z (A3 - z (A5 - z (A7 - z (A9 - z A11))))`
/// as `U0F32` raw values (value `n / 2^32`), so that
/// `sin(pi x / 2) = x + x g(x^2)` for `x` in [0, 1]. Fitted in double
/// precision (interpolation of `sin(pi x / 2) / x - 1` at the 7 Chebyshev
/// points of `z` in [0, 1] with the error weighted by `x = sqrt(z)`, one
/// free level), then rounded: near the Taylor coefficients
/// `(pi/2)^(2k+1) / (2k+1)!` (`A1` is `pi / 2 - 1`). Without the fit, the
/// Taylor polynomial of the same degree errs by 5 x 10^-8 (50 LSB) at a
/// quarter turn.
const A1: u32 = 2_451_551_555;
const A3: u32 = 2_774_394_640;
const A5: u32 = 342_276_986;
const A7: u32 = 20_107_245;
const A9: u32 = 687_966;
const A11: u32 = 14_622;

/// `round(a b / 2^32)` of two `U0F32` raw values: a `U0F32` raw value.
#[inline(always)]
fn mul_hi(a: u32, b: u32) -> u32 {
    // a b <= (2^32 - 1)^2 = 2^64 - 2^33 + 1, so adding 2^31 cannot overflow,
    // and the shifted result is below 2^32.
    ((mul_u32(a, b) + (1 << 31)) >> 32) as u32
}

/// `sin(pi r / 2^31)` (the sine of `r / 2^30` of a quarter turn) as an
/// `I2F30` raw value in [0, 2^30], for `r` in [0, 2^30]; larger `r` are
/// clipped to 2^30 (the sine of a quarter turn).
fn quarter_sine(r: u32) -> i32 {
    if r >= QUARTER_TURN {
        return 1 << 30;
    }
    // z = x^2 in U0F32: r < 2^30 so r^2 < 2^60 and z < 2^32; r^2 + 2^27 at
    // most 2^60 - 2^31 + 1 + 2^27 shifted right by 28 stays below 2^32.
    let z = ((mul_u32(r, r) + (1 << 27)) >> 28) as u32;
    // Horner in U0F32. Every true partial sum is positive and below 1 (the
    // terms of the series alternate and decrease); saturating keeps the
    // rounded ones there too (only the last, g(1) = 0, can come near 0).
    let t = A9.saturating_sub(mul_hi(z, A11));
    let t = A7.saturating_sub(mul_hi(z, t));
    let t = A5.saturating_sub(mul_hi(z, t));
    let t = A3.saturating_sub(mul_hi(z, t));
    let g = A1.saturating_sub(mul_hi(z, t));
    // x + x g in I2F30: r is x in I2F30; r g < 2^30 2^32 = 2^62 is x g in
    // I2F62, rounded to I2F30. The sum is at most 2^30 (1) up to the error
    // bound; the clip keeps the stated range [0, 1] exactly.
    let xg = ((mul_u32(r, g) + (1 << 31)) >> 32) as u32;
    // r < 2^30 and xg < 2^30 (g < 1): the sum is below 2^31.
    (r + xg).min(1 << 30) as i32
}

/// The sine and cosine of `turns / 2^32` of a full turn, each `I2F30` in
/// [-1, 1] within 2 LSB (2^-29), with the exact values and symmetries of the
/// module docs. Fourteen 32 x 32 -> 64-bit products, no division.
///
/// ```
/// use fixel::fixed::types::I2F30;
/// use fixel::num::{sin_cos, QUARTER_TURN};
///
/// assert_eq!(sin_cos(0), (I2F30::ZERO, I2F30::ONE));
/// assert_eq!(sin_cos(QUARTER_TURN), (I2F30::ONE, I2F30::ZERO));
/// assert_eq!(sin_cos(3 * QUARTER_TURN), (-I2F30::ONE, I2F30::ZERO));
///
/// // 1/8 turn: both are sqrt(1/2) = 0.70710678...
/// let (s, c) = sin_cos(1 << 29);
/// assert_eq!(s, c);
/// assert!((s.to_bits() - 759_250_125).abs() <= 2);
///
/// // Exact symmetry.
/// let a = 123_456_789u32;
/// assert_eq!(sin_cos(a.wrapping_neg()).0, -sin_cos(a).0);
/// assert_eq!(sin_cos(a.wrapping_add(QUARTER_TURN)).0, sin_cos(a).1);
/// ```
pub fn sin_cos(turns: u32) -> (I2F30, I2F30) {
    let r = turns & (QUARTER_TURN - 1);
    // s = sin and c = cos of the angle within its quadrant, both in [0, 1].
    let s = quarter_sine(r);
    let c = quarter_sine(QUARTER_TURN - r);
    // Rotating by a quarter turn maps (sin, cos) to (cos, -sin).
    let (sin, cos) = match turns >> 30 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    };
    (I2F30::from_bits(sin), I2F30::from_bits(cos))
}

/// The `u32` angle nearest to `num / den` of a turn, modulo one turn
/// (`round(2^32 num / den) mod 2^32`), or `None` when `den` is 0.
///
/// Correctly rounded, with no ties (a tie would need `den` to divide
/// `2^33 num` but not `2^32 num`, so `2^33` to divide `den`), so
/// `turn_fraction(den - num, den)` is exactly `turn_fraction(num, den)`
/// negated: mirrored vertices stay exact mirrors. Exact when `den` is a
/// power of two.
///
/// No division: `1 / den` comes from [`recip_u64`] (correctly rounded
/// mantissa, relative error 2^-31), which puts the quotient within 3 of the
/// exact one, and a remainder check (one 64-bit product and at most a few
/// add-and-compare steps, capped) corrects it; the same is done first to
/// reduce `num` modulo `den`.
///
/// ```
/// use fixel::num::turn_fraction;
///
/// assert_eq!(turn_fraction(1, 4), Some(1 << 30));
/// assert_eq!(turn_fraction(5, 4), Some(1 << 30));
/// // 2^32 / 3 = 1431655765.33...
/// assert_eq!(turn_fraction(1, 3), Some(1_431_655_765));
/// assert_eq!(turn_fraction(2, 3), Some(2_863_311_531));
/// assert_eq!(turn_fraction(1, 0), None);
/// ```
pub fn turn_fraction(num: u32, den: u32) -> Option<u32> {
    let rc = recip_u64(u64::from(den))?;
    if den == 1 {
        return Some(0);
    }
    // den >= 2: 1 / den = m 2^(exp - 31) with m = rc.mantissa() raw in
    // (2^30, 2^31] and exp in [-31, -1].
    let m = rc.mantissa().to_bits();
    let right = (31 - rc.exp()) as u32; // in [32, 62]
    let d = i64::from(den);

    // num mod den. k = floor(num m 2^(exp - 31)), num m < 2^63; k is within
    // 2 of floor(num / den) (relative error 2^-31 of a quotient below 2^32,
    // then truncation), so rem = num - k den is in [-2 den, 3 den).
    let k = mul_u32(num, m) >> right;
    // k <= num / den + 1 < 2^32 and den < 2^32: k den < 2^64; the true
    // remainder is small, so the wrapping difference read as i64 is exact.
    let mut rem = u64::from(num).wrapping_sub(k.wrapping_mul(u64::from(den))) as i64;
    let mut steps = 0;
    while steps < 6 && (rem < 0 || rem >= d) {
        rem += if rem < 0 { d } else { -d };
        steps += 1;
    }
    // 0 <= n < den < 2^32 after the corrections (the cap is never reached:
    // the host tests check every den up to 1024 and random large ones).
    let n = rem.clamp(0, d - 1) as u32;

    // q = round(2^32 n / den): the estimate n m 2^(exp + 1), with n m < 2^63,
    // is within 3 of it; shifting by right - 32 = -(exp + 1) >= 0.
    let mut q = (mul_u32(n, m) >> (right - 32)) as i64;
    // e = 2^32 n - q den exactly: 2^32 n < 2^64 and q den < 2^64 + 2^34
    // wrap alike, and the true |e| < 4 den < 2^34 fits an i64.
    let mut e = (u64::from(n) << 32).wrapping_sub((q as u64).wrapping_mul(u64::from(den))) as i64;
    // Round to nearest: -den <= 2 e < den (|2 e| < 2^35 fits).
    let mut steps = 0;
    while steps < 6 {
        if 2 * e >= d {
            q += 1;
            e -= d;
        } else if 2 * e < -d {
            q -= 1;
            e += d;
        } else {
            break;
        }
        steps += 1;
    }
    // q is in [0, 2^32]: 2^32 (a full turn, from n / den just below 1) wraps
    // to 0, the same angle.
    Some(q as u32)
}

/// The sine and cosine of `num / den` of a turn ([`turn_fraction`] then
/// [`sin_cos`]), or `None` when `den` is 0: what tessellation uses for
/// the `j`-th of `n` azimuths.
///
/// ```
/// use fixel::fixed::types::I2F30;
/// use fixel::num::sin_cos_frac;
///
/// assert_eq!(sin_cos_frac(1, 2), Some((I2F30::ZERO, -I2F30::ONE)));
/// let (s, c) = sin_cos_frac(1, 12).unwrap(); // 30 degrees
/// assert!((s.to_bits() - (1 << 29)).abs() <= 2);
/// assert!((c.to_bits() - 929_887_697).abs() <= 2);
/// ```
pub fn sin_cos_frac(num: u32, den: u32) -> Option<(I2F30, I2F30)> {
    turn_fraction(num, den).map(sin_cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarters_are_exact() {
        let one = 1 << 30;
        assert_eq!(quarter_sine(0), 0);
        assert_eq!(quarter_sine(QUARTER_TURN), one);
        for (a, s, c) in [
            (0u32, 0, one),
            (1 << 30, one, 0),
            (1 << 31, 0, -one),
            (3 << 30, -one, 0),
        ] {
            let (ss, cc) = sin_cos(a);
            assert_eq!((ss.to_bits(), cc.to_bits()), (s, c), "angle {a}");
        }
    }

    #[test]
    fn symmetry_is_exact() {
        let mut a = 0x9e37_79b9u32;
        for _ in 0..10_000 {
            a = a.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let (s, c) = sin_cos(a);
            let (sn, cn) = sin_cos(a.wrapping_neg());
            assert_eq!((sn, cn), (-s, c));
            let (sq, cq) = sin_cos(a.wrapping_add(QUARTER_TURN));
            assert_eq!((sq, cq), (c, -s));
            assert_eq!(sin_cos(a.wrapping_add(HALF_TURN)), (-s, -c));
        }
    }

    #[test]
    fn fractions_are_correctly_rounded() {
        assert_eq!(turn_fraction(0, 7), Some(0));
        assert_eq!(turn_fraction(7, 7), Some(0));
        assert_eq!(turn_fraction(u32::MAX, u32::MAX), Some(0));
        assert_eq!(turn_fraction(u32::MAX - 1, u32::MAX), Some(u32::MAX));
        assert_eq!(turn_fraction(1, u32::MAX), Some(1));
        assert_eq!(turn_fraction(3, 8), Some(3 << 29));
        for den in 1..200u32 {
            for num in 0..2 * den {
                let exact = ((u64::from(num % den) << 32) + u64::from(den) / 2) / u64::from(den);
                assert_eq!(turn_fraction(num, den), Some(exact as u32), "{num}/{den}");
            }
        }
    }
}
