//! Mesh vertices after projection: the planes each lies outside of, its
//! snapped screen position and, once needed, its Gouraud intensity; and
//! the cache that keeps them for the triangles sharing a vertex.

use fixed::types::I16F16;

use super::clip::{distance, Plane};
use super::screen::snap;
use super::screen_map::Snapped;
use super::vertex::ClipVertex;
use crate::num::mul_i32;
use crate::raster::{Biased, Position};

/// Outcode bits 0..=5: outside `x >= -w`, `x <= w`, `y >= -w`, `y <= w`,
/// `z >= -w` (the near plane), `z <= w`.
pub(crate) const VIEW_MASK: u16 = 0x3f;
/// Outside the near plane.
pub(crate) const NEAR_BIT: u16 = 1 << 4;
/// Bits 6..=9: outside a guard-band plane (x min, x max, y min, y max).
pub(crate) const GUARD_SHIFT: u32 = 6;
/// Not snapped (it lies outside a clipping plane, or could not be).
pub(crate) const UNSNAPPED: u16 = 1 << 10;
/// A triangle with any of these bits at a vertex needs clipping.
pub(crate) const CLIP_MASK: u16 = NEAR_BIT | (0xf << GUARD_SHIFT) | UNSNAPPED;
/// The outcode's bits, [`VIEW_MASK`] and [`CLIP_MASK`].
const OUT_MASK: u16 = VIEW_MASK | CLIP_MASK;
/// Flag: `rgb` holds the vertex's Gouraud intensity.
const LIT: u16 = 1 << 14;
/// Flag: the slot holds a vertex. Clear in an empty slot, so that an
/// empty slot is all zero bits (a static cache of them lies in `.bss`, not
/// in flash).
const FILLED: u16 = 1 << 15;

/// A mesh vertex through projection, and its Gouraud intensity once it
/// is needed: 14 bytes. Everything else a vertex has (its clip-space and
/// view-space positions, its view-space normal) is recomputed from the
/// mesh vertex by the paths that need it (clipping, flat faces, Phong),
/// the same deterministic functions of the same inputs, so the same bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Corner {
    /// The snapped position relative to the target's centre pixel corner
    /// `((W / 2) 2^s, (H / 2) 2^s)`, in subpixel units; meaningful when
    /// `out & CLIP_MASK == 0`. A vertex inside the guard band's four planes
    /// snaps to `-2^14..2^14` units from the centre (see [`Corner::set`]),
    /// half the range of an `i16`.
    x: i16,
    y: i16,
    /// The snapped depth.
    z: u16,
    /// The outcode (bits 0..=10), [`LIT`] and [`FILLED`].
    out: u16,
    /// Gouraud: the intensities R, G, B in 8.8, clipped and biased for
    /// the rasterizer, when `out & LIT`.
    rgb: Biased,
}

/// The outcode of clip-space `c`: the bits of the planes it lies outside.
fn outcode(c: &[i64; 4], guard: &[Plane; 4]) -> u16 {
    let [x, y, z, w] = *c;
    let view = [
        sum_negative(x, w),
        diff_negative(w, x),
        sum_negative(y, w),
        diff_negative(w, y),
        sum_negative(z, w),
        diff_negative(w, z),
    ];
    let mut out = 0;
    for (k, outside) in view.into_iter().enumerate() {
        out |= u16::from(outside) << k;
    }
    // Inside the four side planes (|x| <= w, |y| <= w, so w >= 0), a plane
    // `p0 x + p1 y + p3 w` with `p3 >= |p0| + |p1|` is at least
    // `(p3 - |p0| - |p1|) w >= 0`: inside. The guard band's planes are so
    // whenever the target lies inside the band (all but the largest
    // targets), and their products are skipped.
    let sides_inside = out & 0xf == 0;
    if sides_inside
        && guard
            .iter()
            .all(|p| p[2] == 0 && p[3] >= p[0].abs() + p[1].abs())
    {
        return out;
    }
    for (k, p) in guard.iter().enumerate() {
        out |= u16::from(distance(p, c) < 0) << (GUARD_SHIFT + k as u32);
    }
    out
}

/// Whether `a + b < 0`, exactly: a sum that overflows has the sign of both.
fn sum_negative(a: i64, b: i64) -> bool {
    match a.overflowing_add(b) {
        (s, false) => s < 0,
        (_, true) => a < 0,
    }
}

/// Whether `a - b < 0`, exactly: a difference that overflows has the sign
/// of `a`.
fn diff_negative(a: i64, b: i64) -> bool {
    match a.overflowing_sub(b) {
        (s, false) => s < 0,
        (_, true) => a < 0,
    }
}

