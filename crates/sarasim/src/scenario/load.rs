//! The scenario loader: TOML text (+ `--set` overrides) → [`ScenarioFile`] → [`MissionSpec`],
//! with every rejection located.
//!
//! Pipeline:
//! 1. Parse the text into toml's span-preserving tree ([`toml::de::DeTable`]). Syntax errors,
//!    duplicate keys included, come with a byte span. When the file starts with `extends =
//!    "base.toml"`, the chain of bases is read through the caller's `read_file` hook, each
//!    parsed into its own range of the virtual source (below), and the files are merged, the
//!    extending file's keys over its base's ([`super::extends`]).
//! 2. Apply the overrides to that tree, in order (a key given twice is refused: which value
//!    was meant would be a guess): each VALUE is parsed as a TOML value (a bare
//!    word falls back to a string), its spans are moved into the argument's own range of a
//!    "virtual source" (file text, then every argument; `SourceMap`), and it is inserted at
//!    its key path, creating missing tables on the way. Because the tree, not the text, is
//!    edited, the file's spans stay valid and an override's spans point at the argument.
//! 3. Deserialize [`ScenarioFile`] from the tree through `serde_path_to_error`: type errors,
//!    unknown keys (every table is `deny_unknown_fields`) and missing keys get the key path
//!    from serde_path_to_error and the span from toml (or, when toml has none, from looking
//!    the path up in the tree).
//! 4. Convert every section with `to_params(path, &mut Checks)`; each [`Issue`] is located by
//!    looking its key path up in the tree (the deepest existing prefix when the key itself is
//!    absent, i.e. its default was used). All issues are reported together.
//!
//! The loader reads no files: callers hand it the text (the CLI reads the file, and hashes the
//! same bytes for provenance).

use std::borrow::Cow;
use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::load_error::{Diagnostic, ScenarioError, SourceMap};
use super::load_path::{KeyPath, Override, Segment};
use super::{Checks, Issue, ScenarioFile};
use crate::mission::MissionSpec;

/// A loaded, validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Where the text came from (a file name, or a label such as `<builtin sara>`).
    pub origin: String,
    /// The scenario as written, overrides applied (config units).
    pub file: ScenarioFile,
    /// The SI specification the phases run on.
    pub spec: MissionSpec,
    /// The overrides that were applied, in order.
    pub overrides: Vec<Override>,
    /// The `[requirements]` limits (empty when the scenario sets none).
    pub requirements: crate::mission::Requirements,
    /// The `[mission]` options (defaults when the scenario has no such table).
    pub mission: crate::mission::MissionOptions,
    /// The `[[dispersions]]` of a Monte Carlo campaign (empty when none).
    pub dispersions: Vec<crate::dispersion::Dispersion>,
    /// Warnings about accepted values, located like errors: a value outside its plausible
    /// range, a key the chosen model ignores (docs/scenario.md, "Ranges"). The caller reports
    /// them; they do not stop the run.
    pub warnings: Vec<Diagnostic>,
    /// The files the scenario extends (`extends = "..."`), nearest first, by the name the
    /// `read_file` hook got them by; empty for a scenario that extends none.
    pub extends: Vec<String>,
}

/// Loads a scenario from TOML `text`. `origin` names the text in error messages (usually the
/// file path); `overrides` are applied on top of the file, in order, and validated exactly like
/// it.
///
/// Files the scenario names (aerodynamic tables) cannot be read this way: use
/// [`load_str_with`].
pub fn load_str(
    text: &str,
    origin: &str,
    overrides: &[Override],
) -> Result<Scenario, ScenarioError> {
    load_str_with(text, origin, overrides, &super::aero::no_file_access)
}

