//! Intensity profiles along a scanline, and where their slope changes.

use super::image::{Image, Mask};
use super::kernel::LogKernel;

/// The samples of one row of an image between two columns.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// The row.
    pub y: usize,
    /// The first column.
    pub x0: usize,
    /// The samples of columns `x0, x0 + 1, ...`.
    pub values: Vec<f64>,
}

/// One located change of slope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlopeChange {
    /// Where, in pixels from the left edge of the frame (pixel `i`'s centre
    /// is `i + 0.5`, as on the screen).
    pub x: f64,
    /// The change of slope, right minus left, in the profile's units per
    /// pixel: positive where the profile bends upwards (a dark band's
    /// side), negative where it bends down.
    pub change: f64,
}

impl Profile {
    /// Row `y` of `image` from column `x0` to `x1` (exclusive).
    ///
    /// # Panics
    ///
    /// If the row or the columns lie outside the image or `x0 > x1`.
    pub fn row(image: &Image, y: usize, x0: usize, x1: usize) -> Self {
        Self {
            y,
            x0,
            values: image.row(y)[x0..x1].to_vec(),
        }
    }

    /// The longest run of row `y` that `mask` covers, or `None` when the
    /// row is empty.
    pub fn covered_row(image: &Image, mask: &Mask, y: usize) -> Option<Self> {
        let mut best: Option<(usize, usize)> = None;
        let mut start = None;
        for x in 0..=mask.width() {
            match (mask.get(x, y), start) {
                (true, None) => start = Some(x),
                (false, Some(s)) => {
                    if best.is_none_or(|(a, b)| x - s > b - a) {
                        best = Some((s, x));
                    }
                    start = None;
                }
                _ => {}
            }
        }
        best.map(|(a, b)| Self::row(image, y, a, b))
    }

    /// The profile smoothed and differentiated twice:
    /// [`LogKernel::second_derivative`] at each sample whose window lies
    /// inside the profile, paired with the sample's column.
    pub fn second_derivative(&self, kernel: &LogKernel) -> Vec<(usize, f64)> {
        let d = kernel.second_derivative();
        let h = kernel.radius();
        if self.values.len() < d.len() {
            return Vec::new();
        }
        (h..self.values.len() - h)
            .map(|i| {
                let window = &self.values[i - h..=i + h];
                let r = d.iter().zip(window).map(|(w, v)| w * v).sum();
                (self.x0 + i, r)
            })
            .collect()
    }

    /// The changes of slope: found at the local extrema of the
    /// [`second_derivative`](Self::second_derivative) whose size is at
    /// least `min_change * kernel.kink_gain()`, then located by fitting a
    /// hinge (two lines meeting at the slope change) to the samples around
    /// each, by least squares over breakpoints a 64th of a pixel apart
    /// within 1.5 pixels of the extremum, then a 4096th
    /// around the best. The fit's window reaches the
    /// kernel's radius either side, or halfway to the next slope change
    /// found; its slope change is the reported one.
    ///
    /// The smoothed second derivative finds a slope change but, on 8-bit
    /// samples, places it only to within about half a pixel (its peak is
    /// broad, the rounding tilts it); the hinge uses every sample of the
    /// window and places it to within about `0.5 / |change|` pixels (the
    /// shift over which a hinge of that slope change moves a sample by the
    /// half step that rounding may), exactly on unrounded samples.
    ///
    /// Samples within the kernel's radius of the profile's ends are not
    /// examined (their window leaves the profile). Two slope changes closer
    /// than about `2 sigma` merge into one.
    pub fn slope_changes(&self, kernel: &LogKernel, min_change: f64) -> Vec<SlopeChange> {
        let r = self.second_derivative(kernel);
        let threshold = min_change * kernel.kink_gain();
        let found: Vec<usize> = (1..r.len().saturating_sub(1))
            .filter(|&k| {
                let (prev, here, next) = (r[k - 1].1, r[k].1, r[k + 1].1);
                let extremum = (here > prev && here >= next) || (here < prev && here <= next);
                extremum && here.abs() >= threshold
            })
            .map(|k| r[k].0 - self.x0)
            .collect();
        let h = kernel.radius();
        found
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let left = if k == 0 { h } else { (i - found[k - 1]) / 2 };
                let right = found.get(k + 1).map_or(h, |&j| (j - i) / 2);
                let (lo, hi) = (
                    i - left.min(h).max(3),
                    (i + right.min(h).max(3)).min(self.values.len() - 1),
                );
                let samples: Vec<(f64, f64)> = (lo..=hi)
                    .map(|j| ((self.x0 + j) as f64 + 0.5, self.values[j]))
                    .collect();
                let search = |centre: f64, step: f64, n: i32| {
                    (-n..=n)
                        .map(|q| {
                            let x = centre + f64::from(q) * step;
                            let (sse, change) = hinge_fit(&samples, x);
                            (sse, x, change)
                        })
                        .min_by(|a, b| a.0.total_cmp(&b.0))
                        .expect("breakpoints")
                };
                let coarse = search((self.x0 + i) as f64 + 0.5, 1.0 / 64.0, 96);
                let best = search(coarse.1, 1.0 / 4096.0, 64);
                SlopeChange {
                    x: best.1,
                    change: best.2,
                }
            })
            .collect()
    }
}

