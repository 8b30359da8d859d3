//! The restrainer's event loop: integrates regime by regime, resolving the contacts, until
//! release, stall or the time budget.

use super::{
    EndReason, HISTORY_COLUMNS, N, Outcome, Regime, RestrainerDynamics, RestrainerModel,
    RestrainerParams,
};
use crate::dynamics::two_body;
use crate::error::{FailureState, ModelFailure, SimError};
use crate::history::History;
use crate::ode::{self, Direction, Event, EventAction, EventId, Output, Termination};
use crate::phase::PhaseName;
use crate::phase::contact::{self, Contact, PAIRS};
use crate::phase::microgravity;
use crate::state::wrapped_deg;

/// Longest step while the bodies are within reach of each other, s: at the relative speeds
/// here (below 1 m/s) a corner moves at most a centimetre a step, so that a contact is not
/// stepped over (the closest-approach events catch the rest).
const NEAR_STEP_S: f64 = 0.01;
/// Most regime changes before the phase fails.
const MAX_SEGMENTS: usize = 100_000;
/// Below this cord rate (m/s) a segment is taken to start at a maximum of the extension (the
/// rates here are ~1e-2 m/s; the state is accurate to ~1e-9).
const PEAK_RATE_FLOOR_M_S: f64 = 1e-9;

/// A boxed event function of the restrainer state.
type EventFn<'a> = Box<dyn Fn(f64, &[f64; N]) -> f64 + 'a>;

/// The restrainer's integrator events.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum RestrainerEvent {
    /// The torn length reaches l_R: the cord is torn through.
    Release,
    /// The relative velocity falls to zero while the cord tears (paper model).
    Stall,
    /// The slack cord's extension rises through zero.
    Taut,
    /// A maximum of the extension (its rate falling through zero) in slack or elastic flight.
    ExtensionPeak,
    /// The elastic cord's extension falls through zero.
    Slack,
    /// The elastic tension reaches F_R: the cord starts tearing.
    Tear,
    /// The tearing cord's rate falls through zero: elastic unloading.
    Unload,
    /// After release: the bodies' clearance rises through zero.
    Clear,
    /// After release: the CG distance's rate rises through zero (closest approach).
    Closest,
    /// A corner's penetration falls below its floor.
    Contact,
    /// A pair's closest approach (its normal rate rising through zero).
    ClosestCorner,
    /// The bodies move out of each other's reach.
    OutOfReach,
    /// The bodies come within each other's reach.
    Reach,
    /// A corner let below the surface is out again.
    CornerOut,
    /// The platform's pitch rate ω_p passes through zero (recorded).
    PitchRateZero,
    /// The platform's pitch rate has an extremum, ω̇_p = 0 (recorded).
    PitchRateExtremum,
}

impl EventId for RestrainerEvent {
    fn name(self) -> &'static str {
        match self {
            Self::Release => "release",
            Self::Stall => "stall",
            Self::Taut => "taut",
            Self::ExtensionPeak => "extension_peak",
            Self::Slack => "slack",
            Self::Tear => "tear",
            Self::Unload => "unload",
            Self::Clear => "clear",
            Self::Closest => "closest",
            Self::Contact => "contact",
            Self::ClosestCorner => "closest_corner",
            Self::OutOfReach => "out_of_reach",
            Self::Reach => "reach",
            Self::CornerOut => "corner_out",
            Self::PitchRateZero => "omega_p_zero",
            Self::PitchRateExtremum => "omega_p_extremum",
        }
    }
}

/// The error of a contact the event loop could not resolve: pair `k` found `depth` inside.
fn unresolved_contact(t: f64, y: &[f64; N], k: usize, depth: f64) -> SimError {
    model_error(
        t,
        y,
        ModelFailure::UnresolvedContact {
            platform_corner: k < 4,
            depth_m: -depth,
        },
    )
}

