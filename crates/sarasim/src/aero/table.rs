//! Tabulated aerodynamics: C_A, C_N, C_m on an (α, M) grid, bilinear interpolation.
//!
//! The table covers half the circle, α ∈ [0°, 180°] (the grid must start at 0° and end at
//! 180°), and the other half follows from the symmetry of an axisymmetric body:
//! C_A(−α) = C_A(α), C_N(−α) = −C_N(α), C_m(−α) = −C_m(α) (pitch damping, tabulated with the
//! same machinery, is even in α). Any real α is first wrapped to (−π, π] and folded onto
//! [0, π], so α never leaves the table. Mach can: the [`MachPolicy`] says whether a Mach number
//! outside the grid is clamped to the nearest edge or is an error. The [`AeroModel`] impl
//! always clamps (it cannot fail); [`Table::try_coefficients`] honours the policy and returns
//! the error as a value, so a phase can stop with a clear message.
//!
//! Interpolation ([`Interpolation`]) is linear in M and, in α (degrees), either linear
//! (bilinear in the cell: f = (1−t)(1−u) f₀₀ + t(1−u) f₁₀ + (1−t)u f₀₁ + t u f₁₁) or the
//! monotone piecewise cubic of Fritsch & Carlson (1980), C¹ in α: on the cell [α_i, α_i+1] of
//! width h, at t = (α − α_i)/h,
//! f = h₀₀(t) f_i + h₁₀(t) h d_i + h₀₁(t) f_i+1 + h₁₁(t) h d_i+1 (the cubic Hermite basis), with
//! node slopes from the neighbouring secants δ: d_i = 0 where δ_i−1 and δ_i differ in sign
//! (or one is 0), else the weighted harmonic mean (w₁ + w₂)/(w₁/δ_i−1 + w₂/δ_i),
//! w₁ = 2h_i + h_i−1, w₂ = h_i + 2h_i−1 (Fritsch & Butland 1984; SciPy's `PchipInterpolator`).
//! At 0° and 180° the neighbour beyond the end is the node's mirror image (f(−α) = ±f(α)), so
//! an even quantity gets d = 0 there and an odd one the slope through the origin: the
//! interpolant is C¹ across the fold as well. The third form is the cubic spline, C²: the
//! same Hermite cells with the slopes that make f'' continuous at every node,
//! h_i d_i−1 + 2(h_i−1 + h_i) d_i + h_i−1 d_i+1 = 3(h_i δ_i−1 + h_i−1 δ_i), closed at the
//! ends by the symmetry (an even quantity has d = 0 at 0° and 180°; an odd one f'' = 0,
//! 2d₀ + d₁ = 3δ₀ and d_n−2 + 2d_n−1 = 3δ_n−2), so it is the periodic spline of the mirrored
//! data over the whole circle, C² across the fold too; solved once per Mach row by the
//! tridiagonal (Thomas) algorithm. All three are exact on data linear in α (an odd quantity's
//! through the origin); the monotone cubic adds no overshoot between nodes, the spline may (it
//! suits smooth data such as a Newtonian tabulation, where its error is O(h⁴) against the
//! others' O(h²) and O(h³)). The integrator is why the cubics are the scenario's defaults: an
//! oscillating platform crosses the α nodes twice per cycle, and at each jump of a derivative
//! of the right-hand side an embedded Runge-Kutta pair's error estimate breaks down and the
//! step collapses, the lower the derivative the worse (docs/validation.md, Cost, has the
//! measured work).
//! Locating a cell is O(1) on a uniform axis and a binary search (O(log n)) otherwise; a lookup
//! never allocates.
//!
//! CSV format (text, comma separated, one header line naming the columns in any order, then
//! one row per grid node, rows in any order; blank lines and lines starting with `#` are
//! ignored):
//!
//! ```text
//! # SARA capsule, modified Newtonian
//! alpha_deg,mach,c_a,c_n,c_m
//! 0,2,0.41,0,0
//! 5,2,0.40,0.11,-0.02
//! ...
//! ```
//!
//! | column | unit | meaning |
//! |---|---|---|
//! | `alpha_deg` | deg | angle of attack, 0 to 180 |
//! | `mach` | – | Mach number, ≥ 0 |
//! | `c_a` | – | axial force coefficient (positive towards the base) |
//! | `c_n` | – | normal force coefficient |
//! | `c_m` | – | pitching moment about the CG, positive nose-up |
//!
//! The distinct `alpha_deg` and `mach` values form the grid; every (α, M) pair must appear
//! exactly once. A pitch-damping table has the columns `alpha_deg,mach,c_mq` (`c_mq` being the
//! sum C_mq + C_mα̇ in the convention the scenario names). Units: α in degrees in files,
//! radians in the API.

