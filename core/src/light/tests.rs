//! Exact cases of the model (no floating point in the core: the
//! comparisons with the `f64` oracle live in the host tests).

use fixed::types::{I16F16, I32F32};

use super::*;
use crate::geom::Affine;

const ONE: I16F16 = I16F16::ONE;
const ZERO: I16F16 = I16F16::ZERO;

fn v(x: i32, y: i32, z: i32) -> [I32F32; 3] {
    [x, y, z].map(I32F32::from_num)
}

#[cfg(feature = "lighting")]
fn raw(x: i32, y: i32, z: i32) -> [i64; 3] {
    v(x, y, z).map(I32F32::to_bits)
}

fn white(kd: I16F16, ks: I16F16, n: u32) -> Material {
    Material {
        ka: ZERO,
        kd,
        ks,
        n,
        ambient_color: [ONE; 3],
        diffuse_color: [ONE; 3],
        specular_color: [ONE; 3],
        alpha: 200,
    }
}

#[cfg(feature = "lighting")]
fn sun(direction: [I32F32; 3]) -> Light {
    Light::Directional {
        direction,
        color: [ONE; 3],
    }
}

const UP: [i32; 3] = [0, 0, 1 << 30];

#[test]
fn ambient_only() {
    let half = I16F16::from_num(1) / 2;
    let lights =
        Lights::<1>::new([ONE, half, ZERO], &[], Viewer::Local, &Affine::IDENTITY).unwrap();
    let mut m = white(ZERO, ZERO, 1);
    m.ka = ONE;
    let s = lights.shader(&m).unwrap();
    assert!(!s.needs_position());
    assert_eq!(s.alpha(), 200);
    assert_eq!(
        s.intensity(UP, [1 << 32, 2 << 32, 3 << 32]),
        [65280, 32640, 0]
    );
    assert_eq!(
        s.intensity_with::<false, false, false>(UP, [0; 3]),
        [65280, 32640, 0]
    );
    assert!(!s.has_specular() && !s.has_point_lights() && s.is_local());
    assert_eq!(s.gouraud_bound(&[UP, [0; 3], [1 << 31; 3]]), Some(1));
}

#[cfg(feature = "lighting")]
#[test]
fn diffuse_and_specular_facing() {
    // Light from +z, normal +z, infinite viewer: cos(alpha) = cos(psi) = 1,
    // I = kd + ks = 1/4 + 1/2.
    let lights = Lights::<1>::new(
        [ZERO; 3],
        &[sun(v(0, 0, -1))],
        Viewer::Infinite,
        &Affine::IDENTITY,
    )
    .unwrap();
    let m = white(ONE / 4, ONE / 2, 1024);
    let s = lights.shader(&m).unwrap();
    assert!(!s.needs_position());
    assert_eq!(s.intensity(UP, [0; 3]), [48960; 3]);
    // Light from behind: nothing, also no specular.
    let lights = Lights::<1>::new(
        [ZERO; 3],
        &[sun(v(0, 0, 1))],
        Viewer::Infinite,
        &Affine::IDENTITY,
    )
    .unwrap();
    assert_eq!(lights.shader(&m).unwrap().intensity(UP, [0; 3]), [0; 3]);
}

#[cfg(feature = "lighting")]
#[test]
fn point_light_at_the_point_adds_nothing() {
    let l = Light::Point {
        position: v(1, 2, 3),
        color: [ONE; 3],
        attenuation: [ZERO; 3],
    };
    let lights = Lights::<1>::new([ZERO; 3], &[l], Viewer::Local, &Affine::IDENTITY).unwrap();
    let s = lights.shader(&white(ONE, ONE, 1)).unwrap();
    assert!(s.needs_position());
    assert_eq!(s.intensity(UP, raw(1, 2, 3)), [0; 3]);
    // One unit above the point, f_att = 1 (zero denominator): full diffuse.
    // The local viewer at p = (1, 2, 2) sees cos(psi) = V_r . V_e < 1.
    let s = lights.shader(&white(ONE, ZERO, 1)).unwrap();
    assert_eq!(s.intensity(UP, raw(1, 2, 2)), [65280; 3]);
}

