//! Fuzzing harness that stays: the bundled scenarios (`scenarios/*.toml`, the paper's presets)
//! are mutated (a value scaled by a power of ten, replaced by a hostile one, negated, a line
//! dropped or duplicated) and given hostile `--set` values, then loaded and flown the way
//! `sarasim run` does, and each case must end as the CLI would report it: loaded and flown
//! (exit 0), a simulation failure (exit 1) or an input error (exit 2). Asserted for every case:
//! no panic, no abort (the test binary survives), bounded time (a case that runs longer than
//! [`case_timeout`] counts as a hang) and bounded memory (the peak of live heap bytes, measured
//! by this binary's counting allocator, stays under [`MEMORY_LIMIT`]).
//!
//! `cargo test` runs a short version (a few dozen cases, seconds). The long version:
//! `SARASIM_FUZZ_CASES=20000 cargo test --release -p sarasim --test mission_fuzz -- --nocapture`
//! (also `SARASIM_FUZZ_SEED`); it prints the exits by code, the slowest case and the largest
//! peak. docs/validation.md ("Robustness") has the figures of the last long run.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use sarasim::scenario::{Override, load_str_with};

// ---- the counting allocator: live heap bytes and their peak, over all threads ---------------

struct Measuring;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(bytes: usize) {
    let now = LIVE.fetch_add(bytes, Ordering::Relaxed) + bytes;
    PEAK.fetch_max(now, Ordering::Relaxed);
}

/// Beyond this many live bytes the allocator refuses (the process then aborts with Rust's
/// "memory allocation failed", a finding), so that a runaway case cannot take the machine.
const HARD_CAP: usize = 4 << 30;

fn over_cap(bytes: usize) -> bool {
    LIVE.load(Ordering::Relaxed).saturating_add(bytes) > HARD_CAP
}

// SAFETY: delegates to the system allocator; only counts.
unsafe impl GlobalAlloc for Measuring {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if over_cap(layout.size()) {
            return std::ptr::null_mut();
        }
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if over_cap(layout.size()) {
            return std::ptr::null_mut();
        }
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if over_cap(new_size.saturating_sub(layout.size())) {
            return std::ptr::null_mut();
        }
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
            grew(new_size);
        }
        p
    }
}

#[global_allocator]
static GLOBAL: Measuring = Measuring;

/// Largest peak of live heap bytes one case may reach (above what was live before it).
const MEMORY_LIMIT: usize = 1 << 30;

/// Longest a case may run before it counts as a hang: generous for a debug build on a busy
/// machine; a release build flies the whole SARA mission in well under a second.
fn case_timeout() -> Duration {
    Duration::from_secs(if cfg!(debug_assertions) { 120 } else { 30 })
}

// ---- the scenarios and their mutations -----------------------------------------------------

const SCENARIOS: &[(&str, &str)] = &[
    ("sara.toml", include_str!("../../../scenarios/sara.toml")),
    (
        "sara-mc.toml",
        include_str!("../../../scenarios/sara-mc.toml"),
    ),
    (
        "sara-2015.toml",
        include_str!("../../../scenarios/sara-2015.toml"),
    ),
    (
        "paper/fig3.toml",
        include_str!("../../../scenarios/paper/fig3.toml"),
    ),
    (
        "paper/fig4.toml",
        include_str!("../../../scenarios/paper/fig4.toml"),
    ),
    (
        "paper/fig6.toml",
        include_str!("../../../scenarios/paper/fig6.toml"),
    ),
    (
        "paper/fig7.toml",
        include_str!("../../../scenarios/paper/fig7.toml"),
    ),
    (
        "paper/fig8.toml",
        include_str!("../../../scenarios/paper/fig8.toml"),
    ),
    (
        "paper/fig9.toml",
        include_str!("../../../scenarios/paper/fig9.toml"),
    ),
    (
        "paper/fig10.toml",
        include_str!("../../../scenarios/paper/fig10.toml"),
    ),
];

/// Values that break types, finiteness, signs and magnitudes.
const NASTY: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "0",
    "-0.0",
    "-1",
    "1e-300",
    "1e-16",
    "5e-324",
    "1e300",
    "1e9",
    "1e12",
    "-1e9",
    "9223372036854775807",
    "-9223372036854775808",
    "\"text\"",
    "true",
    "[]",
    "[1e300, -1e300]",
    "{}",
];

