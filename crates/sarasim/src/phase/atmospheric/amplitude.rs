//! The energy-based oscillation amplitude: the aerodynamic slopes at α = 0 and the turning
//! point of the pitch motion in the frozen potential (the module docs of [`super`]).

use std::f64::consts::PI;

use crate::aero::{Aerodynamics, StaticModel};

/// Step of the pitch-potential quadrature used by the energy amplitude, rad (0.5°).
const POTENTIAL_STEP_RAD: f64 = PI / 360.0;

/// Half-width of the central differences for the aerodynamic slopes at α = 0, rad. The
/// relative error on a sine law is δ²/6 ≈ 2e-7; a table stays within its first cell.
const SLOPE_DELTA_RAD: f64 = 1e-3;

/// Aerodynamic slopes at α = 0 and Mach `mach`: in closed form for the linear law
/// (C_mα, C_Nα, C_Nα − C_A0(M), C_A0(M)), by central differences of ±1e-3 rad otherwise.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Slopes {
    /// dC_m/dα (negative when statically stable), 1/rad.
    pub moment: f64,
    /// dC_N/dα, 1/rad.
    pub normal: f64,
    /// dC_L/dα = C_Nα − C_A0, 1/rad.
    pub lift: f64,
    /// C_D at α = 0.
    pub drag: f64,
}

pub(crate) fn slopes(aero: &Aerodynamics, mach: f64) -> Slopes {
    if let StaticModel::Linear(l) = &aero.model {
        // the derivatives of C_A0 cos α, C_N α sin α, −C_mα sin α at 0 (the central
        // differences would give them times sin(δ)/δ = 1 − 1.7e-7, with six trigonometric calls
        // per output sample)
        let c_a0 = l.axial_zero_alpha(mach);
        return Slopes {
            moment: -l.moment_slope_per_rad(),
            normal: l.normal_slope_per_rad,
            lift: l.normal_slope_per_rad - c_a0,
            drag: c_a0,
        };
    }
    let d = SLOPE_DELTA_RAD;
    let p = aero.coefficients(d, mach);
    let m = aero.coefficients(-d, mach);
    let z = aero.coefficients(0.0, mach);
    Slopes {
        moment: (p.moment - m.moment) / (2.0 * d),
        normal: (p.normal - m.normal) / (2.0 * d),
        lift: (p.lift(d) - m.lift(-d)) / (2.0 * d),
        drag: z.drag(0.0),
    }
}

/// The energy-based amplitude (see the module docs) at angle of attack `alpha_rad`, rate
/// `alpha_rate_rad_s`, with q S l = `qsl` (N m; 0 without aerodynamics), Mach `mach`,
/// pitch inertia `inertia`. Returns a value in [|α|, π].
pub(crate) fn energy_amplitude_rad(
    aero: &Aerodynamics,
    alpha_rad: f64,
    alpha_rate_rad_s: f64,
    qsl: f64,
    mach: f64,
    inertia: f64,
) -> f64 {
    let a0 = alpha_rad.abs().min(PI);
    let kinetic = 0.5 * inertia * alpha_rate_rad_s * alpha_rate_rad_s;
    if qsl.is_nan() || qsl <= 0.0 {
        return if kinetic > 0.0 { PI } else { a0 };
    }
    if let StaticModel::Linear(linear) = &aero.model {
        let c_m_alpha = linear.moment_slope_per_rad();
        if c_m_alpha > 0.0 {
            return linear_turning_point_rad(a0, kinetic / (qsl * c_m_alpha));
        }
    }
    let side = if alpha_rad < 0.0 { -1.0 } else { 1.0 };
    quadrature_turning_point_rad(aero, a0, side, kinetic / qsl, mach)
}

/// The turning point for any static model: P/(q S l) by the trapezoid rule on 0.5° steps from
/// 0 to `a0` = |α|, then marched up on the side `side` (±1) until it reaches
/// `energy_ratio` = E_k/(q S l) plus P(a0)/(q S l), the crossing solved exactly for C_m linear
/// within the step; π if it never does.
pub(super) fn quadrature_turning_point_rad(
    aero: &Aerodynamics,
    a0: f64,
    side: f64,
    energy_ratio: f64,
    mach: f64,
) -> f64 {
    // restoring coefficient along the side: positive potential slope −side·C_m(side·β)
    let slope = |b: f64| -side * aero.coefficients(side * b, mach).moment;
    // potential P(a0)/qsl by the trapezoid rule on n equal sub-steps
    let n = (a0 / POTENTIAL_STEP_RAD).ceil().max(1.0) as usize;
    let h0 = a0 / n as f64;
    let mut p = 0.0;
    let mut s_prev = slope(0.0);
    for k in 1..=n {
        let s = slope(h0 * k as f64);
        p += 0.5 * h0 * (s_prev + s);
        s_prev = s;
    }
    let energy = energy_ratio + p;
    // march up from a0 until the potential reaches the energy
    let mut b = a0;
    while b < PI {
        let h = POTENTIAL_STEP_RAD.min(PI - b);
        let s_next = slope(b + h);
        let rise = 0.5 * h * (s_prev + s_next);
        if p + rise >= energy {
            // rise(x) = s_prev x + (s_next − s_prev) x² / (2h) = energy − p on [0, h]
            let c = energy - p;
            let a = (s_next - s_prev) / (2.0 * h);
            let disc = s_prev * s_prev + 4.0 * a * c;
            let x = if disc >= 0.0 && s_prev + disc.sqrt() > 0.0 {
                2.0 * c / (s_prev + disc.sqrt())
            } else {
                h * c / rise
            };
            return (b + x.clamp(0.0, h)).min(PI);
        }
        p += rise;
        s_prev = s_next;
        b += h;
    }
    PI
}

/// The turning point of the sine pendulum of the linear law (C_m = −C_mα sin α, C_mα > 0),
/// whose potential is P(α) = q S l C_mα (1 − cos α) = 2 q S l C_mα sin²(α/2) in closed form:
/// sin²(α_a/2) = sin²(α/2) + E_k / (2 q S l C_mα), with `energy_ratio` = E_k / (q S l C_mα)
/// and `a0` = |α| in [0, π]; π when the right-hand side reaches 1 (the platform tumbles).
/// The half-angle form keeps full relative precision at small angles.
fn linear_turning_point_rad(a0: f64, energy_ratio: f64) -> f64 {
    let s = (0.5 * a0).sin();
    let s2 = s * s + 0.5 * energy_ratio;
    if s2 >= 1.0 || s2.is_nan() {
        PI
    } else {
        (2.0 * s2.sqrt().asin()).clamp(a0, PI)
    }
}
