use super::sphere::{Site, TrajectoryFrame, direct, inverse};
use super::*;
use std::f64::consts::{FRAC_PI_2, PI};

fn dist(a: Vec3, b: Vec3) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn wgs84_derived_constants_match_tr8350() {
    // TR8350.2 table 3.3: b = 6 356 752.3142 m, e² = 6.694 379 990 14e-3
    assert!((WGS84.b_m() - 6_356_752.314_2).abs() < 1e-4);
    assert!((WGS84.e2() - 6.694_379_990_14e-3).abs() < 1e-14);
    // the radii of curvature at the equator and the pole in closed form: M(0) = a(1 − e²) =
    // b²/a, N(0) = a, M(π/2) = N(π/2) = a²/b
    let (a, b) = (WGS84.a_m, WGS84.b_m());
    assert!((WGS84.meridian_radius_m(0.0) - b * b / a).abs() < 1e-8);
    assert!((WGS84.prime_vertical_radius_m(0.0) - a).abs() < 1e-9);
    assert!((WGS84.meridian_radius_m(FRAC_PI_2) - a * a / b).abs() < 1e-8);
    assert!((WGS84.prime_vertical_radius_m(FRAC_PI_2) - a * a / b).abs() < 1e-8);
}

#[test]
fn geodetic_to_ecef_matches_the_published_geographiclib_point() {
    // GeographicLib, CartConvert(1) manual, example: 33.3° 44.4° 6000 m on WGS84 →
    // 3816209.60 3737108.55 3485109.57 m (printed to the centimetre)
    let p = Geodetic::from_deg(33.3, 44.4, 6000.0);
    let r = WGS84.to_ecef(p);
    for (got, want) in r.iter().zip([3_816_209.60, 3_737_108.55, 3_485_109.57]) {
        assert!((got - want).abs() <= 0.005, "{got} vs {want}");
    }
    // and back
    let g = WGS84.to_geodetic(r);
    assert!((g.latitude_rad.to_degrees() - 33.3).abs() < 1e-12);
    assert!((g.longitude_rad.to_degrees() - 44.4).abs() < 1e-12);
    assert!((g.height_m - 6000.0).abs() < 1e-8);
    // the same manual: that point in the local frame at 33° 44° 20 m is E 37288.97,
    // N 33374.29, U 5783.64 m (the up component rounds to 5783.65 here: 5 mm digit)
    let enu = local_enu(&WGS84, Geodetic::from_deg(33.0, 44.0, 20.0), r);
    for (got, want) in enu.iter().zip([37_288.97, 33_374.29, 5_783.64]) {
        assert!((got - want).abs() <= 0.0101, "{got} vs {want}");
    }
}

#[test]
fn axis_points_are_exact() {
    let r = WGS84.to_ecef(Geodetic::from_deg(0.0, 0.0, 0.0));
    assert!(dist(r, [WGS84_A_M, 0.0, 0.0]) < 1e-9);
    let r = WGS84.to_ecef(Geodetic::from_deg(90.0, 0.0, 100.0));
    assert!(dist(r, [0.0, 0.0, WGS84.b_m() + 100.0]) < 1e-8);
    let g = WGS84.to_geodetic([0.0, 0.0, -WGS84.b_m() - 2500.0]);
    assert!((g.latitude_rad + FRAC_PI_2).abs() < 1e-15 && (g.height_m - 2500.0).abs() < 1e-8);
    let g = WGS84.to_geodetic([0.0, -WGS84_A_M - 7.0, 0.0]);
    assert!(g.latitude_rad.abs() < 1e-15 && (g.longitude_rad + FRAC_PI_2).abs() < 1e-15);
    assert!((g.height_m - 7.0).abs() < 1e-9);
}

