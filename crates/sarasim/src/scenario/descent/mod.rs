//! `[descent]`: the descent under parachutes (TRAJDIN, paper §8).
//!
//! ```toml
//! [descent]
//! ground_altitude_m = 0.0
//! [descent.initial]                  # used when the descent runs first
//! altitude_km = 6.0
//! velocity_m_s = 135.0
//! flight_path_deg = -90.0
//! aoa_deg = 10.0
//! [[descent.parachutes]]
//! name = "drag"
//! cd = 0.55
//! area_m2 = 4.0
//! deploy_time_s = 0.0
//! release_after = "main"
//! [[descent.parachutes]]
//! name = "main"
//! cd = 0.8
//! area_m2 = 40.0
//! deploy_altitude_m = 4500.0
//! inflation = "knacke"
//! type = "extended_skirt"
//! ```
//!
//! Every key is plain (no nested tables inside a parachute) so that `--set
//! descent.parachutes[1].inflation="knacke"` reaches it. Keys and defaults: docs/scenario.md.

use serde::Deserialize;

use super::Checks;
use super::integrator::{OverrideLimits, Overrides};
use super::state::InitialStateConfig;
use crate::history::HistoryMode;
use crate::phase::descent::{DescentParams, MAX_PARACHUTES, PlatformAero, SettledModel};

mod parachute;

pub use parachute::{InflationConfig, ParachuteConfig};

/// The default `output_interval_s`, s (the key warns when set to another value without
/// `history = "interval"`).
const DEFAULT_OUTPUT_INTERVAL_S: f64 = 0.1;

/// The `[descent]` table, in config units. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct DescentConfig {
    /// Start state when the descent runs first.
    pub initial: Option<InitialStateConfig>,
    /// The parachutes, in any order (triggers decide when each acts).
    pub parachutes: Vec<ParachuteConfig>,
    /// Altitude of the ground (sea) where the phase ends, m.
    pub ground_altitude_m: f64,
    /// Added mass of the canopy air: "none", "rocketpy" (porosity fit) or "lamb" (spheroid).
    pub added_mass: AddedMassModel,
    /// Whether the platform's own aerodynamics (`[aero]`) acts during the descent.
    pub platform_aero: bool,
    /// Angle of attack below which the platform counts as settled, deg.
    pub settling_aoa_deg: f64,
    /// Longest descent allowed before the run is an error, s.
    pub max_duration_s: f64,
    /// Relative tolerance of the integrator for this phase (overrides `[integrator]`).
    pub rtol: Option<f64>,
    /// Absolute tolerance of the integrator for this phase (overrides `[integrator]`).
    pub atol: Option<f64>,
    /// Largest integration step, s.
    pub max_step_s: Option<f64>,
    /// History rows: "every_step", "interval" (every `output_interval_s`) or "none".
    pub history: HistoryConfig,
    /// Sampling interval of the history when `history = "interval"`, s.
    pub output_interval_s: f64,
    /// Model once settled under fully open canopies: "quasi_steady" or "full".
    pub settled_model: SettledModel,
}

impl Default for DescentConfig {
    fn default() -> Self {
        Self {
            initial: None,
            parachutes: Vec::new(),
            ground_altitude_m: 0.0,
            added_mass: AddedMassModel::None,
            platform_aero: true,
            settling_aoa_deg: 2.0,
            max_duration_s: 3600.0,
            rtol: None,
            atol: None,
            max_step_s: None,
            history: HistoryConfig::EveryStep,
            output_interval_s: DEFAULT_OUTPUT_INTERVAL_S,
            settled_model: SettledModel::QuasiSteady,
        }
    }
}

/// The added-mass model of every canopy.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum AddedMassModel {
    /// No added mass.
    #[default]
    None,
    /// RocketPy's porosity fit k = 1.068 (1 − 1.465 λ − 0.25975 λ² + 1.2626 λ³).
    Rocketpy,
    /// Lamb's coefficient of a spheroid of the canopy's radius and height.
    Lamb,
}

/// History sampling.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum HistoryConfig {
    /// A row after every accepted step and at every event.
    #[default]
    EveryStep,
    /// A row every `output_interval_s` and at every event.
    Interval,
    /// No history (summary only; fastest).
    None,
}