use std::fmt;
use std::io::{self, Read, Write};

use super::{AeroCoefficients, AeroModel};
use crate::error::ModelFailure;

/// What a lookup does with a Mach number outside the table's grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MachPolicy {
    /// Use the value at the nearest Mach edge (constant extrapolation).
    #[default]
    Clamp,
    /// [`Table::try_coefficients`] returns [`MachOutOfRange`].
    Error,
}

/// How a table interpolates in α between its grid nodes (always linear in Mach: a flight
/// crosses each Mach node once, but each α node twice per oscillation cycle).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// Piecewise linear in α: slope kinks at every node.
    #[default]
    Linear,
    /// The monotone piecewise cubic (Fritsch-Carlson), C¹ in α (module docs).
    MonotoneCubic,
    /// The cubic spline, C² in α, closed by the body's symmetry at 0° and 180° (module docs).
    CubicSpline,
}

/// A Mach number outside the grid of a table whose policy is [`MachPolicy::Error`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MachOutOfRange {
    /// The Mach number asked for.
    pub mach: f64,
    /// Smallest Mach number of the grid.
    pub min: f64,
    /// Largest Mach number of the grid.
    pub max: f64,
}

impl fmt::Display for MachOutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", ModelFailure::from(*self))
    }
}

impl From<MachOutOfRange> for ModelFailure {
    fn from(e: MachOutOfRange) -> Self {
        Self::MachOutOfRange {
            mach: e.mach,
            min: e.min,
            max: e.max,
        }
    }
}

impl std::error::Error for MachOutOfRange {}

/// A rejected table: where (line of the CSV text, 1-based, and column) and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TableError {
    /// Line of the CSV text (1-based), when the problem is on one line.
    pub line: Option<usize>,
    /// Column name, when the problem is in one column.
    pub column: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl TableError {
    fn new(line: Option<usize>, column: Option<&str>, message: impl Into<String>) -> Self {
        Self {
            line,
            column: column.map(str::to_owned),
            message: message.into(),
        }
    }
}

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, &self.column) {
            (Some(l), Some(c)) => write!(f, "line {l}, column `{c}`: {}", self.message),
            (Some(l), None) => write!(f, "line {l}: {}", self.message),
            (None, Some(c)) => write!(f, "column `{c}`: {}", self.message),
            (None, None) => write!(f, "{}", self.message),
        }
    }
}

impl std::error::Error for TableError {}

/// How a tabulated quantity extends to negative α.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parity {
    /// f(−α) = f(α) (C_A, pitch damping).
    Even,
    /// f(−α) = −f(α) (C_N, C_m).
    Odd,
}

/// Largest |value| accepted for an odd quantity at α = 0° or 180°: an axisymmetric body has no
/// normal force or moment there, and the odd extension would jump by twice the value.
pub const ODD_AT_AXIS_TOLERANCE: f64 = 1e-4;

/// Distinct grid values closer than this (deg or Mach) are rejected as a likely typo.
pub const MIN_GRID_SPACING: f64 = 1e-6;

/// One grid axis: strictly increasing, finite points; O(1) cell location when uniform.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    points: Vec<f64>,
    /// (first point, 1 / spacing) when the points are uniformly spaced (to 1e-9 relative).
    uniform: Option<(f64, f64)>,
}

