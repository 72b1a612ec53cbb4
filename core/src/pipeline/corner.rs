//! Mesh vertices after projection: the clip-space vertex, the planes it
//! lies outside of, its snapped screen position; and the cache that keeps
//! them for the triangles sharing a vertex.

use fixed::types::I16F16;

use super::clip::{distance, Plane};
use super::screen::snap;
use super::vertex::ClipVertex;
use crate::raster::Position;

/// Outcode bits 0..=5: outside `x >= -w`, `x <= w`, `y >= -w`, `y <= w`,
/// `z >= -w` (the near plane), `z <= w`.
pub(crate) const VIEW_MASK: u16 = 0x3f;
/// Outside the near plane.
const NEAR_BIT: u16 = 1 << 4;
/// Bits 6..=9: outside a guard-band plane (x min, x max, y min, y max).
const GUARD_SHIFT: u32 = 6;
/// Not snapped (it lies outside a clipping plane, or could not be).
const UNSNAPPED: u16 = 1 << 10;
/// A triangle with any of these bits at a vertex needs clipping.
pub(crate) const CLIP_MASK: u16 = NEAR_BIT | (0xf << GUARD_SHIFT) | UNSNAPPED;

/// A mesh vertex through projection, and lighting once it is needed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Corner {
    pub v: ClipVertex,
    pub out: u16,
    /// The snapped position; meaningful when `out & CLIP_MASK == 0`.
    pub pos: Position,
    /// Whether `v.normal` and `v.intensity` are computed.
    pub lit: bool,
}

/// The outcode of clip-space `c`: the bits of the planes it lies outside.
fn outcode(c: &[i64; 4], guard: &[Plane; 4]) -> u16 {
    let [x, y, z, w] = c.map(i128::from);
    // Sums of two values below 2^63: exact in i128.
    let view = [
        x + w < 0,
        w - x < 0,
        y + w < 0,
        w - y < 0,
        z + w < 0,
        w - z < 0,
    ];
    let mut out = 0;
    for (k, outside) in view.into_iter().enumerate() {
        out |= u16::from(outside) << k;
    }
    for (k, p) in guard.iter().enumerate() {
        out |= u16::from(distance(p, c) < 0) << (GUARD_SHIFT + k as u32);
    }
    out
}

impl Corner {
    /// `v` with its outcode and, when it needs no clipping, its snapped
    /// position on a `width x height` target with `s` subpixel bits.
    pub fn new(v: ClipVertex, guard: &[Plane; 4], width: u16, height: u16, s: u32) -> Self {
        let mut out = outcode(&v.clip, guard);
        let mut pos = Position::new(I16F16::ZERO, I16F16::ZERO, 0);
        if out & CLIP_MASK == 0 {
            match snap(&v.clip, width, height, s) {
                Some(p) => pos = p,
                None => out |= UNSNAPPED,
            }
        }
        Self {
            v,
            out,
            pos,
            lit: false,
        }
    }
}

/// Twice the signed area of snapped positions on the grid of `2^-s` pixel,
/// in subpixel units squared: positive when clockwise on screen (y down),
/// the rasterizer's sign.
pub(crate) fn area2(p: &[Position; 3], s: u32) -> i64 {
    // Positions inside the guard band are below 2^15 subpixel units from
    // the target's centre (and below 2^16 from its corner): each product
    // is below 2^34.
    let g = |v: I16F16| i64::from(v.to_bits() >> (16 - s));
    let (ax, ay) = (g(p[0].x), g(p[0].y));
    (g(p[1].x) - ax) * (g(p[2].y) - ay) - (g(p[1].y) - ay) * (g(p[2].x) - ax)
}

/// A cache entry for one mesh vertex, for
/// [`MeshPass::for_each_cached`](super::MeshPass::for_each_cached):
/// each vertex shared by several triangles is transformed, projected and
/// lit once. About 100 bytes an entry.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct VertexSlot(pub(crate) Option<Corner>);

impl VertexSlot {
    /// An empty slot.
    pub const EMPTY: Self = Self(None);
}
