//! The settle watch: the last entry of the angle of attack into the settled band, located
//! inside the steps of a full-model segment.

use crate::ode::{self, sign};
use crate::phase::extremum::{self, RATE_STEP_FRACTION};

/// A falling crossing of g = α² − α_s² bracketed inside one accepted step, to be located later.
#[derive(Clone, Copy, Debug)]
pub(super) struct Crossing<const N: usize> {
    /// The step: its start, start state and signed size ([`ode::Step::h`]), to take it again.
    pub(super) t_old: f64,
    pub(super) y_old: [f64; N],
    pub(super) h: f64,
    /// The bracket [t_lo, t_end] with g(t_lo) ≥ 0 > g(t_end) (or g(t_end) = 0): the step's
    /// start, or the top of an excursion above the band inside the step; the step's end (a
    /// `Stop` root may cut it).
    pub(super) t_lo: f64,
    pub(super) g_lo: f64,
    pub(super) t_end: f64,
    pub(super) y_end: [f64; N],
    pub(super) g_end: f64,
}

/// Largest phase advance ω h of the swing over one step for which the predictor below is
/// trusted, and the one assumed until the segment's first two crossings of α through the
/// swing's centre give the swing's ω = π / half-period. DOPRI5 at rtol 1e-5 takes
/// ω h ≤ 0.92 on the paper's swing under the drag chute; the scenario's DOP853 at 5e-5 takes
/// up to 3.8, which [`TRIG_MAX_PHASE`] covers.
pub(super) const PREDICTOR_MAX_PHASE: f64 = 1.8;

/// Relative margin under the settling angle within which a trusted step is searched for an
/// excursion out of the band. The cubic Hermite predictor of α errs by about (ω h)⁴/384 of the
/// swing's amplitude, 2.7 % at [`PREDICTOR_MAX_PHASE`], plus the rate's forward difference
/// (≈ 1e-6 relative): 5 % covers both.
pub(super) const EXCURSION_MARGIN: f64 = 0.05;

/// Largest phase advance ω h for which the trigonometric predictor
/// ([`extremum::trig_hermite_abs_max`]) is trusted on steps longer than [`PREDICTOR_MAX_PHASE`];
/// longer steps are searched. Its 2×2 system degenerates at 2π (a full period per step).
pub(super) const TRIG_MAX_PHASE: f64 = 4.5;

/// The trigonometric predictor is fitted with ω raised by this fraction. Its error on the
/// paper's swing (DOP853 at 5e-5, ω h up to 3.8, against the maximum on 100 dense samples a
/// step) is −1.4 % to +3.1 % of the peak with the measured ω; a larger ω only makes it
/// over-predict (0 to +6 % at +10 %) while a smaller one under-predicts (−4.8 % at −30 %).
/// The half-period that gives ω is the previous one, and the swing slows as the speed falls.
pub(super) const TRIG_OMEGA_BIAS: f64 = 0.1;

/// Relative margin under the settling angle within which a step that the trigonometric
/// predictor covers is searched: with [`TRIG_OMEGA_BIAS`] it covers a measured ω up to
/// about 25 % above the true one (−3.5 % at a factor 0.85).
pub(super) const TRIG_MARGIN: f64 = 0.05;

/// A settled angle of attack below this (rad) is a symmetric system's 0 left by Newton's
/// iteration ([`DescentDynamics::equilibrium_alpha`] stops at steps of 1e-12 rad).
pub(super) const SWING_CENTER_ZERO_RAD: f64 = 1e-9;

/// Largest time between history rows in the full model with `history = "every_step"`, s: a
/// step longer than this gets rows in between from its dense output (DOP853 steps span up to
/// 1.4 s of the swing under the drag chute, whose period falls to 0.8 s at 135 m/s). These
/// rows are for the history only: the peak loads and the settling time follow the steps.
pub(super) const FILL_SPACING_S: f64 = 0.1;
/// Most rows filled in between the ends of one step (a bound on the work and memory of a
/// step whatever the swing's measured frequency).
pub(super) const MAX_FILL_ROWS: f64 = 10_000.0;

