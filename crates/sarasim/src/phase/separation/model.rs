//! The separation dynamics with its parameters resolved: the springs' geometry and forces
//! (the loads on the two bodies of [`crate::dynamics::two_body`]), the joint opening.

use super::{HISTORY_COLUMNS, SeparationModel, SeparationParams, SpringJoint};
use crate::dynamics::point_mass::PointMass;
use crate::dynamics::two_body::{self, HandOver, Track, TwoBodies, rotate, torque};
use crate::error::{FailureState, ModelFailure, SimError};
use crate::phase::{PhaseContext, PhaseName};
use crate::state::{FlightState, wrapped_deg};

/// Number of state components: the two bodies' [`two_body::N`](crate::dynamics::two_body::N) and 4 for the platform's
/// trajectory.
pub const N: usize = two_body::N + 4;

/// Index of each state component: the two bodies' ([`two_body::idx`](crate::dynamics::two_body::idx)), then the platform's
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

/// The separation dynamics with its parameters resolved to numbers.
#[derive(Clone, Debug)]
pub struct SeparationDynamics<'a> {
    /// Which model.
    pub kind: SeparationModel,
    /// The two bodies' masses and pitch inertias.
    pub bodies: TwoBodies,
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

impl<'a> SeparationDynamics<'a> {
    /// Resolves the parameters against the platform and booster of `ctx`.
    pub fn new(
        ctx: &PhaseContext<'a>,
        params: &SeparationParams,
        start: &FlightState,
    ) -> Result<Self, SimError> {
        let phase = PhaseName::Separation;
        let bad = |reason| SimError::Model {
            phase,
            time_s: start.time_s,
            reason,
            state: FailureState::flight(*start),
        };
        let booster = ctx.booster.ok_or_else(|| bad(ModelFailure::NoBooster))?;
        let p = ctx.platform;
        let r = params.joint_radius_m.unwrap_or(p.radius_m);
        let n = params.springs.len();
        if n == 0 {
            return Err(bad(ModelFailure::NoSprings));
        }
        if !(params.offset_m >= 0.0 && params.offset_m <= 2.0 * r) {
            return Err(bad(ModelFailure::OffsetOutOfRange {
                offset_m: params.offset_m,
                max_m: 2.0 * r,
            }));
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
            bodies: TwoBodies {
                m_p: p.mass_kg,
                m_b: booster.mass_kg,
                j_p: p.pitch_inertia_kg_m2,
                j_b: booster.pitch_inertia_kg_m2,
            },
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
    pub(super) fn pad_lateral_on_face(&self, j: usize, y: &[f64; N]) -> f64 {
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
            + (self.trajectory.horizon_turn_rad(y[idx::TX])
                - self.trajectory.horizon_turn_rad(self.x0_downrange_m))
    }

    /// dy/dt with the springs flagged in `active` pushing.
    pub fn derivatives(&self, active: &[bool], y: &[f64; N], dy: &mut [f64; N]) {
        let (f, tau_p, tau_b) = self.loads(active, y);
        self.bodies.rigid_derivatives(y, f, tau_p, tau_b, dy);
        let extra = self.bodies.platform_accel_local(f, self.axis_angle(y));
        self.trajectory
            .derivatives(&y[idx::TX..], extra, &mut dy[idx::TX..]);
    }

    /// The initial state: the bodies of [`SeparationDynamics::initial_bodies`] and the platform's
    /// trajectory from the stack state `start`.
    pub fn initial_state(&self, start: &FlightState) -> [f64; N] {
        let mut y = self.initial_bodies();
        let traj = crate::dynamics::planar::to_state(start);
        y[idx::TX..].copy_from_slice(&traj[..4]);
        y
    }

    /// The platform's trajectory in `y`.
    pub fn track(&self, y: &[f64; N]) -> Track {
        Track::of(&y[idx::TX..])
    }

    /// Relative velocity along x (platform minus booster), m/s.
    pub fn relative_velocity(&self, y: &[f64; N]) -> f64 {
        two_body::cg_rate(y).0
    }

    /// The platform's CG ahead of the booster's along x, m (the paper model's x_p + x_b of
    /// eq 7, counting the initial R sin α0).
    pub fn relative_displacement(&self, y: &[f64; N]) -> f64 {
        two_body::cg_offset(y).0
    }

    /// The hand-over state at (t, y) of a separation from the stack state `start`.
    pub fn flight_state(&self, t: f64, y: &[f64; N], start: &FlightState) -> FlightState {
        two_body::flight_state(
            y,
            &HandOver {
                time_s: t,
                track: self.track(y),
                crossrange_m: start.crossrange_m,
                axis_angle_rad: self.axis_angle(y),
                separation_distance_m: self.joint_opening(y),
                separation_rate_m_s: self.joint_opening_rate(y),
                axial_offset_m: self.handover_offset_m,
            },
        )
    }

    /// Distance of the platform's base centre ahead of the booster face, along its normal, m.
    pub fn joint_opening(&self, y: &[f64; N]) -> f64 {
        let (r0x, r0y) = rotate(-self.d_p, 0.0, y[idx::AP]);
        let (f, a) = self.face(y);
        (y[idx::XP] + r0x - f.0) * a.0 + (y[idx::YP] + r0y - f.1) * a.1
    }

    /// Rate of [`SeparationDynamics::joint_opening`], m/s.
    pub(super) fn joint_opening_rate(&self, y: &[f64; N]) -> f64 {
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

    /// Clearance function of the pin-stop end test: CG distance − (d_p + R) − (d_b + R_b) − x_m
    /// ([`super::simulate::reach_clearance`]).
    pub(super) fn clearance(&self, y: &[f64; N]) -> f64 {
        let d = (y[idx::XP] - y[idx::XB]).hypot(y[idx::YP] - y[idx::YB]);
        super::simulate::reach_clearance(
            d,
            self.d_p,
            self.d_b,
            self.radius_m,
            self.booster_radius_m,
            self.x_m,
        )
    }
}

impl SpringJoint<N> for SeparationDynamics<'_> {
    fn spring_count(&self) -> usize {
        self.y.len()
    }

    fn release_delay_s(&self, j: usize) -> f64 {
        self.delay[j]
    }

    fn pin_stop(&self) -> bool {
        self.kind == SeparationModel::PinStop
    }

    fn stroke_m(&self) -> f64 {
        self.x_m
    }

    fn booster_face_radius_m(&self) -> f64 {
        self.booster_radius_m
    }

    fn initial_state(&self, start: &FlightState) -> [f64; N] {
        SeparationDynamics::initial_state(self, start)
    }

    fn gap(&self, j: usize, y: &[f64; N]) -> f64 {
        SeparationDynamics::gap(self, j, y)
    }

    fn gap_rate(&self, j: usize, y: &[f64; N]) -> f64 {
        SeparationDynamics::gap_rate(self, j, y)
    }

    fn pad_lateral_on_face(&self, j: usize, y: &[f64; N]) -> f64 {
        SeparationDynamics::pad_lateral_on_face(self, j, y)
    }

    fn spring_force(&self, j: usize, gap: f64) -> f64 {
        SeparationDynamics::spring_force(self, j, gap)
    }

    fn spring_potential(&self, j: usize, gap: f64) -> f64 {
        SeparationDynamics::spring_potential(self, j, gap)
    }

    fn relative_displacement(&self, y: &[f64; N]) -> f64 {
        SeparationDynamics::relative_displacement(self, y)
    }

    fn clearance(&self, y: &[f64; N]) -> f64 {
        SeparationDynamics::clearance(self, y)
    }

    fn derivatives(&self, active: &[bool], y: &[f64; N], dy: &mut [f64; N]) {
        SeparationDynamics::derivatives(self, active, y, dy);
    }

    fn columns(&self) -> &'static [&'static str] {
        &HISTORY_COLUMNS
    }

    fn axial_positions(&self, y: &[f64; N]) -> (f64, f64) {
        (two_body::platform(y).cg_m.0, two_body::booster(y).cg_m.0)
    }

    fn history_row(
        &self,
        t: f64,
        y: &[f64; N],
        x0: (f64, f64),
        gap_min_m: f64,
        springs_in_contact: f64,
        spring_force_n: f64,
        row: &mut [f64],
    ) {
        let track = self.track(y);
        let (p, b) = (two_body::platform(y), two_body::booster(y));
        let (u, w) = (track.horizontal_m_s, track.vertical_m_s);
        let gamma = w.atan2(u);
        let pitch = self.axis_angle(y) + p.attitude_rad;
        row.copy_from_slice(&[
            t,
            track.altitude_m,
            track.downrange_m,
            u.hypot(w),
            wrapped_deg(gamma),
            wrapped_deg(pitch),
            wrapped_deg(pitch - gamma),
            p.rate_rad_s,
            p.cg_m.0 - x0.0,
            b.cg_m.0 - x0.1,
            p.velocity_m_s.0,
            b.velocity_m_s.0,
            wrapped_deg(p.attitude_rad),
            wrapped_deg(b.attitude_rad),
            b.rate_rad_s,
            gap_min_m,
            springs_in_contact,
            spring_force_n,
        ]);
    }
}
