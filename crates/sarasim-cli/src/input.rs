//! Reading a scenario file: the bytes are read once, hashed (SHA-256, for provenance) and
//! handed to the library's loader with the `--set` overrides.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use sarasim::campaign::runner::Files;
use sarasim::scenario::load::load_str_with;
use sarasim::scenario::{Override, Scenario, ScenarioError};
use sha2::{Digest, Sha256};

use crate::error::CliError;

/// Largest scenario file, or file a scenario names (an aerodynamic table), that is read:
/// 16 MiB (the bundled scenarios are a few kB, a fine (α, M) table a few MB).
pub const MAX_INPUT_BYTES: u64 = 16 * 1024 * 1024;

/// Reads the regular file `path`, at most [`MAX_INPUT_BYTES`] of it. A directory, device or
/// pipe (`/dev/zero`, a FIFO) is refused before it is opened, so reading never blocks or runs
/// without end; a bigger file is refused. `what` names the file in messages ("scenario file").
pub fn read_bounded(path: &Path, what: &str) -> Result<Vec<u8>, String> {
    let cannot =
        |e: &dyn std::fmt::Display| format!("cannot read {what} `{}`: {e}", path.display());
    let meta = std::fs::metadata(path).map_err(|e| cannot(&e))?;
    let not_regular = || {
        cannot(&"it is not a regular file (a directory, device or pipe); give the path of a file")
    };
    if !meta.is_file() {
        return Err(not_regular());
    }
    let too_big = |len: u64| {
        cannot(&format!(
            "it has {len} bytes, more than the limit of {MAX_INPUT_BYTES} (16 MiB)"
        ))
    };
    if meta.len() > MAX_INPUT_BYTES {
        return Err(too_big(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(|e| cannot(&e))?;
    // the path may have changed between the two looks
    if !file.metadata().map_err(|e| cannot(&e))?.is_file() {
        return Err(not_regular());
    }
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| cannot(&e))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

/// [`read_bounded`] as UTF-8 text; a non-UTF-8 file is an error naming the line and column of
/// its first invalid byte.
pub fn read_text_bounded(path: &Path, what: &str) -> Result<String, String> {
    let bytes = read_bounded(path, what)?;
    utf8_text(bytes, &path.display().to_string(), what)
}

/// `bytes` as text, or why not: the line and column (in characters, from 1) of the first
/// invalid byte, and its byte offset.
fn utf8_text(bytes: Vec<u8>, name: &str, what: &str) -> Result<String, String> {
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let before = &e.as_bytes()[..offset];
        let line = before.iter().filter(|b| **b == b'\n').count() + 1;
        let line_start = before
            .iter()
            .rposition(|b| *b == b'\n')
            .map_or(0, |i| i + 1);
        let column =
            std::str::from_utf8(&before[line_start..]).map_or(1, |s| s.chars().count() + 1);
        format!(
            "{what} `{name}` is not UTF-8 text (invalid byte at {name}:{line}:{column}, byte \
             offset {offset})"
        )
    })
}

/// A scenario file as read from disk.
#[derive(Clone, Debug)]
pub struct ScenarioSource {
    /// The path as given.
    pub path: PathBuf,
    /// The text.
    pub text: String,
    /// SHA-256 of the bytes, lower-case hex.
    pub sha256: String,
    /// The files the loads so far read (the scenarios it extends, aerodynamic tables): name
    /// relative to the scenario's directory → SHA-256 of the text (empty when unreadable).
    files_read: Arc<Mutex<BTreeMap<String, String>>>,
}

impl ScenarioSource {
    /// Reads `path` ([`read_bounded`]). A missing, unreadable, non-regular, too big or
    /// non-UTF-8 file is an input error (exit 2).
    pub fn read(path: &Path) -> Result<Self, CliError> {
        let bytes = read_bounded(path, "scenario file").map_err(CliError::Input)?;
        let sha256 = sha256_hex(&bytes);
        let text = utf8_text(bytes, &path.display().to_string(), "scenario file")
            .map_err(CliError::Input)?;
        Ok(Self {
            path: path.to_owned(),
            text,
            sha256,
            files_read: Arc::default(),
        })
    }

    /// A scenario given as text; `path` names it, and files it names are read relative to
    /// the directory of `path`.
    pub fn from_text(path: PathBuf, text: String) -> Self {
        Self {
            path,
            sha256: sha256_hex(text.as_bytes()),
            text,
            files_read: Arc::default(),
        }
    }

    /// The files the scenario's loads have read (the scenarios it extends, the aerodynamic
    /// tables it names), by name relative to its directory, with the SHA-256 of each text
    /// (empty for a file that could not be read).
    pub fn files_read(&self) -> Vec<(String, String)> {
        self.files_read
            .lock()
            .map(|m| m.iter().map(|(k, v)| (k.clone(), v.clone())).collect())
            .unwrap_or_default()
    }

    /// The path as it appears in messages and provenance.
    pub fn name(&self) -> String {
        self.path.display().to_string()
    }

    /// Loads and validates the scenario with `overrides` applied. Files the scenario names
    /// (aerodynamic tables) are read relative to the scenario file's directory.
    pub fn load(&self, overrides: &[Override]) -> Result<Scenario, ScenarioError> {
        let dir = self
            .path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let read = |name: &str| -> Result<String, String> {
            let text = read_text_bounded(&dir.join(name), "file");
            if let Ok(mut m) = self.files_read.lock() {
                let hash = text.as_ref().map(|t| sha256_hex(t.as_bytes()));
                m.insert(name.to_owned(), hash.unwrap_or_default());
            }
            text
        };
        load_str_with(&self.text, &self.name(), overrides, &read)
    }

    /// Access to the files the scenario names, relative to its directory, for the library's
    /// sweeps and campaigns; each file read is recorded in [`ScenarioSource::files_read`] as
    /// [`ScenarioSource::load`] records it.
    pub fn files(&self) -> Files {
        let dir = self
            .path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let record = Arc::clone(&self.files_read);
        Files::new(move |name: &str| {
            let text = read_text_bounded(&dir.join(name), "file");
            if let Ok(mut m) = record.lock() {
                let hash = text.as_ref().map(|t| sha256_hex(t.as_bytes()));
                m.insert(name.to_owned(), hash.unwrap_or_default());
            }
            text
        })
    }

    /// [`ScenarioSource::load`], printing the scenario's warnings (values outside their
    /// plausible range, keys the chosen model ignores) on stderr, each located like an error.
    pub fn load_and_warn(&self, overrides: &[Override]) -> Result<Scenario, ScenarioError> {
        let scenario = self.load(overrides)?;
        print_warnings(&scenario);
        Ok(scenario)
    }

    /// Prints the warnings of the scenario with `overrides` applied (nothing when it does not
    /// load: the caller reports that).
    pub fn warn(&self, overrides: &[Override]) {
        if let Ok(s) = self.load(overrides) {
            print_warnings(&s);
        }
    }
}

/// Prints `scenario`'s warnings on stderr, one `warning: ` block each.
pub fn print_warnings(scenario: &Scenario) {
    for w in &scenario.warnings {
        eprintln!("warning: {w}");
    }
}

/// SHA-256 of `bytes` as lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    let mut s = String::with_capacity(64);
    for b in digest {
        s.push_str(&format!("{b:02x}"));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sha256_of_abc_is_the_fips_180_test_vector() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn non_utf8_text_is_located_by_line_and_column() {
        let e = utf8_text(
            b"a = 1\nb = \"\xc3\xa9\xff\"\n".to_vec(),
            "s.toml",
            "scenario file",
        )
        .unwrap_err();
        assert!(e.contains("s.toml:2:7"), "{e}");
        assert!(e.contains("byte offset 13"), "{e}");
    }

    #[test]
    fn devices_and_directories_are_refused_without_reading() {
        let e = read_bounded(Path::new("/dev/zero"), "scenario file").unwrap_err();
        assert!(e.contains("not a regular file"), "{e}");
        let e = read_bounded(Path::new("/"), "scenario file").unwrap_err();
        assert!(e.contains("not a regular file"), "{e}");
    }

    #[test]
    fn missing_file_is_an_input_error_naming_the_path() {
        let e = ScenarioSource::read(Path::new("/nonexistent/dir/s.toml")).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("/nonexistent/dir/s.toml"), "{e}");
    }
}
