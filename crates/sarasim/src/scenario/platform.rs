//! `[platform]`, `[booster]`, `[environment]` and `[integrator]`: the vehicle's mass properties
//! and geometry, the environment it flies in and the integrator settings shared by every phase.
//!
//! Config units are the ones the key names (`earth_radius_km`, `direction_deg`); the
//! conversions produce the SI types [`Platform`], [`Booster`], [`Environment`] and
//! [`ode::Options`]. The SARA values (paper sections 3, 5 and 6: R = 0.5 m, m_p = 215 kg,
//! J_p = 225 kg m², l = 1.75 m, m_b = 178.5 kg, J_b = 51.75 kg m², l_m = 0.4 m) are in
//! `scenarios/sara.toml`; every key, unit and default is listed in `docs/scenario.md`.
//!
//! `environment.atmosphere` and `environment.wind` take either a model name
//! (`atmosphere = "us1976"`) or a table naming the model and its parameters
//! (`[environment.atmosphere] model = "exponential"`, eq 16).

use std::fmt;

use serde::Deserialize;
use serde::de::{self, MapAccess, Visitor};

use super::Checks;
use crate::atmosphere::{AtmosphereModel, Exponential, Us1976};
use crate::environment::Environment;
use crate::gravity::{EARTH_RADIUS_M, EarthShape, G0_M_S2, Gravity};
use crate::ode;
use crate::vehicle::{Booster, Platform};
use crate::wind::Wind;

/// Largest mass accepted, kg: anything heavier is a typo, not a sub-orbital capsule.
pub const MAX_MASS_KG: f64 = 1e6;
/// Largest pitch moment of inertia accepted, kg m².
pub const MAX_INERTIA_KG_M2: f64 = 1e9;
/// Largest length (radius, length, distance) accepted for the vehicle, m.
pub const MAX_VEHICLE_LENGTH_M: f64 = 1e3;
/// Largest `integrator.max_rhs_evaluations` accepted: 10⁹ evaluations are minutes of work.
pub const MAX_RHS_EVALUATIONS: u64 = 1_000_000_000;

// ---- [platform] --------------------------------------------------------------------------

/// The `[platform]` table: the recoverable capsule's mass properties and geometry.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlatformConfig {
    /// Mass m_p, kg.
    pub mass_kg: f64,
    /// Pitch moment of inertia about the CG, J_p, kg m².
    pub pitch_inertia_kg_m2: f64,
    /// Base (maximum) radius R, m.
    pub radius_m: f64,
    /// Overall length along the axis, m.
    pub length_m: f64,
    /// Aerodynamic reference length l, m (default: `length_m`).
    #[serde(default)]
    pub reference_length_m: Option<f64>,
    /// Aerodynamic reference area S, m² (default: π R²).
    #[serde(default)]
    pub reference_area_m2: Option<f64>,
    /// Distance of the CG from the nose along the axis, m (default: `length_m / 2`).
    #[serde(default)]
    pub cg_from_nose_m: Option<f64>,
    /// Nose radius for stagnation-point heating, m (default: `radius_m`).
    #[serde(default)]
    pub nose_radius_m: Option<f64>,
    /// Largest distance from the CG to the experiment equipment, l_m (eq 12), m
    /// (default: `radius_m`).
    #[serde(default)]
    pub experiment_distance_m: Option<f64>,
}

