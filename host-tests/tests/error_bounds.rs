//! Interpolation error of single triangles against the oracle's unrounded
//! values: exact mode is the correctly rounded value everywhere, fast mode
//! stays within its stated bound (and so within 1 of exact).
//!
//! The oracle's unrounded values are exact rationals' correctly rounded f64
//! quotients (see `fixel_host_tests::oracle`), so its rounding is the exact
//! one, ties included: the exact mode must match it at every sample, near a
//! tie or not. Near-tie samples are counted and reported all the same.

use fixel_host_tests::generate::Case;
use fixel_host_tests::measure::{
    guard_band_halves, measure, measure_triangles, ErrorBounds, DRAWN, SCREEN_SIZED,
};

/// Slack for f64 in `|core - v| <= 1/2`: `v` carries at most one rounding,
/// far below this.
const EPS: f64 = 1e-9;

fn check(m: &ErrorBounds) {
    println!("{m}");
    for (mode, r) in [("exact", &m.exact), ("fast", &m.fast)] {
        assert!(
            r.coverage_matches(),
            "{}: {mode} coverage differs:\n{r}",
            m.label
        );
        assert!(r.samples > 0, "{}: nothing drawn", m.label);
    }
    // Exact: floor(v + 1/2) at every sample.
    let e = &m.exact;
    for (name, s) in
        std::iter::once(("Z", &e.z)).chain(["R", "G", "B", "A"].into_iter().zip(&e.channels))
    {
        assert_eq!(
            s.differ_from_rounded, 0,
            "{}: exact {name} differs from the rounded oracle at {} samples ({} near ties)",
            m.label, s.differ_from_rounded, s.differ_at_near_tie
        );
        assert!(
            s.max <= 0.5 + EPS,
            "{}: exact {name} max error {}",
            m.label,
            s.max
        );
    }
    // Fast: within the stated bound, below 1, within 1 of exact.
    let f = &m.fast;
    assert!(
        f.z.max <= m.fast_bound_z(),
        "{}: fast Z error {} > {}",
        m.label,
        f.z.max,
        m.fast_bound_z()
    );
    assert!(f.z.max < 1.0);
    for (name, s) in ["R", "G", "B", "A"].into_iter().zip(&f.channels) {
        assert!(
            s.max <= m.fast_bound_color(),
            "{}: fast {name} error {} > {}",
            m.label,
            s.max,
            m.fast_bound_color()
        );
        assert!(s.max < 1.0);
    }
    assert!(
        f.max_vs_rounded() <= 1,
        "{}: fast differs by more than 1 from rounded",
        m.label
    );
    assert!(
        m.fast_vs_exact <= 1,
        "{}: fast differs by {} from exact",
        m.label,
        m.fast_vs_exact
    );
}

#[test]
fn s4_mixed_64x48() {
    check(&measure::<4>(
        "S=4 mixed",
        0xe770_0001,
        (64, 48),
        12_000,
        &DRAWN,
    ));
}

#[test]
fn s4_mixed_33x17() {
    check(&measure::<4>(
        "S=4 mixed",
        0xe770_0002,
        (33, 17),
        12_000,
        &DRAWN,
    ));
}

/// Long thin triangles: steep gradients, which the core steps in i64.
#[test]
fn s4_slivers_use_wide_words() {
    let m = measure::<4>(
        "S=4 slivers",
        0xe770_0003,
        (64, 48),
        10_000,
        &[Case::Sliver],
    );
    check(&m);
    assert!(
        m.wide_gradients > 1000,
        "too few i64-wide slivers: {}",
        m.wide_gradients
    );
}

/// Slivers spanning the largest target S = 6 admits: the steepest
/// extrapolated gradients, stepped in i64 by both modes.
#[test]
fn slivers_on_the_largest_s6_target() {
    let m = measure::<6>(
        "S=6 slivers, largest target",
        0xe770_0206,
        (512, 512),
        40,
        &[Case::Sliver],
    );
    check(&m);
    assert!(
        m.wide_gradients > 20,
        "too few i64-wide slivers: {}",
        m.wide_gradients
    );
}

#[test]
fn s6_and_s8_mixed() {
    check(&measure::<6>(
        "S=6 mixed",
        0xe770_0006,
        (64, 48),
        3_000,
        &DRAWN,
    ));
    check(&measure::<8>(
        "S=8 mixed",
        0xe770_0008,
        (33, 17),
        3_000,
        &DRAWN,
    ));
    let m = measure::<8>(
        "S=8 slivers",
        0xe770_0108,
        (128, 128),
        2_000,
        &[Case::Sliver],
    );
    check(&m);
    assert!(
        m.wide_gradients > 100,
        "too few i64-wide slivers: {}",
        m.wide_gradients
    );
}

#[test]
fn screen_sized_triangles() {
    check(&measure::<4>(
        "S=4 screen-sized",
        0xe770_0004,
        (320, 240),
        16,
        &SCREEN_SIZED,
    ));
}

/// The largest target S = 4 admits, where the fast bound for Z is tightest
/// (`0.5 + 4095 * 2^-13`, just below 1): two triangles covering every sample.
#[test]
fn screen_sized_on_the_largest_target() {
    let size = (2048, 2048);
    let halves = guard_band_halves::<4>(0xe770_0005, size, 1);
    let m = measure_triangles::<4>("S=4 guard band halves, largest target", size, halves);
    check(&m);
    assert_eq!(
        m.exact.samples,
        2048 * 2048,
        "the two halves cover every sample once"
    );
}
