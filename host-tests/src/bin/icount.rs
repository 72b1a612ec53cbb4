//! Draws one benchmark workload once, for counting instructions under
//! `valgrind --tool=callgrind` (see `scripts/icount.sh`).
//!
//! ```text
//! icount <flat|gouraud> <exact|fast> <screen|half-screen|random>
//! ```
//!
//! Only [`measured`] should be counted (callgrind's
//! `--toggle-collect='*icount::measured*'`): building the workload and
//! counting its pixels happen outside it. The program prints the triangles
//! and the pixels written, which the script divides by.

#[path = "../../benches/workload/mod.rs"]
mod workload;

use std::process::ExitCode;

use fixel::{Exact, Fast, FrameBuf, Interpolation, Shading};
use workload::Workload;

/// The counted part: every triangle of `w` drawn once into `target`.
#[inline(never)]
fn measured<M: Interpolation>(target: &mut FrameBuf<'_>, w: &Workload, shading: Shading) {
    workload::draw::<M>(target, w, shading);
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [shading, mode, name] = args.as_slice() else {
        eprintln!("usage: icount <flat|gouraud> <exact|fast> <screen|half-screen|random>");
        return ExitCode::from(2);
    };
    let shading = match shading.as_str() {
        "flat" => Shading::Flat,
        "gouraud" => Shading::Gouraud,
        other => {
            eprintln!("unknown shading {other:?}");
            return ExitCode::from(2);
        }
    };
    let w = match name.as_str() {
        "screen" => workload::screen(),
        "half-screen" => workload::rectangle("half-screen", workload::WIDTH / 2),
        "random" => workload::random(1000, 100.0),
        other => {
            eprintln!("unknown workload {other:?}");
            return ExitCode::from(2);
        }
    };
    let mut storage = workload::cleared();
    let mut target = workload::frame(&mut storage);
    match mode.as_str() {
        "exact" => measured::<Exact>(&mut target, &w, shading),
        "fast" => measured::<Fast>(&mut target, &w, shading),
        other => {
            eprintln!("unknown mode {other:?}");
            return ExitCode::from(2);
        }
    }
    // Every fragment passes the depth test, so the frame holds the last
    // triangle's pixels at least: a check that drawing happened.
    let written = target
        .pixels()
        .iter()
        .filter(|p| p.z != fixel::Z_FAR)
        .count();
    assert!(
        written > 0 && written as u64 <= w.pixels,
        "{written} pixels in the frame"
    );
    println!(
        "workload={} triangles={} pixels={}",
        w.name,
        w.triangles.len(),
        w.pixels
    );
    ExitCode::SUCCESS
}
