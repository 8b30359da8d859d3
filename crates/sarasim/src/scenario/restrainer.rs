//! `[restrainer]`: the restrainer section of the scenario file.

use serde::Deserialize;

use super::Checks;

/// The `[restrainer]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct RestrainerConfig {}

impl RestrainerConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`restrainer`).
    pub fn to_params(
        &self,
        _path: &str,
        _checks: &mut Checks,
    ) -> crate::phase::restrainer::RestrainerParams {
        crate::phase::restrainer::RestrainerParams::default()
    }
}