impl PlatformConfig {
    /// Checks the table and converts it to a [`Platform`]; `path` is its key path (`platform`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> Platform {
        let p = |key: &str| format!("{path}.{key}");
        checks.positive_at_most(&p("mass_kg"), self.mass_kg, MAX_MASS_KG);
        checks.positive_at_most(
            &p("pitch_inertia_kg_m2"),
            self.pitch_inertia_kg_m2,
            MAX_INERTIA_KG_M2,
        );
        checks.positive_at_most(&p("radius_m"), self.radius_m, MAX_VEHICLE_LENGTH_M);
        checks.positive_at_most(&p("length_m"), self.length_m, MAX_VEHICLE_LENGTH_M);
        let reference_length_m = self.reference_length_m.unwrap_or(self.length_m);
        if let Some(l) = self.reference_length_m {
            checks.positive_at_most(&p("reference_length_m"), l, MAX_VEHICLE_LENGTH_M);
        }
        let reference_area_m2 = self
            .reference_area_m2
            .unwrap_or(std::f64::consts::PI * self.radius_m * self.radius_m);
        if let Some(s) = self.reference_area_m2 {
            if checks.positive_at_most(
                &p("reference_area_m2"),
                s,
                MAX_VEHICLE_LENGTH_M * MAX_VEHICLE_LENGTH_M,
            ) {
                // 1 cm² is no capsule's; SARA's is 0.79 m², Orion's 20 m²
                checks.physical(
                    &p("reference_area_m2"),
                    s,
                    (1e-4, MAX_VEHICLE_LENGTH_M * MAX_VEHICLE_LENGTH_M),
                    (1e-2, 100.0),
                    "a capsule's reference area in m²",
                );
            }
        }
        let cg_from_nose_m = self.cg_from_nose_m.unwrap_or(0.5 * self.length_m);
        if let Some(x) = self.cg_from_nose_m {
            if checks.finite(&p("cg_from_nose_m"), x) && (x < 0.0 || x > self.length_m) {
                checks.push(
                    p("cg_from_nose_m"),
                    format!(
                        "must lie on the body, in [0, length_m = {}] (got {x})",
                        self.length_m
                    ),
                );
            }
        }
        let nose_radius_m = self.nose_radius_m.unwrap_or(self.radius_m);
        if let Some(r) = self.nose_radius_m {
            checks.positive_at_most(&p("nose_radius_m"), r, MAX_VEHICLE_LENGTH_M);
        }
        let experiment_distance_m = self.experiment_distance_m.unwrap_or(self.radius_m);
        if let Some(l) = self.experiment_distance_m {
            if checks.non_negative(&p("experiment_distance_m"), l) && l > self.length_m {
                checks.push(
                    p("experiment_distance_m"),
                    format!(
                        "the experiment must be inside the platform: at most length_m = {} (got {l})",
                        self.length_m
                    ),
                );
            }
        }
        Platform {
            mass_kg: self.mass_kg,
            pitch_inertia_kg_m2: self.pitch_inertia_kg_m2,
            radius_m: self.radius_m,
            length_m: self.length_m,
            reference_length_m,
            reference_area_m2,
            cg_from_nose_m,
            nose_radius_m,
            experiment_distance_m,
        }
    }
}

// ---- [booster] ---------------------------------------------------------------------------

/// The `[booster]` table: the last stage the platform separates from.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoosterConfig {
    /// Mass m_b, kg.
    pub mass_kg: f64,
    /// Pitch moment of inertia about its CG, J_b, kg m².
    pub pitch_inertia_kg_m2: f64,
    /// Radius of the joint, m (default: the platform's `radius_m`, as in the paper).
    #[serde(default)]
    pub radius_m: Option<f64>,
    /// Length from the front face to the aft end, m (default: the uniform solid cylinder of
    /// this mass, inertia and radius, L = √(12 (J_b/m_b − R²/4))).
    #[serde(default)]
    pub length_m: Option<f64>,
    /// Distance from the CG forward to the front face, m (default: `length_m / 2`).
    #[serde(default)]
    pub cg_from_front_m: Option<f64>,
}

impl BoosterConfig {
    /// Checks the table and converts it to a [`Booster`]; `path` is its key path (`booster`),
    /// `platform_radius_m` the default joint radius.
    ///
    /// `needs_length`: a phase uses the booster's outline (separation, restrainer); without
    /// one, a length that has no default is not an error (the booster then has the outline
    /// of a cylinder as long as it is wide, which nothing reads).
    pub fn to_params(
        &self,
        path: &str,
        platform_radius_m: f64,
        needs_length: bool,
        checks: &mut Checks,
    ) -> Booster {
        let p = |key: &str| format!("{path}.{key}");
        checks.positive_at_most(&p("mass_kg"), self.mass_kg, MAX_MASS_KG);
        checks.positive_at_most(
            &p("pitch_inertia_kg_m2"),
            self.pitch_inertia_kg_m2,
            MAX_INERTIA_KG_M2,
        );
        if let Some(r) = self.radius_m {
            checks.positive_at_most(&p("radius_m"), r, MAX_VEHICLE_LENGTH_M);
        }
        let radius_m = self.radius_m.unwrap_or(platform_radius_m);
        let length_m = match self.length_m {
            Some(l) => {
                checks.positive_at_most(&p("length_m"), l, MAX_VEHICLE_LENGTH_M);
                l
            }
            None => {
                Booster::solid_cylinder_length_m(self.mass_kg, self.pitch_inertia_kg_m2, radius_m)
                    .unwrap_or_else(|| {
                        if needs_length {
                            checks.push(
                                p("length_m"),
                                "has no default here: the pitch inertia is below that of a flat \
                                 disc (J_b/m_b ≤ R²/4), so no solid cylinder fits; give the \
                                 booster's length",
                            );
                        }
                        2.0 * radius_m
                    })
            }
        };
        let cg_from_front_m = match self.cg_from_front_m {
            Some(d) => {
                checks.in_range(&p("cg_from_front_m"), d, 0.0, length_m);
                d
            }
            None => length_m / 2.0,
        };
        Booster {
            mass_kg: self.mass_kg,
            pitch_inertia_kg_m2: self.pitch_inertia_kg_m2,
            radius_m,
            length_m,
            cg_from_front_m,
        }
    }
}

