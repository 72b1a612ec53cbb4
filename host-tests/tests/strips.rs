//! Strip rendering: a frame drawn band by band is the full frame, bit for bit
//! (R, G, B, A and Z), and each band sets up only the primitives whose rows
//! meet it.
//!
//! Band heights 1, 2, 7, 16, 17, 64 and the full height, most of which do not
//! divide the frame's height, so the last band is shorter.

use fixel::fixed::types::I16F16;
use fixel::pipeline::{draw_band, draw_mesh, sample_rows, DrawStats, MeshPass, Primitive};
use fixel::pipeline::{ActiveList, ActiveSlot, RowSpan, VertexSlot};
use fixel::target::band::{Band, BandError};
use fixel::{Exact, Fast, FrameBuf, Interpolation, Rasterizer, Rgba, RgbaZ, ScreenVertex, Shading};
use fixel_host_tests::oracle3d::Shading as Method3d;
use fixel_host_tests::scene3d::{benchmark_sphere, design_scene, random_scene, Scene3d};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

const BACKGROUND: Rgba = Rgba::new(10, 20, 30, 40);

/// The band heights tested, with the frame's own height.
fn band_heights(height: u16) -> Vec<u16> {
    let mut h = vec![1, 2, 7, 16, 17, 64, height];
    h.dedup();
    h
}

/// The first row of every band of `band_height` rows of a `height`-row frame.
fn band_starts(height: u16, band_height: u16) -> impl Iterator<Item = u16> {
    (0..height).step_by(usize::from(band_height))
}

/// Asserts that `band` holds exactly the rows of the `width`-wide `full`.
fn assert_rows_equal(band: &Band<'_>, full: &[RgbaZ], width: u16, what: &str) {
    let w = usize::from(width);
    for y in band.rows() {
        let want = &full[usize::from(y) * w..][..w];
        let got = band.row(y).expect("row of the band");
        if got != want {
            let x = got.iter().zip(want).position(|(a, b)| a != b).unwrap();
            panic!(
                "{what}: row {y} of band {:?} differs at x = {x}: {:?} instead of {:?}",
                band.rows(),
                got[x],
                want[x]
            );
        }
    }
}

// ---------------------------------------------------------------------------
// Screen-space triangles

fn random_triangles(
    rng: &mut Pcg64,
    w: u16,
    h: u16,
    margin: f64,
    n: usize,
) -> Vec<[ScreenVertex; 3]> {
    let coord = |rng: &mut Pcg64, size: u16| {
        I16F16::from_num(rng.random_range(-margin..f64::from(size) + margin))
    };
    (0..n)
        .map(|_| {
            // Now and then a sliver (two vertices close together) for steep
            // gradients and the 64-bit steppers.
            let sliver = rng.random_bool(0.2);
            let mut v = [0; 3].map(|_| {
                ScreenVertex::new(
                    coord(rng, w),
                    coord(rng, h),
                    rng.random_range(0..=65535),
                    Rgba::new(rng.random(), rng.random(), rng.random(), rng.random()),
                )
            });
            if sliver {
                v[1].x = v[0].x + I16F16::from_num(rng.random_range(-0.3..0.3));
                v[1].y = v[0].y + I16F16::from_num(rng.random_range(-0.3..0.3));
            }
            v
        })
        .collect()
}

fn screen_space<M: Interpolation, const S: u32>(seed: u64) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let raster = Rasterizer::<M, S>::new();
    // The guard band is 2^(14 - S) pixels either side of the center: 64 at
    // S = 8, so frames and margins stay inside it.
    let (w, h) = (61u16, 47u16);
    let margin = if S == 8 { 8.0 } else { 40.0 };
    for shading in [Shading::Flat, Shading::Gouraud] {
        let tris = random_triangles(&mut rng, w, h, margin, 300);
        let mut full = vec![RgbaZ::cleared(BACKGROUND); usize::from(w) * usize::from(h)];
        let mut frame = FrameBuf::new(&mut full, w, h).unwrap();
        for t in &tris {
            raster.draw(&mut frame, t, shading).unwrap();
        }
        let drawn = full.iter().filter(|p| p.z != u16::MAX).count();
        assert!(drawn > full.len() / 2, "only {drawn} pixels drawn");
        for bh in band_heights(h) {
            let mut storage = vec![RgbaZ::default(); usize::from(w) * usize::from(bh)];
            for y0 in band_starts(h, bh) {
                let mut band = Band::new(&mut storage, w, h, y0, bh).unwrap();
                band.clear(BACKGROUND);
                for t in &tris {
                    raster.draw(&mut band, t, shading).unwrap();
                }
                let what = format!("{shading:?}, S = {S}, band height {bh}");
                assert_rows_equal(&band, &full, w, &what);
            }
        }
    }
}

