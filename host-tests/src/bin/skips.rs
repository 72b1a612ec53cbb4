//! What each skip of the pipeline saves: every case draws one scene with
//! the skip taken and without it (the other skips as by default).
//!
//! ```text
//! skips time [ROUNDS]          interleaved median frame times, Markdown
//! skips count CASE on|off      one frame, for valgrind --tool=callgrind
//!                              --toggle-collect='*skips::measured*'
//! skips list                   the cases
//! ```
//!
//! `scripts/skips.sh` runs both and writes the table of BENCHMARKS.md.

use std::process::ExitCode;
use std::time::Instant;

use fixel::pipeline::{DrawOptions, MeshPass, RowSpan, Skips};
use fixel::raster::DepthMode;
use fixel::target::band::Band;
use fixel::{Fast, FrameBuf, Rasterizer, Rgba, RgbaZ, Target};
use fixel_host_tests::oracle3d::{Light, Shading, Viewer};
use fixel_host_tests::report::measure::median;
use fixel_host_tests::scene3d::{benchmark_sphere, uv_sphere, Scene3d, LIGHTS};
use glam::DVec3;

const OPAQUE: Rgba = Rgba::new(0, 0, 0, 255);
const BAND_ROWS: u16 = 16;

/// How a case draws a frame.
#[derive(Clone, Copy, Debug)]
enum Draw {
    /// The whole frame, cleared (Z too unless `clear_z` is false).
    Frame { options: DrawOptions, clear_z: bool },
    /// In bands of [`BAND_ROWS`] rows, binned or every triangle per band.
    Bands { binned: bool },
}

struct Case {
    name: &'static str,
    what: &'static str,
    scene: Scene3d,
    on: Draw,
    off: Draw,
}

fn frame(options: DrawOptions) -> Draw {
    Draw::Frame {
        options,
        clear_z: true,
    }
}

fn without(f: impl Fn(&mut Skips)) -> DrawOptions {
    let mut skips = Skips::EXACT;
    f(&mut skips);
    DrawOptions {
        skips,
        ..DrawOptions::DEFAULT
    }
}

fn reference_without_specular(shading: Shading) -> Scene3d {
    let mut s = benchmark_sphere(shading);
    s.meshes[0].mesh.material.ks = 0.0;
    s
}

/// A sphere of 32 x 64 quads filling the frame's height, under one
/// directional light and the infinite viewer, n = 256: a small highlight
/// on triangles of about 22 pixels.
fn fine_sphere() -> Scene3d {
    let mut s = benchmark_sphere(Shading::Phong);
    s.scene.camera.eye = DVec3::new(0.0, 0.0, 2.6);
    s.scene.viewer = Viewer::Infinite;
    s.scene.lights = vec![Light::Directional {
        direction: DVec3::new(-0.4, -0.5, -1.0),
        color: DVec3::splat(0.9),
    }];
    let mut material = s.meshes[0].mesh.material;
    material.n = 256;
    let mesh = uv_sphere(1.0, 32, 64, material, Shading::Phong);
    Scene3d::new(s.scene, vec![mesh])
}

fn cases() -> Vec<Case> {
    let all = frame(DrawOptions::DEFAULT);
    let no_kernels = frame(without(|s| s.kernels = false));
    vec![
        Case {
            name: "kernels-phong-ks0",
            what: "Phong, k_s = 0 (no specular term), directional light",
            scene: reference_without_specular(Shading::Phong),
            on: all,
            off: no_kernels,
        },
        Case {
            name: "kernels-phong",
            what: "Phong, n = 32, directional light (no attenuation)",
            scene: benchmark_sphere(Shading::Phong),
            on: all,
            off: no_kernels,
        },
        Case {
            name: "kernels-gouraud-ks0",
            what: "Gouraud, k_s = 0: the vertex stage's kernel",
            scene: reference_without_specular(Shading::Gouraud),
            on: all,
            off: no_kernels,
        },
        Case {
            name: "early-reject",
            what: "Gouraud: back faces dropped before lighting and setup",
            scene: benchmark_sphere(Shading::Gouraud),
            on: all,
            off: frame(without(|s| s.early_reject = false)),
        },
        Case {
            name: "pixel-loops",
            what: "Gouraud: the pixel loop compiled for its operations",
            scene: benchmark_sphere(Shading::Gouraud),
            on: all,
            off: frame(without(|s| s.pixel_loops = false)),
        },
        Case {
            name: "depth-write",
            what: "Gouraud, one convex mesh: no depth test (Z written)",
            scene: benchmark_sphere(Shading::Gouraud),
            on: frame(DrawOptions {
                depth: DepthMode::Write,
                ..DrawOptions::DEFAULT
            }),
            off: all,
        },
        Case {
            name: "no-alpha",
            what: "Gouraud, opaque target: A not written",
            scene: benchmark_sphere(Shading::Gouraud),
            on: frame(DrawOptions {
                write_alpha: false,
                ..DrawOptions::DEFAULT
            }),
            off: all,
        },
        Case {
            name: "no-depth",
            what: "Gouraud, depth unread: no test, no Z write, no Z clear",
            scene: benchmark_sphere(Shading::Gouraud),
            on: Draw::Frame {
                options: DrawOptions {
                    depth: DepthMode::Off,
                    ..DrawOptions::DEFAULT
                },
                clear_z: false,
            },
            off: all,
        },
        Case {
            name: "phong-to-gouraud",
            what: "Phong, 3,968 triangles of ~22 px, n = 256: Gouraud where no highlight",
            scene: fine_sphere(),
            on: frame(DrawOptions {
                skips: Skips::ALL,
                ..DrawOptions::DEFAULT
            }),
            off: all,
        },
        Case {
            name: "band-bins",
            what: "Gouraud in 16-row bands: each band visits its triangles only",
            scene: benchmark_sphere(Shading::Gouraud),
            on: Draw::Bands { binned: true },
            off: Draw::Bands { binned: false },
        },
    ]
}

