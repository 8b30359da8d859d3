//! The full SARA mission of `scenarios/sara.toml` (separation → restrainer → coast → entry →
//! stabilization → descent, every history recorded) through `mission::run`, and each phase on
//! its own from the end state of the phase before it (computed once, outside the timing).
//! The scenario is loaded once outside the timing. The cases without a suffix fly it with
//! `dynamics.model = "planar"`: with the scenario's integrator (`method = "auto"`: DOP853 for
//! stabilization, DOPRI5 elsewhere), with DOPRI5 in every phase (suffix `_dopri5`, the
//! baseline) and with DOP853 in every phase (`_dop853`); the suffix `_six_dof` is the scenario
//! as shipped (`dynamics.model = "six_dof"`, the rigid body in three dimensions in every
//! phase), beside the planar mission in the same run; `_six_dof_site` and `_rotating` fly it
//! from the Alcântara site over the spherical and over the rotating WGS84 Earth (whole
//! mission only; `SARASIM_BENCH_SITE_PHASES=1` adds their phases), the rotating Earth's cost
//! beside the sphere's in the same run. Before
//! the benchmarks run, the number of right-hand-side evaluations each phase
//! reports (`rhs_evaluations` in its summary) and its history length are printed to stderr for
//! each, with the largest relative difference of the phase summaries against the baseline.
//! Run briefly: `cargo bench -p sarasim --bench mission -- --warm-up-time 1 --measurement-time 3`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use sarasim::mission;
use sarasim::ode::Method;
use std::hint::black_box;

const SCENARIO: &str = include_str!("../../../scenarios/sara.toml");

fn bench_mission(c: &mut Criterion) {
    // sara.toml flies six_dof; the planar cases say `dynamics.model = "planar"`
    let load_with = |model: &str, extra: &[&str]| {
        let model = format!("dynamics.model={model}");
        let overrides: Vec<sarasim::scenario::Override> = std::iter::once(model.as_str())
            .chain(extra.iter().copied())
            .map(|s| match s.parse() {
                Ok(o) => o,
                Err(e) => panic!("the override {s}: {e}"),
            })
            .collect();
        match sarasim::scenario::load_str(SCENARIO, "scenarios/sara.toml", &overrides) {
            Ok(s) => s.spec,
            Err(e) => panic!("scenarios/sara.toml with {model} {extra:?} does not load: {e}"),
        }
    };
    let load = |model: &str| load_with(model, &[]);
    let spec = load("planar");
    let phases = spec.configured_phases();
    // one method in every phase: what `integrator.method = "dopri5"` / `"dop853"` give
    let everywhere = |method| {
        let mut s = spec.clone();
        s.integrator.method = method;
        if let Some(st) = s.stabilization_mut() {
            st.integrator_method = None;
        }
        s
    };
    let (spec5, spec853) = (everywhere(Method::Dopri5), everywhere(Method::Dop853));
    // the scenario as shipped, `dynamics.model = "six_dof"`: its cost beside the planar
    // mission's, in the same run
    let six_dof = load("six_dof");
    // six_dof from the Alcântara site (sara-alcantara-rotating.toml's) over the spherical Earth
    // and over the rotating WGS84 Earth with J2: the cost of the rotating Earth, in the same run
    const SITE: [&str; 3] = [
        "environment.site.latitude_deg=-2.339444",
        "environment.site.longitude_deg=-44.4175",
        "environment.site.heading_deg=45",
    ];
    let site = load_with("six_dof", &SITE);
    let rotating = {
        let mut sets = SITE.to_vec();
        sets.push("environment.earth=\"wgs84_rotating\"");
        load_with("six_dof", &sets)
    };
    let cases = [
        ("", &spec),
        ("_dopri5", &spec5),
        ("_dop853", &spec853),
        ("_six_dof", &six_dof),
        ("_six_dof_site", &site),
        ("_rotating", &rotating),
    ];
    let labels = [
        "planar, auto (the scenario's integrator)",
        "Dopri5 everywhere",
        "Dop853 everywhere",
        "six_dof (auto)",
        "six_dof at the Alcântara site, spherical Earth",
        "six_dof at the Alcântara site, rotating WGS84 Earth",
    ];
    let references: Vec<mission::MissionResult> = cases
        .iter()
        .map(|(suffix, spec)| match mission::run(spec, &phases) {
            Ok(r) => r,
            Err(e) => panic!("the SARA mission{suffix} fails: {e}"),
        })
        .collect();
    for (label, reference) in labels.iter().zip(&references) {
        eprintln!("{label}:");
        let mut total = 0.0;
        for r in &reference.phases {
            let n = r.solver.rhs_evaluations as f64;
            total += n;
            eprintln!(
                "{:>14}: {:>6} RHS evaluations, {:>5} history rows",
                r.phase.to_string(),
                n,
                r.history.len()
            );
        }
        eprintln!("{:>14}: {total:>6} RHS evaluations", "mission");
    }
    eprintln!("auto vs DOPRI5 everywhere:");
    compare_summaries(&references[1], &references[0]);
    eprintln!("DOP853 everywhere vs DOPRI5 everywhere:");
    compare_summaries(&references[1], &references[2]);
    eprintln!("six_dof vs planar (auto):");
    compare_summaries(&references[0], &references[3]);
    eprintln!("rotating vs spherical (six_dof at the site):");
    compare_summaries(&references[4], &references[5]);
    if std::env::var_os("SARASIM_BENCH_QUICK").is_some() {
        for ((suffix, spec), reference) in cases.iter().zip(&references) {
            quick(spec, &phases, reference, suffix);
        }
        std::process::exit(0);
    }

    for ((suffix, spec), reference) in cases.iter().zip(&references) {
        c.bench_function(&format!("mission_sara_all_phases{suffix}"), |b| {
            b.iter(|| {
                let r = mission::run(black_box(spec), &phases);
                black_box(r.map(|m| m.phases.len()).unwrap_or(0))
            })
        });
        // each phase from the end state the previous phase handed over in the reference run
        // (the site cases: the whole mission only, unless SARASIM_BENCH_SITE_PHASES is set)
        if std::env::var_os("SARASIM_BENCH_SITE_PHASES").is_none()
            && (suffix.starts_with("_six_dof_site") || suffix.starts_with("_rotating"))
        {
            continue;
        }
        let mut previous = None;
        for r in &reference.phases {
            let phase = r.phase;
            let start = previous;
            c.bench_function(&format!("phase_{phase}{suffix}"), |b| {
                b.iter(|| {
                    let r = mission::run_phase(black_box(spec), phase, start.as_ref());
                    black_box(r.map(|p| p.history.len()).unwrap_or(0))
                })
            });
            previous = Some(r.end);
        }
    }
}

