//! `[requirements]`: limits the mission is checked against (and Monte Carlo campaigns give the
//! probability of meeting).

use serde::Deserialize;

use super::Checks;
use crate::mission::Requirements;

/// The `[requirements]` table, in config units. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct RequirementsConfig {
    /// Largest rotational microgravity level G_m (eq 12) during the coast, dimensionless.
    #[serde(default)]
    pub max_g_m: Option<f64>,
    /// Largest lateral load factor (eq 21), g.
    #[serde(default)]
    pub max_lateral_g: Option<f64>,
    /// Largest angle of attack at drag-chute deployment, deg.
    #[serde(default)]
    pub max_aoa_at_deployment_deg: Option<f64>,
    /// Largest splashdown speed, m/s.
    #[serde(default)]
    pub max_splashdown_speed_m_s: Option<f64>,
}

impl RequirementsConfig {
    /// Checks the table and converts it to SI; `path` is its key path (`requirements`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> Requirements {
        let mut positive = |key: &str, v: Option<f64>| {
            if let Some(v) = v {
                checks.positive(&format!("{path}.{key}"), v);
            }
            v
        };
        Requirements {
            max_g_m: positive("max_g_m", self.max_g_m),
            max_lateral_g: positive("max_lateral_g", self.max_lateral_g),
            max_aoa_at_deployment_rad: positive(
                "max_aoa_at_deployment_deg",
                self.max_aoa_at_deployment_deg,
            )
            .map(f64::to_radians),
            max_splashdown_speed_m_s: positive(
                "max_splashdown_speed_m_s",
                self.max_splashdown_speed_m_s,
            ),
        }
    }
}
