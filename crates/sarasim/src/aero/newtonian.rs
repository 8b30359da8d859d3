//! Modified Newtonian aerodynamics of an axisymmetric profile, integrated over panels, for
//! every angle of attack from 0° to 180° (the paper's "known method for axisymmetric bodies",
//! §6, after eq 17).
//!
//! **Pressure.** On a surface element with outward normal n̂ facing the flow,
//! Cp = Cp_max (−V̂·n̂)², and Cp = 0 where −V̂·n̂ ≤ 0 (shadow). For a surface of revolution
//! with local slope θ_b (sin θ_b = dr/ds, cos θ_b = dx/ds along the profile from the nose) and
//! meridian angle φ (0 on the windward side) this is Bertin's eqs 6.7-6.8:
//! −V̂·n̂ = cos α sin θ_b + sin α cos θ_b cos φ.
//! Cp_max is 2 (classical) or, in modified Newtonian flow, the stagnation pressure coefficient
//! behind a normal shock (Rayleigh pitot):
//! Cp_max = 2/(γM²) (p₀₂/p∞ − 1),
//! p₀₂/p∞ = [(γ+1)²M²/(4γM² − 2(γ−1))]^(γ/(γ−1)) (1 − γ + 2γM²)/(γ+1) for M ≥ 1;
//! below M = 1 the isentropic stagnation value (1 + (γ−1)M²/2)^(γ/(γ−1)), which joins
//! continuously at M = 1 (Newtonian theory means nothing there; the value only keeps a
//! tabulation defined). Cp_max → 1.839 as M → ∞ for γ = 1.4.
//!
//! **Body.** The profile is a polyline of points (x, r), x along the axis from the nose towards
//! the base. A profile that ends off the axis is closed by flat disks (the base disk, windward
//! for α > 90°; a flat nose face). Each straight piece is a conical frustum; on it the normal,
//! and so Cp, depends on φ only, and the integrals along the generator are exact:
//! ∫r ds, ∫r x ds, ∫r² ds. Curved parts (the spherical nose of [`Profile::sphere_cone`]) are
//! split into `nose_panels` chords. In φ, `meridian_panels` uniform panels cover [0, π] (the
//! flow is symmetric about the pitch plane); each panel is clipped to the wetted arc of its
//! frustum (the shadow boundary cos φ = −cot α tan θ_b is found exactly) and integrated with
//! 2-point Gauss-Legendre, so the quadrature converges at fourth order in the panel size
//! despite the kink at the shadow line.
//!
//! **Loads** (sarasim's axes, [`super`]): with dA = r ds dφ,
//! - C_A = (1/S) ∫ Cp sin θ_b dA
//! - C_N = (1/S) ∫ Cp cos θ_b cos φ dA
//! - C_m = (1/(S l)) ∫ Cp cos φ [(x_cg − x) cos θ_b − r sin θ_b] dA  (positive nose-up)
//!
//! Limits: local inclination only (no shock interaction, no shading of one part of the body
//! by another, which matters for concave profiles); no base pressure (Cp = 0 in the shadow),
//! so C_A is a forebody value; no viscous or rarefied effects (the sine-squared bridging of
//! docs/references.md §3 is not implemented, since coefficients are functions of (α, M) only).
//! Meaningful for M ≳ 3; below that it is an extrapolation.
//!
//! References: Bertin, Hypersonic Aerothermodynamics (1994) eqs 6.7-6.8; Clark & Trimmer cone
//! closed forms; docs/references.md §3. Units: SI, radians (degrees only in table grids).

use std::f64::consts::PI;
use std::io::{self, Write};

use super::table::{MachPolicy, Table, TableError};
use super::{AeroCoefficients, AeroModel};

