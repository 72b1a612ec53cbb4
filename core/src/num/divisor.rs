//! Division by the triangle setup's denominator without a divider: one
//! reciprocal of the divisor, then multiplications.
//!
//! The attribute planes of a triangle share one denominator `d` (twice the
//! snapped area, `1..=2^30`), and their setup needs the floor quotient and
//! remainder of a few `i64` numerators by it. On a Cortex-M0 an `i64`
//! division is a call of `__aeabi_ldivmod` (about 250 instructions); here
//! [`Divisor::new`] takes the reciprocal once per triangle and
//! [`Divisor::div_floor`] then costs at most four `u32 x u32 -> u64`
//! products ([`mul_u32`]), two when the quotient is below `2^32` (as the
//! setup's are), and at most four compare-and-subtract corrections. No
//! `u64` or `i128` division, no `u64` product. Off ARM, where a 64-bit
//! division is one instruction, [`Divisor::div_floor`] divides natively;
//! the quotients are the same integers either way.
//!
//! The method is schoolbook long division in 32-bit digits with the
//! divisor normalized to `[2^31, 2^32)` and each two-digit step's quotient
//! digit estimated from the reciprocal `V = floor((2^64 - 1) / norm)`, as in
//! Moller and Granlund, "Improved division by invariant integers" (2011);
//! the step here is a simpler one with its own bound (two corrections),
//! proved at [`Divisor::div21`].

use super::bits::lz32;
use super::recip::recip_mantissa_newton;
use super::wide::{mul_u32, shr_u64_low};
use super::WIDE_DIVIDE;

/// A divisor `d` (`1..=2^32 - 1`; the setup's are `1..=2^30`) prepared for
/// exact division of any `i64` by multiplication.
///
/// # Guarantees
///
/// [`div_floor`](Self::div_floor) gives exactly `n.div_euclid(d)` and
/// `n.rem_euclid(d)` for every `i64` `n`, and [`div_round`](Self::div_round)
/// exactly `(n + d / 2).div_euclid(d)` wherever `n + d / 2` is an `i64`
/// (the setup's `|n| < 2^62`): integers, no rounding error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Divisor {
    /// `d << shift`, in `[2^31, 2^32)`.
    norm: u32,
    /// The normalization shift, `leading_zeros(d)`, in `0..=31`.
    shift: u32,
    /// `floor((2^64 - 1) / norm) - 2^32`, in `1..2^32` (`norm = 2^31`
    /// gives `2^32 - 1`, `norm = 2^32 - 1` gives 1).
    v: u32,
}

impl Divisor {
    /// The divisor `d`, or `None` for 0.
    ///
    /// Once per triangle: a `leading_zeros` (a software routine on ARMv6-M,
    /// about 20 instructions), the mantissa of `1 / norm` (seven products) and at
    /// most three corrections; where the core divides 64-bit words
    /// ([`WIDE_DIVIDE`]), one division instead (the same `V`). A `const
    /// fn`, so that a constant divisor's reciprocal is taken at compile
    /// time.
    pub const fn new(d: u32) -> Option<Self> {
        if d == 0 {
            return None;
        }
        // 0 <= shift <= 31 and norm in [2^31, 2^32).
        let shift = lz32(d);
        let norm = d << shift;
        // V = floor((2^64 - 1) / norm) lies in [2^32 + 1, 2^33 - 1]: by
        // the divider where the core has a 64-bit one, the same integer.
        // Lossless widening (`From` is not callable in a `const fn`).
        let big = if WIDE_DIVIDE {
            u64::MAX.div_euclid(norm as u64)
        } else {
            Self::by_reciprocal(norm)
        };
        Some(Self {
            norm,
            shift,
            v: (big - (1 << 32)) as u32,
        })
    }

