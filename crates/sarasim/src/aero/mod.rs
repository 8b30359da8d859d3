//! Aerodynamic models of the platform, behind one trait.
//!
//! Conventions (planar, body axes):
//! - α = θ − γ, the angle from the velocity to the nose axis, positive nose-up, wrapped to
//!   (−π, π]; models must be valid over the whole circle (α = ±π is flying base first).
//! - C_A, the axial force coefficient, positive towards the base (a drag-like force along −x_body).
//! - C_N, the normal force coefficient, positive along the body normal obtained by rotating the
//!   nose axis by +90° (for α > 0 and a positive C_Nα it points "up", like lift).
//! - C_m, pitching moment about the CG, positive nose-up (increases θ); static stability is
//!   dC_m/dα < 0.
//! - Lift and drag follow as C_L = C_N cos α − C_A sin α, C_D = C_N sin α + C_A cos α.
//! - Forces are q S C, the moment q S l C_m with q = ½ρV², S and l the reference area and length.
//! - Pitch damping C_mq + C_mα̇ is stored in the paper's rate convention Ω = ω l / V (eq 19):
//!   the damping moment is q S l (C_mq + C_mα̇) ω l / V. Data in the NASA convention
//!   q̂ = ω l / (2V) are halved on input ([`RateConvention`]).

pub mod linear;
pub mod newtonian;
pub mod table;

pub use linear::Linear;

/// Static aerodynamic coefficients at one (α, M).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AeroCoefficients {
    /// Axial force coefficient C_A (positive towards the base).
    pub axial: f64,
    /// Normal force coefficient C_N.
    pub normal: f64,
    /// Pitching moment coefficient about the CG, C_m (positive nose-up).
    pub moment: f64,
}

impl AeroCoefficients {
    /// Drag coefficient C_D = C_N sin α + C_A cos α.
    pub fn drag(&self, alpha_rad: f64) -> f64 {
        self.normal * alpha_rad.sin() + self.axial * alpha_rad.cos()
    }

    /// Lift coefficient C_L = C_N cos α − C_A sin α.
    pub fn lift(&self, alpha_rad: f64) -> f64 {
        self.normal * alpha_rad.cos() - self.axial * alpha_rad.sin()
    }
}

/// A static aerodynamic model: coefficients as functions of angle of attack and Mach number.
pub trait AeroModel {
    /// Coefficients at angle of attack `alpha_rad` (any real value; wrap it) and Mach number.
    fn coefficients(&self, alpha_rad: f64, mach: f64) -> AeroCoefficients;
}

/// The convention a pitch-damping value was given in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RateConvention {
    /// Ω = ω l / V (the paper's eq 19, Yaroshevsky). Stored as is.
    #[default]
    Paper,
    /// q̂ = ω l / (2V) (NASA capsule databases). Divided by 2 when stored.
    Nasa,
}

/// Pitch damping C_mq + C_mα̇, stored in the paper's convention Ω = ω l / V.
#[derive(Clone, Debug, PartialEq)]
pub enum PitchDamping {
    /// No damping.
    None,
    /// A constant (negative = damped).
    Constant(f64),
}

impl PitchDamping {
    /// C_mq + C_mα̇ at (α, M), per unit Ω = ω l / V.
    pub fn value(&self, _alpha_rad: f64, _mach: f64) -> f64 {
        match self {
            PitchDamping::None => 0.0,
            PitchDamping::Constant(c) => *c,
        }
    }
}

/// The static aerodynamic models sarasim offers.
#[derive(Clone, Debug, PartialEq)]
pub enum StaticModel {
    /// The paper's linear law (eq 17).
    Linear(Linear),
}

impl AeroModel for StaticModel {
    fn coefficients(&self, alpha_rad: f64, mach: f64) -> AeroCoefficients {
        match self {
            StaticModel::Linear(m) => m.coefficients(alpha_rad, mach),
        }
    }
}

/// The platform's aerodynamics: a static model, pitch damping, and the altitude below which
/// aerodynamics is switched on.
#[derive(Clone, Debug, PartialEq)]
pub struct Aerodynamics {
    /// Static coefficients.
    pub model: StaticModel,
    /// Pitch damping (paper convention).
    pub damping: PitchDamping,
    /// Aerodynamic forces act below this altitude, m (default 100 km).
    pub activation_altitude_m: f64,
}

impl Aerodynamics {
    /// Static coefficients at (α, M).
    pub fn coefficients(&self, alpha_rad: f64, mach: f64) -> AeroCoefficients {
        self.model.coefficients(alpha_rad, mach)
    }
}

impl Default for Aerodynamics {
    /// The paper's SARA values: linear law with C_Nα = 1.25 /rad, x_cp − x_cg = 0.363 m,
    /// l = 1.75 m, C_A0 = 0.5 (placeholder until the scenario sets it), no damping, on below
    /// 100 km.
    fn default() -> Self {
        Self {
            model: StaticModel::Linear(Linear {
                normal_slope_per_rad: 1.25,
                cp_behind_cg_m: 0.363,
                reference_length_m: 1.75,
                axial_vs_mach: vec![(0.0, 0.5)],
            }),
            damping: PitchDamping::None,
            activation_altitude_m: 100e3,
        }
    }
}
