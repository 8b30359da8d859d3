//! The flight state handed from one phase to the next.
//!
//! Planar flight in the vertical plane of the trajectory over a non-rotating Earth (spherical,
//! or flat where a phase offers that option). Conventions, used by every phase:
//! - `flight_path_angle_rad` (γ) is the angle of the velocity **above** the local horizontal:
//!   positive while climbing, negative while descending. (The paper's eq 13 uses θ positive
//!   below the horizontal; phases convert.)
//! - `pitch_rad` (θ) is the angle of the platform's symmetry axis, nose direction, above the
//!   local horizontal. The angle of attack is α = θ − γ, wrapped to (−π, π].
//! - `pitch_rate_rad_s` is the inertial pitch rate of the platform, dθ/dt plus the rotation of
//!   the local horizontal (the two differ by V cosγ/(R_E + h), negligible for the rates here but
//!   kept consistent: phases document which they integrate).
//!
//! A phase flown in three dimensions (`[dynamics] model = "six_dof"`) also hands over its
//! [`Motion3d`] (attitude in the local-horizontal frame, body rates, crossrange velocity) in
//! [`FlightState::motion_3d`]; the planar fields are then its pitch-plane projection, which is
//! what a planar phase reads (and a planar phase's end has no 3-D part).

use std::fmt;

/// State of the booster relative to the platform, kept while it can still matter (separation,
/// restrainer, the start of the coast).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BoosterState {
    /// Distance of the platform ahead of the booster along the separation axis, m (0 at the
    /// joint before separation).
    pub separation_distance_m: f64,
    /// Rate of change of that distance, m/s (positive while opening).
    pub separation_rate_m_s: f64,
    /// Booster pitch attitude relative to the platform's initial axis, rad.
    pub pitch_rad: f64,
    /// Booster inertial pitch rate, rad/s.
    pub pitch_rate_rad_s: f64,
    /// Platform pitch attitude relative to the same axis (its own axis before separation),
    /// rad. With [`FlightState::pitch_rad`] it fixes the separation axis's direction.
    pub platform_pitch_rad: f64,
    /// Platform CG minus booster CG along the separation axis, m.
    pub cg_offset_axial_m: f64,
    /// Platform CG minus booster CG across the separation axis in the pitch plane, m, positive
    /// on the side that a nose-up pitch moves forward (below the axis).
    pub cg_offset_lateral_m: f64,
    /// Rate of `cg_offset_axial_m`, m/s.
    pub cg_rate_axial_m_s: f64,
    /// Rate of `cg_offset_lateral_m`, m/s.
    pub cg_rate_lateral_m_s: f64,
}

/// The three-dimensional part of a hand-over state: what a phase flown in three dimensions
/// adds to the planar fields of [`FlightState`].
///
/// The attitude is relative to the local-horizontal frame at the state's position (x
/// downrange, y crossrange, z up), not to an inertial frame: the next phase re-expresses it
/// in its own frame, so a rotating Earth changes the frame of this hand-over, not its fields.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion3d {
    /// The rotation from body axes (x the symmetry axis to the nose, y and z as in
    /// `dynamics::rigid_body`) to the local-horizontal axes (downrange, crossrange, up), as a
    /// unit quaternion, Hamilton convention, scalar first.
    pub attitude_local: [f64; 4],
    /// Body rates (p, q, r) about the body axes, rad/s.
    pub body_rate_rad_s: [f64; 3],
    /// Velocity component along the crossrange axis, m/s (the planar fields carry the rest).
    pub crossrange_velocity_m_s: f64,
    /// The booster in three dimensions, while it is tracked (the separation's and the
    /// restrainer's ends under six_dof); its planar part is in [`FlightState::booster`].
    pub booster: Option<Booster3d>,
}

/// The booster's three-dimensional part of a hand-over state (beside the planar
/// [`BoosterState`]): what the restrainer in three dimensions starts from.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Booster3d {
    /// The rotation from the booster's body axes to the local-horizontal axes (downrange,
    /// crossrange, up), unit quaternion, scalar first (as [`Motion3d::attitude_local`]).
    pub attitude_local: [f64; 4],
    /// The booster's body rates (p, q, r), rad/s.
    pub body_rate_rad_s: [f64; 3],
    /// Platform CG minus booster CG along the crossrange axis, m (the planar
    /// [`BoosterState`] carries the components in the pitch plane).
    pub cg_offset_crossrange_m: f64,
    /// Rate of `cg_offset_crossrange_m`, m/s.
    pub cg_rate_crossrange_m_s: f64,
}

/// State of the platform at a phase boundary.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FlightState {
    /// Mission elapsed time since the start of the first phase that ran, s.
    pub time_s: f64,
    /// Geometric altitude above the reference sphere (sea level), m.
    pub altitude_m: f64,
    /// Ground distance along the great circle from the start point, m.
    pub downrange_m: f64,
    /// Horizontal distance normal to the trajectory plane (wind drift), m.
    pub crossrange_m: f64,
    /// Speed relative to the non-rotating Earth in the trajectory plane, m/s. The descent's
    /// crossrange drift velocity (under a crosswind) is not part of it: the descent summary's
    /// `velocity_splashdown_m_s` is the full speed, with it.
    pub velocity_m_s: f64,
    /// Flight-path angle γ above the local horizontal, rad (negative descending).
    pub flight_path_angle_rad: f64,
    /// Pitch attitude θ of the symmetry axis (nose direction) above the local horizontal, rad.
    pub pitch_rad: f64,
    /// Inertial pitch rate, rad/s.
    pub pitch_rate_rad_s: f64,
    /// The booster, while it is tracked.
    pub booster: Option<BoosterState>,
    /// The 3-D part, when the phase that ended here flew in three dimensions: then
    /// `velocity_m_s` and `flight_path_angle_rad` are the velocity's projection on the vertical
    /// downrange plane, `pitch_rad` the nose's elevation in that plane and `pitch_rate_rad_s`
    /// the angular velocity about the crossrange axis (nose-up positive).
    pub motion_3d: Option<Motion3d>,
}

impl FlightState {
    /// Angle of attack α = θ − γ wrapped to (−π, π], rad.
    pub fn angle_of_attack_rad(&self) -> f64 {
        wrap_angle(self.pitch_rad - self.flight_path_angle_rad)
    }
}

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    // already in range (the common case): no remainder
    if a > -std::f64::consts::PI && a <= std::f64::consts::PI {
        return a;
    }
    let two_pi = std::f64::consts::TAU;
    let mut w = a.rem_euclid(two_pi);
    if w > std::f64::consts::PI {
        w -= two_pi;
    }
    w
}

/// An angle in radians as degrees wrapped to (−180°, 180°]: how every `_deg` angle of the
/// outputs is written.
pub fn wrapped_deg(a: f64) -> f64 {
    wrap_angle(a).to_degrees()
}

impl fmt::Display for FlightState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "t = {:.3} s, altitude = {:.1} m, downrange = {:.1} m, V = {:.3} m/s, \
             gamma = {:.3} deg, pitch = {:.3} deg, rate = {:.5} rad/s",
            self.time_s,
            self.altitude_m,
            self.downrange_m,
            self.velocity_m_s,
            self.flight_path_angle_rad.to_degrees(),
            self.pitch_rad.to_degrees(),
            self.pitch_rate_rad_s
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn wrap_angle_maps_into_half_open_interval() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-15);
        assert!((wrap_angle(-0.5 - 2.0 * PI) + 0.5).abs() < 1e-12);
    }
}
