//! `report.json`, `report.md`, `pareto.svg` and `pareto.png`: the
//! [`Record`]s of a report run turned into the files of `target/report/`.
//!
//! The plot's text is set in DejaVu Sans, built into the binary by the
//! `dejavu` crate, so nothing is read from the system; the environment
//! variable [`FONT_VAR`] may name another TrueType file, and a missing or
//! unreadable one is an [`io::Error`] that names the path.

use std::fmt::Write as _;
use std::fs;
use std::io;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use serde::Serialize;

use super::{Knobs, Record, SceneResult};

/// The environment variable that names a TrueType file to set the plots'
/// text in instead of the built-in DejaVu Sans.
pub const FONT_VAR: &str = "FIXEL_REPORT_FONT";

/// The shading methods, in the order the report lists them; records of any
/// other method follow in the order they first appear.
pub const METHODS: [&str; 3] = ["flat", "gouraud", "phong"];

/// The size in pixels of one method's panel of the plot; the panels stand
/// side by side, so the plot is `PANEL.0 * methods` wide.
pub const PANEL: (u32, u32) = (640, 520);

/// The x-axis label of every panel.
pub const X_LABEL: &str = "median frame time over the scene set (ms)";

/// The y-axis label of every panel.
pub const Y_LABEL: &str = "max error (8-bit steps)";

/// The paths of the four files [`write_report`] wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Written {
    /// `report.json`.
    pub json: PathBuf,
    /// `report.md`.
    pub markdown: PathBuf,
    /// `pareto.svg`.
    pub svg: PathBuf,
    /// `pareto.png`.
    pub png: PathBuf,
}

/// Writes `report.json`, `report.md`, `pareto.svg` and `pareto.png` of
/// `records` into `dir` (created if missing). `machine` names the computer
/// the times were measured on.
///
/// The records' `pareto` flags are taken as they are: call
/// [`mark_pareto`](super::mark_pareto) first.
///
/// # Errors
///
/// Any error creating `dir` or writing a file, a missing or unreadable font
/// (see the [module docs](self)), or a drawing error of the plot.
pub fn write_report(dir: &Path, records: &[Record], machine: &str) -> io::Result<Written> {
    register_font()?;
    fs::create_dir_all(dir)?;
    let written = Written {
        json: dir.join("report.json"),
        markdown: dir.join("report.md"),
        svg: dir.join("pareto.svg"),
        png: dir.join("pareto.png"),
    };
    fs::write(&written.json, json(records, machine)?)?;
    fs::write(&written.markdown, markdown(records, machine))?;
    let methods = methods(records);
    let size = plot_size(methods.len());
    plot(
        SVGBackend::new(&written.svg, size).into_drawing_area(),
        records,
        &methods,
    )?;
    plot(
        BitMapBackend::new(&written.png, size).into_drawing_area(),
        records,
        &methods,
    )?;
    Ok(written)
}

/// The plot's size in pixels for `panels` methods.
pub fn plot_size(panels: usize) -> (u32, u32) {
    let panels = u32::try_from(panels.max(1)).unwrap_or(u32::MAX);
    (PANEL.0.saturating_mul(panels), PANEL.1)
}

/// The font file named by [`FONT_VAR`], if it is set: `None` means the
/// built-in DejaVu Sans.
pub fn font_path() -> Option<PathBuf> {
    std::env::var_os(FONT_VAR).map(PathBuf::from)
}

/// Reads the font at `path`, with an error that names the path and the way
/// to provide one.
pub fn read_font(path: &Path) -> io::Result<Vec<u8>> {
    fs::read(path).map_err(|e| {
        io::Error::new(
            e.kind(),
            format!(
                "cannot read the report's font {}: {e} (named by {FONT_VAR}; \
                 unset it to use the built-in DejaVu Sans)",
                path.display()
            ),
        )
    })
}

