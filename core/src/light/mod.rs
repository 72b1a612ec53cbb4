//! The Phong illumination model of the contract ("Illumination"), in fixed
//! point, in view space:
//!
//! ```text
//! I_c = I_a,c k_a O_a,c + sum f_att I_p,c (k_d O_d,c cos(alpha) + k_s O_s,c cos(psi)^n)
//! cos(alpha) = V_l . n  (clamped at 0; when it is 0 the light adds nothing)
//! cos(psi)   = V_r . V_e = 2 (n . V_l)(n . V_e) - V_l . V_e  (clamped at 0)
//! f_att      = 1 (directional), min(1, 1 / (c1 + c2 d + c3 d^2)) (point; 1 for a zero denominator)
//! ```
//!
//! [`Lights::new`] moves one frame's lights to view space (directions by
//! the view's linear part, then `V_l = normalize(-direction)`; positions by
//! the whole view transform). [`Lights::shader`] multiplies out, per light
//! and channel, the products `I_p k_d O_d` and `I_p k_s O_s` of one
//! material, and [`Shader::intensity`] evaluates the model at a normal and a
//! view-space point, once per vertex (Gouraud) or per pixel (Phong).
//!
//! # Formats
//!
//! | value | format | range (accepted) | resolution |
//! |---|---|---|---|
//! | `k_a`, `k_d`, `k_s`, `O_a`, `O_d`, `O_s` | `I16F16` | [0, 1], else [`LightError::OutOfRange`] | 2^-16 |
//! | `I_a`, `I_p` (light colors) | `I16F16` | [0, 256), else [`LightError::OutOfRange`] | 2^-16 |
//! | `c1`, `c2`, `c3` | `I16F16` | [0, 2^15), negative: [`LightError::OutOfRange`] | 2^-16 |
//! | `n` (exponent) | `u32` | 0 ..= [`MAX_EXPONENT`] = 1024, else [`LightError::ExponentTooLarge`] | 1 |
//! | directions, positions, `p` | `I32F32` (raw `i64` for `p`) | all | 2^-32 |
//! | unit vectors `n`, `V_l`, `V_e` | `I2F30` raw `i32` | components in [-1, 1] | 2^-30 |
//! | dot products | 60 fraction bits in `i64`, then `I2F30` | [-3, 3] | 2^-60, 2^-30 |
//! | products `I k O` per light and channel | `U8F24` in `u32` | [0, 256) | 2^-24 (rounded to nearest) |
//! | `D cos(alpha) + S cos(psi)^n` | 54 fraction bits in `u64`, then `U9F24` | [0, 512) | 2^-24 |
//! | `f_att` | `U1F31` in `u32` | [0, 1] | 2^-31 |
//! | distance `d` | 32-bit mantissa, power-of-two exponent | (0, 2^33) | relative 2^-29 |
//! | `c1 + c2 d + c3 d^2` | `u128`, 32 fraction bits | [0, 2^118) | 2^-32 |
//! | sum `I_c` | `u64`, 24 fraction bits, saturating | [0, 2^40) | 2^-24 |
//! | result | `u16` "8.8" of the 8-bit scale | 0 ..= 65280 | 1/256 of an 8-bit step |
//!
//! The result is `round(clamp(I_c, 0, 1) * 255 * 256)`, half up.
//!
//! # Error bound
//!
//! Against the model in `f64` evaluated from the same fixed-point inputs,
//! for `n <= 1024`, in units of the 8.8 result (1/256 of an 8-bit step):
//! at most `0.51 + 2.3 k` with `k` lights, of which 0.5 is the final
//! rounding. Per light:
//!
//! - the unit vectors `V_l`, `V_e` are within 3 LSB of `I2F30` per
//!   component (`normalize_raw` and the shift that brings a wide vector to
//!   `i32`), `5.2 * 2^-30` in length; so `cos(alpha)` and `n . V_e` are
//!   within `5.7 * 2^-30` (with their rounding), `V_l . V_e` within
//!   `10.4 * 2^-30`, and `cos(psi) = 2 (n . V_l)(n . V_e) - V_l . V_e`
//!   within `34 * 2^-30` (2^-24.9);
//! - the specular term `S x^n` (`S = I_p k_s O_s < 256`) matters only where
//!   it is below 1 (beyond, the channel saturates: every term is
//!   nonnegative); there its slope `n S x^(n-1) <= n / x` is at most
//!   `n 256^(1/n) <= 1030`, so it moves by at most `1030 * 34 * 2^-30`,
//!   2.1 units; the power's own rounding adds below 0.02 units there
//!   (the relative errors of the squarings, weighted by the exponents
//!   still to come, sum to under `1400 * 2^-33`);
//! - the diffuse term `D cos(alpha)` (`D < 256`) moves by at most
//!   `256 * 5.7 * 2^-30`, 0.09 units; the products, `f_att` (relative
//!   error below 2^-28) and the roundings to `2^-24` add below 0.03.
//!
//! Measured over 190,000 random evaluations against the oracle
//! (`host-tests/tests/lighting.rs`): max 0.64, mean 0.2 units, that is the
//! rounding plus at most 0.14. The bound assumes a point light at least 1/4
//! from the point (see [`Lights::new`] for closer ones); where `cos(alpha)`
//! is within `6 * 2^-30` of 0 the model's own step (the specular term
//! appears with `cos(alpha) > 0`) may fall on the other side.
//!
//! # Cost
//!
//! No division (a Cortex-M0 has none): unit vectors and distances come
//! from [`crate::num::rsqrt`], the attenuation's reciprocal from
//! [`crate::num::recip_u64`], powers from [`crate::num::powi_unit`].
//! Directional lights skip the distance and the attenuation, a point light
//! with `c2 = c3 = 0` uses its constant `f_att` computed once, the specular
//! term is skipped when `k_s O_s I_p = 0` or `cos(alpha) = 0`, and the
//! infinite viewer's `V_e = (0, 0, 1)` turns its dot products into a
//! component read.
//!
//! # Specialized evaluation
//!
//! [`Shader::intensity_with`] takes three flags, each the promise that a
//! term is absent, so that its code is compiled out of the per-pixel loop
//! rather than tested per light and pixel. A flag set to `true` leaves the
//! term to the run-time tests above ([`Shader::intensity`] is
//! `intensity_with::<true, true, true>`); one set to `false` skips:
//!
//! | flag `= false` | skips | valid when |
//! |---|---|---|
//! | `SPEC` | `V_e`, `n . V_e`, `cos(psi)`, `cos(psi)^n` and the `S cos(psi)^n` products: each light adds `D cos(alpha)` alone | `!`[`Shader::has_specular`] (`I_p k_s O_s = 0` for every light and channel) |
//! | `POINT` | `V_l` from the point, the distance, `f_att` and its multiply: every light is directional (a point light is skipped) | `!`[`Shader::has_point_lights`] |
//! | `LOCAL` | the normalization of `-p` and the dot products with `V_e`: `V_e = (0, 0, 1)` | `!`[`Shader::is_local`] |
//!
//! With valid flags the arithmetic is that of [`Shader::intensity`], step
//! for step, so the result is the same bit for bit (the unit tests check
//! every valid combination on random shaders). With invalid ones the result
//! misses the skipped terms but is computed without panic or overflow.
//! A Phong pixel lit by one directional light with `k_s = 0`
//! (`intensity_with::<false, false, false>`) costs one dot product, three
//! `32 x 32 -> 64`-bit products and the final rounding (on ARMv6-M every
//! such product is four `16 x 16`-bit multiplies rather than a call of the
//! `64 x 64`-bit `__aeabi_lmul`); on the host it takes about half the time
//! of the general path (`host-tests/tests/light_kernels.rs` prints both).
//!
//! # Gouraud for a Phong triangle
//!
//! [`Shader::gouraud_bound`] bounds, for one triangle's three vertex
//! normals, how far Gouraud shading (the model at the vertices,
//! interpolated) can be from Phong shading (the model at the renormalized
//! interpolated normal), so that a draw may shade a Phong triangle the
//! cheaper way where the two cannot differ visibly. Its doc comment
//! derives the bound. Measured (`host-tests/tests/light_kernels.rs`, 6,000
//! random triangles of spreads up to 40 degrees): the largest sampled
//! difference reaches 0.97 of the bound; diffuse-only triangles with
//! normals within 2 degrees get at most 12 units (1/20 of an 8-bit step).
//!
//! # The `lighting` feature
//!
//! Without it the model is its ambient term `I_a k_a O_a` alone:
//! [`Lights::new`] rejects a non-empty light list with
//! [`LightError::LightingDisabled`], [`Shader::intensity_with`] returns the
//! ambient term (the value a build with the feature gives without lights),
//! and no diffuse, specular, attenuation or `cos^n` code is compiled in.

