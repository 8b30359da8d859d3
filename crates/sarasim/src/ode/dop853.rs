//! Dormand-Prince 8(5,3) with step control, 7th-order dense output and event location.
//!
//! The method is Hairer's `dop853.f` (version of 25 April 1996, small corrections 4 March 2002;
//! Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., 1993,
//! §II.5 (the Dormand-Prince 8(7) pair of Prince & Dormand 1981, "High order embedded
//! Runge-Kutta formulae", J. Comput. Appl. Math. 7, 67-75, with Hairer's modified error
//! estimator) and §II.10 (the code)). The coefficients (`dop853/tableau.rs`) are the published ones of
//! `dop853.f`, digit for digit; the unit tests check the row sums (Σ_j a_ij = c_i), the
//! order conditions of the 8th-order weights, those of the embedded 5th- and 3rd-order
//! estimators and of the dense-output stages.
//!
//! Step: twelve stages k1..k12 (k12 at t + h), the solution
//! y_{n+1} = y_n + h Σ b_i k_i (i = 1, 6..12). After acceptance, f(t + h, y_{n+1}) is the
//! next step's k1 (FSAL): 12 evaluations per accepted step, 11 per rejected one.
//!
//! Error estimate (`dop853.f`, HNW I §II.10): two embedded estimates, of order 5,
//! e5 = h Σ er_i k_i, and of order 3, e3 = h (Σ b_i k_i − bhh1 k1 − bhh2 k9 − bhh3 k12);
//! with sc_i = atol + rtol·max(|y_i|, |y_new_i|), s5 = Σ (e5_i/(h sc_i))², s3 likewise,
//! err = |h| · s5 / sqrt(N · (s5 + 0.01 s3)). For small h the 5th-order term dominates,
//! err ≈ |h| sqrt(s5/N) (Hairer's norm of e5), but the 3rd-order term keeps the estimate
//! honest when the step is so long that e5 is accidentally small. Accept when err ≤ 1.
//!
//! Step-size control (`dop853.f`): fac11 = err^(1/8 − 0.2 β), with β = 0 (the code's default,
//! so it is a plain I controller; err_old is still tracked for β ≠ 0), safety 0.9,
//! fac = clamp(fac11 · err_old^(−β) / 0.9, 1/6, 1/0.333), h_new = h / fac: the step ratio stays
//! in [0.333, 6]. After a rejection h_new = h / min(1/0.333, fac11/0.9) and the next accepted
//! step may not grow. err_old is the last accepted error floored at 1e-4.
//!
//! Initial step (`hinit` of `dop853.f` with iord = 8; HNW I §II.4): with sk_i = atol +
//! rtol·|y0_i|, dnf = Σ (f0_i/sk_i)², dny = Σ (y0_i/sk_i)², h0 = 0.01 sqrt(dny/dnf) (1e-6 if
//! either sum is ≤ 1e-10), h0 ≤ h_max; one explicit Euler step gives
//! der2 = sqrt(Σ ((f1_i − f0_i)/sk_i)²) / h0, der12 = max(der2, sqrt(dnf)),
//! h1 = (0.01/der12)^(1/8) (max(1e-6, 1e-3 h0) if der12 ≤ 1e-15), h = min(100 h0, h1, h_max).
//! (The sums are not divided by N, as in the Fortran; `dopri5` uses RMS norms here.)
//!
//! Dense output (`contd8` of `dop853.f`): three more stages k14..k16 at c = 0.1, 0.2, 7/9
//! (using k13 = f(t + h, y_{n+1})) give a polynomial of degree 7 in θ = (t − t_n)/h,
//! y(θ) = r0 + θ (r1 + (1−θ) (r2 + θ (r3 + (1−θ) (r4 + θ (r5 + (1−θ) (r6 + θ r7)))))),
//! through y_n and y_{n+1} with both end slopes, of order 7 (local error O(h⁸)). The three
//! stages are evaluated only for a step whose interpolant is actually used (an event crossing
//! to locate, an output time inside the step); `Stats::rhs_evaluations` counts them.
//!
//! Failures are handled as in [`super::dopri5`]: a non-finite stage derivative (including the
//! FSAL evaluation) or error estimate rejects the step and retries with a quarter of it,
//! failing with [`OdeError::NonFiniteDerivative`] only when that would go below `h_min`. A
//! non-finite derivative at one of the three dense-output stages, after all twelve stages of
//! the step were finite, cannot be retried (the step is already handed on): it ends the
//! integration with [`OdeError::NonFiniteDerivative`] at that stage. The stiffness detection
//! of `dop853.f` is not implemented.
//!
//! Integration backwards (t_end < t0) is supported: all steps are signed internally.

