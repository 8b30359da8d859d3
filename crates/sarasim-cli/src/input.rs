//! Reading a scenario file: the bytes are read once, hashed (SHA-256, for provenance) and
//! handed to the library's loader with the `--set` overrides.

use std::path::{Path, PathBuf};

use sarasim::scenario::load::load_str_with;
use sarasim::scenario::{Override, Scenario, ScenarioError};
use sha2::{Digest, Sha256};

use crate::error::CliError;

/// A scenario file as read from disk.
#[derive(Clone, Debug)]
pub struct ScenarioSource {
    /// The path as given.
    pub path: PathBuf,
    /// The text.
    pub text: String,
    /// SHA-256 of the bytes, lower-case hex.
    pub sha256: String,
}

impl ScenarioSource {
    /// Reads `path`. A missing, unreadable or non-UTF-8 file is an input error (exit 2).
    pub fn read(path: &Path) -> Result<Self, CliError> {
        let bytes = std::fs::read(path).map_err(|e| {
            CliError::Input(format!(
                "cannot read scenario file `{}`: {e}",
                path.display()
            ))
        })?;
        let sha256 = sha256_hex(&bytes);
        let text = String::from_utf8(bytes).map_err(|e| {
            CliError::Input(format!(
                "scenario file `{}` is not UTF-8 text (invalid byte at offset {})",
                path.display(),
                e.utf8_error().valid_up_to()
            ))
        })?;
        Ok(Self {
            path: path.to_owned(),
            text,
            sha256,
        })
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
            let p = dir.join(name);
            std::fs::read_to_string(&p).map_err(|e| format!("cannot read `{}`: {e}", p.display()))
        };
        load_str_with(&self.text, &self.name(), overrides, &read)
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
    fn missing_file_is_an_input_error_naming_the_path() {
        let e = ScenarioSource::read(Path::new("/nonexistent/dir/s.toml")).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("/nonexistent/dir/s.toml"), "{e}");
    }
}
