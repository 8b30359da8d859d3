//! `[<phase>.initial]`: a flight state written in config units, for a phase that runs first.

use serde::Deserialize;

use super::Checks;
use super::bounds::{
    MAX_ALTITUDE_KM, MAX_RATE_RAD_S, MAX_SPEED_M_S, MAX_START_TIME_S, PLAUSIBLE_ALTITUDE_KM,
    PLAUSIBLE_RATE_RAD_S, PLAUSIBLE_SPEED_M_S, magnitude,
};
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
    #[serde(default)]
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
        let k = |key: &str| format!("{path}.{key}");
        if checks.non_negative(&k("time_s"), self.time_s) && self.time_s > MAX_START_TIME_S {
            checks.push(
                k("time_s"),
                format!(
                    "{:e} s is too late a mission time to start at (limit {MAX_START_TIME_S:e} s)",
                    self.time_s
                ),
            );
        }
        if checks.in_range(&k("altitude_km"), self.altitude_km, -1.0, 1e5) {
            if self.altitude_km > MAX_ALTITUDE_KM {
                checks.push(
                    k("altitude_km"),
                    format!(
                        "{} km is above the top of the atmosphere model ({MAX_ALTITUDE_KM} km): \
                         metres typed as km?",
                        self.altitude_km
                    ),
                );
            } else {
                checks.plausible(
                    &k("altitude_km"),
                    self.altitude_km,
                    -1.0,
                    PLAUSIBLE_ALTITUDE_KM,
                    "a sub-orbital capsule's altitude in km",
                );
            }
        }
        if checks.finite(&k("downrange_km"), self.downrange_km) {
            // half of Earth's circumference
            magnitude(
                checks,
                &k("downrange_km"),
                self.downrange_km,
                20_040.0,
                5_000.0,
                "a downrange distance in km",
            );
        }
        if checks.non_negative(&k("velocity_m_s"), self.velocity_m_s) {
            magnitude(
                checks,
                &k("velocity_m_s"),
                self.velocity_m_s,
                MAX_SPEED_M_S,
                PLAUSIBLE_SPEED_M_S,
                "a sub-orbital capsule's speed in m/s",
            );
        }
        checks.in_range(&k("flight_path_deg"), self.flight_path_deg, -90.0, 90.0);
        if let Some(p) = self.pitch_deg {
            if checks.finite(&k("pitch_deg"), p) {
                magnitude(checks, &k("pitch_deg"), p, 720.0, 360.0, "an angle in deg");
            }
        }
        if checks.finite(&k("aoa_deg"), self.aoa_deg) {
            magnitude(
                checks,
                &k("aoa_deg"),
                self.aoa_deg,
                720.0,
                360.0,
                "an angle in deg",
            );
        }
        if checks.finite(&k("pitch_rate_rad_s"), self.pitch_rate_rad_s) {
            magnitude(
                checks,
                &k("pitch_rate_rad_s"),
                self.pitch_rate_rad_s,
                MAX_RATE_RAD_S,
                PLAUSIBLE_RATE_RAD_S,
                "a capsule's pitch rate in rad/s",
            );
        }
        let gamma = self.flight_path_deg.to_radians();
        FlightState {
            time_s: self.time_s,
            altitude_m: self.altitude_km * 1e3,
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
        }
    }
}
