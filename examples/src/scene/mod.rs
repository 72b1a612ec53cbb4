//! Screen-space scene files: parsing, validation and the checked scene.
//!
//! A scene file is the JSON format of DESIGN.md's "Scene files" section:
//!
//! ```json
//! { "width": 64, "height": 48, "background": [0, 0, 0, 255],
//!   "triangles": [ { "shading": "gouraud", "vertices": [
//!     { "x": 10.5, "y": 3.25, "z": 1000, "color": [255, 0, 0, 255] },
//!     { "x": 60.0, "y": 20.0, "z": 30000, "color": [0, 255, 0, 255] },
//!     { "x": 12.75, "y": 44.0, "z": 65000, "color": [0, 0, 255, 128] } ] } ] }
//! ```
//!
//! [`Scene::from_json`] checks everything the rasterizer would refuse before
//! anything is drawn, and every [`SceneError`] names the key path of the
//! offending value (`triangles[2].vertices[1].z`), plus the line and column
//! for errors the JSON parser finds.

mod check;
mod file;

use std::fmt;

use fixel::{Rgba, ScreenVertex, Shading};

/// A scene that passed every check: its target fits the rasterizer and every
/// vertex lies inside the guard band, so rendering it cannot fail.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Scene {
    /// Width of the target in pixels, `1..=`[`crate::render::MAX_SIDE`].
    pub width: u16,
    /// Height of the target in pixels, `1..=`[`crate::render::MAX_SIDE`].
    pub height: u16,
    /// The color the frame is cleared to (at Z = 65535).
    pub background: Rgba,
    /// The triangles, drawn in this order with the depth test.
    pub triangles: Vec<Triangle>,
}

/// One screen-space triangle of a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Triangle {
    /// The vertices, positions already converted to `I16F16`.
    pub vertices: [ScreenVertex; 3],
    /// Flat (the first vertex's color) or Gouraud.
    pub shading: Shading,
}

impl Scene {
    /// Parses and checks a scene file.
    ///
    /// ```
    /// use fixel_examples::scene::Scene;
    ///
    /// let err = Scene::from_json(r#"{ "width": 0, "height": 4, "triangles": [] }"#).unwrap_err();
    /// assert_eq!(err.path(), "width");
    /// let err = Scene::from_json(r#"{ "width": 4, "heigth": 4 }"#).unwrap_err();
    /// assert!(err.to_string().starts_with("heigth: unknown field `heigth`"));
    /// ```
    pub fn from_json(text: &str) -> Result<Self, SceneError> {
        Self::from_json_bytes(text.as_bytes())
    }

    /// Parses and checks a scene file given as bytes; text that is not UTF-8
    /// is an error with its line and column.
    pub fn from_json_bytes(bytes: &[u8]) -> Result<Self, SceneError> {
        let mut json = serde_json::Deserializer::from_slice(bytes);
        let file: file::SceneFile = serde_path_to_error::deserialize(&mut json)
            .map_err(|e| SceneError::new(key_path(e.path()), e.into_inner().to_string()))?;
        // Trailing characters after the top-level object.
        json.end().map_err(|e| SceneError::new("", e.to_string()))?;
        check::scene(file)
    }
}

/// The key path as `a.b[2].c`, without the unknown segments a syntax error
/// leaves where a key was not read yet; empty at the top level.
fn key_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut segments: Vec<&Segment> = path.iter().collect();
    while segments
        .last()
        .is_some_and(|s| matches!(s, Segment::Unknown))
    {
        segments.pop();
    }
    let mut out = String::new();
    for segment in segments {
        match segment {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Unknown => out.push_str(if out.is_empty() { "?" } else { ".?" }),
        }
    }
    out
}

/// Why a scene file was refused: the key path of the offending value and
/// what is wrong with it.
///
/// Displays as `path: message`, or the message alone for errors of the whole
/// file (such as trailing characters after it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    path: String,
    message: String,
}

impl SceneError {
    /// An error at `path` (empty for the whole file).
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            message: message.into(),
        }
    }

    /// The key path, like `triangles[2].vertices[1].z`; empty for the whole file.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// What is wrong, without the path.
    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

impl std::error::Error for SceneError {}
