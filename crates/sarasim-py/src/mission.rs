//! `sarasim.Mission`: the results of one run, as the CLI's summary.json and CSVs.

use std::path::PathBuf;

use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sarasim::mission::{MissionResult, MissionSummary, Requirements, StartSource, evaluate};
use sarasim::phase::PhaseName;
use sarasim::scenario::Override;
use sarasim_cli::commands::run::run_summary_json;
use sarasim_cli::input::ScenarioSource;
use sarasim_cli::mission_report::write_plots;
use sarasim_cli::outdir::OutDir;
use sarasim_cli::output::write_run_outputs_with;
use sarasim_cli::report::{Provenance, summary_json, write_history_csv};
use serde_json::Value;

use crate::convert::{Column, columns_to_dict, data_frame, json_to_py};
use crate::errors::cli_error;

/// The results of Scenario.run: every phase's time history and summary, the mission's figures
/// and the requirement checks, the same numbers (bit for bit) as the CLI's summary.json and
/// PHASE.csv for the same scenario and overrides.
#[pyclass(module = "sarasim", frozen)]
pub struct Mission {
    result: MissionResult,
    /// summary.json as the CLI writes it.
    doc: Value,
}

impl Mission {
    /// The results of `result` with the CLI's summary.json document (the mission block and
    /// the requirement checks only when at least one phase finished).
    pub fn new(
        result: MissionResult,
        source: &ScenarioSource,
        set: &[Override],
        requirements: &Requirements,
        warnings: &[sarasim::scenario::Diagnostic],
        starts: &[(PhaseName, StartSource)],
    ) -> Self {
        let provenance = Provenance::new(source, set);
        let doc = if result.phases.is_empty() {
            summary_json(&result, &provenance)
        } else {
            let summary = MissionSummary::of(&result);
            let checks = evaluate(requirements, &result);
            let ran: Vec<(PhaseName, StartSource)> = starts
                .iter()
                .filter(|(p, _)| result.phases.iter().any(|r| r.phase == *p))
                .copied()
                .collect();
            run_summary_json(&result, &provenance, warnings, &summary, &checks, &ran)
        };
        Mission { result, doc }
    }

    /// True when no phase finished.
    pub fn is_empty(&self) -> bool {
        self.result.phases.is_empty()
    }

    fn phase_result(&self, phase: &str) -> PyResult<&sarasim::phase::PhaseResult> {
        let name: PhaseName = phase
            .parse()
            .map_err(|e: sarasim::phase::UnknownPhase| PyValueError::new_err(e.to_string()))?;
        self.result
            .phases
            .iter()
            .find(|r| r.phase == name)
            .ok_or_else(|| {
                PyKeyError::new_err(format!(
                    "the {name} phase did not run (ran: {})",
                    self.phase_list().join(", ")
                ))
            })
    }

    fn phase_list(&self) -> Vec<&'static str> {
        self.result
            .phases
            .iter()
            .map(|r| r.phase.as_str())
            .collect()
    }

    fn block(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyAny>> {
        json_to_py(py, self.doc.get(key).unwrap_or(&Value::Null))
    }
}

#[pymethods]
impl Mission {
    /// The phases that ran, in flight order (list of str).
    #[getter]
    fn phases(&self) -> Vec<&'static str> {
        self.phase_list()
    }

    /// summary.json as a nested dict, exactly as the CLI writes it: one dict per phase of its
    /// summary scalars (unit-suffixed keys: summary["descent"]["velocity_splashdown_m_s"] in
    /// m/s), "warnings", "mission", "requirements" and "provenance". Numbers are floats with
    /// the CLI's bits; an undefined value (NaN) is None, as JSON's null.
    #[getter]
    fn summary(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        json_to_py(py, &self.doc)
    }

    /// The mission's figures (summary["mission"]): flight_time_s, time below 1e-4 and 1e-5 g,
    /// max_g_m, the largest axial and lateral load factors (g), the angle of attack at
    /// deployment (deg), the splashdown speed (m/s) and range (m), and the phase of each.
    #[getter]
    fn mission(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.block(py, "mission")
    }

    /// The phases' warnings, "phase: message" (list of str).
    #[getter]
    fn warnings(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.block(py, "warnings")
    }

    /// The [requirements] checks (summary["requirements"]): one dict per requirement with
    /// name, output (the "phase.key" or "mission.key" it bounds), sense ("max" or "min"),
    /// limit, value, unit (the four shorthands'; angles in deg), verdict ("met", "violated",
    /// "not evaluated"), phase and time_s.
    #[getter]
    fn requirements(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.block(py, "requirements")
    }

    /// The time history of one phase: a dict of numpy float64 arrays keyed by the CSV's
    /// unit-suffixed column names (t_s, altitude_m, ...), one element per sample; NaN where
    /// the CSV has an empty cell. Raises KeyError when the phase did not run.
    fn history<'py>(&self, py: Python<'py>, phase: &str) -> PyResult<Bound<'py, PyDict>> {
        let h = &self.phase_result(phase)?.history;
        let columns = h
            .columns()
            .iter()
            .enumerate()
            .map(|(j, name)| {
                let values = h.rows().map(|row| row[j]).collect();
                (name.clone(), Column::Float(values))
            })
            .collect();
        columns_to_dict(py, columns)
    }

    /// history(phase) as a pandas DataFrame (needs pandas, an optional dependency).
    fn to_pandas<'py>(&self, py: Python<'py>, phase: &str) -> PyResult<Bound<'py, PyAny>> {
        data_frame(py, self.history(py, phase)?)
    }

    /// The CLI's PHASE.csv text for one phase (header of unit-suffixed names, numbers in
    /// the shortest form that reads back to the same float).
    fn history_csv(&self, phase: &str) -> PyResult<String> {
        let mut buf = Vec::new();
        write_history_csv(&self.phase_result(phase)?.history, &mut buf)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        String::from_utf8(buf).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The CLI's summary.json text (pretty JSON and a final newline).
    fn summary_json(&self) -> PyResult<String> {
        serde_json::to_string_pretty(&self.doc)
            .map(|s| s + "\n")
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// Writes what `sarasim run --out DIR` writes: DIR/summary.json, one DIR/PHASE.csv per
    /// phase and, with plots=True, the plots in DIR/plots/ (SVG and PNG). As for the CLI, the
    /// directory belongs to one writer at a time, what an earlier sarasim run wrote there is
    /// removed first, and a non-empty directory that is not a sarasim output is refused
    /// (ScenarioError) unless force=True. Every file is written whole or not at all. Returns
    /// the paths written (list of str).
    #[pyo3(signature = (out_dir, plots=true, force=false))]
    fn write(
        &self,
        py: Python<'_>,
        out_dir: PathBuf,
        plots: bool,
        force: bool,
    ) -> PyResult<Vec<String>> {
        let written = py
            .detach(|| {
                let out = OutDir::claim(&out_dir, "run", force)?;
                out.clear_previous(&[])?;
                let mut w = write_run_outputs_with(&out, &self.result, &self.doc)?;
                if plots {
                    w.extend(write_plots(
                        &out,
                        &self.result,
                        sarasim_cli::plots::PlotFormats::Both,
                    )?);
                }
                out.finish()?;
                Ok(w)
            })
            .map_err(|e| cli_error(py, e))?;
        Ok(written.iter().map(|p| p.display().to_string()).collect())
    }

    fn __repr__(&self) -> String {
        format!("<sarasim.Mission phases={:?}>", self.phase_list())
    }
}
