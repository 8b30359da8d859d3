//! Mission requirements (the scenario's optional `[requirements]` table) and their evaluation
//! against a mission's results.

/// Limits a mission must respect. `None` means "not required".
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Requirements {
    /// Largest rotational microgravity level G_m = l_m ω²/g0 (eq 12) during the coast.
    pub max_g_m: Option<f64>,
    /// Largest lateral load factor G_l (eq 21), g.
    pub max_lateral_g: Option<f64>,
    /// Largest angle of attack (amplitude) at drag-chute deployment, rad.
    pub max_aoa_at_deployment_rad: Option<f64>,
    /// Largest splashdown speed, m/s.
    pub max_splashdown_speed_m_s: Option<f64>,
}

impl Requirements {
    /// True when no limit is set.
    pub fn is_empty(&self) -> bool {
        self.max_g_m.is_none()
            && self.max_lateral_g.is_none()
            && self.max_aoa_at_deployment_rad.is_none()
            && self.max_splashdown_speed_m_s.is_none()
    }
}
