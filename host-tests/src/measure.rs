//! Measuring the core's interpolation error against the oracle, per mode,
//! for triangles drawn in isolation.

use core::fmt;

use fixel::fixed::types::I16F16;
use fixel::{Exact, Fast, RgbaZ, Z_FAR};

use crate::compare::Report;
use crate::generate::{Case, Generated, TriangleGen};
use crate::harness::Canvas;
use crate::oracle::{self, edge_function, snap_vertex, Config, Triangle};

/// Fraction bits of the fast mode's i32 words for 16-bit Z (the core's
/// documentation: `F = 28 - 16`); its i64 words carry one more.
pub const FAST_FRAC_Z: u32 = 12;
/// Fraction bits of the fast mode's i32 words for 8-bit channels (`28 - 8`).
pub const FAST_FRAC_COLOR: u32 = 20;

/// The fast mode's stated bound on `|result - v|` for a `width x height`
/// target and `frac` fraction bits: the value before the final rounding is
/// within `(W + H - 1) * 2^-(F+1)` of `v`, and rounding adds at most 1/2.
pub fn fast_bound(width: u16, height: u16, frac: u32) -> f64 {
    0.5 + f64::from(u32::from(width) + u32::from(height) - 1) * (-f64::from(frac + 1)).exp2()
}

/// One measurement: the same triangles drawn by both modes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ErrorBounds {
    /// What was measured, e.g. `"S=4 64x48 mixed"`.
    pub label: String,
    /// Target width.
    pub width: u16,
    /// Target height.
    pub height: u16,
    /// Exact mode against the oracle.
    pub exact: Report,
    /// Fast mode against the oracle.
    pub fast: Report,
    /// Largest `|fast - exact|` over Z and the channels, at samples both wrote.
    pub fast_vs_exact: u32,
    /// Samples where some attribute of fast and exact differ.
    pub fast_vs_exact_differing: u64,
    /// Triangles whose attributes, extrapolated over the samples the core
    /// visits, leave the range the fast mode's i32 words hold (`2^(30-F)`):
    /// the core steps those in i64.
    pub wide_gradients: u64,
}

impl ErrorBounds {
    /// The fast mode's bound for Z on this target.
    pub fn fast_bound_z(&self) -> f64 {
        fast_bound(self.width, self.height, FAST_FRAC_Z)
    }

    /// The fast mode's bound for a color channel on this target.
    pub fn fast_bound_color(&self) -> f64 {
        fast_bound(self.width, self.height, FAST_FRAC_COLOR)
    }
}

/// Draws `count` triangles of `cases` (seeded with `seed`) on a
/// `width x height` target with both modes and `S` subpixel bits.
pub fn measure<const S: u32>(
    label: &str,
    seed: u64,
    size: (u16, u16),
    count: usize,
    cases: &[Case],
) -> ErrorBounds {
    let mut gen = TriangleGen::new(seed, size.0, size.1, S);
    measure_triangles::<S>(label, size, (0..count).map(|_| gen.next_of(cases)))
}

/// Draws `triangles` on a `width x height` target with both modes and `S`
/// subpixel bits. Vertex depths must be below 65535.
pub fn measure_triangles<const S: u32>(
    label: &str,
    (width, height): (u16, u16),
    triangles: impl IntoIterator<Item = Generated>,
) -> ErrorBounds {
    let mut exact = Canvas::new(width, height);
    let mut fast = Canvas::new(width, height);
    let mut out = ErrorBounds {
        label: label.to_string(),
        width,
        height,
        ..ErrorBounds::default()
    };
    for g in triangles {
        let e = exact.check::<Exact, S>(&g.vertices, g.shading);
        let f = fast.check::<Fast, S>(&g.vertices, g.shading);
        out.exact.merge(&e.report);
        out.fast.merge(&f.report);
        let tri = Triangle::from_core(&g.vertices, g.shading);
        if e.core.is_ok() && wide_gradient(&tri, &exact.config(S)) {
            out.wide_gradients += 1;
        }
        for (a, b) in exact.pixels().iter().zip(fast.pixels()) {
            if a.z != Z_FAR && b.z != Z_FAR {
                let d = difference(a, b);
                out.fast_vs_exact = out.fast_vs_exact.max(d);
                out.fast_vs_exact_differing += u64::from(d > 0);
            }
        }
    }
    out
}

/// The largest difference between two pixels' Z and channels.
fn difference(a: &RgbaZ, b: &RgbaZ) -> u32 {
    let (ca, cb) = (a.color.to_array(), b.color.to_array());
    (0..4).fold(u32::from(a.z.abs_diff(b.z)), |m, c| {
        m.max(u32::from(ca[c].abs_diff(cb[c])))
    })
}