    /// `V = floor((2^64 - 1) / norm)` without a divider, for `norm` in
    /// `[2^31, 2^32)`: from the mantissa of `1 / norm` and at most four
    /// corrections.
    #[inline(always)]
    const fn by_reciprocal(norm: u32) -> u64 {
        // m = round(2^62 / norm), in [2^30, 2^31], within 1/2 of it (the
        // mantissa is correctly rounded), so 4 m is within 2 of 2^64 / norm:
        // |2^64 - 4 m norm| <= 2 norm, and the remainder of the estimate
        // 4 m of V, e = 2^64 - 1 - 4 m norm, lies in [-2 norm - 1, 2 norm).
        let m = recip_mantissa_newton(norm);
        // m norm < 2^31 2^32 = 2^63; 4 m norm may exceed 2^64, but e is the
        // difference modulo 2^64, and |e| < 2^34 < 2^63 read as an i64.
        let mut e = u64::MAX.wrapping_sub(mul_u32(m, norm) << 2) as i64;
        // 4 m in [2^32, 2^33]; V in (2^32, 2^33) below.
        // Lossless widenings (`From` is not callable in a `const fn`).
        let mut big = 4 * m as u64;
        let n = norm as i64;
        // Corrections to 0 <= e < norm, where big = V: from e >= -2 norm - 1
        // at most three additions of norm (two without a tie, which the
        // mantissa excludes), from e < 2 norm at most one subtraction.
        let mut k = 0;
        while k < 3 {
            if e < 0 {
                big -= 1;
                e += n;
            } else if e >= n {
                big += 1;
                e -= n;
            } else {
                break;
            }
            k += 1;
        }
        big
    }

    /// The divisor `d`.
    pub const fn get(self) -> u32 {
        self.norm >> self.shift
    }

    /// `n.div_euclid(d)` and `n.rem_euclid(d)`, the quotient rounded towards
    /// negative infinity and the remainder in `0..d`, for any `i64` `n`.
    ///
    /// For `n < 0`, with `!n = -1 - n >= 0`: if `!n = q' d + r'` then
    /// `n = (-1 - q') d + (d - 1 - r')` with `0 <= d - 1 - r' < d`, so the
    /// quotient is `!q'` and the remainder `d - 1 - r'`. Either way the
    /// division proper is of an integer in `0..2^63`.
    ///
    /// On ARM (no 64-bit divider: `__aeabi_ldivmod` is a software routine)
    /// by the reciprocal ([`Divisor::div_floor_mul`]); elsewhere by the
    /// native `div_euclid`, one instruction on a 64-bit host. Both give the
    /// same integers, which the tests check on every host.
    #[inline]
    pub fn div_floor(self, n: i64) -> (i64, u32) {
        #[cfg(target_arch = "arm")]
        {
            self.div_floor_mul(n)
        }
        #[cfg(not(target_arch = "arm"))]
        {
            let d = i64::from(self.get());
            // The remainder lies in 0..d, d < 2^32.
            (n.div_euclid(d), n.rem_euclid(d) as u32)
        }
    }

    /// [`Divisor::div_floor`] by the reciprocal: at most four `u32 x u32 ->
    /// u64` products and four corrections.
    #[cfg_attr(not(any(target_arch = "arm", test)), allow(dead_code))]
    fn div_floor_mul(self, n: i64) -> (i64, u32) {
        let negative = n < 0;
        let a = if negative { !n } else { n } as u64;
        let (q, r) = self.div_u63(a);
        // q <= a < 2^63: an i64.
        if negative {
            (!(q as i64), self.get() - 1 - r)
        } else {
            (q as i64, r)
        }
    }

    /// `floor(n / d + 1/2)`: the quotient rounded to nearest, ties towards
    /// positive infinity; `n + d / 2` must be an `i64` (the setup's
    /// numerators are below `2^62` in magnitude).
    #[inline]
    pub fn div_round(self, n: i64) -> i64 {
        self.div_floor(n + i64::from(self.get() >> 1)).0
    }

