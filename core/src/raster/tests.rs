//! Fill-rule tests against ASCII pictures, in the manner of embedded-graphics'
//! `MockDisplay`.
//!
//! A picture has one character per pixel: `.` where no triangle wrote, the
//! triangle's label where exactly one did, `#` where more than one did (never
//! expected). Each triangle is drawn alone into a fresh frame, in all six
//! vertex orders (both windings, every rotation), which must agree; the
//! pictures are then overlaid. Every expected picture and value is worked out
//! by hand from the contract in the comment above it.
//!
//! The contract used throughout (DESIGN.md): pixel `(i, j)` is sampled at
//! `(i + 1/2, j + 1/2)`, x right, y down. A sample is inside when it is
//! strictly inside all three edges, or on a top edge (horizontal, the third
//! vertex below) or a left edge (the interior to its right when walked from its
//! lower to its upper end; for a slanted or vertical edge: the edge bounds the
//! triangle on its left, at smaller x). Bottom and right edges exclude their
//! samples. Vertices snap to `floor(v * 2^S + 1/2) / 2^S`.

use core::fmt;

use fixed::types::I16F16;

use super::{Exact, Fast, Interpolation, RasterError, Rasterizer, ScreenVertex, Shading};
use crate::color::Rgba;
use crate::target::{Frame, RgbaZ, Target, Z_FAR};

/// The background of every test frame.
const BG: Rgba = Rgba::BLACK;

/// Three vertex positions in pixels.
type Pts = [(f64, f64); 3];

/// The six orders of three vertices: three rotations of each winding.
const ORDERS: [[usize; 3]; 6] = [
    [0, 1, 2],
    [1, 2, 0],
    [2, 0, 1],
    [0, 2, 1],
    [2, 1, 0],
    [1, 0, 2],
];

/// `v` as an `I16F16`; every coordinate in these tests is a multiple of
/// `2^-16`, so the conversion must be exact.
fn fx(v: f64) -> I16F16 {
    let r = I16F16::from_num(v);
    assert_eq!(r.to_num::<f64>(), v, "{v} is not a multiple of 2^-16");
    r
}

/// A triangle of one color and one depth.
fn uniform(p: Pts, z: u16, color: Rgba) -> [ScreenVertex; 3] {
    p.map(|(x, y)| ScreenVertex::new(fx(x), fx(y), z, color))
}

/// One character per pixel, row after row.
#[derive(Clone, Copy, PartialEq, Eq)]
struct Picture<const W: usize, const H: usize>([[u8; W]; H]);

impl<const W: usize, const H: usize> Picture<W, H> {
    const fn blank() -> Self {
        Self([[b'.'; W]; H])
    }

    fn row(&self, y: usize) -> &str {
        // Only ASCII labels are ever stored.
        core::str::from_utf8(&self.0[y]).unwrap()
    }

    /// Panics with both pictures unless `self` is `expected`.
    #[track_caller]
    fn assert_is(&self, expected: [&str; H]) {
        let same = (0..H).all(|y| self.row(y) == expected[y]);
        assert!(
            same,
            "picture differs\ngot:\n{self}expected:\n{}",
            Lines(&expected)
        );
    }
}

impl<const W: usize, const H: usize> fmt::Display for Picture<W, H> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        (0..H).try_for_each(|y| writeln!(f, "  {}", self.row(y)))
    }
}

impl<const W: usize, const H: usize> fmt::Debug for Picture<W, H> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "\n{self}")
    }
}

/// Expected rows, for the panic message.
struct Lines<'a>(&'a [&'a str]);

impl fmt::Display for Lines<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.iter().try_for_each(|row| writeln!(f, "  {row}"))
    }
}

