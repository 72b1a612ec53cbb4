//! The evaluation of the model at one normal and point, in the general
//! form and in the specialized forms of [`Shader::intensity_with`].

#[cfg(feature = "lighting")]
use fixed::types::I2F30;

#[cfg(feature = "lighting")]
use super::attenuation::{Attenuation, ATT_ONE};
#[cfg(feature = "lighting")]
use super::lights::ViewLight;
use super::Shader;
#[cfg(feature = "lighting")]
use super::{dot60, fit_i32, fit_i32_i64, norm2, round30, Viewer, ONE30};
#[cfg(feature = "lighting")]
use crate::num::{mul_i64_u32, mul_u32, normalize_raw_steps, powi_unit, rsqrt_steps};

/// `1.0` of the `U9F24` sums.
const SUM_ONE: u64 = 1 << 24;

/// `round(min(I, 1) 255 * 256)` of the `U9F24` sums (24 fraction bits),
/// half up: the "8.8" result.
///
/// `min(I, 1) 255 * 256 = min(I, 1) 65280`, and `(x 256 + 2^23) 2^-24 =
/// (x + 2^15) 2^-16` for `x = min(I, 1) 255`: at most `2^24 255`, plus
/// the half below `2^32`, so in 32-bit words (a 64-bit product is a call
/// of `__aeabi_lmul` on the M0); the result is at most 65280.
#[inline]
fn to_8_8(acc: [u64; 3]) -> [u16; 3] {
    acc.map(|a| ((a.min(SUM_ONE) as u32 * 255 + (1 << 15)) >> 16) as u16)
}

/// The unit vector from `p` towards the point light at `position` (both
/// view-space `I32F32` raw), `I2F30` raw, and `f_att` in `U1F31`; `None`
/// when the light is at `p` or fully attenuated.
#[cfg(feature = "lighting")]
#[inline(never)]
fn towards_point<const STEPS: u32>(
    position: [i64; 3],
    attenuation: Attenuation,
    p: [i64; 3],
) -> Option<([i32; 3], u32)> {
    // v = diff 2^-k (k in [0, 34]); the shift moves V_l by at most 1 LSB.
    // In 64-bit words where the difference is an i64 (the same values).
    let d = |i: usize| position[i].checked_sub(p[i]);
    let (v, k) = match (d(0), d(1), d(2)) {
        (Some(x), Some(y), Some(z)) => fit_i32_i64([x, y, z]),
        // Both below 2^63 in magnitude: the difference is below 2^64,
        // exact in i128.
        _ => fit_i32([0, 1, 2].map(|i| i128::from(position[i]) - i128::from(p[i]))),
    };
    let s = norm2(v);
    // s = 0: the light is at p and has no direction.
    let r = rsqrt_steps::<STEPS>(s)?;
    let m = r.mantissa().to_bits(); // 1 / sqrt(s) = m 2^-31 2^e, m in [2^30, 2^31]
    let e = r.exp(); // in [-31, 0]
                     // V_l = v m 2^(e - 31); in I2F30 units v m 2^(e - 1): right shift 1 - e
                     // in [1, 32]. |v| <= 2^31 and m <= 2^31: |v m| <= 2^62, plus the half
                     // (at most 2^31) fits an i64. Clipping to [-1, 1] only moves towards the
                     // exact value (as in `normalize_raw`).
    let right = (1 - e) as u32;
    let half = 1i64 << (right - 1);
    let to_light = v.map(|c| {
        let q = (i64::from(c) * i64::from(m) + half) >> right;
        q.clamp(-i64::from(ONE30), i64::from(ONE30)) as i32
    });
    let f = match attenuation {
        Attenuation::Constant(f) => f,
        Attenuation::Distance(_) => {
            // sqrt(s) = s / sqrt(s): with k' = e + 31, s 2^(2k') lies in
            // [2^62, 2^64) and its top 32 bits t in [2^30, 2^32); then
            // sqrt(s) = t m 2^(-30 - k') (relative error below 2^-29.4 from
            // the truncation and the reciprocal square root).
            let kk = (e + 31) as u32;
            let t = ((s << (2 * kk)) >> 32) as u32;
            // t < 2^32 and m <= 2^31: w < 2^63; w >= 2^60, so dm lies in
            // [2^29, 2^32).
            let w = u64::from(t) * u64::from(m);
            let dm = (w >> 31) as u32;
            // d = sqrt(s) 2^(k - 32) = dm 2^(k - k' - 31); the exponent
            // lies in [-62, 3].
            attenuation.at(dm, k as i32 - kk as i32 - 31)
        }
    };
    (f != 0).then_some((to_light, f))
}

