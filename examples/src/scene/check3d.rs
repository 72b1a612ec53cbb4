//! The checks of a 3D scene file, and its conversion to a [`World`].
//!
//! Every range the core would refuse is checked here, against the key
//! path that holds the value, before anything is drawn.

use std::path::Path;

use fixel::camera::CameraError;
use fixel::fixed::types::I16F16;
use fixel::light::{Lights, MAX_EXPONENT};
use fixel::mesh::MAX_VERTICES;
use fixel::{Cull, Rgba};

use super::check::side;
use super::file::SceneFile;
use super::file3d::{
    CameraFile, ConeFile, CullFile, CylinderFile, LightFile, MaterialFile, MeshFile, MethodFile,
    NormalsFile, ObjFile, SphereFile, TeapotFile, TorusFile, TrianglesFile, ViewerFile,
};
use super::world::{
    wide, CameraSpec, LightSpec, MaterialSpec, MeshSpec, MethodSpec, ModelSpec, ProjectionSpec,
    ViewerSpec, World, MAX_LIGHTS,
};
use super::{surface, SceneError};
use crate::mesh::{averaged_normals, normalize, position, ConvertError, F64Mesh, MeshData, AXES};

/// The ranges the core's lighting accepts (`fixel::light`, "Formats"):
/// coefficients `ka`, `kd`, `ks` and material colors in `[0, 1]`;
/// intensities (`ambient`, light colors) in `[0, LIGHT_MAX)`; attenuation
/// coefficients in `[0, ATTENUATION_MAX)`; exponents up to
/// [`fixel::light::MAX_EXPONENT`].
pub const LIGHT_MAX: f64 = 256.0;

/// The end of the range of attenuation coefficients: `2^15` (`I16F16`).
pub const ATTENUATION_MAX: f64 = 32768.0;

/// A value of the half-open `[0, max)` or closed `[0, max]` range.
#[derive(Clone, Copy)]
enum Range {
    Closed(f64),
    Open(f64),
}

const UNIT: Range = Range::Closed(1.0);
const LIGHT: Range = Range::Open(LIGHT_MAX);
const ATTENUATION: Range = Range::Open(ATTENUATION_MAX);

/// Checks a parsed file with 3D keys and converts it to a [`World`].
///
/// Relative paths in the file (`meshes[i].obj.path`) are resolved against
/// `base`, the directory of the scene file.
pub(super) fn world(file: SceneFile, base: &Path) -> Result<World, SceneError> {
    let width = side("width", file.width)?;
    let height = side("height", file.height)?;
    if file.triangles.is_some() {
        return Err(SceneError::new(
            "triangles",
            format!(
                "screen-space `triangles` cannot be mixed with the 3D keys (found {}) \
                 in one scene",
                quoted(&file.three_d_keys())
            ),
        ));
    }
    let camera = camera(
        file.camera
            .ok_or_else(|| SceneError::new("", "missing field `camera` (a 3D scene needs one)"))?,
        width,
        height,
    )?;
    let ambient = levels(
        "ambient",
        file.ambient.unwrap_or([0.0; 3]),
        LIGHT,
        "intensities",
    )?;
    let lights = lights(file.lights.unwrap_or_default())?;
    let viewer = match file.viewer {
        None | Some(ViewerFile::Local) => ViewerSpec::Local,
        Some(ViewerFile::Infinite) => ViewerSpec::Infinite,
    };
    in_view_space(&camera, &lights, viewer)?;
    let materials = file
        .materials
        .unwrap_or_default()
        .0
        .into_iter()
        .map(|(name, m)| {
            let checked = material(&format!("materials.{name}"), m)?;
            Ok((name, checked))
        })
        .collect::<Result<Vec<_>, SceneError>>()?;
    let meshes = file
        .meshes
        .ok_or_else(|| SceneError::new("", "missing field `meshes` (a 3D scene needs them)"))?
        .into_iter()
        .enumerate()
        .map(|(i, m)| mesh(&format!("meshes[{i}]"), m, &materials, base))
        .collect::<Result<_, _>>()?;
    Ok(World {
        width,
        height,
        background: Rgba::from_array(file.background),
        camera,
        ambient,
        lights,
        viewer,
        meshes,
    })
}

