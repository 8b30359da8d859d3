//! The descent in three dimensions (`[dynamics] model = "six_dof"`). The riser pendulum: small
//! swings in two orthogonal vertical planes have the linearised riser pendulum's frequency and
//! damping (the roots of its characteristic cubic, as in the planar check of `physics`), and a
//! conical swing (the two planes' modes a quarter period apart) keeps its amplitude on that
//! envelope. Without air loads and canopies the body falls torque-free: angular momentum,
//! rotational energy and mechanical energy are conserved.

use sarasim::dynamics::DynamicsModel;
use sarasim::dynamics::rigid_body::Quaternion;
use sarasim::state::Motion3d;

use crate::common::*;

/// Roots of s³ + c2 s² + c1 s + c0 with one real root and a complex pair: (σ, Ω) of the pair
/// σ ± iΩ.
fn complex_pair(c2: f64, c1: f64, c0: f64) -> (f64, f64) {
    let p = |s: f64| ((s + c2) * s + c1) * s + c0;
    let dp = |s: f64| (3.0 * s + 2.0 * c2) * s + c1;
    let mut r = -c2 - 1.0;
    for _ in 0..100 {
        r -= p(r) / dp(r);
    }
    let b = c2 + r;
    let c = c1 + r * b;
    (-b / 2.0, (c - b * b / 4.0).sqrt())
}

/// The swing to fly: the start's deviation of the axis from the downward vertical towards
/// downrange (`delta_d`) and crossrange (`delta_c`), rad, as multiples of the oscillatory
/// eigenvector's real part (`re`) and imaginary part (`im`).
struct Swing {
    /// (re, im) weights of the mode in the downrange plane and in the crossrange plane.
    downrange: (f64, f64),
    crossrange: (f64, f64),
}

/// Flies `swing` (amplitude `delta0`) under six_dof; returns the history's t, swing and swing
/// azimuth, and (σ, Ω) of the linearised model.
fn fly(swing: &Swing, delta0: f64) -> (PhaseResult, f64, f64) {
    // The planar check's case (physics.rs): steady vertical descent at V, T = m g, riser d
    // behind the CG on the axis, no platform aerodynamics; a = T/(m V),
    //   J s³ + a (J + m d²) s² + d T s + d T a = 0.
    let (rho, v, g) = (1.0, 10.0, 9.80665);
    let mut s = spec(
        constant_density(rho),
        Gravity::Constant { g_m_s2: g },
        EarthShape::Flat,
        Wind::None,
    );
    s.dynamics = DynamicsModel::SixDof;
    let m = s.platform.mass_kg;
    let jp = s.platform.pitch_inertia_kg_m2;
    let d = s.platform.length_m - s.platform.cg_from_nose_m;
    let cds = 2.0 * m * g / (rho * v * v);
    let t_rope = m * g;
    let a = t_rope / (m * v);
    let (sigma, omega) = complex_pair(
        a * (1.0 + m * d * d / jp),
        d * t_rope / jp,
        d * t_rope * a / jp,
    );
    // The eigenvector with δ = 1: dδ/dt = s, u = a d s/(s + a), s = σ + iΩ.
    let (nr, ni) = (a * d * sigma, a * d * omega);
    let (dr, di) = (sigma + a, omega);
    let den = dr * dr + di * di;
    let (u_re, u_im) = ((nr * dr + ni * di) / den, (ni * dr - nr * di) / den);
    // (δ, dδ/dt, u) of a mode weighted (re, im) at t = 0
    let mode = |(wr, wi): (f64, f64)| {
        (
            delta0 * wr,
            delta0 * (wr * sigma + wi * omega),
            delta0 * (wr * u_re + wi * u_im),
        )
    };
    let (dd, rate_d, u_d) = mode(swing.downrange);
    let (dc, rate_c, u_c) = mode(swing.crossrange);
    // the attitude: the axis from the downward vertical by dd towards d̂ (pitch −90° + dd),
    // then turned by dc towards ĉ; the rates: dδ_d/dt about the body y axis (nose-up), dδ_c/dt
    // about x_B × ĉ, which is −z_B in the planar attitude
    let theta = -PI / 2.0 + dd;
    let (st, ct) = theta.sin_cos();
    let planar =
        Quaternion::from_rotation_matrix(&[[ct, 0.0, st], [0.0, -1.0, 0.0], [st, 0.0, -ct]]);
    // a rotation by dc about the horizontal axis x_B × ĉ ≈ d̂ (in the local frame)
    let x_b = [ct, 0.0, st];
    let axis = [-x_b[2], 0.0, x_b[0]]; // x_B × ĉ with ĉ = (0, 1, 0)
    let n = (axis[0] * axis[0] + axis[2] * axis[2]).sqrt();
    let tilt = Quaternion::from_axis_angle([axis[0] / n, 0.0, axis[2] / n], dc);
    let w0 = -v;
    let mut init = state(2000.0, v, -90.0, 0.0);
    init.pitch_rad = theta;
    init.velocity_m_s = u_d.hypot(w0);
    init.flight_path_angle_rad = w0.atan2(u_d);
    init.motion_3d = Some(Motion3d {
        attitude_local: (tilt * planar).normalized().to_array(),
        body_rate_rad_s: [0.0, rate_d, -rate_c],
        crossrange_velocity_m_s: u_c,
        booster: None,
    });
    let mut pr = params(init, vec![chute("main", 1.0, cds, at_time(0.0))]);
    pr.platform_aero = PlatformAero::Off;
    pr.history = HistoryMode::Interval(0.01);
    pr.settled_model = SettledModel::Full;
    pr.ground_altitude_m = 2000.0 - 25.0 * v;
    s.set_phase(PhaseSpec::Descent(pr));
    let r = sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Descent, None)
        .unwrap_or_else(|e| panic!("descent: {e}"));
    (r, sigma, omega)
}

