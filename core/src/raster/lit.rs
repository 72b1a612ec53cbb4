//! Entry points for the 3D pipeline: culling on the snapped triangle, flat
//! color, 16-bit Gouraud intensities and exact linear numerators for
//! per-pixel lighting.
//!
//! The formats and bounds are documented on the [`raster`](super) module.

use core::marker::PhantomData;

use fixed::types::I16F16;

use super::interp::{Interpolation, Stepper};
use super::linear::Linear;
use super::ops::{dispatch, Pass, PixelOps, Writer, DEFAULT_WRITER};
use super::traverse::traverse;
use super::{run, FlatShader, PixelShader, Prepared, RasterError, Rasterizer, Setup};
use crate::color::Rgba;
use crate::target::band::RowWindow;
use crate::target::RgbaZ;

/// The largest 8.8 intensity: 255.0, i.e. `255 * 256`. Inputs above it are
/// clipped to it.
pub const INTENSITY_MAX: u16 = 255 * 256;

/// The half of an 8.8 intensity's last byte, added to every vertex value of
/// the intensity planes: a sample's byte is then the top byte of its
/// stepped value (`(v + 128) >> 8` of the unbiased `v` is `v' >> 8`), one
/// shift a channel in the pixel loop.
const INTENSITY_BIAS: u16 = 128;

/// The R, G, B channels of the 8.8 `intensity` at the three vertices
/// (channel by channel), each clipped to [`INTENSITY_MAX`] and biased by
/// [`INTENSITY_BIAS`].
///
/// Biased values lie in `128..=65408`, 16-bit like the plain ones, so every
/// bound of the planes holds as before. The bias moves the plane by exactly
/// `128` at every sample (the three edge functions sum to `D`), so both
/// modes step `v + 128` with the same rounding as `v`: the exact mode's
/// `floor(v + 1/2)` and the fast mode's rounded numerators move by the
/// integer `128` (times `2^F`), bit for bit; from the fast mode's weights
/// only the start moves, by `128 * 2^F`, the differences being the same.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Channels([[u16; 3]; 3]);

impl Channels {
    /// Every vertex's intensity zero.
    pub(crate) const ZERO: Self = Self([[INTENSITY_BIAS; 3]; 3]);

    /// The channels of the vertex intensities `intensity` (vertex by
    /// vertex, as [`Rasterizer::draw_intensity`] takes them).
    #[inline(always)]
    pub(crate) fn of(intensity: &[[u16; 3]; 3]) -> Self {
        let mut channels = Self::ZERO;
        for (k, &rgb) in intensity.iter().enumerate() {
            channels.set(k, Biased::of(rgb));
        }
        channels
    }

    /// Makes `rgb` the intensity of vertex `k` (0, 1 or 2).
    #[inline(always)]
    pub(crate) fn set(&mut self, k: usize, rgb: Biased) {
        for (channel, value) in self.0.iter_mut().zip(rgb.0) {
            channel[k] = value;
        }
    }

    /// The three channels' values at the vertices.
    #[inline(always)]
    pub(super) fn get(&self) -> &[[u16; 3]; 3] {
        &self.0
    }
}

/// One vertex's R, G, B 8.8 intensity clipped and biased as [`Channels`]
/// holds it: clipped once a vertex where it is kept for every triangle
/// around it (the pipeline's vertex cache), not once a triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Biased([u16; 3]);

impl Biased {
    /// All zero bits, below every biased value: the placeholder of a cache
    /// slot that holds no intensity (an empty slot is zero bits), never
    /// drawn.
    pub(crate) const NONE: Self = Self([0; 3]);

