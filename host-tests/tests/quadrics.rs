//! The core's quadric generators (`fixel::surface::{uv_sphere, cylinder,
//! cone, torus}`) against `f64`: positions and normals within the stated
//! bounds (max and mean printed), counts equal to the `const fn`s, typed
//! errors with nothing written, every triangle facing outwards, closed
//! meshes closed edge by edge, and drawn through the core's pipeline from
//! random cameras: covered exactly once where convex, front and back faces
//! covering every pixel equally often (no hole, no overlap), and the same
//! pixels and colors as the `f64` oracle.
//!
//! Errors are against the exact values of the same `I16F16` parameters at
//! the exact fractions `j / n` of a turn: the sines carry 2 LSB of `I2F30`
//! at the rounded angle plus `pi / 4` LSB from rounding `j / n` to a `u32`
//! angle, `E1` below; a product of two carries `2 E1 + 1/2`, `E2`.

use std::collections::HashMap;
use std::f64::consts::TAU;

use fixel::fixed::types::{I16F16, I2F30};
use fixel::surface::{
    cone, cone_counts, cylinder, cylinder_counts, torus, torus_counts, uv_sphere, uv_sphere_counts,
    Counts, MeshBuf, SurfaceError,
};
use fixel_host_tests::oracle3d::Shading;
use fixel_host_tests::scene3d::material;
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

#[path = "common/drawn.rs"]
mod drawn;

use drawn::{render, Gen};

/// One sine or cosine at an exact `j / n`, in LSB of `I2F30`.
const E1: f64 = 2.0 + std::f64::consts::FRAC_PI_4;
/// A product of two of them, rounded.
const E2: f64 = 2.0 * E1 + 0.5;
/// Slack for the `f64` reference's own rounding.
const EPS: f64 = 1e-6;

#[derive(Default)]
struct Stats {
    max: f64,
    sum: f64,
    n: usize,
}

impl Stats {
    fn add(&mut self, e: f64) {
        self.max = self.max.max(e);
        self.sum += e;
        self.n += 1;
    }
    fn mean(&self) -> f64 {
        self.sum / self.n.max(1) as f64
    }
}

/// Compares `g` with the reference positions and normals; `pos_bound` and
/// `normal_bound` in LSB of `I16F16` and `I2F30`. Prints and returns the
/// maxima.
fn check_values(
    name: &str,
    g: &Gen,
    want: &[(DVec3, DVec3)],
    pos_bound: f64,
    normal_bound: f64,
) -> (f64, f64) {
    assert_eq!(want.len(), g.positions.len(), "{name}: vertex count");
    let (mut pos, mut nor) = (Stats::default(), Stats::default());
    for (i, (p, n)) in want.iter().enumerate() {
        let dp = (g.position(i) - *p).abs().max_element() * 65536.0;
        let dn = (g.normal(i) - *n).abs().max_element() * 1_073_741_824.0;
        pos.add(dp);
        nor.add(dn);
        assert!(
            dp <= pos_bound + EPS,
            "{name}: vertex {i} position {dp} LSB off (bound {pos_bound})"
        );
        assert!(
            dn <= normal_bound + EPS,
            "{name}: vertex {i} normal {dn} LSB off (bound {normal_bound})"
        );
    }
    println!(
        "{name}: positions max {:.3} mean {:.3} LSB of I16F16 (bound {pos_bound:.3}); \
         normals max {:.3} mean {:.3} LSB of I2F30 (bound {normal_bound:.3})",
        pos.max,
        pos.mean(),
        nor.max,
        nor.mean()
    );
    (pos.max, nor.max)
}

/// A position bound: the final rounding plus a length `len` times a unit
/// error of `e` LSB of `I2F30`, in LSB of `I16F16`.
fn pos_bound(len: f64, e: f64) -> f64 {
    0.5 + len * 65536.0 * e / 1_073_741_824.0
}

fn turn(j: usize, n: usize) -> (f64, f64) {
    (TAU * j as f64 / n as f64).sin_cos()
}

fn fx(x: f64) -> I16F16 {
    I16F16::from_num(x)
}

// ---------------------------------------------------------------- generators

fn gen_sphere(r: f64, stacks: u16, slices: u16) -> Gen {
    Gen::new(uv_sphere_counts(stacks, slices), |out| {
        uv_sphere(fx(r), stacks, slices, out)
    })
}

