//! Firmware that draws the scene of [`scene`] with fixel in both
//! interpolation modes, prints the checksums over semihosting and exits
//! QEMU with status 0 when they are the values the host computes too.
//!
//! Build and run (rustup, with `rustup target add thumbv6m-none-eabi`):
//! `cargo run --release --target thumbv6m-none-eabi`.
#![no_std]
#![no_main]

mod scene;

use core::panic::PanicInfo;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use scene::{Checksums, SceneFrame, BACKGROUND};

#[entry]
fn main() -> ! {
    let mut frame = SceneFrame::new(BACKGROUND);
    let sums = Checksums::compute(&mut frame);
    hprintln!(
        "exact={:08x} fast={:08x} rejected={}",
        sums.exact,
        sums.fast,
        sums.rejected
    );
    hprintln!("checksum={:08x}", sums.combined);
    if sums.as_expected() {
        debug::exit(debug::EXIT_SUCCESS);
    } else {
        hprintln!("checksums differ from the pinned values in scene.rs");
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
