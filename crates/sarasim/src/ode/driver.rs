//! What both integrators do after an accepted step: event detection and location, observer
//! calls. Knows nothing about how the step was taken; it only needs the step's end points and
//! an interpolant `y(t)` valid on the step.
//!
//! Event detection. For each event function g we keep the value at the step start and the
//! last non-zero sign seen. A crossing happens in a step when the sign at the step end
//! differs from that last non-zero sign (an exact zero at the step end counts as reaching the
//! other side). A function that is exactly zero at t0 has no sign yet, so it cannot fire at
//! t0: its first non-zero value only sets the sign. Direction filters are applied to the
//! crossing (negative to positive is `Rising`); an ignored crossing still updates the sign.
//!
//! Location. The root of g(t, y(t)) on the step's interpolant is found with Brent's method
//! (Brent 1973, "Algorithms for minimization without derivatives", ch. 4; the `zeroin`
//! formulation) to `event_tolerance_s`. The roots of all crossing events are then handled in
//! time order (ties in index order): `Record` events are pushed and integration goes on,
//! the first `Stop` event ends the integration at its root.
//!
//! Observer. Its samples come at t0, then per [`Output`], at every event and at the end, never
//! twice for the same time. Interval times are t0 + k·dt computed by multiplication (no drift); a
//! time within 1e-9·dt of t_end is taken as t_end. An observer with [`Observer::STEPS`] also sees
//! each accepted step (up to the earliest `Stop` root in it) before that step's samples and
//! events.
//!
//! Storage: up to [`STACK_EVENTS`] events keep their state on the stack, so the integration
//! allocates nothing unless an event is recorded; more events use one heap block allocated at
//! the start.

use super::{
    Direction, Event, EventAction, EventHit, EventId, Observer, OdeError, Output, Solution, Stats,
    Step, Termination,
};

/// Events whose state fits on the stack without any allocation.
pub(crate) const STACK_EVENTS: usize = 16;

/// Per-event bookkeeping.
#[derive(Clone, Copy, Debug)]
struct EventState {
    /// g at the start of the current step.
    g_prev: f64,
    /// Last non-zero sign of g (0 while g has only been exactly zero).
    sign_prev: i8,
    /// Root located in the current step, NaN if none (or already handled).
    root: f64,
}

const EMPTY: EventState = EventState {
    g_prev: 0.0,
    sign_prev: 0,
    root: f64::NAN,
};

// Deliberately large: the point is to keep the common case off the heap.
#[allow(clippy::large_enum_variant)]
enum Store {
    Stack([EventState; STACK_EVENTS]),
    Heap(Vec<EventState>),
}

impl Store {
    fn new(n: usize) -> Self {
        if n <= STACK_EVENTS {
            Store::Stack([EMPTY; STACK_EVENTS])
        } else {
            Store::Heap(vec![EMPTY; n])
        }
    }

    fn slice_mut(&mut self, n: usize) -> &mut [EventState] {
        match self {
            Store::Stack(a) => &mut a[..n],
            Store::Heap(v) => &mut v[..n],
        }
    }
}

/// The sign of an event value g as the crossing rules use it: 1, −1, or 0 for an exact zero.
pub(crate) fn sign(g: f64) -> i8 {
    if g > 0.0 {
        1
    } else if g < 0.0 {
        -1
    } else {
        0
    }
}

/// A `Stop` event ended the integration.
pub(crate) struct Stop<const N: usize, Id> {
    /// Root time, s.
    pub t: f64,
    /// State at the root (from the interpolant).
    pub y: [f64; N],
    /// Index of the event.
    pub index: usize,
    /// Its identity.
    pub name: Id,
}

/// Observer calls, with de-duplication and the interval grid.
struct Emitter<O> {
    output: Output,
    observer: O,
    /// Time of the last call (bit pattern), to avoid two calls at the same time.
    last: Option<u64>,
    t0: f64,
    t_end: f64,
    dir: f64,
    /// Next interval index k (time t0 + k·dt).
    next_k: u64,
    /// The interval grid has reached t_end.
    interval_done: bool,
}

