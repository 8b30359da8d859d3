//! Dormand-Prince 5(4) with PI step control, dense output and event location.
//!
//! The method (Dormand & Prince 1980, "A family of embedded Runge-Kutta formulae", J. Comput.
//! Appl. Math. 6, 19-26; tableau as in Hairer, Nørsett & Wanner, *Solving Ordinary
//! Differential Equations I*, 2nd ed., §II.5, Table 5.2): seven stages, the seventh evaluated
//! at the new point so that it is the next step's first (FSAL: six right-hand-side evaluations
//! per step). The solution is propagated with the 5th-order weights; the difference to the
//! embedded 4th-order solution estimates the local error.
//!
//! Error norm (HNW I, eq. II.4.11): err = sqrt( (1/N) Σ_i (e_i / sc_i)² ) with
//! sc_i = atol + rtol · max(|y_i|, |y_new_i|). A step is accepted when err ≤ 1.
//!
//! Step-size control: the PI controller of HNW I §II.4 (and Hairer's `dopri5.f`):
//! h_new = h · clamp( (1/0.9) · err^(-α) · err_old^β )⁻¹ with β = 0.04, α = 0.2 − 0.75 β
//! = 0.17, safety 0.9, the factor h_new/h kept in [0.2, 10]; after a rejection the step may
//! not grow. `err_old` is the last accepted error (floored at 1e-4).
//!
//! Initial step (HNW I §II.4, "Starting step size"; Hairer's `hinit`): d0 = ‖y0‖,
//! d1 = ‖f0‖, h0 = 0.01 d0/d1 (1e-6 when either is below 1e-5), an explicit Euler step of h0
//! gives d2 = ‖f1 − f0‖/h0, h1 = (0.01 / max(d1, d2))^(1/5), h = min(100 h0, h1, h_max).
//!
//! Dense output: Hairer's continuous extension of DOPRI5 (`contd5` in `dopri5.f`, after
//! Shampine 1986, "Some practical Runge-Kutta formulas", Math. Comp. 46, 135-150; HNW I
//! §II.6), a quartic in θ = (t − t_n)/h that matches y_n, y_{n+1} and both end derivatives
//! and costs no extra evaluation. It is of order 4 (local error O(h⁵), one power below the
//! step's O(h⁶)); the tests measure 5.03 for the exponent. docs/models.md (Integrator)
//! explains why that is enough for event location: at every tolerance the interpolation
//! error stays far below the accumulated global error.
//!
//! A non-finite stage derivative rejects the step and retries with a quarter of it (a trial
//! step may leave the domain of a model, e.g. a negative altitude); only when that would go
//! below `h_min` is [`OdeError::NonFiniteDerivative`] returned, with the failing stage's time
//! and state. A non-finite derivative at the start point fails at once.
//!
//! Integration backwards (t_end < t0) is supported: all steps are signed internally.

use super::driver::{Start, check_input, start};
use super::{Event, EventId, OdeError, Options, Output, Solution, Stats, Termination};

// Nodes.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
// Coupling coefficients.
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights (= the last row, FSAL).
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error weights b_i − b̂_i.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's contd5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// PI controller: safety factor.
pub const SAFETY: f64 = 0.9;
/// PI controller: β (weight of the previous error).
pub const BETA: f64 = 0.04;
/// PI controller: exponent α of the current error, 1/5 − 0.75 β.
pub const ALPHA: f64 = 0.2 - 0.75 * BETA;
/// Smallest step-size ratio h_new / h.
pub const FAC_MIN: f64 = 0.2;
/// Largest step-size ratio h_new / h.
pub const FAC_MAX: f64 = 10.0;
/// Step reduction after a non-finite stage derivative or a non-finite error estimate.
const NON_FINITE_SHRINK: f64 = 0.25;

/// The continuous extension of one DOPRI5 step: y(t) for t in [t_n, t_n + h].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DenseOutput<const N: usize> {
    t_old: f64,
    h: f64,
    r: [[f64; N]; 5],
}