/// Registers the plots' font as plotters' `"sans-serif"`, once a process:
/// the file of [`font_path`] if [`FONT_VAR`] is set, else the built-in
/// DejaVu Sans. Later calls return the first call's outcome.
pub fn register_font() -> io::Result<()> {
    static REGISTERED: OnceLock<Result<(), (io::ErrorKind, String)>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let (bytes, name): (&'static [u8], String) = match font_path() {
                Some(path) => {
                    let bytes = read_font(&path).map_err(|e| (e.kind(), e.to_string()))?;
                    // plotters keeps a `&'static` font for the life of the
                    // process; this runs once, so one font file is leaked once.
                    (
                        Box::leak(bytes.into_boxed_slice()),
                        path.display().to_string(),
                    )
                }
                None => (dejavu::sans::regular(), "the built-in DejaVu Sans".into()),
            };
            plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).map_err(|_| {
                (
                    io::ErrorKind::InvalidData,
                    format!("{name} is not a font the plot can use"),
                )
            })
        })
        .clone()
        .map_err(|(kind, message)| io::Error::new(kind, message))
}

/// `report.json`: `{"machine": ..., "records": [...]}`, pretty-printed.
pub fn json(records: &[Record], machine: &str) -> io::Result<String> {
    #[derive(Serialize)]
    struct Report<'a> {
        machine: &'a str,
        records: &'a [Record],
    }
    let mut text = serde_json::to_string_pretty(&Report { machine, records })?;
    text.push('\n');
    Ok(text)
}

/// The methods of `records`: [`METHODS`] first, then any other in the order
/// it first appears.
pub fn methods(records: &[Record]) -> Vec<String> {
    let mut methods: Vec<String> = METHODS.iter().map(|m| (*m).to_owned()).collect();
    for r in records {
        if !methods.contains(&r.method) {
            methods.push(r.method.clone());
        }
    }
    methods
}

/// The records of `method`, fastest first (ties: most accurate first).
fn of_method<'a>(records: &'a [Record], method: &str) -> Vec<&'a Record> {
    let mut of: Vec<&Record> = records.iter().filter(|r| r.method == method).collect();
    of.sort_by(|a, b| {
        a.median_ms
            .total_cmp(&b.median_ms)
            .then(a.max_error.total_cmp(&b.max_error))
    });
    of
}

/// `flat` as `Flat`.
fn title(method: &str) -> String {
    let mut chars = method.chars();
    chars.next().map_or_else(String::new, |first| {
        first.to_uppercase().chain(chars).collect()
    })
}

/// `v` with `digits` significant digits (and no fewer than none after the
/// point): 12.3, 1.23, 0.0123.
pub fn significant(v: f64, digits: u32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    // An f64's decimal exponent lies in -324..=308, so the casts keep it.
    let magnitude = v.abs().log10().floor() as i64;
    let decimals = usize::try_from(i64::from(digits) - 1 - magnitude).unwrap_or(0);
    format!("{v:.decimals$}")
}

/// A Markdown table cell: `|` escaped, line breaks as spaces.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// A count, or `-` where none was measured.
fn optional(count: Option<u64>) -> String {
    count.map_or_else(|| "-".to_owned(), |n| n.to_string())
}

/// One Markdown table row of `cells`.
fn row<S: AsRef<str>>(out: &mut String, cells: &[S]) {
    out.push('|');
    for c in cells {
        out.push(' ');
        out.push_str(c.as_ref());
        out.push_str(" |");
    }
    out.push('\n');
}

/// A Markdown table's header and its alignment row; `right` columns are
/// numbers, aligned right.
fn header(out: &mut String, columns: &[(&str, bool)]) {
    let names: Vec<&str> = columns.iter().map(|c| c.0).collect();
    row(out, &names);
    let rule: Vec<&str> = columns
        .iter()
        .map(|c| if c.1 { "---:" } else { "---" })
        .collect();
    row(out, &rule);
}

/// The knobs' table cells: subpixel bits, interpolation, rsqrt steps, pow,
/// Phong shaded as Gouraud.
fn knob_cells(knobs: Option<&Knobs>) -> [String; 5] {
    knobs.map_or_else(
        || core::array::from_fn(|_| "-".to_owned()),
        |k| {
            [
                k.subpixel_bits.to_string(),
                cell(&k.interpolation),
                k.rsqrt_steps.to_string(),
                cell(&k.pow),
                if k.phong_to_gouraud { "yes" } else { "no" }.to_owned(),
            ]
        },
    )
}

