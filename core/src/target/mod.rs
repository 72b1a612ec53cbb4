//! Render targets: where the pixel stage writes R, G, B, A and Z.
//!
//! A target is a grid of [`RgbaZ`] pixels, 6 bytes each, handed to the
//! rasterizer one row at a time. [`Frame`] owns a whole frame sized by const
//! generics; [`FrameBuf`] borrows storage the caller already has (a static
//! buffer on a microcontroller, a `Vec` on the host). [`flush`] sends either to
//! an embedded-graphics display.

pub mod band;
pub mod convert;
pub mod double;
mod flush;
mod frame;
mod frame_buf;
mod pixel;

pub use band::{Band, BandError, RowWindow};
pub use convert::{flush_as, flush_at, Conversion, DisplayColor};
pub use double::{DoubleBuffer, DoubleBufferError, FrontPixel};
pub use flush::flush;
pub use frame::Frame;
pub use frame_buf::{FrameBuf, SizeError};
pub use pixel::{RgbaZ, Z_FAR};

use crate::color::Rgba;

/// A rectangular grid of pixels the rasterizer can draw into.
///
/// The one required access is a row at a time, so the pixel loop indexes a
/// plain slice and the bounds check of a row happens once per span, not once
/// per pixel.
pub trait Target {
    /// Width in pixels.
    fn width(&self) -> u16;
    /// Height in pixels.
    fn height(&self) -> u16;
    /// Row `y`, `width()` pixels long, left to right.
    ///
    /// # Panics
    ///
    /// May panic if `y >= height()`; the rasterizer never asks for such a row.
    fn row(&self, y: u16) -> &[RgbaZ];
    /// Row `y` for writing, `width()` pixels long.
    ///
    /// # Panics
    ///
    /// May panic if `y >= height()`; the rasterizer never asks for such a row.
    fn row_mut(&mut self, y: u16) -> &mut [RgbaZ];

    /// Sets every pixel to `color` at the far plane (Z = 65535).
    fn clear(&mut self, color: Rgba) {
        for y in 0..self.height() {
            self.row_mut(y).fill(RgbaZ::cleared(color));
        }
    }

    /// The pixel at column `x`, row `y`, or `None` outside the target.
    fn pixel(&self, x: u16, y: u16) -> Option<RgbaZ> {
        if y < self.height() {
            self.row(y).get(usize::from(x)).copied()
        } else {
            None
        }
    }
}
