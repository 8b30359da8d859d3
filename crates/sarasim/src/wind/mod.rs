//! Wind models: none, constant, or a power-law (Hellmann) profile u(z) = u_ref (z/z_ref)^α,
//! optionally held constant above a top height z_top (the top of the atmospheric boundary
//! layer, where the power law stops describing the wind: u(z) = u(z_top) for z > z_top).
//!
//! The power law is evaluated as u_ref exp(α (ln z − ln z_ref)) with ln z_ref computed once:
//! one logarithm and one exponential instead of a division and `powf` (a third cheaper on
//! glibc; it is called at every right-hand-side evaluation of a descent in wind). The two
//! forms agree to a few ulps: the relative difference is below ε (4 + 2α(|ln z| + |ln z_ref|)),
//! 3e-15 up to 500 km (tested).
//!
//! A profile from data ([`profile`]: a CSV table or a University of Wyoming sounding) is
//! interpolated linearly between its levels.

pub mod profile;

use std::sync::Arc;

pub use profile::WindProfile;

/// Horizontal wind.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Wind {
    /// Still air.
    #[default]
    None,
    /// The same wind at every altitude.
    Constant {
        /// Speed, m/s.
        speed_m_s: f64,
        /// Unit vector (downrange, crossrange) of the direction the wind blows **towards**,
        /// (cos ψ, sin ψ) with ψ measured from the downrange axis towards the crossrange axis
        /// ([`towards`] makes it from ψ).
        towards: [f64; 2],
    },
    /// u(z) = u_ref (z / z_ref)^α above the ground (0 at and below it).
    PowerLaw {
        /// Speed at the reference height, m/s.
        reference_speed_m_s: f64,
        /// Reference height above the ground, m.
        reference_height_m: f64,
        /// Hellmann exponent α (1/7 neutral, 0.1 open sea).
        exponent: f64,
        /// Height above the ground above which the speed stays u(z_top), m (`f64::INFINITY`:
        /// the power law at every height).
        top_height_m: f64,
        /// u(z_top), m/s, computed once by [`Wind::power_law`] (0 without a top).
        top_speed_m_s: f64,
        /// ln z_ref (z_ref in m), computed once by [`Wind::power_law`].
        ln_reference_height: f64,
        /// Unit vector of the direction the wind blows towards (see `Constant`).
        towards: [f64; 2],
    },
    /// A profile from data, linearly interpolated between its levels (shared, so that copies
    /// of an environment do not copy the data).
    Profile(Arc<WindProfile>),
}

/// The unit vector (cos ψ, sin ψ) of a direction ψ (rad) measured from downrange towards
/// crossrange: the `towards` field of [`Wind`], computed once instead of at every evaluation.
pub fn towards(direction_rad: f64) -> [f64; 2] {
    let (s, c) = direction_rad.sin_cos();
    [c, s]
}

impl Wind {
    /// The power-law profile u(z) = u_ref (z/z_ref)^α blowing towards `direction_rad`, held at
    /// u(z_top) above `top_height_m` (`f64::INFINITY` for no top).
    pub fn power_law(
        reference_speed_m_s: f64,
        reference_height_m: f64,
        exponent: f64,
        direction_rad: f64,
        top_height_m: f64,
    ) -> Self {
        let top_speed_m_s = if top_height_m.is_finite() {
            reference_speed_m_s * (top_height_m / reference_height_m).powf(exponent)
        } else {
            0.0
        };
        Wind::PowerLaw {
            reference_speed_m_s,
            reference_height_m,
            exponent,
            towards: towards(direction_rad),
            top_height_m,
            top_speed_m_s,
            ln_reference_height: reference_height_m.ln(),
        }
    }

    /// Wind velocity (downrange, crossrange) at `height_m` above the ground, m/s.
    pub fn velocity_m_s(&self, height_m: f64) -> [f64; 2] {
        let (speed, dir) = match *self {
            Wind::None => return [0.0, 0.0],
            Wind::Profile(ref p) => return p.velocity_m_s(height_m),
            Wind::Constant { speed_m_s, towards } => (speed_m_s, towards),
            Wind::PowerLaw {
                reference_speed_m_s,
                exponent,
                towards,
                top_height_m,
                top_speed_m_s,
                ln_reference_height,
                ..
            } => {
                if height_m <= 0.0 {
                    (0.0, towards)
                } else if height_m >= top_height_m {
                    (top_speed_m_s, towards)
                } else {
                    // (z/z_ref)^α as exp(α (ln z − ln z_ref)): see the module header
                    let ratio_pow = (exponent * (height_m.ln() - ln_reference_height)).exp();
                    (reference_speed_m_s * ratio_pow, towards)
                }
            }
        };
        [speed * dir[0], speed * dir[1]]
    }