/// The pixels `pts` covers in mode `M` with `S` subpixel bits, checked to be
/// the same in all six vertex orders.
fn covered<M: Interpolation, const S: u32, const W: usize, const H: usize>(
    pts: Pts,
) -> [[bool; W]; H] {
    let color = Rgba::new(10, 20, 30, 40);
    let mut first: Option<Frame<W, H>> = None;
    for order in ORDERS {
        let mut frame = Frame::<W, H>::new(BG);
        let v = uniform(order.map(|k| pts[k]), 1000, color);
        let drawn = Rasterizer::<M, S>::new().draw(&mut frame, &v, Shading::Flat);
        assert_eq!(drawn, Ok(()), "{pts:?}");
        match &first {
            None => first = Some(frame),
            Some(f) => assert!(
                *f == frame,
                "order {order:?} of {pts:?} changes the picture (S = {S})"
            ),
        }
    }
    let frame = first.unwrap();
    let mut out = [[false; W]; H];
    for (y, row) in frame.rows().iter().enumerate() {
        for (x, px) in row.iter().enumerate() {
            if *px != RgbaZ::cleared(BG) {
                assert_eq!(*px, RgbaZ { color, z: 1000 }, "pixel ({x}, {y}) of {pts:?}");
                out[y][x] = true;
            }
        }
    }
    out
}

/// The labelled triangles overlaid, in mode `M` with `S` subpixel bits.
fn picture_with<M: Interpolation, const S: u32, const W: usize, const H: usize>(
    tris: &[(u8, Pts)],
) -> Picture<W, H> {
    let mut pic = Picture::blank();
    for &(label, pts) in tris {
        let cov = covered::<M, S, W, H>(pts);
        for (pic_row, cov_row) in pic.0.iter_mut().zip(&cov) {
            for (c, &hit) in pic_row.iter_mut().zip(cov_row) {
                if hit {
                    *c = if *c == b'.' { label } else { b'#' };
                }
            }
        }
    }
    pic
}

/// The labelled triangles overlaid, checked to be the same for 4, 6 and 8
/// subpixel bits in both modes (their vertices lie on the 1/16 grid, so
/// snapping moves none of them).
fn picture<const W: usize, const H: usize>(tris: &[(u8, Pts)]) -> Picture<W, H> {
    let p = picture_with::<Exact, 4, W, H>(tris);
    let others = [
        ("Exact, 6", picture_with::<Exact, 6, W, H>(tris)),
        ("Exact, 8", picture_with::<Exact, 8, W, H>(tris)),
        ("Fast, 4", picture_with::<Fast, 4, W, H>(tris)),
        ("Fast, 6", picture_with::<Fast, 6, W, H>(tris)),
        ("Fast, 8", picture_with::<Fast, 8, W, H>(tris)),
    ];
    for (name, o) in others {
        assert_eq!(o, p, "{name} differs from Exact, 4");
    }
    p
}

/// A frame labelled by color: `.` for untouched background, the label of the
/// palette entry whose color the pixel holds, `?` for any other color.
fn by_color<const W: usize, const H: usize>(
    frame: &Frame<W, H>,
    palette: &[(u8, Rgba)],
) -> Picture<W, H> {
    let mut pic = Picture::blank();
    for (pic_row, row) in pic.0.iter_mut().zip(frame.rows()) {
        for (c, px) in pic_row.iter_mut().zip(row) {
            if *px != RgbaZ::cleared(BG) {
                *c = palette
                    .iter()
                    .find(|(_, col)| *col == px.color)
                    .map_or(b'?', |(l, _)| *l);
            }
        }
    }
    pic
}

#[test]
fn square_split_on_its_diagonal_covers_each_pixel_once() {
    // The square (0.5, 0.5)-(6.5, 6.5) has its edges on pixel centers.
    // Triangle a = upper-left half: its top edge y = 0.5 and left edge x = 0.5
    // include their samples; its diagonal x + y = 7 bounds it on the right
    // (interior at smaller x), so centers with i + j = 6 are out: a covers
    // i, j >= 0, i + j <= 5.
    // Triangle b = lower-right half: the diagonal bounds it on the left (in),
    // its right edge x = 6.5 and bottom edge y = 6.5 exclude column 6 and row
    // 6: b covers i + j >= 6, i, j <= 5.
    // Together: the 6 x 6 pixels 0..=5, each once.
    picture::<8, 8>(&[
        (b'a', [(0.5, 0.5), (6.5, 0.5), (0.5, 6.5)]),
        (b'b', [(6.5, 0.5), (6.5, 6.5), (0.5, 6.5)]),
    ])
    .assert_is([
        "aaaaaa..", //
        "aaaaab..", "aaaabb..", "aaabbb..", "aabbbb..", "abbbbb..", "........", "........",
    ]);
}

