//! Comparing what the core drew with what the oracle says it must draw.

use core::fmt;

use fixel::{RgbaZ, Target, Z_FAR};

use crate::oracle::{Fragment, OracleFrame, OraclePixel, Sample, Shading};

/// How many mismatching samples a report lists (all are counted).
pub const LISTED: usize = 32;

/// Error statistics of one attribute over the samples both cover.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ErrorStats {
    /// Samples compared.
    pub count: u64,
    /// Largest `|core - v|`, `v` the oracle's unrounded value.
    pub max: f64,
    /// Sum of `|core - v|`, for the mean.
    pub sum: f64,
    /// Largest `|core - round(v)|`, the oracle's value rounded half up.
    pub max_vs_rounded: u32,
    /// Samples where the core differs from `round(v)`.
    pub differ_from_rounded: u64,
    /// Of those, the ones where `v` is within [`crate::oracle::NEAR_TIE`] of a tie.
    pub differ_at_near_tie: u64,
}

impl ErrorStats {
    /// Records one sample: the core's `got` against the oracle's `v`.
    pub fn add(&mut self, got: u32, v: f64) {
        let rounded = crate::oracle::round_half_up(v);
        let err = (f64::from(got) - v).abs();
        self.count += 1;
        self.max = self.max.max(err);
        self.sum += err;
        let off = (f64::from(got) - rounded).abs() as u32;
        self.max_vs_rounded = self.max_vs_rounded.max(off);
        if off != 0 {
            self.differ_from_rounded += 1;
            if crate::oracle::is_near_tie(v) {
                self.differ_at_near_tie += 1;
            }
        }
    }

    /// The mean of `|core - v|`, 0 without samples.
    pub fn mean(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.sum / self.count as f64
        }
    }

    /// Adds `other`'s samples to these.
    pub fn merge(&mut self, other: &Self) {
        self.count += other.count;
        self.max = self.max.max(other.max);
        self.sum += other.sum;
        self.max_vs_rounded = self.max_vs_rounded.max(other.max_vs_rounded);
        self.differ_from_rounded += other.differ_from_rounded;
        self.differ_at_near_tie += other.differ_at_near_tie;
    }
}

/// A sample covered by one of core and oracle only.
pub type Position = (u16, u16);

/// The comparison of triangles drawn in isolation: coverage and attribute errors.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    /// Triangles compared.
    pub triangles: u64,
    /// Samples covered by both.
    pub samples: u64,
    /// Samples covered by the oracle at which some attribute is near a tie.
    pub near_ties: u64,
    /// Samples the core wrote and the oracle does not cover (first [`LISTED`]).
    pub only_core: Vec<Position>,
    /// How many there are.
    pub only_core_count: u64,
    /// Samples the oracle covers and the core did not write (first [`LISTED`]).
    pub only_oracle: Vec<Position>,
    /// How many there are.
    pub only_oracle_count: u64,
    /// Depth errors.
    pub z: ErrorStats,
    /// R, G, B, A errors.
    pub channels: [ErrorStats; 4],
}

impl Report {
    /// Whether coverage matched sample for sample.
    pub fn coverage_matches(&self) -> bool {
        self.only_core_count == 0 && self.only_oracle_count == 0
    }

    /// The worst of Z's and the channels' `max`.
    pub fn max_error(&self) -> f64 {
        self.channels.iter().fold(self.z.max, |m, c| m.max(c.max))
    }

    /// The worst `|core - round(v)|` over Z and the channels.
    pub fn max_vs_rounded(&self) -> u32 {
        self.channels
            .iter()
            .fold(self.z.max_vs_rounded, |m, c| m.max(c.max_vs_rounded))
    }

    /// Adds `other`'s triangles to this report.
    pub fn merge(&mut self, other: &Self) {
        self.triangles += other.triangles;
        self.samples += other.samples;
        self.near_ties += other.near_ties;
        let room = LISTED.saturating_sub(self.only_core.len());
        self.only_core.extend(other.only_core.iter().take(room));
        let room = LISTED.saturating_sub(self.only_oracle.len());
        self.only_oracle.extend(other.only_oracle.iter().take(room));
        self.only_core_count += other.only_core_count;
        self.only_oracle_count += other.only_oracle_count;
        self.z.merge(&other.z);
        for (c, o) in self.channels.iter_mut().zip(&other.channels) {
            c.merge(o);
        }
    }

    fn add_only_core(&mut self, p: Position) {
        if self.only_core.len() < LISTED {
            self.only_core.push(p);
        }
        self.only_core_count += 1;
    }

    fn add_only_oracle(&mut self, p: Position) {
        if self.only_oracle.len() < LISTED {
            self.only_oracle.push(p);
        }
        self.only_oracle_count += 1;
    }
}

/// Compares `core`, a cleared target into which one triangle was drawn,
/// with the oracle's `fragments` of that triangle (row-major, as
/// [`crate::oracle::rasterize`] returns them): coverage and the error of
/// every attribute.
///
/// A sample counts as written by the core when its Z is no longer 65535,
/// which holds for every covered sample when all vertex depths are below
/// 65535. Every pixel of the target is examined, so a stray write anywhere
/// shows up in [`Report::only_core`].
pub fn compare_isolated<T: Target + ?Sized>(
    core: &T,
    fragments: &[Fragment],
    shading: Shading,
) -> Report {
    let at = |f: &Fragment| (f.x, f.y);
    walk(core, fragments, at, |report, written, f| {
        report.near_ties += u64::from(f.near_tie(shading));
        let Some(px) = written else { return };
        report.z.add(u32::from(px.z), f.z);
        let got = px.color.to_array();
        for ((stats, &g), &v) in report.channels.iter_mut().zip(&got).zip(&f.color) {
            stats.add(u32::from(g), v);
        }
    })
}

