//! The restrainer's parameters: the cord, the model, the start state when it runs first.

use crate::phase::coast;
use crate::phase::contact::{self};
use crate::state::FlightState;

/// Default cord tearing force F_R, N (the paper: 10 N).
pub const DEFAULT_FORCE_N: f64 = 10.0;
/// Default tear length l_R, m (the paper: 10 m).
pub const DEFAULT_TEAR_LENGTH_M: f64 = 10.0;
/// Default elastic stiffness of the cord, N/m (not in the paper: F_R / k = 2 mm of stretch at
/// 10 N; the results barely depend on it as long as F_R / k ≪ l_R).
pub const DEFAULT_STIFFNESS_N_M: f64 = 5000.0;
/// Default longest restrainer phase, s.
pub const DEFAULT_MAX_DURATION_S: f64 = 60.0;
/// Default history interval, s.
pub const DEFAULT_OUTPUT_INTERVAL_S: f64 = 0.02;

/// Which restrainer model runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RestrainerModel {
    /// Eqs 10-11 as the paper writes them.
    Paper,
    /// The physical cord (default).
    #[default]
    Tether,
}

/// The relative state of platform and booster when the restrainer runs first
/// (`[restrainer.initial]`), in the separation frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RelativeInitial {
    /// Platform displacement along x since the bodies were mated, m.
    pub x_p_m: f64,
    /// Booster displacement along x since mated, m (negative: aft).
    pub x_b_m: f64,
    /// Platform velocity along x, m/s.
    pub v_p_m_s: f64,
    /// Booster velocity along x, m/s (negative: aft).
    pub v_b_m_s: f64,
    /// Platform attitude from x, rad.
    pub alpha_p_rad: f64,
    /// Booster attitude from x, rad.
    pub alpha_b_rad: f64,
    /// Platform pitch rate, rad/s.
    pub omega_p_rad_s: f64,
    /// Booster pitch rate, rad/s.
    pub omega_b_rad_s: f64,
    /// Axial distance of the CGs when mated, m; `None`: d_p + d_b, the platform's base on the
    /// booster's front face.
    pub mated_cg_distance_m: Option<f64>,
}

/// `[restrainer.initial]`: the platform's trajectory state and the relative state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RestrainerInitial {
    /// The platform's trajectory state.
    pub trajectory: FlightState,
    /// Relative state of the bodies.
    pub relative: RelativeInitial,
}

/// Parameters of the restrainer phase, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct RestrainerParams {
    /// Which model.
    pub model: RestrainerModel,
    /// Tearing force F_R, N.
    pub force_n: f64,
    /// Tear length l_R, m.
    pub tear_length_m: f64,
    /// Tether: elastic stiffness k, N/m.
    pub stiffness_n_m: f64,
    /// Tether: free length L_0 before tearing, m; `None`: |AB| at the start (taut, no tension).
    pub free_length_m: Option<f64>,
    /// Tether: A in platform body coordinates from its CG (along the axis, across), m; `None`:
    /// the centre of the platform's base (joint) plane.
    pub platform_attachment_m: Option<[f64; 2]>,
    /// Tether: B in booster body coordinates from its CG, m; `None`: the centre of the booster's
    /// front face.
    pub booster_attachment_m: Option<[f64; 2]>,
    /// Tether: coefficient of restitution e of a platform-booster impact
    /// ([`contact`]).
    pub restitution: f64,
    /// Longest phase, s.
    pub max_duration_s: f64,
    /// History sampling interval, s.
    pub output_interval_s: f64,
    /// Whether the history rows are written (default true). The phase's summary does not read
    /// them: false keeps only the first row (the phase's start, which the mission summary
    /// reads) and flies the same phase to the same summaries, as a campaign does.
    pub record_history: bool,
    /// Start state when the restrainer runs first.
    pub initial: Option<RestrainerInitial>,
    /// Axial distance from the platform's CG back to the joint plane, m, when the separation
    /// gives one (its `platform_cg_to_joint_m`, set by the scenario; default: the platform's
    /// base, `length_m − cg_from_nose_m`).
    pub platform_cg_to_joint_m: Option<f64>,
    /// Axial distance from the booster's CG forward to the joint plane, m, when the separation
    /// gives one (default: the booster's `cg_from_front_m`).
    pub booster_cg_to_joint_m: Option<f64>,
    /// Drag coefficient of the platform's point-mass trajectory during the phase (the coast's
    /// `drag_coefficient` when the scenario has a coast, set by the scenario; default
    /// [`coast::DEFAULT_DRAG_COEFFICIENT`]).
    pub trajectory_drag_coefficient: f64,
}

impl Default for RestrainerParams {
    fn default() -> Self {
        Self {
            model: RestrainerModel::default(),
            force_n: DEFAULT_FORCE_N,
            tear_length_m: DEFAULT_TEAR_LENGTH_M,
            stiffness_n_m: DEFAULT_STIFFNESS_N_M,
            free_length_m: None,
            platform_attachment_m: None,
            booster_attachment_m: None,
            restitution: contact::DEFAULT_RESTITUTION,
            max_duration_s: DEFAULT_MAX_DURATION_S,
            output_interval_s: DEFAULT_OUTPUT_INTERVAL_S,
            record_history: true,
            initial: None,
            platform_cg_to_joint_m: None,
            booster_cg_to_joint_m: None,
            trajectory_drag_coefficient: coast::DEFAULT_DRAG_COEFFICIENT,
        }
    }
}
