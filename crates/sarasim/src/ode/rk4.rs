//! Classical fixed-step fourth-order Runge-Kutta, for convergence studies.
//!
//! The method (Kutta 1901; HNW I §II.1, Table 1.2, "the" Runge-Kutta method):
//! k1 = f(t, y), k2 = f(t + h/2, y + h/2 k1), k3 = f(t + h/2, y + h/2 k2),
//! k4 = f(t + h, y + h k3), y_{n+1} = y + h/6 (k1 + 2 k2 + 2 k3 + k4). Global error O(h⁴).
//!
//! Steps are equal, t_k = t0 + k (t_end − t0)/n (computed by multiplication; the last is
//! t_end exactly).
//!
//! Events use the same detection, ordering and Brent location as [`super::dopri5::integrate`]
//! (the shared `driver` module), on the cubic Hermite interpolant through
//! (y_n, f_n) and (y_{n+1}, f_{n+1}); f_{n+1} is the next step's k1, so the interpolant costs
//! one extra evaluation in total (at the very end). Its local error is O(h⁴), the same order
//! as the method's global error, so located event times converge at order 4 with the
//! solution.

use super::driver::{Tracker, check_input};
use super::{Event, EventId, OdeError, Output, Solution, Stats};

/// Default tolerance on event times for [`integrate_fixed`], s.
pub const EVENT_TOLERANCE_S: f64 = 1e-12;

/// Integrates dy/dt = f(t, y) from `t0` to `t_end` with `n_steps` equal steps (backwards when
/// t_end < t0), stopping at the first `Stop` event. Event times are located to
/// [`EVENT_TOLERANCE_S`]; no observer.
pub fn integrate_fixed<const N: usize, F, Id: EventId>(
    rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    n_steps: usize,
    events: &[Event<'_, N, Id>],
) -> Result<Solution<N, Id>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    integrate_fixed_with(
        rhs,
        t0,
        y0,
        t_end,
        n_steps,
        events,
        EVENT_TOLERANCE_S,
        Output::None,
        |_, _| {},
    )
}

/// [`integrate_fixed`] with an event tolerance and an observer called as `output` says (at
/// t0, every step or on an interval grid from the Hermite interpolant, at events, at the end).
#[allow(clippy::too_many_arguments)]
pub fn integrate_fixed_with<const N: usize, F, O, Id: EventId>(
    mut rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    n_steps: usize,
    events: &[Event<'_, N, Id>],
    event_tolerance_s: f64,
    output: Output,
    observer: O,
) -> Result<Solution<N, Id>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
    O: FnMut(f64, &[f64; N]),
{
    check_input(t0, &y0, t_end, event_tolerance_s, output)?;
    let mut stats = Stats::default();
    let span = t_end - t0;
    if span == 0.0 {
        let tracker = Tracker::new(
            events,
            t0,
            &y0,
            t_end,
            output,
            super::Sampler(observer),
            event_tolerance_s,
        )?;
        return Ok(tracker.ended(t0, y0, stats));
    }
    if n_steps == 0 {
        return Err(OdeError::InvalidInput("n_steps must be at least 1".into()));
    }
    let h = span / n_steps as f64;
    let mut f = [0.0; N];
    let mut eval = |t: f64, y: &[f64; N], out: &mut [f64; N], stats: &mut Stats| {
        rhs(t, y, out);
        stats.rhs_evaluations += 1;
        if out.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(OdeError::NonFiniteDerivative {
                t,
                state: y.to_vec(),
            })
        }
    };
    eval(t0, &y0, &mut f, &mut stats)?;
    let mut tracker = Tracker::new(
        events,
        t0,
        &y0,
        t_end,
        output,
        super::Sampler(observer),
        event_tolerance_s,
    )?;
    let need_f_end = !events.is_empty() || matches!(output, Output::Interval(_));
    let mut t = t0;
    let mut y = y0;
    let (mut k2, mut k3, mut k4, mut ys) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
    for step in 1..=n_steps {
        let k1 = f;
        for i in 0..N {
            ys[i] = y[i] + 0.5 * h * k1[i];
        }
        eval(t + 0.5 * h, &ys, &mut k2, &mut stats)?;
        for i in 0..N {
            ys[i] = y[i] + 0.5 * h * k2[i];
        }
        eval(t + 0.5 * h, &ys, &mut k3, &mut stats)?;
        for i in 0..N {
            ys[i] = y[i] + h * k3[i];
        }
        eval(t + h, &ys, &mut k4, &mut stats)?;
        let mut y_new = [0.0; N];
        for i in 0..N {
            y_new[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let t_new = if step == n_steps {
            t_end
        } else {
            t0 + step as f64 * h
        };
        // f at the new point: the next step's k1 and the interpolant's end slope.
        if step < n_steps || need_f_end {
            eval(t_new, &y_new, &mut f, &mut stats)?;
        }
        stats.accepted_steps += 1;
        let (t_old, y_old, f_new) = (t, y, f);
        let hh = t_new - t_old;
        let f_end = (step < n_steps || need_f_end).then_some(&f_new);
        let stop = tracker.after_step(t_old, t_new, hh, &y_new, f_end, |tq| {
            hermite(&y_old, &k1, &y_new, &f_new, (tq - t_old) / hh, hh)
        })?;
        if let Some(stop) = stop {
            return Ok(tracker.stopped(stop, stats));
        }
        t = t_new;
        y = y_new;
    }
    Ok(tracker.ended(t, y, stats))
}

/// Cubic Hermite interpolation at θ ∈ [0, 1] through (y0, f0) and (y1, f1) on a step of
/// signed size h.
fn hermite<const N: usize>(
    y0: &[f64; N],
    f0: &[f64; N],
    y1: &[f64; N],
    f1: &[f64; N],
    th: f64,
    h: f64,
) -> [f64; N] {
    let th2 = th * th;
    let th3 = th2 * th;
    let h00 = 2.0 * th3 - 3.0 * th2 + 1.0;
    let h10 = th3 - 2.0 * th2 + th;
    let h01 = -2.0 * th3 + 3.0 * th2;
    let h11 = th3 - th2;
    let mut y = [0.0; N];
    for i in 0..N {
        y[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i];
    }
    y
}
