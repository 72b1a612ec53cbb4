//! Coverage: the core covers exactly the samples the oracle does, sample for
//! sample, on random triangles mixing every hard case; and both reject the
//! same triangles (outside the guard band), a rejected triangle writing
//! nothing.

use std::collections::BTreeMap;
use std::time::Instant;

use fixel::fixed::types::I16F16;
use fixel::{Exact, Fast, Interpolation, RasterError, Rgba, ScreenVertex, Shading};
use fixel_host_tests::generate::{Case, Generated, TriangleGen};
use fixel_host_tests::harness::{Canvas, Checked};

/// Per-case tallies of one run.
#[derive(Default)]
struct Tally {
    drawn: u64,
    rejected: u64,
    samples: u64,
}

/// Checks `count` generated triangles on a `width x height` target and
/// panics with the first disagreements, listing the triangles.
fn run<M: Interpolation, const S: u32>(seed: u64, width: u16, height: u16, count: usize) {
    let start = Instant::now();
    let mut gen = TriangleGen::new(seed, width, height, S);
    let mut canvas = Canvas::new(width, height);
    let mut tally: BTreeMap<Case, Tally> = BTreeMap::new();
    let mut failures: Vec<(Generated, Checked)> = Vec::new();
    let mut failed = 0;
    for _ in 0..count {
        let g = gen.next_any();
        let checked = canvas.check_coverage::<M, S>(&g.vertices, g.shading);
        let t = tally.entry(g.case).or_default();
        if checked.oracle.is_err() {
            t.rejected += 1;
        } else {
            t.drawn += 1;
        }
        t.samples += checked.report.samples;
        if g.case == Case::OutsideGuardBand {
            // The generator promises a vertex beyond the band.
            assert!(
                checked.oracle.is_err(),
                "generated an accepted outside triangle: {g:?}"
            );
        }
        if !checked.agrees() {
            failed += 1;
            if failures.len() < 5 {
                failures.push((g, checked));
            }
        }
    }
    let mode = core::any::type_name::<M>()
        .rsplit("::")
        .next()
        .unwrap_or("?");
    println!(
        "coverage {mode} S={S} {width}x{height}: {count} triangles in {:.2?}",
        start.elapsed()
    );
    for (case, t) in &tally {
        println!(
            "  {case:?}: {} drawn, {} rejected, {} samples",
            t.drawn, t.rejected, t.samples
        );
    }
    for (g, c) in &failures {
        println!(
            "MISMATCH {g:?}\n  core {:?} oracle {:?}\n{}",
            c.core, c.oracle, c.report
        );
    }
    assert_eq!(
        failed, 0,
        "{failed} of {count} triangles disagree with the oracle"
    );
    // Every case was exercised, and some triangles were rejected.
    assert_eq!(tally.len(), Case::ALL.len());
    assert!(tally[&Case::OutsideGuardBand].rejected > 0);
}

// S = 4: 100,000 triangles per mode, on 64x48 and on the odd 33x17.

#[test]
fn s4_exact_64x48() {
    run::<Exact, 4>(0x5eed_0001, 64, 48, 30_000);
}

#[test]
fn s4_exact_33x17() {
    run::<Exact, 4>(0x5eed_0002, 33, 17, 70_000);
}

#[test]
fn s4_fast_64x48() {
    run::<Fast, 4>(0x5eed_0003, 64, 48, 30_000);
}

#[test]
fn s4_fast_33x17() {
    run::<Fast, 4>(0x5eed_0004, 33, 17, 70_000);
}

#[test]
fn s6_both_modes() {
    run::<Exact, 6>(0x5eed_0006, 64, 48, 8_000);
    run::<Fast, 6>(0x5eed_0106, 33, 17, 12_000);
}

#[test]
fn s8_both_modes() {
    run::<Exact, 8>(0x5eed_0008, 33, 17, 12_000);
    run::<Fast, 8>(0x5eed_0108, 64, 48, 8_000);
}

/// The largest targets the band admits at S = 8, where the band's edges
/// are the target's (128) or one pixel off it (127: center 63, band -1..127).
#[test]
fn s8_largest_targets() {
    run::<Exact, 8>(0x5eed_0208, 128, 128, 1_500);
    run::<Fast, 8>(0x5eed_0308, 127, 33, 3_000);
}