impl<O> Emitter<O> {
    fn emit<const N: usize>(&mut self, t: f64, y: &[f64; N])
    where
        O: Observer<N>,
    {
        if matches!(self.output, Output::None) || self.last == Some(t.to_bits()) {
            return;
        }
        self.last = Some(t.to_bits());
        self.observer.sample(t, y);
    }

    /// Emits the interval grid times up to `t_limit` (inclusive or not), with states from
    /// `at`.
    fn interval_until<const N: usize>(
        &mut self,
        t_limit: f64,
        inclusive: bool,
        at: &impl Fn(f64) -> [f64; N],
    ) where
        O: Observer<N>,
    {
        let Output::Interval(dt) = self.output else {
            return;
        };
        while !self.interval_done {
            let mut tk = self.t0 + self.dir * (self.next_k as f64) * dt;
            let snapped = self.dir * (self.t_end - tk) <= 1e-9 * dt;
            if snapped {
                tk = self.t_end;
            }
            let ahead = self.dir * (tk - t_limit);
            if ahead > 0.0 || (!inclusive && ahead == 0.0) {
                break;
            }
            let y = at(tk);
            self.emit(tk, &y);
            self.next_k += 1;
            self.interval_done = snapped;
        }
    }
}

/// Event and output bookkeeping for one integration.
pub(crate) struct Tracker<'e, 'a, const N: usize, O, Id: EventId> {
    events: &'e [Event<'a, N, Id>],
    store: Store,
    emitter: Emitter<O>,
    tol: f64,
    dir: f64,
    hits: Vec<EventHit<N, Id>>,
}