/// Powers of ten a number is multiplied by.
/// Small factors come more often: they make values that pass validation yet are odd.
const SCALES: &[i32] = &[
    -300, -30, -16, -9, -6, -3, -2, -1, -1, -1, 1, 1, 1, 2, 3, 6, 9, 16, 30, 300,
];

/// `(key path, line index)` of every `key = value` line of `text`, following `[table]` and
/// `[[array]]` headers.
fn key_lines(text: &str) -> Vec<(String, usize)> {
    let mut table = String::new();
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(name) = t.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
            let n = counts.entry(name.to_owned()).or_insert(0);
            table = format!("{name}[{n}]");
            *n += 1;
        } else if let Some(name) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
            table = name.to_owned();
        } else if let Some(eq) = t.find('=').filter(|_| !t.starts_with('#')) {
            let key = t[..eq].trim();
            let path = if table.is_empty() {
                key.to_owned()
            } else {
                format!("{table}.{key}")
            };
            out.push((path, i));
        }
    }
    out
}

#[derive(Clone, Debug)]
enum Mutation {
    /// Multiply the number on a key's line by 10^SCALES[j].
    Scale(usize, usize),
    /// Replace a key's value by NASTY[j].
    Replace(usize, usize),
    /// Put a minus sign before a key's value.
    Negate(usize),
    /// Drop a line.
    Drop(usize),
    /// Duplicate a key's line.
    Duplicate(usize),
    /// `--set KEY=NASTY[j]` of an existing key.
    Set(usize, usize),
    /// `--set KEY=value × 10^SCALES[j]` of an existing numeric key.
    SetScaled(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Scale(a, b)),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Replace(a, b)),
        1 => any::<usize>().prop_map(Mutation::Negate),
        1 => any::<usize>().prop_map(Mutation::Drop),
        1 => any::<usize>().prop_map(Mutation::Duplicate),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Set(a, b)),
        4 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SetScaled(a, b)),
    ]
}