/// A record's name in prose: the renderer and its knobs.
fn describe(r: &Record) -> String {
    match &r.knobs {
        Some(k) => format!(
            "{} (subpixel bits {}, {} interpolation, rsqrt steps {}, pow {}{})",
            r.renderer,
            k.subpixel_bits,
            k.interpolation,
            k.rsqrt_steps,
            k.pow,
            if k.phong_to_gouraud {
                ""
            } else {
                ", Phong lit at every pixel"
            }
        ),
        None => r.renderer.clone(),
    }
}

/// The marks column: `★` for Pareto-optimal, `**default**` for fixel's
/// default.
fn marks(r: &Record) -> String {
    match (r.pareto, r.default) {
        (true, true) => "★ **default**".to_owned(),
        (true, false) => "★".to_owned(),
        (false, true) => "**default**".to_owned(),
        (false, false) => String::new(),
    }
}

/// `report.md`: per method a table of its records, fastest first, the
/// Pareto-optimal ones and the default marked; then the default
/// configuration of each method scene by scene; then the other renderers
/// scene by scene beside fixel's default.
pub fn markdown(records: &[Record], machine: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# Run time against error\n");
    let _ = writeln!(out, "Machine: {}\n", cell(machine));
    out.push_str(
        "Times are the sums over the scene set of each scene's median frame time; errors are \
         in 8-bit steps against the f64 oracle's unrounded values, at pixels both cover. \
         ★ marks the Pareto-optimal configurations of a method (no other is at least as fast \
         and as accurate and better in one of the two); **default** marks fixel's default.\n",
    );
    let methods = methods(records);
    for method in &methods {
        let of = of_method(records, method);
        if of.is_empty() {
            continue;
        }
        let _ = writeln!(out, "\n## {}\n", title(method));
        header(
            &mut out,
            &[
                ("Renderer", false),
                ("Subpixel bits", true),
                ("Interpolation", false),
                ("rsqrt steps", true),
                ("pow", false),
                ("Phong as Gouraud", false),
                ("Median ms", true),
                ("Instructions", true),
                ("Max error", true),
                ("Mean error", true),
                ("Coverage mismatches", true),
                ("Pareto / default", false),
            ],
        );
        for r in of {
            let [bits, interpolation, steps, pow, swap] = knob_cells(r.knobs.as_ref());
            row(
                &mut out,
                &[
                    cell(&r.renderer),
                    bits,
                    interpolation,
                    steps,
                    pow,
                    swap,
                    significant(r.median_ms, 3),
                    optional(r.instructions),
                    format!("{:.3}", r.max_error),
                    format!("{:.3}", r.mean_error),
                    r.coverage_mismatches.to_string(),
                    marks(r),
                ],
            );
        }
    }
    per_scene(&mut out, records, &methods);
    side_by_side(&mut out, records, &methods);
    out
}

/// The default configurations of `method`.
fn defaults<'a>(records: &'a [Record], method: &'a str) -> impl Iterator<Item = &'a Record> {
    records
        .iter()
        .filter(move |r| r.default && r.method == method)
}

/// The per-scene tables of each method's default configuration.
fn per_scene(out: &mut String, records: &[Record], methods: &[String]) {
    out.push_str("\n## The default configuration scene by scene\n");
    for method in methods {
        for r in defaults(records, method) {
            let _ = writeln!(out, "\n### {}: {}\n", title(method), cell(&describe(r)));
            header(
                out,
                &[
                    ("Scene", false),
                    ("Median ms", true),
                    ("Instructions", true),
                    ("Max error", true),
                    ("Mean error", true),
                    ("Samples", true),
                    ("Coverage mismatches", true),
                    ("Holes and overlaps", true),
                ],
            );
            for s in &r.scenes {
                row(
                    out,
                    &[
                        cell(&s.scene),
                        significant(s.median_ms, 3),
                        optional(s.instructions),
                        format!("{:.3}", s.max_error),
                        format!("{:.3}", s.mean_error),
                        s.samples.to_string(),
                        s.coverage_mismatches.to_string(),
                        optional(s.holes_and_overlaps),
                    ],
                );
            }
        }
    }
}