use std::cell::{Cell, OnceCell, RefCell};

use super::dopri5::{StageFailure, eval, too_small};
use super::driver::{Start, check_input, start};
use super::{Event, EventId, OdeError, Options, Output, Solution, Stats, Termination};

mod tableau;

use tableau::*;

/// Step control: safety factor.
pub const SAFETY: f64 = 0.9;
/// Step control: β of the stabilised (PI) controller; 0 in `dop853.f` by default.
pub const BETA: f64 = 0.0;
/// Step control: exponent of the current error, 1/8 − 0.2 β.
pub const EXPO1: f64 = 1.0 / 8.0 - 0.2 * BETA;
/// Smallest step-size ratio h_new / h (`fac1` of `dop853.f`).
pub const FAC1: f64 = 0.333;
/// Largest step-size ratio h_new / h (`fac2` of `dop853.f`).
pub const FAC2: f64 = 6.0;
/// Step reduction after a non-finite stage derivative or a non-finite error estimate.
const NON_FINITE_SHRINK: f64 = 0.25;

/// The continuous extension of one DOP853 step: y(t) for t in [t_n, t_n + h].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DenseOutput<const N: usize> {
    t_old: f64,
    h: f64,
    r: [[f64; N]; 8],
}

impl<const N: usize> DenseOutput<N> {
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
        let s = (t - self.t_old) / self.h;
        let s1 = 1.0 - s;
        let r = &self.r;
        let mut y = [0.0; N];
        for i in 0..N {
            let conpar = r[4][i] + s * (r[5][i] + s1 * (r[6][i] + s * r[7][i]));
            y[i] = r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * conpar)));
        }
        y
    }
}

/// One DOP853 step, for tests and studies: the 8th-order solution, the two embedded error
/// estimates and the dense output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResult<const N: usize> {
    /// State at t + h.
    pub y: [f64; N],
    /// The 5th-order error estimate h Σ er_i k_i.
    pub error_estimate_5: [f64; N],
    /// The 3rd-order error estimate h (Σ b_i k_i − bhh1 k1 − bhh2 k9 − bhh3 k12).
    pub error_estimate_3: [f64; N],
    /// Continuous extension over the step.
    pub dense: DenseOutput<N>,
}

/// The twelve stages of a step (k[0] = k1 ... k[11] = k12) and the new state.
struct RawStep<const N: usize> {
    y_new: [f64; N],
    /// Σ b_i k_i (the increment per unit step).
    bk: [f64; N],
    k: [[f64; N]; 12],
}

/// The twelve stages of a step of signed size `h` from (t, y) with f(t, y) = `k1`.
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
    let mut k = [[0.0; N]; 12];
    k[0] = *k1;
    let mut ys = [0.0; N];
    for i in 0..N {
        ys[i] = y[i] + h * A21 * k[0][i];
    }
    eval(rhs, t + C2 * h, &ys, &mut k[1], stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
    }
    eval(rhs, t + C3 * h, &ys, &mut k[2], stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A41 * k[0][i] + A43 * k[2][i]);
    }
    eval(rhs, t + C4 * h, &ys, &mut k[3], stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A51 * k[0][i] + A53 * k[2][i] + A54 * k[3][i]);
    }
    eval(rhs, t + C5 * h, &ys, &mut k[4], stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A61 * k[0][i] + A64 * k[3][i] + A65 * k[4][i]);
    }
    eval(rhs, t + C6 * h, &ys, &mut k[5], stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A71 * k[0][i] + A74 * k[3][i] + A75 * k[4][i] + A76 * k[5][i]);
    }
    eval(rhs, t + C7 * h, &ys, &mut k[6], stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A81 * k[0][i] + A84 * k[3][i] + A85 * k[4][i] + A86 * k[5][i] + A87 * k[6][i]);
    }
    eval(rhs, t + C8 * h, &ys, &mut k[7], stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A91 * k[0][i]
                + A94 * k[3][i]
                + A95 * k[4][i]
                + A96 * k[5][i]
                + A97 * k[6][i]
                + A98 * k[7][i]);
    }
    eval(rhs, t + C9 * h, &ys, &mut k[8], stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A101 * k[0][i]
                + A104 * k[3][i]
                + A105 * k[4][i]
                + A106 * k[5][i]
                + A107 * k[6][i]
                + A108 * k[7][i]
                + A109 * k[8][i]);
    }
    eval(rhs, t + C10 * h, &ys, &mut k[9], stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A111 * k[0][i]
                + A114 * k[3][i]
                + A115 * k[4][i]
                + A116 * k[5][i]
                + A117 * k[6][i]
                + A118 * k[7][i]
                + A119 * k[8][i]
                + A1110 * k[9][i]);
    }
    eval(rhs, t + C11 * h, &ys, &mut k[10], stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A121 * k[0][i]
                + A124 * k[3][i]
                + A125 * k[4][i]
                + A126 * k[5][i]
                + A127 * k[6][i]
                + A128 * k[7][i]
                + A129 * k[8][i]
                + A1210 * k[9][i]
                + A1211 * k[10][i]);
    }
    eval(rhs, t + h, &ys, &mut k[11], stats)?;
    let mut bk = [0.0; N];
    let mut y_new = [0.0; N];
    for i in 0..N {
        bk[i] = B1 * k[0][i]
            + B6 * k[5][i]
            + B7 * k[6][i]
            + B8 * k[7][i]
            + B9 * k[8][i]
            + B10 * k[9][i]
            + B11 * k[10][i]
            + B12 * k[11][i];
        y_new[i] = y[i] + h * bk[i];
    }
    Ok(RawStep { y_new, bk, k })
}

