//! The restrainer: a tear cord between platform and booster that de-spins the platform after
//! separation (the paper's RESTR, section 4, eqs 10-11).
//!
//! Frame, signs and the platform's trajectory are those of [`separation`](crate::phase::separation): a free-falling
//! frame with x along the separation axis, attitudes positive nose-up from x, the platform's
//! CG trajectory integrated alongside with the cord force on it.
//!
//! # Models
//! - [`RestrainerModel::Paper`]: eq 10 with the equal and opposite force on the booster,
//!   m_p ẍ_p = −F_R, m_b ẍ_b = +F_R, and eq 11 as a restoring torque,
//!   J_p ω̇_p = −F_R l_R sin α_p (the paper writes +F_R l_R sin α_p; with α_p and ω_p of the same
//!   sign in its own numbers, the torque that "reduces the platform rotation" must oppose α_p).
//!   The booster's rotation is not in the paper's equations: ω_b stays constant. The cord acts
//!   while it tears: while the relative separation increases and the torn length
//!   (relative displacement since the start) is below l_R. The phase ends when the torn length
//!   reaches l_R (release) or the relative velocity reaches zero (the cord has absorbed the
//!   opening motion before being used up: warning).
//! - [`RestrainerModel::Tether`]: the physical cord, attached at A on the platform and B on the
//!   booster (body-fixed points), of free length L_f = L_0 + l_t (l_t the torn length, a state).
//!   With L = |B − A| and extension e = L − L_f, the tension is elastic-perfectly-plastic:
//!   0 when slack (e ≤ 0), k e while elastic (0 < k e < F_R), F_R while tearing (then
//!   dl_t/dt = dL/dt, so e stays at F_R/k); tearing stops (elastic unloading) when dL/dt falls
//!   to zero, and the cord is released when l_t reaches l_R (the phase ends there). The tension
//!   acts along AB on both rigid bodies (planar, 3 degrees of freedom each) at A and B, with
//!   their torques about each CG. Regime changes are integrator events that stop and restart
//!   the integration, so no step crosses a kink. The phase also ends (with a warning) after
//!   `max_duration_s` without release.
//!
//! The torque of the tether comes from the lever of A about the platform's CG (d_A sin of the
//! angle between the platform axis and the cord) — not from the cord length l_R as in eq 11;
//! `docs/models.md` discusses the difference.
//!
//! Units: SI, radians.

use crate::dynamics::point_mass::PointMass;
use crate::dynamics::two_body::{self, TwoBodies, idx as body, rotate, torque};
use crate::error::SimError;
use crate::history::{History, Summary};
use crate::ode::{self, Direction, Event, EventAction, Output, Termination};
use crate::phase::coast;
use crate::phase::contact::{self, Contact, Outline, PAIRS};
use crate::phase::microgravity;
use crate::phase::{PhaseContext, PhaseName, PhaseResult, SolverStats};
use crate::state::{BoosterState, FlightState, wrapped_deg};

/// Number of state components: the two bodies' [`two_body::N`] ([`two_body::idx`] layout),
/// the torn length, 4 for the platform's trajectory.
pub const N: usize = two_body::N + 5;

/// Index of the state components beyond the rigid-body ones.
pub mod idx {
    /// Torn length l_t, m.
    pub const TORN: usize = 12;
    /// Platform trajectory: downrange, m.
    pub const TX: usize = 13;
    /// Platform trajectory: altitude, m.
    pub const TH: usize = 14;
    /// Platform trajectory: horizontal velocity, m/s.
    pub const TU: usize = 15;
    /// Platform trajectory: vertical velocity, m/s.
    pub const TW: usize = 16;
}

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
/// Longest step while the bodies are within reach of each other, s: at the relative speeds
/// here (below 1 m/s) a corner moves at most a centimetre a step, so that a contact is not
/// stepped over (the closest-approach events catch the rest).
const NEAR_STEP_S: f64 = 0.01;
/// Most regime changes before the phase fails.
const MAX_SEGMENTS: usize = 100_000;
/// Below this cord rate (m/s) a segment is taken to start at a maximum of the extension (the
/// rates here are ~1e-2 m/s; the state is accurate to ~1e-9).
const PEAK_RATE_FLOOR_M_S: f64 = 1e-9;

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
            initial: None,
            platform_cg_to_joint_m: None,
            booster_cg_to_joint_m: None,
            trajectory_drag_coefficient: coast::DEFAULT_DRAG_COEFFICIENT,
        }
    }
}

/// State of the cord.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Regime {
    /// No tension.
    Slack,
    /// Tension k e.
    Elastic,
    /// Tension F_R, the cord tears.
    Tearing,
    /// Torn through (l_t = l_R): no cord any more; the bodies fly free until out of reach.
    Released,
}

/// Column names of the restrainer history.
///
/// The first eight are the platform's trajectory and attitude under the names every phase uses
/// (angles wrapped to (−180°, 180°]); `platform_tilt_deg` and `booster_tilt_deg` are the
/// bodies' angles α_p, α_b from the stack's axis before separation (eqs 10-11).
pub const HISTORY_COLUMNS: [&str; 17] = [
    "t_s",
    "altitude_m",
    "downrange_m",
    "velocity_m_s",
    "flight_path_deg",
    "pitch_deg",
    "aoa_deg",
    "pitch_rate_rad_s",
    "platform_tilt_deg",
    "booster_tilt_deg",
    "booster_pitch_rate_rad_s",
    "distance_m",
    "relative_velocity_m_s",
    "tension_n",
    "torn_length_m",
    "g_m",
    "g_residual",
];

