//! `sarasim run SCENARIO [--phase NAME]... [--set KEY=VALUE]... [--out DIR] [--json]
//! [--plots svg|png|both|none]`.

use crate::cli::RunArgs;
use crate::commands::{phase_starts, print_stdout, select_phases};
use crate::error::CliError;
use crate::input::ScenarioSource;
use crate::mission_report::{extend_summary_json, mission_table, write_plots};
use crate::outdir::OutDir;
use crate::output::{run_output_names, write_run_outputs_with};
use crate::plots::PlotFormats;
use crate::report::{Provenance, add_scenario_warnings, summary_json};
use crate::table::summary_table;
use sarasim::mission::{MissionResult, MissionSummary, RequirementCheck, StartSource, evaluate};
use sarasim::phase::PhaseName;

/// Loads the scenario, runs the phases, writes the files and prints the summary.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let source = ScenarioSource::read(&args.scenario)?;
    let scenario = source.load_and_warn(&args.set)?;
    for w in sarasim::check::before_flight(&scenario) {
        eprintln!("warning: {w}");
    }
    let phases = select_phases(&scenario.spec, &args.phases)?;
    let starts = phase_starts(&scenario.spec, &phases)?;
    // The input is valid: this run takes the directory, and what an earlier run wrote there
    // goes before the first phase starts.
    let out = match &args.out {
        Some(dir) => {
            let out = OutDir::claim(dir, "run", args.force)?;
            out.clear_previous(&[])?;
            Some(out)
        }
        None => None,
    };
    let (result, failure) =
        sarasim::mission::run_partial(&scenario.spec, &phases, &scenario.mission);
    let provenance = Provenance::new(&source, &args.set);
    // the vehicle's warnings that need the flight (`sarasim check` prints the same)
    for w in sarasim::check::after_flight(&scenario, &result) {
        eprintln!("warning: {w}");
    }
    if let Some(error) = failure {
        return Err(failed(
            out.as_ref(),
            &result,
            &provenance,
            error,
            args.plots,
        ));
    }
    let mission = MissionSummary::of(&result);
    // A limit on a summary key its phase does not report is an input error, known only now
    // that the phase has run (its keys depend on the configuration).
    sarasim::mission::requirements::check_outputs(&scenario.requirements, &result)
        .map_err(CliError::Input)?;
    let checks = evaluate(&scenario.requirements, &result);
    let doc = run_summary_json(
        &result,
        &provenance,
        &scenario.warnings,
        &mission,
        &checks,
        &starts,
    );
    if let Some(out) = &out {
        let dir = out.dir();
        // The histories and the summary are written while the plots are drawn (on rayon's
        // pool); their names go into the manifest first, so that it lists them before the
        // plots whichever finishes first.
        out.record_all(&run_output_names(&result))?;
        let (written, plots) = rayon::join(
            || write_run_outputs_with(out, &result, &doc),
            || write_plots(out, &result, args.plots),
        );
        let (written, plots) = (written?, plots?);
        out.finish()?;
        if !args.json {
            eprintln!(
                "wrote {}",
                written
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            if !plots.is_empty() {
                eprintln!(
                    "wrote {} plot files ({}) to {}",
                    plots.len(),
                    args.plots.describe(),
                    dir.join("plots").display()
                );
            }
        }
    }
    if args.json {
        let text = serde_json::to_string_pretty(&doc)
            .map_err(|e| CliError::Output(format!("cannot format the summary: {e}")))?;
        print_stdout(&format!("{text}\n"))
    } else {
        let mut text = summary_table(&result, &starts);
        if result.phases.len() > 1 || !checks.is_empty() {
            text.push('\n');
            text.push_str(&mission_table(&mission, &checks));
        }
        print_stdout(&text)
    }
}

/// The `summary.json` document of a finished run: the phases, warnings (the scenario's, then
/// the phases'), mission figures,
/// requirement checks, where each phase started and the provenance. `sarasim run` writes it
/// (and prints it with `--json`); the Python package's `Mission.summary` is this document.
pub fn run_summary_json(
    result: &MissionResult,
    provenance: &Provenance,
    scenario_warnings: &[sarasim::scenario::Diagnostic],
    mission: &MissionSummary,
    checks: &[RequirementCheck],
    starts: &[(PhaseName, StartSource)],
) -> serde_json::Value {
    let mut doc = summary_json(result, provenance);
    add_scenario_warnings(&mut doc, scenario_warnings);
    extend_summary_json(&mut doc, mission, checks);
    insert_starts(&mut doc, starts);
    doc
}

/// Adds `"starts"` to `summary.json`: for each phase that ran, where it started
/// (`"initial"` for its own `[<phase>.initial]`, or `"the end of <phase>"`).
fn insert_starts(doc: &mut serde_json::Value, starts: &[(PhaseName, StartSource)]) {
    if let Some(map) = doc.as_object_mut() {
        let starts: serde_json::Map<String, serde_json::Value> = starts
            .iter()
            .map(|(p, s)| (p.to_string(), serde_json::Value::from(s.to_string())))
            .collect();
        map.insert("starts".to_owned(), serde_json::Value::Object(starts));
    }
}

/// A phase failed: with `--out`, writes what the phases before it produced (their histories,
/// their plots) and a summary.json that names the failure (also when the first phase failed,
/// so that the directory never shows an earlier run's summary), and returns the simulation
/// error (exit code 1) with a note of what was written.
fn failed(
    out: Option<&OutDir>,
    result: &sarasim::mission::MissionResult,
    provenance: &Provenance,
    error: sarasim::SimError,
    formats: PlotFormats,
) -> CliError {
    let message = error.to_string();
    let Some(out) = out else {
        return CliError::Simulation(message);
    };
    let mut doc = summary_json(result, provenance);
    if let Some(map) = doc.as_object_mut() {
        map.insert(
            "failure".to_owned(),
            serde_json::json!({ "phase": error.phase().to_string(), "message": message }),
        );
    }
    let finished: Vec<String> = result.phases.iter().map(|r| r.phase.to_string()).collect();
    let wrote = write_run_outputs_with(out, result, &doc)
        .and_then(|_| write_plots(out, result, formats).map(|_| ()))
        .and_then(|()| out.finish());
    let dir = out.dir().display();
    match wrote {
        Ok(()) if finished.is_empty() => CliError::Simulation(format!(
            "{message}\n(no phase finished; {dir}/summary.json names the failure)"
        )),
        Ok(()) => CliError::Simulation(format!(
            "{message}\n(wrote the outputs of the phases that finished, {}, to {dir}; \
             summary.json names the failure)",
            finished.join(", "),
        )),
        Err(e) => CliError::Simulation(format!(
            "{message}\n(and the finished phases could not be written: {e})"
        )),
    }
}
