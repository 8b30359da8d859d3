//! Physics checks of the entry (ENTRY) and stabilisation (STAB) phases against independent
//! results: Allen & Eggers (1958) ballistic entry, the small-angle pitch frequency, the
//! Tobak & Allen (1958) and Allen (1957) oscillation envelopes (`docs/references.md` §4), and the
//! Sutton-Graves heat load integrated in closed form.
//!
//! Every case runs the public phase functions on a `MissionSpec` built here, in the
//! simplified settings the analytic results assume (flat Earth, no gravity, exponential
//! atmosphere, linear aerodynamics with constant coefficients).

use std::f64::consts::PI;

use sarasim::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
use sarasim::atmosphere::{AtmosphereModel, Exponential};
use sarasim::environment::Environment;
use sarasim::gravity::{EarthShape, Gravity};
use sarasim::history::History;
use sarasim::mission::{MissionSpec, PhaseSpec};
use sarasim::ode;
use sarasim::phase::entry::{DampingMode, EntryParams};
use sarasim::phase::stabilization::{EnvelopeForm, EnvelopeSettings, StabilizationParams};
use sarasim::state::FlightState;
use sarasim::vehicle::Platform;
use sarasim::wind::Wind;

/// Density at 45 km, kg/m³, and scale height, m, of the test atmosphere.
const RHO_STAR: f64 = 1.966e-3;
const H_STAR_M: f64 = 45e3;
const SCALE_HEIGHT_M: f64 = 7000.0;
const C_N_ALPHA: f64 = 1.25;
const CP_BEHIND_CG_M: f64 = 0.363;
const L_REF_M: f64 = 1.75;

fn exponential_atmosphere() -> AtmosphereModel {
    AtmosphereModel::Exponential(Exponential::new(RHO_STAR, H_STAR_M, 1.0 / SCALE_HEIGHT_M))
}

fn density(h: f64) -> f64 {
    RHO_STAR * (-(h - H_STAR_M) / SCALE_HEIGHT_M).exp()
}

fn platform(mass_kg: f64) -> Platform {
    Platform {
        mass_kg,
        pitch_inertia_kg_m2: 225.0,
        radius_m: 0.5,
        length_m: 1.75,
        reference_length_m: L_REF_M,
        reference_area_m2: PI * 0.25,
        cg_from_nose_m: 0.9,
        nose_radius_m: 0.25,
        experiment_distance_m: 0.4,
    }
}

fn aero(axial: f64, damping: f64) -> Aerodynamics {
    Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: C_N_ALPHA,
            cp_behind_cg_m: CP_BEHIND_CG_M,
            reference_length_m: L_REF_M,
            axial_vs_mach: vec![(0.0, axial)],
        }),
        damping: if damping == 0.0 {
            PitchDamping::None
        } else {
            PitchDamping::Constant(damping)
        },
        // aerodynamics on everywhere the tests fly
        activation_altitude_m: 300e3,
    }
}

/// Flat Earth, no gravity, exponential atmosphere: the assumptions of Allen-Eggers and
/// Tobak-Allen.
fn spec(mass_kg: f64, axial: f64, damping: f64) -> MissionSpec {
    MissionSpec {
        environment: Environment {
            atmosphere: exponential_atmosphere(),
            gravity: Gravity::Constant { g_m_s2: 0.0 },
            shape: EarthShape::Flat,
            earth_radius_m: 6_371_000.0,
            wind: Wind::None,
        },
        platform: platform(mass_kg),
        booster: None,
        integrator: ode::Options {
            rtol: 1e-10,
            atol: 1e-10,
            ..ode::Options::default()
        },
        aero: Some(aero(axial, damping)),
        phases: Vec::new(),
    }
}

fn state(
    altitude_m: f64,
    velocity_m_s: f64,
    path_deg: f64,
    aoa_deg: f64,
    rate: f64,
) -> FlightState {
    let gamma = path_deg.to_radians();
    FlightState {
        altitude_m,
        velocity_m_s,
        flight_path_angle_rad: gamma,
        pitch_rad: gamma + aoa_deg.to_radians(),
        pitch_rate_rad_s: rate,
        ..FlightState::default()
    }
}

