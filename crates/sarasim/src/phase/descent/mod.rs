//! The descent under drag and main parachutes to splashdown (the paper's TRAJDIN, §8, Fig 10).
//!
//! Model. The platform is the planar rigid body of the atmospheric phases
//! ([`crate::phase::planar`], state `[x, h, u, w, θ, ω]`, the paper's eqs 13-15 and 18 with the
//! typos corrected) with its own aerodynamics (drag included), plus the parachutes, plus a
//! crossrange point-mass drift `[y, v]` (state components 6 and 7).
//!
//! Riser model (massless canopy, quasi-static riser): the canopy of parachute i trails the
//! attachment point r_i of its riser on the platform, r_i = −d_i b̂ + e_i n̂ (d_i behind the CG
//! along the axis, e_i along the body normal). Its force acts at r_i along the air-relative
//! velocity of the attachment point,
//!   v_a,i = v_cg + ω × r_i − w(h),   ê_i = v_a,i / |v_a,i|,
//!   F_i = −T_i ê_i,   T_i = ½ ρ |v_a,i|² (C_D S)_i(t),   M_i = r_i × F_i,
//! so the platform's pitch under the canopy, its pendulum motion and its damping (ω × r tilts
//! the relative wind at the attachment) come out of the dynamics.
//!
//! Added mass (optional, Ludtke/Heinrich form): the canopy air m_a = k ρ V_c (C_D S/(C_D S)₀)^{3/2}
//! moves with the attachment point along ê; the riser then carries
//! T_i = D_i + ṁ_a,i |v_a,i| + m_a,i (ê_i · a_att,i), and with the rigid-body acceleration of the
//! attachment point written in terms of all tensions this is the linear system
//! T_i + m_a,i Σ_j [ê_i·ê_j/m + c_i c_j/J] T_j = D_i + ṁ_a,i V_a,i + m_a,i A_i,
//! c_i = (r_i × ê_i)_y, A_i = ê_i·F_ext/m + c_i M_ext/J − ω² ê_i·r_i (F_ext, M_ext the platform's
//! aerodynamic loads and weight). Tensions are clamped at 0 (a riser cannot push).
//!
//! Crossrange (documented approximation): a point mass driven by the same drag law,
//! (m + Σ m_a) dv/dt = −(D_platform + Σ D_i) (v − w_y)/V_a, V_a the in-plane airspeed; the
//! crossrange slip is not fed back into the in-plane loads (it is small once v follows w_y).
//!
//! Inflation ([`crate::parachute`]): instant, or Knacke's (C_D S)₀ (t/t_f)^j with
//! t_f = n D₀/V_s at line stretch; an optional reefed stage holds (C_D S)_r until the cutter
//! time and then inflates to (C_D S)₀ with the filling time at the cutter speed.
//!
//! Triggers: each parachute deploys at the first of its conditions (altitude falls to, time
//! after the phase start, another parachute's deploy/open/release plus a delay, airspeed falls
//! to, dynamic pressure falls to) and is released the same way. Every trigger, the end of each
//! inflation stage, the reefing cut and the ground are integrator events with `Stop`: the
//! configuration changes between integrations, never inside a step.
//!
//! Quasi-steady model ([`SettledModel::QuasiSteady`], default): once the system has settled
//! under fully open canopies (velocities within κ V of the slow manifold, |ω| V/g and
//! |α − α_eq| below κ), the first-order slow manifold is integrated instead of the stiff
//! rigid body: V = V_t (1 + ε), V_t = √(2 m g/(ρ A)), ε = (m + m_a)/m · V_t² (d ln V_t/dh)/(2g),
//! the relative wind turned from the vertical by the wind-shear acceleration, θ = γ_a + α_eq
//! (α_eq from the moment balance by Newton's method). Any trigger, or an expansion parameter
//! above 1e-2, hands back to the full model; under a power-law wind the parameter has no bound
//! at the surface (the shear α u/z), so the model stops at the height where it reaches 1e-2,
//! found before it starts, and the full model flies the surface layer. docs/models.md
//! (Descent) has the derivations.
//!
//! Units SI, angles in radians; history columns and summary keys carry their units.

mod canopy;
mod params;
mod quasi_steady;
mod recorder;
mod riser;
mod settle;
mod triggers;

pub use params::{
    AfterEvent, Attachment, ChuteEvent, DescentParams, HistoryMode, ParachuteSpec, PlatformAero,
    SettledModel, Trigger,
};

