//! Pixel operations: what the pixel stage does at a covered sample.
//!
//! A draw states its [`PixelOps`]: how it uses the depth buffer
//! ([`DepthMode`]) and whether it writes alpha. Each combination a scene
//! commonly needs runs a pixel loop compiled for exactly it (the
//! *specialized* loops, cargo feature `specialize`); the rest, and every
//! draw with [`PixelOps::specialized`] false, run the *general* loop, which
//! checks the settings at each pixel. Both give the same pixels, bit for
//! bit; the choice is made once per triangle.
//!
//! The loops compiled and the effect of the cargo features are listed on
//! [`PixelOps`].

use super::interp::Stepper;
use crate::color::Rgba;
use crate::target::RgbaZ;

/// Whether this build carries depth tests and Z writes.
const DEPTH: bool = cfg!(feature = "depth");

/// How a draw uses the depth buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum DepthMode {
    /// The contract's test: a fragment passes when its Z is strictly less
    /// than the stored Z, and a passing fragment writes its color and Z.
    #[default]
    Test,
    /// No test: every covered sample writes its color and Z. The same
    /// pixels as [`Test`](Self::Test) where no two triangles of the frame
    /// overlap and every fragment's Z is below the stored one (a frame
    /// cleared to Z = 65535 and vertex depths below 65535), at no read of Z.
    Write,
    /// No test, Z untouched: every covered sample writes its color, in the
    /// order the triangles are drawn (painter's order). A frame drawn with
    /// `Off` alone never reads Z, so it need not clear it
    /// ([`Target::clear_color`](crate::Target::clear_color)).
    Off,
}

/// What the pixel stage does at a covered sample: the depth mode, whether
/// alpha is written, and whether the loop compiled for these settings runs.
///
/// [`PixelOps::DEFAULT`] (`Test`, alpha written, specialized) is what the
/// draws without `_ops` use: the contract's depth test and a write of R, G,
/// B, A and Z.
///
/// # The loops compiled
///
/// Each `_ops` entry point ([`Rasterizer::draw_flat_ops`],
/// [`draw_intensity_ops`](super::Rasterizer::draw_intensity_ops),
/// [`draw_linear_ops`](super::Rasterizer::draw_linear_ops) and the screen-space
/// [`draw_ops`](super::Rasterizer::draw_ops)) picks its loop once per triangle.
/// With `specialize` (the default) a program that calls one carries, per
/// interpolation word (32 or 64 bits, chosen per triangle as before):
///
/// | depth | alpha written | loop |
/// |---|---|---|
/// | `Test` | yes | specialized (the default of every draw) |
/// | `Test` | no | specialized |
/// | `Write` | yes | specialized |
/// | `Write` | no | specialized (a convex mesh drawn alone, opaque) |
/// | `Off` | yes | specialized |
/// | `Off` | no | general |
///
/// five specialized loops and the general one (for `specialized: false`
/// and the last row). The screen-space Gouraud draw has each of the five
/// twice, with four channels stepped and with three (one alpha at all three
/// vertices, or alpha not written). The draws without `_ops` carry their
/// default loop alone (and [`Rasterizer::draw`] its three-channel twin).
/// Without `specialize` every draw runs the general loop, one loop an
/// entry point and shading: less flash, more instructions a pixel where
/// the compiler does not hoist the checks (measured on the host: the same
/// for flat shading, twice as many for `draw_linear` without the test).
/// With `specialize-default` alone (which `specialize` includes) the
/// default settings get their specialized loop, and so do those of
/// [`PixelOps::SOLE_OPAQUE`] (`Write`, alpha not written: what
/// [`DrawOptions::for_mesh`] gives a shaded mesh drawn alone, opaque), and
/// every other setting the general one: three loops an entry point and
/// shading (on the micro:bit's fast reference build the default's took 31
/// KB more flash, and 19 instructions fewer a Gouraud pixel of the M0).
///
/// [`DrawOptions::for_mesh`]: crate::pipeline::DrawOptions::for_mesh
///
/// Which to choose: `Off` where depth is never needed (2D, a single convex
/// object, painter's order), `Write` where a frame's triangles do not
/// overlap but a later draw tests against them, `Test` otherwise; and
/// alpha written unless the stored alpha must survive (leaving it saves
/// nothing measurable, and over an opaque target opaque draws give the
/// same pixels either way).
///
/// [`Rasterizer::draw_flat_ops`]: super::Rasterizer::draw_flat_ops
/// [`Rasterizer::draw`]: super::Rasterizer::draw
///
/// # Without the `depth` feature
///
/// No depth-test or Z-write code is compiled: every [`DepthMode`] behaves
/// as [`DepthMode::Off`] (color written at every covered sample, Z left as
/// it is), so draws land in painter's order and Z keeps its clear value.
/// [`effective_depth`](Self::effective_depth) says which mode a build applies.
///
/// ```
/// use fixel::{fixed::types::I16F16, Cull, DepthMode, Fast, Frame, PixelOps, Position};
/// use fixel::{Rasterizer, Rgba, Target};
///
/// let p = |x: i32, y: i32, z| Position::new(I16F16::from_num(x), I16F16::from_num(y), z);
/// let raster = Rasterizer::<Fast, 4>::new();
/// let mut frame = Frame::<8, 8>::new(Rgba::BLACK);
/// let near = [p(0, 0, 100), p(0, 8, 100), p(8, 0, 100)];
/// let far = [p(0, 0, 9000), p(0, 8, 9000), p(8, 0, 9000)];
/// let red = Rgba::new(255, 0, 0, 255);
/// let blue = Rgba::new(0, 0, 255, 255);
/// raster.draw_flat(&mut frame, &near, Cull::Back, red).unwrap();
/// // Tested, the farther triangle is hidden.
/// raster.draw_flat(&mut frame, &far, Cull::Back, blue).unwrap();
/// assert_eq!(frame.pixel(1, 1).unwrap().color, red);
/// // Without the test it paints over, and Z stays the nearer one.
/// let off = PixelOps { depth: DepthMode::Off, ..PixelOps::DEFAULT };
/// raster.draw_flat_ops(&mut frame, &far, Cull::Back, blue, off).unwrap();
/// assert_eq!(frame.pixel(1, 1).unwrap(), fixel::RgbaZ { color: blue, z: 100 });
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PixelOps {
    /// How the depth buffer is used.
    pub depth: DepthMode,
    /// Whether the A byte is written; `false` leaves the stored alpha as it
    /// is (R, G, B and, by the depth mode, Z written): right for opaque
    /// targets, whose alpha nobody reads.
    pub write_alpha: bool,
    /// `true`: the loop compiled for exactly these settings, where the
    /// build has one (see [`PixelOps`]); `false`: the general
    /// loop, which checks the settings at each pixel. Both give the same
    /// pixels; `false` is the reference of tests and benchmarks.
    pub specialized: bool,
}

