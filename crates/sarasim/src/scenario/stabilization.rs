//! `[stabilization]`: the stabilization section of the scenario file (phase STAB, 50 → 6 km).
//!
//! Keys and defaults are listed in `docs/scenario.md` under `[stabilization]`.

use serde::Deserialize;

use super::bounds::{MAX_SPEED_M_S, PITCH_RATE, PLAUSIBLE_SPEED_M_S};
use super::entry::{DEFAULT_MAX_DURATION_S, DEFAULT_OUTPUT_INTERVAL_S, sutton_graves};
use super::integrator::{OverrideLimits, Overrides};
use super::state::InitialStateConfig;
use super::{Checks, mag};
use crate::history::HistoryMode;
use crate::phase::atmospheric::SUTTON_GRAVES_EARTH;
use crate::phase::entry::DampingMode;
use crate::phase::stabilization::{EnvelopeForm, EnvelopeSettings, StabilizationParams};

/// The name of an envelope form in a scenario.
fn envelope_form_name(f: EnvelopeForm) -> &'static str {
    match f {
        EnvelopeForm::None => "none",
        EnvelopeForm::TobakAllen => "tobak_allen",
        EnvelopeForm::Allen => "allen",
        EnvelopeForm::Paper => "paper",
    }
}

/// The `[stabilization.envelope]` table. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(default, deny_unknown_fields)]
pub struct EnvelopeConfig {
    /// `"tobak_allen"` (default), `"allen"`, `"paper"` or `"none"`.
    pub form: EnvelopeForm,
    /// Scale height 1/β of the atmosphere the formula assumes, km (allen, paper).
    pub scale_height_km: Option<f64>,
    /// Entry-interface pitch rate (the paper's ω_p), rad/s (allen, paper).
    pub entry_rate_rad_s: Option<f64>,
    /// Entry-interface speed, m/s (allen).
    pub entry_velocity_m_s: Option<f64>,
    /// Entry-interface flight-path angle above the horizontal, deg, negative (allen).
    pub entry_flight_path_deg: Option<f64>,
}

/// The `[stabilization]` table, in config units. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct StabilizationConfig {
    /// Start state when stabilisation runs first (`[stabilization.initial]`).
    pub initial: Option<InitialStateConfig>,
    /// End (parachute deployment) altitude, km (default 6).
    pub end_altitude_km: f64,
    /// `"aero"` (default) or `"off"`.
    pub pitch_damping: DampingMode,
    /// Amplitude below which the oscillation counts as settled, deg (default 10).
    pub settling_threshold_deg: f64,
    /// The analytic envelope.
    pub envelope: EnvelopeConfig,
    /// History sampling interval, s (default 0.02).
    pub output_interval_s: f64,
    /// Longest phase duration, s (default 3600).
    pub max_duration_s: f64,
    /// Sutton-Graves constant, kg^0.5/m (default 1.7415e-4, Earth).
    pub sutton_graves_k: f64,
    /// Relative tolerance for this phase (default: `[integrator]`'s).
    pub rtol: Option<f64>,
    /// Absolute tolerance for this phase (default: `[integrator]`'s).
    pub atol: Option<f64>,
}

impl Default for StabilizationConfig {
    fn default() -> Self {
        Self {
            initial: None,
            end_altitude_km: 6.0,
            pitch_damping: DampingMode::default(),
            settling_threshold_deg: 10.0,
            envelope: EnvelopeConfig::default(),
            output_interval_s: DEFAULT_OUTPUT_INTERVAL_S,
            max_duration_s: DEFAULT_MAX_DURATION_S,
            sutton_graves_k: SUTTON_GRAVES_EARTH,
            rtol: None,
            atol: None,
        }
    }
}

