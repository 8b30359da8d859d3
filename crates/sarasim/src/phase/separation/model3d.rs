//! The separation in three dimensions (`[dynamics] model = "six_dof"`, pin-stop model): the
//! platform and the booster as rigid bodies with full inertia tensors
//! ([`two_body_3d`](crate::dynamics::two_body_3d)), N springs around the joint circle, the
//! skew about an axis at any azimuth, per-spring force scales, release delays and axis tilts.
//!
//! Geometry, in the platform's body axes (x to the nose, y right, z down): spring j sits at
//! the azimuth φ_j = 2π(j−1)/N on the joint circle, its pad at b_j = (−d_p, R sin φ_j,
//! −R cos φ_j) (spring 1 on top, at the planar y_1 = −R; φ grows towards +y). The skew: the
//! platform is turned by α0 = asin(x0 / 2R) about the tangent of the circle at the hinge
//! azimuth ψ, u = (0, cos ψ, sin ψ), with the hinge point (−d_p, R sin ψ, −R cos ψ) on the
//! booster face (ψ = 0: the planar skew about spring 1).
//!
//! Spring j's gap is the distance of its pad P_j from the booster face's plane,
//! x_j = (P_j − F_b)·a_b (F_b the face centre, a_b the booster's axis), as in the planar
//! model; its force (eq 8) F_j = s_j F_max (1 − x_j / x_max) acts along
//! d_j = R_b (cos δ_j, sin δ_j cos φ_j, sin δ_j sin φ_j): the face normal tilted by δ_j
//! towards the circle's tangent at the spring (δ_j = 0: the frictionless normal force). It
//! acts at P_j on both bodies, +F_j d_j on the platform and −F_j d_j on the booster, with the
//! moments (P_j − r) × F about each CG: momentum and angular momentum are conserved exactly.
//! Without tilts the forces are the gradient of Σ U_j(x_j) and the kinetic energy equals the
//! spring energy released; with tilts the tangential part does work on the relative sliding
//! of the pad, so the work is integrated as a state, dW/dt = Σ F_j d_j·(v_P,platform −
//! v_P,booster), and the kinetic energy equals W.
//!
//! A roll rate at release p₀ (`roll_rate_rad_s`) starts both bodies turning together about
//! the common axis e₁: ω = p₀ e₁ for each, each CG moving at ω × r, so that no point of one
//! body moves relative to the other; momentum and angular momentum then keep their (nonzero)
//! start values and the kinetic energy gained equals W.
//!
//! The stops, touches, releases, the look-ahead and the end are the planar model's event loop
//! ([`simulate`](super::simulate)), and the platform's trajectory over the Earth is carried
//! as there (the spring force's components in the pitch plane); the crossrange motion is
//! the platform's CG in S along −e₂.

use super::{HISTORY_COLUMNS, SeparationParams, SpringJoint};
use crate::dynamics::point_mass::PointMass;
use crate::dynamics::rigid_body::math::{add, cross, dot, mat_t_vec, mat_vec, norm, scale, sub};
use crate::dynamics::rigid_body::{
    InertiaError, InertiaTensor, Quaternion, Vec3, platform_inertia,
};
use crate::dynamics::two_body::Track;
use crate::dynamics::two_body_3d::{self, Body3d, TwoBodies3d, idx as bidx};
use crate::error::{FailureState, ModelFailure, SimError};
use crate::phase::{PhaseContext, PhaseName};
use crate::state::{Booster3d, BoosterState, FlightState, Motion3d, wrapped_deg};

/// Number of state components: the two bodies' 26, 4 for the platform's trajectory, 1 for
/// the springs' work.
pub const N3: usize = two_body_3d::N + 5;

