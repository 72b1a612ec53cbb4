//! The showcase picture of `fixel-demo`, built in code: a flat-shaded mosaic
//! at the back, two interpenetrating Gouraud cones (triangle fans) in front of
//! it, and long slivers that pierce them.
//!
//! Everything is deterministic (a fixed integer hash, no random generator),
//! so the picture is the same on every run and every platform.

use std::f64::consts::TAU;

use fixel::fixed::types::I16F16;
use fixel::{Rgba, ScreenVertex, Shading};

use crate::scene::{Scene, Triangle};

/// Width of the showcase picture in pixels.
pub const WIDTH: u16 = 320;
/// Height of the showcase picture in pixels.
pub const HEIGHT: u16 = 240;

/// The showcase scene, `WIDTH x HEIGHT`, every vertex inside the target.
///
/// ```
/// use fixel_examples::{render::{render, Mode}, showcase::showcase};
///
/// let frame = render(&showcase(), Mode::Fast).unwrap();
/// assert_eq!(frame.pixels().len(), 320 * 240);
/// ```
pub fn showcase() -> Scene {
    let mut triangles = mosaic();
    triangles.extend(fan((118.0, 118.0), 96.0, 40, 0.0, 6_000, 42_000));
    triangles.extend(fan((208.0, 128.0), 84.0, 40, 0.5, 11_000, 34_000));
    triangles.extend(slivers());
    Scene {
        width: WIDTH,
        height: HEIGHT,
        background: Rgba::new(12, 16, 32, 255),
        triangles,
    }
}

/// Side of a mosaic cell in pixels; 320 x 240 is 16 x 12 cells.
const CELL: f64 = 20.0;

/// The back wall: a jittered grid of cells, each split into two flat
/// triangles along alternating diagonals, at depths near the far plane.
fn mosaic() -> Vec<Triangle> {
    let (cols, rows) = (16, 12);
    // Grid points; those on the border stay there so the wall covers the frame.
    let point = |i: u32, j: u32| {
        let jitter = |k, edge: bool| if edge { 0.0 } else { 6.0 * unit(hash(i, j, k)) };
        (
            f64::from(i) * CELL + jitter(0, i == 0 || i == cols),
            f64::from(j) * CELL + jitter(1, j == 0 || j == rows),
        )
    };
    let mut triangles = Vec::new();
    for j in 0..rows {
        for i in 0..cols {
            let [a, b, c, d] = [
                point(i, j),
                point(i + 1, j),
                point(i + 1, j + 1),
                point(i, j + 1),
            ];
            let halves = if (i + j) % 2 == 0 {
                [[a, b, c], [a, c, d]]
            } else {
                [[a, b, d], [b, c, d]]
            };
            for (k, half) in halves.into_iter().enumerate() {
                let (u, v) = (
                    f64::from(i) / f64::from(cols),
                    f64::from(j) / f64::from(rows),
                );
                let shade = 0.75 + 0.25 * unit(hash(i, j, 2 + k as u32));
                let color = rgb(
                    shade * (0.15 + 0.35 * u),
                    shade * (0.2 + 0.25 * v),
                    shade * (0.45 - 0.2 * u),
                );
                let z = 50_000 + (hash(i, j, 4 + k as u32) % 8_000) as u16;
                triangles.push(Triangle {
                    vertices: half.map(|(x, y)| vertex(x, y, z, color)),
                    shading: Shading::Flat,
                });
            }
        }
    }
    triangles
}

/// A cone seen from above: `slices` Gouraud triangles around `center`, white
/// and near at the apex, hue-wheel colored and farther at the rim.
fn fan(
    center: (f64, f64),
    radius: f64,
    slices: u32,
    hue: f64,
    z_apex: u16,
    z_rim: u16,
) -> Vec<Triangle> {
    let rim = |k: u32| {
        let t = f64::from(k) / f64::from(slices);
        let (s, c) = (t * TAU).sin_cos();
        let [r, g, b] = hue_rgb(t + hue);
        vertex(
            center.0 + radius * c,
            center.1 + radius * s,
            z_rim,
            rgb(r, g, b),
        )
    };
    let apex = vertex(center.0, center.1, z_apex, Rgba::new(255, 255, 255, 255));
    (0..slices)
        .map(|k| Triangle {
            vertices: [apex, rim(k), rim(k + 1)],
            shading: Shading::Gouraud,
        })
        .collect()
}

/// Long thin wedges from the lower left to the upper right, near at one end
/// and far at the other, so the depth test cuts them where they pass behind
/// the cones.
fn slivers() -> Vec<Triangle> {
    (0..7)
        .map(|k| {
            let k = f64::from(k);
            let (x0, y0) = (-4.0 + 14.0 * k, 236.0 - 3.0 * k);
            let (x1, y1) = (300.0 - 6.0 * k, 10.0 + 30.0 * k);
            let width = 1.5 + 0.5 * k;
            let [r, g, b] = hue_rgb(k / 7.0 + 0.1);
            Triangle {
                vertices: [
                    vertex(x0, y0, 1_000, rgb(r, g, b)),
                    vertex(x0 + width, y0 + width, 1_000, rgb(r, g, b)),
                    vertex(x1, y1, 24_000, Rgba::new(255, 255, 255, 255)),
                ],
                shading: Shading::Gouraud,
            }
        })
        .collect()
}

fn vertex(x: f64, y: f64, z: u16, color: Rgba) -> ScreenVertex {
    // Every position here lies within a few pixels of the 320 x 240 frame.
    ScreenVertex::new(I16F16::from_num(x), I16F16::from_num(y), z, color)
}

/// An opaque color from channels in `[0, 1]`, rounded to nearest.
fn rgb(r: f64, g: f64, b: f64) -> Rgba {
    // Clamped to [0, 255] before the conversion, which then cannot truncate.
    let byte = |c: f64| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    Rgba::new(byte(r), byte(g), byte(b), 255)
}

/// A fully saturated color on the hue wheel, `t` in turns.
fn hue_rgb(t: f64) -> [f64; 3] {
    [0.0, 1.0 / 3.0, 2.0 / 3.0].map(|offset| 0.5 + 0.5 * ((t - offset) * TAU).cos())
}

/// A fixed integer hash of a grid point and a channel (a multiply-xorshift
/// mix): deterministic jitter without a random generator.
fn hash(i: u32, j: u32, k: u32) -> u32 {
    let mut h =
        i.wrapping_mul(0x9E37_79B1) ^ j.wrapping_mul(0x85EB_CA77) ^ k.wrapping_mul(0xC2B2_AE3D);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2C1B_3C6D);
    h ^= h >> 12;
    h
}

/// A hash mapped to `[-1, 1]`.
fn unit(h: u32) -> f64 {
    f64::from(h) / f64::from(u32::MAX) * 2.0 - 1.0
}
