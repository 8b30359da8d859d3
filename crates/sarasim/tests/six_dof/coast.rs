//! The coast flown as the rigid body in three dimensions: the planar limit, torque-free
//! rotation over the coast, the residual acceleration at an experiment off the axis, the
//! hand-over to the six_dof entry, no allocation per step.

use sarasim::state::Motion3d;

use crate::common::*;
use crate::counting_alloc::allocations;
use crate::out_of_plane::three_d;

/// sara.toml's coast start (`[coast.initial]`: 140 km, 0.0153 rad/s).
fn coast_start(spec: &MissionSpec) -> FlightState {
    spec.coast()
        .and_then(|c| c.initial)
        .unwrap_or_else(|| panic!("sara.toml has [coast.initial]"))
}

/// The rows of `h` on its output grid t0 + k·1 s (the recorded events' rows left out: the
/// two models place the microgravity crossings at different times).
fn grid_rows(h: &History) -> Vec<usize> {
    let t = column(h, "t_s");
    (0..t.len())
        .filter(|&i| {
            let k = t[i] - t[0];
            (k - k.round()).abs() < 1e-6
        })
        .collect()
}

/// Planar and six_dof coasts from sara.toml's `[coast.initial]` with `sets`.
fn both(sets: &[&str]) -> (PhaseResult, PhaseResult) {
    let spec = sara(sets).spec;
    let start = coast_start(&spec);
    (
        fly_from(&spec, DynamicsModel::Planar, PhaseName::Coast, &start),
        fly_from(&spec, DynamicsModel::SixDof, PhaseName::Coast, &start),
    )
}

const TIGHT: [&str; 2] = ["integrator.rtol=1e-13", "integrator.atol=1e-13"];

/// Summary keys that follow from the residual's total, which in three dimensions is the
/// vector sum's magnitude and in the plane its upper bound (`phase::microgravity`).
const RESIDUAL_KEYS: [&str; 3] = [
    "g_residual_max",
    "time_below_1e-4_g_s",
    "time_below_1e-5_g_s",
];

#[test]
fn the_six_dof_coast_in_the_pitch_plane_is_the_planar_coast() {
    let (planar, six) = both(&TIGHT);
    // summaries: every value to 1e-9 but the residual total's
    let mut worst = (0.0f64, String::new());
    for e in planar.summary.entries() {
        let (key, a) = (e.key.as_str(), e.value);
        let b = six
            .summary
            .get(key)
            .unwrap_or_else(|| panic!("six_dof coast summary has {key}"));
        if RESIDUAL_KEYS.contains(&key) {
            continue;
        }
        let r = relative(a, b, 1e-12);
        if r > worst.0 {
            worst = (r, key.to_string());
        }
    }
    eprintln!("coast summary: {:.2e} ({})", worst.0, worst.1);
    assert!(
        worst.0 < 1e-9,
        "summary {} differs by {:e}",
        worst.1,
        worst.0
    );
    // history on the output grid: every planar column but the total
    let (rp, rs) = (grid_rows(&planar.history), grid_rows(&six.history));
    assert_eq!(rp.len(), rs.len(), "grid rows");
    assert!(rp.len() > 300, "a long coast: {} rows", rp.len());
    let mut worst = (0.0f64, String::new());
    for name in planar.history.columns() {
        if name == "g_residual" {
            continue;
        }
        let (a, b) = (column(&planar.history, name), column(&six.history, name));
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
        for (&i, &j) in rp.iter().zip(&rs) {
            let mut e = (a[i] - b[j]).abs();
            if name.ends_with("_deg") {
                e = e.min((e - 360.0).abs());
            }
            if e / scale > worst.0 {
                worst = (e / scale, name.to_string());
            }
        }
    }
    eprintln!("coast history: {:.2e} ({})", worst.0, worst.1);
    assert!(
        worst.0 < 1e-9,
        "column {} differs by {:e}",
        worst.1,
        worst.0
    );
    // the residual in the plane: the drag a_d along −v̂ = −(cos α, sin α) in the body's x-z
    // plane and the centripetal −l_m ω² x̂ (eq 12) add as vectors,
    // |a| = √(a_d² + a_c² + 2 a_d a_c cos α), at most the planar bound a_d + a_c
    let (drag, g_m, aoa) = (
        column(&planar.history, "drag_g"),
        column(&planar.history, "g_m"),
        column(&planar.history, "aoa_deg"),
    );
    let (bound, total) = (
        column(&planar.history, "g_residual"),
        column(&six.history, "g_residual"),
    );
    let mut worst_vector = 0.0f64;
    let mut below_bound = 0;
    for (&i, &j) in rp.iter().zip(&rs) {
        let (d, c) = (drag[i], g_m[i]);
        let expected = (d * d + c * c + 2.0 * d * c * aoa[i].to_radians().cos()).sqrt();
        worst_vector = worst_vector.max(relative(total[j], expected, 1e-12));
        assert!(
            total[j] <= bound[i] * (1.0 + 1e-9),
            "row {i}: above the bound"
        );
        if total[j] < bound[i] * (1.0 - 1e-3) {
            below_bound += 1;
        }
    }
    eprintln!(
        "coast residual: {worst_vector:.2e} from the planar vector sum; {below_bound} of {} \
         rows below the planar bound by > 0.1 %",
        rp.len()
    );
    assert!(
        worst_vector < 1e-8,
        "vector residual off by {worst_vector:e}"
    );
    assert!(
        below_bound > 10,
        "the drag turns against the rotation's term"
    );
    // a smaller residual is below a threshold at least as long
    for key in ["time_below_1e-4_g_s", "time_below_1e-5_g_s"] {
        let (a, b) = (planar.summary.get(key), six.summary.get(key));
        let (Some(a), Some(b)) = (a, b) else {
            panic!("{key} in both summaries");
        };
        eprintln!("{key}: planar bound {a} s, six_dof {b} s");
        assert!(b >= a - 1e-6, "{key}: {b} < {a}");
    }
    // the 3-D columns of a motion in the pitch plane
    for (name, max) in [
        ("beta_deg", 1e-9),
        ("roll_rate_rad_s", 1e-15),
        ("yaw_rate_rad_s", 1e-15),
        ("g_tangential", 1e-15),
        ("crossrange_m", 1e-6),
    ] {
        let worst = column(&six.history, name)
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(worst <= max, "{name} reaches {worst:e}");
    }
}

