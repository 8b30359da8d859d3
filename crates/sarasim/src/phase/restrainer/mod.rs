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
//! - Under `[dynamics] model = "six_dof"` the tether flies in three dimensions
//!   ([`RestrainerDynamics3d`], [`simulate_3d`]): both bodies rigid with full inertia
//!   tensors, the cord between body-fixed points, the same law and events, no body contact.
//!
//! The torque of the tether comes from the lever of A about the platform's CG (d_A sin of the
//! angle between the platform axis and the cord) — not from the cord length l_R as in eq 11;
//! `docs/models.md` discusses the difference.
//!
//! Units: SI, radians.
//!
//! Layout: `params` (the public parameters), `model` (the cord's loads on the two bodies, the
//! set-up of the initial state), `simulate` (the event loop over the cord's regimes and the
//! contacts), `model3d` and `simulate3d` (the same in three dimensions); [`run`] (the summary
//! and the end state) here.

mod model;
mod model3d;
mod params;
mod simulate;
mod simulate3d;

pub use model::{CordLoads, N, Regime, RestrainerDynamics, idx, setup};
pub use model3d::{CordLoads3d, HISTORY_COLUMNS_3D, N3, RestrainerDynamics3d, idx3, setup_3d};
pub use params::{
    DEFAULT_FORCE_N, DEFAULT_MAX_DURATION_S, DEFAULT_OUTPUT_INTERVAL_S, DEFAULT_STIFFNESS_N_M,
    DEFAULT_TEAR_LENGTH_M, RelativeInitial, RestrainerInitial, RestrainerModel, RestrainerParams,
};
pub use simulate::simulate;
pub use simulate3d::{Outcome3d, simulate_3d};

use crate::dynamics::DynamicsModel;
use crate::dynamics::two_body;
use crate::dynamics::two_body_3d;
use crate::error::SimError;
use crate::history::{History, Summary};
use crate::phase::contact::{self};
use crate::phase::{PhaseContext, PhaseName, PhaseResult, SolverStats};
use crate::state::FlightState;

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

