//! Coverage pictures: the top-left rule, slivers, scissoring, snapping ties.

use super::*;

#[test]
fn square_split_on_its_diagonal_covers_each_pixel_once() {
    // The square (0.5, 0.5)-(6.5, 6.5) has its edges on pixel centers.
    // Triangle a = upper-left half: its top edge y = 0.5 and left edge x = 0.5
    // include their samples; its diagonal x + y = 7 bounds it on the right
    // (interior at smaller x), so centers with i + j = 6 are out: a covers
    // i, j >= 0, i + j <= 5.
    // Triangle b = lower-right half: the diagonal bounds it on the left (in),
    // its right edge x = 6.5 and bottom edge y = 6.5 exclude column 6 and row
    // 6: b covers i + j >= 6, i, j <= 5.
    // Together: the 6 x 6 pixels 0..=5, each once.
    picture::<8, 8>(&[
        (b'a', [(0.5, 0.5), (6.5, 0.5), (0.5, 6.5)]),
        (b'b', [(6.5, 0.5), (6.5, 6.5), (0.5, 6.5)]),
    ])
    .assert_is([
        "aaaaaa..", //
        "aaaaab..", "aaaabb..", "aaabbb..", "aabbbb..", "abbbbb..", "........", "........",
    ]);
}

#[test]
fn slanted_edges_through_centers() {
    // Apex (4.5, 0.5), base y = 6.5 from x = 1.5 to 7.5. At row j (y = j + 1/2)
    // the left edge is at x = 4.5 - j/2 (on a center when j is even) and the
    // right edge at x = 4.5 + j/2. Covered: 4.5 - j/2 <= x < 4.5 + j/2.
    // j = 0: the apex itself is on both edges, the right one excludes it.
    // j = 1: x in [4, 5): i = 4. j = 2: [3.5, 5.5): i = 3, 4.
    // j = 3: [3, 6): 3..=5. j = 4: [2.5, 6.5): 2..=5. j = 5: [2, 7): 2..=6.
    // j = 6 is the bottom edge: out.
    picture::<8, 8>(&[(b'a', [(4.5, 0.5), (7.5, 6.5), (1.5, 6.5)])]).assert_is([
        "........", //
        "....a...", "...aa...", "...aaa..", "..aaaa..", "..aaaaa.", "........", "........",
    ]);
}

#[test]
fn shared_horizontal_edge_goes_to_the_triangle_below() {
    // Both triangles share the edge y = 3.5 from x = 0.5 to 7.5; it is u's
    // bottom edge (out) and l's top edge (in).
    // u: apex (4, 0); its edges are x = 4 - y and x = 4 + y, so at row j the
    // samples with 3.5 - j <= x < 4.5 + j (the left edge passes through
    // centers and keeps them), rows 0..=2: i = 3; 2..=4; 1..=5.
    // l: apex (4, 7); edges x = y - 3 and x = 11 - y, so at row j the samples
    // with j - 2.5 <= x < 10.5 - j, rows 3..=6: i = 0..=6 (the base's right
    // end (7.5, 3.5) lies on l's right edge: out); 1..=5; 2..=4; 3.
    picture::<8, 8>(&[
        (b'u', [(4.0, 0.0), (7.5, 3.5), (0.5, 3.5)]),
        (b'l', [(0.5, 3.5), (7.5, 3.5), (4.0, 7.0)]),
    ])
    .assert_is([
        "...u....", //
        "..uuu...", ".uuuuu..", "lllllll.", ".lllll..", "..lll...", "...l....", "........",
    ]);
}

