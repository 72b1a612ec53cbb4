//! A scene drawn for the analysis: by the core into an 8-bit frame, or by
//! the f64 oracle without rounding.

use fixel::pipeline::DrawOptions;
use fixel::{Exact, Rgba, RgbaZ};

use super::edges::{polygon_edges, ScreenEdge, COPLANAR};
use super::image::{Channel, Image, Mask};
use crate::oracle3d::render_mesh;
use crate::scene3d::{render, Scene3d};

/// A frame and where it is covered.
#[derive(Clone, Debug, PartialEq)]
pub struct Shot {
    /// The frame's pixels, row after row.
    pub pixels: Vec<RgbaZ>,
    /// Width.
    pub width: usize,
    /// Height.
    pub height: usize,
    /// Where something was drawn.
    pub mask: Mask,
}

impl Shot {
    /// `s` drawn by the core (`Exact`, 4 subpixel bits, the default draw
    /// options) on black.
    pub fn core(s: &Scene3d) -> Self {
        let (width, height) = (usize::from(s.scene.width), usize::from(s.scene.height));
        let pixels = render::<Exact, 4>(s, DrawOptions::DEFAULT, Rgba::BLACK).pixels;
        let mask = Mask::covered(&pixels, width, height);
        Self {
            pixels,
            width,
            height,
            mask,
        }
    }

    /// One channel of the frame.
    pub fn image(&self, channel: Channel) -> Image {
        Image::from_frame(&self.pixels, self.width, self.height, channel)
    }
}

/// `s` drawn by the oracle: each pixel the unrounded colour of its nearest
/// fragment (8-bit scale) after the depth test, 0 where nothing is drawn; and the coverage.
///
/// # Panics
///
/// If the oracle refuses the scene (the analysis scenes fit the guard
/// band).
pub fn oracle(s: &Scene3d, channel: Channel) -> (Image, Mask) {
    let (w, h) = (usize::from(s.scene.width), usize::from(s.scene.height));
    // Cleared at the far plane; the depth test is strictly less, as in the
    // core's frame.
    let mut depth = vec![u16::MAX; w * h];
    let mut image = Image::filled(w, h, 0.0);
    for spec in &s.meshes {
        for f in render_mesh(s.oracle(), &spec.mesh).expect("the scene fits") {
            let (x, y) = (usize::from(f.x), usize::from(f.y));
            let z = f.rounded_z();
            if z < depth[y * w + x] {
                depth[y * w + x] = z;
                image.set(x, y, channel.of(f.rgb));
            }
        }
    }
    let mask = Mask::from_fn(w, h, |x, y| depth[y * w + x] < u16::MAX);
    (image, mask)
}

/// The polygon edges of every mesh of `s` ([`polygon_edges`] with
/// [`COPLANAR`]).
pub fn edges(s: &Scene3d) -> Vec<ScreenEdge> {
    s.meshes
        .iter()
        .flat_map(|m| polygon_edges(s.oracle(), &m.mesh, COPLANAR))
        .collect()
}