/// The target's centre pixel corner, `(side / 2) 2^s` subpixel units (below
/// `2^23`).
fn centre(side: u16, s: u32) -> i32 {
    i32::from(side / 2) << s
}

impl Corner {
    /// An empty cache slot.
    pub const EMPTY: Self = Self {
        x: 0,
        y: 0,
        z: 0,
        out: 0,
        rgb: Biased::NONE,
    };

    /// Makes this `v` with its outcode and, when it needs no clipping, its
    /// snapped position on a `width x height` target with `s` subpixel
    /// bits (the 64-bit path), field by field where it lies (a cache slot:
    /// a 14-byte, 2-aligned copy is a byte loop on the M0).
    ///
    /// Why the position fits an `i16` from the centre: with no guard-band
    /// bit set, `XL <= X <= XH` holds for the exact `X = K (x / w + 1)`,
    /// `XL = C - 2^14`, `XH = C + 2^14 - 1` (`C` the centre, the planes of
    /// [`super::clip::guard_band_planes`]); [`snap`] is within `2^-15` units
    /// of the exact `X` before rounding to nearest, so the snapped `X` is an
    /// integer in `XL..=XH`, and `X - C` in `-2^14..2^14`: the rasterizer's
    /// guard band (`GUARD` of `raster/snap.rs`), in an `i16` with a factor
    /// two to spare. The conversion is checked all the same: a position
    /// that did not fit would be marked unsnapped and clipped.
    pub fn set(&mut self, v: &ClipVertex, guard: &[Plane; 4], width: u16, height: u16, s: u32) {
        let c = self;
        (c.x, c.y, c.z) = (0, 0, 0);
        c.out = outcode(&v.clip, guard) | FILLED;
        c.rgb = Biased::NONE;
        if c.out & CLIP_MASK == 0 {
            // Grid values: the I16F16 bits are whole subpixel units, `2^(16
            // - s)` each, below 2^31.
            let rel = |p: I16F16, side: u16| {
                i16::try_from((p.to_bits() >> (16 - s)) - centre(side, s)).ok()
            };
            match snap(&v.clip, width, height, s) {
                Some(p) => match (rel(p.x, width), rel(p.y, height)) {
                    (Some(x), Some(y)) => (c.x, c.y, c.z) = (x, y, p.z),
                    _ => c.out |= UNSNAPPED,
                },
                None => c.out |= UNSNAPPED,
            }
        }
    }

    /// Makes this the corner [`ScreenMap::snap`](super::screen_map::ScreenMap::snap)
    /// found, in place as [`Corner::set`].
    pub fn set_snapped(&mut self, s: &Snapped) {
        let c = self;
        (c.x, c.y, c.z, c.out) = (s.x, s.y, s.z, s.out | FILLED);
        c.rgb = Biased::NONE;
    }

    /// Whether the slot holds no vertex.
    pub fn is_empty(&self) -> bool {
        self.out & FILLED == 0
    }

    /// The outcode.
    pub fn out(&self) -> u16 {
        self.out & OUT_MASK
    }

    /// The snapped position on the `width x height` target with `s`
    /// subpixel bits, as [`snap`] made it; meaningful when
    /// `out() & CLIP_MASK == 0`.
    #[cfg(test)]
    pub fn position(&self, width: u16, height: u16, s: u32) -> Position {
        grid_position([self.x, self.y], self.z, width, height, s)
    }

    /// The snapped position relative to the target's centre, in subpixel
    /// units, `[x, y]`: its position ([`grid_position`]) less the centre, in
    /// `-2^14..2^14` (zero for a corner that needs clipping).
    pub fn grid(&self) -> [i16; 2] {
        [self.x, self.y]
    }

    /// The snapped depth, meaningful as the position is.
    pub fn z(&self) -> u16 {
        self.z
    }

    /// The Gouraud intensity, if computed.
    pub fn rgb(&self) -> Option<Biased> {
        (self.out & LIT != 0).then_some(self.rgb)
    }

    /// Keeps the Gouraud intensity `rgb`.
    pub fn set_rgb(&mut self, rgb: Biased) {
        self.rgb = rgb;
        self.out |= LIT;
    }
}

/// The position of the grid point `[x, y]` (relative to the centre of the
/// `width x height` target, [`Corner::grid`]) at depth `z`, with `s`
/// subpixel bits.
#[inline]
fn grid_position([x, y]: [i16; 2], z: u16, width: u16, height: u16, s: u32) -> Position {
    // Below 2^14 + 2^23 units, times 2^(16 - s) <= 2^12: below 2^31.
    let bits = |v: i16, side: u16| I16F16::from_bits((i32::from(v) + centre(side, s)) << (16 - s));
    Position::new(bits(x, width), bits(y, height), z)
}

