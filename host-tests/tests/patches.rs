//! Bicubic Bezier patches, the Utah teapot and uniform bicubic B-spline
//! surfaces of `fixel::surface` against f64 evaluations of the same
//! `I16F16` control points, and the teapot's seams and orientation.

use std::collections::HashMap;

use fixel::fixed::types::{I16F16, I2F30};
use fixel::surface::{
    bezier_counts, bezier_mesh, bezier_point, bspline_counts, bspline_mesh, teapot, teapot_counts,
    BsplineWrap, Counts, MeshBuf, SurfaceError, TEAPOT_PARTS, TEAPOT_PATCHES, TEAPOT_POINTS,
};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// One LSB of `I16F16`.
const POS_LSB: f64 = 1.0 / 65536.0;
/// One LSB of `I2F30`.
const LSB: f64 = 1.0 / (1u64 << 30) as f64;

fn v3(p: &[I16F16; 3]) -> DVec3 {
    DVec3::new(p[0].to_num(), p[1].to_num(), p[2].to_num())
}

fn n3(n: &[I2F30; 3]) -> DVec3 {
    DVec3::new(n[0].to_num(), n[1].to_num(), n[2].to_num())
}

/// A generated mesh, owned.
struct Generated {
    positions: Vec<[I16F16; 3]>,
    normals: Vec<[I2F30; 3]>,
    indices: Vec<[u16; 3]>,
}

