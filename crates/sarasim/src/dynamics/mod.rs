//! Flight dynamics: the equations of motion the phases integrate, behind one seam.
//!
//! A phase's driver (its events, recorder and summary) is to read a state only through its
//! model: the altitude for the end events, the air data (airspeed, α, β, q̄, Mach, load
//! factors) for the outputs, and the conversions to and from the hand-over [`FlightState`].
//! The entry/stabilisation driver and the coast's read it through [`FlightDynamics`]; the
//! descent's model appends the crossrange drift to the planar body's state and gives its
//! driver that state's motion itself (`phase::descent`'s `riser`); `tests/layers.rs` checks
//! that no driver, trigger, recorder or summary under `phase/` indexes a state. The planar rigid
//! body ([`planar::PlanarModel`], the paper's pitch-plane equations) is the first
//! implementation of [`FlightDynamics`]; the rigid body in three dimensions
//! ([`rigid_body::RigidBodyModel`], a quaternion attitude) implements the same trait with a
//! longer state. As in nyx's `Dynamics` /
//! `ForceModel` split, what a phase adds to a model (riser tension, a cord) comes in as
//! [`Loads`] and the model keeps its own forces (gravity, aerodynamics).
//!
//! - [`planar`]: the planar rigid body over the configured Earth (entry, stabilisation,
//!   descent).
//! - [`point_mass`]: the platform's point-mass trajectory (the trajectory carried by the
//!   separation and the restrainer), and [`point_mass::Ballistic`], that trajectory with a
//!   torque-free attitude (the coast).
//! - [`rigid_body`]: the rigid body in three dimensions (inertial position and velocity,
//!   attitude quaternion, body rates, full inertia tensor), another implementation of
//!   [`FlightDynamics`]: entry and stabilisation fly it when the scenario's
//!   `[dynamics] model` is [`DynamicsModel::SixDof`], the coast flies it under its drag
//!   ([`rigid_body::ballistic::BallisticRigidBody`]) and the descent under the risers' loads
//!   (through [`rigid_body::RigidBodyModel::derivatives_under`]).
//! - [`two_body`]: the platform and the booster as two rigid bodies in the pitch plane
//!   (separation, restrainer); the springs, the cord and the contact are the phases' loads.

pub mod planar;
pub mod point_mass;
pub mod rigid_body;
pub mod two_body;
pub mod two_body_3d;

use crate::state::FlightState;

/// Forces and moments a phase adds to a model's own (gravity and aerodynamics): riser
/// tension, a cord.
///
/// The force is in the local-horizontal frame (x downrange, y crossrange, z up), N; the moment
/// about the CG in body axes (x roll, y pitch, positive nose-up; z yaw), N m. A planar model
/// reads the pitch-plane components: force x and z, moment y.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loads {
    /// Force, N (x downrange, y crossrange, z up).
    pub force_n: [f64; 3],
    /// Moment about the CG, N m (body axes: roll, pitch, yaw).
    pub moment_n_m: [f64; 3],
}

impl AirData {
    /// The air data of the planar model's [`planar::Diagnostics`] at altitude `altitude_m`.
    pub fn from_diagnostics(altitude_m: f64, d: &planar::Diagnostics) -> Self {
        Self {
            altitude_m,
            airspeed_m_s: d.airspeed_m_s,
            flight_path_rad: d.flight_path_rad,
            alpha_rad: d.alpha_rad,
            beta_rad: 0.0,
            mach: d.mach,
            density_kg_m3: d.density_kg_m3,
            dynamic_pressure_pa: d.dynamic_pressure_pa,
            axial_load_g: d.axial_load_g,
            lateral_load_g: d.lateral_load_g,
            total_alpha_rad: d.alpha_rad.abs(),
            total_lateral_load_g: d.lateral_load_g.abs(),
        }
    }
}