/// [`load_str`], with `read_file(name)` returning the text of a file the scenario names
/// (`[aero.table] file`, `[aero.damping] table`), or a message saying why it cannot. The
/// caller resolves `name` (the CLI: relative to the scenario file's directory); the library
/// itself reads no files.
pub fn load_str_with(
    text: &str,
    origin: &str,
    overrides: &[Override],
    read_file: &dyn Fn(&str) -> Result<String, String>,
) -> Result<Scenario, ScenarioError> {
    let files = super::extends::resolve(text, origin, read_file)?;
    let named: Vec<(&str, &str)> = files
        .iter()
        .map(|f| (f.label.as_str(), f.text.as_ref()))
        .collect();
    let map = SourceMap::with_files(&named, overrides);
    let tree = parse_tree(&files, overrides, &map)?;
    let file = deserialize(tree.clone(), &map)?;
    let mut checks = Checks::new();
    let super::Converted {
        spec,
        requirements,
        mission,
        dispersions,
    } = file.convert(&mut checks, read_file);
    let warnings: Vec<Diagnostic> = checks
        .take_warnings()
        .iter()
        .map(|w| locate_issue(w, &tree, &map))
        .collect();
    if let Err(issues) = checks.finish(()) {
        return Err(ScenarioError::Invalid(
            issues
                .iter()
                .map(|issue| locate_issue(issue, &tree, &map))
                .collect(),
        ));
    }
    Ok(Scenario {
        origin: origin.to_owned(),
        file,
        spec,
        overrides: overrides.to_vec(),
        requirements,
        mission,
        dispersions,
        warnings,
        extends: files.iter().skip(1).map(|f| f.read_name.clone()).collect(),
    })
}

/// A scenario document with the overrides applied, before schema validation: for reading
/// values by key path (e.g. the nominal values a Monte Carlo dispersion perturbs).
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    table: toml::Table,
}

impl Document {
    /// Parses `text` and applies `overrides`; syntax and override errors as in [`load_str`].
    /// A scenario that extends another does not parse this way: use [`Document::parse_with`].
    pub fn parse(text: &str, origin: &str, overrides: &[Override]) -> Result<Self, ScenarioError> {
        Self::parse_with(text, origin, overrides, &super::aero::no_file_access)
    }

    /// [`Document::parse`], reading the files the scenario extends through `read_file` (as
    /// [`load_str_with`] does): the document is the merged chain.
    pub fn parse_with(
        text: &str,
        origin: &str,
        overrides: &[Override],
        read_file: &dyn Fn(&str) -> Result<String, String>,
    ) -> Result<Self, ScenarioError> {
        let files = super::extends::resolve(text, origin, read_file)?;
        let named: Vec<(&str, &str)> = files
            .iter()
            .map(|f| (f.label.as_str(), f.text.as_ref()))
            .collect();
        let map = SourceMap::with_files(&named, overrides);
        let tree = parse_tree(&files, overrides, &map)?;
        let table = serde::Deserialize::deserialize(toml::de::Deserializer::from(tree)).map_err(
            |e: toml::de::Error| {
                ScenarioError::Syntax(Box::new(Diagnostic {
                    key_path: None,
                    message: e.message().trim().to_owned(),
                    location: e.span().and_then(|s| map.locate(s)),
                    note: None,
                }))
            },
        )?;
        Ok(Self { table })
    }

    /// The whole document (overrides applied), e.g. to apply further values to a clone of it.
    pub fn table(&self) -> &toml::Table {
        &self.table
    }

    /// The value at `path`, if the document has it.
    pub fn get(&self, path: &KeyPath) -> Option<&toml::Value> {
        let mut current: Option<&toml::Value> = None;
        for seg in path.segments() {
            current = match (current, seg) {
                (None, Segment::Key(k)) => self.table.get(k.as_str()),
                (Some(toml::Value::Table(t)), Segment::Key(k)) => t.get(k.as_str()),
                (Some(toml::Value::Array(a)), Segment::Index(n)) => a.get(*n),
                _ => None,
            };
            current?;
        }
        current
    }

    /// The number (integer or float) at the dotted `path`.
    pub fn number(&self, path: &str) -> Option<f64> {
        match self.get(&path.parse().ok()?)? {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        }
    }

    /// The length of the array at the dotted `path`.
    pub fn array_len(&self, path: &str) -> Option<usize> {
        match self.get(&path.parse().ok()?)? {
            toml::Value::Array(a) => Some(a.len()),
            _ => None,
        }
    }
}

