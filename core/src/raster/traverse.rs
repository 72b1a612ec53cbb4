//! The pixel loop: spans found by walking the edges, attributes stepped
//! across each span.
//!
//! Per row, each edge keeps the column where its half-plane begins (an edge
//! whose function grows to the right) or ends (one whose function falls); the
//! row's span runs from the left boundary's beginning to the right one's
//! end, two edges a row ([`Split`]: the side with two edges changes edge at
//! the middle vertex's row). Moving to the next row adds the edge's vertical
//! step and walks the column by the edge's slope, a few additions. The pixels of a span are then known to be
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

/// Where a triangle's two edges on one side meet, at its middle vertex
/// (in y): the side is bounded by the edge from the top vertex above that
/// vertex's row and by the edge to the bottom vertex from it on, so a row
/// walks two edges, not three.
///
/// Edge `k` is opposite vertex `k` ([`Edge`]): the upper edge is the one
/// opposite the bottom vertex, the lower one the one opposite the top
/// vertex, and the third edge, opposite the middle vertex, bounds the other
/// side on every row.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Split {
    /// The first frame row whose samples lie at or below the middle
    /// vertex (it may lie outside the rectangle).
    pub row: i32,
    /// The edge opposite the bottom vertex.
    pub upper: u8,
    /// The edge opposite the top vertex.
    pub lower: u8,
}

impl Split {
    /// The split of the triangle whose vertices (in winding order, edge
    /// `k` opposite vertex `k`) lie at heights `ys`, `row_of(y)` being the
    /// first frame row whose samples lie at or below height `y`.
    ///
    /// Two vertices level with each other make the edge between them
    /// horizontal: it is never walked ([`Traversal::new`]), whichever of
    /// them counts as the middle one.
    #[inline(always)]
    pub(crate) fn of(ys: [i32; 3], row_of: impl Fn(i32) -> i32) -> Self {
        // The vertices sorted by y: three compares.
        let (mut t, mut m, mut b) = (0usize, 1usize, 2usize);
        if ys[m] < ys[t] {
            (t, m) = (m, t);
        }
        if ys[b] < ys[m] {
            (m, b) = (b, m);
            if ys[m] < ys[t] {
                (t, m) = (m, t);
            }
        }
        Self {
            row: row_of(ys[m]),
            // Distinct indices below 3 (a permutation of 0, 1, 2).
            upper: b as u8,
            lower: t as u8,
        }
    }
}

/// Calls `shade` on every sample of `rect` inside all three edges, with the
/// attribute steppers positioned there: [`Traversal`] over all its rows.
#[inline(always)]
pub(crate) fn traverse<T, A>(
    target: &mut T,
    (rect, edges, split): (Rect, [Edge; 3], Split),
    cursor: &mut A,
    shade: impl FnMut(&mut RgbaZ, &A),
) where
    T: RowWindow + ?Sized,
    A: Attributes,
{
    Traversal::<i32>::new(rect, edges, split).rows(target, cursor, rect.y1, shade);
}

