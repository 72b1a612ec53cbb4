//! Pixel operations ([`PixelOps`]): every depth mode and alpha setting of
//! the specialized loops equals the general loop, bit for bit (R, G, B, A
//! and Z), and each mode does what it says against an independent
//! reference: the default equals the draws before pixel operations existed
//! (hashes recorded from them), `Write` equals `Test` on disjoint
//! triangles over a cleared frame, `Off` leaves Z and paints in order,
//! `write_alpha = false` leaves A.

use fixel::fixed::types::I16F16;
use fixel::target::band::Band;
use fixel::{Cull, DepthMode, Exact, Fast, FrameBuf, Interpolation, PixelOps, Position};
use fixel::{Rasterizer, Rgba, RgbaZ, ScreenVertex, Shading, Target};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Not opaque, so that a written alpha shows.
const BACKGROUND: Rgba = Rgba::new(10, 20, 30, 40);

/// One random triangle with the inputs of every entry point.
#[derive(Clone, Debug)]
struct Tri {
    v: [ScreenVertex; 3],
    cull: Cull,
    /// 8.8 intensities, some above `INTENSITY_MAX` (clipped).
    intensity: [[u16; 3]; 3],
    alpha: u8,
    /// Linear components, some beyond `LINEAR_MAX` (clipped).
    linear: [[i32; 3]; 3],
}

impl Tri {
    fn pos(&self) -> [Position; 3] {
        self.v.map(|v| Position::new(v.x, v.y, v.z))
    }
}

/// `n` random triangles over a `w x h` frame, vertices up to `margin`
/// pixels outside it, a fifth of them slivers (two vertices within 0.3 px:
/// steep gradients and the 64-bit steppers).
fn random_tris(rng: &mut Pcg64, w: u16, h: u16, margin: f64, n: usize) -> Vec<Tri> {
    let coord = |rng: &mut Pcg64, size: u16| {
        I16F16::from_num(rng.random_range(-margin..f64::from(size) + margin))
    };
    (0..n)
        .map(|_| {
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
            // A third of the triangles with one alpha at all three vertices
            // (the constant-alpha Gouraud path of `draw`).
            if rng.random_bool(0.33) {
                let a = v[0].color.a;
                v[1].color.a = a;
                v[2].color.a = a;
            }
            let cull = [Cull::None, Cull::Back, Cull::Front][rng.random_range(0..3)];
            let intensity = [0; 3].map(|_| [0; 3].map(|_| rng.random_range(0..=65535u16)));
            let linear =
                [0; 3].map(|_| [0; 3].map(|_| rng.random::<i32>() >> rng.random_range(0..3)));
            Tri {
                v,
                cull,
                intensity,
                alpha: rng.random(),
                linear,
            }
        })
        .collect()
}

/// The per-sample shader of the `draw_linear` draws: an integer function
/// of the numerators and `D` touching every bit range of them.
fn linear_shader(d: i64) -> impl FnMut(&[i64; 3]) -> Rgba {
    move |l: &[i64; 3]| {
        Rgba::new(
            (l[0] / d).rem_euclid(256) as u8,
            (l[1] >> 24) as u8,
            (l[2] ^ (l[2] >> 17)) as u8,
            (d & 255) as u8,
        )
    }
}

/// The entry points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Entry {
    Flat2d,
    Gouraud2d,
    Flat,
    Intensity,
    Linear,
}

const ENTRIES: [Entry; 5] = [
    Entry::Flat2d,
    Entry::Gouraud2d,
    Entry::Flat,
    Entry::Intensity,
    Entry::Linear,
];

/// Draws `t` through `entry` with the default pixel operations, by the
/// entry points that take none.
fn draw_default<M: Interpolation, const S: u32>(frame: &mut FrameBuf<'_>, t: &Tri, entry: Entry) {
    let r = Rasterizer::<M, S>::new();
    let pos = t.pos();
    match entry {
        Entry::Flat2d => r.draw(frame, &t.v, Shading::Flat).unwrap(),
        Entry::Gouraud2d => r.draw(frame, &t.v, Shading::Gouraud).unwrap(),
        Entry::Flat => {
            r.draw_flat(frame, &pos, t.cull, t.v[0].color).unwrap();
        }
        Entry::Intensity => {
            r.draw_intensity(frame, &pos, t.cull, &t.intensity, t.alpha)
                .unwrap();
        }
        Entry::Linear => {
            r.draw_linear(frame, &pos, t.cull, &t.linear, linear_shader)
                .unwrap();
        }
    }
}

