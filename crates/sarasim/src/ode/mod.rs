//! Ordinary differential equation integrators. Knows no physics.
//!
//! - [`integrate`]: the adaptive integrator selected by [`Options::method`]:
//!   - [`Method::Dopri5`] (default): Dormand-Prince 5(4) (Dormand & Prince 1980) with adaptive
//!     steps (Hairer's error norm, PI controller with β = 0.04, safety 0.9, step ratio in
//!     [0.2, 10], Hairer's starting-step heuristic), Hairer's 4th-order continuous extension
//!     as dense output, and event location (module [`dopri5`]).
//!   - [`Method::Dop853`]: Dormand-Prince 8(5,3) as in Hairer's `dop853.f` (12 stages, FSAL,
//!     combined 5th/3rd-order error estimator, step ratio in [1/6, 3]), with its 7th-order
//!     dense output (3 extra stages, computed only for steps that need it) (module
//!     [`dop853`]).
//!
//!   References: Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I* (2nd
//!   ed., 1993), §II.4-II.6 and §II.10.
//! - [`rk4::integrate_fixed`]: classical fixed-step RK4 with the same events, for convergence
//!   studies; [`dopri5::integrate_fixed_steps`] and [`dopri5::single_step`] for the same with
//!   DOPRI5.
//!
//! States are fixed-size arrays `[f64; N]`; no heap allocation happens per step (recorded
//! events and errors are the only allocations; more than 16 event functions cost one
//! allocation at the start).
//!
//! The right-hand side is a closure `FnMut(t, &y, &mut dydt)`. Events are functions g(t, y)
//! whose sign changes mark something that happened (ground impact, a spring losing contact).
//! After each accepted step every g is evaluated at the step end; a sign change that passes
//! the direction filter is located with Brent's method on the dense output to
//! [`Options::event_tolerance_s`]. Roots are handled in time order: `Record` events are
//! stored and integration continues from the step end, the earliest `Stop` event ends the
//! solution exactly at its root. A g that is exactly zero at t0 does not fire at t0.
//!
//! Times are in seconds by convention only: the integrator knows no units.

pub mod dop853;
pub mod dopri5;
mod driver;

pub(crate) use driver::{brent, sign};
pub mod rk4;

/// Which adaptive Runge-Kutta method [`integrate`] uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// Dormand-Prince 5(4), 6 evaluations per step, 4th-order dense output ([`dopri5`]).
    #[default]
    Dopri5,
    /// Dormand-Prince 8(5,3), 12 evaluations per step plus 3 for the 7th-order dense output
    /// of steps that need it ([`dop853`]). Cheaper than DOPRI5 at tight tolerances on smooth
    /// problems.
    Dop853,
}

/// Integrates dy/dt = f(t, y) from `t0` to `t_end` with the method of
/// [`Options::method`]: [`dopri5::integrate`] or [`dop853::integrate`] (same arguments, same
/// semantics of events, output, errors and statistics; see [`dopri5::integrate`]).
///
/// ```
/// use sarasim::ode::{self, Direction, Event, EventAction, Method, Options, Output, Termination};
/// // Falling body: y = [height, vertical speed]; stop at the ground, with either method.
/// let g = 9.80665;
/// let ground = |_t: f64, y: &[f64; 2]| y[0];
/// let events = [Event { name: "ground", function: &ground, direction: Direction::Falling,
///                       action: EventAction::Stop }];
/// for method in [Method::Dopri5, Method::Dop853] {
///     let options = Options { method, ..Options::default() };
///     let sol = ode::integrate(|_t, y: &[f64; 2], dy: &mut [f64; 2]| { dy[0] = y[1]; dy[1] = -g; },
///         0.0, [100.0, 0.0], 60.0, &events, &options, Output::None, |_, _| {}).unwrap();
///     assert!(matches!(sol.termination, Termination::Event { name: "ground", .. }));
///     assert!((sol.t - (2.0 * 100.0 / g).sqrt()).abs() < 1e-9);
/// }
/// ```
#[allow(clippy::too_many_arguments)]
#[inline]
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
    match options.method {
        Method::Dopri5 => dopri5::integrate(rhs, t0, y0, t_end, events, options, output, observer),
        Method::Dop853 => dop853::integrate(rhs, t0, y0, t_end, events, options, output, observer),
    }
}