/// Largest phase of the swing between history rows once its ω is measured (π/6: twelve rows
/// a period).
pub(super) const FILL_PHASE: f64 = std::f64::consts::PI / 6.0;

/// Margin on the sampling bound that decides which steps are examined at all. Between two
/// samples of a swing of amplitude A taken ω h apart (ω h ≤ π) the larger |α| is at least
/// A cos(ω h / 2), so a step whose ends are both below α_s cos(ω h / 2) cannot reach α_s. The
/// bound is lowered by 10 % for the change of ω since it was measured and the swing's
/// departure from a sinusoid.
pub(super) const EXAMINE_MARGIN: f64 = 0.1;

/// Abscissa tolerance of the excursion search, as a fraction of the step. An excursion of
/// δ rad above α_s lasts ≈ 2 √(2 δ / |α̈|): 1.6 ms for δ = 1e-7 rad on the paper's swing,
/// against a tolerance of about 1 µs.
pub(super) const SEARCH_TOL_FRACTION: f64 = 1e-6;

/// The observer of a full-model segment: the history samples, and the falling crossings of
/// |α| = α_s (entering the settled band) for the settling time, which needs only the last one.
///
/// - At step ends the crossings are bracketed with the sign rules of the integrator's events
///   (`ode` driver: the last non-zero sign; an exact zero counts as reaching the other side).
/// - A step whose ends are both inside the band may still leave it and come back in between,
///   unseen at its ends (a swing whose amplitude is just above α_s, long steps). A step is
///   examined when |α| at an end reaches α_s cos(ω h / 2) less [`EXAMINE_MARGIN`] (ω from the
///   last half-period of α about the swing's centre; [`PREDICTOR_MAX_PHASE`] assumed for ω h
///   until the segment's first two crossings of it). An examined step up to that phase gets a
///   cubic Hermite predictor of α (values and rates at the ends; α̇ by a forward difference
///   along the step-end derivatives, computed only then), which flags whether |α| may come
///   within [`EXCURSION_MARGIN`] of α_s; a step from there up to [`TRIG_MAX_PHASE`] gets the
///   trigonometric predictor ([`extremum::trig_hermite_abs_max`], ω raised by
///   [`TRIG_OMEGA_BIAS`], margin [`TRIG_MARGIN`]); a longer one, or one without a derivative
///   at an end (the segment's start, a step cut by a `Stop` root), is flagged. A flagged
///   step's maximum of g is searched on the dense output, and one above 0 brackets a crossing
///   from there to the step's end.
/// - With an every-step history it also fills rows in between step ends from the dense
///   output ([`FILL_SPACING_S`], [`FILL_PHASE`]), for the history only.
/// - The last crossing is located after the segment ([`Self::locate_last`]) by the driver's
///   Brent search on the step taken again ([`ode::retake_step`], the same interpolant): for a
///   crossing seen at step ends, the root an `EventAction::Record` event would give (bit for
///   bit, except in a step cut by a `Stop` root, where the bracket ends at that root: the
///   same root to the event tolerance), without a root search at every half-swing.
pub(super) struct SettleWatch<S, A, const N: usize> {
    pub(super) sample: S,
    /// α at a state, and α_s² and α_s.
    pub(super) alpha: A,
    pub(super) settle2: f64,
    pub(super) settle: f64,
    /// At the last step end: α, the state derivative (none at the segment start and after a
    /// step the integrator gave none for), g, the last non-zero sign of g, the state and the
    /// step size that led there.
    pub(super) alpha_prev: f64,
    pub(super) f_prev: Option<[f64; N]>,
    pub(super) h_prev: f64,
    /// α̇ at the last step end if it was computed (for the next step), and the one the
    /// current step computes at its end.
    pub(super) rate_prev: Option<f64>,
    pub(super) rate_next: Option<f64>,
    pub(super) g_prev: f64,
    pub(super) sign_prev: i8,
    pub(super) y_prev: [f64; N],
    pub(super) last: Option<Crossing<N>>,
    /// The last crossing of α through [`Self::center`] (linear between step ends) and the
    /// swing's angular frequency π / (time between the last two), rad/s.
    pub(super) zero_prev: Option<f64>,
    pub(super) omega: Option<f64>,
    /// Fill the history in between step ends ([`FILL_SPACING_S`], [`FILL_PHASE`]).
    pub(super) fill_rows: bool,
    /// The swing's centre, rad: the settled angle of attack of the segment's configuration
    /// (0 for a symmetric system). ω is measured from the crossings of α through it, so a
    /// trimmed swing that never crosses zero has its ω too.
    pub(super) center: f64,
}

