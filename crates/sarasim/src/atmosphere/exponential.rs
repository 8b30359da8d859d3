//! The paper's exponential atmosphere, eq 16: ρ(H) = ρ* exp(−γ (H − H*)).
//!
//! H is the geometric altitude, H* the characteristic altitude (the paper: 45 km), ρ* the
//! density there and γ = 1/H_s the inverse scale height (the paper's "atmosphere parameter",
//! 1/m). Source: Yaroshevsky 1988 via the reference paper; constants from docs/references.md §2.
//!
//! Eq 16 gives only density. The entry phase also needs a Mach number, so the model carries
//! an **isothermal temperature** T (a documented extension, not in the paper):
//! - p = ρ R T, a = √(γ_air R T), μ = Sutherland(T), λ = the US76 mean-free-path formula,
//!   with R = 287.0531 J/(kg K) and γ_air = 1.4 (the US76 constants).
//! - By default T = g₀/(R γ): the temperature of the isothermal atmosphere whose hydrostatic
//!   scale height is 1/γ, so that dp/dH = −ρ g₀ holds exactly. For the 20-80 km fit this is
//!   249.7 K, for the 0-100 km fit 237.8 K (US76 spans 187-271 K between 20 and 100 km).
//! - [`Exponential::with_temperature_k`] sets any other constant T (then p = ρRT is no
//!   longer hydrostatic with g₀, which matters to nobody who uses only ρ and a).
//!
//! Constructors for the fits of docs/references.md §2 (least squares of ln ρ_US76 on a 1 km grid):
//! - [`Exponential::paper_fit_20_80km`]: ρ* = 2.31e-3 kg/m³, γ = 0.1368 /km (H_s = 7.31 km)
//! - [`Exponential::paper_fit_0_100km`]: ρ* = 2.35e-3 kg/m³, γ = 0.1437 /km (H_s = 6.96 km)
//! - [`Exponential::exact_at_45km`]: ρ* = ρ_US76(45 km) = 1.966e-3 kg/m³, with the 20-80 km
//!   slope γ = 0.1368 /km.
//!
//! Defined for every finite altitude (no clamp: below H* the density keeps growing, which is
//! the paper's law); NaN in gives NaN out.

use super::us1976::{G0_M_S2, GAMMA, R_AIR_J_KG_K, mean_free_path_m, sutherland_viscosity_pa_s};
use super::{Atmosphere, AtmosphereState};

/// The paper's characteristic altitude H* = 45 km, in m.
pub const PAPER_REFERENCE_ALTITUDE_M: f64 = 45_000.0;

/// ρ(H) = ρ* exp(−γ (H − H*)) (paper eq 16), with an isothermal temperature for p, a, μ, λ.
#[derive(Clone, Debug, PartialEq)]
pub struct Exponential {
    /// Density at the characteristic altitude, ρ*, kg/m³.
    pub reference_density_kg_m3: f64,
    /// Characteristic altitude H*, m (the paper: 45 km).
    pub reference_altitude_m: f64,
    /// Atmosphere parameter γ = 1/H_s, 1/m.
    pub inverse_scale_height_1_m: f64,
    /// Constant temperature used for pressure, sound speed, viscosity and mean free path, K.
    pub temperature_k: f64,
}

impl Exponential {
    /// Eq 16 with ρ* (kg/m³) at H* (m) and γ (1/m); T is the isothermal-hydrostatic
    /// temperature g₀/(R γ).
    pub fn new(
        reference_density_kg_m3: f64,
        reference_altitude_m: f64,
        inverse_scale_height_1_m: f64,
    ) -> Self {
        Self {
            reference_density_kg_m3,
            reference_altitude_m,
            inverse_scale_height_1_m,
            temperature_k: hydrostatic_temperature_k(inverse_scale_height_1_m),
        }
    }

    /// The same model with a different constant temperature T (K).
    pub fn with_temperature_k(mut self, temperature_k: f64) -> Self {
        self.temperature_k = temperature_k;
        self
    }

    /// Least-squares fit to US76 over 20-80 km: ρ* = 2.31e-3 kg/m³ at 45 km, γ = 0.1368 /km.
    pub fn paper_fit_20_80km() -> Self {
        Self::new(2.31e-3, PAPER_REFERENCE_ALTITUDE_M, 0.1368e-3)
    }

    /// Least-squares fit to US76 over 0-100 km: ρ* = 2.35e-3 kg/m³ at 45 km, γ = 0.1437 /km.
    pub fn paper_fit_0_100km() -> Self {
        Self::new(2.35e-3, PAPER_REFERENCE_ALTITUDE_M, 0.1437e-3)
    }

    /// ρ* = US76 density at 45 km (1.966e-3 kg/m³), with the 20-80 km slope γ = 0.1368 /km.
    pub fn exact_at_45km() -> Self {
        Self::new(1.966e-3, PAPER_REFERENCE_ALTITUDE_M, 0.1368e-3)
    }

    /// Scale height H_s = 1/γ, m.
    pub fn scale_height_m(&self) -> f64 {
        1.0 / self.inverse_scale_height_1_m
    }
}

impl Default for Exponential {
    /// The 20-80 km fit ([`Exponential::paper_fit_20_80km`]).
    fn default() -> Self {
        Self::paper_fit_20_80km()
    }
}

/// The temperature of an isothermal atmosphere with scale height 1/γ under g₀: T = g₀/(R γ).
pub fn hydrostatic_temperature_k(inverse_scale_height_1_m: f64) -> f64 {
    G0_M_S2 / (R_AIR_J_KG_K * inverse_scale_height_1_m)
}

impl Atmosphere for Exponential {
    fn at(&self, altitude_m: f64) -> AtmosphereState {
        if altitude_m.is_nan() {
            return AtmosphereState::nan();
        }
        let rho = self.density_kg_m3(altitude_m);
        let t = self.temperature_k;
        let p = rho * R_AIR_J_KG_K * t;
        AtmosphereState {
            density_kg_m3: rho,
            pressure_pa: p,
            temperature_k: t,
            sound_speed_m_s: (GAMMA * R_AIR_J_KG_K * t).sqrt(),
            viscosity_pa_s: sutherland_viscosity_pa_s(t),
            mean_free_path_m: mean_free_path_m(p, t),
        }
    }

    #[inline]
    fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        self.reference_density_kg_m3
            * (-self.inverse_scale_height_1_m * (altitude_m - self.reference_altitude_m)).exp()
    }
}
