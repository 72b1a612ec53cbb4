//! Mesh positions straight to the subpixel grid in 32-bit words: the
//! model-view transform, the perspective projection and the viewport
//! composed once a mesh and frame, then twelve `i32 x i32 -> i64` products
//! and one reciprocal a vertex.
//!
//! # The rows
//!
//! With `P = p 2^-16` a mesh position (raw `I16F16` `p`), `view = L P + t`
//! the model-view transform, `x_c = s_x view_x`, `y_c = s_y view_y`,
//! `w = -view_z` the perspective projection and `K_x = W 2^(s-1)`,
//! `C_x = floor(W/2) 2^s` the viewport's scale and centre in subpixel
//! units, the snapped screen position relative to the centre is
//!
//! ```text
//! X - C_x = H_x / w,  H_x = K_x x_c + (K_x - C_x) w
//! Y - C_y = H_y / w,  H_y = -K_y y_c + (K_y - C_y) w
//! ```
//!
//! and `H_x`, `H_y` and `w` are affine in `p`. Each is kept as three
//! `i32` coefficients `a_j` and an `i64` constant `T` in units of `2^E` (one
//! `E` a row), rounded once from the exact composition of the `I32F32`
//! entries: `E` makes `sum_j |a_j| <= 2^30 + 1`, so `|sum_j a_j p_j| <=
//! 2^61 + 2^31` for any `p`, and the constant is kept only when `|T| <
//! 2^62` (the sum then stays below `2^63`). The rounding of the
//! coefficients moves a row by at most `(sum_j |p_j| + 1) 2^(E-1)`, below
//! `2^-30` of the row's bound `(sum_j |c_j|) max_j |p_j|` (the `I32F32`
//! entries' own rounding is `2^-33` of theirs). A vertex takes the three
//! rows (nine `i32 x i32 -> i64` products), one reciprocal of `w`'s row
//! (good to `2^-30`) and three `u32 x i32 -> i64` products: `H` is
//! shifted by the reciprocal's power of two to `q`, below `2^31` for any
//! vertex inside the guard band, and `X - C_x = q m 2^-31` for the
//! reciprocal's mantissa `m`, rounded. Before the final rounding `X - C_x`
//! is within `|X - C_x| 2^-29` plus one unit of `2^-16` of `(H / w)` for
//! the rows' values (at most `2^-14` units in the guard band), and the
//! rows' roundings move it by at most `(B_H + |X - C_x| B_w) 2^-30 / w`,
//! `B_H` and `B_w` the bounds of `H`'s row and `w`'s: for a mesh within a
//! few times its distance from the eye far inside the `2^-10` units the
//! oracle tests allow (the reference sphere's below `2^-17`), and for one
//! much larger than its distance (a floor seen from just above it) about
//! twice what `H`'s row alone gives inside the view (`|X - C_x| <= 2 K_x`,
//! `B_H` about `K_x B_w`). On the reference scenes and the
//! unit tests' random transforms the 64-bit path (`screen::snap`) snaps to
//! the same points.
//!
//! Depth is `Z = 32767.5 (1 - a + b / w)`, its constant and the factor of
//! `1 / w` computed once. Between the planes the two terms cancel to
//! `0..=65535`, so each is kept below `2^17` units, a far plane at least
//! twice as far as the near one (`32767.5 (1 - a) = 65535 f / (f - n)`;
//! nearer far planes take the 64-bit path): with the reciprocal's `2^-30`
//! and `w`'s rounding, `Z` is within `2^-13 (1 + B_w / w)` units of its
//! exact value.
//!
//! # Outcodes
//!
//! The view volume's sides and the far plane are tested on the unrounded
//! values (to `2^-16` units, as exactly as the 64-bit path's tests), so
//! trivial rejection is the 64-bit path's. The guard band's planes, which
//! decide clipping, are tested on the rounded position with a margin: a
//! vertex within one unit of the band's edge is marked outside, and its
//! triangles are clipped by the 64-bit path, which decides on its own
//! arithmetic. A vertex marked inside here lies inside by the 64-bit
//! path's tests too (the errors are far below the margin), so a triangle
//! clipped for another of its vertices keeps it, at the position this map
//! snapped, as its unclipped neighbours do. A vertex behind the eye, or
//! within `2^-8` of `Z` in front of the near plane, is left to the 64-bit
//! path altogether (`None`).
//!
//! A mesh whose transform could take a vertex out of the ranges these
//! bounds need (or out of `I32F32`, which the 64-bit path reports as an
//! error), and every orthographic projection, goes through the 64-bit path
//! instead ([`ScreenMap::new`] is `None`).