#[cfg(feature = "lighting")]
#[test]
fn attenuation_quarter() {
    // c = (0, 0, 1) at d = 2: f_att = 1/4.
    let l = Light::Point {
        position: v(0, 0, 2),
        color: [ONE; 3],
        attenuation: [ZERO, ZERO, ONE],
    };
    let lights = Lights::<1>::new([ZERO; 3], &[l], Viewer::Infinite, &Affine::IDENTITY).unwrap();
    let s = lights.shader(&white(ONE, ZERO, 1)).unwrap();
    assert_eq!(s.intensity(UP, [0; 3]), [16320; 3]);
    // Constant attenuation c1 = 2: 1/2.
    let l = Light::Point {
        position: v(0, 0, 2),
        color: [ONE; 3],
        attenuation: [ONE * 2, ZERO, ZERO],
    };
    let lights = Lights::<1>::new([ZERO; 3], &[l], Viewer::Infinite, &Affine::IDENTITY).unwrap();
    let s = lights.shader(&white(ONE, ZERO, 1)).unwrap();
    assert_eq!(s.intensity(UP, [0; 3]), [32640; 3]);
}

#[cfg(feature = "lighting")]
#[test]
fn saturation_and_exponent_zero() {
    let bright = Light::Directional {
        direction: v(0, 0, -1),
        color: [I16F16::from_num(200); 3],
    };
    let lights = Lights::<2>::new(
        [ONE * 255; 3],
        &[bright, bright],
        Viewer::Infinite,
        &Affine::IDENTITY,
    )
    .unwrap();
    let mut m = white(ONE, ONE, 0);
    m.ka = ONE;
    assert_eq!(lights.shader(&m).unwrap().intensity(UP, [0; 3]), [65280; 3]);
    // n = 0: cos(psi)^0 = 1 even where cos(psi) = 0 (grazing, cos(alpha) > 0).
    let lights = Lights::<1>::new(
        [ZERO; 3],
        &[sun(v(-1, 0, -1))],
        Viewer::Infinite,
        &Affine::IDENTITY,
    )
    .unwrap();
    let spec = lights.shader(&white(ZERO, ONE / 2, 0)).unwrap();
    assert_eq!(spec.intensity([1 << 30, 0, 0], [0; 3]), [32640; 3]);
}

#[cfg(feature = "lighting")]
#[test]
fn errors() {
    let lights = Lights::<1>::new(
        [ZERO; 3],
        &[sun(v(0, 0, -1))],
        Viewer::Local,
        &Affine::IDENTITY,
    )
    .unwrap();
    assert_eq!(lights.len(), 1);
    assert_eq!(
        Lights::<1>::new(
            [ZERO; 3],
            &[sun(v(0, 0, -1)); 2],
            Viewer::Local,
            &Affine::IDENTITY
        ),
        Err(LightError::TooManyLights)
    );
    assert_eq!(
        Lights::<1>::new(
            [ZERO; 3],
            &[sun(v(0, 0, 0))],
            Viewer::Local,
            &Affine::IDENTITY
        ),
        Err(LightError::ZeroDirection)
    );
    assert_eq!(
        Lights::<1>::new([-ONE; 3], &[], Viewer::Local, &Affine::IDENTITY),
        Err(LightError::OutOfRange)
    );
    assert_eq!(
        Lights::<1>::new([ONE * 256; 3], &[], Viewer::Local, &Affine::IDENTITY),
        Err(LightError::OutOfRange)
    );
    let mut m = white(ONE, ONE, MAX_EXPONENT);
    assert!(lights.shader(&m).is_ok());
    m.n = MAX_EXPONENT + 1;
    assert_eq!(lights.shader(&m), Err(LightError::ExponentTooLarge));
    m.n = 1;
    m.kd = ONE + I16F16::DELTA;
    assert_eq!(lights.shader(&m), Err(LightError::OutOfRange));
    m.kd = ONE;
    m.specular_color[2] = -I16F16::DELTA;
    assert_eq!(lights.shader(&m), Err(LightError::OutOfRange));
    // A light position the view moves out of I32F32.
    let far = Affine::translation(v(i32::MAX, 0, 0));
    let l = Light::Point {
        position: v(1, 0, 0),
        color: [ONE; 3],
        attenuation: [ZERO; 3],
    };
    assert_eq!(
        Lights::<1>::new([ZERO; 3], &[l], Viewer::Local, &far),
        Err(LightError::OutOfRange)
    );
}

