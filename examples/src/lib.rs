//! Host-side tools around the fixel rasterizer: the `fixel-render` command
//! and the demos.
//!
//! - [`scene`]: the JSON scene format of the contract (ARCHITECTURE.md), screen-space triangles or
//!   3D scenes (camera, lights, materials, meshes), parsed and checked so
//!   that every error names its key path; its docs list every key and its
//!   default;
//! - [`mesh`]: meshes built on the host in `f64` (the UV sphere, averaged
//!   normals) and converted to the core's formats;
//! - [`obj`]: Wavefront OBJ files loaded with tobj into [`mesh::MeshData`];
//! - [`render`]: draws a checked scene into memory with the core, 3D scenes
//!   through its pipeline;
//! - [`png_out`]: encodes a target's color (8-bit RGBA) and depth (16-bit grey);
//! - [`hash`]: the FNV-1a frame hash the firmware prints, for `--hash`;
//! - [`gray4`]: what a 4-bit grey display shows (the core's ordered-dither
//!   `Gray4` conversion) and its 8-bit grey PNG, for `--gray4`;
//! - [`cli`]: the `fixel-render` command line;
//! - [`footprint`]: the `fixel-footprint` command, the RAM of a
//!   configuration from the core's type sizes and the flash of a firmware;
//! - [`showcase`]: the demo picture built in code;
//! - [`gallery`]: the figures comparing the shading methods, composed from
//!   the scene files of `examples/scenes/gallery/`.
#![forbid(unsafe_code)]
#![deny(missing_docs, missing_debug_implementations)]

pub mod cli;
pub mod footprint;
pub mod gallery;
pub mod gray4;
pub mod hash;
pub mod mesh;
pub mod obj;
pub mod png_out;
pub mod render;
pub mod scene;
pub mod showcase;
