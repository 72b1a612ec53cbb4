//! The 3D entry points: cull rules, coverage and depth identical to `draw`,
//! 8.8 intensities against the exact rational interpolant, linear numerators
//! against a direct evaluation of the edge functions, the depth test before
//! the shader.
//!
//! Everything here is integer: expected values are computed in `i128` from
//! the snapped vertices, with edge functions written out independently of
//! the rasterizer's.

use super::*;
use crate::raster::{Cull, Position, INTENSITY_MAX, LINEAR_MAX};

/// A position at `(x, y)` in sixteenths of a pixel.
fn at16(x: i32, y: i32, z: u16) -> Position {
    Position::new(I16F16::from_bits(x << 12), I16F16::from_bits(y << 12), z)
}

/// A deterministic 64-bit linear congruential generator (Knuth's MMIX
/// constants).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 33) as u32
    }

    fn range(&mut self, lo: i32, hi: i32) -> i32 {
        lo + (self.next() % (hi - lo) as u32) as i32
    }

    /// A triangle in `[-4, 20) x [-4, 16)` pixels (around a 16 x 12 frame)
    /// with any `2^-16` fraction and any depths.
    fn triangle(&mut self) -> [Position; 3] {
        core::array::from_fn(|_| {
            let x = I16F16::from_bits(self.range(-4 << 16, 20 << 16));
            let y = I16F16::from_bits(self.range(-4 << 16, 16 << 16));
            Position::new(x, y, self.range(0, 65535) as u16)
        })
    }
}

/// The contract's snapping, in units of `2^-S` pixel.
fn snap<const S: u32>(p: &Position) -> (i128, i128) {
    let s = |c: I16F16| (i128::from(c.to_bits()) + (1 << (15 - S))) >> (16 - S);
    (s(p.x), s(p.y))
}

/// `E(a, b, q) = (b - a) x (q - a)`, twice the signed area of `(a, b, q)`.
fn edge(a: (i128, i128), b: (i128, i128), q: (i128, i128)) -> i128 {
    (b.0 - a.0) * (q.1 - a.1) - (b.1 - a.1) * (q.0 - a.0)
}

/// Pixel `(i, j)`'s sample in units of `2^-S` pixel.
fn sample<const S: u32>(i: u16, j: u16) -> (i128, i128) {
    (
        (2 * i128::from(i) + 1) << (S - 1),
        (2 * i128::from(j) + 1) << (S - 1),
    )
}

/// Twice the signed area of the snapped triangle and its edge functions
/// opposite each vertex at pixel `(i, j)`, in the caller's order.
fn weights<const S: u32>(pos: &[Position; 3], i: u16, j: u16) -> (i128, [i128; 3]) {
    let p = pos.each_ref().map(snap::<S>);
    let q = sample::<S>(i, j);
    let area = edge(p[0], p[1], p[2]);
    (
        area,
        [
            edge(p[1], p[2], q),
            edge(p[2], p[0], q),
            edge(p[0], p[1], q),
        ],
    )
}

/// The same positions as colorless screen vertices.
fn vertices(pos: &[Position; 3], color: Rgba) -> [ScreenVertex; 3] {
    pos.map(|p| ScreenVertex::new(p.x, p.y, p.z, color))
}

/// Opaque white.
const WHITE: Rgba = Rgba::new(255, 255, 255, 255);

const ALL_CULLS: [Cull; 3] = [Cull::Back, Cull::Front, Cull::None];

#[test]
fn back_is_the_default() {
    assert_eq!(Cull::default(), Cull::Back);
}

