//! `fixel-render --hash` and `--gray4`, run as a user runs them: the printed
//! hash against FNV-1a computed here from the PNGs the same run wrote, and
//! the grey PNG against the documented conversion of the color PNG.

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use common::{depth_samples, fixel_render, grey8_samples, rgba_pixels, stderr, TempDir};

fn scene_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

/// FNV-1a, 32 bits, from its definition: `h = (h ^ b) * 16777619 mod 2^32`
/// from 2166136261, over each pixel's R, G, B, A and Z low byte first.
fn fnv1a_of(color: &[[u8; 4]], depth: &[u16]) -> u32 {
    let mut h: u64 = 2_166_136_261;
    for (c, z) in color.iter().zip(depth) {
        for b in c.iter().copied().chain([(z & 0xff) as u8, (z >> 8) as u8]) {
            h = ((h ^ u64::from(b)) * 16_777_619) % (1 << 32);
        }
    }
    u32::try_from(h).unwrap()
}

/// Runs `args` in `dir` and returns its standard output, checking success
/// and a silent standard error.
fn success(dir: &TempDir, args: &[&str]) -> String {
    let out = fixel_render(dir, args);
    assert!(out.status.success(), "{args:?}: {}", stderr(&out));
    assert!(out.stderr.is_empty(), "{args:?}: {}", stderr(&out));
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

#[test]
fn the_hash_is_fnv1a_of_the_pixels_written() {
    // A screen-space scene and a 3D one, both modes.
    for (name, width, height) in [("triangles.json", 64, 48), ("design.json", 320, 240)] {
        for mode in ["exact", "fast"] {
            let dir = TempDir::new("hash");
            let scene = scene_file(name);
            let scene = scene.to_str().unwrap();
            let printed = success(
                &dir,
                &[
                    scene, "--color", "c.png", "--depth", "d.png", "--hash", "--mode", mode,
                ],
            );
            let color = rgba_pixels(&dir.path("c.png"), width, height);
            let depth = depth_samples(&dir.path("d.png"), width, height);
            let want = format!("fnv1a={:08x}\n", fnv1a_of(&color, &depth));
            assert_eq!(printed, want, "{name} {mode}");
            // Without files, the same line and nothing written.
            let alone = TempDir::new("hash-alone");
            assert_eq!(success(&alone, &[scene, "--mode", mode, "--hash"]), want);
            assert_eq!(fs::read_dir(&alone.0).unwrap().count(), 0);
        }
    }
    // Without --hash, nothing is printed.
    let dir = TempDir::new("no-hash");
    let scene = scene_file("triangles.json");
    assert_eq!(
        success(&dir, &[scene.to_str().unwrap(), "--color", "c.png"]),
        ""
    );
}

#[test]
fn gray4_of_a_flat_colour_is_one_level() {
    // Two flat triangles over a black background cover every sample of a
    // 16 x 8 frame (the top-left rule gives the shared diagonal to one).
    // Grey 119 is level 7 exactly (7 * 17): no dither, 119 everywhere.
    let dir = TempDir::new("gray4-flat");
    let v = |x, y| format!(r#"{{ "x": {x}, "y": {y}, "z": 100, "color": [119, 119, 119, 255] }}"#);
    let triangle = |a: String, b: String, c: String| {
        format!(r#"{{ "shading": "flat", "vertices": [{a}, {b}, {c}] }}"#)
    };
    let scene = dir.file(
        "flat.json",
        &format!(
            r#"{{ "width": 16, "height": 8, "background": [0, 0, 0, 255], "triangles": [{}, {}] }}"#,
            triangle(v(0, 0), v(16, 0), v(0, 8)),
            triangle(v(16, 0), v(16, 8), v(0, 8)),
        ),
    );
    success(&dir, &[scene.to_str().unwrap(), "--gray4", "g.png"]);
    let grey = grey8_samples(&dir.path("g.png"), 16, 8);
    assert_eq!(grey, vec![119; 16 * 8]);
    // Only the grey file: --color was not asked for.
    assert!(!dir.path("c.png").exists());
}

/// The 4 x 4 Bayer matrix, `[y & 3][x & 3]`, as the core documents it.
const BAYER: [[u32; 4]; 4] = [[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]];

/// The documented Gray4 level of a color at frame pixel `(x, y)`, from the
/// definitions: Rec. 601 luma `(299 R + 587 G + 114 B) / 1000` rounded half
/// up, then `floor(luma 15 / 255 + (t + 1/2) / 16)` with `t` the Bayer value,
/// in integers: `floor((32 * 15 luma + 255 (2 t + 1)) / (32 * 255))`.
fn expected_level(c: [u8; 4], x: usize, y: usize) -> u8 {
    let [r, g, b, _] = c.map(u32::from);
    let luma = (299 * r + 587 * g + 114 * b + 500) / 1000;
    let t = BAYER[y % 4][x % 4];
    u8::try_from((32 * 15 * luma + 255 * (2 * t + 1)) / (32 * 255)).unwrap()
}

#[test]
fn gray4_is_the_dithered_luma_of_the_color() {
    let dir = TempDir::new("gray4-3d");
    let scene = scene_file("design.json");
    success(
        &dir,
        &[
            scene.to_str().unwrap(),
            "--color",
            "c.png",
            "--gray4",
            "g.png",
        ],
    );
    let color = rgba_pixels(&dir.path("c.png"), 320, 240);
    let grey = grey8_samples(&dir.path("g.png"), 320, 240);
    let mut levels = [0usize; 16];
    for (k, (c, g)) in color.iter().zip(&grey).enumerate() {
        let level = expected_level(*c, k % 320, k / 320);
        assert_eq!(*g, 17 * level, "pixel ({}, {}) of {c:?}", k % 320, k / 320);
        levels[usize::from(level)] += 1;
    }
    // A lit scene: many levels in use, not one flat grey.
    assert!(levels.iter().filter(|&&n| n > 0).count() >= 8, "{levels:?}");
}

#[test]
fn outputs_must_be_different_files_and_fail_all_or_nothing() {
    let scene = scene_file("triangles.json");
    let scene = scene.to_str().unwrap();
    let dir = TempDir::new("same");
    let out = fixel_render(&dir, &[scene, "--color", "out.png", "--gray4", "out.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--color and --gray4 name the same file `out.png`"));
    assert!(!dir.path("out.png").exists());
    // The grey file fails after the color file was written: the color file
    // is removed again, and the hash is not printed.
    let dir = TempDir::new("unwritable-gray");
    let out = fixel_render(
        &dir,
        &[
            scene,
            "--color",
            "c.png",
            "--gray4",
            "no/such/dir/g.png",
            "--hash",
        ],
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("cannot write `no/such/dir/g.png`"));
    assert!(out.stdout.is_empty());
    assert!(!dir.path("c.png").exists());
    // No output at all is a usage error.
    let out = fixel_render(&dir, &[scene, "--depth", "d.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out)
        .contains("missing --color OUT.png (required unless --gray4 or --hash is given)"));
    assert!(!dir.path("d.png").exists());
}
