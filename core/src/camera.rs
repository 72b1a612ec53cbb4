//! The camera: `gluLookAt`, `gluPerspective` and symmetric `glOrtho` in
//! fixed point (the contract's "Camera").
//!
//! View space is right-handed, the camera at the origin looking down -z
//! with y up. The projection maps view space to clip space `(x, y, z, w)`;
//! NDC depth `z / w` runs from -1 at the near plane to +1 at the far plane.
//! All values are `I32F32` (see [`crate::geom`]).

use fixed::types::I32F32;

use crate::geom::{cross_raw, raw, round_raw, Affine, Vec3};
use crate::num::{bit_length_i128, mul_i64, normalize_wide};

/// Why a camera could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraError {
    /// The eye and the target coincide.
    EyeAtTarget,
    /// `up` is zero or parallel to the viewing direction.
    UpParallel,
    /// `near` is not positive, or `far` is not beyond it.
    DepthRange,
    /// The focal factor or the orthographic height is not positive.
    NotPositive,
    /// A derived value leaves `I32F32`.
    OutOfRange,
}

impl core::fmt::Display for CameraError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::EyeAtTarget => "the eye and the target coincide",
            Self::UpParallel => "up is zero or parallel to the viewing direction",
            Self::DepthRange => "near must be positive and far beyond it",
            Self::NotPositive => "the focal factor or the height must be positive",
            Self::OutOfRange => "a camera value leaves the I32F32 range",
        })
    }
}

impl core::error::Error for CameraError {}

/// `I2F30` raw unit vector to `I32F32` raw (times 4: 30 to 32 fraction bits).
fn unit_to_raw(u: [i32; 3]) -> [i64; 3] {
    u.map(|c| i64::from(c) << 2)
}

/// The view matrix of `gluLookAt(eye, target, up)`: rows `s`, `u`, `-f`
/// with `f = normalize(target - eye)`, `s = normalize(f x up)`, `u = s x f`,
/// then the eye moved to the origin.
///
/// The axes are unit vectors good to 3 LSB of `I2F30` (about `3 * 2^-30`)
/// per component, `s` computed from the exact `target - eye` so that an
/// `up` nearly parallel to the view does not magnify the rounding of `f`;
/// `u` is the cross product of `s` and `f`, renormalized (about 8 LSB).
///
/// ```
/// use fixel::camera::look_at;
/// use fixel::fixed::types::I32F32;
///
/// let v = |x: i32, y: i32, z: i32| [x, y, z].map(I32F32::from_num);
/// let view = look_at(v(0, 0, 4), v(0, 0, 0), v(0, 1, 0)).unwrap();
/// // The target lies 4 units down the view axis, -z.
/// assert_eq!(view.point(v(0, 0, 0)), Some(v(0, 0, -4)));
/// ```
///
/// # Errors
///
/// [`CameraError::EyeAtTarget`], [`CameraError::UpParallel`], or
/// [`CameraError::OutOfRange`] when `target - eye` or the translation
/// leaves `I32F32`.
pub fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Result<Affine, CameraError> {
    let (e, t) = (raw(eye), raw(target));
    let mut d = [0i128; 3];
    for k in 0..3 {
        // Both below 2^63: the difference is below 2^64, exact in i128.
        d[k] = i128::from(t[k]) - i128::from(e[k]);
    }
    let f = normalize_wide(d).ok_or(CameraError::EyeAtTarget)?;
    let f_raw = unit_to_raw(f);
    // s from the exact difference, not from the rounded f: when up is
    // nearly parallel to the view direction, f x up is small and would
    // magnify f's rounding. d is brought to 62 bits first (a relative
    // change below 2^-61) so the cross product's terms stay below 2^125.
    let bits = bit_length_i128(&d);
    let d62 = d.map(|c| (c >> bits.saturating_sub(62)) as i64);
    let s = normalize_wide(cross_raw(d62, raw(up))).ok_or(CameraError::UpParallel)?;
    let u = normalize_wide(cross_raw(unit_to_raw(s), f_raw)).ok_or(CameraError::UpParallel)?;
    let axes = [s, u, f.map(|c| -c)];
    let mut rows = [[I32F32::ZERO; 4]; 3];
    for (row, axis) in rows.iter_mut().zip(axes) {
        let a = unit_to_raw(axis);
        // Each product: |a| <= 2^32 and |e| < 2^63, below 2^95; the sum of
        // three below 2^97.
        let dot: i128 = (0..3).map(|k| i128::from(a[k]) * i128::from(e[k])).sum();
        let t = round_raw(-dot).ok_or(CameraError::OutOfRange)?;
        *row = [
            I32F32::from_bits(a[0]),
            I32F32::from_bits(a[1]),
            I32F32::from_bits(a[2]),
            I32F32::from_bits(t),
        ];
    }
    Ok(Affine::from_rows(rows))
}

