//! The checked 3D scene: what [`super::check3d`] makes of a scene file with
//! the 3D keys, every value inside the range the core accepts.

use fixel::camera::{look_at, CameraError, Projection};
use fixel::fixed::types::{I16F16, I32F32};
use fixel::geom::Affine;
use fixel::light::{Light, LightError, Lights, Material, Viewer};
use fixel::pipeline::{Camera, Method};
use fixel::{Cull, Rgba};

use crate::mesh::MeshData;

/// The most lights a scene may have: the capacity of the core's light list
/// the renderer builds ([`Lights`]`<MAX_LIGHTS>`). Eight, the
/// classic fixed-function limit; each light costs one evaluation of the
/// model per vertex (Gouraud) or per pixel (Phong).
pub const MAX_LIGHTS: usize = 8;

/// A 3D scene that passed every check.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    /// Width of the target in pixels, `1..=`[`crate::render::MAX_SIDE`].
    pub width: u16,
    /// Height of the target in pixels, `1..=`[`crate::render::MAX_SIDE`].
    pub height: u16,
    /// The color the frame is cleared to (at Z = 65535).
    pub background: Rgba,
    /// The camera.
    pub camera: CameraSpec,
    /// The ambient intensity `I_a` per channel R, G, B.
    pub ambient: [f64; 3],
    /// At most [`MAX_LIGHTS`] lights.
    pub lights: Vec<LightSpec>,
    /// Where the viewer is for the specular term.
    pub viewer: ViewerSpec,
    /// The meshes, drawn in this order with the depth test.
    pub meshes: Vec<MeshSpec>,
}

/// `gluLookAt(eye, target, up)` and a projection, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSpec {
    /// The eye.
    pub eye: [f64; 3],
    /// The point looked at.
    pub target: [f64; 3],
    /// The up direction (not parallel to `target - eye`).
    pub up: [f64; 3],
    /// How view space is projected.
    pub projection: ProjectionSpec,
}

/// A camera's projection as the scene file gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProjectionSpec {
    /// `gluPerspective(fov_y_deg, width / height, near, far)`.
    Perspective {
        /// The vertical field of view in degrees, in `(0, 180)`.
        fov_y_deg: f64,
        /// The near plane's distance, positive.
        near: f64,
        /// The far plane's distance, beyond `near`.
        far: f64,
    },
    /// `glOrtho` symmetric about the axis, `height` high.
    Orthographic {
        /// The view volume's height, positive.
        height: f64,
        /// The near plane's distance.
        near: f64,
        /// The far plane's distance, beyond `near`.
        far: f64,
    },
}

impl ProjectionSpec {
    /// The perspective focal factor `cot(fov_y / 2) = 1 / tan(fov_y / 2)`.
    pub fn focal(fov_y_deg: f64) -> f64 {
        1.0 / (fov_y_deg.to_radians() / 2.0).tan()
    }
}

/// A light in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightSpec {
    /// A light at infinity.
    Directional {
        /// The direction the light travels (non-zero); `V_l` is its
        /// negation, normalized.
        direction: [f64; 3],
        /// `I_p` per channel R, G, B.
        color: [f64; 3],
    },
    /// A point light.
    Point {
        /// Its position.
        position: [f64; 3],
        /// `I_p` per channel R, G, B.
        color: [f64; 3],
        /// `[c1, c2, c3]` of `f_att = min(1, 1 / (c1 + c2 d + c3 d^2))`.
        attenuation: [f64; 3],
    },
}

/// Where the viewer is for the specular term.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ViewerSpec {
    /// `V_e` points from the surface towards the eye (the default).
    #[default]
    Local,
    /// `V_e = (0, 0, 1)` in view space.
    Infinite,
}

/// A material's coefficients and colors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialSpec {
    /// Ambient coefficient `k_a`.
    pub ka: f64,
    /// Diffuse coefficient `k_d`.
    pub kd: f64,
    /// Specular coefficient `k_s`.
    pub ks: f64,
    /// Specular exponent `n`.
    pub n: u32,
    /// `O_a` per channel.
    pub ambient_color: [f64; 3],
    /// `O_d` per channel.
    pub diffuse_color: [f64; 3],
    /// `O_s` per channel.
    pub specular_color: [f64; 3],
    /// Opacity in `[0, 1]`; the frame stores `round(alpha * 255)`.
    pub alpha: f64,
}