/// The restrainer dynamics with its parameters resolved.
#[derive(Clone, Copy, Debug)]
pub struct Model<'a> {
    /// Which model.
    pub kind: RestrainerModel,
    /// Platform mass, kg.
    pub m_p: f64,
    /// Platform pitch inertia, kg m².
    pub j_p: f64,
    /// Booster mass, kg.
    pub m_b: f64,
    /// Booster pitch inertia, kg m².
    pub j_b: f64,
    /// F_R, N.
    pub force_n: f64,
    /// l_R, m.
    pub tear_length_m: f64,
    /// k, N/m.
    pub stiffness_n_m: f64,
    /// L_0, m.
    pub free_length_m: f64,
    /// A in platform body coordinates, m.
    pub attach_p: (f64, f64),
    /// B in booster body coordinates, m.
    pub attach_b: (f64, f64),
    /// Platform trajectory.
    pub trajectory: PointMass<'a>,
    /// Angle of x above the local horizontal at the start, rad.
    pub beta0: f64,
    /// Downrange at the start, m.
    pub x0_downrange_m: f64,
    /// Contact between the bodies (tether model).
    pub contact: Contact,
}

/// Loads of the cord on the bodies.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loads {
    /// Force on the platform (the booster gets the opposite), frame components, N.
    pub force_p: (f64, f64),
    /// Torque on the platform, N m.
    pub torque_p: f64,
    /// Torque on the booster, N m.
    pub torque_b: f64,
    /// Cord tension (paper model: F_R), N.
    pub tension_n: f64,
    /// Rate of the torn length, m/s.
    pub torn_rate_m_s: f64,
}

impl<'a> Model<'a> {
    /// Points A, B (inertial), their offsets from the CGs, |AB| and the unit vector A → B.
    #[allow(clippy::type_complexity)]
    fn cord(&self, y: &[f64; N]) -> ((f64, f64), (f64, f64), f64, (f64, f64)) {
        let ra = rotate(self.attach_p.0, self.attach_p.1, y[body::AP]);
        let rb = rotate(self.attach_b.0, self.attach_b.1, y[body::AB]);
        let d = (
            y[body::XB] + rb.0 - y[body::XP] - ra.0,
            y[body::YB] + rb.1 - y[body::YP] - ra.1,
        );
        // a plain root: cord lengths are far from overflow, and hypot costs several times more
        let l = (d.0 * d.0 + d.1 * d.1).sqrt();
        let n = if l > 0.0 {
            (d.0 / l, d.1 / l)
        } else {
            (-1.0, 0.0)
        };
        (ra, rb, l, n)
    }

    /// |AB|, m.
    pub fn cord_distance(&self, y: &[f64; N]) -> f64 {
        self.cord(y).2
    }

    /// d|AB|/dt, m/s.
    pub fn cord_rate(&self, y: &[f64; N]) -> f64 {
        let (ra, rb, _, n) = self.cord(y);
        let va = (
            y[body::VXP] + y[body::WP] * ra.1,
            y[body::VYP] - y[body::WP] * ra.0,
        );
        let vb = (
            y[body::VXB] + y[body::WB] * rb.1,
            y[body::VYB] - y[body::WB] * rb.0,
        );
        (vb.0 - va.0) * n.0 + (vb.1 - va.1) * n.1
    }

    /// Extension e = |AB| − (L_0 + l_t), m.
    pub fn extension(&self, y: &[f64; N]) -> f64 {
        self.cord_distance(y) - (self.free_length_m + y[idx::TORN])
    }

    /// Relative velocity along x (platform minus booster), m/s.
    pub fn relative_velocity(y: &[f64; N]) -> f64 {
        y[body::VXP] - y[body::VXB]
    }

    /// The cord's loads in `regime` (paper model: `Tearing` means the cord acts).
    pub fn loads(&self, regime: Regime, y: &[f64; N]) -> Loads {
        match self.kind {
            RestrainerModel::Paper => {
                if regime != Regime::Tearing {
                    return Loads::default();
                }
                Loads {
                    force_p: (-self.force_n, 0.0),
                    torque_p: -self.force_n * self.tear_length_m * y[body::AP].sin(),
                    torque_b: 0.0,
                    tension_n: self.force_n,
                    torn_rate_m_s: Self::relative_velocity(y),
                }
            }
            // a slack cord pulls on nothing: skip its geometry (the loads are all zero)
            RestrainerModel::Tether if matches!(regime, Regime::Slack | Regime::Released) => {
                Loads::default()
            }
            RestrainerModel::Tether => {
                let (ra, rb, l, n) = self.cord(y);
                let tension = match regime {
                    Regime::Slack | Regime::Released => 0.0,
                    Regime::Elastic => self.stiffness_n_m * (l - self.free_length_m - y[idx::TORN]),
                    Regime::Tearing => self.force_n,
                };
                let fp = (tension * n.0, tension * n.1);
                Loads {
                    force_p: fp,
                    torque_p: torque(fp, ra),
                    torque_b: torque((-fp.0, -fp.1), rb),
                    tension_n: tension,
                    torn_rate_m_s: if regime == Regime::Tearing {
                        self.cord_rate(y)
                    } else {
                        0.0
                    },
                }
            }
        }
    }