impl PixelOps {
    /// The contract's pixel stage: depth test, R, G, B, A and Z written,
    /// specialized.
    pub const DEFAULT: Self = Self {
        depth: DepthMode::Test,
        write_alpha: true,
        specialized: true,
    };

    /// The operations [`DrawOptions::for_mesh`] gives a shaded mesh drawn
    /// alone into a cleared frame, all opaque (and a flat one too in a
    /// build with `specialize-default` but not `specialize`): Z written
    /// without the test, alpha not written, specialized. The second loop
    /// that `specialize-default` compiles (see above).
    ///
    /// [`DrawOptions::for_mesh`]: crate::pipeline::DrawOptions::for_mesh
    pub const SOLE_OPAQUE: Self = Self {
        depth: DepthMode::Write,
        write_alpha: false,
        specialized: true,
    };

    /// The depth mode this build applies: [`depth`](Self::depth) with the
    /// `depth` feature, [`DepthMode::Off`] without it.
    pub const fn effective_depth(self) -> DepthMode {
        if DEPTH {
            self.depth
        } else {
            DepthMode::Off
        }
    }

    /// Whether the depth test runs (in this build).
    const fn tests(self) -> bool {
        matches!(self.effective_depth(), DepthMode::Test)
    }

    /// Whether Z is written (in this build).
    const fn writes_z(self) -> bool {
        !matches!(self.effective_depth(), DepthMode::Off)
    }
}

impl Default for PixelOps {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The pixel writer of one loop: the depth test and the writes, for the
/// fragment at a covered sample.
pub(crate) trait Writer: Copy {
    /// Whether this is a specialized writer: a loop that may be
    /// specialized further (the three-channel Gouraud loop); the general
    /// writer's loops stay the general ones.
    #[cfg_attr(not(feature = "gouraud"), allow(dead_code))]
    const SPECIALIZED: bool;