/// The restrainer's model failure `reason` at (t, y).
fn model_error(t: f64, y: &[f64; N], reason: ModelFailure) -> SimError {
    SimError::Model {
        phase: PhaseName::Restrainer,
        time_s: t,
        reason,
        state: FailureState::Vector(y.to_vec()),
    }
}

/// The regime the cord is in at `y`, from its extension and rate (tether), or whether it tears
/// (paper).
fn classify(model: &RestrainerDynamics<'_>, y: &[f64; N]) -> Regime {
    match model.kind {
        RestrainerModel::Paper => {
            if RestrainerDynamics::relative_velocity(y) > 0.0
                && model.torn_length_m(y) < model.tear_length_m
            {
                Regime::Tearing
            } else {
                Regime::Slack
            }
        }
        RestrainerModel::Tether => {
            let e = model.extension(y);
            if e > 0.0 && model.stiffness_n_m * e >= model.force_n {
                Regime::Tearing
            } else if e > 0.0 || (e == 0.0 && model.cord_rate(y) > 0.0) {
                Regime::Elastic
            } else {
                Regime::Slack
            }
        }
    }
}

/// The event loop: integrates regime by regime from (t0, y0) until release, stall (paper) or
/// `params.max_duration_s`.
pub fn simulate(
    model: &RestrainerDynamics<'_>,
    params: &RestrainerParams,
    options: &ode::Options,
    y0: [f64; N],
    t0: f64,
    mated_cg_distance_m: f64,
    experiment_distance_m: f64,
) -> Result<Outcome, SimError> {
    let phase = PhaseName::Restrainer;
    let t_limit = t0 + params.max_duration_s;
    let mut t = t0;
    let mut y = y0;
    let mut regime = classify(model, &y);
    let rows = (params.max_duration_s / params.output_interval_s) as usize;
    let mut history = History::with_capacity(&HISTORY_COLUMNS, rows);
    let mut omega_min = f64::INFINITY;
    let mut tear_work = 0.0;
    let end_reason;
    let mut segments = 0;
    let mut rhs_evaluations = 0;

    let extension = |_t: f64, y: &[f64; N]| model.extension(y);
    let k = model.stiffness_n_m;
    let f_r = model.force_n;
    let tear = move |_t: f64, y: &[f64; N]| k * model.extension(y) - f_r;
    let unload = |_t: f64, y: &[f64; N]| model.cord_rate(y);
    let l_r = model.tear_length_m;
    let release = move |_t: f64, y: &[f64; N]| model.torn_length_m(y) - l_r;
    let stall = |_t: f64, y: &[f64; N]| RestrainerDynamics::relative_velocity(y);
    let omega = |_t: f64, y: &[f64; N]| two_body::platform(y).rate_rad_s;
    // In slack and elastic flight: the extension's local maxima (its rate falling through
    // zero). A brief re-tautening (or a brief excursion past the tearing load) can put both
    // sign changes of "taut" (or "tear") inside one step, where they cancel; the maximum
    // between them cannot hide that way. At a maximum past the threshold the segment is flown
    // again from its start with steps of at most 1/16 of its length (then 1/16 of that, ...)
    // until the event is seen.
    let peak = |_t: f64, y: &[f64; N]| model.cord_rate(y);
    // (t, y, history rows, omega_min) at the start of the current slack or elastic segment,
    // and the step cap of a retry
    let mut segment_start: Option<(f64, [f64; N], usize, f64, f64)> = None;
    let mut h_cap: Option<f64> = None;
    // Contact (tether): each pair's event fires when its penetration falls below its floor
    // (0, or a little below a corner that was left resting on a side).
    let tether = model.kind == RestrainerModel::Tether;
    let c = model.contact;
    let mut floor = [0.0; PAIRS];
    if tether {
        // corners that start inside the other body (a start state that does not fit the
        // outlines) may come out, but not go deeper
        for (k, f) in floor.iter_mut().enumerate() {
            *f = c.depth(k, &y).min(0.0);
        }
    }
    // a retry of a segment in which a corner went in and out between two steps: the step cap
    let mut contact_cap: Option<f64> = None;
    // Pairs whose closest-approach event stopped the integration at a jump of their rate (the
    // touched side of the outline changing) rather than at a minimum: not re-armed until time
    // moves on, so that the jump is not found again at once.
    let mut skip_approach = [false; PAIRS];
    let mut skip_time = f64::NAN;
    let mut last_event: Option<RestrainerEvent> = None;
    let mut resting_impacts = 0;
    let mut impacts = Vec::new();
    let mut min_depth = if tether {
        c.min_depth(&y).max(0.0)
    } else {
        f64::INFINITY
    };
    let mut release_time_s = None;
    let clear = move |_t: f64, y: &[f64; N]| c.clearance(y);
    let closest = |_t: f64, y: &[f64; N]| Contact::distance_rate(y);

    if model.kind == RestrainerModel::Paper && regime != Regime::Tearing {
        end_reason = EndReason::Stall;
        omega_min = two_body::platform(&y).rate_rad_s.abs();
    } else {
        loop {
            segments += 1;
            if segments > MAX_SEGMENTS {
                return Err(model_error(
                    t,
                    &y,
                    ModelFailure::TooManyRegimeChanges {
                        limit: MAX_SEGMENTS,
                        last_event: last_event.map_or("none", EventId::name),
                    },
                ));
            }
            let reg = regime;
            let omega_dot = move |_t: f64, y: &[f64; N]| model.loads(reg, y).torque_p;
            let mut events: Vec<Event<'_, N, RestrainerEvent>> = Vec::with_capacity(6 + PAIRS);
            let stop = |name, function, direction| Event {
                name,
                function,
                direction,
                action: EventAction::Stop,
            };
            match (model.kind, regime) {
                (RestrainerModel::Paper, _) => {
                    events.push(stop(RestrainerEvent::Release, &release, Direction::Rising));
                    events.push(stop(RestrainerEvent::Stall, &stall, Direction::Falling));
                }
                (RestrainerModel::Tether, Regime::Slack) => {
                    events.push(stop(RestrainerEvent::Taut, &extension, Direction::Rising));
                    // a segment that starts at a maximum (after "unload" or a peak) would
                    // find it again at once: no guard there
                    if model.cord_rate(&y).abs() > PEAK_RATE_FLOOR_M_S {
                        events.push(stop(
                            RestrainerEvent::ExtensionPeak,
                            &peak,
                            Direction::Falling,
                        ));
                    }
                    if segment_start.is_none() {
                        segment_start = Some((t, y, history.len(), omega_min, min_depth));
                    }
                }
                (RestrainerModel::Tether, Regime::Elastic) => {
                    events.push(stop(RestrainerEvent::Slack, &extension, Direction::Falling));
                    events.push(stop(RestrainerEvent::Tear, &tear, Direction::Rising));
                    // a segment that starts at a maximum (after "unload" or a peak) would
                    // find it again at once: no guard there
                    if model.cord_rate(&y).abs() > PEAK_RATE_FLOOR_M_S {
                        events.push(stop(
                            RestrainerEvent::ExtensionPeak,
                            &peak,
                            Direction::Falling,
                        ));
                    }
                    if segment_start.is_none() {
                        segment_start = Some((t, y, history.len(), omega_min, min_depth));
                    }
                }
                (RestrainerModel::Tether, Regime::Tearing) => {
                    events.push(stop(RestrainerEvent::Unload, &unload, Direction::Falling));
                    events.push(stop(RestrainerEvent::Release, &release, Direction::Rising));
                }
                (RestrainerModel::Tether, Regime::Released) => {
                    events.push(stop(RestrainerEvent::Clear, &clear, Direction::Rising));
                    events.push(stop(RestrainerEvent::Closest, &closest, Direction::Rising));
                }
            }
            let contact_fns: Vec<EventFn<'_>> = if tether {
                (0..PAIRS)
                    .map(|k| {
                        let f = floor[k];
                        Box::new(move |_t: f64, y: &[f64; N]| c.depth(k, y) - f) as Box<_>
                    })
                    .collect()
            } else {
                Vec::new()
            };
            for f in &contact_fns {
                events.push(stop(RestrainerEvent::Contact, &**f, Direction::Falling));
            }
            // Each pair's closest approach (its normal rate rising through zero): a corner that
            // went in and out between two steps shows there as a depth below its floor.
            // Only while the bodies are within reach (a "reach" event restarts the integration
            // when they come within it), and not for a pair that starts at such a minimum (it
            // would be found again at once).
            // (hysteresis: right after crossing the reach, on the side it crossed to)
            let near = tether
                && match last_event {
                    Some(RestrainerEvent::OutOfReach) => false,
                    Some(RestrainerEvent::Reach) => true,
                    _ => c.clearance(&y) < 0.0,
                };
            if skip_time.to_bits() != t.to_bits() {
                skip_approach = [false; PAIRS];
            }
            let approach_pairs: Vec<usize> = (0..PAIRS)
                .filter(|k| {
                    near && !skip_approach[*k]
                        && c.normal_velocity(*k, &y).0.abs() > PEAK_RATE_FLOOR_M_S
                })
                .collect();
            let approach_start = events.len();
            let approach_fns: Vec<EventFn<'_>> = approach_pairs
                .iter()
                .map(|&k| {
                    Box::new(move |_t: f64, y: &[f64; N]| c.normal_velocity(k, y).0) as Box<_>
                })
                .collect();
            for f in &approach_fns {
                events.push(stop(
                    RestrainerEvent::ClosestCorner,
                    &**f,
                    Direction::Rising,
                ));
            }
            if tether && regime != Regime::Released {
                if near {
                    events.push(stop(RestrainerEvent::OutOfReach, &clear, Direction::Rising));
                } else {
                    events.push(stop(RestrainerEvent::Reach, &clear, Direction::Falling));
                }
            }
            // Corners let below the surface (resting, or overlapping at the start): their floor
            // goes back to zero once they are out.
            let out_fns: Vec<EventFn<'_>> = (0..PAIRS)
                .filter(|k| tether && floor[*k] < 0.0)
                .map(|k| {
                    Box::new(move |_t: f64, y: &[f64; N]| {
                        c.depth(k, y) - contact::CONTACT_TOLERANCE_M
                    }) as Box<_>
                })
                .collect();
            for f in &out_fns {
                events.push(stop(RestrainerEvent::CornerOut, &**f, Direction::Rising));
            }
            events.push(Event {
                name: RestrainerEvent::PitchRateZero,
                function: &omega,
                direction: Direction::Both,
                action: EventAction::Record,
            });
            events.push(Event {
                name: RestrainerEvent::PitchRateExtremum,
                function: &omega_dot,
                direction: Direction::Both,
                action: EventAction::Record,
            });
            if tether {
                // a corner deeper than its floor at a segment start: a contact that was not
                // resolved; the phase stops rather than fly one body through the other
                if let Some(k) =
                    (0..PAIRS).find(|&k| c.depth(k, &y) < floor[k] - contact::CONTACT_TOLERANCE_M)
                {
                    return Err(unresolved_contact(t, &y, k, c.depth(k, &y)));
                }
            }
            let call_start = (t, y, history.len(), omega_min, min_depth);
            let rhs = |_t: f64, y: &[f64; N], dy: &mut [f64; N]| model.derivatives(reg, y, dy);
            let observer = |t: f64, y: &[f64; N]| {
                let (p, b) = (two_body::platform(y), two_body::booster(y));
                omega_min = omega_min.min(p.rate_rad_s.abs());
                if tether {
                    min_depth = min_depth.min(c.min_depth(y));
                }
                // without a history, only the first row (the phase's start)
                if history
                    .last()
                    .is_some_and(|r| r[0] >= t || !params.record_history)
                {
                    return;
                }
                let l = model.loads(reg, y);
                let track = model.track(y);
                let (u, w) = (track.horizontal_m_s, track.vertical_m_s);
                let v = (u * u + w * w).sqrt();
                let drag = model.trajectory.drag_m_s2(track.altitude_m, v);
                let res = microgravity::residual(
                    experiment_distance_m,
                    p.rate_rad_s,
                    l.torque_p / model.bodies.j_p,
                    drag,
                );
                let gamma = w.atan2(u);
                let pitch = model.axis_angle(y) + p.attitude_rad;
                history.push(&[
                    t,
                    track.altitude_m,
                    track.downrange_m,
                    v,
                    wrapped_deg(gamma),
                    wrapped_deg(pitch),
                    wrapped_deg(pitch - gamma),
                    p.rate_rad_s,
                    wrapped_deg(p.attitude_rad),
                    wrapped_deg(b.attitude_rad),
                    b.rate_rad_s,
                    model.cg_distance(y),
                    RestrainerDynamics::relative_velocity(y),
                    l.tension_n,
                    model.torn_length_m(y),
                    res.centripetal_g,
                    res.total_g,
                ]);
            };
            let torn_before = model.torn_length_m(&y);
            let mut seg_options = options.with_evaluations_used(rhs_evaluations);
            if let Some(h) = h_cap {
                seg_options.h_max = seg_options.h_max.min(h);
            }
            if let Some(h) = contact_cap {
                seg_options.h_max = seg_options.h_max.min(h);
            }
            if near {
                seg_options.h_max = seg_options.h_max.min(NEAR_STEP_S);
            }
            let sol = ode::integrate(
                rhs,
                t,
                y,
                t_limit,
                &events,
                &seg_options,
                Output::Interval(params.output_interval_s),
                observer,
            )
            .map_err(|source| SimError::Integration { phase, source })?;
            rhs_evaluations += sol.stats.rhs_evaluations;
            t = sol.t;
            y = sol.y;
            if regime == Regime::Tearing {
                tear_work += model.force_n * (model.torn_length_m(&y) - torn_before);
            }
            let (name, index) = match sol.termination {
                Termination::EndTime => {
                    end_reason = EndReason::MaxDuration;
                    break;
                }
                Termination::Event { name, index } => (name, index),
            };
            last_event = Some(name);
            if name == RestrainerEvent::ClosestCorner {
                if let Some(&k) = index
                    .checked_sub(approach_start)
                    .and_then(|i| approach_pairs.get(i))
                {
                    if c.normal_velocity(k, &y).0 < 0.0 {
                        skip_approach[k] = true;
                        skip_time = t;
                    }
                }
                let (t_s0, ..) = call_start;
                let missed =
                    (0..PAIRS).any(|k| c.depth(k, &y) < floor[k] - contact::CONTACT_TOLERANCE_M);
                // at most three refinements (steps of 1/4096 of the integration)
                let refinable = contact_cap.is_none_or(|h| h > (t - t_s0) / 4096.0 * 1.5);
                if missed && !refinable {
                    let k = (0..PAIRS)
                        .find(|&k| c.depth(k, &y) < floor[k] - contact::CONTACT_TOLERANCE_M)
                        .unwrap_or(0);
                    return Err(unresolved_contact(t, &y, k, c.depth(k, &y)));
                }
                if missed {
                    // fly this integration again with shorter steps
                    let (t_s, y_s, rows, om, md) = call_start;
                    let cap = contact_cap.map_or((t - t_s) / 16.0, |h| h / 16.0);
                    if cap.is_nan() || cap <= options.h_min {
                        return Err(model_error(t, &y, ModelFailure::ContactStepBelowMinimum));
                    }
                    if regime == Regime::Tearing {
                        tear_work -= model.force_n * (model.torn_length_m(&y) - torn_before);
                    }
                    (t, y) = (t_s, y_s);
                    history.truncate(rows);
                    omega_min = om;
                    min_depth = md;
                    contact_cap = Some(cap);
                } else {
                    contact_cap = None;
                }
                continue;
            }
            contact_cap = None;
            if name == RestrainerEvent::Reach || name == RestrainerEvent::OutOfReach {
                continue;
            }
            if name == RestrainerEvent::CornerOut {
                for (k, f) in floor.iter_mut().enumerate() {
                    if c.depth(k, &y) > 0.0 {
                        *f = 0.0;
                    }
                }
                continue;
            }
            if name == RestrainerEvent::ExtensionPeak {
                let (t_s, y_s, rows, om, md) =
                    segment_start.unwrap_or((t, y, history.len(), omega_min, min_depth));
                // past the threshold by more than round-off, and not the segment's start (a
                // segment that begins at an unload point begins at a maximum)
                let missed = t - t_s > 10.0 * options.event_tolerance_s
                    && match regime {
                        Regime::Slack => model.extension(&y) > 1e-12,
                        _ => k * model.extension(&y) - f_r > 1e-12 * f_r,
                    };
                if missed {
                    // "taut" or "tear" was stepped over: fly the segment again, shorter steps
                    let cap = h_cap.map_or((t - t_s) / 16.0, |h| h / 16.0);
                    if cap.is_nan() || cap <= options.h_min {
                        return Err(model_error(t, &y, ModelFailure::RetautStepBelowMinimum));
                    }
                    (t, y) = (t_s, y_s);
                    history.truncate(rows);
                    omega_min = om;
                    min_depth = md;
                    h_cap = Some(cap);
                } else {
                    // a maximum below the threshold: go on, a new segment from here
                    segment_start = None;
                    h_cap = None;
                }
                continue;
            }
            segment_start = None;
            h_cap = None;
            if tether {
                // floors of corners clearly apart again go back to zero
                for (k, f) in floor.iter_mut().enumerate() {
                    if c.depth(k, &y) > contact::CONTACT_TOLERANCE_M {
                        *f = 0.0;
                    }
                }
            }
            if name == RestrainerEvent::Contact {
                let new = c.resolve(&mut y);
                let mut resting = false;
                for i in &new {
                    if c.restitution * i.speed_m_s < contact::RESTING_SPEED_M_S {
                        resting = true;
                        floor[i.pair] = c.depth(i.pair, &y).min(0.0) - contact::RESTING_DEPTH_M;
                    }
                }
                resting_impacts = if resting { resting_impacts + 1 } else { 0 };
                if resting_impacts > contact::MAX_RESTING_IMPACTS {
                    return Err(model_error(
                        t,
                        &y,
                        ModelFailure::RestingContact {
                            impacts: resting_impacts,
                            speed_m_s: contact::RESTING_SPEED_M_S,
                        },
                    ));
                }
                impacts.extend(new);
                if regime == Regime::Tearing && model.cord_rate(&y) < 0.0 {
                    // the impact turned the cord's ends towards each other: it unloads
                    regime = Regime::Elastic;
                }
                continue;
            }
            if name == RestrainerEvent::Clear || name == RestrainerEvent::Closest {
                if c.out_of_reach(&y) {
                    end_reason = EndReason::Release;
                    break;
                }
                continue;
            }
            regime = match name {
                RestrainerEvent::Release => {
                    release_time_s = Some(t);
                    if !tether || c.out_of_reach(&y) {
                        end_reason = EndReason::Release;
                        break;
                    }
                    Regime::Released
                }
                RestrainerEvent::Stall => {
                    end_reason = EndReason::Stall;
                    break;
                }
                RestrainerEvent::Taut | RestrainerEvent::Unload => Regime::Elastic,
                RestrainerEvent::Slack => Regime::Slack,
                RestrainerEvent::Tear => Regime::Tearing,
                _ => classify(model, &y),
            };
        }
    }
    Ok(Outcome {
        t0,
        y0,
        t_end: t,
        y_end: y,
        end_reason,
        omega_p_min_rad_s: omega_min,
        tear_work_j: tear_work,
        rhs_evaluations,
        mated_cg_distance_m,
        release_time_s,
        impacts,
        min_depth_m: min_depth,
        history,
    })
}
