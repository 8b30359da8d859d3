//! Scenarios that compose: `extends = "base.toml"` at the top of a scenario file.
//!
//! The file that extends starts from every table and key of its base and overrides them:
//! - tables (`[platform]`, `[descent.initial]`, inline tables) are merged key by key, at every
//!   depth;
//! - any other value, arrays included, replaces the base's whole: an array of tables such as
//!   `[[dispersions]]` or `[[descent.parachutes]]` written in the extending file replaces the
//!   base's array (to change one element of a base's array, copy the array, or use `--set`).
//!
//! A base may extend another; the chain is resolved from the scenario file down. The path is
//! relative to the file that names it; the loader hands it to the caller's `read_file` hook
//! (as for aerodynamic tables), by its name relative to the scenario file's directory. Files a
//! base names (`[aero.table] file`, `[aero.damping] table`) stay relative to that base. A
//! chain that comes back to a file it holds, or is longer than [`MAX_EXTENDS_CHAIN`] files, is
//! refused. Every key keeps the location in the file that wrote it, so errors name that file,
//! line and column.

use std::borrow::Cow;
use std::path::{Component, Path, PathBuf};

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::load_error::{Diagnostic, ScenarioError, SourceMap};

/// Most files in a chain of `extends`, the scenario file included.
pub const MAX_EXTENDS_CHAIN: usize = 8;

/// The key that names the base of a scenario.
pub const EXTENDS_KEY: &str = "extends";

/// Keys whose string value names a file relative to the scenario that holds them.
const FILE_KEYS: [&[&str]; 2] = [&["aero", "table", "file"], &["aero", "damping", "table"]];

/// One file of a chain.
#[derive(Clone, Debug)]
pub(crate) struct SourceFile<'a> {
    /// How messages name it: the scenario's origin, or a base's path next to it.
    pub label: String,
    /// The name `read_file` got it by (relative to the scenario file's directory); the
    /// scenario file's own file name for the first.
    pub read_name: String,
    /// Its text.
    pub text: Cow<'a, str>,
}

/// The scenario file (`text`, named `origin`) and the files it extends, nearest first, read
/// through `read_file`. A file that is not valid TOML ends the chain there (the parser then
/// reports it with its location).
pub(crate) fn resolve<'a>(
    text: &'a str,
    origin: &str,
    read_file: &dyn Fn(&str) -> Result<String, String>,
) -> Result<Vec<SourceFile<'a>>, ScenarioError> {
    let origin_path = Path::new(origin);
    let top_name = origin_path
        .file_name()
        .map_or_else(|| origin.to_owned(), |n| n.to_string_lossy().into_owned());
    let origin_dir = origin_path.parent().unwrap_or(Path::new(""));
    let mut files = vec![SourceFile {
        label: origin.to_owned(),
        read_name: top_name,
        text: Cow::Borrowed(text),
    }];
    while let Some(last) = files.last() {
        let Ok(tree) = DeTable::parse(&last.text) else {
            break;
        };
        let Some(value) = tree.get_ref().get(EXTENDS_KEY) else {
            break;
        };
        let span = value.span();
        let here = |message: String| {
            let map = SourceMap::new(&last.label, &last.text, &[]);
            Box::new(Diagnostic {
                key_path: Some(EXTENDS_KEY.to_owned()),
                message,
                location: map.locate(span.clone()),
                note: None,
            })
        };
        let DeValue::String(base) = value.get_ref() else {
            return Err(ScenarioError::Schema(here(
                "must be a string: the path of the scenario this file extends, relative to \
                 this file"
                    .to_owned(),
            )));
        };
        let read_name = relative_to(&last.read_name, base);
        let label = if Path::new(base.as_ref()).is_absolute() {
            read_name.clone()
        } else {
            normalize(&origin_dir.join(&read_name))
        };
        if let Some(first) = files.iter().position(|f| f.read_name == read_name) {
            let chain: Vec<&str> = files[first..]
                .iter()
                .map(|f| f.label.as_str())
                .chain([label.as_str()])
                .collect();
            return Err(ScenarioError::Invalid(vec![*here(format!(
                "the scenarios extend each other in a cycle: {}",
                chain.join(" -> ")
            ))]));
        }
        if files.len() >= MAX_EXTENDS_CHAIN {
            return Err(ScenarioError::Invalid(vec![*here(format!(
                "a chain of `extends` may hold at most {MAX_EXTENDS_CHAIN} files; this one \
                 goes on past {}",
                files
                    .iter()
                    .map(|f| f.label.as_str())
                    .collect::<Vec<_>>()
                    .join(" -> ")
            ))]));
        }
        let text = read_file(&read_name).map_err(|e| {
            ScenarioError::Invalid(vec![*here(format!(
                "cannot read the scenario this file extends: {e}"
            ))])
        })?;
        files.push(SourceFile {
            label,
            read_name,
            text: Cow::Owned(text),
        });
    }
    Ok(files)
}

