//! Restrainer (RESTR) physics: the paper model against its closed forms, the tether's
//! momentum and energy bookkeeping, release at l_R, and the hand-over from separation.

use sarasim::atmosphere::AtmosphereModel;
use sarasim::dynamics::two_body::idx as body;
use sarasim::environment::Environment;
use sarasim::mission::{MissionSpec, PhaseSpec};
use sarasim::ode;
use sarasim::phase::restrainer::{
    self, RelativeInitial, RestrainerInitial, RestrainerModel, RestrainerParams, idx,
};
use sarasim::phase::separation::SeparationParams;
use sarasim::state::FlightState;
use sarasim::vehicle::{Booster, Platform};

fn spec(params: RestrainerParams) -> MissionSpec {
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
        phases: vec![PhaseSpec::Restrainer(params)],
    }
}

/// The paper's section 4 initial conditions in the one-frame convention (booster values
/// mirrored): ω_p 0.114, ω_b −0.48, v_p 0.3, v_b −0.32, α_p 0.038, α_b −0.018, x_p 12 mm,
/// x_b −13 mm; trajectory 125 km, 1544.5 m/s, 80°.
fn paper_initial() -> RestrainerInitial {
    let gamma = 80f64.to_radians();
    RestrainerInitial {
        trajectory: FlightState {
            altitude_m: 125e3,
            velocity_m_s: 1544.5,
            flight_path_angle_rad: gamma,
            pitch_rad: gamma + 0.038,
            pitch_rate_rad_s: 0.114,
            ..FlightState::default()
        },
        relative: RelativeInitial {
            x_p_m: 0.012,
            x_b_m: -0.013,
            v_p_m_s: 0.3,
            v_b_m_s: -0.32,
            alpha_p_rad: 0.038,
            alpha_b_rad: -0.018,
            omega_p_rad_s: 0.114,
            omega_b_rad_s: -0.48,
            mated_cg_distance_m: None,
        },
    }
}

fn params(model: RestrainerModel) -> RestrainerParams {
    RestrainerParams {
        model,
        initial: Some(paper_initial()),
        ..RestrainerParams::default()
    }
}

fn simulate(spec: &MissionSpec) -> (restrainer::RestrainerDynamics<'_>, restrainer::Outcome) {
    let p = spec.restrainer().unwrap();
    let (model, y0, traj, mated) = restrainer::setup(&spec.context(), p, None).unwrap();
    let out = restrainer::simulate(
        &model,
        p,
        &spec.integrator,
        y0,
        traj.time_s,
        mated,
        spec.platform.experiment_distance_m,
    )
    .unwrap();
    (model, out)
}

/// Paper model (eqs 10-11): constant opposite forces F_R stop the opening after
/// v_rel0 / a_rel with a_rel = F_R (1/m_p + 1/m_b), having torn v_rel0² / (2 a_rel); during
/// it the pendulum J ω̇ = −F_R l_R sin α keeps ½ J ω² − F_R l_R cos α.
#[test]
fn paper_model_matches_constant_force_closed_form_and_pendulum_energy() {
    let s = spec(params(RestrainerModel::Paper));
    let (model, out) = simulate(&s);
    let y = &out.y_end;
    let a = 10.0 * (1.0 / 215.0 + 1.0 / 178.5);
    let v0 = 0.62;
    assert_eq!(out.end_reason, restrainer::EndReason::Stall);
    assert!(((out.t_end - out.t0) - v0 / a).abs() < 1e-9);
    assert!((y[idx::TORN] - v0 * v0 / (2.0 * a)).abs() < 1e-9);
    let energy = |y: &[f64; restrainer::N]| {
        0.5 * model.bodies.j_p * y[body::WP].powi(2) - 10.0 * 10.0 * y[body::AP].cos()
    };
    let e0 = energy(&out.y0);
    assert!((energy(y) - e0).abs() / e0.abs() < 1e-10);
    // The booster turns freely (no torque in the paper's equations).
    assert!((y[body::WB] + 0.48).abs() < 1e-15);
    // Tear work F_R × torn length.
    assert!((out.tear_work_j - 10.0 * y[idx::TORN]).abs() < 1e-9);
}

/// Tether: the cord forces are internal, equal and opposite along AB, so linear and angular
/// momentum are conserved to 1e-9 relative; the kinetic energy lost equals the tearing work plus
/// the elastic energy stored.
#[test]
fn tether_conserves_momentum_and_closes_the_energy_budget() {
    let s = spec(RestrainerParams {
        max_duration_s: 15.0,
        ..params(RestrainerModel::Tether)
    });
    let (model, out) = simulate(&s);
    let (y0, y) = (&out.y0, &out.y_end);
    let (px0, py0) = model.bodies.momentum(y0);
    let (px, py) = model.bodies.momentum(y);
    let p_scale = model.bodies.m_p * 0.3;
    assert!((px - px0).abs() / p_scale < 1e-9 && (py - py0).abs() / p_scale < 1e-9);
    let (l0, l) = (
        model.bodies.angular_momentum(y0),
        model.bodies.angular_momentum(y),
    );
    assert!((l - l0).abs() / l0.abs() < 1e-9, "{l0} {l}");
    let e = model.extension(y);
    let elastic = if e > 0.0 {
        0.5 * model.stiffness_n_m * e * e
    } else {
        0.0
    };
    let lost = model.bodies.kinetic_energy(y0) - model.bodies.kinetic_energy(y);
    assert!(
        (lost - out.tear_work_j - elastic).abs() / lost < 1e-9,
        "lost {lost}, tear {} + elastic {elastic}",
        out.tear_work_j
    );
    // 18.8 J of opening energy cannot tear 10 m at 10 N (100 J): not released.
    assert_eq!(out.end_reason, restrainer::EndReason::MaxDuration);
    assert!(y[idx::TORN] < 10.0);
}

