//! The vertex stage: model-view transform, normals to view space, Gouraud
//! intensities, clip-space position.

use fixed::types::{I16F16, I2F30};

use super::row::AffineRows;
use crate::camera::ClipMap;
use crate::geom::Affine;
use crate::num::{bit_length_i128, bit_length_i64, mul_i32, normalize_i64, shr_i64, ARMV6M};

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
    /// The normal matrix (the cofactors of `V M`'s linear part times the
    /// sign of its determinant, [`Affine::normal_matrix`]) rounded to a
    /// common scale at which the largest entry's magnitude lies in
    /// `[2^29, 2^30]`: each entry within `2^-30` of the largest, and a row
    /// times an `I2F30` normal or a 31-bit vector is below `2^63` (three
    /// products below `2^61`).
    normal: [[i32; 3]; 3],
    /// Whether `V M` reverses orientation (its determinant is negative).
    mirror: bool,
    /// The model-view in 32-bit words for the lighting point, where its
    /// translation fits them.
    rows: Option<AffineRows>,
}

impl Transforms {
    pub fn new(model_view: Affine, clip: ClipMap) -> Self {
        let (c, mirror) = model_view.normal_matrix();
        let bits = bit_length_i128(c.as_flattened());
        // Rounded to nearest at a scale 2^(30 - bits): a magnitude below
        // 2^bits becomes at most 2^30 (an i32). A zero matrix stays zero.
        let scale = |e: i128| -> i32 {
            if bits > 30 {
                let k = bits - 30;
                ((e + (1 << (k - 1))) >> k) as i32
            } else {
                (e << (30 - bits)) as i32
            }
        };
        Self {
            model_view,
            clip,
            normal: c.map(|row| row.map(scale)),
            mirror,
            rows: AffineRows::new(&model_view),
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

    /// The view-space point at which a vertex or face is lit, of raw mesh
    /// position `p`: by the 32-bit rows where the mesh has them (within
    /// `2^-28` of the linear part's bound, see [`AffineRows`]), else exactly as
    /// [`Transforms::view`]; `None` when a coordinate leaves `I32F32`.
    #[inline(always)]
    pub fn light_point(&self, p: &[i32; 3]) -> Option<[i64; 3]> {
        self.rows
            .as_ref()
            .and_then(|r| r.point(p))
            .or_else(|| self.model_view.point16_raw(*p))
    }

    /// The normal matrix times `v`, normalized: `I2F30` raw, zero for a
    /// zero result. Each `|v_j| <= 2^31`: products below `2^61`, sums below
    /// `2^63`.
    #[inline(always)]
    fn transform_normal(&self, v: [i32; 3], negate: bool) -> [i32; 3] {
        // Written out: an iterator's sum is an out-of-line call per row on
        // a Cortex-M0.
        let row = |r: &[i32; 3]| mul_i32(r[0], v[0]) + mul_i32(r[1], v[1]) + mul_i32(r[2], v[2]);
        let [r0, r1, r2] = &self.normal;
        let m = [row(r0), row(r1), row(r2)];
        // |m_i| < 2^63: the negation cannot overflow.
        let m = if negate { m.map(|c| -c) } else { m };
        normalize_i64(m).unwrap_or([0; 3])
    }

    /// The view-space unit normal from mesh normal `n` (zero for none, a
    /// zero normal or a singular transform: lit by the ambient term only).
    /// For a rotation with a uniform scale, within 5 LSB of `I2F30` of
    /// the exact direction: the matrix's rounding (half a unit an entry,
    /// the largest at least `2^29`) moves the product by at most `0.87
    /// 2^-29` of its length, 1.8 LSB, and [`normalize_i64`] adds its 3; a
    /// linear part of condition number `k` multiplies the 1.8 by `k`.
    #[inline(always)]
    pub fn unit_normal(&self, n: Option<[I2F30; 3]>) -> [i32; 3] {
        let n = n.map(|n| n.map(I2F30::to_bits)).unwrap_or([0; 3]);
        self.transform_normal(n, false)
    }

    /// The view-space unit normal of the face with raw mesh positions `p`
    /// (zero for a degenerate one): the normalized cross product of its
    /// view-space edges, `(L a) x (L b) = cof(L) (a x b)`, formed from the
    /// mesh edges. The edges are shifted right together until they fit an
    /// `i32` (no shift for vertices less than 32768 apart), their cross product
    /// (each term below `2^62`, exact) likewise to 31 bits: each a change
    /// below `2^-30` of the largest component, then as
    /// [`Transforms::unit_normal`].
    pub fn face_normal(&self, p: &[[i32; 3]; 3]) -> [i32; 3] {
        // Edges whose every component has a magnitude below 2^31 need no
        // shift (the wide path's shift is 0 for them): the common case,
        // in 32-bit words.
        let (q, r) = (p[1], p[2]);
        let d = |u: i32, v: i32| u.wrapping_sub(v);
        let (a, b) = (
            [d(q[0], p[0][0]), d(q[1], p[0][1]), d(q[2], p[0][2])],
            [d(r[0], p[0][0]), d(r[1], p[0][1]), d(r[2], p[0][2])],
        );
        // Every component p[k][j] and p[0][j] within ±2^30 (checked on the
        // six): each difference below 2^31 in magnitude, exact in i32.
        let small = |c: i32| c.unsigned_abs() < 1 << 30;
        let fits = p.iter().all(|v| small(v[0]) && small(v[1]) && small(v[2]));
        // On the M0, edges of components below 2^15 (a mesh's small faces:
        // the reference sphere's are below 2^14) are crossed in 32-bit
        // words, the shift below being 0 for them: the same normal, for
        // less (the M0's flat reference frame 76 K instructions cheaper;
        // where a 64-bit product is one instruction the test costs more
        // than it saves: x86-64 6.5 K, the M4F 1.3 K).
        let short = |e: &[i32; 3]| e.iter().all(|c| c.unsigned_abs() < 1 << 15);
        if ARMV6M && fits && short(&a) && short(&b) {
            return self.transform_normal(cross(&a, &b, |x, y| x * y), self.mirror);
        }
        let (a, b) = if fits { (a, b) } else { Self::wide_edges(p) };
        let c = cross(&a, &b, mul_i32);
        let k = bit_length_i64(&c).saturating_sub(31);
        self.transform_normal(c.map(|c| shr_i64(c, k) as i32), self.mirror)
    }

    /// The edges from `p[0]` to `p[1]` and `p[2]`, shifted right together
    /// until every component fits an `i32`: each edge is below `2^32` in
    /// magnitude, after the shift below `2^31`.
    #[inline(never)]
    fn wide_edges(p: &[[i32; 3]; 3]) -> ([i32; 3], [i32; 3]) {
        let edge = |k: usize| core::array::from_fn(|j| i64::from(p[k][j]) - i64::from(p[0][j]));
        let (a, b): ([i64; 3], [i64; 3]) = (edge(1), edge(2));
        let k = bit_length_i64(&[a[0], a[1], a[2], b[0], b[1], b[2]]).saturating_sub(31);
        // Shifts by words (`shr_i64`: a variable 64-bit shift is a library
        // call on the M0).
        (
            a.map(|c| shr_i64(c, k) as i32),
            b.map(|c| shr_i64(c, k) as i32),
        )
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
    /// Zero position and normal, to fill a primitive's vertices with.
    pub const ZERO: Self = Self {
        view: [0; 3],
        normal: [0; 3],
    };

    pub fn of(v: &ClipVertex) -> Self {
        Self {
            view: v.view,
            normal: v.normal,
        }
    }
}

/// `a x b` with the products formed by `mul`: `mul_i32` into `i64` for
/// any `i32` edges (each term below `2^62`); `i32` products for edges of
/// components below `2^15` in magnitude, each product then below `2^30`
/// and each difference below `2^31`, exact in 32-bit words (a `MULS` a
/// product on the M0, not a 64-bit one).
#[inline(always)]
fn cross<T: Copy + core::ops::Sub<Output = T>>(
    a: &[i32; 3],
    b: &[i32; 3],
    mul: impl Fn(i32, i32) -> T,
) -> [T; 3] {
    [
        mul(a[1], b[2]) - mul(a[2], b[1]),
        mul(a[2], b[0]) - mul(a[0], b[2]),
        mul(a[0], b[1]) - mul(a[1], b[0]),
    ]
}

#[cfg(test)]
mod tests {
    use fixed::types::{I16F16, I2F30, I32F32};

    use super::*;
    use crate::camera::{look_at, Projection};
    use crate::num::normalize_raw;
    use crate::test_rng::Rng;

    /// A random rotation (a camera's view from a random eye) times the
    /// uniform scale `scale` (a mirror for a negative one), moved by up to
    /// 8 units, then the view of another random eye.
    fn model_view(rng: &mut Rng, scale: I32F32) -> Affine {
        let mut eye = || [rng.unit(8), rng.unit(8), rng.unit(8) + I32F32::from_num(9)];
        let (e0, e1) = (eye(), eye());
        let up = [I32F32::ZERO, I32F32::ONE, I32F32::ZERO];
        let rotation = look_at(e0, [I32F32::ZERO; 3], up).unwrap();
        let view = look_at(e1, [I32F32::ZERO; 3], up).unwrap();
        rotation
            .then(&Affine::scale([scale; 3]))
            .unwrap()
            .then(&view)
            .unwrap()
    }

    fn transforms(mv: Affine) -> Transforms {
        let projection = Projection::Perspective {
            focal: I32F32::ONE,
            near: I32F32::ONE,
            far: I32F32::from_num(100),
        };
        Transforms::new(mv, projection.clip_map(64, 64).unwrap())
    }

    /// The linear part of `m` in `f64` (exact: 64-bit fixed-point values
    /// of at most 53 significant bits here, and rounding beyond is far
    /// below the bounds tested).
    fn linear(m: &Affine) -> [[f64; 3]; 3] {
        let r = m.rows();
        core::array::from_fn(|i| core::array::from_fn(|j| r[i][j].to_num::<f64>()))
    }

    fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    /// The largest component difference, in `I2F30` units, between unit
    /// normal `n` (raw `I2F30`) and the direction of `want`.
    fn error_lsb(n: [i32; 3], want: [f64; 3]) -> f64 {
        let len = want.iter().map(|c| c * c).sum::<f64>().sqrt();
        (0..3)
            .map(|k| (f64::from(n[k]) - want[k] / len * f64::from(1 << 30)).abs())
            .fold(0.0, f64::max)
    }

    fn random_scale(rng: &mut Rng) -> I32F32 {
        // 2^-3 ..= 2^3 times 1..2, either sign.
        let s =
            I32F32::from_bits((rng.unit(1).abs().to_bits() + (1 << 32)) << 3 >> (rng.next() % 7));
        if rng.next() % 2 == 0 {
            s
        } else {
            -s
        }
    }

    /// The lighting point by the 32-bit rows against the exact 64-bit
    /// transform, within the bound of [`AffineRows`]: `(3 max_j |p_j| + 1)
    /// sum_j |L_ij| 2^-46` (raw units of both), plus the final rounding.
    #[test]
    fn lighting_points_are_within_their_bound() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut exact = 0;
        for case in 0..300 {
            let s = random_scale(&mut rng);
            let tf = transforms(model_view(&mut rng, s));
            assert!(tf.rows.is_some(), "case {case}");
            let l = tf.model_view.rows().map(|r| r.map(I32F32::to_bits));
            for _ in 0..40 {
                // Up to 2^(31 - 16) = 32768 units, most far smaller.
                let p: [i32; 3] = core::array::from_fn(|_| {
                    let r = rng.next();
                    (r as i32) >> (r >> 59)
                });
                let Some(want) = tf.view(p.map(I16F16::from_bits)) else {
                    continue;
                };
                let got = tf.light_point(&p).unwrap();
                let m = p
                    .iter()
                    .map(|c| i128::from(c.unsigned_abs()))
                    .max()
                    .unwrap();
                for i in 0..3 {
                    let sum: i128 = l[i][..3].iter().map(|e| i128::from(e.unsigned_abs())).sum();
                    let bound = (((3 * m + 1) * sum) >> 46) + 1;
                    let d = i128::from(got[i]) - i128::from(want[i]);
                    assert!(d.abs() <= bound, "case {case} {p:?} row {i}: {d} > {bound}");
                    exact += usize::from(d == 0);
                }
            }
        }
        // Not vacuous: most coordinates differ from the exact ones by a few
        // units, some not at all.
        assert!(exact > 100, "{exact}");
    }

    /// Vertex normals through the 32-bit normal matrix against the inverse
    /// transpose in `f64`: rotations with a uniform scale (mirrors too),
    /// within 5 LSB of `I2F30` (the matrix's rounding 1.8, the
    /// normalization 3).
    #[test]
    fn vertex_normals_are_within_five_lsb() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        let mut worst: f64 = 0.0;
        for _ in 0..300 {
            let s = random_scale(&mut rng);
            let tf = transforms(model_view(&mut rng, s));
            let a = linear(&tf.model_view);
            // M^-T n is the cofactor matrix times n over det(M).
            let det = (0..3).map(|j| a[0][j] * cross(a[1], a[2])[j]).sum::<f64>();
            let cof = |i: usize| cross(a[(i + 1) % 3], a[(i + 2) % 3]);
            for _ in 0..20 {
                let v = [0; 3].map(|_: i32| (rng.next() as i32) >> 2);
                let Some(n) = normalize_raw(v) else { continue };
                let nf = n.map(f64::from);
                let want: [f64; 3] =
                    core::array::from_fn(|i| (0..3).map(|j| cof(i)[j] * nf[j]).sum::<f64>() / det);
                let got = tf.unit_normal(Some(n.map(I2F30::from_bits)));
                worst = worst.max(error_lsb(got, want));
            }
        }
        assert!(worst <= 5.0, "{worst}");
        assert!(worst > 0.0);
    }

    /// Face normals from the mesh edges against the cross product of the
    /// view-space edges in `f64`, within 7 LSB of `I2F30` (the cross
    /// product's narrowing 1.8 more than a vertex normal's); degenerate
    /// faces get none.
    #[test]
    fn face_normals_are_the_view_space_cross_product() {
        let mut rng = Rng(0x6a09_e667_f3bc_c908);
        let mut worst: f64 = 0.0;
        for _ in 0..300 {
            let s = random_scale(&mut rng);
            let tf = transforms(model_view(&mut rng, s));
            let a = linear(&tf.model_view);
            for _ in 0..20 {
                // Within 4 units of the model's origin, edges of any size.
                let shift = 13 + rng.next() % 19;
                let p: [[i32; 3]; 3] = core::array::from_fn(|_| {
                    core::array::from_fn(|_| (rng.next() as i32) >> shift)
                });
                let view = |k: usize| -> [f64; 3] {
                    core::array::from_fn(|i| {
                        (0..3).map(|j| a[i][j] * f64::from(p[k][j])).sum::<f64>()
                    })
                };
                let (v0, v1, v2) = (view(0), view(1), view(2));
                let e = |u: [f64; 3]| [u[0] - v0[0], u[1] - v0[1], u[2] - v0[2]];
                let want = cross(e(v1), e(v2));
                let got = tf.face_normal(&p);
                if want.iter().all(|&c| c == 0.0) {
                    assert_eq!(got, [0; 3]);
                    continue;
                }
                worst = worst.max(error_lsb(got, want));
            }
            assert_eq!(tf.face_normal(&[[7, -3, 5]; 3]), [0; 3]);
        }
        assert!(worst <= 7.0, "{worst}");
        assert!(worst > 0.0);
    }

    /// Faces of edges below `2^15`, whose cross product the M0 forms in
    /// 32-bit words ([`cross`] of `i32` products, exact here too): the normal of the
    /// exact cross product, as the 64-bit path (which shifts nothing for
    /// it) makes it, up to the largest edges.
    #[test]
    fn short_edges_give_the_exact_cross_product() {
        let mut rng = Rng(0x510e_527f_ade6_82d1);
        for case in 0..20_000 {
            let scale = random_scale(&mut rng);
            let tf = transforms(model_view(&mut rng, scale));
            let p0: [i32; 3] = core::array::from_fn(|_| (rng.next() as i32) >> 4);
            // Edges up to 2^15 - 1 a component, the largest in some cases.
            let mut edge = || -> [i32; 3] {
                core::array::from_fn(|_| {
                    let r = rng.next();
                    let c = if r % 8 == 0 {
                        (1 << 15) - 1
                    } else {
                        ((r >> 8) % (1 << 15)) as i32
                    };
                    if r & 16 == 0 {
                        c
                    } else {
                        -c
                    }
                })
            };
            let (a, b) = (edge(), edge());
            let p = [
                p0,
                core::array::from_fn(|j| p0[j] + a[j]),
                core::array::from_fn(|j| p0[j] + b[j]),
            ];
            let m = |x: i32, y: i32| i64::from(x) * i64::from(y);
            let c = [
                m(a[1], b[2]) - m(a[2], b[1]),
                m(a[2], b[0]) - m(a[0], b[2]),
                m(a[0], b[1]) - m(a[1], b[0]),
            ];
            let c = c.map(|c| i32::try_from(c).expect("below 2^31"));
            assert_eq!(
                super::cross(&a, &b, |x, y| x * y),
                c,
                "case {case}: {a:?} x {b:?}"
            );
            assert_eq!(
                tf.face_normal(&p),
                tf.transform_normal(c, tf.mirror),
                "case {case}: {p:?}"
            );
        }
    }
}