/// The other renderers' scenes beside the same scenes of fixel's default,
/// with the ratio of their times.
fn side_by_side(out: &mut String, records: &[Record], methods: &[String]) {
    let mut rows: Vec<[String; 10]> = Vec::new();
    for method in methods {
        let Some(fixel) = defaults(records, method).next() else {
            continue;
        };
        for other in records
            .iter()
            .filter(|r| r.method == *method && r.renderer != fixel.renderer)
        {
            for s in &other.scenes {
                let Some(f) = fixel.scenes.iter().find(|f| f.scene == s.scene) else {
                    continue;
                };
                rows.push(side_row(method, &other.renderer, s, f));
            }
        }
    }
    if rows.is_empty() {
        return;
    }
    out.push_str("\n## Other renderers beside fixel's default\n\n");
    header(
        out,
        &[
            ("Method", false),
            ("Renderer", false),
            ("Scene", false),
            ("Median ms", true),
            ("Time / fixel's", true),
            ("Max error", true),
            ("fixel's max error", true),
            ("Mean error", true),
            ("Coverage mismatches", true),
            ("Holes and overlaps", true),
        ],
    );
    for r in &rows {
        row(out, r);
    }
}

/// One row of [`side_by_side`]: scene `s` of `renderer` beside fixel's `f`.
fn side_row(method: &str, renderer: &str, s: &SceneResult, f: &SceneResult) -> [String; 10] {
    let ratio = if f.median_ms > 0.0 {
        significant(s.median_ms / f.median_ms, 3)
    } else {
        "-".to_owned()
    };
    [
        title(method),
        cell(renderer),
        cell(&s.scene),
        significant(s.median_ms, 3),
        ratio,
        format!("{:.3}", s.max_error),
        format!("{:.3}", f.max_error),
        format!("{:.3}", s.mean_error),
        s.coverage_mismatches.to_string(),
        optional(s.holes_and_overlaps),
    ]
}

/// fixel's points.
const FIXEL: RGBColor = RGBColor(31, 119, 180);
/// The default configuration's marker.
const DEFAULT: RGBColor = RGBColor(214, 39, 40);
/// The line of the Pareto front.
const FRONT: RGBColor = RGBColor(90, 90, 90);
/// The other renderers, in the order they first appear: euc, f32, ...
const OTHERS: [RGBColor; 4] = [
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// The plot: one panel per method, side by side.
fn plot<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    records: &[Record],
    methods: &[String],
) -> io::Result<()> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| io::Error::other(e.to_string());
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((1, methods.len().max(1)));
    // The other renderers keep one colour across the panels.
    let mut others: Vec<&str> = Vec::new();
    for r in records {
        if r.renderer != "fixel" && !others.contains(&r.renderer.as_str()) {
            others.push(&r.renderer);
        }
    }
    for (area, method) in panels.iter().zip(methods) {
        let of = of_method(records, method);
        let (x, x_log) = time_range(&of);
        let (y, y_log) = error_range(&of);
        let logged = |r: Range<f64>| {
            let (bold, light) = log_ticks(&r);
            r.log_scale().with_key_points(bold).with_light_points(light)
        };
        match (x_log, y_log) {
            (false, false) => panel(area, method, &of, &others, x, y),
            (true, false) => panel(area, method, &of, &others, logged(x), y),
            (false, true) => panel(area, method, &of, &others, x, logged(y)),
            (true, true) => panel(area, method, &of, &others, logged(x), logged(y)),
        }
        .map_err(err)?;
    }
    root.present().map_err(err)
}

