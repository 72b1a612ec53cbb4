//! The scene-file parser: arbitrary bytes to `AnyScene::from_json_bytes`,
//! and the scenes that parse rendered in both modes when they are small.
//!
//! Invariants checked:
//! - parsing returns a scene or a `SceneError` with a message, never panics;
//! - a small scene renders without panicking, to a frame of its size; a
//!   screen-space scene always renders (its parser checked every vertex
//!   against the guard band); a 3D one renders or names the mesh it could
//!   not draw.
//!
//! Inputs naming OBJ files (or holding `\u` escapes, which could spell
//! the key) are skipped: the parser would read files from the disk.
#![no_main]

use fixel::Target;
use fixel_examples::render::{render_any, Mode};
use fixel_examples::scene::AnyScene;
use libfuzzer_sys::fuzz_target;

/// The largest side rendered.
const MAX_SIDE: u16 = 64;
/// The most screen-space triangles, or mesh triangles in all, rendered.
const MAX_TRIANGLES: usize = 2048;
/// The most meshes rendered.
const MAX_MESHES: usize = 4;

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    hay.windows(needle.len()).any(|w| w == needle)
}

fuzz_target!(|bytes: &[u8]| {
    if contains(bytes, b"obj") || contains(bytes, b"\\u") {
        return;
    }
    let scene = match AnyScene::from_json_bytes(bytes) {
        Ok(s) => s,
        Err(e) => {
            assert!(!e.message().is_empty(), "an error without a message");
            return;
        }
    };
    let (w, h) = scene.size();
    assert!(
        w >= 1 && h >= 1,
        "a scene of size {w}x{h} passed the checks"
    );
    if w > MAX_SIDE || h > MAX_SIDE {
        return;
    }
    let small = match &scene {
        AnyScene::Screen(s) => s.triangles.len() <= MAX_TRIANGLES,
        AnyScene::World(world) => {
            world.meshes.len() <= MAX_MESHES
                && world
                    .meshes
                    .iter()
                    .map(|m| m.data.indices.len())
                    .sum::<usize>()
                    <= MAX_TRIANGLES
        }
    };
    if !small {
        return;
    }
    for mode in [Mode::Exact, Mode::Fast] {
        match render_any(&scene, mode) {
            Ok(frame) => assert_eq!((frame.width(), frame.height()), (w, h)),
            Err(e) => match &scene {
                AnyScene::Screen(_) => panic!("a checked screen-space scene failed: {e}"),
                AnyScene::World(_) => {
                    assert!(e.path().starts_with("meshes["), "unexpected error {e}")
                }
            },
        }
    }
});
