//! The screen-space triangle rasterizer.
//!
//! Vertices are snapped to a grid of `2^-S` pixel, coverage follows the
//! top-left rule, and depth and colors are interpolated linearly in screen
//! space with integer steps, exactly or fast (see [`Exact`], [`Fast`]).
//!
//! # 3D entry points
//!
//! [`Rasterizer::draw_flat`], [`Rasterizer::draw_intensity`] and
//! [`Rasterizer::draw_linear`] take [`Position`]s, snap them like [`Rasterizer::draw`], cover
//! exactly the samples `draw` covers for the same positions, interpolate and
//! test depth the same way, and return `Ok(true)` when the triangle was kept
//! by the cull rule (drawn, or kept but off the target) and `Ok(false)` when
//! it was culled or has zero area after snapping. Errors are `draw`'s.
//!
//! ## Facing
//!
//! Front faces are counter-clockwise as seen by the camera: with y down,
//! twice the signed area of the snapped triangle in the caller's vertex
//! order, `(x1 - x0)(y2 - y0) - (y1 - y0)(x2 - x0)`, is negative. [`Cull`]
//! says which facing is dropped. A zero-area triangle covers nothing and is
//! reported as culled whatever the rule.
//!
//! ## Intensities (Gouraud)
//!
//! [`Rasterizer::draw_intensity`] takes per-vertex R, G, B intensities in an
//! "8.8" format: a `u16` holding `round(I * 255 * 256)` for an intensity `I`
//! in `[0, 1]`, range `0..=INTENSITY_MAX = 65280` (255.0 in byte units),
//! resolution `1/256` of a byte step. Larger inputs are clipped to
//! `INTENSITY_MAX`. Each channel is interpolated as a 16-bit attribute in
//! the rasterizer's mode (like Z) and the pixel's byte is `(v + 128) >> 8`,
//! the 8.8 value rounded to the nearest byte (ties up), at most 255.
//!
//! Bound. Let `x` be the unrounded interpolant of the 8.8 vertex values,
//! in byte units (the 8.8 plane divided by 256). [`Exact`] rounds `256 x`
//! to an integer (error at most 1/2 of an 8.8 unit) and that to a byte (at
//! most 1/2 byte), so `|byte - x| <= 1/2 + 1/512`. [`Fast`] is within one
//! 8.8 unit of `256 x` before the byte rounding, so `|byte - x| < 1/2 +
//! 1/256`. Against the unrounded `I * 255` of the vertex intensities,
//! their rounding to 8.8 adds at most 1/512: the byte is within one of the
//! correctly rounded `round(I * 255)` in both modes.
//!
//! ## Pixel operations
//!
//! The `_ops` entry points ([`Rasterizer::draw_ops`],
//! [`Rasterizer::draw_flat_ops`], [`Rasterizer::draw_intensity_ops`],
//! [`Rasterizer::draw_linear_ops`]) take a [`PixelOps`]: the depth test, a
//! Z write without the test, or no depth at all ([`DepthMode`]), and
//! whether alpha is written. The entry points without `_ops` are theirs
//! with [`PixelOps::DEFAULT`], the contract's test. Coverage and every
//! interpolated value are the same in all modes; only what is written
//! differs.
//!
//! ## Linear numerators (Phong)
//!
//! [`Rasterizer::draw_linear`] steps `N` components per vertex (an
//! unnormalized normal, `N = 3`; normal and view-space position, `N = 6`)
//! as exact numerators: at each sample the shader gets, per component,
//! `L(p) = D * (w0 a0 + w1 a1 + w2 a2)` where `w` are the barycentric
//! weights of the caller's vertices and `D` twice the snapped triangle's
//! area (`1..=2^30`, the same for every sample of a triangle). Equivalently
//! `L = ±(E12(p) a0 + E20(p) a1 + E01(p) a2)` with the edge functions of the
//! caller's order, the sign that of its area. Components are clipped to
//! `±LINEAR_MAX = ±(2^30 - 1)`, which bounds `|L|` below `2^62` at every
//! point the traversal visits; `L` is stepped by `i64` additions only.

