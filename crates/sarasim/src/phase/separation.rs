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
//!   Contact changes are integrator events ([`ode::EventAction::Stop`]): the contact set is
//!   updated and the integration restarts, so no step crosses a force discontinuity.
//!   The phase ends at the last loss of contact after which no spring can touch any more: once
//!   every spring is released and free, the free flight is integrated ahead (re-contact events
//!   armed) until the distance of the CGs, less d_p + d_b, exceeds 2R + x_m and grows, beyond
//!   which no pad can come within x_m of the face. A re-contact on the way resumes the
//!   dynamics; otherwise the end state is the one at the last loss of contact.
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
//! The platform's CG trajectory (state [x, h, u, w] of [`PointMass`]) is integrated
//! alongside: gravity, drag, and the spring forces on the platform resolved into local
//! horizontal/vertical components (the x axis is fixed in inertial space and makes the angle
//! β = β0 − (turn of the horizon) with the local horizontal, β0 = the start state's pitch).
//! The relative dynamics are written in the free-falling frame: gravity acts equally on both
//! bodies, and the drag difference (≈1e-4 m/s² at 125 km) is neglected there.
//!
//! Units: SI, radians; config keys in mm and ms are converted by the scenario.

use crate::dynamics::point_mass::PointMass;
use crate::dynamics::two_body::{self, TwoBodies, rotate, torque};
use crate::error::SimError;
use crate::history::{History, Summary};
use crate::ode::{self, Direction, Event, EventAction, EventId, Output, Termination};
use crate::phase::coast;
use crate::phase::{PhaseContext, PhaseName, PhaseResult, SolverStats};
use crate::state::{BoosterState, FlightState, wrapped_deg};

/// Number of state components: the two bodies' [`two_body::N`] and 4 for the platform's
/// trajectory.
pub const N: usize = two_body::N + 4;

/// Index of each state component: the two bodies' ([`two_body::idx`]), then the platform's
/// trajectory.
pub mod idx {
    pub use crate::dynamics::two_body::idx::*;
    /// Platform trajectory: downrange, m.
    pub const TX: usize = 12;
    /// Platform trajectory: altitude, m.
    pub const TH: usize = 13;
    /// Platform trajectory: horizontal velocity, m/s.
    pub const TU: usize = 14;
    /// Platform trajectory: vertical velocity (up), m/s.
    pub const TW: usize = 15;
}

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
/// Gap tolerance when the contact set is updated at an event, m: a spring within this of its
/// stop is classified by the sign of its gap rate (the event's root is located to
/// `event_tolerance_s`, i.e. to ~1e-10 m at the speeds here).
pub const CONTACT_TOLERANCE_M: f64 = 1e-9;
/// Most integration segments (contact changes) before the phase fails.
const MAX_SEGMENTS: usize = 10_000;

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
}

impl Default for SpringParams {
    fn default() -> Self {
        Self {
            force_scale: 1.0,
            release_delay_s: 0.0,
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
    /// History sampling interval, s.
    pub output_interval_s: f64,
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
            springs: vec![SpringParams::default(); DEFAULT_SPRING_COUNT],
            spring_force_n: DEFAULT_SPRING_FORCE_N,
            compression_m: DEFAULT_COMPRESSION_M,
            stroke_m: DEFAULT_STROKE_M,
            joint_radius_m: None,
            platform_cg_to_joint_m: None,
            booster_cg_to_joint_m: None,
            max_duration_s: DEFAULT_MAX_DURATION_S,
            output_interval_s: DEFAULT_OUTPUT_INTERVAL_S,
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
    fn after(self, used: usize) -> Self {
        match self {
            Integrator::Adaptive(o) => Integrator::Adaptive(o.with_evaluations_used(used)),
            rk4 => rk4,
        }
    }
}

/// One contact interval of one spring.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactInterval {
    /// Spring index, 0-based (spring j = index + 1).
    pub spring: usize,
    /// Start of the contact (mission time), s.
    pub start_s: f64,
    /// End of the contact, s.
    pub end_s: f64,
    /// Gap at the start, m.
    pub gap_start_m: f64,
    /// Gap at the end, m.
    pub gap_end_m: f64,
}

/// Everything a separation produced, beyond the [`PhaseResult`].
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Start time (mission), s.
    pub t0: f64,
    /// State at the start.
    pub y0: [f64; N],
    /// End time: the last loss of contact (pin-stop) or relative displacement x_m (paper), s.
    pub t_end: f64,
    /// State at the end.
    pub y_end: [f64; N],
    /// Work done by the springs on the bodies (spring energy released), J.
    pub spring_energy_j: f64,
    /// Springs in contact (pushing) at the start.
    pub springs_in_contact_start: usize,
    /// Springs that were in contact (pushed) at any time of the phase.
    pub springs_touched: usize,
    /// Contact intervals (pin-stop; the paper model's springs act over the whole phase and give
    /// one interval each from their release).
    pub contacts: Vec<ContactInterval>,
    /// Smallest gap of a released spring whose pad faces the booster face (within its rim),
    /// met at the history samples and events, m (negative: the pad went through the booster
    /// face, i.e. the structures touched, which is not modelled).
    pub min_gap_m: f64,
    /// Times a pad came within x_m of the booster face's plane outside its rim (no contact
    /// there; a pass near the rim edge would be an edge collision, which is not modelled).
    pub rim_passes: usize,
    /// Integration segments (contact changes + 1).
    pub segments: usize,
    /// Right-hand-side evaluations over all segments (a recorded re-run included).
    pub rhs_evaluations: usize,
    /// History (empty when not recorded).
    pub history: History,
}

