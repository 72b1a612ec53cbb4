//! Running the core and the oracle on the same triangle and comparing them.

use fixel::{FrameBuf, Interpolation, RasterError, Rasterizer, Rgba, RgbaZ, ScreenVertex, Shading};

use crate::compare::{compare_coverage, compare_isolated, Report};
use crate::oracle::{self, Config, Reject, Triangle};

/// The background color of a [`Canvas`] (its Z is 65535).
pub const BACKGROUND: Rgba = Rgba::new(7, 11, 13, 17);

/// Reusable storage for drawing one triangle at a time into a cleared frame.
#[derive(Clone, Debug)]
pub struct Canvas {
    pixels: Vec<RgbaZ>,
    width: u16,
    height: u16,
}

/// What core and oracle did with one triangle.
#[derive(Clone, Debug, PartialEq)]
pub struct Checked {
    /// The core's result.
    pub core: Result<(), RasterError>,
    /// The oracle's verdict.
    pub oracle: Result<(), Reject>,
    /// The comparison; for a triangle the oracle rejects, against no
    /// fragments, so any write by the core shows in `only_core`.
    pub report: Report,
}

impl Checked {
    /// Whether core and oracle agree on rejection and the core's coverage
    /// matches the oracle's sample for sample (nothing written if rejected).
    pub fn agrees(&self) -> bool {
        self.core == self.oracle.map_err(Reject::to_core) && self.report.coverage_matches()
    }
}

impl Canvas {
    /// A `width x height` canvas.
    pub fn new(width: u16, height: u16) -> Self {
        Self {
            pixels: vec![RgbaZ::cleared(BACKGROUND); usize::from(width) * usize::from(height)],
            width,
            height,
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u16 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u16 {
        self.height
    }

    /// The pixels after the last draw, row after row.
    pub fn pixels(&self) -> &[RgbaZ] {
        &self.pixels
    }

    /// The pixel at `(x, y)` after the last draw.
    pub fn pixel(&self, x: u16, y: u16) -> RgbaZ {
        self.pixels[usize::from(y) * usize::from(self.width) + usize::from(x)]
    }

    /// The oracle's configuration for this canvas and `S` subpixel bits.
    pub fn config(&self, subpixel_bits: u32) -> Config {
        Config {
            subpixel_bits,
            width: self.width,
            height: self.height,
        }
    }

    /// Clears the canvas and draws `v` on it with the core.
    pub fn draw<M: Interpolation, const S: u32>(
        &mut self,
        v: &[ScreenVertex; 3],
        shading: Shading,
    ) -> Result<(), RasterError> {
        self.pixels.fill(RgbaZ::cleared(BACKGROUND));
        let mut frame = FrameBuf::new(&mut self.pixels, self.width, self.height)
            .expect("storage sized at creation");
        Rasterizer::<M, S>::new().draw(&mut frame, v, shading)
    }

    /// Draws `v` with the core and compares with the oracle: coverage,
    /// rejection and every attribute's error.
    ///
    /// All vertex depths must be below 65535 (see [`compare_isolated`]).
    pub fn check<M: Interpolation, const S: u32>(
        &mut self,
        v: &[ScreenVertex; 3],
        shading: Shading,
    ) -> Checked {
        self.run::<M, S>(v, shading, true)
    }

    /// [`Canvas::check`] for coverage and rejection only (no attribute
    /// statistics in the report).
    pub fn check_coverage<M: Interpolation, const S: u32>(
        &mut self,
        v: &[ScreenVertex; 3],
        shading: Shading,
    ) -> Checked {
        self.run::<M, S>(v, shading, false)
    }

    fn run<M: Interpolation, const S: u32>(
        &mut self,
        v: &[ScreenVertex; 3],
        shading: Shading,
        attributes: bool,
    ) -> Checked {
        let core = self.draw::<M, S>(v, shading);
        let tri = Triangle::from_core(v, shading);
        let cfg = self.config(S);
        let frame = FrameBuf::new(&mut self.pixels, self.width, self.height)
            .expect("storage sized at creation");
        let (oracle, report) = if attributes {
            let fragments = oracle::rasterize(&tri, &cfg);
            let report = compare_isolated(&frame, fragments.as_deref().unwrap_or(&[]), tri.shading);
            (fragments.map(|_| ()), report)
        } else {
            let samples = oracle::coverage(&tri, &cfg);
            let report = compare_coverage(&frame, samples.as_deref().unwrap_or(&[]));
            (samples.map(|_| ()), report)
        };
        Checked {
            core,
            oracle,
            report,
        }
    }
}
