//! Binning a mesh's triangles by rows once a frame, for strip rendering in
//! little RAM.
//!
//! Without a vertex cache, [`MeshPass::draw_band`] projects every triangle
//! of the mesh for every band: a 320 x 240 frame in 4-row bands projects the
//! mesh 60 times. [`MeshPass::bin`] projects it once and keeps, for each
//! triangle, the rows of samples it can cover ([`RowSpan`], 4 bytes a
//! triangle: 3,840 bytes for the 960 triangles of the reference sphere,
//! against 16 bytes a vertex, 7,712 for its 482 vertices, for a whole vertex
//! cache);
//! [`MeshPass::draw_band_binned`] then visits only the triangles whose rows
//! meet the band, so each triangle is projected once more for each band it
//! crosses, and the others cost one comparison.
//!
//! The frame is the same, bit for bit: a triangle is passed over only when
//! none of its samples lie in the band's rows, which
//! [`MeshPass::draw_band`] would have dropped before setup too.
//!
//! ```
//! use fixel::camera::{look_at, Projection};
//! use fixel::fixed::types::{I16F16, I2F30, I32F32};
//! use fixel::light::{Light, Lights, Material, Viewer};
//! use fixel::mesh::Mesh;
//! use fixel::pipeline::{draw_mesh, Camera, MeshDraw, MeshPass, Method, RowSpan};
//! use fixel::target::band::Band;
//! use fixel::{geom::Affine, Cull, Exact, Frame, Rasterizer, Rgba, RgbaZ, Target};
//!
//! let v32 = |x: f32, y: f32, z: f32| [x, y, z].map(I32F32::from_num);
//! let v16 = |x: f32, y: f32, z: f32| [x, y, z].map(I16F16::from_num);
//! let positions = [v16(-1.0, -1.0, 0.0), v16(1.0, -1.0, 0.0), v16(0.0, 1.0, 0.0), v16(0.0, -0.5, 0.0)];
//! let normals = [[I2F30::ZERO, I2F30::ZERO, I2F30::ONE]; 4];
//! let mesh = Mesh::new(&positions, Some(&normals), &[[0, 1, 2], [0, 1, 3]]).unwrap();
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
//! let material = Material {
//!     ka: I16F16::from_num(0.1), kd: I16F16::from_num(0.8), ks: I16F16::ZERO, n: 1,
//!     ambient_color: white, diffuse_color: white, specular_color: white, alpha: 255,
//! };
//! let draw = MeshDraw { mesh, model: Affine::IDENTITY, material, method: Method::Gouraud, cull: Cull::None };
//! let raster = Rasterizer::<Exact, 4>::new();
//! let mut frame = Frame::<32, 24>::new(Rgba::BLACK);
//! draw_mesh(&raster, &mut frame, &camera, &lights, &draw).unwrap();
//!
//! // One pass bins the two triangles by rows; each band then visits its own.
//! let pass = MeshPass::new(&raster, &camera, &lights, &draw, 32, 24).unwrap();
//! let mut bins = [RowSpan::EMPTY; 2];
//! pass.bin(&mut bins).unwrap();
//! assert!(bins[1].rows().unwrap().0 > bins[0].rows().unwrap().0); // the lower one starts lower
//! let mut storage = [RgbaZ::default(); 32 * 4];
//! for y0 in (0..24).step_by(4) {
//!     let mut band = Band::new(&mut storage, 32, 24, y0, 4).unwrap();
//!     band.clear(Rgba::BLACK);
//!     pass.draw_band_binned(&raster, &mut band, &bins, None).unwrap();
//!     for y in band.rows() {
//!         assert_eq!(band.row(y), Some(frame.row(y)));
//!     }
//! }
//! ```

use core::cell::Cell;

use super::corner::area2;
use super::strip::{sample_rows, BandStats};
use super::{Corners, DrawError, DrawStats, FirstRow, MeshPass, Uncached, VertexSlot};
use crate::raster::{Interpolation, Position, Rasterizer};
use crate::target::band::{Band, RowWindow};

