//! The firmware's reference scene (`examples/cortex-m/src/reference.rs`,
//! included as source) is the scene of `examples/scenes/reference-*.json`
//! and `oled.json` as `fixel-render` reads them: every constant equal, and
//! the frames it draws, in bands of any height or whole, hash to what
//! `fixel-render --hash --mode exact` prints for the files, and those of
//! `FAST_SCENES` in the fast mode to what `--mode fast` prints.
//! `scripts/firmware.sh` checks the firmware's printed hashes against that
//! same command.

#[path = "../cortex-m/src/reference.rs"]
#[allow(dead_code)]
mod reference;
#[path = "../cortex-m/src/scene.rs"]
#[allow(dead_code)]
mod scene;
#[path = "../cortex-m/src/scene3d.rs"]
#[allow(dead_code)]
mod scene3d;

use std::path::Path;

use fixel::fixed::types::{I16F16, I2F30};
use fixel::mesh::Mesh;
use fixel::pipeline::{ActiveSlot, Method, VertexSlot};
use fixel::surface::{uv_sphere, uv_sphere_counts, MeshBuf};
use fixel::{Cull, Exact, Fast, RgbaZ, Target};
use fixel_examples::hash::Fnv1a;
use fixel_examples::render::{render_world, Mode};
use fixel_examples::scene::World;
use scene3d::Binning;

/// The core's reference sphere, as `build.rs` links it into the firmware.
struct Sphere {
    positions: Vec<[I16F16; 3]>,
    normals: Vec<[I2F30; 3]>,
    indices: Vec<[u16; 3]>,
}

impl Sphere {
    fn new() -> Self {
        let counts = uv_sphere_counts(reference::STACKS, reference::SLICES);
        let mut s = Self {
            positions: vec![[I16F16::ZERO; 3]; counts.vertices],
            normals: vec![[I2F30::ZERO; 3]; counts.vertices],
            indices: vec![[0; 3]; counts.triangles],
        };
        let out = MeshBuf {
            positions: &mut s.positions,
            normals: &mut s.normals,
            indices: &mut s.indices,
        };
        uv_sphere(I16F16::ONE, reference::STACKS, reference::SLICES, out).unwrap();
        s
    }

    fn mesh(&self) -> Mesh<'_> {
        Mesh::new(&self.positions, Some(&self.normals), &self.indices).unwrap()
    }
}

fn world(name: &str) -> World {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(format!("{name}.json"));
    World::from_json_bytes(&std::fs::read(&path).unwrap()).unwrap()
}

/// Every value the firmware writes as raw bits is the scene file's.
fn assert_same_scene(world: &World, method: Method, size: (u16, u16), sphere: &Sphere) {
    assert_eq!((world.width, world.height), size);
    assert_eq!(world.background, reference::BACKGROUND);
    assert_eq!(world.core_camera().unwrap(), reference::camera().unwrap());
    assert_eq!(
        world.ambient.map(|a| I16F16::from_num(a)),
        reference::AMBIENT
    );
    assert_eq!(world.lights.len(), 1);
    assert_eq!(world.lights[0].core(), reference::LIGHT);
    assert_eq!(world.viewer.core(), reference::VIEWER);
    let [mesh] = world.meshes.as_slice() else {
        panic!("one mesh");
    };
    assert_eq!(mesh.material.core(), reference::MATERIAL);
    assert_eq!(mesh.method.core(), method);
    assert_eq!(mesh.cull, Cull::Back);
    assert_eq!(mesh.model.core(), Some(fixel::geom::Affine::IDENTITY));
    assert_eq!(mesh.data.positions, sphere.positions);
    assert_eq!(mesh.data.normals, sphere.normals);
    assert_eq!(mesh.data.indices, sphere.indices);
}

#[test]
fn the_firmware_scene_is_the_scene_files() {
    let sphere = Sphere::new();
    for (name, method) in reference::SCENES {
        let size = (reference::WIDTH, reference::HEIGHT);
        assert_same_scene(&world(name), method, size, &sphere);
    }
    let size = (reference::OLED_WIDTH, reference::OLED_HEIGHT);
    assert_same_scene(&world("oled"), Method::Gouraud, size, &sphere);
}

#[test]
fn bands_and_full_frames_hash_as_fixel_render() {
    let sphere = Sphere::new();
    let pixels = usize::from(reference::WIDTH) * usize::from(reference::HEIGHT);
    let mut storage = vec![RgbaZ::default(); pixels];
    let mut cache = vec![VertexSlot::EMPTY; sphere.positions.len()];
    for (name, method) in reference::SCENES {
        let rendered = render_world(&world(name), Mode::Exact).unwrap();
        let host = Fnv1a::of_frame(&rendered).value();
        let whole = reference::frame_hash(sphere.mesh(), method, &mut storage, &mut cache).unwrap();
        assert_eq!(whole, host, "{name}: full frame");
        // 1 and 16 are the firmware's band heights; 7 does not divide 240.
        let mut firsts = vec![0u8; reference::TRIANGLES];
        let mut active = vec![ActiveSlot::<Exact>::EMPTY; scene3d::ACTIVE_SLOTS];
        // Caches of the micro:bit's 64 slots, one slot and 3 (most vertices
        // computed again), one slot a vertex.
        for (rows, slots) in [(1, 64), (2, 1), (7, 3), (16, 482), (240, 64)] {
            let mesh = sphere.mesh();
            let binning = Binning {
                firsts: &mut firsts,
                slots: &mut active,
                cache: &mut cache[..slots],
            };
            let once = reference::banded_hash(mesh, method, rows, &mut storage, binning);
            assert_eq!(
                once.unwrap(),
                host,
                "{name}: bands of {rows} rows, set up once"
            );
        }
    }
}

