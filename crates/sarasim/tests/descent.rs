//! Descent under parachutes (TRAJDIN): physics checks against independent results.
//!
//! - steady descent equals the analytic terminal speed √(2 m g / (ρ Σ C_D S));
//! - the opening load of a Knacke canopy equals Pflanz's closed form where its assumptions hold
//!   (and how far off it is for the paper's vertical deployment);
//! - no wind, no drift; constant wind, drift = wind × time after the transient;
//! - the small-amplitude pendulum of the platform under the canopy has the period and damping
//!   of the linearised riser model (roots of its characteristic cubic);
//! - triggers fire exactly at their altitude, time and event.

use std::f64::consts::PI;

use sarasim::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
use sarasim::atmosphere::{Atmosphere, AtmosphereModel, Exponential, Us1976};
use sarasim::environment::Environment;
use sarasim::gravity::{EarthShape, Gravity};
use sarasim::mission::{MissionSpec, PhaseSpec};
use sarasim::ode;
use sarasim::parachute::{self, AddedMass, FillingLaw, Inflation, PflanzInput};
use sarasim::phase::PhaseResult;
use sarasim::phase::descent::{
    AfterEvent, Attachment, ChuteEvent, DescentParams, HistoryMode, ParachuteSpec, PlatformAero,
    SettledModel, Trigger,
};
use sarasim::state::FlightState;
use sarasim::vehicle::Platform;
use sarasim::wind::Wind;

const G: f64 = 9.80665;

fn platform() -> Platform {
    Platform {
        mass_kg: 215.0,
        pitch_inertia_kg_m2: 225.0,
        radius_m: 0.5,
        length_m: 1.75,
        reference_length_m: 1.75,
        reference_area_m2: PI * 0.25,
        cg_from_nose_m: 0.75,
        nose_radius_m: 0.25,
        experiment_distance_m: 0.4,
    }
}

/// The paper's linear aerodynamics with subsonic C_A0 = 0.5 (docs/references.md §1).
fn paper_aero() -> Aerodynamics {
    Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: 1.25,
            cp_behind_cg_m: 0.363,
            reference_length_m: 1.75,
            axial_vs_mach: vec![(0.0, 0.5)],
        }),
        damping: PitchDamping::None,
        activation_altitude_m: 100e3,
    }
}

fn constant_density(rho: f64) -> AtmosphereModel {
    AtmosphereModel::Exponential(Exponential::new(rho, 0.0, 0.0).with_temperature_k(288.15))
}

fn spec(
    atmosphere: AtmosphereModel,
    gravity: Gravity,
    shape: EarthShape,
    wind: Wind,
) -> MissionSpec {
    MissionSpec {
        environment: Environment {
            atmosphere,
            gravity,
            shape,
            wind,
            ..Environment::default()
        },
        platform: platform(),
        booster: None,
        integrator: ode::Options {
            rtol: 1e-9,
            atol: 1e-9,
            ..ode::Options::default()
        },
        aero: Some(paper_aero()),
        phases: Vec::new(),
    }
}

fn chute(name: &str, cd: f64, area: f64, deploy: Trigger) -> ParachuteSpec {
    ParachuteSpec {
        name: name.into(),
        drag_area_m2: cd * area,
        nominal_diameter_m: parachute::nominal_diameter_m(area),
        inflation: Inflation::Instant,
        opening_force_coefficient: 1.0,
        reefing: None,
        added_mass: AddedMass::None,
        attachment: Attachment::default(),
        deploy,
        release: Trigger::never(),
    }
}

fn at_time(t: f64) -> Trigger {
    Trigger {
        time_s: Some(t),
        ..Trigger::never()
    }
}

fn state(h: f64, v: f64, gamma_deg: f64, aoa_deg: f64) -> FlightState {
    let g = gamma_deg.to_radians();
    FlightState {
        altitude_m: h,
        velocity_m_s: v,
        flight_path_angle_rad: g,
        pitch_rad: g + aoa_deg.to_radians(),
        ..FlightState::default()
    }
}

