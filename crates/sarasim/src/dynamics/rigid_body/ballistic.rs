//! The rigid body in three dimensions under the coast's forces ([`BallisticRigidBody`]): the
//! state, frames, hand-over and Euler's equations of [`RigidBodyModel`], with the drag of the
//! planar coast ([`crate::dynamics::point_mass::Ballistic`]) in place of the entry's
//! aerodynamics.
//!
//! Equations (state and frames of the [module](super)):
//! - dr/dt = v
//! - dv/dt = a_d + F_loads/m − g(h) û, a_d = −½ ρ(h) |v| v C_D S / m
//! - dq/dt = ½ q ⊗ (0, ω_B)
//! - I dω_B/dt = M_loads + M_d − ω_B × (I ω_B)   (torque-free without added loads)
//!
//! M_d, the drag's moment, is zero with the CG on the axis; with the CG off it by
//! `Platform::cg_offset_m` the drag acts on the axis and M_d = r × m a_d,B
//! ([`super::offset_moment`]).
//!
//! The drag acts along the inertial velocity at every altitude (no wind and no activation
//! altitude above the atmosphere, as in the planar coast), with C_D on the platform's
//! reference area S. In the planar attitude (the motion in the vertical downrange plane, body
//! rates (0, q, 0), a principal-axis tensor with equal transverse moments) these are the
//! planar coast's equations in Cartesian coordinates: ω̇ = 0 and the nose keeps its inertial
//! direction while the horizon turns under it.
//!
//! Nothing here allocates.

use super::math::{add, cross, mat_t_vec, norm, scale, sub};
use super::{InertiaTensor, N, RigidBodyModel, RigidState, Vec3, flight_path, oscillation_of};
use crate::aero::Aerodynamics;
use crate::atmosphere::Atmosphere;
use crate::dynamics::{AirData, FlightDynamics, Kinematics, Loads, Oscillation};
use crate::environment::Environment;
use crate::gravity::G0_M_S2;
use crate::state::FlightState;
use crate::vehicle::Platform;

/// The platform as a rigid body in three dimensions above the atmosphere's lift and moments:
/// torque-free rotation of the full inertia tensor and the drag C_D S along the velocity.
#[derive(Clone, Copy, Debug)]
pub struct BallisticRigidBody<'a> {
    /// The rigid body: frames, hand-over and Euler's equations (its aerodynamics are not
    /// read).
    pub body: RigidBodyModel<'a>,
    /// C_D S / m, m²/kg (0 for no drag).
    pub drag_area_per_mass_m2_kg: f64,
}

impl<'a> BallisticRigidBody<'a> {
    /// The platform's ballistic flight with the inertia tensor `inertia` and C_D S / m from
    /// the platform and `drag_coefficient`; `aero` completes the [`RigidBodyModel`] and is not
    /// read.
    pub fn platform(
        environment: &'a Environment,
        platform: &'a Platform,
        aero: &'a Aerodynamics,
        inertia: InertiaTensor,
        drag_coefficient: f64,
    ) -> Self {
        Self {
            body: RigidBodyModel {
                environment,
                platform,
                aero,
                inertia,
                ground_altitude_m: 0.0,
            },
            drag_area_per_mass_m2_kg: drag_coefficient * platform.reference_area_m2
                / platform.mass_kg,
        }
    }

    /// The drag deceleration a_d = −½ ρ(h) |v| v C_D S / m at `y`, inertial axes, m/s².
    #[inline]
    pub fn drag_inertial_m_s2(&self, y: &[f64; N]) -> Vec3 {
        if self.drag_area_per_mass_m2_kg == 0.0 {
            return [0.0; 3];
        }
        let s = RigidState::of(y);
        let h = self.body.local_frame(s.position_m).altitude_m;
        let v = norm(s.velocity_m_s);
        let k = 0.5
            * self.body.environment.atmosphere.density_kg_m3(h)
            * v
            * self.drag_area_per_mass_m2_kg;
        scale(s.velocity_m_s, -k)
    }

    /// The drag deceleration at `y` in body axes, m/s²: the non-gravitational specific force
    /// on the platform (what an accelerometer at its CG reads).
    pub fn drag_body_m_s2(&self, y: &[f64; N]) -> Vec3 {
        let rotation = RigidState::of(y).attitude.normalized().rotation_matrix();
        mat_t_vec(&rotation, self.drag_inertial_m_s2(y))
    }

