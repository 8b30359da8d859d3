//! Out of the pitch plane: a rolled start (β ≠ 0, the same motion), torque-free tumbling above
//! the atmosphere, coning in it; no allocation per step.

use sarasim::dynamics::FlightDynamics;
use sarasim::dynamics::rigid_body::math::mat_t_vec;
use sarasim::dynamics::rigid_body::{Quaternion, RigidBodyModel, platform_inertia};
use sarasim::state::Motion3d;

use crate::common::*;
use crate::counting_alloc::allocations;

/// The six_dof hand-over state of `s` (its planar configuration) with the body rolled about
/// its own axis by `roll_rad` (the same inertial motion: the rates re-expressed in the rolled
/// axes), or with the body rates `rates` when given.
pub(crate) fn three_d(
    spec: &MissionSpec,
    s: &FlightState,
    roll_rad: f64,
    rates: Option<[f64; 3]>,
) -> FlightState {
    let aero = spec
        .aero
        .as_ref()
        .unwrap_or_else(|| panic!("sara has [aero]"));
    let model = RigidBodyModel {
        environment: &spec.environment,
        platform: &spec.platform,
        aero,
        inertia: platform_inertia(&spec.platform).unwrap_or_else(|e| panic!("{e}")),
        ground_altitude_m: 0.0,
    };
    let y = model.state_of(s);
    let mut out = model.flight_state(s.time_s, &y, s);
    let m = out
        .motion_3d
        .unwrap_or_else(|| panic!("a six_dof state has a 3-D part"));
    let roll = Quaternion::from_axis_angle([1.0, 0.0, 0.0], roll_rad);
    let attitude = Quaternion::from_array(m.attitude_local) * roll;
    out.motion_3d = Some(Motion3d {
        attitude_local: attitude.to_array(),
        body_rate_rad_s: rates
            .unwrap_or_else(|| mat_t_vec(&roll.rotation_matrix(), m.body_rate_rad_s)),
        crossrange_velocity_m_s: m.crossrange_velocity_m_s,
        booster: m.booster,
    });
    out
}

fn entry_start(spec: &MissionSpec) -> FlightState {
    spec.entry()
        .and_then(|e| e.interface_state())
        .unwrap_or_else(|| panic!("sara.toml has [entry.initial]"))
}

#[test]
fn a_rolled_start_flies_the_same_motion_with_sideslip() {
    // An axisymmetric body rolled about its own axis by φ, its rates re-expressed in the rolled
    // axes, is the same physical body in the same motion (no roll moment, I_yy = I_zz): the
    // total angle of attack, the pitch, the amplitude and the loads are the planar flight's,
    // and the air velocity (u, v, w) = (cos α, sin φ sin α, cos φ sin α) V gives
    // sin β = sin φ sin α.
    let spec = sara(&["integrator.rtol=1e-12", "integrator.atol=1e-12"]).spec;
    let start = entry_start(&spec);
    let phi = 40f64.to_radians();
    let planar = fly_from(&spec, DynamicsModel::Planar, PhaseName::Entry, &start);
    let rolled = three_d(&spec, &start, phi, None);
    let six = fly_from(&spec, DynamicsModel::SixDof, PhaseName::Entry, &rolled);
    assert_eq!(planar.history.len(), six.history.len());
    let alpha = column(&planar.history, "aoa_deg");
    let total = column(&six.history, "total_aoa_deg");
    let beta = column(&six.history, "beta_deg");
    let mut worst_beta = 0.0f64;
    for (i, a) in alpha.iter().enumerate() {
        assert!(
            (a.abs() - total[i]).abs() < 1e-7,
            "row {i}: α_t {} vs |α| {a}",
            total[i]
        );
        let expected = (phi.sin() * a.to_radians().sin()).asin().to_degrees();
        assert!(
            (beta[i] - expected).abs() < 1e-7,
            "row {i}: β {} vs {expected}",
            beta[i]
        );
        worst_beta = worst_beta.max(beta[i].abs());
    }
    assert!(
        worst_beta > 30.0,
        "the rolled start has sideslip: {worst_beta}°"
    );
    for (name, other, tol) in [
        ("pitch_deg", "pitch_deg", 1e-7),
        ("aoa_amplitude_deg", "aoa_amplitude_deg", 1e-6),
        ("altitude_m", "altitude_m", 1e-6),
        ("lateral_g", "total_lateral_g", 1e-7),
    ] {
        let a = column(&planar.history, name);
        let b = column(&six.history, other);
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            assert!(
                (x.abs() - y.abs()).abs() < tol,
                "row {i}: {name} {x} vs {other} {y}"
            );
        }
    }
    // no roll rate, no coning: the oscillation stays in one plane
    for name in ["roll_rate_rad_s", "coning_rate_rad_s"] {
        let worst = column(&six.history, name)
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(worst < 1e-7, "{name} reaches {worst:e}");
    }
    for key in [
        "max_lateral_g",
        "max_axial_g",
        "aoa_amplitude_end_deg",
        "heat_load_j_m2",
    ] {
        let (a, b) = (planar.summary.get(key), six.summary.get(key));
        let (Some(a), Some(b)) = (a, b) else {
            panic!("{key} in both summaries");
        };
        assert!(relative(a, b, 1e-12) < 1e-8, "{key}: {a} vs {b}");
    }
}