// ---- [environment] -----------------------------------------------------------------------

/// The `[environment]` table: atmosphere, gravity, Earth shape, wind.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentConfig {
    /// Atmosphere model (default `"us1976"`).
    #[serde(default)]
    pub atmosphere: AtmosphereConfig,
    /// Gravity model (default `"inverse_square"`).
    #[serde(default)]
    pub gravity: GravityKind,
    /// Surface gravity g0 of the inverse-square law, or the constant g, m/s²
    /// (default 9.80665).
    #[serde(default)]
    pub g0_m_s2: Option<f64>,
    /// Earth radius for gravity and the spherical kinematics, km (default 6371).
    #[serde(default)]
    pub earth_radius_km: Option<f64>,
    /// Spherical or flat Earth kinematics (default `"spherical"`).
    #[serde(default)]
    pub earth_shape: EarthShapeKind,
    /// Wind (default `"none"`).
    #[serde(default)]
    pub wind: WindConfig,
}

/// `environment.gravity`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum GravityKind {
    /// g(h) = g0 (R_E / (R_E + h))².
    #[default]
    InverseSquare,
    /// g = g0 at every altitude.
    Constant,
}

/// `environment.earth_shape`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum EarthShapeKind {
    /// Spherical, non-rotating Earth.
    #[default]
    Spherical,
    /// Flat Earth (the paper's eqs 13-15).
    Flat,
}

/// `environment.atmosphere.model`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum AtmosphereKind {
    /// U.S. Standard Atmosphere 1976, 0-1000 km.
    #[default]
    Us1976,
    /// The paper's eq 16, ρ = ρ* exp(−(H − H*)/H_s).
    Exponential,
    /// No air.
    Vacuum,
}

/// Default ρ* of the exponential atmosphere, kg/m³: the least-squares fit of eq 16 to US76
/// over 20-80 km (`docs/references.md` §2).
pub const DEFAULT_EXPONENTIAL_DENSITY_KG_M3: f64 = 2.31e-3;
/// Default H* of the exponential atmosphere, km (the paper's "usually 45 km").
pub const DEFAULT_EXPONENTIAL_ALTITUDE_KM: f64 = 45.0;
/// Default scale height 1/γ of the exponential atmosphere, km: the same 20-80 km fit,
/// γ = 0.1368 /km (H_s ≈ 7.31 km), so the defaults equal [`Exponential::paper_fit_20_80km`].
pub const DEFAULT_EXPONENTIAL_SCALE_HEIGHT_KM: f64 = 1.0 / 0.1368;

/// `environment.atmosphere`: a model name, or a table with `model` and its parameters.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereTable {
    /// The model.
    #[serde(default)]
    pub model: AtmosphereKind,
    /// Exponential: density ρ* at H*, kg/m³.
    #[serde(default)]
    pub reference_density_kg_m3: Option<f64>,
    /// Exponential: characteristic altitude H*, km.
    #[serde(default)]
    pub reference_altitude_km: Option<f64>,
    /// Exponential: scale height H_s = 1/γ, km.
    #[serde(default)]
    pub scale_height_km: Option<f64>,
    /// Exponential: constant temperature for pressure, speed of sound and viscosity, K
    /// (default: the isothermal-hydrostatic g0 / (R γ)).
    #[serde(default)]
    pub temperature_k: Option<f64>,
}

/// `environment.atmosphere` as written: `"us1976"` or `{ model = "exponential", ... }`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct AtmosphereConfig(pub AtmosphereTable);

impl<'de> Deserialize<'de> for AtmosphereConfig {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        string_or_table(
            d,
            "an atmosphere model name or table",
            |model: AtmosphereKind| AtmosphereTable {
                model,
                ..AtmosphereTable::default()
            },
        )
        .map(AtmosphereConfig)
    }
}