/// A triangle's three corners on the grid ([`Corner::grid`]) and their
/// depths: made into [`Position`]s only for a triangle that is not culled
/// (most of a closed mesh's triangles are), and 18 bytes to hand on
/// instead of 36.
#[derive(Clone, Copy, Debug)]
pub(crate) struct GridCorners {
    pub grid: [[i16; 2]; 3],
    pub z: [u16; 3],
}

impl GridCorners {
    /// The corners' positions on the `width x height` target with `s`
    /// subpixel bits ([`grid_position`]).
    #[inline(always)]
    pub fn positions(&self, width: u16, height: u16, s: u32) -> [Position; 3] {
        let at = |k: usize| grid_position(self.grid[k], self.z[k], width, height, s);
        [at(0), at(1), at(2)]
    }

    /// Twice their signed area ([`area2_grid`]).
    pub fn area2(&self) -> i32 {
        area2_grid(&self.grid)
    }
}

/// [`area2`] of three corners from their snapped positions relative to
/// the target's centre (`Corner::grid`): the same integer, without the
/// positions. Each coordinate of a corner lies in `-2^14..2^14` (see
/// [`Corner::set`] and [`ScreenMap::snap`](super::screen_map::ScreenMap::snap);
/// zero for one that needs clipping), so each difference is below `2^15`
/// in magnitude, each product below `2^30` and their difference below
/// `2^31`: an `i32`, two `MULS` on the M0.
pub(crate) fn area2_grid(p: &[[i16; 2]; 3]) -> i32 {
    let d = |k: usize, i: usize| i32::from(p[k][i]) - i32::from(p[0][i]);
    d(1, 0) * d(2, 1) - d(1, 1) * d(2, 0)
}

/// Twice the signed area of snapped positions on the grid of `2^-s` pixel,
/// in subpixel units squared: positive when clockwise on screen (y down),
/// the rasterizer's sign.
pub(crate) fn area2(p: &[Position; 3], s: u32) -> i64 {
    // Positions inside the guard band are below 2^15 subpixel units from
    // the target's centre (and below 2^16 from its corner): each difference
    // is below 2^17, each product below 2^34 (`i32 x i32 -> i64`, a third
    // of an `i64` product on the M0).
    let g = |v: I16F16| v.to_bits() >> (16 - s);
    let (ax, ay) = (g(p[0].x), g(p[0].y));
    mul_i32(g(p[1].x) - ax, g(p[2].y) - ay) - mul_i32(g(p[1].y) - ay, g(p[2].x) - ax)
}

/// A cache entry for one mesh vertex, for
/// [`MeshPass::for_each_cached`](super::MeshPass::for_each_cached) and
/// the band paths: each vertex shared by several triangles is transformed,
/// projected and lit once while it stays in the cache. 16 bytes an entry:
/// the snapped position and depth, the outcode, the Gouraud intensity and
/// the vertex's index (a cache of fewer slots than the mesh has vertices
/// holds each vertex in one slot, in turn with others); what clipping, flat
/// faces and Phong need besides is recomputed from the mesh vertex.
///
/// The whole-frame paths ([`MeshPass::for_each_cached`](super::MeshPass::for_each_cached),
/// [`draw_mesh_cached`](super::draw_mesh_cached)) take one slot a mesh
/// vertex. The others ([`MeshPass::for_each_reusing`](super::MeshPass::for_each_reusing),
/// the band paths and [`MeshPass::first_rows`](super::MeshPass::first_rows))
/// take any number from one up: with fewer slots than vertices, `2^k` of
/// them used, vertex `i` lives in slot `i mod 2^k` until another vertex
/// needs it. The frame is the same, bit for bit (a vertex computed again
/// is computed by the same functions), for a fraction of the RAM, and the
/// triangles that share vertices and come close together in the mesh (a
/// tessellated surface's, row by row) find them still there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VertexSlot {
    pub(crate) corner: Corner,
    /// The mesh vertex held, unless the corner is empty.
    pub(crate) vertex: u16,
}

impl VertexSlot {
    /// An empty slot: all zero bits, so that an array of them in a
    /// `static` is zero-initialized (`.bss`, no flash).
    pub const EMPTY: Self = Self {
        corner: Corner::EMPTY,
        vertex: 0,
    };

    /// Empties every slot of `slots`: the corner's marker alone is
    /// written (a slot is filled whole before it is read), where storing
    /// [`VertexSlot::EMPTY`] is a 16-byte copy a slot (a call of `memcpy`
    /// on the M0).
    pub(crate) fn clear(slots: &mut [VertexSlot]) {
        for s in slots {
            s.corner.out = 0;
        }
    }

    /// Whether the slot holds mesh vertex `i`.
    pub(crate) fn holds(&self, i: usize) -> bool {
        usize::from(self.vertex) == i && !self.corner.is_empty()
    }
}