#[test]
fn without_drag_the_six_dof_coast_equals_the_planar_coast_in_every_summary_value() {
    // vacuum: the residual is the rotation's alone (eq 12), so its total is the same number in
    // both models and every summary value is compared
    let mut sets = TIGHT.to_vec();
    sets.push("environment.atmosphere=\"vacuum\"");
    let (planar, six) = both(&sets);
    for e in planar.summary.entries() {
        let b = six.summary.get(&e.key).unwrap_or(f64::NAN);
        let r = relative(e.value, b, 1e-12);
        assert!(r < 1e-9, "{}: {} vs {b} ({r:e})", e.key, e.value);
    }
}

#[test]
fn a_tumbling_coast_keeps_its_angular_momentum_and_cones_at_the_body_cone_rate() {
    // Torque-free axisymmetric body (I_a roll, I_t pitch = yaw): p constant, (q + i r) turns
    // at λ = (I_a − I_t)/I_t · p, |H| = √((I_a p)² + I_t² (q² + r²)) and the rotational
    // energy ½ (I_a p² + I_t (q² + r²)) constant (Landau & Lifshitz §33); the drag, along the
    // velocity through the CG, has no moment.
    let spec = sara(&TIGHT).spec;
    let (p0, q0, r0) = (0.8, 0.05, -0.03);
    let start = three_d(&spec, &coast_start(&spec), 0.3, Some([p0, q0, r0]));
    let r = fly_from(&spec, DynamicsModel::SixDof, PhaseName::Coast, &start);
    let (ia, it) = (
        spec.platform.roll_inertia_kg_m2,
        spec.platform.pitch_inertia_kg_m2,
    );
    let lambda = (ia - it) / it * p0;
    let h0 = ((ia * p0).powi(2) + it * it * (q0 * q0 + r0 * r0)).sqrt();
    let e0 = 0.5 * (ia * p0 * p0 + it * (q0 * q0 + r0 * r0));
    let t = column(&r.history, "t_s");
    let p = column(&r.history, "roll_rate_rad_s");
    let q = column(&r.history, "pitch_rate_rad_s");
    let rr = column(&r.history, "yaw_rate_rad_s");
    let duration = t[t.len() - 1] - t[0];
    assert!(duration > 300.0, "the whole coast: {duration} s");
    let (mut worst_h, mut worst_e, mut worst_phase) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..t.len() {
        assert!((p[i] - p0).abs() < 1e-12, "p constant: {}", p[i]);
        let h = ((ia * p[i]).powi(2) + it * it * (q[i] * q[i] + rr[i] * rr[i])).sqrt();
        let e = 0.5 * (ia * p[i] * p[i] + it * (q[i] * q[i] + rr[i] * rr[i]));
        worst_h = worst_h.max(((h - h0) / h0).abs());
        worst_e = worst_e.max(((e - e0) / e0).abs());
        let expected = r0.atan2(q0) + lambda * (t[i] - t[0]);
        let d = rr[i].atan2(q[i]) - expected;
        worst_phase = worst_phase.max(d.sin().atan2(d.cos()).abs());
    }
    eprintln!(
        "coast tumble: |H| {worst_h:.2e}, energy {worst_e:.2e} relative, body-cone phase \
         {worst_phase:.2e} rad over {duration:.1} s (λ t = {:.1} rad)",
        lambda * duration
    );
    assert!(worst_h < 1e-9, "|H| drifts by {worst_h:e}");
    assert!(worst_e < 1e-9, "energy drifts by {worst_e:e}");
    assert!(
        worst_phase < 1e-6,
        "body-cone phase off by {worst_phase:e} rad"
    );
    // the coning body's experiment sees the tangential term ω̇ × r = (λ-turning rates) × r
    assert!(
        column(&r.history, "g_tangential").iter().all(|&g| g > 1e-7),
        "ω̇ ≠ 0 while coning"
    );
}

