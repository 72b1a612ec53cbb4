//! `Shader::gouraud_bound` against the `f64` model: on random triangles of
//! unit normals (spreads 0 to 40 degrees), random directional lights and
//! materials, the largest `|Phong - Gouraud|` sampled over barycentric
//! points (vertices, edges, interior) stays within the bound, and the
//! bound is tight enough to be useful.
//!
//! Phong is the unclamped model at `normalize(w0 n0 + w1 n1 + w2 n2)`,
//! Gouraud `w0 I(n0) + w1 I(n1) + w2 I(n2)`, both in `f64` from the
//! `I2F30` normals the core gets and the scene's fixed-point values, in
//! 8.8 units (65280 = intensity 1, as the bound). The core's own
//! fixed-point Phong pixel (the interpolated normal renormalized by
//! `normalize_i64`) against the interpolated fixed-point vertex
//! intensities is checked against the same bound, which claims to cover
//! that too.

use fixel::fixed::types::{I16F16, I32F32};
use fixel::geom::Affine;
use fixel::light::{self, Lights, Viewer};
use fixel::num::{normalize_i64, normalize_wide};
use fixel_host_tests::oracle3d::{self as oracle, ViewLights};
use glam::{DMat4, DVec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// Light capacity.
const L: usize = 4;

/// 8.8 units of intensity 1.
const UNIT: f64 = 65280.0;

fn fx16(x: f64) -> I16F16 {
    I16F16::from_num(x)
}

fn f16(c: [I16F16; 3]) -> DVec3 {
    DVec3::new(c[0].to_num(), c[1].to_num(), c[2].to_num())
}

fn f32v(c: [I32F32; 3]) -> DVec3 {
    DVec3::new(c[0].to_num(), c[1].to_num(), c[2].to_num())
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

/// A unit vector at angle `angle` (radians) from the unit `c`, in a random
/// direction around it.
fn tilt(rng: &mut Pcg64Mcg, c: DVec3, angle: f64) -> DVec3 {
    let u = loop {
        let r = random_unit(rng);
        let u = r - c * r.dot(c);
        if u.length() > 0.1 {
            break u.normalize();
        }
    };
    (c * angle.cos() + u * angle.sin()).normalize()
}

/// `v` rotated by `angle` about the unit `axis` (Rodrigues).
fn rotate(v: DVec3, axis: DVec3, angle: f64) -> DVec3 {
    v * angle.cos() + axis.cross(v) * angle.sin() + axis * axis.dot(v) * (1.0 - angle.cos())
}

/// The `I2F30` unit normal the pipeline would make of `v`: normalized from
/// a wide integer vector (3 LSB per component).
fn i2f30(v: DVec3) -> [i32; 3] {
    let s = (1u64 << 40) as f64;
    normalize_wide([v.x, v.y, v.z].map(|c| (c * s).round() as i128)).expect("nonzero")
}

fn f64n(n: [i32; 3]) -> DVec3 {
    DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64) / (1u64 << 30) as f64
}

/// Three unit normals within `spread` (radians) of each other: each within
/// `spread / 2` of a random centre.
fn triangle(rng: &mut Pcg64Mcg, centre: DVec3, spread: f64) -> [DVec3; 3] {
    [(); 3].map(|_| {
        let a = rng.random_range(0.0..=spread / 2.0);
        tilt(rng, centre, a)
    })
}

/// A directional light of direction `-to_light` (fixed point) and color
/// channels up to `max_color`.
fn light(rng: &mut Pcg64Mcg, to_light: DVec3, max_color: f64) -> light::Light {
    let d = -to_light * 3.0;
    light::Light::Directional {
        direction: [d.x, d.y, d.z].map(I32F32::from_num),
        color: [(); 3].map(|_| fx16(rng.random::<f64>() * max_color)),
    }
}

const EXPONENTS: [u32; 10] = [1, 2, 5, 16, 50, 128, 256, 600, 1000, 1024];

fn material(rng: &mut Pcg64Mcg, ks_zero: bool) -> light::Material {
    let unit = |rng: &mut Pcg64Mcg| fx16(rng.random::<f64>());
    let u3 = |rng: &mut Pcg64Mcg| [(); 3].map(|_| fx16(rng.random::<f64>()));
    light::Material {
        ka: unit(rng) / 4,
        kd: unit(rng),
        ks: if ks_zero { I16F16::ZERO } else { unit(rng) },
        n: if rng.random_range(0..3) == 0 {
            rng.random_range(1..=1024)
        } else {
            EXPONENTS[rng.random_range(0..EXPONENTS.len())]
        },
        ambient_color: u3(rng),
        diffuse_color: u3(rng),
        specular_color: u3(rng),
        alpha: 255,
    }
}

/// Barycentric sample points: the vertices, points on each edge, and
/// random interior points.
fn weights(rng: &mut Pcg64Mcg) -> Vec<[f64; 3]> {
    let mut w = vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    w.push([1.0 / 3.0; 3]);
    for t in [0.5, 0.25, 0.75] {
        w.push([t, 1.0 - t, 0.0]);
        w.push([0.0, t, 1.0 - t]);
        w.push([1.0 - t, 0.0, t]);
    }
    for _ in 0..16 {
        let (a, b): (f64, f64) = (rng.random(), rng.random());
        let (a, b) = if a + b > 1.0 {
            (1.0 - a, 1.0 - b)
        } else {
            (a, b)
        };
        w.push([a, b, 1.0 - a - b]);
    }
    w
}

/// One scene: the fixed-point lights and the oracle built from the same
/// values.
struct Scene {
    lights: Lights<L>,
    oracle: ViewLights,
}

impl Scene {
    fn new(ambient: [I16F16; 3], lights: &[light::Light]) -> Self {
        let ol: Vec<oracle::Light> = lights
            .iter()
            .map(|l| match *l {
                light::Light::Directional { direction, color } => oracle::Light::Directional {
                    direction: f32v(direction),
                    color: f16(color),
                },
                light::Light::Point { .. } => unreachable!("directional lights only"),
            })
            .collect();
        Self {
            lights: Lights::new(ambient, lights, Viewer::Infinite, &Affine::IDENTITY)
                .expect("valid lights"),
            oracle: ViewLights::new(f16(ambient), &ol, oracle::Viewer::Infinite, DMat4::IDENTITY),
        }
    }
}

/// What one triangle measured: the bound, the largest `f64` difference
/// and the largest fixed-point difference, in 8.8 units.
struct Measure {
    bound: Option<u32>,
    f64_max: f64,
    fixed_max: f64,
}

fn measure(scene: &Scene, m: &light::Material, normals: [DVec3; 3], rng: &mut Pcg64Mcg) -> Measure {
    let shader = scene.lights.shader(m).expect("valid material");
    let om = to_oracle_material(m);
    let n = normals.map(i2f30);
    let bound = shader.gouraud_bound(&n);
    let nf = n.map(f64n);
    let vert = nf.map(|v| scene.oracle.intensity_unclamped(&om, v, DVec3::ZERO));
    let fixed_vert = n.map(|v| shader.intensity(v, [0; 3]));
    let mut f64_max = 0.0f64;
    let mut fixed_max = 0.0f64;
    for w in weights(rng) {
        let mix = nf[0] * w[0] + nf[1] * w[1] + nf[2] * w[2];
        let phong = scene
            .oracle
            .intensity_unclamped(&om, mix.normalize(), DVec3::ZERO);
        let gouraud = vert[0] * w[0] + vert[1] * w[1] + vert[2] * w[2];
        f64_max = f64_max.max(((phong - gouraud) * UNIT).abs().max_element());
        // And clamped, as the contract shades: Gouraud clamps at the
        // vertices.
        let one = DVec3::ONE;
        let clamped_g = vert[0].min(one) * w[0] + vert[1].min(one) * w[1] + vert[2].min(one) * w[2];
        f64_max = f64_max.max(((phong.min(one) - clamped_g) * UNIT).abs().max_element());
        // The fixed-point sides: the pixel's normal interpolated (in f64,
        // rounded to I2F30 scale x 2^10) and renormalized by the core.
        let s = (1u64 << 10) as f64;
        let wide = [0, 1, 2].map(|k| {
            ((n[0][k] as f64 * w[0] + n[1][k] as f64 * w[1] + n[2][k] as f64 * w[2]) * s).round()
                as i64
        });
        let pixel = shader.intensity(normalize_i64(wide).expect("nonzero"), [0; 3]);
        for c in 0..3 {
            let g: f64 = (0..3).map(|i| w[i] * f64::from(fixed_vert[i][c])).sum();
            fixed_max = fixed_max.max((f64::from(pixel[c]) - g).abs());
        }
    }
    Measure {
        bound,
        f64_max,
        fixed_max,
    }
}

#[test]
fn the_bound_holds_on_random_triangles() {
    let mut rng = Pcg64Mcg::seed_from_u64(0x8_6047_0000);
    let mut some = 0;
    let mut none = 0;
    let mut ratio_max = 0.0f64;
    let mut fixed_ratio_max = 0.0f64;
    // Bounds (units) by spread bucket of 10 degrees, for the report.
    let mut by_spread: Vec<Vec<f64>> = vec![Vec::new(); 4];
    let mut worst = String::new();
    for t in 0..6000 {
        let k = rng.random_range(1..=L);
        let max_color = if rng.random_range(0..4) == 0 {
            4.0
        } else {
            1.0
        };
        let lights: Vec<light::Light> = (0..k)
            .map(|_| {
                let d = random_unit(&mut rng);
                light(&mut rng, d, max_color)
            })
            .collect();
        let ambient = [(); 3].map(|_| fx16(rng.random::<f64>()));
        let scene = Scene::new(ambient, &lights);
        let ks_zero = rng.random_range(0..3) == 0;
        let m = material(&mut rng, ks_zero);
        let spread = (t % 41) as f64 * (40.0 / 40.0);
        let centre = random_unit(&mut rng);
        let normals = triangle(&mut rng, centre, spread.to_radians());
        let r = measure(&scene, &m, normals, &mut rng);
        let Some(b) = r.bound else {
            none += 1;
            continue;
        };
        some += 1;
        let b = f64::from(b);
        assert!(
            r.f64_max <= b,
            "f64 difference {} above the bound {b}: {m:?} {lights:?} {normals:?}",
            r.f64_max
        );
        assert!(
            r.fixed_max <= b,
            "fixed-point difference {} above the bound {b}: {m:?} {lights:?} {normals:?}",
            r.fixed_max
        );
        by_spread[((spread / 10.0) as usize).min(3)].push(b);
        if r.f64_max / b > ratio_max {
            ratio_max = r.f64_max / b;
            worst = format!("spread {spread}, bound {b}, f64 {:.2}", r.f64_max);
        }
        fixed_ratio_max = fixed_ratio_max.max(r.fixed_max / b);
    }
    println!(
        "gouraud_bound: {some} triangles bounded, {none} None; max f64 difference / bound {ratio_max:.3} ({worst}), fixed-point {fixed_ratio_max:.3}"
    );
    for (i, b) in by_spread.iter_mut().enumerate() {
        b.sort_by(f64::total_cmp);
        if let (Some(lo), Some(hi)) = (b.first(), b.last()) {
            println!(
                "  spread {}-{} deg: {} bounds, min {lo}, median {}, max {hi} units",
                i * 10,
                i * 10 + 10,
                b.len(),
                b[b.len() / 2]
            );
        }
    }
    // Directional lights and the infinite viewer always bound (40 degrees
    // is within 60).
    assert_eq!(none, 0);
}

/// Diffuse-only triangles with normals within 2 degrees: below a quarter
/// of an 8-bit step (64 units) for `sum k_d O_d I_p <= 1`; and, on wider
/// triangles (10 to 20 degrees), the bound within a small factor of the
/// largest difference actually found where the lights are near the
/// triangle's normals.
#[test]
fn the_bound_is_tight_for_diffuse() {
    let mut rng = Pcg64Mcg::seed_from_u64(0x8_6047_0001);
    let mut worst: f64 = 0.0;
    let mut ratio_max: f64 = 0.0;
    let mut ratios = Vec::new();
    for t in 0..3000 {
        let k = rng.random_range(1..=L);
        let centre = random_unit(&mut rng);
        // Lights within 30 degrees of the centre (well lit, so the
        // difference is near its largest).
        let lights: Vec<light::Light> = (0..k)
            .map(|_| {
                let a = rng.random_range(0.0..30f64.to_radians());
                let d = tilt(&mut rng, centre, a);
                // k_d O_d I_p <= 1 in sum: the model stays below 1.
                light(&mut rng, d, 1.0 / k as f64)
            })
            .collect();
        let scene = Scene::new([I16F16::ZERO; 3], &lights);
        let m = material(&mut rng, true);
        let narrow = t < 2000;
        let spread = if narrow {
            rng.random_range(0.0..=2f64.to_radians())
        } else {
            rng.random_range(10f64.to_radians()..=20f64.to_radians())
        };
        let normals = triangle(&mut rng, centre, spread);
        let r = measure(&scene, &m, normals, &mut rng);
        let b = f64::from(r.bound.expect("directional lights"));
        assert!(r.f64_max <= b);
        ratio_max = ratio_max.max(r.f64_max / b);
        if narrow {
            worst = worst.max(b);
        } else {
            ratios.push(r.f64_max / (b - 1.0 - k as f64));
        }
    }
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    println!(
        "diffuse: 2 degrees, largest bound {worst:.1} units; 10-20 degrees, sampled difference / (bound - margin) median {median:.3}, min {:.3}; difference / bound max {ratio_max:.3}",
        ratios[0]
    );
    assert!(worst < 64.0, "{worst}");
    // Not loose by more than a factor 3 on the typical triangle.
    assert!(median > 1.0 / 3.0, "{median}");
}

/// Specular triangles at `n = 256` whose normals (within 1 degree of each
/// other) are 30 or more degrees from the highlight direction, turned in
/// the plane of the light and the eye (so the mirror direction is 60 or
/// more degrees from the eye): the specular term is negligible and the
/// bound stays below 16 units.
#[test]
fn the_bound_is_tight_away_from_the_highlight() {
    let mut rng = Pcg64Mcg::seed_from_u64(0x8_6047_0002);
    let v = DVec3::Z;
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        // A light in front, up to 70 degrees from the eye.
        let a = rng.random_range(0.0..70f64.to_radians());
        let l = tilt(&mut rng, v, a);
        let h = (l + v).normalize();
        let axis = {
            let a = l.cross(v);
            if a.length() < 1e-6 {
                tilt(&mut rng, v, std::f64::consts::FRAC_PI_2)
            } else {
                a.normalize()
            }
        };
        let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
        let beta = rng.random_range(30f64.to_radians()..45f64.to_radians());
        let centre = rotate(h, axis, sign * beta);
        let lights = [light(&mut rng, l, 1.0)];
        let scene = Scene::new([I16F16::ZERO; 3], &lights);
        let mut m = material(&mut rng, false);
        m.n = 256;
        let normals = triangle(&mut rng, centre, 1f64.to_radians());
        let r = measure(&scene, &m, normals, &mut rng);
        let b = f64::from(r.bound.expect("directional light"));
        assert!(r.f64_max <= b);
        worst = worst.max(b);
    }
    println!(
        "n = 256, 30+ degrees from the highlight, 1 degree spread: largest bound {worst} units"
    );
    assert!(worst < 16.0, "{worst}");
}

