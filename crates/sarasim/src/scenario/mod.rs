//! Scenario files: the TOML schema (serde), validation with pointed errors, and conversion into
//! the SI [`MissionSpec`].
//!
//! Config keys may use the units people use (km, mm, degrees) when the key name says so
//! (`offset_mm`, `altitude_km`, `initial_aoa_deg`); everything is converted to SI here.
//! Unknown keys are errors.
//!
//! Each section's serde type lives in its own module and converts itself with
//! `to_params(&self, path, &mut Checks)`, recording every rejected value as an [`Issue`] that
//! names the key path (through an [`At`], the collector positioned at the section).
//!
//! Schema conventions: every table is `deny_unknown_fields`; a table whose keys are all
//! optional is `#[serde(default)]` as a whole, its defaults in one `Default` impl; an
//! `Option` key may be absent (serde's rule, no attribute); a key named after a domain enum
//! (`model = "paper"`, `mach_policy`, `type`) deserializes into that enum directly. A new
//! section is a module here, a field of [`ScenarioFile`] and a line of
//! [`ScenarioFile::to_spec_with`].
//!
//! Entry point: [`load_str`] (text + `--set` [`Override`]s → [`Scenario`], or a
//! [`ScenarioError`] whose [`Diagnostic`]s name the file, line, column and key path). The
//! pipeline is described in [`load`].

pub mod aero;
pub mod bounds;
pub mod check;
pub mod coast;
pub mod descent;
pub mod dispersions;
pub mod dynamics;
pub mod entry;
pub mod environment;
pub mod extends;
pub mod integrator;
pub mod load;
pub mod load_error;
pub mod load_path;
pub mod mission;
pub mod platform;
pub mod requirements;
pub mod restrainer;
pub mod separation;
pub mod stabilization;
pub mod state;

pub use check::{At, Checks, Issue, Magnitude, mag};
pub use load::{Document, Scenario, load_str, load_str_with};
pub use load_error::{Diagnostic, Location, Origin, ScenarioError};
pub use load_path::{KeyPath, KeyPathError, Override, OverrideError, Segment};

use serde::Deserialize;

use crate::mission::{MissionSpec, PhaseSpec};

/// The scenario file as written (config units). Every section but `platform` is optional; a
/// phase runs only when its section is present.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Short name of the scenario.
    pub name: Option<String>,
    /// What the scenario is for, and its sources.
    pub description: Option<String>,
    /// The platform's mass properties and geometry.
    pub platform: platform::PlatformConfig,
    /// The booster (separation and restrainer need it).
    pub booster: Option<platform::BoosterConfig>,
    /// Atmosphere, gravity, Earth shape, wind.
    #[serde(default)]
    pub environment: environment::EnvironmentConfig,
    /// The equations of motion (`model = "planar" | "six_dof"`).
    #[serde(default)]
    pub dynamics: dynamics::DynamicsConfig,
    /// Integrator tolerances.
    #[serde(default)]
    pub integrator: integrator::IntegratorConfig,
    /// The platform's aerodynamics (entry, stabilisation, descent).
    pub aero: Option<aero::AeroConfig>,
    /// Separation (SEPAR).
    pub separation: Option<separation::SeparationConfig>,
    /// Restrainer (RESTR).
    pub restrainer: Option<restrainer::RestrainerConfig>,
    /// Coast to the entry interface.
    pub coast: Option<coast::CoastConfig>,
    /// Entry (ENTRY).
    pub entry: Option<entry::EntryConfig>,
    /// Stabilisation (STAB).
    pub stabilization: Option<stabilization::StabilizationConfig>,
    /// Descent under parachutes (TRAJDIN).
    pub descent: Option<descent::DescentConfig>,
    /// Options of the mission as a whole (booster-proximity warning).
    pub mission: Option<crate::mission::MissionOptions>,
    /// Limits the mission is checked against.
    pub requirements: Option<requirements::RequirementsConfig>,
    /// What a Monte Carlo campaign varies.
    pub dispersions: Option<Vec<dispersions::DispersionConfig>>,
}

/// A whole scenario in SI: the mission and the tables beside it.
#[derive(Clone, Debug, PartialEq)]
pub struct Converted {
    /// The phases and what they share.
    pub spec: MissionSpec,
    /// The `[requirements]` limits (empty when the scenario sets none).
    pub requirements: crate::mission::Requirements,
    /// The `[mission]` options (defaults when the scenario has no such table).
    pub mission: crate::mission::MissionOptions,
    /// The `[[dispersions]]` of a Monte Carlo campaign (empty when none).
    pub dispersions: Vec<crate::dispersion::Dispersion>,
}

