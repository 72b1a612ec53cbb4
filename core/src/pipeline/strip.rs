//! Strip rendering of meshes: a frame drawn one [`Band`] of rows at a time.
//!
//! For each band the mesh goes through the pass ([`MeshPass`]) as for a full
//! frame, with the full frame's size (so every primitive is snapped, clipped
//! and culled exactly as in the full frame); only the primitives whose
//! snapped rows of samples meet the band's rows reach the rasterizer, the
//! others are dropped before triangle setup (and, when they need no
//! clipping, before their vertices are lit), and the rasterizer clips the
//! rest to the band's rows. The bands of a frame, put together, are the full
//! frame bit for bit (see [`crate::target::band`]).
//!
//! # Memory and cost
//!
//! A band costs `6 x width x band_height` bytes: 320 x 16 is 30,720 bytes,
//! against 460,800 for the full 320 x 240 frame. The price is time:
//!
//! - Without a vertex cache ([`MeshPass::draw_band`] with `None`, or
//!   [`draw_band`] with `None`), every band redoes the vertex and primitive
//!   stages for the whole mesh: `bands x` the full frame's projections
//!   (lighting only for the triangles that meet the band), and no RAM
//!   beyond the band. Right for few bands, or when RAM is the limit.
//! - With a cache of one [`VertexSlot`] a mesh vertex (16 bytes
//!   each) kept between the bands ([`MeshPass::draw_band`] with `Some`,
//!   cleared once a frame by [`MeshPass::clear_cache`]), each vertex is
//!   transformed and lit once a frame, when the first band that needs it
//!   asks; later bands only re-run the per-triangle primitive stage (bounds
//!   test, culling on the cached snapped positions) for the mesh.
//! - A cache of fewer slots, `2^k` of them used, holds vertex `i` in slot
//!   `i mod 2^k` until another vertex needs that slot: the same frame, bit
//!   for bit (a vertex computed again is computed by the same functions),
//!   for a fraction of the RAM. Triangles that share vertices and come close
//!   together in the mesh (a tessellated surface's, row by row) find them
//!   still there: on the reference sphere (482 vertices) drawn in 1-row
//!   bands with [`MeshPass::draw_band_active`], 64 slots shared with
//!   [`MeshPass::first_rows`] make 675 projections a frame, against 4,248
//!   without a cache.
//!
//! Either way the pixel work is the full frame's: a primitive spanning
//! several bands has its setup repeated per band, but each sample is visited
//! once. Screen-space triangles need nothing of this module:
//! [`Rasterizer::draw`](crate::Rasterizer::draw) takes a band directly.
//!
//! ```
//! use fixel::camera::{look_at, Projection};
//! use fixel::fixed::types::{I16F16, I2F30, I32F32};
//! use fixel::light::{Light, Lights, Material, Viewer};
//! use fixel::mesh::Mesh;
//! use fixel::pipeline::{draw_mesh, Camera, MeshDraw, MeshPass, Method, VertexSlot};
//! use fixel::target::band::Band;
//! use fixel::{geom::Affine, Cull, Exact, Frame, Rasterizer, Rgba, RgbaZ, Target};
//!
//! let v32 = |x: f32, y: f32, z: f32| [x, y, z].map(I32F32::from_num);
//! let v16 = |x: f32, y: f32, z: f32| [x, y, z].map(I16F16::from_num);
//! let positions = [v16(-1.0, -1.0, 0.0), v16(1.0, -1.0, 0.0), v16(0.0, 1.0, 0.0)];
//! let normals = [[I2F30::ZERO, I2F30::ZERO, I2F30::ONE]; 3];
//! let mesh = Mesh::new(&positions, Some(&normals), &[[0, 1, 2]]).unwrap();
//! let camera = Camera {
//!     view: look_at(v32(0.0, 0.0, 4.0), v32(0.0, 0.0, 0.0), v32(0.0, 1.0, 0.0)).unwrap(),
//!     projection: Projection::Perspective {
//!         focal: I32F32::from_num(2.414_213_5),
//!         near: I32F32::ONE,
//!         far: I32F32::from_num(10),
//!     },
//! };
//! let white = [I16F16::ONE; 3];
//! let light = Light::Directional { direction: v32(0.0, 0.0, -1.0), color: white };
//! let lights = Lights::<1>::new(white, &[light], Viewer::Infinite, &camera.view).unwrap();
//! let red = [I16F16::ONE, I16F16::ZERO, I16F16::ZERO];
//! let material = Material {
//!     ka: I16F16::from_num(0.1), kd: I16F16::from_num(0.8), ks: I16F16::ZERO, n: 1,
//!     ambient_color: red, diffuse_color: red, specular_color: white, alpha: 255,
//! };
//! let draw = MeshDraw { mesh, model: Affine::IDENTITY, material, method: Method::Gouraud, cull: Cull::Back };
//! let raster = Rasterizer::<Exact, 4>::new();
//! let mut frame = Frame::<32, 24>::new(Rgba::BLACK);
//! draw_mesh(&raster, &mut frame, &camera, &lights, &draw).unwrap();
//!
//! // Bands of 8 rows, 32 x 8 x 6 = 1,536 bytes, the vertices lit once a frame.
//! let pass = MeshPass::new(&raster, &camera, &lights, &draw, 32, 24).unwrap();
//! let mut cache = [VertexSlot::EMPTY; 3];
//! pass.clear_cache(&mut cache).unwrap();
//! let mut storage = [RgbaZ::default(); 32 * 8];
//! for y0 in (0..24).step_by(8) {
//!     let mut band = Band::new(&mut storage, 32, 24, y0, 8).unwrap();
//!     band.clear(Rgba::BLACK);
//!     pass.draw_band(&raster, &mut band, Some(&mut cache)).unwrap();
//!     for y in band.rows() {
//!         assert_eq!(band.row(y), Some(frame.row(y)));
//!     }
//! }
//! ```