    /// Angle of x above the local horizontal, rad.
    pub fn axis_angle(&self, y: &[f64; N]) -> f64 {
        self.beta0
            - (self.trajectory.horizon_turn_rad(y[idx::TX])
                - self.trajectory.horizon_turn_rad(self.x0_downrange_m))
    }

    /// dy/dt in `regime`.
    pub fn derivatives(&self, regime: Regime, y: &[f64; N], dy: &mut [f64; N]) {
        let l = self.loads(regime, y);
        let bodies = self.bodies();
        bodies.rigid_derivatives(y, l.force_p, l.torque_p, l.torque_b, dy);
        dy[idx::TORN] = l.torn_rate_m_s;
        let extra = bodies.platform_accel_local(l.force_p, self.axis_angle(y));
        self.trajectory
            .derivatives(&y[idx::TX..], extra, &mut dy[idx::TX..]);
    }

    /// Kinetic energy of the bodies in the frame, J.
    pub fn kinetic_energy(&self, y: &[f64; N]) -> f64 {
        self.bodies().kinetic_energy(y)
    }

    /// Linear momentum (x, y), kg m/s.
    pub fn momentum(&self, y: &[f64; N]) -> (f64, f64) {
        self.bodies().momentum(y)
    }

    /// Angular momentum about the frame origin, positive nose-up, kg m²/s.
    pub fn angular_momentum(&self, y: &[f64; N]) -> f64 {
        self.bodies().angular_momentum(y)
    }

    /// The two bodies' masses and inertias (the bookkeeping is the separation's: same layout).
    fn bodies(&self) -> TwoBodies {
        TwoBodies {
            m_p: self.m_p,
            m_b: self.m_b,
            j_p: self.j_p,
            j_b: self.j_b,
        }
    }
}

/// Why the restrainer phase ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EndReason {
    /// The cord was torn through (and, for the tether, the bodies were out of reach).
    Release,
    /// The cord stopped tearing with the bodies no longer opening (the paper's model).
    Stall,
    /// `max_duration_s` passed first.
    MaxDuration,
}

/// What a restrainer run produced, beyond the phase result.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Start time, s.
    pub t0: f64,
    /// Start state.
    pub y0: [f64; N],
    /// End time, s.
    pub t_end: f64,
    /// End state.
    pub y_end: [f64; N],
    /// Why it ended.
    pub end_reason: EndReason,
    /// Smallest |ω_p| met (samples and events), rad/s.
    pub omega_p_min_rad_s: f64,
    /// Work done by the cord tearing, ∫ F_R dl_t, J.
    pub tear_work_j: f64,
    /// Right-hand-side evaluations over all segments.
    pub rhs_evaluations: usize,
    /// Mated CG distance used for `separation_distance_m`, m.
    pub mated_cg_distance_m: f64,
    /// When the cord was torn through (mission time), s.
    pub release_time_s: Option<f64>,
    /// The impacts between the bodies, in time order.
    pub impacts: Vec<contact::Impact>,
    /// The smallest penetration of a corner into the other body met at the samples and
    /// events, m (negative: the outlines overlapped by that much).
    pub min_depth_m: f64,
    /// History.
    pub history: History,
}

