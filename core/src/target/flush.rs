//! Sending a target to an embedded-graphics display.

use embedded_graphics_core::draw_target::DrawTarget;
use embedded_graphics_core::geometry::{Point, Size};
use embedded_graphics_core::pixelcolor::Rgb888;
use embedded_graphics_core::primitives::Rectangle;

use super::Target;

/// Draws the color of every pixel of `target` to `display`, at its top-left
/// corner, in one `fill_contiguous` call.
///
/// The display's color type only needs a conversion from `Rgb888`, so the same
/// call serves `Rgb888`, `Rgb565` and the other embedded-graphics colors.
/// Alpha and Z stay in the frame; a display shows only R, G, B.
///
/// ```
/// use embedded_graphics_core::{pixelcolor::Rgb565, prelude::*, draw_target::DrawTarget};
/// use fixel::{flush, Frame, Rgba};
/// # struct Display(u32);
/// # impl OriginDimensions for Display { fn size(&self) -> Size { Size::new(4, 4) } }
/// # impl DrawTarget for Display {
/// #     type Color = Rgb565; type Error = core::convert::Infallible;
/// #     fn draw_iter<I: IntoIterator<Item = Pixel<Rgb565>>>(&mut self, p: I) -> Result<(), Self::Error> {
/// #         self.0 += p.into_iter().count() as u32; Ok(())
/// #     }
/// # }
/// let frame = Frame::<4, 4>::new(Rgba::new(255, 0, 0, 255));
/// let mut display = Display(0);
/// flush(&frame, &mut display).unwrap();
/// # assert_eq!(display.0, 16);
/// ```
pub fn flush<T, D>(target: &T, display: &mut D) -> Result<(), D::Error>
where
    T: Target + ?Sized,
    D: DrawTarget,
    D::Color: From<Rgb888>,
{
    let area = Rectangle::new(
        Point::zero(),
        Size::new(u32::from(target.width()), u32::from(target.height())),
    );
    let colors = (0..target.height())
        .flat_map(|y| target.row(y).iter())
        .map(|p| D::Color::from(Rgb888::new(p.color.r, p.color.g, p.color.b)));
    display.fill_contiguous(&area, colors)
}