#[cfg(feature = "lighting")]
mod attenuation;
mod bound;
mod lights;
mod material;
mod model;

pub use lights::{Light, Lights, Viewer};
pub use material::{Material, Shader};

/// The largest specular exponent `n` a [`Material`] may have.
///
/// The error of `cos(psi)^n` grows with `n` (its slope is `n` near 1); at
/// 1024 the model stays within the bound of the module docs, and the
/// contract asks for exponents up to 1024. A larger `n` is
/// [`LightError::ExponentTooLarge`].
pub const MAX_EXPONENT: u32 = 1024;

/// Why lights or a material could not be set up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightError {
    /// More lights than the capacity `L` of [`Lights`].
    TooManyLights,
    /// A directional light's direction is zero (after the view transform).
    ZeroDirection,
    /// A material's exponent exceeds [`MAX_EXPONENT`].
    ExponentTooLarge,
    /// A coefficient, color or attenuation coefficient is outside the
    /// range of the module docs' table, or a moved direction or position
    /// leaves `I32F32`.
    OutOfRange,
    /// Lights given to a build without the `lighting` feature, whose model
    /// is its ambient term alone.
    LightingDisabled,
}

impl core::fmt::Display for LightError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::TooManyLights => "more lights than the capacity",
            Self::ZeroDirection => "a directional light has a zero direction",
            Self::ExponentTooLarge => "the specular exponent exceeds MAX_EXPONENT",
            Self::OutOfRange => "a light or material value is outside its documented range",
            Self::LightingDisabled => "lights given to a build without the lighting feature",
        })
    }
}

