//! Seeing the artifacts of the shading methods: a model of how the eye
//! sees a frame, and two measures of what Gouraud shading gets wrong.
//!
//! Gouraud shading interpolates intensities linearly, so (1) a highlight
//! that falls between vertices is lost or smeared, and (2) the intensity
//! changes slope at every polygon edge, a discontinuity of its first
//! derivative that the eye enhances into bright and dark Mach bands. The
//! classic model of that perception adds the intensity's first and second
//! spatial derivatives to the intensity itself, the second taken with a
//! Laplacian-of-Gaussian filter of sigma 3 on a 27-sample window:
//!
//! - [`LogKernel`]: the sampled LoG, exact on quadratics;
//! - [`Perception`]: the perceived image `I + a |grad I| - b (LoG * I)`;
//! - [`Profile`]: the intensity along a scanline and its
//!   [`SlopeChange`]s, located to a fraction of a pixel;
//! - [`polygon_edges`]: where the edges between a mesh's faces fall on the
//!   screen;
//! - [`mach_band_strength`] and [`highlight_error`]: the two metrics, and
//!   [`cylinder_rows`] / [`sphere_rows`] that sweep them over tessellations,
//!   exponents and methods on [`cylinder_scene`] and [`sphere_scene`].
//!
//! Everything here is `std` and `f64`: it judges frames, it does not draw
//! them. The frames are the core's ([`Shot::core`]) or the oracle's,
//! unrounded ([`oracle`]). `fixel-host-tests`'s `mach-bands` binary draws
//! the figures.

mod edges;
mod image;
mod kernel;
mod metrics;
mod perceive;
mod profile;
mod scenes;
mod shot;
mod sweep;

pub use edges::{polygon_edges, ScreenEdge, COPLANAR};
pub use image::{Channel, Grid, Image, Mask};
pub use kernel::{log_value, KernelError, LogKernel, SIGMA, WINDOW};
pub use metrics::{
    edge_bands, highlight_error, mach_band_strength, EdgeBand, Highlight, MachBands, MIN_SAMPLES,
    SURROUND,
};
pub use perceive::{gradient_magnitude, Perception};
pub use profile::{Profile, SlopeChange};
pub use scenes::{
    cylinder_scene, cylinder_turn, diffuse, shaded, sphere_scene, sphere_slices, sphere_turn,
    FRONT_LIGHT, HEIGHT, TURNS, WIDTH,
};
pub use shot::{edges, oracle, Shot};
pub use sweep::{
    cylinder_rows, highlight, mach_bands, method_name, sphere_rows, Measured, Row, METHODS,
};
