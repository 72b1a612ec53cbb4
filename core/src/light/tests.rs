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
    assert_eq!(s.intensity(UP, raw(1, 2, 3)), [65280, 32640, 0]);
}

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