#[cfg(not(feature = "lighting"))]
#[test]
fn lights_need_the_lighting_feature() {
    let sun = Light::Directional {
        direction: v(0, 0, -1),
        color: [ONE; 3],
    };
    assert_eq!(
        Lights::<1>::new([ONE; 3], &[sun], Viewer::Infinite, &Affine::IDENTITY),
        Err(LightError::LightingDisabled)
    );
    // Materials are checked as with lighting.
    let lights = Lights::<1>::new([ONE; 3], &[], Viewer::Infinite, &Affine::IDENTITY).unwrap();
    assert!(lights.is_empty());
    let mut m = white(ONE, ONE, MAX_EXPONENT + 1);
    assert_eq!(lights.shader(&m), Err(LightError::ExponentTooLarge));
    m.n = 3;
    m.ka = ONE / 2;
    let s = lights.shader_tuned::<1, 257>(&m).unwrap();
    assert_eq!(s.intensity([0; 3], [0; 3]), [32640; 3]);
    assert_eq!(
        s.intensity_with::<true, false, true>(UP, [7; 3]),
        [32640; 3]
    );
    assert!(!s.needs_position());
}

#[cfg(feature = "lighting")]
mod specialized {
    //! Every valid choice of [`Shader::intensity_with`]'s flags against
    //! [`Shader::intensity`], on pseudo-random shaders and inputs.

    use super::*;
    use crate::num::normalize_raw;

