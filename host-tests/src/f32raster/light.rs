//! The scene in `f32`: camera matrices, meshes, and the Phong model of
//! [`crate::oracle3d`] evaluated in `f32`, shared by the straightforward
//! rasterizer and the `euc` shaders of the report.

use glam::{Mat3, Mat4, Vec3};

use crate::oracle3d::{Camera, Cull, Light, Material, Projection, Shading, Viewer};
use crate::scene3d::Scene3d;

/// `gluLookAt` in `f32` (glam's `look_at_rh` is the same matrix).
pub fn view_matrix(c: &Camera) -> Mat4 {
    Mat4::look_at_rh(c.eye.as_vec3(), c.target.as_vec3(), c.up.as_vec3())
}

/// `gluPerspective` or the symmetric `glOrtho` in `f32`, depth `-1..=1`.
pub fn projection_matrix(c: &Camera, aspect: f32) -> Mat4 {
    match c.projection {
        Projection::Perspective {
            fov_y_deg,
            near,
            far,
        } => Mat4::perspective_rh_gl(
            (fov_y_deg as f32).to_radians(),
            aspect,
            near as f32,
            far as f32,
        ),
        Projection::Orthographic { height, near, far } => {
            let t = height as f32 / 2.0;
            let r = t * aspect;
            Mat4::orthographic_rh_gl(-r, r, -t, t, near as f32, far as f32)
        }
    }
}

/// A material in `f32`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material32 {
    /// `k_a`.
    pub ka: f32,
    /// `k_d`.
    pub kd: f32,
    /// `k_s`.
    pub ks: f32,
    /// The specular exponent.
    pub n: i32,
    /// `O_a`.
    pub ambient_color: Vec3,
    /// `O_d`.
    pub diffuse_color: Vec3,
    /// `O_s`.
    pub specular_color: Vec3,
    /// `round(alpha * 255)`.
    pub alpha: u8,
}

