//! Scenes whose hashes do not depend on the feature set, for
//! `scripts/firmware-features.sh` (cargo feature `probes`, off by default).
//!
//! A build without `lighting` or `depth` cannot draw the scenes of
//! [`crate::scene`], [`crate::scene3d`] and [`crate::reference`] as they
//! are (their hashes hold lit colors and Z). These draw the same ones
//! through the same entry points, so a build without a feature still
//! carries every other part of the core, but such that the picture is the
//! same with and without `lighting`, `depth` and `specialize`, and every
//! method drawn is the same with and without the others:
//!
//! - `probe-2d-{flat,gouraud}-{exact,fast}`: [`TRIANGLES`] seeded random
//!   triangles in one shading through the screen-space rasterizer, each of
//!   one depth, nearer than every one before: the depth test passes every
//!   sample, so the picture is the painter's order's;
//! - `probe-sphere-{ambient,lit}-{method}`: the small sphere of `scene3d`
//!   in bands, lit by its ambient term only or by its light too;
//! - `probe-reference-{ambient,lit}-{method}`: the reference scene at
//!   [`SIZE`] (the OLED scene's 128 x 64, a ninth of the pixels) the way the
//!   board draws it (bands and row bins, or a full frame with a vertex
//!   cache), likewise.
//!
//! Each method needs its feature, `lit` needs `lighting` too. Every hash is
//! the FNV-1a of R, G, B and A alone, row after row: without `depth` the Z
//! plane keeps its clear value. Both spheres are convex and drawn with back
//! faces culled, so no two triangles drawn cover one sample and the depth
//! test changes no color either.

use fixel::fixed::types::I16F16;
use fixel::light::{Light, Lights, Viewer};
use fixel::pipeline::Method;
use fixel::{Exact, Fast, Interpolation, Rasterizer, Rgba, RgbaZ, ScreenVertex, Shading, Target};

use cortex_m_semihosting::hprintln;

use crate::scene::{Fnv1a, SceneFrame};
use crate::scene3d::{BandedScene, Binning, SceneError};
use crate::{flash_mesh, has, reference, scene, scene3d};

/// The methods with their names and whether the build has each.
const METHODS: [(&str, Method, bool); 3] = [
    ("flat", Method::Flat, cfg!(feature = "flat")),
    ("gouraud", Method::Gouraud, cfg!(feature = "gouraud")),
    ("phong", Method::Phong, cfg!(feature = "phong")),
];

/// The screen-space shadings with their names and whether the build has
/// each.
const SHADINGS: [(&str, Shading, bool); 2] = [
    ("flat", Shading::Flat, cfg!(feature = "flat")),
    ("gouraud", Shading::Gouraud, cfg!(feature = "gouraud")),
];

/// The lightings, ambient alone or with the scene's light, and whether the
/// build has each: the light needs `lighting`.
const LIGHTINGS: [(&str, bool, bool); 2] = [
    ("ambient", false, true),
    ("lit", true, cfg!(feature = "lighting")),
];

/// Random triangles of the 2D probe.
pub const TRIANGLES: u16 = 24;

/// The size of the reference probes: the OLED scene's.
pub const SIZE: (u16, u16) = (reference::OLED_WIDTH, reference::OLED_HEIGHT);

/// Pixels of a reference probe's frame.
#[cfg(feature = "mps2-an386")]
const PIXELS: usize = SIZE.0 as usize * SIZE.1 as usize;