/// The x range of `records`' times, and whether it is drawn on a log
/// scale (when the slowest is more than 10 times the fastest).
fn time_range(records: &[&Record]) -> (Range<f64>, bool) {
    let times = records
        .iter()
        .map(|r| r.median_ms)
        .filter(|t| t.is_finite() && *t > 0.0);
    let (lo, hi) = times.fold((f64::INFINITY, 0.0_f64), |(lo, hi), t| {
        (lo.min(t), hi.max(t))
    });
    if hi == 0.0 {
        return (0.0..1.0, false);
    }
    if hi > 10.0 * lo {
        return (lo / 1.5..hi * 1.5, true);
    }
    let pad = if hi > lo { (hi - lo) * 0.12 } else { hi * 0.1 };
    ((lo - pad).max(0.0)..hi + pad, false)
}

/// The labelled ticks of a log axis over `range` (1, 2 and 5 of each
/// decade; 1 alone beyond four decades) and its unlabelled grid lines (1 to
/// 9 of each decade).
fn log_ticks(range: &Range<f64>) -> (Vec<f64>, Vec<f64>) {
    // A positive finite f64's decimal exponent lies in -324..=308.
    let first = range.start.log10().floor() as i32;
    let last = range.end.log10().ceil() as i32;
    let steps: &[f64] = if last - first > 4 {
        &[1.0]
    } else {
        &[1.0, 2.0, 5.0]
    };
    let mut bold = Vec::new();
    let mut light = Vec::new();
    for decade in first..=last {
        let unit = 10.0_f64.powi(decade);
        for step in 1..10 {
            let v = f64::from(step) * unit;
            if range.contains(&v) {
                light.push(v);
                if steps.contains(&f64::from(step)) {
                    bold.push(v);
                }
            }
        }
    }
    (bold, light)
}