/// Runs the restrainer phase from `start` (the separation's end state), or from
/// `[restrainer.initial]` when `start` is `None`: under `[dynamics] model = "six_dof"` the
/// tether in three dimensions ([`RestrainerDynamics3d`]), otherwise (and for the paper's
/// model) the planar bodies.
pub fn run(
    ctx: &PhaseContext<'_>,
    params: &RestrainerParams,
    start: Option<&FlightState>,
) -> Result<PhaseResult, SimError> {
    if ctx.dynamics == DynamicsModel::SixDof && params.model == RestrainerModel::Tether {
        return run_3d(ctx, params, start);
    }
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
    warnings.extend(end_warning(
        outcome.end_reason,
        outcome.release_time_s.is_some(),
        params,
        model.torn_length_m(y),
    ));
    if outcome.end_reason == EndReason::Stall {
        warnings.push(format!(
            "the cord stopped tearing after {:.3} m of {} m: the relative motion was absorbed \
             before release, and the platform and booster now drift together",
            model.torn_length_m(y),
            model.tear_length_m
        ));
    }
    if outcome.min_depth_m < -1e-6 - overlap {
        warnings.push(format!(
            "a corner of one body went {:.3} mm into the other (the contact tolerance is \
             1e-6 m)",
            -outcome.min_depth_m * 1e3
        ));
    }
    let mut summary = Summary::new();
    summary.set("pitch_rate_end_rad_s", two_body::platform(y).rate_rad_s);
    summary.set("min_abs_pitch_rate_rad_s", outcome.omega_p_min_rad_s);
    summary.set("torn_length_m", model.torn_length_m(y));
    summary.set("duration_s", outcome.t_end - outcome.t0);
    summary.set("altitude_end_m", model.track(y).altitude_m);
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
    let end = model.flight_state(
        outcome.t_end,
        y,
        trajectory.crossrange_m,
        outcome.mated_cg_distance_m,
    );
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

/// The warning of a phase that ran out of time (`released`: the cord was torn through).
fn end_warning(
    reason: EndReason,
    released: bool,
    params: &RestrainerParams,
    torn_m: f64,
) -> Option<String> {
    match reason {
        EndReason::MaxDuration if released => Some(format!(
            "the cord was torn through, but the booster was still within reach of the platform \
             (CG distance below the sum of the bodies' bounding radii, or closing) at the end \
             of restrainer.max_duration_s = {} s; the coast does not model it",
            params.max_duration_s
        )),
        EndReason::MaxDuration => Some(format!(
            "the cord was not released within restrainer.max_duration_s = {} s (torn {:.3} m \
             of {} m): the platform stays tethered to the booster",
            params.max_duration_s, torn_m, params.tear_length_m
        )),
        _ => None,
    }
}

/// The restrainer in three dimensions (tether model, `[dynamics] model = "six_dof"`): the
/// planar summary keys (the pitch rates the body rates q; the impacts 0 where the bodies never
/// overlapped and NaN where they did, since the contact between the bodies is not modelled in
/// 3-D), the cord's work and the end's roll and yaw rates.
fn run_3d(
    ctx: &PhaseContext<'_>,
    params: &RestrainerParams,
    start: Option<&FlightState>,
) -> Result<PhaseResult, SimError> {
    let (model, y0, trajectory, mated) = setup_3d(ctx, params, start)?;
    let outcome = simulate_3d(
        &model,
        params,
        ctx.integrator,
        y0,
        trajectory.time_s,
        ctx.platform.experiment_distance_m,
    )?;
    let y = &outcome.y_end;
    let mut warnings: Vec<String> = end_warning(
        outcome.end_reason,
        outcome.release_time_s.is_some(),
        params,
        model.torn_length_m(y),
    )
    .into_iter()
    .collect();
    let overlapped = outcome.min_base_opening_m < -1e-6;
    if overlapped {
        warnings.push(format!(
            "the platform's base went {:.3} mm behind the booster's front face while the two \
             were side by side: the contact between the bodies is not modelled in three \
             dimensions (the planar restrainer's is)",
            -outcome.min_base_opening_m * 1e3
        ));
    }
    let (p, b) = (two_body_3d::platform(y), two_body_3d::booster(y));
    let mut summary = Summary::new();
    summary.set("pitch_rate_end_rad_s", p.rate_body_rad_s[1]);
    summary.set("min_abs_pitch_rate_rad_s", outcome.omega_p_min_rad_s);
    summary.set("torn_length_m", model.torn_length_m(y));
    summary.set("duration_s", outcome.t_end - outcome.t0);
    summary.set("altitude_end_m", model.track(y).altitude_m);
    summary.set(
        "release_time_s",
        outcome.release_time_s.map_or(f64::NAN, |t| t - outcome.t0),
    );
    // No contact is modelled in 3-D: where the bodies never overlapped there was no impact
    // (the count the planar restrainer gives then too); where they did, the count is unknown.
    let no_impact = if overlapped { f64::NAN } else { 0.0 };
    summary.set("impacts", no_impact);
    summary.set("max_impact_speed_m_s", no_impact);
    summary.set("impact_energy_loss_j", no_impact);
    summary.set("cord_work_j", model.work_j(y));
    summary.set("roll_rate_end_rad_s", p.rate_body_rad_s[0]);
    summary.set("yaw_rate_end_rad_s", p.rate_body_rad_s[2]);
    summary.set("booster_roll_rate_end_rad_s", b.rate_body_rad_s[0]);
    summary.set("crossrange_velocity_end_m_s", model.crossrange(y).1);
    Ok(PhaseResult {
        phase: PhaseName::Restrainer,
        history: outcome.history,
        summary,
        end: model.flight_state(outcome.t_end, y, mated),
        warnings,
        solver: SolverStats {
            rhs_evaluations: outcome.rhs_evaluations,
        },
    })
}
