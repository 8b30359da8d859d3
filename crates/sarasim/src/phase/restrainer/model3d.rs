//! The restrainer in three dimensions (`[dynamics] model = "six_dof"`, tether model): the
//! platform and the booster as rigid bodies with full inertia tensors
//! ([`two_body_3d`](crate::dynamics::two_body_3d)), the cord between its attachment points A
//! (platform) and B (booster), each a body-fixed point.
//!
//! The planar attachment (a, b) (a along the axis, b across in the pitch plane) is the body
//! point (a, 0, b) (body axes x to the nose, y right, z down). With L = |B − A|, n the unit
//! vector A → B and the extension e = L − (L_0 + l_t), the cord law is the planar tether's:
//! tension 0 when slack, k e while elastic, F_R while tearing (dl_t/dt = dL/dt), released when
//! l_t reaches l_R. The tension acts as T n on the platform at A and −T n on the booster at
//! B, with the moments (A − r_p) × T n and (B − r_b) × (−T n) about the CGs: momentum and
//! angular momentum about the common CG are conserved exactly. The cord's work on the bodies,
//! dW/dt = T n·(v_A − v_B) = −T dL/dt, is integrated as a state: the kinetic energy changes by
//! W.
//!
//! The frame S is the 3-D separation's (e₁ the separation axis, e₃ the planar y, e₂ = e₃ × e₁),
//! fixed at the start with the separation axis at β0 above the local horizontal; the
//! platform's trajectory over the Earth is carried as there (the cord force's components in
//! the pitch plane), and the crossrange is the platform's CG motion along −e₂.
//!
//! Not modelled in three dimensions: the contact between the bodies (the planar tether's
//! impacts): the phase tracks how far the platform's base centre goes behind the booster's face
//! while the two are side by side and warns when it does.

use super::{HISTORY_COLUMNS, RestrainerParams};
use crate::dynamics::point_mass::PointMass;
use crate::dynamics::rigid_body::math::{add, cross, dot, mat_t_vec, mat_vec, norm, scale, sub};
use crate::dynamics::rigid_body::{
    InertiaError, InertiaTensor, Quaternion, Vec3, platform_inertia,
};
use crate::dynamics::two_body::Track;
use crate::dynamics::two_body_3d::{self, Body3d, TwoBodies3d, idx as bidx};
use crate::error::{FailureState, ModelFailure, SimError};
use crate::phase::contact::Outline;
use crate::phase::separation::SeparationDynamics3d;
use crate::phase::{PhaseContext, PhaseName};
use crate::state::{Booster3d, BoosterState, FlightState, Motion3d, wrapped_deg};

pub use super::model::Regime;

/// Number of state components: the two bodies' 26, the torn length, 4 for the platform's
/// trajectory, 1 for the cord's work.
pub const N3: usize = two_body_3d::N + 6;

/// Index of each state component: the two bodies' ([`two_body_3d::idx`]), then the torn
/// length, the platform's trajectory and the cord's work.
pub mod idx3 {
    pub use crate::dynamics::two_body_3d::idx::*;
    /// Torn length l_t, m.
    pub const TORN: usize = 26;
    /// Platform trajectory: downrange, m.
    pub const TX: usize = 27;
    /// Platform trajectory: altitude, m.
    pub const TH: usize = 28;
    /// Platform trajectory: horizontal velocity, m/s.
    pub const TU: usize = 29;
    /// Platform trajectory: vertical velocity (up), m/s.
    pub const TW: usize = 30;
    /// Work done by the cord on the bodies, J.
    pub const WORK: usize = 31;
}

/// The history columns in three dimensions: the planar ones (their pitch-plane projections;
/// `pitch_rate_rad_s` and `booster_pitch_rate_rad_s` are the body rates q), then the
/// crossrange and the roll and yaw body rates, under the 3-D separation's names.
pub const HISTORY_COLUMNS_3D: [&str; 21] = {
    let mut c = [""; 21];
    let mut k = 0;
    while k < HISTORY_COLUMNS.len() {
        c[k] = HISTORY_COLUMNS[k];
        k += 1;
    }
    c[17] = "crossrange_m";
    c[18] = "roll_rate_rad_s";
    c[19] = "yaw_rate_rad_s";
    c[20] = "booster_roll_rate_rad_s";
    c
};

