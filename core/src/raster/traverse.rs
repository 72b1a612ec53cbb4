//! The pixel loop: spans found by walking the edges, attributes stepped
//! across each span.
//!
//! Per row, each edge keeps the column where its half-plane begins (an edge
//! whose function grows to the right) or ends (one whose function falls); the
//! row's span runs from the largest beginning to the smallest end. Moving to
//! the next row adds the edge's vertical step and walks the column by the
//! edge's slope, a few additions. The pixels of a span are then known to be
//! covered, so the per-pixel work is the attribute steps and the pixel stage
//! alone: no edge function is evaluated per pixel.

use super::edge::Edge;
use super::interp::Attributes;
use crate::num::ARMV6M;
use crate::target::band::RowWindow;
use crate::target::RgbaZ;

/// The rectangle of samples to visit, in pixels of the target, inclusive.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rect {
    pub x0: u16,
    pub y0: u16,
    pub x1: u16,
    pub y1: u16,
}

/// One sloped edge's boundary on the current row.
///
/// `col` is the first covered column for a rising edge (`step_x > 0`, in
/// `x0..=x1 + 1`, `x1 + 1` meaning none), the last for a falling one (in
/// `x0 - 1..=x1`, `x0 - 1` meaning none).
///
/// The edge's vertical step fixes the direction the boundary moves in from
/// row to row: a rising function grows down a row when `step_y > 0`, moving
/// its first column left; a falling one grows too, moving its last column
/// right; and the other way round for `step_y < 0`. So each row needs one
/// walk, in a direction `dir` known at setup, and all four cases take one
/// form: `while v < 0 && col != limit { col += dir; v += vx }`, with `v`
/// the quantity whose sign says "step once more":
///
/// - when the boundary moves into the half-plane's inside (`step_y <= 0`),
///   `v = e`, the biased edge function at `(col, row)`: step while the
///   current column is outside;
/// - when it moves outwards (`step_y > 0`), `v = -e(col + dir) - 1`, minus
///   one less the function at the next column: step while the next column
///   is inside (`e(col + dir) >= 0`, i.e. `v < 0`).
///
/// Every column involved lies at most one pixel outside the rectangle, where
/// `|e| < 2^31` (see [`Edge`]), so `v` (`e` or `-e - 1`) fits an `i32`; so
/// do `vx = ±step_x` and `vy = ±step_y` (below `2^23`).
///
/// Columns are kept in a [`Column`] word: an `i32` for a walk drawn in
/// one go, an `i16` for one that strip rendering keeps between bands.
#[derive(Clone, Copy, Debug)]
struct Walker<C> {
    v: i32,
    /// Change of `v` per step of `col` by `dir`.
    vx: i32,
    /// Change of `v` per row.
    vy: i32,
    col: C,
    /// The column the walk stops at.
    limit: C,
    /// `+1` or `-1`.
    dir: C,
}

/// The word of a walk's columns. Every column a walk holds lies in
/// `-1..=2^11`: the setup refuses a target wider than the guard band,
/// `2 * GUARD_BAND <= 2^11` pixels, and a column lies at most one pixel
/// outside the rectangle. So an `i16` holds them exactly.
pub(crate) trait Column: Copy + core::fmt::Debug {
    /// Column `c`, in `-1..=2^11`.
    fn of(c: i32) -> Self;
    /// The column.
    fn get(self) -> i32;
}

impl Column for i32 {
    #[inline(always)]
    fn of(c: i32) -> Self {
        c
    }
    #[inline(always)]
    fn get(self) -> i32 {
        self
    }
}

impl Column for i16 {
    #[inline(always)]
    fn of(c: i32) -> Self {
        // In -1..=2^11 (see Column): exact.
        c as i16
    }
    #[inline(always)]
    fn get(self) -> i32 {
        i32::from(self)
    }
}

