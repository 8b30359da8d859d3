//! Gravity and the Earth's shape.
//!
//! g(h) = g0 (R_E / (R_E + h))² (inverse square) or a constant g.

/// Standard gravity g0, m/s².
pub const G0_M_S2: f64 = 9.80665;

/// Mean Earth radius used by default, m.
pub const EARTH_RADIUS_M: f64 = 6_371_000.0;

/// Gravity model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Gravity {
    /// g constant with altitude, m/s².
    Constant {
        /// The acceleration, m/s².
        g_m_s2: f64,
    },
    /// g(h) = g0 (R / (R + h))².
    InverseSquare {
        /// Surface gravity g0, m/s².
        g0_m_s2: f64,
        /// Earth radius R, m.
        radius_m: f64,
    },
}

impl Gravity {
    /// Gravitational acceleration at geometric altitude `altitude_m`, m/s².
    pub fn accel_m_s2(&self, altitude_m: f64) -> f64 {
        match *self {
            Gravity::Constant { g_m_s2 } => g_m_s2,
            Gravity::InverseSquare { g0_m_s2, radius_m } => {
                let r = radius_m / (radius_m + altitude_m);
                g0_m_s2 * r * r
            }
        }
    }
}

impl Default for Gravity {
    fn default() -> Self {
        Gravity::InverseSquare {
            g0_m_s2: G0_M_S2,
            radius_m: EARTH_RADIUS_M,
        }
    }
}

/// Shape of the Earth for the trajectory kinematics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EarthShape {
    /// Spherical, non-rotating.
    #[default]
    Spherical,
    /// Flat (the paper's eqs 13-15).
    Flat,
}