impl<const N: usize> DenseOutput<N> {
    fn new(t_old: f64, h: f64, y: &[f64; N], y_new: &[f64; N], k: &[[f64; N]; 7]) -> Self {
        let mut r = [[0.0; N]; 5];
        for i in 0..N {
            let dy = y_new[i] - y[i];
            let bspl = h * k[0][i] - dy;
            r[0][i] = y[i];
            r[1][i] = dy;
            r[2][i] = bspl;
            r[3][i] = dy - h * k[6][i] - bspl;
            r[4][i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
        Self { t_old, h, r }
    }

    /// Start of the step, s.
    pub fn t_start(&self) -> f64 {
        self.t_old
    }

    /// Signed step, s.
    pub fn step(&self) -> f64 {
        self.h
    }

    /// The interpolated state at `t` (meant for t inside the step; it extrapolates outside).
    pub fn evaluate(&self, t: f64) -> [f64; N] {
        let th = (t - self.t_old) / self.h;
        let th1 = 1.0 - th;
        let r = &self.r;
        let mut y = [0.0; N];
        for i in 0..N {
            y[i] = r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])));
        }
        y
    }
}

/// One DOPRI5 step, for tests and studies: the 5th-order solution, the local error estimate
/// (5th minus embedded 4th order) and the dense output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResult<const N: usize> {
    /// State at t + h.
    pub y: [f64; N],
    /// Local error estimate h Σ (b_i − b̂_i) k_i.
    pub error_estimate: [f64; N],
    /// Continuous extension over the step.
    pub dense: DenseOutput<N>,
}

/// A stage derivative was not finite: at this time and stage state.
pub(super) struct StageFailure<const N: usize> {
    pub(super) t: f64,
    pub(super) y: [f64; N],
}

struct RawStep<const N: usize> {
    y_new: [f64; N],
    /// k1..k7; k7 = f(t + h, y_new).
    k: [[f64; N]; 7],
}

#[inline]
pub(super) fn eval<const N: usize, F>(
    rhs: &mut F,
    t: f64,
    y: &[f64; N],
    out: &mut [f64; N],
    stats: &mut Stats,
) -> Result<(), StageFailure<N>>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    rhs(t, y, out);
    stats.rhs_evaluations += 1;
    if out.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(StageFailure { t, y: *y })
    }
}

/// The seven stages of a step of signed size `h` from (t, y) with f(t, y) = `k1`.
#[inline]
fn raw_step<const N: usize, F>(
    rhs: &mut F,
    t: f64,
    y: &[f64; N],
    k1: &[f64; N],
    h: f64,
    stats: &mut Stats,
) -> Result<RawStep<N>, StageFailure<N>>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut k5 = [0.0; N];
    let mut k6 = [0.0; N];
    let mut k7 = [0.0; N];
    let mut ys = [0.0; N];
    for i in 0..N {
        ys[i] = y[i] + h * A21 * k1[i];
    }
    eval(rhs, t + C2 * h, &ys, &mut k2, stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
    }
    eval(rhs, t + C3 * h, &ys, &mut k3, stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
    }
    eval(rhs, t + C4 * h, &ys, &mut k4, stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
    }
    eval(rhs, t + C5 * h, &ys, &mut k5, stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
    }
    eval(rhs, t + h, &ys, &mut k6, stats)?;
    let mut y_new = [0.0; N];
    for i in 0..N {
        y_new[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
    }
    eval(rhs, t + h, &y_new, &mut k7, stats)?;
    Ok(RawStep {
        y_new,
        k: [*k1, k2, k3, k4, k5, k6, k7],
    })
}

#[inline(always)]
fn error_estimate<const N: usize>(k: &[[f64; N]; 7], h: f64) -> [f64; N] {
    let mut e = [0.0; N];
    for i in 0..N {
        e[i] = h
            * (E1 * k[0][i]
                + E3 * k[2][i]
                + E4 * k[3][i]
                + E5 * k[4][i]
                + E6 * k[5][i]
                + E7 * k[6][i]);
    }
    e
}

/// Hairer's error norm of the estimate `e` (see the module header).
fn error_norm<const N: usize>(
    y: &[f64; N],
    y_new: &[f64; N],
    k: &[[f64; N]; 7],
    h: f64,
    rtol: f64,
    atol: f64,
) -> f64 {
    if N == 0 {
        return 0.0;
    }
    let e = error_estimate(k, h);
    let mut sum = 0.0;
    for i in 0..N {
        let sc = atol + rtol * y[i].abs().max(y_new[i].abs());
        let r = e[i] / sc;
        sum += r * r;
    }
    (sum / N as f64).sqrt()
}

