//! The scene file as JSON spells it, before any range is checked.
//!
//! Every struct denies unknown fields, so a misspelt key is an error that
//! names it instead of a default that passes silently. Ranges that a Rust type
//! expresses (`u16` depth, `u8` channels, 4-element colors) are checked by
//! serde here; the others by [`super::check`].

use serde::de::{Deserializer, IgnoredAny};
use serde::Deserialize;

/// The top level of a scene file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SceneFile {
    pub width: u16,
    pub height: u16,
    #[serde(default = "opaque_black")]
    pub background: [u8; 4],
    /// Optional here only so that a 3D scene, which has none, reaches the
    /// "not supported" message instead of "missing field".
    pub triangles: Option<Vec<TriangleFile>>,
    // The keys of DESIGN.md's 3D scenes, accepted by the parser only to be
    // reported as unsupported by name. (Not a flattened struct: flattening
    // buffers the map and loses the line and column of later errors.)
    #[serde(default, deserialize_with = "present")]
    pub camera: bool,
    #[serde(default, deserialize_with = "present")]
    pub ambient: bool,
    #[serde(default, deserialize_with = "present")]
    pub lights: bool,
    #[serde(default, deserialize_with = "present")]
    pub viewer: bool,
    #[serde(default, deserialize_with = "present")]
    pub materials: bool,
    #[serde(default, deserialize_with = "present")]
    pub meshes: bool,
}

impl SceneFile {
    /// The 3D keys present, in the order DESIGN.md lists them.
    pub fn three_d_keys(&self) -> Vec<&'static str> {
        [
            (self.camera, "camera"),
            (self.ambient, "ambient"),
            (self.lights, "lights"),
            (self.viewer, "viewer"),
            (self.materials, "materials"),
            (self.meshes, "meshes"),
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

/// Records that a key is there, whatever its value (even `null`).
fn present<'de, D: Deserializer<'de>>(deserializer: D) -> Result<bool, D::Error> {
    IgnoredAny::deserialize(deserializer).map(|_| true)
}