/// FNV-1a over R, G, B, A and Z of every pixel.
fn hash(pixels: &[RgbaZ]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in pixels {
        let c = p.color;
        for b in [c.r, c.g, c.b, c.a, p.z as u8, (p.z >> 8) as u8] {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// The frame size and triangles of configuration `seed` at `S` subpixel
/// bits: the guard band is `2^(14 - S)` pixels either side of the center,
/// so the margin stays inside it.
fn scene<const S: u32>(seed: u64, n: usize) -> (u16, u16, Vec<Tri>) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let (w, h) = (61u16, 47u16);
    let margin = if S == 8 { 8.0 } else { 24.0 };
    (w, h, random_tris(&mut rng, w, h, margin, n))
}

/// Draws `t` through `entry` with the pixel operations `ops`.
fn draw_ops<M: Interpolation, const S: u32>(
    frame: &mut FrameBuf<'_>,
    t: &Tri,
    entry: Entry,
    ops: PixelOps,
) {
    let r = Rasterizer::<M, S>::new();
    let pos = t.pos();
    match entry {
        Entry::Flat2d => r.draw_ops(frame, &t.v, Shading::Flat, ops).unwrap(),
        Entry::Gouraud2d => r.draw_ops(frame, &t.v, Shading::Gouraud, ops).unwrap(),
        Entry::Flat => {
            r.draw_flat_ops(frame, &pos, t.cull, t.v[0].color, ops)
                .unwrap();
        }
        Entry::Intensity => {
            r.draw_intensity_ops(frame, &pos, t.cull, &t.intensity, t.alpha, ops)
                .unwrap();
        }
        Entry::Linear => {
            r.draw_linear_ops(frame, &pos, t.cull, &t.linear, linear_shader, ops)
                .unwrap();
        }
    }
}

/// Every depth mode, with and without alpha.
fn all_ops(specialized: bool) -> Vec<PixelOps> {
    let mut all = Vec::new();
    for depth in [DepthMode::Test, DepthMode::Write, DepthMode::Off] {
        for write_alpha in [true, false] {
            all.push(PixelOps {
                depth,
                write_alpha,
                specialized,
            });
        }
    }
    all
}

/// A frame of random colors and depths (a few at 0 and at 65535).
fn random_frame(rng: &mut Pcg64, w: u16, h: u16) -> Vec<RgbaZ> {
    (0..usize::from(w) * usize::from(h))
        .map(|_| RgbaZ {
            color: Rgba::new(rng.random(), rng.random(), rng.random(), rng.random()),
            z: match rng.random_range(0..10) {
                0 => 0,
                1 => u16::MAX,
                _ => rng.random(),
            },
        })
        .collect()
}

/// Draws `tris` in order into a copy of `start` with `draw`, returns the
/// pixels.
fn render(
    start: &[RgbaZ],
    w: u16,
    h: u16,
    tris: &[Tri],
    mut draw: impl FnMut(&mut FrameBuf<'_>, &Tri),
) -> Vec<RgbaZ> {
    let mut px = start.to_vec();
    let mut frame = FrameBuf::new(&mut px, w, h).unwrap();
    for t in tris {
        draw(&mut frame, t);
    }
    px
}

/// Asserts two frames equal, naming the first pixel that differs.
#[track_caller]
fn assert_frames(got: &[RgbaZ], want: &[RgbaZ], w: u16, what: &str) {
    if let Some(i) = got.iter().zip(want).position(|(a, b)| a != b) {
        let w = usize::from(w);
        panic!(
            "{what}: pixel ({}, {}) is {:?}, expected {:?}",
            i % w,
            i / w,
            got[i],
            want[i]
        );
    }
}

/// Runs `$f::<M, S>(seed)` for both modes and 4, 6 and 8 subpixel bits.
macro_rules! every_config {
    ($f:ident) => {
        $f::<Exact, 4>(1);
        $f::<Exact, 6>(2);
        $f::<Exact, 8>(3);
        $f::<Fast, 4>(4);
        $f::<Fast, 6>(5);
        $f::<Fast, 8>(6);
    };
}

/// The hashes of the five entry points' frames (300 overlapping triangles
/// each), recorded from the draws before pixel operations existed.
fn recorded(seed: u64) -> [u64; 5] {
    match seed {
        1 => [
            0x62d4da809bac212,
            0x1c298b209f3a0b05,
            0xafe073ad54c00c72,
            0x641eb099b9cbfdc5,
            0xb0d52e6ee4fa12b2,
        ],
        2 => [
            0x444111e2639f3b20,
            0x39a34cc681582179,
            0x2cf2484d347e512c,
            0xb149accbe4ff1fd3,
            0xedf2b14ab824b0e5,
        ],
        3 => [
            0xc17ae4f1243198f1,
            0xe2ef36aacb3bffd,
            0xd915d535304cb2fb,
            0xc2beeec334dff16a,
            0x518edd2e58349b53,
        ],
        4 => [
            0x514b255ab2439376,
            0xd33a5f4a7a8f59b7,
            0x5605b10b9d0cc947,
            0x3594fef4a171531b,
            0xc12ddf0994161a41,
        ],
        5 => [
            0x309d907407197b9c,
            0x22bfbaf73973a1fc,
            0xcf9f519666b96f0e,
            0x4ce194638d4424f9,
            0xc1ecab9f08d2aff1,
        ],
        6 => [
            0x15ef37fcd3f9978a,
            0xf4ad1e27f1a7a276,
            0x93e5ca5ea240a3c5,
            0x5fa122a091deda93,
            0x2025bca1a5a4a104,
        ],
        _ => unreachable!(),
    }
}

/// The draws without `_ops`, and the `_ops` draws with the default (its
/// specialized and its general loop), give the frames recorded before pixel
/// operations existed.
#[test]
fn the_default_is_the_draws_before_pixel_ops() {
    fn run<M: Interpolation, const S: u32>(seed: u64) {
        let (w, h, tris) = scene::<S>(seed, 300);
        let clear = vec![RgbaZ::cleared(BACKGROUND); usize::from(w) * usize::from(h)];
        for (k, &e) in ENTRIES.iter().enumerate() {
            let what = format!("{e:?}, seed {seed}");
            let plain = render(&clear, w, h, &tris, |f, t| draw_default::<M, S>(f, t, e));
            let drawn = plain.iter().filter(|p| p.z != u16::MAX).count();
            assert!(drawn > plain.len() / 2, "{what}: only {drawn} pixels drawn");
            assert_eq!(hash(&plain), recorded(seed)[k], "{what}");
            for specialized in [true, false] {
                let ops = PixelOps {
                    specialized,
                    ..PixelOps::DEFAULT
                };
                let got = render(&clear, w, h, &tris, |f, t| draw_ops::<M, S>(f, t, e, ops));
                assert_frames(&got, &plain, w, &format!("{what}, {ops:?}"));
            }
        }
    }
    every_config!(run);
}

/// Every setting: the specialized loop equals the general one, bit for
/// bit, over a frame of random colors and depths.
#[test]
fn specialized_equals_general() {
    fn run<M: Interpolation, const S: u32>(seed: u64) {
        let (w, h, tris) = scene::<S>(seed + 100, 300);
        let start = random_frame(&mut Pcg64::seed_from_u64(seed), w, h);
        for e in ENTRIES {
            for ops in all_ops(true) {
                let general = PixelOps {
                    specialized: false,
                    ..ops
                };
                let want = render(&start, w, h, &tris, |f, t| {
                    draw_ops::<M, S>(f, t, e, general)
                });
                let got = render(&start, w, h, &tris, |f, t| draw_ops::<M, S>(f, t, e, ops));
                assert_frames(&got, &want, w, &format!("{e:?}, {ops:?}, seed {seed}"));
                assert_ne!(want, start, "{e:?}, {ops:?}: nothing drawn");
            }
        }
    }
    every_config!(run);
}

/// The triangles of a jittered grid mesh over the frame, each quad split in
/// two: by the fill rule no two cover one sample. Each corner moves by at
/// most 0.2 of a cell on each axis, at most 0.57 of the 0.71 from a corner
/// to the diagonal together with the diagonal's ends, so every quad stays
/// convex and its two triangles do not overlap. Vertex depths below 65535.
fn mesh(rng: &mut Pcg64, w: u16, h: u16, cells: (usize, usize)) -> Vec<Tri> {
    let (nx, ny) = cells;
    let (cw, ch) = (f64::from(w) / nx as f64, f64::from(h) / ny as f64);
    let mut grid =
        vec![vec![ScreenVertex::new(I16F16::ZERO, I16F16::ZERO, 0, Rgba::BLACK); nx + 1]; ny + 1];
    for (j, row) in grid.iter_mut().enumerate() {
        for (i, v) in row.iter_mut().enumerate() {
            let jitter = |rng: &mut Pcg64, edge: bool| {
                if edge {
                    0.0
                } else {
                    rng.random_range(-0.2..0.2)
                }
            };
            let x = (i as f64 + jitter(rng, i == 0 || i == nx)) * cw;
            let y = (j as f64 + jitter(rng, j == 0 || j == ny)) * ch;
            *v = ScreenVertex::new(
                I16F16::from_num(x),
                I16F16::from_num(y),
                rng.random_range(0..65535),
                Rgba::new(rng.random(), rng.random(), rng.random(), rng.random()),
            );
        }
    }
    let mut tris = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (a, b, c, d) = (
                grid[j][i],
                grid[j][i + 1],
                grid[j + 1][i],
                grid[j + 1][i + 1],
            );
            for v in [[a, b, c], [b, d, c]] {
                tris.push(Tri {
                    v,
                    cull: Cull::None,
                    intensity: [0; 3].map(|_| [0; 3].map(|_| rng.random_range(0..=65280u16))),
                    alpha: rng.random(),
                    linear: [0; 3].map(|_| [0; 3].map(|_| rng.random::<i32>() >> 2)),
                });
            }
        }
    }
    tris
}

/// `Write` equals `Test` where no two triangles overlap, over a freshly
/// cleared frame, with vertex depths below 65535.
#[test]
fn write_equals_test_on_disjoint_triangles() {
    fn run<M: Interpolation, const S: u32>(seed: u64) {
        let mut rng = Pcg64::seed_from_u64(seed + 200);
        let (w, h) = (61u16, 47u16);
        let clear = vec![RgbaZ::cleared(BACKGROUND); usize::from(w) * usize::from(h)];
        for cells in [(1, 1), (3, 2), (8, 6), (20, 15)] {
            let tris = mesh(&mut rng, w, h, cells);
            for e in ENTRIES {
                let test = render(&clear, w, h, &tris, |f, t| draw_default::<M, S>(f, t, e));
                let covered = test.iter().filter(|p| p.z != u16::MAX).count();
                assert!(covered > test.len() * 9 / 10, "{e:?}: {covered} covered");
                for specialized in [true, false] {
                    let ops = PixelOps {
                        depth: DepthMode::Write,
                        write_alpha: true,
                        specialized,
                    };
                    let got = render(&clear, w, h, &tris, |f, t| draw_ops::<M, S>(f, t, e, ops));
                    assert_frames(&got, &test, w, &format!("{e:?}, {ops:?}, {cells:?}"));
                }
            }
        }
    }
    every_config!(run);
}

/// `Off` leaves Z as it was and paints in order: its colors are those of
/// `Test` with each later triangle nearer than all before it. In exact mode
/// the triangles' own depths may be anything (Z affects only the choice of
/// word, which exact values do not depend on); in fast mode the word
/// decides the last bit, so both draw the same depths.
#[test]
fn off_paints_in_order_and_leaves_z() {
    fn run<M: Interpolation, const S: u32>(seed: u64) {
        let (w, h, tris) = scene::<S>(seed + 300, 300);
        let exact = core::any::type_name::<M>().ends_with("Exact");
        let start = random_frame(&mut Pcg64::seed_from_u64(seed + 300), w, h);
        // Depth 60000 - 150 k for triangle k: each nearer than the last.
        let painter: Vec<Tri> = tris
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let mut t = t.clone();
                for v in &mut t.v {
                    v.z = 60000 - 150 * k as u16;
                }
                t
            })
            .collect();
        let drawn_off = if exact { &tris } else { &painter };
        let far: Vec<RgbaZ> = start.iter().map(|p| RgbaZ::cleared(p.color)).collect();
        for e in ENTRIES {
            let reference = render(&far, w, h, &painter, |f, t| draw_default::<M, S>(f, t, e));
            for specialized in [true, false] {
                for write_alpha in [true, false] {
                    let ops = PixelOps {
                        depth: DepthMode::Off,
                        write_alpha,
                        specialized,
                    };
                    let got = render(&start, w, h, drawn_off, |f, t| {
                        draw_ops::<M, S>(f, t, e, ops)
                    });
                    for ((g, r), s) in got.iter().zip(&reference).zip(&start) {
                        let what = format!("{e:?}, {ops:?}");
                        assert_eq!(g.z, s.z, "{what}: Z changed");
                        let want_a = if write_alpha { r.color.a } else { s.color.a };
                        assert_eq!(
                            g.color,
                            Rgba {
                                a: want_a,
                                ..r.color
                            },
                            "{what}"
                        );
                    }
                }
            }
        }
    }
    every_config!(run);
}