impl DescentConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`descent`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> DescentParams {
        let mut c = checks.at(path);
        let initial = self
            .initial
            .as_ref()
            .map(|i| i.to_state(&c.key("initial"), c.checks()));
        let count = self.parachutes.len();
        if count > MAX_PARACHUTES {
            c.push(
                "parachutes",
                format!("at most {MAX_PARACHUTES} parachutes (got {count})"),
            );
        }
        let names: Vec<&str> = self.parachutes.iter().map(|p| p.name.as_str()).collect();
        let parachutes = self
            .parachutes
            .iter()
            .take(MAX_PARACHUTES)
            .enumerate()
            .map(|(i, p)| {
                p.to_spec(
                    &mut c.at(&format!("parachutes[{i}]")),
                    i,
                    &names,
                    self.added_mass,
                )
            })
            .collect();
        c.in_range("ground_altitude_m", self.ground_altitude_m, -500.0, 1e4);
        c.in_range("settling_aoa_deg", self.settling_aoa_deg, 0.0, 90.0);
        let duration_ok = c.positive("max_duration_s", self.max_duration_s);
        let overrides = Overrides {
            rtol: self.rtol,
            atol: self.atol,
            max_step_s: self.max_step_s,
        };
        let limits = OverrideLimits {
            rtol_max: 1e-2,
            atol_min: Some(1e-14),
        };
        overrides.check(&mut c, limits);
        // checked whatever the history mode; used (and its rows bounded) with "interval" only
        let interval = self.output_interval_s;
        let interval_ok = c.positive("output_interval_s", interval);
        let interval_used = self.history == HistoryConfig::Interval;
        c.grid(
            (duration_ok, self.max_duration_s),
            (interval_ok, interval),
            interval_used,
        );
        if !interval_used && interval.to_bits() != DEFAULT_OUTPUT_INTERVAL_S.to_bits() {
            c.ignored("output_interval_s", "unless history = \"interval\"");
        }
        if let Some(init) = &self.initial {
            // parachutes open subsonic; a descent that starts faster than this is unusual
            let what = "the speed at the start of a parachute descent in m/s";
            c.plausible("initial.velocity_m_s", init.velocity_m_s, 0.0, 400.0, what);
        }
        let history = match self.history {
            HistoryConfig::EveryStep => HistoryMode::EveryStep,
            HistoryConfig::None => HistoryMode::None,
            HistoryConfig::Interval => HistoryMode::Interval(interval),
        };
        DescentParams {
            initial,
            parachutes,
            ground_altitude_m: self.ground_altitude_m,
            platform_aero: if self.platform_aero {
                PlatformAero::On
            } else {
                PlatformAero::Off
            },
            settling_aoa_rad: self.settling_aoa_deg.to_radians(),
            max_duration_s: self.max_duration_s,
            rtol: self.rtol,
            atol: self.atol,
            max_step_s: self.max_step_s,
            history,
            integrator_method: None,
            settled_model: self.settled_model,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parachute::Inflation;
    use crate::phase::descent::{AfterEvent, ChuteEvent};

    fn parse(s: &str) -> DescentConfig {
        toml::from_str(s).expect("valid toml")
    }

    const PAPER: &str = r#"
        ground_altitude_m = 0.0
        [initial]
        altitude_km = 6.0
        velocity_m_s = 135.0
        flight_path_deg = -90.0
        aoa_deg = 10.0
        [[parachutes]]
        name = "drag"
        cd = 0.55
        area_m2 = 4.0
        deploy_time_s = 0.0
        release_after = "main"
        [[parachutes]]
        name = "main"
        type = "extended_skirt"
        cd = 0.8
        area_m2 = 40.0
        deploy_altitude_m = 4500.0
        inflation = "knacke"
    "#;

    #[test]
    fn paper_descent_converts_to_si() {
        let mut c = Checks::new();
        let p = parse(PAPER).to_params("descent", &mut c);
        assert!(c.is_ok(), "{:?}", c.issues());
        assert_eq!(p.parachutes.len(), 2);
        assert!((p.parachutes[0].drag_area_m2 - 2.2).abs() < 1e-12);
        assert!((p.parachutes[1].drag_area_m2 - 32.0).abs() < 1e-12);
        assert_eq!(p.parachutes[1].deploy.altitude_m, Some(4500.0));
        assert_eq!(
            p.parachutes[0].release.after,
            Some(AfterEvent {
                parachute: 1,
                event: ChuteEvent::Deploy,
                delay_s: 0.0
            })
        );
        assert!(matches!(
            p.parachutes[1].inflation,
            Inflation::Knacke { exponent, .. } if (exponent - 2.0).abs() < 1e-15
        ));
        let s = p.initial.expect("initial state");
        assert!((s.altitude_m - 6000.0).abs() < 1e-9);
        assert!((s.angle_of_attack_rad().to_degrees() - 10.0).abs() < 1e-9);
    }

    #[test]
    fn bad_values_name_their_key_path() {
        let mut c = Checks::new();
        let bad = PAPER
            .replace("cd = 0.55", "cd = -1.0")
            .replace("release_after = \"main\"", "release_after = \"mian\"");
        parse(&bad).to_params("descent", &mut c);
        let paths: Vec<_> = c.issues().iter().map(|i| i.path.clone()).collect();
        assert!(
            paths.contains(&"descent.parachutes[0].cd".to_string()),
            "{paths:?}"
        );
        assert!(paths.contains(&"descent.parachutes[0].release_after".to_string()));
    }

    #[test]
    fn types_without_published_constants_need_an_explicit_cd_and_say_why() {
        for t in ["conical", "ringsail", "disk_gap_band"] {
            let mut c = Checks::new();
            let bad = PAPER
                .replace("type = \"extended_skirt\"", &format!("type = \"{t}\""))
                .replace("cd = 0.8", "");
            parse(&bad).to_params("descent", &mut c);
            let issue = c
                .issues()
                .iter()
                .find(|i| i.path == "descent.parachutes[1].cd")
                .unwrap_or_else(|| panic!("{t}: {:?}", c.issues()));
            assert!(
                issue
                    .message
                    .contains(&format!("type `{t}` has no published constants")),
                "{}",
                issue.message
            );
        }
        // A checked type still gives C_D when cd is absent.
        let mut c = Checks::new();
        parse(&PAPER.replace("cd = 0.8", "")).to_params("descent", &mut c);
        assert!(c.issues().is_empty(), "{:?}", c.issues());
    }

    #[test]
    fn knacke_without_constants_is_an_error() {
        let mut c = Checks::new();
        let bad = PAPER.replace("type = \"extended_skirt\"", "type = \"ringsail\"");
        parse(&bad).to_params("descent", &mut c);
        let paths: Vec<_> = c.issues().iter().map(|i| i.path.clone()).collect();
        assert!(paths.contains(&"descent.parachutes[1].fill_constant".to_string()));
        assert!(paths.contains(&"descent.parachutes[1].inflation_exponent".to_string()));
    }

    #[test]
    fn unknown_keys_are_rejected() {
        assert!(toml::from_str::<DescentConfig>("[[parachutes]]\nname = \"a\"\ncdd = 1").is_err());
    }
}