fn column(h: &History, name: &str) -> Vec<f64> {
    h.column(name)
        .unwrap_or_else(|| panic!("history has no column {name}"))
}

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

/// Times of the sign changes of `aoa_deg`, by linear interpolation between samples.
fn zero_crossings(h: &History) -> Vec<f64> {
    let (t, a) = (column(h, "t_s"), column(h, "aoa_deg"));
    let mut out = Vec::new();
    for i in 1..t.len() {
        if (a[i - 1] <= 0.0) != (a[i] <= 0.0) && a[i - 1].abs() < 90.0 {
            out.push(t[i - 1] + a[i - 1] / (a[i - 1] - a[i]) * (t[i] - t[i - 1]));
        }
    }
    out
}

#[test]
fn small_angle_pitch_frequency_is_sqrt_c_m_alpha_q_s_l_over_j() {
    // A 1e9 kg platform flying level keeps its speed, altitude and path: the dynamic pressure
    // is frozen and the pitch motion is a pendulum of frequency √(C_mα q S l / J). At 0.5° the
    // sine law's period is longer by α₀²/16 ≈ 5e-6 only.
    let mut spec = spec(1e9, 1.0, 0.0);
    let (h0, v0) = (40e3, 1000.0);
    spec.set_phase(PhaseSpec::Entry(EntryParams {
        initial: Some(state(h0, v0, 0.0, 0.5, 0.0)),
        end_altitude_m: 0.0,
        max_duration_s: 60.0,
        damping: DampingMode::Off,
        ..EntryParams::default()
    }));
    let result = sarasim::mission::run_phase(&spec, sarasim::phase::PhaseName::Entry, None)
        .expect("level flight runs");
    assert_eq!(
        result.warnings.len(),
        1,
        "stops at max_duration_s with a warning"
    );
    let zeros = zero_crossings(&result.history);
    assert!(zeros.len() > 20);
    let period = 2.0 * (zeros[zeros.len() - 1] - zeros[0]) / (zeros.len() - 1) as f64;
    let q = 0.5 * density(h0) * v0 * v0;
    let p = &spec.platform;
    let c_m_alpha = C_N_ALPHA * CP_BEHIND_CG_M / L_REF_M;
    let omega =
        (c_m_alpha * q * p.reference_area_m2 * p.reference_length_m / p.pitch_inertia_kg_m2).sqrt();
    let expected = 2.0 * PI / omega;
    assert!(
        (period / expected - 1.0).abs() < 1e-4,
        "period {period} s vs {expected} s"
    );
    // released from rest at 0.5°: α first crosses zero after a quarter period (longer by the
    // sine law's 5e-6), and the first swing peaks at 0.5° on the other side (located inside
    // the steps: exact to the integration's accuracy)
    let first_zero = result
        .summary
        .get("time_first_aoa_zero_s")
        .unwrap_or(f64::NAN);
    assert!(
        (first_zero / (expected / 4.0) - 1.0).abs() < 2e-5,
        "{first_zero}: {:e}",
        first_zero / (expected / 4.0) - 1.0
    );
    let swing = result
        .summary
        .get("aoa_first_swing_deg")
        .unwrap_or(f64::NAN);
    assert!((swing - 0.5).abs() < 1e-6, "first swing {swing}");
    // the energy amplitude stays at the initial 0.5°
    for a in column(&result.history, "aoa_amplitude_deg") {
        assert!((a - 0.5).abs() < 1e-4, "amplitude {a}");
    }
}

