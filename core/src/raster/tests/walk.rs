//! The row walk against the edge functions: a sample of the rectangle is
//! visited, once, exactly when all three biased edge functions are
//! non-negative there, whether the walk runs in one go or pauses after
//! rows and goes on (as bands resume it), and whichever row the side with
//! two edges changes edge at.

use fixed::types::I16F16;

use super::super::edge::Edge;
use super::super::interp::FastStep;
use super::super::traverse::{Rect, Split, Traversal};
use super::super::{Cull, Fast, Interpolation, Prepared, Rasterizer};
use crate::color::Rgba;
use crate::target::{Frame, RgbaZ};
use crate::test_rng::Rng;

const W: usize = 23;
const H: usize = 19;

/// Whether the sample of pixel `(x, y)` is inside all three `edges` (set
/// up at `rect`'s first sample), by their functions there.
fn inside(edges: &[Edge; 3], rect: &Rect, x: usize, y: usize) -> bool {
    let (dx, dy) = (x as i64 - i64::from(rect.x0), y as i64 - i64::from(rect.y0));
    edges
        .iter()
        .all(|e| i64::from(e.value) + dx * i64::from(e.step_x) + dy * i64::from(e.step_y) >= 0)
}

/// The visits of the walk of `setup`'s rows, pausing after each row of
/// `bands` rows (`None`: in one go), counted in each pixel's red channel.
fn visits(rect: Rect, edges: [Edge; 3], split: Split, bands: Option<u16>) -> Frame<W, H> {
    let mut frame = Frame::<W, H>::new(Rgba::BLACK);
    let mut cursor: (FastStep<i32, 16>, [FastStep<i32, 16>; 0]) =
        (Fast::placeholder::<i32, 16>(), []);
    let mark = |px: &mut RgbaZ, _: &_| px.color.r += 1;
    match bands {
        None => {
            Traversal::<i32>::new(rect, edges, split).rows(&mut frame, &mut cursor, rect.y1, mark)
        }
        Some(n) => {
            let mut walk = Traversal::<i16>::new(rect, edges, split);
            let mut until = rect.y0;
            while !walk.is_done() {
                until = until.saturating_add(n - 1);
                walk.rows(&mut frame, &mut cursor, until, mark);
                until += 1;
            }
        }
    }
    frame
}

/// Random triangles around a small frame (level vertices, and so
/// horizontal edges, in a quarter of them; vertices far outside in some),
/// each of both windings, walked in one go and in bands of one to three
/// rows: the visits are the samples inside, one each.
#[test]
fn the_walk_visits_the_samples_inside_all_three_edges() {
    let mut rng = Rng(0x5eed_0f7a_11c0_de01);
    let mut walked = 0;
    for case in 0..20_000 {
        // Coordinates in 1/16 pixel, mostly in and around the frame.
        let reach = if case % 8 == 0 { 400 } else { 40 };
        let mut coord = |size: usize| {
            let span = (size as i64 + 2 * reach) * 16;
            ((rng.next() % span as u64) as i64 - reach * 16) as i32
        };
        let mut xy = [(0, 0); 3];
        for p in &mut xy {
            *p = (coord(W), coord(H));
        }
        if case % 4 == 1 {
            xy[2].1 = xy[(case / 4) % 2].1;
        }
        let xy = xy.map(|(x, y)| (I16F16::from_bits(x << 12), I16F16::from_bits(y << 12)));
        let frame = (W as u16, H as u16);
        let Ok(Prepared::Ready(setup)) =
            Rasterizer::<Fast, 4>::setup(frame, (0, H as u16), xy, Cull::None)
        else {
            continue;
        };
        walked += 1;
        let (rect, edges, split) = setup.walk();
        for bands in [None, Some(1), Some(2), Some(3)] {
            let got = visits(rect, edges, split, bands);
            for (y, row) in got.rows().iter().enumerate() {
                for (x, px) in row.iter().enumerate() {
                    let in_rect = (usize::from(rect.x0)..=usize::from(rect.x1)).contains(&x)
                        && (usize::from(rect.y0)..=usize::from(rect.y1)).contains(&y);
                    let want = u8::from(in_rect && inside(&edges, &rect, x, y));
                    assert_eq!(
                        px.color.r, want,
                        "case {case}: pixel ({x}, {y}) of {xy:?}, bands {bands:?}, {split:?}"
                    );
                }
            }
        }
    }
    // Most triangles reach the walk (the others are culled as empty).
    assert!(walked > 10_000, "{walked}");
}
