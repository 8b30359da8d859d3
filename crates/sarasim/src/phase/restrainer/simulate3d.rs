//! The restrainer's event loop in three dimensions (tether model): the planar loop's cord
//! regimes and events (taut, slack, tear, unload, release; the extension maxima that catch a
//! stepped-over re-tautening; after release, the flight until the bodies are out of reach),
//! without the planar contact between the bodies.

use super::model3d::{N3, Regime, RestrainerDynamics3d};
use super::{EndReason, RestrainerParams};
use crate::error::{FailureState, ModelFailure, SimError};
use crate::history::History;
use crate::ode::{self, Direction, Event, EventAction, EventId, Output, Termination};
use crate::phase::PhaseName;
use crate::phase::microgravity;

/// Longest step while the bodies are within reach of each other, s (the planar loop's).
const NEAR_STEP_S: f64 = 0.01;
/// Most regime changes before the phase fails.
const MAX_SEGMENTS: usize = 100_000;
/// Below this cord rate (m/s) a segment is taken to start at a maximum of the extension.
const PEAK_RATE_FLOOR_M_S: f64 = 1e-9;

/// The integrator events of the restrainer in three dimensions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Event3d {
    Release,
    Taut,
    ExtensionPeak,
    Slack,
    Tear,
    Unload,
    Clear,
    Closest,
    OutOfReach,
    Reach,
    PitchRateZero,
    PitchRateExtremum,
}

impl EventId for Event3d {
    fn name(self) -> &'static str {
        match self {
            Self::Release => "release",
            Self::Taut => "taut",
            Self::ExtensionPeak => "extension_peak",
            Self::Slack => "slack",
            Self::Tear => "tear",
            Self::Unload => "unload",
            Self::Clear => "clear",
            Self::Closest => "closest",
            Self::OutOfReach => "out_of_reach",
            Self::Reach => "reach",
            Self::PitchRateZero => "omega_p_zero",
            Self::PitchRateExtremum => "omega_p_extremum",
        }
    }
}

/// What a restrainer run in three dimensions produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome3d {
    /// Start time, s.
    pub t0: f64,
    /// Start state.
    pub y0: [f64; N3],
    /// End time, s.
    pub t_end: f64,
    /// End state.
    pub y_end: [f64; N3],
    /// Why it ended.
    pub end_reason: EndReason,
    /// Smallest |q| of the platform met (samples and events), rad/s.
    pub omega_p_min_rad_s: f64,
    /// Right-hand-side evaluations over all segments.
    pub rhs_evaluations: usize,
    /// When the cord was torn through (mission time), s.
    pub release_time_s: Option<f64>,
    /// The smallest opening of the platform's base ahead of the booster's face while side by
    /// side, met at the samples and events, m (negative: behind it).
    pub min_base_opening_m: f64,
    /// History.
    pub history: History,
}

fn model_error(t: f64, y: &[f64; N3], reason: ModelFailure) -> SimError {
    SimError::Model {
        phase: PhaseName::Restrainer,
        time_s: t,
        reason,
        state: FailureState::Vector(y.to_vec()),
    }
}

/// The cord's regime at `y`, from its extension and rate.
fn classify(model: &RestrainerDynamics3d<'_>, y: &[f64; N3]) -> Regime {
    let e = model.extension(y);
    if e > 0.0 && model.stiffness_n_m * e >= model.force_n {
        Regime::Tearing
    } else if e > 0.0 || (e == 0.0 && model.cord_rate(y) > 0.0) {
        Regime::Elastic
    } else {
        Regime::Slack
    }
}

