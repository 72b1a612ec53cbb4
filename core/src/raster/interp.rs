//! Attribute interpolation: the plane equation of each attribute and the two
//! ways of stepping it, exact and fast.
//!
//! An attribute with values `a0, a1, a2` at the vertices has, at sample `p`,
//! the value `v(p) = N(p) / D` with `N(p) = E12(p) a0 + E20(p) a1 + E01(p) a2`
//! (the edge functions opposite each vertex) and `D` twice the triangle's
//! area. `N` is affine in `p`, so it changes by a constant per pixel step.
//!
//! Bounds used below (see [`super::snap::GUARD`]): `0 < D <= 2^30`, `|E| < 2^31`
//! at every sample the traversal visits, attribute values below `2^16`. So
//! `|N| < 3 * 2^47 < 2^49`, and its steps `|dN| < 3 * 2^(15 + 8) * 2^16 < 2^41`.
//!
//! Setup divides these by `D` without a divider: the triangle's
//! [`Divisor`] holds `D`'s reciprocal, taken once per triangle, and each
//! quotient and remainder is exact (the floor quotient and the remainder
//! of `div_euclid` and `rem_euclid`, for any `i64`) from at most four
//! `u32 x u32 -> u64` products, two when the quotient is below `2^32`.

use super::setup::{Setup, Steppers};
use super::weights::Weights;
use crate::num::{mul_i32, mul_i64, mul_i64_u32, mul_u32, Divisor, ARMV6M};

mod private {
    pub trait Sealed {}
}

/// The plane equation of one attribute over the traversal rectangle.
#[derive(Clone, Copy, Debug)]
pub struct Plane {
    /// `N` at the first sample of the traversal.
    pub n0: i64,
    /// Change of `N` one pixel right.
    pub nx: i64,
    /// Change of `N` one pixel down.
    pub ny: i64,
    /// The denominator, twice the area: `0 < d <= 2^30`, with its
    /// reciprocal (one per triangle, shared by its planes).
    pub div: Divisor,
}

impl Plane {
    /// `N` at `(i, j)` pixels from the first sample.
    ///
    /// `i, j <= 2^11`, so each product is below `2^52`.
    pub fn at(&self, i: i64, j: i64) -> i64 {
        self.n0 + mul_i64(i, self.nx) as i64 + mul_i64(j, self.ny) as i64
    }

    /// The denominator `d`.
    #[inline(always)]
    pub fn d(&self) -> i64 {
        i64::from(self.div.get())
    }
}

/// The integer word an attribute is stepped in: `i32` when the attribute's
/// extrapolated values over the whole traversal rectangle fit, `i64` otherwise
/// (steep gradients across slivers).
pub trait Word:
    Copy + core::ops::AddAssign + core::ops::SubAssign + PartialOrd + core::fmt::Debug
{
    /// Largest magnitude an accumulator may reach anywhere in the rectangle.
    const LIMIT: i64;
    /// `c` in the fast mode's fraction `F = c - bits`.
    const FRAC_BASE: u32;
    fn from_i64(v: i64) -> Self;
    fn one() -> Self;
    /// `self >> s`, narrowed to i32; only called where the result is an
    /// attribute value in `0..2^16`.
    fn shr_to_i32(self, s: u32) -> i32;
    /// `self * k`; only called where the product is the difference of two
    /// accumulators inside the word's limit.
    fn times(self, k: i32) -> Self;
}

impl Word for i32 {
    /// Half of i32's range: every value plus a step stays representable.
    const LIMIT: i64 = 1 << 30;
    /// Fast mode in i32: 12 fraction bits for 16-bit Z, 20 for 8-bit colors,
    /// leaving 2 bits above the attribute's range for extrapolation.
    const FRAC_BASE: u32 = 28;
    fn from_i64(v: i64) -> Self {
        // Callers check |v| <= LIMIT first.
        v as i32
    }
    fn one() -> Self {
        1
    }
    fn shr_to_i32(self, s: u32) -> i32 {
        self >> s
    }
    fn times(self, k: i32) -> Self {
        // Both accumulators lie within 2^30 - 2^21: the product is below 2^31.
        self * k
    }
}