/// Draws every probe this build can and prints `probe-...=hash` lines.
/// What the build has is decided at run time ([`crate::has`]), so this code
/// is the same in every feature set.
#[inline(never)]
pub fn run() {
    let shadings = SHADINGS.map(|(name, shading, on)| (name, shading, has(on)));
    let methods = METHODS.map(|(name, method, on)| (name, method, has(on)));
    let lightings = LIGHTINGS.map(|(name, lit, on)| (name, lit, has(on)));
    for (name, shading, _) in shadings.into_iter().filter(|s| s.2) {
        hprintln!("probe-2d-{}-exact={:08x}", name, screen::<Exact>(shading));
        hprintln!("probe-2d-{}-fast={:08x}", name, screen::<Fast>(shading));
    }
    for (light, lit, _) in lightings.into_iter().filter(|l| l.2) {
        for (name, method, _) in methods.into_iter().filter(|m| m.2) {
            match sphere(method, lit) {
                Ok(h) => hprintln!("probe-sphere-{}-{}={:08x}", light, name, h),
                Err(e) => panic!("probe-sphere-{}-{}: {}", light, name, e),
            }
        }
    }
    // The AN386's frame and vertex cache: statics of their own, 49,152
    // and 46,272 bytes of its 4M, beside those of `main.rs`.
    #[cfg(feature = "mps2-an386")]
    let (storage, cache) = {
        use fixel::pipeline::VertexSlot;
        let storage =
            cortex_m::singleton!(: [RgbaZ; PIXELS] = [RgbaZ::cleared(Rgba::BLACK); PIXELS]);
        let cache = cortex_m::singleton!(
            : [VertexSlot; flash_mesh::VERTICES] = [VertexSlot::EMPTY; flash_mesh::VERTICES]
        );
        let (Some(storage), Some(cache)) = (storage, cache) else {
            panic!("probe frame taken twice");
        };
        (storage, cache)
    };
    for (light, lit, _) in lightings.into_iter().filter(|l| l.2) {
        for (name, method, _) in methods.into_iter().filter(|m| m.2) {
            #[cfg(feature = "mps2-an386")]
            let drawn = reference_frame(method, lit, storage, cache);
            #[cfg(not(feature = "mps2-an386"))]
            let drawn = reference_frame(method, lit);
            match drawn {
                Ok(h) => hprintln!("probe-reference-{}-{}={:08x}", light, name, h),
                Err(e) => panic!("probe-reference-{}-{}: {}", light, name, e),
            }
        }
    }
}

/// Feeds the colors of `pixels` to `hash`: R, G, B, A, no Z.
fn colors(hash: &mut Fnv1a, pixels: &[RgbaZ]) {
    for p in pixels {
        for b in p.color.to_array() {
            hash.byte(b);
        }
    }
}

/// `lights` with the ambient term `ambient` and, when `lit`, `light`.
fn lights(
    ambient: [I16F16; 3],
    light: Light,
    viewer: Viewer,
    lit: bool,
    camera: &fixel::pipeline::Camera,
) -> Result<Lights<1>, SceneError> {
    let all = [light];
    let on = if lit { &all[..] } else { &[] };
    Lights::new(ambient, on, viewer, &camera.view).map_err(SceneError::Light)
}

/// xorshift32 (Marsaglia), seeded.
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

    /// A position in `lo..lo + span` pixels at the full `I16F16`
    /// resolution (`span <= 64`: the offset is below 2^22).
    fn coord(&mut self, lo: i32, span: u32) -> I16F16 {
        let offset = (u64::from(self.next()) * u64::from(span << 16)) >> 32;
        I16F16::from_bits((lo << 16) + offset as i32)
    }
}

/// The 2D probe in `shading` with interpolation `M`: its colors' hash.
#[inline(never)]
fn screen<M: Interpolation>(shading: Shading) -> u32 {
    let raster = Rasterizer::<M, 4>::new();
    let mut frame = SceneFrame::new(scene::BACKGROUND);
    let mut rng = XorShift32(0x6d2b_79f5);
    for i in 0..TRIANGLES {
        // 64,000 down to 17,000 in steps of 2,000: each triangle nearer
        // than every one before it and than the cleared frame's 65,535.
        let z = 64_000 - 2_000 * i;
        let v = [(); 3].map(|()| {
            let (w, h) = (scene::WIDTH as u32, scene::HEIGHT as u32);
            let (x, y) = (rng.coord(-6, w + 12), rng.coord(-6, h + 12));
            ScreenVertex::new(x, y, z, Rgba::from_array(rng.next().to_le_bytes()))
        });
        if let Err(e) = raster.draw(&mut frame, &v, shading) {
            panic!("probe-2d: {:?}", e);
        }
    }
    let mut hash = Fnv1a::new();
    for y in 0..frame.height() {
        colors(&mut hash, frame.row(y));
    }
    hash.value()
}