fn rms_scaled<const N: usize>(v: &[f64; N], sc: &[f64; N]) -> f64 {
    if N == 0 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 0..N {
        let r = v[i] / sc[i];
        s += r * r;
    }
    (s / N as f64).sqrt()
}

/// Starting step magnitude (see the module header). `dir` is ±1.
#[allow(clippy::too_many_arguments)]
fn initial_step<const N: usize, F>(
    rhs: &mut F,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    dir: f64,
    span: f64,
    options: &Options,
    stats: &mut Stats,
) -> f64
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let mut sc = [0.0; N];
    for i in 0..N {
        sc[i] = options.atol + options.rtol * y0[i].abs();
    }
    let d0 = rms_scaled(y0, &sc);
    let d1 = rms_scaled(f0, &sc);
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(options.h_max).min(span);
    let mut y1 = [0.0; N];
    for i in 0..N {
        y1[i] = y0[i] + dir * h0 * f0[i];
    }
    let mut f1 = [0.0; N];
    rhs(t0 + dir * h0, &y1, &mut f1);
    stats.rhs_evaluations += 1;
    if !f1.iter().all(|v| v.is_finite()) {
        // The probe left the model's domain; the step loop shrinks from here if needed.
        return h0;
    }
    let mut df = [0.0; N];
    for i in 0..N {
        df[i] = f1[i] - f0[i];
    }
    let d2 = rms_scaled(&df, &sc) / h0;
    let dmax = d1.max(d2);
    let h1 = if dmax <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dmax).powf(1.0 / 5.0)
    };
    (100.0 * h0).min(h1).min(options.h_max).min(span)
}

/// A step below `h_min`, or too small to change t in floating point (Hairer's test
/// 0.1 |h| ≤ |t| ε).
pub(super) fn too_small(h: f64, t: f64, h_min: f64) -> bool {
    h < h_min || 0.1 * h <= t.abs() * f64::EPSILON
}

pub(super) fn check_options(options: &Options) -> Result<(), OdeError> {
    let pos = |v: f64| v > 0.0 && v.is_finite();
    if !pos(options.rtol) {
        return Err(OdeError::InvalidInput(format!(
            "rtol = {} must be positive and finite",
            options.rtol
        )));
    }
    if !pos(options.atol) {
        return Err(OdeError::InvalidInput(format!(
            "atol = {} must be positive and finite",
            options.atol
        )));
    }
    if options.h_max.is_nan() || options.h_max <= 0.0 {
        return Err(OdeError::InvalidInput(format!(
            "h_max = {} s must be positive",
            options.h_max
        )));
    }
    if !(options.h_min >= 0.0 && options.h_min.is_finite()) {
        return Err(OdeError::InvalidInput(format!(
            "h_min = {} s must be non-negative and finite",
            options.h_min
        )));
    }
    if let Some(h) = options.h_initial {
        if !(h.is_finite() && h.abs() > 0.0) {
            return Err(OdeError::InvalidInput(format!(
                "h_initial = {h} s must be non-zero and finite"
            )));
        }
    }
    Ok(())
}

