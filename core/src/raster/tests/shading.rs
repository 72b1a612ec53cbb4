//! Depth test, flat and Gouraud values, fast against exact.

use super::*;

#[test]
fn depth_test_is_strict_less() {
    let raster = Rasterizer::<Exact, 4>::new();
    let col = |k: u8| Rgba::new(k, 255 - k, 7, 255);
    let palette = [b'a', b'b', b'c', b'd', b'e'].map(|l| (l, col(l)));
    let mut frame = Frame::<8, 8>::new(BG);
    let draw = |frame: &mut Frame<8, 8>, p: Pts, z: u16, l: u8| {
        raster
            .draw(frame, &uniform(p, z, col(l)), Shading::Flat)
            .unwrap();
    };
    // a at z = 100: i + j <= 6 (see scissored_to_the_frame, scaled).
    // b at z = 100: the upper-right half, i >= j (the diagonal y = x bounds
    // it on the left); where a wrote, equal Z fails, so b shows only where
    // i >= j and i + j >= 7.
    // c at z = 99: the lower-left half, j > i (the diagonal is its right
    // edge); it overwrites a there.
    draw(&mut frame, [(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)], 100, b'a');
    draw(&mut frame, [(0.0, 0.0), (8.0, 0.0), (8.0, 8.0)], 100, b'b');
    draw(&mut frame, [(0.0, 0.0), (8.0, 8.0), (0.0, 8.0)], 99, b'c');
    let abc = [
        "aaaaaaab", //
        "caaaaabb", "ccaaabbb", "cccabbbb", "ccccbbbb", "cccccbbb", "ccccccbb", "cccccccb",
    ];
    by_color(&frame, &palette).assert_is(abc);
    // Over the whole frame: z = 101 and z = 100 pass nowhere; z = 99 passes
    // only where 100 is stored (a and b), not over c's 99.
    let all = [(-8.0, -8.0), (24.0, -8.0), (-8.0, 24.0)];
    draw(&mut frame, all, 101, b'd');
    draw(&mut frame, all, 100, b'd');
    by_color(&frame, &palette).assert_is(abc);
    draw(&mut frame, all, 99, b'e');
    by_color(&frame, &palette).assert_is([
        "eeeeeeee", //
        "ceeeeeee", "cceeeeee", "ccceeeee", "cccceeee", "ccccceee", "ccccccee", "ccccccce",
    ]);
    // c wrote 99, and e wrote 99 over everything else.
    assert!(frame.pixels().all(|px| px.z == 99));
    // Z = 65535 never passes against a cleared frame.
    let mut cleared = Frame::<8, 8>::new(BG);
    draw(&mut cleared, all, Z_FAR, b'a');
    assert_eq!(cleared, Frame::new(BG));
}

#[test]
fn flat_uses_the_first_vertex_color() {
    // (0, 0), (8, 0), (0, 8) covers i + j <= 6. Depth is still interpolated:
    // z = 100 + 800 x / 8 + 1600 y / 8 = 100 + 100 x + 200 y, at a center
    // 250 + 100 i + 200 j, exactly.
    let p = [(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)];
    let z = [100, 900, 1700];
    let c = [
        Rgba::new(200, 0, 0, 255),
        Rgba::new(0, 200, 0, 128),
        Rgba::new(0, 0, 200, 1),
    ];
    for order in ORDERS {
        let v = order.map(|k| ScreenVertex::new(fx(p[k].0), fx(p[k].1), z[k], c[k]));
        let mut frame = Frame::<8, 8>::new(BG);
        Rasterizer::<Exact, 4>::new()
            .draw(&mut frame, &v, Shading::Flat)
            .unwrap();
        for (j, row) in frame.rows().iter().enumerate() {
            for (i, px) in row.iter().enumerate() {
                let expected = if i + j <= 6 {
                    RgbaZ {
                        color: c[order[0]],
                        z: 250 + 100 * i as u16 + 200 * j as u16,
                    }
                } else {
                    RgbaZ::cleared(BG)
                };
                assert_eq!(*px, expected, "pixel ({i}, {j}), order {order:?}");
            }
        }
    }
}

/// Draws `v` with Gouraud shading in every vertex order and checks the
/// `(pixel, expected)` values, all orders giving the same frame.
fn check_gouraud<M: Interpolation, const S: u32>(
    v: [ScreenVertex; 3],
    expect: &[((u16, u16), RgbaZ)],
) {
    let mut first: Option<Frame<8, 8>> = None;
    for order in ORDERS {
        let mut frame = Frame::<8, 8>::new(BG);
        Rasterizer::<M, S>::new()
            .draw(&mut frame, &order.map(|k| v[k]), Shading::Gouraud)
            .unwrap();
        for &((i, j), px) in expect {
            assert_eq!(
                frame.pixel(i, j),
                Some(px),
                "pixel ({i}, {j}), order {order:?}"
            );
        }
        match &first {
            None => first = Some(frame),
            Some(f) => assert!(*f == frame, "order {order:?} changes the frame"),
        }
    }
}

