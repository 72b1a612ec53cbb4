//! The firmware's scene, drawn on the host: the same source file
//! (`examples/cortex-m/src/scene.rs`), so the host and every microcontroller
//! must produce the same frames, bit for bit.
//!
//! The same for the 3D scene of `scene3d.rs`, drawn in bands there: here
//! its banded hashes are checked against the pins and against full-frame
//! renders of the same scene.
//!
//! The checksums are regression pins, recorded from the code's own output
//! and written into `scene.rs` and `scene3d.rs` (their `EXPECTED_*`
//! constants, imported here as `PINNED_*`): not an independent reference.
//! They say that a frame did not change, bit for bit, on the host and on
//! every core, never that it is right; that is what the oracle comparisons
//! judge (`pipeline3d.rs`, `coverage.rs`, ...), and the scenes' content is
//! checked here by `scene_draws_what_it_describes` and
//! `scene_3d_draws_what_it_describes`. This test checks the pins on the
//! host, the firmware on the target (it exits QEMU with a failure when they
//! differ), and `.ci/run` runs the firmware on a Cortex-M0 and a Cortex-M4F.

#[path = "../../examples/cortex-m/src/scene.rs"]
mod scene;
#[path = "../../examples/cortex-m/src/scene3d.rs"]
#[allow(dead_code)] // `SceneError::Storage` is for reference.rs, not drawn here.
mod scene3d;

use fixel::pipeline::{draw_mesh, Method};
use fixel::{Exact, Fast, Frame, Rgba, Target, Z_FAR};
use scene::{
    Checksums, SceneFrame, BACKGROUND, EXPECTED_EXACT as PINNED_EXACT,
    EXPECTED_FAST as PINNED_FAST, EXPECTED_REJECTED,
};
use scene3d::{
    Hashes3d, Sphere, EXPECTED_FLAT as PINNED_FLAT, EXPECTED_GOURAUD as PINNED_GOURAUD,
    EXPECTED_PHONG as PINNED_PHONG,
};

/// The screen-space scene's frames hash to their regression pins (recorded
/// from the code; a change of the core's output on purpose means pinning
/// the new values).

