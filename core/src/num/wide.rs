//! The widening products: `u32 x u32 -> u64`, which every function here
//! is built on, and the signed `i32 x i32 -> i64` and `i64 x i64 -> i128`
//! made of it.
//!
//! On a Cortex-M0 a 64-bit product is a call of `__aeabi_lmul` (about 37
//! instructions), and an `i128` product of two `i64` is about ten such
//! calls; [`mul_i64`] is four [`mul_u32`] of 16-bit halves, inline, and
//! skips the partial products of zero high words.
//!
//! The split forms (`mul_u32_split` and those built on it) are compiled on
//! every target, so that the host's tests check the Cortex-M0's arithmetic;
//! off ARMv6-M only the tests call them.

use super::ARMV6M;

/// `a b` exactly, as a `u64` (at most `(2^32 - 1)^2 = 2^64 - 2^33 + 1`).
///
/// On a Cortex-M0 (ARMv6-M: no `UMULL`, and a `u64` product is a call of
/// the full 64 x 64-bit `__aeabi_lmul`) by [`mul_u32_split`]; elsewhere the
/// native widening multiply (one `UMULL` on ARMv7-M, one `MUL` on 64-bit
/// hosts); see [`ARMV6M`].
#[inline(always)]
pub(crate) const fn mul_u32(a: u32, b: u32) -> u64 {
    if ARMV6M {
        mul_u32_split(a, b)
    } else {
        // Lossless widenings (`From` is not callable in a `const fn`).
        (a as u64) * (b as u64)
    }
}

/// `a b` exactly, as an `i64` (`|a b| <= 2^62`): on a Cortex-M0 by
/// [`mul_i32_split`], elsewhere natively (`SMULL`, `IMUL`).
#[inline(always)]
pub(crate) fn mul_i32(a: i32, b: i32) -> i64 {
    if ARMV6M {
        mul_i32_split(a, b)
    } else {
        i64::from(a) * i64::from(b)
    }
}

/// `a b` exactly for an unsigned `a`, as an `i64` (`|a b| < 2^63`): the
/// [`mul_u32`] of `a` and `b`'s two's-complement word, less `a 2^32` for a
/// negative `b` (`b = u_b - 2^32`), modulo `2^64`; the exact product lies
/// in `i64`, so the residue is the product. One unsigned product and no
/// sign of the result to apply (the low words of [`crate::geom`]'s
/// entries times mesh positions).
#[inline(always)]
pub(crate) fn mul_u32_i32(a: u32, b: i32) -> i64 {
    // `a` for a negative `b`, else 0: a mask, not a branch (which LLVM
    // turns into a call of `__aeabi_lmul` on the M0).
    let fix = a & ((b >> 31) as u32);
    mul_u32(a, b as u32).wrapping_sub(u64::from(fix) << 32) as i64
}

/// `a b` exactly for a 16-bit `b`: `|a b| < 2^47`. On a Cortex-M0 two
/// 32-bit products: with `a = h 2^16 + l` (`h = a >> 16` signed, `l` the low
/// half, unsigned), `h b` lies within `2^31` and `l b` below `2^32`, so
/// `a b = (h b) 2^16 + l b` takes one shift and one 64-bit addition, no sign
/// handling (the setup's planes: edge values times vertex attributes).
#[inline(always)]
pub(crate) fn mul_i32_u16(a: i32, b: u16) -> i64 {
    if ARMV6M {
        mul_i32_u16_split(a, b)
    } else {
        i64::from(a) * i64::from(b)
    }
}

/// `a b` exactly for `|b| < 2^16`: `|a b| < 2^47`. On a Cortex-M0
/// [`mul_i32_u16`] of `|b|` and a negation (the fast setup's attribute
/// differences times its weights), elsewhere natively.
#[inline(always)]
pub(crate) fn mul_i32_s16(a: i32, b: i32) -> i64 {
    if ARMV6M {
        mul_i32_s16_split(a, b)
    } else {
        i64::from(a) * i64::from(b)
    }
}