/// How view space is projected to clip space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Projection {
    /// `gluPerspective`, given its focal factor `focal = cot(fov_y / 2)`
    /// (1 for 90 degrees, 2.414 for 45), the distance of the near plane and
    /// that of the far plane. The aspect ratio is the target's.
    Perspective {
        /// `cot(fov_y / 2)`, positive.
        focal: I32F32,
        /// The near plane's distance, positive.
        near: I32F32,
        /// The far plane's distance, beyond `near`.
        far: I32F32,
    },
    /// `glOrtho` symmetric about the axis: `height` high and `height *
    /// width / height` wide, between `near` and `far`.
    Orthographic {
        /// The view volume's height, positive.
        height: I32F32,
        /// The near plane's distance (may be zero or negative).
        near: I32F32,
        /// The far plane's distance, beyond `near`.
        far: I32F32,
    },
}

/// A projection for one target size, as the few matrix entries it has.
///
/// Perspective: `x_c = sx x`, `y_c = sy y`, `z_c = a z + b`, `w_c = -z`.
/// Orthographic: `x_c = sx x`, `y_c = sy y`, `z_c = a z + b`, `w_c = 1`.
/// Entries are raw `I32F32`, each rounded once from its exact rational.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ClipMap {
    pub(crate) sx: i64,
    pub(crate) sy: i64,
    pub(crate) a: i64,
    pub(crate) b: i64,
    pub(crate) perspective: bool,
}

/// `round(n 2^32 / d)` for `d > 0` (ties up), or `None` outside `i64`.
fn ratio(n: i128, d: i128) -> Option<i64> {
    // |n| reaches 2^127 / 2 (2 far near, each below 2^63), so n 2^32 is
    // checked, and the rounding avoids doubling n or d: with n 2^32 = q d + r,
    // 0 <= r < d, round(n 2^32 / d) = q + [r >= d - r].
    let n = n.checked_mul(1 << 32)?;
    let (q, r) = (n.div_euclid(d), n.rem_euclid(d));
    let q = if r >= d - r { q.checked_add(1)? } else { q };
    i64::try_from(q).ok()
}

impl Projection {
    /// The clip-space map for a target `width x height` pixels (both
    /// positive).
    ///
    /// # Errors
    ///
    /// [`CameraError::DepthRange`], [`CameraError::NotPositive`] or
    /// [`CameraError::OutOfRange`].
    pub fn clip_map(&self, width: u16, height: u16) -> Result<ClipMap, CameraError> {
        if width == 0 || height == 0 {
            return Err(CameraError::NotPositive);
        }
        let (w, h) = (i128::from(width), i128::from(height));
        let one = 1i128 << 32;
        let range = CameraError::OutOfRange;
        match *self {
            Projection::Perspective { focal, near, far } => {
                let (f, n, fa) = (
                    i128::from(focal.to_bits()),
                    i128::from(near.to_bits()),
                    i128::from(far.to_bits()),
                );
                if f <= 0 {
                    return Err(CameraError::NotPositive);
                }
                if n <= 0 || fa <= n {
                    return Err(CameraError::DepthRange);
                }
                // sx = focal / aspect = focal h / w; a = (f + n) / (n - f);
                // b = 2 f n / (n - f), all raw I32F32 (numerators below 2^127:
                // 2 f n with f and n below 2^63; denominators below 2^96).
                Ok(ClipMap {
                    sx: ratio(f * h, w * one).ok_or(range)?,
                    sy: focal.to_bits(),
                    a: ratio(-(fa + n), fa - n).ok_or(range)?,
                    b: ratio(-2 * fa * n, (fa - n) * one).ok_or(range)?,
                    perspective: true,
                })
            }
            Projection::Orthographic {
                height: t2,
                near,
                far,
            } => {
                let (t2, n, fa) = (
                    i128::from(t2.to_bits()),
                    i128::from(near.to_bits()),
                    i128::from(far.to_bits()),
                );
                if t2 <= 0 {
                    return Err(CameraError::NotPositive);
                }
                if fa <= n {
                    return Err(CameraError::DepthRange);
                }
                // t = height / 2, r = t w / h: sx = 1 / r = 2 h / (height w),
                // sy = 2 / height; a = -2 / (f - n), b = -(f + n) / (f - n).
                Ok(ClipMap {
                    sx: ratio(2 * h * one, t2 * w).ok_or(range)?,
                    sy: ratio(2 * one, t2).ok_or(range)?,
                    a: ratio(-2 * one, fa - n).ok_or(range)?,
                    b: ratio(-(fa + n), fa - n).ok_or(range)?,
                    perspective: false,
                })
            }
        }
    }
}

impl ClipMap {
    /// Clip-space `[x, y, z, w]` (raw `I32F32`) of view-space `p` (raw),
    /// or `None` when a coordinate leaves `I32F32`.
    pub(crate) fn clip(&self, p: [i64; 3]) -> Option<[i64; 4]> {
        let m = mul_i64;
        // Each product is below 2^126; adding b 2^32 (below 2^95) keeps the
        // sum below 2^127.
        let x = round_raw(m(self.sx, p[0]))?;
        let y = round_raw(m(self.sy, p[1]))?;
        let z = round_raw(m(self.a, p[2]) + (i128::from(self.b) << 32))?;
        let w = if self.perspective {
            p[2].checked_neg()?
        } else {
            1 << 32
        };
        Some([x, y, z, w])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: i32, y: i32, z: i32) -> Vec3 {
        [x, y, z].map(I32F32::from_num)
    }