mod edge;
mod interp;
mod linear;
mod lit;
mod ops;
mod resume;
mod setup;
mod snap;
#[cfg(test)]
mod tests;
mod traverse;
mod weights;

use core::marker::PhantomData;

use fixed::types::I16F16;

pub use interp::{Exact, Fast, Interpolation};
pub(crate) use lit::{Biased, Channels};
pub use lit::{Cull, Position, INTENSITY_MAX, LINEAR_MAX};
pub use ops::{DepthMode, PixelOps};
pub(crate) use resume::Start;
pub use resume::{Paused, Started};

use crate::color::Rgba;
use crate::num::Divisor;
use crate::target::band::RowWindow;
use crate::target::RgbaZ;
use edge::{eval, Edge};
use interp::Stepper;
use ops::{dispatch, Pass, Writer, DEFAULT_WRITER};
use setup::Setup;
use snap::{snap_point, SubPoint};
use traverse::{traverse, Rect, Split};

/// A vertex in screen space.
///
/// `x` grows right, `y` down, in pixels from the top-left corner of pixel
/// (0, 0); `I16F16` gives the range `-32768..32768` at a resolution of
/// `2^-16`, which the rasterizer rounds to its subpixel grid. `z` is the
/// 16-bit depth (0 near, 65535 far).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ScreenVertex {
    /// Horizontal position in pixels.
    pub x: I16F16,
    /// Vertical position in pixels, downwards.
    pub y: I16F16,
    /// Depth, 0 = near plane, 65535 = far plane.
    pub z: u16,
    /// Color and alpha.
    pub color: Rgba,
}

impl ScreenVertex {
    /// A vertex at `(x, y)` with depth `z` and `color`.
    pub const fn new(x: I16F16, y: I16F16, z: u16, color: Rgba) -> Self {
        Self { x, y, z, color }
    }
}

/// How a triangle's color varies across it. Depth is interpolated either way.
///
/// Each method is compiled only with its cargo feature (`flat`,
/// `gouraud`); a draw with a method the build leaves out draws nothing and
/// returns [`RasterError::ShadingDisabled`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Shading {
    /// The first vertex's color everywhere.
    Flat,
    /// All four channels interpolated between the vertices.
    #[default]
    Gouraud,
}

/// Why a triangle was not drawn. Nothing is written when an error is returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RasterError {
    /// A snapped vertex lies outside the guard band: more than
    /// [`Rasterizer::GUARD_BAND`] pixels from the target's center on either
    /// axis. Clip the triangle first (the 3D pipeline does).
    OutsideGuardBand,
    /// The target is larger than the guard band admits:
    /// `2 * Rasterizer::GUARD_BAND` pixels on either side.
    TargetTooLarge,
    /// The [`Shading`] method asked for is not compiled into this build
    /// (cargo features `flat`, `gouraud`).
    ShadingDisabled,
}

impl core::fmt::Display for RasterError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::OutsideGuardBand => "a vertex lies outside the guard band",
            Self::TargetTooLarge => "the target is larger than the guard band",
            Self::ShadingDisabled => "the shading method is not compiled into this build",
        })
    }
}

impl core::error::Error for RasterError {}

