//! Semantic checks on scenario values, collected as [`Issue`]s that name the key path and the
//! rule, e.g. `separation.springs[2].force_scale: must be > 0 (got -1)`.
//!
//! A section checks its values through an [`At`], the collector positioned at the section's
//! key path ([`Checks::at`]): every rule takes the key relative to it, so no section builds a
//! path by hand.

use std::fmt;

use super::bounds::{MAX_PHASE_DURATION_S, MAX_ROWS_PER_PHASE};

/// One rejected value: the dotted key path (`descent.parachutes[1].cd`) and the rule it breaks.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Issue {
    /// Dotted key path, with `[i]` for array elements.
    pub path: String,
    /// The rule broken, and the offending value.
    pub message: String,
}

impl fmt::Display for Issue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

/// Largest magnitude accepted for any scalar, in its config unit; anything bigger is an input
/// error rather than a physical value (1e12 m is ~7 AU).
pub const ABSURD_MAGNITUDE: f64 = 1e12;

/// Collects [`Issue`]s while a scenario section is checked and converted: errors, which
/// reject the scenario, and warnings (a value that is merely unusual, a key the chosen model
/// ignores), which the caller reports while the scenario runs.
#[derive(Clone, Debug, Default)]
pub struct Checks {
    issues: Vec<Issue>,
    warnings: Vec<Issue>,
}

impl Checks {
    /// No issues yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The collector positioned at the table `path` (`""`: the top level).
    pub fn at(&mut self, path: impl Into<String>) -> At<'_> {
        At {
            checks: self,
            path: path.into(),
        }
    }

    /// Records an issue.
    pub fn push(&mut self, path: impl Into<String>, message: impl Into<String>) {
        self.issues.push(Issue {
            path: path.into(),
            message: message.into(),
        });
    }

    /// Records a warning: the value is accepted, but the user should look at it.
    pub fn warn(&mut self, path: impl Into<String>, message: impl Into<String>) {
        self.warnings.push(Issue {
            path: path.into(),
            message: message.into(),
        });
    }

    /// The warnings, in the order found.
    pub fn warnings(&self) -> &[Issue] {
        &self.warnings
    }

    /// Takes the warnings out (the checker keeps its errors).
    pub fn take_warnings(&mut self) -> Vec<Issue> {
        std::mem::take(&mut self.warnings)
    }

    /// True when nothing was rejected.
    pub fn is_ok(&self) -> bool {
        self.issues.is_empty()
    }

    /// The issues, in the order found.
    pub fn issues(&self) -> &[Issue] {
        &self.issues
    }

    /// True when a value of the table `path` (or `path` itself) was rejected: a check that
    /// derives from that table's values (an inertia tensor from its mass and moments) is then
    /// left out, so that one wrong value gives one error, not a second one about what follows
    /// from it.
    pub fn rejected_under(&self, path: &str) -> bool {
        self.issues.iter().any(|i| {
            i.path
                .strip_prefix(path)
                .is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '[']))
        })
    }

    /// Consumes the checker: `Ok(value)` when nothing was rejected, else the issues.
    pub fn finish<T>(self, value: T) -> Result<T, Vec<Issue>> {
        if self.issues.is_empty() {
            Ok(value)
        } else {
            Err(self.issues)
        }
    }
}

/// The bounds of a magnitude check ([`At::magnitude`]): an error above `max` (the value cannot
/// be `what`), a warning above `plausible`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Magnitude {
    /// Largest magnitude accepted.
    pub max: f64,
    /// Largest magnitude accepted without a warning.
    pub plausible: f64,
    /// What the value is, in the messages ("a drag coefficient").
    pub what: &'static str,
}

/// `Magnitude { max, plausible, what }`.
pub const fn mag(max: f64, plausible: f64, what: &'static str) -> Magnitude {
    Magnitude {
        max,
        plausible,
        what,
    }
}

