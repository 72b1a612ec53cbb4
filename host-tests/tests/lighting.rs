//! The core's fixed-point illumination model (`fixel::light`) against the
//! `f64` oracle (`oracle3d::ViewLights`).
//!
//! Every input is a fixed-point value first and the oracle gets its exact
//! `f64` value (the view matrix's entries, the lights, the material, the
//! `I2F30` normal and the `I32F32` point), so input quantization is not
//! counted. The error is that of the returned "8.8" value against
//! `clamp(I, 0, 1) * 255 * 256` in `f64`, in units of 8.8 (1/256 of an 8-bit
//! step).
//!
//! Bound: `0.51 + 2.3 k` units for `k` lights (at least one counted), as
//! derived in `fixel::light`'s docs: 0.5 for the final rounding; per light
//! 2.1 for the specular power's slope (at most `n 256^(1/n) <= 1030` where
//! its term is below 1) times the error of `cos(psi)` (`34 * 2^-30` from
//! the unit vectors' 3 LSB), 0.09 for the diffuse term and below 0.05 for
//! the products, the power's rounding and `f_att`.

use fixel::camera::look_at;
use fixel::fixed::types::{I16F16, I32F32};
use fixel::geom::Affine;
use fixel::light::{self, LightError, Lights, MAX_EXPONENT};
use fixel::num::normalize;
use fixel_host_tests::oracle3d::{self as oracle, ViewLights};
use glam::{DMat4, DVec3, DVec4};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// Max error of the 8.8 result with `k` lights, units of 1/256 of an 8-bit
/// step (see the file's docs).
fn bound(k: usize) -> f64 {
    0.51 + 2.3 * k.max(1) as f64
}

/// Light capacity of the tests.
const L: usize = 4;

#[path = "common/stats.rs"]
mod stats;

use stats::Stats;

fn fx16(x: f64) -> I16F16 {
    I16F16::from_num(x)
}

fn fx32(x: f64) -> I32F32 {
    I32F32::from_num(x)
}

fn f16(c: [I16F16; 3]) -> DVec3 {
    DVec3::new(c[0].to_num(), c[1].to_num(), c[2].to_num())
}

fn f32v(c: [I32F32; 3]) -> DVec3 {
    DVec3::new(c[0].to_num(), c[1].to_num(), c[2].to_num())
}

/// The view transform as an `f64` matrix, exactly.
fn mat(view: &Affine) -> DMat4 {
    let r = view.rows();
    let col =
        |j: usize, w: f64| DVec4::new(r[0][j].to_num(), r[1][j].to_num(), r[2][j].to_num(), w);
    DMat4::from_cols(col(0, 0.0), col(1, 0.0), col(2, 0.0), col(3, 1.0))
}

fn to_oracle_light(l: &light::Light) -> oracle::Light {
    match *l {
        light::Light::Directional { direction, color } => oracle::Light::Directional {
            direction: f32v(direction),
            color: f16(color),
        },
        light::Light::Point {
            position,
            color,
            attenuation,
        } => oracle::Light::Point {
            position: f32v(position),
            color: f16(color),
            attenuation: attenuation.map(|c| c.to_num()),
        },
    }
}

fn to_oracle_material(m: &light::Material) -> oracle::Material {
    oracle::Material {
        ka: m.ka.to_num(),
        kd: m.kd.to_num(),
        ks: m.ks.to_num(),
        n: m.n,
        ambient_color: f16(m.ambient_color),
        diffuse_color: f16(m.diffuse_color),
        specular_color: f16(m.specular_color),
        alpha: f64::from(m.alpha) / 255.0,
    }
}

/// A scene: fixed-point lights and their oracle.
struct Scene {
    lights: Lights<L>,
    /// The error bound for these lights.
    bound: f64,
    oracle: ViewLights,
    /// View-space positions of the point lights and `V_l` of the
    /// directional ones (`f64`), to aim normals at highlights.
    to_lights: Vec<(bool, DVec3)>,
}