    /// The highest height above the ground strictly below `height_m` where the profile has a
    /// kink (its shear jumps): a power law's top height, a data profile's levels.
    pub fn next_kink_below_m(&self, height_m: f64) -> Option<f64> {
        match *self {
            Wind::PowerLaw { top_height_m, .. }
                if top_height_m.is_finite() && top_height_m < height_m =>
            {
                Some(top_height_m)
            }
            Wind::Profile(ref p) => p.next_kink_below_m(height_m),
            _ => None,
        }
    }

    /// The profile's shear at `height_m` above the ground: (du/dz, d²u/dz²), each resolved
    /// like [`Wind::velocity_m_s`] into (downrange, crossrange), in 1/s and 1/(m s).
    ///
    /// For the power law, du/dz = α u/z and d²u/dz² = α(α − 1) u/z² below the top (0 above
    /// it, where the speed is held; at z_top itself the derivatives from above). `None` where
    /// the profile has no finite shear: a power law with 0 < α < 1 and u_ref > 0 at and below
    /// the ground, since its shear α u/z grows without bound as z → 0⁺ (the speed itself falls
    /// continuously to 0). A caller that needs the shear in the last metres above the ground
    /// must treat that layer as singular, not read the wind's 0 below the ground as still air.
    pub fn shear(&self, height_m: f64) -> Option<([f64; 2], [f64; 2])> {
        let (first, second, dir) = match *self {
            Wind::None | Wind::Constant { .. } => return Some(([0.0; 2], [0.0; 2])),
            Wind::Profile(ref p) => return Some((p.shear(height_m), [0.0; 2])),
            Wind::PowerLaw {
                reference_speed_m_s,
                exponent,
                towards,
                top_height_m,
                ..
            } => {
                if height_m <= 0.0 {
                    if exponent > 0.0 && exponent < 1.0 && reference_speed_m_s > 0.0 {
                        return None;
                    }
                    // α = 0 (uniform above the ground), α ≥ 1 or no wind: the limit from
                    // above is finite; the ground itself is below every caller's interest
                    (0.0, 0.0, towards)
                } else if height_m >= top_height_m {
                    (0.0, 0.0, towards)
                } else {
                    let u = self.velocity_m_s(height_m);
                    let speed = u[0].hypot(u[1]);
                    let first = exponent * speed / height_m;
                    (first, (exponent - 1.0) * first / height_m, towards)
                }
            }
        };
        Some((
            [first * dir[0], first * dir[1]],
            [second * dir[0], second * dir[1]],
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn no_wind_is_still_air() {
        let v = Wind::None.velocity_m_s(1000.0);
        assert!(v[0].abs() < 1e-300 && v[1].abs() < 1e-300);
    }

    #[test]
    fn constant_wind_resolves_into_downrange_and_crossrange() {
        let w = Wind::Constant {
            speed_m_s: 5.0,
            towards: towards(FRAC_PI_2),
        };
        for h in [0.0, 10.0, 6000.0] {
            let v = w.velocity_m_s(h);
            assert!(v[0].abs() < 1e-12 && (v[1] - 5.0).abs() < 1e-12);
        }
        let w = Wind::Constant {
            speed_m_s: 2.0,
            towards: towards(std::f64::consts::PI),
        };
        assert!((w.velocity_m_s(100.0)[0] + 2.0).abs() < 1e-12);
    }

    #[test]
    fn power_law_gives_reference_speed_at_reference_height_and_hellmann_scaling() {
        let w = Wind::power_law(6.0, 10.0, 1.0 / 7.0, 0.0, f64::INFINITY);
        assert!((w.velocity_m_s(10.0)[0] - 6.0).abs() < 1e-12);
        // u(z) = u_ref (z/z_ref)^α: 1280 m = 2^7 · 10 m gives twice the reference speed.
        assert!((w.velocity_m_s(1280.0)[0] - 12.0).abs() < 1e-12);
        for h in [0.0, -5.0] {
            let v = w.velocity_m_s(h);
            assert!(v[0].abs() < 1e-300 && v[1].abs() < 1e-300, "{v:?}");
        }
    }

    #[test]
    fn power_law_equals_the_powf_form_to_rounding() {
        // u_ref (z/z_ref)^α directly, for exponents and reference heights users set.
        for (u_ref, z_ref, alpha) in [(8.0, 10.0, 1.0 / 7.0), (5.0, 50.0, 0.1), (12.0, 3.0, 0.4)] {
            let w = Wind::power_law(u_ref, z_ref, alpha, 0.0, f64::INFINITY);
            for i in 0..20_000 {
                let z = 1e-3 * 1.001f64.powi(i); // 1 mm .. ~5e5 m
                let direct = u_ref * (z / z_ref).powf(alpha);
                let rel = (w.velocity_m_s(z)[0] - direct).abs() / direct;
                // ½ ulp on each logarithm (times α), an ulp on the exponential and on each
                // product, ×2 for the powf reference's own rounding: ≤ 3e-15 here
                let lns = z.ln().abs() + z_ref.ln().abs();
                let bound = f64::EPSILON * (4.0 + 2.0 * alpha * lns);
                assert!(rel <= bound, "z {z} m, z_ref {z_ref} m, α {alpha}: {rel:e}");
            }
        }
    }

    #[test]
    fn power_law_shear_matches_finite_differences_and_is_singular_at_the_ground() {
        let w = Wind::power_law(9.0, 10.0, 1.0 / 7.0, 1.2, 1000.0);
        for z in [0.5, 3.0, 19.5, 200.0, 999.0] {
            let (d1, d2) = w.shear(z).unwrap();
            // central differences of the velocity itself, step z/1000 (errors O(1e-6))
            let hstep = z * 1e-3;
            let (up, mid, dn) = (
                w.velocity_m_s(z + hstep),
                w.velocity_m_s(z),
                w.velocity_m_s(z - hstep),
            );
            for k in 0..2 {
                let fd1 = (up[k] - dn[k]) / (2.0 * hstep);
                let fd2 = (up[k] - 2.0 * mid[k] + dn[k]) / (hstep * hstep);
                assert!(
                    (d1[k] - fd1).abs() <= 1e-5 * d1[k].abs() + 1e-12,
                    "z {z}: {d1:?}"
                );
                assert!(
                    (d2[k] - fd2).abs() <= 1e-4 * d2[k].abs() + 1e-9,
                    "z {z}: {d2:?}"
                );
            }
        }
        // held above the top: no shear; the shear α u/z has no bound as z → 0⁺
        assert_eq!(w.shear(1500.0), Some(([0.0; 2], [0.0; 2])));
        assert!(w.shear(0.0).is_none() && w.shear(-3.0).is_none());
        // still air, a constant wind and a uniform (α = 0) profile have none anywhere
        let uniform = Wind::power_law(9.0, 10.0, 0.0, 0.0, f64::INFINITY);
        for wind in [
            Wind::None,
            Wind::Constant {
                speed_m_s: 4.0,
                towards: towards(0.3),
            },
            uniform,
        ] {
            for z in [-1.0, 0.0, 5.0] {
                assert_eq!(
                    wind.shear(z),
                    Some(([0.0; 2], [0.0; 2])),
                    "{wind:?} at {z} m"
                );
            }
        }
    }

    #[test]
    fn power_law_is_held_constant_above_its_top_height() {
        let w = Wind::power_law(6.0, 10.0, 1.0 / 7.0, 0.0, 1280.0);
        // below the top: the power law (2^7 · 10 m = 1280 m gives twice u_ref)
        assert!((w.velocity_m_s(10.0)[0] - 6.0).abs() < 1e-12);
        assert!((w.velocity_m_s(1280.0)[0] - 12.0).abs() < 1e-12);
        // above: u(z_top) at every height, continuous at the top
        for h in [1_280.000_001, 5000.0, 1e5] {
            assert!((w.velocity_m_s(h)[0] - 12.0).abs() < 1e-9, "at {h} m");
        }
    }
}
