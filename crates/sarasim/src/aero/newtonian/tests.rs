//! Unit tests of `newtonian`.

use super::*;

const DEG: f64 = PI / 180.0;

fn model(profile: Profile, sref: f64, lref: f64, xcg: f64, cp: CpMax, n: usize) -> Newtonian {
    Newtonian {
        profile,
        cp_max: cp,
        reference_area_m2: sref,
        reference_length_m: lref,
        cg_from_nose_m: xcg,
        meridian_panels: n,
    }
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale.abs().max(1e-300)
}

#[test]
fn cp_max_matches_rayleigh_pitot_values() {
    let cp = CpMax::default();
    for (m, want) in [
        (1.5, 1.532),
        (2.0, 1.657),
        (3.0, 1.756),
        (5.0, 1.809),
        (10.0, 1.832),
        (f64::INFINITY, 1.839),
    ] {
        let got = cp.at(m);
        assert!((got - want).abs() <= 5e-4, "M {m}: {got}");
    }
    // The limit is approached by large finite M, and both branches meet at M = 1.
    assert!((cp.at(1e6) - cp.at(f64::INFINITY)).abs() < 1e-9);
    assert!((cp.at(1.0 - 1e-9) - cp.at(1.0)).abs() < 1e-7);
    assert!((cp.at(0.0) - 1.0).abs() < 1e-15);
    // Incompressible limit 1 + M²/4 + (2 − γ)M⁴/24, without cancellation at small M.
    for m in [1e-6_f64, 1e-3, 0.05] {
        let series = 1.0 + m * m / 4.0 + (2.0 - 1.4) * m.powi(4) / 24.0;
        assert!((cp.at(m) - series).abs() < 1e-9, "M {m}");
    }
    assert!((CpMax::Classical.at(7.0) - 2.0).abs() < 1e-15);
}

/// Clark & Trimmer lateral-surface closed forms for Cp_max = 2 (docs/references.md §3).
fn clark_trimmer(delta: f64, alpha: f64, t0: f64) -> (f64, f64) {
    let (sa, ca) = alpha.sin_cos();
    let (sd, cd) = delta.sin_cos();
    let q = 2.0 * ca * ca * sd * sd + sa * sa * cd * cd;
    if alpha <= delta {
        (
            t0 * PI * ca * sa * sd * cd,
            t0 * (PI * delta.tan() / 2.0) * q,
        )
    } else {
        // Clamped: at α = π − δ rounding puts the arguments just outside their domains.
        let k = PI / 2.0 + (delta.tan() / alpha.tan()).clamp(-1.0, 1.0).asin();
        let w = (sa * sa - sd * sd).max(0.0).sqrt();
        let cn = t0
            * (ca * sa * sd * cd * k
                + (2.0 * sa * sa * cd * cd + sd * sd * ca * ca) / (3.0 * sa * cd) * w);
        let cax = t0 * (delta.tan() / 2.0) * (q * k + 3.0 * ca * sd * w);
        (cn, cax)
    }
}

#[test]
fn cone_and_frustum_match_clark_trimmer_closed_forms() {
    let rb = 0.5;
    let sref = PI * rb * rb;
    for (delta_deg, xi) in [(15.0_f64, 0.0), (10.0, 0.4), (30.0, 0.2)] {
        let delta = delta_deg * DEG;
        let rn = xi * rb;
        let len = (rb - rn) / delta.tan();
        let m = model(
            Profile::open(&[(0.0, rn), (len, rb)]).unwrap(),
            sref,
            1.0,
            0.0,
            CpMax::Classical,
            36,
        );
        let t0 = 2.0 * len * rb * (1.0 + xi) / sref;
        let alphas = [0.0, 3.0, 0.5 * delta_deg, delta_deg, 20.0, 40.0, 60.0, 90.0]
            .into_iter()
            .chain([120.0, 150.0, 180.0 - delta_deg]);
        for a_deg in alphas {
            let a = a_deg * DEG;
            let (cn, ca) = clark_trimmer(delta, a, t0);
            let got = m.unit_coefficients(a);
            // Cp_max = 1 in unit_coefficients: the closed forms are for Cp_max = 2.
            // At α = π − δ everything vanishes: compare against the coefficient scale t₀.
            let scale = ca.abs().max(cn.abs()).max(1e-3 * t0);
            assert!(
                rel(2.0 * got.normal, cn, scale) < 1e-3,
                "delta {delta_deg} xi {xi} alpha {a_deg}: C_N {} vs {cn}",
                2.0 * got.normal
            );
            assert!(
                rel(2.0 * got.axial, ca, scale) < 1e-3,
                "delta {delta_deg} xi {xi} alpha {a_deg}: C_A {} vs {ca}",
                2.0 * got.axial
            );
        }
        // Beyond π − δ the lateral surface is all in shadow.
        let c = m.unit_coefficients((180.0 - 0.5 * delta_deg) * DEG);
        assert!(c.axial.abs() < 1e-15 && c.normal.abs() < 1e-15);
    }
}

