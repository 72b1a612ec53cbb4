//! The reciprocal `1 / w` for the perspective divide, without a divider.

use fixed::types::{I16F16, U1F31};

use super::bits::{lz32, lz64};
use super::wide::mul_u32;
use super::WIDE_DIVIDE;

/// `1 / w` as a mantissa and a power of two: `mantissa * 2^exp`.
///
/// # Guarantees
///
/// `mantissa` (a `U1F31`, resolution 2^-31) lies in (1/2, 1] and is the
/// correctly rounded value of `2^-exp / w`, so the relative error of the
/// pair is at most 2^-31 (half an LSB of a mantissa of at least 1/2). For
/// an `I16F16` `w` in [2^-16, 2^15), `exp` lies in [-14, 16].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Recip {
    mantissa: U1F31,
    exp: i32,
}

impl Recip {
    /// The mantissa, in (1/2, 1].
    pub const fn mantissa(self) -> U1F31 {
        self.mantissa
    }

    /// The power of two: the reciprocal is `mantissa * 2^exp`.
    pub const fn exp(self) -> i32 {
        self.exp
    }

    /// `round(x 2^shift / w)` as an `i32` (ties towards +infinity), or
    /// `None` when it does not fit; `x` is an integer and `w` the value (not
    /// the raw bits) this reciprocal was taken of.
    ///
    /// With `x` an `I16F16` raw value, `shift = 0` gives the `I16F16` raw
    /// value of `x / w`, and `shift = 14` the `I2F30` raw value. The error is
    /// at most `1/2 + |x 2^shift / w| 2^-31` LSB of the result: below
    /// 1.5 LSB for any result that fits, below 0.501 LSB for results under
    /// 2^22 (the mantissa's relative error, then the final rounding).
    pub fn mul_raw(self, x: i32, shift: u32) -> Option<i32> {
        // |x| <= 2^31 and mantissa <= 2^31: |p| <= 2^62 fits an i64.
        let m = mul_u32(x.unsigned_abs(), self.mantissa.to_bits()) as i64;
        let p = if x < 0 { -m } else { m };
        // x 2^shift / w = p 2^(exp + shift - 31): shift p right by `right`.
        let right = 31 - i64::from(self.exp) - i64::from(shift);
        if right > 0 {
            if right >= 64 {
                // |p| < 2^63 <= 2^(right - 1): rounds to 0 (or -0).
                return Some(0);
            }
            // |p| <= 2^62 and the half is at most 2^62: no overflow.
            let half = 1i64 << (right - 1);
            i32::try_from((p + half) >> right).ok()
        } else if p == 0 {
            Some(0)
        } else if right <= -32 {
            // |p| >= 1 times 2^32 cannot fit an i32.
            None
        } else {
            // 0 <= left <= 31. |p| > 2^(31 - left) cannot fit; otherwise
            // |p 2^left| <= 2^31 fits an i64 and the last check is exact.
            let left = (-right) as u32;
            if p.unsigned_abs() > 1 << (31 - left) {
                return None;
            }
            i32::try_from(p << left).ok()
        }
    }

    /// `x / w` as an `I16F16`, correctly rounded up to the bound of
    /// [`Recip::mul_raw`], or `None` when it does not fit.
    pub fn quotient(self, x: I16F16) -> Option<I16F16> {
        self.mul_raw(x.to_bits(), 0).map(I16F16::from_bits)
    }
}

/// The reciprocal of a positive `I16F16`, as mantissa and exponent.
///
/// `w` may be any positive `I16F16`, 2^-16 to 2^15 - 2^-16 (a clip-space
/// `w` after near-plane clipping is at least the near distance); `w <= 0`
/// gives `None`. The mantissa is correctly rounded (see [`Recip`]). On the
/// 32-bit cores no division: a 32-entry table (128 bytes) gives 6 bits,
/// three Newton steps `r (2 - d r)` give 31, and one remainder check rounds
/// the last bit; on a 64-bit core, one division gives the same mantissa.
///
/// ```
/// use fixel::fixed::types::{I16F16, U1F31};
/// use fixel::num::recip;
///
/// let r = recip(I16F16::from_num(4)).unwrap();
/// assert_eq!((r.mantissa(), r.exp()), (U1F31::ONE, -2)); // 1/4 exactly
///
/// // 1 / 3 = 0.333...: mantissa round(2^31 * 2/3) = 1431655765, exp -1.
/// let r = recip(I16F16::from_num(3)).unwrap();
/// assert_eq!((r.mantissa().to_bits(), r.exp()), (1_431_655_765, -1));
/// assert_eq!(r.quotient(I16F16::from_num(12)), Some(I16F16::from_num(4)));
///
/// assert_eq!(recip(I16F16::ZERO), None);
/// ```
pub fn recip(w: I16F16) -> Option<Recip> {
    let raw = w.to_bits();
    if raw <= 0 {
        return None;
    }
    // 0 < raw < 2^31, so 1 <= lz <= 31 and d lies in [2^31, 2^32): d is the
    // U1F31 value D in [1, 2) with w = D 2^(15 - lz), so 1/w = (1/D) 2^(lz - 15).
    let lz = lz32(raw as u32);
    let d = (raw as u32) << lz;
    Some(Recip {
        mantissa: U1F31::from_bits(recip_mantissa(d)),
        exp: lz as i32 - 15,
    })
}

