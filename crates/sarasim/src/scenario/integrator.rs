//! `[integrator]`: the Dormand-Prince method and step control shared by every phase, and the
//! per-phase tolerance overrides some phase tables take.
//!
//! Every key is optional; the defaults are those of [`ode::Options::default`].

use serde::Deserialize;

use super::Checks;
use crate::ode;

/// Largest `integrator.max_rhs_evaluations` accepted: 10⁹ evaluations are minutes of work.
pub const MAX_RHS_EVALUATIONS: u64 = 1_000_000_000;

/// The integration method of `[integrator] method`, as written in a scenario.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum MethodConfig {
    /// The default: DOP853 for the stabilization and descent phases, DOPRI5 for every other
    /// phase (see [`IntegratorConfig::stabilization_method`] and
    /// [`IntegratorConfig::descent_method`]).
    #[default]
    Auto,
    /// Dormand-Prince 5(4) ([`ode::Method::Dopri5`]) in every phase.
    Dopri5,
    /// Dormand-Prince 8(5,3) ([`ode::Method::Dop853`]).
    Dop853,
}

impl From<MethodConfig> for ode::Method {
    fn from(c: MethodConfig) -> Self {
        match c {
            MethodConfig::Auto | MethodConfig::Dopri5 => ode::Method::Dopri5,
            MethodConfig::Dop853 => ode::Method::Dop853,
        }
    }
}

/// The `[integrator]` table: Dormand-Prince method and step control shared by every phase.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(default, deny_unknown_fields)]
pub struct IntegratorConfig {
    /// Relative tolerance per component.
    pub rtol: Option<f64>,
    /// Absolute tolerance per component (in the state's SI units).
    pub atol: Option<f64>,
    /// Initial step, s (default: the Hairer-Wanner heuristic).
    pub h_initial_s: Option<f64>,
    /// Largest step, s (default: no limit).
    pub h_max_s: Option<f64>,
    /// Smallest step before the integration fails, s.
    pub h_min_s: Option<f64>,
    /// Most steps (accepted and rejected) per integration.
    pub max_steps: Option<u64>,
    /// Work budget of each phase, right-hand-side evaluations (default 5 000 000).
    pub max_rhs_evaluations: Option<u64>,
    /// Work above which a phase warns, right-hand-side evaluations (default 50 000).
    pub warn_rhs_evaluations: Option<u64>,
    /// Tolerance on located event times, s.
    pub event_tolerance_s: Option<f64>,
    /// Integration method: `"auto"` (default), `"dopri5"` or `"dop853"`.
    pub method: Option<MethodConfig>,
}

impl IntegratorConfig {
    /// The method the stabilization phase uses instead of the shared one: DOP853 under
    /// `"auto"` (the default), none when a method is named (it then applies to every phase).
    ///
    /// Why stabilization (and the descent, [`Self::descent_method`]): its ~150 s of lightly
    /// damped pitch oscillation at rtol 1e-9 is where the 8th-order method pays, halving the
    /// right-hand-side evaluations (20 480 → 10 450 for scenarios/sara.toml) with a smaller
    /// error against an rtol 1e-13 reference (3e-7 vs 2e-6). The other phases are short or
    /// event-driven, where DOP853 costs as much or more; in the restrainer its seconds-long
    /// steps in slack flight can step over a brief re-tightening of the cord (both sign
    /// changes of the taut event inside one step), which DOPRI5's shorter steps resolve.
    pub fn stabilization_method(&self) -> Option<ode::Method> {
        match self.method {
            None | Some(MethodConfig::Auto) => Some(ode::Method::Dop853),
            Some(_) => None,
        }
    }

    /// The method the descent uses instead of the shared one: DOP853 under `"auto"` (the
    /// default), none when a method is named.
    ///
    /// Why: the platform's lightly damped swing under the drag chute takes most of a
    /// descent's work. At rtol 5e-5 (scenarios/sara.toml) DOP853 is as accurate as DOPRI5 at
    /// 1e-5 on every velocity, time and load of the summary, with 919 right-hand-side
    /// evaluations instead of 1171 (docs/validation.md, Descent, "DOPRI5 or DOP853 here").
    /// Its steps span up to 3.8 rad of the swing, which the settling check covers with a
    /// trigonometric predictor ([`crate::phase::descent`]).
    pub fn descent_method(&self) -> Option<ode::Method> {
        self.stabilization_method()
    }

