//! The frame hash the firmware prints: 32-bit FNV-1a over every pixel.
//!
//! The bytes hashed are, for each pixel in raster order (row after row, left
//! to right), its R, G, B and A and then its Z as two bytes, little-endian:
//! six bytes a pixel. This is byte for byte what `Fnv1a::frame` in
//! `examples/cortex-m/src/scene.rs` computes on the microcontroller, so a
//! scene file rendered by `fixel-render --hash` and by the firmware gives
//! the same number on both (the tests check this against the firmware's own
//! hasher and its pinned value).
//!
//! FNV-1a (Fowler, Noll, Vo): for each byte `b`, `h = (h ^ b) * p mod 2^32`,
//! from the offset basis [`Fnv1a::OFFSET_BASIS`] with the prime
//! [`Fnv1a::PRIME`], the published 32-bit parameters.

use std::fmt;

use fixel::{RgbaZ, Target};

/// A 32-bit FNV-1a hash being fed.
///
/// ```
/// use fixel::{Frame, Rgba, Target};
/// use fixel_examples::hash::Fnv1a;
///
/// // The published test vector: FNV-1a-32 of "a".
/// let mut h = Fnv1a::new();
/// h.bytes(b"a");
/// assert_eq!(h.value(), 0xe40c_292c);
///
/// // A frame hashes as its pixels' R, G, B, A, Z (little-endian), row after row.
/// let frame = Frame::<2, 1>::new(Rgba::new(1, 2, 3, 4));
/// let mut bytes = Fnv1a::new();
/// for _ in 0..2 {
///     bytes.bytes(&[1, 2, 3, 4, 0xff, 0xff]); // Z = 65535 (far), cleared
/// }
/// assert_eq!(Fnv1a::of_frame(&frame), bytes);
/// assert_eq!(bytes.to_string(), format!("fnv1a={:08x}", bytes.value()));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fnv1a(u32);

impl Fnv1a {
    /// The 32-bit offset basis, 2166136261: the hash of no bytes.
    pub const OFFSET_BASIS: u32 = 0x811c_9dc5;
    /// The 32-bit FNV prime, 16777619 = 2^24 + 2^8 + 0x93.
    pub const PRIME: u32 = 0x0100_0193;

    /// The hash of no bytes.
    pub const fn new() -> Self {
        Self(Self::OFFSET_BASIS)
    }

    /// The hash of every pixel of `frame`, row after row.
    pub fn of_frame<T: Target + ?Sized>(frame: &T) -> Self {
        let mut h = Self::new();
        h.frame(frame);
        h
    }

    /// Feeds `bytes` in order.
    pub fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            // FNV multiplies modulo 2^32 by definition: the wrap is the hash.
            self.0 = (self.0 ^ u32::from(b)).wrapping_mul(Self::PRIME);
        }
    }

    /// Feeds `pixels` in order, each as R, G, B, A and Z (little-endian).
    pub fn pixels(&mut self, pixels: &[RgbaZ]) {
        for p in pixels {
            self.bytes(&p.color.to_array());
            self.bytes(&p.z.to_le_bytes());
        }
    }

    /// Feeds every pixel of `frame`, row after row.
    pub fn frame<T: Target + ?Sized>(&mut self, frame: &T) {
        for y in 0..frame.height() {
            self.pixels(frame.row(y));
        }
    }

    /// The hash so far.
    pub const fn value(self) -> u32 {
        self.0
    }
}

impl Default for Fnv1a {
    fn default() -> Self {
        Self::new()
    }
}

/// `fnv1a=` and the hash as 8 lowercase hex digits: the line `--hash` prints.
impl fmt::Display for Fnv1a {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "fnv1a={:08x}", self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fixel::{Frame, Rgba};

    /// FNV-1a written out from its definition, on the bytes listed by hand.
    fn reference(bytes: &[u8]) -> u32 {
        let mut h: u64 = 2_166_136_261;
        for &b in bytes {
            h = ((h ^ u64::from(b)) * 16_777_619) % (1 << 32);
        }
        u32::try_from(h).expect("reduced mod 2^32")
    }

    #[test]
    fn published_vectors() {
        // From the FNV reference test suite (Landon Curt Noll).
        for (text, want) in [
            (&b""[..], 0x811c_9dc5),
            (b"a", 0xe40c_292c),
            (b"foobar", 0xbf9c_f968),
        ] {
            let mut h = Fnv1a::new();
            h.bytes(text);
            assert_eq!(h.value(), want, "{text:?}");
            assert_eq!(reference(text), want, "{text:?}");
        }
    }

    #[test]
    fn a_small_frame_hashes_its_pixels_in_raster_order() {
        // 3 x 2, every pixel different, so an order or byte-order slip shows.
        let mut frame = Frame::<3, 2>::new(Rgba::new(0, 0, 0, 0));
        for y in 0..2u16 {
            for (x, p) in frame.row_mut(y).iter_mut().enumerate() {
                let k = u8::try_from(x).unwrap() + 3 * u8::try_from(y).unwrap();
                p.color = Rgba::new(k, 10 + k, 20 + k, 30 + k);
                p.z = 0x1234 + 0x0101 * u16::from(k);
            }
        }
        let mut listed = Vec::new();
        for k in 0..6u8 {
            let z = 0x1234 + 0x0101 * u16::from(k);
            // Z low byte first.
            listed.extend([k, 10 + k, 20 + k, 30 + k, (z & 0xff) as u8, (z >> 8) as u8]);
        }
        let h = Fnv1a::of_frame(&frame);
        assert_eq!(h.value(), reference(&listed));
        assert_eq!(h.to_string(), format!("fnv1a={:08x}", reference(&listed)));
        assert_eq!(h.to_string().len(), "fnv1a=".len() + 8);
    }
}
