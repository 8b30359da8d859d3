//! `[environment]`: atmosphere, gravity, Earth shape and wind, converted to an
//! [`Environment`].
//!
//! `environment.atmosphere` and `environment.wind` take either a model name
//! (`atmosphere = "us1976"`) or a table naming the model and its parameters
//! (`[environment.atmosphere] model = "exponential"`, eq 16). Keys, units and defaults:
//! `docs/scenario.md`.

use std::fmt;

use serde::Deserialize;
use serde::de::{self, MapAccess, Visitor};

use super::Checks;
use crate::atmosphere::{AtmosphereModel, Exponential, Us1976};
use crate::environment::{Environment, RotatingEarth};
use crate::geodesy::sphere::Site;
use crate::gravity::{EARTH_RADIUS_M, EarthModel, EarthShape, G0_M_S2, Gravity};
use crate::wind::{Wind, WindProfile, profile};
use std::sync::Arc;

/// The `[environment]` table: atmosphere, gravity, Earth shape, wind. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(default, deny_unknown_fields)]
pub struct EnvironmentConfig {
    /// Atmosphere model (default `"us1976"`).
    pub atmosphere: AtmosphereConfig,
    /// Gravity model (default `"inverse_square"`).
    pub gravity: GravityKind,
    /// Surface gravity g0 of the inverse-square law, or the constant g, m/s²
    /// (default 9.80665).
    pub g0_m_s2: Option<f64>,
    /// Earth radius for gravity and the spherical kinematics, km (default 6371).
    pub earth_radius_km: Option<f64>,
    /// The Earth: `"spherical"` (non-rotating sphere, the default), `"flat"` or
    /// `"wgs84_rotating"` (the rotating ellipsoid with J2; six_dof only, needs the site).
    pub earth: EarthModel,
    /// Replaced by `earth` (the one name of the Earth model); read only to say so.
    pub earth_shape: Option<EarthModel>,
    /// Wind (default `"none"`).
    pub wind: WindConfig,
    /// Where the flight starts and the heading of its trajectory plane (default: no site,
    /// heading north).
    pub site: SiteConfig,
}

/// `[environment.site]`: the start point (downrange 0, crossrange 0) on the Earth and the
/// azimuth of the trajectory plane there. Every key is optional; latitude and longitude come
/// together, and without them the flight has no geodetic outputs.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(default, deny_unknown_fields)]
pub struct SiteConfig {
    /// Latitude of the start point, deg, in [−90, 90].
    pub latitude_deg: Option<f64>,
    /// Longitude of the start point, deg east, in [−180, 180].
    pub longitude_deg: Option<f64>,
    /// Azimuth of the downrange direction, clockwise from north, deg, in [−360, 360]
    /// (default 0: the trajectory heads north). A wind profile's east and north components
    /// are resolved against it.
    pub heading_deg: Option<f64>,
}

impl SiteConfig {
    /// The heading, rad (0 when not given).
    pub fn heading_rad(&self) -> f64 {
        self.heading_deg.unwrap_or(0.0).to_radians()
    }

    /// Checks the table and converts it to a [`Site`] when it places the flight (latitude and
    /// longitude given); `path` is `environment.site`.
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> Option<Site> {
        let mut c = checks.at(path);
        c.in_range("latitude_deg", self.latitude_deg, -90.0, 90.0);
        c.in_range("longitude_deg", self.longitude_deg, -180.0, 180.0);
        c.in_range("heading_deg", self.heading_deg, -360.0, 360.0);
        match (self.latitude_deg, self.longitude_deg) {
            (Some(lat), Some(lon)) => Some(Site {
                latitude_rad: lat.to_radians(),
                longitude_rad: lon.to_radians(),
                heading_rad: self.heading_rad(),
            }),
            (Some(_), None) => {
                c.push("longitude_deg", "is required with latitude_deg");
                None
            }
            (None, Some(_)) => {
                c.push("latitude_deg", "is required with longitude_deg");
                None
            }
            (None, None) => None,
        }
    }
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
#[serde(default, deny_unknown_fields)]
pub struct AtmosphereTable {
    /// The model.
    pub model: AtmosphereKind,
    /// Exponential: density ρ* at H*, kg/m³.
    pub reference_density_kg_m3: Option<f64>,
    /// Exponential: characteristic altitude H*, km.
    pub reference_altitude_km: Option<f64>,
    /// Exponential: scale height H_s = 1/γ, km.
    pub scale_height_km: Option<f64>,
    /// Exponential: constant temperature for pressure, speed of sound and viscosity, K
    /// (default: the isothermal-hydrostatic g0 / (R γ)).
    pub temperature_k: Option<f64>,
}

/// `environment.atmosphere` as written: `"us1976"` or `{ model = "exponential", ... }`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct AtmosphereConfig(pub AtmosphereTable);

impl<'de> Deserialize<'de> for AtmosphereConfig {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = |model| AtmosphereTable {
            model,
            ..AtmosphereTable::default()
        };
        string_or_table(d, "an atmosphere model name or table", name).map(AtmosphereConfig)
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
    /// A profile from a file, linearly interpolated.
    Profile,
}

/// `environment.wind.format`: how a profile file is written.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum WindFileFormat {
    /// A CSV table: `height_m` and `speed_m_s`, `direction_deg` or `east_m_s`, `north_m_s`.
    #[default]
    Csv,
    /// A University of Wyoming sounding listing (`TEXT:LIST`).
    Wyoming,
}

