//! The primitive stage in clip space: trivial rejection, near-plane and
//! guard-band clipping (Sutherland–Hodgman), fan triangulation.

use glam::DVec4;

use super::vertex::ClipVertex;
use crate::oracle::Config;

/// A clip-space half-space `plane . clip >= 0` (points on it are inside).
pub type Plane = DVec4;

/// The six planes of the view volume: `-w <= x, y, z <= w`.
const VIEW_VOLUME: [Plane; 6] = [
    DVec4::new(1.0, 0.0, 0.0, 1.0),
    DVec4::new(-1.0, 0.0, 0.0, 1.0),
    DVec4::new(0.0, 1.0, 0.0, 1.0),
    DVec4::new(0.0, -1.0, 0.0, 1.0),
    DVec4::new(0.0, 0.0, 1.0, 1.0),
    DVec4::new(0.0, 0.0, -1.0, 1.0),
];

/// The near plane `z >= -w` (`z_ndc >= -1`).
pub const NEAR: Plane = DVec4::new(0.0, 0.0, 1.0, 1.0);

/// Whether all three vertices lie outside one plane of the view volume, so
/// the triangle shows nothing.
pub fn trivially_rejected(clip: [DVec4; 3]) -> bool {
    VIEW_VOLUME
        .iter()
        .any(|p| clip.iter().all(|c| p.dot(*c) < 0.0))
}

/// The four guard-band planes of `cfg`, in clip space, order x min, x max,
/// y min, y max (screen y, down).
///
/// They bound the screen to `cx - G <= x <= cx + G - 2^-S` and the same for
/// y with `cy`, where `G = 2^(14-S)`, `cx = floor(W/2)`, `cy = floor(H/2)`:
/// the grid values nearest the guard band's edges on its inside. A vertex
/// made on such a plane snaps onto it (the plane lies on the grid, far from
/// a rounding tie), so clipped triangles always pass the band's test; and
/// since `ceil(W/2) <= G` the planes lie outside every sample center, so
/// clipping against them changes no coverage.
pub fn guard_band_planes(cfg: &Config) -> [Plane; 4] {
    let g = f64::from(1u32 << (14 - cfg.subpixel_bits));
    let sub = 1.0 / f64::from(1u32 << cfg.subpixel_bits);
    let (w, h) = (f64::from(cfg.width), f64::from(cfg.height));
    let (cx, cy) = (f64::from(cfg.width / 2), f64::from(cfg.height / 2));
    // x_ndc = 2 x / W - 1 and y_ndc = 1 - 2 y / H for screen (x, y).
    let x_lo = 2.0 * (cx - g) / w - 1.0;
    let x_hi = 2.0 * (cx + g - sub) / w - 1.0;
    let y_ndc_hi = 1.0 - 2.0 * (cy - g) / h;
    let y_ndc_lo = 1.0 - 2.0 * (cy + g - sub) / h;
    [
        DVec4::new(1.0, 0.0, 0.0, -x_lo),
        DVec4::new(-1.0, 0.0, 0.0, x_hi),
        DVec4::new(0.0, -1.0, 0.0, y_ndc_hi),
        DVec4::new(0.0, 1.0, 0.0, -y_ndc_lo),
    ]
}

/// The polygon `poly` clipped to `plane . clip >= 0`, Sutherland–Hodgman:
/// for each edge `(a, b)` in order (the last closing to the first), emit `a`
/// if inside, then the intersection if exactly one of `a`, `b` is inside.
///
/// The intersection is computed from the inside vertex towards the outside
/// one, `in + t (out - in)` with `t = d_in / (d_in - d_out)`, every field
/// interpolated linearly in clip space. It depends only on the edge, not on
/// the direction it is walked, so two triangles sharing an edge get the
/// same new vertex bit for bit.
pub fn clip_polygon(poly: &[ClipVertex], plane: Plane) -> Vec<ClipVertex> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for (k, a) in poly.iter().enumerate() {
        let b = &poly[(k + 1) % poly.len()];
        let (da, db) = (plane.dot(a.clip), plane.dot(b.clip));
        if da >= 0.0 {
            out.push(*a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let (inside, outside, d_in, d_out) = if da >= 0.0 {
                (a, b, da, db)
            } else {
                (b, a, db, da)
            };
            out.push(inside.lerp(outside, d_in / (d_in - d_out)));
        }
    }
    out
}

