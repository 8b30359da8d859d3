//! Writing result files. Every file is written to a temporary file in the same directory and
//! renamed over the target, so a reader never sees a half-written file and an interrupted run
//! leaves the previous file intact (rename is atomic within one file system).

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use sarasim::mission::MissionResult;

use crate::error::CliError;
use crate::geo_export;
use crate::outdir::OutDir;
use crate::report::{self, Provenance};

/// Creates `dir` (and its parents) if missing.
pub fn ensure_dir(dir: &Path) -> Result<(), CliError> {
    fs::create_dir_all(dir).map_err(|e| {
        CliError::Output(format!(
            "cannot create output directory `{}`: {e}",
            dir.display()
        ))
    })
}

/// Writes `path` atomically: `fill` writes the content into a buffered temporary file beside
/// it, which is synced and renamed over `path`.
pub fn write_atomic<F>(path: &Path, fill: F) -> Result<(), CliError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_owned());
    let tmp_name = format!(
        ".{name}.{}.{}.tmp",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    );
    let tmp = match dir {
        Some(d) => d.join(tmp_name),
        None => PathBuf::from(tmp_name),
    };
    let result = (|| -> io::Result<()> {
        let file = File::create_new(&tmp)?;
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        CliError::Output(format!("cannot write `{}`: {e}", path.display()))
    })
}

/// Writes `DIR/summary.json` and one `DIR/<phase>.csv` per phase; returns the paths written.
pub fn write_run_outputs(
    out: &OutDir,
    result: &MissionResult,
    provenance: &Provenance,
) -> Result<Vec<PathBuf>, CliError> {
    write_run_outputs_with(out, result, &report::summary_json(result, provenance))
}

/// The names [`write_run_outputs_with`] writes, in its order: one `<phase>.csv` per phase,
/// `mission.csv`, for a flight with a site `track.geojson` and `track.kml`, `summary.json`.
pub fn run_output_names(result: &MissionResult) -> Vec<String> {
    let mut names: Vec<String> = result
        .phases
        .iter()
        .map(|r| format!("{}.csv", r.phase))
        .collect();
    names.push("mission.csv".to_owned());
    if !geo_export::ground_track(result).is_empty() {
        names.extend([
            geo_export::TRACK_GEOJSON.to_owned(),
            geo_export::TRACK_KML.to_owned(),
        ]);
    }
    names.push("summary.json".to_owned());
    names
}

/// Writes `doc` as `DIR/summary.json`, one `DIR/<phase>.csv` per phase, the whole flight's
/// common columns as `DIR/mission.csv` ([`report::write_mission_csv`]) and, for a flight
/// with a site, its ground track as `DIR/track.geojson` and `DIR/track.kml`; returns the paths
/// written ([`run_output_names`]). The summary comes last, so that it never describes
/// histories not yet written.
pub fn write_run_outputs_with(
    out: &OutDir,
    result: &MissionResult,
    doc: &serde_json::Value,
) -> Result<Vec<PathBuf>, CliError> {
    let mut written = Vec::new();
    for r in &result.phases {
        written.push(out.write(&format!("{}.csv", r.phase), |w| {
            report::write_history_csv(&r.history, w)
        })?);
    }
    written.push(out.write("mission.csv", |w| report::write_mission_csv(result, w))?);
    let track = geo_export::ground_track(result);
    if !track.is_empty() {
        let geojson = geo_export::track_geojson(&track);
        written.push(out.write(geo_export::TRACK_GEOJSON, |w| {
            w.write_all(geojson.as_bytes())
        })?);
        let kml = geo_export::track_kml("sarasim: ground track", &track);
        written.push(out.write(geo_export::TRACK_KML, |w| w.write_all(kml.as_bytes()))?);
    }
    written.push(write_summary(out, doc)?);
    Ok(written)
}

/// Writes `doc` as `DIR/summary.json`; returns its path.
pub fn write_summary(out: &OutDir, doc: &serde_json::Value) -> Result<PathBuf, CliError> {
    out.write("summary.json", |w| {
        serde_json::to_writer_pretty(&mut *w, doc)?;
        w.write_all(b"\n")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("sarasim-out-{}", std::process::id()));
        ensure_dir(&dir).unwrap();
        let path = dir.join("a.txt");
        write_atomic(&path, |w| w.write_all(b"one")).unwrap();
        write_atomic(&path, |w| w.write_all(b"two")).unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "two");
        let err = write_atomic(&path, |_| Err(io::Error::other("boom"))).unwrap_err();
        assert_eq!(err.exit_code(), 1);
        assert_eq!(fs::read_to_string(&path).unwrap(), "two", "old file kept");
        let names: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
