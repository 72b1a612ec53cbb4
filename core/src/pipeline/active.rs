//! Strip rendering with each triangle set up once a frame.
//!
//! [`MeshPass::draw_band_binned`] sets a triangle up again in every band
//! it crosses: in 1-row bands, as many times as it has rows.
//! [`MeshPass::draw_band_active`] sets each primitive up once, in the band
//! where its triangle's first row lies (from [`MeshPass::first_rows`], 1
//! or 2 bytes a triangle, [`super::FirstRow`]), for that band's rows and
//! every row below, draws the band's rows, and keeps the walk paused in an
//! [`ActiveList`]; each later band resumes the walks it holds. Vertices
//! are projected and lit once a frame too, when their triangle arrives.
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
//! use fixel::pipeline::{draw_mesh, ActiveList, ActiveSlot, Camera, MeshDraw, MeshPass, Method};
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
//! // Once a frame: the triangles' first rows, the list emptied (a new list
//! // is empty); then the bands, top to bottom.
//! let pass = MeshPass::new(&raster, &camera, &lights, &draw, 32, 24).unwrap();
//! let mut firsts = [0u8; 2]; // a u8 a triangle: frames of up to 254 rows
//! pass.first_rows(&mut firsts, None).unwrap();
//! let mut slots = [ActiveSlot::<Fast>::EMPTY; 4];
//! let mut active = ActiveList::new(&mut slots);
//! let mut storage = [RgbaZ::default(); 32 * 2];
//! let mut set_up = 0;
//! for y0 in (0..24).step_by(2) {
//!     let mut band = Band::new(&mut storage, 32, 24, y0, 2).unwrap();
//!     band.clear(Rgba::BLACK);
//!     set_up += pass.draw_band_active(&raster, &mut band, &mut firsts, &mut active, None).unwrap().set_up;
//!     for y in band.rows() {
//!         assert_eq!(band.row(y), Some(frame.row(y)));
//!     }
//! }
//! assert_eq!(set_up, 2); // each triangle set up once
//! assert!(active.is_empty() && active.peak() == 2);
//! ```

use super::shade::start_primitive;
use super::strip::{sample_rows, BandStats};
use super::VertexSlot;
use super::{Corners, DrawError, DrawStats, FirstRow, MeshPass, Primitive};
use crate::raster::{Interpolation, Paused, Rasterizer, Start};
use crate::target::band::{Band, RowWindow};

/// No slot: the end of a chain.
const NIL: u16 = u16::MAX;

/// Runs of triangles the arrival scan summarizes ([`ActiveList`]'s
/// `pending`): a band scans only the runs where a triangle arrives.
const BLOCKS: usize = 32;

/// Slots of the vertex cache [`MeshPass::draw_band_active`] and
/// [`MeshPass::first_rows`] keep on their stack when given none (64
/// bytes): most triangles find their other corners there.
pub const BAND_CACHE: usize = 4;

/// One entry of an [`ActiveList`]'s storage: a paused primitive or none,
/// the mesh triangle it belongs to, and the next slot of its chain (the
/// held entries in mesh order, or the free slots). A primitive is set up
/// straight into the first free slot, and the slot is linked in when it
/// pauses.
#[derive(Clone, Copy, Debug)]
pub struct ActiveSlot<M: Interpolation> {
    paused: Option<Paused<M>>,
    triangle: usize,
    next: u16,
}

impl<M: Interpolation> ActiveSlot<M> {
    /// A slot holding nothing, to fill the storage with.
    pub const EMPTY: Self = Self {
        paused: None,
        triangle: 0,
        next: NIL,
    };
}

/// The primitives of a frame drawn in bands whose rows go on below the band
/// drawn last, set up once and paused ([`MeshPass::draw_band_active`]), in
/// caller storage: one [`ActiveSlot`] a primitive held at once (at most
/// 65,535 are used). It also keeps, for the bands still to come, which runs
/// of the mesh's triangles have some still to arrive, so that a band looks
/// only at those runs' first rows.
///
/// A slot takes 204 bytes in the exact mode on a 32-bit target, fewer in
/// the fast mode, whose steppers are smaller
/// (`core::mem::size_of::<ActiveSlot<M>>()` gives it). One list serves one
/// mesh pass at a time: empty it with [`ActiveList::clear`] before the first
/// band of each frame.
#[derive(Debug)]
pub struct ActiveList<'s, M: Interpolation> {
    slots: &'s mut [ActiveSlot<M>],
    /// The first held slot; the chain through `next` holds them in mesh
    /// order.
    head: u16,
    /// The first free slot, the others chained after it.
    free: u16,
    len: usize,
    /// The most entries held at once since the last clear.
    peak: usize,
    /// The arrival scan's summary of the first rows: for each of
    /// [`BLOCKS`] runs of consecutive triangles, the lowest of their first
    /// rows from the next band's first row on (`u16::MAX` for none), 0
    /// when not known yet (the run is scanned).
    pending: [u16; BLOCKS],
}

