//! The UV sphere, and the fixed-point steps every quadric here shares.
//!
//! # Formats and bounds (all quadrics)
//!
//! Lengths (radii, heights) are `I16F16` in (0, 2^14] ([`MAX_LENGTH`]); a
//! position is a length times a product of sines and cosines from
//! [`crate::num::sin_cos`] (`I2F30`, within 2 LSB of the exact value of the
//! angle), rounded half away from zero so that mirrored vertices are exact
//! mirrors. Angles are `j / n` of a turn rounded to the nearest `u32` angle
//! ([`crate::num::turn_fraction`]: exact for powers of two, at most 2^-33
//! turn off otherwise).
//!
//! - A sine or cosine is within `e = 2` LSB of `I2F30` of the exact value
//!   at the rounded angle, and within `e = 2 + pi/4` (2.79) LSB of the
//!   exact value at `j / n` (the angle's rounding, at most 2^-33 turn, adds
//!   `pi/4` LSB).
//! - A product of two sines or cosines (a normal component) is within
//!   `2 e + 1/2` LSB of `I2F30` of the product of the exact ones: 4.5 LSB
//!   at the rounded angles, 6.07 LSB at the exact `j / n`.
//! - A position is within `1/2 + L 2^16 e` LSB of `I16F16` of `L` times the
//!   exact unit value, `e` the unit value's error (2 x 2^-30 or 4.5 x 2^-30):
//!   for `L = 1`, about 0.5003 LSB; for `L = 2^14`, at most 5 LSB.
//!
//! Every product is `I16F16 x I2F30` (|raw| <= 2^30 each, so at most 2^60)
//! or `I2F30 x I2F30` (at most 2^60) in an `i64`, shifted right by 30: the
//! result is at most 2^30, an `I16F16` of at most 2^14 or an `I2F30` of at
//! most 1.

use fixed::types::{I16F16, I2F30};

use super::{Counts, MeshBuf, SurfaceError};
use crate::num::sin_cos_frac;

/// The largest radius, height or (for the torus) `major + minor`: 2^14, so
/// that every product with a unit value stays an `I16F16` below 2^15.
pub const MAX_LENGTH: I16F16 = I16F16::from_bits(1 << 30);

/// `round(a b / 2^30)`, half away from zero (so `-a` gives exactly minus the
/// result), for `|a|, |b| <= 2^30`: `|a b| <= 2^60` fits an `i64`, and the
/// result `|.| <= 2^30` fits an `i32`.
pub(super) fn mul30(a: i32, b: i32) -> i32 {
    let p = i64::from(a) * i64::from(b);
    let m = (p.unsigned_abs() + (1 << 29)) >> 30; // <= 2^30
    let m = m as i32;
    if p < 0 {
        -m
    } else {
        m
    }
}

/// A length times a unit value: `I16F16` (lengths at most 2^14, see
/// [`mul30`]).
pub(super) fn scale(len: I16F16, u: I2F30) -> I16F16 {
    I16F16::from_bits(mul30(len.to_bits(), u.to_bits()))
}

/// The product of two unit values.
pub(super) fn unit_mul(a: I2F30, b: I2F30) -> I2F30 {
    I2F30::from_bits(mul30(a.to_bits(), b.to_bits()))
}

/// `(sin, cos)` of `num / den` of a turn; `den` is a validated count
/// (at least 1), so the fallback (angle 0) is never taken.
pub(super) fn angle(num: u32, den: u32) -> (I2F30, I2F30) {
    sin_cos_frac(num, den).unwrap_or((I2F30::ZERO, I2F30::ONE))
}

/// `Ok` when `len` is in (0, [`MAX_LENGTH`]].
pub(super) fn length(len: I16F16, name: &'static str) -> Result<(), SurfaceError> {
    if len > I16F16::ZERO && len <= MAX_LENGTH {
        Ok(())
    } else {
        Err(SurfaceError::Parameter(name))
    }
}

/// Writes vertices and triangles in order into storage that
/// [`MeshBuf::check`] accepted (so every slot exists and every index fits a
/// `u16`); slots past the end are skipped, never indexed.
pub(super) struct Writer<'a> {
    out: MeshBuf<'a>,
    vertices: usize,
    triangles: usize,
}

impl<'a> Writer<'a> {
    /// A writer into `out`, after `out.check(needed)`.
    pub(super) fn new(out: MeshBuf<'a>, needed: Counts) -> Result<Self, SurfaceError> {
        out.check(needed)?;
        Ok(Self {
            out,
            vertices: 0,
            triangles: 0,
        })
    }

    /// Appends a vertex.
    pub(super) fn vertex(&mut self, p: [I16F16; 3], n: [I2F30; 3]) {
        if let Some(slot) = self.out.positions.get_mut(self.vertices) {
            *slot = p;
        }
        if let Some(slot) = self.out.normals.get_mut(self.vertices) {
            *slot = n;
        }
        self.vertices += 1;
    }

    /// Appends a triangle; the checked vertex count (at most
    /// [`crate::mesh::MAX_VERTICES`] = 2^16) makes every index fit a `u16`.
    pub(super) fn triangle(&mut self, t: [usize; 3]) {
        if let Some(slot) = self.out.indices.get_mut(self.triangles) {
            *slot = t.map(|k| k as u16);
        }
        self.triangles += 1;
    }

