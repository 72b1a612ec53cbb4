//! The scene checks against the core: what the parser accepts is exactly
//! what the rasterizer draws, and the shipped scenes are what they claim.

use std::fs;
use std::path::Path;

use fixel::fixed::types::I16F16;
use fixel::{
    Exact, FrameBuf, RasterError, Rasterizer, Rgba, RgbaZ, ScreenVertex, Shading, Target, Z_FAR,
};
use fixel_examples::render::{render, Mode, GUARD_BAND, MAX_SIDE};
use fixel_examples::scene::{AnyScene, Scene, Triangle};
use fixel_examples::showcase::showcase;

fn scenes_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

fn load(name: &str) -> Scene {
    let text = fs::read_to_string(scenes_dir().join(name)).expect("read a shipped scene");
    Scene::from_json(&text).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// A sliver from `(x, y)` to two points beside the target's center.
fn sliver(x: f64, y: f64, w: u16, h: u16) -> [(f64, f64); 3] {
    let (cx, cy) = (f64::from(w / 2), f64::from(h / 2));
    [(x, y), (cx, cy + 1.0), (cx + 1.0, cy)]
}

/// Does the core draw this triangle into a `w x h` target?
fn core_accepts(points: [(f64, f64); 3], w: u16, h: u16) -> bool {
    let mut pixels = vec![RgbaZ::default(); usize::from(w) * usize::from(h)];
    let mut frame = FrameBuf::new(&mut pixels, w, h).unwrap();
    let v = points
        .map(|(x, y)| ScreenVertex::new(I16F16::from_num(x), I16F16::from_num(y), 5, Rgba::BLACK));
    match Rasterizer::<Exact, 4>::new().draw(&mut frame, &v, Shading::Flat) {
        Ok(()) => true,
        Err(RasterError::OutsideGuardBand) => false,
        Err(e) => panic!("unexpected {e:?}"),
    }
}

/// Does the parser accept this triangle in a `w x h` scene? A refusal must
/// name the first vertex's coordinate.
fn parser_accepts(points: [(f64, f64); 3], w: u16, h: u16) -> bool {
    let vertices: Vec<String> = points
        .iter()
        .map(|(x, y)| format!(r#"{{ "x": {x}, "y": {y}, "z": 5, "color": [0, 0, 0, 255] }}"#))
        .collect();
    let json = format!(
        r#"{{ "width": {w}, "height": {h}, "triangles": [ {{ "shading": "flat", "vertices": [{}] }} ] }}"#,
        vertices.join(", ")
    );
    match Scene::from_json(&json) {
        Ok(_) => true,
        Err(e) => {
            assert!(
                e.path() == "triangles[0].vertices[0].x"
                    || e.path() == "triangles[0].vertices[0].y",
                "{e}"
            );
            assert!(e.message().contains("outside the guard band"), "{e}");
            false
        }
    }
}

#[test]
fn the_guard_band_check_agrees_with_the_rasterizer_at_its_edges() {
    let ulp = 1.0 / 65536.0;
    let half_unit = 1.0 / 32.0;
    let g = f64::from(GUARD_BAND);
    let mut refused = 0;
    for (w, h) in [
        (64, 48),
        (1, 2048),
        (2048, 1),
        (63, 5),
        (MAX_SIDE, MAX_SIDE),
    ] {
        let (cx, cy) = (f64::from(w / 2), f64::from(h / 2));
        // The edges of the admitted interval, [c - G - 1/32, c + G - 1/32).
        for edge in [cx - g - half_unit, cx + g - half_unit] {
            for k in -3..=3 {
                let x = edge + f64::from(k) * ulp;
                let points = sliver(x, cy, w, h);
                assert_eq!(
                    parser_accepts(points, w, h),
                    core_accepts(points, w, h),
                    "x = {x} in {w} x {h}"
                );
                refused += usize::from(!core_accepts(points, w, h));
            }
        }
        for edge in [cy - g - half_unit, cy + g - half_unit] {
            for k in -3..=3 {
                let y = edge + f64::from(k) * ulp;
                let points = sliver(cx, y, w, h);
                assert_eq!(
                    parser_accepts(points, w, h),
                    core_accepts(points, w, h),
                    "y = {y} in {w} x {h}"
                );
                refused += usize::from(!core_accepts(points, w, h));
            }
        }
    }
    // Below the lower edge (3 values) and from the upper edge on (4 values),
    // on 4 edges of 5 targets.
    assert_eq!(refused, 5 * 2 * 7);
}

#[test]
fn the_shipped_example_is_design_md_example() {
    let v = |x: f64, y: f64, z, c| {
        ScreenVertex::new(
            I16F16::from_num(x),
            I16F16::from_num(y),
            z,
            Rgba::from_array(c),
        )
    };
    let expected = Scene {
        width: 64,
        height: 48,
        background: Rgba::new(0, 0, 0, 255),
        triangles: vec![Triangle {
            vertices: [
                v(10.5, 3.25, 1000, [255, 0, 0, 255]),
                v(60.0, 20.0, 30000, [0, 255, 0, 255]),
                v(12.75, 44.0, 65000, [0, 0, 255, 128]),
            ],
            shading: Shading::Gouraud,
        }],
    };
    assert_eq!(load("triangles.json"), expected);
}

#[test]
fn every_shipped_scene_renders_in_both_modes() {
    let mut names: Vec<String> = fs::read_dir(scenes_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".json"))
        .collect();
    names.sort();
    // The screen-space scenes; the 3D ones are checked in `scene3d.rs`,
    // `render3d.rs`, (`obj.json`) `obj.rs` and (`oled.json`)
    // `firmware_reference.rs`.
    let (screen, world): (Vec<String>, Vec<String>) = names.into_iter().partition(|name| {
        let text = fs::read_to_string(scenes_dir().join(name)).unwrap();
        matches!(AnyScene::from_json(&text), Ok(AnyScene::Screen(_)))
    });
    assert_eq!(
        screen,
        ["fan.json", "overlap.json", "shading.json", "triangles.json"]
    );
    assert_eq!(
        world,
        [
            "design-flat.json",
            "design-gouraud.json",
            "design.json",
            "obj.json",
            "oled.json",
            "reference-flat.json",
            "reference-gouraud.json",
            "reference-phong.json"
        ]
    );
    for name in &screen {
        let scene = load(name);
        for mode in [Mode::Exact, Mode::Fast] {
            let frame = render(&scene, mode).unwrap();
            let drawn = frame.pixels().iter().filter(|p| p.z < Z_FAR).count();
            assert!(drawn > 0, "{name} in {mode} mode draws nothing");
        }
    }
}

#[test]
fn flat_and_gouraud_halves_of_the_shading_scene_cover_the_same_samples() {
    // The right half is the left half moved 48 pixels, an integer shift, so
    // coverage and depth match sample for sample; only the colors differ.
    let frame = render(&load("shading.json"), Mode::Exact).unwrap();
    let mut flat_colors = std::collections::BTreeSet::new();
    for y in 0..frame.height() {
        let row = frame.row(y);
        for x in 0..48 {
            assert_eq!(row[x].z, row[x + 48].z, "({x}, {y})");
            if row[x].z < Z_FAR {
                flat_colors.insert(row[x].color.to_array());
            }
        }
    }
    // Flat: each of the two triangles shows its first vertex's color only.
    let expected: std::collections::BTreeSet<_> = [[255, 0, 0, 255], [255, 255, 255, 255]].into();
    assert_eq!(flat_colors, expected);
}

#[test]
fn the_showcase_mosaic_leaves_no_gap() {
    // The back wall tiles the frame edge to edge; with the fill rule no
    // sample between its triangles is missed.
    let scene = showcase();
    for mode in [Mode::Exact, Mode::Fast] {
        let frame = render(&scene, mode).unwrap();
        assert!(
            frame.pixels().iter().all(|p| p.z < Z_FAR),
            "{mode} mode leaves a gap"
        );
    }
}