/// [`compare_isolated`] for coverage alone, against the oracle's covered
/// `samples` (as [`crate::oracle::coverage`] returns them): the attribute
/// statistics and the near-tie count stay empty.
pub fn compare_coverage<T: Target + ?Sized>(core: &T, samples: &[Sample]) -> Report {
    walk(core, samples, |s| (s.x, s.y), |_, _, _| {})
}

/// Walks every pixel of `core` alongside the row-major `expected` samples,
/// tallying coverage; calls `each` on every expected sample with the core's
/// pixel if the core wrote it.
fn walk<T: Target + ?Sized, P>(
    core: &T,
    expected: &[P],
    at: impl Fn(&P) -> Position,
    mut each: impl FnMut(&mut Report, Option<&RgbaZ>, &P),
) -> Report {
    let mut report = Report {
        triangles: 1,
        ..Report::default()
    };
    // Expected samples are row-major, so one index walks them alongside the
    // pixels.
    let mut next = 0;
    for y in 0..core.height() {
        let row = core.row(y);
        // The column of the next expected sample if it lies in this row.
        let col_of = |next: usize| {
            expected
                .get(next)
                .map(&at)
                .filter(|p| p.1 == y)
                .map_or(usize::MAX, |p| usize::from(p.0))
        };
        let mut col = col_of(next);
        for (x, px) in row.iter().enumerate() {
            let written = px.z != Z_FAR;
            if !written && x != col {
                continue;
            }
            // Row widths are at most 65535.
            let pos = (x as u16, y);
            if x != col {
                report.add_only_core(pos);
                continue;
            }
            if written {
                report.samples += 1;
            } else {
                report.add_only_oracle(pos);
            }
            each(&mut report, written.then_some(px), &expected[next]);
            next += 1;
            col = col_of(next);
        }
    }
    // Samples outside the target would be an oracle bug: it clips.
    assert_eq!(
        next,
        expected.len(),
        "oracle samples not row-major inside the target"
    );
    report
}

impl fmt::Display for ErrorStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "max {:.6} mean {:.6} | vs rounded: max {} differing {} (at near-ties {})",
            self.max,
            self.mean(),
            self.max_vs_rounded,
            self.differ_from_rounded,
            self.differ_at_near_tie
        )
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} triangles, {} samples covered by both, {} at near-ties",
            self.triangles, self.samples, self.near_ties
        )?;
        writeln!(
            f,
            "coverage: {} only in core {:?}, {} only in oracle {:?}",
            self.only_core_count, self.only_core, self.only_oracle_count, self.only_oracle
        )?;
        writeln!(f, "  Z: {}", self.z)?;
        for (name, c) in ["R", "G", "B", "A"].iter().zip(&self.channels) {
            writeln!(f, "  {name}: {c}")?;
        }
        Ok(())
    }
}

/// One pixel where a core frame and an oracle frame differ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelDiff {
    /// Column and row.
    pub at: Position,
    /// What the core stored.
    pub core: RgbaZ,
    /// What the oracle stored.
    pub oracle: OraclePixel,
}

/// The comparison of two whole frames, R, G, B, A and Z.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameReport {
    /// Pixels compared.
    pub pixels: u64,
    /// Pixels that differ.
    pub differing: u64,
    /// Of those, the ones the oracle flags as reached by a near-tie fragment.
    pub differing_at_near_tie: u64,
    /// Pixels the oracle flags as near-tie.
    pub near_tie_pixels: u64,
    /// The first [`LISTED`] differing pixels.
    pub diffs: Vec<PixelDiff>,
}

/// Compares every pixel of `core` with `oracle`.
///
/// # Panics
///
/// If the two differ in size.
pub fn compare_frames<T: Target + ?Sized>(core: &T, oracle: &OracleFrame) -> FrameReport {
    assert_eq!(
        (core.width(), core.height()),
        (oracle.width(), oracle.height())
    );
    let mut report = FrameReport::default();
    for y in 0..core.height() {
        for (x, px) in core.row(y).iter().enumerate() {
            let at = (x as u16, y);
            let o = oracle.pixel(at.0, at.1);
            report.pixels += 1;
            report.near_tie_pixels += u64::from(o.near_tie);
            if px.color.to_array() != o.color || px.z != o.z {
                report.differing += 1;
                report.differing_at_near_tie += u64::from(o.near_tie);
                if report.diffs.len() < LISTED {
                    report.diffs.push(PixelDiff {
                        at,
                        core: *px,
                        oracle: o,
                    });
                }
            }
        }
    }
    report
}

impl FrameReport {
    /// Adds `other`'s pixels to this report.
    pub fn merge(&mut self, other: &Self) {
        self.pixels += other.pixels;
        self.differing += other.differing;
        self.differing_at_near_tie += other.differing_at_near_tie;
        self.near_tie_pixels += other.near_tie_pixels;
        let room = LISTED.saturating_sub(self.diffs.len());
        self.diffs.extend(other.diffs.iter().take(room));
    }
}

impl fmt::Display for FrameReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} pixels, {} differing ({} at near-ties), {} near-tie pixels",
            self.pixels, self.differing, self.differing_at_near_tie, self.near_tie_pixels
        )?;
        for d in &self.diffs {
            writeln!(f, "  {:?}: core {:?} oracle {:?}", d.at, d.core, d.oracle)?;
        }
        Ok(())
    }
}
