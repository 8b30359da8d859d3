//! The descent under drag and main parachutes to splashdown (the paper's TRAJDIN, §8, Fig 10).
//!
//! Model. The platform is the planar rigid body of the atmospheric phases
//! ([`crate::dynamics::planar`], state `[x, h, u, w, θ, ω]`, the paper's eqs 13-15 and 18 with the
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
//! Under `[dynamics] model = "six_dof"` the same driver flies the rigid body in three
//! dimensions under the risers (`riser3d`: the attachment points body-fixed 3-vectors, the 3-D
//! wind, the added-mass system with the full inertia tensor; no crossrange point mass); its
//! settled model is the planar body's slow manifold in the vertical plane of the body's swing
//! (`settled3d`). docs/models.md (Descent in three dimensions).
//!
//! Units SI, angles in radians; history columns and summary keys carry their units.
//!
//! Layout: `params` (the public parameters), `canopy` (each parachute's inflation schedule and
//! status; the attached canopies of a segment), `triggers` (trigger conditions, their firing
//! in cascades, the levels a segment waits for, the event list of both models), `body` (what
//! the driver reads of a model, `DescentBody<N>`), `riser` (the planar right-hand side: risers
//! and added mass), `riser3d` (the same on the rigid body in three dimensions), `quasi_steady`
//! (the slow manifold), `settled3d` (the slow manifold of the rigid body in three dimensions),
//! `settle` (the settle watch of a full-model segment), `recorder` (history rows, peak loads),
//! `summary`.
//! [`run`] fires the due triggers, plans a segment, flies it with the full or the
//! quasi-steady model, and repeats to the ground.

mod body;
mod canopy;
mod params;
mod quasi_steady;
mod recorder;
mod riser;
mod riser3d;
mod settle;
mod settled3d;
mod summary;
mod triggers;

pub use params::{
    AfterEvent, Attachment, ChuteEvent, DescentParams, ParachuteSpec, PlatformAero, SettledModel,
    Trigger,
};

use body::DescentBody;
use canopy::{Attached, ChuteRun};
use quasi_steady::{
    QUASI_HISTORY_SPACING_S, QUASI_MAX_STEP_S, QUASI_STEADY_LIMIT, SETTLE_TOLERANCE_MAX,
    SETTLE_TOLERANCE_MIN, Shape,
};
use recorder::DescentRecorder;
use riser::{At, DescentDynamics, same_state};
pub use riser::{CROSS, CROSS_V, STATE_LEN};
use riser3d::DescentDynamics3d;
use settle::{SWING_CENTER_ZERO_RAD, SettleWatch};
use triggers::{DescentEvent, EPS_ALTITUDE_M, EPS_TIME_S, Levels, Now, TriggerFunctions, fire_due};

use crate::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
use crate::atmosphere::Atmosphere;
use crate::dynamics::DynamicsModel;
use crate::dynamics::rigid_body::platform_inertia;
use crate::environment::Environment;
use crate::error::{FailureState, ModelFailure, SimError};
use crate::history::HistoryMode;
use crate::ode::{self, Direction, Event, Output, Termination};
use crate::phase::{PhaseContext, PhaseName, PhaseResult, SolverStats};
use crate::state::FlightState;
use std::cell::Cell;

/// Most parachutes a descent can carry (fixed-size arrays keep the right-hand side free of
/// heap allocation).
pub const MAX_PARACHUTES: usize = 8;

const PHASE: PhaseName = PhaseName::Descent;

/// Which model integrates the current segment.
#[derive(Clone, Copy, Debug)]
enum Mode {
    Full,
    QuasiSteady(Shape),
}

/// Runs the descent phase from `start` (the previous phase's end state, or
/// `[descent.initial]`). Ends when the altitude reaches the ground altitude.
pub fn run(
    phase_ctx: &PhaseContext<'_>,
    params: &DescentParams,
    start: &FlightState,
) -> Result<PhaseResult, SimError> {
    let start = *start;
    check_start(params, &start)?;
    let mut warnings = Vec::new();
    let no_aero = no_aerodynamics();
    let aero = platform_aerodynamics(params, phase_ctx.aero, &mut warnings);
    let platform = phase_ctx.platform;
    let aero_on = aero.is_some();
    let aero = aero.unwrap_or(&no_aero);
    match phase_ctx.dynamics {
        DynamicsModel::Planar => {
            let model = DescentDynamics::new(
                phase_ctx.environment,
                platform,
                aero,
                aero_on,
                params.ground_altitude_m,
            );
            fly(phase_ctx, params, &start, &model, warnings)
        }
        DynamicsModel::SixDof => {
            let inertia = platform_inertia(platform).map_err(|e| {
                model_error(
                    start.time_s,
                    ModelFailure::InvalidInertia { why: e.message() },
                    &start,
                )
            })?;
            let model = DescentDynamics3d::new(
                phase_ctx.environment,
                platform,
                aero,
                aero_on,
                inertia,
                params.ground_altitude_m,
            );
            fly(phase_ctx, params, &start, &model, warnings)
        }
    }
}

