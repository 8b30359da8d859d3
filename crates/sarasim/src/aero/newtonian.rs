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
mod tests {
    use super::*;

    const DEG: f64 = PI / 180.0;

    fn model(profile: Profile, sref: f64, lref: f64, xcg: f64, cp: CpMax, n: usize) -> Newtonian {
        Newtonian {
            profile,
            cp_max: cp,
            reference_area_m2: sref,
            reference_length_m: lref,
            cg_from_nose_m: xcg,
            meridian_panels: n,
        }
    }

    fn rel(a: f64, b: f64, scale: f64) -> f64 {
        (a - b).abs() / scale.abs().max(1e-300)
    }

    #[test]
    fn cp_max_matches_rayleigh_pitot_values() {
        let cp = CpMax::default();
        for (m, want) in [
            (1.5, 1.532),
            (2.0, 1.657),
            (3.0, 1.756),
            (5.0, 1.809),
            (10.0, 1.832),
            (f64::INFINITY, 1.839),
        ] {
            let got = cp.at(m);
            assert!((got - want).abs() <= 5e-4, "M {m}: {got}");
        }
        // The limit is approached by large finite M, and both branches meet at M = 1.
        assert!((cp.at(1e6) - cp.at(f64::INFINITY)).abs() < 1e-9);
        assert!((cp.at(1.0 - 1e-9) - cp.at(1.0)).abs() < 1e-7);
        assert!((cp.at(0.0) - 1.0).abs() < 1e-15);
        // Incompressible limit 1 + M²/4 + (2 − γ)M⁴/24, without cancellation at small M.
        for m in [1e-6_f64, 1e-3, 0.05] {
            let series = 1.0 + m * m / 4.0 + (2.0 - 1.4) * m.powi(4) / 24.0;
            assert!((cp.at(m) - series).abs() < 1e-9, "M {m}");
        }
        assert!((CpMax::Classical.at(7.0) - 2.0).abs() < 1e-15);
    }

    /// Clark & Trimmer lateral-surface closed forms for Cp_max = 2 (docs/references.md §3).
    fn clark_trimmer(delta: f64, alpha: f64, t0: f64) -> (f64, f64) {
        let (sa, ca) = alpha.sin_cos();
        let (sd, cd) = delta.sin_cos();
        let q = 2.0 * ca * ca * sd * sd + sa * sa * cd * cd;
        if alpha <= delta {
            (
                t0 * PI * ca * sa * sd * cd,
                t0 * (PI * delta.tan() / 2.0) * q,
            )
        } else {
            // Clamped: at α = π − δ rounding puts the arguments just outside their domains.
            let k = PI / 2.0 + (delta.tan() / alpha.tan()).clamp(-1.0, 1.0).asin();
            let w = (sa * sa - sd * sd).max(0.0).sqrt();
            let cn = t0
                * (ca * sa * sd * cd * k
                    + (2.0 * sa * sa * cd * cd + sd * sd * ca * ca) / (3.0 * sa * cd) * w);
            let cax = t0 * (delta.tan() / 2.0) * (q * k + 3.0 * ca * sd * w);
            (cn, cax)
        }
    }

    #[test]
    fn cone_and_frustum_match_clark_trimmer_closed_forms() {
        let rb = 0.5;
        let sref = PI * rb * rb;
        for (delta_deg, xi) in [(15.0_f64, 0.0), (10.0, 0.4), (30.0, 0.2)] {
            let delta = delta_deg * DEG;
            let rn = xi * rb;
            let len = (rb - rn) / delta.tan();
            let m = model(
                Profile::open(&[(0.0, rn), (len, rb)]).unwrap(),
                sref,
                1.0,
                0.0,
                CpMax::Classical,
                36,
            );
            let t0 = 2.0 * len * rb * (1.0 + xi) / sref;
            let alphas = [0.0, 3.0, 0.5 * delta_deg, delta_deg, 20.0, 40.0, 60.0, 90.0]
                .into_iter()
                .chain([120.0, 150.0, 180.0 - delta_deg]);
            for a_deg in alphas {
                let a = a_deg * DEG;
                let (cn, ca) = clark_trimmer(delta, a, t0);
                let got = m.unit_coefficients(a);
                // Cp_max = 1 in unit_coefficients: the closed forms are for Cp_max = 2.
                // At α = π − δ everything vanishes: compare against the coefficient scale t₀.
                let scale = ca.abs().max(cn.abs()).max(1e-3 * t0);
                assert!(
                    rel(2.0 * got.normal, cn, scale) < 1e-3,
                    "delta {delta_deg} xi {xi} alpha {a_deg}: C_N {} vs {cn}",
                    2.0 * got.normal
                );
                assert!(
                    rel(2.0 * got.axial, ca, scale) < 1e-3,
                    "delta {delta_deg} xi {xi} alpha {a_deg}: C_A {} vs {ca}",
                    2.0 * got.axial
                );
            }
            // Beyond π − δ the lateral surface is all in shadow.
            let c = m.unit_coefficients((180.0 - 0.5 * delta_deg) * DEG);
            assert!(c.axial.abs() < 1e-15 && c.normal.abs() < 1e-15);
        }
    }

