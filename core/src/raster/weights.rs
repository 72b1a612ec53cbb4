//! The fast mode's setup in 32-bit words: barycentric weights from one
//! reciprocal of the area.
//!
//! An attribute with values `a0, a1, a2` at the vertices (in winding
//! order) has at sample `p` the value `v(p) = a0 + Δ1 λ1(p) + Δ2 λ2(p)`,
//! with `Δk = ak - a0` and `λk = Ek(p) / D` the weight of vertex `k` (the
//! edge function opposite it over twice the area). [`Weights`] holds `λ1`
//! and `λ2` at the rectangle's first sample and their changes one pixel
//! right and one down, each pair as 32-bit numerators over its own power
//! of two ([`Divisor::ratios`]: one product each from the triangle's one
//! reciprocal). An attribute's fixed-point start and steps are then two
//! products of a weight by a difference below `2^16` each, rounded once:
//! no plane numerators and no quotient of a 64-bit numerator.
//!
//! Each pair's exponent `g` is checked to lie in `21..=62` (above every
//! fraction width `F <= 20`, so each rounding shift is at least one bit);
//! a triangle whose gradients put it outside (a weight changing by more
//! than about `2^7` a pixel) takes the exact quotients.
//!
//! # Range
//!
//! Where `Σk |λk| <= 5` at the four corners of the rectangle extended by
//! one column and one row (`Σ |Ek| <= 5 D`, the edge functions there are
//! exact 32-bit integers), the *spread holds*, and so everywhere in it
//! (the sum is convex). The weights sum to 1, so their positive part is
//! `(Σ |λk| + 1) / 2 <= 3` and their negative part at most 2: each `λk`
//! lies in `[-2, 3]`, each changes by at most 5 over the rectangle's width
//! or height (and by at most 5 a step), and an attribute of values in
//! `0..2^B` lies in `(-2^(B+1), 3 2^B)`. With `F = 28 - B` fraction bits
//! (the 32-bit word's, [`Word::FRAC_BASE`]) the value times `2^F` is then
//! within `3 2^28` at every sample the traversal forms (a span steps once
//! past its last sample, into the extra column), and with the error below
//! within `2^30 - 2^21`, the fast steppers' range, for every attribute.
//!
//! Where the spread does not hold (slivers, whose bounding box's corners
//! lie far from them in weight), each attribute is checked instead: its
//! steps within `2^30` and its accumulators at the extended rectangle's
//! four corners within `2^30 - 2^21` (affine, so at every sample between
//! too), or the triangle takes the exact quotients.
//!
//! # Bound
//!
//! In units of `2^-F`, each weight within `5/8` of its ratio and
//! `|Δ1| + |Δ2| < 2^(B+1)`, a pair of exponent `g` adds `2^(F-g) (|Δ1| +
//! |Δ2|) 5/8 < 5 2^(26-g)` to the rounding's `1/2` of the start or of a
//! step. A sample `i` columns and `j` rows from the first is then within
//!
//! ```text
//! (1 + i + j) / 2 + 5 2^26 (2^-g0 + i 2^-gx + j 2^-gy)
//! ```
//!
//! units of `2^F v`. Where the spread holds, with `2^-g < max|λ| / 2^28`
//! ([`Divisor::ratios`]): the start's term is below `(5/4) max|λk(p0)| <=
//! 15/4` and a row's `cols - 1` steps' below `(5/4) (cols - 1)
//! max|∂λk/∂x| <= 25/4`, the same down: within `67/4 + (i + j) / 2 <=
//! (cols + rows + 63/2) / 2`. A triangle whose spread holds takes the
//! weights when `cols + rows + 33 <= W + H` for its frame of `W x H`
//! ([`SLACK`]); any other when the general bound's largest value, at `i =
//! cols - 1, j = rows - 1`, is at most `(W + H - 1) / 2` (checked in
//! integers, `10 T <= (W + H - cols - rows) 2^36` with `T = 2^(62 - g0) +
//! (cols - 1) 2^(62 - gx) + (rows - 1) 2^(62 - gy)`). Either way the error
//! stays below `(W + H - 1) 2^-(F+1)`, the bound of the exact-quotient
//! setup ([`super::interp::Fast`]): the fast mode's bound is one,
//! whichever setup a triangle takes.
//!
//! [`Word::FRAC_BASE`]: super::interp::Word::FRAC_BASE

