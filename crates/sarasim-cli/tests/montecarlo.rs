//! End-to-end tests of `sarasim montecarlo` and `sarasim merge` as plain processes: shards
//! merged are byte-identical to one run, an interrupted campaign resumes without re-running
//! what it wrote, shards of different campaigns are refused. Short campaigns of the
//! separation phase keep the debug build quick.

mod common;
use common::{SARA_MC, ok, sarasim, scratch};

use std::path::Path;
use std::process::Output;

use sarasim::campaign::results::row_lines;
use sarasim::campaign::{Campaign, CampaignSpec};
use sarasim::phase::PhaseName;

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

const RUNS: &str = "14";

fn mc(out: &Path, extra: &[&str]) -> Output {
    mc_seed(out, "11", extra)
}

fn mc_seed(out: &Path, seed: &str, extra: &[&str]) -> Output {
    let out = out.display().to_string();
    let mut args = vec![
        "montecarlo",
        SARA_MC,
        "--runs",
        RUNS,
        "--seed",
        seed,
        "--phase",
        "separation",
        "--out",
        &out,
    ];
    args.extend_from_slice(extra);
    sarasim(&args)
}

#[test]
fn three_shards_merged_are_byte_identical_to_one_run() {
    let dir = scratch("mc-shards");
    let whole = dir.join("whole");
    let o = mc(&whole, &[]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("14 runs: 14 ok, 0 failed"));
    let mut shard_dirs = Vec::new();
    for k in 1..=3 {
        let d = dir.join(format!("shard{k}"));
        ok(&mc(&d, &["--shard", &format!("{k}/3")]));
        shard_dirs.push(d.display().to_string());
    }
    // Given out of order on purpose.
    let merged = dir.join("merged");
    let m = merged.display().to_string();
    ok(&sarasim(&[
        "merge",
        &shard_dirs[2],
        &shard_dirs[0],
        &shard_dirs[1],
        "--out",
        &m,
    ]));
    let csv = read(&whole.join("runs.csv"));
    assert_eq!(csv.lines().count(), 15);
    assert_eq!(read(&merged.join("runs.csv")), csv);
    assert_eq!(
        read(&merged.join("stats.json")),
        read(&whole.join("stats.json"))
    );
    // A shard holds only its block: 14 runs over 3 shards are 4, 5, 5 rows.
    let shard2 = read(&Path::new(&shard_dirs[1]).join("runs.csv"));
    assert_eq!(shard2.lines().count(), 6);
    assert!(shard2.lines().nth(1).unwrap().starts_with("4,"));
    // No partial file is left behind.
    assert!(!whole.join("runs.partial.jsonl").exists());
}

#[test]
fn merge_refuses_missing_shards_and_other_campaigns() {
    let dir = scratch("mc-refuse");
    let (a, b, c) = (dir.join("a"), dir.join("b"), dir.join("c"));
    ok(&mc(&a, &["--shard", "1/2"]));
    ok(&mc_seed(&b, "12", &["--shard", "2/2"]));
    ok(&mc(&c, &["--shard", "2/2"]));
    let s = |p: &Path| p.display().to_string();
    let out = s(&dir.join("m"));
    let o = sarasim(&["merge", &s(&a), &s(&b), "--out", &out]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("not shards of the same campaign") && err.contains("seed"),
        "{err}"
    );
    let o = sarasim(&["merge", &s(&a), "--out", &out]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("runs missing: 7..13"), "{err}");
    let o = sarasim(&["merge", &s(&a), &s(&a), &s(&c), "--out", &out]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("more than once"));
    ok(&sarasim(&["merge", &s(&a), &s(&c), "--out", &out]));
}

/// The rows a run of this campaign writes, computed through the library: each its column
/// list's line and its own.
fn library_rows(indices: &[u64]) -> Vec<String> {
    let c = Campaign::new(CampaignSpec {
        text: read(Path::new(SARA_MC)),
        origin: SARA_MC.to_owned(),
        overrides: vec![],
        phases: vec![PhaseName::Separation],
        seed: 11,
        runs: RUNS.parse().unwrap(),
        files: sarasim_cli::commands::montecarlo::scenario_files(Path::new(SARA_MC)),
    })
    .unwrap();
    c.run_indices(indices, Default::default())
        .iter()
        .map(row_lines)
        .collect()
}

