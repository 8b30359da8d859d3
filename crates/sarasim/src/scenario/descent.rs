//! `[descent]`: the descent under parachutes (TRAJDIN, paper §8).
//!
//! ```toml
//! [descent]
//! ground_altitude_m = 0.0
//! [descent.initial]                  # used when the descent runs first
//! altitude_km = 6.0
//! velocity_m_s = 135.0
//! flight_path_deg = -90.0
//! aoa_deg = 10.0
//! [[descent.parachutes]]
//! name = "drag"
//! cd = 0.55
//! area_m2 = 4.0
//! deploy_time_s = 0.0
//! release_after = "main"
//! [[descent.parachutes]]
//! name = "main"
//! cd = 0.8
//! area_m2 = 40.0
//! deploy_altitude_m = 4500.0
//! inflation = "knacke"
//! type = "extended_skirt"
//! ```
//!
//! Every key is plain (no nested tables inside a parachute) so that `--set
//! descent.parachutes[1].inflation="knacke"` reaches it. Keys and defaults: docs/scenario.md.

use serde::Deserialize;

use super::state::InitialStateConfig;
use super::{Checks, bounds};
use crate::parachute::{
    self, AddedMass, CanopyType, FillingLaw, Inflation, Reefing, canopy_volume_m3,
};
use crate::phase::descent::{
    AfterEvent, Attachment, ChuteEvent, DescentParams, HistoryMode, MAX_PARACHUTES, ParachuteSpec,
    PlatformAero, SettledModel, Trigger,
};

/// The `[descent]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DescentConfig {
    /// Start state when the descent runs first.
    #[serde(default)]
    pub initial: Option<InitialStateConfig>,
    /// The parachutes, in any order (triggers decide when each acts).
    #[serde(default)]
    pub parachutes: Vec<ParachuteConfig>,
    /// Altitude of the ground (sea) where the phase ends, m.
    #[serde(default)]
    pub ground_altitude_m: f64,
    /// Added mass of the canopy air: "none", "rocketpy" (porosity fit) or "lamb" (spheroid).
    #[serde(default)]
    pub added_mass: AddedMassModel,
    /// Whether the platform's own aerodynamics (`[aero]`) acts during the descent.
    #[serde(default = "yes")]
    pub platform_aero: bool,
    /// Angle of attack below which the platform counts as settled, deg.
    #[serde(default = "default_settling_aoa_deg")]
    pub settling_aoa_deg: f64,
    /// Longest descent allowed before the run is an error, s.
    #[serde(default = "default_max_duration_s")]
    pub max_duration_s: f64,
    /// Relative tolerance of the integrator for this phase (overrides `[integrator]`).
    #[serde(default)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of the integrator for this phase (overrides `[integrator]`).
    #[serde(default)]
    pub atol: Option<f64>,
    /// Largest integration step, s.
    #[serde(default)]
    pub max_step_s: Option<f64>,
    /// History rows: "every_step", "interval" (every `output_interval_s`) or "none".
    #[serde(default)]
    pub history: HistoryConfig,
    /// Sampling interval of the history when `history = "interval"`, s.
    #[serde(default = "default_output_interval_s")]
    pub output_interval_s: f64,
    /// Model once settled under fully open canopies: "quasi_steady" or "full".
    #[serde(default)]
    pub settled_model: SettledModelConfig,
}

/// `descent.settled_model`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum SettledModelConfig {
    /// First-order slow manifold while valid (fast).
    #[default]
    QuasiSteady,
    /// Rigid-body model to the ground.
    Full,
}

fn yes() -> bool {
    true
}
fn default_settling_aoa_deg() -> f64 {
    2.0
}
fn default_max_duration_s() -> f64 {
    3600.0
}
fn default_output_interval_s() -> f64 {
    0.1
}

impl Default for DescentConfig {
    fn default() -> Self {
        Self {
            initial: None,
            parachutes: Vec::new(),
            ground_altitude_m: 0.0,
            added_mass: AddedMassModel::None,
            platform_aero: true,
            settling_aoa_deg: default_settling_aoa_deg(),
            max_duration_s: default_max_duration_s(),
            rtol: None,
            atol: None,
            max_step_s: None,
            history: HistoryConfig::EveryStep,
            output_interval_s: default_output_interval_s(),
            settled_model: SettledModelConfig::QuasiSteady,
        }
    }
}