/// A tick label: three significant digits, trailing zeros dropped.
pub fn tick(v: f64) -> String {
    let text = significant(v, 3);
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

/// The y range of `records`' max errors, and whether it is drawn on a log
/// scale (when the largest is more than 10 times the smallest nonzero
/// one); room above the largest for the legend either way.
fn error_range(records: &[&Record]) -> (Range<f64>, bool) {
    let errors = records
        .iter()
        .map(|r| r.max_error)
        .filter(|e| e.is_finite() && *e > 0.0);
    let (lo, hi) = errors.fold((f64::INFINITY, 0.0_f64), |(lo, hi), e| {
        (lo.min(e), hi.max(e))
    });
    if hi == 0.0 {
        return (0.0..1.0, false);
    }
    if hi > 10.0 * lo {
        return (lo / 1.5..hi * 4.0, true);
    }
    (0.0..hi * 1.45, false)
}

/// One method's panel: its records' (time, max error), the Pareto front
/// joined, the default marked, the other renderers in their colours.
fn panel<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    method: &str,
    records: &[&Record],
    others: &[&str],
    x: X,
    y: Y,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let caption = if records.is_empty() {
        format!("{}: no records", title(method))
    } else {
        title(method)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 26))
        .margin(14)
        .x_label_area_size(52)
        .y_label_area_size(64)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(X_LABEL)
        .y_desc(Y_LABEL)
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 15))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .light_line_style(RGBColor(244, 244, 244))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()?;

    let point = |r: &&Record| (r.median_ms, r.max_error);
    let fixel: Vec<(f64, f64)> = records
        .iter()
        .filter(|r| r.renderer == "fixel")
        .map(point)
        .collect();
    if !fixel.is_empty() {
        chart
            .draw_series(
                fixel
                    .into_iter()
                    .map(|p| Circle::new(p, 5, FIXEL.mix(0.75).filled())),
            )?
            .label("fixel")
            .legend(|(x, y)| Circle::new((x, y), 5, FIXEL.filled()));
    }
    for (name, colour) in others.iter().zip(OTHERS.iter().cycle()) {
        let points: Vec<(f64, f64)> = records
            .iter()
            .filter(|r| r.renderer == *name)
            .map(point)
            .collect();
        if points.is_empty() {
            continue;
        }
        chart
            .draw_series(
                points
                    .into_iter()
                    .map(|p| TriangleMarker::new(p, 9, colour.filled())),
            )?
            .label(*name)
            .legend(move |(x, y)| TriangleMarker::new((x, y), 7, colour.filled()));
    }
    // The front above the points it joins, each of them ringed.
    let mut front: Vec<(f64, f64)> = records.iter().filter(|r| r.pareto).map(point).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)));
    if !front.is_empty() {
        chart
            .draw_series(LineSeries::new(front.clone(), FRONT.stroke_width(2)))?
            .label("Pareto front")
            .legend(|(x, y)| PathElement::new([(x - 10, y), (x + 10, y)], FRONT.stroke_width(2)));
        chart.draw_series(
            front
                .into_iter()
                .map(|p| Circle::new(p, 6, FRONT.stroke_width(2))),
        )?;
    }
    let defaults: Vec<(f64, f64)> = records.iter().filter(|r| r.default).map(point).collect();
    if !defaults.is_empty() {
        chart
            .draw_series(defaults.into_iter().map(|p| {
                EmptyElement::at(p)
                    + Circle::new((0, 0), 10, DEFAULT.stroke_width(3))
                    + Circle::new((0, 0), 4, DEFAULT.filled())
                    // A white box keeps the label readable among points.
                    + Rectangle::new([(10, -28), (74, -9)], WHITE.mix(0.85).filled())
                    + Rectangle::new([(10, -28), (74, -9)], DEFAULT.stroke_width(1))
                    + Text::new("default", (14, -26), ("sans-serif", 17).into_font())
            }))?
            .label("fixel default")
            .legend(|(x, y)| Circle::new((x, y), 7, DEFAULT.stroke_width(3)));
    }
    if !records.is_empty() {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 16))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(160, 160, 160))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::mark_pareto;

    fn scene(name: &str, ms: f64, err: f64) -> SceneResult {
        SceneResult {
            scene: name.into(),
            median_ms: ms,
            instructions: Some((ms * 1.0e6) as u64),
            max_error: err,
            mean_error: err / 4.0,
            samples: 1000,
            coverage_mismatches: 3,
            holes_and_overlaps: Some(0),
        }
    }

    fn fixel(method: &str, bits: u32, pow: &str, default: bool, ms: f64, err: f64) -> Record {
        let knobs = Knobs {
            subpixel_bits: bits,
            interpolation: "exact".into(),
            rsqrt_steps: 1,
            pow: pow.into(),
            phong_to_gouraud: false,
        };
        let scenes = vec![
            scene("benchmark sphere", ms * 0.6, err),
            scene("many small", ms * 0.4, err * 0.5),
        ];
        Record::new("fixel", Some(knobs), default, method, scenes)
    }

    fn other(renderer: &str, method: &str, ms: f64, err: f64) -> Record {
        let mut s = scene("benchmark sphere", ms, err);
        s.instructions = None;
        Record::new(renderer, None, false, method, vec![s])
    }

    /// A set of every method, two other renderers, times within `spread`.
    fn records(spread: f64) -> Vec<Record> {
        let mut r = vec![
            fixel("flat", 4, "squaring", true, 2.0, 0.6),
            fixel("flat", 8, "squaring", false, 2.4, 0.5),
            fixel("flat", 2, "squaring", false, 1.8, 1.9),
            fixel("flat", 6, "squaring", false, 2.6, 0.7), // dominated
            other("euc", "flat", 2.0 * spread, 0.9),
            fixel("gouraud", 4, "squaring", true, 3.0, 0.8),
            fixel("gouraud", 2, "squaring", false, 2.5, 2.2),
            other("f32", "gouraud", 4.0, 0.3),
            fixel("phong", 4, "table-8", true, 6.0, 1.5),
            fixel("phong", 4, "squaring", false, 7.5, 0.9),
            fixel("phong", 4, "table-6", false, 5.5, 4.0),
            other("euc", "phong", 6.5 * spread, 2.5),
            other("f32", "phong", 6.0, 0.4),
        ];
        mark_pareto(&mut r);
        r
    }

    /// A fresh directory under the system's temporary one.
    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("fixel-report-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        dir
    }

    /// [`write_report`], failing with its message.
    fn write(name: &str, records: &[Record]) -> Written {
        match write_report(&temp_dir(name), records, "test machine | x86_64") {
            Ok(w) => w,
            Err(e) => panic!("write_report: {e}"),
        }
    }

    /// Removes the directory of a test's files once the test passed.
    fn done(w: &Written) {
        if let Some(dir) = w.json.parent() {
            let _ = fs::remove_dir_all(dir);
        }
    }

    #[test]
    fn json_holds_every_record_and_field() {
        let records = records(1.0);
        let w = write("json", &records);
        let text = fs::read_to_string(&w.json).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["machine"], "test machine | x86_64");
        let got = v["records"].as_array().unwrap();
        assert_eq!(got.len(), records.len());
        for (g, r) in got.iter().zip(&records) {
            let fields = g.as_object().unwrap();
            assert_eq!(fields.len(), 11, "{fields:?}");
            assert_eq!(g["renderer"], r.renderer.as_str());
            assert_eq!(g["method"], r.method.as_str());
            // serde_json parses without `float_roundtrip`: within an ulp.
            let near = |v: &serde_json::Value, x: f64| {
                let got = v.as_f64().unwrap();
                assert!((got - x).abs() <= x.abs() * 1e-15, "{got} against {x}");
            };
            near(&g["median_ms"], r.median_ms);
            near(&g["max_error"], r.max_error);
            assert_eq!(g["pareto"].as_bool(), Some(r.pareto));
            assert_eq!(g["scenes"].as_array().unwrap().len(), r.scenes.len());
            assert_eq!(g["scenes"][0].as_object().unwrap().len(), 8);
            match &r.knobs {
                Some(k) => assert_eq!(g["knobs"]["pow"], k.pow.as_str()),
                None => assert!(g["knobs"].is_null()),
            }
        }
        done(&w);
    }

    /// The table rows of the `## {title}` section of `md`.
    fn section_rows<'a>(md: &'a str, title: &str) -> Vec<&'a str> {
        let heading = format!("\n## {title}\n");
        let start = md
            .find(&heading)
            .unwrap_or_else(|| panic!("no {heading:?}"))
            + heading.len();
        let body = &md[start..];
        let body = &body[..body.find("\n## ").unwrap_or(body.len())];
        // Past the header and the alignment row.
        body.lines()
            .filter(|l| l.starts_with('|'))
            .skip(2)
            .collect()
    }

    #[test]
    fn markdown_has_a_row_per_record_and_marks_the_front() {
        let records = records(1.0);
        let w = write("markdown", &records);
        let md = fs::read_to_string(&w.markdown).unwrap();
        assert!(md.contains("Machine: test machine \\| x86_64"));
        for method in METHODS {
            let of: Vec<&Record> = records.iter().filter(|r| r.method == method).collect();
            let rows = section_rows(&md, &title(method));
            assert_eq!(rows.len(), of.len(), "{method}: {rows:#?}");
            // Fastest first.
            let times: Vec<f64> = rows
                .iter()
                .map(|l| l.split('|').nth(7).unwrap().trim().parse().unwrap())
                .collect();
            assert!(times.windows(2).all(|w| w[0] <= w[1]), "{times:?}");
            let starred = rows.iter().filter(|l| l.contains('★')).count();
            assert_eq!(starred, of.iter().filter(|r| r.pareto).count(), "{method}");
            let defaults: Vec<&&str> = rows.iter().filter(|l| l.contains("**default**")).collect();
            assert_eq!(defaults.len(), 1, "{method}");
            assert!(defaults[0].starts_with("| fixel |"));
        }
        // The flat table, by hand: sorted by time, the dominated row unmarked.
        let flat = section_rows(&md, "Flat");
        assert_eq!(
            flat[0],
            "| fixel | 2 | exact | 1 | squaring | no | 1.80 | 1800000 | 1.900 | 0.356 | 6 | ★ |"
        );
        assert!(flat[1].ends_with("| ★ **default** |"), "{}", flat[1]);
        assert!(flat[2].starts_with("| euc | - | - | - | - | - | 2.00 | - |"));
        assert!(flat[4].starts_with("| fixel | 6 |") && flat[4].ends_with("|  |"));
        // One per-scene table per method's default, two scenes each.
        let scenes = md
            .lines()
            .filter(|l| l.starts_with("| benchmark sphere |") || l.starts_with("| many small |"))
            .count();
        assert_eq!(scenes, 6);
        // euc twice and f32 twice beside fixel's default on the benchmark sphere.
        let side = section_rows(&md, "Other renderers beside fixel's default");
        assert_eq!(side.len(), 4, "{side:#?}");
        assert!(side[0].starts_with("| Flat | euc | benchmark sphere | 2.00 | 1.67 |"));
        done(&w);
    }

    fn check_plot(w: &Written, panels: usize) {
        let svg = fs::read_to_string(&w.svg).unwrap();
        assert!(svg.len() > 10_000, "{} bytes", svg.len());
        for text in [
            X_LABEL, Y_LABEL, "Flat", "Gouraud", "Phong", "default", "euc",
        ] {
            assert!(svg.contains(text), "no {text:?} in the SVG");
        }
        let decoder = png::Decoder::new(fs::File::open(&w.png).unwrap());
        let mut reader = decoder.read_info().unwrap();
        let mut pixels = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut pixels).unwrap();
        assert_eq!((info.width, info.height), plot_size(panels));
        // Not blank: the points and text leave many non-white pixels.
        let inked = pixels
            .chunks(3)
            .filter(|p| p.iter().any(|&c| c < 128))
            .count();
        assert!(inked > 5_000, "{inked} dark pixels");
    }

    #[test]
    fn plots_exist_and_hold_the_axes() {
        let w = write("plot", &records(1.0));
        check_plot(&w, 3);
        done(&w);
    }

    #[test]
    fn plots_a_wide_spread_on_a_log_scale() {
        let records = records(40.0);
        let of = of_method(&records, "flat");
        assert!(time_range(&of).1);
        assert!(!time_range(&of_method(&records, "gouraud")).1);
        let w = write("log", &records);
        check_plot(&w, 3);
        done(&w);
    }

    #[test]
    fn plots_other_methods_and_empty_ones() {
        let mut records = records(1.0);
        records.retain(|r| r.method != "gouraud");
        records.push(fixel("depth", 4, "squaring", true, 1.0, 0.1));
        let w = write("methods", &records);
        check_plot(&w, 4);
        let svg = fs::read_to_string(&w.svg).unwrap();
        assert!(svg.contains("Gouraud: no records") && svg.contains("Depth"));
        done(&w);
    }

    #[test]
    fn a_missing_font_names_its_path() {
        let path = Path::new("/nonexistent/fixel/NoSuchFont.ttf");
        let e = read_font(path).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::NotFound);
        let message = e.to_string();
        assert!(
            message.contains("/nonexistent/fixel/NoSuchFont.ttf"),
            "{message}"
        );
        assert!(message.contains(FONT_VAR), "{message}");
    }

    #[test]
    fn significant_digits() {
        assert_eq!(significant(12.345, 3), "12.3");
        assert_eq!(significant(1.2345, 3), "1.23");
        assert_eq!(significant(0.012345, 3), "0.0123");
        assert_eq!(significant(1234.4, 3), "1234");
        assert_eq!(significant(2.0, 3), "2.00");
        assert_eq!(significant(0.0, 3), "0");
        assert_eq!(tick(0.5), "0.5");
        assert_eq!(tick(2.0), "2");
        assert_eq!(tick(1234.4), "1234");
        assert_eq!(tick(0.0125), "0.0125");
        let (bold, light) = log_ticks(&(1.5..60.0));
        assert_eq!(bold, [2.0, 5.0, 10.0, 20.0, 50.0]);
        assert_eq!(light.len(), 8 + 5);
    }
}
