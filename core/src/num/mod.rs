//! Fixed-point functions for lighting and projection, integer-only.
//!
//! Each function family lives in its own file and states its input range,
//! its output format and a bound on its error given the fixed-point input
//! exactly (the host tests compare every one against `f64`):
//!
//! | function | input | output | bound |
//! |---|---|---|---|
//! | [`rsqrt`] | `u64` integer `s > 0` | [`Rsqrt`]: `U1F31` mantissa in [1/2, 1] x 2^exp | relative 3 x 2^-31 |
//! | [`normalize`] / [`normalize_raw`] | three `I16F16` (or any common scale, raw `i32`) | unit vector, `I2F30` | 2 LSB (2^-29) per component |
//! | [`normalize_wide`] / [`normalize_i64`] | three `i128` / `i64` (any common scale) | unit vector, `I2F30` | 3 LSB (3 x 2^-30) per component |
//! | [`powi_unit`] | `I2F30` clipped to [0, 1], `n: u32` | `I2F30` in [0, 1] | `(n - 1) 2^-33 + 2^-31` |
//! | [`PowTable`] | the same, `n` fixed per table of `2^B + 1` entries | `I2F30` in [0, 1] | `n (n - 1) 2^(-2B) / 8` plus [`powi_unit`]'s |
//! | [`recip_u64`] | integer `w >= 1` | [`Recip`] | relative 2^-30 |
//! | [`recip`] | `I16F16` `w > 0` | [`Recip`]: `U1F31` mantissa in (1/2, 1] x 2^exp | mantissa correctly rounded (relative 2^-31) |
//! | [`sin_cos`] / [`sin_cos_frac`] | `u32` angle, `turns / 2^32` of a turn (or `num / den` of a turn, [`turn_fraction`]) | sine and cosine, `I2F30` in [-1, 1] | 2 LSB (2^-29); exact at quarter turns and under mirroring |
//!
//! Why these formats: a unit vector's components lie in [-1, 1], which
//! `I2F30` holds with 30 fraction bits, so a dot product of two of them is
//! accurate to about 2^-29, and `cos^n` near 1 (whose slope is `n`, up to
//! 1024 = 2^10) still ends near 2^-19, far below the 2^-9 of one 8-bit color
//! step. Reciprocals are kept as mantissa and exponent because `1 / w` over the
//! clip-space range of `w` spans 31 binary orders of magnitude: no single fixed
//! format holds it to the 2^-24 relative accuracy a 2048-pixel viewport with
//! 8 subpixel bits needs.
//!
//! None of these functions divides: a Cortex-M0 has no division instruction.
//! Square roots and reciprocals come from a small table (computed at compile
//! time from the formula in its comment) refined by Newton-Raphson steps in
//! 32 x 32 -> 64-bit products (four 16-bit multiplies on a Cortex-M0, which
//! has no 64-bit multiply). None panics: out-of-range inputs are clipped by
//! the rule each function states or give `None`.

/// Whether the target is ARMv6-M (Cortex-M0 and M0+): no `UMULL`, `CLZ`
/// or divider, so the 64-bit products and shifts, the leading zeros and
/// some loops take their word forms there. Told apart by
/// `target_has_atomic = "32"`, which ARMv6-M lacks (no compare-and-swap)
/// and ARMv7-M has: ARM's target features, such as `thumb2`, are not
/// visible to `cfg` on a stable compiler. Tested as a constant, so both
/// forms are compiled on every target and the host's tests check the
/// Cortex-M0's arithmetic.
pub(crate) const ARMV6M: bool = cfg!(all(target_arch = "arm", not(target_has_atomic = "32")));

/// Whether the target divides 64-bit integers in one instruction (the
/// 64-bit cores: x86-64, AArch64): there a reciprocal that is defined as a
/// rounded quotient ([`recip`]'s mantissa, [`Divisor`]'s `V`) is that
/// quotient, the same integer the 32-bit cores reach by Newton steps and
/// corrections (both forms are compiled everywhere, and the host's tests
/// check that they agree).
pub(crate) const WIDE_DIVIDE: bool = cfg!(target_pointer_width = "64");

mod bits;
mod divisor;
mod pow;
mod recip;
mod rsqrt;
mod trig;
mod wide;

#[cfg(feature = "lighting")]
pub(crate) use bits::lz128;
pub(crate) use bits::{bit_length_i128, bit_length_i64};
pub(crate) use divisor::Divisor;
pub use pow::{powi_unit, PowTable};
pub use recip::{recip, recip_u64, Recip};
pub use rsqrt::{
    normalize, normalize_i64, normalize_i64_steps, normalize_raw, normalize_raw_steps,
    normalize_wide, rsqrt, rsqrt_steps, Rsqrt,
};
pub use trig::{sin_cos, sin_cos_frac, turn_fraction, HALF_TURN, QUARTER_TURN};
pub(crate) use wide::{
    mul_i32, mul_i32_s16, mul_i32_u16, mul_i64, mul_i64_i32, mul_i64_u32, mul_u32, mul_u32_i32,
    shl_i64_checked, shl_u64, shr_i64,
};