#[test]
fn screen_space_bands_equal_the_frame_exact_s4() {
    screen_space::<Exact, 4>(1);
}

#[test]
fn screen_space_bands_equal_the_frame_exact_s8() {
    screen_space::<Exact, 8>(2);
}

#[test]
fn screen_space_bands_equal_the_frame_fast_s4() {
    screen_space::<Fast, 4>(3);
}

#[test]
fn screen_space_bands_equal_the_frame_fast_s8() {
    screen_space::<Fast, 8>(4);
}

/// One large triangle over a tall frame, where the fast stepper's start, if
/// it were rounded afresh at a band's first row instead of stepped there,
/// would differ in the last bit: every band must still match.
#[test]
fn large_triangles_in_one_row_bands() {
    fn run<M: Interpolation>() {
        let raster = Rasterizer::<M, 4>::new();
        let (w, h) = (300u16, 700u16);
        let v = |x: f64, y: f64, z: u16, c: Rgba| {
            ScreenVertex::new(I16F16::from_num(x), I16F16::from_num(y), z, c)
        };
        let tris = [
            [
                v(-3.3, -7.1, 3, Rgba::new(255, 0, 17, 255)),
                v(297.7, 31.9, 65531, Rgba::new(0, 250, 3, 1)),
                v(11.2, 698.6, 30011, Rgba::new(7, 9, 255, 128)),
            ],
            [
                v(290.1, 2.4, 65000, Rgba::new(1, 2, 3, 4)),
                v(5.6, 690.3, 100, Rgba::new(250, 251, 252, 253)),
                v(299.9, 699.9, 40000, Rgba::new(128, 0, 255, 7)),
            ],
        ];
        for shading in [Shading::Flat, Shading::Gouraud] {
            let mut full = vec![RgbaZ::cleared(BACKGROUND); usize::from(w) * usize::from(h)];
            let mut frame = FrameBuf::new(&mut full, w, h).unwrap();
            for t in &tris {
                raster.draw(&mut frame, t, shading).unwrap();
            }
            let mut storage = vec![RgbaZ::default(); usize::from(w)];
            for y0 in 0..h {
                let mut band = Band::new(&mut storage, w, h, y0, 1).unwrap();
                band.clear(BACKGROUND);
                for t in &tris {
                    raster.draw(&mut band, t, shading).unwrap();
                }
                assert_rows_equal(&band, &full, w, &format!("{shading:?}"));
            }
        }
    }
    run::<Exact>();
    run::<Fast>();
}

#[test]
fn band_arguments_are_checked() {
    let mut s = vec![RgbaZ::default(); 40];
    assert_eq!(Band::new(&mut s, 10, 8, 8, 4).unwrap_err(), BandError::Rows);
    assert_eq!(Band::new(&mut s, 10, 8, 0, 0).unwrap_err(), BandError::Rows);
    assert_eq!(
        Band::new(&mut s, 10, 8, 0, 5).unwrap_err(),
        BandError::Storage {
            needed: 50,
            given: 40
        }
    );
    // The last band is shorter and needs less storage.
    let band = Band::new(&mut s[..20], 10, 8, 6, 4).unwrap();
    assert_eq!(band.rows(), 6..8);
    assert_eq!(band.pixels().len(), 20);
    assert!(band.row(5).is_none() && band.row(8).is_none() && band.row(7).is_some());
    assert_eq!(band.pixel(9, 7), Some(RgbaZ::default()));
    assert_eq!(band.pixel(10, 7), None);
}

