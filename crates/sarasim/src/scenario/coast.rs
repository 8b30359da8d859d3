//! `[coast]`: the coast section of the scenario file.

use serde::Deserialize;

use super::Checks;

/// The `[coast]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct CoastConfig {}

impl CoastConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`coast`).
    pub fn to_params(&self, _path: &str, _checks: &mut Checks) -> crate::phase::coast::CoastParams {
        crate::phase::coast::CoastParams::default()
    }
}
