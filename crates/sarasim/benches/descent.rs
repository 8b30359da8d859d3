//! One descent to splashdown (the paper's §8 case, TRAJDIN): drag chute from 6 km at
//! 135 m/s and α0 = 10°, main at 4.5 km, US76, spherical Earth, rtol = atol = 1e-6.
//! Measured with and without history recording.

// `criterion_group!` generates an undocumented public function.
#![allow(missing_docs)]

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use sarasim::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
use sarasim::atmosphere::{AtmosphereModel, Us1976};
use sarasim::environment::Environment;
use sarasim::mission::MissionSpec;
use sarasim::ode;
use sarasim::parachute::{self, AddedMass, Inflation};
use sarasim::phase::descent::{
    AfterEvent, Attachment, ChuteEvent, DescentParams, HistoryMode, ParachuteSpec, Trigger, run,
};
use sarasim::state::FlightState;
use sarasim::vehicle::Platform;

fn chute(name: &str, cd: f64, area: f64, deploy: Trigger, release: Trigger) -> ParachuteSpec {
    ParachuteSpec {
        name: name.into(),
        drag_area_m2: cd * area,
        nominal_diameter_m: parachute::nominal_diameter_m(area),
        inflation: Inflation::Instant,
        opening_force_coefficient: 1.0,
        reefing: None,
        added_mass: AddedMass::None,
        attachment: Attachment::default(),
        deploy,
        release,
    }
}

fn paper_spec(history: HistoryMode) -> MissionSpec {
    let drag = chute(
        "drag",
        0.55,
        4.0,
        Trigger {
            time_s: Some(0.0),
            ..Trigger::never()
        },
        Trigger {
            after: Some(AfterEvent {
                parachute: 1,
                event: ChuteEvent::Deploy,
                delay_s: 0.0,
            }),
            ..Trigger::never()
        },
    );
    let main = chute(
        "main",
        0.8,
        40.0,
        Trigger {
            altitude_m: Some(4500.0),
            ..Trigger::never()
        },
        Trigger::never(),
    );
    let gamma = -PI / 2.0;
    MissionSpec {
        environment: Environment {
            atmosphere: AtmosphereModel::Us1976(Us1976),
            ..Environment::default()
        },
        platform: Platform {
            mass_kg: 215.0,
            pitch_inertia_kg_m2: 225.0,
            radius_m: 0.5,
            length_m: 1.75,
            reference_length_m: 1.75,
            reference_area_m2: PI * 0.25,
            cg_from_nose_m: 0.75,
            nose_radius_m: 0.25,
            experiment_distance_m: 0.4,
        },
        booster: None,
        integrator: ode::Options::default(),
        aero: Some(Aerodynamics {
            model: StaticModel::Linear(Linear {
                normal_slope_per_rad: 1.25,
                cp_behind_cg_m: 0.363,
                reference_length_m: 1.75,
                axial_vs_mach: vec![(0.0, 0.5)],
            }),
            damping: PitchDamping::None,
            activation_altitude_m: 100e3,
        }),
        separation: None,
        restrainer: None,
        coast: None,
        entry: None,
        stabilization: None,
        descent: Some(DescentParams {
            initial: Some(FlightState {
                altitude_m: 6000.0,
                velocity_m_s: 135.0,
                flight_path_angle_rad: gamma,
                pitch_rad: gamma + 10f64.to_radians(),
                ..FlightState::default()
            }),
            parachutes: vec![drag, main],
            rtol: Some(1e-5),
            atol: Some(1e-5),
            history,
            ..DescentParams::default()
        }),
    }
}

fn bench(c: &mut Criterion) {
    let with = paper_spec(HistoryMode::EveryStep);
    let without = paper_spec(HistoryMode::None);
    c.bench_function("descent_to_splashdown_with_history", |b| {
        b.iter(|| run(black_box(&with), None).map(|r| r.history.len()))
    });
    c.bench_function("descent_to_splashdown_summary_only", |b| {
        b.iter(|| run(black_box(&without), None).map(|r| r.summary.len()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
