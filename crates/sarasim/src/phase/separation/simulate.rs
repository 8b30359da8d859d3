//! The separation's event loop: the contact set kept across integrator events, segment by
//! segment, and what it produced ([`Outcome`]).

use super::recorder::SegmentRecorder;
use super::{Integrator, N, SeparationParams};
use crate::error::{FailureState, ModelFailure, SimError};
use crate::history::History;
use crate::ode::{self, Direction, Event, EventAction, EventId, Output, Termination};
use crate::phase::PhaseName;
use crate::state::FlightState;

/// Gap tolerance when the contact set is updated at an event, m: a spring within this of its
/// stop is classified by the sign of its gap rate (the event's root is located to
/// `event_tolerance_s`, i.e. to ~1e-10 m at the speeds here).
pub const CONTACT_TOLERANCE_M: f64 = 1e-9;
/// Most integration segments (contact changes) before the phase fails.
const MAX_SEGMENTS: usize = 10_000;

/// One contact interval of one spring.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactInterval {
    /// Spring index, 0-based (spring j = index + 1).
    pub spring: usize,
    /// Start of the contact (mission time), s.
    pub start_s: f64,
    /// End of the contact, s.
    pub end_s: f64,
    /// Gap at the start, m.
    pub gap_start_m: f64,
    /// Gap at the end, m.
    pub gap_end_m: f64,
}

/// What the event loop needs of a separation model whose state has `M` components: the
/// springs' gaps and forces, the end tests, the right-hand side and a history row. The
/// planar bodies ([`SeparationDynamics`](super::SeparationDynamics), `M` = [`N`]) and the
/// bodies in three dimensions ([`SeparationDynamics3d`](super::SeparationDynamics3d)) fly the
/// same loop.
pub trait SpringJoint<const M: usize> {
    /// Number of springs.
    fn spring_count(&self) -> usize;
    /// Release delay of spring j, s.
    fn release_delay_s(&self, j: usize) -> f64;
    /// The pin-stop model (one-sided contact, stops, re-contact, the out-of-reach end);
    /// otherwise the paper's (linear springs, ends at a relative displacement x_m).
    fn pin_stop(&self) -> bool;
    /// The pin stroke x_m, m.
    fn stroke_m(&self) -> f64;
    /// Radius of the booster face (a pad beyond it cannot touch), m.
    fn booster_face_radius_m(&self) -> f64;
    /// The initial state from the stack state `start`.
    fn initial_state(&self, start: &FlightState) -> [f64; M];
    /// Local gap x_j of spring j, m.
    fn gap(&self, j: usize, y: &[f64; M]) -> f64;
    /// Rate of the gap of spring j, m/s.
    fn gap_rate(&self, j: usize, y: &[f64; M]) -> f64;
    /// Distance of pad j from the booster face's centre across the face normal, m (its
    /// magnitude is compared with the face radius).
    fn pad_lateral_on_face(&self, j: usize, y: &[f64; M]) -> f64;
    /// Eq 8: the force of spring j at gap x, N.
    fn spring_force(&self, j: usize, gap: f64) -> f64;
    /// Spring potential U_j at gap x, J.
    fn spring_potential(&self, j: usize, gap: f64) -> f64;
    /// The platform's CG ahead of the booster's along the separation axis, m.
    fn relative_displacement(&self, y: &[f64; M]) -> f64;
    /// The pin-stop end test: positive once no pad can reach the booster face.
    fn clearance(&self, y: &[f64; M]) -> f64;
    /// dy/dt with the springs flagged in `active` pushing.
    fn derivatives(&self, active: &[bool], y: &[f64; M], dy: &mut [f64; M]);
    /// The history's column names.
    fn columns(&self) -> &'static [&'static str];
    /// The platform's and the booster's CG positions along the separation axis, m (the
    /// history's displacements are counted from their values at the start).
    fn axial_positions(&self, y: &[f64; M]) -> (f64, f64);
    /// Writes the history row at (t, y) into `row` (one value per column): `x0` the axial
    /// positions at the start, the smallest gap, the springs in contact and their force.
    #[allow(clippy::too_many_arguments)]
    fn history_row(
        &self,
        t: f64,
        y: &[f64; M],
        x0: (f64, f64),
        gap_min_m: f64,
        springs_in_contact: f64,
        spring_force_n: f64,
        row: &mut [f64],
    );
}