/// Where the bound cannot hold it says so.
#[test]
fn no_bound_for_point_lights_local_viewers_or_wide_triangles() {
    let o = I16F16::ONE;
    let sun = light::Light::Directional {
        direction: [0, 0, -1].map(I32F32::from_num),
        color: [o; 3],
    };
    let lamp = light::Light::Point {
        position: [0, 0, 5].map(I32F32::from_num),
        color: [o; 3],
        attenuation: [I16F16::ZERO; 3],
    };
    let m = light::Material {
        ka: I16F16::ZERO,
        kd: o,
        ks: o,
        n: 8,
        ambient_color: [o; 3],
        diffuse_color: [o; 3],
        specular_color: [o; 3],
        alpha: 255,
    };
    let up = i2f30(DVec3::Z);
    let near = [up; 3];
    let point =
        Lights::<L>::new([o; 3], &[sun, lamp], Viewer::Infinite, &Affine::IDENTITY).unwrap();
    assert_eq!(point.shader(&m).unwrap().gouraud_bound(&near), None);
    let local = Lights::<L>::new([o; 3], &[sun], Viewer::Local, &Affine::IDENTITY).unwrap();
    assert_eq!(local.shader(&m).unwrap().gouraud_bound(&near), None);
    let inf = Lights::<L>::new([o; 3], &[sun], Viewer::Infinite, &Affine::IDENTITY).unwrap();
    let s = inf.shader(&m).unwrap();
    let wide = [
        up,
        i2f30(rotate(DVec3::Z, DVec3::X, 61f64.to_radians())),
        up,
    ];
    assert_eq!(s.gouraud_bound(&wide), None);
    let ok = [
        up,
        i2f30(rotate(DVec3::Z, DVec3::X, 59f64.to_radians())),
        up,
    ];
    assert!(s.gouraud_bound(&ok).is_some());
    // Not unit: zero, doubled, overflowing.
    assert_eq!(s.gouraud_bound(&[[0; 3], up, up]), None);
    assert_eq!(s.gouraud_bound(&[[0, 0, i32::MAX], up, up]), None);
    assert_eq!(s.gouraud_bound(&[[i32::MIN; 3], [i32::MAX; 3], up]), None);
    // The highlight on the triangle: the whole specular term, k_s O_s I_p
    // = 1, is the bound (plus the margin and the rounding of the clamp's
    // part).
    let m = light::Material {
        kd: I16F16::ZERO,
        ..m
    };
    let b = inf.shader(&m).unwrap().gouraud_bound(&near).unwrap();
    assert!((65280..65280 + 8).contains(&b), "{b}");
}

