//! The `fixel-render` binary, run as a user runs it: PNGs decoded and compared
//! with frames the core renders in-process, and every kind of bad input
//! refused with exit status 2, a message naming the key path, and no file.

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use common::{depth_samples, fixel_render, rgba_pixels, stderr, TempDir};
use fixel::fixed::types::I16F16;
use fixel::{Exact, Fast, Frame, Interpolation, Rasterizer, Rgba, ScreenVertex, Shading, Z_FAR};

/// The scene file that is the contract's example.
fn design_example_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/triangles.json")
}

/// the contract's example, rendered in-process by the core with 4 subpixel bits.
fn design_example_frame<M: Interpolation>() -> Frame<64, 48> {
    let v = |x: f64, y: f64, z, c| {
        ScreenVertex::new(
            I16F16::from_num(x),
            I16F16::from_num(y),
            z,
            Rgba::from_array(c),
        )
    };
    let mut frame = Frame::<64, 48>::new(Rgba::new(0, 0, 0, 255));
    Rasterizer::<M, 4>::new()
        .draw(
            &mut frame,
            &[
                v(10.5, 3.25, 1000, [255, 0, 0, 255]),
                v(60.0, 20.0, 30000, [0, 255, 0, 255]),
                v(12.75, 44.0, 65000, [0, 0, 255, 128]),
            ],
            Shading::Gouraud,
        )
        .expect("the example lies inside the guard band");
    frame
}

/// Renders the contract's example with the CLI and checks both PNGs against the
/// core's frame, sample for sample.
fn check_design_example<M: Interpolation>(mode_args: &[&str]) -> (Vec<[u8; 4]>, Vec<u16>) {
    let dir = TempDir::new("design");
    let scene = design_example_file();
    let mut args = vec![
        scene.to_str().expect("UTF-8 path"),
        "--color",
        "c.png",
        "--depth",
        "d.png",
    ];
    args.extend_from_slice(mode_args);
    let out = fixel_render(&dir, &args);
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status,
        stderr(&out)
    );
    assert!(out.stderr.is_empty(), "{}", stderr(&out));
    let color = rgba_pixels(&dir.path("c.png"), 64, 48);
    let depth = depth_samples(&dir.path("d.png"), 64, 48);
    let frame = design_example_frame::<M>();
    let want_color: Vec<[u8; 4]> = frame.pixels().map(|p| p.color.to_array()).collect();
    let want_depth: Vec<u16> = frame.pixels().map(|p| p.z).collect();
    assert_eq!(color, want_color);
    assert_eq!(depth, want_depth);
    // Nothing is drawn at the top-left corner: the background, at the far plane.
    assert_eq!(color[0], [0, 0, 0, 255]);
    assert_eq!(depth[0], Z_FAR);
    (color, depth)
}