/// A convex polygon as the fan `(p0, p_k, p_k+1)`, keeping its winding.
pub fn fan(poly: &[ClipVertex]) -> Vec<[ClipVertex; 3]> {
    (1..poly.len().saturating_sub(1))
        .map(|k| [poly[0], poly[k], poly[k + 1]])
        .collect()
}

/// A triangle through the primitive stage's clipping: nothing when
/// trivially rejected, else clipped against the near plane, then the guard
/// band's x min, x max, y min, y max planes, and fanned.
///
/// A triangle inside all five planes comes back unchanged; one crossing
/// only the near plane becomes at most two.
pub fn clip_triangle(tri: [ClipVertex; 3], cfg: &Config) -> Vec<[ClipVertex; 3]> {
    if trivially_rejected(tri.map(|v| v.clip)) {
        return Vec::new();
    }
    let mut poly = clip_polygon(&tri, NEAR);
    for plane in guard_band_planes(cfg) {
        if poly.is_empty() {
            break;
        }
        poly = clip_polygon(&poly, plane);
    }
    fan(&poly)
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;

    fn vertex(clip: DVec4) -> ClipVertex {
        ClipVertex {
            clip,
            view: DVec3::ZERO,
            normal: DVec3::ZERO,
            intensity: DVec3::ZERO,
        }
    }

    #[test]
    fn guard_band_planes_sit_on_the_band_edges() {
        // W = 33, H = 17, S = 4: cx = 16, cy = 8, G = 1024, grid 1/16.
        let cfg = Config {
            subpixel_bits: 4,
            width: 33,
            height: 17,
        };
        let [x_lo, x_hi, y_lo, y_hi] = guard_band_planes(&cfg);
        // A clip point with w = 2 on each plane, back on screen.
        let screen_x = |x_ndc: f64| (x_ndc + 1.0) / 2.0 * 33.0;
        let screen_y = |y_ndc: f64| (1.0 - y_ndc) / 2.0 * 17.0;
        let on = |p: Plane, axis: usize| {
            // Solve p . (v, w = 2) = 0 along `axis`, the other coordinates 0.
            let v = -2.0 * p.w / p[axis];
            v / 2.0
        };
        assert!((screen_x(on(x_lo, 0)) - (16.0 - 1024.0)).abs() < 1e-9);
        assert!((screen_x(on(x_hi, 0)) - (16.0 + 1024.0 - 0.0625)).abs() < 1e-9);
        assert!((screen_y(on(y_lo, 1)) - (8.0 - 1024.0)).abs() < 1e-9);
        assert!((screen_y(on(y_hi, 1)) - (8.0 + 1024.0 - 0.0625)).abs() < 1e-9);
        // The center of the screen is inside all four.
        let center = DVec4::new(0.0, 0.0, 0.0, 1.0);
        assert!([x_lo, x_hi, y_lo, y_hi].iter().all(|p| p.dot(center) > 0.0));
    }

    #[test]
    fn near_clipping_order_and_shared_intersections() {
        let near = |z: f64| vertex(DVec4::new(z, 0.0, z, 1.0));
        // Vertex 0 behind the near plane (z = -3 < -w): (I01, v1, v2, I20).
        let tri = [near(-3.0), near(1.0), near(0.0)];
        let poly = clip_polygon(&tri, NEAR);
        assert_eq!(poly.len(), 4);
        assert_eq!(poly[1], tri[1]);
        assert_eq!(poly[2], tri[2]);
        // d = z + 1: -2, 2, 1. I01 at t = 2 / 4 from v1, I20 at t = 1 / 3
        // from v2: both on z = -1.
        assert_eq!(poly[0].clip, DVec4::new(-1.0, 0.0, -1.0, 1.0));
        assert_eq!(poly[3].clip.z, -1.0);
        // Walking the edge the other way gives the same vertex.
        let back = clip_polygon(&[tri[0], tri[2], tri[1]], NEAR);
        assert!(back.contains(&poly[0]) && back.contains(&poly[3]));
        // Two vertices behind: one triangle; all behind: nothing.
        assert_eq!(
            clip_polygon(&[near(-3.0), near(-2.0), near(1.0)], NEAR).len(),
            3
        );
        assert!(clip_polygon(&[near(-3.0), near(-2.0), near(-4.0)], NEAR).is_empty());
        assert_eq!(fan(&poly).len(), 2);
    }
}
