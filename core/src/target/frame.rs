//! A whole frame owned by value, sized at compile time.

use super::{RgbaZ, Target};
use crate::color::Rgba;

/// A full frame of `W x H` pixels, 6 bytes each, owned by value.
///
/// The size is part of the type, so a frame in a `static` or on the stack
/// costs exactly `6 * W * H` bytes, which the type asserts at compile time:
/// 320 x 240 is 460,800 bytes. `W` and `H` must be at least 1 and at most
/// 65535.
///
/// ```
/// use fixel::{Frame, Rgba, Target};
///
/// let mut frame = Frame::<4, 3>::new(Rgba::BLACK);
/// assert_eq!(core::mem::size_of_val(&frame), 4 * 3 * 6);
/// frame.clear(Rgba::new(1, 2, 3, 255));
/// assert_eq!(frame.pixel(3, 2).unwrap().color, Rgba::new(1, 2, 3, 255));
/// assert_eq!(frame.pixel(3, 2).unwrap().z, fixel::Z_FAR);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame<const W: usize, const H: usize> {
    rows: [[RgbaZ; W]; H],
}

impl<const W: usize, const H: usize> Frame<W, H> {
    /// Compile-time checks of the dimensions and of the 48-bit budget.
    const VALID: () = {
        assert!(
            W >= 1 && W <= u16::MAX as usize,
            "frame width out of 1..=65535"
        );
        assert!(
            H >= 1 && H <= u16::MAX as usize,
            "frame height out of 1..=65535"
        );
        assert!(
            core::mem::size_of::<Self>() == 6 * W * H,
            "frame exceeds 48 bits a pixel"
        );
    };

    /// A frame cleared to `background` at the far plane.
    pub const fn new(background: Rgba) -> Self {
        let () = Self::VALID;
        Self {
            rows: [[RgbaZ::cleared(background); W]; H],
        }
    }

    /// All pixels, row after row.
    pub fn pixels(&self) -> impl Iterator<Item = &RgbaZ> {
        self.rows.iter().flatten()
    }

    /// The rows of the frame, top to bottom.
    pub fn rows(&self) -> &[[RgbaZ; W]; H] {
        &self.rows
    }
}

impl<const W: usize, const H: usize> Target for Frame<W, H> {
    fn width(&self) -> u16 {
        // VALID asserts W <= 65535.
        W as u16
    }

    fn height(&self) -> u16 {
        H as u16
    }

    fn row(&self, y: u16) -> &[RgbaZ] {
        &self.rows[usize::from(y)]
    }

    fn row_mut(&mut self, y: u16) -> &mut [RgbaZ] {
        &mut self.rows[usize::from(y)]
    }

    /// The whole frame at once, in word stores.
    fn clear(&mut self, color: Rgba) {
        super::pixel::fill(self.rows.as_flattened_mut(), RgbaZ::cleared(color));
    }
}