#[test]
fn design_example_matches_the_core_in_exact_mode() {
    let (color, depth) = check_design_example::<Exact>(&[]);
    let covered =
        |y: usize| -> Vec<usize> { (0..64).filter(|&x| depth[y * 64 + x] < Z_FAR).collect() };
    // Worked out by hand from the contract: at row 3 (y = 3.5) the triangle
    // spans x in [10.514, 11.239], which holds no pixel center; at row 4,
    // [10.569, 14.194] holds 11.5, 12.5 and 13.5; at row 43, [12.722, 13.734]
    // holds 13.5 only; below the last vertex (y = 44) nothing.
    assert_eq!(covered(3), Vec::<usize>::new());
    assert_eq!(covered(4), vec![11, 12, 13]);
    assert_eq!(covered(43), vec![13]);
    assert!((44..48).all(|y| covered(y).is_empty()));
    // Every covered value is within 1/2 of the linear interpolant, in f64,
    // of the (exactly representable) vertex values: exact mode's bound.
    let (xs, ys) = ([10.5, 60.0, 12.75], [3.25, 20.0, 44.0]);
    let edge = |a: usize, b: usize, px: f64, py: f64| {
        (xs[b] - xs[a]) * (py - ys[a]) - (ys[b] - ys[a]) * (px - xs[a])
    };
    let area = edge(0, 1, xs[2], ys[2]);
    let attrs: [[f64; 3]; 5] = [
        [1000.0, 30000.0, 65000.0],
        [255.0, 0.0, 0.0],
        [0.0, 255.0, 0.0],
        [0.0, 0.0, 255.0],
        [255.0, 255.0, 128.0],
    ];
    for (k, (c, z)) in color
        .iter()
        .zip(&depth)
        .enumerate()
        .filter(|(_, (_, &z))| z < Z_FAR)
    {
        let (px, py) = ((k % 64) as f64 + 0.5, (k / 64) as f64 + 0.5);
        let w = [
            edge(1, 2, px, py) / area,
            edge(2, 0, px, py) / area,
            edge(0, 1, px, py) / area,
        ];
        let value = |a: [f64; 3]| a[0] * w[0] + a[1] * w[1] + a[2] * w[2];
        let got = [
            f64::from(*z),
            f64::from(c[0]),
            f64::from(c[1]),
            f64::from(c[2]),
            f64::from(c[3]),
        ];
        for (g, a) in got.iter().zip(attrs) {
            assert!(
                (g - value(a)).abs() <= 0.5 + 1e-9,
                "pixel {k}: {g} for {}",
                value(a)
            );
        }
    }
}

#[test]
fn design_example_matches_the_core_in_fast_mode() {
    let (fast_color, fast_depth) = check_design_example::<Fast>(&["--mode", "fast"]);
    let (exact_color, exact_depth) = check_design_example::<Exact>(&["--mode=exact"]);
    // One triangle: coverage is identical and every value within 1 of exact.
    for (f, e) in fast_depth.iter().zip(&exact_depth) {
        assert_eq!(*f == Z_FAR, *e == Z_FAR);
        assert!(f.abs_diff(*e) <= 1, "fast z {f}, exact {e}");
    }
    for (f, e) in fast_color.iter().zip(&exact_color) {
        assert!(
            f.iter().zip(e).all(|(a, b)| a.abs_diff(*b) <= 1),
            "fast {f:?}, exact {e:?}"
        );
    }
}

