//! Entry points for the 3D pipeline: culling on the snapped triangle, flat
//! color, 16-bit Gouraud intensities and exact linear numerators for
//! per-pixel lighting.
//!
//! The formats and bounds are documented on the [`raster`](super) module.

use fixed::types::I16F16;

use super::interp::{Interpolation, Stepper};
use super::linear::Linear;
use super::traverse::traverse;
use super::{PixelShader, Prepared, RasterError, Rasterizer, Setup};
use crate::color::Rgba;
use crate::target::band::RowWindow;
use crate::target::RgbaZ;

/// The largest 8.8 intensity: 255.0, i.e. `255 * 256`. Inputs above it are
/// clipped to it.
pub const INTENSITY_MAX: u16 = 255 * 256;

/// The largest magnitude of a linear attribute component: `2^30 - 1`.
/// Inputs beyond it are clipped to `±LINEAR_MAX`.
pub const LINEAR_MAX: i32 = (1 << 30) - 1;

/// Which faces a 3D entry point drops, decided on the snapped triangle.
///
/// Front faces are counter-clockwise as seen by the camera (negative signed
/// area with y down, in the caller's vertex order). The default is
/// [`Cull::Back`], right for closed meshes, whose back faces are always
/// hidden; open surfaces seen from both sides need [`Cull::None`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Cull {
    /// Drop back faces (clockwise on screen, positive area).
    #[default]
    Back,
    /// Drop front faces (counter-clockwise on screen, negative area).
    Front,
    /// Keep both facings.
    None,
}

impl Cull {
    /// Whether a triangle of twice the signed area `area2` (non-zero) is
    /// dropped.
    pub(crate) fn drops(self, area2: i32) -> bool {
        self.drops_area(i64::from(area2))
    }

    /// [`Cull::drops`] for an `i64` area.
    pub(crate) fn drops_area(self, area2: i64) -> bool {
        match self {
            Self::Back => area2 > 0,
            Self::Front => area2 < 0,
            Self::None => false,
        }
    }
}

/// A vertex's screen position and depth, without a color.
///
/// `x` grows right, `y` down, in pixels from the top-left corner of pixel
/// (0, 0): `I16F16`, range `-32768..32768`, resolution `2^-16`, rounded by
/// the rasterizer to its subpixel grid. `z` is the 16-bit depth (0 near,
/// 65535 far). The same meaning as [`ScreenVertex`](super::ScreenVertex)'s
/// fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Position {
    /// Horizontal position in pixels.
    pub x: I16F16,
    /// Vertical position in pixels, downwards.
    pub y: I16F16,
    /// Depth, 0 = near plane, 65535 = far plane.
    pub z: u16,
}

impl Position {
    /// The position `(x, y)` at depth `z`.
    pub const fn new(x: I16F16, y: I16F16, z: u16) -> Self {
        Self { x, y, z }
    }
}

impl<M: Interpolation, const S: u32> Rasterizer<M, S> {
    /// Snaps and culls; `Err` for `draw`'s errors, `Ok(Err(kept))` when
    /// there is nothing to draw.
    fn prepare<T: RowWindow + ?Sized>(
        target: &T,
        pos: &[Position; 3],
        cull: Cull,
    ) -> Result<Result<Setup, bool>, RasterError> {
        Ok(match Self::setup(target, pos.map(|p| (p.x, p.y)), cull)? {
            Prepared::Culled => Err(false),
            Prepared::Empty => Err(true),
            Prepared::Ready(setup) => Ok(setup),
        })
    }

    /// Draws one triangle in one color, depth interpolated, unless `cull`
    /// drops it.
    ///
    /// Returns `Ok(false)` when culled (or of zero area), `Ok(true)`
    /// otherwise; see the [module docs](crate::raster) for facing.
    ///
    /// ```
    /// use fixel::{fixed::types::I16F16, Cull, Exact, Frame, Position, Rasterizer, Rgba, Target};
    ///
    /// let p = |x: i32, y: i32| Position::new(I16F16::from_num(x), I16F16::from_num(y), 100);
    /// let red = Rgba::new(255, 0, 0, 255);
    /// let mut frame = Frame::<8, 8>::new(Rgba::BLACK);
    /// let raster = Rasterizer::<Exact, 4>::new();
    /// // Clockwise on screen (y down): a back face.
    /// let back = [p(0, 0), p(8, 0), p(0, 8)];
    /// assert_eq!(raster.draw_flat(&mut frame, &back, Cull::Back, red), Ok(false));
    /// assert_eq!(frame.pixel(0, 0).unwrap().color, Rgba::BLACK);
    /// let front = [p(0, 0), p(0, 8), p(8, 0)];
    /// assert_eq!(raster.draw_flat(&mut frame, &front, Cull::Back, red), Ok(true));
    /// assert_eq!(frame.pixel(0, 0).unwrap().color, red);
    /// ```
    pub fn draw_flat<T: RowWindow + ?Sized>(
        &self,
        target: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        color: Rgba,
    ) -> Result<bool, RasterError> {
        let setup = match Self::prepare(target, pos, cull)? {
            Ok(setup) => setup,
            Err(kept) => return Ok(kept),
        };
        let z = setup.plane(pos.map(|p| p.z));
        Self::run::<_, _, 0, 8>(target, &setup, z, [], super::FlatShader(color));
        Ok(true)
    }

