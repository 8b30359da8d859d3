//! `[entry]`: the entry section of the scenario file (phase ENTRY, about 100 → 50 km).
//!
//! Keys and defaults are listed in `docs/scenario.md` under `[entry]`.

use serde::Deserialize;

use super::bounds::PITCH_RATE;
use super::state::InitialStateConfig;
use super::{At, Checks, mag};
use crate::history::HistoryMode;
use crate::phase::atmospheric::SUTTON_GRAVES_EARTH;
use crate::phase::entry::{DampingMode, EntryParams};

/// Default `output_interval_s` of the entry and stabilisation phases, s.
pub(crate) const DEFAULT_OUTPUT_INTERVAL_S: f64 = 0.02;
/// Default `max_duration_s` of the entry and stabilisation phases, s.
pub(crate) const DEFAULT_MAX_DURATION_S: f64 = 3600.0;

/// Checks a Sutton-Graves constant at `key`: positive, at most 0.01 kg^0.5/m (an error
/// above), a warning outside 1e-4 to 1e-3 (Earth 1.74e-4, Mars 1.9e-4).
pub(crate) fn sutton_graves(c: &mut At<'_>, key: &str, k: f64) {
    let what = "a Sutton-Graves constant in kg^0.5/m";
    if c.positive(key, k) {
        c.magnitude(key, k, mag(1e-2, 1e-2, what));
        c.plausible(key, k, 1e-4, 1e-3, what);
    }
}

/// The `[entry]` table, in config units. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct EntryConfig {
    /// Start state when entry runs first (`[entry.initial]`).
    pub initial: Option<InitialStateConfig>,
    /// Angle of attack at the start, deg; overrides the incoming state's (the paper runs 60,
    /// 120 and 180).
    pub initial_aoa_deg: Option<f64>,
    /// Pitch rate at the start, rad/s; overrides the incoming state's.
    pub initial_pitch_rate_rad_s: Option<f64>,
    /// End altitude, km (default 50).
    pub end_altitude_km: f64,
    /// `"aero"` (default) or `"off"` (the paper's ENTRY assumption).
    pub pitch_damping: DampingMode,
    /// History sampling interval, s (default 0.02).
    pub output_interval_s: f64,
    /// Longest phase duration, s (default 3600).
    pub max_duration_s: f64,
    /// Sutton-Graves constant, kg^0.5/m (default 1.7415e-4, Earth).
    pub sutton_graves_k: f64,
}

impl Default for EntryConfig {
    fn default() -> Self {
        Self {
            initial: None,
            initial_aoa_deg: None,
            initial_pitch_rate_rad_s: None,
            end_altitude_km: 50.0,
            pitch_damping: DampingMode::default(),
            output_interval_s: DEFAULT_OUTPUT_INTERVAL_S,
            max_duration_s: DEFAULT_MAX_DURATION_S,
            sutton_graves_k: SUTTON_GRAVES_EARTH,
        }
    }
}

impl EntryConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`entry`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> EntryParams {
        let mut c = checks.at(path);
        let initial = self
            .initial
            .as_ref()
            .map(|s| s.to_state(&c.key("initial"), c.checks()));
        c.in_range("initial_aoa_deg", self.initial_aoa_deg, -360.0, 360.0);
        c.finite_within(
            "initial_pitch_rate_rad_s",
            self.initial_pitch_rate_rad_s,
            PITCH_RATE,
        );
        c.in_range("end_altitude_km", self.end_altitude_km, 0.0, 1000.0);
        let interval_ok = c.positive("output_interval_s", self.output_interval_s);
        let duration_ok = c.positive("max_duration_s", self.max_duration_s);
        c.grid(
            (duration_ok, self.max_duration_s),
            (interval_ok, self.output_interval_s),
            true,
        );
        sutton_graves(&mut c, "sutton_graves_k", self.sutton_graves_k);
        EntryParams {
            initial,
            initial_aoa_rad: self.initial_aoa_deg.map(f64::to_radians),
            initial_pitch_rate_rad_s: self.initial_pitch_rate_rad_s,
            end_altitude_m: self.end_altitude_km * 1e3,
            damping: self.pitch_damping,
            history: HistoryMode::Interval(self.output_interval_s),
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
