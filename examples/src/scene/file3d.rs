//! The 3D keys of a scene file as JSON spells them, before any range is
//! checked (ARCHITECTURE.md: "3D scenes add camera, ambient, lights, materials and
//! meshes").
//!
//! Like the screen-space structs, every struct denies unknown fields. Keys
//! that hold one of several shapes (`perspective` or `orthographic`,
//! `sphere` or `triangles`) are optional fields checked by
//! [`super::check3d`], so that the message names the key.

use std::fmt;

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;

/// `camera`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CameraFile {
    pub eye: [f64; 3],
    pub target: [f64; 3],
    #[serde(default = "y_up")]
    pub up: [f64; 3],
    pub perspective: Option<PerspectiveFile>,
    pub orthographic: Option<OrthographicFile>,
}

fn y_up() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

/// `camera.perspective`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PerspectiveFile {
    pub fov_y_deg: f64,
    pub near: f64,
    pub far: f64,
}

/// `camera.orthographic`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct OrthographicFile {
    pub height: f64,
    pub near: f64,
    pub far: f64,
}

/// One element of `lights`: `{ "directional": { ... } }` or
/// `{ "point": { ... } }`.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum LightFile {
    Directional(DirectionalFile),
    Point(PointFile),
}

/// `lights[i].directional`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DirectionalFile {
    pub direction: [f64; 3],
    pub color: [f64; 3],
}

/// `lights[i].point`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PointFile {
    pub position: [f64; 3],
    pub color: [f64; 3],
    pub attenuation: [f64; 3],
}

/// `viewer`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum ViewerFile {
    Local,
    Infinite,
}

/// `materials`: names to materials, in file order; a name given twice is
/// an error (a JSON map would silently keep the last).
#[derive(Debug, Default)]
pub(super) struct MaterialsFile(pub Vec<(String, MaterialFile)>);

impl<'de> Deserialize<'de> for MaterialsFile {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Names;

        impl<'de> Visitor<'de> for Names {
            type Value = MaterialsFile;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a map of material names to materials")
            }

            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<MaterialsFile, A::Error> {
                let mut out: Vec<(String, MaterialFile)> = Vec::new();
                while let Some(name) = map.next_key::<String>()? {
                    if out.iter().any(|(n, _)| *n == name) {
                        return Err(de::Error::custom(format!(
                            "the material `{name}` is defined twice"
                        )));
                    }
                    let material = map.next_value()?;
                    out.push((name, material));
                }
                Ok(MaterialsFile(out))
            }
        }

        deserializer.deserialize_map(Names)
    }
}

/// `materials.NAME`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MaterialFile {
    pub ka: f64,
    pub kd: f64,
    pub ks: f64,
    pub n: u32,
    #[serde(default = "white")]
    pub ambient_color: [f64; 3],
    #[serde(default = "white")]
    pub diffuse_color: [f64; 3],
    #[serde(default = "white")]
    pub specular_color: [f64; 3],
    #[serde(default = "opaque")]
    pub alpha: f64,
}

fn white() -> [f64; 3] {
    [1.0; 3]
}

fn opaque() -> f64 {
    1.0
}

/// One element of `meshes`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MeshFile {
    pub sphere: Option<SphereFile>,
    pub triangles: Option<TrianglesFile>,
    pub obj: Option<ObjFile>,
    pub cylinder: Option<CylinderFile>,
    pub cone: Option<ConeFile>,
    pub torus: Option<TorusFile>,
    pub teapot: Option<TeapotFile>,
    pub translate: Option<[f64; 3]>,
    pub scale: Option<f64>,
    pub rotate_deg: Option<[f64; 4]>,
    pub normals: Option<NormalsFile>,
    pub material: String,
    pub shading: Option<MethodFile>,
    pub cull: Option<CullFile>,
}

/// `meshes[i].sphere`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SphereFile {
    pub center: [f64; 3],
    pub radius: f64,
    pub stacks: u32,
    pub slices: u32,
}

/// `meshes[i].triangles`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TrianglesFile {
    pub positions: Vec<[f64; 3]>,
    pub normals: Option<Vec<[f64; 3]>>,
    pub indices: Vec<[u32; 3]>,
}

/// `meshes[i].cylinder`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CylinderFile {
    pub radius: f64,
    pub height: f64,
    pub slices: u32,
    #[serde(default = "one")]
    pub stacks: u32,
    #[serde(default = "yes")]
    pub caps: bool,
}

/// `meshes[i].cone`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ConeFile {
    pub radius: f64,
    pub height: f64,
    pub slices: u32,
    #[serde(default = "yes")]
    pub caps: bool,
}

/// `meshes[i].torus`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TorusFile {
    pub major: f64,
    pub minor: f64,
    pub rings: u32,
    pub sides: u32,
}

/// `meshes[i].teapot`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TeapotFile {
    pub segments: u32,
}

fn one() -> u32 {
    1
}

fn yes() -> bool {
    true
}

/// `meshes[i].obj`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ObjFile {
    pub path: String,
}

/// `meshes[i].normals`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum NormalsFile {
    Analytic,
    Averaged,
}

/// `meshes[i].shading`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum MethodFile {
    Flat,
    Gouraud,
    Phong,
}

/// `meshes[i].cull`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum CullFile {
    Back,
    Front,
    None,
}
