//! Phong primitives shaded with Gouraud where a bound shows per-pixel
//! lighting would not differ by more than a step
//! ([`Skips::phong_to_gouraud`]).

use super::shade::intensity;
use super::vertex::PhongVertex;
use super::{Primitive, Skips};
use crate::light::Shader;
use crate::raster::INTENSITY_MAX;

/// Whether a Phong primitive is worth testing for Gouraud shading: a
/// piece of a clipped triangle is not (its normals are interpolants, not
/// unit vectors), nor one of fewer than [`SWAP_MIN_PIXELS`] pixels, whose
/// per-pixel lighting costs less than the test and three vertex
/// evaluations.
pub(super) fn worth_a_swap(prim: &Primitive, s: u32) -> bool {
    // Twice the area in subpixel units squared; 2^(2s + 1) a pixel.
    !prim.clipped
        && super::corner::area2(&prim.positions, s).unsigned_abs() >= SWAP_MIN_PIXELS << (2 * s + 1)
}

/// The smallest primitive, in pixels of area, tested for Gouraud shading.
const SWAP_MIN_PIXELS: u64 = 4;

/// The vertex intensities of a Phong primitive when Gouraud shading of
/// them stays within [`Skips::PHONG_TO_GOURAUD_BUDGET`] of per-pixel
/// lighting everywhere on it: no vertex saturates (so clamping cannot
/// widen the difference) and [`Shader::gouraud_bound`] is within budget.
pub(super) fn gouraud_instead<const L: usize, const STEPS: u32, const TABLE: usize>(
    shader: &Shader<'_, L, STEPS, TABLE>,
    k: [bool; 3],
    piece: &[PhongVertex; 3],
) -> Option<[[u16; 3]; 3]> {
    let bound = shader.gouraud_bound(&piece.map(|v| v.normal))?;
    if bound > Skips::PHONG_TO_GOURAUD_BUDGET {
        return None;
    }
    let i = piece.map(|v| intensity(shader, k, v.normal, v.view));
    // Below 65280 every channel's unclamped value is below 1, so the
    // interpolated value is too, and clamping the per-pixel value at 1
    // only brings it closer.
    i.iter().flatten().all(|&c| c < INTENSITY_MAX).then_some(i)
}
