//! Two rigid bodies in the pitch plane, the platform and the booster, in a free-falling frame
//! that moves with the stack before separation: the equations of motion of the separation
//! (the paper's eqs 1-4) and of the restrainer. What pushes or pulls the bodies (the spring
//! pushers, the cord, the contact impulses) is the phase's: it comes in as a force on the
//! platform (the booster gets its reaction) and a torque on each body.
//!
//! Frame: x along the separation axis (the platform's axis before separation, nose
//! direction), y across it in the pitch plane, on the side that a nose-up pitch moves forward.
//! Both attitudes α_p, α_b are measured from x in the same sense, positive nose-up; a body
//! point at body coordinates (a, b) (a along the body axis, b across) sits at
//! C + [`rotate`]`(a, b, α)`.
//!
//! State ([`N`] = 12 components, [`idx`]): each body's CG position and velocity in the frame,
//! its attitude and pitch rate. A phase appends what it carries along (the platform's
//! trajectory over the Earth, the cord's torn length) after these.

use crate::state::{BoosterState, FlightState};

/// Number of state components of the two bodies.
pub const N: usize = 12;

/// Index of each state component.
pub mod idx {
    /// Platform CG, x (along the separation axis), m.
    pub const XP: usize = 0;
    /// Platform CG, y (across, pitch plane), m.
    pub const YP: usize = 1;
    /// Platform CG velocity, x, m/s.
    pub const VXP: usize = 2;
    /// Platform CG velocity, y, m/s.
    pub const VYP: usize = 3;
    /// Platform attitude α_p from the x axis, positive nose-up, rad.
    pub const AP: usize = 4;
    /// Platform pitch rate ω_p, rad/s.
    pub const WP: usize = 5;
    /// Booster CG, x, m.
    pub const XB: usize = 6;
    /// Booster CG, y, m.
    pub const YB: usize = 7;
    /// Booster CG velocity, x, m/s.
    pub const VXB: usize = 8;
    /// Booster CG velocity, y, m/s.
    pub const VYB: usize = 9;
    /// Booster attitude α_b, rad.
    pub const AB: usize = 10;
    /// Booster pitch rate ω_b, rad/s.
    pub const WB: usize = 11;
}

/// Rotates body coordinates (a along the axis, b across) by the attitude α into the frame:
/// (a cos α + b sin α, −a sin α + b cos α), so a point at b > 0 moves forward when α grows.
#[inline]
pub fn rotate(a: f64, b: f64, alpha: f64) -> (f64, f64) {
    let (s, c) = alpha.sin_cos();
    (a * c + b * s, -a * s + b * c)
}

/// Torque (positive nose-up) of force `f` applied at offset `r` from the CG: for a
/// displacement δα a body point moves by δα (r_y, −r_x), so τ = f_x r_y − f_y r_x.
#[inline]
pub fn torque(f: (f64, f64), r: (f64, f64)) -> f64 {
    f.0 * r.1 - f.1 * r.0
}

/// One body's planar motion in the frame: what the phases' loads, contacts, histories and
/// end states read of a two-body state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// CG position (x, y), m.
    pub cg_m: (f64, f64),
    /// CG velocity (x, y), m/s.
    pub velocity_m_s: (f64, f64),
    /// Attitude from the x axis, positive nose-up, rad.
    pub attitude_rad: f64,
    /// Pitch rate, rad/s.
    pub rate_rad_s: f64,
}

impl Body {
    /// The frame offset of the body point at body coordinates (a, b) from the CG.
    #[inline]
    pub fn offset(&self, a: f64, b: f64) -> (f64, f64) {
        rotate(a, b, self.attitude_rad)
    }

    /// Velocity of the material point at frame offset r from the CG: V + ω (r_y, −r_x).
    #[inline]
    pub fn point_velocity(&self, r: (f64, f64)) -> (f64, f64) {
        (
            self.velocity_m_s.0 + self.rate_rad_s * r.1,
            self.velocity_m_s.1 - self.rate_rad_s * r.0,
        )
    }
}

