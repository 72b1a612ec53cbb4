//! fixel's configurations drawn and judged on the report's scene set.
//!
//! A configuration is a point of the knobs that trade run time for
//! accuracy: the interpolation (`Exact` or `Fast`), the subpixel bits `S`,
//! the Newton steps of the reciprocal square roots and the `cos^n` method
//! (`MeshPass::new_tuned`), and whether Phong triangles without a highlight
//! are shaded with Gouraud (`Skips::phong_to_gouraud`). Each is timed drawing the scene into a frame
//! (the pass, with its shader and any `cos^n` table, built inside the
//! timing; the vertex cache used; median of the repeats after one warm-up)
//! and judged against the f64 oracle by [`compare_with`].
//!
//! The fraction bits of the interpolators and the depth bits are not knobs:
//! `Fast` takes the most fraction bits its 32- or 64-bit word leaves after
//! the value's range (fewer bits cost the same additions on a 32-bit core
//! and only lose accuracy), and the contract fixes Z at 16 bits.

use std::time::Instant;

use fixel::pipeline::{DrawOptions, MeshPass, Skips, VertexSlot};
use fixel::{Exact, Fast, FrameBuf, Interpolation, Rasterizer, Rgba, RgbaZ, Target};

use super::scenes::{scene_set, WALL};
use super::{Knobs, Record, SceneResult};
use crate::oracle3d::Shading;
use crate::scene3d::{compare_with, method_index, Comparison, Scene3d, LIGHTS};

/// One fixel configuration: its knobs and its monomorphized drawing and
/// judging functions.
#[derive(Clone, Copy, Debug)]
pub struct Config {
    /// Subpixel bits.
    pub subpixel_bits: u32,
    /// `"exact"` or `"fast"`.
    pub interpolation: &'static str,
    /// Newton steps of the reciprocal square roots.
    pub rsqrt_steps: u32,
    /// `cos^n` table entries, 0 for square-and-multiply.
    pub table: usize,
    /// Whether Phong triangles the bound shows without a highlight are
    /// shaded with Gouraud ([`Skips::phong_to_gouraud`]).
    pub phong_to_gouraud: bool,
    /// The median time of drawing a scene, in milliseconds, over `repeats`.
    pub time: fn(&Scene3d, usize, DrawOptions) -> f64,
    /// The scene against the oracle.
    pub judge: fn(&Scene3d, DrawOptions) -> Comparison,
}

impl Config {
    /// The knobs, as the report records them.
    pub fn knobs(&self) -> Knobs {
        Knobs {
            subpixel_bits: self.subpixel_bits,
            interpolation: self.interpolation.into(),
            rsqrt_steps: self.rsqrt_steps,
            pow: if self.table == 0 {
                "squaring".into()
            } else {
                format!("table-{}", (self.table - 1).trailing_zeros())
            },
            phong_to_gouraud: self.phong_to_gouraud,
        }
    }

    /// The draw options of the configuration: every exact skip, the swap
    /// of Phong for Gouraud as the configuration says.
    pub fn options(&self) -> DrawOptions {
        DrawOptions {
            skips: Skips {
                phong_to_gouraud: self.phong_to_gouraud,
                ..Skips::EXACT
            },
            ..DrawOptions::DEFAULT
        }
    }

    /// Whether this is fixel's default, chosen from this report's Pareto
    /// fronts (ARCHITECTURE.md, "Run time against error"): `Fast`, 4
    /// subpixel bits, three Newton steps, `cos^n` by squaring, Phong lit
    /// at every pixel.
    pub fn is_default(&self) -> bool {
        (
            self.interpolation,
            self.subpixel_bits,
            self.rsqrt_steps,
            self.table,
            self.phong_to_gouraud,
        ) == ("fast", 4, 3, 0, false)
    }
}

macro_rules! config {
    ($m:ty, $name:literal, $s:literal, $steps:literal, $table:literal) => {
        config!($m, $name, $s, $steps, $table, false)
    };
    ($m:ty, $name:literal, $s:literal, $steps:literal, $table:literal, $swap:literal) => {
        Config {
            subpixel_bits: $s,
            interpolation: $name,
            rsqrt_steps: $steps,
            table: $table,
            phong_to_gouraud: $swap,
            time: time_frame::<$m, $s, $steps, $table>,
            judge: compare_with::<$m, $s, $steps, $table>,
        }
    };
}

