//! `[mission]`: options of the mission as a whole (not of one phase), read straight into
//! [`MissionOptions`].
//!
//! | key | unit | default | meaning |
//! |---|---|---|---|
//! | `booster_warning_distance_m` | m | 2.0 | warn when the booster comes back this close to the platform after separation/restrainer ([`crate::mission::booster`]) |

use super::Checks;
use crate::mission::MissionOptions;

/// Checks the `[mission]` table (`path` is its key path, `mission`) and returns it.
pub fn to_params(options: &MissionOptions, path: &str, checks: &mut Checks) -> MissionOptions {
    let distance = options.booster_warning_distance_m;
    checks
        .at(path)
        .non_negative("booster_warning_distance_m", distance);
    options.clone()
}
