//! `[platform]`, `[booster]`, `[environment]` and `[integrator]`.

use serde::Deserialize;

/// The `[platform]` table.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct PlatformConfig {}

/// The `[booster]` table.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct BoosterConfig {}

/// The `[environment]` table.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentConfig {}

/// The `[integrator]` table.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct IntegratorConfig {}
