//! Planar rigid-body flight dynamics in the atmosphere, shared by entry, stabilisation and
//! descent.
//!
//! State (local-horizontal frame over a non-rotating Earth, [`N`] = 6 components):
//! `[x_m, h_m, u_m_s, w_m_s, theta_rad, omega_rad_s]`: downrange arc length at sea level,
//! altitude, horizontal and vertical (up) velocity, pitch attitude of the nose axis above the
//! local horizontal, inertial pitch rate.
//!
//! Equations (spherical Earth, r = R_E + h; the flat-Earth case drops the 1/r terms):
//! - dx/dt = u R_E / r
//! - dh/dt = w
//! - du/dt = F_x/m − u w / r
//! - dw/dt = F_z/m − g(h) + u² / r
//! - dθ/dt = ω − u / r            (the local horizontal turns at u/r)
//! - dω/dt = M / J_p
//!
//! Aerodynamic force from the air-relative velocity v_a = (u − w_x(h), w), speed V_a, flight
//! path γ_a = atan2(w, u − w_x), angle of attack α = θ − γ_a wrapped to (−π, π]:
//! F = q S (−C_A b̂ + C_N n̂), b̂ = (cos θ, sin θ), n̂ = (−sin θ, cos θ), q = ½ ρ V_a²,
//! M = q S l [C_m(α, M) + (C_mq + C_mα̇) ω l / V_a] (eq 18-19, paper convention Ω = ω l/V).
//! These are the paper's eqs 13-15 and 18 with their typos corrected (eq 14 second order,
//! eq 15 dθ/dt = +g cosθ/V; `physics.md` §9): with lift and the 1/r terms dropped they reduce
//! to them exactly.
//!
//! Extra loads (a parachute riser) are added through [`Loads`].

use crate::aero::Aerodynamics;
use crate::atmosphere::Atmosphere;
use crate::environment::Environment;
use crate::gravity::{EarthShape, G0_M_S2};
use crate::state::{FlightState, wrap_angle};
use crate::vehicle::Platform;

/// Number of state components.
pub const N: usize = 6;

/// Index of each state component.
pub mod idx {
    /// Downrange, m.
    pub const X: usize = 0;
    /// Altitude, m.
    pub const H: usize = 1;
    /// Horizontal velocity, m/s.
    pub const U: usize = 2;
    /// Vertical velocity (up), m/s.
    pub const W: usize = 3;
    /// Pitch attitude above the local horizontal, rad.
    pub const THETA: usize = 4;
    /// Inertial pitch rate, rad/s.
    pub const OMEGA: usize = 5;
}

/// Additional force (local-horizontal frame, N) and pitching moment about the CG (N m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loads {
    /// Horizontal (downrange) force, N.
    pub force_x_n: f64,
    /// Vertical (up) force, N.
    pub force_z_n: f64,
    /// Pitching moment about the CG, positive nose-up, N m.
    pub moment_n_m: f64,
}

/// Everything derived from a state that outputs need: air data, angles, aero loads.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Diagnostics {
    /// Air-relative speed, m/s.
    pub airspeed_m_s: f64,
    /// Air-relative flight-path angle above the horizontal, rad.
    pub flight_path_rad: f64,
    /// Angle of attack, rad, in (−π, π].
    pub alpha_rad: f64,
    /// Mach number.
    pub mach: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Dynamic pressure, Pa.
    pub dynamic_pressure_pa: f64,
    /// Axial aerodynamic force along −b̂ (towards the base), N.
    pub axial_force_n: f64,
    /// Normal aerodynamic force along n̂, N.
    pub normal_force_n: f64,
    /// Aerodynamic pitching moment about the CG (static + damping), N m.
    pub aero_moment_n_m: f64,
    /// Axial load factor C_A q S / (m g0), positive decelerating.
    pub axial_load_g: f64,
    /// Lateral load factor G_l = C_N q S / (m g0) (eq 21).
    pub lateral_load_g: f64,
}

/// The planar rigid-body model of the platform in the atmosphere.
#[derive(Clone, Copy, Debug)]
pub struct PlanarModel<'a> {
    /// Atmosphere, gravity, shape, wind.
    pub environment: &'a Environment,
    /// Mass properties and reference geometry.
    pub platform: &'a Platform,
    /// Aerodynamics.
    pub aero: &'a Aerodynamics,
    /// Ground altitude (for the wind profile height), m.
    pub ground_altitude_m: f64,
}

impl<'a> PlanarModel<'a> {
    /// dy/dt at y with the extra `loads`, from diagnostics `d` the caller already computed at
    /// the same y with [`Self::diagnostics`]: the same result as [`Self::derivatives_with`]
    /// without evaluating the atmosphere and the aerodynamics a second time (the descent needs
    /// the diagnostics for its parachute forces; added for it, kept identical to
    /// `derivatives_with`, with the sign of the u/r term as fixed on the entry branch).
    pub fn derivatives_from(&self, y: &[f64; N], d: &Diagnostics, loads: Loads, dy: &mut [f64; N]) {
        let (st, ct) = y[idx::THETA].sin_cos();
        let fx = -d.axial_force_n * ct - d.normal_force_n * st + loads.force_x_n;
        let fz = -d.axial_force_n * st + d.normal_force_n * ct + loads.force_z_n;
        let m = self.platform.mass_kg;
        let h = y[idx::H];
        let g = self.environment.gravity.accel_m_s2(h);
        let (u, w) = (y[idx::U], y[idx::W]);
        let (x_rate, curv) = match self.environment.shape {
            EarthShape::Spherical => {
                let r = self.environment.earth_radius_m + h;
                (u * self.environment.earth_radius_m / r, 1.0 / r)
            }
            EarthShape::Flat => (u, 0.0),
        };
        dy[idx::X] = x_rate;
        dy[idx::H] = w;
        dy[idx::U] = fx / m - u * w * curv;
        dy[idx::W] = fz / m - g + u * u * curv;
        dy[idx::THETA] = y[idx::OMEGA] + u * curv;
        dy[idx::OMEGA] = (d.aero_moment_n_m + loads.moment_n_m) / self.platform.pitch_inertia_kg_m2;
    }

