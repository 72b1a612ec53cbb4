//! The workloads of the raster benchmarks (`benches/raster.rs`) and of the
//! instruction counts (`src/bin/icount.rs`, `scripts/icount.sh`): the same
//! triangles for both, on a 320 x 240 frame.
//!
//! Every workload is drawn front to back in depth bands, each triangle's
//! depths strictly below every earlier triangle's, so on a cleared frame
//! every covered sample passes the depth test and is written: the pixel count
//! of a workload is the number of fragments written.

use fixel::fixed::types::I16F16;
use fixel::{FrameBuf, Interpolation, Rasterizer, Rgba, RgbaZ, ScreenVertex, Shading, Z_FAR};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;

/// Width of the benchmark frame in pixels.
pub const WIDTH: u16 = 320;
/// Height of the benchmark frame in pixels.
pub const HEIGHT: u16 = 240;

/// The subpixel bits of the benchmarked rasterizer (the default, 4).
pub const SUBPIXEL_BITS: u32 = 4;

/// Triangles to draw in order, and what they cover.
#[derive(Clone, Debug)]
pub struct Workload {
    /// A short name for reports.
    pub name: &'static str,
    /// The triangles, each in front of all earlier ones.
    pub triangles: Vec<[ScreenVertex; 3]>,
    /// Samples covered, summed over the triangles: fragments written on a
    /// cleared frame.
    pub pixels: u64,
}

/// A cleared 320 x 240 frame's storage.
pub fn cleared() -> Vec<RgbaZ> {
    vec![RgbaZ::cleared(Rgba::BLACK); usize::from(WIDTH) * usize::from(HEIGHT)]
}

/// A frame over `storage` (from [`cleared`]).
pub fn frame(storage: &mut [RgbaZ]) -> FrameBuf<'_> {
    FrameBuf::new(storage, WIDTH, HEIGHT).expect("storage from `cleared`")
}

/// Draws every triangle of `w` with interpolation `M`.
///
/// # Panics
///
/// If the rasterizer rejects a triangle: no workload has one outside the
/// guard band.
#[inline]
pub fn draw<M: Interpolation>(target: &mut FrameBuf<'_>, w: &Workload, shading: Shading) {
    let raster = Rasterizer::<M, SUBPIXEL_BITS>::new();
    for t in &w.triangles {
        raster
            .draw(target, t, shading)
            .expect("workload triangles lie in the guard band");
    }
}

/// Depths of triangle `i` of `n`: a band of its own, below every earlier
/// triangle's band, so each triangle is in front of all drawn before it.
fn depths(i: usize, n: usize) -> [u16; 3] {
    let step = 64_000 / n as u32;
    assert!(step >= 3, "too many triangles for distinct depth bands");
    let base = 65_000 - step * (i as u32 + 1);
    [base, base + step / 3, base + 2 * step / 3].map(|z| z as u16)
}

fn vertex(x: f64, y: f64, z: u16, color: Rgba) -> ScreenVertex {
    ScreenVertex::new(I16F16::from_num(x), I16F16::from_num(y), z, color)
}

/// Builds a workload from positions and colors, numbering the depth bands
/// and counting the covered samples.
fn build(name: &'static str, shapes: Vec<[(f64, f64, Rgba); 3]>) -> Workload {
    let n = shapes.len();
    let triangles: Vec<_> = shapes
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let z = depths(i, n);
            [0, 1, 2].map(|k| vertex(s[k].0, s[k].1, z[k], s[k].2))
        })
        .collect();
    let mut storage = cleared();
    let pixels = triangles.iter().map(|t| covered(&mut storage, t)).sum();
    Workload {
        name,
        triangles,
        pixels,
    }
}