impl ScenarioFile {
    /// Checks and converts every table, the mission's sections first, then `[requirements]`,
    /// `[mission]` and `[[dispersions]]` (the order of the diagnostics): what the loader and a
    /// campaign's runs both do with a file.
    pub fn convert(
        &self,
        checks: &mut Checks,
        read_file: &dyn Fn(&str) -> Result<String, String>,
    ) -> Converted {
        let spec = self.to_spec_with(checks, read_file);
        let requirements = self
            .requirements
            .as_ref()
            .map(|r| r.to_params("requirements", checks, &spec.configured_phases()))
            .unwrap_or_default();
        let mission = self
            .mission
            .as_ref()
            .map(|m| mission::to_params(m, "mission", checks))
            .unwrap_or_default();
        let dispersions = self
            .dispersions
            .as_deref()
            .map(|d| dispersions::to_params(d, "dispersions", checks))
            .unwrap_or_default();
        Converted {
            spec,
            requirements,
            mission,
            dispersions,
        }
    }

    /// Checks every section and converts the scenario to SI, recording every rejected value in
    /// `checks` (the spec returned alongside is then not meant to be run).
    pub fn to_spec(&self, checks: &mut Checks) -> MissionSpec {
        self.to_spec_with(checks, &aero::no_file_access)
    }

    /// [`ScenarioFile::to_spec`] for a loader that can read the files a scenario names
    /// (`[aero.table] file`, `[aero.damping] table`): `read_file(name)` returns the text of
    /// `name`, resolved relative to the scenario file, or why it cannot.
    pub fn to_spec_with(
        &self,
        checks: &mut Checks,
        read_file: &dyn Fn(&str) -> Result<String, String>,
    ) -> MissionSpec {
        let spec = self.sections_to_spec(checks, read_file);
        bounds::check_time_grids(&spec, checks);
        spec
    }

