//! The memory footprint of a fixel configuration: the `fixel-footprint`
//! command.
//!
//! For a target size, an optional band height, a light capacity and a mesh
//! size, [`footprint`] adds up the RAM a configuration needs from the core's
//! own type sizes (`core::mem::size_of` of [`RgbaZ`], [`Rgba`],
//! [`VertexSlot`], [`RowSpan`], [`Lights`] and the mesh element types):
//!
//! - the frame, `size_of::<RgbaZ>()` (6 bytes) a pixel over `W x H`, or one
//!   band of `W x band` when strip rendering;
//! - optionally a front plane for double buffering
//!   ([`fixel::DoubleBuffer`]), modelled as one `size_of::<Rgba>()`
//!   (4 bytes) a pixel over the whole `W x H` frame (a front of display
//!   colors such as `Rgb565` takes less);
//! - optionally the vertex cache, one [`VertexSlot`] a mesh vertex;
//! - optionally, with bands, the row bins of
//!   [`MeshPass::bin`](fixel::pipeline::MeshPass::bin), one [`RowSpan`]
//!   (4 bytes) a mesh triangle, so that each band visits only the
//!   triangles that meet it;
//! - the mesh storage (positions `[I16F16; 3]`, normals `[I2F30; 3]`,
//!   indices `[u16; 3]`), or nothing when the mesh lives in flash;
//! - the lights, `size_of::<Lights<L>>()`.
//!
//! The sizes are those of the host that runs the tool. [`RgbaZ`], [`Rgba`],
//! [`VertexSlot`] (16 bytes, asserted at compile time), [`RowSpan`] and the
//! mesh element types have the same size on every target; [`Lights`] holds
//! `i64` and `usize` fields, so on a 32-bit Cortex-M it can be smaller
//! (never larger) than reported here.
//!
//! The flash cost is measured from a built firmware ELF with
//! `arm-none-eabi-size -A` ([`measure_elf`], [`parse_size_a`]).
//!
//! With `--elf-set NAME=ELF` (repeated) the command measures a set of
//! firmware builds instead, one a row with the flash each saves against the
//! first ([`feature_rows`], [`features_markdown`], [`features_json`]):
//! `scripts/firmware-features.sh` builds the firmware without each of the
//! core's cargo features and prints this table.
//!
//! [`run`] is the command line; its exit codes are 0 on success, 1 when the
//! flash measurement failed, 2 for bad arguments (with the usage).

use std::fmt::{self, Write as _};
use std::path::{Path, PathBuf};
use std::process::Command;

use fixel::fixed::types::{I16F16, I2F30};
use fixel::light::Lights;
use fixel::pipeline::{RowSpan, VertexSlot};
use fixel::{Rgba, RgbaZ};
use serde::Serialize;
use serde_json::json;

/// The command line, printed with every argument error.
pub const USAGE: &str = "\
usage: fixel-footprint [--width W --height H [--band ROWS [--bins]] [--cache]]
                       [--lights L] [--vertices V] [--triangles T]
                       [--double-buffer] [--mesh-in-flash] [--no-normals]
                       [--json] [--elf FIRMWARE.elf]
       fixel-footprint --elf-set NAME=FIRMWARE.elf [--elf-set ...] [--json]

Without --width/--height: the documented configurations (128 x 64, 240 x 240,
320 x 240), each as a full frame and as 16-row bands, with and without the
vertex cache, and in 1-row bands, binned, with the mesh in flash (the
micro:bit's firmware's configuration for the 320 x 240 reference scene).

  --width W, --height H  target size in pixels, 1..=65535 (both or neither)
  --band ROWS            strip rendering in bands of ROWS rows (1..=H);
                         default: the full frame
  --bins                 with --band: keep row bins (one RowSpan a triangle)
  --cache                keep a vertex cache (one VertexSlot a vertex)
  --lights L             light capacity, 0..=16 (default 1)
  --vertices V           mesh vertices, 0..=65536 (default 482, the reference sphere)
  --triangles T          mesh triangles, 0..=4294967295 (default 960)
  --double-buffer        add a front plane of 4 bytes (Rgba) a pixel over W x H
  --mesh-in-flash        the mesh is static data in flash: 0 bytes of RAM
  --no-normals           the mesh has no normals (flat shading only)
  --json                 JSON instead of Markdown
  --elf PATH             measure .text, .rodata, .data, .bss with arm-none-eabi-size -A
  --elf-set NAME=PATH    instead of the RAM table: measure each firmware build
                         (repeated; no other option but --json), one row each,
                         with the flash each saves against the first
  --help                 this text";

/// The most lights [`lights_bytes`] knows the size of.
pub const MAX_LIGHTS: usize = 16;

/// The most vertices a mesh can index (`u16` indices).
pub const MAX_VERTICES: u32 = 1 << 16;

/// The reference scene's sphere (the benchmark sphere's mesh too): vertices.
pub const SPHERE_VERTICES: u32 = 482;

/// The reference scene's sphere (the benchmark sphere's mesh too): triangles.
pub const SPHERE_TRIANGLES: u32 = 960;