fn gen_cylinder(r: f64, h: f64, slices: u16, stacks: u16, caps: bool) -> Gen {
    Gen::new(cylinder_counts(slices, stacks, caps), |out| {
        cylinder(fx(r), fx(h), slices, stacks, caps, out)
    })
}

fn gen_cone(r: f64, h: f64, slices: u16, caps: bool) -> Gen {
    Gen::new(cone_counts(slices, caps), |out| {
        cone(fx(r), fx(h), slices, caps, out)
    })
}

fn gen_torus(major: f64, minor: f64, rings: u16, sides: u16) -> Gen {
    Gen::new(torus_counts(rings, sides), |out| {
        torus(fx(major), fx(minor), rings, sides, out)
    })
}

// ------------------------------------------------------- f64 references

fn ref_cylinder(r: f64, h: f64, slices: usize, stacks: usize, caps: bool) -> Vec<(DVec3, DVec3)> {
    let mut v = Vec::new();
    let ring = |y: f64, n: Option<f64>, v: &mut Vec<(DVec3, DVec3)>| {
        for j in 0..slices {
            let (s, c) = turn(j, slices);
            let normal = n.map_or(DVec3::new(s, 0.0, c), |ny| DVec3::new(0.0, ny, 0.0));
            v.push((DVec3::new(r * s, y, r * c), normal));
        }
    };
    for k in 0..=stacks {
        ring(
            h * (stacks as f64 - 2.0 * k as f64) / (2.0 * stacks as f64),
            None,
            &mut v,
        );
    }
    if caps {
        v.push((DVec3::new(0.0, h / 2.0, 0.0), DVec3::Y));
        ring(h / 2.0, Some(1.0), &mut v);
        v.push((DVec3::new(0.0, -h / 2.0, 0.0), -DVec3::Y));
        ring(-h / 2.0, Some(-1.0), &mut v);
    }
    v
}

fn ref_cone(r: f64, h: f64, slices: usize, caps: bool) -> Vec<(DVec3, DVec3)> {
    let l = (h * h + r * r).sqrt();
    let lateral = |s: f64, c: f64| DVec3::new(h * s / l, r / l, h * c / l);
    let mut v = Vec::new();
    for j in 0..slices {
        let (s, c) = turn(j, slices);
        v.push((DVec3::new(r * s, -h / 2.0, r * c), lateral(s, c)));
    }
    for j in 0..slices {
        let (s, c) = turn(2 * j + 1, 2 * slices);
        v.push((DVec3::new(0.0, h / 2.0, 0.0), lateral(s, c)));
    }
    if caps {
        v.push((DVec3::new(0.0, -h / 2.0, 0.0), -DVec3::Y));
        for j in 0..slices {
            let (s, c) = turn(j, slices);
            v.push((DVec3::new(r * s, -h / 2.0, r * c), -DVec3::Y));
        }
    }
    v
}

fn ref_torus(major: f64, minor: f64, rings: usize, sides: usize) -> Vec<(DVec3, DVec3)> {
    let mut v = Vec::new();
    for i in 0..rings {
        let (sp, cp) = turn(i, rings);
        for j in 0..sides {
            let (ss, cs) = turn(j, sides);
            let rho = major + minor * cs;
            v.push((
                DVec3::new(rho * sp, minor * ss, rho * cp),
                DVec3::new(cs * sp, ss, cs * cp),
            ));
        }
    }
    v
}

// ------------------------------------------------------------ the checks

/// Every triangle faces outwards: its edges' cross product (in `f64` on
/// the generated values) points the way of its vertex normals.
fn faces_outwards(name: &str, g: &Gen) {
    for (t, tri) in g.indices.iter().enumerate() {
        let p = tri.map(|i| g.position(usize::from(i)));
        let n = tri.map(|i| g.normal(usize::from(i)));
        let cross = (p[1] - p[0]).cross(p[2] - p[0]);
        let out = n[0] + n[1] + n[2];
        assert!(
            cross.dot(out) > 0.0,
            "{name}: triangle {t} {tri:?} faces inwards"
        );
    }
}