/// The added-mass model of every canopy.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum AddedMassModel {
    /// No added mass.
    #[default]
    None,
    /// RocketPy's porosity fit k = 1.068 (1 − 1.465 λ − 0.25975 λ² + 1.2626 λ³).
    Rocketpy,
    /// Lamb's coefficient of a spheroid of the canopy's radius and height.
    Lamb,
}

/// History sampling.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum HistoryConfig {
    /// A row after every accepted step and at every event.
    #[default]
    EveryStep,
    /// A row every `output_interval_s` and at every event.
    Interval,
    /// No history (summary only; fastest).
    None,
}

/// Inflation model names.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum InflationConfig {
    /// Full drag area at line stretch.
    #[default]
    Instant,
    /// Knacke: t_f = n D0 / V, drag area (t/t_f)^j.
    Knacke,
}

/// Canopy type names (`docs/references.md` §5 table).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CanopyTypeConfig {
    /// Flat circular.
    FlatCircular,
    /// Conical / triconical.
    Conical,
    /// Extended skirt.
    ExtendedSkirt,
    /// Ribbon.
    Ribbon,
    /// Ringslot.
    Ringslot,
    /// Ringsail.
    Ringsail,
    /// Disk-gap-band.
    DiskGapBand,
    /// Cross.
    Cross,
}

impl From<CanopyTypeConfig> for CanopyType {
    fn from(c: CanopyTypeConfig) -> Self {
        match c {
            CanopyTypeConfig::FlatCircular => CanopyType::FlatCircular,
            CanopyTypeConfig::Conical => CanopyType::Conical,
            CanopyTypeConfig::ExtendedSkirt => CanopyType::ExtendedSkirt,
            CanopyTypeConfig::Ribbon => CanopyType::Ribbon,
            CanopyTypeConfig::Ringslot => CanopyType::Ringslot,
            CanopyTypeConfig::Ringsail => CanopyType::Ringsail,
            CanopyTypeConfig::DiskGapBand => CanopyType::DiskGapBand,
            CanopyTypeConfig::Cross => CanopyType::Cross,
        }
    }
}

/// Events of another parachute a trigger can follow.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum ChuteEventConfig {
    /// Its deployment (line stretch, start of inflation).
    #[default]
    Deploy,
    /// The end of its inflation (full open).
    Open,
    /// Its release.
    Release,
}

impl From<ChuteEventConfig> for ChuteEvent {
    fn from(c: ChuteEventConfig) -> Self {
        match c {
            ChuteEventConfig::Deploy => ChuteEvent::Deploy,
            ChuteEventConfig::Open => ChuteEvent::FullOpen,
            ChuteEventConfig::Release => ChuteEvent::Release,
        }
    }
}