/// The band height of the documented strip-rendering configurations.
pub const DOCUMENTED_BAND: u16 = 16;

/// The band height of the documented binned configurations, with the mesh
/// in flash: the micro:bit's configuration, as its firmware draws the
/// reference scene (`REFERENCE_ROWS` in `examples/cortex-m/src/main.rs`:
/// 2-row bands leave the pipeline's deepest calls too little stack).
pub const DOCUMENTED_BINNED_BAND: u16 = 1;

/// The target sizes the project documents.
pub const DOCUMENTED_SIZES: [(u16, u16); 3] = [(128, 64), (240, 240), (320, 240)];

/// The core's type sizes in bytes, from `core::mem::size_of` on this host.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct TypeSizes {
    /// [`RgbaZ`]: one frame or band pixel.
    pub rgbaz: usize,
    /// [`Rgba`]: one front-plane pixel.
    pub rgba: usize,
    /// [`VertexSlot`]: one vertex-cache entry.
    pub vertex_slot: usize,
    /// [`RowSpan`]: one triangle's row bin.
    pub row_span: usize,
    /// A mesh position, `[I16F16; 3]`.
    pub position: usize,
    /// A mesh normal, `[I2F30; 3]`.
    pub normal: usize,
    /// A mesh triangle, `[u16; 3]`.
    pub triangle: usize,
}

/// The sizes of the core's types on this host.
pub const SIZES: TypeSizes = TypeSizes {
    rgbaz: size_of::<RgbaZ>(),
    rgba: size_of::<Rgba>(),
    vertex_slot: size_of::<VertexSlot>(),
    row_span: size_of::<RowSpan>(),
    position: size_of::<[I16F16; 3]>(),
    normal: size_of::<[I2F30; 3]>(),
    triangle: size_of::<[u16; 3]>(),
};

/// `size_of::<Lights<L>>()` for a capacity `l` (the capacity is a const
/// generic in the core, so each one is its own type); `None` above
/// [`MAX_LIGHTS`].
pub fn lights_bytes(l: usize) -> Option<usize> {
    macro_rules! sizes {
        ($($n:literal)*) => { [$(size_of::<Lights<$n>>()),*] };
    }
    const LIGHTS: [usize; MAX_LIGHTS + 1] = sizes!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
    LIGHTS.get(l).copied()
}

/// One configuration to measure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Config {
    /// Target width in pixels.
    pub width: u16,
    /// Target height in pixels.
    pub height: u16,
    /// Band height in rows for strip rendering; `None`: the full frame.
    pub band: Option<u16>,
    /// Light capacity `L` of `Lights<L>`.
    pub lights: usize,
    /// Mesh vertices.
    pub vertices: u32,
    /// Mesh triangles.
    pub triangles: u32,
    /// Whether a vertex cache is kept.
    pub cache: bool,
    /// Whether row bins are kept (one [`RowSpan`] a triangle); bands only.
    pub bins: bool,
    /// Whether a 4-byte-a-pixel front plane is added for double buffering.
    pub double_buffer: bool,
    /// Whether the mesh is static data in flash (no RAM).
    pub mesh_in_flash: bool,
    /// Whether the mesh stores normals.
    pub normals: bool,
}

impl Config {
    /// A full-frame `width x height` configuration with the reference
    /// sphere, one light, no vertex cache, no row bins, no double
    /// buffering, the mesh in RAM with normals.
    pub const fn new(width: u16, height: u16) -> Self {
        Self {
            width,
            height,
            band: None,
            lights: 1,
            vertices: SPHERE_VERTICES,
            triangles: SPHERE_TRIANGLES,
            cache: false,
            bins: false,
            double_buffer: false,
            mesh_in_flash: false,
            normals: true,
        }
    }
}

/// Why a configuration cannot be measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigError {
    /// Width or height 0.
    EmptyTarget,
    /// A band of 0 rows or taller than the target.
    Band {
        /// The band height asked for.
        band: u16,
        /// The target height.
        height: u16,
    },
    /// More lights than [`MAX_LIGHTS`].
    Lights(usize),
    /// More vertices than [`MAX_VERTICES`].
    Vertices(u32),
    /// Row bins asked for on a full frame: they serve bands only.
    BinsWithoutBand,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::EmptyTarget => write!(f, "the target must be at least 1 x 1 pixel"),
            Self::Band { band, height } => {
                write!(
                    f,
                    "a band of {band} rows on a target {height} rows high (1..={height})"
                )
            }
            Self::Lights(l) => write!(f, "{l} lights, at most {MAX_LIGHTS}"),
            Self::Vertices(v) => write!(f, "{v} vertices, at most {MAX_VERTICES} (u16 indices)"),
            Self::BinsWithoutBand => write!(f, "row bins serve bands only (a full frame asked)"),
        }
    }
}

impl std::error::Error for ConfigError {}