/// Closed edge by edge: with vertices identified by their position bits,
/// every directed edge appears once and its reverse once.
fn closed(name: &str, g: &Gen) {
    let key = |i: u16| g.positions[usize::from(i)].map(I16F16::to_bits);
    let mut edges: HashMap<([i32; 3], [i32; 3]), usize> = HashMap::new();
    for tri in &g.indices {
        for k in 0..3 {
            *edges
                .entry((key(tri[k]), key(tri[(k + 1) % 3])))
                .or_default() += 1;
        }
    }
    for (&(a, b), &n) in &edges {
        assert_eq!(n, 1, "{name}: edge {a:?} -> {b:?} used {n} times");
        assert_eq!(
            edges.get(&(b, a)),
            Some(&1),
            "{name}: edge {a:?} -> {b:?} has no twin"
        );
    }
}

#[test]
fn sphere_matches_the_f64_sphere() {
    let mut rng = Pcg64::seed_from_u64(0x5ee1);
    let m = material(0.1, 0.5, 0.5, 8, DVec3::ONE);
    let mut cases: Vec<(f64, u16, u16)> =
        vec![(1.0, 2, 3), (1.0, 16, 32), (3.25, 7, 11), (16384.0, 12, 24)];
    for _ in 0..20 {
        let r = fx(rng.random_range(0.01..2000.0)).to_num();
        cases.push((r, rng.random_range(2..40), rng.random_range(3..60)));
    }
    for (r, stacks, slices) in cases {
        let g = gen_sphere(r, stacks, slices);
        let f = fixel_host_tests::scene3d::uv_sphere(
            r,
            u32::from(stacks),
            u32::from(slices),
            m,
            Shading::Gouraud,
        );
        let idx: Vec<[u32; 3]> = g.indices.iter().map(|t| t.map(u32::from)).collect();
        assert_eq!(idx, f.indices, "sphere layout");
        let want: Vec<_> = f
            .positions
            .iter()
            .zip(&f.normals)
            .map(|(p, n)| (*p, *n))
            .collect();
        let name = format!("sphere r {r} {stacks}x{slices}");
        check_values(&name, &g, &want, pos_bound(r, E2), E2);
        faces_outwards(&name, &g);
        closed(&name, &g);
    }
}

#[test]
fn cylinders_cones_and_tori_match_f64() {
    let mut rng = Pcg64::seed_from_u64(0xc011);
    for k in 0..24 {
        let r = fx(rng.random_range(0.05..300.0)).to_num();
        let h = fx(rng.random_range(0.05..300.0)).to_num();
        let slices = rng.random_range(3..50u16);
        let stacks = rng.random_range(1..6u16);
        let caps = k % 2 == 0;
        let name = format!("cylinder r {r} h {h} {slices}x{stacks} caps {caps}");
        let g = gen_cylinder(r, h, slices, stacks, caps);
        let want = ref_cylinder(r, h, usize::from(slices), usize::from(stacks), caps);
        // Heights: the final rounding plus h x 2^-33 from the fraction.
        let pb = pos_bound(r, E1).max(0.5 + h * 65536.0 / 8_589_934_592.0);
        check_values(&name, &g, &want, pb, E1);
        faces_outwards(&name, &g);
        if caps {
            closed(&name, &g);
        }

        let name = format!("cone r {r} h {h} {slices} caps {caps}");
        let g = gen_cone(r, h, slices, caps);
        let want = ref_cone(r, h, usize::from(slices), caps);
        // The slope's unit is within 2 LSB (normalize), times a sine.
        check_values(&name, &g, &want, pb, 2.0 + E1 + 0.5);
        faces_outwards(&name, &g);
        if caps {
            closed(&name, &g);
        }

        let minor = fx(rng.random_range(0.05..100.0)).to_num();
        let major = fx(minor + rng.random_range(0.01..200.0)).to_num();
        let (rings, sides) = (rng.random_range(3..40u16), rng.random_range(3..30u16));
        let name = format!("torus {major} {minor} {rings}x{sides}");
        let g = gen_torus(major, minor, rings, sides);
        let want = ref_torus(major, minor, usize::from(rings), usize::from(sides));
        // rho = R + r cos: 1/2 + r E1; then rho sin: 1/2 + (R + r) E1.
        let pb = 1.0 + (major + 2.0 * minor) * 65536.0 * E1 / 1_073_741_824.0;
        check_values(&name, &g, &want, pb, E2);
        faces_outwards(&name, &g);
        closed(&name, &g);
    }
    // The largest lengths.
    let g = gen_cylinder(16384.0, 16384.0, 7, 3, true);
    check_values(
        "cylinder 2^14",
        &g,
        &ref_cylinder(16384.0, 16384.0, 7, 3, true),
        pos_bound(16384.0, E1),
        E1,
    );
    let g = gen_torus(16383.0, 1.0, 5, 6);
    check_values(
        "torus 2^14",
        &g,
        &ref_torus(16383.0, 1.0, 5, 6),
        1.0 + 16385.0 * 65536.0 * E1 / 1_073_741_824.0,
        E2,
    );
}

