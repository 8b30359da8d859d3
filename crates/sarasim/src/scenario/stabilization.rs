//! `[stabilization]`: the stabilization section of the scenario file (phase STAB, 50 → 6 km).
//!
//! Keys and defaults are listed in `docs/scenario.md` under `[stabilization]`.

use serde::Deserialize;

use super::entry::{
    PitchDampingConfig, default_max_duration_s, default_output_interval_s, default_sutton_graves_k,
};
use super::state::InitialStateConfig;
use super::{Checks, bounds};
use crate::phase::stabilization::{EnvelopeForm, EnvelopeSettings, StabilizationParams};

fn default_end_altitude_km() -> f64 {
    6.0
}

fn default_settling_threshold_deg() -> f64 {
    10.0
}

/// Which analytic envelope, as written in a scenario.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum EnvelopeFormConfig {
    /// No envelope column.
    None,
    /// Tobak-Allen, anchored at the amplitude at the phase start (default).
    #[default]
    TobakAllen,
    /// Allen's capture solution from the entry rate (corrected eq 20).
    Allen,
    /// The paper's eq 20 as printed.
    Paper,
}

impl From<EnvelopeFormConfig> for EnvelopeForm {
    fn from(c: EnvelopeFormConfig) -> Self {
        match c {
            EnvelopeFormConfig::None => EnvelopeForm::None,
            EnvelopeFormConfig::TobakAllen => EnvelopeForm::TobakAllen,
            EnvelopeFormConfig::Allen => EnvelopeForm::Allen,
            EnvelopeFormConfig::Paper => EnvelopeForm::Paper,
        }
    }
}

fn envelope_form_name(f: EnvelopeFormConfig) -> &'static str {
    match f {
        EnvelopeFormConfig::None => "none",
        EnvelopeFormConfig::TobakAllen => "tobak_allen",
        EnvelopeFormConfig::Allen => "allen",
        EnvelopeFormConfig::Paper => "paper",
    }
}

/// The `[stabilization.envelope]` table.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct EnvelopeConfig {
    /// `"tobak_allen"` (default), `"allen"`, `"paper"` or `"none"`.
    #[serde(default)]
    pub form: EnvelopeFormConfig,
    /// Scale height 1/β of the atmosphere the formula assumes, km (allen, paper).
    #[serde(default)]
    pub scale_height_km: Option<f64>,
    /// Entry-interface pitch rate (the paper's ω_p), rad/s (allen, paper).
    #[serde(default)]
    pub entry_rate_rad_s: Option<f64>,
    /// Entry-interface speed, m/s (allen).
    #[serde(default)]
    pub entry_velocity_m_s: Option<f64>,
    /// Entry-interface flight-path angle above the horizontal, deg, negative (allen).
    #[serde(default)]
    pub entry_flight_path_deg: Option<f64>,
}

/// The `[stabilization]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StabilizationConfig {
    /// Start state when stabilisation runs first (`[stabilization.initial]`).
    #[serde(default)]
    pub initial: Option<InitialStateConfig>,
    /// End (parachute deployment) altitude, km (default 6).
    #[serde(default = "default_end_altitude_km")]
    pub end_altitude_km: f64,
    /// `"aero"` (default) or `"off"`.
    #[serde(default)]
    pub pitch_damping: PitchDampingConfig,
    /// Amplitude below which the oscillation counts as settled, deg (default 10).
    #[serde(default = "default_settling_threshold_deg")]
    pub settling_threshold_deg: f64,
    /// The analytic envelope.
    #[serde(default)]
    pub envelope: EnvelopeConfig,
    /// History sampling interval, s (default 0.02).
    #[serde(default = "default_output_interval_s")]
    pub output_interval_s: f64,
    /// Longest phase duration, s (default 3600).
    #[serde(default = "default_max_duration_s")]
    pub max_duration_s: f64,
    /// Sutton-Graves constant, kg^0.5/m (default 1.7415e-4, Earth).
    #[serde(default = "default_sutton_graves_k")]
    pub sutton_graves_k: f64,
    /// Relative tolerance for this phase (default: `[integrator]`'s).
    #[serde(default)]
    pub rtol: Option<f64>,
    /// Absolute tolerance for this phase (default: `[integrator]`'s).
    #[serde(default)]
    pub atol: Option<f64>,
}

