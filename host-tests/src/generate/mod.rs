//! Deterministic random triangles, the hard cases of the contract on purpose.
//!
//! A [`TriangleGen`] is seeded explicitly (PCG, so runs repeat bit for bit)
//! and knows its target and subpixel precision, so it can place vertices on
//! pixel centers, on the subpixel grid, exactly at the guard band's extremes
//! or just beyond them. Every vertex is an I16F16 value built from its bits.

mod positions;

use fixel::fixed::types::I16F16;
use fixel::{Rgba, ScreenVertex, Shading};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// The kinds of triangle the generator makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Case {
    /// Vertices anywhere near the target, arbitrary I16F16 (off the grid).
    Arbitrary,
    /// Vertices exactly on pixel centers: edges run through samples.
    PixelCenters,
    /// Vertices on the subpixel grid near the target.
    Grid,
    /// Coordinates exactly halfway between subpixel grid points (snapping ties).
    SnapTies,
    /// Vertices at the guard band's extremes, on the grid or off it by less
    /// than half a subpixel on the inside of the snapping boundary.
    GuardBandExtremes,
    /// One vertex just outside the guard band (after snapping): rejected.
    OutsideGuardBand,
    /// An exactly horizontal edge, the third vertex above or below.
    HorizontalEdge,
    /// An exactly vertical edge.
    VerticalEdge,
    /// Long, thin, nearly collinear: steep attribute gradients.
    Sliver,
    /// About one pixel across.
    OnePixel,
    /// Smaller than a pixel: covers at most a sample or two.
    SubPixel,
    /// Vertices well outside the target (inside the guard band).
    LargerThanScreen,
}

impl Case {
    /// Every case, in a fixed order.
    pub const ALL: [Case; 12] = [
        Case::Arbitrary,
        Case::PixelCenters,
        Case::Grid,
        Case::SnapTies,
        Case::GuardBandExtremes,
        Case::OutsideGuardBand,
        Case::HorizontalEdge,
        Case::VerticalEdge,
        Case::Sliver,
        Case::OnePixel,
        Case::SubPixel,
        Case::LargerThanScreen,
    ];
}

/// A triangle as the generator hands it out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Generated {
    /// Which hard case it exercises.
    pub case: Case,
    /// The vertices, in either winding.
    pub vertices: [ScreenVertex; 3],
    /// Flat or Gouraud.
    pub shading: Shading,
}

/// A seeded generator of triangles for one target size and subpixel precision.
#[derive(Clone, Debug)]
pub struct TriangleGen {
    rng: Pcg64Mcg,
    width: u16,
    height: u16,
    subpixel_bits: u32,
    /// Largest Z a vertex gets: below 65535 so that every covered sample
    /// passes the depth test against a cleared frame.
    pub max_z: u16,
}

impl TriangleGen {
    /// A generator for a `width x height` target and `subpixel_bits` (4..=8).
    pub fn new(seed: u64, width: u16, height: u16, subpixel_bits: u32) -> Self {
        Self {
            rng: Pcg64Mcg::seed_from_u64(seed),
            width,
            height,
            subpixel_bits,
            max_z: u16::MAX - 1,
        }
    }

    /// A triangle of a case drawn uniformly from [`Case::ALL`].
    pub fn next_any(&mut self) -> Generated {
        let case = Case::ALL[self.rng.random_range(0..Case::ALL.len())];
        self.next_case(case)
    }

    /// A triangle of a case drawn from `cases`.
    ///
    /// # Panics
    ///
    /// If `cases` is empty.
    pub fn next_of(&mut self, cases: &[Case]) -> Generated {
        let case = cases[self.rng.random_range(0..cases.len())];
        self.next_case(case)
    }

    /// A triangle of `case`, with random attributes, shading and winding.
    pub fn next_case(&mut self, case: Case) -> Generated {
        let pos = positions::Positions {
            width: self.width,
            height: self.height,
            s: self.subpixel_bits,
        };
        let mut xy = pos.triangle(&mut self.rng, case);
        // A random permutation: both windings, any vertex first.
        let p = self.rng.random_range(0..6);
        xy.swap(0, p % 3);
        if p >= 3 {
            xy.swap(1, 2);
        }
        let zs = self.depths();
        let colors = self.colors();
        let vertices = [0, 1, 2].map(|k| {
            ScreenVertex::new(
                I16F16::from_bits(xy[k].0),
                I16F16::from_bits(xy[k].1),
                zs[k],
                colors[k],
            )
        });
        let shading = if self.rng.random_bool(0.25) {
            Shading::Flat
        } else {
            Shading::Gouraud
        };
        Generated {
            case,
            vertices,
            shading,
        }
    }

    /// Vertex depths: uniform, the extremes, or all equal.
    fn depths(&mut self) -> [u16; 3] {
        let max = self.max_z;
        match self.rng.random_range(0..8) {
            0 => [0, max, self.rng.random_range(0..=max)],
            1 => [self.rng.random_range(0..=max); 3],
            2 => {
                let z = self.rng.random_range(0..max);
                [z, z + 1, z]
            }
            _ => [0; 3].map(|_| self.rng.random_range(0..=max)),
        }
    }

    /// Vertex colors: uniform, the extremes, or one channel constant.
    fn colors(&mut self) -> [Rgba; 3] {
        match self.rng.random_range(0..6) {
            0 => [
                Rgba::new(0, 255, 0, 255),
                Rgba::new(255, 0, 255, 0),
                Rgba::new(255, 255, 0, 1),
            ],
            1 => [Rgba::from_array(self.rng.random()); 3],
            _ => [0; 3].map(|_| Rgba::from_array(self.rng.random())),
        }
    }
}