impl<C: Column> Walker<C> {
    /// The walker of a sloped edge (`step_x != 0`), settled on the first
    /// row, and whether the edge bounds the span on the left
    /// (`step_x > 0`).
    #[inline(always)]
    fn new(edge: &Edge, rect: &Rect) -> (Self, bool) {
        let (lo, hi) = (i32::from(rect.x0), i32::from(rect.x1));
        let (step_x, step_y) = (edge.step_x, edge.step_y);
        let mut col = lo;
        let mut e = edge.value;
        if step_x < 0 {
            col = hi;
            // |step_x| (x1 - x0) = |dy| * (x1 - x0) * 2^S < 2^15 * 2^15.
            e += (hi - lo) * step_x;
        }
        // Settle on the first row: from the rectangle's side where the
        // edge starts (its value `e` there), the first column inside the
        // half-plane, or one past the other side. The half-plane meets the
        // row in a half-line, so the walk is exact.
        if e < 0 {
            let k = settle(e, step_x.abs(), hi - lo + 1);
            col += if step_x > 0 { k } else { -k };
            // k |step_x| <= (x1 - x0 + 1) |step_x| < 2^15 * 2^15 + 2^15.
            e += k * step_x.abs();
        }
        let left = step_x > 0;
        // Rows move a rising edge's first column left and a falling edge's
        // last column right when step_y > 0, the other way otherwise.
        let dir = if left == (step_y > 0) { -1 } else { 1 };
        let dsx = dir * step_x;
        let narrow = C::of;
        let walker = if step_y > 0 {
            let limit = if left { lo } else { hi };
            Self {
                v: -(e + dsx) - 1,
                vx: -dsx,
                vy: -step_y,
                col: narrow(col),
                limit: narrow(limit),
                dir: narrow(dir),
            }
        } else {
            let limit = if left { hi + 1 } else { lo - 1 };
            Self {
                v: e,
                vx: dsx,
                vy: step_y,
                col: narrow(col),
                limit: narrow(limit),
                dir: narrow(dir),
            }
        };
        (walker, left)
    }

    /// Moves to the next row.
    #[inline(always)]
    fn next_row(&mut self) {
        self.v += self.vy;
        // The column walks towards the limit and stops there.
        while self.v < 0 && self.col.get() != self.limit.get() {
            self.col = C::of(self.col.get() + self.dir.get());
            self.v += self.vx;
        }
    }
}

/// The columns from an edge value `e < 0` to the first non-negative one,
/// `step > 0` a column, at most `max`: `min(ceil(-e / step), max)`.
///
/// By one division where the core has a divider (x86-64, ARMv7-M); on a
/// Cortex-M0, which has none (a division is a library call of about 50
/// instructions), column by column: most edges start a few columns from
/// their first sample.
#[inline(always)]
fn settle(e: i32, step: i32, max: i32) -> i32 {
    if ARMV6M {
        let (mut k, mut e) = (0, e);
        while k < max && e < 0 {
            k += 1;
            e += step;
        }
        k
    } else {
        // -e <= 2^31 fits a u32, and step > 0: the quotient is at most 2^31.
        let k = e.unsigned_abs().div_ceil(step as u32);
        k.min(max as u32) as i32
    }
}

/// Calls `shade` on every sample of `rect` inside all three edges, with the
/// attribute steppers positioned there: [`Traversal`] over all its rows.
#[inline(always)]
pub(crate) fn traverse<T, A>(
    target: &mut T,
    rect: Rect,
    edges: [Edge; 3],
    cursor: &mut A,
    shade: impl FnMut(&mut RgbaZ, &A),
) where
    T: RowWindow + ?Sized,
    A: Attributes,
{
    Traversal::<i32>::new(rect, edges).rows(target, cursor, rect.y1, shade);
}