#[test]
fn slanted_edges_through_centers() {
    // Apex (4.5, 0.5), base y = 6.5 from x = 1.5 to 7.5. At row j (y = j + 1/2)
    // the left edge is at x = 4.5 - j/2 (on a center when j is even) and the
    // right edge at x = 4.5 + j/2. Covered: 4.5 - j/2 <= x < 4.5 + j/2.
    // j = 0: the apex itself is on both edges, the right one excludes it.
    // j = 1: x in [4, 5): i = 4. j = 2: [3.5, 5.5): i = 3, 4.
    // j = 3: [3, 6): 3..=5. j = 4: [2.5, 6.5): 2..=5. j = 5: [2, 7): 2..=6.
    // j = 6 is the bottom edge: out.
    picture::<8, 8>(&[(b'a', [(4.5, 0.5), (7.5, 6.5), (1.5, 6.5)])]).assert_is([
        "........", //
        "....a...", "...aa...", "...aaa..", "..aaaa..", "..aaaaa.", "........", "........",
    ]);
}

#[test]
fn shared_horizontal_edge_goes_to_the_triangle_below() {
    // Both triangles share the edge y = 3.5 from x = 0.5 to 7.5; it is u's
    // bottom edge (out) and l's top edge (in).
    // u: apex (4, 0); its edges are x = 4 - y and x = 4 + y, so at row j the
    // samples with 3.5 - j <= x < 4.5 + j (the left edge passes through
    // centers and keeps them), rows 0..=2: i = 3; 2..=4; 1..=5.
    // l: apex (4, 7); edges x = y - 3 and x = 11 - y, so at row j the samples
    // with j - 2.5 <= x < 10.5 - j, rows 3..=6: i = 0..=6 (the base's right
    // end (7.5, 3.5) lies on l's right edge: out); 1..=5; 2..=4; 3.
    picture::<8, 8>(&[
        (b'u', [(4.0, 0.0), (7.5, 3.5), (0.5, 3.5)]),
        (b'l', [(0.5, 3.5), (7.5, 3.5), (4.0, 7.0)]),
    ])
    .assert_is([
        "...u....", //
        "..uuu...", ".uuuuu..", "lllllll.", ".lllll..", "..lll...", "...l....", "........",
    ]);
}

#[test]
fn shared_vertical_edge_goes_to_the_triangle_on_the_right() {
    // Both share x = 3.5 from y = 0 to 7: l's right edge (out), r's left edge
    // (in). The other edges never meet a center (x + y and x - y are integers
    // at centers, never 3.5 or 10.5).
    // l: x < 3.5, x + y > 3.5, y - x < 3.5: column i holds rows
    // 3 - i..=3 + i for i = 0..=2.
    // r: x >= 3.5, y - x > -3.5, x + y < 10.5: column i holds rows
    // i - 3..=9 - i for i = 3..=6.
    picture::<8, 8>(&[
        (b'l', [(3.5, 0.0), (3.5, 7.0), (0.0, 3.5)]),
        (b'r', [(3.5, 0.0), (7.0, 3.5), (3.5, 7.0)]),
    ])
    .assert_is([
        "...r....", //
        "..lrr...", ".llrrr..", "lllrrrr.", ".llrrr..", "..lrr...", "...r....", "........",
    ]);
}

#[test]
fn slivers() {
    // d: from (0.5, 0.5) to (7.5, 7.5) along y = x, a quarter pixel wide at
    // the bottom. The diagonal bounds it on the left and passes through the
    // centers (i + 1/2, i + 1/2), which it keeps for i = 1..=6; the apex
    // (i = 0) is also on the other, right edge (out), and (7.5, 7.5) on the
    // bottom edge (out). Every other center is more than 1/2 pixel from the
    // diagonal, outside the 1/4-pixel-wide sliver.
    // t: a sliver 1/16 pixel high along row 0's centers: its top edge
    // y = 0.5 holds them all, its slanted edge from (8, 0.5) to (0, 0.5625)
    // passes below each (at x = 7.5 it is at y = 0.5 + 1/256).
    // b: the same sliver above y = 0.5, a bottom edge: nothing.
    // n: between two rows of centers (y from 1 to 1.4375): nothing.
    picture::<8, 8>(&[
        (b'd', [(0.5, 0.5), (7.5, 7.5), (7.75, 7.5)]),
        (b't', [(0.0, 0.5), (8.0, 0.5), (0.0, 0.5625)]),
        (b'b', [(0.0, 0.5), (8.0, 0.5), (0.0, 0.4375)]),
        (b'n', [(0.0, 1.0), (8.0, 1.0), (0.0, 1.4375)]),
    ])
    .assert_is([
        "tttttttt", //
        ".d......", "..d.....", "...d....", "....d...", ".....d..", "......d.", "........",
    ]);
}

