//! End-to-end tests of the mission-level commands: `run` of the whole SARA flight (mission
//! summary, requirements, plots), `figures` and `validate`.

use std::path::PathBuf;
use std::process::{Command, Output};

const SARA_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/sara.toml");

fn sarasim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sarasim"))
        .args(args)
        .output()
        .expect("run sarasim")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sarasim-mission-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn whole_flight_writes_summary_requirements_and_plots() {
    let dir = scratch("run");
    let out = dir.display().to_string();
    let o = sarasim(&[
        "run",
        SARA_PATH,
        "--out",
        &out,
        "--set",
        "requirements.max_g_m=1e-5",
        "--set",
        "requirements.max_aoa_at_deployment_deg=10",
        "--set",
        "requirements.max_splashdown_speed_m_s=12",
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for phase in [
        "separation",
        "restrainer",
        "coast",
        "entry",
        "stabilization",
        "descent",
    ] {
        assert!(
            stdout.contains(&format!("{phase} (mission t = ")),
            "{phase} missing:\n{stdout}"
        );
        assert!(dir.join(format!("{phase}.csv")).is_file(), "{phase}.csv");
    }
    assert!(
        stdout.contains("\nmission\n") && stdout.contains("\nrequirements\n"),
        "{stdout}"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let splash = doc["mission"]["velocity_splashdown_m_s"].as_f64().unwrap();
    assert!((9.0..13.0).contains(&splash), "{splash}");
    assert_eq!(doc["mission"]["phase_max_lateral_g"], "stabilization");
    let reqs = doc["requirements"].as_array().unwrap();
    assert_eq!(reqs.len(), 3);
    assert!(reqs.iter().all(|r| r["phase"].is_string()), "{reqs:?}");
    for name in [
        "altitude",
        "speed",
        "aoa",
        "pitch_rate",
        "loads",
        "residual_acceleration",
        "descent_speed",
        "overview",
    ] {
        for ext in ["svg", "png"] {
            let p = dir.join("plots").join(format!("{name}.{ext}"));
            assert!(
                p.metadata().map(|m| m.len() > 1000).unwrap_or(false),
                "{}",
                p.display()
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn figures_writes_svg_png_and_csv_and_rejects_unknown_names() {
    let dir = scratch("figures");
    let out = dir.display().to_string();
    let o = sarasim(&[
        "figures", "--out", &out, "--only", "fig3", "--only", "fig10",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for name in ["fig3", "fig10"] {
        for ext in ["svg", "png", "csv"] {
            assert!(dir.join(format!("{name}.{ext}")).is_file(), "{name}.{ext}");
        }
    }
    let csv = std::fs::read_to_string(dir.join("fig3.csv")).unwrap();
    assert!(csv.starts_with("series,x0_mm,pitch_rate_rad_s,booster_pitch_rate_rad_s\n"));
    assert_eq!(csv.lines().count(), 1 + 2 * 61);
    let svg = std::fs::read_to_string(dir.join("fig10.svg")).unwrap();
    assert!(svg.contains("paper"), "paper marks labelled");
    assert!(String::from_utf8_lossy(&o.stdout).contains("paper: 45 m/s after 27 s"));
    let bad = sarasim(&["figures", "--out", &out, "--only", "fig5"]);
    assert_eq!(bad.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn validate_passes_and_lists_every_row_as_json() {
    let o = sarasim(&["validate", "--json"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let checks = doc["checks"].as_array().unwrap();
    assert!(checks.len() > 30);
    assert_eq!(doc["counts"]["analytic failures"], 0);
    assert!(
        checks
            .iter()
            .any(|c| c["status"] == "not reproducible" && c["reason"] != "")
    );
    let table = sarasim(&["validate"]);
    assert_eq!(table.status.code(), Some(0));
    let table = String::from_utf8_lossy(&table.stdout);
    assert!(table.starts_with("| kind | claim |"));
    assert_eq!(
        readme_validate_table(),
        table.trim_end(),
        "README.md's validate table differs from `sarasim validate`: paste the command's output"
    );
}

/// The block of README.md from the validate table's header to its "N checks: ..." line.
fn readme_validate_table() -> String {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md"))
        .expect("README.md");
    let start = readme
        .find("| kind | claim |")
        .expect("README.md has the validate table");
    let rest = &readme[start..];
    let end = rest
        .find(" checks: ")
        .and_then(|i| rest[i..].find('\n').map(|j| i + j))
        .unwrap_or(rest.len());
    rest[..end].trim_end().to_owned()
}

#[test]
fn a_failing_phase_keeps_the_outputs_of_the_phases_before_it() {
    // 60 steps are enough for separation, restrainer and coast but not for the entry
    let dir = scratch("fail");
    let out = dir.display().to_string();
    let o = sarasim(&[
        "run",
        SARA_PATH,
        "--out",
        &out,
        "--set",
        "integrator.max_steps=60",
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("entry phase") && stderr.contains("more than 60 steps"),
        "{stderr}"
    );
    for phase in ["separation", "restrainer", "coast"] {
        assert!(dir.join(format!("{phase}.csv")).is_file(), "{phase}.csv");
    }
    assert!(!dir.join("entry.csv").exists());
    let doc: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("summary.json")).expect("summary.json"),
    )
    .expect("summary.json is JSON");
    assert_eq!(doc["failure"]["phase"], "entry");
    assert!(doc["coast"]["apogee_m"].as_f64().is_some_and(|a| a > 2e5));
    // without --out nothing is written and the exit code is the same
    let o = sarasim(&["run", SARA_PATH, "--set", "integrator.max_steps=60"]);
    assert_eq!(o.status.code(), Some(1));
}