/// Column names of the separation history.
///
/// The first eight are the platform's trajectory and attitude under the names every phase uses
/// (angles wrapped to (−180°, 180°]); `platform_tilt_deg` and `booster_tilt_deg` are the
/// bodies' angles α_p, α_b from the stack's axis before separation (eqs 1-9).
pub const HISTORY_COLUMNS: [&str; 18] = [
    "t_s",
    "altitude_m",
    "downrange_m",
    "velocity_m_s",
    "flight_path_deg",
    "pitch_deg",
    "aoa_deg",
    "pitch_rate_rad_s",
    "x_p_m",
    "x_b_m",
    "v_p_m_s",
    "v_b_m_s",
    "platform_tilt_deg",
    "booster_tilt_deg",
    "booster_pitch_rate_rad_s",
    "gap_min_m",
    "springs_in_contact",
    "spring_force_n",
];

/// A boxed event function of the separation state.
type EventFn<'a> = Box<dyn Fn(f64, &[f64; N]) -> f64 + 'a>;

/// The separation's integrator events.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum SeparationEvent {
    /// A spring in contact reaches its free length (pin-stop model).
    Stop,
    /// A pad beyond the booster face's rim comes back over it.
    Leave,
    /// A released spring touches the booster.
    Touch,
    /// A spring's release delay has passed.
    Release,
    /// The joint has opened by x_m (paper model, eq 7).
    RelativeDisplacement,
    /// The booster is out of the platform's reach.
    OutOfReach,
}

impl EventId for SeparationEvent {
    fn name(self) -> &'static str {
        match self {
            Self::Stop => "stop",
            Self::Leave => "leave",
            Self::Touch => "touch",
            Self::Release => "release",
            Self::RelativeDisplacement => "relative_displacement_x_m",
            Self::OutOfReach => "out_of_reach",
        }
    }
}

/// The separation dynamics with its parameters resolved to numbers.
#[derive(Clone, Debug)]
pub struct Model<'a> {
    /// Which model.
    pub kind: SeparationModel,
    /// Platform mass, kg.
    pub m_p: f64,
    /// Platform pitch inertia, kg m².
    pub j_p: f64,
    /// Booster mass, kg.
    pub m_b: f64,
    /// Booster pitch inertia, kg m².
    pub j_b: f64,
    /// Joint radius R, m.
    pub radius_m: f64,
    /// Booster face radius (a pad beyond it cannot touch), m.
    pub booster_radius_m: f64,
    /// Platform CG to joint plane, m.
    pub d_p: f64,
    /// Booster CG to front face, m.
    pub d_b: f64,
    /// F_max, N.
    pub f_max: f64,
    /// x_max, m.
    pub x_max: f64,
    /// x_m, m.
    pub x_m: f64,
    /// Lever y_j of each spring, m.
    pub y: Vec<f64>,
    /// Force scale of each spring.
    pub scale: Vec<f64>,
    /// Release delay of each spring, s.
    pub delay: Vec<f64>,
    /// Initial skew α0, rad.
    pub alpha0: f64,
    /// Paper model: x_p(0) = R sin α0, m.
    pub paper_xp0: f64,
    /// Added to the axial CG offset handed to the next phase, m: 0 for pin-stop (its bodies
    /// are placed with their real CG-to-face distances); for the paper model, whose CGs sit on
    /// the joint plane, the real d_p + d_b, so that the restrainer gets the bodies where they
    /// are.
    pub handover_offset_m: f64,
    /// Platform trajectory model.
    pub trajectory: PointMass<'a>,
    /// Angle of the x axis above the local horizontal at the start, rad.
    pub beta0: f64,
    /// Downrange at the start (for the horizon turn), m.
    pub x0_downrange_m: f64,
}