#[test]
fn cull_rules_on_both_windings() {
    let red = Rgba::new(255, 0, 0, 255);
    // (0, 0), (8, 0), (0, 8): area2 = 8 * 8 > 0 with y down, clockwise on
    // screen: a back face. Reversed it is a front face.
    let cw = [at16(0, 0, 10), at16(128, 0, 10), at16(0, 128, 10)];
    let ccw = [cw[0], cw[2], cw[1]];
    for (tri, front) in [(cw, false), (ccw, true)] {
        for rot in 0..3 {
            let tri = [tri[rot], tri[(rot + 1) % 3], tri[(rot + 2) % 3]];
            for cull in ALL_CULLS {
                let kept = match cull {
                    Cull::Back => front,
                    Cull::Front => !front,
                    Cull::None => true,
                };
                let r = Rasterizer::<Exact, 4>::new();
                let mut a = Frame::<8, 8>::new(BG);
                let mut b = Frame::<8, 8>::new(BG);
                let mut c = Frame::<8, 8>::new(BG);
                assert_eq!(r.draw_flat(&mut a, &tri, cull, red), Ok(kept));
                let lit = r.draw_intensity(&mut b, &tri, cull, &[[INTENSITY_MAX, 0, 0]; 3], 255);
                assert_eq!(lit, Ok(kept));
                let mut calls = 0;
                let lin = r.draw_linear(&mut c, &tri, cull, &[[0i32; 3]; 3], |_| {
                    |_: &[i64; 3]| {
                        calls += 1;
                        red
                    }
                });
                assert_eq!(lin, Ok(kept));
                // Kept: i + j <= 6, 28 pixels, each shaded once.
                assert_eq!(calls, if kept { 28 } else { 0 });
                for f in [&a, &b, &c] {
                    let written = f.pixels().filter(|px| px.z != Z_FAR).count();
                    assert_eq!(written, if kept { 28 } else { 0 }, "{cull:?} {tri:?}");
                    if kept {
                        assert_eq!(f.pixel(0, 0).unwrap(), RgbaZ { color: red, z: 10 });
                    }
                }
            }
        }
    }
}

#[test]
fn culling_uses_the_snapped_triangle() {
    let r = Rasterizer::<Exact, 4>::new();
    let white = WHITE;
    // Exactly collinear, and collinear only after snapping: (4, 1/64) snaps
    // to (4, 0) on the 1/16 grid. Zero area is culled whatever the rule.
    let third = Position::new(I16F16::from_num(4), I16F16::from_bits(1 << 10), 5);
    let degenerate = [
        [at16(0, 0, 5), at16(64, 64, 5), at16(128, 128, 5)],
        [at16(0, 0, 5), at16(128, 0, 5), third],
        [at16(0, 0, 5), at16(128, 0, 5), at16(0, 0, 5)],
    ];
    for tri in degenerate {
        for order in ORDERS {
            let tri = order.map(|k| tri[k]);
            for cull in ALL_CULLS {
                let mut f = Frame::<8, 8>::new(BG);
                assert_eq!(r.draw_flat(&mut f, &tri, cull, white), Ok(false));
                let i = r.draw_intensity(&mut f, &tri, cull, &[[1, 2, 3]; 3], 9);
                assert_eq!(i, Ok(false));
                let l = r.draw_linear(&mut f, &tri, cull, &[[1]; 3], |_| |_: &[i64; 1]| white);
                assert_eq!(l, Ok(false));
                assert_eq!(f, Frame::new(BG));
            }
        }
    }
    // Unsnapped, (0, 0), (8, 1/64), (16, 0) is a front face (its area is
    // negative), which Cull::Back would keep; snapped it is collinear, and
    // culled by every rule.
    let sliver = [
        at16(0, 0, 5),
        Position::new(I16F16::from_num(8), I16F16::from_bits(1 << 10), 5),
        at16(256, 0, 5),
    ];
    let mut f = Frame::<8, 8>::new(BG);
    assert_eq!(r.draw_flat(&mut f, &sliver, Cull::Back, white), Ok(false));
    assert_eq!(r.draw_flat(&mut f, &sliver, Cull::None, white), Ok(false));
    // Kept off the target: Ok(true), nothing written; culled off the
    // target: Ok(false).
    let away = [at16(320, 0, 5), at16(320, 64, 5), at16(384, 0, 5)];
    let mut f = Frame::<8, 8>::new(BG);
    assert_eq!(r.draw_flat(&mut f, &away, Cull::Back, white), Ok(true));
    assert_eq!(r.draw_flat(&mut f, &away, Cull::Front, white), Ok(false));
    let mut nothing: [RgbaZ; 0] = [];
    let mut none = crate::target::FrameBuf::new(&mut nothing, 0, 5).unwrap();
    assert_eq!(r.draw_flat(&mut none, &away, Cull::Back, white), Ok(true));
    assert_eq!(r.draw_flat(&mut none, &away, Cull::Front, white), Ok(false));
    assert_eq!(f, Frame::new(BG));
}