/// The first number in `s` (after `=`), as its byte range and value.
fn number_in(line: &str) -> Option<(std::ops::Range<usize>, f64)> {
    let eq = line.find('=')?;
    let rest = &line[eq + 1..];
    let start = rest.find(|c: char| c.is_ascii_digit() || c == '-' || c == '.')?;
    let len = rest[start..]
        .find(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+' | '_')))
        .unwrap_or(rest.len() - start);
    let text = &rest[start..start + len];
    let v: f64 = text.replace('_', "").parse().ok()?;
    Some((eq + 1 + start..eq + 1 + start + len, v))
}

/// One case: a scenario's text after the mutations, and the `--set` overrides.
#[derive(Clone, Debug)]
struct Case {
    scenario: usize,
    text: String,
    overrides: Vec<Override>,
}

fn build(scenario: usize, mutations: &[Mutation]) -> Case {
    let original = SCENARIOS[scenario % SCENARIOS.len()].1;
    let keys = key_lines(original);
    let mut lines: Vec<String> = original.lines().map(str::to_owned).collect();
    let mut overrides = Vec::new();
    for m in mutations {
        let line_of = |k: usize, lines: &Vec<String>| {
            keys[k % keys.len()].1.min(lines.len().saturating_sub(1))
        };
        match *m {
            Mutation::Scale(k, j) => {
                let i = line_of(k, &lines);
                if let Some((range, v)) = number_in(&lines[i]) {
                    let scaled = v * 10f64.powi(SCALES[j % SCALES.len()]);
                    lines[i].replace_range(range, &format!("{scaled:e}"));
                }
            }
            Mutation::Replace(k, j) => {
                let i = line_of(k, &lines);
                if let Some(eq) = lines[i].find('=') {
                    lines[i] = format!("{}= {}", &lines[i][..eq], NASTY[j % NASTY.len()]);
                }
            }
            Mutation::Negate(k) => {
                let i = line_of(k, &lines);
                if let Some((range, _)) = number_in(&lines[i]) {
                    lines[i].insert(range.start, '-');
                }
            }
            Mutation::Drop(i) if !lines.is_empty() => {
                let i = i % lines.len();
                lines.remove(i);
            }
            Mutation::Duplicate(k) if !lines.is_empty() => {
                let i = line_of(k, &lines);
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            Mutation::Set(k, j) => {
                let (path, _) = &keys[k % keys.len()];
                if let Ok(o) = format!("{path}={}", NASTY[j % NASTY.len()]).parse() {
                    overrides.push(o);
                }
            }
            Mutation::SetScaled(k, j) => {
                let (path, i) = &keys[k % keys.len()];
                if let Some((_, v)) = number_in(original.lines().nth(*i).unwrap_or_default()) {
                    let scaled = v * 10f64.powi(SCALES[j % SCALES.len()]);
                    if let Ok(o) = format!("{path}={scaled:e}").parse() {
                        overrides.push(o);
                    }
                }
            }
            _ => {}
        }
    }
    Case {
        scenario: scenario % SCENARIOS.len(),
        text: lines.join("\n"),
        overrides,
    }
}

// ---- flying a case -------------------------------------------------------------------------

/// How a case ended, as the exit code `sarasim run` would give.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Exit {
    Ok = 0,
    Simulation = 1,
    Input = 2,
}

/// What one case did.
#[derive(Debug)]
struct Outcome {
    exit: Exit,
    elapsed: Duration,
    peak_bytes: usize,
}

/// Loads `case` (tables read from `scenarios/`) and flies every phase it configures, as
/// `sarasim run` does; a panic is returned as its message.
fn fly(case: &Case) -> Result<Exit, String> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let name = SCENARIOS[case.scenario].0;
    let sub = std::path::Path::new(name).parent().map(|p| dir.join(p));
    let read = |file: &str| -> Result<String, String> {
        let p = sub.clone().unwrap_or_else(|| dir.clone()).join(file);
        std::fs::read_to_string(&p).map_err(|e| format!("cannot read `{}`: {e}", p.display()))
    };
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let Ok(s) = load_str_with(&case.text, name, &case.overrides, &read) else {
            return Exit::Input;
        };
        let phases = s.spec.configured_phases();
        if phases.is_empty() {
            return Exit::Input;
        }
        let (_, failure) = sarasim::mission::run_partial(&s.spec, &phases, &s.mission);
        if failure.is_some() {
            Exit::Simulation
        } else {
            Exit::Ok
        }
    }))
    .map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_owned())
    })
}

/// Flies `case` on a worker thread, within [`case_timeout`]; measures its time and memory.
fn run_case(case: &Case) -> Result<Outcome, String> {
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let started = Instant::now();
    let (tx, rx) = std::sync::mpsc::channel();
    let owned = case.clone();
    std::thread::spawn(move || {
        let _ = tx.send(fly(&owned));
    });
    let exit = match rx.recv_timeout(case_timeout()) {
        Ok(r) => r.map_err(|panic| format!("panic: {panic}"))?,
        Err(_) => {
            return Err(format!("hang: still running after {:?}", case_timeout()));
        }
    };
    let elapsed = started.elapsed();
    let peak_bytes = PEAK.load(Ordering::Relaxed).saturating_sub(before);
    if peak_bytes > MEMORY_LIMIT {
        return Err(format!(
            "memory: {peak_bytes} bytes live at the peak (limit {MEMORY_LIMIT})"
        ));
    }
    Ok(Outcome {
        exit,
        elapsed,
        peak_bytes,
    })
}

fn describe(case: &Case) -> String {
    let mut text_diff = Vec::new();
    let original: Vec<&str> = SCENARIOS[case.scenario].1.lines().collect();
    for (i, l) in case.text.lines().enumerate() {
        if original.get(i) != Some(&l) {
            text_diff.push(format!("  line {}: {l}", i + 1));
            if text_diff.len() >= 4 {
                break;
            }
        }
    }
    format!(
        "{} with --set {:?}\n{}",
        SCENARIOS[case.scenario].0,
        case.overrides
            .iter()
            .map(|o| o.raw.as_str())
            .collect::<Vec<_>>(),
        text_diff.join("\n")
    )
}

fn env_number(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|v| v.trim().parse().ok())
}