impl<'a> Model<'a> {
    /// Resolves the parameters against the platform and booster of `ctx`.
    pub fn new(
        ctx: &PhaseContext<'a>,
        params: &SeparationParams,
        start: &FlightState,
    ) -> Result<Self, SimError> {
        let phase = PhaseName::Separation;
        let booster = ctx.booster.ok_or_else(|| SimError::Model {
            phase,
            time_s: start.time_s,
            message: "separation needs the booster's mass properties ([booster])".to_owned(),
            state: start.to_string(),
        })?;
        let p = ctx.platform;
        let r = params.joint_radius_m.unwrap_or(p.radius_m);
        let n = params.springs.len();
        let bad = |message: String| SimError::Model {
            phase,
            time_s: start.time_s,
            message,
            state: start.to_string(),
        };
        if n == 0 {
            return Err(bad("separation needs at least one spring".to_owned()));
        }
        if !(params.offset_m >= 0.0 && params.offset_m <= 2.0 * r) {
            return Err(bad(format!(
                "offset x0 = {} m must be in [0, 2R = {} m]",
                params.offset_m,
                2.0 * r
            )));
        }
        let alpha0 = (params.offset_m / (2.0 * r)).asin();
        let y = (0..n)
            .map(|j| -r * (std::f64::consts::TAU * j as f64 / n as f64).cos())
            .collect();
        let d_p = match params.model {
            SeparationModel::PinStop => params
                .platform_cg_to_joint_m
                .unwrap_or(p.length_m - p.cg_from_nose_m),
            SeparationModel::Paper => 0.0,
        };
        let d_b = match params.model {
            SeparationModel::PinStop => params
                .booster_cg_to_joint_m
                .unwrap_or(booster.cg_from_front_m),
            SeparationModel::Paper => 0.0,
        };
        Ok(Self {
            kind: params.model,
            m_p: p.mass_kg,
            j_p: p.pitch_inertia_kg_m2,
            m_b: booster.mass_kg,
            j_b: booster.pitch_inertia_kg_m2,
            radius_m: r,
            booster_radius_m: booster.radius_m.max(r),
            d_p,
            d_b,
            f_max: params.spring_force_n,
            x_max: params.compression_m,
            x_m: params.stroke_m,
            y,
            scale: params.springs.iter().map(|s| s.force_scale).collect(),
            delay: params.springs.iter().map(|s| s.release_delay_s).collect(),
            alpha0,
            paper_xp0: r * alpha0.sin(),
            handover_offset_m: match params.model {
                SeparationModel::PinStop => 0.0,
                SeparationModel::Paper => {
                    params
                        .platform_cg_to_joint_m
                        .unwrap_or(p.length_m - p.cg_from_nose_m)
                        + params
                            .booster_cg_to_joint_m
                            .unwrap_or(booster.cg_from_front_m)
                }
            },
            trajectory: PointMass::platform(
                ctx.environment,
                ctx.platform,
                params.trajectory_drag_coefficient,
            ),
            beta0: start.pitch_rad,
            x0_downrange_m: start.downrange_m,
        })
    }

    /// Number of springs.
    pub fn spring_count(&self) -> usize {
        self.y.len()
    }

    /// The rigid-body part of the initial state (trajectory components zero): the platform
    /// tilted by α0 about the hinge at spring 1, the booster's face centre at the origin.
    pub fn initial_bodies(&self) -> [f64; N] {
        let mut y = [0.0; N];
        match self.kind {
            SeparationModel::PinStop => {
                // Hinge: the platform's pad 1 (body (−d_p, −R)) at the frame point (0, −R).
                let (hx, hy) = rotate(-self.d_p, -self.radius_m, self.alpha0);
                y[idx::XP] = -hx;
                y[idx::YP] = -self.radius_m - hy;
                y[idx::XB] = -self.d_b;
            }
            SeparationModel::Paper => {
                y[idx::XP] = self.paper_xp0;
            }
        }
        y[idx::AP] = self.alpha0;
        y
    }

    /// Pad point P_j and its offset from the platform CG.
    #[inline]
    fn pad(&self, j: usize, y: &[f64; N]) -> ((f64, f64), (f64, f64)) {
        let r = rotate(-self.d_p, self.y[j], y[idx::AP]);
        ((y[idx::XP] + r.0, y[idx::YP] + r.1), r)
    }

    /// Booster face centre and normal.
    #[inline]
    fn face(&self, y: &[f64; N]) -> ((f64, f64), (f64, f64)) {
        let (s, c) = y[idx::AB].sin_cos();
        (
            (y[idx::XB] + self.d_b * c, y[idx::YB] - self.d_b * s),
            (c, -s),
        )
    }

    /// Local gap x_j of spring j (eq 9 in one frame; exact geometry for pin-stop), m.
    pub fn gap(&self, j: usize, y: &[f64; N]) -> f64 {
        match self.kind {
            SeparationModel::PinStop => {
                let (p, _) = self.pad(j, y);
                let (f, a) = self.face(y);
                (p.0 - f.0) * a.0 + (p.1 - f.1) * a.1
            }
            SeparationModel::Paper => {
                y[idx::XP] - y[idx::XB] + self.y[j] * (y[idx::AP] - y[idx::AB]).sin()
            }
        }
    }