    /// Air data, angles and aerodynamic loads at state `y`.
    pub fn diagnostics(&self, y: &[f64; N]) -> Diagnostics {
        let h = y[idx::H];
        let wind = self
            .environment
            .wind
            .velocity_m_s(h - self.ground_altitude_m);
        let ua = y[idx::U] - wind[0];
        let wa = y[idx::W];
        let v = ua.hypot(wa);
        let gamma = wa.atan2(ua);
        let alpha = wrap_angle(y[idx::THETA] - gamma);
        let mut d = Diagnostics {
            airspeed_m_s: v,
            flight_path_rad: gamma,
            alpha_rad: alpha,
            ..Diagnostics::default()
        };
        if h > self.aero.activation_altitude_m || v <= 0.0 {
            return d;
        }
        let air = self.environment.atmosphere.at(h);
        let mach = if air.sound_speed_m_s > 0.0 {
            v / air.sound_speed_m_s
        } else {
            0.0
        };
        let q = 0.5 * air.density_kg_m3 * v * v;
        let c = self.aero.coefficients(alpha, mach);
        let s = self.platform.reference_area_m2;
        let l = self.platform.reference_length_m;
        let damping = self.aero.damping.value(alpha, mach) * y[idx::OMEGA] * l / v;
        let weight = self.platform.mass_kg * G0_M_S2;
        d.mach = mach;
        d.density_kg_m3 = air.density_kg_m3;
        d.dynamic_pressure_pa = q;
        d.axial_force_n = q * s * c.axial;
        d.normal_force_n = q * s * c.normal;
        d.aero_moment_n_m = q * s * l * (c.moment + damping);
        d.axial_load_g = d.axial_force_n / weight;
        d.lateral_load_g = d.normal_force_n / weight;
        d
    }

    /// dy/dt at (t, y) with the extra `loads` added.
    pub fn derivatives_with(&self, y: &[f64; N], loads: Loads, dy: &mut [f64; N]) {
        let d = self.diagnostics(y);
        let (st, ct) = y[idx::THETA].sin_cos();
        // F = −F_A b̂ + F_N n̂
        let fx = -d.axial_force_n * ct - d.normal_force_n * st + loads.force_x_n;
        let fz = -d.axial_force_n * st + d.normal_force_n * ct + loads.force_z_n;
        let m = self.platform.mass_kg;
        let h = y[idx::H];
        let g = self.environment.gravity.accel_m_s2(h);
        let (u, w) = (y[idx::U], y[idx::W]);
        let (x_rate, curv) = match self.environment.shape {
            EarthShape::Spherical => {
                let r = self.environment.earth_radius_m + h;
                (u * self.environment.earth_radius_m / r, 1.0 / r)
            }
            EarthShape::Flat => (u, 0.0),
        };
        dy[idx::X] = x_rate;
        dy[idx::H] = w;
        dy[idx::U] = fx / m - u * w * curv;
        dy[idx::W] = fz / m - g + u * u * curv;
        dy[idx::THETA] = y[idx::OMEGA] - u * curv;
        dy[idx::OMEGA] = (d.aero_moment_n_m + loads.moment_n_m) / self.platform.pitch_inertia_kg_m2;
    }

    /// dy/dt at (t, y), aerodynamics and gravity only.
    pub fn derivatives(&self, y: &[f64; N], dy: &mut [f64; N]) {
        self.derivatives_with(y, Loads::default(), dy);
    }
}

/// The planar state of a [`FlightState`] (downrange and altitude kept, velocity resolved into
/// horizontal and vertical components).
pub fn to_state(s: &FlightState) -> [f64; N] {
    let (sg, cg) = s.flight_path_angle_rad.sin_cos();
    [
        s.downrange_m,
        s.altitude_m,
        s.velocity_m_s * cg,
        s.velocity_m_s * sg,
        s.pitch_rad,
        s.pitch_rate_rad_s,
    ]
}

/// Writes the planar state `y` at mission time `time_s` back into a [`FlightState`], keeping
/// the fields the planar model does not carry (crossrange, booster) from `template`.
pub fn from_state(time_s: f64, y: &[f64; N], template: &FlightState) -> FlightState {
    FlightState {
        time_s,
        altitude_m: y[idx::H],
        downrange_m: y[idx::X],
        velocity_m_s: y[idx::U].hypot(y[idx::W]),
        flight_path_angle_rad: y[idx::W].atan2(y[idx::U]),
        pitch_rad: y[idx::THETA],
        pitch_rate_rad_s: y[idx::OMEGA],
        ..*template
    }
}