/// The RAM of one configuration, in bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Footprint {
    /// What was measured.
    pub config: Config,
    /// The frame (`W x H`) or the band (`W x band`) of [`RgbaZ`].
    pub frame: u64,
    /// The front plane of [`Rgba`] over `W x H`; 0 without double buffering.
    pub front: u64,
    /// The vertex cache; 0 without one.
    pub cache: u64,
    /// The row bins, [`RowSpan`] over the triangles; 0 without them.
    pub bins: u64,
    /// Positions, normals and indices in RAM; 0 when the mesh is in flash.
    pub mesh: u64,
    /// `Lights<L>`.
    pub lights: u64,
    /// The sum of the above.
    pub total: u64,
}

/// Widens a `usize` type size (always far below 2^32 here).
fn wide(n: usize) -> u64 {
    u64::try_from(n).unwrap_or(u64::MAX)
}

/// The RAM `config` needs.
///
/// Every product is of factors below 2^32 and 2^7, so it stays below 2^40
/// in `u64`; the sum of seven such terms cannot overflow either.
///
/// # Errors
///
/// [`ConfigError`] for an empty target, a band of 0 rows or taller than the
/// target, more than [`MAX_LIGHTS`] lights or [`MAX_VERTICES`] vertices,
/// row bins without bands.
pub fn footprint(config: &Config) -> Result<Footprint, ConfigError> {
    let &Config {
        width,
        height,
        band,
        lights,
        vertices,
        triangles,
        ..
    } = config;
    if width == 0 || height == 0 {
        return Err(ConfigError::EmptyTarget);
    }
    if let Some(band) = band {
        if band == 0 || band > height {
            return Err(ConfigError::Band { band, height });
        }
    }
    if vertices > MAX_VERTICES {
        return Err(ConfigError::Vertices(vertices));
    }
    if config.bins && band.is_none() {
        return Err(ConfigError::BinsWithoutBand);
    }
    let lights_size = lights_bytes(lights).ok_or(ConfigError::Lights(lights))?;
    let (w, h) = (u64::from(width), u64::from(height));
    let rows = u64::from(band.unwrap_or(height));
    let (v, t) = (u64::from(vertices), u64::from(triangles));
    let frame = wide(SIZES.rgbaz) * w * rows;
    let front = if config.double_buffer {
        wide(SIZES.rgba) * w * h
    } else {
        0
    };
    let cache = if config.cache {
        wide(SIZES.vertex_slot) * v
    } else {
        0
    };
    let bins = if config.bins {
        wide(SIZES.row_span) * t
    } else {
        0
    };
    let mesh = if config.mesh_in_flash {
        0
    } else {
        let normals = if config.normals {
            wide(SIZES.normal)
        } else {
            0
        };
        (wide(SIZES.position) + normals) * v + wide(SIZES.triangle) * t
    };
    let lights = wide(lights_size);
    Ok(Footprint {
        config: *config,
        frame,
        front,
        cache,
        bins,
        mesh,
        lights,
        total: frame + front + cache + bins + mesh + lights,
    })
}

/// The documented configurations with `base`'s lights and mesh: each size
/// of [`DOCUMENTED_SIZES`] as a full frame and in bands of
/// [`DOCUMENTED_BAND`] rows, each without and with the vertex cache, then
/// in bands of [`DOCUMENTED_BINNED_BAND`] rows with row bins, no vertex
/// cache and the mesh in flash.
pub fn documented(base: &Config) -> Vec<Config> {
    let mut out = Vec::new();
    for (width, height) in DOCUMENTED_SIZES {
        let size = Config {
            width,
            height,
            ..*base
        };
        for band in [None, Some(DOCUMENTED_BAND)] {
            for cache in [false, true] {
                out.push(Config {
                    band,
                    cache,
                    ..size
                });
            }
        }
        out.push(Config {
            band: Some(DOCUMENTED_BINNED_BAND),
            cache: false,
            bins: true,
            mesh_in_flash: true,
            ..size
        });
    }
    out
}

/// Section sizes of a firmware image, in bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Flash {
    /// `.text`: code.
    pub text: u64,
    /// `.rodata`: constants.
    pub rodata: u64,
    /// `.data`: initialized statics (in flash and copied to RAM).
    pub data: u64,
    /// `.bss`: zeroed statics (RAM only).
    pub bss: u64,
}

impl Flash {
    /// Flash the image occupies for these sections: `.text + .rodata + .data`.
    pub const fn flash(&self) -> u64 {
        self.text + self.rodata + self.data
    }

    /// Static RAM: `.data + .bss`.
    pub const fn static_ram(&self) -> u64 {
        self.data + self.bss
    }
}

/// Why the flash cost could not be measured.
#[derive(Debug)]
pub enum FlashError {
    /// The ELF file does not exist.
    MissingFile(PathBuf),
    /// `arm-none-eabi-size` could not be run.
    MissingTool(std::io::Error),
    /// `arm-none-eabi-size` failed.
    ToolFailed {
        /// Its exit status.
        status: std::process::ExitStatus,
        /// What it wrote to stderr.
        stderr: String,
    },
    /// Its output lacks a section or does not read as `size -A` output.
    Parse(String),
}

