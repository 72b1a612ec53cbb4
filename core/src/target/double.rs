//! Double buffering for full-frame use: the display shows one frame while the
//! next is drawn.
//!
//! A [`DoubleBuffer`] holds two planes over caller storage:
//!
//! - the **back** frame, `width x height` [`RgbaZ`] pixels (6 bytes each:
//!   color, alpha and depth), which the rasterizer and the 3D pipeline draw
//!   into as into any [`FrameBuf`] (it is one);
//! - the **front** plane, `width x height` colors only, which the display
//!   shows: [`Rgba`] (4 bytes, the frame's colors as they are, converted for
//!   the display when flushed) or a display color such as `Rgb565` (2 bytes,
//!   converted once when presented).
//!
//! [`present`](DoubleBuffer::present) copies the back frame's colors into the
//! front (the "swap"), after which the next frame is drawn into the back
//! while the front is flushed; [`split`](DoubleBuffer::split) hands out both
//! at once, so a flush (or a DMA transfer) of the front can run while the
//! back is drawn.
//!
//! # Why a copy and not a swap of two planes
//!
//! The rasterizer writes a pixel's color and depth together, through rows of
//! [`RgbaZ`]; the depth plane is only needed while drawing, never for
//! showing. So the back needs the full 6 bytes a pixel and the front only
//! what the display shows. Swapping two full [`RgbaZ`] frames by index would
//! avoid the copy but cost 12 bytes a pixel; two color planes and one
//! separate depth plane (4 + 4 + 2 = 10 bytes) would need a pixel access
//! other than `&mut [RgbaZ]` rows, that is a different rasterizer. The copy
//! is one pass of `width x height` pixels, small beside drawing them, and
//! keeps the rendered frame bit-identical to a plain [`FrameBuf`] render.
//!
//! # Memory
//!
//! `6 x width x height` bytes for the back plus `size_of::<F>() x width x
//! height` for a front of `F`:
//!
//! | size | back | + `Rgba` front (10 B/px) | + `Rgb565` front (8 B/px) | + `Gray8` front (7 B/px) |
//! |---|---|---|---|---|
//! | 128 x 64 | 49,152 | 81,920 | 65,536 | 57,344 |
//! | 240 x 240 | 345,600 | 576,000 | 460,800 | 403,200 |
//! | 320 x 240 | 460,800 | 768,000 | 614,400 | 537,600 |
//!
//! (`Rgb888` of embedded-graphics is stored in 4 bytes, like `Rgba`; `Gray4`
//! in 1, like `Gray8`.)
//!
//! ```
//! use embedded_graphics_core::pixelcolor::Rgb565;
//! use fixel::target::convert::Conversion;
//! use fixel::target::double::DoubleBuffer;
//! use fixel::{Rgba, RgbaZ, Target};
//!
//! let mut back = [RgbaZ::default(); 4 * 3];
//! let mut front = [Rgba::BLACK; 4 * 3];
//! let mut buffers = DoubleBuffer::new(&mut back, &mut front, 4, 3).unwrap();
//! buffers.clear(Rgba::new(255, 0, 0, 255));
//! assert_eq!(buffers.front()[0], Rgba::BLACK); // not shown yet
//! buffers.present();
//! assert_eq!(buffers.front()[0], Rgba::new(255, 0, 0, 255));
//!
//! // The next frame is drawn while the front stays as presented.
//! buffers.back().clear(Rgba::new(0, 0, 255, 255));
//! assert_eq!(buffers.front()[11], Rgba::new(255, 0, 0, 255));
//!
//! // A 2-byte front in the display's own color, converted when presented.
//! let mut front = [Rgb565::new(0, 0, 0); 4 * 3];
//! let mut buffers = DoubleBuffer::new(&mut back, &mut front, 4, 3).unwrap();
//! buffers.present_as(Conversion::Nearest);
//! assert_eq!(buffers.front()[0], Rgb565::new(0, 0, 31));
//! ```