#[test]
fn sharp_cone_centre_of_pressure_is_two_thirds_over_cos_squared() {
    // Newtonian sharp cone: x_cp = 2L/(3 cos²δ) from the apex, at every wetted α.
    let (delta, len) = (12.0 * DEG, 1.5);
    let rb = len * delta.tan();
    let m = model(
        Profile::from_points(&[(0.0, 0.0), (len, rb)]).unwrap(),
        PI * rb * rb,
        1.0,
        0.0,
        CpMax::default(),
        36,
    );
    let want = 2.0 * len / (3.0 * delta.cos().powi(2));
    for a_deg in [1.0, 8.0, 30.0, 70.0] {
        let c = m.coefficients(a_deg * DEG, 6.0);
        let xcp = -c.moment * 1.0 / c.normal;
        assert!(
            rel(xcp, want, want) < 1e-9,
            "alpha {a_deg}: {xcp} vs {want}"
        );
    }
}

#[test]
fn base_disk_is_windward_beyond_90_degrees() {
    let (delta, rb) = (15.0 * DEG, 0.5);
    let len = rb / delta.tan();
    let sref = PI * rb * rb;
    let closed = model(
        Profile::from_points(&[(0.0, 0.0), (len, rb)]).unwrap(),
        sref,
        1.0,
        0.3,
        CpMax::Classical,
        36,
    );
    let open = Newtonian {
        profile: Profile::open(&[(0.0, 0.0), (len, rb)]).unwrap(),
        ..closed.clone()
    };
    for a_deg in [0.0, 45.0, 90.0] {
        let (c, o) = (
            closed.unit_coefficients(a_deg * DEG),
            open.unit_coefficients(a_deg * DEG),
        );
        assert!((c.axial - o.axial).abs() < 1e-14 && (c.normal - o.normal).abs() < 1e-14);
    }
    for a_deg in [100.0, 120.0, 150.0, 180.0] {
        let a: f64 = a_deg * DEG;
        let (c, o) = (closed.unit_coefficients(a), open.unit_coefficients(a));
        // Flat disk of area S: Cp = Cp_max cos²α over it, pushing towards the nose, and
        // no moment (uniform pressure, force through the axis).
        assert!(
            (c.axial - o.axial + a.cos().powi(2)).abs() < 1e-12,
            "alpha {a_deg}"
        );
        assert!((c.normal - o.normal).abs() < 1e-12);
        assert!((c.moment - o.moment).abs() < 1e-12);
    }
    // Base first: only the disk is wetted, C_A = −Cp_max (= 2, classical).
    let c = closed.coefficients(PI, f64::INFINITY);
    assert!((c.axial + 2.0).abs() < 1e-12, "{c:?}");
}

#[test]
fn cylinder_in_crossflow_has_newtonian_four_thirds() {
    // C_N = (4/3)(Cp_max/2) on the projected area 2 R L at α = 90°.
    let (r, len) = (0.4, 2.0);
    let m = model(
        Profile::open(&[(0.0, r), (len, r)]).unwrap(),
        2.0 * r * len,
        len,
        0.5 * len,
        CpMax::Classical,
        36,
    );
    let c = m.unit_coefficients(90.0 * DEG);
    assert!(
        rel(2.0 * c.normal, 4.0 / 3.0, 1.0) < 1e-6,
        "{}",
        2.0 * c.normal
    );
    assert!(c.axial.abs() < 1e-15 && c.moment.abs() < 1e-12);
}

fn cap_profile(radius: f64, theta_c: f64, n: usize) -> Profile {
    let pts: Vec<(f64, f64)> = (0..=n)
        .map(|k| {
            let psi = theta_c * k as f64 / n as f64;
            (radius * (1.0 - psi.cos()), radius * psi.sin())
        })
        .collect();
    Profile::open(&pts).unwrap()
}

