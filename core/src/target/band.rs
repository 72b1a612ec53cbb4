//! Strip (band) rendering: a target holding a few rows of a taller frame.
//!
//! A display too large for a full frame in RAM is drawn one band at a time:
//! the scene is rendered into a [`Band`] of rows `y0 .. y0 + band_height` of
//! the `width x height` frame, the band is sent to the display, and the next
//! band is rendered into the same storage. A band costs the frame's 6 bytes a
//! pixel for its rows only: `6 x width x band_height` bytes, e.g. 320 x 16 is
//! 30,720 bytes instead of the full frame's 460,800.
//!
//! # Bit-identical to a full frame
//!
//! The rasterizer and the 3D pipeline see a band through [`RowWindow`]: the
//! frame's full size (from which the guard band, the viewport and snapping
//! are computed, so every vertex lands exactly where it would in the full
//! frame) and the window of rows the band holds. Triangle setup clips the
//! traversal rectangle's rows to the window, once per triangle, and starts
//! the edge walkers and the attribute steppers at the band's first row in
//! exactly the state the full-frame traversal reaches there (the exact
//! stepper's state is a function of the sample alone; the fast stepper is
//! set up at the triangle's own top row and moved down by whole steps). A
//! triangle whose rows miss the band costs its setup only. So the bands of a
//! frame, put together, equal the full frame in R, G, B, A and Z, bit for bit.
//!
//! Every [`Target`] is a [`RowWindow`] of all its rows, so the rasterizer's
//! entry points take frames and bands alike.
//!
//! ```
//! use fixel::fixed::types::I16F16;
//! use fixel::target::band::Band;
//! use fixel::{Exact, Frame, Rasterizer, Rgba, RgbaZ, ScreenVertex, Shading, Target};
//!
//! let v = |x: i32, y: i32| {
//!     ScreenVertex::new(I16F16::from_num(x), I16F16::from_num(y), 100, Rgba::new(255, 0, 0, 255))
//! };
//! let tri = [v(1, 1), v(15, 3), v(4, 11)];
//! let raster = Rasterizer::<Exact, 4>::new();
//! let mut frame = Frame::<16, 12>::new(Rgba::BLACK);
//! raster.draw(&mut frame, &tri, Shading::Gouraud).unwrap();
//!
//! // The same frame in bands of 5 rows (the last one 2 rows), 16 x 5 x 6 = 480 bytes.
//! let mut storage = [RgbaZ::default(); 16 * 5];
//! for y0 in (0..12).step_by(5) {
//!     let mut band = Band::new(&mut storage, 16, 12, y0, 5).unwrap();
//!     band.clear(Rgba::BLACK);
//!     raster.draw(&mut band, &tri, Shading::Gouraud).unwrap();
//!     for y in band.rows() {
//!         assert_eq!(band.row(y), Some(frame.row(y)));
//!     }
//!     // Its own rows, as a target a display flush takes.
//!     let local = band.local();
//!     assert_eq!(local.row(0), frame.row(y0));
//! }
//! ```

use super::{RgbaZ, Target};
use crate::color::Rgba;

/// What the rasterizer draws into: the size of the whole frame and the rows
/// of it this target holds.
///
/// Every [`Target`] is one, holding all its rows; a [`Band`] holds a few.
/// The rasterizer computes everything that depends on the target's size from
/// [`frame_size`](Self::frame_size), and visits and writes only rows inside
/// [`row_range`](Self::row_range), indexed in frame coordinates.
pub trait RowWindow {
    /// Width and height of the whole frame in pixels.
    fn frame_size(&self) -> (u16, u16);
    /// The rows held: `first .. end` in frame coordinates, with
    /// `first <= end <= height`.
    fn row_range(&self) -> (u16, u16);
    /// Frame row `y` for writing, the frame's width long.
    ///
    /// # Panics
    ///
    /// May panic if `y` lies outside [`row_range`](Self::row_range); the
    /// rasterizer never asks for such a row.
    fn frame_row_mut(&mut self, y: u16) -> &mut [RgbaZ];
}

impl<T: Target + ?Sized> RowWindow for T {
    #[inline(always)]
    fn frame_size(&self) -> (u16, u16) {
        (self.width(), self.height())
    }

    #[inline(always)]
    fn row_range(&self) -> (u16, u16) {
        (0, self.height())
    }

    #[inline(always)]
    fn frame_row_mut(&mut self, y: u16) -> &mut [RgbaZ] {
        self.row_mut(y)
    }
}

/// Why [`Band::new`] refused its arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BandError {
    /// The first row lies at or below the frame's last row, or the band
    /// height is 0.
    Rows,
    /// The storage holds fewer than `width x rows` pixels for the rows the
    /// band covers.
    Storage {
        /// Pixels the band needs.
        needed: usize,
        /// Pixels the storage has.
        given: usize,
    },
}

impl core::fmt::Display for BandError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Rows => f.write_str("the band holds no row of the frame"),
            Self::Storage { needed, given } => write!(
                f,
                "band storage holds {given} pixels, the band needs {needed}"
            ),
        }
    }
}

impl core::error::Error for BandError {}

/// Rows `y0 .. y0 + rows` of a `width x height` frame over caller storage,
/// 6 bytes a pixel, row after row.
///
/// `rows` is the band height, clipped at the frame's bottom: the last band
/// of a frame whose height the band height does not divide is shorter. The
/// storage must hold at least `width x rows` pixels (after that clipping);
/// more is allowed, so one buffer of the full band height serves every band.
///
/// # Guarantees
///
/// `y0 < height`, `1 <= rows`, `y0 + rows <= height`, and the storage holds
/// `width x rows` pixels.
#[derive(Debug)]
pub struct Band<'a> {
    pixels: &'a mut [RgbaZ],
    width: u16,
    frame_height: u16,
    y0: u16,
    rows: u16,
}