/// The stagnation pressure coefficient model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CpMax {
    /// Modified Newtonian: Cp_max(M) behind a normal shock (Rayleigh pitot) with ratio of
    /// specific heats `gamma` (isentropic below M = 1).
    Modified {
        /// Ratio of specific heats γ (1.4 for air).
        gamma: f64,
    },
    /// Classical Newtonian: Cp_max = 2.
    Classical,
}

impl Default for CpMax {
    fn default() -> Self {
        CpMax::Modified { gamma: 1.4 }
    }
}

impl CpMax {
    /// Cp_max at Mach `mach` (any M ≥ 0, including +∞).
    pub fn at(&self, mach: f64) -> f64 {
        match *self {
            CpMax::Classical => 2.0,
            CpMax::Modified { gamma } => stagnation_cp(mach, gamma),
        }
    }
}

/// Stagnation pressure coefficient (p₀ − p∞)/q∞ at Mach `mach`: Rayleigh pitot formula for
/// M ≥ 1, isentropic below, the M → ∞ limit (4/(γ+1)) [(γ+1)²/(4γ)]^(γ/(γ−1)) for infinite M.
pub fn stagnation_cp(mach: f64, gamma: f64) -> f64 {
    let g = gamma;
    let e = g / (g - 1.0);
    if mach.is_infinite() {
        return 4.0 / (g + 1.0) * ((g + 1.0).powi(2) / (4.0 * g)).powf(e);
    }
    let m2 = mach * mach;
    if mach >= 1.0 {
        let p02 = ((g + 1.0).powi(2) * m2 / (4.0 * g * m2 - 2.0 * (g - 1.0))).powf(e)
            * (1.0 - g + 2.0 * g * m2)
            / (g + 1.0);
        2.0 / (g * m2) * (p02 - 1.0)
    } else if mach > 1e-8 {
        // (1 + x)^e − 1 without cancellation at small M.
        2.0 / (g * m2) * (e * (0.5 * (g - 1.0) * m2).ln_1p()).exp_m1()
    } else {
        1.0 // the M → 0 limit (1 + M²/4 + O(M⁴))
    }
}

/// One straight piece of the profile, with the exact generator integrals.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Segment {
    sin_t: f64,
    cos_t: f64,
    /// ∫ r ds
    i_r: f64,
    /// ∫ r x ds
    i_rx: f64,
    /// ∫ r² ds
    i_rr: f64,
}

impl Segment {
    fn new((x1, r1): (f64, f64), (x2, r2): (f64, f64)) -> Self {
        let (dx, dr) = (x2 - x1, r2 - r1);
        let s = dx.hypot(dr);
        Self {
            sin_t: dr / s,
            cos_t: dx / s,
            i_r: s * 0.5 * (r1 + r2),
            i_rx: s * (r1 * x1 + 0.5 * (r1 * dx + x1 * dr) + dr * dx / 3.0),
            i_rr: s * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0,
        }
    }
}

/// An axisymmetric body: its profile points (x, r) from the nose, m, and the frusta between
/// them.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    points: Vec<(f64, f64)>,
    segments: Vec<Segment>,
}

/// Parameters of a sphere-cone: a spherical nose tangent to a cone that runs to the base
/// radius, an optional cylinder up to `length_m`, and a flat base. When the nose sphere reaches
/// the base radius before the tangent point (r_n cos δ ≥ r_b), the forebody is a spherical cap
/// cut at r_b (a capsule heat shield) and δ is not used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereCone {
    /// Nose radius r_n, m.
    pub nose_radius_m: f64,
    /// Cone half-angle δ, rad, in [0, π/2).
    pub cone_half_angle_rad: f64,
    /// Base (maximum) radius r_b, m.
    pub base_radius_m: f64,
    /// Overall length from the nose to the base, m; `None` puts the base at the end of the
    /// forebody.
    pub length_m: Option<f64>,
}