/// A [`Checks`] positioned at a table's key path (`descent.parachutes[1]`): every rule takes
/// the key relative to it (`"cd"` → `descent.parachutes[1].cd`; `""` is the table itself).
/// The rules that take an `impl Into<Option<f64>>` check a value only when it is given (an
/// absent one passes). Each returns whether the value is accepted.
#[derive(Debug)]
pub struct At<'c> {
    checks: &'c mut Checks,
    path: String,
}

impl At<'_> {
    /// The full key path of `key` in this table (`""`: the table itself).
    pub fn key(&self, key: &str) -> String {
        match (self.path.is_empty(), key.is_empty()) {
            (_, true) => self.path.clone(),
            (true, false) => key.to_owned(),
            (false, false) => format!("{}.{key}", self.path),
        }
    }

    /// The collector positioned at the sub-table `key` (`"initial"`, `"parachutes[0]"`).
    pub fn at(&mut self, key: &str) -> At<'_> {
        let path = self.key(key);
        self.checks.at(path)
    }

    /// The underlying collector, for a conversion that takes its own path.
    pub fn checks(&mut self) -> &mut Checks {
        self.checks
    }

    /// True when nothing was rejected so far (in any table).
    pub fn is_ok(&self) -> bool {
        self.checks.is_ok()
    }

    /// Records an issue at `key`.
    pub fn push(&mut self, key: &str, message: impl Into<String>) {
        let path = self.key(key);
        self.checks.push(path, message);
    }

    /// Records a warning at `key`: the value is accepted, but the user should look at it.
    pub fn warn(&mut self, key: &str, message: impl Into<String>) {
        let path = self.key(key);
        self.checks.warn(path, message);
    }

    /// A warning that `key` (given in the scenario) has no effect under the chosen model `why`
    /// (e.g. `with inflation = "instant"`).
    pub fn ignored(&mut self, key: &str, why: &str) {
        self.warn(key, format!("is ignored {why}"));
    }

    /// The value must be finite and of sane magnitude ([`ABSURD_MAGNITUDE`]).
    pub fn finite(&mut self, key: &str, value: impl Into<Option<f64>>) -> bool {
        let Some(value) = value.into() else {
            return true;
        };
        if !value.is_finite() {
            self.push(key, format!("must be a finite number (got {value})"));
            false
        } else if value.abs() > ABSURD_MAGNITUDE {
            let msg = format!("magnitude {value:e} is absurd (limit {ABSURD_MAGNITUDE:e})");
            self.push(key, msg);
            false
        } else {
            true
        }
    }

    /// The value must be finite and > 0.
    pub fn positive(&mut self, key: &str, value: impl Into<Option<f64>>) -> bool {
        let Some(value) = value.into() else {
            return true;
        };
        if !self.finite(key, value) {
            return false;
        }
        if value <= 0.0 {
            self.push(key, format!("must be > 0 (got {value})"));
            return false;
        }
        true
    }

    /// The value must be finite and ≥ 0.
    pub fn non_negative(&mut self, key: &str, value: impl Into<Option<f64>>) -> bool {
        let Some(value) = value.into() else {
            return true;
        };
        if !self.finite(key, value) {
            return false;
        }
        if value < 0.0 {
            self.push(key, format!("must be >= 0 (got {value})"));
            return false;
        }
        true
    }

    /// The value must be finite and in [lo, hi].
    pub fn in_range(&mut self, key: &str, value: impl Into<Option<f64>>, lo: f64, hi: f64) -> bool {
        let Some(value) = value.into() else {
            return true;
        };
        if !self.finite(key, value) {
            return false;
        }
        if value < lo || value > hi {
            self.push(key, format!("must be in [{lo}, {hi}] (got {value})"));
            return false;
        }
        true
    }

    /// The value must be finite, > 0 and at most `max` (a bound on what is physically sane for
    /// the quantity, so that a unit slip such as grams for kilograms is caught).
    pub fn positive_at_most(&mut self, key: &str, value: impl Into<Option<f64>>, max: f64) -> bool {
        let Some(value) = value.into() else {
            return true;
        };
        if !self.positive(key, value) {
            return false;
        }
        if value > max {
            let msg = format!("{value:e} is absurd for this quantity (limit {max:e})");
            self.push(key, msg);
            return false;
        }
        true
    }

    /// A warning when the (finite) value is outside the plausible range `lo..=hi` for `what`.
    pub fn plausible(&mut self, key: &str, value: f64, lo: f64, hi: f64, what: &str) {
        if value.is_finite() && (value < lo || value > hi) {
            self.warn(
                key,
                format!(
                    "{value} is unusual for {what} (plausible range [{lo}, {hi}]); check the value and its unit"
                ),
            );
        }
    }

    /// The value must be finite and in `lo..=hi`, the range where it can be physical at all
    /// (an error outside, naming `what`); a warning when it is outside the plausible range
    /// `plo..=phi` of a capsule's flight.
    pub fn physical(
        &mut self,
        key: &str,
        value: f64,
        (lo, hi): (f64, f64),
        (plo, phi): (f64, f64),
        what: &str,
    ) -> bool {
        if !self.finite(key, value) {
            return false;
        }
        if value < lo || value > hi {
            let msg = format!("{value:e} cannot be {what}: must be in [{lo:e}, {hi:e}]");
            self.push(key, msg);
            return false;
        }
        self.plausible(key, value, plo, phi, what);
        true
    }

    /// A magnitude bound on an already finite value: an error when |value| > `m.max` (it
    /// cannot be `m.what`), a warning when |value| > `m.plausible`.
    pub fn magnitude(&mut self, key: &str, value: f64, m: Magnitude) -> bool {
        let Magnitude {
            max,
            plausible,
            what,
        } = m;
        if !value.is_finite() {
            return false;
        }
        if value.abs() > max {
            let msg = format!("{value:e} cannot be {what}: its magnitude must be at most {max:e}");
            self.push(key, msg);
            return false;
        }
        if value.abs() > plausible {
            self.warn(
                key,
                format!(
                    "{value} is unusual for {what} (plausible magnitude up to {plausible}); check the value and its unit"
                ),
            );
        }
        true
    }

    /// [`At::finite`], then [`At::magnitude`].
    pub fn finite_within(
        &mut self,
        key: &str,
        value: impl Into<Option<f64>>,
        m: Magnitude,
    ) -> bool {
        let value = value.into();
        value.is_none_or(|v| self.finite(key, v) && self.magnitude(key, v, m))
    }

    /// [`At::positive`], then [`At::magnitude`].
    pub fn positive_within(
        &mut self,
        key: &str,
        value: impl Into<Option<f64>>,
        m: Magnitude,
    ) -> bool {
        let value = value.into();
        value.is_none_or(|v| self.positive(key, v) && self.magnitude(key, v, m))
    }

    /// [`At::non_negative`], then [`At::magnitude`].
    pub fn non_negative_within(
        &mut self,
        key: &str,
        value: impl Into<Option<f64>>,
        m: Magnitude,
    ) -> bool {
        let value = value.into();
        value.is_none_or(|v| self.non_negative(key, v) && self.magnitude(key, v, m))
    }

    /// A duration at `key` (already checked to be positive) against [`MAX_PHASE_DURATION_S`].
    pub fn duration(&mut self, key: &str, duration_s: f64) -> bool {
        if duration_s.is_finite() && duration_s > MAX_PHASE_DURATION_S {
            self.push(
                key,
                format!(
                    "{duration_s:e} s is longer than any phase of a capsule's flight (limit \
                     {MAX_PHASE_DURATION_S:e} s)"
                ),
            );
            return false;
        }
        true
    }

    /// The row count `duration_s / interval_s` of a history sampled every `key` against
    /// [`MAX_ROWS_PER_PHASE`]; both values must already be positive.
    pub fn rows(
        &mut self,
        key: &str,
        interval_s: f64,
        duration_key: &str,
        duration_s: f64,
    ) -> bool {
        if !(interval_s > 0.0 && duration_s > 0.0) {
            return false;
        }
        let rows = duration_s / interval_s;
        if rows > MAX_ROWS_PER_PHASE || rows.is_nan() {
            self.push(
                key,
                format!(
                    "{interval_s:e} s gives {rows:.3e} history rows over {duration_key} = \
                     {duration_s} s (limit {MAX_ROWS_PER_PHASE:e} rows per phase): sample less \
                     often or shorten the phase"
                ),
            );
            return false;
        }
        true
    }

    /// After the positivity checks of this phase table's `max_duration_s` and
    /// `output_interval_s` (`duration`, `interval`: (accepted, value)): the duration against
    /// [`MAX_PHASE_DURATION_S`] and, when `interval_used`, the history's row count against
    /// [`MAX_ROWS_PER_PHASE`].
    pub fn grid(&mut self, duration: (bool, f64), interval: (bool, f64), interval_used: bool) {
        let ((duration_ok, duration_s), (interval_ok, interval_s)) = (duration, interval);
        if duration_ok
            && self.duration("max_duration_s", duration_s)
            && interval_ok
            && interval_used
        {
            self.rows(
                "output_interval_s",
                interval_s,
                "max_duration_s",
                duration_s,
            );
        }
    }

    /// The positivity of this phase table's `max_duration_s` and `output_interval_s` (in that
    /// order), then [`At::grid`] with a history sampled every interval.
    pub fn phase_grid(&mut self, duration_s: f64, interval_s: f64) {
        let duration_ok = self.positive("max_duration_s", duration_s);
        let interval_ok = self.positive("output_interval_s", interval_s);
        self.grid((duration_ok, duration_s), (interval_ok, interval_s), true);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn physical_ranges_reject_the_impossible_and_warn_on_the_unusual() {
        let mut checks = Checks::new();
        let mut c = checks.at("");
        let what = "a speed in m/s";
        assert!(c.physical("v", 1500.0, (0.0, 11_200.0), (0.0, 8_000.0), what));
        assert!(c.is_ok() && c.checks().warnings().is_empty());
        assert!(c.physical("v", 9_000.0, (0.0, 11_200.0), (0.0, 8_000.0), what));
        assert!(c.is_ok());
        assert_eq!(c.checks().warnings().len(), 1);
        assert!(c.checks().warnings()[0].message.contains("unusual"));
        assert!(!c.physical("v", 1e9, (0.0, 11_200.0), (0.0, 8_000.0), what));
        assert!(!c.physical("v", f64::NAN, (0.0, 1.0), (0.0, 1.0), what));
        assert_eq!(checks.issues()[0].path, "v");
        assert!(
            checks.issues()[0].message.contains("cannot be a speed"),
            "{:?}",
            checks.issues()
        );
        assert_eq!(checks.issues().len(), 2);
    }

    #[test]
    fn checks_name_the_path_and_rule() {
        let mut checks = Checks::new();
        let mut c = checks.at("platform");
        assert!(!c.positive("mass_kg", -1.0));
        assert!(!c.finite("a", f64::NAN));
        assert!(!c.finite("b", 1e300));
        assert!(c.in_range("c", 0.5, 0.0, 1.0));
        assert!(c.positive("absent", None), "an absent value passes");
        let issues = checks.finish(()).unwrap_err();
        assert_eq!(issues.len(), 3);
        assert_eq!(issues[0].path, "platform.mass_kg");
        assert!(issues[0].message.contains("> 0"));
        assert_eq!(issues[1].path, "platform.a");
    }

    #[test]
    fn rows_bound_names_the_interval_and_counts_the_rows() {
        let mut checks = Checks::new();
        let mut c = checks.at("coast");
        assert!(c.rows("output_interval_s", 1.0, "max_duration_s", 7200.0));
        assert!(!c.rows("output_interval_s", 1e-6, "max_duration_s", 7200.0));
        assert_eq!(checks.issues()[0].path, "coast.output_interval_s");
        assert!(
            checks.issues()[0].message.contains("7.200e9 history rows"),
            "{:?}",
            checks.issues()
        );
    }
}
