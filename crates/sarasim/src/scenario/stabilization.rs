//! `[stabilization]`: the stabilization section of the scenario file.

use serde::Deserialize;

use super::Checks;

/// The `[stabilization]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct StabilizationConfig {}

impl StabilizationConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`stabilization`).
    pub fn to_params(
        &self,
        _path: &str,
        _checks: &mut Checks,
    ) -> crate::phase::stabilization::StabilizationParams {
        crate::phase::stabilization::StabilizationParams::default()
    }
}