#[test]
fn pixels_at_vertices_edges_and_background_are_exact() {
    let dir = TempDir::new("exact");
    // A: a right triangle whose vertices lie on pixel centers: the sample at
    // the right angle lies on a top edge and a left edge, so it is covered
    // with exactly the vertex's depth and color; the samples at the other two
    // vertices lie on the hypotenuse, a right/bottom edge, and are not.
    // B: a flat triangle, first vertex's color everywhere, nearer than A.
    // C: at Z = 65535 everywhere, never passes the strict test on a cleared frame.
    let scene = dir.file(
        "s.json",
        r#"{ "width": 24, "height": 24, "background": [10, 20, 30, 40],
             "triangles": [
               { "shading": "gouraud", "vertices": [
                 { "x": 2.5, "y": 2.5, "z": 1234, "color": [200, 100, 50, 250] },
                 { "x": 20.5, "y": 2.5, "z": 3000, "color": [0, 0, 0, 0] },
                 { "x": 2.5, "y": 20.5, "z": 5000, "color": [0, 0, 0, 0] } ] },
               { "shading": "flat", "vertices": [
                 { "x": 14, "y": 14, "z": 100, "color": [1, 2, 3, 4] },
                 { "x": 23, "y": 14, "z": 100, "color": [9, 9, 9, 9] },
                 { "x": 14, "y": 23, "z": 100, "color": [9, 9, 9, 9] } ] },
               { "shading": "flat", "vertices": [
                 { "x": 16, "y": 0, "z": 65535, "color": [255, 0, 0, 255] },
                 { "x": 24, "y": 0, "z": 65535, "color": [255, 0, 0, 255] },
                 { "x": 24, "y": 8, "z": 65535, "color": [255, 0, 0, 255] } ] } ] }"#,
    );
    let out = fixel_render(
        &dir,
        &[
            scene.to_str().unwrap(),
            "--color",
            "c.png",
            "--depth",
            "d.png",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let color = rgba_pixels(&dir.path("c.png"), 24, 24);
    let depth = depth_samples(&dir.path("d.png"), 24, 24);
    let at = |x: usize, y: usize| (color[y * 24 + x], depth[y * 24 + x]);
    let background = ([10, 20, 30, 40], Z_FAR);
    assert_eq!(at(2, 2), ([200, 100, 50, 250], 1234));
    assert_eq!(at(20, 2), background);
    assert_eq!(at(2, 20), background);
    assert_eq!(at(16, 16), ([1, 2, 3, 4], 100));
    assert_eq!(at(22, 2), background);
    assert_eq!(at(0, 0), background);
    assert_eq!(at(14, 14), ([1, 2, 3, 4], 100));
    // The first row of A along its top edge: z steps by (3000 - 1234) / 18
    // per pixel, rounded half up; colors fall from vertex 0 towards 0.
    for x in 2..20 {
        let z = (1234.0 + (3000.0 - 1234.0) * (x - 2) as f64 / 18.0 + 0.5).floor() as u16;
        assert_eq!(at(x, 2).1, z, "pixel ({x}, 2)");
    }
}

/// Runs a failing case: exit `code`, `expected` in the message, and neither
/// output file created.
fn refuse(name: &str, scene: Option<&str>, args: &[&str], code: i32, expected: &str) {
    let dir = TempDir::new(name);
    let mut argv: Vec<String> = Vec::new();
    if let Some(text) = scene {
        argv.push(dir.file("scene.json", text).to_string_lossy().into_owned());
    }
    argv.extend(args.iter().map(|a| a.to_string()));
    let argv: Vec<&str> = argv.iter().map(String::as_str).collect();
    let out = fixel_render(&dir, &argv);
    let message = stderr(&out);
    assert_eq!(out.status.code(), Some(code), "{name}: {message}");
    assert!(
        message.contains(expected),
        "{name}: expected {expected:?} in {message:?}"
    );
    assert!(
        message.starts_with("fixel-render: error: "),
        "{name}: {message:?}"
    );
    for file in ["out.png", "out-depth.png", "out-gray.png"] {
        assert!(!dir.path(file).exists(), "{name}: {file} was written");
    }
}

const OUT: [&str; 4] = ["--color", "out.png", "--depth", "out-depth.png"];

/// A one-triangle scene with `vertices` as the JSON of its vertex list.
fn one_triangle(vertices: &str) -> String {
    format!(
        r#"{{ "width": 64, "height": 48, "triangles": [ {{ "shading": "gouraud", "vertices": [{vertices}] }} ] }}"#
    )
}

const V0: &str = r#"{ "x": 1, "y": 1, "z": 10, "color": [1, 2, 3, 4] }"#;
const V1: &str = r#"{ "x": 30, "y": 2, "z": 10, "color": [1, 2, 3, 4] }"#;
const V2: &str = r#"{ "x": 3, "y": 40, "z": 10, "color": [1, 2, 3, 4] }"#;

#[test]
fn a_misspelt_key_is_refused_by_name() {
    let scene =
        r#"{ "width": 64, "height": 48, "triangles": [ { "shadng": "flat", "vertices": [] } ] }"#;
    refuse(
        "typo",
        Some(scene),
        &OUT,
        2,
        "triangles[0].shadng: unknown field `shadng`, expected `shading` or `vertices` at line 1 column 54",
    );
}

#[test]
fn a_depth_beyond_16_bits_is_refused() {
    let big = r#"{ "x": 30, "y": 2, "z": 70000, "color": [1, 2, 3, 4] }"#;
    refuse(
        "z",
        Some(&one_triangle(&format!("{V0}, {big}, {V2}"))),
        &OUT,
        2,
        "triangles[0].vertices[1].z: invalid value: integer `70000`, expected u16",
    );
}

#[test]
fn a_color_channel_beyond_8_bits_is_refused() {
    let bad = r#"{ "x": 3, "y": 40, "z": 10, "color": [1, 2, 256, 4] }"#;
    refuse(
        "color",
        Some(&one_triangle(&format!("{V0}, {V1}, {bad}"))),
        &OUT,
        2,
        "triangles[0].vertices[2].color[2]: invalid value: integer `256`, expected u8",
    );
}

#[test]
fn a_triangle_needs_three_vertices() {
    refuse(
        "two",
        Some(&one_triangle(&format!("{V0}, {V1}"))),
        &OUT,
        2,
        "triangles[0].vertices: a triangle needs exactly 3 vertices, found 2",
    );
}

#[test]
fn a_syntax_error_gives_line_and_column() {
    // The offending `"` of "triangles" is the 15th character of line 3.
    let scene = "{\n  \"width\": 4,\n  \"height\": 4 \"triangles\": []\n}\n";
    refuse(
        "syntax",
        Some(scene),
        &OUT,
        2,
        "expected `,` or `}` at line 3 column 15",
    );
}

#[test]
fn a_missing_color_output_is_a_usage_error() {
    refuse(
        "no-color",
        Some(&one_triangle(&format!("{V0}, {V1}, {V2}"))),
        &OUT[2..],
        2,
        "missing --color",
    );
}

#[test]
fn an_unknown_mode_is_a_usage_error() {
    let mut args = OUT.to_vec();
    args.extend(["--mode", "slow"]);
    refuse(
        "mode",
        Some(&one_triangle(&format!("{V0}, {V1}, {V2}"))),
        &args,
        2,
        "--mode: unknown mode `slow`, expected `exact` or `fast`",
    );
}

/// the contract's 3D example with `replace` applied to its text.
fn design_3d(replace: &[(&str, &str)]) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/design.json");
    let mut text = fs::read_to_string(path).expect("read design.json");
    for (from, to) in replace {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    text
}

#[test]
fn bad_3d_scenes_are_refused_naming_the_key_and_writing_nothing() {
    for (name, replace, expected) in [
        (
            "3d-material",
            (
                "\"material\": \"red\", \"shading\": \"gouraud\"",
                "\"material\": \"blue\"",
            ),
            "meshes[1].material: no material named \"blue\" (defined: `red`)",
        ),
        (
            "3d-attenuation",
            ("[1, 0.1, 0.01]", "[1, 0.1]"),
            "lights[1].point.attenuation: invalid length 2, expected an array of length 3 \
             at line 8 column 83",
        ),
        (
            "3d-fov",
            ("\"fov_y_deg\": 45", "\"fov_y_deg\": 180"),
            "camera.perspective.fov_y_deg: 180 is outside 0 < fov_y_deg < 180 (degrees)",
        ),
        (
            "3d-viewer",
            ("\"viewer\": \"local\"", "\"viewer\": \"near\""),
            "viewer: unknown variant `near`, expected `local` or `infinite` at line 10 column 18",
        ),
        (
            "3d-ambient",
            ("[1.0, 1.0, 1.0]", "[1.0, 1.0, 300]"),
            "ambient[2]: 300 is outside the range of intensities: 0 <= value < 256",
        ),
        (
            "3d-stacks",
            ("\"stacks\": 16", "\"stacks\": 1"),
            "meshes[0].sphere.stacks: must be at least 2, found 1",
        ),
        (
            "3d-alpha",
            ("\"alpha\": 1.0", "\"alpha\": 2"),
            "materials.red.alpha: 2 is outside 0 <= alpha <= 1",
        ),
        (
            "3d-cull",
            ("\"cull\": \"back\"", "\"cul\": \"back\""),
            "meshes[0].cul: unknown field `cul`",
        ),
        (
            "3d-mixed",
            ("\"width\": 320,", "\"width\": 320, \"triangles\": [],"),
            "triangles: screen-space `triangles` cannot be mixed with the 3D keys",
        ),
    ] {
        refuse(name, Some(&design_3d(&[replace])), &OUT, 2, expected);
    }
    // Valid on its own, but the view transform takes the sphere beyond the
    // core's I32F32 range (the eye is near 2^31): the pipeline refuses it,
    // naming the mesh, and nothing is written either.
    let far = r#"{ "width": 32, "height": 24,
      "camera": { "eye": [0, 0, 2147480000], "target": [0, 0, 0],
                  "perspective": { "fov_y_deg": 45, "near": 1, "far": 10 } },
      "materials": { "m": { "ka": 0.5, "kd": 0.5, "ks": 0, "n": 1 } },
      "meshes": [ { "sphere": { "center": [0, 0, -31000], "radius": 1000, "stacks": 4, "slices": 6 },
                    "material": "m" } ] }"#;
    refuse(
        "3d-overflow",
        Some(far),
        &OUT,
        2,
        "meshes[0]: triangle 0 leaves the I32F32 range",
    );
}

