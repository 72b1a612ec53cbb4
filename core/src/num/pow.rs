//! The power `x^n` of a unit-interval value: the specular term `cos(psi)^n`.

use fixed::types::I2F30;

use super::wide::mul_u32;

/// `x^n` for `x` in [0, 1] and any integer `n`, by binary exponentiation
/// (square and multiply) in 32 fraction bits.
///
/// # Range and clipping
///
/// `x` is an `I2F30` (range [-2, 2), resolution 2^-30). It is clipped to
/// [0, 1] first, the rule of the illumination model (`cos(psi)` is clamped
/// at 0; a value above 1 can only be a rounding excess of a dot product of
/// unit vectors). `n = 0` gives 1 (also for `x = 0`). The result is an
/// `I2F30` in [0, 1].
///
/// # Error bound
///
/// Given the input `x` exactly (after clipping), for `n >= 1`:
///
/// `|powi_unit(x, n) - x^n| <= (n - 1) 2^-33 + 2^-31`
///
/// that is `(n - 1) / 8 + 1/2` LSB of `I2F30`; for `n = 1024` below
/// 2^-22.9 (1.3e-7), ten thousand times below one 8-bit color step. The
/// bound holds for every `x`, also near 1 where `x^n` is most sensitive
/// (slope `n`). Why: every intermediate value is at most 1 and each multiply
/// rounds to nearest in `U0F32` (error at most 2^-33); if `a` and `b`
/// approximate `x^i` and `x^j` with errors `E_i` and `E_j`, then
/// `|round(a b) - x^(i+j)| <= |a| E_j + x^j E_i + 2^-33 <= E_i + E_j + 2^-33`,
/// so by induction `E_n <= (n - 1) 2^-33`, whatever the order of the
/// products (the first factor is taken as it is, without a multiply). The final rounding
/// to `I2F30` adds at most 2^-31.
///
/// # Cost
///
/// `bits(n) - 1` squarings and `ones(n) - 1` products, each one
/// 32 x 32 -> 64-bit multiply (18 for `n = 1023`, 10 for `n = 1024`, 5 for
/// `n = 32`), fewer when the power underflows to 0. Measured on a Cortex-M0
/// (QEMU, instructions a call, random inputs): about 150 for `n = 32`, 295
/// for `n = 1024`, 600 for `n = 1023`.
///
/// ```
/// use fixel::fixed::types::I2F30;
/// use fixel::num::powi_unit;
///
/// let half = I2F30::from_bits(1 << 29);
/// assert_eq!(powi_unit(half, 10), I2F30::from_bits(1 << 20)); // 2^-10, exact
/// assert_eq!(powi_unit(I2F30::ONE, 1024), I2F30::ONE);
/// assert_eq!(powi_unit(-half, 3), I2F30::ZERO); // clipped at 0
///
/// // (1 - 2^-10)^1024 = 0.36769973..., 394814589 LSB correctly rounded.
/// let x = I2F30::from_bits((1 << 30) - (1 << 20));
/// let c = powi_unit(x, 1024).to_bits();
/// assert!((c - 394_814_589).abs() <= 1023 / 8 + 1);
/// ```
pub fn powi_unit(x: I2F30, n: u32) -> I2F30 {
    let raw = x.to_bits();
    if n == 0 || raw >= I2F30::ONE.to_bits() {
        return I2F30::ONE;
    }
    if raw <= 0 {
        return I2F30::ZERO;
    }
    // 0 < raw < 2^30, so base = x in U0F32 lies in (0, 2^32): exact.
    let mut base = (raw as u32) << 2;
    // The product so far, in U0F32; `None` stands for the empty product 1
    // (2^32 does not fit a u32), so the first factor is taken exactly.
    let mut acc: Option<u32> = None;
    let mut e = n;
    loop {
        if e & 1 != 0 {
            acc = Some(acc.map_or(base, |a| mul_u0f32(a, base)));
        }
        e >>= 1;
        if e == 0 {
            break;
        }
        base = mul_u0f32(base, base);
        if base == 0 {
            // Some bit of `e` is still set, so the product becomes 0.
            return I2F30::ZERO;
        }
    }
    // n >= 1 sets some bit, so acc is Some (were it not, u32::MAX would round
    // to 1, the empty product). acc < 2^32, so (acc + 2) >> 2 <= 2^30 fits
    // an i32: round to I2F30.
    let acc = u64::from(acc.unwrap_or(u32::MAX));
    I2F30::from_bits(((acc + 2) >> 2) as i32)
}

