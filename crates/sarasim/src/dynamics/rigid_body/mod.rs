//! The platform as a rigid body in three dimensions: position, velocity, attitude quaternion
//! and body rates ([`N`] = 13 state components), over the configured Earth.
//!
//! # Frames
//!
//! - **Inertial frame I** (over the spherical Earth): origin at the Earth's centre, not
//!   rotating. Its X axis points up through the mission's start point (downrange 0,
//!   crossrange 0), Y downrange there, Z = X × Y along the crossrange direction, so the planar
//!   model's trajectory plane is the X-Y plane. Over the flat Earth (the paper's eqs 13-15)
//!   I has its origin on the surface below the start point, x downrange, y crossrange, z up.
//! - **Local-horizontal frame** at a position: û up (r/|r|), d̂ downrange (the horizontal
//!   direction of increasing downrange angle λ = atan2(Y, X), (−sin λ, cos λ, 0)), ĉ = û × d̂
//!   crossrange; (d̂, ĉ, û) is right-handed. Downrange is R_E λ, crossrange R_E φ with
//!   φ = atan2(Z, √(X² + Y²)), the altitude |r| − R_E. [`Loads`] forces are in this frame.
//! - **Body frame B**: origin at the CG, x along the symmetry axis towards the nose, y and z
//!   completing a right-handed set such that a positive rotation about y raises the nose:
//!   in the planar attitude (the nose in the d̂-û plane at pitch θ) y_B = −ĉ and
//!   z_B = sin θ d̂ − cos θ û (z points "down" in level flight, as in aircraft axes).
//!
//! The attitude is the unit quaternion q (Hamilton, scalar first, [`Quaternion`]) of the
//! rotation from body to inertial axes: v_I = R(q) v_B. The body rate ω_B = (p, q, r) is the
//! angular velocity of B relative to I in body components (p the roll rate about the axis).
//!
//! Over the rotating Earth ([`crate::environment::RotatingEarth`], `environment.earth =
//! "wgs84_rotating"`) the frame I above is fixed to the Earth (the frame M, X through the site
//! on the ellipsoid, Y along its heading) and the state is Earth-relative: r and v in M, q the
//! attitude body → M, ω_B still the body's inertial rate. The right-hand side stays autonomous
//! (no rotation angle ω_E t is needed) and the air mass is at rest in the frame. The local
//! frame's û is the ellipsoid's normal and the altitude the geodetic height (Bowring,
//! [`crate::geodesy::Ellipsoid::latitude_height`]); d̂ is the spherical d̂ made horizontal.
//! The equations below gain the frame's terms, with Ω = ω_E k̂ (k̂ the pole in M):
//! - dv/dt = (R(q) F_B + F_loads)/m + g_J2(r) − 2 Ω × v − Ω × (Ω × r)
//! - dq/dt = ½ q ⊗ (0, ω_B − R(q)ᵀ Ω)
//!
//! g_J2 the point mass and J2 ([`crate::gravity::j2_acceleration_m_s2`]); Euler's equations
//! are unchanged. The air turns with M, so what the air sees of the rotation, the
//! aerodynamic damping's (q, r) and the descent's riser attachment velocity ω × r, is the
//! rate relative to M, ω_B − R(q)ᵀ Ω ([`RigidBodyModel::air_relative_rate_rad_s`]).
//!
//! # Equations
//!
//! State `[r (3), v (3), q (4), ω_B (3)]`, see [`idx`]:
//! - dr/dt = v
//! - dv/dt = (R(q) F_B + F_loads)/m − g(h) û          (g from [`crate::gravity::Gravity`])
//! - dq/dt = ½ q ⊗ (0, ω_B)
//! - I dω_B/dt = M_B − ω_B × (I ω_B)                  (Euler's equations, full tensor)
//!
//! Aerodynamics, axisymmetric in the total angle of attack α_t and the aerodynamic roll angle
//! φ_a: from the air-relative velocity in body axes (u, v, w) = R(q)ᵀ (v − wind), of speed V,
//! α_t = atan2(√(v² + w²), u) ∈ [0, π] and (sin φ_a, cos φ_a) = (v, w)/√(v² + w²). The
//! planar coefficients C_A, C_N, C_m (odd models in α read at α = α_t ≥ 0) give, with
//! q̄ = ½ ρ V², reference area S and length l,
//! - F_B = q̄ S (−C_A, −C_N sin φ_a, −C_N cos φ_a)   (the normal force in the plane of α_t)
//! - M_B = q̄ S l (0, C_m cos φ_a, −C_m sin φ_a) + q̄ S l (C_mq + C_mα̇) (l/V) (0, q, r)
//!
//! the damping acting on both transverse rates with the one coefficient of an axisymmetric
//! body, in the paper's rate convention (eq 19). No roll moment is modelled for a CG on the
//! axis. With the CG off it by `Platform::cg_offset_m` = (y_c, z_c) the force still acts on
//! the axis (C_m is the moment about the axis point at the CG's station), so M_B gains
//! r × F_B with r = (0, −y_c, −z_c) ([`offset_moment`]): the axial force pitches and yaws
//! the body (trim where C_m(α_t) l = −z_c C_A(α_t) for an offset along z) and the normal
//! force rolls it. The inertia tensor is the one given, about the CG. In the planar
//! attitude (v = 0, p = r = 0) these are the planar model's force and moment exactly
//! (α = atan2(w, u); for α < 0, φ_a = π and the odd C_N, C_m change sign), which the tests pin.
//! Aerodynamic forces act below [`Aerodynamics::activation_altitude_m`], as in the planar
//! model.
//!
//! # The quaternion's norm
//!
//! The exact flow of dq/dt = ½ q ⊗ (0, ω) keeps |q| (the equation is linear in q), so the
//! norm drifts only by the integrator's error; and every reading of the attitude (the
//! rotation matrix, the outputs) uses q/|q|, so that drift never enters the physics: scaling
//! q scales dq/dt and changes nothing else ([`RigidBodyModel::derivatives_with`]). The
//! drift is measured in `tests/rigid_body.rs`: below rtol × ∫|ω| dt (7.5e-7 after 2000 rad
//! of tumbling at the phases' default rtol of 1e-9); [`normalize_attitude`] renormalises a
//! state where a phase hands it over.
//!
//! Nothing here allocates.

