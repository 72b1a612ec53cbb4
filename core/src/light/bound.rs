//! How far Gouraud shading of a triangle can be from its Phong shading:
//! [`Shader::gouraud_bound`].

#[cfg(feature = "lighting")]
use super::lights::ViewLight;
use super::Shader;
#[cfg(feature = "lighting")]
use super::{dot60, norm2, Viewer, ONE30};
#[cfg(feature = "lighting")]
use crate::num::{normalize_i64, powi_unit};

/// The bound's margin for the fixed-point evaluations it compares, in
/// 8.8 units: 1 for the two final roundings (0.5 each), and per light 1
/// more ([`margin`]).
const MARGIN_BASE: u32 = 1;

/// `1 + k` units for `k` lights: the two final roundings to 8.8 (0.5
/// each), and per light the diffuse term's own error in the two
/// evaluations (0.12 each, see the module docs' error bound), the
/// rounding of the products `I_p k O` to `U8F24` (below `2^-25 * 65280 <
/// 0.002` units each) and the `I2F30` light direction's error in the
/// diffuse term (`6 * 2^-30` of `D < 256`, below 0.1 units).
#[cfg(feature = "lighting")]
fn margin(k: usize) -> u64 {
    u64::from(MARGIN_BASE) + k as u64
}

/// How far the `I2F30` `V_l` of [`super::Lights`] may be from the exact
/// unit vector, in `2^-30`: 3 LSB per component, `3 sqrt(3) < 6` in
/// length; so `n . V_l` moves by at most 6 for a unit `n`.
#[cfg(feature = "lighting")]
const L_ERR: i64 = 6;

/// The error of the fixed-point model's `cos(psi)`, `34 * 2^-30` (module
/// docs), plus that of a Phong pixel's renormalized normal (3 LSB per
/// component, 5.2 in length, moving `cos(psi)` by at most `4 * 5.2`),
/// rounded up: added to the largest `cos(psi)` so that the specular bound
/// covers the core's evaluation too.
#[cfg(feature = "lighting")]
const COS_PSI_ERR: i64 = 64;

/// Normals whose squared length is farther than this (`2^-20`, in
/// `2^-60`) from 1 are not unit vectors: [`Shader::gouraud_bound`] gives
/// `None`. [`crate::num::normalize_raw`]'s 2 LSB per component are below
/// `2^-27`.
#[cfg(feature = "lighting")]
const UNIT_TOL: u64 = 1 << 40;

/// `2^60`, one in 60 fraction bits.
#[cfg(feature = "lighting")]
const ONE60: i64 = 1 << 60;

/// `ceil(x / 2^30)` of a 60-fraction-bit value: 30 fraction bits, rounded
/// up (the shift floors, also for negative `x`). `x + 2^30 - 1` cannot
/// overflow for the callers' `|x| < 2^62`.
#[cfg(feature = "lighting")]
fn ceil30(x: i64) -> i64 {
    (x + (1 << 30) - 1) >> 30
}

/// `floor(sqrt(x))`, digit by digit (two bits of `x` a step, no
/// division, unlike `u64::isqrt` on a target without a divider).
///
/// The invariant of the classic method: `r` holds the root found so far,
/// shifted, and `x` the remainder; `r + bit <= 2^63` and every subtraction
/// leaves `x >= 0`.
#[cfg(feature = "lighting")]
pub(super) fn isqrt(mut x: u64) -> u64 {
    let mut r = 0u64;
    let mut bit = 1u64 << 62;
    while bit > x {
        bit >>= 2;
    }
    while bit != 0 {
        if x >= r + bit {
            x -= r + bit;
            r = (r >> 1) + bit;
        } else {
            r >>= 1;
        }
        bit >>= 2;
    }
    r
}

/// `ceil(sqrt(x))` of `x` in [0, 2^62]: with `r = floor(sqrt(x)) <= 2^31`,
/// `r^2 <= 2^62` cannot overflow.
#[cfg(feature = "lighting")]
fn ceil_sqrt(x: u64) -> u64 {
    let r = isqrt(x);
    if r * r < x {
        r + 1
    } else {
        r
    }
}

