//! Analytic checks of the phases flown in three dimensions (`[dynamics] model = "six_dof"`):
//! the separation, the restrainer and the coast against the conservation laws and against the
//! planar model in the pitch plane (docs/validation.md, "Separation in three dimensions",
//! "Restrainer in three dimensions", "The coast in three dimensions"). The headline cases of
//! `tests/six_dof/`, re-run live at the tolerances those tests state.

use super::{Check, Kind, row};
use crate::atmosphere::AtmosphereModel;
use crate::dynamics::DynamicsModel;
use crate::dynamics::rigid_body::{RigidBodyModel, platform_inertia};
use crate::dynamics::two_body_3d;
use crate::dynamics::{FlightDynamics, rigid_body};
use crate::environment::Environment;
use crate::history::{History, HistoryMode};
use crate::mission::{self, MissionSpec, PhaseSpec};
use crate::ode;
use crate::phase::restrainer::{self, RestrainerParams};
use crate::phase::separation::{self, Integrator, SeparationDynamics3d, SeparationParams};
use crate::phase::{PhaseName, PhaseResult};
use crate::scenario::{self, Override};
use crate::state::FlightState;
use crate::vehicle::{Booster, Platform};

const SEPARATION: &str = "Separation in three dimensions";
const RESTRAINER: &str = "Restrainer in three dimensions";
const COAST: &str = "The coast in three dimensions";

const SARA: &str = include_str!("../../../../scenarios/sara.toml");

/// The separation out of the pitch plane of the restrainer checks: the skew at 40°, springs
/// 1, 4, 7 and 12 tilted.
const OUT_OF_PLANE: [(&str, &str); 2] = [
    ("separation.skew_azimuth_deg", "40"),
    (
        "separation.tilts_deg",
        "[2, 0, 0, -1, 0, 0, 1.5, 0, 0, 0, 0, -2]",
    ),
];

/// One check: its id, section, claim, reference and computation.
type Check3d = (
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    fn() -> Result<Measured, String>,
);

/// What a check measured: its value as text, the error and the tolerance (text and number).
struct Measured {
    value: String,
    tolerance: &'static str,
    error: f64,
    tolerance_value: f64,
}

