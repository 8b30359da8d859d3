//! Separation benchmarks: one SEPAR run (the paper's SARA values, x0 = 35 mm, pin-stop model,
//! history recorded) and the Fig 3 sweep, x0 = 0..60 mm in 2 mm steps (31 runs, library loop),
//! for both models.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use sarasim::environment::Environment;
use sarasim::mission::{MissionSpec, PhaseSpec};
use sarasim::ode;
use sarasim::phase::separation::{self, SeparationModel, SeparationParams};
use sarasim::state::FlightState;
use sarasim::vehicle::{Booster, Platform};

fn spec(model: SeparationModel, offset_m: f64) -> MissionSpec {
    MissionSpec {
        dynamics: sarasim::dynamics::DynamicsModel::Planar,
        environment: Environment::default(),
        site: None,
        platform: Platform {
            mass_kg: 215.0,
            pitch_inertia_kg_m2: 225.0,
            radius_m: 0.5,
            length_m: 1.75,
            reference_length_m: 1.75,
            reference_area_m2: std::f64::consts::PI * 0.25,
            cg_from_nose_m: 0.875,
            nose_radius_m: 0.5,
            experiment_distance_m: 0.4,
            roll_inertia_kg_m2: 26.875,
            inertia_products_kg_m2: [0.0; 3],
            cg_offset_m: [0.0; 2],
        },
        booster: Some(Booster {
            mass_kg: 178.5,
            pitch_inertia_kg_m2: 51.75,
            roll_inertia_kg_m2: 22.3125,
            radius_m: 0.5,
            length_m: 1.65,
            cg_from_front_m: 0.825,
        }),
        integrator: ode::Options::default(),
        aero: None,
        phases: vec![PhaseSpec::Separation(SeparationParams {
            model,
            offset_m,
            ..SeparationParams::default()
        })],
    }
}

fn stack() -> FlightState {
    FlightState {
        altitude_m: 125e3,
        velocity_m_s: 1544.5,
        flight_path_angle_rad: 80f64.to_radians(),
        pitch_rad: 80f64.to_radians(),
        ..FlightState::default()
    }
}

fn benches(c: &mut Criterion) {
    let start = stack();
    let one = spec(SeparationModel::PinStop, 0.035);
    c.bench_function("separation_pin_stop_x0_35mm", |b| {
        let params = one.separation().expect("separation");
        b.iter(|| {
            separation::run(&black_box(&one).context(), params, &start).map(|r| r.summary.len())
        })
    });
    for model in [SeparationModel::PinStop, SeparationModel::Paper] {
        let specs: Vec<MissionSpec> = (0..=30).map(|i| spec(model, 2e-3 * i as f64)).collect();
        c.bench_function(&format!("separation_sweep_31_{model:?}"), |b| {
            b.iter(|| {
                let mut best = 0.0f64;
                for s in &specs {
                    let s = black_box(s);
                    let params = s.separation().expect("separation");
                    if let Ok(r) = separation::run(&s.context(), params, &start) {
                        best = best.max(r.end.pitch_rate_rad_s.abs());
                    }
                }
                best
            })
        });
    }
}

criterion_group!(separation_benches, benches);
criterion_main!(separation_benches);