/// The small sphere of `scene3d` with `method`, ambient or `lit`: its
/// colors' hash.
#[inline(never)]
fn sphere(method: Method, lit: bool) -> Result<u32, SceneError> {
    let sphere = scene3d::Sphere::new().map_err(SceneError::Surface)?;
    let mesh = sphere.mesh().map_err(SceneError::Mesh)?;
    let camera = scene3d::camera()?;
    // scene3d's light and ambient term (0.25 gray), infinite viewer.
    let sixteenths = |n: i64| fixel::fixed::types::I32F32::from_bits(n << 28);
    let light = Light::Directional {
        direction: [sixteenths(-16), sixteenths(-24), sixteenths(-16)],
        color: [I16F16::ONE; 3],
    };
    let ambient = [I16F16::from_bits(0x4000); 3];
    let scene = BandedScene {
        lights: lights(ambient, light, Viewer::Infinite, lit, &camera)?,
        camera,
        draw: scene3d::mesh_draw(mesh, method),
        options: fixel::pipeline::DrawOptions::DEFAULT,
        background: scene3d::BACKGROUND,
        size: (scene3d::WIDTH, scene3d::HEIGHT),
    };
    let mut storage = [RgbaZ::default(); scene3d::BAND_PIXELS];
    let mut firsts = [0u8; scene3d::COUNTS.triangles];
    let mut slots = [fixel::pipeline::ActiveSlot::EMPTY; scene3d::SPHERE_ACTIVE_SLOTS];
    let mut cache = [fixel::pipeline::VertexSlot::EMPTY; scene3d::SPHERE_CACHE_SLOTS];
    let binning = Binning {
        firsts: &mut firsts,
        slots: &mut slots,
        cache: &mut cache,
    };
    let mut hash = Fnv1a::new();
    scene.draw_bands(scene3d::BAND_ROWS, &mut storage, binning, |band| {
        for y in band.rows() {
            colors(&mut hash, band.row(y).unwrap_or(&[]));
        }
    })?;
    Ok(hash.value())
}

/// The reference scene's lights: ambient alone or `lit`.
fn reference_lights(lit: bool, camera: &fixel::pipeline::Camera) -> Result<Lights<1>, SceneError> {
    let (ambient, light, viewer) = (reference::AMBIENT, reference::LIGHT, reference::VIEWER);
    lights(ambient, light, viewer, lit, camera)
}

/// Slots of the probes' reference list: the probes' build (opt-level `s`,
/// every scene) has less stack to spare than the reference build, and the
/// frame, a ninth of the pixels, crosses fewer primitives a row.
#[cfg(any(feature = "microbit", feature = "lm3s6965evb"))]
const PROBE_SLOTS: usize = 8;

/// The reference scene with `method`, ambient or `lit`, in bands with row
/// bins as the board draws it: its colors' hash.
#[cfg(any(feature = "microbit", feature = "lm3s6965evb"))]
#[inline(never)]
fn reference_frame(method: Method, lit: bool) -> Result<u32, SceneError> {
    let camera = reference::camera()?;
    let scene = BandedScene {
        lights: reference_lights(lit, &camera)?,
        camera,
        draw: reference::mesh_draw(flash_mesh::mesh(), method),
        options: fixel::pipeline::DrawOptions::DEFAULT,
        background: reference::BACKGROUND,
        size: SIZE,
    };
    let rows = crate::REFERENCE_ROWS;
    let mut storage = [RgbaZ::default(); SIZE.0 as usize * crate::REFERENCE_ROWS as usize];
    let mut firsts = [0u8; reference::TRIANGLES];
    let mut active = [fixel::pipeline::ActiveSlot::EMPTY; PROBE_SLOTS];
    let mut cache = [fixel::pipeline::VertexSlot::EMPTY; crate::REFERENCE_CACHE_SLOTS];
    let mut hash = Fnv1a::new();
    let binning = Binning {
        firsts: &mut firsts,
        slots: &mut active,
        cache: &mut cache,
    };
    scene.draw_bands(rows, &mut storage, binning, |band| {
        for y in band.rows() {
            colors(&mut hash, band.row(y).unwrap_or(&[]));
        }
    })?;
    Ok(hash.value())
}

/// The reference scene with `method`, ambient or `lit`, as one full frame
/// in `storage` with a vertex cache, as the board draws it: its colors'
/// hash.
#[cfg(feature = "mps2-an386")]
#[inline(never)]
fn reference_frame(
    method: Method,
    lit: bool,
    storage: &mut [RgbaZ],
    cache: &mut [fixel::pipeline::VertexSlot],
) -> Result<u32, SceneError> {
    use fixel::pipeline::draw_mesh_cached;
    use fixel::FrameBuf;
    let camera = reference::camera()?;
    let lights = reference_lights(lit, &camera)?;
    let draw = reference::mesh_draw(flash_mesh::mesh(), method);
    let storage = storage.get_mut(..PIXELS).ok_or(SceneError::Storage)?;
    let mut frame = FrameBuf::new(storage, SIZE.0, SIZE.1).map_err(|_| SceneError::Storage)?;
    frame.clear(reference::BACKGROUND);
    draw_mesh_cached(&scene3d::RASTER, &mut frame, &camera, &lights, &draw, cache)
        .map_err(SceneError::Draw)?;
    let mut hash = Fnv1a::new();
    for y in 0..frame.height() {
        colors(&mut hash, frame.row(y));
    }
    Ok(hash.value())
}