/// [`integrate`] with an [`Observer`] instead of a closure: the observer also sees every
/// accepted step with its dense output ([`Observer::step`]), for quantities that must not
/// depend on the output grid (extrema located inside a step, integrals over the steps).
///
/// ```
/// use sarasim::ode::{self, Observer, Options, Output, Step};
/// // The largest x of the oscillator x'' = −x over [0, 5]: located inside a step.
/// struct Max(f64);
/// impl Observer<2> for Max {
///     const STEPS: bool = true;
///     fn sample(&mut self, _t: f64, _y: &[f64; 2]) {}
///     fn step(&mut self, s: &Step<'_, 2>) {
///         for k in 0..=16 {
///             let t = s.t_old + (s.t_new - s.t_old) * k as f64 / 16.0;
///             self.0 = self.0.max(s.at(t)[0]);
///         }
///     }
/// }
/// let mut max = Max(f64::NEG_INFINITY);
/// let options = Options { rtol: 1e-10, atol: 1e-10, ..Options::default() };
/// ode::integrate_observed(|_t, y: &[f64; 2], dy: &mut [f64; 2]| { dy[0] = y[1]; dy[1] = -y[0]; },
///     0.0, [0.0, 1.0], 5.0, ode::no_events(), &options, Output::None, &mut max).unwrap();
/// assert!((max.0 - 1.0).abs() < 1e-6); // sin t peaks at t = π/2, between step ends
/// ```
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn integrate_observed<const N: usize, F, O, Id: EventId>(
    rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    events: &[Event<'_, N, Id>],
    options: &Options,
    output: Output,
    observer: &mut O,
) -> Result<Solution<N, Id>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
    O: Observer<N>,
{
    match options.method {
        Method::Dopri5 => dopri5::run(rhs, t0, y0, t_end, events, options, output, observer),
        Method::Dop853 => dop853::run(rhs, t0, y0, t_end, events, options, output, observer),
    }
}

/// The dense output of one step, rebuilt by [`retake_step`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dense<const N: usize> {
    /// A DOPRI5 step's 4th-order continuous extension.
    Dopri5(dopri5::DenseOutput<N>),
    /// A DOP853 step's 7th-order continuous extension.
    Dop853(dop853::DenseOutput<N>),
}

impl<const N: usize> Dense<N> {
    /// The interpolated state at `t` (meant for t inside the step).
    #[inline]
    pub fn evaluate(&self, t: f64) -> [f64; N] {
        match self {
            Dense::Dopri5(d) => d.evaluate(t),
            Dense::Dop853(d) => d.evaluate(t),
        }
    }
}

/// Takes again, with `method`, the step of signed size `h` ([`Step::h`]) from the state `y`
/// at `t` ([`Step::t_old`]) and returns its dense output: bit for bit the interpolant
/// [`Step::at`] evaluated, for the same deterministic right-hand side, whenever the
/// integration's first stage there was f(t, y) (always inside one integration: the FSAL
/// stage of the step before is evaluated at exactly (t, y)). For locating, after an
/// integration, a crossing that an [`Observer`] only bracketed, instead of locating every one.
/// Costs one step's evaluations (DOPRI5: 7, DOP853: 16).
pub fn retake_step<const N: usize, F>(
    rhs: F,
    t: f64,
    y: [f64; N],
    h: f64,
    method: Method,
) -> Result<Dense<N>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    Ok(match method {
        Method::Dopri5 => Dense::Dopri5(dopri5::single_step(rhs, t, y, h)?.dense),
        Method::Dop853 => Dense::Dop853(dop853::single_step(rhs, t, y, h)?.dense),
    })
}

