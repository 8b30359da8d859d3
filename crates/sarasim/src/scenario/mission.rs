//! `[mission]`: options of the mission as a whole (not of one phase).
//!
//! | key | unit | default | meaning |
//! |---|---|---|---|
//! | `booster_warning_distance_m` | m | 2.0 | warn when the booster comes back this close to the platform after separation/restrainer ([`crate::mission::booster`]) |

use serde::Deserialize;

use super::Checks;
use crate::mission::MissionOptions;
use crate::mission::booster::DEFAULT_BOOSTER_WARNING_DISTANCE_M;

/// The `[mission]` table, in config units. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MissionConfig {
    /// Warning distance for a returning booster, m (default
    /// [`DEFAULT_BOOSTER_WARNING_DISTANCE_M`]).
    #[serde(default = "default_booster_warning_distance_m")]
    pub booster_warning_distance_m: f64,
}

fn default_booster_warning_distance_m() -> f64 {
    DEFAULT_BOOSTER_WARNING_DISTANCE_M
}

impl Default for MissionConfig {
    fn default() -> Self {
        Self {
            booster_warning_distance_m: DEFAULT_BOOSTER_WARNING_DISTANCE_M,
        }
    }
}

impl MissionConfig {
    /// Checks the table and converts it to SI; `path` is its key path (`mission`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> MissionOptions {
        checks.non_negative(
            &format!("{path}.booster_warning_distance_m"),
            self.booster_warning_distance_m,
        );
        MissionOptions {
            booster_warning_distance_m: self.booster_warning_distance_m,
        }
    }
}
