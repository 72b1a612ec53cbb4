//! Points, vectors and affine transforms of 3D space in fixed point.
//!
//! # Formats
//!
//! Model, world and view coordinates and every matrix entry are `I32F32`:
//! range `-2^31 ..< 2^31`, resolution `2^-32`. The 32 fraction bits matter
//! most for depth: near the near plane `n` the 16-bit Z changes by one unit
//! when the view-space depth changes by about `n / 65535`, so a scene with
//! `n = 1/16` needs view-space depth to about `2^-20`, and composed
//! transforms lose a few bits each. Every product of two `I32F32` values is
//! formed exactly in `i128` (below `2^126`) and rounded once to the nearest
//! `2^-32`, ties towards +infinity; sums of three or four such products stay
//! below `2^128` before the rounding. A result outside `I32F32` is `None`,
//! never wrapped.

use fixed::types::I32F32;

use crate::num::{bit_length_i128, mul_i32, mul_i64, mul_i64_i32, mul_u32_i32};

/// A point or vector: `[x, y, z]`.
pub type Vec3 = [I32F32; 3];

/// `round(p / 2^32)` of an exact `i128` sum of products of raw `I32F32`
/// values, or `None` outside `i64`.
pub(crate) fn round_raw(p: i128) -> Option<i64> {
    // |p| < 2^127 - 2^31 for every sum formed here (at most four products
    // below 2^126 plus a term below 2^95): the half cannot overflow.
    i64::try_from((p + (1 << 31)) >> 32).ok()
}

/// The cross product `a x b` of two raw triples, exact.
///
/// Each product of two `i64` is below `2^126` in magnitude, each difference
/// below `2^127`: no overflow.
pub(crate) fn cross_raw(a: [i64; 3], b: [i64; 3]) -> [i128; 3] {
    let m = mul_i64;
    [
        m(a[1], b[2]) - m(a[2], b[1]),
        m(a[2], b[0]) - m(a[0], b[2]),
        m(a[0], b[1]) - m(a[1], b[0]),
    ]
}

/// The raw bits of a [`Vec3`].
pub(crate) fn raw(v: Vec3) -> [i64; 3] {
    v.map(I32F32::to_bits)
}

/// An affine transform `p -> L p + t` of 3D points, as three rows
/// `[L_i0, L_i1, L_i2, t_i]` of `I32F32` entries.
///
/// Rows are what a transform's user writes down: a rotation's rows are the
/// new axes, a scale the diagonal, a translation the last column. Composing
/// and applying round every entry to `2^-32` once (see the module docs).
///
/// ```
/// use fixel::fixed::types::I32F32;
/// use fixel::geom::Affine;
///
/// let v = |x: i32, y: i32, z: i32| [x, y, z].map(I32F32::from_num);
/// let move_x = Affine::translation(v(3, 0, 0));
/// let double = Affine::scale(v(2, 2, 2));
/// // First double, then move: (1, 2, 3) -> (2, 4, 6) -> (5, 4, 6).
/// let t = double.then(&move_x).unwrap();
/// assert_eq!(t.point(v(1, 2, 3)), Some(v(5, 4, 6)));
/// // Vectors are not moved.
/// assert_eq!(t.vector(v(1, 2, 3)), Some(v(2, 4, 6)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Affine {
    rows: [[I32F32; 4]; 3],
}

impl Default for Affine {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Affine {
    /// The identity.
    pub const IDENTITY: Self = {
        let (o, z) = (I32F32::ONE, I32F32::ZERO);
        Self {
            rows: [[o, z, z, z], [z, o, z, z], [z, z, o, z]],
        }
    };

    /// The transform with these rows `[L_i0, L_i1, L_i2, t_i]`.
    pub const fn from_rows(rows: [[I32F32; 4]; 3]) -> Self {
        Self { rows }
    }

    /// The rows.
    pub const fn rows(&self) -> [[I32F32; 4]; 3] {
        self.rows
    }

    /// The translation by `t`.
    pub const fn translation(t: Vec3) -> Self {
        let mut a = Self::IDENTITY;
        a.rows[0][3] = t[0];
        a.rows[1][3] = t[1];
        a.rows[2][3] = t[2];
        a
    }

    /// The scale by `s` along the axes.
    pub const fn scale(s: Vec3) -> Self {
        let z = I32F32::ZERO;
        Self {
            rows: [[s[0], z, z, z], [z, s[1], z, z], [z, z, s[2], z]],
        }
    }

    /// Raw entries: row `i`, column `j`.
    fn at(&self, i: usize, j: usize) -> i64 {
        self.rows[i][j].to_bits()
    }