/// Samples `t` covers: it is drawn alone into the cleared `storage` and
/// counted, and the pixels of its bounding box are cleared again (drawing
/// never leaves the bounding box of the vertices).
fn covered(storage: &mut [RgbaZ], t: &[ScreenVertex; 3]) -> u64 {
    let mut f = frame(storage);
    Rasterizer::<fixel::Exact, SUBPIXEL_BITS>::new()
        .draw(&mut f, t, Shading::Flat)
        .expect("workload triangles lie in the guard band");
    let span = |c: fn(&ScreenVertex) -> I16F16, n: u16| {
        let lo = t.iter().map(c).min().unwrap_or(I16F16::ZERO);
        let hi = t.iter().map(c).max().unwrap_or(I16F16::ZERO);
        let clamp = |v: I16F16| v.to_num::<i32>().clamp(0, i32::from(n) - 1) as usize;
        clamp(lo.floor())..=clamp(hi.ceil())
    };
    let (xs, ys) = (span(|v| v.x, WIDTH), span(|v| v.y, HEIGHT));
    let mut count = 0;
    for y in ys {
        let row = &mut storage[y * usize::from(WIDTH)..][..usize::from(WIDTH)];
        for p in &mut row[xs.clone()] {
            count += u64::from(p.z != Z_FAR);
            *p = RgbaZ::cleared(Rgba::BLACK);
        }
    }
    count
}

fn random_color(rng: &mut Pcg32) -> Rgba {
    Rgba::new(rng.random(), rng.random(), rng.random(), rng.random())
}

/// `count` seeded random triangles, each scaled about its centroid to an
/// area of `area` pixels and placed at random wholly inside the frame.
/// Shapes whose bounding box would exceed a quarter of the frame's height
/// (slivers) are drawn again, so the set looks like a tessellated mesh's.
pub fn random(count: usize, area: f64) -> Workload {
    let mut rng = Pcg32::seed_from_u64(0x5EED_F1E1);
    let max_side = f64::from(HEIGHT) / 4.0;
    let mut shapes = Vec::with_capacity(count);
    while shapes.len() < count {
        let p: [(f64, f64); 3] = [0; 3].map(|_| (rng.random::<f64>(), rng.random::<f64>()));
        let a = ((p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1))
            .abs()
            / 2.0;
        if a < 1e-6 {
            continue;
        }
        let scale = (area / a).sqrt();
        let (cx, cy) = (
            (p[0].0 + p[1].0 + p[2].0) / 3.0,
            (p[0].1 + p[1].1 + p[2].1) / 3.0,
        );
        let q = p.map(|(x, y)| ((x - cx) * scale, (y - cy) * scale));
        let (lo_x, hi_x) = (
            q.iter().map(|v| v.0).fold(f64::MAX, f64::min),
            q.iter().map(|v| v.0).fold(f64::MIN, f64::max),
        );
        let (lo_y, hi_y) = (
            q.iter().map(|v| v.1).fold(f64::MAX, f64::min),
            q.iter().map(|v| v.1).fold(f64::MIN, f64::max),
        );
        if hi_x - lo_x > max_side || hi_y - lo_y > max_side {
            continue;
        }
        let dx = rng.random_range(-lo_x..f64::from(WIDTH) - hi_x);
        let dy = rng.random_range(-lo_y..f64::from(HEIGHT) - hi_y);
        shapes.push(q.map(|(x, y)| (x + dx, y + dy, random_color(&mut rng))));
    }
    build("random", shapes)
}

/// Two triangles of `width` x 240 pixels from the left edge: a rectangle
/// whose samples they cover once each.
pub fn rectangle(name: &'static str, width: u16) -> Workload {
    let (w, h) = (f64::from(width), f64::from(HEIGHT));
    let c = [
        Rgba::new(255, 0, 0, 255),
        Rgba::new(0, 255, 0, 255),
        Rgba::new(0, 0, 255, 128),
        Rgba::new(255, 255, 255, 0),
    ];
    let corner = [
        (0.0, 0.0, c[0]),
        (w, 0.0, c[1]),
        (w, h, c[2]),
        (0.0, h, c[3]),
    ];
    build(
        name,
        vec![
            [corner[0], corner[1], corner[2]],
            [corner[0], corner[2], corner[3]],
        ],
    )
}

/// The whole 320 x 240 screen as two triangles.
pub fn screen() -> Workload {
    rectangle("screen", WIDTH)
}
