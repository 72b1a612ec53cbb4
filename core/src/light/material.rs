//! Materials, and their products with one frame's lights.

use fixed::types::I16F16;
#[cfg(feature = "lighting")]
use heapless::Vec;

use super::{LightError, Lights, Viewer, MAX_EXPONENT};
#[cfg(feature = "lighting")]
use crate::num::PowTable;

/// A material's coefficients and colors (the contract's `k_a`, `k_d`,
/// `k_s`, `n`, `O_a`, `O_d`, `O_s`).
///
/// Every coefficient and color lies in [0, 1]; [`Lights::shader`] rejects
/// others with [`LightError::OutOfRange`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Material {
    /// Ambient coefficient `k_a`, in [0, 1].
    pub ka: I16F16,
    /// Diffuse coefficient `k_d`, in [0, 1].
    pub kd: I16F16,
    /// Specular coefficient `k_s`, in [0, 1].
    pub ks: I16F16,
    /// Specular exponent `n`, at most [`MAX_EXPONENT`]; `n = 0` gives
    /// `cos(psi)^0 = 1` wherever `cos(alpha) > 0`.
    pub n: u32,
    /// `O_a` per channel R, G, B, in [0, 1].
    pub ambient_color: [I16F16; 3],
    /// `O_d` per channel, in [0, 1].
    pub diffuse_color: [I16F16; 3],
    /// `O_s` per channel, in [0, 1].
    pub specular_color: [I16F16; 3],
    /// Opacity as stored in the frame: `round(alpha * 255)` of the scene's
    /// alpha in [0, 1], rounded by the caller.
    pub alpha: u8,
}

/// One light's products with a material, per channel: `U8F24` raw, in
/// [0, 2^32).
#[cfg(feature = "lighting")]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Products {
    /// `I_p k_d O_d`.
    pub(super) diffuse: [u32; 3],
    /// `I_p k_s O_s`.
    pub(super) specular: [u32; 3],
    /// Whether some `specular` channel is nonzero.
    pub(super) has_specular: bool,
}

/// A material lit by one frame's [`Lights`]: the products `I_a k_a O_a`,
/// `I_p k_d O_d` and `I_p k_s O_s` per light and channel, in `U8F24`
/// (range [0, 256), resolution 2^-24, each rounded to nearest once from
/// its exact 48-fraction-bit value), ready for [`Shader::intensity`].
///
/// Two compile-time knobs trade accuracy for run time (the defaults are the
/// accurate ends, and [`Lights::shader`] makes that shader):
///
/// - `STEPS`, the Newton steps (`1..=3`) of the reciprocal square roots of
///   the model's unit vectors (`V_e` of a local viewer, `V_l` of a point
///   light) and of the pipeline's per-sample normals in Phong shading (see
///   [`crate::num::normalize_raw_steps`] for each bound);
/// - `TABLE`, the `cos^n` method: `0` for square-and-multiply
///   ([`crate::num::powi_unit`]), else a [`PowTable`](crate::num::PowTable) of `TABLE = 2^B + 1`
///   entries built for the material's `n` (`4 TABLE` bytes in the shader).
///
/// Build one with [`Lights::shader_tuned`]. Without the `lighting`
/// feature a shader holds the ambient product alone (and the knobs have
/// nothing to tune).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Shader<'a, const L: usize, const STEPS: u32 = 3, const TABLE: usize = 0> {
    pub(super) lights: &'a Lights<L>,
    pub(super) ambient: [u32; 3],
    #[cfg(feature = "lighting")]
    pub(super) products: Vec<Products, L>,
    #[cfg(feature = "lighting")]
    pub(super) n: u32,
    pub(super) alpha: u8,
    /// Whether some light has a specular term with this material.
    #[cfg(feature = "lighting")]
    pub(super) any_specular: bool,
    /// `cos^n` tabulated, when `TABLE > 0`.
    #[cfg(feature = "lighting")]
    pub(super) table: Option<PowTable<TABLE>>,
}

/// A coefficient or material color: `I16F16` raw in [0, 2^16].
fn unit(c: I16F16) -> Result<u32, LightError> {
    u32::try_from(c.to_bits())
        .ok()
        .filter(|&r| r <= 1 << 16)
        .ok_or(LightError::OutOfRange)
}

