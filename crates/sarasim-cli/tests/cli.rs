//! End-to-end tests of the `sarasim` binary: exit codes, messages that point at the line or
//! the key, the files `--out` writes, `--json`, `--set`, and sweep rows in grid order.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SARA: &str = include_str!("../../../scenarios/sara.toml");
const SARA_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/sara.toml");

fn sarasim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sarasim"))
        .args(args)
        .output()
        .expect("run sarasim")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sarasim-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn help_explains_with_examples() {
    for args in [&["--help"][..], &["run", "--help"], &["sweep", "--help"]] {
        let o = sarasim(args);
        assert_eq!(o.status.code(), Some(0));
        assert!(stdout(&o).contains("Examples:"), "{args:?}");
    }
}

#[test]
fn missing_file_exits_2_naming_the_file() {
    let o = sarasim(&["run", "no/such/scenario.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("no/such/scenario.toml"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn wrong_type_exits_2_pointing_at_the_line() {
    let dir = scratch("wrong-type");
    let text = SARA.replacen("mass_kg = 215.0", "mass_kg = \"heavy\"", 1);
    let line = text[..text.find("\"heavy\"").unwrap()]
        .matches('\n')
        .count()
        + 1;
    let path = write(&dir, "s.toml", &text);
    let o = sarasim(&["run", &path]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("platform.mass_kg"), "{e}");
    assert!(e.contains(&format!("s.toml:{line}:11")), "{e}");
    assert!(e.contains("^^^^^^^"), "{e}");
    assert!(e.lines().count() < 25, "one screen: {e}");
}

#[test]
fn unknown_key_and_negative_mass_exit_2_naming_key_and_line() {
    let dir = scratch("unknown-negative");
    let text = SARA
        .replacen("length_m = 1.75", "lenght_m = 1.75", 1)
        .replacen("mass_kg = 178.5", "mass_kg = -178.5", 1);
    let path = write(&dir, "s.toml", &text);
    let o = sarasim(&["run", &path]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("platform.lenght_m"), "{}", stderr(&o));
    let text = SARA.replacen("mass_kg = 178.5", "mass_kg = -178.5", 1);
    let line = text[..text.find("-178.5").unwrap()].matches('\n').count() + 1;
    let path = write(&dir, "s2.toml", &text);
    let o = sarasim(&["run", &path]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("booster.mass_kg") && e.contains("> 0"), "{e}");
    assert!(e.contains(&format!("s2.toml:{line}:")), "{e}");
}

#[test]
fn bad_set_path_and_value_exit_2_pointing_at_the_argument() {
    let o = sarasim(&["run", SARA_PATH, "--set", "platform.mas_kg=5"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("platform.mas_kg") && e.contains("--set argument 1"),
        "{e}"
    );

    let o = sarasim(&["run", SARA_PATH, "--set", "platform.mass_kg=-5"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("platform.mass_kg") && e.contains("--set platform.mass_kg=-5"),
        "{e}"
    );

    let o = sarasim(&["run", SARA_PATH, "--set", "platform.mass_kg=[1,"]);
    assert_eq!(o.status.code(), Some(2));

    let o = sarasim(&["run", SARA_PATH, "--set", "nokey"]);
    assert_eq!(o.status.code(), Some(2), "clap usage error");
}

#[test]
fn unknown_phase_and_bad_vary_are_usage_errors() {
    let o = sarasim(&["run", SARA_PATH, "--phase", "landing"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("trajdin"), "lists the aliases");
    let o = sarasim(&["sweep", SARA_PATH, "--vary", "platform.mass_kg=1:2"]);
    assert_eq!(o.status.code(), Some(2));
    let o = sarasim(&["sweep", SARA_PATH, "--vary", "platform.mas_kg=1:2:1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--vary argument 1"), "{}", stderr(&o));
}

#[test]
fn a_phase_the_scenario_lacks_is_an_input_error() {
    let dir = scratch("no-phase");
    let text = "[platform]\nmass_kg = 1\npitch_inertia_kg_m2 = 1\nradius_m = 0.5\nlength_m = 1\n";
    let path = write(&dir, "s.toml", text);
    let o = sarasim(&["run", &path]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("configures no phase"), "{}", stderr(&o));
    let o = sarasim(&["run", &path, "--phase", "descent"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("[descent]"), "{}", stderr(&o));
}

// ---- end to end through the coast phase ------------------------------------------------------
//
// A vacuum ballistic coast over a flat Earth with constant g, from a state given in the
// scenario: the apogee is h0 + (V sin γ)² / (2 g) and is reached after V sin γ / g, so every
// number the CLI reports can be checked against the closed form.

const G: f64 = 9.80665;

const COAST: &str = r#"
name = "vacuum coast"
[platform]
mass_kg = 215.0
pitch_inertia_kg_m2 = 225.0
radius_m = 0.5
length_m = 1.75

[environment]
atmosphere = "vacuum"
gravity = "constant"
earth = "flat"

[coast]
entry_altitude_km = 100.0
output_interval_s = 5.0

[coast.initial]
altitude_km = 125.0
velocity_m_s = 1544.5
flight_path_deg = 80.0
"#;

fn apogee_m(h0_m: f64, v_m_s: f64, gamma_deg: f64) -> f64 {
    let w = v_m_s * gamma_deg.to_radians().sin();
    h0_m + w * w / (2.0 * G)
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_str(&stdout(o)).unwrap_or_else(|e| panic!("{e}: {}", stdout(o)))
}

#[test]
fn run_prints_a_table_with_the_analytic_apogee() {
    let dir = scratch("table");
    let path = write(&dir, "coast.toml", COAST);
    let o = sarasim(&["run", &path]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with("coast ("), "{out}");
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("apogee_m"))
        .expect("apogee row");
    let shown: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    let exact = apogee_m(125e3, 1544.5, 80.0);
    // The table prints six significant digits.
    assert!((shown / exact - 1.0).abs() < 5e-6, "{shown} vs {exact}");
}

#[test]
fn json_summary_parses_and_matches_the_closed_form() {
    let dir = scratch("json");
    let path = write(&dir, "coast.toml", COAST);
    let o = sarasim(&["run", &path, "--phase", "coast", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    let exact = apogee_m(125e3, 1544.5, 80.0);
    let apogee = v["coast"]["apogee_m"].as_f64().unwrap();
    // rtol = 1e-9 in the integrator and an event located to 1e-10 s: far inside 1e-6.
    assert!((apogee / exact - 1.0).abs() < 1e-6, "{apogee} vs {exact}");
    let t_apogee = v["coast"]["time_to_apogee_s"].as_f64().unwrap();
    let w0 = 1544.5 * 80f64.to_radians().sin();
    assert!((t_apogee - w0 / G).abs() < 1e-6, "{t_apogee}");
    assert_eq!(v["provenance"]["scenario"], path.as_str());
    assert_eq!(
        v["provenance"]["sarasim_version"],
        env!("CARGO_PKG_VERSION")
    );
}

#[test]
fn set_changes_the_result_as_the_physics_says() {
    let dir = scratch("set");
    let path = write(&dir, "coast.toml", COAST);
    let o = sarasim(&[
        "run",
        &path,
        "--json",
        "--set",
        "coast.initial.velocity_m_s=1200",
        "--set",
        "coast.initial.flight_path_deg=60",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    let apogee = v["coast"]["apogee_m"].as_f64().unwrap();
    let exact = apogee_m(125e3, 1200.0, 60.0);
    assert!((apogee / exact - 1.0).abs() < 1e-6, "{apogee} vs {exact}");
    assert_eq!(
        v["provenance"]["overrides"],
        serde_json::json!([
            "coast.initial.velocity_m_s=1200",
            "coast.initial.flight_path_deg=60"
        ])
    );
}

#[test]
fn out_writes_summary_and_history_with_unit_columns() {
    let dir = scratch("out");
    let path = write(&dir, "coast.toml", COAST);
    let out = dir.join("results");
    let o = sarasim(&["run", &path, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let sha = {
        use sha2::Digest;
        let d = sha2::Sha256::digest(COAST.as_bytes());
        d.iter().map(|b| format!("{b:02x}")).collect::<String>()
    };
    assert_eq!(summary["provenance"]["scenario_sha256"], sha.as_str());
    assert!(summary["coast"]["apogee_m"].is_number());
    // the solver's work is apart from the physical results
    assert!(summary["coast"].get("rhs_evaluations").is_none());
    assert!(
        summary["solver"]["coast"]["rhs_evaluations"]
            .as_f64()
            .unwrap()
            > 10.0
    );

    let csv = std::fs::read_to_string(out.join("coast.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "t_s");
    assert!(header.contains(&"altitude_m") && header.contains(&"velocity_m_s"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    assert!(rows.len() > 10);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    // Time increases; the altitude ends at the 100 km entry interface.
    assert!(rows.windows(2).all(|w| w[1][0] >= w[0][0]));
    let h = header.iter().position(|c| *c == "altitude_m").unwrap();
    assert!((rows.last().unwrap()[h] - 100e3).abs() < 1e-3);
    // Nothing but the results (the plots in their own directory), the manifest of what was
    // written and the lock file: no temporary files left behind.
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            ".sarasim-manifest.json",
            ".sarasim.lock",
            "coast.csv",
            "mission.csv",
            "plots",
            "summary.json"
        ]
    );
}

#[test]
fn simulation_failure_exits_1_naming_phase_time_and_state() {
    let dir = scratch("simfail");
    let path = write(&dir, "coast.toml", COAST);
    let o = sarasim(&["run", &path, "--set", "integrator.max_steps=3"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("coast phase"), "{e}");
    assert!(e.contains("t = "), "{e}");
}

#[test]
fn sweep_rows_come_in_grid_order_with_failed_points_as_rows() {
    let dir = scratch("sweep");
    let path = write(&dir, "coast.toml", COAST);
    let out = dir.join("sweep");
    let o = sarasim(&[
        "sweep",
        &path,
        "--vary",
        "coast.initial.velocity_m_s=1000:1500:250",
        "--vary",
        "coast.initial.flight_path_deg=60:120:30",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header[0], "coast.initial.velocity_m_s");
    assert_eq!(header[1], "coast.initial.flight_path_deg");
    assert_eq!(header.last().unwrap(), "status");
    let apogee_col = header.iter().position(|c| c == "coast.apogee_m").unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 9);
    let mut k = 0;
    for v in [1000.0, 1250.0, 1500.0] {
        for gamma in [60.0, 90.0, 120.0] {
            let r = &rows[k];
            assert_eq!(r[0].parse::<f64>().unwrap().to_bits(), f64::to_bits(v));
            assert_eq!(r[1].parse::<f64>().unwrap().to_bits(), f64::to_bits(gamma));
            if gamma > 90.0 {
                // Outside [-90, 90]: rejected by validation, recorded, not fatal.
                assert!(r[apogee_col].is_empty());
                assert!(r[r.len() - 1].contains("flight_path_deg"), "{:?}", r);
            } else {
                assert_eq!(&r[r.len() - 1], "ok");
                let apogee: f64 = r[apogee_col].parse().unwrap();
                let exact = apogee_m(125e3, v, gamma);
                assert!((apogee / exact - 1.0).abs() < 1e-6, "{v} {gamma}: {apogee}");
            }
            k += 1;
        }
    }
    assert!(out.join("provenance.json").exists());
}

#[test]
fn sweep_without_out_prints_the_table() {
    let dir = scratch("sweep-stdout");
    let path = write(&dir, "coast.toml", COAST);
    let o = sarasim(&[
        "sweep",
        &path,
        "--vary",
        "coast.initial.velocity_m_s=1000:1100:50",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 4);
    assert!(lines[0].starts_with("coast.initial.velocity_m_s,coast.apogee_m"));
    assert!(lines[1].starts_with("1000,") && lines[3].starts_with("1100,"));
}

/// An aerodynamic table named in the scenario is read relative to the scenario file; a table
/// sampled from the linear law (1° steps, bilinear interpolation error ~ Δα²/8 ≈ 4e-5) flies
/// the same entry as the linear law itself.
#[test]
fn aero_table_file_is_read_relative_to_the_scenario_and_matches_the_linear_law() {
    let dir = scratch("aero-table");
    let scenario = write(&dir, "sara.toml", SARA);
    let (c_a0, c_na, c_ma) = (0.6_f64, 1.25_f64, 1.25 * 0.363 / 1.75);
    let mut csv = String::from("alpha_deg,mach,c_a,c_n,c_m\n");
    for mach in [0.0, 40.0] {
        for deg in 0..=180 {
            let a = f64::from(deg).to_radians();
            csv.push_str(&format!(
                "{deg},{mach},{},{},{}\n",
                c_a0 * a.cos(),
                c_na * a.sin(),
                -c_ma * a.sin()
            ));
        }
    }
    write(&dir, "table.csv", &csv);
    let entry = |extra: &[&str]| {
        let mut args = vec!["run", scenario.as_str(), "--phase", "entry", "--json"];
        args.extend_from_slice(extra);
        let o = sarasim(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        v["entry"]["velocity_end_m_s"].as_f64().unwrap()
    };
    let linear = entry(&["--set", "aero.linear.axial_vs_mach=[[0.0, 0.6]]"]);
    let table = entry(&[
        "--set",
        "aero.model=table",
        "--set",
        "aero.table.file=table.csv",
    ]);
    assert!(
        ((table - linear) / linear).abs() < 1e-3,
        "{table} vs {linear}"
    );

    let o = sarasim(&[
        "run",
        scenario.as_str(),
        "--phase",
        "entry",
        "--set",
        "aero.model=table",
        "--set",
        "aero.table.file=missing.csv",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("aero.table.file"), "{}", stderr(&o));
}

/// `text` without the TOML table `[name]` (its header and every line up to the next table).
fn without_table(text: &str, name: &str) -> String {
    let header = format!("[{name}]");
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skipping = line.split_whitespace().next() == Some(header.as_str());
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

#[test]
fn every_phase_of_the_bundled_scenario_runs_alone_from_its_initial_table() {
    // The README's `--phase coast` and `--phase stab` exited 1 "no start state": sara.toml
    // ships an [X.initial] for every phase, and the table says where each phase started.
    for phase in [
        "separation",
        "restrainer",
        "coast",
        "entry",
        "stabilization",
        "descent",
    ] {
        let o = sarasim(&["run", SARA_PATH, "--phase", phase]);
        assert_eq!(o.status.code(), Some(0), "{phase}: {}", stderr(&o));
        assert!(
            stdout(&o).contains(&format!("from [{phase}.initial])")),
            "{phase}: {}",
            stdout(&o)
        );
    }
    let o = sarasim(&["run", SARA_PATH, "--phase", "entry", "--phase", "stab"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("from the end of entry)"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn phases_say_where_they_started_in_summary_json() {
    let dir = scratch("starts");
    let out = dir.join("out");
    let o = sarasim(&[
        "run",
        SARA_PATH,
        "--phase",
        "coast",
        "--phase",
        "entry",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(doc["starts"]["coast"], "initial");
    assert_eq!(doc["starts"]["entry"], "the end of coast");
}

#[test]
fn no_start_state_is_an_input_error_naming_the_key_and_the_phases() {
    let dir = scratch("no-start");
    let path = write(&dir, "s.toml", &without_table(SARA, "coast.initial"));
    let o = sarasim(&["run", &path, "--phase", "coast"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("`coast.initial`"), "{e}");
    assert!(e.contains("--phase restrainer --phase coast"), "{e}");
    // found before anything runs: nothing written, also for a sweep and a campaign
    let out = dir.join("out");
    let o = sarasim(&[
        "run",
        &path,
        "--phase",
        "coast",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists());
    let o = sarasim(&[
        "sweep",
        &path,
        "--phase",
        "coast",
        "--vary",
        "coast.drag_coefficient=1:2:1",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = sarasim(&["montecarlo", &path, "--runs", "2", "--phase", "coast"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("coast.initial"), "{}", stderr(&o));
}

#[test]
fn run_refuses_dev_zero_and_a_fifo_at_once() {
    // `run /dev/zero` read until memory ran out; a FIFO blocked forever
    let o = sarasim(&["run", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    let dir = scratch("fifo");
    let fifo = dir.join("s.toml");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let o = sarasim(&["run", &fifo.display().to_string()]);
        assert_eq!(o.status.code(), Some(2));
        assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    }
}

#[test]
fn non_utf8_scenario_is_located_by_line_and_column() {
    let dir = scratch("non-utf8");
    let mut bytes = b"name = \"ok\"\n# caf".to_vec();
    bytes.push(0xe9); // Latin-1 e-acute
    bytes.extend_from_slice(b"\n");
    let path = dir.join("s.toml");
    std::fs::write(&path, &bytes).unwrap();
    let o = sarasim(&["run", &path.display().to_string()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("not UTF-8") && e.contains("s.toml:2:6"), "{e}");
}

#[test]
fn an_unbounded_history_grid_exits_2_at_the_set_argument() {
    // panicked with "capacity overflow" (exit 101)
    let o = sarasim(&[
        "run",
        SARA_PATH,
        "--phase",
        "separation",
        "--set",
        "separation.output_interval_s=1e-18",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("separation.output_interval_s") && e.contains("--set argument 1"),
        "{e}"
    );
}

#[test]
fn an_ignored_key_runs_with_a_located_warning() {
    let o = sarasim(&[
        "run",
        SARA_PATH,
        "--phase",
        "separation",
        "--set",
        "separation.initial.pitch_rate_rad_s=0.1",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("warning: `separation.initial.pitch_rate_rad_s`: is ignored"),
        "{e}"
    );
    assert!(e.contains("--set argument 1"), "{e}");
    // and in summary.json's warnings, with the phases' own
    let o = sarasim(&[
        "run",
        SARA_PATH,
        "--phase",
        "separation",
        "--json",
        "--set",
        "separation.initial.pitch_rate_rad_s=0.1",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let first = doc["warnings"][0].as_str().unwrap_or_default();
    assert!(
        first.starts_with("scenario: `separation.initial.pitch_rate_rad_s`: is ignored"),
        "{doc}"
    );
}

const OUTPUTS_MD: &str = include_str!("../../../docs/outputs.md");

#[test]
fn mission_csv_holds_every_phase_with_the_common_columns() {
    let dir = scratch("mission-csv");
    let out = dir.join("out");
    let o = sarasim(&["run", SARA_PATH, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("mission.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t_s,phase,t_phase_s,altitude_m,downrange_m,velocity_m_s,flight_path_deg,pitch_deg,\
         aoa_deg,pitch_rate_rad_s"
    );
    let mut phases: Vec<String> = Vec::new();
    let mut rows = 0;
    let mut last_t = f64::NEG_INFINITY;
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), 10, "{line}");
        assert!(
            cells.iter().all(|c| !c.is_empty()),
            "every phase has every column: {line}"
        );
        let t: f64 = cells[0].parse().unwrap();
        assert!(t >= last_t, "mission time goes forward: {line}");
        last_t = t;
        if phases.last().map(String::as_str) != Some(cells[1]) {
            phases.push(cells[1].to_owned());
            assert_eq!(
                cells[2], "0.0",
                "each phase's first row is its time 0: {line}"
            );
        }
        rows += 1;
    }
    assert_eq!(
        phases,
        [
            "separation",
            "restrainer",
            "coast",
            "entry",
            "stabilization",
            "descent"
        ]
    );
    // every row of every phase file, once
    let per_phase: usize = phases
        .iter()
        .map(|p| {
            let t = std::fs::read_to_string(out.join(format!("{p}.csv"))).unwrap();
            t.lines().count() - 1
        })
        .sum();
    assert_eq!(rows, per_phase);
}

#[test]
fn outputs_md_documents_every_column_and_summary_key() {
    let dir = scratch("outputs-doc");
    let out = dir.join("out");
    let o = sarasim(&["run", SARA_PATH, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // a parachute's name (drag, main) stands for `<name>` in the docs' per-parachute keys
    let generic = |name: &str| {
        name.replace("_drag_", "_<name>_")
            .replace("_main_", "_<name>_")
    };
    let mut names: Vec<String> = Vec::new();
    for entry in std::fs::read_dir(&out).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "csv") {
            let text = std::fs::read_to_string(&path).unwrap();
            names.extend(text.lines().next().unwrap().split(',').map(str::to_owned));
        }
    }
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for (block, value) in doc.as_object().unwrap() {
        if ["warnings", "provenance", "starts", "requirements"].contains(&block.as_str()) {
            continue;
        }
        if block == "solver" {
            // one object per phase: the solver's keys are documented once
            for phase in value.as_object().unwrap().values() {
                names.extend(phase.as_object().unwrap().keys().cloned());
            }
            continue;
        }
        names.extend(value.as_object().unwrap().keys().cloned());
    }
    names.sort();
    names.dedup();
    assert!(names.len() > 100, "{names:?}");
    let missing: Vec<&String> = names
        .iter()
        .filter(|n| {
            !OUTPUTS_MD.contains(&format!("`{n}`"))
                && !OUTPUTS_MD.contains(&format!("`{}`", generic(n)))
        })
        .collect();
    assert!(missing.is_empty(), "docs/outputs.md lacks {missing:?}");
}
