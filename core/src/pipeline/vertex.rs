//! The vertex stage: model-view transform, normals to view space, Gouraud
//! intensities, clip-space position.

use fixed::types::{I16F16, I2F30};

use crate::camera::ClipMap;
use crate::geom::Affine;
use crate::num::{bit_length_i128, mul_i128_i32, normalize_wide};

/// A vertex after the vertex stage, with everything later stages
/// interpolate. Clipping makes new ones by interpolating every field
/// linearly in clip space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ClipVertex {
    /// Clip-space `[x, y, z, w]`, raw `I32F32`.
    pub clip: [i64; 4],
    /// View-space position, raw `I32F32`.
    pub view: [i64; 3],
    /// View-space normal, raw `I2F30`: unit at mesh vertices, an
    /// unnormalized interpolant at clipped ones (components in [-1, 1]).
    pub normal: [i32; 3],
    /// Gouraud: clamped intensities R, G, B in 8.8 of the 8-bit scale
    /// (`0..=65280`); zero for the other methods.
    pub intensity: [u16; 3],
}

/// `a + round((b - a) t 2^-32)` for `t` in `0..=2^32`.
fn lerp(a: i64, b: i64, t: i64) -> i64 {
    // |b - a| < 2^64 and t <= 2^32: the product is below 2^96; the result
    // lies between a and b, so it fits an i64.
    let d = i128::from(b) - i128::from(a);
    (i128::from(a) + ((d * i128::from(t) + (1 << 31)) >> 32)) as i64
}

impl ClipVertex {
    /// A vertex of a triangle that needs no clipping, as flat faces and
    /// Phong read it: the view-space position alone (clip space, normal
    /// and intensity zero).
    pub fn at_view(view: [i64; 3]) -> Self {
        Self {
            clip: [0; 4],
            view,
            normal: [0; 3],
            intensity: [0; 3],
        }
    }

    /// `self + t (other - self)` field by field, `t` in `0..=2^32` (a
    /// `U0F32`-scaled fraction, 2^32 = 1).
    pub fn lerp(&self, other: &Self, t: i64) -> Self {
        Self {
            clip: core::array::from_fn(|k| lerp(self.clip[k], other.clip[k], t)),
            view: core::array::from_fn(|k| lerp(self.view[k], other.view[k], t)),
            // Between two values in [-2^30, 2^30] and two in 0..=65280: the
            // results stay in those ranges.
            normal: core::array::from_fn(|k| {
                lerp(self.normal[k].into(), other.normal[k].into(), t) as i32
            }),
            intensity: core::array::from_fn(|k| {
                lerp(self.intensity[k].into(), other.intensity[k].into(), t) as u16
            }),
        }
    }
}

/// What the vertex stage computes for each mesh vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Needs {
    /// Position only (flat shading lights the face).
    Position,
    /// Position and unit normal (Phong).
    Normal,
    /// Position, normal and lit intensity (Gouraud).
    Intensity,
}

/// The transforms of one mesh in one frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Transforms {
    pub model_view: Affine,
    pub clip: ClipMap,
    /// The cofactor matrix of `V M`'s linear part (the inverse transpose
    /// up to a positive scale), shifted right by a common amount so every
    /// entry is below `2^94` and a row times an `I2F30` normal stays below
    /// `2^126` a term, `2^127` a sum.
    pub normal: [[i128; 3]; 3],
}

impl Transforms {
    pub fn new(model_view: Affine, clip: ClipMap) -> Self {
        let c = model_view.normal_matrix();
        let bits = bit_length_i128(c.as_flattened());
        let k = bits.saturating_sub(94);
        Self {
            model_view,
            clip,
            normal: c.map(|row| row.map(|e| e >> k)),
        }
    }

    /// Mesh position `p` to view and clip space (normal and intensity
    /// left zero), or `None` when a coordinate leaves `I32F32`.
    pub fn project(&self, p: [I16F16; 3]) -> Option<ClipVertex> {
        // I16F16 to I32F32 raw: 16 more fraction bits, below 2^47.
        let view = self.view(p)?;
        Some(ClipVertex {
            clip: self.clip.clip(view)?,
            view,
            normal: [0; 3],
            intensity: [0; 3],
        })
    }

    /// Mesh position `p` to view space, as [`Transforms::project`] makes it.
    pub fn view(&self, p: [I16F16; 3]) -> Option<[i64; 3]> {
        self.model_view.point16_raw(p.map(I16F16::to_bits))
    }

    /// The view-space unit normal from mesh normal `n` (zero for none, a
    /// zero normal or a singular transform: lit by the ambient term only).
    pub fn unit_normal(&self, n: Option<[I2F30; 3]>) -> [i32; 3] {
        let n = n.map(|n| n.map(I2F30::to_bits)).unwrap_or([0; 3]);
        // Entries below 2^94, components at most 2^30 in magnitude: each
        // product below 2^124, the sum below 2^126. Written out: an
        // iterator's sum is an out-of-line call per row on a Cortex-M0.
        let row = |r: &[i128; 3]| {
            mul_i128_i32(r[0], n[0]) + mul_i128_i32(r[1], n[1]) + mul_i128_i32(r[2], n[2])
        };
        let [r0, r1, r2] = &self.normal;
        let m = [row(r0), row(r1), row(r2)];
        normalize_wide(m).unwrap_or([0; 3])
    }

    /// The view-space unit normal of `v` from its mesh normal `n`, and its
    /// intensity by `model` (the illumination model at a unit normal and a
    /// view-space point) when `needs` says so.
    pub fn light(
        &self,
        v: &mut ClipVertex,
        n: Option<[I2F30; 3]>,
        needs: Needs,
        model: impl Fn([i32; 3], [i64; 3]) -> [u16; 3],
    ) {
        if needs == Needs::Position {
            return;
        }
        v.normal = self.unit_normal(n);
        if needs == Needs::Intensity {
            v.intensity = model(v.normal, v.view);
        }
    }
}

/// What Phong shading interpolates at a primitive's vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PhongVertex {
    /// View-space position, raw `I32F32`.
    pub view: [i64; 3],
    /// View-space normal, raw `I2F30`, as [`ClipVertex::normal`].
    pub normal: [i32; 3],
}

impl PhongVertex {
    pub fn of(v: &ClipVertex) -> Self {
        Self {
            view: v.view,
            normal: v.normal,
        }
    }
}