impl WindKind {
    /// The model's name in a scenario.
    fn name(self) -> &'static str {
        match self {
            WindKind::None => "none",
            WindKind::Constant => "constant",
            WindKind::PowerLaw => "power_law",
            WindKind::Profile => "profile",
        }
    }
}

/// `environment.wind` as a table.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(default, deny_unknown_fields)]
pub struct WindTable {
    /// The model.
    pub model: WindKind,
    /// Constant: wind speed, m/s.
    pub speed_m_s: Option<f64>,
    /// Power law: speed at the reference height, m/s.
    pub reference_speed_m_s: Option<f64>,
    /// Power law: reference height above the ground, m.
    pub reference_height_m: Option<f64>,
    /// Power law: Hellmann exponent α.
    pub exponent: Option<f64>,
    /// Power law: height above the ground above which the speed is held at its value there,
    /// m (default: none, the power law at every height).
    pub top_height_m: Option<f64>,
    /// Direction the wind blows towards, from the downrange axis towards crossrange, deg
    /// (default 0: a tail wind along the trajectory).
    pub direction_deg: Option<f64>,
    /// Profile: the file (relative to the scenario file).
    pub file: Option<String>,
    /// Profile: an ensemble of files (relative to the scenario file), one of which flies,
    /// chosen by `member`.
    pub files: Option<Vec<String>>,
    /// Profile: the index of the ensemble's file that flies (default 0; a campaign draws it
    /// with a `choice` dispersion).
    pub member: Option<i64>,
    /// Profile: the file's format (default `csv`).
    pub format: Option<WindFileFormat>,
    /// Replaced by `environment.site.heading_deg` (the one name of the trajectory plane's
    /// azimuth); read only to say so.
    pub downrange_azimuth_deg: Option<f64>,
    /// Profile: factor on every speed (default 1; a campaign disperses it).
    pub scale: Option<f64>,
    /// Profile: turn of every direction, clockwise seen from above, deg (default 0; a
    /// campaign disperses it).
    pub rotation_deg: Option<f64>,
}

/// `environment.wind` as written: `"none"` or `{ model = "constant", speed_m_s = 5 }`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct WindConfig(pub WindTable);

impl<'de> Deserialize<'de> for WindConfig {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = |model| WindTable {
            model,
            ..WindTable::default()
        };
        string_or_table(d, "a wind model name or table", name).map(WindConfig)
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
    /// A wind profile's `file` is read through `read_file` (the loader's hook).
    pub fn to_params(
        &self,
        path: &str,
        checks: &mut Checks,
        read_file: &dyn Fn(&str) -> Result<String, String>,
    ) -> Environment {
        let mut c = checks.at(path);
        let g0 = self.g0_m_s2.unwrap_or(G0_M_S2);
        // Zero gravity is a legitimate check case (a force-free flight); 1000 m/s² is not a
        // planet one flies a capsule on.
        c.in_range("g0_m_s2", self.g0_m_s2, 0.0, 1e3);
        let earth_radius_m = self.earth_radius_km.unwrap_or(EARTH_RADIUS_M / 1e3) * 1e3;
        if let Some(r) = self.earth_radius_km {
            if c.positive_at_most("earth_radius_km", r, 1e6) {
                // the model is Earth's: its mean radius 6371 km, polar 6357, equatorial 6378
                let what = "Earth's radius in km";
                c.physical("earth_radius_km", r, (1e3, 1e5), (6350.0, 6400.0), what);
            }
        }
        let gravity = match self.gravity {
            GravityKind::InverseSquare => Gravity::InverseSquare {
                g0_m_s2: g0,
                radius_m: earth_radius_m,
            },
            GravityKind::Constant => Gravity::Constant { g_m_s2: g0 },
        };
        if let Some(shape) = self.earth_shape {
            let name = match shape {
                EarthModel::Spherical => "spherical",
                EarthModel::Flat => "flat",
                EarthModel::Wgs84Rotating => "wgs84_rotating",
            };
            c.push(
                "earth_shape",
                format!("has been renamed: write `earth = \"{name}\"` in [environment]"),
            );
        }
        let rotating = match self.earth {
            EarthModel::Wgs84Rotating => match (self.site.latitude_deg, self.site.longitude_deg) {
                (Some(lat), Some(lon)) if lat.abs() <= 90.0 && lon.abs() <= 180.0 => {
                    Some(RotatingEarth::wgs84(&Site {
                        latitude_rad: lat.to_radians(),
                        longitude_rad: lon.to_radians(),
                        heading_rad: self.site.heading_rad(),
                    }))
                }
                _ => {
                    c.push(
                        "earth",
                        "\"wgs84_rotating\" needs the site on the Earth: [environment.site] \
                         latitude_deg and longitude_deg (and heading_deg, default 0: north)",
                    );
                    None
                }
            },
            EarthModel::Spherical | EarthModel::Flat => None,
        };
        Environment {
            atmosphere: self
                .atmosphere
                .0
                .to_params(&c.key("atmosphere"), c.checks()),
            gravity,
            shape: match self.earth {
                EarthModel::Flat => EarthShape::Flat,
                EarthModel::Spherical | EarthModel::Wgs84Rotating => EarthShape::Spherical,
            },
            rotating,
            earth_radius_m,
            wind: self.wind.0.to_params(
                &c.key("wind"),
                c.checks(),
                read_file,
                self.site.heading_rad(),
            ),
        }
    }
}