impl Axis {
    /// An axis from strictly increasing finite points (at least one). The error names the
    /// index of the first offending point.
    pub fn new(points: Vec<f64>) -> Result<Self, String> {
        if points.is_empty() {
            return Err("needs at least one point".into());
        }
        for (i, p) in points.iter().enumerate() {
            if !p.is_finite() {
                return Err(format!("point [{i}] is not finite ({p})"));
            }
        }
        for (i, w) in points.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(format!(
                    "points must be strictly increasing: [{}] = {} follows [{i}] = {}",
                    i + 1,
                    w[1],
                    w[0]
                ));
            }
        }
        let n = points.len();
        let uniform = if n >= 2 {
            let h = (points[n - 1] - points[0]) / (n - 1) as f64;
            let is_uniform = points
                .windows(2)
                .all(|w| ((w[1] - w[0]) - h).abs() <= 1e-9 * h);
            is_uniform.then(|| (points[0], 1.0 / h))
        } else {
            None
        };
        Ok(Self { points, uniform })
    }

    /// The grid points.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false (an axis has at least one point); for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// First point.
    pub fn first(&self) -> f64 {
        self.points[0]
    }

    /// Last point.
    pub fn last(&self) -> f64 {
        self.points[self.points.len() - 1]
    }

    /// The cell `i` and fraction `t` ∈ [0, 1] with `x = p[i] + t (p[i+1] − p[i])`, x clamped to
    /// the axis; `(0, 0.0)` on a one-point axis.
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let p = &self.points;
        let n = p.len();
        if n < 2 {
            return (0, 0.0);
        }
        if x.is_nan() || x <= p[0] {
            return (0, 0.0);
        }
        if x >= p[n - 1] {
            return (n - 2, 1.0);
        }
        let mut i = match self.uniform {
            Some((x0, inv_h)) => (((x - x0) * inv_h) as usize).min(n - 2),
            None => p.partition_point(|v| *v <= x).saturating_sub(1).min(n - 2),
        };
        // Rounding in the uniform estimate can land one cell off next to a node.
        if x < p[i] && i > 0 {
            i -= 1;
        } else if x > p[i + 1] && i + 2 < n {
            i += 1;
        }
        (i, (x - p[i]) / (p[i + 1] - p[i]))
    }
}

/// Folds any angle onto [0, π]: returns (|α| after wrapping to (−π, π], sign of α).
#[inline]
pub fn fold_alpha(alpha_rad: f64) -> (f64, f64) {
    // Fast path: the planar model hands over angles already wrapped to (−π, π].
    if alpha_rad.abs() <= std::f64::consts::PI {
        return if alpha_rad < 0.0 {
            (-alpha_rad, -1.0)
        } else {
            (alpha_rad, 1.0)
        };
    }
    let two_pi = std::f64::consts::TAU;
    let a = alpha_rad.rem_euclid(two_pi);
    if a > std::f64::consts::PI {
        (two_pi - a, -1.0)
    } else {
        (a, 1.0)
    }
}

/// K quantities on an (α ∈ [0°, 180°], M) grid with their α parities: the engine behind
/// [`Table`] (K = 3) and [`super::DampingTable`] (K = 1).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid<const K: usize> {
    alpha_deg: Axis,
    mach: Axis,
    /// values[j * n_alpha + i] at (alpha_deg[i], mach[j]).
    values: Vec<[f64; K]>,
    parity: [Parity; K],
    names: [&'static str; K],
    mach_policy: MachPolicy,
    interpolation: Interpolation,
    /// dvalue/dα (per degree) at each node, laid out as `values`; empty unless the
    /// interpolation is [`Interpolation::MonotoneCubic`].
    slopes: Vec<[f64; K]>,
}

/// The Fritsch-Butland slope at a node between secants `d0` (over width `h0`, before) and
/// `d1` (over `h1`, after): 0 unless they have the same sign.
fn monotone_slope(h0: f64, d0: f64, h1: f64, d1: f64) -> f64 {
    if d0 * d1 <= 0.0 {
        return 0.0;
    }
    let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
    (w1 + w2) / (w1 / d0 + w2 / d1)
}

/// The cubic Hermite interpolant on a cell of width `h` at fraction `t`.
#[inline]
fn hermite(f0: f64, d0: f64, f1: f64, d1: f64, h: f64, t: f64) -> f64 {
    let t2 = t * t;
    let t3 = t2 * t;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = 3.0 * t2 - 2.0 * t3;
    let h11 = t3 - t2;
    h00 * f0 + h10 * h * d0 + h01 * f1 + h11 * h * d1
}

