//! `[separation]`: the separation section of the scenario file.

use serde::Deserialize;

use super::Checks;

/// The `[separation]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct SeparationConfig {}

impl SeparationConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`separation`).
    pub fn to_params(
        &self,
        _path: &str,
        _checks: &mut Checks,
    ) -> crate::phase::separation::SeparationParams {
        crate::phase::separation::SeparationParams::default()
    }
}
