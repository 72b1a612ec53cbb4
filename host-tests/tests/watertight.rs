//! Watertightness: meshes drawn triangle by triangle cover every pixel inside
//! their outline exactly once and nothing outside it, for 4, 6 and 8
//! subpixel bits in both interpolation modes.
//!
//! Grids (regular, on pixel centers and corners, jittered off the subpixel
//! grid, with randomly flipped diagonals), fans around a shared vertex (on a
//! pixel center, on a pixel corner, anywhere), triangle strips and large
//! polygons fanned from a center or corner outside the screen. Every interior
//! edge is drawn by both its neighbours, each triangle in a random vertex
//! order. See `common/count.rs` for how the expected pixels follow from the
//! outline alone.

#[path = "common/count.rs"]
mod count;
#[path = "common/mesh.rs"]
mod mesh;

use fixel::{Exact, Fast, Interpolation};
use rand::SeedableRng;
use rand_pcg::Pcg64;

use count::{check, Stats};
use mesh::{arc_strip, at, corner_fan, fan, ring, strip, wedge, zigzag, Diagonals, Grid, Mesh};

/// Every test frame: 40 x 30 pixels, center (20, 15). At 8 subpixel bits the
/// guard band is 64 pixels around the center, so every vertex below stays in
/// x -44..84, y -49..79.
const W: u16 = 40;
const H: u16 = 30;

/// Checks `meshes` in one configuration on a `w x h` frame, collecting every
/// failure.
fn run<M: Interpolation, const S: u32>(
    meshes: &[Mesh],
    (w, h): (u16, u16),
    seed: u64,
    stats: &mut Stats,
    failures: &mut Vec<String>,
) {
    let mut rng = Pcg64::seed_from_u64(seed ^ u64::from(S));
    for m in meshes {
        match check::<M, S>(m, w, h, &mut rng) {
            Ok(s) => {
                // A mesh that covers nothing proves nothing.
                assert!(s.inside > 0, "{} covers no pixel", m.name);
                *stats += s;
            }
            Err(e) => failures.push(e),
        }
    }
}

/// Checks `meshes` for S = 4, 6, 8 in both modes; panics with every failure.
fn all_configs(meshes: &[Mesh], seed: u64) -> Stats {
    let mut stats = Stats::default();
    let mut failures = Vec::new();
    run::<Exact, 4>(meshes, (W, H), seed, &mut stats, &mut failures);
    run::<Exact, 6>(meshes, (W, H), seed, &mut stats, &mut failures);
    run::<Exact, 8>(meshes, (W, H), seed, &mut stats, &mut failures);
    run::<Fast, 4>(meshes, (W, H), seed, &mut stats, &mut failures);
    run::<Fast, 6>(meshes, (W, H), seed, &mut stats, &mut failures);
    run::<Fast, 8>(meshes, (W, H), seed, &mut stats, &mut failures);
    report(meshes.len() * 6, stats, &failures);
    stats
}

