//! `[coast]`: the coast section of the scenario file.

use serde::Deserialize;

/// The `[coast]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct CoastConfig {}
