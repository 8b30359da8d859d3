//! The separation in three dimensions (pin-stop model under `six_dof`): conservation of
//! momentum, angular momentum about the common CG and energy (= the springs' work) with
//! asymmetric springs, release delays, axis tilts and a skew out of the pitch plane; the
//! skew's azimuth as a rotation of the whole solution; the planar limit; the hand-over.

use crate::common::*;
use sarasim::atmosphere::AtmosphereModel;
use sarasim::dynamics::two_body_3d;
use sarasim::environment::Environment;
use sarasim::history::HistoryMode;
use sarasim::mission::PhaseSpec;
use sarasim::ode;
use sarasim::phase::separation::{
    self, Integrator, N3, Outcome, SeparationDynamics3d, SeparationParams,
};
use sarasim::vehicle::{Booster, Platform};

/// The paper's section 3 bodies (the platform with products of inertia, so that every axis
/// couples), vacuum, tight tolerances, flown six_dof.
fn spec(params: SeparationParams) -> MissionSpec {
    let mut platform = Platform::sara();
    platform.inertia_products_kg_m2 = [1.5, -2.0, 0.8];
    MissionSpec {
        dynamics: DynamicsModel::SixDof,
        site: None,
        environment: Environment {
            atmosphere: AtmosphereModel::Vacuum,
            ..Environment::default()
        },
        platform,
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

fn skewed(offset_mm: f64, azimuth_deg: f64) -> SeparationParams {
    SeparationParams {
        offset_m: offset_mm * 1e-3,
        skew_azimuth_rad: azimuth_deg.to_radians(),
        history: HistoryMode::None,
        ..SeparationParams::default()
    }
}

/// Dispersed springs: force scales, release delays and (when `tilt`) axis tilts, all
/// different.
fn dispersed(offset_mm: f64, azimuth_deg: f64, tilt: bool) -> SeparationParams {
    let mut p = skewed(offset_mm, azimuth_deg);
    for (j, s) in p.springs.iter_mut().enumerate() {
        let x = j as f64;
        s.force_scale = 1.0 + 0.05 * (1.7 * x).sin();
        s.release_delay_s = 1e-3 * (j % 4) as f64;
        if tilt {
            s.tilt_rad = (1.5 + 0.5 * (2.3 * x).cos()).to_radians();
        }
    }
    p
}

fn outcome(spec: &MissionSpec) -> (SeparationDynamics3d<'_>, Outcome<N3>) {
    let p = spec.separation().unwrap();
    let model = SeparationDynamics3d::new(&spec.context(), p, &stack()).unwrap();
    let out =
        separation::simulate(&model, p, &stack(), Integrator::Adaptive(spec.integrator)).unwrap();
    (model, out)
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Momentum, angular momentum about the common CG (both zero at the start: the bodies start
/// at rest in the free-falling frame) and energy: the kinetic energy equals the springs'
/// integrated work, and without tilts also the spring energy released Σ ΔU_j, to 1e-9.
#[test]
fn three_d_separation_conserves_momentum_angular_momentum_and_energy() {
    let light = {
        // the face at the booster's CG, as the planar tests' light-booster case
        let mut s = spec(SeparationParams {
            booster_cg_to_joint_m: Some(0.0),
            ..skewed(35.0, 70.0)
        });
        let b = s.booster.as_mut().unwrap();
        b.pitch_inertia_kg_m2 = 2.0;
        b.roll_inertia_kg_m2 = 1.0;
        s
    };
    for (name, spec, tilted) in [
        ("skew 35 mm at 40°", spec(skewed(35.0, 40.0)), false),
        (
            "dispersed, skew 20 mm at 130°",
            spec(dispersed(20.0, 130.0, false)),
            false,
        ),
        (
            "dispersed and tilted, skew 20 mm at −60°",
            spec(dispersed(20.0, -60.0, true)),
            true,
        ),
        ("tilted, no skew", spec(dispersed(0.0, 0.0, true)), true),
        ("light booster, skew 35 mm at 70°", light, false),
    ] {
        let (model, out) = outcome(&spec);
        let (y0, y) = (&out.y0, &out.y_end);
        let b = &model.bodies;
        assert!(norm(b.momentum(y0)) == 0.0 && norm(b.angular_momentum(y0)) == 0.0);
        let p = two_body_3d::platform(y);
        let p_scale = b.m_p * norm(p.velocity_m_s);
        let dp = norm(b.momentum(y)) / p_scale;
        let h_scale = norm(b.i_p.apply(p.rate_body_rad_s));
        let dh = norm(b.angular_momentum(y)) / h_scale;
        let ke = b.kinetic_energy(y);
        let work = model.work_j(y);
        let de = (ke - work).abs() / work;
        eprintln!(
            "{name}: |P|/(m_p v_p) {dp:.1e}, |H|/|I_p ω_p| {dh:.1e}, |KE − W|/W {de:.1e}, \
             ΣΔU/W − 1 {:.1e}, ω_p {:?} rad/s, contacts {}",
            out.spring_energy_j / work - 1.0,
            p.rate_body_rad_s,
            out.contacts.len()
        );
        assert!(dp < 1e-9, "{name}: momentum {dp:e}");
        assert!(dh < 1e-9, "{name}: angular momentum {dh:e}");
        assert!(de < 1e-9, "{name}: energy {de:e}");
        if !tilted {
            let du = (out.spring_energy_j - work).abs() / work;
            assert!(du < 1e-9, "{name}: ΣΔU vs work {du:e}");
        } else {
            // the tilts roll the platform and the booster the other way
            assert!(p.rate_body_rad_s[0].abs() > 1e-3, "{name}: roll {p:?}");
        }
        if name.starts_with("light") {
            // the fast-turning booster brings the far springs into contact after the start
            let late = out.contacts.iter().filter(|c| c.start_s > out.t0).count();
            assert!(late >= 2, "late touches: {:?}", out.contacts);
        }
    }
}

/// The skew's azimuth turns the whole solution about the separation axis: with 12 equal
/// springs a hinge at 90° is the hinge at 0° turned by 90° (3 springs), so the platform's
/// angular velocity in S, (0, ω, 0) at 0°, is (0, 0, ω) at 90°, and the speeds are equal.
#[test]
fn the_skew_azimuth_rotates_the_separation_about_its_axis() {
    // an axisymmetric platform (no products of inertia), so that the turn is a symmetry
    let symmetric = |p| {
        let mut s = spec(p);
        s.platform.inertia_products_kg_m2 = [0.0; 3];
        s
    };
    let (_, at0) = outcome(&symmetric(skewed(35.0, 0.0)));
    let (_, at90) = outcome(&symmetric(skewed(35.0, 90.0)));
    let (p0, p90) = (
        two_body_3d::platform(&at0.y_end),
        two_body_3d::platform(&at90.y_end),
    );
    let w = p0.rate_rad_s[1];
    assert!(
        w.abs() > 1e-2 && p90.rate_rad_s[2].abs() > 1e-2,
        "{:?}",
        p0.rate_rad_s
    );
    let turned = [p90.rate_rad_s[0], p90.rate_rad_s[2], -p90.rate_rad_s[1]];
    for (a, b) in turned.iter().zip(p0.rate_rad_s) {
        assert!(
            (a - b).abs() < 1e-9 * w.abs(),
            "{turned:?} vs {:?}",
            p0.rate_rad_s
        );
    }
    let dw = turned
        .iter()
        .zip(p0.rate_rad_s)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / w.abs();
    let dv = (p90.velocity_m_s[0] - p0.velocity_m_s[0]).abs() / p0.velocity_m_s[0];
    eprintln!(
        "ω at 90° turned back vs at 0°: {dw:.1e} of |ω|; v_p {dv:.1e}; end times {:.1e} s",
        (at90.t_end - at0.t_end).abs()
    );
    assert!(dv < 1e-9, "{dv:e}");
    assert!((at90.t_end - at0.t_end).abs() < 1e-9, "end times");
}

/// The hand-over: the end state's 3-D part is the platform's attitude in the local-horizontal
/// frame, its body rates (the tilts' roll included) and its crossrange velocity; its planar
/// fields are their pitch-plane projection.
#[test]
fn the_end_state_carries_the_platforms_three_dimensional_motion() {
    let spec = spec(dispersed(20.0, -60.0, true));
    let r = mission::run_phase(&spec, PhaseName::Separation, Some(&stack())).unwrap();
    let m = r
        .end
        .motion_3d
        .expect("a six_dof separation hands over its 3-D part");
    let rate = r.summary.get("roll_rate_end_rad_s").unwrap();
    assert!((m.body_rate_rad_s[0] - rate).abs() < 1e-15 && rate.abs() > 1e-3);
    let cross_v = r.summary.get("crossrange_velocity_end_m_s").unwrap();
    assert!((m.crossrange_velocity_m_s - cross_v).abs() < 1e-15 && cross_v.abs() > 1e-5);
    // the attitude's nose elevation is the planar pitch; its rate about −ĉ the pitch rate
    let q = sarasim::dynamics::rigid_body::Quaternion::from_array(m.attitude_local);
    let rot = q.rotation_matrix();
    let elevation = rot[2][0].atan2(rot[0][0]);
    assert!((elevation - r.end.pitch_rad).abs() < 1e-12);
    let w_local = [
        rot[0][0] * m.body_rate_rad_s[0]
            + rot[0][1] * m.body_rate_rad_s[1]
            + rot[0][2] * m.body_rate_rad_s[2],
        rot[1][0] * m.body_rate_rad_s[0]
            + rot[1][1] * m.body_rate_rad_s[1]
            + rot[1][2] * m.body_rate_rad_s[2],
    ];
    assert!((-w_local[1] - r.end.pitch_rate_rad_s).abs() < 1e-12);
    assert!((q.norm() - 1.0).abs() < 1e-12);
}

/// The bundled scenario's separation, planar and six_dof: in the pitch plane (the skew about
/// spring 1, equal springs, no delay, no tilt) the 3-D bodies fly the planar separation.
#[test]
fn six_dof_separation_in_the_pitch_plane_equals_the_planar_one() {
    for (sets, summary_tol, history_tol) in [
        (
            &[
                "integrator.rtol=1e-13",
                "integrator.atol=1e-13",
                "separation.offset_mm=35",
            ][..],
            1e-9,
            1e-9,
        ),
        // at the scenario's own tolerance (1e-9) the histories agree to it
        (&["separation.offset_mm=35"][..], 1e-6, 1e-7),
    ] {
        let spec = sara(sets).spec;
        let planar = fly(&spec, DynamicsModel::Planar, &[PhaseName::Separation]);
        let six = fly(&spec, DynamicsModel::SixDof, &[PhaseName::Separation]);
        let (p, s) = (&planar[0], &six[0]);
        let mut worst = (0.0f64, String::new());
        for e in p.summary.entries() {
            let b = s.summary.get(&e.key).unwrap();
            // the counts are equal; the rest relative, angles and rates that vanish (the
            // booster's at x0 = 0) against a floor
            let r = relative(e.value, b, 1e-9);
            if r > worst.0 {
                worst = (r, e.key.clone());
            }
        }
        let mut worst_h = (0.0f64, String::new());
        assert_eq!(p.history.len(), s.history.len(), "rows");
        for name in p.history.columns() {
            let (a, b) = (column(&p.history, name), column(&s.history, name));
            let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
            for (x, y) in a.iter().zip(&b) {
                let e = (x - y).abs() / scale;
                if e > worst_h.0 {
                    worst_h = (e, name.to_string());
                }
            }
        }
        // the end states: planar fields equal, and the 3-D part is the planar configuration
        let (ep, es) = (&p.end, &s.end);
        let dend = [
            relative(ep.pitch_rad, es.pitch_rad, 1e-12),
            relative(ep.pitch_rate_rad_s, es.pitch_rate_rad_s, 1e-12),
            relative(ep.velocity_m_s, es.velocity_m_s, 1e-12),
            relative(ep.altitude_m, es.altitude_m, 1e-12),
        ]
        .into_iter()
        .fold(0.0f64, f64::max);
        let m = es.motion_3d.unwrap();
        eprintln!(
            "{sets:?}: summary {:.1e} ({}), history {:.1e} ({}), end state {dend:.1e}, \
             roll/yaw {:?}, crossrange velocity {:.1e}",
            worst.0, worst.1, worst_h.0, worst_h.1, m.body_rate_rad_s, m.crossrange_velocity_m_s
        );
        assert!(
            worst.0 < summary_tol,
            "summary {} differs by {:e}",
            worst.1,
            worst.0
        );
        assert!(
            worst_h.0 < history_tol,
            "column {} differs by {:e}",
            worst_h.1,
            worst_h.0
        );
        assert!(dend < summary_tol, "end state {dend:e}");
        assert!(m.body_rate_rad_s[0].abs() < 1e-12 && m.body_rate_rad_s[2].abs() < 1e-12);
        assert!(m.crossrange_velocity_m_s.abs() < 1e-12);
    }
}

/// The whole bundled mission flies with a 3-D separation (and the restrainer after it in
/// three dimensions, from its 3-D end), and the planar-fallback warning no longer names the
/// pin-stop separation.
#[test]
fn the_bundled_mission_flies_with_a_three_dimensional_separation() {
    let scenario = sara(&[
        "dynamics.model=six_dof",
        "separation.skew_azimuth_deg=30",
        "separation.tilts_deg=[1,0,0,0,0,0,0,0,0,0,0,-1]",
    ]);
    let warning = scenario
        .warnings
        .iter()
        .find(|w| w.key_path.as_deref() == Some("dynamics.model"))
        .map(|w| w.message.clone())
        .unwrap_or_default();
    assert!(
        !warning.contains("separation,") && !warning.starts_with("separation"),
        "{warning}"
    );
    let r = mission::run(
        &scenario.spec,
        &[PhaseName::Separation, PhaseName::Restrainer],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let sep = &r.phases[0];
    assert!(sep.history.column("roll_rate_rad_s").is_some());
    assert!(sep.summary.get("yaw_rate_end_rad_s").unwrap().abs() > 1e-4);
}

/// Without a restrainer between them the six_dof coast starts from the separation's 3-D part:
/// its first row continues the separation's roll and yaw body rates (the tilts' roll).
#[test]
fn the_six_dof_coast_continues_the_separations_three_dimensional_motion() {
    let scenario = sara(&[
        "dynamics.model=six_dof",
        "separation.skew_azimuth_deg=30",
        "separation.tilts_deg=[1,0,0,0,0,0,0,0,0,0,0,-1]",
    ]);
    let spec = &scenario.spec;
    let sep = mission::run_phase(spec, PhaseName::Separation, None).unwrap();
    // the coast from the separation's end (sara.toml's restrainer skipped)
    let coast = mission::run_phase(spec, PhaseName::Coast, Some(&sep.end)).unwrap();
    for (column, key) in [
        ("roll_rate_rad_s", "roll_rate_end_rad_s"),
        ("yaw_rate_rad_s", "yaw_rate_end_rad_s"),
    ] {
        let end = sep.summary.get(key).unwrap();
        let first = column_first(&coast.history, column);
        assert!(end.abs() > 1e-5, "{key} {end}");
        assert!((first - end).abs() < 1e-12, "{column}: {first} vs {end}");
    }
}

fn column_first(h: &History, name: &str) -> f64 {
    column(h, name)[0]
}

/// Run 7 of `sarasim montecarlo scenarios/sara-mc.toml --runs 24 --seed 2026 --phase
/// separation --set dynamics.model=six_dof` (issue #17): its drawn separation and platform
/// values, as `--replay 7` prints them.
const MC_2026_RUN_7: [&str; 28] = [
    "dynamics.model=six_dof",
    "separation.springs[0].force_scale=1.0230247539475237",
    "separation.springs[1].force_scale=0.9967151038427682",
    "separation.springs[2].force_scale=1.005858639925315",
    "separation.springs[3].force_scale=0.9695339525761802",
    "separation.springs[4].force_scale=0.9925459667274659",
    "separation.springs[5].force_scale=1.048811248604628",
    "separation.springs[6].force_scale=0.9937401215629184",
    "separation.springs[7].force_scale=0.9758889853194606",
    "separation.springs[8].force_scale=0.9984704729530283",
    "separation.springs[9].force_scale=1.016380910845187",
    "separation.springs[10].force_scale=1.031590161378239",
    "separation.springs[11].force_scale=1.0150054238504196",
    "separation.springs[0].release_delay_ms=4.465805756672353",
    "separation.springs[1].release_delay_ms=3.35300209667506",
    "separation.springs[2].release_delay_ms=3.3652542998274204",
    "separation.springs[3].release_delay_ms=4.161442043839932",
    "separation.springs[4].release_delay_ms=3.1108167839733225",
    "separation.springs[5].release_delay_ms=2.3096096430789714",
    "separation.springs[6].release_delay_ms=1.4855200419682115",
    "separation.springs[7].release_delay_ms=0.6303122188627657",
    "separation.springs[8].release_delay_ms=2.866866649427515",
    "separation.springs[9].release_delay_ms=2.032685967495522",
    "separation.springs[10].release_delay_ms=5.361453841173945",
    "separation.springs[11].release_delay_ms=1.926187000232063",
    "separation.offset_mm=32.53976900882221",
    "platform.mass_kg=215.50875995577022",
    "platform.pitch_inertia_kg_m2=216.01172454023353",
];

/// Issue #17: the six_dof separation of campaign run 7 ends, and as the planar one does.
/// Every spring was released late (0.6-5.4 ms); the skew puts the pads near the hinge up to
/// R α0²/8 = 66 µm outside the rim of the booster face (as wide as the joint), and a release
/// took them for pads passing beyond the rim: 10 of the 12 springs never pushed (0.04 J of
/// spring work, 0.027 m/s), and the bodies were still within reach after 30 s.
#[test]
fn campaign_run_7_separates_in_three_dimensions_as_in_the_plane() {
    let spec = sara(&MC_2026_RUN_7).spec;
    let six = fly(&spec, DynamicsModel::SixDof, &[PhaseName::Separation]);
    let planar = fly(&spec, DynamicsModel::Planar, &[PhaseName::Separation]);
    let get = |r: &PhaseResult, key: &str| r.summary.get(key).unwrap();
    let (s, p) = (&six[0], &planar[0]);
    let dv = relative(
        get(s, "relative_velocity_m_s"),
        get(p, "relative_velocity_m_s"),
        1e-12,
    );
    let de = relative(get(s, "kinetic_energy_j"), get(s, "spring_energy_j"), 1e-12);
    eprintln!(
        "run 7: v_rel {:.6} m/s six_dof, {:.6} planar ({dv:.1e}), springs touched {} and {}, \
         KE − W {de:.1e} of W, duration {:.4} s",
        get(s, "relative_velocity_m_s"),
        get(p, "relative_velocity_m_s"),
        get(s, "springs_touched"),
        get(p, "springs_touched"),
        get(s, "duration_s"),
    );
    assert!(dv < 1e-3, "relative velocity {dv:e}");
    assert!(de < 1e-6, "KE vs spring work {de:e}");
    assert!((get(s, "springs_touched") - get(p, "springs_touched")).abs() < 0.5);
    assert!(
        s.warnings.iter().all(|w| !w.contains("rim")),
        "{:?}",
        s.warnings
    );
}

/// A release delay common to every spring holds the joint closed a little longer and changes
/// nothing else: the bodies do not move before it, so the separation is the undelayed one
/// shifted in time (in the plane and in three dimensions, with the skew out of the plane).
#[test]
fn a_common_release_delay_only_shifts_the_separation_in_time() {
    for (name, azimuth_deg) in [("skew about spring 1", 0.0), ("skew at 40°", 40.0)] {
        let mut delayed = skewed(35.0, azimuth_deg);
        for s in &mut delayed.springs {
            s.release_delay_s = 2e-3;
        }
        let (undelayed, delayed) = (spec(skewed(35.0, azimuth_deg)), spec(delayed));
        let (model, now) = outcome(&undelayed);
        let (_, later) = outcome(&delayed);
        let (v0, v1) = (
            model.relative_velocity(&now.y_end),
            model.relative_velocity(&later.y_end),
        );
        let (w0, w1) = (
            two_body_3d::platform(&now.y_end).rate_body_rad_s,
            two_body_3d::platform(&later.y_end).rate_body_rad_s,
        );
        let dv = (v1 / v0 - 1.0).abs();
        let dw = norm([w1[0] - w0[0], w1[1] - w0[1], w1[2] - w0[2]]) / norm(w0);
        let dt = (later.t_end - now.t_end - 2e-3).abs();
        eprintln!(
            "{name}: v_rel {v0:.6} → {v1:.6} m/s ({dv:.1e}), ω_p {dw:.1e}, duration {dt:.1e} s, \
             springs touched {} → {}",
            now.springs_touched, later.springs_touched
        );
        assert!(dv < 1e-9, "{name}: v_rel {dv:e}");
        assert!(dw < 1e-9, "{name}: ω_p {dw:e}");
        assert!(dt < 1e-9, "{name}: duration {dt:e}");
        assert_eq!(now.springs_touched, later.springs_touched, "{name}");
        assert_eq!(later.rim_passes, 0, "{name}");
    }
}

/// A small deterministic generator (xorshift64) for the dispersed separations below.
struct Draws(u64);

impl Draws {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }

    /// Normal (mean, sigma) truncated to [lo, hi] by rejection.
    fn truncated(&mut self, mean: f64, sigma: f64, lo: f64, hi: f64) -> f64 {
        loop {
            let x = mean + sigma * self.normal();
            if (lo..=hi).contains(&x) {
                return x;
            }
        }
    }
}

/// 200 separations dispersed as scenarios/sara-mc.toml disperses them (force scales ±5 %
/// uniform, release delays 3 ± 1 ms truncated to 0-8 ms, x0 = 35 ± 5 mm, platform mass
/// ± 2 kg), flown six_dof and planar from sara.toml at its own tolerances: every six_dof one
/// ends; no pad is taken for one beyond the booster face's rim, in either model; the kinetic
/// energy equals the springs' work (integrated, and Σ ΔU_j: no tilts); and the relative
/// velocity is the planar one to 1e-3 (the springs dispersed differently on the two sides
/// of the pitch plane make the 3-D motion differ a little; a spring lost would cost ~4 %).
#[test]
fn dispersed_six_dof_separations_end_and_keep_the_planar_relative_velocity() {
    let base = sara(&[]).spec;
    let start = stack();
    let mut draws = Draws(0x9e37_79b9_7f4a_7c15);
    let (mut dv, mut de, mut du) = (0.0f64, 0.0f64, 0.0f64);
    let mut touched = (usize::MAX, 0);
    for run in 0..200 {
        let mut spec = base.clone();
        spec.platform.mass_kg += 2.0 * draws.normal();
        let mut p = spec.separation().unwrap().clone();
        p.history = HistoryMode::None;
        for s in &mut p.springs {
            s.force_scale = 1.0 + 0.1 * (draws.uniform() - 0.5);
            s.release_delay_s = 1e-3 * draws.truncated(3.0, 1.0, 0.0, 8.0);
        }
        p.offset_m = 1e-3 * draws.truncated(35.0, 5.0, 0.0, 70.0);
        let ctx = spec.context();
        let integrator = Integrator::Adaptive(spec.integrator);
        let model = SeparationDynamics3d::new(&ctx, &p, &start).unwrap();
        let six = separation::simulate(&model, &p, &start, integrator)
            .unwrap_or_else(|e| panic!("run {run}: {e}"));
        let planar_model = separation::SeparationDynamics::new(&ctx, &p, &start).unwrap();
        let planar = separation::simulate(&planar_model, &p, &start, integrator)
            .unwrap_or_else(|e| panic!("run {run} planar: {e}"));
        assert_eq!(six.rim_passes, 0, "run {run}: {:?}", six.contacts);
        assert_eq!(
            planar.rim_passes, 0,
            "run {run} planar: {:?}",
            planar.contacts
        );
        let (v6, vp) = (
            model.relative_velocity(&six.y_end),
            planar_model.relative_velocity(&planar.y_end),
        );
        let work = model.work_j(&six.y_end);
        let ke = model.bodies.kinetic_energy(&six.y_end);
        dv = dv.max((v6 / vp - 1.0).abs());
        de = de.max((ke / work - 1.0).abs());
        du = du.max((six.spring_energy_j / work - 1.0).abs());
        touched = (
            touched.0.min(six.springs_touched),
            touched.1.max(six.springs_touched),
        );
    }
    eprintln!(
        "200 dispersed: v_rel six_dof/planar − 1 ≤ {dv:.1e}, KE/W − 1 ≤ {de:.1e}, \
         ΣΔU/W − 1 ≤ {du:.1e}, springs touched {touched:?}"
    );
    assert!(dv < 1e-3, "relative velocity {dv:e}");
    assert!(de < 1e-7, "kinetic energy vs work {de:e}");
    assert!(du < 1e-7, "ΣΔU vs work {du:e}");
}
