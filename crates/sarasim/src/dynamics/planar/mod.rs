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
//! - dθ/dt = ω + u / r            (the local horizontal turns nose-down at u/r as the platform
//!   moves downrange, so an inertially fixed axis rises against it)
//! - dω/dt = M / J_p
//!
//! Aerodynamic force from the air-relative velocity v_a = (u − w_x(h), w), speed V_a, flight
//! path γ_a = atan2(w, u − w_x), angle of attack α = θ − γ_a wrapped to (−π, π]:
//! F = q S (−C_A b̂ + C_N n̂), b̂ = (cos θ, sin θ), n̂ = (−sin θ, cos θ), q = ½ ρ V_a²,
//! M = q S l [C_m(α, M) + (C_mq + C_mα̇) ω l / V_a] (eqs 18-19, paper convention Ω = ω l/V;
//! the damping sum multiplies the inertial pitch rate ω, the usual lumping of the C_mq θ̇ and
//! C_mα̇ α̇ terms, which are equal on a straight path).
//!
//! In speed and path-angle form (flat Earth, no wind) these are
//! - m dV/dt = −C_D q S − m g sin γ                  (eq 13 with θ_paper = −γ)
//! - dγ/dt = C_L q S / (m V) − g cos γ / V           (eq 15 corrected: dθ_p/dt = +g cosθ_p / V)
//! - J d²θ/dt² = q S l [C_m + (C_mq + C_mα̇) θ̇ l / V] (eqs 14 and 18; eq 14 is second order)
//!
//! so with zero lift and the 1/r terms dropped they reduce to the paper's eqs 13-15 and 18 with
//! their typos corrected (`docs/references.md` §9), except that the paper writes eq 18 for α rather
//! than θ, i.e. drops γ̈ (exact on its straight path).
//!
//! Air data (density, Mach, dynamic pressure) is evaluated at every altitude; the aerodynamic
//! forces and moment act only below [`Aerodynamics::activation_altitude_m`].
//!
//! Extra loads (a parachute riser) are added through [`Loads`].

use crate::aero::{AeroCoefficients, Aerodynamics, Linear, PitchDamping, StaticModel};
use crate::atmosphere::Atmosphere;
use crate::dynamics::{AirData, FlightDynamics, Kinematics};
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

/// The loads a phase adds (riser tension): the planar model reads their pitch-plane
/// components, force x (downrange) and z (up) and the pitching moment (body y).
pub use crate::dynamics::Loads;

/// Everything derived from a state that outputs need: air data, angles, aero loads.
///
/// Air data (density, Mach, dynamic pressure) is filled at every altitude; forces, moment and
/// load factors are zero above the aerodynamic activation altitude.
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

/// What the right-hand side needs from the air: speed, density and the aerodynamic loads
/// (the fields of [`Diagnostics`] of the same names; forces are zero above the activation
/// altitude).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AirLoads {
    /// Air-relative speed, m/s.
    pub airspeed_m_s: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Axial aerodynamic force along −b̂ (towards the base), N.
    pub axial_force_n: f64,
    /// Normal aerodynamic force along n̂, N.
    pub normal_force_n: f64,
    /// Aerodynamic pitching moment about the CG (static + damping), N m.
    pub moment_n_m: f64,
}

impl From<&Diagnostics> for AirLoads {
    fn from(d: &Diagnostics) -> Self {
        Self {
            airspeed_m_s: d.airspeed_m_s,
            density_kg_m3: d.density_kg_m3,
            axial_force_n: d.axial_force_n,
            normal_force_n: d.normal_force_n,
            moment_n_m: d.aero_moment_n_m,
        }
    }
}