/// [`mul_i32_s16`] by two 32-bit products of `|b|`, as
/// [`mul_i32_u16_split`], with `high 2^16` formed by its words: `(high >>
/// 16) 2^32 + (high mod 2^16) 2^16`. Written as a shift by 16 and a sum,
/// LLVM joins the two products of the weights' setup back into a call of
/// `__aeabi_lmul`; a shift of an `i64` by 32 is a move.
#[inline(always)]
fn mul_i32_s16_split(a: i32, b: i32) -> i64 {
    // |b| < 2^16: the conversion is exact.
    let m = b.unsigned_abs();
    // |a >> 16| <= 2^15 and m < 2^16: |high| < 2^31.
    let high = (a >> 16) * m as i32;
    // l < 2^16 and m < 2^16: l m < 2^32.
    let low = ((a & 0xffff) as u32) * m;
    // The low word plus `low` is below 2^33.
    let words = i64::from(high >> 16) << 32;
    let p = words + (u64::from((high as u32) << 16) + u64::from(low)) as i64;
    if b < 0 {
        -p
    } else {
        p
    }
}

/// [`mul_i32_u16`] by two 32-bit products.
#[inline(always)]
fn mul_i32_u16_split(a: i32, b: u16) -> i64 {
    // |h| <= 2^15 and b < 2^16: |h b| < 2^31.
    let high = (a >> 16) * i32::from(b);
    // l < 2^16 and b < 2^16: l b < 2^32.
    let low = ((a & 0xffff) as u32) * u32::from(b);
    (i64::from(high) << 16) + i64::from(low)
}

/// `floor(v / 2^s)` for `s` in `0..64`: on a Cortex-M0 by 32-bit shifts
/// of `v`'s words (a variable shift of an `i64` is a call of
/// `__aeabi_lasr` there), elsewhere natively.
#[inline(always)]
pub(crate) fn shr_i64(v: i64, s: u32) -> i64 {
    if ARMV6M {
        shr_i64_split(v, s)
    } else {
        v >> s
    }
}

/// [`shr_i64`] by words.
#[inline(always)]
fn shr_i64_split(v: i64, s: u32) -> i64 {
    let (hi, lo) = ((v >> 32) as i32, v as u32);
    if s >= 32 {
        // s - 32 in 0..32.
        i64::from(hi >> (s - 32))
    } else if s == 0 {
        v
    } else {
        // 1 <= s <= 31: both shifts in range.
        let low = (lo >> s) | ((hi as u32) << (32 - s));
        (i64::from(hi >> s) << 32) | i64::from(low)
    }
}

/// `v 2^l` modulo `2^64` for `l` in `0..64`: on a Cortex-M0 by 32-bit
/// shifts of the words (a variable 64-bit shift is a library call there),
/// elsewhere natively.
#[inline(always)]
pub(crate) fn shl_u64(v: u64, l: u32) -> u64 {
    if ARMV6M {
        shl_u64_split(v, l)
    } else {
        v << l
    }
}

/// [`shl_u64`] by words.
#[inline(always)]
fn shl_u64_split(v: u64, l: u32) -> u64 {
    let (hi, lo) = ((v >> 32) as u32, v as u32);
    let (hi, lo) = if l >= 32 {
        // l - 32 in 0..32.
        (lo << (l - 32), 0)
    } else if l == 0 {
        (hi, lo)
    } else {
        // 1 <= l <= 31: both shifts in range.
        ((hi << l) | (lo >> (32 - l)), lo << l)
    };
    (u64::from(hi) << 32) | u64::from(lo)
}

/// `v 2^l` for `l` in `0..63`, or `None` when it leaves `i64`: the bits
/// shifted out must all equal the sign bit, `floor(v / 2^(63 - l))` zero
/// or minus one. By [`shr_i64`] and [`shl_u64`] (by words on a Cortex-M0,
/// where the variable 64-bit shifts are library calls).
#[inline(always)]
pub(crate) fn shl_i64_checked(v: i64, l: u32) -> Option<i64> {
    let top = shr_i64(v, 63 - l);
    if top != 0 && top != -1 {
        return None;
    }
    Some(shl_u64(v as u64, l) as i64)
}