/// The specialized evaluation against the general one on a Phong pixel
/// lit by one directional light with `k_s = 0` (host time, printed for the
/// report; the outputs are equal).
#[test]
fn specialized_evaluation_time() {
    use std::hint::black_box;
    use std::time::Instant;
    let mut rng = Pcg64Mcg::seed_from_u64(0x8_6047_0003);
    let sun = light(&mut rng, DVec3::new(0.3, 0.4, 0.866).normalize(), 1.0);
    let scene = Scene::new([fx16(0.1); 3], &[sun]);
    let m = material(&mut rng, true);
    let s = scene.lights.shader(&m).unwrap();
    assert!(!s.has_specular() && !s.has_point_lights() && !s.is_local());
    let normals: Vec<[i32; 3]> = (0..4096).map(|_| i2f30(random_unit(&mut rng))).collect();
    fn time(normals: &[[i32; 3]], f: impl Fn([i32; 3]) -> [u16; 3]) -> (f64, u64) {
        let rounds = 400;
        let mut best = (f64::MAX, 0);
        // The fastest of four runs (the first warms up).
        for _ in 0..4 {
            let t = Instant::now();
            let mut acc = 0u64;
            for _ in 0..rounds {
                for &n in normals {
                    acc += u64::from(f(black_box(n))[0]);
                }
            }
            let ns = t.elapsed().as_secs_f64() * 1e9 / (rounds * normals.len()) as f64;
            if ns < best.0 {
                best = (ns, acc);
            }
        }
        best
    }
    let (general, a) = time(&normals, |n| s.intensity(n, [0; 3]));
    let (special, b) = time(&normals, |n| {
        s.intensity_with::<false, false, false>(n, [0; 3])
    });
    assert_eq!(a, b);
    println!("one directional light, k_s = 0: general {general:.2} ns, specialized {special:.2} ns an evaluation (host)");
}
