//! Error growth: the rasterizer's interpolation error against the oracle
//! as a function of triangle size and span length, up to the guard band
//! (2,048 pixels at 4 subpixel bits).
//!
//! Exact mode is the correctly rounded value at every size (max 1/2); fast
//! mode's accumulated stepping error grows with the steps walked, `W + H -
//! 1` at most, and stays within `fast_bound` (`1/2 + (W + H - 1)
//! 2^-(F+1)`). Each sweep asserts both at every size and prints the curve
//! (ARCHITECTURE.md, "Input ranges", quotes it).

use fixel::fixed::types::I16F16;
use fixel_host_tests::generate::{Case, Generated, TriangleGen};
use fixel_host_tests::measure::{measure_triangles, ErrorBounds};

const S: u32 = 4;

/// A triangle of `gen`'s colors and shading at pixel corners `p` with
/// depths `z`.
fn triangle(gen: &mut TriangleGen, p: [(i32, i32); 3], z: [u16; 3]) -> Generated {
    let mut t = gen.next_case(Case::Arbitrary);
    for ((v, (x, y)), z) in t.vertices.iter_mut().zip(p).zip(z) {
        // A corner at 2048 (the band's half-open end) moves one subpixel
        // in, onto the band's last grid line.
        let at = |c: i32| I16F16::from_bits((c << 16) - if c >= 2048 { 1 << (16 - S) } else { 0 });
        v.x = at(x);
        v.y = at(y);
        v.z = z;
    }
    t
}

/// The largest error of Z and of the color channels in one report.
fn maxima(r: &fixel_host_tests::compare::Report) -> (f64, f64) {
    let c = r.channels.iter().fold(0.0f64, |m, s| m.max(s.max));
    (r.z.max, c)
}

/// Asserts the bounds of one measurement and returns its row of the curve.
fn row(size: &str, m: &ErrorBounds) -> String {
    for (mode, r) in [("exact", &m.exact), ("fast", &m.fast)] {
        assert!(r.coverage_matches(), "{size} {mode}: coverage differs");
        assert!(r.samples > 0, "{size} {mode}: nothing drawn");
    }
    let (ez, ec) = maxima(&m.exact);
    let (fz, fc) = maxima(&m.fast);
    assert!(
        ez <= 0.5 + 1e-9 && ec <= 0.5 + 1e-9,
        "{size}: exact {ez} {ec}"
    );
    assert!(
        fz <= m.fast_bound_z(),
        "{size}: fast Z {fz} > {}",
        m.fast_bound_z()
    );
    assert!(fc <= m.fast_bound_color(), "{size}: fast color {fc}");
    assert!(fz < 1.0 && m.fast_vs_exact <= 1, "{size}: fast Z {fz}");
    format!(
        "| {size} | {} | {ez:.3} | {ec:.3} | {fz:.4} | {:.4} | {fc:.4} | {} |",
        m.fast.samples,
        m.fast_bound_z(),
        m.fast_vs_exact
    )
}

const HEADER: &str = "| size | samples | exact Z | exact color | fast Z | fast Z bound | fast color | fast - exact |\n|---|---|---|---|---|---|---|---|";

#[test]
fn error_against_span_length_up_to_2048_pixels() {
    // Targets L x 8: wide triangles whose rows are spans of nearly L
    // pixels, Z from 0 to 65521 across them (the steepest gradient a span
    // of L allows), random colors.
    let mut rows = vec![HEADER.to_string()];
    for l in [8u16, 32, 128, 512, 1024, 2048] {
        let mut gen = TriangleGen::new(0x5_7e55 + u64::from(l), l, 8, S);
        let li = i32::from(l);
        let tris: Vec<Generated> = (0..12)
            .map(|k| {
                let z = [0, 65521, (k * 5000) as u16];
                if k % 2 == 0 {
                    // Apex far below: every row spans almost the width.
                    triangle(&mut gen, [(0, 0), (li, 0), (li / 2, 1000)], z)
                } else {
                    triangle(&mut gen, [(0, 8), (li / 2, -1000), (li, 8)], z)
                }
            })
            .collect();
        let m = measure_triangles::<S>("span", (l, 8), tris);
        rows.push(row(&format!("span {l}"), &m));
    }
    println!("{}", rows.join("\n"));
}

#[test]
fn error_against_triangle_size_up_to_the_guard_band() {
    // Targets L x L split along the diagonal into two triangles (the
    // largest one, 2048 x 2048, is the whole guard band), Z from 0 to
    // 65521 across each, random colors.
    let mut rows = vec![HEADER.to_string()];
    for l in [4u16, 16, 64, 256, 1024, 2048] {
        let mut gen = TriangleGen::new(0x5_12e0 + u64::from(l), l, l, S);
        let li = i32::from(l);
        let pairs = if l >= 1024 { 1 } else { 4 };
        let mut tris = Vec::new();
        for k in 0..pairs {
            let z = [0, 65521, (k * 9000) as u16];
            tris.push(triangle(&mut gen, [(0, 0), (li, 0), (0, li)], z));
            tris.push(triangle(
                &mut gen,
                [(li, 0), (li, li), (0, li)],
                [65521, z[2], 0],
            ));
        }
        let m = measure_triangles::<S>("size", (l, l), tris);
        rows.push(row(&format!("{l} x {l}"), &m));
    }
    println!("{}", rows.join("\n"));
}