/// The least-squares fit of `v = a + b (x - x0) + c max(0, x - x0)` to
/// `samples`: its sum of squared residuals and `c`, the change of slope
/// at `x0`.
fn hinge_fit(samples: &[(f64, f64)], x0: f64) -> (f64, f64) {
    // The normal equations of the three basis functions 1, t, max(0, t).
    let mut m = [[0.0f64; 3]; 3];
    let mut rhs = [0.0f64; 3];
    for &(x, v) in samples {
        let t = x - x0;
        let basis = [1.0, t, t.max(0.0)];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += basis[i] * basis[j];
            }
            rhs[i] += basis[i] * v;
        }
    }
    let Some(coef) = solve3(m, rhs) else {
        return (f64::INFINITY, 0.0);
    };
    let sse = samples
        .iter()
        .map(|&(x, v)| {
            let t = x - x0;
            let fit = coef[0] + coef[1] * t + coef[2] * t.max(0.0);
            (v - fit) * (v - fit)
        })
        .sum();
    (sse, coef[2])
}

/// `m x = rhs` by Cramer's rule, or `None` when `m` is singular.
fn solve3(m: [[f64; 3]; 3], rhs: [f64; 3]) -> Option<[f64; 3]> {
    let det = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(m);
    if d.abs() < 1e-12 {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut a = m;
        for (row, r) in a.iter_mut().zip(rhs) {
            row[k] = r;
        }
        *xk = det(a) / d;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A piecewise-linear profile with kinks at `kinks` (pixel
    /// coordinates), slopes `slopes` between them, sampled at pixel centres
    /// and rounded to whole steps like an 8-bit frame.
    fn piecewise(width: usize, kinks: &[f64], slopes: &[f64], round: bool) -> Image {
        Image::from_fn(width, 1, |x, _| {
            let t = x as f64 + 0.5;
            let mut v = 40.0;
            let mut at = 0.0;
            for (i, s) in slopes.iter().enumerate() {
                let end = kinks.get(i).copied().unwrap_or(f64::INFINITY).min(t);
                if end > at {
                    v += s * (end - at);
                    at = end;
                }
            }
            if round {
                v.round()
            } else {
                v
            }
        })
    }

    #[test]
    fn kinks_are_found_where_they_are_with_their_slope_change() {
        let k = LogKernel::classic();
        let slopes = [0.5, 2.0, 1.2, -0.6];
        let (mut worst_place, mut worst_change) = (0.0f64, 0.0f64);
        // The kinks at every eighth of a pixel.
        for shift in 0..8 {
            let kinks = [40.3, 71.8, 110.5].map(|x| x + f64::from(shift) / 8.0);
            for round in [false, true] {
                let im = piecewise(160, &kinks, &slopes, round);
                let p = Profile::row(&im, 0, 0, 160);
                let found = p.slope_changes(&k, 0.3);
                assert_eq!(found.len(), 3, "rounded {round}: {found:?}");
                for ((f, x), ds) in found.iter().zip(kinks).zip([1.5, -0.8, -1.8]) {
                    let (dx, dc) = ((f.x - x).abs(), (f.change / ds - 1.0).abs());
                    if round {
                        // Rounding moves a sample by up to half a step,
                        // which a hinge of slope change `ds` matches by
                        // moving 0.5 / |ds| pixels.
                        worst_place = worst_place.max(dx * ds.abs() / 0.5);
                        worst_change = worst_change.max(dc);
                    } else {
                        assert!(dx < 1e-3 && dc < 1e-3, "{f:?} for {x}, {ds}");
                    }
                }
            }
        }
        assert!(worst_place <= 1.0, "placed {worst_place} x 0.5 / |ds| off");
        assert!(worst_change < 0.05, "slope change off by {worst_change}");
    }

    #[test]
    fn a_straight_profile_has_no_slope_change() {
        let im = piecewise(120, &[], &[1.7], true);
        let p = Profile::row(&im, 0, 0, 120);
        assert_eq!(p.slope_changes(&LogKernel::classic(), 0.3), Vec::new());
    }

    #[test]
    fn the_covered_run_is_the_longest() {
        let im = Image::from_fn(30, 2, |x, _| x as f64);
        let m = Mask::from_fn(30, 2, |x, y| {
            y == 1 && (2..6).contains(&x) || (9..20).contains(&x)
        });
        let p = Profile::covered_row(&im, &m, 1).expect("a run");
        assert_eq!((p.x0, p.values.len()), (9, 11));
        assert_eq!(p.values[0], 9.0);
        assert!(Profile::covered_row(&im, &Mask::from_fn(30, 2, |_, _| false), 0).is_none());
    }
}
