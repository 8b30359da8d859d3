//! Output formats, without file I/O: summaries as JSON values, histories and sweep tables as
//! CSV into any `io::Write`. Shared by every subcommand that reports results.
//!
//! Conventions:
//! - JSON: one object per phase keyed by phase name, in flight order, holding the phase's
//!   summary scalars in the order the phase produced them (unit-suffixed keys); NaN and
//!   infinities become `null`. A `provenance` object says what produced the numbers.
//! - CSV: a header row of unit-suffixed column names, then one row per sample; numbers in the
//!   shortest form that reads back to the same `f64`; NaN as an empty cell.

use std::io::{self, Write};

use sarasim::History;
use sarasim::Summary;
use sarasim::campaign::runner::SOLVER_PREFIX;
use sarasim::mission::MissionResult;
use sarasim::scenario::Override;
use serde_json::{Map, Value, json};

use crate::input::ScenarioSource;

/// Where a set of results came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Provenance {
    /// sarasim version.
    pub version: String,
    /// The scenario path as given.
    pub scenario_path: String,
    /// SHA-256 of the scenario file's bytes, hex.
    pub scenario_sha256: String,
    /// The `--set` overrides, as given, in order.
    pub overrides: Vec<String>,
    /// The files the scenario read (the scenarios it extends, its aerodynamic tables): name
    /// relative to the scenario's directory and SHA-256 of the text.
    pub scenario_files: Vec<(String, String)>,
}

impl Provenance {
    /// Provenance of results computed from `source` with `overrides`.
    pub fn new(source: &ScenarioSource, overrides: &[Override]) -> Self {
        Self {
            version: env!("CARGO_PKG_VERSION").to_owned(),
            scenario_path: source.name(),
            scenario_sha256: source.sha256.clone(),
            overrides: overrides.iter().map(|o| o.raw.clone()).collect(),
            scenario_files: source.files_read(),
        }
    }

    /// As a JSON object.
    pub fn to_json(&self) -> Value {
        json!({
            "sarasim_version": self.version,
            "scenario": self.scenario_path,
            "scenario_sha256": self.scenario_sha256,
            "scenario_files": self
                .scenario_files
                .iter()
                .map(|(name, sha256)| json!({ "name": name, "sha256": sha256 }))
                .collect::<Vec<_>>(),
            "overrides": self.overrides,
        })
    }
}

/// A finite number as JSON, anything else as `null`.
pub fn number(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number)
}

/// A summary as a JSON object, keys in the phase's order.
pub fn summary_object(summary: &Summary) -> Map<String, Value> {
    summary
        .entries()
        .iter()
        .map(|e| (e.key.clone(), number(e.value)))
        .collect()
}

/// The whole `summary.json` document: one object per phase that ran (flight order), the
/// phases' warnings (`"phase: message"`), the integrator's work per phase (`solver`, kept
/// apart from the physical results) and the provenance.
pub fn summary_json(result: &MissionResult, provenance: &Provenance) -> Value {
    let mut doc = Map::new();
    for r in &result.phases {
        doc.insert(
            r.phase.to_string(),
            Value::Object(summary_object(&r.summary)),
        );
    }
    let warnings: Vec<Value> = result
        .phases
        .iter()
        .flat_map(|r| {
            r.warnings
                .iter()
                .map(move |w| Value::from(format!("{}: {w}", r.phase)))
        })
        .collect();
    doc.insert("warnings".to_owned(), Value::Array(warnings));
    doc.insert("solver".to_owned(), solver_json(result));
    doc.insert("provenance".to_owned(), provenance.to_json());
    Value::Object(doc)
}

/// The integrator's work per phase (`{"entry": {"rhs_evaluations": 2790}, ...}`): solver
/// diagnostics, kept apart from the phases' physical results.
pub fn solver_json(result: &MissionResult) -> Value {
    let mut doc = Map::new();
    for r in &result.phases {
        doc.insert(
            r.phase.to_string(),
            Value::Object(summary_object(&r.solver.to_summary())),
        );
    }
    Value::Object(doc)
}

/// Adds the scenario's load-time warnings (a value outside its plausible range, a key the
/// chosen model ignores) to `doc`'s `warnings`, as `"scenario: `key`: message"`, before the
/// phases' own.
pub fn add_scenario_warnings(doc: &mut Value, warnings: &[sarasim::scenario::Diagnostic]) {
    if let Some(Value::Array(list)) = doc.get_mut("warnings") {
        let scenario = warnings.iter().map(|w| {
            let key = w.key_path.as_deref().unwrap_or_default();
            Value::from(format!("scenario: `{key}`: {}", w.message))
        });
        let phases = std::mem::take(list);
        list.extend(scenario);
        list.extend(phases);
    }
}