impl fmt::Display for FlashError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::MissingFile(p) => write!(f, "firmware ELF {} does not exist", p.display()),
            Self::MissingTool(e) => write!(f, "cannot run arm-none-eabi-size: {e}"),
            Self::ToolFailed { status, stderr } => {
                write!(f, "arm-none-eabi-size failed ({status}): {}", stderr.trim())
            }
            Self::Parse(why) => write!(f, "cannot read arm-none-eabi-size -A output: {why}"),
        }
    }
}

impl std::error::Error for FlashError {}

/// The sizes of `.text`, `.rodata`, `.data` and `.bss` in the output of
/// `arm-none-eabi-size -A` (lines `section size addr`; the header, the
/// total and other sections are skipped). `.text` is required; a missing
/// `.rodata`, `.data` or `.bss` counts as 0 bytes.
///
/// # Errors
///
/// [`FlashError::Parse`] when there is no `.text` line, a size is not a
/// number, or a section appears twice.
pub fn parse_size_a(text: &str) -> Result<Flash, FlashError> {
    let mut found: [Option<u64>; 4] = [None; 4];
    const NAMES: [&str; 4] = [".text", ".rodata", ".data", ".bss"];
    for line in text.lines() {
        let mut words = line.split_whitespace();
        let (Some(name), Some(size)) = (words.next(), words.next()) else {
            continue;
        };
        let Some(k) = NAMES.iter().position(|&n| n == name) else {
            continue;
        };
        let size: u64 = size
            .parse()
            .map_err(|_| FlashError::Parse(format!("size {size:?} of {name} is not a number")))?;
        if found[k].replace(size).is_some() {
            return Err(FlashError::Parse(format!("{name} appears twice")));
        }
    }
    let [text, rodata, data, bss] = found;
    Ok(Flash {
        text: text.ok_or_else(|| FlashError::Parse("no .text section".into()))?,
        rodata: rodata.unwrap_or(0),
        data: data.unwrap_or(0),
        bss: bss.unwrap_or(0),
    })
}

/// Runs `arm-none-eabi-size -A path` and reads its sections.
///
/// # Errors
///
/// [`FlashError`]: the file or the tool missing, the tool failing, its
/// output unreadable.
pub fn measure_elf(path: &Path) -> Result<Flash, FlashError> {
    if !path.is_file() {
        return Err(FlashError::MissingFile(path.to_owned()));
    }
    let out = Command::new("arm-none-eabi-size")
        .arg("-A")
        .arg(path)
        .output()
        .map_err(FlashError::MissingTool)?;
    if !out.status.success() {
        return Err(FlashError::ToolFailed {
            status: out.status,
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        });
    }
    parse_size_a(&String::from_utf8_lossy(&out.stdout))
}

/// `n` with a comma every three digits: `460,800`.
pub fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The flash measurement as the report shows it: sections, or why not.
pub type FlashResult = Option<Result<Flash, FlashError>>;

/// The Markdown report: the type sizes, a table of `rows`, the flash
/// sections when an ELF was measured, and the modelling notes.
pub fn markdown(rows: &[Footprint], flash: &FlashResult) -> String {
    let s = SIZES;
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = writeln!(
        out,
        "Type sizes (bytes, `size_of` on this host): RgbaZ {}, Rgba {}, VertexSlot {}, \
         RowSpan {}, position {}, normal {}, triangle {}.\n",
        s.rgbaz, s.rgba, s.vertex_slot, s.row_span, s.position, s.normal, s.triangle
    );
    out.push_str(
        "| Target | Rendering | Lights | Mesh (V / T) | Frame or band | Front plane | Vertex cache | Row bins | Mesh | Lights | Total |\n",
    );
    out.push_str("|---|---|--:|---|--:|--:|--:|--:|--:|--:|--:|\n");
    for r in rows {
        let c = &r.config;
        let rendering = match c.band {
            None => "full frame".to_owned(),
            Some(b) => format!("{b}-row bands{}", if c.bins { ", binned" } else { "" }),
        };
        let mesh = format!(
            "{} / {}{}{}",
            c.vertices,
            c.triangles,
            if c.normals { "" } else { ", no normals" },
            if c.mesh_in_flash { ", in flash" } else { "" }
        );
        let opt = |on: bool, n: u64| if on { grouped(n) } else { "-".to_owned() };
        let _ = writeln!(
            out,
            "| {} x {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            c.width,
            c.height,
            rendering,
            c.lights,
            mesh,
            grouped(r.frame),
            opt(c.double_buffer, r.front),
            opt(c.cache, r.cache),
            opt(c.bins, r.bins),
            grouped(r.mesh),
            grouped(r.lights),
            grouped(r.total),
        );
    }
    match flash {
        None => {}
        Some(Ok(f)) => {
            out.push_str("\nFlash (`arm-none-eabi-size -A`):\n\n");
            out.push_str("| .text | .rodata | .data | .bss | Flash (text + rodata + data) | Static RAM (data + bss) |\n");
            out.push_str("|--:|--:|--:|--:|--:|--:|\n");
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} |",
                grouped(f.text),
                grouped(f.rodata),
                grouped(f.data),
                grouped(f.bss),
                grouped(f.flash()),
                grouped(f.static_ram())
            );
        }
        Some(Err(e)) => {
            let _ = writeln!(out, "\nFlash: not measured: {e}.");
        }
    }
    out.push_str(
        "\nThe front plane of double buffering (`fixel::DoubleBuffer`) is modelled as 4 bytes \
         (Rgba) a pixel over the whole frame; a front of display colors such as Rgb565 takes \
         less. VertexSlot is 16 bytes on every target; Lights holds i64 and usize \
         fields: on a 32-bit target it can be smaller than on this host, never larger. \
         Row bins (bands only) are one \
         RowSpan a triangle, filled by `MeshPass::bin` so that each band visits only the \
         triangles that meet it.\n",
    );
    out
}

