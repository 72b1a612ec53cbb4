//! Firmware that draws fixel's test scenes on a Cortex-M under QEMU, prints
//! their hashes over semihosting and exits QEMU with status 0 when the
//! pinned ones are the values the host computes too.
//!
//! Every board draws the 2D scene of [`scene`] in both interpolation modes
//! and the small 3D sphere of [`scene3d`] in flat, Gouraud and Phong
//! shading (hashes pinned in those files), then the 320 x 240 reference
//! scene of [`reference`] in the three methods in exact mode and, on the
//! AN386 (the board with the flash for it, [`FAST_ON_BOARD`]), in the three
//! methods in fast mode too (`reference-gouraud-fast=` and so on); built
//! with the feature `fast-reference` ([`FAST_ONLY`]), the reference scenes
//! alone in fast mode, on any board. Their hashes
//! `scripts/firmware.sh` compares with `fixel-render --hash --mode exact`
//! and `--mode fast` of the same scene files on the host:
//!
//! | feature | board (QEMU machine) | core | reference scene |
//! |---|---|---|---|
//! | `microbit` | BBC micro:bit | Cortex-M0, 16K RAM | in 2-row bands (3,840 bytes; 3-row with `fast-reference`), each triangle's first row (960 bytes), an active list |
//! | `mps2-an386` | Arm MPS2 AN386 | Cortex-M4F, 4M RAM | full frame (460,800 bytes) with a vertex cache |
//! | `lm3s6965evb` | TI LM3S6965 EVB | Cortex-M3, 64K RAM | in 16-row bands with an active list, then shown on the 128 x 64 OLED |
//!
//! Build and run (rustup, with `rustup target add thumbv6m-none-eabi`):
//! `cargo run --release --target thumbv6m-none-eabi --features microbit`.
//!
//! The core's cargo features are the firmware's (`flat`, `gouraud`,
//! `phong`, `lighting`, `depth`, `specialize`; `full`, the default, is all
//! of them but `specialize`, whose loops do not fit the micro:bit's flash). A build without some of them draws only the scenes that need
//! none of the missing ones and prints only their hashes: the 2D scene
//! needs `flat`, `gouraud` and `depth`, each method of the 3D scenes its
//! method, `lighting` and `depth`; `checksum=` needs all of these, the OLED
//! `gouraud`, `lighting` and `depth`. The choice is made at run time from
//! constants hidden from the optimizer ([`has`]), so the firmware's own
//! code is the same in every feature set and a build without a feature
//! lacks only the core's code of it. With `probes`, the scenes of
//! [`probe`] follow, whose hashes stay the same in every feature set that
//! draws them; `scripts/firmware-features.sh` builds the firmware without
//! each feature, compares them and measures the flash.
#![no_std]
#![no_main]

mod flash_mesh;
#[cfg(feature = "lm3s6965evb")]
mod oled;
#[cfg(feature = "probes")]
mod probe;
// Shared with the host tests, which use all of it; each board draws the
// reference scene one way (bands or full frame), so some items of these
// modules go unused on each.
#[allow(dead_code)]
mod reference;
mod scene;
#[allow(dead_code)]
mod scene3d;

#[cfg(not(any(feature = "microbit", feature = "mps2-an386", feature = "lm3s6965evb")))]
compile_error!("enable one board feature: microbit, mps2-an386 or lm3s6965evb");

use core::panic::PanicInfo;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprint, hprintln};
use fixel::pipeline::Method;
use scene::{Checksums, SceneFrame, BACKGROUND};
use scene3d::Hashes3d;

/// Whether the build has what `on` (a `cfg!` of its features) asks, as a
/// value the optimizer cannot see through: the code that draws a scene
/// stays in every build, whether it runs or not, so the builds of
/// `scripts/firmware-features.sh` differ by the core's code alone.
#[inline(always)]
fn has(on: bool) -> bool {
    core::hint::black_box(on)
}

/// What the 2D scene of [`scene`] needs: flat and Gouraud shading and the
/// depth test (its hashes hold Z).
const SCENE_2D: bool = cfg!(all(
    feature = "flat",
    feature = "gouraud",
    feature = "depth"
));

