//! `[entry]`: the entry section of the scenario file.

use serde::Deserialize;

use super::Checks;

/// The `[entry]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct EntryConfig {}

impl EntryConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`entry`).
    pub fn to_params(&self, _path: &str, _checks: &mut Checks) -> crate::phase::entry::EntryParams {
        crate::phase::entry::EntryParams::default()
    }
}