/// The cord's loads on the two bodies in three dimensions.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CordLoads3d {
    /// Force on the platform (the booster gets the opposite), S components, N.
    pub force_p: Vec3,
    /// Moment on the platform about its CG, S components, N m.
    pub moment_p: Vec3,
    /// Moment on the booster about its CG, S components, N m.
    pub moment_b: Vec3,
    /// Cord tension, N.
    pub tension_n: f64,
    /// Rate of the torn length, m/s.
    pub torn_rate_m_s: f64,
    /// Power of the cord on the pair, W.
    pub power_w: f64,
}

/// The restrainer dynamics in three dimensions with its parameters resolved.
#[derive(Clone, Copy, Debug)]
pub struct RestrainerDynamics3d<'a> {
    /// The two bodies' masses and inertia tensors.
    pub bodies: TwoBodies3d,
    /// F_R, N.
    pub force_n: f64,
    /// l_R, m.
    pub tear_length_m: f64,
    /// k, N/m.
    pub stiffness_n_m: f64,
    /// L_0, m.
    pub free_length_m: f64,
    /// A in platform body axes from its CG, m.
    pub attach_p: Vec3,
    /// B in booster body axes from its CG, m.
    pub attach_b: Vec3,
    /// Platform trajectory.
    pub trajectory: PointMass<'a>,
    /// Angle of e₁ above the local horizontal at the start, rad.
    pub beta0: f64,
    /// Downrange at the start, m.
    pub x0_downrange_m: f64,
    /// Crossrange at the start, m.
    pub crossrange0_m: f64,
    /// Crossrange velocity at the start, m/s.
    pub crossrange_velocity0_m_s: f64,
    /// The platform CG's initial e₂ coordinate, m.
    pub cg0_e2_m: f64,
    /// Sum of the bodies' bounding radii (the planar contact's), m.
    pub reach_m: f64,
    /// Platform CG to its base plane, m.
    pub d_p: f64,
    /// Booster CG to its front face, m.
    pub d_b: f64,
    /// Sum of the platform's and the booster's radii, m.
    pub side_by_side_m: f64,
    /// The booster's length, m.
    pub booster_length_m: f64,
}

impl<'a> RestrainerDynamics3d<'a> {
    /// A, B in S, their offsets from the CGs, |AB| and the unit vector A → B.
    fn cord(&self, p: &Body3d, b: &Body3d) -> (Vec3, Vec3, f64, Vec3) {
        let ra = p.offset(self.attach_p);
        let rb = b.offset(self.attach_b);
        let d = sub(add(b.cg_m, rb), add(p.cg_m, ra));
        let l = norm(d);
        let n = if l > 0.0 {
            scale(d, 1.0 / l)
        } else {
            [-1.0, 0.0, 0.0]
        };
        (ra, rb, l, n)
    }

    /// |AB|, m.
    pub fn cord_distance(&self, y: &[f64; N3]) -> f64 {
        let (p, b) = (two_body_3d::platform(y), two_body_3d::booster(y));
        self.cord(&p, &b).2
    }

    /// d|AB|/dt, m/s.
    pub fn cord_rate(&self, y: &[f64; N3]) -> f64 {
        let (p, b) = (two_body_3d::platform(y), two_body_3d::booster(y));
        let (ra, rb, _, n) = self.cord(&p, &b);
        dot(sub(b.point_velocity(rb), p.point_velocity(ra)), n)
    }

    /// Extension e = |AB| − (L_0 + l_t), m.
    pub fn extension(&self, y: &[f64; N3]) -> f64 {
        self.cord_distance(y) - (self.free_length_m + y[idx3::TORN])
    }

    /// Torn length l_t, m.
    pub fn torn_length_m(&self, y: &[f64; N3]) -> f64 {
        y[idx3::TORN]
    }

    /// The cord's work on the bodies so far, J.
    pub fn work_j(&self, y: &[f64; N3]) -> f64 {
        y[idx3::WORK]
    }

    /// Relative velocity of the CGs along e₁ (platform minus booster), m/s.
    pub fn relative_velocity(y: &[f64; N3]) -> f64 {
        y[bidx::VP] - y[bidx::VB]
    }

