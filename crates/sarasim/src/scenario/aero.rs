//! `[aero]`: the aero section of the scenario file.

use serde::Deserialize;

use super::Checks;

/// The `[aero]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct AeroConfig {}

impl AeroConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`aero`).
    pub fn to_params(&self, _path: &str, _checks: &mut Checks) -> crate::aero::Aerodynamics {
        crate::aero::Aerodynamics::default()
    }
}
