//! The f64 oracle of the screen-space contract (ARCHITECTURE.md, "The contract").
//!
//! Written from the contract alone, without any of the core's raster code:
//! vertices are snapped to the subpixel grid ([`snap`]) and checked against
//! the guard band ([`guard_band`]), samples at pixel centers are tested with
//! the top-left rule ([`covered_samples`], [`is_top_left`]) and attributes
//! interpolated by barycentric weights ([`rasterize`] returns the
//! [`Fragment`]s). [`OracleFrame`] adds the depth test for whole scenes.
//!
//! # Exactness
//!
//! Snapped coordinates are multiples of `2^-S` pixel inside the guard band,
//! so every edge function is an integer below `2^31` in units of `2^-2S`
//! pixel², computed exactly in f64. An attribute's numerator
//! `N = E0 a0 + E1 a1 + E2 a2` (values below `2^16`) stays below `2^49`
//! units, also exact, so the unrounded value `N / D` is the correctly rounded
//! f64 quotient of the exact rational. Two consequences the tests rely on:
//! the rounding `floor(v + 1/2)` the oracle applies is the exact one, ties
//! included (a tie `k + 1/2` is representable and the division returns it
//! exactly); and a value that is not a tie lies at least `1 / (2D) >= 2^-31`
//! from one, far more than the quotient's error.

mod coverage;
mod frame;
mod interp;
mod snap;

pub use coverage::{covered_samples, edge_function, is_top_left, Sample};
pub use frame::{OracleFrame, OraclePixel};
pub use interp::{is_near_tie, round_half_up, Fragment, NEAR_TIE};
pub use snap::{guard_band, snap, snap_vertex, target_fits};

use glam::DVec2;

/// How a triangle's color varies across it (the contract's two screen-space modes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shading {
    /// The first vertex's color everywhere.
    Flat,
    /// Each of R, G, B, A interpolated like Z.
    Gouraud,
}

impl From<fixel::Shading> for Shading {
    fn from(s: fixel::Shading) -> Self {
        match s {
            fixel::Shading::Flat => Self::Flat,
            fixel::Shading::Gouraud => Self::Gouraud,
        }
    }
}

/// A screen-space vertex: position in pixels (x right, y down), depth, color.
///
/// `x` and `y` must be I16F16 values (multiples of `2^-16` in
/// `-32768..32768`) carried exactly in f64; the host's conversion of scene
/// input produces them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex {
    /// Position in pixels.
    pub pos: DVec2,
    /// Depth, 0 near, 65535 far.
    pub z: u16,
    /// R, G, B, A.
    pub color: [u8; 4],
}

impl From<fixel::ScreenVertex> for Vertex {
    fn from(v: fixel::ScreenVertex) -> Self {
        Self {
            pos: DVec2::new(v.x.to_num::<f64>(), v.y.to_num::<f64>()),
            z: v.z,
            color: v.color.to_array(),
        }
    }
}

/// One triangle to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// The vertices in the caller's order (either winding).
    pub vertices: [Vertex; 3],
    /// Flat or Gouraud color.
    pub shading: Shading,
}

impl Triangle {
    /// The oracle's copy of a core triangle.
    pub fn from_core(v: &[fixel::ScreenVertex; 3], shading: fixel::Shading) -> Self {
        Self {
            vertices: v.map(Vertex::from),
            shading: shading.into(),
        }
    }
}

/// The target and the subpixel precision a triangle is drawn with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Config {
    /// Subpixel bits `S`, 4..=8.
    pub subpixel_bits: u32,
    /// Target width in pixels.
    pub width: u16,
    /// Target height in pixels.
    pub height: u16,
}

/// Why the contract draws nothing of a triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reject {
    /// A snapped vertex lies outside the guard band.
    OutsideGuardBand,
    /// `ceil(W/2)` or `ceil(H/2)` exceeds `2^(14-S)`.
    TargetTooLarge,
}