#[test]
fn a_tumble_above_the_atmosphere_keeps_its_angular_momentum_and_cones_at_the_body_cone_rate() {
    // From 140 km to 101 km, above the aerodynamics' activation altitude (100 km): torque-free.
    // For the axisymmetric body (I_a roll, I_t pitch = yaw) Euler's equations give p constant
    // and (q + i r) turning at the body-cone rate λ = (I_a − I_t)/I_t · p, so
    // |H| = √((I_a p)² + I_t² (q² + r²)) is constant (Landau & Lifshitz §33). At rtol 1e-12
    // the integrator's drift, about rtol × ∫|ω| dt (45 rad here), is below the 1e-9 checked.
    let spec = sara(&[
        "entry.end_altitude_km=101",
        "integrator.rtol=1e-12",
        "integrator.atol=1e-12",
    ])
    .spec;
    let (p0, q0, r0) = (2.0, 0.5, -0.3);
    let start = FlightState {
        altitude_m: 140e3,
        ..entry_start(&spec)
    };
    let start = three_d(&spec, &start, 0.0, Some([p0, q0, r0]));
    let r = fly_from(&spec, DynamicsModel::SixDof, PhaseName::Entry, &start);
    let (ia, it) = (
        spec.platform.roll_inertia_kg_m2,
        spec.platform.pitch_inertia_kg_m2,
    );
    let lambda = (ia - it) / it * p0;
    let h0 = ((ia * p0).powi(2) + it * it * (q0 * q0 + r0 * r0)).sqrt();
    let t = column(&r.history, "t_s");
    let p = column(&r.history, "roll_rate_rad_s");
    let q = column(&r.history, "pitch_rate_rad_s");
    let rr = column(&r.history, "yaw_rate_rad_s");
    let duration = t[t.len() - 1] - t[0];
    assert!(duration > 20.0, "a long tumble: {duration} s");
    let (mut worst_h, mut worst_phase) = (0.0f64, 0.0f64);
    for i in 0..t.len() {
        assert!((p[i] - p0).abs() < 1e-12, "p constant: {}", p[i]);
        let h = ((ia * p[i]).powi(2) + it * it * (q[i] * q[i] + rr[i] * rr[i])).sqrt();
        worst_h = worst_h.max(((h - h0) / h0).abs());
        let expected = r0.atan2(q0) + lambda * (t[i] - t[0]);
        let d = rr[i].atan2(q[i]) - expected;
        worst_phase = worst_phase.max(d.sin().atan2(d.cos()).abs());
    }
    eprintln!(
        "|H| {worst_h:.2e} relative, body-cone phase {worst_phase:.2e} rad over {duration:.1} s"
    );
    assert!(worst_h < 1e-9, "|H| drifts by {worst_h:e}");
    assert!(
        worst_phase < 1e-6,
        "body-cone phase off by {worst_phase:e} rad"
    );
}