impl Word for i64 {
    /// No limit: every plane value fits, as the module bounds show.
    const LIMIT: i64 = i64::MAX;
    /// Fast mode in i64: 13 fraction bits for Z, 21 for colors; then
    /// `|N| * 2^F < 2^49 * 2^13 = 2^62` in setup.
    const FRAC_BASE: u32 = 29;
    fn from_i64(v: i64) -> Self {
        v
    }
    fn one() -> Self {
        1
    }
    fn shr_to_i32(self, s: u32) -> i32 {
        (self >> s) as i32
    }
    fn times(self, k: i32) -> Self {
        // The product is the difference of two accumulators below 2^62.
        self * i64::from(k)
    }
}

/// One attribute being stepped across the traversal rectangle.
pub trait Stepper: Copy + core::fmt::Debug {
    /// The attribute at the current sample, meaningful at covered samples
    /// (where it lies between the vertex values).
    fn value(&self) -> i32;
    /// One sample right.
    fn step_x(&mut self);
    /// One sample down.
    fn step_y(&mut self);
    /// `k` samples right (left if negative).
    fn advance(&mut self, k: i32);
    /// Whether [`Stepper::move_by`] moves in one go (steps that add
    /// exactly); otherwise the traversal steps down row by row (an
    /// exact stepper's carries), as `move_by` would.
    const MOVES_AT_ONCE: bool = false;
    /// `rows` samples down, then `k` right: `rows` steps down and an
    /// advance.
    #[inline(always)]
    fn move_by(&mut self, k: i32, rows: u16) {
        for _ in 0..rows {
            self.step_y();
        }
        self.advance(k);
    }
    /// Whether [`value`](Self::value), a depth in `0..=65535` at a
    /// covered sample, is below `stored`: the depth test.
    #[inline(always)]
    fn below(&self, stored: u16) -> bool {
        self.value() < i32::from(stored)
    }
    /// Whether the span loop over these steppers is left to the compiler
    /// to unroll (see [`Attributes::UNROLL`]).
    const UNROLL: bool = true;
}

/// The attributes of one triangle stepped together: depth and `N` colors.
pub trait Attributes: Copy {
    /// Whether the span loop over these attributes is left to the compiler
    /// to unroll. Not for the fast steppers': LLVM unrolls the loop four
    /// times on the Cortex-M cores, and four accumulators, their steps and
    /// the row pointer then no longer fit the registers (the M0's eight
    /// low ones; on the M4F the unrolled copies' multiples of the steps
    /// spill); the loop kept single holds the accumulators in registers
    /// (the three-channel Gouraud loop: on the M0 26 instructions a
    /// written pixel against 35 unrolled, on the M4F 23.1 a covered pixel
    /// against 35.3).
    /// The exact steppers' loop spills either way and runs faster
    /// unrolled.
    const UNROLL: bool = true;
    /// Whether the span loop steps a copy of the cursor (kept in registers
    /// where it fits; the cursor stays at the span's first sample) or the
    /// cursor itself, which then ends one past the span's last sample. The
    /// latter for a state too large for the registers, whose copy would
    /// only be a second one on the stack and a copy a span; the move to
    /// the next span is then longer by the span's width (one product a
    /// 64-bit numerator; an exact depth stepper steps back one sample at a
    /// time, a few additions a sample beside the shader's work).
    const STEPS_COPY: bool = true;
    /// One sample right.
    fn step_x(&mut self);
    /// One sample down.
    fn step_y(&mut self);
    /// `k` samples right (left if negative).
    fn advance(&mut self, k: i32);
    /// Whether [`Attributes::move_by`] moves in one go: all the steppers'
    /// [`Stepper::MOVES_AT_ONCE`].
    const MOVES_AT_ONCE: bool = false;
    /// Whether the cursor may stay at the rectangle's first sample, each
    /// span moving a copy of it (steppers that move in one go and step a
    /// copy; where the build anchors, see the traversal): not for a depth
    /// alone on x86-64, whose flat spans cost 43 K instructions more a
    /// reference frame that way (on the M3 and M4F 3.4 K fewer).
    const ANCHORS: bool = false;
    /// `rows` samples down, then `k` right (the cursor's move to the next
    /// span's first sample).
    #[inline(always)]
    fn move_by(&mut self, k: i32, rows: u16) {
        for _ in 0..rows {
            self.step_y();
        }
        self.advance(k);
    }
}

