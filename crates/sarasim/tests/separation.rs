//! Separation (SEPAR) physics: conservation laws, the symmetric analytic solution, convergence
//! against RK4, the skew geometry, the trajectory hand-over, and the paper model's end.

use sarasim::atmosphere::AtmosphereModel;
use sarasim::environment::Environment;
use sarasim::gravity::{EarthShape, Gravity};
use sarasim::history::HistoryMode;
use sarasim::mission::{MissionSpec, PhaseSpec};
use sarasim::ode;
use sarasim::phase::separation::{
    self, Integrator, SeparationDynamics, SeparationModel, SeparationParams, SpringParams, idx,
};
use sarasim::state::FlightState;
use sarasim::vehicle::{Booster, Platform};

/// The paper's section 3 values (R = 0.5 m, m_p = 215 kg, J_p = 225 kg m², m_b = 178.5 kg,
/// J_b = 51.75 kg m²), vacuum, tight tolerances.
fn spec(params: SeparationParams) -> MissionSpec {
    MissionSpec {
        dynamics: sarasim::dynamics::DynamicsModel::Planar,
        site: None,
        environment: Environment {
            atmosphere: AtmosphereModel::Vacuum,
            ..Environment::default()
        },
        platform: Platform::sara(),
        booster: Some(Booster::sara()),
        integrator: ode::Options {
            rtol: 1e-12,
            atol: 1e-14,
            ..ode::Options::default()
        },
        aero: None,
        phases: vec![PhaseSpec::Separation(params)],
    }
}

fn stack() -> FlightState {
    FlightState {
        altitude_m: 125e3,
        velocity_m_s: 1544.5,
        flight_path_angle_rad: 80f64.to_radians(),
        pitch_rad: 80f64.to_radians(),
        ..FlightState::default()
    }
}

fn params(model: SeparationModel, offset_mm: f64) -> SeparationParams {
    SeparationParams {
        model,
        offset_m: offset_mm * 1e-3,
        // the face at the booster's CG, as these cases were designed (a face ahead of the CG
        // swings with the booster's rotation: the light-booster re-contact case depends on it)
        booster_cg_to_joint_m: Some(0.0),
        ..SeparationParams::default()
    }
}

/// The separation's params of `spec`, without history (the summary only).
fn summary_only(spec: &MissionSpec) -> SeparationParams {
    SeparationParams {
        history: HistoryMode::None,
        ..spec.separation().unwrap().clone()
    }
}