    fn sections_to_spec(
        &self,
        checks: &mut Checks,
        read_file: &dyn Fn(&str) -> Result<String, String>,
    ) -> MissionSpec {
        let platform = self.platform.to_params("platform", checks);
        let booster = self.booster.as_ref().map(|b| {
            let needs_length = self.separation.is_some() || self.restrainer.is_some();
            b.to_params("booster", platform.radius_m, needs_length, checks)
        });
        if self.booster.is_none() {
            for (section, present) in [
                ("separation", self.separation.is_some()),
                ("restrainer", self.restrainer.is_some()),
            ] {
                if present {
                    checks.push(
                        section,
                        "needs the booster: add a [booster] table (mass_kg, pitch_inertia_kg_m2)",
                    );
                }
            }
        }
        // in this order, so that the diagnostics come in the order of the sections
        let environment = self.environment.to_params("environment", checks, read_file);
        let site = self.environment.site.to_params("environment.site", checks);
        // the separation's pin-stop model flies in three dimensions, its paper model planar
        let separation_planar = self
            .separation
            .as_ref()
            .is_some_and(|c| c.model == crate::phase::separation::SeparationModel::Paper);
        // so does the restrainer's tether, its paper model planar
        let restrainer_planar = self
            .restrainer
            .as_ref()
            .is_some_and(|c| c.model == crate::phase::restrainer::RestrainerModel::Paper);
        let planar_phases: Vec<&str> = [
            ("separation (model = \"paper\")", separation_planar),
            ("restrainer (model = \"paper\")", restrainer_planar),
        ]
        .into_iter()
        .filter_map(|(name, present)| present.then_some(name))
        .collect();
        let dynamics = self
            .dynamics
            .to_params("dynamics", &platform, &planar_phases, checks);
        if dynamics == crate::dynamics::DynamicsModel::Planar
            && platform.cg_offset_m.iter().any(|&v| v != 0.0)
        {
            checks.push(
                "platform.cg_offset_m",
                format!(
                    "a CG off the axis ({:?} m) needs [dynamics] model = \"six_dof\": the planar \
                     model keeps the CG on the axis",
                    platform.cg_offset_m
                ),
            );
        }
        earth_needs_six_dof(&environment, dynamics, &planar_phases, checks);
        let integrator = self.integrator.to_params("integrator", checks);
        let aero = self.aero.as_ref().map(|c| {
            let ctx = aero::AeroContext::from_platform(&platform);
            c.to_params_with("aero", checks, &ctx, read_file)
        });
        let separation = self.separation.as_ref().map(|c| {
            let params = c.to_params("separation", checks);
            // the offset rule x0 in [0, 2R] with R the joint's default, the platform's
            // radius (an explicit joint_radius_m is checked by the section)
            let r = platform.radius_m;
            if c.joint_radius_m.is_none()
                && r.is_finite()
                && r > 0.0
                && c.offset_mm.is_finite()
                && c.offset_mm > 2e3 * r
            {
                checks.push(
                    "separation.offset_mm",
                    format!(
                        "must be at most the joint diameter 2R = {} mm (got {}; R is \
                         platform.radius_m, or set separation.joint_radius_m)",
                        2e3 * r,
                        c.offset_mm
                    ),
                );
            }
            let three_d = dynamics == crate::dynamics::DynamicsModel::SixDof
                && c.model == crate::phase::separation::SeparationModel::PinStop;
            if three_d {
                // the booster's tensor: a located error before a run
                if let Some(b) = booster
                    .as_ref()
                    .filter(|_| !checks.rejected_under("booster"))
                {
                    if let Err(e) = crate::dynamics::rigid_body::InertiaTensor::axisymmetric(
                        b.roll_inertia_kg_m2,
                        b.pitch_inertia_kg_m2,
                    ) {
                        checks.push(
                            "booster.roll_inertia_kg_m2",
                            format!(
                                "the separation in three dimensions needs a physical inertia \
                                 tensor (roll {} kg m², pitch = yaw {} kg m²): {e}",
                                b.roll_inertia_kg_m2, b.pitch_inertia_kg_m2
                            ),
                        );
                    }
                }
            } else {
                if c.roll_rate_rad_s != 0.0 {
                    checks.push(
                        "separation.roll_rate_rad_s",
                        "a roll rate at release needs [dynamics] model = \"six_dof\" (and the \
                         separation's model = \"pin_stop\"): the planar separation has no roll",
                    );
                }
                let why = "by the planar separation (it flies in three dimensions under \
                           dynamics.model = \"six_dof\" with model = \"pin_stop\")";
                if c.skew_azimuth_deg != 0.0 {
                    checks.warn("separation.skew_azimuth_deg", format!("is ignored {why}"));
                }
                let tilted_table = c
                    .springs
                    .as_ref()
                    .is_some_and(|s| s.iter().any(|e| e.tilt_deg.is_some_and(|t| t != 0.0)));
                if tilted_table {
                    checks.warn("separation.springs", format!("tilt_deg is ignored {why}"));
                }
                if c.tilts_deg
                    .as_ref()
                    .is_some_and(|t| t.iter().any(|t| *t != 0.0))
                {
                    checks.warn("separation.tilts_deg", format!("is ignored {why}"));
                }
            }
            PhaseSpec::Separation(params)
        });
        let restrainer = self
            .restrainer
            .as_ref()
            .map(|c| PhaseSpec::Restrainer(c.to_params("restrainer", checks)));
        let coast = self
            .coast
            .as_ref()
            .map(|c| PhaseSpec::Coast(c.to_params("coast", platform.length_m, checks)));
        let entry = self
            .entry
            .as_ref()
            .map(|c| PhaseSpec::Entry(c.to_params("entry", checks)));
        let stabilization = self.stabilization.as_ref().map(|c| {
            let mut params = c.to_params("stabilization", checks);
            params.integrator_method = self.integrator.stabilization_method();
            PhaseSpec::Stabilization(params)
        });
        let descent = self.descent.as_ref().map(|c| {
            let mut params = c.to_params("descent", checks);
            params.integrator_method = self.integrator.descent_method();
            PhaseSpec::Descent(params)
        });
        let mut spec = MissionSpec {
            environment,
            site,
            dynamics,
            integrator,
            aero,
            phases: [separation, restrainer, coast, entry, stabilization, descent]
                .into_iter()
                .flatten()
                .collect(),
            platform,
            booster,
        };
        spec.resolve_shared_inputs();
        spec
    }
}

/// The rotating WGS84 Earth is flown by the rigid body only: under the planar model it is an
/// error (the planar phases would fly the sphere), under six_dof a warning names the phases
/// that still fly the non-rotating sphere.
fn earth_needs_six_dof(
    environment: &crate::environment::Environment,
    dynamics: crate::dynamics::DynamicsModel,
    planar_phases: &[&str],
    checks: &mut Checks,
) {
    if environment.rotating.is_none() {
        return;
    }
    if dynamics != crate::dynamics::DynamicsModel::SixDof {
        checks.push(
            "environment.earth",
            "\"wgs84_rotating\" is flown by the rigid body: it needs [dynamics] model = \
             \"six_dof\" (the planar model knows only the non-rotating sphere and the flat Earth)",
        );
    } else if !planar_phases.is_empty() {
        checks.warn(
            "environment.earth",
            format!(
                "\"wgs84_rotating\": {} fly planar over the non-rotating sphere of \
                 environment.earth_radius_km (gravity environment.gravity), from the \
                 hand-over state's downrange, crossrange, height and Earth-relative velocity",
                planar_phases.join(", ")
            ),
        );
    }
}