impl<Z: Stepper, C: Stepper, const N: usize> Attributes for (Z, [C; N]) {
    const UNROLL: bool = Z::UNROLL && C::UNROLL;
    const MOVES_AT_ONCE: bool = Z::MOVES_AT_ONCE && C::MOVES_AT_ONCE;
    const ANCHORS: bool =
        Self::MOVES_AT_ONCE && Self::STEPS_COPY && (N > 0 || cfg!(target_arch = "arm"));
    #[inline(always)]
    fn step_x(&mut self) {
        self.0.step_x();
        self.1.iter_mut().for_each(Stepper::step_x);
    }
    #[inline(always)]
    fn step_y(&mut self) {
        self.0.step_y();
        self.1.iter_mut().for_each(Stepper::step_y);
    }
    #[inline(always)]
    fn advance(&mut self, k: i32) {
        self.0.advance(k);
        self.1.iter_mut().for_each(|c| c.advance(k));
    }
    #[inline(always)]
    fn move_by(&mut self, k: i32, rows: u16) {
        self.0.move_by(k, rows);
        self.1.iter_mut().for_each(|c| c.move_by(k, rows));
    }
}

/// How attributes are interpolated: [`Exact`] or [`Fast`], chosen at compile
/// time as a type parameter of [`Rasterizer`](super::Rasterizer).
pub trait Interpolation: private::Sealed + Copy + core::fmt::Debug + Default {
    /// Stepper state for one attribute of `BITS`-bit values, in word `Q`.
    #[doc(hidden)]
    type Step<Q: Word, const BITS: u32>: Stepper;
    /// Whether `plane` (of `BITS`-bit values) can be stepped in `Q` over the
    /// `cols x rows` rectangle of samples without leaving `Q`'s range.
    #[doc(hidden)]
    fn fits<Q: Word, const BITS: u32>(plane: &Plane, cols: i64, rows: i64) -> bool;
    /// The stepper for `plane`; `fits::<Q, BITS>` must have said yes (always
    /// so for `i64`).
    #[doc(hidden)]
    fn stepper<Q: Word, const BITS: u32>(plane: &Plane) -> Self::Step<Q, BITS>;
    /// The stepper for `plane` moved `rows` samples down from its origin,
    /// in exactly the state `rows` calls of [`Stepper::step_y`] reach.
    /// `rows` lies in `0..` the rows `fits` was asked about.
    #[doc(hidden)]
    fn stepper_down<Q: Word, const BITS: u32>(plane: &Plane, rows: i64) -> Self::Step<Q, BITS>;
    /// A stepper at zero with zero steps: a placeholder an array of
    /// steppers is made of before each is written in place (`from_fn` is
    /// an out-of-line call a stepper).
    #[doc(hidden)]
    fn placeholder<Q: Word, const BITS: u32>() -> Self::Step<Q, BITS>;
    /// The steppers in 32-bit words of a triangle's depth `z` and channels
    /// `colors` (values at the vertices in the caller's order, below
    /// `2^CB`), set up at the target's first row; `None` where one needs a
    /// 64-bit word.
    #[doc(hidden)]
    #[inline(always)]
    fn narrow<const CB: u32, const N: usize>(
        setup: &Setup,
        z: [u16; 3],
        colors: &[[u16; 3]; N],
    ) -> Option<Steppers<Self, i32, CB, N>> {
        setup.narrow_planes::<Self, CB, N>(z, colors)
    }
}

/// The largest `|N|` over the corners of the `cols x rows` rectangle, widened
/// by the one step taken past a span's last sample. An affine function takes
/// its extremes over a rectangle at the corners.
#[inline(always)]
fn corner_max(plane: &Plane, cols: u32, rows: u32) -> i64 {
    // The corners are n0, n0 + a, n0 + b and n0 + a + b: two products.
    // Each below 2^52 (`Plane::at`: steps below 2^41, at most 2^11 columns
    // or rows in the guard band), the sums below 2^53.
    let (a, b) = (mul_i64_u32(plane.nx, cols), mul_i64_u32(plane.ny, rows));
    let n0 = plane.n0;
    [n0, n0 + a, n0 + b, n0 + a + b]
        .iter()
        .map(|n| n.abs())
        .max()
        .unwrap_or(0)
}