use embedded_graphics_core::draw_target::DrawTarget;
use embedded_graphics_core::geometry::{Point, Size};
use embedded_graphics_core::pixelcolor::PixelColor;
use embedded_graphics_core::primitives::Rectangle;

use super::convert::{Conversion, DisplayColor};
use super::{FrameBuf, RgbaZ, SizeError, Target};
use crate::color::Rgba;

/// A color the front plane of a [`DoubleBuffer`] stores.
///
/// [`Rgba`] keeps the frame's colors (and alpha) as they are; every
/// [`DisplayColor`] (`Rgb888`, `Rgb565`, `Gray8`, `Gray4`) stores the
/// display's color, converted when the frame is presented.
pub trait FrontPixel: Copy {
    /// The front color of the back frame's `color` at frame pixel `(x, y)`.
    fn from_back(color: Rgba, x: u16, y: u16, conversion: Conversion) -> Self;
}

impl FrontPixel for Rgba {
    /// The color as it is; `conversion` applies when the front is flushed.
    #[inline]
    fn from_back(color: Rgba, _x: u16, _y: u16, _conversion: Conversion) -> Self {
        color
    }
}

impl<C: DisplayColor> FrontPixel for C {
    /// [`DisplayColor::from_frame`]: the conversion (and its dither, indexed
    /// by frame coordinates) is applied when the frame is presented.
    #[inline]
    fn from_back(color: Rgba, x: u16, y: u16, conversion: Conversion) -> Self {
        <C as DisplayColor>::from_frame(color, x, y, conversion)
    }
}

/// Why [`DoubleBuffer::new`] refused its storage: a plane does not hold
/// exactly `width x height` pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DoubleBufferError {
    /// The back frame's storage (of [`RgbaZ`]).
    Back(SizeError),
    /// The front plane's storage (of colors).
    Front(SizeError),
}

impl core::fmt::Display for DoubleBufferError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Back(e) => write!(f, "back plane: {e}"),
            Self::Front(e) => write!(f, "front plane: {e}"),
        }
    }
}

impl core::error::Error for DoubleBufferError {}

/// A back frame drawn into and a front plane of colors shown, both
/// `width x height`, over caller storage; see the [module docs](self).
///
/// # Guarantees
///
/// The back holds `width x height` [`RgbaZ`] pixels and the front
/// `width x height` colors, row after row.
#[derive(Debug)]
pub struct DoubleBuffer<'a, F: FrontPixel = Rgba> {
    back: FrameBuf<'a>,
    front: &'a mut [F],
}

impl<'a, F: FrontPixel> DoubleBuffer<'a, F> {
    /// Double buffering of a `width x height` frame over `back` and `front`,
    /// which must each hold exactly `width x height` pixels. Neither plane is
    /// cleared: the back keeps what `back` holds, the front what `front`
    /// holds, until [`clear`](Self::clear) and [`present`](Self::present).
    ///
    /// # Errors
    ///
    /// [`DoubleBufferError::Back`] or [`DoubleBufferError::Front`] (the back
    /// checked first) with the pixels needed and given.
    pub fn new(
        back: &'a mut [RgbaZ],
        front: &'a mut [F],
        width: u16,
        height: u16,
    ) -> Result<Self, DoubleBufferError> {
        let back = FrameBuf::new(back, width, height).map_err(DoubleBufferError::Back)?;
        let needed = usize::from(width) * usize::from(height);
        if front.len() != needed {
            return Err(DoubleBufferError::Front(SizeError {
                needed,
                given: front.len(),
            }));
        }
        Ok(Self { back, front })
    }

    /// Width in pixels.
    pub fn width(&self) -> u16 {
        self.back.width()
    }

    /// Height in pixels.
    pub fn height(&self) -> u16 {
        self.back.height()
    }

