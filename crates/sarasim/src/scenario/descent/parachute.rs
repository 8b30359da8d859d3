//! One `[[descent.parachutes]]` entry: its canopy, inflation, reefing, added mass and the
//! deployment and release triggers, converted to a [`ParachuteSpec`].

use serde::Deserialize;

use super::AddedMassModel;
use crate::parachute::{
    self, AddedMass, CanopyType, FillingLaw, Inflation, Reefing, canopy_volume_m3,
};
use crate::phase::descent::{AfterEvent, Attachment, ChuteEvent, ParachuteSpec, Trigger};
use crate::scenario::bounds::{MAX_ALTITUDE_KM, MAX_SPEED_M_S};
use crate::scenario::{At, mag};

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

/// One `[[descent.parachutes]]` entry, in config units. Only `name` is required (an `Option`
/// key may be absent).
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct ParachuteConfig {
    /// Name (letters, digits, `_`); used in summary keys and history columns.
    pub name: String,
    /// Canopy type: gives C_D (when `cd` is absent), C_x and the Knacke constants.
    #[serde(rename = "type")]
    pub canopy_type: Option<CanopyType>,
    /// Drag coefficient on the nominal area.
    pub cd: Option<f64>,
    /// Nominal canopy area S0, m².
    pub area_m2: Option<f64>,
    /// Nominal diameter D0, m (alternative to `area_m2`: S0 = π D0²/4).
    pub diameter_m: Option<f64>,
    /// Drag area C_D S directly, m² (alternative to `cd` with an area).
    pub drag_area_m2: Option<f64>,
    /// Inflation model: "instant" or "knacke".
    #[serde(default)]
    pub inflation: InflationConfig,
    /// Knacke fill constant n (t_f = n D0/V); default from `type`.
    pub fill_constant: Option<f64>,
    /// Knacke inflation exponent j; default from `type`.
    pub inflation_exponent: Option<f64>,
    /// Exponent e of the altitude scaling (1.225/ρ)^e of the filling time.
    #[serde(default)]
    pub fill_density_exponent: f64,
    /// Opening-force coefficient C_x for the Pflanz estimate; default from `type`, else 1.
    pub opening_force_coefficient: Option<f64>,
    /// Riser attachment distance behind the CG along the axis, m (default: the base).
    pub attachment_behind_cg_m: Option<f64>,
    /// Riser attachment offset along the body normal, m.
    #[serde(default)]
    pub attachment_lateral_m: f64,
    /// Reefed drag area, m² (reefing on when given with `reefing_cutter_s`).
    pub reefed_drag_area_m2: Option<f64>,
    /// Reefing line cutter time after line stretch, s.
    pub reefing_cutter_s: Option<f64>,
    /// Canopy porosity λ (RocketPy added mass).
    #[serde(default)]
    pub porosity: f64,
    /// Inflated canopy radius R_p, m (added mass; default D0/2).
    pub canopy_radius_m: Option<f64>,
    /// Inflated canopy height h_p, m (added mass; default R_p).
    pub canopy_height_m: Option<f64>,
    /// Deploy when the altitude falls to this, m.
    pub deploy_altitude_m: Option<f64>,
    /// Deploy at this time after the phase start, s.
    pub deploy_time_s: Option<f64>,
    /// Rated (largest allowed) dynamic pressure at deployment, Pa; `sarasim check` warns when
    /// the nominal flight deploys above it. Not used by the flight.
    pub max_deploy_q_pa: Option<f64>,
    /// Rated (largest allowed) Mach number at deployment; `sarasim check` warns above it.
    pub max_deploy_mach: Option<f64>,
    /// Deploy after an event of the parachute of this name.
    pub deploy_after: Option<String>,
    /// Which event of `deploy_after`: "deploy" (default), "open" or "release".
    pub deploy_after_event: Option<ChuteEvent>,
    /// Delay after that event, s.
    #[serde(default)]
    pub deploy_delay_s: f64,
    /// Deploy when the airspeed falls to this, m/s.
    pub deploy_speed_m_s: Option<f64>,
    /// Deploy when the dynamic pressure falls to this, Pa.
    pub deploy_dynamic_pressure_pa: Option<f64>,
    /// Release when the altitude falls to this, m.
    pub release_altitude_m: Option<f64>,
    /// Release at this time after the phase start, s.
    pub release_time_s: Option<f64>,
    /// Release after an event of the parachute of this name.
    pub release_after: Option<String>,
    /// Which event of `release_after` (default "deploy").
    pub release_after_event: Option<ChuteEvent>,
    /// Delay after that event, s.
    #[serde(default)]
    pub release_delay_s: f64,
    /// Release when the airspeed falls to this, m/s.
    pub release_speed_m_s: Option<f64>,
    /// Release when the dynamic pressure falls to this, Pa.
    pub release_dynamic_pressure_pa: Option<f64>,
}

