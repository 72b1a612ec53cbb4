//! Host-side tools around the fixel rasterizer: the `fixel-render` command
//! and the demos.
//!
//! - [`scene`]: the JSON scene format of DESIGN.md, parsed and checked so that
//!   every error names its key path;
//! - [`render`]: draws a checked scene into memory with the core;
//! - [`png_out`]: encodes a target's color (8-bit RGBA) and depth (16-bit grey);
//! - [`cli`]: the `fixel-render` command line;
//! - [`showcase`]: the demo picture built in code.
#![forbid(unsafe_code)]
#![deny(missing_docs, missing_debug_implementations)]

pub mod cli;
pub mod png_out;
pub mod render;
pub mod scene;
pub mod showcase;
