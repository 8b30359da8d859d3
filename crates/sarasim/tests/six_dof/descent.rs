//! The descent in three dimensions (`[dynamics] model = "six_dof"`): the rigid body under the
//! risers' loads. Its planar limit, its symmetry under a rotation about the vertical, the
//! drift in a crosswind, each with the full and the settled (slow-manifold) model; the settled
//! model against the full one; no allocation per step.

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

/// The settled models: the full one, and the quasi-steady (the slow manifold, in the 3-D body's
/// swing plane under six_dof).
const SETTLED: [&str; 2] = [
    "descent.settled_model=\"full\"",
    "descent.settled_model=\"quasi_steady\"",
];

/// `sets` with the settled model `settled` in place of the full one.
fn settled_with(sets: &[&'static str], settled: &'static str) -> Vec<&'static str> {
    sets.iter()
        .map(|s| if *s == TIGHT[0] { settled } else { s })
        .collect()
}

#[test]
fn the_descent_in_six_dof_equals_the_planar_descent_in_the_pitch_plane() {
    // No crosswind (a wind along downrange), the start in the pitch plane, the same settled
    // model on both sides (the full one, and the slow manifold in the body's swing plane), with
    // and without added mass: the rigid body in three dimensions flies the planar descent.
    // Both integrate at 1e-12; they take different steps (13 against 8 components in the
    // error norm), so they differ by the integrators' error. One exception: under the
    // power-law wind the switch to the slow manifold (the settle check's event, on the
    // decaying swing) is caught at 59.99 s in three dimensions and at 61.13 s in the plane,
    // the integrators' steps seeing the check dip below its threshold at different swings;
    // what the switch drops (the transient's last κ = 1e-5 of V) then differs, by 5e-9 of the
    // splashdown time and 9e-9 of the drift: that case's summary is compared to 2e-8 (without
    // the time on the manifold) and its histories (different rows) are not compared.
    let power_law = "environment.wind={ model = \"power_law\", reference_speed_m_s = 8, \
                     reference_height_m = 10, direction_deg = 0 }";
    for sets in [
        with(&[]),
        with(&[power_law]),
        // the canopies' added mass (the linear system of the tensions) and risers attached
        // off the axis (the attachment point's planar (d, e) in body axes)
        with(&[
            "descent.added_mass=\"lamb\"",
            "descent.parachutes[0].attachment_lateral_m=0.05",
            "descent.parachutes[1].attachment_lateral_m=-0.03",
        ]),
    ]
    .iter()
    .flat_map(|sets| SETTLED.map(|m| settled_with(sets, m)))
    {
        let planar = descent(&sets, DynamicsModel::Planar);
        let six = descent(&sets, DynamicsModel::SixDof);
        let switch_apart = sets.contains(&SETTLED[1]) && sets.contains(&power_law);
        if sets.contains(&SETTLED[1]) && !sets.contains(&"descent.added_mass=\"lamb\"") {
            // the slow manifold flies most of the descent on both sides (with the added mass
            // and the opposite offsets neither body settles: the full model to the ground)
            for r in [&planar, &six] {
                assert!(value(r, "quasi_steady_time_s") > 300.0);
            }
        }
        let mut worst = (0.0f64, String::new());
        for e in planar.summary.entries() {
            let (key, a) = (e.key.as_str(), e.value);
            let b = value(&six, key);
            assert_eq!(a.is_nan(), b.is_nan(), "{key}: {a} vs {b}");
            if a.is_nan()
                || key.starts_with("drift_crossrange")
                || (switch_apart && key == "quasi_steady_time_s")
            {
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
            worst.0 < if switch_apart { 2e-8 } else { 1e-9 },
            "summary {} differs by {:e}",
            worst.1,
            worst.0
        );
        assert!(value(&six, "drift_crossrange_m").abs() < 1e-9);
        if switch_apart {
            continue;
        }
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
    for ((extra, wind), settled) in cases.iter().flat_map(|c| SETTLED.map(|m| (*c, m))) {
        let run = |psi: f64| {
            let mut sets: Vec<String> = settled_with(&TIGHT, settled)
                .iter()
                .map(|s| s.to_string())
                .collect();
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
            eprintln!("{extra:?} {settled} ψ = {psi_deg}°: landing offset {err:.2e} of the drift");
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
    // With either settled model (on the manifold the horizontal velocity is the wind's).
    let sets =
        with(&["environment.wind={ model = \"constant\", speed_m_s = 7, direction_deg = 60 }"]);
    for settled in SETTLED {
        crosswind_drift(&settled_with(&sets, settled));
    }
}

/// The crosswind drift of [`in_a_crosswind_the_platform_drifts_with_the_air`] with `sets`.
fn crosswind_drift(sets: &[&str]) {
    let six = descent(sets, DynamicsModel::SixDof);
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
fn the_settled_model_in_six_dof_matches_the_full_model() {
    // As the planar descent's check (tests/descent/paper.rs): the slow manifold in the body's
    // swing plane replaces the settled rigid body in three dimensions and gives the same
    // splashdown (speed 1e-5, time 1e-5, drift 2e-4 + 1 cm), in still air and under a
    // power-law wind with shear blowing across the pitch plane (60° from downrange), symmetric
    // and (in still air) with a lateral riser offset (a gliding, trimmed system). The trimmed
    // system under the crosswind shear does not pass the settle check (the full model flies
    // it to the ground), unlike the planar one under a shear in its plane.
    let still = "environment.wind={ model = \"none\" }";
    let shear = "environment.wind={ model = \"power_law\", reference_speed_m_s = 5, \
                 reference_height_m = 10, direction_deg = 60 }";
    for (wind, lateral) in [(still, "0"), (still, "0.1"), (shear, "0")] {
        {
            let a0 = format!("descent.parachutes[0].attachment_lateral_m={lateral}");
            let a1 = format!("descent.parachutes[1].attachment_lateral_m={lateral}");
            let run = |settled: &str| {
                let sets = [
                    settled,
                    "descent.rtol=1e-8",
                    "descent.atol=1e-8",
                    "descent.history=\"none\"",
                    wind,
                    &a0,
                    &a1,
                ];
                descent(&sets, DynamicsModel::SixDof)
            };
            let (full, quasi) = (run(SETTLED[0]), run(SETTLED[1]));
            assert!(value(&quasi, "quasi_steady_time_s") > 300.0);
            assert!(value(&full, "quasi_steady_time_s").abs() < 1e-12);
            eprintln!(
                "{wind} lateral {lateral}: RHS evaluations full {} settled {}",
                full.solver.rhs_evaluations, quasi.solver.rhs_evaluations
            );
            for (k, rel, abs) in [
                ("velocity_splashdown_m_s", 1e-5, 0.0),
                ("time_splashdown_s", 1e-5, 0.0),
                ("drift_downrange_m", 2e-4, 0.01),
                ("drift_crossrange_m", 2e-4, 0.01),
            ] {
                let (a, b) = (value(&full, k), value(&quasi, k));
                eprintln!("  {k}: full {a} settled {b} ({:.1e})", (a - b).abs());
                assert!(
                    (a - b).abs() <= rel * a.abs() + abs,
                    "{wind} lateral {lateral}: {k} full {a} settled {b}"
                );
            }
        }
    }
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
