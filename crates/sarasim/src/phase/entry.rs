//! The entry phase.

use crate::error::SimError;
use crate::mission::MissionSpec;
use crate::phase::PhaseResult;
use crate::state::FlightState;

/// Parameters of the entry phase, SI units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EntryParams {}

/// Runs the entry phase from `start` (the previous phase's end state), or from the initial
/// state of its own parameters when `start` is `None`.
pub fn run(_spec: &MissionSpec, _start: Option<&FlightState>) -> Result<PhaseResult, SimError> {
    Err(SimError::NotConfigured {
        phase: crate::phase::PhaseName::Entry,
    })
}
