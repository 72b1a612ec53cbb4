//! The perceived image: intensity with the eye's enhancement of its first
//! and second spatial derivatives.

use std::f64::consts::PI;

use super::image::Image;
use super::kernel::LogKernel;

/// The weights of the perception model `P = I + a |grad I| - b (LoG * I)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Perception {
    /// The second-derivative filter.
    pub kernel: LogKernel,
    /// `a`, on the gradient magnitude (pixels): a slope of `s` steps a
    /// pixel brightens by `a s` steps.
    pub gradient_weight: f64,
    /// `b`, on the negative LoG response (pixels squared).
    pub log_weight: f64,
}

impl Perception {
    /// The classic kernel (sigma 3, window 27) with `a = 1` and
    /// `b = sqrt(2 pi) sigma^2`: with that `b`, a slope change of `s` steps
    /// a pixel shows as a band `s sigma` steps high (the rise of the ramp
    /// over one sigma) on the edge, bright where the profile bends down,
    /// dark where it bends up.
    pub fn classic() -> Self {
        Self::with_kernel(LogKernel::classic())
    }

    /// `kernel` with the weights of [`classic`](Self::classic) for its
    /// sigma.
    pub fn with_kernel(kernel: LogKernel) -> Self {
        let s = kernel.sigma();
        Self {
            kernel,
            gradient_weight: 1.0,
            log_weight: (2.0 * PI).sqrt() * s * s,
        }
    }

    /// The perceived image of `image`.
    pub fn perceive(&self, image: &Image) -> Image {
        let grad = gradient_magnitude(image);
        let log = self.kernel.apply(image);
        Image::from_fn(image.width(), image.height(), |x, y| {
            image.get(x, y) + self.gradient_weight * grad.get(x, y)
                - self.log_weight * log.get(x, y)
        })
    }
}

/// `|grad I|` by central differences (one-sided at the border), in the
/// image's units per pixel.
pub fn gradient_magnitude(image: &Image) -> Image {
    let (w, h) = (image.width() as isize, image.height() as isize);
    Image::from_fn(image.width(), image.height(), |x, y| {
        let (x, y) = (x as isize, y as isize);
        let diff = |a: (isize, isize), b: (isize, isize)| {
            let span = ((b.0 - a.0) + (b.1 - a.1)) as f64;
            if span == 0.0 {
                0.0
            } else {
                (image.clamped(b.0, b.1) - image.clamped(a.0, a.1)) / span
            }
        };
        let gx = diff(((x - 1).max(0), y), ((x + 1).min(w - 1), y));
        let gy = diff((x, (y - 1).max(0)), (x, (y + 1).min(h - 1)));
        gx.hypot(gy)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ramp_brightens_by_its_slope_and_a_kink_shows_a_band_of_s_sigma() {
        let p = Perception::classic();
        let ramp = Image::from_fn(80, 40, |x, _| 50.0 + 1.5 * x as f64);
        let seen = p.perceive(&ramp);
        assert!((seen.get(40, 20) - ramp.get(40, 20) - 1.5).abs() < 1e-9);
        // A bend downwards by 2 steps a pixel at x = 40.5: a bright band of
        // about 2 sigma = 6 steps on the edge.
        let bend = Image::from_fn(81, 41, |x, _| {
            let t = x as f64 - 40.0;
            100.0 + if t < 0.0 { 2.0 * t } else { 0.0 }
        });
        let seen = p.perceive(&bend);
        let band = seen.get(40, 20) - bend.get(40, 20) - p.gradient_weight;
        assert!((band - 6.0).abs() < 0.15, "band {band}");
        // The gradient is 0 on the flat side, the kink's band on both.
        let flat_side = seen.get(70, 20) - bend.get(70, 20);
        assert!(flat_side.abs() < 1e-6, "{flat_side}");
    }

    #[test]
    fn gradient_by_central_differences() {
        let im = Image::from_fn(10, 10, |x, y| 3.0 * x as f64 + 4.0 * y as f64);
        let g = gradient_magnitude(&im);
        assert!((g.get(5, 5) - 5.0).abs() < 1e-12);
        assert!((g.get(0, 9) - 5.0).abs() < 1e-12);
    }
}