// ---------------------------------------------------------------------------
// 3D scenes

/// How the bands get their vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Vertices {
    /// No cache: every band redoes the vertex stage.
    Uncached,
    /// One cache a mesh, cleared once a frame and kept between bands.
    Kept,
    /// [`draw_band`] with a cache it clears at every band.
    PerBand,
    /// No cache; the triangles binned by rows once a frame
    /// ([`MeshPass::bin`]), each band visiting only its own.
    Binned,
    /// Binned, each primitive set up once a frame and paused in a list
    /// large enough for every scene here ([`MeshPass::draw_band_active`]),
    /// with a cache of [`FEW_SLOTS`] (4 used) shared by the first rows and
    /// the bands.
    Active,
    /// [`Vertices::Active`] with a list of two entries, so that most
    /// primitives find it full and are taken up again band after band, a
    /// cache kept between the bands, and first rows in a byte where the
    /// frame has at most 254 rows.
    ActiveTight,
    /// [`Vertices::Active`] with no slot at all: every primitive that goes
    /// on below its first band is taken up again in each band; no cache.
    ActiveNone,
    /// A cache of 3 slots a mesh (2 used: most vertices are computed again,
    /// and often two of a triangle's take turns in one slot), cleared once
    /// a frame and kept between bands.
    Few,
}

/// The cache of [`Vertices::Active`]: fewer slots than most meshes here
/// have vertices, not a power of two.
const FEW_SLOTS: usize = 5;

/// Every way of drawing a band, for the tests that cycle through them.
const ALL_VERTICES: [Vertices; 8] = [
    Vertices::Uncached,
    Vertices::Kept,
    Vertices::PerBand,
    Vertices::Binned,
    Vertices::Active,
    Vertices::ActiveTight,
    Vertices::ActiveNone,
    Vertices::Few,
];

/// The active list of [`Vertices::Active`].
const ACTIVE: usize = 256;

/// The core's full-frame render of `s`, and each mesh's statistics.
fn full_frame<M: Interpolation, const S: u32>(s: &Scene3d) -> (Vec<RgbaZ>, Vec<DrawStats>) {
    let (w, h) = (s.scene.width, s.scene.height);
    let raster = Rasterizer::<M, S>::new();
    let camera = s.camera().unwrap();
    let lights = s.lights(&camera).unwrap();
    let mut pixels = vec![RgbaZ::cleared(BACKGROUND); usize::from(w) * usize::from(h)];
    let mut frame = FrameBuf::new(&mut pixels, w, h).unwrap();
    let mut stats = Vec::new();
    for (k, spec) in s.meshes.iter().enumerate() {
        let storage = spec.storage();
        let draw = s.draw(k, &storage).unwrap();
        stats.push(draw_mesh(&raster, &mut frame, &camera, &lights, &draw).unwrap());
    }
    (pixels, stats)
}

/// The rows `(first, last)` of samples whose centers lie within the
/// primitive's vertical extent, in f64 from its snapped positions.
fn rows_f64(p: &Primitive) -> (i64, i64) {
    let ys = p.positions.map(|v| v.y.to_num::<f64>());
    let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    ((lo - 0.5).ceil() as i64, (hi - 0.5).floor() as i64)
}

