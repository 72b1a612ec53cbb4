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
            pixel::fill(self.row_mut(y), RgbaZ::cleared(color));
        }
    }

    /// Sets every pixel's R, G, B and A to `color`, leaving Z as it is: the
    /// clear of a frame whose depth is never read.
    ///
    /// Valid (the same pixels as [`clear`](Self::clear) wherever they are
    /// shown) when every draw of the frame uses
    /// [`DepthMode::Off`](crate::DepthMode::Off): no draw reads or writes Z,
    /// so its old values cannot hide anything. With any draw that tests depth
    /// (the default) the stale Z of the last frame would reject fragments:
    /// use [`clear`](Self::clear). A [`DepthMode::Write`](crate::DepthMode::Write)
    /// draw does not read Z either, but a later `Test` draw would read what
    /// it left. It writes 4 bytes a pixel instead of 6.
    ///
    /// ```
    /// use fixel::{Frame, Rgba, Target};
    ///
    /// let mut frame = Frame::<2, 2>::new(Rgba::BLACK);
    /// frame.row_mut(0)[0].z = 7;
    /// frame.clear_color(Rgba::new(1, 2, 3, 4));
    /// assert_eq!(frame.pixel(0, 0).unwrap().color, Rgba::new(1, 2, 3, 4));
    /// assert_eq!(frame.pixel(0, 0).unwrap().z, 7);
    /// ```
    fn clear_color(&mut self, color: Rgba) {
        for y in 0..self.height() {
            for px in self.row_mut(y) {
                px.color = color;
            }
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
