//! `fixel-footprint [--width W --height H [--band ROWS [--bins]] [--cache]] [--json] [--elf FIRMWARE]`
//! or `fixel-footprint --elf-set NAME=FIRMWARE ... [--json]`
//!
//! The RAM a fixel configuration needs and the flash of a built firmware,
//! or the flash of a set of firmware builds (one a feature set, as
//! `scripts/firmware-features.sh` makes them) and what each saves against
//! the first; see `fixel-footprint --help` and [`fixel_examples::footprint`].

use std::io::Write as _;

fn main() -> std::process::ExitCode {
    let outcome = fixel_examples::footprint::run(std::env::args_os().skip(1));
    // A closed pipe leaves nothing to report to.
    let _ = std::io::stdout().write_all(outcome.stdout.as_bytes());
    let _ = std::io::stderr().write_all(outcome.stderr.as_bytes());
    std::process::ExitCode::from(outcome.code)
}