/// The event loop: integrates regime by regime from (t0, y0) until release (and out of
/// reach) or `params.max_duration_s`.
pub fn simulate_3d(
    model: &RestrainerDynamics3d<'_>,
    params: &RestrainerParams,
    options: &ode::Options,
    y0: [f64; N3],
    t0: f64,
    experiment_distance_m: f64,
) -> Result<Outcome3d, SimError> {
    let phase = PhaseName::Restrainer;
    let t_limit = t0 + params.max_duration_s;
    let (mut t, mut y) = (t0, y0);
    let mut regime = classify(model, &y);
    let rows = (params.max_duration_s / params.output_interval_s) as usize;
    let mut history = History::with_capacity(&super::HISTORY_COLUMNS_3D, rows);
    let mut omega_min = f64::INFINITY;
    let mut min_opening = model.base_opening(&y);
    let mut rhs_evaluations = 0;
    let mut release_time_s = None;
    let mut last_event: Option<Event3d> = None;
    let end_reason;

    let extension = |_t: f64, y: &[f64; N3]| model.extension(y);
    let (k, f_r, l_r) = (model.stiffness_n_m, model.force_n, model.tear_length_m);
    let tear = move |_t: f64, y: &[f64; N3]| k * model.extension(y) - f_r;
    let rate = |_t: f64, y: &[f64; N3]| model.cord_rate(y);
    let release = move |_t: f64, y: &[f64; N3]| model.torn_length_m(y) - l_r;
    let clear = |_t: f64, y: &[f64; N3]| model.clearance(y);
    let closest = |_t: f64, y: &[f64; N3]| RestrainerDynamics3d::distance_rate(y);
    // (t, y, history rows, omega_min, min_opening) at the start of the current slack or
    // elastic segment, and the step cap of a retry (the planar loop's)
    let mut segment_start: Option<(f64, [f64; N3], usize, f64, f64)> = None;
    let mut h_cap: Option<f64> = None;
    let mut segments = 0;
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
        let omega = move |_t: f64, y: &[f64; N3]| model.pitch_rate_and_derivative(reg, y).0;
        let omega_dot = move |_t: f64, y: &[f64; N3]| model.pitch_rate_and_derivative(reg, y).1;
        let stop = |name, function, direction| Event {
            name,
            function,
            direction,
            action: EventAction::Stop,
        };
        let mut events: Vec<Event<'_, N3, Event3d>> = Vec::with_capacity(6);
        let at_peak = model.cord_rate(&y).abs() <= PEAK_RATE_FLOOR_M_S;
        match regime {
            Regime::Slack | Regime::Elastic => {
                if regime == Regime::Slack {
                    events.push(stop(Event3d::Taut, &extension, Direction::Rising));
                } else {
                    events.push(stop(Event3d::Slack, &extension, Direction::Falling));
                    events.push(stop(Event3d::Tear, &tear, Direction::Rising));
                }
                if !at_peak {
                    events.push(stop(Event3d::ExtensionPeak, &rate, Direction::Falling));
                }
                if segment_start.is_none() {
                    segment_start = Some((t, y, history.len(), omega_min, min_opening));
                }
            }
            Regime::Tearing => {
                events.push(stop(Event3d::Unload, &rate, Direction::Falling));
                events.push(stop(Event3d::Release, &release, Direction::Rising));
            }
            Regime::Released => {
                events.push(stop(Event3d::Clear, &clear, Direction::Rising));
                events.push(stop(Event3d::Closest, &closest, Direction::Rising));
            }
        }
        let near = match last_event {
            Some(Event3d::OutOfReach) => false,
            Some(Event3d::Reach) => true,
            _ => model.clearance(&y) < 0.0,
        };
        if regime != Regime::Released {
            if near {
                events.push(stop(Event3d::OutOfReach, &clear, Direction::Rising));
            } else {
                events.push(stop(Event3d::Reach, &clear, Direction::Falling));
            }
        }
        for (name, function) in [
            (
                Event3d::PitchRateZero,
                &omega as &dyn Fn(f64, &[f64; N3]) -> f64,
            ),
            (Event3d::PitchRateExtremum, &omega_dot),
        ] {
            events.push(Event {
                name,
                function,
                direction: Direction::Both,
                action: EventAction::Record,
            });
        }
        let rhs = |_t: f64, y: &[f64; N3], dy: &mut [f64; N3]| model.derivatives(reg, y, dy);
        let observer = |t: f64, y: &[f64; N3]| {
            let (q, q_dot) = model.pitch_rate_and_derivative(reg, y);
            omega_min = omega_min.min(q.abs());
            min_opening = min_opening.min(model.base_opening(y));
            // without a history, only the first row (the phase's start), as the planar loop
            if history
                .last()
                .is_some_and(|r| r[0] >= t || !params.record_history)
            {
                return;
            }
            let track = model.track(y);
            let v = track.horizontal_m_s.hypot(track.vertical_m_s);
            let drag = model.trajectory.drag_m_s2(track.altitude_m, v);
            let res = microgravity::residual(experiment_distance_m, q, q_dot, drag);
            history.push(&model.history_row(t, y, reg, (res.centripetal_g, res.total_g)));
        };
        let mut seg_options = options.with_evaluations_used(rhs_evaluations);
        if let Some(h) = h_cap {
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
        (t, y) = (sol.t, sol.y);
        let name = match sol.termination {
            Termination::EndTime => {
                end_reason = EndReason::MaxDuration;
                break;
            }
            Termination::Event { name, .. } => name,
        };
        last_event = Some(name);
        match name {
            Event3d::Reach | Event3d::OutOfReach => continue,
            Event3d::ExtensionPeak => {
                let (t_s, y_s, rows, om, mo) =
                    segment_start.unwrap_or((t, y, history.len(), omega_min, min_opening));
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
                    min_opening = mo;
                    h_cap = Some(cap);
                } else {
                    segment_start = None;
                    h_cap = None;
                }
                continue;
            }
            _ => {}
        }
        segment_start = None;
        h_cap = None;
        if matches!(name, Event3d::Clear | Event3d::Closest) {
            if model.out_of_reach(&y) {
                end_reason = EndReason::Release;
                break;
            }
            continue;
        }
        regime = match name {
            Event3d::Release => {
                release_time_s = Some(t);
                if model.out_of_reach(&y) {
                    end_reason = EndReason::Release;
                    break;
                }
                Regime::Released
            }
            Event3d::Taut | Event3d::Unload => Regime::Elastic,
            Event3d::Slack => Regime::Slack,
            Event3d::Tear => Regime::Tearing,
            _ => classify(model, &y),
        };
    }
    Ok(Outcome3d {
        t0,
        y0,
        t_end: t,
        y_end: y,
        end_reason,
        omega_p_min_rad_s: omega_min,
        rhs_evaluations,
        release_time_s,
        min_base_opening_m: min_opening,
        history,
    })
}
