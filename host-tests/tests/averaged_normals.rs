//! Area-weighted vertex normals of the core (`fixel::surface::average_normals`
//! and its scratch path) against the f64 oracle's `averaged_normals` on
//! random meshes, and their convergence to the analytic normals on finer
//! and finer UV spheres.

use std::f64::consts::PI;

use fixel::fixed::types::{I16F16, I2F30};
use fixel::surface::{average_normals, average_normals_scratch};
use fixel_host_tests::oracle3d::{averaged_normals, Shading};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// One LSB of `I2F30`.
const LSB: f64 = 1.0 / (1u64 << 30) as f64;

fn to_f64(p: &[I16F16; 3]) -> DVec3 {
    DVec3::new(p[0].to_num(), p[1].to_num(), p[2].to_num())
}

fn normal_f64(n: &[I2F30; 3]) -> DVec3 {
    DVec3::new(n[0].to_num(), n[1].to_num(), n[2].to_num())
}

/// The core's normals by both paths (asserted bit-identical).
fn core_normals(positions: &[[I16F16; 3]], indices: &[[u16; 3]]) -> Vec<[I2F30; 3]> {
    let mut fast = vec![[I2F30::ONE; 3]; positions.len()];
    let mut scratch = vec![[0i128; 3]; positions.len()];
    average_normals_scratch(positions, indices, &mut scratch, &mut fast).unwrap();
    if positions.len() * indices.len() <= 4_000_000 {
        let mut slow = vec![[I2F30::ONE; 3]; positions.len()];
        average_normals(positions, indices, &mut slow).unwrap();
        assert_eq!(slow, fast, "the two paths differ");
    }
    fast
}

/// Random meshes: random vertices in a box of half-size 2^e (e from 0 to
/// 14, so the extreme coordinates of `I16F16` are reached), random
/// triangles over them (some vertices in none, some triangles repeated or
/// degenerate), compared component by component with the oracle run on the
/// same `I16F16` positions. Bound: 3 LSB of `I2F30` (the bound of
/// `normalize_wide`) plus 1e-15 for the oracle's own rounding.
#[test]
fn random_meshes_match_the_oracle() {
    let mut rng = Pcg64::seed_from_u64(0x5eed_a7e4);
    let (mut max, mut sum, mut count) = (0f64, 0f64, 0usize);
    let mut zeros = 0;
    for mesh in 0..400 {
        let e = mesh % 15;
        let half = f64::from(1u32 << e);
        let nv = rng.random_range(3..200usize);
        let nt = rng.random_range(1..400usize);
        let positions: Vec<[I16F16; 3]> = (0..nv)
            .map(|_| [0; 3].map(|_| I16F16::saturating_from_num(rng.random_range(-half..half))))
            .collect();
        let mut indices: Vec<[u16; 3]> = (0..nt)
            .map(|_| [0; 3].map(|_| rng.random_range(0..nv as u16)))
            .collect();
        if mesh % 7 == 0 {
            // Degenerate and repeated triangles.
            indices.push([0, 0, 1]);
            indices.push(indices[0]);
        }
        let got = core_normals(&positions, &indices);
        let pf: Vec<DVec3> = positions.iter().map(to_f64).collect();
        let idx: Vec<[u32; 3]> = indices.iter().map(|t| t.map(u32::from)).collect();
        let want = averaged_normals(&pf, &idx);
        for (g, w) in got.iter().zip(&want) {
            let g = normal_f64(g);
            if *w == DVec3::ZERO {
                assert_eq!(g, DVec3::ZERO);
                zeros += 1;
                continue;
            }
            let err = (g - *w).abs().max_element();
            assert!(err <= 3.0 * LSB + 1e-15, "{g} vs {w}: {} LSB", err / LSB);
            max = max.max(err);
            sum += err;
            count += 1;
        }
    }
    println!(
        "averaged normals vs oracle: {count} vertices ({zeros} without faces), \
         max {:.3} LSB, mean {:.3} LSB of I2F30",
        max / LSB,
        sum / count as f64 / LSB
    );
}