/// Integrates dy/dt = f(t, y) from `t0` to `t_end` (which may be below `t0`: integration runs
/// backwards), stopping early at the first [`super::EventAction::Stop`] event.
///
/// `rhs(t, y, dydt)` writes the derivative. `events` are located on the dense output after
/// each accepted step (earliest root first); `Record` events are returned in
/// [`Solution::events`], a `Stop` event ends the solution exactly at its root.
/// `observer(t, y)` is called at t0, as `output` says, at every event and at the final point,
/// never twice at the same time. `t_end` is hit exactly: the last step is shortened (or
/// stretched by at most 1 %) to land on it.
///
/// Errors: [`OdeError::InvalidInput`] for non-finite t0, t_end or y0, non-positive
/// tolerances and similar; [`OdeError::StepSizeUnderflow`], [`OdeError::TooManySteps`],
/// [`OdeError::NonFiniteDerivative`], [`OdeError::NonFiniteEvent`] with the time and state
/// where it happened.
///
/// No heap allocation happens unless an event is recorded (or more than 16 event functions
/// are given, which costs one allocation at the start).
///
/// ```
/// use sarasim::ode::{self, Direction, Event, EventAction, Options, Output, Termination};
/// // Falling body: y = [height, vertical speed]; stop at the ground.
/// let g = 9.80665;
/// let ground = |_t: f64, y: &[f64; 2]| y[0];
/// let events = [Event { name: "ground", function: &ground, direction: Direction::Falling,
///                       action: EventAction::Stop }];
/// let sol = ode::integrate(|_t, y: &[f64; 2], dy: &mut [f64; 2]| { dy[0] = y[1]; dy[1] = -g; },
///     0.0, [100.0, 0.0], 60.0, &events, &Options::default(), Output::None, |_, _| {}).unwrap();
/// assert!(matches!(sol.termination, Termination::Event { name: "ground", .. }));
/// assert!((sol.t - (2.0 * 100.0 / g).sqrt()).abs() < 1e-9);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn integrate<const N: usize, F, O, Id: EventId>(
    rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    events: &[Event<'_, N, Id>],
    options: &Options,
    output: Output,
    observer: O,
) -> Result<Solution<N, Id>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
    O: FnMut(f64, &[f64; N]),
{
    run(
        rhs,
        t0,
        y0,
        t_end,
        events,
        options,
        output,
        super::Sampler(observer),
    )
}