/// One `[[descent.parachutes]]` entry, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct ParachuteConfig {
    /// Name (letters, digits, `_`); used in summary keys and history columns.
    pub name: String,
    /// Canopy type: gives C_D (when `cd` is absent), C_x and the Knacke constants.
    #[serde(default, rename = "type")]
    pub canopy_type: Option<CanopyTypeConfig>,
    /// Drag coefficient on the nominal area.
    #[serde(default)]
    pub cd: Option<f64>,
    /// Nominal canopy area S0, m².
    #[serde(default)]
    pub area_m2: Option<f64>,
    /// Nominal diameter D0, m (alternative to `area_m2`: S0 = π D0²/4).
    #[serde(default)]
    pub diameter_m: Option<f64>,
    /// Drag area C_D S directly, m² (alternative to `cd` with an area).
    #[serde(default)]
    pub drag_area_m2: Option<f64>,
    /// Inflation model: "instant" or "knacke".
    #[serde(default)]
    pub inflation: InflationConfig,
    /// Knacke fill constant n (t_f = n D0/V); default from `type`.
    #[serde(default)]
    pub fill_constant: Option<f64>,
    /// Knacke inflation exponent j; default from `type`.
    #[serde(default)]
    pub inflation_exponent: Option<f64>,
    /// Exponent e of the altitude scaling (1.225/ρ)^e of the filling time.
    #[serde(default)]
    pub fill_density_exponent: f64,
    /// Opening-force coefficient C_x for the Pflanz estimate; default from `type`, else 1.
    #[serde(default)]
    pub opening_force_coefficient: Option<f64>,
    /// Riser attachment distance behind the CG along the axis, m (default: the base).
    #[serde(default)]
    pub attachment_behind_cg_m: Option<f64>,
    /// Riser attachment offset along the body normal, m.
    #[serde(default)]
    pub attachment_lateral_m: f64,
    /// Reefed drag area, m² (reefing on when given with `reefing_cutter_s`).
    #[serde(default)]
    pub reefed_drag_area_m2: Option<f64>,
    /// Reefing line cutter time after line stretch, s.
    #[serde(default)]
    pub reefing_cutter_s: Option<f64>,
    /// Canopy porosity λ (RocketPy added mass).
    #[serde(default)]
    pub porosity: f64,
    /// Inflated canopy radius R_p, m (added mass; default D0/2).
    #[serde(default)]
    pub canopy_radius_m: Option<f64>,
    /// Inflated canopy height h_p, m (added mass; default R_p).
    #[serde(default)]
    pub canopy_height_m: Option<f64>,
    /// Deploy when the altitude falls to this, m.
    #[serde(default)]
    pub deploy_altitude_m: Option<f64>,
    /// Deploy at this time after the phase start, s.
    #[serde(default)]
    pub deploy_time_s: Option<f64>,
    /// Rated (largest allowed) dynamic pressure at deployment, Pa; `sarasim check` warns when
    /// the nominal flight deploys above it. Not used by the flight.
    #[serde(default)]
    pub max_deploy_q_pa: Option<f64>,
    /// Rated (largest allowed) Mach number at deployment; `sarasim check` warns above it.
    #[serde(default)]
    pub max_deploy_mach: Option<f64>,
    /// Deploy after an event of the parachute of this name.
    #[serde(default)]
    pub deploy_after: Option<String>,
    /// Which event of `deploy_after`: "deploy", "open" or "release".
    #[serde(default)]
    pub deploy_after_event: ChuteEventConfig,
    /// Delay after that event, s.
    #[serde(default)]
    pub deploy_delay_s: f64,
    /// Deploy when the airspeed falls to this, m/s.
    #[serde(default)]
    pub deploy_speed_m_s: Option<f64>,
    /// Deploy when the dynamic pressure falls to this, Pa.
    #[serde(default)]
    pub deploy_dynamic_pressure_pa: Option<f64>,
    /// Release when the altitude falls to this, m.
    #[serde(default)]
    pub release_altitude_m: Option<f64>,
    /// Release at this time after the phase start, s.
    #[serde(default)]
    pub release_time_s: Option<f64>,
    /// Release after an event of the parachute of this name.
    #[serde(default)]
    pub release_after: Option<String>,
    /// Which event of `release_after`.
    #[serde(default)]
    pub release_after_event: ChuteEventConfig,
    /// Delay after that event, s.
    #[serde(default)]
    pub release_delay_s: f64,
    /// Release when the airspeed falls to this, m/s.
    #[serde(default)]
    pub release_speed_m_s: Option<f64>,
    /// Release when the dynamic pressure falls to this, Pa.
    #[serde(default)]
    pub release_dynamic_pressure_pa: Option<f64>,
}

/// The trigger keys of one parachute, for one prefix (`deploy` or `release`).
struct TriggerKeys<'a> {
    altitude_m: Option<f64>,
    time_s: Option<f64>,
    after: &'a Option<String>,
    after_event: ChuteEventConfig,
    delay_s: f64,
    speed_m_s: Option<f64>,
    dynamic_pressure_pa: Option<f64>,
}