impl Profile {
    /// A closed body from profile points (x, r) from the nose: flat disks close the ends that
    /// are off the axis (the base disk and, if the first point has r > 0, a flat nose face).
    pub fn from_points(points: &[(f64, f64)]) -> Result<Self, String> {
        Self::check(points)?;
        let mut p = Vec::with_capacity(points.len() + 2);
        if points[0].1 > 0.0 {
            p.push((points[0].0, 0.0));
        }
        p.extend_from_slice(points);
        let last = points[points.len() - 1];
        if last.1 > 0.0 {
            p.push((last.0, 0.0));
        }
        Ok(Self::build(p))
    }

    /// The lateral surface only, without end disks (to compare with closed forms that leave
    /// the ends out, or to add base pressure separately).
    pub fn open(points: &[(f64, f64)]) -> Result<Self, String> {
        Self::check(points)?;
        Ok(Self::build(points.to_vec()))
    }

    /// A sphere-cone (see [`SphereCone`]) with `nose_panels` chords on the nose arc, closed by
    /// the flat base.
    pub fn sphere_cone(g: &SphereCone, nose_panels: usize) -> Result<Self, String> {
        let (rn, d, rb) = (g.nose_radius_m, g.cone_half_angle_rad, g.base_radius_m);
        if !(rn.is_finite() && rn > 0.0) {
            return Err(format!("nose radius must be > 0 (got {rn})"));
        }
        if !(rb.is_finite() && rb > 0.0) {
            return Err(format!("base radius must be > 0 (got {rb})"));
        }
        if !(d.is_finite() && (0.0..PI / 2.0).contains(&d)) {
            return Err(format!(
                "cone half-angle must be in [0, 90) deg (got {} deg); give a flat face as profile points",
                d.to_degrees()
            ));
        }
        if nose_panels == 0 {
            return Err("nose_panels must be >= 1".into());
        }
        let cap = rn * d.cos() >= rb;
        let psi_end = if cap { (rb / rn).asin() } else { PI / 2.0 - d };
        let mut pts: Vec<(f64, f64)> = (0..=nose_panels)
            .map(|k| {
                let psi = psi_end * k as f64 / nose_panels as f64;
                (rn * (1.0 - psi.cos()), rn * psi.sin())
            })
            .collect();
        if !cap {
            if d <= 0.0 {
                return Err(format!(
                    "a 0 deg cone never widens from the nose radius {rn} m to the base radius {rb} m"
                ));
            }
            let (xt, rt) = pts[pts.len() - 1];
            pts.push((xt + (rb - rt) / d.tan(), rb));
        }
        let x_end = pts[pts.len() - 1].0;
        if let Some(l) = g.length_m {
            if !(l.is_finite() && l > 0.0) {
                return Err(format!("length must be > 0 (got {l})"));
            }
            if l < x_end - 1e-9 * x_end.max(1.0) {
                return Err(format!(
                    "length {l} m is shorter than the forebody ({x_end:.6} m from the nose to \
                     the base radius)"
                ));
            }
            if l > x_end + 1e-9 * x_end.max(1.0) {
                pts.push((l, rb));
            }
        }
        Self::from_points(&pts)
    }

    fn check(points: &[(f64, f64)]) -> Result<(), String> {
        if points.len() < 2 {
            return Err("needs at least two profile points".into());
        }
        for (i, (x, r)) in points.iter().enumerate() {
            if !(x.is_finite() && r.is_finite()) {
                return Err(format!("point [{i}] is not finite ({x}, {r})"));
            }
            if *r < 0.0 {
                return Err(format!("point [{i}]: radius must be >= 0 (got {r})"));
            }
            if *r <= 0.0 && i > 0 && i + 1 < points.len() {
                return Err(format!(
                    "point [{i}]: only the first and last points may lie on the axis"
                ));
            }
        }
        for (i, w) in points.windows(2).enumerate() {
            if (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1) <= 0.0 {
                return Err(format!("points [{i}] and [{}] coincide", i + 1));
            }
        }
        Ok(())
    }