#[test]
fn errors_are_those_of_draw() {
    let r = Rasterizer::<Exact, 8>::new();
    // S = 8: the band is 64 px around the frame's center (4, 4).
    let far = [at16(0, 0, 5), at16(16 * 70, 0, 5), at16(0, 16, 5)];
    let mut f = Frame::<8, 8>::new(BG);
    for cull in ALL_CULLS {
        let e = Err(RasterError::OutsideGuardBand);
        assert_eq!(r.draw_flat(&mut f, &far, cull, WHITE), e);
        assert_eq!(r.draw_intensity(&mut f, &far, cull, &[[0; 3]; 3], 0), e);
        let l = r.draw_linear(&mut f, &far, cull, &[[0]; 3], |_| |_: &[i64; 1]| BG);
        assert_eq!(l, e);
    }
    let mut big = [RgbaZ::cleared(BG); 130];
    let mut wide = crate::target::FrameBuf::new(&mut big, 130, 1).unwrap();
    let tri = [at16(0, 0, 5), at16(16, 0, 5), at16(0, 16, 5)];
    let e = Err(RasterError::TargetTooLarge);
    assert_eq!(r.draw_flat(&mut wide, &tri, Cull::None, WHITE), e);
    assert_eq!(f, Frame::new(BG));
}

/// Compares every entry point's written pixels with `draw`'s for random
/// triangles; returns the pixels compared.
fn coverage_as_draw<M: Interpolation, const S: u32>(seed: u64) -> u32 {
    let mut rng = Rng(seed);
    let r = Rasterizer::<M, S>::new();
    let color = Rgba::new(1, 2, 3, 4);
    let mut compared = 0;
    for _ in 0..200 {
        let pos = rng.triangle();
        let mut want = Frame::<16, 12>::new(BG);
        r.draw(&mut want, &vertices(&pos, color), Shading::Flat)
            .unwrap();
        let area = weights::<S>(&pos, 0, 0).0;
        for cull in ALL_CULLS {
            let kept =
                area != 0 && !(cull == Cull::Back && area > 0 || cull == Cull::Front && area < 0);
            let mut flat = Frame::<16, 12>::new(BG);
            let mut lit = Frame::<16, 12>::new(BG);
            let mut lin = Frame::<16, 12>::new(BG);
            assert_eq!(r.draw_flat(&mut flat, &pos, cull, color), Ok(kept));
            let i = [[100, 200, 300]; 3];
            assert_eq!(r.draw_intensity(&mut lit, &pos, cull, &i, 7), Ok(kept));
            let l = r.draw_linear(&mut lin, &pos, cull, &[[5, -5]; 3], |_| {
                |_: &[i64; 2]| color
            });
            assert_eq!(l, Ok(kept));
            for j in 0..12 {
                for i in 0..16 {
                    let w = want.pixel(i, j).unwrap();
                    let expect = |c: Rgba| {
                        if kept && w.z != Z_FAR {
                            RgbaZ { color: c, z: w.z }
                        } else {
                            RgbaZ::cleared(BG)
                        }
                    };
                    assert_eq!(flat.pixel(i, j), Some(expect(color)), "{pos:?} {cull:?}");
                    // 300 / 256 = 1.17 rounds to 1 byte; 100 to 0, 200 to 1.
                    let grey = Rgba::new(0, 1, 1, 7);
                    assert_eq!(lit.pixel(i, j), Some(expect(grey)), "{pos:?} {cull:?}");
                    assert_eq!(lin.pixel(i, j), Some(expect(color)), "{pos:?} {cull:?}");
                    compared += u32::from(kept && w.z != Z_FAR);
                }
            }
        }
    }
    compared
}

#[test]
fn coverage_and_depth_are_those_of_draw() {
    assert!(coverage_as_draw::<Exact, 4>(11) > 2000);
    assert!(coverage_as_draw::<Fast, 4>(12) > 2000);
    assert!(coverage_as_draw::<Exact, 8>(13) > 2000);
    assert!(coverage_as_draw::<Fast, 6>(14) > 2000);
}

