//! Allen & Eggers ballistic entry and the Sutton-Graves heat load in closed form.

use crate::common::*;

/// erf by its Maclaurin series (absolute error below 1e-12 for |x| ≤ 4.5).
fn erf(x: f64) -> f64 {
    let mut term = x;
    let mut sum = x;
    let mut n = 0.0;
    while term.abs() > 1e-17 * sum.abs().max(1e-300) || n < 3.0 {
        n += 1.0;
        term *= -x * x / n;
        sum += term / (2.0 * n + 1.0);
        if n > 400.0 {
            break;
        }
    }
    2.0 / PI.sqrt() * sum
}

struct BallisticCase {
    spec: MissionSpec,
    result: sarasim::phase::PhaseResult,
    ballistic_kg_m2: f64,
    sin_path: f64,
    v1: f64,
    rho1: f64,
}

/// Zero angle of attack and no rate: no normal force, no moment, a straight path with
/// constant C_D = C_A0 = 1.
fn ballistic_entry() -> BallisticCase {
    let (m, cd) = (215.0, 1.0);
    let mut spec = spec(m, cd, 0.0);
    let start = state(120e3, 2300.0, -75.0, 0.0, 0.0);
    spec.set_phase(PhaseSpec::Entry(EntryParams {
        initial: Some(start),
        end_altitude_m: 5e3,
        ..EntryParams::default()
    }));
    let result = sarasim::mission::run_phase(&spec, sarasim::phase::PhaseName::Entry, None)
        .expect("ballistic entry runs");
    BallisticCase {
        ballistic_kg_m2: m / (cd * spec.platform.reference_area_m2),
        spec,
        result,
        sin_path: 75f64.to_radians().sin(),
        v1: 2300.0,
        rho1: density(120e3),
    }
}

#[test]
fn allen_eggers_velocity_versus_altitude_to_1e_6() {
    // V/V1 = exp(−(ρ − ρ1) H_s / (2 B sinγ)), B = m/(C_D S) (Allen & Eggers 1958)
    let c = ballistic_entry();
    let h = &c.result.history;
    let (alt, vel) = (column(h, "altitude_m"), column(h, "velocity_m_s"));
    assert!(alt.len() > 100);
    let mut worst: f64 = 0.0;
    for (z, v) in alt.iter().zip(&vel) {
        let exact = c.v1
            * (-(density(*z) - c.rho1) * SCALE_HEIGHT_M / (2.0 * c.ballistic_kg_m2 * c.sin_path))
                .exp();
        worst = worst.max((v / exact - 1.0).abs());
    }
    assert!(worst < 1e-6, "largest relative velocity error {worst:e}");
    // the end of the phase is the 5 km event, where V has fallen to a few per cent of V_E
    let v_end = c.result.summary.get("velocity_end_m_s").unwrap_or(f64::NAN);
    assert!((c.result.end.altitude_m - 5e3).abs() < 1e-6);
    assert!(v_end < 0.05 * c.v1);
    assert!(c.result.warnings.is_empty(), "{:?}", c.result.warnings);
}

#[test]
fn allen_eggers_peak_deceleration_is_ve2_sin_gamma_over_2e_hs() {
    let c = ballistic_entry();
    let v_e = c.v1 * (c.rho1 * SCALE_HEIGHT_M / (2.0 * c.ballistic_kg_m2 * c.sin_path)).exp();
    let a_max = v_e * v_e * c.sin_path / (2.0 * std::f64::consts::E * SCALE_HEIGHT_M);
    let g_max = c.result.summary.get("max_axial_g").unwrap_or(f64::NAN);
    let expected = a_max / sarasim::gravity::G0_M_S2;
    // the maximum is located inside the steps, not read off the 0.02 s samples
    assert!(
        (g_max / expected - 1.0).abs() < 1e-7,
        "{g_max} g vs {expected} g: {:e}",
        g_max / expected - 1.0
    );
}

#[test]
fn sutton_graves_heat_load_and_peak_match_the_allen_eggers_closed_forms() {
    // q̇ = k √(ρ/r_n) V³ along V = V_E exp(−a ρ / 2), a = 1/(B β sinγ), dt = dρ/(β ρ V sinγ):
    // Q(ρ) = k V_E² √(π/a) erf(√(a ρ)) / (β sinγ √r_n); the peak is at ρ = 1/(3a), where
    // V = V_E e^(−1/6) and q̇ = k √(ρ/r_n) V_E³ e^(−1/2).
    let c = ballistic_entry();
    let k = sarasim::phase::atmospheric::SUTTON_GRAVES_EARTH;
    let r_n = c.spec.platform.nose_radius_m;
    let beta = 1.0 / SCALE_HEIGHT_M;
    let a = 1.0 / (c.ballistic_kg_m2 * beta * c.sin_path);
    let v_e = c.v1 * (a * c.rho1 / 2.0).exp();
    let h = &c.result.history;
    let (alt, load) = (column(h, "altitude_m"), column(h, "heat_load_j_m2"));
    let q_of = |rho: f64| {
        k * v_e * v_e * (PI / a).sqrt() * erf((a * rho).sqrt()) / (beta * c.sin_path * r_n.sqrt())
    };
    let mut worst: f64 = 0.0;
    for (z, q) in alt.iter().zip(&load).skip(1) {
        let exact = q_of(density(*z)) - q_of(c.rho1);
        worst = worst.max((q - exact).abs() / exact);
    }
    assert!(worst < 1e-5, "heat load relative error {worst:e}");
    let total = c.result.summary.get("heat_load_j_m2").unwrap_or(f64::NAN);
    assert!((total / *load.last().unwrap_or(&f64::NAN) - 1.0).abs() < 1e-12);

    let rho_peak = 1.0 / (3.0 * a);
    let peak = k * (rho_peak / r_n).sqrt() * v_e.powi(3) * (-0.5f64).exp();
    let got = c
        .result
        .summary
        .get("max_heat_flux_w_m2")
        .unwrap_or(f64::NAN);
    assert!(
        (got / peak - 1.0).abs() < 1e-7,
        "{got} vs {peak} W/m²: {:e}",
        got / peak - 1.0
    );
    // and the heat-flux column is the formula at each sample
    let (vel, flux, rho) = (
        column(h, "velocity_m_s"),
        column(h, "heat_flux_w_m2"),
        column(h, "density_kg_m3"),
    );
    for i in (0..vel.len()).step_by(97) {
        let f = k * (rho[i] / r_n).sqrt() * vel[i].powi(3);
        assert!((flux[i] - f).abs() <= 1e-12 * f);
    }
}
