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

fn row<'a>(report: &'a validate::Report, id: &str) -> &'a validate::Check {
    report
        .checks
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no row {id}"))
}

#[test]
fn restrainer_rows_read_the_rate_at_140_km_with_each_force_s_own_reason() {
    let report = validate::run();
    for (id, force_n, work) in [
        ("paper.fig4.restrainer_10n", 10.0_f64, "= 100 J"),
        ("paper.sec5.restrainer_40n", 40.0, "= 400 J"),
    ] {
        let c = row(&report, id);
        assert!(
            c.value.contains("at 140 km") && !c.value.contains("after 60 s,"),
            "{c}"
        );
        // Eq 11 conserves ½ J ω² + F_R l_R (1 − cos α): from the paper's section 4 state
        // (ω 0.114 rad/s, α 0.038 rad, J 225 kg m², l_R 10 m) |ω_p| peaks at this bound.
        let bound =
            (0.114_f64.powi(2) + 2.0 * force_n * 10.0 / 225.0 * (1.0 - 0.038_f64.cos())).sqrt();
        let reason = c.status.reason();
        assert!(
            reason.contains(work) && reason.contains(&format!("{bound:.3} rad/s")),
            "{c}"
        );
    }
}

#[test]
fn rows_that_would_restate_their_inputs_do_not_pass() {
    let report = validate::run();
    assert!(matches!(
        row(&report, "paper.sec2.apogee").status,
        Status::NotAClaim(_)
    ));
    for id in [
        "paper.sec2.velocity_6km",
        "paper.sec5.g_m_restrained",
        "paper.sec5.g_m_40n",
        "paper.sec8.stabilisation",
    ] {
        let c = row(&report, id);
        assert!(matches!(c.status, Status::NotReproducible(_)), "{c}");
    }
}