/// The quick run's configurations: the default, fast mode, 6 subpixel bits,
/// the cheapest lighting knobs, Phong shaded as Gouraud where the bound
/// allows.
pub fn quick_configs() -> Vec<Config> {
    vec![
        config!(Exact, "exact", 4, 3, 0),
        config!(Fast, "fast", 4, 3, 0),
        config!(Fast, "fast", 4, 3, 0, true),
        config!(Exact, "exact", 6, 3, 0),
        config!(Fast, "fast", 4, 1, 65),
    ]
}

/// Every knob: the rasterizer's (interpolation x subpixel bits 4, 5, 6)
/// with the accurate lighting, and the lighting's (Newton steps 1, 2, 3 x
/// `cos^n` by squaring or tables of 65, 257 and 1025 entries) on the exact
/// and the fast rasterizer at 4 subpixel bits, Phong lit at every pixel;
/// and Phong shaded as Gouraud where the bound allows with the default,
/// each Newton step count and the smallest and largest tables: 34
/// configurations.
pub fn full_configs() -> Vec<Config> {
    vec![
        config!(Fast, "fast", 4, 3, 0, true),
        config!(Exact, "exact", 4, 3, 0, true),
        config!(Exact, "exact", 4, 2, 0, true),
        config!(Exact, "exact", 4, 1, 0, true),
        config!(Exact, "exact", 4, 3, 65, true),
        config!(Exact, "exact", 4, 3, 1025, true),
        config!(Exact, "exact", 4, 3, 0),
        config!(Exact, "exact", 5, 3, 0),
        config!(Exact, "exact", 6, 3, 0),
        config!(Fast, "fast", 4, 3, 0),
        config!(Fast, "fast", 5, 3, 0),
        config!(Fast, "fast", 6, 3, 0),
        config!(Exact, "exact", 4, 1, 0),
        config!(Exact, "exact", 4, 2, 0),
        config!(Exact, "exact", 4, 1, 65),
        config!(Exact, "exact", 4, 2, 65),
        config!(Exact, "exact", 4, 3, 65),
        config!(Exact, "exact", 4, 1, 257),
        config!(Exact, "exact", 4, 2, 257),
        config!(Exact, "exact", 4, 3, 257),
        config!(Exact, "exact", 4, 1, 1025),
        config!(Exact, "exact", 4, 2, 1025),
        config!(Exact, "exact", 4, 3, 1025),
        config!(Fast, "fast", 4, 1, 0),
        config!(Fast, "fast", 4, 2, 0),
        config!(Fast, "fast", 4, 1, 65),
        config!(Fast, "fast", 4, 2, 65),
        config!(Fast, "fast", 4, 3, 65),
        config!(Fast, "fast", 4, 1, 257),
        config!(Fast, "fast", 4, 2, 257),
        config!(Fast, "fast", 4, 3, 257),
        config!(Fast, "fast", 4, 1, 1025),
        config!(Fast, "fast", 4, 2, 1025),
        config!(Fast, "fast", 4, 3, 1025),
    ]
}

/// The median of `v` (the mean of the middle two for an even count).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => v[n / 2],
        _ => (v[n / 2 - 1] + v[n / 2]) / 2.0,
    }
}

/// The median time in milliseconds of drawing `s` (every mesh, in order,
/// into a cleared frame) with the configuration, over `repeats` runs after
/// one warm-up.
///
/// # Panics
///
/// If the core refuses the scene (the report's scenes are valid).
pub fn time_frame<M: Interpolation, const S: u32, const STEPS: u32, const TABLE: usize>(
    s: &Scene3d,
    repeats: usize,
    options: DrawOptions,
) -> f64 {
    let (w, h) = (s.scene.width, s.scene.height);
    let raster = Rasterizer::<M, S>::new();
    let camera = s.camera().expect("valid camera");
    let lights = s.lights(&camera).expect("valid lights");
    let storages: Vec<_> = s.meshes.iter().map(|m| m.storage()).collect();
    let draws: Vec<_> = (0..s.meshes.len())
        .map(|k| s.draw(k, &storages[k]).expect("valid mesh"))
        .collect();
    let most = s.meshes.iter().map(|m| m.mesh.positions.len()).max();
    let mut cache = vec![VertexSlot::EMPTY; most.unwrap_or(0)];
    let mut pixels = vec![RgbaZ::default(); usize::from(w) * usize::from(h)];
    let mut times = Vec::with_capacity(repeats);
    for run in 0..=repeats {
        let start = Instant::now();
        let mut frame = FrameBuf::new(&mut pixels, w, h).expect("frame fits");
        frame.clear(Rgba::BLACK);
        for d in &draws {
            let pass =
                MeshPass::<'_, LIGHTS, STEPS, TABLE>::new_tuned(&raster, &camera, &lights, d, w, h)
                    .expect("valid draw")
                    .with_options(options);
            pass.for_each_cached(&mut cache, |p| pass.draw(&raster, &mut frame, p))
                .expect("in range");
        }
        std::hint::black_box(&pixels);
        if run > 0 {
            times.push(start.elapsed().as_secs_f64() * 1e3);
        }
    }
    median(times)
}

