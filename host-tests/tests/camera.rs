//! The core's look-at and affine composition against f64.

use fixel::camera::look_at;
use fixel::fixed::types::I32F32;
use fixel::geom::Affine;
use fixel_host_tests::oracle3d::{Camera, Projection};
use glam::{DMat4, DVec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn q(v: DVec3) -> [I32F32; 3] {
    v.to_array().map(I32F32::from_num)
}

fn back(v: [I32F32; 3]) -> DVec3 {
    DVec3::from_array(v.map(|c| c.to_num()))
}

fn random_point(rng: &mut impl Rng, r: f64) -> DVec3 {
    DVec3::new(
        rng.random_range(-r..=r),
        rng.random_range(-r..=r),
        rng.random_range(-r..=r),
    )
}

/// Each rotation entry within 12 * 2^-30 of f64's (f and s are unit
/// vectors good to 3 LSB of I2F30, u = s x f adds both), each translation
/// entry within 3 times that times |eye| (a dot product of an axis with
/// the eye) plus one rounding.
#[test]
fn look_at_matches_f64() {
    let mut rng = Pcg64::seed_from_u64(11);
    let (mut max_rot, mut max_t) = (0.0f64, 0.0f64);
    for _ in 0..20_000 {
        let scale = [1.0, 100.0, 10_000.0][rng.random_range(0..3)];
        let eye = DVec3::from_array(q(random_point(&mut rng, scale)).map(|c| c.to_num()));
        let target = DVec3::from_array(q(random_point(&mut rng, scale)).map(|c| c.to_num()));
        let up = DVec3::from_array(q(random_point(&mut rng, 1.0)).map(|c| c.to_num()));
        let f = (target - eye).normalize();
        if (target - eye).length() < 1e-3 || f.cross(up).length() < 1e-3 {
            continue;
        }
        let core = look_at(q(eye), q(target), q(up)).expect("valid camera");
        let want = Camera {
            eye,
            target,
            up,
            projection: Projection::Orthographic {
                height: 1.0,
                near: 0.0,
                far: 1.0,
            },
        }
        .view();
        for (i, row) in core.rows().iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                let err = (e.to_num::<f64>() - want.col(j)[i]).abs();
                if j < 3 {
                    max_rot = max_rot.max(err / 2f64.powi(-30));
                } else {
                    max_t = max_t.max(err / (2f64.powi(-30) * eye.length().max(1.0)));
                }
            }
        }
    }
    println!(
        "look_at: rotation max {max_rot:.3} x 2^-30, translation max {max_t:.3} x 2^-30 |eye|"
    );
    assert!(max_rot <= 12.0, "rotation entries {max_rot} x 2^-30 off");
    assert!(
        max_t <= 3.0 * 12.0 + 1.0,
        "translation {max_t} x 2^-30 |eye| off"
    );
}

/// Composition and application round each entry once: within 2^-32 of the
/// f64 product of the same (quantized) matrices, plus the propagated
/// roundings of the inner results.
#[test]
fn composed_transforms_match_f64() {
    let mut rng = Pcg64::seed_from_u64(12);
    let mut max = 0.0f64;
    for _ in 0..20_000 {
        let mut rows = [[I32F32::ZERO; 4]; 3];
        let mut m = [[0.0f64; 4]; 4];
        let mut rows_b = rows;
        let mut mb = m;
        for (r, (rr, rb)) in rows.iter_mut().zip(rows_b.iter_mut()).enumerate() {
            for c in 0..4 {
                let range = if c == 3 { 50.0 } else { 3.0 };
                rr[c] = I32F32::from_num(rng.random_range(-range..=range));
                rb[c] = I32F32::from_num(rng.random_range(-range..=range));
                m[c][r] = rr[c].to_num();
                mb[c][r] = rb[c].to_num();
            }
        }
        m[3][3] = 1.0;
        mb[3][3] = 1.0;
        let (a, b) = (Affine::from_rows(rows), Affine::from_rows(rows_b));
        let (fa, fb) = (
            DMat4::from_cols_array_2d(&m),
            DMat4::from_cols_array_2d(&mb),
        );
        let p = random_point(&mut rng, 20.0);
        let p = back(q(p));
        let core = back(a.then(&b).unwrap().point(q(p)).unwrap());
        let want = (fb * fa).transform_point3(p);
        // Entries of b a are within 2^-32 (half an LSB each, rounded), and
        // applying them to |p| <= 35 adds up to 4 * 35 * 2^-33 plus one
        // rounding.
        let err = (core - want).abs().max_element() / 2f64.powi(-32);
        max = max.max(err);
    }
    println!("composed transforms: max {max:.2} x 2^-32");
    assert!(max <= 3.0 * 35.0 + 2.0, "{max} x 2^-32");
}
