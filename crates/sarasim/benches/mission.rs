//! The full SARA mission of `scenarios/sara.toml` (separation → restrainer → coast → entry →
//! stabilization → descent, every history recorded) through `mission::run`, and each phase on
//! its own from the end state of the phase before it (computed once, outside the timing).
//! The scenario is loaded once outside the timing. Before the benchmarks run, the number of
//! right-hand-side evaluations each phase reports (`rhs_evaluations` in its summary) and its
//! history length are printed to stderr.
//! Run briefly: `cargo bench -p sarasim --bench mission -- --warm-up-time 1 --measurement-time 3`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use sarasim::mission;
use std::hint::black_box;

const SCENARIO: &str = include_str!("../../../scenarios/sara.toml");

fn bench_mission(c: &mut Criterion) {
    let spec = match sarasim::scenario::load_str(SCENARIO, "scenarios/sara.toml", &[]) {
        Ok(s) => s.spec,
        Err(e) => panic!("scenarios/sara.toml does not load: {e}"),
    };
    let phases = spec.configured_phases();
    let reference = match mission::run(&spec, &phases) {
        Ok(r) => r,
        Err(e) => panic!("the SARA mission fails: {e}"),
    };
    let mut total = 0.0;
    for r in &reference.phases {
        let n = r.summary.get("rhs_evaluations").unwrap_or(f64::NAN);
        total += n;
        eprintln!(
            "{:>14}: {:>6} RHS evaluations, {:>5} history rows",
            r.phase.to_string(),
            n,
            r.history.len()
        );
    }
    eprintln!("{:>14}: {total:>6} RHS evaluations", "mission");
    if std::env::var_os("SARASIM_BENCH_QUICK").is_some() {
        quick(&spec, &phases, &reference);
        std::process::exit(0);
    }

    c.bench_function("mission_sara_all_phases", |b| {
        b.iter(|| {
            let r = mission::run(black_box(&spec), &phases);
            black_box(r.map(|m| m.phases.len()).unwrap_or(0))
        })
    });
    // each phase from the end state the previous phase handed over in the reference run
    let mut previous = None;
    for r in &reference.phases {
        let phase = r.phase;
        let start = previous;
        c.bench_function(&format!("phase_{phase}"), |b| {
            b.iter(|| {
                let r = mission::run_phase(black_box(&spec), phase, start.as_ref());
                black_box(r.map(|p| p.history.len()).unwrap_or(0))
            })
        });
        previous = Some(r.end);
    }
}

/// `SARASIM_BENCH_QUICK=1`: instead of criterion, time 41 batches of each case and print the
/// minimum and the median per run (the minimum is the robust figure on a loaded machine).
fn quick(
    spec: &mission::MissionSpec,
    phases: &[sarasim::phase::PhaseName],
    reference: &mission::MissionResult,
) {
    let time = |name: &str, f: &dyn Fn() -> usize| {
        let t = std::time::Instant::now();
        let mut k = 0;
        while t.elapsed().as_secs_f64() < 0.05 {
            black_box(f());
            k += 1;
        }
        let mut per_run: Vec<f64> = (0..41)
            .map(|_| {
                let t = std::time::Instant::now();
                for _ in 0..k {
                    black_box(f());
                }
                t.elapsed().as_secs_f64() / k as f64
            })
            .collect();
        per_run.sort_by(f64::total_cmp);
        eprintln!(
            "{name:>28}: min {:>9.1} µs, median {:>9.1} µs",
            per_run[0] * 1e6,
            per_run[20] * 1e6
        );
    };
    time("mission_sara_all_phases", &|| {
        mission::run(black_box(spec), phases).map_or(0, |m| m.phases.len())
    });
    let mut previous = None;
    for r in &reference.phases {
        let phase = r.phase;
        let start = previous;
        time(&format!("phase_{phase}"), &|| {
            mission::run_phase(black_box(spec), phase, start.as_ref())
                .map_or(0, |p| p.history.len())
        });
        previous = Some(r.end);
    }
}

criterion_group!(benches, bench_mission);
criterion_main!(benches);