#[test]
fn geodetic_ecef_round_trip_is_exact_to_a_nanometre_scale_over_flight_heights() {
    // every latitude −90..90° in 0.1° steps (and the poles), heights −10 km..1000 km,
    // longitudes around the globe: geodetic → ECEF → geodetic → ECEF
    let heights = [
        -10e3, -1e3, -1.0, 0.0, 0.5, 1e3, 1e4, 5e4, 1e5, 2.5e5, 5e5, 1e6,
    ];
    let (mut worst_pos, mut worst_h, mut worst_lat) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..=1800 {
        let lat = -90.0 + 0.1 * f64::from(i);
        for (k, &h) in heights.iter().enumerate() {
            let lon = -179.0 + 37.3 * (f64::from(i) * 0.7 + k as f64) % 358.0;
            let p = Geodetic::from_deg(lat, lon, h);
            let r = WGS84.to_ecef(p);
            let g = WGS84.to_geodetic(r);
            worst_pos = worst_pos.max(dist(WGS84.to_ecef(g), r));
            worst_h = worst_h.max((g.height_m - h).abs());
            // latitude error as a distance along the meridian
            worst_lat = worst_lat.max((g.latitude_rad - p.latitude_rad).abs() * (WGS84_A_M + h));
        }
    }
    // |r| ≤ 7.4e6 m, whose ulp is 9.3e-10 m: the round trip is exact to a few ulps
    assert!(worst_pos < 4e-9, "position {worst_pos:e} m");
    assert!(worst_h < 4e-9, "height {worst_h:e} m");
    assert!(worst_lat < 4e-9, "latitude {worst_lat:e} m");
}

#[test]
fn inertial_and_earth_fixed_frames_turn_at_the_earth_rate() {
    let r_i = [4.0e6, -3.0e6, 3.5e6];
    for t in [0.0, 1.0, 600.0, 86_164.0] {
        let back = ecef_to_inertial(
            inertial_to_ecef(r_i, t, WGS84_OMEGA_RAD_S),
            t,
            WGS84_OMEGA_RAD_S,
        );
        assert!(dist(back, r_i) < 1e-8);
    }
    // a quarter turn: the inertial X axis is seen along −Y in the Earth-fixed frame
    let t = FRAC_PI_2 / WGS84_OMEGA_RAD_S;
    let r = inertial_to_ecef([1e6, 0.0, 5.0], t, WGS84_OMEGA_RAD_S);
    assert!(dist(r, [0.0, -1e6, 5.0]) < 1e-9);
    // a point at rest on the Earth moves at Ω × r inertially: its Earth-relative velocity
    // is zero at any time
    for t in [0.0, 3.0, 1000.0] {
        let r_e = [4.0e6, -3.0e6, 3.5e6];
        let r_in = ecef_to_inertial(r_e, t, WGS84_OMEGA_RAD_S);
        let v_in = [
            -WGS84_OMEGA_RAD_S * r_in[1],
            WGS84_OMEGA_RAD_S * r_in[0],
            0.0,
        ];
        let v = inertial_to_ecef_velocity(r_in, v_in, t, WGS84_OMEGA_RAD_S);
        assert!(v.iter().all(|c| c.abs() < 1e-9), "{v:?}");
    }
}

#[test]
fn local_axes_are_right_handed_and_heading_flight_path_round_trip() {
    for (lat, lon) in [(0.0, 0.0), (-2.3, -44.4), (45.0, 170.0), (-89.0, -120.0)] {
        let (phi, lam) = (f64::to_radians(lat), f64::to_radians(lon));
        let [e, n, u] = enu_axes(phi, lam);
        let c = [
            e[1] * n[2] - e[2] * n[1],
            e[2] * n[0] - e[0] * n[2],
            e[0] * n[1] - e[1] * n[0],
        ];
        assert!(dist(c, u) < 1e-15, "ê × n̂ = û at {lat} {lon}");
        // up is the ellipsoid normal: the gradient of X²/a² + Y²/a² + Z²/b² at the surface
        let r = WGS84.to_ecef(Geodetic::from_deg(lat, lon, 0.0));
        let (a2, b2) = (WGS84_A_M.powi(2), WGS84.b_m().powi(2));
        let g = [r[0] / a2, r[1] / a2, r[2] / b2];
        let gn = dot(g, g).sqrt();
        assert!(dist([g[0] / gn, g[1] / gn, g[2] / gn], u) < 1e-15);
        let v = [12.0, -7.0, 3.0];
        let back = enu_to_ecef_vector(phi, lam, ecef_to_enu_vector(phi, lam, v));
        assert!(dist(back, v) < 1e-13);
    }
    for (chi, gamma) in [(0.3, -0.2), (-2.9, 0.05), (PI, 0.0), (1.5, -1.2)] {
        let v = velocity_enu(250.0, chi, gamma);
        let (c, g) = heading_and_flight_path(v);
        assert!(
            (c - chi).abs() < 1e-14 && (g - gamma).abs() < 1e-14,
            "{c} {g}"
        );
    }
    // heading east and climbing at 30°
    let (c, g) = heading_and_flight_path([1.0, 0.0, 1.0 / 3f64.sqrt()]);
    assert!((c - FRAC_PI_2).abs() < 1e-15 && (g - PI / 6.0).abs() < 1e-15);
}

