//! The rotating WGS84 Earth with J2 (`environment.earth = "wgs84_rotating"`): its limit on the
//! still sphere for the whole six_dof mission, a free body against its inertial straight line,
//! the eastward deflection of a dropped body, the Jacobi integral, a projectile's Coriolis
//! deflection, the symmetry of a no-wind descent about the heading plane and its Coriolis
//! offset, the scenario key's errors and the landing point's geodetic latitude and longitude.

use crate::common::*;
use sarasim::environment::RotatingEarth;
use sarasim::validate::rotating::{
    alcantara, coriolis_projectile, descent_coriolis, eastward_drop, free_flight_errors,
    jacobi_drift, still_sphere,
};

const SITE: [&str; 3] = [
    "environment.site.latitude_deg=-2.339444",
    "environment.site.longitude_deg=-44.4175",
    "environment.site.heading_deg=45",
];

fn alcantara_six_dof(extra: &[&str]) -> Scenario {
    let mut sets = vec!["dynamics.model=six_dof"];
    sets.extend(SITE);
    sets.extend(extra);
    sara(&sets)
}

#[test]
fn with_no_rotation_no_j2_on_the_sphere_the_mission_is_the_spherical_one() {
    // the whole six_dof mission (separation to splashdown) over the spherical model and over
    // the rotating-Earth equations with Ω = 0, J2 = 0, f = 0, a = R, GM = g0 R². The two
    // right-hand sides differ by rounding (−GM r/r³ against −g0 (R/r)² û, the normal from
    // Bowring's latitude); at the phases' default rtol of 1e-9 the adaptive steps turn that
    // into 1e-6 differences in the stabilisation's oscillation, so the comparison flies both
    // at 1e-13.
    let tight = [
        "integrator.rtol=1e-13",
        "integrator.atol=1e-13",
        "stabilization.rtol=1e-13",
        "stabilization.atol=1e-13",
        "descent.rtol=1e-13",
        "descent.atol=1e-13",
    ];
    let spherical = alcantara_six_dof(&tight).spec;
    let mut still = spherical.clone();
    let g0 = sarasim::gravity::G0_M_S2;
    let radius = still.environment.earth_radius_m;
    still.environment.rotating = Some(still_sphere(radius, g0, &alcantara()));
    let all = spherical.configured_phases();
    let a = mission::run(&spherical, &all).expect("spherical flies");
    let b = mission::run(&still, &all).expect("still sphere flies");
    // the time of a located maximum, and what is read there, is fixed only to about √ε of
    // the flat peak: those are held to 1e-7, every other summary value to 1e-9
    let at_extremum =
        |k: &str| k.contains("time_max") || k.contains("_at_max") || k.contains("altitude_max");
    let (mut worst, mut worst_extremum) = ((0.0f64, String::new()), 0.0f64);
    let mut compared = 0;
    // every phase to splashdown, the descent too (at its own atol of 1e-13: at sara.toml's
    // descent atol of 5e-5 the two runs differ by that integrator's error, 6.6e-5 of the 3 m
    // still-air drift)
    for (pa, pb) in a.phases.iter().zip(&b.phases) {
        assert_eq!(pa.phase, pb.phase);
        for e in pa.summary.entries() {
            let other = pb.summary.get(&e.key).unwrap_or(f64::NAN);
            // the entry's start amplitude is discontinuous there: above the activation
            // altitude (q S l = 0) the energy amplitude is π for any nonzero rate relative to
            // the air velocity's turn and |α| for a zero one, and that rate is 0 on one side
            // and a rounding's 1e-17 rad/s on the other (aoa_start_deg is compared)
            let discontinuous = pa.phase == PhaseName::Entry && e.key == "aoa_amplitude_start_deg";
            if (e.value.is_nan() && other.is_nan()) || discontinuous {
                continue;
            }
            // relative, with a floor of 1 for the values that cross zero (rates, m) and of 10°
            // for angles: the two right-hand sides' rounding, carried through the
            // stabilisation's 8000 steps, leaves 1.4e-9° on its 0.78° end angle
            let floor = if e.key.ends_with("_deg") { 10.0 } else { 1.0 };
            let d = relative(e.value, other, floor);
            compared += 1;
            if at_extremum(&e.key) {
                worst_extremum = worst_extremum.max(d);
            } else if d > worst.0 || d.is_nan() {
                worst = (d, format!("{}.{}: {} vs {other}", pa.phase, e.key, e.value));
            }
        }
    }
    assert!(compared > 80, "{compared}");
    eprintln!(
        "sphere limit: worst {:.2e} at {}; at extrema {worst_extremum:.2e}",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-9, "worst {:.2e} at {}", worst.0, worst.1);
    assert!(worst_extremum < 1e-7, "{worst_extremum:.2e}");
}

