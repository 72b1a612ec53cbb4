//! The whole 3D pipeline: arbitrary meshes (positions and normals from raw
//! bits, indices possibly out of range), materials, lights up to (and past)
//! the capacity, cameras, model transforms, methods and culling rules.
//!
//! Invariants checked:
//! - `Mesh::new`, `look_at`, `Lights::new` and `draw_mesh` return typed
//!   errors (`MeshError`, `CameraError`, `LightError`, `DrawError`), each
//!   for its stated reason where that can be checked from the inputs;
//! - the pipeline asks only for rows inside the target;
//! - where a draw succeeds, every pixel written passed the depth test (its
//!   Z decreased) and carries the material's alpha; drawing the mesh again
//!   changes nothing; the vertex-cached draw writes the same frame, and so
//!   do bands of 1 to 3 rows with each primitive set up once
//!   (`MeshPass::draw_band_active`, a list of two slots).
#![no_main]

use fixel::camera::{look_at, CameraError, Projection};
use fixel::fixed::types::{I16F16, I2F30, I32F32};
use fixel::geom::Affine;
use fixel::light::{Light, LightError, Lights, Material, Viewer};
use fixel::mesh::{Mesh, MeshError};
use fixel::pipeline::{
    draw_mesh, draw_mesh_cached, ActiveList, ActiveSlot, Camera, DrawError, MeshDraw, MeshPass,
    Method, VertexSlot,
};
use fixel::target::band::Band;
use fixel::{Cull, Exact, Fast, Interpolation, Rasterizer, Rgba, RgbaZ, Target};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

/// Lights the pass is built for; up to three are given, so one too many
/// is possible.
const CAPACITY: usize = 2;

/// A number given either as raw bits or as a small value of the same
/// format (most interesting geometry is small).
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Num {
    /// Raw bits of the format.
    Raw(i64),
    /// `v / 256` in the format's units.
    Small(i16),
    /// `v` units of the format's resolution.
    Tiny(i8),
}

impl Num {
    /// As raw bits of a format with `frac` fraction bits, saturated to
    /// `i32` when `narrow`.
    fn bits(self, frac: u32, narrow: bool) -> i64 {
        let v = match self {
            Num::Raw(b) => b,
            Num::Small(v) => i64::from(v) << (frac - 8),
            Num::Tiny(v) => i64::from(v),
        };
        if narrow {
            v.clamp(i64::from(i32::MIN), i64::from(i32::MAX))
        } else {
            v
        }
    }
    fn i16f16(self) -> I16F16 {
        I16F16::from_bits(self.bits(16, true) as i32)
    }
    fn i2f30(self) -> I2F30 {
        I2F30::from_bits(self.bits(30, true) as i32)
    }
    fn i32f32(self) -> I32F32 {
        I32F32::from_bits(self.bits(32, false))
    }
}

/// A coefficient or colour meant to lie in [0, 1]: mostly in range.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Unit {
    In(u16),
    One,
    Any(Num),
}

impl Unit {
    fn get(self) -> I16F16 {
        match self {
            Unit::In(v) => I16F16::from_bits(i32::from(v)),
            Unit::One => I16F16::ONE,
            Unit::Any(n) => n.i16f16(),
        }
    }
}

#[derive(Arbitrary, Debug)]
struct RawMaterial {
    ka: Unit,
    kd: Unit,
    ks: Unit,
    n: u16,
    ambient: [Unit; 3],
    diffuse: [Unit; 3],
    specular: [Unit; 3],
    alpha: u8,
}

#[derive(Arbitrary, Debug)]
enum RawLight {
    Directional {
        direction: [Num; 3],
        color: [Unit; 3],
    },
    Point {
        position: [Num; 3],
        color: [Unit; 3],
        attenuation: [Num; 3],
    },
}

#[derive(Arbitrary, Debug)]
enum RawProjection {
    Perspective { focal: Num, near: Num, far: Num },
    Orthographic { height: Num, near: Num, far: Num },
}

#[derive(Arbitrary, Debug)]
enum RawModel {
    Identity,
    Translation([Num; 3]),
    Scale([Num; 3]),
    Rows([[Num; 4]; 3]),
}

#[derive(Arbitrary, Debug)]
struct Input {
    positions: Vec<[Num; 3]>,
    normals: Option<Vec<[Num; 3]>>,
    indices: Vec<[u16; 3]>,
    material: RawMaterial,
    ambient: [Unit; 3],
    lights: Vec<RawLight>,
    infinite_viewer: bool,
    eye: [Num; 3],
    target: [Num; 3],
    up: [Num; 3],
    projection: RawProjection,
    model: RawModel,
    method: u8,
    cull: u8,
    exact: bool,
    fine: bool,
    width: u8,
    height: u8,
}

/// A target that checks the pipeline asks only for rows inside it.
struct Checked {
    width: u16,
    height: u16,
    pixels: Vec<RgbaZ>,
}

