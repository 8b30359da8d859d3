//! The descent's parameters: parachutes, triggers, attachments and model options (SI).

use crate::history::HistoryMode;
use crate::ode;
use crate::parachute::{AddedMass, Inflation, Reefing};
use crate::state::FlightState;

/// Whether the platform's own aerodynamics acts during the descent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PlatformAero {
    /// The mission's aerodynamics (drag, normal force, moment, damping).
    #[default]
    On,
    /// None: the parachutes alone.
    Off,
}

/// How the descent is integrated once the system has settled under fully open canopies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SettledModel {
    /// The first-order slow manifold (quasi-steady terminal descent with the wind-shear lag)
    /// while its expansion parameters stay below 1e-2; the full model otherwise. Same physics
    /// to O(1e-4) or better, far fewer steps (the settled rigid system is stiff for an explicit
    /// integrator).
    #[default]
    QuasiSteady,
    /// The rigid-body model all the way down.
    Full,
}

/// Events of a parachute another trigger can follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChuteEvent {
    /// Deployment (line stretch, start of inflation).
    Deploy,
    /// End of inflation (`open` in a scenario).
    #[serde(rename = "open")]
    FullOpen,
    /// Release.
    Release,
}

/// "After an event of another parachute, plus a delay".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AfterEvent {
    /// Index of the other parachute.
    pub parachute: usize,
    /// Which of its events.
    pub event: ChuteEvent,
    /// Delay after it, s.
    pub delay_s: f64,
}

/// A deployment or release trigger: fires at the first of its conditions that holds
/// ("whichever first"). All `None` means never.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Trigger {
    /// When the altitude falls to this, m.
    pub altitude_m: Option<f64>,
    /// At this time after the phase start, s.
    pub time_s: Option<f64>,
    /// After another parachute's event.
    pub after: Option<AfterEvent>,
    /// When the airspeed falls to this, m/s.
    pub speed_m_s: Option<f64>,
    /// When the dynamic pressure falls to this, Pa.
    pub dynamic_pressure_pa: Option<f64>,
}

impl Trigger {
    /// A trigger that never fires.
    pub fn never() -> Self {
        Self::default()
    }

    /// True when no condition is set.
    pub fn is_never(&self) -> bool {
        self.altitude_m.is_none()
            && self.time_s.is_none()
            && self.after.is_none()
            && self.speed_m_s.is_none()
            && self.dynamic_pressure_pa.is_none()
    }
}

/// Where the riser is attached on the platform.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Attachment {
    /// Distance behind the CG along the axis, m; `None`: at the base
    /// (platform length − CG distance from the nose).
    pub behind_cg_m: Option<f64>,
    /// Offset along the body normal n̂ (the nose axis turned +90°), m.
    pub lateral_m: f64,
}

/// One parachute of the descent, SI.
#[derive(Clone, Debug, PartialEq)]
pub struct ParachuteSpec {
    /// Name (summary keys, history columns).
    pub name: String,
    /// Steady drag area (C_D S)₀, m².
    pub drag_area_m2: f64,
    /// Nominal diameter D₀, m (filling time, default canopy radius).
    pub nominal_diameter_m: f64,
    /// Inflation model.
    pub inflation: Inflation,
    /// Opening-force coefficient C_x for the Pflanz estimate in the summary.
    pub opening_force_coefficient: f64,
    /// Reefed first stage, if any.
    pub reefing: Option<Reefing>,
    /// Added mass of the canopy air.
    pub added_mass: AddedMass,
    /// Riser attachment.
    pub attachment: Attachment,
    /// Deployment trigger.
    pub deploy: Trigger,
    /// Release trigger.
    pub release: Trigger,
}

/// Parameters of the descent phase, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct DescentParams {
    /// Start state when the phase runs first.
    pub initial: Option<FlightState>,
    /// The parachutes (at most [`MAX_PARACHUTES`](super::MAX_PARACHUTES)).
    pub parachutes: Vec<ParachuteSpec>,
    /// Ground (sea) altitude where the phase ends, m.
    pub ground_altitude_m: f64,
    /// Platform aerodynamics on or off.
    pub platform_aero: PlatformAero,
    /// |α| below which the platform counts as settled, rad.
    pub settling_aoa_rad: f64,
    /// Longest descent before the run fails, s.
    pub max_duration_s: f64,
    /// Relative tolerance override.
    pub rtol: Option<f64>,
    /// Absolute tolerance override.
    pub atol: Option<f64>,
    /// Largest step, s.
    pub max_step_s: Option<f64>,
    /// History sampling.
    pub history: HistoryMode,
    /// Model once settled.
    pub settled_model: SettledModel,
    /// Integration method instead of the mission's shared one, except while a canopy inflates
    /// (steps capped at t_f/20: DOPRI5 there). `[integrator] method = "auto"` gives DOP853
    /// ([`crate::scenario::integrator::IntegratorConfig::descent_method`]); `None` uses the
    /// shared method throughout.
    pub integrator_method: Option<ode::Method>,
}

impl Default for DescentParams {
    fn default() -> Self {
        Self {
            initial: None,
            parachutes: Vec::new(),
            ground_altitude_m: 0.0,
            platform_aero: PlatformAero::On,
            settling_aoa_rad: 2f64.to_radians(),
            max_duration_s: 3600.0,
            rtol: None,
            atol: None,
            max_step_s: None,
            history: HistoryMode::EveryStep,
            settled_model: SettledModel::QuasiSteady,
            integrator_method: None,
        }
    }
}