/// `round(a k o)` in `U8F24` of `a` (`I16F16` raw below 2^24) and `k`, `o`
/// (`I16F16` raw at most 2^16).
///
/// `k o <= 2^32` and `a k o < 2^56`, plus the half 2^23: fits a `u64`; the
/// result is below `2^56 / 2^24 = 2^32`, but for `a < 2^24`, `k, o <= 2^16`
/// at most `(2^24 - 1) 2^8 + 1/2 < 2^32`: fits a `u32`.
fn product(a: u32, k: u32, o: u32) -> u32 {
    let p = u64::from(a) * (u64::from(k) * u64::from(o));
    ((p + (1 << 23)) >> 24) as u32
}

impl<'a, const L: usize, const STEPS: u32, const TABLE: usize> Shader<'a, L, STEPS, TABLE> {
    /// See [`Lights::shader_tuned`].
    pub(super) fn new(lights: &'a Lights<L>, m: &Material) -> Result<Self, LightError> {
        if m.n > MAX_EXPONENT {
            return Err(LightError::ExponentTooLarge);
        }
        let (ka, kd, ks) = (unit(m.ka)?, unit(m.kd)?, unit(m.ks)?);
        let mut oa = [0; 3];
        let mut od = [0; 3];
        let mut os = [0; 3];
        for c in 0..3 {
            oa[c] = unit(m.ambient_color[c])?;
            od[c] = unit(m.diffuse_color[c])?;
            os[c] = unit(m.specular_color[c])?;
        }
        let mut ambient = [0; 3];
        for c in 0..3 {
            ambient[c] = product(lights.ambient[c], ka, oa[c]);
        }
        #[cfg(not(feature = "lighting"))]
        {
            // Validated as with lighting, so a material means the same in
            // both builds; only the ambient product is kept.
            let _ = (kd, ks, od, os);
            Ok(Self {
                lights,
                ambient,
                alpha: m.alpha,
            })
        }
        #[cfg(feature = "lighting")]
        {
            let mut products = Vec::new();
            for l in &lights.lights {
                let ip = l.color();
                let mut p = Products {
                    diffuse: [0; 3],
                    specular: [0; 3],
                    has_specular: false,
                };
                for c in 0..3 {
                    p.diffuse[c] = product(ip[c], kd, od[c]);
                    p.specular[c] = product(ip[c], ks, os[c]);
                }
                p.has_specular = p.specular != [0; 3];
                // As many products as lights, at most L: cannot fail.
                products.push(p).map_err(|_| LightError::TooManyLights)?;
            }
            let any_specular = products.iter().any(|p| p.has_specular);
            Ok(Self {
                lights,
                ambient,
                products,
                n: m.n,
                alpha: m.alpha,
                any_specular,
                // A table only where some light has a specular term.
                table: (TABLE > 0 && any_specular).then(|| PowTable::new(m.n)),
            })
        }
    }

    /// Whether [`Shader::intensity`] reads its point `p` at all: true with
    /// some point light, or with a local viewer and some specular term
    /// (`I_p k_s O_s` nonzero for some light and channel). When false, a
    /// Phong pixel stage need not interpolate view-space positions.
    pub fn needs_position(&self) -> bool {
        self.has_point_lights() || (self.is_local() && self.has_specular())
    }

    /// Whether some light has a specular term with this material: a
    /// nonzero `I_p k_s O_s` (rounded to `U8F24`) for some light and
    /// channel. When false, [`Shader::intensity_with`] may skip the term
    /// (`SPEC = false`). Never without the `lighting` feature.
    pub fn has_specular(&self) -> bool {
        #[cfg(feature = "lighting")]
        {
            self.any_specular
        }
        #[cfg(not(feature = "lighting"))]
        {
            false
        }
    }

    /// Whether some light is a point light. When false,
    /// [`Shader::intensity_with`] may skip the point-light code
    /// (`POINT = false`).
    pub fn has_point_lights(&self) -> bool {
        self.lights.has_point_lights()
    }

    /// Whether the viewer is [`Viewer::Local`]. When false,
    /// [`Shader::intensity_with`] may take `V_e = (0, 0, 1)`
    /// (`LOCAL = false`).
    pub fn is_local(&self) -> bool {
        self.lights.viewer == Viewer::Local
    }

    /// The material's opacity byte.
    pub fn alpha(&self) -> u8 {
        self.alpha
    }
}
