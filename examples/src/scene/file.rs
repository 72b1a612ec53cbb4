//! The scene file as JSON spells it, before any range is checked.
//!
//! Every struct denies unknown fields, so a misspelt key is an error that
//! names it instead of a default that passes silently. Ranges that a Rust type
//! expresses (`u16` depth, `u8` channels, 4-element colors) are checked by
//! serde here; the others by [`super::check`].

use serde::Deserialize;

pub(super) use super::file3d::{CameraFile, LightFile, MaterialsFile, MeshFile, ViewerFile};

/// The top level of a scene file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SceneFile {
    pub width: u16,
    pub height: u16,
    #[serde(default = "opaque_black")]
    pub background: [u8; 4],
    /// The screen-space triangles; required unless the scene is 3D.
    pub triangles: Option<Vec<TriangleFile>>,
    // The keys of the contract's 3D scenes. (Not a flattened struct: flattening
    // buffers the map and loses the line and column of later errors.)
    pub camera: Option<CameraFile>,
    pub ambient: Option<[f64; 3]>,
    pub lights: Option<Vec<LightFile>>,
    pub viewer: Option<ViewerFile>,
    pub materials: Option<MaterialsFile>,
    pub meshes: Option<Vec<MeshFile>>,
}

impl SceneFile {
    /// The 3D keys present, in the order the contract lists them.
    pub fn three_d_keys(&self) -> Vec<&'static str> {
        [
            (self.camera.is_some(), "camera"),
            (self.ambient.is_some(), "ambient"),
            (self.lights.is_some(), "lights"),
            (self.viewer.is_some(), "viewer"),
            (self.materials.is_some(), "materials"),
            (self.meshes.is_some(), "meshes"),
        ]
        .into_iter()
        .filter_map(|(found, key)| found.then_some(key))
        .collect()
    }
}

/// One screen-space triangle.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TriangleFile {
    pub shading: ShadingFile,
    /// A `Vec`, not an array, so that a wrong count gets a message of its own.
    pub vertices: Vec<VertexFile>,
}

/// `"gouraud"` or `"flat"`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum ShadingFile {
    Gouraud,
    Flat,
}

/// One vertex in pixels, with its depth and color.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct VertexFile {
    pub x: f64,
    pub y: f64,
    pub z: u16,
    pub color: [u8; 4],
}

fn opaque_black() -> [u8; 4] {
    [0, 0, 0, 255]
}
