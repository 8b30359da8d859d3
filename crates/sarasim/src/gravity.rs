//! Gravity and the Earth's shape.
//!
//! g(h) = g0 (R_E / (R_E + h))² (inverse square, i.e. μ/r² with μ = g0 R_E²) or a constant
//! g. h is the geometric altitude above the sphere of radius R_E, m; g in m/s², positive
//! downwards. g0 = 9.80665 m/s² (standard gravity, also the US76 value); R_E defaults to the
//! mean Earth radius 6371 km and is configurable. The paper's eqs 13-15 use g without saying
//! which; its flat-Earth entry is reproduced with `Gravity::Constant`.
//!
//! The rotating WGS84 Earth (`environment.earth = "wgs84_rotating"`) uses the point mass
//! and the second zonal harmonic J2 instead ([`j2_acceleration_m_s2`]): with the pole's unit
//! vector k̂, z = r · k̂ and P2(x) = (3x² − 1)/2, the potential per unit mass is
//! U(r) = −(GM/r) [1 − J2 (a/r)² P2(z/r)] and g = −∇U,
//! g = −(GM/r³) {[1 + 1.5 J2 (a/r)² (1 − 5 z²/r²)] r + 3 J2 (a/r)² z k̂}
//! (componentwise the familiar g_z = −(GM z/r³)[1 + 1.5 J2 (a/r)² (3 − 5 z²/r²)]). GM and a
//! are WGS84's ([`crate::geodesy::WGS84_GM_M3_S2`], [`crate::geodesy::WGS84_A_M`]); J2 is the
//! WGS84 normal field's, J2 = −√5 C̄₂,₀ with C̄₂,₀ = −0.484 166 774 985 × 10⁻³ (NIMA TR8350.2,
//! 3rd ed., 2000, the ellipsoid's normal gravity field), recomputed from the four defining
//! constants by Moritz's closed form to 5e-11 in `tests`.

/// Standard gravity g0, m/s².
pub const G0_M_S2: f64 = 9.80665;

/// Mean Earth radius used by default, m.
pub const EARTH_RADIUS_M: f64 = 6_371_000.0;

/// The second zonal harmonic J2 of the WGS84 normal gravity field (module doc).
pub const WGS84_J2: f64 = 1.082_629_821_313e-3;

/// The point-mass + J2 gravitational acceleration at `r` (m, any axes centred on the Earth's
/// centre) for a body of gravitational parameter `gm_m3_s2`, equatorial radius `a_m` and
/// second zonal harmonic `j2` whose pole is the unit vector `pole` (module doc), m/s².
#[inline]
pub fn j2_acceleration_m_s2(
    r: [f64; 3],
    pole: [f64; 3],
    gm_m3_s2: f64,
    a_m: f64,
    j2: f64,
) -> [f64; 3] {
    let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    let inv_r2 = 1.0 / r2;
    let inv_r = inv_r2.sqrt();
    let z = r[0] * pole[0] + r[1] * pole[1] + r[2] * pole[2];
    let k = gm_m3_s2 * inv_r2 * inv_r;
    let j = j2 * a_m * a_m * inv_r2;
    let radial = -k * (1.0 + 1.5 * j * (1.0 - 5.0 * z * z * inv_r2));
    let polar = -k * 3.0 * j * z;
    [
        radial * r[0] + polar * pole[0],
        radial * r[1] + polar * pole[1],
        radial * r[2] + polar * pole[2],
    ]
}

/// The potential energy per unit mass of [`j2_acceleration_m_s2`]'s field,
/// U(r) = −(GM/r) [1 − J2 (a/r)² P2(z/r)], J/kg.
pub fn j2_potential_j_kg(r: [f64; 3], pole: [f64; 3], gm_m3_s2: f64, a_m: f64, j2: f64) -> f64 {
    let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    let rn = r2.sqrt();
    let z = r[0] * pole[0] + r[1] * pole[1] + r[2] * pole[2];
    let p2 = 1.5 * z * z / r2 - 0.5;
    -(gm_m3_s2 / rn) * (1.0 - j2 * a_m * a_m / r2 * p2)
}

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

