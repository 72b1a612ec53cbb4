//! The core's fixed-point functions (`fixel::num`) against `f64`: every
//! stated bound is asserted over exhaustive 16-bit grids, dense sweeps near
//! the format edges and random inputs, and the max and mean errors printed.
//!
//! Each error is taken given the fixed-point input exactly: the `f64` value
//! of the input is exact, and the `f64` reference carries a relative error of
//! a few 2^-53, far below every bound (`EPS` covers it).

use fixel::fixed::types::{I16F16, I2F30};
use fixel::num::{
    normalize, normalize_i64, normalize_raw, normalize_wide, powi_unit, recip, rsqrt,
};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// Slack for the `f64` reference's own rounding, in the unit of each check.
const EPS: f64 = 1e-6;

/// 2^-k as an `f64`.
fn pow2(k: i32) -> f64 {
    2f64.powi(k)
}

#[path = "common/stats.rs"]
mod stats;

use stats::Stats;

/// A random `u64` with a uniformly random bit length in 1..=64.
fn log_uniform_u64(rng: &mut Pcg64Mcg) -> u64 {
    let bits = rng.random_range(1..=64u32);
    let top = 1u64 << (bits - 1);
    top | (rng.random::<u64>() & (top - 1))
}

#[test]
fn rsqrt_relative_error() {
    let bound = 3.0 * pow2(-31);
    let mut st = Stats::default();
    let mut check = |s: u64| {
        let r = rsqrt(s).expect("positive input");
        let m = r.mantissa().to_bits();
        assert!((1 << 30..=1 << 31).contains(&m), "s = {s}: mantissa {m}");
        assert!((-31..=0).contains(&r.exp()), "s = {s}: exp {}", r.exp());
        let v = f64::from(m) * pow2(r.exp() - 31);
        // Relative error of v against 1 / sqrt(s): v sqrt(s) - 1.
        let rel = (v * (s as f64).sqrt() - 1.0).abs();
        st.add(rel / pow2(-31), || format!("s = {s}"));
        assert!(
            rel <= bound * (1.0 + EPS),
            "s = {s}: relative error {rel:e}"
        );
    };
    // Exhaustive over 16-bit inputs.
    for s in 1..=u64::from(u16::MAX) {
        check(s);
    }
    // Format edges: around every power of two (the table's and the even
    // shift's boundaries), and the largest inputs.
    for b in 0..64 {
        let p = 1u64 << b;
        for s in [p - 1, p, p + 1, p + (p >> 1), p.wrapping_mul(3).max(1)] {
            if s > 0 {
                check(s);
            }
        }
    }
    for j in 0..4096 {
        check(u64::MAX - j);
    }
    // Random over every bit length.
    let mut rng = Pcg64Mcg::seed_from_u64(0x5eed_0001);
    for _ in 0..300_000 {
        check(log_uniform_u64(&mut rng));
    }
    // Within 2^-16 of a power of four, above or below (the squared lengths
    // of unit vectors, for which normalize_raw takes a series instead): the
    // windows' edges and random points, at every scale.
    for b in 8..32 {
        let p = 1u64 << (2 * b);
        let w = p >> 16;
        for s in [
            p - w - 1,
            p - w,
            p - 1,
            p,
            p + 1,
            p + (w >> 2),
            p + (w >> 2) + 1,
        ] {
            check(s);
        }
        for _ in 0..5000 {
            check(p - w + rng.random_range(0..=w + (w >> 2)));
        }
    }
    st.print("rsqrt relative error", "x 2^-31");
    assert_eq!(rsqrt(0), None);
}

/// A random component: a random magnitude of up to `bits` bits and sign.
fn component(rng: &mut Pcg64Mcg, bits: u32) -> i32 {
    let c = (rng.random::<u32>() >> (32 - bits)) as i64;
    let c = if rng.random::<bool>() { -c } else { c };
    c.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
}

