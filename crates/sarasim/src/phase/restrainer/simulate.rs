//! The restrainer's event loop: integrates regime by regime, resolving the contacts, until
//! release, stall or the time budget.

use super::{
    EndReason, HISTORY_COLUMNS, Model, N, Outcome, Regime, RestrainerModel, RestrainerParams, idx,
};
use crate::dynamics::two_body::idx as body;
use crate::error::SimError;
use crate::history::History;
use crate::ode::{self, Direction, Event, EventAction, Output, Termination};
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

/// The error of a contact the event loop could not resolve: pair `k` found `depth` inside.
fn unresolved_contact(t: f64, y: &[f64; N], k: usize, depth: f64) -> SimError {
    let (who, other) = if k < 4 {
        ("platform", "booster")
    } else {
        ("booster", "platform")
    };
    SimError::Model {
        phase: PhaseName::Restrainer,
        time_s: t,
        message: format!(
            "a corner of the {who} went {:.3} mm into the {other}: a contact between the \
             bodies that the restrainer could not resolve (the phase stops rather than fly one \
             body through the other)",
            -depth * 1e3
        ),
        state: format!("{y:?}"),
    }
}

/// The regime the cord is in at `y`, from its extension and rate (tether), or whether it tears
/// (paper).
fn classify(model: &Model<'_>, y: &[f64; N]) -> Regime {
    match model.kind {
        RestrainerModel::Paper => {
            if Model::relative_velocity(y) > 0.0 && y[idx::TORN] < model.tear_length_m {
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
    model: &Model<'_>,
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
    let release = move |_t: f64, y: &[f64; N]| y[idx::TORN] - l_r;
    let stall = |_t: f64, y: &[f64; N]| Model::relative_velocity(y);
    let omega = |_t: f64, y: &[f64; N]| y[body::WP];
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
    let mut last_event = "none";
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
        omega_min = y[body::WP].abs();
    } else {
        loop {
            segments += 1;
            if segments > MAX_SEGMENTS {
                return Err(SimError::Model {
                    phase,
                    time_s: t,
                    message: format!(
                        "more than {MAX_SEGMENTS} cord regime changes or contact events (the \
                         last: {last_event})"
                    ),
                    state: format!("{y:?}"),
                });
            }
            let reg = regime;
            let omega_dot = move |_t: f64, y: &[f64; N]| model.loads(reg, y).torque_p;
            let mut events: Vec<Event<'_, N>> = Vec::with_capacity(6 + PAIRS);
            let stop = |name, function, direction| Event {
                name,
                function,
                direction,
                action: EventAction::Stop,
            };
            match (model.kind, regime) {
                (RestrainerModel::Paper, _) => {
                    events.push(stop("release", &release, Direction::Rising));
                    events.push(stop("stall", &stall, Direction::Falling));
                }
                (RestrainerModel::Tether, Regime::Slack) => {
                    events.push(stop("taut", &extension, Direction::Rising));
                    // a segment that starts at a maximum (after "unload" or a peak) would
                    // find it again at once: no guard there
                    if model.cord_rate(&y).abs() > PEAK_RATE_FLOOR_M_S {
                        events.push(stop("extension_peak", &peak, Direction::Falling));
                    }
                    if segment_start.is_none() {
                        segment_start = Some((t, y, history.len(), omega_min, min_depth));
                    }
                }
                (RestrainerModel::Tether, Regime::Elastic) => {
                    events.push(stop("slack", &extension, Direction::Falling));
                    events.push(stop("tear", &tear, Direction::Rising));
                    // a segment that starts at a maximum (after "unload" or a peak) would
                    // find it again at once: no guard there
                    if model.cord_rate(&y).abs() > PEAK_RATE_FLOOR_M_S {
                        events.push(stop("extension_peak", &peak, Direction::Falling));
                    }
                    if segment_start.is_none() {
                        segment_start = Some((t, y, history.len(), omega_min, min_depth));
                    }
                }
                (RestrainerModel::Tether, Regime::Tearing) => {
                    events.push(stop("unload", &unload, Direction::Falling));
                    events.push(stop("release", &release, Direction::Rising));
                }
                (RestrainerModel::Tether, Regime::Released) => {
                    events.push(stop("clear", &clear, Direction::Rising));
                    events.push(stop("closest", &closest, Direction::Rising));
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
                events.push(stop("contact", &**f, Direction::Falling));
            }
            // Each pair's closest approach (its normal rate rising through zero): a corner that
            // went in and out between two steps shows there as a depth below its floor.
            // Only while the bodies are within reach (a "reach" event restarts the integration
            // when they come within it), and not for a pair that starts at such a minimum (it
            // would be found again at once).
            // (hysteresis: right after crossing the reach, on the side it crossed to)
            let near = tether
                && match last_event {
                    "out_of_reach" => false,
                    "reach" => true,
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
                events.push(stop("closest_corner", &**f, Direction::Rising));
            }
            if tether && regime != Regime::Released {
                if near {
                    events.push(stop("out_of_reach", &clear, Direction::Rising));
                } else {
                    events.push(stop("reach", &clear, Direction::Falling));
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
                events.push(stop("corner_out", &**f, Direction::Rising));
            }
            events.push(Event {
                name: "omega_p_zero",
                function: &omega,
                direction: Direction::Both,
                action: EventAction::Record,
            });
            events.push(Event {
                name: "omega_p_extremum",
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
                omega_min = omega_min.min(y[body::WP].abs());
                if tether {
                    min_depth = min_depth.min(c.min_depth(y));
                }
                if history.last().is_some_and(|r| r[0] >= t) {
                    return;
                }
                let l = model.loads(reg, y);
                let v = (y[idx::TU] * y[idx::TU] + y[idx::TW] * y[idx::TW]).sqrt();
                let drag = model.trajectory.drag_m_s2(y[idx::TH], v);
                let res = microgravity::residual(
                    experiment_distance_m,
                    y[body::WP],
                    l.torque_p / model.j_p,
                    drag,
                );
                let gamma = y[idx::TW].atan2(y[idx::TU]);
                let pitch = model.axis_angle(y) + y[body::AP];
                history.push(&[
                    t,
                    y[idx::TH],
                    y[idx::TX],
                    v,
                    wrapped_deg(gamma),
                    wrapped_deg(pitch),
                    wrapped_deg(pitch - gamma),
                    y[body::WP],
                    wrapped_deg(y[body::AP]),
                    wrapped_deg(y[body::AB]),
                    y[body::WB],
                    ((y[body::XP] - y[body::XB]).powi(2) + (y[body::YP] - y[body::YB]).powi(2))
                        .sqrt(),
                    Model::relative_velocity(y),
                    l.tension_n,
                    y[idx::TORN],
                    res.centripetal_g,
                    res.total_g,
                ]);
            };
            let torn_before = y[idx::TORN];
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
                tear_work += model.force_n * (y[idx::TORN] - torn_before);
            }
            let (name, index) = match sol.termination {
                Termination::EndTime => {
                    end_reason = EndReason::MaxDuration;
                    break;
                }
                Termination::Event { name, index } => (name, index),
            };
            last_event = name;
            if name == "closest_corner" {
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
                        return Err(SimError::Model {
                            phase,
                            time_s: t,
                            message: "a contact between the bodies cannot be resolved (step cap \
                                      below h_min)"
                                .to_owned(),
                            state: format!("{y:?}"),
                        });
                    }
                    if regime == Regime::Tearing {
                        tear_work -= model.force_n * (y[idx::TORN] - torn_before);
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
            if name == "reach" || name == "out_of_reach" {
                continue;
            }
            if name == "corner_out" {
                for (k, f) in floor.iter_mut().enumerate() {
                    if c.depth(k, &y) > 0.0 {
                        *f = 0.0;
                    }
                }
                continue;
            }
            if name == "extension_peak" {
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
                        return Err(SimError::Model {
                            phase,
                            time_s: t,
                            message:
                                "the cord's re-tautening cannot be resolved (step cap below h_min)"
                                    .to_owned(),
                            state: format!("{y:?}"),
                        });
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
            if name == "contact" {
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
                    return Err(SimError::Model {
                        phase,
                        time_s: t,
                        message: format!(
                            "the platform and the booster came to rest against each other \
                             ({} impacts slower than {} m/s in a row): resting contact is not \
                             modelled",
                            resting_impacts,
                            contact::RESTING_SPEED_M_S
                        ),
                        state: format!("{y:?}"),
                    });
                }
                impacts.extend(new);
                if regime == Regime::Tearing && model.cord_rate(&y) < 0.0 {
                    // the impact turned the cord's ends towards each other: it unloads
                    regime = Regime::Elastic;
                }
                continue;
            }
            if name == "clear" || name == "closest" {
                if c.out_of_reach(&y) {
                    end_reason = EndReason::Release;
                    break;
                }
                continue;
            }
            regime = match name {
                "release" => {
                    release_time_s = Some(t);
                    if !tether || c.out_of_reach(&y) {
                        end_reason = EndReason::Release;
                        break;
                    }
                    Regime::Released
                }
                "stall" => {
                    end_reason = EndReason::Stall;
                    break;
                }
                "taut" | "unload" => Regime::Elastic,
                "slack" => Regime::Slack,
                "tear" => Regime::Tearing,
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