fn trigger(
    keys: TriggerKeys<'_>,
    prefix: &str,
    path: &str,
    me: usize,
    names: &[&str],
    checks: &mut Checks,
) -> Trigger {
    let k = |s: &str| format!("{path}.{prefix}_{s}");
    if let Some(h) = keys.altitude_m {
        if checks.finite(&k("altitude_m"), h) {
            bounds::magnitude(
                checks,
                &k("altitude_m"),
                h,
                bounds::MAX_ALTITUDE_KM * 1e3,
                5e4,
                "a parachute trigger altitude in m",
            );
        }
    }
    if let Some(t) = keys.time_s {
        if checks.non_negative(&k("time_s"), t) {
            bounds::check_duration(checks, &k("time_s"), t);
        }
    }
    if let Some(v) = keys.speed_m_s {
        if checks.positive(&k("speed_m_s"), v) {
            bounds::magnitude(
                checks,
                &k("speed_m_s"),
                v,
                bounds::MAX_SPEED_M_S,
                1e3,
                "a parachute trigger speed in m/s",
            );
        }
    }
    if let Some(q) = keys.dynamic_pressure_pa {
        checks.positive(&k("dynamic_pressure_pa"), q);
    }
    if checks.non_negative(&k("delay_s"), keys.delay_s) {
        bounds::check_duration(checks, &k("delay_s"), keys.delay_s);
    }
    let after = match keys.after {
        None => {
            if keys.delay_s != 0.0 {
                checks.push(
                    k("delay_s"),
                    format!("needs {prefix}_after (use {prefix}_time_s for a delay after the phase start)"),
                );
            }
            None
        }
        Some(name) => match names.iter().position(|n| n == name) {
            Some(i) if i == me => {
                checks.push(k("after"), "a parachute cannot wait for itself");
                None
            }
            Some(i) => Some(AfterEvent {
                parachute: i,
                event: keys.after_event.into(),
                delay_s: keys.delay_s,
            }),
            None => {
                checks.push(
                    k("after"),
                    format!("no parachute named '{name}' (known: {})", names.join(", ")),
                );
                None
            }
        },
    };
    Trigger {
        altitude_m: keys.altitude_m,
        time_s: keys.time_s,
        after,
        speed_m_s: keys.speed_m_s,
        dynamic_pressure_pa: keys.dynamic_pressure_pa,
    }
}

impl ParachuteConfig {
    fn to_spec(
        &self,
        path: &str,
        me: usize,
        names: &[&str],
        added_mass: AddedMassModel,
        checks: &mut Checks,
    ) -> ParachuteSpec {
        let k = |s: &str| format!("{path}.{s}");
        if self.name.is_empty()
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            checks.push(
                k("name"),
                format!(
                    "must be non-empty letters, digits or '_' (got '{}')",
                    self.name
                ),
            );
        }
        if names[..me].contains(&self.name.as_str()) {
            checks.push(
                k("name"),
                format!("duplicate parachute name '{}'", self.name),
            );
        }
        let canopy = self.canopy_type.map(CanopyType::from);
        let constants = canopy.map(CanopyType::constants);
        // The type's name and why it gives no constant, for the errors below.
        let unchecked = canopy.filter(|t| !t.has_checked_constants()).map(|t| {
            format!(
                "type `{}` has no published constants in docs/references.md §5",
                t.as_str()
            )
        });