/// Sets up the model and the initial state.
pub fn setup<'a>(
    ctx: &PhaseContext<'a>,
    params: &RestrainerParams,
    start: Option<&FlightState>,
) -> Result<(Model<'a>, [f64; N], FlightState, f64), SimError> {
    let phase = PhaseName::Restrainer;
    let booster = ctx.booster.ok_or(SimError::Model {
        phase,
        time_s: start.map_or(0.0, |s| s.time_s),
        message: "the restrainer needs the booster's mass properties ([booster])".to_owned(),
        state: String::new(),
    })?;
    let p = ctx.platform;
    let d_p = params
        .platform_cg_to_joint_m
        .unwrap_or(p.length_m - p.cg_from_nose_m);
    let d_b = params
        .booster_cg_to_joint_m
        .unwrap_or(booster.cg_from_front_m);
    let attach_p = params.platform_attachment_m.unwrap_or([-d_p, 0.0]);
    let attach_b = params.booster_attachment_m.unwrap_or([d_b, 0.0]);
    let mut y = [0.0; N];
    let (trajectory, alpha_p, mated);
    match (start, params.initial.as_ref()) {
        (Some(s), _) => {
            let b = s.booster.ok_or(SimError::Model {
                phase,
                time_s: s.time_s,
                message: "the start state carries no booster: run the separation first, or \
                          give [restrainer.initial]"
                    .to_owned(),
                state: s.to_string(),
            })?;
            y[body::XP] = b.cg_offset_axial_m;
            y[body::YP] = b.cg_offset_lateral_m;
            y[body::VXB] = -b.cg_rate_axial_m_s;
            y[body::VYB] = -b.cg_rate_lateral_m_s;
            y[body::AP] = b.platform_pitch_rad;
            y[body::WP] = s.pitch_rate_rad_s;
            y[body::AB] = b.pitch_rad;
            y[body::WB] = b.pitch_rate_rad_s;
            trajectory = *s;
            alpha_p = b.platform_pitch_rad;
            mated = b.cg_offset_axial_m - b.separation_distance_m;
        }
        (None, Some(init)) => {
            let r = init.relative;
            mated = r.mated_cg_distance_m.unwrap_or(d_p + d_b);
            y[body::XP] = mated + r.x_p_m;
            y[body::XB] = r.x_b_m;
            y[body::VXP] = r.v_p_m_s;
            y[body::VXB] = r.v_b_m_s;
            y[body::AP] = r.alpha_p_rad;
            y[body::WP] = r.omega_p_rad_s;
            y[body::AB] = r.alpha_b_rad;
            y[body::WB] = r.omega_b_rad_s;
            trajectory = init.trajectory;
            alpha_p = r.alpha_p_rad;
        }
        (None, None) => return Err(SimError::NoStartState { phase }),
    }
    let traj = crate::dynamics::planar::to_state(&trajectory);
    y[idx::TX..].copy_from_slice(&traj[..4]);
    let mut model = Model {
        kind: params.model,
        m_p: p.mass_kg,
        j_p: p.pitch_inertia_kg_m2,
        m_b: booster.mass_kg,
        j_b: booster.pitch_inertia_kg_m2,
        force_n: params.force_n,
        tear_length_m: params.tear_length_m,
        stiffness_n_m: params.stiffness_n_m,
        free_length_m: 0.0,
        attach_p: (attach_p[0], attach_p[1]),
        attach_b: (attach_b[0], attach_b[1]),
        trajectory: PointMass::platform(
            ctx.environment,
            ctx.platform,
            params.trajectory_drag_coefficient,
        ),
        beta0: trajectory.pitch_rad - alpha_p,
        x0_downrange_m: trajectory.downrange_m,
        contact: Contact {
            bodies: TwoBodies {
                m_p: p.mass_kg,
                m_b: booster.mass_kg,
                j_p: p.pitch_inertia_kg_m2,
                j_b: booster.pitch_inertia_kg_m2,
            },
            platform: Outline {
                fore_m: p.cg_from_nose_m,
                aft_m: d_p,
                radius_m: p.radius_m,
            },
            booster: Outline {
                fore_m: d_b,
                aft_m: (booster.length_m - d_b).max(0.0),
                radius_m: booster.radius_m,
            },
            restitution: params.restitution,
        },
    };
    model.free_length_m = params
        .free_length_m
        .unwrap_or_else(|| model.cord_distance(&y));
    Ok((model, y, trajectory, mated))
}

/// Runs the restrainer phase from `start` (the separation's end state), or from
/// `[restrainer.initial]` when `start` is `None`.
pub fn run(
    ctx: &PhaseContext<'_>,
    params: &RestrainerParams,
    start: Option<&FlightState>,
) -> Result<PhaseResult, SimError> {
    let phase = PhaseName::Restrainer;
    let (model, y0, trajectory, mated) = setup(ctx, params, start)?;
    let l_m = ctx.platform.experiment_distance_m;
    let outcome = simulate(
        &model,
        params,
        ctx.integrator,
        y0,
        trajectory.time_s,
        mated,
        l_m,
    )?;
    let y = &outcome.y_end;
    let mut warnings = Vec::new();
    let overlap = if model.kind == RestrainerModel::Tether {
        (-model.contact.min_depth(&outcome.y0)).max(0.0)
    } else {
        0.0
    };
    if overlap > contact::CONTACT_TOLERANCE_M {
        warnings.push(format!(
            "the platform and the booster overlap by {:.3} mm at the start of the restrainer \
             (the start state does not fit the bodies' outlines): the contact lets that overlap \
             open but not deepen",
            overlap * 1e3
        ));
    }
    match outcome.end_reason {
        EndReason::Stall => warnings.push(format!(
            "the cord stopped tearing after {:.3} m of {} m: the relative motion was absorbed \
             before release, and the platform and booster now drift together",
            y[idx::TORN],
            model.tear_length_m
        )),
        EndReason::MaxDuration if outcome.release_time_s.is_some() => warnings.push(format!(
            "the cord was torn through, but the booster was still within reach of the platform \
             (CG distance below the sum of the bodies' bounding radii, or closing) at the end \
             of restrainer.max_duration_s = {} s; the coast does not model it",
            params.max_duration_s
        )),
        EndReason::MaxDuration => warnings.push(format!(
            "the cord was not released within restrainer.max_duration_s = {} s (torn {:.3} m \
             of {} m): the platform stays tethered to the booster",
            params.max_duration_s,
            y[idx::TORN],
            model.tear_length_m
        )),
        _ => {}
    }
    if outcome.min_depth_m < -1e-6 - overlap {
        warnings.push(format!(
            "a corner of one body went {:.3} mm into the other (the contact tolerance is \
             1e-6 m)",
            -outcome.min_depth_m * 1e3
        ));
    }
    let mut summary = Summary::new();
    summary.set("pitch_rate_end_rad_s", y[body::WP]);
    summary.set("min_abs_pitch_rate_rad_s", outcome.omega_p_min_rad_s);
    summary.set("torn_length_m", y[idx::TORN]);
    summary.set("duration_s", outcome.t_end - outcome.t0);
    summary.set("altitude_end_m", y[idx::TH]);
    summary.set(
        "release_time_s",
        outcome.release_time_s.map_or(f64::NAN, |t| t - outcome.t0),
    );
    summary.set("impacts", outcome.impacts.len() as f64);
    summary.set(
        "max_impact_speed_m_s",
        outcome
            .impacts
            .iter()
            .map(|i| i.speed_m_s)
            .fold(0.0, f64::max),
    );
    summary.set(
        "impact_energy_loss_j",
        outcome.impacts.iter().map(|i| i.energy_loss_j).sum::<f64>(),
    );
    let (u, w) = (y[idx::TU], y[idx::TW]);
    let end = FlightState {
        time_s: outcome.t_end,
        altitude_m: y[idx::TH],
        downrange_m: y[idx::TX],
        crossrange_m: trajectory.crossrange_m,
        velocity_m_s: u.hypot(w),
        flight_path_angle_rad: w.atan2(u),
        pitch_rad: model.axis_angle(y) + y[body::AP],
        pitch_rate_rad_s: y[body::WP],
        booster: Some(BoosterState {
            separation_distance_m: y[body::XP] - y[body::XB] - outcome.mated_cg_distance_m,
            separation_rate_m_s: Model::relative_velocity(y),
            pitch_rad: y[body::AB],
            pitch_rate_rad_s: y[body::WB],
            platform_pitch_rad: y[body::AP],
            cg_offset_axial_m: y[body::XP] - y[body::XB],
            cg_offset_lateral_m: y[body::YP] - y[body::YB],
            cg_rate_axial_m_s: y[body::VXP] - y[body::VXB],
            cg_rate_lateral_m_s: y[body::VYP] - y[body::VYB],
        }),
    };
    Ok(PhaseResult {
        phase,
        history: outcome.history,
        summary,
        end,
        warnings,
        solver: SolverStats {
            rhs_evaluations: outcome.rhs_evaluations,
        },
    })
}