/// The JSON report: `type_sizes`, `configurations` (each with its
/// `config` and byte counts) and `flash` (`null` when no ELF was given,
/// the sections, or `{"error": "..."}`).
pub fn to_json(rows: &[Footprint], flash: &FlashResult) -> serde_json::Value {
    let flash = match flash {
        None => serde_json::Value::Null,
        Some(Ok(f)) => json!({
            "text": f.text,
            "rodata": f.rodata,
            "data": f.data,
            "bss": f.bss,
            "flash": f.flash(),
            "static_ram": f.static_ram(),
        }),
        Some(Err(e)) => json!({ "error": e.to_string() }),
    };
    json!({
        "type_sizes": SIZES,
        "configurations": rows,
        "flash": flash,
        "front_plane_model": "4 bytes (Rgba) a pixel over the whole frame",
    })
}

/// One firmware build of a feature table, measured.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct FeatureRow {
    /// What the build leaves out, as the caller names it (`full`,
    /// `without lighting`, ...).
    pub name: String,
    /// The ELF measured.
    pub elf: PathBuf,
    /// Its sections.
    pub sections: Flash,
    /// Its flash, `.text + .rodata + .data`.
    pub flash: u64,
    /// The first row's flash less this one's: what leaving the features out
    /// saves (negative when the build grew).
    pub saved: i64,
}

/// `base - n` as a signed number of bytes (flash sizes are far below 2^63).
fn saving(base: u64, n: u64) -> i64 {
    let wide = i128::from(base) - i128::from(n);
    i64::try_from(wide).unwrap_or(if wide < 0 { i64::MIN } else { i64::MAX })
}

/// Measures each `(name, elf)` of `sets` with [`measure_elf`]; the first is
/// the baseline of every row's [`FeatureRow::saved`].
///
/// # Errors
///
/// The first [`FlashError`], with the name of the build it concerns.
pub fn feature_rows(sets: &[(String, PathBuf)]) -> Result<Vec<FeatureRow>, (String, FlashError)> {
    let mut rows: Vec<FeatureRow> = Vec::with_capacity(sets.len());
    for (name, elf) in sets {
        let sections = measure_elf(elf).map_err(|e| (name.clone(), e))?;
        let base = rows.first().map_or(sections.flash(), |r| r.flash);
        rows.push(FeatureRow {
            name: name.clone(),
            elf: elf.clone(),
            sections,
            flash: sections.flash(),
            saved: saving(base, sections.flash()),
        });
    }
    Ok(rows)
}

/// `saved` as a share of `base`, in tenths of a percent rounded to nearest
/// (ties away from zero): `"6.5 %"`. Both are below 2^40 here, so the
/// product by 1,000 stays far inside `i128`.
fn percent(saved: i64, base: u64) -> String {
    if base == 0 {
        return "-".to_owned();
    }
    let (num, den) = (i128::from(saved) * 1000, i128::from(base));
    let tenths = (2 * num + num.signum() * den) / (2 * den);
    let sign = if tenths < 0 { "-" } else { "" };
    let t = tenths.unsigned_abs();
    format!("{sign}{}.{} %", t / 10, t % 10)
}

/// `n` grouped by thousands with its sign: `-1,234`.
fn grouped_signed(n: i64) -> String {
    let sign = if n < 0 { "-" } else { "" };
    format!("{sign}{}", grouped(n.unsigned_abs()))
}

/// The Markdown table of a feature set: one row a build, `.text`,
/// `.rodata`, `.data`, the flash and what it saves against the first row.
pub fn features_markdown(rows: &[FeatureRow]) -> String {
    let mut out = String::new();
    let (base_name, base) = rows
        .first()
        .map_or(("the first", 0), |r| (r.name.as_str(), r.flash));
    // Writing to a String cannot fail.
    let _ = writeln!(
        out,
        "| Feature set | .text | .rodata | .data | Flash (text + rodata + data) | Saved vs {base_name} |"
    );
    out.push_str(
        "|---|--:|--:|--:|--:|--:|
",
    );
    for (k, r) in rows.iter().enumerate() {
        let saved = if k == 0 {
            "-".to_owned()
        } else {
            format!("{} ({})", grouped_signed(r.saved), percent(r.saved, base))
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} |",
            r.name,
            grouped(r.sections.text),
            grouped(r.sections.rodata),
            grouped(r.sections.data),
            grouped(r.flash),
            saved
        );
    }
    out
}