/// Whether `|N| * 2^shift <= limit * d` at every corner and `|dN| * 2^shift
/// <= (LIMIT - 1) * d` for both steps: the range checks of both modes, by
/// multiplication rather than division (setup on a Cortex-M0 has no divider).
///
/// `limit * d <= 2^30 * 2^30`; `|N| * 2^shift < 2^61` for the shifts used.
#[inline(always)]
fn within<Q: Word>(plane: &Plane, cols: i64, rows: i64, shift: u32, limit: i64) -> bool {
    if Q::LIMIT == i64::MAX {
        return true;
    }
    let steps = plane.nx.abs().max(plane.ny.abs());
    // d in 1..=2^30, both limits in 0..2^30 (Q is i32 here), the rectangle's
    // sides at most 2^16: every conversion is exact. (A value out of range
    // would answer "not within", the 64-bit word, which holds everything.)
    let d = plane.div.get();
    let convert = (
        u32::try_from(Q::LIMIT - 1),
        u32::try_from(limit),
        u32::try_from(cols),
        u32::try_from(rows),
    );
    let (Ok(step_limit), Ok(limit), Ok(cols), Ok(rows)) = convert else {
        return false;
    };
    // Both products below 2^60: u32 x u32, exact in an i64.
    let (steps_limit, limit) = (mul_u32(step_limit, d) as i64, mul_u32(limit, d) as i64);
    if (steps << shift) > steps_limit {
        return false;
    }
    // Every corner lies within |n0| + max(|nx|, |ny|) (cols + rows) (below
    // 2^49 + 2^42 2^17): where that bound is within the limit (most
    // triangles, whose box's corners lie a few steps from them), so is
    // every corner, for one product instead of the corners' two and their
    // sums; `x 2^shift <= limit` is `x <= floor(limit / 2^shift)` for an
    // integer x. Otherwise the corners decide, so the answer is theirs.
    let bound = plane.n0.abs() + mul_i64_u32(steps, cols + rows);
    bound <= limit >> shift || (corner_max(plane, cols, rows) << shift) <= limit
}

/// Exact interpolation: every covered sample gets `floor(v + 1/2)`, the
/// correctly rounded value of the rational interpolant, with no error beyond
/// that rounding.
///
/// Bresenham's remainder stepping: the state is `q = floor((N + D/2) / D)`
/// and `r = (N + D/2) mod D`; a step adds the quotient and remainder of
/// `dN / D` and carries one when the remainder reaches `D`. The remainder is
/// kept less `D`, in `-D..0`, so the carry test is a sign test. Additions
/// and a compare per step, no division per pixel.
#[derive(Clone, Copy, Debug, Default)]
pub struct Exact;

/// Fast interpolation: `v * 2^F` in fixed point, stepped by rounded fixed-point
/// increments, rounded to the nearest integer at each sample.
///
/// One addition per step. Error bound: the start value and each increment are
/// rounded to `2^-(F+1)`, and a sample is at most `W - 1 + H - 1` steps from
/// the start, so the value before the final rounding is within
/// `(W + H - 1) * 2^-(F+1)` of the exact interpolant: below `1/2` for Z with
/// `F = 12` on a 2048 x 2048 target (the largest the guard band admits at 4
/// subpixel bits), below `1/500` for colors. The result therefore differs from
/// the correctly rounded value by at most 1.
///
/// That is the setup from the planes' exact quotients. A triangle with
/// colour channels is set up from its barycentric weights instead where
/// their own error, computed or proven per triangle, stays within the same
/// bound on its frame (`raster::weights`): the bound, and so the promise
/// of 1, hold for every triangle whichever setup it takes.
#[derive(Clone, Copy, Debug, Default)]
pub struct Fast;

impl private::Sealed for Exact {}
impl private::Sealed for Fast {}

/// Stepper of [`Exact`].
#[doc(hidden)]
#[derive(Clone, Copy, Debug)]
pub struct ExactStep<Q> {
    q: Q,
    /// The remainder less `d`, in `-d..0`: the carry test is a sign test.
    s: i32,
    qx: Q,
    rx: i32,
    qy: Q,
    ry: i32,
    d: i32,
}

impl<Q: Word> ExactStep<Q> {
    #[inline(always)]
    fn carry(&mut self) {
        // s < 0 and the added remainder < d, with d <= 2^30: s < d, no overflow.
        if self.s >= 0 {
            self.s -= self.d;
            self.q += Q::one();
        }
    }
}