impl Scene {
    fn new(
        ambient: [I16F16; 3],
        lights: &[light::Light],
        viewer: light::Viewer,
        view: Affine,
    ) -> Self {
        let fixed = Lights::<L>::new(ambient, lights, viewer, &view).expect("valid lights");
        let ol: Vec<oracle::Light> = lights.iter().map(to_oracle_light).collect();
        let ov = match viewer {
            light::Viewer::Local => oracle::Viewer::Local,
            light::Viewer::Infinite => oracle::Viewer::Infinite,
        };
        let m = mat(&view);
        let to_lights = ol
            .iter()
            .map(|l| match *l {
                oracle::Light::Directional { direction, .. } => {
                    (false, (-m.transform_vector3(direction)).normalize())
                }
                oracle::Light::Point { position, .. } => (true, m.transform_point3(position)),
            })
            .collect();
        Self {
            bound: bound(lights.len()),
            lights: fixed,
            oracle: ViewLights::new(f16(ambient), &ol, ov, m),
            to_lights,
        }
    }

    /// The error of one evaluation per channel, in units of 8.8.
    fn errors(&self, m: &light::Material, n: [i32; 3], p: [i64; 3]) -> ([f64; 3], [u16; 3], DVec3) {
        let shader = self.lights.shader(m).expect("valid material");
        let got = shader.intensity(n, p);
        let nf = DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64) / (1u64 << 30) as f64;
        let pf = DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) / (1u64 << 32) as f64;
        let want = self.oracle.intensity(&to_oracle_material(m), nf, pf) * 255.0 * 256.0;
        let e = [0, 1, 2].map(|c| (f64::from(got[c]) - want[c]).abs());
        (e, got, want)
    }
}

fn random_color(rng: &mut Pcg64Mcg) -> [I16F16; 3] {
    let scale = match rng.random_range(0..8) {
        0 => 16.0,
        1 => 255.0,
        2 => 0.0,
        _ => 1.5,
    };
    [(); 3].map(|_| fx16(rng.random::<f64>() * scale))
}

fn random_unit(rng: &mut Pcg64Mcg) -> DVec3 {
    loop {
        let v = DVec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let l = v.length();
        if l > 0.1 && l <= 1.0 {
            return v / l;
        }
    }
}

fn random_vec32(rng: &mut Pcg64Mcg, r: f64) -> [I32F32; 3] {
    [(); 3].map(|_| fx32(rng.random_range(-r..r)))
}

fn random_light(rng: &mut Pcg64Mcg) -> light::Light {
    if rng.random::<bool>() {
        let mut d = random_vec32(rng, 4.0);
        if d == [I32F32::ZERO; 3] {
            d[2] = I32F32::ONE;
        }
        light::Light::Directional {
            direction: d,
            color: random_color(rng),
        }
    } else {
        let (r, att) = match rng.random_range(0..6) {
            // Far lights (up to 2^29 units) with tiny linear attenuation.
            0 => ((1u64 << 29) as f64, [0.0, rng.random::<f64>() * 2e-4, 0.0]),
            1 => (20.0, [0.0; 3]),
            2 => (20.0, [rng.random::<f64>() * 4.0, 0.0, 0.0]),
            3 => (20.0, [0.0, 0.0, rng.random::<f64>() * 2.0]),
            _ => (
                20.0,
                [
                    rng.random::<f64>() * 2.0,
                    rng.random::<f64>(),
                    rng.random::<f64>() * 0.3,
                ],
            ),
        };
        light::Light::Point {
            position: random_vec32(rng, r),
            color: random_color(rng),
            attenuation: att.map(fx16),
        }
    }
}

const EXPONENTS: [u32; 12] = [0, 1, 2, 3, 7, 32, 100, 255, 1000, 1023, 1024, 1];

fn random_material(rng: &mut Pcg64Mcg) -> light::Material {
    let unit = |rng: &mut Pcg64Mcg| fx16(rng.random::<f64>());
    let u3 = |rng: &mut Pcg64Mcg| [(); 3].map(|_| fx16(rng.random::<f64>()));
    let ks = if rng.random_range(0..6) == 0 {
        I16F16::ZERO
    } else {
        unit(rng)
    };
    light::Material {
        ka: unit(rng) / 4,
        kd: unit(rng),
        ks,
        n: EXPONENTS[rng.random_range(0..EXPONENTS.len())],
        ambient_color: u3(rng),
        diffuse_color: u3(rng),
        specular_color: u3(rng),
        alpha: rng.random(),
    }
}