use crate::num::{mul_i32_s16, mul_i32_u16, mul_u32, shl_u64, shr_i64, Divisor, ARMV6M};

/// `Σ |λk|` at most this at the corners of the extended rectangle.
const SPREAD: u32 = 5;

/// A triangle whose rectangle's columns plus rows plus `SLACK` exceed its
/// frame's width plus height is set up from exact quotients instead.
pub(super) const SLACK: u32 = 33;

/// The smallest exponent of a pair used: above every fraction width (at
/// most 20), so that each rounding shift is at least one bit.
const MIN_EXPONENT: i32 = 21;

/// Two ratios over a common power of two: `w[k] / 2^g`.
#[derive(Clone, Copy, Debug)]
struct Pair {
    w: [i32; 2],
    g: i32,
}

impl Pair {
    #[inline(always)]
    fn of(div: Divisor, n: [i32; 2]) -> Self {
        let (w, g) = div.ratios(n);
        // Both ratios zero: any exponent in range gives the zero products.
        let g = if w == [0, 0] { 32 } else { g };
        Self { w, g }
    }

    /// `n 2^(62 - g)`: `n` steps' share of the error bound of an
    /// unchecked triangle, for `g` in `MIN_EXPONENT..=62` and `n < 2^12`
    /// (below `2^53`); a shift, not a 64-bit product.
    fn units(self, n: u16) -> u64 {
        // 62 - g in 0..=41: by words on the M0.
        shl_u64(u64::from(n), (62 - self.g) as u32)
    }

    /// `round(2^F (Δ1 w1 + Δ2 w2) / 2^g)` for `|Δk| < 2^16`: the
    /// attribute's change over this pair's displacement, in `2^-F` units.
    #[inline(always)]
    fn fixed(self, delta: [i32; 2], frac: u32) -> i64 {
        // g in MIN_EXPONENT..=62 (checked by `Weights::new`) and frac <= 20:
        // s in 1..=50.
        let s = (self.g - frac as i32) as u32;
        if ARMV6M && s >= 16 {
            return i64::from(by_halves(self.w, delta, s));
        }
        // |w| <= 2^30, |Δ| < 2^16: each product below 2^46, the sum 2^47.
        let sum = mul_i32_s16(self.w[0], delta[0]) + mul_i32_s16(self.w[1], delta[1]);
        // floor((x + 2^(s-1)) / 2^s) = floor((floor(x / 2^(s-1)) + 1) / 2):
        // one variable shift, by words on the M0.
        (shr_i64(sum, s - 1) + 1) >> 1
    }
}

