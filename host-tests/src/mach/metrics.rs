//! The two measures of Gouraud's artifacts: how strong the Mach bands at
//! the polygon edges are, and how much of the highlight is lost.

use glam::DVec2;

use super::edges::ScreenEdge;
use super::image::{Image, Mask};

/// The Mach-band strength of a frame: the size of the LoG response along
/// its polygon edges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MachBands {
    /// The mean band of the edges, weighted by their length inside, in
    /// 8-bit steps a pixel squared.
    pub mean: f64,
    /// The strongest edge's band.
    pub max: f64,
    /// Edges measured.
    pub edges: usize,
    /// Edge samples measured (on the edges themselves).
    pub samples: usize,
}

/// The band of one edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeBand {
    /// Which edge of the slice given.
    pub edge: usize,
    /// The signed mean LoG response along the edge at `offset`, above its
    /// surround.
    pub response: f64,
    /// Pixels across the edge (along its normal `(-dy, dx)`) where the
    /// response is largest.
    pub offset: isize,
    /// Samples on the edge inside.
    pub samples: usize,
}

/// The fewest samples inside for an edge to count: a band shorter than
/// this is too short to see, and its mean too noisy to trust.
pub const MIN_SAMPLES: usize = 8;

/// How far either side of a band the surrounding response is taken, in
/// sigmas: at `2 sigma` a slope change's own response has fallen to
/// `exp(-2) = 13.5%` of its peak.
pub const SURROUND: f64 = 2.0;

/// The band of each edge of `edges` in the LoG response `response`, with
/// the kernel's `sigma`.
///
/// Along each edge, points every half pixel are taken, and at each whole
/// offset `d` across it (along the edge's unit normal) the pixel under
/// `point + d normal`, if `inside` has it. The signed mean of the response
/// over those pixels is the edge's cross profile `r(d)`: a Mach band runs
/// along the edge, so the response adds up along it while the noise of
/// 8-bit rounding averages out. The band at `d` is `r(d)` above its
/// surround, `r(d) - (r(d - D) + r(d + D)) / 2` with `D = 2 sigma`
/// ([`SURROUND`]): the curvature of the smooth shading, which every method
/// shares with the surface it approximates, changes little over `2 D` and
/// cancels, while a slope change (Gouraud) keeps 86% of its peak on the
/// edge and a step (flat shading) 1.5 times its lobe at `sigma` beside it.
/// The edge's band is the one of largest size over `|d| <= sigma`.
///
/// Pass the coverage mask eroded by the kernel's radius as `inside`, so
/// that no window sees the silhouette or the background. Offsets with
/// fewer than [`MIN_SAMPLES`] samples inside are not used; an edge with
/// none usable is left out.
pub fn edge_bands(
    response: &Image,
    inside: &Mask,
    edges: &[ScreenEdge],
    sigma: f64,
) -> Vec<EdgeBand> {
    let reach = sigma.round() as isize;
    let surround = (SURROUND * sigma).round() as isize;
    let pixel = |p: DVec2| -> Option<(usize, usize)> {
        let (x, y) = (p.x.floor(), p.y.floor());
        if x < 0.0 || y < 0.0 {
            return None;
        }
        let (x, y) = (x as usize, y as usize);
        inside.get(x, y).then_some((x, y))
    };
    let mut out = Vec::new();
    for (k, e) in edges.iter().enumerate() {
        let along = e.b - e.a;
        if along.length() == 0.0 {
            continue;
        }
        let normal = DVec2::new(-along.y, along.x).normalize();
        let samples = e.points(0.5).filter(|&p| pixel(p).is_some()).count();
        if samples < MIN_SAMPLES {
            continue;
        }
        let cross = |d: isize| -> Option<f64> {
            let (sum, n) = e
                .points(0.5)
                .filter_map(|p| pixel(p + normal * d as f64))
                .fold((0.0, 0usize), |(s, n), (x, y)| {
                    (s + response.get(x, y), n + 1)
                });
            (n >= MIN_SAMPLES).then(|| sum / n as f64)
        };
        let best = (-reach..=reach)
            .filter_map(|d| {
                let band = cross(d)? - (cross(d - surround)? + cross(d + surround)?) / 2.0;
                Some((band, d))
            })
            .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()));
        if let Some((response, offset)) = best {
            out.push(EdgeBand {
                edge: k,
                response,
                offset,
                samples,
            });
        }
    }
    out
}

