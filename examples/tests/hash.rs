//! The host's frame hash is the firmware's: `fixel_examples::hash::Fnv1a`
//! against the firmware's own `Fnv1a` and its regression pin, on the
//! firmware's scene (`examples/cortex-m/src/scene.rs`, included as source
//! as `host-tests` does). The pins (`EXPECTED_*` there, `PINNED_*` here)
//! were recorded from the code's own output: they show that both hashers
//! agree and that the frame did not change, not that it is right (the
//! oracle comparisons of `host-tests` judge that).

#[path = "../cortex-m/src/scene.rs"]
#[allow(dead_code)]
mod firmware;

use firmware::{
    SceneFrame, BACKGROUND, EXPECTED_EXACT as PINNED_EXACT, EXPECTED_FAST as PINNED_FAST,
};
use fixel::{Exact, Fast, Interpolation, Target};
use fixel_examples::hash::Fnv1a;

/// The firmware's scene drawn with `M`, hashed by the host and the firmware.
fn both_hashes<M: Interpolation>() -> (u32, u32) {
    let mut frame = SceneFrame::new(BACKGROUND);
    firmware::draw::<M>(&mut frame);
    let mut theirs = firmware::Fnv1a::new();
    theirs.frame(&frame);
    (Fnv1a::of_frame(&frame).value(), theirs.value())
}

#[test]
fn the_host_hash_is_the_firmware_hash_and_its_pin() {
    assert_eq!(both_hashes::<Exact>(), (PINNED_EXACT, PINNED_EXACT));
    assert_eq!(both_hashes::<Fast>(), (PINNED_FAST, PINNED_FAST));
}

#[test]
fn rows_fed_one_by_one_hash_as_the_frame() {
    // A band-by-band hash (as the firmware's 3D scene computes it) equals
    // the frame's: the hash state carries across rows.
    let mut frame = SceneFrame::new(BACKGROUND);
    firmware::draw::<Exact>(&mut frame);
    let mut rows = Fnv1a::new();
    for y in 0..frame.height() {
        rows.pixels(frame.row(y));
    }
    assert_eq!(rows, Fnv1a::of_frame(&frame));
    assert_eq!(rows.to_string(), format!("fnv1a={PINNED_EXACT:08x}"));
}
