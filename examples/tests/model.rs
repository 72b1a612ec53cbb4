//! The model transform keys of a mesh: `translate`, `scale`, `rotate_deg`.

use fixel::fixed::types::I32F32;
use fixel::Target;
use fixel_examples::render::{render_world, Mode};
use fixel_examples::scene::{ModelSpec, World};

fn scene(sphere: &str, model: &str) -> String {
    format!(
        r#"{{ "width": 96, "height": 72,
        "camera": {{ "eye": [0, 0, 6], "target": [0, 0, 0],
                    "perspective": {{ "fov_y_deg": 45, "near": 1, "far": 20 }} }},
        "ambient": [1, 1, 1],
        "lights": [ {{ "directional": {{ "direction": [-1, -1, -1], "color": [1, 1, 1] }} }} ],
        "materials": {{ "m": {{ "ka": 0.2, "kd": 0.7, "ks": 0.5, "n": 16 }} }},
        "meshes": [ {{ "sphere": {sphere}, {model} "material": "m", "shading": "phong" }} ] }}"#
    )
}

fn world(text: &str) -> World {
    World::from_json(text).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_rows_are_scale_then_rotation_then_translation() {
    let spec = ModelSpec {
        translate: [1.0, 2.0, 3.0],
        scale: 2.0,
        rotate_deg: Some(([0.0, 0.0, 5.0], 90.0)),
    };
    // x -> 2 y, y -> -2 x: the rotation by a quarter turn about +z.
    let rows = spec.rows();
    let want = [
        [0.0, -2.0, 0.0, 1.0],
        [2.0, 0.0, 0.0, 2.0],
        [0.0, 0.0, 2.0, 3.0],
    ];
    for (r, w) in rows.iter().zip(&want) {
        for (a, b) in r.iter().zip(w) {
            assert!((a - b).abs() < 1e-15, "{rows:?}");
        }
    }
    // Rounded to I32F32: cos 90 degrees in f64 is 6e-17, which rounds to 0.
    let core = spec.core().unwrap().rows();
    for (r, w) in core.iter().zip(&want) {
        assert_eq!(r, &w.map(I32F32::from_num));
    }
    assert_eq!(
        ModelSpec::IDENTITY.core().unwrap(),
        fixel::geom::Affine::IDENTITY
    );
}

#[test]
fn a_translated_sphere_is_the_sphere_moved() {
    let sphere = r#"{ "center": [0, 0, 0], "radius": 1, "stacks": 12, "slices": 24 }"#;
    let moved = r#"{ "center": [0.75, -0.5, 0.25], "radius": 1, "stacks": 12, "slices": 24 }"#;
    let a = world(&scene(sphere, r#""translate": [0.75, -0.5, 0.25],"#));
    let b = world(&scene(moved, ""));
    assert_eq!(a.meshes[0].model.translate, [0.75, -0.5, 0.25]);
    let (fa, fb) = (
        render_world(&a, Mode::Exact).unwrap(),
        render_world(&b, Mode::Exact).unwrap(),
    );
    // The same world positions, reached through the transform or not: the
    // positions of the translation are exact in I32F32 and I16F16, so the
    // frames agree.
    assert!(fa == fb, "a translation by exact offsets changes nothing");
    // Scaled by 2 about the origin: a sphere of radius 2.
    let scaled = world(&scene(sphere, r#""scale": 2,"#));
    let big = world(&scene(
        r#"{ "center": [0, 0, 0], "radius": 2, "stacks": 12, "slices": 24 }"#,
        "",
    ));
    let (fs, fg) = (
        render_world(&scaled, Mode::Exact).unwrap(),
        render_world(&big, Mode::Exact).unwrap(),
    );
    let covered = |f: &fixel_examples::render::Rendered| {
        f.pixels().iter().filter(|p| p.z < fixel::Z_FAR).count()
    };
    assert_eq!(covered(&fs), covered(&fg));
    // A rotation of a sphere about its center changes no coverage.
    let turned = world(&scene(sphere, r#""rotate_deg": [1, 2, 3, 40],"#));
    let ft = render_world(&turned, Mode::Exact).unwrap();
    let fo = render_world(&world(&scene(sphere, "")), Mode::Exact).unwrap();
    let (ct, co) = (covered(&ft), covered(&fo));
    // Its silhouette polygon turns: a few pixels at the rim differ.
    assert!(ct.abs_diff(co) * 100 < co, "{ct} vs {co}");
    assert_eq!((ft.width(), ft.height()), (96, 72));
}

#[test]
fn bad_transforms_name_their_key() {
    let sphere = r#"{ "center": [0, 0, 0], "radius": 1, "stacks": 4, "slices": 6 }"#;
    for (model, path, message) in [
        (
            r#""scale": 0,"#,
            "meshes[0].scale",
            "the scale must be positive, found 0",
        ),
        (
            r#""scale": -2,"#,
            "meshes[0].scale",
            "the scale must be positive, found -2",
        ),
        (
            r#""translate": [0, 3e9, 0],"#,
            "meshes[0].translate[1]",
            "3000000000 is outside the range of world coordinates (I32F32)",
        ),
        (
            r#""rotate_deg": [0, 0, 0, 30],"#,
            "meshes[0].rotate_deg",
            "the axis [x, y, z] of [x, y, z, degrees] must not be zero",
        ),
        (
            r#""rotate_deg": [0, 0, 1],"#,
            "meshes[0].rotate_deg",
            "invalid length 3, expected an array of length 4",
        ),
        (
            r#""scale": 3e9,"#,
            "meshes[0].scale",
            "3000000000 is outside I32F32",
        ),
    ] {
        let err = World::from_json(&scene(sphere, model)).unwrap_err();
        assert_eq!(err.path(), path, "{err}");
        assert!(err.message().contains(message), "{err}");
    }
}

#[test]
fn a_transform_that_takes_positions_out_of_range_is_refused_when_drawn() {
    let sphere = r#"{ "center": [0, 0, 0], "radius": 1000, "stacks": 4, "slices": 6 }"#;
    let w = world(&scene(sphere, r#""scale": 2e9,"#));
    let err = render_world(&w, Mode::Exact).unwrap_err();
    assert_eq!(err.path(), "meshes[0]", "{err}");
}