#[test]
fn tobak_allen_envelope_matches_the_numerical_amplitude_within_2_percent() {
    // Straight path (no gravity), exponential atmosphere, linear aerodynamics, 5° start: the
    // assumptions of Tobak & Allen. The start is at 45 km, where the frequency changes slowly
    // (ω̇/ω² = β V sinγ/(2ω) ≈ 0.05): higher up the energy amplitude, anchored at one instant,
    // carries an O(ω̇/ω²) oscillation about the adiabatic envelope (8 % when starting at 70 km).
    // Closed form:
    // α(ρ)/α(ρ1) = (ρ1/ρ)^¼ exp{−S(ρ − ρ1)/(4 m β sinγ) [C_Lα − C_D − (m l²/J)(C_mq + C_mα̇)]}
    let (m, cd, damping) = (215.0, 1.0, -0.1);
    let mut spec = spec(m, cd, damping);
    let (h1, v1, path) = (45e3, 2300.0, -75.0_f64);
    spec.set_phase(PhaseSpec::Stabilization(StabilizationParams {
        initial: Some(state(h1, v1, path, 5.0, 0.0)),
        end_altitude_m: 20e3,
        ..StabilizationParams::default()
    }));
    let result = sarasim::mission::run_phase(&spec, sarasim::phase::PhaseName::Stabilization, None)
        .expect("oscillating entry runs");
    let h = &result.history;
    let (alt, amp, env) = (
        column(h, "altitude_m"),
        column(h, "aoa_amplitude_deg"),
        column(h, "envelope_aoa_deg"),
    );
    let p = &spec.platform;
    let (s, l, j) = (
        p.reference_area_m2,
        p.reference_length_m,
        p.pitch_inertia_kg_m2,
    );
    let sin_path = (-path).to_radians().sin();
    let beta = 1.0 / SCALE_HEIGHT_M;
    let xi = (C_N_ALPHA - cd) - cd - m * l * l / j * damping;
    let rho1 = density(h1);
    let a1 = amp[0];
    // 5° plus the small α̇ = −γ̇ the lift gives at the start
    assert!((a1 / 5.0 - 1.0).abs() < 1e-3, "{a1}");
    let (mut worst_closed, mut worst_column): (f64, f64) = (0.0, 0.0);
    for i in 0..alt.len() {
        let rho = density(alt[i]);
        let closed = a1
            * (rho1 / rho).powf(0.25)
            * (-s * (rho - rho1) / (4.0 * m * beta * sin_path) * xi).exp();
        worst_closed = worst_closed.max((amp[i] / closed - 1.0).abs());
        worst_column = worst_column.max((amp[i] / env[i] - 1.0).abs());
    }
    // the amplitude falls by a factor of several, so the comparison is not trivial
    assert!(
        amp[amp.len() - 1] < 0.6 * a1,
        "{} vs {a1}",
        amp[amp.len() - 1]
    );
    eprintln!("Tobak-Allen: closed form {worst_closed:.4}, column {worst_column:.4}");
    assert!(
        worst_closed < 0.02,
        "closed-form Tobak-Allen off by {worst_closed}"
    );
    assert!(worst_column < 0.02, "envelope column off by {worst_column}");
    let end = result
        .summary
        .get("envelope_aoa_amplitude_end_deg")
        .unwrap_or(f64::NAN);
    assert!((end - env[env.len() - 1]).abs() < 1e-12);
}

