//! What a 4-bit grey display shows of a frame: the core's `Gray4`
//! conversion with ordered dither, into memory, and as a PNG.
//!
//! [`Gray4Frame`] is an in-memory embedded-graphics `DrawTarget` with
//! `Color = Gray4`, the 16-level grey of small OLED panels (SSD1322,
//! SSD1327). [`to_gray4`] sends a rendered frame to it with the core's
//! [`flush_as`] and [`Conversion::Ordered`], the same call a firmware makes
//! to such a panel, so the levels here are the levels the panel is sent:
//! Rec. 601 luma of R, G, B, reduced to 4 bits with the 4 x 4 Bayer dither
//! indexed by frame coordinates (see [`fixel::target::convert`]). Alpha and Z
//! are not shown.
//!
//! [`gray4_png`] writes the levels as an 8-bit greyscale PNG, level `l` as
//! the sample `17 l` (`0..=255`; 17 = 255 / 15, so level 15 is white and
//! every level maps to an exact 8-bit value).

use std::convert::Infallible;

use embedded_graphics_core::draw_target::DrawTarget;
use embedded_graphics_core::geometry::{OriginDimensions, Size};
use embedded_graphics_core::pixelcolor::{Gray4, GrayColor};
use embedded_graphics_core::Pixel;
use fixel::target::convert::{flush_as, Conversion};
use fixel::Target;
use png::{BitDepth, ColorType, EncodingError};

use crate::png_out::encode;

/// The 8-bit sample of the 4-bit level 15: `255 / 15`, exact.
pub const LEVEL_SCALE: u8 = 17;

/// A `width x height` 4-bit grey display in memory, levels `0..=15` row
/// after row; every pixel starts at level 0 (black).
///
/// Pixels drawn outside the display are ignored, as embedded-graphics
/// displays do.
///
/// ```
/// use embedded_graphics_core::{pixelcolor::Gray4, prelude::*};
/// use fixel_examples::gray4::Gray4Frame;
///
/// let mut display = Gray4Frame::new(3, 2);
/// display.draw_iter([Pixel(Point::new(2, 1), Gray4::new(9)), Pixel(Point::new(3, 0), Gray4::WHITE)]).unwrap();
/// assert_eq!(display.levels(), &[0, 0, 0, 0, 0, 9]);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Gray4Frame {
    width: u16,
    height: u16,
    levels: Vec<u8>,
}

impl Gray4Frame {
    /// A black display of `width x height` pixels.
    pub fn new(width: u16, height: u16) -> Self {
        Self {
            width,
            height,
            levels: vec![0; usize::from(width) * usize::from(height)],
        }
    }

    /// Its width in pixels.
    pub fn width(&self) -> u16 {
        self.width
    }

    /// Its height in pixels.
    pub fn height(&self) -> u16 {
        self.height
    }

    /// The level `0..=15` of every pixel, row after row.
    pub fn levels(&self) -> &[u8] {
        &self.levels
    }
}

impl OriginDimensions for Gray4Frame {
    fn size(&self) -> Size {
        Size::new(u32::from(self.width), u32::from(self.height))
    }
}

impl DrawTarget for Gray4Frame {
    type Color = Gray4;
    type Error = Infallible;

    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Pixel<Gray4>>,
    {
        let (width, height) = (usize::from(self.width), usize::from(self.height));
        for Pixel(point, color) in pixels {
            // Negative coordinates fail the conversion and are skipped, as
            // are those past the right or bottom edge.
            let (Ok(x), Ok(y)) = (usize::try_from(point.x), usize::try_from(point.y)) else {
                continue;
            };
            if x < width && y < height {
                self.levels[y * width + x] = color.luma();
            }
        }
        Ok(())
    }
}

/// The frame as a 4-bit grey display shows it: [`flush_as`] with
/// [`Conversion::Ordered`] into a [`Gray4Frame`] of the frame's size.
///
/// ```
/// use fixel::{Frame, Rgba};
/// use fixel_examples::gray4::to_gray4;
///
/// // A grey of 136 is exactly level 8 of 15 (136 = 8 * 17): no dither.
/// let display = to_gray4(&Frame::<4, 4>::new(Rgba::new(136, 136, 136, 255)));
/// assert!(display.levels().iter().all(|&l| l == 8));
/// ```
pub fn to_gray4<T: Target + ?Sized>(frame: &T) -> Gray4Frame {
    let mut display = Gray4Frame::new(frame.width(), frame.height());
    match flush_as(frame, &mut display, Conversion::Ordered) {
        Ok(()) => display,
        Err(never) => match never {},
    }
}

/// The display's levels as an 8-bit greyscale PNG, level `l` as `17 l`.
pub fn gray4_png(display: &Gray4Frame) -> Result<Vec<u8>, EncodingError> {
    // Levels are at most 15, so 15 * 17 = 255 fits u8; saturate anyway
    // rather than wrap should a level above 15 ever be stored.
    let data: Vec<u8> = display
        .levels
        .iter()
        .map(|&l| l.saturating_mul(LEVEL_SCALE))
        .collect();
    encode(
        display.width,
        display.height,
        ColorType::Grayscale,
        BitDepth::Eight,
        &data,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use fixel::target::convert::{bayer4, luma};
    use fixel::{Frame, Rgba};

    #[test]
    fn a_flat_color_dithers_by_the_bayer_matrix() {
        // luma(200, 100, 50) = (59800 + 58700 + 5700) / 1000 = 124.2, so
        // 124; 124 * 15 / 255 = 7.294, so level 7 where the threshold
        // (t + 1/2) / 16 < 0.706, i.e. t <= 10, and 8 for t >= 11.
        let color = Rgba::new(200, 100, 50, 255);
        assert_eq!(luma(200, 100, 50), 124);
        let display = to_gray4(&Frame::<8, 6>::new(color));
        for y in 0..6u16 {
            for x in 0..8u16 {
                let want = if bayer4(x, y) >= 11 { 8 } else { 7 };
                let got = display.levels()[usize::from(y) * 8 + usize::from(x)];
                assert_eq!(got, want, "({x}, {y})");
            }
        }
    }

    #[test]
    fn white_and_black_are_never_dithered() {
        for (v, level) in [(255, 15), (0, 0)] {
            let display = to_gray4(&Frame::<5, 5>::new(Rgba::new(v, v, v, 0)));
            assert!(display.levels().iter().all(|&l| l == level), "{v}");
        }
    }
}