impl AtmosphereTable {
    /// Checks and converts to an [`AtmosphereModel`]; `path` is `environment.atmosphere`.
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> AtmosphereModel {
        let mut c = checks.at(path);
        let exponential_keys = [
            ("reference_density_kg_m3", self.reference_density_kg_m3),
            ("reference_altitude_km", self.reference_altitude_km),
            ("scale_height_km", self.scale_height_km),
            ("temperature_k", self.temperature_k),
        ];
        let exponential = match self.model {
            AtmosphereKind::Us1976 => AtmosphereModel::Us1976(Us1976),
            AtmosphereKind::Vacuum => AtmosphereModel::Vacuum,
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
                c.positive_at_most("reference_density_kg_m3", rho, 100.0);
                c.in_range("reference_altitude_km", h_ref_km, -10.0, 1000.0);
                c.positive_at_most("scale_height_km", h_s_km, 1000.0);
                // Colder than 100 K or hotter than the thermosphere's 3000 K is a typo.
                c.in_range("temperature_k", self.temperature_k, 100.0, 3000.0);
                let model = Exponential::new(rho, h_ref_km * 1e3, 1.0 / (h_s_km * 1e3));
                return AtmosphereModel::Exponential(match self.temperature_k {
                    Some(t) => model.with_temperature_k(t),
                    None => model,
                });
            }
        };
        for (key, value) in exponential_keys {
            if value.is_some() {
                c.push(
                    key,
                    "is a parameter of model = \"exponential\" only; remove it or set the model",
                );
            }
        }
        exponential
    }
}