    /// Draws one triangle with Gouraud-interpolated 8.8 intensities, unless
    /// `cull` drops it.
    ///
    /// `intensity[k]` holds vertex `k`'s R, G, B in the 8.8 format of the
    /// [module docs](crate::raster) (clipped to [`INTENSITY_MAX`]); `alpha` is written
    /// unchanged. Returns as [`draw_flat`](Self::draw_flat).
    pub fn draw_intensity<T: RowWindow + ?Sized>(
        &self,
        target: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        intensity: [[u16; 3]; 3],
        alpha: u8,
    ) -> Result<bool, RasterError> {
        let setup = match Self::prepare(target, pos, cull)? {
            Ok(setup) => setup,
            Err(kept) => return Ok(kept),
        };
        let z = setup.plane(pos.map(|p| p.z));
        let channel = |c: usize| setup.plane(intensity.map(|i| i[c].min(INTENSITY_MAX)));
        let planes = [channel(0), channel(1), channel(2)];
        Self::run::<_, _, 3, 16>(target, &setup, z, planes, IntensityShader(alpha));
        Ok(true)
    }

    /// Draws one triangle shaded per sample from exact linear numerators,
    /// unless `cull` drops it.
    ///
    /// `values[k]` holds vertex `k`'s `N` components (clipped to
    /// `±`[`LINEAR_MAX`]). `shader` is called once, with `D` (twice the
    /// snapped area, `1..=2^30`), before the first sample, and returns the
    /// per-sample shader; that is called with the numerators `L` of the
    /// [module docs](crate::raster) at each covered sample that passes the depth
    /// test, in no particular order, and its color is written with the Z.
    /// Neither is called for a culled triangle or one with no sample on the
    /// target. Returns as [`draw_flat`](Self::draw_flat).
    ///
    /// ```
    /// use fixel::{fixed::types::I16F16, Cull, Exact, Frame, Position, Rasterizer, Rgba, Target};
    ///
    /// let p = |x: i32, y: i32| Position::new(I16F16::from_num(x), I16F16::from_num(y), 100);
    /// let mut frame = Frame::<8, 8>::new(Rgba::BLACK);
    /// // One component, 0 at the first vertex and 255 at the other two: the
    /// // sample's value is L / D.
    /// let drawn = Rasterizer::<Exact, 4>::new().draw_linear(
    ///     &mut frame,
    ///     &[p(0, 0), p(0, 8), p(8, 0)],
    ///     Cull::Back,
    ///     [[0], [255], [255]],
    ///     |d| move |l: &[i64; 1]| Rgba::new((l[0] / d) as u8, 0, 0, 255),
    /// );
    /// assert_eq!(drawn, Ok(true));
    /// // Pixel (3, 3) is sampled at (3.5, 3.5): 255 * 7 / 8 = 223.1.
    /// assert_eq!(frame.pixel(3, 3).unwrap().color.r, 223);
    /// ```
    pub fn draw_linear<T, F, const N: usize>(
        &self,
        target: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        values: [[i32; N]; 3],
        shader: impl FnOnce(i64) -> F,
    ) -> Result<bool, RasterError>
    where
        T: RowWindow + ?Sized,
        F: FnMut(&[i64; N]) -> Rgba,
    {
        let setup = match Self::prepare(target, pos, cull)? {
            Ok(setup) => setup,
            Err(kept) => return Ok(kept),
        };
        let z = setup.plane(pos.map(|p| p.z));
        let lin = Linear::new(&setup, &values);
        let mut shade = shader(setup.d);
        let (cols, rows) = setup.cols_rows();
        if M::fits::<i32, 16>(&z, cols, rows) {
            let attrs = (M::stepper_down::<i32, 16>(&z, setup.skip), lin);
            traverse(target, setup.rect, setup.edges, attrs, |px, a| {
                write_lit(px, &a.0, &a.1, &mut shade)
            });
        } else {
            let attrs = (M::stepper_down::<i64, 16>(&z, setup.skip), lin);
            traverse(target, setup.rect, setup.edges, attrs, |px, a| {
                write_lit(px, &a.0, &a.1, &mut shade)
            });
        }
        Ok(true)
    }
}

/// The per-pixel stage of [`Rasterizer::draw_linear`]: depth test first, so
/// hidden samples cost no lighting.
#[inline(always)]
fn write_lit<Z: Stepper, const N: usize>(
    px: &mut RgbaZ,
    z: &Z,
    lin: &Linear<N>,
    shade: &mut impl FnMut(&[i64; N]) -> Rgba,
) {
    // Covered samples interpolate 16-bit vertex depths convexly: 0..=65535.
    let z = z.value() as u16;
    if z < px.z {
        *px = RgbaZ {
            color: shade(&lin.v),
            z,
        };
    }
}

/// Gouraud shading of 8.8 intensities: depth and R, G, B interpolated,
/// alpha constant.
struct IntensityShader(u8);

impl PixelShader<3> for IntensityShader {
    #[inline(always)]
    fn shade<Z: Stepper, C: Stepper>(&self, px: &mut RgbaZ, (z, [r, g, b]): &(Z, [C; 3])) {
        // At covered samples each channel lies in 0..=INTENSITY_MAX (exact:
        // a rounded convex combination; fast: below the exact value plus 1,
        // an integer, so at most INTENSITY_MAX, and above -1), and
        // (65280 + 128) >> 8 = 255: the byte fits.
        let byte = |c: &C| ((c.value() + 128) >> 8) as u8;
        super::write(px, z.value(), Rgba::new(byte(r), byte(g), byte(b), self.0));
    }
}