use super::corner::GUARD_SHIFT;
use super::row::{Real, Row};
use crate::camera::ClipMap;
use crate::geom::Affine;
use crate::num::{mul_u32_i32, recip_u64, shr_i64};

/// `round(h 2^e)` (ties towards +infinity) as an `i32`, or `None` when
/// it does not fit (`|h| < 2^63`). Shifts by words (`shr_i64`): on the M0
/// a variable shift of a 64-bit word is a library call.
#[inline(always)]
fn narrowed(h: i64, e: i32) -> Option<i32> {
    if e >= 0 {
        // A left shift of an i32 that keeps it below 2^31 in magnitude.
        let h = i32::try_from(h).ok()?;
        let fits = e < 31 && h.unsigned_abs() < 1 << (31 - e);
        (fits || h == 0).then(|| h << e.min(31))
    } else if e <= -64 {
        Some(0)
    } else {
        // |h| < 2^63: floor(h 2^(1 - s)) plus one does not overflow, and
        // halved it is the rounded quotient.
        i32::try_from((shr_i64(h, (-e - 1) as u32) + 1) >> 1).ok()
    }
}

/// `round(p 2^e)` (ties towards +infinity) saturated to `±2^SAT`, for `|p|
/// < 2^62` and `SAT` at most 62.
#[inline(always)]
fn shifted<const SAT: u32>(p: i64, e: i32) -> i64 {
    let sat: i64 = 1 << SAT;
    let v = if e >= 0 {
        if e > SAT as i32 || p.unsigned_abs() >= (sat as u64) >> e {
            return if p < 0 { -sat } else { sat };
        }
        p << e
    } else if e <= -63 {
        0
    } else {
        // |p| < 2^62: floor(p 2^(1 - s)) plus one, halved, is the rounded
        // quotient, without overflow.
        (shr_i64(p, (-e - 1) as u32) + 1) >> 1
    };
    v.clamp(-sat, sat)
}

/// The snapped corner of one mesh vertex: outcode, position relative to
/// the target's centre (meaningful without a clipping bit) and depth.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Snapped {
    pub out: u16,
    pub x: i16,
    pub y: i16,
    pub z: u16,
}

/// The margin, in units of `2^-16` of `Z`, within which a vertex in front
/// of the near plane is left to the 64-bit path: `2^-8`.
const NEAR_MARGIN: i64 = 1 << 8;

/// A mesh's model-view, perspective and viewport composed (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ScreenMap {
    x: Row,
    y: Row,
    /// `w = -view_z`, real units at its own power of two.
    w: Row,
    /// The powers of two that take `H_x 2^(e_x)`, `H_y 2^(e_y)` over `w
    /// 2^(e_w)` to units of `2^-16`: `e_x - e_w + 16`, `e_y - e_w + 16`.
    x_shift: i32,
    y_shift: i32,
    /// `Z = z0 + zb / w`: `z0` in units of `2^-16`, `zb` a mantissa in
    /// `2^30 <= |zb| < 2^31` (or zero) times `2^zb_e` per unit of `1 / w`
    /// in `I32F32` raw units of `w`; `z_shift = zb_e - e_w - 47` takes it
    /// to the depth row's units.
    z0: i64,
    zb: i32,
    z_shift: i32,
    /// The view volume's sides on the grid: `2 K_x - C_x` and `-C_x` (the
    /// same in y), relative to the centre.
    /// (Below `2^15` in magnitude: the target lies in the guard band.)
    x_hi: i16,
    x_lo: i16,
    y_hi: i16,
    y_lo: i16,
}

