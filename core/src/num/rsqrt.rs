//! Reciprocal square root and the normalization of 3-vectors (unit normals
//! for the illumination model).

use fixed::types::{I16F16, I2F30, U1F31};

use super::bits::{bit_length_i128, bit_length_i64, lz64};
use super::wide::{mul_u32, shl_u64, shr_i64};

/// `1 / sqrt(s)` as a mantissa and a power of two: `mantissa * 2^exp`.
///
/// # Guarantees
///
/// `mantissa` (a `U1F31`, resolution 2^-31) lies in [1/2, 1] and `exp` in
/// [-31, 0]; the pair's relative error is at most `3 * 2^-31` (2^-29.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rsqrt {
    mantissa: U1F31,
    exp: i32,
}

impl Rsqrt {
    /// The mantissa, in [1/2, 1].
    pub const fn mantissa(self) -> U1F31 {
        self.mantissa
    }

    /// The power of two: the reciprocal square root is `mantissa * 2^exp`.
    pub const fn exp(self) -> i32 {
        self.exp
    }
}

/// The reciprocal square root of a positive integer, `s` in [1, 2^64).
///
/// For a fixed-point `s` with `f` fraction bits, `1 / sqrt(s 2^-f)` is this
/// result times `2^(f/2)`. `s = 0` gives `None`.
///
/// # Error bound
///
/// Relative error at most `3 * 2^-31`: `s` is scaled by an even power of two
/// into `M` in [1, 4) and `M` rounded to 32 bits (relative 2^-31, so 2^-32
/// on the root); a 48-entry table gives 6 bits, three Newton steps
/// `r (3 - M r^2) / 2` reach 2^-42 before rounding, and the last step's
/// three roundings add at most 2^-31 + 2^-32 + 2^-33. No division.
///
/// ```
/// use fixel::fixed::types::U1F31;
/// use fixel::num::rsqrt;
///
/// let r = rsqrt(1 << 40).unwrap(); // 1 / 2^20
/// assert_eq!((r.mantissa(), r.exp()), (U1F31::ONE, -20));
/// let r = rsqrt(2).unwrap(); // 0.7071067811865476 = 1518500249.99... 2^-31
/// assert!((r.mantissa().to_bits() as i64 - 1_518_500_250).abs() <= 3);
/// assert_eq!(r.exp(), 0);
/// assert_eq!(rsqrt(0), None);
/// ```
pub fn rsqrt(s: u64) -> Option<Rsqrt> {
    rsqrt_steps::<3>(s)
}

/// [`rsqrt`] with `STEPS` Newton steps (clamped to `1..=3`; relative error
/// below 2^-11.4, 2^-21.8, 3 x 2^-31 for 1, 2, 3).
pub fn rsqrt_steps<const STEPS: u32>(s: u64) -> Option<Rsqrt> {
    if s == 0 {
        return None;
    }
    // The even shift 2k puts the leading one at bit 62 or 63: m = s 2^(2k)
    // in [2^62, 2^64), M = m 2^-62 in [1, 4), k in [0, 31]. Then
    // 1/sqrt(s) = 2^k / (sqrt(M) 2^31) = (1/sqrt(M)) 2^(k - 31).
    let k = lz64(s) / 2;
    let m = shl_u64(s, 2 * k);
    Some(Rsqrt {
        mantissa: U1F31::from_bits(rsqrt_mantissa_steps::<STEPS>(m)),
        exp: k as i32 - 31,
    })
}

/// The unit vector `v / |v|` of three `I16F16`, or `None` for the zero vector.
///
/// Same as [`normalize_raw`] on the raw values: normalization does not
/// depend on the common scale, so every `I16F16` vector is accepted.
///
/// ```
/// use fixel::fixed::types::{I16F16, I2F30};
/// use fixel::num::normalize;
///
/// let n = normalize([I16F16::from_num(3), I16F16::ZERO, I16F16::from_num(-4)]).unwrap();
/// // (0.6, 0, -0.8), each within 2 LSB of I2F30 (2^-29).
/// assert!((n[0].to_bits() - 644_245_094).abs() <= 2);
/// assert_eq!(n[1], I2F30::ZERO);
/// assert!((n[2].to_bits() + 858_993_459).abs() <= 2);
/// assert_eq!(normalize([I16F16::ZERO; 3]), None);
/// ```
pub fn normalize(v: [I16F16; 3]) -> Option<[I2F30; 3]> {
    normalize_raw(v.map(I16F16::to_bits)).map(|u| u.map(I2F30::from_bits))
}

