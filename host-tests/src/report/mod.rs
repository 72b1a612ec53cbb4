//! Run time against error: the records of `cargo run --release -p
//! fixel-host-tests --bin report`, and the files it writes.
//!
//! One [`Record`] is one renderer configuration (fixel with a set of
//! [`Knobs`], or another renderer) drawing one shading method over the
//! report's scene set: its median frame time, the instructions per frame
//! where counted, and its error against the f64 oracle.

use serde::Serialize;

pub mod measure;
pub mod scenes;
pub mod side;
pub mod write;

/// The compile-time choices of one fixel configuration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Knobs {
    /// Subpixel bits `S` of the rasterizer (`Rasterizer<M, S>`).
    pub subpixel_bits: u32,
    /// `"exact"` or `"fast"` interpolation.
    pub interpolation: String,
    /// Newton steps of the reciprocal square root that renormalizes Phong's
    /// interpolated normals (and every other unit vector of the pipeline).
    pub rsqrt_steps: u32,
    /// How `cos^n` is evaluated: `"squaring"`, or `"table-B"` for a table
    /// of `2^B + 1` entries per material with linear interpolation.
    pub pow: String,
    /// Whether Phong triangles the bound shows without a highlight are
    /// shaded with Gouraud.
    pub phong_to_gouraud: bool,
}

/// One configuration drawing one shading method over the scene set.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Record {
    /// `"fixel"`, `"euc"` or `"f32"` (the host tests' straightforward f32
    /// rasterizer).
    pub renderer: String,
    /// fixel's knobs; `None` for the other renderers.
    pub knobs: Option<Knobs>,
    /// Whether this is fixel's default configuration.
    pub default: bool,
    /// `"flat"`, `"gouraud"` or `"phong"`.
    pub method: String,
    /// The scenes drawn, in order.
    pub scenes: Vec<SceneResult>,
    /// Sum over the scenes of the median frame times, in milliseconds.
    pub median_ms: f64,
    /// Sum over the scenes of the instructions per frame, where counted.
    pub instructions: Option<u64>,
    /// Largest color error over the scenes, in 8-bit steps, against the
    /// oracle's unrounded values, at pixels both cover.
    pub max_error: f64,
    /// Mean color error over every compared channel value of the scenes.
    pub mean_error: f64,
    /// Pixels covered by one of the renderer and the oracle but not the
    /// other, summed over the scenes.
    pub coverage_mismatches: u64,
    /// Whether no other record of the same method is at least as fast and
    /// at least as accurate (in `max_error`) and better in one of the two;
    /// set by [`mark_pareto`].
    pub pareto: bool,
}

/// One scene of a [`Record`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneResult {
    /// The scene's name.
    pub scene: String,
    /// Median frame time in milliseconds.
    pub median_ms: f64,
    /// Instructions per frame, where counted.
    pub instructions: Option<u64>,
    /// Largest color error, in 8-bit steps.
    pub max_error: f64,
    /// Mean color error.
    pub mean_error: f64,
    /// Channel values compared.
    pub samples: u64,
    /// Pixels covered by one renderer and not the other.
    pub coverage_mismatches: u64,
    /// Pixels covered more than once by a closed mesh's front faces
    /// (overlaps) or inside its silhouette but not at all (holes), where
    /// measured.
    pub holes_and_overlaps: Option<u64>,
}

impl Record {
    /// The record of `scenes`, summed and maxed; `pareto` false.
    pub fn new(
        renderer: &str,
        knobs: Option<Knobs>,
        default: bool,
        method: &str,
        scenes: Vec<SceneResult>,
    ) -> Self {
        let median_ms = scenes.iter().map(|s| s.median_ms).sum();
        let instructions = scenes.iter().map(|s| s.instructions).sum();
        let max_error = scenes.iter().map(|s| s.max_error).fold(0.0, f64::max);
        let samples: u64 = scenes.iter().map(|s| s.samples).sum();
        let weighted: f64 = scenes.iter().map(|s| s.mean_error * s.samples as f64).sum();
        let mean_error = if samples == 0 {
            0.0
        } else {
            weighted / samples as f64
        };
        let coverage_mismatches = scenes.iter().map(|s| s.coverage_mismatches).sum();
        Self {
            renderer: renderer.into(),
            knobs,
            default,
            method: method.into(),
            scenes,
            median_ms,
            instructions,
            max_error,
            mean_error,
            coverage_mismatches,
            pareto: false,
        }
    }
}