    /// The ratios `n[k] / d` as 32-bit numerators over one power of two:
    /// `(w, g)` with `w[k]` within `5/8` of `n[k] 2^g / d`, `|w[k]| <=
    /// 2^30`, and `g = 61 - shift - b` for `b` the bit length of `m =
    /// max |n[k]|`, so that `m 2^g / d` lies in `[2^28, 2^30)` and
    /// `2^-g < m / (2^28 d)`. `(0, 0)` when both are zero. `|n[k]| < 2^31`.
    ///
    /// One `u32 x u32 -> u64` product each, no division: with `a = |n[k]|`
    /// and `V = 2^32 + v = floor((2^64 - 1) / norm)`, `a 2^g / d = a
    /// 2^(61 - b) / norm`, and `a V / 2^(b + 3)` lies within
    /// `a / 2^(b + 3) < 1/8` below it (`2^64 / norm - 1 < V <= 2^64 /
    /// norm`); rounding that adds at most `1/2`. The value is below
    /// `2^b 2^(61 - b) / 2^31 = 2^30`, and so is its rounding, or equal.
    #[inline(always)]
    pub fn ratios(self, n: [i32; 2]) -> ([i32; 2], i32) {
        let m = n[0].unsigned_abs().max(n[1].unsigned_abs());
        if m == 0 {
            return ([0, 0], 0);
        }
        // m < 2^31: b in 1..=31, t in 4..=34.
        let b = 32 - lz32(m);
        let t = b + 3;
        let ratio = |k: i32| {
            let a = k.unsigned_abs();
            // a V = a 2^32 + a v < 2^b 2^33 <= 2^64: no carry out.
            let product = (u64::from(a) << 32) + mul_u32(a, self.v);
            // floor((floor(x / 2^(t-1)) + 1) / 2) = floor(x / 2^t + 1/2),
            // with no carry: the shifted product is below 2^(b + 33 - t + 1)
            // = 2^31, the result at most 2^30.
            let q = ((shr_u64_low(product, t - 1) + 1) >> 1) as i32;
            if k < 0 {
                -q
            } else {
                q
            }
        };
        // shift <= 31 and b <= 31: g in -1..=60.
        (
            [ratio(n[0]), ratio(n[1])],
            61 - self.shift as i32 - b as i32,
        )
    }

    /// `floor(a / d)` and `a mod d` for `a < 2^63`.
    ///
    /// `a 2^shift / norm` has the same quotient, and its remainder is the
    /// remainder times `2^shift`. `a 2^shift < 2^94` is the three digits
    /// `u2 u1 u0` of base `2^32`, and `u2 < 2^(shift - 1) <= 2^30 < norm`
    /// (with `u2 = 0` for `shift = 0`), so two steps of two digits by one
    /// give the quotient's high and low digits. The first step is skipped
    /// when `u2 u1 < norm`, that is when the quotient is below `2^32`.
    fn div_u63(self, a: u64) -> (u64, u32) {
        let (hi, lo) = ((a >> 32) as u32, a as u32);
        let s = self.shift;
        // (x >> 1) >> (31 - s) is x >> (32 - s) for s in 1..=31 and 0 for
        // s = 0: every shift amount stays in 0..=31.
        let u2 = (hi >> 1) >> (31 - s);
        let u1 = (hi << s) | ((lo >> 1) >> (31 - s));
        let u0 = lo << s;
        let (q1, r1) = if u2 == 0 && u1 < self.norm {
            (0, u1)
        } else {
            self.div21(u2, u1)
        };
        let (q0, r0) = self.div21(r1, u0);
        // r0 = (a mod d) 2^shift: its low shift bits are zero.
        ((u64::from(q1) << 32) | u64::from(q0), r0 >> s)
    }

