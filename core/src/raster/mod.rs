//! The screen-space triangle rasterizer.
//!
//! Vertices are snapped to a grid of `2^-S` pixel, coverage follows the
//! top-left rule, and depth and colors are interpolated linearly in screen
//! space with integer steps, exactly or fast (see [`Exact`], [`Fast`]).

mod edge;
mod interp;
mod snap;
#[cfg(test)]
mod tests;
mod traverse;

use core::marker::PhantomData;

use fixed::types::I16F16;

pub use interp::{Exact, Fast, Interpolation};

use crate::color::Rgba;
use crate::target::{RgbaZ, Target};
use edge::{eval, Edge};
use interp::{Plane, Stepper};
use snap::{snap_point, SubPoint};
use traverse::{traverse, Rect};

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
}

impl core::fmt::Display for RasterError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::OutsideGuardBand => "a vertex lies outside the guard band",
            Self::TargetTooLarge => "the target is larger than the guard band",
        })
    }
}

impl core::error::Error for RasterError {}

/// Draws screen-space triangles into a [`Target`] with a depth test.
///
/// `M` is the interpolation mode ([`Exact`] or [`Fast`]) and `S` the number of
/// subpixel bits, `4..=8`; both are fixed at compile time, so a program pays
/// for the one it uses. The depth test passes when the fragment's Z is
/// strictly less than the stored Z; a passing fragment writes R, G, B, A and Z.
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

/// The snapped, correctly wound triangle and the samples it may cover.
struct Setup {
    /// The vertices' indices into the caller's array, in winding order.
    order: [usize; 3],
    rect: Rect,
    edges: [Edge; 3],
    /// Unbiased edge functions at the first sample, opposite each vertex.
    e0: [i64; 3],
    d: i64,
}

impl Setup {
    /// The plane of an attribute with values `a` at the vertices in the
    /// caller's order.
    fn plane(&self, a: [u16; 3]) -> Plane {
        let a = self.order.map(|k| i64::from(a[k]));
        let sum = |f: &dyn Fn(usize) -> i64| (0..3).map(|k| f(k) * a[k]).sum::<i64>();
        Plane {
            n0: sum(&|k| self.e0[k]),
            nx: sum(&|k| i64::from(self.edges[k].step_x)),
            ny: sum(&|k| i64::from(self.edges[k].step_y)),
            d: self.d,
        }
    }

    fn cols_rows(&self) -> (i64, i64) {
        (
            i64::from(self.rect.x1 - self.rect.x0) + 1,
            i64::from(self.rect.y1 - self.rect.y0) + 1,
        )
    }
}

impl<M: Interpolation, const S: u32> Rasterizer<M, S> {
    const VALID: () = assert!(S >= 4 && S <= 8, "subpixel bits out of 4..=8");

    /// Half the side of the guard band in pixels: `2^(14 - S)`.
    pub const GUARD_BAND: i32 = 1 << (14 - S);

    /// The rasterizer.
    pub const fn new() -> Self {
        let () = Self::VALID;
        Self { mode: PhantomData }
    }

    /// Draws one triangle, either winding, clipped to the target.
    ///
    /// A zero-area triangle, or one whose samples all lie outside the target,
    /// draws nothing and is not an error.
    pub fn draw<T: Target + ?Sized>(
        &self,
        target: &mut T,
        vertices: &[ScreenVertex; 3],
        shading: Shading,
    ) -> Result<(), RasterError> {
        let Some(setup) = Self::setup(target, vertices)? else {
            return Ok(());
        };
        let z = setup.plane(vertices.map(|v| v.z));
        match shading {
            Shading::Flat => Self::run(target, &setup, z, [], FlatShader(vertices[0].color)),
            Shading::Gouraud => {
                let channel =
                    |f: fn(Rgba) -> u8| setup.plane(vertices.map(|v| u16::from(f(v.color))));
                let colors = [
                    channel(|c| c.r),
                    channel(|c| c.g),
                    channel(|c| c.b),
                    channel(|c| c.a),
                ];
                Self::run(target, &setup, z, colors, GouraudShader);
            }
        }
        Ok(())
    }

