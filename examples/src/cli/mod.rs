//! The `fixel-render` command: read a scene, render it, write the PNGs and
//! print the frame's hash.
//!
//! Everything that can be refused is checked before the first byte is
//! written: the arguments, the scene (parsed, checked and rendered into
//! memory) and the PNG encoding. Only then are the files written, and only
//! when all are written is the hash printed.

mod args;

use std::ffi::OsString;
use std::fmt;
use std::fs;
use std::io::{self, Write};
use std::path::Path;
use std::process::ExitCode;

pub use args::{parse_args, Command, Options, Output, UsageError};

use crate::gray4::{gray4_png, to_gray4};
use crate::hash::Fnv1a;
use crate::png_out::{color_png, depth_png};
use crate::render::render_any;
use crate::scene::AnyScene;

/// The program's name in messages.
const NAME: &str = "fixel-render";

/// The text of `--help`.
pub const USAGE: &str = "\
fixel-render: renders a scene file with the fixel rasterizer

Usage: fixel-render SCENE.json [--color OUT.png] [--depth OUT_DEPTH.png]
                    [--gray4 OUT_GRAY.png] [--hash] [--mode exact|fast]

Options:
  --color OUT.png        write the frame's R, G, B, A as an 8-bit RGBA PNG
                         (required unless --gray4 or --hash is given)
  --depth OUT_DEPTH.png  write the frame's Z as a 16-bit greyscale PNG
  --gray4 OUT_GRAY.png   write what a 4-bit grey display shows: Rec. 601 luma
                         to Gray4 with the 4x4 ordered dither, as an 8-bit
                         greyscale PNG of level * 17 (0..=255)
  --hash                 print `fnv1a=xxxxxxxx`, the 32-bit FNV-1a of every
                         pixel, row after row, as R, G, B, A and Z (2 bytes,
                         little-endian): what the Cortex-M firmware prints
  --mode exact|fast      attribute interpolation: fast (default) or exact
  -h, --help             print this help

No two output files may be the same; the hash is printed after they are written.

The scene format is described in fixel's ARCHITECTURE.md, section \"Scene
files\": screen-space `triangles`, or a 3D scene with `camera`, `ambient`,
`lights`, `viewer`, `materials` and `meshes`. 3D defaults: no ambient light,
no lights, viewer \"local\", camera up [0, 1, 0], material colors [1, 1, 1] and
alpha 1, shading \"gouraud\", normals \"analytic\" for generated surfaces and
averaged for triangle meshes and OBJ files without normals, cull \"back\" for
closed surfaces and \"none\" for the others; at most 8 lights. A mesh is one of
`sphere`, `triangles`, `obj` { \"path\": FILE.obj } (relative to the scene
file), `cylinder`, `cone`, `torus` or `teapot`, moved by `translate`, `scale`
and `rotate_deg` [x, y, z, degrees]. The fixel_examples::scene docs list every
key and range.

Exit status: 0 on success; 2 on bad input (arguments or scene), with nothing
written; 1 on any other failure (a file that cannot be read or written).
";

/// Exit status for bad input: bad arguments or a bad scene; nothing written.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit status for every other failure, such as an unwritable output.
pub const EXIT_FAILURE: u8 = 1;

/// Why a run failed, with the exit status that says so.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure {
    /// [`EXIT_BAD_INPUT`] or [`EXIT_FAILURE`].
    pub code: u8,
    /// The message for standard error, without the program name.
    pub message: String,
}

impl Failure {
    fn bad_input(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_BAD_INPUT,
            message: message.into(),
        }
    }

    fn other(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_FAILURE,
            message: message.into(),
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{NAME}: error: {}", self.message)
    }
}

/// Runs the command on the arguments after the program name, printing
/// errors to standard error, and returns the exit status.
pub fn main<I: IntoIterator<Item = OsString>>(args: I) -> ExitCode {
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("{failure}");
            ExitCode::from(failure.code)
        }
    }
}

/// Runs the command on the arguments after the program name.
pub fn run<I: IntoIterator<Item = OsString>>(args: I) -> Result<(), Failure> {
    let options = match parse_args(args) {
        Ok(Command::Help) => {
            print!("{USAGE}");
            return Ok(());
        }
        Ok(Command::Render(options)) => options,
        Err(UsageError(message)) => {
            return Err(Failure::bad_input(format!(
                "{message}\nRun `{NAME} --help` for usage."
            )))
        }
    };
    let scene_path = options.scene.display();
    let bytes = fs::read(&options.scene)
        .map_err(|e| Failure::other(format!("cannot read `{scene_path}`: {e}")))?;
    // Paths in the scene (OBJ files) are relative to its directory.
    let dir = options.scene.parent().unwrap_or(Path::new(""));
    let scene = AnyScene::from_json_bytes_in(&bytes, dir)
        .map_err(|e| Failure::bad_input(format!("{scene_path}: {e}")))?;
    let frame = render_any(&scene, options.mode)
        .map_err(|e| Failure::bad_input(format!("{scene_path}: {e}")))?;
    let encoding = |e: png::EncodingError| Failure::other(format!("cannot encode PNG: {e}"));
    let mut files = Vec::new();
    for (output, path) in options.files() {
        let png = match output {
            Output::Color => color_png(&frame),
            Output::Depth => depth_png(&frame),
            Output::Gray4 => gray4_png(&to_gray4(&frame)),
        };
        files.push((path, png.map_err(encoding)?));
    }
    for (i, (path, png)) in files.iter().enumerate() {
        if let Err(failure) = write(path, png) {
            // All or nothing: do not leave the files of a failed run.
            for (written, _) in &files[..i] {
                let _ = fs::remove_file(written);
            }
            return Err(failure);
        }
    }
    if options.hash {
        writeln!(io::stdout(), "{}", Fnv1a::of_frame(&frame))
            .map_err(|e| Failure::other(format!("cannot print the hash: {e}")))?;
    }
    Ok(())
}

fn write(path: &Path, data: &[u8]) -> Result<(), Failure> {
    fs::write(path, data)
        .map_err(|e| Failure::other(format!("cannot write `{}`: {e}", path.display())))
}
