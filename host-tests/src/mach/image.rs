//! Grey images in f64 and the masks that say where a surface was drawn.

use fixel::{RgbaZ, Z_FAR};

/// Values on a grid of `width x height`, row after row.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Grid<T> {
    width: usize,
    height: usize,
    data: Vec<T>,
}

/// A grey image of `f64` samples on the 8-bit scale (0 is black, 255
/// white) unless a caller says otherwise.
pub type Image = Grid<f64>;

/// A boolean image: where a surface covers the frame.
pub type Mask = Grid<bool>;

impl<T> Grid<T> {
    /// The grid whose value at `(x, y)` is `f(x, y)`.
    pub fn from_fn(width: usize, height: usize, mut f: impl FnMut(usize, usize) -> T) -> Self {
        let mut data = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                data.push(f(x, y));
            }
        }
        Self {
            width,
            height,
            data,
        }
    }

    /// Width.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height.
    pub fn height(&self) -> usize {
        self.height
    }
}

/// Which channel of an RGB pixel an [`Image`] takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    /// Red.
    Red,
    /// Green.
    Green,
    /// Blue.
    Blue,
    /// The Rec. 709 luma `0.2126 R + 0.7152 G + 0.0722 B`.
    Luma,
}

impl Channel {
    /// The channel's value of `rgb` (8-bit scale).
    pub fn of(self, rgb: [f64; 3]) -> f64 {
        match self {
            Self::Red => rgb[0],
            Self::Green => rgb[1],
            Self::Blue => rgb[2],
            Self::Luma => 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2],
        }
    }
}

impl Image {
    /// An image of `width x height` samples, all `value`.
    pub fn filled(width: usize, height: usize, value: f64) -> Self {
        Self {
            width,
            height,
            data: vec![value; width * height],
        }
    }

    /// One channel of a frame of the core, row after row.
    ///
    /// # Panics
    ///
    /// If `pixels` does not hold `width * height` pixels.
    pub fn from_frame(pixels: &[RgbaZ], width: usize, height: usize, channel: Channel) -> Self {
        assert_eq!(pixels.len(), width * height, "frame size");
        Self {
            width,
            height,
            data: pixels
                .iter()
                .map(|p| {
                    let c = p.color;
                    channel.of([c.r, c.g, c.b].map(f64::from))
                })
                .collect(),
        }
    }

    /// The sample at `(x, y)`.
    ///
    /// # Panics
    ///
    /// If `(x, y)` lies outside the image.
    pub fn get(&self, x: usize, y: usize) -> f64 {
        assert!(x < self.width && y < self.height, "({x}, {y}) outside");
        self.data[y * self.width + x]
    }

    /// The sample at `(x, y)` with the coordinates clamped into the image
    /// (the border repeated outwards).
    pub fn clamped(&self, x: isize, y: isize) -> f64 {
        let cx = x.clamp(0, self.width as isize - 1) as usize;
        let cy = y.clamp(0, self.height as isize - 1) as usize;
        self.data[cy * self.width + cx]
    }

    /// Sets the sample at `(x, y)`.
    ///
    /// # Panics
    ///
    /// If `(x, y)` lies outside the image.
    pub fn set(&mut self, x: usize, y: usize, value: f64) {
        assert!(x < self.width && y < self.height, "({x}, {y}) outside");
        self.data[y * self.width + x] = value;
    }

    /// All samples, row after row.
    pub fn samples(&self) -> &[f64] {
        &self.data
    }

    /// The samples of row `y`.
    pub fn row(&self, y: usize) -> &[f64] {
        &self.data[y * self.width..(y + 1) * self.width]
    }

    /// The sample-wise map `f(self, other)`.
    ///
    /// # Panics
    ///
    /// If the sizes differ.
    pub fn zip_map(&self, other: &Self, f: impl Fn(f64, f64) -> f64) -> Self {
        assert_eq!(
            (self.width, self.height),
            (other.width, other.height),
            "image sizes differ"
        );
        Self {
            width: self.width,
            height: self.height,
            data: self
                .data
                .iter()
                .zip(&other.data)
                .map(|(&a, &b)| f(a, b))
                .collect(),
        }
    }

