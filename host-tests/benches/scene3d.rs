//! Frame time of the benchmark sphere (see
//! `fixel_host_tests::scene3d::benchmark_sphere`): a 960-triangle UV sphere
//! at 320 x 240, one directional light, ambient + diffuse + specular with
//! n = 32, back faces culled, shaded flat, Gouraud and Phong, in exact and
//! fast mode, without and with the vertex cache. The frame clear is part
//! of the timed work.
//!
//! Run with `cargo bench -p fixel-host-tests --bench scene3d`.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use fixel::pipeline::{draw_mesh, draw_mesh_cached, VertexSlot};
use fixel::{Exact, Fast, FrameBuf, Interpolation, Rasterizer, Rgba, RgbaZ};
use fixel_host_tests::oracle3d::Shading;
use fixel_host_tests::scene3d::benchmark_sphere;

fn frame_time<M: Interpolation>(c: &mut Criterion, mode: &str, shading: Shading) {
    let scene = benchmark_sphere(shading);
    let camera = scene.camera().expect("camera");
    let lights = scene.lights(&camera).expect("lights");
    let storage = scene.meshes[0].storage();
    let draw = scene.draw(0, &storage).expect("mesh");
    let raster = Rasterizer::<M, 4>::new();
    let mut pixels = vec![RgbaZ::cleared(Rgba::BLACK); 320 * 240];
    let name = format!("benchmark/{shading:?}/{mode}").to_lowercase();
    c.bench_function(&name, |b| {
        b.iter(|| {
            pixels.fill(RgbaZ::cleared(Rgba::BLACK));
            let mut frame = FrameBuf::new(&mut pixels, 320, 240).expect("frame");
            draw_mesh(&raster, &mut frame, &camera, &lights, &draw).expect("draws")
        })
    });
    let mut cache = vec![VertexSlot::EMPTY; storage.positions.len()];
    c.bench_function(&format!("{name}/cached"), |b| {
        b.iter(|| {
            pixels.fill(RgbaZ::cleared(Rgba::BLACK));
            let mut frame = FrameBuf::new(&mut pixels, 320, 240).expect("frame");
            draw_mesh_cached(&raster, &mut frame, &camera, &lights, &draw, &mut cache)
                .expect("draws")
        })
    });
}

fn benches(c: &mut Criterion) {
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        frame_time::<Exact>(c, "exact", shading);
        frame_time::<Fast>(c, "fast", shading);
    }
}

criterion_group! {
    name = scene3d;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = benches
}
criterion_main!(scene3d);