/// The reciprocal of a positive integer `w` (`w >= 1`; 0 gives `None`), as
/// mantissa and exponent: `1 / w = mantissa * 2^exp`, `exp` in [-63, 0].
///
/// For a fixed-point `w` with `f` fraction bits (an `I32F32` raw value, say),
/// the reciprocal of the value is this one times `2^f`: add `f` to `exp`.
/// The top 32 significant bits of `w` are used (truncated, relative error
/// below 2^-31), then the mantissa is correctly rounded: relative error of
/// the pair below 2^-30. No division on the 32-bit cores (as [`recip`]).
#[inline(always)]
pub fn recip_u64(w: u64) -> Option<Recip> {
    if w == 0 {
        return None;
    }
    // 0 <= lz <= 63: d in [2^31, 2^32) is the U1F31 value D in [1, 2) with
    // w = D 2^(63 - lz) (up to the truncated bits), so 1/w = (1/D) 2^(lz - 63).
    let lz = lz64(w);
    // The top word of w 2^lz, by words (a variable shift of a u64 is a
    // library call on the M0): w's low word shifted up for lz >= 32, else
    // the high word shifted up and filled from the low one.
    let (hi, lo) = ((w >> 32) as u32, w as u32);
    let d = if lz >= 32 {
        lo << (lz - 32)
    } else if lz == 0 {
        hi
    } else {
        (hi << lz) | (lo >> (32 - lz))
    };
    Some(Recip {
        mantissa: U1F31::from_bits(recip_mantissa(d)),
        exp: lz as i32 - 63,
    })
}

/// Guesses of `1 / D` (`U1F31`) for `D` in `[1 + i/32, 1 + (i + 1)/32)`: the
/// reciprocal of the interval's midpoint, `2^31 * 64 / (65 + 2 i)`, relative
/// error at most 2^-6 over the interval.
const GUESS: [u32; 32] = {
    let mut t = [0u32; 32];
    let mut i = 0;
    while i < 32 {
        t[i] = ((1u64 << 37) / (65 + 2 * i as u64)) as u32;
        i += 1;
    }
    t
};

/// `round(2^62 / d)` for `d` in [2^31, 2^32): the `U1F31` reciprocal of the
/// `U1F31` value `d`, in (2^30, 2^31].
///
/// By one division where the core divides 64-bit words
/// ([`WIDE_DIVIDE`]), by [`recip_mantissa_newton`] elsewhere: the same
/// integer (there are no ties).
#[inline(always)]
pub(super) const fn recip_mantissa(d: u32) -> u32 {
    if WIDE_DIVIDE {
        // 2^62 + d / 2 < 2^63, and the quotient lies in (2^30, 2^31].
        // Lossless widening (`From` is not callable in a `const fn`).
        let d = d as u64;
        ((1u64 << 62) + (d >> 1)).div_euclid(d) as u32
    } else {
        recip_mantissa_newton(d)
    }
}

