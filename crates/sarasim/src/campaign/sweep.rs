//! Sweeps: a grid of runs over one scenario, each point the scenario loaded with the user's
//! overrides plus one value per varied key (`--vary KEY=START:STOP:STEP`), flown in parallel and
//! collected in grid order (so the table does not depend on the thread count).
//!
//! `sarasim sweep` and the Python package's `sarasim.sweep` both run through [`SweepPlan`]:
//! [`SweepPlan::new`] checks the sweep once (the grid's size, the base scenario, the phases,
//! the first point's keys and value types), [`SweepPlan::run`] flies it.

use std::str::FromStr;

use rayon::prelude::*;

use super::runner::Files;
use crate::mission::{self, MissionResult};
use crate::phase::PhaseName;
use crate::scenario::{KeyPath, Override, Scenario, ScenarioError, load_str_with};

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

/// The overrides of one point: the user's, then one per varied key (the varied value wins).
fn point_overrides(
    base: &[Override],
    vary: &[Vary],
    point: &[String],
) -> Result<Vec<Override>, String> {
    let mut list = base.to_vec();
    for (v, value) in vary.iter().zip(point) {
        list.push(
            Override::new(&v.path.to_string(), value)
                .map_err(|e| format!("--vary {}: {e}", v.path))?
                .with_flag("--vary"),
        );
    }
    Ok(list)
}

/// Flies one point. A panic inside a phase (a bug, never expected) becomes this point's
/// status instead of ending the whole sweep.
fn run_point(spec: &mission::MissionSpec, phases: &[PhaseName]) -> Result<MissionResult, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        mission::run(spec, phases).map_err(|e| e.to_string())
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

/// One point of a sweep: the values of the varied keys (as given to the loader) and what the
/// run gave.
#[derive(Debug)]
pub struct SweepRow {
    /// One value text per varied key.
    pub values: Vec<String>,
    /// The results, or the error message.
    pub outcome: Result<MissionResult, String>,
}

/// What a sweep is: the scenario text, the user's overrides, the varied keys and the files the
/// scenario may name.
#[derive(Clone, Debug, Default)]
pub struct SweepSpec {
    /// The scenario file's text.
    pub text: String,
    /// Its name in messages (the file path).
    pub origin: String,
    /// The user's `--set` overrides, applied at every point before the varied values.
    pub overrides: Vec<Override>,
    /// The varied keys and their values.
    pub vary: Vec<Vary>,
    /// Access to the files the scenario names (read once, the same text for every point).
    pub files: Files,
}

/// Why a sweep cannot start.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The grid has more than [`MAX_POINTS`] points, or a varied value is not a valid override.
    #[error("{0}")]
    Grid(String),
    /// The scenario does not load, or a varied key or value is wrong at every point.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}

/// Fails when the grid of `vary` has more than [`MAX_POINTS`] points (checked before anything
/// is loaded or allocated).
pub fn check_grid_size(vary: &[Vary]) -> Result<(), SweepError> {
    let total: f64 = vary.iter().map(|v| v.values.len() as f64).product();
    if total > MAX_POINTS as f64 {
        return Err(SweepError::Grid(format!(
            "the grid has {total} points (at most {MAX_POINTS})"
        )));
    }
    Ok(())
}

/// A checked sweep, ready to run.
#[derive(Debug)]
pub struct SweepPlan {
    spec: SweepSpec,
    phases: Vec<PhaseName>,
    points: Vec<Vec<String>>,
}

impl SweepPlan {
    /// The base scenario (the user's overrides applied, no varied value): what the caller
    /// selects the phases from and warns about.
    pub fn base(spec: &SweepSpec) -> Result<Scenario, ScenarioError> {
        let read = |name: &str| spec.files.read(name);
        load_str_with(&spec.text, &spec.origin, &spec.overrides, &read)
    }