/// A weak, short cord is torn through and released: the torn length ends at l_R, the bodies
/// keep opening, and the platform's rate has changed by the cord's torque only.
#[test]
fn tether_releases_at_the_tear_length() {
    let s = spec(RestrainerParams {
        force_n: 2.0,
        tear_length_m: 2.0,
        ..params(RestrainerModel::Tether)
    });
    let r = sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Restrainer, None).unwrap();
    let torn = r.summary.get("torn_length_m").unwrap();
    assert!((torn - 2.0).abs() < 1e-8, "{torn}");
    let b = r.end.booster.unwrap();
    assert!(b.cg_rate_axial_m_s > 0.0);
    // The paper's section 4 state tilts the platform 2.2° against the booster with only 25 mm
    // between the faces: one rim corner starts 1.8 mm inside; nothing else is warned about.
    assert!(
        r.warnings.iter().all(|w| w.contains("overlap by 1.8")),
        "{:?}",
        r.warnings
    );
    let keys: Vec<&str> = r.summary.entries().iter().map(|e| e.key.as_str()).collect();
    assert_eq!(
        keys,
        [
            "pitch_rate_end_rad_s",
            "min_abs_pitch_rate_rad_s",
            "torn_length_m",
            "duration_s",
            "altitude_end_m",
            "release_time_s",
            "impacts",
            "max_impact_speed_m_s",
            "impact_energy_loss_j",
        ]
    );
    // The altitude comes from the trajectory: it rose from 125 km.
    let h = r.summary.get("altitude_end_m").unwrap();
    let t = r.summary.get("duration_s").unwrap();
    assert!(
        h > 125e3 + 1400.0 * t && h < 125e3 + 1530.0 * t,
        "{h} after {t} s"
    );
}

/// A cord pulling through the platform's CG, with everything aligned, exerts no torque.
#[test]
fn tether_through_the_cg_leaves_the_rate_unchanged() {
    let mut init = paper_initial();
    init.relative.alpha_p_rad = 0.0;
    init.relative.alpha_b_rad = 0.0;
    init.relative.omega_b_rad_s = 0.0;
    init.trajectory.pitch_rad = init.trajectory.flight_path_angle_rad;
    let s = spec(RestrainerParams {
        platform_attachment_m: Some([0.0, 0.0]),
        booster_attachment_m: Some([0.0, 0.0]),
        max_duration_s: 5.0,
        initial: Some(init),
        ..params(RestrainerModel::Tether)
    });
    let (_, out) = simulate(&s);
    // ω_p changes only through the CG line's lateral motion, which stays zero.
    assert!((out.y_end[body::WP] - 0.114).abs() < 1e-12);
    assert!(out.y_end[body::VXP] < 0.3);
}

/// The restrainer starts where the separation ended: same time, trajectory, rates, and the
/// relative state carried by the booster fields.
#[test]
fn restrainer_starts_from_the_separation_end_state() {
    let mut s = spec(RestrainerParams {
        max_duration_s: 2.0,
        ..RestrainerParams::default()
    });
    s.set_phase(PhaseSpec::Separation(SeparationParams {
        offset_m: 0.035,
        ..SeparationParams::default()
    }));
    let stack = FlightState {
        altitude_m: 125e3,
        velocity_m_s: 1544.5,
        flight_path_angle_rad: 80f64.to_radians(),
        pitch_rad: 80f64.to_radians(),
        ..FlightState::default()
    };
    let sep = sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Separation, Some(&stack))
        .unwrap();
    let p = s.restrainer().unwrap();
    let (model, y0, traj, _) = restrainer::setup(&s.context(), p, Some(&sep.end)).unwrap();
    assert!((traj.time_s - sep.end.time_s).abs() < 1e-15);
    assert!((y0[body::WP] - sep.summary.get("pitch_rate_end_rad_s").unwrap()).abs() < 1e-15);
    assert!(
        (y0[body::WB] - sep.summary.get("booster_pitch_rate_end_rad_s").unwrap()).abs() < 1e-15
    );
    let v_rel = y0[body::VXP] - y0[body::VXB];
    assert!((v_rel - sep.summary.get("relative_velocity_m_s").unwrap()).abs() < 1e-12);
    assert!((y0[idx::TH] - sep.end.altitude_m).abs() < 1e-9);
    // The axis direction is recovered: fixed in inertial space, it stands 80° plus the turn
    // of the local horizontal (nose-down by Δx / R_E) above the horizon.
    let turn = sep.end.downrange_m / s.environment.earth_radius_m;
    assert!(turn > 1e-7);
    assert!((model.beta0 - (80f64.to_radians() + turn)).abs() < 1e-12);
    // Default free length: taut at the start.
    assert!(model.extension(&y0).abs() < 1e-15);
    let r = sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Restrainer, Some(&sep.end))
        .unwrap();
    assert!(r.end.time_s > sep.end.time_s);
}