/// What an integration reports to, besides its [`Solution`].
///
/// - [`Observer::sample`] at the output instants of [`Output`] (with the de-duplication
///   described there), exactly where a closure observer of [`integrate`] would be called.
/// - [`Observer::step`] after every accepted step (whatever the [`Output`]), with the step's
///   span and dense output, before the step's output samples and events are reported (so a
///   sample inside the step can use both of its ends). A step that a `Stop` event ends is
///   reported up to the event's root. Called only when [`Observer::STEPS`] is true.
pub trait Observer<const N: usize> {
    /// Whether [`Observer::step`] is to be called (and so the dense output formed even
    /// without events or an output interval). An observer that implements `step` sets it.
    const STEPS: bool = false;
    /// An output sample.
    fn sample(&mut self, t: f64, y: &[f64; N]);
    /// An accepted step (default: ignored).
    fn step(&mut self, step: &Step<'_, N>) {
        let _ = step;
    }
}

/// The observer of [`integrate`]: a closure called at the output samples.
pub(crate) struct Sampler<F>(pub(crate) F);

impl<const N: usize, F: FnMut(f64, &[f64; N])> Observer<N> for Sampler<F> {
    #[inline]
    fn sample(&mut self, t: f64, y: &[f64; N]) {
        (self.0)(t, y)
    }
}

impl<const N: usize, O: Observer<N> + ?Sized> Observer<N> for &mut O {
    const STEPS: bool = O::STEPS;
    #[inline]
    fn sample(&mut self, t: f64, y: &[f64; N]) {
        (**self).sample(t, y)
    }
    #[inline]
    fn step(&mut self, step: &Step<'_, N>) {
        (**self).step(step)
    }
}

/// One accepted step as [`Observer::step`] sees it.
pub struct Step<'a, const N: usize> {
    /// Start of the step, s.
    pub t_old: f64,
    /// End of the step (the root of a `Stop` event that ended it), s.
    pub t_new: f64,
    /// The signed step size taken, s: `t_old + h` is the step's end before any `Stop` root cut
    /// it (as the integrator rounded it, `t_new − t_old` need not equal `h` to the last bit).
    /// With the state at `t_old`, [`retake_step`] rebuilds the step's dense output.
    pub h: f64,
    /// State at `t_new`.
    pub y_new: &'a [f64; N],
    /// dy/dt at (`t_new`, `y_new`) when the method evaluated it there (DOPRI5 and DOP853: the
    /// FSAL stage; RK4: the next step's first stage); `None` for a step cut by a `Stop` root
    /// and for RK4's last step when nothing needed it.
    pub f_new: Option<&'a [f64; N]>,
    pub(crate) interp: &'a dyn Fn(f64) -> [f64; N],
}

impl<const N: usize> Step<'_, N> {
    /// The state at `t` in [`Step::t_old`, `Step::t_new`] from the step's dense output
    /// (DOPRI5: 4th order, DOP853: 7th order; the latter costs three right-hand-side
    /// evaluations the first time a step is interpolated).
    #[inline]
    pub fn at(&self, t: f64) -> [f64; N] {
        (self.interp)(t)
    }
}

/// Step-size control settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Relative tolerance (per component, scaled by max(|y_old|, |y_new|)).
    pub rtol: f64,
    /// Absolute tolerance (per component).
    pub atol: f64,
    /// Initial step, s; `None` picks it with the Hairer-Wanner heuristic.
    pub h_initial: Option<f64>,
    /// Largest step allowed, s (`f64::INFINITY` for none).
    pub h_max: f64,
    /// Smallest step allowed before the integration fails with
    /// [`OdeError::StepSizeUnderflow`], s.
    pub h_min: f64,
    /// Most steps (accepted + rejected) before failing with [`OdeError::TooManySteps`].
    pub max_steps: usize,
    /// Most right-hand-side evaluations before failing with
    /// [`OdeError::WorkBudgetExhausted`]: a bound on the work of one integration that does not
    /// depend on the machine's speed. A phase that integrates in several pieces passes each
    /// piece what its earlier pieces left ([`Options::with_evaluations_used`]), so the bound
    /// holds for the phase as a whole.
    pub max_rhs_evaluations: usize,
    /// A phase that takes more right-hand-side evaluations than this still finishes, with a
    /// warning naming its work and the usual causes ([`crate::mission::run_phase`]); the
    /// integrator itself does not read it.
    pub warn_rhs_evaluations: usize,
    /// Tolerance on event times, s.
    pub event_tolerance_s: f64,
    /// The Runge-Kutta method used by [`integrate`].
    pub method: Method,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: 1e-9,
            h_initial: None,
            h_max: f64::INFINITY,
            h_min: 1e-12,
            max_steps: 1_000_000,
            max_rhs_evaluations: DEFAULT_MAX_RHS_EVALUATIONS,
            warn_rhs_evaluations: DEFAULT_WARN_RHS_EVALUATIONS,
            event_tolerance_s: 1e-10,
            method: Method::Dopri5,
        }
    }
}