#[test]
fn allen_capture_envelope_from_an_entry_rate_matches_the_numerical_amplitude() {
    // Allen's capture of a slow rotation: with ω = ω_E e^(λt/2), λ = β V_E sinγ, the linear
    // pitch equation is Bessel's of order 0 in z = 2ω/λ, and the solution that starts as a pure
    // rate θ̇_E is α = B Y₀(z), B = π θ̇_E/λ, whose envelope for z ≫ 1 is
    // (θ̇_E/V_E)[2π² J/(β² sin²γ |C_mα| ρ S l)]^¼ exp{−Sρ/(4mβ sinγ) ξ} (docs/references.md §4).
    // The platform starts at z = 0.02 in the state of that solution: α = B Y₀(z) to leading
    // order (2B/π)(ln(z/2) + γ_Euler), α̇ = θ̇_E. (Starting at α = 0 instead adds a J₀ part and
    // a larger amplitude: the captured amplitude depends on the attitude at entry.)
    let (m, cd, damping) = (215.0, 1.0, -0.1);
    let mut spec = spec(m, cd, damping);
    let (v1, path, rate) = (2300.0, -75.0_f64, 0.003);
    let p = &spec.platform;
    let c_m_alpha = C_N_ALPHA * CP_BEHIND_CG_M / L_REF_M;
    let lambda = v1 * (-path).to_radians().sin() / SCALE_HEIGHT_M;
    let z1 = 0.02;
    let omega1 = lambda * z1 / 2.0;
    let q1 = omega1 * omega1 * p.pitch_inertia_kg_m2
        / (c_m_alpha * p.reference_area_m2 * p.reference_length_m);
    let rho1 = 2.0 * q1 / (v1 * v1);
    let h1 = H_STAR_M - SCALE_HEIGHT_M * (rho1 / RHO_STAR).ln();
    let b = PI * rate / lambda;
    let alpha1 = 2.0 * b / PI * ((z1 / 2.0).ln() + 0.577_215_664_901_532_9);
    spec.set_phase(PhaseSpec::Stabilization(StabilizationParams {
        initial: Some(state(h1, v1, path, alpha1.to_degrees(), rate)),
        end_altitude_m: 25e3,
        envelope: EnvelopeSettings {
            form: EnvelopeForm::Allen,
            scale_height_m: None, // taken from the exponential atmosphere
            entry_rate_rad_s: Some(rate),
            entry_velocity_m_s: Some(v1),
            entry_flight_path_rad: Some(path.to_radians()),
        },
        ..StabilizationParams::default()
    }));
    let result = sarasim::mission::run_phase(&spec, sarasim::phase::PhaseName::Stabilization, None)
        .expect("capture run");
    let h = &result.history;
    let (q, amp, env) = (
        column(h, "dynamic_pressure_pa"),
        column(h, "aoa_amplitude_deg"),
        column(h, "envelope_aoa_deg"),
    );
    let p = &spec.platform;
    let mut worst: f64 = 0.0;
    let mut n = 0;
    for i in 0..q.len() {
        let omega = (c_m_alpha * q[i] * p.reference_area_m2 * p.reference_length_m
            / p.pitch_inertia_kg_m2)
            .sqrt();
        // The asymptotic form holds for z ≫ 1, and the instantaneous energy amplitude also
        // oscillates about the adiabatic one by O(ω̇/ω²) = O(1/z): the deviation seen is about
        // 0.2/z (1.7 % at z = 11, 0.4 % at z = 40), so compare from z = 15 on.
        if 2.0 * omega / lambda > 15.0 {
            worst = worst.max((amp[i] / env[i] - 1.0).abs());
            n += 1;
        }
    }
    assert!(n > 100);
    eprintln!("Allen: worst {worst:.4} over {n} samples");
    assert!(worst < 0.02, "Allen envelope off by {worst}");
}

#[test]
fn paper_envelope_differs_from_allen_by_the_printed_constant_speed_and_slope() {
    // The paper's eq 20 as printed uses 4 instead of 2π², the local speed instead of V_E and
    // dC_y/dα instead of C_Lα = C_Nα − C_A0: on a straight path (same γ) the ratio of the two
    // readings is (2/π²)^¼ (V_E/V) exp{−Sρ C_A0/(4mβ sinγ)}.
    let (m, cd, damping) = (215.0, 1.0, -0.1);
    let (h1, v1, path, rate) = (60e3, 2300.0, -75.0, 0.0153);
    let run = |form| {
        let mut spec = spec(m, cd, damping);
        spec.set_phase(PhaseSpec::Stabilization(StabilizationParams {
            // α = 0 and no rate: no lift, so the local path angle is exactly the entry one
            initial: Some(state(h1, v1, path, 0.0, 0.0)),
            end_altitude_m: 30e3,
            envelope: EnvelopeSettings {
                form,
                scale_height_m: Some(SCALE_HEIGHT_M),
                entry_rate_rad_s: Some(rate),
                entry_velocity_m_s: Some(v1),
                entry_flight_path_rad: Some(path.to_radians()),
            },
            ..StabilizationParams::default()
        }));
        let r = sarasim::mission::run_phase(&spec, sarasim::phase::PhaseName::Stabilization, None)
            .expect("run");
        let s = spec.platform.reference_area_m2;
        (r.history, s)
    };
    let (allen, s) = run(EnvelopeForm::Allen);
    let (paper, _) = run(EnvelopeForm::Paper);
    let sin_path = 75f64.to_radians().sin();
    let beta = 1.0 / SCALE_HEIGHT_M;
    let (alt, vel, ea, ep) = (
        column(&allen, "altitude_m"),
        column(&allen, "velocity_m_s"),
        column(&allen, "envelope_aoa_deg"),
        column(&paper, "envelope_aoa_deg"),
    );
    for i in (0..alt.len()).step_by(50) {
        let rho = density(alt[i]);
        let ratio = (2.0 / (PI * PI)).powf(0.25)
            * (v1 / vel[i])
            * (-s * rho * cd / (4.0 * m * beta * sin_path)).exp();
        assert!(
            // the slopes come from 1e-3 rad central differences (relative error ~2e-7)
            (ep[i] / ea[i] / ratio - 1.0).abs() < 1e-6,
            "at {} m: {} vs {ratio}",
            alt[i],
            ep[i] / ea[i]
        );
    }
}

