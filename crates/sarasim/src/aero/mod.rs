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
//!   q̂ = ω l / (2V) are halved on input ([`RateConvention`]). Negative means damped.
//!
//! Models ([`StaticModel`]): the paper's linear law (eq 17, [`linear`]), a table in (α, M)
//! read from CSV text ([`table`]), and modified Newtonian flow over an axisymmetric profile
//! ([`newtonian`]), which is tabulated once so that a run only interpolates.
//! [`Aerodynamics::coefficients`] never allocates and never fails (tables clamp in Mach);
//! [`Aerodynamics::check_mach`] reports a Mach number outside a table whose policy is
//! [`MachPolicy::Error`], for phases that want to stop on it.

pub mod linear;
pub mod newtonian;
pub mod survey;
pub mod table;

pub use linear::Linear;
pub use newtonian::{Newtonian, NewtonianTable};
pub use table::{Interpolation, MachOutOfRange, MachPolicy, Table, TableError};

use table::{Grid, Parity};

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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RateConvention {
    /// Ω = ω l / V (the paper's eq 19, Yaroshevsky). Stored as is.
    #[default]
    Paper,
    /// q̂ = ω l / (2V) (NASA capsule databases). Divided by 2 when stored.
    Nasa,
}

impl RateConvention {
    /// The factor that turns a value given in this convention into the paper's: 1 or ½
    /// (the same moment q S l C ω l/(2V) is q S l (C/2) ω l/V).
    pub fn to_paper_factor(self) -> f64 {
        match self {
            RateConvention::Paper => 1.0,
            RateConvention::Nasa => 0.5,
        }
    }

    /// `value` (in this convention) expressed in the paper's convention.
    pub fn to_paper(self, value: f64) -> f64 {
        value * self.to_paper_factor()
    }
}

/// C_mq + C_mα̇ tabulated in (α ∈ [0°, 180°], M), stored in the paper's convention; even in α.
/// CSV columns `alpha_deg,mach,c_mq` (see [`table`] for the format).
#[derive(Clone, Debug, PartialEq)]
pub struct DampingTable {
    grid: Grid<1>,
}

/// Column name of the damping value in a damping table.
pub const DAMPING_COLUMN: &str = "c_mq";

impl DampingTable {
    /// A damping table from its grid (Mach-major values) given in `convention`; values are
    /// converted to the paper's convention.
    pub fn new(
        alpha_deg: Vec<f64>,
        mach: Vec<f64>,
        values: &[f64],
        convention: RateConvention,
        mach_policy: MachPolicy,
    ) -> Result<Self, TableError> {
        let f = convention.to_paper_factor();
        let v = values.iter().map(|x| [x * f]).collect();
        Ok(Self {
            grid: Grid::new(
                alpha_deg,
                mach,
                v,
                [Parity::Even],
                [DAMPING_COLUMN],
                mach_policy,
            )?,
        })
    }

    /// Parses CSV text with the columns `alpha_deg,mach,c_mq`, the values being in
    /// `convention` (converted to the paper's on input). Policy: clamp.
    pub fn from_csv_str(text: &str, convention: RateConvention) -> Result<Self, TableError> {
        let g = Grid::<1>::from_csv_str(text, [Parity::Even], [DAMPING_COLUMN])?;
        let f = convention.to_paper_factor();
        let (na, nm) = (g.alpha_deg().len(), g.mach().len());
        let mut values = Vec::with_capacity(na * nm);
        for j in 0..nm {
            for i in 0..na {
                values.push([g.node(i, j)[0] * f]);
            }
        }
        Ok(Self {
            grid: Grid::new(
                g.alpha_deg().to_vec(),
                g.mach().to_vec(),
                values,
                [Parity::Even],
                [DAMPING_COLUMN],
                MachPolicy::Clamp,
            )?,
        })
    }

    /// The same table with another out-of-range policy.
    pub fn with_mach_policy(mut self, policy: MachPolicy) -> Self {
        self.grid.set_mach_policy(policy);
        self
    }

    /// The same table interpolated in α as `interpolation` says ([`table`]'s docs).
    pub fn with_interpolation(mut self, interpolation: Interpolation) -> Self {
        self.grid.set_interpolation(interpolation);
        self
    }