    /// Rate of change of the gap of spring j, m/s.
    pub fn gap_rate(&self, j: usize, y: &[f64; N]) -> f64 {
        match self.kind {
            SeparationModel::PinStop => {
                let (p, rp) = self.pad(j, y);
                let (f, a) = self.face(y);
                // Pad velocity: V_p + ω_p (r_y, −r_x).
                let vp = (
                    y[idx::VXP] + y[idx::WP] * rp.1,
                    y[idx::VYP] - y[idx::WP] * rp.0,
                );
                let rf = (f.0 - y[idx::XB], f.1 - y[idx::YB]);
                let vf = (
                    y[idx::VXB] + y[idx::WB] * rf.1,
                    y[idx::VYB] - y[idx::WB] * rf.0,
                );
                // d a_b/dt = ω_b (a_y, −a_x).
                let da = (y[idx::WB] * a.1, -y[idx::WB] * a.0);
                (vp.0 - vf.0) * a.0 + (vp.1 - vf.1) * a.1 + (p.0 - f.0) * da.0 + (p.1 - f.1) * da.1
            }
            SeparationModel::Paper => {
                y[idx::VXP] - y[idx::VXB]
                    + self.y[j] * (y[idx::AP] - y[idx::AB]).cos() * (y[idx::WP] - y[idx::WB])
            }
        }
    }

    /// Lateral position of pad j on the booster face, from the face centre, m.
    fn pad_lateral_on_face(&self, j: usize, y: &[f64; N]) -> f64 {
        let (p, _) = self.pad(j, y);
        let (f, a) = self.face(y);
        // Face tangent rot(α_b)(0, 1) = (sin α_b, cos α_b) = (−a_y, a_x).
        -(p.0 - f.0) * a.1 + (p.1 - f.1) * a.0
    }

    /// Eq 8: force of spring j at gap x, N.
    #[inline]
    pub fn spring_force(&self, j: usize, gap: f64) -> f64 {
        self.scale[j] * self.f_max * (1.0 - gap / self.x_max)
    }

    /// Spring potential U_j(x) = s_j F_max (x_max − x)² / (2 x_max), J.
    #[inline]
    pub fn spring_potential(&self, j: usize, gap: f64) -> f64 {
        let d = self.x_max - gap;
        self.scale[j] * self.f_max * d * d / (2.0 * self.x_max)
    }

    /// Forces and torques of the springs flagged in `active`: (force on the platform in the
    /// frame, torque on the platform, torque on the booster). The booster's force is minus the
    /// platform's.
    fn loads(&self, active: &[bool], y: &[f64; N]) -> ((f64, f64), f64, f64) {
        let mut f_tot = (0.0, 0.0);
        let (mut tau_p, mut tau_b) = (0.0, 0.0);
        match self.kind {
            SeparationModel::PinStop => {
                let (f, a) = self.face(y);
                for (j, _) in active.iter().enumerate().filter(|(_, on)| **on) {
                    let (p, rp) = self.pad(j, y);
                    let gap = (p.0 - f.0) * a.0 + (p.1 - f.1) * a.1;
                    let mag = self.spring_force(j, gap);
                    let fp = (mag * a.0, mag * a.1);
                    f_tot.0 += fp.0;
                    f_tot.1 += fp.1;
                    tau_p += torque(fp, rp);
                    let rb = (p.0 - y[idx::XB], p.1 - y[idx::YB]);
                    tau_b += torque((-fp.0, -fp.1), rb);
                }
            }
            SeparationModel::Paper => {
                for (j, _) in active.iter().enumerate().filter(|(_, on)| **on) {
                    let mag = self.spring_force(j, self.gap(j, y));
                    f_tot.0 += mag;
                    tau_p += mag * self.y[j];
                    tau_b -= mag * self.y[j];
                }
            }
        }
        (f_tot, tau_p, tau_b)
    }

    /// Angle of the x axis above the local horizontal at the trajectory state in `y`, rad.
    pub fn axis_angle(&self, y: &[f64; N]) -> f64 {
        self.beta0
            - (self.trajectory.horizon_turn_rad(y[idx::TX])
                - self.trajectory.horizon_turn_rad(self.x0_downrange_m))
    }

    /// dy/dt with the springs flagged in `active` pushing.
    pub fn derivatives(&self, active: &[bool], y: &[f64; N], dy: &mut [f64; N]) {
        let (f, tau_p, tau_b) = self.loads(active, y);
        let bodies = self.bodies();
        bodies.rigid_derivatives(y, f, tau_p, tau_b, dy);
        let extra = bodies.platform_accel_local(f, self.axis_angle(y));
        self.trajectory
            .derivatives(&y[idx::TX..], extra, &mut dy[idx::TX..]);
    }