impl<const K: usize> Grid<K> {
    /// A grid from its axes and values (Mach-major: `values[j * alpha_deg.len() + i]`).
    /// Checks: α strictly increasing from 0 to 180, Mach strictly increasing and ≥ 0, every
    /// value finite, odd quantities (near) zero at α = 0° and 180°.
    pub fn new(
        alpha_deg: Vec<f64>,
        mach: Vec<f64>,
        values: Vec<[f64; K]>,
        parity: [Parity; K],
        names: [&'static str; K],
        mach_policy: MachPolicy,
    ) -> Result<Self, TableError> {
        let alpha =
            Axis::new(alpha_deg).map_err(|m| TableError::new(None, Some("alpha_deg"), m))?;
        let mach_axis = Axis::new(mach).map_err(|m| TableError::new(None, Some("mach"), m))?;
        if alpha.len() < 2 || alpha.first().abs() > 1e-9 || (alpha.last() - 180.0).abs() > 1e-9 {
            return Err(TableError::new(
                None,
                Some("alpha_deg"),
                format!(
                    "the grid must run from 0 to 180 deg (negative angles follow by symmetry); \
                     got {} to {}",
                    alpha.first(),
                    alpha.last()
                ),
            ));
        }
        if mach_axis.first() < 0.0 {
            return Err(TableError::new(
                None,
                Some("mach"),
                format!("must be >= 0 (got {})", mach_axis.first()),
            ));
        }
        let (na, nm) = (alpha.len(), mach_axis.len());
        if values.len() != na * nm {
            return Err(TableError::new(
                None,
                None,
                format!(
                    "{} values for a {na} x {nm} grid (expected {})",
                    values.len(),
                    na * nm
                ),
            ));
        }
        for (k, v) in values.iter().enumerate() {
            let (i, j) = (k % na, k / na);
            for q in 0..K {
                if !v[q].is_finite() {
                    return Err(TableError::new(
                        None,
                        Some(names[q]),
                        format!(
                            "not finite ({}) at alpha_deg = {}, mach = {}",
                            v[q],
                            alpha.points()[i],
                            mach_axis.points()[j]
                        ),
                    ));
                }
                if parity[q] == Parity::Odd
                    && (i == 0 || i == na - 1)
                    && v[q].abs() > ODD_AT_AXIS_TOLERANCE
                {
                    return Err(TableError::new(
                        None,
                        Some(names[q]),
                        format!(
                            "must be 0 at alpha_deg = {} (axisymmetric body; the value for \
                             negative angles is its mirror image), got {} at mach = {}",
                            alpha.points()[i],
                            v[q],
                            mach_axis.points()[j]
                        ),
                    ));
                }
            }
        }
        Ok(Self {
            alpha_deg: alpha,
            mach: mach_axis,
            values,
            parity,
            names,
            mach_policy,
            interpolation: Interpolation::Linear,
            slopes: Vec::new(),
        })
    }

    /// The same grid interpolated in α as `interpolation` says.
    pub fn with_interpolation(mut self, interpolation: Interpolation) -> Self {
        self.set_interpolation(interpolation);
        self
    }

    /// Sets the interpolation in α (computing the cubic's node slopes once).
    pub fn set_interpolation(&mut self, interpolation: Interpolation) {
        self.interpolation = interpolation;
        self.slopes = match interpolation {
            Interpolation::Linear => Vec::new(),
            Interpolation::MonotoneCubic => self.monotone_slopes(),
            Interpolation::CubicSpline => self.spline_slopes(),
        };
    }

    /// The interpolation in α.
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }

    /// The Fritsch-Butland node slopes of every Mach row, the rows mirrored at 0° and 180°
    /// by the quantities' parities (module docs).
    fn monotone_slopes(&self) -> Vec<[f64; K]> {
        let a = self.alpha_deg.points();
        let na = a.len();
        let mut out = vec![[0.0; K]; self.values.len()];
        for j in 0..self.mach.len() {
            let row = &self.values[j * na..(j + 1) * na];
            for q in 0..K {
                let sign = match self.parity[q] {
                    Parity::Even => 1.0,
                    Parity::Odd => -1.0,
                };
                // the node value at index i, with the mirror images beyond the ends
                let f = |i: isize| -> f64 {
                    if i < 0 {
                        sign * row[(-i) as usize][q]
                    } else if i as usize >= na {
                        sign * row[2 * (na - 1) - i as usize][q]
                    } else {
                        row[i as usize][q]
                    }
                };
                let x = |i: isize| -> f64 {
                    if i < 0 {
                        -a[(-i) as usize]
                    } else if i as usize >= na {
                        2.0 * a[na - 1] - a[2 * (na - 1) - i as usize]
                    } else {
                        a[i as usize]
                    }
                };
                for i in 0..na as isize {
                    let (h0, h1) = (x(i) - x(i - 1), x(i + 1) - x(i));
                    let d0 = (f(i) - f(i - 1)) / h0;
                    let d1 = (f(i + 1) - f(i)) / h1;
                    out[j * na + i as usize][q] = monotone_slope(h0, d0, h1, d1);
                }
            }
        }
        out
    }

