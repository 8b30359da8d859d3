//! `[descent]`: the descent section of the scenario file.

use serde::Deserialize;

use super::Checks;

/// The `[descent]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct DescentConfig {}

impl DescentConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`descent`).
    pub fn to_params(
        &self,
        _path: &str,
        _checks: &mut Checks,
    ) -> crate::phase::descent::DescentParams {
        crate::phase::descent::DescentParams::default()
    }
}