/// Index of each state component: the two bodies' ([`two_body_3d::idx`]), then the
/// platform's trajectory and the springs' work.
pub mod idx3 {
    pub use crate::dynamics::two_body_3d::idx::*;
    /// Platform trajectory: downrange, m.
    pub const TX: usize = 26;
    /// Platform trajectory: altitude, m.
    pub const TH: usize = 27;
    /// Platform trajectory: horizontal velocity, m/s.
    pub const TU: usize = 28;
    /// Platform trajectory: vertical velocity (up), m/s.
    pub const TW: usize = 29;
    /// Work done by the springs on the bodies, J.
    pub const WORK: usize = 30;
}

/// The history columns in three dimensions: the planar ones (their pitch-plane projections,
/// but `pitch_rate_rad_s` and `booster_pitch_rate_rad_s` are the body rates q, as in the
/// six_dof entry's history), then the crossrange and the roll and yaw body rates.
pub const HISTORY_COLUMNS_3D: [&str; 22] = {
    let mut c = [""; 22];
    let mut k = 0;
    while k < HISTORY_COLUMNS.len() {
        c[k] = HISTORY_COLUMNS[k];
        k += 1;
    }
    c[18] = "crossrange_m";
    c[19] = "roll_rate_rad_s";
    c[20] = "yaw_rate_rad_s";
    c[21] = "booster_roll_rate_rad_s";
    c
};

/// The separation dynamics in three dimensions with its parameters resolved.
#[derive(Clone, Debug)]
pub struct SeparationDynamics3d<'a> {
    /// The two bodies' masses and inertia tensors.
    pub bodies: TwoBodies3d,
    /// Joint radius R, m.
    pub radius_m: f64,
    /// Booster face radius, m.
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
    /// Pad of each spring in the platform's body axes, m.
    pub pads: Vec<Vec3>,
    /// Force direction of each spring in the booster's body axes (unit).
    pub directions: Vec<Vec3>,
    /// Force scale of each spring.
    pub scale: Vec<f64>,
    /// Release delay of each spring, s.
    pub delay: Vec<f64>,
    /// Initial skew α0, rad.
    pub alpha0: f64,
    /// Azimuth ψ of the skew's hinge on the joint circle, rad.
    pub skew_azimuth_rad: f64,
    /// Roll rate of the stack at release about the common axis e₁, rad/s.
    pub roll_rate_rad_s: f64,
    /// Platform trajectory model.
    pub trajectory: PointMass<'a>,
    /// Angle of the separation axis above the local horizontal at the start, rad.
    pub beta0: f64,
    /// Downrange at the start, m.
    pub x0_downrange_m: f64,
    /// Crossrange at the start, m.
    pub crossrange0_m: f64,
    /// Crossrange velocity at the start (the start state's 3-D part, else 0), m/s.
    pub crossrange_velocity0_m_s: f64,
    /// The platform CG's initial e₂ coordinate, m.
    pub cg0_e2_m: f64,
}

/// How far beyond the booster face's rim a pad still touches the face, m: a pad's own size
/// (1 mm), above the skew's sub-millimetre carry of the rim pads (see `booster_face_radius_m`).
pub const RIM_ALLOWANCE_M: f64 = 1e-3;