/// The 3D scene's methods with their names, pinned hashes and whether the
/// build has what each needs: its method, lighting and the depth test.
const METHODS_3D: [(&str, Method, u32, bool); 3] = [
    (
        "flat",
        Method::Flat,
        scene3d::EXPECTED_FLAT,
        cfg!(all(
            feature = "flat",
            feature = "lighting",
            feature = "depth"
        )),
    ),
    (
        "gouraud",
        Method::Gouraud,
        scene3d::EXPECTED_GOURAUD,
        cfg!(all(
            feature = "gouraud",
            feature = "lighting",
            feature = "depth"
        )),
    ),
    (
        "phong",
        Method::Phong,
        scene3d::EXPECTED_PHONG,
        cfg!(all(
            feature = "phong",
            feature = "lighting",
            feature = "depth"
        )),
    ),
];

/// Whether the build has what each reference scene of
/// [`reference::SCENES`] needs, in their order: as [`METHODS_3D`].
const REFERENCE: [bool; 3] = [METHODS_3D[0].3, METHODS_3D[1].3, METHODS_3D[2].3];

/// The same for the scenes of [`reference::FAST_SCENES`], on the boards
/// with the flash for them ([`FAST_ON_BOARD`]).
const REFERENCE_FAST: [bool; 3] = [
    METHODS_3D[0].3 && FAST_ON_BOARD,
    METHODS_3D[1].3 && FAST_ON_BOARD,
    METHODS_3D[2].3 && FAST_ON_BOARD,
];

/// Whether the board draws the reference scenes of
/// [`reference::FAST_SCENES`]: the AN386, and any board built with
/// [`FAST_ONLY`]. The pipeline's code for the fast mode costs about 70 KB
/// of flash beside the exact mode's (at the release profile's opt-level
/// 3), which overflows the 256 KiB of the micro:bit and of the LM3S6965
/// (by 55,776 and 51,656 bytes), so their default builds leave it out.
const FAST_ON_BOARD: bool = cfg!(any(feature = "mps2-an386", feature = "fast-reference"));

/// Whether the build draws the reference scenes alone, in the fast mode
/// (the firmware's feature `fast-reference`): what a product ships, and
/// what `scripts/budget.sh` counts on the micro:bit. Without the exact
/// mode's scenes (the 2D and small 3D scenes and the exact reference
/// frames) the fast mode's code fits the board's flash. A constant the
/// optimizer sees, unlike [`has`]: the scenes it leaves out leave the
/// build.
const FAST_ONLY: bool = cfg!(feature = "fast-reference");

/// Hashes of the reference scenes: of [`reference::SCENES`] in exact mode
/// and of [`reference::FAST_SCENES`] in fast mode, each `None` when not
/// drawn.
struct ReferenceHashes {
    exact: [Option<u32>; 3],
    fast: [Option<u32>; 3],
}

/// Prints the drawn ones of `hashes` as `name=hash` on one line, separated
/// by spaces; nothing when none was drawn.
fn print_hashes(hashes: &[(&str, Option<u32>)]) {
    let mut first = true;
    for &(name, hash) in hashes {
        if let Some(hash) = hash {
            hprint!("{}{}={:08x}", if first { "" } else { " " }, name, hash);
            first = false;
        }
    }
    if !first {
        hprintln!();
    }
}

/// The 2D scene, in a stack frame of its own: its 4,608-byte frame is gone
/// before the 3D scene's mesh and band take the stack.
#[inline(never)]
fn scene_2d() -> Checksums {
    let mut frame = SceneFrame::new(BACKGROUND);
    Checksums::compute(&mut frame)
}

/// The 3D scene in each method `drawn` says, in a stack frame of its own
/// (mesh and band, 6 KiB).
#[inline(never)]
fn scene_3d(drawn: [bool; 3]) -> [Option<u32>; 3] {
    let hashes = scene3d::Sphere::new()
        .map_err(scene3d::SceneError::Surface)
        .and_then(|sphere| {
            let mesh = sphere.mesh().map_err(scene3d::SceneError::Mesh)?;
            let mut storage = [fixel::RgbaZ::default(); scene3d::BAND_PIXELS];
            let mut hashes = [None; 3];
            for ((hash, &(_, method, _, _)), on) in hashes.iter_mut().zip(&METHODS_3D).zip(drawn) {
                if on {
                    *hash = Some(scene3d::banded_hash(mesh, method, &mut storage)?);
                }
            }
            Ok(hashes)
        });
    match hashes {
        Ok(h) => h,
        Err(e) => panic!("3D scene: {}", e),
    }
}