/// An upper bound of `cos(max(0, theta - beta))`, `I2F30` raw, from `x >=
/// cos(theta)` (`I2F30` raw) and the cosine `cb` (exact) and an upper
/// bound `sb` of the sine of an angle `beta` in [0, pi] (both 60 fraction
/// bits; `sb >= 0`).
///
/// `theta' = acos(x) <= theta` and `beta` (the angle of cosine `cb`) give
/// `theta' - beta <= theta - beta`, and `cos` decreases on [0, pi]: where
/// `theta' <= beta` (`x >= cb`) the bound is 1, elsewhere `cos(theta' -
/// beta) = x cb + sin(theta') sin(beta) <= x cb + ceil(sqrt(1 - x^2)) sb`
/// (both sines nonnegative), computed exactly in `i128` (`|x cb| <= 2^30
/// 2^61`, `sin sb <= 2^31 2^62`) and rounded up.
#[cfg(feature = "lighting")]
fn cos_sub_up(x: i64, cb: i64, sb: i64) -> i64 {
    let one = i64::from(ONE30);
    if x >= one || i128::from(x) << 30 >= i128::from(cb) {
        return one;
    }
    let x = x.max(-one);
    // x^2 <= 2^60: the root is at most 2^30.
    let sin_t = ceil_sqrt((ONE60 - x * x) as u64) as i64;
    let v = i128::from(x) * i128::from(cb) + i128::from(sin_t) * i128::from(sb);
    // 90 fraction bits to 30, rounded up; |v| < 2^94 so the add cannot
    // overflow and the quotient fits an i64.
    let up = ((v + (1i128 << 60) - 1) >> 60) as i64;
    up.clamp(-one, one)
}

/// `ceil(a b 65280 / 2^54)`: a `U8F24` product `a` times a 30-fraction-bit
/// factor `b` in 8.8 units. `a < 2^32`, `b < 2^32` and `65280 < 2^16`: the
/// product is below 2^80, exact in `u128`; the result below 2^26.
#[cfg(feature = "lighting")]
fn units(a: u32, b: u64) -> u64 {
    let p = u128::from(a) * u128::from(b) * 65280;
    ((p + (1 << 54) - 1) >> 54) as u64
}