/// The counted part: one frame of `scene` drawn as `how` says, clear
/// included. Returns the covered pixels.
#[inline(never)]
fn measured(pixels: &mut [RgbaZ], bins: &mut [RowSpan], scene: &Scene3d, how: Draw) -> usize {
    let (w, h) = (scene.scene.width, scene.scene.height);
    let raster = Rasterizer::<Fast, 4>::new();
    let camera = scene.camera().expect("camera");
    let lights = scene.lights(&camera).expect("lights");
    let storage = scene.meshes[0].storage();
    let draw = scene.draw(0, &storage).expect("mesh");
    let pass =
        MeshPass::<'_, LIGHTS>::new(&raster, &camera, &lights, &draw, w, h).expect("valid draw");
    match how {
        Draw::Frame { options, clear_z } => {
            let pass = pass.with_options(options);
            let mut frame = FrameBuf::new(pixels, w, h).expect("frame");
            if clear_z {
                frame.clear(OPAQUE);
            } else {
                frame.clear_color(OPAQUE);
            }
            pass.for_each(|p| pass.draw(&raster, &mut frame, p))
                .expect("draws");
        }
        Draw::Bands { binned } => {
            if binned {
                pass.bin(bins).expect("bins");
            }
            let row = usize::from(w);
            for y0 in (0..h).step_by(usize::from(BAND_ROWS)) {
                let rows = BAND_ROWS.min(h - y0);
                let storage = &mut pixels[usize::from(y0) * row..][..usize::from(rows) * row];
                let mut band = Band::new(storage, w, h, y0, rows).expect("band");
                band.clear(OPAQUE);
                if binned {
                    pass.draw_band_binned(&raster, &mut band, bins, None)
                        .expect("draws");
                } else {
                    pass.draw_band(&raster, &mut band, None).expect("draws");
                }
            }
        }
    }
    pixels.iter().filter(|p| p.z != u16::MAX).count()
}

struct Buffers {
    pixels: Vec<RgbaZ>,
    bins: Vec<RowSpan>,
}

impl Buffers {
    fn for_scene(s: &Scene3d) -> Self {
        let n = usize::from(s.scene.width) * usize::from(s.scene.height);
        Self {
            pixels: vec![RgbaZ::cleared(OPAQUE); n],
            bins: vec![RowSpan::EMPTY; s.meshes[0].mesh.indices.len()],
        }
    }

    fn draw(&mut self, s: &Scene3d, how: Draw) -> usize {
        measured(&mut self.pixels, &mut self.bins, s, how)
    }
}

fn time(rounds: usize) {
    println!("| skip | scene | with (ms) | without (ms) | saved |");
    println!("|---|---|---:|---:|---:|");
    for case in cases() {
        let mut buffers = Buffers::for_scene(&case.scene);
        let (mut on, mut off) = (Vec::new(), Vec::new());
        buffers.draw(&case.scene, case.on);
        buffers.draw(&case.scene, case.off);
        for _ in 0..rounds {
            for (how, out) in [(case.on, &mut on), (case.off, &mut off)] {
                let t = Instant::now();
                std::hint::black_box(buffers.draw(&case.scene, how));
                out.push(t.elapsed().as_secs_f64() * 1e3);
            }
        }
        let (on, off) = (median(on), median(off));
        println!(
            "| {} | {} | {on:.3} | {off:.3} | {:.1}% |",
            case.name,
            case.what,
            100.0 * (off - on) / off
        );
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["list"] => {
            for c in cases() {
                println!("{}\t{}", c.name, c.what);
            }
        }
        ["time"] => time(41),
        ["time", rounds] => match rounds.parse() {
            Ok(r) => time(r),
            Err(_) => {
                eprintln!("skips: ROUNDS must be a number, not {rounds:?}");
                return ExitCode::from(2);
            }
        },
        ["count", name, which @ ("on" | "off")] => {
            let Some(case) = cases().into_iter().find(|c| c.name == *name) else {
                eprintln!("skips: no case {name:?} (see `skips list`)");
                return ExitCode::from(2);
            };
            let how = if *which == "on" { case.on } else { case.off };
            let covered = Buffers::for_scene(&case.scene).draw(&case.scene, how);
            println!("pixels={covered}");
        }
        _ => {
            eprintln!("usage: skips time [ROUNDS] | skips count CASE on|off | skips list");
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}
