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
    /// Where to write the color PNG, if anywhere.
    pub color: Option<PathBuf>,
    /// Where to write the depth PNG, if anywhere.
    pub depth: Option<PathBuf>,
    /// Where to write the 4-bit grey PNG (what a `Gray4` display shows), if
    /// anywhere.
    pub gray4: Option<PathBuf>,
    /// Whether to print the frame's FNV-1a hash (`--hash`).
    pub hash: bool,
    /// The interpolation mode.
    pub mode: Mode,
}

/// An image file a render can write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// `--color`: R, G, B, A as an 8-bit RGBA PNG.
    Color,
    /// `--depth`: Z as a 16-bit greyscale PNG.
    Depth,
    /// `--gray4`: the 4-bit grey display's levels as an 8-bit greyscale PNG.
    Gray4,
}

impl Output {
    /// The option that names the file: `--color`, `--depth` or `--gray4`.
    pub fn option(self) -> &'static str {
        match self {
            Self::Color => "--color",
            Self::Depth => "--depth",
            Self::Gray4 => "--gray4",
        }
    }
}

impl Options {
    /// The output files given, in the order color, depth, gray4.
    pub fn files(&self) -> impl Iterator<Item = (Output, &PathBuf)> {
        [
            (Output::Color, &self.color),
            (Output::Depth, &self.depth),
            (Output::Gray4, &self.gray4),
        ]
        .into_iter()
        .filter_map(|(output, path)| Some((output, path.as_ref()?)))
    }
}

/// A command line that does not parse; the message says why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UsageError(pub String);

/// Parses the arguments after the program name.
///
/// Options take their value as the next argument or after `=`
/// (`--mode fast`, `--mode=fast`); `--hash` takes none. `--` ends the
/// options. `-h` or `--help` anywhere before `--` asks for the usage,
/// whatever else is there. `--color` is required unless `--gray4` or
/// `--hash` is given, and no two outputs may name the same file.
///
/// ```
/// use std::path::Path;
/// use fixel_examples::cli::{parse_args, Command};
/// use fixel_examples::render::Mode;
///
/// let Ok(Command::Render(o)) = parse_args(["s.json", "--color", "c.png", "--mode=fast"].map(Into::into)) else {
///     panic!("should parse");
/// };
/// assert_eq!((o.scene.to_str(), o.color.as_deref(), o.depth, o.mode), (Some("s.json"), Some(Path::new("c.png")), None, Mode::Fast));
/// let Ok(Command::Render(o)) = parse_args(["s.json", "--hash"].map(Into::into)) else {
///     panic!("should parse");
/// };
/// assert!(o.hash && o.color.is_none());
/// assert!(parse_args(["s.json".into()]).is_err()); // no output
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
    let mut gray4 = None;
    let mut hash = None;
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
            "--gray4" => set_once(&mut gray4, "--gray4", PathBuf::from(value()?))?,
            "--hash" if inline.is_some() => return Err(UsageError("--hash takes no value".into())),
            "--hash" => set_once(&mut hash, "--hash", ())?,
            "--mode" => {
                let value = value()?;
                let parsed = parse_mode(&value)?;
                set_once(&mut mode, "--mode", parsed)?;
            }
            _ => return Err(UsageError(format!("unknown option `{text}`"))),
        }
    }
    let scene = scene.ok_or_else(|| UsageError("missing the scene file (SCENE.json)".into()))?;
    let options = Options {
        scene,
        color,
        depth,
        gray4,
        hash: hash.is_some(),
        mode: mode.unwrap_or_default(),
    };
    if options.color.is_none() && options.gray4.is_none() && !options.hash {
        return Err(UsageError(
            "missing --color OUT.png (required unless --gray4 or --hash is given)".into(),
        ));
    }
    let files: Vec<_> = options.files().collect();
    for (i, (first, path)) in files.iter().enumerate() {
        if let Some((second, _)) = files[i + 1..].iter().find(|(_, p)| p == path) {
            return Err(UsageError(format!(
                "{} and {} name the same file `{}`",
                first.option(),
                second.option(),
                path.display()
            )));
        }
    }
    Ok(Command::Render(options))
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
        assert_eq!(o.color, Some(PathBuf::from("c.png")));
        assert_eq!(o.depth, Some(PathBuf::from("d.png")));
        assert_eq!((o.gray4, o.hash), (None, false));
        assert_eq!(o.mode, Mode::Fast);
        assert_eq!(options(&["s.json", "--color", "c.png"]).mode, Mode::Fast);
    }

    #[test]
    fn gray4_or_hash_make_color_optional() {
        let o = options(&["s.json", "--hash"]);
        assert_eq!(
            (o.color, o.depth, o.gray4, o.hash),
            (None, None, None, true)
        );
        let o = options(&["--gray4=g.png", "s.json", "--mode", "fast"]);
        assert_eq!(o.gray4, Some(PathBuf::from("g.png")));
        assert_eq!((o.color, o.hash, o.mode), (None, false, Mode::Fast));
        // With --hash, a depth file alone is enough.
        let o = options(&["s.json", "--depth", "d.png", "--hash"]);
        assert_eq!((o.color, o.depth), (None, Some(PathBuf::from("d.png"))));
        let o = options(&[
            "s.json", "--color", "c.png", "--gray4", "g.png", "--depth", "d.png", "--hash",
        ]);
        let files: Vec<_> = o
            .files()
            .map(|(out, p)| (out.option(), p.to_str()))
            .collect();
        assert_eq!(
            files,
            [
                ("--color", Some("c.png")),
                ("--depth", Some("d.png")),
                ("--gray4", Some("g.png"))
            ]
        );
        assert!(o.hash);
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
            "missing --color OUT.png (required unless --gray4 or --hash is given)"
        );
        assert_eq!(
            error(&["s.json", "--depth", "d.png"]),
            "missing --color OUT.png (required unless --gray4 or --hash is given)"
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
        assert_eq!(
            error(&["s.json", "--gray4", "a", "--color", "a"]),
            "--color and --gray4 name the same file `a`"
        );
        assert_eq!(
            error(&["s.json", "--gray4=a", "--depth=a", "--color", "b"]),
            "--depth and --gray4 name the same file `a`"
        );
        assert_eq!(error(&["s.json", "--gray4"]), "--gray4 needs a value");
        assert_eq!(
            error(&["s.json", "--hash", "--hash"]),
            "--hash is given twice"
        );
        assert_eq!(error(&["s.json", "--hash=yes"]), "--hash takes no value");
        // --hash takes no value, so what follows it is the scene file.
        assert_eq!(
            error(&["--hash", "s.json", "t.json"]),
            "more than one scene file"
        );
    }
}
