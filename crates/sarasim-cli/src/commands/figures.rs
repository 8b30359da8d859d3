//! `sarasim figures [--out DIR] [--only NAME]... [--plots svg|png|both|none]`: the paper's
//! figures from the bundled presets.

use rayon::prelude::*;

use crate::cli::FiguresArgs;
use crate::commands::print_stdout;
use crate::error::CliError;
use crate::figures::{self, NAMES};
use crate::outdir::OutDir;
use crate::plots;

/// Builds and writes every requested figure (SVG and/or PNG as `--plots` says, and the CSV),
/// the figures in parallel, and prints how each compares with the paper, in the order asked.
/// A figure that fails is reported and the others still run; the command then exits with
/// code 1.
pub fn figures(args: &FiguresArgs) -> Result<(), CliError> {
    let selected: Vec<&str> = if args.only.is_empty() {
        NAMES.to_vec()
    } else {
        let mut v = Vec::new();
        for name in &args.only {
            let Some(n) = NAMES.iter().find(|n| **n == name.as_str()) else {
                return Err(CliError::Input(format!(
                    "unknown figure `{name}` (expected one of {})",
                    NAMES.join(", ")
                )));
            };
            v.push(*n);
        }
        v
    };
    let out = OutDir::claim(&args.out, "figures", args.force)?;
    out.clear_previous(&[])?;
    // The figures are computed and drawn in parallel, then written in the order asked (so the
    // manifest lists them in that order whatever the threads did).
    let drawn: Vec<Result<(figures::PaperFigure, plots::Rendered), String>> = selected
        .par_iter()
        .map(|name| {
            let f = figures::build(name).map_err(|e| e.to_string())?;
            let files = plots::render(&f.plot, args.plots)
                .map_err(|e| format!("cannot draw {}: {e}", f.name))?;
            Ok((f, files))
        })
        .collect();
    // What each figure was written as: `fig3.svg, .png, .csv`.
    let extensions: Vec<&str> = [
        (args.plots.svg(), "svg"),
        (args.plots.png(), "png"),
        (true, "csv"),
    ]
    .into_iter()
    .filter_map(|(wanted, ext)| wanted.then_some(ext))
    .collect();
    let files = extensions.join(", .");
    let mut failures = Vec::new();
    let mut text = String::new();
    for (name, outcome) in selected.into_iter().zip(drawn) {
        match outcome.and_then(|(f, drawn)| {
            write_figure(&out, &f, drawn).map_err(|e| e.to_string())?;
            Ok(f)
        }) {
            Ok(f) => {
                text.push_str(&format!("{name}: {}/{name}.{files}\n", args.out.display()));
                for line in &f.comparison {
                    text.push_str(&format!("  {line}\n"));
                }
            }
            Err(e) => {
                text.push_str(&format!("{name}: failed: {e}\n"));
                failures.push(name);
            }
        }
    }
    out.finish()?;
    print_stdout(&text)?;
    if failures.is_empty() {
        Ok(())
    } else {
        Err(CliError::Simulation(format!(
            "{} figure(s) could not be made: {}",
            failures.len(),
            failures.join(", ")
        )))
    }
}

fn write_figure(
    out: &OutDir,
    f: &figures::PaperFigure,
    drawn: plots::Rendered,
) -> Result<(), CliError> {
    if let Some(svg) = drawn.svg {
        out.write(&format!("{}.svg", f.name), |w| w.write_all(svg.as_bytes()))?;
    }
    if let Some(png) = drawn.png {
        out.write(&format!("{}.png", f.name), |w| w.write_all(&png))?;
    }
    let csv = f.table.to_csv();
    out.write(&format!("{}.csv", f.name), |w| w.write_all(csv.as_bytes()))?;
    Ok(())
}