/// The axis's deviation from the downward vertical towards downrange and crossrange at each
/// row, rad.
fn deviations(r: &PhaseResult) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t = col(r, "t_phase_s");
    let swing = col(r, "swing_deg");
    let az = col(r, "swing_azimuth_deg");
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (s, a) in swing.iter().zip(&az) {
        let (sa, ca) = a.to_radians().sin_cos();
        x.push(s.to_radians() * ca);
        y.push(s.to_radians() * sa);
    }
    (t, x, y)
}

#[test]
fn small_swings_in_two_orthogonal_planes_have_the_linearised_pendulum_frequency() {
    // The mode's real part in the downrange plane, then in the crossrange plane: δ(t) =
    // δ0 e^{σt} cos Ωt in its plane, nothing in the other. The nonlinear terms are cubic
    // (relative δ0² ≈ 7.6e-5), as in the planar check.
    let delta0 = 0.5f64.to_radians();
    for (swing, in_plane) in [
        (
            Swing {
                downrange: (1.0, 0.0),
                crossrange: (0.0, 0.0),
            },
            0,
        ),
        (
            Swing {
                downrange: (0.0, 0.0),
                crossrange: (1.0, 0.0),
            },
            1,
        ),
    ] {
        let (r, sigma, omega) = fly(&swing, delta0);
        let (t, x, y) = deviations(&r);
        let (along, across) = if in_plane == 0 { (&x, &y) } else { (&y, &x) };
        let (mut worst, mut off): (f64, f64) = (0.0, 0.0);
        for i in 0..t.len() {
            let exact = delta0 * (sigma * t[i]).exp() * (omega * t[i]).cos();
            worst = worst.max((along[i] - exact).abs());
            off = off.max(across[i].abs());
        }
        eprintln!(
            "plane {in_plane}: worst {:.2e} of δ0, out of plane {:.2e} of δ0",
            worst / delta0,
            off / delta0
        );
        assert!(worst < 1e-4 * delta0, "plane {in_plane}: worst {worst} rad");
        assert!(
            off < 1e-9 * delta0,
            "plane {in_plane}: out of plane {off} rad"
        );
    }
}