/// A number for a CSV cell: the shortest text that reads back to the same `f64` (`{:?}`,
/// which switches to exponent notation for very large and small magnitudes); NaN (and the
/// infinities, which no summary should hold) as an empty cell.
pub fn csv_number(v: f64) -> String {
    if v.is_finite() {
        format!("{v:?}")
    } else {
        String::new()
    }
}

/// Writes `history` as CSV: its column names, then one row per sample.
pub fn write_history_csv<W: Write>(history: &History, w: W) -> io::Result<()> {
    let mut out = csv::Writer::from_writer(w);
    out.write_record(history.columns())
        .map_err(io::Error::other)?;
    let mut cells: Vec<String> = Vec::with_capacity(history.columns().len());
    for row in history.rows() {
        cells.clear();
        cells.extend(row.iter().map(|v| csv_number(*v)));
        out.write_record(&cells).map_err(io::Error::other)?;
    }
    out.flush()
}

/// The columns of `mission.csv`: mission time, the phase, the time since the phase began, then
/// the quantities every phase's history has, under the same names.
pub const MISSION_COLUMNS: [&str; 10] = [
    "t_s",
    "phase",
    "t_phase_s",
    "altitude_m",
    "downrange_m",
    "velocity_m_s",
    "flight_path_deg",
    "pitch_deg",
    "aoa_deg",
    "pitch_rate_rad_s",
];

/// Writes the whole flight as one CSV table ([`MISSION_COLUMNS`], then `latitude_deg` and
/// `longitude_deg` when the flight has a site): every history row of every phase, in flight
/// order. A phase boundary appears twice, as the last row of one phase and the first of the
/// next. `t_phase_s` counts from the phase's `mission_time_start_s` (its first row when the
/// summary lacks it); a column a phase does not record is an empty cell.
pub fn write_mission_csv<W: Write>(result: &MissionResult, w: W) -> io::Result<()> {
    let mut out = csv::Writer::from_writer(w);
    let mut columns: Vec<&str> = MISSION_COLUMNS.to_vec();
    let geo = [
        sarasim::mission::geo::LATITUDE_COLUMN,
        sarasim::mission::geo::LONGITUDE_COLUMN,
    ];
    if result
        .phases
        .iter()
        .any(|r| r.history.column_index(geo[0]).is_some())
    {
        columns.extend(geo);
    }
    out.write_record(&columns).map_err(io::Error::other)?;
    let mut cells: Vec<String> = Vec::with_capacity(columns.len());
    for r in &result.phases {
        let h = &r.history;
        let Some(t) = h.column_index("t_s") else {
            continue;
        };
        let index: Vec<Option<usize>> = columns[3..].iter().map(|c| h.column_index(c)).collect();
        let t0 = r
            .summary
            .get(sarasim::mission::MISSION_TIME_START)
            .filter(|v| v.is_finite())
            .or_else(|| h.row(0).map(|row| row[t]))
            .unwrap_or(f64::NAN);
        for row in h.rows() {
            cells.clear();
            cells.push(csv_number(row[t]));
            cells.push(r.phase.to_string());
            cells.push(csv_number(row[t] - t0));
            cells.extend(
                index
                    .iter()
                    .map(|j| j.map_or(String::new(), |j| csv_number(row[j]))),
            );
            out.write_record(&cells).map_err(io::Error::other)?;
        }
    }
    out.flush()
}

pub use sarasim::campaign::sweep::SweepRow;

/// The `phase.key` columns of every summary scalar over the successful rows, in the order
/// they first appear, then the integrator's work as `solver.phase.key`.
pub fn summary_columns(rows: &[SweepRow]) -> Vec<String> {
    let mut cols: Vec<String> = Vec::new();
    let mut solver: Vec<String> = Vec::new();
    for row in rows {
        if let Ok(result) = &row.outcome {
            for r in &result.phases {
                for e in r.summary.entries() {
                    let name = format!("{}.{}", r.phase, e.key);
                    if !cols.contains(&name) {
                        cols.push(name);
                    }
                }
                for e in r.solver.to_summary().entries() {
                    let name = format!("{SOLVER_PREFIX}{}.{}", r.phase, e.key);
                    if !solver.contains(&name) {
                        solver.push(name);
                    }
                }
            }
        }
    }
    cols.extend(solver);
    cols
}

