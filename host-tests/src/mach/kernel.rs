//! The sampled Laplacian-of-Gaussian kernel: the second-derivative stage of
//! the perception model.

use std::f64::consts::PI;

use super::image::Image;

/// The classic model's scale: sigma = 3 pixels.
pub const SIGMA: f64 = 3.0;

/// The classic model's window: 27 samples, `4.33 sigma` either side of the
/// centre.
pub const WINDOW: usize = 27;

/// Why a kernel cannot be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KernelError {
    /// The window is even or shorter than 3 samples.
    Window(usize),
    /// Sigma is not a finite number above 0.
    Sigma(f64),
}

impl std::fmt::Display for KernelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Window(w) => write!(f, "window {w}: must be odd and at least 3"),
            Self::Sigma(s) => write!(f, "sigma {s}: must be finite and above 0"),
        }
    }
}

impl std::error::Error for KernelError {}

/// `(r^2 / (2 sigma^2) - 1) exp(-r^2 / (2 sigma^2)) / (pi sigma^4)`: the
/// Laplacian of the unit-mass Gaussian of `sigma` at squared radius `r2`
/// (negative at the centre).
pub fn log_value(sigma: f64, r2: f64) -> f64 {
    let s2 = sigma * sigma;
    let q = r2 / (2.0 * s2);
    (q - 1.0) * (-q).exp() / (PI * s2 * s2)
}

/// A Laplacian of Gaussian sampled on a square window of `window x window`
/// pixels, corrected so that it measures the Laplacian exactly where the
/// image is a quadratic:
///
/// 1. `w(x, y) = LoG(x, y)` at integer offsets `-h..=h` (`h = window / 2`);
/// 2. the mean is subtracted, so a constant image gives 0 (the truncated
///    tails would otherwise leave a bias);
/// 3. the weights are scaled so that `sum w(x, y) x^2 / 2 = 1`, so the
///    response to `x^2 / 2` (Laplacian 1) is 1 (the continuous LoG has this
///    moment; sampling and truncation move it by about 1%).
///
/// The kernel is symmetric, so a linear ramp gives 0 as well; a response is
/// in the image's units per pixel squared. For an image that varies along
/// x only, the response is the profile's second derivative smoothed by a
/// Gaussian of `sigma`: a slope change of `s` at an edge gives a peak of
/// about `s / (sqrt(2 pi) sigma)` on the edge, a step of height `d` two
/// lobes of `d exp(-1/2) / (sqrt(2 pi) sigma^2)` at `sigma` either side.
#[derive(Clone, Debug, PartialEq)]
pub struct LogKernel {
    sigma: f64,
    window: usize,
    weights: Vec<f64>,
}