    /// `rgb` clipped to [`INTENSITY_MAX`] and biased.
    #[inline(always)]
    pub(crate) fn of(rgb: [u16; 3]) -> Self {
        Self(rgb.map(|c| c.min(INTENSITY_MAX) + INTENSITY_BIAS))
    }
}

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
        Ok(
            match Self::setup_for(target, pos.map(|p| (p.x, p.y)), cull)? {
                Prepared::Culled => Err(false),
                Prepared::Empty => Err(true),
                Prepared::Ready(setup) => Ok(setup),
            },
        )
    }

    /// Draws one triangle in one color, depth interpolated, unless `cull`
    /// drops it, with the contract's depth test: the pixels of
    /// [`draw_flat_ops`](Self::draw_flat_ops) with [`PixelOps::DEFAULT`],
    /// compiling that loop alone.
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
        Ok(match Self::flat_pass(target, pos, cull, color)? {
            Ok(pass) => pass.run(DEFAULT_WRITER),
            Err(kept) => kept,
        })
    }

    /// [`draw_flat`](Self::draw_flat) with the pixel operations `ops`.
    pub fn draw_flat_ops<T: RowWindow + ?Sized>(
        &self,
        target: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        color: Rgba,
        ops: PixelOps,
    ) -> Result<bool, RasterError> {
        Ok(match Self::flat_pass(target, pos, cull, color)? {
            Ok(pass) => dispatch(ops, pass),
            Err(kept) => kept,
        })
    }

    /// Set up for [`draw_flat`](Self::draw_flat); `Err(kept)` when there is
    /// nothing to draw.
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    fn flat_pass<'a, T: RowWindow + ?Sized>(
        target: &'a mut T,
        pos: &[Position; 3],
        cull: Cull,
        color: Rgba,
    ) -> Result<Result<Interpolated<'a, M, T, FlatShader, 0, 8>, bool>, RasterError> {
        Ok(Self::prepare(target, pos, cull)?.map(|setup| Interpolated {
            z: pos.map(|p| p.z),
            colors: [],
            setup,
            target,
            shader: FlatShader::new(color),
            mode: PhantomData,
        }))
    }

    /// Draws one triangle with Gouraud-interpolated 8.8 intensities, unless
    /// `cull` drops it, with the contract's depth test (the pixels of
    /// [`draw_intensity_ops`](Self::draw_intensity_ops) with
    /// [`PixelOps::DEFAULT`]).
    ///
    /// `intensity[k]` holds vertex `k`'s R, G, B in the 8.8 format of the
    /// [module docs](crate::raster) (clipped to [`INTENSITY_MAX`]); `alpha` is written
    /// unchanged. Returns as [`draw_flat`](Self::draw_flat).
    pub fn draw_intensity<T: RowWindow + ?Sized>(
        &self,
        target: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        intensity: &[[u16; 3]; 3],
        alpha: u8,
    ) -> Result<bool, RasterError> {
        let channels = Channels::of(intensity);
        Ok(
            match Self::intensity_pass(target, pos, cull, &channels, alpha)? {
                Ok(pass) => pass.run(DEFAULT_WRITER),
                Err(kept) => kept,
            },
        )
    }

    /// [`draw_intensity`](Self::draw_intensity) with the pixel operations
    /// `ops`.
    pub fn draw_intensity_ops<T: RowWindow + ?Sized>(
        &self,
        target: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        intensity: &[[u16; 3]; 3],
        alpha: u8,
        ops: PixelOps,
    ) -> Result<bool, RasterError> {
        self.draw_channels_ops(target, pos, cull, &Channels::of(intensity), alpha, ops)
    }

    /// [`draw_intensity_ops`](Self::draw_intensity_ops) of intensities
    /// already clipped and biased (the pipeline's, clipped once a vertex):
    /// the one copy of its pixel loops.
    pub(crate) fn draw_channels_ops<T: RowWindow + ?Sized>(
        &self,
        target: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        channels: &Channels,
        alpha: u8,
        ops: PixelOps,
    ) -> Result<bool, RasterError> {
        Ok(
            match Self::intensity_pass(target, pos, cull, channels, alpha)? {
                Ok(pass) => dispatch(ops, pass),
                Err(kept) => kept,
            },
        )
    }

    /// Set up for [`draw_intensity`](Self::draw_intensity); `Err(kept)`
    /// when there is nothing to draw.
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    fn intensity_pass<'a, T: RowWindow + ?Sized>(
        target: &'a mut T,
        pos: &[Position; 3],
        cull: Cull,
        channels: &Channels,
        alpha: u8,
    ) -> Result<Result<Interpolated<'a, M, T, IntensityShader, 3, 16>, bool>, RasterError> {
        Ok(Self::prepare(target, pos, cull)?.map(|setup| Interpolated {
            z: pos.map(|p| p.z),
            colors: *channels.get(),
            setup,
            target,
            shader: IntensityShader(alpha),
            mode: PhantomData,
        }))
    }

    /// Draws one triangle shaded per sample from exact linear numerators,
    /// unless `cull` drops it, with the contract's depth test (the pixels of
    /// [`draw_linear_ops`](Self::draw_linear_ops) with [`PixelOps::DEFAULT`]).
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
    ///     &[[0], [255], [255]],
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
        values: &[[i32; N]; 3],
        shader: impl FnOnce(i64) -> F,
    ) -> Result<bool, RasterError>
    where
        T: RowWindow + ?Sized,
        F: FnMut(&[i64; N]) -> Rgba,
    {
        Ok(
            match Self::linear_pass(target, pos, cull, values, shader)? {
                Ok(pass) => pass.run(DEFAULT_WRITER),
                Err(kept) => kept,
            },
        )
    }

    /// [`draw_linear`](Self::draw_linear) with the pixel operations `ops`.
    ///
    /// The per-sample shader is called at each covered sample whose
    /// fragment is written: those that pass the test with
    /// [`DepthMode::Test`](super::DepthMode::Test), every covered sample
    /// otherwise.
    pub fn draw_linear_ops<T, F, const N: usize>(
        &self,
        target: &mut T,
        pos: &[Position; 3],
        cull: Cull,
        values: &[[i32; N]; 3],
        shader: impl FnOnce(i64) -> F,
        ops: PixelOps,
    ) -> Result<bool, RasterError>
    where
        T: RowWindow + ?Sized,
        F: FnMut(&[i64; N]) -> Rgba,
    {
        Ok(
            match Self::linear_pass(target, pos, cull, values, shader)? {
                Ok(pass) => dispatch(ops, pass),
                Err(kept) => kept,
            },
        )
    }

    /// Set up for [`draw_linear`](Self::draw_linear); `Err(kept)` when
    /// there is nothing to draw (and `shader` not called).
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    fn linear_pass<'a, T, F, const N: usize>(
        target: &'a mut T,
        pos: &[Position; 3],
        cull: Cull,
        values: &'a [[i32; N]; 3],
        shader: impl FnOnce(i64) -> F,
    ) -> Result<Result<LinearPass<'a, M, T, F, N>, bool>, RasterError>
    where
        T: RowWindow + ?Sized,
        F: FnMut(&[i64; N]) -> Rgba,
    {
        Ok(Self::prepare(target, pos, cull)?.map(|setup| LinearPass {
            z: pos.map(|p| p.z),
            values,
            shade: shader(setup.d()),
            setup,
            target,
            mode: PhantomData,
        }))
    }
}