impl ScreenMap {
    /// The map of `model_view` and `clip` for a `width x height` target
    /// with `s` subpixel bits, or `None` for an orthographic projection or
    /// a transform outside the ranges of the module docs.
    #[inline(never)]
    pub fn new(
        model_view: &Affine,
        clip: &ClipMap,
        width: u16,
        height: u16,
        s: u32,
    ) -> Option<Self> {
        if !clip.perspective {
            return None;
        }
        let rows = model_view.rows().map(|r| r.map(|e| e.to_bits()));
        // Every view coordinate of an I16F16 position: |view_i| <= sum_j
        // |L_ij| 2^15 + |t_i| (real), in raw units below 2^63 for
        // point16_raw to succeed; and the clip coordinates of ClipMap::clip
        // inside i64 (products below 2^95 before the shift by 32).
        let bound = |r: &[i64; 4]| -> i128 {
            let l: i128 = r[..3].iter().map(|&e| i128::from(e).abs()).sum();
            (l << 15) + i128::from(r[3]).abs() + 1
        };
        let v = [bound(&rows[0]), bound(&rows[1]), bound(&rows[2])];
        let inside = |k: i64, v: i128| {
            i128::from(k)
                .abs()
                .checked_mul(v)
                .is_some_and(|p| p < 1 << 94)
        };
        let zb_bound = i128::from(clip.b).abs() << 32;
        if v.iter().any(|&v| v >= 1 << 63)
            || !inside(clip.sx, v[0])
            || !inside(clip.sy, v[1])
            || i128::from(clip.a).abs() * v[2] + zb_bound >= 1 << 94
        {
            return None;
        }
        let (w, h) = (i64::from(width), i64::from(height));
        let (kx, ky) = (w << (s - 1), h << (s - 1));
        let (cx, cy) = ((w / 2) << s, (h / 2) << s);
        let l = |i: usize, j: usize| Real::fixed(rows[i][j]);
        let int = |k: i64| Real::new(k.into(), 0);
        // H_x = K_x s_x view_x - (K_x - C_x) view_z; H_y = -K_y s_y view_y
        // - (K_y - C_y) view_z.
        let row = |i: usize, k: Real, off: Real| {
            let coef = |j: usize| k.mul(l(i, j)).add(off.mul(l(2, j)).neg()).per_raw16();
            let c3 = k.mul(l(i, 3)).add(off.mul(l(2, 3)).neg());
            Row::new([coef(0), coef(1), coef(2)], c3)
        };
        let x = row(0, int(kx).mul(Real::fixed(clip.sx)), int(kx - cx))?;
        let y = row(1, int(-ky).mul(Real::fixed(clip.sy)), int(ky - cy))?;
        // w = -view_z.
        let minus = |j: usize| l(2, j).neg();
        let w = Row::new(
            [
                minus(0).per_raw16(),
                minus(1).per_raw16(),
                minus(2).per_raw16(),
            ],
            minus(3),
        )?;
        // Z = 32767.5 (1 - a) + 32767.5 b / w: in units of 2^-16, z0 =
        // 65535 (2^32 - a_raw) 2^-17, below 2^16 2^64 2^-17 before the
        // shift; the factor 32767.5 b_raw 2^-32 per unit of 1 / w (real),
        // i.e. 65535 b_raw 2^-33 2^32 per unit of 1 / w_raw.
        let z0 = (65535 * ((1i128 << 32) - i128::from(clip.a)) + (1 << 16)) >> 17;
        // Below 2^17 units, in units of 2^-16 (module docs).
        let z0 = i64::try_from(z0)
            .ok()
            .filter(|z| z.unsigned_abs() < 1 << 33)?;
        let zb = Real::new(65535 * i128::from(clip.b), -1);
        // The mantissa's top 31 bits: |zb.m| >> 89 in [2^30, 2^31).
        let (zb_m, zb_e) = if zb.m == 0 {
            (0, 0)
        } else {
            ((zb.m >> 89) as i32, zb.e + 89)
        };
        // W 2^s <= 2^15 for a target in the guard band (MeshPass::new
        // refuses larger ones): 2 K - C <= 2^15 - 2^14 and C <= 2^14.
        let side = |k: i64, c: i64| ((2 * k - c) as i16, -c as i16);
        let (x_hi, x_lo) = side(kx, cx);
        let (y_hi, y_lo) = side(ky, cy);
        // The exponents of rows made of I32F32 entries lie within a few
        // hundred of zero: these sums cannot overflow.
        Some(Self {
            x_shift: x.e - w.e + 16,
            y_shift: y.e - w.e + 16,
            x,
            y,
            w,
            z0,
            zb: zb_m,
            z_shift: zb_e - w.e - 47,
            x_hi,
            x_lo,
            y_hi,
            y_lo,
        })
    }

