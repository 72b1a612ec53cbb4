//! Affine rows in 32-bit words: a per-mesh composition of `I32F32`
//! transforms in a soft `i128` float ([`Real`]), rounded once to three
//! `i32` coefficients and an `i64` constant at one exponent ([`Row`]), so
//! that a vertex takes three `i32 x i32 -> i64` products a row. The screen
//! map and the lighting point of the vertex stage are made of them.

use crate::num::{mul_i32, shl_i64_checked, shr_i64};

/// A real number `m 2^e`, the per-mesh composition's: `m` normalized to
/// `2^119 <= |m| < 2^120` (or zero), so that products of two such numbers'
/// top 62 bits and sums of two stay inside `i128`, each within `2^-118` of
/// its exact value relative to the larger operand. Its operations are
/// never inlined: once a mesh, they are `i128` code the M0's flash holds
/// once.
#[derive(Clone, Copy, Debug)]
pub(super) struct Real {
    pub m: i128,
    pub e: i32,
}

impl Real {
    pub const ZERO: Self = Self { m: 0, e: 0 };

    /// `x 2^e`, normalized (the shift right rounds towards -infinity).
    #[inline(never)]
    pub fn new(x: i128, e: i32) -> Self {
        if x == 0 {
            return Self::ZERO;
        }
        let bits = 128 - x.unsigned_abs().leading_zeros() as i32;
        if bits > 120 {
            Self {
                m: x >> (bits - 120),
                e: e + bits - 120,
            }
        } else {
            Self {
                m: x << (120 - bits),
                e: e - (120 - bits),
            }
        }
    }

    /// A raw `I32F32` value.
    pub fn fixed(raw: i64) -> Self {
        Self::new(raw.into(), -32)
    }

    #[inline(never)]
    pub fn mul(self, o: Self) -> Self {
        // Top 62 bits of each (below 2^62 in magnitude): the product is
        // below 2^124.
        Self::new((self.m >> 58) * (o.m >> 58), self.e + o.e + 116)
    }

    #[inline(never)]
    pub fn add(self, o: Self) -> Self {
        if self.m == 0 {
            return o;
        }
        if o.m == 0 {
            return self;
        }
        let e = self.e.max(o.e);
        let down = |r: Self| {
            let d = e - r.e;
            if d >= 127 {
                0
            } else {
                r.m >> d
            }
        };
        // Both below 2^120 in magnitude: the sum is below 2^121.
        Self::new(down(self) + down(o), e)
    }

    pub fn neg(self) -> Self {
        Self {
            m: -self.m,
            e: self.e,
        }
    }

    /// `x 2^-16`: a coefficient per raw unit of an `I16F16` position.
    pub fn per_raw16(self) -> Self {
        Self {
            m: self.m,
            e: self.e - 16,
        }
    }

    pub fn abs(self) -> Self {
        Self {
            m: self.m.abs(),
            e: self.e,
        }
    }

    /// `floor(log2 |x|) + 1`: `|x| < 2^bits`; 0 for zero (any `E` fits it).
    pub fn bits(self) -> i32 {
        if self.m == 0 {
            i32::MIN / 2
        } else {
            self.e + 120
        }
    }

    /// `round(x 2^-e)` (ties towards +infinity), or `None` beyond `i64`.
    #[inline(never)]
    pub fn at(self, e: i32) -> Option<i64> {
        let shift = self.e - e;
        if shift >= 0 {
            // |m| < 2^120: exact when the result fits.
            if shift > 6 {
                return (self.m == 0).then_some(0);
            }
            i64::try_from(self.m << shift).ok()
        } else if -shift >= 122 {
            Some(0)
        } else {
            let s = -shift;
            i64::try_from((self.m + (1 << (s - 1))) >> s).ok()
        }
    }
}

/// One affine row `sum_j a_j p_j + t`, in units of `2^e`: `sum_j |a_j| <=
/// 2^30 + 1`, `|t| < 2^62`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Row {
    pub a: [i32; 3],
    pub t: i64,
    pub e: i32,
}

