//! A figure's pixels: plots drawn by plotters into an RGB buffer, frames
//! copied in by nearest-neighbour magnification, the whole written as a
//! PNG with the `png` crate.

use std::fs::File;
use std::io::{self, BufWriter};
use std::path::Path;

use fixel::RgbaZ;
use fixel_host_tests::mach::{Image, Mask};
use plotters::coord::Shift;
use plotters::prelude::*;

/// A drawing area over a [`Canvas`].
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// The outcome of drawing a figure.
pub type Drawn = Result<(), Box<dyn std::error::Error>>;

/// An RGB image of `width x height`, 8 bits a channel, row after row.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Picture {
    /// Width.
    pub width: usize,
    /// Height.
    pub height: usize,
    /// Pixels.
    pub rgb: Vec<[u8; 3]>,
}

impl Picture {
    /// A core frame's colours (alpha and Z dropped).
    pub fn frame(pixels: &[RgbaZ], width: usize, height: usize) -> Self {
        assert_eq!(pixels.len(), width * height, "frame size");
        Self {
            width,
            height,
            rgb: pixels
                .iter()
                .map(|p| [p.color.r, p.color.g, p.color.b])
                .collect(),
        }
    }

    /// `image` as grey where `mask` is set, black elsewhere: `lo..=hi`
    /// mapped linearly onto `0..=255`, clamped.
    pub fn grey(image: &Image, mask: &Mask, lo: f64, hi: f64) -> Self {
        let (width, height) = (image.width(), image.height());
        let span = (hi - lo).max(f64::EPSILON);
        let mut rgb = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                let v = if mask.get(x, y) {
                    // Clamped into 0..=255 before the cast.
                    ((image.get(x, y) - lo) / span * 255.0)
                        .round()
                        .clamp(0.0, 255.0) as u8
                } else {
                    0
                };
                rgb.push([v; 3]);
            }
        }
        Self { width, height, rgb }
    }
}

/// A figure being drawn: white, `width x height`.
pub struct Canvas {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

impl Canvas {
    /// A white canvas.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            rgb: vec![255; width as usize * height as usize * 3],
        }
    }

    /// Draws with plotters onto the whole canvas.
    pub fn plot(&mut self, draw: impl FnOnce(&Area<'_>) -> Drawn) -> Drawn {
        let root = BitMapBackend::with_buffer(&mut self.rgb, (self.width, self.height))
            .into_drawing_area();
        draw(&root)?;
        root.present()?;
        Ok(())
    }

    /// Sets pixel `(x, y)`; outside the canvas nothing happens.
    pub fn set(&mut self, x: usize, y: usize, rgb: [u8; 3]) {
        if x < self.width as usize && y < self.height as usize {
            let i = (y * self.width as usize + x) * 3;
            self.rgb[i..i + 3].copy_from_slice(&rgb);
        }
    }

    /// Copies `picture` with its top-left corner at `(x0, y0)`, each pixel
    /// a `scale x scale` block (nearest neighbour, no smoothing).
    pub fn blit(&mut self, picture: &Picture, x0: usize, y0: usize, scale: usize) {
        for y in 0..picture.height * scale {
            for x in 0..picture.width * scale {
                let p = picture.rgb[(y / scale) * picture.width + x / scale];
                self.set(x0 + x, y0 + y, p);
            }
        }
    }

    /// A horizontal line one canvas pixel thick from `x0` to `x1`
    /// (exclusive) at `y`.
    pub fn hline(&mut self, x0: usize, x1: usize, y: usize, rgb: [u8; 3]) {
        for x in x0..x1 {
            self.set(x, y, rgb);
        }
    }

    /// Writes the canvas as an 8-bit RGB PNG.
    pub fn save(&self, path: &Path) -> io::Result<()> {
        let file = BufWriter::new(File::create(path)?);
        let mut encoder = png::Encoder::new(file, self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        // Plots are mostly flat colour: the best deflate with an adaptive
        // filter keeps the figures a few times smaller than the default.
        encoder.set_compression(png::Compression::Best);
        encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut writer = encoder.write_header().map_err(io::Error::other)?;
        writer
            .write_image_data(&self.rgb)
            .map_err(io::Error::other)?;
        writer.finish().map_err(io::Error::other)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blit_magnifies_by_blocks() {
        let p = Picture {
            width: 2,
            height: 1,
            rgb: vec![[1, 2, 3], [4, 5, 6]],
        };
        let mut c = Canvas::new(6, 3);
        c.blit(&p, 1, 1, 2);
        let at = |x: usize, y: usize| {
            let i = (y * 6 + x) * 3;
            [c.rgb[i], c.rgb[i + 1], c.rgb[i + 2]]
        };
        assert_eq!(at(0, 1), [255; 3]);
        assert_eq!([at(1, 1), at(2, 1), at(1, 2), at(2, 2)], [[1, 2, 3]; 4]);
        assert_eq!([at(3, 1), at(4, 2)], [[4, 5, 6]; 2]);
        assert_eq!(at(5, 1), [255; 3]);
    }

    #[test]
    fn grey_stretches_and_blacks_out_the_background() {
        let im = Image::from_fn(4, 1, |x, _| 10.0 * x as f64);
        let m = Mask::from_fn(4, 1, |x, _| x > 0);
        let p = Picture::grey(&im, &m, 10.0, 20.0);
        assert_eq!(p.rgb, vec![[0; 3], [0; 3], [255; 3], [255; 3]]);
    }
}
