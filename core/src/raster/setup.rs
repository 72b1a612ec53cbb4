//! A triangle set up for traversal, and its attributes' steppers.

use super::edge::Edge;
use super::interp::{Interpolation, Plane, Word};
use super::traverse::{Rect, Split};
use super::weights::Weights;
use crate::num::{mul_i32_u16, Divisor};

/// The snapped, correctly wound triangle and the samples it may cover.
#[derive(Clone, Copy, Debug)]
pub struct Setup {
    /// Whether the caller's vertices 1 and 2 were swapped into winding
    /// order.
    pub(super) swapped: bool,
    /// The samples to visit: the bounding box clipped to the frame and to
    /// the target's rows.
    pub(super) rect: Rect,
    /// The bounding box clipped to the frame alone, as a full frame would
    /// visit it: the steppers' range checks and the planes' origin.
    pub(super) full: Rect,
    /// `rect.y0 - full.y0`: the rows of `full` above the target's rows.
    pub(super) skip: u16,
    /// The edges at `rect`'s first sample.
    pub(super) edges: [Edge; 3],
    /// Where the edges of the side with two meet.
    pub(super) split: Split,
    /// Unbiased edge functions at `full`'s first sample, opposite each
    /// vertex: the origin of the attribute planes.
    pub(super) e0: [i32; 3],
    /// Twice the area, `D` in `1..=2^30`, with its reciprocal, taken once
    /// per triangle for every plane's setup.
    pub(super) div: Divisor,
    /// The frame's width plus height less `full`'s columns and rows: the
    /// room the fast mode's weights have for their error.
    pub(super) room: u16,
}

/// The steppers of depth and `N` channels in word `Q`.
pub type Steppers<M, Q, const CB: u32, const N: usize> = (
    <M as Interpolation>::Step<Q, 16>,
    [<M as Interpolation>::Step<Q, CB>; N],
);

impl Setup {
    /// What the walk of the rows takes: the rectangle, the edges and
    /// their split.
    #[inline(always)]
    pub(super) fn walk(&self) -> (Rect, [Edge; 3], Split) {
        (self.rect, self.edges, self.split)
    }

    /// Values at the vertices in the caller's order, put in winding order.
    #[inline(always)]
    pub fn winding<T: Copy>(&self, a: [T; 3]) -> [T; 3] {
        Self::wind(self.swapped, a)
    }

    /// `a` in winding order for a setup whose [`swapped`](Self::swapped)
    /// is `swapped`: for closures, which then capture the flag and not
    /// the setup.
    #[inline(always)]
    pub fn wind<T: Copy>(swapped: bool, a: [T; 3]) -> [T; 3] {
        let [a0, a1, a2] = a;
        if swapped {
            [a0, a2, a1]
        } else {
            [a0, a1, a2]
        }
    }

    /// Twice the area, `1..=2^30`.
    pub fn d(&self) -> i64 {
        i64::from(self.div.get())
    }

    /// The plane of an attribute with values `a` at the vertices in the
    /// caller's order.
    #[inline(always)]
    pub fn plane(&self, a: [u16; 3]) -> Plane {
        let [a0, a1, a2] = self.winding(a);
        // |E| < 2^31 and steps below 2^24, times values below 2^16: each
        // product below 2^47, sums below 2^49 (module bounds of interp).
        let dot =
            |e: [i32; 3]| mul_i32_u16(e[0], a0) + mul_i32_u16(e[1], a1) + mul_i32_u16(e[2], a2);
        Plane {
            n0: dot(self.e0),
            nx: dot(self.edges.map(|f| f.step_x)),
            ny: dot(self.edges.map(|f| f.step_y)),
            div: self.div,
        }
    }

    /// The size of the full-frame rectangle, which the range checks of the
    /// steppers cover (so the choice of word, and with it every value, is
    /// the full frame's whatever the target's rows).
    pub fn cols_rows(&self) -> (i64, i64) {
        (
            i64::from(self.full.x1 - self.full.x0) + 1,
            i64::from(self.full.y1 - self.full.y0) + 1,
        )
    }

    /// The fast mode's weights, where they serve this triangle.
    #[inline(always)]
    pub fn weights(&self) -> Option<Weights> {
        let full = self.full;
        // Both sides at most 2^(15 - S) <= 2^11 (the guard band).
        let (cols, rows) = (full.x1 - full.x0 + 1, full.y1 - full.y0 + 1);
        // The edges' steps copied, not indexed: the setup stays in
        // registers and its moves are not calls of `memcpy`.
        let [a, b, c] = self.edges;
        let steps = [
            (a.step_x, a.step_y),
            (b.step_x, b.step_y),
            (c.step_x, c.step_y),
        ];
        Weights::new(self.e0, steps, self.div, (cols, rows), self.room)
    }

    /// The steppers of depth `z` and channels `colors` (values at the
    /// vertices in the caller's order) from their planes in 32-bit words,
    /// set up at the target's first row; `None` where one needs a 64-bit
    /// word.
    #[inline(always)]
    pub fn narrow_planes<M: Interpolation, const CB: u32, const N: usize>(
        &self,
        z: [u16; 3],
        colors: &[[u16; 3]; N],
    ) -> Option<Steppers<M, i32, CB, N>> {
        let (cols, rows) = self.cols_rows();
        let z = self.plane(z);
        let planes = self.planes(&z, colors);
        let narrow = M::fits::<i32, 16>(&z, cols, rows)
            && planes.iter().all(|c| M::fits::<i32, CB>(c, cols, rows));
        narrow.then(|| self.steppers::<M, i32, CB, N>(&z, &planes))
    }

    /// The steppers of depth `z` and channels `colors` in 64-bit words,
    /// which hold every plane.
    #[inline(always)]
    pub fn wide<M: Interpolation, const CB: u32, const N: usize>(
        &self,
        z: [u16; 3],
        colors: &[[u16; 3]; N],
    ) -> Steppers<M, i64, CB, N> {
        let z = self.plane(z);
        let planes = self.planes(&z, colors);
        self.steppers::<M, i64, CB, N>(&z, &planes)
    }

    /// The planes of `colors`, written in place over copies of `z`'s (an
    /// array `map` or `from_fn` is an out-of-line call a plane, and each
    /// returned plane a 40-byte copy).
    #[inline(always)]
    fn planes<const N: usize>(&self, z: &Plane, colors: &[[u16; 3]; N]) -> [Plane; N] {
        let mut planes = [*z; N];
        for (plane, &c) in planes.iter_mut().zip(colors) {
            *plane = self.plane(c);
        }
        planes
    }

    #[inline(always)]
    fn steppers<M: Interpolation, Q: Word, const CB: u32, const N: usize>(
        &self,
        z: &Plane,
        planes: &[Plane; N],
    ) -> Steppers<M, Q, CB, N> {
        let skip = i64::from(self.skip);
        let depth = M::stepper_down::<Q, 16>(z, skip);
        if N == 0 {
            // No channel (flat shading, Phong's depth): the empty array as
            // before the loop below, which left empty cost the exact flat
            // draw's code 18 K instructions a frame on the M0 and 38 K on
            // the M4F (measured, a matter of its registers).
            return (depth, core::array::from_fn(|_| M::placeholder::<Q, CB>()));
        }
        // Written in place over placeholders: `from_fn` is an out-of-line
        // call a stepper.
        let mut steps = [M::placeholder::<Q, CB>(); N];
        for (step, plane) in steps.iter_mut().zip(planes) {
            *step = M::stepper_down::<Q, CB>(plane, skip);
        }
        (depth, steps)
    }
}