#[test]
fn spherical_cap_matches_closed_form_and_has_no_moment_about_centre() {
    let (rn, tc) = (2.0, 25.0 * DEG);
    let sref = PI * (rn * tc.sin()).powi(2);
    let cp = CpMax::default();
    let kmax = cp.at(f64::INFINITY);
    let m = model(cap_profile(rn, tc, 64), sref, 1.0, rn, cp, 36);
    for a_deg in [0.0, 10.0, 30.0, 50.0, 65.0] {
        let a: f64 = a_deg * DEG;
        let (sa, ca, st, ct) = (a.sin(), a.cos(), tc.sin(), tc.cos());
        let want_a =
            kmax * (ca * ca * (1.0 - ct.powi(4)) / (2.0 * st * st) + sa * sa * st * st / 4.0);
        let want_n = kmax * sa * ca * st * st / 2.0;
        let c = m.coefficients(a, f64::INFINITY);
        assert!(
            rel(c.axial, want_a, want_a) < 1e-3,
            "alpha {a_deg}: {} vs {want_a}",
            c.axial
        );
        assert!(
            rel(c.normal, want_n, want_a) < 1e-3,
            "alpha {a_deg}: {}",
            c.normal
        );
        // Every normal passes through the centre (x = r_n): no moment about it.
        assert!(
            c.moment.abs() < 1e-3 * want_a,
            "alpha {a_deg}: C_m {}",
            c.moment
        );
        // About another point the moment is the normal force's: C_m = −C_N (x_c − x_cg)/l.
        let shifted = Newtonian {
            cg_from_nose_m: 0.5,
            ..m.clone()
        };
        let cs = shifted.coefficients(a, f64::INFINITY);
        assert!(rel(cs.moment, -c.normal * (rn - 0.5) / 1.0, want_a) < 1e-3);
    }
    // The Apollo-like example of docs/references.md §3: C_A(0) = 1.68.
    let c = m.coefficients(0.0, f64::INFINITY);
    assert!((c.axial - 1.68).abs() < 0.005, "{}", c.axial);
}

fn sphere_cone_drag(delta: f64, ratio: f64, kmax: f64) -> f64 {
    let (sd, cd) = delta.sin_cos();
    kmax / 2.0
        * ((1.0 - sd.powi(4)) * ratio * ratio + 2.0 * sd * sd * (1.0 - ratio * ratio * cd * cd))
}

#[test]
fn sphere_cone_drag_at_zero_alpha_matches_closed_form() {
    let rb = 0.5;
    let cp = CpMax::default();
    let kmax = cp.at(f64::INFINITY);
    for (delta_deg, ratio, lo, hi) in [(60.0, 0.5, 1.39, 1.40), (15.0, 0.4, 0.245, 0.255)] {
        let g = SphereCone {
            nose_radius_m: ratio * rb,
            cone_half_angle_rad: delta_deg * DEG,
            base_radius_m: rb,
            length_m: None,
        };
        let m = model(
            Profile::sphere_cone(&g, 64).unwrap(),
            PI * rb * rb,
            1.0,
            0.5,
            cp,
            36,
        );
        let c = m.coefficients(0.0, f64::INFINITY);
        let want = sphere_cone_drag(delta_deg * DEG, ratio, kmax);
        assert!(
            rel(c.drag(0.0), want, want) < 1e-3,
            "{delta_deg}: {} vs {want}",
            c.axial
        );
        assert!((lo..=hi).contains(&c.axial), "{delta_deg}: {}", c.axial);
        assert!(c.normal.abs() < 1e-15 && c.moment.abs() < 1e-15);
    }
}

#[test]
fn panel_integration_converges_with_panel_count() {
    // A sphere-cone-cylinder at α = 35° (partly shadowed nose, cone and cylinder). Errors
    // against a fine reference fall at least 3x per doubling of both panel counts (the
    // chord approximation of the nose is second order, the meridian quadrature fourth).
    let g = SphereCone {
        nose_radius_m: 0.2,
        cone_half_angle_rad: 20.0 * DEG,
        base_radius_m: 0.5,
        length_m: Some(1.8),
    };
    let build = |n: usize| {
        model(
            Profile::sphere_cone(&g, n).unwrap(),
            PI * 0.25,
            1.0,
            0.8,
            CpMax::default(),
            n,
        )
    };
    let a = 35.0 * DEG;
    let reference = build(1024).coefficients(a, 10.0);
    let err = |n: usize| {
        let c = build(n).coefficients(a, 10.0);
        (c.axial - reference.axial)
            .abs()
            .max((c.normal - reference.normal).abs())
            .max((c.moment - reference.moment).abs())
    };
    let errs: Vec<f64> = [4, 8, 16, 32, 64].into_iter().map(err).collect();
    for w in errs.windows(2) {
        assert!(w[1] < w[0] / 3.0, "errors {errs:?}");
    }
    assert!(errs[4] < 1e-4, "{errs:?}");
}

