//! `sarasim sweep SCENARIO --vary KEY=START:STOP:STEP [--vary ...] [--set KEY=VALUE]...
//! [--phase NAME]... [--out DIR]`: a grid of runs, in parallel, tabulated in grid order.

use std::io::IsTerminal;
use std::str::FromStr;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use sarasim::scenario::{KeyPath, Override, ScenarioError};

use crate::cli::SweepArgs;
use crate::commands::{print_stdout, select_phases};
use crate::error::CliError;
use crate::input::ScenarioSource;
use crate::outdir::OutDir;
use crate::report::{Provenance, SweepRow, write_sweep_csv};

/// Most values one `--vary` may produce.
pub const MAX_VALUES_PER_KEY: usize = 100_000;
/// Most points a sweep may have.
pub const MAX_POINTS: usize = 1_000_000;

/// One `--vary KEY=START:STOP:STEP`: the key and its values, as TOML value texts.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    /// The key path.
    pub path: KeyPath,
    /// The values START, START + STEP, ..., as texts for the loader (integers stay integers).
    pub values: Vec<String>,
}

/// Digits after the decimal point of a plain decimal (`0.25` → 2); `None` with an exponent.
fn decimals(s: &str) -> Option<i32> {
    if s.contains(['e', 'E']) {
        return None;
    }
    Some(s.split_once('.').map_or(0, |(_, f)| f.len() as i32))
}

impl FromStr for Vary {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (key, range) = s.split_once('=').ok_or_else(|| {
            format!("`{s}` is not KEY=START:STOP:STEP (e.g. separation.offset_mm=0:60:5)")
        })?;
        let path: KeyPath = key.trim().parse().map_err(|e| format!("{e}"))?;
        let parts: Vec<&str> = range.split(':').map(str::trim).collect();
        let [start_s, stop_s, step_s] = parts[..] else {
            return Err(format!(
                "`{range}` is not START:STOP:STEP (three numbers separated by `:`)"
            ));
        };
        let num = |t: &str, what: &str| -> Result<f64, String> {
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{what} `{t}` of `{s}` is not a finite number"))
        };
        let (start, stop, step) = (
            num(start_s, "START")?,
            num(stop_s, "STOP")?,
            num(step_s, "STEP")?,
        );
        if step == 0.0 {
            return Err(format!("STEP of `{s}` is zero"));
        }
        let span = (stop - start) / step;
        if span < 0.0 {
            return Err(format!(
                "STEP {step} of `{s}` goes away from STOP (use a {} step)",
                if step > 0.0 { "negative" } else { "positive" }
            ));
        }
        // The last value is included when the steps land on STOP up to round-off.
        let n = (span * (1.0 + 1e-12) + 1e-9).floor() + 1.0;
        if n > MAX_VALUES_PER_KEY as f64 {
            return Err(format!(
                "`{s}` gives {n} values (at most {MAX_VALUES_PER_KEY} per key)"
            ));
        }
        let integers = [start_s, stop_s, step_s]
            .iter()
            .all(|t| t.parse::<i64>().is_ok());
        let round_to = match (decimals(start_s), decimals(step_s)) {
            (Some(a), Some(b)) => Some(a.max(b).min(15)),
            _ => None,
        };
        let values = (0..n as usize)
            .map(|i| {
                let v = start + i as f64 * step;
                if integers {
                    format!("{}", v.round() as i64)
                } else {
                    // Undo the round-off of start + i step for decimal inputs (0.1 + 2 * 0.1 is
                    // 0.30000000000000004, not 0.3).
                    let v = round_to.map_or(v, |d| {
                        let scale = 10f64.powi(d);
                        (v * scale).round() / scale
                    });
                    format!("{v:?}")
                }
            })
            .collect();
        Ok(Vary { path, values })
    }
}

/// The grid: every combination of the values, the last key changing fastest.
pub fn grid(vary: &[Vary]) -> Vec<Vec<String>> {
    let mut points: Vec<Vec<String>> = vec![Vec::new()];
    for v in vary {
        points = points
            .into_iter()
            .flat_map(|p| {
                v.values.iter().map(move |x| {
                    let mut q = p.clone();
                    q.push(x.clone());
                    q
                })
            })
            .collect();
    }
    points
}

fn point_overrides(
    base: &[Override],
    vary: &[Vary],
    point: &[String],
) -> Result<Vec<Override>, CliError> {
    let mut list = base.to_vec();
    for (v, value) in vary.iter().zip(point) {
        list.push(
            Override::new(&v.path.to_string(), value)
                .map_err(|e| CliError::Input(format!("--vary {}: {e}", v.path)))?
                .with_flag("--vary"),
        );
    }
    Ok(list)
}

