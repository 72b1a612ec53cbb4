//! The pixel stage of a mesh pass: one primitive rasterized with its
//! mesh's shading method, the model evaluated by the kernel the shader
//! needs.

use super::vertex::ClipVertex;
use super::{DrawOptions, MeshDraw, Method, Primitive, Skips};
use crate::color::Rgba;
use crate::light::Shader;
use crate::num::{normalize_i64_steps, recip_u64};
use crate::raster::{
    Cull, Interpolation, PixelOps, Position, RasterError, Rasterizer, INTENSITY_MAX, LINEAR_MAX,
};
use crate::target::band::RowWindow;

/// The 8-bit channel of an 8.8 intensity: `(v + 128) >> 8`, at most 255.
fn byte(v: u16) -> u8 {
    // v <= 65280, so (v + 128) >> 8 <= 255.
    ((u32::from(v) + 128) >> 8).min(255) as u8
}

fn color(i: [u16; 3], alpha: u8) -> Rgba {
    Rgba::new(byte(i[0]), byte(i[1]), byte(i[2]), alpha)
}

/// Which terms of the model a shader's kernel keeps: `[specular, point
/// lights, local viewer]`, every one when the kernels are skipped off.
pub(super) fn kernel<const L: usize, const STEPS: u32, const TABLE: usize>(
    shader: &Shader<'_, L, STEPS, TABLE>,
    kernels: bool,
) -> [bool; 3] {
    if !kernels || !cfg!(feature = "specialize") {
        return [true; 3];
    }
    let specular = shader.has_specular();
    // The eye vector enters the specular term only.
    [
        specular,
        shader.has_point_lights(),
        specular && shader.is_local(),
    ]
}

/// The model at unit normal `n` and view-space point `p` by the kernel
/// `k` (from [`kernel`]), for the vertex stage and flat faces: one branch
/// a call. Equal to [`Shader::intensity`].
pub(super) fn intensity<const L: usize, const STEPS: u32, const TABLE: usize>(
    shader: &Shader<'_, L, STEPS, TABLE>,
    k: [bool; 3],
    n: [i32; 3],
    p: [i64; 3],
) -> [u16; 3] {
    #[cfg(feature = "specialize")]
    match k {
        [false, false, false] => return shader.intensity_with::<false, false, false>(n, p),
        [true, false, false] => return shader.intensity_with::<true, false, false>(n, p),
        _ => {}
    }
    let _ = k;
    shader.intensity(n, p)
}

/// Rasterizes one primitive with the mesh's method; `Ok(false)` when culled.
pub(super) fn shade_primitive<
    T,
    M,
    const S: u32,
    const L: usize,
    const STEPS: u32,
    const TABLE: usize,
>(
    raster: &Rasterizer<M, S>,
    target: &mut T,
    prim: &Primitive,
    draw: &MeshDraw<'_>,
    shader: &Shader<'_, L, STEPS, TABLE>,
    options: &DrawOptions,
) -> Result<bool, RasterError>
where
    T: RowWindow + ?Sized,
    M: Interpolation,
{
    let alpha = shader.alpha();
    let cull = draw.cull;
    let (pos, piece) = (&prim.positions, &prim.vertices);
    let ops = options.pixel_ops(pos.map(|p| p.z));
    match draw.method {
        #[cfg(feature = "flat")]
        Method::Flat => raster.draw_flat_ops(target, pos, cull, color(prim.flat, alpha), ops),
        #[cfg(feature = "gouraud")]
        Method::Gouraud => {
            raster.draw_intensity_ops(target, pos, cull, piece.map(|v| v.intensity), alpha, ops)
        }
        #[cfg(feature = "phong")]
        Method::Phong => {
            let k = kernel(shader, options.skips.kernels);
            #[cfg(all(feature = "gouraud", feature = "specialize"))]
            if options.skips.phong_to_gouraud && worth_a_swap(prim, S) {
                if let Some(i) = gouraud_instead(shader, k, piece) {
                    return raster.draw_intensity_ops(target, pos, cull, i, alpha, ops);
                }
            }
            phong(raster, target, pos, cull, piece, shader, k, ops)
        }
        // MeshPass::new refuses a method this build does not carry.
        #[allow(unreachable_patterns)]
        _ => Ok(false),
    }
}