fn outcome(spec: &MissionSpec) -> (SeparationDynamics<'_>, separation::Outcome) {
    let p = &summary_only(spec);
    let model = SeparationDynamics::new(&spec.context(), p, &stack()).unwrap();
    let out =
        separation::simulate(&model, p, &stack(), Integrator::Adaptive(spec.integrator)).unwrap();
    (model, out)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// Linear momentum (both components), angular momentum and energy are conserved by the
/// pin-stop model to 1e-9 relative, for a skewed start (x0 = 35 mm), a start with idle far
/// springs (x0 = 60 mm), dispersed springs (force scales and release delays), and a light
/// booster that brings springs back into contact.
#[test]
fn pin_stop_conserves_momentum_and_energy() {
    let mut dispersed = params(SeparationModel::PinStop, 20.0);
    for (j, s) in dispersed.springs.iter_mut().enumerate() {
        *s = SpringParams {
            force_scale: 1.0 + 0.05 * ((j as f64) * 1.7).sin(),
            release_delay_s: 1e-3 * (j % 4) as f64,
            ..SpringParams::default()
        };
    }
    for (p, booster_inertia) in [
        (params(SeparationModel::PinStop, 35.0), 51.75),
        (params(SeparationModel::PinStop, 60.0), 51.75),
        (dispersed, 51.75),
        // A light booster spins fast enough for springs 2 and 12 to lose contact and touch
        // again (re-contact), and for far pads to sweep past the face's rim.
        (params(SeparationModel::PinStop, 35.0), 2.0),
    ] {
        let mut spec = spec(p);
        spec.booster.as_mut().unwrap().pitch_inertia_kg_m2 = booster_inertia;
        let (model, out) = outcome(&spec);
        let y = &out.y_end;
        let (px, py) = model.bodies.momentum(y);
        let p_scale = model.bodies.m_p * y[idx::VXP].abs();
        assert!(px.abs() / p_scale < 1e-9, "p_x {px} vs {p_scale}");
        assert!(py.abs() / p_scale < 1e-9, "p_y {py}");
        let l = model.bodies.angular_momentum(y);
        let l_scale = model.bodies.j_p * y[idx::WP].abs();
        assert!(l.abs() / l_scale < 1e-9, "L {l} vs {l_scale}");
        let ke = model.bodies.kinetic_energy(y);
        assert!(
            rel(ke, out.spring_energy_j) < 1e-9,
            "KE {ke} vs spring energy {}",
            out.spring_energy_j
        );
        // The platform rotates: a skew gives a rate.
        assert!(y[idx::WP].abs() > 1e-3);
        if booster_inertia < 10.0 {
            let twice = (0..12)
                .filter(|j| out.contacts.iter().filter(|c| c.spring == *j).count() >= 2)
                .count();
            assert!(twice >= 2, "re-contacts: {:?}", out.contacts);
            assert!(out.rim_passes > 0);
        }
    }
}

/// The paper model conserves linear and angular momentum exactly (forces along x, torques
/// ±ΣF y_j).
#[test]
fn paper_model_conserves_momentum() {
    let spec = spec(params(SeparationModel::Paper, 35.0));
    let (model, out) = outcome(&spec);
    let y = &out.y_end;
    let (px, py) = model.bodies.momentum(y);
    assert!(px.abs() / (model.bodies.m_p * y[idx::VXP]) < 1e-9);
    assert!(py.abs() < 1e-15);
    let l = model.bodies.angular_momentum(y);
    assert!(l.abs() / (model.bodies.j_p * y[idx::WP].abs()) < 1e-9);
    // It ends when x_p + x_b (eq 7 positions, x_p(0) = R sin α0) reaches x_m = 25 mm.
    let d = y[idx::XP] - y[idx::XB];
    assert!((d - 0.025).abs() < 1e-9, "{d}");
    assert!((out.y0[idx::XP] - 0.0175).abs() < 1e-15);
}

/// x0 = 0: all springs act alike, so no rotation; the relative motion is the harmonic
/// μ ẍ = N F_max (1 − x/x_max) until x = x_m: v_rel = √(2E/μ) with
/// E = N F_max (x_m − x_m²/(2 x_max)), separation time acos(1 − x_m/x_max)/Ω, Ω² = N F_max/(x_max μ).
/// Both models give the same here.
#[test]
fn zero_offset_gives_analytic_velocity_time_and_no_rotation() {
    for model_kind in [SeparationModel::PinStop, SeparationModel::Paper] {
        let spec = spec(params(model_kind, 0.0));
        let (model, out) = outcome(&spec);
        let y = &out.y_end;
        let (n, f, xmax, xm) = (12.0, 410.0, 0.027, 0.025);
        let mu = model.bodies.m_p * model.bodies.m_b / (model.bodies.m_p + model.bodies.m_b);
        let e = n * f * (xm - xm * xm / (2.0 * xmax));
        let v_rel = (2.0 * e / mu).sqrt();
        let omega = (n * f / (xmax * mu)).sqrt();
        let t_sep = (1.0 - xm / xmax).acos() / omega;
        let v = y[idx::VXP] - y[idx::VXB];
        assert!(rel(v, v_rel) < 1e-9, "{model_kind:?}: v_rel {v} vs {v_rel}");
        assert!(
            ((out.t_end - out.t0) - t_sep).abs() < 1e-9,
            "{model_kind:?}: t {} vs {t_sep}",
            out.t_end - out.t0
        );
        assert!(y[idx::WP].abs() < 1e-12 && y[idx::WB].abs() < 1e-12);
        assert!(y[idx::AP].abs() < 1e-12);
        assert!(rel(out.spring_energy_j, e) < 1e-9);
        // Impulse split: v_p = μ v_rel / m_p.
        assert!(rel(y[idx::VXP], mu * v_rel / model.bodies.m_p) < 1e-9);
        assert_eq!(out.springs_in_contact_start, 12);
    }
}

/// Spring j starts extended by (R + y_j) sin α0 with α0 = asin(x0 / 2R): zero at the hinge
/// (spring 1), x0 at the opposite side; both models.
#[test]
fn initial_extension_follows_the_skew_geometry() {
    for model_kind in [SeparationModel::PinStop, SeparationModel::Paper] {
        let spec = spec(params(model_kind, 40.0));
        let p = spec.separation().unwrap();
        let model = SeparationDynamics::new(&spec.context(), p, &stack()).unwrap();
        let y0 = model.initial_bodies();
        let a0 = (0.04f64 / 1.0).asin();
        for j in 0..12 {
            let yj = -0.5 * (std::f64::consts::TAU * j as f64 / 12.0).cos();
            let expected = (0.5 + yj) * a0.sin();
            assert!((model.gap(j, &y0) - expected).abs() < 1e-15, "{j}");
        }
        assert!(model.gap(0, &y0).abs() < 1e-15);
        assert!((model.gap(6, &y0) - 0.04).abs() < 1e-15);
    }
}

/// The adaptive result converges to the RK4 one: the RK4 error falls ~16x per halving of the
/// step on average (order 4; steps of 8 ms to 0.5 ms against a contact of ~40 ms, restarted
/// at every contact event), and the finest RK4 agrees to 1e-9 relative.
#[test]
fn adaptive_result_matches_rk4_convergence() {
    let spec = spec(params(SeparationModel::PinStop, 35.0));
    let p = &summary_only(&spec);
    let model = SeparationDynamics::new(&spec.context(), p, &stack()).unwrap();
    let reference =
        separation::simulate(&model, p, &stack(), Integrator::Adaptive(spec.integrator)).unwrap();
    let w_ref = reference.y_end[idx::WP];
    let errors: Vec<f64> = [8e-3, 4e-3, 2e-3, 1e-3, 5e-4]
        .iter()
        .map(|h| {
            let out =
                separation::simulate(&model, p, &stack(), Integrator::Rk4 { step_s: *h }).unwrap();
            (out.y_end[idx::WP] - w_ref).abs()
        })
        .collect();
    // Per-halving ratios scatter (errors of the segments between contact events partly cancel),
    // so the order is taken over the four halvings.
    assert!(errors.windows(2).all(|w| w[1] < w[0]), "{errors:?}");
    let order = (errors[0] / errors[4]).log2() / 4.0;
    assert!(order > 3.5, "mean order {order}, errors {errors:?}");
    assert!(errors[4] / w_ref.abs() < 1e-9, "{errors:?}");
}

/// The end state sits on the trajectory with the ΔV along the axis added: on a flat Earth with
/// constant gravity and no air the stack moves at V0 + g t, so the platform's velocity is that
/// plus its frame velocity (axis e_x = (cos β, sin β), across e_y = (sin β, −cos β)).
#[test]
fn end_state_adds_the_separation_velocity_to_the_trajectory() {
    let mut s = spec(params(SeparationModel::PinStop, 35.0));
    s.environment.shape = EarthShape::Flat;
    s.environment.gravity = Gravity::Constant { g_m_s2: 9.5 };
    let r = sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Separation, Some(&stack()))
        .unwrap();
    let (model, out) = outcome(&s);
    let y = &out.y_end;
    let beta = 80f64.to_radians();
    let t = out.t_end - out.t0;
    let (u0, w0) = (1544.5 * beta.cos(), 1544.5 * beta.sin());
    let u = u0 + y[idx::VXP] * beta.cos() + y[idx::VYP] * beta.sin();
    let w = w0 - 9.5 * t + y[idx::VXP] * beta.sin() - y[idx::VYP] * beta.cos();
    let e = &r.end;
    assert!((e.velocity_m_s - u.hypot(w)).abs() < 1e-9);
    assert!((e.flight_path_angle_rad - w.atan2(u)).abs() < 1e-12);
    assert!((e.pitch_rad - (beta + y[idx::AP])).abs() < 1e-12);
    assert!((e.pitch_rate_rad_s - y[idx::WP]).abs() < 1e-15);
    let b = e.booster.expect("booster state");
    assert!((b.pitch_rate_rad_s - y[idx::WB]).abs() < 1e-15);
    assert!((b.platform_pitch_rad - y[idx::AP]).abs() < 1e-15);
    assert!(b.separation_rate_m_s > 0.0);
    assert!(
        (r.summary.get("kinetic_energy_j").unwrap() - model.bodies.kinetic_energy(y)).abs() < 1e-9
    );
    let keys = [
        "pitch_rate_end_rad_s",
        "booster_pitch_rate_end_rad_s",
        "v_p_m_s",
        "v_b_m_s",
        "relative_velocity_m_s",
        "platform_tilt_end_deg",
        "booster_tilt_end_deg",
        "duration_s",
        "spring_energy_j",
        "kinetic_energy_j",
        "springs_touched",
    ];
    let got: Vec<&str> = r.summary.entries().iter().map(|e| e.key.as_str()).collect();
    assert_eq!(got, keys);
    // The history ends at the end state.
    let last = r.history.last().unwrap();
    assert!((last[0] - e.time_s).abs() < 1e-12);
}