/// `floor(v / 2^s)` for `s` in `0..64` and a quotient below `2^32`: on a
/// Cortex-M0 by 32-bit shifts of `v`'s words (one or two shifts and an
/// `OR`; a variable shift of a `u64` is a library call there), elsewhere
/// natively.
#[inline(always)]
pub(crate) fn shr_u64_low(v: u64, s: u32) -> u32 {
    if ARMV6M {
        shr_u64_low_split(v, s)
    } else {
        (v >> s) as u32
    }
}

/// [`shr_u64_low`] by words.
#[inline(always)]
fn shr_u64_low_split(v: u64, s: u32) -> u32 {
    let (hi, lo) = ((v >> 32) as u32, v as u32);
    if s >= 32 {
        // s - 32 in 0..32.
        hi >> (s - 32)
    } else if s == 0 {
        lo
    } else {
        // 1 <= s <= 31: both shifts in range; the quotient's high word is
        // zero, so its low word is all of it.
        (lo >> s) | (hi << (32 - s))
    }
}

/// `a b` exactly, for `|a b| < 2^63` with `b` a 32-bit factor: on a
/// Cortex-M0 two `u32 x u32 -> u64` products of `|a|`'s words (the high one
/// below `2^31`, since `|a| b < 2^63`), elsewhere natively.
#[inline(always)]
pub(crate) fn mul_i64_u32(a: i64, b: u32) -> i64 {
    if ARMV6M {
        mul_i64_u32_split(a, b)
    } else {
        a * i64::from(b)
    }
}

/// [`mul_i64_u32`] by two `u32 x u32 -> u64` products.
#[inline(always)]
fn mul_i64_u32_split(a: i64, b: u32) -> i64 {
    let m = a.unsigned_abs();
    let (hi, lo) = ((m >> 32) as u32, m as u32);
    // |a| b = hi b 2^32 + lo b < 2^63: hi b < 2^31, and the sum of the two
    // shifted products does not carry past bit 62.
    let p = (mul_u32(hi, b) << 32).wrapping_add(mul_u32(lo, b)) as i64;
    if a < 0 {
        -p
    } else {
        p
    }
}

/// `a b` exactly, as an `i128` (`|a b| <= 2^126`): on a Cortex-M0 by
/// [`mul_i64_split`], elsewhere natively.
#[inline(always)]
pub(crate) fn mul_i64(a: i64, b: i64) -> i128 {
    if ARMV6M {
        mul_i64_split(a, b)
    } else {
        i128::from(a) * i128::from(b)
    }
}

/// `a b` exactly, as an `i128`, for an `i64` `a` and an `i32` `b` (`|a b|
/// <= 2^94`): on a Cortex-M0 from two `i32 x i32 -> i64`-sized products
/// of `a`'s halves, elsewhere natively.
#[inline(always)]
pub(crate) fn mul_i64_i32(a: i64, b: i32) -> i128 {
    if ARMV6M {
        mul_i64_i32_split(a, b)
    } else {
        i128::from(a) * i128::from(b)
    }
}

/// [`mul_i64_i32`] by halves: with `a = h 2^32 + l` (`h = a >> 32` signed,
/// `l` the low word, unsigned), `a b = (h b) 2^32 + l b`; `h b` is an
/// [`mul_i32`], and `l b` the [`mul_u32`] of `l` and `b`'s word less `l
/// 2^32` for a negative `b` (`b = u_b - 2^32`), `|l b| < 2^63`: two
/// products and no sign of the 128-bit result to apply.
#[inline(always)]
fn mul_i64_i32_split(a: i64, b: i32) -> i128 {
    let (h, l) = ((a >> 32) as i32, a as u32);
    let high = mul_i32(h, b);
    // l u_b < 2^64; less l 2^32 when b < 0: the exact l b, in -2^63..2^63.
    let low = (mul_u32(l, b as u32) as i128) - if b < 0 { i128::from(l) << 32 } else { 0 };
    (i128::from(high) << 32) + low
}