/// Prints, per phase, the largest relative differences |a − b| / max(|a|, |b|) between the
/// summary scalars of the two runs (`rhs_evaluations` excluded; NaN in both counts as equal).
fn compare_summaries(a: &mission::MissionResult, b: &mission::MissionResult) {
    eprintln!("summary differences (largest relative, per phase):");
    for (pa, pb) in a.phases.iter().zip(&b.phases) {
        let mut diffs: Vec<(f64, &str, f64, f64)> = pa
            .summary
            .entries()
            .iter()
            .filter(|e| e.key != "rhs_evaluations")
            .filter_map(|e| {
                let x = e.value;
                let y = pb.summary.get(&e.key)?;
                let rel = if x.is_nan() && y.is_nan() || x.to_bits() == y.to_bits() {
                    0.0
                } else if x.is_nan() || y.is_nan() {
                    f64::INFINITY
                } else {
                    (x - y).abs() / x.abs().max(y.abs())
                };
                Some((rel, e.key.as_str(), x, y))
            })
            .collect();
        diffs.sort_by(|p, q| q.0.total_cmp(&p.0));
        let shown: Vec<String> = diffs
            .iter()
            .take(3)
            .map(|(rel, key, x, y)| format!("{key} {rel:.1e} ({x:.9e} vs {y:.9e})"))
            .collect();
        eprintln!(
            "{:>14}: {} scalars; {}",
            pa.phase.to_string(),
            diffs.len(),
            shown.join("; ")
        );
    }
}

/// `SARASIM_BENCH_QUICK=1`: instead of criterion, time 41 batches of each case and print the
/// minimum and the median per run (the minimum is the robust figure on a loaded machine).
fn quick(
    spec: &mission::MissionSpec,
    phases: &[sarasim::phase::PhaseName],
    reference: &mission::MissionResult,
    suffix: &str,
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
    time(&format!("mission_sara_all_phases{suffix}"), &|| {
        mission::run(black_box(spec), phases).map_or(0, |m| m.phases.len())
    });
    let mut previous = None;
    for r in &reference.phases {
        let phase = r.phase;
        let start = previous;
        time(&format!("phase_{phase}{suffix}"), &|| {
            mission::run_phase(black_box(spec), phase, start.as_ref())
                .map_or(0, |p| p.history.len())
        });
        previous = Some(r.end);
    }
}

criterion_group!(benches, bench_mission);
criterion_main!(benches);