/// A spring released late pushes later: with the far half of the springs delayed by 20 ms
/// (x0 = 0) the hinge side pushes first and the platform rotates; the energy bookkeeping still
/// closes (a late pin that starts with a gap does no work on its way out).
#[test]
fn release_delays_make_torque_and_keep_the_bookkeeping() {
    let mut p = params(SeparationModel::PinStop, 0.0);
    for j in 4..9 {
        p.springs[j].release_delay_s = 0.02;
    }
    let s = spec(p);
    let (model, out) = outcome(&s);
    let y = &out.y_end;
    assert_eq!(out.springs_in_contact_start, 7);
    // Springs 1-4 and 10-12 (y_j < 0 mostly) push first: negative torque.
    assert!(y[idx::WP] < -1e-3, "{}", y[idx::WP]);
    assert!(rel(model.bodies.kinetic_energy(y), out.spring_energy_j) < 1e-9);
}

/// The bundled `scenarios/sara.toml` runs separation → restrainer → coast, each phase starting
/// where the previous ended, with the summary keys of the issue; a per-spring override reaches
/// its spring.
#[test]
fn sara_scenario_runs_separation_restrainer_coast() {
    use sarasim::mission;
    use sarasim::phase::PhaseName;
    use sarasim::scenario::{Override, load_str};
    const SARA: &str = include_str!("../../../scenarios/sara.toml");
    let o = [Override::new("separation.springs[3].force_scale", "0.95").unwrap()];
    let spec = load_str(SARA, "sara.toml", &o).unwrap().spec;
    let springs = &spec.separation().unwrap().springs;
    assert!((springs[3].force_scale - 0.95).abs() < 1e-15);
    assert!((springs[2].force_scale - 1.0).abs() < 1e-15);
    let phases = [
        PhaseName::Separation,
        PhaseName::Restrainer,
        PhaseName::Coast,
    ];
    let m = mission::run(&spec, &phases).unwrap();
    assert_eq!(m.phases.len(), 3);
    for w in m.phases.windows(2) {
        assert!((w[1].history.row(0).unwrap()[0] - w[0].end.time_s).abs() < 1e-9);
    }
    let coast = m.phase(PhaseName::Coast).unwrap();
    for key in [
        "apogee_m",
        "time_to_apogee_s",
        "time_above_100km_s",
        "entry_velocity_m_s",
        "entry_flight_path_deg",
        "g_m_rotation",
        "g_residual_max",
        "time_below_1e-4_g_s",
        "time_below_1e-5_g_s",
    ] {
        assert!(coast.summary.get(key).is_some_and(f64::is_finite), "{key}");
    }
    let apogee = coast.summary.get("apogee_m").unwrap();
    assert!((245e3..255e3).contains(&apogee), "{apogee}");
    assert!((coast.end.altitude_m - 100e3).abs() < 1e-3);
    // The nominal cord is torn through (the paper's 10 N one could not be) and leaves the
    // platform slow enough for G_m < 1e-5 (eq 12) over the coast; no phase warns.
    let r = m.phase(PhaseName::Restrainer).unwrap();
    assert!(r.summary.get("release_time_s").is_some_and(f64::is_finite));
    assert!(coast.summary.get("g_m_rotation").unwrap() < 1e-5);
    assert!(coast.summary.get("time_below_1e-5_g_s").unwrap() > 250.0);
    for p in &m.phases {
        assert!(p.warnings.is_empty(), "{}: {:?}", p.phase, p.warnings);
    }
}