/// Flies the descent with the model `model` from `start` (checked).
fn fly<const N: usize, M: DescentBody<N>>(
    phase_ctx: &PhaseContext<'_>,
    params: &DescentParams,
    start: &FlightState,
    model: &M,
    warnings: Vec<String>,
) -> Result<PhaseResult, SimError> {
    let start = *start;
    let platform = phase_ctx.platform;
    let ctx = Context {
        environment: phase_ctx.environment,
        params,
        model,
        options: integrator_options(*phase_ctx.integrator, params),
        start,
    };
    let mut flight = Flight::start(&ctx, platform.length_m - platform.cg_from_nose_m);
    loop {
        let jump = flight.fire_triggers(&ctx);
        let plan = flight.plan_segment(&ctx);
        let termination = match flight.mode {
            Mode::Full => flight.fly_full(&ctx, &plan, jump)?,
            Mode::QuasiSteady(shape) => flight.fly_quasi_steady(&ctx, &plan, shape)?,
        };
        if flight.segment_ended(&ctx, termination)? {
            break;
        }
    }
    // The last segment's samples: its last local maximum is refined only now.
    flight.rec.break_windows();
    let end = model.flight_state(flight.t, &flight.y, &start);
    let summary = summary::summary(&summary::Outcome {
        chutes: &params.parachutes,
        runs: &flight.runs,
        rec: &flight.rec,
        start: &start,
        t: flight.t,
        end: model.motion(&flight.y),
        mass_kg: platform.mass_kg,
        alpha_end_rad: model.air_angles(&flight.y).1,
        settling_aoa_rad: params.settling_aoa_rad,
        settle_entries: &flight.settle_entries,
        quasi_time_s: flight.quasi_time_s,
    });
    Ok(PhaseResult {
        phase: PHASE,
        history: flight.rec.history,
        summary,
        end,
        warnings,
        solver: SolverStats {
            rhs_evaluations: flight.stats.rhs_evaluations,
        },
    })
}

/// A failure of the model at `time_s` in the state `state`.
fn model_error(time_s: f64, reason: ModelFailure, state: &FlightState) -> SimError {
    SimError::Model {
        phase: PHASE,
        time_s,
        reason,
        state: FailureState::flight(*state),
    }
}

/// The parachutes fit the fixed-size arrays and the start is above the ground.
fn check_start(params: &DescentParams, start: &FlightState) -> Result<(), SimError> {
    if params.parachutes.len() > MAX_PARACHUTES {
        return Err(model_error(
            start.time_s,
            ModelFailure::TooManyParachutes {
                max: MAX_PARACHUTES,
            },
            start,
        ));
    }
    if start.altitude_m <= params.ground_altitude_m {
        return Err(model_error(
            start.time_s,
            ModelFailure::StartBelowGround {
                start_altitude_m: start.altitude_m,
                ground_altitude_m: params.ground_altitude_m,
            },
            start,
        ));
    }
    Ok(())
}

/// No aerodynamics (activation altitude −∞ switches it off).
fn no_aerodynamics() -> Aerodynamics {
    Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: 0.0,
            cp_behind_cg_m: 0.0,
            reference_length_m: 1.0,
            axial_vs_mach: vec![(0.0, 0.0)],
        }),
        damping: PitchDamping::None,
        activation_altitude_m: f64::NEG_INFINITY,
    }
}

/// The platform's aerodynamics during the descent: the mission's `aero` when on (with a
/// warning when the scenario has none), else none.
fn platform_aerodynamics<'a>(
    params: &DescentParams,
    aero: Option<&'a Aerodynamics>,
    warnings: &mut Vec<String>,
) -> Option<&'a Aerodynamics> {
    if params.platform_aero != PlatformAero::On {
        return None;
    }
    if aero.is_none() {
        warnings.push(
            "descent: the scenario has no [aero]; the platform has no aerodynamics".to_string(),
        );
    }
    aero
}