    /// Steps depth and `N` color planes in i32 where they all fit, in i64
    /// otherwise.
    fn run<T, P, const N: usize>(
        target: &mut T,
        setup: &Setup,
        z: Plane,
        colors: [Plane; N],
        shader: P,
    ) where
        T: Target + ?Sized,
        P: PixelShader<N>,
    {
        let (cols, rows) = setup.cols_rows();
        let narrow = M::fits::<i32, 16>(&z, cols, rows)
            && colors.iter().all(|c| M::fits::<i32, 8>(c, cols, rows));
        if narrow {
            let attrs = (
                M::stepper::<i32, 16>(&z),
                colors.map(|c| M::stepper::<i32, 8>(&c)),
            );
            traverse(target, setup.rect, setup.edges, attrs, |px, a| {
                shader.shade(px, a)
            });
        } else {
            let attrs = (
                M::stepper::<i64, 16>(&z),
                colors.map(|c| M::stepper::<i64, 8>(&c)),
            );
            traverse(target, setup.rect, setup.edges, attrs, |px, a| {
                shader.shade(px, a)
            });
        }
    }

    /// Snaps the vertices, orders them clockwise and finds the samples to
    /// visit; `None` when there are none.
    fn setup<T: Target + ?Sized>(
        target: &T,
        vertices: &[ScreenVertex; 3],
    ) -> Result<Option<Setup>, RasterError> {
        let (w, h) = (i32::from(target.width()), i32::from(target.height()));
        // Every sample center must lie in the guard band around the center.
        if (w + 1) / 2 > Self::GUARD_BAND || (h + 1) / 2 > Self::GUARD_BAND {
            return Err(RasterError::TargetTooLarge);
        }
        let (cx, cy) = ((w / 2) << S, (h / 2) << S);
        let mut v = [SubPoint { x: 0, y: 0 }; 3];
        for (p, vertex) in v.iter_mut().zip(vertices) {
            *p = snap_point(vertex.x, vertex.y, S, cx, cy).ok_or(RasterError::OutsideGuardBand)?;
        }
        // The vertices are checked first, so a triangle is rejected or
        // accepted the same way whatever the target's size.
        if w == 0 || h == 0 {
            return Ok(None);
        }
        let mut order = [0, 1, 2];
        let mut d = edge::area2(v[0], v[1], v[2]);
        if d == 0 {
            return Ok(None);
        }
        if d < 0 {
            v.swap(1, 2);
            order.swap(1, 2);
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
            return Ok(None);
        }
        let p0 = SubPoint {
            x: (x0 << S) + half - cx,
            y: (y0 << S) + half - cy,
        };
        let opposite = [(1, 2), (2, 0), (0, 1)];
        let edges = opposite.map(|(a, b)| Edge::new(v[a], v[b], p0, S));
        let e0 = opposite.map(|(a, b)| i64::from(eval(v[a], v[b], p0)));
        // x0..=x1 and y0..=y1 lie in 0..w and 0..h, both at most 65535.
        let rect = Rect {
            x0: x0 as u16,
            y0: y0 as u16,
            x1: x1 as u16,
            y1: y1 as u16,
        };
        Ok(Some(Setup {
            order,
            rect,
            edges,
            e0,
            d: i64::from(d),
        }))
    }
}

/// The pixel stage of a shading mode, given depth and `N` colors at a
/// covered sample.
trait PixelShader<const N: usize> {
    fn shade<Z: Stepper, C: Stepper>(&self, px: &mut RgbaZ, attrs: &(Z, [C; N]));
}

/// Flat shading: depth interpolated, one color.
struct FlatShader(Rgba);

impl PixelShader<0> for FlatShader {
    #[inline(always)]
    fn shade<Z: Stepper, C: Stepper>(&self, px: &mut RgbaZ, (z, _): &(Z, [C; 0])) {
        write(px, z.value(), self.0);
    }
}

/// Gouraud shading: depth and R, G, B, A interpolated.
struct GouraudShader;

impl PixelShader<4> for GouraudShader {
    #[inline(always)]
    fn shade<Z: Stepper, C: Stepper>(&self, px: &mut RgbaZ, (z, [r, g, b, a]): &(Z, [C; 4])) {
        // At covered samples each channel is a convex combination of 8-bit
        // vertex values, rounded: it lies in 0..=255.
        let color = Rgba::new(
            r.value() as u8,
            g.value() as u8,
            b.value() as u8,
            a.value() as u8,
        );
        write(px, z.value(), color);
    }
}

/// The pixel stage: depth test, then write color and depth.
#[inline(always)]
fn write(px: &mut RgbaZ, z: i32, color: Rgba) {
    // Covered samples interpolate 16-bit vertex depths convexly: 0..=65535.
    let z = z as u16;
    if z < px.z {
        *px = RgbaZ { color, z };
    }
}
