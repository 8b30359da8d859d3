//! The paper's linear aerodynamics (eq 17): C_N = C_Nα sin α, C_A = C_A0(M) cos α,
//! C_m = −C_mα sin α with C_mα = C_Nα (x_cp − x_cg)/l.

use super::{AeroCoefficients, AeroModel};

/// C_N = C_Nα sin α, C_A = C_A0(M) cos α, C_m = −C_Nα (x_cp − x_cg)/l · sin α (eq 17, with
/// sin α for the small-angle α so that the law stays periodic over the full circle).
#[derive(Clone, Debug, PartialEq)]
pub struct Linear {
    /// Normal-force slope C_Nα (the paper's dC_y/dα = 1.25), 1/rad.
    pub normal_slope_per_rad: f64,
    /// Distance of the centre of pressure behind the CG, x_cp − x_cg, m (the paper: 0.363 m).
    pub cp_behind_cg_m: f64,
    /// Reference length l, m.
    pub reference_length_m: f64,
    /// Axial coefficient at α = 0 versus Mach: (Mach, C_A0) points, linear interpolation,
    /// clamped at the ends. One point means a constant.
    pub axial_vs_mach: Vec<(f64, f64)>,
}

impl Linear {
    /// C_A0 at Mach `mach` (linear interpolation, clamped).
    pub fn axial_zero_alpha(&self, mach: f64) -> f64 {
        let t = &self.axial_vs_mach;
        match t.len() {
            0 => 0.0,
            1 => t[0].1,
            _ => {
                if mach <= t[0].0 {
                    return t[0].1;
                }
                for w in t.windows(2) {
                    let (m0, c0) = w[0];
                    let (m1, c1) = w[1];
                    if mach <= m1 {
                        return c0 + (c1 - c0) * (mach - m0) / (m1 - m0);
                    }
                }
                t[t.len() - 1].1
            }
        }
    }

    /// Static-stability slope C_mα = C_Nα (x_cp − x_cg) / l, 1/rad (positive = stable).
    pub fn moment_slope_per_rad(&self) -> f64 {
        self.normal_slope_per_rad * self.cp_behind_cg_m / self.reference_length_m
    }
}

impl AeroModel for Linear {
    fn coefficients(&self, alpha_rad: f64, mach: f64) -> AeroCoefficients {
        let (s, c) = alpha_rad.sin_cos();
        AeroCoefficients {
            axial: self.axial_zero_alpha(mach) * c,
            normal: self.normal_slope_per_rad * s,
            moment: -self.moment_slope_per_rad() * s,
        }
    }
}