/// A triangle set up with its vertices' depths and `N` channels of
/// `CB`-bit values, waiting for its writer.
pub(super) struct Interpolated<'a, M, T: ?Sized, P, const N: usize, const CB: u32> {
    target: &'a mut T,
    setup: Setup,
    z: [u16; 3],
    colors: [[u16; 3]; N],
    shader: P,
    mode: PhantomData<M>,
}

impl<M, T, P, const N: usize, const CB: u32> Pass for Interpolated<'_, M, T, P, N, CB>
where
    M: Interpolation,
    T: RowWindow + ?Sized,
    P: PixelShader<N>,
{
    /// Always `true`: the triangle was kept.
    type Output = bool;

    #[inline(always)]
    fn run<W: Writer>(self, w: W) -> bool {
        run::<M, T, P, W, N, CB>(
            self.target,
            &self.setup,
            self.z,
            self.colors,
            self.shader,
            w,
        );
        true
    }
}

/// A triangle set up with its depth plane and linear numerators, waiting
/// for its writer.
pub(super) struct LinearPass<'a, M, T: ?Sized, F, const N: usize> {
    target: &'a mut T,
    setup: Setup,
    z: [u16; 3],
    /// The vertices' values (the caller's), made into numerators only
    /// where the walk starts: the numerators are twice their size, and each
    /// move of the pass is a copy on the stack the band paths keep while
    /// the span loops run.
    values: &'a [[i32; N]; 3],
    shade: F,
    mode: PhantomData<M>,
}

impl<M, T, F, const N: usize> Pass for LinearPass<'_, M, T, F, N>
where
    M: Interpolation,
    T: RowWindow + ?Sized,
    F: FnMut(&[i64; N]) -> Rgba,
{
    /// Always `true`: the triangle was kept.
    type Output = bool;

    // Inlined into the draw: the pass (its setup, planes and shader) is then
    // not copied into a second stack frame below the draw's, which the
    // band paths keep while the span loops run.
    #[inline(always)]
    fn run<W: Writer>(self, w: W) -> bool {
        let Self {
            target,
            setup,
            z,
            values,
            mut shade,
            ..
        } = self;
        // The writer calls the shader only for the fragments it writes:
        // with the depth test, hidden samples cost no lighting.
        if let Some((z, [])) = M::narrow::<8, 0>(&setup, z, &[]) {
            let mut attrs = (z, Linear::ZERO);
            attrs.1.set(&setup, values);
            traverse(target, setup.walk(), &mut attrs, |px, a| {
                w.put(px, &a.0, || shade(&a.1.v))
            });
        } else {
            let mut attrs = (setup.wide::<M, 8, 0>(z, &[]).0, Linear::ZERO);
            attrs.1.set(&setup, values);
            traverse(target, setup.walk(), &mut attrs, |px, a| {
                w.put(px, &a.0, || shade(&a.1.v))
            });
        }
        true
    }
}

/// Gouraud shading of 8.8 intensities: depth and R, G, B interpolated,
/// alpha constant.
pub(super) struct IntensityShader(pub(super) u8);

impl PixelShader<3> for IntensityShader {
    #[inline(always)]
    fn shade<Z: Stepper, C: Stepper, W: Writer>(
        &self,
        px: &mut RgbaZ,
        (z, [r, g, b]): &(Z, [C; 3]),
        w: W,
    ) {
        // At covered samples each biased channel lies in 128..=65408
        // (exact: a rounded convex combination of INTENSITY_MAX + 128 at
        // most; fast: below the exact value plus 1, an integer, so at most
        // that, and above 127), and 65408 >> 8 = 255: the byte fits, and it
        // is the unbiased value's (v + 128) >> 8.
        let byte = |c: &C| (c.value() >> 8) as u8;
        w.put(px, z, || Rgba::new(byte(r), byte(g), byte(b), self.0));
    }
}