/// The platform's motion in a state laid out as [`idx`].
#[inline]
pub fn platform(y: &[f64]) -> Body {
    Body {
        cg_m: (y[idx::XP], y[idx::YP]),
        velocity_m_s: (y[idx::VXP], y[idx::VYP]),
        attitude_rad: y[idx::AP],
        rate_rad_s: y[idx::WP],
    }
}

/// The booster's motion in a state laid out as [`idx`].
#[inline]
pub fn booster(y: &[f64]) -> Body {
    Body {
        cg_m: (y[idx::XB], y[idx::YB]),
        velocity_m_s: (y[idx::VXB], y[idx::VYB]),
        attitude_rad: y[idx::AB],
        rate_rad_s: y[idx::WB],
    }
}

/// Writes both bodies' motion into the [`idx`] components of `y`.
pub fn set_bodies(y: &mut [f64], platform: &Body, booster: &Body) {
    y[idx::XP] = platform.cg_m.0;
    y[idx::YP] = platform.cg_m.1;
    y[idx::VXP] = platform.velocity_m_s.0;
    y[idx::VYP] = platform.velocity_m_s.1;
    y[idx::AP] = platform.attitude_rad;
    y[idx::WP] = platform.rate_rad_s;
    y[idx::XB] = booster.cg_m.0;
    y[idx::YB] = booster.cg_m.1;
    y[idx::VXB] = booster.velocity_m_s.0;
    y[idx::VYB] = booster.velocity_m_s.1;
    y[idx::AB] = booster.attitude_rad;
    y[idx::WB] = booster.rate_rad_s;
}

/// The platform's CG relative to the booster's (x, y), m.
#[inline]
pub fn cg_offset(y: &[f64]) -> (f64, f64) {
    (y[idx::XP] - y[idx::XB], y[idx::YP] - y[idx::YB])
}

/// The platform's CG velocity relative to the booster's (x, y), m/s.
#[inline]
pub fn cg_rate(y: &[f64]) -> (f64, f64) {
    (y[idx::VXP] - y[idx::VXB], y[idx::VYP] - y[idx::VYB])
}

/// The platform's trajectory over the Earth that a two-body phase carries after the bodies:
/// the state of [`PointMass`](crate::dynamics::point_mass::PointMass), [x, h, u, w].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Track {
    /// Downrange, m.
    pub downrange_m: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Horizontal velocity, m/s.
    pub horizontal_m_s: f64,
    /// Vertical velocity (up), m/s.
    pub vertical_m_s: f64,
}

impl Track {
    /// The track of a point-mass state [x, h, u, w] (the slice starts at x).
    #[inline]
    pub fn of(y: &[f64]) -> Self {
        Self {
            downrange_m: y[0],
            altitude_m: y[1],
            horizontal_m_s: y[2],
            vertical_m_s: y[3],
        }
    }
}

/// What a two-body phase hands over besides the bodies' motion: where the platform flies, and
/// the phase's own measures of the opening.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandOver {
    /// Mission time, s.
    pub time_s: f64,
    /// The platform's trajectory.
    pub track: Track,
    /// Crossrange (not integrated by the two-body phases), m.
    pub crossrange_m: f64,
    /// Angle of the separation axis above the local horizontal, rad.
    pub axis_angle_rad: f64,
    /// [`BoosterState::separation_distance_m`], m.
    pub separation_distance_m: f64,
    /// [`BoosterState::separation_rate_m_s`], m/s.
    pub separation_rate_m_s: f64,
    /// Added to the axial CG offset handed over, m.
    pub axial_offset_m: f64,
}