    fn raw(x: i32) -> i64 {
        i64::from(x) << 32
    }

    #[test]
    fn look_at_down_the_axes() {
        // From +z towards the origin: the identity rotation, moved by -4.
        let view = look_at(v(0, 0, 4), v(0, 0, 0), v(0, 1, 0)).unwrap();
        let o = (I32F32::ONE, I32F32::ZERO);
        assert_eq!(
            view.rows(),
            [
                [o.0, o.1, o.1, o.1],
                [o.1, o.0, o.1, o.1],
                [o.1, o.1, o.0, -I32F32::from_num(4)]
            ]
        );
        // From +x: f = -x and up = y give s = f x up = -z, so world -z is
        // the view's +x; the eye goes to the origin.
        let view = look_at(v(3, 0, 0), v(0, 0, 0), v(0, 1, 0)).unwrap();
        assert_eq!(view.point(v(3, 0, 0)), Some(v(0, 0, 0)));
        assert_eq!(view.point(v(0, 0, -1)), Some(v(1, 0, -3)));
        assert_eq!(view.point(v(0, 2, 0)), Some(v(0, 2, -3)));
    }

    #[test]
    fn look_at_refuses_degenerate_input() {
        assert_eq!(
            look_at(v(1, 2, 3), v(1, 2, 3), v(0, 1, 0)),
            Err(CameraError::EyeAtTarget)
        );
        assert_eq!(
            look_at(v(0, 0, 4), v(0, 0, 0), v(0, 0, 1)),
            Err(CameraError::UpParallel)
        );
        assert_eq!(
            look_at(v(0, 0, 4), v(0, 0, 0), v(0, 0, 0)),
            Err(CameraError::UpParallel)
        );
    }

    #[test]
    fn perspective_entries_are_the_rationals_rounded() {
        // focal 1 (90 degrees), near 1, far 3, a 2 x 1 target:
        // sx = 1 / 2, sy = 1, a = -(3 + 1) / (3 - 1) = -2, b = -2 * 3 / 2 = -3.
        let p = Projection::Perspective {
            focal: I32F32::ONE,
            near: I32F32::ONE,
            far: I32F32::from_num(3),
        };
        let m = p.clip_map(2, 1).unwrap();
        assert_eq!((m.sx, m.sy, m.a, m.b), (1 << 31, raw(1), raw(-2), raw(-3)));
        assert!(m.perspective);
        // A point on the near plane maps to z = -w, one on the far plane to
        // z = w.
        assert_eq!(m.clip([0, 0, raw(-1)]), Some([0, 0, raw(-1), raw(1)]));
        assert_eq!(
            m.clip([raw(2), 0, raw(-3)]),
            Some([raw(1), 0, raw(3), raw(3)])
        );
    }

    #[test]
    fn orthographic_entries() {
        // Height 2 between 0 and 2 on a square target: the identity in x
        // and y, z from [0, -2] to [-1, 1], w = 1.
        let p = Projection::Orthographic {
            height: I32F32::from_num(2),
            near: I32F32::ZERO,
            far: I32F32::from_num(2),
        };
        let m = p.clip_map(8, 8).unwrap();
        assert_eq!((m.sx, m.sy, m.a, m.b), (raw(1), raw(1), raw(-1), raw(-1)));
        assert_eq!(
            m.clip([raw(1), raw(-1), raw(-2)]),
            Some([raw(1), raw(-1), raw(1), raw(1)])
        );
    }

    #[test]
    fn bad_projections_are_errors() {
        let persp = |focal: i32, near: i32, far: i32| Projection::Perspective {
            focal: I32F32::from_num(focal),
            near: I32F32::from_num(near),
            far: I32F32::from_num(far),
        };
        assert_eq!(persp(0, 1, 2).clip_map(4, 4), Err(CameraError::NotPositive));
        assert_eq!(persp(1, 0, 2).clip_map(4, 4), Err(CameraError::DepthRange));
        assert_eq!(persp(1, 2, 2).clip_map(4, 4), Err(CameraError::DepthRange));
        assert_eq!(persp(1, 1, 2).clip_map(0, 4), Err(CameraError::NotPositive));
        let ortho = Projection::Orthographic {
            height: I32F32::ZERO,
            near: I32F32::ZERO,
            far: I32F32::ONE,
        };
        assert_eq!(ortho.clip_map(4, 4), Err(CameraError::NotPositive));
        // b = -2 f n / (f - n) is about -2^32 here: beyond I32F32.
        let deep = Projection::Perspective {
            focal: I32F32::ONE,
            near: I32F32::from_num(1 << 30),
            far: I32F32::MAX,
        };
        assert_eq!(deep.clip_map(1, 1), Err(CameraError::OutOfRange));
    }
}
