//! 3D scenes given once and drawn twice: by the core's fixed-point pipeline
//! and by the f64 [`crate::oracle3d`], from the same values.
//!
//! A [`Scene3d`] holds every input already quantized to the core's formats
//! (and back to `f64` exactly), so input quantization is not counted as
//! error: [`Scene3d::oracle`] builds the oracle's scene from the very values
//! the core reads. [`compare`] draws both and measures the differences the
//! contract bounds.

mod compare;
mod cylinder;
mod random;
mod reference;
mod render;
mod sphere;

use fixel::camera::{look_at, CameraError, Projection as CoreProjection};
use fixel::fixed::types::{I16F16, I2F30, I32F32};
use fixel::geom::Affine;
use fixel::light::{Light as CoreLight, LightError, Lights, Material as CoreMaterial, Viewer};
use fixel::mesh::{Mesh as CoreMesh, MeshError};
use fixel::pipeline::{Camera as CoreCamera, MeshDraw, Method};
use fixel::Cull as CoreCull;
use glam::{DMat4, DVec3, DVec4};

use crate::oracle3d::{self, Camera, Cull, Light, Material, Mesh, Projection, Scene, Shading};

pub use compare::{
    compare, compare_tuned, compare_with, fast_z_slack, method_index, Comparison, MethodErrors,
    POSITION_EPSILON, VERTEX_Z_EPSILON,
};
pub use cylinder::cylinder;
pub use random::{largest_side, random_scene, LARGEST_TARGET, SUBPIXEL_BITS};
pub use reference::{benchmark_sphere, design_scene};
pub use render::{render, Rendered};
pub use sphere::uv_sphere;

/// The light capacity the host tests build the core's lights with.
pub const LIGHTS: usize = 8;

/// `x` rounded to `I32F32`, and back.
pub fn q32(x: f64) -> f64 {
    I32F32::from_num(x).to_num()
}

/// `x` rounded to `I16F16`, and back.
pub fn q16(x: f64) -> f64 {
    I16F16::from_num(x).to_num()
}

/// `x` rounded to `I2F30`, and back.
pub fn q30(x: f64) -> f64 {
    I2F30::from_num(x).to_num()
}

fn v32(v: DVec3) -> [I32F32; 3] {
    v.to_array().map(I32F32::from_num)
}

fn v16(v: DVec3) -> [I16F16; 3] {
    v.to_array().map(I16F16::from_num)
}

/// One mesh of a [`Scene3d`], in the oracle's form with quantized values.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSpec {
    /// The mesh: positions on the `I16F16` grid, normals on `I2F30`,
    /// material values on `I16F16`, model rows on `I32F32`.
    pub mesh: Mesh,
}

impl MeshSpec {
    /// `mesh` with every value moved onto the core's grids.
    pub fn new(mut mesh: Mesh) -> Self {
        for p in &mut mesh.positions {
            *p = DVec3::from_array(p.to_array().map(q16));
        }
        for n in &mut mesh.normals {
            *n = DVec3::from_array(n.to_array().map(q30));
        }
        let m = &mut mesh.material;
        for c in [&mut m.ka, &mut m.kd, &mut m.ks] {
            *c = q16(*c);
        }
        for c in [
            &mut m.ambient_color,
            &mut m.diffuse_color,
            &mut m.specular_color,
        ] {
            *c = DVec3::from_array(c.to_array().map(q16));
        }
        m.alpha = (m.alpha * 255.0).round().clamp(0.0, 255.0) / 255.0;
        // The model's rows (the last row stays 0, 0, 0, 1).
        let mut cols = mesh.model.to_cols_array_2d();
        for col in &mut cols[..] {
            for v in &mut col[..3] {
                *v = q32(*v);
            }
        }
        mesh.model = DMat4::from_cols_array_2d(&cols);
        Self { mesh }
    }

    /// The core's mesh storage: positions, normals, indices.
    pub fn storage(&self) -> MeshStorage {
        MeshStorage {
            positions: self.mesh.positions.iter().map(|p| v16(*p)).collect(),
            normals: self
                .mesh
                .normals
                .iter()
                .map(|n| n.to_array().map(I2F30::from_num))
                .collect(),
            indices: self
                .mesh
                .indices
                .iter()
                .map(|t| t.map(|i| u16::try_from(i).expect("at most 65536 vertices")))
                .collect(),
        }
    }

    /// The core's material.
    pub fn material(&self) -> CoreMaterial {
        let m = &self.mesh.material;
        CoreMaterial {
            ka: I16F16::from_num(m.ka),
            kd: I16F16::from_num(m.kd),
            ks: I16F16::from_num(m.ks),
            n: m.n,
            ambient_color: v16(m.ambient_color),
            diffuse_color: v16(m.diffuse_color),
            specular_color: v16(m.specular_color),
            alpha: (m.alpha * 255.0).round() as u8,
        }
    }

    /// The core's model transform.
    pub fn model(&self) -> Affine {
        let m = self.mesh.model;
        let row = |i: usize| {
            let r: DVec4 = m.row(i);
            r.to_array().map(I32F32::from_num)
        };
        Affine::from_rows([row(0), row(1), row(2)])
    }

    /// The core's shading method.
    pub fn method(&self) -> Method {
        match self.mesh.shading {
            Shading::Flat => Method::Flat,
            Shading::Gouraud => Method::Gouraud,
            Shading::Phong => Method::Phong,
        }
    }

    /// The core's culling rule.
    pub fn cull(&self) -> CoreCull {
        match self.mesh.cull {
            Cull::Back => CoreCull::Back,
            Cull::Front => CoreCull::Front,
            Cull::None => CoreCull::None,
        }
    }
}

