//! Physics against independent results: terminal speed, Pflanz's opening load, the riser pendulum, wind drift, triggers, added mass, reefing.

use crate::common::*;

#[test]
fn terminal_velocity_matches_analytic_at_the_local_density() {
    // US76, inverse-square gravity, spherical Earth: the paper's case. Under the main the
    // descent speed must follow √(2 m g(h) / (ρ(h) Σ C_D S)) with Σ C_D S = 0.8·40 + C_A0 S
    // (the platform hangs at α ≈ 0, so its drag coefficient is C_A0). The quasi-steady lag of a
    // descent into denser air is ≈ V_t² β/(4 g) ≈ 3e-4, inside the 1e-3 asked for.
    let s = spec(
        AtmosphereModel::Us1976(Us1976),
        Gravity::default(),
        EarthShape::Spherical,
        Wind::None,
    );
    let r = run_descent(
        s.clone(),
        params(state(6000.0, 135.0, -90.0, 10.0), paper_chutes()),
    );
    let t_main = r.summary.get("time_main_open_s").unwrap();
    let (tp, h, v) = (
        col(&r, "t_phase_s"),
        col(&r, "altitude_m"),
        col(&r, "velocity_m_s"),
    );
    let cds = 32.0 + 0.5 * PI * 0.25;
    let mut checked = 0;
    for i in 0..tp.len() {
        if tp[i] > t_main + 40.0 {
            let rho = Us1976.density_kg_m3(h[i]);
            let vt = parachute::terminal_velocity_m_s(
                215.0,
                s.environment.gravity.accel_m_s2(h[i]),
                rho,
                cds,
            );
            assert!(
                (v[i] / vt - 1.0).abs() < 1e-3,
                "h {} m: V {} vs {vt}",
                h[i],
                v[i]
            );
            checked += 1;
        }
    }
    assert!(checked > 5);
    let v_end = r.summary.get("velocity_splashdown_m_s").unwrap();
    let vt0 = parachute::terminal_velocity_m_s(215.0, G, 1.225, cds);
    assert!((v_end / vt0 - 1.0).abs() < 1e-3, "{v_end} vs {vt0}");
}