#[test]
fn gouraud_values_on_a_right_triangle() {
    // v0 = (0, 0), v1 = (8, 0), v2 = (0, 8): the weights at (x, y) are
    // w1 = x / 8, w2 = y / 8, w0 = 1 - (x + y) / 8. Per channel (v0, v1, v2):
    // r (0, 255, 0):    255 x / 8
    // g (0, 0, 200):    25 y
    // b (100, 0, 0):    100 - 12.5 (x + y)
    // a (255, 51, 255): 255 - 25.5 x
    // z (1000, 1004, 1012): 1000 + x / 2 + 1.5 y
    // rounded half up. At the centers of
    // (0, 0): r 15.9375 -> 16, g 12.5 -> 13, b 87.5 -> 88, a 242.25 -> 242, z 1001
    // (3, 2): r 111.5625 -> 112, g 62.5 -> 63, b 25, a 165.75 -> 166, z 1005.5 -> 1006
    // (6, 0): r 207.1875 -> 207, g 12.5 -> 13, b 12.5 -> 13, a 89.25 -> 89, z 1004
    // (0, 6): r 15.9375 -> 16, g 162.5 -> 163, b 12.5 -> 13, a 242.25 -> 242, z 1010
    let v = [
        ScreenVertex::new(fx(0.0), fx(0.0), 1000, Rgba::new(0, 0, 100, 255)),
        ScreenVertex::new(fx(8.0), fx(0.0), 1004, Rgba::new(255, 0, 0, 51)),
        ScreenVertex::new(fx(0.0), fx(8.0), 1012, Rgba::new(0, 200, 0, 255)),
    ];
    let px = |r, g, b, a, z| RgbaZ {
        color: Rgba::new(r, g, b, a),
        z,
    };
    let expect = [
        ((0, 0), px(16, 13, 88, 242, 1001)),
        ((3, 2), px(112, 63, 25, 166, 1006)),
        ((6, 0), px(207, 13, 13, 89, 1004)),
        ((0, 6), px(16, 163, 13, 242, 1010)),
        // (1, 6) has i + j = 7: on the hypotenuse, a right edge, not drawn.
        ((1, 6), RgbaZ::cleared(BG)),
    ];
    check_gouraud::<Exact, 4>(v, &expect);
    check_gouraud::<Exact, 8>(v, &expect);
}

#[test]
fn gouraud_values_on_a_general_triangle() {
    // v0 = (1, 1), v1 = (7, 2), v2 = (2, 7); twice the area
    // D = (7 - 1)(7 - 1) - (2 - 1)(2 - 1) = 35. The weight of v_k at p is
    // E(opposite edge, p) / D with E(a, b, p) = (b - a) x (p - a):
    // (3, 3), p = (3.5, 3.5): E12 = 10, E20 = 12.5, E01 = 12.5
    // (5, 2), p = (5.5, 2.5): E12 = 5,  E20 = 25.5, E01 = 4.5
    // (2, 5), p = (2.5, 5.5): E12 = 5,  E20 = 4.5,  E01 = 25.5
    // Channels (v0, v1, v2): r (255, 0, 0), g (0, 255, 0), b (0, 0, 140),
    // a 255, z (35000, 7, 0):
    // (3, 3): r 2550/35 = 72.86 -> 73, g 3187.5/35 = 91.07 -> 91,
    //         b 1750/35 = 50, z (350000 + 87.5)/35 = 10002.5 -> 10003
    // (5, 2): r 1275/35 = 36.43 -> 36, g 6502.5/35 = 185.79 -> 186,
    //         b 630/35 = 18, z (175000 + 178.5)/35 = 5005.1 -> 5005
    // (2, 5): r 36, g 1147.5/35 = 32.79 -> 33, b 3570/35 = 102,
    //         z (175000 + 31.5)/35 = 5000.9 -> 5001
    let v = [
        ScreenVertex::new(fx(1.0), fx(1.0), 35000, Rgba::new(255, 0, 0, 255)),
        ScreenVertex::new(fx(7.0), fx(2.0), 7, Rgba::new(0, 255, 0, 255)),
        ScreenVertex::new(fx(2.0), fx(7.0), 0, Rgba::new(0, 0, 140, 255)),
    ];
    let px = |r, g, b, z| RgbaZ {
        color: Rgba::new(r, g, b, 255),
        z,
    };
    let expect = [
        ((3, 3), px(73, 91, 50, 10003)),
        ((5, 2), px(36, 186, 18, 5005)),
        ((2, 5), px(36, 33, 102, 5001)),
    ];
    check_gouraud::<Exact, 4>(v, &expect);
    check_gouraud::<Exact, 6>(v, &expect);
}