pub mod ballistic;
pub mod math;

pub use math::{InertiaError, InertiaTensor, Mat3, Quaternion, Vec3};

use crate::aero::Aerodynamics;
use crate::atmosphere::Atmosphere;
use crate::dynamics::{AirData, FlightDynamics, Kinematics, Loads, Oscillation};
use crate::environment::{Environment, RotatingEarth};
use crate::gravity::{EarthShape, G0_M_S2, j2_acceleration_m_s2};
use crate::state::{FlightState, Motion3d};
use crate::vehicle::Platform;
use math::{add, cross, dot, mat_t_vec, mat_vec, norm, scale, sub};

/// Number of state components.
pub const N: usize = 13;

/// Index of each state component.
pub mod idx {
    /// Position, m (3 components, inertial axes).
    pub const POSITION: usize = 0;
    /// Velocity, m/s (3 components, inertial axes).
    pub const VELOCITY: usize = 3;
    /// Attitude quaternion body → inertial, scalar first (4 components).
    pub const QUATERNION: usize = 6;
    /// Body rate ω_B = (p, q, r), rad/s (3 components, body axes).
    pub const RATE: usize = 10;
}

/// The position, velocity, attitude and body rate of a state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidState {
    /// Position, m, inertial axes.
    pub position_m: Vec3,
    /// Velocity, m/s, inertial axes.
    pub velocity_m_s: Vec3,
    /// Attitude body → inertial (as stored: not renormalised).
    pub attitude: Quaternion,
    /// Body rate, rad/s, body axes.
    pub rate_rad_s: Vec3,
}

impl RigidState {
    /// The parts of the state vector `y`.
    #[inline]
    pub fn of(y: &[f64; N]) -> Self {
        Self {
            position_m: [y[0], y[1], y[2]],
            velocity_m_s: [y[3], y[4], y[5]],
            attitude: Quaternion::from_array([y[6], y[7], y[8], y[9]]),
            rate_rad_s: [y[10], y[11], y[12]],
        }
    }

    /// The state vector.
    pub fn to_array(&self) -> [f64; N] {
        let ([r0, r1, r2], [v0, v1, v2]) = (self.position_m, self.velocity_m_s);
        let [q0, q1, q2, q3] = self.attitude.to_array();
        let [w0, w1, w2] = self.rate_rad_s;
        [r0, r1, r2, v0, v1, v2, q0, q1, q2, q3, w0, w1, w2]
    }
}

/// The platform's inertia tensor about the CG: moments (I_xx, I_yy, I_zz) = (roll, pitch,
/// pitch) (an axisymmetric body's transverse moments are equal) and its products of inertia.
pub fn platform_inertia(platform: &Platform) -> Result<InertiaTensor, InertiaError> {
    let (roll, pitch) = (platform.roll_inertia_kg_m2, platform.pitch_inertia_kg_m2);
    InertiaTensor::new([roll, pitch, pitch], platform.inertia_products_kg_m2)
}

/// The rotation local-horizontal → inertial at `frame`: its columns are d̂, ĉ, û.
fn local_to_inertial(frame: &LocalFrame) -> Quaternion {
    let (d, c, u) = (frame.downrange, frame.crossrange, frame.up);
    Quaternion::from_rotation_matrix(&[[d[0], c[0], u[0]], [d[1], c[1], u[1]], [d[2], c[2], u[2]]])
}

/// `y` with its quaternion divided by its norm.
pub fn normalize_attitude(y: &mut [f64; N]) {
    let q = Quaternion::from_array([y[6], y[7], y[8], y[9]]).normalized();
    y[6..10].copy_from_slice(&q.to_array());
}

/// The moment about the CG of a force `force_body_n` (body axes, N) acting on the symmetry
/// axis at the CG's station, when the CG sits `cg_offset_m` = (y_c, z_c) off the axis: the
/// arm is r = (0, −y_c, −z_c), M = r × F = (z_c F_y − y_c F_z, −z_c F_x, y_c F_x), N m.
#[inline]
pub fn offset_moment(cg_offset_m: [f64; 2], force_body_n: Vec3) -> Vec3 {
    let [oy, oz] = cg_offset_m;
    cross([0.0, -oy, -oz], force_body_n)
}

