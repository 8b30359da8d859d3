//! The platform's point-mass trajectory over the configured Earth: the coast's equations of
//! translation, and the trajectory the separation and the restrainer carry along with their
//! two-body motion.

use crate::atmosphere::Atmosphere;
use crate::environment::Environment;
use crate::gravity::EarthShape;
use crate::vehicle::Platform;

/// Point-mass translational dynamics over the configured Earth, state `[x, h, u, w]` (the first
/// four components of [`crate::dynamics::planar`]'s state).
#[derive(Clone, Copy, Debug)]
pub struct PointMass<'a> {
    /// Atmosphere, gravity, Earth shape.
    pub environment: &'a Environment,
    /// C_D S / m, m²/kg (0 for no drag).
    pub drag_area_per_mass_m2_kg: f64,
}

impl<'a> PointMass<'a> {
    /// The platform's point mass: C_D S / m from the platform and `drag_coefficient`.
    pub fn platform(
        environment: &'a Environment,
        platform: &Platform,
        drag_coefficient: f64,
    ) -> Self {
        Self {
            environment,
            drag_area_per_mass_m2_kg: drag_coefficient * platform.reference_area_m2
                / platform.mass_kg,
        }
    }

    /// Drag deceleration at altitude `h_m` and speed `v_m_s`, m/s².
    pub fn drag_m_s2(&self, h_m: f64, v_m_s: f64) -> f64 {
        if self.drag_area_per_mass_m2_kg == 0.0 {
            return 0.0;
        }
        0.5 * self.environment.atmosphere.density_kg_m3(h_m)
            * v_m_s
            * v_m_s
            * self.drag_area_per_mass_m2_kg
    }

    /// 1/r for the kinematic terms (0 on a flat Earth), 1/m.
    pub fn curvature_1_m(&self, h_m: f64) -> f64 {
        match self.environment.shape {
            EarthShape::Spherical => 1.0 / (self.environment.earth_radius_m + h_m),
            EarthShape::Flat => 0.0,
        }
    }

    /// Angle the local horizontal has turned (nose-down sense) at downrange `x_m`, rad:
    /// x / R_E on a sphere, 0 when flat. A direction fixed in inertial space that makes the
    /// angle β0 above the horizontal at x0 makes β0 − (turn(x) − turn(x0)) at x.
    pub fn horizon_turn_rad(&self, x_m: f64) -> f64 {
        match self.environment.shape {
            EarthShape::Spherical => x_m / self.environment.earth_radius_m,
            EarthShape::Flat => 0.0,
        }
    }

    /// Writes d[x, h, u, w]/dt into `dy[..4]` for the state `y[..4]`, with an extra force per
    /// unit mass `extra = (a_u, a_w)` in local horizontal/up components (spring or cord force
    /// on the platform), m/s².
    pub fn derivatives(&self, y: &[f64], extra: (f64, f64), dy: &mut [f64]) {
        let (h, u, w) = (y[1], y[2], y[3]);
        let v = u.hypot(w);
        let drag = self.drag_m_s2(h, v);
        let (du_d, dw_d) = if v > 0.0 {
            (-drag * u / v, -drag * w / v)
        } else {
            (0.0, 0.0)
        };
        let curv = self.curvature_1_m(h);
        let g = self.environment.gravity.accel_m_s2(h);
        dy[0] = match self.environment.shape {
            EarthShape::Spherical => u * self.environment.earth_radius_m * curv,
            EarthShape::Flat => u,
        };
        dy[1] = w;
        dy[2] = du_d + extra.0 - u * w * curv;
        dy[3] = dw_d + extra.1 - g + u * u * curv;
    }
}