/// Which equations of motion the phases that offer a choice fly (`[dynamics] model`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DynamicsModel {
    /// The rigid body in the pitch plane ([`planar::PlanarModel`]), the paper's equations.
    #[default]
    Planar,
    /// The rigid body in three dimensions ([`rigid_body::RigidBodyModel`]): entry,
    /// stabilisation and descent, and the coast
    /// ([`rigid_body::ballistic::BallisticRigidBody`]); the separation and the restrainer as
    /// two rigid bodies in three dimensions in their pin-stop and tether models, planar in
    /// their paper models.
    SixDof,
}

impl DynamicsModel {
    /// The scenario's name of the model.
    pub fn name(self) -> &'static str {
        match self {
            Self::Planar => "planar",
            Self::SixDof => "six_dof",
        }
    }
}

/// The angles and rates of the oscillation about the air-relative velocity at a state: what
/// the energy amplitude and the 3-D outputs read ([`FlightDynamics::oscillation`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Oscillation {
    /// The angle the amplitude is measured in: α (signed) in the pitch plane, the total angle
    /// of attack α_t ∈ [0, π] in three dimensions, rad.
    pub angle_rad: f64,
    /// Its rate: dα/dt in the pitch plane; in three dimensions the magnitude of the body's
    /// transverse angular velocity relative to the air-velocity direction, √(q_r² + r_r²) with
    /// ω_r = ω_B − v̂ × dv̂/dt, rad/s.
    pub rate_rad_s: f64,
    /// Coning (precession) rate: the rate at which the nose turns about the air-velocity
    /// direction, v̂ · (ω_r − x̂ (x̂ · ω_r)) / sin²α_t, rad/s (0 in the pitch plane, and where
    /// sin α_t < 1e-3, α_t < 0.057°, where the azimuth of the nose about the velocity is
    /// undefined and the quotient only rounding).
    pub coning_rate_rad_s: f64,
}

impl Loads {
    /// A pitch-plane load: force (x, z) and the pitching moment.
    pub fn pitch_plane(force_x_n: f64, force_z_n: f64, moment_n_m: f64) -> Self {
        Self {
            force_n: [force_x_n, 0.0, force_z_n],
            moment_n_m: [0.0, moment_n_m, 0.0],
        }
    }
}

/// Air data and aerodynamic load factors at a state: what drivers, triggers, recorders and
/// summaries read. Air data is filled at every altitude; the load factors are zero above the
/// aerodynamic activation altitude.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AirData {
    /// Altitude above the surface, m.
    pub altitude_m: f64,
    /// Air-relative speed, m/s.
    pub airspeed_m_s: f64,
    /// Air-relative flight-path angle above the horizontal, rad.
    pub flight_path_rad: f64,
    /// Angle of attack, rad, in (−π, π].
    pub alpha_rad: f64,
    /// Sideslip angle, rad (0 in the pitch plane).
    pub beta_rad: f64,
    /// Mach number.
    pub mach: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Dynamic pressure q̄ = ½ ρ V², Pa.
    pub dynamic_pressure_pa: f64,
    /// Axial load factor C_A q̄ S / (m g0), positive decelerating.
    pub axial_load_g: f64,
    /// Lateral load factor G_l = C_N q̄ S / (m g0) (eq 21); in three dimensions its component
    /// in the body's x-z plane, C_N(α_t) cos φ_a q̄ S / (m g0) (the pitch-plane value in the
    /// planar attitude).
    pub lateral_load_g: f64,
    /// Total angle of attack α_t ∈ [0, π], rad (|α| in the pitch plane).
    pub total_alpha_rad: f64,
    /// Total lateral load factor |C_N(α_t)| q̄ S / (m g0) (|G_l| in the pitch plane).
    pub total_lateral_load_g: f64,
}

/// Where the body is and how it moves at a state: the kinematic columns of every history.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Kinematics {
    /// Altitude above the surface, m.
    pub altitude_m: f64,
    /// Downrange distance along the surface, m.
    pub downrange_m: f64,
    /// Inertial speed, m/s.
    pub speed_m_s: f64,
    /// Inertial flight-path angle above the horizontal, rad.
    pub flight_path_rad: f64,
    /// Pitch attitude above the local horizontal, rad.
    pub pitch_rad: f64,
    /// Pitch rate, rad/s (the body rate q in three dimensions).
    pub pitch_rate_rad_s: f64,
    /// Crossrange distance along the surface, m (0 in the pitch plane).
    pub crossrange_m: f64,
    /// Roll rate p about the symmetry axis, rad/s (0 in the pitch plane).
    pub roll_rate_rad_s: f64,
    /// Yaw rate r, rad/s (0 in the pitch plane).
    pub yaw_rate_rad_s: f64,
}