    /// Writes the fragment of depth `z` into `px` by the writer's
    /// settings; `color` is called only when the fragment is written
    /// (hidden samples cost no shading).
    ///
    /// `z` is the depth stepper at a covered sample, whose value is a
    /// convex combination of 16-bit vertex depths: `0..=65535`.
    fn put(&self, px: &mut RgbaZ, z: &impl Stepper, color: impl FnOnce() -> Rgba);
}

/// The writer compiled for one setting: the depth test when `TEST`, Z
/// written when `ZWRITE`, alpha written when `ALPHA` (test and Z write only
/// with the `depth` feature).
#[cfg(feature = "specialize-default")]
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fixed<const TEST: bool, const ZWRITE: bool, const ALPHA: bool>;

#[cfg(feature = "specialize-default")]
impl<const TEST: bool, const ZWRITE: bool, const ALPHA: bool> Writer
    for Fixed<TEST, ZWRITE, ALPHA>
{
    const SPECIALIZED: bool = true;

    #[inline(always)]
    fn put(&self, px: &mut RgbaZ, z: &impl Stepper, color: impl FnOnce() -> Rgba) {
        store(px, z, color, TEST && DEPTH, ZWRITE && DEPTH, ALPHA);
    }
}

/// The general writer: the settings checked at each pixel.
#[derive(Clone, Copy, Debug)]
pub(crate) struct General {
    test: bool,
    zwrite: bool,
    alpha: bool,
}

impl General {
    /// The writer of `ops` (its depth mode as this build applies it).
    pub(crate) const fn new(ops: PixelOps) -> Self {
        Self {
            test: ops.tests(),
            zwrite: ops.writes_z(),
            alpha: ops.write_alpha,
        }
    }
}

impl Writer for General {
    const SPECIALIZED: bool = false;