impl<'e, 'a, const N: usize, O, Id: EventId> Tracker<'e, 'a, N, O, Id>
where
    O: Observer<N>,
{
    /// Evaluates every event function at t0 and calls the observer at t0.
    pub(crate) fn new(
        events: &'e [Event<'a, N, Id>],
        t0: f64,
        y0: &[f64; N],
        t_end: f64,
        output: Output,
        observer: O,
        event_tolerance_s: f64,
    ) -> Result<Self, OdeError> {
        let mut store = Store::new(events.len());
        for (ev, st) in events.iter().zip(store.slice_mut(events.len())) {
            let g = (ev.function)(t0, y0);
            if !g.is_finite() {
                return Err(OdeError::NonFiniteEvent {
                    name: ev.name.name(),
                    t: t0,
                    state: y0.to_vec(),
                });
            }
            st.g_prev = g;
            st.sign_prev = sign(g);
        }
        let dir = if t_end < t0 { -1.0 } else { 1.0 };
        let mut emitter = Emitter {
            output,
            observer,
            last: None,
            t0,
            t_end,
            dir,
            next_k: 1,
            interval_done: false,
        };
        emitter.emit(t0, y0);
        Ok(Self {
            events,
            store,
            emitter,
            tol: event_tolerance_s,
            dir,
            hits: Vec::new(),
        })
    }

    /// Handles an accepted step from `t_old` to `t_new` (state `y_new`, derivative `f_new` there
    /// when the method has it), taken with the signed step size `h`: detects, locates and acts on events, then calls the observer. `interp(t)`
    /// is the step's dense output. Returns the stopping event if one fired.
    pub(crate) fn after_step(
        &mut self,
        t_old: f64,
        t_new: f64,
        h: f64,
        y_new: &[f64; N],
        f_new: Option<&[f64; N]>,
        interp: impl Fn(f64) -> [f64; N],
    ) -> Result<Option<Stop<N, Id>>, OdeError> {
        let at = |t: f64| {
            if t.to_bits() == t_new.to_bits() {
                *y_new
            } else {
                interp(t)
            }
        };
        let n = self.events.len();
        let states = self.store.slice_mut(n);
        let mut any = false;
        for (ev, st) in self.events.iter().zip(states.iter_mut()) {
            let g_new = (ev.function)(t_new, y_new);
            if !g_new.is_finite() {
                return Err(OdeError::NonFiniteEvent {
                    name: ev.name.name(),
                    t: t_new,
                    state: y_new.to_vec(),
                });
            }
            let s_new = sign(g_new);
            let sp = st.sign_prev;
            st.root = f64::NAN;
            if sp != 0 && s_new != sp {
                let rising = sp < 0;
                let wanted = match ev.direction {
                    Direction::Both => true,
                    Direction::Rising => rising,
                    Direction::Falling => !rising,
                };
                if wanted {
                    st.root = if s_new == 0 {
                        t_new
                    } else if st.g_prev == 0.0 {
                        // The previous step ended exactly on a root and g came back: the
                        // crossing is at the step start.
                        t_old
                    } else {
                        brent(
                            |t| (ev.function)(t, &at(t)),
                            t_old,
                            t_new,
                            st.g_prev,
                            g_new,
                            self.tol,
                        )
                    };
                    any = true;
                }
            }
            st.g_prev = g_new;
            st.sign_prev = if s_new != 0 { s_new } else { -sp };
        }
        // The observer sees the step first (up to the earliest stopping root), then its
        // samples and events in time order.
        let mut t_stop = f64::NAN;
        if any {
            for (ev, st) in self.events.iter().zip(states.iter()) {
                if ev.action == EventAction::Stop
                    && !st.root.is_nan()
                    && (t_stop.is_nan() || self.dir * (st.root - t_stop) < 0.0)
                {
                    t_stop = st.root;
                }
            }
        }
        if O::STEPS {
            if t_stop.is_nan() {
                self.emitter.observer.step(&Step {
                    t_old,
                    t_new,
                    h,
                    y_new,
                    f_new,
                    interp: &at,
                });
            } else {
                let y_stop = at(t_stop);
                self.emitter.observer.step(&Step {
                    t_old,
                    t_new: t_stop,
                    h,
                    y_new: &y_stop,
                    f_new: None,
                    interp: &at,
                });
            }
        }
        if any {
            loop {
                // Earliest remaining root (ties: lowest index).
                let mut best: Option<usize> = None;
                for (i, st) in states.iter().enumerate() {
                    if st.root.is_nan() {
                        continue;
                    }
                    match best {
                        Some(b) if self.dir * (st.root - states[b].root) >= 0.0 => {}
                        _ => best = Some(i),
                    }
                }
                let Some(i) = best else { break };
                let t_e = states[i].root;
                states[i].root = f64::NAN;
                let y_e = at(t_e);
                self.emitter.interval_until(t_e, false, &at);
                let ev = &self.events[i];
                self.hits.push(EventHit {
                    index: i,
                    name: ev.name,
                    t: t_e,
                    y: y_e,
                });
                self.emitter.emit(t_e, &y_e);
                if ev.action == EventAction::Stop {
                    return Ok(Some(Stop {
                        t: t_e,
                        y: y_e,
                        index: i,
                        name: ev.name,
                    }));
                }
            }
        }
        self.emitter.interval_until(t_new, true, &at);
        if matches!(self.emitter.output, Output::EveryStep) {
            self.emitter.emit(t_new, y_new);
        }
        Ok(None)
    }

    /// Calls the observer at the final point (unless it was just called there) and hands back
    /// the recorded events.
    pub(crate) fn finish(mut self, t: f64, y: &[f64; N]) -> Vec<EventHit<N, Id>> {
        self.emitter.emit(t, y);
        self.hits
    }

    /// The solution of an integration that a `Stop` event ended (the last observer call is
    /// at the root).
    pub(crate) fn stopped(self, stop: Stop<N, Id>, stats: Stats) -> Solution<N, Id> {
        let events = self.finish(stop.t, &stop.y);
        Solution {
            t: stop.t,
            y: stop.y,
            termination: Termination::Event {
                index: stop.index,
                name: stop.name,
            },
            events,
            stats,
        }
    }

    /// The solution of an integration that reached its end time at (t, y).
    pub(crate) fn ended(self, t: f64, y: [f64; N], stats: Stats) -> Solution<N, Id> {
        let events = self.finish(t, &y);
        Solution {
            t,
            y,
            termination: Termination::EndTime,
            events,
            stats,
        }
    }
}

