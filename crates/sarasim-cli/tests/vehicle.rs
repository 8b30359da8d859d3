//! A new vehicle through the CLI: scenarios that extend another (provenance naming every file,
//! a campaign without dispersions warned about), `sarasim check` and `sarasim init`.

mod common;

use common::{SARA_MC, ok, sarasim, scratch};

const SARA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/sara.toml");

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn a_run_of_an_extending_scenario_names_every_file_in_its_provenance() {
    let dir = scratch("extends-run");
    let out = dir.join("out");
    let o = sarasim(&[
        "run",
        SARA_MC,
        "--phase",
        "separation",
        "--plots",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    let v = json(&out.join("summary.json"));
    let files = v["provenance"]["scenario_files"].as_array().unwrap();
    assert_eq!(files.len(), 1, "{files:?}");
    assert_eq!(files[0]["name"], "sara.toml");
    assert_eq!(files[0]["sha256"].as_str().unwrap().len(), 64);
}

#[test]
fn a_campaign_names_the_base_in_stats_json_and_warns_without_dispersions() {
    let dir = scratch("extends-mc");
    let out = dir.join("mc");
    let o = sarasim(&[
        "montecarlo",
        SARA_MC,
        "--runs",
        "2",
        "--phase",
        "separation",
        "--plots",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!stderr.contains("no [[dispersions]]"), "{stderr}");
    let v = json(&out.join("stats.json"));
    assert_eq!(
        v["campaign"]["scenario_files"][0]["name"], "sara.toml",
        "{v}"
    );

    let o = sarasim(&["montecarlo", SARA, "--runs", "2", "--phase", "separation"]);
    ok(&o);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("warning: `") && stderr.contains("has no [[dispersions]]"),
        "{stderr}"
    );
}

#[test]
fn an_error_in_a_base_is_located_in_the_base() {
    let dir = scratch("extends-error");
    std::fs::create_dir_all(dir.join("base")).unwrap();
    let base_text =
        std::fs::read_to_string(SARA)
            .unwrap()
            .replacen("mass_kg = 215.0", "mass_kg = -3.0", 1);
    let line = base_text[..base_text.find("mass_kg = -3.0").unwrap()]
        .matches('\n')
        .count()
        + 1;
    std::fs::write(dir.join("base/b.toml"), &base_text).unwrap();
    let top = dir.join("x.toml");
    std::fs::write(&top, "extends = \"base/b.toml\"\n").unwrap();
    let o = sarasim(&["run", top.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    let base = dir.join("base/b.toml");
    assert!(
        stderr.contains(&format!("--> {}:{line}:11", base.display())),
        "{stderr}"
    );
}
