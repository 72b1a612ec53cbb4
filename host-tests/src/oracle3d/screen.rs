//! From clip space to the subpixel grid: perspective divide, viewport,
//! snapping, vertex Z.

use glam::{DVec2, DVec3};

use super::camera::{depth, vertex_z, viewport};
use super::vertex::ClipVertex;
use crate::oracle::{snap_vertex, Config};

/// A vertex on screen, with the attributes the pixel stage interpolates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenVertex {
    /// The f64 projection in pixels, before snapping.
    pub pos: DVec2,
    /// `pos` snapped to the grid of `2^-S` pixel (round to nearest, ties
    /// towards +infinity): the truth for coverage and interpolation. A
    /// comparison may put the core's snapped vertex here to judge coverage
    /// and shading on their own.
    pub snapped: DVec2,
    /// `(z_ndc + 1) / 2 * 65535`, unrounded.
    pub depth: f64,
    /// The vertex's Z: `depth` rounded half up, saturated to `0..=65535`.
    pub z: u16,
    /// View-space position (Phong).
    pub view: DVec3,
    /// View-space normal, unnormalized interpolant (Phong).
    pub normal: DVec3,
    /// Clamped intensity R, G, B (Gouraud).
    pub intensity: DVec3,
}

impl ScreenVertex {
    /// `v` divided by its `w`, mapped by the viewport and snapped.
    ///
    /// `w > 0` after near-plane clipping (`w >= near` in perspective,
    /// `w = 1` in orthographic projection).
    pub fn new(v: &ClipVertex, cfg: &Config) -> Self {
        let ndc = v.clip.truncate() / v.clip.w;
        let pos = viewport(ndc, cfg.width, cfg.height);
        Self {
            pos,
            snapped: snap_vertex(pos, cfg.subpixel_bits),
            depth: depth(ndc.z),
            z: vertex_z(ndc.z),
            view: v.view,
            normal: v.normal,
            intensity: v.intensity,
        }
    }
}