    /// Checks the sweep of `spec` over `phases` (chosen from [`SweepPlan::base`]): the grid is
    /// within [`MAX_POINTS`] and its first point's keys and value types load. A key that is
    /// not in the schema, or a value of the wrong type, is wrong at every point: it is an
    /// error here, not a table of identical failures.
    pub fn new(spec: SweepSpec, phases: Vec<PhaseName>) -> Result<Self, SweepError> {
        check_grid_size(&spec.vary)?;
        let points = grid(&spec.vary);
        if let Some(first) = points.first() {
            let ov =
                point_overrides(&spec.overrides, &spec.vary, first).map_err(SweepError::Grid)?;
            let read = |name: &str| spec.files.read(name);
            if let Err(
                e @ (ScenarioError::Syntax(_)
                | ScenarioError::Schema(_)
                | ScenarioError::Override(_)),
            ) = load_str_with(&spec.text, &spec.origin, &ov, &read)
            {
                return Err(e.into());
            }
        }
        Ok(SweepPlan {
            spec,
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

    /// The varied keys, in grid order (the first changes slowest).
    pub fn keys(&self) -> Vec<String> {
        self.spec.vary.iter().map(|v| v.path.to_string()).collect()
    }

    /// Runs every point in parallel on rayon's current pool; rows in grid order, so the table
    /// does not depend on the thread count. `tick` is called from the worker threads after
    /// every finished point.
    pub fn run(&self, tick: &(dyn Fn() + Sync)) -> Vec<SweepRow> {
        let read = |name: &str| self.spec.files.read(name);
        self.points
            .par_iter()
            .map(|point| {
                let outcome = point_overrides(&self.spec.overrides, &self.spec.vary, point)
                    .and_then(|ov| {
                        load_str_with(&self.spec.text, &self.spec.origin, &ov, &read)
                            .map_err(|e| e.brief())
                    })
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

#[cfg(test)]
mod tests {
    use super::*;

    fn values(s: &str) -> Vec<String> {
        s.parse::<Vary>().unwrap().values
    }

    const SARA: &str = include_str!("../../../../scenarios/sara.toml");

    fn spec(vary: &[&str]) -> SweepSpec {
        SweepSpec {
            text: SARA.to_owned(),
            origin: "sara.toml".to_owned(),
            overrides: Vec::new(),
            vary: vary.iter().map(|v| v.parse().unwrap()).collect(),
            files: Files::none(),
        }
    }

    #[test]
    fn a_sweep_flies_each_point_with_its_value_in_grid_order() {
        let spec = spec(&[
            "platform.mass_kg=280:320:40",
            "separation.offset_mm=0:20:20",
        ]);
        let plan = SweepPlan::new(spec, vec![PhaseName::Separation]).unwrap();
        assert_eq!(plan.len(), 4);
        let rows = plan.run(&|| {});
        let values: Vec<String> = rows.iter().map(|r| r.values.join(",")).collect();
        assert_eq!(values, ["280,0", "280,20", "320,0", "320,20"]);
        // The heavier platform leaves the booster more slowly (momentum balance of eq 3):
        // each point flew with its own mass, not the base one.
        let v = |i: usize| {
            rows[i].outcome.as_ref().unwrap().phases[0]
                .summary
                .get("v_p_m_s")
                .unwrap()
        };
        assert!(v(2) < v(0), "{} {}", v(2), v(0));
        assert!(v(3) < v(1), "{} {}", v(3), v(1));
    }

    #[test]
    fn a_key_outside_the_schema_fails_the_sweep_before_it_runs() {
        let err = SweepPlan::new(
            spec(&["platform.mass_lb=1:2:1"]),
            vec![PhaseName::Separation],
        )
        .unwrap_err();
        assert!(
            matches!(err, SweepError::Scenario(ScenarioError::Schema(_))),
            "{err}"
        );
        let err = check_grid_size(&spec(&["a=0:2000:1", "b=0:2000:1"]).vary).unwrap_err();
        assert!(err.to_string().contains("at most 1000000"), "{err}");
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
