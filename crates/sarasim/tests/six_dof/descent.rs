//! The descent in three dimensions (`[dynamics] model = "six_dof"`): the rigid body under the
//! risers' loads. Its planar limit, its symmetry under a rotation about the vertical, the
//! drift in a crosswind, torque-free motion without air and canopies, the pendulum's swing in
//! two planes, no allocation per step.

use sarasim::dynamics::rigid_body::Quaternion;
use sarasim::state::Motion3d;

use crate::common::*;
use crate::counting_alloc::allocations;

/// sara.toml's `[descent.initial]` (6 km, 135 m/s straight down, α = 10°).
fn descent_start(spec: &MissionSpec) -> FlightState {
    spec.descent()
        .and_then(|d| d.initial)
        .unwrap_or_else(|| panic!("sara.toml has [descent.initial]"))
}

/// The descent of sara.toml with `sets`, from its `[descent.initial]`, with `model`.
fn descent(sets: &[&str], model: DynamicsModel) -> PhaseResult {
    let spec = sara(sets).spec;
    let start = descent_start(&spec);
    fly_from(&spec, model, PhaseName::Descent, &start)
}

fn value(r: &PhaseResult, key: &str) -> f64 {
    r.summary
        .get(key)
        .unwrap_or_else(|| panic!("summary has {key}"))
}

/// The tight settings of the comparisons: the full model to the ground at rtol = atol = 1e-12,
/// rows every 0.5 s.
const TIGHT: [&str; 5] = [
    "descent.settled_model=\"full\"",
    "descent.rtol=1e-12",
    "descent.atol=1e-12",
    "descent.history=\"interval\"",
    "descent.output_interval_s=0.5",
];

