//! Host-side checks of fixel: the f64 [`oracle`] of the rendering contract
//! and of its 3D pipeline ([`oracle3d`]), the [`compare`]ison of core frames
//! against it, seeded triangle generators ([`generate`]) and the
//! [`harness`] that runs the core and the oracle side by side,
//! [`measure`]ments of the error bounds, and the [`mach`] analysis of
//! Mach bands and lost highlights.

pub mod compare;
pub mod f32raster;
pub mod generate;
pub mod harness;
pub mod mach;
pub mod measure;
pub mod oracle;
pub mod oracle3d;
pub mod report;
pub mod scene3d;

/// The README's example, compiled and run as a doctest so it cannot go stale.
#[doc = include_str!("../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
