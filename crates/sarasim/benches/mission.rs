//! The whole SARA mission of `scenarios/sara.toml` on one core: separation → restrainer →
//! coast → entry → stabilization → descent, every history recorded, as `sarasim run` calls it
//! (`mission::run_with`). Also each phase alone from its chained start state, to show what
//! dominates, and (printed once) the right-hand-side evaluations of every phase.
//!
//! Run briefly: `cargo bench -p sarasim --bench mission -- --warm-up-time 1 --measurement-time 3`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use sarasim::mission::{self, MissionResult};
use sarasim::phase::{PhaseName, restrainer, separation};
use std::hint::black_box;

const SCENARIO: &str = include_str!("../../../scenarios/sara.toml");

/// RHS evaluations per phase: the summary key where the phase reports it, else the phase's
/// `simulate` outcome (separation and restrainer keep their summary keys fixed).
fn rhs_evaluations(spec: &mission::MissionSpec, r: &MissionResult) -> Vec<(PhaseName, f64)> {
    let mut out = Vec::new();
    let mut previous: Option<sarasim::FlightState> = None;
    for p in &r.phases {
        let n = match p.phase {
            PhaseName::Separation => spec.separation.as_ref().and_then(|params| {
                let start = previous.or(params.initial)?;
                let model = separation::Model::new(spec, params, &start).ok()?;
                separation::simulate(
                    &model,
                    params,
                    &start,
                    separation::Integrator::Adaptive(spec.integrator),
                    true,
                )
                .ok()
                .map(|o| o.rhs_evaluations as f64)
            }),
            PhaseName::Restrainer => spec.restrainer.as_ref().and_then(|params| {
                let (model, y0, trajectory, mated) =
                    restrainer::setup(spec, params, previous.as_ref()).ok()?;
                restrainer::simulate(
                    &model,
                    params,
                    &spec.integrator,
                    y0,
                    trajectory.time_s,
                    mated,
                    spec.platform.experiment_distance_m,
                )
                .ok()
                .map(|o| o.rhs_evaluations as f64)
            }),
            _ => p.summary.get("rhs_evaluations"),
        };
        out.push((p.phase, n.unwrap_or(f64::NAN)));
        previous = Some(p.end);
    }
    out
}

fn bench_mission(c: &mut Criterion) {
    let scenario = match sarasim::scenario::load_str(SCENARIO, "scenarios/sara.toml", &[]) {
        Ok(s) => s,
        Err(e) => panic!("scenarios/sara.toml does not load: {e}"),
    };
    let spec = &scenario.spec;
    let phases = spec.configured_phases();
    let result = match mission::run_with(spec, &phases, &scenario.mission) {
        Ok(r) => r,
        Err(e) => panic!("the SARA mission fails: {e}"),
    };
    let mut total = 0.0;
    for (phase, n) in rhs_evaluations(spec, &result) {
        let rows = result.phase(phase).map_or(0, |p| p.history.len());
        eprintln!("{phase:>14}: {n:>7} RHS evaluations, {rows:>6} history rows");
        total += n;
    }
    eprintln!("{:>14}: {total:>7} RHS evaluations", "mission");

    c.bench_function("sara_mission_all_phases", |b| {
        b.iter(|| {
            let r = mission::run_with(black_box(spec), &phases, &scenario.mission);
            black_box(r.map(|m| m.phases.len()).unwrap_or(0))
        })
    });
    // The same mission with looser shared tolerances (rtol = atol = 1e-6 instead of 1e-9) and
    // 0.1 s entry/stabilisation histories: what the cost is made of, not a recommendation.
    let loose_overrides: Vec<sarasim::scenario::Override> = [
        "integrator.rtol=1e-6",
        "integrator.atol=1e-6",
        "entry.output_interval_s=0.1",
        "stabilization.output_interval_s=0.1",
    ]
    .iter()
    .filter_map(|s| s.parse().ok())
    .collect();
    if let Ok(loose) =
        sarasim::scenario::load_str(SCENARIO, "scenarios/sara.toml", &loose_overrides)
    {
        c.bench_function("sara_mission_rtol_1e-6_history_0.1s", |b| {
            b.iter(|| {
                let r = mission::run_with(black_box(&loose.spec), &phases, &loose.mission);
                black_box(r.map(|m| m.phases.len()).unwrap_or(0))
            })
        });
    }
    let mut group = c.benchmark_group("sara_phase");
    let mut start: Option<sarasim::FlightState> = None;
    for p in &result.phases {
        let from = start;
        group.bench_function(p.phase.as_str(), |b| {
            b.iter(|| {
                let r = mission::run_phase(black_box(spec), p.phase, from.as_ref());
                black_box(r.map(|r| r.history.len()).unwrap_or(0))
            })
        });
        start = Some(p.end);
    }
    group.finish();
}

criterion_group!(benches, bench_mission);
criterion_main!(benches);