#[test]
fn fast_bands_and_full_frames_hash_as_fixel_render_fast() {
    let sphere = Sphere::new();
    let pixels = usize::from(reference::WIDTH) * usize::from(reference::HEIGHT);
    let mut storage = vec![RgbaZ::default(); pixels];
    let mut cache = vec![VertexSlot::EMPTY; sphere.positions.len()];
    for (name, method) in reference::FAST_SCENES {
        assert!(reference::SCENES.contains(&(name, method)), "{name}");
        let rendered = render_world(&world(name), Mode::Fast).unwrap();
        let host = Fnv1a::of_frame(&rendered).value();
        let exact = Fnv1a::of_frame(&render_world(&world(name), Mode::Exact).unwrap()).value();
        assert_ne!(host, exact, "{name}: the modes draw the same frame");
        let mesh = sphere.mesh();
        let whole = reference::frame_hash_fast(mesh, method, &mut storage, &mut cache).unwrap();
        assert_eq!(whole, host, "{name}: full frame, fast");
        // 1 and 16 are the firmware's band heights; 7 does not divide 240.
        let mut firsts = vec![0u8; reference::TRIANGLES];
        let mut active = vec![ActiveSlot::<Fast>::EMPTY; scene3d::ACTIVE_SLOTS];
        for (rows, slots) in [(1, 64), (7, 1), (16, 3), (240, 482)] {
            let binning = Binning {
                firsts: &mut firsts,
                slots: &mut active,
                cache: &mut cache[..slots],
            };
            let once = reference::banded_hash_fast(mesh, method, rows, &mut storage, binning);
            assert_eq!(
                once.unwrap(),
                host,
                "{name}: bands of {rows} rows, set up once, fast"
            );
        }
    }
}

/// The frame is a picture of the sphere: its silhouette where the camera
/// puts it, lit brightest towards the light.
#[test]
fn the_reference_frame_shows_a_lit_sphere() {
    let rendered = render_world(&world("reference-gouraud"), Mode::Exact).unwrap();
    let (w, h) = (rendered.width(), rendered.height());
    let covered: Vec<(u16, u16)> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| rendered.pixel(x, y).unwrap().z != fixel::Z_FAR)
        .collect();
    // Radius 1 at distance 4 behind a 45-degree lens: the silhouette's
    // radius is 120 / (tan(22.5) sqrt(15)) = 74.8 pixels, area ~17,580
    // (the 32-slice polygon covers a little less).
    let area = covered.len() as f64;
    let expected = std::f64::consts::PI * 74.8f64.powi(2);
    assert!((area - expected).abs() < 0.02 * expected, "covered {area}");
    // The light travels along (-1, -1, -1), from the upper right front: the
    // upper right quadrant is brighter than the lower left one.
    let green = |x: u16, y: u16| u32::from(rendered.pixel(x, y).unwrap().color.g);
    let (c, d) = (160, 40);
    let (lit, dark) = (green(c + d, 120 - d), green(c - d, 120 + d));
    assert!(lit > dark + 50, "upper right {lit}, lower left {dark}");
}

/// The firmware's active lists hold every primitive a row of the reference
/// frame crosses: in 1-row bands none fills, and each primitive the full
/// frame draws is set up once, those it culls never.
#[test]
fn the_active_list_never_fills() {
    use fixel::pipeline::{draw_mesh, ActiveList, MeshPass};
    use fixel::target::band::Band;
    use fixel::FrameBuf;
    let sphere = Sphere::new();
    for (name, method) in reference::SCENES {
        if method == Method::Phong {
            continue; // Phong's walks are not paused.
        }
        let scene = reference::banded_scene(sphere.mesh(), method, (320, 240)).unwrap();
        let (lights, camera, draw) = (&scene.lights, &scene.camera, &scene.draw);
        let pass = MeshPass::new(&scene3d::RASTER, camera, lights, draw, 320, 240).unwrap();
        let mut full = vec![RgbaZ::default(); 320 * 240];
        let mut frame = FrameBuf::new(&mut full, 320, 240).unwrap();
        let drawn = draw_mesh(&scene3d::RASTER, &mut frame, camera, lights, draw).unwrap();
        let mut firsts = vec![0u8; reference::TRIANGLES];
        pass.first_rows(&mut firsts, None).unwrap();
        let mut slots = vec![ActiveSlot::<Exact>::EMPTY; scene3d::ACTIVE_SLOTS];
        let mut active = ActiveList::new(&mut slots);
        let mut storage = vec![RgbaZ::default(); 320];
        let mut set_up = 0;
        for y0 in 0..240 {
            let mut band = Band::new(&mut storage, 320, 240, y0, 1).unwrap();
            let stats =
                pass.draw_band_active(&scene3d::RASTER, &mut band, &mut firsts, &mut active, None);
            set_up += stats.unwrap().set_up;
        }
        println!(
            "{name}: at most {} primitives held, {set_up} set up",
            active.peak()
        );
        assert!(
            active.peak() < scene3d::ACTIVE_SLOTS,
            "{name}: the list filled"
        );
        // Every drawn primitive once; the culled ones have empty bins and
        // are never set up (no triangle of the scene is clipped).
        assert_eq!(drawn.clipped, 0, "{name}");
        assert_eq!(set_up, drawn.drawn, "{name}: each primitive set up once");
    }
}