impl core::error::Error for LightError {}

#[cfg(feature = "lighting")]
/// `I2F30` one, the length of a unit vector's component along an axis.
const ONE30: i32 = 1 << 30;

/// The three `i128` components shifted right (towards -infinity) by the
/// smallest `k` that brings each into `i32`, and `k`.
///
/// Each component moves by less than `2^k`, at most `2^-30` of the largest
/// one (which has at least 31 bits when `k > 0`).
#[cfg(feature = "lighting")]
fn fit_i32(v: [i128; 3]) -> ([i32; 3], u32) {
    let bits = crate::num::bit_length_i128(&v);
    let k = bits.saturating_sub(31);
    // After the shift every component lies in [-2^31, 2^31): fits an i32.
    (v.map(|c| (c >> k) as i32), k)
}

/// [`fit_i32`] of `i64` components, in 64-bit words: the same shift and
/// the same values (`k <= 33`).
#[cfg(feature = "lighting")]
#[inline]
fn fit_i32_i64(v: [i64; 3]) -> ([i32; 3], u32) {
    let bits = crate::num::bit_length_i64(&v);
    let k = bits.saturating_sub(31);
    // After the shift every component lies in [-2^31, 2^31): fits an i32.
    let f = |c: i64| shr_i64(c, k) as i32;
    ([f(v[0]), f(v[1]), f(v[2])], k)
}

#[cfg(feature = "lighting")]
/// The squared length of an `i32` triple: each square at most 2^62, the
/// sum at most `3 * 2^62 < 2^64`.
fn norm2(v: [i32; 3]) -> u64 {
    v.iter()
        .map(|&c| mul_u32(c.unsigned_abs(), c.unsigned_abs()))
        .sum()
}

#[cfg(feature = "lighting")]
/// `sum a_i b_i` of two `I2F30`-scale raw triples, exact, in 60 fraction
/// bits (for unit vectors).
///
/// With `|a_i| <= 2^31` and `|b_i| <= 2^30` each product is at most 2^61
/// and the sum at most `3 * 2^61 < 2^63`: fits an `i64`.
#[inline]
fn dot60(a: [i32; 3], b: [i32; 3]) -> i64 {
    // Each i32 x i32 product is below 2^62 in magnitude; see above for the sum.
    mul_i32(a[0], b[0]) + mul_i32(a[1], b[1]) + mul_i32(a[2], b[2])
}

#[cfg(feature = "lighting")]
/// A 60-fraction-bit value rounded to 30 fraction bits (half up).
///
/// `x + 2^29` cannot overflow for `|x| < 2^63 - 2^29`, which every dot
/// product of [`dot60`] satisfies.
#[inline]
fn round30(x: i64) -> i64 {
    (x + (1 << 29)) >> 30
}

/// The products, from `crate::num` (16-bit halves on a Cortex-M0).
#[cfg(feature = "lighting")]
use crate::num::{mul_i32, mul_u32, shr_i64};

#[cfg(test)]
mod tests;
