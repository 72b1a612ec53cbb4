//! The evaluation of the model at one normal and point.

use fixed::types::I2F30;

use super::attenuation::{Attenuation, ATT_ONE};
use super::lights::ViewLight;
use super::{dot60, fit_i32, norm2, round30, Shader, Viewer, ONE30};
use crate::num::{normalize_raw_steps, powi_unit, rsqrt_steps};

/// `1.0` of the `U9F24` sums.
const SUM_ONE: u64 = 1 << 24;

/// The unit vector from `p` towards the point light at `position` (both
/// view-space `I32F32` raw), `I2F30` raw, and `f_att` in `U1F31`; `None`
/// when the light is at `p` or fully attenuated.
#[inline]
fn towards_point<const STEPS: u32>(
    position: [i64; 3],
    attenuation: Attenuation,
    p: [i64; 3],
) -> Option<([i32; 3], u32)> {
    // Both below 2^63 in magnitude: the difference is below 2^64, exact in i128.
    let diff = [0, 1, 2].map(|i| i128::from(position[i]) - i128::from(p[i]));
    // v = diff 2^-k (k in [0, 34]); the shift moves V_l by at most 1 LSB.
    let (v, k) = fit_i32(diff);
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
    pub fn intensity(&self, n: [i32; 3], p: [i64; 3]) -> [u16; 3] {
        let lights = self.lights;
        let infinite = lights.viewer == Viewer::Infinite;
        // V_e, I2F30 raw: (0, 0, 1), or normalize(-p) (zero at the eye).
        // `normalize_raw` clips to [-1, 1], so the negation cannot overflow.
        // Without a specular term V_e is not needed (nor read from p).
        let v_e = if infinite {
            [0, 0, ONE30]
        } else if !self.any_specular {
            [0; 3]
        } else {
            normalize_raw_steps::<STEPS>(fit_i32(p.map(i128::from)).0)
                .map_or([0; 3], |u| u.map(|c| -c))
        };
        // n . V_e in I2F30 units, clipped to [-2^31, 2^31] (|n . V_e| <= 1
        // for unit vectors, up to rounding).
        let ne = if infinite {
            i64::from(n[2])
        } else {
            round30(dot60(n, v_e))
        }
        .clamp(-(1 << 31), 1 << 31);
        let mut acc = self.ambient.map(u64::from);
        for (light, pr) in lights.lights.iter().zip(&self.products) {
            let (v_l, f) = match *light {
                ViewLight::Directional { to_light, .. } => (to_light, ATT_ONE),
                ViewLight::Point {
                    position,
                    attenuation,
                    ..
                } => match towards_point::<STEPS>(position, attenuation, p) {
                    Some(t) => t,
                    None => continue,
                },
            };
            // cos(alpha) in I2F30 units, clipped to [0, 1]; 0 adds nothing.
            let ca = round30(dot60(n, v_l));
            if ca <= 0 {
                continue;
            }
            let ca = ca.min(i64::from(ONE30)) as u64;
            // cos(psi)^n, I2F30 raw in [0, 2^30].
            let mut pow = 0u64;
            if pr.has_specular {
                pow = if self.n == 0 {
                    // cos(psi)^0 = 1, also for cos(psi) = 0.
                    ONE30 as u64
                } else {
                    let le = if infinite {
                        i64::from(v_l[2]) << 30
                    } else {
                        dot60(v_l, v_e)
                    };
                    // 2 ca ne: ca <= 2^30 and |ne| <= 2^31, at most 2^62;
                    // |le| <= 3 * 2^60: the difference is below 2^63.
                    let cpsi = round30(2 * ca as i64 * ne - le);
                    if cpsi <= 0 {
                        0
                    } else {
                        let x = I2F30::from_bits(cpsi.min(i64::from(ONE30)) as i32);
                        // TABLE is a constant: the untaken branch is
                        // compiled out of every shader.
                        match &self.table {
                            Some(t) if TABLE > 0 => t.eval(x),
                            _ => powi_unit(x, self.n),
                        }
                        .to_bits() as u64
                    }
                };
            }
            for ((a, &d), &sp) in acc.iter_mut().zip(&pr.diffuse).zip(&pr.specular) {
                // D, S < 2^32 and ca, pow <= 2^30: each product below 2^62,
                // the sum below 2^63 (54 fraction bits); t below 2^33 (U9F24).
                let t = u64::from(d) * ca + u64::from(sp) * pow;
                let mut t = (t + (1 << 29)) >> 30;
                if f != ATT_ONE {
                    // t < 2^33 and f < 2^31: t f + 2^30 < 2^64.
                    t = (t * u64::from(f) + (1 << 30)) >> 31;
                }
                *a = a.saturating_add(t);
            }
            if acc.iter().all(|&a| a >= SUM_ONE) {
                // Every channel saturates; further lights only add.
                break;
            }
        }
        // min(I, 1) 255 * 256 = min(I, 1) 65280 in 8.8: at most 2^24 * 65280
        // < 2^40, plus the half; the result is at most 65280.
        acc.map(|a| ((a.min(SUM_ONE) * 65280 + (1 << 23)) >> 24) as u16)
    }
}