    /// The cubic spline's node slopes of every Mach row (module docs): the tridiagonal system
    /// of the C² conditions, closed by each quantity's parity, by the Thomas algorithm (the
    /// system is diagonally dominant, so no pivoting is needed).
    fn spline_slopes(&self) -> Vec<[f64; K]> {
        let a = self.alpha_deg.points();
        let na = a.len();
        let mut out = vec![[0.0; K]; self.values.len()];
        // sub-, main and super-diagonal and right-hand side of row i
        let (mut lo, mut di, mut up, mut rhs) =
            (vec![0.0; na], vec![0.0; na], vec![0.0; na], vec![0.0; na]);
        for j in 0..self.mach.len() {
            let row = &self.values[j * na..(j + 1) * na];
            for q in 0..K {
                let secant = |i: usize| (row[i + 1][q] - row[i][q]) / (a[i + 1] - a[i]);
                for i in 0..na {
                    (lo[i], di[i], up[i], rhs[i]) = if i == 0 || i == na - 1 {
                        match self.parity[q] {
                            Parity::Even => (0.0, 1.0, 0.0, 0.0),
                            Parity::Odd if i == 0 => (0.0, 2.0, 1.0, 3.0 * secant(0)),
                            Parity::Odd => (1.0, 2.0, 0.0, 3.0 * secant(na - 2)),
                        }
                    } else {
                        let (h0, h1) = (a[i] - a[i - 1], a[i + 1] - a[i]);
                        (
                            h1,
                            2.0 * (h0 + h1),
                            h0,
                            3.0 * (h1 * secant(i - 1) + h0 * secant(i)),
                        )
                    };
                }
                // forward elimination, back substitution
                for i in 1..na {
                    let w = lo[i] / di[i - 1];
                    di[i] -= w * up[i - 1];
                    rhs[i] -= w * rhs[i - 1];
                }
                let mut next = 0.0;
                for i in (0..na).rev() {
                    let d = (rhs[i] - up[i] * next) / di[i];
                    out[j * na + i][q] = d;
                    next = d;
                }
            }
        }
        out
    }

