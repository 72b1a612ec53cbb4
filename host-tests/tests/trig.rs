//! The core's sine and cosine (`fixel::num::sin_cos`, `turn_fraction`)
//! against `f64`, on a dense grid of 2^24 angles, 2^24 random angles and
//! every `j / n` of a turn for `n` up to 1024, with the max and mean errors
//! printed in LSB of `I2F30` (2^-30).
//!
//! The `f64` reference `sin(2 pi a / 2^32)` has an absolute error of a few
//! 2^-53 (the argument is below 2 pi), about 10^-6 LSB: `EPS` covers it.

use std::f64::consts::TAU;

use fixel::num::{sin_cos, sin_cos_frac, turn_fraction, QUARTER_TURN};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// The stated bound of `sin_cos`, in LSB of `I2F30`.
const BOUND: f64 = 2.0;
/// Slack for the `f64` reference's own rounding, in LSB.
const EPS: f64 = 1e-4;
/// One LSB of `I2F30`.
const LSB: f64 = 1.0 / (1u64 << 30) as f64;

#[derive(Default)]
struct Stats {
    max: f64,
    sum: f64,
    n: u64,
    worst: u32,
}

impl Stats {
    fn add(&mut self, err: f64, at: u32) {
        self.sum += err;
        self.n += 1;
        if err > self.max {
            self.max = err;
            self.worst = at;
        }
    }

    fn report(&self, name: &str) {
        println!(
            "{name}: max {:.3} LSB (at {:#010x}), mean {:.4} LSB over {} values",
            self.max,
            self.worst,
            self.sum / self.n as f64,
            self.n
        );
    }
}

/// Errors in LSB of sine and cosine of the `u32` angle `a` against the
/// exact sine and cosine of the angle `turn` (in turns).
fn errors(a: u32, turn: f64) -> (f64, f64) {
    let (s, c) = sin_cos(a);
    let x = turn * TAU;
    (
        (s.to_num::<f64>() - x.sin()).abs() / LSB,
        (c.to_num::<f64>() - x.cos()).abs() / LSB,
    )
}

fn angle(a: u32) -> f64 {
    f64::from(a) / 4_294_967_296.0
}

#[test]
fn dense_grid_within_bound() {
    let (mut sin, mut cos, mut pyth) = (Stats::default(), Stats::default(), Stats::default());
    // Every 256th angle (2^24 of them), then 2^24 random ones.
    let mut rng = Pcg64Mcg::seed_from_u64(0x7219);
    for k in 0..(1u32 << 25) {
        let a = if k < 1 << 24 {
            k << 8
        } else {
            rng.random::<u32>()
        };
        let (es, ec) = errors(a, angle(a));
        sin.add(es, a);
        cos.add(ec, a);
        let (s, c) = sin_cos(a);
        let (s, c) = (s.to_num::<f64>(), c.to_num::<f64>());
        pyth.add((s * s + c * c - 1.0).abs() / LSB, a);
        assert!(
            s.abs() <= 1.0 && c.abs() <= 1.0,
            "angle {a:#x} out of [-1, 1]"
        );
    }
    sin.report("sin, 2^25 angles");
    cos.report("cos, 2^25 angles");
    pyth.report("|sin^2 + cos^2 - 1|");
    assert!(sin.max <= BOUND + EPS && cos.max <= BOUND + EPS);
    // The module's derived bound: 2 sqrt(2) x 2 LSB + 2^-29 LSB.
    assert!(pyth.max <= 2.0 * 2f64.sqrt() * BOUND + EPS);
}

#[test]
fn fractions_of_a_turn() {
    // Against the sine of the rounded angle (the bound of sin_cos), and
    // against the exact j / n: the angle's rounding adds at most 2^-33 turn,
    // pi 2^-32 radian, which is pi / 4 LSB.
    let (mut rounded, mut exact) = (Stats::default(), Stats::default());
    for n in 1..=1024u32 {
        for j in 0..n {
            let a = turn_fraction(j, n).unwrap();
            let want = ((u128::from(j) << 32) + u128::from(n / 2)) / u128::from(n);
            assert_eq!(u128::from(a), want % (1 << 32), "{j}/{n}");
            assert_eq!(sin_cos_frac(j, n), Some(sin_cos(a)));
            let (es, ec) = errors(a, angle(a));
            rounded.add(es.max(ec), a);
            let (es, ec) = errors(a, f64::from(j) / f64::from(n));
            exact.add(es.max(ec), a);
            // Mirrored fractions are exact mirrors.
            if j > 0 {
                let m = turn_fraction(n - j, n).unwrap();
                assert_eq!(m, a.wrapping_neg(), "{j}/{n}");
                let ((s, c), (sm, cm)) = (sin_cos(a), sin_cos(m));
                assert_eq!((sm, cm), (-s, c));
            }
        }
    }
    rounded.report("j/n, n <= 1024, vs the rounded angle");
    exact.report("j/n, n <= 1024, vs j/n exactly");
    assert!(rounded.max <= BOUND + EPS);
    assert!(exact.max <= BOUND + std::f64::consts::FRAC_PI_4 + EPS);
}

#[test]
fn fractions_with_large_terms_are_correctly_rounded() {
    let mut rng = Pcg64Mcg::seed_from_u64(0x3a11);
    for _ in 0..1_000_000 {
        let den = match rng.random_range(0..3) {
            0 => rng.random_range(1..=u32::MAX),
            1 => rng.random_range(1..=65_536),
            _ => u32::MAX - rng.random_range(0..1000),
        };
        let num = rng.random::<u32>();
        let want = ((u128::from(num % den) << 32) + u128::from(den / 2)) / u128::from(den);
        assert_eq!(
            turn_fraction(num, den).map(u128::from),
            Some(want % (1 << 32)),
            "{num}/{den}"
        );
    }
    assert_eq!(turn_fraction(3, 0), None);
    assert_eq!(sin_cos_frac(3, 0), None);
}

#[test]
fn symmetry_is_exact_everywhere_on_the_grid() {
    let mut a = 0u32;
    for k in 0..(1u32 << 22) {
        a = (k << 10) ^ (k >> 3);
        let (s, c) = sin_cos(a);
        assert_eq!(sin_cos(a.wrapping_neg()), (-s, c), "{a:#x}");
        assert_eq!(sin_cos(a.wrapping_add(QUARTER_TURN)), (c, -s), "{a:#x}");
        assert_eq!(sin_cos(QUARTER_TURN.wrapping_sub(a)), (c, s), "{a:#x}");
    }
    assert_ne!(a, 0);
}