/// The host's f64 UV sphere of radius `r`
/// (`fixel_host_tests::scene3d::uv_sphere`), positions quantized to
/// `I16F16`. Returns the positions, indices and the analytic normals.
fn sphere(r: f64, stacks: u32, slices: u32) -> (Vec<[I16F16; 3]>, Vec<[u16; 3]>, Vec<DVec3>) {
    let m = fixel_host_tests::scene3d::material(0.1, 0.5, 0.5, 8, DVec3::ONE);
    let s = fixel_host_tests::scene3d::uv_sphere(r, stacks, slices, m, Shading::Gouraud);
    let positions = s
        .positions
        .iter()
        .map(|p| p.to_array().map(I16F16::from_num))
        .collect();
    let indices = s.indices.iter().map(|t| t.map(|i| i as u16)).collect();
    (positions, indices, s.normals)
}

/// Averaged normals of UV spheres (radius 64, `stacks = slices / 2`)
/// approach the radius direction. The angle between the core's normal and
/// the exact radius direction of each vertex is measured over the whole
/// sphere and over the band of polar angles 30 to 150 degrees.
///
/// Why two rates: away from the poles the rings a vertex touches are
/// nearly alike (their radii `sin(theta +- h)` differ by `O(h)` relative,
/// `h = pi / stacks`), the reflection through the vertex's meridian plane
/// maps its neighbourhood onto itself up to the quad diagonals, and the
/// first-order terms of the area-weighted sum cancel up to the slow change
/// of `sin(theta)`: the error there falls like `h^2` times a factor growing
/// like `cot(theta)`. Next to a pole the ring radii differ by a factor of
/// two or more (ring 1 has radius `sin(h)`, ring 2 `sin(2h)`), the north
/// and south triangles of a vertex have areas differing at first order, and
/// the error is `O(h)`. Measured (printed), slices 8 to 128: max angle x
/// slices 1.215 falling to 1.050 over the whole sphere (at the rings next
/// to the poles); in the band max angle x slices^2 from 9.6 to 13.9 (the
/// max falls by 3.7 to 4 a halving), the mean over the sphere by 3.4.
/// Bounds: 1.25 times the measured constants. The quantization of the
/// positions (2^-16 / 64 = 2.4e-7 of the radius, an angle below 1e-6
/// after averaging) stays below the smallest error.
#[test]
fn sphere_normals_converge_to_the_radius_direction() {
    let r = 64.0;
    let mut last = (f64::INFINITY, f64::INFINITY);
    let mut rows = Vec::new();
    for slices in [8u32, 16, 32, 64, 128] {
        let stacks = slices / 2;
        let (positions, indices, exact) = sphere(r, stacks, slices);
        let got = core_normals(&positions, &indices);
        let (mut max, mut band, mut sum) = (0f64, 0f64, 0f64);
        for (g, e) in got.iter().zip(&exact) {
            let g = normal_f64(g);
            let angle = g.normalize().dot(*e).clamp(-1.0, 1.0).acos();
            max = max.max(angle);
            if e.y.abs() <= (PI / 6.0).cos() + 1e-12 {
                band = band.max(angle);
            }
            sum += angle;
        }
        let mean = sum / exact.len() as f64;
        let s = f64::from(slices);
        println!(
            "sphere {stacks:3} x {slices:3}: max angle {max:.3e} rad (x slices {:.3}), \
             mean {mean:.3e}, band max {band:.3e} (x slices^2 {:.3})",
            max * s,
            band * s * s
        );
        assert!(
            max < last.0 && band < last.1,
            "no convergence at {slices} slices"
        );
        last = (max, band);
        rows.push((s, max, band));
    }
    for (s, max, band) in rows {
        assert!(max <= 1.25 * WHOLE_C / s, "{s} slices: {max}");
        assert!(band <= 1.25 * BAND_C / (s * s), "{s} slices: band {band}");
    }
}

/// The largest measured `max angle x slices` over the whole sphere.
const WHOLE_C: f64 = 1.215;
/// The largest measured `max angle x slices^2` in the band.
const BAND_C: f64 = 13.9;