#[test]
fn coefficients_are_symmetric_in_alpha_and_valid_over_the_circle() {
    let g = SphereCone {
        nose_radius_m: 0.25,
        cone_half_angle_rad: 10.0 * DEG,
        base_radius_m: 0.5,
        length_m: Some(1.8),
    };
    let m = model(
        Profile::sphere_cone(&g, 32).unwrap(),
        PI * 0.25,
        1.75,
        0.9,
        CpMax::default(),
        36,
    );
    for a_deg in [5.0, 60.0, 95.0, 170.0] {
        let (p, n) = (
            m.coefficients(a_deg * DEG, 5.0),
            m.coefficients(-a_deg * DEG, 5.0),
        );
        assert!((p.axial - n.axial).abs() < 1e-12);
        assert!((p.normal + n.normal).abs() < 1e-12);
        assert!((p.moment + n.moment).abs() < 1e-12);
    }
    // Nose-forward stable (C_m < 0 just above 0: back towards 0), base-first unstable
    // (C_m < 0 just below 180°: away from 180°, i.e. dC_m/dα > 0 there).
    assert!(m.coefficients(5.0 * DEG, 5.0).moment < 0.0);
    assert!(m.coefficients(175.0 * DEG, 5.0).moment < 0.0);
    for k in 0..=36 {
        let c = m.coefficients(5.0 * k as f64 * DEG, 3.0);
        assert!(c.axial.is_finite() && c.normal.is_finite() && c.moment.is_finite());
    }
}

#[test]
fn tabulation_reproduces_the_model_at_nodes_and_round_trips_as_csv() {
    let g = SphereCone {
        nose_radius_m: 0.25,
        cone_half_angle_rad: 10.0 * DEG,
        base_radius_m: 0.5,
        length_m: Some(1.8),
    };
    let m = model(
        Profile::sphere_cone(&g, 16).unwrap(),
        PI * 0.25,
        1.75,
        0.9,
        CpMax::default(),
        18,
    );
    let alpha = uniform_alpha_deg(10.0).unwrap();
    let mach = [0.5, 2.0, 6.0, 20.0];
    let t = NewtonianTable::new(m.clone(), &alpha, &mach, MachPolicy::Clamp).unwrap();
    for (i, a) in alpha.iter().enumerate() {
        for (j, mm) in mach.iter().enumerate() {
            let want = m.coefficients(a.to_radians(), *mm);
            let got = t.table.node(i, j);
            assert!((got.axial - want.axial).abs() < 1e-14);
            assert!((got.normal - want.normal).abs() < 1e-14);
            assert!((got.moment - want.moment).abs() < 1e-14);
        }
    }
    let mut out = Vec::new();
    t.write_csv(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert!(text.starts_with("# sarasim aerodynamic table: modified Newtonian"));
    assert_eq!(Table::from_csv_str(&text).unwrap(), t.table);
    assert!(uniform_alpha_deg(7.0).is_none());
    assert_eq!(uniform_alpha_deg(90.0).unwrap(), vec![0.0, 90.0, 180.0]);
}

#[test]
fn sphere_cone_builder_handles_caps_cylinders_and_bad_input() {
    // r_n cos δ ≥ r_b: a spherical cap forebody (heat shield first).
    let cap = SphereCone {
        nose_radius_m: 1.0,
        cone_half_angle_rad: 10.0 * DEG,
        base_radius_m: 0.5,
        length_m: None,
    };
    let p = Profile::sphere_cone(&cap, 8).unwrap();
    let last = p.points()[p.points().len() - 2];
    assert!((last.1 - 0.5).abs() < 1e-12 && (last.0 - (1.0 - 0.75f64.sqrt())).abs() < 1e-12);
    // Cylinder to the requested length, then the base.
    let sc = SphereCone {
        nose_radius_m: 0.2,
        cone_half_angle_rad: 20.0 * DEG,
        base_radius_m: 0.5,
        length_m: Some(1.8),
    };
    let p = Profile::sphere_cone(&sc, 8).unwrap();
    let n = p.points().len();
    assert_eq!(p.points()[n - 1], (1.8, 0.0));
    assert_eq!(p.points()[n - 2], (1.8, 0.5));
    let short = SphereCone {
        length_m: Some(0.5),
        ..sc
    };
    assert!(
        Profile::sphere_cone(&short, 8)
            .unwrap_err()
            .contains("shorter")
    );
    let flat = SphereCone {
        cone_half_angle_rad: 0.0,
        ..sc
    };
    assert!(Profile::sphere_cone(&flat, 8).is_err());
    assert!(Profile::from_points(&[(0.0, 0.0)]).is_err());
    assert!(Profile::from_points(&[(0.0, 0.0), (1.0, -0.1)]).is_err());
    assert!(Profile::from_points(&[(0.0, 0.0), (0.0, 0.0), (1.0, 1.0)]).is_err());
    assert!(Profile::from_points(&[(0.0, 0.0), (0.5, 0.0), (1.0, 1.0)]).is_err());
    // Closing a flat-nosed cylinder adds both disks: area 2πRL + 2πR².
    let c = Profile::from_points(&[(0.0, 1.0), (2.0, 1.0)]).unwrap();
    assert!((c.surface_area_m2() - (4.0 * PI + 2.0 * PI)).abs() < 1e-12);
}