/// Rows of a reference band on the micro:bit: in the exact mode 320 x 2 x 6
/// = 3,840 bytes of its 16K, beside the 960 bytes of first rows (with
/// first rows of 2 bytes, 1,920, the 2-row band left the pipeline's deepest
/// calls too little stack: a lockup under QEMU; 15,352 bytes of RAM are
/// used at the deepest now); with [`FAST_ONLY`], whose active slots are
/// smaller, three rows (5,760 bytes): a third of the 1-row bands, so a
/// third of the walks resumed and Phong's primitives set up again a third
/// as often (15,664 bytes of RAM used at the deepest).
#[cfg(feature = "microbit")]
const REFERENCE_ROWS: u16 = if FAST_ONLY { 3 } else { 2 };
/// Rows of a reference band on the LM3S6965: 320 x 16 x 6 = 30,720 bytes
/// of its 64K.
#[cfg(feature = "lm3s6965evb")]
const REFERENCE_ROWS: u16 = 16;

/// Slots of the reference scene's active list on the micro:bit: what its
/// RAM holds beside the band, the first rows, the vertex cache and the
/// pipeline's stack, with about 1,000 bytes to spare: every primitive a
/// 2-row band crosses, one setup a primitive (one the list has no room for
/// is set up again band after band). The probes' build
/// (opt-level `s`, every scene: deeper frames) keeps 26; the frame is the
/// same with any number.
#[cfg(all(
    feature = "microbit",
    not(feature = "probes"),
    not(feature = "fast-reference")
))]
const REFERENCE_SLOTS: usize = 28;
/// Slots of the reference scene's active list on the micro:bit in the
/// probes' build (see above).
#[cfg(all(
    feature = "microbit",
    feature = "probes",
    not(feature = "fast-reference")
))]
const REFERENCE_SLOTS: usize = 26;
/// Slots of the reference scene's active list in the fast mode on the
/// micro:bit: 140 bytes each (the exact mode's 204), 28 of them every
/// primitive a 3-row band crosses (one setup a primitive),
/// in static RAM with the band, the first rows and the cache (11.7 KB in
/// all), which leaves the stack about 4.7 KB: Phong's deepest calls take
/// 4.0 KB.
#[cfg(all(feature = "microbit", feature = "fast-reference"))]
const REFERENCE_FAST_SLOTS: usize = 28;
/// Slots of the reference scene's active list in the fast mode on the
/// LM3S6965: as the exact mode's.
#[cfg(all(feature = "lm3s6965evb", feature = "fast-reference"))]
const REFERENCE_FAST_SLOTS: usize = REFERENCE_SLOTS;
/// Slots of the reference scene's vertex cache on the micro:bit: 64 of its
/// 482 vertices (two rings of the sphere's 32), 1,024 bytes, shared by the
/// first rows and the bands: 675 projections a frame instead of 4,248
/// without a cache (32 slots, one ring, keep too few).
#[cfg(feature = "microbit")]
const REFERENCE_CACHE_SLOTS: usize = 64;
/// Slots of the reference scene's vertex cache on the LM3S6965: one a
/// vertex, 7,712 bytes.
#[cfg(feature = "lm3s6965evb")]
const REFERENCE_CACHE_SLOTS: usize = reference::VERTICES;

/// Slots of the reference scene's active list on the LM3S6965: every
/// primitive a row crosses ([`scene3d::ACTIVE_SLOTS`]).
#[cfg(feature = "lm3s6965evb")]
const REFERENCE_SLOTS: usize = scene3d::ACTIVE_SLOTS;

/// The reference scene's hashes, each `drawn` or not, drawn in bands in a
/// stack frame of their own: the exact scenes (`drawn_fast` is all `false`
/// on these boards without [`FAST_ONLY`], [`FAST_ON_BOARD`]).
#[cfg(all(
    any(feature = "microbit", feature = "lm3s6965evb"),
    not(feature = "fast-reference")
))]
#[inline(never)]
fn reference_hashes(drawn: [bool; 3], drawn_fast: [bool; 3]) -> ReferenceHashes {
    use fixel::RgbaZ;
    let mut storage = [RgbaZ::default(); reference::WIDTH as usize * REFERENCE_ROWS as usize];
    let mut firsts = [0u8; reference::TRIANGLES];
    let mut hashes = ReferenceHashes {
        exact: [None; 3],
        fast: [None; 3],
    };
    let scenes = reference::SCENES.iter().zip(drawn).zip(&mut hashes.exact);
    for ((&(name, method), on), hash) in scenes {
        if !on {
            continue;
        }
        let drawn = if method == fixel::pipeline::Method::Phong {
            // Phong's walks are not paused: no list, and the deepest
            // calls (Phong's) get its RAM.
            listed_hash::<0>(method, &mut storage, &mut firsts)
        } else {
            listed_hash::<REFERENCE_SLOTS>(method, &mut storage, &mut firsts)
        };
        *hash = match drawn {
            Ok(h) => Some(h),
            Err(e) => panic!("{}: {}", name, e),
        };
    }
    // No fast frames in this build: see FAST_ON_BOARD.
    let _ = drawn_fast;
    hashes
}

