//! A recovery engineer's campaign end to end: requirements on the main's opening load and the
//! vertical splashdown speed, the summary read on a 100-column terminal, progress in a batch
//! log, Ctrl-C and resume, and the replay of one run.

mod common;
use common::{SARA_MC, ok, sarasim, scratch};

use std::path::{Path, PathBuf};

use serde_json::Value;

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// sara-mc.toml with `tail` appended, written into `dir` with the sara.toml it extends.
fn scenario(dir: &Path, tail: &str) -> PathBuf {
    let path = dir.join("mc.toml");
    std::fs::write(&path, format!("{}\n{tail}\n", read(Path::new(SARA_MC)))).unwrap();
    let sara = Path::new(SARA_MC).with_file_name("sara.toml");
    std::fs::write(dir.join("sara.toml"), read(&sara)).unwrap();
    path
}

const LIMITS: &str = "\
[[requirements.limits]]
output = \"descent.opening_load_main_n\"
max = 25500.0

[[requirements.limits]]
output = \"mission.vertical_speed_splashdown_m_s\"
max = 10.4
name = \"vertical_splashdown\"
";

/// The cells of column `name` of a runs.csv text (no quoted cells in these columns).
fn column(csv: &str, name: &str) -> Vec<String> {
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let j = head
        .iter()
        .position(|c| *c == name)
        .unwrap_or_else(|| panic!("{name}"));
    lines
        .map(|l| l.split(',').nth(j).unwrap().to_owned())
        .collect()
}