fn params(initial: FlightState, chutes: Vec<ParachuteSpec>) -> DescentParams {
    DescentParams {
        initial: Some(initial),
        parachutes: chutes,
        ..DescentParams::default()
    }
}

fn run_descent(mut s: MissionSpec, p: DescentParams) -> PhaseResult {
    s.set_phase(PhaseSpec::Descent(p));
    sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Descent, None).expect("descent runs")
}

fn col(r: &PhaseResult, name: &str) -> Vec<f64> {
    r.history.column(name).expect(name)
}

/// The paper's two parachutes: drag chute from the phase start, main at 4.5 km, drag chute cut
/// when the main deploys.
fn paper_chutes() -> Vec<ParachuteSpec> {
    let mut drag = chute("drag", 0.55, 4.0, at_time(0.0));
    drag.release = Trigger {
        after: Some(AfterEvent {
            parachute: 1,
            event: ChuteEvent::Deploy,
            delay_s: 0.0,
        }),
        ..Trigger::never()
    };
    let main = chute(
        "main",
        0.8,
        40.0,
        Trigger {
            altitude_m: Some(4500.0),
            ..Trigger::never()
        },
    );
    vec![drag, main]
}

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

// ---- The paper's case (§8, Fig 10) from scenarios/sara.toml --------------------------------

const SARA: &str = include_str!("../../../scenarios/sara.toml");

fn sara(overrides: &[(&str, &str)]) -> PhaseResult {
    let o: Vec<_> = overrides
        .iter()
        .map(|(k, v)| sarasim::scenario::Override::new(k, v).expect("override"))
        .collect();
    let sc = sarasim::scenario::load_str(SARA, "scenarios/sara.toml", &o).expect("sara.toml loads");
    sarasim::mission::run_phase(&sc.spec, sarasim::phase::PhaseName::Descent, None)
        .expect("descent runs")
}

#[test]
fn paper_fig10_drag_chute_gives_about_45_m_s_after_27_s_with_the_platform_drag() {
    // §8: "During 27 s the platform with the drag parachute decelerates to a velocity of
    // 45 m/s." The paper's two digits: within 3 % of 45 m/s and 10 % of 27 s. It needs the
    // platform's own drag: the drag chute alone (C_D S = 2.2 m²) has a terminal speed of
    // 50 m/s at 4.5 km, the platform's C_A0 S adds ≈0.43 m² (docs/references.md §1: 45.8 m/s).
    let r = sara(&[]);
    let v = r.summary.get("velocity_at_main_open_m_s").unwrap();
    let t = r.summary.get("time_main_open_s").unwrap();
    assert!(
        (v / 45.0 - 1.0).abs() < 0.03,
        "V at the main opening {v} m/s"
    );
    assert!((t / 27.0 - 1.0).abs() < 0.10, "main opens after {t} s");
    let bare = sara(&[("descent.platform_aero", "false")]);
    let v_bare = bare.summary.get("velocity_at_main_open_m_s").unwrap();
    assert!(v_bare > 49.0, "without the platform's drag: {v_bare} m/s");
}

#[test]
fn paper_fig10_main_parachute_gives_10_to_12_m_s() {
    // §8: "the system velocity is reduced up to 10-12 m/s", with either inflation model.
    for inflation in ["\"instant\"", "\"knacke\""] {
        let r = sara(&[
            ("descent.parachutes[0].inflation", inflation),
            ("descent.parachutes[1].inflation", inflation),
        ]);
        let v = r.summary.get("velocity_splashdown_m_s").unwrap();
        assert!((10.0..=12.0).contains(&v), "{inflation}: {v} m/s");
        // Knacke openings are softer than the instant ones.
        if inflation.contains("knacke") {
            assert!(r.summary.get("opening_load_main_g").unwrap() < 6.0);
        } else {
            assert!(r.summary.get("opening_load_main_g").unwrap() > 10.0);
        }
    }
}