fn random_view(rng: &mut Pcg64Mcg) -> Affine {
    if rng.random_range(0..4) == 0 {
        return Affine::IDENTITY;
    }
    loop {
        let eye = random_vec32(rng, 10.0);
        let target = random_vec32(rng, 2.0);
        let up = random_vec32(rng, 1.0);
        if let Ok(v) = look_at(eye, target, up) {
            return v;
        }
    }
}

/// An `I2F30` unit normal from an `f64` direction, as the pipeline makes one.
fn unit_normal(v: DVec3) -> [i32; 3] {
    let v = v.normalize();
    normalize([v.x, v.y, v.z].map(fx16))
        .or_else(|| normalize([I16F16::ZERO, I16F16::ZERO, I16F16::ONE]))
        .expect("nonzero")
        .map(|c| c.to_bits())
}

#[test]
fn random_scenes_match_the_oracle() {
    let mut rng = Pcg64Mcg::seed_from_u64(0x119_4700);
    let mut all = Stats::default();
    let mut by_n: Vec<(u32, Stats)> = [1, 2, 32, 1000, 1024]
        .iter()
        .map(|&n| (n, Stats::default()))
        .collect();
    let mut evals = 0u64;
    for scene_no in 0..1500 {
        let count = rng.random_range(0..=L);
        let lights: Vec<light::Light> = (0..count).map(|_| random_light(&mut rng)).collect();
        let viewer = if rng.random::<bool>() {
            light::Viewer::Local
        } else {
            light::Viewer::Infinite
        };
        let scene = Scene::new(
            random_color(&mut rng).map(|c| c / 4),
            &lights,
            viewer,
            random_view(&mut rng),
        );
        for _ in 0..4 {
            let m = random_material(&mut rng);
            for _ in 0..25 {
                // A view-space point in front of the eye, within 20 units.
                let p = DVec3::new(
                    rng.random_range(-8.0..8.0),
                    rng.random_range(-8.0..8.0),
                    rng.random_range(-20.0..-0.5),
                );
                let p = [p.x, p.y, p.z].map(|c| fx32(c).to_bits());
                let pf = DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) / (1u64 << 32) as f64;
                // Half the normals aim near a highlight: the half vector of
                // some light and the eye, slightly perturbed.
                let nd = if !scene.to_lights.is_empty() && rng.random::<bool>() {
                    let (point, v) = scene.to_lights[rng.random_range(0..scene.to_lights.len())];
                    let vl = if point {
                        (v - pf).normalize_or_zero()
                    } else {
                        v
                    };
                    let ve = match viewer {
                        light::Viewer::Local => (-pf).normalize(),
                        light::Viewer::Infinite => DVec3::Z,
                    };
                    let h = (vl + ve).normalize_or_zero();
                    let spread = [0.0, 1e-3, 1e-2, 0.1][rng.random_range(0..4)];
                    h + random_unit(&mut rng) * spread
                } else {
                    random_unit(&mut rng)
                };
                if nd.length() < 1e-6 {
                    continue;
                }
                let n = unit_normal(nd);
                let (e, got, want) = scene.errors(&m, n, p);
                evals += 1;
                for (c, &e) in e.iter().enumerate() {
                    let what = || {
                        format!(
                            "scene {scene_no}, n = {}, channel {c}: got {got:?}, want {want:?}",
                            m.n
                        )
                    };
                    all.add(e, what);
                    if let Some((_, s)) = by_n.iter_mut().find(|(k, _)| *k == m.n) {
                        s.add(e, what);
                    }
                    assert!(e <= scene.bound, "{}: error {e}", what());
                }
            }
        }
    }
    all.print(&format!("lighting, {evals} evaluations"), "units of 8.8");
    for (n, s) in &by_n {
        s.print(&format!("  n = {n}"), "units of 8.8");
        assert!(s.n > 5_000, "n = {n}: only {} values", s.n);
    }
    assert!(evals >= 100_000);
}

