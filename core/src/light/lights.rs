//! Lights as a scene gives them, and one frame's lights moved to view space.

use fixed::types::{I16F16, I32F32};
#[cfg(feature = "lighting")]
use heapless::Vec;

#[cfg(feature = "lighting")]
use super::attenuation::Attenuation;
use super::{LightError, Material, Shader};
use crate::geom::Affine;
#[cfg(feature = "lighting")]
use crate::num::normalize_wide;

/// A light as a scene gives it, in world space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Light {
    /// A light at infinity: `f_att = 1`.
    Directional {
        /// The direction the light travels (any nonzero length);
        /// `V_l = normalize(-direction)` in view space.
        direction: [I32F32; 3],
        /// `I_p` per channel R, G, B, in [0, 256).
        color: [I16F16; 3],
    },
    /// A point light.
    Point {
        /// Position in world space.
        position: [I32F32; 3],
        /// `I_p` per channel R, G, B, in [0, 256).
        color: [I16F16; 3],
        /// `[c1, c2, c3]` of `f_att = min(1, 1 / (c1 + c2 d + c3 d^2))`,
        /// each in [0, 2^15).
        attenuation: [I16F16; 3],
    },
}

/// Where the viewer is for the specular term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Viewer {
    /// `V_e = normalize(-p)`: the unit vector from the surface point `p`
    /// towards the eye at the view-space origin (zero at the eye itself).
    Local,
    /// `V_e = (0, 0, 1)` in view space.
    Infinite,
}

/// A light in view space.
#[cfg(feature = "lighting")]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ViewLight {
    /// `to_light`: the unit vector `V_l`, `I2F30` raw.
    Directional { to_light: [i32; 3], color: [u32; 3] },
    /// `position`: view-space `I32F32` raw.
    Point {
        position: [i64; 3],
        color: [u32; 3],
        attenuation: Attenuation,
    },
}

#[cfg(feature = "lighting")]
impl ViewLight {
    /// `I_p` per channel, `I16F16` raw in [0, 2^24).
    pub(super) fn color(&self) -> [u32; 3] {
        match *self {
            Self::Directional { color, .. } | Self::Point { color, .. } => color,
        }
    }
}

/// The lights of one frame moved to view space, with the ambient light and
/// the viewer: everything [`Shader::intensity`] needs besides the material
/// and the surface. At most `L` lights (a `heapless::Vec`; none without
/// the `lighting` feature).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Lights<const L: usize> {
    /// `I_a` per channel, `I16F16` raw in [0, 2^24).
    pub(super) ambient: [u32; 3],
    #[cfg(feature = "lighting")]
    pub(super) lights: Vec<ViewLight, L>,
    pub(super) viewer: Viewer,
    /// Whether some light is a point light.
    #[cfg(feature = "lighting")]
    pub(super) any_point: bool,
}

/// A light color: `I16F16` raw in [0, 256 * 2^16).
fn color(c: [I16F16; 3]) -> Result<[u32; 3], LightError> {
    let mut out = [0; 3];
    for (o, c) in out.iter_mut().zip(c) {
        *o = u32::try_from(c.to_bits())
            .ok()
            .filter(|&r| r < 256 << 16)
            .ok_or(LightError::OutOfRange)?;
    }
    Ok(out)
}

/// `-(L d)` for the view's linear part `L` and a direction `d`, exact,
/// with 64 fraction bits (before normalization, so a short direction keeps
/// its angle).
///
/// Each product of two raw `I32F32` values is below 2^126 in magnitude;
/// the sums and the negation are checked (a view with entries near 2^31
/// could leave `i128`): [`LightError::OutOfRange`] then.
#[cfg(feature = "lighting")]
fn to_light(view: &Affine, d: [I32F32; 3]) -> Result<[i128; 3], LightError> {
    let mut out = [0i128; 3];
    for (o, row) in out.iter_mut().zip(view.rows()) {
        let mut s: i128 = 0;
        for (e, c) in row.iter().zip(d) {
            s = s
                .checked_add(i128::from(e.to_bits()) * i128::from(c.to_bits()))
                .ok_or(LightError::OutOfRange)?;
        }
        *o = s.checked_neg().ok_or(LightError::OutOfRange)?;
    }
    Ok(out)
}