    /// Distance of the bodies' CGs, m.
    pub fn cg_distance(y: &[f64; N3]) -> f64 {
        norm(sub(
            two_body_3d::platform(y).cg_m,
            two_body_3d::booster(y).cg_m,
        ))
    }

    /// Rate of the CG distance, m/s.
    pub fn distance_rate(y: &[f64; N3]) -> f64 {
        let (p, b) = (two_body_3d::platform(y), two_body_3d::booster(y));
        let d = sub(p.cg_m, b.cg_m);
        let l = norm(d);
        if l > 0.0 {
            dot(d, sub(p.velocity_m_s, b.velocity_m_s)) / l
        } else {
            0.0
        }
    }

    /// CG distance less the bodies' bounding radii, m (the planar contact's clearance).
    pub fn clearance(&self, y: &[f64; N3]) -> f64 {
        Self::cg_distance(y) - self.reach_m
    }

    /// Out of each other's reach: clear and not closing.
    pub fn out_of_reach(&self, y: &[f64; N3]) -> bool {
        self.clearance(y) >= 0.0 && Self::distance_rate(y) >= 0.0
    }

    /// How far the platform's base centre is ahead of the booster's face plane, m, when it is
    /// within the sum of the radii from the booster's axis and not behind the booster's aft
    /// end (else +∞).
    pub fn base_opening(&self, y: &[f64; N3]) -> f64 {
        let (p, b) = (two_body_3d::platform(y), two_body_3d::booster(y));
        let (f, a) = (b.point([self.d_b, 0.0, 0.0]), b.axis([1.0, 0.0, 0.0]));
        let d = sub(p.point([-self.d_p, 0.0, 0.0]), f);
        let along = dot(d, a);
        if along > -self.booster_length_m && norm(sub(d, scale(a, along))) < self.side_by_side_m {
            along
        } else {
            f64::INFINITY
        }
    }

    /// The platform's trajectory in `y`.
    pub fn track(&self, y: &[f64; N3]) -> Track {
        Track::of(&y[idx3::TX..idx3::WORK])
    }

    /// Angle of e₁ above the local horizontal, rad.
    pub fn axis_angle(&self, y: &[f64; N3]) -> f64 {
        self.beta0
            + (self.trajectory.horizon_turn_rad(y[idx3::TX])
                - self.trajectory.horizon_turn_rad(self.x0_downrange_m))
    }

    /// The cord's loads in `regime`.
    pub fn loads(&self, regime: Regime, y: &[f64; N3]) -> CordLoads3d {
        if matches!(regime, Regime::Slack | Regime::Released) {
            return CordLoads3d::default();
        }
        let (p, b) = (two_body_3d::platform(y), two_body_3d::booster(y));
        let (ra, rb, l, n) = self.cord(&p, &b);
        let tension = match regime {
            Regime::Elastic => self.stiffness_n_m * (l - self.free_length_m - y[idx3::TORN]),
            _ => self.force_n,
        };
        let fp = scale(n, tension);
        let rate = dot(sub(b.point_velocity(rb), p.point_velocity(ra)), n);
        CordLoads3d {
            force_p: fp,
            moment_p: cross(ra, fp),
            moment_b: cross(rb, scale(fp, -1.0)),
            tension_n: tension,
            torn_rate_m_s: if regime == Regime::Tearing { rate } else { 0.0 },
            power_w: -tension * rate,
        }
    }

    /// The platform's pitch body rate q and its rate q̇ (Euler's equations) in `regime`.
    pub fn pitch_rate_and_derivative(&self, regime: Regime, y: &[f64; N3]) -> (f64, f64) {
        let p = two_body_3d::platform(y);
        let l = self.loads(regime, y);
        let w = p.rate_body_rad_s;
        let dw = self
            .bodies
            .i_p
            .angular_acceleration(w, mat_t_vec(&p.rotation, l.moment_p));
        (w[1], dw[1])
    }