/// `write_alpha = false` leaves A as it was and writes R, G, B and Z as
/// `true` does; where the drawn alpha equals the stored one (opaque
/// triangles over an opaque frame) the frames are equal.
#[test]
fn without_alpha_a_is_left_and_the_rest_written() {
    fn run<M: Interpolation, const S: u32>(seed: u64) {
        let (w, h, tris) = scene::<S>(seed + 400, 300);
        let start = random_frame(&mut Pcg64::seed_from_u64(seed + 400), w, h);
        // The same triangles and frame, every alpha 255.
        let opaque_start: Vec<RgbaZ> = start
            .iter()
            .map(|p| RgbaZ {
                color: Rgba { a: 255, ..p.color },
                ..*p
            })
            .collect();
        let opaque: Vec<Tri> = tris
            .iter()
            .map(|t| {
                let mut t = t.clone();
                t.alpha = 255;
                for v in &mut t.v {
                    v.color.a = 255;
                }
                t
            })
            .collect();
        for e in ENTRIES {
            // The linear shader's alpha is D's low byte, never the stored one.
            let opaque_entry = e != Entry::Linear;
            for ops in all_ops(true).into_iter().chain(all_ops(false)) {
                if ops.write_alpha {
                    continue;
                }
                let with_alpha = PixelOps {
                    write_alpha: true,
                    ..ops
                };
                let what = format!("{e:?}, {ops:?}");
                let want = render(&start, w, h, &tris, |f, t| {
                    draw_ops::<M, S>(f, t, e, with_alpha)
                });
                let got = render(&start, w, h, &tris, |f, t| draw_ops::<M, S>(f, t, e, ops));
                for ((g, r), s) in got.iter().zip(&want).zip(&start) {
                    assert_eq!(g.color.a, s.color.a, "{what}: A changed");
                    let want = RgbaZ {
                        color: Rgba {
                            a: s.color.a,
                            ..r.color
                        },
                        ..*r
                    };
                    assert_eq!(*g, want, "{what}");
                }
                if opaque_entry {
                    let want = render(&opaque_start, w, h, &opaque, |f, t| {
                        draw_ops::<M, S>(f, t, e, with_alpha)
                    });
                    let got = render(&opaque_start, w, h, &opaque, |f, t| {
                        draw_ops::<M, S>(f, t, e, ops)
                    });
                    assert_frames(&got, &want, w, &format!("{what}, opaque"));
                }
            }
        }
    }
    every_config!(run);
}

