//! `fixel-demo [--out DIR]`: renders the demo pictures into `DIR` (default
//! `out`, relative to the current directory).
//!
//! Every scene in `examples/scenes`, screen-space or 3D, is rendered in
//! exact mode to `NAME.png` (color) and `NAME-depth.png` (depth); the
//! showcase picture of
//! [`fixel_examples::showcase`] is rendered in both modes, and every figure
//! of [`fixel_examples::gallery`] in exact mode to `gallery/NAME.png`
//! (color only), with the peak specular brightness of the highlight
//! figure's panels. Each file written is printed.

use std::error::Error;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fixel::Target;
use fixel_examples::gallery::{
    peak_red, render_figure, render_panel, GalleryError, FIGURES, HIGHLIGHT,
};
use fixel_examples::png_out::{color_png, depth_png};
use fixel_examples::render::{render, render_any, Mode, Rendered};
use fixel_examples::scene::AnyScene;
use fixel_examples::showcase::showcase;

const USAGE: &str = "\
fixel-demo: renders the demo scenes and the showcase picture to PNG files

Usage: fixel-demo [--out DIR]   (default DIR: out)
";

fn main() -> ExitCode {
    let mut args = std::env::args_os().skip(1);
    let mut out = PathBuf::from("out");
    while let Some(arg) = args.next() {
        match arg.to_str() {
            Some("-h" | "--help") => {
                print!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            Some("--out") => match args.next() {
                Some(dir) => out = dir.into(),
                None => return usage_error("--out needs a directory"),
            },
            _ => return usage_error(&format!("unexpected argument `{}`", arg.to_string_lossy())),
        }
    }
    match run(&out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fixel-demo: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn usage_error(message: &str) -> ExitCode {
    eprintln!("fixel-demo: error: {message}\n{USAGE}");
    ExitCode::from(2)
}

fn run(out: &Path) -> Result<(), Box<dyn Error>> {
    fs::create_dir_all(out).map_err(|e| format!("cannot create `{}`: {e}", out.display()))?;
    // The scenes ship with the package, so the demo finds them from any
    // working directory.
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut files: Vec<PathBuf> = fs::read_dir(&scenes)
        .map_err(|e| format!("cannot list `{}`: {e}", scenes.display()))?
        .map(|entry| entry.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    files.retain(|p| p.extension().is_some_and(|e| e == "json"));
    files.sort();
    for file in &files {
        let bytes = fs::read(file).map_err(|e| format!("cannot read `{}`: {e}", file.display()))?;
        let scene = AnyScene::from_json_bytes_in(&bytes, &scenes)
            .map_err(|e| format!("{}: {e}", file.display()))?;
        let frame = render_any(&scene, Mode::Exact)?;
        let stem = file.file_stem().unwrap_or_default().to_string_lossy();
        save(out, &stem, &frame)?;
    }
    let scene = showcase();
    let exact = render(&scene, Mode::Exact)?;
    let fast = render(&scene, Mode::Fast)?;
    save(out, "showcase-exact", &exact)?;
    save(out, "showcase-fast", &fast)?;
    report_difference(&exact, &fast);
    let dir = out.join("gallery");
    fs::create_dir_all(&dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
    for figure in FIGURES {
        let frame = render_figure(figure, Mode::Exact)?;
        let path = dir.join(format!("{}.png", figure.name));
        fs::write(&path, color_png(&frame)?)
            .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
        println!(
            "wrote {} ({}x{})",
            path.display(),
            frame.width(),
            frame.height()
        );
    }
    let peaks = HIGHLIGHT
        .iter()
        .map(|name| {
            Ok(format!(
                "{name} {}",
                peak_red(&render_panel(name, Mode::Exact)?)
            ))
        })
        .collect::<Result<Vec<_>, GalleryError>>()?;
    println!(
        "highlight: peak specular (red, 0..=255): {}",
        peaks.join(", ")
    );
    Ok(())
}

/// Writes `NAME.png` and `NAME-depth.png` and prints their paths.
fn save(out: &Path, name: &str, frame: &Rendered) -> Result<(), Box<dyn Error>> {
    for (path, png) in [
        (out.join(format!("{name}.png")), color_png(frame)?),
        (out.join(format!("{name}-depth.png")), depth_png(frame)?),
    ] {
        fs::write(&path, png).map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
        println!(
            "wrote {} ({}x{})",
            path.display(),
            frame.width(),
            frame.height()
        );
    }
    Ok(())
}

/// Prints how far the fast mode strays from the exact one on the showcase.
fn report_difference(exact: &Rendered, fast: &Rendered) {
    let mut differing = 0;
    let (mut max_color, mut max_z) = (0, 0);
    for (e, f) in exact.pixels().iter().zip(fast.pixels()) {
        if e != f {
            differing += 1;
        }
        let channels = e.color.to_array().into_iter().zip(f.color.to_array());
        max_color = channels
            .map(|(a, b)| a.abs_diff(b))
            .fold(max_color, u8::max);
        max_z = max_z.max(e.z.abs_diff(f.z));
    }
    println!(
        "showcase: fast and exact modes differ in {differing} of {} pixels \
         (at most {max_color} per channel, {max_z} in Z)",
        exact.pixels().len()
    );
}