/// A triangle's walk down the rows of its rectangle, which can stop after
/// any row and go on later: strip rendering draws each band's rows of a
/// triangle set up once a frame ([`super::resume`]), and keeps the walk as
/// it is between bands (72 bytes with columns in 16 bits, `C = i16`; see
/// [`Column`]).
///
/// Each row walks two edges, the left boundary and the right one: the side
/// with two edges ([`Split`]) takes the lower one at the middle vertex's
/// row, set up there in advance (`pending`).
///
/// The steppers travel with a cursor: down one row, then along the row to
/// the span's first sample (by the left boundary's slope), then across the
/// span. Only samples in the rectangle, and the one step past a span's end,
/// are ever visited, which is what the steppers' range checks cover. The
/// cursor is the caller's, so that it can keep it apart between calls.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Traversal<C> {
    /// The left boundary, the right one, and the lower edge of the side
    /// with two, settled on row `switch`.
    walkers: [Walker<C>; 3],
    /// Whether the pending walker takes the left boundary's place.
    pending_left: bool,
    /// The row at which it does; 0 for none (the walk's second row is at
    /// least 1).
    switch: u16,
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
    /// use) bounded by `edges`, which meet as `split` says, set up on the
    /// rectangle's first row, where the cursor starts too.
    ///
    /// Inlined where every specialized loop is built (`specialize`: the
    /// M0's Gouraud reference frame 42 K instructions cheaper, the M4F's
    /// 24 K, x86-64's 26 K); a call otherwise, one copy a column word
    /// instead of one a pixel loop (inlined, it took 17 KB more of the
    /// micro:bit's default build, and with `specialize-default` 20 KB).
    #[cfg_attr(feature = "specialize", inline(always))]
    #[cfg_attr(not(feature = "specialize"), inline(never))]
    pub(crate) fn new(rect: Rect, edges: [Edge; 3], split: Split) -> Self {
        let (upper, lower) = (usize::from(split.upper), usize::from(split.lower));
        // The edge opposite the middle vertex: from the top vertex to the
        // bottom one, never horizontal (the area is not zero).
        let (other, _) = Walker::new(&edges[3 - upper - lower], &rect);
        let (eu, el) = (&edges[upper], &edges[lower]);
        let (y0, y1) = (i32::from(rect.y0), i32::from(rect.y1));
        // A horizontal edge (step_x == 0) only opens or closes whole rows,
        // by the sign of its function, which the setup has clipped the
        // rectangle's rows to: the side's other edge bounds every row. A
        // triangle of positive area has at most one.
        let ((pair, pair_left), pending, switch) = if eu.step_x == 0 {
            (Walker::new(el, &rect), None, 0)
        } else if el.step_x == 0 || split.row > y1 {
            (Walker::new(eu, &rect), None, 0)
        } else if split.row <= y0 {
            (Walker::new(el, &rect), None, 0)
        } else {
            // The lower edge at its first row, in y0 + 1..=y1: its value at
            // that row's first column, a sample of the rectangle, is below
            // 2^31 in magnitude ([`Edge`]), so the sum formed modulo 2^32
            // is exact.
            let rows = split.row - y0;
            let below = Edge {
                value: el.value.wrapping_add(rows.wrapping_mul(el.step_y)),
                ..*el
            };
            // split.row in y0 + 1..=y1: a frame row, at least 1.
            (
                Walker::new(eu, &rect),
                Some(Walker::new(&below, &rect).0),
                split.row as u16,
            )
        };
        let walkers = if pair_left {
            [pair, other, pending.unwrap_or(pair)]
        } else {
            [other, pair, pending.unwrap_or(pair)]
        };
        Self {
            walkers,
            pending_left: pair_left,
            switch,
            cursor_x: C::of(i32::from(rect.x0)),
            cursor_y: rect.y0,
            y: rect.y0,
            y1: rect.y1,
        }
    }

    /// Moves both boundaries to row `y` from the one above it, and brings
    /// the pending walker in at its row.
    #[inline(always)]
    fn next_row(&mut self, y: u16) {
        let [l, r, _] = &mut self.walkers;
        l.next_row();
        r.next_row();
        if y == self.switch {
            // On the M3 and M4F by constant indices, which let the walkers
            // stay in registers (the Gouraud reference frame 19 K
            // instructions cheaper); on the M0 and x86-64 by an index chosen
            // at run time, which keeps them in memory, read and written
            // where each row needs them (124 K cheaper on the M0, 20 K on
            // x86-64, than the spills of the registers' copies).
            if cfg!(all(target_arch = "arm", target_has_atomic = "32")) {
                let [l, r, pending] = &mut self.walkers;
                if self.pending_left {
                    *l = *pending;
                } else {
                    *r = *pending;
                }
            } else {
                self.walkers[usize::from(!self.pending_left)] = self.walkers[2];
            }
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
        let mut y = self.y;
        loop {
            // A left boundary lies in x0..=x1 + 1 and a right one in x0 -
            // 1..=x1 (Walker): a span that is not empty lies in x0..=x1.
            let [l, r, _] = &self.walkers;
            let (first, last) = (l.col.get(), r.col.get());
            if first <= last {
                if ANCHOR && A::ANCHORS {
                    // The cursor stays at its sample, the rectangle's
                    // first; the span moves a copy. first..=last lies in
                    // x0..=x1, inside the row.
                    let row = &mut target.frame_row_mut(y)[first as usize..=last as usize];
                    let moved = (first - self.cursor_x.get(), y - self.cursor_y);
                    span_at(row, cursor, moved, &mut shade);
                } else {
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
                    let row = &mut target.frame_row_mut(y)[first as usize..=last as usize];
                    span(row, cursor, &mut shade);
                    self.cursor_x = C::of(if A::STEPS_COPY { first } else { last + 1 });
                }
            }
            if y >= stop {
                break;
            }
            y += 1;
            self.next_row(y);
        }
        // The row after the last one drawn (y <= y1 < 65535, a frame row);
        // past the rectangle's last row the walkers stay where they are
        // (they would leave the range their bounds cover).
        self.y = y + 1;
        if y < self.y1 {
            self.next_row(y + 1);
        }
    }
}

