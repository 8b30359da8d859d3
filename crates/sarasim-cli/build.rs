//! Sets `SARASIM_BUILD_HASH`: the first 16 hex digits of a SHA-256 over the source of the model
//! library (`crates/sarasim/src`) and of this crate (`src`), file by file in path order. A
//! campaign records it with the version, so that shards or a resume made by binaries of
//! different code are not merged as one campaign even when the version number is the same.

use std::fs;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            files(&path, out);
        } else {
            out.push(path);
        }
    }
}

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let roots = [manifest.join("../sarasim/src"), manifest.join("src")];
    let mut hasher = Sha256::new();
    for root in &roots {
        println!("cargo:rerun-if-changed={}", root.display());
        let mut list = Vec::new();
        files(root, &mut list);
        list.sort();
        for path in list {
            let rel = path.strip_prefix(root).unwrap_or(&path);
            hasher.update(rel.to_string_lossy().replace('\\', "/").as_bytes());
            hasher.update([0]);
            hasher.update(fs::read(&path).unwrap_or_default());
            hasher.update([0]);
        }
    }
    let digest = hasher.finalize();
    let hex: String = digest.iter().take(8).map(|b| format!("{b:02x}")).collect();
    println!("cargo:rustc-env=SARASIM_BUILD_HASH={hex}");
}