/// [`integrate`] with any [`Observer`] (see [`super::integrate_observed`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn run<const N: usize, F, O, Id: EventId>(
    mut rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    events: &[Event<'_, N, Id>],
    options: &Options,
    output: Output,
    observer: O,
) -> Result<Solution<N, Id>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
    O: super::Observer<N>,
{
    let (mut tracker, mut k1, mut stats, dir, span) =
        match start(&mut rhs, t0, &y0, t_end, events, options, output, observer)? {
            Start::Done(solution) => return Ok(solution),
            Start::Run {
                tracker,
                k1,
                stats,
                dir,
                span,
            } => (tracker, k1, stats, dir, span),
        };
    let need_dense = !events.is_empty() || matches!(output, Output::Interval(_)) || O::STEPS;

    let mut h = match options.h_initial {
        Some(h) => h.abs().min(options.h_max).min(span),
        None => initial_step(&mut rhs, t0, &y0, &k1, dir, span, options, &mut stats),
    };
    let mut t = t0;
    let mut y = y0;
    // err_old^(-β) of the last accepted step (err_old floored at 1e-4; 1e-4 at the start).
    // Kept as a power so each step needs one ln and one or two exp instead of two powf
    // (which were 30 % of the run time in the oscillator benchmark).
    let mut err_old_pow_beta: f64 = (-BETA * 1e-4f64.ln()).exp();
    let mut rejected_last = false;
    let mut steps = 0usize;

    loop {
        if steps >= options.max_steps {
            return Err(OdeError::TooManySteps {
                t,
                steps: options.max_steps,
                state: y.to_vec(),
            });
        }
        if stats.rhs_evaluations >= options.max_rhs_evaluations {
            return Err(OdeError::WorkBudgetExhausted {
                t,
                budget: options.max_rhs_evaluations,
                state: y.to_vec(),
            });
        }
        let remaining = (t_end - t).abs();
        let (h_step, last) = if remaining <= (1.01 * h).min(options.h_max) {
            (remaining, true)
        } else {
            (h, false)
        };
        // A last step dictated by t_end may be short; any other step must not underflow.
        if !last && too_small(h, t, options.h_min) {
            return Err(OdeError::StepSizeUnderflow {
                t,
                h,
                state: y.to_vec(),
            });
        }
        steps += 1;
        let hs = dir * h_step;
        let raw = match raw_step(&mut rhs, t, &y, &k1, hs, &mut stats) {
            Ok(raw) => Some(raw),
            Err(fail) => {
                if too_small(NON_FINITE_SHRINK * h_step, t, options.h_min) {
                    return Err(OdeError::NonFiniteDerivative {
                        t: fail.t,
                        state: fail.y.to_vec(),
                    });
                }
                None
            }
        };
        let err = match &raw {
            Some(raw) => error_norm(&y, &raw.y_new, &raw.k, hs, options.rtol, options.atol),
            None => f64::INFINITY,
        };
        let raw = match raw {
            Some(raw) if err.is_finite() => raw,
            _ => {
                // Non-finite derivative or error estimate: retry with a much smaller step.
                stats.rejected_steps += 1;
                rejected_last = true;
                h = NON_FINITE_SHRINK * h_step;
                continue;
            }
        };
        let ln_err = err.ln();
        let fac11 = (ALPHA * ln_err).exp(); // err^α
        if err <= 1.0 {
            let fac = (fac11 * err_old_pow_beta / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            err_old_pow_beta = (-BETA * ln_err.max(1e-4f64.ln())).exp();
            let mut h_new = (h_step / fac).min(options.h_max);
            if rejected_last {
                h_new = h_new.min(h_step);
            }
            rejected_last = false;
            stats.accepted_steps += 1;

            let t_new = if last { t_end } else { t + hs };
            let dense = need_dense.then(|| DenseOutput::new(t, hs, &y, &raw.y_new, &raw.k));
            let y_new = raw.y_new;
            let stop =
                tracker.after_step(t, t_new, hs, &y_new, Some(&raw.k[6]), |tq| match &dense {
                    Some(d) => d.evaluate(tq),
                    None => y_new,
                })?;
            if let Some(stop) = stop {
                return Ok(tracker.stopped(stop, stats));
            }
            t = t_new;
            y = y_new;
            k1 = raw.k[6];
            if last {
                return Ok(tracker.ended(t, y, stats));
            }
            h = h_new;
        } else {
            stats.rejected_steps += 1;
            rejected_last = true;
            h = h_step / (1.0 / FAC_MIN).min(fac11 / SAFETY);
        }
    }
}

/// Takes one DOPRI5 step of signed size `h` from (t, y) without error control: the
/// 5th-order solution, the error estimate and the dense output. For tests and studies.
pub fn single_step<const N: usize, F>(
    mut rhs: F,
    t: f64,
    y: [f64; N],
    h: f64,
) -> Result<StepResult<N>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let mut stats = Stats::default();
    let mut k1 = [0.0; N];
    eval(&mut rhs, t, &y, &mut k1, &mut stats).map_err(|f| OdeError::NonFiniteDerivative {
        t: f.t,
        state: f.y.to_vec(),
    })?;
    let raw = raw_step(&mut rhs, t, &y, &k1, h, &mut stats).map_err(|f| {
        OdeError::NonFiniteDerivative {
            t: f.t,
            state: f.y.to_vec(),
        }
    })?;
    Ok(StepResult {
        y: raw.y_new,
        error_estimate: error_estimate(&raw.k, h),
        dense: DenseOutput::new(t, h, &y, &raw.y_new, &raw.k),
    })
}

/// Integrates with `n_steps` equal DOPRI5 steps and no error control or events: for measuring
/// the method's convergence order. `t_end` is hit exactly.
pub fn integrate_fixed_steps<const N: usize, F>(
    mut rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    n_steps: usize,
) -> Result<Solution<N>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    check_input(t0, &y0, t_end, 1.0, Output::None)?;
    if n_steps == 0 {
        return Err(OdeError::InvalidInput("n_steps must be at least 1".into()));
    }
    let mut stats = Stats::default();
    let h = (t_end - t0) / n_steps as f64;
    let mut y = y0;
    let mut t = t0;
    let mut k1 = [0.0; N];
    let fail = |f: StageFailure<N>| OdeError::NonFiniteDerivative {
        t: f.t,
        state: f.y.to_vec(),
    };
    eval(&mut rhs, t0, &y0, &mut k1, &mut stats).map_err(fail)?;
    for step in 1..=n_steps {
        let raw = raw_step(&mut rhs, t, &y, &k1, h, &mut stats).map_err(fail)?;
        y = raw.y_new;
        k1 = raw.k[6];
        t = if step == n_steps {
            t_end
        } else {
            t0 + step as f64 * h
        };
        stats.accepted_steps += 1;
    }
    Ok(Solution {
        t,
        y,
        termination: Termination::EndTime,
        events: Vec::new(),
        stats,
    })
}