/// Draws `s` band by band for every band height and compares with the full
/// frame; also checks each band's count of primitives set up against the
/// primitives whose rows meet it. Returns the bands drawn and the
/// primitives set up over all of them.
fn bands_equal_frame<M: Interpolation, const S: u32>(
    s: &Scene3d,
    vertices: Vertices,
    heights: &[u16],
) -> (usize, usize) {
    let (w, h) = (s.scene.width, s.scene.height);
    let (full, full_stats) = full_frame::<M, S>(s);
    let raster = Rasterizer::<M, S>::new();
    let camera = s.camera().unwrap();
    let lights = s.lights(&camera).unwrap();
    let storages: Vec<_> = s.meshes.iter().map(|m| m.storage()).collect();
    let draws: Vec<_> = (0..s.meshes.len())
        .map(|k| s.draw(k, &storages[k]).unwrap())
        .collect();
    let passes: Vec<_> = draws
        .iter()
        .map(|d| MeshPass::new(&raster, &camera, &lights, d, w, h).unwrap())
        .collect();
    // The primitives of each mesh and their rows, found independently.
    let prims: Vec<Vec<(usize, (i64, i64))>> = passes
        .iter()
        .map(|p| {
            let mut rows = Vec::new();
            p.for_each(|prim| {
                let r = rows_f64(prim);
                assert_eq!(sample_rows(&prim.positions, S), (r.0 as i32, r.1 as i32));
                rows.push((prim.triangle, r));
                Ok(true)
            })
            .unwrap();
            rows
        })
        .collect();
    // The row bins of each mesh: each triangle's the union of the rows of
    // its primitives that the rasterizer keeps (found independently).
    let mut scratch = vec![RgbaZ::default(); usize::from(w) * usize::from(h)];
    let mut scratch = FrameBuf::new(&mut scratch, w, h).unwrap();
    let bins: Vec<Vec<RowSpan>> = passes
        .iter()
        .zip(&draws)
        .zip(&full_stats)
        .map(|((p, d), stats)| {
            let mut expected: Vec<Option<(i64, i64)>> = vec![None; d.mesh.indices().len()];
            p.for_each(|prim| {
                let (a, b) = rows_f64(prim);
                let kept = p.draw(&raster, &mut scratch, prim)?;
                if kept && a <= b && b >= 0 {
                    let a = a.max(0);
                    let e = &mut expected[prim.triangle];
                    *e = Some(e.map_or((a, b), |(x, y)| (x.min(a), y.max(b))));
                }
                Ok(kept)
            })
            .unwrap();
            let mut bins = vec![RowSpan::EMPTY; expected.len()];
            assert_eq!(
                p.bin(&mut bins).unwrap(),
                *stats,
                "the bin pass's statistics"
            );
            for (k, (bin, e)) in bins.iter().zip(&expected).enumerate() {
                let e = e.map(|(a, b)| (a as u16, b as u16));
                assert_eq!(bin.rows(), e, "triangle {k}'s rows");
            }
            bins
        })
        .collect();
    let (mut bands, mut set_up_total) = (0, 0);
    for &bh in heights {
        let mut caches: Vec<Vec<VertexSlot>> = draws
            .iter()
            .map(|d| vec![VertexSlot::EMPTY; d.mesh.positions().len()])
            .collect();
        let mut few = vec![vec![VertexSlot::EMPTY; 3]; passes.len()];
        let mut small = vec![vec![VertexSlot::EMPTY; FEW_SLOTS]; passes.len()];
        for (k, pass) in passes.iter().enumerate() {
            pass.clear_cache(&mut caches[k]).unwrap();
            pass.clear_cache(&mut few[k]).unwrap();
            pass.clear_cache(&mut small[k]).unwrap();
        }
        // The first rows of the active path, the bins' first rows (it moves
        // the triangles it takes up again).
        let mut active_bins: Vec<Vec<u16>> = passes
            .iter()
            .zip(&bins)
            .zip(&mut small)
            .map(|((p, b), small)| {
                let mut firsts = vec![0u16; b.len()];
                let cache = (vertices == Vertices::Active).then_some(&mut small[..]);
                p.first_rows(&mut firsts, cache).unwrap();
                let from_bins: Vec<u16> = b
                    .iter()
                    .map(|r| r.rows().map_or(u16::MAX, |r| r.0))
                    .collect();
                assert_eq!(firsts, from_bins, "first rows are the bins' first rows");
                firsts
            })
            .collect();
        // The same in one byte a triangle, for a frame of at most 254 rows
        // ([`Vertices::ActiveTight`] draws with them): the rows saturated
        // at `u8::MAX`, none (a triangle below the frame) too.
        let mut active_bytes: Option<Vec<Vec<u8>>> = (h < 255).then(|| {
            passes
                .iter()
                .zip(&active_bins)
                .map(|(p, wide)| {
                    let mut firsts = vec![0u8; wide.len()];
                    p.first_rows(&mut firsts, None).unwrap();
                    let narrowed: Vec<u8> = wide
                        .iter()
                        .map(|&r| u8::try_from(r).unwrap_or(u8::MAX))
                        .collect();
                    assert_eq!(firsts, narrowed, "first rows in a byte");
                    firsts
                })
                .collect()
        });
        let mut slots = vec![vec![ActiveSlot::<M>::EMPTY; ACTIVE]; passes.len()];
        let mut tight_slots = vec![[ActiveSlot::<M>::EMPTY; 2]; passes.len()];
        let mut lists: Vec<ActiveList<M>> = slots.iter_mut().map(|s| ActiveList::new(s)).collect();
        let mut tight: Vec<ActiveList<M>> =
            tight_slots.iter_mut().map(|s| ActiveList::new(s)).collect();
        let mut active_set_up = vec![0; passes.len()];
        let mut active_again = vec![0; passes.len()];
        let mut storage = vec![RgbaZ::default(); usize::from(w) * usize::from(bh)];
        for y0 in band_starts(h, bh) {
            let mut band = Band::new(&mut storage, w, h, y0, bh).unwrap();
            band.clear(BACKGROUND);
            let rows = band.rows();
            for (k, pass) in passes.iter().enumerate() {
                let stats = match vertices {
                    Vertices::Uncached => pass.draw_band(&raster, &mut band, None),
                    Vertices::Kept => pass.draw_band(&raster, &mut band, Some(&mut caches[k])),
                    Vertices::PerBand => draw_band(
                        &raster,
                        &mut band,
                        &camera,
                        &lights,
                        &draws[k],
                        Some(&mut caches[k]),
                    ),
                    Vertices::Binned => pass.draw_band_binned(&raster, &mut band, &bins[k], None),
                    Vertices::Active => pass.draw_band_active(
                        &raster,
                        &mut band,
                        &mut active_bins[k],
                        &mut lists[k],
                        Some(&mut small[k]),
                    ),
                    Vertices::ActiveTight => match &mut active_bytes {
                        Some(bytes) => pass.draw_band_active(
                            &raster,
                            &mut band,
                            &mut bytes[k],
                            &mut tight[k],
                            Some(&mut caches[k]),
                        ),
                        None => pass.draw_band_active(
                            &raster,
                            &mut band,
                            &mut active_bins[k],
                            &mut tight[k],
                            Some(&mut caches[k]),
                        ),
                    },
                    Vertices::ActiveNone => pass.draw_band_active(
                        &raster,
                        &mut band,
                        &mut active_bins[k],
                        &mut ActiveList::new(&mut []),
                        None,
                    ),
                    Vertices::Few => pass.draw_band(&raster, &mut band, Some(&mut few[k])),
                }
                .unwrap();
                if matches!(
                    vertices,
                    Vertices::Active | Vertices::ActiveTight | Vertices::ActiveNone
                ) {
                    active_set_up[k] += stats.set_up;
                    active_again[k] += stats.again;
                    set_up_total += stats.set_up;
                    continue;
                }
                if vertices != Vertices::Binned {
                    assert_eq!(
                        stats.frame, full_stats[k],
                        "mesh {k}: the frame's statistics"
                    );
                }
                // Binned, a triangle whose bin (the rows of its pieces the
                // rasterizer keeps) misses the band is passed over whole,
                // with any culled piece of it that meets the band.
                let binned_in = |t: usize| {
                    vertices != Vertices::Binned || bins[k][t].meets((rows.start, rows.end))
                };
                let touching = prims[k]
                    .iter()
                    .filter(|&&(t, (a, b))| {
                        a <= b
                            && a < i64::from(rows.end)
                            && b >= i64::from(rows.start)
                            && binned_in(t)
                    })
                    .count();
                assert_eq!(
                    stats.set_up, touching,
                    "mesh {k}, band {rows:?} of {w} x {h} at S = {S}, {vertices:?}: primitives set up"
                );
                set_up_total += stats.set_up;
            }
            let what = format!("{vertices:?}, band height {bh}");
            assert_rows_equal(&band, &full, w, &what);
            bands += 1;
        }
        if matches!(
            vertices,
            Vertices::Active | Vertices::ActiveTight | Vertices::ActiveNone
        ) {
            for (k, (list, tight)) in lists.iter().zip(&tight).enumerate() {
                assert!(
                    list.is_empty() && tight.is_empty(),
                    "mesh {k}: lists empty after the frame"
                );
            }
            // Each primitive of a binned triangle is set up at least once,
            // and exactly once when no triangle was taken up again (the
            // list never filled, every primitive fit 32-bit steppers), which
            // a big enough list ensures for flat and Gouraud meshes whose
            // planes fit.
            for k in 0..passes.len() {
                let once = prims[k]
                    .iter()
                    .filter(|&&(t, _)| !bins[k][t].is_empty())
                    .count();
                assert!(active_set_up[k] >= once, "mesh {k}: every primitive set up");
                if active_again[k] == 0 {
                    assert_eq!(
                        active_set_up[k], once,
                        "mesh {k}, band height {bh}: set up once"
                    );
                }
            }
        }
    }
    (bands, set_up_total)
}