/// A boxed event function of the restrainer state.
type EventFn<'a> = Box<dyn Fn(f64, &[f64; N]) -> f64 + 'a>;

/// The error of a contact the event loop could not resolve: pair `k` found `depth` inside.
fn unresolved_contact(t: f64, y: &[f64; N], k: usize, depth: f64) -> SimError {
    let (who, other) = if k < 4 {
        ("platform", "booster")
    } else {
        ("booster", "platform")
    };
    SimError::Model {
        phase: PhaseName::Restrainer,
        time_s: t,
        message: format!(
            "a corner of the {who} went {:.3} mm into the {other}: a contact between the \
             bodies that the restrainer could not resolve (the phase stops rather than fly one \
             body through the other)",
            -depth * 1e3
        ),
        state: format!("{y:?}"),
    }
}

/// The regime the cord is in at `y`, from its extension and rate (tether), or whether it tears
/// (paper).
fn classify(model: &Model<'_>, y: &[f64; N]) -> Regime {
    match model.kind {
        RestrainerModel::Paper => {
            if Model::relative_velocity(y) > 0.0 && y[idx::TORN] < model.tear_length_m {
                Regime::Tearing
            } else {
                Regime::Slack
            }
        }
        RestrainerModel::Tether => {
            let e = model.extension(y);
            if e > 0.0 && model.stiffness_n_m * e >= model.force_n {
                Regime::Tearing
            } else if e > 0.0 || (e == 0.0 && model.cord_rate(y) > 0.0) {
                Regime::Elastic
            } else {
                Regime::Slack
            }
        }
    }
}

