//! The scene the firmware draws, and its checksum.
//!
//! This file uses nothing but `core` and `fixel`, so the same source runs on
//! the microcontroller (`main.rs` declares it as a module) and on the host
//! (`host-tests/tests/firmware_checksum.rs` includes it with `#[path]`): one
//! scene, one checksum, every platform.
//!
//! The scene: a 32 x 24 frame, about forty seeded random triangles
//! (arbitrary `I16F16` positions reaching past every side of the frame, so
//! the scissor clips, random depths and colors), flat and Gouraud in turn,
//! plus a few chosen ones: a quad of two triangles sharing an edge through
//! sample centers (the top-left rule decides those samples), a zero-area
//! triangle, and a triangle outside the guard band, which must be rejected.

use fixel::fixed::types::I16F16;
use fixel::{
    Exact, Fast, Frame, Interpolation, Rasterizer, Rgba, RgbaZ, ScreenVertex, Shading, Target,
};

/// Width of the scene's frame in pixels.
pub const WIDTH: usize = 32;
/// Height of the scene's frame in pixels.
pub const HEIGHT: usize = 24;
/// The frame the scene is drawn into: 32 x 24 x 6 = 4,608 bytes.
pub type SceneFrame = Frame<WIDTH, HEIGHT>;

/// Background of the cleared frame.
pub const BACKGROUND: Rgba = Rgba::new(16, 32, 48, 255);

/// Seeded random triangles in the scene.
pub const RANDOM_TRIANGLES: u32 = 40;

/// Triangles the rasterizer must reject (outside the guard band).
pub const EXPECTED_REJECTED: u32 = 1;

/// FNV-1a of the frame drawn in [`Exact`] mode: its value is fixed by the
/// design contract alone (correctly rounded interpolation).
pub const EXPECTED_EXACT: u32 = 0x873e_7705;

/// FNV-1a of the frame drawn in [`Fast`] mode: fixed by the fast mode's
/// fixed-point formats, the same on every platform. On this small frame the
/// fast mode's error stays so far below half a unit that it rounds every
/// value as the exact mode does, so the two frames are identical.
pub const EXPECTED_FAST: u32 = 0x873e_7705;

/// FNV-1a, 32 bits: offset basis 2166136261, prime 16777619.
#[derive(Clone, Copy, Debug)]
pub struct Fnv1a(u32);

impl Fnv1a {
    /// The hash of no bytes.
    pub const fn new() -> Self {
        Self(0x811c_9dc5)
    }

    /// Feeds one byte.
    pub fn byte(&mut self, b: u8) {
        self.0 = (self.0 ^ u32::from(b)).wrapping_mul(0x0100_0193);
    }

    /// Feeds every pixel of `frame`, row after row, as R, G, B, A and Z
    /// (little-endian): 6 bytes a pixel.
    ///
    /// Never inlined (nor [`Fnv1a::pixels`]): `scripts/budget.sh` takes the
    /// hash's instructions out of a frame's count by these functions.
    #[inline(never)]
    pub fn frame<T: Target + ?Sized>(&mut self, frame: &T) {
        for y in 0..frame.height() {
            self.pixels(frame.row(y));
        }
    }

    /// Feeds `pixels` in order as R, G, B, A and Z (little-endian): a row
    /// of a frame or of a band.
    #[inline(never)]
    pub fn pixels(&mut self, pixels: &[RgbaZ]) {
        for p in pixels {
            for b in p.color.to_array() {
                self.byte(b);
            }
            for b in p.z.to_le_bytes() {
                self.byte(b);
            }
        }
    }

    /// The hash so far.
    pub const fn value(self) -> u32 {
        self.0
    }
}

impl Default for Fnv1a {
    fn default() -> Self {
        Self::new()
    }
}

/// xorshift32 (Marsaglia), seeded: the same numbers on every platform.
struct XorShift32(u32);

impl XorShift32 {
    fn next(&mut self) -> u32 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        self.0 = x;
        x
    }

    /// A position in `lo..lo + span` pixels at the full `I16F16` resolution.
    ///
    /// Scaled by a widening multiply rather than reduced with `%`: a
    /// Cortex-M0 has no divider, and the scene's instruction count should be
    /// the rasterizer's.
    fn coord(&mut self, lo: i32, span: u32) -> I16F16 {
        // span <= 64 pixels: the offset is below span << 16 <= 2^22, and
        // the sum stays far inside i32.
        let offset = (u64::from(self.next()) * u64::from(span << 16)) >> 32;
        I16F16::from_bits((lo << 16) + offset as i32)
    }

    fn color(&mut self) -> Rgba {
        Rgba::from_array(self.next().to_le_bytes())
    }
}

