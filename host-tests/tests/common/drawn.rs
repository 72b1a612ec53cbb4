//! Drawing generated surfaces through the core's pipeline: a counting
//! of the primitives that write each pixel, front faces against back faces,
//! and the comparison with the oracle (shared by the surface tests).

use fixel::fixed::types::{I16F16, I2F30};
use fixel::pipeline::{MeshDraw, MeshPass};
use fixel::surface::{Counts, MeshBuf, SurfaceError};
use fixel::{Cull as CoreCull, Exact, FrameBuf, Rasterizer, Rgba, RgbaZ, Target};
use fixel_host_tests::oracle3d::{
    Camera, Cull, Light, Mesh as OracleMesh, Projection, Scene, Shading, Viewer,
};
use fixel_host_tests::scene3d::{compare, material, Scene3d};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// A generated mesh in owned storage.
#[derive(Clone, Debug)]
pub struct Gen {
    pub positions: Vec<[I16F16; 3]>,
    pub normals: Vec<[I2F30; 3]>,
    pub indices: Vec<[u16; 3]>,
}

impl Gen {
    /// Runs `f` on storage of exactly `counts` and checks it fills it.
    pub fn new(
        counts: Counts,
        f: impl FnOnce(MeshBuf<'_>) -> Result<Counts, SurfaceError>,
    ) -> Self {
        let mut g = Gen {
            positions: vec![[I16F16::MAX; 3]; counts.vertices],
            normals: vec![[I2F30::MAX; 3]; counts.vertices],
            indices: vec![[u16::MAX; 3]; counts.triangles],
        };
        let out = MeshBuf {
            positions: &mut g.positions,
            normals: &mut g.normals,
            indices: &mut g.indices,
        };
        assert_eq!(f(out), Ok(counts));
        for t in &g.indices {
            for &i in t {
                assert!(usize::from(i) < counts.vertices, "index {i} out of range");
            }
        }
        g
    }

    pub fn position(&self, i: usize) -> DVec3 {
        DVec3::from_array(self.positions[i].map(|c| c.to_num()))
    }

    pub fn normal(&self, i: usize) -> DVec3 {
        DVec3::from_array(self.normals[i].map(|c| c.to_num()))
    }

    /// The oracle's mesh with exactly these values.
    pub fn oracle(&self, shading: Shading) -> OracleMesh {
        let m = material(0.15, 0.6, 0.4, 12, DVec3::new(0.9, 0.6, 0.3));
        OracleMesh::new(
            (0..self.positions.len())
                .map(|i| self.position(i))
                .collect(),
            (0..self.normals.len()).map(|i| self.normal(i)).collect(),
            self.indices.iter().map(|t| t.map(u32::from)).collect(),
            m,
            shading,
            Cull::Back,
        )
    }
}

/// A scene looking at the origin from `distance` in a random direction,
/// far enough that no surface of radius up to 1.6 reaches the near plane.
pub fn scene(rng: &mut Pcg64) -> Scene {
    let dir = DVec3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    )
    .normalize();
    let mut up = DVec3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        1.0,
    );
    while up.normalize().cross(dir).length() < 0.3 {
        up = DVec3::new(
            rng.random_range(-1.0..1.0),
            1.0,
            rng.random_range(-1.0..1.0),
        );
    }
    let projection = if rng.random_bool(0.7) {
        Projection::Perspective {
            fov_y_deg: rng.random_range(35.0..70.0),
            near: 0.5,
            far: 40.0,
        }
    } else {
        Projection::Orthographic {
            height: rng.random_range(3.5..6.0),
            near: 0.5,
            far: 40.0,
        }
    };
    let target = DVec3::new(
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.3..0.3),
    );
    Scene {
        width: rng.random_range(40..=96),
        height: rng.random_range(30..=72),
        subpixel_bits: if rng.random_bool(0.7) { 4 } else { 6 },
        camera: Camera {
            eye: target + dir * rng.random_range(3.0..6.0),
            target,
            up,
            projection,
        },
        ambient: DVec3::splat(0.2),
        lights: vec![Light::Directional {
            direction: DVec3::new(-0.3, -1.0, -0.5),
            color: DVec3::splat(0.8),
        }],
        viewer: Viewer::Infinite,
    }
}

