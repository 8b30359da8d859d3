//! `sarasim figures [--out DIR] [--only NAME]...`: the paper's figures from the bundled presets.

use crate::cli::FiguresArgs;
use crate::commands::print_stdout;
use crate::error::CliError;
use crate::figures::{self, NAMES};
use crate::outdir::OutDir;
use crate::plots;

/// Builds and writes every requested figure (SVG, PNG, CSV) and prints how each compares with
/// the paper. A figure that fails is reported and the others still run; the command then exits
/// with code 1.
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
    let mut failures = Vec::new();
    let mut text = String::new();
    for name in selected {
        match figures::build(name)
            .map_err(|e| e.to_string())
            .and_then(|f| {
                write_figure(&out, &f).map_err(|e| e.to_string())?;
                Ok(f)
            }) {
            Ok(f) => {
                text.push_str(&format!(
                    "{name}: {}/{name}.svg, .png, .csv\n",
                    args.out.display()
                ));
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

fn write_figure(out: &OutDir, f: &figures::PaperFigure) -> Result<(), CliError> {
    let (svg, png) = plots::render(&f.plot)
        .map_err(|e| CliError::Output(format!("cannot draw {}: {e}", f.name)))?;
    out.write(&format!("{}.svg", f.name), |w| w.write_all(svg.as_bytes()))?;
    out.write(&format!("{}.png", f.name), |w| w.write_all(&png))?;
    let csv = f.table.to_csv();
    out.write(&format!("{}.csv", f.name), |w| w.write_all(csv.as_bytes()))?;
    Ok(())
}