    /// `floor(U / norm)` and `U mod norm` for `U = u1 2^32 + u0` with
    /// `u1 < norm` (so the quotient is below `2^32`).
    ///
    /// Estimate `q^ = floor((u1 V + u0) / 2^32)` for the true `q`, with
    /// `V = 2^32 + v`. Bounds, with `2^31 <= norm < 2^32`:
    ///
    /// - `q^ <= q`: `V <= 2^64 / norm` and `u0 / 2^32 <= u0 / norm`, so
    ///   `(u1 V + u0) / 2^32 <= u1 2^32 / norm + u0 / norm = U / norm`.
    /// - `q - q^ <= 2`: `V > (2^64 - 1) / norm - 1`, so
    ///   `U / norm - (u1 V + u0) / 2^32 < u0 (2^32 - norm) / (norm 2^32)
    ///   + u1 (1 + 1 / norm) / 2^32`; the first term is below
    ///   `(2^32 - norm) / norm <= 1`, the second below `norm / 2^32 < 1`
    ///   (as `u1 <= norm - 1`). With `q <= U / norm` and
    ///   `q^ > (u1 V + u0) / 2^32 - 1`, `q - q^ < 3`.
    ///
    /// So the remainder of the estimate, `U - q^ norm`, lies in
    /// `0..3 norm`, and at most two subtractions of `norm` correct it.
    #[inline(always)]
    fn div21(self, u1: u32, u0: u32) -> (u32, u32) {
        // u1 V = u1 2^32 + u1 v, and u1 v + u0 <= (2^32 - 1)^2 + 2^32 - 1
        // < 2^64; q^ <= q < 2^32, so the sum fits a u32.
        let mut q = u1 + ((mul_u32(u1, self.v) + u64::from(u0)) >> 32) as u32;
        let norm = u64::from(self.norm);
        // q^ norm <= U: no borrow; the difference is below 3 norm < 2^34.
        let mut r = ((u64::from(u1) << 32) | u64::from(u0)) - mul_u32(q, self.norm);
        if r >= norm {
            q += 1;
            r -= norm;
            if r >= norm {
                q += 1;
                r -= norm;
            }
        }
        // r < norm < 2^32.
        (q, r as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::Rng;

    /// The reciprocal by the table, Newton steps and corrections is the
    /// divider's `V`: every normalized divisor of a sweep, the ends of the
    /// range and a million random ones.
    #[test]
    fn the_reciprocal_is_the_quotient() {
        let mut rng = Rng(0x3c6e_f372_fe94_f82b);
        let sweep = (0..1u64 << 20).map(|k| (1u32 << 31) + (k << 11) as u32 + (k as u32 & 2047));
        let random = (0..1_000_000).map(|_| (rng.next() as u32) | 1 << 31);
        let ends = [1u32 << 31, (1 << 31) + 1, u32::MAX - 1, u32::MAX];
        for norm in sweep.chain(random).chain(ends) {
            let v = u64::MAX / u64::from(norm);
            assert_eq!(Divisor::by_reciprocal(norm), v, "norm = {norm}");
        }
    }

    fn check(d: u32, n: i64) {
        let div = Divisor::new(d).unwrap();
        let di = i64::from(d);
        let want = (n.div_euclid(di), n.rem_euclid(di) as u32);
        assert_eq!(div.div_floor_mul(n), want, "{n} / {d}");
        assert_eq!(div.div_floor(n), want, "{n} / {d}");
        if let Some(m) = n.checked_add(di / 2) {
            assert_eq!(div.div_round(n), m.div_euclid(di), "round {n} / {d}");
        }
    }

    /// The divisors of the limits: small, around the powers of two the
    /// normalization shift changes at, the setup's largest, and beyond.
    fn divisors(rng: &mut Rng) -> impl Iterator<Item = u32> + '_ {
        let fixed = [
            1,
            2,
            3,
            5,
            7,
            255,
            (1 << 16) - 1,
            1 << 16,
            (1 << 16) + 1,
            (1 << 29) - 1,
            1 << 29,
            (1 << 29) + 1,
            (1 << 30) - 1,
            1 << 30,
            (1 << 31) - 1,
            1 << 31,
            (1 << 31) + 1,
            u32::MAX - 1,
            u32::MAX,
        ];
        let random = core::iter::repeat_with(move || {
            let r = rng.next();
            // Every magnitude: 1..2^(1..=32).
            let bits = (r >> 58) as u32 % 32 + 1;
            ((r as u32) >> (32 - bits)).max(1)
        });
        fixed.into_iter().chain(random.take(200))
    }

    /// `ratios` against the exact rationals, in `i128`: each numerator
    /// within `5/8` of `n 2^g / d` (`|8 (w d - n 2^g)| <= 5 d 2^max(0, -g)`
    /// scaled to integers), at most `2^30`, and the larger in `[2^28 -
    /// 1, 2^30]`, for every divisor above and numerators of every size
    /// and sign.
    #[test]
    fn ratios_are_within_five_eighths() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        let mut rd = Rng(0x9e37_79b9_7f4a_7c15);
        for d in divisors(&mut rd) {
            let div = Divisor::new(d).unwrap();
            for _ in 0..40 {
                let r = rng.next();
                let bits = |s: u32| ((r >> s) as u32 % 31) + 1;
                let num = |v: u64, b: u32| {
                    let m = (v as u32) >> (32 - b);
                    let m = m.min((1 << 31) - 1) as i32;
                    if v & (1 << 40) != 0 {
                        -m
                    } else {
                        m
                    }
                };
                let n = [num(r, bits(33)), num(r.rotate_left(17), bits(43))];
                let (w, g) = div.ratios(n);
                if n == [0, 0] {
                    assert_eq!((w, g), ([0, 0], 0));
                    continue;
                }
                let (d128, m) = (i128::from(d), n[0].unsigned_abs().max(n[1].unsigned_abs()));
                assert_eq!(
                    g,
                    61 - lz32(d) as i32 - (32 - lz32(m)) as i32,
                    "{n:?} / {d}"
                );
                for k in 0..2 {
                    // 8 |w d 2^-g' - n 2^g''| <= 5 d 2^-g' with the powers
                    // split so both sides are integers.
                    let (up, down) = if g >= 0 {
                        (g as u32, 0)
                    } else {
                        (0, (-g) as u32)
                    };
                    let lhs = ((i128::from(w[k]) * d128) << down) - (i128::from(n[k]) << up);
                    assert!(
                        8 * lhs.abs() <= 5 * (d128 << down),
                        "{n:?} / {d}: {w:?}, {g}"
                    );
                    assert!(w[k].unsigned_abs() <= 1 << 30, "{n:?} / {d}: {w:?}");
                }
                let top = w[0].unsigned_abs().max(w[1].unsigned_abs());
                assert!(top >= (1 << 28) - 1, "{n:?} / {d}: {w:?}, {g}");
            }
        }
    }