/// `environment.wind.model`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum WindKind {
    /// Still air.
    #[default]
    None,
    /// The same wind at every altitude.
    Constant,
    /// u(z) = u_ref (z / z_ref)^α.
    PowerLaw,
}

/// `environment.wind` as a table.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct WindTable {
    /// The model.
    #[serde(default)]
    pub model: WindKind,
    /// Constant: wind speed, m/s.
    #[serde(default)]
    pub speed_m_s: Option<f64>,
    /// Power law: speed at the reference height, m/s.
    #[serde(default)]
    pub reference_speed_m_s: Option<f64>,
    /// Power law: reference height above the ground, m.
    #[serde(default)]
    pub reference_height_m: Option<f64>,
    /// Power law: Hellmann exponent α.
    #[serde(default)]
    pub exponent: Option<f64>,
    /// Power law: height above the ground above which the speed is held at its value there,
    /// m (default: none, the power law at every height).
    #[serde(default)]
    pub top_height_m: Option<f64>,
    /// Direction the wind blows towards, from the downrange axis towards crossrange, deg
    /// (default 0: a tail wind along the trajectory).
    #[serde(default)]
    pub direction_deg: Option<f64>,
}

/// `environment.wind` as written: `"none"` or `{ model = "constant", speed_m_s = 5 }`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct WindConfig(pub WindTable);

impl<'de> Deserialize<'de> for WindConfig {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        string_or_table(d, "a wind model name or table", |model: WindKind| {
            WindTable {
                model,
                ..WindTable::default()
            }
        })
        .map(WindConfig)
    }
}

/// Deserializes either a bare model name (any `K` that deserializes from a string) or a full
/// table `T`. The table goes through `MapAccessDeserializer`, so the deserializer's spans and
/// serde_path_to_error's key paths survive (an untagged enum would lose both).
fn string_or_table<'de, D, K, T>(
    d: D,
    expecting: &'static str,
    from_name: fn(K) -> T,
) -> Result<T, D::Error>
where
    D: de::Deserializer<'de>,
    K: Deserialize<'de>,
    T: Deserialize<'de>,
{
    struct V<K, T> {
        expecting: &'static str,
        from_name: fn(K) -> T,
    }
    impl<'de, K: Deserialize<'de>, T: Deserialize<'de>> Visitor<'de> for V<K, T> {
        type Value = T;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str(self.expecting)
        }
        fn visit_str<E: de::Error>(self, s: &str) -> Result<T, E> {
            K::deserialize(de::value::StrDeserializer::<E>::new(s)).map(self.from_name)
        }
        fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
            T::deserialize(de::value::MapAccessDeserializer::new(map))
        }
    }
    d.deserialize_any(V {
        expecting,
        from_name,
    })
}

impl EnvironmentConfig {
    /// Checks the table and converts it to an [`Environment`]; `path` is its key path
    /// (`environment`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> Environment {
        let p = |key: &str| format!("{path}.{key}");
        let g0 = self.g0_m_s2.unwrap_or(G0_M_S2);
        if let Some(g) = self.g0_m_s2 {
            // Zero gravity is a legitimate check case (a force-free flight); 1000 m/s² is not
            // a planet one flies a capsule on.
            checks.in_range(&p("g0_m_s2"), g, 0.0, 1e3);
        }
        let earth_radius_m = self.earth_radius_km.unwrap_or(EARTH_RADIUS_M / 1e3) * 1e3;
        if let Some(r) = self.earth_radius_km {
            if checks.positive_at_most(&p("earth_radius_km"), r, 1e6) {
                // the model is Earth's: its mean radius 6371 km, polar 6357, equatorial 6378
                checks.physical(
                    &p("earth_radius_km"),
                    r,
                    (1e3, 1e5),
                    (6350.0, 6400.0),
                    "Earth's radius in km",
                );
            }
        }
        let gravity = match self.gravity {
            GravityKind::InverseSquare => Gravity::InverseSquare {
                g0_m_s2: g0,
                radius_m: earth_radius_m,
            },
            GravityKind::Constant => Gravity::Constant { g_m_s2: g0 },
        };
        let shape = match self.earth_shape {
            EarthShapeKind::Spherical => EarthShape::Spherical,
            EarthShapeKind::Flat => EarthShape::Flat,
        };
        Environment {
            atmosphere: self.atmosphere.0.to_params(&p("atmosphere"), checks),
            gravity,
            shape,
            earth_radius_m,
            wind: self.wind.0.to_params(&p("wind"), checks),
        }
    }
}