#[test]
fn settling_time_is_the_last_entry_into_the_settled_band() {
    // The summary's settling time is located only for the last entry of |α| into the 2° band
    // (the crossings before it are bracketed, not searched). Check it against an independent
    // reading: the 1 ms history of the same run (the rows interpolate the same steps, whose
    // sequence does not depend on the output) has its last downward crossing of 2° there. The
    // rows are linearly interpolated, which errs by ≈ (Δt²/8)|α''/α'| ≈ 1e-6 s here; 1e-5 s.
    // Under the scenario's DOP853 at 5e-5 the last exit (a 2.11° peak, 0.23 s above 2°) lies
    // inside one long step (ω h = 2.7) whose ends are both in the band: only the excursion check
    // inside steps finds it (without it the summary said 17.97 s against the rows' 18.995 s;
    // with the trigonometric predictor replaced by the ends' values, 17.97 s too). DOPRI5 at
    // 1e-5 runs the cubic predictor of short steps. Two more bands: 1.5° (another peak is the
    // last exit), and 4° with both risers 5 cm off the axis (a trimmed swing about α_eq ≠ 0,
    // which the predictor's offset term follows; it settles under the main).
    for (extra, settle_deg) in [
        (vec![], 2.0),
        (
            vec![
                ("integrator.method", "\"dopri5\""),
                ("descent.rtol", "1e-5"),
                ("descent.atol", "1e-5"),
            ],
            2.0,
        ),
        (vec![("descent.settling_aoa_deg", "1.5")], 1.5),
        (
            vec![
                ("descent.settling_aoa_deg", "4.0"),
                ("descent.parachutes[0].attachment_lateral_m", "0.05"),
                ("descent.parachutes[1].attachment_lateral_m", "0.05"),
            ],
            4.0,
        ),
    ] {
        let mut sets = vec![
            ("descent.history", "\"interval\""),
            ("descent.output_interval_s", "0.001"),
        ];
        sets.extend(extra.iter().copied());
        let r = sara(&sets);
        let t_settle = r.summary.get("aoa_settling_time_from_start_s").unwrap();
        let t = col(&r, "t_phase_s");
        let a = col(&r, "aoa_deg");
        let mut last_entry = f64::NAN;
        for i in 1..t.len() {
            let (a0, a1) = (a[i - 1].abs() - settle_deg, a[i].abs() - settle_deg);
            if a0 > 0.0 && a1 <= 0.0 {
                last_entry = t[i - 1] + (t[i] - t[i - 1]) * a0 / (a0 - a1);
            }
        }
        // The band is entered several times while the swing decays through it: the last counts.
        let entries = (1..t.len())
            .filter(|&i| a[i - 1].abs() > settle_deg && a[i].abs() <= settle_deg)
            .count();
        assert!(entries > 3, "{extra:?}: {entries} entries into the band");
        assert!(
            (t_settle - last_entry).abs() < 1e-5,
            "{extra:?}: settling at {t_settle} s, the 1 ms rows enter the band last at \
             {last_entry} s"
        );
    }
}

#[test]
fn knacke_opening_load_with_added_mass_converges_with_the_tolerance() {
    // With added mass the riser load peaks at the end of the filling time, where the ṁ_a V
    // term drops to 0 and the load jumps down. The peak is that end point's left limit; a
    // parabola through samples on both sides of the jump once extrapolated it to 10-56 g
    // depending on the tolerance. Now the peak is a state at the stage end, which carries the
    // integration's global error: 10 × rtol between rtol 1e-5 and 1e-10.
    let case = |tol: &str| {
        let r = sara(&[
            ("descent.parachutes[0].inflation", "\"knacke\""),
            ("descent.parachutes[1].inflation", "\"knacke\""),
            ("descent.added_mass", "\"rocketpy\""),
            ("descent.rtol", tol),
            ("descent.atol", tol),
        ]);
        (
            r.summary.get("max_load_g").unwrap(),
            r.summary.get("opening_load_drag_g").unwrap(),
        )
    };
    let (load_ref, drag_ref) = case("1e-10");
    let (load, drag) = case("1e-5");
    assert!(
        (load / load_ref - 1.0).abs() < 1e-4,
        "max load {load} g vs {load_ref} g"
    );
    assert!(
        (drag / drag_ref - 1.0).abs() < 1e-4,
        "drag chute {drag} g vs {drag_ref} g"
    );
}

