//! The pitch oscillation: small-angle frequency, the Tobak-Allen and Allen envelopes, the paper's envelope, tumbling, the energy amplitude.

use crate::common::*;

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
