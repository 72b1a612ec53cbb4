//! OBJ files loaded into the core's mesh formats: counts, positions,
//! normals (the file's or averaged) and every error.

use std::path::{Path, PathBuf};

use fixel::fixed::types::I2F30;
use fixel::mesh::MAX_VERTICES;
use fixel_examples::mesh::MeshData;
use fixel_examples::obj::{load, load_with, Normals, ObjError};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// 3 LSB of `I2F30` and the rounding of the f64 reference: the core's
/// bound for averaged normals (exact sums, normalized within 3 LSB).
const TOL: f64 = 3.0 / 1_073_741_824.0 + 1e-15;

fn f(x: I2F30) -> f64 {
    x.to_num::<f64>()
}

/// Each normal as f64, checked to be unit within the rounding of `I2F30`.
fn unit_normals(mesh: &MeshData) -> Vec<[f64; 3]> {
    mesh.normals
        .iter()
        .map(|n| {
            let n = n.map(f);
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            // Three components each within 3 LSB of I2F30 (the core's bound
            // for averaged normals; the file's are rounded, within 2^-31).
            assert!((len - 1.0).abs() < 3.0 * 3.0 * TOL, "|n| = {len}");
            n
        })
        .collect()
}

/// The area-weighted averaged normals of the loaded mesh, in f64: the sum
/// of `(p1 - p0) x (p2 - p0)` over the triangles at each vertex, normalized.
fn reference_normals(mesh: &MeshData) -> Vec<[f64; 3]> {
    let ps = positions(mesh);
    let mut sum = vec![[0.0; 3]; ps.len()];
    for t in &mesh.indices {
        let [a, b, c] = t.map(|i| ps[usize::from(i)]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        for &i in t {
            for k in 0..3 {
                sum[usize::from(i)][k] += n[k];
            }
        }
    }
    sum.into_iter()
        .map(|s| {
            let len = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
            s.map(|c| c / len)
        })
        .collect()
}

fn positions(mesh: &MeshData) -> Vec<[f64; 3]> {
    mesh.positions
        .iter()
        .map(|p| p.map(|c| c.to_num::<f64>()))
        .collect()
}

/// A temporary OBJ file with `text`, removed when dropped.
struct Temp(PathBuf);

impl Temp {
    fn new(name: &str, text: &str) -> Self {
        let path =
            std::env::temp_dir().join(format!("fixel-obj-{}-{name}.obj", std::process::id()));
        std::fs::write(&path, text).unwrap();
        Self(path)
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

#[test]
fn an_octahedron_without_normals_gets_the_vertex_directions() {
    let mesh = load(data("octahedron.obj")).unwrap();
    assert_eq!((mesh.positions.len(), mesh.indices.len()), (6, 8));
    mesh.mesh().unwrap();
    // The four faces around each vertex have the same area, and their
    // normals (±1, ±1, ±1)/sqrt 3 average to the vertex's axis exactly.
    for (p, n) in positions(&mesh).iter().zip(unit_normals(&mesh)) {
        assert_eq!(&n, p, "the normal at {p:?}");
    }
    // Every triangle is counter-clockwise seen from outside.
    let ps = positions(&mesh);
    for t in &mesh.indices {
        let [a, b, c] = t.map(|i| ps[usize::from(i)]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let center = [0, 1, 2].map(|k| a[k] + b[k] + c[k]);
        assert!(n[0] * center[0] + n[1] * center[1] + n[2] * center[2] > 0.0);
    }
}

#[test]
fn a_cube_with_a_normal_a_face_keeps_hard_edges() {
    let mesh = load(data("cube.obj")).unwrap();
    // Six quads, two triangles each; each corner is a position with its
    // face's normal: 8 positions x 3 faces.
    assert_eq!((mesh.positions.len(), mesh.indices.len()), (24, 12));
    let normals = unit_normals(&mesh);
    let ps = positions(&mesh);
    for (p, n) in ps.iter().zip(&normals) {
        // The face normal is an axis, and the corner lies on that face.
        let axis = n.iter().position(|c| c.abs() == 1.0).unwrap();
        assert_eq!(n.iter().filter(|c| **c == 0.0).count(), 2, "{n:?}");
        assert_eq!(p[axis], n[axis], "{p:?} {n:?}");
    }
    // Each triangle's three corners share the face's normal.
    for t in &mesh.indices {
        let [a, b, c] = t.map(|i| normals[usize::from(i)]);
        assert!(a == b && b == c);
    }
    // Averaged instead: the 8 corners merge; each normal points into its
    // corner's octant (the quads' fans weight the three faces unequally).
    let smooth = load_with(data("cube.obj"), Normals::Averaged).unwrap();
    assert_eq!((smooth.positions.len(), smooth.indices.len()), (8, 12));
    let reference = reference_normals(&smooth);
    for ((p, n), r) in positions(&smooth)
        .iter()
        .zip(unit_normals(&smooth))
        .zip(reference)
    {
        for k in 0..3 {
            assert!(n[k] * p[k] > 0.0, "{p:?} {n:?}");
            assert!((n[k] - r[k]).abs() < TOL, "{n:?} vs {r:?}");
        }
    }
    assert_eq!(load_with(data("cube.obj"), Normals::File).unwrap(), mesh);
}

#[test]
fn a_file_with_some_normals_gets_averaged_ones_across_its_groups() {
    let mesh = load(data("pyramid.obj")).unwrap();
    // Five positions shared by both groups; four side triangles and the
    // base quad's two.
    assert_eq!((mesh.positions.len(), mesh.indices.len()), (5, 6));
    let normals = unit_normals(&mesh);
    let ps = positions(&mesh);
    let apex = ps.iter().position(|p| *p == [0.0, 1.5, 0.0]).unwrap();
    // The four sides around the apex: their x and z cancel.
    assert_eq!(normals[apex], [0.0, 1.0, 0.0]);
    // A base corner (1, 0, 1): in the sides +z, (0, 2, 3), and +x,
    // (3, 2, 0) (each (p1 - p0) x (p2 - p0)), and in both halves of the
    // base's fan, (0, -4, 0) each: the sum (3, -4, 3).
    let corner = ps.iter().position(|p| *p == [1.0, 0.0, 1.0]).unwrap();
    let s34 = 34f64.sqrt();
    let expected = [3.0 / s34, -4.0 / s34, 3.0 / s34];
    for (n, r) in normals.iter().zip(reference_normals(&mesh)) {
        for k in 0..3 {
            assert!((n[k] - r[k]).abs() < TOL, "{n:?} vs {r:?}");
        }
    }
    for k in 0..3 {
        assert!(
            (normals[corner][k] - expected[k]).abs() < TOL,
            "{:?} vs {expected:?}",
            normals[corner]
        );
    }
    assert!(matches!(
        load_with(data("pyramid.obj"), Normals::File),
        Err(ObjError::NoNormals { .. })
    ));
}

#[test]
fn a_missing_file_is_not_found() {
    let err = load(data("no-such.obj")).unwrap_err();
    assert!(matches!(err, ObjError::NotFound { .. }), "{err:?}");
    assert!(
        err.to_string().ends_with("no-such.obj`: no such file"),
        "{err}"
    );
}

#[test]
fn a_parse_error_names_its_line() {
    let file = Temp::new(
        "parse",
        "# a comment\nv 0 0 0\nv 1 0 0\nv 0 1 zero\nv 0 0 1\nf 1 2 3\n",
    );
    let err = load(&file.0).unwrap_err();
    let ObjError::Parse { line, error, .. } = &err else {
        panic!("{err:?}");
    };
    assert_eq!(
        (*line, *error),
        (Some(4), tobj::LoadError::PositionParseError)
    );
    assert!(
        err.to_string().ends_with(", line 4: position parse error"),
        "{err}"
    );
    // A face that names a vertex the file does not have.
    let file = Temp::new("bounds", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
    let err = load(&file.0).unwrap_err();
    assert!(
        matches!(
            err,
            ObjError::Parse {
                line: Some(5),
                error: tobj::LoadError::FaceVertexOutOfBounds,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn a_coordinate_outside_i16f16_names_its_line() {
    let file = Temp::new("range", "v 0 0 0\nv 1 0 0\nv 0 -32768.00001 0\nf 1 2 3\n");
    let err = load(&file.0).unwrap_err();
    assert_eq!(
        err,
        ObjError::Coordinate {
            path: file.0.clone(),
            line: 3,
            axis: 1,
            value: -32768.00001
        }
    );
    assert!(err.to_string().ends_with(
        "line 3: y = -32768.00001 is outside the range of positions (I16F16): -32768 <= y < 32768"
    ));
    // The ends of the range: -32768 is in, 32768 - 2^-17 rounds to the
    // largest I16F16, 32768 is out.
    let file = Temp::new(
        "ends",
        "v -32768 0 0\nv 32767.9999923 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    load(&file.0).unwrap();
    // A w divides: 1 / 2^-16 is out of range.
    let file = Temp::new(
        "w",
        "v 0 0 0\nv 1 0 0 0.0000152587890625\nv 0 1 0\nf 1 2 3\n",
    );
    assert!(matches!(
        load(&file.0),
        Err(ObjError::Coordinate {
            line: 2,
            axis: 0,
            value: 65536.0,
            ..
        })
    ));
    let file = Temp::new("end", "v 0 0 0\nv 0 0 32768\nv 0 1 0\nf 1 2 3\n");
    assert!(matches!(
        load(&file.0),
        Err(ObjError::Coordinate {
            line: 2,
            axis: 2,
            ..
        })
    ));
}

#[test]
fn more_than_65536_vertices_are_refused() {
    // A strip of 32,769 x 2 vertices: 65,538 positions, all used.
    let columns: u32 = 32_769;
    let mut text = String::new();
    for i in 0..columns {
        let x = f64::from(i) / 4.0;
        text.push_str(&format!("v {x} 0 0\nv {x} 1 0\n"));
    }
    for i in 0..columns - 1 {
        let (a, b, c, d) = (2 * i + 1, 2 * i + 3, 2 * i + 4, 2 * i + 2);
        text.push_str(&format!("f {a} {b} {c} {d}\n"));
    }
    let file = Temp::new("many", &text);
    let err = load(&file.0).unwrap_err();
    assert_eq!(
        err,
        ObjError::TooManyVertices {
            path: file.0.clone(),
            count: 2 * columns as usize
        }
    );
    assert!(2 * columns as usize > MAX_VERTICES);
    assert!(err
        .to_string()
        .ends_with("65538 vertices, at most 65536 allowed"));
}

#[test]
fn degenerate_faces_and_empty_files_are_refused() {
    // Three points on a line: the face has no area, its normal is zero.
    let file = Temp::new("flat", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    assert!(matches!(
        load(&file.0),
        Err(ObjError::ZeroNormal {
            from_file: false,
            ..
        })
    ));
    let file = Temp::new(
        "zero",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n",
    );
    assert!(matches!(
        load(&file.0),
        Err(ObjError::ZeroNormal {
            from_file: true,
            ..
        })
    ));
    let file = Temp::new("empty", "# nothing\nv 0 0 0\n");
    assert!(matches!(load(&file.0), Err(ObjError::NoFaces { .. })));
}

/// A scene of one OBJ mesh, `path` relative to `tests/data`.
fn obj_scene(path: &str, normals: Option<&str>) -> String {
    let normals = normals.map_or(String::new(), |n| format!(r#""normals": "{n}","#));
    format!(
        r#"{{ "width": 48, "height": 36,
        "camera": {{ "eye": [2, 3, 4], "target": [0, 0, 0],
                    "perspective": {{ "fov_y_deg": 45, "near": 1, "far": 20 }} }},
        "ambient": [1, 1, 1],
        "lights": [ {{ "directional": {{ "direction": [-1, -2, -1], "color": [1, 1, 1] }} }} ],
        "materials": {{ "m": {{ "ka": 0.2, "kd": 0.7, "ks": 0.3, "n": 16 }} }},
        "meshes": [ {{ "obj": {{ "path": "{path}" }}, {normals} "material": "m" }} ] }}"#
    )
}

#[test]
fn a_scene_reads_obj_files_relative_to_its_directory() {
    use fixel::{Cull, Target, Z_FAR};
    use fixel_examples::render::{render_world, Mode};
    use fixel_examples::scene::{AnyScene, World};

    let dir = data("");
    let read = |text: &str| match AnyScene::from_json_bytes_in(text.as_bytes(), &dir) {
        Ok(AnyScene::World(w)) => Ok(w),
        Ok(AnyScene::Screen(_)) => panic!("a 3D scene"),
        Err(e) => Err(e),
    };
    let world: World = read(&obj_scene("cube.obj", None)).unwrap();
    let mesh = &world.meshes[0];
    assert_eq!(mesh.data, load(data("cube.obj")).unwrap());
    // A file may hold an open surface: nothing is culled by default.
    assert_eq!(mesh.cull, Cull::None);
    let frame = render_world(&world, Mode::Exact).unwrap();
    assert!(frame.pixel(24, 18).unwrap().z < Z_FAR);
    let averaged = read(&obj_scene("cube.obj", Some("averaged"))).unwrap();
    assert_eq!(averaged.meshes[0].data.positions.len(), 8);
    let err = read(&obj_scene("pyramid.obj", Some("analytic"))).unwrap_err();
    assert_eq!(err.path(), "meshes[0].obj.path");
    assert!(err
        .message()
        .contains("not every face corner names a normal"));
    let err = read(&obj_scene("missing.obj", None)).unwrap_err();
    assert_eq!(err.path(), "meshes[0].obj.path");
    assert!(
        err.message().ends_with("missing.obj`: no such file"),
        "{err}"
    );
    // Unknown keys are refused as everywhere.
    let err = read(&obj_scene("cube.obj", None).replace(r#""path""#, r#""file""#)).unwrap_err();
    assert_eq!(err.path(), "meshes[0].obj.file");
    // Not resolved against the current directory when a directory is given.
    assert!(AnyScene::from_json(&obj_scene("cube.obj", None)).is_err());
}

#[test]
fn fixel_render_finds_the_obj_next_to_the_scene() {
    let dir = std::env::temp_dir().join(format!("fixel-obj-cli-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("models")).unwrap();
    std::fs::copy(data("octahedron.obj"), dir.join("models/o.obj")).unwrap();
    std::fs::write(dir.join("s.json"), obj_scene("models/o.obj", None)).unwrap();
    let color = dir.join("c.png");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_fixel-render"))
        .arg(dir.join("s.json"))
        .arg("--color")
        .arg(&color)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(color.is_file());
    std::fs::write(dir.join("bad.json"), obj_scene("models/none.obj", None)).unwrap();
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_fixel-render"))
        .arg(dir.join("bad.json"))
        .arg("--color")
        .arg(dir.join("bad.png"))
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("meshes[0].obj.path: `") && stderr.contains("none.obj`: no such file"),
        "{stderr}"
    );
    assert!(!dir.join("bad.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_shipped_obj_scene_renders_both_models_in_both_modes() {
    use fixel::Z_FAR;
    use fixel_examples::render::{render_world, Mode};
    use fixel_examples::scene::AnyScene;

    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let text = std::fs::read(dir.join("obj.json")).unwrap();
    let Ok(AnyScene::World(world)) = AnyScene::from_json_bytes_in(&text, &dir) else {
        panic!("obj.json is a 3D scene");
    };
    // The icosahedron without normals: 12 merged positions, averaged
    // normals along the vertex directions (the 5 faces around a vertex are
    // congruent), up to the core's 3 LSB.
    let ico = &world.meshes[0].data;
    assert_eq!((ico.positions.len(), ico.indices.len()), (12, 20));
    for (p, n) in positions(ico).iter().zip(unit_normals(ico)) {
        let len = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        for k in 0..3 {
            // Positions are rounded to I16F16 (2^-17): the direction to
            // them is within about 2e-5 of the exact vertex's.
            assert!((n[k] - p[k] / len).abs() < 3e-5, "{p:?} {n:?}");
        }
    }
    // The cube with a normal a face: 24 vertices.
    assert_eq!(world.meshes[1].data.positions.len(), 24);
    for mode in [Mode::Exact, Mode::Fast] {
        let frame = render_world(&world, mode).unwrap();
        // Left half the icosahedron, right half the cube.
        let covered = |xs: std::ops::Range<usize>| {
            frame
                .pixels()
                .chunks(320)
                .flat_map(|row| &row[xs.clone()])
                .filter(|p| p.z < Z_FAR)
                .count()
        };
        assert!(covered(0..160) > 5000 && covered(160..320) > 5000);
    }
}
