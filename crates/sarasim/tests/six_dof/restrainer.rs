//! The restrainer in three dimensions (tether under `six_dof`): conservation of momentum,
//! angular momentum about the common CG and energy (= the cord's work) from an out-of-plane
//! start with off-axis attachment points; the planar limit of the bundled mission; the roll
//! and crossrange carried through to the coast.

use crate::common::*;
use sarasim::dynamics::two_body_3d;
use sarasim::phase::restrainer::{self, RestrainerParams};

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The bundled scenario under `model`, tight tolerances, with `sets`.
fn tight_with(model: &str, sets: &[&str]) -> Scenario {
    let mut all = vec![model, "integrator.rtol=1e-13", "integrator.atol=1e-13"];
    all.extend_from_slice(sets);
    sara(&all)
}

/// The bundled scenario under six_dof, tight tolerances, with `sets`.
fn tight(sets: &[&str]) -> Scenario {
    tight_with("dynamics.model=six_dof", sets)
}

/// A separation skewed out of the pitch plane with tilted springs: rates on every axis.
const OUT_OF_PLANE: [&str; 2] = [
    "separation.skew_azimuth_deg=40",
    "separation.tilts_deg=[2,0,0,-1,0,0,1.5,0,0,0,0,-2]",
];

/// From the 3-D separation's end, with A and B off the axes (so the cord's moments have
/// every component) and spin added to both bodies (so that the angular momentum about the
/// common CG is not zero, as the separation's from rest is): momentum, angular momentum and
/// kinetic energy − cord work stay at their start values to 1e-9 over the 23 s of tearing.
#[test]
fn three_d_restrainer_conserves_momentum_angular_momentum_and_energy() {
    let scenario = tight(&OUT_OF_PLANE);
    let spec = &scenario.spec;
    let sep = mission::run_phase(spec, PhaseName::Separation, None).unwrap();
    let base = spec.restrainer().unwrap();
    for (name, params) in [
        ("joint centres", base.clone()),
        (
            "off-axis attachments",
            RestrainerParams {
                platform_attachment_m: Some([-0.45, 0.12]),
                booster_attachment_m: Some([0.35, -0.08]),
                ..base.clone()
            },
        ),
    ] {
        let ctx = spec.context();
        let (model, mut y0, traj, _) = restrainer::setup_3d(&ctx, &params, Some(&sep.end)).unwrap();
        y0[two_body_3d::idx::WB] += 0.3;
        y0[two_body_3d::idx::WP + 2] += 0.05;
        let out = restrainer::simulate_3d(&model, &params, &spec.integrator, y0, traj.time_s, 0.1)
            .unwrap();
        let (y0, y) = (&out.y0, &out.y_end);
        let b = &model.bodies;
        assert!(model.torn_length_m(y) > 9.99, "{name}: torn through");
        // the start has rates on every axis (the out-of-plane separation)
        let w0 = two_body_3d::platform(y0).rate_body_rad_s;
        assert!(w0[0].abs() > 1e-4 && w0[2].abs() > 1e-4, "{name}: {w0:?}");
        let (p0, p1) = (b.momentum(y0), b.momentum(y));
        let p_scale = b.m_p * norm(two_body_3d::booster(y0).velocity_m_s);
        let dp = norm([p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]]) / p_scale;
        let (h0, h1) = (b.angular_momentum(y0), b.angular_momentum(y));
        let dh = norm([h1[0] - h0[0], h1[1] - h0[1], h1[2] - h0[2]]) / norm(h0);
        let (k0, k1) = (b.kinetic_energy(y0), b.kinetic_energy(y));
        let work = model.work_j(y);
        let de = (k1 - k0 - work).abs() / k0;
        println!("{name}: |ΔP|/P {dp:.2e}, |ΔH|/|H| {dh:.2e}, |ΔK − W|/K {de:.2e}, W {work} J");
        assert!(dp < 1e-9, "{name}: momentum {dp:e}");
        assert!(dh < 1e-9, "{name}: angular momentum {dh:e}");
        assert!(de < 1e-9, "{name}: energy {de:e}");
        // the cord took energy out: about F_R l_R torn at 1.5 N over 10 m
        assert!((work + 15.0).abs() < 0.1, "{name}: W = {work}");
    }
}

