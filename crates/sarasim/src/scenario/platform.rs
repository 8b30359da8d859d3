//! `[platform]` and `[booster]`: the vehicle's mass properties and geometry.
//!
//! The conversions produce the SI types [`Platform`] and [`Booster`]. The SARA values (paper
//! sections 3, 5 and 6: R = 0.5 m, m_p = 215 kg, J_p = 225 kg m², l = 1.75 m, m_b = 178.5 kg,
//! J_b = 51.75 kg m², l_m = 0.4 m) are in `scenarios/sara.toml`; every key, unit and default
//! is listed in `docs/scenario.md`.

use serde::Deserialize;

use super::Checks;
use crate::vehicle::{Booster, Platform};

/// Largest mass accepted, kg: anything heavier is a typo, not a sub-orbital capsule.
pub const MAX_MASS_KG: f64 = 1e6;
/// Largest pitch moment of inertia accepted, kg m².
pub const MAX_INERTIA_KG_M2: f64 = 1e9;
/// Largest length (radius, length, distance) accepted for the vehicle, m.
pub const MAX_VEHICLE_LENGTH_M: f64 = 1e3;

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
    pub reference_length_m: Option<f64>,
    /// Aerodynamic reference area S, m² (default: π R²).
    pub reference_area_m2: Option<f64>,
    /// Distance of the CG from the nose along the axis, m (default: `length_m / 2`).
    pub cg_from_nose_m: Option<f64>,
    /// Nose radius for stagnation-point heating, m (default: `radius_m`).
    pub nose_radius_m: Option<f64>,
    /// Largest distance from the CG to the experiment equipment, l_m (eq 12), m
    /// (default: `radius_m`).
    pub experiment_distance_m: Option<f64>,
    /// Roll moment of inertia about the symmetry axis, I_xx, kg m² (the six_dof model;
    /// default ½ m R², a uniform solid cylinder of the base radius).
    pub roll_inertia_kg_m2: Option<f64>,
    /// Products of inertia [I_xy, I_xz, I_yz] = [∫xy dm, ∫xz dm, ∫yz dm] in body axes, kg m²
    /// (the six_dof model; default [0, 0, 0]).
    pub inertia_products_kg_m2: Option<[f64; 3]>,
    /// The CG's lateral offset from the symmetry axis [y, z] in body axes, m (the six_dof
    /// model; default [0, 0]).
    pub cg_offset_m: Option<[f64; 2]>,
}

impl PlatformConfig {
    /// Checks the table and converts it to a [`Platform`]; `path` is its key path (`platform`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> Platform {
        let mut c = checks.at(path);
        let (length, max_area) = (self.length_m, MAX_VEHICLE_LENGTH_M * MAX_VEHICLE_LENGTH_M);
        c.positive_at_most("mass_kg", self.mass_kg, MAX_MASS_KG);
        c.positive_at_most(
            "pitch_inertia_kg_m2",
            self.pitch_inertia_kg_m2,
            MAX_INERTIA_KG_M2,
        );
        c.positive_at_most(
            "roll_inertia_kg_m2",
            self.roll_inertia_kg_m2,
            MAX_INERTIA_KG_M2,
        );
        if let Some(products) = self.inertia_products_kg_m2 {
            for v in products {
                if !c.finite("inertia_products_kg_m2", v) {
                    break;
                }
            }
        }
        c.positive_at_most("radius_m", self.radius_m, MAX_VEHICLE_LENGTH_M);
        c.positive_at_most("length_m", length, MAX_VEHICLE_LENGTH_M);
        if let Some([y, z]) = self.cg_offset_m {
            if c.finite("cg_offset_m", y) && c.finite("cg_offset_m", z) {
                let r = self.radius_m;
                if y.hypot(z) >= r {
                    let msg = format!(
                        "the CG must lie inside the body: its distance from the axis                          √(y² + z²) = {} m must be below radius_m = {r} m",
                        y.hypot(z)
                    );
                    c.push("cg_offset_m", msg);
                }
            }
        }
        c.positive_at_most(
            "reference_length_m",
            self.reference_length_m,
            MAX_VEHICLE_LENGTH_M,
        );
        if let Some(s) = self.reference_area_m2 {
            if c.positive_at_most("reference_area_m2", s, max_area) {
                // 1 cm² is no capsule's; SARA's is 0.79 m², Orion's 20 m²
                let what = "a capsule's reference area in m²";
                c.physical(
                    "reference_area_m2",
                    s,
                    (1e-4, max_area),
                    (1e-2, 100.0),
                    what,
                );
            }
        }
        if let Some(x) = self.cg_from_nose_m {
            if c.finite("cg_from_nose_m", x) && (x < 0.0 || x > length) {
                let msg = format!("must lie on the body, in [0, length_m = {length}] (got {x})");
                c.push("cg_from_nose_m", msg);
            }
        }
        c.positive_at_most("nose_radius_m", self.nose_radius_m, MAX_VEHICLE_LENGTH_M);
        if let Some(l) = self.experiment_distance_m {
            if c.non_negative("experiment_distance_m", l) && l > length {
                c.push(
                    "experiment_distance_m",
                    format!(
                        "the experiment must be inside the platform: at most length_m = {length} (got {l})"
                    ),
                );
            }
        }
        Platform {
            mass_kg: self.mass_kg,
            pitch_inertia_kg_m2: self.pitch_inertia_kg_m2,
            radius_m: self.radius_m,
            length_m: length,
            reference_length_m: self.reference_length_m.unwrap_or(length),
            reference_area_m2: self
                .reference_area_m2
                .unwrap_or(std::f64::consts::PI * self.radius_m * self.radius_m),
            cg_from_nose_m: self.cg_from_nose_m.unwrap_or(0.5 * length),
            nose_radius_m: self.nose_radius_m.unwrap_or(self.radius_m),
            experiment_distance_m: self.experiment_distance_m.unwrap_or(self.radius_m),
            roll_inertia_kg_m2: self
                .roll_inertia_kg_m2
                .unwrap_or(0.5 * self.mass_kg * self.radius_m * self.radius_m),
            inertia_products_kg_m2: self.inertia_products_kg_m2.unwrap_or([0.0; 3]),
            cg_offset_m: self.cg_offset_m.unwrap_or([0.0; 2]),
        }
    }
}