/// Owned storage a core [`CoreMesh`] borrows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshStorage {
    /// Positions.
    pub positions: Vec<[I16F16; 3]>,
    /// Normals, one per position.
    pub normals: Vec<[I2F30; 3]>,
    /// Triangles.
    pub indices: Vec<[u16; 3]>,
}

impl MeshStorage {
    /// The core mesh over this storage.
    ///
    /// # Errors
    ///
    /// The core's [`MeshError`].
    pub fn mesh(&self) -> Result<CoreMesh<'_>, MeshError> {
        CoreMesh::new(&self.positions, Some(&self.normals), &self.indices)
    }
}

/// A whole scene with quantized inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene3d {
    /// Everything but the meshes, quantized.
    pub scene: Scene,
    /// The meshes, drawn in order.
    pub meshes: Vec<MeshSpec>,
}

impl Scene3d {
    /// `scene` and `meshes` moved onto the core's grids.
    pub fn new(mut scene: Scene, meshes: Vec<Mesh>) -> Self {
        let c = &mut scene.camera;
        for v in [&mut c.eye, &mut c.target, &mut c.up] {
            *v = DVec3::from_array(v.to_array().map(q32));
        }
        c.projection = match c.projection {
            Projection::Perspective {
                fov_y_deg,
                near,
                far,
            } => {
                // The core takes cot(fov_y / 2); the oracle gets the angle
                // of the quantized value back.
                let focal = q32(1.0 / (fov_y_deg.to_radians() / 2.0).tan());
                Projection::Perspective {
                    fov_y_deg: (2.0 * (1.0 / focal).atan()).to_degrees(),
                    near: q32(near),
                    far: q32(far),
                }
            }
            Projection::Orthographic { height, near, far } => Projection::Orthographic {
                height: q32(height),
                near: q32(near),
                far: q32(far),
            },
        };
        scene.ambient = DVec3::from_array(scene.ambient.to_array().map(q16));
        for l in &mut scene.lights {
            match l {
                Light::Directional { direction, color } => {
                    *direction = DVec3::from_array(direction.to_array().map(q32));
                    *color = DVec3::from_array(color.to_array().map(q16));
                }
                Light::Point {
                    position,
                    color,
                    attenuation,
                } => {
                    *position = DVec3::from_array(position.to_array().map(q32));
                    *color = DVec3::from_array(color.to_array().map(q16));
                    *attenuation = attenuation.map(q16);
                }
            }
        }
        Self {
            scene,
            meshes: meshes.into_iter().map(MeshSpec::new).collect(),
        }
    }

    /// The oracle's scene (already quantized).
    pub fn oracle(&self) -> &Scene {
        &self.scene
    }

    /// The core's camera.
    ///
    /// # Errors
    ///
    /// The core's [`CameraError`].
    pub fn camera(&self) -> Result<CoreCamera, CameraError> {
        let c: &Camera = &self.scene.camera;
        let view = look_at(v32(c.eye), v32(c.target), v32(c.up))?;
        let projection = match c.projection {
            Projection::Perspective {
                fov_y_deg,
                near,
                far,
            } => CoreProjection::Perspective {
                focal: I32F32::from_num(1.0 / (fov_y_deg.to_radians() / 2.0).tan()),
                near: I32F32::from_num(near),
                far: I32F32::from_num(far),
            },
            Projection::Orthographic { height, near, far } => CoreProjection::Orthographic {
                height: I32F32::from_num(height),
                near: I32F32::from_num(near),
                far: I32F32::from_num(far),
            },
        };
        Ok(CoreCamera { view, projection })
    }

    /// The core's lights for `camera`.
    ///
    /// # Errors
    ///
    /// The core's [`LightError`].
    pub fn lights(&self, camera: &CoreCamera) -> Result<Lights<LIGHTS>, LightError> {
        let lights: Vec<CoreLight> = self
            .scene
            .lights
            .iter()
            .map(|l| match *l {
                Light::Directional { direction, color } => CoreLight::Directional {
                    direction: v32(direction),
                    color: v16(color),
                },
                Light::Point {
                    position,
                    color,
                    attenuation,
                } => CoreLight::Point {
                    position: v32(position),
                    color: v16(color),
                    attenuation: attenuation.map(I16F16::from_num),
                },
            })
            .collect();
        let viewer = match self.scene.viewer {
            oracle3d::Viewer::Local => Viewer::Local,
            oracle3d::Viewer::Infinite => Viewer::Infinite,
        };
        Lights::new(v16(self.scene.ambient), &lights, viewer, &camera.view)
    }

    /// The core's draw of mesh `k` over `storage` (from
    /// [`MeshSpec::storage`]).
    ///
    /// # Errors
    ///
    /// The core's [`MeshError`].
    pub fn draw<'a>(&self, k: usize, storage: &'a MeshStorage) -> Result<MeshDraw<'a>, MeshError> {
        let spec = &self.meshes[k];
        Ok(MeshDraw {
            mesh: storage.mesh()?,
            model: spec.model(),
            material: spec.material(),
            method: spec.method(),
            cull: spec.cull(),
        })
    }
}

/// The oracle's material with the given coefficients and one color for
/// ambient and diffuse, white highlights, opaque.
pub fn material(ka: f64, kd: f64, ks: f64, n: u32, color: DVec3) -> Material {
    Material {
        ka,
        kd,
        ks,
        n,
        ambient_color: color,
        diffuse_color: color,
        specular_color: DVec3::ONE,
        alpha: 1.0,
    }
}
