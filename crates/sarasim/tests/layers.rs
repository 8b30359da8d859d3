//! The library's layers (ARCHITECTURE.md, "Library layers") hold in the source: a module names
//! only the modules below it. A phase gets its context and its parameters, never the mission;
//! the errors and the phase names sit below the phases; the scenario converts dispersions
//! without knowing the campaigns that draw them. A `use` or path that breaks one of these
//! rules fails here, naming the file and the line.

use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every `.rs` file under `dir` (or `dir` itself when it is a file).
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    if dir.is_file() {
        out.push(dir.to_path_buf());
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The `file:line: text` of every line under `under` (relative to `src/`) that names one of
/// `forbidden` (doc comments included: a phase's docs point at the mission through its
/// context, not by name).
fn offences(under: &str, forbidden: &[&str]) -> Vec<String> {
    let mut files = Vec::new();
    sources(&src().join(under), &mut files);
    assert!(!files.is_empty(), "no sources under src/{under}");
    let mut out = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).expect("source readable");
        for (i, line) in text.lines().enumerate() {
            if forbidden.iter().any(|w| line.contains(w)) {
                out.push(format!("{}:{}: {}", f.display(), i + 1, line.trim()));
            }
        }
    }
    out
}

#[test]
fn phases_never_name_the_mission() {
    let found = offences("phase", &["crate::mission", "MissionSpec"]);
    assert!(
        found.is_empty(),
        "phase/ names the mission:\n{}",
        found.join("\n")
    );
}

#[test]
fn errors_and_phase_names_sit_below_the_phases() {
    for file in ["error.rs", "phase_name.rs", "state.rs", "history.rs"] {
        let found = offences(
            file,
            &["crate::phase::", "crate::mission", "crate::scenario"],
        );
        assert!(
            found.is_empty(),
            "{file} names a higher layer:\n{}",
            found.join("\n")
        );
    }
}

#[test]
fn the_scenario_never_names_the_campaigns() {
    for under in ["scenario", "dispersion.rs"] {
        let found = offences(under, &["crate::campaign"]);
        assert!(
            found.is_empty(),
            "{under} names the campaigns:\n{}",
            found.join("\n")
        );
    }
}

/// The files under `phase/` that define a model's state layout or compute a model's loads from
/// it: the descent's model (the planar body with the crossrange drift appended) and its slow
/// manifold; the separation's and the restrainer's models, which append the platform's
/// trajectory (and the cord's torn length) to the two bodies of `dynamics::two_body`, whose
/// accessors every other file reads the bodies through; the separation's model in three
/// dimensions (the trajectory and the springs' work after `dynamics::two_body_3d`) and the
/// restrainer's (the torn length, the trajectory and the cord's work after it).
const PHASE_MODEL_FILES: [&str; 6] = [
    "descent/riser.rs",
    "descent/quasi_steady.rs",
    "separation/model.rs",
    "separation/model3d.rs",
    "restrainer/model.rs",
    "restrainer/model3d.rs",
];

#[test]
fn phase_drivers_read_the_state_only_through_their_model() {
    // A driver, trigger, recorder or summary reads altitude, air data and kinematics from its
    // model (`FlightDynamics`, or the descent model's `motion`), never a component of the
    // state by its index: the layout of a model stays in the files that define it.
    let layout = [
        "idx::",
        "CROSS",
        "..planar::N",
        "planar::to_state",
        "planar::from_state",
    ];
    let mut files = Vec::new();
    sources(&src().join("phase"), &mut files);
    let phase = src().join("phase");
    let mut found = Vec::new();
    let mut checked = 0;
    for f in files {
        let rel = f.strip_prefix(&phase).expect("under phase/");
        let rel = rel.to_string_lossy().replace('\\', "/");
        let model_file = PHASE_MODEL_FILES.contains(&rel.as_str());
        if model_file || rel == "descent/mod.rs" {
            continue;
        }
        checked += 1;
        let text = std::fs::read_to_string(&f).expect("source readable");
        for (i, line) in text.lines().enumerate() {
            if layout.iter().any(|w| line.contains(w)) {
                found.push(format!("{}:{}: {}", f.display(), i + 1, line.trim()));
            }
        }
    }
    // descent/mod.rs (the descent's driver) re-exports the layout's public constants and
    // otherwise must not name them
    let driver = std::fs::read_to_string(phase.join("descent/mod.rs")).expect("readable");
    for (i, line) in driver.lines().enumerate() {
        if line.starts_with("pub use riser::") {
            continue;
        }
        if layout.iter().any(|w| line.contains(w)) {
            found.push(format!("descent/mod.rs:{}: {}", i + 1, line.trim()));
        }
    }
    assert!(checked >= 10, "only {checked} driver files checked");
    assert!(
        found.is_empty(),
        "a phase driver indexes a model's state:\n{}",
        found.join("\n")
    );
}