    /// The linear part applied to raw `v`, plus `t_i * 2^32` when `point`,
    /// rounded; `None` when a result leaves `I32F32`.
    fn apply(&self, v: [i64; 3], point: bool) -> Option<[i64; 3]> {
        let mut out = [0; 3];
        for (i, o) in out.iter_mut().enumerate() {
            // Each product is below 2^126, but three of them and the
            // translation may not fit i128: the sum is checked.
            let mut s: i128 = 0;
            for (j, &c) in v.iter().enumerate() {
                s = s.checked_add(mul_i64(self.at(i, j), c))?;
            }
            if point {
                s = s.checked_add(i128::from(self.at(i, 3)) << 32)?;
            }
            *o = round_raw(s)?;
        }
        Some(out)
    }

    /// `L p + t`, or `None` when a coordinate leaves `I32F32`.
    pub fn point(&self, p: Vec3) -> Option<Vec3> {
        self.apply(raw(p), true).map(|r| r.map(I32F32::from_bits))
    }

    /// `L v`, or `None` when a coordinate leaves `I32F32`.
    pub fn vector(&self, v: Vec3) -> Option<Vec3> {
        self.apply(raw(v), false).map(|r| r.map(I32F32::from_bits))
    }

    /// Raw form of [`Affine::point`] for a point given as raw `I16F16`
    /// (`p_j 2^-16`), raw `I32F32` out: the same integers as `point` of the
    /// point widened to `I32F32` (`p_j 2^16`), whose sum `sum_j e_j (p_j
    /// 2^16) + t 2^32` is `2^16 (sum_j e_j p_j + t 2^16)`: coordinate `i`
    /// is `t_i + round(sum_j e_ij p_j 2^-16)` (ties towards +infinity), or
    /// `None` outside `i64`, as `point`'s checked sums.
    pub(crate) fn point16_raw(&self, p: [i32; 3]) -> Option<[i64; 3]> {
        Some([
            self.row16_raw(0, &p)?,
            self.row16_raw(1, &p)?,
            self.row16_raw(2, &p)?,
        ])
    }

    /// Coordinate `i` of [`Affine::point16_raw`]: on 32-bit targets in
    /// 64-bit words ([`Affine::row16_words`]), or for sums that leave them
    /// exactly in `i128` ([`Affine::row16_wide`]); on 64-bit hosts, where
    /// an `i64 x i32 -> i128` product is two native multiplies, in `i128`.
    /// The same integer either way (tested on the host).
    #[inline(always)]
    pub(crate) fn row16_raw(&self, i: usize, p: &[i32; 3]) -> Option<i64> {
        #[cfg(target_pointer_width = "64")]
        {
            self.row16_wide(i, p)
        }
        #[cfg(not(target_pointer_width = "64"))]
        {
            self.row16_words(i, p).or_else(|| self.row16_wide(i, p))
        }
    }

    /// [`Affine::row16_raw`] in `i128`: each `e_j p_j` below `2^94`, the
    /// sum and the translation below `2^97`, times `2^16` below `2^113`:
    /// no overflow. Inlined on 64-bit hosts only: on the 32-bit targets it
    /// is the rare fallback, one copy in flash.
    #[cfg_attr(target_pointer_width = "64", inline(always))]
    #[cfg_attr(not(target_pointer_width = "64"), inline(never))]
    fn row16_wide(&self, i: usize, p: &[i32; 3]) -> Option<i64> {
        let mut s = i128::from(self.at(i, 3)) << 16;
        for (j, &c) in p.iter().enumerate() {
            s += mul_i64_i32(self.at(i, j), c);
        }
        round_raw(s << 16)
    }

    /// [`Affine::row16_raw`] from `i32 x i32 -> i64` products, `None` when
    /// a partial sum leaves `i64` (then the `i128` form decides). With
    /// each entry `e_j = h_j 2^32 + l_j` (`h_j` its signed high word, `l_j`
    /// its unsigned low one) and `b_j = l_j p_j` (`|b_j| < 2^63`) split as
    /// `(b_j >> 16) 2^16 + (b_j mod 2^16)`:
    ///
    /// ```text
    /// sum_j e_j p_j = 2^32 sum_j h_j p_j + 2^16 sum_j (b_j >> 16) + sum_j (b_j mod 2^16)
    /// ```
    ///
    /// so its rounding by `2^-16` is `2^16 sum_j h_j p_j + sum_j (b_j >>
    /// 16) + floor((sum_j (b_j mod 2^16) + 2^15) 2^-16)`. Each `h_j p_j`
    /// is below `2^62`, each `b_j >> 16` below `2^47`, the remainders' sum
    /// below `3 2^16`: only the sum of the high products, its scaling and
    /// the last two additions can leave `i64`, and they are checked. With
    /// `|h_j| <= |e_j| 2^-32 + 1`, none does when `sum_j |e_j| 2^15 + 3
    /// 2^47 + |t| < 2^63`.
    #[cfg_attr(target_pointer_width = "64", allow(dead_code))]
    #[inline(always)]
    fn row16_words(&self, i: usize, p: &[i32; 3]) -> Option<i64> {
        let (mut high, mut low, mut rest) = (0i64, 0i64, 0i64);
        for (j, &c) in p.iter().enumerate() {
            let e = self.at(i, j);
            high = high.checked_add(mul_i32((e >> 32) as i32, c))?;
            let b = mul_u32_i32(e as u32, c);
            low += b >> 16;
            rest += b & 0xffff;
        }
        // |high| < 2^47: |high 2^16| < 2^63 (a test and a shift: a checked
        // product is a call of `__aeabi_lmul` on the M0).
        if high.unsigned_abs() >= 1 << 47 {
            return None;
        }
        (high << 16)
            .checked_add(low + ((rest + (1 << 15)) >> 16))?
            .checked_add(self.at(i, 3))
    }

