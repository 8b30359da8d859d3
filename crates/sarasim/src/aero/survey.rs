//! A survey of an aerodynamic model, for seeing it rather than flying it (`sarasim aero`):
//! the coefficients over the whole circle of α at chosen Mach numbers and over Mach at chosen
//! α, the trim angles (zeros of C_m) with their stability, and the static margin at α = 0.
//!
//! - Trim: C_m(α_trim) = 0, statically stable when dC_m/dα < 0 there (a disturbance in α
//!   makes a restoring moment). Found as the sign changes of C_m on a periodic grid of
//!   [`TRIM_GRID_POINTS`] points offset by half a step (so neither 0 nor π is a grid point and
//!   a root there is bracketed, not straddled), each bracket refined by bisection to
//!   [`TRIM_TOLERANCE_RAD`] (and one within [`TRIM_SNAP_RAD`] of 0 or ±π reported there).
//! - Static margin: the distance of the centre of pressure behind the CG at α = 0,
//!   x_cp − x_cg = −(dC_m/dα) / (dC_N/dα) · l (the moment is about the CG and made dimensional
//!   with the reference length l); positive is stable. For the linear law (eq 17) it is the
//!   law's own x_cp − x_cg. Slopes are central differences with a step of
//!   [`SLOPE_STEP_RAD`].
//!
//! Pure functions of the model: no allocation beyond the returned vectors, no I/O.

use std::f64::consts::PI;

use super::{AeroCoefficients, AeroModel, Aerodynamics};

/// Points of the periodic α grid on which C_m's sign changes are looked for (0.25° apart).
pub const TRIM_GRID_POINTS: usize = 1440;
/// Bisection ends when the bracket is this narrow, rad.
pub const TRIM_TOLERANCE_RAD: f64 = 1e-12;
/// A trim this close to 0 or ±π is reported at exactly 0 or π (the bisection ends within
/// [`TRIM_TOLERANCE_RAD`] of a symmetric body's zeros, on either side), rad.
pub const TRIM_SNAP_RAD: f64 = 1e-9;
/// Step of the central differences for the slopes, rad.
pub const SLOPE_STEP_RAD: f64 = 1e-5;

/// One point of a survey: the static coefficients and the pitch damping at (α, M).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurveyPoint {
    /// Angle of attack, rad, in (−π, π].
    pub alpha_rad: f64,
    /// Mach number.
    pub mach: f64,
    /// C_A, C_N, C_m.
    pub coefficients: AeroCoefficients,
    /// Pitch damping C_mq + C_mα̇ in the paper's rate convention (eq 19).
    pub pitch_damping: f64,
}

impl SurveyPoint {
    /// Drag coefficient C_D = C_N sin α + C_A cos α.
    pub fn drag(&self) -> f64 {
        self.coefficients.drag(self.alpha_rad)
    }

    /// Lift coefficient C_L = C_N cos α − C_A sin α.
    pub fn lift(&self) -> f64 {
        self.coefficients.lift(self.alpha_rad)
    }
}

/// A trim angle: C_m = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trim {
    /// The angle of attack, rad, in (−π, π].
    pub alpha_rad: f64,
    /// dC_m/dα there, 1/rad.
    pub moment_slope_per_rad: f64,
}

impl Trim {
    /// Statically stable: dC_m/dα < 0.
    pub fn stable(&self) -> bool {
        self.moment_slope_per_rad < 0.0
    }
}

/// Static stability at one Mach number.
#[derive(Clone, Debug, PartialEq)]
pub struct Stability {
    /// Mach number.
    pub mach: f64,
    /// dC_m/dα at α = 0, 1/rad.
    pub moment_slope_per_rad: f64,
    /// dC_N/dα at α = 0, 1/rad.
    pub normal_slope_per_rad: f64,
    /// x_cp − x_cg at α = 0, m; `None` when dC_N/dα is zero there (no centre of pressure).
    pub static_margin_m: Option<f64>,
    /// Every trim angle, in increasing α.
    pub trims: Vec<Trim>,
}