/// [`recip_mantissa`] without a divider: a table's guess, Newton steps
/// and a remainder check.
#[inline(always)]
pub(super) const fn recip_mantissa_newton(d: u32) -> u32 {
    // Bits 30..26 of d: the first five fraction bits of D.
    let r0 = GUESS[((d >> 26) & 31) as usize];
    // Newton: r' = r (2 - D r); the relative error goes e -> e^2, so
    // 2^-6 -> 2^-12 -> 2^-24 -> 2^-48, then a few LSB of truncation.
    //
    // The first step in 16-bit halves, 32-bit products (MULS on the M0,
    // where a u32 x u32 -> u64 product is four): with d16 = floor(d 2^-16)
    // in [2^15, 2^16) and r16 = floor(r0 2^-16) <= 2^15 (D and R in
    // U1F15), d16 r16 < 2^31 is D R in units of 2^-30, t = 2^31 - d16 r16
    // is 2 - D R there, within 2^-6 of 2^30, t16 = floor(t 2^-15) below
    // 2^16, and r16 t16 < 2^31 is the new R in units of 2^-30. Each
    // truncation moves R by at most 2^-15 relative (four of them), so the
    // error after the step is below 2^-12 + 2^-13, still squared by each
    // of the two full steps: 2^-22.8, then below 2^-45 plus truncation.
    let (d16, r16) = (d >> 16, r0 >> 16);
    let t16 = ((1u32 << 31) - d16 * r16) >> 15;
    let mut r = (r16 * t16) << 1;
    // The full steps. Bounds: r stays within 2^-11 of 1/D <= 1 (2^31 at
    // most, times 1 + 2^-11), d < 2^32, so d r < 2^63 and dr = (d r) >> 31
    // < 2^32; D r is within 2^-11 of 1, so t = 2 - D r lies within 2^-11
    // of 2^31 and r t < 2^63.
    let mut k = 0;
    while k < 2 {
        let dr = (mul_u32(d, r) >> 31) as u32; // D r in U1F31 (about 2^31)
        let t = (1u64 << 32) - dr as u64; // 2 - D r in U1F31, positive
        r = (mul_u32(r, t as u32) >> 31) as u32;
        k += 1;
    }
    // Round: r = floor(2^62 / d + 1/2) <=> -d <= 2 e < d with e = 2^62 - d r.
    // Newton's result is within a few LSB, so the loop ends in a few steps;
    // 8 steps are a hard cap (the host tests show 1 suffices). No ties:
    // 2^63 = d (2 r + 1) has no solution for d >= 2^31.
    // d r < 2^63 fits an i64, and |e| < 2^40 here, so 2 e fits too.
    // Lossless widenings (`From` is not callable in a `const fn`).
    let di = d as i64;
    let mut r = r as i64;
    let mut e = (1i64 << 62) - mul_u32(d, r as u32) as i64;
    let mut k = 0;
    while k < 8 {
        if 2 * e >= di {
            r += 1;
            e -= di;
        } else if 2 * e < -di {
            r -= 1;
            e += di;
        } else {
            break;
        }
        k += 1;
    }
    // r is in (2^30, 2^31]: fits a u32.
    r as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_of_two_are_exact() {
        for b in 0..31 {
            let r = recip(I16F16::from_bits(1 << b)).unwrap();
            assert_eq!(r.mantissa(), U1F31::ONE);
            assert_eq!(r.exp(), 16 - b);
        }
    }

    #[test]
    fn mantissa_is_correctly_rounded() {
        // Every d from 2^31 on in steps of 2^31 / 4096 (covers each table
        // interval 128 times) and the largest, checked by its remainder.
        let mut d: u64 = 1 << 31;
        while d < 1 << 32 {
            let r = i64::from(recip_mantissa(d as u32));
            assert_eq!(r, i64::from(recip_mantissa_newton(d as u32)), "d = {d}");
            let e = (1i64 << 62) - d as i64 * r;
            assert!(-(d as i64) <= 2 * e && 2 * e < d as i64, "d = {d}");
            d += (1 << 31) / 4096 + 7;
        }
        // And a million random mantissas, the ends of every table interval
        // among them.
        let mut rng = crate::test_rng::Rng(0x6a09_e667_f3bc_c909);
        for k in 0..1_000_000u32 {
            let r = rng.next() as u32;
            let d = if k < 64 {
                (1 << 31) + (k / 2) * (1 << 26) - (k % 2)
            } else {
                r | 1 << 31
            };
            let d = d.max(1 << 31);
            let r = i64::from(recip_mantissa(d));
            assert_eq!(r, i64::from(recip_mantissa_newton(d)), "d = {d}");
            let e = (1i64 << 62) - i64::from(d) * r;
            assert!(-i64::from(d) <= 2 * e && 2 * e < i64::from(d), "d = {d}");
        }
        // 2^62 / (2^32 - 1) = 2^30 + 1/4 + ...: rounds down to 2^30.
        assert_eq!(recip_mantissa(u32::MAX), 1 << 30);
        assert_eq!(recip_mantissa_newton(u32::MAX), 1 << 30);
    }

    #[test]
    fn edges() {
        assert_eq!(recip(I16F16::ZERO), None);
        assert_eq!(recip(I16F16::MIN), None);
        assert_eq!(recip(-I16F16::DELTA), None);
        let r = recip(I16F16::DELTA).unwrap(); // 1 / 2^-16 = 2^16
        assert_eq!((r.mantissa(), r.exp()), (U1F31::ONE, 16));
        assert_eq!(r.quotient(I16F16::ONE), None); // 65536 does not fit I16F16
        assert_eq!(r.mul_raw(1, 0), Some(1 << 16));
        // x 2^(16 + shift): the left-shift branches and their limits.
        assert_eq!(r.mul_raw(1, 14), Some(1 << 30));
        assert_eq!(r.mul_raw(1, 15), None);
        assert_eq!(r.mul_raw(-1, 15), Some(i32::MIN));
        assert_eq!(r.mul_raw(-1, 16), None);
        assert_eq!(r.mul_raw(0, 16), Some(0));
        let r = recip(I16F16::MAX).unwrap(); // about 2^-15
        assert_eq!(r.exp(), -14);
        assert_eq!(r.quotient(I16F16::MAX), Some(I16F16::ONE));
        assert_eq!(r.quotient(I16F16::MIN), Some(-I16F16::ONE)); // -2^15 / (2^15 - 2^-16)
        assert_eq!(r.mul_raw(i32::MAX, u32::MAX), None);
        assert_eq!(r.mul_raw(0, u32::MAX), Some(0));
        assert_eq!(r.mul_raw(1, 0), Some(0));
        // 3 / 2 in I2F30: shift 14 turns the I16F16 raw into I2F30.
        let r = recip(I16F16::from_num(2)).unwrap();
        assert_eq!(r.mul_raw(3 << 16, 14), Some(3 << 29));
    }
}
