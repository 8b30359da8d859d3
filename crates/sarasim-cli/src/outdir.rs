//! An output directory owned by one run.
//!
//! [`OutDir::claim`] takes an advisory lock on `DIR/.sarasim.lock` (std's `File::try_lock`,
//! `flock` on Unix) for as long as the [`OutDir`] lives, so two sarasim processes cannot write
//! into one directory at once: the second is refused at once (exit 2) with the holder's pid,
//! which the holder writes into the lock file. Holding the lock, it removes the temporary files
//! a killed writer left (`.NAME.PID.N.tmp`, see [`crate::output::write_atomic`]).
//!
//! What a run wrote is listed in `DIR/.sarasim-manifest.json` (command, sarasim version, the
//! files relative to DIR, and whether the run finished writing). A file's name enters the
//! manifest before the file is created, so whatever a killed run left is listed.
//! [`OutDir::clear_previous`] removes the files the previous run's manifest lists (never a
//! file it does not list, and only regular files), except those the caller keeps (the partial
//! file a resumed campaign continues); the directory then holds the outputs of this run only,
//! and a run that fails writes over nothing it leaves looking current. A non-empty directory
//! without a manifest is not a sarasim output and is refused (exit 2) unless `force` is set;
//! with `force` its files are left alone.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use crate::error::CliError;
use crate::output::{ensure_dir, write_atomic};

/// The lock file in an output directory.
pub const LOCK_FILE: &str = ".sarasim.lock";
/// The manifest of what the last run wrote.
pub const MANIFEST: &str = ".sarasim-manifest.json";

/// The manifest document.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The sarasim version (and build) that wrote the files.
    pub sarasim_version: String,
    /// The subcommand (`run`, `sweep`, `montecarlo`, `merge`, `figures`).
    pub command: String,
    /// True once the run wrote its last file; false while it writes (or if it was killed).
    pub complete: bool,
    /// The files written, relative to the directory, `/`-separated, in writing order.
    pub files: Vec<String>,
}

/// An output directory claimed by this process (see the module documentation).
#[derive(Debug)]
pub struct OutDir {
    dir: PathBuf,
    /// Held open for the lock; closing it releases the lock.
    _lock: File,
    previous: Option<Manifest>,
    current: Mutex<Manifest>,
}