/// Component i of the 5th-order error estimate per unit step.
#[inline]
fn err5_component<const N: usize>(k: &[[f64; N]; 12], i: usize) -> f64 {
    ER1 * k[0][i]
        + ER6 * k[5][i]
        + ER7 * k[6][i]
        + ER8 * k[7][i]
        + ER9 * k[8][i]
        + ER10 * k[9][i]
        + ER11 * k[10][i]
        + ER12 * k[11][i]
}

/// Component i of the 3rd-order error estimate per unit step.
#[inline]
fn err3_component<const N: usize>(raw: &RawStep<N>, i: usize) -> f64 {
    raw.bk[i] - BHH1 * raw.k[0][i] - BHH2 * raw.k[8][i] - BHH3 * raw.k[11][i]
}

/// The combined error norm of `dop853.f` (see the module header).
fn error_norm<const N: usize>(y: &[f64; N], raw: &RawStep<N>, h: f64, rtol: f64, atol: f64) -> f64 {
    if N == 0 {
        return 0.0;
    }
    let mut s5 = 0.0;
    let mut s3 = 0.0;
    for (i, (yi, yn)) in y.iter().zip(&raw.y_new).enumerate() {
        let sk = atol + rtol * yi.abs().max(yn.abs());
        let e3 = err3_component(raw, i) / sk;
        let e5 = err5_component(&raw.k, i) / sk;
        s3 += e3 * e3;
        s5 += e5 * e5;
    }
    let mut deno = s5 + 0.01 * s3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    h.abs() * s5 * (1.0 / (N as f64 * deno)).sqrt()
}

/// Computes the dense output of an accepted step: the three extra stages (evaluated at
/// t + c h for c = 0.1, 0.2, 7/9) and the `contd8` coefficients. `k13` = f(t + h, y_new).
#[allow(clippy::too_many_arguments)]
fn dense_output<const N: usize, F>(
    rhs: &mut F,
    t: f64,
    h: f64,
    y: &[f64; N],
    raw: &RawStep<N>,
    k13: &[f64; N],
    stats: &mut Stats,
) -> Result<DenseOutput<N>, StageFailure<N>>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let k = &raw.k;
    let mut ys = [0.0; N];
    let mut k14 = [0.0; N];
    let mut k15 = [0.0; N];
    let mut k16 = [0.0; N];
    for i in 0..N {
        ys[i] = y[i]
            + h * (A141 * k[0][i]
                + A147 * k[6][i]
                + A148 * k[7][i]
                + A149 * k[8][i]
                + A1410 * k[9][i]
                + A1411 * k[10][i]
                + A1412 * k[11][i]
                + A1413 * k13[i]);
    }
    eval(rhs, t + C14 * h, &ys, &mut k14, stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A151 * k[0][i]
                + A156 * k[5][i]
                + A157 * k[6][i]
                + A158 * k[7][i]
                + A1511 * k[10][i]
                + A1512 * k[11][i]
                + A1513 * k13[i]
                + A1514 * k14[i]);
    }
    eval(rhs, t + C15 * h, &ys, &mut k15, stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A161 * k[0][i]
                + A166 * k[5][i]
                + A167 * k[6][i]
                + A168 * k[7][i]
                + A169 * k[8][i]
                + A1613 * k13[i]
                + A1614 * k14[i]
                + A1615 * k15[i]);
    }
    eval(rhs, t + C16 * h, &ys, &mut k16, stats)?;
    let mut r = [[0.0; N]; 8];
    for i in 0..N {
        let ydiff = raw.y_new[i] - y[i];
        let bspl = h * k[0][i] - ydiff;
        r[0][i] = y[i];
        r[1][i] = ydiff;
        r[2][i] = bspl;
        r[3][i] = ydiff - h * k13[i] - bspl;
        let stages = [
            k[0][i], k[5][i], k[6][i], k[7][i], k[8][i], k[9][i], k[10][i], k[11][i], k13[i],
            k14[i], k15[i], k16[i],
        ];
        for (j, d) in D.iter().enumerate() {
            let mut s = 0.0;
            for (dj, kj) in d.iter().zip(&stages) {
                s += dj * kj;
            }
            r[4 + j][i] = h * s;
        }
    }
    Ok(DenseOutput { t_old: t, h, r })
}

