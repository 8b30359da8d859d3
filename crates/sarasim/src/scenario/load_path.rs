//! Key paths (`descent.parachutes[1].cd`) and `--set KEY=VALUE` overrides.
//!
//! A key path is a dot-separated list of bare TOML keys (letters, digits, `_`, `-`), each
//! optionally followed by array indices `[i]`. It is the same notation the error messages use
//! (serde_path_to_error's and [`Checks`](super::Checks)'), so a path copied from an error can
//! be pasted into `--set`.

use std::fmt;
use std::str::FromStr;

/// One step of a [`KeyPath`].
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Segment {
    /// A table key.
    Key(String),
    /// An array index (0-based).
    Index(usize),
}

/// A dotted key path with array indices, e.g. `separation.springs[3].force_scale`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct KeyPath(pub Vec<Segment>);

impl KeyPath {
    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.0
    }

    /// The path made of the first `n` segments.
    pub fn prefix(&self, n: usize) -> KeyPath {
        KeyPath(self.0[..n.min(self.0.len())].to_vec())
    }

    /// True for the empty path (the document root).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Segment::Key(k) if i == 0 => f.write_str(k)?,
                Segment::Key(k) => write!(f, ".{k}")?,
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// A malformed key path.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("bad key path `{path}`: {reason}")]
pub struct KeyPathError {
    /// The text given.
    pub path: String,
    /// What is wrong with it.
    pub reason: String,
}

fn is_bare_key_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '-'
}

impl FromStr for KeyPath {
    type Err = KeyPathError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = |reason: &str| KeyPathError {
            path: s.to_owned(),
            reason: reason.to_owned(),
        };
        if s.is_empty() {
            return Err(err("it is empty"));
        }
        let mut segments = Vec::new();
        for part in s.split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            if key.is_empty() {
                return Err(err(
                    "every `.`-separated part must start with a key (letters, digits, `_`, `-`)",
                ));
            }
            if let Some(c) = key.chars().find(|c| !is_bare_key_char(*c)) {
                return Err(err(&format!(
                    "`{c}` is not allowed in a key (use letters, digits, `_`, `-`; `[i]` for array elements)"
                )));
            }
            segments.push(Segment::Key(key.to_owned()));
            while !rest.is_empty() {
                let Some(close) = rest.find(']') else {
                    return Err(err("`[` without a closing `]`"));
                };
                let inner = &rest[1..close];
                let index: usize = inner.parse().map_err(|_| {
                    err(&format!(
                        "`[{inner}]` is not an array index (a non-negative integer)"
                    ))
                })?;
                segments.push(Segment::Index(index));
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return Err(err("after `]` comes `.`, `[` or the end of the path"));
                }
            }
        }
        Ok(KeyPath(segments))
    }
}

/// One `--set KEY=VALUE` override, as given on the command line.
///
/// The value is kept as text: it is parsed as a TOML value (number, string, boolean, array,
/// inline table) when the scenario is loaded, with a bare word (`vacuum`, `power_law`) taken as
/// a string, so that its errors point at the argument.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Override {
    /// The key path.
    pub path: KeyPath,
    /// The whole argument, `KEY=VALUE`.
    pub raw: String,
    /// Byte offset of VALUE in `raw`.
    pub value_offset: usize,
    /// The command-line flag it came from, for messages (`--set`; `--vary` for sweep points).
    pub flag: String,
}

impl Override {
    /// The VALUE text.
    pub fn value(&self) -> &str {
        self.raw.get(self.value_offset..).unwrap_or("")
    }

    /// An override from a path and a value text (as if given as `path=value`).
    pub fn new(path: &str, value: &str) -> Result<Self, OverrideError> {
        format!("{path}={value}").parse()
    }

    /// The same override, attributed to another command-line flag in messages.
    pub fn with_flag(mut self, flag: &str) -> Self {
        self.flag = flag.to_owned();
        self
    }
}

impl fmt::Display for Override {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.raw)
    }
}

/// A `--set` argument that is not `KEY=VALUE` with a well-formed key path.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum OverrideError {
    /// No `=`.
    #[error("`{0}` is not KEY=VALUE (e.g. separation.offset_mm=35)")]
    NoEquals(String),
    /// The key path is malformed.
    #[error(transparent)]
    Path(#[from] KeyPathError),
    /// Nothing after `=`.
    #[error("`{0}` has no value after `=` (write a TOML value; strings may be bare words)")]
    EmptyValue(String),
}

impl FromStr for Override {
    type Err = OverrideError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let Some(eq) = s.find('=') else {
            return Err(OverrideError::NoEquals(s.to_owned()));
        };
        let path: KeyPath = s[..eq].trim().parse()?;
        if s[eq + 1..].trim().is_empty() {
            return Err(OverrideError::EmptyValue(s.to_owned()));
        }
        Ok(Override {
            path,
            raw: s.to_owned(),
            value_offset: eq + 1,
            flag: "--set".to_owned(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_paths_round_trip_with_indices() {
        for s in [
            "platform.mass_kg",
            "separation.springs[3].force_scale",
            "a[0][2].b",
            "x",
        ] {
            let p: KeyPath = s.parse().unwrap();
            assert_eq!(p.to_string(), s);
        }
        let p: KeyPath = "descent.parachutes[1].cd".parse().unwrap();
        assert_eq!(
            p.0,
            vec![
                Segment::Key("descent".into()),
                Segment::Key("parachutes".into()),
                Segment::Index(1),
                Segment::Key("cd".into())
            ]
        );
    }

    #[test]
    fn malformed_key_paths_say_why() {
        for s in [
            "", "a..b", "a.b[", "a.b[x]", "a[-1]", "a b", "a[0]b", ".a", "a.",
        ] {
            assert!(s.parse::<KeyPath>().is_err(), "{s}");
        }
    }

    #[test]
    fn overrides_split_at_the_first_equals() {
        let o: Override = "name=a=b".parse().unwrap();
        assert_eq!(o.path.to_string(), "name");
        assert_eq!(o.value(), "a=b");
        assert!(matches!(
            "platform.mass_kg".parse::<Override>(),
            Err(OverrideError::NoEquals(_))
        ));
        assert!(matches!(
            "platform.mass_kg= ".parse::<Override>(),
            Err(OverrideError::EmptyValue(_))
        ));
        assert!(matches!(
            "platform..mass_kg=1".parse::<Override>(),
            Err(OverrideError::Path(_))
        ));
    }
}
