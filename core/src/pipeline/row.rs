//! Affine rows in 32-bit words: a per-mesh composition of `I32F32`
//! transforms in a soft `i128` float ([`Real`]), rounded once to three
//! `i32` coefficients and an `i64` constant at one exponent ([`Row`]), so
//! that a vertex takes three `i32 x i32 -> i64` products a row. The screen
//! map and the lighting point of the vertex stage are made of them.

use crate::num::{mul_i32, shl_i64_checked, shr_i64, ARMV6M};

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

/// A coordinate of a raw `I16F16` position within `(-2^16, 2^16]`.
#[inline(always)]
fn short(c: i32) -> bool {
    // c + 2^16 - 1 in [0, 2^17) exactly for c in (-2^16, 2^16].
    (c.wrapping_add((1 << 16) - 1) as u32) < 1 << 17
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
    /// On the M0, positions within `(-2^16, 2^16]` a coordinate (a mesh
    /// within one unit of its origin) take [`Row::at_short`], the same
    /// integer in six 32-bit products.
    #[inline(always)]
    pub fn at(&self, p: &[i32; 3]) -> i64 {
        if ARMV6M && p.iter().all(|&c| short(c)) {
            return self.at_short(p);
        }
        // Each |a_j p_j| <= |a_j| 2^31, their sum at most 2^61 + 2^31.
        mul_i32(self.a[0], p[0]) + mul_i32(self.a[1], p[1]) + mul_i32(self.a[2], p[2]) + self.t
    }

    /// [`Row::at`] for `p_j` in `(-2^16, 2^16]` by `i32` products: with
    /// `a_j = h_j 2^16 + l_j`, `l_j` the low half sign-extended (in
    /// `[-2^15, 2^15)`), each `l_j p_j` lies in `[-2^31, 2^31)`, and `sum_j
    /// |h_j| <= sum_j |a_j| 2^-16 + 3/2 <= 2^14 + 2` keeps `sum_j h_j p_j`
    /// below `2^31`: the row is `2^16 sum_j h_j p_j + sum_j l_j p_j + t`,
    /// exactly.
    #[inline(always)]
    fn at_short(&self, p: &[i32; 3]) -> i64 {
        let (mut high, mut low) = (0i32, 0i64);
        for (&a, &c) in self.a.iter().zip(p) {
            let l = i32::from(a as i16);
            high += ((a - l) >> 16) * c;
            low += i64::from(l * c);
        }
        (i64::from(high) << 16) + low + self.t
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::Rng;

    /// The M0's short-position form is the row's exact value: random rows
    /// whose coefficients sum to the bound, at random positions and at the
    /// ends of the short range, and the range's test at its ends.
    #[test]
    fn short_positions_give_the_exact_row() {
        let mut rng = Rng(0x0123_4567_89ab_cdef);
        let ends = [-(1 << 16) + 1, (1 << 16), 0, -1, 1, (1 << 15), -(1 << 15)];
        for case in 0..20_000 {
            // Three coefficients whose magnitudes sum to at most 2^30 + 1,
            // the largest rows reaching it.
            let split = |r: u64| (r % (1 << 30)) as i64;
            let (u, v) = (split(rng.next()), split(rng.next()));
            let (lo, hi) = (u.min(v), u.max(v));
            let sign = |r: u64, m: i64| if r & 1 == 0 { m } else { -m };
            let mags = [lo, hi - lo, (1 << 30) + 1 - hi];
            let a = core::array::from_fn(|j| {
                let m = if case % 3 == 0 {
                    mags[j]
                } else {
                    mags[j] >> (rng.next() % 30)
                };
                sign(rng.next(), m) as i32
            });
            let row = Row {
                a,
                t: (rng.next() as i64) >> 2,
                e: 0,
            };
            let p: [i32; 3] = core::array::from_fn(|_| {
                if case % 4 == 0 {
                    ends[(rng.next() % ends.len() as u64) as usize]
                } else {
                    (rng.next() % (1 << 17)) as i32 - (1 << 16) + 1
                }
            });
            assert!(p.iter().all(|&c| short(c)), "{p:?}");
            let exact: i64 = a
                .iter()
                .zip(&p)
                .map(|(&a, &c)| i64::from(a) * i64::from(c))
                .sum();
            assert_eq!(row.at_short(&p), exact + row.t, "{a:?} {p:?}");
        }
        for (c, inside) in [
            (-(1 << 16), false),
            (-(1 << 16) + 1, true),
            ((1 << 16), true),
            ((1 << 16) + 1, false),
            (i32::MIN, false),
            (i32::MAX, false),
        ] {
            assert_eq!(short(c), inside, "{c}");
        }
    }
}
