//! Vertex positions for each [`Case`], as I16F16 bits (units of `2^-16` pixel).

use rand::Rng;

use super::Case;

/// One pixel in I16F16 bits.
const PX: i32 = 1 << 16;

/// How far outside the target "near" positions reach, in pixels.
const MARGIN: i32 = 8;

/// The target and precision positions are made for.
pub(super) struct Positions {
    pub width: u16,
    pub height: u16,
    pub s: u32,
}

/// One axis of the target: the raw I16F16 values whose snapped value lies in
/// the guard band, and the size of the target along it.
#[derive(Clone, Copy)]
struct Axis {
    size: i32,
    /// One subpixel, `2^-S` pixel, in bits.
    unit: i32,
    /// The guard band's extremes on the grid: `c - G` and `c + G - 2^-S`.
    lo_grid: i32,
    hi_grid: i32,
    /// The raw extremes: the smallest and largest I16F16 values that snap
    /// into the band (`lo_grid - unit/2`, a tie that rounds up into it, and
    /// `hi_grid + unit/2 - 1`, just below the tie that rounds out of it).
    lo_in: i32,
    hi_in: i32,
}

impl Axis {
    fn new(size: u16, s: u32) -> Self {
        let unit = 1 << (16 - s);
        let center = i32::from(size / 2) * PX;
        let g = (1 << (14 - s)) * PX;
        let (lo_grid, hi_grid) = (center - g, center + g - unit);
        Self {
            size: i32::from(size),
            unit,
            lo_grid,
            hi_grid,
            lo_in: lo_grid - unit / 2,
            hi_in: hi_grid + unit / 2 - 1,
        }
    }

    fn clamp(&self, v: i32) -> i32 {
        v.clamp(self.lo_in, self.hi_in)
    }

    /// Anywhere within the target widened by [`MARGIN`], arbitrary bits.
    fn near(&self, rng: &mut impl Rng) -> i32 {
        self.clamp(rng.random_range(-MARGIN * PX..(self.size + MARGIN) * PX))
    }

    /// A subpixel grid point near the target.
    fn grid(&self, rng: &mut impl Rng) -> i32 {
        let v = self.near(rng);
        self.clamp(v - v.rem_euclid(self.unit))
    }

    /// A pixel center near the target.
    fn center(&self, rng: &mut impl Rng) -> i32 {
        let v = self.near(rng);
        self.clamp(v - v.rem_euclid(PX) + PX / 2)
    }

    /// Exactly between two grid points (snaps up), or a grid point.
    fn tie(&self, rng: &mut impl Rng) -> i32 {
        let v = self.grid(rng);
        if rng.random_bool(0.7) {
            self.clamp(v + self.unit / 2)
        } else {
            v
        }
    }

    /// Anywhere in the guard band, arbitrary bits.
    fn band(&self, rng: &mut impl Rng) -> i32 {
        rng.random_range(self.lo_in..=self.hi_in)
    }

    /// One of the band's extremes, or a point near the target.
    fn extreme(&self, rng: &mut impl Rng) -> i32 {
        match rng.random_range(0..5) {
            0 => self.lo_grid,
            1 => self.hi_grid,
            2 => self.lo_in,
            3 => self.hi_in,
            _ => self.near(rng),
        }
    }

    /// A value that snaps outside the band: just beyond either extreme, on
    /// or off the grid, or far away.
    fn outside(&self, rng: &mut impl Rng) -> i32 {
        match rng.random_range(0..8) {
            0 => self.lo_in - 1,
            1 => self.hi_in + 1,
            2 => self.lo_grid - self.unit,
            3 => self.hi_grid + self.unit,
            4 => i32::MIN,
            5 => i32::MAX,
            6 => rng.random_range(i32::MIN..self.lo_in),
            _ => rng.random_range(self.hi_in + 1..=i32::MAX),
        }
    }
}

type Point = (i32, i32);

