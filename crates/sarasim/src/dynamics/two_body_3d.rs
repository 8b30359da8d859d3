//! Two rigid bodies in three dimensions, the platform and the booster, in the free-falling
//! frame of [`two_body`](super::two_body) extended to 3-D: the equations of motion of the
//! separation under `[dynamics] model = "six_dof"`. What pushes the bodies (the spring
//! pushers) is the phase's: it comes in as a force on the platform (the booster gets its
//! reaction) and a moment about each body's CG.
//!
//! Frame S (inertial, non-rotating): e₁ along the separation axis (the stack's axis before
//! separation, nose direction), e₃ the planar frame's y (across the axis in the pitch plane, on
//! the side that a nose-up pitch moves forward, "down"), e₂ = e₃ × e₁ (−ĉ, to the right). The
//! planar two-body point (x, y) is (x, 0, y) here, and a body's planar attitude α is the
//! rotation by α about e₂ (nose-up positive, as the body axes of
//! [`rigid_body`](super::rigid_body): x to the nose, y to the right, z down).
//!
//! State ([`N`] = 26 components, [`idx`]): each body's CG position and velocity in S, its
//! attitude quaternion (body → S, scalar first) and body rates (p, q, r):
//!
//! - dr/dt = v, m dv/dt = ±F,
//! - dq/dt = ½ q ⊗ (0, ω_B),
//! - I dω_B/dt = R(q)ᵀ M − ω_B × (I ω_B) (Euler's equations, full tensor).
//!
//! Every reading of an attitude uses q/|q|.

use super::rigid_body::math::{add, cross, dot, mat_t_vec, mat_vec, scale, sub};
use super::rigid_body::{InertiaTensor, Mat3, Quaternion, Vec3};

/// Number of state components of the two bodies.
pub const N: usize = 26;

/// Index of each state component (the first of each vector).
pub mod idx {
    /// Platform CG position in S (3), m.
    pub const RP: usize = 0;
    /// Platform CG velocity in S (3), m/s.
    pub const VP: usize = 3;
    /// Platform attitude quaternion body → S (4).
    pub const QP: usize = 6;
    /// Platform body rates (p, q, r) (3), rad/s.
    pub const WP: usize = 10;
    /// Booster CG position (3), m.
    pub const RB: usize = 13;
    /// Booster CG velocity (3), m/s.
    pub const VB: usize = 16;
    /// Booster attitude quaternion (4).
    pub const QB: usize = 19;
    /// Booster body rates (3), rad/s.
    pub const WB: usize = 23;
}

/// One body's motion in S, read from a state laid out as [`idx`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body3d {
    /// CG position, m.
    pub cg_m: Vec3,
    /// CG velocity, m/s.
    pub velocity_m_s: Vec3,
    /// Attitude body → S (unit).
    pub attitude: Quaternion,
    /// Its rotation matrix (columns: the body axes in S).
    pub rotation: Mat3,
    /// Body rates (p, q, r), rad/s.
    pub rate_body_rad_s: Vec3,
    /// Angular velocity in S, rad/s.
    pub rate_rad_s: Vec3,
}

impl Body3d {
    fn at(y: &[f64], r: usize, v: usize, q: usize, w: usize) -> Self {
        let attitude = Quaternion::from_array([y[q], y[q + 1], y[q + 2], y[q + 3]]).normalized();
        let rotation = attitude.rotation_matrix();
        let rate_body_rad_s = [y[w], y[w + 1], y[w + 2]];
        Self {
            cg_m: [y[r], y[r + 1], y[r + 2]],
            velocity_m_s: [y[v], y[v + 1], y[v + 2]],
            attitude,
            rotation,
            rate_body_rad_s,
            rate_rad_s: mat_vec(&rotation, rate_body_rad_s),
        }
    }

    /// The offset in S of the body point at body coordinates `b` from the CG.
    #[inline]
    pub fn offset(&self, b: Vec3) -> Vec3 {
        mat_vec(&self.rotation, b)
    }

    /// The body point at body coordinates `b`, in S.
    #[inline]
    pub fn point(&self, b: Vec3) -> Vec3 {
        add(self.cg_m, self.offset(b))
    }

    /// A body axis (unit vector at body coordinates `b`) in S.
    #[inline]
    pub fn axis(&self, b: Vec3) -> Vec3 {
        self.offset(b)
    }