/// Checks the arguments common to both integrators.
pub(crate) fn check_input<const N: usize>(
    t0: f64,
    y0: &[f64; N],
    t_end: f64,
    event_tolerance_s: f64,
    output: Output,
) -> Result<(), OdeError> {
    if !t0.is_finite() {
        return Err(OdeError::InvalidInput(format!("t0 = {t0} is not finite")));
    }
    if !t_end.is_finite() {
        return Err(OdeError::InvalidInput(format!(
            "t_end = {t_end} is not finite"
        )));
    }
    if let Some(i) = y0.iter().position(|v| !v.is_finite()) {
        return Err(OdeError::InvalidInput(format!(
            "initial state component {i} is not finite: {y0:?}"
        )));
    }
    if !(event_tolerance_s > 0.0 && event_tolerance_s.is_finite()) {
        return Err(OdeError::InvalidInput(format!(
            "event tolerance {event_tolerance_s} s must be positive and finite"
        )));
    }
    if let Output::Interval(dt) = output {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(OdeError::InvalidInput(format!(
                "output interval {dt} s must be positive and finite"
            )));
        }
    }
    Ok(())
}

/// Brent's root finder on [a, b] where f(a) = fa and f(b) = fb have opposite signs. Returns a
/// point within `tol` (plus a few ulps) of a root.
pub(crate) fn brent(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let (mut c, mut fc) = (b, fb);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            // Inverse quadratic interpolation, or secant when only two points are distinct.
            let s = fb / fa;
            let (mut p, mut q);
            if a.to_bits() == c.to_bits() {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            // The event function broke down inside the step: fall back to the bracket end
            // nearest the last good point.
            return a;
        }
    }
    b
}

/// What both adaptive integrators do before their first step: check the input and options,
/// answer a zero-length span at once, evaluate the first derivative (which must be finite) and
/// set up the event tracker.
// Built once per integration and unpacked at once; boxing the large variant would allocate.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Start<'e, 'a, const N: usize, O, Id: EventId> {
    /// t_end = t0: the solution is the initial state.
    Done(Solution<N, Id>),
    /// Go on from here.
    Run {
        /// Event and observer bookkeeping.
        tracker: Tracker<'e, 'a, N, O, Id>,
        /// f(t0, y0).
        k1: [f64; N],
        /// Counts so far (the one evaluation of k1).
        stats: Stats,
        /// Integration direction, ±1.
        dir: f64,
        /// |t_end − t0|.
        span: f64,
    },
}

/// See [`Start`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn start<'e, 'a, const N: usize, F, O, Id: EventId>(
    rhs: &mut F,
    t0: f64,
    y0: &[f64; N],
    t_end: f64,
    events: &'e [Event<'a, N, Id>],
    options: &super::Options,
    output: Output,
    observer: O,
) -> Result<Start<'e, 'a, N, O, Id>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
    O: Observer<N>,
{
    check_input(t0, y0, t_end, options.event_tolerance_s, output)?;
    super::dopri5::check_options(options)?;
    let mut stats = Stats::default();
    let span = (t_end - t0).abs();
    if span == 0.0 {
        let tracker = Tracker::new(
            events,
            t0,
            y0,
            t_end,
            output,
            observer,
            options.event_tolerance_s,
        )?;
        return Ok(Start::Done(tracker.ended(t0, *y0, stats)));
    }
    let dir = if t_end < t0 { -1.0 } else { 1.0 };
    let mut k1 = [0.0; N];
    rhs(t0, y0, &mut k1);
    stats.rhs_evaluations += 1;
    if !k1.iter().all(|v| v.is_finite()) {
        return Err(OdeError::NonFiniteDerivative {
            t: t0,
            state: y0.to_vec(),
        });
    }
    let tracker = Tracker::new(
        events,
        t0,
        y0,
        t_end,
        output,
        observer,
        options.event_tolerance_s,
    )?;
    Ok(Start::Run {
        tracker,
        k1,
        stats,
        dir,
        span,
    })
}

#[cfg(test)]
mod tests {
    use super::brent;

    #[test]
    fn brent_finds_cubic_root_to_tolerance() {
        let f = |x: f64| x * x * x - 2.0;
        let r = brent(f, 0.0, 3.0, f(0.0), f(3.0), 1e-13);
        assert!((r - 2f64.cbrt()).abs() < 1e-12, "{r}");
        // Reversed bracket.
        let r = brent(f, 3.0, 0.0, f(3.0), f(0.0), 1e-13);
        assert!((r - 2f64.cbrt()).abs() < 1e-12, "{r}");
    }
}
