//! `sarasim validate [--json]`: the live validation report ([`sarasim::validate`]).

use serde_json::{Value, json};

use crate::cli::ValidateArgs;
use crate::commands::print_stdout;
use crate::error::CliError;
use sarasim::validate::{self, Report};

/// Runs every check, prints the table (or JSON) and fails with exit code 1 when an analytic
/// check fails. Paper claims that do not reproduce are listed and do not fail the command.
pub fn validate(args: &ValidateArgs) -> Result<(), CliError> {
    let report = validate::run();
    if args.json {
        let text = serde_json::to_string_pretty(&report_json(&report))
            .map_err(|e| CliError::Output(format!("cannot format the report: {e}")))?;
        print_stdout(&format!("{text}\n"))?;
    } else {
        print_stdout(&report_table(&report))?;
    }
    let failures = report.analytic_failures();
    if failures.is_empty() {
        Ok(())
    } else {
        Err(CliError::Simulation(format!(
            "{} analytic check(s) failed: {}",
            failures.len(),
            failures.iter().map(|c| c.id).collect::<Vec<_>>().join(", ")
        )))
    }
}

/// The report as JSON: `{"checks": [...], "counts": {...}}`.
pub fn report_json(report: &Report) -> Value {
    let checks: Vec<Value> = report
        .checks
        .iter()
        .map(|c| {
            json!({
                "id": c.id,
                "kind": c.kind.as_str(),
                "claim": c.claim,
                "reference": c.reference,
                "value": c.value,
                "tolerance": c.tolerance,
                "status": c.status.as_str(),
                "reason": c.status.reason(),
                "section": c.section,
            })
        })
        .collect();
    json!({
        "checks": checks,
        "counts": {
            "pass": report.count("pass"),
            "fail": report.count("fail"),
            "not reproducible": report.count("not reproducible"),
            "not a claim": report.count("not a claim"),
            "analytic failures": report.analytic_failures().len(),
        }
    })
}

/// The report as a Markdown table (readable in a terminal, pasteable into docs).
pub fn report_table(report: &Report) -> String {
    let cell = |s: &str| s.replace('|', "\\|");
    let mut s = String::from(
        "| kind | claim | paper / reference | sarasim | tolerance | status |\n|---|---|---|---|---|---|\n",
    );
    for c in &report.checks {
        let status = match c.status.reason() {
            "" => c.status.as_str().to_owned(),
            r => format!("{}: {}", c.status.as_str(), r),
        };
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            c.kind.as_str(),
            cell(&c.claim),
            cell(&c.reference),
            cell(&c.value),
            cell(&c.tolerance),
            cell(&status)
        ));
    }
    s.push_str(&format!(
        "\n{} checks: {} pass, {} fail ({} analytic), {} not reproducible, {} not a claim\n",
        report.checks.len(),
        report.count("pass"),
        report.count("fail"),
        report.analytic_failures().len(),
        report.count("not reproducible"),
        report.count("not a claim"),
    ));
    s
}
