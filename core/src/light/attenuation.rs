//! The attenuation of point lights, `f_att = min(1, 1 / (c1 + c2 d + c3 d^2))`,
//! without a division.

use fixed::types::I16F16;

use super::LightError;
use crate::num::recip_u64;

/// `f_att = 1` in `U1F31`.
pub(super) const ATT_ONE: u32 = 1 << 31;

/// A point light's attenuation coefficients, or its constant `f_att` when
/// it does not depend on the distance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Attenuation {
    /// `c2 = c3 = 0`: `f_att = min(1, 1 / c1)`, `U1F31` in [0, 2^31].
    Constant(u32),
    /// `[c1, c2, c3]`, `I16F16` raw, each in [0, 2^31).
    Distance([u32; 3]),
}

impl Attenuation {
    /// Checks `c` (each in [0, 2^15)) and precomputes a constant `f_att`.
    pub(super) fn new(c: [I16F16; 3]) -> Result<Self, LightError> {
        let mut raw = [0u32; 3];
        for (r, c) in raw.iter_mut().zip(c) {
            *r = u32::try_from(c.to_bits()).map_err(|_| LightError::OutOfRange)?;
        }
        Ok(if raw[1] == 0 && raw[2] == 0 {
            // c1 raw < 2^31: the shift by 16 stays below 2^47.
            Self::Constant(f_att(u128::from(raw[0]) << 16))
        } else {
            Self::Distance(raw)
        })
    }

    /// `f_att` in `U1F31` at the distance `d = dm 2^e` (`dm` a mantissa
    /// below 2^32, `e` in [-62, 3], so `d < 2^35`).
    #[inline]
    pub(super) fn at(self, dm: u32, e: i32) -> u32 {
        match self {
            Self::Constant(f) => f,
            Self::Distance(c) => {
                // In units of 2^-32: c1 2^16, c2 dm 2^(e + 16), c3 dm^2 2^(2e + 16).
                // c1 < 2^31: below 2^47.
                let t1 = u128::from(c[0]) << 16;
                // c2 dm < 2^31 2^32 = 2^63; the shift e + 16 lies in
                // [-46, 19], so t2 < 2^82.
                let t2 = shift(u128::from(u64::from(c[1]) * u64::from(dm)), e + 16);
                // dm^2 < 2^64 (a u64), c3 dm^2 < 2^95; the shift 2e + 16 in
                // [-108, 22] keeps t3 below 2^117.
                let t3 = if c[2] == 0 {
                    0
                } else {
                    let d2 = u64::from(dm) * u64::from(dm);
                    shift(u128::from(c[2]) * u128::from(d2), 2 * e + 16)
                };
                // The sum is below 2^118: no overflow.
                f_att(t1 + t2 + t3)
            }
        }
    }
}

/// `x 2^s`, truncated towards 0 for `s < 0`; `|s| < 128` and no overflow
/// by the callers' bounds.
#[inline]
fn shift(x: u128, s: i32) -> u128 {
    if s >= 0 {
        x << s
    } else {
        x >> (-s)
    }
}

/// `min(1, 1 / den)` in `U1F31` for a denominator `den` in units of 2^-32
/// (so `den = 2^32` is 1); `den <= 2^32`, zero included, gives 1.
///
/// The denominator's top 64 bits go to [`recip_u64`] (relative error below
/// 2^-30 then, plus 2^-63 from the dropped bits); the result is rounded to
/// 2^-31, ties up.
pub(super) fn f_att(den: u128) -> u32 {
    if den <= 1 << 32 {
        return ATT_ONE;
    }
    // den > 2^32: 33 to 128 significant bits; sh in [0, 64].
    let sh = (128 - crate::num::lz128(den)).saturating_sub(64);
    let w = (den >> sh) as u64;
    let Some(r) = recip_u64(w) else {
        // w >= 2^32 is not zero; kept for totality.
        return 0;
    };
    // 1 / den = 2^32 / (w 2^sh) = m 2^-31 2^(x + 32 - sh) with 1/w =
    // m 2^-31 2^x; in U1F31 units: m 2^(x + 32 - sh). w > 2^32 gives
    // x = lz(w) - 63 <= -32, so right = sh - x - 32 >= 0.
    let right = (i64::from(sh) - i64::from(r.exp()) - 32).max(0) as u32;
    let m = u64::from(r.mantissa().to_bits());
    if right >= 40 {
        // m <= 2^31 < 2^(right - 1) - ...: rounds to 0.
        return 0;
    }
    // m <= 2^31 and the half is at most 2^38: no overflow; the result is at
    // most 2^31 (f_att <= 1 for den > 1).
    let half = if right == 0 { 0 } else { 1u64 << (right - 1) };
    ((m + half) >> right).min(u64::from(ATT_ONE)) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_denominators_give_one() {
        for den in [0, 1, 1 << 31, 1 << 32] {
            assert_eq!(f_att(den), ATT_ONE);
        }
    }

    #[test]
    fn powers_of_two_are_exact() {
        // den = 2^(32 + k): f_att = 2^-k, U1F31 raw 2^(31 - k).
        for k in 0..=31 {
            assert_eq!(f_att(1u128 << (32 + k)), 1 << (31 - k), "k = {k}");
        }
        // 2^-32 rounds up to 1 LSB (tie), 2^-33 and below to 0.
        assert_eq!(f_att(1u128 << 64), 1);
        assert_eq!(f_att(1u128 << 65), 0);
        assert_eq!(f_att(u128::MAX), 0);
    }

    #[test]
    fn thirds() {
        // den = 3: 2^31 / 3 = 715827882.67 -> 715827883.
        let f = f_att(3 << 32);
        assert!((i64::from(f) - 715_827_883).abs() <= 1, "{f}");
    }

    #[test]
    fn constant_and_distance() {
        let c = |a: i32, b: i32, d: i32| [a, b, d].map(I16F16::from_num);
        assert_eq!(
            Attenuation::new(c(2, 0, 0)),
            Ok(Attenuation::Constant(1 << 30))
        );
        assert_eq!(
            Attenuation::new(c(0, 0, 0)),
            Ok(Attenuation::Constant(ATT_ONE))
        );
        assert_eq!(Attenuation::new(c(0, -1, 0)), Err(LightError::OutOfRange));
        // d = 4 (dm = 2^31, e = -29): 1 + 4 + 16 = 21 with c = (1, 1, 1).
        let a = Attenuation::new(c(1, 1, 1)).unwrap();
        let f = a.at(1 << 31, -29);
        let exact2 = (1i64 << 32) / 21; // 2 * 2^31 / 21, to compare in halves
        assert!((2 * i64::from(f) - exact2).abs() <= 2, "{f}");
        // c = (0, 0, 1), d = 2^-4: den = 2^-8 < 1 -> 1.
        let a = Attenuation::new(c(0, 0, 1)).unwrap();
        assert_eq!(a.at(1 << 31, -35), ATT_ONE);
    }
}