/// Whether some attribute of `tri`, extrapolated to the corners of the
/// samples a bounding-box traversal visits (one step past the last column
/// and row included), exceeds `2^(30 - F)`, the range of the fast mode's
/// i32 words.
fn wide_gradient(tri: &Triangle, cfg: &Config) -> bool {
    let v = tri.vertices.map(|v| snap_vertex(v.pos, cfg.subpixel_bits));
    let d = edge_function(v[0], v[1], v[2]);
    if d == 0.0 {
        return false;
    }
    let lo = v[0].min(v[1]).min(v[2]);
    let hi = v[0].max(v[1]).max(v[2]);
    let clip = |lo: f64, hi: f64, n: u16| {
        (
            (lo - 0.5).ceil().max(0.0),
            (hi - 0.5).floor().min(f64::from(n) - 1.0) + 1.0,
        )
    };
    let (x0, x1) = clip(lo.x, hi.x, cfg.width);
    let (y0, y1) = clip(lo.y, hi.y, cfg.height);
    if x0 >= x1 || y0 >= y1 {
        return false;
    }
    let value = |a: [f64; 3], x: f64, y: f64| {
        let p = glam::DVec2::new(x + 0.5, y + 0.5);
        let w = [
            edge_function(v[1], v[2], p),
            edge_function(v[2], v[0], p),
            edge_function(v[0], v[1], p),
        ];
        ((w[0] * a[0] + w[1] * a[1] + w[2] * a[2]) / d).abs()
    };
    let corners = [(x0, y0), (x1, y0), (x0, y1), (x1, y1)];
    let exceeds = |a: [f64; 3], frac: u32| {
        let limit = f64::from(1u32 << (30 - frac));
        corners.iter().any(|&(x, y)| value(a, x, y) >= limit)
    };
    let z = tri.vertices.map(|v| f64::from(v.z));
    let wide_z = exceeds(z, FAST_FRAC_Z);
    let wide_color = tri.shading == oracle::Shading::Gouraud
        && (0..4).any(|c| exceeds(tri.vertices.map(|v| f64::from(v.color[c])), FAST_FRAC_COLOR));
    wide_z || wide_color
}

impl fmt::Display for ErrorBounds {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "== {} ({}x{}) ==", self.label, self.width, self.height)?;
        writeln!(f, "exact: {}", self.exact)?;
        writeln!(
            f,
            "fast (bound Z {:.6}, color {:.6}): {}",
            self.fast_bound_z(),
            self.fast_bound_color(),
            self.fast
        )?;
        writeln!(
            f,
            "fast vs exact: max {} over Z and channels, {} samples differ; {} triangles with i64-wide gradients",
            self.fast_vs_exact, self.fast_vs_exact_differing, self.wide_gradients
        )
    }
}

/// Every case that draws something (all but [`Case::OutsideGuardBand`]).
pub const DRAWN: [Case; 11] = [
    Case::Arbitrary,
    Case::PixelCenters,
    Case::Grid,
    Case::SnapTies,
    Case::GuardBandExtremes,
    Case::HorizontalEdge,
    Case::VerticalEdge,
    Case::Sliver,
    Case::OnePixel,
    Case::SubPixel,
    Case::LargerThanScreen,
];

/// Triangles that cover the whole target or most of it.
pub const SCREEN_SIZED: [Case; 2] = [Case::GuardBandExtremes, Case::LargerThanScreen];

/// Two triangles splitting the whole guard band of a `size` target along
/// its diagonal, with depths 0, 65534 and a random one, and the colors and
/// shading of triangles from `seed`: on the largest target the band admits,
/// they cover every sample.
pub fn guard_band_halves<const S: u32>(
    seed: u64,
    size: (u16, u16),
    pairs: usize,
) -> Vec<Generated> {
    let mut gen = TriangleGen::new(seed, size.0, size.1, S);
    let g = 1i32 << (14 - S);
    let unit = 1i32 << (16 - S);
    let corner = |x: i32, y: i32, c: i32| [x, y].map(|v| (v + c) * 65536);
    let (cx, cy) = (i32::from(size.0 / 2), i32::from(size.1 / 2));
    // The band's extremes on the grid, in I16F16 bits.
    let (lo_x, hi_x) = (corner(-g, 0, cx)[0], corner(g, 0, cx)[0] - unit);
    let (lo_y, hi_y) = (corner(0, -g, cy)[1], corner(0, g, cy)[1] - unit);
    let halves = [
        [(lo_x, lo_y), (hi_x, lo_y), (lo_x, hi_y)],
        [(hi_x, lo_y), (hi_x, hi_y), (lo_x, hi_y)],
    ];
    let mut out = Vec::new();
    for _ in 0..pairs {
        for half in halves {
            let mut t = gen.next_case(Case::Arbitrary);
            // Depth across the whole range: the steepest Z the band allows,
            // where the fast mode's rounded steps accumulate the most.
            let last = t.vertices[2].z;
            for ((v, (x, y)), z) in t.vertices.iter_mut().zip(half).zip([0, gen.max_z, last]) {
                v.x = I16F16::from_bits(x);
                v.y = I16F16::from_bits(y);
                v.z = z;
            }
            t.case = Case::GuardBandExtremes;
            out.push(t);
        }
    }
    out
}

/// The standard set of measurements, `scale` times the base counts
/// (1 = the counts the tests use).
pub fn standard(scale: usize) -> Vec<ErrorBounds> {
    vec![
        measure::<4>("S=4 mixed", 0xe770_0001, (64, 48), 12_000 * scale, &DRAWN),
        measure::<4>("S=4 mixed", 0xe770_0002, (33, 17), 12_000 * scale, &DRAWN),
        measure::<4>(
            "S=4 slivers",
            0xe770_0003,
            (64, 48),
            10_000 * scale,
            &[Case::Sliver],
        ),
        measure::<6>("S=6 mixed", 0xe770_0006, (64, 48), 3_000 * scale, &DRAWN),
        measure::<8>("S=8 mixed", 0xe770_0008, (33, 17), 3_000 * scale, &DRAWN),
        measure::<8>(
            "S=8 slivers",
            0xe770_0108,
            (128, 128),
            2_000 * scale,
            &[Case::Sliver],
        ),
        measure::<4>(
            "S=4 screen-sized",
            0xe770_0004,
            (320, 240),
            16 * scale,
            &SCREEN_SIZED,
        ),
        measure_triangles::<4>(
            "S=4 guard band halves, largest target",
            (2048, 2048),
            guard_band_halves::<4>(0xe770_0005, (2048, 2048), scale),
        ),
    ]
}

/// The error report of [`standard`] measurements, as text.
pub fn report(scale: usize) -> String {
    standard(scale).iter().map(ToString::to_string).collect()
}