#[test]
fn a_pure_spin_gives_the_centripetal_omega_squared_rho_at_an_experiment_off_the_axis() {
    // Vacuum, a spin p about the symmetry axis (a principal axis: ω̇ = 0) and the experiment
    // at (x, y, z): the residual is p² √(y² + z²) / g0 at every instant, whatever x.
    let (x, y, z) = (0.3, 0.2, -0.1);
    let position = format!("coast.experiment_position_m=[{x}, {y}, {z}]");
    let spec = sara(&[
        TIGHT[0],
        TIGHT[1],
        "environment.atmosphere=\"vacuum\"",
        &position,
    ])
    .spec;
    let spin = 0.7;
    let start = three_d(&spec, &coast_start(&spec), 0.0, Some([spin, 0.0, 0.0]));
    let r = fly_from(&spec, DynamicsModel::SixDof, PhaseName::Coast, &start);
    let expected = spin * spin * f64::hypot(y, z) / sarasim::gravity::G0_M_S2;
    for name in ["g_m", "g_residual"] {
        let worst = column(&r.history, name)
            .iter()
            .fold(0.0f64, |m, g| m.max(relative(*g, expected, 1e-300)));
        assert!(worst < 1e-12, "{name}: {worst:e} from ω² ρ / g0");
    }
    let g = r.summary.get("g_m_rotation").unwrap_or(f64::NAN);
    assert!(relative(g, expected, 1e-300) < 1e-12, "{g} vs {expected}");
    // a pitch rate about y: ρ = √(x² + z²), the distance the planar coast reads
    let start = coast_start(&spec);
    let planar = fly_from(&spec, DynamicsModel::Planar, PhaseName::Coast, &start);
    let six = fly_from(&spec, DynamicsModel::SixDof, PhaseName::Coast, &start);
    let expected = start.pitch_rate_rad_s.powi(2) * f64::hypot(x, z) / sarasim::gravity::G0_M_S2;
    for result in [&planar, &six] {
        let g = result.summary.get("g_m_rotation").unwrap_or(f64::NAN);
        assert!(relative(g, expected, 1e-300) < 1e-12, "{g} vs {expected}");
    }
}