        // Area and diameter.
        let area = match (self.area_m2, self.diameter_m) {
            (Some(a), None) => (checks.positive(&k("area_m2"), a)
                && checks.physical(
                    &k("area_m2"),
                    a,
                    (1e-4, 1e5),
                    (0.1, 5e3),
                    "a canopy's nominal area in m²",
                ))
            .then_some(a),
            (None, Some(d)) => (checks.positive(&k("diameter_m"), d)
                && checks.physical(
                    &k("diameter_m"),
                    d,
                    (1e-2, 400.0),
                    (0.3, 80.0),
                    "a canopy's nominal diameter in m",
                ))
            .then_some(std::f64::consts::PI * d * d / 4.0),
            (Some(_), Some(_)) => {
                checks.push(k("diameter_m"), "give area_m2 or diameter_m, not both");
                None
            }
            (None, None) => None,
        };
        let cd = match self.cd {
            Some(c) => (checks.positive(&k("cd"), c)
                && checks.physical(
                    &k("cd"),
                    c,
                    (1e-3, 10.0),
                    (0.2, 2.5),
                    "a parachute's drag coefficient",
                ))
            .then_some(c),
            None if unchecked.is_some() && self.drag_area_m2.is_none() => {
                checks.push(
                    k("cd"),
                    format!(
                        "missing: {} (give cd)",
                        unchecked.as_deref().unwrap_or_default()
                    ),
                );
                Some(1.0)
            }
            None => constants.map(|c| c.nominal_drag_coefficient()),
        };
        let area_given = self.area_m2.is_some() || self.diameter_m.is_some();
        let drag_area = if let Some(cds) = self.drag_area_m2 {
            if self.cd.is_some() {
                checks.push(k("drag_area_m2"), "give drag_area_m2 or cd, not both");
            }
            if checks.positive(&k("drag_area_m2"), cds)
                && checks.physical(
                    &k("drag_area_m2"),
                    cds,
                    (1e-4, 1e5),
                    (0.05, 5e3),
                    "a canopy's drag area in m²",
                )
            {
                cds
            } else {
                1.0
            }
        } else {
            match (cd, area) {
                (Some(c), Some(a)) => c * a,
                (None, _) if self.cd.is_none() => {
                    checks.push(k("cd"), "missing (give cd, or a type with tabulated C_D)");
                    1.0
                }
                (_, None) if !area_given => {
                    checks.push(
                        k("area_m2"),
                        "missing (give area_m2, diameter_m or drag_area_m2)",
                    );
                    1.0
                }
                // A rejected cd or area: already reported.
                _ => 1.0,
            }
        };
        // Nominal area for D0: the given area, else the drag area over C_D (or C_D = 1).
        let nominal_area = area.unwrap_or_else(|| drag_area / cd.unwrap_or(1.0));
        let d0 = parachute::nominal_diameter_m(nominal_area.max(0.0));

        // the Knacke constants are checked whatever the inflation model; unused, they warn
        if self.inflation == InflationConfig::Instant {
            if let Some(n) = self.fill_constant {
                checks.positive(&k("fill_constant"), n);
                checks.ignored(&k("fill_constant"), "with inflation = \"instant\"");
            }
            if let Some(j) = self.inflation_exponent {
                checks.in_range(&k("inflation_exponent"), j, 0.1, 20.0);
                checks.ignored(&k("inflation_exponent"), "with inflation = \"instant\"");
            }
            if self.fill_density_exponent != 0.0 {
                checks.in_range(
                    &k("fill_density_exponent"),
                    self.fill_density_exponent,
                    0.0,
                    3.0,
                );
                checks.ignored(&k("fill_density_exponent"), "with inflation = \"instant\"");
            }
        }
        let inflation = match self.inflation {
            InflationConfig::Instant => Inflation::Instant,
            InflationConfig::Knacke => {
                let filling = match self.fill_constant {
                    Some(n) => {
                        checks.positive(&k("fill_constant"), n);
                        FillingLaw::FillConstant { n }
                    }
                    None => match constants.and_then(|c| c.filling) {
                        Some(f) => f,
                        None => {
                            checks.push(
                                k("fill_constant"),
                                match &unchecked {
                                    Some(why) => {
                                        format!("knacke inflation needs fill_constant: {why}")
                                    }
                                    None => "knacke inflation needs fill_constant (or a type \
                                             that tabulates it)"
                                        .to_owned(),
                                },
                            );
                            FillingLaw::FillConstant { n: 1.0 }
                        }
                    },
                };
                let exponent = match self.inflation_exponent {
                    Some(j) => {
                        checks.in_range(&k("inflation_exponent"), j, 0.1, 20.0);
                        j
                    }
                    None => match constants.and_then(|c| c.inflation_exponent) {
                        Some(j) => j,
                        None => {
                            checks.push(
                                k("inflation_exponent"),
                                match &unchecked {
                                    Some(why) => {
                                        format!("knacke inflation needs inflation_exponent: {why}")
                                    }
                                    None => "knacke inflation needs inflation_exponent (or a \
                                             type that tabulates it)"
                                        .to_owned(),
                                },
                            );
                            1.0
                        }
                    },
                };
                checks.in_range(
                    &k("fill_density_exponent"),
                    self.fill_density_exponent,
                    0.0,
                    3.0,
                );
                Inflation::Knacke {
                    filling,
                    exponent,
                    density_exponent: self.fill_density_exponent,
                }
            }
        };
        let cx = match self.opening_force_coefficient {
            Some(c) => {
                checks.in_range(&k("opening_force_coefficient"), c, 1.0, 5.0);
                c
            }
            None => constants.map_or(1.0, |c| c.nominal_opening_force_coefficient()),
        };