/// The rows of samples a triangle can cover in its frame, `first..=last`
/// (frame rows, clipped to `0..=65535`), or none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RowSpan {
    first: u16,
    last: u16,
}

impl RowSpan {
    /// No rows: a triangle that is rejected, culled or between two rows of
    /// samples.
    pub const EMPTY: Self = Self { first: 1, last: 0 };

    /// The rows the snapped triangle `positions` can cover on the grid of
    /// `2^-s` pixel ([`sample_rows`]), those above row 0 dropped.
    pub fn of(positions: &[Position; 3], s: u32) -> Self {
        let (first, last) = sample_rows(positions, s);
        if first > last || last < 0 || first > i32::from(u16::MAX) {
            return Self::EMPTY;
        }
        // Both clamped into 0..=65535 first, so the casts are lossless.
        Self {
            first: first.clamp(0, i32::from(u16::MAX)) as u16,
            last: last.clamp(0, i32::from(u16::MAX)) as u16,
        }
    }

    /// Whether there are no rows.
    pub const fn is_empty(self) -> bool {
        self.first > self.last
    }

    /// The first and last row, inclusive, unless there are none.
    pub const fn rows(self) -> Option<(u16, u16)> {
        if self.is_empty() {
            None
        } else {
            Some((self.first, self.last))
        }
    }

    /// The rows of both.
    pub fn union(self, other: Self) -> Self {
        match (self.is_empty(), other.is_empty()) {
            (true, _) => other,
            (_, true) => self,
            _ => Self {
                first: self.first.min(other.first),
                last: self.last.max(other.last),
            },
        }
    }

    /// Whether any of the rows lies in the window `(first, end)` (`end`
    /// excluded).
    pub const fn meets(self, window: (u16, u16)) -> bool {
        !self.is_empty() && self.first < window.1 && self.last >= window.0
    }
}