/// The three-channel Gouraud loop of `draw` (one alpha at all three
/// vertices) equals the four-channel general loop, triangle by triangle and
/// over overlapping sequences, for large triangles and slivers.
#[test]
fn constant_alpha_gouraud_equals_four_channels() {
    fn run<M: Interpolation, const S: u32>(seed: u64) {
        let (w, h, mut tris) = scene::<S>(seed + 500, 600);
        let mut rng = Pcg64::seed_from_u64(seed + 500);
        for t in &mut tris {
            let a = rng.random();
            for v in &mut t.v {
                v.color.a = a;
            }
        }
        let r = Rasterizer::<M, S>::new();
        let general = PixelOps {
            specialized: false,
            ..PixelOps::DEFAULT
        };
        let start = random_frame(&mut rng, w, h);
        for t in &tris[..100] {
            let one = [t.clone()];
            let three = render(&start, w, h, &one, |f, t| {
                r.draw(f, &t.v, Shading::Gouraud).unwrap()
            });
            let four = render(&start, w, h, &one, |f, t| {
                r.draw_ops(f, &t.v, Shading::Gouraud, general).unwrap()
            });
            assert_frames(&three, &four, w, &format!("{:?}", t.v));
        }
        let three = render(&start, w, h, &tris, |f, t| {
            r.draw(f, &t.v, Shading::Gouraud).unwrap()
        });
        let four = render(&start, w, h, &tris, |f, t| {
            r.draw_ops(f, &t.v, Shading::Gouraud, general).unwrap()
        });
        assert_frames(&three, &four, w, "sequence");
        assert_ne!(three, start);
    }
    every_config!(run);
}