pub(super) fn checks(out: &mut Vec<Check>) {
    let rows: [Check3d; 6] = [
        (
            "separation3d.conservation",
            SEPARATION,
            "3-D separation (paper's bodies, products of inertia, vacuum, rtol 1e-12): skew 20 mm at 130° with force scales 1 ± 5 % and delays 0-3 ms; the same at −60° with 1-2° tilts: momentum, angular momentum about the common CG, kinetic energy",
            "zero momentum and angular momentum (they start zero); kinetic energy = the springs' work",
            separation_conservation,
        ),
        (
            "separation3d.planar_limit",
            SEPARATION,
            "3-D separation in the pitch plane (sara.toml, x0 = 35 mm, rtol 1e-13): every summary value",
            "the planar separation",
            separation_planar_limit,
        ),
        (
            "restrainer3d.conservation",
            RESTRAINER,
            "3-D tether from the out-of-plane separation (skew at 40°, four springs tilted), attachments off the axes, roll and yaw added, rtol 1e-13, torn through: momentum, angular momentum, KE − cord work",
            "their start values",
            restrainer_conservation,
        ),
        (
            "restrainer3d.planar_limit",
            RESTRAINER,
            "3-D separation and tether in the pitch plane (sara.toml, rtol 1e-13): every restrainer summary value (rates relative to at least 1e-3 rad/s)",
            "the planar separation and tether",
            restrainer_planar_limit,
        ),
        (
            "coast3d.torque_free",
            COAST,
            "six_dof coast with drag (sara.toml's [coast.initial], ω_B = (0.8, 0.05, −0.03) rad/s, rtol 1e-13): |H|, ½ ωᵀIω and the phase of (q, r) over the whole coast",
            "constant |H| and energy; atan2(r, q) turning at λ = (I_a − I_t) p/I_t; the drag has no moment",
            coast_torque_free,
        ),
        (
            "coast3d.planar_limit",
            COAST,
            "six_dof coast in the pitch plane in vacuum (sara.toml's [coast.initial], rtol 1e-13): every summary value",
            "the planar coast",
            coast_planar_limit,
        ),
    ];
    for (id, section, claim, reference, check) in rows {
        out.push(match check() {
            Ok(m) => row::analytic(
                id,
                section,
                claim,
                reference,
                m.value,
                m.tolerance,
                m.error,
                m.tolerance_value,
            ),
            Err(e) => row::error(id, Kind::Analytic, section, claim, reference, e),
        });
    }
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn diff(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// The largest of `errors`, NaN if any is (so that a NaN fails its row).
fn worst_of(errors: &[f64]) -> f64 {
    errors
        .iter()
        .fold(0.0, |m: f64, &e| if e > m || e.is_nan() { e } else { m })
}

/// |a − b| / max(|a|, |b|, floor).
fn relative(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(floor)
}

/// sara.toml with `sets` (key, TOML value) applied.
pub(super) fn sara(sets: &[(&str, &str)]) -> Result<MissionSpec, String> {
    let overrides = sets
        .iter()
        .map(|(k, v)| Override::new(k, v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    scenario::load_str(SARA, "scenarios/sara.toml", &overrides)
        .map(|s| s.spec)
        .map_err(|e| e.to_string())
}

/// sara.toml under `model` at rtol = atol = 1e-13, with `sets`.
fn sara_tight(model: &str, sets: &[(&str, &str)]) -> Result<MissionSpec, String> {
    let mut all = vec![
        ("dynamics.model", model),
        ("integrator.rtol", "1e-13"),
        ("integrator.atol", "1e-13"),
    ];
    all.extend_from_slice(sets);
    sara(&all)
}

/// The largest relative difference of two summaries over the keys of `a` (a key missing
/// from `b` is an error unless `skip` accepts it), with the floor `floor(key)`.
fn worst_summary(
    a: &PhaseResult,
    b: &PhaseResult,
    floor: impl Fn(&str) -> f64,
    skip: impl Fn(&str, f64) -> bool,
) -> Result<(f64, String), String> {
    let mut worst = (0.0f64, String::new());
    for e in a.summary.entries() {
        let Some(v) = b.summary.get(&e.key) else {
            if skip(&e.key, e.value) {
                continue;
            }
            return Err(format!("six_dof summary has no {}", e.key));
        };
        let r = relative(e.value, v, floor(&e.key));
        if r > worst.0 || r.is_nan() {
            worst = (r, e.key.clone());
        }
    }
    Ok(worst)
}

/// The paper's bodies (the platform with products of inertia (1.5, −2.0, 0.8) kg m², so that
/// every axis couples) in vacuum from the SARA stack state, flown six_dof at rtol 1e-12.
fn separation_spec(params: SeparationParams) -> MissionSpec {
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

/// Springs with force scales 1 + 5 % sin(1.7 j), delays 0-3 ms and (with `tilt`) axis tilts
/// of 1-2°, the skew `offset_mm` about the azimuth `azimuth_deg`.
fn dispersed(offset_mm: f64, azimuth_deg: f64, tilt: bool) -> SeparationParams {
    let mut p = SeparationParams {
        offset_m: offset_mm * 1e-3,
        skew_azimuth_rad: azimuth_deg.to_radians(),
        history: HistoryMode::None,
        ..SeparationParams::default()
    };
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

fn separation_conservation() -> Result<Measured, String> {
    let stack = FlightState {
        altitude_m: 125e3,
        velocity_m_s: 1544.5,
        flight_path_angle_rad: 80f64.to_radians(),
        pitch_rad: 80f64.to_radians(),
        ..FlightState::default()
    };
    let mut worst = [0.0f64; 3];
    let mut roll = 0.0f64;
    for (offset, azimuth, tilt) in [(20.0, 130.0, false), (20.0, -60.0, true)] {
        let spec = separation_spec(dispersed(offset, azimuth, tilt));
        let p = spec.separation().ok_or("no separation")?;
        let model =
            SeparationDynamics3d::new(&spec.context(), p, &stack).map_err(|e| e.to_string())?;
        let out = separation::simulate(&model, p, &stack, Integrator::Adaptive(spec.integrator))
            .map_err(|e| e.to_string())?;
        let (y0, y) = (&out.y0, &out.y_end);
        let b = &model.bodies;
        let platform = two_body_3d::platform(y);
        // the start is at rest in the free-falling frame: P and H start at zero
        let p_scale = b.m_p * norm(platform.velocity_m_s);
        let h_scale = norm(b.i_p.apply(platform.rate_body_rad_s));
        let work = model.work_j(y);
        let errors = [
            norm(diff(b.momentum(y), b.momentum(y0))) / p_scale,
            norm(diff(b.angular_momentum(y), b.angular_momentum(y0))) / h_scale,
            (b.kinetic_energy(y) - b.kinetic_energy(y0) - work).abs() / work,
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            if e > *w || e.is_nan() {
                *w = e;
            }
        }
        if tilt {
            roll = platform.rate_body_rad_s[0];
        }
    }
    Ok(Measured {
        value: format!(
            "|P|/(m_p v_p) {:.1e}, |H|/|I_p ω_p| {:.1e}, |KE − W|/W {:.1e} (the tilts roll the platform at {roll:.2e} rad/s)",
            worst[0], worst[1], worst[2]
        ),
        tolerance: "1e-9 relative",
        error: worst_of(&worst),
        tolerance_value: 1e-9,
    })
}

fn separation_planar_limit() -> Result<Measured, String> {
    let phases = [PhaseName::Separation];
    let offset = [("separation.offset_mm", "35")];
    let planar =
        mission::run(&sara_tight("\"planar\"", &offset)?, &phases).map_err(|e| e.to_string())?;
    let six =
        mission::run(&sara_tight("\"six_dof\"", &offset)?, &phases).map_err(|e| e.to_string())?;
    let (p, s) = (&planar.phases[0], &six.phases[0]);
    // angles and rates that vanish (the booster's at x0 = 0) against a floor
    let (err, key) = worst_summary(p, s, |_| 1e-9, |_, _| false)?;
    let roll = s.summary.get("roll_rate_end_rad_s").unwrap_or(f64::NAN);
    Ok(Measured {
        value: format!(
            "worst {err:.1e} ({key}) over {} values; six_dof end roll rate {roll:.1e} rad/s",
            p.summary.entries().len()
        ),
        tolerance: "1e-9 relative (values below 1e-9 against 1e-9)",
        error: if roll.abs() <= 1e-12 { err } else { f64::NAN },
        tolerance_value: 1e-9,
    })
}

fn restrainer_conservation() -> Result<Measured, String> {
    let spec = sara_tight("\"six_dof\"", &OUT_OF_PLANE)?;
    let sep = mission::run_phase(&spec, PhaseName::Separation, None).map_err(|e| e.to_string())?;
    let base = spec.restrainer().ok_or("sara.toml has no [restrainer]")?;
    let params = RestrainerParams {
        platform_attachment_m: Some([-0.45, 0.12]),
        booster_attachment_m: Some([0.35, -0.08]),
        ..base.clone()
    };
    let ctx = spec.context();
    let (model, mut y0, traj, _) =
        restrainer::setup_3d(&ctx, &params, Some(&sep.end)).map_err(|e| e.to_string())?;
    // spin added to both bodies, so that the angular momentum about the common CG is not zero
    y0[two_body_3d::idx::WB] += 0.3;
    y0[two_body_3d::idx::WP + 2] += 0.05;
    let out = restrainer::simulate_3d(&model, &params, &spec.integrator, y0, traj.time_s, 0.1)
        .map_err(|e| e.to_string())?;
    let (y0, y) = (&out.y0, &out.y_end);
    let b = &model.bodies;
    let torn = model.torn_length_m(y);
    if torn < 0.999 * params.tear_length_m {
        return Err(format!("the cord tore {torn} m only"));
    }
    let p_scale = b.m_p * norm(two_body_3d::booster(y0).velocity_m_s);
    let dp = norm(diff(b.momentum(y), b.momentum(y0))) / p_scale;
    let h0 = b.angular_momentum(y0);
    let dh = norm(diff(b.angular_momentum(y), h0)) / norm(h0);
    let (k0, k1) = (b.kinetic_energy(y0), b.kinetic_energy(y));
    let work = model.work_j(y);
    let de = (k1 - k0 - work).abs() / k0;
    Ok(Measured {
        value: format!(
            "|ΔP|/(m_p v_b) {dp:.1e}, |ΔH|/|H₀| {dh:.1e}, |ΔKE − W|/KE₀ {de:.1e}; W = {work:.6} J over {torn:.3} m"
        ),
        tolerance: "1e-9 relative",
        error: worst_of(&[dp, dh, de]),
        tolerance_value: 1e-9,
    })
}

fn restrainer_planar_limit() -> Result<Measured, String> {
    let phases = [PhaseName::Separation, PhaseName::Restrainer];
    let planar =
        mission::run(&sara_tight("\"planar\"", &[])?, &phases).map_err(|e| e.to_string())?;
    let six = mission::run(&sara_tight("\"six_dof\"", &[])?, &phases).map_err(|e| e.to_string())?;
    let (a, b) = (&planar.phases[1], &six.phases[1]);
    let (err, key) = worst_summary(
        a,
        b,
        |k| if k.contains("rate") { 1e-3 } else { 1e-12 },
        // the planar contact's impact counts: none in 3-D, and none here
        |k, v| k.contains("impact") && v.abs() < 1e-300,
    )?;
    Ok(Measured {
        value: format!(
            "worst {err:.1e} ({key}) over {} values",
            a.summary.entries().len()
        ),
        tolerance: "1e-9 relative",
        error: err,
        tolerance_value: 1e-9,
    })
}

pub(super) fn column(h: &History, name: &str) -> Result<Vec<f64>, String> {
    h.column(name)
        .ok_or_else(|| format!("the phase's history has no {name}"))
}

/// sara.toml's `[coast.initial]` with the body rates `rates` in its planar attitude.
fn coast_start(spec: &MissionSpec, rates: [f64; 3]) -> Result<FlightState, String> {
    let s = spec
        .coast()
        .and_then(|c| c.initial)
        .ok_or("sara.toml has no [coast.initial]")?;
    let aero = spec.aero.as_ref().ok_or("sara.toml has no [aero]")?;
    let model = RigidBodyModel {
        environment: &spec.environment,
        platform: &spec.platform,
        aero,
        inertia: platform_inertia(&spec.platform).map_err(|e| e.to_string())?,
        ground_altitude_m: 0.0,
    };
    let y: [f64; rigid_body::N] = model.state_of(&s);
    let mut out = model.flight_state(s.time_s, &y, &s);
    let m = out.motion_3d.as_mut().ok_or("no 3-D part")?;
    m.body_rate_rad_s = rates;
    Ok(out)
}

fn coast_torque_free() -> Result<Measured, String> {
    let spec = sara_tight("\"six_dof\"", &[])?;
    let (p0, q0, r0) = (0.8, 0.05, -0.03);
    let start = coast_start(&spec, [p0, q0, r0])?;
    let r = mission::run_phase(&spec, PhaseName::Coast, Some(&start)).map_err(|e| e.to_string())?;
    let (ia, it) = (
        spec.platform.roll_inertia_kg_m2,
        spec.platform.pitch_inertia_kg_m2,
    );
    let lambda = (ia - it) / it * p0;
    let h0 = ((ia * p0).powi(2) + it * it * (q0 * q0 + r0 * r0)).sqrt();
    let e0 = 0.5 * (ia * p0 * p0 + it * (q0 * q0 + r0 * r0));
    let t = column(&r.history, "t_s")?;
    let p = column(&r.history, "roll_rate_rad_s")?;
    let q = column(&r.history, "pitch_rate_rad_s")?;
    let rr = column(&r.history, "yaw_rate_rad_s")?;
    let duration = t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0);
    if duration < 300.0 {
        return Err(format!("a coast of {duration} s only"));
    }
    let (mut worst_h, mut worst_e, mut worst_phase, mut worst_p) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for i in 0..t.len() {
        let h = ((ia * p[i]).powi(2) + it * it * (q[i] * q[i] + rr[i] * rr[i])).sqrt();
        let e = 0.5 * (ia * p[i] * p[i] + it * (q[i] * q[i] + rr[i] * rr[i]));
        let d = rr[i].atan2(q[i]) - r0.atan2(q0) - lambda * (t[i] - t[0]);
        worst_h = worst_h.max(((h - h0) / h0).abs());
        worst_e = worst_e.max(((e - e0) / e0).abs());
        worst_phase = worst_phase.max(d.sin().atan2(d.cos()).abs());
        worst_p = worst_p.max((p[i] - p0).abs());
    }
    // the phase is held to 1e-6 rad, the rest to 1e-9: one error on the 1e-9 scale
    let error = worst_of(&[worst_h, worst_e, worst_phase * 1e-3, worst_p]);
    Ok(Measured {
        value: format!(
            "|H| {worst_h:.1e}, energy {worst_e:.1e} relative; phase {worst_phase:.1e} rad over λ t = {:.0} rad; p {worst_p:.1e} rad/s ({} rows, {duration:.1} s)",
            lambda * duration,
            t.len()
        ),
        tolerance: "1e-9 relative (|H|, energy), 1e-6 rad (phase), 1e-9 rad/s (p)",
        error,
        tolerance_value: 1e-9,
    })
}

fn coast_planar_limit() -> Result<Measured, String> {
    let vacuum = [("environment.atmosphere", "\"vacuum\"")];
    let spec = sara_tight("\"six_dof\"", &vacuum)?;
    let start = spec
        .coast()
        .and_then(|c| c.initial)
        .ok_or("sara.toml has no [coast.initial]")?;
    let mut planar_spec = spec.clone();
    planar_spec.dynamics = DynamicsModel::Planar;
    let planar = mission::run_phase(&planar_spec, PhaseName::Coast, Some(&start))
        .map_err(|e| e.to_string())?;
    let six =
        mission::run_phase(&spec, PhaseName::Coast, Some(&start)).map_err(|e| e.to_string())?;
    let (err, key) = worst_summary(&planar, &six, |_| 1e-12, |_, _| false)?;
    Ok(Measured {
        value: format!(
            "worst {err:.1e} ({key}) over {} values",
            planar.summary.entries().len()
        ),
        tolerance: "1e-9 relative",
        error: err,
        tolerance_value: 1e-9,
    })
}