/// The JSON of a feature set: `baseline` (the first row's name) and
/// `builds`, each with its `name`, `elf`, `text`, `rodata`, `data`, `bss`,
/// `flash` and `saved`.
pub fn features_json(rows: &[FeatureRow]) -> serde_json::Value {
    let builds: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            json!({
                "name": r.name,
                "elf": r.elf,
                "text": r.sections.text,
                "rodata": r.sections.rodata,
                "data": r.sections.data,
                "bss": r.sections.bss,
                "flash": r.flash,
                "saved": r.saved,
            })
        })
        .collect();
    json!({
        "baseline": rows.first().map(|r| r.name.clone()),
        "flash": "text + rodata + data",
        "builds": builds,
    })
}

/// A bad command line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ArgError {
    /// An argument that is not an option of the command.
    Unknown(String),
    /// An option without its value.
    MissingValue(&'static str),
    /// An option given twice.
    Repeated(&'static str),
    /// A value that is not a number in the option's range.
    BadValue {
        /// The option.
        option: &'static str,
        /// The value given.
        value: String,
    },
    /// `--width` without `--height` or the other way round, or `--band` /
    /// `--cache` without a target size.
    NeedsSize(&'static str),
    /// `--bins` without `--band`: row bins serve bands only.
    NeedsBand(&'static str),
    /// A configuration the numbers refuse.
    Config(ConfigError),
    /// An `--elf-set` value that is not `NAME=PATH` with a name, or a name
    /// given twice.
    BadElfSet(String),
    /// `--elf-set` with an option of the RAM table.
    ElfSetWith(&'static str),
}

impl fmt::Display for ArgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unknown(a) => write!(f, "unknown argument {a:?}"),
            Self::MissingValue(o) => write!(f, "{o} needs a value"),
            Self::Repeated(o) => write!(f, "{o} given twice"),
            Self::BadValue { option, value } => write!(f, "{option}: bad value {value:?}"),
            Self::NeedsSize(o) => write!(f, "{o} needs both --width and --height"),
            Self::NeedsBand(o) => write!(f, "{o} needs --band (row bins serve bands only)"),
            Self::Config(e) => write!(f, "{e}"),
            Self::BadElfSet(v) => {
                write!(f, "--elf-set: {v:?} is not NAME=PATH with a new name")
            }
            Self::ElfSetWith(o) => write!(f, "--elf-set takes no other option but --json ({o})"),
        }
    }
}

impl std::error::Error for ArgError {}

impl From<ConfigError> for ArgError {
    fn from(e: ConfigError) -> Self {
        Self::Config(e)
    }
}

/// What the command line asks for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Request {
    /// The configurations to measure.
    pub configs: Vec<Config>,
    /// JSON instead of Markdown.
    pub json: bool,
    /// The firmware ELF to measure.
    pub elf: Option<PathBuf>,
    /// The firmware builds of a feature table (`--elf-set`), in order: when
    /// any, the command prints their table instead of `configs`.
    pub elf_sets: Vec<(String, PathBuf)>,
    /// `--help`.
    pub help: bool,
}

/// Stores `value` in `slot`, refusing a second one.
fn set<T>(slot: &mut Option<T>, option: &'static str, value: T) -> Result<(), ArgError> {
    if slot.replace(value).is_some() {
        return Err(ArgError::Repeated(option));
    }
    Ok(())
}