fn stdout(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn requirements_on_opening_load_and_vertical_speed_count_the_runs_that_meet_them() {
    let dir = scratch("req-campaign");
    let s = scenario(&dir, LIMITS);
    let out = dir.join("mc");
    let o = sarasim(&[
        "montecarlo",
        s.to_str().unwrap(),
        "--runs",
        "24",
        "--seed",
        "3",
        "--plots",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    let csv = read(&out.join("runs.csv"));
    let stats: Value = serde_json::from_str(&read(&out.join("stats.json"))).unwrap();
    let reqs = stats["requirements"].as_array().unwrap();
    let by_name = |n: &str| {
        reqs.iter()
            .find(|r| r["name"] == n)
            .unwrap_or_else(|| panic!("{n}"))
    };
    for (name, output, bound) in [
        (
            "descent.opening_load_main_n.max",
            "descent.opening_load_main_n",
            25500.0,
        ),
        (
            "vertical_splashdown",
            "mission.vertical_speed_splashdown_m_s",
            10.4,
        ),
    ] {
        let r = by_name(name);
        assert_eq!(r["sense"], "max");
        assert_eq!(r["outputs"], serde_json::json!([output]));
        assert_eq!(r["limit"].as_f64(), Some(bound));
        // The verdicts are the output column against the bound, run by run.
        let values: Vec<f64> = column(&csv, output)
            .iter()
            .map(|c| c.parse().unwrap())
            .collect();
        let verdicts = column(&csv, &format!("req.{name}"));
        let met = values.iter().filter(|v| **v <= bound).count();
        for (v, verdict) in values.iter().zip(&verdicts) {
            assert_eq!(verdict, if *v <= bound { "1" } else { "0" }, "{name}: {v}");
        }
        assert_eq!(r["trials"].as_u64(), Some(24));
        assert_eq!(r["successes"].as_u64(), Some(met as u64));
        assert!(
            met > 0 && met < 24,
            "{name}: the bound should split the runs ({met}/24)"
        );
    }
    // The summary: requirements first, then the key figures, within 100 columns.
    let text = stdout(&o);
    let req_at = text.find("requirements:").expect("requirements block");
    let fig_at = text.find("key figures").expect("key figures");
    assert!(req_at < fig_at, "{text}");
    assert!(
        text.contains("descent.opening_load_main_n <= 25500"),
        "{text}"
    );
    assert!(text.contains("vertical_splashdown: mission.vertical_speed_splashdown_m_s <= 10.4"));
    assert!(
        text.lines()
            .any(|l| l.starts_with("  opening_load_main_n ")),
        "{text}"
    );
    assert!(
        text.lines()
            .any(|l| l.starts_with("  vertical_speed_splashdown_m_s "))
    );
    for line in text.lines() {
        assert!(
            line.chars().count() <= 100,
            "{} columns: {line}",
            line.chars().count()
        );
    }
    // --json prints stats.json's document; --quiet the counts and requirements only.
    let again = |extra: &str| {
        let o = sarasim(&[
            "montecarlo",
            s.to_str().unwrap(),
            "--runs",
            "24",
            "--seed",
            "3",
            extra,
        ]);
        ok(&o);
        o
    };
    let json = again("--json");
    assert_eq!(stdout(&json), read(&out.join("stats.json")));
    let quiet = again("--quiet");
    assert!(stdout(&quiet).contains("requirements:"));
    assert!(!stdout(&quiet).contains("key figures"));
    assert_eq!(stderr(&quiet), "", "--quiet writes nothing on stderr");
    let all = again("--all");
    assert!(stdout(&all).contains("separation.springs[0].force_scale"));
    assert!(stdout(&all).lines().all(|l| l.chars().count() <= 100));
}

#[test]
fn a_limit_on_a_key_the_descent_does_not_report_stops_the_campaign_naming_its_keys() {
    let dir = scratch("req-unknown-key");
    let s = scenario(
        &dir,
        "[[requirements.limits]]\noutput = \"descent.opening_load_mian_n\"\nmax = 5e4\n",
    );
    let out = dir.join("mc");
    let o = sarasim(&[
        "montecarlo",
        s.to_str().unwrap(),
        "--runs",
        "200",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("requirements.limits[0].output"), "{e}");
    assert!(e.contains("no summary key `opening_load_mian_n`"), "{e}");
    assert!(e.contains("opening_load_main_n"), "the keys it has: {e}");
    assert!(
        !out.join("runs.partial.jsonl").exists(),
        "nothing to resume"
    );
    assert!(!out.join("runs.csv").exists());
    // sarasim run says the same after its flight.
    let o = sarasim(&["run", s.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no summary key `opening_load_mian_n`"));
}

#[test]
fn an_unknown_mission_key_is_refused_before_any_run_at_its_line() {
    let dir = scratch("req-mission-key");
    let s = scenario(
        &dir,
        "[[requirements.limits]]\noutput = \"mission.velocity_splashdown_vertical_m_s\"\nmax = 8\n",
    );
    let o = sarasim(&["montecarlo", s.to_str().unwrap(), "--runs", "10"]);
    assert_eq!(o.status.code(), Some(2));
    let text = read(&s);
    let line = text[..text.rfind("output =").unwrap()]
        .matches('\n')
        .count()
        + 1;
    let e = stderr(&o);
    assert!(e.contains(&format!("mc.toml:{line}:")), "{e}");
    assert!(
        e.contains("vertical_speed_splashdown_m_s"),
        "the keys it has: {e}"
    );
}

#[test]
fn progress_lines_appear_when_stderr_is_not_a_terminal() {
    // The test harness's stderr is a pipe, as a batch job's log is.
    let o = sarasim(&[
        "montecarlo",
        SARA_MC,
        "--runs",
        "12",
        "--phase",
        "separation",
        "--progress-every",
        "0",
    ]);
    ok(&o);
    let e = stderr(&o);
    let lines: Vec<&str> = e.lines().filter(|l| l.starts_with("sarasim: ")).collect();
    assert!(!lines.is_empty(), "{e}");
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("sarasim: 12/12 runs (100 %), ")),
        "{e}"
    );
    for l in &lines {
        assert!(l.contains(" runs (") && l.contains(" s"), "{l}");
    }
    assert!(lines.iter().any(|l| l.contains("ETA")), "{e}");
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_the_campaign_keeps_its_runs_and_says_how_to_resume() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let dir = scratch("req-sigint");
    let out = dir.join("mc");
    let args = [
        "montecarlo",
        SARA_MC,
        "--runs",
        "20000",
        "--phase",
        "separation",
        "--out",
        out.to_str().unwrap(),
    ];
    let child = Command::new(env!("CARGO_BIN_EXE_sarasim"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for some runs in the partial file, then Ctrl-C.
    let partial = out.join("runs.partial.jsonl");
    let started = Instant::now();
    while std::fs::read_to_string(&partial).map_or(0, |t| t.lines().count()) < 50 {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no runs written"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("interrupted: "), "{e}");
    assert!(e.contains("to resume, run the same command again"), "{e}");
    assert!(e.contains("montecarlo"), "the command is printed: {e}");
    // the header, the column lists' lines, then one line per run kept
    let kept = read(&partial)
        .lines()
        .skip(1)
        .filter(|l| !l.contains("\"columns\":"))
        .count();
    assert!((50..20000).contains(&kept), "{kept}");
    assert!(!out.join("runs.csv").exists());
    // Resuming with a smaller campaign is another campaign; the same command goes on.
    let o = sarasim(&args);
    ok(&o);
    assert!(
        stderr(&o).contains(&format!("resuming: {kept} of 20000 runs")),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&out.join("runs.csv")).lines().count(), 20001);
}

#[test]
fn replay_writes_run_i_as_sarasim_run_would_with_the_values_of_its_row() {
    let dir = scratch("req-replay");
    let s = scenario(&dir, LIMITS);
    let mc = dir.join("mc");
    let base = [
        "montecarlo",
        s.to_str().unwrap(),
        "--runs",
        "12",
        "--seed",
        "5",
    ];
    let mut args = base.to_vec();
    args.extend(["--plots", "none", "--out", mc.to_str().unwrap()]);
    ok(&sarasim(&args));
    let csv = read(&mc.join("runs.csv"));
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = csv.lines().nth(1 + 9).unwrap().split(',').collect();
    assert_eq!(row[0], "9");

    let replay = dir.join("run9");
    let mut args = base.to_vec();
    args.extend([
        "--replay",
        "9",
        "--plots",
        "svg",
        "--out",
        replay.to_str().unwrap(),
    ]);
    let o = sarasim(&args);
    ok(&o);
    assert!(
        stderr(&o).contains("replaying run 9 (seed 5): sarasim run "),
        "{}",
        stderr(&o)
    );
    // The files of sarasim run: every phase's history, mission.csv, summary.json, plots.
    for f in [
        "separation.csv",
        "restrainer.csv",
        "coast.csv",
        "entry.csv",
        "stabilization.csv",
        "descent.csv",
        "mission.csv",
        "summary.json",
        "plots/altitude.svg",
    ] {
        assert!(replay.join(f).is_file(), "{f}");
    }
    assert!(read(&replay.join("descent.csv")).lines().count() > 100);
    let summary: Value = serde_json::from_str(&read(&replay.join("summary.json"))).unwrap();
    // It flew row 9's drawn values: each is a --set of its provenance.
    let stats: Value = serde_json::from_str(&read(&mc.join("stats.json"))).unwrap();
    let inputs: Vec<&str> = stats["campaign"]["inputs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert!(inputs.len() > 10);
    let overrides: Vec<&str> = summary["provenance"]["overrides"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    for (j, key) in inputs.iter().enumerate() {
        let cell: f64 = row[1 + j].parse().unwrap();
        let set = overrides
            .iter()
            .find_map(|o| o.strip_prefix(&format!("{key}=")))
            .unwrap_or_else(|| panic!("no --set of {key}: {overrides:?}"));
        assert_eq!(
            set.parse::<f64>().unwrap().to_bits(),
            cell.to_bits(),
            "{key}"
        );
    }
    // Its summary values are row 9 of runs.csv, bit for bit (the solver's work counts aside).
    let mut compared = 0;
    for (name, cell) in head.iter().zip(&row).skip(1 + inputs.len()) {
        let Some((block, key)) = name.split_once('.') else {
            continue;
        };
        if key.contains("rhs_evaluations") || block == "req" {
            continue;
        }
        let v = summary
            .get(block)
            .and_then(|b| b.get(key))
            .unwrap_or_else(|| panic!("summary.json lacks {name}"));
        let want: Option<f64> = if cell.is_empty() {
            None
        } else {
            Some(cell.parse().unwrap())
        };
        assert_eq!(v.as_f64(), want, "{name}");
        compared += 1;
    }
    assert!(compared > 100, "{compared}");
    // The requirement verdicts too.
    for r in summary["requirements"].as_array().unwrap() {
        let name = r["name"].as_str().unwrap();
        let j = head
            .iter()
            .position(|c| *c == format!("req.{name}"))
            .unwrap();
        let verdict = match r["verdict"].as_str().unwrap() {
            "met" => "1",
            "violated" => "0",
            _ => "",
        };
        assert_eq!(row[j], verdict, "{name}");
    }
    // A run outside the campaign is an input error.
    let mut args = base.to_vec();
    args.extend(["--replay", "12", "--out", replay.to_str().unwrap()]);
    let o = sarasim(&args);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("runs are 0 to 11"), "{}", stderr(&o));
}