#[test]
fn a_vertex_outside_the_guard_band_is_refused_before_anything_is_written() {
    // The first triangle is fine and would have been drawn; the second has a
    // vertex that snaps to 1024 pixels right of the center (x = 32).
    let far = r#"{ "x": 1055.96875, "y": 2, "z": 10, "color": [1, 2, 3, 4] }"#;
    let scene = format!(
        r#"{{ "width": 64, "height": 48, "triangles": [
            {{ "shading": "flat", "vertices": [{V0}, {V1}, {V2}] }},
            {{ "shading": "flat", "vertices": [{V0}, {V1}, {far}] }} ] }}"#
    );
    refuse(
        "guard",
        Some(&scene),
        &OUT,
        2,
        "triangles[1].vertices[2].x: 1055.96875 is outside the guard band",
    );
}

#[test]
fn target_sides_must_fit_the_rasterizer() {
    let scene = |w: u32, h: u32| format!(r#"{{ "width": {w}, "height": {h}, "triangles": [] }}"#);
    refuse(
        "width0",
        Some(&scene(0, 4)),
        &OUT,
        2,
        "width: must be at least 1 pixel, found 0",
    );
    refuse(
        "height0",
        Some(&scene(4, 0)),
        &OUT,
        2,
        "height: must be at least 1 pixel, found 0",
    );
    refuse(
        "wide",
        Some(&scene(2049, 4)),
        &OUT,
        2,
        "width: 2049 pixels is larger than the rasterizer admits",
    );
    refuse(
        "tall",
        Some(&scene(4, 70000)),
        &OUT,
        2,
        "height: invalid value: integer `70000`, expected u16",
    );
}

#[test]
fn an_unreadable_scene_is_an_io_failure() {
    refuse(
        "missing",
        None,
        &["nonexistent.json", "--color", "out.png"],
        1,
        "cannot read `nonexistent.json`",
    );
}

#[test]
fn an_unwritable_output_is_an_io_failure() {
    let scene = design_example_file();
    let scene = scene.to_str().unwrap();
    refuse(
        "unwritable",
        None,
        &[scene, "--color", "no/such/dir/out.png"],
        1,
        "cannot write `no/such/dir/out.png`",
    );
    // The depth file fails after the color file was written: the color file
    // of the failed run is removed again.
    refuse(
        "unwritable-depth",
        None,
        &[scene, "--color", "out.png", "--depth", "no/such/dir/d.png"],
        1,
        "cannot write `no/such/dir/d.png`",
    );
}

#[test]
fn help_prints_the_usage() {
    let dir = TempDir::new("help");
    let out = fixel_render(&dir, &["--help"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains(
        "Usage: fixel-render SCENE.json [--color OUT.png] [--depth OUT_DEPTH.png]\n\
         \x20                   [--gray4 OUT_GRAY.png] [--hash] [--mode exact|fast]"
    ));
    for option in ["--color", "--depth", "--gray4", "--hash", "--mode"] {
        assert!(text.contains(&format!("\n  {option} ")), "{option}");
    }
    let out = fixel_render(&dir, &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("missing the scene file"));
}