    /// Velocity of the material point at S offset `r` from the CG: v + ω × r.
    #[inline]
    pub fn point_velocity(&self, r: Vec3) -> Vec3 {
        add(self.velocity_m_s, cross(self.rate_rad_s, r))
    }

    /// The planar attitude: the angle of the nose axis from e₁ in the e₁-e₃ plane, positive
    /// nose-up (the planar two-body α), rad.
    pub fn pitch_from_axis_rad(&self) -> f64 {
        (-self.rotation[2][0]).atan2(self.rotation[0][0])
    }
}

/// The platform's motion in a state laid out as [`idx`].
#[inline]
pub fn platform(y: &[f64]) -> Body3d {
    Body3d::at(y, idx::RP, idx::VP, idx::QP, idx::WP)
}

/// The booster's motion in a state laid out as [`idx`].
#[inline]
pub fn booster(y: &[f64]) -> Body3d {
    Body3d::at(y, idx::RB, idx::VB, idx::QB, idx::WB)
}

/// Writes a body's CG, velocity, attitude and body rates at the indices of `r` (position),
/// `r + 3` (velocity), `r + 6` (quaternion), `r + 10` (rates).
pub fn set_body(y: &mut [f64], r: usize, cg_m: Vec3, velocity_m_s: Vec3, q: Quaternion, w: Vec3) {
    y[r..r + 3].copy_from_slice(&cg_m);
    y[r + 3..r + 6].copy_from_slice(&velocity_m_s);
    y[r + 6..r + 10].copy_from_slice(&q.to_array());
    y[r + 10..r + 13].copy_from_slice(&w);
}

/// Masses and full inertia tensors (body axes, about the CG) of the platform and the booster.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBodies3d {
    /// Platform mass, kg.
    pub m_p: f64,
    /// Booster mass, kg.
    pub m_b: f64,
    /// Platform inertia tensor.
    pub i_p: InertiaTensor,
    /// Booster inertia tensor.
    pub i_b: InertiaTensor,
}

impl TwoBodies3d {
    /// Rigid-body rates of the [`idx`] components: the platform pushed by `force_p` (S
    /// components, N) and the booster by its reaction, with the moments `moment_p`,
    /// `moment_b` about their CGs (S components, N m). Only `dy[..N]` is written.
    pub fn rigid_derivatives(
        &self,
        y: &[f64],
        force_p: Vec3,
        moment_p: Vec3,
        moment_b: Vec3,
        dy: &mut [f64],
    ) {
        let bodies = [
            (idx::RP, self.m_p, &self.i_p, force_p, moment_p),
            (idx::RB, -self.m_b, &self.i_b, force_p, moment_b),
        ];
        for (r, m, inertia, f, moment) in bodies {
            let (v, q, w) = (r + 3, r + 6, r + 10);
            for k in 0..3 {
                dy[r + k] = y[v + k];
                dy[v + k] = f[k] / m;
            }
            let quat = Quaternion::from_array([y[q], y[q + 1], y[q + 2], y[q + 3]]);
            let omega = [y[w], y[w + 1], y[w + 2]];
            dy[q..q + 4].copy_from_slice(&quat.derivative(omega).to_array());
            let rotation = quat.normalized().rotation_matrix();
            let moment_body = mat_t_vec(&rotation, moment);
            dy[w..w + 3].copy_from_slice(&inertia.angular_acceleration(omega, moment_body));
        }
    }

    /// Kinetic energy in S, J: ½ m v² + ½ ω·I ω summed over both bodies.
    pub fn kinetic_energy(&self, y: &[f64]) -> f64 {
        let (p, b) = (platform(y), booster(y));
        let rot = |body: &Body3d, i: &InertiaTensor| {
            0.5 * dot(body.rate_body_rad_s, i.apply(body.rate_body_rad_s))
        };
        0.5 * self.m_p * dot(p.velocity_m_s, p.velocity_m_s)
            + 0.5 * self.m_b * dot(b.velocity_m_s, b.velocity_m_s)
            + rot(&p, &self.i_p)
            + rot(&b, &self.i_b)
    }