impl<'a> SeparationDynamics3d<'a> {
    /// Resolves the parameters against the platform and booster of `ctx`.
    pub fn new(
        ctx: &PhaseContext<'a>,
        params: &SeparationParams,
        start: &FlightState,
    ) -> Result<Self, SimError> {
        let bad = |reason| SimError::Model {
            phase: PhaseName::Separation,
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
        let inertia = |body, i: Result<InertiaTensor, InertiaError>| {
            i.map_err(|e| {
                bad(ModelFailure::Inertia {
                    body,
                    reason: e.message(),
                })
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
        let phi = |j: usize| std::f64::consts::TAU * j as f64 / n as f64;
        let pads = (0..n)
            .map(|j| [-d_p, r * phi(j).sin(), -r * phi(j).cos()])
            .collect();
        let directions = params
            .springs
            .iter()
            .enumerate()
            .map(|(j, s)| {
                let (sd, cd) = s.tilt_rad.sin_cos();
                let (sp, cp) = phi(j).sin_cos();
                [cd, sd * cp, sd * sp]
            })
            .collect();
        let mut model = Self {
            bodies: TwoBodies3d {
                m_p: p.mass_kg,
                m_b: booster.mass_kg,
                i_p,
                i_b,
            },
            radius_m: r,
            booster_radius_m: booster.radius_m.max(r),
            d_p,
            d_b: params
                .booster_cg_to_joint_m
                .unwrap_or(booster.cg_from_front_m),
            f_max: params.spring_force_n,
            x_max: params.compression_m,
            x_m: params.stroke_m,
            pads,
            directions,
            scale: params.springs.iter().map(|s| s.force_scale).collect(),
            delay: params.springs.iter().map(|s| s.release_delay_s).collect(),
            alpha0: (params.offset_m / (2.0 * r)).asin(),
            skew_azimuth_rad: params.skew_azimuth_rad,
            roll_rate_rad_s: params.roll_rate_rad_s,
            trajectory: PointMass::platform(
                ctx.environment,
                ctx.platform,
                params.trajectory_drag_coefficient,
            ),
            beta0: start.pitch_rad,
            x0_downrange_m: start.downrange_m,
            crossrange0_m: start.crossrange_m,
            crossrange_velocity0_m_s: start.motion_3d.map_or(0.0, |m| m.crossrange_velocity_m_s),
            cg0_e2_m: 0.0,
        };
        model.cg0_e2_m = model.initial_bodies()[bidx::RP + 1];
        Ok(model)
    }

    /// The bodies' part of the initial state: the platform turned by α0 about the tangent at
    /// the hinge azimuth ψ, the hinge point on the booster face, whose centre is at the origin.
    pub fn initial_bodies(&self) -> [f64; N3] {
        let mut y = [0.0; N3];
        let (sp, cp) = self.skew_azimuth_rad.sin_cos();
        let q = Quaternion::from_axis_angle([0.0, cp, sp], self.alpha0);
        let circle = [0.0, self.radius_m * sp, -self.radius_m * cp];
        let hinge = [-self.d_p, circle[1], circle[2]];
        let cg = sub(circle, mat_vec(&q.rotation_matrix(), hinge));
        two_body_3d::set_body(&mut y, bidx::RP, cg, [0.0; 3], q, [0.0; 3]);
        let booster = [-self.d_b, 0.0, 0.0];
        two_body_3d::set_body(
            &mut y,
            bidx::RB,
            booster,
            [0.0; 3],
            Quaternion::IDENTITY,
            [0.0; 3],
        );
        if self.roll_rate_rad_s != 0.0 {
            // the stack turning as one about e₁: ω = p e₁ for both, each CG at ω × r, so no
            // point of one body moves relative to the other
            let spin = [self.roll_rate_rad_s, 0.0, 0.0];
            let w_p = mat_t_vec(&q.rotation_matrix(), spin);
            two_body_3d::set_body(&mut y, bidx::RP, cg, cross(spin, cg), q, w_p);
            two_body_3d::set_body(
                &mut y,
                bidx::RB,
                booster,
                cross(spin, booster),
                Quaternion::IDENTITY,
                spin,
            );
        }
        y
    }

    /// Face centre F_b and normal a_b of the booster.
    #[inline]
    fn face(b: &Body3d, d_b: f64) -> (Vec3, Vec3) {
        (b.point([d_b, 0.0, 0.0]), b.axis([1.0, 0.0, 0.0]))
    }

    /// The gap of the pad at `pad` (S) from the face.
    #[inline]
    fn gap_at(pad: Vec3, face: (Vec3, Vec3)) -> f64 {
        dot(sub(pad, face.0), face.1)
    }

    /// Rate of the distance of the platform point at body coordinates `b` from the face
    /// plane, m/s: (v_P − v_F)·a + (P − F)·(ω_b × a).
    fn point_gap_rate(&self, p: &Body3d, bo: &Body3d, b: Vec3) -> f64 {
        let rp = p.offset(b);
        let point = add(p.cg_m, rp);
        let (f, a) = Self::face(bo, self.d_b);
        let vp = p.point_velocity(rp);
        let vf = bo.point_velocity(sub(f, bo.cg_m));
        dot(sub(vp, vf), a) + dot(sub(point, f), cross(bo.rate_rad_s, a))
    }

    /// The springs' force on the platform, the moments on the platform and the booster (S)
    /// and the power they deliver to the pair.
    fn loads(&self, active: &[bool], y: &[f64; N3]) -> (Vec3, Vec3, Vec3, f64) {
        let (p, bo) = (two_body_3d::platform(y), two_body_3d::booster(y));
        let face = Self::face(&bo, self.d_b);
        let (mut f, mut mp, mut mb, mut power) = ([0.0; 3], [0.0; 3], [0.0; 3], 0.0);
        for (j, _) in active.iter().enumerate().filter(|(_, on)| **on) {
            let rp = p.offset(self.pads[j]);
            let pad = add(p.cg_m, rp);
            let mag = self.spring_force_at(j, Self::gap_at(pad, face));
            let fj = scale(bo.axis(self.directions[j]), mag);
            let rb = sub(pad, bo.cg_m);
            f = add(f, fj);
            mp = add(mp, cross(rp, fj));
            mb = add(mb, cross(rb, scale(fj, -1.0)));
            power += dot(fj, sub(p.point_velocity(rp), bo.point_velocity(rb)));
        }
        (f, mp, mb, power)
    }

    /// Eq 8 for spring j.
    #[inline]
    fn spring_force_at(&self, j: usize, gap: f64) -> f64 {
        self.scale[j] * self.f_max * (1.0 - gap / self.x_max)
    }

    /// Angle of the separation axis above the local horizontal at `y`'s trajectory, rad.
    pub fn axis_angle(&self, y: &[f64; N3]) -> f64 {
        self.beta0
            + (self.trajectory.horizon_turn_rad(y[idx3::TX])
                - self.trajectory.horizon_turn_rad(self.x0_downrange_m))
    }

    /// The rotation S → local horizontal (downrange, crossrange, up) with the separation
    /// axis at `beta` above the horizontal: e₁ = (cos β, 0, sin β), e₂ = −ĉ,
    /// e₃ = (sin β, 0, −cos β).
    pub fn frame_to_local(beta: f64) -> Quaternion {
        let (sb, cb) = beta.sin_cos();
        Quaternion::from_rotation_matrix(&[[cb, 0.0, sb], [0.0, -1.0, 0.0], [sb, 0.0, -cb]])
    }

    /// The platform's trajectory in `y`.
    pub fn track(&self, y: &[f64; N3]) -> Track {
        Track::of(&y[idx3::TX..])
    }

    /// The springs' work on the bodies so far, J.
    pub fn work_j(&self, y: &[f64; N3]) -> f64 {
        y[idx3::WORK]
    }

    /// Relative velocity of the CGs along the separation axis, m/s.
    pub fn relative_velocity(&self, y: &[f64; N3]) -> f64 {
        two_body_3d::platform(y).velocity_m_s[0] - two_body_3d::booster(y).velocity_m_s[0]
    }

    /// Crossrange of the platform (its CG's displacement along −e₂ from the start added to
    /// the start's), m, and its crossrange velocity, m/s.
    pub fn crossrange(&self, y: &[f64; N3]) -> (f64, f64) {
        (
            self.crossrange0_m - (y[bidx::RP + 1] - self.cg0_e2_m),
            self.crossrange_velocity0_m_s - y[bidx::VP + 1],
        )
    }

    /// Distance of the platform's base centre ahead of the booster face along its normal, m,
    /// and its rate, m/s.
    pub fn joint_opening(&self, y: &[f64; N3]) -> (f64, f64) {
        let (p, bo) = (two_body_3d::platform(y), two_body_3d::booster(y));
        let base = [-self.d_p, 0.0, 0.0];
        (
            Self::gap_at(p.point(base), Self::face(&bo, self.d_b)),
            self.point_gap_rate(&p, &bo, base),
        )
    }

    /// The hand-over state at (t, y): the planar fields as the pitch-plane projection and
    /// the platform's [`Motion3d`].
    pub fn flight_state(&self, t: f64, y: &[f64; N3]) -> FlightState {
        let (p, bo) = (two_body_3d::platform(y), two_body_3d::booster(y));
        let track = self.track(y);
        let (u, w) = (track.horizontal_m_s, track.vertical_m_s);
        let beta = self.axis_angle(y);
        let to_local = Self::frame_to_local(beta);
        let local = (to_local * p.attitude).normalized();
        let nose = mat_vec(&local.rotation_matrix(), [1.0, 0.0, 0.0]);
        let (crossrange_m, crossrange_velocity_m_s) = self.crossrange(y);
        let (opening, opening_rate) = self.joint_opening(y);
        let (d, v) = (sub(p.cg_m, bo.cg_m), sub(p.velocity_m_s, bo.velocity_m_s));
        FlightState {
            time_s: t,
            altitude_m: track.altitude_m,
            downrange_m: track.downrange_m,
            crossrange_m,
            velocity_m_s: u.hypot(w),
            flight_path_angle_rad: w.atan2(u),
            pitch_rad: nose[2].atan2(nose[0]),
            pitch_rate_rad_s: p.rate_rad_s[1],
            booster: Some(BoosterState {
                separation_distance_m: opening,
                separation_rate_m_s: opening_rate,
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
                    attitude_local: (to_local * bo.attitude).normalized().to_array(),
                    body_rate_rad_s: bo.rate_body_rad_s,
                    cg_offset_crossrange_m: -d[1],
                    cg_rate_crossrange_m_s: -v[1],
                }),
            }),
        }
    }
}

impl SpringJoint<N3> for SeparationDynamics3d<'_> {
    fn spring_count(&self) -> usize {
        self.pads.len()
    }

    fn release_delay_s(&self, j: usize) -> f64 {
        self.delay[j]
    }

    fn pin_stop(&self) -> bool {
        true
    }

    fn stroke_m(&self) -> f64 {
        self.x_m
    }

    /// The face's radius for the rim test (a pad beyond it cannot touch), widened by
    /// `RIM_ALLOWANCE_M`: with the booster's radius equal to the joint's (the default) the
    /// pads sit on the rim, and the skew's turn about the hinge tangent carries those near the
    /// hinge up to R (1 − cos α0)-order distances (0.08 mm at x0 = 39 mm) beyond its circle, so
    /// that a spring released late (a release delay) would never touch.
    fn booster_face_radius_m(&self) -> f64 {
        self.booster_radius_m + RIM_ALLOWANCE_M
    }

    fn initial_state(&self, start: &FlightState) -> [f64; N3] {
        let mut y = self.initial_bodies();
        let traj = crate::dynamics::planar::to_state(start);
        y[idx3::TX..idx3::WORK].copy_from_slice(&traj[..4]);
        y
    }

    fn gap(&self, j: usize, y: &[f64; N3]) -> f64 {
        let (p, bo) = (two_body_3d::platform(y), two_body_3d::booster(y));
        Self::gap_at(p.point(self.pads[j]), Self::face(&bo, self.d_b))
    }

    fn gap_rate(&self, j: usize, y: &[f64; N3]) -> f64 {
        let (p, bo) = (two_body_3d::platform(y), two_body_3d::booster(y));
        self.point_gap_rate(&p, &bo, self.pads[j])
    }

    fn pad_lateral_on_face(&self, j: usize, y: &[f64; N3]) -> f64 {
        let (p, bo) = (two_body_3d::platform(y), two_body_3d::booster(y));
        let (f, a) = Self::face(&bo, self.d_b);
        let d = sub(p.point(self.pads[j]), f);
        norm(sub(d, scale(a, dot(d, a))))
    }

    fn spring_force(&self, j: usize, gap: f64) -> f64 {
        self.spring_force_at(j, gap)
    }

    fn spring_potential(&self, j: usize, gap: f64) -> f64 {
        let d = self.x_max - gap;
        self.scale[j] * self.f_max * d * d / (2.0 * self.x_max)
    }

    fn relative_displacement(&self, y: &[f64; N3]) -> f64 {
        y[bidx::RP] - y[bidx::RB]
    }

    fn clearance(&self, y: &[f64; N3]) -> f64 {
        let d = norm(sub(
            two_body_3d::platform(y).cg_m,
            two_body_3d::booster(y).cg_m,
        ));
        super::simulate::reach_clearance(
            d,
            self.d_p,
            self.d_b,
            self.radius_m,
            self.booster_radius_m,
            self.x_m,
        )
    }

    fn derivatives(&self, active: &[bool], y: &[f64; N3], dy: &mut [f64; N3]) {
        let (f, mp, mb, power) = self.loads(active, y);
        self.bodies.rigid_derivatives(y, f, mp, mb, dy);
        // the force's pitch-plane components on the platform's trajectory:
        // e₁ = (cos β, sin β), e₃ = (sin β, −cos β) in (horizontal, up)
        let (sb, cb) = self.axis_angle(y).sin_cos();
        let extra = (
            (f[0] * cb + f[2] * sb) / self.bodies.m_p,
            (f[0] * sb - f[2] * cb) / self.bodies.m_p,
        );
        self.trajectory.derivatives(
            &y[idx3::TX..idx3::WORK],
            extra,
            &mut dy[idx3::TX..idx3::WORK],
        );
        dy[idx3::WORK] = power;
    }

    fn columns(&self) -> &'static [&'static str] {
        &HISTORY_COLUMNS_3D
    }