/// Relative time difference below which two records count as equally
/// fast: within one run, configurations that do the same work (4 and 5
/// subpixel bits on these scenes) differ by up to 4% in their interleaved
/// medians on the shared 2-core machine of BENCHMARKS.md.
pub const TIME_TOLERANCE: f64 = 0.05;

/// Max-error difference, in 8-bit steps, below which two records count as
/// equally accurate.
pub const ERROR_TOLERANCE: f64 = 0.005;

/// Marks the Pareto-optimal records of each method: those that no other
/// record of the same method dominates in (median time, max error). A
/// record dominates another when it is as fast and as accurate within the
/// tolerances ([`TIME_TOLERANCE`], [`ERROR_TOLERANCE`]) and better than
/// them in one of the two: a difference within the measurement noise
/// decides nothing.
pub fn mark_pareto(records: &mut [Record]) {
    let points: Vec<(String, f64, f64)> = records
        .iter()
        .map(|r| (r.method.clone(), r.median_ms, r.max_error))
        .collect();
    for (i, r) in records.iter_mut().enumerate() {
        let (m, t, e) = &points[i];
        r.pareto = !points.iter().enumerate().any(|(j, (m2, t2, e2))| {
            let as_fast = *t2 <= t * (1.0 + TIME_TOLERANCE);
            let as_good = *e2 <= e + ERROR_TOLERANCE;
            let faster = *t2 < t * (1.0 - TIME_TOLERANCE);
            let better = *e2 < e - ERROR_TOLERANCE;
            j != i && m2 == m && as_fast && as_good && (faster || better)
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(method: &str, ms: f64, err: f64) -> Record {
        let s = SceneResult {
            scene: "s".into(),
            median_ms: ms,
            instructions: None,
            max_error: err,
            mean_error: err / 2.0,
            samples: 10,
            coverage_mismatches: 0,
            holes_and_overlaps: None,
        };
        Record::new("fixel", None, false, method, vec![s])
    }

    #[test]
    fn pareto_front_per_method() {
        let mut r = vec![
            rec("gouraud", 1.0, 0.5),
            rec("gouraud", 2.0, 0.4),
            rec("gouraud", 2.0, 0.6),  // dominated by the first
            rec("gouraud", 1.0, 0.5),  // ties the first: neither dominates
            rec("phong", 5.0, 0.6),    // alone in its method
            rec("gouraud", 1.02, 0.5), // within the time tolerance: kept
            rec("gouraud", 1.1, 0.5),  // 10% slower than the first
        ];
        mark_pareto(&mut r);
        let front: Vec<bool> = r.iter().map(|r| r.pareto).collect();
        assert_eq!(front, [true, true, false, true, true, true, false]);
    }

    #[test]
    fn records_sum_times_and_weight_means() {
        let a = SceneResult {
            scene: "a".into(),
            median_ms: 1.5,
            instructions: Some(100),
            max_error: 0.25,
            mean_error: 0.1,
            samples: 30,
            coverage_mismatches: 2,
            holes_and_overlaps: None,
        };
        let b = SceneResult {
            scene: "b".into(),
            median_ms: 2.5,
            instructions: None,
            max_error: 0.5,
            mean_error: 0.2,
            samples: 10,
            coverage_mismatches: 1,
            holes_and_overlaps: Some(0),
        };
        let r = Record::new("fixel", None, true, "flat", vec![a, b]);
        assert_eq!(r.median_ms, 4.0);
        assert_eq!(r.instructions, None);
        assert_eq!(r.max_error, 0.5);
        assert!((r.mean_error - 0.125).abs() < 1e-12);
        assert_eq!(r.coverage_mismatches, 3);
    }
}