/// A model of the flight that a phase's driver integrates: `N` state components.
pub trait FlightDynamics<const N: usize> {
    /// Whether the model moves out of the pitch plane: the drivers then write the 3-D
    /// columns (β, α_t, the roll, yaw and coning rates, the total lateral load, crossrange).
    const SPATIAL: bool = false;

    /// dy/dt at `y` with the model's own forces and the added `loads`.
    fn derivatives(&self, y: &[f64; N], loads: &Loads, dy: &mut [f64; N]);

    /// Air data and load factors at `y`.
    fn air_data(&self, y: &[f64; N]) -> AirData;

    /// The air data at `y` and dy/dt with the added `loads`, both from one evaluation of the
    /// atmosphere and the aerodynamics (a recorder that needs the rates at a point).
    fn air_data_and_derivatives(&self, y: &[f64; N], loads: &Loads, dy: &mut [f64; N]) -> AirData;

    /// Rate of change of the angle of attack at `y` with derivatives `dy`, rad/s.
    fn angle_of_attack_rate_rad_s(&self, y: &[f64; N], dy: &[f64; N]) -> f64;

    /// The oscillation about the air velocity at `y` with derivatives `dy`, air data `air`
    /// and `alpha_rate_rad_s` = [`Self::angle_of_attack_rate_rad_s`]. The default is the
    /// pitch plane's: (α, α̇), no coning.
    fn oscillation(
        &self,
        y: &[f64; N],
        dy: &[f64; N],
        air: &AirData,
        alpha_rate_rad_s: f64,
    ) -> Oscillation {
        let _ = (y, dy);
        Oscillation {
            angle_rad: air.alpha_rad,
            rate_rad_s: alpha_rate_rad_s,
            coning_rate_rad_s: 0.0,
        }
    }

    /// [`Self::air_data_and_derivatives`], then [`Self::angle_of_attack_rate_rad_s`] and
    /// [`Self::oscillation`] at the same point (a recorder's full point): a model overrides
    /// it to compute what the three share (the local frame, the attitude's matrix) once.
    fn air_data_and_oscillation(
        &self,
        y: &[f64; N],
        loads: &Loads,
        dy: &mut [f64; N],
    ) -> (AirData, f64, Oscillation) {
        let d = self.air_data_and_derivatives(y, loads, dy);
        let alpha_rate_rad_s = self.angle_of_attack_rate_rad_s(y, dy);
        let o = self.oscillation(y, dy, &d, alpha_rate_rad_s);
        (d, alpha_rate_rad_s, o)
    }

    /// Altitude above the surface at `y`, m (the phases' end events).
    fn altitude_m(&self, y: &[f64; N]) -> f64;

    /// Rate of climb dh/dt at `y`, m/s (the apogee event). The default forms it from the
    /// [`Self::kinematics`]; a model whose state carries it returns it as is.
    fn climb_rate_m_s(&self, y: &[f64; N]) -> f64 {
        let k = self.kinematics(y);
        k.speed_m_s * k.flight_path_rad.sin()
    }

    /// Position, velocity and attitude at `y`.
    fn kinematics(&self, y: &[f64; N]) -> Kinematics;

    /// Wind velocity at `y` (downrange, crossrange), m/s.
    fn wind_m_s(&self, y: &[f64; N]) -> [f64; 2];

    /// The state of a hand-over [`FlightState`].
    fn state_of(&self, s: &FlightState) -> [f64; N];

    /// The hand-over state at mission time `time_s`; the fields the model does not carry
    /// (crossrange, the booster) come from `template`.
    fn flight_state(&self, time_s: f64, y: &[f64; N], template: &FlightState) -> FlightState;
}
