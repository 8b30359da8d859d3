//! Contact between the platform and the booster (the restrainer's tether model): the impact
//! law against the conservation laws and the classical plastic-impact loss, and no flight that
//! passes one body through the other.

use sarasim::atmosphere::AtmosphereModel;
use sarasim::dynamics::two_body::{TwoBodies, idx as body};
use sarasim::environment::Environment;
use sarasim::mission::{MissionSpec, PhaseSpec};
use sarasim::ode;
use sarasim::phase::contact::{CORNER_INSET_M, Contact, Outline};
use sarasim::phase::restrainer::{
    self, RelativeInitial, RestrainerInitial, RestrainerModel, RestrainerParams,
};
use sarasim::state::FlightState;
use sarasim::vehicle::{Booster, Platform};

const M_P: f64 = 215.0;
const M_B: f64 = 178.5;
const J_P: f64 = 225.0;
const J_B: f64 = 51.75;

fn bodies() -> TwoBodies {
    TwoBodies {
        m_p: M_P,
        m_b: M_B,
        j_p: J_P,
        j_b: J_B,
    }
}

fn contact(e: f64) -> Contact {
    Contact {
        bodies: bodies(),
        platform: Outline {
            fore_m: 0.875,
            aft_m: 0.875,
            radius_m: 0.5,
        },
        booster: Outline {
            fore_m: 0.825,
            aft_m: 0.825,
            radius_m: 0.5,
        },
        restitution: e,
    }
}

/// A state with the platform's aft-lower contact corner (−d_p, −(R − inset)) touching the
/// middle of the booster's front face, 0.4 m below its axis: the platform tilted by `tilt`,
/// the booster aligned, approaching at `v_close` with rates `w_p`, `w_b`.
fn corner_touching(tilt: f64, v_close: f64, w_p: f64, w_b: f64) -> [f64; 16] {
    let mut y = [0.0; 16];
    // Booster CG at the origin, face at x = 0.825; the platform's corner at (0.825, −0.4).
    let r = 0.5 - CORNER_INSET_M;
    let (s, c) = tilt.sin_cos();
    let (cx, cy) = (-0.875 * c + -r * s, 0.875 * s + -r * c);
    y[body::XP] = 0.825 - cx;
    y[body::YP] = -0.4 - cy;
    y[body::AP] = tilt;
    y[body::VXP] = -v_close * M_B / (M_P + M_B);
    y[body::VXB] = v_close * M_P / (M_P + M_B);
    y[body::VYP] = 0.013;
    y[body::WP] = w_p;
    y[body::WB] = w_b;
    y
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

/// Newton's impulse P n at the contact conserves linear and angular momentum for any e, keeps
/// the kinetic energy for e = 1 and loses ½ m_eff (1 − e²) v_n² otherwise; the normal
/// relative velocity of the contact points (from the finite difference of their gap) is
/// reversed to −e v_n.
#[test]
fn impact_conserves_momentum_and_loses_energy_per_restitution() {
    let tb = bodies();
    for e in [0.0, 0.3, 0.5, 1.0] {
        let c = contact(e);
        let y0 = corner_touching(0.02, 0.2, -0.05, 0.3);
        // Exactly one pair (the platform's aft-lower corner, index 3) touches.
        let touching: Vec<_> = (0..8).filter(|k| c.depth(*k, &y0).abs() < 1e-12).collect();
        assert_eq!(touching, [3]);
        let (vn, m_eff) = c.normal_velocity(3, &y0);
        assert!(vn < -0.01, "{vn}");
        let mut y = y0;
        let impacts = c.resolve(&mut y);
        assert_eq!(impacts.len(), 1);
        let (p0, p1) = (tb.momentum(&y0), tb.momentum(&y));
        assert!((p0.0 - p1.0).abs() < 1e-12 && (p0.1 - p1.1).abs() < 1e-12);
        assert!((tb.angular_momentum(&y0) - tb.angular_momentum(&y)).abs() < 1e-12);
        let loss = tb.kinetic_energy(&y0) - tb.kinetic_energy(&y);
        let expected = 0.5 * m_eff * (1.0 - e * e) * vn * vn;
        if e > 0.999 {
            assert!(loss.abs() < 1e-9 * tb.kinetic_energy(&y0), "{loss}");
        } else {
            assert!(rel(loss, expected) < 1e-9, "e {e}: {loss} vs {expected}");
        }
        assert!((impacts[0].energy_loss_j - expected).abs() < 1e-12);
        // The gap rate after the impact, by a central difference of the rigid motion.
        let h = 1e-6;
        let moved = |y: &[f64; 16], dt: f64| {
            let mut z = *y;
            for (x, v) in [
                (body::XP, body::VXP),
                (body::YP, body::VYP),
                (body::AP, body::WP),
                (body::XB, body::VXB),
                (body::YB, body::VYB),
                (body::AB, body::WB),
            ] {
                z[x] += y[v] * dt;
            }
            z
        };
        let rate = (c.depth(3, &moved(&y, h)) - c.depth(3, &moved(&y, -h))) / (2.0 * h);
        assert!(
            (rate + e * vn).abs() < 1e-6,
            "e {e}: rate {rate}, −e v_n {}",
            -e * vn
        );
    }
}

/// A head-on impact of the two aligned faces touches at both rim corners at once; they are
/// resolved one after the other (sequential impulses), which keeps momentum and angular
/// momentum, keeps the energy for e = 1 and, for e = 0, loses exactly the sum of the impulses'
/// ½ m_eff v_n², no more than the relative kinetic energy ½ μ v², μ = m_p m_b/(m_p + m_b),
/// and leaves no corner approaching.
#[test]
fn head_on_impact_resolves_both_corners_and_keeps_the_conservation_laws() {
    let tb = bodies();
    let mu = M_P * M_B / (M_P + M_B);
    for e in [0.0, 1.0] {
        let c = contact(e);
        let mut y = [0.0; 16];
        y[body::XP] = 0.825 + 0.875;
        let v = 0.3;
        y[body::VXP] = -v * M_B / (M_P + M_B);
        y[body::VXB] = v * M_P / (M_P + M_B);
        let y0 = y;
        let impacts = c.resolve(&mut y);
        assert!(impacts.len() >= 2, "{impacts:?}");
        let loss = tb.kinetic_energy(&y0) - tb.kinetic_energy(&y);
        let booked: f64 = impacts.iter().map(|i| i.energy_loss_j).sum();
        assert!(
            (loss - booked).abs() < 1e-9 * tb.kinetic_energy(&y0),
            "{loss} vs {booked}"
        );
        if e == 0.0 {
            assert!(
                loss > 0.5 * 0.5 * mu * v * v && loss <= 0.5 * mu * v * v + 1e-12,
                "{loss}"
            );
        } else {
            assert!(loss.abs() < 1e-9 * tb.kinetic_energy(&y0), "{loss}");
        }
        for k in 0..8 {
            if c.depth(k, &y) <= 1e-9 {
                assert!(c.normal_velocity(k, &y).0 > -1e-12, "pair {k}");
            }
        }
        let (p0, p1) = (tb.momentum(&y0), tb.momentum(&y));
        assert!((p0.0 - p1.0).abs() < 1e-12 && (p0.1 - p1.1).abs() < 1e-12);
        assert!((tb.angular_momentum(&y0) - tb.angular_momentum(&y)).abs() < 1e-12);
    }
}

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
            rtol: 1e-11,
            atol: 1e-12,
            ..ode::Options::default()
        },
        aero: None,
        phases: vec![PhaseSpec::Restrainer(params)],
    }
}