#[test]
fn shared_vertical_edge_goes_to_the_triangle_on_the_right() {
    // Both share x = 3.5 from y = 0 to 7: l's right edge (out), r's left edge
    // (in). The other edges never meet a center (x + y and x - y are integers
    // at centers, never 3.5 or 10.5).
    // l: x < 3.5, x + y > 3.5, y - x < 3.5: column i holds rows
    // 3 - i..=3 + i for i = 0..=2.
    // r: x >= 3.5, y - x > -3.5, x + y < 10.5: column i holds rows
    // i - 3..=9 - i for i = 3..=6.
    picture::<8, 8>(&[
        (b'l', [(3.5, 0.0), (3.5, 7.0), (0.0, 3.5)]),
        (b'r', [(3.5, 0.0), (7.0, 3.5), (3.5, 7.0)]),
    ])
    .assert_is([
        "...r....", //
        "..lrr...", ".llrrr..", "lllrrrr.", ".llrrr..", "..lrr...", "...r....", "........",
    ]);
}

#[test]
fn slivers() {
    // d: from (0.5, 0.5) to (7.5, 7.5) along y = x, a quarter pixel wide at
    // the bottom. The diagonal bounds it on the left and passes through the
    // centers (i + 1/2, i + 1/2), which it keeps for i = 1..=6; the apex
    // (i = 0) is also on the other, right edge (out), and (7.5, 7.5) on the
    // bottom edge (out). Every other center is more than 1/2 pixel from the
    // diagonal, outside the 1/4-pixel-wide sliver.
    // t: a sliver 1/16 pixel high along row 0's centers: its top edge
    // y = 0.5 holds them all, its slanted edge from (8, 0.5) to (0, 0.5625)
    // passes below each (at x = 7.5 it is at y = 0.5 + 1/256).
    // b: the same sliver above y = 0.5, a bottom edge: nothing.
    // n: between two rows of centers (y from 1 to 1.4375): nothing.
    picture::<8, 8>(&[
        (b'd', [(0.5, 0.5), (7.5, 7.5), (7.75, 7.5)]),
        (b't', [(0.0, 0.5), (8.0, 0.5), (0.0, 0.5625)]),
        (b'b', [(0.0, 0.5), (8.0, 0.5), (0.0, 0.4375)]),
        (b'n', [(0.0, 1.0), (8.0, 1.0), (0.0, 1.4375)]),
    ])
    .assert_is([
        "tttttttt", //
        ".d......", "..d.....", "...d....", "....d...", ".....d..", "......d.", "........",
    ]);
}

#[test]
fn zero_area_covers_nothing() {
    // Collinear through centers, a repeated vertex, a single point on a
    // center, and a horizontal line of centers.
    picture::<8, 8>(&[
        (b'a', [(0.5, 0.5), (3.5, 3.5), (7.5, 7.5)]),
        (b'b', [(0.5, 0.5), (7.5, 2.5), (0.5, 0.5)]),
        (b'c', [(2.5, 2.5), (2.5, 2.5), (2.5, 2.5)]),
        (b'd', [(0.0, 4.5), (8.0, 4.5), (3.0, 4.5)]),
    ])
    .assert_is(["........"; 8]);
    // A triangle that becomes collinear when snapped at S = 4: 4 + 1/128
    // pixels is 64.125 subpixels, which rounds to 64, putting the vertex on
    // the line y = x. (At S = 6 it is a tie, 256.5 -> 257, and stays off it.)
    let tris = [(b'e', [(0.0, 0.0), (8.0, 8.0), (4.0, 4.0078125)])];
    picture_with::<Exact, 4, 8, 8>(&tris).assert_is(["........"; 8]);
    picture_with::<Fast, 4, 8, 8>(&tris).assert_is(["........"; 8]);
}