fn with(extra: &[&'static str]) -> Vec<&'static str> {
    let mut v = TIGHT.to_vec();
    v.extend_from_slice(extra);
    v
}

#[test]
fn the_descent_in_six_dof_equals_the_planar_descent_in_the_pitch_plane() {
    // No crosswind (a wind along downrange), the start in the pitch plane, the same (full)
    // settled model on both sides, with and without added mass: the rigid body in three dimensions flies the planar
    // descent. Both integrate at 1e-12; they take different steps (13 against 8 components in
    // the error norm), so they differ by the integrators' error.
    for sets in [
        with(&[]),
        with(&[
            "environment.wind={ model = \"power_law\", reference_speed_m_s = 8, \
             reference_height_m = 10, direction_deg = 0 }",
        ]),
        // the canopies' added mass (the linear system of the tensions) and risers attached
        // off the axis (the attachment point's planar (d, e) in body axes)
        with(&[
            "descent.added_mass=\"lamb\"",
            "descent.parachutes[0].attachment_lateral_m=0.05",
            "descent.parachutes[1].attachment_lateral_m=-0.03",
        ]),
    ] {
        let planar = descent(&sets, DynamicsModel::Planar);
        let six = descent(&sets, DynamicsModel::SixDof);
        let mut worst = (0.0f64, String::new());
        for e in planar.summary.entries() {
            let (key, a) = (e.key.as_str(), e.value);
            let b = value(&six, key);
            assert_eq!(a.is_nan(), b.is_nan(), "{key}: {a} vs {b}");
            if a.is_nan() || key.starts_with("drift_crossrange") {
                continue;
            }
            // distances and times against their own size, small values against 1 (m, s)
            let r = relative(a, b, 1.0);
            if r > worst.0 {
                worst = (r, key.to_string());
            }
        }
        eprintln!("{sets:?}: summary {:.2e} ({})", worst.0, worst.1);
        assert!(
            worst.0 < 1e-9,
            "summary {} differs by {:e}",
            worst.1,
            worst.0
        );
        assert!(value(&six, "drift_crossrange_m").abs() < 1e-9);
        assert_eq!(planar.history.len(), six.history.len(), "rows");
        let mut worst = (0.0f64, String::new());
        for name in planar.history.columns() {
            let mut a = column(&planar.history, name);
            let b = column(&six.history, name);
            if name == "flight_path_deg" {
                // in three dimensions the angle above the horizontal velocity, in [−90°, 90°];
                // in the plane above the downrange axis, in (−180°, 180°]: the same where the
                // platform moves downrange, mirrored where it moves back
                for v in a.iter_mut() {
                    if v.abs() > 90.0 {
                        *v = v.signum() * 180.0 - *v;
                    }
                }
            }
            let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1.0);
            for (x, y) in a.iter().zip(&b) {
                let e = (x - y).abs() / scale;
                if e > worst.0 {
                    worst = (e, name.to_string());
                }
            }
        }
        eprintln!("history {:.2e} ({})", worst.0, worst.1);
        assert!(
            worst.0 < 1e-8,
            "column {} differs by {:e}",
            worst.1,
            worst.0
        );
        // the 3-D columns of a motion in the pitch plane
        for name in ["beta_deg", "roll_rate_rad_s", "yaw_rate_rad_s"] {
            let m = column(&six.history, name)
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(m < 1e-9, "{name} reaches {m:e}");
        }
        // the swing is the axis's angle from the downward vertical: |θ + 90°|
        let pitch = column(&six.history, "pitch_deg");
        let swing = column(&six.history, "swing_deg");
        for (p, s) in pitch.iter().zip(&swing) {
            assert!(
                ((p + 90.0).abs() - s).abs() < 1e-9,
                "swing {s} at pitch {p}"
            );
        }
    }
}

/// `start` turned about the local vertical by `psi` (rad): its velocity's horizontal part and
/// its attitude, as a 3-D hand-over state.
fn rotated(start: &FlightState, psi: f64) -> FlightState {
    let (sg, cg) = start.flight_path_angle_rad.sin_cos();
    let (v_h, v_u) = (start.velocity_m_s * cg, start.velocity_m_s * sg);
    let (sp, cp) = psi.sin_cos();
    let (v_d, v_c) = (v_h * cp, v_h * sp);
    let (st, ct) = start.pitch_rad.sin_cos();
    // the planar attitude: x_B = (cos θ, 0, sin θ), y_B = −ĉ, z_B = (sin θ, 0, −cos θ)
    let planar =
        Quaternion::from_rotation_matrix(&[[ct, 0.0, st], [0.0, -1.0, 0.0], [st, 0.0, -ct]]);
    let turn = Quaternion::from_axis_angle([0.0, 0.0, 1.0], psi);
    FlightState {
        velocity_m_s: v_d.hypot(v_u),
        flight_path_angle_rad: v_u.atan2(v_d),
        motion_3d: Some(Motion3d {
            attitude_local: (turn * planar).normalized().to_array(),
            body_rate_rad_s: [0.0, start.pitch_rate_rad_s, 0.0],
            crossrange_velocity_m_s: v_c,
            booster: None,
        }),
        ..*start
    }
}

#[test]
fn the_descent_turned_about_the_vertical_is_the_same_descent_turned() {
    // Still air over the spherical Earth, and a constant wind turned with the start over the
    // flat Earth (where a wind of fixed components is the same field everywhere): the whole
    // solution turns about the vertical through the start, the landing offset by ψ.
    // (the case's settings, its wind for a turn ψ)
    type Case<'a> = (&'a [&'a str], fn(f64) -> String);
    let cases: [Case; 2] = [
        (&[], |_| String::new()),
        (&["environment.earth=\"flat\""], |psi| {
            format!(
                "environment.wind={{ model = \"constant\", speed_m_s = 6, direction_deg = {} }}",
                30.0 + psi.to_degrees()
            )
        }),
    ];
    for (extra, wind) in cases {
        let run = |psi: f64| {
            let mut sets: Vec<String> = TIGHT.iter().map(|s| s.to_string()).collect();
            sets.extend(extra.iter().map(|s| s.to_string()));
            let w = wind(psi);
            if !w.is_empty() {
                sets.push(w);
            }
            let refs: Vec<&str> = sets.iter().map(String::as_str).collect();
            let spec = sara(&refs).spec;
            let start = rotated(&descent_start(&spec), psi);
            fly_from(&spec, DynamicsModel::SixDof, PhaseName::Descent, &start)
        };
        let base = run(0.0);
        for psi_deg in [40.0f64, 135.0, -100.0] {
            let psi = psi_deg.to_radians();
            let turned = run(psi);
            for key in [
                "time_splashdown_s",
                "velocity_splashdown_m_s",
                "vertical_velocity_splashdown_m_s",
                "horizontal_speed_splashdown_m_s",
                "max_load_g",
                "opening_load_main_n",
                "aoa_settling_time_s",
                "drift_m",
            ] {
                let (a, b) = (value(&base, key), value(&turned, key));
                assert!(
                    relative(a, b, 1.0) < 1e-9,
                    "ψ = {psi_deg}°: {key} {a} vs {b}"
                );
            }
            let (dx, dy) = (
                value(&base, "drift_downrange_m"),
                value(&base, "drift_crossrange_m"),
            );
            let (sp, cp) = psi.sin_cos();
            let (ex, ey) = (dx * cp - dy * sp, dx * sp + dy * cp);
            let (tx, ty) = (
                value(&turned, "drift_downrange_m"),
                value(&turned, "drift_crossrange_m"),
            );
            let err = (ex - tx).hypot(ey - ty) / dx.hypot(dy).max(1.0);
            eprintln!("{extra:?} ψ = {psi_deg}°: landing offset {err:.2e} of the drift");
            assert!(
                err < 1e-9,
                "landing ({tx}, {ty}) vs the turned ({ex}, {ey})"
            );
            // the swing's angle does not depend on its azimuth
            let a = column(&base.history, "swing_deg");
            let b = column(&turned.history, "swing_deg");
            assert_eq!(a.len(), b.len());
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() < 1e-7, "swing {x} vs {y}");
            }
        }
    }
}

