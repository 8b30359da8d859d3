//! Rust errors as the package's Python exceptions (`sarasim.ScenarioError`,
//! `sarasim.SimulationError`, defined in `sarasim/_errors.py`), with their attributes.

use pyo3::exceptions::{PyOSError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sarasim::SimError;
use sarasim::scenario::{Diagnostic, Origin, ScenarioError};
use sarasim_cli::CliError;

fn exception(py: Python<'_>, name: &str, message: &str, kwargs: &Bound<'_, PyDict>) -> PyErr {
    let made = py
        .import("sarasim._errors")
        .and_then(|m| m.getattr(name))
        .and_then(|cls| cls.call((message,), Some(kwargs)));
    match made {
        Ok(value) => PyErr::from_value(value),
        Err(e) => e,
    }
}

fn diagnostic_dict<'py>(py: Python<'py>, d: &Diagnostic) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("key", d.key_path.as_deref().filter(|k| !k.is_empty()))?;
    out.set_item("message", &d.message)?;
    let file = d
        .location
        .as_ref()
        .filter(|l| matches!(l.origin, Origin::File(_)));
    out.set_item("path", file.map(|l| l.label.as_str()))?;
    out.set_item("line", d.location.as_ref().map(|l| l.line))?;
    out.set_item("column", d.location.as_ref().map(|l| l.column))?;
    out.set_item("note", d.note.as_deref())?;
    Ok(out)
}

/// A scenario error as `sarasim.ScenarioError`, located by its first diagnostic.
pub fn scenario_error(py: Python<'_>, e: &ScenarioError) -> PyErr {
    let build = || -> PyResult<Bound<'_, PyDict>> {
        let kwargs = PyDict::new(py);
        let kind = match e {
            ScenarioError::Syntax(_) => "syntax",
            ScenarioError::Schema(_) => "schema",
            ScenarioError::Override(_) => "override",
            ScenarioError::Invalid(_) => "invalid",
        };
        kwargs.set_item("kind", kind)?;
        let diags = e
            .diagnostics()
            .iter()
            .map(|d| diagnostic_dict(py, d))
            .collect::<PyResult<Vec<_>>>()?;
        if let Some(first) = diags.first() {
            for k in ["path", "line", "column", "key"] {
                kwargs.set_item(k, first.get_item(k)?)?;
            }
        }
        kwargs.set_item("diagnostics", PyList::new(py, diags)?)?;
        Ok(kwargs)
    };
    match build() {
        Ok(kwargs) => exception(py, "ScenarioError", &e.to_string(), &kwargs),
        Err(err) => err,
    }
}

/// Any other input error (unreadable file, unconfigured phase, bad range) as a
/// `sarasim.ScenarioError` of kind `"input"`, with `path` when it concerns a file.
pub fn input_error(py: Python<'_>, message: &str, path: Option<&str>) -> PyErr {
    let kwargs = PyDict::new(py);
    if let Err(e) = kwargs
        .set_item("kind", "input")
        .and_then(|()| kwargs.set_item("path", path))
    {
        return e;
    }
    exception(py, "ScenarioError", message, &kwargs)
}

/// A simulation failure as `sarasim.SimulationError` with its phase, time and state;
/// `partial` is the Mission of the phases that finished before it, when there is one.
pub fn simulation_error(py: Python<'_>, e: &SimError, partial: Option<Py<PyAny>>) -> PyErr {
    let kwargs = PyDict::new(py);
    let set = || -> PyResult<()> {
        kwargs.set_item("phase", e.phase().as_str())?;
        kwargs.set_item("time_s", e.time_s())?;
        kwargs.set_item("state", e.state())?;
        kwargs.set_item("partial", partial)?;
        Ok(())
    };
    if let Err(err) = set() {
        return err;
    }
    exception(py, "SimulationError", &e.to_string(), &kwargs)
}

/// A CLI-library error: input → ScenarioError (kind `"input"`), output → OSError, a simulation
/// failure given only as text → RuntimeError.
pub fn cli_error(py: Python<'_>, e: CliError) -> PyErr {
    match e {
        CliError::Input(m) => input_error(py, &m, None),
        CliError::Output(m) => PyOSError::new_err(m),
        CliError::Simulation(m) => PyRuntimeError::new_err(m),
        CliError::Interrupted(m) => pyo3::exceptions::PyKeyboardInterrupt::new_err(m),
    }
}