/// The unit vector `v / |v|` of three integers (any common fixed-point
/// scale), as `I2F30` raw values, or `None` for the zero vector.
///
/// # Range and error bound
///
/// Every `i32` triple but zero is accepted (the squared length, up to
/// `3 * 2^62`, is summed in a `u64`). Each component is within 2 LSB of
/// `I2F30` (2^-29) of the exact `v_i / |v|`: the reciprocal square root's
/// relative error (at most `3 * 2^-31`, see [`rsqrt`]) gives at most 1.5 LSB
/// on a component of magnitude at most 1, the final rounding 1/2. Components
/// are clipped to [-1, 1] (which only moves them towards the exact value), so
/// dot products of two results stay within [-3, 3] before any rounding.
/// A vector along an axis (two components zero) gives that axis exactly.
/// A vector within about `2^-17` of unit length (a mesh's unit normal,
/// rotated: `|v|^2` within `2^-16` of a power of four) takes the series
/// `1 - d / 2` of `1 / sqrt(1 + d)` for the reciprocal square root
/// (within `1.5 2^-31`) instead of the Newton steps.
#[inline(always)]
pub fn normalize_raw(v: [i32; 3]) -> Option<[i32; 3]> {
    along_axis(v).or_else(|| normalize_with::<3, true>(v))
}

/// The unit vector of `v` when it lies along an axis (two components zero,
/// the third not), exactly; `None` for any other. The reciprocal square
/// root alone, within its bound, may leave such a component one LSB short
/// of 1 (a tessellated lid's normal). Taken by [`normalize_raw`] and
/// [`normalize_i64`], not by the `_steps` forms the pipeline calls at
/// every sample (there the test cost the x86-64 Phong frame 1.3 %).
#[inline(always)]
fn along_axis(v: [i32; 3]) -> Option<[i32; 3]> {
    let one = |c: i32| if c < 0 { -(1 << 30) } else { 1 << 30 };
    match v {
        [0, 0, c] if c != 0 => Some([0, 0, one(c)]),
        [0, c, 0] if c != 0 => Some([0, one(c), 0]),
        [c, 0, 0] if c != 0 => Some([one(c), 0, 0]),
        _ => None,
    }
}

/// [`normalize_raw`] with `STEPS` Newton steps of the reciprocal square
/// root (clamped to `1..=3`; 3 is [`normalize_raw`]): each component within
/// 2 LSB of `I2F30` for 3 steps, `2^-21.8` (about 300 LSB) for 2 and
/// `2^-11.4` (about 0.00037) for 1, plus the rounding. Fewer steps trade
/// accuracy for 3 multiplies each (a knob of [`crate::light::Shader`]).
///
/// Inlined: Phong shading calls it at every sample (through
/// [`normalize_i64_steps`], and for a local viewer's direction); left to
/// the compiler, whether it was inlined changed from build to build with
/// unrelated code, and the x86-64 Phong frame by 4 %.
#[inline]
pub fn normalize_raw_steps<const STEPS: u32>(v: [i32; 3]) -> Option<[i32; 3]> {
    normalize_with::<STEPS, false>(v)
}

/// [`normalize_raw_steps`], and for `NEAR` near unit lengths by
/// [`near_one`] ([`normalize_raw`]'s form: a rotated unit normal's; the
/// per-sample forms, whose vectors seldom come near, do not test for it,
/// which cost the x86-64 Phong reference frame 2 %).
#[inline(always)]
fn normalize_with<const STEPS: u32, const NEAR: bool>(v: [i32; 3]) -> Option<[i32; 3]> {
    // Each square is at most 2^62, their sum at most 3 * 2^62 < 2^64.
    let s = v
        .iter()
        .map(|&c| mul_u32(c.unsigned_abs(), c.unsigned_abs()))
        .sum::<u64>();
    if s == 0 {
        return None;
    }
    let k = lz64(s) / 2;
    let m = shl_u64(s, 2 * k);
    let near = if NEAR { near_one(round_u2f30(m)) } else { None };
    let r = near.unwrap_or_else(|| rsqrt_mantissa_steps::<STEPS>(m));
    // v_i / |v| = v_i r 2^-31 2^(k - 31); in I2F30 units times 2^30:
    // v_i r 2^(k - 32), a right shift by 32 - k in [1, 32].
    let right = 32 - k;
    let unit = |c: i32| {
        // |c| <= 2^31 and r <= 2^31: |c r| <= 2^62 fits an i64; the floor
        // of p 2^(1 - right), plus one, halved, is the rounded quotient
        // without overflow (by words: a variable 64-bit shift is a library
        // call on the M0).
        let m = mul_u32(c.unsigned_abs(), r) as i64;
        let p = if c < 0 { -m } else { m };
        let q = (shr_i64(p, right - 1) + 1) >> 1;
        q.clamp(-(1 << 30), 1 << 30) as i32
    };
    // Written out: an array's `map` is an out-of-line call per component
    // on a Cortex-M0.
    Some([unit(v[0]), unit(v[1]), unit(v[2])])
}

