//! A display that records how it was drawn to: the areas and colors of its
//! `fill_contiguous` calls and the number of pixels drawn one by one.

use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;

/// A display that records how it was drawn to.
pub struct Recorder<C> {
    pub size: Size,
    pub fills: Vec<(Rectangle, Vec<C>)>,
    pub single_pixels: usize,
}

impl<C> Recorder<C> {
    pub fn new(w: u16, h: u16) -> Self {
        Self {
            size: Size::new(u32::from(w), u32::from(h)),
            fills: Vec::new(),
            single_pixels: 0,
        }
    }
}

impl<C> OriginDimensions for Recorder<C> {
    fn size(&self) -> Size {
        self.size
    }
}

impl<C: PixelColor> DrawTarget for Recorder<C> {
    type Color = C;
    type Error = core::convert::Infallible;

    fn draw_iter<I: IntoIterator<Item = Pixel<C>>>(
        &mut self,
        pixels: I,
    ) -> Result<(), Self::Error> {
        self.single_pixels += pixels.into_iter().count();
        Ok(())
    }

    fn fill_contiguous<I: IntoIterator<Item = C>>(
        &mut self,
        area: &Rectangle,
        colors: I,
    ) -> Result<(), Self::Error> {
        self.fills.push((*area, colors.into_iter().collect()));
        Ok(())
    }
}