/// [`Pair::fixed`] for a shift `s` of at least 16, in 32-bit words (the
/// Cortex-M0's: four `MULS`, no 64-bit sum or shift): `floor((Σ w Δ +
/// 2^(s-1)) / 2^s)` for `|w| <= 2^30` and `|Δ0| + |Δ1| < 2^17`.
///
/// Each weight is split as `h 2^16 + l` with `l` in `[-2^15, 2^15)` (so
/// `|h| <= 2^14`), and each product `w Δ = 2^16 h Δ + p` (`p = l Δ`, within
/// `(2^16 - 1) 2^15 < 2^31`) has the floor `h Δ + (p >> 16)` over `2^16`,
/// within `2^30` (`|Δ| < 2^16`). The sum's floor over `2^16` is the two
/// floors plus the carry of the `p`s' low halves: `X`, within `2^31`; their
/// low halves' sum mod `2^16` is the rest `ℓ`. Then for `s = 16` the
/// quotient is `X` plus one where `ℓ >= 2^15`, and for `s > 16` it is
/// `floor((X + 2^(s-17)) / 2^(s-16))` (the rest, below one unit of `X`,
/// cannot reach the next multiple), formed as `((X >> (s - 17)) + 1) >> 1`
/// with the first shift at most 31 (beyond, `X`'s sign alone, and the
/// quotient 0 either way).
#[inline(always)]
fn by_halves(w: [i32; 2], delta: [i32; 2], s: u32) -> i32 {
    // |w| <= 2^30: w + 2^15 cannot overflow; h = round(w / 2^16), halves up.
    let split = |w: i32| {
        let h = (w + (1 << 15)) >> 16;
        (h, w - (h << 16))
    };
    let ((h0, l0), (h1, l1)) = (split(w[0]), split(w[1]));
    let (p0, p1) = (delta[0] * l0, delta[1] * l1);
    // Each floor within 2^30 - 2^14 + 1, the low halves' sum below 2^17.
    let floors = (delta[0] * h0 + (p0 >> 16)) + (delta[1] * h1 + (p1 >> 16));
    let low = (p0 & 0xffff) + (p1 & 0xffff);
    let x = floors + (low >> 16);
    if s == 16 {
        x + ((low >> 15) & 1)
    } else {
        ((x >> (s - 17).min(31)) + 1) >> 1
    }
}

/// The weights of vertices 1 and 2 at a triangle's first sample and their
/// steps, each pair over its own power of two.
#[derive(Clone, Copy, Debug)]
pub struct Weights {
    start: Pair,
    x: Pair,
    y: Pair,
    /// Whether the spread held, so that every attribute's accumulators
    /// are in range; otherwise each attribute is checked.
    spread: bool,
    cols: u16,
    rows: u16,
}

impl Weights {
    /// The weights of the triangle with unbiased edge functions `e0` at
    /// the first sample of its `cols x rows` rectangle and edge steps
    /// `steps` (right, down), over `div` (twice the area), in a frame
    /// whose width plus height exceeds `cols + rows` by `room`; `None`
    /// where they do not serve it (module docs).
    ///
    /// `cols, rows <= 2^(15 - S)` (the guard band), so each `i * step`
    /// below is below `2^15 * 2^15`, and the edge functions at the corners
    /// (points of the guard band widened by one pixel) below `2^31`.
    ///
    /// Inlined on x86-64 (its Gouraud reference frame 36 K instructions
    /// cheaper); a call on the Cortex-M cores: inlined, it cost the M4F
    /// 41.6 K, and on the M0 it saved 28 K of the Gouraud frame, which
    /// then cost less than the flat one (whose setup takes no weights).
    #[cfg_attr(not(target_arch = "arm"), inline(always))]
    pub(crate) fn new(
        e0: [i32; 3],
        steps: [(i32, i32); 3],
        div: Divisor,
        (cols, rows): (u16, u16),
        room: u16,
    ) -> Option<Self> {
        let (c, r) = (i32::from(cols), i32::from(rows));
        // d <= 2^30: the limit is below 2^33, the sums of three 32-bit
        // magnitudes below 2^33, a 64-bit word each (adds with carry on
        // the M0).
        let limit = mul_u32(SPREAD, div.get());
        let spread = |i: i32, j: i32| {
            steps.iter().zip(e0).fold(0u64, |sum, (&(sx, sy), e0)| {
                sum + u64::from((e0 + i * sx + j * sy).unsigned_abs())
            })
        };
        let spread = [(0, 0), (c, 0), (0, r), (c, r)]
            .into_iter()
            .all(|(i, j)| spread(i, j) <= limit);
        let [_, (x1, y1), (x2, y2)] = steps;
        let weights = Self {
            start: Pair::of(div, [e0[1], e0[2]]),
            x: Pair::of(div, [x1, x2]),
            y: Pair::of(div, [y1, y2]),
            spread,
            cols,
            rows,
        };
        let in_range = |p: Pair| (MIN_EXPONENT..=62).contains(&p.g);
        if !(in_range(weights.start) && in_range(weights.x) && in_range(weights.y)) {
            return None;
        }
        if spread && u32::from(room) >= SLACK {
            return Some(weights);
        }
        // The bound from the exponents: each unit below 2^41, times at
        // most 2^11 steps: below 2^54, ten of it below 2^58.
        let t = weights.start.units(1) + weights.x.units(cols - 1) + weights.y.units(rows - 1);
        // 10 t as 8 t + 2 t: shifts, not a 64-bit product (a library
        // call on the M0).
        ((t << 3) + (t << 1) <= u64::from(room) << 36).then_some(Self {
            spread: false,
            ..weights
        })
    }