/// The local-horizontal frame at a position (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalFrame {
    /// Up, unit vector in inertial axes.
    pub up: Vec3,
    /// Downrange, unit vector in inertial axes.
    pub downrange: Vec3,
    /// Crossrange, unit vector in inertial axes.
    pub crossrange: Vec3,
    /// Altitude above the surface, m.
    pub altitude_m: f64,
}

/// The aerodynamic state of the body: air data, angles, forces and moment.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AeroState {
    /// Air-relative velocity in body axes (u, v, w), m/s.
    pub air_velocity_body_m_s: Vec3,
    /// Airspeed V, m/s.
    pub airspeed_m_s: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure q̄ = ½ ρ V², Pa.
    pub dynamic_pressure_pa: f64,
    /// Total angle of attack α_t = atan2(√(v² + w²), u), rad in [0, π].
    pub total_alpha_rad: f64,
    /// Whether aerodynamic forces act (below the activation altitude, V > 0).
    pub aero_active: bool,
    /// Axial force coefficient C_A(α_t, M).
    pub axial_coefficient: f64,
    /// Normal force coefficient C_N(α_t, M), in the plane of α_t.
    pub normal_coefficient: f64,
    /// Aerodynamic force in body axes, N (zero above the activation altitude).
    pub force_body_n: Vec3,
    /// Aerodynamic moment about the CG in body axes, N m (static + damping).
    pub moment_body_n_m: Vec3,
}

impl AeroState {
    /// Aerodynamic roll angle φ_a = atan2(v, w) of the body-axis air velocity, rad in
    /// (−π, π] (0 with no crossflow). Computed on demand: the right-hand side needs only its
    /// sine and cosine, (v, w)/√(v² + w²).
    pub fn aero_roll_rad(&self) -> f64 {
        let vb = self.air_velocity_body_m_s;
        vb[1].atan2(vb[2])
    }
}

/// The rigid-body model of the platform: mass and reference geometry from the platform, the
/// full inertia tensor, aerodynamics and the environment.
#[derive(Clone, Copy, Debug)]
pub struct RigidBodyModel<'a> {
    /// Atmosphere, gravity, shape, wind.
    pub environment: &'a Environment,
    /// Mass and reference geometry (its pitch inertia is not read: the tensor is).
    pub platform: &'a Platform,
    /// Aerodynamics.
    pub aero: &'a Aerodynamics,
    /// Inertia tensor about the CG in body axes.
    pub inertia: InertiaTensor,
    /// Ground altitude (for the wind profile height), m.
    pub ground_altitude_m: f64,
}

impl<'a> RigidBodyModel<'a> {
    /// The local-horizontal frame and altitude at the inertial position `r`.
    #[inline]
    pub fn local_frame(&self, r: Vec3) -> LocalFrame {
        if let Some(earth) = &self.environment.rotating {
            return rotating_local_frame(earth, r);
        }
        match self.environment.shape {
            EarthShape::Flat => LocalFrame {
                up: [0.0, 0.0, 1.0],
                downrange: [1.0, 0.0, 0.0],
                crossrange: [0.0, 1.0, 0.0],
                altitude_m: r[2],
            },
            EarthShape::Spherical => {
                let radius = norm(r);
                let up = scale(r, 1.0 / radius);
                // √ of the sum of squares, not hypot: no overflow is possible at planetary
                // radii, and hypot's care costs 6 % of a six_dof flight
                let rho = (r[0] * r[0] + r[1] * r[1]).sqrt();
                let downrange = if rho > 0.0 {
                    [-r[1] / rho, r[0] / rho, 0.0]
                } else {
                    [0.0, 1.0, 0.0]
                };
                LocalFrame {
                    up,
                    downrange,
                    crossrange: cross(up, downrange),
                    altitude_m: radius - self.environment.earth_radius_m,
                }
            }
        }
    }

    /// Downrange and crossrange distances along the surface at the inertial position `r`, m.
    pub fn surface_position_m(&self, r: Vec3) -> (f64, f64) {
        match self.environment.shape {
            EarthShape::Flat if self.environment.rotating.is_none() => (r[0], r[1]),
            EarthShape::Flat | EarthShape::Spherical => {
                let re = self.environment.earth_radius_m;
                (re * r[1].atan2(r[0]), re * r[2].atan2(r[0].hypot(r[1])))
            }
        }
    }

    /// The wind at the local frame `frame`, inertial axes, m/s.
    #[inline]
    fn wind_inertial(&self, frame: &LocalFrame) -> Vec3 {
        let [wd, wc] = self.wind_at(frame.altitude_m);
        if wd == 0.0 && wc == 0.0 {
            return [0.0; 3];
        }
        add(scale(frame.downrange, wd), scale(frame.crossrange, wc))
    }

    /// Wind (downrange, crossrange) at altitude `altitude_m`, m/s.
    #[inline]
    fn wind_at(&self, altitude_m: f64) -> [f64; 2] {
        self.environment
            .wind
            .velocity_m_s(altitude_m - self.ground_altitude_m)
    }

