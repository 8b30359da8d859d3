//! The output directory belongs to one run: a second sarasim writing into it is refused at
//! once (exit 2, naming the directory and the holder's pid), what an earlier run wrote and this
//! one does not is removed (never a file sarasim did not write), temporary files of a killed
//! writer are cleaned up, and a non-empty directory that is not a sarasim output is refused
//! unless --force. Also the campaign identity: merged stats.json independent of the order of
//! the shard directories and of how the scenario path was spelled, the build in the version.

mod common;
use common::{SARA_MC, ok, sarasim, scratch};

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const SARA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/sara.toml");

fn s(p: &Path) -> String {
    p.display().to_string()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A long campaign into `dir`, started in the background; returns once it holds the lock
/// (its pid is in DIR/.sarasim.lock).
fn holder(dir: &Path) -> Child {
    let child = Command::new(env!("CARGO_BIN_EXE_sarasim"))
        .args([
            "montecarlo",
            SARA_MC,
            "--runs",
            "1000000",
            "--phase",
            "separation",
            "--out",
            &s(dir),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start sarasim");
    let pid = child.id().to_string();
    let t0 = Instant::now();
    while std::fs::read_to_string(dir.join(".sarasim.lock"))
        .ok()
        .as_deref()
        != Some(&pid)
    {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "holder never locked"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child
}

#[test]
fn a_second_run_into_a_directory_in_use_exits_2_at_once_naming_the_holder() {
    // The reproducer: two campaigns into one directory both ran to the end and the
    // loser's results were overwritten while it exited 0.
    let dir = scratch("od-lock").join("mc");
    let mut first = holder(&dir);
    let pid = first.id().to_string();
    let t0 = Instant::now();
    let tries: [Vec<String>; 5] = [
        vec![
            "montecarlo".into(),
            SARA_MC.into(),
            "--runs".into(),
            "4".into(),
            "--phase".into(),
            "separation".into(),
        ],
        vec![
            "run".into(),
            SARA.into(),
            "--phase".into(),
            "separation".into(),
        ],
        vec![
            "sweep".into(),
            SARA.into(),
            "--phase".into(),
            "separation".into(),
            "--vary".into(),
            "separation.offset_mm=0:10:10".into(),
        ],
        vec!["figures".into(), "--only".into(), "fig3".into()],
        vec!["merge".into(), s(&dir)],
    ];
    for mut args in tries {
        args.extend(["--out".to_owned(), s(&dir)]);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = sarasim(&refs);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains("is in use by sarasim process"), "{e}");
        assert!(e.contains(&pid), "names the holder's pid: {e}");
        assert!(e.contains(&s(&dir)), "names the directory: {e}");
    }
    // At once: five refusals in far less time than any of those commands takes to compute.
    assert!(t0.elapsed() < Duration::from_secs(20), "{:?}", t0.elapsed());
    first.kill().unwrap();
    first.wait().unwrap();
    // The holder is gone: the directory can be used again (its interrupted partial file is of
    // another campaign, which montecarlo refuses by name; run takes it over).
    ok(&sarasim(&[
        "run",
        SARA,
        "--phase",
        "separation",
        "--out",
        &s(&dir),
    ]));
    assert!(
        !dir.join("runs.partial.jsonl").exists(),
        "stale partial removed"
    );
}

#[test]
fn a_descent_run_over_a_full_run_leaves_no_stale_files() {
    // The reproducer: five old CSVs and the coast's plot stayed beside a summary that
    // listed only the descent.
    let dir = scratch("od-stale").join("out");
    ok(&sarasim(&["run", SARA, "--out", &s(&dir)]));
    assert!(dir.join("coast.csv").is_file());
    assert!(dir.join("plots/residual_acceleration.svg").is_file());
    std::fs::write(dir.join("my-notes.txt"), "not sarasim's").unwrap();
    ok(&sarasim(&[
        "run",
        SARA,
        "--phase",
        "descent",
        "--out",
        &s(&dir),
    ]));
    assert_eq!(
        names(&dir),
        [
            ".sarasim-manifest.json",
            ".sarasim.lock",
            "descent.csv",
            "mission.csv",
            "my-notes.txt",
            "plots",
            "summary.json"
        ]
    );
    assert!(!dir.join("plots/residual_acceleration.svg").exists());
    assert_eq!(read(&dir.join("my-notes.txt")), "not sarasim's");
    let manifest: serde_json::Value =
        serde_json::from_str(&read(&dir.join(".sarasim-manifest.json"))).unwrap();
    assert_eq!(manifest["complete"], true);
    assert_eq!(manifest["command"], "run");
    let listed: Vec<&str> = manifest["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert!(listed.contains(&"descent.csv") && listed.contains(&"summary.json"));
    assert!(!listed.contains(&"coast.csv") && !listed.contains(&"my-notes.txt"));
    for f in &listed {
        assert!(dir.join(f).is_file(), "{f} listed and present");
    }
}

#[test]
fn a_run_failing_in_its_first_phase_leaves_no_summary_of_the_previous_success() {
    let dir = scratch("od-firstfail").join("out");
    let first = ["run", SARA, "--phase", "separation", "--out"];
    let mut args = first.to_vec();
    let d = s(&dir);
    args.push(&d);
    ok(&sarasim(&args));
    let before = read(&dir.join("summary.json"));
    assert!(!before.contains("failure"));
    args.extend(["--set", "integrator.max_steps=3"]);
    let o = sarasim(&args);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("summary.json names the failure"),
        "{}",
        stderr(&o)
    );
    let after: serde_json::Value = serde_json::from_str(&read(&dir.join("summary.json"))).unwrap();
    assert_eq!(after["failure"]["phase"], "separation", "{after}");
    assert!(
        after.get("separation").is_none(),
        "no phase finished: {after}"
    );
    assert!(!dir.join("separation.csv").exists(), "the old history went");
    assert!(!dir.join("plots").exists(), "the old plots went");
}

#[test]
fn temporary_files_of_a_killed_writer_are_removed_by_the_next_run() {
    // The reproducer left `.overview.png.PID.N.tmp` after a SIGKILL.
    let dir = scratch("od-tmp").join("out");
    ok(&sarasim(&[
        "run",
        SARA,
        "--phase",
        "separation",
        "--out",
        &s(&dir),
    ]));
    let orphans: [PathBuf; 3] = [
        dir.join("plots/.overview.png.4242.7.tmp"),
        dir.join(".summary.json.4242.0.tmp"),
        dir.join("plots/.pitch_rate.svg.17.3.tmp"),
    ];
    for o in &orphans {
        std::fs::write(o, "half written").unwrap();
    }
    std::fs::write(dir.join("keep.tmp"), "a user's file").unwrap();
    ok(&sarasim(&[
        "run",
        SARA,
        "--phase",
        "separation",
        "--out",
        &s(&dir),
    ]));
    for o in &orphans {
        assert!(!o.exists(), "{} removed", o.display());
    }
    assert!(
        dir.join("keep.tmp").exists(),
        "not a sarasim temporary name"
    );
}

#[test]
fn a_killed_writer_leaves_a_manifest_that_lists_what_it_wrote() {
    // Killed at random points, the next run cleans up everything the killed one wrote.
    let dir = scratch("od-killed").join("out");
    for delay_ms in [300u64, 900, 1500] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_sarasim"))
            .args(["run", SARA, "--out", &s(&dir)])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(delay_ms));
        let _ = child.kill();
        child.wait().unwrap();
        if !dir.join(".sarasim-manifest.json").exists() {
            continue;
        }
        ok(&sarasim(&[
            "run",
            SARA,
            "--phase",
            "separation",
            "--out",
            &s(&dir),
        ]));
        assert_eq!(
            names(&dir),
            [
                ".sarasim-manifest.json",
                ".sarasim.lock",
                "mission.csv",
                "plots",
                "separation.csv",
                "summary.json"
            ]
        );
        let plots = names(&dir.join("plots"));
        assert!(plots.iter().all(|p| !p.ends_with(".tmp")), "{plots:?}");
    }
}

#[test]
fn a_non_empty_directory_that_is_not_a_sarasim_output_is_refused_unless_forced() {
    let dir = scratch("od-foreign");
    std::fs::write(dir.join("thesis.tex"), "\\documentclass{article}").unwrap();
    let o = sarasim(&["run", SARA, "--phase", "separation", "--out", &s(&dir)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("not a sarasim output") && e.contains("--force"),
        "{e}"
    );
    assert!(e.contains("thesis.tex"), "{e}");
    assert_eq!(names(&dir), ["thesis.tex"], "nothing written");
    ok(&sarasim(&[
        "run",
        SARA,
        "--phase",
        "separation",
        "--out",
        &s(&dir),
        "--force",
    ]));
    assert!(dir.join("separation.csv").is_file());
    assert!(dir.join("thesis.tex").is_file());
    // From now on it is a sarasim output, and the user's file is still not sarasim's.
    ok(&sarasim(&[
        "run",
        SARA,
        "--phase",
        "descent",
        "--out",
        &s(&dir),
    ]));
    assert!(dir.join("descent.csv").is_file());
    assert!(!dir.join("separation.csv").exists());
    assert!(dir.join("thesis.tex").is_file());
}

/// `sarasim montecarlo` of the bundled campaign run from `cwd` with the scenario spelled
/// `scenario`.
fn mc_in(cwd: &Path, scenario: &str, shard: &str, out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sarasim"))
        .current_dir(cwd)
        .args([
            "montecarlo",
            scenario,
            "--runs",
            "9",
            "--seed",
            "5",
            "--phase",
            "separation",
            "--shard",
            shard,
            "--out",
            &s(out),
        ])
        .output()
        .unwrap()
}

#[test]
fn merged_stats_do_not_depend_on_shard_order_or_scenario_spelling() {
    // The reproducer: two merges of the same shards gave two different stats.json.
    let dir = scratch("od-merge");
    let scenarios = Path::new(SARA_MC).parent().unwrap().canonicalize().unwrap();
    let root = scenarios.parent().unwrap();
    let spelled = [
        (root.to_path_buf(), "scenarios/sara-mc.toml".to_owned()),
        (scenarios.clone(), "./sara-mc.toml".to_owned()),
        (
            dir.clone(),
            scenarios.join("sara-mc.toml").display().to_string(),
        ),
    ];
    let mut shards = Vec::new();
    for (k, (cwd, name)) in spelled.iter().enumerate() {
        let out = dir.join(format!("shard{}", k + 1));
        ok(&mc_in(cwd, name, &format!("{}/3", k + 1), &out));
        shards.push(s(&out));
    }
    let whole = dir.join("whole");
    ok(&mc_in(
        root,
        "scenarios/../scenarios/sara-mc.toml",
        "1/1",
        &whole,
    ));
    let orders = [[0, 1, 2], [2, 1, 0], [1, 2, 0]];
    for (i, order) in orders.iter().enumerate() {
        let out = dir.join(format!("merged{i}"));
        let mut args = vec!["merge"];
        args.extend(order.iter().map(|j| shards[*j].as_str()));
        let o = s(&out);
        args.extend(["--out", &o]);
        ok(&sarasim(&args));
        for f in ["runs.csv", "stats.json"] {
            assert_eq!(
                read(&out.join(f)),
                read(&whole.join(f)),
                "{f}, order {order:?}"
            );
        }
    }
    let stats: serde_json::Value = serde_json::from_str(&read(&whole.join("stats.json"))).unwrap();
    assert_eq!(stats["campaign"]["scenario"], "sara-mc.toml");
}

#[test]
fn the_campaign_identity_names_the_build_and_merge_refuses_another_build() {
    let dir = scratch("od-build");
    let root = Path::new(SARA_MC).parent().unwrap();
    let (a, b) = (dir.join("a"), dir.join("b"));
    ok(&mc_in(root, "sara-mc.toml", "1/2", &a));
    ok(&mc_in(root, "sara-mc.toml", "2/2", &b));
    let text = read(&b.join("stats.json"));
    let stats: serde_json::Value = serde_json::from_str(&text).unwrap();
    let version = stats["campaign"]["sarasim_version"].as_str().unwrap();
    let (number, build) = version.split_once('+').expect("version+build");
    assert_eq!(number, env!("CARGO_PKG_VERSION"));
    assert_eq!(build.len(), 16, "{version}");
    assert!(build.bytes().all(|c| c.is_ascii_hexdigit()), "{version}");
    // The same version number from other code: not the same campaign.
    let other = format!("{number}+{}", "0".repeat(16));
    std::fs::write(b.join("stats.json"), text.replace(version, &other)).unwrap();
    let out = dir.join("merged");
    let o = sarasim(&["merge", &s(&a), &s(&b), "--out", &s(&out)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("sarasim version") && e.contains(&other), "{e}");
}