impl Row {
    /// The row of the coefficients `c` (per raw unit of `p`) and the
    /// constant `c3`, or `None` when the constant does not fit beside them.
    pub fn new(c: [Real; 3], c3: Real) -> Option<Self> {
        let l1 = c[0].abs().add(c[1].abs()).add(c[2].abs());
        // The sum of the |c_j| 2^-e is below 2^30 (l1 within 2^-118 of it,
        // relative), each rounded a_j within 1/2 of its c_j 2^-e: the sum
        // of the |a_j| is at most 2^30 + 1, and each fits an i32.
        let e = if l1.m != 0 {
            l1.bits() - 30
        } else if c3.m != 0 {
            c3.bits() - 61
        } else {
            0
        };
        let a = [c[0].at(e)?, c[1].at(e)?, c[2].at(e)?].map(|v| v as i32);
        let t = c3.at(e)?;
        (t.unsigned_abs() < 1 << 62).then_some(Self { a, t, e })
    }

    /// The row at raw `p`: below `2^63` in magnitude (the bounds above).
    #[inline(always)]
    pub fn at(&self, p: &[i32; 3]) -> i64 {
        // Each |a_j p_j| <= |a_j| 2^31, their sum at most 2^61 + 2^31.
        mul_i32(self.a[0], p[0]) + mul_i32(self.a[1], p[1]) + mul_i32(self.a[2], p[2]) + self.t
    }
}

/// The rows of an affine transform of `I16F16` mesh positions, as
/// functions of the raw positions in real units: the view-space position
/// the vertex stage lights.
///
/// Row `i` is `view_i = sum_j L_ij 2^-16 p_j + t_i` for raw `p`, each
/// coefficient and the constant rounded once to the row's `2^e`: the
/// value moves by at most `(sum_j |p_j| + 1) 2^(e-1)`, and [`Row::new`]
/// makes `2^e` at most `2^-29 sum_j |L_ij| 2^-16`. The error is at most
/// `(3 max_j |p_j| + 1) sum_j |L_ij| 2^-46`, below `2^-28` of the linear
/// part's bound `sum_j |L_ij| max_j |P_j|` (`P = p 2^-16`), plus `2^-33`
/// from the rounding to `I32F32`. `None` for a row whose translation does
/// not fit beside its coefficients (the caller then takes the exact 64-bit
/// transform).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct AffineRows([Row; 3]);

impl AffineRows {
    /// The rows of `m`, or `None` (above).
    #[inline(never)]
    pub fn new(m: &crate::geom::Affine) -> Option<Self> {
        let rows = m.rows();
        let row = |i: usize| {
            let r = &rows[i];
            let per_raw = |j: usize| Real::fixed(r[j].to_bits()).per_raw16();
            Row::new(
                [per_raw(0), per_raw(1), per_raw(2)],
                Real::fixed(r[3].to_bits()),
            )
        };
        Some(Self([row(0)?, row(1)?, row(2)?]))
    }

    /// The transform of raw `I16F16` position `p` as raw `I32F32`, each
    /// coordinate rounded (ties towards +infinity); `None` for a
    /// coordinate beyond `i64`.
    #[inline(always)]
    pub fn point(&self, p: &[i32; 3]) -> Option<[i64; 3]> {
        let [a, b, c] = &self.0;
        Some([fixed(a, p)?, fixed(b, p)?, fixed(c, p)?])
    }
}

/// Row `r` at raw `p`, in units of `2^-32`: `round(r(p) 2^(e + 32))`.
#[inline(always)]
fn fixed(r: &Row, p: &[i32; 3]) -> Option<i64> {
    let v = r.at(p);
    let s = -(r.e + 32);
    if s > 0 {
        // |v| < 2^63: the floor of v 2^(1 - s), plus one, halved, is the
        // rounded quotient without overflow.
        Some(if s > 63 {
            0
        } else {
            (shr_i64(v, s as u32 - 1) + 1) >> 1
        })
    } else {
        let l = (-s) as u32;
        if l >= 63 {
            return (v == 0).then_some(0);
        }
        // By words, checked (the usual case for view coordinates).
        shl_i64_checked(v, l)
    }
}