    /// Air data, angles and the aerodynamic force and moment at `y` whose rotation matrix is
    /// `r` (from the normalised quaternion) and local frame `frame`.
    pub fn aero_state(&self, y: &[f64; N], r: &Mat3, frame: &LocalFrame) -> AeroState {
        let s = RigidState::of(y);
        let v_air = sub(s.velocity_m_s, self.wind_inertial(frame));
        let vb = mat_t_vec(r, v_air);
        let v = norm(vb);
        let h = frame.altitude_m;
        let (rho, a) = self.environment.atmosphere.density_and_sound_speed(h);
        let mach = if a > 0.0 && a.is_finite() { v / a } else { 0.0 };
        let q = 0.5 * rho * v * v;
        let cross_flow = (vb[1] * vb[1] + vb[2] * vb[2]).sqrt();
        let mut out = AeroState {
            air_velocity_body_m_s: vb,
            airspeed_m_s: v,
            density_kg_m3: rho,
            mach,
            dynamic_pressure_pa: q,
            total_alpha_rad: cross_flow.atan2(vb[0]),
            ..AeroState::default()
        };
        if h > self.aero.activation_altitude_m || v <= 0.0 {
            return out;
        }
        let c = self.aero.coefficients(out.total_alpha_rad, mach);
        let (sin_roll, cos_roll) = if cross_flow > 0.0 {
            (vb[1] / cross_flow, vb[2] / cross_flow)
        } else {
            (0.0, 1.0)
        };
        let area = self.platform.reference_area_m2;
        let l = self.platform.reference_length_m;
        let damping = self.aero.damping.value(out.total_alpha_rad, mach) * l / v;
        let qs = q * area;
        out.aero_active = true;
        out.axial_coefficient = c.axial;
        out.normal_coefficient = c.normal;
        out.force_body_n = [
            -qs * c.axial,
            -qs * c.normal * sin_roll,
            -qs * c.normal * cos_roll,
        ];
        let qsl = qs * l;
        let w = self.air_relative_rate_rad_s(s.rate_rad_s, r);
        out.moment_body_n_m = [
            0.0,
            qsl * (c.moment * cos_roll + damping * w[1]),
            qsl * (-c.moment * sin_roll + damping * w[2]),
        ];
        let offset = self.platform.cg_offset_m;
        if offset[0] != 0.0 || offset[1] != 0.0 {
            let arm = offset_moment(offset, out.force_body_n);
            out.moment_body_n_m = add(out.moment_body_n_m, arm);
        }
        out
    }

    /// The body's rate relative to the air, rad/s, body axes, of the body rate `rate_rad_s`
    /// at the attitude whose rotation matrix is `rotation`: over the rotating Earth the air
    /// turns with the frame M, so ω_B − R(q)ᵀ Ω; otherwise ω_B itself.
    #[inline]
    pub fn air_relative_rate_rad_s(&self, rate_rad_s: Vec3, rotation: &Mat3) -> Vec3 {
        match &self.environment.rotating {
            Some(earth) => sub(rate_rad_s, mat_t_vec(rotation, earth.omega)),
            None => rate_rad_s,
        }
    }

    /// The aerodynamic state at `y`.
    pub fn aero_state_at(&self, y: &[f64; N]) -> AeroState {
        let s = RigidState::of(y);
        let rotation = s.attitude.normalized().rotation_matrix();
        self.aero_state(y, &rotation, &self.local_frame(s.position_m))
    }

    /// dy/dt at `y` with the added `loads`, and the aerodynamic state it used.
    ///
    /// The attitude is read from q/|q|; dq/dt = ½ q ⊗ (0, ω) uses q as stored (so that the
    /// exact flow keeps its norm).
    pub fn derivatives_with(&self, y: &[f64; N], loads: &Loads, dy: &mut [f64; N]) -> AeroState {
        self.evaluate(y, loads, dy).aero
    }

    /// [`Self::derivatives_with`], also returning the rotation matrix and the local frame.
    #[inline]
    fn evaluate(&self, y: &[f64; N], loads: &Loads, dy: &mut [f64; N]) -> Evaluation {
        let s = RigidState::of(y);
        let rotation = s.attitude.normalized().rotation_matrix();
        let frame = self.local_frame(s.position_m);
        let aero = self.aero_state(y, &rotation, &frame);
        let [fd, fc, fu] = loads.force_n;
        let f_loads = add(
            add(scale(frame.downrange, fd), scale(frame.crossrange, fc)),
            scale(frame.up, fu),
        );
        let f = add(mat_vec(&rotation, aero.force_body_n), f_loads);
        let moment = add(aero.moment_body_n_m, loads.moment_n_m);
        self.rates(&s, &frame, f, moment, Some(&rotation), dy);
        Evaluation {
            aero,
            rotation,
            frame,
        }
    }

    /// dy/dt at `y` under the force `force_inertial_n` (inertial axes, N) and the moment
    /// `moment_body_n_m` (body axes, about the CG, N m) besides gravity, without the model's
    /// aerodynamics: the equations of the module doc with F = `force_inertial_n`. A force law
    /// other than the aerodynamics of the entry (the coast's drag,
    /// [`ballistic::BallisticRigidBody`]) flies the same rigid body through it.
    pub fn derivatives_under(
        &self,
        y: &[f64; N],
        force_inertial_n: Vec3,
        moment_body_n_m: Vec3,
        dy: &mut [f64; N],
    ) {
        let s = RigidState::of(y);
        if let Some(earth) = &self.environment.rotating {
            // the rotating Earth's rates read no local frame
            return self.rotating_rates(earth, &s, force_inertial_n, moment_body_n_m, None, dy);
        }
        let frame = self.local_frame(s.position_m);
        self.rates(&s, &frame, force_inertial_n, moment_body_n_m, None, dy);
    }