/// Prints what was checked and panics with every failure.
fn report(runs: usize, stats: Stats, failures: &[String]) {
    eprintln!(
        "{runs} mesh runs: {} triangles drawn, {} pixels checked, {} inside",
        stats.triangles, stats.pixels, stats.inside
    );
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn regular_grids() {
    let mut rng = Pcg64::seed_from_u64(0x6772_6964);
    let grid = |origin, cell, (cols, rows), diagonals| Grid {
        origin,
        cell,
        cols,
        rows,
        jitter: 0.0,
        diagonals,
    };
    let meshes = [
        // Vertices on pixel centers: every edge passes through centers.
        grid((0.5, 0.5), (4.0, 4.0), (9, 7), Diagonals::Same)
            .mesh("centers, same diagonals", &mut rng),
        grid((0.5, 0.5), (4.0, 4.0), (9, 7), Diagonals::Alternate)
            .mesh("centers, alternating", &mut rng),
        grid((2.5, 1.5), (1.0, 1.0), (30, 24), Diagonals::Random)
            .mesh("unit cells on centers", &mut rng),
        // Vertices on pixel corners, up to the frame's edges.
        grid((0.0, 0.0), (4.0, 3.0), (10, 10), Diagonals::Random)
            .mesh("corners, to the frame edge", &mut rng),
        // Half-pixel cells mixing centers and corners, past the frame.
        grid((-2.25, -1.75), (3.5, 2.5), (13, 13), Diagonals::Random)
            .mesh("half-pixel cells, scissored", &mut rng),
    ];
    let s = all_configs(&meshes, 1);
    assert!(s.inside > 6 * 3000);
}

#[test]
fn jittered_grids() {
    let mut rng = Pcg64::seed_from_u64(0x6a69_7474);
    let grid = |origin, cell, (cols, rows), jitter| Grid {
        origin,
        cell,
        cols,
        rows,
        jitter,
        diagonals: Diagonals::Random,
    };
    let meshes = [
        grid((1.3, 0.7), (3.1, 2.7), (12, 10), 0.2).mesh("jittered 3.1 x 2.7", &mut rng),
        grid((-3.7, -2.2), (4.9, 3.3), (10, 11), 0.22)
            .mesh("jittered 4.9 x 3.3, scissored", &mut rng),
        grid((4.2, 3.1), (0.83, 0.71), (36, 30), 0.15).mesh("jittered subpixel cells", &mut rng),
        grid((10.0, 5.0), (1.7, 6.3), (12, 3), 0.2).mesh("jittered tall cells", &mut rng),
    ];
    let s = all_configs(&meshes, 2);
    assert!(s.inside > 6 * 2000);
}

#[test]
fn fans_around_a_shared_vertex() {
    let mut rng = Pcg64::seed_from_u64(0x6661_6e73);
    // Integer offsets in angular order: from a center on a pixel center the
    // spokes and ring edges pass through pixel centers; from a corner, through
    // corners (and centers where both offsets are odd multiples of a step).
    let lattice = [
        (10, 0),
        (10, 1),
        (9, 4),
        (7, 7),
        (4, 9),
        (1, 10),
        (0, 10),
        (-3, 9),
        (-7, 7),
        (-10, 2),
        (-10, 0),
        (-9, -4),
        (-7, -7),
        (-1, -10),
        (0, -10),
        (5, -9),
        (7, -7),
        (10, -1),
    ];
    let around = |c: (f64, f64), d: f64| -> Vec<_> {
        lattice
            .iter()
            .map(|&(x, y)| at(c.0 + f64::from(x) + d, c.1 + f64::from(y) + d))
            .collect()
    };
    let center = (20.5, 15.5);
    let corner = (20.0, 15.0);
    let meshes = [
        fan(
            "on a center, lattice ring",
            at(center.0, center.1),
            &around(center, 0.0),
        ),
        fan(
            "on a corner, lattice ring",
            at(corner.0, corner.1),
            &around(corner, 0.0),
        ),
        fan(
            "on a corner, ring on centers",
            at(corner.0, corner.1),
            &around(corner, 0.5),
        ),
        fan(
            "on a center, random ring",
            at(center.0, center.1),
            &ring(&mut rng, center, 23, (4.0, 13.0), 0.1, 0.4),
        ),
        fan(
            "on a corner, random ring",
            at(corner.0, corner.1),
            &ring(&mut rng, corner, 17, (3.0, 14.0), 0.3, 0.4),
        ),
        fan(
            "64 slivers on a center",
            at(center.0, center.1),
            &ring(&mut rng, center, 64, (12.0, 14.5), 0.0, 0.3),
        ),
        fan(
            "off the grid",
            at(13.374_21, 11.902_3),
            &ring(&mut rng, (13.374_21, 11.902_3), 29, (2.0, 20.0), 0.7, 0.45),
        ),
        fan(
            "tiny, on a center",
            at(7.5, 7.5),
            &ring(&mut rng, (7.5, 7.5), 12, (0.6, 2.4), 0.2, 0.4),
        ),
    ];
    let s = all_configs(&meshes, 3);
    assert!(s.inside > 6 * 2000);
}

#[test]
fn triangle_strips() {
    let mut rng = Pcg64::seed_from_u64(0x7374_7270);
    let meshes = [
        strip(
            "arc",
            arc_strip(
                &mut rng,
                (20.0, 15.0),
                (5.3, 12.7),
                (0.3, 1.6 * std::f64::consts::PI),
                20,
                0.1,
            ),
        ),
        strip(
            "arc on centers",
            arc_strip(
                &mut rng,
                (20.5, 15.5),
                (3.0, 14.0),
                (-1.0, 1.9 * std::f64::consts::PI),
                40,
                0.0,
            ),
        ),
        strip(
            "zigzag across the frame",
            zigzag(&mut rng, (-5.0, 2.5, 21), (9.0, 20.0), (0.3, 1.5)),
        ),
        // Top and bottom rows on sample rows: the top edges keep row 14,
        // the bottom edges drop row 15.
        strip(
            "one-pixel band on centers",
            zigzag(&mut rng, (-2.0, 0.7, 64), (14.5, 15.5), (0.2, 0.0)),
        ),
        strip(
            "thin band off the grid",
            zigzag(&mut rng, (0.1, 1.3, 32), (3.2, 4.1), (0.4, 0.3)),
        ),
    ];
    let s = all_configs(&meshes, 4);
    assert!(s.inside > 6 * 800);
}

#[test]
fn large_polygon_fanned_from_outside_the_screen() {
    let mut rng = Pcg64::seed_from_u64(0x706f_6c79);
    // A 20-gon of radius 36 around (20, -10), above the screen: it spans
    // y -46..26 and x -16..56. Its corners lie on the circle at random angles
    // (at least half a step apart), so it stays convex after snapping.
    let c = (20.0, -10.0);
    let poly = ring(
        &mut rng,
        c,
        20,
        (36.0, 36.0),
        -std::f64::consts::FRAC_PI_2,
        0.25,
    );
    // A star-shaped polygon around the same center, radii 25..38 (y down to -48).
    let star = ring(&mut rng, c, 31, (25.0, 38.0), 0.05, 0.4);
    let meshes = [
        fan("20-gon fanned from its center", at(c.0, c.1), &poly),
        corner_fan("20-gon fanned from its top corner", &poly),
        fan("star fanned from its center", at(c.0, c.1), &star),
    ];
    let s = all_configs(&meshes, 5);
    assert!(s.inside > 6 * 1000);
}

/// A 24-gon of radius `r` around `c` (outside the frame), fanned from its
/// center and from its first corner, and a star around the same center.
fn big_polygons(rng: &mut Pcg64, c: (f64, f64), r: f64) -> [Mesh; 3] {
    let poly = ring(rng, c, 24, (r, r), 1.0, 0.25);
    let star = ring(rng, c, 24, (0.7 * r, r), 0.1, 0.4);
    [
        fan("24-gon from its center", at(c.0, c.1), &poly),
        corner_fan("24-gon from a corner", &poly),
        fan("star from its center", at(c.0, c.1), &star),
    ]
}

#[test]
fn huge_polygons_near_the_guard_band() {
    // Edges hundreds of pixels long crossing the frame, vertices near the
    // guard band (2^(14 - S) pixels around the frame's center) where the edge
    // functions come close to their 2^30 bound.
    // S = 4: 256 x 192, center (128, 96), band 1024 (x -896..1152,
    // y -928..1120): the polygon around (128, -60) of radius 860 reaches
    // x -732..988, y -920..800.
    // S = 6: 128 x 96, center (64, 48), band 256 (x -192..320, y -208..304):
    // around (64, -20), radius 185, it reaches x -121..249, y -205..165.
    let mut rng = Pcg64::seed_from_u64(0x6875_6765);
    // Then a wedge fanned from an apex near the band's corner, its far arc
    // crossing the frame: S = 4, apex (-850, -880), 1382 pixels from the
    // frame's center, the arc's ends at about (208, 8) and (38, 178); S = 6,
    // apex (-180, -200), 348 from the center, arc ends about (-180 + 348 cos a,
    // -200 + 348 sin a) for a = 33..57 degrees, near the frame too.
    let deg = std::f64::consts::PI / 180.0;
    let mut s4 = big_polygons(&mut rng, (128.0, -60.0), 860.0).to_vec();
    let w4 = wedge(
        &mut rng,
        (-850.0, -880.0),
        (1376.0, 1388.0),
        (40.0 * deg, 50.0 * deg),
        40,
    );
    s4.push(corner_fan("wedge from near the band's corner", &w4));
    let mut s6 = big_polygons(&mut rng, (64.0, -20.0), 185.0).to_vec();
    let w6 = wedge(
        &mut rng,
        (-180.0, -200.0),
        (340.0, 356.0),
        (33.0 * deg, 57.0 * deg),
        40,
    );
    s6.push(corner_fan("wedge from near the band's corner", &w6));
    let mut stats = Stats::default();
    let mut failures = Vec::new();
    run::<Exact, 4>(&s4, (256, 192), 6, &mut stats, &mut failures);
    run::<Fast, 4>(&s4, (256, 192), 6, &mut stats, &mut failures);
    run::<Exact, 6>(&s6, (128, 96), 6, &mut stats, &mut failures);
    run::<Fast, 6>(&s6, (128, 96), 6, &mut stats, &mut failures);
    report(16, stats, &failures);
    assert!(stats.inside > 2 * (256 * 192 + 128 * 96) * 3 / 2);
}