#[test]
fn a_free_body_flies_the_inertial_straight_line_seen_from_the_turning_frame() {
    let earth = RotatingEarth {
        gm_m3_s2: 0.0,
        ..RotatingEarth::wgs84(&alcantara())
    };
    let (dr, dq, travelled) = free_flight_errors(earth, 600.0).unwrap();
    assert!(travelled > 1.8e6);
    assert!(dr < 1e-9 * travelled, "{dr} m of {travelled} m");
    assert!(dq < 1e-9, "{dq} rad");
    // and the frame does turn: without the terms the body would be ω t r ≈ 280 km off
    let still = RotatingEarth {
        omega_rad_s: 0.0,
        omega: [0.0; 3],
        ..earth
    };
    let (dr_still, _, _) = free_flight_errors(still, 600.0).unwrap();
    assert!(dr_still < 1e-9 * travelled, "{dr_still}");
}

#[test]
fn a_body_dropped_at_the_equator_lands_east_by_a_third_of_omega_g_t_cubed() {
    for (h, lat) in [(100.0, 0.0), (1000.0, 0.0), (100.0, 45f64.to_radians())] {
        let (got, want, t) = eastward_drop(lat, h).unwrap();
        // 100 m at the equator: 4.52 s, 22 mm (the reference's full model: 21.98 mm)
        assert!(
            (got / want - 1.0).abs() < 1e-4,
            "{h} m at {lat}: {got} vs {want} after {t} s"
        );
        assert!(got > 0.0);
    }
    let (got, _, t) = eastward_drop(0.0, 100.0).unwrap();
    assert!(
        (t - 4.5222).abs() < 1e-3 && (got - 0.02198).abs() < 2e-5,
        "{t} s, {got} m"
    );
}

#[test]
fn the_jacobi_integral_is_conserved_along_a_vacuum_arc_over_wgs84() {
    let (drift, range) = jacobi_drift(600.0).unwrap();
    assert!(range > 1e4, "{range}");
    assert!(
        drift < 1e-9 * range,
        "{drift} J/kg over a range of {range} J/kg"
    );
}

#[test]
fn the_old_key_and_a_planar_flight_over_the_rotating_earth_are_input_errors() {
    let text = include_str!("../../../../scenarios/sara.toml");
    let load = |sets: &[&str]| {
        let overrides: Vec<Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
        sarasim::scenario::load_str(text, "scenarios/sara.toml", &overrides)
    };
    let e = load(&["environment.earth_shape=\"flat\""])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("environment.earth_shape") && e.contains("earth = \"flat\""),
        "{e}"
    );
    let mut sets = vec!["environment.earth=\"wgs84_rotating\""];
    sets.extend(SITE);
    let e = load(&[&sets[..], &["dynamics.model=planar"]].concat())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("environment.earth") && e.contains("six_dof"),
        "{e}"
    );
    let e = load(&[
        "environment.earth=\"wgs84_rotating\"",
        "dynamics.model=six_dof",
    ])
    .unwrap_err()
    .to_string();
    assert!(e.contains("latitude_deg and longitude_deg"), "{e}");
    // every phase of sara.toml flies the rigid body under six_dof: no warning
    let ok = load(&[&sets[..], &["dynamics.model=six_dof"]].concat()).unwrap();
    let at_earth = |s: &sarasim::scenario::Scenario| {
        s.warnings
            .iter()
            .find(|w| w.key_path.as_deref() == Some("environment.earth"))
            .map(|w| w.message.clone())
    };
    assert_eq!(at_earth(&ok), None);
    // the paper's restrainer stays planar: a warning that it flies the sphere
    let paper = load(
        &[
            &sets[..],
            &["dynamics.model=six_dof", "restrainer.model=paper"],
        ]
        .concat(),
    )
    .unwrap();
    let w = at_earth(&paper).expect("a warning that the restrainer flies the sphere");
    assert!(w.contains("restrainer"), "{w}");
}

