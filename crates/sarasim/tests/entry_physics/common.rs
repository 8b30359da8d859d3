//! The simplified settings the analytic results assume: exponential atmosphere, flat Earth, no
//! gravity, linear aerodynamics with constant coefficients.

#![allow(unused_imports)]

pub use std::f64::consts::PI;

pub use sarasim::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
pub use sarasim::atmosphere::{AtmosphereModel, Exponential};
pub use sarasim::environment::Environment;
pub use sarasim::gravity::{EarthShape, Gravity};
pub use sarasim::history::History;
pub use sarasim::mission::{MissionSpec, PhaseSpec};
pub use sarasim::ode;
pub use sarasim::phase::entry::{DampingMode, EntryParams};
pub use sarasim::phase::stabilization::{EnvelopeForm, EnvelopeSettings, StabilizationParams};
pub use sarasim::state::FlightState;
pub use sarasim::vehicle::Platform;
pub use sarasim::wind::Wind;

/// Density at 45 km, kg/m³, and scale height, m, of the test atmosphere.
pub const RHO_STAR: f64 = 1.966e-3;
pub const H_STAR_M: f64 = 45e3;
pub const SCALE_HEIGHT_M: f64 = 7000.0;
pub const C_N_ALPHA: f64 = 1.25;
pub const CP_BEHIND_CG_M: f64 = 0.363;
pub const L_REF_M: f64 = 1.75;

pub fn exponential_atmosphere() -> AtmosphereModel {
    AtmosphereModel::Exponential(Exponential::new(RHO_STAR, H_STAR_M, 1.0 / SCALE_HEIGHT_M))
}

pub fn density(h: f64) -> f64 {
    RHO_STAR * (-(h - H_STAR_M) / SCALE_HEIGHT_M).exp()
}

pub fn platform(mass_kg: f64) -> Platform {
    Platform {
        mass_kg,
        pitch_inertia_kg_m2: 225.0,
        radius_m: 0.5,
        length_m: 1.75,
        reference_length_m: L_REF_M,
        reference_area_m2: PI * 0.25,
        cg_from_nose_m: 0.9,
        nose_radius_m: 0.25,
        experiment_distance_m: 0.4,
        roll_inertia_kg_m2: 26.875,
        inertia_products_kg_m2: [0.0; 3],
        cg_offset_m: [0.0; 2],
    }
}

pub fn aero(axial: f64, damping: f64) -> Aerodynamics {
    Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: C_N_ALPHA,
            cp_behind_cg_m: CP_BEHIND_CG_M,
            reference_length_m: L_REF_M,
            axial_vs_mach: vec![(0.0, axial)],
        }),
        damping: if damping == 0.0 {
            PitchDamping::None
        } else {
            PitchDamping::Constant(damping)
        },
        // aerodynamics on everywhere the tests fly
        activation_altitude_m: 300e3,
    }
}

/// Flat Earth, no gravity, exponential atmosphere: the assumptions of Allen-Eggers and
/// Tobak-Allen.
pub fn spec(mass_kg: f64, axial: f64, damping: f64) -> MissionSpec {
    MissionSpec {
        dynamics: sarasim::dynamics::DynamicsModel::Planar,
        site: None,
        environment: Environment {
            atmosphere: exponential_atmosphere(),
            gravity: Gravity::Constant { g_m_s2: 0.0 },
            shape: EarthShape::Flat,
            earth_radius_m: 6_371_000.0,
            wind: Wind::None,
            rotating: None,
        },
        platform: platform(mass_kg),
        booster: None,
        integrator: ode::Options {
            rtol: 1e-10,
            atol: 1e-10,
            ..ode::Options::default()
        },
        aero: Some(aero(axial, damping)),
        phases: Vec::new(),
    }
}

pub fn state(
    altitude_m: f64,
    velocity_m_s: f64,
    path_deg: f64,
    aoa_deg: f64,
    rate: f64,
) -> FlightState {
    let gamma = path_deg.to_radians();
    FlightState {
        altitude_m,
        velocity_m_s,
        flight_path_angle_rad: gamma,
        pitch_rad: gamma + aoa_deg.to_radians(),
        pitch_rate_rad_s: rate,
        ..FlightState::default()
    }
}

pub fn column(h: &History, name: &str) -> Vec<f64> {
    h.column(name)
        .unwrap_or_else(|| panic!("history has no column {name}"))
}