/// Default work budget of one phase, right-hand-side evaluations ([`Options::max_rhs_evaluations`]):
/// about 400 times what the bundled scenarios' busiest phase needs (stabilisation, ≈ 10⁴), a
/// few seconds of work on one core.
pub const DEFAULT_MAX_RHS_EVALUATIONS: usize = 5_000_000;

/// Default work above which a phase warns ([`Options::warn_rhs_evaluations`]): five times
/// the bundled scenarios' busiest phase (stabilisation, ≈ 8 300 evaluations, a few
/// milliseconds), so a campaign learns early that each of its runs is that much dearer.
pub const DEFAULT_WARN_RHS_EVALUATIONS: usize = 50_000;

impl Options {
    /// These options with `used` evaluations taken from the work budget (for the next piece
    /// of an integration done in pieces; none left fails at its first step).
    pub fn with_evaluations_used(mut self, used: usize) -> Self {
        self.max_rhs_evaluations = self.max_rhs_evaluations.saturating_sub(used);
        self
    }
}

/// Which sign changes of an event function count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From negative to positive.
    Rising,
    /// From positive to negative.
    Falling,
    /// Either way.
    Both,
}

/// What happens when an event fires.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventAction {
    /// Stop the integration at the event (the solution ends there).
    Stop,
    /// Record the event (time and state) and carry on.
    Record,
}

/// What identifies an event: the value a caller matches on when it fires (an enum of the
/// caller's events, or a plain name), with a name for messages.
pub trait EventId: Copy + PartialEq + core::fmt::Debug {
    /// The event's name in messages (snake_case).
    fn name(self) -> &'static str;
}

impl EventId for &'static str {
    fn name(self) -> &'static str {
        self
    }
}

/// No events, for an integration without any (the event id type of the empty slice is a
/// plain name).
pub const fn no_events<const N: usize>() -> &'static [Event<'static, N>] {
    &[]
}

/// An event function g(t, y) with its direction filter and action; `Id` identifies it when
/// it fires.
pub struct Event<'a, const N: usize, Id = &'static str> {
    /// Identity reported back when the event fires.
    pub name: Id,
    /// The event function; a root of it is the event.
    pub function: &'a dyn Fn(f64, &[f64; N]) -> f64,
    /// Which crossings count.
    pub direction: Direction,
    /// Stop or record.
    pub action: EventAction,
}

impl<'a, const N: usize, Id: EventId> Event<'a, N, Id> {
    /// An event that stops the integration at its first root in `direction`.
    pub fn stop(
        name: Id,
        function: &'a dyn Fn(f64, &[f64; N]) -> f64,
        direction: Direction,
    ) -> Self {
        Self {
            name,
            function,
            direction,
            action: EventAction::Stop,
        }
    }

    /// An event whose roots in `direction` are recorded while the integration goes on.
    pub fn record(
        name: Id,
        function: &'a dyn Fn(f64, &[f64; N]) -> f64,
        direction: Direction,
    ) -> Self {
        Self {
            name,
            function,
            direction,
            action: EventAction::Record,
        }
    }
}

/// When the observer is called.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Output {
    /// Never (only the final state is returned).
    None,
    /// At the start, after every accepted step, at every event and at the end.
    EveryStep,
    /// At t0, t0 + dt, t0 + 2 dt, ... (from the dense output), at every event and at the end.
    Interval(f64),
}