    /// dy/dt of the state `s` at the local frame `frame` under the force `f` (inertial axes,
    /// besides gravity) and the body moment `moment`; `rotation` is R(q/|q|) when the caller
    /// has it (the rotating Earth's terms need it).
    #[inline]
    fn rates(
        &self,
        s: &RigidState,
        frame: &LocalFrame,
        f: Vec3,
        moment: Vec3,
        rotation: Option<&Mat3>,
        dy: &mut [f64; N],
    ) {
        if let Some(earth) = &self.environment.rotating {
            return self.rotating_rates(earth, s, f, moment, rotation, dy);
        }
        let m = self.platform.mass_kg;
        let g = self.environment.gravity.accel_m_s2(frame.altitude_m);
        let a = sub(scale(f, 1.0 / m), scale(frame.up, g));
        let q_dot = s.attitude.derivative(s.rate_rad_s).to_array();
        let w_dot = self.inertia.angular_acceleration(s.rate_rad_s, moment);
        dy[0..3].copy_from_slice(&s.velocity_m_s);
        dy[3..6].copy_from_slice(&a);
        dy[6..10].copy_from_slice(&q_dot);
        dy[10..13].copy_from_slice(&w_dot);
    }

    /// Over the rotating Earth, the acceleration of the CG that the fields give besides the
    /// applied forces, in the Earth-fixed frame M, m/s²: g_J2(r) − 2 Ω × v − Ω × (Ω × r), the
    /// terms of the equations of motion there (module doc, "The rotating Earth"); `None` over the
    /// non-rotating Earth, where it is −g(h) û.
    pub fn rotating_field_m_s2(&self, s: &RigidState) -> Option<Vec3> {
        let earth = self.environment.rotating.as_ref()?;
        let (r, v, omega) = (s.position_m, s.velocity_m_s, earth.omega);
        let g = j2_acceleration_m_s2(r, earth.pole, earth.gm_m3_s2, earth.ellipsoid.a_m, earth.j2);
        let coriolis = scale(cross(omega, v), -2.0);
        let centrifugal = scale(cross(omega, cross(omega, r)), -1.0);
        Some(add(g, add(coriolis, centrifugal)))
    }

    /// [`Self::rates`] over the rotating Earth, the state in the Earth-fixed frame M (module
    /// doc, "The rotating Earth").
    #[inline]
    fn rotating_rates(
        &self,
        earth: &RotatingEarth,
        s: &RigidState,
        f: Vec3,
        moment: Vec3,
        rotation: Option<&Mat3>,
        dy: &mut [f64; N],
    ) {
        let m = self.platform.mass_kg;
        let (r, v, omega) = (s.position_m, s.velocity_m_s, earth.omega);
        let g = j2_acceleration_m_s2(r, earth.pole, earth.gm_m3_s2, earth.ellipsoid.a_m, earth.j2);
        let coriolis = scale(cross(omega, v), -2.0);
        let centrifugal = scale(cross(omega, cross(omega, r)), -1.0);
        let a = add(add(scale(f, 1.0 / m), g), add(coriolis, centrifugal));
        // the body's rate relative to M: ω_B − R(q)ᵀ Ω
        let omega_body = match rotation {
            Some(rotation) => mat_t_vec(rotation, omega),
            None => mat_t_vec(&s.attitude.normalized().rotation_matrix(), omega),
        };
        let q_dot = s
            .attitude
            .derivative(sub(s.rate_rad_s, omega_body))
            .to_array();
        let w_dot = self.inertia.angular_acceleration(s.rate_rad_s, moment);
        dy[0..3].copy_from_slice(&v);
        dy[3..6].copy_from_slice(&a);
        dy[6..10].copy_from_slice(&q_dot);
        dy[10..13].copy_from_slice(&w_dot);
    }

    /// The angular momentum about the CG in inertial axes, H = R(q) I ω_B, kg m²/s.
    pub fn angular_momentum_inertial(&self, y: &[f64; N]) -> Vec3 {
        let s = RigidState::of(y);
        mat_vec(
            &s.attitude.normalized().rotation_matrix(),
            self.inertia.apply(s.rate_rad_s),
        )
    }

    /// The rotational kinetic energy ½ ω_Bᵀ I ω_B, J.
    pub fn rotational_energy_j(&self, y: &[f64; N]) -> f64 {
        let w = RigidState::of(y).rate_rad_s;
        0.5 * dot(w, self.inertia.apply(w))
    }

    /// The symmetry (body x) axis in inertial axes.
    pub fn axis_inertial(&self, y: &[f64; N]) -> Vec3 {
        let r = RigidState::of(y).attitude.normalized().rotation_matrix();
        [r[0][0], r[1][0], r[2][0]]
    }

    /// Pitch of the nose above the local horizontal, measured in the vertical downrange plane
    /// (atan2 of its up and downrange components), rad in (−π, π]: the planar model's pitch
    /// (wrapped) in the planar attitude.
    fn pitch_in_plane_rad(x_b: Vec3, frame: &LocalFrame) -> f64 {
        dot(x_b, frame.up).atan2(dot(x_b, frame.downrange))
    }