impl LogKernel {
    /// The kernel of `sigma` on a `window x window` square.
    ///
    /// # Errors
    ///
    /// [`KernelError`] for an even or too small window or a sigma that is
    /// not positive and finite.
    pub fn new(sigma: f64, window: usize) -> Result<Self, KernelError> {
        if window < 3 || window % 2 == 0 {
            return Err(KernelError::Window(window));
        }
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(KernelError::Sigma(sigma));
        }
        let h = (window / 2) as isize;
        let offsets = || (-h..=h).flat_map(|y| (-h..=h).map(move |x| (x as f64, y as f64)));
        let raw: Vec<f64> = offsets()
            .map(|(x, y)| log_value(sigma, x * x + y * y))
            .collect();
        let mean = raw.iter().sum::<f64>() / raw.len() as f64;
        let centred: Vec<f64> = raw.iter().map(|w| w - mean).collect();
        let moment: f64 = centred
            .iter()
            .zip(offsets())
            .map(|(w, (x, _))| w * x * x / 2.0)
            .sum();
        Ok(Self {
            sigma,
            window,
            weights: centred.iter().map(|w| w / moment).collect(),
        })
    }

    /// The classic model's kernel: [`SIGMA`] on [`WINDOW`].
    pub fn classic() -> Self {
        Self::new(SIGMA, WINDOW).expect("the classic parameters are valid")
    }

    /// Sigma in pixels.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The window's side in samples.
    pub fn window(&self) -> usize {
        self.window
    }

    /// Samples either side of the centre: `window / 2`.
    pub fn radius(&self) -> usize {
        self.window / 2
    }

    /// The weight at offset `(dx, dy)` from the centre, each in
    /// `-radius..=radius`.
    ///
    /// # Panics
    ///
    /// If the offset lies outside the window.
    pub fn weight(&self, dx: isize, dy: isize) -> f64 {
        let h = self.radius() as isize;
        assert!(dx.abs() <= h && dy.abs() <= h, "({dx}, {dy}) outside");
        self.weights[((dy + h) * self.window as isize + dx + h) as usize]
    }

    /// All weights, row after row, from offset `(-h, -h)`.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The response at `(x, y)`: `sum w(dx, dy) I(x - dx, y - dy)` with the
    /// image's border repeated outwards.
    pub fn response_at(&self, image: &Image, x: usize, y: usize) -> f64 {
        let h = self.radius() as isize;
        let (w, ht) = (image.width() as isize, image.height() as isize);
        let (x, y) = (x as isize, y as isize);
        let inside = x >= h && y >= h && x + h < w && y + h < ht;
        let mut sum = 0.0;
        let mut k = 0;
        for dy in -h..=h {
            if inside {
                // The kernel is symmetric: w(dx, dy) = w(-dx, -dy), so the
                // sum runs over the window the same way round.
                let row = image.row((y + dy) as usize);
                let span = &row[(x - h) as usize..=(x + h) as usize];
                for v in span {
                    sum += self.weights[k] * v;
                    k += 1;
                }
            } else {
                for dx in -h..=h {
                    sum += self.weights[k] * image.clamped(x + dx, y + dy);
                    k += 1;
                }
            }
        }
        sum
    }

    /// The response at every sample.
    pub fn apply(&self, image: &Image) -> Image {
        Image::from_fn(image.width(), image.height(), |x, y| {
            self.response_at(image, x, y)
        })
    }

    /// The 1D second-derivative kernel of the same sigma and window, for
    /// profiles: `G''(x)` sampled, its mean subtracted and scaled so that
    /// `sum d(x) x^2 / 2 = 1`. On an image that varies along x only, it
    /// gives the same response as the 2D kernel up to the sampling.
    pub fn second_derivative(&self) -> Vec<f64> {
        let h = self.radius() as isize;
        let s2 = self.sigma * self.sigma;
        let raw: Vec<f64> = (-h..=h)
            .map(|x| {
                let x = x as f64;
                (x * x / s2 - 1.0) * (-x * x / (2.0 * s2)).exp()
            })
            .collect();
        let mean = raw.iter().sum::<f64>() / raw.len() as f64;
        let moment: f64 = raw
            .iter()
            .zip(-h..=h)
            .map(|(d, x)| (d - mean) * (x * x) as f64 / 2.0)
            .sum();
        raw.iter().map(|d| (d - mean) / moment).collect()
    }

    /// The peak response to a unit slope change, `1 / (sqrt(2 pi) sigma)`:
    /// a response divided by it is a slope change in the image's units per
    /// pixel.
    pub fn kink_gain(&self) -> f64 {
        1.0 / ((2.0 * PI).sqrt() * self.sigma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(f: impl Fn(f64, f64) -> f64) -> Image {
        Image::from_fn(61, 41, |x, y| f(x as f64 - 30.0, y as f64 - 20.0))
    }

    #[test]
    fn constants_and_ramps_give_zero_and_quadratics_their_laplacian() {
        let k = LogKernel::classic();
        let at = |im: &Image| k.response_at(im, 30, 20);
        assert!(at(&image(|_, _| 200.0)).abs() < 1e-9);
        assert!(at(&image(|x, y| 3.0 * x - 2.0 * y + 7.0)).abs() < 1e-9);
        assert!((at(&image(|x, _| x * x / 2.0)) - 1.0).abs() < 1e-9);
        assert!((at(&image(|_, y| y * y / 2.0)) - 1.0).abs() < 1e-9);
        // Laplacian of 2x^2 - xy + 3y^2 is 4 + 6.
        assert!((at(&image(|x, y| 2.0 * x * x - x * y + 3.0 * y * y)) - 10.0).abs() < 1e-9);
    }

    #[test]
    fn the_weights_are_symmetric_with_a_negative_centre() {
        let k = LogKernel::classic();
        assert_eq!(k.weights().len(), 27 * 27);
        assert!(k.weight(0, 0) < 0.0);
        for (dx, dy) in [(1, 0), (5, 3), (13, 13), (2, 11)] {
            let w = k.weight(dx, dy);
            for (sx, sy) in [(-1, 1), (1, -1), (-1, -1)] {
                assert_eq!(w, k.weight(sx * dx, sy * dy));
            }
            assert_eq!(w, k.weight(dy, dx));
        }
        // The sampled kernel is close to the continuous one: the mean taken
        // off is tiny and the moment near 1.
        let rel = (k.weight(0, 0) - log_value(3.0, 0.0)).abs() / log_value(3.0, 0.0).abs();
        assert!(rel < 0.02, "centre off by {rel}");
    }

    #[test]
    fn a_kink_peaks_on_the_edge_with_the_stated_gain() {
        let k = LogKernel::classic();
        // Slope 0 left of x = 0, slope 2 right of it.
        let im = image(|x, _| 100.0 + 2.0 * x.max(0.0));
        let r: Vec<f64> = (20..41).map(|x| k.response_at(&im, x, 20)).collect();
        let peak = r
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .expect("samples");
        assert_eq!(peak.0, 10, "peak at x = 30");
        let gain = peak.1 / 2.0;
        assert!((gain / k.kink_gain() - 1.0).abs() < 0.02, "gain {gain}");
        // The 1D kernel agrees with the 2D one on a profile.
        let d = k.second_derivative();
        let row = im.row(20);
        let r1: f64 = d.iter().enumerate().map(|(i, w)| w * row[17 + i]).sum();
        assert!(
            (r1 - peak.1).abs() < 1e-3 * peak.1,
            "{r1} against {}",
            peak.1
        );
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert_eq!(LogKernel::new(3.0, 26), Err(KernelError::Window(26)));
        assert_eq!(LogKernel::new(3.0, 1), Err(KernelError::Window(1)));
        assert!(matches!(
            LogKernel::new(0.0, 27),
            Err(KernelError::Sigma(_))
        ));
        assert!(matches!(
            LogKernel::new(f64::NAN, 27),
            Err(KernelError::Sigma(_))
        ));
    }
}