impl crate::dispersion::NominalSource for Document {
    fn nominal(&self, path: &str) -> Option<f64> {
        self.number(path)
    }

    fn array_len(&self, path: &str) -> Option<usize> {
        Document::array_len(self, path)
    }
}

/// Parses `files` (the scenario file, then the files it extends), merges them and applies
/// `overrides` to the span-preserving tree.
fn parse_tree<'i>(
    files: &'i [super::extends::SourceFile<'_>],
    overrides: &'i [Override],
    map: &SourceMap<'_>,
) -> Result<Spanned<DeTable<'i>>, ScenarioError> {
    let mut merged: Option<Spanned<DeTable<'i>>> = None;
    for (k, file) in files.iter().enumerate().rev() {
        let base = map.file_base(k);
        let tree = parse_file(&file.text, base, map)?;
        let moved = shifted(
            Spanned::new(tree.span(), DeValue::Table(tree.into_inner())),
            base,
        );
        let span = moved.span();
        let mut table = match moved.into_inner() {
            DeValue::Table(t) => t,
            _ => DeTable::new(),
        };
        if k > 0 {
            super::extends::prepare_base(&mut table, &file.read_name);
        } else {
            table.remove(super::extends::EXTENDS_KEY);
        }
        merged = Some(match merged {
            None => Spanned::new(span, table),
            Some(mut below) => {
                super::extends::overlay(below.get_mut(), table);
                Spanned::new(span, below.into_inner())
            }
        });
    }
    let mut tree = merged.unwrap_or_else(|| Spanned::new(0..0, DeTable::new()));
    apply_overrides(&mut tree, overrides, map)?;
    Ok(tree)
}

/// Parses one file of the chain; `base` is its offset in the virtual source (for locating a
/// syntax error).
fn parse_file<'i>(
    text: &'i str,
    base: usize,
    map: &SourceMap<'_>,
) -> Result<Spanned<DeTable<'i>>, ScenarioError> {
    DeTable::parse(text).map_err(|e| {
        let mut message = e.message().trim().to_owned();
        // toml says only "duplicate key"; name it.
        if let Some(key) = e
            .span()
            .filter(|_| message.starts_with("duplicate key"))
            .and_then(|s| text.get(s))
        {
            message = format!("{message} `{}`", key.trim());
        }
        ScenarioError::Syntax(Box::new(Diagnostic {
            key_path: None,
            message,
            location: e
                .span()
                .and_then(|s| map.locate(s.start + base..s.end + base)),
            note: None,
        }))
    })
}

/// Applies `overrides`, in order, to `tree`.
fn apply_overrides<'i>(
    tree: &mut Spanned<DeTable<'i>>,
    overrides: &'i [Override],
    map: &SourceMap<'_>,
) -> Result<(), ScenarioError> {
    for (i, o) in overrides.iter().enumerate() {
        let base = map.override_base(i);
        let value_base = base + o.value_offset;
        let key_span = base..base + o.value_offset.saturating_sub(1);
        // Two values for one key: which one the user meant is a guess, so neither is taken.
        if let Some(j) = overrides[..i].iter().position(|p| p.path == o.path) {
            let first = map.override_base(j);
            let label = map
                .locate(first..first + 1)
                .map_or_else(|| format!("argument {}", j + 1), |l| l.label);
            return Err(ScenarioError::Override(Box::new(Diagnostic {
                key_path: Some(o.path.to_string()),
                message: format!(
                    "this key is given twice (also by {label}, `{}`); keep one",
                    overrides[j].raw
                ),
                location: map.locate(key_span.clone()),
                note: None,
            })));
        }
        let value = parse_override_value(o.value()).map_err(|(message, span)| {
            ScenarioError::Override(Box::new(Diagnostic {
                key_path: Some(o.path.to_string()),
                message,
                location: map.locate(span.start + value_base..span.end + value_base),
                note: None,
            }))
        })?;
        let value = shifted(value, value_base);
        set_path(tree.get_mut(), &o.path, value, &key_span).map_err(|message| {
            ScenarioError::Override(Box::new(Diagnostic {
                key_path: Some(o.path.to_string()),
                message,
                location: map.locate(key_span.clone()),
                note: None,
            }))
        })?;
    }
    Ok(())
}