impl Target for Checked {
    fn width(&self) -> u16 {
        self.width
    }
    fn height(&self) -> u16 {
        self.height
    }
    fn row(&self, y: u16) -> &[RgbaZ] {
        assert!(y < self.height, "row {y} read outside the target");
        let w = usize::from(self.width);
        &self.pixels[usize::from(y) * w..][..w]
    }
    fn row_mut(&mut self, y: u16) -> &mut [RgbaZ] {
        assert!(y < self.height, "row {y} written outside the target");
        let w = usize::from(self.width);
        &mut self.pixels[usize::from(y) * w..][..w]
    }
}

/// The frame drawn in bands with each primitive set up once (a list of two
/// slots, so that most fill it and are taken up again) is `frame`, pixel for
/// pixel, in bands of 1 to 3 rows, with a vertex cache of 1 to 3 slots
/// (fewer than most meshes' vertices) shared by the first rows and the
/// bands.
fn bands_equal_frame<M: Interpolation, const S: u32>(
    raster: &Rasterizer<M, S>,
    frame: &Checked,
    camera: &Camera,
    lights: &Lights<CAPACITY>,
    draw: &MeshDraw<'_>,
    background: Rgba,
) {
    let (w, h) = (frame.width, frame.height);
    if w == 0 || h == 0 {
        return; // No band of an empty frame.
    }
    let pass = MeshPass::new(raster, camera, lights, draw, w, h).expect("the full frame's pass");
    for rows in 1..=3u16 {
        let mut firsts = vec![0u16; draw.mesh.len()];
        let mut cache = vec![VertexSlot::EMPTY; usize::from(rows)];
        pass.first_rows(&mut firsts, Some(&mut cache))
            .expect("the full frame's bin pass");
        let mut slots = [ActiveSlot::<M>::EMPTY; 2];
        let mut active = ActiveList::new(&mut slots);
        let mut storage = vec![RgbaZ::default(); usize::from(w) * usize::from(rows)];
        for y0 in (0..h).step_by(usize::from(rows)) {
            let mut band = Band::new(&mut storage, w, h, y0, rows).expect("a band of the frame");
            band.clear(background);
            pass.draw_band_active(
                raster,
                &mut band,
                &mut firsts,
                &mut active,
                Some(&mut cache),
            )
            .expect("the full frame's draw");
            for y in band.rows() {
                assert_eq!(
                    band.row(y),
                    Some(frame.row(y)),
                    "row {y} in bands of {rows}"
                );
            }
        }
        assert!(active.is_empty(), "primitives left after the frame");
    }
}

fn vec3(v: [Num; 3]) -> [I32F32; 3] {
    v.map(Num::i32f32)
}

fn run<M: Interpolation, const S: u32>(
    input: &Input,
    camera: &Camera,
    lights: &Lights<CAPACITY>,
    draw: &MeshDraw<'_>,
) {
    let (w, h) = (u16::from(input.width % 33), u16::from(input.height % 25));
    let background = Rgba::new(1, 2, 3, 4);
    let fresh = || Checked {
        width: w,
        height: h,
        pixels: vec![RgbaZ::cleared(background); usize::from(w) * usize::from(h)],
    };
    let raster = Rasterizer::<M, S>::new();
    let mut frame = fresh();
    let result = draw_mesh(&raster, &mut frame, camera, lights, draw);
    let mut cache = vec![VertexSlot::default(); draw.mesh.positions().len()];
    let mut cached = fresh();
    let cached_result = draw_mesh_cached(&raster, &mut cached, camera, lights, draw, &mut cache);
    assert_eq!(result, cached_result, "the cached draw reports otherwise");
    assert_eq!(
        frame.pixels, cached.pixels,
        "the cached draw writes another frame"
    );
    match result {
        Err(DrawError::MissingNormals) => {
            assert!(draw.mesh.normals().is_none() && draw.method != Method::Flat)
        }
        Err(DrawError::OutOfRange { triangle }) => assert!(triangle < draw.mesh.len()),
        Err(DrawError::CacheTooSmall { .. })
        | Err(DrawError::BinsTooSmall { .. })
        | Err(DrawError::RowsTooMany { .. }) => {
            panic!("{result:?} from a draw without bins and a full cache")
        }
        Err(DrawError::MethodDisabled(m)) => {
            panic!("{result:?}: the fuzzed build carries every method, {m:?} too")
        }
        Err(DrawError::Camera(_) | DrawError::Light(_) | DrawError::Raster(_)) => {
            // Checked before any triangle: nothing written.
            assert!(
                frame
                    .pixels
                    .iter()
                    .all(|p| *p == RgbaZ::cleared(background)),
                "{result:?} after pixels were written"
            );
        }
        Ok(stats) => {
            assert!(stats.triangles <= draw.mesh.len() && stats.drawn <= 8 * draw.mesh.len());
        }
    }
    let written = |f: &Checked| -> Vec<usize> {
        f.pixels
            .iter()
            .enumerate()
            .filter(|(_, p)| **p != RgbaZ::cleared(background))
            .map(|(k, _)| k)
            .collect()
    };
    for k in written(&frame) {
        let p = frame.pixels[k];
        assert!(
            p.z < fixel::Z_FAR,
            "pixel {k} written without passing the depth test"
        );
        assert_eq!(
            p.color.a, draw.material.alpha,
            "pixel {k}: alpha not the material's"
        );
    }
    if result.is_ok() {
        bands_equal_frame(&raster, &frame, camera, lights, draw, background);
        let before = frame.pixels.clone();
        let again = draw_mesh(&raster, &mut frame, camera, lights, draw);
        assert_eq!(again, result);
        assert_eq!(
            before, frame.pixels,
            "drawing the mesh again changed the frame"
        );
    }
}