#[test]
fn zero_area_covers_nothing() {
    // Collinear through centers, a repeated vertex, a single point on a
    // center, and a horizontal line of centers.
    picture::<8, 8>(&[
        (b'a', [(0.5, 0.5), (3.5, 3.5), (7.5, 7.5)]),
        (b'b', [(0.5, 0.5), (7.5, 2.5), (0.5, 0.5)]),
        (b'c', [(2.5, 2.5), (2.5, 2.5), (2.5, 2.5)]),
        (b'd', [(0.0, 4.5), (8.0, 4.5), (3.0, 4.5)]),
    ])
    .assert_is(["........"; 8]);
    // A triangle that becomes collinear when snapped at S = 4: 4 + 1/128
    // pixels is 64.125 subpixels, which rounds to 64, putting the vertex on
    // the line y = x. (At S = 6 it is a tie, 256.5 -> 257, and stays off it.)
    let tris = [(b'e', [(0.0, 0.0), (8.0, 8.0), (4.0, 4.0078125)])];
    picture_with::<Exact, 4, 8, 8>(&tris).assert_is(["........"; 8]);
    picture_with::<Fast, 4, 8, 8>(&tris).assert_is(["........"; 8]);
}

#[test]
fn scissored_to_the_frame() {
    // o: (-4, -4), (12, -4), (-4, 12): inside x + y < 8, whose edge bounds it
    // on the right, so centers with i + j = 7 are out: i + j <= 6.
    // f: covers the whole frame (x + y < 16 at every center).
    // g: wholly right of the frame: nothing, and no error.
    picture::<8, 8>(&[(b'o', [(-4.0, -4.0), (12.0, -4.0), (-4.0, 12.0)])]).assert_is([
        "ooooooo.", //
        "oooooo..", "ooooo...", "oooo....", "ooo.....", "oo......", "o.......", "........",
    ]);
    picture::<8, 8>(&[(b'f', [(-8.0, -8.0), (24.0, -8.0), (-8.0, 24.0)])])
        .assert_is(["ffffffff"; 8]);
    picture::<8, 8>(&[(b'g', [(8.0, -4.0), (20.0, 2.0), (8.0, 12.0)])]).assert_is(["........"; 8]);
}

/// The two tie triangles of [`ties_round_towards_positive_infinity`] for `S`
/// subpixel bits: `half` is half a subpixel, `2^-(S+1)` pixel, and `below`
/// lowers a coordinate by `2^-16` (the least step of `I16F16`).
fn tie_pictures<const S: u32>(below: bool) -> (Picture<8, 8>, Picture<8, 8>) {
    let half = 1.0 / f64::from(1u32 << (S + 1));
    let eps = if below { 1.0 / 65536.0 } else { 0.0 };
    let top = [(0.0, 0.5 + half - eps), (8.0, 0.5 + half - eps), (0.0, 4.0)];
    let diag = [(-1.5 + half - eps, -1.5), (7.5, 7.5), (-1.5, 7.5)];
    (
        picture_with::<Exact, S, 8, 8>(&[(b't', top)]),
        picture_with::<Exact, S, 8, 8>(&[(b'd', diag)]),
    )
}