/// A `--set` VALUE as a TOML value; a bare word (`vacuum`, `power_law`, `my-run`) that is not
/// valid TOML is taken as a string.
fn parse_override_value(text: &str) -> Result<Spanned<DeValue<'_>>, (String, Range<usize>)> {
    match DeValue::parse(text) {
        Ok(v) => Ok(v),
        Err(e) => {
            let bare = text
                .chars()
                .next()
                .is_some_and(|c| c.is_alphabetic() || c == '_')
                && !text.trim().is_empty()
                && text.trim() == text
                && !text.contains(['"', '\'', '[', ']', '{', '}', '=', ',', '#', ' ', '\t']);
            if bare {
                Ok(Spanned::new(
                    0..text.len(),
                    DeValue::String(Cow::Borrowed(text)),
                ))
            } else {
                Err((
                    format!(
                        "the value is not a TOML value ({}); quote strings with spaces or symbols",
                        e.message().trim()
                    ),
                    e.span().unwrap_or(0..text.len()),
                ))
            }
        }
    }
}

/// Moves every span of `v` (keys included) by `by` bytes.
fn shifted(v: Spanned<DeValue<'_>>, by: usize) -> Spanned<DeValue<'_>> {
    let span = v.span();
    let inner = match v.into_inner() {
        DeValue::Array(mut a) => {
            for e in a.iter_mut() {
                let old = std::mem::replace(e, Spanned::new(0..0, DeValue::Boolean(false)));
                *e = shifted(old, by);
            }
            DeValue::Array(a)
        }
        DeValue::Table(t) => {
            let mut out = DeTable::new();
            for (k, v) in t {
                let ks = k.span();
                out.insert(
                    Spanned::new(ks.start + by..ks.end + by, k.into_inner()),
                    shifted(v, by),
                );
            }
            DeValue::Table(out)
        }
        other => other,
    };
    Spanned::new(span.start + by..span.end + by, inner)
}

fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a datetime",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// Sets `path` in `root` to `value`, creating missing tables on the way. Created keys and
/// tables get `key_span` (the KEY part of the argument) so errors about them point there.
fn set_path<'i>(
    root: &mut DeTable<'i>,
    path: &KeyPath,
    value: Spanned<DeValue<'i>>,
    key_span: &Range<usize>,
) -> Result<(), String> {
    let segs = path.segments();
    if segs.is_empty() {
        return Err("the key path is empty".to_owned());
    }
    let mut table: &mut DeTable<'i> = root;
    let mut i = 0;
    loop {
        let Segment::Key(key) = &segs[i] else {
            return Err(format!(
                "`{}` is a table, not an array: it has no element [{}]",
                path.prefix(i),
                index_of(&segs[i])
            ));
        };
        let spanned_key = || Spanned::new(key_span.clone(), Cow::Owned(key.clone()));
        if i + 1 == segs.len() {
            table.remove(key.as_str());
            table.insert(spanned_key(), value);
            return Ok(());
        }
        if !table.contains_key(key.as_str()) {
            if let Segment::Index(n) = segs[i + 1] {
                return Err(format!(
                    "`{}` is not in the scenario, so it has no element [{n}] to set (write the \
                     array in the file first)",
                    path.prefix(i + 1)
                ));
            }
            table.insert(
                spanned_key(),
                Spanned::new(key_span.clone(), DeValue::Table(DeTable::new())),
            );
        }
        let Some(mut slot) = table.get_mut(key.as_str()) else {
            return Err(format!("`{}` could not be created", path.prefix(i + 1)));
        };
        i += 1;
        // Walk array indices.
        while let Segment::Index(n) = segs[i] {
            let a = match slot.get_mut() {
                DeValue::Array(a) => a,
                other => {
                    return Err(format!(
                        "`{}` is {}, not an array: it has no element [{n}]",
                        path.prefix(i),
                        type_name(other)
                    ));
                }
            };
            if n >= a.len() {
                return Err(format!(
                    "`{}` has {} element(s), so index [{n}] is out of range (indices start \
                     at 0)",
                    path.prefix(i),
                    a.len()
                ));
            }
            if i + 1 == segs.len() {
                a.as_mut()[n] = value;
                return Ok(());
            }
            slot = &mut a.as_mut()[n];
            i += 1;
        }
        match slot.get_mut() {
            DeValue::Table(t) => table = t,
            other => {
                return Err(format!(
                    "`{}` is {}, not a table: it has no key `{}`",
                    path.prefix(i),
                    type_name(other),
                    match &segs[i] {
                        Segment::Key(k) => k.as_str(),
                        Segment::Index(_) => "",
                    }
                ));
            }
        }
    }
}