/// Checks 8.8 intensities against the rational interpolant for random
/// triangles and intensities (some above `INTENSITY_MAX`); returns the
/// samples compared and the largest `|256 byte - N / D|` in 8.8 units, as
/// the rational `(num, den)` of the worst sample.
fn intensities<M: Interpolation, const S: u32>(seed: u64, exact: bool) -> (u32, (i128, i128)) {
    let mut rng = Rng(seed);
    let r = Rasterizer::<M, S>::new();
    let mut compared = 0;
    let mut worst = (0i128, 1i128);
    for _ in 0..200 {
        let pos = rng.triangle();
        let raw: [[u16; 3]; 3] = core::array::from_fn(|_| {
            core::array::from_fn(|_| match rng.next() % 8 {
                0 => INTENSITY_MAX,
                1 => u16::MAX - rng.range(0, 255) as u16, // clipped to 65280
                2 => 0,
                _ => rng.range(0, 65281) as u16,
            })
        });
        let alpha = rng.next() as u8;
        let mut f = Frame::<16, 12>::new(BG);
        let kept = r.draw_intensity(&mut f, &pos, Cull::None, &raw, alpha);
        assert!(kept.is_ok());
        let a = raw.map(|v| v.map(|c| i128::from(c.min(INTENSITY_MAX))));
        for j in 0..12 {
            for i in 0..16 {
                let px = f.pixel(i, j).unwrap();
                if px.z == Z_FAR {
                    continue;
                }
                compared += 1;
                assert_eq!(px.color.a, alpha);
                let (area, e) = weights::<S>(&pos, i, j);
                let (sign, d) = (area.signum(), area.abs());
                let bytes = [px.color.r, px.color.g, px.color.b];
                for c in 0..3 {
                    // The interpolant in 8.8 units is n / d.
                    let n = sign * (e[0] * a[0][c] + e[1] * a[1][c] + e[2] * a[2][c]);
                    assert!((0..=i128::from(INTENSITY_MAX) * d).contains(&n));
                    let b = i128::from(bytes[c]);
                    if exact {
                        // q = floor(n / d + 1/2), byte = (q + 128) >> 8.
                        let q = (2 * n + d).div_euclid(2 * d);
                        assert_eq!(b, (q + 128) >> 8, "{pos:?} {raw:?} ({i}, {j}) {c}");
                        // |256 b - n / d| <= 128 + 1/2.
                        assert!((512 * b * d - 2 * n).abs() <= 257 * d);
                    } else {
                        // |256 b - n / d| < 128 + 1.
                        assert!((256 * b * d - n).abs() < 129 * d, "{pos:?} ({i}, {j})");
                    }
                    let err = (256 * b * d - n).abs();
                    if err * worst.1 > worst.0 * d {
                        worst = (err, d);
                    }
                }
            }
        }
    }
    (compared, worst)
}

#[test]
fn intensities_round_the_rational_interpolant() {
    for (compared, (n, d)) in [
        intensities::<Exact, 4>(21, true),
        intensities::<Exact, 8>(22, true),
    ] {
        assert!(compared > 2000);
        // The bound 128.5 (in 8.8 units) is approached.
        assert!(n * 2 <= 257 * d && n * 100 > 12_700 * d, "{n} / {d}");
    }
    for (compared, (n, d)) in [
        intensities::<Fast, 4>(23, false),
        intensities::<Fast, 6>(24, false),
    ] {
        assert!(compared > 2000);
        assert!(n < 129 * d && n * 100 > 12_700 * d, "{n} / {d}");
    }
}