/// [`mul_i32`] from the [`mul_u32`] of the two's-complement words, its
/// high word corrected: with `a = u_a - 2^32 s_a` (`s_a` 1 for a negative
/// `a`, else 0) and `b` alike, `a b = u_a u_b - 2^32 (s_a u_b + s_b u_a) +
/// 2^64 s_a s_b`, which modulo `2^64` drops the last term and needs the
/// correction modulo `2^32` only. The exact product lies in `i64` (`|a b|
/// <= 2^62`), so the residue read as an `i64` is the product itself: no
/// absolute values, no negation of the 64-bit result.
#[inline(always)]
fn mul_i32_split(a: i32, b: i32) -> i64 {
    let (ua, ub) = (a as u32, b as u32);
    // All ones for a negative factor, else zero.
    let (sa, sb) = ((a >> 31) as u32, (b >> 31) as u32);
    let fix = (sa & ub).wrapping_add(sb & ua);
    mul_u32(ua, ub).wrapping_sub(u64::from(fix) << 32) as i64
}

/// [`mul_i64`] from the magnitudes' [`mul_u64`] and the sign: `|a| |b| <=
/// 2^126`, so the magnitude and its negation are `i128`s.
#[inline(always)]
fn mul_i64_split(a: i64, b: i64) -> i128 {
    signed(
        mul_u64(a.unsigned_abs(), b.unsigned_abs()) as i128,
        a < 0,
        b < 0,
    )
}

/// The magnitude `m` of a product, signed by its factors' signs.
#[inline(always)]
fn signed<T: core::ops::Neg<Output = T>>(m: T, a_negative: bool, b_negative: bool) -> T {
    if a_negative != b_negative {
        -m
    } else {
        m
    }
}

/// `a b` exactly, as a `u128`, from the products of the 32-bit halves
/// (those of a zero high half skipped).
#[inline(always)]
fn mul_u64(a: u64, b: u64) -> u128 {
    let (al, ah) = (a as u32, (a >> 32) as u32);
    let (bl, bh) = (b as u32, (b >> 32) as u32);
    // a b = ah bh 2^64 + (ah bl + al bh) 2^32 + al bl < 2^128.
    let mut p = u128::from(mul_u32(al, bl));
    if bh != 0 {
        p += u128::from(mul_u32(al, bh)) << 32;
    }
    if ah != 0 {
        p += u128::from(mul_u32(ah, bl)) << 32;
        if bh != 0 {
            p += u128::from(mul_u32(ah, bh)) << 64;
        }
    }
    p
}

