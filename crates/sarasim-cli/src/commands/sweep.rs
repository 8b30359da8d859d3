//! `sarasim sweep SCENARIO --vary KEY=START:STOP:STEP [--vary ...] [--set KEY=VALUE]...
//! [--phase NAME]... [--out DIR]`: a grid of runs, in parallel, tabulated in grid order (the
//! engine is the library's [`sarasim::campaign::sweep`]; this command checks, runs with a
//! progress bar and writes).

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};
use sarasim::campaign::sweep::{SweepError, SweepPlan, SweepSpec, Vary, check_grid_size};
use sarasim::scenario::Override;

use crate::cli::SweepArgs;
use crate::commands::{print_stdout, select_phases};
use crate::error::CliError;
use crate::input::ScenarioSource;
use crate::outdir::OutDir;
use crate::report::{Provenance, write_sweep_csv};

/// The checked sweep of the grid of `vary` over `source` loaded with `set`, over the requested
/// phases (all configured ones when none is): `sarasim sweep` and the Python package's
/// `sarasim.sweep` both start here. A key that is not in the schema, or a value of the wrong
/// type, is an input error here, not a table of identical failures.
pub fn plan(
    source: &ScenarioSource,
    set: &[Override],
    vary: &[Vary],
    requested_phases: &[sarasim::phase::PhaseName],
) -> Result<SweepPlan, CliError> {
    check_grid_size(vary).map_err(sweep_error)?;
    let spec = SweepSpec {
        text: source.text.clone(),
        origin: source.name(),
        overrides: set.to_vec(),
        vary: vary.to_vec(),
        files: source.files(),
    };
    let base = SweepPlan::base(&spec)?;
    let phases = select_phases(&base.spec, requested_phases)?;
    SweepPlan::new(spec, phases).map_err(sweep_error)
}

fn sweep_error(e: SweepError) -> CliError {
    match e {
        SweepError::Grid(m) => CliError::Input(m),
        SweepError::Scenario(e) => e.into(),
    }
}

/// Runs the sweep and writes (or prints) its table.
pub fn sweep(args: &SweepArgs) -> Result<(), CliError> {
    let source = ScenarioSource::read(&args.scenario)?;
    // the scenario's warnings (values outside their plausible range, ...), once
    source.warn(&args.set);
    let plan = plan(&source, &args.set, &args.vary, &args.phases)?;
    let keys: Vec<String> = args.vary.iter().map(|v| v.path.to_string()).collect();

    // The input is valid: this sweep takes the directory before computing its points.
    let out = match &args.out {
        Some(dir) => {
            let out = OutDir::claim(dir, "sweep", args.force)?;
            out.clear_previous(&[])?;
            Some(out)
        }
        None => None,
    };

    let bar = if std::io::stderr().is_terminal() {
        let bar = ProgressBar::new(plan.len() as u64);
        if let Ok(style) = ProgressStyle::with_template(
            "{spinner} sweep [{bar:30}] {pos}/{len} points, {per_sec}, ETA {eta}",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar
    } else {
        ProgressBar::hidden()
    };
    let tick = || bar.inc(1);
    let rows = plan.run(&tick);
    bar.finish_and_clear();

    let failed = rows.iter().filter(|r| r.outcome.is_err()).count();
    match &out {
        Some(out) => {
            let path = out.write("sweep.csv", |w| write_sweep_csv(&keys, &rows, w))?;
            let provenance = Provenance::new(&source, &args.set).to_json();
            let mut provenance = provenance;
            if let Some(obj) = provenance.as_object_mut() {
                obj.insert(
                    "vary".to_owned(),
                    serde_json::Value::from(
                        args.vary
                            .iter()
                            .map(|v| serde_json::json!({"key": v.path.to_string(), "values": v.values}))
                            .collect::<Vec<_>>(),
                    ),
                );
            }
            let prov_path = out.write("provenance.json", |w| {
                serde_json::to_writer_pretty(&mut *w, &provenance)?;
                w.write_all(b"\n")
            })?;
            out.finish()?;
            eprintln!(
                "wrote {} ({} points, {failed} failed) and {}",
                path.display(),
                rows.len(),
                prov_path.display()
            );
        }
        None => {
            let mut buf = Vec::new();
            write_sweep_csv(&keys, &rows, &mut buf)
                .map_err(|e| CliError::Output(format!("cannot format the sweep table: {e}")))?;
            print_stdout(&String::from_utf8_lossy(&buf))?;
            if failed > 0 {
                eprintln!(
                    "{failed} of {} points failed (see the status column)",
                    rows.len()
                );
            }
        }
    }
    Ok(())
}