    /// Linear momentum in S, kg m/s.
    pub fn momentum(&self, y: &[f64]) -> Vec3 {
        add(
            scale(platform(y).velocity_m_s, self.m_p),
            scale(booster(y).velocity_m_s, self.m_b),
        )
    }

    /// The common CG, m.
    pub fn centre_of_mass(&self, y: &[f64]) -> Vec3 {
        let m = self.m_p + self.m_b;
        scale(
            add(
                scale(platform(y).cg_m, self.m_p),
                scale(booster(y).cg_m, self.m_b),
            ),
            1.0 / m,
        )
    }

    /// Angular momentum about the common CG in S, kg m²/s: Σ (r − r_G) × m (v − v_G) +
    /// R(q) I ω_B.
    pub fn angular_momentum(&self, y: &[f64]) -> Vec3 {
        let m = self.m_p + self.m_b;
        let (rg, vg) = (self.centre_of_mass(y), scale(self.momentum(y), 1.0 / m));
        let mut h = [0.0; 3];
        for (body, mass, inertia) in [
            (platform(y), self.m_p, &self.i_p),
            (booster(y), self.m_b, &self.i_b),
        ] {
            let orbital = cross(sub(body.cg_m, rg), scale(sub(body.velocity_m_s, vg), mass));
            let spin = mat_vec(&body.rotation, inertia.apply(body.rate_body_rad_s));
            h = add(h, add(orbital, spin));
        }
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A force pair with the moments r × F of a common point of application conserves the
    /// momentum and the angular momentum about the common CG (rates to rounding).
    #[test]
    fn a_force_pair_at_a_common_point_conserves_momentum_and_angular_momentum() {
        let b = TwoBodies3d {
            m_p: 215.0,
            m_b: 178.5,
            i_p: InertiaTensor::new([26.9, 225.0, 231.0], [1.5, -2.0, 0.7]).unwrap(),
            i_b: InertiaTensor::axisymmetric(22.3, 51.75).unwrap(),
        };
        let mut y = [0.0; N];
        let qp = Quaternion::from_array([0.9, 0.1, -0.3, 0.2]).normalized();
        let qb = Quaternion::from_array([0.95, -0.05, 0.2, 0.1]).normalized();
        set_body(
            &mut y,
            idx::RP,
            [0.9, 0.1, -0.05],
            [1.1, 0.02, 0.05],
            qp,
            [0.3, 0.2, -0.1],
        );
        set_body(
            &mut y,
            idx::RB,
            [-0.8, 0.0, 0.02],
            [-0.6, -0.01, 0.0],
            qb,
            [-0.1, 0.4, 0.2],
        );
        let point = [0.05, 0.3, -0.4];
        let f = [120.0, -7.0, 15.0];
        let (p, bo) = (platform(&y), booster(&y));
        let mp = cross(sub(point, p.cg_m), f);
        let mb = cross(sub(point, bo.cg_m), scale(f, -1.0));
        let mut dy = [0.0; N];
        b.rigid_derivatives(&y, f, mp, mb, &mut dy);
        let h = 1e-7;
        let step = |s: f64| {
            let mut z = y;
            for k in 0..N {
                z[k] += s * dy[k];
            }
            z
        };
        let dp = sub(b.momentum(&step(h)), b.momentum(&step(-h)));
        assert!(dp.iter().all(|v| v.abs() < 1e-9), "{dp:?}");
        let dh = scale(
            sub(b.angular_momentum(&step(h)), b.angular_momentum(&step(-h))),
            0.5 / h,
        );
        assert!(dh.iter().all(|v| v.abs() < 1e-5), "{dh:?}");
        // and the moment alone turns it: dH/dt = M_p for a pure moment on the platform
        let mut dy2 = [0.0; N];
        b.rigid_derivatives(&y, [0.0; 3], [0.0, 10.0, 0.0], [0.0; 3], &mut dy2);
        let step2 = |s: f64| {
            let mut z = y;
            for k in 0..N {
                z[k] += s * dy2[k];
            }
            z
        };
        let dh2 = scale(
            sub(
                b.angular_momentum(&step2(h)),
                b.angular_momentum(&step2(-h)),
            ),
            0.5 / h,
        );
        assert!(
            (dh2[1] - 10.0).abs() < 1e-5 && dh2[0].abs() < 1e-5,
            "{dh2:?}"
        );
    }
}