// 16 bytes on every target: eight `u16`-sized fields, no pointer or
// `usize` (the firmware's thumbv6m build checks it too).
const _: () = assert!(core::mem::size_of::<VertexSlot>() == 16);

impl Default for VertexSlot {
    fn default() -> Self {
        Self::EMPTY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An empty slot is all zero bits (a static cache of them needs no
    /// flash), holds no vertex, and one filled and cleared again is empty.
    #[test]
    fn empty_slots_are_zero_bits() {
        let e = VertexSlot::EMPTY;
        let c = e.corner;
        assert_eq!(
            (c.x, c.y, c.z, c.out, c.rgb, e.vertex),
            (0, 0, 0, 0, Biased::NONE, 0)
        );
        assert!(!e.holds(0));
        let mut slots = [e; 2];
        slots[1].corner.set_snapped(&Snapped {
            out: 0,
            x: 3,
            y: -4,
            z: 7,
        });
        assert!(slots[1].holds(0) && !slots[0].holds(0));
        assert_eq!(slots[1].corner.out(), 0);
        VertexSlot::clear(&mut slots);
        assert!(!slots[1].holds(0));
    }

    #[test]
    fn signs_of_sums_and_differences_are_exact() {
        let values = [
            i64::MIN,
            i64::MIN + 1,
            -(1 << 40),
            -1,
            0,
            1,
            1 << 40,
            i64::MAX - 1,
            i64::MAX,
        ];
        for a in values {
            for b in values {
                let (wa, wb) = (i128::from(a), i128::from(b));
                assert_eq!(sum_negative(a, b), wa + wb < 0, "{a} + {b}");
                assert_eq!(diff_negative(a, b), wa - wb < 0, "{a} - {b}");
            }
        }
    }

    /// The guard-band planes are skipped only where they could not have set
    /// a bit: the outcode equals the one of every plane tested, for
    /// vertices on and around the view's side planes and the band's.
    #[test]
    fn skipped_guard_planes_change_no_outcode() {
        for (w, h, s) in [
            (320, 240, 4),
            (2048, 2048, 4),
            (2047, 1, 4),
            (128, 64, 8),
            (512, 512, 8),
        ] {
            let guard = super::super::clip::guard_band_planes(w, h, s);
            let full = |c: &[i64; 4]| {
                let mut out = outcode(c, &[[0, 0, 0, 1]; 4]) & VIEW_MASK;
                for (k, p) in guard.iter().enumerate() {
                    out |= u16::from(super::super::clip::distance(p, c) < 0)
                        << (GUARD_SHIFT + k as u32);
                }
                out
            };
            let one = 1i64 << 32;
            for wk in [1, 3, 1 << 10] {
                let w4 = wk * one;
                for xs in [
                    -w4 - 1,
                    -w4,
                    -w4 + 1,
                    0,
                    w4 - 1,
                    w4,
                    w4 + 1,
                    9 * w4,
                    -9 * w4,
                ] {
                    for ys in [-w4 - 1, -w4, 0, w4, w4 + 1, 40 * w4] {
                        let c = [xs, ys, 0, w4];
                        assert_eq!(outcode(&c, &guard), full(&c), "{w}x{h} s={s} {c:?}");
                    }
                }
            }
        }
    }

    /// The area from the corners is the positions' area, at the ends of
    /// the corners' range (the extremes of the products), on targets of
    /// every parity and subpixel count.
    #[test]
    fn corner_areas_are_position_areas() {
        let ends = [
            -(1 << 14),
            -(1 << 14) + 1,
            -1,
            0,
            1,
            (1 << 14) - 2,
            (1 << 14) - 1,
        ];
        let mut rng = crate::test_rng::Rng(0x5851_f42d_4c95_7f2d);
        for (w, h, s) in [(320, 240, 4), (2047, 1, 4), (127, 64, 8), (1, 1, 0)] {
            for _ in 0..20_000 {
                let mut c = [Corner::EMPTY; 3];
                for c in &mut c {
                    let mut pick = || {
                        let r = rng.next();
                        if r % 3 == 0 {
                            ends[(r >> 8) as usize % ends.len()]
                        } else {
                            (r >> 8) as i16 >> 1
                        }
                    };
                    (c.x, c.y) = (pick(), pick());
                }
                let grid = c.map(|c| c.grid());
                let pos = c.map(|c| c.position(w, h, s));
                assert_eq!(
                    i64::from(area2_grid(&grid)),
                    area2(&pos, s),
                    "{grid:?} {w}x{h} s={s}"
                );
            }
        }
    }

    #[test]
    fn a_slot_is_16_bytes() {
        assert_eq!(core::mem::size_of::<VertexSlot>(), 16);
    }
}