#[test]
fn exact_values_and_mirrors() {
    // A quarter-turn multiple of slices puts vertices exactly on the axes.
    let g = gen_sphere(2.0, 4, 8);
    let two = fx(2.0);
    let z = I16F16::ZERO;
    assert_eq!(g.positions[0], [z, two, z]);
    assert_eq!(g.positions[1 + 8 + 2], [two, z, z]); // equator, 1/4 turn
    assert_eq!(g.positions[1 + 8 + 4], [z, z, -two]); // equator, 1/2 turn
    assert_eq!(*g.positions.last().unwrap(), [z, -two, z]);
    // Mirrored azimuths are bit-identical mirrors in x, mirrored rings in y.
    for (r, n) in [(1.0, 7usize), (5.5, 12), (0.75, 33)] {
        let g = gen_sphere(r, 5, n as u16);
        let ring = |i: usize, j: usize| 1 + (i - 1) * n + j % n;
        for i in 1..5 {
            for j in 0..n {
                let (pa, pb) = (g.positions[ring(i, j)], g.positions[ring(i, n - j)]);
                assert_eq!(
                    pa,
                    [-pb[0], pb[1], pb[2]],
                    "r {r} n {n} ring {i} vertex {j}"
                );
                let (na, nb) = (g.normals[ring(i, j)], g.normals[ring(i, n - j)]);
                assert_eq!(na, [-nb[0], nb[1], nb[2]]);
                let pc = g.positions[ring(5 - i, j)];
                assert_eq!(
                    pa,
                    [pc[0], -pc[1], pc[2]],
                    "r {r} n {n} ring {i} vertex {j}"
                );
            }
        }
    }
    // Cylinder ends at +-h/2 exactly for an even raw height.
    let g = gen_cylinder(1.0, 3.0, 6, 2, true);
    assert_eq!(g.positions[0][1], fx(1.5));
    assert_eq!(g.positions[2 * 6][1], fx(-1.5));
    assert_eq!(g.positions[6][1], z);
    // Static storage sized by the const fns.
    const C: Counts = torus_counts(6, 4);
    let mut p = [[z; 3]; C.vertices];
    let mut n = [[I2F30::ZERO; 3]; C.vertices];
    let mut t = [[0u16; 3]; C.triangles];
    let out = MeshBuf {
        positions: &mut p,
        normals: &mut n,
        indices: &mut t,
    };
    assert_eq!(torus(fx(2.0), fx(0.5), 6, 4, out), Ok(C));
}