    /// The outcode, position and depth of raw mesh position `p`; `None`
    /// for a vertex behind the eye or within `2^-8` of `Z` in front of the
    /// near plane, which the 64-bit path classifies instead (module docs).
    ///
    /// Never inlined: one copy for every pass, however many shading
    /// setups monomorphize the caller.
    #[inline(never)]
    pub fn snap(&self, p: &[i32; 3]) -> Option<Snapped> {
        let w = self.w.at(p);
        let r = (w > 0).then(|| recip_u64(w as u64))??;
        // 1 / w = m 2^(exp - 31) (m the U1F31 mantissa's bits, at most
        // 2^31): in units of 2^-16, X - C_x = H_x m 2^(exp - 31 + x_shift),
        // taken as the product of m and q = round(H_x 2^(exp + x_shift)),
        // rounded by 2^-31. A q beyond an i32 puts the vertex beyond 2^30
        // units (m > 2^30), outside the guard band: saturated to the i32's
        // end of its sign, which lies beyond every threshold below too.
        let m = r.mantissa().to_bits();
        let over = |m: u32, h: i64, shift: i32| match narrowed(h, r.exp() + shift) {
            // |q m| <= 2^62: the rounded quotient fits an i32.
            Some(q) => ((mul_u32_i32(m, q) + (1 << 30)) >> 31) as i32,
            None if h < 0 => i32::MIN,
            None => i32::MAX,
        };
        let x = over(m, self.x.at(p), self.x_shift);
        let y = over(m, self.y.at(p), self.y_shift);
        // Z 2^16 = z0 + zb 2^zb_e m 2^(exp - 31) 2^16 / 2^(32 + e_w), the
        // second term (|zb m| < 2^62) saturated at 2^40 (far in front of
        // the near plane's 0 for w towards 0): below 2^61 in all.
        let z = self.z0 + shifted::<40>(mul_u32_i32(m, self.zb), self.z_shift + r.exp());
        if z < NEAR_MARGIN {
            return None;
        }
        // Every threshold below lies within 2^31 units of 2^-16 of the
        // centre (the view volume's sides within 2^15 units, the guard
        // band's edges at 2^14): X and Y clamped to `i32` are on the same
        // side of each as their values, and the tests are 32-bit compares.
        // An i16 times 2^16 fits an i32.
        let unit = |v: i16| i32::from(v) << 16;
        // The view volume's sides and the far plane, on the unrounded
        // values (as exact as the 64-bit path's tests, to `2^-16` units);
        // bit 4, the near plane, is never set here.
        let mut out = u16::from(x < unit(self.x_lo))
            | u16::from(x > unit(self.x_hi)) << 1
            | u16::from(y > unit(self.y_hi)) << 2
            | u16::from(y < unit(self.y_lo)) << 3
            | u16::from(z > 65535 << 16) << 5;
        // The guard band's planes, a unit inside its edges: the position
        // rounded, `floor((v + 2^15) 2^-16)`, at most `-2^14` or at least
        // `2^14 - 1`, tested on `v` itself: `v < (1 - 2^14) 2^16 - 2^15`
        // or `v >= (2^14 - 1) 2^16 - 2^15`.
        let (low, high) = (
            (1 - (1 << 14)) * (1 << 16) - (1 << 15),
            ((1 << 14) - 1) * (1 << 16) - (1 << 15),
        );
        out |= (u16::from(x < low)
            | u16::from(x >= high) << 1
            | u16::from(y < low) << 2
            | u16::from(y >= high) << 3)
            << GUARD_SHIFT;
        if out & (0xf << GUARD_SHIFT) != 0 {
            return Some(Snapped {
                out,
                x: 0,
                y: 0,
                z: 0,
            });
        }
        // Inside the band: |x|, |y| < 2^30 units, so the rounding does not
        // overflow, and the rounded values lie in -2^14 + 1..2^14 - 1, an
        // i16; Z rounded to the grid of 1 and clamped at the far plane (the
        // near one is at least 2^-8 away): below 2^32 units after the
        // clamp and the half, a u32.
        let round = |v: i32| ((v + (1 << 15)) >> 16) as i16;
        let z = (z.min(65535 << 16) as u32 + (1 << 15)) >> 16;
        Some(Snapped {
            out,
            x: round(x),
            y: round(y),
            z: z as u16,
        })
    }
}

