//! Scene files: parsing, validation and the checked scenes, screen-space
//! ([`Scene`]) or 3D ([`World`]).
//!
//! A scene file is the JSON format of the contract's "Scene files" section (ARCHITECTURE.md).
//! A screen-space scene lists triangles in pixels:
//!
//! ```json
//! { "width": 64, "height": 48, "background": [0, 0, 0, 255],
//!   "triangles": [ { "shading": "gouraud", "vertices": [
//!     { "x": 10.5, "y": 3.25, "z": 1000, "color": [255, 0, 0, 255] },
//!     { "x": 60.0, "y": 20.0, "z": 30000, "color": [0, 255, 0, 255] },
//!     { "x": 12.75, "y": 44.0, "z": 65000, "color": [0, 0, 255, 128] } ] } ] }
//! ```
//!
//! A file with any of the 3D keys (`camera`, `ambient`, `lights`, `viewer`,
//! `materials`, `meshes`) is a 3D scene ([`World`]); it may not also have
//! `triangles`. `examples/scenes/design.json` is the contract's example.
//!
//! # 3D keys and their defaults
//!
//! | key | value | default |
//! |---|---|---|
//! | `width`, `height` | pixels, `1..=2048` | required |
//! | `background` | RGBA bytes | `[0, 0, 0, 255]` |
//! | `camera.eye`, `camera.target` | world points | required |
//! | `camera.up` | world vector, not parallel to `target - eye` | `[0, 1, 0]` |
//! | `camera.perspective` | `{ "fov_y_deg": (0, 180), "near": > 0, "far": > near }` | one of the two is required |
//! | `camera.orthographic` | `{ "height": > 0, "near", "far": > near }` | |
//! | `ambient` | `[r, g, b]`, each in `[0, 256)` | `[0, 0, 0]` |
//! | `lights` | at most [`MAX_LIGHTS`] (8) of the two below | `[]` |
//! | `lights[i].directional` | `{ "direction": non-zero (where the light travels), "color": [0, 256) each }` | |
//! | `lights[i].point` | `{ "position", "color": [0, 256) each, "attenuation": [c1, c2, c3], each in [0, 32768) }` | |
//! | `viewer` | `"local"` or `"infinite"` | `"local"` |
//! | `materials.NAME` | `{ "ka", "kd", "ks": [0, 1], "n": 0..=1024, "ambient_color", "diffuse_color", "specular_color": [0, 1] each, "alpha": [0, 1] }` | colors `[1, 1, 1]`, `alpha` 1; the others required |
//! | `meshes` | a list of the meshes below, drawn in order | required |
//! | `meshes[i].sphere` | `{ "center", "radius": (0, 16384], "stacks": >= 2, "slices": >= 3 }` | exactly one of the kinds is required |
//! | `meshes[i].triangles` | `{ "positions": [[x, y, z], ...], "normals": one per position (optional), "indices": [[a, b, c], ...] }` | |
//! | `meshes[i].obj` | `{ "path": a Wavefront OBJ file, relative to the scene file }` ([`crate::obj`]) | |
//! | `meshes[i].cylinder` | `{ "radius", "height": (0, 16384], "slices": >= 3, "stacks": >= 1, "caps": bool }` about the y axis, `y` in `[-height/2, height/2]` | `stacks` 1, `caps` true |
//! | `meshes[i].cone` | `{ "radius", "height": (0, 16384], "slices": >= 3, "caps": bool }` about the y axis, apex at `y = height/2` | `caps` true |
//! | `meshes[i].torus` | `{ "major", "minor": 0 < minor < major, major + minor <= 16384, "rings", "sides": >= 3 }` about the y axis | |
//! | `meshes[i].teapot` | `{ "segments": 1..=44 }` a patch side: the Utah teapot, y-up, bottom at `y = 0`, knob at 3.15, spout towards +x | |
//! | `meshes[i].normals` | `"analytic"` or `"averaged"` | generated surfaces: `"analytic"`; triangles, obj: the given normals, else `"averaged"` |
//! | `meshes[i].translate` | world vector (`I32F32`) | `[0, 0, 0]` |
//! | `meshes[i].scale` | uniform, `> 0` (`I32F32`) | `1` |
//! | `meshes[i].rotate_deg` | `[x, y, z, degrees]`: about the non-zero axis `(x, y, z)` through the origin, right-handed | none |
//! | `meshes[i].material` | the name of a material | required |
//! | `meshes[i].shading` | `"flat"`, `"gouraud"` or `"phong"` | `"gouraud"` |
//! | `meshes[i].cull` | `"back"`, `"front"` or `"none"` | closed surfaces (sphere, torus, cylinder and cone with caps): `"back"`; the others (triangles, obj, teapot, no caps): `"none"` |
//!
//! World points and vectors (camera, lights) must fit `I32F32`
//! (`|x| < 2^31`); mesh positions (a sphere's whole extent) `I16F16`
//! (`-32768 <= x < 32768`); a mesh has at most 65536 vertices (a sphere
//! `2 + (stacks - 1) slices` and `2 (stacks - 1) slices` triangles).
//! Spheres, cylinders, cones, tori and the teapot are made by the core's
//! generators in fixed point ([`fixel::surface`], whose docs give their
//! layouts, normals and error bounds); `"analytic"` takes the generator's
//! normals, `"averaged"` replaces them by the core's area-weighted averages
//! ([`fixel::surface::average_normals_scratch`]). Front faces are
//! counter-clockwise as seen by the camera. For `triangles`, `"analytic"`
//! means the given `normals` (normalized), and `"averaged"` the
//! area-weighted average of the face normals around each vertex, computed
//! on the host in `f64` ([`crate::mesh::averaged_normals`]); for `obj`,
//! `"analytic"` means the file's normals (an error unless every face corner
//! names one) and the default takes them when every corner does. Positions are
//! model coordinates; the model transform ([`ModelSpec`]) scales them,
//! rotates them and then translates them into world space, computed on the
//! host in `f64` and rounded to `I32F32`.
//!
//! # Checks
//!
//! [`AnyScene::from_json`] checks everything the core would refuse before
//! anything is drawn, and every [`SceneError`] names the key path of the
//! offending value (`triangles[2].vertices[1].z`,
//! `meshes[1].material: no material named "blue"`,
//! `lights[0].point.attenuation[1]`), plus the line and column for errors
//! the JSON parser finds. Unknown keys are errors, and so is a material
//! name given twice.