/// The reference scene's fast hashes, each `drawn_fast` or not, drawn in
/// bands with [`FAST_ONLY`]: the band, the first rows, the active list and
/// the vertex cache in static RAM (`.data` and `.bss`, 11,688 bytes on the
/// micro:bit),
/// the stack left to the pipeline's calls, as a product lays out its RAM.
/// Phong's walks are not paused: it draws with an empty list.
#[cfg(all(
    any(feature = "microbit", feature = "lm3s6965evb"),
    feature = "fast-reference"
))]
#[inline(never)]
fn reference_hashes(_drawn: [bool; 3], drawn_fast: [bool; 3]) -> ReferenceHashes {
    use fixel::pipeline::Method;
    let (Some(Aligned(storage)), Some(firsts), Some(slots), Some(cache)) = (
        BAND_STORAGE.try_take(),
        FIRST_ROWS.try_take(),
        ACTIVE_SLOTS.try_take(),
        VERTEX_CACHE.try_take(),
    ) else {
        panic!("reference band taken twice");
    };
    let mut hashes = ReferenceHashes {
        exact: [None; 3],
        fast: [None; 3],
    };
    let scenes = reference::FAST_SCENES.iter().zip(drawn_fast);
    for ((&(name, method), on), hash) in scenes.zip(&mut hashes.fast) {
        if !on {
            continue;
        }
        let listed = if method == Method::Phong {
            0
        } else {
            slots.len()
        };
        let binning = scene3d::Binning {
            firsts: &mut firsts[..],
            slots: &mut slots[..listed],
            cache: &mut cache[..],
        };
        let mesh = flash_mesh::mesh();
        *hash = match reference::banded_hash_fast(mesh, method, REFERENCE_ROWS, storage, binning) {
            Ok(h) => Some(h),
            Err(e) => panic!("{} (fast): {}", name, e),
        };
    }
    hashes
}

/// The fast reference build's band, in static RAM initialized at compile
/// time (`.bss` where the value is zero, else `.data`, whose initial
/// values take flash): taken in place, never copied through the stack.
/// Zero pixels: every band is cleared before it is drawn.
/// Word-aligned, so that the clear's word stores start at its first pixel.
#[cfg(feature = "fast-reference")]
static BAND_STORAGE: static_cell::ConstStaticCell<Aligned<[fixel::RgbaZ; REFERENCE_BAND]>> =
    static_cell::ConstStaticCell::new(Aligned([ZERO_PIXEL; REFERENCE_BAND]));

/// A value aligned to a 32-bit word.
#[cfg(feature = "fast-reference")]
#[repr(C, align(4))]
struct Aligned<T>(T);

/// A pixel of zero bits, for arrays in `.bss`.
#[cfg(feature = "fast-reference")]
const ZERO_PIXEL: fixel::RgbaZ = fixel::RgbaZ {
    color: fixel::Rgba::new(0, 0, 0, 0),
    z: 0,
};

/// Its first rows, one byte a triangle.
#[cfg(feature = "fast-reference")]
static FIRST_ROWS: static_cell::ConstStaticCell<[u8; reference::TRIANGLES]> =
    static_cell::ConstStaticCell::new([0; reference::TRIANGLES]);

/// Its active list.
#[cfg(feature = "fast-reference")]
static ACTIVE_SLOTS: static_cell::ConstStaticCell<
    [fixel::pipeline::ActiveSlot<fixel::Fast>; REFERENCE_FAST_SLOTS],
> = static_cell::ConstStaticCell::new([fixel::pipeline::ActiveSlot::EMPTY; REFERENCE_FAST_SLOTS]);

