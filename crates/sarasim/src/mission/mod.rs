//! The mission: the typed, SI specification of a flight, and the runner that chains the phases,
//! handing each one's end state to the next.

pub mod requirements;

pub use requirements::Requirements;

use crate::environment::Environment;
use crate::error::SimError;
use crate::ode;
use crate::phase::{self, PhaseName, PhaseResult};
use crate::state::FlightState;
use crate::vehicle::{Booster, Platform};

/// Everything a mission needs, in SI units: built from a scenario file by
/// [`crate::scenario`], or directly in code.
#[derive(Clone, Debug, PartialEq)]
pub struct MissionSpec {
    /// Atmosphere, gravity, Earth shape, wind.
    pub environment: Environment,
    /// The platform.
    pub platform: Platform,
    /// The booster (needed by separation and restrainer).
    pub booster: Option<Booster>,
    /// Integrator settings shared by every phase.
    pub integrator: ode::Options,
    /// The platform's aerodynamics (entry, stabilisation, descent).
    pub aero: Option<crate::aero::Aerodynamics>,
    /// Separation parameters, when the scenario has that phase.
    pub separation: Option<phase::separation::SeparationParams>,
    /// Restrainer parameters.
    pub restrainer: Option<phase::restrainer::RestrainerParams>,
    /// Coast parameters.
    pub coast: Option<phase::coast::CoastParams>,
    /// Entry parameters.
    pub entry: Option<phase::entry::EntryParams>,
    /// Stabilisation parameters.
    pub stabilization: Option<phase::stabilization::StabilizationParams>,
    /// Descent parameters.
    pub descent: Option<phase::descent::DescentParams>,
}

impl MissionSpec {
    /// True when the scenario configures `phase`.
    pub fn has_phase(&self, phase: PhaseName) -> bool {
        match phase {
            PhaseName::Separation => self.separation.is_some(),
            PhaseName::Restrainer => self.restrainer.is_some(),
            PhaseName::Coast => self.coast.is_some(),
            PhaseName::Entry => self.entry.is_some(),
            PhaseName::Stabilization => self.stabilization.is_some(),
            PhaseName::Descent => self.descent.is_some(),
        }
    }

    /// The configured phases, in flight order.
    pub fn configured_phases(&self) -> Vec<PhaseName> {
        PhaseName::ALL
            .into_iter()
            .filter(|p| self.has_phase(*p))
            .collect()
    }
}

/// Runs one phase.
pub fn run_phase(
    spec: &MissionSpec,
    phase: PhaseName,
    start: Option<&FlightState>,
) -> Result<PhaseResult, SimError> {
    match phase {
        PhaseName::Separation => phase::separation::run(spec, start),
        PhaseName::Restrainer => phase::restrainer::run(spec, start),
        PhaseName::Coast => phase::coast::run(spec, start),
        PhaseName::Entry => phase::entry::run(spec, start),
        PhaseName::Stabilization => phase::stabilization::run(spec, start),
        PhaseName::Descent => phase::descent::run(spec, start),
    }
}

/// The results of the phases that ran, in flight order.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct MissionResult {
    /// One result per phase that ran.
    pub phases: Vec<PhaseResult>,
}

impl MissionResult {
    /// The result of `phase`, if it ran.
    pub fn phase(&self, phase: PhaseName) -> Option<&PhaseResult> {
        self.phases.iter().find(|p| p.phase == phase)
    }
}

/// Runs `phases` (sorted into flight order, duplicates dropped). A phase starts from the end
/// state of the phase before it when that one ran and is the previous phase the scenario
/// configures (so a scenario without a restrainer chains separation → coast); otherwise it
/// starts from its own initial state.
pub fn run(spec: &MissionSpec, phases: &[PhaseName]) -> Result<MissionResult, SimError> {
    let mut order: Vec<PhaseName> = phases.to_vec();
    order.sort();
    order.dedup();
    let configured = spec.configured_phases();
    let mut result = MissionResult::default();
    for phase in order {
        let previous_configured = configured.iter().rev().find(|p| **p < phase).copied();
        let start = result
            .phases
            .last()
            .filter(|r| Some(r.phase) == previous_configured)
            .map(|r| r.end);
        let r = run_phase(spec, phase, start.as_ref())?;
        result.phases.push(r);
    }
    Ok(result)
}
