//! Which samples a snapped triangle covers: edge functions and the top-left rule.

use glam::DVec2;

/// A covered sample: pixel `(x, y)`, sampled at `(x + 1/2, y + 1/2)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Column.
    pub x: u16,
    /// Row.
    pub y: u16,
    /// Unnormalized barycentric weights: `weights[k]` is the edge function of
    /// the edge opposite vertex `k` (edges taken `1 -> 2`, `2 -> 0`, `0 -> 1`),
    /// so `weights[k] / area2` is vertex `k`'s weight.
    pub weights: [f64; 3],
    /// Twice the signed area of the triangle, `edge_function(v0, v1, v2)`.
    pub area2: f64,
}

/// `(b - a) x (p - a)`: twice the signed area of `(a, b, p)`, positive when
/// `p` lies to the right of `a -> b` on screen (y down), i.e. clockwise.
///
/// Exact for snapped points inside the guard band (see the module docs of
/// [`crate::oracle`]).
pub fn edge_function(a: DVec2, b: DVec2, p: DVec2) -> f64 {
    (b - a).perp_dot(p - a)
}

/// Whether the edge `a`-`b` of a triangle whose third vertex is `c` is a top
/// or a left edge (ARCHITECTURE.md, y down): a top edge is exactly horizontal with
/// `c` below it; a left edge is not horizontal and has the interior on its
/// right when walked from its lower end to its upper end.
///
/// Independent of the order of `a` and `b` and of the triangle's winding.
pub fn is_top_left(a: DVec2, b: DVec2, c: DVec2) -> bool {
    if a.y == b.y {
        return c.y > a.y;
    }
    let (lower, upper) = if a.y > b.y { (a, b) } else { (b, a) };
    let up = upper - lower;
    // Walking along `up` (towards smaller y), the right-hand side on screen
    // is the direction `(-up.y, up.x)`: for straight up `(0, -1)` it is `+x`.
    let right = DVec2::new(-up.y, up.x);
    (c - lower).dot(right) > 0.0
}

/// The edge function of `a -> b` as scalars, for evaluation at many samples.
struct Line {
    ax: f64,
    ay: f64,
    dx: f64,
    dy: f64,
}

impl Line {
    fn new(a: DVec2, b: DVec2) -> Self {
        Self {
            ax: a.x,
            ay: a.y,
            dx: b.x - a.x,
            dy: b.y - a.y,
        }
    }

    /// [`edge_function`] at `(px, py)`, term for term.
    fn at(&self, px: f64, py: f64) -> f64 {
        self.dx * (py - self.ay) - self.dy * (px - self.ax)
    }
}

/// The samples of a `width x height` target covered by the triangle with
/// snapped vertices `v`, row-major. Zero area covers nothing.
pub fn covered_samples(v: [DVec2; 3], width: u16, height: u16) -> Vec<Sample> {
    let area2 = edge_function(v[0], v[1], v[2]);
    let mut out = Vec::new();
    if area2 == 0.0 || width == 0 || height == 0 {
        return out;
    }
    let orient = area2.signum();
    // Edge k is opposite vertex k, walked 1 -> 2, 2 -> 0, 0 -> 1; its third
    // vertex is v[k].
    let lines = [
        Line::new(v[1], v[2]),
        Line::new(v[2], v[0]),
        Line::new(v[0], v[1]),
    ];
    let top_left = [
        is_top_left(v[1], v[2], v[0]),
        is_top_left(v[2], v[0], v[1]),
        is_top_left(v[0], v[1], v[2]),
    ];
    let lo = v[0].min(v[1]).min(v[2]);
    let hi = v[0].max(v[1]).max(v[2]);
    // Sample centers x + 1/2 inside [lo, hi], clipped to the target.
    let range = |lo: f64, hi: f64, n: u16| {
        let first = (lo - 0.5).ceil().max(0.0);
        let last = (hi - 0.5).floor().min(f64::from(n) - 1.0);
        (first as i64, last as i64)
    };
    let (x0, x1) = range(lo.x, hi.x, width);
    let (y0, y1) = range(lo.y, hi.y, height);
    for y in y0..=y1 {
        let py = y as f64 + 0.5;
        for x in x0..=x1 {
            let px = x as f64 + 0.5;
            let weights = [
                lines[0].at(px, py),
                lines[1].at(px, py),
                lines[2].at(px, py),
            ];
            // Inside each edge: strictly, or on it if it is top or left.
            let (s0, s1, s2) = (
                weights[0] * orient,
                weights[1] * orient,
                weights[2] * orient,
            );
            let inside = (s0 > 0.0 || (s0 == 0.0 && top_left[0]))
                && (s1 > 0.0 || (s1 == 0.0 && top_left[1]))
                && (s2 > 0.0 || (s2 == 0.0 && top_left[2]));
            if inside {
                // x and y lie in 0..width and 0..height.
                out.push(Sample {
                    x: x as u16,
                    y: y as u16,
                    weights,
                    area2,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn top_and_left_edges() {
        // Right triangle with the right angle at the top-left corner.
        let (a, b, c) = (p(0.0, 0.0), p(8.0, 0.0), p(0.0, 8.0));
        assert!(is_top_left(a, b, c)); // top: horizontal, c below
        assert!(is_top_left(b, a, c));
        assert!(is_top_left(a, c, b)); // left: interior (b) to its right
        assert!(is_top_left(c, a, b));
        assert!(!is_top_left(b, c, a)); // the hypotenuse is a right edge
                                        // A horizontal edge with the third vertex above is a bottom edge.
        assert!(!is_top_left(p(0.0, 8.0), p(8.0, 8.0), p(4.0, 0.0)));
    }

    #[test]
    fn two_triangles_sharing_a_diagonal_cover_each_sample_once() {
        let q = [p(0.0, 0.0), p(4.0, 0.0), p(4.0, 4.0), p(0.0, 4.0)];
        let first = covered_samples([q[0], q[1], q[2]], 4, 4);
        let second = covered_samples([q[2], q[3], q[0]], 4, 4);
        assert_eq!(first.len() + second.len(), 16);
        for s in &first {
            assert!(!second.iter().any(|t| (t.x, t.y) == (s.x, s.y)));
        }
        // The diagonal passes through samples (i + 1/2, i + 1/2): they belong
        // to the upper-right triangle, for which the diagonal is a left edge.
        assert_eq!(first.iter().filter(|s| s.x == s.y).count(), 4);
    }

    #[test]
    fn zero_area_covers_nothing() {
        assert!(covered_samples([p(0.5, 0.5), p(2.5, 2.5), p(3.5, 3.5)], 4, 4).is_empty());
    }
}