/// The hand-over [`FlightState`] of a two-body phase at `y`: the platform's trajectory and
/// attitude (the axis angle plus its tilt), and the booster relative to it.
pub fn flight_state(y: &[f64], h: &HandOver) -> FlightState {
    let (p, b) = (platform(y), booster(y));
    let (u, w) = (h.track.horizontal_m_s, h.track.vertical_m_s);
    let (d, v) = (cg_offset(y), cg_rate(y));
    FlightState {
        time_s: h.time_s,
        altitude_m: h.track.altitude_m,
        downrange_m: h.track.downrange_m,
        crossrange_m: h.crossrange_m,
        velocity_m_s: u.hypot(w),
        flight_path_angle_rad: w.atan2(u),
        pitch_rad: h.axis_angle_rad + p.attitude_rad,
        pitch_rate_rad_s: p.rate_rad_s,
        booster: Some(BoosterState {
            separation_distance_m: h.separation_distance_m,
            separation_rate_m_s: h.separation_rate_m_s,
            pitch_rad: b.attitude_rad,
            pitch_rate_rad_s: b.rate_rad_s,
            platform_pitch_rad: p.attitude_rad,
            cg_offset_axial_m: d.0 + h.axial_offset_m,
            cg_offset_lateral_m: d.1,
            cg_rate_axial_m_s: v.0,
            cg_rate_lateral_m_s: v.1,
        }),
        motion_3d: None,
    }
}

/// Masses and pitch inertias of the platform and the booster, for the rates and the
/// bookkeeping of any state whose first components are laid out as [`idx`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBodies {
    /// Platform mass, kg.
    pub m_p: f64,
    /// Booster mass, kg.
    pub m_b: f64,
    /// Platform pitch inertia, kg m².
    pub j_p: f64,
    /// Booster pitch inertia, kg m².
    pub j_b: f64,
}

impl TwoBodies {
    /// Rigid-body rates of the [`idx`] components (eqs 1-4 in the plane): the platform is pushed
    /// by `force_p` (x, y in the frame, N) and the booster by its reaction, with pitch torques
    /// `torque_p`, `torque_b` (N m). Only `dy[..N]` is written.
    pub fn rigid_derivatives(
        &self,
        y: &[f64],
        force_p: (f64, f64),
        torque_p: f64,
        torque_b: f64,
        dy: &mut [f64],
    ) {
        dy[idx::XP] = y[idx::VXP];
        dy[idx::YP] = y[idx::VYP];
        dy[idx::VXP] = force_p.0 / self.m_p;
        dy[idx::VYP] = force_p.1 / self.m_p;
        dy[idx::AP] = y[idx::WP];
        dy[idx::WP] = torque_p / self.j_p;
        dy[idx::XB] = y[idx::VXB];
        dy[idx::YB] = y[idx::VYB];
        dy[idx::VXB] = -force_p.0 / self.m_b;
        dy[idx::VYB] = -force_p.1 / self.m_b;
        dy[idx::AB] = y[idx::WB];
        dy[idx::WB] = torque_b / self.j_b;
    }

    /// Applies the impulse `f` (frame components, N s) on the platform at offset `r_p` from
    /// its CG, and its reaction on the booster at offset `r_b` from the booster's CG, to the
    /// velocities and rates in `y`.
    pub fn apply_impulse(&self, y: &mut [f64], f: (f64, f64), r_p: (f64, f64), r_b: (f64, f64)) {
        y[idx::VXP] += f.0 / self.m_p;
        y[idx::VYP] += f.1 / self.m_p;
        y[idx::WP] += (f.0 * r_p.1 - f.1 * r_p.0) / self.j_p;
        y[idx::VXB] -= f.0 / self.m_b;
        y[idx::VYB] -= f.1 / self.m_b;
        y[idx::WB] -= (f.0 * r_b.1 - f.1 * r_b.0) / self.j_b;
    }