/// True for the name of a temporary file of [`write_atomic`]: `.NAME.PID.N.tmp`.
pub fn is_temp_name(name: &str) -> bool {
    let Some(inner) = name.strip_prefix('.').and_then(|s| s.strip_suffix(".tmp")) else {
        return false;
    };
    let mut parts = inner.rsplitn(3, '.');
    let (Some(n), Some(pid), Some(base)) = (parts.next(), parts.next(), parts.next()) else {
        return false;
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    digits(n) && digits(pid) && !base.is_empty()
}

fn output_error(what: &str, path: &Path, e: &io::Error) -> CliError {
    CliError::Output(format!("cannot {what} `{}`: {e}", path.display()))
}

impl OutDir {
    /// Creates `dir` if missing and claims it for `command`: locks it (refused, exit 2, while
    /// another sarasim holds it), removes temporary files of killed writers, and reads the
    /// previous run's manifest. A non-empty directory without a manifest is refused (exit 2)
    /// unless `force`.
    pub fn claim(dir: &Path, command: &str, force: bool) -> Result<OutDir, CliError> {
        ensure_dir(dir)?;
        let lock_path = dir.join(LOCK_FILE);
        let lock_existed = lock_path.exists();
        let mut lock = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&lock_path)
            .map_err(|e| output_error("open the lock file", &lock_path, &e))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = lock.read_to_string(&mut holder);
                let holder = holder.trim();
                let who = if !holder.is_empty() && holder.bytes().all(|b| b.is_ascii_digit()) {
                    format!("sarasim process {holder}")
                } else {
                    "another sarasim process".to_owned()
                };
                return Err(CliError::Input(format!(
                    "output directory `{}` is in use by {who} (it holds {}); wait for it to \
                     finish or choose another --out",
                    dir.display(),
                    lock_path.display()
                )));
            }
            Err(fs::TryLockError::Error(e)) => {
                return Err(output_error("lock", &lock_path, &e));
            }
        }
        // The holder's pid, for the message of a second process.
        let pid = std::process::id().to_string();
        lock.set_len(0)
            .and_then(|()| lock.rewind())
            .and_then(|()| lock.write_all(pid.as_bytes()))
            .and_then(|()| lock.flush())
            .map_err(|e| output_error("write", &lock_path, &e))?;

        let manifest_path = dir.join(MANIFEST);
        let previous = match fs::read_to_string(&manifest_path) {
            Ok(text) => Some(serde_json::from_str::<Manifest>(&text).map_err(|e| {
                CliError::Input(format!(
                    "`{}` is not a sarasim manifest ({e}); remove it, or choose another --out",
                    manifest_path.display()
                ))
            })?),
            Err(e) if e.kind() == io::ErrorKind::NotFound => None,
            Err(e) => return Err(output_error("read", &manifest_path, &e)),
        };
        let mut subdirs: Vec<PathBuf> = vec![dir.to_path_buf()];
        if let Some(m) = &previous {
            for f in &m.files {
                if let Some(parent) = Path::new(f).parent().filter(|p| !p.as_os_str().is_empty()) {
                    let p = dir.join(parent);
                    if !subdirs.contains(&p) {
                        subdirs.push(p);
                    }
                }
            }
        }
        let plots = dir.join("plots");
        if !subdirs.contains(&plots) {
            subdirs.push(plots);
        }
        let mut foreign = Vec::new();
        for d in &subdirs {
            let Ok(entries) = fs::read_dir(d) else {
                continue;
            };
            for entry in entries.flatten() {
                let name = entry.file_name().to_string_lossy().into_owned();
                let is_file = entry.file_type().is_ok_and(|t| t.is_file());
                if is_file && is_temp_name(&name) {
                    let p = entry.path();
                    fs::remove_file(&p).map_err(|e| output_error("remove", &p, &e))?;
                } else if d == dir && name != LOCK_FILE && name != MANIFEST {
                    foreign.push(name);
                }
            }
        }
        if previous.is_none() && !foreign.is_empty() && !force {
            if !lock_existed {
                // Leave the directory as it was found.
                drop(lock);
                let _ = fs::remove_file(&lock_path);
            }
            foreign.sort();
            let shown: Vec<&str> = foreign.iter().take(3).map(String::as_str).collect();
            return Err(CliError::Input(format!(
                "output directory `{}` is not empty ({}{}) and is not a sarasim output (no {}); \
                 choose an empty or new directory, or pass --force to write into it (its \
                 files are left alone)",
                dir.display(),
                shown.join(", "),
                if foreign.len() > 3 { ", ..." } else { "" },
                MANIFEST
            )));
        }
        Ok(OutDir {
            dir: dir.to_path_buf(),
            _lock: lock,
            previous,
            current: Mutex::new(Manifest {
                sarasim_version: crate::build_version().to_owned(),
                command: command.to_owned(),
                complete: false,
                files: Vec::new(),
            }),
        })
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The manifest of the run that wrote here before, if any.
    pub fn previous(&self) -> Option<&Manifest> {
        self.previous.as_ref()
    }

    /// Removes every file the previous run's manifest lists but `keep` (names relative to the
    /// directory), then empty directories it leaves, and records this run as writing. Files
    /// the manifest does not list are never touched.
    pub fn clear_previous(&self, keep: &[&str]) -> Result<(), CliError> {
        let mut kept = Vec::new();
        if let Some(m) = &self.previous {
            let mut parents = Vec::new();
            for f in &m.files {
                if keep.contains(&f.as_str()) {
                    kept.push(f.clone());
                    continue;
                }
                let Some(p) = self.contained(f) else {
                    continue;
                };
                match fs::symlink_metadata(&p) {
                    Ok(meta) if meta.is_file() => {
                        fs::remove_file(&p).map_err(|e| output_error("remove", &p, &e))?;
                    }
                    _ => {}
                }
                if let Some(parent) = p.parent().filter(|q| *q != self.dir)
                    && !parents.iter().any(|q: &PathBuf| q == parent)
                {
                    parents.push(parent.to_path_buf());
                }
            }
            for d in parents {
                // Only an empty directory goes; one with files of the user's stays.
                let _ = fs::remove_dir(d);
            }
        }
        let mut current = self.lock_current()?;
        for k in kept {
            if !current.files.contains(&k) {
                current.files.push(k);
            }
        }
        current.complete = false;
        self.persist(&current)
    }

    /// `DIR/rel` when `rel` is a plain relative path inside the directory (no `..`, not
    /// absolute); a manifest naming anything else is not followed.
    fn contained(&self, rel: &str) -> Option<PathBuf> {
        let p = Path::new(rel);
        let plain = p
            .components()
            .all(|c| matches!(c, std::path::Component::Normal(_)));
        (plain && !rel.is_empty()).then(|| self.dir.join(p))
    }

    fn lock_current(&self) -> Result<std::sync::MutexGuard<'_, Manifest>, CliError> {
        self.current
            .lock()
            .map_err(|_| CliError::Output("the output manifest's lock is poisoned".to_owned()))
    }

    fn persist(&self, m: &Manifest) -> Result<(), CliError> {
        let text = serde_json::to_string_pretty(m)
            .map_err(|e| CliError::Output(format!("cannot format the manifest: {e}")))?;
        write_atomic(&self.dir.join(MANIFEST), |w| {
            w.write_all(text.as_bytes())?;
            w.write_all(b"\n")
        })
    }

    /// Records `rel` (relative to the directory, `/`-separated) in the manifest, before the
    /// file is created; returns its path. Its parent directory is created.
    pub fn record(&self, rel: &str) -> Result<PathBuf, CliError> {
        let path = self.contained(rel).ok_or_else(|| {
            CliError::Output(format!("`{rel}` is not a path inside the output directory"))
        })?;
        if let Some(parent) = path.parent() {
            ensure_dir(parent)?;
        }
        let mut current = self.lock_current()?;
        if !current.files.iter().any(|f| f == rel) {
            current.files.push(rel.to_owned());
            self.persist(&current)?;
        }
        Ok(path)
    }

    /// Records several names at once, in order, with one manifest update (see [`Self::record`]);
    /// returns their paths. The caller then writes them, e.g. in parallel.
    pub fn record_all(&self, rels: &[String]) -> Result<Vec<PathBuf>, CliError> {
        let mut paths = Vec::with_capacity(rels.len());
        for rel in rels {
            let path = self.contained(rel).ok_or_else(|| {
                CliError::Output(format!("`{rel}` is not a path inside the output directory"))
            })?;
            if let Some(parent) = path.parent() {
                ensure_dir(parent)?;
            }
            paths.push(path);
        }
        let mut current = self.lock_current()?;
        let before = current.files.len();
        for rel in rels {
            if !current.files.iter().any(|f| f == rel) {
                current.files.push(rel.clone());
            }
        }
        if current.files.len() > before {
            self.persist(&current)?;
        }
        Ok(paths)
    }

    /// Writes `DIR/rel` atomically ([`write_atomic`]) after recording it; returns its path.
    pub fn write<F>(&self, rel: &str, fill: F) -> Result<PathBuf, CliError>
    where
        F: FnOnce(&mut dyn Write) -> io::Result<()>,
    {
        let path = self.record(rel)?;
        write_atomic(&path, fill)?;
        Ok(path)
    }

    /// Removes `DIR/rel`, which this run wrote, and its manifest entry.
    pub fn remove(&self, rel: &str) -> Result<(), CliError> {
        let path = self.contained(rel).ok_or_else(|| {
            CliError::Output(format!("`{rel}` is not a path inside the output directory"))
        })?;
        match fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(output_error("remove", &path, &e)),
        }
        let mut current = self.lock_current()?;
        current.files.retain(|f| f != rel);
        self.persist(&current)
    }

    /// Marks the manifest complete: this run wrote everything it meant to.
    pub fn finish(&self) -> Result<(), CliError> {
        let mut current = self.lock_current()?;
        current.complete = true;
        self.persist(&current)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("sarasim-outdir-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn temp_names_are_recognised_exactly() {
        assert!(is_temp_name(".overview.png.1234.7.tmp"));
        assert!(is_temp_name(".summary.json.1.0.tmp"));
        for name in [
            "overview.png.1234.7.tmp",
            ".overview.png.12a.7.tmp",
            ".1234.7.tmp",
            ".notes.tmp",
            ".x.1.2.tmpx",
            "summary.json",
        ] {
            assert!(!is_temp_name(name), "{name}");
        }
    }

    #[test]
    fn a_second_claim_is_refused_while_the_first_holds_it() {
        let d = scratch("lock");
        let first = OutDir::claim(&d, "run", false).unwrap();
        let e = OutDir::claim(&d, "run", false).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        let msg = e.to_string();
        assert!(msg.contains("in use by sarasim process"), "{msg}");
        assert!(msg.contains(&std::process::id().to_string()), "{msg}");
        drop(first);
        OutDir::claim(&d, "run", false).unwrap();
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn previous_files_go_and_unlisted_files_stay() {
        let d = scratch("stale");
        let out = OutDir::claim(&d, "run", false).unwrap();
        out.clear_previous(&[]).unwrap();
        out.write("a.csv", |w| w.write_all(b"a")).unwrap();
        out.write("plots/p.svg", |w| w.write_all(b"p")).unwrap();
        out.write("keep.jsonl", |w| w.write_all(b"k")).unwrap();
        out.finish().unwrap();
        drop(out);
        fs::write(d.join("notes.txt"), "mine").unwrap();
        fs::write(d.join(".a.csv.999999.3.tmp"), "orphan").unwrap();
        fs::write(d.join("plots/.p.svg.999999.4.tmp"), "orphan").unwrap();

        let out = OutDir::claim(&d, "run", false).unwrap();
        assert!(
            !d.join(".a.csv.999999.3.tmp").exists(),
            "orphan temp removed"
        );
        assert!(!d.join("plots/.p.svg.999999.4.tmp").exists());
        assert_eq!(out.previous().unwrap().files.len(), 3);
        out.clear_previous(&["keep.jsonl"]).unwrap();
        assert!(!d.join("a.csv").exists());
        assert!(!d.join("plots").exists(), "empty plots/ removed");
        assert!(d.join("keep.jsonl").exists());
        assert_eq!(fs::read_to_string(d.join("notes.txt")).unwrap(), "mine");
        out.write("b.csv", |w| w.write_all(b"b")).unwrap();
        let m: Manifest =
            serde_json::from_str(&fs::read_to_string(d.join(MANIFEST)).unwrap()).unwrap();
        assert_eq!(m.files, ["keep.jsonl", "b.csv"]);
        assert!(!m.complete);
        out.finish().unwrap();
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_foreign_directory_is_refused_unless_forced() {
        let d = scratch("foreign");
        fs::create_dir_all(&d).unwrap();
        fs::write(d.join("thesis.tex"), "x").unwrap();
        let e = OutDir::claim(&d, "run", false).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("--force"), "{e}");
        assert!(e.to_string().contains("thesis.tex"), "{e}");
        let out = OutDir::claim(&d, "run", true).unwrap();
        out.clear_previous(&[]).unwrap();
        assert!(d.join("thesis.tex").exists());
        drop(out);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_manifest_cannot_reach_outside_the_directory() {
        let d = scratch("escape");
        fs::create_dir_all(&d).unwrap();
        let outside = scratch("escape-victim");
        fs::create_dir_all(&outside).unwrap();
        fs::write(outside.join("v.txt"), "x").unwrap();
        let m = Manifest {
            files: vec![
                format!(
                    "../{}/v.txt",
                    outside.file_name().unwrap().to_string_lossy()
                ),
                outside.join("v.txt").display().to_string(),
            ],
            ..Manifest::default()
        };
        fs::write(d.join(MANIFEST), serde_json::to_string(&m).unwrap()).unwrap();
        let out = OutDir::claim(&d, "run", false).unwrap();
        out.clear_previous(&[]).unwrap();
        assert!(outside.join("v.txt").exists());
        drop(out);
        fs::remove_dir_all(&d).unwrap();
        fs::remove_dir_all(&outside).unwrap();
    }
}