fn bands_equal_frame_any<M: Interpolation>(
    s: &Scene3d,
    vertices: Vertices,
    heights: &[u16],
) -> (usize, usize) {
    match s.scene.subpixel_bits {
        4 => bands_equal_frame::<M, 4>(s, vertices, heights),
        5 => bands_equal_frame::<M, 5>(s, vertices, heights),
        6 => bands_equal_frame::<M, 6>(s, vertices, heights),
        7 => bands_equal_frame::<M, 7>(s, vertices, heights),
        8 => bands_equal_frame::<M, 8>(s, vertices, heights),
        b => panic!("no test for {b} subpixel bits"),
    }
}

#[test]
fn benchmark_sphere_bands_equal_the_frame() {
    for method in [Method3d::Flat, Method3d::Gouraud, Method3d::Phong] {
        let s = benchmark_sphere(method);
        let heights = band_heights(s.scene.height);
        for vertices in ALL_VERTICES {
            for &bh in &heights {
                let start = std::time::Instant::now();
                let (bands, set_up) = bands_equal_frame_any::<Exact>(&s, vertices, &[bh]);
                println!(
                    "benchmark sphere {method:?} {vertices:?}, band height {bh}: {bands} bands, \
                     {set_up} primitives set up, {:.1} ms with the checks",
                    start.elapsed().as_secs_f64() * 1e3
                );
            }
        }
        bands_equal_frame_any::<Fast>(&s, Vertices::Kept, &heights);
    }
}

