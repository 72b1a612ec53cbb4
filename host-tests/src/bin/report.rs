//! `report [--quick] [--out DIR]`: fixel's run time against its error, for
//! every configuration of the knobs that trade one for the other, beside
//! euc and the host tests' f32 rasterizer; writes `report.json`,
//! `report.md`, `pareto.svg` and `pareto.png` into DIR (default
//! `target/report`). See `fixel_host_tests::report`.
//!
//! `--quick` measures the 5 configurations of `quick_configs` with three
//! repeats (CI runs it); the full run the 34 of `full_configs` with 31
//! (`tests/report.rs` holds both counts).

use std::path::PathBuf;
use std::process::ExitCode;

use fixel_host_tests::report::measure::{
    figures_of_merit, full_configs, measure_all, method_name, quick_configs, METHODS,
};
use fixel_host_tests::report::scenes::scene_set;
use fixel_host_tests::report::side::side_by_side;
use fixel_host_tests::report::write::write_report;
use fixel_host_tests::report::{mark_pareto, Record};

const USAGE: &str = "usage: report [--quick] [--out DIR]";

fn main() -> ExitCode {
    let mut quick = false;
    let mut out = PathBuf::from("target/report");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--quick" => quick = true,
            "--out" => match args.next() {
                Some(d) => out = PathBuf::from(d),
                None => {
                    eprintln!("--out needs a directory\n{USAGE}");
                    return ExitCode::from(2);
                }
            },
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            other => {
                eprintln!("unknown argument `{other}`\n{USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    let (configs, repeats) = if quick {
        (quick_configs(), 3)
    } else {
        (full_configs(), 31)
    };
    let start = std::time::Instant::now();
    let mut records = measure_all(&configs, repeats, |m, name, k, n| {
        eprintln!(
            "{:>6.1} s  {} {name} ({}/{n}): {} configurations x {repeats} rounds",
            start.elapsed().as_secs_f64(),
            method_name(m),
            k + 1,
            configs.len()
        );
    });
    records.extend(others(repeats));
    mark_pareto(&mut records);
    let machine = machine();
    let written = match write_report(&out, &records, &machine) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("report: {e}");
            return ExitCode::FAILURE;
        }
    };
    let md = written.markdown.clone();
    let figures = figures_of_merit(&records);
    if let Err(e) = std::fs::OpenOptions::new()
        .append(true)
        .open(&md)
        .and_then(|mut f| std::io::Write::write_all(&mut f, format!("\n{figures}").as_bytes()))
    {
        eprintln!("report: {}: {e}", md.display());
        return ExitCode::FAILURE;
    }
    for p in [&written.json, &written.markdown, &written.svg, &written.png] {
        println!("wrote {}", p.display());
    }
    eprintln!(
        "{} records in {:.1} s",
        records.len(),
        start.elapsed().as_secs_f64()
    );
    ExitCode::SUCCESS
}

/// euc and the f32 rasterizer over the same scene set, one record each a
/// method.
fn others(repeats: usize) -> Vec<Record> {
    let mut out: Vec<Record> = Vec::new();
    for method in METHODS {
        let label = method_name(method);
        let mut by_renderer: Vec<Record> = Vec::new();
        for (name, s) in scene_set(method) {
            eprintln!("        {label} {name}: euc and f32");
            for r in side_by_side(name, &s, label, repeats) {
                match by_renderer.iter_mut().find(|b| b.renderer == r.renderer) {
                    Some(b) => b.scenes.extend(r.scenes),
                    None => by_renderer.push(r),
                }
            }
        }
        out.extend(
            by_renderer
                .into_iter()
                .map(|r| Record::new(&r.renderer, None, false, label, r.scenes)),
        );
    }
    out
}

/// The CPU model and the number of processors, from /proc/cpuinfo.
fn machine() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = info
        .lines()
        .find_map(|l| {
            l.strip_prefix("model name")
                .and_then(|r| r.split(':').nth(1))
        })
        .map_or("unknown CPU".to_string(), |m| m.trim().to_string());
    let cpus = info.lines().filter(|l| l.starts_with("processor")).count();
    format!(
        "{model}, {cpus} logical processors, {}",
        std::env::consts::ARCH
    )
}
