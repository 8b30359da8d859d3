//! The descent test cases' shared set-up: platform, aerodynamics, atmospheres, canopies, runs.

#![allow(unused_imports)]

pub use std::f64::consts::PI;

pub use sarasim::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
pub use sarasim::atmosphere::{Atmosphere, AtmosphereModel, Exponential, Us1976};
pub use sarasim::environment::Environment;
pub use sarasim::gravity::{EarthShape, Gravity};
pub use sarasim::history::HistoryMode;
pub use sarasim::mission::{MissionSpec, PhaseSpec};
pub use sarasim::ode;
pub use sarasim::parachute::{self, AddedMass, FillingLaw, Inflation, PflanzInput};
pub use sarasim::phase::PhaseResult;
pub use sarasim::phase::descent::{
    AfterEvent, Attachment, ChuteEvent, DescentParams, ParachuteSpec, PlatformAero, SettledModel,
    Trigger,
};
pub use sarasim::state::FlightState;
pub use sarasim::vehicle::Platform;
pub use sarasim::wind::Wind;

pub const G: f64 = 9.80665;

pub fn platform() -> Platform {
    Platform {
        mass_kg: 215.0,
        pitch_inertia_kg_m2: 225.0,
        radius_m: 0.5,
        length_m: 1.75,
        reference_length_m: 1.75,
        reference_area_m2: PI * 0.25,
        cg_from_nose_m: 0.75,
        nose_radius_m: 0.25,
        experiment_distance_m: 0.4,
        roll_inertia_kg_m2: 26.875,
        inertia_products_kg_m2: [0.0; 3],
        cg_offset_m: [0.0; 2],
    }
}

/// The paper's linear aerodynamics with subsonic C_A0 = 0.5 (docs/references.md §1).
pub fn paper_aero() -> Aerodynamics {
    Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: 1.25,
            cp_behind_cg_m: 0.363,
            reference_length_m: 1.75,
            axial_vs_mach: vec![(0.0, 0.5)],
        }),
        damping: PitchDamping::None,
        activation_altitude_m: 100e3,
    }
}

pub fn constant_density(rho: f64) -> AtmosphereModel {
    AtmosphereModel::Exponential(Exponential::new(rho, 0.0, 0.0).with_temperature_k(288.15))
}

pub fn spec(
    atmosphere: AtmosphereModel,
    gravity: Gravity,
    shape: EarthShape,
    wind: Wind,
) -> MissionSpec {
    MissionSpec {
        dynamics: sarasim::dynamics::DynamicsModel::Planar,
        site: None,
        environment: Environment {
            atmosphere,
            gravity,
            shape,
            wind,
            ..Environment::default()
        },
        platform: platform(),
        booster: None,
        integrator: ode::Options {
            rtol: 1e-9,
            atol: 1e-9,
            ..ode::Options::default()
        },
        aero: Some(paper_aero()),
        phases: Vec::new(),
    }
}

pub fn chute(name: &str, cd: f64, area: f64, deploy: Trigger) -> ParachuteSpec {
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
        release: Trigger::never(),
    }
}

pub fn at_time(t: f64) -> Trigger {
    Trigger {
        time_s: Some(t),
        ..Trigger::never()
    }
}

pub fn state(h: f64, v: f64, gamma_deg: f64, aoa_deg: f64) -> FlightState {
    let g = gamma_deg.to_radians();
    FlightState {
        altitude_m: h,
        velocity_m_s: v,
        flight_path_angle_rad: g,
        pitch_rad: g + aoa_deg.to_radians(),
        ..FlightState::default()
    }
}

pub fn params(initial: FlightState, chutes: Vec<ParachuteSpec>) -> DescentParams {
    DescentParams {
        initial: Some(initial),
        parachutes: chutes,
        ..DescentParams::default()
    }
}

pub fn run_descent(mut s: MissionSpec, p: DescentParams) -> PhaseResult {
    s.set_phase(PhaseSpec::Descent(p));
    sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Descent, None).expect("descent runs")
}

pub fn col(r: &PhaseResult, name: &str) -> Vec<f64> {
    r.history.column(name).expect(name)
}

/// The paper's two parachutes: drag chute from the phase start, main at 4.5 km, drag chute cut
/// when the main deploys.
pub fn paper_chutes() -> Vec<ParachuteSpec> {
    let mut drag = chute("drag", 0.55, 4.0, at_time(0.0));
    drag.release = Trigger {
        after: Some(AfterEvent {
            parachute: 1,
            event: ChuteEvent::Deploy,
            delay_s: 0.0,
        }),
        ..Trigger::never()
    };
    let main = chute(
        "main",
        0.8,
        40.0,
        Trigger {
            altitude_m: Some(4500.0),
            ..Trigger::never()
        },
    );
    vec![drag, main]
}

/// The paper's case (§8, Fig 10): scenarios/sara.toml.
pub const SARA: &str = include_str!("../../../../scenarios/sara.toml");

pub fn sara(overrides: &[(&str, &str)]) -> PhaseResult {
    let o: Vec<_> = overrides
        .iter()
        .map(|(k, v)| sarasim::scenario::Override::new(k, v).expect("override"))
        .collect();
    let sc = sarasim::scenario::load_str(SARA, "scenarios/sara.toml", &o).expect("sara.toml loads");
    sarasim::mission::run_phase(&sc.spec, sarasim::phase::PhaseName::Descent, None)
        .expect("descent runs")
}
