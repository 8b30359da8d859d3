//! `sarasim` for Python: the flight-dynamics library and the CLI's shaping of its results
//! (summary.json, CSVs, sweep tables, campaign statistics), bound with PyO3. Nothing is
//! computed here that the library or the CLI's library does not already compute: this crate
//! converts arguments and results and releases the GIL while Rust runs.
//!
//! The Python package is `crates/sarasim-py/python/sarasim` (docstrings of the pure-Python
//! parts, type stubs); this extension module is `sarasim._sarasim`.

mod campaign;
mod convert;
mod errors;
mod mission;

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use sarasim::phase::PhaseName;
use sarasim::scenario::Override;
use sarasim_cli::commands::{phase_starts, select_phases};
use sarasim_cli::input::ScenarioSource;

use crate::convert::{json_to_py, value_text};
use crate::errors::{cli_error, input_error, scenario_error, simulation_error};
use crate::mission::Mission;

/// The name that stands for a scenario given as text in messages and provenance.
const TEXT_ORIGIN: &str = "<string>";

/// A loaded, validated scenario: the TOML text, the `set=` overrides applied to it, and the
/// model parameters in SI units. Made by `sarasim.load`; immutable (load again with other
/// overrides, or pass `set=` to `sweep` and `montecarlo`).
#[pyclass(module = "sarasim", frozen)]
pub struct Scenario {
    pub(crate) source: ScenarioSource,
    pub(crate) set: Vec<Override>,
    pub(crate) loaded: sarasim::scenario::Scenario,
}

impl Scenario {
    /// The overrides of this scenario followed by `extra` (which win).
    pub(crate) fn overrides_with(
        &self,
        py: Python<'_>,
        extra: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Vec<Override>> {
        let mut list = self.set.clone();
        list.extend(overrides(py, extra)?);
        Ok(list)
    }
}

/// Parses phase names (the paper's program names work too) into flight order.
pub(crate) fn phase_names(py: Python<'_>, phases: Option<Vec<String>>) -> PyResult<Vec<PhaseName>> {
    phases
        .unwrap_or_default()
        .iter()
        .map(|p| {
            p.parse::<PhaseName>()
                .map_err(|e| input_error(py, &e.to_string(), None))
        })
        .collect()
}

#[pymethods]
impl Scenario {
    /// Flies the phases (default: every phase the scenario configures, in flight order; names
    /// as in the CLI's --phase, e.g. ["separation", "coast"]) and returns a Mission. The GIL is
    /// released while the phases run. Raises SimulationError (with .phase, .time_s, .state and
    /// .partial, the phases that finished) when a phase fails, ScenarioError for a phase the
    /// scenario does not configure.
    #[pyo3(signature = (phases=None))]
    fn run(&self, py: Python<'_>, phases: Option<Vec<String>>) -> PyResult<Mission> {
        let requested = phase_names(py, phases)?;
        let phases = select_phases(&self.loaded.spec, &requested).map_err(|e| cli_error(py, e))?;
        let starts = phase_starts(&self.loaded.spec, &phases).map_err(|e| cli_error(py, e))?;
        let (result, failure) = py.detach(|| {
            sarasim::mission::run_partial(&self.loaded.spec, &phases, &self.loaded.mission)
        });
        if failure.is_none() {
            // A [[requirements.limits]] output its phase does not report, as `sarasim run`.
            sarasim::mission::requirements::check_outputs(&self.loaded.requirements, &result)
                .map_err(|e| input_error(py, &e, None))?;
        }
        let mission = Mission::new(
            result,
            &self.source,
            &self.set,
            &self.loaded.requirements,
            &self.loaded.warnings,
            &starts,
        );
        match failure {
            None => Ok(mission),
            Some(error) => {
                let partial = if mission.is_empty() {
                    None
                } else {
                    Some(Py::new(py, mission)?.into_any())
                };
                Err(simulation_error(py, &error, partial))
            }
        }
    }

    /// The phases the scenario configures, in flight order (list of str).
    #[getter]
    fn phases(&self) -> Vec<&'static str> {
        self.loaded
            .spec
            .configured_phases()
            .iter()
            .map(|p| p.as_str())
            .collect()
    }

    /// The file the scenario was read from, as given, or "<string>" for a text.
    #[getter]
    fn origin(&self) -> String {
        self.source.name()
    }

    /// The scenario's TOML text (without the overrides).
    #[getter]
    fn text(&self) -> &str {
        &self.source.text
    }

