//! Simulation errors: what failed, in which phase, at what time and state.

use std::fmt;

use crate::ode::OdeError;
use crate::phase_name::PhaseName;
use crate::state::FlightState;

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
    #[error(
        "{phase} phase at t = {time_s} s: {text} (state: {state})",
        text = InPhase(.reason, .phase)
    )]
    Model {
        /// The phase.
        phase: PhaseName,
        /// Phase or mission time of the failure, s.
        time_s: f64,
        /// What went wrong.
        reason: ModelFailure,
        /// The state at the failure.
        state: FailureState,
    },
}

/// Why a phase's model failed ([`SimError::Model`]), with the numbers the message names.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ModelFailure {
    /// The phase needs the booster's mass properties and the scenario has no `[booster]`.
    NoBooster,
    /// The restrainer's start state carries no booster (the separation did not run before it
    /// and there is no `[restrainer.initial]`).
    NoBoosterInStart,
    /// The separation has no spring.
    NoSprings,
    /// A body's inertia tensor is not physical (the separation in three dimensions).
    Inertia {
        /// Which body ("platform" or "booster").
        body: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// The separation's initial skew x0 is outside [0, 2R].
    OffsetOutOfRange {
        /// x0, m.
        offset_m: f64,
        /// 2R, m.
        max_m: f64,
    },
    /// The separation did not end within its time budget.
    SeparationUnfinished {
        /// `separation.max_duration_s`, s.
        max_duration_s: f64,
    },
    /// More contact changes than the separation's event loop allows.
    TooManyContactChanges {
        /// The limit.
        limit: usize,
    },
    /// More cord regime changes or contact events than the restrainer's event loop allows.
    TooManyRegimeChanges {
        /// The limit.
        limit: usize,
        /// The name of the last event ("none" when there was none).
        last_event: &'static str,
    },
    /// A corner of one body went into the other by more than the contact resolves.
    UnresolvedContact {
        /// The platform's corner went into the booster (otherwise the booster's into the
        /// platform).
        platform_corner: bool,
        /// How deep, m (positive).
        depth_m: f64,
    },
    /// A contact would need a step cap below the integrator's smallest step.
    ContactStepBelowMinimum,
    /// The cord's re-tautening would need a step cap below the integrator's smallest step.
    RetautStepBelowMinimum,
    /// The platform and the booster came to rest against each other (resting contact is not
    /// modelled).
    RestingContact {
        /// Impacts in a row slower than `speed_m_s`.
        impacts: usize,
        /// The resting speed, m/s.
        speed_m_s: f64,
    },
    /// The coast did not come back to the entry interface within its time budget.
    NoEntryInterface {
        /// The interface altitude, m.
        entry_altitude_m: f64,
        /// `coast.max_duration_s`, s.
        max_duration_s: f64,
    },
    /// The entry or stabilisation phase has no aerodynamics (`[aero]`).
    NoAerodynamics,
    /// The entry or stabilisation phase starts at or below its end altitude.
    StartBelowEnd {
        /// Start altitude, m.
        start_altitude_m: f64,
        /// End altitude, m.
        end_altitude_m: f64,
    },
    /// The platform's inertia tensor is not one of a rigid body (the six-degree-of-freedom
    /// model).
    InvalidInertia {
        /// Why, as a sentence.
        why: &'static str,
    },
    /// A Mach number outside the grid of an aerodynamic table with the `error` policy.
    MachOutOfRange {
        /// The Mach number asked for.
        mach: f64,
        /// Smallest Mach number of the grid.
        min: f64,
        /// Largest Mach number of the grid.
        max: f64,
    },
    /// The stabilisation's analytic envelope lacks an input.
    EnvelopeInputMissing {
        /// The envelope form (`Allen`, `Paper`).
        form: &'static str,
        /// The missing key under `stabilization.envelope`.
        key: &'static str,
    },
    /// More parachutes than the descent's fixed-size arrays hold.
    TooManyParachutes {
        /// The most the descent takes.
        max: usize,
    },
    /// The descent starts at or below the ground.
    StartBelowGround {
        /// Start altitude, m.
        start_altitude_m: f64,
        /// Ground altitude, m.
        ground_altitude_m: f64,
    },
    /// No splashdown within the descent's time budget.
    NoSplashdown {
        /// `descent.max_duration_s`, s.
        max_duration_s: f64,
    },
    /// The descent's configuration changed more often than its event loop allows.
    TriggerLoop,
}

/// A [`ModelFailure`]'s message in its phase.
struct InPhase<'a>(&'a ModelFailure, &'a PhaseName);

impl fmt::Display for InPhase<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let phase = *self.1;
        match *self.0 {
            ModelFailure::NoBooster if phase == PhaseName::Separation => {
                f.write_str("separation needs the booster's mass properties ([booster])")
            }
            ModelFailure::NoBooster => {
                write!(
                    f,
                    "the {phase} needs the booster's mass properties ([booster])"
                )
            }
            ModelFailure::NoAerodynamics => write!(
                f,
                "the {phase} phase needs the platform's aerodynamics: add an [aero] section"
            ),
            ref other => write!(f, "{other}"),
        }
    }
}