/// The partial file's first line: the campaign record, as the finished run's stats.json has it.
fn header(whole: &Path) -> String {
    let stats: serde_json::Value = serde_json::from_str(&read(&whole.join("stats.json"))).unwrap();
    serde_json::json!({ "campaign": stats["campaign"] }).to_string()
}

/// Leaves `dir` as a campaign interrupted while writing `partial` would: the partial file and
/// the manifest that lists it.
fn interrupted(dir: &Path, partial: &str) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("runs.partial.jsonl"), partial).unwrap();
    std::fs::write(
        dir.join(".sarasim-manifest.json"),
        r#"{"sarasim_version": "", "command": "montecarlo", "complete": false,
            "files": ["runs.partial.jsonl"]}"#,
    )
    .unwrap();
}

#[test]
fn an_interrupted_campaign_resumes_without_rerunning_written_rows() {
    let dir = scratch("mc-resume");
    let whole = dir.join("whole");
    ok(&mc(&whole, &[]));
    let header = header(&whole);

    // Interrupted after runs 0, 3 and 5 were written, in the middle of writing run 9.
    let resumed = dir.join("resumed");
    let lines = library_rows(&[0, 3, 5, 9]);
    let cut = &lines[3][..lines[3].len() / 2];
    let partial = format!("{header}\n{}\n{}\n{}\n{cut}", lines[0], lines[1], lines[2]);
    interrupted(&resumed, &partial);
    let o = mc(&resumed, &[]);
    ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("resuming: 3 of 14 runs"), "{err}");
    assert!(err.contains("11 runs in"), "{err}");
    assert_eq!(
        read(&resumed.join("runs.csv")),
        read(&whole.join("runs.csv"))
    );
    assert_eq!(
        read(&resumed.join("stats.json")),
        read(&whole.join("stats.json"))
    );
    assert!(!resumed.join("runs.partial.jsonl").exists());

    // A row already written is taken as it is, not run again.
    let kept_dir = dir.join("kept");
    interrupted(&kept_dir, &format!("{header}\n{}\n", lines[1]));
    let o = mc(&kept_dir, &[]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stderr).contains("13 runs in"));
    assert_eq!(
        read(&kept_dir.join("runs.csv")),
        read(&whole.join("runs.csv"))
    );
}

#[test]
fn a_changed_digit_in_the_partial_file_is_detected_and_that_run_flown_again() {
    // A doctored value in a partial row is not taken as computed.
    let dir = scratch("mc-doctored");
    let whole = dir.join("whole");
    ok(&mc(&whole, &[]));
    let header = header(&whole);
    let lines = library_rows(&[3, 5]);
    let (columns, row_line) = lines[0].split_once('\n').unwrap();
    assert!(
        columns.contains("\"columns\":[\"separation.pitch_rate_end_rad_s\""),
        "{columns}"
    );
    let (sum, body) = row_line.split_once(' ').unwrap();
    let mut row: serde_json::Value = serde_json::from_str(body).unwrap();
    let value = row["outputs"][0].as_str().unwrap().to_owned();
    // One digit changed, the check sum left as it was.
    let pos = value.rfind(|c: char| c.is_ascii_digit()).unwrap();
    let digit = value.as_bytes()[pos] - b'0';
    let mut changed = value.clone();
    changed.replace_range(pos..=pos, &((digit + 1) % 10).to_string());
    row["outputs"][0] = changed.into();
    let doctored = format!("{columns}\n{sum} {row}");
    let doctored_dir = dir.join("doctored");
    interrupted(
        &doctored_dir,
        &format!("{header}\n{doctored}\n{}\n", lines[1]),
    );
    let o = mc(&doctored_dir, &[]);
    ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("resuming: 1 of 14 runs"),
        "only run 5 is kept: {err}"
    );
    assert!(err.contains("13 runs in"), "{err}");
    assert_eq!(
        read(&doctored_dir.join("runs.csv")),
        read(&whole.join("runs.csv"))
    );
}