    fn axial_positions(&self, y: &[f64; N3]) -> (f64, f64) {
        (y[bidx::RP], y[bidx::RB])
    }

    fn history_row(
        &self,
        t: f64,
        y: &[f64; N3],
        x0: (f64, f64),
        gap_min_m: f64,
        springs_in_contact: f64,
        spring_force_n: f64,
        row: &mut [f64],
    ) {
        let (p, bo) = (two_body_3d::platform(y), two_body_3d::booster(y));
        let track = self.track(y);
        let (u, w) = (track.horizontal_m_s, track.vertical_m_s);
        let gamma = w.atan2(u);
        let local = (Self::frame_to_local(self.axis_angle(y)) * p.attitude).normalized();
        let nose = mat_vec(&local.rotation_matrix(), [1.0, 0.0, 0.0]);
        let pitch = nose[2].atan2(nose[0]);
        let (crossrange, _) = self.crossrange(y);
        row.copy_from_slice(&[
            t,
            track.altitude_m,
            track.downrange_m,
            u.hypot(w),
            wrapped_deg(gamma),
            wrapped_deg(pitch),
            wrapped_deg(pitch - gamma),
            p.rate_body_rad_s[1],
            p.cg_m[0] - x0.0,
            bo.cg_m[0] - x0.1,
            p.velocity_m_s[0],
            bo.velocity_m_s[0],
            wrapped_deg(p.pitch_from_axis_rad()),
            wrapped_deg(bo.pitch_from_axis_rad()),
            bo.rate_body_rad_s[1],
            gap_min_m,
            springs_in_contact,
            spring_force_n,
            crossrange,
            p.rate_body_rad_s[0],
            p.rate_body_rad_s[2],
            bo.rate_body_rad_s[0],
        ]);
    }
}