    #[test]
    fn reciprocal_is_the_floor() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for d in divisors(&mut rng) {
            let div = Divisor::new(d).unwrap();
            assert_eq!(div.get(), d);
            let norm = u128::from(div.norm);
            assert!((1 << 31..1 << 32).contains(&norm), "{d}");
            assert_eq!(
                u128::from(div.v) + (1 << 32),
                u128::from(u64::MAX) / norm,
                "{d}"
            );
        }
        // The reciprocal depends on the normalized divisor alone: a sweep
        // of [2^31, 2^32) (each of recip_mantissa's 32 table intervals
        // about 3,000 times) and its ends.
        let mut norm: u64 = 1 << 31;
        while norm < 1 << 32 {
            let div = Divisor::new(norm as u32).unwrap();
            let want = u128::from(u64::MAX) / u128::from(norm) - (1 << 32);
            assert_eq!(u128::from(div.v), want, "{norm}");
            norm += 21_473 + norm % 11;
        }
        assert_eq!(Divisor::new(1 << 31).unwrap().v, u32::MAX);
        assert_eq!(Divisor::new(u32::MAX).unwrap().v, 1);
        assert_eq!(Divisor::new(0), None);
    }

    #[test]
    fn limits() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        for d in divisors(&mut rng) {
            let di = i64::from(d);
            let big = (1i64 << 62) - 1;
            let mut ns = heapless::Vec::<i64, 64>::new();
            for n in [
                0,
                1,
                -1,
                2,
                -2,
                big,
                -big,
                i64::MAX,
                i64::MIN,
                i64::MAX - 1,
                i64::MIN + 1,
                (1 << 49) - 1,
                -(1 << 49) + 1,
                (1 << 41) - 1,
                -(1 << 41) + 1,
                u32::MAX.into(),
                -i64::from(u32::MAX),
            ] {
                ns.push(n).unwrap();
            }
            // Multiples of d and their neighbours, near 0, near the largest
            // multiple below 2^62 and at quotients 2^32 - 1 and 2^32 (the
            // first step's skip).
            let top = big / di;
            for k in [1, 2, 3, top, top - 1, (1 << 32) - 1, 1 << 32] {
                let Some(m) = k.checked_mul(di) else { continue };
                for n in [m - 1, m, m + 1, -m - 1, -m, -m + 1] {
                    ns.push(n).unwrap();
                }
            }
            for &n in &ns {
                check(d, n);
            }
        }
    }

    #[test]
    fn random() {
        let mut rng = Rng(0x0123_4567_89ab_cdef);
        for d in divisors(&mut Rng(0xdead_beef_cafe_f00d)) {
            for _ in 0..2000 {
                let r = rng.next();
                // Every magnitude of n: shifted right by 0..64 bits, signed.
                let n = (r as i64) >> (rng.next() % 64);
                check(d, n);
            }
        }
        // The setup's ranges: numerators below 2^49, steps below 2^41, the
        // fast mode's shifted numerators below 2^62, d up to 2^30.
        for _ in 0..200_000 {
            let d = ((rng.next() >> 34) as u32 % (1 << 30)) + 1;
            let r = rng.next() as i64;
            for bits in [41, 49, 62] {
                check(d, r >> (64 - bits));
            }
        }
    }
}
