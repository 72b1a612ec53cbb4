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
use crate::target::{RgbaZ, Target};

/// The rectangle of samples to visit, in pixels of the target, inclusive.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rect {
    pub x0: u16,
    pub y0: u16,
    pub x1: u16,
    pub y1: u16,
}

/// One edge's boundary on the current row.
///
/// `col` is the first covered column for a rising edge (in `x0..=x1 + 1`,
/// `x1 + 1` meaning none), the last for a falling one (in `x0 - 1..=x1`,
/// `x0 - 1` meaning none); for a horizontal edge it stays put and only the
/// sign of `e` matters. `e` is the biased edge function at `(col, row)`;
/// those columns lie at most one pixel outside the rectangle, where `|e|`
/// stays below 2^31 (see [`Edge`]).
#[derive(Clone, Copy, Debug)]
struct Walker {
    col: i32,
    e: i32,
    step_x: i32,
    step_y: i32,
}

impl Walker {
    fn new(edge: &Edge, rect: &Rect) -> Self {
        let mut w = Self {
            col: i32::from(rect.x0),
            e: edge.value,
            step_x: edge.step_x,
            step_y: edge.step_y,
        };
        if w.step_x < 0 {
            w.col = i32::from(rect.x1);
            // |step_x| (x1 - x0) = |dy| * (x1 - x0) * 2^S < 2^15 * 2^15.
            w.e += (i32::from(rect.x1) - i32::from(rect.x0)) * w.step_x;
        }
        w.settle(rect);
        w
    }

    /// Moves `col` to this row's boundary. The half-plane meets the row in a
    /// half-line, so walking towards it while the test says so is exact.
    #[inline(always)]
    fn settle(&mut self, rect: &Rect) {
        let (lo, hi) = (i32::from(rect.x0), i32::from(rect.x1));
        if self.step_x > 0 {
            while self.col > lo && self.e - self.step_x >= 0 {
                self.col -= 1;
                self.e -= self.step_x;
            }
            while self.col <= hi && self.e < 0 {
                self.col += 1;
                self.e += self.step_x;
            }
        } else if self.step_x < 0 {
            while self.col < hi && self.e + self.step_x >= 0 {
                self.col += 1;
                self.e += self.step_x;
            }
            while self.col >= lo && self.e < 0 {
                self.col -= 1;
                self.e -= self.step_x;
            }
        }
    }

    /// Moves to the next row. The edge's vertical step fixes the direction
    /// the boundary moves in, so one of `settle`'s two walks suffices: a rising
    /// function grows down a row when `step_y > 0`, moving its first column
    /// left; a falling one grows too, moving its last column right; and the
    /// other way round for `step_y < 0`.
    #[inline(always)]
    fn next_row(&mut self, rect: &Rect) {
        let (lo, hi) = (i32::from(rect.x0), i32::from(rect.x1));
        self.e += self.step_y;
        if self.step_x == 0 || self.step_y == 0 {
            return;
        }
        match (self.step_x > 0, self.step_y > 0) {
            (true, true) => {
                while self.col > lo && self.e - self.step_x >= 0 {
                    self.col -= 1;
                    self.e -= self.step_x;
                }
            }
            (true, false) => {
                while self.col <= hi && self.e < 0 {
                    self.col += 1;
                    self.e += self.step_x;
                }
            }
            (false, true) => {
                while self.col < hi && self.e + self.step_x >= 0 {
                    self.col += 1;
                    self.e += self.step_x;
                }
            }
            (false, false) => {
                while self.col >= lo && self.e < 0 {
                    self.col -= 1;
                    self.e -= self.step_x;
                }
            }
        }
    }
}

/// Calls `shade` on every sample of `rect` inside all three edges, with the
/// attribute steppers positioned there.
///
/// The steppers travel with a cursor: down one row, then along the row to
/// the span's first sample (by the left boundary's slope), then across the
/// span. Only samples in the rectangle, and the one step past a span's end,
/// are ever visited, which is what the steppers' range checks cover.
#[inline(always)]
pub(crate) fn traverse<T, A>(
    target: &mut T,
    rect: Rect,
    edges: [Edge; 3],
    mut cursor: A,
    mut shade: impl FnMut(&mut RgbaZ, &A),
) where
    T: Target + ?Sized,
    A: Attributes,
{
    let mut walkers = edges.map(|e| Walker::new(&e, &rect));
    let (mut cursor_x, mut cursor_y) = (i32::from(rect.x0), rect.y0);
    for y in rect.y0..=rect.y1 {
        if y > rect.y0 {
            for w in &mut walkers {
                w.next_row(&rect);
            }
        }
        let (mut first, mut last) = (i32::from(rect.x0), i32::from(rect.x1));
        let mut open = true;
        for w in &walkers {
            match w.step_x {
                0 => open &= w.e >= 0,
                s if s > 0 => first = first.max(w.col),
                _ => last = last.min(w.col),
            }
        }
        if !open || first > last {
            continue;
        }
        while cursor_y < y {
            cursor.step_y();
            cursor_y += 1;
        }
        cursor.advance(first - cursor_x);
        cursor_x = first;
        // first..=last lies in x0..=x1, inside the row.
        span(
            &mut target.row_mut(y)[first as usize..=last as usize],
            &cursor,
            &mut shade,
        );
    }
}

/// Shades one span of covered samples, the attributes starting at its first.
///
/// Kept out of line: alone, the loop's accumulators and increments get the
/// registers to themselves instead of competing with the row setup's state.
#[inline(never)]
fn span<A: Attributes>(row: &mut [RgbaZ], start: &A, shade: &mut impl FnMut(&mut RgbaZ, &A)) {
    // By reference, then copied here: the state goes straight into registers
    // instead of through a copy on the stack at every call.
    let mut a = *start;
    // Counted by index, not by a slice iterator: the iterator's trip count is
    // a pointer difference divided by the 6-byte pixel size, a library call
    // per span on a Cortex-M0, which has no divider.
    #[allow(clippy::needless_range_loop)]
    for i in 0..row.len() {
        shade(&mut row[i], &a);
        a.step_x();
    }
}