/// Everything a separation produced, beyond the [`PhaseResult`](crate::phase::PhaseResult).
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome<const M: usize = N> {
    /// Start time (mission), s.
    pub t0: f64,
    /// State at the start.
    pub y0: [f64; M],
    /// End time: the last loss of contact (pin-stop) or relative displacement x_m (paper), s.
    pub t_end: f64,
    /// State at the end.
    pub y_end: [f64; M],
    /// Work done by the springs on the bodies (spring energy released), J.
    pub spring_energy_j: f64,
    /// Springs in contact (pushing) at the start.
    pub springs_in_contact_start: usize,
    /// Springs that were in contact (pushed) at any time of the phase.
    pub springs_touched: usize,
    /// Contact intervals (pin-stop; the paper model's springs act over the whole phase and give
    /// one interval each from their release).
    pub contacts: Vec<ContactInterval>,
    /// Smallest gap of a released spring whose pad faces the booster face (within its rim),
    /// met at the history samples and events, m (negative: the pad went through the booster
    /// face, i.e. the structures touched, which is not modelled).
    pub min_gap_m: f64,
    /// Times a pad came within x_m of the booster face's plane outside its rim (no contact
    /// there; a pass near the rim edge would be an edge collision, which is not modelled).
    pub rim_passes: usize,
    /// Integration segments (contact changes + 1).
    pub segments: usize,
    /// Right-hand-side evaluations over all segments (a recorded re-run included).
    pub rhs_evaluations: usize,
    /// History (empty when not recorded).
    pub history: History,
}

/// A boxed event function of the separation state.
type EventFn<'a, const M: usize> = Box<dyn Fn(f64, &[f64; M]) -> f64 + 'a>;

/// The separation's integrator events.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum SeparationEvent {
    /// A spring in contact reaches its free length (pin-stop model).
    Stop,
    /// A pad beyond the booster face's rim comes back over it.
    Leave,
    /// A released spring touches the booster.
    Touch,
    /// A spring's release delay has passed.
    Release,
    /// The joint has opened by x_m (paper model, eq 7).
    RelativeDisplacement,
    /// The booster is out of the platform's reach.
    OutOfReach,
}

impl EventId for SeparationEvent {
    fn name(self) -> &'static str {
        match self {
            Self::Stop => "stop",
            Self::Leave => "leave",
            Self::Touch => "touch",
            Self::Release => "release",
            Self::RelativeDisplacement => "relative_displacement_x_m",
            Self::OutOfReach => "out_of_reach",
        }
    }
}

/// The pin-stop end test's clearance from the CG distance `d_m`: d − (d_p + R) − (d_b + R_b)
/// − x_m, with R the joint radius, R_b the booster face's radius and x_m the stroke. A pad
/// lies within √(d_p² + R²) ≤ d_p + R of the platform's CG and a point of the face disc within
/// √(d_b² + R_b²) ≤ d_b + R_b of the booster's, so once this is positive no pad is within a
/// stroke of the face, whatever the bodies' attitudes.
pub(super) fn reach_clearance(
    d_m: f64,
    d_p: f64,
    d_b: f64,
    joint_radius_m: f64,
    booster_radius_m: f64,
    x_m: f64,
) -> f64 {
    d_m - (d_p + joint_radius_m) - (d_b + booster_radius_m) - x_m
}

