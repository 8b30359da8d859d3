//! Scenario errors that point at the input: file, line, column, key path, the source line and a
//! caret under the offending text; or, for a value given with `--set`, the argument itself.
//!
//! Rendering is hand-rolled (a few dozen lines) rather than miette's: the messages are plain
//! text for a terminal or a log, one screen long, and need no colour or terminal detection.

use std::fmt;
use std::ops::Range;

use super::load_path::Override;

/// Where the offending text came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// The scenario file (its name as given to the loader).
    File(String),
    /// The `--set` argument with this index (0-based, in the order given).
    Override(usize),
}

/// A place in the input.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file or `--set` argument.
    pub origin: Origin,
    /// How the origin is named in messages: the file name, or `--set argument 2`.
    pub label: String,
    /// Line, 1-based (always 1 for a `--set` argument).
    pub line: usize,
    /// Column, 1-based, in characters.
    pub column: usize,
    /// The text of that line (the whole `KEY=VALUE` argument for `--set`).
    pub source_line: String,
    /// Number of characters to underline (at least 1).
    pub width: usize,
}

/// One problem with a scenario, as precisely located as the input allows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// The key path (`descent.parachutes[1].cd`), when the problem belongs to a key.
    pub key_path: Option<String>,
    /// What is wrong.
    pub message: String,
    /// Where, when known.
    pub location: Option<Location>,
    /// An extra line of explanation (e.g. that a key is absent and its default was used).
    pub note: Option<String>,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.key_path {
            Some(p) if !p.is_empty() => write!(f, "`{p}`: {}", self.message)?,
            _ => f.write_str(&self.message)?,
        }
        if let Some(loc) = &self.location {
            let (label, text, caret_shift) = match &loc.origin {
                Origin::File(_) => (
                    format!("{}:{}:{}", loc.label, loc.line, loc.column),
                    loc.source_line.clone(),
                    0,
                ),
                Origin::Override(_) => {
                    let flag = loc.label.split(' ').next().unwrap_or("--set");
                    (
                        format!("{} (column {})", loc.label, loc.column),
                        format!("{flag} {}", loc.source_line),
                        flag.chars().count() + 1,
                    )
                }
            };
            let gutter = match loc.origin {
                Origin::File(_) => loc.line.to_string(),
                Origin::Override(_) => " ".to_owned(),
            };
            let pad = " ".repeat(gutter.len());
            write!(
                f,
                "\n{pad}--> {label}\n{pad} |\n{gutter} | {text}\n{pad} | "
            )?;
            write!(
                f,
                "{}{}",
                " ".repeat(caret_shift + loc.column.saturating_sub(1)),
                "^".repeat(loc.width.max(1))
            )?;
        }
        if let Some(note) = &self.note {
            write!(f, "\n  = note: {note}")?;
        }
        Ok(())
    }
}

/// Why a scenario was rejected. Each variant's diagnostics name the file, line and column
/// (or the `--set` argument) and, where there is one, the key path.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ScenarioError {
    /// Not valid TOML (including duplicate keys).
    #[error("scenario is not valid TOML: {0}")]
    Syntax(Box<Diagnostic>),
    /// Valid TOML that does not fit the schema: wrong type, unknown key, missing key.
    #[error("scenario does not fit the schema: {0}")]
    Schema(Box<Diagnostic>),
    /// A `--set` value that is not a TOML value, or a path that cannot be set.
    #[error("bad --set override: {0}")]
    Override(Box<Diagnostic>),
    /// Values that break a rule (non-positive mass, NaN, stroke longer than the spring, ...);
    /// all of them are reported.
    #[error("{}", render_invalid(.0))]
    Invalid(Vec<Diagnostic>),
}

fn render_invalid(diags: &[Diagnostic]) -> String {
    let mut s = match diags.len() {
        1 => "scenario has an invalid value: ".to_owned(),
        n => format!("scenario has {n} invalid values:\n"),
    };
    for (i, d) in diags.iter().enumerate() {
        if diags.len() == 1 {
            s.push_str(&d.to_string());
            continue;
        }
        if i > 0 {
            s.push('\n');
        }
        // A list: indent each diagnostic's continuation lines under its bullet.
        for (j, line) in d.to_string().lines().enumerate() {
            s.push_str(if j == 0 { "- " } else { "\n  " });
            s.push_str(line);
        }
    }
    s
}

impl ScenarioError {
    /// The error on one line, without source excerpts (for a table cell or a log line):
    /// `` `platform.mass_kg`: must be > 0 (got -5); ... ``.
    pub fn brief(&self) -> String {
        self.diagnostics()
            .iter()
            .map(|d| match &d.key_path {
                Some(p) if !p.is_empty() => format!("`{p}`: {}", d.message),
                _ => match &d.location {
                    Some(l) => format!("{}:{}:{}: {}", l.label, l.line, l.column, d.message),
                    None => d.message.clone(),
                },
            })
            .collect::<Vec<_>>()
            .join("; ")
    }

    /// Every diagnostic of the error.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        match self {
            ScenarioError::Syntax(d) | ScenarioError::Schema(d) | ScenarioError::Override(d) => {
                std::slice::from_ref(&**d)
            }
            ScenarioError::Invalid(ds) => ds,
        }
    }
}