type Call = fn(MeshBuf<'_>) -> Result<Counts, SurfaceError>;

#[test]
fn too_small_storage_writes_nothing() {
    let calls: [(Counts, Call); 6] = [
        (uv_sphere_counts(5, 9), |o| uv_sphere(fx(1.0), 5, 9, o)),
        (cylinder_counts(9, 2, true), |o| {
            cylinder(fx(1.0), fx(2.0), 9, 2, true, o)
        }),
        (cylinder_counts(9, 2, false), |o| {
            cylinder(fx(1.0), fx(2.0), 9, 2, false, o)
        }),
        (cone_counts(9, true), |o| cone(fx(1.0), fx(2.0), 9, true, o)),
        (cone_counts(9, false), |o| {
            cone(fx(1.0), fx(2.0), 9, false, o)
        }),
        (torus_counts(5, 9), |o| torus(fx(2.0), fx(1.0), 5, 9, o)),
    ];
    for (needed, f) in calls {
        for short in 0..3 {
            let mut p = vec![[I16F16::MAX; 3]; needed.vertices - usize::from(short == 0)];
            let mut n = vec![[I2F30::MAX; 3]; needed.vertices - usize::from(short == 1)];
            let mut t = vec![[7u16; 3]; needed.triangles - usize::from(short == 2)];
            let out = MeshBuf {
                positions: &mut p,
                normals: &mut n,
                indices: &mut t,
            };
            assert_eq!(f(out), Err(SurfaceError::TooSmall { needed }));
            assert!(p.iter().all(|v| *v == [I16F16::MAX; 3]));
            assert!(n.iter().all(|v| *v == [I2F30::MAX; 3]));
            assert!(t.iter().all(|v| *v == [7; 3]));
        }
    }
    // More vertices than a mesh indexes.
    let needed = uv_sphere_counts(300, 300);
    let out = MeshBuf {
        positions: &mut [],
        normals: &mut [],
        indices: &mut [],
    };
    assert_eq!(
        uv_sphere(fx(1.0), 300, 300, out),
        Err(SurfaceError::TooManyVertices { needed })
    );
    assert_eq!(
        uv_sphere_counts(u16::MAX, u16::MAX).vertices,
        65534 * 65535 + 2
    );
}

#[test]
fn bad_parameters_are_named() {
    let e = |name| Err(SurfaceError::Parameter(name));
    let b = || {
        (
            vec![[I16F16::ZERO; 3]; 10_000],
            vec![[I2F30::ZERO; 3]; 10_000],
            vec![[0u16; 3]; 10_000],
        )
    };
    macro_rules! call {
        ($f:ident($($a:expr),*)) => {{
            let (mut p, mut n, mut t) = b();
            $f($($a,)* MeshBuf { positions: &mut p, normals: &mut n, indices: &mut t })
        }};
    }
    let (one, big) = (fx(1.0), I16F16::from_bits((1 << 30) + 1));
    assert_eq!(call!(uv_sphere(I16F16::ZERO, 4, 4)), e("radius"));
    assert_eq!(call!(uv_sphere(-one, 4, 4)), e("radius"));
    assert_eq!(call!(uv_sphere(big, 4, 4)), e("radius"));
    assert_eq!(call!(uv_sphere(one, 1, 4)), e("stacks"));
    assert_eq!(call!(uv_sphere(one, 4, 2)), e("slices"));
    assert!(call!(uv_sphere(I16F16::from_bits(1 << 30), 2, 3)).is_ok());
    assert_eq!(call!(cylinder(big, one, 4, 1, true)), e("radius"));
    assert_eq!(call!(cylinder(one, I16F16::ZERO, 4, 1, true)), e("height"));
    assert_eq!(call!(cylinder(one, one, 2, 1, true)), e("slices"));
    assert_eq!(call!(cylinder(one, one, 3, 0, true)), e("stacks"));
    assert_eq!(call!(cone(I16F16::ZERO, one, 4, true)), e("radius"));
    assert_eq!(call!(cone(one, big, 4, true)), e("height"));
    assert_eq!(call!(cone(one, one, 2, false)), e("slices"));
    assert_eq!(call!(torus(one, one, 4, 4)), e("minor"));
    assert_eq!(call!(torus(one, I16F16::ZERO, 4, 4)), e("minor"));
    assert_eq!(call!(torus(fx(16384.0), one, 4, 4)), e("major"));
    assert_eq!(call!(torus(I16F16::MAX, one, 4, 4)), e("major"));
    assert_eq!(call!(torus(fx(2.0), one, 2, 4)), e("rings"));
    assert_eq!(call!(torus(fx(2.0), one, 4, 2)), e("sides"));
    assert!(call!(torus(fx(16383.0), one, 3, 3)).is_ok());
}

#[test]
fn closed_surfaces_are_watertight_when_drawn() {
    render("sphere", &gen_sphere(1.2, 9, 14), true, 12, 1);
    render("sphere 2x3", &gen_sphere(1.0, 2, 3), true, 6, 2);
    render(
        "cylinder",
        &gen_cylinder(0.9, 1.8, 13, 3, true),
        true,
        12,
        3,
    );
    render("cone", &gen_cone(1.0, 1.7, 11, true), true, 12, 4);
    render("torus", &gen_torus(1.1, 0.45, 16, 9), false, 12, 5);
}
