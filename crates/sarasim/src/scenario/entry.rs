//! `[entry]`: the entry section of the scenario file (phase ENTRY, about 100 → 50 km).
//!
//! Keys and defaults are listed in `docs/scenario.md` under `[entry]`.

use serde::Deserialize;

use super::state::InitialStateConfig;
use super::{Checks, bounds};
use crate::phase::atmospheric::SUTTON_GRAVES_EARTH;
use crate::phase::entry::{DampingMode, EntryParams};

/// Whether the pitch-damping moment acts in a phase, as written in a scenario.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum PitchDampingConfig {
    /// The `[aero]` section's damping.
    #[default]
    Aero,
    /// No damping moment (the paper's ENTRY assumption).
    Off,
}

impl From<PitchDampingConfig> for DampingMode {
    fn from(c: PitchDampingConfig) -> Self {
        match c {
            PitchDampingConfig::Aero => DampingMode::Aero,
            PitchDampingConfig::Off => DampingMode::Off,
        }
    }
}

/// Checks a Sutton-Graves constant: positive, at most 0.01 kg^0.5/m (an error above), a
/// warning outside 1e-4 to 1e-3 (Earth 1.74e-4, Mars 1.9e-4).
pub(crate) fn sutton_graves(checks: &mut Checks, path: &str, k: f64) {
    if checks.positive(path, k) {
        bounds::magnitude(
            checks,
            path,
            k,
            1e-2,
            1e-2,
            "a Sutton-Graves constant in kg^0.5/m",
        );
        checks.plausible(path, k, 1e-4, 1e-3, "a Sutton-Graves constant in kg^0.5/m");
    }
}

pub(crate) fn default_output_interval_s() -> f64 {
    0.02
}

pub(crate) fn default_max_duration_s() -> f64 {
    3600.0
}

pub(crate) fn default_sutton_graves_k() -> f64 {
    SUTTON_GRAVES_EARTH
}

fn default_end_altitude_km() -> f64 {
    50.0
}

/// The `[entry]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EntryConfig {
    /// Start state when entry runs first (`[entry.initial]`).
    #[serde(default)]
    pub initial: Option<InitialStateConfig>,
    /// Angle of attack at the start, deg; overrides the incoming state's (the paper runs 60,
    /// 120 and 180).
    #[serde(default)]
    pub initial_aoa_deg: Option<f64>,
    /// Pitch rate at the start, rad/s; overrides the incoming state's.
    #[serde(default)]
    pub initial_pitch_rate_rad_s: Option<f64>,
    /// End altitude, km (default 50).
    #[serde(default = "default_end_altitude_km")]
    pub end_altitude_km: f64,
    /// `"aero"` (default) or `"off"` (the paper's ENTRY assumption).
    #[serde(default)]
    pub pitch_damping: PitchDampingConfig,
    /// History sampling interval, s (default 0.02).
    #[serde(default = "default_output_interval_s")]
    pub output_interval_s: f64,
    /// Longest phase duration, s (default 3600).
    #[serde(default = "default_max_duration_s")]
    pub max_duration_s: f64,
    /// Sutton-Graves constant, kg^0.5/m (default 1.7415e-4, Earth).
    #[serde(default = "default_sutton_graves_k")]
    pub sutton_graves_k: f64,
}

impl Default for EntryConfig {
    fn default() -> Self {
        Self {
            initial: None,
            initial_aoa_deg: None,
            initial_pitch_rate_rad_s: None,
            end_altitude_km: default_end_altitude_km(),
            pitch_damping: PitchDampingConfig::default(),
            output_interval_s: default_output_interval_s(),
            max_duration_s: default_max_duration_s(),
            sutton_graves_k: default_sutton_graves_k(),
        }
    }
}

impl EntryConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`entry`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> EntryParams {
        let initial = self
            .initial
            .as_ref()
            .map(|s| s.to_state(&format!("{path}.initial"), checks));
        if let Some(a) = self.initial_aoa_deg {
            checks.in_range(&format!("{path}.initial_aoa_deg"), a, -360.0, 360.0);
        }
        if let Some(w) = self.initial_pitch_rate_rad_s {
            let key = format!("{path}.initial_pitch_rate_rad_s");
            if checks.finite(&key, w) {
                bounds::magnitude(
                    checks,
                    &key,
                    w,
                    bounds::MAX_RATE_RAD_S,
                    bounds::PLAUSIBLE_RATE_RAD_S,
                    "a capsule's pitch rate in rad/s",
                );
            }
        }
        checks.in_range(
            &format!("{path}.end_altitude_km"),
            self.end_altitude_km,
            0.0,
            1000.0,
        );
        let interval_ok =
            checks.positive(&format!("{path}.output_interval_s"), self.output_interval_s);
        let duration_ok = checks.positive(&format!("{path}.max_duration_s"), self.max_duration_s);
        bounds::check_grid(
            checks,
            path,
            (duration_ok, self.max_duration_s),
            (interval_ok, self.output_interval_s),
            true,
        );
        sutton_graves(
            checks,
            &format!("{path}.sutton_graves_k"),
            self.sutton_graves_k,
        );
        EntryParams {
            initial,
            initial_aoa_rad: self.initial_aoa_deg.map(f64::to_radians),
            initial_pitch_rate_rad_s: self.initial_pitch_rate_rad_s,
            end_altitude_m: self.end_altitude_km * 1e3,
            damping: self.pitch_damping.into(),
            output_interval_s: self.output_interval_s,
            history: true,
            max_duration_s: self.max_duration_s,
            sutton_graves_k: self.sutton_graves_k,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_table_converts_to_si_with_documented_defaults() {
        let c: EntryConfig = toml::from_str(
            "initial_aoa_deg = 120\n[initial]\naltitude_km = 100\nvelocity_m_s = 2200\n\
             flight_path_deg = -75\npitch_rate_rad_s = 0.0153\n",
        )
        .expect("valid table");
        let mut checks = Checks::new();
        let p = c.to_params("entry", &mut checks);
        assert!(checks.is_ok(), "{:?}", checks.issues());
        assert!((p.end_altitude_m - 50e3).abs() < 1e-9);
        assert_eq!(p.damping, DampingMode::Aero);
        assert!((p.initial_aoa_rad.unwrap_or(0.0) - 120f64.to_radians()).abs() < 1e-15);
        let s = p.interface_state().expect("initial state");
        assert!((s.angle_of_attack_rad() - 120f64.to_radians()).abs() < 1e-12);
        assert!((s.pitch_rate_rad_s - 0.0153).abs() < 1e-15);
        assert_eq!(
            EntryConfig::default().to_params("entry", &mut Checks::new()),
            EntryParams::default()
        );
    }

    #[test]
    fn bad_entry_values_are_reported_with_their_key_path() {
        let c: EntryConfig = toml::from_str(
            "end_altitude_km = -3\noutput_interval_s = 0\npitch_damping = \"off\"\n",
        )
        .expect("valid syntax");
        let mut checks = Checks::new();
        let p = c.to_params("entry", &mut checks);
        assert_eq!(p.damping, DampingMode::Off);
        let paths: Vec<&str> = checks.issues().iter().map(|i| i.path.as_str()).collect();
        assert_eq!(paths, ["entry.end_altitude_km", "entry.output_interval_s"]);
        assert!(toml::from_str::<EntryConfig>("pitch_damping = \"maybe\"").is_err());
        assert!(toml::from_str::<EntryConfig>("end_altitude = 50").is_err());
    }
}