    /// Parses CSV text with the columns `alpha_deg`, `mach` and `names` (see the module docs).
    pub fn from_csv_str(
        text: &str,
        parity: [Parity; K],
        names: [&'static str; K],
    ) -> Result<Self, TableError> {
        parse_csv(text, parity, names)
    }

    /// The α grid, degrees.
    pub fn alpha_deg(&self) -> &[f64] {
        self.alpha_deg.points()
    }

    /// The Mach grid.
    pub fn mach(&self) -> &[f64] {
        self.mach.points()
    }

    /// Value at grid node (`alpha_deg[i]`, `mach[j]`).
    pub fn node(&self, i: usize, j: usize) -> [f64; K] {
        self.values[j * self.alpha_deg.len() + i]
    }

    /// Column names of the quantities.
    pub fn names(&self) -> [&'static str; K] {
        self.names
    }

    /// The out-of-range policy in Mach.
    pub fn mach_policy(&self) -> MachPolicy {
        self.mach_policy
    }

    /// Sets the out-of-range policy in Mach.
    pub fn set_mach_policy(&mut self, policy: MachPolicy) {
        self.mach_policy = policy;
    }

    /// Smallest and largest Mach number of the grid.
    pub fn mach_range(&self) -> (f64, f64) {
        (self.mach.first(), self.mach.last())
    }

    /// Ok when `mach` is inside the grid or the policy clamps.
    pub fn check_mach(&self, mach: f64) -> Result<(), MachOutOfRange> {
        let (min, max) = self.mach_range();
        if self.mach_policy == MachPolicy::Error && !(mach >= min && mach <= max) {
            return Err(MachOutOfRange { mach, min, max });
        }
        Ok(())
    }

    /// The interpolated values at (α, M), α any real (wrapped and folded), M clamped:
    /// linear in M, in α as [`Grid::interpolation`] says.
    #[inline]
    pub fn interpolate(&self, alpha_rad: f64, mach: f64) -> [f64; K] {
        let (a, sign) = fold_alpha(alpha_rad);
        let (i, t) = self.alpha_deg.locate(a.to_degrees());
        let na = self.alpha_deg.len();
        let (j, u) = self.mach.locate(mach);
        let mut out = [0.0; K];
        if self.interpolation != Interpolation::Linear {
            let pts = self.alpha_deg.points();
            let h = pts[i + 1] - pts[i];
            let cubic = |row: usize| -> [f64; K] {
                let (k0, k1) = (row * na + i, row * na + i + 1);
                let (v0, v1) = (&self.values[k0], &self.values[k1]);
                let (d0, d1) = (&self.slopes[k0], &self.slopes[k1]);
                std::array::from_fn(|q| hermite(v0[q], d0[q], v1[q], d1[q], h, t))
            };
            let lo = cubic(j);
            if self.mach.len() == 1 {
                out = lo;
            } else {
                let hi = cubic(j + 1);
                for q in 0..K {
                    out[q] = lo[q] + u * (hi[q] - lo[q]);
                }
            }
        } else if self.mach.len() == 1 {
            let (v0, v1) = (&self.values[i], &self.values[i + 1]);
            for q in 0..K {
                out[q] = v0[q] + t * (v1[q] - v0[q]);
            }
        } else {
            let (v00, v10) = (&self.values[j * na + i], &self.values[j * na + i + 1]);
            let (v01, v11) = (
                &self.values[(j + 1) * na + i],
                &self.values[(j + 1) * na + i + 1],
            );
            for q in 0..K {
                let lo = v00[q] + t * (v10[q] - v00[q]);
                let hi = v01[q] + t * (v11[q] - v01[q]);
                out[q] = lo + u * (hi - lo);
            }
        }
        for (o, p) in out.iter_mut().zip(&self.parity) {
            if *p == Parity::Odd {
                *o *= sign;
            }
        }
        out
    }

    /// Writes the grid as CSV text: `# `-prefixed `comments`, the header, then one row per
    /// node (Mach-major). Numbers use Rust's shortest round-trip form, so reading the text back
    /// gives the same table.
    pub fn write_csv(&self, w: &mut dyn Write, comments: &[String]) -> io::Result<()> {
        for c in comments {
            for line in c.lines() {
                writeln!(w, "# {line}")?;
            }
        }
        write!(w, "alpha_deg,mach")?;
        for n in self.names {
            write!(w, ",{n}")?;
        }
        writeln!(w)?;
        for (j, m) in self.mach.points().iter().enumerate() {
            for (i, a) in self.alpha_deg.points().iter().enumerate() {
                write!(w, "{a},{m}")?;
                for v in self.node(i, j) {
                    write!(w, ",{v}")?;
                }
                writeln!(w)?;
            }
        }
        Ok(())
    }
}

/// Parses the CSV text of a grid (see the module docs).
fn parse_csv<const K: usize>(
    text: &str,
    parity: [Parity; K],
    names: [&'static str; K],
) -> Result<Grid<K>, TableError> {
    let expected = || {
        let mut s = String::from("alpha_deg, mach");
        for n in names {
            s.push_str(", ");
            s.push_str(n);
        }
        s
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines
        .next()
        .ok_or_else(|| TableError::new(None, None, "no header line (the file is empty)"))?;
    // Position of each field in the header: 0 = alpha, 1 = mach, 2.. = names.
    let mut slot_of_field: Vec<usize> = Vec::new();
    let mut seen = vec![false; K + 2];
    for field in header.split(',') {
        let f = field.trim();
        let slot = if f == "alpha_deg" {
            0
        } else if f == "mach" {
            1
        } else if let Some(q) = names.iter().position(|n| *n == f) {
            q + 2
        } else {
            return Err(TableError::new(
                Some(header_line),
                Some(f),
                format!("unknown column (expected {})", expected()),
            ));
        };
        if seen[slot] {
            return Err(TableError::new(
                Some(header_line),
                Some(f),
                "column appears twice",
            ));
        }
        seen[slot] = true;
        slot_of_field.push(slot);
    }
    let all_names: Vec<&str> = ["alpha_deg", "mach"].into_iter().chain(names).collect();
    if let Some(missing) = seen.iter().position(|s| !s) {
        return Err(TableError::new(
            Some(header_line),
            Some(all_names[missing]),
            format!("missing column (expected {})", expected()),
        ));
    }

    struct Row<const K: usize> {
        line: usize,
        alpha: f64,
        mach: f64,
        values: [f64; K],
    }
    let mut rows: Vec<Row<K>> = Vec::new();
    for (line, l) in lines {
        let fields: Vec<&str> = l.split(',').map(str::trim).collect();
        if fields.len() != slot_of_field.len() {
            return Err(TableError::new(
                Some(line),
                None,
                format!(
                    "{} fields, but the header has {} columns",
                    fields.len(),
                    slot_of_field.len()
                ),
            ));
        }
        let mut slots = vec![0.0; K + 2];
        for (field, &slot) in fields.iter().zip(&slot_of_field) {
            let col = all_names[slot];
            let v: f64 = field.parse().map_err(|_| {
                TableError::new(Some(line), Some(col), format!("not a number ('{field}')"))
            })?;
            if !v.is_finite() {
                return Err(TableError::new(
                    Some(line),
                    Some(col),
                    format!("must be finite (got {field})"),
                ));
            }
            slots[slot] = v;
        }
        let (alpha, mach) = (slots[0], slots[1]);
        if !(0.0..=180.0).contains(&alpha) {
            return Err(TableError::new(
                Some(line),
                Some("alpha_deg"),
                format!("must be in [0, 180] (got {alpha}); negative angles follow by symmetry"),
            ));
        }
        if mach < 0.0 {
            return Err(TableError::new(
                Some(line),
                Some("mach"),
                format!("must be >= 0 (got {mach})"),
            ));
        }
        let mut values = [0.0; K];
        values.copy_from_slice(&slots[2..K + 2]);
        rows.push(Row {
            line,
            alpha,
            mach,
            values,
        });
    }
    if rows.is_empty() {
        return Err(TableError::new(None, None, "no data rows"));
    }

    // The distinct values of each axis, sorted, with the line that introduced each.
    let distinct = |key: &dyn Fn(&Row<K>) -> f64, col: &str| -> Result<Vec<f64>, TableError> {
        let mut v: Vec<(f64, usize)> = rows.iter().map(|r| (key(r), r.line)).collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        v.dedup_by(|b, a| a.0.total_cmp(&b.0).is_eq());
        for w in v.windows(2) {
            if w[1].0 - w[0].0 < MIN_GRID_SPACING {
                return Err(TableError::new(
                    Some(w[1].1),
                    Some(col),
                    format!(
                        "{} and {} (line {}) are distinct grid values closer than {MIN_GRID_SPACING}: a typo?",
                        w[1].0, w[0].0, w[0].1
                    ),
                ));
            }
        }
        Ok(v.into_iter().map(|(x, _)| x).collect())
    };
    let alphas = distinct(&|r| r.alpha, "alpha_deg")?;
    let machs = distinct(&|r| r.mach, "mach")?;
    let (na, nm) = (alphas.len(), machs.len());
    let mut filled: Vec<Option<usize>> = vec![None; na * nm];
    let mut values = vec![[0.0; K]; na * nm];
    for r in &rows {
        let i = alphas.partition_point(|a| *a < r.alpha);
        let j = machs.partition_point(|m| *m < r.mach);
        let k = j * na + i;
        if let Some(first) = filled[k] {
            return Err(TableError::new(
                Some(r.line),
                None,
                format!(
                    "duplicates line {first} (alpha_deg = {}, mach = {})",
                    r.alpha, r.mach
                ),
            ));
        }
        filled[k] = Some(r.line);
        values[k] = r.values;
    }
    if let Some(k) = filled.iter().position(Option::is_none) {
        return Err(TableError::new(
            None,
            None,
            format!(
                "incomplete grid: no row for alpha_deg = {}, mach = {} (every combination of \
                 the {na} angles and {nm} Mach numbers must be given)",
                alphas[k % na],
                machs[k / na]
            ),
        ));
    }
    // Odd values at the axis, reported with their line.
    for (q, p) in parity.iter().enumerate() {
        if *p != Parity::Odd {
            continue;
        }
        for j in 0..nm {
            for i in [0, na - 1] {
                let v = values[j * na + i][q];
                if v.abs() > ODD_AT_AXIS_TOLERANCE {
                    return Err(TableError::new(
                        filled[j * na + i],
                        Some(names[q]),
                        format!(
                            "must be 0 at alpha_deg = {} (axisymmetric body; the value for \
                             negative angles is its mirror image), got {v}",
                            alphas[i]
                        ),
                    ));
                }
            }
        }
    }
    Grid::new(alphas, machs, values, parity, names, MachPolicy::Clamp)
}

/// Static aerodynamic coefficients C_A, C_N, C_m tabulated in (α ∈ [0°, 180°], M).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    grid: Grid<3>,
}

/// Column names of an aerodynamic table, after `alpha_deg` and `mach`.
pub const AERO_COLUMNS: [&str; 3] = ["c_a", "c_n", "c_m"];
const AERO_PARITY: [Parity; 3] = [Parity::Even, Parity::Odd, Parity::Odd];

impl Table {
    /// A table from its grid and coefficients, Mach-major (`values[j * alpha_deg.len() + i]`
    /// at (`alpha_deg[i]`, `mach[j]`)). See [`Grid::new`] for the checks.
    pub fn new(
        alpha_deg: Vec<f64>,
        mach: Vec<f64>,
        values: &[AeroCoefficients],
        mach_policy: MachPolicy,
    ) -> Result<Self, TableError> {
        let v = values
            .iter()
            .map(|c| [c.axial, c.normal, c.moment])
            .collect();
        Ok(Self {
            grid: Grid::new(alpha_deg, mach, v, AERO_PARITY, AERO_COLUMNS, mach_policy)?,
        })
    }

    /// Parses CSV text with the columns `alpha_deg,mach,c_a,c_n,c_m` (module docs). The policy
    /// is [`MachPolicy::Clamp`]; change it with [`Table::with_mach_policy`].
    pub fn from_csv_str(text: &str) -> Result<Self, TableError> {
        Ok(Self {
            grid: Grid::from_csv_str(text, AERO_PARITY, AERO_COLUMNS)?,
        })
    }

    /// Reads CSV text from any reader (see [`Table::from_csv_str`]).
    pub fn from_reader(mut reader: impl Read) -> Result<Self, TableError> {
        let mut text = String::new();
        reader
            .read_to_string(&mut text)
            .map_err(|e| TableError::new(None, None, format!("cannot read the table: {e}")))?;
        Self::from_csv_str(&text)
    }

    /// The same table with another out-of-range policy.
    pub fn with_mach_policy(mut self, policy: MachPolicy) -> Self {
        self.grid.set_mach_policy(policy);
        self
    }

    /// The same table interpolated in α as `interpolation` says (module docs).
    pub fn with_interpolation(mut self, interpolation: Interpolation) -> Self {
        self.grid.set_interpolation(interpolation);
        self
    }

    /// The underlying grid (axes, nodes, policy).
    pub fn grid(&self) -> &Grid<3> {
        &self.grid
    }

    /// Coefficients at node (`alpha_deg[i]`, `mach[j]`).
    pub fn node(&self, i: usize, j: usize) -> AeroCoefficients {
        let [axial, normal, moment] = self.grid.node(i, j);
        AeroCoefficients {
            axial,
            normal,
            moment,
        }
    }

    /// Coefficients at (α, M) under the table's Mach policy.
    pub fn try_coefficients(
        &self,
        alpha_rad: f64,
        mach: f64,
    ) -> Result<AeroCoefficients, MachOutOfRange> {
        self.grid.check_mach(mach)?;
        Ok(self.coefficients(alpha_rad, mach))
    }

    /// Writes the table as CSV text (`alpha_deg,mach,c_a,c_n,c_m`) after `# ` comment lines.
    pub fn write_csv(&self, w: &mut dyn Write, comments: &[String]) -> io::Result<()> {
        self.grid.write_csv(w, comments)
    }
}

impl AeroModel for Table {
    /// Bilinear interpolation, Mach clamped to the grid whatever the policy.
    #[inline]
    fn coefficients(&self, alpha_rad: f64, mach: f64) -> AeroCoefficients {
        let [axial, normal, moment] = self.grid.interpolate(alpha_rad, mach);
        AeroCoefficients {
            axial,
            normal,
            moment,
        }
    }
}

#[cfg(test)]
mod tests;
