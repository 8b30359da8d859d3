//! The validation report behind `sarasim validate`: every check run live, nothing stored.
//!
//! Two kinds of rows ([`Kind`]):
//! - **analytic**: a model against something independent of it — a conservation law, a closed
//!   form, a published reference table — at a tolerance justified in `docs/validation.md`. A
//!   failure means the code is wrong; `sarasim validate` exits with code 1.
//! - **paper**: a quantitative claim of the reference paper against what sarasim computes from
//!   the paper's own data (the bundled presets). When the value is outside the tolerance and the
//!   paper's data cannot give the claimed number for a known reason (a typo, an inconsistency,
//!   a missing input), the row is [`Status::NotReproducible`] with that reason in one line; such
//!   rows never fail the run. A paper claim outside its tolerance without a known reason is
//!   [`Status::Fail`] (reported, but still not an exit-code failure: the paper is not the code).
//!   A row whose pass would follow from its own inputs (a statement the paper does not make,
//!   checked with a value chosen to satisfy it) is [`Status::NotAClaim`], with the reason.
//!
//! Each row names its claim, the paper's value (or the reference's), sarasim's value, the
//! tolerance and the status, and the heading of `docs/validation.md` that explains it. A check
//! whose simulation fails becomes a `fail` row carrying the error message: the report always
//! completes.
//!
//! The checks reuse the phases' public functions and the bundled scenarios; the library does no
//! I/O (the scenario texts are compiled in).

mod atmosphere;
mod engine;
pub mod figures;
mod paper;
mod phases;
mod phases3d;
pub mod rigid_body;
pub mod rotating;

use std::fmt;

/// Which kind of check a row is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A model against an independent reference (conservation law, closed form, table).
    Analytic,
    /// A quantitative claim of the reference paper.
    Paper,
}

impl Kind {
    /// `analytic` or `paper`.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Analytic => "analytic",
            Kind::Paper => "paper",
        }
    }
}

/// The outcome of a check.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Status {
    /// Within the tolerance.
    Pass,
    /// Outside the tolerance (or the computation failed; the reason says which).
    Fail(String),
    /// A paper claim that the paper's own data cannot reproduce, with the reason.
    NotReproducible(String),
    /// Not a claim of the paper, or one whose test would only restate an input chosen to meet
    /// it; shown for information, with the reason.
    NotAClaim(String),
}

impl Status {
    /// `pass`, `fail`, `not reproducible` or `not a claim`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Pass => "pass",
            Status::Fail(_) => "fail",
            Status::NotReproducible(_) => "not reproducible",
            Status::NotAClaim(_) => "not a claim",
        }
    }

    /// The reason of a `fail`, `not reproducible` or `not a claim` row (empty for `pass`).
    pub fn reason(&self) -> &str {
        match self {
            Status::Pass => "",
            Status::Fail(r) | Status::NotReproducible(r) | Status::NotAClaim(r) => r,
        }
    }
}

/// One row of the report.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// Short stable identifier (`separation.momentum`, `paper.fig3.peak_rate`).
    pub id: &'static str,
    /// Analytic check or paper claim.
    pub kind: Kind,
    /// What is checked, in words.
    pub claim: String,
    /// The paper's (or the reference's) value, as text with units.
    pub reference: String,
    /// sarasim's value, as text with units.
    pub value: String,
    /// The tolerance, as text.
    pub tolerance: String,
    /// The outcome.
    pub status: Status,
    /// The heading of `docs/validation.md` that explains the row.
    pub section: &'static str,
}

impl Check {
    /// True for an analytic check that failed (what makes `sarasim validate` exit with 1).
    pub fn is_analytic_failure(&self) -> bool {
        self.kind == Kind::Analytic && matches!(self.status, Status::Fail(_))
    }
}

/// The whole report, rows in a fixed order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    /// The rows.
    pub checks: Vec<Check>,
}

impl Report {
    /// The analytic checks that failed.
    pub fn analytic_failures(&self) -> Vec<&Check> {
        self.checks
            .iter()
            .filter(|c| c.is_analytic_failure())
            .collect()
    }

    /// Number of rows with the given status name (`pass`, `fail`, `not reproducible`,
    /// `not a claim`).
    pub fn count(&self, status: &str) -> usize {
        self.checks
            .iter()
            .filter(|c| c.status.as_str() == status)
            .count()
    }
}