/// Its vertex cache.
#[cfg(feature = "fast-reference")]
static VERTEX_CACHE: static_cell::ConstStaticCell<
    [fixel::pipeline::VertexSlot; REFERENCE_CACHE_SLOTS],
> = static_cell::ConstStaticCell::new([fixel::pipeline::VertexSlot::EMPTY; REFERENCE_CACHE_SLOTS]);

/// Pixels of a reference band.
#[cfg(all(
    any(feature = "microbit", feature = "lm3s6965evb"),
    feature = "fast-reference"
))]
const REFERENCE_BAND: usize = reference::WIDTH as usize * REFERENCE_ROWS as usize;

/// The reference scene's hash drawn with `method` in bands, with an active
/// list of `SLOTS` and the vertex cache in a stack frame of their own (one
/// frame for each list size: Phong's, without a list, has the RAM the list
/// would take for its deeper calls).
#[cfg(all(
    any(feature = "microbit", feature = "lm3s6965evb"),
    not(feature = "fast-reference")
))]
#[inline(never)]
fn listed_hash<const SLOTS: usize>(
    method: fixel::pipeline::Method,
    storage: &mut [fixel::RgbaZ],
    firsts: &mut [u8],
) -> Result<u32, scene3d::SceneError> {
    let mut slots = [fixel::pipeline::ActiveSlot::EMPTY; SLOTS];
    let mut cache = [fixel::pipeline::VertexSlot::EMPTY; REFERENCE_CACHE_SLOTS];
    let binning = scene3d::Binning {
        firsts,
        slots: &mut slots,
        cache: &mut cache,
    };
    reference::banded_hash(flash_mesh::mesh(), method, REFERENCE_ROWS, storage, binning)
}

/// The reference scene's hashes, each `drawn` or not (the exact scenes,
/// then the fast ones), each drawn as one full frame in static RAM with a
/// vertex cache of one slot a vertex.
#[cfg(feature = "mps2-an386")]
#[inline(never)]
fn reference_hashes(drawn: [bool; 3], drawn_fast: [bool; 3]) -> ReferenceHashes {
    use fixel::pipeline::VertexSlot;
    use fixel::RgbaZ;
    const PIXELS: usize = reference::WIDTH as usize * reference::HEIGHT as usize;
    let storage =
        cortex_m::singleton!(: [RgbaZ; PIXELS] = [RgbaZ::cleared(fixel::Rgba::BLACK); PIXELS]);
    let cache = cortex_m::singleton!(
        : [VertexSlot; flash_mesh::VERTICES] = [VertexSlot::EMPTY; flash_mesh::VERTICES]
    );
    let (Some(storage), Some(cache)) = (storage, cache) else {
        panic!("reference frame taken twice");
    };
    let mesh = flash_mesh::mesh();
    let mut hashes = ReferenceHashes {
        exact: [None; 3],
        fast: [None; 3],
    };
    let scenes = reference::SCENES.iter().zip(drawn).zip(&mut hashes.exact);
    for ((&(name, method), on), hash) in scenes {
        if !on {
            continue;
        }
        *hash = match reference::frame_hash(mesh, method, storage, cache) {
            Ok(h) => Some(h),
            Err(e) => panic!("{}: {}", name, e),
        };
    }
    let scenes = reference::FAST_SCENES.iter().zip(drawn_fast);
    for ((&(name, method), on), hash) in scenes.zip(&mut hashes.fast) {
        if !on {
            continue;
        }
        *hash = match reference::frame_hash_fast(mesh, method, storage, cache) {
            Ok(h) => Some(h),
            Err(e) => panic!("{} (fast): {}", name, e),
        };
    }
    hashes
}