impl<const L: usize, const STEPS: u32, const TABLE: usize> MeshPass<'_, L, STEPS, TABLE> {
    /// Projects every triangle once and writes into `bins` (one entry a
    /// triangle; more are left alone) the rows of samples it can cover:
    /// [`RowSpan::EMPTY`] for a triangle rejected or culled, the union of
    /// its pieces' rows for one clipped against the near plane or the guard
    /// band. Only clipped triangles are lit (clipping interpolates their
    /// vertices); nothing is drawn.
    ///
    /// Returns the frame's statistics, as [`MeshPass::for_each`] would
    /// count them with a `visit` that keeps every primitive the rasterizer
    /// would keep.
    ///
    /// # Errors
    ///
    /// [`DrawError::BinsTooSmall`] when `bins` has fewer entries than the
    /// mesh has triangles; [`DrawError::OutOfRange`] as
    /// [`MeshPass::for_each`] (the bins of the triangles from it on are
    /// empty).
    pub fn bin(&self, bins: &mut [RowSpan]) -> Result<DrawStats, DrawError> {
        let cells = self.bin_cells(bins, RowSpan::EMPTY)?;
        self.bin_into(cells, RowSpan::union, &mut Uncached(None))
    }

    /// [`MeshPass::bin`] keeping each triangle's first row alone, what
    /// [`MeshPass::draw_band_active`] reads, in a [`FirstRow`] word: 2
    /// bytes a triangle (`u16`, `u16::MAX` for none), or one (`u8`, for a
    /// frame of at most 254 rows): 1,920 or 960 bytes for the 960 triangles
    /// of the reference sphere.
    ///
    /// With `Some(cache)` the vertices are projected into the cache the
    /// bands then read (clear it with [`MeshPass::clear_cache`] first, once
    /// a frame): a vertex shared by triangles close together in the mesh is
    /// projected once, and the bands find it there. Any number of slots
    /// from one up ([`VertexSlot`]); with `None`, a cache of
    /// [`BAND_CACHE`](super::BAND_CACHE) slots on the stack.
    ///
    /// # Errors
    ///
    /// As [`MeshPass::bin`], [`DrawError::CacheTooSmall`] for an empty
    /// cache, and [`DrawError::RowsTooMany`] for a frame whose rows `F`
    /// does not hold.
    pub fn first_rows<F: FirstRow>(
        &self,
        firsts: &mut [F],
        cache: Option<&mut [VertexSlot]>,
    ) -> Result<DrawStats, DrawError> {
        self.first_rows_fit::<F>()?;
        let first = |f: F, span: RowSpan| span.rows().map_or(f, |(a, _)| F::of(f.get().min(a)));
        let cells = self.bin_cells(firsts, F::NONE)?;
        match cache {
            Some(cache) => self.bin_into(cells, first, &mut self.cached(cache)?),
            None => self.with_own_cache(|cached| self.bin_into(cells, first, cached)),
        }
    }

    /// `Err(`[`DrawError::RowsTooMany`]`)` when `F` does not hold this
    /// pass's rows.
    pub(super) fn first_rows_fit<F: FirstRow>(&self) -> Result<(), DrawError> {
        if super::first_row::holds::<F>(self.height) {
            Ok(())
        } else {
            Err(DrawError::RowsTooMany {
                height: self.height,
            })
        }
    }

    /// The first entry of `out` for every mesh triangle, set to `empty`, as
    /// cells for the bin pass.
    fn bin_cells<'b, T: Copy>(
        &self,
        out: &'b mut [T],
        empty: T,
    ) -> Result<&'b [Cell<T>], DrawError> {
        let n = self.draw.mesh.indices().len();
        let out = out
            .get_mut(..n)
            .ok_or(DrawError::BinsTooSmall { needed: n })?;
        out.fill(empty);
        Ok(Cell::from_mut(out).as_slice_of_cells())
    }

    /// The bin pass: `out[k]` becomes `merge(out[k], rows)` for the rows of
    /// each primitive of triangle `k` the rasterizer would keep, the
    /// vertices from `corners`.
    fn bin_into<T: Copy>(
        &self,
        out: &[Cell<T>],
        merge: impl Fn(T, RowSpan) -> T,
        corners: &mut impl Corners<L, STEPS, TABLE>,
    ) -> Result<DrawStats, DrawError> {
        let set = |k: usize, span: RowSpan| {
            if let Some(bin) = out.get(k) {
                bin.set(merge(bin.get(), span));
            }
        };
        let s = self.subpixel_bits;
        let cull = self.draw.cull;
        let wanted = |k, positions: &[Position; 3]| {
            set(k, RowSpan::of(positions, s));
            false
        };
        let visit = |prim: &super::Primitive| {
            let d = area2(&prim.positions, s);
            let kept = d != 0 && !cull.drops_area(d);
            if kept {
                set(prim.triangle, RowSpan::of(&prim.positions, s));
            }
            Ok(kept)
        };
        self.run(corners, |_| false, wanted, visit)
    }

    /// [`MeshPass::draw_band`] over the triangles whose `bins` (from
    /// [`MeshPass::bin`] of this pass) meet the band's rows; the others are
    /// passed over before they are projected. The band is the same as
    /// [`MeshPass::draw_band`]'s, bit for bit; the statistics count only the
    /// triangles visited.
    ///
    /// # Errors
    ///
    /// [`DrawError::BinsTooSmall`] when `bins` has fewer entries than the
    /// mesh has triangles; else as [`MeshPass::draw_band`].
    pub fn draw_band_binned<M, const S: u32>(
        &self,
        raster: &Rasterizer<M, S>,
        band: &mut Band<'_>,
        bins: &[RowSpan],
        cache: Option<&mut [VertexSlot]>,
    ) -> Result<BandStats, DrawError>
    where
        M: Interpolation,
    {
        let n = self.draw.mesh.indices().len();
        let bins = bins.get(..n).ok_or(DrawError::BinsTooSmall { needed: n })?;
        let window = band.row_range();
        let skip = |k: usize| !bins.get(k).is_some_and(|b| b.meets(window));
        self.draw_band_skipping(raster, band, cache, skip)
    }
}
