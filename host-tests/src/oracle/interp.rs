//! Barycentric interpolation of Z and color at covered samples.

use super::coverage::Sample;
use super::{Shading, Triangle};

/// How close to a rounding tie `k + 1/2` a value must be for
/// [`is_near_tie`]. It flags exact ties and values within `1e-9` of one
/// (a non-tie lies at least `1 / (2D)`, as little as `2^-31`, from a tie);
/// the oracle's own rounding is exact either way (see [`crate::oracle`]), so
/// the flag only says where an implementation that rounds ties or nearly
/// tied values differently could be forgiven.
pub const NEAR_TIE: f64 = 1e-9;

/// One covered sample of a triangle drawn on its own, with its attributes
/// before any rounding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment {
    /// Column.
    pub x: u16,
    /// Row.
    pub y: u16,
    /// The interpolated depth.
    pub z: f64,
    /// R, G, B, A: interpolated (Gouraud) or the first vertex's (flat).
    pub color: [f64; 4],
}

impl Fragment {
    /// Z rounded half up, as the exact mode must store it.
    pub fn rounded_z(&self) -> u16 {
        // A convex combination of u16 values rounds into 0..=65535.
        round_half_up(self.z) as u16
    }

    /// The color rounded half up, as the exact mode must store it.
    pub fn rounded_color(&self) -> [u8; 4] {
        // Convex combinations of u8 values round into 0..=255.
        self.color.map(|c| round_half_up(c) as u8)
    }

    /// Whether Z or a channel is within [`NEAR_TIE`] of a rounding tie.
    pub fn near_tie(&self, shading: Shading) -> bool {
        is_near_tie(self.z)
            || (shading == Shading::Gouraud && self.color.iter().any(|&c| is_near_tie(c)))
    }
}

/// `floor(v + 1/2)`: round to nearest, ties towards positive infinity.
pub fn round_half_up(v: f64) -> f64 {
    (v + 0.5).floor()
}

/// Whether `v` is within [`NEAR_TIE`] of some `k + 1/2`.
pub fn is_near_tie(v: f64) -> bool {
    (v - v.floor() - 0.5).abs() < NEAR_TIE
}

/// `sum_k weights[k] * a[k] / area2`: exact numerator, one rounding.
fn lerp(s: &Sample, a: &[f64; 3]) -> f64 {
    (s.weights[0] * a[0] + s.weights[1] * a[1] + s.weights[2] * a[2]) / s.area2
}

/// The fragments of `tri` at samples `samples`, whose weights come from
/// `tri`'s snapped vertices.
pub(super) fn fragments(tri: &Triangle, samples: &[Sample]) -> Vec<Fragment> {
    let v = &tri.vertices;
    let z = v.map(|v| f64::from(v.z));
    // Per channel, the three vertex values.
    let channels = [0, 1, 2, 3].map(|c| v.map(|v| f64::from(v.color[c])));
    let flat = v[0].color.map(f64::from);
    let mut out = Vec::with_capacity(samples.len());
    for s in samples {
        let color = match tri.shading {
            Shading::Flat => flat,
            Shading::Gouraud => [
                lerp(s, &channels[0]),
                lerp(s, &channels[1]),
                lerp(s, &channels[2]),
                lerp(s, &channels[3]),
            ],
        };
        out.push(Fragment {
            x: s.x,
            y: s.y,
            z: lerp(s, &z),
            color,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_and_ties() {
        assert_eq!(round_half_up(2.5), 3.0);
        assert_eq!(round_half_up(-2.5), -2.0);
        assert_eq!(round_half_up(2.4999), 2.0);
        assert!(is_near_tie(7.5));
        assert!(is_near_tie(7.5 + 2f64.powi(-31)));
        assert!(!is_near_tie(7.5 + 1e-8));
        assert!(!is_near_tie(7.0));
    }
}