/// In the pitch plane (the bundled separation, skew about spring 1, no tilts) the 3-D
/// restrainer flies the planar one: summary values to 1e-9 relative at rtol 1e-13 (6e-10
/// measured; 1.1e-9 at 1e-12: the integrators' error, the rates relative to at least
/// 1e-3 rad/s), the history columns on the common rows to 1e-8 of their largest magnitude
/// (the tension's scale k · 1 mm).
#[test]
fn in_the_pitch_plane_the_three_d_restrainer_is_the_planar_one() {
    let phases = [PhaseName::Separation, PhaseName::Restrainer];
    let six = mission::run(&tight(&[]).spec, &phases).unwrap();
    let planar = mission::run(&tight_with("dynamics.model=planar", &[]).spec, &phases).unwrap();
    let (a, b) = (&planar.phases[1], &six.phases[1]);
    let mut worst = (0.0f64, String::new());
    for e in a.summary.entries() {
        let Some(v) = b.summary.get(&e.key) else {
            // the planar contact's impact counts: none in 3-D, none here
            assert!(
                e.key.contains("impact") && e.value.abs() < 1e-300,
                "{}",
                e.key
            );
            continue;
        };
        let floor = if e.key.contains("rate") { 1e-3 } else { 1e-12 };
        let r = relative(e.value, v, floor);
        if r > worst.0 {
            worst = (r, e.key.clone());
        }
    }
    println!("summary: worst {:.2e} ({})", worst.0, worst.1);
    assert!(worst.0 < 1e-9, "{worst:?}");
    let (ta, tb) = (column(&a.history, "t_s"), column(&b.history, "t_s"));
    let mut matched = 0;
    let mut worst_h = (0.0f64, String::new());
    for name in a.history.columns() {
        let (ca, cb) = (column(&a.history, name), column(&b.history, name));
        let scale = ca.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
        let mut j = 0;
        for (i, t) in ta.iter().enumerate() {
            while j < tb.len() && tb[j] < t - 1e-9 {
                j += 1;
            }
            if j < tb.len() && (tb[j] - t).abs() < 1e-9 {
                matched += 1;
                // the elastic tension is k e: its error the extension's (the positions', ~1e-11
                // m at this tolerance) times k = 5000 N/m, on the scale of k · 1 mm
                let scale = if name == "tension_n" { 5.0 } else { scale };
                let d = (ca[i] - cb[j]).abs() / scale;
                if d > worst_h.0 {
                    worst_h = (d, name.to_string());
                }
            }
        }
    }
    println!(
        "history: worst {:.2e} ({}), {matched} values",
        worst_h.0, worst_h.1
    );
    assert!(matched > 200 * 17, "{matched} common values");
    assert!(worst_h.0 < 1e-8, "{worst_h:?}");
    let m = b.end.motion_3d.expect("a 3-D end");
    assert!(m.body_rate_rad_s[0].abs() < 1e-12 && m.body_rate_rad_s[2].abs() < 1e-12);
}

/// Out of the pitch plane the separation's roll, yaw and crossrange motion go through the
/// restrainer into the six_dof coast: the coast's first row continues the restrainer's end.
#[test]
fn the_roll_and_crossrange_carry_through_the_restrainer_to_the_coast() {
    let scenario = tight(&OUT_OF_PLANE);
    let spec = &scenario.spec;
    let r = mission::run(
        spec,
        &[
            PhaseName::Separation,
            PhaseName::Restrainer,
            PhaseName::Coast,
        ],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let (restr, coast) = (&r.phases[1], &r.phases[2]);
    for (column_name, key) in [
        ("roll_rate_rad_s", "roll_rate_end_rad_s"),
        ("yaw_rate_rad_s", "yaw_rate_end_rad_s"),
        ("pitch_rate_rad_s", "pitch_rate_end_rad_s"),
    ] {
        let end = restr.summary.get(key).unwrap();
        let first = column(&coast.history, column_name)[0];
        assert!(end.abs() > 1e-5, "{key} {end}");
        assert!(
            (first - end).abs() < 1e-12,
            "{column_name}: {first} vs {end}"
        );
    }
    let v_c = restr.summary.get("crossrange_velocity_end_m_s").unwrap();
    assert!(v_c.abs() > 1e-6, "crossrange velocity {v_c}");
    let end = restr.end.crossrange_m;
    assert!(end.abs() > 1e-6, "crossrange {end}");
    let first = column(&coast.history, "crossrange_m")[0];
    println!("crossrange {end} m, velocity {v_c} m/s; the coast's first row {first} m");
    assert!((first - end).abs() < 1e-9, "{first} vs {end}");
    let m = restr.end.motion_3d.expect("a 3-D end");
    assert!((m.crossrange_velocity_m_s - v_c).abs() < 1e-15);
}
