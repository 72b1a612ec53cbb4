//! The pixel loop: incremental edge functions over the triangle's clipped
//! bounding box, one row at a time.

use super::edge::Edge;
use super::interp::Stepper;
use crate::target::{RgbaZ, Target};

/// The rectangle of samples to visit, in pixels of the target, inclusive.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rect {
    pub x0: u16,
    pub y0: u16,
    pub x1: u16,
    pub y1: u16,
}

/// Visits every sample of `rect`, calling `shade` on those inside all three
/// edges with the attribute steppers positioned there.
///
/// Per sample: three additions for the edges, one OR and a sign test for
/// coverage, one step per attribute. A row ends at the first sample outside
/// after one inside: a row meets a triangle in one interval.
#[inline(always)]
pub(crate) fn traverse<T, S, const N: usize>(
    target: &mut T,
    rect: Rect,
    mut edges: [Edge; 3],
    mut attrs: [S; N],
    mut shade: impl FnMut(&mut RgbaZ, &[S; N]),
) where
    T: Target + ?Sized,
    S: Stepper,
{
    let (x0, x1) = (usize::from(rect.x0), usize::from(rect.x1));
    for y in rect.y0..=rect.y1 {
        let mut e = [edges[0].value, edges[1].value, edges[2].value];
        let mut a = attrs;
        let mut entered = false;
        for px in &mut target.row_mut(y)[x0..=x1] {
            if (e[0] | e[1] | e[2]) >= 0 {
                entered = true;
                shade(px, &a);
            } else if entered {
                break;
            }
            for k in 0..3 {
                e[k] += edges[k].step_x;
            }
            for s in &mut a {
                s.step_x();
            }
        }
        for edge in &mut edges {
            edge.value += edge.step_y;
        }
        for s in &mut attrs {
            s.step_y();
        }
    }
}