#[test]
fn scissored_to_the_frame() {
    // o: (-4, -4), (12, -4), (-4, 12): inside x + y < 8, whose edge bounds it
    // on the right, so centers with i + j = 7 are out: i + j <= 6.
    // f: covers the whole frame (x + y < 16 at every center).
    // g: wholly right of the frame: nothing, and no error.
    picture::<8, 8>(&[(b'o', [(-4.0, -4.0), (12.0, -4.0), (-4.0, 12.0)])]).assert_is([
        "ooooooo.", //
        "oooooo..", "ooooo...", "oooo....", "ooo.....", "oo......", "o.......", "........",
    ]);
    picture::<8, 8>(&[(b'f', [(-8.0, -8.0), (24.0, -8.0), (-8.0, 24.0)])])
        .assert_is(["ffffffff"; 8]);
    picture::<8, 8>(&[(b'g', [(8.0, -4.0), (20.0, 2.0), (8.0, 12.0)])]).assert_is(["........"; 8]);
}

/// The two tie triangles of [`ties_round_towards_positive_infinity`] for `S`
/// subpixel bits: `half` is half a subpixel, `2^-(S+1)` pixel, and `below`
/// lowers a coordinate by `2^-16` (the least step of `I16F16`).
fn tie_pictures<const S: u32>(below: bool) -> (Picture<8, 8>, Picture<8, 8>) {
    let half = 1.0 / f64::from(1u32 << (S + 1));
    let eps = if below { 1.0 / 65536.0 } else { 0.0 };
    let top = [(0.0, 0.5 + half - eps), (8.0, 0.5 + half - eps), (0.0, 4.0)];
    let diag = [(-1.5 + half - eps, -1.5), (7.5, 7.5), (-1.5, 7.5)];
    (
        picture_with::<Exact, S, 8, 8>(&[(b't', top)]),
        picture_with::<Exact, S, 8, 8>(&[(b'd', diag)]),
    )
}

#[test]
fn ties_round_towards_positive_infinity() {
    // t: top edge at y = 1/2 + half a subpixel, a tie that rounds up to
    // 1/2 + one subpixel: row 0's centers lie above it, out. (Rounding down,
    // towards zero or to even would put the edge on them, and a top edge keeps
    // its samples.) The slanted edge from (8, y0) to (0, 4) lies at
    // x = 8 (4 - y) / (4 - y0) with 1/2 <= y0 <= 1/2 + 1/16: at y = 1.5 it
    // lies in 5.71..=5.82 (i = 0..=5), at 2.5 in 3.42..=3.50 (i = 0..=2), at
    // 3.5 in 1.14..=1.17 (i = 0), never on a center.
    // d: the vertex x = -1.5 + half a subpixel is a negative tie; up means
    // -1.5 + one subpixel (away from zero or down would give -1.5). The edge
    // from there to (7.5, 7.5) is the triangle's right edge and lies just
    // right of the centers (j + 1/2, j + 1/2), by (7.5 - y) / 9 subpixels, so
    // row j (0..=6) covers i = 0..=j; row 7 is the bottom edge.
    let t = [
        "........", //
        "tttttt..", "ttt.....", "t.......", "........", "........", "........", "........",
    ];
    let d = [
        "d.......", //
        "dd......", "ddd.....", "dddd....", "ddddd...", "dddddd..", "ddddddd.", "........",
    ];
    // One least step below each tie rounds down: t's edge lands on row 0's
    // centers (the edge at y = 0.5 reaches x = 8, so all of row 0 is in), and
    // d's edge passes through the diagonal centers, which it then excludes.
    let t_below = [
        "tttttttt", //
        "tttttt..", "ttt.....", "t.......", "........", "........", "........", "........",
    ];
    let d_below = [
        "........", //
        "d.......", "dd......", "ddd.....", "dddd....", "ddddd...", "dddddd..", "........",
    ];
    let pairs = [
        (tie_pictures::<4>(false), tie_pictures::<4>(true)),
        (tie_pictures::<6>(false), tie_pictures::<6>(true)),
        (tie_pictures::<8>(false), tie_pictures::<8>(true)),
    ];
    for (tie, below) in pairs {
        tie.0.assert_is(t);
        tie.1.assert_is(d);
        below.0.assert_is(t_below);
        below.1.assert_is(d_below);
    }
}