/// The mission's integrator settings with the phase's overrides.
fn integrator_options(mut options: ode::Options, params: &DescentParams) -> ode::Options {
    if let Some(r) = params.rtol {
        options.rtol = r;
    }
    if let Some(a) = params.atol {
        options.atol = a;
    }
    if let Some(h) = params.max_step_s {
        options.h_max = options.h_max.min(h);
    }
    options
}

/// What a descent run reads and does not change.
struct Context<'a, M> {
    environment: &'a Environment,
    params: &'a DescentParams,
    model: &'a M,
    options: ode::Options,
    start: FlightState,
}

impl<M> Context<'_, M> {
    /// The settling tolerance κ ([`SETTLE_TOLERANCE_MIN`]).
    fn kappa(&self) -> f64 {
        (100.0 * self.options.rtol).clamp(SETTLE_TOLERANCE_MIN, SETTLE_TOLERANCE_MAX)
    }

    /// The end of the phase's time budget, s.
    fn t_end(&self) -> f64 {
        self.start.time_s + self.params.max_duration_s
    }

    /// The integrator's output grid for the history mode.
    fn output(&self) -> Output {
        match self.params.history {
            HistoryMode::Interval(dt) => Output::Interval(dt),
            _ => Output::EveryStep,
        }
    }

    fn record(&self) -> bool {
        self.params.history.records()
    }
}

/// One segment: the attached canopies, the trigger levels it waits for, and its integrator
/// settings.
struct Plan {
    attached: Attached,
    levels: Levels,
    options: ode::Options,
}

/// The run's progress: time and state, the parachutes, the recorder, the counters.
struct Flight<const N: usize> {
    t: f64,
    y: [f64; N],
    runs: Vec<ChuteRun>,
    rec: DescentRecorder,
    stats: ode::Stats,
    /// The last entry of α into the settled band in each full-model segment, s.
    settle_entries: Vec<f64>,
    segments: usize,
    mode: Mode,
    quasi_time_s: f64,
}

impl<const N: usize> Flight<N> {
    /// The start of the run: every parachute stowed (risers attached at the base,
    /// `base_behind_cg_m` behind the CG, unless the attachment says otherwise).
    fn start<M: DescentBody<N>>(ctx: &Context<M>, base_behind_cg_m: f64) -> Self {
        let (params, start) = (ctx.params, &ctx.start);
        let base_behind = base_behind_cg_m.max(0.0);
        Self {
            t: start.time_s,
            y: ctx.model.state_of(start),
            runs: params
                .parachutes
                .iter()
                .map(|c| ChuteRun::stowed(c, base_behind))
                .collect(),
            rec: DescentRecorder::new(
                &params.parachutes,
                params.history,
                params.max_duration_s,
                start.time_s,
                (start.downrange_m, start.crossrange_m),
                M::SPATIAL,
            ),
            stats: ode::Stats::default(),
            settle_entries: Vec::new(),
            segments: 0,
            mode: Mode::Full,
            quasi_time_s: 0.0,
        }
    }

    /// Fires every trigger that holds now; a new configuration is integrated by the full
    /// model. Returns whether the next segment's first sample is a new one (the run's first,
    /// or the loads jumped).
    fn fire_triggers<M: DescentBody<N>>(&mut self, ctx: &Context<M>) -> bool {
        let (airspeed, _) = ctx.model.air_angles(&self.y);
        let motion = ctx.model.motion(&self.y);
        let rho = ctx.environment.atmosphere.density_kg_m3(motion.altitude_m);
        let now = Now::new(self.t, ctx.start.time_s, motion.altitude_m, airspeed, rho);
        let fired = fire_due(&ctx.params.parachutes, &mut self.runs, &now, &motion);
        if fired.changed {
            self.mode = Mode::Full;
        }
        // Every segment boundary is a kink or a jump of the loads: no fit across it.
        self.rec.break_windows();
        self.segments == 0 || fired.jump
    }