#[test]
fn design_scene_bands_equal_the_frame() {
    let s = design_scene();
    let heights = band_heights(s.scene.height);
    for vertices in ALL_VERTICES {
        bands_equal_frame_any::<Exact>(&s, vertices, &heights);
        bands_equal_frame_any::<Fast>(&s, vertices, &heights);
    }
}

#[test]
fn random_scenes_bands_equal_the_frame() {
    let mut rng = Pcg64::seed_from_u64(0x57_1295);
    let methods = [Method3d::Flat, Method3d::Gouraud, Method3d::Phong];
    for i in 0..51 {
        let s = random_scene(&mut rng, methods[i % 3]);
        let heights = band_heights(s.scene.height);
        let vertices = ALL_VERTICES[(i / 3) % ALL_VERTICES.len()];
        bands_equal_frame_any::<Exact>(&s, vertices, &heights);
        bands_equal_frame_any::<Fast>(&s, vertices, &heights);
    }
}

/// First rows in a byte hold a frame of 254 rows and refuse one of 255,
/// in the bin pass and in the bands, with nothing drawn.
#[test]
fn first_rows_in_a_byte_refuse_a_frame_of_255_rows() {
    let s = design_scene();
    let raster = Rasterizer::<Exact, 4>::new();
    let camera = s.camera().unwrap();
    let lights = s.lights(&camera).unwrap();
    let storage = s.meshes[0].storage();
    let draw = s.draw(0, &storage).unwrap();
    let triangles = draw.mesh.indices().len();
    let w = s.scene.width;
    for (h, fits) in [(254u16, true), (255, false), (2000, false)] {
        let pass = MeshPass::new(&raster, &camera, &lights, &draw, w, h).unwrap();
        let mut firsts = vec![7u8; triangles];
        let got = pass.first_rows(&mut firsts, None);
        let mut pixels = vec![RgbaZ::cleared(BACKGROUND); usize::from(w) * 2];
        let mut band = Band::new(&mut pixels, w, h, 0, 2).unwrap();
        let mut slots = vec![ActiveSlot::<Exact>::EMPTY; 8];
        let drawn = pass.draw_band_active(
            &raster,
            &mut band,
            &mut firsts,
            &mut ActiveList::new(&mut slots),
            None,
        );
        if fits {
            got.unwrap();
            drawn.unwrap();
        } else {
            let refused = fixel::pipeline::DrawError::RowsTooMany { height: h };
            assert_eq!(got.unwrap_err(), refused);
            assert_eq!(drawn.unwrap_err(), refused);
            assert!(firsts.iter().all(|&f| f == 7), "first rows left alone");
            assert!(
                pixels.iter().all(|&p| p == RgbaZ::cleared(BACKGROUND)),
                "nothing drawn"
            );
        }
    }
}