/// The unit vector `v / |v|` of three wide integers (any common scale), as
/// `I2F30` raw values, or `None` for the zero vector.
///
/// The triple is first shifted right (rounding towards -infinity) by the
/// smallest `k` that brings every component into `i32`; that moves each
/// component by less than `2^k`, at most `2^-30` of the largest one, which
/// adds at most 1 LSB of `I2F30` to the 2 LSB of [`normalize_raw`]. Bound:
/// 3 LSB (`3 * 2^-30`) per component. Every `i128` triple but zero is
/// accepted.
pub fn normalize_wide(v: [i128; 3]) -> Option<[i32; 3]> {
    // The magnitude's bit length; |c| < 2^31 for every c after the shift.
    let bits = bit_length_i128(&v);
    let k = bits.saturating_sub(31);
    // After the shift every component lies in [-2^31, 2^31): fits an i32.
    normalize_raw(v.map(|c| (c >> k) as i32))
}

/// [`normalize_wide`] for `i64` triples, without `i128` arithmetic (the
/// vertex stage's normals): the same results, 3 LSB per component, an
/// axis exactly.
#[inline(always)]
pub fn normalize_i64(v: [i64; 3]) -> Option<[i32; 3]> {
    normalize_raw(fit_i32(v))
}

/// `v` shifted right together (rounding towards -infinity) by the smallest
/// `k` that brings every component into `i32`.
#[inline(always)]
fn fit_i32(v: [i64; 3]) -> [i32; 3] {
    // The magnitude's bit length; |c| < 2^31 for every c after the shift.
    let bits = bit_length_i64(&v);
    let k = bits.saturating_sub(31);
    // After the shift every component lies in [-2^31, 2^31): fits an i32.
    v.map(|c| shr_i64(c, k) as i32)
}

/// [`normalize_i64`] with `STEPS` Newton steps (see
/// [`normalize_raw_steps`]; 1 LSB more than its bound).
///
/// Inlined, as [`normalize_raw_steps`] is into it: Phong shading calls it
/// at every sample.
#[inline]
pub fn normalize_i64_steps<const STEPS: u32>(v: [i64; 3]) -> Option<[i32; 3]> {
    normalize_raw_steps::<STEPS>(fit_i32(v))
}

/// Guesses of `1 / sqrt(M)` (`U1F31`) for `M` in `[i/16, (i + 1)/16)`,
/// `i` in 16..64: the value at the interval's midpoint,
/// `2^31 sqrt(32 / (2 i + 1)) = 4 sqrt(2^63 / (2 i + 1))` (the last two bits
/// dropped), relative error at most 2^-6 over the interval.
const GUESS: [u32; 48] = {
    let mut t = [0u32; 48];
    let mut j = 0;
    while j < 48 {
        let i = j as u64 + 16;
        t[j] = (((1u64 << 63) / (2 * i + 1)).isqrt() << 2) as u32;
        j += 1;
    }
    t
};