/// Maps byte spans of the "virtual source" (the scenario file's text, the texts of the files it
/// extends, then every `--set` argument) back to file lines or arguments. Each file and each
/// argument starts at its own base offset; the scenario file itself at 0.
#[derive(Clone, Debug)]
pub(crate) struct SourceMap<'a> {
    /// Base offset, name and text of each file, the scenario file first.
    files: Vec<(usize, &'a str, &'a str)>,
    /// Base offset, text and label (`--set argument 2`) of each override.
    overrides: Vec<(usize, &'a str, String)>,
}

impl<'a> SourceMap<'a> {
    pub(crate) fn new(name: &'a str, text: &'a str, overrides: &'a [Override]) -> Self {
        Self::with_files(&[(name, text)], overrides)
    }

    /// The map of several files (`(name, text)`, the scenario file first, then the files it
    /// extends) and the overrides.
    pub(crate) fn with_files(files: &[(&'a str, &'a str)], overrides: &'a [Override]) -> Self {
        // One byte of gap after each file and each argument, so that an end-of-file span
        // (start == text.len()) is never mistaken for the first byte of what follows.
        let mut base = 0;
        let mut file_list = Vec::with_capacity(files.len());
        for (name, text) in files {
            file_list.push((base, *name, *text));
            base += text.len() + 1;
        }
        let mut list = Vec::with_capacity(overrides.len());
        for (i, o) in overrides.iter().enumerate() {
            // Numbered among the arguments of the same flag, as the user typed them.
            let k = overrides[..i].iter().filter(|p| p.flag == o.flag).count() + 1;
            list.push((base, o.raw.as_str(), format!("{} argument {k}", o.flag)));
            base += o.raw.len() + 1;
        }
        Self {
            files: file_list,
            overrides: list,
        }
    }

    /// Base offset of file `k` (0: the scenario file) in the virtual source.
    pub(crate) fn file_base(&self, k: usize) -> usize {
        self.files.get(k).map_or(usize::MAX / 2, |f| f.0)
    }

    /// Base offset of override `i` in the virtual source.
    pub(crate) fn override_base(&self, i: usize) -> usize {
        self.overrides.get(i).map_or(usize::MAX / 2, |o| o.0)
    }

    pub(crate) fn locate(&self, span: Range<usize>) -> Option<Location> {
        if let Some((base, name, text)) = self
            .files
            .iter()
            .find(|(base, _, text)| span.start >= *base && span.start <= base + text.len())
        {
            let local = span.start - base..span.end.saturating_sub(*base);
            return Some(locate_in(
                text,
                local,
                Origin::File((*name).to_owned()),
                (*name).to_owned(),
                true,
            ));
        }
        let (i, (base, raw, label)) = self
            .overrides
            .iter()
            .enumerate()
            .rev()
            .find(|(_, (base, _, _))| span.start >= *base)?;
        let local = span.start - base..span.end.saturating_sub(*base);
        Some(locate_in(
            raw,
            local,
            Origin::Override(i),
            label.clone(),
            false,
        ))
    }
}

fn locate_in(
    text: &str,
    span: Range<usize>,
    origin: Origin,
    label: String,
    multiline: bool,
) -> Location {
    let start = floor_char_boundary(text, span.start.min(text.len()));
    let end = floor_char_boundary(text, span.end.clamp(start, text.len()));
    let (line_start, line) = if multiline {
        let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
        (line_start, text[..start].matches('\n').count() + 1)
    } else {
        (0, 1)
    };
    let line_end = if multiline {
        text[line_start..]
            .find('\n')
            .map_or(text.len(), |i| line_start + i)
    } else {
        text.len()
    };
    let source_line = text[line_start..line_end].trim_end_matches('\r').to_owned();
    let column = text[line_start..start].chars().count() + 1;
    let width = text[start..end.min(line_end).max(start)].chars().count();
    Location {
        origin,
        label,
        line,
        column,
        source_line,
        width: width.max(1),
    }
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_map_to_line_column_and_caret() {
        let text = "a = 1\n[platform]\nmass_kg = -215.0\n";
        let map = SourceMap::new("s.toml", text, &[]);
        let start = text.find("-215").unwrap();
        let loc = map.locate(start..start + 6).unwrap();
        assert_eq!((loc.line, loc.column, loc.width), (3, 11, 6));
        assert_eq!(loc.source_line, "mass_kg = -215.0");
        let d = Diagnostic {
            key_path: Some("platform.mass_kg".into()),
            message: "must be > 0 (got -215)".into(),
            location: Some(loc),
            note: None,
        };
        let shown = d.to_string();
        assert!(shown.contains("--> s.toml:3:11"), "{shown}");
        assert!(shown.ends_with("  |           ^^^^^^"), "{shown}");
    }

    #[test]
    fn spans_past_the_file_map_to_the_set_argument() {
        let text = "x = 1\n";
        let o: Vec<Override> = vec![
            "a=1".parse().unwrap(),
            "platform.mass_kg=-5".parse().unwrap(),
        ];
        let map = SourceMap::new("s.toml", text, &o);
        let base = map.override_base(1);
        let loc = map.locate(base + 17..base + 19).unwrap();
        assert_eq!(loc.origin, Origin::Override(1));
        assert_eq!((loc.line, loc.column, loc.width), (1, 18, 2));
        let eof = map.locate(text.len()..text.len()).unwrap();
        assert_eq!(eof.origin, Origin::File("s.toml".into()));
    }
}