/// A display of `Rgb888` pixels, for the flush test.
struct Display {
    width: u32,
    pixels: Vec<embedded_graphics::pixelcolor::Rgb888>,
}

impl embedded_graphics::geometry::OriginDimensions for Display {
    fn size(&self) -> embedded_graphics::geometry::Size {
        let h = self.pixels.len() as u32 / self.width;
        embedded_graphics::geometry::Size::new(self.width, h)
    }
}

impl embedded_graphics::draw_target::DrawTarget for Display {
    type Color = embedded_graphics::pixelcolor::Rgb888;
    type Error = core::convert::Infallible;
    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = embedded_graphics::Pixel<Self::Color>>,
    {
        for embedded_graphics::Pixel(p, c) in pixels {
            let (x, y) = (p.x as u32, p.y as u32);
            assert!(x < self.width, "pixel off the display");
            self.pixels[(y * self.width + x) as usize] = c;
        }
        Ok(())
    }
}

/// Bands flushed at their offsets put the full frame on the display.
#[test]
fn band_local_rows_flush_at_their_offset() {
    use embedded_graphics::pixelcolor::Rgb888;
    use embedded_graphics::prelude::RgbColor;
    use fixel::target::convert::Conversion;
    use fixel::target::convert::{flush_as, flush_at};
    use fixel::Target;
    let (w, h, bh) = (23u16, 19u16, 7u16);
    let raster = Rasterizer::<Exact, 4>::new();
    let mut rng = Pcg64::seed_from_u64(77);
    let tris = random_triangles(&mut rng, w, h, 4.0, 40);
    let mut full = vec![RgbaZ::cleared(BACKGROUND); usize::from(w) * usize::from(h)];
    let mut frame = FrameBuf::new(&mut full, w, h).unwrap();
    for t in &tris {
        raster.draw(&mut frame, t, Shading::Gouraud).unwrap();
    }
    let blank = || Display {
        width: u32::from(w),
        pixels: vec![Rgb888::BLACK; usize::from(w) * usize::from(h)],
    };
    let (mut want, mut got) = (blank(), blank());
    flush_as(&frame, &mut want, Conversion::Ordered).unwrap();
    let mut storage = vec![RgbaZ::default(); usize::from(w) * usize::from(bh)];
    for y0 in band_starts(h, bh) {
        let mut band = Band::new(&mut storage, w, h, y0, bh).unwrap();
        band.clear(BACKGROUND);
        for t in &tris {
            raster.draw(&mut band, t, Shading::Gouraud).unwrap();
        }
        let rows = band.rows();
        let local = band.local();
        assert_eq!(local.height(), rows.end - rows.start);
        for y in rows.clone() {
            assert_eq!(local.row(y - rows.start), frame.row(y));
        }
        flush_at(&local, &mut got, (0, y0), Conversion::Ordered).unwrap();
    }
    assert!(
        want.pixels == got.pixels,
        "the flushed bands differ from the frame"
    );
}
