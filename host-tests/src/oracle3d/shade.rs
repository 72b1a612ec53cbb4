//! The pixel stage: culling on the snapped triangle, coverage by the
//! screen-space oracle, and flat, Gouraud or Phong shading per sample.

use glam::DVec3;

use super::light::{to_255, Material, ViewLights};
use super::mesh::{Cull, Shading};
use super::screen::ScreenVertex;
use crate::oracle::{covered_samples, edge_function, guard_band, round_half_up, Sample};
use crate::oracle::{Config, Reject};

/// One covered sample of a lit triangle, before any rounding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment {
    /// Column.
    pub x: u16,
    /// Row.
    pub y: u16,
    /// Z interpolated from the vertices' 16-bit Z values.
    pub z: f64,
    /// R, G, B on the 8-bit scale (`I * 255` with `I` clamped to `[0, 1]`).
    pub rgb: [f64; 3],
    /// The material's alpha on the 8-bit scale, `alpha * 255`.
    pub alpha: f64,
}

impl Fragment {
    /// Z rounded half up.
    pub fn rounded_z(&self) -> u16 {
        // A convex combination of u16 values rounds into 0..=65535.
        round_half_up(self.z) as u16
    }

    /// R, G, B, A rounded half up (`round(x * 255)`).
    pub fn rounded_color(&self) -> [u8; 4] {
        let [r, g, b] = self.rgb;
        // Every value lies in [0, 255].
        [r, g, b, self.alpha].map(|c| round_half_up(c).clamp(0.0, 255.0) as u8)
    }
}

/// How one screen triangle is shaded.
#[derive(Clone, Copy, Debug)]
pub struct Shader<'a> {
    /// The method.
    pub shading: Shading,
    /// The culling rule.
    pub cull: Cull,
    /// The material.
    pub material: &'a Material,
    /// The lights in view space.
    pub lights: &'a ViewLights,
    /// Flat only: the clamped intensity of the whole (unclipped) triangle.
    pub flat: DVec3,
}

/// Whether the snapped triangle `v` faces the camera: counter-clockwise as
/// seen by the camera is, with y down, a negative [`edge_function`].
pub fn is_front(v: &[ScreenVertex; 3]) -> bool {
    edge_function(v[0].snapped, v[1].snapped, v[2].snapped) < 0.0
}

/// `sum_k weights[k] a[k] / area2`.
fn lerp(s: &Sample, a: [f64; 3]) -> f64 {
    (s.weights[0] * a[0] + s.weights[1] * a[1] + s.weights[2] * a[2]) / s.area2
}

fn lerp3(s: &Sample, a: [DVec3; 3]) -> DVec3 {
    DVec3::new(
        lerp(s, a.map(|v| v.x)),
        lerp(s, a.map(|v| v.y)),
        lerp(s, a.map(|v| v.z)),
    )
}

/// The fragments of the screen triangle `v`, row-major; none when culled
/// (a zero-area triangle covers nothing either way).
///
/// # Errors
///
/// [`Reject::OutsideGuardBand`] if a snapped vertex lies outside the guard
/// band (the pipeline's clipping prevents it; a comparison that puts the
/// core's snapped vertices in `v` may meet it).
pub fn shade(
    v: &[ScreenVertex; 3],
    shader: &Shader,
    cfg: &Config,
) -> Result<Vec<Fragment>, Reject> {
    if !v.iter().all(|p| guard_band(p.snapped, cfg)) {
        return Err(Reject::OutsideGuardBand);
    }
    let drawn = match shader.cull {
        Cull::None => true,
        Cull::Back => is_front(v),
        Cull::Front => !is_front(v),
    };
    if !drawn {
        return Ok(Vec::new());
    }
    let samples = covered_samples(v.map(|p| p.snapped), cfg.width, cfg.height);
    let z = v.map(|p| f64::from(p.z));
    let alpha = to_255(shader.material.alpha);
    Ok(samples
        .iter()
        .map(|s| {
            let i = match shader.shading {
                Shading::Flat => shader.flat,
                Shading::Gouraud => lerp3(s, v.map(|p| p.intensity)),
                Shading::Phong => {
                    let n = lerp3(s, v.map(|p| p.normal)).normalize_or_zero();
                    let p = lerp3(s, v.map(|p| p.view));
                    shader.lights.intensity(shader.material, n, p)
                }
            };
            Fragment {
                x: s.x,
                y: s.y,
                z: lerp(s, z),
                rgb: i.to_array().map(to_255),
                alpha,
            }
        })
        .collect())
}