/// Distance travelled by the Pflanz motion (no gravity, constant density, straight path) in
/// `t` seconds after line stretch: during inflation by Simpson quadrature of
/// V/V_s = 1/(1 + τ^(j+1)/(A(j+1))), after it in closed form V = V₁/(1 + (t − t_f)/τ₁),
/// τ₁ = 2m/(ρ (C_D S)₀ V₁).
fn pflanz_distance_m(v_s: f64, t_f: f64, a: f64, j: f64, t: f64, tau1_over: f64) -> f64 {
    let speed = |tau: f64| v_s / (1.0 + tau.powf(j + 1.0) / (a * (j + 1.0)));
    let end = (t / t_f).min(1.0);
    let n = 20_000;
    let h = end / n as f64;
    let mut sum = speed(0.0) + speed(end);
    for k in 1..n {
        sum += speed(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    let s1 = sum * h / 3.0 * t_f;
    if t <= t_f {
        return s1;
    }
    let v1 = speed(1.0);
    let tau1 = tau1_over / v1;
    s1 + v1 * tau1 * (1.0 + (t - t_f) / tau1).ln()
}

/// A Knacke opening in the conditions Pflanz's closed form assumes: a straight path, no
/// gravity, constant density, a point mass (riser at the CG, no platform aerodynamics). The
/// platform moves straight down so that the run ends at the ground, placed at the analytic
/// distance travelled in 2 t_f. Returns (simulated peak, simulated splashdown time, t_f,
/// closed form).
fn pflanz_case(mass_ratio: f64, j: f64) -> (f64, f64, f64, parachute::PflanzResult) {
    let rho = 0.8;
    let v_s = 60.0;
    let (cd, area) = (0.8, 40.0);
    let d0 = parachute::nominal_diameter_m(area);
    let n_fill = 10.0;
    let t_f = n_fill * d0 / v_s;
    let mut s = spec(
        constant_density(rho),
        Gravity::Constant { g_m_s2: 0.0 },
        EarthShape::Flat,
        Wind::None,
    );
    s.platform.mass_kg = mass_ratio * rho * cd * area * v_s * t_f / 2.0;
    let m = s.platform.mass_kg;
    let mut c = chute("main", cd, area, at_time(0.0));
    c.inflation = Inflation::Knacke {
        filling: FillingLaw::FillConstant { n: n_fill },
        exponent: j,
        density_exponent: 0.0,
    };
    c.attachment = Attachment {
        behind_cg_m: Some(0.0),
        lateral_m: 0.0,
    };
    let h0 = 5000.0;
    let mut pr = params(state(h0, v_s, -90.0, 0.0), vec![c]);
    pr.platform_aero = PlatformAero::Off;
    let tau1_over = 2.0 * m / (rho * cd * area);
    pr.ground_altitude_m = h0 - pflanz_distance_m(v_s, t_f, mass_ratio, j, 2.0 * t_f, tau1_over);
    let r = run_descent(s, pr);
    let closed = parachute::pflanz(&PflanzInput {
        mass_kg: m,
        density_kg_m3: rho,
        drag_area_m2: cd * area,
        speed_m_s: v_s,
        filling_time_s: t_f,
        exponent: j,
        opening_force_coefficient: 1.0,
    });
    assert!((r.summary.get("filling_time_main_s").unwrap() / t_f - 1.0).abs() < 1e-12);
    (
        r.summary.get("opening_load_main_n").unwrap(),
        r.summary.get("time_splashdown_s").unwrap(),
        t_f,
        closed,
    )
}

#[test]
fn knacke_opening_load_matches_pflanz_closed_form_under_its_assumptions() {
    // Both branches of the closed form: the peak inside the inflation (small A) and at full
    // inflation (large A); j = 1, 2 and 6. The simulation integrates the same law the closed
    // form solves, so the differences come from the integrator (rtol 1e-9) and the sampling of
    // the peak (parabolic refinement between steps, ≥ 20 steps per filling time): 1e-4. The
    // splashdown time checks the whole opening motion against the analytic distance.
    for &(a, j) in &[(0.2, 2.0), (5.0, 2.0), (0.3, 1.0), (0.05, 6.0), (2.0, 6.0)] {
        let (peak, t_end, t_f, closed) = pflanz_case(a, j);
        let rel = (peak / closed.peak_force_n - 1.0).abs();
        assert!(
            rel < 1e-4,
            "A {a} j {j}: simulated {peak} N vs Pflanz {} N",
            closed.peak_force_n
        );
        assert!(
            (t_end / (2.0 * t_f) - 1.0).abs() < 1e-6,
            "A {a} j {j}: {t_end} vs {}",
            2.0 * t_f
        );
    }
}

/// Roots of s³ + c2 s² + c1 s + c0 with one real root and a complex pair: (real, σ, Ω) with
/// the pair σ ± iΩ (Newton from below for the real root, then the deflated quadratic).
fn cubic_roots(c2: f64, c1: f64, c0: f64) -> (f64, f64, f64) {
    let p = |s: f64| ((s + c2) * s + c1) * s + c0;
    let dp = |s: f64| (3.0 * s + 2.0 * c2) * s + c1;
    let mut r = -c2 - 1.0;
    for _ in 0..100 {
        r -= p(r) / dp(r);
    }
    let b = c2 + r;
    let c = c1 + r * b;
    (r, -b / 2.0, (c - b * b / 4.0).sqrt())
}

#[test]
fn pendulum_period_and_damping_match_the_linearised_riser_model() {
    // Derivation (docs/models.md): steady vertical descent at V with the canopy tension T = m g,
    // riser attached d behind the CG on the axis, no platform aerodynamics. With δ the pitch
    // deviation from the vertical, u the horizontal CG velocity and a = T/(m V):
    //   m du/dt = −(T/V)(u − d ω),  J dω/dt = −d T δ + (d T/V)(u − d ω),
    // whose characteristic polynomial is J s³ + a (J + m d²) s² + d T s + d T a = 0. Limits:
    // a → 0 gives pitching about the CG, ω² = dT/J; a → ∞ the physical pendulum about the
    // attachment point, ω² = dT/(J + m d²). The run starts on the oscillatory eigenvector, so
    // δ(t) = δ0 e^{σt} cos Ωt with no contribution of the real root.
    let rho = 1.0;
    let v = 10.0;
    let g = 9.80665;
    let mut s = spec(
        constant_density(rho),
        Gravity::Constant { g_m_s2: g },
        EarthShape::Flat,
        Wind::None,
    );
    let m = s.platform.mass_kg;
    let jp = s.platform.pitch_inertia_kg_m2;
    let d = s.platform.length_m - s.platform.cg_from_nose_m;
    let cds = 2.0 * m * g / (rho * v * v);
    let t_rope = m * g;
    let a = t_rope / (m * v);
    let (_, sigma, omega) = cubic_roots(
        a * (1.0 + m * d * d / jp),
        d * t_rope / jp,
        d * t_rope * a / jp,
    );
    // Oscillatory eigenvector with δ = 1: ω = s, u = a d s/(s + a), s = σ + iΩ; real part.
    let (sr, si) = (sigma, omega);
    let (nr, ni) = (a * d * sr, a * d * si);
    let (dr, di) = (sr + a, si);
    let den = dr * dr + di * di;
    let u_re = (nr * dr + ni * di) / den;
    let delta0 = 0.5f64.to_radians();
    let mut init = state(2000.0, v, -90.0, 0.0);
    init.pitch_rad = -PI / 2.0 + delta0;
    init.pitch_rate_rad_s = delta0 * sr;
    let mut pr = params(init, vec![chute("main", 1.0, cds, at_time(0.0))]);
    pr.platform_aero = PlatformAero::Off;
    pr.history = HistoryMode::Interval(0.01);
    pr.settled_model = SettledModel::Full;
    pr.ground_altitude_m = 2000.0 - 25.0 * v;
    // Horizontal velocity of the eigenvector: FlightState carries speed and path angle.
    let (u0, w0) = (delta0 * u_re, -v);
    pr.initial = Some(FlightState {
        velocity_m_s: u0.hypot(w0),
        flight_path_angle_rad: w0.atan2(u0),
        ..init
    });
    s.set_phase(PhaseSpec::Descent(pr));
    let r =
        sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Descent, None).expect("runs");
    let t = col(&r, "t_phase_s");
    let pitch = col(&r, "pitch_deg");
    let mut worst: f64 = 0.0;
    for i in 0..t.len() {
        let exact = delta0 * (sigma * t[i]).exp() * (omega * t[i]).cos();
        let got = (pitch[i] + 90.0).to_radians();
        worst = worst.max((got - exact).abs());
    }
    // The nonlinear terms are cubic (the motion is symmetric in δ): relative size δ0² ≈ 7.6e-5
    // (measured 7e-6); the integrator runs at rtol 1e-9.
    assert!(
        worst < 1e-4 * delta0,
        "worst deviation {worst} rad of {delta0}"
    );
    // The period lies between the two limits, as it must.
    let period = 2.0 * PI / omega;
    let about_cg = 2.0 * PI * (jp / (d * t_rope)).sqrt();
    let about_attachment = 2.0 * PI * ((jp + m * d * d) / (d * t_rope)).sqrt();
    assert!(
        about_cg < period && period < about_attachment,
        "{about_cg} {period} {about_attachment}"
    );
}

#[test]
fn no_wind_gives_no_drift() {
    let s = spec(
        AtmosphereModel::Us1976(Us1976),
        Gravity::default(),
        EarthShape::Spherical,
        Wind::None,
    );
    let r = run_descent(s, params(state(6000.0, 135.0, -90.0, 0.0), paper_chutes()));
    let drift = r.summary.get("drift_m").unwrap();
    assert!(drift < 1e-6, "drift {drift} m");
    assert!(r.summary.get("drift_crossrange_m").unwrap().abs() < 1e-12);
}

#[test]
fn constant_wind_drift_equals_wind_times_time_after_the_transient() {
    // A constant wind has no shear: once the horizontal velocity has relaxed to it the canopy
    // force is vertical again and the platform moves with the air. Both axes (30° wind).
    let (speed, dir) = (6.0, 30f64.to_radians());
    let s = spec(
        AtmosphereModel::Us1976(Us1976),
        Gravity::default(),
        EarthShape::Flat,
        Wind::Constant {
            speed_m_s: speed,
            towards: sarasim::wind::towards(dir),
        },
    );
    let mut pr = params(
        state(3000.0, 15.0, -90.0, 0.0),
        vec![chute("main", 0.8, 40.0, at_time(0.0))],
    );
    pr.history = HistoryMode::Interval(1.0);
    let r = run_descent(s, pr);
    let (t, x, y) = (
        col(&r, "t_phase_s"),
        col(&r, "downrange_m"),
        col(&r, "crossrange_m"),
    );
    let i1 = t.iter().position(|&ti| ti >= 60.0).unwrap();
    let n = t.len() - 1;
    let dt = t[n] - t[i1];
    assert!(dt > 150.0);
    let (ex, ey) = (speed * dir.cos() * dt, speed * dir.sin() * dt);
    assert!(
        (x[n] - x[i1] - ex).abs() < 1e-6 * ex,
        "{} vs {ex}",
        x[n] - x[i1]
    );
    assert!(
        (y[n] - y[i1] - ey).abs() < 1e-6 * ey,
        "{} vs {ey}",
        y[n] - y[i1]
    );
    // Over the whole descent the platform lags the air by the relaxation transient.
    let total = r.summary.get("drift_m").unwrap();
    assert!(total < speed * r.summary.get("time_splashdown_s").unwrap());
}

#[test]
fn triggers_fire_at_their_altitude_time_and_event() {
    let s = spec(
        AtmosphereModel::Us1976(Us1976),
        Gravity::default(),
        EarthShape::Spherical,
        Wind::None,
    );
    // Paper layout: main at 4.5 km, drag released at the main's deployment.
    let mut p = params(state(6000.0, 135.0, -90.0, 10.0), paper_chutes());
    p.history = HistoryMode::EveryStep;
    let r = run_descent(s.clone(), p);
    assert!((r.summary.get("altitude_deploy_main_m").unwrap() - 4500.0).abs() < 1e-6);
    let t_main = r.summary.get("time_main_open_s").unwrap();
    assert!((r.summary.get("time_release_drag_s").unwrap() - t_main).abs() < 1e-12);
    // Drag area: 2.2 m² before, 32 m² after, never both (no row with 34.2 m²).
    let area = col(&r, "drag_area_m2");
    assert!(
        area.iter()
            .all(|&a| (a - 2.2).abs() < 1e-12 || (a - 32.0).abs() < 1e-12)
    );

    // After another event with a delay, and "whichever first".
    let mut ch = paper_chutes();
    ch[1].deploy = Trigger {
        altitude_m: Some(4500.0),
        after: Some(AfterEvent {
            parachute: 0,
            event: ChuteEvent::Deploy,
            delay_s: 7.25,
        }),
        ..Trigger::never()
    };
    let r = run_descent(s.clone(), params(state(6000.0, 135.0, -90.0, 10.0), ch));
    assert!((r.summary.get("time_main_open_s").unwrap() - 7.25).abs() < 1e-9);
    assert!(r.summary.get("altitude_deploy_main_m").unwrap() > 4500.0);

    // Speed and dynamic pressure.
    let mut ch = paper_chutes();
    ch[1].deploy = Trigger {
        speed_m_s: Some(60.0),
        ..Trigger::never()
    };
    let r = run_descent(s.clone(), params(state(6000.0, 135.0, -90.0, 0.0), ch));
    assert!((r.summary.get("velocity_at_main_open_m_s").unwrap() - 60.0).abs() < 1e-6);
    let mut ch = paper_chutes();
    ch[1].deploy = Trigger {
        dynamic_pressure_pa: Some(1500.0),
        ..Trigger::never()
    };
    let r = run_descent(s, params(state(6000.0, 135.0, -90.0, 0.0), ch));
    let h = r.summary.get("altitude_deploy_main_m").unwrap();
    let v = r.summary.get("velocity_at_main_open_m_s").unwrap();
    let q = 0.5 * Us1976.density_kg_m3(h) * v * v;
    assert!((q - 1500.0).abs() < 1e-6 * 1500.0, "q {q}");
}

#[test]
fn added_mass_adds_to_the_decelerated_inertia() {
    // Instant inflation, no gravity, constant density, riser at the CG: with the canopy air
    // m_a = k ρ V_c the motion is (m + m_a) dV/dt = −½ρV²(C_D S), so V = V_s/(1 + t/τ),
    // τ = 2(m + m_a)/(ρ C_D S V_s), distance V_s τ ln(1 + t/τ). The ground is put at the
    // distance for t = 3 s; the run must land at 3 s (with m alone it would land earlier).
    let rho = 0.9;
    let v_s = 50.0;
    let mut s = spec(
        constant_density(rho),
        Gravity::Constant { g_m_s2: 0.0 },
        EarthShape::Flat,
        Wind::None,
    );
    let m = s.platform.mass_kg;
    let mut c = chute("main", 0.8, 40.0, at_time(0.0));
    c.attachment = Attachment {
        behind_cg_m: Some(0.0),
        lateral_m: 0.0,
    };
    let radius = 0.5 * c.nominal_diameter_m;
    let k = parachute::lamb_axial_coefficient(radius, radius);
    let vol = parachute::canopy_volume_m3(radius, radius);
    c.added_mass = AddedMass::Coefficient {
        coefficient: k,
        volume_m3: vol,
    };
    let ma = k * rho * vol;
    assert!(ma > 0.3 * m, "a big canopy: m_a = {ma} kg");
    let tau = 2.0 * (m + ma) / (rho * 32.0 * v_s);
    let t_land = 3.0;
    let dist = v_s * tau * (1.0 + t_land / tau).ln();
    // Two half canopies (half the drag area and air each) are the same system: this exercises
    // the coupled tension solve.
    let mut half = c.clone();
    half.drag_area_m2 /= 2.0;
    half.added_mass = AddedMass::Coefficient {
        coefficient: k,
        volume_m3: vol / 2.0,
    };
    let mut other = half.clone();
    other.name = "main2".into();
    for chutes in [vec![c.clone()], vec![half, other]] {
        let mut pr = params(state(1000.0, v_s, -90.0, 0.0), chutes);
        pr.platform_aero = PlatformAero::Off;
        pr.ground_altitude_m = 1000.0 - dist;
        s.set_phase(PhaseSpec::Descent(pr));
        let r = sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Descent, None)
            .expect("runs");
        let t = r.summary.get("time_splashdown_s").unwrap();
        assert!((t / t_land - 1.0).abs() < 1e-7, "{t}");
    }
    let mut pr = params(state(1000.0, v_s, -90.0, 0.0), vec![c]);
    pr.platform_aero = PlatformAero::Off;
    pr.ground_altitude_m = 1000.0 - dist;
    s.set_phase(PhaseSpec::Descent(pr));
    let r =
        sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Descent, None).expect("runs");
    // The riser carries m/(m + m_a) of the drag: the opening load is q_s (C_D S) m/(m + m_a).
    let load = r.summary.get("opening_load_main_n").unwrap();
    let expect = 0.5 * rho * v_s * v_s * 32.0 * m / (m + ma);
    assert!((load / expect - 1.0).abs() < 1e-9, "{load} vs {expect}");
}

