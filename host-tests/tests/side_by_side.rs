//! `euc` and the host tests' straightforward `f32` rasterizer against the
//! f64 oracle on the benchmark sphere: coverage, colour errors, holes and
//! overlaps, and the report's records.

use fixel_host_tests::f32raster::{self, Probe, Scene32, Target32};
use fixel_host_tests::oracle3d::{Cull, Shading};
use fixel_host_tests::report::side::{
    measure_euc, measure_f32, oracle_reference, side_by_side, EucScene, Measured,
};
use fixel_host_tests::scene3d::{benchmark_sphere, Scene3d};

const METHODS: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];

/// Both renderers on `s`, timed over one frame (the tests judge, not time).
fn both(s: &Scene3d) -> [(&'static str, Measured); 2] {
    let oracle = oracle_reference(s);
    [
        ("euc", measure_euc(s, &oracle, 1)),
        ("f32", measure_f32(s, &oracle, 1)),
    ]
}

#[test]
fn both_draw_the_benchmark_sphere_close_to_the_oracle() {
    for method in METHODS {
        for (name, m) in both(&benchmark_sphere(method)) {
            let j = &m.judgement;
            let what = format!("{name} {method:?}: {j:?}");
            // The sphere covers 17432 pixels.
            assert_eq!(j.oracle_covered, 17432, "{what}");
            // Measured: no pixel covered by one and not the other, for both
            // renderers and every method (the unsnapped silhouette never
            // crosses a pixel centre that the oracle's snapped one does not).
            // Bound: 0.1 % of the oracle's coverage.
            assert!(j.coverage_mismatches <= j.oracle_covered / 1000, "{what}");
            // Measured: 62 pixels on shared edges (0.36 %) go to the
            // neighbouring triangle, the vertices being unsnapped. Bound: 1 %.
            assert!(j.face_mismatches <= j.oracle_covered / 100, "{what}");
            let e = j.errors();
            assert_eq!(e.samples, 3 * (j.covered - j.face_mismatches), "{what}");
            let max = match method {
                // Measured 0.4953: one rounding of a face intensity that
                // f32 gets within a hundredth of a step.
                Shading::Flat => 0.51,
                // Measured 1.2526 (Gouraud) and 1.1360 (Phong): the rounding
                // plus up to 0.75 from interpolating over unsnapped vertices
                // on the thin silhouette triangles, where the intensity
                // changes fastest. Bound: 1.5.
                Shading::Gouraud | Shading::Phong => 1.5,
            };
            assert!(e.max <= max, "{what}");
            // Measured 0.219 to 0.245: mostly the final rounding, whose mean
            // is 1/4 of a step.
            assert!(e.mean() <= 0.26, "{what}");
            // Every pixel of the sphere is covered by exactly one front
            // face: measured no hole and no overlap for either renderer. On
            // this scene no pixel centre lies on an edge (the symmetric
            // meridian and the equator fall on pixel boundaries), so the
            // missing top-left rule never shows, and the two f32
            // evaluations of a shared edge never disagree in sign.
            assert_eq!(j.holes, Some(0), "{what}");
            assert_eq!(j.overlaps, Some(0), "{what}");
        }
    }
}

#[test]
fn an_odd_target_puts_shared_edges_on_pixel_centres() {
    // 321 x 241: the meridian facing the camera projects onto x = 160.5
    // and the equator onto y = 120.5, pixel centres. The inclusive edge
    // test of both renderers (no top-left rule) draws such pixels twice.
    let mut s = benchmark_sphere(Shading::Gouraud);
    s.scene.width = 321;
    s.scene.height = 241;
    let [(_, euc), (_, f32)] = both(&s);
    let (e, f) = (&euc.judgement, &f32.judgement);
    assert_eq!(e.oracle_covered, 17546);
    // Measured: 5 pixels of the silhouette differ from the oracle's; one
    // of them is inside the oracle's coverage and covered by no triangle
    // (a hole is always a coverage mismatch too).
    assert_eq!((e.coverage_mismatches, f.coverage_mismatches), (5, 5));
    assert_eq!((e.holes, f.holes), (Some(1), Some(1)));
    // Measured: the f32 rasterizer's edge functions are exactly 0 on the
    // axis-aligned shared edges, so both neighbours cover those centres:
    // 297 pixels, 149 on the meridian (column 160) and 148 on the equator
    // (row 120). euc computes its barycentric weights through a matrix
    // inverse, not exactly 0 there, so only 96 of them (77 and 19) fall in
    // both triangles.
    assert_eq!(f.overlaps, Some(297));
    assert_eq!(e.overlaps, Some(96));
}

#[test]
fn without_culling_both_counters_see_the_back_faces() {
    // A check of the counting itself: with no culling every pixel of the
    // sphere is covered by a front and a back face.
    let mut s = benchmark_sphere(Shading::Flat);
    s.meshes[0].mesh.cull = Cull::None;
    let scene = Scene32::new(&s);
    let mut target = Target32::new(scene.width, scene.height);
    let mut probe = Probe::new(target.color.len());
    f32raster::render(&scene, &mut target, Some(&mut probe));
    let euc = EucScene::new(&s).counts();
    let oracle = oracle_reference(&s);
    let covered = oracle.iter().filter(|w| w.is_some()).count();
    for counts in [&probe.counts, &euc] {
        let twice = counts.iter().filter(|&&n| n >= 2).count();
        let drawn = counts.iter().filter(|&&n| n >= 1).count();
        assert_eq!(drawn, covered);
        // Measured: every covered pixel is covered at least twice.
        assert_eq!(twice, covered);
    }
}

#[test]
fn side_by_side_gives_one_record_for_each_renderer() {
    let s = benchmark_sphere(Shading::Phong);
    let records = side_by_side("benchmark sphere", &s, "phong", 3);
    let names: Vec<&str> = records.iter().map(|r| r.renderer.as_str()).collect();
    assert_eq!(names, ["euc", "f32"]);
    for r in &records {
        assert_eq!(
            (r.method.as_str(), r.knobs.clone(), r.default),
            ("phong", None, false)
        );
        assert_eq!(r.scenes.len(), 1);
        let sc = &r.scenes[0];
        assert_eq!(sc.scene, "benchmark sphere");
        assert!(sc.median_ms > 0.0 && r.median_ms == sc.median_ms);
        assert_eq!(sc.holes_and_overlaps, Some(0));
        assert_eq!(sc.coverage_mismatches, 0);
        assert!(sc.max_error <= 1.5 && sc.mean_error <= 0.26, "{sc:?}");
    }
}