use canopy::{Active, ChuteRun, Status};
use quasi_steady::{
    QUASI_HISTORY_SPACING_S, QUASI_MAX_STEP_S, QUASI_STEADY_LIMIT, SETTLE_TOLERANCE_MAX,
    SETTLE_TOLERANCE_MIN, Shape,
};
use recorder::{BASE_COLUMNS, Peak, Recorder};
use riser::{At, Model, RhsParts, Segment, same_state};
use settle::{SWING_CENTER_ZERO_RAD, SettleWatch};
use triggers::{EPS_ALTITUDE_M, EPS_TIME_S, Now, due, keep_active};

use crate::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
use crate::atmosphere::Atmosphere;
use crate::error::SimError;
use crate::gravity::G0_M_S2;
use crate::history::{History, Summary};
use crate::mission::MissionSpec;
use crate::ode::{self, Direction, Event, EventAction, Output, Termination};
use crate::parachute::{self, AddedMass, Inflation, PflanzInput};
use crate::phase::planar::{self, PlanarModel, idx};
use crate::phase::{PhaseName, PhaseResult, SolverStats};
use crate::state::FlightState;
use std::cell::Cell;

/// Most parachutes a descent can carry (fixed-size arrays keep the right-hand side free of
/// heap allocation).
pub const MAX_PARACHUTES: usize = 8;

/// Length of the descent state: the planar six plus crossrange position and velocity.
pub const STATE_LEN: usize = planar::N + 2;

/// Index of the crossrange position, m.
pub const CROSS: usize = planar::N;
/// Index of the crossrange velocity, m/s.
pub const CROSS_V: usize = planar::N + 1;

/// Which model integrates the current segment.
#[derive(Clone, Copy, Debug)]
enum Mode {
    Full,
    QuasiSteady(Shape),
}