/// Aerodynamic force components and moment (see [`Diagnostics`]).
#[derive(Clone, Copy, Debug, Default)]
struct AeroLoads {
    axial_force_n: f64,
    normal_force_n: f64,
    moment_n_m: f64,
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

/// The linear law's coefficients (C_A = C_A0(M) cos α, C_N = C_Nα sin α, C_m = −C_mα sin α)
/// with sin α and cos α formed from (sin θ, cos θ) = `pitch_sin_cos` and the air-relative
/// velocity (u_a, w) of speed v > 0: sin α = sin θ cos γ − cos θ sin γ, cos α = cos θ cos γ +
/// sin θ sin γ with cos γ = u_a/v, sin γ = w/v (no atan2, no second sin_cos).
#[inline]
fn linear_coefficients(
    linear: &Linear,
    pitch_sin_cos: (f64, f64),
    ua: f64,
    wa: f64,
    v: f64,
    mach: f64,
) -> AeroCoefficients {
    linear_coefficients_with(
        linear,
        linear.axial_zero_alpha(mach),
        pitch_sin_cos,
        ua,
        wa,
        v,
    )
}

/// [`linear_coefficients`] with C_A0 = `axial_zero_alpha` given.
#[inline]
fn linear_coefficients_with(
    linear: &Linear,
    axial_zero_alpha: f64,
    pitch_sin_cos: (f64, f64),
    ua: f64,
    wa: f64,
    v: f64,
) -> AeroCoefficients {
    let (st, ct) = pitch_sin_cos;
    let (sin_gamma, cos_gamma) = (wa / v, ua / v);
    let sa = st * cos_gamma - ct * sin_gamma;
    let ca = ct * cos_gamma + st * sin_gamma;
    AeroCoefficients {
        axial: axial_zero_alpha * ca,
        normal: linear.normal_slope_per_rad * sa,
        moment: -linear.moment_slope_per_rad() * sa,
    }
}

/// C_A0 at airspeed `v` where the sound speed squared is `a2`, when that needs no Mach
/// number: the table is empty or has one row, or its first segment is flat (C_A0(M₀) =
/// C_A0(M₁) ≠ 0) and v² < M₁² a² (1 − 1e-9), so that the rounded Mach number v/a is surely
/// below M₁. Then [`Linear::axial_zero_alpha`] returns exactly this value (its interpolation
/// adds (C₁ − C₀)(M − M₀)/(M₁ − M₀) = 0 to C₀), so the caller may skip the square root of
/// `a2` and the division v/a. `None`: compute the Mach number.
#[inline]
fn mach_free_axial_zero_alpha(linear: &Linear, v: f64, a2: f64) -> Option<f64> {
    let t = &linear.axial_vs_mach;
    match t.len() {
        0 => Some(0.0),
        1 => Some(t[0].1),
        _ => {
            let ((m0, c0), (m1, c1)) = (t[0], t[1]);
            // exact equality on purpose: only then is the interpolation's increment 0
            let flat = c0.to_bits() == c1.to_bits() && c0 != 0.0 && m1 > m0;
            (flat && a2 > 0.0 && a2.is_finite() && v * v < m1 * m1 * a2 * (1.0 - 1e-9))
                .then_some(c0)
        }
    }
}

impl<'a> PlanarModel<'a> {
    /// dy/dt at y with the extra `loads`, from the diagnostics `d` at the same y
    /// ([`Self::diagnostics`]): the atmosphere and the aerodynamics are not evaluated again
    /// (the descent needs the diagnostics for its parachute forces).
    pub fn rates_from_diagnostics(
        &self,
        y: &[f64; N],
        d: &Diagnostics,
        loads: Loads,
        dy: &mut [f64; N],
    ) {
        let (st, ct) = y[idx::THETA].sin_cos();
        let aero = AeroLoads {
            axial_force_n: d.axial_force_n,
            normal_force_n: d.normal_force_n,
            moment_n_m: d.aero_moment_n_m,
        };
        self.rates(y, (st, ct), aero, loads, dy);
    }

    /// dy/dt from the aerodynamic loads `aero` and the extra `loads`, with
    /// (sin θ, cos θ) = `pitch_sin_cos`.
    #[inline]
    fn rates(
        &self,
        y: &[f64; N],
        pitch_sin_cos: (f64, f64),
        aero: AeroLoads,
        loads: Loads,
        dy: &mut [f64; N],
    ) {
        let (st, ct) = pitch_sin_cos;
        let fx = -aero.axial_force_n * ct - aero.normal_force_n * st + loads.force_n[0];
        let fz = -aero.axial_force_n * st + aero.normal_force_n * ct + loads.force_n[2];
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
        dy[idx::OMEGA] =
            (aero.moment_n_m + loads.moment_n_m[1]) / self.platform.pitch_inertia_kg_m2;
    }

    /// Wind velocity (downrange, crossrange) at altitude `altitude_m`, m/s.
    #[inline]
    pub fn wind_m_s(&self, altitude_m: f64) -> [f64; 2] {
        self.environment
            .wind
            .velocity_m_s(altitude_m - self.ground_altitude_m)
    }