/// Williams, Aviation Formulary V1.47, worked examples: LAX (33°57′N, 118°24′W) to JFK
/// (40°38′N, 73°47′W) is d = 0.623585 rad (2144 nm) at an initial true course of
/// 1.150035 rad (66°); 100 nm out on the 66° radial from LAX is 34°37′N, 116°33′W.
#[test]
fn sphere_direct_and_inverse_match_the_aviation_formulary_examples() {
    let dm = |d: f64, m: f64| (d + m / 60.0).to_radians();
    let (lax, jfk) = (
        (dm(33.0, 57.0), -dm(118.0, 24.0)),
        (dm(40.0, 38.0), -dm(73.0, 47.0)),
    );
    let (d, course) = inverse(lax.0, lax.1, jfk.0, jfk.1);
    assert!((d - 0.623_585).abs() < 5e-7, "{d}");
    assert!((course - 1.150_035).abs() < 5e-7, "{course}");
    // 1 nm is one minute of arc on the formulary's sphere
    let (lat, lon, _) = direct(
        lax.0,
        lax.1,
        66f64.to_radians(),
        (100.0 / 60.0f64).to_radians(),
    );
    let half_minute = (0.5f64 / 60.0).to_radians();
    assert!(
        (lat - dm(34.0, 37.0)).abs() < half_minute,
        "{}",
        lat.to_degrees()
    );
    assert!(
        (lon + dm(116.0, 33.0)).abs() < half_minute,
        "{}",
        lon.to_degrees()
    );
}

#[test]
fn sphere_direct_agrees_with_the_closed_form_and_inverts() {
    for (lat, lon, az, delta) in [
        (-2.3, -44.4, 80.0, 0.02),
        (60.0, 10.0, -135.0, 0.5),
        (-70.0, 179.9, 10.0, 1.3),
        (0.0, 0.0, 90.0, 0.1),
    ] {
        let (p1, l1, a1) = (
            f64::to_radians(lat),
            f64::to_radians(lon),
            f64::to_radians(az),
        );
        let (p2, l2, a2) = direct(p1, l1, a1, delta);
        // sin φ₂ = sin φ₁ cos δ + cos φ₁ sin δ cos α₁;
        // λ₂ = λ₁ + atan2(sin α₁ sin δ cos φ₁, cos δ − sin φ₁ sin φ₂)
        let s2 = p1.sin() * delta.cos() + p1.cos() * delta.sin() * a1.cos();
        let l2f = l1 + (a1.sin() * delta.sin() * p1.cos()).atan2(delta.cos() - p1.sin() * s2);
        assert!((p2.sin() - s2).abs() < 1e-15);
        assert!(crate::state::wrap_angle(l2 - l2f).abs() < 1e-14);
        // back: from the end point the way home is the reverse of the forward azimuth
        let (p3, l3, _) = direct(p2, l2, a2 + PI, delta);
        assert!((p3 - p1).abs() < 1e-14 && crate::state::wrap_angle(l3 - l1).abs() < 1e-13);
        let (d, az1) = inverse(p1, l1, p2, l2);
        assert!((d - delta).abs() < 1e-14 && crate::state::wrap_angle(az1 - a1).abs() < 1e-12);
    }
    // along the equator heading east the longitude grows by δ, the heading stays east
    let (p, l, a) = direct(0.0, 0.1, FRAC_PI_2, 0.25);
    assert!(p.abs() < 1e-16 && (l - 0.35).abs() < 1e-15 && (a - FRAC_PI_2).abs() < 1e-15);
}