#[test]
fn knacke_opening_load_of_the_main_inside_its_inflation_converges_with_the_tolerance() {
    // The main's riser load (Knacke, added mass) peaks inside the inflation, between step
    // samples 0.09 s apart (capped at t_f/20). The vertex of a parabola through three samples
    // errs by O(h³) there: 1.9e-4 at rtol 1e-6 and 2.1e-4 at the scenario's 5e-5 against a
    // 1e-10 run (samples 0.03 s apart). The quartic through five samples, maximised by Newton's
    // method, errs by O(h⁵): ≤ 9e-6 at every tolerance from 1e-4 to 1e-8. 2e-5.
    let main = |tol: &str| {
        sara(&[
            ("descent.parachutes[0].inflation", "\"knacke\""),
            ("descent.parachutes[1].inflation", "\"knacke\""),
            ("descent.added_mass", "\"rocketpy\""),
            ("descent.history", "\"none\""),
            ("descent.rtol", tol),
            ("descent.atol", tol),
        ])
        .summary
        .get("opening_load_main_g")
        .unwrap()
    };
    let reference = main("1e-10");
    for tol in ["5e-5", "1e-6"] {
        let load = main(tol);
        assert!(
            (load / reference - 1.0).abs() < 2e-5,
            "rtol {tol}: main opening load {load} g vs {reference} g"
        );
    }
}

#[test]
fn quasi_steady_descent_matches_the_full_model() {
    // The slow-manifold model replaces the settled rigid body; it must give the same
    // splashdown (speed 1e-5, time 1e-5, drift 2e-4 + 1 cm) for still air and a power-law wind
    // with shear, symmetric and with a lateral riser offset (a gliding, trimmed system).
    let winds = [
        Wind::None,
        Wind::power_law(5.0, 10.0, 1.0 / 7.0, 0.5, f64::INFINITY),
    ];
    for wind in winds {
        for lateral in [0.0, 0.1] {
            let s = spec(
                AtmosphereModel::Us1976(Us1976),
                Gravity::default(),
                EarthShape::Spherical,
                wind,
            );
            let run_with = |m: SettledModel| {
                let mut ch = paper_chutes();
                for c in ch.iter_mut() {
                    c.attachment.lateral_m = lateral;
                }
                let mut p = params(state(6000.0, 135.0, -90.0, 10.0), ch);
                p.rtol = Some(1e-8);
                p.atol = Some(1e-8);
                p.settled_model = m;
                p.history = HistoryMode::None;
                run_descent(s.clone(), p).summary
            };
            let (full, quasi) = (
                run_with(SettledModel::Full),
                run_with(SettledModel::QuasiSteady),
            );
            assert!(quasi.get("quasi_steady_time_s").unwrap() > 300.0);
            assert!(full.get("quasi_steady_time_s").unwrap().abs() < 1e-12);
            let get = |s: &sarasim::Summary, k: &str| s.get(k).unwrap();
            for (k, rel, abs) in [
                ("velocity_splashdown_m_s", 1e-5, 0.0),
                ("time_splashdown_s", 1e-5, 0.0),
                ("drift_downrange_m", 2e-4, 0.01),
                ("drift_crossrange_m", 2e-4, 0.01),
            ] {
                let (a, b) = (get(&full, k), get(&quasi, k));
                assert!(
                    (a - b).abs() <= rel * a.abs() + abs,
                    "{wind:?} lateral {lateral}: {k} full {a} quasi {b}"
                );
            }
        }
    }
}