impl MaterialSpec {
    /// The alpha byte, `round(alpha * 255)`.
    pub fn alpha_byte(&self) -> u8 {
        // alpha is in [0, 1]: the product is in [0, 255].
        (self.alpha * 255.0).round() as u8
    }
}

/// A shading method.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MethodSpec {
    /// One normal per triangle, lit at the centroid.
    Flat,
    /// Lit at the vertices, intensities interpolated (the default).
    #[default]
    Gouraud,
    /// Normals interpolated, lit per pixel.
    Phong,
}

/// One mesh of a scene, ready for the core.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSpec {
    /// Positions (in model space), unit normals and triangles.
    pub data: MeshData,
    /// Model to world space: `translate`, `rotate_deg` and `scale`.
    pub model: ModelSpec,
    /// The name of its material in the file.
    pub material_name: String,
    /// Its material.
    pub material: MaterialSpec,
    /// How it is shaded.
    pub method: MethodSpec,
    /// Which faces are dropped.
    pub cull: Cull,
    /// Whether the surface bounds a convex solid (a sphere, a capped
    /// cylinder or cone): with back faces culled its kept triangles do not
    /// overlap, so it needs no depth test when it is drawn alone.
    pub convex: bool,
}

/// A mesh's model transform, `p -> translate + R (scale p)`: a uniform
/// scale, then a rotation about an axis through the origin, then a
/// translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelSpec {
    /// The translation, each component in `I32F32`.
    pub translate: [f64; 3],
    /// The uniform scale, positive, in `I32F32`.
    pub scale: f64,
    /// The rotation: a non-zero axis and an angle in degrees,
    /// counter-clockwise looking down the axis (the right-hand rule).
    pub rotate_deg: Option<([f64; 3], f64)>,
}

impl Default for ModelSpec {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl ModelSpec {
    /// No transform: model space is world space.
    pub const IDENTITY: Self = Self {
        translate: [0.0; 3],
        scale: 1.0,
        rotate_deg: None,
    };

    /// The 3 x 4 rows `[s R | t]` in `f64`: `R` by Rodrigues' formula from
    /// the unit axis `(x, y, z)` and the angle `a`,
    /// `R = cos a I + sin a [k]x + (1 - cos a) k k^T`.
    pub fn rows(&self) -> [[f64; 4]; 3] {
        let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        if let Some((axis, degrees)) = self.rotate_deg {
            let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
            let [x, y, z] = axis.map(|c| c / len);
            let (sin, cos) = degrees.to_radians().sin_cos();
            let t = 1.0 - cos;
            r = [
                [cos + x * x * t, x * y * t - z * sin, x * z * t + y * sin],
                [y * x * t + z * sin, cos + y * y * t, y * z * t - x * sin],
                [z * x * t - y * sin, z * y * t + x * sin, cos + z * z * t],
            ];
        }
        let row = |i: usize| {
            [
                self.scale * r[i][0],
                self.scale * r[i][1],
                self.scale * r[i][2],
                self.translate[i],
            ]
        };
        [row(0), row(1), row(2)]
    }

    /// The transform in the core's format, each entry rounded to the
    /// nearest `I32F32`; `None` when one is outside it.
    pub fn core(&self) -> Option<Affine> {
        let rows = self.rows();
        let row = |i: usize| -> Option<[I32F32; 4]> {
            let r: [f64; 4] = rows[i];
            Some([wide(r[0])?, wide(r[1])?, wide(r[2])?, wide(r[3])?])
        };
        Some(Affine::from_rows([row(0)?, row(1)?, row(2)?]))
    }
}

/// `round(x 2^32)` as `I32F32` (range `-2^31 ..< 2^31`, resolution
/// `2^-32`), or `None` outside its range.
pub fn wide(x: f64) -> Option<I32F32> {
    let bits = (x * 4_294_967_296.0).round();
    // 2^63 as f64 is exact; a finite value in [-2^63, 2^63) fits i64.
    let limit = 9_223_372_036_854_775_808.0;
    (-limit..limit)
        .contains(&bits)
        .then(|| I32F32::from_bits(bits as i64))
}

/// [`wide`] of each component.
pub fn wide3(v: [f64; 3]) -> Option<[I32F32; 3]> {
    Some([wide(v[0])?, wide(v[1])?, wide(v[2])?])
}

impl CameraSpec {
    /// The view transform `gluLookAt(eye, target, up)` in the core's format.
    ///
    /// # Errors
    ///
    /// What [`look_at`] refuses, or [`CameraError::OutOfRange`] when a
    /// point is outside `I32F32`; never for a camera of a checked [`World`].
    pub fn view(&self) -> Result<Affine, CameraError> {
        let w = |v| wide3(v).ok_or(CameraError::OutOfRange);
        look_at(w(self.eye)?, w(self.target)?, w(self.up)?)
    }