/// `a b` from four 16 x 16 -> 32-bit products (`MULS`) and two carries.
#[inline(always)]
const fn mul_u32_split(a: u32, b: u32) -> u64 {
    let (al, ah) = (a & 0xffff, a >> 16);
    let (bl, bh) = (b & 0xffff, b >> 16);
    // Each product of two 16-bit halves is below 2^32.
    let (mid, mid_carry) = (al * bh).overflowing_add(ah * bl);
    let (lo, lo_carry) = (al * bl).overflowing_add(mid << 16);
    // The high word is floor(a b / 2^32) < 2^32: these adds cannot overflow.
    // Lossless conversions (`From` is not callable in a `const fn`).
    let hi = ah * bh + (mid >> 16) + ((mid_carry as u32) << 16) + lo_carry as u32;
    ((hi as u64) << 32) | lo as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 16-bit products are the wide ones, over the ends of both ranges.
    /// The low word of a shift is the shift, for every shift and
    /// quotients up to the top of the word.
    /// Checked left shifts by words are the wide ones, at the ends of the
    /// range and around every overflow threshold.
    #[test]
    fn checked_left_shifts_are_exact() {
        let mut rng = crate::test_rng::Rng(0x1234_5678_9abc_def1);
        for l in 0..63u32 {
            let edge = 1i64 << (62 - l);
            let mut values = [
                0,
                i64::MIN,
                i64::MIN + 1,
                -1,
                0,
                1,
                i64::MAX,
                edge - 1,
                edge,
                -edge,
                -edge - 1,
            ];
            for _ in 0..2_000 {
                values[0] = rng.next() as i64 >> (rng.next() % 64);
                for &v in &values {
                    let want = i64::try_from(i128::from(v) << l).ok();
                    assert_eq!(shl_i64_checked(v, l), want, "{v} << {l}");
                    assert_eq!(shl_u64(v as u64, l), (v as u64) << l, "{v} << {l}");
                    assert_eq!(shl_u64_split(v as u64, l), (v as u64) << l, "{v} << {l}");
                }
            }
        }
    }

    #[test]
    fn low_words_of_shifts_are_exact() {
        let mut rng = crate::test_rng::Rng(0x9e37_79b9_7f4a_7c15);
        for s in 0..64 {
            for _ in 0..2_000 {
                let q = rng.next() as u32 >> (rng.next() % 32);
                let r = rng.next() & ((1u64 << s) - 1);
                let v = (u64::from(q) << s.min(63)) | r;
                if v >> s != u64::from(q) {
                    continue; // q 2^s beyond u64
                }
                assert_eq!(shr_u64_low(v, s), q, "{v} >> {s}");
                assert_eq!(shr_u64_low_split(v, s), q, "{v} >> {s}");
            }
            let top = u64::MAX >> (32 - s.min(32));
            assert_eq!(u64::from(shr_u64_low(top, s)), top >> s, "{top} >> {s}");
            assert_eq!(
                u64::from(shr_u64_low_split(top, s)),
                top >> s,
                "{top} >> {s}"
            );
        }
    }

    #[test]
    fn sixteen_bit_products_are_exact() {
        let a_ends = [
            i32::MIN,
            i32::MIN + 1,
            -65537,
            -65536,
            -65535,
            -1,
            0,
            1,
            65535,
            65536,
            i32::MAX,
        ];
        let b_ends = [0u16, 1, 2, 255, 256, 0x7fff, 0x8000, u16::MAX];
        let mut x = 0x9e37_79b9u32;
        for k in 0..4096 {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            let a = if k < a_ends.len() {
                a_ends[k]
            } else {
                x as i32 >> (k % 31)
            };
            for &b in &b_ends {
                let want = i64::from(a) * i64::from(b);
                assert_eq!(mul_i32_u16_split(a, b), want, "{a} {b}");
                assert_eq!(mul_i32_u16(a, b), want, "{a} {b}");
                let c = x as u16;
                assert_eq!(mul_i32_u16_split(a, c), i64::from(a) * i64::from(c));
                // Shifts of every amount, on the products and their words.
                for v in [want, i64::from(a) << 31, -want - 1] {
                    for s in 0..64 {
                        assert_eq!(shr_i64_split(v, s), v >> s, "{v} >> {s}");
                        assert_eq!(shr_i64(v, s), v >> s, "{v} >> {s}");
                    }
                }
                // Signed factors of magnitude up to 2^16 - 1.
                for s in [i32::from(b), -i32::from(b), i32::from(c), -i32::from(c)] {
                    let want = i64::from(a) * i64::from(s);
                    assert_eq!(mul_i32_s16_split(a, s), want, "{a} {s}");
                    assert_eq!(mul_i32_s16(a, s), want, "{a} {s}");
                }
            }
        }
    }

    /// The small products are the wide ones, over signs and the ends of
    /// the range the callers use (`|a b| < 2^63`).
    #[test]
    fn small_products_are_exact() {
        let bs = [
            0u32,
            1,
            2,
            3,
            0xffff,
            0x1_0000,
            0x1_0001,
            0x7fff_ffff,
            u32::MAX,
        ];
        for b in bs {
            let max = i64::MAX / i64::from(b.max(1));
            let mut a = 0x1234_5678_9abc_def1u64;
            for k in 0..64 {
                a = a.rotate_left(7) ^ (a >> 3);
                let x = ((a as i64) % max.max(1)) >> (k % 60);
                for v in [x, -x, max, -max, 0, 1, -1] {
                    let want = i128::from(v) * i128::from(b);
                    assert_eq!(i128::from(mul_i64_u32_split(v, b)), want, "{v} {b}");
                    assert_eq!(i128::from(mul_i64_u32(v, b)), want, "{v} {b}");
                }
            }
        }
    }

    #[test]
    fn i64_by_i32_products_are_exact() {
        let a_ends = [
            i64::MIN,
            i64::MIN + 1,
            -(1 << 32),
            -1,
            0,
            1,
            (1 << 32) - 1,
            1 << 32,
            i64::MAX,
        ];
        let b_ends = [i32::MIN, i32::MIN + 1, -65536, -1, 0, 1, 65535, i32::MAX];
        for &a in &a_ends {
            for &b in &b_ends {
                let want = i128::from(a) * i128::from(b);
                assert_eq!(mul_i64_i32_split(a, b), want, "{a} {b}");
                assert_eq!(mul_i64_i32(a, b), want, "{a} {b}");
            }
        }
        let mut rng = crate::test_rng::Rng(0x9e37_79b9_7f4a_7c15);
        for _ in 0..10_000 {
            let x = rng.next();
            let (a, b) = (x as i64, (x >> 17) as i32);
            assert_eq!(mul_i64_i32_split(a, b), i128::from(a) * i128::from(b));
        }
    }

    #[test]
    fn products_are_exact() {
        let edges = [
            0,
            1,
            2,
            0xffff,
            0x1_0000,
            0x1_0001,
            0x8000_0000,
            0xffff_fffe,
            u32::MAX,
        ];
        let mut x = 0x1234_5678u32;
        let mut values = [0u32; 96];
        for (i, v) in values.iter_mut().enumerate() {
            x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            *v = if i < edges.len() {
                edges[i]
            } else {
                x >> (i % 32)
            };
        }
        for &a in &values {
            for &b in &values {
                let want = u64::from(a) * u64::from(b);
                assert_eq!(mul_u32(a, b), want, "{a} * {b}");
                assert_eq!(mul_u32_split(a, b), want, "{a} * {b}");
                let (sa, sb) = (a as i32, b as i32);
                let want = i64::from(sa) * i64::from(sb);
                assert_eq!((mul_i32(sa, sb), mul_i32_split(sa, sb)), (want, want));
            }
        }
        // 64-bit operands from pairs of the 32-bit ones: every sign, and
        // high halves zero, one, all ones and the extremes.
        for &ah in &values[..24] {
            for &al in &values[..24] {
                let a = (u64::from(ah) << 32) | u64::from(al);
                for &b in &values {
                    let b = (u64::from(b) << 32) | u64::from(b.rotate_left(7));
                    for (x, y) in [(a, b), (a >> 32, b), (a, b >> 32), (a >> 32, b >> 33)] {
                        assert_eq!(mul_u64(x, y), u128::from(x) * u128::from(y));
                        let (sx, sy) = (x as i64, y as i64);
                        let nx = sx.wrapping_neg();
                        for (p, q) in [(sx, sy), (nx, sy), (sy, nx)] {
                            let want = i128::from(p) * i128::from(q);
                            assert_eq!((mul_i64(p, q), mul_i64_split(p, q)), (want, want));
                        }
                    }
                }
            }
        }
        assert_eq!(mul_i64_split(i64::MIN, i64::MIN), 1 << 126);
        assert_eq!(
            mul_i64_split(i64::MIN, i64::MAX),
            -(1i128 << 126) + (1i128 << 63)
        );
        assert_eq!(mul_i32_split(i32::MIN, i32::MIN), 1 << 62);
        assert_eq!(
            mul_i32_split(i32::MIN, i32::MAX),
            -(1i64 << 62) + (1i64 << 31)
        );
    }
}