impl WindTable {
    /// Checks and converts to a [`Wind`]; `path` is `environment.wind`; a profile's file is
    /// read through `read_file` and resolved against the trajectory plane's heading
    /// `heading_rad` (clockwise from north, `environment.site.heading_deg`).
    pub fn to_params(
        &self,
        path: &str,
        checks: &mut Checks,
        read_file: &dyn Fn(&str) -> Result<String, String>,
        heading_rad: f64,
    ) -> Wind {
        let mut c = checks.at(path);
        if let Some(azimuth) = self.downrange_azimuth_deg {
            c.push(
                "downrange_azimuth_deg",
                format!(
                    "has moved: the trajectory plane's azimuth is `environment.site.heading_deg` \
                     (write `[environment.site] heading_deg = {azimuth}`); it orients the wind \
                     profile and, with latitude_deg and longitude_deg, places the flight on the \
                     map"
                ),
            );
        }
        let profile_keys = [
            ("file", self.file.is_some()),
            ("files", self.files.is_some()),
            ("member", self.member.is_some()),
            ("format", self.format.is_some()),
            ("scale", self.scale.is_some()),
            ("rotation_deg", self.rotation_deg.is_some()),
        ];
        if self.model != WindKind::Profile {
            for (key, present) in profile_keys {
                if present {
                    c.push(
                        key,
                        "is a parameter of model = \"profile\" only; remove it or set the model",
                    );
                }
            }
        }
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
                let name = owner.name();
                c.push(
                    key,
                    format!(
                        "is a parameter of model = \"{name}\" only; remove it or set the model"
                    ),
                );
            }
        }
        let model = self.model.name();
        let required = |c: &mut super::At<'_>, key: &str, value: Option<f64>| {
            value.unwrap_or_else(|| {
                c.push(key, format!("is required by model = \"{model}\""));
                0.0
            })
        };
        // 150 m/s is beyond any jet stream; a bigger wind is a unit mistake.
        const MAX_WIND_M_S: f64 = 150.0;
        let direction_deg = self.direction_deg.unwrap_or(0.0);
        c.in_range("direction_deg", self.direction_deg, -360.0, 360.0);
        if self.model == WindKind::Profile && self.direction_deg.is_some() {
            c.push(
                "direction_deg",
                "is not a parameter of model = \"profile\" (the file gives the directions; \
                 rotation_deg turns them)",
            );
        }
        match self.model {
            WindKind::None => {
                if self.direction_deg.is_some() {
                    c.push(
                        "direction_deg",
                        "has no effect with model = \"none\"; remove it or set the model",
                    );
                }
                Wind::None
            }
            WindKind::Constant => {
                let speed = required(&mut c, "speed_m_s", self.speed_m_s);
                c.in_range("speed_m_s", self.speed_m_s, 0.0, MAX_WIND_M_S);
                Wind::Constant {
                    speed_m_s: speed,
                    towards: crate::wind::towards(direction_deg.to_radians()),
                }
            }
            WindKind::PowerLaw => {
                let speed = required(&mut c, "reference_speed_m_s", self.reference_speed_m_s);
                let height = required(&mut c, "reference_height_m", self.reference_height_m);
                // 1/7 is the neutral-atmosphere Hellmann exponent (docs/references.md §8).
                let exponent = self.exponent.unwrap_or(1.0 / 7.0);
                c.in_range(
                    "reference_speed_m_s",
                    self.reference_speed_m_s,
                    0.0,
                    MAX_WIND_M_S,
                );
                c.positive_at_most("reference_height_m", self.reference_height_m, 1e5);
                c.in_range("exponent", self.exponent, 0.0, 1.0);
                let top_height_m = self.top_height_m.unwrap_or(f64::INFINITY);
                if self.top_height_m.is_some()
                    && c.positive_at_most("top_height_m", top_height_m, 1e6)
                    && self.reference_height_m.is_some()
                    && top_height_m < height
                {
                    c.push(
                        "top_height_m",
                        format!(
                            "must not be below reference_height_m = {height} (got {top_height_m})"
                        ),
                    );
                }
                let direction_rad = direction_deg.to_radians();
                Wind::power_law(speed, height, exponent, direction_rad, top_height_m)
            }
            WindKind::Profile => {
                let scale = self.scale.unwrap_or(1.0);
                c.in_range("scale", self.scale, 0.0, 10.0);
                let rotation = self.rotation_deg.unwrap_or(0.0);
                c.in_range("rotation_deg", self.rotation_deg, -360.0, 360.0);
                let (key, file) = match (&self.file, &self.files) {
                    (Some(f), None) => {
                        if self.member.is_some() {
                            c.push("member", "chooses one of `files`: give `files`, not `file`");
                        }
                        ("file".to_owned(), f)
                    }
                    (None, Some(files)) => {
                        let member = self.member.unwrap_or(0);
                        let chosen = usize::try_from(member)
                            .ok()
                            .and_then(|m| files.get(m).map(|f| (m, f)));
                        let Some((m, f)) = chosen else {
                            c.push(
                                "member",
                                format!(
                                    "must be the index of one of the {} files, 0 to {} (got {member})",
                                    files.len(),
                                    files.len().saturating_sub(1)
                                ),
                            );
                            return Wind::None;
                        };
                        (format!("files[{m}]"), f)
                    }
                    (Some(_), Some(_)) => {
                        c.push("files", "give either `file` or `files`, not both");
                        return Wind::None;
                    }
                    (None, None) => {
                        c.push("file", "is required by model = \"profile\" (or `files`)");
                        return Wind::None;
                    }
                };
                let text = match read_file(file) {
                    Ok(t) => t,
                    Err(e) => {
                        c.push(&key, e);
                        return Wind::None;
                    }
                };
                let parsed = match self.format.unwrap_or_default() {
                    WindFileFormat::Csv => profile::parse_csv(&text),
                    WindFileFormat::Wyoming => profile::parse_wyoming(&text),
                };
                match parsed {
                    Ok(levels) => Wind::Profile(Arc::new(WindProfile::new(
                        &levels,
                        heading_rad,
                        scale,
                        rotation.to_radians(),
                    ))),
                    Err(e) => {
                        c.push(&key, format!("{file}: {e}"));
                        Wind::None
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        t.to_params(
            "environment.wind",
            &mut c,
            &super::super::aero::no_file_access,
            0.0,
        );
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
        let w = t.to_params(
            "environment.wind",
            &mut c,
            &super::super::aero::no_file_access,
            0.0,
        );
        assert!(c.is_ok());
        let v = w.velocity_m_s(10.0);
        assert!(v[0].abs() < 1e-12 && (v[1] - 5.0).abs() < 1e-12);
    }
}