/// The name the report gives `method`.
pub fn method_name(method: Shading) -> &'static str {
    match method {
        Shading::Flat => "flat",
        Shading::Gouraud => "gouraud",
        Shading::Phong => "phong",
    }
}

/// The three methods, in the report's order.
pub const METHODS: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];

/// `config` on one scene shaded with `method`: timed over `repeats` runs
/// (see [`measure_all`] for the interleaved timing of many) and judged.
pub fn scene_result(
    config: &Config,
    name: &str,
    s: &Scene3d,
    method: Shading,
    repeats: usize,
) -> SceneResult {
    judged(
        config,
        name,
        s,
        method,
        (config.time)(s, repeats, config.options()),
    )
}

/// `config` on one scene, judged against the oracle, with its median time.
fn judged(
    config: &Config,
    name: &str,
    s: &Scene3d,
    method: Shading,
    median_ms: f64,
) -> SceneResult {
    let c = (config.judge)(s, config.options());
    let e = c.colors[method_index(method)];
    SceneResult {
        scene: name.into(),
        median_ms,
        instructions: None,
        max_error: e.max,
        mean_error: e.mean(),
        samples: e.samples as u64,
        coverage_mismatches: c.coverage_mismatches as u64,
        holes_and_overlaps: None,
    }
}

/// Every configuration of `configs` in every method over the scene set,
/// `progress` called before each scene with the method, the scene's name
/// and its position.
///
/// The timing is interleaved: for each scene, `repeats` rounds each time
/// one frame of every configuration in turn (after its own warm-up), so
/// the load of a shared machine falls on all configurations alike; each
/// configuration's time is the median of its rounds.
pub fn measure_all(
    configs: &[Config],
    repeats: usize,
    mut progress: impl FnMut(Shading, &str, usize, usize),
) -> Vec<Record> {
    let mut records = Vec::new();
    for method in METHODS {
        let scenes = scene_set(method);
        let mut results: Vec<Vec<SceneResult>> = vec![Vec::new(); configs.len()];
        for (k, (name, s)) in scenes.iter().enumerate() {
            progress(method, name, k, scenes.len());
            let mut times = vec![Vec::with_capacity(repeats); configs.len()];
            for _ in 0..repeats.max(1) {
                for (c, t) in configs.iter().zip(&mut times) {
                    t.push((c.time)(s, 1, c.options()));
                }
            }
            for ((c, t), r) in configs.iter().zip(times).zip(&mut results) {
                r.push(judged(c, name, s, method, median(t)));
            }
        }
        for (c, r) in configs.iter().zip(results) {
            records.push(Record::new(
                "fixel",
                Some(c.knobs()),
                c.is_default(),
                method_name(method),
                r,
            ));
        }
    }
    records
}

/// The figures of merit of the default configuration's records: for each
/// method, triangles per second on the `tri100` wall (triangles of 100
/// pixels), pixels per second on the `large` scene (the pixels it covers
/// over its time), and the frame's memory per pixel; as Markdown.
pub fn figures_of_merit(records: &[Record]) -> String {
    let triangles = f64::from(2 * WALL.0 * WALL.1);
    let mut md = String::from(
        "## Figures of merit (default configuration)\n\n\
         | method | triangles of 100 px per second | pixels per second, large triangles | bytes per pixel |\n\
         |---|---:|---:|---:|\n",
    );
    for r in records
        .iter()
        .filter(|r| r.default && r.renderer == "fixel")
    {
        let scene = |name: &str| r.scenes.iter().find(|s| s.scene == name);
        let tps = scene("tri100").map(|s| triangles / (s.median_ms / 1e3));
        // Each covered pixel gives three channel samples.
        let pps = scene("large").map(|s| (s.samples / 3) as f64 / (s.median_ms / 1e3));
        let fmt = |v: Option<f64>| v.map_or("-".into(), |v| format!("{:.3e}", v));
        md.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            r.method,
            fmt(tps),
            fmt(pps),
            core::mem::size_of::<RgbaZ>()
        ));
    }
    md
}
