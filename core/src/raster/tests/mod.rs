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
//! The contract used throughout (ARCHITECTURE.md, "The contract"): pixel `(i, j)` is sampled at
//! `(i + 1/2, j + 1/2)`, x right, y down. A sample is inside when it is
//! strictly inside all three edges, or on a top edge (horizontal, the third
//! vertex below) or a left edge (the interior to its right when walked from its
//! lower to its upper end; for a slanted or vertical edge: the edge bounds the
//! triangle on its left, at smaller x). Bottom and right edges exclude their
//! samples. Vertices snap to `floor(v * 2^S + 1/2) / 2^S`.
//!
//! This module holds the drawing and picture helpers; the tests live in
//! [`fill_rule`] (coverage pictures), [`shading`] (depth and color values)
//! and [`errors`] (rejected input).

mod errors;
mod fill_rule;
mod lit;
mod shading;
mod walk;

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