/// Wraps an angle to (−π, π].
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI { w - 2.0 * PI } else { w }
}

/// The survey point at (α, M).
pub fn point(aero: &Aerodynamics, alpha_rad: f64, mach: f64) -> SurveyPoint {
    SurveyPoint {
        alpha_rad: wrap(alpha_rad),
        mach,
        coefficients: aero.coefficients(alpha_rad, mach),
        pitch_damping: aero.damping.value(alpha_rad, mach),
    }
}

/// Central-difference slope of `f` at `x`.
fn slope(f: impl Fn(f64) -> f64, x: f64) -> f64 {
    (f(x + SLOPE_STEP_RAD) - f(x - SLOPE_STEP_RAD)) / (2.0 * SLOPE_STEP_RAD)
}

/// Every zero of C_m over the circle at `mach`, in increasing α in (−π, π].
pub fn trims(model: &impl AeroModel, mach: f64) -> Vec<Trim> {
    let cm = |a: f64| model.coefficients(a, mach).moment;
    let step = 2.0 * PI / TRIM_GRID_POINTS as f64;
    let at = |k: usize| -PI + (k as f64 + 0.5) * step;
    let mut found = Vec::new();
    let mut a0 = at(0);
    let mut c0 = cm(a0);
    for k in 1..=TRIM_GRID_POINTS {
        // the last bracket closes the circle: from the last point to the first one + 2π
        let a1 = if k == TRIM_GRID_POINTS {
            at(0) + 2.0 * PI
        } else {
            at(k)
        };
        let c1 = cm(a1);
        if c0 == 0.0 {
            found.push(a0);
        } else if c0 * c1 < 0.0 {
            let (mut lo, mut hi, mut c_lo) = (a0, a1, c0);
            while hi - lo > TRIM_TOLERANCE_RAD {
                let mid = 0.5 * (lo + hi);
                let c_mid = cm(mid);
                if c_mid == 0.0 {
                    (lo, hi) = (mid, mid);
                } else if (c_mid < 0.0) == (c_lo < 0.0) {
                    (lo, c_lo) = (mid, c_mid);
                } else {
                    hi = mid;
                }
            }
            found.push(0.5 * (lo + hi));
        }
        (a0, c0) = (a1, c1);
    }
    let snap = |a: f64| {
        let w = wrap(a);
        if w.abs() < TRIM_SNAP_RAD {
            0.0
        } else if PI - w.abs() < TRIM_SNAP_RAD {
            PI
        } else {
            w
        }
    };
    let mut out: Vec<Trim> = found
        .into_iter()
        .map(|a| Trim {
            alpha_rad: snap(a),
            moment_slope_per_rad: slope(cm, a),
        })
        .collect();
    out.sort_by(|a, b| a.alpha_rad.total_cmp(&b.alpha_rad));
    out
}

