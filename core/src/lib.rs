//! fixel: a `no_std` 3D rasterizer for microcontrollers that draws with
//! integer and fixed-point arithmetic only.
//!
//! - [`pipeline`]: meshes ([`mesh`]) drawn through the 3D pipeline:
//!   transforms ([`geom`]) and the camera ([`camera`]) in fixed point,
//!   trivial rejection, near-plane and guard-band clipping, culling, and
//!   flat, Gouraud or Phong shading with the Phong illumination model
//!   ([`light`]).
//! - The screen-space triangle [`Rasterizer`] underneath (subpixel snapping,
//!   the top-left fill rule, incremental integer edge functions, 16-bit
//!   depth with a strict-less test, exact or fast interpolation) and the
//!   48-bit-a-pixel [`Frame`] it draws into, which [`flush`] sends to any
//!   embedded-graphics display ([`flush_as`] with integer conversion to
//!   `Rgb565`, `Gray8` or `Gray4` and an optional ordered dither).
//! - [`Band`]: a few rows of a taller frame, for boards without the RAM of a
//!   full frame; drawing in bands ([`pipeline::draw_band`]) gives the full
//!   frame's pixels bit for bit.
//! - [`surface`]: UV spheres, cylinders, cones, tori, bicubic Bezier patches
//!   (the Utah teapot) and B-spline surfaces tessellated into caller storage,
//!   with analytic or area-weighted vertex normals.
//!
//! The [`num`] module holds the fixed-point functions of lighting and
//! projection, each with a stated error bound: normalization by reciprocal
//! square root, the specular power `cos^n`, and the reciprocal for the
//! perspective divide.
//!
//! # Cargo features
//!
//! All on by default; a build without one carries none of its code:
//!
//! - `flat`, `gouraud`, `phong`: the shading methods (a mesh drawn with a
//!   left-out one is refused with [`pipeline::DrawError::MethodDisabled`]).
//! - `lighting`: the diffuse and specular terms; without it the model is
//!   its ambient term and [`light::Lights::new`] refuses lights.
//! - `depth`: the depth test and Z writes; without it every draw is
//!   [`raster::DepthMode::Off`].
//! - `specialize`: the pixel and lighting loops compiled per draw setting
//!   ([`pipeline::Skips`]); without it each entry point has one general
//!   loop, the smallest build (the specialized loops do not fit a 256 KiB
//!   Cortex-M0's flash).
//!
//! Per draw, [`pipeline::DrawOptions`] say which pixel operations a scene
//! allows (no depth test for one convex mesh, no alpha writes on an opaque
//! target) and which skips of work the scene does not need the pass takes;
//! each exact skip draws the general path's frame bit for bit.
//!
//! The conventions (screen space, coverage, depth, color, illumination)
//! are the contract written down in the repository's `ARCHITECTURE.md`
//! ("The contract"), with the formats, the error bounds and the guard band.
//!
//! ```
//! use fixel::{fixed::types::I16F16, Fast, Frame, Rasterizer, Rgba, ScreenVertex, Shading, Target};
//!
//! let v = |x: f32, y: f32, z: u16, c: Rgba| {
//!     ScreenVertex::new(I16F16::from_num(x), I16F16::from_num(y), z, c)
//! };
//! let mut frame = Frame::<32, 24>::new(Rgba::BLACK);
//! let raster = Rasterizer::<Fast, 4>::new();
//! raster.draw(
//!     &mut frame,
//!     &[
//!         v(2.5, 1.25, 1000, Rgba::new(255, 0, 0, 255)),
//!         v(30.0, 10.0, 30000, Rgba::new(0, 255, 0, 255)),
//!         v(4.75, 22.0, 65000, Rgba::new(0, 0, 255, 128)),
//!     ],
//!     Shading::Gouraud,
//! )?;
//! assert!(frame.pixel(6, 8).unwrap().z < fixel::Z_FAR);
//! # Ok::<(), fixel::RasterError>(())
//! ```
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs, missing_debug_implementations)]

pub mod camera;
pub mod color;
pub mod geom;
pub mod light;
pub mod mesh;
pub mod num;
pub mod pipeline;
pub mod raster;
pub mod surface;
pub mod target;
#[cfg(test)]
mod test_rng;

pub use fixed;

pub use color::Rgba;
pub use raster::{Cull, Position};
pub use raster::{
    DepthMode, Exact, Fast, Interpolation, PixelOps, RasterError, Rasterizer, ScreenVertex, Shading,
};
pub use target::{
    flush, flush_as, flush_at, Band, BandError, Conversion, DoubleBuffer, Frame, FrameBuf, RgbaZ,
    SizeError, Target, Z_FAR,
};