/// The bodies `gap_mm` apart, closing at `v_close`, with the given attitudes and rates; the
/// cord long enough never to pull.
fn closing(
    gap_mm: f64,
    v_close: f64,
    a_p: f64,
    a_b: f64,
    w_p: f64,
    w_b: f64,
    e: f64,
) -> RestrainerParams {
    RestrainerParams {
        model: RestrainerModel::Tether,
        free_length_m: Some(100.0),
        restitution: e,
        max_duration_s: 100.0,
        output_interval_s: 2e-3,
        initial: Some(RestrainerInitial {
            trajectory: FlightState {
                altitude_m: 300e3,
                velocity_m_s: 1000.0,
                flight_path_angle_rad: 1.0,
                pitch_rad: 1.0 + a_p,
                pitch_rate_rad_s: w_p,
                ..FlightState::default()
            },
            relative: RelativeInitial {
                x_p_m: gap_mm * 1e-3,
                x_b_m: 0.0,
                v_p_m_s: -v_close * M_B / (M_P + M_B),
                v_b_m_s: v_close * M_P / (M_P + M_B),
                alpha_p_rad: a_p,
                alpha_b_rad: a_b,
                omega_p_rad_s: w_p,
                omega_b_rad_s: w_b,
                mated_cg_distance_m: None,
            },
        }),
        ..RestrainerParams::default()
    }
}