impl Positions {
    /// Three positions for `case`; every case but
    /// [`Case::OutsideGuardBand`] stays inside the guard band.
    pub fn triangle(&self, rng: &mut impl Rng, case: Case) -> [Point; 3] {
        let ax = Axis::new(self.width, self.s);
        let ay = Axis::new(self.height, self.s);
        let each = |rng: &mut dyn FnMut() -> Point| [rng(), rng(), rng()];
        match case {
            Case::Arbitrary => each(&mut || (ax.near(rng), ay.near(rng))),
            Case::PixelCenters => each(&mut || (ax.center(rng), ay.center(rng))),
            Case::Grid => each(&mut || (ax.grid(rng), ay.grid(rng))),
            Case::SnapTies => each(&mut || (ax.tie(rng), ay.tie(rng))),
            Case::GuardBandExtremes => each(&mut || (ax.extreme(rng), ay.extreme(rng))),
            Case::LargerThanScreen => each(&mut || (ax.band(rng), ay.band(rng))),
            Case::OutsideGuardBand => {
                let mut t = if rng.random_bool(0.5) {
                    each(&mut || (ax.near(rng), ay.near(rng)))
                } else {
                    each(&mut || (ax.extreme(rng), ay.extreme(rng)))
                };
                let k = rng.random_range(0..3);
                match rng.random_range(0..3) {
                    0 => t[k].0 = ax.outside(rng),
                    1 => t[k].1 = ay.outside(rng),
                    _ => t[k] = (ax.outside(rng), ay.outside(rng)),
                }
                t
            }
            Case::HorizontalEdge | Case::VerticalEdge => {
                let mut t = self.mixed(rng, ax, ay);
                if case == Case::HorizontalEdge {
                    t[1].1 = t[0].1;
                } else {
                    t[1].0 = t[0].0;
                }
                t
            }
            Case::Sliver => self.sliver(rng, ax, ay),
            Case::OnePixel => self.small(rng, ax, ay, PX),
            Case::SubPixel => self.small(rng, ax, ay, PX / 2),
        }
    }

    /// Each vertex on a center, on the grid or arbitrary.
    fn mixed(&self, rng: &mut impl Rng, ax: Axis, ay: Axis) -> [Point; 3] {
        let mut one = || match rng.random_range(0..3) {
            0 => (ax.center(rng), ay.center(rng)),
            1 => (ax.grid(rng), ay.grid(rng)),
            _ => (ax.near(rng), ay.near(rng)),
        };
        [one(), one(), one()]
    }

    /// Two far-apart ends and a third vertex a few subpixels off the line
    /// between them.
    fn sliver(&self, rng: &mut impl Rng, ax: Axis, ay: Axis) -> [Point; 3] {
        let (a, b) = if rng.random_bool(0.3) {
            ((ax.band(rng), ay.band(rng)), (ax.band(rng), ay.band(rng)))
        } else {
            ((ax.near(rng), ay.near(rng)), (ax.near(rng), ay.near(rng)))
        };
        let t = rng.random_range(0..=1024i64);
        let along = |p: i32, q: i32| p + ((i64::from(q) - i64::from(p)) * t / 1024) as i32;
        // A few subpixels off the line, or up to a pixel.
        let off = if rng.random_bool(0.5) {
            2 * ax.unit
        } else {
            PX
        };
        let c = (
            ax.clamp(along(a.0, b.0) + rng.random_range(-off..=off)),
            ay.clamp(along(a.1, b.1) + rng.random_range(-off..=off)),
        );
        [a, b, c]
    }

    /// All three vertices within `reach` bits of a point near the target.
    fn small(&self, rng: &mut impl Rng, ax: Axis, ay: Axis, reach: i32) -> [Point; 3] {
        let base = if rng.random_bool(0.5) {
            (ax.center(rng), ay.center(rng))
        } else {
            (ax.near(rng), ay.near(rng))
        };
        let grid = rng.random_bool(0.5);
        let mut one = || {
            let mut d = (
                rng.random_range(-reach..=reach),
                rng.random_range(-reach..=reach),
            );
            if grid {
                d = (d.0 - d.0.rem_euclid(ax.unit), d.1 - d.1.rem_euclid(ay.unit));
            }
            (ax.clamp(base.0 + d.0), ay.clamp(base.1 + d.1))
        };
        [one(), one(), one()]
    }
}
