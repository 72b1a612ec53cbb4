//! The diverging colour map of the kernel's weights: blue below zero,
//! red above, near-white at zero.

use plotters::style::RGBColor;

/// The colour at `-1`: a saturated blue (ColorBrewer RdBu's end).
pub const NEGATIVE: [u8; 3] = [33, 102, 172];
/// The colour at `0`: a light grey, so that zero cells stand out from the
/// white page.
pub const ZERO: [u8; 3] = [242, 242, 242];
/// The colour at `+1`: a saturated red.
pub const POSITIVE: [u8; 3] = [178, 24, 43];

/// The colour of `t` in `-1..=1` (clamped; NaN as zero): [`ZERO`] blended
/// linearly towards [`NEGATIVE`] or [`POSITIVE`] by `|t|`.
pub fn diverging(t: f64) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(-1.0, 1.0) };
    let end = if t < 0.0 { NEGATIVE } else { POSITIVE };
    let a = t.abs();
    // Both ends lie in 0..=255 and a in 0..=1, so the blend does too.
    core::array::from_fn(|i| (f64::from(ZERO[i]) * (1.0 - a) + f64::from(end[i]) * a).round() as u8)
}

/// `value` on the signed square-root scale of `range` (`value / range`
/// in `-1..=1`, then `sign * sqrt(|.|)`): small weights stay visible
/// beside the centre's large one.
pub fn signed_sqrt(value: f64, range: f64) -> f64 {
    if range <= 0.0 || !range.is_finite() {
        return 0.0;
    }
    let t = (value / range).clamp(-1.0, 1.0);
    t.signum() * t.abs().sqrt()
}

/// [`diverging`] as a plotters colour.
pub fn colour(t: f64) -> RGBColor {
    let [r, g, b] = diverging(t);
    RGBColor(r, g, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_middle() {
        assert_eq!(diverging(0.0), ZERO);
        assert_eq!(diverging(-1.0), NEGATIVE);
        assert_eq!(diverging(1.0), POSITIVE);
        assert_eq!(diverging(-7.0), NEGATIVE);
        assert_eq!(diverging(3.0), POSITIVE);
        assert_eq!(diverging(f64::NAN), ZERO);
        // Halfway: the mean of the ends, rounded.
        assert_eq!(diverging(0.5), [210, 133, 143]);
        assert_eq!(diverging(-0.5), [138, 172, 207]);
    }

    #[test]
    fn darkens_monotonically_away_from_zero() {
        let luma = |c: [u8; 3]| {
            0.2126 * f64::from(c[0]) + 0.7152 * f64::from(c[1]) + 0.0722 * f64::from(c[2])
        };
        for side in [-1.0, 1.0] {
            let l: Vec<f64> = (0..=20)
                .map(|i| luma(diverging(side * f64::from(i) / 20.0)))
                .collect();
            assert!(l.windows(2).all(|w| w[1] <= w[0]), "{side}: {l:?}");
        }
    }

    #[test]
    fn square_root_scale() {
        assert_eq!(signed_sqrt(0.25, 1.0), 0.5);
        assert_eq!(signed_sqrt(-0.04, 0.16), -0.5);
        assert_eq!(signed_sqrt(2.0, 1.0), 1.0);
        assert_eq!(signed_sqrt(1.0, 0.0), 0.0);
        assert_eq!(signed_sqrt(0.0, 1.0), 0.0);
    }
}