    /// dy/dt in `regime`.
    pub fn derivatives(&self, regime: Regime, y: &[f64; N3], dy: &mut [f64; N3]) {
        let l = self.loads(regime, y);
        self.bodies
            .rigid_derivatives(y, l.force_p, l.moment_p, l.moment_b, dy);
        dy[idx3::TORN] = l.torn_rate_m_s;
        let (sb, cb) = self.axis_angle(y).sin_cos();
        let f = l.force_p;
        let extra = (
            (f[0] * cb + f[2] * sb) / self.bodies.m_p,
            (f[0] * sb - f[2] * cb) / self.bodies.m_p,
        );
        self.trajectory.derivatives(
            &y[idx3::TX..idx3::WORK],
            extra,
            &mut dy[idx3::TX..idx3::WORK],
        );
        dy[idx3::WORK] = l.power_w;
    }

    /// Crossrange of the platform, m, and its crossrange velocity, m/s.
    pub fn crossrange(&self, y: &[f64; N3]) -> (f64, f64) {
        (
            self.crossrange0_m - (y[bidx::RP + 1] - self.cg0_e2_m),
            self.crossrange_velocity0_m_s - y[bidx::VP + 1],
        )
    }

    /// The platform's attitude relative to the local horizontal and its pitch (nose
    /// elevation), rad.
    fn local_attitude(&self, y: &[f64; N3], body: &Body3d) -> (Quaternion, f64) {
        let to_local = SeparationDynamics3d::frame_to_local(self.axis_angle(y));
        let local = (to_local * body.attitude).normalized();
        let nose = mat_vec(&local.rotation_matrix(), [1.0, 0.0, 0.0]);
        (local, nose[2].atan2(nose[0]))
    }

    /// The hand-over state at (t, y): the planar fields as the pitch-plane projection, the
    /// platform's and the booster's 3-D parts in [`Motion3d`].
    pub fn flight_state(&self, t: f64, y: &[f64; N3], mated_cg_distance_m: f64) -> FlightState {
        let (p, bo) = (two_body_3d::platform(y), two_body_3d::booster(y));
        let track = self.track(y);
        let (u, w) = (track.horizontal_m_s, track.vertical_m_s);
        let (local, pitch) = self.local_attitude(y, &p);
        let (booster_local, _) = self.local_attitude(y, &bo);
        let (crossrange_m, crossrange_velocity_m_s) = self.crossrange(y);
        let (d, v) = (sub(p.cg_m, bo.cg_m), sub(p.velocity_m_s, bo.velocity_m_s));
        FlightState {
            time_s: t,
            altitude_m: track.altitude_m,
            downrange_m: track.downrange_m,
            crossrange_m,
            velocity_m_s: u.hypot(w),
            flight_path_angle_rad: w.atan2(u),
            pitch_rad: pitch,
            pitch_rate_rad_s: p.rate_rad_s[1],
            booster: Some(BoosterState {
                separation_distance_m: d[0] - mated_cg_distance_m,
                separation_rate_m_s: v[0],
                pitch_rad: bo.pitch_from_axis_rad(),
                pitch_rate_rad_s: bo.rate_rad_s[1],
                platform_pitch_rad: p.pitch_from_axis_rad(),
                cg_offset_axial_m: d[0],
                cg_offset_lateral_m: d[2],
                cg_rate_axial_m_s: v[0],
                cg_rate_lateral_m_s: v[2],
            }),
            motion_3d: Some(Motion3d {
                attitude_local: local.to_array(),
                body_rate_rad_s: p.rate_body_rad_s,
                crossrange_velocity_m_s,
                booster: Some(Booster3d {
                    attitude_local: booster_local.to_array(),
                    body_rate_rad_s: bo.rate_body_rad_s,
                    cg_offset_crossrange_m: -d[1],
                    cg_rate_crossrange_m_s: -v[1],
                }),
            }),
        }
    }

