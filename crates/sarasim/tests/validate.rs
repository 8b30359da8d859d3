//! The live validation report (`sarasim validate`): no analytic check may fail, and every row
//! is complete.

use sarasim::validate::{self, Kind, Status};

#[test]
fn no_analytic_check_fails() {
    let report = validate::run();
    let failures: Vec<String> = report
        .analytic_failures()
        .iter()
        .map(|c| c.to_string())
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(report.checks.iter().any(|c| c.kind == Kind::Analytic));
}

#[test]
fn every_row_is_complete_and_ids_are_unique() {
    let report = validate::run();
    let mut ids: Vec<&str> = report.checks.iter().map(|c| c.id).collect();
    for c in &report.checks {
        assert!(
            !c.claim.is_empty() && !c.reference.is_empty() && !c.section.is_empty(),
            "{c}"
        );
        if let Status::NotReproducible(reason) = &c.status {
            assert!(!reason.is_empty() && !reason.contains('\n'), "{c}");
        }
    }
    ids.sort_unstable();
    let n = ids.len();
    ids.dedup();
    assert_eq!(ids.len(), n, "duplicate check ids");
}