/// Over a sweep of approach speeds, skews, rates and restitutions (e > 0: a plastic impact can
/// leave the bodies resting on each other, which the model does not cover) the bodies close,
/// collide and part: no corner goes more than 1e-6 m into the other body (sampled every 2 ms and
/// at every event), linear and angular momentum are those of the start to 1e-9, and the
/// kinetic energy lost equals the impacts' ½ m_eff (1 − e²) v_n² to 1e-9 (none for e = 1).
/// After 100 s (the cord, 100 m long, never pulls) the bodies are out of reach. A contact the
/// model cannot resolve must end the phase with an error that gives the state.
#[test]
fn colliding_bodies_never_interpenetrate_and_keep_the_conservation_laws() {
    let mut collided = 0;
    let mut unresolved = Vec::new();
    for &e in &[0.2, 0.5, 1.0] {
        for &(gap_mm, v) in &[(20.0, 0.05), (80.0, 0.3)] {
            for &(a_p, a_b) in &[(0.0f64, 0.0f64), (0.03, -0.01), (-0.06, 0.04), (0.2, 0.5)] {
                for &(w_p, w_b) in &[(0.0, 0.0), (0.08, -0.4), (-0.11, 0.48)] {
                    // the tilted faces start apart at their rims too
                    let gap_mm = gap_mm + 550.0 * (a_p.abs() + a_b.abs());
                    let s = spec(closing(gap_mm, v, a_p, a_b, w_p, w_b, e));
                    let p = s.restrainer().unwrap();
                    let (model, y0, traj, mated) =
                        restrainer::setup(&s.context(), p, None).unwrap();
                    let case = format!("e {e}, gap {gap_mm}, v {v}, α {a_p} {a_b}, ω {w_p} {w_b}");
                    let out = match restrainer::simulate(
                        &model,
                        p,
                        &s.integrator,
                        y0,
                        traj.time_s,
                        mated,
                        0.4,
                    ) {
                        Ok(out) => out,
                        Err(err) => {
                            // the documented limit of the corner model: a contact it cannot
                            // resolve stops the phase with the state, never flies through
                            let text = err.to_string();
                            assert!(
                                text.contains("could not resolve") && text.contains("state"),
                                "{case}: {text}"
                            );
                            unresolved.push(case);
                            continue;
                        }
                    };
                    assert!(out.min_depth_m > -1e-6, "{case}: {}", out.min_depth_m);
                    assert!(!out.impacts.is_empty(), "{case}: no impact");
                    collided += 1;
                    assert!(model.contact.out_of_reach(&out.y_end), "{case}");
                    let (b0, b1) = (
                        model.bodies.momentum(&out.y0),
                        model.bodies.momentum(&out.y_end),
                    );
                    let scale = M_P * v;
                    assert!((b0.0 - b1.0).abs() < 1e-9 * scale, "{case}");
                    assert!((b0.1 - b1.1).abs() < 1e-9 * scale, "{case}");
                    let (l0, l1) = (
                        model.bodies.angular_momentum(&out.y0),
                        model.bodies.angular_momentum(&out.y_end),
                    );
                    assert!((l0 - l1).abs() < 1e-9 * (scale * 2.0 + l0.abs()), "{case}");
                    let (k0, k1) = (
                        model.bodies.kinetic_energy(&out.y0),
                        model.bodies.kinetic_energy(&out.y_end),
                    );
                    let lost: f64 = out.impacts.iter().map(|i| i.energy_loss_j).sum();
                    assert!(
                        ((k0 - k1) - lost).abs() < 1e-9 * k0,
                        "{case}: {} vs {lost}",
                        k0 - k1
                    );
                    if e > 0.999 {
                        assert!((k0 - k1).abs() < 1e-9 * k0, "{case}");
                    }
                }
            }
        }
    }
    // One configuration, the most extreme of the sweep (29 deg between the axes, the bodies
    // turning at 0.59 rad/s relative to each other, the most plastic impact), meets a corner
    // contact the model cannot resolve after 6.8 s of repeated impacts; docs/models.md
    // ("Contact between the bodies") states the limit.
    assert_eq!(
        unresolved,
        ["e 0.2, gap 405, v 0.05, α 0.2 0.5, ω -0.11 0.48"],
        "unresolved contacts"
    );
    assert_eq!(collided, 71);
}

/// Bodies that start overlapping (a start state that does not fit the outlines, like the
/// paper's section 4 list) are warned about, and the overlap may open but never deepen.
#[test]
fn overlapping_start_is_warned_and_never_deepens() {
    let s = spec(closing(-10.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.5));
    let r = sarasim::mission::run_phase(&s, sarasim::phase::PhaseName::Restrainer, None).unwrap();
    assert!(
        r.warnings.iter().any(|w| w.contains("overlap by")),
        "{:?}",
        r.warnings
    );
    let p = s.restrainer().unwrap();
    let (model, y0, traj, mated) = restrainer::setup(&s.context(), p, None).unwrap();
    let start = model.contact.min_depth(&y0);
    assert!(start < -1e-4, "{start}");
    let out = restrainer::simulate(&model, p, &s.integrator, y0, traj.time_s, mated, 0.4).unwrap();
    assert!(
        out.min_depth_m > start - 1e-6,
        "{} vs {start}",
        out.min_depth_m
    );
}
