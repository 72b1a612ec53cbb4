//! Draws the benchmark sphere once (frame clear included), for counting
//! instructions under `valgrind --tool=callgrind`:
//!
//! ```text
//! frame3d <flat|gouraud|phong> <exact|fast> <cached|uncached>
//! valgrind --tool=callgrind --toggle-collect='*frame3d::measured*' \
//!     target/release/frame3d gouraud fast cached
//! ```
//!
//! Only [`measured`] should be counted; building the scene happens outside.

use std::process::ExitCode;

use fixel::pipeline::{draw_mesh, draw_mesh_cached, DrawStats, MeshDraw, VertexSlot};
use fixel::{Exact, Fast, FrameBuf, Interpolation, Rasterizer, Rgba, RgbaZ};
use fixel_host_tests::oracle3d::Shading;
use fixel_host_tests::scene3d::{benchmark_sphere, Scene3d, LIGHTS};

/// The counted part: clear, then draw.
#[inline(never)]
fn measured<M: Interpolation>(
    pixels: &mut [RgbaZ],
    scene: &Scene3d,
    draw: &MeshDraw<'_>,
    cache: Option<&mut [VertexSlot]>,
) -> DrawStats {
    let camera = scene.camera().expect("camera");
    let lights: fixel::light::Lights<LIGHTS> = scene.lights(&camera).expect("lights");
    pixels.fill(RgbaZ::cleared(Rgba::BLACK));
    let mut frame = FrameBuf::new(pixels, 320, 240).expect("frame");
    let raster = Rasterizer::<M, 4>::new();
    match cache {
        Some(cache) => draw_mesh_cached(&raster, &mut frame, &camera, &lights, draw, cache),
        None => draw_mesh(&raster, &mut frame, &camera, &lights, draw),
    }
    .expect("draws")
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [shading, mode, cached] = args.as_slice() else {
        eprintln!("usage: frame3d <flat|gouraud|phong> <exact|fast> <cached|uncached>");
        return ExitCode::from(2);
    };
    let shading = match shading.as_str() {
        "flat" => Shading::Flat,
        "gouraud" => Shading::Gouraud,
        "phong" => Shading::Phong,
        other => {
            eprintln!("unknown shading {other:?}");
            return ExitCode::from(2);
        }
    };
    let scene = benchmark_sphere(shading);
    let storage = scene.meshes[0].storage();
    let draw = scene.draw(0, &storage).expect("mesh");
    let mut pixels = vec![RgbaZ::cleared(Rgba::BLACK); 320 * 240];
    let mut slots = vec![VertexSlot::EMPTY; storage.positions.len()];
    let cache = match cached.as_str() {
        "cached" => Some(&mut slots[..]),
        "uncached" => None,
        other => {
            eprintln!("unknown cache choice {other:?}");
            return ExitCode::from(2);
        }
    };
    let stats = match mode.as_str() {
        "exact" => measured::<Exact>(&mut pixels, &scene, &draw, cache),
        "fast" => measured::<Fast>(&mut pixels, &scene, &draw, cache),
        other => {
            eprintln!("unknown mode {other:?}");
            return ExitCode::from(2);
        }
    };
    let covered = pixels.iter().filter(|p| p.z != fixel::Z_FAR).count();
    println!("{stats:?} pixels={covered}");
    ExitCode::SUCCESS
}