impl<'a> Band<'a> {
    /// The band of rows `y0 .. min(y0 + band_height, height)` of a
    /// `width x height` frame over `pixels`.
    ///
    /// # Errors
    ///
    /// [`BandError::Rows`] when `y0 >= height` or `band_height == 0`;
    /// [`BandError::Storage`] when `pixels` is too short.
    pub fn new(
        pixels: &'a mut [RgbaZ],
        width: u16,
        height: u16,
        y0: u16,
        band_height: u16,
    ) -> Result<Self, BandError> {
        if y0 >= height || band_height == 0 {
            return Err(BandError::Rows);
        }
        // y0 < height, so height - y0 >= 1 cannot underflow.
        let rows = band_height.min(height - y0);
        let needed = usize::from(width) * usize::from(rows);
        let given = pixels.len();
        let pixels = pixels
            .get_mut(..needed)
            .ok_or(BandError::Storage { needed, given })?;
        Ok(Self {
            pixels,
            width,
            frame_height: height,
            y0,
            rows,
        })
    }

    /// The frame's width in pixels.
    pub fn width(&self) -> u16 {
        self.width
    }

    /// The frame's height in pixels (not the band's).
    pub fn frame_height(&self) -> u16 {
        self.frame_height
    }

    /// The frame rows the band holds.
    pub fn rows(&self) -> core::ops::Range<u16> {
        // The guarantees: y0 + rows <= height <= 65535.
        self.y0..self.y0 + self.rows
    }

    /// The band's pixels, row after row, from its first row.
    pub fn pixels(&self) -> &[RgbaZ] {
        self.pixels
    }

    /// Frame row `y`, or `None` when the band does not hold it.
    pub fn row(&self, y: u16) -> Option<&[RgbaZ]> {
        let span = self.span(y)?;
        self.pixels.get(span)
    }

    /// Frame row `y` for writing, or `None` when the band does not hold it.
    pub fn row_mut(&mut self, y: u16) -> Option<&mut [RgbaZ]> {
        let span = self.span(y)?;
        self.pixels.get_mut(span)
    }

    /// The pixel at column `x` of frame row `y`, or `None` outside the band.
    pub fn pixel(&self, x: u16, y: u16) -> Option<RgbaZ> {
        self.row(y)?.get(usize::from(x)).copied()
    }

    /// Sets every pixel of the band to `color` at the far plane.
    pub fn clear(&mut self, color: Rgba) {
        super::pixel::fill(self.pixels, RgbaZ::cleared(color));
    }

    /// Sets every pixel's R, G, B and A of the band to `color`, leaving Z as
    /// it is: valid when every draw into the band uses
    /// [`DepthMode::Off`](crate::DepthMode::Off), as
    /// [`Target::clear_color`].
    pub fn clear_color(&mut self, color: Rgba) {
        for px in self.pixels.iter_mut() {
            px.color = color;
        }
    }

    /// The band as a [`Target`] of its own rows, row 0 being the band's
    /// first: what a display flush takes, e.g. `flush_at(&band.local(),
    /// display, (0, y0), conversion)` with `y0 = band.rows().start`.
    ///
    /// Drawing goes through the band itself (the rasterizer reads the frame's
    /// size from it); a draw into the local view would treat the band as a
    /// small frame of its own.
    pub fn local(&mut self) -> BandRows<'_, 'a> {
        BandRows(self)
    }

    /// The storage range of frame row `y`.
    fn span(&self, y: u16) -> Option<core::ops::Range<usize>> {
        let k = usize::from(y.checked_sub(self.y0)?);
        if k >= usize::from(self.rows) {
            return None;
        }
        let start = k * usize::from(self.width);
        Some(start..start + usize::from(self.width))
    }
}

impl RowWindow for Band<'_> {
    #[inline(always)]
    fn frame_size(&self) -> (u16, u16) {
        (self.width, self.frame_height)
    }

    #[inline(always)]
    fn row_range(&self) -> (u16, u16) {
        (self.y0, self.y0 + self.rows)
    }

    // Inlined (a call a row of every span otherwise: 25 instructions a
    // row on the M0), its panic out of line.
    #[inline(always)]
    fn frame_row_mut(&mut self, y: u16) -> &mut [RgbaZ] {
        match self.span(y) {
            Some(span) => &mut self.pixels[span],
            None => outside(y),
        }
    }
}

/// The panic of a row asked outside the band.
#[cold]
#[inline(never)]
fn outside(y: u16) -> ! {
    panic!("row {y} outside the band")
}

/// A [`Band`] seen as a [`Target`] of its own rows: `width x rows` pixels,
/// row 0 being the band's first row. Made by [`Band::local`].
#[derive(Debug)]
pub struct BandRows<'b, 'a>(&'b mut Band<'a>);

impl BandRows<'_, '_> {
    fn span(&self, y: u16) -> core::ops::Range<usize> {
        assert!(y < self.0.rows, "row {y} outside the band");
        let start = usize::from(y) * usize::from(self.0.width);
        start..start + usize::from(self.0.width)
    }
}

impl Target for BandRows<'_, '_> {
    fn width(&self) -> u16 {
        self.0.width
    }

    fn height(&self) -> u16 {
        self.0.rows
    }

    fn row(&self, y: u16) -> &[RgbaZ] {
        &self.0.pixels[self.span(y)]
    }

    fn row_mut(&mut self, y: u16) -> &mut [RgbaZ] {
        let span = self.span(y);
        &mut self.0.pixels[span]
    }
}