impl<Q: Word> Stepper for ExactStep<Q> {
    #[inline(always)]
    fn value(&self) -> i32 {
        self.q.shr_to_i32(0)
    }
    #[inline(always)]
    fn step_x(&mut self) {
        self.q += self.qx;
        self.s += self.rx;
        self.carry();
    }
    #[inline(always)]
    fn step_y(&mut self) {
        self.q += self.qy;
        self.s += self.ry;
        self.carry();
    }
    /// Exact steps one at a time: a remainder of `k` steps would need a
    /// division. Cursors move by an edge's slope per row, a few samples.
    fn advance(&mut self, k: i32) {
        for _ in 0..k {
            self.step_x();
        }
        for _ in k..0 {
            self.q -= self.qx;
            self.s -= self.rx;
            // -d <= s < 0 before, 0 <= rx < d: s > -2d, no overflow.
            if self.s < -self.d {
                self.s += self.d;
                self.q -= Q::one();
            }
        }
    }
}

impl Interpolation for Exact {
    type Step<Q: Word, const BITS: u32> = ExactStep<Q>;

    #[inline(always)]
    fn placeholder<Q: Word, const BITS: u32>() -> ExactStep<Q> {
        let zero = Q::from_i64(0);
        ExactStep {
            q: zero,
            s: 0,
            qx: zero,
            rx: 0,
            qy: zero,
            ry: 0,
            d: 1,
        }
    }

    fn fits<Q: Word, const BITS: u32>(plane: &Plane, cols: i64, rows: i64) -> bool {
        // |round(N / d)| <= |N| / d + 1/2 and |floor(dN / d)| <= |dN| / d + 1.
        within::<Q>(plane, cols, rows, 0, Q::LIMIT - 1)
    }

    fn stepper<Q: Word, const BITS: u32>(plane: &Plane) -> ExactStep<Q> {
        let div = plane.div;
        // d <= 2^30, so d / 2 + |N| < 2^50 and the remainders, in 0..d,
        // fit an i32; quotients are bounded by `fits`.
        let d = div.get() as i32;
        let (q, r) = div.div_floor(plane.n0 + i64::from(d / 2));
        let (qx, rx) = div.div_floor(plane.nx);
        let (qy, ry) = div.div_floor(plane.ny);
        ExactStep {
            q: Q::from_i64(q),
            s: r as i32 - d,
            qx: Q::from_i64(qx),
            rx: rx as i32,
            qy: Q::from_i64(qy),
            ry: ry as i32,
            d,
        }
    }

    /// The state is `floor((N + D/2) / D)` and the remainder, a function of
    /// the sample alone (each step keeps the remainder in `0..D`), so the
    /// stepper set up directly at `N + rows * dN` is the one `rows` steps
    /// reach. `rows * dN` is the difference of two numerators inside the
    /// rectangle, below `2^50`.
    fn stepper_down<Q: Word, const BITS: u32>(plane: &Plane, rows: i64) -> ExactStep<Q> {
        Self::stepper::<Q, BITS>(&Plane {
            n0: plane.n0 + rows * plane.ny,
            ..*plane
        })
    }
}

/// Stepper of [`Fast`].
#[doc(hidden)]
#[derive(Clone, Copy, Debug)]
pub struct FastStep<Q, const BITS: u32> {
    acc: Q,
    dx: Q,
    dy: Q,
}

impl<Q: Word, const BITS: u32> FastStep<Q, BITS> {
    /// The fraction bits `F`, a constant of the monomorphized stepper.
    const FRAC: u32 = Q::FRAC_BASE - BITS;
}