/// Runs one point. A panic inside a phase (a bug, never expected) becomes this point's
/// status instead of ending the whole sweep.
fn run_point(
    spec: &sarasim::mission::MissionSpec,
    phases: &[sarasim::phase::PhaseName],
) -> Result<sarasim::mission::MissionResult, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        sarasim::mission::run(spec, phases).map_err(|e| e.to_string())
    }))
    .unwrap_or_else(|payload| {
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown".to_owned());
        Err(format!("internal error (panic): {what}"))
    })
}

/// A checked sweep, ready to run: the base scenario loads, the phases can run, the grid is
/// within [`MAX_POINTS`] and its first point's keys and value types load. `sarasim sweep` and
/// the Python package both run sweeps through it (check, then [`SweepPlan::run`]).
pub struct SweepPlan<'a> {
    source: &'a ScenarioSource,
    set: &'a [Override],
    vary: &'a [Vary],
    phases: Vec<sarasim::phase::PhaseName>,
    points: Vec<Vec<String>>,
}

impl<'a> SweepPlan<'a> {
    /// Checks the sweep of the grid of `vary` over `source` loaded with `set`. A key that is
    /// not in the schema, or a value of the wrong type, is wrong at every point: it is an
    /// input error here, not a table of identical failures.
    pub fn new(
        source: &'a ScenarioSource,
        set: &'a [Override],
        vary: &'a [Vary],
        requested_phases: &[sarasim::phase::PhaseName],
    ) -> Result<Self, CliError> {
        let total: f64 = vary.iter().map(|v| v.values.len() as f64).product();
        if total > MAX_POINTS as f64 {
            return Err(CliError::Input(format!(
                "the grid has {total} points (at most {MAX_POINTS})"
            )));
        }
        let base = source.load(set)?;
        let phases = select_phases(&base.spec, requested_phases)?;
        let points = grid(vary);
        if let Some(first) = points.first()
            && let Err(
                e @ (ScenarioError::Syntax(_)
                | ScenarioError::Schema(_)
                | ScenarioError::Override(_)),
            ) = source.load(&point_overrides(set, vary, first)?)
        {
            return Err(e.into());
        }
        Ok(SweepPlan {
            source,
            set,
            vary,
            phases,
            points,
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True for a grid without points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Runs every point in parallel on rayon's current pool; rows in grid order, so the table
    /// does not depend on the thread count. `tick` is called from the worker threads after
    /// every finished point.
    pub fn run(&self, tick: &(dyn Fn() + Sync)) -> Vec<SweepRow> {
        self.points
            .par_iter()
            .map(|point| {
                let outcome = point_overrides(self.set, self.vary, point)
                    .map_err(|e| e.to_string())
                    .and_then(|ov| self.source.load(&ov).map_err(|e| e.brief()))
                    .and_then(|s| {
                        // the table holds the summaries only, which do not depend on the rows
                        let mut spec = s.spec;
                        spec.summaries_only();
                        run_point(&spec, &self.phases)
                    });
                tick();
                SweepRow {
                    values: point.clone(),
                    outcome,
                }
            })
            .collect()
    }
}

/// Runs the sweep and writes (or prints) its table.
pub fn sweep(args: &SweepArgs) -> Result<(), CliError> {
    let source = ScenarioSource::read(&args.scenario)?;
    // the scenario's warnings (values outside their plausible range, ...), once
    source.warn(&args.set);
    let plan = SweepPlan::new(&source, &args.set, &args.vary, &args.phases)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn values(s: &str) -> Vec<String> {
        s.parse::<Vary>().unwrap().values
    }

    #[test]
    fn ranges_include_stop_and_keep_decimals_clean() {
        assert_eq!(values("a=0:60:20"), ["0", "20", "40", "60"]);
        assert_eq!(values("a=0:1:0.1").len(), 11);
        assert_eq!(values("a=0:1:0.1")[3], "0.3");
        assert_eq!(values("a=0.5:0.2:-0.1"), ["0.5", "0.4", "0.3", "0.2"]);
        assert_eq!(values("a=1:2:5"), ["1"]);
        assert_eq!(values("a=1e-3:3e-3:1e-3").len(), 3);
    }

    #[test]
    fn malformed_ranges_are_rejected() {
        for s in [
            "a",
            "a=1:2",
            "a=1:2:0",
            "a=2:1:1",
            "a=x:1:1",
            "a..b=1:2:1",
            "a=nan:1:1",
        ] {
            assert!(s.parse::<Vary>().is_err(), "{s}");
        }
    }

    #[test]
    fn grid_is_row_major_with_the_last_key_fastest() {
        let g = grid(&["a=1:2:1".parse().unwrap(), "b=10:30:10".parse().unwrap()]);
        let flat: Vec<String> = g.iter().map(|p| p.join(",")).collect();
        assert_eq!(flat, ["1,10", "1,20", "1,30", "2,10", "2,20", "2,30"]);
    }
}