#[test]
fn odd_and_tiny_targets() {
    for (k, (w, h)) in [(1, 1), (2, 3), (7, 1), (1, 9), (5, 5)]
        .into_iter()
        .enumerate()
    {
        run::<Exact, 4>(0x5eed_1000 + k as u64, w, h, 3_000);
        run::<Fast, 5>(0x5eed_2000 + k as u64, w, h, 3_000);
        run::<Exact, 7>(0x5eed_3000 + k as u64, w, h, 1_000);
    }
}

/// `v` pixels as an I16F16, exactly.
fn fx(v: f64) -> I16F16 {
    let f = I16F16::from_num(v);
    assert_eq!(f.to_num::<f64>(), v, "{v} is not an I16F16");
    f
}

/// A triangle with vertex `k` at `(x, y)` and the others near the center
/// of a 33x17 target.
fn with_vertex(k: usize, x: f64, y: f64) -> [ScreenVertex; 3] {
    let mut v = [(10.25, 3.5), (27.0, 9.75), (14.5, 15.0)]
        .map(|(x, y)| ScreenVertex::new(fx(x), fx(y), 1000, Rgba::new(200, 100, 50, 255)));
    v[k].x = fx(x);
    v[k].y = fx(y);
    v
}

/// The guard band's edges, value by value: which raw coordinates snap
/// inside (drawn, coverage as the oracle's) and which snap outside
/// (rejected by both, nothing written), on both axes and at every vertex.
fn guard_band_edges<M: Interpolation, const S: u32>() {
    let (w, h) = (33u16, 17u16);
    let g = f64::from(1u32 << (14 - S));
    let sub = 1.0 / f64::from(1u32 << S);
    let bit = 1.0 / 65536.0;
    // (offset from the center, inside?) per the contract: snap to nearest
    // with ties up, then -G <= x - c < G.
    let offsets = [
        (-g, true),
        (-g - sub / 2.0, true), // a tie: rounds up onto -G
        (-g - sub / 2.0 - bit, false),
        (-g - sub, false),
        (g - sub, true),
        (g - sub / 2.0 - bit, true),
        (g - sub / 2.0, false), // a tie: rounds up onto G
        (g, false),
        (-32768.0, false),
        (32767.0, false),
    ];
    let mut canvas = Canvas::new(w, h);
    let (cx, cy) = (f64::from(w / 2), f64::from(h / 2));
    for k in 0..3 {
        for &(d, inside) in &offsets {
            for (x, y) in [(cx + d, cy), (cx, cy + d), (cx + d, cy + d)] {
                let (x, y) = (x.clamp(-32768.0, 32767.0), y.clamp(-32768.0, 32767.0));
                let v = with_vertex(k, x, y);
                let c = canvas.check_coverage::<M, S>(&v, Shading::Gouraud);
                let expect = if inside {
                    Ok(())
                } else {
                    Err(RasterError::OutsideGuardBand)
                };
                assert_eq!(c.core, expect, "S={S} vertex {k} at ({x}, {y})");
                assert!(c.agrees(), "S={S} vertex {k} at ({x}, {y}): {c:?}");
                if inside {
                    assert!(c.report.samples > 0, "S={S} ({x}, {y}) drew nothing");
                }
            }
        }
    }
}

#[test]
fn guard_band_edges_all_precisions() {
    guard_band_edges::<Exact, 4>();
    guard_band_edges::<Fast, 4>();
    guard_band_edges::<Exact, 5>();
    guard_band_edges::<Exact, 6>();
    guard_band_edges::<Fast, 7>();
    guard_band_edges::<Exact, 8>();
    guard_band_edges::<Fast, 8>();
}

/// A target larger than the guard band admits is refused by both.
#[test]
fn target_too_large_is_refused_by_both() {
    // S = 8: the band is 64 pixels on either side, so 129 columns are too many.
    let mut canvas = Canvas::new(129, 4);
    let v = with_vertex(0, 1.0, 1.0);
    let c = canvas.check_coverage::<Exact, 8>(&v, Shading::Flat);
    assert_eq!(c.core, Err(RasterError::TargetTooLarge));
    assert!(c.agrees(), "{c:?}");
    let mut canvas = Canvas::new(128, 128);
    let c = canvas.check_coverage::<Exact, 8>(&v, Shading::Flat);
    assert_eq!(c.core, Ok(()));
    assert!(c.agrees(), "{c:?}");
}