mod check;
mod check3d;
mod file;
mod file3d;
mod surface;
mod world;

pub use check3d::{ATTENUATION_MAX, LIGHT_MAX};
pub use world::{
    wide, wide3, CameraSpec, LightSpec, MaterialSpec, MeshSpec, MethodSpec, ModelSpec,
    ProjectionSpec, ViewerSpec, World, MAX_LIGHTS,
};

use std::fmt;
use std::path::Path;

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
        match AnyScene::from_json_bytes(bytes)? {
            AnyScene::Screen(scene) => Ok(scene),
            AnyScene::World(_) => Err(SceneError::new(
                "",
                "a 3D scene, not a screen-space one: read it with `AnyScene` or `World`",
            )),
        }
    }
}

impl World {
    /// Parses and checks a 3D scene file.
    ///
    /// ```
    /// use fixel_examples::scene::World;
    ///
    /// let err = World::from_json(r#"{ "width": 8, "height": 8,
    ///     "camera": { "eye": [0, 0, 4], "target": [0, 0, 0],
    ///                 "perspective": { "fov_y_deg": 45, "near": 1, "far": 10 } },
    ///     "materials": { "red": { "ka": 0.2, "kd": 0.7, "ks": 0.5, "n": 32 } },
    ///     "meshes": [ { "sphere": { "center": [0, 0, 0], "radius": 1, "stacks": 4, "slices": 6 },
    ///                   "material": "blue" } ] }"#).unwrap_err();
    /// assert_eq!(err.to_string(), r#"meshes[0].material: no material named "blue" (defined: `red`)"#);
    /// ```
    pub fn from_json(text: &str) -> Result<Self, SceneError> {
        Self::from_json_bytes(text.as_bytes())
    }

    /// Parses and checks a 3D scene file given as bytes.
    pub fn from_json_bytes(bytes: &[u8]) -> Result<Self, SceneError> {
        match AnyScene::from_json_bytes(bytes)? {
            AnyScene::World(world) => Ok(world),
            AnyScene::Screen(_) => Err(SceneError::new(
                "",
                "a screen-space scene, not a 3D one: read it with `AnyScene` or `Scene`",
            )),
        }
    }
}

/// A checked scene of either kind: a file with any of the 3D keys
/// (`camera`, `ambient`, `lights`, `viewer`, `materials`, `meshes`) is a
/// [`World`], any other a screen-space [`Scene`].
#[derive(Clone, Debug, PartialEq)]
pub enum AnyScene {
    /// Screen-space triangles.
    Screen(Scene),
    /// Meshes seen by a camera.
    World(World),
}

impl AnyScene {
    /// Parses and checks a scene file of either kind.
    pub fn from_json(text: &str) -> Result<Self, SceneError> {
        Self::from_json_bytes(text.as_bytes())
    }

    /// Parses and checks a scene file of either kind, given as bytes; text
    /// that is not UTF-8 is an error with its line and column.
    ///
    /// Relative paths in the file (`meshes[i].obj.path`) are resolved
    /// against the current directory; [`AnyScene::from_json_bytes_in`]
    /// resolves them against the scene file's.
    pub fn from_json_bytes(bytes: &[u8]) -> Result<Self, SceneError> {
        Self::from_json_bytes_in(bytes, Path::new(""))
    }

    /// Parses and checks a scene file of either kind, given as bytes, with
    /// relative paths resolved against `dir` (the directory of the scene
    /// file).
    pub fn from_json_bytes_in(bytes: &[u8], dir: &Path) -> Result<Self, SceneError> {
        let mut json = serde_json::Deserializer::from_slice(bytes);
        let file: file::SceneFile = serde_path_to_error::deserialize(&mut json)
            .map_err(|e| SceneError::new(key_path(e.path()), e.into_inner().to_string()))?;
        // Trailing characters after the top-level object.
        json.end().map_err(|e| SceneError::new("", e.to_string()))?;
        if file.three_d_keys().is_empty() {
            check::scene(file).map(Self::Screen)
        } else {
            check3d::world(file, dir).map(Self::World)
        }
    }

    /// The target's width and height in pixels.
    pub fn size(&self) -> (u16, u16) {
        match self {
            Self::Screen(s) => (s.width, s.height),
            Self::World(w) => (w.width, w.height),
        }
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
