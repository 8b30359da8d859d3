//! One ENTRY + STAB run of `scenarios/sara.toml` flown planar (96 km → 50 km → 6 km, US76, linear
//! aerodynamics, default 0.02 s history), as a full mission call: integration, the
//! energy-amplitude and envelope bookkeeping in the observer, and the history.
//! Run briefly: `cargo bench -p sarasim --bench entry -- --warm-up-time 1 --measurement-time 3`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use sarasim::mission;
use sarasim::phase::PhaseName;
use std::hint::black_box;

const SCENARIO: &str = include_str!("../../../scenarios/sara.toml");

fn bench_entry(c: &mut Criterion) {
    // planar, as the measurements before sara.toml flew six_dof
    let planar = match "dynamics.model=planar".parse() {
        Ok(o) => o,
        Err(e) => panic!("the planar override: {e}"),
    };
    let spec = match sarasim::scenario::load_str(SCENARIO, "scenarios/sara.toml", &[planar]) {
        Ok(s) => s.spec,
        Err(e) => panic!("scenarios/sara.toml does not load: {e}"),
    };
    let phases = [PhaseName::Entry, PhaseName::Stabilization];
    c.bench_function("entry_plus_stabilization_sara", |b| {
        b.iter(|| {
            let r = mission::run(black_box(&spec), &phases);
            black_box(r.map(|m| m.phases.len()).unwrap_or(0))
        })
    });
}

criterion_group!(benches, bench_entry);
criterion_main!(benches);