#[test]
fn added_mass_leaves_the_terminal_velocity_unchanged() {
    let s = spec(
        constant_density(1.0),
        Gravity::Constant { g_m_s2: G },
        EarthShape::Flat,
        Wind::None,
    );
    let mut c = chute("main", 0.8, 40.0, at_time(0.0));
    c.added_mass = AddedMass::Coefficient {
        coefficient: parachute::rocketpy_added_mass_coefficient(0.0),
        volume_m3: parachute::canopy_volume_m3(3.5, 3.5),
    };
    let mut pr = params(state(1500.0, 30.0, -90.0, 0.0), vec![c]);
    pr.platform_aero = PlatformAero::Off;
    let r = run_descent(s, pr);
    let vt = parachute::terminal_velocity_m_s(215.0, G, 1.0, 32.0);
    let v = r.summary.get("velocity_splashdown_m_s").unwrap();
    assert!((v / vt - 1.0).abs() < 1e-6, "{v} vs {vt}");
}

#[test]
fn reefed_canopy_holds_its_reefed_area_until_the_cutter() {
    let s = spec(
        AtmosphereModel::Us1976(Us1976),
        Gravity::default(),
        EarthShape::Spherical,
        Wind::None,
    );
    let mut c = chute("main", 0.8, 40.0, at_time(0.0));
    c.reefing = Some(parachute::Reefing {
        drag_area_m2: 6.0,
        cutter_time_s: 4.0,
    });
    let mut pr = params(state(3000.0, 60.0, -90.0, 0.0), vec![c]);
    pr.history = HistoryMode::EveryStep;
    let r = run_descent(s, pr);
    let (t, area) = (col(&r, "t_phase_s"), col(&r, "drag_area_m2"));
    for i in 0..t.len() {
        let expect = if t[i] < 4.0 - 1e-9 { 6.0 } else { 32.0 };
        // At the cut both rows (before and after) are recorded.
        if (t[i] - 4.0).abs() > 1e-9 {
            assert!(
                (area[i] - expect).abs() < 1e-12,
                "t {} area {}",
                t[i],
                area[i]
            );
        }
    }
}