/// `` `a`, `b` `` for messages.
pub(super) fn quoted(keys: &[&str]) -> String {
    let keys: Vec<String> = keys.iter().map(|k| format!("`{k}`")).collect();
    keys.join(", ")
}

/// A point or vector of world space: each component an `I32F32`.
fn point(path: &str, v: [f64; 3]) -> Result<[f64; 3], SceneError> {
    for (k, &x) in v.iter().enumerate() {
        if wide(x).is_none() {
            return Err(SceneError::new(
                format!("{path}[{k}]"),
                format!(
                    "{x} is outside the range of world coordinates (I32F32): \
                     -2147483648 <= {} < 2147483648",
                    AXES[k]
                ),
            ));
        }
    }
    Ok(v)
}

/// A coefficient, intensity or color component in its range; `what`
/// names the range in the message.
fn level(path: &str, x: f64, range: Range, what: &str) -> Result<f64, SceneError> {
    let (inside, upper) = match range {
        Range::Closed(max) => ((0.0..=max).contains(&x), format!("<= {max}")),
        Range::Open(max) => ((0.0..max).contains(&x), format!("< {max}")),
    };
    if inside {
        Ok(x)
    } else {
        Err(SceneError::new(
            path,
            format!("{x} is outside the range of {what}: 0 <= value {upper}"),
        ))
    }
}

fn levels(path: &str, v: [f64; 3], range: Range, what: &str) -> Result<[f64; 3], SceneError> {
    for (k, &x) in v.iter().enumerate() {
        level(&format!("{path}[{k}]"), x, range, what)?;
    }
    Ok(v)
}

fn positive(path: &str, x: f64, what: &str) -> Result<f64, SceneError> {
    if x > 0.0 {
        Ok(x)
    } else {
        Err(SceneError::new(
            path,
            format!("{what} must be positive, found {x}"),
        ))
    }
}

fn camera(c: CameraFile, width: u16, height: u16) -> Result<CameraSpec, SceneError> {
    let eye = point("camera.eye", c.eye)?;
    let target = point("camera.target", c.target)?;
    let up = point("camera.up", c.up)?;
    let (projection, key) = match (c.perspective, c.orthographic) {
        (Some(_), Some(_)) => {
            return Err(SceneError::new(
                "camera.orthographic",
                "give `perspective` or `orthographic`, not both",
            ))
        }
        (None, None) => {
            return Err(SceneError::new(
                "camera",
                "missing field `perspective` or `orthographic`",
            ))
        }
        (Some(p), None) => {
            let path = "camera.perspective";
            if !(p.fov_y_deg > 0.0 && p.fov_y_deg < 180.0) {
                return Err(SceneError::new(
                    format!("{path}.fov_y_deg"),
                    format!("{} is outside 0 < fov_y_deg < 180 (degrees)", p.fov_y_deg),
                ));
            }
            let focal = ProjectionSpec::focal(p.fov_y_deg);
            if wide(focal).is_none() {
                return Err(SceneError::new(
                    format!("{path}.fov_y_deg"),
                    format!(
                        "{} degrees is too narrow: its focal factor 1 / tan(fov_y / 2) = {focal} \
                         is outside I32F32",
                        p.fov_y_deg
                    ),
                ));
            }
            positive(&format!("{path}.near"), p.near, "the near distance")?;
            depth_range(path, p.near, p.far)?;
            let spec = ProjectionSpec::Perspective {
                fov_y_deg: p.fov_y_deg,
                near: p.near,
                far: p.far,
            };
            (spec, path)
        }
        (None, Some(o)) => {
            let path = "camera.orthographic";
            positive(&format!("{path}.height"), o.height, "the height")?;
            if wide(o.height).is_none() {
                return Err(SceneError::new(
                    format!("{path}.height"),
                    format!("{} is outside I32F32", o.height),
                ));
            }
            depth_range(path, o.near, o.far)?;
            let spec = ProjectionSpec::Orthographic {
                height: o.height,
                near: o.near,
                far: o.far,
            };
            (spec, path)
        }
    };
    let spec = CameraSpec {
        eye,
        target,
        up,
        projection,
    };
    spec.view().map_err(|e| match e {
        CameraError::EyeAtTarget => SceneError::new("camera.target", e.to_string()),
        CameraError::UpParallel => SceneError::new("camera.up", e.to_string()),
        _ => SceneError::new("camera.eye", format!("{e} (the view transform)")),
    })?;
    spec.core_projection()
        .and_then(|p| p.clip_map(width, height))
        .map_err(|e| SceneError::new(key, format!("{e} (for a {width} x {height} target)")))?;
    Ok(spec)
}

