//! Phong shading of one primitive: the interpolated normal renormalized
//! at each sample (with the view-space position where the lights or the
//! viewer need it), the model evaluated by the shader's kernel.

use super::shade::color;
use super::vertex::PhongVertex;
use crate::light::Shader;
use crate::num::{bit_length_i128, mul_i64, normalize_i64_steps, recip_u64};
use crate::raster::{Cull, Interpolation, PixelOps, Position, RasterError, Rasterizer, LINEAR_MAX};
use crate::target::band::RowWindow;

/// Per-pixel lighting of one primitive by the kernel `k`: the interpolated
/// normal renormalized at each sample, with the view-space position where
/// the kernel needs it.
#[allow(clippy::too_many_arguments)]
pub(super) fn phong<T, M, const S: u32, const L: usize, const STEPS: u32, const TABLE: usize>(
    raster: &Rasterizer<M, S>,
    target: &mut T,
    pos: &[Position; 3],
    cull: Cull,
    piece: &[PhongVertex; 3],
    shader: &Shader<'_, L, STEPS, TABLE>,
    k: [bool; 3],
    ops: PixelOps,
) -> Result<bool, RasterError>
where
    T: RowWindow + ?Sized,
    M: Interpolation,
{
    // One monomorphized pixel loop a kernel: normals only where neither
    // point lights nor a local viewer's highlight need the position. The
    // specialized kernels draw with the contract's pixel operations only
    // (`draw_linear`, one loop each); other operations go to the general
    // kernel and `draw_linear_ops`, so the loops add rather than multiply.
    macro_rules! normals_only {
        ($sp:literal, $pt:literal, $lo:literal, $draw:ident $(, $ops:expr)?) => {{
            let values = piece.map(|v| v.normal.map(|c| c.clamp(-LINEAR_MAX, LINEAR_MAX)));
            let alpha = shader.alpha();
            raster.$draw(
                target,
                pos,
                cull,
                &values,
                |_| {
                    move |l: &[i64; 3]| {
                        let n = normalize_i64_steps::<STEPS>(*l).unwrap_or([0; 3]);
                        color(shader.intensity_with::<$sp, $pt, $lo>(n, [0; 3]), alpha)
                    }
                },
                $($ops)?
            )
        }};
    }
    macro_rules! with_positions {
        ($sp:literal, $pt:literal, $lo:literal, $draw:ident $(, $ops:expr)?) => {{
            let (values, origin, shift) = phong_values(piece);
            let alpha = shader.alpha();
            raster.$draw(
                target,
                pos,
                cull,
                &values,
                |d| {
                    // Per primitive: the reciprocal of D and the shift that
                    // turn the offsets' numerators into view-space positions.
                    let map = recip_u64(d.unsigned_abs()).map(|r| PositionMap::new(r, shift));
                    move |l: &[i64; 6]| {
                        let n = normalize_i64_steps::<STEPS>([l[0], l[1], l[2]]).unwrap_or([0; 3]);
                        let p = match &map {
                            Some(map) => map.at(origin, [l[3], l[4], l[5]]),
                            None => origin,
                        };
                        color(shader.intensity_with::<$sp, $pt, $lo>(n, p), alpha)
                    }
                },
                $($ops)?
            )
        }};
    }
    #[cfg(feature = "specialize")]
    if ops == PixelOps::DEFAULT {
        match k {
            [false, false, false] => return normals_only!(false, false, false, draw_linear),
            [true, false, false] => return normals_only!(true, false, false, draw_linear),
            [false, true, false] => return with_positions!(false, true, false, draw_linear),
            [true, true, false] => return with_positions!(true, true, false, draw_linear),
            _ => {}
        }
    }
    let _ = k;
    // The general kernel, which decides every term at run time.
    if shader.needs_position() {
        with_positions!(true, true, true, draw_linear_ops, ops)
    } else {
        normals_only!(true, true, true, draw_linear_ops, ops)
    }
}

/// `origin + (L / D) 2^shift` for one primitive, with `1 / D = m 2^(exp -
/// 31)` from [`recip_u64`]: the multiplier and the shift are fixed per
/// primitive, so a sample costs three products and shifts.
struct PositionMap {
    /// The reciprocal's mantissa, below `2^32`.
    m: i64,
    right: i32,
}

impl PositionMap {
    fn new(r: crate::num::Recip, shift: u32) -> Self {
        Self {
            m: i64::from(r.mantissa().to_bits()),
            right: 31 - r.exp() - shift as i32,
        }
    }

    /// The view-space position at a sample with offset numerators `l`.
    #[inline(always)]
    fn at(&self, origin: [i64; 3], l: [i64; 3]) -> [i64; 3] {
        let right = self.right;
        core::array::from_fn(|k| {
            // |L| < 2^63 and m < 2^32: the product is below 2^95.
            let q = mul_i64(l[k], self.m);
            let q = if right > 0 {
                (q + (1 << (right - 1))) >> right
            } else {
                q << (-right).min(32)
            };
            // The sample's position lies between the primitive's vertices,
            // within I32F32 (up to the rounding of the offsets).
            (i128::from(origin[k]) + q).clamp(i64::MIN.into(), i64::MAX.into()) as i64
        })
    }
}

/// Phong's per-vertex values with positions: the normal, then the view
/// position less vertex 0's, shifted right by `shift` so every component
/// is within [`LINEAR_MAX`]; also vertex 0's position and the shift.
fn phong_values(piece: &[PhongVertex; 3]) -> ([[i32; 6]; 3], [i64; 3], u32) {
    let origin = piece[0].view;
    let off = piece.map(|v| {
        core::array::from_fn::<i128, 3, _>(|k| i128::from(v.view[k]) - i128::from(origin[k]))
    });
    let bits = bit_length_i128(off.as_flattened());
    let shift = bits.saturating_sub(29);
    let values = core::array::from_fn(|j| {
        let n = piece[j].normal.map(|c| c.clamp(-LINEAR_MAX, LINEAR_MAX));
        // After the shift every offset is below 2^29 in magnitude.
        let o = off[j].map(|c| (c >> shift) as i32);
        [n[0], n[1], n[2], o[0], o[1], o[2]]
    });
    (values, origin, shift)
}
