//! Strip rendering with each triangle set up once a frame.
//!
//! [`MeshPass::draw_band_binned`] sets a triangle up again in every band
//! it crosses: in 1-row bands, as many times as it has rows.
//! [`MeshPass::draw_band_active`] sets each primitive up once, in the band
//! where its triangle's first row lies (from the [`RowSpan`]s of
//! [`MeshPass::bin`]), for that band's rows and every row below, draws the
//! band's rows, and keeps the walk paused in an [`ActiveList`]; each later
//! band resumes the walks it holds. Vertices are projected and lit once a
//! frame too, when their triangle arrives.
//!
//! The frame is the same, bit for bit: each primitive covers the samples
//! with the values of its one-shot draw ([`crate::raster::Paused`]), and
//! every band draws its primitives in the mesh's order (the list is kept
//! in that order), so even the order-dependent pixel operations (no depth
//! test, ties of the test) give the full frame's pixels.
//!
//! A primitive that cannot be paused is drawn as
//! [`MeshPass::draw_band_binned`] draws it, and its triangle is taken up
//! again in the next band: when the list is full, or when its planes need
//! 64-bit steppers, or for Phong shading (whose walks are not paused). So a
//! list of any size draws the right frame; a list as large as the most
//! primitives a row crosses sets each one up once. [`ActiveList::peak`]
//! says how many were held.
//!
//! ```
//! use fixel::camera::{look_at, Projection};
//! use fixel::fixed::types::{I16F16, I2F30, I32F32};
//! use fixel::light::{Light, Lights, Material, Viewer};
//! use fixel::mesh::Mesh;
//! use fixel::pipeline::{draw_mesh, ActiveList, Camera, MeshDraw, MeshPass, Method, RowSpan};
//! use fixel::target::band::Band;
//! use fixel::{geom::Affine, Cull, Fast, Frame, Rasterizer, Rgba, RgbaZ, Target};
//!
//! let v32 = |x: f32, y: f32, z: f32| [x, y, z].map(I32F32::from_num);
//! let v16 = |x: f32, y: f32, z: f32| [x, y, z].map(I16F16::from_num);
//! let positions = [v16(-1.0, -1.0, 0.0), v16(1.0, -1.0, 0.0), v16(0.0, 1.0, 0.0), v16(0.0, -0.5, 0.5)];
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
//! let raster = Rasterizer::<Fast, 4>::new();
//! let mut frame = Frame::<32, 24>::new(Rgba::BLACK);
//! draw_mesh(&raster, &mut frame, &camera, &lights, &draw).unwrap();
//!
//! // Once a frame: bin the triangles, empty the list; then the bands, top
//! // to bottom.
//! let pass = MeshPass::new(&raster, &camera, &lights, &draw, 32, 24).unwrap();
//! let mut bins = [RowSpan::EMPTY; 2];
//! pass.bin(&mut bins).unwrap();
//! let mut active = ActiveList::<Fast, 4>::new();
//! let mut storage = [RgbaZ::default(); 32 * 2];
//! let mut set_up = 0;
//! for y0 in (0..24).step_by(2) {
//!     let mut band = Band::new(&mut storage, 32, 24, y0, 2).unwrap();
//!     band.clear(Rgba::BLACK);
//!     set_up += pass.draw_band_active(&raster, &mut band, &mut bins, &mut active, None).unwrap().set_up;
//!     for y in band.rows() {
//!         assert_eq!(band.row(y), Some(frame.row(y)));
//!     }
//! }
//! assert_eq!(set_up, 2); // each triangle set up once
//! assert!(active.is_empty() && active.peak() == 2);
//! ```

use super::shade::start_primitive;
use super::strip::BandStats;
use super::VertexSlot;
use super::{Cached, Corners, DrawError, DrawStats, MeshPass, Primitive, RowSpan, Uncached};
use crate::raster::{Interpolation, Paused, Rasterizer, Started};
use crate::target::band::{Band, RowWindow};

/// A paused primitive and the mesh triangle it belongs to.
#[derive(Clone, Copy, Debug)]
struct Entry<M: Interpolation> {
    triangle: usize,
    paused: Paused<M>,
}

