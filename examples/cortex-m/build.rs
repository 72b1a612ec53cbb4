//! Links with cortex-m-rt's `link.x` and puts `memory.x` where that script
//! finds it.
//!
//! The linker script is passed here rather than in `.cargo/config.toml`'s
//! `rustflags`, so it applies to the firmware's link alone and the
//! dependencies build with the same flags as in the root workspace.

use std::{env, fs, path::PathBuf};

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    fs::copy("memory.x", out.join("memory.x")).expect("memory.x beside Cargo.toml");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-link-arg-bins=-Tlink.x");
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
}
