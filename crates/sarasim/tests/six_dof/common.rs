//! The SARA scenario's entry and stabilisation, flown planar or six_dof.

#![allow(dead_code)]

pub use sarasim::dynamics::DynamicsModel;
pub use sarasim::history::History;
pub use sarasim::mission::{self, MissionSpec};
pub use sarasim::phase::{PhaseName, PhaseResult};
pub use sarasim::scenario::{Override, Scenario};
pub use sarasim::state::FlightState;

/// The bundled scenario with `sets` applied (KEY=VALUE, as `--set`).
pub fn sara(sets: &[&str]) -> Scenario {
    let text = include_str!("../../../../scenarios/sara.toml");
    let overrides: Vec<Override> = sets
        .iter()
        .map(|s| s.parse().unwrap_or_else(|e| panic!("{s}: {e}")))
        .collect();
    sarasim::scenario::load_str(text, "scenarios/sara.toml", &overrides)
        .unwrap_or_else(|e| panic!("sara.toml loads: {e}"))
}

/// `spec` flown over `phases` with the model `model`.
pub fn fly(spec: &MissionSpec, model: DynamicsModel, phases: &[PhaseName]) -> Vec<PhaseResult> {
    let mut spec = spec.clone();
    spec.dynamics = model;
    mission::run(&spec, phases)
        .unwrap_or_else(|e| panic!("{phases:?} in {model:?}: {e}"))
        .phases
}

/// One phase from `start` with the model `model`.
pub fn fly_from(
    spec: &MissionSpec,
    model: DynamicsModel,
    phase: PhaseName,
    start: &FlightState,
) -> PhaseResult {
    let mut spec = spec.clone();
    spec.dynamics = model;
    mission::run_phase(&spec, phase, Some(start))
        .unwrap_or_else(|e| panic!("{phase} in {model:?}: {e}"))
}

pub fn column(h: &History, name: &str) -> Vec<f64> {
    h.column(name)
        .unwrap_or_else(|| panic!("history has no column {name}"))
}

/// |a − b| / max(|a|, |b|, floor).
pub fn relative(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(floor)
}
