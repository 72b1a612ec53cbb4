//! The oracle's frame: whole scenes with the contract's depth test.

use super::{rasterize, Config, Reject, Triangle};

/// One pixel of an [`OracleFrame`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OraclePixel {
    /// R, G, B, A.
    pub color: [u8; 4],
    /// Depth.
    pub z: u16,
    /// Whether a fragment that reached this pixel had Z or a channel within
    /// [`super::NEAR_TIE`] of a rounding tie (so an implementation rounding
    /// ties differently could differ here).
    pub near_tie: bool,
}

/// A frame drawn by the oracle: each triangle rasterized on its own, its
/// fragments rounded half up, then the depth test (fragment Z strictly less
/// than the stored Z) decides which write R, G, B, A and Z.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OracleFrame {
    width: u16,
    height: u16,
    subpixel_bits: u32,
    pixels: Vec<OraclePixel>,
    passed: u64,
    failed: u64,
}

impl OracleFrame {
    /// A `width x height` frame cleared to `background` at Z = 65535, for
    /// triangles snapped with `subpixel_bits`.
    pub fn new(width: u16, height: u16, subpixel_bits: u32, background: [u8; 4]) -> Self {
        let clear = OraclePixel {
            color: background,
            z: u16::MAX,
            near_tie: false,
        };
        Self {
            width,
            height,
            subpixel_bits,
            pixels: vec![clear; usize::from(width) * usize::from(height)],
            passed: 0,
            failed: 0,
        }
    }

    /// The configuration triangles are drawn with.
    pub fn config(&self) -> Config {
        Config {
            subpixel_bits: self.subpixel_bits,
            width: self.width,
            height: self.height,
        }
    }

    /// Draws `tri` with the depth test; a rejected triangle writes nothing.
    pub fn draw(&mut self, tri: &Triangle) -> Result<(), Reject> {
        let fragments = rasterize(tri, &self.config())?;
        for f in fragments {
            let i = usize::from(f.y) * usize::from(self.width) + usize::from(f.x);
            let px = &mut self.pixels[i];
            px.near_tie |= f.near_tie(tri.shading);
            let z = f.rounded_z();
            if z < px.z {
                px.color = f.rounded_color();
                px.z = z;
                self.passed += 1;
            } else {
                self.failed += 1;
            }
        }
        Ok(())
    }

    /// Fragments that passed and that failed the depth test so far.
    pub fn depth_tests(&self) -> (u64, u64) {
        (self.passed, self.failed)
    }

    /// Width in pixels.
    pub fn width(&self) -> u16 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u16 {
        self.height
    }

    /// The pixel at `(x, y)`.
    ///
    /// # Panics
    ///
    /// If `(x, y)` lies outside the frame.
    pub fn pixel(&self, x: u16, y: u16) -> OraclePixel {
        assert!(
            x < self.width && y < self.height,
            "({x}, {y}) outside the frame"
        );
        self.pixels[usize::from(y) * usize::from(self.width) + usize::from(x)]
    }

    /// All pixels, row after row.
    pub fn pixels(&self) -> &[OraclePixel] {
        &self.pixels
    }
}