/// Draws screen-space triangles into a [`Target`](crate::Target) (or a
/// [`Band`](crate::target::band::Band) of one) with a depth test.
///
/// `M` is the interpolation mode ([`Exact`] or [`Fast`]) and `S` the number of
/// subpixel bits, `4..=8`; both are fixed at compile time, so a program pays
/// for the one it uses. The depth test passes when the fragment's Z is
/// strictly less than the stored Z; a passing fragment writes R, G, B, A and Z.
/// The `_ops` entry points take other [`PixelOps`] (no test, no Z, no alpha).
///
/// ```
/// use fixel::{fixed::types::I16F16, Exact, Frame, Rasterizer, Rgba, ScreenVertex, Shading, Target};
///
/// let v = |x: i32, y: i32, color| ScreenVertex::new(I16F16::from_num(x), I16F16::from_num(y), 100, color);
/// let red = Rgba::new(255, 0, 0, 255);
/// let mut frame = Frame::<8, 8>::new(Rgba::BLACK);
/// Rasterizer::<Exact, 4>::new()
///     .draw(&mut frame, &[v(0, 0, red), v(8, 0, red), v(0, 8, red)], Shading::Flat)
///     .unwrap();
/// assert_eq!(frame.pixel(0, 0).unwrap().color, red); // inside
/// assert_eq!(frame.pixel(7, 7).unwrap().color, Rgba::BLACK); // beyond the diagonal
/// assert_eq!(frame.pixel(0, 0).unwrap().z, 100);
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct Rasterizer<M: Interpolation = Exact, const S: u32 = 4> {
    mode: PhantomData<M>,
}

/// What setup found for a triangle.
enum Prepared {
    /// Dropped by the cull rule, or of zero area after snapping.
    Culled,
    /// Kept, but no sample of the target lies inside its bounding box.
    Empty,
    /// Kept, with samples to visit.
    Ready(Setup),
}

impl<M: Interpolation, const S: u32> Rasterizer<M, S> {
    const VALID: () = assert!(S >= 4 && S <= 8, "subpixel bits out of 4..=8");

    /// Half the side of the guard band in pixels: `2^(14 - S)`.
    pub const GUARD_BAND: i32 = 1 << (14 - S);

    /// The rasterizer.
    ///
    /// `S` outside `4..=8` does not compile:
    ///
    /// ```compile_fail,E0080
    /// let _ = fixel::Rasterizer::<fixel::Exact, 9>::new();
    /// ```
    ///
    /// ```compile_fail,E0080
    /// let _ = fixel::Rasterizer::<fixel::Fast, 3>::new();
    /// ```
    ///
    /// ```
    /// let _ = fixel::Rasterizer::<fixel::Exact, 8>::new();
    /// ```
    pub const fn new() -> Self {
        let () = Self::VALID;
        Self { mode: PhantomData }
    }

    /// Draws one triangle, either winding, clipped to the target, with the
    /// contract's depth test ([`PixelOps::DEFAULT`]).
    ///
    /// A zero-area triangle, or one whose samples all lie outside the target,
    /// draws nothing and is not an error. A shading method the build leaves
    /// out (cargo features `flat`, `gouraud`) draws nothing and returns
    /// [`RasterError::ShadingDisabled`].
    ///
    /// With [`Shading::Gouraud`] and one alpha at all three vertices, three
    /// channels are stepped and the alpha written as it is (the value the
    /// four-channel loop interpolates there, so the same pixels, bit for
    /// bit); with the `specialize` feature off, all four are stepped.
    pub fn draw<T: RowWindow + ?Sized>(
        &self,
        target: &mut T,
        vertices: &[ScreenVertex; 3],
        shading: Shading,
    ) -> Result<(), RasterError> {
        let constant_alpha = cfg!(feature = "specialize");
        if let Some(pass) = Self::draw_pass(target, vertices, shading, constant_alpha)? {
            pass.run(DEFAULT_WRITER);
        }
        Ok(())
    }