/// A deterministic 64-bit linear congruential generator (Knuth's MMIX
/// constants), so the core's tests need no dependency.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 33) as u32
    }

    /// Uniform-ish in `lo..hi` (the bias of the modulo does not matter here).
    fn range(&mut self, lo: i32, hi: i32) -> i32 {
        lo + (self.next() % (hi - lo) as u32) as i32
    }
}

/// Exact against the rational interpolant and Fast within 1 of Exact, for
/// random triangles off the subpixel grid; returns the pixels compared.
fn fast_against_exact<const S: u32>(seed: u64) -> u32 {
    let mut rng = Lcg(seed);
    let mut compared = 0;
    for _ in 0..150 {
        // Positions in [-4, 20) x [-4, 16) pixels with any 2^-16 fraction.
        let pos = |rng: &mut Lcg, hi: i32| I16F16::from_bits(rng.range(-4 << 16, hi << 16));
        let v: [ScreenVertex; 3] = core::array::from_fn(|_| {
            let c = Rgba::new(
                rng.next() as u8,
                rng.next() as u8,
                rng.next() as u8,
                rng.next() as u8,
            );
            let z = rng.range(0, 65535) as u16;
            ScreenVertex::new(pos(&mut rng, 20), pos(&mut rng, 16), z, c)
        });
        let mut exact = Frame::<16, 12>::new(BG);
        let mut fast = Frame::<16, 12>::new(BG);
        Rasterizer::<Exact, S>::new()
            .draw(&mut exact, &v, Shading::Gouraud)
            .unwrap();
        Rasterizer::<Fast, S>::new()
            .draw(&mut fast, &v, Shading::Gouraud)
            .unwrap();
        // The contract's snapping and edge functions, in subpixel units.
        let snap = |c: I16F16| (i64::from(c.to_bits()) + (1 << (15 - S))) >> (16 - S);
        let p: [(i64, i64); 3] = v.map(|v| (snap(v.x), snap(v.y)));
        let e = |a: (i64, i64), b: (i64, i64), q: (i64, i64)| {
            (b.0 - a.0) * (q.1 - a.1) - (b.1 - a.1) * (q.0 - a.0)
        };
        let d = e(p[0], p[1], p[2]);
        for j in 0..12u16 {
            for i in 0..16u16 {
                let (ex, fa) = (exact.pixel(i, j).unwrap(), fast.pixel(i, j).unwrap());
                assert_eq!(
                    ex == RgbaZ::cleared(BG),
                    fa == RgbaZ::cleared(BG),
                    "coverage at ({i}, {j}) of {v:?}"
                );
                if ex == RgbaZ::cleared(BG) {
                    continue;
                }
                compared += 1;
                let q = (
                    (2 * i64::from(i) + 1) << (S - 1),
                    (2 * i64::from(j) + 1) << (S - 1),
                );
                let w = [e(p[1], p[2], q), e(p[2], p[0], q), e(p[0], p[1], q)];
                // floor(N / D + 1/2) = floor((2N + D) / 2D); signs of N and D
                // agree for a covered sample whatever the winding.
                let at = |a: [i64; 3]| {
                    let (n, d) = if d < 0 {
                        (-(w[0] * a[0] + w[1] * a[1] + w[2] * a[2]), -d)
                    } else {
                        (w[0] * a[0] + w[1] * a[1] + w[2] * a[2], d)
                    };
                    (2 * n + d).div_euclid(2 * d)
                };
                let chan = |f: fn(&ScreenVertex) -> u8| at(v.each_ref().map(|v| i64::from(f(v))));
                let want = [
                    at(v.map(|v| i64::from(v.z))),
                    chan(|v| v.color.r),
                    chan(|v| v.color.g),
                    chan(|v| v.color.b),
                    chan(|v| v.color.a),
                ];
                let values = |px: RgbaZ| {
                    [
                        px.z,
                        px.color.r.into(),
                        px.color.g.into(),
                        px.color.b.into(),
                        px.color.a.into(),
                    ]
                    .map(i64::from)
                };
                assert_eq!(values(ex), want, "exact at ({i}, {j}) of {v:?}");
                let close = values(fa)
                    .iter()
                    .zip(&want)
                    .all(|(f, x)| (f - x).abs() <= 1);
                assert!(
                    close,
                    "fast {:?} vs exact {want:?} at ({i}, {j}) of {v:?}",
                    values(fa)
                );
            }
        }
    }
    compared
}

#[test]
fn fast_is_within_one_of_exact() {
    // Enough triangles reach into the frame that thousands of samples are
    // compared for each subpixel precision.
    assert!(fast_against_exact::<4>(1) > 2000);
    assert!(fast_against_exact::<8>(2) > 2000);
}