/// Starting step magnitude (`hinit` of `dop853.f`, see the module header). `dir` is ±1.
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
    let mut sk = [0.0; N];
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..N {
        sk[i] = options.atol + options.rtol * y0[i].abs();
        dnf += (f0[i] / sk[i]).powi(2);
        dny += (y0[i] / sk[i]).powi(2);
    }
    let mut h0: f64 = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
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
    let mut der2 = 0.0;
    for i in 0..N {
        der2 += ((f1[i] - f0[i]) / sk[i]).powi(2);
    }
    let der2 = der2.sqrt() / h0;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    (100.0 * h0).min(h1).min(options.h_max).min(span)
}

/// The dense output of the current step, computed on first use (the three extra stages are
/// wasted on steps nobody interpolates in). Interior mutability because the event and
/// output machinery takes the interpolant as a `Fn`.
struct LazyDense<'s, const N: usize, F> {
    rhs: &'s RefCell<&'s mut F>,
    t: f64,
    h: f64,
    y: &'s [f64; N],
    raw: &'s RawStep<N>,
    k13: &'s [f64; N],
    cell: OnceCell<DenseOutput<N>>,
    evaluations: Cell<usize>,
    failure: Cell<Option<(f64, [f64; N])>>,
}

impl<const N: usize, F> LazyDense<'_, N, F>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    fn evaluate(&self, t: f64) -> [f64; N] {
        let dense = self.cell.get_or_init(|| {
            let mut stats = Stats::default();
            let mut rhs = self.rhs.borrow_mut();
            let d = dense_output(
                &mut *rhs, self.t, self.h, self.y, self.raw, self.k13, &mut stats,
            );
            self.evaluations.set(stats.rhs_evaluations);
            match d {
                Ok(d) => d,
                Err(fail) => {
                    self.failure.set(Some((fail.t, fail.y)));
                    // Not finite: any state interpolated from it is NaN, and the integration
                    // ends with the failure below.
                    DenseOutput {
                        t_old: self.t,
                        h: self.h,
                        r: [[f64::NAN; N]; 8],
                    }
                }
            }
        });
        dense.evaluate(t)
    }
}