    /// [`FlightDynamics::angle_of_attack_rate_rad_s`] of the state `s` with R(q/|q|) = `r`
    /// at the local frame `frame`.
    fn alpha_rate_at(&self, s: &RigidState, r: &Mat3, frame: &LocalFrame, dy: &[f64; N]) -> f64 {
        let vb = mat_t_vec(r, sub(s.velocity_m_s, self.wind_inertial(frame)));
        let a = [dy[3], dy[4], dy[5]];
        let vb_dot = sub(mat_t_vec(r, a), cross(s.rate_rad_s, vb));
        let den = vb[0] * vb[0] + vb[2] * vb[2];
        if den > 0.0 {
            (vb[0] * vb_dot[2] - vb[2] * vb_dot[0]) / den
        } else {
            0.0
        }
    }

    /// [`FlightDynamics::oscillation`] of the state `s` with R(q/|q|) = `r` at the local
    /// frame `frame`, of total angle of attack `total_alpha_rad`.
    fn oscillation_at(
        &self,
        s: &RigidState,
        r: &Mat3,
        frame: &LocalFrame,
        dy: &[f64; N],
        total_alpha_rad: f64,
    ) -> Oscillation {
        let vb = mat_t_vec(r, sub(s.velocity_m_s, self.wind_inertial(frame)));
        let a_b = mat_t_vec(r, [dy[3], dy[4], dy[5]]);
        oscillation_of(vb, a_b, s.rate_rad_s, total_alpha_rad)
    }

    fn air_data_of(&self, frame: &LocalFrame, a: &AeroState) -> AirData {
        let vb = a.air_velocity_body_m_s;
        let v = a.airspeed_m_s;
        let weight = self.platform.mass_kg * G0_M_S2;
        let qs = a.dynamic_pressure_pa * self.platform.reference_area_m2;
        let on = a.aero_active;
        let cross_flow = vb[1].hypot(vb[2]);
        let cos_roll = if cross_flow > 0.0 {
            vb[2] / cross_flow
        } else {
            1.0
        };
        let normal_g = if on {
            a.normal_coefficient * qs / weight
        } else {
            0.0
        };
        AirData {
            altitude_m: frame.altitude_m,
            airspeed_m_s: v,
            flight_path_rad: 0.0,
            alpha_rad: vb[2].atan2(vb[0]),
            beta_rad: if v > 0.0 { (vb[1] / v).asin() } else { 0.0 },
            mach: a.mach,
            density_kg_m3: a.density_kg_m3,
            dynamic_pressure_pa: a.dynamic_pressure_pa,
            axial_load_g: if on {
                a.axial_coefficient * qs / weight
            } else {
                0.0
            },
            lateral_load_g: normal_g * cos_roll,
            total_alpha_rad: a.total_alpha_rad,
            total_lateral_load_g: normal_g.abs(),
        }
    }

    /// Air data with the air-relative flight-path angle (atan2 of the up component over the
    /// horizontal speed, rad in [−π/2, π/2]).
    fn air_data_full(&self, e: &Evaluation) -> AirData {
        let mut d = self.air_data_of(&e.frame, &e.aero);
        let v_air = mat_vec(&e.rotation, e.aero.air_velocity_body_m_s);
        d.flight_path_rad = flight_path(v_air, &e.frame);
        d
    }
}

