//! Counting the writes of a mesh per pixel, against the pixels its outline
//! says it covers.
//!
//! Each triangle is drawn alone into a cleared frame, in a random one of its
//! six vertex orders (so both windings mix along every shared edge), with
//! random depths below 65535 and random shading; every pixel it changed counts
//! one write. The expected count comes from the outline alone:
//!
//! The top-left rule is the same as moving the sample by `(e, e^2)` for an
//! infinitesimal `e > 0`: a sample on an edge with the interior to its right
//! (a left edge) moves in, one on a right edge moves out, and on a horizontal
//! edge the `e^2` moves it down, into a top edge's interior and out of a bottom
//! edge's. (Per edge, `E(p + (e, e^2)) = E(p) - dy e + dx e^2`, positive for
//! `E(p) = 0` exactly when `dy < 0` or `dy = 0 < dx`: the rule's top-left
//! test.) The moved point lies on no edge, so when triangles tile a polygon it
//! lies in exactly one of them if it is inside the polygon and in none
//! otherwise. So each pixel must be written exactly once if its moved center
//! is inside the outline, and never otherwise; a crossing-number test on the
//! snapped outline decides that exactly in integers.

use std::fmt::Write as _;

use fixel::{FrameBuf, Interpolation, Rasterizer, Rgba, RgbaZ, ScreenVertex, Shading, Target};
use rand::Rng;
use rand_pcg::Pcg64;

use crate::mesh::{Mesh, Point};

/// The frame's background; written pixels differ from it at least in Z.
const BG: Rgba = Rgba::new(3, 5, 7, 255);

/// The six vertex orders of a triangle: both windings, every rotation.
const ORDERS: [[usize; 3]; 6] = [
    [0, 1, 2],
    [1, 2, 0],
    [2, 0, 1],
    [0, 2, 1],
    [2, 1, 0],
    [1, 0, 2],
];

/// A snapped position in units of `2^-S` pixel.
type Sub = (i64, i64);

/// The contract's snap, `floor(v * 2^s + 1/2)`, on the `I16F16` bits.
fn snap((x, y): Point, s: u32) -> Sub {
    let one =
        |v: fixel::fixed::types::I16F16| (i64::from(v.to_bits()) + (1 << (15 - s))) >> (16 - s);
    (one(x), one(y))
}

/// Twice the signed area of `(a, b, c)`.
fn area2(a: Sub, b: Sub, c: Sub) -> i64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

/// Whether `p` moved by `(e, e^2)` lies inside the closed polygon `outline`:
/// the parity of the outline's crossings with the ray from the moved point
/// towards `+x`.
///
/// The ray's height `p.y + e^2` is above (less than) a vertex `v` exactly when
/// `v.y > p.y`, so an edge crosses it when its ends differ in that test (a
/// horizontal edge never does). The crossing's x, at height `p.y`, is compared
/// with `p.x` exactly: `(x_c - p.x) dy = (a.x - p.x) dy + (p.y - a.y) dx`. A
/// crossing exactly at `p` (`p` on the edge) lies left of `p.x + e`, since the
/// edge moves only by `e^2 dx / dy` over the height `e^2`: not counted.
pub fn inside(outline: &[Sub], p: Sub) -> bool {
    let mut inside = false;
    for (k, &a) in outline.iter().enumerate() {
        let b = outline[(k + 1) % outline.len()];
        if (a.1 > p.1) != (b.1 > p.1) {
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let s = (a.0 - p.0) * dy + (p.1 - a.1) * dx;
            if s != 0 && (s > 0) == (dy > 0) {
                inside = !inside;
            }
        }
    }
    inside
}

/// What one mesh check looked at.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stats {
    /// Triangles drawn.
    pub triangles: usize,
    /// Pixels whose count was compared (every pixel of the frame).
    pub pixels: usize,
    /// Of those, the pixels the outline covers.
    pub inside: usize,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Self) {
        self.triangles += o.triangles;
        self.pixels += o.pixels;
        self.inside += o.inside;
    }
}