    /// The body rate ω_B at `y`, rad/s.
    pub fn rate_rad_s(&self, y: &[f64; N]) -> Vec3 {
        RigidState::of(y).rate_rad_s
    }

    /// The angular acceleration dω_B/dt = I⁻¹ (M_d − ω_B × I ω_B) at `y`, rad/s²: torque-free
    /// (M_d = 0) with the CG on the axis, else under the drag's moment
    /// ([`Self::drag_moment_n_m`]).
    pub fn angular_acceleration_rad_s2(&self, y: &[f64; N]) -> Vec3 {
        self.body
            .inertia
            .angular_acceleration(RigidState::of(y).rate_rad_s, self.drag_moment_n_m(y))
    }

    /// The drag's moment about the CG in body axes, N m: zero with the CG on the axis, else
    /// r × m a_d,B with the drag acting on the axis at the CG's station
    /// ([`super::offset_moment`], `Platform::cg_offset_m`).
    #[inline]
    pub fn drag_moment_n_m(&self, y: &[f64; N]) -> Vec3 {
        let offset = self.body.platform.cg_offset_m;
        if offset[0] == 0.0 && offset[1] == 0.0 {
            return [0.0; 3];
        }
        let force = scale(self.drag_body_m_s2(y), self.body.platform.mass_kg);
        super::offset_moment(offset, force)
    }

    /// The inertial velocity in body axes at `y` (the air velocity: no wind), m/s.
    fn velocity_body(&self, y: &[f64; N]) -> Vec3 {
        let s = RigidState::of(y);
        mat_t_vec(&s.attitude.normalized().rotation_matrix(), s.velocity_m_s)
    }
}