/// The primitives of a frame drawn in bands whose rows go on below the band
/// drawn last, set up once and paused ([`MeshPass::draw_band_active`]): at
/// most `N`, in `1..=256`.
///
/// Each entry takes 150 to 240 bytes (the exact mode's steppers are the
/// larger); `core::mem::size_of` gives the list's size for a mode and `N`.
/// One list serves one mesh pass at a time: empty it with
/// [`ActiveList::clear`] before the first band of each frame.
#[derive(Clone, Debug)]
pub struct ActiveList<M: Interpolation, const N: usize> {
    slots: [Option<Entry<M>>; N],
    /// The held slots in mesh order: `len` slot numbers from `ring[head]`,
    /// wrapping around.
    ring: [u8; N],
    head: usize,
    len: usize,
    /// The most entries held at once since the last clear.
    peak: usize,
}

impl<M: Interpolation, const N: usize> ActiveList<M, N> {
    const VALID: () = assert!(N >= 1 && N <= 256, "an active list holds 1..=256 entries");

    /// An empty list.
    ///
    /// `N` outside `1..=256` does not compile:
    ///
    /// ```compile_fail,E0080
    /// let _ = fixel::pipeline::ActiveList::<fixel::Exact, 0>::new();
    /// ```
    pub const fn new() -> Self {
        let () = Self::VALID;
        Self {
            slots: [const { None }; N],
            ring: [0; N],
            head: 0,
            len: 0,
            peak: 0,
        }
    }

    /// Empties the list, for the first band of a frame.
    pub fn clear(&mut self) {
        self.slots.fill(None);
        self.head = 0;
        self.len = 0;
        self.peak = 0;
    }

    /// The primitives held.
    pub const fn len(&self) -> usize {
        self.len
    }

    /// Whether none are held: after a frame's last band, always.
    pub const fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The most primitives held at once since the last [`ActiveList::clear`]:
    /// `N` when the list was full at some band (some primitives were then set
    /// up again in later bands).
    pub const fn peak(&self) -> usize {
        self.peak
    }

    /// Ring position `i` from the head, wrapped.
    fn at(&self, i: usize) -> usize {
        let p = self.head + i;
        if p >= N {
            p - N
        } else {
            p
        }
    }

    /// Appends `paused` of `triangle` at the end; `false` (and nothing
    /// kept) when the list is full.
    fn push(&mut self, triangle: usize, paused: Paused<M>) -> bool {
        if self.len >= N {
            return false;
        }
        // Fewer than N held: a slot is free.
        let Some(free) = self.slots.iter().position(Option::is_none) else {
            return false;
        };
        self.slots[free] = Some(Entry { triangle, paused });
        let end = self.at(self.len);
        // free < N <= 256.
        self.ring[end] = free as u8;
        self.len += 1;
        self.peak = self.peak.max(self.len);
        true
    }

    /// Drops the entries of `triangle` at the end of the list.
    fn drop_last_of(&mut self, triangle: usize) {
        while self.len > 0 {
            let last = usize::from(self.ring[self.at(self.len - 1)]);
            match self.slots.get(last) {
                Some(Some(e)) if e.triangle == triangle => {
                    self.slots[last] = None;
                    self.len -= 1;
                }
                _ => break,
            }
        }
    }

    /// Resumes into `band`, in order, the first of the `old` entries (those
    /// held before this band, at the head) whose triangles come before
    /// `triangle` in the mesh; those with rows left go to the end.
    fn resume_before(&mut self, triangle: usize, band: &mut Band<'_>, old: &mut usize) {
        while *old > 0 {
            let slot = usize::from(self.ring[self.head]);
            let Some(Some(entry)) = self.slots.get_mut(slot) else {
                return;
            };
            if entry.triangle >= triangle {
                return;
            }
            let done = entry.paused.resume(band);
            *old -= 1;
            self.head = self.at(1);
            self.len -= 1;
            if done {
                self.slots[slot] = None;
            } else {
                let end = self.at(self.len);
                self.ring[end] = slot as u8;
                self.len += 1;
            }
        }
    }
}