/// `1 / sqrt(M)` in `U1F31`, in [2^30, 2^31], for `m` in [2^62, 2^64), the
/// `U2F62` value `M` in [1, 4), with `STEPS` Newton steps (clamped to
/// `1..=3`) after the table: relative error below 2^-11.4, 2^-21.8 and
/// 2^-31 (the roundings) for 1, 2 and 3 steps, the first of three in
/// 16-bit halves (the M0's Gouraud reference frame 23 K instructions
/// cheaper, its flat one 40 K; the same bound, measured in
/// `host-tests/tests/fixed_math.rs`).
///
/// Inlined on the Cortex-M cores (the M0's Gouraud reference frame 9.8 K
/// instructions cheaper); a call on x86-64, where inlined it made the
/// Phong reference frame 86 K instructions dearer.
#[cfg_attr(target_arch = "arm", inline(always))]
fn rsqrt_mantissa_steps<const STEPS: u32>(m: u64) -> u32 {
    let mm = round_u2f30(m);
    let steps = STEPS.clamp(1, 3);
    // m >> 58 is i = floor(16 M) in [16, 63].
    let mut r = GUESS[(m >> 58) as usize - 16];
    // Newton: r' = r (3 - M r^2) / 2; relative error e -> -(3/2) e^2 - e^3/2:
    // 2^-6 -> 2^-11.4 -> 2^-21.8 -> 2^-42.
    // Bounds: r <= 2^31 (1 + 2^-6) throughout (Newton approaches 1/sqrt(M)
    // <= 1 from below, plus rounding), so r < 2^32 and r^2 < 2^63; r2 < 2^31
    // (1 + 2^-5) and mm < 2^32, so t < 2^32 (M r^2 is within 2^-4 of 1);
    // h > 0 and h < 2^31 (1 + 2^-5) < 2^32. Each product is a u32 x u32
    // below 2^64, and each rounding half (2^30) keeps the sum below 2^64.
    let mut k = 0;
    if steps == 3 {
        // Three steps: the first in 16-bit halves, 32-bit products (MULS on
        // the M0, where a u32 x u32 -> u64 product is four). With r16 =
        // floor(r 2^-16) <= 2^15 (1 + 2^-6) (U1F15) and mm16 = floor(mm
        // 2^-16) in [2^14, 2^16) (U2F14): r16^2 < 2^31 is r^2 in U2F30, t
        // = mm16 floor(r16^2 2^-15) < 2^16 2^15.1 (a u32) is M r^2 in
        // units of 2^-29, within 2^-4 of 2^29, h = 3 2^29 - t about 2^30,
        // and r16 floor(h 2^-15) < 2^31 is the new r in units of 2^-30.
        // Each of the four truncations moves M r^2 or r by at most 2^-14
        // relative: after the step the error is below 2^-11.4 + 2^-13.5 <
        // 2^-11.1, and the two full steps take it to 2^-21.6, then below
        // 2^-42: the bound of three full steps, whose last roundings
        // dominate, for one multiply of 16-bit halves instead of three of
        // 32-bit words.
        let r16 = r >> 16;
        let t = (mm >> 16) * ((r16 * r16) >> 15);
        let h = (3u32 << 29) - t;
        r = (r16 * (h >> 15)) << 1;
        k = 1;
    }
    while k < steps {
        let r2 = ((mul_u32(r, r) + (1 << 30)) >> 31) as u32; // r^2 in U1F31
        let t = ((mul_u32(mm, r2) + (1 << 30)) >> 31) as u32; // M r^2 in U2F30
                                                              // (3 - M r^2) / 2 in U1F31 has the raw value of 3 - M r^2 in U2F30.
        let h = (3u32 << 30) - t;
        r = ((mul_u32(r, h) + (1 << 30)) >> 31) as u32;
        k += 1;
    }
    // 1/sqrt(M) lies in (1/2, 1]: clipping only moves r towards it.
    r.clamp(1 << 30, 1 << 31)
}

/// `M` (`U2F62` `m` in [2^62, 2^64)) rounded to `U2F30`, in [2^30, 2^32);
/// at the very top (`m >= 2^64 - 2^31`) the rounding would give `2^32`,
/// kept at `2^32 - 1` (relative error `2^-32`).
#[inline(always)]
fn round_u2f30(m: u64) -> u32 {
    ((m >> 32) as u32).saturating_add(((m >> 31) & 1) as u32)
}