    fn build(points: Vec<(f64, f64)>) -> Self {
        let segments = points
            .windows(2)
            .map(|w| Segment::new(w[0], w[1]))
            .collect();
        Self { points, segments }
    }

    /// The profile points, including the closing points on the axis.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// Wetted area of the whole surface, m² (2π ∫ r ds).
    pub fn surface_area_m2(&self) -> f64 {
        2.0 * PI * self.segments.iter().map(|s| s.i_r).sum::<f64>()
    }
}

/// ∫₀^{2π} η² dφ and ∫₀^{2π} η² cos φ dφ over the wetted part of a frustum, η = a + b cos φ > 0,
/// with `n` uniform panels on [0, π] clipped to the wetted arc, 2-point Gauss on each.
#[inline]
fn meridian_integrals(a: f64, b: f64, n: usize) -> (f64, f64) {
    // Wetted arc [lo, hi] within [0, π].
    let (lo, hi) = if b == 0.0 {
        if a > 0.0 {
            (0.0, PI)
        } else {
            return (0.0, 0.0);
        }
    } else {
        let c = -a / b;
        if b > 0.0 {
            if c <= -1.0 {
                (0.0, PI)
            } else if c >= 1.0 {
                return (0.0, 0.0);
            } else {
                (0.0, c.acos())
            }
        } else if c >= 1.0 {
            (0.0, PI)
        } else if c <= -1.0 {
            return (0.0, 0.0);
        } else {
            (c.acos(), PI)
        }
    };
    let h = PI / n as f64;
    let g = 0.5 / 3f64.sqrt();
    let (mut j0, mut j1) = (0.0, 0.0);
    let first = ((lo / h) as usize).min(n - 1);
    for k in first..n {
        let p0 = (k as f64 * h).max(lo);
        let p1 = ((k + 1) as f64 * h).min(hi);
        if p1 <= p0 {
            if k as f64 * h >= hi {
                break;
            }
            continue;
        }
        let (mid, len) = (0.5 * (p0 + p1), p1 - p0);
        for phi in [mid - g * len, mid + g * len] {
            let c = phi.cos();
            let eta = a + b * c;
            let f = 0.5 * len * eta * eta;
            j0 += f;
            j1 += f * c;
        }
    }
    (2.0 * j0, 2.0 * j1)
}

/// Modified Newtonian model of an axisymmetric body about its CG.
#[derive(Clone, Debug, PartialEq)]
pub struct Newtonian {
    /// The body.
    pub profile: Profile,
    /// Stagnation pressure coefficient model.
    pub cp_max: CpMax,
    /// Reference area S, m².
    pub reference_area_m2: f64,
    /// Reference length l, m.
    pub reference_length_m: f64,
    /// CG distance from the nose (the profile's x origin), m.
    pub cg_from_nose_m: f64,
    /// Panels in φ over [0, π] (≥ 1).
    pub meridian_panels: usize,
}

impl Newtonian {
    /// Coefficients at angle of attack `alpha_rad` for Cp_max = 1 (the loads are proportional
    /// to Cp_max, so any Mach number is this times [`CpMax::at`]). Any real α.
    pub fn unit_coefficients(&self, alpha_rad: f64) -> AeroCoefficients {
        let (sa, ca) = alpha_rad.sin_cos();
        let n = self.meridian_panels.max(1);
        let xcg = self.cg_from_nose_m;
        let (mut c_a, mut c_n, mut c_m) = (0.0, 0.0, 0.0);
        for s in &self.profile.segments {
            let (j0, j1) = meridian_integrals(ca * s.sin_t, sa * s.cos_t, n);
            c_a += s.sin_t * s.i_r * j0;
            c_n += s.cos_t * s.i_r * j1;
            c_m += j1 * (s.cos_t * (xcg * s.i_r - s.i_rx) - s.sin_t * s.i_rr);
        }
        let sref = self.reference_area_m2;
        AeroCoefficients {
            axial: c_a / sref,
            normal: c_n / sref,
            moment: c_m / (sref * self.reference_length_m),
        }
    }