/// `name` (as written in the file called `from`) relative to the directory `from` is in.
fn relative_to(from: &str, name: &str) -> String {
    if Path::new(name).is_absolute() {
        return normalize(Path::new(name));
    }
    let dir = Path::new(from).parent().unwrap_or(Path::new(""));
    normalize(&dir.join(name))
}

/// `path` with `.` removed and `dir/..` folded (lexically), `/`-separated.
fn normalize(path: &Path) -> String {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if matches!(out.components().next_back(), Some(Component::Normal(_))) {
                    out.pop();
                } else {
                    out.push("..");
                }
            }
            other => out.push(other.as_os_str()),
        }
    }
    out.to_string_lossy().into_owned()
}

/// Prepares a base's parsed table for merging: drops its `extends` and makes the files it names
/// relative to the scenario file's directory (`read_name` is the base's own name there).
pub(crate) fn prepare_base(table: &mut DeTable<'_>, read_name: &str) {
    table.remove(EXTENDS_KEY);
    let dir = Path::new(read_name).parent().unwrap_or(Path::new(""));
    if dir.as_os_str().is_empty() {
        return;
    }
    for keys in FILE_KEYS {
        if let Some(s) = string_at(table, keys)
            && !Path::new(s.as_ref()).is_absolute()
        {
            *s = Cow::Owned(normalize(&dir.join(s.as_ref())));
        }
    }
}

/// The string at the key path `keys` of `table`, if there is one.
fn string_at<'t, 'i>(table: &'t mut DeTable<'i>, keys: &[&str]) -> Option<&'t mut Cow<'i, str>> {
    let (first, rest) = keys.split_first()?;
    match (table.get_mut(*first)?.get_mut(), rest.is_empty()) {
        (DeValue::String(s), true) => Some(s),
        (DeValue::Table(t), false) => string_at(t, rest),
        _ => None,
    }
}

/// `over` laid on `base`: tables merged key by key, every other value of `over` replacing the
/// base's.
pub(crate) fn overlay<'i>(base: &mut DeTable<'i>, over: DeTable<'i>) {
    for (key, value) in over {
        let merge = matches!(
            (
                base.get(key.get_ref().as_ref()).map(Spanned::get_ref),
                value.get_ref()
            ),
            (Some(DeValue::Table(_)), DeValue::Table(_))
        );
        if merge
            && let Some(slot) = base.get_mut(key.get_ref().as_ref())
            && let DeValue::Table(b) = slot.get_mut()
        {
            let span = value.span();
            if let DeValue::Table(o) = value.into_inner() {
                overlay(b, o);
            }
            // errors about the table point at the extending file's header
            let merged = std::mem::take(b);
            *slot = Spanned::new(span, DeValue::Table(merged));
            continue;
        }
        base.remove(key.get_ref().as_ref());
        base.insert(key, value);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_names_fold_dot_dot_against_the_extending_file() {
        assert_eq!(relative_to("s.toml", "sara.toml"), "sara.toml");
        assert_eq!(relative_to("sub/s.toml", "../sara.toml"), "sara.toml");
        assert_eq!(relative_to("sub/s.toml", "base/b.toml"), "sub/base/b.toml");
        assert_eq!(relative_to("s.toml", "../x/b.toml"), "../x/b.toml");
        assert_eq!(relative_to("s.toml", "./b.toml"), "b.toml");
    }
}
