//! The pixel stage of a mesh pass: one primitive rasterized with its
//! mesh's shading method, the model evaluated by the kernel the shader
//! needs.

#[cfg(all(feature = "phong", feature = "gouraud", feature = "specialize"))]
use super::Method;
#[cfg(any(feature = "flat", feature = "gouraud", feature = "phong"))]
use super::Shading;
use super::{DrawOptions, MeshDraw, Primitive};
#[cfg(any(feature = "flat", feature = "phong"))]
use crate::color::Rgba;
use crate::light::Shader;
use crate::raster::{
    Cull, Interpolation, Paused, PixelOps, Position, RasterError, Rasterizer, Start,
};
use crate::target::band::RowWindow;

#[cfg(any(feature = "flat", feature = "phong"))]
/// The 8-bit channel of an 8.8 intensity: `(v + 128) >> 8`, at most 255.
fn byte(v: u16) -> u8 {
    // v <= 65280, so (v + 128) >> 8 <= 255.
    ((u32::from(v) + 128) >> 8).min(255) as u8
}

#[cfg(any(feature = "flat", feature = "phong"))]
pub(super) fn color(i: [u16; 3], alpha: u8) -> Rgba {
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

/// What the rasterizer takes for `prim` beside its shading: its positions,
/// the cull rule, the material's alpha and the pixel operations.
fn pixel_state<'p, const L: usize, const STEPS: u32, const TABLE: usize>(
    prim: &'p Primitive,
    draw: &MeshDraw<'_>,
    shader: &Shader<'_, L, STEPS, TABLE>,
    options: &DrawOptions,
) -> (&'p [Position; 3], Cull, u8, PixelOps) {
    let pos = &prim.positions;
    (
        pos,
        draw.cull,
        shader.alpha(),
        options.pixel_ops(pos.map(|p| p.z)),
    )
}

/// Rasterizes one primitive with the mesh's method, the lighting kernel
/// `k` (from [`kernel`]); `Ok(false)` when culled.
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
    k: [bool; 3],
    options: &DrawOptions,
) -> Result<bool, RasterError>
where
    T: RowWindow + ?Sized,
    M: Interpolation,
{
    let (pos, cull, alpha, ops) = pixel_state(prim, draw, shader, options);
    // A build without some methods leaves some of these unread.
    let _ = (&raster, &target, pos, cull, ops, alpha, shader, k);
    match &prim.shading {
        #[cfg(feature = "flat")]
        Shading::Flat(i) => raster.draw_flat_ops(target, pos, cull, color(*i, alpha), ops),
        #[cfg(feature = "gouraud")]
        Shading::Gouraud(i) => raster.draw_channels_ops(target, pos, cull, i, alpha, ops),
        #[cfg(feature = "phong")]
        Shading::Phong(piece) => {
            #[cfg(all(feature = "gouraud", feature = "specialize"))]
            if options.skips.phong_to_gouraud && super::swap::worth_a_swap(prim, S) {
                if let Some(i) = super::swap::gouraud_instead(shader, k, piece) {
                    return raster.draw_intensity_ops(target, pos, cull, &i, alpha, ops);
                }
            }
            super::phong::phong(raster, target, pos, cull, piece, shader, k, ops)
        }
        // MeshPass::new refuses a method this build does not carry.
        #[allow(unreachable_patterns)]
        _ => Ok(false),
    }
}

/// [`shade_primitive`] started for the rows of `band` and those below it,
/// to be resumed band after band ([`crate::raster::Paused`], made in
/// `place`): flat and Gouraud primitives; [`Start::Wide`] (nothing drawn)
/// for Phong's, which are drawn band by band.
pub(super) fn start_primitive<
    T,
    M,
    const S: u32,
    const L: usize,
    const STEPS: u32,
    const TABLE: usize,
>(
    raster: &Rasterizer<M, S>,
    band: &mut T,
    prim: &Primitive,
    draw: &MeshDraw<'_>,
    shader: &Shader<'_, L, STEPS, TABLE>,
    options: &DrawOptions,
    place: &mut Option<Paused<M>>,
) -> Result<Start, RasterError>
where
    T: RowWindow + ?Sized,
    M: Interpolation,
{
    let (pos, cull, alpha, ops) = pixel_state(prim, draw, shader, options);
    // A build without some methods leaves some of these unread.
    let _ = (&raster, &band, pos, cull, ops, alpha, &place);
    match &prim.shading {
        #[cfg(feature = "flat")]
        Shading::Flat(i) => raster.start_flat_in(band, pos, cull, color(*i, alpha), ops, place),
        #[cfg(feature = "gouraud")]
        Shading::Gouraud(i) => raster.start_intensity_in(band, pos, cull, i, alpha, ops, place),
        #[allow(unreachable_patterns)]
        _ => Ok(Start::Wide),
    }
}

impl<const L: usize, const STEPS: u32, const TABLE: usize> super::MeshPass<'_, L, STEPS, TABLE> {
    /// Whether [`super::MeshPass::draw`] shades `prim`, of a Phong mesh,
    /// with Gouraud ([`super::Skips::phong_to_gouraud`]); `false` for the
    /// other methods, and in builds without the `specialize`, `gouraud`
    /// or `phong` feature.
    pub fn shades_as_gouraud(&self, prim: &Primitive) -> bool {
        #[cfg(all(feature = "phong", feature = "gouraud", feature = "specialize"))]
        if let (Method::Phong, Shading::Phong(piece)) = (self.draw.method, &prim.shading) {
            if self.options.skips.phong_to_gouraud
                && super::swap::worth_a_swap(prim, self.subpixel_bits)
            {
                return super::swap::gouraud_instead(&self.shader, self.kernel, piece).is_some();
            }
        }
        let _ = prim;
        false
    }
}
