//! `fixel-render SCENE.json [--color OUT.png] [--depth OUT_DEPTH.png] [--gray4 OUT_GRAY.png] [--hash] [--mode exact|fast]`
//!
//! Renders a screen-space or 3D scene file and writes the frame's color
//! (8-bit RGBA PNG), depth (16-bit grey PNG) and what a 4-bit grey display
//! shows (8-bit grey PNG of `level * 17`), and with `--hash` prints
//! `fnv1a=xxxxxxxx`, the FNV-1a hash of the frame the Cortex-M firmware
//! prints too. `--color` is required unless `--gray4` or `--hash` is given;
//! see `fixel-render --help`.

fn main() -> std::process::ExitCode {
    fixel_examples::cli::main(std::env::args_os().skip(1))
}