fn white(kd: f64, ks: f64, n: u32) -> light::Material {
    light::Material {
        ka: I16F16::ZERO,
        kd: fx16(kd),
        ks: fx16(ks),
        n,
        ambient_color: [I16F16::ONE; 3],
        diffuse_color: [I16F16::ONE; 3],
        specular_color: [I16F16::ONE; 3],
        alpha: 255,
    }
}

fn point(position: [f64; 3], color: f64, attenuation: [f64; 3]) -> light::Light {
    light::Light::Point {
        position: position.map(fx32),
        color: [fx16(color); 3],
        attenuation: attenuation.map(fx16),
    }
}

fn raw_point(p: [f64; 3]) -> [i64; 3] {
    p.map(|c| fx32(c).to_bits())
}

/// Asserts one evaluation against the oracle and returns the result.
fn check(scene: &Scene, m: &light::Material, n: [i32; 3], p: [i64; 3]) -> [u16; 3] {
    let (e, got, want) = scene.errors(m, n, p);
    for e in e {
        assert!(e <= scene.bound, "got {got:?}, want {want:?}");
    }
    got
}

#[test]
fn edge_cases() {
    let up = [0, 0, 1 << 30];
    let id = Affine::IDENTITY;
    let zero = [I16F16::ZERO; 3];
    let local = light::Viewer::Local;
    // A point light exactly at p adds nothing.
    let s = Scene::new(zero, &[point([1.0, 2.0, -3.0], 1.0, [0.0; 3])], local, id);
    assert_eq!(
        check(&s, &white(1.0, 1.0, 1), up, raw_point([1.0, 2.0, -3.0])),
        [0; 3]
    );
    // A local viewer at p: no specular for n >= 1, cos(psi)^0 = 1 for n = 0
    // (as the oracle's 0^0); the diffuse term stays.
    let s = Scene::new(zero, &[point([0.0, 0.0, 1.0], 1.0, [0.0; 3])], local, id);
    assert_eq!(check(&s, &white(0.5, 0.25, 8), up, [0; 3]), [32640; 3]);
    assert_eq!(check(&s, &white(0.5, 0.25, 0), up, [0; 3]), [48960; 3]);
    // Zero attenuation coefficients: f_att = 1, even far away.
    let s = Scene::new(zero, &[point([0.0, 0.0, 1e9], 1.0, [0.0; 3])], local, id);
    assert_eq!(check(&s, &white(1.0, 0.0, 1), up, [0; 3]), [65280; 3]);
    // Huge attenuation: nothing visible, and the oracle agrees.
    let s = Scene::new(
        zero,
        &[point([0.0, 0.0, 1e3], 255.0, [30000.0, 30000.0, 30000.0])],
        local,
        id,
    );
    assert_eq!(check(&s, &white(1.0, 1.0, 1), up, [0; 3]), [0; 3]);
    // Distances near 2^31 with the finest coefficient: d = 2^31 - 1,
    // c2 = 2^-16 gives f_att = 2^16 / d, about 1 / 32768; color 255 -> 0.0078.
    let far = (1u64 << 31) as f64 - 1.0;
    let s = Scene::new(
        zero,
        &[point([0.0, 0.0, far], 255.0, [0.0, 1.0 / 65536.0, 0.0])],
        local,
        id,
    );
    let got = check(&s, &white(1.0, 0.0, 1), up, raw_point([0.0, 0.0, -far]));
    assert!(got[0] > 0, "{got:?}");
    // Saturation: bright lights clamp to 1 per channel.
    let s = Scene::new(
        [fx16(200.0); 3],
        &[point([0.0, 0.0, 1.0], 200.0, [1.0, 0.0, 0.0])],
        local,
        id,
    );
    let mut m = white(1.0, 1.0, 32);
    m.ka = I16F16::ONE;
    assert_eq!(check(&s, &m, up, [0; 3]), [65280; 3]);
    // L lights at capacity: four lights of 1/4 each add up to 1.
    let sun = light::Light::Directional {
        direction: [0.0, 0.0, -1.0].map(fx32),
        color: [fx16(0.25); 3],
    };
    let s = Scene::new(zero, &[sun; L], light::Viewer::Infinite, id);
    assert_eq!(check(&s, &white(1.0, 0.0, 1), up, [0; 3]), [65280; 3]);
    assert_eq!(
        Lights::<L>::new(zero, &[sun; L + 1], local, &id),
        Err(LightError::TooManyLights)
    );
    // A direction of one LSB keeps its angle under a rotating view (moved
    // exactly, then normalized).
    let view = look_at(
        [1.0, 2.0, 3.0].map(fx32),
        [0.0; 3].map(fx32),
        [0.0, 1.0, 0.0].map(fx32),
    )
    .expect("camera");
    let tiny = light::Light::Directional {
        direction: [I32F32::DELTA, -I32F32::DELTA, I32F32::ZERO],
        color: [I16F16::ONE; 3],
    };
    let s = Scene::new(zero, &[tiny], light::Viewer::Infinite, view);
    let m = white(1.0, 0.5, 64);
    for nd in [DVec3::X, DVec3::Y, DVec3::Z, DVec3::new(0.3, -0.5, 0.8)] {
        check(&s, &m, unit_normal(nd), [0; 3]);
    }
    // Zero direction, also after a view transform.
    let dark = light::Light::Directional {
        direction: [I32F32::ZERO; 3],
        color: [I16F16::ONE; 3],
    };
    assert_eq!(
        Lights::<L>::new(zero, &[dark], local, &id),
        Err(LightError::ZeroDirection)
    );
    // The exponent limit.
    let s = Scene::new(zero, &[sun], local, id);
    assert!(s.lights.shader(&white(1.0, 1.0, MAX_EXPONENT)).is_ok());
    assert_eq!(
        s.lights.shader(&white(1.0, 1.0, MAX_EXPONENT + 1)).err(),
        Some(LightError::ExponentTooLarge)
    );
    assert_eq!(
        format!("{}", LightError::TooManyLights),
        "more lights than the capacity"
    );
}

