//! 3D scene files: every key family is parsed into what the contract (ARCHITECTURE.md) says it
//! means, and every bad value is refused naming its key path.

use std::fs;
use std::path::Path;

use fixel::Cull;
use fixel_examples::scene::{
    AnyScene, CameraSpec, LightSpec, MethodSpec, ProjectionSpec, Scene, ViewerSpec, World,
    MAX_LIGHTS,
};
use serde_json::{json, Value};

/// A small valid 3D scene; tests change one value at a time.
fn base() -> Value {
    json!({
        "width": 64, "height": 48,
        "camera": { "eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0],
                    "perspective": { "fov_y_deg": 45, "near": 1, "far": 10 } },
        "ambient": [1, 1, 1],
        "lights": [
            { "directional": { "direction": [-1, -1, -1], "color": [1, 1, 1] } },
            { "point": { "position": [2, 2, 2], "color": [1, 1, 1], "attenuation": [1, 0.1, 0.01] } }
        ],
        "viewer": "local",
        "materials": {
            "red": { "ka": 0.2, "kd": 0.7, "ks": 0.5, "n": 32,
                     "ambient_color": [1, 0, 0], "diffuse_color": [1, 0, 0],
                     "specular_color": [1, 1, 1], "alpha": 1.0 }
        },
        "meshes": [
            { "sphere": { "center": [0, 0, 0], "radius": 1, "stacks": 4, "slices": 6 },
              "material": "red" },
            { "triangles": { "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                             "indices": [[0, 1, 2]] },
              "material": "red" }
        ]
    })
}

/// `base()` with the value at the JSON pointer `at` replaced (or inserted
/// into its parent object, or removed when `value` is `None`).
fn with(at: &str, value: Option<Value>) -> String {
    let mut scene = base();
    let (parent, key) = at.rsplit_once('/').unwrap();
    let parent = scene.pointer_mut(parent).unwrap_or_else(|| panic!("{at}"));
    match (parent, value) {
        (Value::Object(map), Some(v)) => {
            map.insert(key.to_string(), v);
        }
        (Value::Object(map), None) => {
            map.remove(key).unwrap_or_else(|| panic!("{at}"));
        }
        (Value::Array(list), Some(v)) => list[key.parse::<usize>().unwrap()] = v,
        (Value::Array(list), None) => {
            list.remove(key.parse::<usize>().unwrap());
        }
        _ => panic!("{at}"),
    }
    scene.to_string()
}

/// The scene must be refused at `path` with `message` in the text.
#[track_caller]
fn refused(text: &str, path: &str, message: &str) {
    match World::from_json(text) {
        Ok(_) => panic!("accepted; expected {path}: {message}"),
        Err(e) => {
            assert_eq!(e.path(), path, "{e}");
            assert!(e.message().contains(message), "{e}");
        }
    }
}

fn ok(text: &str) -> World {
    World::from_json(text).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_base_scene_reads_as_written_with_the_documented_defaults() {
    let world = ok(&base().to_string());
    assert_eq!((world.width, world.height), (64, 48));
    assert_eq!(world.background.to_array(), [0, 0, 0, 255]);
    assert_eq!(
        world.camera,
        CameraSpec {
            eye: [0.0, 0.0, 4.0],
            target: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            projection: ProjectionSpec::Perspective {
                fov_y_deg: 45.0,
                near: 1.0,
                far: 10.0
            }
        }
    );
    assert_eq!(world.ambient, [1.0; 3]);
    assert_eq!(world.viewer, ViewerSpec::Local);
    assert_eq!(
        world.lights[1],
        LightSpec::Point {
            position: [2.0; 3],
            color: [1.0; 3],
            attenuation: [1.0, 0.1, 0.01]
        }
    );
    let [sphere, tri] = &world.meshes[..] else {
        panic!("two meshes")
    };
    // Defaults: Gouraud; back faces culled on the closed sphere, nothing
    // culled on the triangle mesh (it may be seen from both sides).
    assert_eq!(
        (sphere.method, sphere.cull),
        (MethodSpec::Gouraud, Cull::Back)
    );
    assert_eq!((tri.method, tri.cull), (MethodSpec::Gouraud, Cull::None));
    assert_eq!(sphere.material_name, "red");
    assert_eq!(sphere.material.alpha_byte(), 255);
    // 4 stacks x 6 slices: 2 + 3 * 6 vertices, 2 * 3 * 6 triangles.
    assert_eq!(sphere.data.positions.len(), 20);
    assert_eq!(sphere.data.indices.len(), 36);
    // The triangle's averaged normal is +z (counter-clockwise in z = 0).
    let one = fixel::fixed::types::I2F30::ONE;
    let zero = fixel::fixed::types::I2F30::ZERO;
    assert!(tri.data.normals.iter().all(|n| *n == [zero, zero, one]));

    // Omitted optional keys: no ambient, no lights, local viewer, up +y,
    // material colors white and alpha 1.
    let minimal = r#"{ "width": 8, "height": 8,
        "camera": { "eye": [0, 0, 4], "target": [0, 0, 0],
                    "orthographic": { "height": 3, "near": 0, "far": 10 } },
        "materials": { "m": { "ka": 0.1, "kd": 0.2, "ks": 0.3, "n": 4 } },
        "meshes": [] }"#;
    let world = ok(minimal);
    assert_eq!(world.ambient, [0.0; 3]);
    assert!(world.lights.is_empty());
    assert_eq!(world.viewer, ViewerSpec::Local);
    assert_eq!(world.camera.up, [0.0, 1.0, 0.0]);
    assert_eq!(
        world.camera.projection,
        ProjectionSpec::Orthographic {
            height: 3.0,
            near: 0.0,
            far: 10.0
        }
    );
    let infinite = with("/viewer", Some(json!("infinite")));
    assert_eq!(ok(&infinite).viewer, ViewerSpec::Infinite);
}

#[test]
fn scene_kinds_are_told_apart_by_the_3d_keys() {
    let screen = r#"{ "width": 4, "height": 4, "triangles": [] }"#;
    assert!(matches!(
        AnyScene::from_json(screen),
        Ok(AnyScene::Screen(_))
    ));
    assert!(matches!(
        AnyScene::from_json(&base().to_string()),
        Ok(AnyScene::World(_))
    ));
    assert!(Scene::from_json(&base().to_string())
        .unwrap_err()
        .message()
        .contains("a 3D scene"));
    assert!(World::from_json(screen)
        .unwrap_err()
        .message()
        .contains("a screen-space scene"));
    refused(
        &with("/triangles", Some(json!([]))),
        "triangles",
        "screen-space `triangles` cannot be mixed with the 3D keys (found `camera`, `ambient`, \
         `lights`, `viewer`, `materials`, `meshes`)",
    );
    // Any one 3D key makes a 3D scene, which then needs a camera and meshes.
    let lights_only = r#"{ "width": 4, "height": 4, "lights": [] }"#;
    refused(lights_only, "", "missing field `camera`");
    refused(&with("/meshes", None), "", "missing field `meshes`");
}

#[test]
fn camera_errors_name_their_key() {
    refused(
        &with("/camera/eye", Some(json!([0, 4]))),
        "camera.eye",
        "invalid length 2, expected an array of length 3",
    );
    refused(
        &with("/camera/eye/2", Some(json!(3e9))),
        "camera.eye[2]",
        "outside the range of world coordinates (I32F32)",
    );
    refused(
        &with("/camera/target", Some(json!([0, 0, 4]))),
        "camera.target",
        "the eye and the target coincide",
    );
    refused(
        &with("/camera/up", Some(json!([0, 0, 2]))),
        "camera.up",
        "up is zero or parallel to the viewing direction",
    );
    refused(
        &with("/camera/perspective", None),
        "camera",
        "missing field `perspective` or `orthographic`",
    );
    refused(
        &with(
            "/camera/orthographic",
            Some(json!({ "height": 2, "near": 1, "far": 10 })),
        ),
        "camera.orthographic",
        "give `perspective` or `orthographic`, not both",
    );
    for fov in [0.0, 180.0, -10.0, 200.0] {
        refused(
            &with("/camera/perspective/fov_y_deg", Some(json!(fov))),
            "camera.perspective.fov_y_deg",
            "is outside 0 < fov_y_deg < 180 (degrees)",
        );
    }
    refused(
        &with("/camera/perspective/fov_y_deg", Some(json!(1e-9))),
        "camera.perspective.fov_y_deg",
        "is too narrow",
    );
    refused(
        &with("/camera/perspective/near", Some(json!(0))),
        "camera.perspective.near",
        "the near distance must be positive, found 0",
    );
    refused(
        &with("/camera/perspective/far", Some(json!(1))),
        "camera.perspective.far",
        "1 must be beyond near = 1",
    );
    refused(
        &with("/camera/perspective/fov", Some(json!(45))),
        "camera.perspective.fov",
        "unknown field `fov`, expected one of `fov_y_deg`, `near`, `far`",
    );
    let ortho = |h: f64, near: f64, far: f64| {
        let mut scene = base();
        let camera = scene
            .pointer_mut("/camera")
            .unwrap()
            .as_object_mut()
            .unwrap();
        camera.remove("perspective");
        camera.insert(
            "orthographic".into(),
            json!({ "height": h, "near": near, "far": far }),
        );
        scene.to_string()
    };
    assert!(World::from_json(&ortho(2.0, -1.0, 10.0)).is_ok());
    refused(
        &ortho(0.0, 1.0, 10.0),
        "camera.orthographic.height",
        "the height must be positive, found 0",
    );
    refused(
        &ortho(2.0, 5.0, 4.0),
        "camera.orthographic.far",
        "4 must be beyond near = 5",
    );
    refused(
        &with("/camera/lens", Some(json!(1))),
        "camera.lens",
        "unknown field `lens`",
    );
}

#[test]
fn ambient_and_light_errors_name_their_key() {
    refused(
        &with("/ambient", Some(json!([1, -0.5, 1]))),
        "ambient[1]",
        "-0.5 is outside the range of intensities: 0 <= value < 256",
    );
    refused(
        &with("/ambient", Some(json!([1, 1]))),
        "ambient",
        "invalid length 2, expected an array of length 3",
    );
    refused(
        &with("/lights/0/directional/direction", Some(json!([0, 0, 0]))),
        "lights[0].directional.direction",
        "must not be zero",
    );
    refused(
        &with("/lights/0/directional/color", Some(json!([1, 256, 1]))),
        "lights[0].directional.color[1]",
        "256 is outside the range of intensities: 0 <= value < 256",
    );
    refused(
        &with("/lights/0/directional/colour", Some(json!([1, 1, 1]))),
        "lights[0].directional.colour",
        "unknown field `colour`, expected `direction` or `color`",
    );
    refused(
        &with("/lights/1/point/attenuation", Some(json!([1, -0.1, 0]))),
        "lights[1].point.attenuation[1]",
        "-0.1 is outside the range of attenuation coefficients: 0 <= value < 32768",
    );
    refused(
        &with("/lights/1/point/attenuation", None),
        "lights[1].point",
        "missing field `attenuation`",
    );
    refused(
        &with("/lights/1/point/position/0", Some(json!(-3e9))),
        "lights[1].point.position[0]",
        "outside the range of world coordinates",
    );
    refused(
        &with("/lights/0", Some(json!({ "spot": {} }))),
        "lights[0]",
        "unknown variant `spot`, expected `directional` or `point`",
    );
    let many = vec![json!({ "directional": { "direction": [0, 0, -1], "color": [1, 1, 1] } }); 9];
    refused(
        &with("/lights", Some(json!(many))),
        "lights",
        &format!("9 lights, at most {MAX_LIGHTS} allowed"),
    );
    refused(
        &with("/viewer", Some(json!("far"))),
        "viewer",
        "unknown variant `far`, expected `local` or `infinite`",
    );
}

#[test]
fn material_errors_name_their_key() {
    refused(
        &with("/materials/red/kd", Some(json!(1.5))),
        "materials.red.kd",
        "1.5 is outside the range of coefficients: 0 <= value <= 1",
    );
    refused(
        &with("/materials/red/diffuse_color", Some(json!([1, -1, 0]))),
        "materials.red.diffuse_color[1]",
        "-1 is outside the range of material colors: 0 <= value <= 1",
    );
    refused(
        &with("/materials/red/alpha", Some(json!(1.2))),
        "materials.red.alpha",
        "1.2 is outside 0 <= alpha <= 1",
    );
    refused(
        &with("/materials/red/n", Some(json!(2000))),
        "materials.red.n",
        "2000 is larger than the largest specular exponent, 1024",
    );
    refused(
        &with("/materials/red/n", Some(json!(-1))),
        "materials.red.n",
        "invalid value: integer `-1`, expected u32",
    );
    refused(
        &with("/materials/red/shine", Some(json!(3))),
        "materials.red.shine",
        "unknown field `shine`",
    );
    refused(
        &with("/materials/red/ks", None),
        "materials.red",
        "missing field `ks`",
    );
    // A JSON object may repeat a key; a material name may not.
    let twice = base().to_string().replacen(
        r#""materials":{"#,
        r#""materials":{"red":{"ka":0,"kd":0,"ks":0,"n":1},"#,
        1,
    );
    refused(&twice, "materials", "the material `red` is defined twice");
}

#[test]
fn mesh_errors_name_their_key() {
    refused(
        &with("/meshes/1/material", Some(json!("blue"))),
        "meshes[1].material",
        r#"no material named "blue" (defined: `red`)"#,
    );
    refused(
        &with("/meshes/0/material", None),
        "meshes[0]",
        "missing field `material`",
    );
    refused(
        &with("/meshes/0/sphere/stacks", Some(json!(1))),
        "meshes[0].sphere.stacks",
        "must be at least 2, found 1",
    );
    refused(
        &with("/meshes/0/sphere/slices", Some(json!(2))),
        "meshes[0].sphere.slices",
        "must be at least 3, found 2",
    );
    refused(
        &with("/meshes/0/sphere/radius", Some(json!(0))),
        "meshes[0].sphere.radius",
        "the radius must be positive and at most 16384 (2^14), found 0",
    );
    // The core's generators take lengths up to 2^14.
    refused(
        &with("/meshes/0/sphere/radius", Some(json!(20000))),
        "meshes[0].sphere.radius",
        "the radius must be positive and at most 16384 (2^14), found 20000",
    );
    refused(
        &with(
            "/meshes/0/sphere",
            Some(json!({ "center": [0, 20000, 0], "radius": 16000, "stacks": 4, "slices": 6 })),
        ),
        "meshes[0].sphere.radius",
        "16000 reaches y = 4000 .. 36000, outside the range of positions (I16F16)",
    );
    refused(
        &with("/meshes/0/sphere/center/1", Some(json!(32768))),
        "meshes[0].sphere.center[1]",
        "32768 is outside the range of positions (I16F16): -32768 <= y < 32768",
    );
    refused(
        &with("/meshes/0/sphere/slices", Some(json!(30000))),
        "meshes[0].sphere",
        "4 stacks x 30000 slices make 2 + (stacks - 1) slices = 90002 vertices, at most 65536",
    );
    refused(
        &with(
            "/meshes/0/triangles",
            Some(json!({ "positions": [], "indices": [] })),
        ),
        "meshes[0].triangles",
        "give `sphere` or `triangles`, not both",
    );
    refused(
        &with("/meshes/0/sphere", None),
        "meshes[0]",
        "missing field: one of `sphere`, `triangles`, `obj`",
    );
    refused(
        &with("/meshes/0/shading", Some(json!("toon"))),
        "meshes[0].shading",
        "unknown variant `toon`, expected one of `flat`, `gouraud`, `phong`",
    );
    refused(
        &with("/meshes/0/cull", Some(json!("both"))),
        "meshes[0].cull",
        "unknown variant `both`, expected one of `back`, `front`, `none`",
    );
    refused(
        &with("/meshes/0/normals", Some(json!("smooth"))),
        "meshes[0].normals",
        "unknown variant `smooth`, expected `analytic` or `averaged`",
    );
    refused(
        &with("/meshes/1/triangles/indices/0/2", Some(json!(3))),
        "meshes[1].triangles.indices[0][2]",
        "vertex 3 does not exist (3 positions)",
    );
    refused(
        &with("/meshes/1/triangles/positions/2/0", Some(json!(-32769))),
        "meshes[1].triangles.positions[2][0]",
        "-32769 is outside the range of positions (I16F16): -32768 <= x < 32768",
    );
    refused(
        &with("/meshes/1/triangles/normals", Some(json!([[0, 0, 1]]))),
        "meshes[1].triangles.normals",
        "1 normals for 3 positions",
    );
    refused(
        &with(
            "/meshes/1/triangles/normals",
            Some(json!([[0, 0, 1], [0, 0, 0], [0, 0, 1]])),
        ),
        "meshes[1].triangles.normals[1]",
        "a normal must not be zero",
    );
    refused(
        &with("/meshes/1/normals", Some(json!("analytic"))),
        "meshes[1].normals",
        "\"analytic\" needs `triangles.normals`",
    );
    let given = with(
        "/meshes/1/triangles/normals",
        Some(json!([[0, 0, 1], [0, 0, 1], [0, 0, 1]])),
    );
    let mut both: Value = serde_json::from_str(&given).unwrap();
    both["meshes"][1]["normals"] = json!("averaged");
    refused(
        &both.to_string(),
        "meshes[1].normals",
        "\"averaged\" asks to compute the normals, but `triangles.normals` gives them",
    );
    // A vertex whose only triangle has no area has no averaged normal.
    refused(
        &with(
            "/meshes/1/triangles/positions",
            Some(json!([[0, 0, 0], [1, 0, 0], [2, 0, 0]])),
        ),
        "meshes[1].triangles.positions[0]",
        "the averaged normal is zero",
    );
    refused(
        &with("/meshes/1/triangles/index", Some(json!([]))),
        "meshes[1].triangles.index",
        "unknown field `index`",
    );
}

#[test]
fn syntax_errors_in_3d_keys_give_line_and_column() {
    let text = "{ \"width\": 8, \"height\": 8,\n  \"camera\": { \"eye\": [0, 0 4] } }";
    let e = World::from_json(text).unwrap_err();
    assert_eq!(e.path(), "camera.eye");
    assert_eq!(
        e.message(),
        "expected `,` or `]` at line 2 column 28",
        "{e}"
    );
    let text = "{ \"width\": 8, \"height\": 8,\n  \"meshes\": [ { \"material\": \"m\",\n    \"shadin\": \"flat\" } ] }";
    let e = World::from_json(text).unwrap_err();
    assert_eq!(e.path(), "meshes[0].shadin");
    assert!(e.message().ends_with("at line 3 column 12"), "{e}");
}

#[test]
fn the_shipped_3d_scenes_are_what_they_claim() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let read = |name: &str| fs::read_to_string(dir.join(name)).unwrap();
    // design.json is the contract's example, key for key.
    let design: Value = serde_json::from_str(&read("design.json")).unwrap();
    let expected = json!({
        "width": 320, "height": 240,
        "camera": { "eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0],
                    "perspective": { "fov_y_deg": 45, "near": 1, "far": 10 } },
        "ambient": [1.0, 1.0, 1.0],
        "lights": [
            { "directional": { "direction": [-1, -1, -1], "color": [1, 1, 1] } },
            { "point": { "position": [2, 2, 2], "color": [1, 1, 1], "attenuation": [1, 0.1, 0.01] } }
        ],
        "viewer": "local",
        "materials": {
            "red": { "ka": 0.2, "kd": 0.7, "ks": 0.5, "n": 32,
                     "ambient_color": [1, 0, 0], "diffuse_color": [1, 0, 0],
                     "specular_color": [1, 1, 1], "alpha": 1.0 }
        },
        "meshes": [
            { "sphere": { "center": [0, 0, 0], "radius": 1, "stacks": 16, "slices": 32 },
              "normals": "analytic", "material": "red", "shading": "phong", "cull": "back" },
            { "triangles": { "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                             "normals": [[0, 0, 1], [0, 0, 1], [0, 0, 1]],
                             "indices": [[0, 1, 2]] },
              "material": "red", "shading": "gouraud" }
        ]
    });
    assert_eq!(design, expected);
    ok(&read("design.json"));
    for (name, method) in [
        ("reference-flat.json", MethodSpec::Flat),
        ("reference-gouraud.json", MethodSpec::Gouraud),
        ("reference-phong.json", MethodSpec::Phong),
    ] {
        let world = ok(&read(name));
        assert_eq!((world.width, world.height), (320, 240), "{name}");
        assert_eq!(world.lights.len(), 1, "{name}");
        assert!(matches!(world.lights[0], LightSpec::Directional { .. }));
        let [mesh] = &world.meshes[..] else {
            panic!("{name}: one mesh")
        };
        assert_eq!(mesh.data.indices.len(), 960, "{name}");
        assert_eq!((mesh.method, mesh.cull), (method, Cull::Back), "{name}");
        let m = mesh.material;
        assert!(
            m.ka > 0.0 && m.kd > 0.0 && m.ks > 0.0 && m.n == 32,
            "{name}"
        );
    }
}