/// Static stability at `mach`: the slopes at α = 0, the static margin and the trims.
pub fn stability(aero: &Aerodynamics, reference_length_m: f64, mach: f64) -> Stability {
    let moment_slope = slope(|a| aero.coefficients(a, mach).moment, 0.0);
    let normal_slope = slope(|a| aero.coefficients(a, mach).normal, 0.0);
    let static_margin_m =
        (normal_slope != 0.0).then(|| -moment_slope / normal_slope * reference_length_m);
    Stability {
        mach,
        moment_slope_per_rad: moment_slope,
        normal_slope_per_rad: normal_slope,
        static_margin_m,
        trims: trims(&aero.model, mach),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::{Linear, PitchDamping, RateConvention, StaticModel, Table};

    fn linear(cp_behind_cg_m: f64) -> Aerodynamics {
        Aerodynamics {
            model: StaticModel::Linear(Linear {
                normal_slope_per_rad: 1.25,
                cp_behind_cg_m,
                reference_length_m: 1.75,
                axial_vs_mach: vec![(0.5, 0.8), (5.0, 1.4)],
            }),
            damping: PitchDamping::constant(-0.1, RateConvention::Paper),
            activation_altitude_m: 1e5,
        }
    }

    #[test]
    fn the_linear_laws_static_margin_is_its_own_cp_offset_and_it_trims_at_0_and_180() {
        // eq 17: C_m = −C_Nα (x_cp − x_cg)/l sin α, C_N = C_Nα sin α, so −C_mα/C_Nα · l is
        // x_cp − x_cg exactly; the zeros are α = 0 (stable for x_cp > x_cg) and α = π.
        for (offset, stable_at_zero) in [(0.363, true), (-0.2, false)] {
            let s = stability(&linear(offset), 1.75, 2.0);
            let margin = s.static_margin_m.unwrap();
            assert!((margin - offset).abs() < 1e-9, "{margin} vs {offset}");
            assert!((s.normal_slope_per_rad - 1.25).abs() < 1e-9);
            assert_eq!(s.trims.len(), 2, "{:?}", s.trims);
            let (zero, back) = (s.trims[0], s.trims[1]);
            assert!(zero.alpha_rad.abs() < 1e-11, "{zero:?}");
            assert!((back.alpha_rad - PI).abs() < 1e-11, "{back:?}");
            assert_eq!(zero.stable(), stable_at_zero);
            assert_eq!(back.stable(), !stable_at_zero);
            // dC_m/dα = −C_Nα (x_cp − x_cg)/l cos α: ∓ the same at 0 and π.
            let expected = -1.25 * offset / 1.75;
            assert!((zero.moment_slope_per_rad - expected).abs() < 1e-8);
            assert!((back.moment_slope_per_rad + expected).abs() < 1e-8);
        }
    }

    #[test]
    fn a_tabulated_moment_trims_where_its_linear_interpolant_crosses_zero() {
        // C_m (odd in α, as tables are) rises from 0 to +0.02 at 20°, then falls to −0.04 at
        // 40°: the interpolant crosses zero at 20° + 20° · 0.02 / 0.06 = 26.667°, a stable
        // trim (and −26.667° by symmetry); α = 0 is an unstable trim (slope +0.001/°), and
        // α = 180° (C_m from −0.01 at 160° to 0) another unstable one.
        let csv = "alpha_deg,mach,c_a,c_n,c_m\n\
                   0,1,1,0,0\n20,1,1,0.1,0.02\n40,1,1,0.2,-0.04\n90,1,1,0.3,-0.05\n\
                   160,1,1,0.1,-0.01\n180,1,1,0,0\n";
        let table = Table::from_csv_str(csv).unwrap();
        let t = trims(&StaticModel::Table(table), 1.0);
        let found: Vec<(f64, bool)> = t
            .iter()
            .map(|t| (t.alpha_rad.to_degrees(), t.stable()))
            .collect();
        let cross = 20.0 + 20.0 / 3.0;
        let expected = [(-cross, true), (0.0, false), (cross, true), (180.0, false)];
        assert_eq!(found.len(), expected.len(), "{found:?}");
        for ((a, stable), (ea, es)) in found.iter().zip(expected) {
            assert!((a - ea).abs() < 1e-9, "{found:?}");
            assert_eq!(*stable, es, "{found:?}");
        }
        // The slope at the stable trim is the segment's: −0.06 per 20°.
        let s = t[2].moment_slope_per_rad;
        assert!((s + 0.06 / 20f64.to_radians()).abs() < 1e-6, "{s}");
    }

    #[test]
    fn survey_points_wrap_alpha_and_carry_the_damping() {
        let aero = linear(0.363);
        let p = point(&aero, 1.5 * PI, 3.0);
        assert!((p.alpha_rad + 0.5 * PI).abs() < 1e-12);
        assert!((p.pitch_damping + 0.1).abs() < 1e-15);
        // C_D and C_L from C_A and C_N (the body-to-wind rotation).
        let c = p.coefficients;
        let d = c.normal * p.alpha_rad.sin() + c.axial * p.alpha_rad.cos();
        assert_eq!(p.drag().to_bits(), d.to_bits());
    }
}