#[test]
fn intensities_are_clipped_and_reach_255() {
    // Every input at or above 65280 reads as 255.0: the bytes are 255 and
    // 128 (32768 + 128 >> 8) everywhere, in both modes.
    let tri = [at16(0, 0, 9), at16(0, 128, 9), at16(128, 0, 9)];
    let i = [
        [u16::MAX, 32768, INTENSITY_MAX],
        [65281, 32768, u16::MAX],
        [INTENSITY_MAX, 32768, 65400],
    ];
    let mut e = Frame::<8, 8>::new(BG);
    let mut f = Frame::<8, 8>::new(BG);
    assert_eq!(
        Rasterizer::<Exact, 4>::new().draw_intensity(&mut e, &tri, Cull::Back, &i, 3),
        Ok(true)
    );
    assert_eq!(
        Rasterizer::<Fast, 4>::new().draw_intensity(&mut f, &tri, Cull::Back, &i, 3),
        Ok(true)
    );
    for frame in [e, f] {
        assert_eq!(frame.pixels().filter(|p| p.z != Z_FAR).count(), 28);
        let want = Rgba::new(255, 128, 255, 3);
        assert!(frame.pixels().all(|p| p.z == Z_FAR || p.color == want));
    }
    // A hand-worked sample: (0, 0) -> 0, (8, 0) -> 65280 in red, pixel (3, 0)
    // at x = 3.5: 65280 * 7 / 16 = 28560 = 111.5625 bytes -> 112.
    let tri = [at16(0, 0, 9), at16(0, 128, 9), at16(128, 0, 9)];
    let i = [[0; 3], [0; 3], [INTENSITY_MAX, 0, 0]];
    let mut e = Frame::<8, 8>::new(BG);
    Rasterizer::<Exact, 4>::new()
        .draw_intensity(&mut e, &tri, Cull::Back, &i, 255)
        .unwrap();
    assert_eq!(e.pixel(3, 0).unwrap().color, Rgba::new(112, 0, 0, 255));
}

/// The numerators seen at each covered sample against a direct evaluation;
/// `big` picks triangles reaching across the guard band with components
/// near and beyond `±LINEAR_MAX`. Returns the samples compared.
fn numerators<M: Interpolation, const S: u32, const N: usize>(seed: u64, big: bool) -> u32 {
    let mut rng = Rng(seed);
    let r = Rasterizer::<M, S>::new();
    let band = Rasterizer::<M, S>::GUARD_BAND;
    let mut compared = 0;
    for _ in 0..100 {
        let pos = if big {
            // Vertices anywhere in the band around the frame's center (8, 6).
            core::array::from_fn(|_| {
                let c = |rng: &mut Rng, o: i32| {
                    I16F16::from_bits(rng.range((o - band + 1) << 16, (o + band - 1) << 16))
                };
                Position::new(c(&mut rng, 8), c(&mut rng, 6), rng.range(0, 65535) as u16)
            })
        } else {
            rng.triangle()
        };
        let values: [[i32; N]; 3] = core::array::from_fn(|_| {
            core::array::from_fn(|_| match (big, rng.next() % 4) {
                (true, 0) => i32::MAX,
                (true, 1) => i32::MIN,
                (true, 2) => -LINEAR_MAX,
                (true, _) => LINEAR_MAX - rng.range(0, 1000),
                (false, _) => rng.range(-1000, 1000),
            })
        });
        // Each shaded sample gets a serial number in its color; the
        // numerators are kept by serial number.
        let mut seen = [[0i64; N]; 192];
        let mut calls = 0usize;
        let mut denominator = 0;
        let mut f = Frame::<16, 12>::new(BG);
        let kept = r.draw_linear(&mut f, &pos, Cull::None, &values, |d| {
            denominator = d;
            |l: &[i64; N]| {
                seen[calls] = *l;
                calls += 1;
                Rgba::new(calls as u8, 0, 0, 255)
            }
        });
        assert!(kept.is_ok());
        let a = values.map(|v| v.map(|c| i128::from(c.clamp(-LINEAR_MAX, LINEAR_MAX))));
        let mut shaded = 0;
        for j in 0..12 {
            for i in 0..16 {
                let px = f.pixel(i, j).unwrap();
                if px.z == Z_FAR {
                    continue;
                }
                shaded += 1;
                let (area, e) = weights::<S>(&pos, i, j);
                assert_eq!(i128::from(denominator), area.abs());
                let l = seen[usize::from(px.color.r) - 1];
                for c in 0..N {
                    // Weights of the caller's vertices: the edge functions
                    // of its order, made positive inside.
                    let want = area.signum() * (e[0] * a[0][c] + e[1] * a[1][c] + e[2] * a[2][c]);
                    assert_eq!(i128::from(l[c]), want, "{pos:?} ({i}, {j}) {c}");
                }
            }
        }
        assert_eq!(shaded, calls);
        compared += calls as u32;
    }
    compared
}