#[test]
fn in_a_crosswind_the_platform_drifts_with_the_air() {
    // A constant wind blowing towards 60° from downrange: under the main canopy the platform's
    // horizontal velocity settles on the wind vector (the air-relative velocity vertical), with
    // the wind's crossrange component in the crossrange velocity (no point mass: the body's).
    let sets =
        with(&["environment.wind={ model = \"constant\", speed_m_s = 7, direction_deg = 60 }"]);
    let six = descent(&sets, DynamicsModel::SixDof);
    let end = six.end;
    let m = end
        .motion_3d
        .unwrap_or_else(|| panic!("the 3-D descent hands over its 3-D part"));
    let v_d = end.velocity_m_s * end.flight_path_angle_rad.cos();
    let v_c = m.crossrange_velocity_m_s;
    let (w_d, w_c) = (
        7.0 * 60f64.to_radians().cos(),
        7.0 * 60f64.to_radians().sin(),
    );
    eprintln!("splashdown horizontal velocity ({v_d}, {v_c}) against the wind ({w_d}, {w_c})");
    assert!((v_d - w_d).hypot(v_c - w_c) < 1e-3, "({v_d}, {v_c})");
    // the drift points along the wind
    let (dx, dy) = (
        value(&six, "drift_downrange_m"),
        value(&six, "drift_crossrange_m"),
    );
    let azimuth = dy.atan2(dx).to_degrees();
    assert!((azimuth - 60.0).abs() < 1.0, "drift towards {azimuth}°");
    // the body hangs in the relative wind: no swing left, its azimuth free
    let swing = column(&six.history, "swing_deg");
    let last = swing.last().copied().unwrap_or(f64::NAN);
    assert!(last < 0.1, "swing at splashdown {last}°");
}

#[test]
fn the_six_dof_descent_allocates_nothing_per_step() {
    // The phase's allocations (the segments' event lists, the summary) do not depend on how
    // many steps it takes: two tolerances, one count.
    let mut spec = sara(&["descent.history=\"none\""]).spec;
    spec.dynamics = DynamicsModel::SixDof;
    let start = descent_start(&spec);
    let mut counts = Vec::new();
    for rtol in [1e-5, 1e-11] {
        if let Some(d) = spec.descent_mut() {
            d.rtol = Some(rtol);
            d.atol = Some(rtol);
        }
        let _ = mission::run_phase(&spec, PhaseName::Descent, Some(&start)); // warm-up
        let before = allocations();
        let r = mission::run_phase(&spec, PhaseName::Descent, Some(&start));
        let after = allocations();
        let r = r.unwrap_or_else(|e| panic!("descent: {e}"));
        counts.push((after - before, r.solver.rhs_evaluations));
    }
    let ((a0, n0), (a1, n1)) = (counts[0], counts[1]);
    assert!(
        n1 > 2 * n0,
        "the tighter run takes more steps: {n0} vs {n1}"
    );
    assert_eq!(a0, a1, "allocations {a0} ({n0} evaluations) vs {a1} ({n1})");
}