fn depth_range(path: &str, near: f64, far: f64) -> Result<(), SceneError> {
    for (key, x) in [("near", near), ("far", far)] {
        if wide(x).is_none() {
            return Err(SceneError::new(
                format!("{path}.{key}"),
                format!("{x} is outside I32F32"),
            ));
        }
    }
    if far > near {
        Ok(())
    } else {
        Err(SceneError::new(
            format!("{path}.far"),
            format!("{far} must be beyond near = {near}"),
        ))
    }
}

fn lights(lights: Vec<LightFile>) -> Result<Vec<LightSpec>, SceneError> {
    if lights.len() > MAX_LIGHTS {
        return Err(SceneError::new(
            "lights",
            format!("{} lights, at most {MAX_LIGHTS} allowed", lights.len()),
        ));
    }
    lights
        .into_iter()
        .enumerate()
        .map(|(i, light)| match light {
            LightFile::Directional(d) => {
                let path = format!("lights[{i}].directional");
                let direction = point(&format!("{path}.direction"), d.direction)?;
                if direction == [0.0; 3] {
                    return Err(SceneError::new(
                        format!("{path}.direction"),
                        "must not be zero (it is the direction the light travels)",
                    ));
                }
                Ok(LightSpec::Directional {
                    direction,
                    color: levels(&format!("{path}.color"), d.color, LIGHT, "intensities")?,
                })
            }
            LightFile::Point(p) => {
                let path = format!("lights[{i}].point");
                let attenuation = levels(
                    &format!("{path}.attenuation"),
                    p.attenuation,
                    ATTENUATION,
                    "attenuation coefficients",
                )?;
                Ok(LightSpec::Point {
                    position: point(&format!("{path}.position"), p.position)?,
                    color: levels(&format!("{path}.color"), p.color, LIGHT, "intensities")?,
                    attenuation,
                })
            }
        })
        .collect()
}

/// Each light moved to view space by the core, as the renderer will: a
/// position or direction the view transform takes out of `I32F32` is
/// refused here, naming the light.
fn in_view_space(
    camera: &CameraSpec,
    lights: &[LightSpec],
    viewer: ViewerSpec,
) -> Result<(), SceneError> {
    // The camera was checked: its view exists.
    let Ok(view) = camera.view() else {
        return Ok(());
    };
    for (i, light) in lights.iter().enumerate() {
        let key = match light {
            LightSpec::Directional { .. } => "directional.direction",
            LightSpec::Point { .. } => "point.position",
        };
        Lights::<1>::new([I16F16::ZERO; 3], &[light.core()], viewer.core(), &view).map_err(
            |e| {
                SceneError::new(
                    format!("lights[{i}].{key}"),
                    format!("{e} (moved to view space)"),
                )
            },
        )?;
    }
    Ok(())
}

