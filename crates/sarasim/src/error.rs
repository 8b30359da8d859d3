//! Simulation errors: what failed, in which phase, at what time and state.

use crate::ode::OdeError;
use crate::phase_name::PhaseName;

/// A simulation failure. The CLI maps it to exit code 1.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The integrator failed (step-size underflow, non-finite derivative, too many steps).
    #[error("{phase} phase: {source}")]
    Integration {
        /// The phase that was running.
        phase: PhaseName,
        /// The integrator's error, with time and state.
        #[source]
        source: OdeError,
    },
    /// The phase used up its work budget (`integrator.max_rhs_evaluations` right-hand-side
    /// evaluations) before it ended: the motion is far busier than a capsule's.
    #[error(
        "{phase} phase: work budget of {budget} right-hand-side evaluations used up at t = \
         {time_s} s before the phase ended; likely cause: {hint} (state: {state})"
    )]
    WorkBudget {
        /// The phase.
        phase: PhaseName,
        /// Mission time reached, s.
        time_s: f64,
        /// The phase's budget.
        budget: usize,
        /// What probably made the phase this busy, naming the scenario keys to check.
        hint: String,
        /// The state reached, formatted.
        state: String,
    },
    /// The phase has no start state: the phase before it does not run, and the scenario gives
    /// no initial state for it. An input error: the mission's `start_sources` finds it
    /// before anything runs.
    #[error(
        "{phase} phase: no start state: the phase before it does not run and the scenario has no \
         `{phase}.initial` table (add one, or run the phases before it too)"
    )]
    NoStartState {
        /// The phase.
        phase: PhaseName,
    },
    /// The scenario does not configure the phase.
    #[error("{phase} phase: the scenario has no [{phase}] section")]
    NotConfigured {
        /// The phase.
        phase: PhaseName,
    },
    /// A model failure that is not the integrator's (e.g. a table lookup out of range with the
    /// `error` policy, an end condition that cannot be reached).
    #[error("{phase} phase at t = {time_s} s: {message} (state: {state})")]
    Model {
        /// The phase.
        phase: PhaseName,
        /// Phase or mission time of the failure, s.
        time_s: f64,
        /// What went wrong.
        message: String,
        /// The state at the failure, formatted.
        state: String,
    },
}

impl SimError {
    /// The phase that failed.
    pub fn phase(&self) -> PhaseName {
        match self {
            SimError::Integration { phase, .. }
            | SimError::WorkBudget { phase, .. }
            | SimError::NoStartState { phase }
            | SimError::NotConfigured { phase }
            | SimError::Model { phase, .. } => *phase,
        }
    }

    /// The time of the failure, s (phase or mission time, as the phase's history counts it),
    /// when the failure happened during the integration or inside a model; `None` when the
    /// phase could not start.
    pub fn time_s(&self) -> Option<f64> {
        match self {
            SimError::Integration { source, .. } => source.time_s(),
            SimError::Model { time_s, .. } | SimError::WorkBudget { time_s, .. } => Some(*time_s),
            SimError::NoStartState { .. } | SimError::NotConfigured { .. } => None,
        }
    }

    /// The state at the failure, as the message prints it (the integrator's state vector, or
    /// the model's formatted state); `None` when the phase could not start.
    pub fn state(&self) -> Option<String> {
        match self {
            SimError::Integration { source, .. } => source.state().map(|s| format!("{s:?}")),
            SimError::Model { state, .. } | SimError::WorkBudget { state, .. } => {
                Some(state.clone())
            }
            SimError::NoStartState { .. } | SimError::NotConfigured { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_and_state_come_from_the_integrator_or_the_model_and_are_none_before_a_start() {
        let ode = SimError::Integration {
            phase: PhaseName::Coast,
            source: OdeError::TooManySteps {
                t: 12.5,
                steps: 3,
                state: vec![1.0, 2.0],
            },
        };
        assert_eq!(ode.time_s(), Some(12.5));
        assert_eq!(ode.state().as_deref(), Some("[1.0, 2.0]"));
        let model = SimError::Model {
            phase: PhaseName::Restrainer,
            time_s: 3.0,
            message: "no booster".into(),
            state: "h = 1 m".into(),
        };
        assert_eq!(model.time_s(), Some(3.0));
        assert_eq!(model.state().as_deref(), Some("h = 1 m"));
        let none = SimError::NoStartState {
            phase: PhaseName::Entry,
        };
        assert_eq!((none.time_s(), none.state()), (None, None));
        let bad_input = SimError::Integration {
            phase: PhaseName::Entry,
            source: OdeError::InvalidInput("rtol".into()),
        };
        assert_eq!(bad_input.time_s(), None);
    }
}