impl From<crate::history::HistoryMode> for Output {
    /// The observer calls that give a history's rows in `mode`.
    fn from(mode: crate::history::HistoryMode) -> Self {
        use crate::history::HistoryMode;
        match mode {
            HistoryMode::EveryStep => Self::EveryStep,
            HistoryMode::Interval(dt) => Self::Interval(dt),
            HistoryMode::None => Self::None,
        }
    }
}

/// A fired event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventHit<const N: usize, Id = &'static str> {
    /// Index of the event in the slice passed to the integrator.
    pub index: usize,
    /// Its identity.
    pub name: Id,
    /// Time of the root, s.
    pub t: f64,
    /// State at the root.
    pub y: [f64; N],
}

/// Why the integration ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Termination<Id = &'static str> {
    /// The end time was reached exactly.
    EndTime,
    /// A [`EventAction::Stop`] event fired.
    Event {
        /// Index of the event in the slice passed to the integrator.
        index: usize,
        /// Its identity.
        name: Id,
    },
}

/// Work counters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
}

/// The end of an integration.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution<const N: usize, Id = &'static str> {
    /// Final time, s.
    pub t: f64,
    /// Final state.
    pub y: [f64; N],
    /// Why it ended.
    pub termination: Termination<Id>,
    /// Every event that fired (recorded ones and the stopping one), in time order.
    pub events: Vec<EventHit<N, Id>>,
    /// Work counters.
    pub stats: Stats,
}

/// An integration failure, with the time and state where it happened.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OdeError {
    /// The step size fell below `h_min`.
    #[error("step size underflow (h = {h:e} s) at t = {t} s, state {state:?}")]
    StepSizeUnderflow {
        /// Time, s.
        t: f64,
        /// The step that was too small, s.
        h: f64,
        /// State at `t`.
        state: Vec<f64>,
    },
    /// The right-hand side returned NaN or an infinity.
    #[error("non-finite derivative at t = {t} s, state {state:?}")]
    NonFiniteDerivative {
        /// Time, s.
        t: f64,
        /// State at `t`.
        state: Vec<f64>,
    },
    /// More than `max_steps` steps.
    #[error("more than {steps} steps, stopped at t = {t} s, state {state:?}")]
    TooManySteps {
        /// Time, s.
        t: f64,
        /// The limit.
        steps: usize,
        /// State at `t`.
        state: Vec<f64>,
    },
    /// The work budget [`Options::max_rhs_evaluations`] ran out before `t_end` or a stopping
    /// event.
    #[error(
        "work budget of {budget} right-hand-side evaluations used up at t = {t} s, state {state:?}"
    )]
    WorkBudgetExhausted {
        /// Time reached, s.
        t: f64,
        /// The budget this integration had.
        budget: usize,
        /// State at `t`.
        state: Vec<f64>,
    },
    /// An event function returned NaN or an infinity.
    #[error("event function `{name}` is not finite at t = {t} s, state {state:?}")]
    NonFiniteEvent {
        /// The event's name.
        name: &'static str,
        /// Time, s.
        t: f64,
        /// State at `t`.
        state: Vec<f64>,
    },
    /// The arguments are unusable (non-finite t0 or y0, tolerances ≤ 0, ...).
    #[error("invalid integrator input: {0}")]
    InvalidInput(String),
}

impl OdeError {
    /// The time at which the integration stopped, s; `None` for unusable input.
    pub fn time_s(&self) -> Option<f64> {
        match self {
            OdeError::StepSizeUnderflow { t, .. }
            | OdeError::NonFiniteDerivative { t, .. }
            | OdeError::TooManySteps { t, .. }
            | OdeError::WorkBudgetExhausted { t, .. }
            | OdeError::NonFiniteEvent { t, .. } => Some(*t),
            OdeError::InvalidInput(_) => None,
        }
    }

    /// The state at [`OdeError::time_s`]; `None` for unusable input.
    pub fn state(&self) -> Option<&[f64]> {
        match self {
            OdeError::StepSizeUnderflow { state, .. }
            | OdeError::NonFiniteDerivative { state, .. }
            | OdeError::TooManySteps { state, .. }
            | OdeError::WorkBudgetExhausted { state, .. }
            | OdeError::NonFiniteEvent { state, .. } => Some(state),
            OdeError::InvalidInput(_) => None,
        }
    }
}