    /// The history row at (t, y) in `regime`, with the residual acceleration (G_m, total) of
    /// `residual`, in [`HISTORY_COLUMNS_3D`]' order.
    pub fn history_row(
        &self,
        t: f64,
        y: &[f64; N3],
        regime: Regime,
        residual: (f64, f64),
    ) -> [f64; 21] {
        let (p, bo) = (two_body_3d::platform(y), two_body_3d::booster(y));
        let track = self.track(y);
        let (u, w) = (track.horizontal_m_s, track.vertical_m_s);
        let gamma = w.atan2(u);
        let (_, pitch) = self.local_attitude(y, &p);
        let (crossrange, _) = self.crossrange(y);
        [
            t,
            track.altitude_m,
            track.downrange_m,
            u.hypot(w),
            wrapped_deg(gamma),
            wrapped_deg(pitch),
            wrapped_deg(pitch - gamma),
            p.rate_body_rad_s[1],
            wrapped_deg(p.pitch_from_axis_rad()),
            wrapped_deg(bo.pitch_from_axis_rad()),
            bo.rate_body_rad_s[1],
            Self::cg_distance(y),
            Self::relative_velocity(y),
            self.loads(regime, y).tension_n,
            self.torn_length_m(y),
            residual.0,
            residual.1,
            crossrange,
            p.rate_body_rad_s[0],
            p.rate_body_rad_s[2],
            bo.rate_body_rad_s[0],
        ]
    }
}

/// A body in S from its planar motion: CG (x, y) → (x, 0, y), the attitude α a rotation about
/// e₂, the pitch rate ω the body rate q.
fn planar_body(y: &mut [f64], r: usize, cg: (f64, f64), v: (f64, f64), alpha: f64, omega: f64) {
    two_body_3d::set_body(
        y,
        r,
        [cg.0, 0.0, cg.1],
        [v.0, 0.0, v.1],
        Quaternion::from_axis_angle([0.0, 1.0, 0.0], alpha),
        [0.0, omega, 0.0],
    );
}