    /// SHA-256 of the scenario file's bytes, hex (as in summary.json's provenance).
    #[getter]
    fn sha256(&self) -> &str {
        &self.source.sha256
    }

    /// The overrides applied, as the CLI's KEY=VALUE texts, in order (list of str).
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.set.iter().map(|o| o.raw.clone()).collect()
    }

    /// The dispersed keys of the scenario's [[dispersions]] (list of str; empty when none).
    #[getter]
    fn dispersions(&self) -> Vec<String> {
        self.loaded
            .dispersions
            .iter()
            .map(|d| d.key.to_string())
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "<sarasim.Scenario {} phases={:?} overrides={:?}>",
            self.source.name(),
            self.phases(),
            self.overrides()
        )
    }
}

/// `set=` as overrides (attributed to `set` in messages), in the dict's order.
fn overrides(py: Python<'_>, set: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<Override>> {
    let Some(set) = set else {
        return Ok(Vec::new());
    };
    set.iter()
        .map(|(k, v)| {
            let key: String = k.extract()?;
            let value = value_text(&v)?;
            Override::new(&key, &value)
                .map(|o| o.with_flag("set"))
                .map_err(|e| {
                    let err = input_error(py, &format!("set={{{key:?}: ...}}: {e}"), None);
                    let _ = err.value(py).setattr("kind", "override");
                    let _ = err.value(py).setattr("key", key.clone());
                    err
                })
        })
        .collect()
}

/// Loads and validates a scenario: the same loader, overrides and located errors as the CLI.
///
/// source: a path (str or os.PathLike) to a TOML file, or the TOML text itself (a str that
/// holds a line break). Files the scenario names (aerodynamic tables) are read relative to the
/// file's directory (the current directory for a text).
/// set: overrides {"separation.offset_mm": 35, "aero.model": "table"}: a str is the CLI's
/// --set VALUE text (TOML; a bare word is a string), other values are written as TOML.
///
/// Raises ScenarioError (with .path, .line, .column, .key) for a scenario that does not load,
/// FileNotFoundError for a missing file.
#[pyfunction]
#[pyo3(signature = (source, set=None))]
fn load(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    set: Option<&Bound<'_, PyDict>>,
) -> PyResult<Scenario> {
    let text_given = source
        .cast::<PyString>()
        .ok()
        .map(|s| s.extract::<String>())
        .transpose()?
        .filter(|s| s.contains('\n'));
    let source = match text_given {
        Some(text) => ScenarioSource::from_text(PathBuf::from(TEXT_ORIGIN), text),
        None => {
            let path: PathBuf = py
                .import("os")?
                .call_method1("fspath", (source,))?
                .extract()
                .map_err(|_| PyValueError::new_err("source must be a path or a TOML text"))?;
            if !path.exists() {
                return Err(pyo3::exceptions::PyFileNotFoundError::new_err((
                    2,
                    "scenario file not found",
                    path.display().to_string(),
                )));
            }
            ScenarioSource::read(&path)
                .map_err(|e| input_error(py, &e.to_string(), Some(&path.display().to_string())))?
        }
    };
    let set = overrides(py, set)?;
    // files the scenario names: relative to its directory ("<string>" has none: the current one)
    let loaded = py
        .detach(|| source.load(&set))
        .map_err(|e| scenario_error(py, &e))?;
    Ok(Scenario {
        source,
        set,
        loaded,
    })
}

/// Runs every validation check live (the analytic checks of the models and the paper's
/// claims), as `sarasim validate --json`: a dict {"checks": [{"id", "kind", "claim",
/// "reference", "value", "tolerance", "status", "reason", "section"}, ...], "counts": {"pass",
/// "fail", "not reproducible", "analytic failures"}}. Raises nothing for a failed check: read
/// counts["analytic failures"]. Takes a few seconds; the GIL is released meanwhile.
#[pyfunction]
fn validate(py: Python<'_>) -> PyResult<Py<PyAny>> {
    let report = py.detach(sarasim::validate::run);
    let doc = sarasim_cli::commands::validate::report_json(&report);
    json_to_py(py, &doc)
}

/// The compiled part of the `sarasim` package.
#[pymodule]
fn _sarasim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Scenario>()?;
    m.add_class::<Mission>()?;
    m.add_class::<campaign::MonteCarlo>()?;
    m.add_class::<campaign::Sweep>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::sweep, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