fn material(path: &str, m: MaterialFile) -> Result<MaterialSpec, SceneError> {
    if !(0.0..=1.0).contains(&m.alpha) {
        return Err(SceneError::new(
            format!("{path}.alpha"),
            format!("{} is outside 0 <= alpha <= 1", m.alpha),
        ));
    }
    if m.n > MAX_EXPONENT {
        return Err(SceneError::new(
            format!("{path}.n"),
            format!(
                "{} is larger than the largest specular exponent, {MAX_EXPONENT}",
                m.n
            ),
        ));
    }
    Ok(MaterialSpec {
        ka: level(&format!("{path}.ka"), m.ka, UNIT, "coefficients")?,
        kd: level(&format!("{path}.kd"), m.kd, UNIT, "coefficients")?,
        ks: level(&format!("{path}.ks"), m.ks, UNIT, "coefficients")?,
        n: m.n,
        ambient_color: levels(
            &format!("{path}.ambient_color"),
            m.ambient_color,
            UNIT,
            "material colors",
        )?,
        diffuse_color: levels(
            &format!("{path}.diffuse_color"),
            m.diffuse_color,
            UNIT,
            "material colors",
        )?,
        specular_color: levels(
            &format!("{path}.specular_color"),
            m.specular_color,
            UNIT,
            "material colors",
        )?,
        alpha: m.alpha,
    })
}

/// The keys that give a mesh's surface, exactly one a mesh.
const KINDS: &[&str] = &[
    "sphere",
    "triangles",
    "obj",
    "cylinder",
    "cone",
    "torus",
    "teapot",
];

/// The surface of a mesh, as its key gives it.
enum Kind {
    Sphere(SphereFile),
    Triangles(TrianglesFile),
    Obj(ObjFile),
    Cylinder(CylinderFile),
    Cone(ConeFile),
    Torus(TorusFile),
    Teapot(TeapotFile),
}

