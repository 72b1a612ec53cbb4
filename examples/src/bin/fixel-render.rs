//! `fixel-render SCENE.json --color OUT.png [--depth OUT_DEPTH.png] [--mode exact|fast]`
//!
//! Renders a screen-space or 3D scene file; see `fixel-render --help`.

fn main() -> std::process::ExitCode {
    fixel_examples::cli::main(std::env::args_os().skip(1))
}