    /// Kinetic energy of the two bodies in the free-falling frame, J.
    pub fn kinetic_energy(&self, y: &[f64; N]) -> f64 {
        self.bodies().kinetic_energy(y)
    }

    /// Linear momentum of the two bodies (x, y), kg m/s.
    pub fn momentum(&self, y: &[f64; N]) -> (f64, f64) {
        self.bodies().momentum(y)
    }

    /// Angular momentum about the frame origin, positive nose-up, kg m²/s.
    pub fn angular_momentum(&self, y: &[f64; N]) -> f64 {
        self.bodies().angular_momentum(y)
    }

    /// The two bodies' masses and inertias.
    fn bodies(&self) -> TwoBodies {
        TwoBodies {
            m_p: self.m_p,
            m_b: self.m_b,
            j_p: self.j_p,
            j_b: self.j_b,
        }
    }

    /// Distance of the platform's base centre ahead of the booster face, along its normal, m.
    pub fn joint_opening(&self, y: &[f64; N]) -> f64 {
        let (r0x, r0y) = rotate(-self.d_p, 0.0, y[idx::AP]);
        let (f, a) = self.face(y);
        (y[idx::XP] + r0x - f.0) * a.0 + (y[idx::YP] + r0y - f.1) * a.1
    }

    /// Rate of [`Model::joint_opening`], m/s.
    fn joint_opening_rate(&self, y: &[f64; N]) -> f64 {
        let r0 = rotate(-self.d_p, 0.0, y[idx::AP]);
        let p = (y[idx::XP] + r0.0, y[idx::YP] + r0.1);
        let vp = (
            y[idx::VXP] + y[idx::WP] * r0.1,
            y[idx::VYP] - y[idx::WP] * r0.0,
        );
        let (f, a) = self.face(y);
        let rf = (f.0 - y[idx::XB], f.1 - y[idx::YB]);
        let vf = (
            y[idx::VXB] + y[idx::WB] * rf.1,
            y[idx::VYB] - y[idx::WB] * rf.0,
        );
        let da = (y[idx::WB] * a.1, -y[idx::WB] * a.0);
        (vp.0 - vf.0) * a.0 + (vp.1 - vf.1) * a.1 + (p.0 - f.0) * da.0 + (p.1 - f.1) * da.1
    }

    /// Clearance function of the pin-stop end test: CG distance − d_p − d_b − (2R + x_m).
    fn clearance(&self, y: &[f64; N]) -> f64 {
        let d = (y[idx::XP] - y[idx::XB]).hypot(y[idx::YP] - y[idx::YB]);
        d - self.d_p - self.d_b - (2.0 * self.radius_m + self.x_m)
    }
}

/// Runs the separation phase from `start` (the stack's state, or `[separation.initial]`).
pub fn run(
    ctx: &PhaseContext<'_>,
    params: &SeparationParams,
    start: &FlightState,
) -> Result<PhaseResult, SimError> {
    let start = *start;
    let model = Model::new(ctx, params, &start)?;
    let outcome = simulate(
        &model,
        params,
        &start,
        Integrator::Adaptive(*ctx.integrator),
        true,
    )?;
    Ok(result(&model, &start, outcome))
}