    /// [`draw`](Self::draw) with the pixel operations `ops`.
    ///
    /// With `ops.specialized` false, the general loop, which also steps all
    /// four channels of a Gouraud triangle whatever its alphas: the
    /// reference of the specialized loops. A specialized Gouraud draw that
    /// does not write alpha steps three channels.
    pub fn draw_ops<T: RowWindow + ?Sized>(
        &self,
        target: &mut T,
        vertices: &[ScreenVertex; 3],
        shading: Shading,
        ops: PixelOps,
    ) -> Result<(), RasterError> {
        let specialized = ops.specialized && cfg!(feature = "specialize");
        if let Some(mut pass) = Self::draw_pass(target, vertices, shading, specialized)? {
            if specialized && !ops.write_alpha {
                // The alpha is not written: its value does not matter.
                pass.alpha = Some(0);
            }
            dispatch(ops, pass);
        }
        Ok(())
    }

    /// Set up for [`draw`](Self::draw): `None` when nothing is to be drawn.
    /// `constant_alpha` allows the three-channel Gouraud loop.
    #[inline(always)]
    fn draw_pass<'a, T: RowWindow + ?Sized>(
        target: &'a mut T,
        vertices: &[ScreenVertex; 3],
        shading: Shading,
        constant_alpha: bool,
    ) -> Result<Option<Draw2d<'a, M, T>>, RasterError> {
        let enabled = match shading {
            Shading::Flat => cfg!(feature = "flat"),
            Shading::Gouraud => cfg!(feature = "gouraud"),
        };
        if !enabled {
            return Err(RasterError::ShadingDisabled);
        }
        let xy = vertices.map(|v| (v.x, v.y));
        let Prepared::Ready(setup) = Self::setup_for(target, xy, Cull::None)? else {
            return Ok(None);
        };
        let [a0, a1, a2] = vertices.map(|v| v.color.a);
        let alpha = (constant_alpha && a0 == a1 && a1 == a2).then_some(a0);
        Ok(Some(Draw2d {
            target,
            setup,
            vertices: *vertices,
            shading,
            alpha,
            mode: PhantomData,
        }))
    }

    /// Snaps the vertices, applies the cull rule to the snapped triangle,
    /// orders it clockwise and finds the samples of `target` to visit.
    #[inline(always)]
    fn setup_for<T: RowWindow + ?Sized>(
        target: &T,
        xy: [(I16F16, I16F16); 3],
        cull: Cull,
    ) -> Result<Prepared, RasterError> {
        Self::setup(target.frame_size(), target.row_range(), xy, cull)
    }

    /// [`Rasterizer::setup_for`] for a `frame` of width and height whose rows
    /// `rows` (`first .. end`) are to be visited.
    ///
    /// Never inlined: `scripts/budget.sh` counts the triangle setups of a
    /// frame as the entries of this function.
    #[inline(never)]
    fn setup(
        frame: (u16, u16),
        rows: (u16, u16),
        xy: [(I16F16, I16F16); 3],
        cull: Cull,
    ) -> Result<Prepared, RasterError> {
        let (w, h) = (i32::from(frame.0), i32::from(frame.1));
        // Every sample center must lie in the guard band around the center.
        if (w + 1) / 2 > Self::GUARD_BAND || (h + 1) / 2 > Self::GUARD_BAND {
            return Err(RasterError::TargetTooLarge);
        }
        let (cx, cy) = ((w / 2) << S, (h / 2) << S);
        let mut v = [SubPoint { x: 0, y: 0 }; 3];
        for (p, &(x, y)) in v.iter_mut().zip(&xy) {
            *p = snap_point(x, y, S, cx, cy).ok_or(RasterError::OutsideGuardBand)?;
        }
        // Facing is a property of the snapped triangle alone, decided before
        // the target's size is looked at.
        let mut d = edge::area2(v[0], v[1], v[2]);
        if d == 0 || cull.drops(d) {
            return Ok(Prepared::Culled);
        }
        // The vertices are checked first, so a triangle is rejected or
        // accepted the same way whatever the target's size.
        if w == 0 || h == 0 {
            return Ok(Prepared::Empty);
        }
        let swapped = d < 0;
        if swapped {
            v.swap(1, 2);
            d = -d;
        }
        // Pixel i's center is i * 2^S + 2^(S-1) - cx in relative units; the
        // samples inside [min, max] run from ceil((min + cx - half) / 2^S) to
        // floor((max + cx - half) / 2^S).
        let half = 1 << (S - 1);
        let span = |lo: i32, hi: i32, c: i32, n: i32| {
            let first = (lo + c - half + (1 << S) - 1) >> S;
            let last = (hi + c - half) >> S;
            (first.max(0), last.min(n - 1))
        };
        let xs = v.map(|p| p.x);
        let ys = v.map(|p| p.y);
        let min_max = |a: [i32; 3]| {
            (
                a.iter().copied().min().unwrap_or(0),
                a.iter().copied().max().unwrap_or(0),
            )
        };
        let ((x_lo, x_hi), (y_lo, y_hi)) = (min_max(xs), min_max(ys));
        let (x0, x1) = span(x_lo, x_hi, cx, w);
        let (y0, y1) = span(y_lo, y_hi, cy, h);
        if x0 > x1 || y0 > y1 {
            return Ok(Prepared::Empty);
        }
        // The target's rows clip the rows once per triangle; a triangle
        // outside them costs no traversal.
        let (r0, r1) = rows;
        let (mut ry0, mut ry1) = (y0.max(i32::from(r0)), y1.min(i32::from(r1) - 1));
        let at = |y: i32| SubPoint {
            x: (x0 << S) + half - cx,
            y: (y << S) + half - cy,
        };
        // Edge k runs between the two vertices other than k, opposite it.
        let [a, b, c] = v;
        // A horizontal edge (at most one: the area is not zero) opens or
        // closes whole rows by the sign of its biased function, which is
        // affine in the row: the rows it keeps are a prefix or a suffix of
        // the rectangle's, and the others are dropped here, so the walk
        // never tests it. Its vertices bound the rectangle's rows, so at
        // most the row through them is dropped.
        if a.y == b.y || b.y == c.y || c.y == a.y {
            (ry0, ry1) = horizontal_rows::<S>(v, (ry0, ry1), at(0));
        }
        if ry0 > ry1 {
            return Ok(Prepared::Empty);
        }
        let e0 = edge_values(v, at(y0));
        // Edge functions are exact integers: set up at the first visited
        // row, the walkers settle exactly where the full frame's walk gets.
        let e = if ry0 == y0 {
            e0
        } else {
            edge_values(v, at(ry0))
        };
        let edges = [
            Edge::new(b, c, e[0], S),
            Edge::new(c, a, e[1], S),
            Edge::new(a, b, e[2], S),
        ];
        // x0..=x1 and y0..=y1 lie in 0..w and 0..h, both at most 65535, and
        // ry0..=ry1 inside y0..=y1.
        let full = Rect {
            x0: x0 as u16,
            y0: y0 as u16,
            x1: x1 as u16,
            y1: y1 as u16,
        };
        let rect = Rect {
            y0: ry0 as u16,
            y1: ry1 as u16,
            ..full
        };
        // 0 < d <= 2^30 here (zero areas returned above): never `None`.
        let Some(div) = Divisor::new(d.unsigned_abs()) else {
            return Ok(Prepared::Culled);
        };
        // The middle vertex's first row, as `span` finds a first row.
        let split = Split::of(ys, |y| (y + cy - half + (1 << S) - 1) >> S);
        Ok(Prepared::Ready(Setup {
            swapped,
            rect,
            full,
            split,
            // ry0..=ry1 inside y0..=y1, frame rows.
            skip: (ry0 - y0) as u16,
            edges,
            e0,
            div,
            // x0..=x1 inside 0..w and y0..=y1 inside 0..h: in 0..=w + h - 2,
            // and w + h <= 2^12 (the guard band).
            room: ((w - (x1 - x0 + 1)) + (h - (y1 - y0 + 1))) as u16,
        }))
    }
}