    /// The largest sample and where it is (the first in row order).
    pub fn peak(&self, mask: &Mask) -> Option<(usize, usize, f64)> {
        let mut best: Option<(usize, usize, f64)> = None;
        for y in 0..self.height {
            for x in 0..self.width {
                let v = self.get(x, y);
                if mask.get(x, y) && best.is_none_or(|b| v > b.2) {
                    best = Some((x, y, v));
                }
            }
        }
        best
    }
}

impl Mask {
    /// The pixels of a core frame that something was drawn to: Z below the
    /// far plane (a frame cleared at `Z_FAR`; the depth test is strict, so
    /// nothing drawn is left there).
    ///
    /// # Panics
    ///
    /// If `pixels` does not hold `width * height` pixels.
    pub fn covered(pixels: &[RgbaZ], width: usize, height: usize) -> Self {
        assert_eq!(pixels.len(), width * height, "frame size");
        Self {
            width,
            height,
            data: pixels.iter().map(|p| p.z < Z_FAR).collect(),
        }
    }

    /// Whether `(x, y)` is set; `false` outside the mask.
    pub fn get(&self, x: usize, y: usize) -> bool {
        x < self.width && y < self.height && self.data[y * self.width + x]
    }

    /// Sets `(x, y)`.
    ///
    /// # Panics
    ///
    /// If `(x, y)` lies outside the mask.
    pub fn set(&mut self, x: usize, y: usize, value: bool) {
        assert!(x < self.width && y < self.height, "({x}, {y}) outside");
        self.data[y * self.width + x] = value;
    }

    /// How many pixels are set.
    pub fn count(&self) -> usize {
        self.data.iter().filter(|&&b| b).count()
    }

    /// The pixels whose whole `(2 radius + 1)`-square window lies inside the
    /// mask (and inside the frame): where a filter of that window sees the
    /// surface alone, not its silhouette or the background.
    pub fn eroded(&self, radius: usize) -> Self {
        // A summed-area table of the set pixels: a window is inside when
        // its count is its area.
        let (w, h) = (self.width, self.height);
        let mut sat = vec![0usize; (w + 1) * (h + 1)];
        for y in 0..h {
            for x in 0..w {
                sat[(y + 1) * (w + 1) + x + 1] = usize::from(self.data[y * w + x])
                    + sat[y * (w + 1) + x + 1]
                    + sat[(y + 1) * (w + 1) + x]
                    - sat[y * (w + 1) + x];
            }
        }
        let side = 2 * radius + 1;
        Self::from_fn(w, h, |x, y| {
            if x < radius || y < radius || x + radius >= w || y + radius >= h {
                return false;
            }
            let (x0, y0, x1, y1) = (x - radius, y - radius, x + radius + 1, y + radius + 1);
            let inside = sat[y1 * (w + 1) + x1] + sat[y0 * (w + 1) + x0]
                - sat[y0 * (w + 1) + x1]
                - sat[y1 * (w + 1) + x0];
            inside == side * side
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erosion_keeps_the_pixels_whose_window_is_inside() {
        // A 9 x 7 block in a 20 x 12 mask: radius 2 leaves 5 x 3.
        let m = Mask::from_fn(20, 12, |x, y| (4..13).contains(&x) && (2..9).contains(&y));
        let e = m.eroded(2);
        assert_eq!(e.count(), 5 * 3);
        assert!(e.get(6, 4) && e.get(10, 6));
        assert!(!e.get(5, 4) && !e.get(11, 6) && !e.get(6, 3) && !e.get(6, 7));
        // A window may not leave the frame either.
        assert_eq!(Mask::from_fn(5, 5, |_, _| true).eroded(2).count(), 1);
    }

    #[test]
    fn luma_weights_sum_to_one() {
        assert!((Channel::Luma.of([255.0; 3]) - 255.0).abs() < 1e-12);
        assert_eq!(Channel::Green.of([1.0, 2.0, 3.0]), 2.0);
    }
}
