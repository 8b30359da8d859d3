//! Unit tests of the entry/stabilisation driver's amplitude and heat-flux helpers.

use super::amplitude::{energy_amplitude_rad, quadrature_turning_point_rad, slopes};
use super::*;
use crate::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
use std::f64::consts::PI;

fn linear() -> Aerodynamics {
    Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: 1.25,
            cp_behind_cg_m: 0.363,
            reference_length_m: 1.75,
            axial_vs_mach: vec![(0.0, 0.6)],
        }),
        damping: PitchDamping::None,
        activation_altitude_m: 100e3,
    }
}

#[test]
fn energy_amplitude_is_the_turning_point_of_the_sine_pendulum() {
    // C_m = −C_mα sin α: P(α) = q S l C_mα (1 − cos α), so the turning point solves
    // 1 − cos α_a = 1 − cos α + J α̇² / (2 q S l C_mα).
    let aero = linear();
    let c_m_alpha = 1.25 * 0.363 / 1.75;
    let (qsl, j) = (5000.0, 225.0);
    for (alpha_deg, rate) in [
        (0.0, 0.3),
        (3.0, 0.0),
        (-20.0, 1.0),
        (45.0, -2.0),
        (120.0, 0.5),
        (-170.0, 0.1),
    ] {
        let alpha = f64::to_radians(alpha_deg);
        let a = energy_amplitude_rad(&aero, alpha, rate, qsl, 0.0, j);
        let cos_a = alpha.cos() - j * rate * rate / (2.0 * qsl * c_m_alpha);
        let expected = if cos_a <= -1.0 { PI } else { cos_a.acos() };
        assert!(
            (a - expected).abs() < 1e-12 * expected.max(1e-2),
            "α {alpha_deg}°, α̇ {rate}: {a} vs {expected}"
        );
        // the general quadrature (used by the table and Newtonian models) on the same law
        let side = if alpha < 0.0 { -1.0 } else { 1.0 };
        let energy_ratio = 0.5 * j * rate * rate / qsl;
        let a = quadrature_turning_point_rad(&aero, alpha.abs(), side, energy_ratio, 0.0);
        assert!(
            (a - expected).abs() < 1e-5 * expected.max(1e-2),
            "quadrature, α {alpha_deg}°, α̇ {rate}: {a} vs {expected}"
        );
    }
    // energy above the potential at 180°: tumbling
    let a = energy_amplitude_rad(&aero, 0.0, 10.0, qsl, 0.0, j);
    assert!((a - PI).abs() < 1e-15);
    // no air: any rate tumbles, no rate stays put
    assert!((energy_amplitude_rad(&aero, 0.5, 0.01, 0.0, 0.0, j) - PI).abs() < 1e-15);
    assert!((energy_amplitude_rad(&aero, 0.5, 0.0, 0.0, 0.0, j) - 0.5).abs() < 1e-15);
}

#[test]
fn small_amplitude_from_energy_matches_the_harmonic_oscillator() {
    // amplitude √(α² + α̇²/ω²), ω² = C_mα q S l / J, to second order in α
    let aero = linear();
    let c_m_alpha = 1.25 * 0.363 / 1.75;
    let (qsl, j): (f64, f64) = (2.0e4, 225.0);
    let w = (c_m_alpha * qsl / j).sqrt();
    let (alpha, rate) = (0.01, 0.02);
    let a = energy_amplitude_rad(&aero, alpha, rate, qsl, 0.0, j);
    let expected = (alpha * alpha + rate * rate / (w * w)).sqrt();
    assert!((a / expected - 1.0).abs() < 1e-4, "{a} vs {expected}");
}

#[test]
fn sutton_graves_heat_flux_scales_as_sqrt_rho_over_rn_times_v_cubed() {
    // k = 1.7415e-4, ρ = 1e-4 kg/m³, r_n = 1 m, V = 7000 m/s:
    // 1.7415e-4 · 0.01 · 3.43e11 = 5.973345e5 W/m²
    let q = sutton_graves_heat_flux_w_m2(SUTTON_GRAVES_EARTH, 1e-4, 1.0, 7000.0);
    assert!((q - 5.973345e5).abs() < 1e-6 * q);
    let q2 = sutton_graves_heat_flux_w_m2(SUTTON_GRAVES_EARTH, 4e-4, 4.0, 14000.0);
    assert!((q2 / q - 8.0).abs() < 1e-12);
}

#[test]
fn slopes_of_the_linear_law() {
    let s = slopes(&linear(), 0.0);
    let c_m_alpha = 1.25 * 0.363 / 1.75;
    assert!((s.moment + c_m_alpha).abs() < 1e-6);
    assert!((s.normal - 1.25).abs() < 1e-6);
    assert!((s.lift - (1.25 - 0.6)).abs() < 1e-6);
    assert!((s.drag - 0.6).abs() < 1e-12);
}