    /// The attribute with values `a` at the vertices (winding order) in
    /// `2^-F` units: its value at the first sample, and its steps one
    /// pixel right and one down; `None` where a triangle whose spread did
    /// not hold takes one of its accumulators out of range.
    #[inline(always)]
    pub fn attribute(&self, a: [u16; 3], frac: u32) -> Option<(i32, i32, i32)> {
        let [a0, a1, a2] = a.map(i32::from);
        let delta = [a1 - a0, a2 - a0];
        let start = (i64::from(a0) << frac) + self.start.fixed(delta, frac);
        let (dx, dy) = (self.x.fixed(delta, frac), self.y.fixed(delta, frac));
        if self.spread {
            // a0 2^F < 2^28 and every change within 5 2^28 + 1 (module
            // docs, "Range"): each an i32.
            return Some((start as i32, dx as i32, dy as i32));
        }
        self.checked(start, dx, dy, frac)
    }

    /// `(start, dx, dy)` narrowed where the steps lie within `2^30` and
    /// the accumulators at the extended rectangle's corners (so at every
    /// sample the traversal forms) within `2^30 - 2^21`.
    ///
    /// Inlined but on the Cortex-M3 and M4F (38 % of the reference sphere's
    /// triangles take it: the M0's Gouraud frame 22 K instructions
    /// cheaper, x86-64's 8.5 K), where the setup around it then spills
    /// more (47 K dearer).
    #[cfg_attr(all(target_arch = "arm", target_has_atomic = "32"), inline(never))]
    #[cfg_attr(
        not(all(target_arch = "arm", target_has_atomic = "32")),
        inline(always)
    )]
    fn checked(&self, start: i64, dx: i64, dy: i64, frac: u32) -> Option<(i32, i32, i32)> {
        let step = |d: i64| {
            i32::try_from(d)
                .ok()
                .filter(|d| d.unsigned_abs() <= 1 << 30)
        };
        let (x, y) = (step(dx)?, step(dy)?);
        // |start| < 2^28 + 2^47 / 2^1: an i64 sum with every corner below.
        // frac <= 20: the half is an i32 (a variable 64-bit shift is a
        // library call on the M0).
        let first = start + i64::from(1i32 << (frac - 1));
        let (right, down) = (mul_i32_u16(x, self.cols), mul_i32_u16(y, self.rows));
        let limit = (1i64 << 30) - (1 << 21);
        // The corners are `c ± right / 2 ± down / 2` about the centre `c =
        // first + (right + down) / 2`: the largest magnitude among them is
        // `|c| + |right| / 2 + |down| / 2`, tested doubled (each term below
        // 2^48: no overflow), one comparison for four.
        let centre = 2 * first + right + down;
        let inside = centre.abs() + right.abs() + down.abs() <= 2 * limit;
        // Inside, the start is an i32 too.
        inside.then_some((start as i32, x, y))
    }
}