use fixed::types::I16F16;

use super::corner::area2;
use super::{
    Camera, DrawError, DrawStats, MeshDraw, MeshPass, Primitive, RowSpan, Uncached, VertexSlot,
};
use crate::light::Lights;
use crate::raster::{Interpolation, Position, Rasterizer};
use crate::target::band::{Band, RowWindow};

/// What drawing a mesh into one band did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BandStats {
    /// The mesh's statistics, those of the full frame: a primitive that
    /// misses the band is counted as drawn when the rasterizer would have
    /// kept it (kept but off the target), as culled otherwise.
    pub frame: DrawStats,
    /// Primitives whose rows meet the band's, handed to triangle setup.
    pub set_up: usize,
    /// Triangles taken up again in the next band because a primitive of
    /// theirs could not be paused ([`MeshPass::draw_band_active`]; zero
    /// for the other banded draws).
    pub again: usize,
}

/// The rows of samples the snapped triangle `positions` (on the grid of
/// `2^-s` pixel, `s` in `4..=8`) can cover: `(first, last)`, inclusive,
/// in frame rows, possibly negative or past the frame; `first > last` when
/// no sample row lies within its vertical extent.
///
/// These are the rows of the rasterizer's bounding box before it is clipped
/// to the target: row `j` is sampled at `j + 1/2`, and the rows are those
/// whose centers lie between the lowest and the highest snapped vertex.
pub fn sample_rows(positions: &[Position; 3], s: u32) -> (i32, i32) {
    let s = s.clamp(4, 8);
    // The rasterizer's snap: round to nearest, ties up; below 2^23 units.
    let snap = |v: I16F16| {
        let shift = 16 - s;
        ((i64::from(v.to_bits()) + (1 << (shift - 1))) >> shift) as i32
    };
    let ys = positions.map(|p| snap(p.y));
    let lo = ys.iter().copied().min().unwrap_or(0);
    let hi = ys.iter().copied().max().unwrap_or(0);
    let half = 1 << (s - 1);
    // The first center at or below lo, the last at or above hi: below 2^24.
    ((lo - half + (1 << s) - 1) >> s, (hi - half) >> s)
}

/// Whether the rows of the snapped triangle `positions` meet the window
/// `(first, end)`.
fn touches(positions: &[Position; 3], window: (u16, u16), s: u32) -> bool {
    RowSpan::of(positions, s).meets(window)
}