    /// A short description of the model, one item per line (for table file headers).
    pub fn describe(&self) -> Vec<String> {
        let cp = match self.cp_max {
            CpMax::Classical => "classical Newtonian, Cp_max = 2".to_string(),
            CpMax::Modified { gamma } => {
                format!("modified Newtonian, Cp_max(M) Rayleigh pitot, gamma = {gamma}")
            }
        };
        let pts: Vec<String> = self
            .profile
            .points
            .iter()
            .map(|(x, r)| format!("({x:.6}, {r:.6})"))
            .collect();
        vec![
            format!("sarasim aerodynamic table: {cp}"),
            format!(
                "reference area {} m2, reference length {} m, CG {} m from the nose, {} meridian panels",
                self.reference_area_m2,
                self.reference_length_m,
                self.cg_from_nose_m,
                self.meridian_panels
            ),
            format!("profile (x_m, r_m): {}", pts.join(" ")),
            "columns: alpha_deg [0,180], mach, c_a (towards the base), c_n, c_m (about the CG, nose-up)"
                .to_string(),
        ]
    }
}

impl AeroModel for Newtonian {
    /// Direct panel integration (slow: use [`NewtonianTable`] in runs).
    fn coefficients(&self, alpha_rad: f64, mach: f64) -> AeroCoefficients {
        let c = self.unit_coefficients(alpha_rad);
        let k = self.cp_max.at(mach);
        AeroCoefficients {
            axial: k * c.axial,
            normal: k * c.normal,
            moment: k * c.moment,
        }
    }
}

/// The α grid 0, step, 2 step, ..., 180 degrees; `None` unless `step_deg` divides 180.
pub fn uniform_alpha_deg(step_deg: f64) -> Option<Vec<f64>> {
    if !(step_deg.is_finite() && step_deg > 0.0) {
        return None;
    }
    let n = (180.0 / step_deg).round();
    if n < 1.0 || (n * step_deg - 180.0).abs() > 1e-9 * 180.0 {
        return None;
    }
    let n = n as usize;
    Some(
        (0..=n)
            .map(|k| if k == n { 180.0 } else { k as f64 * step_deg })
            .collect(),
    )
}

/// A Newtonian model and its tabulation in (α, M): runs interpolate the table.
#[derive(Clone, Debug, PartialEq)]
pub struct NewtonianTable {
    /// The model the table was generated from.
    pub model: Newtonian,
    /// The tabulated coefficients.
    pub table: Table,
}

impl NewtonianTable {
    /// Tabulates `model` on the grid `alpha_deg` (0 to 180, increasing) × `mach` (increasing).
    /// One panel integration per angle; Mach only scales by Cp_max(M).
    pub fn new(
        model: Newtonian,
        alpha_deg: &[f64],
        mach: &[f64],
        mach_policy: MachPolicy,
    ) -> Result<Self, TableError> {
        let unit: Vec<AeroCoefficients> = alpha_deg
            .iter()
            .map(|a| model.unit_coefficients(a.to_radians()))
            .collect();
        let mut values = Vec::with_capacity(unit.len() * mach.len());
        for m in mach {
            let k = model.cp_max.at(*m);
            values.extend(unit.iter().map(|c| AeroCoefficients {
                axial: k * c.axial,
                normal: k * c.normal,
                moment: k * c.moment,
            }));
        }
        let table = Table::new(alpha_deg.to_vec(), mach.to_vec(), &values, mach_policy)?;
        Ok(Self { model, table })
    }

    /// Writes the table as CSV text (`alpha_deg,mach,c_a,c_n,c_m`), headed by `#` comments
    /// describing the model; [`Table::from_csv_str`] reads it back.
    pub fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        self.table.write_csv(w, &self.model.describe())
    }
}

#[cfg(test)]
mod tests;
