//! One stored pixel: color, alpha and depth in 48 bits.

use crate::color::Rgba;

/// The depth value of the far plane and of a cleared frame.
pub const Z_FAR: u16 = u16::MAX;

/// One pixel of a frame: R, G, B, A (8 bits each) and Z (16 bits).
///
/// Exactly 6 bytes, aligned to 2 so that `z` is a naturally aligned `u16` even
/// on Cortex-M0, which has no unaligned loads. The size is asserted at compile
/// time below; every frame and band is an array of these.
///
/// `z` is the 16-bit depth of the contract: 0 at the near plane, 65535
/// ([`Z_FAR`]) at the far plane. A fragment passes the depth test when its Z is
/// strictly less than the stored one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, zerocopy::IntoBytes, zerocopy::FromBytes)]
#[repr(C)]
pub struct RgbaZ {
    /// Red, green, blue and alpha.
    pub color: Rgba,
    /// Depth, 0 = near plane, 65535 = far plane.
    pub z: u16,
}

// The 48-bit budget of the contract (ARCHITECTURE.md): a frame must never grow past it silently.
const _: () = assert!(core::mem::size_of::<RgbaZ>() == 6);
const _: () = assert!(core::mem::align_of::<RgbaZ>() == 2);

impl RgbaZ {
    /// A pixel of the given color at the far plane.
    pub const fn cleared(color: Rgba) -> Self {
        Self { color, z: Z_FAR }
    }
}

/// Sets every pixel of `pixels` to `value` in word stores: two pixels are
/// three 32-bit words, stored as such over the word-aligned part of the
/// slice (all but at most one pixel at each end), where a pixel by pixel
/// fill stores three half-words a pixel. The clear of every frame and band.
pub(crate) fn fill(pixels: &mut [RgbaZ], value: RgbaZ) {
    fill_with(pixels, value, cfg!(target_arch = "arm"));
}

/// [`fill`], the groups of eight pixels copied from twelve words in memory
/// when `copied` (the Cortex-M cores: on the M0 three pairs of
/// four-register loads and stores a group, where the twelve stores from
/// registers that LLVM emits otherwise take their registers in an order
/// no multiple store can, the full frame's clear 129,701 -> 98,524
/// instructions; on the M4F two pairs of six-register ones, where the
/// stores from registers are a multiple store of three words and an
/// address a pixel pair, 84,067 -> 69,687), stored from registers
/// otherwise (three 16-byte stores on x86-64).
fn fill_with(pixels: &mut [RgbaZ], value: RgbaZ, copied: bool) {
    use zerocopy::{FromBytes, IntoBytes};
    // Pixels are 2-aligned and 6 bytes long: when the slice starts half a
    // word in, the pixel after its first starts on a word.
    let misaligned = pixels.as_ptr() as usize % 4 != 0;
    let (head, rest) = pixels.split_at_mut(usize::from(misaligned).min(pixels.len()));
    head.fill(value);
    let pairs = rest.len() / 2;
    let (body, tail) = rest.split_at_mut(2 * pairs);
    tail.fill(value);
    // Three values, not an array in memory: kept in registers.
    let [a, b, c] = pair_words(value);
    // Eight pixels (48 bytes) at a time, then the pairs left: the groups
    // of twelve words are three 16-byte stores on x86-64, and the loop the
    // Cortex-M cores unroll four times anyway. The counts are given, not
    // found by a division (the M0 has no divider).
    let (eights, rest) = body.split_at_mut(8 * (pairs / 4));
    match <[[u32; 12]]>::mut_from_prefix_with_elems(eights.as_mut_bytes(), pairs / 4) {
        Ok((groups, _)) => {
            let pattern = [a, b, c, a, b, c, a, b, c, a, b, c];
            if copied {
                // In memory, its values unknown to the optimizer: copied,
                // not stored again from registers.
                let pattern = core::hint::black_box(pattern);
                for g in groups {
                    g.copy_from_slice(&pattern);
                }
            } else {
                // Four groups a turn (twelve 16-byte stores on x86-64,
                // where LLVM unrolls the single loop only twice).
                let mut fours = groups.chunks_exact_mut(4);
                for four in &mut fours {
                    for g in four {
                        *g = pattern;
                    }
                }
                for g in fours.into_remainder() {
                    *g = pattern;
                }
            }
        }
        // Not reached (the body is word-aligned and holds the groups);
        // filled all the same.
        Err(_) => eights.fill(value),
    }
    match <[[u32; 3]]>::mut_from_prefix_with_elems(rest.as_mut_bytes(), pairs % 4) {
        Ok((groups, _)) => {
            for g in groups {
                *g = [a, b, c];
            }
        }
        Err(_) => rest.fill(value),
    }
}

/// Two pixels `value` as three words. Never inlined: the fill then stores
/// the words it gets, where it would otherwise store the pixels' half-words
/// it can see.
#[inline(never)]
fn pair_words(value: RgbaZ) -> [u32; 3] {
    zerocopy::transmute!([value, value])
}

impl Default for RgbaZ {
    /// Opaque black at the far plane.
    fn default() -> Self {
        Self::cleared(Rgba::BLACK)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The word fill sets exactly the slice's pixels, whichever half-word
    /// it starts on, whatever its length (groups of eight among them, and
    /// runs of four groups), and whether the groups are copied or stored
    /// from registers.
    #[test]
    fn fill_sets_the_slice_and_nothing_else() {
        let old = RgbaZ {
            color: Rgba::new(1, 2, 3, 4),
            z: 0x0506,
        };
        let value = RgbaZ {
            color: Rgba::new(0xa1, 0xb2, 0xc3, 0xd4),
            z: 0xe5f6,
        };
        for (start, copied) in (0..2).flat_map(|s| [(s, false), (s, true)]) {
            for len in 0..80 {
                let mut pixels = [old; 82];
                fill_with(&mut pixels[start..start + len], value, copied);
                for (k, p) in pixels.iter().enumerate() {
                    let want = if (start..start + len).contains(&k) {
                        value
                    } else {
                        old
                    };
                    assert_eq!(
                        *p, want,
                        "start {start}, length {len}, copied {copied}, pixel {k}"
                    );
                }
            }
        }
    }
}