    /// Air-relative speed, density and aerodynamic loads at state `y`, with
    /// (sin θ, cos θ) = `pitch_sin_cos`: what the right-hand side needs, without the angles.
    ///
    /// For the linear law (C_A = C_A0(M) cos α, C_N = C_Nα sin α, C_m = −C_mα sin α) with a
    /// pitch damping independent of α, sin α and cos α are formed from sin θ, cos θ and the
    /// air-relative velocity direction (sin α = sin θ cos γ − cos θ sin γ, cos γ = u_a/V,
    /// sin γ = w/V) instead of atan2 and a second sin_cos, and only the air data the forces
    /// need is computed: no Mach number (square root and division) either while the speed
    /// stays on a flat first segment of the C_A0(M) table. Any other model goes through
    /// [`Self::diagnostics`]. Both give the loads of [`Self::diagnostics`] bit for bit.
    /// `wind` is the wind at the state's altitude ([`Self::wind_m_s`]).
    #[inline]
    pub fn air_loads(&self, y: &[f64; N], pitch_sin_cos: (f64, f64), wind: [f64; 2]) -> AirLoads {
        let linear = match &self.aero.model {
            StaticModel::Linear(linear) if !matches!(self.aero.damping, PitchDamping::Table(_)) => {
                linear
            }
            _ => return AirLoads::from(&self.diagnostics(y)),
        };
        let (st, ct) = pitch_sin_cos;
        let h = y[idx::H];
        let ua = y[idx::U] - wind[0];
        let wa = y[idx::W];
        let v = (ua * ua + wa * wa).sqrt();
        let (rho, a2) = self
            .environment
            .atmosphere
            .density_and_sound_speed_squared(h);
        let mut out = AirLoads {
            airspeed_m_s: v,
            density_kg_m3: rho,
            ..AirLoads::default()
        };
        if h > self.aero.activation_altitude_m || v <= 0.0 {
            return out;
        }
        // The Mach number only when C_A0 needs it (the damping here is not a table, so it
        // does not): the descent stays on the table's flat subsonic segment.
        let (axial_zero_alpha, mach) = match mach_free_axial_zero_alpha(linear, v, a2) {
            Some(c) => (c, 0.0),
            None => {
                let a = a2.sqrt();
                let mach = if a > 0.0 && a.is_finite() { v / a } else { 0.0 };
                (linear.axial_zero_alpha(mach), mach)
            }
        };
        let q = 0.5 * rho * v * v;
        let c = linear_coefficients_with(linear, axial_zero_alpha, (st, ct), ua, wa, v);
        let s = self.platform.reference_area_m2;
        let l = self.platform.reference_length_m;
        let damping = self.aero.damping.value(0.0, mach) * y[idx::OMEGA] * l / v;
        out.axial_force_n = q * s * c.axial;
        out.normal_force_n = q * s * c.normal;
        out.moment_n_m = q * s * l * (c.moment + damping);
        out
    }

    /// dy/dt from the air loads `air` at y ([`Self::air_loads`]) plus the extra `loads`, with
    /// (sin θ, cos θ) = `pitch_sin_cos`.
    #[inline]
    pub fn rates_from_air_loads(
        &self,
        y: &[f64; N],
        pitch_sin_cos: (f64, f64),
        air: &AirLoads,
        loads: Loads,
        dy: &mut [f64; N],
    ) {
        let aero = AeroLoads {
            axial_force_n: air.axial_force_n,
            normal_force_n: air.normal_force_n,
            moment_n_m: air.moment_n_m,
        };
        self.rates(y, pitch_sin_cos, aero, loads, dy);
    }

    /// Air data, angles and aerodynamic loads at state `y`.
    pub fn diagnostics(&self, y: &[f64; N]) -> Diagnostics {
        self.diagnostics_given_pitch(y, y[idx::THETA].sin_cos())
    }

    /// [`Self::diagnostics`] with (sin θ, cos θ) = `pitch_sin_cos` given: for the linear law
    /// sin α and cos α then come from them and the air-relative velocity direction (as in
    /// [`Self::air_loads`]) instead of a second sin_cos. Equal to rounding.
    pub fn diagnostics_given_pitch(&self, y: &[f64; N], pitch_sin_cos: (f64, f64)) -> Diagnostics {
        let h = y[idx::H];
        let wind = self
            .environment
            .wind
            .velocity_m_s(h - self.ground_altitude_m);
        let ua = y[idx::U] - wind[0];
        let wa = y[idx::W];
        // a plain root: flight speeds are far from overflow, and hypot costs several times more
        let v = (ua * ua + wa * wa).sqrt();
        let gamma = wa.atan2(ua);
        let alpha = wrap_angle(y[idx::THETA] - gamma);
        let mut d = Diagnostics {
            airspeed_m_s: v,
            flight_path_rad: gamma,
            alpha_rad: alpha,
            ..Diagnostics::default()
        };
        let (rho, a) = self.environment.atmosphere.density_and_sound_speed(h);
        d.density_kg_m3 = rho;
        d.mach = if a > 0.0 && a.is_finite() { v / a } else { 0.0 };
        let q = 0.5 * rho * v * v;
        d.dynamic_pressure_pa = q;
        if h > self.aero.activation_altitude_m || v <= 0.0 {
            return d;
        }
        let c = match &self.aero.model {
            StaticModel::Linear(linear) => {
                linear_coefficients(linear, pitch_sin_cos, ua, wa, v, d.mach)
            }
            _ => self.aero.coefficients(alpha, d.mach),
        };
        let s = self.platform.reference_area_m2;
        let l = self.platform.reference_length_m;
        let damping = self.aero.damping.value(alpha, d.mach) * y[idx::OMEGA] * l / v;
        let weight = self.platform.mass_kg * G0_M_S2;
        d.axial_force_n = q * s * c.axial;
        d.normal_force_n = q * s * c.normal;
        d.aero_moment_n_m = q * s * l * (c.moment + damping);
        d.axial_load_g = d.axial_force_n / weight;
        d.lateral_load_g = d.normal_force_n / weight;
        d
    }