#[test]
fn linear_numerators_are_exact() {
    assert!(numerators::<Exact, 4, 3>(31, false) > 1000);
    assert!(numerators::<Fast, 8, 6>(32, false) > 1000);
    assert!(numerators::<Exact, 4, 3>(33, true) > 1000);
    assert!(numerators::<Fast, 4, 6>(34, true) > 1000);
    assert!(numerators::<Exact, 8, 1>(35, true) > 1000);
}

#[test]
fn numerators_follow_the_callers_vertices() {
    // (0, 0) -> a0 = 16, (8, 0) -> a1 = 0, (0, 8) -> a2 = 0: the value at
    // pixel (0, 0), sampled at (1/2, 1/2), is 16 (1 - 1/16 - 1/16) = 14, and
    // D = 2 * 32 px^2 = 64 * 256 units^2 at S = 4. Both windings and all
    // rotations give the same L = 14 D at that sample.
    let p = [at16(0, 0, 3), at16(128, 0, 3), at16(0, 128, 3)];
    let a = [[16], [0], [0]];
    for order in ORDERS {
        let pos = order.map(|k| p[k]);
        let values = order.map(|k| a[k]);
        let mut f = Frame::<1, 1>::new(BG);
        let mut got = None;
        let drawn =
            Rasterizer::<Exact, 4>::new().draw_linear(&mut f, &pos, Cull::None, &values, |d| {
                assert_eq!(d, 64 * 256);
                |l: &[i64; 1]| {
                    got = Some(l[0]);
                    WHITE
                }
            });
        assert_eq!(drawn, Ok(true));
        assert_eq!(got, Some(14 * 64 * 256), "order {order:?}");
    }
}

#[test]
fn hidden_samples_are_not_shaded() {
    let r = Rasterizer::<Exact, 4>::new();
    let near = Rgba::new(1, 1, 1, 255);
    // The frame's upper-left half, i + j <= 6, at z = 1000.
    let mut f = Frame::<8, 8>::new(BG);
    let half = [at16(0, 0, 1000), at16(0, 128, 1000), at16(128, 0, 1000)];
    assert_eq!(r.draw_flat(&mut f, &half, Cull::Back, near), Ok(true));
    // The whole frame at z = 1000: equal depth fails where the half wrote,
    // so only the other 36 samples are shaded.
    let all = [
        at16(-128, -128, 1000),
        at16(-128, 384, 1000),
        at16(384, -128, 1000),
    ];
    let mut calls = 0;
    let far = Rgba::new(2, 2, 2, 255);
    r.draw_linear(&mut f, &all, Cull::Back, &[[0]; 3], |_| {
        |_: &[i64; 1]| {
            calls += 1;
            far
        }
    })
    .unwrap();
    assert_eq!(calls, 36);
    let count = |f: &Frame<8, 8>, c: Rgba| f.pixels().filter(|p| p.color == c).count();
    assert_eq!((count(&f, near), count(&f, far)), (28, 36));
    // Depth varies across the triangle: (0, -8) and (0, 32) at z = 0,
    // (16, -8) at 4000, so z = 250 x, covering the whole frame. At the
    // centers 250 (i + 1/2) < 1000, the stored depth everywhere, for
    // columns 0..=3 only.
    let ramp = [at16(0, -128, 0), at16(0, 512, 0), at16(256, -128, 4000)];
    let mut calls = 0;
    let ramp_color = Rgba::new(3, 3, 3, 255);
    r.draw_linear(&mut f, &ramp, Cull::Back, &[[0]; 3], |_| {
        |_: &[i64; 1]| {
            calls += 1;
            ramp_color
        }
    })
    .unwrap();
    let shaded = f.pixels().filter(|p| p.color == ramp_color).count();
    assert_eq!(calls, shaded);
    for (j, row) in f.rows().iter().enumerate() {
        for (i, px) in row.iter().enumerate() {
            assert_eq!(px.color == ramp_color, i <= 3, "({i}, {j})");
        }
    }
}
