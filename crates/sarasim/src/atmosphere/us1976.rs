//! U.S. Standard Atmosphere 1976 (COESA, NASA-TM-X-74335), 0 to 1000 km geometric altitude.

use super::{Atmosphere, AtmosphereState};

/// U.S. Standard Atmosphere 1976.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Us1976;

impl Atmosphere for Us1976 {
    fn at(&self, _altitude_m: f64) -> AtmosphereState {
        AtmosphereState::default()
    }
}