/// The numbers of docs/validation.md (Descent), printed as markdown:
/// `cargo test -p sarasim --test descent -- --ignored --nocapture validation_numbers`.
#[test]
#[ignore = "prints the validation tables"]
fn validation_numbers() {
    let g = |r: &PhaseResult, k: &str| r.summary.get(k).unwrap();
    let knacke = [
        ("descent.parachutes[0].inflation", "\"knacke\""),
        ("descent.parachutes[1].inflation", "\"knacke\""),
    ];
    let cases: Vec<(&str, Vec<(&str, &str)>)> = vec![
        ("sara.toml (instant, platform aero)", vec![]),
        ("no platform aero", vec![("descent.platform_aero", "false")]),
        ("Knacke inflation", knacke.to_vec()),
        (
            "added mass (rocketpy, λ = 0)",
            vec![("descent.added_mass", "\"rocketpy\"")],
        ),
    ];
    println!(
        "| case | V at main, m/s | t main, s | V splash, m/s | t splash, s | max load, g | main opening load, g | Pflanz main, g | settling from start, s | after main, s | RHS evals |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, o) in &cases {
        let r = sara(o);
        println!(
            "| {name} | {:.2} | {:.2} | {:.3} | {:.1} | {:.2} | {:.2} | {:.2} | {:.1} | {:.1} | {} |",
            g(&r, "velocity_at_main_open_m_s"),
            g(&r, "time_main_open_s"),
            g(&r, "velocity_splashdown_m_s"),
            g(&r, "time_splashdown_s"),
            g(&r, "max_load_g"),
            g(&r, "opening_load_main_g"),
            g(&r, "pflanz_load_main_n") / (215.0 * G),
            g(&r, "aoa_settling_time_from_start_s"),
            g(&r, "aoa_settling_time_s"),
            r.solver.rhs_evaluations,
        );
    }
    let sc = sarasim::scenario::load_str(SARA, "sara", &[]).unwrap();
    let c_a0_s = match &sc.spec.aero.as_ref().unwrap().model {
        StaticModel::Linear(l) => l.axial_zero_alpha(0.1) * sc.spec.platform.reference_area_m2,
        _ => f64::NAN,
    };
    let rho45 = Us1976.density_kg_m3(4500.0);
    let g45 = Gravity::default().accel_m_s2(4500.0);
    println!(
        "\nTerminal speeds: drag chute alone at 4.5 km {:.2} m/s, with the platform's C_A0 S = {:.3} m² {:.2} m/s; main at sea level {:.2} m/s (with C_A0 S {:.2} m/s).",
        parachute::terminal_velocity_m_s(215.0, g45, rho45, 2.2),
        c_a0_s,
        parachute::terminal_velocity_m_s(215.0, g45, rho45, 2.2 + c_a0_s),
        parachute::terminal_velocity_m_s(215.0, G, 1.225, 32.0),
        parachute::terminal_velocity_m_s(215.0, G, 1.225, 32.0 + c_a0_s),
    );
    println!(
        "\nSettling (|α| < 2° for good) from α0 = 10° under the drag chute vs the riser attachment distance behind the CG:"
    );
    println!("| attachment behind CG, m | settling from start, s |");
    println!("|---|---|");
    for d in ["0.875", "1.55", "3.0", "5.0", "10.0"] {
        let r = sara(&[
            ("descent.parachutes[0].attachment_behind_cg_m", d),
            ("descent.parachutes[1].attachment_behind_cg_m", d),
        ]);
        println!("| {d} | {:.1} |", g(&r, "aoa_settling_time_from_start_s"));
    }
    println!("\nTolerance study (errors relative to rtol = atol = 1e-10, full model):");
    let r0 = sara(&[
        ("descent.rtol", "1e-10"),
        ("descent.atol", "1e-10"),
        ("descent.settled_model", "\"full\""),
    ]);
    println!(
        "| rtol = atol | model | RHS evals | V main | V splash | t splash | max load | drift |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (tol, m) in [
        ("1e-10", "\"full\""),
        ("1e-6", "\"full\""),
        ("1e-4", "\"quasi_steady\""),
        ("1e-5", "\"quasi_steady\""),
        ("1e-6", "\"quasi_steady\""),
        ("1e-8", "\"quasi_steady\""),
    ] {
        let r = sara(&[
            ("descent.rtol", tol),
            ("descent.atol", tol),
            ("descent.settled_model", m),
        ]);
        let e = |k: &str| (g(&r, k) - g(&r0, k)) / g(&r0, k).abs();
        println!(
            "| {tol} | {} | {} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} |",
            m.trim_matches('"'),
            r.solver.rhs_evaluations,
            e("velocity_at_main_open_m_s"),
            e("velocity_splashdown_m_s"),
            e("time_splashdown_s"),
            e("max_load_g"),
            e("drift_m"),
        );
    }
    println!("\nQuasi-steady against full (rtol 1e-8, sara.toml):");
    println!("| wind | lateral offset, m | ΔV splash | Δt splash, s | Δ drift, m | drift, m |");
    println!("|---|---|---|---|---|---|");
    for (wname, wind) in [
        ("none", vec![]),
        (
            "power law 5 m/s",
            vec![(
                "environment.wind",
                "{ model = \"power_law\", reference_speed_m_s = 5.0, reference_height_m = 10.0, \
                 exponent = 0.142857142857, direction_deg = 28.6479 }",
            )],
        ),
    ] {
        for lateral in ["0.0", "0.1"] {
            let mut base = wind.clone();
            base.extend([
                ("descent.rtol", "1e-8"),
                ("descent.atol", "1e-8"),
                ("descent.parachutes[0].attachment_lateral_m", lateral),
                ("descent.parachutes[1].attachment_lateral_m", lateral),
            ]);
            let mut f = base.clone();
            f.push(("descent.settled_model", "\"full\""));
            let (rf, rq) = (sara(&f), sara(&base));
            let dd = (g(&rf, "drift_downrange_m") - g(&rq, "drift_downrange_m"))
                .hypot(g(&rf, "drift_crossrange_m") - g(&rq, "drift_crossrange_m"));
            println!(
                "| {wname} | {lateral} | {:.1e} | {:.1e} | {:.3} | {:.1} |",
                g(&rq, "velocity_splashdown_m_s") / g(&rf, "velocity_splashdown_m_s") - 1.0,
                g(&rq, "time_splashdown_s") - g(&rf, "time_splashdown_s"),
                dd,
                g(&rf, "drift_m"),
            );
        }
    }
}

