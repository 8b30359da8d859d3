//! The separation's parameters (springs, model, durations) and the integrator it runs with.

use crate::history::HistoryMode;
use crate::ode;
use crate::phase::coast;
use crate::state::FlightState;

/// Default number of springs N (the paper: 12).
pub const DEFAULT_SPRING_COUNT: usize = 12;
/// Default maximum spring force F_max, N (the paper: 410 N).
pub const DEFAULT_SPRING_FORCE_N: f64 = 410.0;
/// Default maximum spring compression x_max, m (the paper: 27 mm).
pub const DEFAULT_COMPRESSION_M: f64 = 0.027;
/// Default pin stroke x_m, m (the paper: 25 mm).
pub const DEFAULT_STROKE_M: f64 = 0.025;
/// Default longest separation before the phase fails, s.
pub const DEFAULT_MAX_DURATION_S: f64 = 30.0;
/// Default history interval, s.
pub const DEFAULT_OUTPUT_INTERVAL_S: f64 = 1e-3;

/// Which separation model runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SeparationModel {
    /// The physical model: exact gap geometry, pins that stop at the stroke, one-sided contact,
    /// re-contact, planar rigid bodies.
    #[default]
    PinStop,
    /// The paper's model: linear springs all the time, constant levers, axial translation only,
    /// ends at relative displacement x_m.
    Paper,
}

/// One spring pusher's dispersion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpringParams {
    /// Factor on F_max (1 nominal).
    pub force_scale: f64,
    /// Delay of its release after the start of the phase, s (0 nominal).
    pub release_delay_s: f64,
    /// Tilt δ of its force's axis from the booster face's normal towards the joint circle's
    /// tangent at the spring (positive towards increasing azimuth), rad (0 nominal; the
    /// separation in three dimensions only: it gives roll).
    pub tilt_rad: f64,
}

impl Default for SpringParams {
    fn default() -> Self {
        Self {
            force_scale: 1.0,
            release_delay_s: 0.0,
            tilt_rad: 0.0,
        }
    }
}

/// Parameters of the separation phase, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct SeparationParams {
    /// Which model.
    pub model: SeparationModel,
    /// Initial offset x0 of the far edge (eq 7, Fig 3), m. α0 = asin(x0 / 2R).
    pub offset_m: f64,
    /// Azimuth ψ of the skew's hinge on the joint circle, from spring 1 towards the body's
    /// +y axis, rad (0: the pitch plane, the planar skew; the separation in three dimensions
    /// only).
    pub skew_azimuth_rad: f64,
    /// Roll rate of the stack at release about the common axis, rad/s: both bodies spin
    /// together at the start (the separation in three dimensions only; default 0).
    pub roll_rate_rad_s: f64,
    /// The springs, in order j = 1..N (spring 1 at the hinge, y_1 = −R).
    pub springs: Vec<SpringParams>,
    /// Maximum (initial) spring force F_max, N.
    pub spring_force_n: f64,
    /// Maximum spring compression x_max, m (force zero at x_j = x_max).
    pub compression_m: f64,
    /// Pin stroke x_m, m (the pin stops at x_j = x_m).
    pub stroke_m: f64,
    /// Radius R of the joint circle, m; `None`: the platform's radius.
    pub joint_radius_m: Option<f64>,
    /// Distance d_p from the platform's CG back to its base (joint) plane, m; `None`: the
    /// platform's length minus its CG distance from the nose.
    pub platform_cg_to_joint_m: Option<f64>,
    /// Distance d_b from the booster's CG forward to its front face, m; `None`: the booster's
    /// [`Booster::cg_from_front_m`](crate::vehicle::Booster). Does not change the separation
    /// dynamics (the booster's forces are along its own axis); it places the bodies.
    pub booster_cg_to_joint_m: Option<f64>,
    /// Longest separation before the phase fails, s.
    pub max_duration_s: f64,
    /// History rows (the scenario's `output_interval_s`: a row every that many seconds).
    pub history: HistoryMode,
    /// The stack's trajectory state at the start when separation runs first
    /// (`[separation.initial]`).
    pub initial: Option<FlightState>,
    /// Drag coefficient of the platform's point-mass trajectory during the phase (the coast's
    /// `drag_coefficient` when the scenario has a coast, set by the scenario; default
    /// [`coast::DEFAULT_DRAG_COEFFICIENT`]).
    pub trajectory_drag_coefficient: f64,
}

impl Default for SeparationParams {
    fn default() -> Self {
        Self {
            model: SeparationModel::default(),
            offset_m: 0.0,
            skew_azimuth_rad: 0.0,
            roll_rate_rad_s: 0.0,
            springs: vec![SpringParams::default(); DEFAULT_SPRING_COUNT],
            spring_force_n: DEFAULT_SPRING_FORCE_N,
            compression_m: DEFAULT_COMPRESSION_M,
            stroke_m: DEFAULT_STROKE_M,
            joint_radius_m: None,
            platform_cg_to_joint_m: None,
            booster_cg_to_joint_m: None,
            max_duration_s: DEFAULT_MAX_DURATION_S,
            history: HistoryMode::Interval(DEFAULT_OUTPUT_INTERVAL_S),
            initial: None,
            trajectory_drag_coefficient: coast::DEFAULT_DRAG_COEFFICIENT,
        }
    }
}

/// The integrator a separation runs with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    /// DOPRI5 with these options (the mission's).
    Adaptive(ode::Options),
    /// Fixed-step RK4 with this step, s (convergence checks; no history).
    Rk4 {
        /// Step, s.
        step_s: f64,
    },
}

impl Integrator {
    /// The integrator for the next segment, `used` evaluations taken from the phase's work
    /// budget ([`ode::Options::with_evaluations_used`]).
    pub(super) fn after(self, used: usize) -> Self {
        match self {
            Integrator::Adaptive(o) => Integrator::Adaptive(o.with_evaluations_used(used)),
            rk4 => rk4,
        }
    }
}