#[cfg(test)]
mod tests {
    use super::super::edge::{eval, Edge};
    use super::super::snap::SubPoint;
    use super::*;
    use crate::test_rng::Rng;

    /// The largest twice-areas the guard band admits (near `2^30`, the
    /// spread's limit then above `2^32`): the weights serve a right
    /// triangle over the whole band, and a sliver across it is refused or
    /// checked, with no overflow.
    #[test]
    fn the_largest_triangles_do_not_overflow() {
        let p = |x, y| SubPoint { x, y };
        let m = (1 << 14) - 1;
        for (v, room) in [
            ([p(-m, -m), p(m, -m), p(-m, m)], 4096 - 4096),
            ([p(-m, -m), p(m, -m), p(-m, m)], 2048),
            ([p(-m, -m), p(m, m - 1), p(-m, -m + 64)], 2048),
        ] {
            let [a, b, c] = v;
            let d = eval(a, b, c);
            assert!(d > 0, "{v:?}: {d}");
            let p0 = p(-m + 7, -m + 7);
            let e0 = [eval(b, c, p0), eval(c, a, p0), eval(a, b, p0)];
            let edges = [
                Edge::new(b, c, e0[0], 4),
                Edge::new(c, a, e0[1], 4),
                Edge::new(a, b, e0[2], 4),
            ];
            let steps = edges.map(|e| (e.step_x, e.step_y));
            let div = Divisor::new(d as u32).unwrap();
            let w = Weights::new(e0, steps, div, (2047, 2047), room);
            if let Some(w) = w {
                let _ = w.attribute([0, 65535, 40000], 12);
            }
            if room == 2048 && v[2] == p(-m, m) {
                assert!(d > (1 << 29), "{d}");
                assert!(w.is_some(), "the right triangle over the band");
            }
        }
    }

    /// The M0's products by halves are the 64-bit sum's rounded quotient
    /// for every shift from 16: random weights and differences, and the
    /// ends of both ranges.
    #[test]
    fn halves_give_the_rounded_quotient() {
        let mut rng = Rng(0x6a09_e667_f3bc_c908);
        let ends = [
            0,
            1,
            -1,
            (1 << 30),
            -(1 << 30),
            (1 << 15),
            -(1 << 15),
            12_345,
        ];
        let deltas = [0, 1, -1, 65_535, -65_535, 32_768, -32_768];
        let wide = |w: [i32; 2], d: [i32; 2], s: u32| {
            let sum = i64::from(w[0]) * i64::from(d[0]) + i64::from(w[1]) * i64::from(d[1]);
            ((sum >> (s - 1)) + 1) >> 1
        };
        for t in 0..200_000u32 {
            let r = rng.next();
            let pick = |k: u32, v: i32| {
                if (r >> (56 + k)) & 3 == 0 {
                    ends[(r >> (8 * k)) as usize % ends.len()]
                } else {
                    v
                }
            };
            let w = [
                pick(0, ((r as i32) >> 1) >> (t % 7)),
                pick(1, (((r >> 32) as i32) >> 1) >> (t % 5)),
            ];
            let r2 = rng.next();
            let delta = [0, 1].map(|k| {
                let d = ((r2 >> (20 * k)) % 131_071) as i32 - 65_535;
                if (r2 >> (60 + k)) & 1 == 0 {
                    deltas[(r2 >> (8 + k)) as usize % deltas.len()]
                } else {
                    d
                }
            });
            let s = 16 + (t % 35);
            assert_eq!(
                i64::from(by_halves(w, delta, s)),
                wide(w, delta, s),
                "{w:?} {delta:?} >> {s}"
            );
        }
    }