impl AtmosphereTable {
    /// Checks and converts to an [`AtmosphereModel`]; `path` is `environment.atmosphere`.
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> AtmosphereModel {
        let p = |key: &str| format!("{path}.{key}");
        let exponential_keys = [
            ("reference_density_kg_m3", self.reference_density_kg_m3),
            ("reference_altitude_km", self.reference_altitude_km),
            ("scale_height_km", self.scale_height_km),
            ("temperature_k", self.temperature_k),
        ];
        match self.model {
            AtmosphereKind::Us1976 | AtmosphereKind::Vacuum => {
                for (key, value) in exponential_keys {
                    if value.is_some() {
                        checks.push(
                            p(key),
                            "is a parameter of model = \"exponential\" only; remove it or set the model",
                        );
                    }
                }
                if self.model == AtmosphereKind::Vacuum {
                    AtmosphereModel::Vacuum
                } else {
                    AtmosphereModel::Us1976(Us1976)
                }
            }
            AtmosphereKind::Exponential => {
                let rho = self
                    .reference_density_kg_m3
                    .unwrap_or(DEFAULT_EXPONENTIAL_DENSITY_KG_M3);
                let h_ref_km = self
                    .reference_altitude_km
                    .unwrap_or(DEFAULT_EXPONENTIAL_ALTITUDE_KM);
                let h_s_km = self
                    .scale_height_km
                    .unwrap_or(DEFAULT_EXPONENTIAL_SCALE_HEIGHT_KM);
                // Sea-level air is 1.225 kg/m³; 100 kg/m³ at any reference altitude is a typo.
                checks.positive_at_most(&p("reference_density_kg_m3"), rho, 100.0);
                checks.in_range(&p("reference_altitude_km"), h_ref_km, -10.0, 1000.0);
                checks.positive_at_most(&p("scale_height_km"), h_s_km, 1000.0);
                let model = Exponential::new(rho, h_ref_km * 1e3, 1.0 / (h_s_km * 1e3));
                match self.temperature_k {
                    Some(t) => {
                        // Colder than 100 K or hotter than the thermosphere's 3000 K is a typo.
                        checks.in_range(&p("temperature_k"), t, 100.0, 3000.0);
                        AtmosphereModel::Exponential(model.with_temperature_k(t))
                    }
                    None => AtmosphereModel::Exponential(model),
                }
            }
        }
    }
}

impl WindTable {
    /// Checks and converts to a [`Wind`]; `path` is `environment.wind`.
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> Wind {
        let p = |key: &str| format!("{path}.{key}");
        let keys = [
            ("speed_m_s", self.speed_m_s, WindKind::Constant),
            (
                "reference_speed_m_s",
                self.reference_speed_m_s,
                WindKind::PowerLaw,
            ),
            (
                "reference_height_m",
                self.reference_height_m,
                WindKind::PowerLaw,
            ),
            ("exponent", self.exponent, WindKind::PowerLaw),
        ];
        for (key, value, owner) in keys {
            if value.is_some() && owner != self.model {
                let name = match owner {
                    WindKind::Constant => "constant",
                    WindKind::PowerLaw => "power_law",
                    WindKind::None => "none",
                };
                checks.push(
                    p(key),
                    format!(
                        "is a parameter of model = \"{name}\" only; remove it or set the model"
                    ),
                );
            }
        }
        let required = |key: &str, value: Option<f64>, checks: &mut Checks| match value {
            Some(v) => v,
            None => {
                checks.push(
                    p(key),
                    format!("is required by model = \"{}\"", wind_name(self.model)),
                );
                0.0
            }
        };
        // 150 m/s is beyond any jet stream; a bigger wind is a unit mistake.
        const MAX_WIND_M_S: f64 = 150.0;
        let direction_deg = self.direction_deg.unwrap_or(0.0);
        if let Some(d) = self.direction_deg {
            checks.in_range(&p("direction_deg"), d, -360.0, 360.0);
        }
        match self.model {
            WindKind::None => {
                if self.direction_deg.is_some() {
                    checks.push(
                        p("direction_deg"),
                        "has no effect with model = \"none\"; remove it or set the model",
                    );
                }
                Wind::None
            }
            WindKind::Constant => {
                let speed = required("speed_m_s", self.speed_m_s, checks);
                if self.speed_m_s.is_some() {
                    checks.in_range(&p("speed_m_s"), speed, 0.0, MAX_WIND_M_S);
                }
                Wind::Constant {
                    speed_m_s: speed,
                    towards: crate::wind::towards(direction_deg.to_radians()),
                }
            }
            WindKind::PowerLaw => {
                let speed = required("reference_speed_m_s", self.reference_speed_m_s, checks);
                let height = required("reference_height_m", self.reference_height_m, checks);
                // 1/7 is the neutral-atmosphere Hellmann exponent (docs/references.md §8).
                let exponent = self.exponent.unwrap_or(1.0 / 7.0);
                if self.reference_speed_m_s.is_some() {
                    checks.in_range(&p("reference_speed_m_s"), speed, 0.0, MAX_WIND_M_S);
                }
                if self.reference_height_m.is_some() {
                    checks.positive_at_most(&p("reference_height_m"), height, 1e5);
                }
                if self.exponent.is_some() {
                    checks.in_range(&p("exponent"), exponent, 0.0, 1.0);
                }
                let top_height_m = self.top_height_m.unwrap_or(f64::INFINITY);
                if self.top_height_m.is_some()
                    && checks.positive_at_most(&p("top_height_m"), top_height_m, 1e6)
                    && self.reference_height_m.is_some()
                    && top_height_m < height
                {
                    checks.push(
                        p("top_height_m"),
                        format!(
                            "must not be below reference_height_m = {height} (got {top_height_m})"
                        ),
                    );
                }
                Wind::power_law(
                    speed,
                    height,
                    exponent,
                    direction_deg.to_radians(),
                    top_height_m,
                )
            }
        }
    }
}

