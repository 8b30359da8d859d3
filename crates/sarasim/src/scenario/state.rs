//! `[<phase>.initial]`: a flight state written in config units, for a phase that runs first.

use serde::Deserialize;

use super::Checks;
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
        checks.non_negative(&format!("{path}.time_s"), self.time_s);
        checks.in_range(&format!("{path}.altitude_km"), self.altitude_km, -1.0, 1e5);
        checks.finite(&format!("{path}.downrange_km"), self.downrange_km);
        checks.non_negative(&format!("{path}.velocity_m_s"), self.velocity_m_s);
        checks.in_range(
            &format!("{path}.flight_path_deg"),
            self.flight_path_deg,
            -90.0,
            90.0,
        );
        if let Some(p) = self.pitch_deg {
            checks.finite(&format!("{path}.pitch_deg"), p);
        }
        checks.finite(&format!("{path}.aoa_deg"), self.aoa_deg);
        checks.finite(&format!("{path}.pitch_rate_rad_s"), self.pitch_rate_rad_s);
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
