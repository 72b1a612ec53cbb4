//! Properties on arbitrary triangles: coverage and rejection identical to
//! the oracle's, exact mode within 1/2 (the correctly rounded value), fast
//! mode within its bound (below 1).

use fixel::fixed::types::I16F16;
use fixel::{Exact, Fast, Interpolation, Rgba, ScreenVertex, Shading};
use fixel_host_tests::compare::Report;
use fixel_host_tests::harness::Canvas;
use fixel_host_tests::measure::{fast_bound, FAST_FRAC_COLOR, FAST_FRAC_Z};
use proptest::prelude::*;
use proptest::test_runner::{FileFailurePersistence, RngAlgorithm, RngSeed};

/// The target of every property: odd-sized and small.
const SIZE: (u16, u16) = (33, 17);

/// One pixel in I16F16 bits.
const PX: i32 = 1 << 16;

/// A coordinate in I16F16 bits: arbitrary near the target, on the S = 4
/// grid, on a pixel center, anywhere in the guard band, or anywhere at all
/// (mostly rejected).
fn coordinate(size: u16) -> impl Strategy<Value = i32> {
    let n = i32::from(size);
    prop_oneof![
        4 => -8 * PX..(n + 8) * PX,
        3 => (-8 * 16..(n + 8) * 16).prop_map(|k| k << 12),
        2 => (-8..n + 8).prop_map(|k| k * PX + PX / 2),
        1 => (n / 2 - 1024) * PX - 2048..(n / 2 + 1024) * PX - 2048,
        1 => any::<i32>(),
    ]
}

fn vertex() -> impl Strategy<Value = ScreenVertex> {
    (
        coordinate(SIZE.0),
        coordinate(SIZE.1),
        0..u16::MAX,
        any::<[u8; 4]>(),
    )
        .prop_map(|(x, y, z, c)| {
            ScreenVertex::new(
                I16F16::from_bits(x),
                I16F16::from_bits(y),
                z,
                Rgba::from_array(c),
            )
        })
}

fn triangle() -> impl Strategy<Value = ([ScreenVertex; 3], Shading)> {
    (
        [vertex(), vertex(), vertex()],
        prop_oneof![Just(Shading::Flat), Just(Shading::Gouraud)],
    )
}

/// Draws with mode `M`, asserts coverage and rejection, returns the report.
fn checked<M: Interpolation, const S: u32>(
    v: &[ScreenVertex; 3],
    s: Shading,
) -> Result<Report, TestCaseError> {
    let mut canvas = Canvas::new(SIZE.0, SIZE.1);
    let c = canvas.check::<M, S>(v, s);
    prop_assert!(
        c.agrees(),
        "core {:?} oracle {:?}\n{}",
        c.core,
        c.oracle,
        c.report
    );
    Ok(c.report)
}

fn exact_within_half(r: &Report) -> Result<(), TestCaseError> {
    prop_assert_eq!(r.max_vs_rounded(), 0, "{}", r);
    prop_assert!(r.max_error() <= 0.5 + 1e-9, "{}", r);
    Ok(())
}

fn fast_within_bound(r: &Report) -> Result<(), TestCaseError> {
    let (w, h) = SIZE;
    prop_assert!(
        r.z.max <= fast_bound(w, h, FAST_FRAC_Z) && r.z.max < 1.0,
        "{}",
        r
    );
    for c in &r.channels {
        prop_assert!(
            c.max <= fast_bound(w, h, FAST_FRAC_COLOR) && c.max < 1.0,
            "{}",
            r
        );
    }
    Ok(())
}

/// Every run draws the same cases: a fixed seed for the ChaCha generator,
/// whatever `PROPTEST_RNG_SEED` says, so CI and a local run see the same
/// triangles (and a failure found once is found again). Cases that failed
/// before are replayed first from `proptest_raster.proptest-regressions`
/// beside this file when it exists (proptest writes it on a failure; commit
/// it with the fix).
fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 2_000,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(0x5eed_f1e1),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn exact_s4_matches_the_oracle((v, s) in triangle()) {
        exact_within_half(&checked::<Exact, 4>(&v, s)?)?;
    }

    #[test]
    fn fast_s4_within_its_bound((v, s) in triangle()) {
        fast_within_bound(&checked::<Fast, 4>(&v, s)?)?;
    }

    #[test]
    fn both_modes_s8((v, s) in triangle()) {
        exact_within_half(&checked::<Exact, 8>(&v, s)?)?;
        fast_within_bound(&checked::<Fast, 8>(&v, s)?)?;
    }
}