fn wind_name(kind: WindKind) -> &'static str {
    match kind {
        WindKind::None => "none",
        WindKind::Constant => "constant",
        WindKind::PowerLaw => "power_law",
    }
}

// ---- [integrator] ------------------------------------------------------------------------

/// The integration method of `[integrator] method`, as written in a scenario.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum MethodConfig {
    /// The default: DOP853 for the stabilization and descent phases, DOPRI5 for every other
    /// phase (see [`IntegratorConfig::stabilization_method`] and
    /// [`IntegratorConfig::descent_method`]).
    #[default]
    Auto,
    /// Dormand-Prince 5(4) ([`ode::Method::Dopri5`]) in every phase.
    Dopri5,
    /// Dormand-Prince 8(5,3) ([`ode::Method::Dop853`]).
    Dop853,
}

impl From<MethodConfig> for ode::Method {
    fn from(c: MethodConfig) -> Self {
        match c {
            MethodConfig::Auto | MethodConfig::Dopri5 => ode::Method::Dopri5,
            MethodConfig::Dop853 => ode::Method::Dop853,
        }
    }
}

/// The `[integrator]` table: Dormand-Prince method and step control shared by every phase.
/// Every key is optional; the defaults are those of [`ode::Options::default`].
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct IntegratorConfig {
    /// Relative tolerance per component.
    #[serde(default)]
    pub rtol: Option<f64>,
    /// Absolute tolerance per component (in the state's SI units).
    #[serde(default)]
    pub atol: Option<f64>,
    /// Initial step, s (default: the Hairer-Wanner heuristic).
    #[serde(default)]
    pub h_initial_s: Option<f64>,
    /// Largest step, s (default: no limit).
    #[serde(default)]
    pub h_max_s: Option<f64>,
    /// Smallest step before the integration fails, s.
    #[serde(default)]
    pub h_min_s: Option<f64>,
    /// Most steps (accepted and rejected) per integration.
    #[serde(default)]
    pub max_steps: Option<u64>,
    /// Work budget of each phase, right-hand-side evaluations (default 5 000 000).
    #[serde(default)]
    pub max_rhs_evaluations: Option<u64>,
    /// Tolerance on located event times, s.
    #[serde(default)]
    pub event_tolerance_s: Option<f64>,
    /// Integration method: `"auto"` (default), `"dopri5"` or `"dop853"`.
    #[serde(default)]
    pub method: Option<MethodConfig>,
}

impl IntegratorConfig {
    /// The method the stabilization phase uses instead of the shared one: DOP853 under
    /// `"auto"` (the default), none when a method is named (it then applies to every phase).
    ///
    /// Why stabilization (and the descent, [`Self::descent_method`]): its ~150 s of lightly
    /// damped pitch oscillation at rtol 1e-9 is where the 8th-order method pays, halving the
    /// right-hand-side evaluations (20 480 → 10 450 for scenarios/sara.toml) with a smaller
    /// error against an rtol 1e-13 reference (3e-7 vs 2e-6). The other phases are short or
    /// event-driven, where DOP853 costs as much or more; in the restrainer its seconds-long
    /// steps in slack flight can step over a brief re-tightening of the cord (both sign
    /// changes of the taut event inside one step), which DOPRI5's shorter steps resolve.
    pub fn stabilization_method(&self) -> Option<ode::Method> {
        match self.method {
            None | Some(MethodConfig::Auto) => Some(ode::Method::Dop853),
            Some(_) => None,
        }
    }

