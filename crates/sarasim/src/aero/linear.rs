//! The paper's linear aerodynamics (eq 17), extended periodically to the whole circle:
//!
//! - C_N = C_Nα sin α
//! - C_A = C_A0(M) cos α
//! - C_m = −C_mα sin α, with C_mα = C_Nα (x_cp − x_cg) / l
//!
//! Eq 17 reads C_m = (dC_y/dα) α (x_pr − x_c)/l for small α and M < 1; its sign there is the
//! paper's (a moment that opposes α when the centre of pressure lies behind the CG), so in
//! sarasim's nose-up-positive convention C_m = −C_mα α. Replacing α by sin α keeps the slope at
//! α = 0, makes the law 2π-periodic and odd, gives the two equilibria α = 0 (stable when
//! x_cp > x_cg) and α = π (unstable), and C_A = C_A0 cos α turns the axial force round when the
//! platform flies base first. Drag is then C_D = C_A0 cos²α + C_Nα sin²α. This is the model the
//! paper's ENTRY/STAB runs imply; it is not a physical description of a capsule at large α (use
//! the table or Newtonian models for that).
//!
//! C_A0(M) is a piecewise-linear table in Mach, clamped at both ends. Units: α in rad,
//! lengths in m.

use super::{AeroCoefficients, AeroModel};

/// C_N = C_Nα sin α, C_A = C_A0(M) cos α, C_m = −C_Nα (x_cp − x_cg)/l · sin α (eq 17, with
/// sin α for the small-angle α so that the law stays periodic over the full circle).
#[derive(Clone, Debug, PartialEq)]
pub struct Linear {
    /// Normal-force slope C_Nα (the paper's dC_y/dα = 1.25), 1/rad.
    pub normal_slope_per_rad: f64,
    /// Distance of the centre of pressure behind the CG, x_cp − x_cg, m (the paper: 0.363 m).
    pub cp_behind_cg_m: f64,
    /// Reference length l, m (must be the one the moment is dimensionalised with).
    pub reference_length_m: f64,
    /// Axial coefficient at α = 0 versus Mach: (Mach, C_A0) points with strictly increasing
    /// Mach, linear interpolation, clamped at the ends. One point means a constant; none
    /// means zero.
    pub axial_vs_mach: Vec<(f64, f64)>,
}

impl Linear {
    /// Checks the parameters: finite slope and offset, positive reference length, the C_A0
    /// table finite with strictly increasing Mach. The error names the offending item.
    pub fn validate(&self) -> Result<(), String> {
        if !self.normal_slope_per_rad.is_finite() {
            return Err("normal_slope_per_rad must be finite".into());
        }
        if !self.cp_behind_cg_m.is_finite() {
            return Err("cp_behind_cg_m must be finite".into());
        }
        if !(self.reference_length_m.is_finite() && self.reference_length_m > 0.0) {
            return Err("reference_length_m must be > 0".into());
        }
        for (i, (m, c)) in self.axial_vs_mach.iter().enumerate() {
            if !(m.is_finite() && c.is_finite()) {
                return Err(format!("axial_vs_mach[{i}] must be finite"));
            }
            if i > 0 && *m <= self.axial_vs_mach[i - 1].0 {
                return Err(format!(
                    "axial_vs_mach[{i}]: Mach must increase strictly (got {m} after {})",
                    self.axial_vs_mach[i - 1].0
                ));
            }
        }
        Ok(())
    }

    /// C_A0 at Mach `mach` (linear interpolation, clamped; binary search, no allocation).
    pub fn axial_zero_alpha(&self, mach: f64) -> f64 {
        let t = &self.axial_vs_mach;
        match t.len() {
            0 => 0.0,
            1 => t[0].1,
            n => {
                if mach.is_nan() || mach <= t[0].0 {
                    return t[0].1;
                }
                if mach >= t[n - 1].0 {
                    return t[n - 1].1;
                }
                // First point with Mach > mach; 1 <= k <= n - 1 here. A linear scan: tables
                // are short and the Mach number changes slowly along a trajectory, so this
                // predicts better than a binary search.
                let interior = &t[1..n - 1];
                let k = 1 + interior
                    .iter()
                    .position(|p| p.0 > mach)
                    .unwrap_or(interior.len());
                let ((m0, c0), (m1, c1)) = (t[k - 1], t[k]);
                c0 + (c1 - c0) * (mach - m0) / (m1 - m0)
            }
        }
    }

    /// Static-stability slope C_mα = C_Nα (x_cp − x_cg) / l, 1/rad (positive = stable).
    pub fn moment_slope_per_rad(&self) -> f64 {
        self.normal_slope_per_rad * self.cp_behind_cg_m / self.reference_length_m
    }
}