#[test]
fn angle_of_attack_wraps_through_180_deg_while_tumbling_in_vacuum() {
    let mut spec = spec(215.0, 1.0, 0.0);
    spec.environment.atmosphere = AtmosphereModel::Vacuum;
    let rate = 1.0;
    spec.set_phase(PhaseSpec::Entry(EntryParams {
        initial: Some(state(120e3, 2000.0, -90.0, 170.0, rate)),
        end_altitude_m: 100e3,
        ..EntryParams::default()
    }));
    let result = sarasim::mission::run_phase(&spec, sarasim::phase::PhaseName::Entry, None)
        .expect("tumble runs");
    let h = &result.history;
    let (t, a, amp) = (
        column(h, "t_s"),
        column(h, "aoa_deg"),
        column(h, "aoa_amplitude_deg"),
    );
    assert!((t[t.len() - 1] - 10.0).abs() < 1e-6, "2000 m/s for 20 km");
    let mut wraps = 0;
    for i in 0..a.len() {
        assert!(a[i] > -180.0 && a[i] <= 180.0, "α = {}", a[i]);
        assert!(
            (amp[i] - 180.0).abs() < 1e-12,
            "a spinning body in vacuum tumbles"
        );
        if i > 0 {
            let mut step = a[i] - a[i - 1];
            if step < -180.0 {
                step += 360.0;
                wraps += 1;
            }
            let expected = (rate * (t[i] - t[i - 1])).to_degrees();
            assert!((step - expected).abs() < 1e-9, "step {step} vs {expected}");
        }
    }
    assert_eq!(wraps, 2, "10 rad from 170° passes +180° twice");
    let end = result.end.angle_of_attack_rad().to_degrees();
    assert!((end - a[a.len() - 1]).abs() < 1e-9);
}

#[test]
fn entry_overrides_the_incoming_angle_of_attack_and_keeps_its_rate() {
    let mut spec = spec(215.0, 1.0, 0.0);
    spec.set_phase(PhaseSpec::Entry(EntryParams {
        initial_aoa_rad: Some(120f64.to_radians()),
        end_altitude_m: 90e3,
        ..EntryParams::default()
    }));
    let incoming = FlightState {
        time_s: 400.0,
        ..state(100e3, 2200.0, -75.0, 3.0, 0.0153)
    };
    let r = sarasim::mission::run_phase(&spec, sarasim::phase::PhaseName::Entry, Some(&incoming))
        .expect("runs");
    let aoa0 = r.summary.get("aoa_start_deg").unwrap_or(f64::NAN);
    assert!((aoa0 - 120.0).abs() < 1e-9);
    let h = &r.history;
    assert!(
        (column(h, "t_s")[0] - 400.0).abs() < 1e-12,
        "mission time carries over"
    );
    assert!((column(h, "pitch_rate_rad_s")[0] - 0.0153).abs() < 1e-15);
    // no start state at all is an error, not a panic
    let mut bare = spec.clone();
    bare.set_phase(PhaseSpec::Entry(EntryParams::default()));
    assert!(matches!(
        sarasim::mission::run_phase(&bare, sarasim::phase::PhaseName::Entry, None),
        Err(sarasim::SimError::NoStartState { .. })
    ));
}

