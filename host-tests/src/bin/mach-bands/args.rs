//! The command line: where the figures go and how much to sweep.

use std::path::PathBuf;

/// The usage line printed on a bad argument.
pub const USAGE: &str = "usage: mach-bands [--out DIR] [--quick]\n\
    \x20 --out DIR  write the figures, metrics.json and metrics.md into DIR (default out/mach)\n\
    \x20 --quick    fewer tessellation levels, exponents and turns (for CI)";

/// The directory written unless `--out` names another, relative to the
/// current directory.
pub const DEFAULT_OUT: &str = "out/mach";

/// What the command line asks for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Args {
    /// The output directory.
    pub out: PathBuf,
    /// The short sweep.
    pub quick: bool,
}

/// What the command line asked for instead of a run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Parsed {
    /// Run with these arguments.
    Run(Args),
    /// `--help`: print the usage and stop.
    Help,
}

/// Parses the arguments after the program's name; `Err` names the bad
/// one.
pub fn parse<I, S>(args: I) -> Result<Parsed, String>
where
    I: IntoIterator<Item = S>,
    S: Into<String>,
{
    let mut out: Option<PathBuf> = None;
    let mut quick = false;
    let mut args = args.into_iter().map(Into::into);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--quick" if !quick => quick = true,
            "--quick" => return Err("--quick given twice".into()),
            "--out" if out.is_some() => return Err("--out given twice".into()),
            "--out" => match args.next() {
                Some(dir) if !dir.is_empty() && !dir.starts_with("--") => {
                    out = Some(PathBuf::from(dir));
                }
                _ => return Err("--out needs a directory".into()),
            },
            "-h" | "--help" => return Ok(Parsed::Help),
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    Ok(Parsed::Run(Args {
        out: out.unwrap_or_else(|| PathBuf::from(DEFAULT_OUT)),
        quick,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(args: &[&str]) -> Result<Args, String> {
        match parse(args.iter().copied())? {
            Parsed::Run(a) => Ok(a),
            Parsed::Help => Err("help".into()),
        }
    }

    #[test]
    fn defaults_to_the_full_sweep_into_out_mach() {
        assert_eq!(
            run(&[]),
            Ok(Args {
                out: PathBuf::from("out/mach"),
                quick: false
            })
        );
    }

    #[test]
    fn takes_out_and_quick_in_any_order() {
        let want = Ok(Args {
            out: PathBuf::from("/tmp/m"),
            quick: true,
        });
        assert_eq!(run(&["--out", "/tmp/m", "--quick"]), want);
        assert_eq!(run(&["--quick", "--out", "/tmp/m"]), want);
    }

    #[test]
    fn refuses_what_it_does_not_know() {
        assert!(run(&["--out"]).unwrap_err().contains("--out needs"));
        assert!(run(&["--out", "--quick"]).is_err());
        assert!(run(&["--out", ""]).is_err());
        assert!(run(&["--out", "a", "--out", "b"])
            .unwrap_err()
            .contains("twice"));
        assert!(run(&["--quick", "--quick"]).is_err());
        assert!(run(&["--fast"]).unwrap_err().contains("\"--fast\""));
        assert!(run(&["dir"]).is_err());
        assert_eq!(parse(["--help"]), Ok(Parsed::Help));
    }
}