#[test]
fn every_step_history_is_filled_between_long_steps_and_leaves_the_summary_alone() {
    // DOP853's steps span up to 1.4 s of a swing whose period is 0.8-2.2 s: the every-step
    // history gets rows from the dense output in between (at most 0.1 s and π/6 of the swing
    // apart), while the peak loads and the settling time still follow the steps, so the
    // summary equals the summary-only run's (but for the dense-output evaluations).
    let every = sara(&[]);
    let none = sara(&[("descent.history", "\"none\"")]);
    for entry in every.summary.entries() {
        let (key, value) = (entry.key.as_str(), entry.value);
        let other = none.summary.get(key).unwrap();
        assert!(
            value.to_bits() == other.to_bits() || (value.is_nan() && other.is_nan()),
            "{key}: {value} with the history, {other} without"
        );
    }
    let t = col(&every, "t_s");
    let quasi = col(&every, "quasi_steady");
    let widest = (1..t.len())
        .filter(|&i| quasi[i] == 0.0)
        .map(|i| t[i] - t[i - 1])
        .fold(0.0, f64::max);
    assert!(
        widest <= 0.1 + 1e-9,
        "rows {widest} s apart in the full model"
    );
    // so α changes between rows by at most 0.1 s × max |α̇|, with α̇ ≈ θ̇ under the canopy
    // (1 ms rows: max |α̇| 70.9°/s, max |θ̇| 71.0°/s); 10 % for the difference. Drawn from the
    // step ends alone the swing jumped by 15.1° between rows.
    let a = col(&every, "aoa_deg");
    let q: Vec<f64> = col(&every, "pitch_rate_rad_s")
        .iter()
        .map(|w| w.to_degrees())
        .collect();
    let jump = (1..a.len())
        .map(|i| (a[i] - a[i - 1]).abs())
        .fold(0.0, f64::max);
    let rate = q.iter().fold(0.0, |m: f64, w| m.max(w.abs()));
    assert!(
        jump <= 1.1 * 0.1 * rate,
        "largest α change between rows {jump}° (max pitch rate {rate}°/s)"
    );
}

