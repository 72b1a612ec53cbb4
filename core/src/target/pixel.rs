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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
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

impl Default for RgbaZ {
    /// Opaque black at the far plane.
    fn default() -> Self {
        Self::cleared(Rgba::BLACK)
    }
}
