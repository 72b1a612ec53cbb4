//! The draw options picked from a scene (no depth test for a convex mesh
//! drawn alone, no alpha writes on an opaque target) and every exact skip
//! draw the general path's frames bit for bit, for every shipped 3D scene
//! in both interpolation modes.

use std::fs;
use std::path::{Path, PathBuf};

use fixel::pipeline::{DrawOptions, Skips};
use fixel::raster::DepthMode;
use fixel_examples::render::{draw_options, render_world_with, Mode};
use fixel_examples::scene::World;

fn scenes() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut files: Vec<PathBuf> = [
        "design.json",
        "design-flat.json",
        "design-gouraud.json",
        "reference-flat.json",
        "reference-gouraud.json",
        "reference-phong.json",
        "oled.json",
    ]
    .iter()
    .map(|f| dir.join(f))
    .collect();
    let mut gallery: Vec<PathBuf> = fs::read_dir(dir.join("gallery"))
        .expect("the gallery's scenes")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    gallery.sort();
    files.extend(gallery);
    files
}

fn load(path: &Path) -> World {
    let text = fs::read_to_string(path).expect("read a shipped scene");
    World::from_json(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The general path: the contract's pixel stage, no skip.
const GENERAL: DrawOptions = DrawOptions {
    depth: DepthMode::Test,
    write_alpha: true,
    skips: Skips::NONE,
};

#[test]
fn picked_options_draw_the_general_frame() {
    let (mut written, mut alpha_skipped, mut compared) = (0, 0, 0);
    for path in scenes() {
        let world = load(&path);
        for i in 0..world.meshes.len() {
            let o = draw_options(&world, i);
            written += usize::from(o.depth == DepthMode::Write);
            alpha_skipped += usize::from(!o.write_alpha);
        }
        for mode in [Mode::Exact, Mode::Fast] {
            assert_eq!(draw_options(&world, 0).skips, Skips::EXACT);
            let got =
                render_world_with(&world, mode, |i| draw_options(&world, i)).expect("renders");
            let want = render_world_with(&world, mode, |_| GENERAL).expect("renders");
            let diff = got
                .pixels()
                .iter()
                .zip(want.pixels())
                .position(|(a, b)| a != b);
            assert_eq!(diff, None, "{} ({mode:?})", path.display());
            compared += want.pixels().len();
        }
    }
    println!("{compared} pixels compared; {written} meshes without the depth test, {alpha_skipped} without alpha writes");
    // The reference spheres and the OLED sphere are drawn alone and opaque.
    assert!(
        written >= 4,
        "{written} meshes drawn without the depth test"
    );
    assert!(
        alpha_skipped >= 4,
        "{alpha_skipped} meshes without alpha writes"
    );
}