#[test]
fn energy_amplitude_is_conserved_through_a_large_swing_at_frozen_dynamic_pressure() {
    // The nonlinear pendulum C_m = −C_mα sin α released at 120° swings to −120° and back;
    // with q frozen (1e9 kg flying level) the energy-based amplitude must stay at 120° at every
    // sample, through the fast passage at α = 0, and the first swing must reach 120°.
    let mut spec = spec(1e9, 1.0, 0.0);
    spec.set_phase(PhaseSpec::Entry(EntryParams {
        initial: Some(state(40e3, 1000.0, 0.0, 120.0, 0.0)),
        end_altitude_m: 0.0,
        max_duration_s: 30.0,
        damping: DampingMode::Off,
        ..EntryParams::default()
    }));
    let result = sarasim::mission::run_phase(&spec, sarasim::phase::PhaseName::Entry, None)
        .expect("level flight runs");
    for a in column(&result.history, "aoa_amplitude_deg") {
        assert!((a - 120.0).abs() < 1e-3, "amplitude {a}");
    }
    let swing = result
        .summary
        .get("aoa_first_swing_deg")
        .unwrap_or(f64::NAN);
    assert!((swing - 120.0).abs() < 1e-4, "first swing {swing}");
}

#[test]
fn sara_scenario_chains_entry_into_stabilization_from_96_to_6_km() {
    // The bundled scenario, loaded as the CLI loads it: entry ends at the 50 km event and
    // stabilisation starts from exactly that state and ends at 6 km.
    let text = include_str!("../../../scenarios/sara.toml");
    let scenario = sarasim::scenario::load_str(text, "scenarios/sara.toml", &[])
        .unwrap_or_else(|e| panic!("sara.toml loads: {e}"));
    use sarasim::phase::PhaseName;
    let r = sarasim::mission::run(
        &scenario.spec,
        &[PhaseName::Entry, PhaseName::Stabilization],
    )
    .unwrap_or_else(|e| panic!("entry + stabilization run: {e}"));
    let (Some(e), Some(s)) = (r.phase(PhaseName::Entry), r.phase(PhaseName::Stabilization)) else {
        panic!("both phases ran");
    };
    assert!((e.end.altitude_m - 50e3).abs() < 1e-3);
    assert!((s.end.altitude_m - 6e3).abs() < 1e-3);
    let last_entry = e.history.last().map(|r| r.to_vec()).unwrap_or_default();
    let first_stab = s.history.row(0).map(|r| r.to_vec()).unwrap_or_default();
    // same time, altitude, speed and angle of attack at the boundary
    for col in ["t_s", "altitude_m", "velocity_m_s", "aoa_deg"] {
        let i = e.history.column_index(col).unwrap_or(usize::MAX);
        let j = s.history.column_index(col).unwrap_or(usize::MAX);
        assert!((last_entry[i] - first_stab[j]).abs() < 1e-9, "{col} jumps");
    }
    assert!(e.warnings.is_empty() && s.warnings.is_empty());
}

#[test]
fn leaving_an_error_policy_mach_table_ends_the_phase_with_an_error() {
    use sarasim::aero::{AeroCoefficients, MachPolicy, Table};
    // a table valid for Mach 2-10 only: the ballistic fall slows below Mach 2 before 5 km
    let c = |a: f64, n: f64, m: f64| AeroCoefficients {
        axial: a,
        normal: n,
        moment: m,
    };
    let values = [
        c(1.0, 0.0, 0.0),
        c(0.0, 1.2, -0.2),
        c(-1.0, 0.0, 0.0),
        c(1.0, 0.0, 0.0),
        c(0.0, 1.2, -0.2),
        c(-1.0, 0.0, 0.0),
    ];
    let table = Table::new(
        vec![0.0, 90.0, 180.0],
        vec![2.0, 10.0],
        &values,
        MachPolicy::Error,
    )
    .unwrap_or_else(|e| panic!("valid table: {e:?}"));
    let mut spec = spec(215.0, 1.0, 0.0);
    if let Some(a) = spec.aero.as_mut() {
        a.model = StaticModel::Table(table);
    }
    spec.set_phase(PhaseSpec::Entry(EntryParams {
        initial: Some(state(80e3, 2300.0, -75.0, 0.0, 0.0)),
        end_altitude_m: 5e3,
        ..EntryParams::default()
    }));
    match sarasim::mission::run_phase(&spec, sarasim::phase::PhaseName::Entry, None) {
        Err(sarasim::SimError::Model { message, .. }) => {
            assert!(message.contains("Mach"), "{message}");
        }
        other => panic!("expected a Mach range error, got {other:?}"),
    }
}