    /// The next segment's canopies, levels and integrator settings.
    fn plan_segment<M: DescentBody<N>>(&mut self, ctx: &Context<M>) -> Plan {
        let t = self.t;
        let attached = Attached::at(&self.runs, t, ctx.options.h_max);
        let mut levels = Levels::pending(&ctx.params.parachutes, &self.runs, ctx.start.time_s);
        let tol_t = EPS_TIME_S * t.abs().max(1.0);
        let t_next = levels.time_s.min(attached.next_stage_s);
        levels.time_s = if t_next > t + tol_t {
            t_next
        } else {
            f64::INFINITY
        };
        if !self.may_settle(ctx, &attached) {
            self.mode = Mode::Full;
        }
        let mut options = ctx
            .options
            .with_evaluations_used(self.stats.rhs_evaluations);
        options.h_max = attached.h_max;
        if let Some(m) = ctx.params.integrator_method {
            // An inflation stage's steps are capped at t_f/20 (for the opening load's
            // maximum), where the higher order buys nothing and DOP853 costs twice DOPRI5.
            options.method = if attached.any_inflating {
                ode::Method::Dopri5
            } else {
                m
            };
        }
        Plan {
            attached,
            levels,
            options,
        }
    }

    /// Whether the quasi-steady model may take over in this configuration: it is the chosen
    /// settled model, the model has its slow manifold and every attached canopy is open.
    fn may_settle<M: DescentBody<N>>(&self, ctx: &Context<M>, attached: &Attached) -> bool {
        ctx.params.settled_model == SettledModel::QuasiSteady
            && ctx.model.has_slow_manifold()
            && attached.seg.n > 0
            && attached.all_open
    }

    /// Counts the segment that ended with `termination`; true at the ground. Fails when the
    /// time budget ran out or the configuration changes without end.
    fn segment_ended<M: DescentBody<N>>(
        &mut self,
        ctx: &Context<M>,
        termination: Termination<DescentEvent>,
    ) -> Result<bool, SimError> {
        self.segments += 1;
        match termination {
            Termination::Event {
                name: DescentEvent::Ground,
                ..
            } => return Ok(true),
            Termination::Event { .. } => {}
            Termination::EndTime => {
                let s = ctx.model.flight_state(self.t, &self.y, &ctx.start);
                return Err(model_error(
                    self.t,
                    ModelFailure::NoSplashdown {
                        max_duration_s: ctx.params.max_duration_s,
                    },
                    &s,
                ));
            }
        }
        if self.segments > 64 + 8 * ctx.params.parachutes.len() {
            let s = ctx.model.flight_state(self.t, &self.y, &ctx.start);
            return Err(model_error(self.t, ModelFailure::TriggerLoop, &s));
        }
        Ok(false)
    }

    /// The settled shape of a full-model segment's configuration (force area, equilibrium α)
    /// when the quasi-steady model may take over, for the settle check; and the centre of the
    /// swing for the settle watch's ω: the settled angle of attack of a configuration with
    /// every canopy open (a symmetric system's is 0 to Newton's tolerance, taken as 0), else 0.
    fn settle_reference<M: DescentBody<N>>(
        &self,
        ctx: &Context<M>,
        plan: &Plan,
    ) -> (Option<Shape>, f64) {
        let (model, seg) = (ctx.model, &plan.attached.seg);
        let learn = || model.settled_shape(self.t, &self.y, seg, model.air_angles(&self.y).1);
        let shape = self.may_settle(ctx, &plan.attached).then(learn);
        let center = if seg.n > 0 && plan.attached.all_open {
            let a_eq = shape.map_or_else(|| learn().alpha_rad, |s| s.alpha_rad);
            if a_eq.abs() < SWING_CENTER_ZERO_RAD {
                0.0
            } else {
                a_eq
            }
        } else {
            0.0
        };
        (shape, center)
    }