/// Draws `mesh` triangle by triangle into a `w x h` frame with mode `M` and
/// `S` subpixel bits, and checks every pixel's write count against the
/// outline; the error lists the disagreements and the triangles involved.
pub fn check<M: Interpolation, const S: u32>(
    mesh: &Mesh,
    w: u16,
    h: u16,
    rng: &mut Pcg64,
) -> Result<Stats, String> {
    let mode = std::any::type_name::<M>()
        .rsplit("::")
        .next()
        .unwrap_or("?");
    let what = format!("{} (S = {S}, {mode})", mesh.name);
    let snapped: Vec<Sub> = mesh.points.iter().map(|&p| snap(p, S)).collect();
    let outline: Vec<Sub> = mesh.outline.iter().map(|&k| snapped[k]).collect();
    tiles(mesh, &snapped, &outline).map_err(|e| format!("{what}: test mesh broken: {e}"))?;

    let (wu, hu) = (usize::from(w), usize::from(h));
    let mut storage = vec![RgbaZ::cleared(BG); wu * hu];
    let mut frame = FrameBuf::new(&mut storage, w, h).expect("storage sized to the frame");
    let mut writers: Vec<Vec<usize>> = vec![Vec::new(); wu * hu];
    let raster = Rasterizer::<M, S>::new();
    for (t, tri) in mesh.tris.iter().enumerate() {
        let order = ORDERS[rng.random_range(0..ORDERS.len())];
        let v = order.map(|k| {
            let (x, y) = mesh.points[tri[k]];
            let color = Rgba::new(rng.random(), rng.random(), rng.random(), rng.random());
            ScreenVertex::new(x, y, rng.random_range(0..=60_000), color)
        });
        let shading = if rng.random_bool(0.5) {
            Shading::Flat
        } else {
            Shading::Gouraud
        };
        raster
            .draw(&mut frame, &v, shading)
            .map_err(|e| format!("{what}: triangle {t} {v:?} refused: {e}"))?;
        for y in 0..h {
            for (x, px) in frame.row_mut(y).iter_mut().enumerate() {
                if *px != RgbaZ::cleared(BG) {
                    writers[usize::from(y) * wu + x].push(t);
                    *px = RgbaZ::cleared(BG);
                }
            }
        }
    }

    let half = 1i64 << (S - 1);
    let mut stats = Stats {
        triangles: mesh.tris.len(),
        pixels: wu * hu,
        inside: 0,
    };
    let mut wrong = Vec::new();
    let mut map = String::new();
    for y in 0..hu {
        for x in 0..wu {
            let p = (((x as i64) << S) + half, ((y as i64) << S) + half);
            let want = usize::from(inside(&outline, p));
            stats.inside += want;
            let got = writers[y * wu + x].len();
            map.push(match (want, got) {
                (1, 1) => '1',
                (0, 0) => '.',
                (0, _) => '+',
                (_, 0) => 'o',
                _ => '#',
            });
            if got != want {
                wrong.push((x, y, want, got));
            }
        }
        map.push('\n');
    }
    if wrong.is_empty() {
        return Ok(stats);
    }
    let mut msg = format!(
        "{what}: {} pixels wrong\n('+' written outside, 'o' missed, '#' written twice or more)\n{map}",
        wrong.len()
    );
    for &(x, y, want, got) in wrong.iter().take(4) {
        let _ = writeln!(msg, "pixel ({x}, {y}): expected {want} writes, got {got}");
        let suspects: Vec<usize> = if got > 0 {
            writers[y * wu + x].clone()
        } else {
            near(mesh, x, y)
        };
        for &t in suspects.iter().take(6) {
            let v = mesh.tris[t].map(|k| mesh.points[k]);
            let _ = writeln!(
                msg,
                "  triangle {t}: {:?} (bits {:?})",
                v.map(|(a, b)| (a.to_num::<f64>(), b.to_num::<f64>())),
                v.map(|(a, b)| (a.to_bits(), b.to_bits()))
            );
        }
    }
    Err(msg)
}

/// The triangles whose bounding box holds pixel `(x, y)`'s center.
fn near(mesh: &Mesh, x: usize, y: usize) -> Vec<usize> {
    let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
    (0..mesh.tris.len())
        .filter(|&t| {
            let v = mesh.tris[t]
                .map(|k| mesh.points[k])
                .map(|(a, b)| (a.to_num::<f64>(), b.to_num::<f64>()));
            let (x0, x1) = (
                v.iter().map(|p| p.0).fold(f64::MAX, f64::min),
                v.iter().map(|p| p.0).fold(f64::MIN, f64::max),
            );
            let (y0, y1) = (
                v.iter().map(|p| p.1).fold(f64::MAX, f64::min),
                v.iter().map(|p| p.1).fold(f64::MIN, f64::max),
            );
            (x0..=x1).contains(&cx) && (y0..=y1).contains(&cy)
        })
        .collect()
}

/// Checks what the snapped triangles need to tile the snapped outline: none
/// is degenerate and their areas add up to the outline's (shoelace) area
/// (overlapping triangles inside the outline would add up to more). A failure
/// here is a bug of the test's mesh, not of the rasterizer.
fn tiles(mesh: &Mesh, snapped: &[Sub], outline: &[Sub]) -> Result<(), String> {
    let mut sum = 0;
    for (t, tri) in mesh.tris.iter().enumerate() {
        let a = area2(snapped[tri[0]], snapped[tri[1]], snapped[tri[2]]).abs();
        if a == 0 {
            return Err(format!("triangle {t} has no area"));
        }
        sum += a;
    }
    let shoelace: i64 = (0..outline.len())
        .map(|k| {
            let (a, b) = (outline[k], outline[(k + 1) % outline.len()]);
            a.0 * b.1 - a.1 * b.0
        })
        .sum();
    if sum != shoelace.abs() {
        return Err(format!(
            "triangle areas add to {sum}, the outline's is {}",
            shoelace.abs()
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_follows_the_top_left_rule() {
        // The square (0, 0)-(4, 4) in whole units: corners and edges follow
        // the moved point (p.x + e, p.y + e^2).
        let sq = [(0, 0), (4, 0), (4, 4), (0, 4)];
        let rev: Vec<Sub> = sq.iter().rev().copied().collect();
        for outline in [&sq[..], &rev[..]] {
            assert!(inside(outline, (0, 0))); // top-left corner: in
            assert!(inside(outline, (2, 0))); // top edge: in
            assert!(inside(outline, (0, 2))); // left edge: in
            assert!(!inside(outline, (4, 0))); // top-right corner: out
            assert!(!inside(outline, (4, 2))); // right edge: out
            assert!(!inside(outline, (2, 4))); // bottom edge: out
            assert!(!inside(outline, (0, 4))); // bottom-left corner: out
            assert!(inside(outline, (2, 2)));
            assert!(!inside(outline, (5, 2)));
            assert!(!inside(outline, (-1, 2)));
        }
        // A slanted edge x + y = 4 of the triangle (0, 0), (4, 0), (0, 4)
        // bounds it on the right: out; the same edge of (4, 0), (4, 4),
        // (0, 4) bounds that one on the left: in.
        assert!(!inside(&[(0, 0), (4, 0), (0, 4)], (2, 2)));
        assert!(inside(&[(4, 0), (4, 4), (0, 4)], (2, 2)));
    }
}