/// Step-size convergence of the stabilization phase at the tolerance scenarios/sara.toml uses
/// for it (rtol = atol = 1e-8, DOP853 under `method = "auto"`): from the same entry end state,
/// every summary scalar is within 1e-5 relative, or 1e-5 in its own unit (deg, s, g, m/s) for
/// values below 1 such as the phase of the oscillation at 6 km (aoa_end_deg ≈ −0.11° while the
/// amplitude is 0.6°), of an rtol 1e-11 run. Measured worst: 2.2e-6° on aoa_end_deg;
/// docs/validation.md, Stabilisation.
#[test]
fn stabilization_at_the_scenario_tolerance_is_converged() {
    use sarasim::mission;
    use sarasim::phase::PhaseName;
    let text = include_str!("../../../scenarios/sara.toml");
    let spec = |sets: &[&str]| {
        let overrides: Vec<sarasim::scenario::Override> =
            sets.iter().map(|s| s.parse().expect("override")).collect();
        sarasim::scenario::load_str(text, "sara.toml", &overrides)
            .expect("sara.toml loads")
            .spec
    };
    let nominal = spec(&[]);
    let stab = nominal.stabilization().expect("stabilization");
    assert_eq!(
        (stab.rtol, stab.atol),
        (Some(1e-8), Some(1e-8)),
        "the scenario's choice"
    );
    let entry = mission::run_phase(&nominal, PhaseName::Entry, None).expect("entry");
    let run = |s: &MissionSpec| {
        mission::run_phase(s, PhaseName::Stabilization, Some(&entry.end)).expect("stabilization")
    };
    let coarse = run(&nominal);
    let fine = run(&spec(&[
        "stabilization.rtol=1e-11",
        "stabilization.atol=1e-11",
    ]));
    let (n_coarse, n_fine) = (
        coarse.solver.rhs_evaluations as f64,
        fine.solver.rhs_evaluations as f64,
    );
    assert!(
        n_fine > 1.5 * n_coarse,
        "{n_fine} vs {n_coarse}: the runs differ in steps"
    );
    let mut checked = 0;
    for e in coarse.summary.entries() {
        let reference = fine.summary.get(&e.key).expect("same keys");
        if reference.is_nan() {
            assert!(e.value.is_nan(), "{}", e.key);
            continue;
        }
        let err = (e.value - reference).abs();
        assert!(
            err <= 1e-5 * reference.abs().max(1.0),
            "{}: {} vs {reference}",
            e.key,
            e.value
        );
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} scalars compared");
}

/// The bundled scenario's entry + stabilization with `sets`, as the CLI loads it.
fn sara_entry_and_stabilization(sets: &[&str]) -> sarasim::mission::MissionResult {
    use sarasim::phase::PhaseName;
    let text = include_str!("../../../scenarios/sara.toml");
    let overrides: Vec<sarasim::scenario::Override> =
        sets.iter().map(|s| s.parse().expect("override")).collect();
    let spec = sarasim::scenario::load_str(text, "sara.toml", &overrides)
        .expect("sara.toml loads")
        .spec;
    sarasim::mission::run(&spec, &[PhaseName::Entry, PhaseName::Stabilization])
        .expect("entry + stabilization run")
}

/// The summaries are located inside the integration steps: the same, bit for bit, whatever
/// the history's interval and without any history (as campaigns run).
#[test]
fn summaries_do_not_depend_on_the_output_interval_or_the_history() {
    let reference = sara_entry_and_stabilization(&[]);
    let coarse = sara_entry_and_stabilization(&[
        "entry.output_interval_s=0.7",
        "stabilization.output_interval_s=1.3",
    ]);
    let mut without = reference.clone();
    let mut spec = {
        let text = include_str!("../../../scenarios/sara.toml");
        sarasim::scenario::load_str(text, "sara.toml", &[])
            .expect("loads")
            .spec
    };
    spec.summaries_only();
    use sarasim::phase::PhaseName;
    without.phases = sarasim::mission::run(&spec, &[PhaseName::Entry, PhaseName::Stabilization])
        .expect("runs")
        .phases;
    for (label, other) in [("0.7 / 1.3 s rows", &coarse), ("no history", &without)] {
        for (a, b) in reference.phases.iter().zip(&other.phases) {
            for e in a.summary.entries() {
                let v = b.summary.get(&e.key).expect("same keys");
                assert!(
                    v.to_bits() == e.value.to_bits(),
                    "{label}: {}.{} {v} vs {}",
                    a.phase,
                    e.key,
                    e.value
                );
            }
        }
    }
    assert!(without.phases.iter().all(|p| p.history.is_empty()));
    assert!(coarse.phases[1].history.len() < 100);
}