    #[inline(always)]
    fn put(&self, px: &mut RgbaZ, z: &impl Stepper, color: impl FnOnce() -> Rgba) {
        store(px, z, color, self.test, self.zwrite, self.alpha);
    }
}

/// The writer of the draws without `_ops` (the contract's pixel stage):
/// specialized with the `specialize-default` feature (or `specialize`),
/// the general loop without.
#[cfg(feature = "specialize-default")]
pub(crate) const DEFAULT_WRITER: Fixed<true, true, true> = Fixed;
/// The writer of the draws without `_ops` (the contract's pixel stage):
/// specialized with the `specialize-default` feature (or `specialize`),
/// the general loop without.
#[cfg(not(feature = "specialize-default"))]
pub(crate) const DEFAULT_WRITER: General = General::new(PixelOps::DEFAULT);

/// The pixel stage: the test, then the writes. Constant flags fold away in
/// the specialized loops.
#[inline(always)]
fn store(
    px: &mut RgbaZ,
    z: &impl Stepper,
    color: impl FnOnce() -> Rgba,
    test: bool,
    zwrite: bool,
    alpha: bool,
) {
    if test && !z.below(px.z) {
        return;
    }
    // Covered samples interpolate 16-bit vertex depths convexly: 0..=65535.
    let z = z.value() as u16;
    let c = color();
    if alpha && zwrite {
        *px = RgbaZ { color: c, z };
        return;
    }
    // Without alpha the stored A is kept: R, G and B replaced.
    px.color = if alpha {
        c
    } else {
        Rgba { a: px.color.a, ..c }
    };
    if zwrite {
        px.z = z;
    }
}

/// A pixel loop generic in its writer: [`dispatch`] picks the writer once
/// and runs the loop monomorphized for it.
pub(crate) trait Pass {
    /// What the loop returns.
    type Output;
    /// Runs the loop with writer `w`.
    fn run<W: Writer>(self, w: W) -> Self::Output;
}

/// Runs `pass` with the writer of `ops`: a specialized one where the build
/// has it (see [`PixelOps`]), the general one otherwise.
#[inline(always)]
pub(crate) fn dispatch<P: Pass>(ops: PixelOps, pass: P) -> P::Output {
    #[cfg(feature = "specialize")]
    if ops.specialized {
        match (ops.effective_depth(), ops.write_alpha) {
            #[cfg(feature = "depth")]
            (DepthMode::Test, true) => return pass.run(Fixed::<true, true, true>),
            #[cfg(feature = "depth")]
            (DepthMode::Test, false) => return pass.run(Fixed::<true, true, false>),
            #[cfg(feature = "depth")]
            (DepthMode::Write, true) => return pass.run(Fixed::<false, true, true>),
            #[cfg(feature = "depth")]
            (DepthMode::Write, false) => return pass.run(Fixed::<false, true, false>),
            (DepthMode::Off, true) => return pass.run(Fixed::<false, false, true>),
            _ => {}
        }
    }
    // The lean build's loops: the default operations' and the sole opaque
    // mesh's, as the lean paths take them.
    #[cfg(all(feature = "specialize-default", not(feature = "specialize")))]
    return dispatch_lean(ops, pass);
    #[cfg(not(all(feature = "specialize-default", not(feature = "specialize"))))]
    pass.run(General::new(ops))
}

/// Runs `pass` with the specialized writer of the contract's operations
/// ([`PixelOps::DEFAULT`]) or, with `specialize-default` (and `depth`), of
/// [`PixelOps::SOLE_OPAQUE`] when `ops` are those, the general one
/// otherwise: two or three copies of a loop instead of [`dispatch`]'s six,
/// for the paths where flash counts more than the other settings' speed.
#[inline(always)]
pub(crate) fn dispatch_lean<P: Pass>(ops: PixelOps, pass: P) -> P::Output {
    if ops == PixelOps::DEFAULT {
        return pass.run(DEFAULT_WRITER);
    }
    #[cfg(all(feature = "specialize-default", feature = "depth"))]
    if ops == PixelOps::SOLE_OPAQUE {
        return pass.run(Fixed::<false, true, false>);
    }
    pass.run(General::new(ops))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every depth mode with and without alpha, specialized.
    fn all_ops() -> impl Iterator<Item = PixelOps> {
        [DepthMode::Test, DepthMode::Write, DepthMode::Off]
            .into_iter()
            .flat_map(|depth| {
                [true, false].map(|write_alpha| PixelOps {
                    depth,
                    write_alpha,
                    specialized: true,
                })
            })
    }

    /// A depth that does not move: `value()` and the default test.
    #[derive(Clone, Copy, Debug)]
    struct Still(i32);

    impl Stepper for Still {
        fn value(&self) -> i32 {
            self.0
        }
        fn step_x(&mut self) {}
        fn step_y(&mut self) {}
        fn advance(&mut self, _: i32) {}
    }

    /// A pass of one pixel: the stored pixel after writing a fragment.
    struct One(RgbaZ, i32, Rgba);

    impl Pass for One {
        type Output = (RgbaZ, bool);
        fn run<W: Writer>(self, w: W) -> (RgbaZ, bool) {
            let (mut px, mut shaded) = (self.0, false);
            w.put(&mut px, &Still(self.1), || {
                shaded = true;
                self.2
            });
            (px, shaded)
        }
    }

    /// Every setting against its definition, on fragments nearer, as near
    /// as and farther than the stored Z, specialized and general alike.
    #[test]
    fn every_setting_writes_what_it_says() {
        let stored = RgbaZ {
            color: Rgba::new(1, 2, 3, 4),
            z: 500,
        };
        let c = Rgba::new(200, 201, 202, 203);
        for ops in all_ops() {
            for z in [0, 499, 500, 501, 65535] {
                let depth = ops.effective_depth();
                let passes = depth != DepthMode::Test || z < 500;
                let mut want = stored;
                if passes {
                    want.color = Rgba {
                        a: if ops.write_alpha { c.a } else { stored.color.a },
                        ..c
                    };
                    if depth != DepthMode::Off {
                        want.z = z as u16;
                    }
                }
                for specialized in [true, false] {
                    let ops = PixelOps { specialized, ..ops };
                    let got = dispatch(ops, One(stored, z, c));
                    assert_eq!(got, (want, passes), "{ops:?}, z = {z}");
                }
            }
        }
    }

    /// A shading method left out of the build draws nothing and says so.
    #[test]
    fn disabled_shading_is_an_error() {
        use crate::raster::{Exact, RasterError, Rasterizer, ScreenVertex, Shading};
        use crate::target::{Frame, Target};
        use fixed::types::I16F16;

        let v = |x: i32, y: i32| {
            let c = Rgba::new(9, 9, 9, 9);
            ScreenVertex::new(I16F16::from_num(x), I16F16::from_num(y), 7, c)
        };
        let tri = [v(0, 0), v(4, 0), v(0, 4)];
        for (shading, enabled) in [
            (Shading::Flat, cfg!(feature = "flat")),
            (Shading::Gouraud, cfg!(feature = "gouraud")),
        ] {
            let mut frame = Frame::<4, 4>::new(Rgba::BLACK);
            let got = Rasterizer::<Exact, 4>::new().draw(&mut frame, &tri, shading);
            let drawn = frame.pixel(0, 0).unwrap().color != Rgba::BLACK;
            if enabled {
                assert_eq!((got, drawn), (Ok(()), true), "{shading:?}");
            } else {
                assert_eq!((got, drawn), (Err(RasterError::ShadingDisabled), false));
            }
        }
        let mut text = heapless::String::<64>::new();
        core::fmt::write(&mut text, format_args!("{}", RasterError::ShadingDisabled)).unwrap();
        assert_eq!(text, "the shading method is not compiled into this build");
    }

    #[test]
    fn the_default_is_the_contracts_test() {
        assert_eq!(PixelOps::default(), PixelOps::DEFAULT);
        assert_eq!(DepthMode::default(), DepthMode::Test);
        let contract = PixelOps {
            depth: DepthMode::Test,
            write_alpha: true,
            specialized: true,
        };
        assert_eq!(PixelOps::DEFAULT, contract);
    }
}