#[entry]
fn main() -> ! {
    let mut pinned = true;
    let sums = (!FAST_ONLY && has(SCENE_2D)).then(scene_2d);
    if let Some(sums) = sums {
        hprintln!(
            "exact={:08x} fast={:08x} rejected={}",
            sums.exact,
            sums.fast,
            sums.rejected
        );
        pinned &= sums.as_expected();
    }
    let drawn = METHODS_3D.map(|(.., on)| !FAST_ONLY && has(on));
    if drawn.contains(&true) {
        let hashes = scene_3d(drawn);
        let mut named = [("", None); 3];
        for ((out, &(name, _, expected, _)), hash) in named.iter_mut().zip(&METHODS_3D).zip(hashes)
        {
            *out = (name, hash);
            pinned &= hash.is_none_or(|h| h == expected);
        }
        print_hashes(&named);
        if let (Some(sums), [Some(flat), Some(gouraud), Some(phong)]) = (sums, hashes) {
            let hashes = Hashes3d {
                flat,
                gouraud,
                phong,
            };
            hprintln!(
                "checksum={:08x}",
                scene3d::combined(sums.exact, sums.fast, &hashes)
            );
        }
    }
    if !pinned {
        hprintln!("hashes differ from the pinned values in scene.rs and scene3d.rs");
        debug::exit(debug::EXIT_FAILURE);
    }
    let drawn = REFERENCE.map(has);
    let drawn_fast = REFERENCE_FAST.map(has);
    if drawn.contains(&true) || drawn_fast.contains(&true) {
        print_reference(&reference_hashes(drawn, drawn_fast));
    }
    #[cfg(feature = "probes")]
    probe::run();
    finish()
}

/// Prints the reference hashes drawn. Never inlined: the formatting's
/// arguments stay out of `main`'s frame, which the frames are drawn below.
#[inline(never)]
fn print_reference(hashes: &ReferenceHashes) {
    for ((name, _), hash) in reference::SCENES.iter().zip(hashes.exact) {
        if let Some(hash) = hash {
            hprintln!("{}={:08x}", name, hash);
        }
    }
    for ((name, _), hash) in reference::FAST_SCENES.iter().zip(hashes.fast) {
        if let Some(hash) = hash {
            hprintln!("{}-fast={:08x}", name, hash);
        }
    }
}

/// Exits QEMU with success; on the LM3S6965, shows the OLED scene first
/// when the build has what it needs (Gouraud shading, lighting and the
/// depth test).
fn finish() -> ! {
    #[cfg(feature = "lm3s6965evb")]
    if has(cfg!(all(
        feature = "gouraud",
        feature = "lighting",
        feature = "depth"
    ))) {
        show_oled();
    }
    debug::exit(debug::EXIT_SUCCESS);
    loop {}
}

/// Rows of an OLED band: 128 x 8 x 6 = 6,144 bytes.
#[cfg(feature = "lm3s6965evb")]
const OLED_ROWS: u16 = 8;

/// Draws `oled.json` (the reference scene in Gouraud shading at 128 x 64)
/// in bands onto the board's OLED, each band converted to its 4-bit grey
/// with the ordered dither and sent in one `fill_contiguous`, prints
/// `oled=ready` and waits: `scripts/oled-capture.sh` then takes QEMU's
/// screen and quits.
#[cfg(feature = "lm3s6965evb")]
#[inline(never)]
fn show_oled() -> ! {
    use fixel::pipeline::Method;
    use fixel::target::convert::{flush_at, Conversion};
    use fixel::RgbaZ;
    use reference::{OLED_HEIGHT, OLED_WIDTH};

    let mut display = oled::Oled::new();
    let mut storage = [RgbaZ::default(); OLED_WIDTH as usize * OLED_ROWS as usize];
    let mut firsts = [0u8; reference::TRIANGLES];
    let mut active = [fixel::pipeline::ActiveSlot::EMPTY; scene3d::ACTIVE_SLOTS];
    let mut cache = [fixel::pipeline::VertexSlot::EMPTY; REFERENCE_CACHE_SLOTS];
    let size = (OLED_WIDTH, OLED_HEIGHT);
    let drawn = reference::banded_scene(flash_mesh::mesh(), Method::Gouraud, size).and_then(|s| {
        let binning = scene3d::Binning {
            firsts: &mut firsts,
            slots: &mut active,
            cache: &mut cache,
        };
        s.draw_bands(OLED_ROWS, &mut storage, binning, |band| {
            let y0 = band.rows().start;
            // The display's error type is `Infallible`.
            let Ok(()) = flush_at(&band.local(), &mut display, (0, y0), Conversion::Ordered);
        })
    });
    if let Err(e) = drawn {
        panic!("oled scene: {}", e);
    }
    hprintln!("oled=ready");
    loop {
        cortex_m::asm::wfi();
    }
}

/// Reports the panic and exits QEMU with a failure status.
#[panic_handler]
fn panic(info: &PanicInfo) -> ! {
    hprintln!("panic: {}", info);
    debug::exit(debug::EXIT_FAILURE);
    loop {}
}