fn mesh(
    path: &str,
    m: MeshFile,
    materials: &[(String, MaterialSpec)],
    base: &Path,
) -> Result<MeshSpec, SceneError> {
    let mut kinds: Vec<(&str, Kind)> = Vec::new();
    if let Some(s) = m.sphere {
        kinds.push(("sphere", Kind::Sphere(s)));
    }
    if let Some(t) = m.triangles {
        kinds.push(("triangles", Kind::Triangles(t)));
    }
    if let Some(o) = m.obj {
        kinds.push(("obj", Kind::Obj(o)));
    }
    if let Some(c) = m.cylinder {
        kinds.push(("cylinder", Kind::Cylinder(c)));
    }
    if let Some(c) = m.cone {
        kinds.push(("cone", Kind::Cone(c)));
    }
    if let Some(t) = m.torus {
        kinds.push(("torus", Kind::Torus(t)));
    }
    if let Some(t) = m.teapot {
        kinds.push(("teapot", Kind::Teapot(t)));
    }
    let kind = match kinds.len() {
        0 => {
            return Err(SceneError::new(
                path,
                format!("missing field: one of {}", quoted(KINDS)),
            ))
        }
        1 => kinds.pop(),
        _ => {
            return Err(SceneError::new(
                format!("{path}.{}", kinds[1].0),
                format!("give `{}` or `{}`, not both", kinds[0].0, kinds[1].0),
            ))
        }
    };
    // Closed surfaces are culled by default; the convex ones among them
    // need no depth test when drawn alone.
    let (data, closed, convex) = match kind {
        Some((key, Kind::Sphere(s))) => (
            surface::sphere(&format!("{path}.{key}"), s, m.normals)?,
            true,
            true,
        ),
        Some((key, Kind::Triangles(t))) => (
            triangles(&format!("{path}.{key}"), t, path, m.normals)?,
            false,
            false,
        ),
        Some((key, Kind::Obj(o))) => (
            obj(&format!("{path}.{key}"), o, m.normals, base)?,
            false,
            false,
        ),
        Some((key, Kind::Cylinder(c))) => {
            let closed = c.caps;
            let data = surface::cylinder_mesh(&format!("{path}.{key}"), c, m.normals)?;
            (data, closed, closed)
        }
        Some((key, Kind::Cone(c))) => {
            let closed = c.caps;
            (
                surface::cone_mesh(&format!("{path}.{key}"), c, m.normals)?,
                closed,
                closed,
            )
        }
        Some((key, Kind::Torus(t))) => (
            surface::torus_mesh(&format!("{path}.{key}"), t, m.normals)?,
            true,
            false,
        ),
        // Not closed: the lid sits inside the rim, the spout and handle are
        // open at their ends.
        Some((key, Kind::Teapot(t))) => (
            surface::teapot_mesh(&format!("{path}.{key}"), t, m.normals)?,
            false,
            false,
        ),
        None => return Err(SceneError::new(path, "no mesh")),
    };
    let material = materials
        .iter()
        .find(|(name, _)| *name == m.material)
        .map(|(_, spec)| *spec)
        .ok_or_else(|| {
            let defined: Vec<&str> = materials.iter().map(|(n, _)| n.as_str()).collect();
            let defined = if defined.is_empty() {
                "none is defined".to_string()
            } else {
                format!("defined: {}", quoted(&defined))
            };
            SceneError::new(
                format!("{path}.material"),
                format!("no material named {:?} ({defined})", m.material),
            )
        })?;
    let method = match m.shading {
        None => MethodSpec::default(),
        Some(MethodFile::Flat) => MethodSpec::Flat,
        Some(MethodFile::Gouraud) => MethodSpec::Gouraud,
        Some(MethodFile::Phong) => MethodSpec::Phong,
    };
    let cull = match m.cull {
        None if closed => Cull::Back,
        None => Cull::None,
        Some(CullFile::Back) => Cull::Back,
        Some(CullFile::Front) => Cull::Front,
        Some(CullFile::None) => Cull::None,
    };
    let model = model(path, m.translate, m.scale, m.rotate_deg)?;
    Ok(MeshSpec {
        data,
        model,
        material_name: m.material,
        material,
        method,
        cull,
        convex,
    })
}

fn triangles(
    path: &str,
    t: TrianglesFile,
    mesh_path: &str,
    normals: Option<NormalsFile>,
) -> Result<MeshData, SceneError> {
    let count = t.positions.len();
    if count > MAX_VERTICES {
        return Err(SceneError::new(
            format!("{path}.positions"),
            format!("{count} vertices, at most {MAX_VERTICES} allowed"),
        ));
    }
    for (k, p) in t.positions.iter().enumerate() {
        for (axis, &c) in p.iter().enumerate() {
            if position(c).is_none() {
                return Err(SceneError::new(
                    format!("{path}.positions[{k}][{axis}]"),
                    format!(
                        "{c} is outside the range of positions (I16F16): -32768 <= {} < 32768",
                        AXES[axis]
                    ),
                ));
            }
        }
    }
    for (k, tri) in t.indices.iter().enumerate() {
        for (c, &index) in tri.iter().enumerate() {
            if index as usize >= count {
                return Err(SceneError::new(
                    format!("{path}.indices[{k}][{c}]"),
                    format!("vertex {index} does not exist ({count} positions)"),
                ));
            }
        }
    }
    let normals =
        match (normals, t.normals) {
            (Some(NormalsFile::Averaged), Some(_)) => return Err(SceneError::new(
                format!("{mesh_path}.normals"),
                "\"averaged\" asks to compute the normals, but `triangles.normals` gives them; \
                 remove one",
            )),
            (Some(NormalsFile::Analytic), None) => {
                return Err(SceneError::new(
                    format!("{mesh_path}.normals"),
                    "\"analytic\" needs `triangles.normals` (a triangle mesh has no surface \
                 to derive them from); omit it for averaged normals",
                ))
            }
            (_, Some(given)) => {
                if given.len() != count {
                    return Err(SceneError::new(
                        format!("{path}.normals"),
                        format!("{} normals for {count} positions", given.len()),
                    ));
                }
                for (k, n) in given.iter().enumerate() {
                    if normalize(*n).is_none() {
                        return Err(SceneError::new(
                            format!("{path}.normals[{k}]"),
                            "a normal must not be zero",
                        ));
                    }
                }
                given
            }
            (_, None) => {
                let mut used = vec![false; count];
                for tri in &t.indices {
                    for &i in tri {
                        used[i as usize] = true;
                    }
                }
                averaged_normals(&t.positions, &t.indices)
                    .into_iter()
                    .enumerate()
                    .map(|(k, n)| match n {
                        Some(n) => Ok(n),
                        // A vertex no triangle uses is never lit: any unit vector.
                        None if !used[k] => Ok([0.0, 0.0, 1.0]),
                        None => Err(SceneError::new(
                            format!("{path}.positions[{k}]"),
                            "the averaged normal is zero: the faces around this vertex \
                         have no area or cancel; give `normals`",
                        )),
                    })
                    .collect::<Result<_, _>>()?
            }
        };
    let mesh = F64Mesh {
        positions: t.positions,
        normals,
        indices: t.indices,
    };
    convert(path, mesh_path, &mesh)
}