    /// `Weights::checked` accepts exactly the attributes whose steps lie
    /// within `2^30` and whose accumulators at the extended rectangle's four
    /// corners each lie within `2^30 - 2^21`: random starts, steps and
    /// sides, near the limits and far from them.
    #[test]
    fn the_check_is_the_four_corners() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        let limit = (1i64 << 30) - (1 << 21);
        let pair = Pair { w: [0, 0], g: 32 };
        let (mut inside, mut outside) = (0, 0);
        for t in 0..100_000 {
            let r = rng.next();
            let scale = 20 + (t % 12) as u32;
            let signed = |v: u64, bits: u32| (v % (1 << bits)) as i64 - (1 << (bits - 1));
            let frac = if t % 2 == 0 { 12 } else { 20 };
            let start = signed(r, scale + 1);
            let (dx, dy) = (signed(r >> 16, scale - 8), signed(r >> 40, scale - 8));
            let (cols, rows) = ((r >> 8) as u16 % 2048 + 1, (r >> 28) as u16 % 2048 + 1);
            let w = Weights {
                start: pair,
                x: pair,
                y: pair,
                spread: false,
                cols,
                rows,
            };
            let first = start + (1 << (frac - 1));
            let (right, down) = (dx * i64::from(cols), dy * i64::from(rows));
            let steps = dx.abs() <= 1 << 30 && dy.abs() <= 1 << 30;
            let four = [first, first + right, first + down, first + right + down]
                .iter()
                .all(|v| v.abs() <= limit);
            let want = (steps && four).then_some((start as i32, dx as i32, dy as i32));
            assert_eq!(
                w.checked(start, dx, dy, frac),
                want,
                "{start} {dx} {dy} {cols} {rows}"
            );
            if want.is_some() {
                inside += 1;
            } else {
                outside += 1;
            }
        }
        assert!(inside > 10_000 && outside > 10_000, "{inside} {outside}");
    }

    /// Random triangles of every size up to 1024 pixels (S = 4), slivers
    /// among them, on frames with room to spare and with little, and
    /// attributes of 8 and 16 bits: wherever the weights serve, the
    /// accumulator `i` columns and `j` rows from the first sample is
    /// within `(1 + i + j) / 2 + 5 2^26 (2^-g0 + i 2^-gx + j 2^-gy)` units
    /// of `2^F v` (exact rationals in `i128`), and within `67/4 + (i + j)
    /// / 2` where the spread held; the accumulators at the extended
    /// rectangle's corners lie within `2^30 - 2^21`; and the error stays
    /// below the fast mode's bound on the frame, `(W + H - 1) / 2`.
    #[test]
    fn attributes_are_within_the_stated_bound() {
        let mut rng = Rng(0x853c_49e6_748f_ea9b);
        let (mut spread, mut checked, mut refused) = (0, 0, 0);
        for t in 0..6000 {
            let extent = 16i64 << (t % 11);
            let coord = |rng: &mut Rng| (rng.next() % (2 * extent as u64)) as i32 - extent as i32;
            let mut v = [(); 3].map(|_| SubPoint {
                x: coord(&mut rng),
                y: coord(&mut rng),
            });
            let mut d = eval(v[0], v[1], v[2]);
            if d == 0 {
                continue;
            }
            if d < 0 {
                v.swap(1, 2);
                d = -d;
            }
            let [a, b, c] = v;
            // The first sample: the pixel center at or above-left of the
            // bounding box's corner; the rectangle covers the box.
            let lo = |f: fn(&SubPoint) -> i32| v.iter().map(f).min().unwrap_or(0);
            let hi = |f: fn(&SubPoint) -> i32| v.iter().map(f).max().unwrap_or(0);
            let first = |m: i32| ((m - 8) >> 4 << 4) + 8;
            let p0 = SubPoint {
                x: first(lo(|p| p.x)),
                y: first(lo(|p| p.y)),
            };
            let cols = ((hi(|p| p.x) - p0.x) >> 4) + 1;
            let rows = ((hi(|p| p.y) - p0.y) >> 4) + 1;
            let e0 = [eval(b, c, p0), eval(c, a, p0), eval(a, b, p0)];
            let edges = [
                Edge::new(b, c, e0[0], 4),
                Edge::new(c, a, e0[1], 4),
                Edge::new(a, b, e0[2], 4),
            ];
            let div = Divisor::new(d as u32).unwrap();
            let steps = edges.map(|e| (e.step_x, e.step_y));
            // A 2048 x 2048 frame, or one just large enough.
            let frame = if t % 3 == 0 {
                (cols + rows + 4) as u16
            } else {
                4096
            };
            let room = frame - (cols + rows) as u16;
            let sides = (cols as u16, rows as u16);
            let Some(w) = Weights::new(e0, steps, div, sides, room) else {
                refused += 1;
                continue;
            };
            if w.spread {
                spread += 1;
            } else {
                checked += 1;
            }
            for (bits, frac) in [(16u32, 12u32), (8, 20)] {
                let r = rng.next();
                // Values over the whole range, or near each other.
                let near = r & 1 == 0;
                let attr = [0, 21, 42].map(|s| {
                    let x = ((r >> s) as u16) >> (16 - bits);
                    if near {
                        (x >> 6) + (1 << (bits - 1))
                    } else {
                        x
                    }
                });
                let Some((start, dx, dy)) = w.attribute(attr, frac) else {
                    assert!(!w.spread, "{v:?} {attr:?}: the spread held");
                    continue;
                };
                let d = i128::from(d);
                let check = |i: i32, j: i32| {
                    let acc = i128::from(start)
                        + i128::from(i) * i128::from(dx)
                        + i128::from(j) * i128::from(dy);
                    let e = |k: usize| {
                        i128::from(e0[k])
                            + i128::from(i) * i128::from(edges[k].step_x)
                            + i128::from(j) * i128::from(edges[k].step_y)
                    };
                    let n: i128 = (0..3).map(|k| e(k) * i128::from(attr[k])).sum();
                    (acc, (acc * d - (n << frac)).abs())
                };
                let samples = [(0, 0), (cols - 1, 0), (0, rows - 1), (cols - 1, rows - 1)];
                let inner = [(); 8].map(|_| {
                    let r = rng.next();
                    ((r % cols as u64) as i32, ((r >> 32) % rows as u64) as i32)
                });
                let unit = |p: Pair| i128::from(p.units(1));
                for (i, j) in samples.into_iter().chain(inner) {
                    let (_, err) = check(i, j);
                    let (i, j) = (i128::from(i), i128::from(j));
                    // err / d <= (1 + i + j) / 2 + 5 2^26 T / 2^62, scaled
                    // by 2^37 d.
                    let t = unit(w.start) + i * unit(w.x) + j * unit(w.y);
                    let general = ((1 + i + j) << 36) * d + 10 * t * d;
                    assert!(
                        err << 37 <= general,
                        "{v:?} {attr:?} F {frac} at ({i}, {j}): {err} / {d}"
                    );
                    if w.spread {
                        // 4 err / d <= 67 + 2 (i + j).
                        assert!(
                            4 * err <= (67 + 2 * (i + j)) * d,
                            "{v:?} {attr:?} at ({i}, {j})"
                        );
                    }
                    // Below the frame's bound: 2 err / d < W + H - 1.
                    let bound = i128::from(frame) - 1;
                    assert!(
                        2 * err < bound * d,
                        "{v:?} {attr:?} F {frac} at ({i}, {j}): {err} / {d}"
                    );
                }
                let limit = (1i128 << 30) - (1 << 21);
                for (i, j) in [(0, 0), (cols, 0), (0, rows), (cols, rows)] {
                    let (acc, _) = check(i, j);
                    let acc = acc + (1 << (frac - 1));
                    assert!(
                        acc.abs() <= limit,
                        "{v:?} {attr:?} F {frac} at ({i}, {j}): {acc}"
                    );
                }
            }
        }
        assert!(
            spread > 1000 && checked > 300 && refused > 100,
            "{spread} {checked} {refused}"
        );
    }
}