    /// Checks the table and converts it to [`ode::Options`]; `path` is `integrator`.
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> ode::Options {
        let mut c = checks.at(path);
        let d = ode::Options::default();
        // Below 1e-14 the error estimate is round-off; above 0.1 nothing is resolved.
        c.in_range("rtol", self.rtol, 1e-14, 0.1);
        c.positive_at_most("atol", self.atol, 1.0);
        c.positive_at_most("h_initial_s", self.h_initial_s, 1e6);
        c.positive_at_most("h_max_s", self.h_max_s, 1e6);
        if let Some(h) = self.h_min_s {
            let h_max = self.h_max_s.unwrap_or(d.h_max);
            if c.positive_at_most("h_min_s", h, 1.0) && h >= h_max {
                c.push(
                    "h_min_s",
                    format!("must be smaller than h_max_s = {h_max} (got {h})"),
                );
            }
        }
        match self.max_steps {
            Some(0) => c.push("max_steps", "must be >= 1 (got 0)"),
            Some(n) if n > 1_000_000_000 => c.push(
                "max_steps",
                format!("{n} is absurd (limit 1e9 steps per integration)"),
            ),
            _ => {}
        }
        match self.max_rhs_evaluations {
            Some(0) => c.push("max_rhs_evaluations", "must be >= 1 (got 0)"),
            Some(n) if n > MAX_RHS_EVALUATIONS => c.push(
                "max_rhs_evaluations",
                format!("{n} is absurd (limit {MAX_RHS_EVALUATIONS} evaluations per phase)"),
            ),
            _ => {}
        }
        match self.warn_rhs_evaluations {
            Some(0) => c.push("warn_rhs_evaluations", "must be >= 1 (got 0)"),
            Some(n) if n > MAX_RHS_EVALUATIONS => c.push(
                "warn_rhs_evaluations",
                format!("{n} is absurd (limit {MAX_RHS_EVALUATIONS} evaluations per phase)"),
            ),
            _ => {}
        }
        c.positive_at_most("event_tolerance_s", self.event_tolerance_s, 1.0);
        let count = |n: u64| usize::try_from(n).unwrap_or(usize::MAX);
        ode::Options {
            rtol: self.rtol.unwrap_or(d.rtol),
            atol: self.atol.unwrap_or(d.atol),
            h_initial: self.h_initial_s.or(d.h_initial),
            h_max: self.h_max_s.unwrap_or(d.h_max),
            h_min: self.h_min_s.unwrap_or(d.h_min),
            max_steps: self.max_steps.map_or(d.max_steps, count),
            max_rhs_evaluations: self
                .max_rhs_evaluations
                .map_or(d.max_rhs_evaluations, count),
            warn_rhs_evaluations: self
                .warn_rhs_evaluations
                .map_or(d.warn_rhs_evaluations, count),
            event_tolerance_s: self.event_tolerance_s.unwrap_or(d.event_tolerance_s),
            method: self.method.map_or(d.method, ode::Method::from),
        }
    }
}

/// The integrator keys a phase table may set for itself (`[stabilization]` and `[descent]`
/// `rtol`, `atol`; `[descent]` also `max_step_s`), over `[integrator]`'s: one checker for
/// every phase that takes them, with the phase's own limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overrides {
    /// Relative tolerance.
    pub rtol: Option<f64>,
    /// Absolute tolerance.
    pub atol: Option<f64>,
    /// Largest step, s.
    pub max_step_s: Option<f64>,
}

/// How a phase bounds its [`Overrides`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OverrideLimits {
    /// Largest `rtol` (the smallest is 1e-14, where the error estimate is round-off).
    pub rtol_max: f64,
    /// Smallest `atol`: `None` only asks for a positive one.
    pub atol_min: Option<f64>,
}

impl Overrides {
    /// Checks the overrides of the phase table at `c` (each only when given).
    pub fn check(&self, c: &mut super::At<'_>, limits: OverrideLimits) {
        c.in_range("rtol", self.rtol, 1e-14, limits.rtol_max);
        match limits.atol_min {
            Some(lo) => c.in_range("atol", self.atol, lo, 1.0),
            None => c.positive_at_most("atol", self.atol, 1.0),
        };
        if let Some(h) = self.max_step_s {
            if c.positive("max_step_s", h) {
                c.duration("max_step_s", h);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrator_defaults_are_the_ode_defaults() {
        let mut c = Checks::new();
        let o = IntegratorConfig::default().to_params("integrator", &mut c);
        assert!(c.is_ok());
        assert_eq!(o, ode::Options::default());
    }

    #[test]
    fn integrator_rejects_h_min_above_h_max() {
        let mut c = Checks::new();
        let cfg = IntegratorConfig {
            h_max_s: Some(1e-3),
            h_min_s: Some(1e-2),
            ..IntegratorConfig::default()
        };
        cfg.to_params("integrator", &mut c);
        assert_eq!(c.issues().len(), 1);
        assert_eq!(c.issues()[0].path, "integrator.h_min_s");
    }
}