    /// What was written.
    pub(super) fn counts(&self) -> Counts {
        Counts {
            vertices: self.vertices,
            triangles: self.triangles,
        }
    }
}

/// The counts of [`uv_sphere`]: `2 + (stacks - 1) slices` vertices and
/// `2 (stacks - 1) slices` triangles (saturating, for parameters that
/// [`uv_sphere`] refuses).
pub const fn uv_sphere_counts(stacks: u16, slices: u16) -> Counts {
    let rings = (stacks as usize).saturating_sub(1);
    let ring_vertices = rings.saturating_mul(slices as usize);
    Counts {
        vertices: ring_vertices.saturating_add(2),
        triangles: ring_vertices.saturating_mul(2),
    }
}

/// A UV sphere of radius `radius` around the origin, `stacks` bands
/// (at least 2) and `slices` sectors (at least 3), into `out`.
///
/// Layout (the host tests' `f64` sphere has the same): vertex 0 is the north
/// pole `(0, r, 0)`, then `stacks - 1` rings of `slices` vertices from north
/// to south, ring `i` at polar angle `theta = i / (2 stacks)` of a turn,
/// vertex `j` at azimuth `phi = j / slices` of a turn from +z towards +x,
/// at `r (sin theta sin phi, cos theta, sin theta cos phi)`; then the south
/// pole. The seam and the poles are shared, so the mesh is closed.
/// Triangles: the north cap `[0, ring(1, j), ring(1, j + 1)]`, each band
/// `[a, c, d], [a, d, b]` with `a = ring(i, j)`, `b = ring(i, j + 1)`,
/// `c = ring(i + 1, j)`, `d = ring(i + 1, j + 1)`, the south cap
/// `[south, ring(s - 1, j + 1), ring(s - 1, j)]`, `j + 1` wrapping to 0.
/// Normals are the radius direction from the angles (each component within
/// 4.5 LSB of `I2F30`); positions are `radius` times the normals (within
/// `1/2 + r 2^16 x 4.5 x 2^-30` LSB of `I16F16`, see the module docs).
///
/// # Errors
///
/// [`SurfaceError::Parameter`] (`"radius"` outside (0, 2^14], `"stacks"`
/// below 2, `"slices"` below 3), then the errors of [`MeshBuf::check`];
/// nothing is written then.
///
/// ```
/// use fixel::fixed::types::{I16F16, I2F30};
/// use fixel::surface::{uv_sphere, uv_sphere_counts, MeshBuf};
///
/// const C: fixel::surface::Counts = uv_sphere_counts(4, 8);
/// let mut p = [[I16F16::ZERO; 3]; C.vertices];
/// let mut n = [[I2F30::ZERO; 3]; C.vertices];
/// let mut t = [[0u16; 3]; C.triangles];
/// let out = MeshBuf { positions: &mut p, normals: &mut n, indices: &mut t };
/// assert_eq!(uv_sphere(I16F16::from_num(2), 4, 8, out), Ok(C));
/// assert_eq!(p[0], [I16F16::ZERO, I16F16::from_num(2), I16F16::ZERO]);
/// // Ring 2 is the equator; its vertex 2 (a quarter turn) lies on +x.
/// assert_eq!(p[1 + 8 + 2], [I16F16::from_num(2), I16F16::ZERO, I16F16::ZERO]);
/// ```
pub fn uv_sphere(
    radius: I16F16,
    stacks: u16,
    slices: u16,
    out: MeshBuf<'_>,
) -> Result<Counts, SurfaceError> {
    length(radius, "radius")?;
    if stacks < 2 {
        return Err(SurfaceError::Parameter("stacks"));
    }
    if slices < 3 {
        return Err(SurfaceError::Parameter("slices"));
    }
    let mut w = Writer::new(out, uv_sphere_counts(stacks, slices))?;
    let (stacks_n, slices_n) = (usize::from(stacks), usize::from(slices));
    let (zero, one) = (I2F30::ZERO, I2F30::ONE);
    w.vertex([I16F16::ZERO, radius, I16F16::ZERO], [zero, one, zero]);
    for i in 1..u32::from(stacks) {
        let (st, ct) = angle(i, 2 * u32::from(stacks));
        for j in 0..u32::from(slices) {
            let (sp, cp) = angle(j, u32::from(slices));
            let n = [unit_mul(st, sp), ct, unit_mul(st, cp)];
            w.vertex(n.map(|c| scale(radius, c)), n);
        }
    }
    w.vertex([I16F16::ZERO, -radius, I16F16::ZERO], [zero, -one, zero]);

    let south = 1 + (stacks_n - 1) * slices_n;
    let ring = |i: usize, j: usize| 1 + (i - 1) * slices_n + j % slices_n;
    for j in 0..slices_n {
        w.triangle([0, ring(1, j), ring(1, j + 1)]);
    }
    for i in 1..stacks_n - 1 {
        for j in 0..slices_n {
            let (a, b) = (ring(i, j), ring(i, j + 1));
            let (c, d) = (ring(i + 1, j), ring(i + 1, j + 1));
            w.triangle([a, c, d]);
            w.triangle([a, d, b]);
        }
    }
    for j in 0..slices_n {
        w.triangle([south, ring(stacks_n - 1, j + 1), ring(stacks_n - 1, j)]);
    }
    Ok(w.counts())
}