    /// Integrates a segment with the full model, from a configuration change (`jump`: its
    /// first sample is a new one) to the next event; the settle event hands over to the
    /// quasi-steady model.
    fn fly_full<M: DescentBody<N>>(
        &mut self,
        ctx: &Context<M>,
        plan: &Plan,
        jump: bool,
    ) -> Result<Termination<DescentEvent>, SimError> {
        let (seg_shape, swing_center) = self.settle_reference(ctx, plan);
        let model = ctx.model;
        let seg = &plan.attached.seg;
        let record = ctx.record();
        let output = ctx.output();
        let kappa = ctx.kappa();
        // The air angles at the latest state asked for (the settle event, the triggers and
        // the history sample all want them at each step end), and the parts of the latest
        // right-hand-side evaluation (DOPRI5 evaluates its last stage at the step end point:
        // the step-end sample reuses it).
        let last_angles: Cell<Option<At<(f64, f64), N>>> = Cell::new(None);
        let last_rhs: Cell<Option<At<M::Parts, N>>> = Cell::new(None);
        let air_angles = |y: &[f64; N]| {
            // keyed on the state alone (t = 0): the angles do not depend on time
            At::get(&last_angles, 0.0, y).unwrap_or_else(|| {
                // At a step end the last right-hand side was evaluated at this state (FSAL):
                // its wind and airspeed are the ones air_angles would compute.
                let value = match last_rhs.get().filter(|a| same_state(&a.y, y)) {
                    Some(a) => model.air_angles_in(y, &a.value),
                    None => model.air_angles(y),
                };
                last_angles.set(Some(At {
                    t: 0.0,
                    y: *y,
                    value,
                }));
                value
            })
        };
        let altitude = |y: &[f64; N]| model.altitude_m(y);
        let airspeed = |y: &[f64; N]| air_angles(y).0;
        let triggers = TriggerFunctions {
            levels: plan.levels,
            ground_m: ctx.params.ground_altitude_m,
            atmosphere: &ctx.environment.atmosphere,
            altitude: &altitude,
            airspeed: &airspeed,
        };
        let trigger_fns = triggers.functions();
        let quasi_fn = |_t: f64, y: &[f64; N]| match &seg_shape {
            Some(shape) => model.settle_metric(y, air_angles(y), shape, kappa) - 1.0,
            None => 1.0,
        };
        let events = triggers.events(
            &trigger_fns,
            [(
                Event::stop(DescentEvent::QuasiSteady, &quasi_fn, Direction::Falling),
                seg_shape.is_some(),
            )],
        );
        let mut first = true;
        let rhs = |t: f64, y: &[f64; N], dy: &mut [f64; N]| {
            let value = model.derivatives(t, y, seg, dy);
            last_rhs.set(Some(At { t, y: *y, value }));
        };
        let rec = &mut self.rec;
        let observer = |ts: f64, ys: &[f64; N], fill: bool| {
            // The first sample of a segment repeats the last of the previous one unless the
            // configuration jumped there.
            if !fill && std::mem::take(&mut first) && !jump {
                return;
            }
            let e = match At::get(&last_rhs, ts, ys) {
                Some(parts) => {
                    let alpha = record.then(|| air_angles(ys).1);
                    model.sample_eval(ts, ys, seg, &parts, alpha)
                }
                None => model.evaluate(ts, ys, seg),
            };
            rec.sample(ts, &model.motion(ys), &e, seg, false, fill);
        };
        let fill_rows = record && matches!(output, Output::EveryStep);
        let alpha_of = |y: &[f64; N]| air_angles(y).1;
        let mut watch = SettleWatch::new(
            observer,
            alpha_of,
            ctx.params.settling_aoa_rad,
            &self.y,
            fill_rows,
            swing_center,
        );
        let sol = ode::integrate_observed(
            rhs,
            self.t,
            self.y,
            ctx.t_end(),
            &events,
            &plan.options,
            output,
            &mut watch,
        )
        .map_err(integration_error)?;
        add_stats(&mut self.stats, &sol.stats);
        let stats = &mut self.stats;
        let retake = |t: f64, y: &[f64; N], dy: &mut [f64; N]| {
            stats.rhs_evaluations += 1;
            model.derivatives(t, y, seg, dy);
        };
        let located = watch
            .locate_last(retake, plan.options.method, plan.options.event_tolerance_s)
            .map_err(integration_error)?;
        self.settle_entries.extend(located);
        self.t = sol.t;
        self.y = sol.y;
        if let Termination::Event {
            name: DescentEvent::QuasiSteady,
            ..
        } = sol.termination
        {
            let alpha0 = seg_shape.map_or(0.0, |s| s.alpha_rad);
            if let Some(shape) = model.quasi_entry(self.t, &self.y, seg, alpha0) {
                self.mode = Mode::QuasiSteady(shape);
            }
        }
        Ok(sol.termination)
    }

