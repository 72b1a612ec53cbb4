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
    /// within `sigma` of the extremum, then a 4096th around the best. The
    /// fit's window reaches `2 sigma` either side (at least 3 samples, at
    /// most halfway to the next slope change found), so that a neighbour
    /// beyond it does not bend the fit; it is centred on the extremum, then
    /// twice more on the fitted place. The fit's slope change is the
    /// reported one.
    ///
    /// The smoothed second derivative finds a slope change but, on 8-bit
    /// samples, places it only to within about half a pixel (its peak is
    /// broad, the rounding tilts it); the hinge uses every sample of the
    /// window and places it to within about `1 / |change|` pixels (the
    /// shift over which a hinge of that slope change moves a sample by the
    /// half step that rounding may, either way), exactly on unrounded
    /// samples.
    ///
    /// Samples within the kernel's radius of the profile's ends are not
    /// examined (their window leaves the profile), and none is reported
    /// within `2 sigma` of the examined range's ends (there the response
    /// may be the tail of a slope change outside it). Two slope changes
    /// closer than about `2 sigma` merge into one.
    pub fn slope_changes(&self, kernel: &LogKernel, min_change: f64) -> Vec<SlopeChange> {
        let r = self.second_derivative(kernel);
        let threshold = min_change * kernel.kink_gain();
        // An extremum within `2 sigma` of the examined range's ends may be
        // the tail of a slope change outside it.
        let margin = (2.0 * kernel.sigma()).ceil() as usize;
        let found: Vec<usize> = (margin.max(1)..r.len().saturating_sub(margin.max(1)))
            .filter(|&k| {
                let (prev, here, next) = (r[k - 1].1, r[k].1, r[k + 1].1);
                let extremum = (here > prev && here >= next) || (here < prev && here <= next);
                extremum && here.abs() >= threshold
            })
            .map(|k| r[k].0 - self.x0)
            .collect();
        // The hinge is fitted over `2 sigma` either side (less where the
        // next slope change found is nearer than twice that), then
        // centred again on the fitted place, twice.
        let fit = (2.0 * kernel.sigma()).ceil() as usize;
        let search = kernel.sigma().ceil() as i32 * 64;
        let last = self.values.len() - 1;
        found
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let left = if k == 0 { fit } else { (i - found[k - 1]) / 2 };
                let right = found.get(k + 1).map_or(fit, |&j| (j - i) / 2);
                let (left, right) = (left.clamp(3, fit), right.clamp(3, fit));
                let mut centre = (self.x0 + i) as f64 + 0.5;
                let mut best = (f64::INFINITY, centre, 0.0);
                for _ in 0..3 {
                    let c = (centre - 0.5).round() as usize - self.x0;
                    let (lo, hi) = (c.saturating_sub(left), (c + right).min(last));
                    let samples: Vec<(f64, f64)> = (lo..=hi)
                        .map(|j| ((self.x0 + j) as f64 + 0.5, self.values[j]))
                        .collect();
                    let scan = |from: f64, step: f64, n: i32| {
                        (-n..=n)
                            .map(|q| {
                                let x = from + f64::from(q) * step;
                                let (sse, change) = hinge_fit(&samples, x);
                                (sse, x, change)
                            })
                            .min_by(|a, b| a.0.total_cmp(&b.0))
                            .expect("breakpoints")
                    };
                    let coarse = scan(centre, 1.0 / 64.0, search);
                    best = scan(coarse.1, 1.0 / 4096.0, 64);
                    centre = best.1;
                }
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
                    let (dx, dc) = ((f.x - x).abs(), (f.change - ds).abs());
                    if round {
                        // Rounding moves a sample by up to half a step
                        // either way: a hinge of slope change `ds` moved
                        // by up to 1 / |ds| pixels stays within that.
                        worst_place = worst_place.max(dx * ds.abs());
                        worst_change = worst_change.max((f.change - ds).abs());
                    } else {
                        assert!(dx < 1e-3 && dc < 1e-3, "{f:?} for {x}, {ds}");
                    }
                }
            }
        }
        assert!(worst_place <= 1.0, "placed {worst_place} / |ds| off");
        // The fitted slope change is linear in the samples, `sum c_j v_j`
        // for a given breakpoint: half a step of rounding on each moves it
        // by at most `0.5 sum |c_j|` (for the window of 2 sigma either
        // side, breakpoints anywhere within its central pixel).
        let worst_case = (0..8)
            .map(|q| {
                let x0 = f64::from(q) / 8.0;
                let weight = |j: i32| {
                    let unit: Vec<(f64, f64)> = (-6..=6)
                        .map(|i| (f64::from(i) + 0.5, f64::from(u8::from(i == j))))
                        .collect();
                    hinge_fit(&unit, x0).1.abs()
                };
                0.5 * (-6..=6).map(weight).sum::<f64>()
            })
            .fold(0.0, f64::max);
        assert!(
            worst_change <= worst_case,
            "slope change off by {worst_change}, worst case {worst_case}"
        );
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
