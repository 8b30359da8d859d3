//! Atmosphere models: density, pressure, temperature, speed of sound, viscosity and mean free
//! path at a geometric altitude (m). SI units throughout.
//!
//! - [`Exponential`]: the paper's eq 16, ρ = ρ* exp(−γ (H − H*)), with an isothermal
//!   temperature for the sound speed.
//! - [`Us1976`]: the U.S. Standard Atmosphere 1976, −5 to 1000 km (documented extension
//!   beyond both ends).
//!
//! Every model returns NaN in every field for a NaN altitude and never panics.
//!
//! [`AtmosphereModel`] is the enum the rest of the code holds (static dispatch).

pub mod exponential;
pub mod us1976;

pub use exponential::Exponential;
pub use us1976::Us1976;

/// Air properties at one altitude.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AtmosphereState {
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Pressure, Pa.
    pub pressure_pa: f64,
    /// Kinetic temperature, K.
    pub temperature_k: f64,
    /// Speed of sound, m/s.
    pub sound_speed_m_s: f64,
    /// Dynamic viscosity, Pa s.
    pub viscosity_pa_s: f64,
    /// Mean free path of the air molecules, m (for the Knudsen number Kn = λ/L).
    pub mean_free_path_m: f64,
}

impl AtmosphereState {
    /// Every field NaN (what the models return for a NaN altitude).
    pub const fn nan() -> Self {
        Self {
            density_kg_m3: f64::NAN,
            pressure_pa: f64::NAN,
            temperature_k: f64::NAN,
            sound_speed_m_s: f64::NAN,
            viscosity_pa_s: f64::NAN,
            mean_free_path_m: f64::NAN,
        }
    }
}

/// An atmosphere model.
pub trait Atmosphere {
    /// All properties at geometric altitude `altitude_m`.
    fn at(&self, altitude_m: f64) -> AtmosphereState;

    /// Density only (the hot path of most phases), kg/m³.
    fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        self.at(altitude_m).density_kg_m3
    }

    /// Density (kg/m³) and sound speed (m/s) only: the air data of the flight equations,
    /// without the viscosity and mean free path. The same values as [`Self::at`].
    fn density_and_sound_speed(&self, altitude_m: f64) -> (f64, f64) {
        let s = self.at(altitude_m);
        (s.density_kg_m3, s.sound_speed_m_s)
    }

    /// Density (kg/m³) and the square of the sound speed (m²/s²), for callers that only need
    /// to compare the airspeed with a Mach number (the square root costs as much as a
    /// division). The square root of the second value is the sound speed of
    /// [`Self::density_and_sound_speed`] bit for bit (the default squares it: in binary
    /// floating point with round-to-nearest √(a·a) = a without overflow or underflow).
    fn density_and_sound_speed_squared(&self, altitude_m: f64) -> (f64, f64) {
        let (rho, a) = self.density_and_sound_speed(altitude_m);
        (rho, a * a)
    }
}

/// The atmosphere models sarasim offers.
#[derive(Clone, Debug, PartialEq)]
pub enum AtmosphereModel {
    /// No air at all (vacuum checks).
    Vacuum,
    /// The paper's exponential law, eq 16.
    Exponential(Exponential),
    /// U.S. Standard Atmosphere 1976.
    Us1976(Us1976),
}

impl Atmosphere for AtmosphereModel {
    fn at(&self, altitude_m: f64) -> AtmosphereState {
        match self {
            AtmosphereModel::Vacuum => AtmosphereState {
                sound_speed_m_s: f64::INFINITY,
                mean_free_path_m: f64::INFINITY,
                ..AtmosphereState::default()
            },
            AtmosphereModel::Exponential(m) => m.at(altitude_m),
            AtmosphereModel::Us1976(m) => m.at(altitude_m),
        }
    }

    fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        match self {
            AtmosphereModel::Vacuum => 0.0,
            AtmosphereModel::Exponential(m) => m.density_kg_m3(altitude_m),
            AtmosphereModel::Us1976(m) => m.density_kg_m3(altitude_m),
        }
    }

    #[inline]
    fn density_and_sound_speed(&self, altitude_m: f64) -> (f64, f64) {
        match self {
            AtmosphereModel::Vacuum => (0.0, f64::INFINITY),
            AtmosphereModel::Exponential(m) => m.density_and_sound_speed(altitude_m),
            AtmosphereModel::Us1976(m) => m.density_and_sound_speed(altitude_m),
        }
    }

    #[inline]
    fn density_and_sound_speed_squared(&self, altitude_m: f64) -> (f64, f64) {
        match self {
            AtmosphereModel::Vacuum => (0.0, f64::INFINITY),
            AtmosphereModel::Exponential(m) => m.density_and_sound_speed_squared(altitude_m),
            AtmosphereModel::Us1976(m) => m.density_and_sound_speed_squared(altitude_m),
        }
    }
}
