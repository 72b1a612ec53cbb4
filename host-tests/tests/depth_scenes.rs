//! Whole scenes with the depth test: the exact mode's frame is the oracle's,
//! pixel for pixel (R, G, B, A and Z), for random overlapping triangles.

use fixel::{Exact, FrameBuf, Interpolation, Rasterizer, Rgba, RgbaZ, Target};
use fixel_host_tests::compare::{compare_frames, FrameReport};
use fixel_host_tests::generate::{Generated, TriangleGen};
use fixel_host_tests::oracle::{OracleFrame, Triangle};

const BACKGROUND: Rgba = Rgba::new(3, 5, 8, 255);

/// Draws `scenes` scenes of up to `max_triangles` triangles with the core
/// (mode `M`) and the oracle, and returns the summed comparison.
fn scenes<M: Interpolation, const S: u32>(
    seed: u64,
    (w, h): (u16, u16),
    scenes: usize,
    max_triangles: usize,
) -> FrameReport {
    let mut gen = TriangleGen::new(seed, w, h, S);
    // The far plane itself is a legal vertex depth here: such fragments
    // never pass against a cleared pixel.
    gen.max_z = u16::MAX;
    let mut storage = vec![RgbaZ::cleared(BACKGROUND); usize::from(w) * usize::from(h)];
    let raster = Rasterizer::<M, S>::new();
    let mut total = FrameReport::default();
    let (mut drawn, mut passed, mut failed) = (0, 0, 0);
    for scene in 0..scenes {
        let mut core = FrameBuf::new(&mut storage, w, h).expect("sized");
        core.clear(BACKGROUND);
        let mut oracle = OracleFrame::new(w, h, S, BACKGROUND.to_array());
        let n = 1 + (scene * 7919) % max_triangles;
        let mut previous: Option<Generated> = None;
        for k in 0..n {
            let mut g = gen.next_any();
            // Now and then the previous triangle again in other colors: equal
            // depths must not pass the strict test.
            if let (Some(p), true) = (previous, k % 5 == 4) {
                g.vertices = p.vertices.map(|mut v| {
                    v.color = Rgba::new(v.color.g, v.color.b, v.color.a, v.color.r);
                    v
                });
            }
            let got = raster.draw(&mut core, &g.vertices, g.shading);
            let want = oracle.draw(&Triangle::from_core(&g.vertices, g.shading));
            assert_eq!(
                got,
                want.map_err(|e| e.to_core()),
                "scene {scene} triangle {k}: {g:?}"
            );
            drawn += usize::from(got.is_ok());
            previous = Some(g);
        }
        let (p, f) = oracle.depth_tests();
        (passed, failed) = (passed + p, failed + f);
        let report = compare_frames(&core, &oracle);
        if report.differing > 0 {
            println!("scene {scene} of S={S} {w}x{h} differs:\n{report}");
        }
        total.merge(&report);
    }
    println!(
        "S={S} {w}x{h}: {scenes} scenes, {drawn} triangles drawn, {passed} fragments passed \
         and {failed} failed the depth test: {total}"
    );
    // The depth test decided often both ways.
    assert!(
        passed > 1000 && failed > 1000,
        "{passed} passed, {failed} failed"
    );
    total
}

fn assert_identical(r: &FrameReport) {
    assert_eq!(
        r.differing, 0,
        "exact frames differ from the oracle's:\n{r}"
    );
    assert!(r.pixels > 0);
}

#[test]
fn exact_frames_equal_the_oracle_s4() {
    assert_identical(&scenes::<Exact, 4>(0xdee9_0004, (64, 48), 300, 40));
    assert_identical(&scenes::<Exact, 4>(0xdee9_1004, (33, 17), 600, 25));
}

#[test]
fn exact_frames_equal_the_oracle_s6_s8() {
    assert_identical(&scenes::<Exact, 6>(0xdee9_0006, (64, 48), 150, 40));
    assert_identical(&scenes::<Exact, 8>(0xdee9_0008, (33, 17), 300, 25));
    assert_identical(&scenes::<Exact, 5>(0xdee9_0005, (7, 5), 300, 12));
}