#[test]
fn trajectory_frame_is_the_direct_problem_from_the_site() {
    let site = Site {
        latitude_rad: (-2.3394f64).to_radians(),
        longitude_rad: (-44.4f64).to_radians(),
        heading_rad: 80f64.to_radians(),
    };
    let r = 6_371_000.0;
    let frame = TrajectoryFrame::new(&site, r);
    // the site itself
    let (lat, lon) = frame.latitude_longitude(0.0, 0.0);
    assert!((lat - site.latitude_rad).abs() < 1e-16 && (lon - site.longitude_rad).abs() < 1e-15);
    for (x, y) in [(101_610.0, 0.0), (250_000.0, -3_000.0), (5_000.0, 12_000.0)] {
        // downrange along the heading, then a quarter turn left for the crossrange
        let (p1, l1, a1) = direct(
            site.latitude_rad,
            site.longitude_rad,
            site.heading_rad,
            x / r,
        );
        let (p2, l2, _) = direct(p1, l1, a1 - FRAC_PI_2, y / r);
        let (lat, lon) = frame.latitude_longitude(x, y);
        // 1e-15 rad is 6 nm on the ground
        assert!(
            (lat - p2).abs() < 1e-15 && (lon - l2).abs() < 1e-15,
            "{x} {y}"
        );
        let (gx, gy) = frame.ground_m(lat, lon);
        assert!((gx - x).abs() < 1e-7 && (gy - y).abs() < 1e-7, "{gx} {gy}");
    }
}

#[test]
fn sphere_and_ellipsoid_distances_differ_by_the_radius_of_curvature() {
    // Euler's normal-section radius ρ at Alcântara's latitude (−2.34°): the sphere of the
    // mean radius R = 6371 km maps a ground distance s to the angle s/R, which spans ρ s/R on
    // the ellipsoid: 100 km due north lands 556 m short (ρ = M = 6335.6 km), due east 112 m
    // long (ρ = N = 6378.2 km).
    let phi = (-2.3394f64).to_radians();
    let m = WGS84.normal_section_radius_m(phi, 0.0);
    let n = WGS84.normal_section_radius_m(phi, FRAC_PI_2);
    assert!((m - WGS84.meridian_radius_m(phi)).abs() < 1e-6);
    assert!((n - WGS84.prime_vertical_radius_m(phi)).abs() < 1e-6);
    let error_m = |rho: f64| 100e3 * (rho / 6_371e3 - 1.0);
    assert!((error_m(m) + 556.4).abs() < 0.5, "{}", error_m(m));
    assert!((error_m(n) - 112.6).abs() < 0.5, "{}", error_m(n));
}

#[test]
fn the_trig_free_latitude_and_height_match_the_iterated_conversion() {
    // Bowring with two fixed passes, without trigonometric calls, against to_geodetic (iterated
    // to convergence) from 1 km below the ellipsoid to 2000 km up, pole to pole
    for i in 0..=36 {
        let lat = (-90.0 + 5.0 * i as f64).to_radians();
        for h in [-1000.0, 0.0, 1.0, 10e3, 120e3, 500e3, 2e6] {
            let p = Geodetic {
                latitude_rad: lat,
                longitude_rad: 0.3,
                height_m: h,
            };
            let r = WGS84.to_ecef(p);
            let g = WGS84.to_geodetic(r);
            let (sp, cp, height) = WGS84.latitude_height(r[0].hypot(r[1]), r[2]);
            assert!(
                (height - g.height_m).abs() < 1e-8,
                "{lat} {h}: {height} vs {}",
                g.height_m
            );
            assert!((height - h).abs() < 1e-8, "{lat} {h}: {height}");
            assert!((sp.atan2(cp) - g.latitude_rad).abs() < 1e-14, "{lat} {h}");
        }
    }
}
