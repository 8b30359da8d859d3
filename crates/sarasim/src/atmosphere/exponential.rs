//! The paper's exponential atmosphere, eq 16: ρ(H) = ρ* exp(−γ (H − H*)).

use super::{Atmosphere, AtmosphereState};

/// ρ(H) = ρ* exp(−γ (H − H*)) (paper eq 16).
#[derive(Clone, Debug, PartialEq)]
pub struct Exponential {
    /// Density at the characteristic altitude, ρ*, kg/m³.
    pub reference_density_kg_m3: f64,
    /// Characteristic altitude H*, m (the paper: 45 km).
    pub reference_altitude_m: f64,
    /// Atmosphere parameter γ = 1/H_s, 1/m.
    pub inverse_scale_height_1_m: f64,
}

impl Atmosphere for Exponential {
    fn at(&self, altitude_m: f64) -> AtmosphereState {
        AtmosphereState {
            density_kg_m3: self.density_kg_m3(altitude_m),
            ..AtmosphereState::default()
        }
    }

    fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        self.reference_density_kg_m3
            * (-self.inverse_scale_height_1_m * (altitude_m - self.reference_altitude_m)).exp()
    }
}