#[test]
fn host_draws_the_pinned_frames() {
    let sums = Checksums::compute(&mut SceneFrame::new(BACKGROUND));
    println!("checksum={:08x} ({sums:x?})", sums.combined);
    assert_eq!(
        (sums.exact, sums.fast, sums.rejected),
        (PINNED_EXACT, PINNED_FAST, 2 * EXPECTED_REJECTED),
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

/// The full 64 x 48 frame of the 3D scene drawn with `method` in one pass.
fn full_frame_3d(sphere: &Sphere, method: Method) -> Box<Frame<64, 48>> {
    let camera = scene3d::camera().unwrap();
    let lights = scene3d::lights(&camera).unwrap();
    let draw = scene3d::mesh_draw(sphere.mesh().unwrap(), method);
    let mut frame = Box::new(Frame::<64, 48>::new(scene3d::BACKGROUND));
    draw_mesh(&scene3d::RASTER, &mut *frame, &camera, &lights, &draw).unwrap();
    frame
}

/// The 3D scene's frames, drawn in bands as the firmware draws them, hash
/// to their regression pins.
#[test]
fn host_draws_the_pinned_3d_frames_in_bands() {
    let hashes = Hashes3d::compute().unwrap();
    let sums = Checksums::compute(&mut SceneFrame::new(BACKGROUND));
    println!(
        "checksum={:08x} ({hashes:x?})",
        scene3d::combined(sums.exact, sums.fast, &hashes)
    );
    assert_eq!(
        hashes.to_array(),
        [PINNED_FLAT, PINNED_GOURAUD, PINNED_PHONG],
        "the 3D scene's frames changed: if the core's output changed on purpose, pin the new values in scene3d.rs"
    );
    assert!(hashes.as_expected());
}

/// The full frames hash to the same pins as the bands, hashed one after the
/// other: banding changes nothing (a comparison of two renders through a
/// pin, not a check of either against a reference).
#[test]
fn full_frame_3d_hashes_equal_the_pins() {
    let sphere = Sphere::new().unwrap();
    let pins = [PINNED_FLAT, PINNED_GOURAUD, PINNED_PHONG];
    for (method, pin) in scene3d::METHODS.into_iter().zip(pins) {
        let frame = full_frame_3d(&sphere, method);
        let mut h = scene::Fnv1a::new();
        h.frame(&*frame);
        assert_eq!(h.value(), pin, "{method:?}");
    }
}

/// The hashes cover a real picture: a lit sphere of the expected size in
/// the middle of the frame, a highlight where Phong shading puts one.
#[test]
fn scene_3d_draws_what_it_describes() {
    let sphere = Sphere::new().unwrap();
    let frames = scene3d::METHODS.map(|m| full_frame_3d(&sphere, m));
    // The eye is at distance d = sqrt(1 + 2.25 + 12.25) from the unit
    // sphere's center, on the view axis: its silhouette is a circle of
    // tan(asin(1 / d)) x focal x (height / 2) pixels radius.
    let d = 15.5_f64.sqrt();
    let r = (1.0 / (d * d - 1.0).sqrt()) * (1.0 + 2.0_f64.sqrt()) * 24.0;
    let disc = std::f64::consts::PI * r * r;
    for (frame, method) in frames.iter().zip(scene3d::METHODS) {
        let drawn: Vec<(u16, u16)> = (0..48)
            .flat_map(|y| (0..64).map(move |x| (x, y)))
            .filter(|&(x, y)| frame.pixel(x, y).unwrap().z != Z_FAR)
            .collect();
        let n = drawn.len() as f64;
        // The polyhedron is inscribed in the sphere: its silhouette lies
        // inside the circle, and covers most of it at 12 slices.
        println!("{method:?}: {n} pixels drawn, disc {disc:.1}");
        assert!(n <= disc + 2.0 * std::f64::consts::PI * r && n >= 0.85 * disc);
        // Centered: the mean of the covered pixel centers within a pixel of
        // the frame's center.
        let cx = drawn.iter().map(|p| f64::from(p.0) + 0.5).sum::<f64>() / n;
        let cy = drawn.iter().map(|p| f64::from(p.1) + 0.5).sum::<f64>() / n;
        assert!(
            (cx - 32.0).abs() < 1.0 && (cy - 24.0).abs() < 1.0,
            "{cx} {cy}"
        );
    }
    // Green at the highlight: ka Ia Oa + kd cos(alpha) Od + ks >= 0.5 (ks),
    // reached by Phong shading, which lights every sample.
    let max_green = |f: &Frame<64, 48>| f.pixels().map(|p| p.color.g).max().unwrap();
    let phong = max_green(&frames[2]);
    println!(
        "max green: flat {}, gouraud {}, phong {phong}",
        max_green(&frames[0]),
        max_green(&frames[1])
    );
    assert!(phong >= 128, "{phong}");
}

/// The 3D scene's primitives in its 8-row bands: at most 9 are held at once,
/// so a list of 9 slots sets each one the full frame draws up once; the
/// firmware's smaller list (`SPHERE_ACTIVE_SLOTS`) fills, and sets some up
/// again, for the same frame (`host_draws_the_pinned_3d_frames_in_bands`).
#[test]
fn the_3d_scenes_bands_hold_nine_primitives_at_once() {
    use fixel::pipeline::{ActiveList, ActiveSlot, MeshPass};
    use fixel::target::band::Band;
    let sphere = Sphere::new().unwrap();
    for method in [Method::Flat, Method::Gouraud] {
        let camera = scene3d::camera().unwrap();
        let lights = scene3d::lights(&camera).unwrap();
        let draw = scene3d::mesh_draw(sphere.mesh().unwrap(), method);
        let (w, h) = (scene3d::WIDTH, scene3d::HEIGHT);
        let mut frame = Box::new(Frame::<64, 48>::new(scene3d::BACKGROUND));
        let drawn = draw_mesh(&scene3d::RASTER, &mut *frame, &camera, &lights, &draw).unwrap();
        let pass = MeshPass::new(&scene3d::RASTER, &camera, &lights, &draw, w, h).unwrap();
        let mut firsts = vec![0u8; scene3d::COUNTS.triangles];
        pass.first_rows(&mut firsts, None).unwrap();
        let mut slots = vec![ActiveSlot::<Exact>::EMPTY; 9];
        let mut active = ActiveList::new(&mut slots);
        let mut storage = vec![fixel::RgbaZ::default(); scene3d::BAND_PIXELS];
        let mut set_up = 0;
        for y0 in (0..h).step_by(usize::from(scene3d::BAND_ROWS)) {
            let mut band = Band::new(&mut storage, w, h, y0, scene3d::BAND_ROWS).unwrap();
            let stats =
                pass.draw_band_active(&scene3d::RASTER, &mut band, &mut firsts, &mut active, None);
            set_up += stats.unwrap().set_up;
        }
        assert_eq!(active.peak(), 9, "{method:?}: the most held at once");
        assert_eq!(drawn.clipped, 0, "{method:?}");
        assert_eq!(
            set_up, drawn.drawn,
            "{method:?}: each primitive set up once"
        );
    }
}
