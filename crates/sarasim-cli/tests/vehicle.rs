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

#[test]
fn check_passes_sara_and_exits_2_on_an_invalid_scenario() {
    let o = sarasim(&["check", SARA]);
    ok(&o);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("no warnings (6 phases flown)"), "{stdout}");
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = sarasim(&["check", SARA, "--set", "platform.mass_kg=-1"]);
    assert_eq!(o.status.code(), Some(2));
    // the default CG behind the Newtonian body's centre of pressure: unstable nose first
    let o = sarasim(&["check", SARA, "--set", "aero.model=newtonian"]);
    ok(&o);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("warning: `aero`: statically unstable nose first at the start of entry"),
        "{stderr}"
    );
    // ... and with the CG where the scenario's comment puts it, none
    let o = sarasim(&[
        "check",
        SARA,
        "--set",
        "aero.model=newtonian",
        "--set",
        "platform.cg_from_nose_m=0.2",
    ]);
    ok(&o);
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn the_capsule_whose_newtonian_body_is_only_its_forebody_warns() {
    // The audit: a 1.2 m capsule whose Newtonian body was its 0.2 m forebody flew
    // without one warning.
    let dir = scratch("bad-newtonian");
    let cap = dir.join("cap.toml");
    ok(&sarasim(&["init", cap.to_str().unwrap()]));
    let set = [
        "--set",
        "aero.model=newtonian",
        "--set",
        "aero.newtonian={ nose_radius_m = 1.0, cone_half_angle_deg = 20, base_radius_m = 0.6, \
         length_m = 0.2 }",
    ];
    for command in ["check", "run"] {
        let mut args = vec![command, cap.to_str().unwrap()];
        args.extend(set);
        let o = sarasim(&args);
        ok(&o);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(
            stderr.contains(
                "warning: `aero.newtonian`: the Newtonian body is 0.200 m long, the platform 1.2 m"
            ),
            "{command}: {stderr}"
        );
        assert!(
            stderr.contains(
                "warning: `platform.cg_from_nose_m`: the CG is 0.45 m from the nose, outside \
                 the Newtonian body"
            ),
            "{command}: {stderr}"
        );
    }
}

#[test]
fn a_parachute_deployed_above_its_rating_warns() {
    let dir = scratch("rated-q");
    let cap = dir.join("cap.toml");
    ok(&sarasim(&["init", cap.to_str().unwrap()]));
    let o = sarasim(&[
        "check",
        cap.to_str().unwrap(),
        "--set",
        "descent.parachutes[0].max_deploy_mach=0.3",
        "--set",
        "descent.parachutes[1].max_deploy_q_pa=1000",
    ]);
    ok(&o);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        // 126.4 m/s at 6 km, where the US 1976 speed of sound is 316.5 m/s: Mach 0.40
        stderr.contains("`descent.parachutes[0].max_deploy_mach`: `drogue` deploys at Mach 0.40 ("),
        "{stderr}"
    );
    assert!(
        stderr.contains("`descent.parachutes[1].max_deploy_q_pa`: `main` deploys at q = "),
        "{stderr}"
    );
    assert!(stderr.contains("above its rated 1000 Pa"), "{stderr}");
}

#[test]
fn init_writes_a_capsule_that_runs_clean_and_never_overwrites() {
    let dir = scratch("init");
    let path = dir.join("new-capsule.toml");
    let name = dir.join("new-capsule");
    let o = sarasim(&["init", name.to_str().unwrap()]);
    ok(&o);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("name = \"new-capsule\""), "{text}");
    let o = sarasim(&["check", path.to_str().unwrap()]);
    ok(&o);
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("no warnings (3 phases flown)"),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let out = dir.join("run");
    ok(&sarasim(&[
        "run",
        path.to_str().unwrap(),
        "--plots",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]));
    let v = json(&out.join("summary.json"));
    let splash = v["descent"]["velocity_splashdown_m_s"].as_f64().unwrap();
    assert!(splash > 0.0 && splash < 15.0, "{splash}");
    // an existing file is refused, and left as it was
    std::fs::write(&path, "mine").unwrap();
    let o = sarasim(&["init", name.to_str().unwrap(), "--from", "sara"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("never overwrites"));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "mine");
    // the SARA template flies every phase
    let sara = dir.join("s.toml");
    ok(&sarasim(&[
        "init",
        sara.to_str().unwrap(),
        "--from",
        "sara",
    ]));
    let o = sarasim(&["check", sara.to_str().unwrap()]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("no warnings (6 phases flown)"));
}