/// A triangle's walk down the rows of its rectangle, which can stop after
/// any row and go on later: strip rendering draws each band's rows of a
/// triangle set up once a frame ([`super::resume`]), and keeps the walk as
/// it is between bands (76 bytes with columns in 16 bits, `C = i16`; see
/// [`Column`]).
///
/// The steppers travel with a cursor: down one row, then along the row to
/// the span's first sample (by the left boundary's slope), then across the
/// span. Only samples in the rectangle, and the one step past a span's end,
/// are ever visited, which is what the steppers' range checks cover. The
/// cursor is the caller's, so that it can keep it apart between calls.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Traversal<C> {
    /// A left boundary first, a right one last, and between them the third
    /// edge, on the side `mid_left` says: a triangle has one or two edges on
    /// each side (the horizontal edge's idle walker counts as a left one).
    walkers: [Walker<C>; 3],
    mid_left: bool,
    /// The rectangle's columns.
    x0: C,
    x1: C,
    /// The cursor's sample.
    cursor_x: C,
    cursor_y: u16,
    /// The next row to draw.
    y: u16,
    /// The rectangle's last row.
    y1: u16,
}

impl<C: Column> Traversal<C> {
    /// The walk of `rect` (the rows to visit, the columns every row may
    /// use) bounded by `edges`, set up on the rectangle's first row, where
    /// the cursor starts too.
    #[inline(always)]
    pub(crate) fn new(rect: Rect, edges: [Edge; 3]) -> Self {
        // Sloped edges walk; a horizontal edge (step_x == 0) only opens or
        // closes whole rows, by the sign of its function, which the setup
        // has clipped the rectangle's rows to: it gets a walker that never
        // moves nor bounds the span (column x0 on the left, v = 0), so the
        // row loop always handles three. A triangle of positive area has at
        // most one horizontal edge.
        let (x0, x1) = (C::of(i32::from(rect.x0)), C::of(i32::from(rect.x1)));
        let idle = Walker {
            v: 0,
            vx: 0,
            vy: 0,
            col: x0,
            limit: C::of(0),
            dir: C::of(1),
        };
        let walker = |e: Edge| {
            if e.step_x == 0 {
                (idle, true)
            } else {
                Walker::new(&e, &rect)
            }
        };
        let [ea, eb, ec] = edges;
        let [(a, al), (b, bl), (c, cl)] = [walker(ea), walker(eb), walker(ec)];
        // Two on one side and one on the other: the edges' vertical extents
        // sum to zero around the triangle, so three sloped edges are never
        // on one side, and with a horizontal edge (its idle walker a left
        // one) the two sloped ones are on opposite sides. The pair keeps
        // the first (left) or last (right) place and the middle one.
        let (walkers, mid_left) = match (al, bl, cl) {
            (true, true, false) => ([a, b, c], true),
            (true, false, true) => ([a, c, b], true),
            (false, true, true) => ([b, c, a], true),
            (true, false, false) => ([a, b, c], false),
            (false, true, false) => ([b, a, c], false),
            (false, false, true) => ([c, a, b], false),
            // Three on one side only for a zero area (two horizontal edges,
            // or steps that do not sum to zero), which setup drops before
            // any walk.
            (true, true, true) => ([a, b, c], true),
            (false, false, false) => ([a, b, c], false),
        };
        Self {
            walkers,
            mid_left,
            x0,
            x1,
            cursor_x: x0,
            cursor_y: rect.y0,
            y: rect.y0,
            y1: rect.y1,
        }
    }