impl<const L: usize, const STEPS: u32, const TABLE: usize> MeshPass<'_, L, STEPS, TABLE> {
    /// [`MeshPass::for_each_cached`] without clearing `cache`: vertices
    /// left in it by earlier calls of this same pass are used as they are.
    ///
    /// Call [`MeshPass::clear_cache`] before the first call of a frame: a
    /// slot filled by another pass (another mesh, camera, light or target
    /// size) would be used as if it were this one's. `cache` may have fewer
    /// slots than the mesh has vertices ([`VertexSlot`]): the same
    /// primitives, some vertices computed again.
    ///
    /// # Errors
    ///
    /// [`DrawError::CacheTooSmall`] when `cache` has no slot and the mesh
    /// has vertices; else as [`MeshPass::for_each`].
    pub fn for_each_reusing(
        &self,
        cache: &mut [VertexSlot],
        visit: impl FnMut(&Primitive) -> Result<bool, DrawError>,
    ) -> Result<DrawStats, DrawError> {
        self.run(&mut self.cached(cache)?, |_| false, |_, _| true, visit)
    }

    /// Empties every slot of `cache`, for [`MeshPass::for_each_reusing`]
    /// and the band paths ([`MeshPass::draw_band`], ...): one slot a mesh
    /// vertex, or fewer ([`VertexSlot`]).
    ///
    /// # Errors
    ///
    /// [`DrawError::CacheTooSmall`] when `cache` has no slot and the mesh
    /// has vertices.
    pub fn clear_cache(&self, cache: &mut [VertexSlot]) -> Result<(), DrawError> {
        self.cached(cache)?;
        VertexSlot::clear(cache);
        Ok(())
    }

    /// Draws the pass's primitives that meet `band`'s rows into it; the
    /// others are dropped before triangle setup, and those that need no
    /// clipping before their vertices are lit.
    ///
    /// The pass must have been made for the band's frame size (the
    /// rasterizer refuses another size only when it exceeds the guard band,
    /// so a wrong size draws a wrong picture). With `Some(cache)` the
    /// vertices come from the cache and are kept there for the next band:
    /// clear it with [`MeshPass::clear_cache`] once a frame, before the
    /// first band. With `None` every vertex is transformed and lit again for
    /// each triangle that uses it.
    ///
    /// # Errors
    ///
    /// As [`MeshPass::for_each_reusing`] (with a cache) or
    /// [`MeshPass::for_each`] (without).
    pub fn draw_band<M, const S: u32>(
        &self,
        raster: &Rasterizer<M, S>,
        band: &mut Band<'_>,
        cache: Option<&mut [VertexSlot]>,
    ) -> Result<BandStats, DrawError>
    where
        M: Interpolation,
    {
        self.draw_band_skipping(raster, band, cache, |_| false)
    }

    /// Draws `prim` into `band` when its rows meet the band's (counting it
    /// in `set_up`); otherwise answers what the rasterizer would for a kept
    /// primitive off the target (culled or of zero area, or kept) without
    /// setting it up.
    pub(super) fn draw_in_band<M, const S: u32>(
        &self,
        raster: &Rasterizer<M, S>,
        band: &mut Band<'_>,
        prim: &Primitive,
        set_up: &mut usize,
    ) -> Result<bool, DrawError>
    where
        M: Interpolation,
    {
        if touches(&prim.positions, band.row_range(), S) {
            *set_up += 1;
            self.draw(raster, band, prim)
        } else {
            let d = area2(&prim.positions, S);
            Ok(d != 0 && !self.draw.cull.drops_area(d))
        }
    }

    /// [`MeshPass::draw_band`] passing over the triangles `skip` names.
    pub(super) fn draw_band_skipping<M, const S: u32>(
        &self,
        raster: &Rasterizer<M, S>,
        band: &mut Band<'_>,
        cache: Option<&mut [VertexSlot]>,
        skip: impl Fn(usize) -> bool,
    ) -> Result<BandStats, DrawError>
    where
        M: Interpolation,
    {
        let window = band.row_range();
        let mut set_up = 0;
        // Triangles that need no clipping were tested before lighting
        // (`wanted` below); the pieces of clipped ones are tested here.
        let visit = |prim: &Primitive| self.draw_in_band(raster, &mut *band, prim, &mut set_up);
        let wanted = |_, positions: &[Position; 3]| touches(positions, window, S);
        let frame = match cache {
            Some(cache) => self.run(&mut self.cached(cache)?, skip, wanted, visit)?,
            None => self.run(&mut Uncached(None), skip, wanted, visit)?,
        };
        Ok(BandStats {
            frame,
            set_up,
            again: 0,
        })
    }
}

/// Draws one mesh into one band of its frame: [`MeshPass::new`] for the
/// band's frame size, then [`MeshPass::draw_band`].
///
/// With `Some(cache)` the cache is cleared first, so vertex work is shared
/// between the triangles of this band only; to share it between the bands
/// of a frame, keep the [`MeshPass`] and call [`MeshPass::draw_band`].
///
/// # Errors
///
/// As [`MeshPass::new`] and [`MeshPass::draw_band`].
pub fn draw_band<M, const S: u32, const L: usize>(
    raster: &Rasterizer<M, S>,
    band: &mut Band<'_>,
    camera: &Camera,
    lights: &Lights<L>,
    draw: &MeshDraw<'_>,
    cache: Option<&mut [VertexSlot]>,
) -> Result<BandStats, DrawError>
where
    M: Interpolation,
{
    let (width, height) = band.frame_size();
    let pass = MeshPass::new(raster, camera, lights, draw, width, height)?;
    match cache {
        Some(cache) => {
            pass.clear_cache(cache)?;
            pass.draw_band(raster, band, Some(cache))
        }
        None => pass.draw_band(raster, band, None),
    }
}