/// Integrates one segment with `integrator`.
#[allow(clippy::too_many_arguments)]
fn segment<const M: usize, F, O>(
    integrator: Integrator,
    rhs: F,
    t0: f64,
    y0: [f64; M],
    t_end: f64,
    events: &[Event<'_, M, SeparationEvent>],
    output: Output,
    observer: O,
) -> Result<ode::Solution<M, SeparationEvent>, ode::OdeError>
where
    F: FnMut(f64, &[f64; M], &mut [f64; M]),
    O: FnMut(f64, &[f64; M]),
{
    match integrator {
        Integrator::Adaptive(options) => {
            ode::integrate(rhs, t0, y0, t_end, events, &options, output, observer)
        }
        Integrator::Rk4 { step_s } => {
            // a step no longer than asked; the count saturates (and the RK4 driver's own
            // bound applies) for a step that is not a sane fraction of the span
            let n = ((t_end - t0) / step_s).ceil().clamp(1.0, 1e9) as usize;
            ode::rk4::integrate_fixed(rhs, t0, y0, t_end, n, events)
        }
    }
}

/// Runs the separation dynamics of `model` from the stack state `start`: the event loop that
/// keeps the contact set and restarts the integration at every change, keeping the history
/// rows of `params.history` (plus a row at every event).
pub fn simulate<const M: usize, D: SpringJoint<M>>(
    model: &D,
    params: &SeparationParams,
    start: &FlightState,
    integrator: Integrator,
) -> Result<Outcome<M>, SimError> {
    let phase = PhaseName::Separation;
    let record = params.history.records();
    let n = model.spring_count();
    let t0 = start.time_s;
    let t_limit = t0 + params.max_duration_s;
    let mut y = model.initial_state(start);
    let y0 = y;
    let mut t = t0;

    let mut released: Vec<bool> = (0..n).map(|j| model.release_delay_s(j) <= 0.0).collect();
    let mut active = vec![false; n];
    // Free springs whose pad went within x_m of the face plane beyond the face's rim: they
    // watch for the gap rising back above x_m before a touch is possible again.
    let mut outside = vec![false; n];
    let mut rim_passes = 0;
    let mut on_gap = vec![0.0; n];
    let mut on_time = vec![t0; n];
    let mut contacts = Vec::new();
    let mut work = 0.0;
    let pin_stop = model.pin_stop();
    for j in 0..n {
        if released[j] {
            let g = model.gap(j, &y);
            active[j] = !pin_stop || g < model.stroke_m();
            if active[j] {
                on_gap[j] = g;
            }
        }
    }
    let springs_in_contact_start = active.iter().filter(|a| **a).count();

    // Event functions that do not depend on the contact set.
    let x_m = model.stroke_m();
    let gap_fns: Vec<EventFn<'_, M>> = (0..n)
        .map(|j| Box::new(move |_t: f64, y: &[f64; M]| model.gap(j, y) - x_m) as Box<_>)
        .collect();
    let release_fns: Vec<EventFn<'_, M>> = (0..n)
        .map(|j| {
            let t_rel = t0 + model.release_delay_s(j);
            Box::new(move |t: f64, _y: &[f64; M]| t - t_rel) as Box<_>
        })
        .collect();
    // Paper model: x_p + x_b of eq 7 (x_p(0) = R sin α0, x_b(0) = 0) is X_p − X_b here.
    let paper_end = move |_t: f64, y: &[f64; M]| model.relative_displacement(y) - x_m;
    let clearance = |_t: f64, y: &[f64; M]| model.clearance(y);

    let rows = params.history.expected_rows(params.max_duration_s.min(5.0));
    let mut history = History::with_capacity(model.columns(), rows);
    let mut min_gap = f64::INFINITY;
    // Last loss of contact (pin-stop): time, state, history length.
    let mut last_free: Option<(f64, [f64; M], usize)> = None;
    let mut segments = 0;
    let mut rhs_evaluations = 0;
    let mut events: Vec<Event<'_, M, SeparationEvent>> = Vec::with_capacity(2 * n + 2);

    loop {
        segments += 1;
        if segments > MAX_SEGMENTS {
            return Err(SimError::Model {
                phase,
                time_s: t,
                reason: ModelFailure::TooManyContactChanges {
                    limit: MAX_SEGMENTS,
                },
                state: FailureState::Vector(y.to_vec()),
            });
        }
        let all_free = pin_stop && released.iter().all(|r| *r) && !active.iter().any(|a| *a);
        events.clear();
        for j in 0..n {
            if pin_stop && released[j] {
                let (name, direction) = if active[j] {
                    (SeparationEvent::Stop, Direction::Rising)
                } else if outside[j] {
                    (SeparationEvent::Leave, Direction::Rising)
                } else {
                    (SeparationEvent::Touch, Direction::Falling)
                };
                events.push(Event {
                    name,
                    function: &*gap_fns[j],
                    direction,
                    action: EventAction::Stop,
                });
            }
            if !released[j] {
                events.push(Event {
                    name: SeparationEvent::Release,
                    function: &*release_fns[j],
                    direction: Direction::Rising,
                    action: EventAction::Stop,
                });
            }
        }
        if !pin_stop {
            if paper_end(t, &y) >= 0.0 {
                // x0 ≥ 2 x_m: the skew alone already opens the joint by x_m.
                last_free = Some((t, y, history.len()));
                break;
            }
            events.push(Event {
                name: SeparationEvent::RelativeDisplacement,
                function: &paper_end,
                direction: Direction::Rising,
                action: EventAction::Stop,
            });
        }
        if all_free {
            if model.clearance(&y) > 0.0 {
                // Already out of reach (can only happen when nothing ever pushed).
                break;
            }
            events.push(Event {
                name: SeparationEvent::OutOfReach,
                function: &clearance,
                direction: Direction::Rising,
                action: EventAction::Stop,
            });
        }
        let active_now = &active;
        let rhs = |_t: f64, y: &[f64; M], dy: &mut [f64; M]| model.derivatives(active_now, y, dy);
        let mut sampler = SegmentRecorder {
            model,
            released: &released,
            active: active_now,
            x0: model.axial_positions(&y0),
            history: &mut history,
            min_gap: &mut min_gap,
        };
        // The free-flight look-ahead is not recorded (it is discarded unless a spring touches
        // again, and then it is integrated once more, recorded, to that touch).
        let recorded = record && !all_free;
        let output = if recorded {
            Output::from(params.history)
        } else {
            Output::None
        };
        let mut sol = segment(
            integrator.after(rhs_evaluations),
            rhs,
            t,
            y,
            t_limit,
            &events,
            output,
            |t, y: &[f64; M]| sampler.sample(t, y),
        )
        .map_err(|source| SimError::Integration { phase, source })?;
        rhs_evaluations += sol.stats.rhs_evaluations;
        if record && all_free {
            if let Termination::Event {
                name: SeparationEvent::Touch,
                ..
            } = sol.termination
            {
                sol = segment(
                    integrator.after(rhs_evaluations),
                    rhs,
                    t,
                    y,
                    t_limit,
                    &events,
                    Output::from(params.history),
                    |t, y: &[f64; M]| sampler.sample(t, y),
                )
                .map_err(|source| SimError::Integration { phase, source })?;
                rhs_evaluations += sol.stats.rhs_evaluations;
            }
        }
        t = sol.t;
        y = sol.y;
        let name = match sol.termination {
            Termination::EndTime => {
                return Err(SimError::Model {
                    phase,
                    time_s: t,
                    reason: ModelFailure::SeparationUnfinished {
                        max_duration_s: params.max_duration_s,
                    },
                    state: FailureState::Vector(y.to_vec()),
                });
            }
            Termination::Event { name, .. } => name,
        };
        if name == SeparationEvent::RelativeDisplacement {
            for j in 0..n {
                if active[j] {
                    let g = model.gap(j, &y);
                    work += model.spring_potential(j, on_gap[j]) - model.spring_potential(j, g);
                    contacts.push(ContactInterval {
                        spring: j,
                        start_s: on_time[j],
                        end_s: t,
                        gap_start_m: on_gap[j],
                        gap_end_m: g,
                    });
                }
            }
            last_free = Some((t, y, history.len()));
            break;
        }
        if name == SeparationEvent::OutOfReach {
            break;
        }
        // Update the release and contact sets at (t, y).
        let (mut went_on, mut went_off) = (false, false);
        for j in 0..n {
            let just_released = !released[j] && t >= t0 + model.release_delay_s(j) - 1e-12;
            if just_released {
                released[j] = true;
                if !pin_stop {
                    active[j] = true;
                    on_gap[j] = model.gap(j, &y);
                    on_time[j] = t;
                }
            }
            if !pin_stop || !released[j] {
                continue;
            }
            let g = model.gap(j, &y);
            let want = if g < x_m - CONTACT_TOLERANCE_M {
                true
            } else if g > x_m + CONTACT_TOLERANCE_M {
                false
            } else {
                let rate = model.gap_rate(j, &y);
                if rate < 0.0 {
                    true
                } else if rate > 0.0 {
                    false
                } else {
                    active[j]
                }
            };
            if outside[j] {
                // Beyond the rim: free until the gap is back above x_m.
                if g > x_m - CONTACT_TOLERANCE_M && model.gap_rate(j, &y) >= 0.0 {
                    outside[j] = false;
                }
                continue;
            }
            // A pad coming back from free flight beyond the rim of the booster face cannot
            // touch it. A spring released within its stroke is not such a pad: its pin has
            // been held on the face since the start, where the springs within their stroke
            // push wherever the skew puts their pads (up to R α0²/8 beyond the rim of a face
            // as wide as the joint), and a pin in contact keeps pushing as it slides.
            let want = if want
                && !active[j]
                && !just_released
                && model.pad_lateral_on_face(j, &y).abs() > model.booster_face_radius_m()
            {
                outside[j] = true;
                rim_passes += 1;
                false
            } else {
                want
            };
            if want != active[j] {
                if want {
                    went_on = true;
                    on_gap[j] = g;
                    on_time[j] = t;
                } else {
                    went_off = true;
                    work += model.spring_potential(j, on_gap[j]) - model.spring_potential(j, g);
                    contacts.push(ContactInterval {
                        spring: j,
                        start_s: on_time[j],
                        end_s: t,
                        gap_start_m: on_gap[j],
                        gap_end_m: g,
                    });
                }
                active[j] = want;
            }
        }
        if went_on {
            last_free = None;
        } else if went_off && !active.iter().any(|a| *a) {
            // Free: remember this instant; the look-ahead decides whether it is the end.
            last_free = Some((t, y, history.len()));
        }
    }
    let (t_end, y_end, len) = last_free.unwrap_or((t, y, history.len()));
    if record && len < history.len() {
        // Drop the look-ahead samples: the phase ends at the last loss of contact.
        let mut trimmed = History::with_capacity(model.columns(), len);
        for row in history.rows().take(len) {
            trimmed.push(row);
        }
        history = trimmed;
    }
    Ok(Outcome {
        t0,
        y0,
        t_end,
        y_end,
        spring_energy_j: work,
        springs_in_contact_start,
        springs_touched: {
            let mut touched = vec![false; n];
            for c in &contacts {
                touched[c.spring] = true;
            }
            touched.iter().filter(|t| **t).count()
        },
        contacts,
        min_gap_m: min_gap,
        rim_passes,
        segments,
        rhs_evaluations,
        history,
    })
}

#[cfg(test)]
mod tests {
    use super::reach_clearance;

    /// Positive clearance means no pad within a stroke of the face: checked over a grid of
    /// planar attitudes and positions with a booster face wider than the joint (where a bound
    /// of 2R instead of R + R_b is not one: a pad 12 mm above the face's rim at R_b = 2 m, the
    /// platform turned away, has 2R-clearance 0.42 m).
    #[test]
    fn positive_clearance_leaves_every_pad_out_of_a_stroke() {
        let (d_p, d_b, r, r_b, x_m) = (0.5, 1.0, 0.5, 2.0, 0.025);
        let rot = |a: f64, x: f64, y: f64| {
            let (s, c) = a.sin_cos();
            (c * x - s * y, s * x + c * y)
        };
        let mut positive = 0;
        // booster CG at the origin, its face the segment x = d_b, |y| <= r_b
        for i in 0..60 {
            for j in 0..60 {
                for k in 0..36 {
                    let cg = (-1.0 + 0.1 * i as f64, -3.0 + 0.1 * j as f64);
                    let a = std::f64::consts::TAU * k as f64 / 36.0;
                    let c = reach_clearance(cg.0.hypot(cg.1), d_p, d_b, r, r_b, x_m);
                    if c <= 0.0 {
                        continue;
                    }
                    positive += 1;
                    for pad_y in [-r, r] {
                        let (px, py) = rot(a, -d_p, pad_y);
                        let pad = (cg.0 + px, cg.1 + py);
                        // distance from the pad to the face segment
                        let fy = pad.1.clamp(-r_b, r_b);
                        let dist = (pad.0 - d_b).hypot(pad.1 - fy);
                        assert!(
                            dist > x_m,
                            "pad {pad:?} within {dist} m of the face, clearance {c}"
                        );
                    }
                }
            }
        }
        assert!(positive > 1000, "{positive} states clear");
        // the constructed case: pad (d_b + x_m/2, r_b − 1e-3), the platform's CG beyond it along
        // the ray from the booster's CG
        let pad = (d_b + 0.5 * x_m, r_b - 1e-3);
        let d = pad.0.hypot(pad.1) + d_p.hypot(r);
        assert!(reach_clearance(d, d_p, d_b, r, r_b, x_m) < 0.0);
        assert!(d - d_p - d_b - (2.0 * r + x_m) > 0.4);
    }
}