    /// `after ∘ self`: first `self`, then `after`. `None` when an entry
    /// leaves `I32F32`.
    pub fn then(&self, after: &Affine) -> Option<Affine> {
        let mut rows = [[I32F32::ZERO; 4]; 3];
        for (i, row) in rows.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                let mut s: i128 = 0;
                for k in 0..3 {
                    s = s.checked_add(mul_i64(after.at(i, k), self.at(k, j)))?;
                }
                if j == 3 {
                    s = s.checked_add(i128::from(after.at(i, 3)) << 32)?;
                }
                *e = I32F32::from_bits(round_raw(s)?);
            }
        }
        Some(Affine { rows })
    }

    /// The cofactor matrix of the linear part, times the sign of its
    /// determinant: the inverse transpose up to a positive scale, which is
    /// what normals need (they are renormalized after the transform). Raw
    /// entries with 64 fraction bits, exact (each a difference of two
    /// products below `2^126`). All zero for a singular linear part.
    /// Beside it, whether the determinant is negative (a mirror): the
    /// cross product of two transformed edges is the cofactor matrix
    /// itself times theirs, the normal matrix negated for a mirror.
    pub(crate) fn normal_matrix(&self) -> ([[i128; 3]; 3], bool) {
        let a = |i: usize, j: usize| i128::from(self.at(i, j));
        let mut c = [[0i128; 3]; 3];
        for (i, row) in c.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
                let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
                *e = a(i1, j1) * a(i2, j2) - a(i1, j2) * a(i2, j1);
            }
        }
        // det = sum_j a(0, j) c(0, j); its sign only. Both factors are
        // shifted down to at most 62 significant bits, so each product is
        // below 2^124 and the sum below 2^126; the relative error, 2^-61,
        // only matters for a linear part singular to that precision, which
        // gets the positive sign.
        let width = |x: &[i128]| bit_length_i128(x).saturating_sub(62);
        let row0 = [a(0, 0), a(0, 1), a(0, 2)];
        let (sa, sc) = (width(&row0), width(&c[0]));
        let det: i128 = (0..3).map(|j| (row0[j] >> sa) * (c[0][j] >> sc)).sum();
        // Negated in place for a negative determinant (no second matrix of
        // i128 on the stack: this runs deep in a frame's setup).
        if det < 0 {
            for e in c.as_flattened_mut() {
                *e = -*e;
            }
        }
        (c, det < 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: i32, y: i32, z: i32) -> Vec3 {
        [x, y, z].map(I32F32::from_num)
    }

    #[test]
    fn composition_applies_self_first() {
        let t = Affine::translation(v(1, 2, 3));
        let s = Affine::scale(v(2, 3, 4));
        // Scale then move, and move then scale.
        assert_eq!(s.then(&t).unwrap().point(v(1, 1, 1)), Some(v(3, 5, 7)));
        assert_eq!(t.then(&s).unwrap().point(v(1, 1, 1)), Some(v(4, 9, 16)));
        assert_eq!(Affine::IDENTITY.then(&t), Some(t));
        assert_eq!(Affine::default(), Affine::IDENTITY);
    }

    /// Mesh points through `point16_raw` are `point`'s, bit for bit,
    /// and `None` where it is: entries of every size and sign, points of
    /// every magnitude, results inside and outside `I32F32`.
    #[test]
    fn sixteen_bit_points_transform_as_wide_ones() {
        let mut rng = crate::test_rng::Rng(0x9e37_79b9_7f4a_7c15);
        let mut next = move || rng.next();
        for _ in 0..20_000 {
            let mut rows = [[I32F32::ZERO; 4]; 3];
            for e in rows.iter_mut().flatten() {
                let r = next();
                *e = I32F32::from_bits((r as i64) >> (r >> 58));
            }
            let m = Affine { rows };
            let r = next();
            let p = [r as i32, (r >> 32) as i32, next() as i32].map(|c| c >> (r % 31));
            let wide = p.map(|c| i64::from(c) << 16);
            assert_eq!(m.point16_raw(p), m.apply(wide, true), "{m:?} {p:?}");
        }
    }

    /// The 64-bit words give the `i128` form's integer wherever they
    /// give one, and always for rows with `sum_j |e_j| 2^15 + 3 2^47 +
    /// |t| < 2^63`: at the ends of every range, where a partial sum can
    /// leave `i64` while the result does not.
    #[test]
    fn sixteen_bit_rows_in_words_are_exact() {
        let wide = |m: &Affine, p: &[i32; 3]| {
            let mut s = i128::from(m.at(0, 3)) << 16;
            for (j, &c) in p.iter().enumerate() {
                s += i128::from(m.at(0, j)) * i128::from(c);
            }
            round_raw(s << 16)
        };
        let ends = [
            i64::MIN,
            i64::MIN + 1,
            -(1 << 48) + 1,
            -1,
            0,
            1,
            (1 << 48) - 1,
            i64::MAX,
        ];
        let coords = [
            i32::MIN,
            i32::MIN + 1,
            -(1 << 15),
            -1,
            0,
            1,
            1 << 15,
            i32::MAX,
        ];
        let mut rng = crate::test_rng::Rng(0x2545_f491_4f6c_dd1d);
        let mut agree = 0;
        for _ in 0..50_000 {
            let mut pick = |n: usize| (rng.next() % n as u64) as usize;
            let mut rows = [[I32F32::ZERO; 4]; 3];
            for e in &mut rows[0] {
                *e = I32F32::from_bits(ends[pick(ends.len())]);
            }
            let m = Affine { rows };
            let p = [0; 3].map(|_: i32| coords[pick(coords.len())]);
            let exact = wide(&m, &p);
            assert_eq!(m.row16_raw(0, &p), exact, "{m:?} {p:?}");
            // The 32-bit targets' form, on the host too.
            let words = m.row16_words(0, &p).or_else(|| m.row16_wide(0, &p));
            assert_eq!(words, exact, "{m:?} {p:?}");
            if let Some(v) = m.row16_words(0, &p) {
                assert_eq!(Some(v), exact, "{m:?} {p:?}");
                agree += 1;
            }
            // Then |2^16 sum_j h_j p_j| <= sum_j |e_j| 2^15 + 3 2^47.
            let l1: i128 = (0..3).map(|j| i128::from(m.at(0, j)).abs()).sum();
            if (l1 << 15) + (3 << 47) + i128::from(m.at(0, 3)).abs() < 1 << 63 {
                assert!(m.row16_words(0, &p).is_some(), "{m:?} {p:?}");
            }
        }
        // Most draws fit the words.
        assert!(agree > 10_000, "{agree}");
    }

    #[test]
    fn results_outside_the_range_are_none() {
        let big = Affine::scale(v(1 << 20, 1, 1));
        assert_eq!(big.point(v(1 << 12, 0, 0)), None);
        assert_eq!(big.then(&big), None);
        let far = Affine::translation([I32F32::MAX, I32F32::ZERO, I32F32::ZERO]);
        assert_eq!(far.point(v(1, 0, 0)), None);
        assert_eq!(
            far.point(v(-1, 0, 0)).map(|p| p[0]),
            Some(I32F32::MAX - I32F32::ONE)
        );
    }

    #[test]
    fn rounding_of_products_is_to_nearest() {
        // 0.5 * 2^-32 rounds up to 2^-32 (ties towards +infinity), -0.5 *
        // 2^-32 rounds to 0.
        let half = Affine::scale([I32F32::from_num(0.5); 3]);
        let d = I32F32::DELTA;
        assert_eq!(half.vector([d, -d, d * 3]), Some([d, I32F32::ZERO, d * 2]));
    }

    #[test]
    fn the_normal_matrix_is_the_inverse_transpose_up_to_a_positive_scale() {
        let one = 1i128 << 64;
        // diag(2, 3, 4): cofactors diag(12, 8, 6), det 24 > 0.
        let c = Affine::scale(v(2, 3, 4)).normal_matrix();
        assert_eq!(
            c,
            ([[12 * one, 0, 0], [0, 8 * one, 0], [0, 0, 6 * one]], false)
        );
        // A mirror: diag(-1, 1, 1) is its own inverse transpose; the
        // cofactors are diag(1, -1, -1) and det = -1 flips them back.
        let c = Affine::scale(v(-1, 1, 1)).normal_matrix();
        assert_eq!(c, ([[-one, 0, 0], [0, one, 0], [0, 0, one]], true));
        // A translation does not move normals.
        let c = Affine::translation(v(5, -7, 9)).normal_matrix();
        assert_eq!(c, ([[one, 0, 0], [0, one, 0], [0, 0, one]], false));
    }
}
