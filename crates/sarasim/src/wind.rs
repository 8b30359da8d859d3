//! Wind models: none, constant, or a power-law (Hellmann) profile u(z) = u_ref (z/z_ref)^α.

/// Horizontal wind.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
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
        /// Unit vector of the direction the wind blows towards (see `Constant`).
        towards: [f64; 2],
    },
}

/// The unit vector (cos ψ, sin ψ) of a direction ψ (rad) measured from downrange towards
/// crossrange: the `towards` field of [`Wind`], computed once instead of at every evaluation.
pub fn towards(direction_rad: f64) -> [f64; 2] {
    let (s, c) = direction_rad.sin_cos();
    [c, s]
}

impl Wind {
    /// Wind velocity (downrange, crossrange) at `height_m` above the ground, m/s.
    pub fn velocity_m_s(&self, height_m: f64) -> [f64; 2] {
        let (speed, dir) = match *self {
            Wind::None => return [0.0, 0.0],
            Wind::Constant { speed_m_s, towards } => (speed_m_s, towards),
            Wind::PowerLaw {
                reference_speed_m_s,
                reference_height_m,
                exponent,
                towards,
            } => {
                if height_m <= 0.0 {
                    (0.0, towards)
                } else {
                    (
                        reference_speed_m_s * (height_m / reference_height_m).powf(exponent),
                        towards,
                    )
                }
            }
        };
        [speed * dir[0], speed * dir[1]]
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
        let w = Wind::PowerLaw {
            reference_speed_m_s: 6.0,
            reference_height_m: 10.0,
            exponent: 1.0 / 7.0,
            towards: towards(0.0),
        };
        assert!((w.velocity_m_s(10.0)[0] - 6.0).abs() < 1e-12);
        // u(z) = u_ref (z/z_ref)^α: 1280 m = 2^7 · 10 m gives twice the reference speed.
        assert!((w.velocity_m_s(1280.0)[0] - 12.0).abs() < 1e-12);
        for h in [0.0, -5.0] {
            let v = w.velocity_m_s(h);
            assert!(v[0].abs() < 1e-300 && v[1].abs() < 1e-300, "{v:?}");
        }
    }
}
