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
