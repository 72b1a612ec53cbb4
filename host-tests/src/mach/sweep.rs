//! Both metrics over tessellation levels, exponents and shading methods.

use serde::Serialize;

use super::image::{Channel, Image, Mask};
use super::kernel::LogKernel;
use super::metrics::{highlight_error, mach_band_strength, Highlight, MachBands, SURROUND};
use super::scenes::{cylinder_scene, diffuse, shaded, sphere_scene};
use super::shot::{edges, oracle, Shot};
use crate::oracle3d::Shading;
use crate::scene3d::Scene3d;

/// The three methods, in the order the tables list them.
pub const METHODS: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];

/// The name a table gives `shading`.
pub fn method_name(shading: Shading) -> &'static str {
    match shading {
        Shading::Flat => "flat",
        Shading::Gouraud => "gouraud",
        Shading::Phong => "phong",
    }
}

/// The metrics of one frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// `"cylinder"` or `"sphere"`.
    pub surface: &'static str,
    /// Slices of the cylinder, stacks of the sphere.
    pub level: u32,
    /// Triangles of the mesh.
    pub triangles: usize,
    /// The specular exponent (1 for the cylinder, which has no specular
    /// term).
    pub n: u32,
    /// `"flat"`, `"gouraud"` or `"phong"`.
    pub method: &'static str,
    /// The mean Mach-band strength (LoG response at the polygon edges,
    /// steps a pixel squared).
    pub mach_mean: Option<f64>,
    /// The largest.
    pub mach_max: Option<f64>,
    /// Edge samples measured.
    pub edge_samples: usize,
    /// The per-pixel f64 oracle's peak specular (sphere only).
    pub reference_peak: Option<f64>,
    /// The frame's peak specular.
    pub peak: Option<f64>,
    /// Peak specular lost, `reference_peak - peak` (8-bit steps).
    pub highlight_lost: Option<f64>,
}

/// What one frame measures.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// The Mach-band strength on the luma.
    pub mach: Option<MachBands>,
    /// The highlight error on the red channel, against `reference`.
    pub highlight: Option<Highlight>,
}

/// The Mach-band strength of the core's frame of `s` on its luma, at the
/// polygon edges of its meshes, with `kernel`.
///
/// The LoG response is computed only where [`mach_band_strength`] reads
/// it: inside, within `sigma (1 + SURROUND)` pixels (and one more for the
/// rounding of points to pixels) of an edge.
pub fn mach_bands(s: &Scene3d, shot: &Shot, kernel: &LogKernel) -> Option<MachBands> {
    let image = shot.image(Channel::Luma);
    let inside = shot.mask.eroded(kernel.radius());
    let edges = edges(s);
    let reach = (kernel.sigma() * (1.0 + SURROUND)).ceil() as isize + 1;
    let mut near = Mask::from_fn(image.width(), image.height(), |_, _| false);
    for e in &edges {
        for p in e.points(0.5) {
            let (x, y) = (p.x.floor() as isize, p.y.floor() as isize);
            for qy in y - reach..=y + reach {
                for qx in x - reach..=x + reach {
                    if qx >= 0 && qy >= 0 && inside.get(qx as usize, qy as usize) {
                        near.set(qx as usize, qy as usize, true);
                    }
                }
            }
        }
    }
    let response = Image::from_fn(image.width(), image.height(), |x, y| {
        if near.get(x, y) {
            kernel.response_at(&image, x, y)
        } else {
            0.0
        }
    });
    mach_band_strength(&response, &inside, &edges, kernel.sigma())
}

/// The highlight error of the core's frame of `s` (red channel) against
/// the oracle's per-pixel (Phong) lighting of the same mesh.
pub fn highlight(s: &Scene3d, shot: &Shot) -> Option<Highlight> {
    let (reference, reference_mask) = oracle(&shaded(s, Shading::Phong), Channel::Red);
    highlight_error(
        &shot.image(Channel::Red),
        &shot.mask,
        &reference,
        &reference_mask,
    )
}