impl<const L: usize, const STEPS: u32, const TABLE: usize> Shader<'_, L, STEPS, TABLE> {
    /// The model at the unit normal `n` (`I2F30` raw, as
    /// [`crate::num::normalize_raw`] gives) and the view-space point `p`
    /// (`I32F32` raw), clamped to [0, 1] per channel R, G, B, as "8.8" of
    /// the 8-bit scale: `round(clamp(I, 0, 1) * 255 * 256)`, in 0..=65280.
    ///
    /// `n` should be a unit vector (within a few LSB); for any other `n`
    /// the result is still computed without overflow, with the cosines
    /// clipped to [0, 1] and `n . V_e` to [-2, 2].
    ///
    /// This is the general evaluation, every term decided at run time:
    /// [`Shader::intensity_with`]`::<true, true, true>`.
    pub fn intensity(&self, n: [i32; 3], p: [i64; 3]) -> [u16; 3] {
        self.intensity_with::<true, true, true>(n, p)
    }

    /// [`Shader::intensity`] with the terms a flag marks absent compiled
    /// out (see the module docs, "Specialized evaluation"):
    ///
    /// - `SPEC = false`: no specular term (no `V_e`, `cos(psi)` or
    ///   `cos(psi)^n`); valid when `!`[`Shader::has_specular`];
    /// - `POINT = false`: directional lights only (no `V_l` from the point,
    ///   no distance, no `f_att` multiply; a point light is skipped); valid
    ///   when `!`[`Shader::has_point_lights`];
    /// - `LOCAL = false`: the infinite viewer's `V_e = (0, 0, 1)` (no
    ///   normalization of `-p`); valid when `!`[`Shader::is_local`].
    ///
    /// A `true` flag leaves its term to be decided at run time as in
    /// [`Shader::intensity`]. With flags valid for the shader the result
    /// equals [`Shader::intensity`] bit for bit; with others it is still
    /// computed without panic or overflow (but misses the terms skipped).
    ///
    /// Without the `lighting` feature the model is its ambient term: the
    /// result is that of [`Shader::intensity`] with no lights, whatever
    /// `n`, `p` and the flags.
    ///
    /// ```
    /// use fixel::fixed::types::{I16F16, I32F32};
    /// use fixel::geom::Affine;
    /// use fixel::light::{Light, Lights, Material, Viewer};
    ///
    /// let o = I16F16::ONE;
    /// let sun = Light::Directional { direction: [0, 0, -1].map(I32F32::from_num), color: [o; 3] };
    /// let lights = Lights::<1>::new([o; 3], &[sun], Viewer::Infinite, &Affine::IDENTITY)?;
    /// let m = Material {
    ///     ka: o / 8,
    ///     kd: o / 2,
    ///     ks: I16F16::ZERO,
    ///     n: 1,
    ///     ambient_color: [o; 3],
    ///     diffuse_color: [o; 3],
    ///     specular_color: [o; 3],
    ///     alpha: 255,
    /// };
    /// let s = lights.shader(&m)?;
    /// // ks = 0, one directional light, infinite viewer: every skip is valid.
    /// assert!(!s.has_specular() && !s.has_point_lights() && !s.is_local());
    /// let n = [0, 1 << 29, 929_887_697]; // (0, 1/2, sqrt(3)/2)
    /// assert_eq!(
    ///     s.intensity_with::<false, false, false>(n, [0; 3]),
    ///     s.intensity(n, [0; 3])
    /// );
    /// # Ok::<(), fixel::light::LightError>(())
    /// ```
    #[inline]
    pub fn intensity_with<const SPEC: bool, const POINT: bool, const LOCAL: bool>(
        &self,
        n: [i32; 3],
        p: [i64; 3],
    ) -> [u16; 3] {
        #[cfg(feature = "lighting")]
        {
            to_8_8(self.sum::<SPEC, POINT, LOCAL>(n, p))
        }
        #[cfg(not(feature = "lighting"))]
        {
            let _ = (n, p);
            to_8_8(self.ambient.map(u64::from))
        }
    }

    /// The unclamped sum `I_c` per channel, `U9F24`-scaled in a `u64`
    /// (saturating): the ambient term plus every light's.
    #[cfg(feature = "lighting")]
    #[inline]
    fn sum<const SPEC: bool, const POINT: bool, const LOCAL: bool>(
        &self,
        n: [i32; 3],
        p: [i64; 3],
    ) -> [u64; 3] {
        let lights = self.lights;
        let local = LOCAL && lights.viewer == Viewer::Local;
        // V_e, I2F30 raw: (0, 0, 1), or normalize(-p) (zero at the eye),
        // and n . V_e in I2F30 units, clipped to [-2^31, 2^31] (|n . V_e|
        // <= 1 for unit vectors, up to rounding). Only the specular term
        // reads them (nor is p read for them without one).
        // `normalize_raw` clips to [-1, 1], so the negation cannot overflow.
        let (v_e, ne) = if !(SPEC && self.any_specular) {
            ([0; 3], 0)
        } else if local {
            let v_e =
                normalize_raw_steps::<STEPS>(fit_i32_i64(p).0).map_or([0; 3], |u| u.map(|c| -c));
            (v_e, round30(dot60(n, v_e)).clamp(-(1 << 31), 1 << 31))
        } else {
            ([0, 0, ONE30], i64::from(n[2]))
        };
        let mut acc = self.ambient.map(u64::from);
        for (light, pr) in lights.lights.iter().zip(&self.products) {
            let (v_l, f) = match *light {
                ViewLight::Directional { to_light, .. } => (to_light, ATT_ONE),
                ViewLight::Point {
                    position,
                    attenuation,
                    ..
                } => {
                    if !POINT {
                        continue;
                    }
                    match towards_point::<STEPS>(position, attenuation, p) {
                        Some(t) => t,
                        None => continue,
                    }
                }
            };
            // cos(alpha) in I2F30 units, clipped to [0, 1]; 0 adds nothing.
            let ca = round30(dot60(n, v_l));
            if ca <= 0 {
                continue;
            }
            // In (0, 2^30]: fits a u32.
            let ca = ca.min(i64::from(ONE30)) as u32;
            // D, S < 2^32 and ca, pow <= 2^30: each product below 2^62, the
            // sum below 2^63 (54 fraction bits); t below 2^33 (U9F24).
            // Written out per channel: an array's `map` is an out-of-line
            // call per channel on a Cortex-M0.
            let [d, s] = [pr.diffuse, pr.specular];
            let t: [u64; 3] = if SPEC && pr.has_specular {
                let pow = self.power(ca, ne, v_l, v_e, local);
                [
                    mul_u32(d[0], ca) + mul_u32(s[0], pow),
                    mul_u32(d[1], ca) + mul_u32(s[1], pow),
                    mul_u32(d[2], ca) + mul_u32(s[2], pow),
                ]
            } else {
                [mul_u32(d[0], ca), mul_u32(d[1], ca), mul_u32(d[2], ca)]
            };
            for (a, t) in acc.iter_mut().zip(t) {
                let mut t = (t + (1 << 29)) >> 30;
                if POINT && f != ATT_ONE {
                    // t < 2^33 and f < 2^31: t f + 2^30 < 2^64.
                    t = (t * u64::from(f) + (1 << 30)) >> 31;
                }
                *a = a.saturating_add(t);
            }
            if SPEC && acc.iter().all(|&a| a >= SUM_ONE) {
                // Every channel saturates; further lights only add (a
                // shortcut worth its test where a light may cost a power).
                break;
            }
        }
        acc
    }

    /// `cos(psi)^n`, `I2F30` raw in [0, 2^30], for `cos(alpha) = ca`
    /// (`I2F30`, in (0, 2^30]) and `n . V_e = ne` (in [-2^31, 2^31]).
    #[cfg(feature = "lighting")]
    #[inline]
    fn power(&self, ca: u32, ne: i64, v_l: [i32; 3], v_e: [i32; 3], local: bool) -> u32 {
        if self.n == 0 {
            // cos(psi)^0 = 1, also for cos(psi) = 0.
            return ONE30 as u32;
        }
        let le = if local {
            dot60(v_l, v_e)
        } else {
            i64::from(v_l[2]) << 30
        };
        // 2 ca ne: 2 ca <= 2^31 (a u32) and |ne| <= 2^31, at most 2^62
        // (mul_i64_u32's bound); |le| <= 3 * 2^60: the difference is below
        // 2^63.
        let cpsi = round30(mul_i64_u32(ne, 2 * ca) - le);
        if cpsi <= 0 {
            return 0;
        }
        let x = I2F30::from_bits(cpsi.min(i64::from(ONE30)) as i32);
        // TABLE is a constant: the untaken branch is compiled out of every
        // shader.
        let pow = match &self.table {
            Some(t) if TABLE > 0 => t.eval(x),
            _ => powi_unit(x, self.n),
        };
        // In [0, 2^30].
        pow.to_bits() as u32
    }
}
