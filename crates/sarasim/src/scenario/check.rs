//! Semantic checks on scenario values, collected as [`Issue`]s that name the key path and the
//! rule, e.g. `separation.springs[2].force_scale: must be > 0 (got -1)`.

use std::fmt;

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

    /// The value must be finite and in `lo..=hi`, the range where it can be physical at all
    /// (an error outside, naming `what`); a warning when it is outside the plausible range
    /// `plo..=phi` of a capsule's flight. Returns whether it is accepted.
    pub fn physical(
        &mut self,
        path: &str,
        value: f64,
        (lo, hi): (f64, f64),
        (plo, phi): (f64, f64),
        what: &str,
    ) -> bool {
        if !self.finite(path, value) {
            return false;
        }
        if value < lo || value > hi {
            self.push(
                path,
                format!("{value:e} cannot be {what}: must be in [{lo:e}, {hi:e}]"),
            );
            return false;
        }
        self.plausible(path, value, plo, phi, what);
        true
    }

    /// A warning when the (finite) value is outside the plausible range `lo..=hi` for `what`.
    pub fn plausible(&mut self, path: &str, value: f64, lo: f64, hi: f64, what: &str) {
        if value.is_finite() && (value < lo || value > hi) {
            self.warn(
                path,
                format!(
                    "{value} is unusual for {what} (plausible range [{lo}, {hi}]); check the value and its unit"
                ),
            );
        }
    }

    /// A warning that the key `path` (given in the scenario) has no effect under the chosen
    /// model `why` (e.g. `with inflation = "instant"`).
    pub fn ignored(&mut self, path: &str, why: &str) {
        self.warn(path, format!("is ignored {why}"));
    }

    /// The value must be finite and of sane magnitude. Returns whether it is.
    pub fn finite(&mut self, path: &str, value: f64) -> bool {
        if !value.is_finite() {
            self.push(path, format!("must be a finite number (got {value})"));
            false
        } else if value.abs() > ABSURD_MAGNITUDE {
            self.push(
                path,
                format!("magnitude {value:e} is absurd (limit {ABSURD_MAGNITUDE:e})"),
            );
            false
        } else {
            true
        }
    }

    /// The value must be finite and > 0.
    pub fn positive(&mut self, path: &str, value: f64) -> bool {
        if !self.finite(path, value) {
            return false;
        }
        if value <= 0.0 {
            self.push(path, format!("must be > 0 (got {value})"));
            return false;
        }
        true
    }

    /// The value must be finite and ≥ 0.
    pub fn non_negative(&mut self, path: &str, value: f64) -> bool {
        if !self.finite(path, value) {
            return false;
        }
        if value < 0.0 {
            self.push(path, format!("must be >= 0 (got {value})"));
            return false;
        }
        true
    }

    /// The value must be finite and in [lo, hi].
    pub fn in_range(&mut self, path: &str, value: f64, lo: f64, hi: f64) -> bool {
        if !self.finite(path, value) {
            return false;
        }
        if value < lo || value > hi {
            self.push(path, format!("must be in [{lo}, {hi}] (got {value})"));
            return false;
        }
        true
    }

    /// The value must be finite, > 0 and at most `max` (a bound on what is physically sane for
    /// the quantity, so that a unit slip such as grams for kilograms is caught).
    pub fn positive_at_most(&mut self, path: &str, value: f64, max: f64) -> bool {
        if !self.positive(path, value) {
            return false;
        }
        if value > max {
            self.push(
                path,
                format!("{value:e} is absurd for this quantity (limit {max:e})"),
            );
            return false;
        }
        true
    }

    /// True when nothing was rejected.
    pub fn is_ok(&self) -> bool {
        self.issues.is_empty()
    }

    /// The issues, in the order found.
    pub fn issues(&self) -> &[Issue] {
        &self.issues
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn physical_ranges_reject_the_impossible_and_warn_on_the_unusual() {
        let mut c = Checks::new();
        let what = "a speed in m/s";
        assert!(c.physical("v", 1500.0, (0.0, 11_200.0), (0.0, 8_000.0), what));
        assert!(c.is_ok() && c.warnings().is_empty());
        assert!(c.physical("v", 9_000.0, (0.0, 11_200.0), (0.0, 8_000.0), what));
        assert!(c.is_ok());
        assert_eq!(c.warnings().len(), 1);
        assert!(c.warnings()[0].message.contains("unusual"));
        assert!(!c.physical("v", 1e9, (0.0, 11_200.0), (0.0, 8_000.0), what));
        assert_eq!(c.issues()[0].path, "v");
        assert!(
            c.issues()[0].message.contains("cannot be a speed"),
            "{:?}",
            c.issues()
        );
        assert!(!c.physical("v", f64::NAN, (0.0, 1.0), (0.0, 1.0), what));
        assert_eq!(c.issues().len(), 2);
    }

    #[test]
    fn checks_name_the_path_and_rule() {
        let mut c = Checks::new();
        assert!(!c.positive("platform.mass_kg", -1.0));
        assert!(!c.finite("a", f64::NAN));
        assert!(!c.finite("b", 1e300));
        assert!(c.in_range("c", 0.5, 0.0, 1.0));
        let issues = c.finish(()).unwrap_err();
        assert_eq!(issues.len(), 3);
        assert_eq!(issues[0].path, "platform.mass_kg");
        assert!(issues[0].message.contains("> 0"));
    }
}
