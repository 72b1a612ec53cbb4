//! The figures of the Mach-band analysis (`fixel_host_tests::mach`):
//!
//! ```text
//! mach-bands [--out DIR] [--quick]
//! ```
//!
//! writes into `DIR` (default `out/mach`) `log-kernel.png` (the classic LoG
//! kernel, shaded by the core and as its grid of weights),
//! `cylinder-profile.png` (a Gouraud cylinder's luma along a row, its
//! polygon edges and the slope changes found), `perceived.png` (the
//! perceived image of the cylinder, Gouraud beside Phong), `highlight.png`
//! (one highlight, Gouraud beside Phong and the f64 oracle), `metrics.png`
//! (Mach-band strength and highlight lost against the triangle count),
//! `metrics.json` and `metrics.md` (the sweep's rows). `--quick` sweeps
//! fewer levels, exponents and turns. A bad argument prints the usage and
//! exits with 2 before anything is written.

mod args;
mod canvas;
mod chart;
mod colormap;
mod hat;
mod highlight_figure;
mod kernel_figure;
mod metrics_figure;
mod perceived_figure;
mod profile_figure;
mod scanline;
mod style;
mod sweep;
mod tables;

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use args::{Args, Parsed, USAGE};
use fixel_host_tests::mach::LogKernel;

fn main() -> ExitCode {
    let args = match args::parse(std::env::args().skip(1)) {
        Ok(Parsed::Run(args)) => args,
        Ok(Parsed::Help) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("mach-bands: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mach-bands: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Announces a file written.
fn wrote(path: &Path, what: &str) {
    println!("wrote {} ({what})", path.display());
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let start = Instant::now();
    fixel_host_tests::report::write::register_font()?;
    std::fs::create_dir_all(&args.out)?;
    let path = args.out.join("log-kernel.png");
    kernel_figure::write(&path)?;
    wrote(&path, "the LoG kernel, shaded and as a grid");
    let path = args.out.join("cylinder-profile.png");
    let found = profile_figure::write(&path)?;
    wrote(&path, &format!("row 120: {found}"));
    let path = args.out.join("perceived.png");
    let (lo, hi) = perceived_figure::write(&path)?;
    wrote(
        &path,
        &format!("perceived luma, grey stretched from {lo:.1}..{hi:.1}"),
    );
    let path = args.out.join("highlight.png");
    let peaks = highlight_figure::write(&path)?;
    wrote(
        &path,
        &format!(
            "row {}: peak red {:.2} (oracle), {:.0} (Phong), {:.0} (Gouraud)",
            peaks.row, peaks.reference, peaks.phong, peaks.gouraud
        ),
    );
    let figures = start.elapsed().as_secs_f64();
    let levels = if args.quick {
        sweep::Levels::quick()
    } else {
        sweep::Levels::full()
    };
    let rows = sweep::run(&levels, &LogKernel::classic(), |step| eprintln!("{step}"));
    let path = args.out.join("metrics.png");
    metrics_figure::write(&path, &rows, levels.turns)?;
    wrote(
        &path,
        "Mach-band strength and highlight lost against triangles",
    );
    let path = args.out.join("metrics.json");
    std::fs::write(&path, tables::json(&rows)?)?;
    wrote(&path, &format!("{} rows", rows.len()));
    let path = args.out.join("metrics.md");
    std::fs::write(&path, tables::markdown(&rows, levels.turns))?;
    wrote(&path, "the rows as tables");
    eprintln!(
        "figures in {figures:.1} s, the sweep in {:.1} s",
        start.elapsed().as_secs_f64() - figures
    );
    eprintln!("done in {:.1} s", start.elapsed().as_secs_f64());
    Ok(())
}