/// `translate`, `scale` and `rotate_deg` of the mesh at `path`.
fn model(
    path: &str,
    translate: Option<[f64; 3]>,
    scale: Option<f64>,
    rotate: Option<[f64; 4]>,
) -> Result<ModelSpec, SceneError> {
    let translate = point(&format!("{path}.translate"), translate.unwrap_or([0.0; 3]))?;
    let scale = match scale {
        None => 1.0,
        Some(s) => {
            let key = format!("{path}.scale");
            positive(&key, s, "the scale")?;
            if wide(s).is_none() {
                return Err(SceneError::new(key, format!("{s} is outside I32F32")));
            }
            s
        }
    };
    let rotate_deg = match rotate {
        None => None,
        Some([x, y, z, degrees]) => {
            let key = format!("{path}.rotate_deg");
            let axis = point(&key, [x, y, z])?;
            if normalize(axis).is_none() {
                return Err(SceneError::new(
                    key,
                    "the axis [x, y, z] of [x, y, z, degrees] must not be zero",
                ));
            }
            if !degrees.is_finite() {
                return Err(SceneError::new(
                    format!("{key}[3]"),
                    format!("the angle {degrees} is not finite"),
                ));
            }
            Some((axis, degrees))
        }
    };
    // Every entry of a rotation is within [-1, 1], so `scale R` is within
    // the scale's range: `ModelSpec::core` exists. (What the transform does
    // to the positions is checked when drawing, naming the mesh.)
    Ok(ModelSpec {
        translate,
        scale,
        rotate_deg,
    })
}

/// `obj`: the file at `path`, relative to the scene file's directory.
fn obj(
    path: &str,
    o: ObjFile,
    normals: Option<NormalsFile>,
    base: &Path,
) -> Result<MeshData, SceneError> {
    let choice = match normals {
        None => crate::obj::Normals::FileOrAveraged,
        Some(NormalsFile::Analytic) => crate::obj::Normals::File,
        Some(NormalsFile::Averaged) => crate::obj::Normals::Averaged,
    };
    crate::obj::load_with(base.join(&o.path), choice)
        .map_err(|e| SceneError::new(format!("{path}.path"), e.to_string()))
}

/// The conversion to the core's formats; everything it refuses was
/// checked before, so an error here names the mesh as a whole.
fn convert(path: &str, mesh_path: &str, mesh: &F64Mesh) -> Result<MeshData, SceneError> {
    MeshData::from_f64(mesh).map_err(|e| match e {
        ConvertError::Position { .. } => SceneError::new(path, e.to_string()),
        _ => SceneError::new(mesh_path, e.to_string()),
    })
}