fn generate(
    counts: Counts,
    f: impl FnOnce(MeshBuf<'_>) -> Result<Counts, SurfaceError>,
) -> Generated {
    let mut g = Generated {
        positions: vec![[I16F16::ZERO; 3]; counts.vertices],
        normals: vec![[I2F30::ZERO; 3]; counts.vertices],
        indices: vec![[0; 3]; counts.triangles],
    };
    let got = f(MeshBuf {
        positions: &mut g.positions,
        normals: &mut g.normals,
        indices: &mut g.indices,
    })
    .unwrap();
    assert_eq!(got, counts);
    fixel::mesh::Mesh::new(&g.positions, Some(&g.normals), &g.indices).unwrap();
    g
}

/// Cubic Bernstein weights and their derivatives at `t`.
fn bern(t: f64) -> ([f64; 4], [f64; 4]) {
    let s = 1.0 - t;
    (
        [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t],
        [
            -3.0 * s * s,
            3.0 * s * s - 6.0 * t * s,
            6.0 * t * s - 3.0 * t * t,
            3.0 * t * t,
        ],
    )
}

/// Position, S_u, S_v and S_uv of a Bezier patch in f64.
fn bezier_f64(c: &[DVec3; 16], u: f64, v: f64) -> [DVec3; 4] {
    let (bu, du) = bern(u);
    let (bv, dv) = bern(v);
    let mut out = [DVec3::ZERO; 4];
    for r in 0..4 {
        for k in 0..4 {
            let p = c[4 * r + k];
            out[0] += bu[k] * bv[r] * p;
            out[1] += du[k] * bv[r] * p;
            out[2] += bu[k] * dv[r] * p;
            out[3] += du[k] * dv[r] * p;
        }
    }
    out
}

/// The f64 normal by rules 1 and 2 of `bezier_mesh` (the cross product of
/// the partials, or at a collapsed boundary the mixed partial in place of
/// the vanishing one), with `sin` of the angle between the two vectors
/// crossed; `None` where neither rule gives a clear direction.
fn normal_f64(d: &[DVec3; 4], i: u32, j: u32, n: u32, tiny: f64) -> Option<(DVec3, f64)> {
    let [_, su, sv, suv] = *d;
    let pick = |a: DVec3, b: DVec3, sign: f64| {
        let c = a.cross(b);
        let sin = c.length() / (a.length() * b.length());
        (sin > 1e-9).then(|| (sign * c.normalize(), sin))
    };
    let scale = su.length().max(sv.length());
    if su.length() > tiny * scale && sv.length() > tiny * scale {
        return pick(su, sv, 1.0);
    }
    if su.length() <= tiny * scale && (i == 0 || i == n) {
        return pick(suv, sv, if i == n { -1.0 } else { 1.0 });
    }
    if sv.length() <= tiny * scale && (j == 0 || j == n) {
        return pick(su, suv, if j == n { -1.0 } else { 1.0 });
    }
    None
}

/// Error statistics.
#[derive(Default)]
struct Stats {
    max: f64,
    sum: f64,
    count: usize,
}

impl Stats {
    fn add(&mut self, e: f64) {
        self.max = self.max.max(e);
        self.sum += e;
        self.count += 1;
    }
    fn mean(&self) -> f64 {
        self.sum / self.count.max(1) as f64
    }
}

/// Compares a Bezier mesh (patch by patch, grid by grid) with f64:
/// positions within 1/2 LSB of `I16F16` (the single rounding) plus the
/// f64 evaluation's rounding;
/// normals per component within `3 + 3.5 / sin(theta)` LSB of `I2F30`,
/// `theta` the angle between the two vectors crossed: 3 LSB from
/// `normalize_wide`, and each partial, exact in `i128`, is cut to 31 bits
/// (relative change below `sqrt(3) 2^-30` each), which turns the
/// direction of the cross product by at most `2 sqrt(3) 2^-30 / sin`.
fn compare_bezier(
    points: &[[I16F16; 3]],
    patches: &[[u16; 16]],
    n: u16,
    mesh: &Generated,
    pos: &mut Stats,
    nor: &mut Stats,
) -> (usize, f64) {
    let side = usize::from(n) + 1;
    let mut skipped = 0;
    // The largest (error - 3) sin(theta): the bound says at most 3.5.
    let mut constant = 0f64;
    for (k, patch) in patches.iter().enumerate() {
        let c: [DVec3; 16] = std::array::from_fn(|m| v3(&points[usize::from(patch[m])]));
        // The f64 evaluation's own rounding: 64 ulps of the largest
        // control point.
        let slack =
            64.0 * f64::EPSILON * c.iter().map(|p| p.abs().max_element()).fold(1.0, f64::max);
        for i in 0..=u32::from(n) {
            for j in 0..=u32::from(n) {
                let at = k * side * side + i as usize * side + j as usize;
                let d = bezier_f64(&c, f64::from(j) / f64::from(n), f64::from(i) / f64::from(n));
                let got = v3(&mesh.positions[at]);
                let e = (got - d[0]).abs().max_element();
                assert!(e <= 0.5 * POS_LSB + slack, "patch {k} ({i}, {j}): {e}");
                pos.add(e / POS_LSB);
                let Some((want, sin)) = normal_f64(&d, i, j, u32::from(n), 1e-12) else {
                    skipped += 1;
                    continue;
                };
                let e = (n3(&mesh.normals[at]) - want).abs().max_element() / LSB;
                let bound = 3.0 + 3.5 / sin + 1e-3;
                assert!(e <= bound, "patch {k} ({i}, {j}): {e} LSB > {bound}");
                nor.add(e);
                constant = constant.max((e - 3.0) * sin);
            }
        }
    }
    (skipped, constant)
}

#[test]
fn teapot_matches_f64() {
    for n in [1u16, 2, 5, 8, 16, 44] {
        let mesh = generate(teapot_counts(n), |out| teapot(n, out));
        let (mut pos, mut nor) = (Stats::default(), Stats::default());
        let (skipped, _) = compare_bezier(
            &TEAPOT_POINTS,
            &TEAPOT_PATCHES,
            n,
            &mesh,
            &mut pos,
            &mut nor,
        );
        println!(
            "teapot n = {n:2}: {} vertices, positions max {:.3} mean {:.3} LSB of I16F16, \
             normals max {:.2} mean {:.2} LSB of I2F30 ({skipped} without an f64 rule)",
            mesh.positions.len(),
            pos.max,
            pos.mean(),
            nor.max,
            nor.mean()
        );
        assert_eq!(skipped, 0);
        // No zero normal anywhere; every normal unit within 4 LSB.
        for m in &mesh.normals {
            assert!((n3(m).length() - 1.0).abs() <= 4.0 * LSB, "{m:?}");
        }
    }
}

#[test]
fn random_patches_match_f64() {
    let mut rng = Pcg64::seed_from_u64(0xbe21e5);
    let (mut pos, mut nor) = (Stats::default(), Stats::default());
    let (mut skipped, mut constant) = (0, 0f64);
    for round in 0..60 {
        let scale = [1.0, 100.0, 20_000.0][round % 3];
        let points: Vec<[I16F16; 3]> = (0..16)
            .map(|_| [0; 3].map(|_| I16F16::from_num(rng.random_range(-scale..scale))))
            .collect();
        let patch: [u16; 16] = std::array::from_fn(|k| k as u16);
        let n = rng.random_range(1..=40u16);
        let mesh = generate(bezier_counts(1, n), |out| {
            bezier_mesh(&points, &[patch], n, out)
        });
        let (s, c) = compare_bezier(&points, &[patch], n, &mesh, &mut pos, &mut nor);
        skipped += s;
        constant = constant.max(c);
    }
    println!(
        "random patches: positions max {:.3} mean {:.3} LSB of I16F16, normals max {:.2} \
         mean {:.2} LSB of I2F30 over {} vertices ({skipped} skipped); largest \
         (error - 3) sin(theta) {constant:.2} (bound 3.5)",
        pos.max,
        pos.mean(),
        nor.max,
        nor.mean(),
        nor.count
    );
}

/// The collapsed rows: the lid's top is exactly +z and the bottom's center
/// exactly -z at every vertex there, and rule 2 is the limit of the f64
/// normal approaching the boundary (v = 1e-7).
#[test]
fn collapsed_rows_get_the_limit_normal() {
    let n = 8u16;
    let mesh = generate(teapot_counts(n), |out| teapot(n, out));
    let side = usize::from(n) + 1;
    for (k, patch) in TEAPOT_PATCHES.iter().enumerate() {
        if patch[0] != patch[3] {
            continue;
        }
        let c: [DVec3; 16] = std::array::from_fn(|m| v3(&TEAPOT_POINTS[usize::from(patch[m])]));
        for j in 0..side {
            let got = mesh.normals[k * side * side + j];
            let want = if k < 28 { I2F30::ONE } else { -I2F30::ONE };
            assert_eq!(
                got,
                [I2F30::ZERO, I2F30::ZERO, want],
                "patch {k} vertex {j}"
            );
            let d = bezier_f64(&c, j as f64 / f64::from(n), 1e-7);
            let near = d[1].cross(d[2]).normalize();
            assert!((n3(&got) - near).length() < 1e-6, "patch {k}: {near}");
        }
    }
}

/// The symmetric evaluation: a patch with reversed rows, reversed columns
/// or transposed gives bit-identical points at the mirrored parameters.
#[test]
fn evaluation_is_symmetric() {
    let mut rng = Pcg64::seed_from_u64(77);
    for _ in 0..200 {
        let c: [[I16F16; 3]; 16] =
            std::array::from_fn(|_| [0; 3].map(|_| I16F16::from_bits(rng.random())));
        let rev: [[I16F16; 3]; 16] = std::array::from_fn(|m| c[15 - m]);
        let tr: [[I16F16; 3]; 16] = std::array::from_fn(|m| c[4 * (m % 4) + m / 4]);
        let den = rng.random_range(1..=4096u16);
        let (i, j) = (rng.random_range(0..=den), rng.random_range(0..=den));
        let p = bezier_point(&c, i, j, den).unwrap();
        assert_eq!(bezier_point(&rev, den - i, den - j, den), Some(p));
        assert_eq!(bezier_point(&tr, j, i, den), Some(p));
    }
}

/// The four control points of a boundary curve.
type Curve = [[I16F16; 3]; 4];

/// A patch boundary: the four control points and the n + 1 vertices.
struct Boundary {
    patch: usize,
    control: Curve,
    vertices: Vec<[I16F16; 3]>,
}

fn boundaries(n: u16, mesh: &Generated) -> Vec<Boundary> {
    let side = usize::from(n) + 1;
    let mut out = Vec::new();
    for (k, patch) in TEAPOT_PATCHES.iter().enumerate() {
        let at = |i: usize, j: usize| mesh.positions[k * side * side + i * side + j];
        let cp = |r: usize, c: usize| TEAPOT_POINTS[usize::from(patch[4 * r + c])];
        let last = side - 1;
        let sides: [(Curve, Vec<[I16F16; 3]>); 4] = [
            (
                std::array::from_fn(|c| cp(0, c)),
                (0..side).map(|j| at(0, j)).collect(),
            ),
            (
                std::array::from_fn(|c| cp(3, c)),
                (0..side).map(|j| at(last, j)).collect(),
            ),
            (
                std::array::from_fn(|r| cp(r, 0)),
                (0..side).map(|i| at(i, 0)).collect(),
            ),
            (
                std::array::from_fn(|r| cp(r, 3)),
                (0..side).map(|i| at(i, last)).collect(),
            ),
        ];
        for (control, vertices) in sides {
            if control.iter().all(|p| *p == control[0]) {
                continue; // a collapsed row: a point, not a seam
            }
            out.push(Boundary {
                patch: k,
                control,
                vertices,
            });
        }
    }
    out
}

/// Every boundary curve that two patches share (the same four control
/// points, in the same or the reversed order) has bit-identical vertices
/// on both sides, in the matching order; the teapot has 52 such seams.
#[test]
fn teapot_seams_are_bit_identical() {
    for n in [1u16, 3, 8, 13] {
        let mesh = generate(teapot_counts(n), |out| teapot(n, out));
        let b = boundaries(n, &mesh);
        let mut seams = 0;
        for (x, bx) in b.iter().enumerate() {
            for by in &b[x + 1..] {
                let mut reversed = by.control;
                reversed.reverse();
                if bx.control == by.control {
                    assert_eq!(bx.vertices, by.vertices, "{} / {}", bx.patch, by.patch);
                } else if bx.control == reversed {
                    let mut v = by.vertices.clone();
                    v.reverse();
                    assert_eq!(bx.vertices, v, "{} / {} reversed", bx.patch, by.patch);
                } else {
                    continue;
                }
                assert_ne!(bx.patch, by.patch);
                seams += 1;
            }
        }
        assert_eq!(seams, 52, "n = {n}");
    }
}

/// With vertices welded by position (bit-identical seams make that exact)
/// and zero-area triangles (at the collapsed rows) left out: no directed
/// edge is used twice, and every edge used by two triangles is used once in
/// each direction, so the orientation is consistent across all patches.
/// The edges used once are the open boundaries: the rim's inner edge, the
/// lid's outer edge, and the two ends of the handle and of the spout.
#[test]
fn teapot_orientation_is_consistent() {
    for n in [2u16, 6, 10] {
        let mesh = generate(teapot_counts(n), |out| teapot(n, out));
        let key = |i: u16| mesh.positions[usize::from(i)].map(I16F16::to_bits);
        let mut directed: HashMap<([i32; 3], [i32; 3]), usize> = HashMap::new();
        let mut degenerate = 0;
        for t in &mesh.indices {
            let p = t.map(key);
            if p[0] == p[1] || p[1] == p[2] || p[0] == p[2] {
                degenerate += 1;
                continue;
            }
            for e in 0..3 {
                *directed.entry((p[e], p[(e + 1) % 3])).or_default() += 1;
            }
        }
        let mut open = 0;
        for (&(a, b), &count) in &directed {
            assert_eq!(count, 1, "edge {a:?} -> {b:?} used {count} times");
            if !directed.contains_key(&(b, a)) {
                open += 1;
            }
        }
        // Rim inner edge and lid outer edge: 4 patches of n edges each; each
        // end of the handle and the spout: 2 patches of n edges.
        assert_eq!(open, usize::from(n) * (4 + 4 + 4 * 2), "n = {n}");
        // One triangle of each quad at a collapsed row: 8 patches.
        assert_eq!(degenerate, 8 * usize::from(n), "n = {n}");
    }
}

/// The normals point outside: the body away from the axis, the bottom
/// down and out, the rim's top up, handle and spout away from their plane
/// of symmetry y = 0 at the patch centers; the triangles are
/// counter-clockwise seen from the side the normals point to.
#[test]
fn teapot_normals_point_outside() {
    let n = 8u16;
    let side = usize::from(n) + 1;
    let mesh = generate(teapot_counts(n), |out| teapot(n, out));
    let part = |k: usize| TEAPOT_PARTS.iter().find(|(_, r)| r.contains(&k)).unwrap().0;
    for k in 0..32 {
        for i in 0..side {
            for j in 0..side {
                let at = k * side * side + i * side + j;
                let (p, m) = (v3(&mesh.positions[at]), n3(&mesh.normals[at]));
                match part(k) {
                    "body" => assert!(m.dot(DVec3::new(p.x, p.y, 0.0)) > 0.0),
                    "bottom" => assert!(m.dot(DVec3::new(p.x, p.y, -1.0)) > 0.0),
                    "rim" if i == side / 2 => assert!(m.z > 0.0),
                    "handle" | "spout" if i == side / 2 && j == side / 2 => {
                        assert!(m.y * p.y > 0.0, "patch {k}")
                    }
                    _ => {}
                }
            }
        }
    }
    for t in &mesh.indices {
        let p = t.map(|i| v3(&mesh.positions[usize::from(i)]));
        let face = (p[1] - p[0]).cross(p[2] - p[0]);
        if face.length() < 1e-6 {
            continue;
        }
        let m: DVec3 = t.iter().map(|&i| n3(&mesh.normals[usize::from(i)])).sum();
        assert!(
            face.dot(m) > 0.0,
            "triangle {t:?} faces against its normals"
        );
    }
}

/// The surface's bounding box: x in [-3, 3.43], y in [-2, 2], z in
/// [0, 3.15] (z-up), at a fine tessellation.
#[test]
fn teapot_bounding_box() {
    let mesh = generate(teapot_counts(44), |out| teapot(44, out));
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = -lo;
    for p in &mesh.positions {
        lo = lo.min(v3(p));
        hi = hi.max(v3(p));
    }
    println!("teapot box: {lo} .. {hi}");
    assert!(
        (lo - DVec3::new(-3.0, -2.0, 0.0)).abs().max_element() < 1e-4,
        "{lo}"
    );
    assert!((hi.x - 3.43).abs() < 0.01 && (hi.y - 2.0).abs() < 1e-4 && (hi.z - 3.15).abs() < 1e-4);
}

#[test]
fn counts_and_storage() {
    assert_eq!(
        teapot_counts(8),
        Counts {
            vertices: 32 * 81,
            triangles: 32 * 128
        }
    );
    assert_eq!(bezier_counts(3, 0).triangles, 0);
    assert_eq!(bezier_counts(usize::MAX, 2).vertices, usize::MAX);
    let c = teapot_counts(4);
    let mut positions = vec![[I16F16::MAX; 3]; c.vertices];
    let mut normals = vec![[I2F30::MAX; 3]; c.vertices];
    let mut indices = vec![[7u16; 3]; c.triangles - 1];
    let r = teapot(
        4,
        MeshBuf {
            positions: &mut positions,
            normals: &mut normals,
            indices: &mut indices,
        },
    );
    assert_eq!(r, Err(SurfaceError::TooSmall { needed: c }));
    assert!(positions.iter().all(|p| *p == [I16F16::MAX; 3]));
    assert!(normals.iter().all(|p| *p == [I2F30::MAX; 3]));
    assert!(indices.iter().all(|p| *p == [7; 3]));
    let mut big = vec![[I16F16::ZERO; 3]; 70_000];
    let mut bign = vec![[I2F30::ZERO; 3]; 70_000];
    let mut bigi = vec![[0u16; 3]; 140_000];
    let r = teapot(
        45,
        MeshBuf {
            positions: &mut big,
            normals: &mut bign,
            indices: &mut bigi,
        },
    );
    assert_eq!(
        r,
        Err(SurfaceError::TooManyVertices {
            needed: teapot_counts(45)
        })
    );
}

/// One direction of a B-spline net in f64: `k` points, periodic or not.
#[derive(Clone, Copy)]
struct Dir {
    k: usize,
    periodic: bool,
    s: usize,
}

impl Dir {
    fn lines(self) -> usize {
        if self.periodic {
            self.k * self.s
        } else {
            (self.k - 3) * self.s + 1
        }
    }
    /// The four control indices and the local parameter of grid line `g`.
    fn at(self, g: usize) -> ([usize; 4], f64) {
        let last = if self.periodic {
            self.k - 1
        } else {
            self.k - 4
        };
        let span = (g / self.s).min(last);
        let t = (g - span * self.s) as f64 / self.s as f64;
        (std::array::from_fn(|m| (span + m) % self.k), t)
    }
}

/// Uniform cubic B-spline basis and derivative at `t`.
fn bspline_basis(t: f64) -> ([f64; 4], [f64; 4]) {
    let s = 1.0 - t;
    (
        [
            s * s * s / 6.0,
            (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0,
            (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
            t * t * t / 6.0,
        ],
        [
            -s * s / 2.0,
            (3.0 * t * t - 4.0 * t) / 2.0,
            (-3.0 * t * t + 2.0 * t + 1.0) / 2.0,
            t * t / 2.0,
        ],
    )
}

fn dirs(rows: usize, cols: usize, wrap: BsplineWrap, s: u16) -> (Dir, Dir) {
    let s = usize::from(s);
    (
        Dir {
            k: cols,
            periodic: wrap == BsplineWrap::U,
            s,
        },
        Dir {
            k: rows,
            periodic: wrap == BsplineWrap::V,
            s,
        },
    )
}

/// Position, S_u, S_v, S_uv of grid point (gu, gv) in f64.
fn bspline_f64(net: &[DVec3], cols: usize, u: Dir, v: Dir, gu: usize, gv: usize) -> [DVec3; 4] {
    let ((cu, tu), (cv, tv)) = (u.at(gu), v.at(gv));
    let ((bu, du), (bv, dv)) = (bspline_basis(tu), bspline_basis(tv));
    let mut out = [DVec3::ZERO; 4];
    for r in 0..4 {
        for c in 0..4 {
            let p = net[cv[r] * cols + cu[c]];
            out[0] += bu[c] * bv[r] * p;
            out[1] += du[c] * bv[r] * p;
            out[2] += bu[c] * dv[r] * p;
            out[3] += du[c] * dv[r] * p;
        }
    }
    out
}

fn bspline(
    points: &[[I16F16; 3]],
    rows: usize,
    cols: usize,
    wrap: BsplineWrap,
    s: u16,
) -> Generated {
    generate(bspline_counts(rows, cols, wrap, s), |out| {
        bspline_mesh(points, rows, cols, wrap, s, out)
    })
}

/// Random nets (4 to 9 rows and columns, open or periodic in u or v, 1 to
/// 12 segments a span, coordinates up to 1, 100 or 20,000): positions
/// within 1/2 LSB of `I16F16` of f64, normals within `3 + 3.5 / sin`
/// LSB of `I2F30` (as for Bezier patches).
#[test]
fn bspline_matches_f64() {
    let mut rng = Pcg64::seed_from_u64(0xb5b1);
    let (mut pos, mut nor) = (Stats::default(), Stats::default());
    let (mut skipped, mut constant) = (0, 0f64);
    for round in 0..90 {
        let scale = [1.0, 100.0, 20_000.0][round % 3];
        let wrap = [BsplineWrap::Open, BsplineWrap::U, BsplineWrap::V][(round / 3) % 3];
        let (rows, cols) = (rng.random_range(4..10usize), rng.random_range(4..10usize));
        let s = rng.random_range(1..=12u16);
        let points: Vec<[I16F16; 3]> = (0..rows * cols)
            .map(|_| [0; 3].map(|_| I16F16::from_num(rng.random_range(-scale..scale))))
            .collect();
        let mesh = bspline(&points, rows, cols, wrap, s);
        let net: Vec<DVec3> = points.iter().map(v3).collect();
        let slack = 64.0 * f64::EPSILON * scale;
        let (u, v) = dirs(rows, cols, wrap, s);
        for gv in 0..v.lines() {
            for gu in 0..u.lines() {
                let at = gv * u.lines() + gu;
                let d = bspline_f64(&net, cols, u, v, gu, gv);
                let e = (v3(&mesh.positions[at]) - d[0]).abs().max_element();
                assert!(e <= 0.5 * POS_LSB + slack, "({gu}, {gv}): {e}");
                pos.add(e / POS_LSB);
                // Rule 1 only: random nets have no collapsed rows.
                let c = d[1].cross(d[2]);
                let sin = c.length() / (d[1].length() * d[2].length());
                if sin < 1e-9 {
                    skipped += 1;
                    continue;
                }
                let e = (n3(&mesh.normals[at]) - c.normalize()).abs().max_element() / LSB;
                assert!(
                    e <= 3.0 + 3.5 / sin + 1e-3,
                    "({gu}, {gv}): {e} LSB, sin {sin}"
                );
                nor.add(e);
                constant = constant.max((e - 3.0) * sin);
            }
        }
    }
    println!(
        "B-spline nets: positions max {:.3} mean {:.3} LSB of I16F16, normals max {:.2} \
         mean {:.2} LSB of I2F30 over {} vertices ({skipped} skipped); largest \
         (error - 3) sin(theta) {constant:.2} (bound 3.5)",
        pos.max,
        pos.mean(),
        nor.max,
        nor.mean(),
        nor.count
    );
}

/// Halving the step keeps every old grid point bit-identical (the same
/// exact rational, rounded once), across span boundaries and the periodic
/// seam.
#[test]
fn bspline_refinement_keeps_grid_points() {
    let mut rng = Pcg64::seed_from_u64(5);
    for wrap in [BsplineWrap::Open, BsplineWrap::U, BsplineWrap::V] {
        let (rows, cols) = (6, 7);
        let points: Vec<[I16F16; 3]> = (0..rows * cols)
            .map(|_| [0; 3].map(|_| I16F16::from_bits(rng.random_range(-1 << 20..1 << 20))))
            .collect();
        let (a, b) = (
            bspline(&points, rows, cols, wrap, 3),
            bspline(&points, rows, cols, wrap, 6),
        );
        let ((ua, va), (ub, _)) = (dirs(rows, cols, wrap, 3), dirs(rows, cols, wrap, 6));
        for gv in 0..va.lines() {
            for gu in 0..ua.lines() {
                assert_eq!(
                    a.positions[gv * ua.lines() + gu],
                    b.positions[2 * gv * ub.lines() + 2 * gu],
                    "{wrap:?} ({gu}, {gv})"
                );
            }
        }
    }
}

/// A closed surface of revolution: rings of 8 control points (periodic in
/// u), three equal rows at each pole. The poles are grid lines collapsed to
/// a point; their normals come from the whole fan and point along the axis.
/// Welded by position, every edge is used once in each direction (closed
/// and consistently oriented), and every normal points outwards.
/// The control net of a surface of revolution about y: a profile from the
/// north pole (three equal rows, so the surface reaches the axis) to the
/// south pole, `height` tall per unit radius, revolved through 8 columns,
/// scaled by `scale`. Returns the points, the rows and the columns.
fn revolution_net(height: f64, scale: f64) -> (Vec<[I16F16; 3]>, usize, usize) {
    let profile = [
        (0.0, 1.0),
        (0.0, 1.0),
        (0.0, 1.0),
        (0.7, 0.7),
        (1.0, 0.0),
        (0.7, -0.7),
        (0.0, -1.0),
        (0.0, -1.0),
        (0.0, -1.0),
    ];
    let k = 8;
    let mut points = Vec::new();
    for (r, y) in profile {
        for m in 0..k {
            let a = 2.0 * std::f64::consts::PI * m as f64 / k as f64;
            points.push(
                [r * a.cos(), height * y, r * a.sin()].map(|c: f64| I16F16::from_num(c * scale)),
            );
        }
    }
    (points, profile.len(), k)
}

#[test]
fn bspline_surface_of_revolution_is_closed() {
    let (points, rows, k) = revolution_net(1.0, 4.0);
    for s in [1u16, 4, 9] {
        let mesh = bspline(&points, rows, k, BsplineWrap::U, s);
        let lines = k * usize::from(s);
        let last = mesh.positions.len() - lines;
        let mut worst = 0f64;
        for (at, (p, n)) in mesh.positions.iter().zip(&mesh.normals).enumerate() {
            let (p, n) = (v3(p), n3(n));
            if at < lines || at >= last {
                let axis = if at < lines { DVec3::Y } else { -DVec3::Y };
                worst = worst.max((n - axis).length());
            } else {
                assert!(n.dot(p) > 0.0, "vertex {at} faces inwards");
            }
        }
        println!("revolution s = {s}: pole normals within {worst:.2e} of the axis");
        assert!(worst <= 4.0 * LSB, "{worst}");
        let key = |i: u16| mesh.positions[usize::from(i)].map(I16F16::to_bits);
        let mut directed = HashMap::new();
        for t in &mesh.indices {
            let p = t.map(key);
            if p[0] == p[1] || p[1] == p[2] || p[0] == p[2] {
                continue;
            }
            for e in 0..3 {
                *directed.entry((p[e], p[(e + 1) % 3])).or_insert(0) += 1;
            }
        }
        for (&(a, b), &count) in &directed {
            assert_eq!(count, 1);
            assert!(directed.contains_key(&(b, a)), "open edge {a:?} -> {b:?}");
        }
    }
}

#[test]
fn bspline_storage() {
    let points = vec![[I16F16::ZERO; 3]; 30];
    let c = bspline_counts(5, 6, BsplineWrap::V, 3);
    assert_eq!(
        c,
        Counts {
            vertices: 10 * 15,
            triangles: 2 * 9 * 15
        }
    );
    let mut positions = vec![[I16F16::MAX; 3]; c.vertices - 1];
    let mut normals = vec![[I2F30::MAX; 3]; c.vertices];
    let mut indices = vec![[7u16; 3]; c.triangles];
    let r = bspline_mesh(
        &points,
        5,
        6,
        BsplineWrap::V,
        3,
        MeshBuf {
            positions: &mut positions,
            normals: &mut normals,
            indices: &mut indices,
        },
    );
    assert_eq!(r, Err(SurfaceError::TooSmall { needed: c }));
    assert!(positions.iter().all(|p| *p == [I16F16::MAX; 3]));
    assert!(normals.iter().all(|p| *p == [I2F30::MAX; 3]));
    assert!(indices.iter().all(|p| *p == [7; 3]));
}

// ------------------------------------------------------------- drawing

// Shared with the quadric tests, which use all of it.
#[path = "common/drawn.rs"]
#[allow(dead_code)]
mod drawn;

/// The B-spline surface of revolution above, closed: drawn from random
/// cameras, its front and back faces cover every pixel equally often (no
/// hole, no overlap), and the frames match the oracle's.
#[test]
fn a_closed_bspline_surface_is_watertight_when_drawn() {
    let (points, rows, k) = revolution_net(1.2, 1.3);
    for s in [2u16, 5] {
        let mesh = bspline(&points, rows, k, BsplineWrap::U, s);
        let g = drawn::Gen {
            positions: mesh.positions,
            normals: mesh.normals,
            indices: mesh.indices,
        };
        drawn::render(
            &format!("bspline revolution s = {s}"),
            &g,
            false,
            9,
            40 + u64::from(s),
        );
    }
}

/// The teapot (scaled to fit the cameras' reach) drawn by the core and by
/// the oracle: the same pixels, the same Z, colors within the bounds.
#[test]
fn the_teapot_is_drawn_as_the_oracle_draws_it() {
    use fixel::Exact;
    use fixel_host_tests::oracle3d::Shading;
    use fixel_host_tests::scene3d::{compare, Scene3d};
    let mesh = generate(teapot_counts(4), |out| teapot(4, out));
    let g = drawn::Gen {
        positions: mesh.positions,
        normals: mesh.normals,
        indices: mesh.indices,
    };
    let mut rng = Pcg64::seed_from_u64(0x7ea);
    let mut covered = 0;
    for (c, shading) in [Shading::Flat, Shading::Gouraud, Shading::Phong]
        .into_iter()
        .cycle()
        .take(9)
        .enumerate()
    {
        let mut m = g.oracle(shading);
        // z-up data, about 6.4 units wide: a third of it, centred.
        m.model = glam::DMat4::from_scale(DVec3::splat(0.3))
            * glam::DMat4::from_translation(DVec3::new(-0.2, 0.0, -1.5));
        m.cull = [
            fixel_host_tests::oracle3d::Cull::None,
            fixel_host_tests::oracle3d::Cull::Back,
        ][c % 2];
        let s = Scene3d::new(drawn::scene(&mut rng), vec![m]);
        let cmp = compare::<Exact>(&s);
        assert_eq!(cmp.primitive_mismatches, 0, "camera {c}");
        assert_eq!(cmp.coverage_mismatches, 0, "camera {c}");
        assert_eq!(cmp.z_mismatches, 0, "camera {c}");
        let bound = if shading == Shading::Phong { 2.0 } else { 1.0 };
        for e in &cmp.colors {
            assert!(e.max <= bound, "camera {c}: color error {}", e.max);
        }
        covered += cmp.covered;
    }
    println!("teapot: {covered} pixels as the oracle draws them");
    assert!(covered > 9 * 200, "too few pixels to judge: {covered}");
}