#[test]
fn normalize_component_error() {
    let bound = 2.0; // LSB of I2F30
    let mut st = Stats::default();
    let mut len = Stats::default();
    let mut check = |v: [i32; 3]| {
        let n = normalize_raw(v).expect("nonzero vector");
        let f = v.map(f64::from);
        let norm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        let mut l2 = 0.0;
        for (c, fc) in n.iter().zip(f) {
            assert!(c.abs() <= 1 << 30, "{v:?}: component {c} beyond 1");
            let err = (f64::from(*c) - fc / norm * pow2(30)).abs();
            st.add(err, || format!("{v:?}"));
            assert!(err <= bound + EPS, "{v:?}: error {err} LSB");
            l2 += (f64::from(*c) * pow2(-30)).powi(2);
        }
        len.add((l2.sqrt() - 1.0).abs() / pow2(-30), || format!("{v:?}"));
    };
    // Exhaustive over a 16-bit grid: (a, b, c) for a, b in -128..128, c in
    // a few values from 0 to the largest.
    for c in [0, 1, -3, 100, 1 << 16, i32::MAX, i32::MIN] {
        for a in -128..128 {
            for b in -128..128 {
                if (a, b, c) != (0, 0, 0) {
                    check([a, b, c]);
                }
            }
        }
    }
    // Edges: axes, the largest squared length, near-axis vectors.
    for m in [1, 2, 3, i32::MAX, i32::MIN, -i32::MAX] {
        for p in 0..3 {
            let mut v = [0; 3];
            v[p] = m;
            check(v);
            v[(p + 1) % 3] = 1;
            check(v);
            v[(p + 2) % 3] = -1;
            check(v);
        }
    }
    check([i32::MIN; 3]);
    check([i32::MAX, i32::MIN, i32::MAX]);
    // Random: each vector's components share a random bit length (1..=32),
    // so all scales are covered, and mixed lengths give near-axis vectors.
    let mut rng = Pcg64Mcg::seed_from_u64(0x5eed_0002);
    for i in 0..300_000 {
        let v = if i % 2 == 0 {
            let bits = rng.random_range(1..=32);
            [(); 3].map(|_| component(&mut rng, bits))
        } else {
            [(); 3].map(|_| {
                let bits = rng.random_range(1..=32);
                component(&mut rng, bits)
            })
        };
        if v != [0; 3] {
            check(v);
        }
    }
    // Near unit length (a unit normal rotated): directions of every kind
    // at lengths within 2^-17 of 1 in I2F30, through the series of the
    // reciprocal square root.
    for _ in 0..300_000 {
        let d = [(); 3].map(|_| rng.random_range(-1.0..1.0f64));
        let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if norm < 1e-3 {
            continue;
        }
        let scale = pow2(30) * (1.0 + rng.random_range(-1.0..1.0) * pow2(-17)) / norm;
        check(d.map(|c| (c * scale).round() as i32));
    }
    st.print("normalize component error", "LSB of I2F30 (2^-30)");
    len.print("normalize | |n| - 1 |", "LSB of I2F30 (2^-30)");
    assert_eq!(normalize_raw([0; 3]), None);
    // The I16F16 front end is the raw function on raw values.
    let v = [3, -700_000, 12_345].map(I16F16::from_bits);
    assert_eq!(
        normalize(v),
        normalize_raw(v.map(I16F16::to_bits)).map(|u| u.map(I2F30::from_bits))
    );
}

#[test]
fn normalize_wide_and_i64_component_error() {
    // The wide forms shift to 31 bits first: 1 more LSB than normalize_raw.
    let bound = 3.0;
    let mut st = Stats::default();
    let mut check = |v: [i128; 3]| {
        let n = normalize_wide(v).expect("nonzero vector");
        if let Ok(narrow) = v
            .map(i64::try_from)
            .into_iter()
            .collect::<Result<Vec<_>, _>>()
        {
            let narrow = [narrow[0], narrow[1], narrow[2]];
            assert_eq!(
                normalize_i64(narrow),
                Some(n),
                "{v:?}: i64 and i128 forms differ"
            );
        }
        let f = v.map(|c| c as f64);
        let norm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        for (c, fc) in n.iter().zip(f) {
            let err = (f64::from(*c) - fc / norm * pow2(30)).abs();
            st.add(err, || format!("{v:?}"));
            assert!(err <= bound + EPS, "{v:?}: error {err} LSB");
        }
    };
    let mut rng = Pcg64Mcg::seed_from_u64(0x5eed_0005);
    for i in 0..300_000 {
        // Components of a shared random bit length up to 126 (or mixed), so
        // every shift from 0 to 95 is taken.
        let bits = rng.random_range(1..=126u32);
        let v = [(); 3].map(|_| {
            let b = if i % 2 == 0 {
                bits
            } else {
                rng.random_range(1..=bits)
            };
            let m = (rng.random::<u128>() >> (128 - b)) as i128;
            if rng.random::<bool>() {
                -m
            } else {
                m
            }
        });
        if v != [0; 3] {
            check(v);
        }
    }
    for m in [
        1i128,
        -1,
        i64::MAX.into(),
        i64::MIN.into(),
        i128::MAX,
        -i128::MAX,
    ] {
        check([m, 0, 0]);
        check([m, m, -m]);
    }
    st.print("normalize_wide component error", "LSB of I2F30 (2^-30)");
    assert_eq!(normalize_wide([0; 3]), None);
    assert_eq!(normalize_i64([0; 3]), None);
}

