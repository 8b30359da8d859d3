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

/// Collects [`Issue`]s while a scenario section is checked and converted.
#[derive(Clone, Debug, Default)]
pub struct Checks {
    issues: Vec<Issue>,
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