impl StabilizationConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`stabilization`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> StabilizationParams {
        let mut c = checks.at(path);
        let initial = self
            .initial
            .as_ref()
            .map(|s| s.to_state(&c.key("initial"), c.checks()));
        c.in_range("end_altitude_km", self.end_altitude_km, 0.0, 1000.0);
        let threshold = self.settling_threshold_deg;
        if c.positive("settling_threshold_deg", threshold) && threshold > 180.0 {
            c.push(
                "settling_threshold_deg",
                format!("must be <= 180 (got {threshold})"),
            );
        }
        let interval_ok = c.positive("output_interval_s", self.output_interval_s);
        let duration_ok = c.positive("max_duration_s", self.max_duration_s);
        c.grid(
            (duration_ok, self.max_duration_s),
            (interval_ok, self.output_interval_s),
            true,
        );
        sutton_graves(&mut c, "sutton_graves_k", self.sutton_graves_k);
        let overrides = Overrides {
            rtol: self.rtol,
            atol: self.atol,
            max_step_s: None,
        };
        let limits = OverrideLimits {
            rtol_max: 0.1,
            atol_min: None,
        };
        overrides.check(&mut c, limits);
        let e = &self.envelope;
        let mut c = c.at("envelope");
        let scale_height = mag(1000.0, 20.0, "an atmosphere's scale height in km");
        c.positive_within("scale_height_km", e.scale_height_km, scale_height);
        c.finite_within("entry_rate_rad_s", e.entry_rate_rad_s, PITCH_RATE);
        let speed = mag(
            MAX_SPEED_M_S,
            PLAUSIBLE_SPEED_M_S,
            "a capsule's speed in m/s",
        );
        c.positive_within("entry_velocity_m_s", e.entry_velocity_m_s, speed);
        // the envelope's inputs that the chosen form does not read
        let uses = |key: &str| match e.form {
            EnvelopeForm::None | EnvelopeForm::TobakAllen => false,
            EnvelopeForm::Paper => matches!(key, "scale_height_km" | "entry_rate_rad_s"),
            EnvelopeForm::Allen => true,
        };
        for (key, given) in [
            ("scale_height_km", e.scale_height_km.is_some()),
            ("entry_rate_rad_s", e.entry_rate_rad_s.is_some()),
            ("entry_velocity_m_s", e.entry_velocity_m_s.is_some()),
            ("entry_flight_path_deg", e.entry_flight_path_deg.is_some()),
        ] {
            if given && !uses(key) {
                let why = format!("with form = \"{}\"", envelope_form_name(e.form));
                c.ignored(key, &why);
            }
        }
        if let Some(g) = e.entry_flight_path_deg {
            if c.in_range("entry_flight_path_deg", g, -90.0, 0.0) && g >= 0.0 {
                c.push("entry_flight_path_deg", "must be < 0 (descending)");
            }
        }
        StabilizationParams {
            initial,
            end_altitude_m: self.end_altitude_km * 1e3,
            damping: self.pitch_damping,
            envelope: EnvelopeSettings {
                form: e.form,
                scale_height_m: e.scale_height_km.map(|h| h * 1e3),
                entry_rate_rad_s: e.entry_rate_rad_s,
                entry_velocity_m_s: e.entry_velocity_m_s,
                entry_flight_path_rad: e.entry_flight_path_deg.map(f64::to_radians),
            },
            settling_threshold_rad: self.settling_threshold_deg.to_radians(),
            history: HistoryMode::Interval(self.output_interval_s),
            max_duration_s: self.max_duration_s,
            sutton_graves_k: self.sutton_graves_k,
            // set from `[integrator] method` by the scenario (it owns that table)
            integrator_method: None,
            rtol: self.rtol,
            atol: self.atol,
            // resolved from the entry by MissionSpec::resolve_shared_inputs
            ..StabilizationParams::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stabilization_table_converts_to_si_with_documented_defaults() {
        let c: StabilizationConfig = toml::from_str(
            "[envelope]\nform = \"allen\"\nscale_height_km = 7.2\nentry_flight_path_deg = -75\n",
        )
        .expect("valid table");
        let mut checks = Checks::new();
        let p = c.to_params("stabilization", &mut checks);
        assert!(checks.is_ok(), "{:?}", checks.issues());
        assert!((p.end_altitude_m - 6e3).abs() < 1e-9);
        assert!((p.settling_threshold_rad - 10f64.to_radians()).abs() < 1e-15);
        assert_eq!(p.envelope.form, EnvelopeForm::Allen);
        assert!((p.envelope.scale_height_m.unwrap_or(0.0) - 7200.0).abs() < 1e-9);
        assert_eq!(
            StabilizationConfig::default().to_params("stabilization", &mut Checks::new()),
            StabilizationParams::default()
        );
    }

    #[test]
    fn bad_stabilization_values_are_reported_with_their_key_path() {
        let c: StabilizationConfig = toml::from_str(
            "settling_threshold_deg = 200\n[envelope]\nentry_flight_path_deg = 10\n\
             scale_height_km = -1\n",
        )
        .expect("valid syntax");
        let mut checks = Checks::new();
        c.to_params("stabilization", &mut checks);
        let paths: Vec<&str> = checks.issues().iter().map(|i| i.path.as_str()).collect();
        assert_eq!(
            paths,
            [
                "stabilization.settling_threshold_deg",
                "stabilization.envelope.scale_height_km",
                "stabilization.envelope.entry_flight_path_deg",
            ]
        );
        assert!(toml::from_str::<StabilizationConfig>("[envelope]\nform = \"wkb\"").is_err());
    }
}