/// The `[booster]` table: the last stage the platform separates from.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoosterConfig {
    /// Mass m_b, kg.
    pub mass_kg: f64,
    /// Pitch moment of inertia about its CG, J_b, kg m².
    pub pitch_inertia_kg_m2: f64,
    /// Roll moment of inertia about its axis, kg m² (the separation under `six_dof`;
    /// default ½ m_b R², a solid cylinder of the joint radius).
    pub roll_inertia_kg_m2: Option<f64>,
    /// Radius of the joint, m (default: the platform's `radius_m`, as in the paper).
    pub radius_m: Option<f64>,
    /// Length from the front face to the aft end, m (default: the uniform solid cylinder of
    /// this mass, inertia and radius, L = √(12 (J_b/m_b − R²/4))).
    pub length_m: Option<f64>,
    /// Distance from the CG forward to the front face, m (default: `length_m / 2`).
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
        let mut c = checks.at(path);
        let (mass_kg, pitch_inertia_kg_m2) = (self.mass_kg, self.pitch_inertia_kg_m2);
        c.positive_at_most("mass_kg", mass_kg, MAX_MASS_KG);
        c.positive_at_most(
            "pitch_inertia_kg_m2",
            pitch_inertia_kg_m2,
            MAX_INERTIA_KG_M2,
        );
        c.positive_at_most("radius_m", self.radius_m, MAX_VEHICLE_LENGTH_M);
        let radius_m = self.radius_m.unwrap_or(platform_radius_m);
        c.positive_at_most("length_m", self.length_m, MAX_VEHICLE_LENGTH_M);
        let length_m = self.length_m.unwrap_or_else(|| {
            Booster::solid_cylinder_length_m(mass_kg, pitch_inertia_kg_m2, radius_m).unwrap_or_else(
                || {
                    if needs_length {
                        c.push(
                            "length_m",
                            "has no default here: the pitch inertia is below that of a flat \
                             disc (J_b/m_b ≤ R²/4), so no solid cylinder fits; give the \
                             booster's length",
                        );
                    }
                    2.0 * radius_m
                },
            )
        });
        c.in_range("cg_from_front_m", self.cg_from_front_m, 0.0, length_m);
        c.positive_at_most(
            "roll_inertia_kg_m2",
            self.roll_inertia_kg_m2,
            MAX_INERTIA_KG_M2,
        );
        Booster {
            mass_kg,
            pitch_inertia_kg_m2,
            roll_inertia_kg_m2: self
                .roll_inertia_kg_m2
                .unwrap_or(0.5 * mass_kg * radius_m * radius_m),
            radius_m,
            length_m,
            cg_from_front_m: self.cg_from_front_m.unwrap_or(length_m / 2.0),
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
            roll_inertia_kg_m2: None,
            inertia_products_kg_m2: None,
            cg_offset_m: None,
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
}