impl AeroModel for Linear {
    #[inline]
    fn coefficients(&self, alpha_rad: f64, mach: f64) -> AeroCoefficients {
        let (s, c) = alpha_rad.sin_cos();
        AeroCoefficients {
            axial: self.axial_zero_alpha(mach) * c,
            normal: self.normal_slope_per_rad * s,
            moment: -self.moment_slope_per_rad() * s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn paper() -> Linear {
        Linear {
            normal_slope_per_rad: 1.25,
            cp_behind_cg_m: 0.363,
            reference_length_m: 1.75,
            axial_vs_mach: vec![(0.5, 0.55), (1.0, 0.9), (3.0, 0.8), (10.0, 0.9)],
        }
    }

    #[test]
    fn moment_slope_at_zero_is_the_papers_eq17() {
        let m = paper();
        // dC_m/dα at 0 by central differences versus −C_Nα (x_cp − x_cg)/l = −0.259286.
        let h = 1e-6;
        let slope = (m.coefficients(h, 0.5).moment - m.coefficients(-h, 0.5).moment) / (2.0 * h);
        assert!((slope + 1.25 * 0.363 / 1.75).abs() < 1e-9, "{slope}");
        assert!((m.moment_slope_per_rad() - 0.259_285_714_285_714_3).abs() < 1e-15);
        // Normal-force slope.
        let cn = (m.coefficients(h, 0.5).normal - m.coefficients(-h, 0.5).normal) / (2.0 * h);
        assert!((cn - 1.25).abs() < 1e-9);
        // Restoring: C_m opposes α on both sides of 0, and the centre of pressure is
        // x_cp − x_cg = −C_m l / C_N at every angle.
        for a in [0.2, 1.0, 2.5, -0.7] {
            let c = m.coefficients(a, 2.0);
            assert!(c.moment * a < 0.0);
            assert!((-c.moment * 1.75 / c.normal - 0.363).abs() < 1e-12);
        }
    }

    #[test]
    fn law_is_periodic_and_continuous_through_180_degrees() {
        let m = paper();
        for a in [0.3, 1.7, 3.0] {
            let p = m.coefficients(a, 2.0);
            let q = m.coefficients(a + 2.0 * PI, 2.0);
            let r = m.coefficients(a - 2.0 * PI, 2.0);
            for (x, y) in [(p, q), (p, r)] {
                assert!((x.axial - y.axial).abs() < 1e-12);
                assert!((x.normal - y.normal).abs() < 1e-12);
                assert!((x.moment - y.moment).abs() < 1e-12);
            }
        }
        let e = 1e-9;
        let (a, b) = (m.coefficients(PI - e, 2.0), m.coefficients(-PI + e, 2.0));
        assert!((a.axial - b.axial).abs() < 1e-8);
        assert!((a.normal - b.normal).abs() < 1e-8 && (a.moment - b.moment).abs() < 1e-8);
        // Base first: the axial force points at the nose, drag stays C_A0.
        let c = m.coefficients(PI, 2.0);
        assert!((c.axial + m.axial_zero_alpha(2.0)).abs() < 1e-12);
        assert!((c.drag(PI) - m.axial_zero_alpha(2.0)).abs() < 1e-12);
        // α = π is an unstable equilibrium: dC_m/dα > 0 there.
        let h = 1e-6;
        assert!(m.coefficients(PI + h, 2.0).moment > 0.0);
        // Drag at 90° is C_Nα.
        assert!((m.coefficients(PI / 2.0, 2.0).drag(PI / 2.0) - 1.25).abs() < 1e-12);
    }

    #[test]
    fn axial_table_interpolates_linearly_and_clamps() {
        let m = paper();
        assert!((m.axial_zero_alpha(0.0) - 0.55).abs() < 1e-15);
        assert!((m.axial_zero_alpha(0.5) - 0.55).abs() < 1e-15);
        assert!((m.axial_zero_alpha(0.75) - 0.725).abs() < 1e-12);
        assert!((m.axial_zero_alpha(1.0) - 0.9).abs() < 1e-15);
        assert!((m.axial_zero_alpha(2.0) - 0.85).abs() < 1e-12);
        assert!((m.axial_zero_alpha(6.5) - 0.85).abs() < 1e-12);
        assert!((m.axial_zero_alpha(25.0) - 0.9).abs() < 1e-15);
        // at an interior node, exactly that node's value
        assert_eq!(m.axial_zero_alpha(3.0).to_bits(), 0.8_f64.to_bits());
        assert!((m.axial_zero_alpha(f64::NAN) - 0.55).abs() < 1e-15);
        let one = Linear {
            axial_vs_mach: vec![(3.0, 0.7)],
            ..paper()
        };
        assert!((one.axial_zero_alpha(0.1) - 0.7).abs() < 1e-15);
        let none = Linear {
            axial_vs_mach: vec![],
            ..paper()
        };
        assert!(none.axial_zero_alpha(1.0).abs() < 1e-300);
        assert!(paper().validate().is_ok());
        let bad = Linear {
            axial_vs_mach: vec![(1.0, 0.5), (1.0, 0.6)],
            ..paper()
        };
        assert!(bad.validate().unwrap_err().contains("axial_vs_mach[1]"));
    }
}