impl<const L: usize, const STEPS: u32, const TABLE: usize> Shader<'_, L, STEPS, TABLE> {
    /// An upper bound on how far Gouraud shading of a triangle can be from
    /// its Phong shading, for the three unit vertex normals `normals`
    /// (`I2F30` raw, as the pipeline gives them): in 8.8 units (65280 =
    /// intensity 1, the units of [`Shader::intensity`]), the largest over
    /// the channels of
    ///
    /// ```text
    /// | I(normalize(w0 n0 + w1 n1 + w2 n2)) - (w0 I(n0) + w1 I(n1) + w2 I(n2)) |
    /// ```
    ///
    /// over all barycentric weights `w` (`w_i >= 0`, `sum w_i = 1`), where
    /// `I` is the model before the clamp to 1, plus `1 + k` units for `k`
    /// lights for the fixed-point evaluations' own rounding (the two final
    /// roundings, the diffuse terms' error, the products'). The ambient
    /// term cancels.
    ///
    /// The bound also covers the clamp of the contract's shading (Gouraud
    /// clamps each vertex's `I` to 1 before interpolating, Phong the
    /// pixel's): for a channel whose `I` may exceed 1 somewhere on the
    /// triangle it adds the most by which it may (see the derivation), so
    /// it bounds the clamped difference, and the core's fixed-point
    /// [`Shader::intensity`] on either side, as well as the unclamped one.
    ///
    /// `None` where it cannot bound: a point light or a local viewer (then
    /// `I` depends on the point as well), normals not of unit length
    /// (squared length off by more than `2^-20`) or more than 60 degrees
    /// apart. Without lights (or without the `lighting` feature) `I` is a
    /// constant and the bound is 1 for any normals.
    ///
    /// # Derivation
    ///
    /// With directional lights and the infinite viewer `I` depends on the
    /// normal alone; the terms are bounded light by light and summed. Let
    /// `m = sum w_i n_i`, `c = min n_i . n_j` (`i != j`), `q = min |n_i|^2`.
    ///
    /// - Length: `|m|^2 = sum w_i^2 |n_i|^2 + sum_(i != j) w_i w_j n_i .
    ///   n_j`, at least `q S + c (1 - S)` with `S = sum w_i^2` in [1/3, 1],
    ///   linear in `S`, so `|m|^2 >= M = min(q, (q + 2c) / 3)`; with `delta
    ///   = 1 - M`, `1 - |m| <= 1 - sqrt(1 - delta) = delta / (1 + sqrt(1 -
    ///   delta))`, at most `delta / (2 - delta) <= delta / 2 + delta^2 / 2`
    ///   (for `delta` in [0, 1]). And `|m| - 1 <= max |n_i| - 1 <= eta = max ||n_i|^2 - 1|`.
    ///   So `|1 - |m|| <= e_m = delta / 2 + delta^2 / 2 + eta`.
    /// - The cap: every normalized interpolant lies in the spherical cap of
    ///   centre `a = normalize(n0 + n1 + n2)` and angular radius `rho`,
    ///   `cos(rho) = min_i a . n_i / |n_i|` (a cap of radius below 90
    ///   degrees is convex on the sphere). Computed from the `I2F30` `a` as
    ///   it is, rounded down by the error of its length.
    /// - Diffuse, `g(n) = max(0, n . V_l)` (`D = I_p k_d O_d`): with `x_i =
    ///   n_i . V_l`, Gouraud gives `G = sum w_i max(0, x_i)` and Phong `P =
    ///   max(0, m . V_l) / |m|`. When every `x_i >= 0`, `G = m . V_l` and
    ///   `P - G = g(m / |m|) (1 - |m|)`, at most `g_max e_m` in magnitude,
    ///   `g_max = cos(max(0, phi - rho)) >= g` over the cap (`cos(phi) = a .
    ///   V_l`). Else `G - P |m|` lies in `[0, max_i max(0, x_i)]` (`g` is
    ///   convex and positively homogeneous), so `G - P` lies in `[-g_max
    ///   e_m, max_i max(0, x_i) + g_max eta]`. The diffuse bound is `D`
    ///   times the larger end.
    /// - Specular (`S = I_p k_s O_s`): the term lies in `[0, S s_max]` at
    ///   every normal of the cap, `s_max = max(0, cos(psi))^n` at the cap's
    ///   largest `cos(psi) = V_r . V_e`; Gouraud's and Phong's values lie in
    ///   that interval, so they differ by at most `S s_max`. Moving `n` by
    ///   an angle `rho` turns `V_r = 2 (n . V_l) n - V_l` (the half turn of
    ///   `V_l` about `n`) by at most `2 rho`, so `V_r . V_e <=
    ///   cos(max(0, theta0 - 2 rho))` with `cos(theta0) = V_r(a) . V_e`,
    ///   evaluated as `cos(theta0) cos(2 rho) + sin(theta0) sin(2 rho)`
    ///   where `theta0 > 2 rho`. Where that is at most 0 (and `n >= 1`) the
    ///   term is 0 over the whole cap. For `n = 0` the term is `S` wherever
    ///   `cos(alpha) > 0`: 0 when the whole cap is lit (`cos(phi + rho) >
    ///   0`, with a margin), else `S`.
    ///
    /// - The clamp `f(x) = min(x, 1)` is 1-Lipschitz, and for vertex
    ///   values `I_i` with `G = sum w_i I_i`, `f(G) - sum w_i f(I_i) = sum
    ///   w_i max(0, I_i - 1) - (G - f(G))` lies in `[0, max_i max(0, I_i -
    ///   1)]`; so `|f(P) - sum w_i f(I_i)| <= |P - G| + max(0, I_max - 1)`
    ///   with `I_max` the largest `I` over the cap (the ambient term plus
    ///   `D g_max + S` times the largest specular factor, per light).
    ///
    /// Every step rounds towards a larger bound: lower bounds of `c`, `q`
    /// and `cos(rho)`, upper bounds of the sines and cosines (integer
    /// square roots rounded up), `x^n` by [`crate::num::powi_unit`] plus its
    /// error bound, the products in 8.8 units rounded up. The largest
    /// `cos(psi)` also gets the core's own `cos(psi)` error (`34 * 2^-30`,
    /// and 21 more for a pixel's renormalized normal) and that of `V_l` (`6 * 2^-30`, so the bound holds for the exact
    /// light direction too), and the vertex normals' length error: so the
    /// specular bound covers the fixed-point evaluations as well, except a
    /// `TABLE` shader's tabulated `cos^n` (its own error, see
    /// [`crate::num::PowTable`], comes on top).
    ///
    /// # Cost
    ///
    /// A few dozen `i64` and `i128` products, one normalization and one
    /// integer square root per triangle, up to two more square roots per
    /// light, no division; a [`crate::num::powi_unit`] per specular
    /// light.
    ///
    /// ```
    /// use fixel::fixed::types::{I16F16, I32F32};
    /// use fixel::geom::Affine;
    /// use fixel::light::{Light, Lights, Material, Viewer};
    ///
    /// let o = I16F16::ONE;
    /// let sun = Light::Directional { direction: [0, 0, -1].map(I32F32::from_num), color: [o; 3] };
    /// let lights = Lights::<1>::new([I16F16::ZERO; 3], &[sun], Viewer::Infinite, &Affine::IDENTITY)?;
    /// let m = Material {
    ///     ka: I16F16::ZERO,
    ///     kd: o,
    ///     ks: I16F16::ZERO,
    ///     n: 1,
    ///     ambient_color: [o; 3],
    ///     diffuse_color: [o; 3],
    ///     specular_color: [o; 3],
    ///     alpha: 255,
    /// };
    /// let s = lights.shader(&m)?;
    /// let up = [0, 0, 1 << 30];
    /// // Equal normals: Gouraud is Phong, up to the rounding margin.
    /// assert_eq!(s.gouraud_bound(&[up; 3]), Some(2));
    /// // Normals tilted by 1.4 degrees from `up` (2 degrees apart): 1 - |m|
    /// // is at most about 2^-13 (13 units, 1/20 of an 8-bit step), plus the margin.
    /// let (sin, cos) = (26_233_852, 1_073_421_301); // of 1.4 degrees, times 2^30
    /// let b = s.gouraud_bound(&[up, [sin, 0, cos], [0, sin, cos]]);
    /// assert!(b.is_some_and(|b| (13..=16).contains(&b)), "{b:?}");
    /// // Not unit normals.
    /// assert_eq!(s.gouraud_bound(&[[0; 3], up, up]), None);
    /// # Ok::<(), fixel::light::LightError>(())
    /// ```
    pub fn gouraud_bound(&self, normals: &[[i32; 3]; 3]) -> Option<u32> {
        #[cfg(feature = "lighting")]
        {
            self.gouraud_bound_lit(normals)
        }
        #[cfg(not(feature = "lighting"))]
        {
            let _ = normals;
            Some(MARGIN_BASE)
        }
    }

    /// [`Shader::gouraud_bound`] with lights.
    #[cfg(feature = "lighting")]
    fn gouraud_bound_lit(&self, normals: &[[i32; 3]; 3]) -> Option<u32> {
        let lights = self.lights;
        if lights.lights.is_empty() {
            return Some(MARGIN_BASE);
        }
        if lights.any_point || lights.viewer == Viewer::Local {
            return None;
        }
        // Unit lengths: |n|^2 (exact, below 3 * 2^62) within 2^-20 of 1.
        // Then every component is below 2^30 + 2^11 in magnitude, so the
        // dot products below are below 3 * 2^61: dot60's bound holds.
        let mut q = u64::MAX;
        let mut eta60 = 0u64;
        for n in normals {
            let s = norm2(*n);
            let e = s.abs_diff(1 << 60);
            if e > UNIT_TOL {
                return None;
            }
            q = q.min(s);
            eta60 = eta60.max(e);
        }
        // eta in 2^-30, rounded up: at most 2^10.
        let eta = ((eta60 + (1 << 30) - 1) >> 30) as i64;
        let q = q as i64; // at most 2^60 + 2^40
        let c = dot60(normals[0], normals[1])
            .min(dot60(normals[1], normals[2]))
            .min(dot60(normals[0], normals[2]));
        if c < ONE60 / 2 {
            // More than 60 degrees apart.
            return None;
        }
        // delta = max(1 - q, ((1 - q) + 2 (1 - c)) / 3), in 2^-30 rounded
        // up: 1 - q in [-2^40, 2^40], 1 - c in [-2^41, 2^59]; the sum is
        // below 2^61.
        let one_q = ONE60 - q;
        let u = ceil30(one_q + 2 * (ONE60 - c));
        // ceil(u / 3) <= floor(u (2^32 + 2) / (3 2^32)) + 1 for u in
        // [0, 2^31): the product is below 2^63.
        let third = if u > 0 {
            (((u as u64) * 0x5555_5556) >> 32) as i64 + 1
        } else {
            0
        };
        // At most 2^29 (c >= 1/2).
        let delta = ceil30(one_q).max(third).max(0);
        // e_m = delta / 2 + delta^2 / 2 + eta, each rounded up (delta^2 <=
        // 2^58).
        let e_m = ((delta + 1) >> 1) + ((delta * delta + (1 << 31) - 1) >> 31) + eta;

        // The cap: a = normalize(n0 + n1 + n2) (three i32 sum exactly in
        // i64), 3 LSB per component; |a|^2 within eta_a of 1.
        let sum = [0, 1, 2].map(|k| normals.iter().map(|n| i64::from(n[k])).sum::<i64>());
        let a = normalize_i64(sum)?;
        let eta_a = ((norm2(a).abs_diff(1 << 60) + (1 << 30) - 1) >> 30) as i64;
        // cos(rho) >= a . n_i / (|a| |n_i|) >= a . n_i - 2 (eta_a + eta)
        // (a . n_i <= 1 + eta_a + eta, and |a| |n_i| <= 1 + eta_a + eta),
        // the shift rounding down.
        let dots = normals.map(|n| dot60(a, n));
        let cos_rho = (dots.iter().copied().min().unwrap_or(0) >> 30) - 2 * (eta_a + eta) - 1;
        let cos_rho = cos_rho.min(i64::from(ONE30));
        if cos_rho < i64::from(ONE30) / 2 {
            return None;
        }
        // sin(rho) rounded up; 1 - cos^2 in [0, 2^60 - 2^58].
        let sin_rho = ceil_sqrt((ONE60 - cos_rho * cos_rho) as u64) as i64;
        // cos(2 rho) = 2 cos^2 - 1 (exact, in [-2^59, 2^60]) and sin(2 rho)
        // <= 2 cos sin_up (at most 2^61), 60 fraction bits.
        let cos_2rho = 2 * cos_rho * cos_rho - ONE60;
        let sin_2rho = 2 * cos_rho * sin_rho;

        let mut bound = [margin(lights.lights.len()); 3];
        // The largest intensity over the cap, for the clamp: the ambient
        // term (U8F24, below 2^32) in 8.8 units, rounded up, and each
        // light's below.
        let mut high = self.ambient.map(|a| units(a, 1 << 30));
        for (light, pr) in lights.lights.iter().zip(&self.products) {
            let ViewLight::Directional { to_light: l, .. } = *light else {
                // No point lights (checked above).
                return None;
            };
            // Diffuse. cos(phi) = a . V_l / |a| <= a . V_l + eta_a, and the
            // exact V_l adds L_ERR.
            let al = dot60(a, l);
            let cos_phi = ceil30(al) + eta_a + L_ERR;
            let g_max = cos_sub_up(cos_phi, cos_rho << 30, sin_rho << 30).max(0);
            // g_max <= 2^30 and e_m <= 2^30: the product is at most 2^60.
            let mut d_term = (g_max * e_m + (1 << 30) - 1) >> 30;
            let x = normals.map(|n| dot60(n, l));
            if x.iter().any(|&x| x < L_ERR << 30) {
                // Signs may be mixed (with the exact V_l too).
                let top = ceil30(x.iter().copied().max().unwrap_or(0)).max(0);
                d_term = d_term.max(top + L_ERR + eta);
            }
            // Specular: the largest cos(psi)^n over the cap, 30 fraction
            // bits (0 when the term is 0 or constant over the cap).
            let s_max = if !pr.has_specular {
                0
            } else if self.n == 0 {
                // The whole cap lit: cos(phi + rho) = cos(phi) cos(rho) -
                // sin(phi) sin(rho) > 0, from cos(phi) rounded down.
                let cos_phi = (al >> 30) - eta_a - L_ERR;
                let lit = cos_phi > 0 && {
                    let sin_phi = ceil_sqrt((ONE60 - cos_phi * cos_phi).max(0) as u64) as i64;
                    // Each product at most 2^60; 16 LSB for the model's
                    // own cos(alpha) error (5.7 * 2^-30).
                    cos_phi * cos_rho - sin_phi * sin_rho > 16 << 30
                };
                if lit {
                    0
                } else {
                    u64::from(ONE30 as u32)
                }
            } else {
                // cos(theta0) = V_r(a / |a|) . V_e = 2 (a . V_l) a_z / |a|^2
                // - l_z: the i128 product |al a_z| < 2^92 rounded up; the
                // division by |a|^2 moves it by at most 4 eta_a.
                let t = 2 * i128::from(al) * i128::from(a[2]);
                let cos_t0 = ((t + (1i128 << 60) - 1) >> 60) as i64 - i64::from(l[2]) + 4 * eta_a;
                let x_up =
                    cos_sub_up(cos_t0, cos_2rho, sin_2rho) + 3 * L_ERR + 6 * eta + COS_PSI_ERR;
                let n = i64::from(self.n);
                if x_up <= 0 {
                    0
                } else if x_up >= i64::from(ONE30) {
                    // (1 + e)^n <= 1 + 2 n e for n e <= 1 (here n e <
                    // 2^10 2^-20).
                    (i64::from(ONE30) + 2 * n * (x_up - i64::from(ONE30))) as u64
                } else {
                    // x^n is increasing in x; powi_unit is within
                    // (n - 1) / 8 + 1/2 LSB of it.
                    let x = fixed::types::I2F30::from_bits(x_up as i32);
                    (i64::from(powi_unit(x, self.n).to_bits()) + ((n + 7) >> 3) + 1) as u64
                }
            };
            // The largest specular factor: cos(psi)^0 = 1 where lit.
            let s_high = if self.n == 0 {
                u64::from(ONE30 as u32)
            } else {
                s_max
            };
            // The largest diffuse factor, also at the vertex normals (not
            // quite unit: eta more).
            let g_high = (g_max + eta) as u64;
            let d_term = d_term as u64;
            for (c, (&d, &sp)) in pr.diffuse.iter().zip(&pr.specular).enumerate() {
                if let (Some(b), Some(h)) = (bound.get_mut(c), high.get_mut(c)) {
                    *b = b.saturating_add(units(d, d_term) + units(sp, s_max));
                    *h = h.saturating_add(units(d, g_high) + units(sp, s_high));
                }
            }
        }
        // The clamp: Phong clamps at the pixel, Gouraud at the vertices.
        // min(x, 1) is 1-Lipschitz, and for vertex values I_i and G = sum
        // w_i I_i, min(G, 1) - sum w_i min(I_i, 1) lies in [0, max_i
        // max(0, I_i - 1)]: the clamped difference is within the
        // unclamped one plus max(0, high - 1) (0 where the channel cannot
        // exceed 1).
        for (b, h) in bound.iter_mut().zip(high) {
            *b = b.saturating_add(h.saturating_sub(65280));
        }
        let worst = bound.iter().copied().max().unwrap_or(0);
        Some(u32::try_from(worst).unwrap_or(u32::MAX))
    }
}