/// `round(a b)` in `U0F32` (ties up).
///
/// No overflow: `a b <= (2^32 - 1)^2 = 2^64 - 2^33 + 1`, and adding `2^31`
/// stays below 2^64; the result is at most `min(a, b) < 2^32`.
#[inline]
fn mul_u0f32(a: u32, b: u32) -> u32 {
    ((mul_u32(a, b) + (1 << 31)) >> 32) as u32
}

/// `x^n` for one `n`, tabulated: `N = 2^B + 1` values of `x^n` at `x = i /
/// 2^B` (`B` in `1..=16`), linearly interpolated. A table per material
/// replaces [`powi_unit`]'s `bits(n) + ones(n) - 2` multiplies by one
/// lookup and one multiply.
///
/// # Range and error bound
///
/// `x` is clipped to [0, 1] as in [`powi_unit`]; the result is an `I2F30`
/// in [0, 1]. Linear interpolation between exact values is off by at most
/// `h^2 max|f''| / 8 = n (n - 1) 2^(-2B) / 8` (`h = 2^-B`), plus the
/// entries' own error ([`powi_unit`]'s bound) and one rounding: for `n =
/// 32` and `B = 8`, `0.0019` (half an 8-bit step at full specular); for `n =
/// 1024`, `B = 10` gives `0.125`. Good for low exponents and small tables;
/// the report of the host tests measures each size.
///
/// `N` that is not `2^B + 1` for `B` in `1..=16` (or 0) fails to compile
/// (a constant assertion evaluated when [`PowTable::new`] is instantiated).
/// The empty `PowTable<0>` gives 1 everywhere.
///
/// ```
/// use fixel::fixed::types::I2F30;
/// use fixel::num::{powi_unit, PowTable};
///
/// let t = PowTable::<257>::new(32);
/// let x = I2F30::from_bits(1 << 29); // 1/2, on the grid
/// assert_eq!(t.eval(x), powi_unit(x, 32));
/// let x = I2F30::from_bits(1_000_000_000); // 0.93, between entries
/// let d = (t.eval(x).to_bits() - powi_unit(x, 32).to_bits()).abs();
/// // The bound, in LSB: 32 * 31 * 2^(30 - 16) / 8, plus 32 / 8 + 2.
/// assert!(d <= 32 * 31 * 16_384 / 8 + 6);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PowTable<const N: usize> {
    values: [i32; N],
}

impl<const N: usize> PowTable<N> {
    /// `B`, checked when instantiated: `N = 2^B + 1`, `B` in `1..=16`
    /// (or `N = 0`, the empty table that [`crate::light::Shader`]'s default
    /// never builds).
    const BITS: u32 = {
        if N == 0 {
            0
        } else {
            assert!(N >= 3 && N <= (1 << 16) + 1 && (N - 1).is_power_of_two());
            (N - 1).trailing_zeros()
        }
    };
    /// The `I2F30` fraction bits below the table index: `30 - B`.
    const SHIFT: u32 = 30 - Self::BITS;

    /// The table of `x^n`: `N` calls of [`powi_unit`].
    pub fn new(n: u32) -> Self {
        let mut values = [0; N];
        for (i, v) in values.iter_mut().enumerate() {
            // i <= 2^16, so i 2^SHIFT <= 2^30 fits an i32.
            let x = I2F30::from_bits(((i as u32) << Self::SHIFT) as i32);
            *v = powi_unit(x, n).to_bits();
        }
        Self { values }
    }