/// The local-horizontal frame at `r` (M axes) over the rotating ellipsoid: û the ellipsoid's
/// normal, d̂ the spherical model's downrange direction (−sin λ, cos λ, 0) made horizontal
/// (its part along û removed, normalised), ĉ = û × d̂, the altitude the geodetic height.
#[inline]
fn rotating_local_frame(earth: &RotatingEarth, r: Vec3) -> LocalFrame {
    let (sp, cp, h, rho_hat) = earth.latitude_height(r);
    let up = add(scale(rho_hat, cp), scale(earth.pole, sp));
    // (−sin λ, cos λ, 0) up to its length, which the normalisation below removes
    let d0 = if r[0] != 0.0 || r[1] != 0.0 {
        [-r[1], r[0], 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let d = sub(d0, scale(up, dot(d0, up)));
    let downrange = scale(d, 1.0 / norm(d));
    LocalFrame {
        up,
        downrange,
        crossrange: cross(up, downrange),
        altitude_m: h,
    }
}

/// What one evaluation of the right-hand side computed besides dy/dt.
struct Evaluation {
    aero: AeroState,
    rotation: Mat3,
    frame: LocalFrame,
}

/// The [`Oscillation`] of a body turning at `w` (body axes) in the air velocity `vb` (body
/// axes) that changes at `a_b` (the inertial acceleration in body axes), of total angle of
/// attack `total_alpha_rad`.
pub(crate) fn oscillation_of(vb: Vec3, a_b: Vec3, w: Vec3, total_alpha_rad: f64) -> Oscillation {
    let v2 = dot(vb, vb);
    if v2.is_nan() || v2 <= 0.0 {
        return Oscillation {
            angle_rad: total_alpha_rad,
            rate_rad_s: w[1].hypot(w[2]),
            coning_rate_rad_s: 0.0,
        };
    }
    // the turn rate of the velocity's direction, v̂ × dv̂/dt = v × a / V², body axes
    let w_rel = sub(w, scale(cross(vb, a_b), 1.0 / v2));
    let v_hat = scale(vb, 1.0 / v2.sqrt());
    let sin2 = (vb[1] * vb[1] + vb[2] * vb[2]) / v2;
    let coning_rate_rad_s = if sin2 > 1e-6 {
        (dot(v_hat, w_rel) - v_hat[0] * w_rel[0]) / sin2
    } else {
        0.0
    };
    Oscillation {
        angle_rad: total_alpha_rad,
        rate_rad_s: w_rel[1].hypot(w_rel[2]),
        coning_rate_rad_s,
    }
}

/// The angle of `v` above the local horizontal of `frame`, rad in [−π/2, π/2].
pub(crate) fn flight_path(v: Vec3, frame: &LocalFrame) -> f64 {
    let up = dot(v, frame.up);
    let horizontal = dot(v, frame.downrange).hypot(dot(v, frame.crossrange));
    up.atan2(horizontal)
}

impl FlightDynamics<N> for RigidBodyModel<'_> {
    const SPATIAL: bool = true;

    /// [`RigidBodyModel::derivatives_with`]: the loads' force in the local-horizontal frame,
    /// their moment in body axes.
    fn derivatives(&self, y: &[f64; N], loads: &Loads, dy: &mut [f64; N]) {
        self.derivatives_with(y, loads, dy);
    }

    /// α = atan2(w, u) and β = asin(v/V) of the air-relative velocity in body axes; the
    /// lateral load factor is the body x-z plane's component C_N(α_t) cos φ_a q̄ S/(m g0)
    /// (the planar model's signed G_l in the planar attitude), the total one
    /// |C_N(α_t)| q̄ S/(m g0) beside it.
    fn air_data(&self, y: &[f64; N]) -> AirData {
        let s = RigidState::of(y);
        let rotation = s.attitude.normalized().rotation_matrix();
        let frame = self.local_frame(s.position_m);
        let aero = self.aero_state(y, &rotation, &frame);
        self.air_data_full(&Evaluation {
            aero,
            rotation,
            frame,
        })
    }

    fn air_data_and_derivatives(&self, y: &[f64; N], loads: &Loads, dy: &mut [f64; N]) -> AirData {
        let e = self.evaluate(y, loads, dy);
        self.air_data_full(&e)
    }

    /// dα/dt for α = atan2(w, u): (u ẇ − w u̇)/(u² + w²) with the body-axis air velocity's
    /// rate R(q)ᵀ dv/dt − ω × v_B (the wind's gradient neglected, as in the planar model).
    fn angle_of_attack_rate_rad_s(&self, y: &[f64; N], dy: &[f64; N]) -> f64 {
        let s = RigidState::of(y);
        let r = s.attitude.normalized().rotation_matrix();
        let frame = self.local_frame(s.position_m);
        self.alpha_rate_at(&s, &r, &frame, dy)
    }

    /// α_t, the transverse rate relative to the air velocity's direction and the coning rate
    /// (see [`Oscillation`]); the air velocity's rate is the inertial acceleration (the wind's
    /// gradient neglected, as in [`FlightDynamics::angle_of_attack_rate_rad_s`]).
    fn oscillation(
        &self,
        y: &[f64; N],
        dy: &[f64; N],
        air: &AirData,
        _alpha_rate_rad_s: f64,
    ) -> Oscillation {
        let s = RigidState::of(y);
        let r = s.attitude.normalized().rotation_matrix();
        let frame = self.local_frame(s.position_m);
        self.oscillation_at(&s, &r, &frame, dy, air.total_alpha_rad)
    }

    /// The three from one local frame and one rotation matrix (those of the evaluation).
    fn air_data_and_oscillation(
        &self,
        y: &[f64; N],
        loads: &Loads,
        dy: &mut [f64; N],
    ) -> (AirData, f64, Oscillation) {
        let e = self.evaluate(y, loads, dy);
        let d = self.air_data_full(&e);
        let s = RigidState::of(y);
        let alpha_rate_rad_s = self.alpha_rate_at(&s, &e.rotation, &e.frame, dy);
        let o = self.oscillation_at(&s, &e.rotation, &e.frame, dy, d.total_alpha_rad);
        (d, alpha_rate_rad_s, o)
    }

    fn altitude_m(&self, y: &[f64; N]) -> f64 {
        self.local_frame([y[0], y[1], y[2]]).altitude_m
    }

    /// The velocity's component along the local up, v · û.
    fn climb_rate_m_s(&self, y: &[f64; N]) -> f64 {
        let frame = self.local_frame([y[0], y[1], y[2]]);
        dot([y[3], y[4], y[5]], frame.up)
    }

    /// Pitch is the nose's elevation in the vertical downrange plane
    /// (the pitch of [`FlightDynamics::state_of`]), the pitch rate the body rate q; speed and
    /// flight path are inertial (the path angle above the horizontal, in [−π/2, π/2]).
    fn kinematics(&self, y: &[f64; N]) -> Kinematics {
        let s = RigidState::of(y);
        let frame = self.local_frame(s.position_m);
        let r = s.attitude.normalized().rotation_matrix();
        let x_b = [r[0][0], r[1][0], r[2][0]];
        let (downrange_m, crossrange_m) = self.surface_position_m(s.position_m);
        Kinematics {
            altitude_m: frame.altitude_m,
            downrange_m,
            speed_m_s: norm(s.velocity_m_s),
            flight_path_rad: flight_path(s.velocity_m_s, &frame),
            pitch_rad: Self::pitch_in_plane_rad(x_b, &frame),
            pitch_rate_rad_s: s.rate_rad_s[1],
            crossrange_m,
            roll_rate_rad_s: s.rate_rad_s[0],
            yaw_rate_rad_s: s.rate_rad_s[2],
        }
    }

    fn wind_m_s(&self, y: &[f64; N]) -> [f64; 2] {
        self.wind_at(FlightDynamics::altitude_m(self, y))
    }

    /// The hand-over state's [`Motion3d`] when it has one (its attitude and crossrange
    /// velocity re-expressed from the local-horizontal frame at its position, its body rates;
    /// the planar fields give the rest of the velocity). Otherwise the planar configuration:
    /// the body at the hand-over state's altitude, downrange and crossrange, moving at its
    /// speed along its flight-path angle in the vertical downrange plane, the nose at its
    /// pitch above the horizontal in that plane, pitching at its pitch rate, y_B = −ĉ (no
    /// roll, no yaw, no sideslip).
    fn state_of(&self, s: &FlightState) -> [f64; N] {
        let re = self.environment.earth_radius_m;
        let position = match (&self.environment.rotating, self.environment.shape) {
            (Some(earth), _) => earth.position_m(s.downrange_m, s.crossrange_m, s.altitude_m, re),
            (None, EarthShape::Flat) => [s.downrange_m, s.crossrange_m, s.altitude_m],
            (None, EarthShape::Spherical) => {
                let (lambda, phi) = (s.downrange_m / re, s.crossrange_m / re);
                let r = re + s.altitude_m;
                let (sl, cl) = lambda.sin_cos();
                let (sp, cp) = phi.sin_cos();
                [r * cp * cl, r * cp * sl, r * sp]
            }
        };
        let f = self.local_frame(position);
        let (sg, cg) = s.flight_path_angle_rad.sin_cos();
        let v = s.velocity_m_s;
        let velocity = add(scale(f.downrange, v * cg), scale(f.up, v * sg));
        if let Some(m) = &s.motion_3d {
            let attitude = local_to_inertial(&f) * Quaternion::from_array(m.attitude_local);
            return RigidState {
                position_m: position,
                velocity_m_s: add(velocity, scale(f.crossrange, m.crossrange_velocity_m_s)),
                attitude: attitude.normalized(),
                rate_rad_s: m.body_rate_rad_s,
            }
            .to_array();
        }
        let (st, ct) = s.pitch_rad.sin_cos();
        let x_b = add(scale(f.downrange, ct), scale(f.up, st));
        let y_b = scale(f.crossrange, -1.0);
        let z_b = sub(scale(f.downrange, st), scale(f.up, ct));
        let m = [
            [x_b[0], y_b[0], z_b[0]],
            [x_b[1], y_b[1], z_b[1]],
            [x_b[2], y_b[2], z_b[2]],
        ];
        RigidState {
            position_m: position,
            velocity_m_s: velocity,
            attitude: Quaternion::from_rotation_matrix(&m),
            rate_rad_s: [0.0, s.pitch_rate_rad_s, 0.0],
        }
        .to_array()
    }

    /// The pitch-plane projection (the velocity's components downrange and up, the nose's
    /// elevation in the vertical downrange plane, the angular velocity about −ĉ) and the
    /// [`Motion3d`]: the attitude relative to the local-horizontal frame, the body rates, the
    /// crossrange velocity.
    fn flight_state(&self, time_s: f64, y: &[f64; N], template: &FlightState) -> FlightState {
        let s = RigidState::of(y);
        let frame = self.local_frame(s.position_m);
        let (downrange_m, crossrange_m) = self.surface_position_m(s.position_m);
        let attitude = s.attitude.normalized();
        let rotation = attitude.rotation_matrix();
        let x_b = [rotation[0][0], rotation[1][0], rotation[2][0]];
        let v = s.velocity_m_s;
        let (v_d, v_c, v_u) = (
            dot(v, frame.downrange),
            dot(v, frame.crossrange),
            dot(v, frame.up),
        );
        let omega_inertial = mat_vec(&rotation, s.rate_rad_s);
        let local = (local_to_inertial(&frame).conjugate() * attitude).normalized();
        FlightState {
            time_s,
            altitude_m: frame.altitude_m,
            downrange_m,
            crossrange_m,
            velocity_m_s: v_d.hypot(v_u),
            flight_path_angle_rad: v_u.atan2(v_d),
            pitch_rad: Self::pitch_in_plane_rad(x_b, &frame),
            pitch_rate_rad_s: -dot(omega_inertial, frame.crossrange),
            motion_3d: Some(Motion3d {
                attitude_local: local.to_array(),
                body_rate_rad_s: s.rate_rad_s,
                crossrange_velocity_m_s: v_c,
                booster: None,
            }),
            ..*template
        }
    }
}