/// The value of a [`summary_columns`] column in `result`.
pub fn summary_value(result: &MissionResult, column: &str) -> Option<f64> {
    let (solver, column) = match column.strip_prefix(SOLVER_PREFIX) {
        Some(rest) => (true, rest),
        None => (false, column),
    };
    let (phase, key) = column.split_once('.').unwrap_or((column, ""));
    let r = result.phases.iter().find(|r| r.phase.as_str() == phase)?;
    if solver {
        r.solver.to_summary().get(key)
    } else {
        r.summary.get(key)
    }
}

/// Writes a sweep table: the varied keys, every summary scalar as `phase.key`, and `status`
/// (`ok` or the error). A failed point has empty result cells.
pub fn write_sweep_csv<W: Write>(keys: &[String], rows: &[SweepRow], w: W) -> io::Result<()> {
    let cols = summary_columns(rows);
    let mut out = csv::Writer::from_writer(w);
    let header: Vec<&str> = keys
        .iter()
        .chain(cols.iter())
        .map(String::as_str)
        .chain(std::iter::once("status"))
        .collect();
    out.write_record(&header).map_err(io::Error::other)?;
    for row in rows {
        let mut cells: Vec<String> = row.values.clone();
        match &row.outcome {
            Ok(result) => {
                for c in &cols {
                    let v = summary_value(result, c);
                    cells.push(v.map_or(String::new(), csv_number));
                }
                cells.push("ok".to_owned());
            }
            Err(message) => {
                cells.extend(cols.iter().map(|_| String::new()));
                // One line per cell keeps the file friendly to line-oriented tools.
                cells.push(message.replace('\n', " | "));
            }
        }
        out.write_record(&cells).map_err(io::Error::other)?;
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use sarasim::FlightState;
    use sarasim::phase::{PhaseName, PhaseResult};

    fn result() -> MissionResult {
        let mut h = History::new(&["t_s", "altitude_m"]);
        h.push(&[0.0, 1e5]);
        h.push(&[0.5, f64::NAN]);
        let mut s = Summary::new();
        s.set("apogee_m", 2.5e5);
        s.set("time_missing_s", f64::NAN);
        MissionResult {
            phases: vec![PhaseResult {
                phase: PhaseName::Coast,
                history: h,
                summary: s,
                end: FlightState::default(),
                warnings: vec!["booster near".into()],
                solver: sarasim::phase::SolverStats {
                    rhs_evaluations: 42,
                },
            }],
        }
    }

    #[test]
    fn summary_json_has_phases_nulls_and_provenance() {
        let p = Provenance {
            version: "9".into(),
            scenario_path: "s.toml".into(),
            scenario_sha256: "ab".into(),
            overrides: vec!["a=1".into()],
            scenario_files: vec![("base.toml".into(), "cd".into())],
        };
        let v = summary_json(&result(), &p);
        assert_eq!(v["provenance"]["scenario_files"][0]["name"], "base.toml");
        assert_eq!(v["coast"]["apogee_m"].as_f64(), Some(2.5e5));
        assert!(v["coast"]["time_missing_s"].is_null());
        assert_eq!(v["warnings"][0], "coast: booster near");
        assert_eq!(v["provenance"]["overrides"][0], "a=1");
        let keys: Vec<_> = v.as_object().unwrap().keys().cloned().collect();
        assert_eq!(keys, ["coast", "warnings", "solver", "provenance"]);
        // the solver's work is apart from the physical results
        assert!(v["coast"].get("rhs_evaluations").is_none());
        assert_eq!(v["solver"]["coast"]["rhs_evaluations"].as_f64(), Some(42.0));
    }

    #[test]
    fn history_csv_round_trips_and_blanks_nan() {
        let mut buf = Vec::new();
        write_history_csv(&result().phases[0].history, &mut buf).unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert_eq!(text, "t_s,altitude_m\n0.0,100000.0\n0.5,\n");
        let x = 0.1 + 0.2;
        assert_eq!(csv_number(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
        assert_eq!(csv_number(1e-300), "1e-300");
    }

    #[test]
    fn sweep_csv_keeps_failed_points_as_rows() {
        let rows = vec![
            SweepRow {
                values: vec!["0".into()],
                outcome: Ok(result()),
            },
            SweepRow {
                values: vec!["5".into()],
                outcome: Err("coast phase: bad, really\nbad".into()),
            },
        ];
        let mut buf = Vec::new();
        write_sweep_csv(&["x.y".into()], &rows, &mut buf).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let lines: Vec<_> = text.lines().collect();
        assert_eq!(
            lines[0],
            "x.y,coast.apogee_m,coast.time_missing_s,solver.coast.rhs_evaluations,status"
        );
        assert_eq!(lines[1], "0,250000.0,,42.0,ok");
        assert_eq!(lines[2], "5,,,,\"coast phase: bad, really | bad\"");
    }
}