const SARA_MC: &str = include_str!("../../../scenarios/sara-mc.toml");

#[test]
fn quasi_steady_splashdown_of_campaign_run_4847_matches_the_full_model() {
    // Run 4847 of `sarasim montecarlo scenarios/sara-mc.toml --runs 20000 --seed 0` (its
    // descent draws from runs.csv, its start the stabilisation's end state from
    // stabilization.csv of the same run): a 9.1 m/s power-law wind. The slow model's last
    // step ran from 19.5 m into the ground, where the shear α u/z has no bound; its validity
    // test, sampled at the step ends, saw the still air below the ground as valid and
    // splashed down at 34.58 m/s (pitch −115°) where the full model gives 13.16 m/s.
    let draws = [
        ("platform.mass_kg", "215.3774988066882"),
        ("platform.pitch_inertia_kg_m2", "228.80232319770542"),
        ("environment.wind.reference_speed_m_s", "9.126589964334393"),
        ("environment.wind.direction_deg", "98.06805626977723"),
        ("descent.parachutes[0].cd", "0.5045450119724065"),
        ("descent.parachutes[1].cd", "0.8529838114483816"),
        (
            "descent.parachutes[1].deploy_altitude_m",
            "4752.153913590608",
        ),
    ];
    let start = FlightState {
        time_s: 446.6601408480969,
        altitude_m: 6009.826763910224,
        downrange_m: 101497.04109590354,
        crossrange_m: 0.0,
        velocity_m_s: 128.04343651883877,
        flight_path_angle_rad: (-90.6422245166901f64).to_radians(),
        pitch_rad: (-89.55084065644459f64).to_radians(),
        pitch_rate_rad_s: -0.0277718816945725,
        booster: None,
    };
    let splashdown = |model: &str| {
        let mut o: Vec<_> = draws
            .iter()
            .map(|(k, v)| sarasim::scenario::Override::new(k, v).unwrap())
            .collect();
        o.push(sarasim::scenario::Override::new("descent.settled_model", model).unwrap());
        o.push(sarasim::scenario::Override::new("descent.history", "\"none\"").unwrap());
        let sara = |name: &str| match name {
            "sara.toml" => Ok(include_str!("../../../scenarios/sara.toml").to_owned()),
            _ => Err(format!("{name}: not in this test")),
        };
        let sc =
            sarasim::scenario::load_str_with(SARA_MC, "scenarios/sara-mc.toml", &o, &sara).unwrap();
        sarasim::mission::run_phase(&sc.spec, sarasim::phase::PhaseName::Descent, Some(&start))
            .expect("descent runs")
            .summary
    };
    let (quasi, full) = (splashdown("\"quasi_steady\""), splashdown("\"full\""));
    let v = |s: &sarasim::Summary| s.get("velocity_splashdown_m_s").unwrap();
    assert!(quasi.get("quasi_steady_time_s").unwrap() > 300.0);
    // the full model: 13.157 m/s (10.0 m/s down, the rest the wind's drift at the surface)
    assert!((v(&full) - 13.157).abs() < 0.01, "full model {}", v(&full));
    // both at the scenario's rtol 5e-5: 4e-5 apart; 1e-3 is the campaign test's bound
    assert!(
        (v(&quasi) / v(&full) - 1.0).abs() < 1e-3,
        "quasi-steady {} m/s, full {} m/s",
        v(&quasi),
        v(&full)
    );
}

