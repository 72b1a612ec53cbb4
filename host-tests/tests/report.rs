//! The report's measurements judge what they claim: the default
//! configuration within the pipeline's bounds on every scene of the set,
//! and each accuracy knob moving the error the way its bound says.

use fixel_host_tests::oracle3d::Shading;
use fixel_host_tests::report::measure::{full_configs, quick_configs, scene_result, Config};
use fixel_host_tests::report::scenes::scene_set;

/// The configuration lighting Phong at every pixel, which isolates the
/// lighting knobs.
fn config(interpolation: &str, s: u32, steps: u32, table: usize) -> Config {
    find(interpolation, s, steps, table, false)
}

fn find(interpolation: &str, s: u32, steps: u32, table: usize, swap: bool) -> Config {
    *full_configs()
        .iter()
        .find(|c| {
            (
                c.interpolation,
                c.subpixel_bits,
                c.rsqrt_steps,
                c.table,
                c.phong_to_gouraud,
            ) == (interpolation, s, steps, table, swap)
        })
        .expect("a configuration of the full run")
}

/// README.md, BENCHMARKS.md and ARCHITECTURE.md say the full run measures
/// 34 configurations and `--quick` 5; so must the code.
#[test]
fn the_runs_measure_the_configurations_the_docs_count() {
    assert_eq!(full_configs().len(), 34);
    assert_eq!(quick_configs().len(), 5);
    // Every quick configuration is one of the full run's.
    let knobs = |c: &Config| {
        (
            c.subpixel_bits,
            c.interpolation,
            c.rsqrt_steps,
            c.table,
            c.phong_to_gouraud,
        )
    };
    for q in quick_configs() {
        assert!(
            full_configs().iter().any(|f| knobs(f) == knobs(&q)),
            "{q:?}"
        );
    }
}

#[test]
fn the_default_meets_the_pipeline_bounds_on_every_scene() {
    let default = config("fast", 4, 3, 0);
    assert!(default.is_default());
    assert_eq!(full_configs().iter().filter(|c| c.is_default()).count(), 1);
    assert_eq!(quick_configs().iter().filter(|c| c.is_default()).count(), 1);
    // The bounds of host-tests/tests/pipeline3d.rs: 1, 1 and 2 steps.
    for (method, bound) in [
        (Shading::Flat, 1.0),
        (Shading::Gouraud, 1.0),
        (Shading::Phong, 2.0),
    ] {
        for (name, s) in scene_set(method) {
            let r = scene_result(&default, name, &s, method, 1);
            assert_eq!(r.coverage_mismatches, 0, "{method:?} {name}");
            assert!(r.samples > 0, "{method:?} {name}: nothing compared");
            assert!(r.max_error <= bound, "{method:?} {name}: {}", r.max_error);
            assert!(r.median_ms > 0.0);
        }
    }
}

#[test]
fn fewer_newton_steps_and_small_tables_cost_accuracy_at_high_exponents() {
    let set = scene_set(Shading::Phong);
    let (name, highlight) = set
        .iter()
        .find(|(n, _)| *n == "highlight")
        .expect("highlight scene");
    let err = |c: Config| scene_result(&c, name, highlight, Shading::Phong, 1).max_error;
    let (three, two, one) = (
        err(config("exact", 4, 3, 0)),
        err(config("exact", 4, 2, 0)),
        err(config("exact", 4, 1, 0)),
    );
    // n = 1024 multiplies the normal's relative error (2^-31, 2^-21.8,
    // 2^-11.4 for 3, 2 and 1 steps) by about n in the specular term.
    assert!(three <= 0.51, "{three}");
    assert!(two <= 1.0, "{two}");
    assert!(
        one > 10.0,
        "one step should lose the highlight's accuracy: {one}"
    );
    // A table of 65 entries cannot follow x^1024 (interpolation error up to
    // n^2 / 2^15), one of 1025 much better, neither as good as squaring.
    let (t65, t1025) = (
        err(config("exact", 4, 3, 65)),
        err(config("exact", 4, 3, 1025)),
    );
    assert!(t65 > t1025 && t1025 > three, "{t65} {t1025} {three}");
}
