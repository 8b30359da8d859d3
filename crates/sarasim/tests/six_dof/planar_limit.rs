//! The planar limit: with the motion in the pitch plane (β = 0, p = r = 0, no crosswind) the
//! rigid body in three dimensions flies the planar flight.

use crate::common::*;

/// The differences of two runs of a phase: the largest relative difference of the summaries
/// (keys in both; NaN only where both are) by key kind, and of each planar history column on
/// their common grid, scaled by the column's largest magnitude.
struct Differences {
    /// Summary values but the heat load and the times of maxima: (relative, key).
    summary: (f64, String),
    /// The heat load (summary and column), relative.
    heat_load: f64,
    /// The times of the maxima (`time_max_*`), s.
    time_of_max_s: f64,
    /// The values at the maximum dynamic pressure (its altitude, the amplitude and the lateral
    /// load there), relative.
    at_max: f64,
    /// History columns but the heat load: (scaled, column).
    history: (f64, String),
}

fn differences(planar: &PhaseResult, six: &PhaseResult) -> Differences {
    let mut d = Differences {
        summary: (0.0, String::new()),
        heat_load: 0.0,
        time_of_max_s: 0.0,
        at_max: 0.0,
        history: (0.0, String::new()),
    };
    for e in planar.summary.entries() {
        let (key, a) = (e.key.as_str(), e.value);
        let b = six
            .summary
            .get(key)
            .unwrap_or_else(|| panic!("six_dof summary has {key}"));
        assert_eq!(a.is_nan(), b.is_nan(), "{}: {key} {a} vs {b}", planar.phase);
        if a.is_nan() {
            continue;
        }
        let r = relative(a, b, 1e-12);
        if key.starts_with("time_max_") {
            d.time_of_max_s = d.time_of_max_s.max((a - b).abs());
        } else if key == "altitude_max_dynamic_pressure_m"
            || key.ends_with("_at_max_q_deg")
            || key.ends_with("_at_max_q")
        {
            d.at_max = d.at_max.max(r);
        } else if key == "heat_load_j_m2" {
            d.heat_load = d.heat_load.max(r);
        } else if r > d.summary.0 {
            d.summary = (r, key.to_string());
        }
    }
    assert_eq!(planar.history.len(), six.history.len(), "rows");
    for name in planar.history.columns() {
        let a = column(&planar.history, name);
        let b = column(&six.history, name);
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
        for (x, y) in a.iter().zip(&b) {
            // angles wrapped to (−180°, 180°] may sit on either side of ±180°
            let mut e = (x - y).abs();
            if name.ends_with("_deg") {
                e = e.min((e - 360.0).abs());
            }
            let e = e / scale;
            if name == "heat_load_j_m2" {
                d.heat_load = d.heat_load.max(e);
            } else if e > d.history.0 {
                d.history = (e, name.to_string());
            }
        }
    }
    d
}

/// Entry (from 96 km at α = 120°, a tumble captured into an oscillation) chained into the
/// stabilisation (to 6 km), planar and six_dof, with `sets` applied to sara.toml; the six_dof
/// start is the planar configuration (no 3-D part).
fn both(sets: &[&str]) -> (Vec<PhaseResult>, Vec<PhaseResult>) {
    let spec = sara(sets).spec;
    let phases = [PhaseName::Entry, PhaseName::Stabilization];
    (
        fly(&spec, DynamicsModel::Planar, &phases),
        fly(&spec, DynamicsModel::SixDof, &phases),
    )
}

#[test]
fn entry_and_stabilization_in_six_dof_equal_the_planar_flight_in_the_pitch_plane() {
    // At rtol = atol = 1e-13 the integrators' error is below the comparison's 1e-9. Two
    // results are limited by the recorder instead, whatever the tolerance: the heat load's
    // quadrature (about 1e-8 of a step's integral on the Gauss-Legendre panels of long steps,
    // phase::atmospheric::recorder) and the times of maxima, located to 1e-4 of a step by the
    // in-step search (a flat maximum's time is conditioned as the square root of its value's),
    // and the values there (altitude, amplitude, lateral load: their rates times that time's
    // uncertainty of 1e-6 s, < 1e-7 of them).
    let (planar, six) = both(&[
        "integrator.rtol=1e-13",
        "integrator.atol=1e-13",
        "stabilization.rtol=1e-13",
        "stabilization.atol=1e-13",
    ]);
    for (p, s) in planar.iter().zip(&six) {
        let d = differences(p, s);
        eprintln!(
            "{}: summary {:.2e} ({}), heat load {:.2e}, times of maxima {:.2e} s, values \
             there {:.2e}, history {:.2e} ({})",
            p.phase,
            d.summary.0,
            d.summary.1,
            d.heat_load,
            d.time_of_max_s,
            d.at_max,
            d.history.0,
            d.history.1
        );
        assert!(
            d.at_max < 1e-7,
            "{}: values at max q differ by {:e}",
            p.phase,
            d.at_max
        );
        assert!(
            d.summary.0 < 1e-9,
            "{}: summary {} differs by {:e}",
            p.phase,
            d.summary.1,
            d.summary.0
        );
        assert!(
            d.history.0 < 1e-9,
            "{}: column {} differs by {:e}",
            p.phase,
            d.history.1,
            d.history.0
        );
        assert!(
            d.heat_load < 1e-8,
            "{}: heat load differs by {:e}",
            p.phase,
            d.heat_load
        );
        assert!(
            d.time_of_max_s < 1e-6,
            "{}: a time of maximum differs by {:e} s",
            p.phase,
            d.time_of_max_s
        );
        // the 3-D columns of a motion in the pitch plane
        for (name, max) in [
            ("beta_deg", 1e-9),
            ("roll_rate_rad_s", 1e-12),
            ("yaw_rate_rad_s", 1e-9),
            ("coning_rate_rad_s", 1e-9),
            ("crossrange_m", 1e-6),
        ] {
            let worst = column(&s.history, name)
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(worst <= max, "{}: {name} reaches {worst:e}", p.phase);
        }
        let alpha = column(&s.history, "aoa_deg");
        let total = column(&s.history, "total_aoa_deg");
        for (a, t) in alpha.iter().zip(&total) {
            assert!((a.abs() - t).abs() < 1e-9, "α_t = |α|: {a} vs {t}");
        }
    }
}

#[test]
fn at_the_scenario_tolerances_the_planar_limit_differs_by_the_integrators_error() {
    // sara.toml's own tolerances (1e-9 entry, 1e-8 stabilisation): the two models take
    // different steps (13 against 6 state components in the error norm), so they differ by
    // the integrators' global error, amplified by the tumble's capture; that difference
    // shrinks with the tolerance (measured: 1.4e-5° of α at 1e-9, 2.3e-7° at 1e-11)
    let angle = |sets: &[&str]| {
        let (planar, six) = both(sets);
        let d = differences(&planar[0], &six[0]);
        eprintln!(
            "{sets:?}: entry history {:.2e} ({})",
            d.history.0, d.history.1
        );
        let a = column(&planar[0].history, "aoa_deg");
        let b = column(&six[0].history, "aoa_deg");
        a.iter()
            .zip(&b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
    };
    let coarse = angle(&[]);
    let fine = angle(&["integrator.rtol=1e-11", "integrator.atol=1e-11"]);
    assert!(
        coarse < 1e-4,
        "α differs by {coarse}° at the scenario's tolerance"
    );
    assert!(
        fine < coarse / 10.0,
        "α's difference shrinks with the tolerance: {coarse}° → {fine}°"
    );
}