/// The bundled `scenarios/sara-2015.toml` (290 kg, the later design) loads and flies
/// separation → coast to its planned apogee of about 350 km.
#[test]
fn sara_2015_scenario_reaches_its_planned_apogee() {
    use sarasim::mission;
    use sarasim::phase::PhaseName;
    use sarasim::scenario::load_str;
    const SARA_2015: &str = include_str!("../../../scenarios/sara-2015.toml");
    let spec = load_str(SARA_2015, "sara-2015.toml", &[]).unwrap().spec;
    assert!((spec.platform.mass_kg - 290.0).abs() < 1e-12);
    let m = mission::run(&spec, &[PhaseName::Separation, PhaseName::Coast]).unwrap();
    let coast = m.phase(PhaseName::Coast).unwrap();
    let apogee = coast.summary.get("apogee_m").unwrap();
    assert!((345e3..355e3).contains(&apogee), "{apogee}");
    let v = coast.summary.get("entry_velocity_m_s").unwrap();
    assert!((2100.0..2300.0).contains(&v), "{v}");
}

/// Paper model with x0 ≥ 2 x_m: the skew alone opens the joint by x_m, the phase ends at once
/// with nothing pushed, and says why.
#[test]
fn paper_model_with_skew_beyond_twice_the_stroke_ends_at_once() {
    let s = spec(params(SeparationModel::Paper, 55.0));
    let r = sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Separation, Some(&stack()))
        .unwrap();
    assert!(r.summary.get("duration_s").unwrap().abs() < 1e-15);
    assert!(r.summary.get("pitch_rate_end_rad_s").unwrap().abs() < 1e-15);
    assert!(
        r.warnings.iter().any(|w| w.contains("x0 ≥ 2 x_m")),
        "{:?}",
        r.warnings
    );
}

