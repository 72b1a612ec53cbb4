//! Sending a target to an embedded-graphics display.
//!
//! [`flush`] uses embedded-graphics' own `From<Rgb888>` (any display color);
//! [`flush_as`] and [`flush_at`] use the integer conversions of
//! [`convert`](super::convert), with optional ordered dither, and place a
//! band at its offset in the frame. All three draw with one `fill_contiguous`
//! call, the fast path of display drivers (one address window, one burst).

use embedded_graphics_core::draw_target::DrawTarget;
use embedded_graphics_core::geometry::{Point, Size};
use embedded_graphics_core::pixelcolor::Rgb888;
use embedded_graphics_core::primitives::Rectangle;

use super::convert::{Conversion, DisplayColor};
use super::Target;

/// Draws the color of every pixel of `target` to `display`, at its top-left
/// corner, in one `fill_contiguous` call.
///
/// The display's color type only needs a conversion from `Rgb888`, so the same
/// call serves `Rgb888`, `Rgb565` and the other embedded-graphics colors.
/// Alpha and Z stay in the frame; a display shows only R, G, B. For the
/// integer conversions, ordered dither, grey displays or a band at its offset,
/// see [`flush_as`](crate::target::convert::flush_as) and
/// [`flush_at`](crate::target::convert::flush_at).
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

/// Draws `target` to `display` at its top-left corner through `conversion`,
/// in one `fill_contiguous` call: [`flush_at`] with the offset `(0, 0)`.
///
/// ```
/// use embedded_graphics_core::{pixelcolor::Gray4, prelude::*, draw_target::DrawTarget};
/// use fixel::target::convert::{flush_as, Conversion};
/// use fixel::{Frame, Rgba};
/// # struct Display(Vec<Gray4>);
/// # impl OriginDimensions for Display { fn size(&self) -> Size { Size::new(4, 4) } }
/// # impl DrawTarget for Display {
/// #     type Color = Gray4; type Error = core::convert::Infallible;
/// #     fn draw_iter<I: IntoIterator<Item = Pixel<Gray4>>>(&mut self, p: I) -> Result<(), Self::Error> {
/// #         self.0.extend(p.into_iter().map(|p| p.1)); Ok(())
/// #     }
/// # }
/// // A grey of 136 is 8.0 of the 15 steps of Gray4: no dither needed.
/// let frame = Frame::<4, 4>::new(Rgba::new(136, 136, 136, 255));
/// let mut display = Display(Vec::new());
/// flush_as(&frame, &mut display, Conversion::Ordered).unwrap();
/// assert!(display.0.iter().all(|c| c.luma() == 8));
/// ```
pub fn flush_as<T, D>(target: &T, display: &mut D, conversion: Conversion) -> Result<(), D::Error>
where
    T: Target + ?Sized,
    D: DrawTarget,
    D::Color: DisplayColor,
{
    flush_at(target, display, (0, 0), conversion)
}

/// Draws `target` to `display` with its top-left pixel at frame position
/// `origin = (x0, y0)`, through `conversion`, in one `fill_contiguous` call.
///
/// Pixel `(x, y)` of the target is frame pixel `(x0 + x, y0 + y)`: it is drawn
/// there, and the ordered dither is indexed by those frame coordinates, so a
/// band holding rows `y0 ..` of a frame gives the display exactly what a full
/// frame would in those rows. (Only the coordinates mod 4 reach the dither,
/// so they are added with wrap-around there; the display area is computed in
/// `i32` and cannot overflow.) A band target reports its first row; pass it as
/// `y0`.
pub fn flush_at<T, D>(
    target: &T,
    display: &mut D,
    origin: (u16, u16),
    conversion: Conversion,
) -> Result<(), D::Error>
where
    T: Target + ?Sized,
    D: DrawTarget,
    D::Color: DisplayColor,
{
    let (x0, y0) = origin;
    let width = target.width();
    let area = Rectangle::new(
        Point::new(i32::from(x0), i32::from(y0)),
        Size::new(u32::from(width), u32::from(target.height())),
    );
    let colors =
        (0..target.height()).flat_map(move |y| {
            let fy = y0.wrapping_add(y);
            target.row(y).iter().zip(0..width).map(move |(p, x)| {
                D::Color::from_frame(p.color, x0.wrapping_add(x), fy, conversion)
            })
        });
    display.fill_contiguous(&area, colors)
}
