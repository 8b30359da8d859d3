//! Separation of the platform from the booster by N spring pushers (the paper's SEPAR,
//! section 3, eqs 1-9).
//!
//! # Frame and sign convention (one inertial frame for both bodies)
//! A free-falling frame that moves with the stack before separation: x along the separation
//! axis (the platform's axis before separation, nose direction), y across it in the pitch plane,
//! on the side that a nose-up pitch moves forward (the lower side). Both attitudes α_p, α_b are
//! measured from x in the same sense, positive nose-up (the sense of
//! [`FlightState::pitch_rad`]); a body point at body coordinates (a, b) (a along the body axis,
//! b across) sits at C + rot(α)(a, b) with rot(α)(a, b) = (a cos α + b sin α, −a sin α + b cos α),
//! so a point at b > 0 moves forward when α grows. In this frame the paper's eqs 1-4 read
//! m_p ẍ_p = ΣF_j, m_b ẍ_b = −ΣF_j, J_p ω̇_p = ΣF_j y_j, J_b ω̇_b = −ΣF_j y_j; its eq 9,
//! x_j = x_p + x_b + y_j sin(α_p + α_b), counts the booster's displacement and angle in the
//! opposite (mirrored) sense, so in one frame it is x_j = (x_p − x_b) + y_j sin(α_p − α_b).
//!
//! # Geometry
//! Spring j sits on the joint circle of radius R at the lateral position
//! y_j = −R cos(2π(j−1)/N), on the platform's base plane, a distance d_p behind the platform's
//! CG (pad point P_j = C_p + rot(α_p)(−d_p, y_j)). Its pin pushes on the booster's flat front
//! face (centre F_b = C_b + rot(α_b)(d_b, 0), normal a_b = rot(α_b)(1, 0)).
//!
//! Initial skew (eq 7, section 5): the platform is tilted by α0 = asin(x0 / 2R) about the edge
//! where spring 1 sits (y_1 = −R), so spring j starts extended by (R + y_j) sin α0: zero at
//! the hinge, x0 at the opposite side.
//!
//! # Models
//! - [`SeparationModel::PinStop`] (default, physical): the local gap of spring j is the
//!   distance of P_j from the booster's face plane, x_j = (P_j − F_b)·a_b (exact for any tilt;
//!   (x_p − x_b) + y_j (α_p − α_b) to first order, the paper's eq 9 in one frame). A released
//!   spring's pin follows the platform while x_j < x_m and pushes with eq 8,
//!   F_j = s_j F_max (1 − x_j / x_max) (s_j the per-spring force scale); once x_j reaches the
//!   stroke x_m the pin sits on its stop and the force is zero (one-sided: a pin pushes, never
//!   pulls); if the platform comes back within x_m the pin touches again (re-contact). The
//!   contact force is normal to the booster face (frictionless), F_j a_b on the platform and
//!   −F_j a_b on the booster, both acting on the line through P_j, so each body's torque uses the
//!   exact lever of the tilted geometry (the perpendicular distance from its CG to that line).
//!   Both bodies translate in the pitch plane (the lateral part is second order, F_j sin α_b) and
//!   rotate. The forces derive from the potential Σ U_j(x_j), U_j = s_j F_max (x_max − x_j)²/(2
//!   x_max), and x_j is invariant under rigid motions of the pair, so linear momentum, angular
//!   momentum and energy (kinetic = spring energy released) are conserved exactly.
//!   Contact changes are integrator events
//!   ([`ode::EventAction::Stop`](crate::ode::EventAction::Stop)): the contact set is
//!   updated and the integration restarts, so no step crosses a force discontinuity.
//!   The phase ends at the last loss of contact after which no spring can touch any more: once
//!   every spring is released and free, the free flight is integrated ahead (re-contact events
//!   armed) until the distance of the CGs, less d_p + d_b, exceeds R + R_b + x_m (R_b the
//!   booster face's radius) and grows, beyond which no pad can come within x_m of the face. A
//!   re-contact on the way resumes the dynamics; otherwise the end state is the one at the last
//!   loss of contact.
//! - [`SeparationModel::Paper`]: the paper's numbers. Forces along x only, eq 8 linear for every
//!   released spring the whole time (no stop, no one-sided contact: a spring extended beyond
//!   x_max pulls), gap from eq 9 in one frame, x_j = (x_p − x_b) + y_j sin(α_p − α_b) with
//!   x_p(0) = R sin α0, x_b(0) = 0 (eq 7), constant levers y_j (eqs 3-4, no lateral motion).
//!   Separation ends when the relative displacement of the two bodies, x_p + x_b in eq 7's
//!   positions (so counting the initial R sin α0), reaches x_m (the paper's RESTR initial
//!   conditions x_p(0) = 12 mm, x_b(0) = 13 mm add up to x_m = 25 mm); for x0 ≥ 2 x_m it ends at
//!   once. Counted from the start instead, the end would never come for x0 > 2 x_max − x_m
//!   = 29 mm: the linear springs (pulling beyond x_max) hold the bodies in an oscillation about
//!   x_p + x_b = x_max. Linear and angular momentum are conserved; energy is not exactly, because
//!   the lever y_j is not the derivative of y_j sin(α_p − α_b) (error of order (α_p − α_b)²).
//!
//! Each spring can be released late (per-spring delay; the paper: the pyrotechnic actuators
//! never fire exactly together): before its release its pin is held and it exerts no force.
//!
//! # Trajectory
//! The platform's CG trajectory (state [x, h, u, w] of
//! [`PointMass`](crate::dynamics::point_mass::PointMass)) is integrated
//! alongside: gravity, drag, and the spring forces on the platform resolved into local
//! horizontal/vertical components (the x axis is fixed in inertial space and makes the angle
//! β = β0 − (turn of the horizon) with the local horizontal, β0 = the start state's pitch).
//! The relative dynamics are written in the free-falling frame: gravity acts equally on both
//! bodies, and the drag difference (≈1e-4 m/s² at 125 km) is neglected there.
//!
//! Units: SI, radians; config keys in mm and ms are converted by the scenario.
//!
//! Layout: `params` (the public parameters), `model` (the springs' loads on the two bodies,
//! the joint opening), `simulate` (the event loop over contact changes, the [`Outcome`]),
//! `recorder` (history rows), `summary`; [`run`] and [`result`] here.

