//! The ring torus about the y axis.

use fixed::types::I16F16;

use super::sphere::{angle, length, scale, unit_mul, Writer, MAX_LENGTH};
use super::{Counts, MeshBuf, SurfaceError};

/// The counts of [`torus`]: `rings sides` vertices and `2 rings sides`
/// triangles (saturating).
pub const fn torus_counts(rings: u16, sides: u16) -> Counts {
    let v = (rings as usize).saturating_mul(sides as usize);
    Counts {
        vertices: v,
        triangles: v.saturating_mul(2),
    }
}

/// A torus about the y axis: the circle of radius `minor` in a plane
/// through the y axis, its center at distance `major` from the axis, swept
/// around the axis; `rings` positions of the circle (at least 3) and `sides`
/// vertices on each (at least 3), into `out`.
///
/// Layout: vertex `i sides + j` at azimuth `phi = i / rings` of a turn
/// (from +z towards +x) and tube angle `psi = j / sides` of a turn (from
/// the outer equator towards +y):
/// `((R + r cos psi) sin phi, r sin psi, (R + r cos psi) cos phi)`, normal
/// `(cos psi sin phi, sin psi, cos psi cos phi)` (analytic, within 4.5 LSB
/// of `I2F30`). Both seams are shared (`i` and `j` wrap), so the mesh is
/// closed. Triangles `[a, c, d], [a, d, b]` with `a = (i, j)`,
/// `b = (i, j + 1)`, `c = (i + 1, j)`, `d = (i + 1, j + 1)`. The distance
/// `R + r cos psi` is rounded to `I16F16` first, then scaled by the
/// azimuth: positions within `1 + (R + 2 r) 2^16 e` LSB of `I16F16`, `e`
/// a sine's error (see the sphere's module docs).
///
/// # Errors
///
/// [`SurfaceError::Parameter`]: `"minor"` outside (0, 2^14] or not below
/// `major` (a horn or spindle torus intersects itself), `"major"` with
/// `major + minor` above 2^14, `"rings"` or `"sides"` below 3; then the
/// errors of [`MeshBuf::check`]. Nothing is written then.
pub fn torus(
    major: I16F16,
    minor: I16F16,
    rings: u16,
    sides: u16,
    out: MeshBuf<'_>,
) -> Result<Counts, SurfaceError> {
    length(minor, "minor")?;
    if minor >= major {
        return Err(SurfaceError::Parameter("minor"));
    }
    // minor < major <= 2^14 when the first test fails, so the sum is below
    // 2^15 and fits an I16F16.
    if major > MAX_LENGTH || major + minor > MAX_LENGTH {
        return Err(SurfaceError::Parameter("major"));
    }
    if rings < 3 {
        return Err(SurfaceError::Parameter("rings"));
    }
    if sides < 3 {
        return Err(SurfaceError::Parameter("sides"));
    }
    let mut w = Writer::new(out, torus_counts(rings, sides))?;
    let (ri, si) = (u32::from(rings), u32::from(sides));
    for i in 0..ri {
        let (sp, cp) = angle(i, ri);
        for j in 0..si {
            let (ss, cs) = angle(j, si);
            // major - minor <= rho <= major + minor <= 2^14.
            let rho = major + scale(minor, cs);
            let p = [scale(rho, sp), scale(minor, ss), scale(rho, cp)];
            w.vertex(p, [unit_mul(cs, sp), ss, unit_mul(cs, cp)]);
        }
    }
    let (rn, sn) = (usize::from(rings), usize::from(sides));
    let v = |i: usize, j: usize| (i % rn) * sn + j % sn;
    for i in 0..rn {
        for j in 0..sn {
            let (a, b) = (v(i, j), v(i, j + 1));
            let (c, d) = (v(i + 1, j), v(i + 1, j + 1));
            w.triangle([a, c, d]);
            w.triangle([a, d, b]);
        }
    }
    Ok(w.counts())
}
