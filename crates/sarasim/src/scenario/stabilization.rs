//! `[stabilization]`: the stabilization section of the scenario file.

use serde::Deserialize;

/// The `[stabilization]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct StabilizationConfig {}
