//! Flight phases: one module each, a set of equations of motion plus its end events.
//!
//! Every phase is a pure function `run(context, params, start) -> Result<PhaseResult,
//! SimError>` of the parts of the mission it reads ([`PhaseContext`]: environment, vehicle,
//! aerodynamics, integrator settings), its own parameters and the state it starts from (the
//! previous phase's end, or its own initial state: the mission decides which). A phase
//! knows nothing of the mission or of the other phases: what it needs of them is resolved
//! into its parameters when the scenario loads.

pub mod atmospheric;
pub mod coast;
pub mod contact;
pub mod descent;
pub mod entry;
pub(crate) mod extremum;
pub mod microgravity;
pub mod restrainer;
pub mod separation;
pub mod stabilization;

use crate::aero::Aerodynamics;
use crate::dynamics::DynamicsModel;
use crate::environment::Environment;
use crate::history::{History, Summary};
use crate::ode;
pub use crate::phase_name::{PhaseName, UnknownPhase};
use crate::state::FlightState;
use crate::vehicle::{Booster, Platform};

/// What a phase reads besides its own parameters and its start state (rapier's pipelines take
/// exactly the sets they step; so does a phase).
#[derive(Clone, Copy, Debug)]
pub struct PhaseContext<'a> {
    /// Atmosphere, gravity, Earth shape, wind.
    pub environment: &'a Environment,
    /// The equations of motion of the phases that offer a choice (separation's pin-stop
    /// model, restrainer's tether, coast, entry, stabilisation, descent); the others fly
    /// planar.
    pub dynamics: DynamicsModel,
    /// The platform.
    pub platform: &'a Platform,
    /// The booster (separation and restrainer need it).
    pub booster: Option<&'a Booster>,
    /// The platform's aerodynamics (entry, stabilisation, descent).
    pub aero: Option<&'a Aerodynamics>,
    /// Integrator settings.
    pub integrator: &'a ode::Options,
}

/// What one phase produced.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseResult {
    /// Which phase.
    pub phase: PhaseName,
    /// Time history; the first column is `t_s` (mission time).
    pub history: History,
    /// Named scalar results, keys with unit suffixes.
    pub summary: Summary,
    /// State at the end of the phase, the next phase's start.
    pub end: FlightState,
    /// Warnings for the user (e.g. the booster came back close to the platform).
    pub warnings: Vec<String>,
    /// The integrator's work: diagnostics of the numerical method, kept apart from the
    /// physical results in [`PhaseResult::summary`].
    pub solver: SolverStats,
}

/// The integrator's work in one phase (every piece it integrated in, a recorded re-run
/// included).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolverStats {
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
}

impl SolverStats {
    /// As named scalars (`rhs_evaluations`), for the writers' `solver` blocks and columns.
    pub fn to_summary(&self) -> Summary {
        let mut s = Summary::new();
        s.set("rhs_evaluations", self.rhs_evaluations as f64);
        s
    }
}