    /// The projection in the core's format (the focal factor computed in
    /// `f64`, then rounded to `I32F32`).
    ///
    /// # Errors
    ///
    /// [`CameraError::OutOfRange`] when a value is outside `I32F32`; never
    /// for a camera of a checked [`World`].
    pub fn core_projection(&self) -> Result<Projection, CameraError> {
        let w = |x| wide(x).ok_or(CameraError::OutOfRange);
        Ok(match self.projection {
            ProjectionSpec::Perspective {
                fov_y_deg,
                near,
                far,
            } => Projection::Perspective {
                focal: w(ProjectionSpec::focal(fov_y_deg))?,
                near: w(near)?,
                far: w(far)?,
            },
            ProjectionSpec::Orthographic { height, near, far } => Projection::Orthographic {
                height: w(height)?,
                near: w(near)?,
                far: w(far)?,
            },
        })
    }
}

/// `round(x 2^16)` as `I16F16`, for a value already checked to lie in
/// `[0, 2^15)` (coefficients, colors, intensities, attenuations).
fn fixed16(x: f64) -> I16F16 {
    // 0 <= x < 2^15, so x 2^16 < 2^31; it may round up to 2^31 within
    // 2^-17 of 2^15, which the min clips to the largest I16F16.
    I16F16::from_bits((x * 65536.0).round().min(f64::from(i32::MAX)) as i32)
}

impl MaterialSpec {
    /// The material in the core's formats: every value rounded to the
    /// nearest `I16F16`, alpha to `round(alpha * 255)`.
    pub fn core(&self) -> Material {
        Material {
            ka: fixed16(self.ka),
            kd: fixed16(self.kd),
            ks: fixed16(self.ks),
            n: self.n,
            ambient_color: self.ambient_color.map(fixed16),
            diffuse_color: self.diffuse_color.map(fixed16),
            specular_color: self.specular_color.map(fixed16),
            alpha: self.alpha_byte(),
        }
    }
}

impl LightSpec {
    /// The light in the core's formats: points and directions rounded to
    /// the nearest `I32F32` (checked to fit), colors and attenuations to
    /// the nearest `I16F16`.
    pub fn core(&self) -> Light {
        let w = |v: [f64; 3]| wide3(v).unwrap_or([I32F32::ZERO; 3]);
        match *self {
            Self::Directional { direction, color } => Light::Directional {
                direction: w(direction),
                color: color.map(fixed16),
            },
            Self::Point {
                position,
                color,
                attenuation,
            } => Light::Point {
                position: w(position),
                color: color.map(fixed16),
                attenuation: attenuation.map(fixed16),
            },
        }
    }
}

impl ViewerSpec {
    /// The core's viewer.
    pub fn core(self) -> Viewer {
        match self {
            Self::Local => Viewer::Local,
            Self::Infinite => Viewer::Infinite,
        }
    }
}

impl MethodSpec {
    /// The core's shading method.
    pub fn core(self) -> Method {
        match self {
            Self::Flat => Method::Flat,
            Self::Gouraud => Method::Gouraud,
            Self::Phong => Method::Phong,
        }
    }
}

impl World {
    /// The camera in the core's formats.
    ///
    /// # Errors
    ///
    /// Never for a checked world (see [`CameraSpec::view`]).
    pub fn core_camera(&self) -> Result<Camera, CameraError> {
        Ok(Camera {
            view: self.camera.view()?,
            projection: self.camera.core_projection()?,
        })
    }

    /// The ambient light, the lights and the viewer moved to view space.
    ///
    /// # Errors
    ///
    /// Never for a checked world with its own camera's `view`.
    pub fn core_lights(&self, view: &Affine) -> Result<Lights<MAX_LIGHTS>, LightError> {
        let lights: Vec<Light> = self.lights.iter().map(LightSpec::core).collect();
        Lights::new(self.ambient.map(fixed16), &lights, self.viewer.core(), view)
    }
}