/// Per pixel, how many primitives of `s`'s mesh wrote it with the culling
/// rule `cull`.
fn counts<const S: u32>(s: &Scene3d, cull: CoreCull) -> Vec<u32> {
    let (w, h) = (s.scene.width, s.scene.height);
    let raster = Rasterizer::<Exact, S>::new();
    let camera = s.camera().expect("camera");
    let lights = s.lights(&camera).expect("lights");
    let storage = s.meshes[0].storage();
    let draw = MeshDraw {
        cull,
        ..s.draw(0, &storage).expect("mesh")
    };
    let pass = MeshPass::new(&raster, &camera, &lights, &draw, w, h).expect("pass");
    let bg = RgbaZ::cleared(Rgba::new(0, 0, 0, 0));
    let mut pixels = vec![bg; usize::from(w) * usize::from(h)];
    let mut count = vec![0u32; pixels.len()];
    let mut frame = FrameBuf::new(&mut pixels, w, h).expect("frame");
    pass.for_each(|prim| {
        let drawn = pass.draw(&raster, &mut frame, prim)?;
        if drawn {
            let xs = prim.positions.map(|p| p.x.to_num::<f64>());
            let ys = prim.positions.map(|p| p.y.to_num::<f64>());
            let x0 = (xs.iter().copied().fold(f64::MAX, f64::min).floor().max(0.0)) as u16;
            let x1 = (xs.iter().copied().fold(f64::MIN, f64::max).ceil() as i64)
                .clamp(0, i64::from(w)) as u16;
            let y0 = (ys.iter().copied().fold(f64::MAX, f64::min).floor().max(0.0)) as u16;
            let y1 = (ys.iter().copied().fold(f64::MIN, f64::max).ceil() as i64)
                .clamp(0, i64::from(h)) as u16;
            for y in y0.min(h)..y1 {
                let row = frame.row_mut(y);
                for x in x0.min(w)..x1 {
                    if row[usize::from(x)] != bg {
                        count[usize::from(y) * usize::from(w) + usize::from(x)] += 1;
                        row[usize::from(x)] = bg;
                    }
                }
            }
        }
        Ok(drawn)
    })
    .expect("in range");
    // Nothing was written outside the bounding boxes.
    assert!(pixels.iter().all(|p| *p == bg));
    count
}

/// Draws `g` from `cameras` random cameras: the front faces (back faces
/// culled) and the back faces (front culled) cover every pixel equally
/// often, which a hole or an overlap would break (a ray from the eye
/// crosses a closed surface as often inwards as outwards, and the
/// rasterizer samples shared edges once); for a convex surface that count
/// is at most 1. Then the same scene against the oracle: the same pixels,
/// the same Z and colors within the pipeline's bounds.
pub fn render(name: &str, g: &Gen, convex: bool, cameras: usize, seed: u64) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let (mut inside, mut covered, mut color_max) = (0usize, 0usize, 0f64);
    for c in 0..cameras {
        let shading = [Shading::Flat, Shading::Gouraud, Shading::Phong][c % 3];
        let s = Scene3d::new(scene(&mut rng), vec![g.oracle(shading)]);
        let (front, back) = match s.scene.subpixel_bits {
            4 => (
                counts::<4>(&s, CoreCull::Back),
                counts::<4>(&s, CoreCull::Front),
            ),
            _ => (
                counts::<6>(&s, CoreCull::Back),
                counts::<6>(&s, CoreCull::Front),
            ),
        };
        for (i, (f, b)) in front.iter().zip(&back).enumerate() {
            let (x, y) = (
                i % usize::from(s.scene.width),
                i / usize::from(s.scene.width),
            );
            assert_eq!(
                f, b,
                "{name}, camera {c}: pixel ({x}, {y}) front {f} back {b}"
            );
            if convex {
                assert!(
                    *f <= 1,
                    "{name}, camera {c}: pixel ({x}, {y}) covered {f} times"
                );
            }
            inside += usize::from(*f > 0);
        }
        let cmp = compare::<Exact>(&s);
        assert_eq!(
            cmp.primitive_mismatches, 0,
            "{name}, camera {c}: primitives differ"
        );
        assert_eq!(
            cmp.coverage_mismatches, 0,
            "{name}, camera {c}: coverage differs"
        );
        assert_eq!(cmp.z_mismatches, 0, "{name}, camera {c}: Z differs");
        assert_eq!(cmp.alpha_mismatches, 0);
        let bound = if shading == Shading::Phong { 2.0 } else { 1.0 };
        for m in &cmp.colors {
            assert!(m.max <= bound, "{name}, camera {c}: color error {}", m.max);
            color_max = color_max.max(m.max);
        }
        covered += cmp.covered;
    }
    println!(
        "{name}: {cameras} cameras, {inside} pixels inside the silhouettes covered equally by \
         front and back faces; {covered} pixels as the oracle, color max {color_max:.3} LSB"
    );
    assert!(inside > 100 * cameras, "{name}: too few pixels to judge");
}