impl<Q: Word, const BITS: u32> Stepper for FastStep<Q, BITS> {
    #[inline(always)]
    fn value(&self) -> i32 {
        self.acc.shr_to_i32(Self::FRAC)
    }
    #[inline(always)]
    fn step_x(&mut self) {
        self.acc += self.dx;
    }
    #[inline(always)]
    fn step_y(&mut self) {
        self.acc += self.dy;
    }
    /// Integer additions are exact, so `acc` after any path is
    /// `acc0 + i dx + j dy` for the net displacement `(i, j)`: the error
    /// bound depends on the displacement only, and a multiply is as good as
    /// `k` additions.
    #[inline(always)]
    fn advance(&mut self, k: i32) {
        self.acc += self.dx.times(k);
    }
    const MOVES_AT_ONCE: bool = true;
    /// Two products: `rows dy` and `k dx` are each the difference of two
    /// accumulators of the rectangle (the cursor's sample and one below
    /// it, one beside it), and so is their sum, which lies within the
    /// word's limits as the accumulators do.
    #[inline(always)]
    fn move_by(&mut self, k: i32, rows: u16) {
        let mut d = self.dy.times(i32::from(rows));
        d += self.dx.times(k);
        self.acc += d;
    }
    /// `floor(acc / 2^F) < s` is `acc < s 2^F` for an integer `s`: the
    /// stored depth is shifted instead of the accumulator, which leaves
    /// the loop one register free until the test has passed. `s 2^F` is
    /// below `2^(16 + 13)`, inside both words' limits.
    #[inline(always)]
    fn below(&self, stored: u16) -> bool {
        self.acc < Q::from_i64(i64::from(stored) << Self::FRAC)
    }
    const UNROLL: bool = false;
}

impl<const BITS: u32> FastStep<i32, BITS> {
    /// The stepper of the attribute with values `a` (winding order, below
    /// `2^BITS`) from the triangle's weights, set up `skip` rows down;
    /// `None` where the weights' range check fails for it.
    #[inline(always)]
    fn weighted(weights: &Weights, a: [u16; 3], skip: i32) -> Option<Self> {
        let (start, dx, dy) = weights.attribute(a, Self::FRAC)?;
        let half = 1 << (Self::FRAC - 1);
        // `skip * dy` is the difference of two accumulators of the
        // rectangle, both within 2^30 - 2^21 (weights' "Range"): no
        // overflow.
        Some(Self {
            acc: start + half + skip * dy,
            dx,
            dy,
        })
    }
}

/// The fixed-point value `v * 2^F`, rounded, for `F = Q::FRAC_BASE - BITS`.
fn fast_fixed<Q: Word, const BITS: u32>(plane: &Plane, n: i64) -> i64 {
    // |N| < 2^49 with F <= 13 for 16-bit attributes, |N| < 2^41 with
    // F <= 21 for 8-bit ones: the shifted numerator stays below 2^62.
    plane.div.div_round(n << FastStep::<Q, BITS>::FRAC)
}

impl Interpolation for Fast {
    type Step<Q: Word, const BITS: u32> = FastStep<Q, BITS>;

    #[inline(always)]
    fn placeholder<Q: Word, const BITS: u32>() -> FastStep<Q, BITS> {
        let zero = Q::from_i64(0);
        FastStep {
            acc: zero,
            dx: zero,
            dy: zero,
        }
    }

    /// From the triangle's weights where they serve it (one reciprocal,
    /// two products an attribute and step), from the planes' exact
    /// quotients otherwise, and for depth alone (flat shading, Phong's
    /// depth): one plane's three quotients cost less than the weights.
    #[inline(always)]
    fn narrow<const CB: u32, const N: usize>(
        setup: &Setup,
        z: [u16; 3],
        colors: &[[u16; 3]; N],
    ) -> Option<Steppers<Self, i32, CB, N>> {
        let weights = if N == 0 { None } else { setup.weights() };
        let Some(w) = weights else {
            return setup.narrow_planes::<Self, CB, N>(z, colors);
        };
        let skip = i32::from(setup.skip);
        // The loop reads a copy of the flag: a setup whose address reaches
        // an out-of-line call lives in memory, and each move of it is a
        // `memcpy` on the Cortex-M cores.
        let swapped = setup.swapped;
        let depth = FastStep::weighted(&w, setup.winding(z), skip);
        let mut all = true;
        // Written in place over placeholders (`from_fn` is an out-of-line
        // call a channel); a channel out of range leaves its placeholder
        // and takes the whole triangle to the planes, so a placeholder is
        // never used. On the Cortex-M0 the placeholders are copies of the
        // depth stepper's words, which it holds in registers (zeros there
        // are a call of `__aeabi_memclr4` a triangle); elsewhere zeros
        // cost less.
        let placeholder = match depth {
            Some(d) if ARMV6M => FastStep {
                acc: d.acc,
                dx: d.dx,
                dy: d.dy,
            },
            _ => Self::placeholder::<i32, CB>(),
        };
        let mut channels = [placeholder; N];
        for (channel, &values) in channels.iter_mut().zip(colors) {
            match FastStep::weighted(&w, Setup::wind(swapped, values), skip) {
                Some(stepper) => *channel = stepper,
                None => all = false,
            }
        }
        match depth {
            Some(depth) if all => Some((depth, channels)),
            _ => setup.narrow_planes::<Self, CB, N>(z, colors),
        }
    }