impl<'s, M: Interpolation> ActiveList<'s, M> {
    /// An empty list in `slots` (their contents do not matter).
    pub fn new(slots: &'s mut [ActiveSlot<M>]) -> Self {
        let mut list = Self {
            slots,
            head: NIL,
            free: NIL,
            len: 0,
            peak: 0,
            pending: [0; BLOCKS],
        };
        list.clear();
        list
    }

    /// Empties the list, for the first band of a frame.
    pub fn clear(&mut self) {
        // Slots past u16::MAX - 1 are left out of the free chain.
        let n = self.slots.len().min(usize::from(NIL));
        for (i, slot) in self.slots.iter_mut().enumerate().take(n) {
            slot.paused = None;
            // i + 1 <= n <= NIL: the last one ends the chain.
            slot.next = if i + 1 < n { (i + 1) as u16 } else { NIL };
        }
        self.head = NIL;
        self.free = if n > 0 { 0 } else { NIL };
        self.len = 0;
        self.peak = 0;
        self.pending = [0; BLOCKS];
    }

    /// The primitives held.
    pub const fn len(&self) -> usize {
        self.len
    }

    /// Whether none are held: after a frame's last band, always.
    pub const fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The most primitives held at once since the last
    /// [`ActiveList::clear`]: the number of slots when the list was full at
    /// some band (some primitives were then set up again in later bands).
    pub const fn peak(&self) -> usize {
        self.peak
    }

    /// The slot after `at` in its chain (`NIL` for none), or the head for
    /// `at == NIL`.
    fn next_of(&self, at: u16) -> u16 {
        if at == NIL {
            self.head
        } else {
            self.slots.get(usize::from(at)).map_or(NIL, |s| s.next)
        }
    }

    /// Makes `to` the slot after `at` (the head for `at == NIL`).
    fn link(&mut self, at: u16, to: u16) {
        if at == NIL {
            self.head = to;
        } else if let Some(s) = self.slots.get_mut(usize::from(at)) {
            s.next = to;
        }
    }

    /// Where the next primitive is set up: the first free slot's, `None`
    /// when every slot is taken.
    fn vacant(&mut self) -> Option<&mut Option<Paused<M>>> {
        self.slots
            .get_mut(usize::from(self.free))
            .map(|s| &mut s.paused)
    }

    /// Holds the primitive of `triangle` set up in the slot of
    /// [`ActiveList::vacant`] after the slot `at` (first for `NIL`), and
    /// returns that slot (`NIL` when there is none, which `vacant` said).
    fn hold_after(&mut self, at: u16, triangle: usize) -> u16 {
        let (free, next) = (self.free, self.next_of(at));
        let Some(slot) = self.slots.get_mut(usize::from(free)) else {
            return NIL;
        };
        self.free = slot.next;
        slot.triangle = triangle;
        slot.next = next;
        self.link(at, free);
        self.len += 1;
        self.peak = self.peak.max(self.len);
        free
    }

    /// Frees the slot after `at` (the head for `NIL`), which must be held.
    fn remove_after(&mut self, at: u16) {
        let gone = self.next_of(at);
        let Some(slot) = self.slots.get_mut(usize::from(gone)) else {
            return;
        };
        let next = slot.next;
        slot.paused = None;
        slot.next = self.free;
        self.free = gone;
        self.link(at, next);
        self.len -= 1;
    }
}

/// Where a band is in an [`ActiveList`]: the entries before `cur` have been
/// resumed (the last of them, or the last inserted, is `prev`), those from
/// `cur` on were held before the band and wait.
#[derive(Clone, Copy, Debug)]
struct Cursor {
    prev: u16,
    cur: u16,
}

impl<M: Interpolation> ActiveList<'_, M> {
    /// Resumes into `band`, in order, the waiting entries whose triangles
    /// come before `triangle` in the mesh; those done are freed.
    fn resume_before(&mut self, triangle: usize, band: &mut Band<'_>, at: &mut Cursor) {
        while let Some(slot) = self.slots.get_mut(usize::from(at.cur)) {
            if slot.triangle >= triangle {
                return;
            }
            let Some(paused) = slot.paused.as_mut() else {
                return;
            };
            let done = paused.resume(band);
            let next = slot.next;
            if done {
                self.remove_after(at.prev);
            } else {
                at.prev = at.cur;
            }
            at.cur = next;
        }
    }
}

