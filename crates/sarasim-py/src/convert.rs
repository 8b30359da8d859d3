//! Conversions between Rust values and Python objects: JSON documents (the CLI's summary.json
//! and stats.json) to dicts, columns to numpy arrays, Python override values to TOML text.

use numpy::PyArray1;
use pyo3::exceptions::{PyImportError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value;

/// A JSON value as the Python object `json.loads` would give for its text: null → None,
/// integers → int, other numbers → float (the same f64 bits), arrays → list, objects → dict
/// (keys in the document's order).
pub fn json_to_py(py: Python<'_>, value: &Value) -> PyResult<Py<PyAny>> {
    Ok(match value {
        Value::Null => py.None(),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any().unbind(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64().filter(|_| !n.is_f64()) {
                i.into_pyobject(py)?.into_any().unbind()
            } else if let Some(u) = n.as_u64().filter(|_| !n.is_f64()) {
                u.into_pyobject(py)?.into_any().unbind()
            } else {
                PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN))
                    .into_any()
                    .unbind()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any().unbind(),
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|v| json_to_py(py, v))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any().unbind()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, v) in m {
                d.set_item(k, json_to_py(py, v)?)?;
            }
            d.into_any().unbind()
        }
    })
}

/// A Python value for `set=` or `vary=` as the VALUE text of the CLI's `--set KEY=VALUE`: a
/// `str` is taken as that text itself (TOML, or a bare word as a string, as on the command
/// line); bool, int, float, lists and dicts are written as TOML.
pub fn value_text(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = obj.cast::<PyString>() {
        return s.extract::<String>();
    }
    let value = to_toml(obj)?;
    Ok(value.to_string())
}

fn to_toml(obj: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>() {
        let i: i64 = obj
            .extract()
            .map_err(|_| PyValueError::new_err(format!("{obj} does not fit a 64-bit integer")))?;
        return Ok(toml::Value::Integer(i));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(toml::Value::String(s.extract::<String>()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            table.insert(k.extract::<String>()?, to_toml(&v)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items = obj
            .try_iter()?
            .map(|v| to_toml(&v?))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    // numpy scalars and other number-likes
    if let Ok(f) = obj.call_method0("__float__") {
        if obj.hasattr("__index__")? {
            return Ok(toml::Value::Integer(
                obj.call_method0("__index__")?.extract()?,
            ));
        }
        return Ok(toml::Value::Float(f.extract()?));
    }
    Err(PyTypeError::new_err(format!(
        "cannot use a {} as a scenario value (give a str, bool, int, float, list or dict)",
        obj.get_type().name()?
    )))
}

/// One column of a table for Python.
pub enum Column {
    /// Numbers (NaN where a cell is empty).
    Float(Vec<f64>),
    /// Integers (run indices).
    Int(Vec<i64>),
    /// Text (status, error).
    Text(Vec<String>),
}

/// Named columns as a dict of numpy arrays (float64, int64, or unicode strings), in order.
pub fn columns_to_dict<'py>(
    py: Python<'py>,
    columns: Vec<(String, Column)>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let numpy = py.import("numpy")?;
    for (name, column) in columns {
        let array = match column {
            Column::Float(v) => PyArray1::from_vec(py, v).into_any(),
            Column::Int(v) => PyArray1::from_vec(py, v).into_any(),
            Column::Text(v) => numpy.call_method1("asarray", (PyList::new(py, v)?, "str"))?,
        };
        d.set_item(name, array)?;
    }
    Ok(d)
}

/// `pandas.DataFrame(columns)`, or an ImportError that says pandas is optional.
pub fn data_frame<'py>(
    py: Python<'py>,
    columns: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let pandas = py.import("pandas").map_err(|_| {
        PyImportError::new_err(
            "to_pandas needs pandas, an optional dependency of sarasim: pip install pandas",
        )
    })?;
    pandas.call_method1("DataFrame", (columns,))
}

/// Parses a CSV text written by the CLI (a header, then rows) into columns: a column is text
/// when it is named in `text_columns` or one of its cells is not a number; an empty cell of a
/// number column is NaN (as the CLI writes NaN).
pub fn csv_columns(text: &str, text_columns: &[&str]) -> PyResult<Vec<(String, Column)>> {
    let bad = |e: csv::Error| PyValueError::new_err(format!("malformed table: {e}"));
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    let headers: Vec<String> = reader
        .headers()
        .map_err(bad)?
        .iter()
        .map(str::to_owned)
        .collect();
    let mut cells: Vec<Vec<String>> = vec![Vec::new(); headers.len()];
    for record in reader.records() {
        let record = record.map_err(bad)?;
        for (j, cell) in record.iter().enumerate().take(headers.len()) {
            cells[j].push(cell.to_owned());
        }
    }
    Ok(headers
        .into_iter()
        .zip(cells)
        .map(|(name, cells)| {
            let numbers: Option<Vec<f64>> = if text_columns.contains(&name.as_str()) {
                None
            } else {
                cells
                    .iter()
                    .map(|c| {
                        if c.is_empty() {
                            Some(f64::NAN)
                        } else {
                            c.parse::<f64>().ok()
                        }
                    })
                    .collect()
            };
            let column = match numbers {
                Some(v) => Column::Float(v),
                None => Column::Text(cells),
            };
            (name, column)
        })
        .collect())
}