/// The rows `ry0..=ry1` of triangle `v` (wound as the setup winds it) that
/// its horizontal edge keeps, the samples of row `y` lying at `at0 + (0, y
/// 2^S)`: the first and last rows dropped while the edge's biased
/// function is negative there (empty as `ry0 > ry1`). Out of line: a
/// triangle with a horizontal edge is the rare one.
#[inline(never)]
fn horizontal_rows<const S: u32>(
    v: [SubPoint; 3],
    (mut ry0, mut ry1): (i32, i32),
    at0: SubPoint,
) -> (i32, i32) {
    let [a, b, c] = v;
    for (p, q) in [(b, c), (c, a), (a, b)] {
        if p.y == q.y {
            let at = |y: i32| SubPoint {
                x: at0.x,
                y: at0.y + (y << S),
            };
            let inside = |y: i32| Edge::new(p, q, eval(p, q, at(y)), S).value >= 0;
            while ry0 <= ry1 && !inside(ry0) {
                ry0 += 1;
            }
            while ry0 <= ry1 && !inside(ry1) {
                ry1 -= 1;
            }
        }
    }
    (ry0, ry1)
}

/// The three edge functions of the triangle `v` at `p`, edge `k` running
/// between the two vertices other than `k`, opposite it. Inlined: it is the
/// one piece of setup every triangle runs twice in a band (at the frame's
/// rectangle and at the band's first row), cheaper in place than called.
#[inline(always)]
fn edge_values(v: [SubPoint; 3], p: SubPoint) -> [i32; 3] {
    let [a, b, c] = v;
    [eval(b, c, p), eval(c, a, p), eval(a, b, p)]
}