#[test]
fn quasi_steady_and_full_descents_agree_over_a_dispersed_campaign() {
    // 2000 descents of sara.toml's parachutes from its [descent.initial] under a 1/7
    // power-law wind of 0-25 m/s at 10 m from any direction (held above 1 km), with the
    // campaign's parachute, mass and main-altitude dispersions: quasi-steady and full agree on
    // the splashdown speed to 2e-4 in every run (at rtol 1e-7, where the integration error is
    // far below it: 2e-4 is twice the O(limit²) = 1e-4 the first-order manifold neglects at
    // its validity limit; worst 4.2e-5 over 3000 runs), on the time to 0.01 s (worst 3 ms) and
    // on the drift to 1e-4 + 1 m (worst 0.25 m). Before the validity floor, run 1071 splashed
    // down at 41.1 m/s instead of 14.3 (the slow model's step across the ground). At this
    // tolerance the system settles into the quasi-steady model in about 92 % of the runs (in
    // winds above about 19 m/s at 10 m it stays on the full model: the settle test's
    // κ = 1e-5 is not met before the validity floor).
    use sarasim::campaign::{Campaign, CampaignSpec, Hooks, ResultTable};
    let text = SARA.replace(
        "wind = \"none\"",
        "wind = { model = \"power_law\", reference_speed_m_s = 5.0, reference_height_m = 10.0, \
         top_height_m = 1000.0, direction_deg = 0.0 }",
    ) + r#"
[[dispersions]]
key = "environment.wind.reference_speed_m_s"
distribution = "uniform"
min = 0.0
max = 25.0

[[dispersions]]
key = "environment.wind.direction_deg"
distribution = "uniform"
min = -180.0
max = 180.0

[[dispersions]]
key = "platform.mass_kg"
distribution = "normal"
sigma = 2.0

[[dispersions]]
key = "descent.parachutes[0].cd"
distribution = "normal"
sigma = 0.0275

[[dispersions]]
key = "descent.parachutes[1].cd"
distribution = "normal"
sigma = 0.04

[[dispersions]]
key = "descent.parachutes[1].deploy_altitude_m"
distribution = "normal"
sigma = 100.0
"#;
    assert!(text.contains("power_law"));
    let runs = 2000;
    let table = |model: &str| {
        let c = Campaign::new(CampaignSpec {
            text: text.clone(),
            origin: "descent-campaign.toml".to_owned(),
            overrides: [
                format!("descent.settled_model=\"{model}\""),
                "descent.history=\"none\"".to_owned(),
                "descent.rtol=1e-7".to_owned(),
                "descent.atol=1e-7".to_owned(),
            ]
            .iter()
            .map(|o| o.parse().unwrap())
            .collect(),
            phases: vec![sarasim::phase::PhaseName::Descent],
            seed: 0,
            runs,
            ..Default::default()
        })
        .unwrap();
        let rows = c.run_shard(sarasim::campaign::shard::Shard::WHOLE, Hooks::default());
        ResultTable::from_rows(c.inputs(), rows)
    };
    let (quasi, full) = (table("quasi_steady"), table("full"));
    let column = |t: &ResultTable, k: &str| t.ok_column(&format!("descent.{k}")).unwrap();
    let (vq, vf) = (
        column(&quasi, "velocity_splashdown_m_s"),
        column(&full, "velocity_splashdown_m_s"),
    );
    assert_eq!((vq.len(), vf.len()), (runs as usize, runs as usize));
    let (tq, tf) = (
        column(&quasi, "time_splashdown_s"),
        column(&full, "time_splashdown_s"),
    );
    let (dq, df) = (column(&quasi, "drift_m"), column(&full, "drift_m"));
    let slow = column(&quasi, "quasi_steady_time_s");
    let settled = slow.iter().filter(|&&t| t > 250.0).count();
    assert!(
        settled * 5 > vq.len() * 4,
        "{settled} runs under the quasi-steady model"
    );
    for i in 0..vq.len() {
        assert!(
            (vq[i] / vf[i] - 1.0).abs() < 2e-4,
            "run {i}: splashdown at {} m/s quasi-steady, {} m/s full",
            vq[i],
            vf[i]
        );
        assert!(
            (tq[i] - tf[i]).abs() < 0.01,
            "run {i}: {} s vs {} s",
            tq[i],
            tf[i]
        );
        assert!(
            (dq[i] - df[i]).abs() < 1e-4 * df[i] + 1.0,
            "run {i}: drift {} m vs {} m",
            dq[i],
            df[i]
        );
    }
}
