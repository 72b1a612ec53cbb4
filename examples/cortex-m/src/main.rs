//! Firmware that draws the 2D scene of [`scene`] in both interpolation
//! modes and the 3D scene of [`scene3d`] in flat, Gouraud and Phong shading
//! with fixel, prints the hashes over semihosting and exits QEMU with status
//! 0 when they are the values the host computes too.
//!
//! Build and run (rustup, with `rustup target add thumbv6m-none-eabi`):
//! `cargo run --release --target thumbv6m-none-eabi`.
#![no_std]
#![no_main]

mod scene;
mod scene3d;

use core::panic::PanicInfo;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use scene::{Checksums, SceneFrame, BACKGROUND};
use scene3d::Hashes3d;

/// The 2D scene, in a stack frame of its own: its 4,608-byte frame is gone
/// before the 3D scene's mesh and band take the stack.
#[inline(never)]
fn scene_2d() -> Checksums {
    let mut frame = SceneFrame::new(BACKGROUND);
    Checksums::compute(&mut frame)
}

/// The 3D scene, in a stack frame of its own (mesh and band, 6 KiB).
#[inline(never)]
fn scene_3d() -> Hashes3d {
    match Hashes3d::compute() {
        Ok(h) => h,
        Err(e) => panic!("3D scene: {}", e),
    }
}

#[entry]
fn main() -> ! {
    let sums = scene_2d();
    hprintln!(
        "exact={:08x} fast={:08x} rejected={}",
        sums.exact,
        sums.fast,
        sums.rejected
    );
    let hashes = scene_3d();
    hprintln!(
        "flat={:08x} gouraud={:08x} phong={:08x}",
        hashes.flat,
        hashes.gouraud,
        hashes.phong
    );
    hprintln!(
        "checksum={:08x}",
        scene3d::combined(sums.exact, sums.fast, &hashes)
    );
    if sums.as_expected() && hashes.as_expected() {
        debug::exit(debug::EXIT_SUCCESS);
    } else {
        hprintln!("hashes differ from the pinned values in scene.rs and scene3d.rs");
        debug::exit(debug::EXIT_FAILURE);
    }
    loop {}
}

/// Reports the panic and exits QEMU with a failure status.
#[panic_handler]
fn panic(info: &PanicInfo) -> ! {
    hprintln!("panic: {}", info);
    debug::exit(debug::EXIT_FAILURE);
    loop {}
}
