//! Command-line reading shared by the examples: clap (derive) options, the output folder
//! every example writes into, and the parse used by the scene examples and their tests.
//!
//! One spelling per quantity across all examples: `--particles`, `--restitution`,
//! `--friction`, `--t-end`, `--contact-time`, `--seed`, `--out`.

use std::ffi::OsString;
use std::path::PathBuf;

use clap::{Args, Command, CommandFactory, FromArgMatches, Parser};

/// The `--out DIR` option of every example.
#[derive(Debug, Clone, Default, Args)]
pub struct Output {
    /// Output folder [default: out/<example name>]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

impl Output {
    /// The output folder (`--out`, default `out/<example>`), created.
    ///
    /// # Errors
    /// The folder cannot be created.
    pub fn dir(&self, example: &str) -> Result<PathBuf, String> {
        let dir = self
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(example));
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        Ok(dir)
    }
}

/// Lets every option that takes a value take a negative number (`--spin -3.5`).
fn numbers_may_be_negative(command: Command) -> Command {
    command.mut_args(|arg| {
        if arg.get_action().takes_values() {
            arg.allow_negative_numbers(true)
        } else {
            arg
        }
    })
}

/// Parses an example's command line from the process arguments; prints clap's message and
/// exits (status 2; 0 for `--help`) on an unknown option or a value that does not parse.
#[must_use]
pub fn parse<C: Parser>() -> C {
    let mut matches = numbers_may_be_negative(C::command()).get_matches();
    C::from_arg_matches_mut(&mut matches).unwrap_or_else(|e| e.exit())
}

/// A scene's options with the output folder: the command line of a scene example.
#[derive(Debug, Parser)]
struct SceneCli<O: Args> {
    #[command(flatten)]
    options: O,
    #[command(flatten)]
    output: Output,
}

/// Parses a scene's options from `args` (the first item is the program name).
///
/// # Errors
/// clap's error: an unknown option, a value that does not parse (named), or a request
/// for `--help` / `--version` (whose text the error carries).
pub fn try_parse_scene<O, I, T>(
    name: &'static str,
    about: &str,
    args: I,
) -> Result<(O, Output), clap::Error>
where
    O: Args + FromArgMatches,
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let command = numbers_may_be_negative(SceneCli::<O>::command())
        .name(name)
        .about(about.to_string());
    let mut matches = command.try_get_matches_from(args)?;
    let cli = SceneCli::<O>::from_arg_matches_mut(&mut matches)?;
    Ok((cli.options, cli.output))
}

/// The options of a scene given as `--name value` words (no program name), checked by
/// `validate`: the command line as the scene's example reads it, for tests.
///
/// # Errors
/// clap's error or the validation's, as text.
pub fn scene_options<O: Args + FromArgMatches>(
    words: &[&str],
    validate: fn(&O) -> Result<(), String>,
) -> Result<O, String> {
    let args = std::iter::once("scene").chain(words.iter().copied());
    let (options, _) = try_parse_scene::<O, _, _>("scene", "", args).map_err(|e| e.to_string())?;
    validate(&options)?;
    Ok(options)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Args)]
    struct Demo {
        /// A speed (m/s).
        #[arg(long, default_value_t = 1.5)]
        speed: f64,
    }

    fn parse(words: &[&str]) -> Result<Demo, String> {
        scene_options(words, |_| Ok(()))
    }

    #[test]
    fn parses_values_negative_numbers_and_rejects_unknown_options() {
        assert_eq!(
            parse(&["--speed", "-3.5"]).unwrap().speed.to_bits(),
            (-3.5f64).to_bits()
        );
        assert_eq!(
            parse(&["--speed=2"]).unwrap().speed.to_bits(),
            2f64.to_bits()
        );
        assert_eq!(parse(&[]).unwrap().speed.to_bits(), 1.5f64.to_bits());
        assert!(parse(&["--typo", "1"]).is_err());
        assert!(parse(&["stray"]).is_err());
        assert!(parse(&["--speed", "fast"]).is_err());
    }
}