    #[test]
    fn sharp_cone_centre_of_pressure_is_two_thirds_over_cos_squared() {
        // Newtonian sharp cone: x_cp = 2L/(3 cos²δ) from the apex, at every wetted α.
        let (delta, len) = (12.0 * DEG, 1.5);
        let rb = len * delta.tan();
        let m = model(
            Profile::from_points(&[(0.0, 0.0), (len, rb)]).unwrap(),
            PI * rb * rb,
            1.0,
            0.0,
            CpMax::default(),
            36,
        );
        let want = 2.0 * len / (3.0 * delta.cos().powi(2));
        for a_deg in [1.0, 8.0, 30.0, 70.0] {
            let c = m.coefficients(a_deg * DEG, 6.0);
            let xcp = -c.moment * 1.0 / c.normal;
            assert!(
                rel(xcp, want, want) < 1e-9,
                "alpha {a_deg}: {xcp} vs {want}"
            );
        }
    }

    #[test]
    fn base_disk_is_windward_beyond_90_degrees() {
        let (delta, rb) = (15.0 * DEG, 0.5);
        let len = rb / delta.tan();
        let sref = PI * rb * rb;
        let closed = model(
            Profile::from_points(&[(0.0, 0.0), (len, rb)]).unwrap(),
            sref,
            1.0,
            0.3,
            CpMax::Classical,
            36,
        );
        let open = Newtonian {
            profile: Profile::open(&[(0.0, 0.0), (len, rb)]).unwrap(),
            ..closed.clone()
        };
        for a_deg in [0.0, 45.0, 90.0] {
            let (c, o) = (
                closed.unit_coefficients(a_deg * DEG),
                open.unit_coefficients(a_deg * DEG),
            );
            assert!((c.axial - o.axial).abs() < 1e-14 && (c.normal - o.normal).abs() < 1e-14);
        }
        for a_deg in [100.0, 120.0, 150.0, 180.0] {
            let a: f64 = a_deg * DEG;
            let (c, o) = (closed.unit_coefficients(a), open.unit_coefficients(a));
            // Flat disk of area S: Cp = Cp_max cos²α over it, pushing towards the nose, and
            // no moment (uniform pressure, force through the axis).
            assert!(
                (c.axial - o.axial + a.cos().powi(2)).abs() < 1e-12,
                "alpha {a_deg}"
            );
            assert!((c.normal - o.normal).abs() < 1e-12);
            assert!((c.moment - o.moment).abs() < 1e-12);
        }
        // Base first: only the disk is wetted, C_A = −Cp_max (= 2, classical).
        let c = closed.coefficients(PI, f64::INFINITY);
        assert!((c.axial + 2.0).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn cylinder_in_crossflow_has_newtonian_four_thirds() {
        // C_N = (4/3)(Cp_max/2) on the projected area 2 R L at α = 90°.
        let (r, len) = (0.4, 2.0);
        let m = model(
            Profile::open(&[(0.0, r), (len, r)]).unwrap(),
            2.0 * r * len,
            len,
            0.5 * len,
            CpMax::Classical,
            36,
        );
        let c = m.unit_coefficients(90.0 * DEG);
        assert!(
            rel(2.0 * c.normal, 4.0 / 3.0, 1.0) < 1e-6,
            "{}",
            2.0 * c.normal
        );
        assert!(c.axial.abs() < 1e-15 && c.moment.abs() < 1e-12);
    }

    fn cap_profile(radius: f64, theta_c: f64, n: usize) -> Profile {
        let pts: Vec<(f64, f64)> = (0..=n)
            .map(|k| {
                let psi = theta_c * k as f64 / n as f64;
                (radius * (1.0 - psi.cos()), radius * psi.sin())
            })
            .collect();
        Profile::open(&pts).unwrap()
    }

    #[test]
    fn spherical_cap_matches_closed_form_and_has_no_moment_about_centre() {
        let (rn, tc) = (2.0, 25.0 * DEG);
        let sref = PI * (rn * tc.sin()).powi(2);
        let cp = CpMax::default();
        let kmax = cp.at(f64::INFINITY);
        let m = model(cap_profile(rn, tc, 64), sref, 1.0, rn, cp, 36);
        for a_deg in [0.0, 10.0, 30.0, 50.0, 65.0] {
            let a: f64 = a_deg * DEG;
            let (sa, ca, st, ct) = (a.sin(), a.cos(), tc.sin(), tc.cos());
            let want_a =
                kmax * (ca * ca * (1.0 - ct.powi(4)) / (2.0 * st * st) + sa * sa * st * st / 4.0);
            let want_n = kmax * sa * ca * st * st / 2.0;
            let c = m.coefficients(a, f64::INFINITY);
            assert!(
                rel(c.axial, want_a, want_a) < 1e-3,
                "alpha {a_deg}: {} vs {want_a}",
                c.axial
            );
            assert!(
                rel(c.normal, want_n, want_a) < 1e-3,
                "alpha {a_deg}: {}",
                c.normal
            );
            // Every normal passes through the centre (x = r_n): no moment about it.
            assert!(
                c.moment.abs() < 1e-3 * want_a,
                "alpha {a_deg}: C_m {}",
                c.moment
            );
            // About another point the moment is the normal force's: C_m = −C_N (x_c − x_cg)/l.
            let shifted = Newtonian {
                cg_from_nose_m: 0.5,
                ..m.clone()
            };
            let cs = shifted.coefficients(a, f64::INFINITY);
            assert!(rel(cs.moment, -c.normal * (rn - 0.5) / 1.0, want_a) < 1e-3);
        }
        // The Apollo-like example of docs/references.md §3: C_A(0) = 1.68.
        let c = m.coefficients(0.0, f64::INFINITY);
        assert!((c.axial - 1.68).abs() < 0.005, "{}", c.axial);
    }

    fn sphere_cone_drag(delta: f64, ratio: f64, kmax: f64) -> f64 {
        let (sd, cd) = delta.sin_cos();
        kmax / 2.0
            * ((1.0 - sd.powi(4)) * ratio * ratio + 2.0 * sd * sd * (1.0 - ratio * ratio * cd * cd))
    }

    #[test]
    fn sphere_cone_drag_at_zero_alpha_matches_closed_form() {
        let rb = 0.5;
        let cp = CpMax::default();
        let kmax = cp.at(f64::INFINITY);
        for (delta_deg, ratio, lo, hi) in [(60.0, 0.5, 1.39, 1.40), (15.0, 0.4, 0.245, 0.255)] {
            let g = SphereCone {
                nose_radius_m: ratio * rb,
                cone_half_angle_rad: delta_deg * DEG,
                base_radius_m: rb,
                length_m: None,
            };
            let m = model(
                Profile::sphere_cone(&g, 64).unwrap(),
                PI * rb * rb,
                1.0,
                0.5,
                cp,
                36,
            );
            let c = m.coefficients(0.0, f64::INFINITY);
            let want = sphere_cone_drag(delta_deg * DEG, ratio, kmax);
            assert!(
                rel(c.drag(0.0), want, want) < 1e-3,
                "{delta_deg}: {} vs {want}",
                c.axial
            );
            assert!((lo..=hi).contains(&c.axial), "{delta_deg}: {}", c.axial);
            assert!(c.normal.abs() < 1e-15 && c.moment.abs() < 1e-15);
        }
    }

    #[test]
    fn panel_integration_converges_with_panel_count() {
        // A sphere-cone-cylinder at α = 35° (partly shadowed nose, cone and cylinder). Errors
        // against a fine reference fall at least 3x per doubling of both panel counts (the
        // chord approximation of the nose is second order, the meridian quadrature fourth).
        let g = SphereCone {
            nose_radius_m: 0.2,
            cone_half_angle_rad: 20.0 * DEG,
            base_radius_m: 0.5,
            length_m: Some(1.8),
        };
        let build = |n: usize| {
            model(
                Profile::sphere_cone(&g, n).unwrap(),
                PI * 0.25,
                1.0,
                0.8,
                CpMax::default(),
                n,
            )
        };
        let a = 35.0 * DEG;
        let reference = build(1024).coefficients(a, 10.0);
        let err = |n: usize| {
            let c = build(n).coefficients(a, 10.0);
            (c.axial - reference.axial)
                .abs()
                .max((c.normal - reference.normal).abs())
                .max((c.moment - reference.moment).abs())
        };
        let errs: Vec<f64> = [4, 8, 16, 32, 64].into_iter().map(err).collect();
        for w in errs.windows(2) {
            assert!(w[1] < w[0] / 3.0, "errors {errs:?}");
        }
        assert!(errs[4] < 1e-4, "{errs:?}");
    }

    #[test]
    fn coefficients_are_symmetric_in_alpha_and_valid_over_the_circle() {
        let g = SphereCone {
            nose_radius_m: 0.25,
            cone_half_angle_rad: 10.0 * DEG,
            base_radius_m: 0.5,
            length_m: Some(1.8),
        };
        let m = model(
            Profile::sphere_cone(&g, 32).unwrap(),
            PI * 0.25,
            1.75,
            0.9,
            CpMax::default(),
            36,
        );
        for a_deg in [5.0, 60.0, 95.0, 170.0] {
            let (p, n) = (
                m.coefficients(a_deg * DEG, 5.0),
                m.coefficients(-a_deg * DEG, 5.0),
            );
            assert!((p.axial - n.axial).abs() < 1e-12);
            assert!((p.normal + n.normal).abs() < 1e-12);
            assert!((p.moment + n.moment).abs() < 1e-12);
        }
        // Nose-forward stable (C_m < 0 just above 0: back towards 0), base-first unstable
        // (C_m < 0 just below 180°: away from 180°, i.e. dC_m/dα > 0 there).
        assert!(m.coefficients(5.0 * DEG, 5.0).moment < 0.0);
        assert!(m.coefficients(175.0 * DEG, 5.0).moment < 0.0);
        for k in 0..=36 {
            let c = m.coefficients(5.0 * k as f64 * DEG, 3.0);
            assert!(c.axial.is_finite() && c.normal.is_finite() && c.moment.is_finite());
        }
    }

    #[test]
    fn tabulation_reproduces_the_model_at_nodes_and_round_trips_as_csv() {
        let g = SphereCone {
            nose_radius_m: 0.25,
            cone_half_angle_rad: 10.0 * DEG,
            base_radius_m: 0.5,
            length_m: Some(1.8),
        };
        let m = model(
            Profile::sphere_cone(&g, 16).unwrap(),
            PI * 0.25,
            1.75,
            0.9,
            CpMax::default(),
            18,
        );
        let alpha = uniform_alpha_deg(10.0).unwrap();
        let mach = [0.5, 2.0, 6.0, 20.0];
        let t = NewtonianTable::new(m.clone(), &alpha, &mach, MachPolicy::Clamp).unwrap();
        for (i, a) in alpha.iter().enumerate() {
            for (j, mm) in mach.iter().enumerate() {
                let want = m.coefficients(a.to_radians(), *mm);
                let got = t.table.node(i, j);
                assert!((got.axial - want.axial).abs() < 1e-14);
                assert!((got.normal - want.normal).abs() < 1e-14);
                assert!((got.moment - want.moment).abs() < 1e-14);
            }
        }
        let mut out = Vec::new();
        t.write_csv(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("# sarasim aerodynamic table: modified Newtonian"));
        assert_eq!(Table::from_csv_str(&text).unwrap(), t.table);
        assert!(uniform_alpha_deg(7.0).is_none());
        assert_eq!(uniform_alpha_deg(90.0).unwrap(), vec![0.0, 90.0, 180.0]);
    }

    #[test]
    fn sphere_cone_builder_handles_caps_cylinders_and_bad_input() {
        // r_n cos δ ≥ r_b: a spherical cap forebody (heat shield first).
        let cap = SphereCone {
            nose_radius_m: 1.0,
            cone_half_angle_rad: 10.0 * DEG,
            base_radius_m: 0.5,
            length_m: None,
        };
        let p = Profile::sphere_cone(&cap, 8).unwrap();
        let last = p.points()[p.points().len() - 2];
        assert!((last.1 - 0.5).abs() < 1e-12 && (last.0 - (1.0 - 0.75f64.sqrt())).abs() < 1e-12);
        // Cylinder to the requested length, then the base.
        let sc = SphereCone {
            nose_radius_m: 0.2,
            cone_half_angle_rad: 20.0 * DEG,
            base_radius_m: 0.5,
            length_m: Some(1.8),
        };
        let p = Profile::sphere_cone(&sc, 8).unwrap();
        let n = p.points().len();
        assert_eq!(p.points()[n - 1], (1.8, 0.0));
        assert_eq!(p.points()[n - 2], (1.8, 0.5));
        let short = SphereCone {
            length_m: Some(0.5),
            ..sc
        };
        assert!(
            Profile::sphere_cone(&short, 8)
                .unwrap_err()
                .contains("shorter")
        );
        let flat = SphereCone {
            cone_half_angle_rad: 0.0,
            ..sc
        };
        assert!(Profile::sphere_cone(&flat, 8).is_err());
        assert!(Profile::from_points(&[(0.0, 0.0)]).is_err());
        assert!(Profile::from_points(&[(0.0, 0.0), (1.0, -0.1)]).is_err());
        assert!(Profile::from_points(&[(0.0, 0.0), (0.0, 0.0), (1.0, 1.0)]).is_err());
        assert!(Profile::from_points(&[(0.0, 0.0), (0.5, 0.0), (1.0, 1.0)]).is_err());
        // Closing a flat-nosed cylinder adds both disks: area 2πRL + 2πR².
        let c = Profile::from_points(&[(0.0, 1.0), (2.0, 1.0)]).unwrap();
        assert!((c.surface_area_m2() - (4.0 * PI + 2.0 * PI)).abs() < 1e-12);
    }
}