/// The Mach-band strength of the LoG response `response` at `edges`: the
/// [`edge_bands`], their `|response|` averaged with the edges' samples as
/// weights. `None` when no edge has a band inside.
pub fn mach_band_strength(
    response: &Image,
    inside: &Mask,
    edges: &[ScreenEdge],
    sigma: f64,
) -> Option<MachBands> {
    let bands = edge_bands(response, inside, edges, sigma);
    let samples: usize = bands.iter().map(|b| b.samples).sum();
    if samples == 0 {
        return None;
    }
    let weighted: f64 = bands
        .iter()
        .map(|b| b.response.abs() * b.samples as f64)
        .sum();
    Some(MachBands {
        mean: weighted / samples as f64,
        max: bands.iter().map(|b| b.response.abs()).fold(0.0, f64::max),
        edges: bands.len(),
        samples,
    })
}

/// How much of a highlight a frame loses against the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Highlight {
    /// The reference's peak (8-bit steps, unrounded).
    pub reference: f64,
    /// The frame's peak.
    pub peak: f64,
    /// `reference - peak`: the peak intensity lost (negative when the frame
    /// is brighter).
    pub lost: f64,
    /// Where the reference peaks.
    pub at: (usize, usize),
    /// The reference's peak minus the frame's value at the same pixel.
    pub lost_there: f64,
}

/// The highlight error of `frame` (covered where `frame_mask` says)
/// against `reference` (covered where `reference_mask` says): both one
/// channel that holds the specular term alone. `None` when either covers
/// nothing.
pub fn highlight_error(
    frame: &Image,
    frame_mask: &Mask,
    reference: &Image,
    reference_mask: &Mask,
) -> Option<Highlight> {
    let (rx, ry, r) = reference.peak(reference_mask)?;
    let (_, _, p) = frame.peak(frame_mask)?;
    let there = if frame_mask.get(rx, ry) {
        frame.get(rx, ry)
    } else {
        0.0
    };
    Some(Highlight {
        reference: r,
        peak: p,
        lost: r - p,
        at: (rx, ry),
        lost_there: r - there,
    })
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;

    #[test]
    fn the_band_is_the_mean_along_the_edge_above_its_surround() {
        // A response of -4 in column 17 and 0.5 elsewhere, except a noisy
        // +/- 1 checkerboard in column 15.
        let response = Image::from_fn(30, 20, |x, y| match x {
            17 => -4.0,
            15 => 0.5 + if y % 2 == 0 { 1.0 } else { -1.0 },
            _ => 0.5,
        });
        let inside = Mask::from_fn(30, 20, |x, y| (3..27).contains(&x) && (3..17).contains(&y));
        // A vertical edge down column 15 (y grows): its normal (-dy, dx)
        // points to -x, so column 17 is offset -2.
        let edge = ScreenEdge {
            a: DVec2::new(15.5, 4.0),
            b: DVec2::new(15.5, 14.0),
            vertices: [0, 1],
            dihedral: 0.1,
            intensity: [0.0; 2],
        };
        // Sigma 3: offsets up to 3, the surround 6 either side.
        let bands = edge_bands(&response, &inside, &[edge], 3.0);
        assert_eq!(bands.len(), 1);
        assert_eq!((bands[0].response, bands[0].offset), (-4.5, -2));
        assert_eq!(bands[0].samples, 21);
        // Sigma 1: the checkerboard averages to 0.5 + 1/21 over 11 even
        // rows and 10 odd ones; its surround, at offsets -2 and 2, is
        // (-4 + 0.5) / 2.
        let near = edge_bands(&response, &inside, &[edge], 1.0);
        assert_eq!(near[0].offset, 0);
        assert!((near[0].response - (0.5 + 1.0 / 21.0 + 1.75)).abs() < 1e-12);
        let m = mach_band_strength(&response, &inside, &[edge, edge], 3.0).expect("bands");
        assert_eq!((m.mean, m.max, m.edges, m.samples), (4.5, 4.5, 2, 42));
        // A response that varies linearly across the edge (smooth shading's
        // curvature) has no band.
        let smooth = Image::from_fn(30, 20, |x, _| 0.1 * x as f64);
        let m = mach_band_strength(&smooth, &inside, &[edge], 3.0).expect("bands");
        assert!(m.mean < 1e-12, "{m:?}");
        // An edge outside the mask has no band.
        let none = Mask::from_fn(30, 20, |_, _| false);
        assert!(mach_band_strength(&response, &none, &[edge], 3.0).is_none());
    }

    #[test]
    fn the_highlight_lost_is_the_difference_of_the_peaks() {
        let all = Mask::from_fn(8, 8, |_, _| true);
        let reference = Image::from_fn(8, 8, |x, y| if (x, y) == (3, 4) { 200.0 } else { 10.0 });
        let frame = Image::from_fn(8, 8, |x, y| if (x, y) == (5, 4) { 150.0 } else { 20.0 });
        let h = highlight_error(&frame, &all, &reference, &all).expect("peaks");
        assert_eq!(
            (h.reference, h.peak, h.lost, h.at, h.lost_there),
            (200.0, 150.0, 50.0, (3, 4), 180.0)
        );
    }
}
