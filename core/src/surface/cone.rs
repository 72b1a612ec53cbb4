//! The right circular cone about the y axis, apex up.

use fixed::types::{I16F16, I2F30};

use super::cylinder::ring_height;
use super::sphere::{angle, length, scale, unit_mul, Writer};
use super::{Counts, MeshBuf, SurfaceError};
use crate::num::normalize;

/// The counts of [`cone`]: `2 slices` vertices (the base ring and one apex
/// vertex per slice) and `slices` triangles, plus with the base cap
/// `slices + 1` vertices and `slices` triangles (saturating).
pub const fn cone_counts(slices: u16, caps: bool) -> Counts {
    let n = slices as usize;
    if caps {
        Counts {
            vertices: 3 * n + 1,
            triangles: 2 * n,
        }
    } else {
        Counts {
            vertices: 2 * n,
            triangles: n,
        }
    }
}

/// A cone of base radius `radius` and height `height` about the y axis:
/// apex `(0, height/2, 0)`, base circle at `y = -height/2`, `slices` sectors
/// (at least 3), closed by the base disc when `caps`, into `out`.
///
/// Layout: the base ring, `slices` vertices at azimuth `phi = j / slices`
/// of a turn from +z towards +x, `(r sin phi, -h/2, r cos phi)`; then
/// `slices` apex vertices, all at `(0, h/2, 0)` bit for bit, apex `j` with
/// the normal at the slice's mid-azimuth `(j + 1/2) / slices` (a single
/// apex normal cannot be right for every slice; the mid-angle is the
/// lateral normal at the triangle's center line). Lateral normals are those
/// of the right circular cone, `(h sin phi, r, h cos phi) / sqrt(h^2 + r^2)`:
/// the slope's unit `(h, r) / sqrt(h^2 + r^2)` from
/// [`crate::num::normalize`] (2 LSB) times the azimuth's sine and cosine,
/// within 4.5 LSB of `I2F30`. Triangles `[apex(j), base(j), base(j + 1)]`.
/// With `caps`: the base center `(0, -h/2, 0)` and a rim with the base
/// ring's positions again (bit for bit) and the normal -y, triangles
/// `[center, rim(j + 1), rim(j)]`. The ends lie at `+-height/2` rounded half
/// away from zero.
///
/// # Errors
///
/// [`SurfaceError::Parameter`] (`"radius"` or `"height"` outside
/// (0, 2^14], `"slices"` below 3), then the errors of [`MeshBuf::check`];
/// nothing is written then.
pub fn cone(
    radius: I16F16,
    height: I16F16,
    slices: u16,
    caps: bool,
    out: MeshBuf<'_>,
) -> Result<Counts, SurfaceError> {
    length(radius, "radius")?;
    length(height, "height")?;
    if slices < 3 {
        return Err(SurfaceError::Parameter("slices"));
    }
    let mut w = Writer::new(out, cone_counts(slices, caps))?;
    let zero = I2F30::ZERO;
    let (top, bottom) = (ring_height(height, 0, 1), ring_height(height, 1, 1));
    // The slope's unit: (horizontal, vertical) = (h, r) / sqrt(h^2 + r^2).
    // Both are positive I16F16, so the norm is never 0.
    let slope = normalize([height, radius, I16F16::ZERO]).unwrap_or([zero, I2F30::ONE, zero]);
    let (out_h, out_v) = (slope[0], slope[1]);
    let sl = u32::from(slices);
    let base = |j: u32| {
        let (s, c) = angle(j, sl);
        [scale(radius, s), bottom, scale(radius, c)]
    };
    for j in 0..sl {
        let (s, c) = angle(j, sl);
        w.vertex(base(j), [unit_mul(out_h, s), out_v, unit_mul(out_h, c)]);
    }
    for j in 0..sl {
        // (j + 1/2) / slices = (2 j + 1) / (2 slices).
        let (s, c) = angle(2 * j + 1, 2 * sl);
        w.vertex(
            [I16F16::ZERO, top, I16F16::ZERO],
            [unit_mul(out_h, s), out_v, unit_mul(out_h, c)],
        );
    }
    if caps {
        w.vertex(
            [I16F16::ZERO, bottom, I16F16::ZERO],
            [zero, -I2F30::ONE, zero],
        );
        for j in 0..sl {
            w.vertex(base(j), [zero, -I2F30::ONE, zero]);
        }
    }
    let n = usize::from(slices);
    for j in 0..n {
        w.triangle([n + j, j, (j + 1) % n]);
    }
    if caps {
        let center = 2 * n;
        for j in 0..n {
            w.triangle([center, center + 1 + (j + 1) % n, center + 1 + j]);
        }
    }
    Ok(w.counts())
}