    /// Rate of change of the angle of attack, dα/dt = dθ/dt − dγ_a/dt, rad/s, at state `y`
    /// with derivatives `dy`. The wind gradient's part of
    /// dγ_a/dt is neglected (entry and stabilisation fly in still air).
    pub fn angle_of_attack_rate_rad_s(&self, y: &[f64; N], dy: &[f64; N]) -> f64 {
        let wind = self
            .environment
            .wind
            .velocity_m_s(y[idx::H] - self.ground_altitude_m);
        let ua = y[idx::U] - wind[0];
        let wa = y[idx::W];
        let v2 = ua * ua + wa * wa;
        let gamma_rate = if v2 > 0.0 {
            (ua * dy[idx::W] - wa * dy[idx::U]) / v2
        } else {
            0.0
        };
        dy[idx::THETA] - gamma_rate
    }
}

/// The planar state of a [`FlightState`] (downrange and altitude kept, velocity resolved into
/// horizontal and vertical components).
pub fn to_state(s: &FlightState) -> [f64; N] {
    let (sin_gamma, cos_gamma) = s.flight_path_angle_rad.sin_cos();
    [
        s.downrange_m,
        s.altitude_m,
        s.velocity_m_s * cos_gamma,
        s.velocity_m_s * sin_gamma,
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
        // a planar phase's end has no 3-D part (it read the pitch-plane projection)
        motion_3d: None,
        ..*template
    }
}

impl FlightDynamics<N> for PlanarModel<'_> {
    /// The aerodynamics, gravity and the added loads' pitch-plane components (force x and z,
    /// moment y), through the cheaper closed form of the linear law when it applies
    /// ([`PlanarModel::air_loads`]: equal to [`PlanarModel::rates_from_diagnostics`] to
    /// rounding, not bit for bit).
    fn derivatives(&self, y: &[f64; N], loads: &Loads, dy: &mut [f64; N]) {
        let sc = y[idx::THETA].sin_cos();
        let air = self.air_loads(y, sc, self.wind_m_s(y[idx::H]));
        self.rates_from_air_loads(y, sc, &air, *loads, dy);
    }

    fn air_data(&self, y: &[f64; N]) -> AirData {
        AirData::from_diagnostics(y[idx::H], &self.diagnostics(y))
    }

    fn air_data_and_derivatives(&self, y: &[f64; N], loads: &Loads, dy: &mut [f64; N]) -> AirData {
        let d = self.diagnostics(y);
        self.rates_from_diagnostics(y, &d, *loads, dy);
        AirData::from_diagnostics(y[idx::H], &d)
    }

    fn angle_of_attack_rate_rad_s(&self, y: &[f64; N], dy: &[f64; N]) -> f64 {
        PlanarModel::angle_of_attack_rate_rad_s(self, y, dy)
    }

    fn altitude_m(&self, y: &[f64; N]) -> f64 {
        y[idx::H]
    }

    fn climb_rate_m_s(&self, y: &[f64; N]) -> f64 {
        y[idx::W]
    }

    fn kinematics(&self, y: &[f64; N]) -> Kinematics {
        Kinematics {
            altitude_m: y[idx::H],
            downrange_m: y[idx::X],
            speed_m_s: (y[idx::U] * y[idx::U] + y[idx::W] * y[idx::W]).sqrt(),
            flight_path_rad: y[idx::W].atan2(y[idx::U]),
            pitch_rad: y[idx::THETA],
            pitch_rate_rad_s: y[idx::OMEGA],
            ..Kinematics::default()
        }
    }

    fn wind_m_s(&self, y: &[f64; N]) -> [f64; 2] {
        PlanarModel::wind_m_s(self, y[idx::H])
    }

    fn state_of(&self, s: &FlightState) -> [f64; N] {
        to_state(s)
    }

    fn flight_state(&self, time_s: f64, y: &[f64; N], template: &FlightState) -> FlightState {
        from_state(time_s, y, template)
    }
}

#[cfg(test)]
mod tests;