/// Stated bound of `powi_unit`, in LSB of I2F30: `(n - 1) / 8 + 1/2`.
fn pow_bound(n: u32) -> f64 {
    f64::from(n - 1) / 8.0 + 0.5
}

#[test]
fn powi_unit_error() {
    // Errors for n in 1..=1024 (the illumination model's range), for
    // n = 1024 alone, for larger n; and the largest error relative to its
    // bound over all n.
    let mut st = Stats::default();
    let mut n1024 = Stats::default();
    let mut beyond = Stats::default();
    let mut ratio = Stats::default();
    let mut check = |raw: i32, n: u32| {
        let p = powi_unit(I2F30::from_bits(raw), n).to_bits();
        assert!((0..=1 << 30).contains(&p), "x = {raw}, n = {n}: {p}");
        let x = (f64::from(raw) * pow2(-30)).clamp(0.0, 1.0);
        let exact = x.powi(n as i32) * pow2(30);
        let err = (f64::from(p) - exact).abs();
        let what = || format!("x = {raw} 2^-30, n = {n}");
        match n {
            1024 => n1024.add(err, what),
            1025.. => beyond.add(err, what),
            _ => {}
        }
        if n <= 1024 {
            st.add(err, what);
        }
        ratio.add(err / pow_bound(n), what);
        assert!(
            err <= pow_bound(n) + EPS,
            "x = {raw} 2^-30, n = {n}: error {err} LSB > {}",
            pow_bound(n)
        );
    };
    // Exhaustive over the 16-bit grid x = k 2^-16, k in 0..=2^16, for
    // exponents of every kind (odd, powers of two and their neighbours).
    let ns = [
        1, 2, 3, 5, 7, 8, 15, 16, 17, 31, 32, 33, 63, 64, 100, 127, 128, 255, 256, 511, 512, 513,
        777, 1000, 1023, 1024,
    ];
    for &n in &ns {
        for k in 0..=1 << 16 {
            check(k << 14, n);
        }
    }
    // Every n in 1..=1024: random inputs, half uniform, half in the region
    // [1 - 8/n, 1] where x^n is large and steepest.
    let mut rng = Pcg64Mcg::seed_from_u64(0x5eed_0003);
    for n in 1..=1024u32 {
        let sensitive = ((8i64 << 30) / i64::from(n)).min(1 << 30) as i32;
        for _ in 0..400 {
            check(rng.random_range(0..=1 << 30), n);
            check((1 << 30) - rng.random_range(0..=sensitive), n);
        }
    }
    // Dense at the top edge: the last 2^16 values below 1.
    for n in [1023, 1024] {
        for j in 0..1 << 16 {
            check((1 << 30) - j, n);
        }
    }
    // Clipping: negative and above-one inputs; larger exponents still meet
    // the bound.
    for n in [1, 2, 1024, 4096, 65535] {
        for raw in [i32::MIN, -1, 0, 1 << 30, (1 << 30) + 1, i32::MAX] {
            check(raw, n);
        }
        for _ in 0..2000 {
            check((1 << 30) - rng.random_range(0..1 << 16), n);
        }
    }
    let lsb = "LSB of I2F30 (2^-30)";
    st.print("powi_unit error, n in 1..=1024", lsb);
    n1024.print("powi_unit error, n = 1024 (bound 128.4)", lsb);
    beyond.print("powi_unit error, n in {4096, 65535}", lsb);
    ratio.print("powi_unit error / its bound (n - 1) / 8 + 1/2", "");
    println!(
        "powi_unit max error for n <= 1024, in 8-bit color steps: {:.2e}",
        st.max * pow2(-30) * 255.0
    );
    assert_eq!(powi_unit(I2F30::from_bits(5), 0), I2F30::ONE);
}