    /// A 64-bit linear congruential generator (Knuth's MMIX constants),
    /// the high half of each state as output.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u32 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 32) as u32
        }

        /// Uniform in `0..n` (up to the modulo bias, irrelevant here).
        fn below(&mut self, n: u32) -> u32 {
            self.next() % n
        }

        /// An `I16F16` in [0, 1].
        fn unit(&mut self) -> I16F16 {
            I16F16::from_bits(self.below((1 << 16) + 1) as i32)
        }

        /// An `I32F32` raw value in (-2^k, 2^k) units.
        fn coord(&mut self, k: u32) -> i64 {
            let r = (i64::from(self.next()) << 32) | i64::from(self.next());
            r >> (31 - k)
        }

        fn unit_normal(&mut self) -> [i32; 3] {
            loop {
                let v = [0; 3].map(|_: i32| self.next() as i32 >> 2);
                if let Some(n) = normalize_raw(v) {
                    return n;
                }
            }
        }

        fn light(&mut self, point: bool) -> Light {
            let color = [0; 3].map(|_: i32| match self.below(4) {
                0 => ZERO,
                1 => I16F16::from_bits(self.below(255 << 16) as i32),
                _ => self.unit(),
            });
            if point {
                let c = [0; 3].map(|_: i32| match self.below(3) {
                    0 => ZERO,
                    _ => I16F16::from_bits(self.below(1 << 17) as i32),
                });
                Light::Point {
                    position: [0; 3].map(|_: i32| I32F32::from_bits(self.coord(5))),
                    color,
                    attenuation: c,
                }
            } else {
                let mut d = [0; 3].map(|_: i32| I32F32::from_bits(self.coord(2)));
                if d == [I32F32::ZERO; 3] {
                    d[2] = I32F32::ONE;
                }
                Light::Directional {
                    direction: d,
                    color,
                }
            }
        }

        fn material(&mut self, ks_zero: bool) -> Material {
            let n = match self.below(4) {
                0 => [0, 1, 2, 1023, 1024][self.below(5) as usize],
                _ => self.below(MAX_EXPONENT + 1),
            };
            let mut m = Material {
                ka: self.unit(),
                kd: self.unit(),
                ks: if ks_zero { ZERO } else { self.unit() },
                n,
                ambient_color: [0; 3].map(|_: i32| self.unit()),
                diffuse_color: [0; 3].map(|_: i32| self.unit()),
                specular_color: [0; 3].map(|_: i32| self.unit()),
                alpha: 255,
            };
            if !ks_zero && self.below(8) == 0 {
                // ks > 0 but no specular color: still no specular term.
                m.specular_color = [ZERO; 3];
            }
            m
        }
    }

    /// Checks every flag combination at `cases` inputs; returns how many
    /// evaluations compared (valid combinations) and ran (all).
    fn check<const STEPS: u32, const TABLE: usize>(
        s: &Shader<'_, 4, STEPS, TABLE>,
        rng: &mut Rng,
        cases: usize,
    ) -> usize {
        let mut compared = 0;
        for _ in 0..cases {
            let n = rng.unit_normal();
            let p = [0; 3].map(|_: i32| rng.coord(4));
            let want = s.intensity(n, p);
            let spec_ok = !s.has_specular();
            let point_ok = !s.has_point_lights();
            let local_ok = !s.is_local();
            macro_rules! flags {
                ($($sp:literal $pt:literal $lo:literal),*) => {$(
                    let got = s.intensity_with::<$sp, $pt, $lo>(n, p);
                    if ($sp || spec_ok) && ($pt || point_ok) && ($lo || local_ok) {
                        assert_eq!(got, want, "flags {} {} {}, n {n:?}, p {p:?}, {s:?}", $sp, $pt, $lo);
                        compared += 1;
                    }
                )*};
            }
            flags!(
                true true true, true true false, true false true, true false false,
                false true true, false true false, false false true, false false false
            );
        }
        compared
    }

    #[test]
    fn every_valid_flag_choice_is_exact() {
        let mut rng = Rng(0x5eed_0008);
        let mut compared = 0;
        let mut all_skips = 0;
        for _ in 0..600 {
            let points = rng.below(3) == 0;
            let count = rng.below(5) as usize;
            let lights: heapless::Vec<Light, 4> = (0..count)
                .map(|_| {
                    let point = points && rng.below(2) == 0;
                    rng.light(point)
                })
                .collect();
            let viewer = if rng.below(2) == 0 {
                Viewer::Local
            } else {
                Viewer::Infinite
            };
            let ambient = [0; 3].map(|_: i32| rng.unit());
            let lights = Lights::<4>::new(ambient, &lights, viewer, &Affine::IDENTITY).unwrap();
            let ks_zero = rng.below(2) == 0;
            let m = rng.material(ks_zero);
            let s = lights.shader(&m).unwrap();
            assert_eq!(
                s.needs_position(),
                s.has_point_lights() || (s.is_local() && s.has_specular())
            );
            if !s.has_specular() && !s.has_point_lights() && !s.is_local() {
                all_skips += 1;
            }
            compared += check(&s, &mut rng, 40);
            compared += check(&lights.shader_tuned::<2, 257>(&m).unwrap(), &mut rng, 10);
            compared += check(&lights.shader_tuned::<1, 0>(&m).unwrap(), &mut rng, 10);
        }
        // Every kind of shader came up, and most choices compared.
        assert!(all_skips > 30, "{all_skips}");
        assert!(compared > 600 * 60 * 2, "{compared}");
    }

    #[test]
    fn gouraud_bound_takes_any_input() {
        // Arbitrary integers, near-unit normals and the brightest lights:
        // no panic or overflow (debug builds check), and a bound only for
        // unit normals of directional lights with the infinite viewer.
        let mut rng = Rng(0x60_0bad);
        for i in 0..3000 {
            let bright = Light::Directional {
                direction: [0; 3].map(|_: i32| I32F32::from_bits(rng.coord(3) | 1)),
                color: [I16F16::from_bits((255 << 16) + 0xffff); 3],
            };
            let mut list: heapless::Vec<Light, 4> = heapless::Vec::new();
            for _ in 0..=rng.below(4) {
                let l = if rng.below(3) == 0 {
                    bright
                } else {
                    rng.light(i % 7 == 0)
                };
                list.push(l).unwrap();
            }
            let viewer = if i % 5 == 0 {
                Viewer::Local
            } else {
                Viewer::Infinite
            };
            let lights =
                Lights::<4>::new([ONE * 255; 3], &list, viewer, &Affine::IDENTITY).unwrap();
            let mut m = rng.material(false);
            if i % 3 == 0 {
                m = white(ONE, ONE, m.n);
            }
            let s = lights.shader(&m).unwrap();
            let centre = rng.unit_normal();
            let normals: [[i32; 3]; 3] = match i % 4 {
                0 => [0; 3].map(|_: i32| [0; 3].map(|_: i32| rng.next() as i32)),
                1 => [[i32::MIN; 3], [i32::MAX; 3], centre],
                // Close to the centre: a few LSB to 2^24 LSB away.
                _ => [0; 3].map(|_: i32| {
                    let k = rng.below(24);
                    let v = centre.map(|c| c.saturating_add((rng.next() as i32) >> (7 + k)));
                    normalize_raw(v).unwrap_or(centre)
                }),
            };
            let b = s.gouraud_bound(&normals);
            if s.has_point_lights() || s.is_local() || i % 4 < 2 {
                assert_eq!(b, None, "{normals:?}");
            } else {
                let b = b.expect("close unit normals");
                // At least the margin; the brightest light may saturate.
                assert!(b > list.len() as u32, "{b}");
            }
        }
    }

    #[test]
    fn flags_report_the_shader() {
        let l = Light::Point {
            position: v(0, 0, 3),
            color: [ONE; 3],
            attenuation: [ZERO; 3],
        };
        let lights =
            Lights::<2>::new([ZERO; 3], &[l], Viewer::Infinite, &Affine::IDENTITY).unwrap();
        let s = lights.shader(&white(ONE, ZERO, 8)).unwrap();
        assert!(s.has_point_lights() && !s.has_specular() && !s.is_local());
        // Skipping the point light leaves the ambient term (0) only.
        assert_eq!(s.intensity(UP, [0; 3]), [65280; 3]);
        assert_eq!(s.intensity_with::<false, false, false>(UP, [0; 3]), [0; 3]);
        // ks > 0 with a black specular color has no specular term.
        let mut m = white(ONE, ONE, 8);
        m.specular_color = [ZERO; 3];
        assert!(!lights.shader(&m).unwrap().has_specular());
    }

    #[test]
    fn square_roots_are_exact() {
        let mut rng = Rng(99);
        for i in 0..20_000u64 {
            let x = match i {
                0..=299 => i,
                300..=363 => 1u64 << (i - 300),
                364..=427 => (1u64 << (i - 364)) - 1,
                428 => u64::MAX,
                _ => ((u64::from(rng.next()) << 32) | u64::from(rng.next())) >> (i % 64),
            };
            assert_eq!(super::super::bound::isqrt(x), x.isqrt(), "{x}");
        }
    }
}

/// The 64-bit fit is the 128-bit one, at the ends of the range, around the
/// powers of two where the shift changes, and at random.
#[cfg(feature = "lighting")]
#[test]
fn fit_in_words_is_the_wide_fit() {
    let mut edges = [0i64, 1, -1, i64::MAX, i64::MIN, i64::MIN + 1].to_vec();
    for s in [30, 31, 32, 33, 40, 62] {
        for d in [-1, 0, 1] {
            edges.push((1i64 << s) + d);
            edges.push(-(1i64 << s) + d);
        }
    }
    let mut rng = crate::test_rng::Rng(0x243f_6a88_85a3_08d3);
    for _ in 0..20_000 {
        let mut c = || (rng.next() as i64) >> (rng.next() % 64);
        edges.push(c());
    }
    for w in edges.windows(3) {
        let v = [w[0], w[1], w[2]];
        assert_eq!(fit_i32_i64(v), fit_i32(v.map(i128::from)), "{v:?}");
    }
}