/// Whether a Phong primitive is worth testing for Gouraud shading: a
/// piece of a clipped triangle is not (its normals are interpolants, not
/// unit vectors), nor one of fewer than [`SWAP_MIN_PIXELS`] pixels, whose
/// per-pixel lighting costs less than the test and three vertex
/// evaluations.
#[cfg(all(feature = "phong", feature = "gouraud", feature = "specialize"))]
fn worth_a_swap(prim: &Primitive, s: u32) -> bool {
    // Twice the area in subpixel units squared; 2^(2s + 1) a pixel.
    !prim.clipped
        && super::corner::area2(&prim.positions, s).unsigned_abs() >= SWAP_MIN_PIXELS << (2 * s + 1)
}

/// The smallest primitive, in pixels of area, tested for Gouraud shading.
#[cfg(all(feature = "phong", feature = "gouraud", feature = "specialize"))]
const SWAP_MIN_PIXELS: u64 = 4;

/// The vertex intensities of a Phong primitive when Gouraud shading of
/// them stays within [`Skips::PHONG_TO_GOURAUD_BUDGET`] of per-pixel
/// lighting everywhere on it: no vertex saturates (so clamping cannot
/// widen the difference) and [`Shader::gouraud_bound`] is within budget.
#[cfg(all(feature = "phong", feature = "gouraud", feature = "specialize"))]
fn gouraud_instead<const L: usize, const STEPS: u32, const TABLE: usize>(
    shader: &Shader<'_, L, STEPS, TABLE>,
    k: [bool; 3],
    piece: &[ClipVertex; 3],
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
/// Per-pixel lighting of one primitive by the kernel `k`: the interpolated
/// normal renormalized at each sample, with the view-space position where
/// the kernel needs it.
#[cfg(feature = "phong")]
#[allow(clippy::too_many_arguments)]
fn phong<T, M, const S: u32, const L: usize, const STEPS: u32, const TABLE: usize>(
    raster: &Rasterizer<M, S>,
    target: &mut T,
    pos: &[Position; 3],
    cull: Cull,
    piece: &[ClipVertex; 3],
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
                values,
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
                values,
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
    m: i128,
    right: i32,
}

impl PositionMap {
    fn new(r: crate::num::Recip, shift: u32) -> Self {
        Self {
            m: i128::from(r.mantissa().to_bits()),
            right: 31 - r.exp() - shift as i32,
        }
    }

    /// The view-space position at a sample with offset numerators `l`.
    #[inline(always)]
    fn at(&self, origin: [i64; 3], l: [i64; 3]) -> [i64; 3] {
        let right = self.right;
        core::array::from_fn(|k| {
            // |L| < 2^63 and m < 2^32: the product is below 2^95.
            let q = i128::from(l[k]) * self.m;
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
fn phong_values(piece: &[ClipVertex; 3]) -> ([[i32; 6]; 3], [i64; 3], u32) {
    let origin = piece[0].view;
    let off = piece.map(|v| {
        core::array::from_fn::<i128, 3, _>(|k| i128::from(v.view[k]) - i128::from(origin[k]))
    });
    let bits = off
        .iter()
        .flatten()
        .map(|c| 128 - c.unsigned_abs().leading_zeros())
        .max()
        .unwrap_or(0);
    let shift = bits.saturating_sub(29);
    let values = core::array::from_fn(|j| {
        let n = piece[j].normal.map(|c| c.clamp(-LINEAR_MAX, LINEAR_MAX));
        // After the shift every offset is below 2^29 in magnitude.
        let o = off[j].map(|c| (c >> shift) as i32);
        [n[0], n[1], n[2], o[0], o[1], o[2]]
    });
    (values, origin, shift)
}

impl<const L: usize, const STEPS: u32, const TABLE: usize> super::MeshPass<'_, L, STEPS, TABLE> {
    /// Whether [`super::MeshPass::draw`] shades `prim`, of a Phong mesh,
    /// with Gouraud ([`Skips::phong_to_gouraud`]); `false` for the other
    /// methods.
    pub fn shades_as_gouraud(&self, prim: &Primitive) -> bool {
        #[cfg(all(feature = "phong", feature = "gouraud", feature = "specialize"))]
        if self.draw.method == Method::Phong && self.options.skips.phong_to_gouraud && !prim.clipped
        {
            let k = kernel(&self.shader, self.options.skips.kernels);
            return gouraud_instead(&self.shader, k, &prim.vertices).is_some();
        }
        let _ = prim;
        false
    }
}