#[test]
fn exponents_near_the_highlight() {
    // The specular power where it is steepest: V_r within a few 2^-10 of
    // V_e, every exponent from 1 to 1024, one light of color 1.
    let mut rng = Pcg64Mcg::seed_from_u64(0x119_4701);
    let mut st = Stats::default();
    for n in 1..=MAX_EXPONENT {
        let sun = light::Light::Directional {
            direction: random_vec32(&mut rng, 1.0),
            color: [I16F16::ONE; 3],
        };
        if let light::Light::Directional { direction, .. } = sun {
            if direction == [I32F32::ZERO; 3] {
                continue;
            }
        }
        let viewer = if n % 2 == 0 {
            light::Viewer::Local
        } else {
            light::Viewer::Infinite
        };
        let s = Scene::new([I16F16::ZERO; 3], &[sun], viewer, Affine::IDENTITY);
        let m = white(0.0, 1.0, n);
        for _ in 0..40 {
            let pf = DVec3::new(
                rng.random_range(-4.0..4.0),
                rng.random_range(-4.0..4.0),
                rng.random_range(-8.0..-1.0),
            );
            let p = [pf.x, pf.y, pf.z].map(|c| fx32(c).to_bits());
            let pf = DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) / (1u64 << 32) as f64;
            let ve = match viewer {
                light::Viewer::Local => (-pf).normalize(),
                light::Viewer::Infinite => DVec3::Z,
            };
            let h = (s.to_lights[0].1 + ve).normalize_or_zero();
            let nd = h + random_unit(&mut rng) * rng.random_range(0.0..0.05);
            if nd.length() < 1e-6 {
                continue;
            }
            let (e, got, want) = s.errors(&m, unit_normal(nd), p);
            for e in e {
                st.add(e, || format!("n = {n}: got {got:?}, want {want:?}"));
                assert!(e <= s.bound, "n = {n}: got {got:?}, want {want:?}");
            }
        }
    }
    st.print("specular near the highlight, n = 1..=1024", "units of 8.8");
}
