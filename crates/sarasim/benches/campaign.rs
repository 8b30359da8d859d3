//! Monte Carlo throughput on scenarios/sara-mc.toml (flown planar, `dynamics.model = "planar"`,
//! except `full_mission_six_dof`, the scenario as shipped): one dispersed run (draw, load the
//! scenario with the drawn overrides, fly) of the full mission and of the descent alone, and the cost
//! of the draw + load by itself (and of a plain `load_str` for comparison), and the full
//! mission flown with its histories (`full_mission_with_histories`, the baseline: what
//! campaigns did before they kept the summaries only). Criterion reports runs per second of ONE thread; a campaign
//! on c cores runs about c times as many (runs are independent; rayon).

// `criterion_group!` generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;
use std::sync::atomic::{AtomicU64, Ordering};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sarasim::campaign::runner::Files;
use sarasim::campaign::{Campaign, CampaignSpec};
use sarasim::phase::PhaseName;
use sarasim::scenario::load_str_with;

const SARA_MC: &str = include_str!("../../../scenarios/sara-mc.toml");
const SARA: &str = include_str!("../../../scenarios/sara.toml");

/// scenarios/ as sara-mc.toml sees it (it extends sara.toml).
fn files() -> Files {
    Files::from_texts(&[("sara.toml", SARA)])
}

/// The campaign of sara-mc.toml over `phases` with `dynamics.model = model` (the scenario flies
/// six_dof; the cases without a suffix fly planar, as the measurements before it did).
fn campaign_of(phases: &[PhaseName], model: &str) -> Campaign {
    let o = match format!("dynamics.model={model}").parse() {
        Ok(o) => o,
        Err(e) => panic!("the {model} override: {e}"),
    };
    Campaign::new(CampaignSpec {
        text: SARA_MC.to_owned(),
        origin: "sara-mc.toml".to_owned(),
        overrides: vec![o],
        phases: phases.to_vec(),
        seed: 1,
        runs: u64::MAX,
        files: files(),
    })
    .expect("sara-mc.toml loads")
}

fn campaign(phases: &[PhaseName]) -> Campaign {
    campaign_of(phases, "planar")
}

fn runs(c: &mut Criterion) {
    let mut g = c.benchmark_group("campaign");
    g.throughput(Throughput::Elements(1));
    g.sample_size(20);
    for (name, phases, model) in [
        ("full_mission", &[][..], "planar"),
        ("full_mission_six_dof", &[][..], "six_dof"),
        ("descent", &[PhaseName::Descent][..], "planar"),
        ("entry", &[PhaseName::Entry][..], "planar"),
    ] {
        let camp = campaign_of(phases, model);
        let next = AtomicU64::new(0);
        g.bench_function(name, |b| {
            b.iter(|| {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let row = camp.run_one(i);
                assert!(row.status.is_ok(), "{:?}", row.status);
                black_box(row)
            })
        });
    }
    // The same draws flown with every history recorded (as `sarasim run` flies them, and as
    // campaigns flew before they kept the summaries only): the baseline of `full_mission`.
    let camp = campaign(&[]);
    let next = AtomicU64::new(0);
    g.bench_function("full_mission_with_histories", |b| {
        b.iter(|| {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let setup = camp.run_setup(i).expect("loads");
            let r = sarasim::mission::run_with(&setup.spec, camp.phases(), &setup.options)
                .expect("flies");
            black_box(sarasim::mission::MissionSummary::of(&r).to_summary())
        })
    });
    // The per-run overhead: draw the values and load the scenario with them (the fast path),
    // against parsing and loading the text from scratch.
    let camp = campaign(&[]);
    let next = AtomicU64::new(0);
    g.bench_function("draw_and_load", |b| {
        b.iter(|| {
            let i = next.fetch_add(1, Ordering::Relaxed);
            black_box(camp.run_setup(i).expect("loads"))
        })
    });
    let files = files();
    let read = |name: &str| files.read(name);
    let planar: sarasim::scenario::Override = match "dynamics.model=planar".parse() {
        Ok(o) => o,
        Err(e) => panic!("the planar override: {e}"),
    };
    g.bench_function("load_str", |b| {
        b.iter(|| {
            black_box(
                load_str_with(
                    SARA_MC,
                    "sara-mc.toml",
                    std::slice::from_ref(&planar),
                    &read,
                )
                .expect("loads"),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, runs);
criterion_main!(benches);