    /// The underlying grid (paper convention).
    pub fn grid(&self) -> &Grid<1> {
        &self.grid
    }

    /// C_mq + C_mα̇ (paper convention) at (α, M), Mach clamped.
    #[inline]
    pub fn value(&self, alpha_rad: f64, mach: f64) -> f64 {
        self.grid.interpolate(alpha_rad, mach)[0]
    }
}

/// Pitch damping C_mq + C_mα̇, stored in the paper's convention Ω = ω l / V.
#[derive(Clone, Debug, PartialEq)]
pub enum PitchDamping {
    /// No damping.
    None,
    /// A constant (negative = damped), paper convention.
    Constant(f64),
    /// A table in (α, M), paper convention.
    Table(DampingTable),
}

impl PitchDamping {
    /// A constant given in `convention`, stored in the paper's (NASA values are halved).
    pub fn constant(value: f64, convention: RateConvention) -> Self {
        PitchDamping::Constant(convention.to_paper(value))
    }

    /// C_mq + C_mα̇ at (α, M), per unit Ω = ω l / V. Tables clamp in Mach.
    #[inline]
    pub fn value(&self, alpha_rad: f64, mach: f64) -> f64 {
        match self {
            PitchDamping::None => 0.0,
            PitchDamping::Constant(c) => *c,
            PitchDamping::Table(t) => t.value(alpha_rad, mach),
        }
    }

    /// Ok unless the damping is a table with the error policy and `mach` is outside it.
    pub fn check_mach(&self, mach: f64) -> Result<(), MachOutOfRange> {
        match self {
            PitchDamping::Table(t) => t.grid.check_mach(mach),
            _ => Ok(()),
        }
    }
}

/// The static aerodynamic models sarasim offers.
#[derive(Clone, Debug, PartialEq)]
pub enum StaticModel {
    /// The paper's linear law (eq 17).
    Linear(Linear),
    /// A table in (α, M) read from CSV text.
    Table(Table),
    /// Modified Newtonian flow over an axisymmetric profile, tabulated in (α, M).
    Newtonian(NewtonianTable),
}

impl Aerodynamics {
    /// True when the static model or the pitch damping is a table interpolated linearly in α
    /// (slope kinks at its nodes, which make an integrator's steps collapse there).
    pub fn has_linear_table(&self) -> bool {
        let linear = Interpolation::Linear;
        let static_table = match &self.model {
            StaticModel::Linear(_) => false,
            StaticModel::Table(t) => t.grid().interpolation() == linear,
            StaticModel::Newtonian(n) => n.table.grid().interpolation() == linear,
        };
        static_table
            || matches!(&self.damping, PitchDamping::Table(t) if t.grid().interpolation() == linear)
    }
}

impl StaticModel {
    /// Ok unless the model is a table with the error policy and `mach` is outside it.
    pub fn check_mach(&self, mach: f64) -> Result<(), MachOutOfRange> {
        match self {
            StaticModel::Linear(_) => Ok(()),
            StaticModel::Table(t) => t.grid().check_mach(mach),
            StaticModel::Newtonian(n) => n.table.grid().check_mach(mach),
        }
    }
}