        let reefing = match (self.reefed_drag_area_m2, self.reefing_cutter_s) {
            (None, None) => None,
            (Some(a), Some(t)) => {
                if checks.positive(&k("reefed_drag_area_m2"), a) && a >= drag_area {
                    checks.push(
                        k("reefed_drag_area_m2"),
                        format!("must be below the full drag area {drag_area} m²"),
                    );
                }
                if checks.positive(&k("reefing_cutter_s"), t) {
                    bounds::check_duration(checks, &k("reefing_cutter_s"), t);
                }
                Some(Reefing {
                    drag_area_m2: a,
                    cutter_time_s: t,
                })
            }
            (Some(_), None) => {
                checks.push(k("reefing_cutter_s"), "needed with reefed_drag_area_m2");
                None
            }
            (None, Some(_)) => {
                checks.push(k("reefed_drag_area_m2"), "needed with reefing_cutter_s");
                None
            }
        };

        checks.in_range(&k("porosity"), self.porosity, 0.0, 0.5);
        let radius = match self.canopy_radius_m {
            Some(r) => {
                if checks.positive(&k("canopy_radius_m"), r) {
                    bounds::magnitude(
                        checks,
                        &k("canopy_radius_m"),
                        r,
                        200.0,
                        40.0,
                        "an inflated canopy's radius in m",
                    );
                }
                r
            }
            None => 0.5 * d0,
        };
        let height = match self.canopy_height_m {
            Some(h) => {
                if checks.positive(&k("canopy_height_m"), h) {
                    bounds::magnitude(
                        checks,
                        &k("canopy_height_m"),
                        h,
                        200.0,
                        40.0,
                        "an inflated canopy's height in m",
                    );
                }
                h
            }
            None => radius,
        };
        if self.porosity != 0.0 && added_mass != AddedMassModel::Rocketpy {
            checks.ignored(&k("porosity"), "unless added_mass = \"rocketpy\"");
        }
        if added_mass == AddedMassModel::None {
            for (key, given) in [
                ("canopy_radius_m", self.canopy_radius_m.is_some()),
                ("canopy_height_m", self.canopy_height_m.is_some()),
            ] {
                if given {
                    checks.ignored(&k(key), "with added_mass = \"none\"");
                }
            }
        }
        let volume = canopy_volume_m3(radius, height);
        let added = match added_mass {
            AddedMassModel::None => AddedMass::None,
            AddedMassModel::Rocketpy => AddedMass::Coefficient {
                coefficient: parachute::rocketpy_added_mass_coefficient(self.porosity),
                volume_m3: volume,
            },
            AddedMassModel::Lamb => AddedMass::Coefficient {
                coefficient: parachute::lamb_axial_coefficient(height.max(1e-9), radius.max(1e-9)),
                volume_m3: volume,
            },
        };

        if let Some(d) = self.attachment_behind_cg_m {
            checks.finite(&k("attachment_behind_cg_m"), d);
        }
        checks.finite(&k("attachment_lateral_m"), self.attachment_lateral_m);
        for (key, rated) in [
            ("max_deploy_q_pa", self.max_deploy_q_pa),
            ("max_deploy_mach", self.max_deploy_mach),
        ] {
            if let Some(v) = rated {
                checks.positive(&k(key), v);
            }
        }

        let deploy = trigger(
            TriggerKeys {
                altitude_m: self.deploy_altitude_m,
                time_s: self.deploy_time_s,
                after: &self.deploy_after,
                after_event: self.deploy_after_event,
                delay_s: self.deploy_delay_s,
                speed_m_s: self.deploy_speed_m_s,
                dynamic_pressure_pa: self.deploy_dynamic_pressure_pa,
            },
            "deploy",
            path,
            me,
            names,
            checks,
        );
        if deploy.is_never() && checks.is_ok() {
            checks.push(
                k("deploy_altitude_m"),
                "no deployment trigger (give deploy_altitude_m, deploy_time_s, deploy_after, \
                 deploy_speed_m_s or deploy_dynamic_pressure_pa)",
            );
        }
        let release = trigger(
            TriggerKeys {
                altitude_m: self.release_altitude_m,
                time_s: self.release_time_s,
                after: &self.release_after,
                after_event: self.release_after_event,
                delay_s: self.release_delay_s,
                speed_m_s: self.release_speed_m_s,
                dynamic_pressure_pa: self.release_dynamic_pressure_pa,
            },
            "release",
            path,
            me,
            names,
            checks,
        );