    /// Integrates a segment on the slow manifold of `shape` down to the next event: a trigger,
    /// the end of the manifold's validity, its floor above a singular wind layer, or the
    /// wind profile's top (after which it goes on with the same shape).
    fn fly_quasi_steady<M: DescentBody<N>>(
        &mut self,
        ctx: &Context<M>,
        plan: &Plan,
        shape: Shape,
    ) -> Result<Termination<DescentEvent>, SimError> {
        let body = ctx.model;
        // Every model of the driver has a slow manifold ([`Self::may_settle`]); one without
        // would go on with its full model.
        let Some(model) = body.slow_model() else {
            self.mode = Mode::Full;
            return Ok(Termination::Event {
                index: usize::MAX,
                name: DescentEvent::QuasiSteadyInvalid,
            });
        };
        let seg = &plan.attached.seg;
        let ground = ctx.params.ground_altitude_m;
        let h_now = body.altitude_m(&self.y);
        let z0 = body.slow_state(&self.y);
        let full = |z: &[f64; 3]| body.on_manifold(z, &shape);
        let altitude = |z: &[f64; 3]| model.slow_altitude_m(z);
        let airspeed = |z: &[f64; 3]| body.air_angles(&full(z)).0;
        let triggers = TriggerFunctions {
            levels: plan.levels,
            ground_m: ground,
            atmosphere: &ctx.environment.atmosphere,
            altitude: &altitude,
            airspeed: &airspeed,
        };
        let trigger_fns = triggers.functions();
        // Capped at 1 (every metric above it is as invalid): the metric is infinite where the
        // manifold does not exist and an event function must stay finite.
        let valid_fn = |_t: f64, z: &[f64; 3]| {
            model.slow(altitude(z), &shape).metric.min(1.0) - QUASI_STEADY_LIMIT
        };
        // The manifold's validity floor, and the wind's next kink below (a power law's top, a
        // data profile's level: the shear lag jumps there) between it and here: no step crosses
        // either (the model stops at the floor, and goes on from the kink).
        let floor = model.validity_floor(&shape, h_now);
        let wind_top = ctx
            .environment
            .wind
            .next_kink_below_m(h_now - EPS_ALTITUDE_M - ground)
            .map(|z_top| ground + z_top)
            .filter(|&h| h < h_now - EPS_ALTITUDE_M && h > floor);
        let floor_fn = |_t: f64, z: &[f64; 3]| altitude(z) - floor;
        let top_fn = |_t: f64, z: &[f64; 3]| wind_top.map_or(1.0, |h| altitude(z) - h);
        let events = triggers.events(
            &trigger_fns,
            [
                (
                    Event::stop(
                        DescentEvent::QuasiSteadyInvalid,
                        &valid_fn,
                        Direction::Rising,
                    ),
                    true,
                ),
                (
                    Event::stop(
                        DescentEvent::QuasiSteadyFloor,
                        &floor_fn,
                        Direction::Falling,
                    ),
                    floor.is_finite(),
                ),
                (
                    Event::stop(DescentEvent::WindTop, &top_fn, Direction::Falling),
                    wind_top.is_some(),
                ),
            ],
        );
        let mut first = true;
        let rhs = |_t: f64, z: &[f64; 3], dz: &mut [f64; 3]| {
            body.slow_derivatives(z, &shape, floor, dz);
        };
        let rec = &mut self.rec;
        let observer = |ts: f64, zs: &[f64; 3]| {
            if std::mem::take(&mut first) {
                return;
            }
            let ys = full(zs);
            let e = body.evaluate(ts, &ys, seg);
            rec.sample(ts, &body.motion(&ys), &e, seg, true, false);
        };
        let t_start = self.t;
        // The slow manifold's steps are tens of seconds long: a recorded history gets a row
        // at least every QUASI_HISTORY_SPACING_S there.
        let output = match ctx.output() {
            Output::EveryStep if ctx.record() => Output::Interval(QUASI_HISTORY_SPACING_S),
            o => o,
        };
        let mut slow_options = plan.options;
        slow_options.h_max = slow_options.h_max.min(QUASI_MAX_STEP_S);
        let sol = ode::integrate(
            rhs,
            self.t,
            z0,
            ctx.t_end(),
            &events,
            &slow_options,
            output,
            observer,
        )
        .map_err(integration_error)?;
        add_stats(&mut self.stats, &sol.stats);
        self.t = sol.t;
        self.y = full(&sol.y);
        self.quasi_time_s += self.t - t_start;
        // The model goes on below the wind's top with the same shape; whatever else stopped
        // it, the full model takes over (a trigger changes the configuration, the manifold's
        // validity ends, the ground ends the phase).
        self.mode = match sol.termination {
            Termination::Event {
                name: DescentEvent::WindTop,
                ..
            } => Mode::QuasiSteady(shape),
            _ => Mode::Full,
        };
        Ok(sol.termination)
    }
}

fn integration_error(source: ode::OdeError) -> SimError {
    SimError::Integration {
        phase: PHASE,
        source,
    }
}

fn add_stats(total: &mut ode::Stats, s: &ode::Stats) {
    total.rhs_evaluations += s.rhs_evaluations;
    total.accepted_steps += s.accepted_steps;
    total.rejected_steps += s.rejected_steps;
}