fn index_of(s: &Segment) -> usize {
    match s {
        Segment::Index(n) => *n,
        Segment::Key(_) => 0,
    }
}

/// Looks `path` up in the tree: the number of segments found and the span of the deepest one.
fn find_span(root: &Spanned<DeTable<'_>>, path: &KeyPath) -> (usize, Option<Range<usize>>) {
    let mut current: Option<&Spanned<DeValue<'_>>> = None;
    let mut span = None;
    let mut found = 0;
    for seg in path.segments() {
        let next = match (current.map(|c| c.get_ref()), seg) {
            (None, Segment::Key(k)) => root.get_ref().get(k.as_str()),
            (Some(DeValue::Table(t)), Segment::Key(k)) => t.get(k.as_str()),
            (Some(DeValue::Array(a)), Segment::Index(n)) => a.get(*n),
            _ => None,
        };
        match next {
            Some(v) => {
                span = Some(v.span());
                current = Some(v);
                found += 1;
            }
            None => break,
        }
    }
    (found, span)
}

/// Deserializes the tree, locating the first type error, unknown or missing key.
fn deserialize(
    tree: Spanned<DeTable<'_>>,
    map: &SourceMap<'_>,
) -> Result<ScenarioFile, ScenarioError> {
    let lookup = tree.clone();
    let de = toml::de::Deserializer::from(tree);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let mut path = e.path().to_string();
        if path == "." {
            path.clear();
        }
        let inner = e.inner();
        let message = inner.message().trim().to_owned();
        // serde reports a missing key at its table's path; name the key itself.
        let mut note = None;
        if let Some(field) = message
            .strip_prefix("missing field `")
            .and_then(|m| m.strip_suffix('`'))
        {
            path = if path.is_empty() {
                field.to_owned()
            } else {
                format!("{path}.{field}")
            };
            note = Some("the key is required; see docs/scenario.md".to_owned());
        }
        let location = inner
            .span()
            .or_else(|| {
                path.parse::<KeyPath>()
                    .ok()
                    .and_then(|p| find_span(&lookup, &p).1)
            })
            .and_then(|s| map.locate(s));
        ScenarioError::Schema(Box::new(Diagnostic {
            key_path: (!path.is_empty()).then_some(path),
            message,
            location,
            note,
        }))
    })
}