/// Sets up the model in three dimensions and its initial state (the tether model): from the
/// start's 3-D part when it has one (the 3-D separation's end), else from its planar fields
/// or `[restrainer.initial]` (in the pitch plane). Returns the model, the state, the
/// trajectory's start state and the mated CG distance.
pub fn setup_3d<'a>(
    ctx: &PhaseContext<'a>,
    params: &RestrainerParams,
    start: Option<&FlightState>,
) -> Result<(RestrainerDynamics3d<'a>, [f64; N3], FlightState, f64), SimError> {
    let phase = PhaseName::Restrainer;
    let t0 = start.map_or(0.0, |s| s.time_s);
    let bad = |reason, state| SimError::Model {
        phase,
        time_s: t0,
        reason,
        state,
    };
    let booster = ctx
        .booster
        .ok_or_else(|| bad(ModelFailure::NoBooster, FailureState::None))?;
    let p = ctx.platform;
    let inertia = |body, i: Result<InertiaTensor, InertiaError>| {
        i.map_err(|e| {
            bad(
                ModelFailure::Inertia {
                    body,
                    reason: e.message(),
                },
                FailureState::None,
            )
        })
    };
    let i_p = inertia("platform", platform_inertia(p))?;
    let i_b = inertia(
        "booster",
        InertiaTensor::axisymmetric(booster.roll_inertia_kg_m2, booster.pitch_inertia_kg_m2),
    )?;
    let d_p = params
        .platform_cg_to_joint_m
        .unwrap_or(p.length_m - p.cg_from_nose_m);
    let d_b = params
        .booster_cg_to_joint_m
        .unwrap_or(booster.cg_from_front_m);
    let attach_p = params.platform_attachment_m.unwrap_or([-d_p, 0.0]);
    let attach_b = params.booster_attachment_m.unwrap_or([d_b, 0.0]);
    let mut y = [0.0; N3];
    let (trajectory, beta0, mated, crossrange_velocity0);
    match (start, params.initial.as_ref()) {
        (Some(s), _) => {
            let b = s
                .booster
                .ok_or_else(|| bad(ModelFailure::NoBoosterInStart, FailureState::flight(*s)))?;
            beta0 = s.pitch_rad - b.platform_pitch_rad;
            mated = b.cg_offset_axial_m - b.separation_distance_m;
            trajectory = *s;
            match s.motion_3d.and_then(|m| m.booster.map(|b3| (m, b3))) {
                Some((m, b3)) => {
                    // the attitudes from the local horizontal into S (the frame at β0)
                    let from_local = SeparationDynamics3d::frame_to_local(beta0).conjugate();
                    let qp = (from_local * Quaternion::from_array(m.attitude_local)).normalized();
                    let qb = (from_local * Quaternion::from_array(b3.attitude_local)).normalized();
                    two_body_3d::set_body(
                        &mut y,
                        bidx::RP,
                        [
                            b.cg_offset_axial_m,
                            -b3.cg_offset_crossrange_m,
                            b.cg_offset_lateral_m,
                        ],
                        [0.0; 3],
                        qp,
                        m.body_rate_rad_s,
                    );
                    two_body_3d::set_body(
                        &mut y,
                        bidx::RB,
                        [0.0; 3],
                        [
                            -b.cg_rate_axial_m_s,
                            b3.cg_rate_crossrange_m_s,
                            -b.cg_rate_lateral_m_s,
                        ],
                        qb,
                        b3.body_rate_rad_s,
                    );
                    crossrange_velocity0 = m.crossrange_velocity_m_s;
                }
                None => {
                    planar_body(
                        &mut y,
                        bidx::RP,
                        (b.cg_offset_axial_m, b.cg_offset_lateral_m),
                        (0.0, 0.0),
                        b.platform_pitch_rad,
                        s.pitch_rate_rad_s,
                    );
                    planar_body(
                        &mut y,
                        bidx::RB,
                        (0.0, 0.0),
                        (-b.cg_rate_axial_m_s, -b.cg_rate_lateral_m_s),
                        b.pitch_rad,
                        b.pitch_rate_rad_s,
                    );
                    crossrange_velocity0 = s.motion_3d.map_or(0.0, |m| m.crossrange_velocity_m_s);
                }
            }
        }
        (None, Some(init)) => {
            let r = init.relative;
            mated = r.mated_cg_distance_m.unwrap_or(d_p + d_b);
            planar_body(
                &mut y,
                bidx::RP,
                (mated + r.x_p_m, 0.0),
                (r.v_p_m_s, 0.0),
                r.alpha_p_rad,
                r.omega_p_rad_s,
            );
            planar_body(
                &mut y,
                bidx::RB,
                (r.x_b_m, 0.0),
                (r.v_b_m_s, 0.0),
                r.alpha_b_rad,
                r.omega_b_rad_s,
            );
            trajectory = init.trajectory;
            beta0 = trajectory.pitch_rad - r.alpha_p_rad;
            crossrange_velocity0 = 0.0;
        }
        (None, None) => return Err(SimError::NoStartState { phase }),
    }
    let traj = crate::dynamics::planar::to_state(&trajectory);
    y[idx3::TX..idx3::WORK].copy_from_slice(&traj[..4]);
    let outline_p = Outline {
        fore_m: p.cg_from_nose_m,
        aft_m: d_p,
        radius_m: p.radius_m,
    };
    let outline_b = Outline {
        fore_m: d_b,
        aft_m: (booster.length_m - d_b).max(0.0),
        radius_m: booster.radius_m,
    };
    let mut model = RestrainerDynamics3d {
        bodies: TwoBodies3d {
            m_p: p.mass_kg,
            m_b: booster.mass_kg,
            i_p,
            i_b,
        },
        force_n: params.force_n,
        tear_length_m: params.tear_length_m,
        stiffness_n_m: params.stiffness_n_m,
        free_length_m: 0.0,
        attach_p: [attach_p[0], 0.0, attach_p[1]],
        attach_b: [attach_b[0], 0.0, attach_b[1]],
        trajectory: PointMass::platform(
            ctx.environment,
            ctx.platform,
            params.trajectory_drag_coefficient,
        ),
        beta0,
        x0_downrange_m: trajectory.downrange_m,
        crossrange0_m: trajectory.crossrange_m,
        crossrange_velocity0_m_s: crossrange_velocity0,
        cg0_e2_m: y[bidx::RP + 1],
        reach_m: outline_p.bounding_radius_m() + outline_b.bounding_radius_m(),
        d_p,
        d_b,
        side_by_side_m: p.radius_m + booster.radius_m,
        booster_length_m: booster.length_m,
    };
    model.free_length_m = params
        .free_length_m
        .unwrap_or_else(|| model.cord_distance(&y));
    Ok((model, y, trajectory, mated))
}
