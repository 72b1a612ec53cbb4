//! The primitive stage in clip space: clipping against the near plane and
//! the guard band (Sutherland–Hodgman). Trivial rejection is done on the
//! vertices' outcodes (see `corner.rs`).
//!
//! Every plane is `d(v) = a x + b y + c z + e w >= 0` with small integer
//! coefficients, so `d` is exact in `i128` for `I32F32` clip coordinates
//! (each term below `2^18 * 2^63 = 2^81`). A crossing point is made from
//! the inside vertex towards the outside one, `in + t (out - in)` with
//! `t = d_in / (d_in - d_out)` rounded to `2^-32`: it depends on the edge
//! alone, so two triangles sharing an edge get the same point bit for bit.

use heapless::Vec;

use super::vertex::ClipVertex;
use crate::num::mul_i64;

/// A clip-space half-space `[a, b, c, e] . (x, y, z, w) >= 0`.
pub(crate) type Plane = [i64; 4];

/// The most vertices a triangle clipped by five planes can have.
pub(crate) const MAX_POLY: usize = 8;

/// A convex polygon of clip-space vertices.
pub(crate) type Polygon = Vec<ClipVertex, MAX_POLY>;

/// The near plane `z + w >= 0` (`z_ndc >= -1`).
pub(crate) const NEAR: Plane = [0, 0, 1, 1];

/// `plane . clip`, exact.
pub(crate) fn distance(plane: &Plane, clip: &[i64; 4]) -> i128 {
    // Coefficients below 2^19 and coordinates below 2^63: each term is
    // below 2^82, the sum below 2^84.
    // The guard-band planes have two zero coefficients: skipped.
    (0..4)
        .filter(|&k| plane[k] != 0)
        .map(|k| mul_i64(plane[k], clip[k]))
        .sum()
}

/// The four guard-band planes of a `width x height` target with `s`
/// subpixel bits, in the order x min, x max, y min, y max (screen y, down).
///
/// Screen position in subpixel units is `X = K (x / w + 1)` with
/// `K = W 2^(s-1)`, and `Y = K_y (1 - y / w)`. The band is
/// `XL <= X <= XH` with `XL = (floor(W/2) - G) 2^s`,
/// `XH = (floor(W/2) + G) 2^s - 1`, `G = 2^(14-s)` (the same in y): the grid
/// values at the band's inner edges. Multiplied out by `w > 0` the planes
/// have integer coefficients below `2^19`.
pub(crate) fn guard_band_planes(width: u16, height: u16, s: u32) -> [Plane; 4] {
    let g = 1i64 << 14;
    let (w, h) = (i64::from(width), i64::from(height));
    let (kx, ky) = (w << (s - 1), h << (s - 1));
    let (cx, cy) = ((w / 2) << s, (h / 2) << s);
    let (xl, xh) = (cx - g, cx + g - 1);
    let (yl, yh) = (cy - g, cy + g - 1);
    [
        // K x + K w - XL w >= 0
        [kx, 0, 0, kx - xl],
        // XH w - K x - K w >= 0
        [-kx, 0, 0, xh - kx],
        // K_y w - K_y y - YL w >= 0
        [0, -ky, 0, ky - yl],
        // YH w - K_y w + K_y y >= 0
        [0, ky, 0, yh - ky],
    ]
}

/// `poly` clipped to `plane`, Sutherland–Hodgman from its first vertex:
/// for each edge `(a, b)` (the last closing to the first), `a` if inside,
/// then the crossing point if exactly one of `a`, `b` is inside.
pub(crate) fn clip_polygon(poly: &Polygon, plane: &Plane) -> Polygon {
    let mut out = Polygon::new();
    let n = poly.len();
    for k in 0..n {
        let (a, b) = (&poly[k], &poly[(k + 1) % n]);
        let (da, db) = (distance(plane, &a.clip), distance(plane, &b.clip));
        if da >= 0 {
            // A convex polygon cut by at most five planes has at most
            // 3 + 5 = 8 vertices: the push cannot fail.
            let _ = out.push(*a);
        }
        if (da >= 0) != (db >= 0) {
            let (inside, outside, d_in, d_out) = if da >= 0 {
                (a, b, da, db)
            } else {
                (b, a, db, da)
            };
            let _ = out.push(inside.lerp(outside, fraction(d_in, d_in - d_out)));
        }
    }
    out
}

/// `round(n 2^32 / d)` for `0 <= n < d`: the crossing parameter as a
/// `U0F32`-scaled integer in `0..=2^32`.
fn fraction(n: i128, d: i128) -> i64 {
    // n < d < 2^85, so n 2^33 < 2^118: no overflow. The quotient lies in
    // [0, 2^32].
    ((n << 33) + d).div_euclid(2 * d) as i64
}

/// A triangle that crosses the near plane or the guard band, clipped
/// against the near plane, then the guard band's x min, x max, y min,
/// y max planes (empty when nothing is left).
pub(crate) fn clip_polygon_to(tri: [ClipVertex; 3], planes: &[Plane; 4]) -> Polygon {
    let mut poly = Polygon::new();
    for v in tri {
        // Three vertices fit the capacity of eight.
        let _ = poly.push(v);
    }
    poly = clip_polygon(&poly, &NEAR);
    for plane in planes {
        if poly.is_empty() {
            break;
        }
        poly = clip_polygon(&poly, plane);
    }
    poly
}
