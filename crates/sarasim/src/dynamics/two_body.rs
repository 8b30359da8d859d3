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