#[test]
fn springs_touched_counts_delayed_springs_that_never_pushed_at_the_start() {
    // Every spring released 3 ms after the start (a campaign's delays): none pushes at the
    // start, all twelve push later (zero offset: they are all compressed alike). The summary
    // reports the twelve, not the count in contact at the start (zero).
    let mut p = params(SeparationModel::PinStop, 0.0);
    assert_eq!(p.springs.len(), 12);
    for spring in p.springs.iter_mut() {
        spring.release_delay_s = 3e-3;
    }
    let spec = spec(p);
    let (model, out) = outcome(&spec);
    assert_eq!(out.springs_in_contact_start, 0);
    assert_eq!(out.springs_touched, 12);
    let summary = separation::summary(&model, &out);
    assert_eq!(summary.get("springs_touched"), Some(12.0));
    assert_eq!(summary.get("springs_in_contact"), None);
}

/// The separation axis stays fixed in inertial space while the platform flies downrange, and
/// the local horizontal under it turns nose-down by Δx / R_E: over a sphere the end pitch above
/// the horizon is the flat-Earth one plus Δx / R_E (the two-body motion about the axis is the
/// same over either Earth; only the trajectory sees the curvature).
#[test]
fn separation_axis_stays_inertial_as_the_horizon_turns() {
    let end = |shape: EarthShape| {
        let mut s = spec(params(SeparationModel::PinStop, 35.0));
        s.environment.shape = shape;
        sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Separation, Some(&stack()))
            .unwrap()
            .end
    };
    let (sphere, flat) = (end(EarthShape::Spherical), end(EarthShape::Flat));
    let turn = sphere.downrange_m / sarasim::gravity::EARTH_RADIUS_M;
    assert!(turn > 1e-6, "the horizon turns {turn} rad");
    let difference = sphere.pitch_rad - flat.pitch_rad;
    assert!(
        (difference - turn).abs() < 1e-3 * turn,
        "pitch over the sphere minus over the flat Earth {difference} vs Δx/R_E {turn}"
    );
}