#[test]
fn a_conical_swing_keeps_the_linearised_amplitude_envelope() {
    // The mode in the downrange plane and its quarter-period shift in the crossrange plane:
    // δ_d = δ0 e^{σt} cos Ωt, δ_c = δ0 e^{σt} sin Ωt, so the swing angle is the envelope
    // δ0 e^{σt} and its azimuth turns at Ω.
    let delta0 = 0.5f64.to_radians();
    let (r, sigma, omega) = fly(
        &Swing {
            downrange: (1.0, 0.0),
            crossrange: (0.0, 1.0),
        },
        delta0,
    );
    let (t, x, y) = deviations(&r);
    let (mut worst_env, mut worst): (f64, f64) = (0.0, 0.0);
    for i in 0..t.len() {
        let env = delta0 * (sigma * t[i]).exp();
        let (sw, cw) = (omega * t[i]).sin_cos();
        worst_env = worst_env.max((x[i].hypot(y[i]) - env).abs());
        worst = worst.max((x[i] - env * cw).hypot(y[i] - env * sw));
    }
    eprintln!(
        "conical: envelope {:.2e} of δ0, position {:.2e} of δ0 over {} s (σ = {sigma}, Ω = {omega})",
        worst_env / delta0,
        worst / delta0,
        t.last().copied().unwrap_or(0.0)
    );
    assert!(worst_env < 1e-4 * delta0, "envelope off by {worst_env} rad");
    assert!(worst < 1e-4 * delta0, "swing off by {worst} rad");
}

#[test]
fn without_air_loads_and_canopies_the_body_falls_torque_free() {
    // No platform aerodynamics, a parachute that never deploys, uniform gravity over the flat
    // Earth: the angular momentum about the CG (local = inertial axes), the rotational energy
    // and ½ v² + g h are constants of the motion; the integrator runs at 1e-12.
    let g = 9.80665;
    let mut s = spec(
        constant_density(1.0),
        Gravity::Constant { g_m_s2: g },
        EarthShape::Flat,
        Wind::None,
    );
    s.dynamics = DynamicsModel::SixDof;
    let mut init = state(2000.0, 60.0, -30.0, 0.0);
    let attitude = Quaternion::from_axis_angle([0.3, -0.5, 0.8], 1.1);
    init.motion_3d = Some(Motion3d {
        attitude_local: attitude.normalized().to_array(),
        body_rate_rad_s: [2.5, 0.4, -0.7],
        crossrange_velocity_m_s: 12.0,
        booster: None,
    });
    let mut pr = params(init, vec![chute("main", 1.0, 40.0, Trigger::never())]);
    pr.platform_aero = PlatformAero::Off;
    pr.history = HistoryMode::None;
    pr.settled_model = SettledModel::Full;
    pr.rtol = Some(1e-12);
    pr.atol = Some(1e-12);
    s.set_phase(PhaseSpec::Descent(pr));
    let r = sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Descent, None)
        .unwrap_or_else(|e| panic!("descent: {e}"));
    let p = &s.platform;
    let inertia = [
        p.roll_inertia_kg_m2,
        p.pitch_inertia_kg_m2,
        p.pitch_inertia_kg_m2,
    ];
    let invariants = |f: &FlightState| {
        let m3 = f.motion_3d.unwrap_or_else(|| panic!("a 3-D state"));
        let w = m3.body_rate_rad_s;
        let iw = [inertia[0] * w[0], inertia[1] * w[1], inertia[2] * w[2]];
        let rot = Quaternion::from_array(m3.attitude_local)
            .normalized()
            .rotation_matrix();
        let h: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| rot[i][j] * iw[j]).sum())
            .collect();
        let e_rot = 0.5 * (w[0] * iw[0] + w[1] * iw[1] + w[2] * iw[2]);
        let v2 = f.velocity_m_s.powi(2) + m3.crossrange_velocity_m_s.powi(2);
        (h, e_rot, 0.5 * v2 + g * f.altitude_m)
    };
    let (h0, e0, m0) = invariants(&init);
    let (h1, e1, m1) = invariants(&r.end);
    let dh = (0..3).map(|i| (h1[i] - h0[i]).powi(2)).sum::<f64>().sqrt();
    let h_norm = h0.iter().map(|x| x * x).sum::<f64>().sqrt();
    eprintln!(
        "after {:.1} s: |ΔH|/|H| {:.2e}, ΔE_rot/E_rot {:.2e}, Δ(v²/2 + g h) {:.2e} of it",
        r.end.time_s - init.time_s,
        dh / h_norm,
        (e1 - e0).abs() / e0,
        (m1 - m0).abs() / m0
    );
    assert!(
        r.end.altitude_m.abs() < 1e-6,
        "lands at {}",
        r.end.altitude_m
    );
    assert!(dh < 1e-9 * h_norm, "|ΔH| = {dh} of {h_norm}");
    assert!((e1 - e0).abs() < 1e-9 * e0, "E_rot {e0} → {e1}");
    assert!((m1 - m0).abs() < 1e-9 * m0, "v²/2 + g h {m0} → {m1}");
}