#[test]
fn a_spinning_start_with_sideslip_cones_in_the_atmosphere() {
    // Rolled 60° (β ≠ 0 from the start) and spinning at 1 rad/s: the oscillation's plane turns
    // (coning); the outputs stay consistent with the geometry of the air velocity in body axes,
    // cos α_t = cos α cos β, and the total lateral load bounds its x-z component.
    let spec = sara(&[]).spec;
    let start = entry_start(&spec);
    let rolled = three_d(&spec, &start, 60f64.to_radians(), None);
    let rates = rolled
        .motion_3d
        .map(|m| m.body_rate_rad_s)
        .unwrap_or_default();
    let spinning = three_d(
        &spec,
        &start,
        60f64.to_radians(),
        Some([1.0, rates[1], rates[2]]),
    );
    let six = fly_from(&spec, DynamicsModel::SixDof, PhaseName::Entry, &spinning);
    let h = &six.history;
    let (alpha, beta, total) = (
        column(h, "aoa_deg"),
        column(h, "beta_deg"),
        column(h, "total_aoa_deg"),
    );
    let (lat, tot) = (column(h, "lateral_g"), column(h, "total_lateral_g"));
    let coning = column(h, "coning_rate_rad_s");
    for i in 0..alpha.len() {
        let (a, b, t) = (
            alpha[i].to_radians(),
            beta[i].to_radians(),
            total[i].to_radians(),
        );
        assert!(
            (t.cos() - a.cos() * b.cos()).abs() < 1e-12,
            "row {i}: α_t vs α, β"
        );
        assert!(
            lat[i].abs() <= tot[i] + 1e-12,
            "row {i}: lateral load components"
        );
    }
    let moving = coning.iter().filter(|c| c.abs() > 0.1).count();
    assert!(
        moving > coning.len() / 2,
        "the plane of α_t turns: {moving} of {} rows",
        coning.len()
    );
    assert!(beta.iter().any(|b| b.abs() > 10.0) && alpha.iter().any(|a| a.abs() > 10.0));
    assert!(six.summary.get("max_lateral_g").is_some_and(f64::is_finite));
}

#[test]
fn the_six_dof_entry_allocates_nothing_per_step() {
    // Without a history the phase's allocations (the warnings, the summary, the clone of the
    // aerodynamics) do not depend on how many steps it takes: two tolerances, one count.
    let mut spec = sara(&[]).spec;
    spec.dynamics = DynamicsModel::SixDof;
    if let Some(e) = spec.entry_mut() {
        e.history = sarasim::history::HistoryMode::None;
    }
    let start = entry_start(&spec);
    let mut counts = Vec::new();
    for rtol in [1e-7, 1e-10] {
        spec.integrator.rtol = rtol;
        spec.integrator.atol = rtol;
        let _ = mission::run_phase(&spec, PhaseName::Entry, Some(&start)); // warm-up
        let before = allocations();
        let r = mission::run_phase(&spec, PhaseName::Entry, Some(&start));
        let after = allocations();
        let r = r.unwrap_or_else(|e| panic!("entry: {e}"));
        counts.push((after - before, r.solver.rhs_evaluations));
    }
    let ((a0, n0), (a1, n1)) = (counts[0], counts[1]);
    assert!(
        n1 > 3 * n0,
        "the tighter run takes more steps: {n0} vs {n1} evaluations"
    );
    assert_eq!(a0, a1, "allocations {a0} ({n0} evaluations) vs {a1} ({n1})");
}
