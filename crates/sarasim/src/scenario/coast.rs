//! `[coast]`: the coast section of the scenario file (exo-atmospheric flight to the entry
//! interface, and its microgravity).

use serde::Deserialize;

use super::state::InitialStateConfig;
use super::{Checks, mag};
use crate::phase::coast::{
    CoastParams, DEFAULT_DRAG_COEFFICIENT, DEFAULT_ENTRY_ALTITUDE_M, DEFAULT_MAX_DURATION_S,
    DEFAULT_OUTPUT_INTERVAL_S,
};

/// The `[coast]` table, in config units. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct CoastConfig {
    /// Drag coefficient on the platform's reference area (free-molecular blunt body ≈ 2).
    pub drag_coefficient: f64,
    /// Entry-interface altitude where the coast ends, km.
    pub entry_altitude_km: f64,
    /// Longest coast before the phase fails, s.
    pub max_duration_s: f64,
    /// History sampling interval, s.
    pub output_interval_s: f64,
    /// Position of the experiment in body axes from the CG, m (x along the symmetry axis to
    /// the nose; default `[platform] experiment_distance_m` on the axis, [l_m, 0, 0]).
    pub experiment_position_m: Option<[f64; 3]>,
    /// The start state when the coast runs first.
    pub initial: Option<InitialStateConfig>,
}

impl Default for CoastConfig {
    fn default() -> Self {
        Self {
            drag_coefficient: DEFAULT_DRAG_COEFFICIENT,
            entry_altitude_km: DEFAULT_ENTRY_ALTITUDE_M / 1e3,
            max_duration_s: DEFAULT_MAX_DURATION_S,
            output_interval_s: DEFAULT_OUTPUT_INTERVAL_S,
            experiment_position_m: None,
            initial: None,
        }
    }
}

impl CoastConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`coast`),
    /// `platform_length_m` the platform's length (the experiment is inside it).
    pub fn to_params(
        &self,
        path: &str,
        platform_length_m: f64,
        checks: &mut Checks,
    ) -> CoastParams {
        let mut c = checks.at(path);
        if let Some(r) = self.experiment_position_m {
            let key = "experiment_position_m";
            if r.iter().all(|&v| c.finite(key, v)) {
                let distance = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
                if distance > platform_length_m {
                    c.push(
                        key,
                        format!(
                            "the experiment must be inside the platform: at most length_m = \
                             {platform_length_m} m from the CG (got {distance} m)"
                        ),
                    );
                }
            }
        }
        // free-molecular flow on a blunt body gives 2-2.7; 10 is no body's
        let cd = mag(10.0, 4.0, "a drag coefficient");
        c.non_negative_within("drag_coefficient", self.drag_coefficient, cd);
        c.in_range("entry_altitude_km", self.entry_altitude_km, 0.0, 1000.0);
        c.phase_grid(self.max_duration_s, self.output_interval_s);
        CoastParams {
            drag_coefficient: self.drag_coefficient,
            entry_altitude_m: self.entry_altitude_km * 1e3,
            max_duration_s: self.max_duration_s,
            output_interval_s: self.output_interval_s,
            record_history: true,
            experiment_position_m: self.experiment_position_m,
            initial: self
                .initial
                .as_ref()
                .map(|i| i.to_state(&c.key("initial"), c.checks())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_units() {
        let c: CoastConfig = toml::from_str("entry_altitude_km = 120").unwrap();
        let mut checks = Checks::new();
        let p = c.to_params("coast", 1.75, &mut checks);
        assert!(checks.is_ok());
        assert!(p.experiment_position_m.is_none());
        assert!((p.entry_altitude_m - 120e3).abs() < 1e-9);
        assert!((p.drag_coefficient - 2.0).abs() < 1e-15);
        let c: CoastConfig = toml::from_str("drag_coefficient = -1").unwrap();
        let mut checks = Checks::new();
        c.to_params("coast", 1.75, &mut checks);
        assert_eq!(checks.issues()[0].path, "coast.drag_coefficient");
        let c: CoastConfig = toml::from_str("experiment_position_m = [0.3, 0.1, -0.2]").unwrap();
        let mut checks = Checks::new();
        let p = c.to_params("coast", 1.75, &mut checks);
        assert!(checks.is_ok());
        assert_eq!(
            p.experiment_position_m.map(|r| r[2].to_bits()),
            Some((-0.2f64).to_bits())
        );
        let c: CoastConfig = toml::from_str("experiment_position_m = [2.0, 0.0, 0.0]").unwrap();
        let mut checks = Checks::new();
        c.to_params("coast", 1.75, &mut checks);
        assert_eq!(checks.issues()[0].path, "coast.experiment_position_m");
    }
}