/// The SARA tether from `[restrainer.initial]` (scenarios/sara.toml): at 17.26 s the cord's
/// load passes the tearing force F_R for only ~0.04 s. DOP853 at rtol 1e-9 takes steps of
/// seconds there, so both sign changes of the "tear" event fall inside one step and cancel; the
/// extension-maximum guard must catch it, re-fly the segment with shorter steps and give the
/// converged result (DOPRI5 at rtol 1e-12) whatever the method.
#[test]
fn brief_tearing_excursion_is_not_stepped_over_by_long_steps() {
    use sarasim::mission;
    use sarasim::phase::PhaseName;
    const SARA: &str = include_str!("../../../scenarios/sara.toml");
    let run = |method: &str, tol: f64| {
        let sets: Vec<sarasim::scenario::Override> = [
            format!("integrator.method=\"{method}\""),
            format!("integrator.rtol={tol:e}"),
            format!("integrator.atol={tol:e}"),
        ]
        .iter()
        .map(|s| s.parse().expect("override"))
        .collect();
        let spec = sarasim::scenario::load_str(SARA, "sara.toml", &sets)
            .expect("sara.toml loads")
            .spec;
        let r = mission::run_phase(&spec, PhaseName::Restrainer, None).expect("restrainer runs");
        (
            r.summary.get("pitch_rate_end_rad_s").expect("omega_p_end"),
            r.summary.get("torn_length_m").expect("torn length"),
        )
    };
    let (w_ref, torn_ref) = run("dopri5", 1e-12);
    for method in ["dopri5", "dop853"] {
        let (w, torn) = run(method, 1e-9);
        // without the guard DOP853 gave 0.02015 rad/s (4 % off) and 5e-5 m less tearing
        assert!(
            ((w - w_ref) / w_ref).abs() < 1e-6,
            "{method}: omega_p_end {w} vs {w_ref}"
        );
        assert!(
            (torn - torn_ref).abs() < 1e-8,
            "{method}: torn {torn} vs {torn_ref}"
        );
    }
}

/// The cord's default ends are where a real cord is fixed: A at the centre of the platform's
/// aft face (d_p behind its CG), B at the centre of the booster's front face
/// (`booster.cg_from_front_m` ahead of its CG), so the tension has a lever on both bodies and
/// turns the booster too (with B at the booster's CG, ω_b could never change).
#[test]
fn default_cord_ends_are_on_the_facing_faces_and_torque_both_bodies() {
    let s = spec(RestrainerParams {
        max_duration_s: 5.0,
        ..params(RestrainerModel::Tether)
    });
    let p = s.restrainer().unwrap();
    let (model, _, _, mated) = restrainer::setup(&s.context(), p, None).unwrap();
    assert_eq!(model.attach_p, (-0.875, 0.0));
    assert_eq!(model.attach_b, (0.825, 0.0));
    // Mated: the platform's base on the booster's face.
    assert!((mated - (0.875 + 0.825)).abs() < 1e-15);
    let (model, out) = simulate(&s);
    assert!((out.y_end[body::WB] - out.y0[body::WB]).abs() > 1e-2);
    // The paper's state starts a rim corner 1.8 mm inside; the overlap never deepens.
    let start = model.contact.min_depth(&out.y0);
    assert!(start > -2e-3 && out.min_depth_m > start - 1e-6);
}

/// The restrainer's axis is fixed in inertial space like the separation's: over a sphere the
/// platform's end pitch above the turning horizon is the flat-Earth one plus Δx / R_E.
#[test]
fn restrainer_axis_stays_inertial_as_the_horizon_turns() {
    let end = |shape: sarasim::gravity::EarthShape| {
        let mut s = spec(params(RestrainerModel::Tether));
        s.environment.shape = shape;
        sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Restrainer, None)
            .unwrap()
            .end
    };
    let sphere = end(sarasim::gravity::EarthShape::Spherical);
    let flat = end(sarasim::gravity::EarthShape::Flat);
    let turn = sphere.downrange_m / sarasim::gravity::EARTH_RADIUS_M;
    assert!(turn > 1e-5, "the horizon turns {turn} rad");
    let difference = sphere.pitch_rad - flat.pitch_rad;
    assert!(
        (difference - turn).abs() < 1e-3 * turn,
        "pitch over the sphere minus over the flat Earth {difference} vs Δx/R_E {turn}"
    );
}
