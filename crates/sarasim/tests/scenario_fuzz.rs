//! Property test: random damage to `scenarios/sara.toml` (a dropped, duplicated or truncated
//! line, a value of another type, NaN, infinities, negative or huge numbers, `--set` overrides
//! with such values) never makes the loader panic, and every rejection names a key path or a
//! line of the input.

use proptest::prelude::*;
use sarasim::scenario::{Origin, Override, load_str};

const SARA: &str = include_str!("../../../scenarios/sara.toml");

/// Values that break types, finiteness, signs and magnitudes.
const NASTY: &[&str] = &[
    "\"text\"",
    "''",
    "true",
    "[1, 2]",
    "[]",
    "{ a = 1 }",
    "{}",
    "1979-05-27",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "0",
    "-0.0",
    "-1",
    "1e13",
    "99999999999999999999",
    "-9223372036854775808",
    "0.5",
    "\"us1976\"",
    "\"exponential\"",
    "\"power_law\"",
    "\"vacuum\"",
];

/// `(key path, line index)` of every `key = value` line, following `[table]` and `[[array]]`
/// headers.
fn key_lines() -> Vec<(String, usize)> {
    let mut table = String::new();
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    let mut out = Vec::new();
    for (i, line) in SARA.lines().enumerate() {
        let t = line.trim();
        if let Some(name) = t.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
            let n = counts.entry(name.to_owned()).or_insert(0);
            table = format!("{name}[{n}]");
            *n += 1;
        } else if let Some(name) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
            table = name.to_owned();
        } else if let Some(eq) = t.find('=').filter(|_| !t.starts_with('#')) {
            let key = t[..eq].trim();
            let path = if table.is_empty() {
                key.to_owned()
            } else {
                format!("{table}.{key}")
            };
            out.push((path, i));
        }
    }
    out
}

#[derive(Clone, Debug)]
enum Mutation {
    DropLine(usize),
    DuplicateLine(usize),
    ReplaceValue(usize, usize),
    Negate(usize),
    Truncate(usize),
    Set(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::DropLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::ReplaceValue(a, b)),
        any::<usize>().prop_map(Mutation::Negate),
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Set(a, b)),
    ]
}

fn apply(mutations: &[Mutation]) -> (String, Vec<Override>) {
    let keys = key_lines();
    let mut lines: Vec<String> = SARA.lines().map(str::to_owned).collect();
    let mut overrides = Vec::new();
    for m in mutations {
        let key_line = |k: usize| keys[k % keys.len()].1.min(lines.len().saturating_sub(1));
        match *m {
            Mutation::DropLine(i) if !lines.is_empty() => {
                let i = i % lines.len();
                lines.remove(i);
            }
            Mutation::DuplicateLine(k) if !lines.is_empty() => {
                let i = key_line(k);
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            Mutation::ReplaceValue(k, v) if !lines.is_empty() => {
                let i = key_line(k);
                if let Some(eq) = lines[i].find('=') {
                    lines[i] = format!("{}= {}", &lines[i][..eq], NASTY[v % NASTY.len()]);
                }
            }
            Mutation::Negate(k) if !lines.is_empty() => {
                let i = key_line(k);
                if let Some(eq) = lines[i].find('=') {
                    let value_at = lines[i][eq + 1..]
                        .find(|c: char| c != ' ')
                        .map_or(lines[i].len(), |j| eq + 1 + j);
                    lines[i].insert(value_at, '-');
                }
            }
            Mutation::Truncate(at) => {
                let text = lines.join("\n");
                let mut at = at % (text.len() + 1);
                while !text.is_char_boundary(at) {
                    at -= 1;
                }
                lines = text[..at].lines().map(str::to_owned).collect();
            }
            Mutation::Set(k, v) => {
                let (path, _) = &keys[k % keys.len()];
                if let Ok(o) = format!("{path}={}", NASTY[v % NASTY.len()]).parse() {
                    overrides.push(o);
                }
            }
            _ => {}
        }
    }
    (lines.join("\n"), overrides)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, ..ProptestConfig::default() })]

    #[test]
    fn damaged_scenarios_are_rejected_with_a_key_path_or_a_line(
        mutations in prop::collection::vec(mutation(), 1..4)
    ) {
        let (text, overrides) = apply(&mutations);
        let n_lines = text.lines().count().max(1);
        if let Err(e) = load_str(&text, "sara.toml", &overrides) {
            prop_assert!(!e.diagnostics().is_empty());
            for d in e.diagnostics() {
                prop_assert!(
                    d.key_path.as_deref().is_some_and(|p| !p.is_empty()) || d.location.is_some(),
                    "unlocated rejection: {e}"
                );
                if let Some(loc) = &d.location {
                    match loc.origin {
                        Origin::File(_) => prop_assert!(loc.line >= 1 && loc.line <= n_lines + 1),
                        Origin::Override(i) => prop_assert!(i < overrides.len()),
                    }
                    prop_assert!(loc.column >= 1);
                }
            }
            prop_assert!(!e.to_string().is_empty());
        }
    }
}

#[test]
fn the_undamaged_scenario_loads() {
    assert!(load_str(SARA, "sara.toml", &[]).is_ok());
    assert!(key_lines().len() > 10);
}