fuzz_target!(|input: Input| {
    if input.positions.len() > 8 || input.indices.len() > 6 || input.lights.len() > CAPACITY + 1 {
        return;
    }
    let positions: Vec<[I16F16; 3]> = input.positions.iter().map(|p| p.map(Num::i16f16)).collect();
    let normals: Option<Vec<[I2F30; 3]>> = input
        .normals
        .as_ref()
        .map(|n| n.iter().map(|v| v.map(Num::i2f30)).collect());
    let mesh = match Mesh::new(&positions, normals.as_deref(), &input.indices) {
        Ok(m) => m,
        Err(MeshError::TooManyVertices { .. }) => unreachable!("at most 8 vertices"),
        Err(MeshError::NormalCount {
            positions: p,
            normals: n,
        }) => {
            assert!(p != n && p == positions.len());
            return;
        }
        Err(MeshError::IndexOutOfRange { triangle, index }) => {
            assert!(usize::from(index) >= positions.len());
            assert!(input.indices[triangle].contains(&index));
            // The triangles before it are all in range.
            assert!(input.indices[..triangle]
                .iter()
                .flatten()
                .all(|&i| usize::from(i) < positions.len()));
            return;
        }
    };
    let view = match look_at(vec3(input.eye), vec3(input.target), vec3(input.up)) {
        Ok(v) => v,
        Err(e) => {
            assert!(matches!(
                e,
                CameraError::EyeAtTarget | CameraError::UpParallel | CameraError::OutOfRange
            ));
            if vec3(input.eye) == vec3(input.target) {
                assert_eq!(e, CameraError::EyeAtTarget);
            }
            return;
        }
    };
    let projection = match input.projection {
        RawProjection::Perspective { focal, near, far } => Projection::Perspective {
            focal: focal.i32f32(),
            near: near.i32f32(),
            far: far.i32f32(),
        },
        RawProjection::Orthographic { height, near, far } => Projection::Orthographic {
            height: height.i32f32(),
            near: near.i32f32(),
            far: far.i32f32(),
        },
    };
    let camera = Camera { view, projection };
    let lights: Vec<Light> = input
        .lights
        .iter()
        .map(|l| match *l {
            RawLight::Directional { direction, color } => Light::Directional {
                direction: vec3(direction),
                color: color.map(Unit::get),
            },
            RawLight::Point {
                position,
                color,
                attenuation,
            } => Light::Point {
                position: vec3(position),
                color: color.map(Unit::get),
                attenuation: attenuation.map(Num::i16f16),
            },
        })
        .collect();
    let viewer = if input.infinite_viewer {
        Viewer::Infinite
    } else {
        Viewer::Local
    };
    let ambient = input.ambient.map(Unit::get);
    let lights = match Lights::<CAPACITY>::new(ambient, &lights, viewer, &view) {
        Ok(l) => l,
        Err(e) => {
            if lights.len() > CAPACITY {
                assert_eq!(e, LightError::TooManyLights);
            } else {
                assert_ne!(e, LightError::TooManyLights);
                assert_ne!(e, LightError::ExponentTooLarge);
            }
            return;
        }
    };
    let m = &input.material;
    let material = Material {
        ka: m.ka.get(),
        kd: m.kd.get(),
        ks: m.ks.get(),
        n: u32::from(m.n),
        ambient_color: m.ambient.map(Unit::get),
        diffuse_color: m.diffuse.map(Unit::get),
        specular_color: m.specular.map(Unit::get),
        alpha: m.alpha,
    };
    let num = |n: Num| n.i32f32();
    let model = match input.model {
        RawModel::Identity => Affine::IDENTITY,
        RawModel::Translation(t) => Affine::translation(vec3(t)),
        RawModel::Scale(s) => Affine::scale(vec3(s)),
        RawModel::Rows(r) => Affine::from_rows(r.map(|row| row.map(num))),
    };
    let method = match input.method % 3 {
        0 => Method::Flat,
        1 => Method::Gouraud,
        _ => Method::Phong,
    };
    let cull = match input.cull % 3 {
        0 => Cull::None,
        1 => Cull::Back,
        _ => Cull::Front,
    };
    let draw = MeshDraw {
        mesh,
        model,
        material,
        method,
        cull,
    };
    match (input.exact, input.fine) {
        (true, false) => run::<Exact, 4>(&input, &camera, &lights, &draw),
        (false, false) => run::<Fast, 4>(&input, &camera, &lights, &draw),
        (true, true) => run::<Exact, 6>(&input, &camera, &lights, &draw),
        (false, true) => run::<Fast, 6>(&input, &camera, &lights, &draw),
    }
});
