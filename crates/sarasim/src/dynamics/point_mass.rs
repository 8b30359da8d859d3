//! The platform's point-mass trajectory over the configured Earth: the coast's equations of
//! translation, and the trajectory the separation and the restrainer carry along with their
//! two-body motion; and [`Ballistic`], that trajectory with a torque-free pitch attitude (the
//! coast's model, behind the [`FlightDynamics`] seam).

use crate::atmosphere::Atmosphere;
use crate::dynamics::planar::{self, idx};
use crate::dynamics::{AirData, FlightDynamics, Kinematics, Loads};
use crate::environment::Environment;
use crate::gravity::{EarthShape, G0_M_S2};
use crate::state::{FlightState, wrap_angle};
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
    /// angle β0 above the horizontal at x0 makes β0 + (turn(x) − turn(x0)) at x: the horizon
    /// tips down under it as the body flies on.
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

/// The platform in flight above the atmosphere's forces (the coast): the [`PointMass`]
/// trajectory with drag, and a pitch attitude under no torque, state `[x, h, u, w, θ, ω]` (the
/// layout of [`planar::idx`]):
/// - d[x, h, u, w]/dt of [`PointMass::derivatives`], with the added loads' force per unit mass,
/// - dθ/dt = ω − u / r (0 on a flat Earth), dω/dt = M_y / J_p (0 without added loads: the
///   inertial pitch rate is constant).
///
/// The air data is that of the inertial velocity (no wind above the atmosphere); speeds are
/// formed with `hypot`.
#[derive(Clone, Copy, Debug)]
pub struct Ballistic<'a> {
    /// The translational point mass (atmosphere, gravity, Earth shape, C_D S / m).
    pub trajectory: PointMass<'a>,
    /// Mass, kg (for added loads).
    pub mass_kg: f64,
    /// Pitch moment of inertia, kg m² (for added loads).
    pub pitch_inertia_kg_m2: f64,
}

impl<'a> Ballistic<'a> {
    /// The platform's ballistic flight: C_D S / m from the platform and `drag_coefficient`.
    pub fn platform(
        environment: &'a Environment,
        platform: &Platform,
        drag_coefficient: f64,
    ) -> Self {
        Self {
            trajectory: PointMass::platform(environment, platform, drag_coefficient),
            mass_kg: platform.mass_kg,
            pitch_inertia_kg_m2: platform.pitch_inertia_kg_m2,
        }
    }

    /// Drag deceleration at `y`, m/s².
    pub fn drag_m_s2(&self, y: &[f64; planar::N]) -> f64 {
        self.trajectory
            .drag_m_s2(y[idx::H], y[idx::U].hypot(y[idx::W]))
    }
}

impl FlightDynamics<{ planar::N }> for Ballistic<'_> {
    fn derivatives(&self, y: &[f64; planar::N], loads: &Loads, dy: &mut [f64; planar::N]) {
        let extra = (
            loads.force_n[0] / self.mass_kg,
            loads.force_n[2] / self.mass_kg,
        );
        self.trajectory.derivatives(&y[..4], extra, &mut dy[..4]);
        dy[idx::THETA] = y[idx::OMEGA] + y[idx::U] * self.trajectory.curvature_1_m(y[idx::H]);
        dy[idx::OMEGA] = loads.moment_n_m[1] / self.pitch_inertia_kg_m2;
    }

    fn air_data(&self, y: &[f64; planar::N]) -> AirData {
        let h = y[idx::H];
        let atmosphere = &self.trajectory.environment.atmosphere;
        let v = y[idx::U].hypot(y[idx::W]);
        let gamma = y[idx::W].atan2(y[idx::U]);
        let density = atmosphere.density_kg_m3(h);
        let (_, a) = atmosphere.density_and_sound_speed(h);
        AirData {
            altitude_m: h,
            airspeed_m_s: v,
            flight_path_rad: gamma,
            alpha_rad: wrap_angle(y[idx::THETA] - gamma),
            beta_rad: 0.0,
            mach: if a > 0.0 && a.is_finite() { v / a } else { 0.0 },
            density_kg_m3: density,
            dynamic_pressure_pa: 0.5 * density * v * v,
            axial_load_g: self.trajectory.drag_m_s2(h, v) / G0_M_S2,
            lateral_load_g: 0.0,
            total_alpha_rad: wrap_angle(y[idx::THETA] - gamma).abs(),
            total_lateral_load_g: 0.0,
        }
    }

    fn air_data_and_derivatives(
        &self,
        y: &[f64; planar::N],
        loads: &Loads,
        dy: &mut [f64; planar::N],
    ) -> AirData {
        FlightDynamics::derivatives(self, y, loads, dy);
        self.air_data(y)
    }

    fn angle_of_attack_rate_rad_s(&self, y: &[f64; planar::N], dy: &[f64; planar::N]) -> f64 {
        let (u, w) = (y[idx::U], y[idx::W]);
        let v2 = u * u + w * w;
        let gamma_rate = if v2 > 0.0 {
            (u * dy[idx::W] - w * dy[idx::U]) / v2
        } else {
            0.0
        };
        dy[idx::THETA] - gamma_rate
    }

    fn altitude_m(&self, y: &[f64; planar::N]) -> f64 {
        y[idx::H]
    }

    fn climb_rate_m_s(&self, y: &[f64; planar::N]) -> f64 {
        y[idx::W]
    }

    fn kinematics(&self, y: &[f64; planar::N]) -> Kinematics {
        Kinematics {
            altitude_m: y[idx::H],
            downrange_m: y[idx::X],
            speed_m_s: y[idx::U].hypot(y[idx::W]),
            flight_path_rad: y[idx::W].atan2(y[idx::U]),
            pitch_rad: y[idx::THETA],
            pitch_rate_rad_s: y[idx::OMEGA],
            ..Kinematics::default()
        }
    }

    fn wind_m_s(&self, _y: &[f64; planar::N]) -> [f64; 2] {
        [0.0, 0.0]
    }

    fn state_of(&self, s: &FlightState) -> [f64; planar::N] {
        planar::to_state(s)
    }

    fn flight_state(
        &self,
        time_s: f64,
        y: &[f64; planar::N],
        template: &FlightState,
    ) -> FlightState {
        planar::from_state(time_s, y, template)
    }
}