/// The load and pressure maxima are the peaks between the step ends: no sample of a 1 ms
/// history exceeds them, and the largest sample is short of them by at most the sampling
/// bias of a sine crest, 1 − cos(ω Δt / 2) ≈ (ω Δt)²/8 = 1e-5 for ω = 9 rad/s (the pitch
/// oscillation at maximum q), Δt = 1 ms. The summaries are those of the scenario's own 20 ms
/// history, which sampled maxima were up to 4e-3 low.
#[test]
fn load_maxima_are_located_between_the_samples() {
    let nominal = sara_entry_and_stabilization(&[]);
    let r = sara_entry_and_stabilization(&[
        "entry.output_interval_s=0.001",
        "stabilization.output_interval_s=0.001",
    ]);
    for (p, n) in r.phases.iter().zip(&nominal.phases) {
        let h = &p.history;
        for (key, col) in [
            ("max_lateral_g", "lateral_g"),
            ("max_axial_g", "axial_g"),
            ("max_dynamic_pressure_pa", "dynamic_pressure_pa"),
            ("max_heat_flux_w_m2", "heat_flux_w_m2"),
        ] {
            let exact = n.summary.get(key).expect("key");
            let sampled = column(h, col).iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(
                sampled <= exact * (1.0 + 1e-12),
                "{}.{key}: a sample {sampled} above the peak {exact}",
                p.phase
            );
            assert!(
                sampled >= exact * (1.0 - 2e-5),
                "{}.{key}: {exact} vs samples up to {sampled}",
                p.phase
            );
        }
        // the time of the lateral maximum is a sample's to within one interval
        let t0 = column(h, "t_s")[0];
        let lat = column(h, "lateral_g");
        let t = column(h, "t_s");
        let i = (0..lat.len())
            .max_by(|&a, &b| lat[a].abs().total_cmp(&lat[b].abs()))
            .expect("rows");
        let t_max = p.summary.get("time_max_lateral_g_s").expect("key") + t0;
        assert!(
            (t[i] - t_max).abs() <= 1e-3,
            "{}: {} vs {t_max}",
            p.phase,
            t[i]
        );
    }
}

#[test]
fn a_platform_that_tumbles_through_the_whole_entry_is_never_captured() {
    // 1 rad/s at 96 km, entry ended at 90 km: the rotation's energy is thirty times the
    // restoring moment's barrier there, so the platform tumbles to the end. time_capture_s
    // was 0 ("never tumbled"); it is NaN (never captured) with captured = 0.
    let text = include_str!("../../../scenarios/sara.toml");
    let entry = |sets: &[(&str, &str)]| {
        let o: Vec<_> = sets
            .iter()
            .map(|(k, v)| sarasim::scenario::Override::new(k, v).unwrap())
            .collect();
        let sc = sarasim::scenario::load_str(text, "scenarios/sara.toml", &o).unwrap();
        let r = sarasim::mission::run(&sc.spec, &[sarasim::phase::PhaseName::Entry]).unwrap();
        r.phase(sarasim::phase::PhaseName::Entry)
            .unwrap()
            .summary
            .clone()
    };
    let tumbling = entry(&[
        ("entry.end_altitude_km", "90"),
        ("entry.initial.pitch_rate_rad_s", "1.0"),
    ]);
    assert_eq!(tumbling.get("aoa_amplitude_end_deg"), Some(180.0));
    assert!(tumbling.get("time_capture_s").unwrap().is_nan());
    assert_eq!(tumbling.get("captured"), Some(0.0));
    // the bundled entry (120°, 0.0153 rad/s) oscillates by the end: captured
    let nominal = entry(&[]);
    assert!(nominal.get("time_capture_s").unwrap().is_finite());
    assert_eq!(nominal.get("captured"), Some(1.0));
}