    /// Calls `shade` on the covered samples of the rows from the next one
    /// to `until` (or the rectangle's last, if sooner), with `cursor` (the
    /// attributes at the cursor's sample, moved with it), and moves on to
    /// the row after them. Every row drawn must lie in the target's rows.
    #[inline(always)]
    pub(crate) fn rows<T, A>(
        &mut self,
        target: &mut T,
        cursor: &mut A,
        until: u16,
        mut shade: impl FnMut(&mut RgbaZ, &A),
    ) where
        T: RowWindow + ?Sized,
        A: Attributes,
    {
        let stop = until.min(self.y1);
        if self.y > stop {
            return;
        }
        let (x0, x1) = (self.x0.get(), self.x1.get());
        let mut y = self.y;
        loop {
            let [l, m, r] = &self.walkers;
            let (mut first, mut last) = (x0.max(l.col.get()), x1.min(r.col.get()));
            if self.mid_left {
                first = first.max(m.col.get());
            } else {
                last = last.min(m.col.get());
            }
            if first <= last {
                // Down to this row (the cursor never lies below it), then
                // along it: in one go for steppers that can, else a row at
                // a time (a counted loop there is unrolled into more
                // flash, for no fewer instructions).
                if A::MOVES_AT_ONCE {
                    cursor.move_by(first - self.cursor_x.get(), y - self.cursor_y);
                    self.cursor_y = y;
                } else {
                    while self.cursor_y < y {
                        cursor.step_y();
                        self.cursor_y += 1;
                    }
                    cursor.advance(first - self.cursor_x.get());
                }
                // first..=last lies in x0..=x1, inside the row. A span that
                // steps the cursor itself leaves it one past its last
                // sample, in x0..=x1 + 1.
                span(
                    &mut target.frame_row_mut(y)[first as usize..=last as usize],
                    cursor,
                    &mut shade,
                );
                self.cursor_x = C::of(if A::STEPS_COPY { first } else { last + 1 });
            }
            if y >= stop {
                break;
            }
            y += 1;
            for w in &mut self.walkers {
                w.next_row();
            }
        }
        // The row after the last one drawn (y <= y1 < 65535, a frame row);
        // past the rectangle's last row the walkers stay where they are
        // (they would leave the range their bounds cover).
        self.y = y + 1;
        if y < self.y1 {
            for w in &mut self.walkers {
                w.next_row();
            }
        }
    }
}

impl<C> Traversal<C> {
    /// Whether every row has been drawn.
    pub(crate) fn is_done(&self) -> bool {
        self.y > self.y1
    }
}

// 76 bytes with 16-bit columns on every target: no pointer or `usize`.
const _: () = assert!(core::mem::size_of::<Traversal<i16>>() == 76);

/// Shades one span of covered samples, the attributes starting at its first:
/// on a copy of `cursor`, which stays where it is, or on `cursor` itself,
/// which ends one past the span's last sample ([`Attributes::STEPS_COPY`]).
///
/// Kept out of line: alone, the loop's accumulators and increments get the
/// registers to themselves instead of competing with the row setup's state.
#[inline(never)]
fn span<A: Attributes>(row: &mut [RgbaZ], cursor: &mut A, shade: &mut impl FnMut(&mut RgbaZ, &A)) {
    if A::STEPS_COPY {
        // A copy made here: the state goes straight into registers instead
        // of through a copy on the stack at every call.
        let mut a = *cursor;
        steps(row, &mut a, shade);
    } else {
        steps(row, cursor, shade);
    }
}

/// The loop of [`span`].
#[inline(always)]
fn steps<A: Attributes>(row: &mut [RgbaZ], a: &mut A, shade: &mut impl FnMut(&mut RgbaZ, &A)) {
    // Counted by index, not by a slice iterator: the iterator's trip count is
    // a pointer difference divided by the 6-byte pixel size, a library call
    // per span on a Cortex-M0, which has no divider.
    #[allow(clippy::needless_range_loop)]
    for i in 0..row.len() {
        shade(&mut row[i], a);
        a.step_x();
        // A loop that must not be unrolled (Attributes::UNROLL) holds an
        // empty barrier: LLVM's unroller for the Cortex-M cores leaves a
        // loop with a call in it alone, and an inline assembly statement
        // is one, which emits no instruction. The accumulators, kept in
        // registers, are not in memory for its clobber to touch.
        if !A::UNROLL && cfg!(target_arch = "arm") {
            core::hint::black_box(());
        }
        // Numerators stepped in place (not Attributes::STEPS_COPY) are
        // stepped in memory on the Cortex-M cores: a barrier that may read
        // and write them (it emits no instruction) keeps LLVM from holding
        // all of them and their steps in registers across the shader's
        // call, where, too many for the registers, they spilled to the
        // stack beside their own copy in memory (about 19 instructions a
        // pixel more in the M4F's exact Phong span). x86-64 has the
        // registers: there the barrier cost 0.3 %.
        if !A::STEPS_COPY && cfg!(target_arch = "arm") {
            core::hint::black_box(&mut *a);
        }
    }
}