impl<M: Interpolation, const N: usize> Default for ActiveList<M, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const L: usize, const STEPS: u32, const TABLE: usize> MeshPass<'_, L, STEPS, TABLE> {
    /// Draws the pass's primitives into `band`, setting each up once a
    /// frame: the triangles whose first row (in `bins`, from
    /// [`MeshPass::bin`] of this pass) lies in the band are projected, lit
    /// and set up for the band's rows and those below, and paused in
    /// `active`; the primitives `active` holds from earlier bands go on
    /// where they stopped.
    ///
    /// Once a frame, before its first band: [`MeshPass::bin`] into `bins`
    /// and [`ActiveList::clear`]. Then every band of the frame, top to
    /// bottom, each starting at the row after the last one's, with the same
    /// `bins` and `active` (both change: a triangle that could not be
    /// paused is moved to the next band in `bins`). With `Some(cache)`
    /// ([`MeshPass::clear_cache`] once a frame too) a vertex shared by
    /// triangles arriving in different bands is projected and lit once.
    ///
    /// Returns the statistics of the triangles taken up in this band
    /// ([`BandStats::frame`]) and the primitives set up
    /// ([`BandStats::set_up`]); the frame's statistics are those of
    /// [`MeshPass::bin`].
    ///
    /// # Errors
    ///
    /// [`DrawError::BinsTooSmall`], [`DrawError::CacheTooSmall`]; else as
    /// [`MeshPass::draw_band`].
    pub fn draw_band_active<M, const S: u32, const N: usize>(
        &self,
        raster: &Rasterizer<M, S>,
        band: &mut Band<'_>,
        bins: &mut [RowSpan],
        active: &mut ActiveList<M, N>,
        cache: Option<&mut [VertexSlot]>,
    ) -> Result<BandStats, DrawError>
    where
        M: Interpolation,
    {
        let n = self.draw.mesh.indices().len();
        let bins = bins
            .get_mut(..n)
            .ok_or(DrawError::BinsTooSmall { needed: n })?;
        match cache {
            Some(cache) => {
                let slots = self.slots(cache)?;
                self.band_active(raster, band, bins, active, &mut Cached(slots))
            }
            None => self.band_active(raster, band, bins, active, &mut Uncached(None)),
        }
    }

    /// [`MeshPass::draw_band_active`] with the vertices from `corners`.
    fn band_active<M, const S: u32, const N: usize>(
        &self,
        raster: &Rasterizer<M, S>,
        band: &mut Band<'_>,
        bins: &mut [RowSpan],
        active: &mut ActiveList<M, N>,
        corners: &mut impl Corners<L, STEPS, TABLE>,
    ) -> Result<BandStats, DrawError>
    where
        M: Interpolation,
    {
        let window = band.row_range();
        let mut stats = BandStats::default();
        let mut old = active.len();
        for (k, bin) in bins.iter_mut().enumerate() {
            active.resume_before(k, band, &mut old);
            if !bin.starts_in(window) {
                continue;
            }
            // Whether a primitive of the triangle could not be paused: its
            // pieces are then drawn in this band alone, and the triangle is
            // taken up again in the next.
            let mut again = false;
            let mut set_up = 0;
            let visit = |prim: &Primitive| {
                set_up += 1;
                if again {
                    return self.draw(raster, &mut *band, prim);
                }
                let started = start_primitive(
                    raster,
                    &mut *band,
                    prim,
                    self.draw,
                    &self.shader,
                    &self.options,
                )?;
                Ok(match started {
                    Started::Culled => false,
                    Started::Done => true,
                    Started::Paused(paused) => {
                        if !active.push(k, paused) {
                            again = true;
                            active.drop_last_of(k);
                        }
                        true
                    }
                    Started::Wide => {
                        again = true;
                        active.drop_last_of(k);
                        self.draw(raster, &mut *band, prim)?
                    }
                })
            };
            let frame = self.run_range(corners, k..k + 1, |_| false, |_, _| true, visit)?;
            add(&mut stats.frame, &frame);
            stats.set_up += set_up;
            if again {
                *bin = bin.below(window.1);
            }
        }
        active.resume_before(usize::MAX, band, &mut old);
        Ok(stats)
    }
}

/// Adds `b`'s counts to `a`'s.
fn add(a: &mut DrawStats, b: &DrawStats) {
    a.triangles += b.triangles;
    a.rejected += b.rejected;
    a.clipped += b.clipped;
    a.culled += b.culled;
    a.drawn += b.drawn;
}