    /// The back frame, to draw the next frame into: a [`Target`] (and so a
    /// [`RowWindow`](super::RowWindow)) like any frame.
    pub fn back(&mut self) -> &mut FrameBuf<'a> {
        &mut self.back
    }

    /// The front plane, the colors last presented, row after row.
    pub fn front(&self) -> &[F] {
        self.front
    }

    /// The back frame to draw into and the front plane to show, at once: a
    /// flush (or a transfer) of the front may go on while the back is drawn.
    pub fn split(&mut self) -> (&mut FrameBuf<'a>, &[F]) {
        (&mut self.back, self.front)
    }

    /// Clears the back frame to `background` at the far plane (Z = 65535);
    /// the front is left as presented.
    pub fn clear(&mut self, background: Rgba) {
        self.back.clear(background);
    }

    /// Sets the back frame's R, G, B and A to `background`, leaving its Z:
    /// valid when every draw of the frame uses
    /// [`DepthMode::Off`](crate::DepthMode::Off), as
    /// [`Target::clear_color`]; the front is left as presented.
    pub fn clear_color(&mut self, background: Rgba) {
        self.back.clear_color(background);
    }

    /// Sets every pixel of the front plane to `color` (e.g. before the first
    /// frame is presented).
    pub fn fill_front(&mut self, color: F) {
        self.front.fill(color);
    }

    /// Copies the back frame's colors into the front plane, with
    /// [`Conversion::Nearest`] for a display-color front: [`present_as`](Self::present_as).
    pub fn present(&mut self) {
        self.present_as(Conversion::Nearest);
    }

    /// Copies the back frame's colors into the front plane through
    /// `conversion`. An [`Rgba`] front takes the colors as they are (the
    /// conversion applies at [`flush_as`](DoubleBuffer::flush_as)); a display-color front
    /// takes [`DisplayColor::from_frame`] at each pixel's frame coordinates,
    /// exactly what [`flush_as`](super::flush_as) of the back frame would
    /// send. The back (colors and depth) is not changed.
    pub fn present_as(&mut self, conversion: Conversion) {
        let width = self.back.width();
        let w = usize::from(width);
        if w == 0 {
            // An empty frame: nothing to copy (and no zero-size chunks).
            return;
        }
        let rows = self
            .back
            .pixels()
            .chunks_exact(w)
            .zip(self.front.chunks_exact_mut(w));
        // Both planes hold exactly `height` rows of `w`, so the zip visits
        // each row once; `0..height` and `0..width` are bounded ranges.
        for ((back, front), y) in rows.zip(0..self.back.height()) {
            for ((b, f), x) in back.iter().zip(front.iter_mut()).zip(0..width) {
                *f = F::from_back(b.color, x, y, conversion);
            }
        }
    }

    /// The area of the whole frame at the display's origin.
    fn area(&self) -> Rectangle {
        Rectangle::new(
            Point::zero(),
            Size::new(u32::from(self.width()), u32::from(self.height())),
        )
    }
}

impl<F: FrontPixel + PixelColor> DoubleBuffer<'_, F> {
    /// Draws the front plane, in the display's own color, to `display` at
    /// its top-left corner in one `fill_contiguous` call, the colors as they
    /// are.
    pub fn flush<D>(&self, display: &mut D) -> Result<(), D::Error>
    where
        D: DrawTarget<Color = F>,
    {
        display.fill_contiguous(&self.area(), self.front.iter().copied())
    }
}

impl DoubleBuffer<'_, Rgba> {
    /// Draws the [`Rgba`] front plane to `display` at its top-left corner
    /// through `conversion`, in one `fill_contiguous` call: exactly what
    /// [`flush_as`](super::flush_as) of the frame presented sends (the
    /// dither indexed by frame coordinates).
    pub fn flush_as<D>(&self, display: &mut D, conversion: Conversion) -> Result<(), D::Error>
    where
        D: DrawTarget,
        D::Color: DisplayColor,
    {
        let width = self.width();
        let w = usize::from(width);
        let rows = self.front.chunks(w.max(1)).zip(0..self.height());
        let colors = rows.flat_map(move |(row, y)| {
            row.iter()
                .zip(0..width)
                .map(move |(c, x)| D::Color::from_frame(*c, x, y, conversion))
        });
        display.fill_contiguous(&self.area(), colors)
    }
}