impl FlightDynamics<N> for BallisticRigidBody<'_> {
    const SPATIAL: bool = true;

    /// The drag, gravity and the added loads (force in the local-horizontal frame, moment in
    /// body axes) through [`RigidBodyModel::derivatives_under`].
    fn derivatives(&self, y: &[f64; N], loads: &Loads, dy: &mut [f64; N]) {
        let m = self.body.platform.mass_kg;
        let mut force = scale(self.drag_inertial_m_s2(y), m);
        if loads.force_n.iter().any(|&f| f != 0.0) {
            let frame = self.body.local_frame([y[0], y[1], y[2]]);
            let [fd, fc, fu] = loads.force_n;
            force = add(
                force,
                add(
                    add(scale(frame.downrange, fd), scale(frame.crossrange, fc)),
                    scale(frame.up, fu),
                ),
            );
        }
        let offset = self.body.platform.cg_offset_m;
        let moment = if offset[0] == 0.0 && offset[1] == 0.0 {
            loads.moment_n_m
        } else {
            add(loads.moment_n_m, self.drag_moment_n_m(y))
        };
        self.body.derivatives_under(y, force, moment, dy);
    }

    /// Air data of the inertial velocity; the axial load factor is the drag's, |a_d|/g0; α
    /// and β as in [`RigidBodyModel`], no lateral load.
    fn air_data(&self, y: &[f64; N]) -> AirData {
        let s = RigidState::of(y);
        let frame = self.body.local_frame(s.position_m);
        let vb = self.velocity_body(y);
        let v = norm(vb);
        let h = frame.altitude_m;
        let atmosphere = &self.body.environment.atmosphere;
        let density = atmosphere.density_kg_m3(h);
        let (_, a) = atmosphere.density_and_sound_speed(h);
        AirData {
            altitude_m: h,
            airspeed_m_s: v,
            flight_path_rad: flight_path(s.velocity_m_s, &frame),
            alpha_rad: vb[2].atan2(vb[0]),
            beta_rad: if v > 0.0 { (vb[1] / v).asin() } else { 0.0 },
            mach: if a > 0.0 && a.is_finite() { v / a } else { 0.0 },
            density_kg_m3: density,
            dynamic_pressure_pa: 0.5 * density * v * v,
            axial_load_g: norm(self.drag_inertial_m_s2(y)) / G0_M_S2,
            lateral_load_g: 0.0,
            total_alpha_rad: vb[1].hypot(vb[2]).atan2(vb[0]),
            total_lateral_load_g: 0.0,
        }
    }

    fn air_data_and_derivatives(&self, y: &[f64; N], loads: &Loads, dy: &mut [f64; N]) -> AirData {
        FlightDynamics::derivatives(self, y, loads, dy);
        self.air_data(y)
    }

    /// dα/dt for α = atan2(w, u) of the body-axis velocity, whose rate is R(q)ᵀ dv/dt − ω × v_B.
    fn angle_of_attack_rate_rad_s(&self, y: &[f64; N], dy: &[f64; N]) -> f64 {
        let s = RigidState::of(y);
        let r = s.attitude.normalized().rotation_matrix();
        let vb = mat_t_vec(&r, s.velocity_m_s);
        let vb_dot = sub(
            mat_t_vec(&r, [dy[3], dy[4], dy[5]]),
            cross(s.rate_rad_s, vb),
        );
        let den = vb[0] * vb[0] + vb[2] * vb[2];
        if den > 0.0 {
            (vb[0] * vb_dot[2] - vb[2] * vb_dot[0]) / den
        } else {
            0.0
        }
    }

    /// As [`RigidBodyModel`]'s, about the inertial velocity.
    fn oscillation(
        &self,
        y: &[f64; N],
        dy: &[f64; N],
        air: &AirData,
        _alpha_rate_rad_s: f64,
    ) -> Oscillation {
        let s = RigidState::of(y);
        let r = s.attitude.normalized().rotation_matrix();
        let vb = mat_t_vec(&r, s.velocity_m_s);
        let a_b = mat_t_vec(&r, [dy[3], dy[4], dy[5]]);
        oscillation_of(vb, a_b, s.rate_rad_s, air.total_alpha_rad)
    }

    fn altitude_m(&self, y: &[f64; N]) -> f64 {
        FlightDynamics::altitude_m(&self.body, y)
    }

    fn climb_rate_m_s(&self, y: &[f64; N]) -> f64 {
        FlightDynamics::climb_rate_m_s(&self.body, y)
    }

    fn kinematics(&self, y: &[f64; N]) -> Kinematics {
        FlightDynamics::kinematics(&self.body, y)
    }

    fn wind_m_s(&self, _y: &[f64; N]) -> [f64; 2] {
        [0.0, 0.0]
    }

    fn state_of(&self, s: &FlightState) -> [f64; N] {
        FlightDynamics::state_of(&self.body, s)
    }

    fn flight_state(&self, time_s: f64, y: &[f64; N], template: &FlightState) -> FlightState {
        FlightDynamics::flight_state(&self.body, time_s, y, template)
    }
}

#[cfg(test)]
mod tests {
    use super::super::math::dot;
    use super::*;
    use crate::atmosphere::AtmosphereModel;

    /// The drag is C_D S/m · ½ ρ V² against the velocity, whatever the attitude.
    #[test]
    fn the_drag_opposes_the_velocity_with_the_planar_magnitude() {
        // the default atmosphere is the US Standard Atmosphere 1976
        let environment = Environment::default();
        assert!(matches!(environment.atmosphere, AtmosphereModel::Us1976(_)));
        let platform = Platform::sara();
        let aero = Aerodynamics::default();
        let inertia = InertiaTensor::new([30.0, 60.0, 60.0], [0.0; 3]).unwrap();
        let model = BallisticRigidBody::platform(&environment, &platform, &aero, inertia, 2.0);
        let start = FlightState {
            altitude_m: 110e3,
            velocity_m_s: 2000.0,
            flight_path_angle_rad: -0.5,
            pitch_rad: 1.0,
            pitch_rate_rad_s: 0.1,
            ..FlightState::default()
        };
        let y = model.state_of(&start);
        let d = model.drag_inertial_m_s2(&y);
        let v = [y[3], y[4], y[5]];
        let expected = 0.5
            * environment.atmosphere.density_kg_m3(110e3)
            * 2000.0
            * 2000.0
            * 2.0
            * platform.reference_area_m2
            / platform.mass_kg;
        assert!(((norm(d) - expected) / expected).abs() < 1e-12);
        assert!((dot(d, v) / (norm(d) * norm(v)) + 1.0).abs() < 1e-12);
        // in body axes the same magnitude
        assert!(((norm(model.drag_body_m_s2(&y)) - expected) / expected).abs() < 1e-12);
    }
}
