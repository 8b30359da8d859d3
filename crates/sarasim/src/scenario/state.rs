//! `[<phase>.initial]`: a flight state written in config units, for a phase that runs first.

use serde::Deserialize;

use super::bounds::{
    ANGLE_DEG, MAX_ALTITUDE_KM, MAX_START_TIME_S, PITCH_RATE, PLAUSIBLE_ALTITUDE_KM, SPEED,
};
use super::{Checks, mag};
use crate::state::FlightState;

/// A flight state in config units. Angles in degrees, positions in km.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InitialStateConfig {
    /// Mission time at the start, s.
    #[serde(default)]
    pub time_s: f64,
    /// Geometric altitude, km.
    pub altitude_km: f64,
    /// Downrange distance, km.
    #[serde(default)]
    pub downrange_km: f64,
    /// Speed, m/s.
    pub velocity_m_s: f64,
    /// Flight-path angle above the local horizontal, deg (negative descending).
    pub flight_path_deg: f64,
    /// Pitch attitude of the nose axis above the local horizontal, deg. Defaults to the
    /// flight-path angle plus `aoa_deg`.
    pub pitch_deg: Option<f64>,
    /// Angle of attack, deg, used when `pitch_deg` is not given.
    #[serde(default)]
    pub aoa_deg: f64,
    /// Inertial pitch rate, rad/s.
    #[serde(default)]
    pub pitch_rate_rad_s: f64,
}

impl InitialStateConfig {
    /// Checks and converts to SI. `path` is the key path of this table (`entry.initial`).
    pub fn to_state(&self, path: &str, checks: &mut Checks) -> FlightState {
        let mut c = checks.at(path);
        let (t, h_km) = (self.time_s, self.altitude_km);
        if c.non_negative("time_s", t) && t > MAX_START_TIME_S {
            c.push(
                "time_s",
                format!(
                    "{t:e} s is too late a mission time to start at (limit {MAX_START_TIME_S:e} s)"
                ),
            );
        }
        if c.in_range("altitude_km", h_km, -1.0, 1e5) {
            if h_km > MAX_ALTITUDE_KM {
                c.push(
                    "altitude_km",
                    format!(
                        "{h_km} km is above the top of the atmosphere model ({MAX_ALTITUDE_KM} km): \
                         metres typed as km?"
                    ),
                );
            } else {
                let what = "a sub-orbital capsule's altitude in km";
                c.plausible("altitude_km", h_km, -1.0, PLAUSIBLE_ALTITUDE_KM, what);
            }
        }
        // half of Earth's circumference
        let downrange = mag(20_040.0, 5_000.0, "a downrange distance in km");
        c.finite_within("downrange_km", self.downrange_km, downrange);
        c.non_negative_within("velocity_m_s", self.velocity_m_s, SPEED);
        c.in_range("flight_path_deg", self.flight_path_deg, -90.0, 90.0);
        c.finite_within("pitch_deg", self.pitch_deg, ANGLE_DEG);
        c.finite_within("aoa_deg", self.aoa_deg, ANGLE_DEG);
        c.finite_within("pitch_rate_rad_s", self.pitch_rate_rad_s, PITCH_RATE);
        let gamma = self.flight_path_deg.to_radians();
        FlightState {
            time_s: t,
            altitude_m: h_km * 1e3,
            downrange_m: self.downrange_km * 1e3,
            crossrange_m: 0.0,
            velocity_m_s: self.velocity_m_s,
            flight_path_angle_rad: gamma,
            pitch_rad: self
                .pitch_deg
                .map(f64::to_radians)
                .unwrap_or(gamma + self.aoa_deg.to_radians()),
            pitch_rate_rad_s: self.pitch_rate_rad_s,
            booster: None,
            motion_3d: None,
        }
    }
}