/// Runs the descent phase from `start` (the previous phase's end state), or from the initial
/// state of its own parameters when `start` is `None`. Ends when the altitude reaches the
/// ground altitude.
pub fn run(spec: &MissionSpec, start: Option<&FlightState>) -> Result<PhaseResult, SimError> {
    let phase = PhaseName::Descent;
    let params = spec
        .descent
        .as_ref()
        .ok_or(SimError::NotConfigured { phase })?;
    let start = start
        .copied()
        .or(params.initial)
        .ok_or(SimError::NoStartState { phase })?;
    let model_error = |time_s: f64, message: String, state: &FlightState| SimError::Model {
        phase,
        time_s,
        message,
        state: state.to_string(),
    };
    if params.parachutes.len() > MAX_PARACHUTES {
        return Err(model_error(
            start.time_s,
            format!("at most {MAX_PARACHUTES} parachutes"),
            &start,
        ));
    }
    if start.altitude_m <= params.ground_altitude_m {
        return Err(model_error(
            start.time_s,
            format!(
                "start altitude {} m is not above the ground altitude {} m",
                start.altitude_m, params.ground_altitude_m
            ),
            &start,
        ));
    }
    let mut warnings = Vec::new();

    // The platform's aerodynamics, or none (activation altitude −∞ switches it off).
    let no_aero = Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: 0.0,
            cp_behind_cg_m: 0.0,
            reference_length_m: 1.0,
            axial_vs_mach: vec![(0.0, 0.0)],
        }),
        damping: PitchDamping::None,
        activation_altitude_m: f64::NEG_INFINITY,
    };
    let aero_on = params.platform_aero == PlatformAero::On && spec.aero.is_some();
    if params.platform_aero == PlatformAero::On && spec.aero.is_none() {
        warnings.push(
            "descent: the scenario has no [aero]; the platform has no aerodynamics".to_string(),
        );
    }
    let aero = if aero_on {
        spec.aero.as_ref().unwrap_or(&no_aero)
    } else {
        &no_aero
    };
    let platform = &spec.platform;
    let model = Model {
        planar: PlanarModel {
            environment: &spec.environment,
            platform,
            aero,
            ground_altitude_m: params.ground_altitude_m,
        },
        aero_on,
        mass_kg: platform.mass_kg,
        inertia_kg_m2: platform.pitch_inertia_kg_m2,
        inv_mass_1_kg: 1.0 / platform.mass_kg,
        inv_inertia_1_kg_m2: 1.0 / platform.pitch_inertia_kg_m2,
    };

    let chutes = &params.parachutes;
    let nc = chutes.len();
    let main = chutes
        .iter()
        .position(|c| c.name == "main")
        .or(nc.checked_sub(1));
    let base_behind = (platform.length_m - platform.cg_from_nose_m).max(0.0);
    let mut runs: Vec<ChuteRun> = chutes
        .iter()
        .map(|c| ChuteRun {
            status: Status::Stowed,
            active: Active {
                r_axial_m: -c.attachment.behind_cg_m.unwrap_or(base_behind),
                r_normal_m: c.attachment.lateral_m,
                area0_m2: c.drag_area_m2,
                area1_m2: c.reefing.map_or(c.drag_area_m2, |r| r.drag_area_m2),
                exponent: c.inflation.exponent(),
                t_cut: f64::INFINITY,
                added_volume_m3: match c.added_mass {
                    AddedMass::None => 0.0,
                    AddedMass::Coefficient {
                        coefficient,
                        volume_m3,
                    } => coefficient * volume_m3,
                },
                ..Active::default()
            },
            deploy_after_at: None,
            release_after_at: None,
            t_full_open: f64::NAN,
            full_open_done: false,
            cut_done: false,
            t_release: f64::NAN,
            deploy_speed_m_s: f64::NAN,
            deploy_altitude_m: f64::NAN,
            deploy_density_kg_m3: f64::NAN,
        })
        .collect();

    // Integrator settings.
    let mut options = spec.integrator;
    if let Some(r) = params.rtol {
        options.rtol = r;
    }
    if let Some(a) = params.atol {
        options.atol = a;
    }
    if let Some(h) = params.max_step_s {
        options.h_max = options.h_max.min(h);
    }

    let t0 = start.time_s;
    let t_end = t0 + params.max_duration_s;
    let (sg, cg) = start.flight_path_angle_rad.sin_cos();
    let mut y = [
        start.downrange_m,
        start.altitude_m,
        start.velocity_m_s * cg,
        start.velocity_m_s * sg,
        start.pitch_rad,
        start.pitch_rate_rad_s,
        start.crossrange_m,
        0.0,
    ];
    let mut t = t0;

    // History.
    let mut columns: Vec<String> = BASE_COLUMNS.iter().map(|s| s.to_string()).collect();
    for c in chutes {
        columns.push(format!("tension_{}_n", c.name));
    }
    let record = params.history != HistoryMode::None;
    let expected_rows = if record {
        match params.history {
            HistoryMode::Interval(dt) if dt > 0.0 => {
                ((params.max_duration_s.min(2000.0) / dt) as usize).saturating_add(64)
            }
            _ => 1024,
        }
    } else {
        0
    };
    let mut rec = Recorder {
        record,
        ncols: columns.len(),
        history: History::with_capacity(&columns, expected_rows),
        max_load: Peak::default(),
        peaks: [Peak::default(); MAX_PARACHUTES],
        t0,
        x0: start.downrange_m,
        y0: start.crossrange_m,
    };
    let ground = params.ground_altitude_m;
    let mut stats = ode::Stats::default();
    let mut settle_entries: Vec<f64> = Vec::new();
    let mut segments = 0usize;
    let mut mode = Mode::Full;
    let mut quasi_time_s = 0.0;
    let kappa = (100.0 * options.rtol).clamp(SETTLE_TOLERANCE_MIN, SETTLE_TOLERANCE_MAX);

    loop {
        // Fire every trigger that holds now, in cascades (a deploy may release another chute).
        let (airspeed, _) = model.air_angles(&y);
        let rho_now = spec.environment.atmosphere.density_kg_m3(y[idx::H]);
        let now = Now {
            t,
            phase_t: t - t0,
            altitude_m: y[idx::H],
            airspeed_m_s: airspeed,
            dynamic_pressure_pa: 0.5 * rho_now * airspeed * airspeed,
        };
        let mut discontinuity = segments == 0;
        let mut configuration_changed = false;
        loop {
            let mut fired: Option<(usize, ChuteEvent)> = None;
            let mut changed = false;
            for i in 0..nc {
                let r = &runs[i];
                let c = &chutes[i];
                let tol_t = EPS_TIME_S * t.abs().max(1.0);
                match r.status {
                    Status::Stowed if due(&c.deploy, r.deploy_after_at, &now) => {
                        let fill1 = c.inflation.filling_time_s(
                            c.nominal_diameter_m,
                            runs[i].active.area1_m2,
                            airspeed,
                            rho_now,
                        );
                        let r = &mut runs[i];
                        r.status = Status::Attached;
                        r.active.t_deploy = t;
                        r.active.fill1_s = fill1;
                        r.active.t_cut = c
                            .reefing
                            .map_or(f64::INFINITY, |rf| t + rf.cutter_time_s.max(fill1));
                        r.deploy_speed_m_s =
                            (y[idx::U].powi(2) + y[idx::W].powi(2) + y[CROSS_V].powi(2)).sqrt();
                        r.deploy_altitude_m = y[idx::H];
                        r.deploy_density_kg_m3 = rho_now;
                        if c.reefing.is_none() {
                            r.t_full_open = t + fill1;
                        }
                        discontinuity |= fill1 <= 0.0 || c.reefing.is_some();
                        fired = Some((i, ChuteEvent::Deploy));
                    }
                    Status::Attached if due(&c.release, r.release_after_at, &now) => {
                        let r = &mut runs[i];
                        r.status = Status::Released;
                        r.t_release = t;
                        discontinuity = true;
                        fired = Some((i, ChuteEvent::Release));
                    }
                    Status::Attached if !r.cut_done && t >= r.active.t_cut - tol_t => {
                        let fill2 = c.inflation.filling_time_s(
                            c.nominal_diameter_m,
                            c.drag_area_m2,
                            airspeed,
                            rho_now,
                        );
                        let r = &mut runs[i];
                        r.cut_done = true;
                        r.active.t_cut = t;
                        r.active.fill2_s = fill2;
                        r.t_full_open = t + fill2;
                        discontinuity |= fill2 <= 0.0;
                        changed = true;
                    }
                    Status::Attached
                        if !r.full_open_done
                            && r.t_full_open.is_finite()
                            && t >= r.t_full_open - tol_t =>
                    {
                        runs[i].full_open_done = true;
                        fired = Some((i, ChuteEvent::FullOpen));
                    }
                    _ => {}
                }
                if fired.is_some() || changed {
                    break;
                }
            }
            configuration_changed |= fired.is_some() || changed;
            let Some((src, ev)) = fired else {
                if changed {
                    continue;
                }
                break;
            };
            for (j, c) in chutes.iter().enumerate() {
                let follows = |a: &Option<AfterEvent>| {
                    a.filter(|a| a.parachute == src && a.event == ev)
                        .map(|a| t + a.delay_s)
                };
                if runs[j].deploy_after_at.is_none() {
                    runs[j].deploy_after_at = follows(&c.deploy.after);
                }
                if runs[j].release_after_at.is_none() {
                    runs[j].release_after_at = follows(&c.release.after);
                }
            }
        }
        if configuration_changed {
            // A new configuration is integrated by the full model.
            mode = Mode::Full;
        }
        // Every segment boundary is a kink or a jump of the loads: no parabola across it.
        rec.break_windows();

        // This segment's configuration and events.
        let mut seg = Segment::default();
        let mut t_next = f64::INFINITY;
        let mut alt_next = f64::NEG_INFINITY;
        let mut speed_next = f64::NEG_INFINITY;
        let mut q_next = f64::NEG_INFINITY;
        let mut h_max = options.h_max;
        let mut any_inflating = false;
        let mut all_open = true;
        let tol_t = EPS_TIME_S * t.abs().max(1.0);
        let mut pending = |tr: &Trigger, after_at: Option<f64>, t_next: &mut f64| {
            if let Some(ts) = tr.time_s {
                *t_next = t_next.min(t0 + ts);
            }
            if let Some(ta) = after_at {
                *t_next = t_next.min(ta);
            }
            if let Some(h) = tr.altitude_m {
                alt_next = alt_next.max(h);
            }
            if let Some(v) = tr.speed_m_s {
                speed_next = speed_next.max(v);
            }
            if let Some(q) = tr.dynamic_pressure_pa {
                q_next = q_next.max(q);
            }
        };
        for (i, r) in runs.iter().enumerate() {
            match r.status {
                Status::Stowed => pending(&chutes[i].deploy, r.deploy_after_at, &mut t_next),
                Status::Attached => {
                    pending(&chutes[i].release, r.release_after_at, &mut t_next);
                    let a = &r.active;
                    for tk in [a.t_deploy + a.fill1_s, a.t_cut, r.t_full_open] {
                        if tk.is_finite() && tk > t + tol_t {
                            t_next = t_next.min(tk);
                        }
                    }
                    // Resolve the opening: at least ~20 steps over an inflation stage.
                    let stage_end = if t < a.t_cut {
                        a.t_deploy + a.fill1_s
                    } else {
                        r.t_full_open
                    };
                    let fill = if t < a.t_cut { a.fill1_s } else { a.fill2_s };
                    let inflating = fill > 0.0 && stage_end > t + tol_t;
                    if inflating {
                        h_max = h_max.min(fill / 20.0);
                        any_inflating = true;
                    }
                    all_open &= r.full_open_done;
                    seg.index[seg.n] = i;
                    seg.chutes[seg.n] = Active { inflating, ..*a };
                    seg.added_mass |= a.added_volume_m3 > 0.0;
                    seg.n += 1;
                }
                Status::Released => {}
            }
        }
        let t_next = if t_next > t + tol_t {
            t_next
        } else {
            f64::INFINITY
        };
        let may_settle = params.settled_model == SettledModel::QuasiSteady && seg.n > 0 && all_open;
        if !may_settle {
            mode = Mode::Full;
        }
        // The settled shape of this configuration (force area, equilibrium α), for the settle
        // check; recomputed at the switch altitude when the quasi-steady model takes over.
        let seg_shape = if may_settle && matches!(mode, Mode::Full) {
            let alpha0 = model.air_angles(&y).1;
            Some(model.learn_shape(t, &y, &seg, alpha0))
        } else {
            None
        };
        // The centre of the swing for the settle watch's ω: the settled angle of attack of a
        // configuration with every canopy open (a symmetric system's is 0 to Newton's
        // tolerance, taken as 0), else 0.
        let swing_center = if seg.n > 0 && all_open && matches!(mode, Mode::Full) {
            let a_eq = match &seg_shape {
                Some(shape) => shape.alpha_rad,
                None => {
                    let alpha0 = model.air_angles(&y).1;
                    model.learn_shape(t, &y, &seg, alpha0).alpha_rad
                }
            };
            if a_eq.abs() < SWING_CENTER_ZERO_RAD {
                0.0
            } else {
                a_eq
            }
        } else {
            0.0
        };
        let mut seg_options = options.with_evaluations_used(stats.rhs_evaluations);
        seg_options.h_max = h_max;
        if let Some(m) = params.integrator_method {
            // An inflation stage's steps are capped at t_f/20 (for the opening load's
            // maximum), where the higher order buys nothing and DOP853 costs twice DOPRI5.
            seg_options.method = if any_inflating {
                ode::Method::Dopri5
            } else {
                m
            };
        }
        let output = match params.history {
            HistoryMode::Interval(dt) => Output::Interval(dt),
            _ => Output::EveryStep,
        };
        let model_ref = &model;
        let seg_ref = &seg;
        // The air angles at the latest state asked for (the settle and quasi-steady events
        // and the history sample all want them at each step end), and the parts of the
        // latest right-hand-side evaluation (DOPRI5 evaluates its last stage at the step end
        // point: the step-end sample reuses it).
        let last_angles: Cell<Option<At<(f64, f64)>>> = Cell::new(None);
        let last_rhs: Cell<Option<At<RhsParts>>> = Cell::new(None);
        let air_angles = |y: &[f64; STATE_LEN]| {
            // keyed on the state alone (t = 0): the angles do not depend on time
            At::get(&last_angles, 0.0, y).unwrap_or_else(|| {
                // At a step end the last right-hand side was evaluated at this state (FSAL):
                // its wind and airspeed are the ones air_angles would compute.
                let value = match last_rhs.get().filter(|a| same_state(&a.y, y)) {
                    Some(a) => model_ref.air_angles_in(y, a.value.wind, a.value.air.airspeed_m_s),
                    None => model_ref.air_angles(y),
                };
                last_angles.set(Some(At {
                    t: 0.0,
                    y: *y,
                    value,
                }));
                value
            })
        };

        // Trigger events shared by both models, as functions of the full state.
        let time_fn = |t: f64| {
            if t_next.is_finite() { t - t_next } else { -1.0 }
        };
        let alt_fn = |h: f64| {
            if alt_next.is_finite() {
                h - alt_next
            } else {
                1.0
            }
        };
        let speed_fn = |y: &[f64; STATE_LEN]| {
            if speed_next.is_finite() {
                air_angles(y).0 - speed_next
            } else {
                1.0
            }
        };
        let q_fn = |y: &[f64; STATE_LEN]| {
            if q_next.is_finite() {
                let v = air_angles(y).0;
                0.5 * spec.environment.atmosphere.density_kg_m3(y[idx::H]) * v * v - q_next
            } else {
                1.0
            }
        };

        // Which of a model's six events (ground, the four triggers, its model switch) can fire.
        let with_triggers = |switch: bool| {
            [
                true,
                t_next.is_finite(),
                alt_next.is_finite(),
                speed_next.is_finite(),
                q_next.is_finite(),
                switch,
            ]
        };
        let termination;
        match mode {
            Mode::Full => {
                let ground_fn = |_t: f64, y: &[f64; STATE_LEN]| y[idx::H] - ground;
                let time_ev = |t: f64, _y: &[f64; STATE_LEN]| time_fn(t);
                let alt_ev = |_t: f64, y: &[f64; STATE_LEN]| alt_fn(y[idx::H]);
                let speed_ev = |_t: f64, y: &[f64; STATE_LEN]| speed_fn(y);
                let q_ev = |_t: f64, y: &[f64; STATE_LEN]| q_fn(y);
                let alpha_of = |y: &[f64; STATE_LEN]| air_angles(y).1;
                let quasi_fn = |_t: f64, y: &[f64; STATE_LEN]| match &seg_shape {
                    Some(shape) => model_ref.settle_metric(y, air_angles(y), shape, kappa) - 1.0,
                    None => 1.0,
                };
                let mut events = [
                    Event {
                        name: "ground",
                        function: &ground_fn,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "scheduled_time",
                        function: &time_ev,
                        direction: Direction::Rising,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_altitude",
                        function: &alt_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_speed",
                        function: &speed_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_dynamic_pressure",
                        function: &q_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "quasi_steady",
                        function: &quasi_fn,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                ];
                let mut first = true;
                let rhs = |t: f64, y: &[f64; STATE_LEN], dy: &mut [f64; STATE_LEN]| {
                    let value = model_ref.derivatives(t, y, seg_ref, dy);
                    last_rhs.set(Some(At { t, y: *y, value }));
                };
                let observer = |ts: f64, ys: &[f64; STATE_LEN], fill: bool| {
                    // The first sample of a segment repeats the last of the previous one
                    // unless the configuration jumped there.
                    if !fill && std::mem::take(&mut first) && !discontinuity {
                        return;
                    }
                    let e = match At::get(&last_rhs, ts, ys) {
                        Some(parts) => {
                            let alpha = record.then(|| air_angles(ys).1);
                            model_ref.sample_eval(ts, ys, seg_ref, &parts, alpha)
                        }
                        None => model_ref.evaluate(ts, ys, seg_ref),
                    };
                    rec.sample(ts, ys, &e, seg_ref, false, fill);
                };
                // Events with nothing pending are constants that can never fire: drop them
                // (order kept, so simultaneous roots are handled as before) and save their
                // evaluation after every step.
                let active = with_triggers(seg_shape.is_some());
                let n_events = keep_active(&mut events, &active);
                let events = &events[..n_events];
                let fill_rows = record && matches!(output, Output::EveryStep);
                let mut watch = SettleWatch::new(
                    observer,
                    alpha_of,
                    params.settling_aoa_rad,
                    &y,
                    fill_rows,
                    swing_center,
                );
                let sol = ode::integrate_observed(
                    rhs,
                    t,
                    y,
                    t_end,
                    events,
                    &seg_options,
                    output,
                    &mut watch,
                )
                .map_err(|source| SimError::Integration { phase, source })?;
                add_stats(&mut stats, &sol.stats);
                let retake = |t: f64, y: &[f64; STATE_LEN], dy: &mut [f64; STATE_LEN]| {
                    stats.rhs_evaluations += 1;
                    model_ref.derivatives(t, y, seg_ref, dy);
                };
                let located = watch
                    .locate_last(retake, seg_options.method, seg_options.event_tolerance_s)
                    .map_err(|source| SimError::Integration { phase, source })?;
                settle_entries.extend(located);
                t = sol.t;
                y = sol.y;
                termination = sol.termination;
                if let Termination::Event {
                    name: "quasi_steady",
                    ..
                } = termination
                {
                    let alpha0 = seg_shape.map_or(0.0, |s| s.alpha_rad);
                    let shape = model.learn_shape(t, &y, &seg, alpha0);
                    // The shape learnt here is the settle check's to O(κ): take over only if
                    // its manifold is valid too (else the full model goes on; its settle
                    // event cannot fire again before the state has left the manifold).
                    if model.slow(y[idx::H], &shape).metric < QUASI_STEADY_LIMIT {
                        mode = Mode::QuasiSteady(shape);
                    }
                }
            }
            Mode::QuasiSteady(shape) => {
                let z0 = [y[idx::X], y[idx::H], y[CROSS]];
                let full = |z: &[f64; 3]| model_ref.reconstruct(z, &shape);
                let ground_fn = |_t: f64, z: &[f64; 3]| z[1] - ground;
                let time_ev = |t: f64, _z: &[f64; 3]| time_fn(t);
                let alt_ev = |_t: f64, z: &[f64; 3]| alt_fn(z[1]);
                let speed_ev = |_t: f64, z: &[f64; 3]| {
                    if speed_next.is_finite() {
                        speed_fn(&full(z))
                    } else {
                        1.0
                    }
                };
                let q_ev = |_t: f64, z: &[f64; 3]| {
                    if q_next.is_finite() {
                        q_fn(&full(z))
                    } else {
                        1.0
                    }
                };
                // Capped at 1 (every metric above it is as invalid): the metric is infinite
                // where the manifold does not exist and an event function must stay finite.
                let valid_fn = |_t: f64, z: &[f64; 3]| {
                    model_ref.slow(z[1], &shape).metric.min(1.0) - QUASI_STEADY_LIMIT
                };
                // The manifold's validity floor, and the wind profile's top (a kink of the
                // wind, where the shear lag jumps) between it and here: no step crosses
                // either (the model stops at the floor, and goes on from the top).
                let floor = model_ref.validity_floor(&shape, y[idx::H]);
                let wind_top = spec
                    .environment
                    .wind
                    .top_height_m()
                    .map(|z_top| ground + z_top)
                    .filter(|&h| h < y[idx::H] - EPS_ALTITUDE_M && h > floor);
                let floor_fn = |_t: f64, z: &[f64; 3]| z[1] - floor;
                let top_fn = |_t: f64, z: &[f64; 3]| wind_top.map_or(1.0, |h| z[1] - h);
                let mut events = [
                    Event {
                        name: "ground",
                        function: &ground_fn,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "scheduled_time",
                        function: &time_ev,
                        direction: Direction::Rising,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_altitude",
                        function: &alt_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_speed",
                        function: &speed_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_dynamic_pressure",
                        function: &q_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "quasi_steady_invalid",
                        function: &valid_fn,
                        direction: Direction::Rising,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "quasi_steady_floor",
                        function: &floor_fn,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "wind_top",
                        function: &top_fn,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                ];
                let mut first = true;
                let rhs = |_t: f64, z: &[f64; 3], dz: &mut [f64; 3]| {
                    model_ref.slow_derivatives(z, &shape, floor, dz);
                };
                let observer = |ts: f64, zs: &[f64; 3]| {
                    if std::mem::take(&mut first) {
                        return;
                    }
                    let ys = full(zs);
                    let e = model_ref.evaluate(ts, &ys, seg_ref);
                    rec.sample(ts, &ys, &e, seg_ref, true, false);
                };
                let t_start = t;
                // The slow manifold's steps are tens of seconds long: a recorded history gets
                // a row at least every QUASI_HISTORY_SPACING_S there.
                let output = match output {
                    Output::EveryStep if record => Output::Interval(QUASI_HISTORY_SPACING_S),
                    o => o,
                };
                let [a0, a1, a2, a3, a4, a5] = with_triggers(true);
                let active = [
                    a0,
                    a1,
                    a2,
                    a3,
                    a4,
                    a5,
                    floor.is_finite(),
                    wind_top.is_some(),
                ];
                let n_events = keep_active(&mut events, &active);
                let events = &events[..n_events];
                let mut slow_options = seg_options;
                slow_options.h_max = slow_options.h_max.min(QUASI_MAX_STEP_S);
                let sol =
                    ode::integrate(rhs, t, z0, t_end, events, &slow_options, output, observer)
                        .map_err(|source| SimError::Integration { phase, source })?;
                add_stats(&mut stats, &sol.stats);
                t = sol.t;
                y = full(&sol.y);
                quasi_time_s += t - t_start;
                termination = sol.termination;
                // The model goes on below the wind's top with the same shape; whatever else
                // stopped it, the full model takes over (a trigger changes the configuration,
                // the manifold's validity ends, the ground ends the phase).
                mode = match termination {
                    Termination::Event {
                        name: "wind_top", ..
                    } => Mode::QuasiSteady(shape),
                    _ => Mode::Full,
                };
            }
        }
        segments += 1;
        match termination {
            Termination::Event { name: "ground", .. } => break,
            Termination::Event { .. } => {}
            Termination::EndTime => {
                let s = planar_end_state(t, &y, &start);
                return Err(model_error(
                    t,
                    format!(
                        "no splashdown within max_duration_s = {} s",
                        params.max_duration_s
                    ),
                    &s,
                ));
            }
        }
        if segments > 64 + 8 * nc {
            let s = planar_end_state(t, &y, &start);
            return Err(model_error(
                t,
                "too many configuration changes (trigger loop?)".into(),
                &s,
            ));
        }
    }
    // The last segment's samples: its last local maximum is refined only now.
    rec.break_windows();

    // Summary.
    let end = planar_end_state(t, &y, &start);
    let mut summary = Summary::new();
    let speed = |y: &[f64; STATE_LEN]| {
        (y[idx::U] * y[idx::U] + y[idx::W] * y[idx::W] + y[CROSS_V] * y[CROSS_V]).sqrt()
    };
    let main_run = main.map(|m| &runs[m]);
    let main_deploy_t = main_run
        .filter(|r| r.status != Status::Stowed)
        .map_or(f64::NAN, |r| r.active.t_deploy);
    summary.set(
        "velocity_at_main_open_m_s",
        main_run
            .filter(|r| r.status != Status::Stowed)
            .map_or(f64::NAN, |r| r.deploy_speed_m_s),
    );
    summary.set("time_main_open_s", main_deploy_t - t0);
    summary.set(
        "altitude_main_open_m",
        main_run.map_or(f64::NAN, |r| r.deploy_altitude_m),
    );
    summary.set("velocity_splashdown_m_s", speed(&y));
    summary.set("vertical_velocity_splashdown_m_s", y[idx::W]);
    summary.set("time_splashdown_s", t - t0);
    summary.set(
        "max_load_g",
        if rec.max_load.max.is_finite() {
            rec.max_load.max
        } else {
            f64::NAN
        },
    );
    summary.set("time_max_load_s", rec.max_load.t_max - t0);
    let weight = platform.mass_kg * G0_M_S2;
    for (i, (c, r)) in chutes.iter().zip(&runs).enumerate() {
        let n = &c.name;
        let deployed = r.status != Status::Stowed;
        let nan_if = |v: f64| if deployed { v } else { f64::NAN };
        summary.set(format!("time_deploy_{n}_s"), nan_if(r.active.t_deploy - t0));
        summary.set(format!("altitude_deploy_{n}_m"), r.deploy_altitude_m);
        summary.set(format!("velocity_deploy_{n}_m_s"), r.deploy_speed_m_s);
        summary.set(format!("filling_time_{n}_s"), nan_if(r.active.fill1_s));
        let peak = if deployed && rec.peaks[i].max.is_finite() {
            rec.peaks[i].max
        } else {
            f64::NAN
        };
        summary.set(format!("opening_load_{n}_n"), peak);
        summary.set(format!("opening_load_{n}_g"), peak / weight);
        let pflanz = match c.inflation {
            Inflation::Knacke { exponent, .. } if deployed && r.active.fill1_s > 0.0 => {
                parachute::pflanz(&PflanzInput {
                    mass_kg: platform.mass_kg,
                    density_kg_m3: r.deploy_density_kg_m3,
                    drag_area_m2: r.active.area1_m2,
                    speed_m_s: r.deploy_speed_m_s,
                    filling_time_s: r.active.fill1_s,
                    exponent,
                    opening_force_coefficient: c.opening_force_coefficient,
                })
                .peak_force_n
            }
            _ if deployed => parachute::drag_n(
                r.deploy_density_kg_m3,
                r.deploy_speed_m_s,
                r.active.area1_m2,
            ),
            _ => f64::NAN,
        };
        summary.set(format!("pflanz_load_{n}_n"), pflanz);
        summary.set(format!("time_release_{n}_s"), r.t_release - t0);
    }
    let (_, alpha_end) = model.air_angles(&y);
    let settled_at_end = alpha_end.abs() < params.settling_aoa_rad;
    let settling = if !main_deploy_t.is_finite() || !settled_at_end {
        f64::NAN
    } else {
        settle_entries
            .iter()
            .rev()
            .find(|&&te| te >= main_deploy_t)
            .map_or(0.0, |&te| te - main_deploy_t)
    };
    summary.set("aoa_settling_time_s", settling);
    let settled_from_start = if settled_at_end {
        settle_entries.last().map_or(0.0, |&te| te - t0)
    } else {
        f64::NAN
    };
    summary.set("aoa_settling_time_from_start_s", settled_from_start);
    let dx = y[idx::X] - start.downrange_m;
    let dyc = y[CROSS] - start.crossrange_m;
    summary.set("drift_m", dx.hypot(dyc));
    summary.set("drift_downrange_m", dx);
    summary.set("drift_crossrange_m", dyc);
    summary.set("quasi_steady_time_s", quasi_time_s);

    Ok(PhaseResult {
        phase,
        history: rec.history,
        summary,
        end,
        warnings,
        solver: SolverStats {
            rhs_evaluations: stats.rhs_evaluations,
        },
    })
}

fn add_stats(total: &mut ode::Stats, s: &ode::Stats) {
    total.rhs_evaluations += s.rhs_evaluations;
    total.accepted_steps += s.accepted_steps;
    total.rejected_steps += s.rejected_steps;
}

fn planar_end_state(t: f64, y: &[f64; STATE_LEN], start: &FlightState) -> FlightState {
    let mut y6 = [0.0; planar::N];
    y6.copy_from_slice(&y[..planar::N]);
    FlightState {
        crossrange_m: y[CROSS],
        booster: None,
        ..planar::from_state(t, &y6, start)
    }
}
