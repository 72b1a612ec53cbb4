//! Lights, materials and the Phong illumination model of the contract (ARCHITECTURE.md), in f64.
//!
//! Lighting is done in view space: the scene's world-space light directions
//! and positions are moved there by the view matrix ([`ViewLights::new`]),
//! where the eye is the origin and the infinite viewer's direction is
//! `(0, 0, 1)`.

use glam::{DMat4, DVec3};

/// A light as a scene gives it, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// A light at infinity.
    Directional {
        /// The direction the light travels; `V_l` is its negation, normalized.
        direction: DVec3,
        /// `I_p` per channel R, G, B.
        color: DVec3,
    },
    /// A point light.
    Point {
        /// Position in world space.
        position: DVec3,
        /// `I_p` per channel R, G, B.
        color: DVec3,
        /// `[c1, c2, c3]` of `f_att = min(1, 1 / (c1 + c2 d + c3 d^2))`.
        attenuation: [f64; 3],
    },
}

/// Where the viewer is for the specular term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Viewer {
    /// `V_e` is the unit vector from the surface point towards the eye.
    Local,
    /// `V_e = (0, 0, 1)` in view space.
    Infinite,
}

/// A material's coefficients and colors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Ambient coefficient `k_a`.
    pub ka: f64,
    /// Diffuse coefficient `k_d`.
    pub kd: f64,
    /// Specular coefficient `k_s`.
    pub ks: f64,
    /// Specular exponent `n`.
    pub n: u32,
    /// `O_a` per channel.
    pub ambient_color: DVec3,
    /// `O_d` per channel.
    pub diffuse_color: DVec3,
    /// `O_s` per channel.
    pub specular_color: DVec3,
    /// Opacity in `[0, 1]`, stored as `round(alpha * 255)`.
    pub alpha: f64,
}

/// `f_att = min(1, 1 / (c1 + c2 d + c3 d^2))` at distance `d`.
///
/// A denominator of 0 gives `1 / 0 = inf`, so `f_att = 1`.
pub fn attenuation(c: [f64; 3], d: f64) -> f64 {
    (1.0 / (c[0] + c[1] * d + c[2] * d * d)).min(1.0)
}

/// A light moved to view space.
#[derive(Clone, Copy, Debug, PartialEq)]
enum ViewLight {
    Directional {
        to_light: DVec3,
        color: DVec3,
    },
    Point {
        position: DVec3,
        color: DVec3,
        attenuation: [f64; 3],
    },
}

/// The ambient light, the lights in view space and the viewer: everything
/// [`ViewLights::intensity`] needs besides the material and the surface.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewLights {
    ambient: DVec3,
    lights: Vec<ViewLight>,
    viewer: Viewer,
}

impl ViewLights {
    /// The world-space `lights` moved to view space by `view` (a rigid
    /// transform, so directions keep their angles and distances are kept).
    pub fn new(ambient: DVec3, lights: &[Light], viewer: Viewer, view: DMat4) -> Self {
        let lights = lights
            .iter()
            .map(|l| match *l {
                Light::Directional { direction, color } => ViewLight::Directional {
                    to_light: (-view.transform_vector3(direction)).normalize(),
                    color,
                },
                Light::Point {
                    position,
                    color,
                    attenuation,
                } => ViewLight::Point {
                    position: view.transform_point3(position),
                    color,
                    attenuation,
                },
            })
            .collect();
        Self {
            ambient,
            lights,
            viewer,
        }
    }

    /// The model's `I` per channel R, G, B before clamping, for unit normal
    /// `n` at view-space point `p`:
    ///
    /// ```text
    /// I = I_a k_a O_a + sum f_att I_p (k_d O_d cos(alpha) + k_s O_s cos(psi)^n)
    /// cos(alpha) = V_l . n (clamped at 0; when it is 0, specular is 0 too)
    /// cos(psi) = V_r . V_e (clamped at 0), V_r = 2 (n . V_l) n - V_l
    /// ```
    ///
    /// A point light at `p` itself has no direction and adds nothing, and a
    /// local viewer at `p` sees no specular term (the zero vectors give
    /// cosines of 0).
    pub fn intensity_unclamped(&self, m: &Material, n: DVec3, p: DVec3) -> DVec3 {
        let mut i = self.ambient * m.ka * m.ambient_color;
        let v_e = match self.viewer {
            Viewer::Local => (-p).normalize_or_zero(),
            Viewer::Infinite => DVec3::Z,
        };
        for l in &self.lights {
            let (v_l, color, f_att) = match *l {
                ViewLight::Directional { to_light, color } => (to_light, color, 1.0),
                ViewLight::Point {
                    position,
                    color,
                    attenuation: c,
                } => {
                    let to_light = position - p;
                    let d = to_light.length();
                    (to_light.normalize_or_zero(), color, attenuation(c, d))
                }
            };
            let cos_alpha = v_l.dot(n);
            if cos_alpha <= 0.0 {
                continue;
            }
            let v_r = 2.0 * cos_alpha * n - v_l;
            let cos_psi = v_r.dot(v_e).max(0.0);
            // n <= 2^31 - 1 for any exponent a scene uses (the contract asks up to 1024).
            let spec = cos_psi.powi(m.n as i32);
            i += f_att
                * color
                * (m.kd * m.diffuse_color * cos_alpha + m.ks * m.specular_color * spec);
        }
        i
    }

    /// [`Self::intensity_unclamped`] clamped to `[0, 1]` per channel.
    pub fn intensity(&self, m: &Material, n: DVec3, p: DVec3) -> DVec3 {
        self.intensity_unclamped(m, n, p)
            .clamp(DVec3::ZERO, DVec3::ONE)
    }
}

/// An intensity in `[0, 1]` on the 8-bit scale, unrounded: `x * 255`.
pub fn to_255(x: f64) -> f64 {
    x * 255.0
}

/// An intensity in `[0, 1]` as a byte: `round(x * 255)`, half up.
pub fn to_byte(x: f64) -> u8 {
    // x in [0, 1] gives 0..=255.
    crate::oracle::round_half_up(to_255(x)).clamp(0.0, 255.0) as u8
}