/// `clear_color` sets R, G, B, A and leaves Z, on frames and bands alike;
/// a frame drawn with `Off` after it equals one drawn after a full clear,
/// in color, and bands of it equal the frame.
#[test]
fn clear_color_leaves_z_and_off_frames_need_no_depth_clear() {
    let mut rng = Pcg64::seed_from_u64(7);
    let (w, h) = (61u16, 47u16);
    let (_, _, tris) = scene::<4>(700, 200);
    let start = random_frame(&mut rng, w, h);
    let bg = Rgba::new(9, 8, 7, 6);
    let off = PixelOps {
        depth: DepthMode::Off,
        ..PixelOps::DEFAULT
    };
    let r = Rasterizer::<Fast, 4>::new();
    let mut stale = start.clone();
    let mut frame = FrameBuf::new(&mut stale, w, h).unwrap();
    frame.clear_color(bg);
    assert!(frame
        .pixels()
        .iter()
        .zip(&start)
        .all(|(p, s)| p.color == bg && p.z == s.z));
    for t in &tris {
        r.draw_ops(&mut frame, &t.v, Shading::Gouraud, off).unwrap();
    }
    let mut fresh = start.clone();
    let mut frame = FrameBuf::new(&mut fresh, w, h).unwrap();
    frame.clear(bg);
    for t in &tris {
        r.draw_ops(&mut frame, &t.v, Shading::Gouraud, off).unwrap();
    }
    for (s, f) in stale.iter().zip(&fresh) {
        assert_eq!(s.color, f.color);
    }
    // In bands of 10 rows over stale storage.
    let mut storage = random_frame(&mut rng, w, 10);
    for y0 in (0..h).step_by(10) {
        let mut band = Band::new(&mut storage, w, h, y0, 10).unwrap();
        let zs: Vec<u16> = band.pixels().iter().map(|p| p.z).collect();
        band.clear_color(bg);
        assert!(band
            .pixels()
            .iter()
            .zip(&zs)
            .all(|(p, &z)| p.color == bg && p.z == z));
        for t in &tris {
            r.draw_ops(&mut band, &t.v, Shading::Gouraud, off).unwrap();
        }
        for y in band.rows() {
            let row = &stale[usize::from(y) * usize::from(w)..][..usize::from(w)];
            let got = band.row(y).unwrap();
            assert!(
                got.iter().zip(row).all(|(g, s)| g.color == s.color),
                "row {y}"
            );
        }
    }
}