        ParachuteSpec {
            name: self.name.clone(),
            drag_area_m2: drag_area,
            nominal_diameter_m: d0,
            inflation,
            opening_force_coefficient: cx,
            reefing,
            added_mass: added,
            attachment: Attachment {
                behind_cg_m: self.attachment_behind_cg_m,
                lateral_m: self.attachment_lateral_m,
            },
            deploy,
            release,
        }
    }
}

impl DescentConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`descent`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> DescentParams {
        let k = |s: &str| format!("{path}.{s}");
        let initial = self
            .initial
            .as_ref()
            .map(|i| i.to_state(&k("initial"), checks));
        if self.parachutes.len() > MAX_PARACHUTES {
            checks.push(
                k("parachutes"),
                format!(
                    "at most {MAX_PARACHUTES} parachutes (got {})",
                    self.parachutes.len()
                ),
            );
        }
        let names: Vec<&str> = self.parachutes.iter().map(|p| p.name.as_str()).collect();
        let parachutes = self
            .parachutes
            .iter()
            .take(MAX_PARACHUTES)
            .enumerate()
            .map(|(i, p)| {
                p.to_spec(
                    &format!("{path}.parachutes[{i}]"),
                    i,
                    &names,
                    self.added_mass,
                    checks,
                )
            })
            .collect();
        checks.in_range(&k("ground_altitude_m"), self.ground_altitude_m, -500.0, 1e4);
        checks.in_range(&k("settling_aoa_deg"), self.settling_aoa_deg, 0.0, 90.0);
        let duration_ok = checks.positive(&k("max_duration_s"), self.max_duration_s);
        if let Some(r) = self.rtol {
            checks.in_range(&k("rtol"), r, 1e-14, 1e-2);
        }
        if let Some(a) = self.atol {
            checks.in_range(&k("atol"), a, 1e-14, 1.0);
        }
        if let Some(h) = self.max_step_s {
            if checks.positive(&k("max_step_s"), h) {
                bounds::check_duration(checks, &k("max_step_s"), h);
            }
        }
        // checked whatever the history mode; used (and its rows bounded) with "interval" only
        let interval_ok = checks.positive(&k("output_interval_s"), self.output_interval_s);
        let interval_used = self.history == HistoryConfig::Interval;
        bounds::check_grid(
            checks,
            path,
            (duration_ok, self.max_duration_s),
            (interval_ok, self.output_interval_s),
            interval_used,
        );
        if !interval_used
            && self.output_interval_s.to_bits() != default_output_interval_s().to_bits()
        {
            checks.ignored(&k("output_interval_s"), "unless history = \"interval\"");
        }
        if let Some(init) = &self.initial {
            // parachutes open subsonic; a descent that starts faster than this is unusual
            checks.plausible(
                &k("initial.velocity_m_s"),
                init.velocity_m_s,
                0.0,
                400.0,
                "the speed at the start of a parachute descent in m/s",
            );
        }
        let history = match self.history {
            HistoryConfig::EveryStep => HistoryMode::EveryStep,
            HistoryConfig::None => HistoryMode::None,
            HistoryConfig::Interval => HistoryMode::Interval(self.output_interval_s),
        };
        DescentParams {
            initial,
            parachutes,
            ground_altitude_m: self.ground_altitude_m,
            platform_aero: if self.platform_aero {
                PlatformAero::On
            } else {
                PlatformAero::Off
            },
            settling_aoa_rad: self.settling_aoa_deg.to_radians(),
            max_duration_s: self.max_duration_s,
            rtol: self.rtol,
            atol: self.atol,
            max_step_s: self.max_step_s,
            history,
            integrator_method: None,
            settled_model: match self.settled_model {
                SettledModelConfig::QuasiSteady => SettledModel::QuasiSteady,
                SettledModelConfig::Full => SettledModel::Full,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> DescentConfig {
        toml::from_str(s).expect("valid toml")
    }

    const PAPER: &str = r#"
        ground_altitude_m = 0.0
        [initial]
        altitude_km = 6.0
        velocity_m_s = 135.0
        flight_path_deg = -90.0
        aoa_deg = 10.0
        [[parachutes]]
        name = "drag"
        cd = 0.55
        area_m2 = 4.0
        deploy_time_s = 0.0
        release_after = "main"
        [[parachutes]]
        name = "main"
        type = "extended_skirt"
        cd = 0.8
        area_m2 = 40.0
        deploy_altitude_m = 4500.0
        inflation = "knacke"
    "#;

    #[test]
    fn paper_descent_converts_to_si() {
        let mut c = Checks::new();
        let p = parse(PAPER).to_params("descent", &mut c);
        assert!(c.is_ok(), "{:?}", c.issues());
        assert_eq!(p.parachutes.len(), 2);
        assert!((p.parachutes[0].drag_area_m2 - 2.2).abs() < 1e-12);
        assert!((p.parachutes[1].drag_area_m2 - 32.0).abs() < 1e-12);
        assert_eq!(p.parachutes[1].deploy.altitude_m, Some(4500.0));
        assert_eq!(
            p.parachutes[0].release.after,
            Some(AfterEvent {
                parachute: 1,
                event: ChuteEvent::Deploy,
                delay_s: 0.0
            })
        );
        assert!(matches!(
            p.parachutes[1].inflation,
            Inflation::Knacke { exponent, .. } if (exponent - 2.0).abs() < 1e-15
        ));
        let s = p.initial.expect("initial state");
        assert!((s.altitude_m - 6000.0).abs() < 1e-9);
        assert!((s.angle_of_attack_rad().to_degrees() - 10.0).abs() < 1e-9);
    }

    #[test]
    fn bad_values_name_their_key_path() {
        let mut c = Checks::new();
        let bad = PAPER
            .replace("cd = 0.55", "cd = -1.0")
            .replace("release_after = \"main\"", "release_after = \"mian\"");
        parse(&bad).to_params("descent", &mut c);
        let paths: Vec<_> = c.issues().iter().map(|i| i.path.clone()).collect();
        assert!(
            paths.contains(&"descent.parachutes[0].cd".to_string()),
            "{paths:?}"
        );
        assert!(paths.contains(&"descent.parachutes[0].release_after".to_string()));
    }

    #[test]
    fn types_without_published_constants_need_an_explicit_cd_and_say_why() {
        for t in ["conical", "ringsail", "disk_gap_band"] {
            let mut c = Checks::new();
            let bad = PAPER
                .replace("type = \"extended_skirt\"", &format!("type = \"{t}\""))
                .replace("cd = 0.8", "");
            parse(&bad).to_params("descent", &mut c);
            let issue = c
                .issues()
                .iter()
                .find(|i| i.path == "descent.parachutes[1].cd")
                .unwrap_or_else(|| panic!("{t}: {:?}", c.issues()));
            assert!(
                issue
                    .message
                    .contains(&format!("type `{t}` has no published constants")),
                "{}",
                issue.message
            );
        }
        // A checked type still gives C_D when cd is absent.
        let mut c = Checks::new();
        parse(&PAPER.replace("cd = 0.8", "")).to_params("descent", &mut c);
        assert!(c.issues().is_empty(), "{:?}", c.issues());
    }

    #[test]
    fn knacke_without_constants_is_an_error() {
        let mut c = Checks::new();
        let bad = PAPER.replace("type = \"extended_skirt\"", "type = \"ringsail\"");
        parse(&bad).to_params("descent", &mut c);
        let paths: Vec<_> = c.issues().iter().map(|i| i.path.clone()).collect();
        assert!(paths.contains(&"descent.parachutes[1].fill_constant".to_string()));
        assert!(paths.contains(&"descent.parachutes[1].inflation_exponent".to_string()));
    }

    #[test]
    fn unknown_keys_are_rejected() {
        assert!(toml::from_str::<DescentConfig>("[[parachutes]]\nname = \"a\"\ncdd = 1").is_err());
    }
}