impl<const L: usize> Lights<L> {
    /// The world-space `lights` moved to view space by `view` (a rigid
    /// transform such as [`crate::camera::look_at`] gives: the model takes
    /// distances and angles in view space).
    ///
    /// `ambient` is `I_a` per channel, in [0, 256).
    ///
    /// # Errors
    ///
    /// [`LightError::TooManyLights`] for more than `L` lights,
    /// [`LightError::ZeroDirection`] for a directional light of zero
    /// direction (or one a singular view maps to zero),
    /// [`LightError::OutOfRange`] for a color or attenuation coefficient
    /// outside its range or a moved position outside `I32F32`;
    /// [`LightError::LightingDisabled`] for any light in a build without
    /// the `lighting` feature (its model is the ambient term alone).
    ///
    /// Directions are moved exactly (in `i128`) and then normalized (3 LSB
    /// of `I2F30` per component); positions are moved and rounded to
    /// `2^-32`, which moves `V_l` by at most `2^-33 sqrt(3) / d` at a
    /// distance `d` (below 2^-30 for `d >= 1/4`).
    ///
    /// ```
    /// use fixel::fixed::types::{I16F16, I32F32};
    /// use fixel::geom::Affine;
    /// use fixel::light::{Light, LightError, Lights, Material, Viewer};
    ///
    /// let o = I16F16::ONE;
    /// let sun = Light::Directional {
    ///     direction: [0, 0, -1].map(I32F32::from_num),
    ///     color: [o; 3],
    /// };
    /// let lights = Lights::<2>::new([I16F16::ZERO; 3], &[sun], Viewer::Infinite, &Affine::IDENTITY)?;
    /// let m = Material {
    ///     ka: I16F16::ZERO,
    ///     kd: o,
    ///     ks: I16F16::ZERO,
    ///     n: 1,
    ///     ambient_color: [o; 3],
    ///     diffuse_color: [o, I16F16::from_num(0.5), I16F16::ZERO],
    ///     specular_color: [o; 3],
    ///     alpha: 255,
    /// };
    /// let shader = lights.shader(&m)?;
    /// // Facing the light: cos(alpha) = 1, so I = O_d = (1, 0.5, 0).
    /// assert_eq!(shader.intensity([0, 0, 1 << 30], [0; 3]), [65280, 32640, 0]);
    /// // Three lights do not fit a capacity of 2.
    /// let too_many = Lights::<2>::new([I16F16::ZERO; 3], &[sun; 3], Viewer::Infinite, &Affine::IDENTITY);
    /// assert_eq!(too_many, Err(LightError::TooManyLights));
    /// # Ok::<(), LightError>(())
    /// ```
    pub fn new(
        ambient: [I16F16; 3],
        lights: &[Light],
        viewer: Viewer,
        view: &Affine,
    ) -> Result<Self, LightError> {
        #[cfg(not(feature = "lighting"))]
        {
            let _ = view;
            if !lights.is_empty() {
                return Err(LightError::LightingDisabled);
            }
            Ok(Self {
                ambient: color(ambient)?,
                viewer,
            })
        }
        #[cfg(feature = "lighting")]
        {
            if lights.len() > L {
                return Err(LightError::TooManyLights);
            }
            let mut out = Vec::new();
            let mut any_point = false;
            for l in lights {
                let v = match *l {
                    Light::Directional {
                        direction,
                        color: c,
                    } => {
                        let to_light = normalize_wide(to_light(view, direction)?)
                            .ok_or(LightError::ZeroDirection)?;
                        ViewLight::Directional {
                            to_light,
                            color: color(c)?,
                        }
                    }
                    Light::Point {
                        position,
                        color: c,
                        attenuation,
                    } => {
                        any_point = true;
                        let p = view.point(position).ok_or(LightError::OutOfRange)?;
                        ViewLight::Point {
                            position: p.map(I32F32::to_bits),
                            color: color(c)?,
                            attenuation: Attenuation::new(attenuation)?,
                        }
                    }
                };
                // lights.len() <= L was checked, so this cannot fail.
                out.push(v).map_err(|_| LightError::TooManyLights)?;
            }
            Ok(Self {
                ambient: color(ambient)?,
                lights: out,
                viewer,
                any_point,
            })
        }
    }

    /// The material's products per light and channel (see
    /// [`Shader`]), for evaluating the model.
    ///
    /// # Errors
    ///
    /// [`LightError::OutOfRange`] for a coefficient or color outside [0, 1],
    /// [`LightError::ExponentTooLarge`] for `n > MAX_EXPONENT`.
    pub fn shader(&self, m: &Material) -> Result<Shader<'_, L>, LightError> {
        Shader::new(self, m)
    }

    /// [`Lights::shader`] with the accuracy knobs `STEPS` (Newton steps of
    /// the reciprocal square roots, `1..=3`) and `TABLE` (`0`, or the size
    /// `2^B + 1` of a `cos^n` table): see [`Shader`].
    ///
    /// # Errors
    ///
    /// As [`Lights::shader`].
    pub fn shader_tuned<const STEPS: u32, const TABLE: usize>(
        &self,
        m: &Material,
    ) -> Result<Shader<'_, L, STEPS, TABLE>, LightError> {
        Shader::new(self, m)
    }

    /// The number of lights (0 without the `lighting` feature).
    pub fn len(&self) -> usize {
        #[cfg(feature = "lighting")]
        {
            self.lights.len()
        }
        #[cfg(not(feature = "lighting"))]
        {
            0
        }
    }

    /// Whether there are no lights (only the ambient term).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether some light is a point light (never without the `lighting`
    /// feature).
    pub fn has_point_lights(&self) -> bool {
        #[cfg(feature = "lighting")]
        {
            self.any_point
        }
        #[cfg(not(feature = "lighting"))]
        {
            false
        }
    }

    /// The viewer.
    pub fn viewer(&self) -> Viewer {
        self.viewer
    }
}