impl fmt::Display for Check {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "[{}] {} ({}): reference {}, sarasim {}, tolerance {}: {}",
            self.kind.as_str(),
            self.claim,
            self.id,
            self.reference,
            self.value,
            self.tolerance,
            self.status.as_str()
        )?;
        if !self.status.reason().is_empty() {
            write!(f, " ({})", self.status.reason())?;
        }
        Ok(())
    }
}

/// Runs every check and returns the report.
pub fn run() -> Report {
    let mut checks = Vec::new();
    engine::checks(&mut checks);
    atmosphere::checks(&mut checks);
    phases::checks(&mut checks);
    rigid_body::checks(&mut checks);
    phases3d::checks(&mut checks);
    rotating::checks(&mut checks);
    paper::checks(&mut checks);
    Report { checks }
}

/// Builder helpers shared by the check modules.
pub(crate) mod row {
    use super::{Check, Kind, Status};

    /// A row whose status is pass when `err <= tol` (both finite), fail otherwise.
    #[allow(clippy::too_many_arguments)]
    pub fn analytic(
        id: &'static str,
        section: &'static str,
        claim: impl Into<String>,
        reference: impl Into<String>,
        value: impl Into<String>,
        tolerance: impl Into<String>,
        err: f64,
        tol: f64,
    ) -> Check {
        let status = if err.is_finite() && err <= tol {
            Status::Pass
        } else {
            Status::Fail(format!("error {err:.3e} exceeds {tol:.1e}"))
        };
        Check {
            id,
            kind: Kind::Analytic,
            claim: claim.into(),
            reference: reference.into(),
            value: value.into(),
            tolerance: tolerance.into(),
            status,
            section,
        }
    }

    /// A paper row: pass when `within`, else not reproducible with `known_reason` when one is
    /// given, else fail.
    #[allow(clippy::too_many_arguments)]
    pub fn paper(
        id: &'static str,
        section: &'static str,
        claim: impl Into<String>,
        reference: impl Into<String>,
        value: impl Into<String>,
        tolerance: impl Into<String>,
        within: bool,
        known_reason: Option<&str>,
    ) -> Check {
        let status = if within {
            Status::Pass
        } else if let Some(r) = known_reason {
            Status::NotReproducible(r.to_owned())
        } else {
            Status::Fail("outside the tolerance".to_owned())
        };
        Check {
            id,
            kind: Kind::Paper,
            claim: claim.into(),
            reference: reference.into(),
            value: value.into(),
            tolerance: tolerance.into(),
            status,
            section,
        }
    }

    /// A paper row that is not a claim to test (see [`Status::NotAClaim`]), with the reason.
    pub fn not_a_claim(
        id: &'static str,
        section: &'static str,
        claim: impl Into<String>,
        reference: impl Into<String>,
        value: impl Into<String>,
        reason: impl Into<String>,
    ) -> Check {
        Check {
            id,
            kind: Kind::Paper,
            claim: claim.into(),
            reference: reference.into(),
            value: value.into(),
            tolerance: "–".to_owned(),
            status: Status::NotAClaim(reason.into()),
            section,
        }
    }

    /// A row for a check whose computation failed.
    pub fn error(
        id: &'static str,
        kind: Kind,
        section: &'static str,
        claim: impl Into<String>,
        reference: impl Into<String>,
        error: impl std::fmt::Display,
    ) -> Check {
        Check {
            id,
            kind,
            claim: claim.into(),
            reference: reference.into(),
            value: "–".to_owned(),
            tolerance: "–".to_owned(),
            status: Status::Fail(format!("could not compute: {error}")),
            section,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_and_failures_are_classified() {
        let pass = row::analytic("a", "s", "c", "1", "1", "1e-9", 0.0, 1e-9);
        let fail = row::analytic("b", "s", "c", "1", "2", "1e-9", 1.0, 1e-9);
        let nan = row::analytic("c", "s", "c", "1", "NaN", "1e-9", f64::NAN, 1e-9);
        let paper = row::paper("d", "s", "c", "1", "2", "10 %", false, Some("typo"));
        let paper_fail = row::paper("e", "s", "c", "1", "2", "10 %", false, None);
        assert_eq!(pass.status, Status::Pass);
        assert!(fail.is_analytic_failure() && nan.is_analytic_failure());
        assert_eq!(paper.status.as_str(), "not reproducible");
        assert!(!paper_fail.is_analytic_failure());
        let r = Report {
            checks: vec![pass, fail, nan, paper, paper_fail],
        };
        assert_eq!(r.analytic_failures().len(), 2);
        assert_eq!(r.count("fail"), 3);
        assert!(r.checks[3].to_string().contains("(typo)"));
    }
}
