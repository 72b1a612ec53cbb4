//! The widening product `u32 x u32 -> u64` that every function here is
//! built on.

/// `a b` exactly, as a `u64` (at most `(2^32 - 1)^2 = 2^64 - 2^33 + 1`).
///
/// On a Cortex-M0 (ARMv6-M: no `UMULL`, and a `u64` product is a call of
/// the full 64 x 64-bit `__aeabi_lmul`) by [`mul_u32_split`]; elsewhere the
/// native widening multiply (one `UMULL` on ARMv7-M, one `MUL` on 64-bit
/// hosts). ARMv6-M is told apart by `target_has_atomic = "32"`, which it
/// lacks (no compare-and-swap) and ARMv7-M has: ARM's target features, such
/// as `thumb2`, are not visible to `cfg` on a stable compiler.
#[inline(always)]
pub(crate) fn mul_u32(a: u32, b: u32) -> u64 {
    #[cfg(all(target_arch = "arm", not(target_has_atomic = "32")))]
    {
        mul_u32_split(a, b)
    }
    #[cfg(not(all(target_arch = "arm", not(target_has_atomic = "32"))))]
    {
        u64::from(a) * u64::from(b)
    }
}

/// `a b` from four 16 x 16 -> 32-bit products (`MULS`) and two carries.
#[cfg_attr(
    not(all(target_arch = "arm", not(target_has_atomic = "32"))),
    allow(dead_code)
)]
#[inline(always)]
fn mul_u32_split(a: u32, b: u32) -> u64 {
    let (al, ah) = (a & 0xffff, a >> 16);
    let (bl, bh) = (b & 0xffff, b >> 16);
    // Each product of two 16-bit halves is below 2^32.
    let (mid, mid_carry) = (al * bh).overflowing_add(ah * bl);
    let (lo, lo_carry) = (al * bl).overflowing_add(mid << 16);
    // The high word is floor(a b / 2^32) < 2^32: these adds cannot overflow.
    let hi = ah * bh + (mid >> 16) + (u32::from(mid_carry) << 16) + u32::from(lo_carry);
    (u64::from(hi) << 32) | u64::from(lo)
}

#[cfg(test)]
mod tests {
    use super::*;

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
            }
        }
    }
}