/// `1 / sqrt(M)` in `U1F31` for `M` (`U2F30` `mm`) within `2^-16` of 1
/// or of 4 (relative): the squared length of a vector within about
/// `2^-17` of unit length (a mesh's unit normal, rotated), by the series
/// `1 / sqrt(1 + d) = 1 - d / 2 + 3 d^2 / 8 - ...` cut after its linear
/// term, `None` elsewhere. For `|d| <= 2^-16` the rest is below `(3 / 8)
/// 2^-32 < 2^-33` (relative), and the rounding adds at most half a unit of
/// the result (none near 1, where the value is exact; `2^-31` near 4,
/// where it is about `2^30`): within `1.5 2^-31` of `1 / sqrt(M)`, inside
/// the three Newton steps' bound, for no product.
#[inline(always)]
fn near_one(mm: u32) -> Option<u32> {
    // M = 1 + d, d = (mm - 2^30) 2^-30 in [0, 2^-16]: 2^31 (1 - d / 2) =
    // 2^31 - (mm - 2^30), exact.
    let above = mm.wrapping_sub(1 << 30);
    if above <= 1 << 14 {
        return Some((1 << 31) - above);
    }
    // M = 4 (1 - e), e = (2^32 - mm) 2^-32 in (0, 2^-16]: 2^31 / 2 (1 + e
    // / 2) = 2^30 + (2^32 - mm) 2^-3, rounded half up.
    let below = mm.wrapping_neg();
    if below <= 1 << 16 && below != 0 {
        return Some((1 << 30) + ((below + 4) >> 3));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_of_four_are_exact() {
        for b in 0..32 {
            let r = rsqrt(1u64 << (2 * b)).unwrap();
            assert_eq!((r.mantissa(), r.exp()), (U1F31::ONE, -b));
        }
        // 2^(2b + 1): mantissa 2^-1/2, exponent -b.
        for b in 0..32 {
            let r = rsqrt(1u64 << (2 * b + 1)).unwrap();
            assert_eq!(r.exp(), -b);
            assert!((i64::from(r.mantissa().to_bits()) - 1_518_500_250).abs() <= 3);
        }
    }

    #[test]
    fn axes_and_edges() {
        assert_eq!(rsqrt(0), None);
        assert_eq!(normalize_raw([0; 3]), None);
        let one = 1 << 30;
        let mut rng = crate::test_rng::Rng(0x7f4a_7c15_9e37_79b9);
        let random = (0..1000).map(|_| (rng.next() >> 32) as i32 >> (rng.next() % 31));
        for c in [1, 7, -1, 1 << 20, i32::MAX, i32::MIN]
            .into_iter()
            .chain(random)
        {
            if c == 0 {
                continue;
            }
            let s = c.signum();
            assert_eq!(normalize_raw([c, 0, 0]), Some([s * one, 0, 0]));
            assert_eq!(normalize_raw([0, c, 0]), Some([0, s * one, 0]));
            assert_eq!(normalize_raw([0, 0, c]), Some([0, 0, s * one]));
        }
        // The largest squared length, 3 * 2^62: (-1, -1, -1) / sqrt(3).
        // 2^30 / sqrt(3) = 619925131.1...
        let n = normalize_raw([i32::MIN; 3]).unwrap();
        for c in n {
            assert!((c + 619_925_131).abs() <= 2, "{c}");
        }
        let r = rsqrt(u64::MAX).unwrap(); // 2^-32 (1 + 2^-65)
        assert_eq!(r.exp(), -31);
        assert!(r.mantissa().to_bits() >= (1 << 30) && r.mantissa().to_bits() <= (1 << 30) + 2);
    }

    #[test]
    fn pythagorean_triples() {
        // (3, 4, 12) / 13 and (2, 3, 6) / 7 at several scales.
        for scale in [1, 3, 1000, 1 << 16, 100_000] {
            for (v, d) in [([3, 4, 12], 13i64), ([2, -3, 6], 7)] {
                let n = normalize_raw(v.map(|c| c * scale)).unwrap();
                for (c, vc) in n.iter().zip(v) {
                    // Exact: vc 2^30 / d, rounded; compared in multiplied form.
                    let exact2 = i64::from(vc) * (1 << 31);
                    assert!(
                        (i64::from(*c) * 2 * d - exact2).abs() <= 4 * d,
                        "{v:?} {scale}"
                    );
                }
            }
        }
    }

    /// Every `M` of the series' two windows, and their edges: `r` within
    /// `1.5 2^-31` of `1 / sqrt(M)` (relative; `r^2 M` within `3 2^-31`
    /// of 1, in integers), `None` just outside them.
    #[test]
    fn near_one_is_within_its_bound() {
        let check = |mm: u32| {
            let r = near_one(mm).unwrap_or_else(|| panic!("{mm} in a window"));
            assert!((1 << 30..=1 << 31).contains(&r), "{mm}: {r}");
            // r^2 mm in units of 2^-92: (1 + e)^2 = 1 + 2 e + e^2.
            let e = (u128::from(r) * u128::from(r) * u128::from(mm)) as i128 - (1i128 << 92);
            assert!(e.abs() <= 3 << 61, "{mm}: {r}, {e}");
        };
        for mm in (1 << 30)..=(1 << 30) + (1 << 14) {
            check(mm);
        }
        for mm in (u32::MAX - (1 << 16) + 1)..=u32::MAX {
            check(mm);
        }
        for mm in [
            (1 << 30) + (1 << 14) + 1,
            u32::MAX - (1 << 16),
            3 << 30,
            1 << 31,
        ] {
            assert_eq!(near_one(mm), None, "{mm}");
        }
    }
}