/// The trigger keys of one parachute, for one prefix (`deploy` or `release`).
struct TriggerKeys<'a> {
    prefix: &'static str,
    altitude_m: Option<f64>,
    time_s: Option<f64>,
    after: &'a Option<String>,
    after_event: Option<ChuteEvent>,
    delay_s: f64,
    speed_m_s: Option<f64>,
    dynamic_pressure_pa: Option<f64>,
}

/// Checks one trigger of the parachute `me` at `c` (`names`: every parachute's name).
fn trigger(keys: TriggerKeys<'_>, c: &mut At<'_>, me: usize, names: &[&str]) -> Trigger {
    let prefix = keys.prefix;
    let k = |s: &str| format!("{prefix}_{s}");
    let altitude = mag(
        MAX_ALTITUDE_KM * 1e3,
        5e4,
        "a parachute trigger altitude in m",
    );
    c.finite_within(&k("altitude_m"), keys.altitude_m, altitude);
    if let Some(t) = keys.time_s {
        if c.non_negative(&k("time_s"), t) {
            c.duration(&k("time_s"), t);
        }
    }
    let speed = mag(MAX_SPEED_M_S, 1e3, "a parachute trigger speed in m/s");
    c.positive_within(&k("speed_m_s"), keys.speed_m_s, speed);
    c.positive(&k("dynamic_pressure_pa"), keys.dynamic_pressure_pa);
    if c.non_negative(&k("delay_s"), keys.delay_s) {
        c.duration(&k("delay_s"), keys.delay_s);
    }
    let after = match keys.after {
        None => {
            if keys.delay_s != 0.0 {
                c.push(
                    &k("delay_s"),
                    format!("needs {prefix}_after (use {prefix}_time_s for a delay after the phase start)"),
                );
            }
            None
        }
        Some(name) => match names.iter().position(|n| n == name) {
            Some(i) if i == me => {
                c.push(&k("after"), "a parachute cannot wait for itself");
                None
            }
            Some(i) => Some(AfterEvent {
                parachute: i,
                event: keys.after_event.unwrap_or(ChuteEvent::Deploy),
                delay_s: keys.delay_s,
            }),
            None => {
                let known = names.join(", ");
                c.push(
                    &k("after"),
                    format!("no parachute named '{name}' (known: {known})"),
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

/// A Knacke constant from the key, else from the canopy type, else an error naming the key
/// (and, for a type without published constants, why).
fn knacke_constant<T>(
    c: &mut At<'_>,
    key: &str,
    tabulated: Option<T>,
    unchecked: &Option<String>,
    otherwise: T,
) -> T {
    tabulated.unwrap_or_else(|| {
        c.push(
            key,
            match unchecked {
                Some(why) => format!("knacke inflation needs {key}: {why}"),
                None => format!("knacke inflation needs {key} (or a type that tabulates it)"),
            },
        );
        otherwise
    })
}

impl ParachuteConfig {
    /// Checks the entry at `c` (the parachute `me` of `names`) and converts it to SI.
    pub(super) fn to_spec(
        &self,
        c: &mut At<'_>,
        me: usize,
        names: &[&str],
        added_mass: AddedMassModel,
    ) -> ParachuteSpec {
        let name = &self.name;
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            let msg = format!("must be non-empty letters, digits or '_' (got '{name}')");
            c.push("name", msg);
        }
        if names[..me].contains(&name.as_str()) {
            c.push("name", format!("duplicate parachute name '{name}'"));
        }
        let constants = self.canopy_type.map(CanopyType::constants);
        // The type's name and why it gives no constant, for the errors below.
        let unchecked = self
            .canopy_type
            .filter(|t| !t.has_checked_constants())
            .map(|t| {
                format!(
                    "type `{}` has no published constants in docs/references.md §5",
                    t.as_str()
                )
            });

        // Area and diameter.
        let area = match (self.area_m2, self.diameter_m) {
            (Some(a), None) => (c.positive("area_m2", a)
                && c.physical(
                    "area_m2",
                    a,
                    (1e-4, 1e5),
                    (0.1, 5e3),
                    "a canopy's nominal area in m²",
                ))
            .then_some(a),
            (None, Some(d)) => (c.positive("diameter_m", d)
                && c.physical(
                    "diameter_m",
                    d,
                    (1e-2, 400.0),
                    (0.3, 80.0),
                    "a canopy's nominal diameter in m",
                ))
            .then_some(std::f64::consts::PI * d * d / 4.0),
            (Some(_), Some(_)) => {
                c.push("diameter_m", "give area_m2 or diameter_m, not both");
                None
            }
            (None, None) => None,
        };
        let cd = match self.cd {
            Some(x) => (c.positive("cd", x)
                && c.physical(
                    "cd",
                    x,
                    (1e-3, 10.0),
                    (0.2, 2.5),
                    "a parachute's drag coefficient",
                ))
            .then_some(x),
            None if unchecked.is_some() && self.drag_area_m2.is_none() => {
                let why = unchecked.as_deref().unwrap_or_default();
                c.push("cd", format!("missing: {why} (give cd)"));
                Some(1.0)
            }
            None => constants.map(|c| c.nominal_drag_coefficient()),
        };
        let area_given = self.area_m2.is_some() || self.diameter_m.is_some();
        let drag_area = if let Some(cds) = self.drag_area_m2 {
            if self.cd.is_some() {
                c.push("drag_area_m2", "give drag_area_m2 or cd, not both");
            }
            let what = "a canopy's drag area in m²";
            let ok = c.positive("drag_area_m2", cds)
                && c.physical("drag_area_m2", cds, (1e-4, 1e5), (0.05, 5e3), what);
            if ok { cds } else { 1.0 }
        } else {
            match (cd, area) {
                (Some(x), Some(a)) => x * a,
                (None, _) if self.cd.is_none() => {
                    c.push("cd", "missing (give cd, or a type with tabulated C_D)");
                    1.0
                }
                (_, None) if !area_given => {
                    c.push(
                        "area_m2",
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
        let (fill, exponent) = (self.fill_constant, self.inflation_exponent);
        let density_exponent = self.fill_density_exponent;
        if self.inflation == InflationConfig::Instant {
            let instant = "with inflation = \"instant\"";
            if let Some(n) = fill {
                c.positive("fill_constant", n);
                c.ignored("fill_constant", instant);
            }
            if let Some(j) = exponent {
                c.in_range("inflation_exponent", j, 0.1, 20.0);
                c.ignored("inflation_exponent", instant);
            }
            if density_exponent != 0.0 {
                c.in_range("fill_density_exponent", density_exponent, 0.0, 3.0);
                c.ignored("fill_density_exponent", instant);
            }
        }
        let inflation = match self.inflation {
            InflationConfig::Instant => Inflation::Instant,
            InflationConfig::Knacke => {
                c.positive("fill_constant", fill);
                let tabulated = constants.and_then(|c| c.filling);
                let filling = fill.map(|n| FillingLaw::FillConstant { n }).or(tabulated);
                let filling = knacke_constant(
                    c,
                    "fill_constant",
                    filling,
                    &unchecked,
                    FillingLaw::FillConstant { n: 1.0 },
                );
                c.in_range("inflation_exponent", exponent, 0.1, 20.0);
                let tabulated = constants.and_then(|c| c.inflation_exponent);
                let exponent = knacke_constant(
                    c,
                    "inflation_exponent",
                    exponent.or(tabulated),
                    &unchecked,
                    1.0,
                );
                c.in_range("fill_density_exponent", density_exponent, 0.0, 3.0);
                Inflation::Knacke {
                    filling,
                    exponent,
                    density_exponent,
                }
            }
        };
        c.in_range(
            "opening_force_coefficient",
            self.opening_force_coefficient,
            1.0,
            5.0,
        );
        let cx = self
            .opening_force_coefficient
            .unwrap_or_else(|| constants.map_or(1.0, |c| c.nominal_opening_force_coefficient()));

        let reefing = match (self.reefed_drag_area_m2, self.reefing_cutter_s) {
            (None, None) => None,
            (Some(a), Some(t)) => {
                if c.positive("reefed_drag_area_m2", a) && a >= drag_area {
                    let msg = format!("must be below the full drag area {drag_area} m²");
                    c.push("reefed_drag_area_m2", msg);
                }
                if c.positive("reefing_cutter_s", t) {
                    c.duration("reefing_cutter_s", t);
                }
                Some(Reefing {
                    drag_area_m2: a,
                    cutter_time_s: t,
                })
            }
            (Some(_), None) => {
                c.push("reefing_cutter_s", "needed with reefed_drag_area_m2");
                None
            }
            (None, Some(_)) => {
                c.push("reefed_drag_area_m2", "needed with reefing_cutter_s");
                None
            }
        };

        c.in_range("porosity", self.porosity, 0.0, 0.5);
        let radius_mag = mag(200.0, 40.0, "an inflated canopy's radius in m");
        c.positive_within("canopy_radius_m", self.canopy_radius_m, radius_mag);
        let radius = self.canopy_radius_m.unwrap_or(0.5 * d0);
        let height_mag = mag(200.0, 40.0, "an inflated canopy's height in m");
        c.positive_within("canopy_height_m", self.canopy_height_m, height_mag);
        let height = self.canopy_height_m.unwrap_or(radius);
        if self.porosity != 0.0 && added_mass != AddedMassModel::Rocketpy {
            c.ignored("porosity", "unless added_mass = \"rocketpy\"");
        }
        if added_mass == AddedMassModel::None {
            for (key, given) in [
                ("canopy_radius_m", self.canopy_radius_m.is_some()),
                ("canopy_height_m", self.canopy_height_m.is_some()),
            ] {
                if given {
                    c.ignored(key, "with added_mass = \"none\"");
                }
            }
        }
        let volume_m3 = canopy_volume_m3(radius, height);
        let added = match added_mass {
            AddedMassModel::None => AddedMass::None,
            AddedMassModel::Rocketpy => AddedMass::Coefficient {
                coefficient: parachute::rocketpy_added_mass_coefficient(self.porosity),
                volume_m3,
            },
            AddedMassModel::Lamb => AddedMass::Coefficient {
                coefficient: parachute::lamb_axial_coefficient(height.max(1e-9), radius.max(1e-9)),
                volume_m3,
            },
        };

        c.finite("attachment_behind_cg_m", self.attachment_behind_cg_m);
        c.finite("attachment_lateral_m", self.attachment_lateral_m);
        c.positive("max_deploy_q_pa", self.max_deploy_q_pa);
        c.positive("max_deploy_mach", self.max_deploy_mach);

        let deploy = trigger(
            TriggerKeys {
                prefix: "deploy",
                altitude_m: self.deploy_altitude_m,
                time_s: self.deploy_time_s,
                after: &self.deploy_after,
                after_event: self.deploy_after_event,
                delay_s: self.deploy_delay_s,
                speed_m_s: self.deploy_speed_m_s,
                dynamic_pressure_pa: self.deploy_dynamic_pressure_pa,
            },
            c,
            me,
            names,
        );
        if deploy.is_never() && c.is_ok() {
            c.push(
                "deploy_altitude_m",
                "no deployment trigger (give deploy_altitude_m, deploy_time_s, deploy_after, \
                 deploy_speed_m_s or deploy_dynamic_pressure_pa)",
            );
        }
        let release = trigger(
            TriggerKeys {
                prefix: "release",
                altitude_m: self.release_altitude_m,
                time_s: self.release_time_s,
                after: &self.release_after,
                after_event: self.release_after_event,
                delay_s: self.release_delay_s,
                speed_m_s: self.release_speed_m_s,
                dynamic_pressure_pa: self.release_dynamic_pressure_pa,
            },
            c,
            me,
            names,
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