impl<S, A, const N: usize> SettleWatch<S, A, N>
where
    A: Fn(&[f64; N]) -> f64,
{
    pub(super) fn new(
        sample: S,
        alpha: A,
        settle: f64,
        y0: &[f64; N],
        fill_rows: bool,
        center: f64,
    ) -> Self {
        let a0 = alpha(y0);
        let settle2 = settle * settle;
        let g0 = a0 * a0 - settle2;
        Self {
            sample,
            alpha,
            settle2,
            settle,
            alpha_prev: a0,
            f_prev: None,
            h_prev: 0.0,
            rate_prev: None,
            rate_next: None,
            g_prev: g0,
            sign_prev: sign(g0),
            y_prev: *y0,
            last: None,
            zero_prev: None,
            omega: None,
            fill_rows,
            center,
        }
    }

    pub(super) fn g(&self, y: &[f64; N]) -> f64 {
        let a = (self.alpha)(y);
        a * a - self.settle2
    }

    /// The time of the segment's last crossing, located on the dense output of its step
    /// (taken again with `method` and `rhs`) by the integrator's Brent search to `tol`.
    pub(super) fn locate_last<F>(
        &self,
        rhs: F,
        method: ode::Method,
        tol: f64,
    ) -> Result<Option<f64>, ode::OdeError>
    where
        F: FnMut(f64, &[f64; N], &mut [f64; N]),
    {
        let Some(c) = self.last else {
            return Ok(None);
        };
        if sign(c.g_end) == 0 {
            return Ok(Some(c.t_end));
        }
        if c.g_lo == 0.0 {
            return Ok(Some(c.t_lo));
        }
        let dense = ode::retake_step(rhs, c.t_old, c.y_old, c.h, method)?;
        let at = |t: f64| {
            if t.to_bits() == c.t_end.to_bits() {
                c.y_end
            } else {
                dense.evaluate(t)
            }
        };
        Ok(Some(ode::brent(
            |t| self.g(&at(t)),
            c.t_lo,
            c.t_end,
            c.g_lo,
            c.g_end,
            tol,
        )))
    }

    /// dα/dt at `y` (where α = `a`) by a forward difference along dy/dt = `f`, with a step
    /// of [`RATE_STEP_FRACTION`] × `h`.
    pub(super) fn rate(&self, y: &[f64; N], a: f64, f: &[f64; N], h: f64) -> f64 {
        let eps = RATE_STEP_FRACTION * h.abs();
        let mut yp = *y;
        for (yi, fi) in yp.iter_mut().zip(f) {
            *yi += eps * fi;
        }
        ((self.alpha)(&yp) - a) / eps
    }

    /// Whether |α| may come within the margin of α_s inside `step` (ends both inside the
    /// band, α = `a1` at its end), and where the predicted extreme is (offset from the step
    /// start).
    pub(super) fn may_leave(&mut self, step: &ode::Step<'_, N>, a1: f64, dt: f64) -> (bool, f64) {
        let a0 = self.alpha_prev;
        let phase = self.omega.map_or(PREDICTOR_MAX_PHASE, |w| w * dt);
        let reach = (0.5 * phase.min(std::f64::consts::PI)).cos() * (1.0 - EXAMINE_MARGIN);
        if a0.abs().max(a1.abs()) < reach * self.settle {
            return (false, 0.0);
        }
        if phase > TRIG_MAX_PHASE {
            return (true, 0.5 * dt);
        }
        let (Some(f0), Some(f1)) = (self.f_prev.as_ref(), step.f_new) else {
            return (true, 0.5 * dt);
        };
        let r0 = match self.rate_prev {
            Some(r) => r,
            None => self.rate(&self.y_prev, a0, f0, self.h_prev),
        };
        let r1 = self.rate(step.y_new, a1, f1, step.h);
        self.rate_next = Some(r1);
        let ((peak, at), margin) = match self.omega {
            Some(w) if phase > PREDICTOR_MAX_PHASE => {
                let w = w * (1.0 + TRIG_OMEGA_BIAS);
                (
                    extremum::trig_hermite_abs_max(a0, r0, a1, r1, dt, w),
                    TRIG_MARGIN,
                )
            }
            _ => {
                let up = extremum::hermite_max(a0, r0, a1, r1, dt);
                let down = extremum::hermite_max(-a0, -r0, -a1, -r1, dt);
                (if up.0 >= down.0 { up } else { down }, EXCURSION_MARGIN)
            }
        };
        (peak > self.settle * (1.0 - margin), at)
    }
}

