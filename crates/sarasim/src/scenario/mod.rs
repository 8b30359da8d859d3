//! Scenario files: the TOML schema (serde), validation with pointed errors, and conversion into
//! the SI [`MissionSpec`](crate::mission::MissionSpec).
//!
//! Config keys may use the units people use (km, mm, degrees) when the key name says so
//! (`offset_mm`, `altitude_km`, `initial_aoa_deg`); everything is converted to SI here.
//! Unknown keys are errors.
//!
//! Each section's serde type lives in its own module and converts itself with
//! `to_params(&self, path, &mut Checks)`, recording every rejected value as an [`Issue`] that
//! names the key path.

pub mod aero;
pub mod check;
pub mod coast;
pub mod descent;
pub mod entry;
pub mod platform;
pub mod restrainer;
pub mod separation;
pub mod stabilization;
pub mod state;

pub use check::{Checks, Issue};

use serde::Deserialize;

/// The scenario file as written (config units). Every section but `platform` is optional; a
/// phase runs only when its section is present.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Short name of the scenario.
    #[serde(default)]
    pub name: Option<String>,
    /// What the scenario is for, and its sources.
    #[serde(default)]
    pub description: Option<String>,
    /// The platform's mass properties and geometry.
    pub platform: platform::PlatformConfig,
    /// The booster (separation and restrainer need it).
    #[serde(default)]
    pub booster: Option<platform::BoosterConfig>,
    /// Atmosphere, gravity, Earth shape, wind.
    #[serde(default)]
    pub environment: platform::EnvironmentConfig,
    /// Integrator tolerances.
    #[serde(default)]
    pub integrator: platform::IntegratorConfig,
    /// The platform's aerodynamics (entry, stabilisation, descent).
    #[serde(default)]
    pub aero: Option<aero::AeroConfig>,
    /// Separation (SEPAR).
    #[serde(default)]
    pub separation: Option<separation::SeparationConfig>,
    /// Restrainer (RESTR).
    #[serde(default)]
    pub restrainer: Option<restrainer::RestrainerConfig>,
    /// Coast to the entry interface.
    #[serde(default)]
    pub coast: Option<coast::CoastConfig>,
    /// Entry (ENTRY).
    #[serde(default)]
    pub entry: Option<entry::EntryConfig>,
    /// Stabilisation (STAB).
    #[serde(default)]
    pub stabilization: Option<stabilization::StabilizationConfig>,
    /// Descent under parachutes (TRAJDIN).
    #[serde(default)]
    pub descent: Option<descent::DescentConfig>,
}
