//! Leading zeros and bit lengths.
//!
//! ARMv6-M has no `CLZ`: `leading_zeros` is a call of `__clzsi2` (about 33
//! instructions) for each 32-bit word, and a Phong pixel needed some two
//! dozen of them. Here, on a Cortex-M0, a binary search of five tests
//! inline ([`lz32_split`]); elsewhere the native instruction. The bit
//! length of the largest of several magnitudes is that of their bitwise or,
//! one count instead of one each.

use super::ARMV6M;

/// `x.leading_zeros()`.
#[inline(always)]
pub(crate) const fn lz32(x: u32) -> u32 {
    if ARMV6M {
        lz32_split(x)
    } else {
        x.leading_zeros()
    }
}

/// `x.leading_zeros()`.
#[inline(always)]
pub(crate) fn lz64(x: u64) -> u32 {
    let hi = (x >> 32) as u32;
    if hi != 0 {
        lz32(hi)
    } else {
        32 + lz32(x as u32)
    }
}

/// `x.leading_zeros()`.
#[inline(always)]
pub(crate) fn lz128(x: u128) -> u32 {
    let hi = (x >> 64) as u64;
    if hi != 0 {
        lz64(hi)
    } else {
        64 + lz64(x as u64)
    }
}

/// The bit length of the largest magnitude in `v` (0 when all are zero):
/// `128 - leading_zeros(max |v_k|)`, taken as that of the bitwise or of the
/// magnitudes, which has the same leading one.
#[inline(always)]
pub(crate) fn bit_length_i128(v: &[i128]) -> u32 {
    128 - lz128(v.iter().fold(0, |m, c| m | c.unsigned_abs()))
}

/// [`bit_length_i128`] for `i64` values.
#[inline(always)]
pub(crate) fn bit_length_i64(v: &[i64]) -> u32 {
    64 - lz64(v.iter().fold(0, |m, c| m | c.unsigned_abs()))
}

/// `x.leading_zeros()` by halving the window twice, then the top byte's
/// count from a 256-byte table: two tests and shifts and a load, where the
/// window halved down to two bits took five (the M0's Gouraud reference
/// frame 36 K instructions cheaper, its flat one 34 K: the screen map's,
/// the setup's and the normalizations' counts).
#[inline(always)]
const fn lz32_split(x: u32) -> u32 {
    if x == 0 {
        return 32;
    }
    let (mut x, mut n) = (x, 0);
    if x >> 16 == 0 {
        n += 16;
        x <<= 16;
    }
    if x >> 24 == 0 {
        n += 8;
        x <<= 8;
    }
    n + LZ8[(x >> 24) as usize] as u32
}

/// The leading zeros of each byte value (`LZ8[0]` unused: zero is
/// counted apart).
const LZ8: [u8; 256] = {
    let mut t = [0u8; 256];
    let mut i = 1;
    while i < 256 {
        t[i] = (i as u32).leading_zeros() as u8 - 24;
        i += 1;
    }
    t
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leading_zeros_are_the_native_ones() {
        for k in 0..32 {
            for x in [
                1u32 << k,
                (1u32 << k) | 1,
                u32::MAX >> (31 - k),
                (1u32 << k).wrapping_sub(1),
            ] {
                assert_eq!(lz32_split(x), x.leading_zeros(), "{x:#x}");
                assert_eq!(lz32(x), x.leading_zeros());
            }
        }
        assert_eq!(lz32_split(0), 32);
        let mut rng = crate::test_rng::Rng(0x9e37_79b9_7f4a_7c15);
        for _ in 0..100_000 {
            let r = rng.next();
            let s = (r % 128) as u32;
            let x = u128::from(r) << 64 | u128::from(r.rotate_left(17));
            let x = x >> s;
            assert_eq!(lz32_split(x as u32), (x as u32).leading_zeros());
            assert_eq!(lz64(x as u64), (x as u64).leading_zeros());
            assert_eq!(lz128(x), x.leading_zeros());
            let v = [x as i128, -((x >> 3) as i128), (x >> 70) as i128];
            let want = v
                .iter()
                .map(|c| 128 - c.unsigned_abs().leading_zeros())
                .max();
            assert_eq!(Some(bit_length_i128(&v)), want);
            let w = v.map(|c| c as i64);
            let want = w
                .iter()
                .map(|c| 64 - c.unsigned_abs().leading_zeros())
                .max();
            assert_eq!(Some(bit_length_i64(&w)), want);
        }
        assert_eq!(bit_length_i128(&[i128::MIN, 0]), 128);
        assert_eq!(bit_length_i64(&[0, 0, 0]), 0);
        assert_eq!(lz64(0), 64);
        assert_eq!(lz128(0), 128);
    }
}