    /// The platform's acceleration from `force_p` in local horizontal/up components, for the
    /// trajectory it rides on, with the separation axis at `axis_angle_rad` above the horizontal:
    /// e_x = (cos β, sin β), e_y = (sin β, −cos β) (the lower side).
    pub fn platform_accel_local(&self, force_p: (f64, f64), axis_angle_rad: f64) -> (f64, f64) {
        let (sb, cb) = axis_angle_rad.sin_cos();
        (
            (force_p.0 * cb + force_p.1 * sb) / self.m_p,
            (force_p.0 * sb - force_p.1 * cb) / self.m_p,
        )
    }

    /// Kinetic energy in the free-falling frame, J: ½ m v² + ½ J ω² summed over both bodies.
    pub fn kinetic_energy(&self, y: &[f64]) -> f64 {
        0.5 * self.m_p * (y[idx::VXP].powi(2) + y[idx::VYP].powi(2))
            + 0.5 * self.m_b * (y[idx::VXB].powi(2) + y[idx::VYB].powi(2))
            + 0.5 * self.j_p * y[idx::WP].powi(2)
            + 0.5 * self.j_b * y[idx::WB].powi(2)
    }

    /// Linear momentum (x, y), kg m/s.
    pub fn momentum(&self, y: &[f64]) -> (f64, f64) {
        (
            self.m_p * y[idx::VXP] + self.m_b * y[idx::VXB],
            self.m_p * y[idx::VYP] + self.m_b * y[idx::VYB],
        )
    }

    /// Angular momentum about the frame origin, positive nose-up, kg m²/s.
    pub fn angular_momentum(&self, y: &[f64]) -> f64 {
        self.j_p * y[idx::WP]
            + self.j_b * y[idx::WB]
            + self.m_p * (y[idx::VXP] * y[idx::YP] - y[idx::VYP] * y[idx::XP])
            + self.m_b * (y[idx::VXB] * y[idx::YB] - y[idx::VYB] * y[idx::XB])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Equal and opposite forces and torques: the rates conserve the momentum (exactly, in
    /// rounding) and the angular momentum changes at the torques' sum plus the moment of
    /// the force pair about the origin.
    #[test]
    fn a_force_pair_conserves_momentum_and_turns_angular_momentum_by_its_moment() {
        let b = TwoBodies {
            m_p: 215.0,
            m_b: 380.0,
            j_p: 25.0,
            j_b: 90.0,
        };
        let y = [
            0.3, -0.02, 1.1, 0.05, 0.01, 0.2, -0.4, 0.03, -0.6, -0.02, -0.005, 0.1,
        ];
        let f = (120.0, -7.0);
        let (tp, tb) = (3.0, -1.5);
        let mut dy = [0.0; N];
        b.rigid_derivatives(&y, f, tp, tb, &mut dy);
        let dp = (
            b.m_p * dy[idx::VXP] + b.m_b * dy[idx::VXB],
            b.m_p * dy[idx::VYP] + b.m_b * dy[idx::VYB],
        );
        assert!(dp.0.abs() < 1e-12 && dp.1.abs() < 1e-12, "{dp:?}");
        // dL/dt = τ_p + τ_b + r_p × F − r_b × F (the velocity terms cancel: v × m v = 0)
        let dl = b.j_p * dy[idx::WP]
            + b.j_b * dy[idx::WB]
            + b.m_p * (dy[idx::VXP] * y[idx::YP] - dy[idx::VYP] * y[idx::XP])
            + b.m_b * (dy[idx::VXB] * y[idx::YB] - dy[idx::VYB] * y[idx::XB]);
        let expected =
            tp + tb + torque(f, (y[idx::XP], y[idx::YP])) - torque(f, (y[idx::XB], y[idx::YB]));
        assert!(
            (dl - expected).abs() < 1e-12 * expected.abs(),
            "{dl} vs {expected}"
        );
        // the rotation keeps lengths and turns a point at b > 0 forward as α grows
        let (x, z) = rotate(0.7, 0.4, 0.3);
        assert!((x.hypot(z) - 0.7f64.hypot(0.4)).abs() < 1e-15);
        assert!(rotate(0.0, 1.0, 1e-3).0 > 0.0);
    }
}
