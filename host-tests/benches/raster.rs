//! Fill rate and triangle rate of the rasterizer on a 320 x 240 frame.
//!
//! Two workloads (see `workload/mod.rs`): 1,000 seeded random triangles of
//! about 100 covered pixels each, and the whole screen as two triangles.
//! Each is drawn flat and Gouraud, with depth, in exact and fast mode. The
//! throughput is the number of pixels written (every covered sample passes
//! the depth test: the frame is cleared outside the timed part and the
//! triangles come front to back), so criterion reports pixels per second;
//! triangles per second is the workload's triangle count over the same time
//! (`scripts/bench-summary.py` prints both).
//!
//! Run with `cargo bench -p fixel-host-tests --bench raster`.

mod workload;

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use fixel::{Exact, Fast, Interpolation, Shading};
use workload::Workload;

fn bench_workload(c: &mut Criterion, w: &Workload) {
    let mut group = c.benchmark_group(format!(
        "{}_{}tri_{}px",
        w.name,
        w.triangles.len(),
        w.pixels
    ));
    group.throughput(Throughput::Elements(w.pixels));
    let clean = workload::cleared();
    let mut case =
        |id: &str, draw: fn(&mut fixel::FrameBuf<'_>, &Workload, Shading), shading: Shading| {
            group.bench_function(id, |b| {
                b.iter_batched_ref(
                    || clean.clone(),
                    |storage| draw(&mut workload::frame(storage), w, shading),
                    BatchSize::PerIteration,
                )
            });
        };
    fn with<M: Interpolation>(f: &mut fixel::FrameBuf<'_>, w: &Workload, s: Shading) {
        workload::draw::<M>(f, w, s);
    }
    case("flat_z/exact", with::<Exact>, Shading::Flat);
    case("flat_z/fast", with::<Fast>, Shading::Flat);
    case("gouraud_z/exact", with::<Exact>, Shading::Gouraud);
    case("gouraud_z/fast", with::<Fast>, Shading::Gouraud);
    group.finish();
}

fn raster(c: &mut Criterion) {
    let random = workload::random(1000, 100.0);
    let screen = workload::screen();
    for w in [&random, &screen] {
        println!(
            "workload {}: {} triangles, {} pixels written",
            w.name,
            w.triangles.len(),
            w.pixels
        );
        bench_workload(c, w);
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = raster
}
criterion_main!(benches);