#[test]
fn ties_round_towards_positive_infinity() {
    // t: top edge at y = 1/2 + half a subpixel, a tie that rounds up to
    // 1/2 + one subpixel: row 0's centers lie above it, out. (Rounding down,
    // towards zero or to even would put the edge on them, and a top edge keeps
    // its samples.) The slanted edge from (8, y0) to (0, 4) lies at
    // x = 8 (4 - y) / (4 - y0) with 1/2 <= y0 <= 1/2 + 1/16: at y = 1.5 it
    // lies in 5.71..=5.82 (i = 0..=5), at 2.5 in 3.42..=3.50 (i = 0..=2), at
    // 3.5 in 1.14..=1.17 (i = 0), never on a center.
    // d: the vertex x = -1.5 + half a subpixel is a negative tie; up means
    // -1.5 + one subpixel (away from zero or down would give -1.5). The edge
    // from there to (7.5, 7.5) is the triangle's right edge and lies just
    // right of the centers (j + 1/2, j + 1/2), by (7.5 - y) / 9 subpixels, so
    // row j (0..=6) covers i = 0..=j; row 7 is the bottom edge.
    let t = [
        "........", //
        "tttttt..", "ttt.....", "t.......", "........", "........", "........", "........",
    ];
    let d = [
        "d.......", //
        "dd......", "ddd.....", "dddd....", "ddddd...", "dddddd..", "ddddddd.", "........",
    ];
    // One least step below each tie rounds down: t's edge lands on row 0's
    // centers (the edge at y = 0.5 reaches x = 8, so all of row 0 is in), and
    // d's edge passes through the diagonal centers, which it then excludes.
    let t_below = [
        "tttttttt", //
        "tttttt..", "ttt.....", "t.......", "........", "........", "........", "........",
    ];
    let d_below = [
        "........", //
        "d.......", "dd......", "ddd.....", "dddd....", "ddddd...", "dddddd..", "........",
    ];
    let pairs = [
        (tie_pictures::<4>(false), tie_pictures::<4>(true)),
        (tie_pictures::<6>(false), tie_pictures::<6>(true)),
        (tie_pictures::<8>(false), tie_pictures::<8>(true)),
    ];
    for (tie, below) in pairs {
        tie.0.assert_is(t);
        tie.1.assert_is(d);
        below.0.assert_is(t_below);
        below.1.assert_is(d_below);
    }
}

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

#[test]
fn outside_guard_band_draws_nothing() {
    // S = 4, 8 x 8: the center is (4, 4), the band 1024 pixels, so a snapped
    // coordinate must lie in [-1020, 1028). 1027.9375 is the last subpixel
    // inside; 1027.96875 is a tie that rounds up to 1028, outside;
    // -1020.03125 is a tie that rounds up to -1020, inside; -1020.0625 is
    // outside. Each triangle would cover the whole frame.
    let raster = Rasterizer::<Exact, 4>::new();
    let color = Rgba::new(1, 2, 3, 4);
    let cases = [
        ([(-2.0, -2.0), (1027.9375, -2.0), (-2.0, 20.0)], Ok(())),
        (
            [(-2.0, -2.0), (1027.96875, -2.0), (-2.0, 20.0)],
            Err(RasterError::OutsideGuardBand),
        ),
        (
            [(-2.0, -2.0), (1028.0, -2.0), (-2.0, 20.0)],
            Err(RasterError::OutsideGuardBand),
        ),
        ([(-2.0, -2.0), (20.0, -2.0), (-2.0, 1027.9375)], Ok(())),
        (
            [(-2.0, -2.0), (20.0, -2.0), (-2.0, 1028.0)],
            Err(RasterError::OutsideGuardBand),
        ),
        ([(-1020.03125, -2.0), (20.0, -2.0), (20.0, 20.0)], Ok(())),
        (
            [(-1020.0625, -2.0), (20.0, -2.0), (20.0, 20.0)],
            Err(RasterError::OutsideGuardBand),
        ),
        ([(20.0, -1020.03125), (20.0, 20.0), (-2.0, 20.0)], Ok(())),
        (
            [(20.0, -1020.0625), (20.0, 20.0), (-2.0, 20.0)],
            Err(RasterError::OutsideGuardBand),
        ),
    ];
    for (p, result) in cases {
        let mut frame = Frame::<8, 8>::new(BG);
        assert_eq!(
            raster.draw(&mut frame, &uniform(p, 5, color), Shading::Gouraud),
            result,
            "{p:?}"
        );
        let written = frame
            .pixels()
            .filter(|px| **px == RgbaZ { color, z: 5 })
            .count();
        let untouched = frame
            .pixels()
            .filter(|px| **px == RgbaZ::cleared(BG))
            .count();
        if result.is_ok() {
            assert_eq!(written, 64, "{p:?}");
        } else {
            assert_eq!(untouched, 64, "{p:?}");
        }
    }
}

