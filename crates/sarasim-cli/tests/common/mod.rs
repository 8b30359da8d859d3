//! Helpers shared by the CLI's campaign tests (`montecarlo.rs`, `parquet.rs`): run the built
//! binary, check its exit code, make a scratch directory.
// each test crate uses its own subset
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The bundled campaign scenario.
pub const SARA_MC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/sara-mc.toml");

/// Runs the `sarasim` binary with `args`.
pub fn sarasim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sarasim"))
        .args(args)
        .output()
        .expect("run sarasim")
}

/// Asserts exit code 0, printing both streams otherwise.
pub fn ok(o: &Output) {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A fresh, empty directory under the system temp dir, unique to this process and `name`.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sarasim-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
