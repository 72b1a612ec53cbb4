//! A frame over storage the caller owns.

use super::{RgbaZ, Target};
use crate::color::Rgba;

/// The storage handed to [`FrameBuf::new`] does not hold `width x height` pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SizeError {
    /// Pixels the dimensions need.
    pub needed: usize,
    /// Pixels the storage has.
    pub given: usize,
}

impl core::fmt::Display for SizeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "frame storage holds {} pixels, the dimensions need {}",
            self.given, self.needed
        )
    }
}

impl core::error::Error for SizeError {}

/// A frame of runtime size over a borrowed slice of pixels, row after row.
///
/// Use it where the storage already exists: a `static mut`-free buffer handed
/// out by the firmware, or a `Vec` in a host test of a frame too large for the
/// stack.
///
/// ```
/// use fixel::{FrameBuf, RgbaZ, Target};
///
/// let mut storage = [RgbaZ::default(); 6];
/// let mut frame = FrameBuf::new(&mut storage, 3, 2).unwrap();
/// assert_eq!((frame.width(), frame.height()), (3, 2));
/// assert!(FrameBuf::new(&mut [RgbaZ::default(); 5], 3, 2).is_err());
/// ```
#[derive(Debug)]
pub struct FrameBuf<'a> {
    pixels: &'a mut [RgbaZ],
    width: u16,
    height: u16,
}

impl<'a> FrameBuf<'a> {
    /// A `width x height` frame over `pixels`, which must hold exactly that many.
    pub fn new(pixels: &'a mut [RgbaZ], width: u16, height: u16) -> Result<Self, SizeError> {
        let needed = usize::from(width) * usize::from(height);
        if pixels.len() != needed {
            return Err(SizeError {
                needed,
                given: pixels.len(),
            });
        }
        Ok(Self {
            pixels,
            width,
            height,
        })
    }

    /// All pixels, row after row.
    pub fn pixels(&self) -> &[RgbaZ] {
        self.pixels
    }

    fn span(&self, y: u16) -> core::ops::Range<usize> {
        let start = usize::from(y) * usize::from(self.width);
        start..start + usize::from(self.width)
    }
}

impl Target for FrameBuf<'_> {
    fn width(&self) -> u16 {
        self.width
    }

    fn height(&self) -> u16 {
        self.height
    }

    fn row(&self, y: u16) -> &[RgbaZ] {
        assert!(y < self.height, "row {y} outside the frame");
        &self.pixels[self.span(y)]
    }

    /// Inlined: the rasterizer asks for a row a span, and the call cost
    /// the M0 about 20 instructions a row.
    #[inline]
    fn row_mut(&mut self, y: u16) -> &mut [RgbaZ] {
        assert!(y < self.height, "row {y} outside the frame");
        let span = self.span(y);
        &mut self.pixels[span]
    }

    /// The whole frame at once, in word stores.
    fn clear(&mut self, color: Rgba) {
        let n = usize::from(self.width) * usize::from(self.height);
        let pixels = self.pixels.get_mut(..n).unwrap_or(&mut []);
        super::pixel::fill(pixels, RgbaZ::cleared(color));
    }
}