impl<C> Traversal<C> {
    /// Whether every row has been drawn.
    pub(crate) fn is_done(&self) -> bool {
        self.y > self.y1
    }
}

// 72 bytes with 16-bit columns on every target: no pointer or `usize`.
const _: () = assert!(core::mem::size_of::<Traversal<i16>>() == 72);

/// Shades one span of covered samples, the attributes starting at its first:
/// on a copy of `cursor`, which stays where it is, or on `cursor` itself,
/// which ends one past the span's last sample ([`Attributes::STEPS_COPY`]).
///
/// Kept out of line: alone, the loop's accumulators and increments get the
/// registers to themselves instead of competing with the row setup's state.
#[inline(never)]
fn span<A: Attributes>(row: &mut [RgbaZ], cursor: &mut A, shade: &mut impl FnMut(&mut RgbaZ, &A)) {
    shade_span(row, cursor, shade);
}

/// Whether steppers that can stay at the cursor's sample
/// ([`Attributes::ANCHORS`]), the rectangle's first, each span moving a
/// copy of them from there ([`span_at`]): nothing is moved or stored back
/// in the rows' loop. On x86-64 and the M3 and M4F, with the span inlined
/// (the Gouraud reference frame 65 K instructions cheaper on x86-64, 34.5
/// K on the M4F; x86-64's Phong 10 K; the M4F's flat frame 3.4 K, where
/// the span had moved the cursor itself); not on the M0, whose eight low
/// registers then hold neither the walk nor the loop (its Gouraud frame
/// 300 K dearer), which moves the cursor in the rows' loop and keeps the
/// span out of line, as x86-64 does for a depth alone.
const ANCHOR: bool = !ARMV6M;

/// [`span`] from a copy of `cursor` moved `k` samples right and `rows`
/// down ([`ANCHOR`]); the cursor stays where it is.
///
/// Inlined into the rows' loop: a call a span saved and restored six of
/// x86-64's registers and spilled the M4F's (out of line, the x86-64
/// Gouraud reference frame was 43 K instructions dearer, and the M4F's 8 K
/// dearer than with the old cursor moved in the loop).
#[inline(always)]
fn span_at<A: Attributes>(
    row: &mut [RgbaZ],
    cursor: &A,
    (k, rows): (i32, u16),
    shade: &mut impl FnMut(&mut RgbaZ, &A),
) {
    let mut a = *cursor;
    a.move_by(k, rows);
    steps(row, &mut a, shade);
}

/// The body of [`span`].
#[inline(always)]
fn shade_span<A: Attributes>(
    row: &mut [RgbaZ],
    cursor: &mut A,
    shade: &mut impl FnMut(&mut RgbaZ, &A),
) {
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
    // On the M0 a loop the compiler may not unroll (Attributes::UNROLL)
    // takes two samples a turn, by slice patterns (a count and a pointer):
    // the steps that do not fit its low registers are loaded once for two
    // samples (the Gouraud span 23.0 -> 22.3 instructions a covered pixel
    // on the reference frame). On the M4F the same loop cost its Gouraud
    // frame 231 K more.
    if !A::UNROLL && ARMV6M {
        let mut rest = &mut *row;
        while let [p, q, more @ ..] = rest {
            shade(p, a);
            a.step_x();
            shade(q, a);
            a.step_x();
            core::hint::black_box(());
            rest = more;
        }
        if let [p] = rest {
            shade(p, a);
            a.step_x();
        }
        return;
    }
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