/// The screen-space draw of one triangle, set up, waiting for its writer.
struct Draw2d<'a, M, T: ?Sized> {
    target: &'a mut T,
    setup: Setup,
    vertices: [ScreenVertex; 3],
    shading: Shading,
    /// The alpha of every vertex, when the three-channel Gouraud loop may
    /// run (one alpha at all three vertices, or alpha not written).
    alpha: Option<u8>,
    mode: PhantomData<M>,
}

impl<M: Interpolation, T: RowWindow + ?Sized> Pass for Draw2d<'_, M, T> {
    type Output = ();

    #[inline(always)]
    #[cfg_attr(
        not(all(feature = "flat", feature = "gouraud")),
        allow(unused_variables)
    )]
    fn run<W: Writer>(self, w: W) {
        let Self {
            target,
            setup,
            vertices,
            shading,
            alpha,
            ..
        } = self;
        let z = vertices.map(|v| v.z);
        match shading {
            #[cfg(feature = "flat")]
            Shading::Flat => {
                let shader = FlatShader::new(vertices[0].color);
                run::<M, _, _, _, 0, 8>(target, &setup, z, [], shader, w);
            }
            #[cfg(feature = "gouraud")]
            Shading::Gouraud => {
                let channel = |f: fn(Rgba) -> u8| vertices.map(|v| u16::from(f(v.color)));
                let rgb = [channel(|c| c.r), channel(|c| c.g), channel(|c| c.b)];
                // The general writer keeps the four-channel loop alone.
                match alpha.filter(|_| W::SPECIALIZED) {
                    // A constant plane's value is the constant itself at
                    // every sample in both modes and both fast setups, and
                    // it fits the 32-bit word whatever the rectangle (`|N|
                    // = a D`, no step; no change of the weights' sum):
                    // the loop and its word are the four-channel loop's,
                    // less one channel.
                    Some(a) => {
                        run::<M, _, _, _, 3, 8>(target, &setup, z, rgb, GouraudShader3(a), w);
                    }
                    None => {
                        let [r, g, b] = rgb;
                        let colors = [r, g, b, channel(|c| c.a)];
                        run::<M, _, _, _, 4, 8>(target, &setup, z, colors, GouraudShader, w);
                    }
                }
            }
            // Refused by `draw_pass` before setup.
            #[allow(unreachable_patterns)]
            _ => {}
        }
    }
}