#[test]
fn recip_mantissa_and_products() {
    let mut st = Stats::default();
    let mut check = |raw: i32| {
        let r = recip(I16F16::from_bits(raw)).expect("positive input");
        let m = r.mantissa().to_bits();
        let e = r.exp();
        assert!((1 << 30) < m && m <= 1 << 31, "w = {raw}: mantissa {m}");
        assert!((-14..=16).contains(&e), "w = {raw}: exp {e}");
        // Correct rounding, in integers: m = round(2^31 2^-exp 2^16 / raw),
        // i.e. |2 m raw - 2^(48 - exp)| <= raw (no ties: see the core).
        let lhs = 2 * i128::from(m) * i128::from(raw) - (1i128 << (48 - e));
        assert!(
            lhs.abs() < i128::from(raw),
            "w = {raw}: not correctly rounded"
        );
        let v = f64::from(m) * pow2(e - 31);
        let rel = (v * f64::from(raw) * pow2(-16) - 1.0).abs();
        st.add(rel / pow2(-31), || format!("w = {raw} 2^-16"));
        assert!(rel <= pow2(-31) * (1.0 + EPS), "w = {raw}: {rel:e}");
    };
    // Exhaustive over every 16-bit mantissa: w in [1, 2), and w < 1.
    for raw in 1..1 << 17 {
        check(raw);
    }
    for b in 0..31 {
        let p = 1i32 << b;
        check(p);
        check(p.wrapping_add(1).max(1));
        check((p - 1).max(1));
    }
    check(i32::MAX);
    let mut rng = Pcg64Mcg::seed_from_u64(0x5eed_0004);
    for _ in 0..300_000 {
        let bits = rng.random_range(1..=31);
        check((rng.random::<u32>() >> (32 - bits)).max(1) as i32);
    }
    st.print("recip mantissa relative error", "x 2^-31");
    for raw in [0, -1, i32::MIN] {
        assert_eq!(recip(I16F16::from_bits(raw)), None);
    }

    // Products x 2^shift / w (x raw, w the I16F16 value) for the
    // perspective divide: within 1/2 + |q| 2^-31 when they fit, None only
    // when they cannot.
    let mut prod = Stats::default();
    for i in 0..300_000 {
        let w = (rng.random::<u32>() >> rng.random_range(1..32)).max(1) as i32;
        let x = match i % 4 {
            0 => rng.random::<i32>(),
            1 => rng.random::<i32>() >> rng.random_range(0..32),
            // Near w itself: results near 1 (NDC edges).
            2 => w.saturating_add(rng.random_range(-100..=100)),
            _ => -w,
        };
        let shift = [0, 14, 16][i % 3];
        let r = recip(I16F16::from_bits(w)).unwrap();
        let exact = f64::from(x) * pow2(shift as i32) / (f64::from(w) * pow2(-16));
        let bound = 0.5 + exact.abs() * pow2(-31);
        match r.mul_raw(x, shift) {
            Some(q) => {
                let err = (f64::from(q) - exact).abs();
                prod.add(err, || format!("x = {x}, w = {w}, shift {shift}"));
                assert!(err <= bound + EPS, "x = {x}, w = {w}, shift {shift}: {err}");
            }
            None => assert!(
                exact.abs() + bound >= 2f64.powi(31) - 1.0,
                "x = {x}, w = {w}, shift {shift}: None for {exact}"
            ),
        }
    }
    // Small w and large shifts: results that need a left shift, up to and
    // beyond the i32 limits.
    for w in 1..=64 {
        let r = recip(I16F16::from_bits(w)).unwrap();
        for shift in 0..=40 {
            for x in [-3, -2, -1, 0, 1, 2, 3, 1000, -77_777, i32::MIN, i32::MAX] {
                let exact = f64::from(x) * pow2(shift + 16) / f64::from(w);
                let bound = 0.5 + exact.abs() * pow2(-31);
                match r.mul_raw(x, shift as u32) {
                    Some(q) => {
                        let err = (f64::from(q) - exact).abs();
                        prod.add(err, || format!("x = {x}, w = {w}, shift {shift}"));
                        assert!(err <= bound + EPS, "x = {x}, w = {w}, shift {shift}");
                    }
                    None => assert!(exact.abs() + bound >= 2f64.powi(31) - 1.0),
                }
            }
        }
    }
    prod.print("recip mul_raw error", "LSB of the result");
    let r = recip(I16F16::from_num(3)).unwrap();
    assert_eq!(r.quotient(I16F16::from_num(-9)), Some(I16F16::from_num(-3)));
}