#[test]
fn a_partial_file_of_another_campaign_is_refused() {
    let dir = scratch("mc-foreign");
    let whole = dir.join("whole");
    ok(&mc(&whole, &[]));
    let header = header(&whole);
    let other = dir.join("other");
    interrupted(&other, &format!("{header}\n"));
    let o = mc_seed(&other, "99", &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("different campaign") && err.contains("seed: 99 vs 11"),
        "{err}"
    );
}

#[test]
fn montecarlo_help_has_examples_and_bad_arguments_exit_2() {
    let o = sarasim(&["montecarlo", "--help"]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("Examples:"));
    let o = sarasim(&["merge", "--help"]);
    ok(&o);
    for args in [
        &["montecarlo", SARA_MC, "--runs", "0"][..],
        &["montecarlo", SARA_MC, "--runs", "5", "--shard", "4/3"],
        &[
            "montecarlo",
            SARA_MC,
            "--runs",
            "5",
            "--set",
            "platform.mass_kg=-1",
        ],
    ] {
        let o = sarasim(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
    }
}

/// A file the scenario names (an aerodynamic table) is read relative to the scenario, once, and
/// its SHA-256 is part of the campaign's identity.
#[test]
fn aero_table_files_are_read_and_recorded_in_the_campaign() {
    let dir = scratch("mc-aero-table");
    let scenario = dir.join("sara-mc.toml");
    std::fs::write(&scenario, read(Path::new(SARA_MC))).unwrap();
    // sara-mc.toml extends sara.toml
    let sara = Path::new(SARA_MC).with_file_name("sara.toml");
    std::fs::write(dir.join("sara.toml"), read(&sara)).unwrap();
    let mut csv = String::from("alpha_deg,mach,c_a,c_n,c_m\n");
    for mach in [0.0, 40.0] {
        for deg in (0..=180).step_by(5) {
            let a = f64::from(deg).to_radians();
            csv.push_str(&format!(
                "{deg},{mach},{},{},{}\n",
                0.6 * a.cos(),
                1.25 * a.sin(),
                -0.259 * a.sin()
            ));
        }
    }
    std::fs::write(dir.join("table.csv"), &csv).unwrap();
    let out = dir.join("out").display().to_string();
    let s = scenario.display().to_string();
    let o = sarasim(&[
        "montecarlo",
        &s,
        "--runs",
        "3",
        "--phase",
        "entry",
        "--set",
        "aero.model=table",
        "--set",
        "aero.table.file=table.csv",
        "--out",
        &out,
    ]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("3 runs: 3 ok"));
    let stats: serde_json::Value =
        serde_json::from_str(&read(&dir.join("out/stats.json"))).unwrap();
    let files = &stats["campaign"]["scenario_files"];
    assert_eq!(files[0]["name"], "sara.toml", "{files}");
    assert_eq!(files[1]["name"], "table.csv", "{files}");
    assert_eq!(
        files[0]["sha256"].as_str().map(str::len),
        Some(64),
        "{files}"
    );
}

#[test]
fn a_campaign_whose_median_run_is_costly_warns_once_per_phase() {
    // The separation takes ~160 evaluations per run: above a threshold of 100 the campaign
    // says so once (not once per run); at the default it is quiet.
    let args = |warn: &'static str| {
        vec![
            "montecarlo",
            SARA_MC,
            "--runs",
            "3",
            "--phase",
            "separation",
            "--quiet",
            "--set",
            warn,
        ]
    };
    let o = sarasim(&args("integrator.warn_rhs_evaluations=100"));
    ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        err.matches("warning: separation took a median").count(),
        1,
        "{err}"
    );
    let o = sarasim(&args("integrator.warn_rhs_evaluations=50000"));
    ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("right-hand-side evaluations"), "{err}");
}