#[cfg(test)]
mod tests {
    use fixed::types::I32F32;

    use super::super::clip::guard_band_planes;
    use super::super::corner::{Corner, CLIP_MASK, NEAR_BIT, VIEW_MASK};
    use super::super::vertex::Transforms;
    use super::*;
    use crate::camera::{look_at, Projection};
    use crate::test_rng::Rng;

    /// Cameras, models, targets and positions of many sizes: the 32-bit
    /// corner against the 64-bit one. The view volume's bits agree; where
    /// the 32-bit path snaps, the 64-bit one snaps too, to within one unit
    /// (the same point but where the exact value lies near a tie), and the
    /// depth likewise; where only the 64-bit path snaps, the vertex lies at
    /// the guard band's margin; the vertices the 32-bit path leaves to the
    /// 64-bit one lie behind or at the near plane.
    #[test]
    fn corners_match_the_64_bit_path() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut both, mut equal, mut left) = (0, 0, 0);
        for case in 0..400 {
            let (w, h, s) = [(320, 240, 4), (128, 64, 8), (2047, 1, 4), (96, 96, 6)][case % 4];
            let eye = [rng.unit(8), rng.unit(8), rng.unit(8) + I32F32::from_num(9)];
            let view = look_at(
                eye,
                [rng.unit(1), rng.unit(1), rng.unit(1)],
                [I32F32::ZERO, I32F32::ONE, I32F32::ZERO],
            )
            .unwrap();
            let scale = 1 << (case % 5);
            let model = Affine::from_rows(core::array::from_fn(|i| {
                core::array::from_fn(|j| {
                    if j == 3 {
                        rng.unit(4)
                    } else {
                        rng.unit(scale) + if i == j { I32F32::ONE } else { I32F32::ZERO }
                    }
                })
            }));
            let mv = model.then(&view).unwrap();
            let near = [1, 16, 256][case % 3];
            let projection = Projection::Perspective {
                focal: I32F32::from_num(1) + rng.unit(1).abs(),
                near: I32F32::ONE / near,
                far: I32F32::from_num(20 + case as i32),
            };
            let clip = projection.clip_map(w, h).unwrap();
            let map = ScreenMap::new(&mv, &clip, w, h, s).expect("a transform in range");
            let tf = Transforms::new(mv, clip);
            let guard = guard_band_planes(w, h, s);
            for _ in 0..50 {
                let p: [i32; 3] = core::array::from_fn(|_| ((rng.next() as i64) >> 45) as i32);
                let v = tf.project(p.map(fixed::types::I16F16::from_bits)).unwrap();
                let mut wide = Corner::EMPTY;
                wide.set(&v, &guard, w, h, s);
                let clipped = |o: u16| o & CLIP_MASK != 0;
                let Some(fast) = map.snap(&p) else {
                    // Left to the 64-bit path: behind the eye or at the
                    // near plane.
                    let z = wide.position(w, h, s).z;
                    assert!(wide.out() & NEAR_BIT != 0 || z <= 1, "{p:?}: {wide:?}");
                    left += 1;
                    continue;
                };
                // The view volume's bits are the 64-bit path's.
                assert_eq!(
                    fast.out & VIEW_MASK,
                    wide.out() & VIEW_MASK,
                    "{p:?}: {fast:?}"
                );
                let rel = |v: fixed::types::I16F16, side: u16| {
                    (v.to_bits() >> (16 - s)) - (i32::from(side / 2) << s)
                };
                let q = wide.position(w, h, s);
                if !clipped(fast.out) {
                    assert!(!clipped(wide.out()), "{p:?}: {fast:?} against {wide:?}");
                    let (dx, dy) = (
                        i32::from(fast.x) - rel(q.x, w),
                        i32::from(fast.y) - rel(q.y, h),
                    );
                    let dz = i32::from(fast.z) - i32::from(q.z);
                    assert!(dx.abs() <= 1 && dy.abs() <= 1 && dz.abs() <= 1, "{p:?}");
                    both += 1;
                    equal += usize::from((dx, dy, dz) == (0, 0, 0));
                } else if !clipped(wide.out()) {
                    // Only within the margin: a unit of the band's edge.
                    let edge = |c: i32| c <= -(1 << 14) + 1 || c >= (1 << 14) - 2;
                    assert!(
                        edge(rel(q.x, w)) || edge(rel(q.y, h)),
                        "{p:?}: {fast:?} against {wide:?}"
                    );
                }
            }
        }
        // Most vertices land inside, and nearly all snap to the same point.
        assert!(both > 5_000, "{both}");
        assert!(left > 0, "{left}");
        assert!(equal * 100 >= both * 99, "{equal} of {both}");
    }

    /// An orthographic projection and a transform beyond the ranges take
    /// the 64-bit path.
    #[test]
    fn out_of_range_transforms_have_no_map() {
        let ortho = Projection::Orthographic {
            height: I32F32::from_num(2),
            near: I32F32::ZERO,
            far: I32F32::from_num(4),
        }
        .clip_map(32, 32)
        .unwrap();
        assert_eq!(ScreenMap::new(&Affine::IDENTITY, &ortho, 32, 32, 4), None);
        let persp = Projection::Perspective {
            focal: I32F32::ONE,
            near: I32F32::ONE,
            far: I32F32::from_num(10),
        }
        .clip_map(32, 32)
        .unwrap();
        assert!(ScreenMap::new(&Affine::IDENTITY, &persp, 32, 32, 4).is_some());
        let s = I32F32::from_num(1 << 16);
        let big = Affine::scale([s; 3]);
        assert_eq!(ScreenMap::new(&big, &persp, 32, 32, 4), None);
        // A far plane nearer than twice the near one: Z's terms too large.
        let shallow = |far: f32| {
            Projection::Perspective {
                focal: I32F32::ONE,
                near: I32F32::ONE,
                far: I32F32::from_num(far),
            }
            .clip_map(32, 32)
            .unwrap()
        };
        assert_eq!(
            ScreenMap::new(&Affine::IDENTITY, &shallow(1.5), 32, 32, 4),
            None
        );
        assert!(ScreenMap::new(&Affine::IDENTITY, &shallow(2.5), 32, 32, 4).is_some());
    }
}
