//! One descent to splashdown: the paper's §8 case (TRAJDIN) exactly as
//! `sarasim run scenarios/sara.toml --phase descent` runs it, from the scenario's
//! `[descent.initial]` deployment state (6 km, 135 m/s, α0 = 10°; drag chute from 6 km, main
//! at 4.5 km; US76, spherical Earth, DOP853 at rtol = atol = 5e-5), flown planar
//! (`dynamics.model = "planar"`; the scenario flies six_dof). Measured with the summary only, with
//! every step recorded, and with the `--set` variants users switch to (Knacke inflation, a
//! power-law wind, canopy added mass). The scenario is loaded outside the timing; each case's
//! right-hand-side evaluation count is printed first.
//!
//! `SARASIM_BENCH_QUICK=1` prints min/median of 41 batches instead of running criterion.
//! `SARASIM_BENCH_RUNS=n` (with an optional `SARASIM_BENCH_CASE=name`) runs each case n times
//! untimed, for instruction counts: `valgrind --tool=callgrind target/release/deps/descent-*`.
//! `SARASIM_BENCH_SET='key=value;key=value'` adds `--set` overrides to every case (experiments).
//! Run briefly: `cargo bench -p sarasim --bench descent -- --warm-up-time 1 --measurement-time 3`.

// `criterion_group!` generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use sarasim::mission::{self, MissionSpec};
use sarasim::phase::PhaseName;
use sarasim::scenario::Override;

const SCENARIO: &str = include_str!("../../../scenarios/sara.toml");

fn spec(sets: &[&str]) -> MissionSpec {
    // Experiments: `SARASIM_BENCH_SET='a=1;b=2'` adds overrides to every case.
    let extra = std::env::var("SARASIM_BENCH_SET").unwrap_or_default();
    // planar, as the measurements before sara.toml flew six_dof (a case may say otherwise)
    let overrides: Vec<Override> = std::iter::once("dynamics.model=planar")
        .chain(sets.iter().copied())
        .chain(extra.split(';').filter(|s| !s.trim().is_empty()))
        .map(|s| match s.parse() {
            Ok(o) => o,
            Err(e) => panic!("bad override {s}: {e}"),
        })
        .collect();
    match sarasim::scenario::load_str(SCENARIO, "scenarios/sara.toml", &overrides) {
        Ok(s) => s.spec,
        Err(e) => panic!("scenarios/sara.toml does not load with {sets:?}: {e}"),
    }
}

fn cases() -> Vec<(&'static str, MissionSpec)> {
    vec![
        (
            "descent_paper_case_summary_only",
            spec(&["descent.history=\"none\""]),
        ),
        ("descent_paper_case_every_step", spec(&[])),
        (
            "descent_knacke_wind_added_mass",
            spec(&[
                "descent.history=\"none\"",
                "descent.parachutes[0].inflation=\"knacke\"",
                "descent.parachutes[1].inflation=\"knacke\"",
                "descent.added_mass=\"rocketpy\"",
                "environment.wind={ model = \"power_law\", reference_speed_m_s = 8, reference_height_m = 10, direction_deg = 30 }",
            ]),
        ),
    ]
}

fn run(spec: &MissionSpec) -> usize {
    mission::run_phase(spec, PhaseName::Descent, None).map_or(0, |r| r.history.len())
}

fn bench(c: &mut Criterion) {
    let cases = cases();
    for (name, spec) in &cases {
        match mission::run_phase(spec, PhaseName::Descent, None) {
            Ok(r) => eprintln!(
                "{name:>32}: {:>6} RHS evaluations, {:>5} history rows",
                r.summary.get("rhs_evaluations").unwrap_or(f64::NAN),
                r.history.len()
            ),
            Err(e) => panic!("{name}: the descent fails: {e}"),
        }
    }
    if let Some(runs) = std::env::var("SARASIM_BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
    {
        let only = std::env::var("SARASIM_BENCH_CASE").ok();
        for (name, spec) in &cases {
            if only.as_deref().is_none_or(|o| o == *name) {
                for _ in 0..runs {
                    black_box(run(black_box(spec)));
                }
            }
        }
        std::process::exit(0);
    }
    if std::env::var_os("SARASIM_BENCH_QUICK").is_some() {
        for (name, spec) in &cases {
            quick(name, spec);
        }
        std::process::exit(0);
    }
    for (name, spec) in &cases {
        c.bench_function(name, |b| b.iter(|| run(black_box(spec))));
    }
}

/// Times 41 batches of ~50 ms and prints the minimum and median per run.
fn quick(name: &str, spec: &MissionSpec) {
    let t = std::time::Instant::now();
    let mut k = 0;
    while t.elapsed().as_secs_f64() < 0.05 {
        black_box(run(black_box(spec)));
        k += 1;
    }
    let mut per_run: Vec<f64> = (0..41)
        .map(|_| {
            let t = std::time::Instant::now();
            for _ in 0..k {
                black_box(run(black_box(spec)));
            }
            t.elapsed().as_secs_f64() / k as f64
        })
        .collect();
    per_run.sort_by(f64::total_cmp);
    eprintln!(
        "{name:>32}: min {:>9.1} µs, median {:>9.1} µs",
        per_run[0] * 1e6,
        per_run[20] * 1e6
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