impl<const L: usize, const STEPS: u32, const TABLE: usize> MeshPass<'_, L, STEPS, TABLE> {
    /// Draws the pass's primitives into `band`, setting each up once a
    /// frame: the triangles whose first row (in `firsts`, from
    /// [`MeshPass::first_rows`] of this pass) lies in the band are
    /// projected, lit and set up for the band's rows and those below, and
    /// paused in `active`; the primitives `active` holds from earlier bands
    /// go on where they stopped.
    ///
    /// Once a frame, before its first band: [`MeshPass::first_rows`] into
    /// `firsts` and [`ActiveList::clear`]. Then every band of the frame, top
    /// to bottom, each starting at the row after the last one's, with the
    /// same `firsts` and `active` (both change: a triangle that could not be
    /// paused is moved to the next band in `firsts`). With `Some(cache)`
    /// ([`MeshPass::clear_cache`] once a frame too, the cache
    /// [`MeshPass::first_rows`] filled) a vertex shared by triangles
    /// arriving in different bands is projected and lit once while the
    /// cache keeps it (any number of slots from one, [`VertexSlot`]); with
    /// `None` the band has a cache of its own of [`BAND_CACHE`] slots (on
    /// its stack, emptied at every call).
    ///
    /// Returns the statistics of the triangles taken up in this band
    /// ([`BandStats::frame`]) and the primitives set up
    /// ([`BandStats::set_up`]); the frame's statistics are those of
    /// [`MeshPass::first_rows`].
    ///
    /// # Errors
    ///
    /// [`DrawError::BinsTooSmall`] when `firsts` has fewer entries than the
    /// mesh has triangles, [`DrawError::CacheTooSmall`],
    /// [`DrawError::RowsTooMany`] for a frame whose rows `F` does not hold;
    /// else as [`MeshPass::draw_band`].
    pub fn draw_band_active<M, F, const S: u32>(
        &self,
        raster: &Rasterizer<M, S>,
        band: &mut Band<'_>,
        firsts: &mut [F],
        active: &mut ActiveList<'_, M>,
        cache: Option<&mut [VertexSlot]>,
    ) -> Result<BandStats, DrawError>
    where
        M: Interpolation,
        F: FirstRow,
    {
        self.first_rows_fit::<F>()?;
        let n = self.draw.mesh.indices().len();
        let firsts = firsts
            .get_mut(..n)
            .ok_or(DrawError::BinsTooSmall { needed: n })?;
        match cache {
            Some(cache) => self.band_active(raster, band, firsts, active, &mut self.cached(cache)?),
            None => {
                self.with_own_cache(|cached| self.band_active(raster, band, firsts, active, cached))
            }
        }
    }

    /// [`MeshPass::draw_band_active`] with the vertices from `corners`.
    fn band_active<M, F: FirstRow, const S: u32>(
        &self,
        raster: &Rasterizer<M, S>,
        band: &mut Band<'_>,
        firsts: &mut [F],
        active: &mut ActiveList<'_, M>,
        corners: &mut impl Corners<L, STEPS, TABLE>,
    ) -> Result<BandStats, DrawError>
    where
        M: Interpolation,
    {
        let window = band.row_range();
        let mut stats = BandStats::default();
        let mut at = Cursor {
            prev: NIL,
            cur: active.head,
        };
        let mut arrivals = Arrivals::new(firsts.len());
        while let Some(k) = arrivals.next(firsts, &mut active.pending, window) {
            // The waiting entries of the triangles before this one first, so
            // that the band draws in mesh order.
            active.resume_before(k, band, &mut at);
            let Some(first) = firsts.get_mut(k) else {
                break;
            };
            // Whether a primitive of the triangle could not be paused: its
            // pieces are then drawn in this band alone, and the triangle is
            // taken up again in the next.
            let mut again = false;
            let mut set_up = 0;
            // The last row any of its primitives can cover.
            let mut last = i32::MIN;
            // The entry before the triangle's first piece.
            let before = at.prev;
            let visit = |prim: &Primitive| {
                last = last.max(sample_rows(&prim.positions, S).1);
                if again || !prim.is_pausable() {
                    again = true;
                    return self.draw_in_band(raster, &mut *band, prim, &mut set_up);
                }
                // Set up in the first free slot, where it stays if it
                // pauses; with every slot taken, drawn in this band alone.
                let Some(vacant) = active.vacant() else {
                    again = true;
                    return self.draw_in_band(raster, &mut *band, prim, &mut set_up);
                };
                let started = start_primitive(
                    raster,
                    &mut *band,
                    prim,
                    self.draw,
                    &self.shader,
                    &self.options,
                    vacant,
                )?;
                let kept = match started {
                    Start::Wide => {
                        again = true;
                        return self.draw_in_band(raster, &mut *band, prim, &mut set_up);
                    }
                    Start::Culled => false,
                    Start::Done => true,
                    Start::Paused => {
                        at.prev = active.hold_after(at.prev, k);
                        true
                    }
                };
                set_up += 1;
                Ok(kept)
            };
            let frame = self.run_range(corners, k..k + 1, |_| false, |_, _| true, visit)?;
            add(&mut stats.frame, &frame);
            stats.set_up += set_up;
            if again {
                // Its pieces held so far go too: the next band takes the
                // whole triangle up again.
                while active.next_of(before) != at.cur {
                    active.remove_after(before);
                }
                at.prev = before;
                // The next band's first row, if the triangle has rows there
                // (the frame's height after the last band: never again).
                if last >= i32::from(window.1) {
                    stats.again += 1;
                    // At most the frame's height, which F holds.
                    *first = F::of(window.1);
                }
            }
        }
        active.resume_before(usize::MAX, band, &mut at);
        Ok(stats)
    }
}