impl fmt::Display for ModelFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NoBooster => {
                f.write_str("the phase needs the booster's mass properties ([booster])")
            }
            Self::NoBoosterInStart => f.write_str(
                "the start state carries no booster: run the separation first, or give \
                 [restrainer.initial]",
            ),
            Self::NoSprings => f.write_str("separation needs at least one spring"),
            Self::Inertia { body, reason } => {
                write!(f, "the {body}'s inertia tensor is not physical: {reason}")
            }
            Self::OffsetOutOfRange { offset_m, max_m } => {
                write!(f, "offset x0 = {offset_m} m must be in [0, 2R = {max_m} m]")
            }
            Self::SeparationUnfinished { max_duration_s } => write!(
                f,
                "the separation did not end within separation.max_duration_s = {max_duration_s} s"
            ),
            Self::TooManyContactChanges { limit } => {
                write!(f, "more than {limit} contact changes")
            }
            Self::TooManyRegimeChanges { limit, last_event } => write!(
                f,
                "more than {limit} cord regime changes or contact events (the last: {last_event})"
            ),
            Self::UnresolvedContact {
                platform_corner,
                depth_m,
            } => {
                let (who, other) = if platform_corner {
                    ("platform", "booster")
                } else {
                    ("booster", "platform")
                };
                write!(
                    f,
                    "a corner of the {who} went {:.3} mm into the {other}: a contact between the \
                     bodies that the restrainer could not resolve (the phase stops rather than \
                     fly one body through the other)",
                    depth_m * 1e3
                )
            }
            Self::ContactStepBelowMinimum => f.write_str(
                "a contact between the bodies cannot be resolved (step cap below h_min)",
            ),
            Self::RetautStepBelowMinimum => {
                f.write_str("the cord's re-tautening cannot be resolved (step cap below h_min)")
            }
            Self::RestingContact { impacts, speed_m_s } => write!(
                f,
                "the platform and the booster came to rest against each other ({impacts} \
                 impacts slower than {speed_m_s} m/s in a row): resting contact is not modelled"
            ),
            Self::NoEntryInterface {
                entry_altitude_m,
                max_duration_s,
            } => write!(
                f,
                "the platform did not come back to the entry interface ({:.1} km) within \
                 coast.max_duration_s = {max_duration_s} s",
                entry_altitude_m / 1e3
            ),
            Self::NoAerodynamics => {
                f.write_str("the phase needs the platform's aerodynamics: add an [aero] section")
            }
            Self::StartBelowEnd {
                start_altitude_m,
                end_altitude_m,
            } => write!(
                f,
                "the start altitude {start_altitude_m:.1} m is not above the end altitude \
                 {end_altitude_m:.1} m"
            ),
            Self::InvalidInertia { why } => write!(f, "the platform's inertia tensor: {why}"),
            Self::MachOutOfRange { mach, min, max } => write!(
                f,
                "Mach {mach} is outside the aerodynamic table's range [{min}, {max}] \
                 (mach_policy = \"error\")"
            ),
            Self::EnvelopeInputMissing { form, key } => write!(
                f,
                "the {form} envelope needs stabilization.envelope.{key} (or an [entry.initial] \
                 state)"
            ),
            Self::TooManyParachutes { max } => write!(f, "at most {max} parachutes"),
            Self::StartBelowGround {
                start_altitude_m,
                ground_altitude_m,
            } => write!(
                f,
                "start altitude {start_altitude_m} m is not above the ground altitude \
                 {ground_altitude_m} m"
            ),
            Self::NoSplashdown { max_duration_s } => {
                write!(
                    f,
                    "no splashdown within max_duration_s = {max_duration_s} s"
                )
            }
            Self::TriggerLoop => f.write_str("too many configuration changes (trigger loop?)"),
        }
    }
}

/// The state a [`SimError::Model`] names.
#[derive(Clone, Debug, PartialEq)]
pub enum FailureState {
    /// None known (the phase could not set its state up).
    None,
    /// The flight state (the hand-over state of the phases), boxed: it is the largest by far.
    Flight(Box<FlightState>),
    /// A phase's integration state vector (the two-body phases), in its layout's order.
    Vector(Vec<f64>),
}

impl FailureState {
    /// [`FailureState::Flight`] of `s`.
    pub fn flight(s: FlightState) -> Self {
        Self::Flight(Box::new(s))
    }
}

impl fmt::Display for FailureState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::None => Ok(()),
            Self::Flight(s) => write!(f, "{s}"),
            Self::Vector(y) => write!(f, "{y:?}"),
        }
    }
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
            SimError::Model { state, .. } => Some(state.to_string()),
            SimError::WorkBudget { state, .. } => Some(state.clone()),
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
            reason: ModelFailure::NoBooster,
            state: FailureState::Vector(vec![1.0, 0.5]),
        };
        assert_eq!(model.time_s(), Some(3.0));
        assert_eq!(model.state().as_deref(), Some("[1.0, 0.5]"));
        // the message names the phase once, in its own words, with the typed reason's numbers
        let at = |phase, reason| SimError::Model {
            phase,
            time_s: 0.0,
            reason,
            state: FailureState::None,
        };
        assert_eq!(
            at(PhaseName::Separation, ModelFailure::NoBooster).to_string(),
            "separation phase at t = 0 s: separation needs the booster's mass properties \
             ([booster]) (state: )"
        );
        assert_eq!(
            at(PhaseName::Restrainer, ModelFailure::NoBooster).to_string(),
            "restrainer phase at t = 0 s: the restrainer needs the booster's mass properties \
             ([booster]) (state: )"
        );
        let deep = ModelFailure::UnresolvedContact {
            platform_corner: false,
            depth_m: 2.5e-3,
        };
        assert!(
            at(PhaseName::Restrainer, deep)
                .to_string()
                .contains("a corner of the booster went 2.500 mm into the platform"),
        );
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