#[test]
fn the_coast_hands_its_crossrange_and_out_of_plane_motion_to_the_six_dof_entry() {
    let spec = sara(&[]).spec;
    let mut start = three_d(&spec, &coast_start(&spec), 0.4, Some([0.2, 0.0153, 0.004]));
    if let Some(m) = start.motion_3d.as_mut() {
        m.crossrange_velocity_m_s = 40.0;
    }
    let coast = fly_from(&spec, DynamicsModel::SixDof, PhaseName::Coast, &start);
    let end = coast.end;
    let Some(Motion3d {
        attitude_local,
        body_rate_rad_s,
        crossrange_velocity_m_s,
        ..
    }) = end.motion_3d
    else {
        panic!("the six_dof coast hands over a 3-D part");
    };
    let norm = attitude_local.iter().map(|c| c * c).sum::<f64>().sqrt();
    assert!((norm - 1.0).abs() < 1e-15, "|q| = {norm}");
    // The drag acts along v and gravity along r, so d(r × v)/dt = r × a_d ∥ r × v: the orbit's
    // plane keeps its orientation; the crossrange drift tilts it out of the downrange plane.
    let (h_start, h_end) = (orbit_normal(&start), orbit_normal(&end));
    let turn = cross(h_start, h_end)
        .iter()
        .map(|c| c * c)
        .sum::<f64>()
        .sqrt();
    // the tilt of the orbit's plane from the downrange plane (normal along Z)
    let tilt = h_start[2].abs().acos();
    eprintln!(
        "coast hand-over: crossrange {:.1} m, orbit plane turns by {turn:.2e} rad, tilted {tilt:.4} rad",
        end.crossrange_m
    );
    assert!(turn < 1e-9, "the orbit plane turns by {turn:e} rad");
    assert!(tilt > 0.01, "a tilted orbit: {tilt} rad");
    assert!(end.crossrange_m > 10e3, "crossrange {} m", end.crossrange_m);
    assert!(crossrange_velocity_m_s.abs() > 30.0);
    let entry = fly_from(&spec, DynamicsModel::SixDof, PhaseName::Entry, &end);
    let h = &entry.history;
    let first = |name: &str| column(h, name)[0];
    assert!((first("crossrange_m") - end.crossrange_m).abs() < 1e-6);
    assert!((first("roll_rate_rad_s") - body_rate_rad_s[0]).abs() < 1e-12);
    assert!((first("yaw_rate_rad_s") - body_rate_rad_s[2]).abs() < 1e-12);
    let last = |name: &str| {
        let c = column(&coast.history, name);
        c[c.len() - 1]
    };
    for name in ["beta_deg", "total_aoa_deg", "pitch_deg"] {
        assert!(
            (first(name) - last(name)).abs() < 1e-9,
            "{name}: entry starts at {} where the coast ended at {}",
            first(name),
            last(name)
        );
    }
    assert!(last("beta_deg").abs() > 1.0, "the hand-over has sideslip");
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The unit normal r × v / |r × v| of the orbit through a hand-over state over the spherical
/// Earth (inertial X up through the start point, Y downrange there, Z crossrange): the
/// position at the downrange and crossrange angles λ = x / R_E, φ = y / R_E, the velocity from
/// its downrange-plane speed and path angle and its crossrange component.
fn orbit_normal(s: &FlightState) -> [f64; 3] {
    let re = 6371e3;
    let (lambda, phi) = (s.downrange_m / re, s.crossrange_m / re);
    let up = [
        phi.cos() * lambda.cos(),
        phi.cos() * lambda.sin(),
        phi.sin(),
    ];
    let downrange = [-lambda.sin(), lambda.cos(), 0.0];
    let crossrange = cross(up, downrange);
    let vc = s.motion_3d.map_or(0.0, |m| m.crossrange_velocity_m_s);
    let (sg, cg) = s.flight_path_angle_rad.sin_cos();
    let r: [f64; 3] = std::array::from_fn(|i| (re + s.altitude_m) * up[i]);
    let v: [f64; 3] = std::array::from_fn(|i| {
        s.velocity_m_s * (cg * downrange[i] + sg * up[i]) + vc * crossrange[i]
    });
    let h = cross(r, v);
    let n = h.iter().map(|c| c * c).sum::<f64>().sqrt();
    h.map(|c| c / n)
}

#[test]
fn the_six_dof_coast_allocates_nothing_per_step() {
    // The phase's allocations (the history reserved up front, the events, the summary, the
    // warnings) do not depend on how many steps it takes: two tolerances, one count.
    let mut spec = sara(&[]).spec;
    spec.dynamics = DynamicsModel::SixDof;
    let start = coast_start(&spec);
    let mut counts = Vec::new();
    for rtol in [1e-7, 1e-10] {
        spec.integrator.rtol = rtol;
        spec.integrator.atol = rtol;
        let _ = mission::run_phase(&spec, PhaseName::Coast, Some(&start)); // warm-up
        let before = allocations();
        let r = mission::run_phase(&spec, PhaseName::Coast, Some(&start));
        let after = allocations();
        let r = r.unwrap_or_else(|e| panic!("coast: {e}"));
        counts.push((after - before, r.solver.rhs_evaluations));
    }
    let ((a0, n0), (a1, n1)) = (counts[0], counts[1]);
    assert!(
        n1 > 3 * n0,
        "the tighter run takes more steps: {n0} vs {n1} evaluations"
    );
    assert_eq!(a0, a1, "allocations {a0} ({n0} evaluations) vs {a1} ({n1})");
}
