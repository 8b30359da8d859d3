//! The environment a phase flies in: atmosphere, gravity, Earth shape and wind.

use crate::atmosphere::AtmosphereModel;
use crate::gravity::{EARTH_RADIUS_M, EarthShape, Gravity};
use crate::wind::Wind;

/// Atmosphere, gravity, Earth shape and wind.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The atmosphere model.
    pub atmosphere: AtmosphereModel,
    /// The gravity model.
    pub gravity: Gravity,
    /// Spherical or flat Earth kinematics.
    pub shape: EarthShape,
    /// Radius of the Earth for the kinematics (spherical shape), m.
    pub earth_radius_m: f64,
    /// Wind (used by the descent; none elsewhere).
    pub wind: Wind,
}

impl Default for Environment {
    fn default() -> Self {
        Self {
            atmosphere: AtmosphereModel::Us1976(crate::atmosphere::Us1976),
            gravity: Gravity::default(),
            shape: EarthShape::Spherical,
            earth_radius_m: EARTH_RADIUS_M,
            wind: Wind::None,
        }
    }
}