mod model;
mod model3d;
mod params;
mod recorder;
mod simulate;
mod summary;

pub use model::{N, SeparationDynamics, idx};
pub use model3d::{HISTORY_COLUMNS_3D, N3, SeparationDynamics3d, idx3};
pub use params::{
    DEFAULT_COMPRESSION_M, DEFAULT_MAX_DURATION_S, DEFAULT_OUTPUT_INTERVAL_S, DEFAULT_SPRING_COUNT,
    DEFAULT_SPRING_FORCE_N, DEFAULT_STROKE_M, Integrator, SeparationModel, SeparationParams,
    SpringParams,
};
pub use recorder::HISTORY_COLUMNS;
pub use simulate::{CONTACT_TOLERANCE_M, ContactInterval, Outcome, SpringJoint, simulate};
pub use summary::{summary, summary_3d};

use crate::dynamics::DynamicsModel;
use crate::error::SimError;
use crate::phase::{PhaseContext, PhaseName, PhaseResult, SolverStats};
use crate::state::FlightState;

/// Runs the separation phase from `start` (the stack's state, or `[separation.initial]`):
/// under `[dynamics] model = "six_dof"` the pin-stop model in three dimensions
/// ([`SeparationDynamics3d`]), otherwise (and for the paper's model) the planar bodies.
pub fn run(
    ctx: &PhaseContext<'_>,
    params: &SeparationParams,
    start: &FlightState,
) -> Result<PhaseResult, SimError> {
    let start = *start;
    if ctx.dynamics == DynamicsModel::SixDof && params.model == SeparationModel::PinStop {
        let model = SeparationDynamics3d::new(ctx, params, &start)?;
        let outcome = simulate(
            &model,
            params,
            &start,
            Integrator::Adaptive(*ctx.integrator),
        )?;
        return Ok(result_3d(&model, outcome));
    }
    let model = SeparationDynamics::new(ctx, params, &start)?;
    let outcome = simulate(
        &model,
        params,
        &start,
        Integrator::Adaptive(*ctx.integrator),
    )?;
    Ok(result(&model, &start, outcome))
}

/// Builds the phase result (summary, end state, warnings) from an outcome.
pub fn result(
    model: &SeparationDynamics<'_>,
    start: &FlightState,
    outcome: Outcome,
) -> PhaseResult {
    let y = &outcome.y_end;
    let summary = summary(model, &outcome);
    let mut warnings = contact_warnings(&outcome);
    let v_rel = model.relative_velocity(y);
    if model.kind == SeparationModel::Paper && outcome.t_end <= outcome.t0 {
        warnings.push(format!(
            "paper model: the initial skew alone opens x_p + x_b = R sin α0 = {:.1} mm to the \
             stroke x_m = {:.1} mm (x0 ≥ 2 x_m), so the separation ends at once with no push",
            model.paper_xp0 * 1e3,
            model.x_m * 1e3
        ));
    } else if v_rel <= 0.0 {
        warnings.push(not_opening(v_rel));
    }
    let end = model.flight_state(outcome.t_end, y, start);
    PhaseResult {
        phase: PhaseName::Separation,
        history: outcome.history,
        summary,
        end,
        warnings,
        solver: SolverStats {
            rhs_evaluations: outcome.rhs_evaluations,
        },
    }
}

/// Builds the phase result of the separation in three dimensions from an outcome.
pub fn result_3d(model: &SeparationDynamics3d<'_>, outcome: Outcome<N3>) -> PhaseResult {
    let y = &outcome.y_end;
    let summary = summary_3d(model, &outcome);
    let mut warnings = contact_warnings(&outcome);
    let v_rel = model.relative_velocity(y);
    if v_rel <= 0.0 {
        warnings.push(not_opening(v_rel));
    }
    let end = model.flight_state(outcome.t_end, y);
    PhaseResult {
        phase: PhaseName::Separation,
        history: outcome.history,
        summary,
        end,
        warnings,
        solver: SolverStats {
            rhs_evaluations: outcome.rhs_evaluations,
        },
    }
}

fn not_opening(v_rel: f64) -> String {
    format!("the bodies are not opening at the end (relative velocity {v_rel:.3} m/s)")
}

/// The warnings of the contact: a pad through the booster face, passes beyond its rim.
fn contact_warnings<const M: usize>(outcome: &Outcome<M>) -> Vec<String> {
    let mut warnings = Vec::new();
    if outcome.min_gap_m < -1e-6 {
        warnings.push(format!(
            "a spring pad went {:.2} mm through the booster face: the structures touched, \
             which the model does not resist (structural contact is not modelled)",
            -outcome.min_gap_m * 1e3
        ));
    }
    if outcome.rim_passes > 0 {
        warnings.push(format!(
            "the booster turned so far that a spring pad passed its face plane beyond the rim \
             {} time(s) before the bodies were out of reach: no contact there, but an edge \
             collision near the rim is not modelled",
            outcome.rim_passes
        ));
    }
    warnings
}