/// Builds the phase result (summary, end state, warnings) from an outcome.
pub fn result(model: &Model<'_>, start: &FlightState, outcome: Outcome) -> PhaseResult {
    let y = &outcome.y_end;
    let summary = summary(model, &outcome);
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
    let v_rel = y[idx::VXP] - y[idx::VXB];
    if model.kind == SeparationModel::Paper && outcome.t_end <= outcome.t0 {
        warnings.push(format!(
            "paper model: the initial skew alone opens x_p + x_b = R sin α0 = {:.1} mm to the \
             stroke x_m = {:.1} mm (x0 ≥ 2 x_m), so the separation ends at once with no push",
            model.paper_xp0 * 1e3,
            model.x_m * 1e3
        ));
    } else if v_rel <= 0.0 {
        warnings.push(format!(
            "the bodies are not opening at the end (relative velocity {v_rel:.3} m/s)"
        ));
    }
    let (u, w) = (y[idx::TU], y[idx::TW]);
    let end = FlightState {
        time_s: outcome.t_end,
        altitude_m: y[idx::TH],
        downrange_m: y[idx::TX],
        crossrange_m: start.crossrange_m,
        velocity_m_s: u.hypot(w),
        flight_path_angle_rad: w.atan2(u),
        pitch_rad: model.axis_angle(y) + y[idx::AP],
        pitch_rate_rad_s: y[idx::WP],
        booster: Some(BoosterState {
            separation_distance_m: model.joint_opening(y),
            separation_rate_m_s: model.joint_opening_rate(y),
            pitch_rad: y[idx::AB],
            pitch_rate_rad_s: y[idx::WB],
            platform_pitch_rad: y[idx::AP],
            cg_offset_axial_m: y[idx::XP] - y[idx::XB] + model.handover_offset_m,
            cg_offset_lateral_m: y[idx::YP] - y[idx::YB],
            cg_rate_axial_m_s: y[idx::VXP] - y[idx::VXB],
            cg_rate_lateral_m_s: y[idx::VYP] - y[idx::VYB],
        }),
    };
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

/// The separation summary: the bodies' state at the end (`pitch_rate_end_rad_s` is the
/// platform's ω_p of Fig 3), the energies and the springs (`springs_touched`: how many ever pushed).
pub fn summary(model: &Model<'_>, outcome: &Outcome) -> Summary {
    let y = &outcome.y_end;
    let mut s = Summary::new();
    s.set("pitch_rate_end_rad_s", y[idx::WP]);
    s.set("booster_pitch_rate_end_rad_s", y[idx::WB]);
    s.set("v_p_m_s", y[idx::VXP]);
    s.set("v_b_m_s", y[idx::VXB]);
    s.set("relative_velocity_m_s", y[idx::VXP] - y[idx::VXB]);
    s.set("platform_tilt_end_deg", wrapped_deg(y[idx::AP]));
    s.set("booster_tilt_end_deg", wrapped_deg(y[idx::AB]));
    s.set("duration_s", outcome.t_end - outcome.t0);
    s.set("spring_energy_j", outcome.spring_energy_j);
    s.set("kinetic_energy_j", model.kinetic_energy(y));
    // every spring that pushed at some time: with release delays none is in contact at the
    // start, so the count at the start said nothing
    s.set("springs_touched", outcome.springs_touched as f64);
    s
}

/// The observer of a segment: history rows and the smallest gap.
struct Sampler<'m, 'a> {
    model: &'m Model<'a>,
    released: &'m [bool],
    active: &'m [bool],
    /// Initial x of the platform and booster CGs.
    x0: (f64, f64),
    history: &'m mut History,
    min_gap: &'m mut f64,
}

impl Sampler<'_, '_> {
    fn sample(&mut self, t: f64, y: &[f64; N]) {
        let mut g_min = f64::INFINITY;
        let mut count = 0.0;
        let mut force = 0.0;
        for j in 0..self.model.spring_count() {
            let g = self.model.gap(j, y);
            if self.released[j]
                && self.model.pad_lateral_on_face(j, y).abs() <= self.model.booster_radius_m
            {
                g_min = g_min.min(g);
            }
            if self.active[j] {
                count += 1.0;
                force += self.model.spring_force(j, g);
            }
        }
        *self.min_gap = self.min_gap.min(g_min);
        if self.history.last().is_none_or(|r| r[0] < t) {
            let (u, w) = (y[idx::TU], y[idx::TW]);
            let gamma = w.atan2(u);
            let pitch = self.model.axis_angle(y) + y[idx::AP];
            self.history.push(&[
                t,
                y[idx::TH],
                y[idx::TX],
                u.hypot(w),
                wrapped_deg(gamma),
                wrapped_deg(pitch),
                wrapped_deg(pitch - gamma),
                y[idx::WP],
                y[idx::XP] - self.x0.0,
                y[idx::XB] - self.x0.1,
                y[idx::VXP],
                y[idx::VXB],
                wrapped_deg(y[idx::AP]),
                wrapped_deg(y[idx::AB]),
                y[idx::WB],
                g_min,
                count,
                force,
            ]);
        }
    }
}

/// Integrates one segment with `integrator`.
#[allow(clippy::too_many_arguments)]
fn segment<F, O>(
    integrator: Integrator,
    rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    events: &[Event<'_, N, SeparationEvent>],
    output: Output,
    observer: O,
) -> Result<ode::Solution<N, SeparationEvent>, ode::OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
    O: FnMut(f64, &[f64; N]),
{
    match integrator {
        Integrator::Adaptive(options) => {
            ode::integrate(rhs, t0, y0, t_end, events, &options, output, observer)
        }
        Integrator::Rk4 { step_s } => {
            // a step no longer than asked; the count saturates (and the RK4 driver's own
            // bound applies) for a step that is not a sane fraction of the span
            let n = ((t_end - t0) / step_s).ceil().clamp(1.0, 1e9) as usize;
            ode::rk4::integrate_fixed(rhs, t0, y0, t_end, n, events)
        }
    }
}

/// Runs the separation dynamics of `model` from the stack state `start`: the event loop that
/// keeps the contact set and restarts the integration at every change. `record`: keep the
/// history (sampled every `params.output_interval_s`, plus every event).
pub fn simulate(
    model: &Model<'_>,
    params: &SeparationParams,
    start: &FlightState,
    integrator: Integrator,
    record: bool,
) -> Result<Outcome, SimError> {
    let phase = PhaseName::Separation;
    let n = model.spring_count();
    let t0 = start.time_s;
    let t_limit = t0 + params.max_duration_s;
    let mut y = model.initial_bodies();
    let traj = crate::dynamics::planar::to_state(start);
    y[idx::TX..].copy_from_slice(&traj[..4]);
    let y0 = y;
    let mut t = t0;

    let mut released: Vec<bool> = model.delay.iter().map(|d| *d <= 0.0).collect();
    let mut active = vec![false; n];
    // Free springs whose pad went within x_m of the face plane beyond the face's rim: they
    // watch for the gap rising back above x_m before a touch is possible again.
    let mut outside = vec![false; n];
    let mut rim_passes = 0;
    let mut on_gap = vec![0.0; n];
    let mut on_time = vec![t0; n];
    let mut contacts = Vec::new();
    let mut work = 0.0;
    let pin_stop = model.kind == SeparationModel::PinStop;
    for j in 0..n {
        if released[j] {
            let g = model.gap(j, &y);
            active[j] = !pin_stop || g < model.x_m;
            if active[j] {
                on_gap[j] = g;
            }
        }
    }
    let springs_in_contact_start = active.iter().filter(|a| **a).count();

    // Event functions that do not depend on the contact set.
    let x_m = model.x_m;
    let gap_fns: Vec<EventFn<'_>> = (0..n)
        .map(|j| Box::new(move |_t: f64, y: &[f64; N]| model.gap(j, y) - x_m) as Box<_>)
        .collect();
    let release_fns: Vec<EventFn<'_>> = (0..n)
        .map(|j| {
            let t_rel = t0 + model.delay[j];
            Box::new(move |t: f64, _y: &[f64; N]| t - t_rel) as Box<_>
        })
        .collect();
    // Paper model: x_p + x_b of eq 7 (x_p(0) = R sin α0, x_b(0) = 0) is X_p − X_b here.
    let paper_end = move |_t: f64, y: &[f64; N]| y[idx::XP] - y[idx::XB] - x_m;
    let clearance = |_t: f64, y: &[f64; N]| model.clearance(y);

    let rows = if record {
        ((params.max_duration_s.min(5.0)) / params.output_interval_s) as usize
    } else {
        0
    };
    let mut history = History::with_capacity(&HISTORY_COLUMNS, rows);
    let mut min_gap = f64::INFINITY;
    // Last loss of contact (pin-stop): time, state, history length.
    let mut last_free: Option<(f64, [f64; N], usize)> = None;
    let mut segments = 0;
    let mut rhs_evaluations = 0;
    let mut events: Vec<Event<'_, N, SeparationEvent>> = Vec::with_capacity(2 * n + 2);

    loop {
        segments += 1;
        if segments > MAX_SEGMENTS {
            return Err(SimError::Model {
                phase,
                time_s: t,
                message: format!("more than {MAX_SEGMENTS} contact changes"),
                state: format!("{y:?}"),
            });
        }
        let all_free = pin_stop && released.iter().all(|r| *r) && !active.iter().any(|a| *a);
        events.clear();
        for j in 0..n {
            if pin_stop && released[j] {
                let (name, direction) = if active[j] {
                    (SeparationEvent::Stop, Direction::Rising)
                } else if outside[j] {
                    (SeparationEvent::Leave, Direction::Rising)
                } else {
                    (SeparationEvent::Touch, Direction::Falling)
                };
                events.push(Event {
                    name,
                    function: &*gap_fns[j],
                    direction,
                    action: EventAction::Stop,
                });
            }
            if !released[j] {
                events.push(Event {
                    name: SeparationEvent::Release,
                    function: &*release_fns[j],
                    direction: Direction::Rising,
                    action: EventAction::Stop,
                });
            }
        }
        if !pin_stop {
            if paper_end(t, &y) >= 0.0 {
                // x0 ≥ 2 x_m: the skew alone already opens the joint by x_m.
                last_free = Some((t, y, history.len()));
                break;
            }
            events.push(Event {
                name: SeparationEvent::RelativeDisplacement,
                function: &paper_end,
                direction: Direction::Rising,
                action: EventAction::Stop,
            });
        }
        if all_free {
            if model.clearance(&y) > 0.0 {
                // Already out of reach (can only happen when nothing ever pushed).
                break;
            }
            events.push(Event {
                name: SeparationEvent::OutOfReach,
                function: &clearance,
                direction: Direction::Rising,
                action: EventAction::Stop,
            });
        }
        let active_now = &active;
        let rhs = |_t: f64, y: &[f64; N], dy: &mut [f64; N]| model.derivatives(active_now, y, dy);
        let mut sampler = Sampler {
            model,
            released: &released,
            active: active_now,
            x0: (y0[idx::XP], y0[idx::XB]),
            history: &mut history,
            min_gap: &mut min_gap,
        };
        // The free-flight look-ahead is not recorded (it is discarded unless a spring touches
        // again, and then it is integrated once more, recorded, to that touch).
        let recorded = record && !all_free;
        let output = if recorded {
            Output::Interval(params.output_interval_s)
        } else {
            Output::None
        };
        let mut sol = segment(
            integrator.after(rhs_evaluations),
            rhs,
            t,
            y,
            t_limit,
            &events,
            output,
            |t, y: &[f64; N]| sampler.sample(t, y),
        )
        .map_err(|source| SimError::Integration { phase, source })?;
        rhs_evaluations += sol.stats.rhs_evaluations;
        if record && all_free {
            if let Termination::Event {
                name: SeparationEvent::Touch,
                ..
            } = sol.termination
            {
                sol = segment(
                    integrator.after(rhs_evaluations),
                    rhs,
                    t,
                    y,
                    t_limit,
                    &events,
                    Output::Interval(params.output_interval_s),
                    |t, y: &[f64; N]| sampler.sample(t, y),
                )
                .map_err(|source| SimError::Integration { phase, source })?;
                rhs_evaluations += sol.stats.rhs_evaluations;
            }
        }
        t = sol.t;
        y = sol.y;
        let name = match sol.termination {
            Termination::EndTime => {
                return Err(SimError::Model {
                    phase,
                    time_s: t,
                    message: format!(
                        "the separation did not end within separation.max_duration_s = {} s",
                        params.max_duration_s
                    ),
                    state: format!("{y:?}"),
                });
            }
            Termination::Event { name, .. } => name,
        };
        if name == SeparationEvent::RelativeDisplacement {
            for j in 0..n {
                if active[j] {
                    let g = model.gap(j, &y);
                    work += model.spring_potential(j, on_gap[j]) - model.spring_potential(j, g);
                    contacts.push(ContactInterval {
                        spring: j,
                        start_s: on_time[j],
                        end_s: t,
                        gap_start_m: on_gap[j],
                        gap_end_m: g,
                    });
                }
            }
            last_free = Some((t, y, history.len()));
            break;
        }
        if name == SeparationEvent::OutOfReach {
            break;
        }
        // Update the release and contact sets at (t, y).
        let (mut went_on, mut went_off) = (false, false);
        for j in 0..n {
            if !released[j] && t >= t0 + model.delay[j] - 1e-12 {
                released[j] = true;
                if !pin_stop {
                    active[j] = true;
                    on_gap[j] = model.gap(j, &y);
                    on_time[j] = t;
                }
            }
            if !pin_stop || !released[j] {
                continue;
            }
            let g = model.gap(j, &y);
            let want = if g < x_m - CONTACT_TOLERANCE_M {
                true
            } else if g > x_m + CONTACT_TOLERANCE_M {
                false
            } else {
                let rate = model.gap_rate(j, &y);
                if rate < 0.0 {
                    true
                } else if rate > 0.0 {
                    false
                } else {
                    active[j]
                }
            };
            if outside[j] {
                // Beyond the rim: free until the gap is back above x_m.
                if g > x_m - CONTACT_TOLERANCE_M && model.gap_rate(j, &y) >= 0.0 {
                    outside[j] = false;
                }
                continue;
            }
            // A pad beyond the rim of the booster face cannot touch it.
            let want = if want
                && !active[j]
                && model.pad_lateral_on_face(j, &y).abs() > model.booster_radius_m
            {
                outside[j] = true;
                rim_passes += 1;
                false
            } else {
                want
            };
            if want != active[j] {
                if want {
                    went_on = true;
                    on_gap[j] = g;
                    on_time[j] = t;
                } else {
                    went_off = true;
                    work += model.spring_potential(j, on_gap[j]) - model.spring_potential(j, g);
                    contacts.push(ContactInterval {
                        spring: j,
                        start_s: on_time[j],
                        end_s: t,
                        gap_start_m: on_gap[j],
                        gap_end_m: g,
                    });
                }
                active[j] = want;
            }
        }
        if went_on {
            last_free = None;
        } else if went_off && !active.iter().any(|a| *a) {
            // Free: remember this instant; the look-ahead decides whether it is the end.
            last_free = Some((t, y, history.len()));
        }
    }
    let (t_end, y_end, len) = last_free.unwrap_or((t, y, history.len()));
    if record && len < history.len() {
        // Drop the look-ahead samples: the phase ends at the last loss of contact.
        let mut trimmed = History::with_capacity(&HISTORY_COLUMNS, len);
        for row in history.rows().take(len) {
            trimmed.push(row);
        }
        history = trimmed;
    }
    Ok(Outcome {
        t0,
        y0,
        t_end,
        y_end,
        spring_energy_j: work,
        springs_in_contact_start,
        springs_touched: {
            let mut touched = vec![false; n];
            for c in &contacts {
                touched[c.spring] = true;
            }
            touched.iter().filter(|t| **t).count()
        },
        contacts,
        min_gap_m: min_gap,
        rim_passes,
        segments,
        rhs_evaluations,
        history,
    })
}