    fn fits<Q: Word, const BITS: u32>(plane: &Plane, cols: i64, rows: i64) -> bool {
        // A corner's accumulator is its rounded fixed value plus the half
        // (at most 2^20 + 1); every accumulator the traversal forms is within
        // the steps' accumulated rounding (under 2^12) of that. The margin of
        // 2^22 below LIMIT covers both, and a value plus a step stays inside
        // the word.
        within::<Q>(
            plane,
            cols,
            rows,
            FastStep::<Q, BITS>::FRAC,
            Q::LIMIT - (1 << 22),
        )
    }

    fn stepper<Q: Word, const BITS: u32>(plane: &Plane) -> FastStep<Q, BITS> {
        // The half added once here turns the final shift into rounding.
        let half = 1i64 << (FastStep::<Q, BITS>::FRAC - 1);
        FastStep {
            acc: Q::from_i64(fast_fixed::<Q, BITS>(plane, plane.n0) + half),
            dx: Q::from_i64(fast_fixed::<Q, BITS>(plane, plane.nx)),
            dy: Q::from_i64(fast_fixed::<Q, BITS>(plane, plane.ny)),
        }
    }

    /// Set up at the plane's origin and moved by `rows` whole steps: the
    /// accumulator `rows` additions of the rounded step reach, not the
    /// rounding of the value there (which may differ in the last bit).
    fn stepper_down<Q: Word, const BITS: u32>(plane: &Plane, rows: i64) -> FastStep<Q, BITS> {
        let half = 1i64 << (FastStep::<Q, BITS>::FRAC - 1);
        let dy = fast_fixed::<Q, BITS>(plane, plane.ny);
        // `rows * dy` is the difference of two accumulators the traversal
        // of the rectangle forms, each within Q's LIMIT (`fits`), so the
        // product is below 2^63 and the sum inside Q. Both factors fit an
        // `i32` for a 32-bit stepper: a 32 x 32 product (an `i64` one is a
        // call of `__aeabi_lmul` on the M0).
        let down = match (i32::try_from(rows), i32::try_from(dy)) {
            (Ok(r), Ok(d)) => mul_i32(r, d),
            _ => rows * dy,
        };
        FastStep {
            acc: Q::from_i64(fast_fixed::<Q, BITS>(plane, plane.n0) + half + down),
            dx: Q::from_i64(fast_fixed::<Q, BITS>(plane, plane.nx)),
            dy: Q::from_i64(dy),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Planes of assorted signs and sizes, from a small integer generator.
    fn planes() -> impl Iterator<Item = Plane> {
        let mut rng = crate::test_rng::Rng(0x2545_f491_4f6c_dd1d);
        core::iter::repeat_with(move || rng.next())
            .take(200)
            .map(|r| {
                let d = (r % (1 << 20)) as u32 + 1;
                let ny = ((r >> 20) % (1 << 16)) as i64 - (1 << 15);
                let n0 = ((r >> 36) % (1 << 24)) as i64 * 3;
                Plane {
                    n0,
                    nx: ny / 3,
                    ny: ny * 5,
                    div: Divisor::new(d).unwrap(),
                }
            })
    }

    /// The range check is its definition, evaluated in `i128`: both steps
    /// and every corner of the rectangle, for planes whose corners lie near
    /// the limit and far inside it (the bound taken first must never
    /// answer otherwise than the corners).
    #[test]
    fn the_range_check_is_the_corners() {
        let mut rng = crate::test_rng::Rng(0x9e37_79b9_7f4a_7c15);
        let (mut inside, mut by_corners, mut outside) = (0, 0, 0);
        for t in 0..200_000u32 {
            let r = rng.next();
            let d = (r % (1 << 30)) as u32 + 1;
            let (cols, rows) = ((r >> 30) as u32 % 2048 + 1, (r >> 41) as u32 % 2048 + 1);
            let signed = |v: u64, bits: u32| (v % (1 << bits)) as i64 - (1 << (bits - 1));
            let r2 = rng.next();
            // Numerators (times d) of values from 2^11 to 2^30, of both
            // signs, and steps of up to 2^19 a pixel; those beyond the
            // planes' domain are skipped below.
            let scale = 16 + t % 16;
            let n0 = signed(r2, 2) * (i64::from(d) << (scale - 1)) / (1 << (t % 5));
            let nx = (signed(r2 >> 8, 20) * i64::from(d)) >> (t % 23);
            let ny = (signed(r2 >> 32, 20) * i64::from(d)) >> (t % 19);
            let plane = Plane {
                n0: n0 + signed(r2 >> 52, 12),
                nx,
                ny,
                div: Divisor::new(d).unwrap(),
            };
            let (shift, limit) = (12, (1i64 << 30) - (1 << 22));
            let corners = [(0, 0), (cols, 0), (0, rows), (cols, rows)];
            let at = |(i, j): (u32, u32)| {
                i128::from(plane.n0)
                    + i128::from(i) * i128::from(plane.nx)
                    + i128::from(j) * i128::from(plane.ny)
            };
            // The planes' domain: every sample of the guard band has |E| <
            // 2^31 for each edge, so |N| < 3 2^31 2^16 < 2^49 there.
            if corners.into_iter().any(|c| at(c).abs() >= 1 << 48) {
                continue;
            }
            let exact = |c| at(c).abs() << shift <= i128::from(limit) * i128::from(d);
            let step =
                |n: i64| i128::from(n.abs()) << shift <= i128::from(i32::LIMIT - 1) * i128::from(d);
            let want = step(plane.nx) && step(plane.ny) && corners.into_iter().all(exact);
            let got = within::<i32>(&plane, i64::from(cols), i64::from(rows), shift, limit);
            assert_eq!(got, want, "{plane:?} {cols} x {rows}");
            // Whether the bound alone answered, or the corners had to.
            let bound = i128::from(plane.n0.abs())
                + i128::from(plane.nx.abs().max(plane.ny.abs())) * i128::from(cols + rows);
            let by_bound = want && bound << shift <= i128::from(limit) * i128::from(d);
            match (want, by_bound) {
                (true, true) => inside += 1,
                (true, false) => by_corners += 1,
                _ => outside += 1,
            }
        }
        assert!(
            inside > 5_000 && by_corners > 5_000 && outside > 5_000,
            "{inside} {by_corners} {outside}"
        );
    }

    /// A stepper set up `k` rows down is the one `k` row steps reach: the
    /// claim that lets a band start the traversal at its own first row.
    #[test]
    fn stepping_down_equals_setting_up_down() {
        for plane in planes() {
            let mut exact = Exact::stepper::<i64, 16>(&plane);
            let mut fast = Fast::stepper::<i64, 16>(&plane);
            for k in 0..64 {
                let e = Exact::stepper_down::<i64, 16>(&plane, k);
                assert_eq!((e.q, e.s), (exact.q, exact.s), "exact, {plane:?}, row {k}");
                let f = Fast::stepper_down::<i64, 16>(&plane, k);
                assert_eq!(f.acc, fast.acc, "fast, {plane:?}, row {k}");
                exact.step_y();
                fast.step_y();
            }
        }
    }

    /// The fast stepper's depth test on its accumulator is the test on its
    /// value, in both words: at and around every boundary `s 2^F` and the
    /// rounding of the value, for stored depths from 0 to 65535.
    #[test]
    fn the_fast_depth_test_is_the_test_of_the_value() {
        fn check<Q: Word>(acc: i64, stored: u16) {
            let f = FastStep::<Q, 16> {
                acc: Q::from_i64(acc),
                dx: Q::from_i64(0),
                dy: Q::from_i64(0),
            };
            let plain = f.value() < i32::from(stored);
            assert_eq!(f.below(stored), plain, "acc {acc}, stored {stored}");
        }
        for stored in [0u16, 1, 2, 255, 256, 4095, 32768, 65534, 65535] {
            for value in [0i64, 1, 2, 254, 255, 256, 4096, 32767, 32768, 65534, 65535] {
                for frac in [0i64, 1, (1 << 12) - 1, (1 << 13) - 1] {
                    check::<i32>((value << 12) + frac.min((1 << 12) - 1), stored);
                    check::<i64>((value << 13) + frac, stored);
                }
            }
        }
    }
}