    /// The method the descent uses instead of the shared one: DOP853 under `"auto"` (the
    /// default), none when a method is named.
    ///
    /// Why: the platform's lightly damped swing under the drag chute takes most of a
    /// descent's work. At rtol 5e-5 (scenarios/sara.toml) DOP853 is as accurate as DOPRI5 at
    /// 1e-5 on every velocity, time and load of the summary, with 919 right-hand-side
    /// evaluations instead of 1171 (docs/validation.md, Descent, "DOPRI5 or DOP853 here").
    /// Its steps span up to 3.8 rad of the swing, which the settling check covers with a
    /// trigonometric predictor ([`crate::phase::descent`]).
    pub fn descent_method(&self) -> Option<ode::Method> {
        self.stabilization_method()
    }

    /// Checks the table and converts it to [`ode::Options`]; `path` is `integrator`.
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> ode::Options {
        let p = |key: &str| format!("{path}.{key}");
        let d = ode::Options::default();
        // Below 1e-14 the error estimate is round-off; above 0.1 nothing is resolved.
        if let Some(r) = self.rtol {
            checks.in_range(&p("rtol"), r, 1e-14, 0.1);
        }
        if let Some(a) = self.atol {
            checks.positive_at_most(&p("atol"), a, 1.0);
        }
        if let Some(h) = self.h_initial_s {
            checks.positive_at_most(&p("h_initial_s"), h, 1e6);
        }
        if let Some(h) = self.h_max_s {
            checks.positive_at_most(&p("h_max_s"), h, 1e6);
        }
        if let Some(h) = self.h_min_s {
            if checks.positive_at_most(&p("h_min_s"), h, 1.0) {
                let h_max = self.h_max_s.unwrap_or(d.h_max);
                if h >= h_max {
                    checks.push(
                        p("h_min_s"),
                        format!("must be smaller than h_max_s = {h_max} (got {h})"),
                    );
                }
            }
        }
        if let Some(n) = self.max_steps {
            if n == 0 {
                checks.push(p("max_steps"), "must be >= 1 (got 0)");
            } else if n > 1_000_000_000 {
                checks.push(
                    p("max_steps"),
                    format!("{n} is absurd (limit 1e9 steps per integration)"),
                );
            }
        }
        if let Some(n) = self.max_rhs_evaluations {
            if n == 0 {
                checks.push(p("max_rhs_evaluations"), "must be >= 1 (got 0)");
            } else if n > MAX_RHS_EVALUATIONS {
                checks.push(
                    p("max_rhs_evaluations"),
                    format!("{n} is absurd (limit {MAX_RHS_EVALUATIONS} evaluations per phase)"),
                );
            }
        }
        if let Some(t) = self.event_tolerance_s {
            checks.positive_at_most(&p("event_tolerance_s"), t, 1.0);
        }
        ode::Options {
            rtol: self.rtol.unwrap_or(d.rtol),
            atol: self.atol.unwrap_or(d.atol),
            h_initial: self.h_initial_s.or(d.h_initial),
            h_max: self.h_max_s.unwrap_or(d.h_max),
            h_min: self.h_min_s.unwrap_or(d.h_min),
            max_steps: self
                .max_steps
                .map(|n| usize::try_from(n).unwrap_or(usize::MAX))
                .unwrap_or(d.max_steps),
            max_rhs_evaluations: self
                .max_rhs_evaluations
                .map(|n| usize::try_from(n).unwrap_or(usize::MAX))
                .unwrap_or(d.max_rhs_evaluations),
            event_tolerance_s: self.event_tolerance_s.unwrap_or(d.event_tolerance_s),
            method: self.method.map_or(d.method, ode::Method::from),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn platform() -> PlatformConfig {
        PlatformConfig {
            mass_kg: 215.0,
            pitch_inertia_kg_m2: 225.0,
            radius_m: 0.5,
            length_m: 1.75,
            reference_length_m: None,
            reference_area_m2: None,
            cg_from_nose_m: None,
            nose_radius_m: None,
            experiment_distance_m: None,
        }
    }

    #[test]
    fn platform_defaults_follow_the_geometry() {
        let mut c = Checks::new();
        let p = platform().to_params("platform", &mut c);
        assert!(c.is_ok(), "{:?}", c.issues());
        assert!((p.reference_area_m2 - std::f64::consts::PI * 0.25).abs() < 1e-15);
        assert_eq!(p.reference_length_m.to_bits(), 1.75f64.to_bits());
        assert_eq!(p.cg_from_nose_m.to_bits(), 0.875f64.to_bits());
        assert_eq!(p.experiment_distance_m.to_bits(), 0.5f64.to_bits());
    }

    #[test]
    fn platform_rejects_cg_off_the_body_and_absurd_mass() {
        let mut c = Checks::new();
        let cfg = PlatformConfig {
            mass_kg: 1e9,
            cg_from_nose_m: Some(2.0),
            ..platform()
        };
        cfg.to_params("platform", &mut c);
        let paths: Vec<_> = c.issues().iter().map(|i| i.path.as_str()).collect();
        assert_eq!(paths, ["platform.mass_kg", "platform.cg_from_nose_m"]);
    }

    #[test]
    fn exponential_atmosphere_converts_km_to_si() {
        let mut c = Checks::new();
        let t = AtmosphereTable {
            model: AtmosphereKind::Exponential,
            scale_height_km: Some(7.0),
            ..AtmosphereTable::default()
        };
        match t.to_params("environment.atmosphere", &mut c) {
            AtmosphereModel::Exponential(e) => {
                assert!((e.inverse_scale_height_1_m - 1.0 / 7000.0).abs() < 1e-18);
                assert_eq!(e.reference_altitude_m.to_bits(), 45_000f64.to_bits());
            }
            other => panic!("{other:?}"),
        }
        assert!(c.is_ok());
    }

    #[test]
    fn exponential_defaults_are_the_20_80_km_fit() {
        let mut c = Checks::new();
        let t = AtmosphereTable {
            model: AtmosphereKind::Exponential,
            ..AtmosphereTable::default()
        };
        let AtmosphereModel::Exponential(e) = t.to_params("environment.atmosphere", &mut c) else {
            panic!("exponential expected");
        };
        let fit = Exponential::paper_fit_20_80km();
        assert!((e.reference_density_kg_m3 - fit.reference_density_kg_m3).abs() < 1e-18);
        assert!((e.reference_altitude_m - fit.reference_altitude_m).abs() < 1e-9);
        assert!((e.inverse_scale_height_1_m / fit.inverse_scale_height_1_m - 1.0).abs() < 1e-14);
        assert!((e.temperature_k / fit.temperature_k - 1.0).abs() < 1e-12);
    }

    #[test]
    fn wind_parameters_of_another_model_are_rejected() {
        let mut c = Checks::new();
        let t = WindTable {
            model: WindKind::Constant,
            exponent: Some(0.2),
            ..WindTable::default()
        };
        t.to_params("environment.wind", &mut c);
        let paths: Vec<_> = c.issues().iter().map(|i| i.path.as_str()).collect();
        assert_eq!(
            paths,
            ["environment.wind.exponent", "environment.wind.speed_m_s"]
        );
    }

    #[test]
    fn power_law_wind_needs_its_reference_point() {
        let mut c = Checks::new();
        let t = WindTable {
            model: WindKind::PowerLaw,
            reference_speed_m_s: Some(5.0),
            reference_height_m: Some(10.0),
            direction_deg: Some(90.0),
            ..WindTable::default()
        };
        let w = t.to_params("environment.wind", &mut c);
        assert!(c.is_ok());
        let v = w.velocity_m_s(10.0);
        assert!(v[0].abs() < 1e-12 && (v[1] - 5.0).abs() < 1e-12);
    }

    #[test]
    fn integrator_defaults_are_the_ode_defaults() {
        let mut c = Checks::new();
        let o = IntegratorConfig::default().to_params("integrator", &mut c);
        assert!(c.is_ok());
        assert_eq!(o, ode::Options::default());
    }

    #[test]
    fn integrator_rejects_h_min_above_h_max() {
        let mut c = Checks::new();
        let cfg = IntegratorConfig {
            h_max_s: Some(1e-3),
            h_min_s: Some(1e-2),
            ..IntegratorConfig::default()
        };
        cfg.to_params("integrator", &mut c);
        assert_eq!(c.issues().len(), 1);
        assert_eq!(c.issues()[0].path, "integrator.h_min_s");
    }
}