impl Default for StabilizationConfig {
    fn default() -> Self {
        Self {
            initial: None,
            end_altitude_km: default_end_altitude_km(),
            pitch_damping: PitchDampingConfig::default(),
            settling_threshold_deg: default_settling_threshold_deg(),
            envelope: EnvelopeConfig::default(),
            output_interval_s: default_output_interval_s(),
            max_duration_s: default_max_duration_s(),
            sutton_graves_k: default_sutton_graves_k(),
            rtol: None,
            atol: None,
        }
    }
}

impl StabilizationConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`stabilization`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> StabilizationParams {
        let initial = self
            .initial
            .as_ref()
            .map(|s| s.to_state(&format!("{path}.initial"), checks));
        checks.in_range(
            &format!("{path}.end_altitude_km"),
            self.end_altitude_km,
            0.0,
            1000.0,
        );
        if checks.positive(
            &format!("{path}.settling_threshold_deg"),
            self.settling_threshold_deg,
        ) && self.settling_threshold_deg > 180.0
        {
            checks.push(
                format!("{path}.settling_threshold_deg"),
                format!("must be <= 180 (got {})", self.settling_threshold_deg),
            );
        }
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
        super::entry::sutton_graves(
            checks,
            &format!("{path}.sutton_graves_k"),
            self.sutton_graves_k,
        );
        if let Some(r) = self.rtol {
            checks.in_range(&format!("{path}.rtol"), r, 1e-14, 0.1);
        }
        if let Some(a) = self.atol {
            checks.positive_at_most(&format!("{path}.atol"), a, 1.0);
        }
        let e = &self.envelope;
        let ep = format!("{path}.envelope");
        if let Some(h) = e.scale_height_km {
            if checks.positive(&format!("{ep}.scale_height_km"), h) {
                bounds::magnitude(
                    checks,
                    &format!("{ep}.scale_height_km"),
                    h,
                    1000.0,
                    20.0,
                    "an atmosphere's scale height in km",
                );
            }
        }
        if let Some(w) = e.entry_rate_rad_s {
            if checks.finite(&format!("{ep}.entry_rate_rad_s"), w) {
                bounds::magnitude(
                    checks,
                    &format!("{ep}.entry_rate_rad_s"),
                    w,
                    bounds::MAX_RATE_RAD_S,
                    bounds::PLAUSIBLE_RATE_RAD_S,
                    "a capsule's pitch rate in rad/s",
                );
            }
        }
        if let Some(v) = e.entry_velocity_m_s {
            if checks.positive(&format!("{ep}.entry_velocity_m_s"), v) {
                bounds::magnitude(
                    checks,
                    &format!("{ep}.entry_velocity_m_s"),
                    v,
                    bounds::MAX_SPEED_M_S,
                    bounds::PLAUSIBLE_SPEED_M_S,
                    "a capsule's speed in m/s",
                );
            }
        }
        // the envelope's inputs that the chosen form does not read
        let uses = |key: &str| match e.form {
            EnvelopeFormConfig::None | EnvelopeFormConfig::TobakAllen => false,
            EnvelopeFormConfig::Paper => matches!(key, "scale_height_km" | "entry_rate_rad_s"),
            EnvelopeFormConfig::Allen => true,
        };
        for (key, given) in [
            ("scale_height_km", e.scale_height_km.is_some()),
            ("entry_rate_rad_s", e.entry_rate_rad_s.is_some()),
            ("entry_velocity_m_s", e.entry_velocity_m_s.is_some()),
            ("entry_flight_path_deg", e.entry_flight_path_deg.is_some()),
        ] {
            if given && !uses(key) {
                checks.ignored(
                    &format!("{ep}.{key}"),
                    &format!("with form = \"{}\"", envelope_form_name(e.form)),
                );
            }
        }
        if let Some(g) = e.entry_flight_path_deg {
            if checks.in_range(&format!("{ep}.entry_flight_path_deg"), g, -90.0, 0.0) && g >= 0.0 {
                checks.push(
                    format!("{ep}.entry_flight_path_deg"),
                    "must be < 0 (descending)",
                );
            }
        }
        StabilizationParams {
            initial,
            end_altitude_m: self.end_altitude_km * 1e3,
            damping: self.pitch_damping.into(),
            envelope: EnvelopeSettings {
                form: e.form.into(),
                scale_height_m: e.scale_height_km.map(|h| h * 1e3),
                entry_rate_rad_s: e.entry_rate_rad_s,
                entry_velocity_m_s: e.entry_velocity_m_s,
                entry_flight_path_rad: e.entry_flight_path_deg.map(f64::to_radians),
            },
            settling_threshold_rad: self.settling_threshold_deg.to_radians(),
            output_interval_s: self.output_interval_s,
            history: true,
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