/// Integrates dy/dt = f(t, y) from `t0` to `t_end` with DOP853, stopping early at the first
/// [`super::EventAction::Stop`] event.
///
/// Arguments, events, output, errors, statistics and the no-allocation guarantee are those of
/// [`super::dopri5::integrate`]; only the method differs (see the module header).
/// [`Options::method`] is ignored here ([`super::integrate`] dispatches on it).
///
/// ```
/// use sarasim::ode::{Options, Output, dop853};
/// // Harmonic oscillator over one period.
/// let sol = dop853::integrate(|_t, y: &[f64; 2], dy: &mut [f64; 2]| { dy[0] = y[1]; dy[1] = -y[0]; },
///     0.0, [1.0, 0.0], 2.0 * std::f64::consts::PI, sarasim::ode::no_events(), &Options::default(), Output::None,
///     |_, _| {}).unwrap();
/// assert!((sol.y[0] - 1.0).abs() < 1e-8 && sol.y[1].abs() < 1e-8);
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

    let mut h = match options.h_initial {
        Some(h) => h.abs().min(options.h_max).min(span),
        None => initial_step(&mut rhs, t0, &y0, &k1, dir, span, options, &mut stats),
    };
    let mut t = t0;
    let mut y = y0;
    // err_old^(-β) of the last accepted step (err_old floored at 1e-4; 1e-4 at the start).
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
        let t_new = if last { t_end } else { t + hs };
        // The twelve stages, the error test and (if it passes) the FSAL evaluation.
        let mut k13 = [0.0; N];
        let attempt = raw_step(&mut rhs, t, &y, &k1, hs, &mut stats).map(|raw| {
            let err = error_norm(&y, &raw, hs, options.rtol, options.atol);
            (raw, err)
        });
        let attempt = match attempt {
            Ok((raw, err)) if err <= 1.0 => {
                eval(&mut rhs, t_new, &raw.y_new, &mut k13, &mut stats).map(|()| (raw, err))
            }
            other => other,
        };
        let (raw, err) = match attempt {
            Ok((raw, err)) if err.is_finite() => (raw, err),
            other => {
                // Non-finite derivative or error estimate: retry with a much smaller step.
                if let Err(fail) = other {
                    if too_small(NON_FINITE_SHRINK * h_step, t, options.h_min) {
                        return Err(OdeError::NonFiniteDerivative {
                            t: fail.t,
                            state: fail.y.to_vec(),
                        });
                    }
                }
                stats.rejected_steps += 1;
                rejected_last = true;
                h = NON_FINITE_SHRINK * h_step;
                continue;
            }
        };
        let ln_err = err.ln();
        let fac11 = (EXPO1 * ln_err).exp(); // err^expo1
        if err <= 1.0 {
            let fac = (fac11 * err_old_pow_beta / SAFETY).clamp(1.0 / FAC2, 1.0 / FAC1);
            err_old_pow_beta = (-BETA * ln_err.max(1e-4f64.ln())).exp();
            let mut h_new = (h_step / fac).min(options.h_max);
            if rejected_last {
                h_new = h_new.min(h_step);
            }
            rejected_last = false;
            stats.accepted_steps += 1;

            let y_new = raw.y_new;
            let rhs_cell = RefCell::new(&mut rhs);
            let lazy = LazyDense {
                rhs: &rhs_cell,
                t,
                h: hs,
                y: &y,
                raw: &raw,
                k13: &k13,
                cell: OnceCell::new(),
                evaluations: Cell::new(0),
                failure: Cell::new(None),
            };
            let stop = tracker.after_step(t, t_new, hs, &y_new, Some(&k13), |tq| lazy.evaluate(tq));
            stats.rhs_evaluations += lazy.evaluations.get();
            if let Some((tf, yf)) = lazy.failure.get() {
                return Err(OdeError::NonFiniteDerivative {
                    t: tf,
                    state: yf.to_vec(),
                });
            }
            if let Some(stop) = stop? {
                return Ok(tracker.stopped(stop, stats));
            }
            t = t_new;
            y = y_new;
            k1 = k13;
            if last {
                return Ok(tracker.ended(t, y, stats));
            }
            h = h_new;
        } else {
            stats.rejected_steps += 1;
            rejected_last = true;
            h = h_step / (1.0 / FAC1).min(fac11 / SAFETY);
        }
    }
}

fn failure<const N: usize>(f: StageFailure<N>) -> OdeError {
    OdeError::NonFiniteDerivative {
        t: f.t,
        state: f.y.to_vec(),
    }
}

/// Takes one DOP853 step of signed size `h` from (t, y) without error control: the
/// 8th-order solution, the two error estimates and the dense output (16 evaluations). For
/// tests and studies.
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
    eval(&mut rhs, t, &y, &mut k1, &mut stats).map_err(failure)?;
    let raw = raw_step(&mut rhs, t, &y, &k1, h, &mut stats).map_err(failure)?;
    let mut k13 = [0.0; N];
    eval(&mut rhs, t + h, &raw.y_new, &mut k13, &mut stats).map_err(failure)?;
    let dense = dense_output(&mut rhs, t, h, &y, &raw, &k13, &mut stats).map_err(failure)?;
    let mut e5 = [0.0; N];
    let mut e3 = [0.0; N];
    for i in 0..N {
        e5[i] = h * err5_component(&raw.k, i);
        e3[i] = h * err3_component(&raw, i);
    }
    Ok(StepResult {
        y: raw.y_new,
        error_estimate_5: e5,
        error_estimate_3: e3,
        dense,
    })
}

/// Integrates with `n_steps` equal DOP853 steps and no error control or events: for measuring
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
    eval(&mut rhs, t0, &y0, &mut k1, &mut stats).map_err(failure)?;
    for step in 1..=n_steps {
        let raw = raw_step(&mut rhs, t, &y, &k1, h, &mut stats).map_err(failure)?;
        t = if step == n_steps {
            t_end
        } else {
            t0 + step as f64 * h
        };
        y = raw.y_new;
        eval(&mut rhs, t, &y, &mut k1, &mut stats).map_err(failure)?;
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

#[cfg(test)]
mod tests;
