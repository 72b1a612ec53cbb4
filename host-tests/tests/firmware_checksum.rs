//! The firmware's scene, drawn on the host: the same source file
//! (`examples/cortex-m/src/scene.rs`), so the host and every microcontroller
//! must produce the same frames, bit for bit.
//!
//! The checksums are pinned in `scene.rs`: this test checks them on the
//! host, the firmware on the target (it exits QEMU with a failure when they
//! differ), and `.ci/run` runs the firmware on a Cortex-M0 and a Cortex-M4F.

#[path = "../../examples/cortex-m/src/scene.rs"]
mod scene;

use fixel::{Exact, Fast, Rgba, Target, Z_FAR};
use scene::{Checksums, SceneFrame, BACKGROUND, EXPECTED_EXACT, EXPECTED_FAST, EXPECTED_REJECTED};

#[test]
fn host_draws_the_pinned_frames() {
    let sums = Checksums::compute(&mut SceneFrame::new(BACKGROUND));
    println!("checksum={:08x} ({sums:x?})", sums.combined);
    assert_eq!(
        (sums.exact, sums.fast, sums.rejected),
        (EXPECTED_EXACT, EXPECTED_FAST, 2 * EXPECTED_REJECTED),
        "the scene's frames changed: if the core's output changed on purpose, pin the new values in scene.rs"
    );
    assert!(sums.as_expected());
}

/// The checksum covers a real picture: most of the frame drawn, and the quad
/// in front where the scene puts it.
#[test]
fn scene_draws_what_it_describes() {
    let mut exact = SceneFrame::new(BACKGROUND);
    let mut fast = SceneFrame::new(BACKGROUND);
    assert_eq!(scene::draw::<Exact>(&mut exact), EXPECTED_REJECTED);
    assert_eq!(scene::draw::<Fast>(&mut fast), EXPECTED_REJECTED);

    let drawn = exact.pixels().filter(|p| p.z != Z_FAR).count();
    assert!(
        drawn * 10 >= 9 * scene::WIDTH * scene::HEIGHT,
        "only {drawn} pixels drawn"
    );

    // The quad's samples (8.5, 4.5)..(24.5, 20.5), right and bottom edges
    // excluded by the top-left rule, all carry its depths 10..=40.
    for y in 0..exact.height() {
        for x in 0..exact.width() {
            let z = exact.pixel(x, y).unwrap().z;
            let in_quad = (8..24).contains(&x) && (4..20).contains(&y);
            assert_eq!(in_quad, z <= 40, "pixel ({x}, {y}) has z {z}");
        }
    }
    // Below the diagonal: the flat half, in its first vertex's color.
    assert_eq!(exact.pixel(9, 18).unwrap().color, Rgba::new(255, 0, 0, 255));
}