impl Material32 {
    /// `m` in `f32`.
    pub fn new(m: &Material) -> Self {
        Self {
            ka: m.ka as f32,
            kd: m.kd as f32,
            ks: m.ks as f32,
            // Scenes use exponents up to 1024.
            n: i32::try_from(m.n).unwrap_or(i32::MAX),
            ambient_color: m.ambient_color.as_vec3(),
            diffuse_color: m.diffuse_color.as_vec3(),
            specular_color: m.specular_color.as_vec3(),
            alpha: (m.alpha * 255.0).round().clamp(0.0, 255.0) as u8,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Light32 {
    Directional {
        to_light: Vec3,
        color: Vec3,
    },
    Point {
        position: Vec3,
        color: Vec3,
        attenuation: [f32; 3],
    },
}

/// The ambient light, the lights in view space and the viewer, in `f32`.
#[derive(Clone, Debug, PartialEq)]
pub struct Lights32 {
    ambient: Vec3,
    lights: Vec<Light32>,
    viewer: Viewer,
}

impl Lights32 {
    /// The world-space `lights` moved to view space by `view`.
    pub fn new(ambient: Vec3, lights: &[Light], viewer: Viewer, view: Mat4) -> Self {
        let lights = lights
            .iter()
            .map(|l| match *l {
                Light::Directional { direction, color } => Light32::Directional {
                    to_light: (-view.transform_vector3(direction.as_vec3())).normalize(),
                    color: color.as_vec3(),
                },
                Light::Point {
                    position,
                    color,
                    attenuation,
                } => Light32::Point {
                    position: view.transform_point3(position.as_vec3()),
                    color: color.as_vec3(),
                    attenuation: attenuation.map(|c| c as f32),
                },
            })
            .collect();
        Self {
            ambient,
            lights,
            viewer,
        }
    }

    /// The oracle's model ([`crate::oracle3d::ViewLights::intensity`]) in
    /// `f32`, clamped to `[0, 1]`: unit normal `n` at view-space point `p`.
    ///
    /// Written again term for term on purpose: sharing the oracle's code
    /// would make it `f64`, and the `f32` error is what the report measures.
    pub fn intensity(&self, m: &Material32, n: Vec3, p: Vec3) -> Vec3 {
        let mut i = self.ambient * m.ka * m.ambient_color;
        let v_e = match self.viewer {
            Viewer::Local => (-p).normalize_or_zero(),
            Viewer::Infinite => Vec3::Z,
        };
        for l in &self.lights {
            let (v_l, color, f_att) = match *l {
                Light32::Directional { to_light, color } => (to_light, color, 1.0),
                Light32::Point {
                    position,
                    color,
                    attenuation: c,
                } => {
                    let to_light = position - p;
                    let d = to_light.length();
                    let f = (1.0 / (c[0] + c[1] * d + c[2] * d * d)).min(1.0);
                    (to_light.normalize_or_zero(), color, f)
                }
            };
            let cos_alpha = v_l.dot(n);
            if cos_alpha <= 0.0 {
                continue;
            }
            let v_r = 2.0 * cos_alpha * n - v_l;
            let spec = v_r.dot(v_e).max(0.0).powi(m.n);
            i += f_att
                * color
                * (m.kd * m.diffuse_color * cos_alpha + m.ks * m.specular_color * spec);
        }
        i.clamp(Vec3::ZERO, Vec3::ONE)
    }

    /// Flat shading's intensity of the triangle with view-space vertices
    /// `p`: its face normal in vertex order, lit at its centroid.
    pub fn flat(&self, m: &Material32, p: [Vec3; 3]) -> Vec3 {
        let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        self.intensity(m, n, (p[0] + p[1] + p[2]) / 3.0)
    }
}

/// An intensity in `[0, 1]` and an alpha as an RGBA pixel, each channel
/// rounded to the nearest of 256 steps.
pub fn rgba(i: Vec3, alpha: u8) -> [u8; 4] {
    // i is clamped to [0, 1], so each value lies in 0..=255.
    let c = (i * 255.0).round();
    [c.x as u8, c.y as u8, c.z as u8, alpha]
}

/// One mesh in `f32`.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh32 {
    /// Model-space positions.
    pub positions: Vec<Vec3>,
    /// Model-space normals, one per position.
    pub normals: Vec<Vec3>,
    /// Triangles.
    pub indices: Vec<[u32; 3]>,
    /// Model to world.
    pub model: Mat4,
    /// The material.
    pub material: Material32,
    /// The shading method.
    pub shading: Shading,
    /// The culling rule.
    pub cull: Cull,
}

/// The matrices of one mesh in one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transforms32 {
    /// `V M`.
    pub model_view: Mat4,
    /// `P`.
    pub projection: Mat4,
    /// The inverse transpose of `V M`'s upper 3 x 3.
    pub normal: Mat3,
}

impl Transforms32 {
    /// The matrices of `mesh` under `view` and `projection`.
    pub fn new(view: Mat4, projection: Mat4, mesh: &Mesh32) -> Self {
        let model_view = view * mesh.model;
        Self {
            model_view,
            projection,
            normal: Mat3::from_mat4(model_view).inverse().transpose(),
        }
    }
}

/// A [`Scene3d`] in `f32`, converted once before drawing (as an
/// application uploads its meshes once).
#[derive(Clone, Debug, PartialEq)]
pub struct Scene32 {
    /// Width in pixels.
    pub width: u16,
    /// Height in pixels.
    pub height: u16,
    /// The camera (converted to `f32` each frame).
    pub camera: Camera,
    /// `I_a`.
    pub ambient: Vec3,
    /// The world-space lights.
    pub lights: Vec<Light>,
    /// The viewer.
    pub viewer: Viewer,
    /// The meshes, drawn in order.
    pub meshes: Vec<Mesh32>,
}

impl Scene32 {
    /// `s` in `f32`.
    pub fn new(s: &Scene3d) -> Self {
        let scene = s.oracle();
        let meshes = s
            .meshes
            .iter()
            .map(|spec| {
                let m = &spec.mesh;
                Mesh32 {
                    positions: m.positions.iter().map(|p| p.as_vec3()).collect(),
                    normals: m.normals.iter().map(|n| n.as_vec3()).collect(),
                    indices: m.indices.clone(),
                    model: m.model.as_mat4(),
                    material: Material32::new(&m.material),
                    shading: m.shading,
                    cull: m.cull,
                }
            })
            .collect();
        Self {
            width: scene.width,
            height: scene.height,
            camera: scene.camera,
            ambient: scene.ambient.as_vec3(),
            lights: scene.lights.clone(),
            viewer: scene.viewer,
            meshes,
        }
    }

    /// The view matrix, the projection matrix and the lights in view
    /// space: the per-frame setup.
    pub fn frame_setup(&self) -> (Mat4, Mat4, Lights32) {
        let view = view_matrix(&self.camera);
        let aspect = f32::from(self.width) / f32::from(self.height);
        let projection = projection_matrix(&self.camera, aspect);
        let lights = Lights32::new(self.ambient, &self.lights, self.viewer, view);
        (view, projection, lights)
    }
}