/// Reads `args` (without the program name).
///
/// # Errors
///
/// [`ArgError`] for unknown, repeated, incomplete or out-of-range options.
pub fn parse_args<I, S>(args: I) -> Result<Request, ArgError>
where
    I: IntoIterator<Item = S>,
    S: Into<std::ffi::OsString>,
{
    let mut args = args.into_iter().map(Into::into);
    let (mut width, mut height, mut band) = (None, None, None);
    let (mut lights, mut vertices, mut triangles, mut elf) = (None, None, None, None);
    let mut elf_sets: Vec<(String, PathBuf)> = Vec::new();
    // The first option of the RAM table given, which `--elf-set` refuses.
    let mut ram_option: Option<&'static str> = None;
    let mut flags = [false; 7];
    const FLAGS: [&str; 7] = [
        "--cache",
        "--bins",
        "--double-buffer",
        "--mesh-in-flash",
        "--no-normals",
        "--json",
        "--help",
    ];
    while let Some(arg) = args.next() {
        let Some(arg) = arg.to_str().map(str::to_owned) else {
            return Err(ArgError::Unknown(arg.to_string_lossy().into_owned()));
        };
        if let Some(k) = FLAGS.iter().position(|&f| f == arg) {
            if std::mem::replace(&mut flags[k], true) {
                return Err(ArgError::Repeated(FLAGS[k]));
            }
            if !matches!(FLAGS[k], "--json" | "--help") {
                ram_option = ram_option.or(Some(FLAGS[k]));
            }
            continue;
        }
        if arg == "--elf-set" {
            let value = args.next().ok_or(ArgError::MissingValue("--elf-set"))?;
            let text = value.to_string_lossy().into_owned();
            let set = text
                .split_once('=')
                .filter(|(name, path)| !name.is_empty() && !path.is_empty())
                .filter(|(name, _)| elf_sets.iter().all(|(n, _)| n != name));
            let Some((name, path)) = set else {
                return Err(ArgError::BadElfSet(text));
            };
            elf_sets.push((name.to_owned(), PathBuf::from(path)));
            continue;
        }
        const VALUED: [&str; 7] = [
            "--width",
            "--height",
            "--band",
            "--lights",
            "--vertices",
            "--triangles",
            "--elf",
        ];
        let Some(&option) = VALUED.iter().find(|&&o| o == arg) else {
            return Err(ArgError::Unknown(arg));
        };
        let value = args.next().ok_or(ArgError::MissingValue(option))?;
        ram_option = ram_option.or(Some(option));
        if option == "--elf" {
            set(&mut elf, option, PathBuf::from(value))?;
            continue;
        }
        let text = value.to_string_lossy().into_owned();
        let bad = || ArgError::BadValue {
            option,
            value: text.clone(),
        };
        match option {
            "--width" => set(&mut width, option, text.parse::<u16>().map_err(|_| bad())?)?,
            "--height" => set(&mut height, option, text.parse::<u16>().map_err(|_| bad())?)?,
            "--band" => set(&mut band, option, text.parse::<u16>().map_err(|_| bad())?)?,
            "--lights" => set(
                &mut lights,
                option,
                text.parse::<usize>().map_err(|_| bad())?,
            )?,
            "--vertices" => set(
                &mut vertices,
                option,
                text.parse::<u32>().map_err(|_| bad())?,
            )?,
            _ => set(
                &mut triangles,
                option,
                text.parse::<u32>().map_err(|_| bad())?,
            )?,
        }
    }
    let [cache, bins, double_buffer, mesh_in_flash, no_normals, json, help] = flags;
    if !elf_sets.is_empty() {
        if let Some(option) = ram_option {
            return Err(ArgError::ElfSetWith(option));
        }
        return Ok(Request {
            configs: Vec::new(),
            json,
            elf: None,
            elf_sets,
            help,
        });
    }
    if bins && band.is_none() {
        return Err(ArgError::NeedsBand("--bins"));
    }
    let base = Config {
        lights: lights.unwrap_or(1),
        vertices: vertices.unwrap_or(SPHERE_VERTICES),
        triangles: triangles.unwrap_or(SPHERE_TRIANGLES),
        double_buffer,
        mesh_in_flash,
        normals: !no_normals,
        ..Config::new(1, 1)
    };
    let configs = match (width, height) {
        (Some(width), Some(height)) => vec![Config {
            width,
            height,
            band,
            cache,
            bins,
            ..base
        }],
        (Some(_), None) => return Err(ArgError::NeedsSize("--width")),
        (None, Some(_)) => return Err(ArgError::NeedsSize("--height")),
        (None, None) if band.is_some() => return Err(ArgError::NeedsSize("--band")),
        (None, None) if cache => return Err(ArgError::NeedsSize("--cache")),
        (None, None) => documented(&base),
    };
    for c in &configs {
        footprint(c)?;
    }
    Ok(Request {
        configs,
        json,
        elf,
        elf_sets: Vec::new(),
        help,
    })
}

/// What [`run`] prints and returns.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Outcome {
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
    /// The exit code: 0, 1 (flash not measured) or 2 (bad arguments).
    pub code: u8,
}