#[test]
fn mutated_scenarios_exit_0_1_or_2_without_panic_hang_or_unbounded_memory() {
    let cases = env_number("SARASIM_FUZZ_CASES").unwrap_or(24) as u32;
    let seed = env_number("SARASIM_FUZZ_SEED").unwrap_or(14);
    let mut seed_bytes = [0u8; 32];
    seed_bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            // A failing case is reported as found; shrinking it would fly it again and again.
            max_shrink_iters: 0,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes),
    );
    let tally = std::sync::Mutex::new(([0usize; 3], Duration::ZERO, 0usize));
    let findings = std::sync::Mutex::new(Vec::<String>::new());
    // The case under way, for a reader when the process aborts (a failed allocation).
    let current =
        std::env::temp_dir().join(format!("sarasim-fuzz-case-{}.txt", std::process::id()));
    let strategy = (any::<usize>(), prop::collection::vec(mutation(), 1..3));
    let result = runner.run(&strategy, |(scenario, mutations)| {
        let case = build(scenario, &mutations);
        let _ = std::fs::write(&current, describe(&case));
        match run_case(&case) {
            Ok(o) => {
                let mut t = tally.lock().unwrap();
                t.0[o.exit as usize] += 1;
                t.1 = t.1.max(o.elapsed);
                t.2 = t.2.max(o.peak_bytes);
                Ok(())
            }
            Err(finding) => {
                let text = format!("{finding}\n{}", describe(&case));
                eprintln!("finding: {text}");
                let stop = !finding.starts_with("panic");
                findings.lock().unwrap().push(text.clone());
                // A hung case keeps its thread busy, a runaway one its memory: stop there.
                if stop {
                    Err(TestCaseError::fail(text))
                } else {
                    Ok(())
                }
            }
        }
    });
    let _ = std::fs::remove_file(&current);
    let (exits, slowest, peak) = *tally.lock().unwrap();
    let findings = findings.into_inner().unwrap();
    println!(
        "mission fuzz: {} cases (seed {seed}): exit 0: {}, exit 1: {}, exit 2: {}; findings \
         (panic, hang, memory): {}; slowest {:.2} s, largest peak {:.1} MB",
        exits.iter().sum::<usize>() + findings.len(),
        exits[0],
        exits[1],
        exits[2],
        findings.len(),
        slowest.as_secs_f64(),
        peak as f64 / 1e6
    );
    assert!(findings.is_empty(), "{}", findings.join("\n\n"));
    if let Err(e) = result {
        panic!("{e}");
    }
    assert_eq!(exits.iter().sum::<usize>(), cases as usize);
}

#[test]
fn the_unmutated_scenarios_load_and_the_mutations_reach_them() {
    for (i, (name, text)) in SCENARIOS.iter().enumerate() {
        assert!(key_lines(text).len() > 5, "{name}");
        let case = build(i, &[]);
        assert_eq!(case.text, text.lines().collect::<Vec<_>>().join("\n"));
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let sub = std::path::Path::new(name).parent().map(|p| dir.join(p));
        let read = |file: &str| {
            std::fs::read_to_string(sub.clone().unwrap_or_else(|| dir.clone()).join(file))
                .map_err(|e| e.to_string())
        };
        if let Err(e) = load_str_with(text, name, &[], &read) {
            panic!("{name}: {e}");
        }
    }
    // A scaled number is still a number on its line.
    let line = "offset_mm = 35.0              # x0";
    let (range, v) = number_in(line).unwrap();
    assert_eq!(&line[range], "35.0");
    assert!((v - 35.0).abs() < 1e-12);
    let keys = key_lines(SCENARIOS[0].1);
    let numeric = keys
        .iter()
        .position(|(_, i)| number_in(SCENARIOS[0].1.lines().nth(*i).unwrap()).is_some())
        .unwrap();
    let (_, nominal) = number_in(SCENARIOS[0].1.lines().nth(keys[numeric].1).unwrap()).unwrap();
    let c = build(0, &[Mutation::SetScaled(numeric, 0)]);
    assert_eq!(c.overrides.len(), 1);
    let set: f64 = c.overrides[0].value().parse().unwrap();
    assert!(
        (set / (nominal * 1e-300) - 1.0).abs() < 1e-12,
        "{:?}",
        c.overrides[0]
    );
}
