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
        /// Direction the wind blows **towards**, measured from the downrange axis towards the
        /// crossrange axis, rad.
        direction_rad: f64,
    },
    /// u(z) = u_ref (z / z_ref)^α above the ground (0 at and below it).
    PowerLaw {
        /// Speed at the reference height, m/s.
        reference_speed_m_s: f64,
        /// Reference height above the ground, m.
        reference_height_m: f64,
        /// Hellmann exponent α (1/7 neutral, 0.1 open sea).
        exponent: f64,
        /// Direction the wind blows towards, from downrange towards crossrange, rad.
        direction_rad: f64,
    },
}

impl Wind {
    /// Wind velocity (downrange, crossrange) at `height_m` above the ground, m/s.
    pub fn velocity_m_s(&self, height_m: f64) -> [f64; 2] {
        let (speed, dir) = match *self {
            Wind::None => return [0.0, 0.0],
            Wind::Constant {
                speed_m_s,
                direction_rad,
            } => (speed_m_s, direction_rad),
            Wind::PowerLaw {
                reference_speed_m_s,
                reference_height_m,
                exponent,
                direction_rad,
            } => {
                if height_m <= 0.0 {
                    (0.0, direction_rad)
                } else {
                    (
                        reference_speed_m_s * (height_m / reference_height_m).powf(exponent),
                        direction_rad,
                    )
                }
            }
        };
        [speed * dir.cos(), speed * dir.sin()]
    }
}