/// Steps depth `z` and `N` channels of `CB`-bit values `colors` (values
/// at the vertices in the caller's order) in i32 where they all fit, in
/// i64 otherwise, and writes with `w`.
fn run<M, T, P, W, const N: usize, const CB: u32>(
    target: &mut T,
    setup: &Setup,
    z: [u16; 3],
    colors: [[u16; 3]; N],
    shader: P,
    w: W,
) where
    M: Interpolation,
    T: RowWindow + ?Sized,
    P: PixelShader<N>,
    W: Writer,
{
    // The closures take the shader and the writer by value: their state (a
    // flat color, an alpha, the general writer's flags) then lies in the
    // closure the span loop borrows, loaded once per span instead of
    // through a second reference at every pixel.
    if let Some(mut attrs) = M::narrow::<CB, N>(setup, z, &colors) {
        traverse(target, setup.walk(), &mut attrs, move |px, a| {
            shader.shade(px, a, w)
        });
    } else {
        let mut attrs = setup.wide::<M, CB, N>(z, &colors);
        traverse(target, setup.walk(), &mut attrs, move |px, a| {
            shader.shade(px, a, w)
        });
    }
}

/// The pixel stage of a shading mode, given depth and `N` colors at a
/// covered sample, written by `w`.
trait PixelShader<const N: usize> {
    fn shade<Z: Stepper, C: Stepper, W: Writer>(&self, px: &mut RgbaZ, attrs: &(Z, [C; N]), w: W);
}

/// Flat shading: depth interpolated, one color, held as one word (`R | G
/// << 8 | B << 16 | A << 24`): on the Cortex-M0 the span reads the word and
/// shifts its bytes out, where an `Rgba` (byte-aligned) was read byte by
/// byte and put together at every pixel.
struct FlatShader(u32);

impl FlatShader {
    fn new(c: Rgba) -> Self {
        Self(u32::from_le_bytes([c.r, c.g, c.b, c.a]))
    }
}

impl PixelShader<0> for FlatShader {
    #[inline(always)]
    fn shade<Z: Stepper, C: Stepper, W: Writer>(&self, px: &mut RgbaZ, (z, _): &(Z, [C; 0]), w: W) {
        let [r, g, b, a] = self.0.to_le_bytes();
        w.put(px, z, || Rgba::new(r, g, b, a));
    }
}

/// Gouraud shading: depth and R, G, B, A interpolated.
#[cfg(feature = "gouraud")]
struct GouraudShader;

#[cfg(feature = "gouraud")]
impl PixelShader<4> for GouraudShader {
    #[inline(always)]
    fn shade<Z: Stepper, C: Stepper, W: Writer>(
        &self,
        px: &mut RgbaZ,
        (z, [r, g, b, a]): &(Z, [C; 4]),
        w: W,
    ) {
        // At covered samples each channel is a convex combination of 8-bit
        // vertex values, rounded: it lies in 0..=255.
        w.put(px, z, || {
            Rgba::new(
                r.value() as u8,
                g.value() as u8,
                b.value() as u8,
                a.value() as u8,
            )
        });
    }
}

/// Gouraud shading with one alpha: depth and R, G, B interpolated, alpha
/// constant.
#[cfg(feature = "gouraud")]
struct GouraudShader3(u8);

#[cfg(feature = "gouraud")]
impl PixelShader<3> for GouraudShader3 {
    #[inline(always)]
    fn shade<Z: Stepper, C: Stepper, W: Writer>(
        &self,
        px: &mut RgbaZ,
        (z, [r, g, b]): &(Z, [C; 3]),
        w: W,
    ) {
        // As GouraudShader: each channel lies in 0..=255 at covered samples.
        w.put(px, z, || {
            Rgba::new(r.value() as u8, g.value() as u8, b.value() as u8, self.0)
        });
    }
}
