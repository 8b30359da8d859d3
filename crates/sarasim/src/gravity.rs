//! Gravity and the Earth's shape.
//!
//! g(h) = g0 (R_E / (R_E + h))² (inverse square, i.e. μ/r² with μ = g0 R_E²) or a constant
//! g. h is the geometric altitude above the sphere of radius R_E, m; g in m/s², positive
//! downwards. g0 = 9.80665 m/s² (standard gravity, also the US76 value); R_E defaults to the
//! mean Earth radius 6371 km and is configurable. The paper's eqs 13-15 use g without saying
//! which; its flat-Earth entry is reproduced with `Gravity::Constant`.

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
    /// Constant g, m/s².
    pub const fn constant(g_m_s2: f64) -> Self {
        Gravity::Constant { g_m_s2 }
    }

    /// Inverse-square gravity with surface value g0 (m/s²) on a sphere of radius R (m).
    pub const fn inverse_square(g0_m_s2: f64, radius_m: f64) -> Self {
        Gravity::InverseSquare { g0_m_s2, radius_m }
    }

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

/// Shape of the Earth for the trajectory kinematics (`environment.earth_shape`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EarthShape {
    /// Spherical, non-rotating.
    #[default]
    Spherical,
    /// Flat (the paper's eqs 13-15).
    Flat,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    #[test]
    fn surface_gravity_is_g0() {
        assert!(rel(Gravity::default().accel_m_s2(0.0), G0_M_S2) < 1e-15);
        let g = Gravity::inverse_square(9.81, 6_378_137.0);
        assert!(rel(g.accel_m_s2(0.0), 9.81) < 1e-15);
    }

    #[test]
    fn inverse_square_ratio_at_100km() {
        let g = Gravity::default();
        let ratio = g.accel_m_s2(100_000.0) / g.accel_m_s2(0.0);
        // (6371 / 6471)² = 0.9693317...
        assert!((ratio - (6371.0f64 / 6471.0).powi(2)).abs() < 1e-14);
        assert!((ratio - 0.969_331_7).abs() < 1e-7);
        // Doubling the distance from the centre quarters g.
        assert!(rel(g.accel_m_s2(EARTH_RADIUS_M), G0_M_S2 / 4.0) < 1e-15);
    }

    #[test]
    fn inverse_square_is_a_central_potential_gradient() {
        // g = −dΦ/dr with Φ = −μ/r, μ = g0 R²: check by central differences at 350 km.
        let g = Gravity::default();
        let mu = G0_M_S2 * EARTH_RADIUS_M * EARTH_RADIUS_M;
        let phi = |h: f64| -mu / (EARTH_RADIUS_M + h);
        let h = 350_000.0;
        let dh = 10.0;
        let numeric = (phi(h + dh) - phi(h - dh)) / (2.0 * dh);
        assert!(rel(g.accel_m_s2(h), numeric) < 1e-9);
    }

    #[test]
    fn constant_gravity_ignores_altitude() {
        let g = Gravity::constant(9.7);
        for h in [-1000.0, 0.0, 125_000.0, 1e7] {
            assert!(rel(g.accel_m_s2(h), 9.7) < 1e-15);
        }
    }

    #[test]
    fn gravity_decreases_monotonically_with_altitude() {
        let g = Gravity::default();
        let mut prev = g.accel_m_s2(-5_000.0);
        let mut h = -5_000.0;
        while h < 1_000_000.0 {
            h += 1_000.0;
            let now = g.accel_m_s2(h);
            assert!(now < prev);
            prev = now;
        }
    }
}