#[test]
fn the_landing_point_is_geodetic_and_coriolis_moves_it() {
    let rotating = alcantara_six_dof(&["environment.earth=\"wgs84_rotating\""]).spec;
    let spherical = alcantara_six_dof(&[]).spec;
    let all = rotating.configured_phases();
    let r = mission::run(&rotating, &all).unwrap();
    let s = mission::run(&spherical, &all).unwrap();
    let end = |m: &mission::MissionResult| {
        let d = m.phases.last().unwrap();
        let lat = d.summary.get("latitude_end_deg").unwrap();
        let lon = d.summary.get("longitude_end_deg").unwrap();
        (lat, lon, d.end.downrange_m, d.end.crossrange_m)
    };
    let (lat_r, lon_r, x_r, y_r) = end(&r);
    let (lat_s, lon_s, x_s, y_s) = end(&s);
    // the geodetic position of the landing state equals the summary's
    let earth = rotating.environment.rotating.unwrap();
    let d = r.phases.last().unwrap();
    let g = earth.geodetic(earth.position_m(
        x_r,
        y_r,
        d.end.altitude_m,
        rotating.environment.earth_radius_m,
    ));
    assert!((g.latitude_rad.to_degrees() - lat_r).abs() < 1e-12);
    assert!((g.longitude_rad.to_degrees() - lon_r).abs() < 1e-12);
    // about 105 km north-east of Alcântara either way
    for (lat, lon) in [(lat_r, lon_r), (lat_s, lon_s)] {
        assert!(
            (-1.8..-1.5).contains(&lat) && (-43.9..-43.6).contains(&lon),
            "{lat} {lon}"
        );
    }
    // the spherical flight stays in its plane; the rotating one leaves it (Coriolis) by
    // about a kilometre
    assert!(y_s.abs() < 1e-6, "{y_s}");
    assert!((200.0..5000.0).contains(&y_r.abs()), "{y_r}");
    assert!((x_r - x_s).abs() < 5e3, "{x_r} vs {x_s}");
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn minus(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[test]
fn a_projectile_is_deflected_by_the_first_order_coriolis_terms_and_their_gradient_term() {
    // 300 m/s at 45° towards the east from 45° N, 40 s (the shell lands after 43 s): the
    // half-difference of the flights with +ω_E and −ω_E, 17.5 m south, 17.5 m up and 6.7 m
    // west, against −Ω×v₀ t² − (1/3) Ω×g t³ and its gravity-gradient term δ₁
    let d = coriolis_projectile(
        45f64.to_radians(),
        300.0,
        45f64.to_radians(),
        90f64.to_radians(),
        40.0,
    )
    .unwrap();
    let first = norm(d.first_order_m);
    assert!((25.0..27.0).contains(&first), "{first}");
    let [e, n, u] = d.simulated_m;
    assert!(e < -6.0 && n < -17.0 && u > 17.0, "{:?}", d.simulated_m);
    // the closed form alone is off by the gradient term, 3.4e-4 of |δ₀|
    let off_first = norm(minus(d.simulated_m, d.first_order_m)) / first;
    let gradient = norm(d.gradient_m) / first;
    assert!((2e-4..6e-4).contains(&gradient), "{gradient:e}");
    assert!(
        (off_first / gradient - 1.0).abs() < 0.05,
        "{off_first:e} vs {gradient:e}"
    );
    // with it, within what both leave out: (ω t)², (‖G‖t²)² and G's change along the path
    // (3.4e-5 together) and the integration (1e-6); measured 3.1e-6
    let residual = norm(minus(minus(d.simulated_m, d.first_order_m), d.gradient_m)) / first;
    assert!(d.neglected < 5e-5, "{:e}", d.neglected);
    assert!(
        residual < d.neglected + 1e-6,
        "{residual:e} against {:e}",
        d.neglected
    );
    // and a flight with a Coriolis term of twice the size would be far outside
    assert!(off_first < 1e-3);
}

#[test]
fn a_no_wind_descent_lands_symmetric_about_the_heading_plane_within_the_coriolis_offset() {
    // sara.toml's descent (the full model) from 45° N heading north: without rotation it
    // stays in the heading plane, with −ω_E it is the mirror image of the flight with +ω_E,
    // and the offset is the point mass's first-order Coriolis drift along the computed fall
    let d = descent_coriolis(45.0).unwrap();
    let [plus, still, minus] = d.crossrange_m;
    eprintln!("{d:?}");
    assert!(still.abs() < 1e-9, "{still}");
    assert!((plus + minus).abs() < 2e-9, "{plus} vs {minus}");
    assert!((d.downrange_m[0] - d.downrange_m[2]).abs() < 1e-9 * d.downrange_m[0].abs());
    // east, about 1.16 m over the 419 s fall (the crossrange axis points west)
    let z = 0.5 * (d.across_m[0] - d.across_m[2]);
    assert!((-1.2..-1.1).contains(&z), "{z}");
    assert!((400.0..440.0).contains(&d.time_s), "{}", d.time_s);
    // the quadrature converged (0.01 s rows against 0.02 s: 9e-6 m)
    assert!((d.predicted_m - d.predicted_coarse_m).abs() < 2e-5);
    // measured 7.9e-5 m (6.8e-5 of the drift) against the bound d max|β| = 0.43 mm
    let residual = (z - d.predicted_m).abs();
    assert!(d.lean_bound_m < 1e-3, "{}", d.lean_bound_m);
    assert!(
        residual < d.lean_bound_m + (d.predicted_m - d.predicted_coarse_m).abs(),
        "{z} against {} (bound {})",
        d.predicted_m,
        d.lean_bound_m
    );
    // the terms: the horizontal velocity's 0.09 mm, the plumb line's tilt across the plane
    // 0.67 mm; the terminal-speed formula ignores the deceleration under the drag parachute
    // (1.44 m)
    assert!(d.horizontal_term_m.abs() < 1e-3 && d.tilt_term_m.abs() < 2e-3);
    assert!((d.terminal_formula_m / d.predicted_m - 1.0).abs() > 0.1);
}