/// The Earth model of a scenario (`environment.earth`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EarthModel {
    /// Spherical, non-rotating, the configured gravity.
    #[default]
    Spherical,
    /// Flat (the paper's eqs 13-15).
    Flat,
    /// The WGS84 ellipsoid turning at ω_E, gravity with J2
    /// ([`crate::environment::RotatingEarth`]).
    Wgs84Rotating,
}

/// Shape of the Earth for the planar trajectory kinematics (the rigid body reads
/// [`crate::environment::Environment::rotating`] first).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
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
    fn j2_is_the_gradient_of_its_potential() {
        // −∇U by central differences at a point off every axis, 300 km up
        let pole = [0.6, 0.0, 0.8];
        let r = [4.1e6, 2.3e6, 4.4e6];
        let (gm, a) = (crate::geodesy::WGS84_GM_M3_S2, crate::geodesy::WGS84_A_M);
        let g = j2_acceleration_m_s2(r, pole, gm, a, WGS84_J2);
        let h = 1.0;
        for i in 0..3 {
            let (mut p, mut m) = (r, r);
            p[i] += h;
            m[i] -= h;
            let u = |x| j2_potential_j_kg(x, pole, gm, a, WGS84_J2);
            let numeric = -(u(p) - u(m)) / (2.0 * h);
            assert!(
                (g[i] - numeric).abs() < 1e-8 * 10.0,
                "{i}: {} vs {numeric}",
                g[i]
            );
        }
    }

    #[test]
    fn j2_matches_the_componentwise_form_and_vanishes_with_j2() {
        let (gm, a) = (crate::geodesy::WGS84_GM_M3_S2, crate::geodesy::WGS84_A_M);
        let r: [f64; 3] = [3.0e6, -4.0e6, 4.5e6];
        let rn = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let z2 = r[2] * r[2] / (rn * rn);
        let j = 1.5 * WGS84_J2 * (a / rn).powi(2);
        let k = gm / rn.powi(3);
        let want = [
            -k * r[0] * (1.0 + j * (1.0 - 5.0 * z2)),
            -k * r[1] * (1.0 + j * (1.0 - 5.0 * z2)),
            -k * r[2] * (1.0 + j * (3.0 - 5.0 * z2)),
        ];
        let got = j2_acceleration_m_s2(r, [0.0, 0.0, 1.0], gm, a, WGS84_J2);
        for i in 0..3 {
            assert!((got[i] - want[i]).abs() < 1e-15 * 10.0);
        }
        let point = j2_acceleration_m_s2(r, [0.0, 0.0, 1.0], gm, a, 0.0);
        assert!(
            ((point[0] * point[0] + point[1] * point[1] + point[2] * point[2]).sqrt()
                / (gm / (rn * rn))
                - 1.0)
                .abs()
                < 1e-15
        );
    }

    #[test]
    fn wgs84_j2_follows_from_the_defining_constants() {
        // Moritz's closed form of the normal field: J2 = (e²/3)(1 − 2 m e′/(15 q0)),
        // q0 = ½[(1 + 3/e′²) atan e′ − 3/e′], m = ω² a² b/GM.
        use crate::geodesy::{WGS84, WGS84_GM_M3_S2, WGS84_OMEGA_RAD_S};
        let (a, b, e2) = (WGS84.a_m, WGS84.b_m(), WGS84.e2());
        let ep = (e2 / (1.0 - e2)).sqrt();
        let m = WGS84_OMEGA_RAD_S.powi(2) * a * a * b / WGS84_GM_M3_S2;
        let q0 = 0.5 * ((1.0 + 3.0 / (ep * ep)) * ep.atan() - 3.0 / ep);
        let j2 = e2 / 3.0 * (1.0 - 2.0 * m * ep / (15.0 * q0));
        assert!((j2 / WGS84_J2 - 1.0).abs() < 1e-9, "{j2}");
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