/// Draws the triangle (0, 0), (2, 0), (0, 2) with `S` subpixel bits: inside
/// the guard band of every frame below, it covers pixel (0, 0) alone (the
/// center (1.5, 0.5) of its neighbour lies on the hypotenuse, a right edge).
fn draw_corner<const S: u32, T: Target>(frame: &mut T) -> Result<(), RasterError> {
    let p = [(0.0, 0.0), (2.0, 0.0), (0.0, 2.0)];
    Rasterizer::<Exact, S>::new().draw(frame, &uniform(p, 5, Rgba::new(9, 9, 9, 9)), Shading::Flat)
}

/// How many pixels of `frame` are no longer cleared, and the first of them.
fn written<const W: usize, const H: usize>(frame: &Frame<W, H>) -> (usize, Option<(usize, usize)>) {
    let mut count = 0;
    let mut first = None;
    for (y, row) in frame.rows().iter().enumerate() {
        for (x, px) in row.iter().enumerate() {
            if *px != RgbaZ::cleared(BG) {
                count += 1;
                first = first.or(Some((x, y)));
            }
        }
    }
    (count, first)
}

#[test]
fn target_too_large_draws_nothing() {
    // A target with ceil(W / 2) > 2^(14 - S) is refused: at S = 8 (64 pixels)
    // widths or heights up to 128 are accepted and 129 is not; at S = 4
    // (1024 pixels), 2048 is accepted and 2049 is not.
    let refused = Err(RasterError::TargetTooLarge);
    let drawn = (1, Some((0, 0)));
    let mut f = Frame::<129, 2>::new(BG);
    assert_eq!(draw_corner::<8, _>(&mut f), refused);
    assert_eq!(written(&f), (0, None));
    let mut f = Frame::<2, 129>::new(BG);
    assert_eq!(draw_corner::<8, _>(&mut f), refused);
    assert_eq!(written(&f), (0, None));
    let mut f = Frame::<128, 128>::new(BG);
    assert_eq!(draw_corner::<8, _>(&mut f), Ok(()));
    assert_eq!(written(&f), drawn);
    let mut f = Frame::<127, 1>::new(BG);
    assert_eq!(draw_corner::<8, _>(&mut f), Ok(()));
    assert_eq!(written(&f), drawn);
    let mut f = Frame::<2049, 1>::new(BG);
    assert_eq!(draw_corner::<4, _>(&mut f), refused);
    assert_eq!(written(&f), (0, None));
    let mut f = Frame::<1, 2049>::new(BG);
    assert_eq!(draw_corner::<4, _>(&mut f), refused);
    assert_eq!(written(&f), (0, None));
    let mut f = Frame::<2048, 1>::new(BG);
    assert_eq!(draw_corner::<4, _>(&mut f), Ok(()));
    assert_eq!(written(&f), drawn);
    // S = 6: 256 pixels, so 512 is accepted and 513 is not.
    let mut f = Frame::<513, 1>::new(BG);
    assert_eq!(draw_corner::<6, _>(&mut f), refused);
    assert_eq!(written(&f), (0, None));
    let mut f = Frame::<1, 512>::new(BG);
    assert_eq!(draw_corner::<6, _>(&mut f), Ok(()));
    assert_eq!(written(&f), drawn);
}

#[test]
fn empty_target_still_checks_the_guard_band() {
    // A 0 x 5 target has its center at (0, 2): at S = 4 a snapped x must lie
    // in [-1024, 1024). Nothing can be drawn, but the same triangles are
    // refused as on any target.
    let mut none: [RgbaZ; 0] = [];
    let mut target = crate::target::FrameBuf::new(&mut none, 0, 5).unwrap();
    let raster = Rasterizer::<Exact, 4>::new();
    let color = Rgba::new(1, 2, 3, 4);
    let inside = [(0.0, 0.0), (1023.9375, 0.0), (0.0, 3.0)];
    let outside = [(0.0, 0.0), (1024.0, 0.0), (0.0, 3.0)];
    assert_eq!(
        raster.draw(&mut target, &uniform(inside, 5, color), Shading::Flat),
        Ok(())
    );
    assert_eq!(
        raster.draw(&mut target, &uniform(outside, 5, color), Shading::Flat),
        Err(RasterError::OutsideGuardBand)
    );
}
