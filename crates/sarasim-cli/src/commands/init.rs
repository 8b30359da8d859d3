//! `sarasim init NAME [--from capsule|sara]`: write a commented scenario to start a new vehicle
//! from.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::error::CliError;

/// The `--help` text of `sarasim init`.
pub const INIT_LONG_ABOUT: &str = "\
Write NAME.toml (NAME as given when it already ends in .toml), a commented scenario that runs \
as written, to start a new vehicle from: --from capsule (the default) is a minimal 500 kg \
capsule flying coast -> entry -> descent under a drogue and a main parachute, every value a \
placeholder to replace; --from sara is the full SARA scenario of the reference paper \
(scenarios/sara.toml), every phase from separation to splashdown. An existing file is never \
overwritten (exit 2).

Examples:
  sarasim init my-capsule
  sarasim check my-capsule.toml
  sarasim run my-capsule.toml --out my-capsule-run
  sarasim init my-sara --from sara";

/// The templates `sarasim init` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Template {
    /// A minimal capsule: coast, entry, descent.
    Capsule,
    /// The SARA scenario of the reference paper, every phase.
    Sara,
}

impl Template {
    /// The template's text, with `name` as its `name` key.
    pub fn text(self, name: &str) -> String {
        let (text, line) = match self {
            Template::Capsule => (
                include_str!("../../templates/capsule.toml"),
                "name = \"capsule\"",
            ),
            Template::Sara => (
                include_str!("../../../../scenarios/sara.toml"),
                "name = \"sara\"",
            ),
        };
        let quoted: String = name
            .chars()
            .flat_map(|c| match c {
                '"' | '\\' => vec!['\\', c],
                c if c.is_control() => vec![],
                c => vec![c],
            })
            .collect();
        text.replacen(line, &format!("name = \"{quoted}\""), 1)
    }
}

/// Arguments of `sarasim init`.
#[derive(Debug, Args)]
pub struct InitArgs {
    /// The scenario's name; the file written is NAME.toml.
    #[arg(value_name = "NAME")]
    pub name: PathBuf,
    /// The template.
    #[arg(long, value_enum, default_value_t = Template::Capsule)]
    pub from: Template,
}

/// Writes the template; an existing file is an input error (exit 2).
pub fn init(args: &InitArgs) -> Result<(), CliError> {
    let path = if args.name.extension().is_some_and(|e| e == "toml") {
        args.name.clone()
    } else {
        let mut p = args.name.clone().into_os_string();
        p.push(".toml");
        PathBuf::from(p)
    };
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .ok_or_else(|| CliError::Input(format!("`{}` names no file", args.name.display())))?;
    // create_new: refused when the file exists, even if it appears after a check
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&path)
        .map_err(|e| {
            CliError::Input(if e.kind() == std::io::ErrorKind::AlreadyExists {
                format!(
                    "`{}` exists; sarasim init never overwrites a file (choose another NAME)",
                    path.display()
                )
            } else {
                format!("cannot create `{}`: {e}", path.display())
            })
        })?;
    file.write_all(args.from.text(&name).as_bytes())
        .map_err(|e| CliError::Output(format!("cannot write `{}`: {e}", path.display())))?;
    eprintln!(
        "wrote {}; next: sarasim check {}",
        path.display(),
        path.display()
    );
    Ok(())
}