    /// `x^n` by linear interpolation between the two nearest entries.
    pub fn eval(&self, x: I2F30) -> I2F30 {
        let raw = x.to_bits().clamp(0, 1 << 30);
        // raw <= 2^30: the index is at most 2^B = N - 1.
        let i = (raw >> Self::SHIFT) as usize;
        let frac = i64::from(raw & ((1 << Self::SHIFT) - 1));
        let a = self.values.get(i).copied().unwrap_or(1 << 30);
        let Some(&b) = self.values.get(i + 1) else {
            return I2F30::from_bits(a);
        };
        // Entries in [0, 2^30]: |b - a| <= 2^30 and frac < 2^29, so the
        // product is below 2^59; the result lies between a and b.
        let step = (i64::from(b - a) * frac + (1 << (Self::SHIFT - 1))) >> Self::SHIFT;
        I2F30::from_bits(a + step as i32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_meet_their_bound() {
        fn check<const N: usize>(n: u32) {
            let t = PowTable::<N>::new(n);
            let b = (N - 1).trailing_zeros() as i64;
            // n (n - 1) 2^(-2B) / 8 in LSB of I2F30 (times 2^30), rounded
            // up, plus the entries' error ((n - 1) / 8 + 1/2 LSB) and the
            // rounding. n <= 1024 and 2^(30 - 2B) <= 2^28: below 2^48.
            let n64 = i64::from(n);
            let interp = ((n64 * (n64 - 1).max(0)) << (30 - 2 * b)) / 8 + 1;
            let bound = interp + n64 / 8 + 2;
            let mut worst = 0i64;
            for k in 0..=4096i64 {
                let x = fx(((1i64 << 30) * k / 4096) as i32);
                let d = i64::from(t.eval(x).to_bits() - powi_unit(x, n).to_bits()).abs();
                worst = worst.max(d);
            }
            assert!(worst <= bound, "N = {N}, n = {n}: {worst} > {bound}");
            // Clipped as powi_unit: below 0 is 0 (1 for n = 0), above 1 is 1.
            assert_eq!(t.eval(fx(-5)), powi_unit(fx(-5), n));
            assert_eq!(t.eval(I2F30::MAX), I2F30::ONE);
        }
        for n in [0, 1, 2, 8, 32, 128, 1024] {
            check::<3>(n);
            check::<65>(n);
            check::<257>(n);
            check::<1025>(n);
        }
    }

    fn fx(raw: i32) -> I2F30 {
        I2F30::from_bits(raw)
    }

    #[test]
    fn powers_of_two_are_exact() {
        // (2^-k)^n = 2^-(k n) is representable while k n <= 30.
        for k in 1..=30 {
            for n in 1..=30 / k {
                assert_eq!(powi_unit(fx(1 << (30 - k)), n), fx(1 << (30 - k * n)));
            }
        }
        // 2^-31 rounds up to one LSB of I2F30 (ties up); 2^-32 and below to 0.
        assert_eq!(powi_unit(fx(1 << 15), 2), fx(1));
        assert_eq!(powi_unit(fx(1 << 14), 2), fx(0)); // 2^-32: rounds to 0
        assert_eq!(powi_unit(fx(1 << 29), 32), fx(0));
    }

    #[test]
    fn clipping_and_edges() {
        let one = I2F30::ONE;
        for n in [0, 1, 2, 1024, u32::MAX] {
            assert_eq!(powi_unit(one, n), one);
            assert_eq!(powi_unit(I2F30::MAX, n), one);
        }
        for x in [I2F30::MIN, fx(-1), I2F30::ZERO] {
            assert_eq!(powi_unit(x, 0), one);
            assert_eq!(powi_unit(x, 1), I2F30::ZERO);
            assert_eq!(powi_unit(x, u32::MAX), I2F30::ZERO);
        }
        // n = 1 returns the input unchanged.
        for raw in [1, 3, 12345, (1 << 30) - 1] {
            assert_eq!(powi_unit(fx(raw), 1), fx(raw));
        }
    }

    #[test]
    fn squares_and_cubes_round_to_nearest() {
        // x = 3/4: x^2 = 9/16, x^3 = 27/64, exact in I2F30.
        let x = fx(3 << 28);
        assert_eq!(powi_unit(x, 2), fx(9 << 26));
        assert_eq!(powi_unit(x, 3), fx(27 << 24));
        // x = 1 - 2^-30: x^2 = 1 - 2^-29 + 2^-60 -> 2^30 - 2 LSB.
        let x = fx((1 << 30) - 1);
        assert_eq!(powi_unit(x, 2), fx((1 << 30) - 2));
        // x^1024 = 1 - 2^-20 + ..., within the bound of 1024 / 8 + 1/2 LSB.
        let p = powi_unit(x, 1024).to_bits();
        let exact = (1 << 30) - 1024; // (1 - 2^-30)^1024 = 1 - 2^-20 + 2^-41.0 ...
        assert!((p - exact).abs() <= 128, "{p} vs {exact}");
    }
}