impl<S, A, const N: usize> ode::Observer<N> for SettleWatch<S, A, N>
where
    S: FnMut(f64, &[f64; N], bool),
    A: Fn(&[f64; N]) -> f64,
{
    const STEPS: bool = true;

    #[inline]
    fn sample(&mut self, t: f64, y: &[f64; N]) {
        (self.sample)(t, y, false)
    }

    fn step(&mut self, step: &ode::Step<'_, N>) {
        let a = (self.alpha)(step.y_new);
        let g = a * a - self.settle2;
        let s_new = sign(g);
        let sp = self.sign_prev;
        let y_old = self.y_prev;
        let crossing = |t_lo: f64, g_lo: f64| Crossing {
            t_old: step.t_old,
            y_old,
            h: step.h,
            t_lo,
            g_lo,
            t_end: step.t_new,
            y_end: *step.y_new,
            g_end: g,
        };
        if sp > 0 && s_new != sp {
            self.last = Some(crossing(step.t_old, self.g_prev));
        } else if sp < 0 && s_new < 0 {
            let dt = step.t_new - step.t_old;
            let (suspect, at) = self.may_leave(step, a, dt);
            if suspect && dt > 0.0 {
                let (t_top, g_top) = extremum::brent_max(
                    |t| self.g(&step.at(t)),
                    step.t_old,
                    step.t_new,
                    step.t_old + at,
                    SEARCH_TOL_FRACTION * dt,
                );
                if g_top > 0.0 {
                    self.last = Some(crossing(t_top, g_top));
                }
            }
        }
        let (a0, a1) = (self.alpha_prev - self.center, a - self.center);
        if a0 * a1 < 0.0 {
            let t_zero = step.t_old + (step.t_new - step.t_old) * a0 / (a0 - a1);
            if let Some(tz) = self.zero_prev.filter(|&tz| t_zero > tz) {
                self.omega = Some(std::f64::consts::PI / (t_zero - tz));
            }
            self.zero_prev = Some(t_zero);
        }
        self.alpha_prev = a;
        self.rate_prev = self.rate_next.take();
        self.f_prev = step.f_new.copied();
        self.h_prev = step.h;
        self.g_prev = g;
        self.sign_prev = if s_new != 0 { s_new } else { -sp };
        self.y_prev = *step.y_new;
        if self.fill_rows {
            // rows at most FILL_SPACING_S and FILL_PHASE of the swing apart, from the dense
            // output, before the driver's row at the step end
            let dt = step.t_new - step.t_old;
            let spacing = self
                .omega
                .map_or(FILL_SPACING_S, |w| FILL_SPACING_S.min(FILL_PHASE / w));
            let rows = (dt / spacing).ceil();
            if rows > 1.0 && rows.is_finite() {
                // at most MAX_FILL_ROWS rows per step, whatever the measured swing
                let m = rows.min(MAX_FILL_ROWS) as usize;
                for k in 1..m {
                    let tk = step.t_old + dt * k as f64 / m as f64;
                    (self.sample)(tk, &step.at(tk), true);
                }
            }
        }
    }
}