impl AeroModel for StaticModel {
    #[inline]
    fn coefficients(&self, alpha_rad: f64, mach: f64) -> AeroCoefficients {
        match self {
            StaticModel::Linear(m) => m.coefficients(alpha_rad, mach),
            StaticModel::Table(t) => t.coefficients(alpha_rad, mach),
            StaticModel::Newtonian(n) => n.table.coefficients(alpha_rad, mach),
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
    /// Static coefficients at (α, M). Never allocates; tables clamp in Mach.
    #[inline]
    pub fn coefficients(&self, alpha_rad: f64, mach: f64) -> AeroCoefficients {
        self.model.coefficients(alpha_rad, mach)
    }

    /// Ok unless a table (static or damping) with the error policy does not cover `mach`.
    /// Phases call it where they can stop with an error (e.g. from the observer).
    pub fn check_mach(&self, mach: f64) -> Result<(), MachOutOfRange> {
        self.model.check_mach(mach)?;
        self.damping.check_mach(mach)
    }

    /// Static coefficients at (α, M), honouring the tables' Mach policies.
    pub fn try_coefficients(
        &self,
        alpha_rad: f64,
        mach: f64,
    ) -> Result<AeroCoefficients, MachOutOfRange> {
        self.check_mach(mach)?;
        Ok(self.coefficients(alpha_rad, mach))
    }
}

impl Default for Aerodynamics {
    /// The paper's SARA values: linear law with C_Nα = 1.25 /rad, x_cp − x_cg = 0.363 m,
    /// l = 1.75 m, C_A0 = 0.55 (an assumption consistent with 120-140 m/s at 6 km; the paper
    /// gives none), no damping, on below 100 km. `scenarios/sara.toml` sets a C_A0(M) table
    /// and the damping.
    fn default() -> Self {
        Self {
            model: StaticModel::Linear(Linear {
                normal_slope_per_rad: 1.25,
                cp_behind_cg_m: 0.363,
                reference_length_m: 1.75,
                axial_vs_mach: vec![(0.0, 0.55)],
            }),
            damping: PitchDamping::None,
            activation_altitude_m: 100e3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nasa_damping_is_halved_so_the_moment_is_unchanged() {
        // The same physical damping moment per unit (q S l ω): C_nasa l/(2V) = C_paper l/V.
        let (l, v) = (1.75, 300.0);
        let c_nasa = -0.4;
        let stored = PitchDamping::constant(c_nasa, RateConvention::Nasa).value(0.1, 2.0);
        assert!((stored - (-0.2)).abs() < 1e-15);
        assert!((stored * l / v - c_nasa * l / (2.0 * v)).abs() < 1e-15);
        let paper = PitchDamping::constant(-0.1, RateConvention::Paper);
        assert_eq!(paper, PitchDamping::Constant(-0.1));
        assert!(PitchDamping::None.value(1.0, 1.0).abs() < 1e-300);
    }

    #[test]
    fn damping_table_is_even_in_alpha_and_converted_from_nasa() {
        let text = "alpha_deg,mach,c_mq\n0,0.5,-0.2\n90,0.5,-0.4\n180,0.5,-0.2\n\
                    0,2,-0.6\n90,2,-0.8\n180,2,-0.6\n";
        let nasa = DampingTable::from_csv_str(text, RateConvention::Nasa).unwrap();
        let paper = DampingTable::from_csv_str(text, RateConvention::Paper).unwrap();
        for (a, m) in [(0.3, 0.7), (-0.3, 0.7), (2.0, 1.9), (-2.0, 5.0)] {
            assert!((nasa.value(a, m) - 0.5 * paper.value(a, m)).abs() < 1e-15);
        }
        // Node values, interpolation, evenness, Mach clamping.
        assert!((paper.value(0.0, 0.5) + 0.2).abs() < 1e-15);
        assert!((paper.value(45f64.to_radians(), 1.25) + 0.5).abs() < 1e-12);
        assert!((paper.value(-45f64.to_radians(), 1.25) + 0.5).abs() < 1e-12);
        assert!((paper.value(0.0, 9.0) + 0.6).abs() < 1e-15);
        let strict = PitchDamping::Table(paper.with_mach_policy(MachPolicy::Error));
        assert!(strict.check_mach(3.0).is_err());
        assert!(strict.check_mach(1.0).is_ok());
        let programmatic = DampingTable::new(
            vec![0.0, 90.0, 180.0],
            vec![0.5, 2.0],
            &[-0.2, -0.4, -0.2, -0.6, -0.8, -0.6],
            RateConvention::Nasa,
            MachPolicy::Clamp,
        )
        .unwrap();
        assert_eq!(programmatic, nasa);
    }

    #[test]
    fn default_aerodynamics_is_the_papers_linear_law() {
        let a = Aerodynamics::default();
        let c = a.coefficients(0.01, 0.5);
        // C_mα = 1.25 · 0.363 / 1.75 = 0.25929 /rad
        assert!((c.moment / 0.01f64.sin() + 1.25 * 0.363 / 1.75).abs() < 1e-12);
        assert!(a.check_mach(1e6).is_ok());
        assert!((a.activation_altitude_m - 100e3).abs() < 1e-9);
    }
}