/// The command: parses `args`, measures, renders the report.
pub fn run<I, S>(args: I) -> Outcome
where
    I: IntoIterator<Item = S>,
    S: Into<std::ffi::OsString>,
{
    let request = match parse_args(args) {
        Ok(r) => r,
        Err(e) => {
            return Outcome {
                stdout: String::new(),
                stderr: format!("fixel-footprint: {e}\n\n{USAGE}\n"),
                code: 2,
            }
        }
    };
    if request.help {
        return Outcome {
            stdout: format!("{USAGE}\n"),
            stderr: String::new(),
            code: 0,
        };
    }
    if !request.elf_sets.is_empty() {
        return match feature_rows(&request.elf_sets) {
            Ok(rows) => Outcome {
                stdout: if request.json {
                    format!("{:#}\n", features_json(&rows))
                } else {
                    features_markdown(&rows)
                },
                stderr: String::new(),
                code: 0,
            },
            Err((name, e)) => Outcome {
                stdout: String::new(),
                stderr: format!("fixel-footprint: {name}: {e}\n"),
                code: 1,
            },
        };
    }
    // Every configuration was checked by `parse_args`.
    let rows: Vec<Footprint> = request
        .configs
        .iter()
        .filter_map(|c| footprint(c).ok())
        .collect();
    let flash = request.elf.as_deref().map(measure_elf);
    let stdout = if request.json {
        format!("{:#}\n", to_json(&rows, &flash))
    } else {
        markdown(&rows, &flash)
    };
    let (stderr, code) = match &flash {
        Some(Err(e)) => (format!("fixel-footprint: {e}\n"), 1),
        _ => (String::new(), 0),
    };
    Outcome {
        stdout,
        stderr,
        code,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(name: &str, text: u64, rodata: u64, saved: i64) -> FeatureRow {
        let sections = Flash {
            text,
            rodata,
            data: 0,
            bss: 8,
        };
        FeatureRow {
            name: name.to_owned(),
            elf: PathBuf::from(format!("{name}.elf")),
            sections,
            flash: sections.flash(),
            saved,
        }
    }

    #[test]
    fn percent_rounds_to_tenths() {
        assert_eq!(percent(65, 1000), "6.5 %");
        assert_eq!(percent(1, 1000), "0.1 %");
        // 0.05 % rounds away from zero, 0.0499 % to zero.
        assert_eq!(percent(1, 2000), "0.1 %");
        assert_eq!(percent(499, 1_000_000), "0.0 %");
        assert_eq!(percent(-1, 2000), "-0.1 %");
        assert_eq!(percent(-123, 1000), "-12.3 %");
        assert_eq!(percent(1000, 1000), "100.0 %");
        assert_eq!(percent(5, 0), "-");
    }

    #[test]
    fn savings_are_signed() {
        assert_eq!(saving(200_000, 150_000), 50_000);
        assert_eq!(saving(150_000, 200_000), -50_000);
        assert_eq!(saving(u64::MAX, 0), i64::MAX);
        assert_eq!(saving(0, u64::MAX), i64::MIN);
        assert_eq!(grouped_signed(-1_234_567), "-1,234,567");
        assert_eq!(grouped_signed(12), "12");
    }

    #[test]
    fn elf_sets_are_parsed_in_order() {
        let r = parse_args([
            "--elf-set",
            "full=a.elf",
            "--elf-set",
            "without depth=b=c.elf",
        ])
        .unwrap();
        assert_eq!(
            r.elf_sets,
            [
                ("full".to_owned(), PathBuf::from("a.elf")),
                ("without depth".to_owned(), PathBuf::from("b=c.elf")),
            ]
        );
        assert!(r.configs.is_empty() && !r.json && r.elf.is_none());
        let r = parse_args(["--json", "--elf-set", "full=a.elf"]).unwrap();
        assert!(r.json);
    }

    #[test]
    fn bad_elf_sets_are_refused() {
        for (args, err) in [
            (&["--elf-set"][..], ArgError::MissingValue("--elf-set")),
            (&["--elf-set", "a.elf"], ArgError::BadElfSet("a.elf".into())),
            (
                &["--elf-set", "=a.elf"],
                ArgError::BadElfSet("=a.elf".into()),
            ),
            (&["--elf-set", "full="], ArgError::BadElfSet("full=".into())),
            (
                &["--elf-set", "a=x", "--elf-set", "a=y"],
                ArgError::BadElfSet("a=y".into()),
            ),
            (
                &["--elf-set", "a=x", "--width", "2", "--height", "2"],
                ArgError::ElfSetWith("--width"),
            ),
            (
                &["--cache", "--elf-set", "a=x"],
                ArgError::ElfSetWith("--cache"),
            ),
            (
                &["--elf", "f.elf", "--elf-set", "a=x"],
                ArgError::ElfSetWith("--elf"),
            ),
        ] {
            assert_eq!(parse_args(args.iter().copied()), Err(err), "{args:?}");
            assert_eq!(run(args.iter().copied()).code, 2, "{args:?}");
        }
    }

    #[test]
    fn feature_table_shows_savings_against_the_first_row() {
        let rows = [
            row("full", 150_000, 25_000, 0),
            row("without phong", 140_000, 24_000, 11_000),
            row("without specialize", 150_100, 25_000, -100),
        ];
        let md = features_markdown(&rows);
        let lines: Vec<&str> = md.lines().collect();
        assert_eq!(
            lines,
            [
                "| Feature set | .text | .rodata | .data | Flash (text + rodata + data) | Saved vs full |",
                "|---|--:|--:|--:|--:|--:|",
                "| full | 150,000 | 25,000 | 0 | 175,000 | - |",
                "| without phong | 140,000 | 24,000 | 0 | 164,000 | 11,000 (6.3 %) |",
                "| without specialize | 150,100 | 25,000 | 0 | 175,100 | -100 (-0.1 %) |",
            ]
        );
        let v = features_json(&rows);
        assert_eq!(v["baseline"], "full");
        assert_eq!(v["builds"][1]["flash"], 164_000);
        assert_eq!(v["builds"][1]["saved"], 11_000);
        assert_eq!(v["builds"][2]["saved"], -100);
        assert_eq!(v["builds"][0]["bss"], 8);
        assert_eq!(v["builds"][0]["elf"], "full.elf");
    }

    #[test]
    fn a_missing_elf_in_a_set_exits_1_naming_the_build() {
        let out = run(["--elf-set", "full=/nonexistent/fixel-footprint/full.elf"]);
        assert_eq!(out.code, 1);
        assert!(out.stdout.is_empty());
        assert!(
            out.stderr
                .starts_with("fixel-footprint: full: firmware ELF /nonexistent"),
            "{}",
            out.stderr
        );
    }
}
