//! `sarasim run SCENARIO [--phase NAME]... [--set KEY=VALUE]... [--out DIR] [--json]`.

use crate::cli::RunArgs;
use crate::commands::{print_stdout, select_phases};
use crate::error::CliError;
use crate::input::ScenarioSource;
use crate::output::write_run_outputs;
use crate::report::{Provenance, summary_json};
use crate::table::summary_table;

/// Loads the scenario, runs the phases, writes the files and prints the summary.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let source = ScenarioSource::read(&args.scenario)?;
    let scenario = source.load(&args.set)?;
    let phases = select_phases(&scenario.spec, &args.phases)?;
    let result = sarasim::mission::run(&scenario.spec, &phases)?;
    let provenance = Provenance::new(&source, &args.set);
    if let Some(dir) = &args.out {
        let written = write_run_outputs(dir, &result, &provenance)?;
        if !args.json {
            eprintln!(
                "wrote {}",
                written
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
    }
    if args.json {
        let doc = summary_json(&result, &provenance);
        let text = serde_json::to_string_pretty(&doc)
            .map_err(|e| CliError::Output(format!("cannot format the summary: {e}")))?;
        print_stdout(&format!("{text}\n"))
    } else {
        print_stdout(&summary_table(&result))
    }
}