/// A position of whole sixteenths of a pixel.
const fn sixteenths(v: i32) -> I16F16 {
    I16F16::from_bits(v << 12)
}

fn vertex(x: i32, y: i32, z: u16, color: Rgba) -> ScreenVertex {
    ScreenVertex::new(sixteenths(x), sixteenths(y), z, color)
}

/// Draws the scene into `frame` (which it clears first) with interpolation
/// `M`, and returns how many triangles the rasterizer rejected.
pub fn draw<M: Interpolation>(frame: &mut SceneFrame) -> u32 {
    let raster = Rasterizer::<M, 4>::new();
    let mut rejected = 0;
    let mut put = |frame: &mut SceneFrame, v: &[ScreenVertex; 3], s: Shading| {
        if raster.draw(frame, v, s).is_err() {
            rejected += 1;
        }
    };
    frame.clear(BACKGROUND);

    let mut rng = XorShift32(0x2545_f491);
    for i in 0..RANDOM_TRIANGLES {
        let mut v = [ScreenVertex::new(I16F16::ZERO, I16F16::ZERO, 0, Rgba::BLACK); 3];
        for p in &mut v {
            *p = ScreenVertex::new(
                rng.coord(-6, WIDTH as u32 + 12),
                rng.coord(-6, HEIGHT as u32 + 12),
                (rng.next() >> 16) as u16,
                rng.color(),
            );
        }
        let shading = if i % 2 == 0 {
            Shading::Gouraud
        } else {
            Shading::Flat
        };
        put(frame, &v, shading);
    }

    // A quad in front of everything, its diagonal and sides through sample
    // centers (8.5, 4.5)..(24.5, 20.5): the fill rule gives each such sample
    // to exactly one of the two triangles.
    let (a, b, c, d) = (
        vertex(136, 72, 10, Rgba::new(255, 0, 0, 255)),
        vertex(392, 72, 20, Rgba::new(0, 255, 0, 200)),
        vertex(392, 328, 30, Rgba::new(0, 0, 255, 100)),
        vertex(136, 328, 40, Rgba::new(255, 255, 255, 0)),
    );
    put(frame, &[a, b, c], Shading::Gouraud);
    put(frame, &[a, c, d], Shading::Flat);
    // Zero area: covers nothing, not an error.
    put(
        frame,
        &[a, c, vertex(264, 200, 0, Rgba::BLACK)],
        Shading::Gouraud,
    );
    // A vertex 1,500 pixels to the right: outside the guard band.
    put(
        frame,
        &[a, b, vertex(24_000, 100, 0, Rgba::BLACK)],
        Shading::Flat,
    );
    rejected
}

/// The scene's checksums in both interpolation modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Checksums {
    /// FNV-1a of the frame drawn in [`Exact`] mode.
    pub exact: u32,
    /// FNV-1a of the frame drawn in [`Fast`] mode.
    pub fast: u32,
    /// FNV-1a over both frames, exact then fast: the one number to compare
    /// across platforms.
    pub combined: u32,
    /// Triangles rejected, summed over both modes.
    pub rejected: u32,
}

impl Checksums {
    /// Draws the scene in both modes, reusing `frame`, and hashes each.
    pub fn compute(frame: &mut SceneFrame) -> Self {
        let mut combined = Fnv1a::new();
        let mut one = |frame: &SceneFrame| {
            combined.frame(frame);
            let mut h = Fnv1a::new();
            h.frame(frame);
            h.value()
        };
        let mut rejected = draw::<Exact>(frame);
        let exact = one(frame);
        rejected += draw::<Fast>(frame);
        let fast = one(frame);
        Self {
            exact,
            fast,
            combined: combined.value(),
            rejected,
        }
    }

    /// Whether these are the values pinned in this file.
    pub fn as_expected(&self) -> bool {
        self.exact == EXPECTED_EXACT
            && self.fast == EXPECTED_FAST
            && self.rejected == 2 * EXPECTED_REJECTED
    }
}
