//! The cylinder about the y axis, open or closed by two caps.

use fixed::types::{I16F16, I2F30};

use super::sphere::{angle, length, scale, Writer};
use super::{Counts, MeshBuf, SurfaceError};
use crate::num::turn_fraction;

/// The counts of [`cylinder`]: `(stacks + 1) slices` lateral vertices and
/// `2 stacks slices` lateral triangles, plus with caps `2 (slices + 1)`
/// vertices and `2 slices` triangles (saturating, for parameters that
/// [`cylinder`] refuses).
pub const fn cylinder_counts(slices: u16, stacks: u16, caps: bool) -> Counts {
    let slices = slices as usize;
    let lateral = (stacks as usize).saturating_add(1).saturating_mul(slices);
    let tris = (stacks as usize).saturating_mul(slices).saturating_mul(2);
    if caps {
        Counts {
            vertices: lateral.saturating_add(2 * (slices + 1)),
            triangles: tris.saturating_add(2 * slices),
        }
    } else {
        Counts {
            vertices: lateral,
            triangles: tris,
        }
    }
}

/// The height of ring `k` of `stacks` (from the top, `k = 0`, to the
/// bottom): `h (stacks - 2 k) / (2 stacks)`, so `+-h/2` at the ends (rounded
/// half away from zero) and exactly mirrored (`y(stacks - k) = -y(k)`).
/// The fraction `|stacks - 2 k| / (2 stacks) <= 1/2` is a `u32` angle (in
/// units of 2^-32) at most 2^31, so `h x fraction` is below
/// 2^30 x 2^31 = 2^61, an `i64`.
pub(super) fn ring_height(height: I16F16, k: u32, stacks: u32) -> I16F16 {
    let (num, neg) = if 2 * k <= stacks {
        (stacks - 2 * k, false)
    } else {
        (2 * k - stacks, true)
    };
    // At most a half turn: no wrap-around to 0.
    let f = turn_fraction(num, 2 * stacks).unwrap_or(0);
    let p = i64::from(height.to_bits()) * i64::from(f);
    // Half away from zero; |p| / 2^32 <= 2^29 fits an i32.
    let m = ((p.unsigned_abs() + (1 << 31)) >> 32) as i32;
    I16F16::from_bits(if neg { -m } else { m })
}

/// A cylinder of radius `radius` about the y axis, from `y = -height/2` to
/// `height/2`, `slices` sectors (at least 3) and `stacks` bands (at least
/// 1), closed by two caps when `caps`, into `out`.
///
/// Layout: `stacks + 1` rings of `slices` vertices from the top (`k = 0`,
/// `y = height/2`) to the bottom, ring `k` at `y = height (1/2 - k/stacks)`,
/// vertex `j` at azimuth `j / slices` of a turn from +z towards +x:
/// `(r sin phi, y, r cos phi)`, normal `(sin phi, 0, cos phi)`
/// (horizontal). Triangles `[a, c, d], [a, d, b]` between rings `k` and
/// `k + 1` (`a, b` on ring `k` at `j, j + 1`; `c, d` below them). With caps:
/// the top cap's center `(0, h/2, 0)` then its rim (the top ring's positions
/// again, bit for bit, with the normal +y), then the bottom cap's center and
/// rim (normal -y); triangles `[center, rim(j), rim(j + 1)]` on top and
/// `[center, rim(j + 1), rim(j)]` below. The ends lie at `+-height/2`
/// rounded half away from zero. Bounds: see the module docs of the sphere
/// (positions within `1/2 + r 2^16 x 2 x 2^-30` LSB, lateral normals within
/// 2 LSB of `I2F30`, the cap normals exact).
///
/// # Errors
///
/// [`SurfaceError::Parameter`] (`"radius"` or `"height"` outside
/// (0, 2^14], `"slices"` below 3, `"stacks"` below 1), then the errors of
/// [`MeshBuf::check`]; nothing is written then.
pub fn cylinder(
    radius: I16F16,
    height: I16F16,
    slices: u16,
    stacks: u16,
    caps: bool,
    out: MeshBuf<'_>,
) -> Result<Counts, SurfaceError> {
    length(radius, "radius")?;
    length(height, "height")?;
    if slices < 3 {
        return Err(SurfaceError::Parameter("slices"));
    }
    if stacks < 1 {
        return Err(SurfaceError::Parameter("stacks"));
    }
    let mut w = Writer::new(out, cylinder_counts(slices, stacks, caps))?;
    let (zero, one) = (I2F30::ZERO, I2F30::ONE);
    let n = usize::from(slices);
    let rim = |w: &mut Writer<'_>, y: I16F16, normal: Option<I2F30>| {
        for j in 0..u32::from(slices) {
            let (s, c) = angle(j, u32::from(slices));
            let p = [scale(radius, s), y, scale(radius, c)];
            match normal {
                Some(ny) => w.vertex(p, [zero, ny, zero]),
                None => w.vertex(p, [s, zero, c]),
            }
        }
    };
    for k in 0..=u32::from(stacks) {
        rim(&mut w, ring_height(height, k, u32::from(stacks)), None);
    }
    let (top, bottom) = (
        ring_height(height, 0, u32::from(stacks)),
        ring_height(height, u32::from(stacks), u32::from(stacks)),
    );
    if caps {
        w.vertex([I16F16::ZERO, top, I16F16::ZERO], [zero, one, zero]);
        rim(&mut w, top, Some(one));
        w.vertex([I16F16::ZERO, bottom, I16F16::ZERO], [zero, -one, zero]);
        rim(&mut w, bottom, Some(-one));
    }

    let ring = |k: usize, j: usize| k * n + j % n;
    for k in 0..usize::from(stacks) {
        for j in 0..n {
            let (a, b) = (ring(k, j), ring(k, j + 1));
            let (c, d) = (ring(k + 1, j), ring(k + 1, j + 1));
            w.triangle([a, c, d]);
            w.triangle([a, d, b]);
        }
    }
    if caps {
        let top_center = (usize::from(stacks) + 1) * n;
        let bottom_center = top_center + n + 1;
        let rim = |center: usize, j: usize| center + 1 + j % n;
        for j in 0..n {
            w.triangle([top_center, rim(top_center, j), rim(top_center, j + 1)]);
        }
        for j in 0..n {
            w.triangle([
                bottom_center,
                rim(bottom_center, j + 1),
                rim(bottom_center, j),
            ]);
        }
    }
    Ok(w.counts())
}