fn row(
    surface: &'static str,
    level: u32,
    n: u32,
    s: &Scene3d,
    shading: Shading,
    m: &Measured,
) -> Row {
    Row {
        surface,
        level,
        triangles: s.meshes.iter().map(|m| m.mesh.indices.len()).sum(),
        n,
        method: method_name(shading),
        mach_mean: m.mach.map(|b| b.mean),
        mach_max: m.mach.map(|b| b.max),
        edge_samples: m.mach.map_or(0, |b| b.samples),
        reference_peak: m.highlight.map(|h| h.reference),
        peak: m.highlight.map(|h| h.peak),
        highlight_lost: m.highlight.map(|h| h.lost),
    }
}

/// The cylinder at each slice count of `slices`, in each method, in the
/// first `turns` orientations of [`cylinder_scene`]: Mach bands only, the
/// mean over the orientations (where the edges fall decides which the
/// filter sees whole).
pub fn cylinder_rows(slices: &[u32], turns: u32, kernel: &LogKernel) -> Vec<Row> {
    let mut out = Vec::new();
    for &k in slices {
        for shading in METHODS {
            let rows: Vec<Row> = (0..turns)
                .map(|turn| {
                    let s = cylinder_scene(k, shading, turn);
                    let m = Measured {
                        mach: mach_bands(&s, &Shot::core(&s), kernel),
                        highlight: None,
                    };
                    row("cylinder", k, 1, &s, shading, &m)
                })
                .collect();
            out.extend(mean_row(&rows));
        }
    }
    out
}

/// The sphere at each stack count of `stacks` and each exponent of
/// `exponents`, in each method, in the first `turns` orientations of
/// [`sphere_scene`]: both metrics, each the mean over the orientations
/// (the highlight lost depends on where it falls between vertices).
///
/// The Mach bands are measured on the same sphere grey, without the
/// specular term and lit from the front ([`diffuse`]; the same at every
/// `n`): Phong draws the highlight's own steep curvature and every method
/// the terminator's slope change, either of which would swamp the slope
/// changes at the edges that make the bands; and the highlight material's
/// blue has a third of white's luma.
pub fn sphere_rows(stacks: &[u32], exponents: &[u32], turns: u32, kernel: &LogKernel) -> Vec<Row> {
    let mut out = Vec::new();
    for &k in stacks {
        for shading in METHODS {
            let mach: Vec<Option<MachBands>> = (0..turns)
                .map(|turn| {
                    let s = diffuse(&sphere_scene(k, 1, shading, turn));
                    mach_bands(&s, &Shot::core(&s), kernel)
                })
                .collect();
            for &n in exponents {
                let rows: Vec<Row> = (0..turns)
                    .map(|turn| {
                        let s = sphere_scene(k, n, shading, turn);
                        let m = Measured {
                            mach: mach[turn as usize],
                            highlight: highlight(&s, &Shot::core(&s)),
                        };
                        row("sphere", k, n, &s, shading, &m)
                    })
                    .collect();
                out.extend(mean_row(&rows));
            }
        }
    }
    out.sort_by_key(|r| {
        (
            r.level,
            r.n,
            METHODS.iter().position(|m| method_name(*m) == r.method),
        )
    });
    out
}

/// The row of `rows` (one scene in several orientations) with every
/// measure the mean of theirs; `None` when there are none.
fn mean_row(rows: &[Row]) -> Option<Row> {
    let first = rows.first()?;
    let field = |f: fn(&Row) -> Option<f64>| mean(rows.iter().map(f));
    Some(Row {
        mach_mean: field(|r| r.mach_mean),
        mach_max: field(|r| r.mach_max),
        edge_samples: rows.iter().map(|r| r.edge_samples).sum(),
        reference_peak: field(|r| r.reference_peak),
        peak: field(|r| r.peak),
        highlight_lost: field(|r| r.highlight_lost),
        ..first.clone()
    })
}

/// The mean of `values`, or `None` if any is `None` (or there are none).
fn mean(values: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let v: Vec<f64> = values.collect::<Option<_>>()?;
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mean_needs_every_value() {
        assert_eq!(mean([Some(1.0), Some(3.0)].into_iter()), Some(2.0));
        assert_eq!(mean([Some(1.0), None].into_iter()), None);
        assert_eq!(mean(std::iter::empty()), None);
    }
}