impl Reject {
    /// The core's error for the same case.
    pub fn to_core(self) -> fixel::RasterError {
        match self {
            Self::OutsideGuardBand => fixel::RasterError::OutsideGuardBand,
            Self::TargetTooLarge => fixel::RasterError::TargetTooLarge,
        }
    }
}

/// Every sample `tri` covers on its own, with the unrounded attributes there,
/// in row-major order; or why it is rejected.
pub fn rasterize(tri: &Triangle, cfg: &Config) -> Result<Vec<Fragment>, Reject> {
    Ok(interp::fragments(tri, &coverage(tri, cfg)?))
}

/// The samples `tri` covers, row-major, with their barycentric weights; or
/// why it is rejected. The first half of [`rasterize`].
pub fn coverage(tri: &Triangle, cfg: &Config) -> Result<Vec<Sample>, Reject> {
    if !target_fits(cfg) {
        return Err(Reject::TargetTooLarge);
    }
    let snapped = tri.vertices.map(|v| snap_vertex(v.pos, cfg.subpixel_bits));
    if !snapped.iter().all(|&p| guard_band(p, cfg)) {
        return Err(Reject::OutsideGuardBand);
    }
    Ok(covered_samples(snapped, cfg.width, cfg.height))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(p: [(f64, f64); 3], z: [u16; 3], shading: Shading) -> Triangle {
        let color = [[255, 0, 0, 255], [0, 255, 0, 128], [0, 0, 255, 0]];
        Triangle {
            vertices: [0, 1, 2].map(|k| Vertex {
                pos: DVec2::new(p[k].0, p[k].1),
                z: z[k],
                color: color[k],
            }),
            shading,
        }
    }

    const CFG: Config = Config {
        subpixel_bits: 4,
        width: 8,
        height: 8,
    };

    #[test]
    fn interpolates_a_right_triangle() {
        // z = 100 x + 200 y on (0,0), (8,0), (0,8); the hypotenuse x + y = 8
        // is a right edge, so samples with i + j < 7 are covered: 28.
        let t = tri(
            [(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)],
            [0, 800, 1600],
            Shading::Gouraud,
        );
        let f = rasterize(&t, &CFG).unwrap();
        assert_eq!(f.len(), 28);
        for s in &f {
            assert!(s.x + s.y < 7);
            let (x, y) = (f64::from(s.x) + 0.5, f64::from(s.y) + 0.5);
            assert_eq!(s.z, 100.0 * x + 200.0 * y);
            // Alpha runs 255 -> 128 -> 0 along the same weights.
            assert_eq!(
                s.color[3],
                255.0 + (128.0 - 255.0) * x / 8.0 - 255.0 * y / 8.0
            );
        }
        // Either winding gives the same fragments.
        let mut back = t;
        back.vertices.swap(1, 2);
        assert_eq!(rasterize(&back, &CFG).unwrap(), f);
    }

    #[test]
    fn exact_ties_round_up() {
        // z = x: every sample center is a tie i + 1/2, stored as i + 1.
        let t = tri(
            [(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)],
            [0, 8, 0],
            Shading::Flat,
        );
        for s in rasterize(&t, &CFG).unwrap() {
            assert_eq!(s.z, f64::from(s.x) + 0.5);
            assert!(s.near_tie(Shading::Flat));
            assert_eq!(s.rounded_z(), s.x + 1);
            assert_eq!(s.rounded_color(), [255, 0, 0, 255]);
        }
    }

    #[test]
    fn rejects_outside_the_band_and_too_large_targets() {
        let far = tri(
            [(0.0, 0.0), (1028.0, 0.0), (0.0, 8.0)],
            [0; 3],
            Shading::Flat,
        );
        assert_eq!(rasterize(&far, &CFG), Err(Reject::OutsideGuardBand));
        let big = Config { width: 2050, ..CFG };
        assert_eq!(rasterize(&far, &big), Err(Reject::TargetTooLarge));
    }
}