/// The event loop: integrates regime by regime from (t0, y0) until release, stall (paper) or
/// `params.max_duration_s`.
pub fn simulate(
    model: &Model<'_>,
    params: &RestrainerParams,
    options: &ode::Options,
    y0: [f64; N],
    t0: f64,
    mated_cg_distance_m: f64,
    experiment_distance_m: f64,
) -> Result<Outcome, SimError> {
    let phase = PhaseName::Restrainer;
    let t_limit = t0 + params.max_duration_s;
    let mut t = t0;
    let mut y = y0;
    let mut regime = classify(model, &y);
    let rows = (params.max_duration_s / params.output_interval_s) as usize;
    let mut history = History::with_capacity(&HISTORY_COLUMNS, rows);
    let mut omega_min = f64::INFINITY;
    let mut tear_work = 0.0;
    let end_reason;
    let mut segments = 0;
    let mut rhs_evaluations = 0;

    let extension = |_t: f64, y: &[f64; N]| model.extension(y);
    let k = model.stiffness_n_m;
    let f_r = model.force_n;
    let tear = move |_t: f64, y: &[f64; N]| k * model.extension(y) - f_r;
    let unload = |_t: f64, y: &[f64; N]| model.cord_rate(y);
    let l_r = model.tear_length_m;
    let release = move |_t: f64, y: &[f64; N]| y[idx::TORN] - l_r;
    let stall = |_t: f64, y: &[f64; N]| Model::relative_velocity(y);
    let omega = |_t: f64, y: &[f64; N]| y[body::WP];
    // In slack and elastic flight: the extension's local maxima (its rate falling through
    // zero). A brief re-tautening (or a brief excursion past the tearing load) can put both
    // sign changes of "taut" (or "tear") inside one step, where they cancel; the maximum
    // between them cannot hide that way. At a maximum past the threshold the segment is flown
    // again from its start with steps of at most 1/16 of its length (then 1/16 of that, ...)
    // until the event is seen.
    let peak = |_t: f64, y: &[f64; N]| model.cord_rate(y);
    // (t, y, history rows, omega_min) at the start of the current slack or elastic segment,
    // and the step cap of a retry
    let mut segment_start: Option<(f64, [f64; N], usize, f64, f64)> = None;
    let mut h_cap: Option<f64> = None;
    // Contact (tether): each pair's event fires when its penetration falls below its floor
    // (0, or a little below a corner that was left resting on a side).
    let tether = model.kind == RestrainerModel::Tether;
    let c = model.contact;
    let mut floor = [0.0; PAIRS];
    if tether {
        // corners that start inside the other body (a start state that does not fit the
        // outlines) may come out, but not go deeper
        for (k, f) in floor.iter_mut().enumerate() {
            *f = c.depth(k, &y).min(0.0);
        }
    }
    // a retry of a segment in which a corner went in and out between two steps: the step cap
    let mut contact_cap: Option<f64> = None;
    // Pairs whose closest-approach event stopped the integration at a jump of their rate (the
    // touched side of the outline changing) rather than at a minimum: not re-armed until time
    // moves on, so that the jump is not found again at once.
    let mut skip_approach = [false; PAIRS];
    let mut skip_time = f64::NAN;
    let mut last_event = "none";
    let mut resting_impacts = 0;
    let mut impacts = Vec::new();
    let mut min_depth = if tether {
        c.min_depth(&y).max(0.0)
    } else {
        f64::INFINITY
    };
    let mut release_time_s = None;
    let clear = move |_t: f64, y: &[f64; N]| c.clearance(y);
    let closest = |_t: f64, y: &[f64; N]| Contact::distance_rate(y);

    if model.kind == RestrainerModel::Paper && regime != Regime::Tearing {
        end_reason = EndReason::Stall;
        omega_min = y[body::WP].abs();
    } else {
        loop {
            segments += 1;
            if segments > MAX_SEGMENTS {
                return Err(SimError::Model {
                    phase,
                    time_s: t,
                    message: format!(
                        "more than {MAX_SEGMENTS} cord regime changes or contact events (the \
                         last: {last_event})"
                    ),
                    state: format!("{y:?}"),
                });
            }
            let reg = regime;
            let omega_dot = move |_t: f64, y: &[f64; N]| model.loads(reg, y).torque_p;
            let mut events: Vec<Event<'_, N>> = Vec::with_capacity(6 + PAIRS);
            let stop = |name, function, direction| Event {
                name,
                function,
                direction,
                action: EventAction::Stop,
            };
            match (model.kind, regime) {
                (RestrainerModel::Paper, _) => {
                    events.push(stop("release", &release, Direction::Rising));
                    events.push(stop("stall", &stall, Direction::Falling));
                }
                (RestrainerModel::Tether, Regime::Slack) => {
                    events.push(stop("taut", &extension, Direction::Rising));
                    // a segment that starts at a maximum (after "unload" or a peak) would
                    // find it again at once: no guard there
                    if model.cord_rate(&y).abs() > PEAK_RATE_FLOOR_M_S {
                        events.push(stop("extension_peak", &peak, Direction::Falling));
                    }
                    if segment_start.is_none() {
                        segment_start = Some((t, y, history.len(), omega_min, min_depth));
                    }
                }
                (RestrainerModel::Tether, Regime::Elastic) => {
                    events.push(stop("slack", &extension, Direction::Falling));
                    events.push(stop("tear", &tear, Direction::Rising));
                    // a segment that starts at a maximum (after "unload" or a peak) would
                    // find it again at once: no guard there
                    if model.cord_rate(&y).abs() > PEAK_RATE_FLOOR_M_S {
                        events.push(stop("extension_peak", &peak, Direction::Falling));
                    }
                    if segment_start.is_none() {
                        segment_start = Some((t, y, history.len(), omega_min, min_depth));
                    }
                }
                (RestrainerModel::Tether, Regime::Tearing) => {
                    events.push(stop("unload", &unload, Direction::Falling));
                    events.push(stop("release", &release, Direction::Rising));
                }
                (RestrainerModel::Tether, Regime::Released) => {
                    events.push(stop("clear", &clear, Direction::Rising));
                    events.push(stop("closest", &closest, Direction::Rising));
                }
            }
            let contact_fns: Vec<EventFn<'_>> = if tether {
                (0..PAIRS)
                    .map(|k| {
                        let f = floor[k];
                        Box::new(move |_t: f64, y: &[f64; N]| c.depth(k, y) - f) as Box<_>
                    })
                    .collect()
            } else {
                Vec::new()
            };
            for f in &contact_fns {
                events.push(stop("contact", &**f, Direction::Falling));
            }
            // Each pair's closest approach (its normal rate rising through zero): a corner that
            // went in and out between two steps shows there as a depth below its floor.
            // Only while the bodies are within reach (a "reach" event restarts the integration
            // when they come within it), and not for a pair that starts at such a minimum (it
            // would be found again at once).
            // (hysteresis: right after crossing the reach, on the side it crossed to)
            let near = tether
                && match last_event {
                    "out_of_reach" => false,
                    "reach" => true,
                    _ => c.clearance(&y) < 0.0,
                };
            if skip_time.to_bits() != t.to_bits() {
                skip_approach = [false; PAIRS];
            }
            let approach_pairs: Vec<usize> = (0..PAIRS)
                .filter(|k| {
                    near && !skip_approach[*k]
                        && c.normal_velocity(*k, &y).0.abs() > PEAK_RATE_FLOOR_M_S
                })
                .collect();
            let approach_start = events.len();
            let approach_fns: Vec<EventFn<'_>> = approach_pairs
                .iter()
                .map(|&k| {
                    Box::new(move |_t: f64, y: &[f64; N]| c.normal_velocity(k, y).0) as Box<_>
                })
                .collect();
            for f in &approach_fns {
                events.push(stop("closest_corner", &**f, Direction::Rising));
            }
            if tether && regime != Regime::Released {
                if near {
                    events.push(stop("out_of_reach", &clear, Direction::Rising));
                } else {
                    events.push(stop("reach", &clear, Direction::Falling));
                }
            }
            // Corners let below the surface (resting, or overlapping at the start): their floor
            // goes back to zero once they are out.
            let out_fns: Vec<EventFn<'_>> = (0..PAIRS)
                .filter(|k| tether && floor[*k] < 0.0)
                .map(|k| {
                    Box::new(move |_t: f64, y: &[f64; N]| {
                        c.depth(k, y) - contact::CONTACT_TOLERANCE_M
                    }) as Box<_>
                })
                .collect();
            for f in &out_fns {
                events.push(stop("corner_out", &**f, Direction::Rising));
            }
            events.push(Event {
                name: "omega_p_zero",
                function: &omega,
                direction: Direction::Both,
                action: EventAction::Record,
            });
            events.push(Event {
                name: "omega_p_extremum",
                function: &omega_dot,
                direction: Direction::Both,
                action: EventAction::Record,
            });
            if tether {
                // a corner deeper than its floor at a segment start: a contact that was not
                // resolved; the phase stops rather than fly one body through the other
                if let Some(k) =
                    (0..PAIRS).find(|&k| c.depth(k, &y) < floor[k] - contact::CONTACT_TOLERANCE_M)
                {
                    return Err(unresolved_contact(t, &y, k, c.depth(k, &y)));
                }
            }
            let call_start = (t, y, history.len(), omega_min, min_depth);
            let rhs = |_t: f64, y: &[f64; N], dy: &mut [f64; N]| model.derivatives(reg, y, dy);
            let observer = |t: f64, y: &[f64; N]| {
                omega_min = omega_min.min(y[body::WP].abs());
                if tether {
                    min_depth = min_depth.min(c.min_depth(y));
                }
                if history.last().is_some_and(|r| r[0] >= t) {
                    return;
                }
                let l = model.loads(reg, y);
                let v = (y[idx::TU] * y[idx::TU] + y[idx::TW] * y[idx::TW]).sqrt();
                let drag = model.trajectory.drag_m_s2(y[idx::TH], v);
                let res = microgravity::residual(
                    experiment_distance_m,
                    y[body::WP],
                    l.torque_p / model.j_p,
                    drag,
                );
                let gamma = y[idx::TW].atan2(y[idx::TU]);
                let pitch = model.axis_angle(y) + y[body::AP];
                history.push(&[
                    t,
                    y[idx::TH],
                    y[idx::TX],
                    v,
                    wrapped_deg(gamma),
                    wrapped_deg(pitch),
                    wrapped_deg(pitch - gamma),
                    y[body::WP],
                    wrapped_deg(y[body::AP]),
                    wrapped_deg(y[body::AB]),
                    y[body::WB],
                    ((y[body::XP] - y[body::XB]).powi(2) + (y[body::YP] - y[body::YB]).powi(2))
                        .sqrt(),
                    Model::relative_velocity(y),
                    l.tension_n,
                    y[idx::TORN],
                    res.centripetal_g,
                    res.total_g,
                ]);
            };
            let torn_before = y[idx::TORN];
            let mut seg_options = options.with_evaluations_used(rhs_evaluations);
            if let Some(h) = h_cap {
                seg_options.h_max = seg_options.h_max.min(h);
            }
            if let Some(h) = contact_cap {
                seg_options.h_max = seg_options.h_max.min(h);
            }
            if near {
                seg_options.h_max = seg_options.h_max.min(NEAR_STEP_S);
            }
            let sol = ode::integrate(
                rhs,
                t,
                y,
                t_limit,
                &events,
                &seg_options,
                Output::Interval(params.output_interval_s),
                observer,
            )
            .map_err(|source| SimError::Integration { phase, source })?;
            rhs_evaluations += sol.stats.rhs_evaluations;
            t = sol.t;
            y = sol.y;
            if regime == Regime::Tearing {
                tear_work += model.force_n * (y[idx::TORN] - torn_before);
            }
            let (name, index) = match sol.termination {
                Termination::EndTime => {
                    end_reason = EndReason::MaxDuration;
                    break;
                }
                Termination::Event { name, index } => (name, index),
            };
            last_event = name;
            if name == "closest_corner" {
                if let Some(&k) = index
                    .checked_sub(approach_start)
                    .and_then(|i| approach_pairs.get(i))
                {
                    if c.normal_velocity(k, &y).0 < 0.0 {
                        skip_approach[k] = true;
                        skip_time = t;
                    }
                }
                let (t_s0, ..) = call_start;
                let missed =
                    (0..PAIRS).any(|k| c.depth(k, &y) < floor[k] - contact::CONTACT_TOLERANCE_M);
                // at most three refinements (steps of 1/4096 of the integration)
                let refinable = contact_cap.is_none_or(|h| h > (t - t_s0) / 4096.0 * 1.5);
                if missed && !refinable {
                    let k = (0..PAIRS)
                        .find(|&k| c.depth(k, &y) < floor[k] - contact::CONTACT_TOLERANCE_M)
                        .unwrap_or(0);
                    return Err(unresolved_contact(t, &y, k, c.depth(k, &y)));
                }
                if missed {
                    // fly this integration again with shorter steps
                    let (t_s, y_s, rows, om, md) = call_start;
                    let cap = contact_cap.map_or((t - t_s) / 16.0, |h| h / 16.0);
                    if cap.is_nan() || cap <= options.h_min {
                        return Err(SimError::Model {
                            phase,
                            time_s: t,
                            message: "a contact between the bodies cannot be resolved (step cap \
                                      below h_min)"
                                .to_owned(),
                            state: format!("{y:?}"),
                        });
                    }
                    if regime == Regime::Tearing {
                        tear_work -= model.force_n * (y[idx::TORN] - torn_before);
                    }
                    (t, y) = (t_s, y_s);
                    history.truncate(rows);
                    omega_min = om;
                    min_depth = md;
                    contact_cap = Some(cap);
                } else {
                    contact_cap = None;
                }
                continue;
            }
            contact_cap = None;
            if name == "reach" || name == "out_of_reach" {
                continue;
            }
            if name == "corner_out" {
                for (k, f) in floor.iter_mut().enumerate() {
                    if c.depth(k, &y) > 0.0 {
                        *f = 0.0;
                    }
                }
                continue;
            }
            if name == "extension_peak" {
                let (t_s, y_s, rows, om, md) =
                    segment_start.unwrap_or((t, y, history.len(), omega_min, min_depth));
                // past the threshold by more than round-off, and not the segment's start (a
                // segment that begins at an unload point begins at a maximum)
                let missed = t - t_s > 10.0 * options.event_tolerance_s
                    && match regime {
                        Regime::Slack => model.extension(&y) > 1e-12,
                        _ => k * model.extension(&y) - f_r > 1e-12 * f_r,
                    };
                if missed {
                    // "taut" or "tear" was stepped over: fly the segment again, shorter steps
                    let cap = h_cap.map_or((t - t_s) / 16.0, |h| h / 16.0);
                    if cap.is_nan() || cap <= options.h_min {
                        return Err(SimError::Model {
                            phase,
                            time_s: t,
                            message:
                                "the cord's re-tautening cannot be resolved (step cap below h_min)"
                                    .to_owned(),
                            state: format!("{y:?}"),
                        });
                    }
                    (t, y) = (t_s, y_s);
                    history.truncate(rows);
                    omega_min = om;
                    min_depth = md;
                    h_cap = Some(cap);
                } else {
                    // a maximum below the threshold: go on, a new segment from here
                    segment_start = None;
                    h_cap = None;
                }
                continue;
            }
            segment_start = None;
            h_cap = None;
            if tether {
                // floors of corners clearly apart again go back to zero
                for (k, f) in floor.iter_mut().enumerate() {
                    if c.depth(k, &y) > contact::CONTACT_TOLERANCE_M {
                        *f = 0.0;
                    }
                }
            }
            if name == "contact" {
                let new = c.resolve(&mut y);
                let mut resting = false;
                for i in &new {
                    if c.restitution * i.speed_m_s < contact::RESTING_SPEED_M_S {
                        resting = true;
                        floor[i.pair] = c.depth(i.pair, &y).min(0.0) - contact::RESTING_DEPTH_M;
                    }
                }
                resting_impacts = if resting { resting_impacts + 1 } else { 0 };
                if resting_impacts > contact::MAX_RESTING_IMPACTS {
                    return Err(SimError::Model {
                        phase,
                        time_s: t,
                        message: format!(
                            "the platform and the booster came to rest against each other \
                             ({} impacts slower than {} m/s in a row): resting contact is not \
                             modelled",
                            resting_impacts,
                            contact::RESTING_SPEED_M_S
                        ),
                        state: format!("{y:?}"),
                    });
                }
                impacts.extend(new);
                if regime == Regime::Tearing && model.cord_rate(&y) < 0.0 {
                    // the impact turned the cord's ends towards each other: it unloads
                    regime = Regime::Elastic;
                }
                continue;
            }
            if name == "clear" || name == "closest" {
                if c.out_of_reach(&y) {
                    end_reason = EndReason::Release;
                    break;
                }
                continue;
            }
            regime = match name {
                "release" => {
                    release_time_s = Some(t);
                    if !tether || c.out_of_reach(&y) {
                        end_reason = EndReason::Release;
                        break;
                    }
                    Regime::Released
                }
                "stall" => {
                    end_reason = EndReason::Stall;
                    break;
                }
                "taut" | "unload" => Regime::Elastic,
                "slack" => Regime::Slack,
                "tear" => Regime::Tearing,
                _ => classify(model, &y),
            };
        }
    }
    Ok(Outcome {
        t0,
        y0,
        t_end: t,
        y_end: y,
        end_reason,
        omega_p_min_rad_s: omega_min,
        tear_work_j: tear_work,
        rhs_evaluations,
        mated_cg_distance_m,
        release_time_s,
        impacts,
        min_depth_m: min_depth,
        history,
    })
}