/// A band's scan for the triangles arriving in it, in mesh order, run by
/// run ([`BLOCKS`] runs of `run` triangles, the last one shorter).
struct Arrivals {
    run: usize,
    /// The runs that hold triangles: `ceil(n / run)`, at most [`BLOCKS`].
    runs: usize,
    /// The run being scanned.
    block: usize,
    /// The next triangle to look at in it.
    from: usize,
    /// The lowest first row at or after the band's end among the run's
    /// triangles looked at so far (`u16::MAX` for none): its `pending`
    /// entry once the run is scanned to its end.
    later: u16,
}

impl Arrivals {
    /// The scan of a frame of `n` triangles, from the first.
    fn new(n: usize) -> Self {
        let run = n.div_ceil(BLOCKS).max(1);
        Self {
            run,
            runs: n.div_ceil(run).min(BLOCKS),
            block: 0,
            from: 0,
            later: u16::MAX,
        }
    }

    /// The next triangle whose first row (in `firsts`) lies in `window`.
    /// A run whose `pending` entry (the lowest first row at or after the
    /// band's) lies past the window is passed over unscanned; one scanned
    /// to its end gets its entry for the next band, once its arrivals are
    /// taken up (a triangle moved to the next band's first row counts).
    fn next<F: FirstRow>(
        &mut self,
        firsts: &[F],
        pending: &mut [u16; BLOCKS],
        window: (u16, u16),
    ) -> Option<usize> {
        let n = firsts.len();
        // The runs with no arrival in this band passed over in a loop of
        // locals.
        let mut block = self.block;
        while block < self.runs {
            let Some(p) = pending.get_mut(block) else {
                break;
            };
            if *p >= window.1 {
                block += 1;
                continue;
            }
            let lo = block * self.run;
            let hi = (lo + self.run).min(n);
            let start = if self.from > lo {
                // On in this run past the arrival taken last, whose
                // first row the band may have moved to the next band's
                // (the only entry it changes).
                if let Some(f) = firsts.get(self.from - 1).map(|f| f.get()) {
                    if f >= window.1 {
                        self.later = self.later.min(f);
                    }
                }
                self.from
            } else {
                self.later = u16::MAX;
                lo
            };
            if let Some(k) = next_arrival(firsts, start, hi, window, &mut self.later) {
                self.block = block;
                self.from = k + 1;
                return Some(k);
            }
            *p = self.later;
            block += 1;
        }
        self.block = block;
        None
    }
}

/// The first triangle from `from` on, before `to`, whose first row lies in
/// `window` (`first .. end`): the band's arrivals, found by one comparison
/// a triangle; `later` lowered to each first row at or after `end` passed
/// on the way (one scan of the run for both). Never inlined: the scan has
/// the registers to itself.
#[inline(never)]
fn next_arrival<F: FirstRow>(
    firsts: &[F],
    from: usize,
    to: usize,
    window: (u16, u16),
    later: &mut u16,
) -> Option<usize> {
    let rows = window.1.wrapping_sub(window.0);
    let mut low = *later;
    let mut found = None;
    for (j, f) in firsts.get(from..to).unwrap_or(&[]).iter().enumerate() {
        let f = f.get();
        // f - first wraps past `rows` for every f below `first`.
        if f.wrapping_sub(window.0) < rows {
            found = Some(from + j);
            break;
        }
        if f >= window.1 {
            low = low.min(f);
        }
    }
    *later = low;
    found
}

/// Adds `b`'s counts to `a`'s.
fn add(a: &mut DrawStats, b: &DrawStats) {
    a.triangles += b.triangles;
    a.rejected += b.rejected;
    a.clipped += b.clipped;
    a.culled += b.culled;
    a.drawn += b.drawn;
}
