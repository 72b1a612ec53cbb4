//! The command line of `fixel-render`, parsed by hand.

use std::ffi::{OsStr, OsString};
use std::path::PathBuf;

use crate::render::Mode;

/// What the command line asks for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Command {
    /// `--help`: print the usage and exit successfully.
    Help,
    /// Render a scene.
    Render(Options),
}

/// The options of a render.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Options {
    /// The scene file to read.
    pub scene: PathBuf,
    /// Where to write the color PNG.
    pub color: PathBuf,
    /// Where to write the depth PNG, if anywhere.
    pub depth: Option<PathBuf>,
    /// The interpolation mode.
    pub mode: Mode,
}

/// A command line that does not parse; the message says why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UsageError(pub String);

/// Parses the arguments after the program name.
///
/// Options take their value as the next argument or after `=`
/// (`--mode fast`, `--mode=fast`); `--` ends the options. `-h` or `--help`
/// anywhere before `--` asks for the usage, whatever else is there.
///
/// ```
/// use fixel_examples::cli::{parse_args, Command};
/// use fixel_examples::render::Mode;
///
/// let Ok(Command::Render(o)) = parse_args(["s.json", "--color", "c.png", "--mode=fast"].map(Into::into)) else {
///     panic!("should parse");
/// };
/// assert_eq!((o.scene.to_str(), o.color.to_str(), o.depth, o.mode), (Some("s.json"), Some("c.png"), None, Mode::Fast));
/// assert!(parse_args(["s.json".into()]).is_err()); // --color is required
/// ```
pub fn parse_args<I: IntoIterator<Item = OsString>>(args: I) -> Result<Command, UsageError> {
    let args: Vec<OsString> = args.into_iter().collect();
    let options = args.iter().take_while(|a| a.as_os_str() != "--");
    if options.clone().any(|a| a == "-h" || a == "--help") {
        return Ok(Command::Help);
    }
    let mut args = args.into_iter();
    let mut scene = None;
    let mut color = None;
    let mut depth = None;
    let mut mode = None;
    let mut options_done = false;
    while let Some(arg) = args.next() {
        let text = arg.to_str();
        if options_done || !text.is_some_and(|t| t.starts_with('-') && t != "-") {
            set_once(&mut scene, "scene file", PathBuf::from(arg))?;
            continue;
        }
        let text = text.unwrap_or_default();
        let (name, inline) = match text.split_once('=') {
            Some((name, value)) => (name, Some(OsString::from(value))),
            None => (text, None),
        };
        let mut value = || {
            inline
                .clone()
                .or_else(|| args.next())
                .ok_or_else(|| UsageError(format!("{name} needs a value")))
        };
        match name {
            "--" => options_done = true,
            "--color" => set_once(&mut color, "--color", PathBuf::from(value()?))?,
            "--depth" => set_once(&mut depth, "--depth", PathBuf::from(value()?))?,
            "--mode" => {
                let value = value()?;
                let parsed = parse_mode(&value)?;
                set_once(&mut mode, "--mode", parsed)?;
            }
            _ => return Err(UsageError(format!("unknown option `{text}`"))),
        }
    }
    let scene = scene.ok_or_else(|| UsageError("missing the scene file (SCENE.json)".into()))?;
    let color = color.ok_or_else(|| {
        UsageError("missing --color OUT.png (the color output is required)".into())
    })?;
    if depth.as_ref() == Some(&color) {
        return Err(UsageError(format!(
            "--color and --depth name the same file `{}`",
            color.display()
        )));
    }
    Ok(Command::Render(Options {
        scene,
        color,
        depth,
        mode: mode.unwrap_or_default(),
    }))
}

fn parse_mode(value: &OsStr) -> Result<Mode, UsageError> {
    value
        .to_str()
        .unwrap_or("\u{fffd}")
        .parse()
        .map_err(|e| UsageError(format!("--mode: {e}")))
}

fn set_once<T>(slot: &mut Option<T>, what: &str, value: T) -> Result<(), UsageError> {
    if slot.is_some() {
        let what = if what.starts_with('-') {
            format!("{what} is given twice")
        } else {
            format!("more than one {what}")
        };
        return Err(UsageError(what));
    }
    *slot = Some(value);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Command, UsageError> {
        parse_args(args.iter().map(OsString::from))
    }

    fn options(args: &[&str]) -> Options {
        match parse(args) {
            Ok(Command::Render(o)) => o,
            other => panic!("{args:?} gave {other:?}"),
        }
    }

    fn error(args: &[&str]) -> String {
        match parse(args) {
            Err(UsageError(message)) => message,
            other => panic!("{args:?} gave {other:?}"),
        }
    }

    #[test]
    fn options_take_values_either_way_and_in_any_order() {
        let o = options(&[
            "--depth=d.png",
            "--mode",
            "fast",
            "s.json",
            "--color",
            "c.png",
        ]);
        assert_eq!(o.scene, PathBuf::from("s.json"));
        assert_eq!(o.color, PathBuf::from("c.png"));
        assert_eq!(o.depth, Some(PathBuf::from("d.png")));
        assert_eq!(o.mode, Mode::Fast);
        assert_eq!(options(&["s.json", "--color", "c.png"]).mode, Mode::Exact);
    }

    #[test]
    fn a_double_dash_ends_the_options() {
        let o = options(&["--color", "c.png", "--", "--odd-name.json"]);
        assert_eq!(o.scene, PathBuf::from("--odd-name.json"));
        // A lone dash is a file name, not an option.
        assert_eq!(
            options(&["-", "--color", "c.png"]).scene,
            PathBuf::from("-")
        );
    }

    #[test]
    fn help_wins_wherever_it_stands() {
        assert_eq!(
            parse(&["s.json", "--mode", "slow", "-h"]),
            Ok(Command::Help)
        );
        assert_eq!(
            parse(&["s.json", "--help", "--mode", "slow"]),
            Ok(Command::Help)
        );
        // After `--`, `--help` is a file name.
        assert_eq!(
            options(&["--color", "c.png", "--", "--help"]).scene,
            PathBuf::from("--help")
        );
    }

    #[test]
    fn bad_command_lines_say_what_is_wrong() {
        assert_eq!(
            error(&["--color", "c.png"]),
            "missing the scene file (SCENE.json)"
        );
        assert_eq!(
            error(&["s.json"]),
            "missing --color OUT.png (the color output is required)"
        );
        assert_eq!(error(&["s.json", "--color"]), "--color needs a value");
        assert_eq!(
            error(&["s.json", "--color", "a", "--color", "b"]),
            "--color is given twice"
        );
        assert_eq!(
            error(&["s.json", "t.json", "--color", "a"]),
            "more than one scene file"
        );
        assert_eq!(
            error(&["s.json", "--colour", "a"]),
            "unknown option `--colour`"
        );
        assert_eq!(
            error(&["s.json", "--color", "a", "--mode=Exact"]),
            "--mode: unknown mode `Exact`, expected `exact` or `fast`"
        );
        assert_eq!(
            error(&["s.json", "--color", "a", "--depth", "a"]),
            "--color and --depth name the same file `a`"
        );
    }
}