/// Locates a semantic issue by its key path.
fn locate_issue(issue: &Issue, tree: &Spanned<DeTable<'_>>, map: &SourceMap<'_>) -> Diagnostic {
    let parsed = issue.path.parse::<KeyPath>().ok();
    let (found, span, total) = match &parsed {
        Some(p) => {
            let (found, span) = find_span(tree, p);
            (found, span, p.segments().len())
        }
        None => (0, None, 0),
    };
    let note = match &parsed {
        Some(p) if found < total && found > 0 => Some(format!(
            "`{}` is not in the scenario; pointing at `{}`",
            issue.path,
            p.prefix(found)
        )),
        Some(_) if found == 0 => Some(format!("`{}` is not in the scenario", issue.path)),
        _ => None,
    };
    Diagnostic {
        key_path: Some(issue.path.clone()),
        message: issue.message.clone(),
        location: span.and_then(|s| map.locate(s)),
        note,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree_with(
        text: &'static str,
        overrides: &'static [&'static str],
    ) -> Result<toml::Table, String> {
        let overrides: &'static [Override] = Box::leak(
            overrides
                .iter()
                .map(|s| s.parse().unwrap())
                .collect::<Vec<Override>>()
                .into_boxed_slice(),
        );
        let map = SourceMap::new("t.toml", text, overrides);
        let files = [super::super::extends::SourceFile {
            label: "t.toml".into(),
            read_name: "t.toml".into(),
            text: Cow::Borrowed(text),
        }];
        match parse_tree(&files, overrides, &map) {
            Ok(tree) => serde::Deserialize::deserialize(toml::de::Deserializer::from(tree))
                .map_err(|e: toml::de::Error| e.to_string()),
            Err(e) => Err(e.to_string()),
        }
    }

    #[test]
    fn document_reads_numbers_and_array_lengths_after_overrides() {
        let text = "[a]\nx = 2\n[[a.s]]\nf = 1.5\n[[a.s]]\nf = 2.5\n";
        let o: Vec<Override> = vec!["a.s[1].f=3.25".parse().unwrap()];
        let d = Document::parse(text, "t.toml", &o).unwrap();
        assert_eq!(d.number("a.x").map(f64::to_bits), Some(2f64.to_bits()));
        assert_eq!(
            d.number("a.s[1].f").map(f64::to_bits),
            Some(3.25f64.to_bits())
        );
        assert_eq!(d.array_len("a.s"), Some(2));
        assert_eq!(d.number("a.s"), None);
        assert_eq!(d.number("a.nope"), None);
        assert!(Document::parse("a = [", "t.toml", &[]).is_err());
    }

    #[test]
    fn overrides_reach_into_arrays_of_tables_and_scalar_arrays() {
        let text = "[[a.b]]\nc = 1\n[[a.b]]\nc = 2\n[x]\nv = [1, 2, 3]\n";
        let v = tree_with(text, &["a.b[1].c=5", "x.v[2]=7.5", "x.w=\"s\""]).unwrap();
        assert_eq!(v["a"]["b"][0]["c"].as_integer(), Some(1));
        assert_eq!(v["a"]["b"][1]["c"].as_integer(), Some(5));
        assert_eq!(v["x"]["v"][2].as_float(), Some(7.5));
        assert_eq!(v["x"]["w"].as_str(), Some("s"));
    }

    #[test]
    fn overrides_create_missing_tables_and_take_bare_words_as_strings() {
        let v = tree_with("", &["p.q.r=vacuum", "p.n=-3", "p.t={ a = 1 }"]).unwrap();
        assert_eq!(v["p"]["q"]["r"].as_str(), Some("vacuum"));
        assert_eq!(v["p"]["n"].as_integer(), Some(-3));
        assert_eq!(v["p"]["t"]["a"].as_integer(), Some(1));
    }

    #[test]
    fn override_errors_name_the_path_and_the_argument() {
        let text = "[[a.b]]\nc = 1\n";
        let e = tree_with(text, &["a.b[3].c=1"]).unwrap_err();
        assert!(
            e.contains("`a.b` has 1 element(s)") && e.contains("--set argument 1"),
            "{e}"
        );
        let e = tree_with(text, &["a.z[0]=1"]).unwrap_err();
        assert!(e.contains("`a.z` is not in the scenario"), "{e}");
        let e = tree_with(text, &["a.b.c=1"]).unwrap_err();
        assert!(e.contains("`a.b` is an array, not a table"), "{e}");
        let e = tree_with(text, &["a.b[0].c.d=1"]).unwrap_err();
        assert!(e.contains("`a.b[0].c` is an integer, not a table"), "{e}");
        let e = tree_with(text, &["a.b[0].c=1.2.3"]).unwrap_err();
        assert!(e.contains("not a TOML value"), "{e}");
    }
}
