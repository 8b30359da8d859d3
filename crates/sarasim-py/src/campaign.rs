//! `sarasim.montecarlo` and `sarasim.sweep`: many runs in parallel with the GIL released, a
//! progress callback fed from the main thread, results as numpy columns and the CLI's files.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Duration;

use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};
use sarasim::campaign::shard::Shard;
use sarasim::campaign::sweep::{SweepRow, Vary};
use sarasim::campaign::{
    Campaign, CampaignError, CampaignSpec, CampaignStats, Hooks, ResultTable, campaign_stats,
};
use sarasim_cli::commands::campaign_output::{stats_json, stats_table, write_campaign};
use sarasim_cli::commands::montecarlo::{MAX_RUNS, campaign_info, scenario_files};
use sarasim_cli::commands::sweep::plan as sweep_plan;
use sarasim_cli::outdir::OutDir;
use sarasim_cli::report::write_sweep_csv;

use crate::convert::{Column, columns_to_dict, csv_columns, data_frame, json_to_py, value_text};
use crate::errors::{cli_error, input_error, scenario_error};
use crate::{Scenario, phase_names};

/// How often the progress callback is called at most, while runs go on.
const PROGRESS_PERIOD: Duration = Duration::from_millis(100);

/// Runs `work` on a scoped thread (in a pool of `threads` threads, or rayon's global pool)
/// with the GIL released. Meanwhile this thread reports the counter `work` advances to
/// `progress`: `progress.update(n)` for a tqdm-like object (it has `update`), else
/// `progress(done, total)`. An exception raised by `progress`, or a signal's (Ctrl-C), sets
/// the stop flag `work` is given (a campaign then starts no more runs) and is raised once the
/// work is done.
fn run_parallel<T: Send>(
    py: Python<'_>,
    total: u64,
    threads: Option<usize>,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&AtomicU64, &AtomicBool) -> T + Send,
) -> PyResult<T> {
    let pool = match threads {
        None => None,
        Some(0) => return Err(PyValueError::new_err("threads must be at least 1")),
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| PyRuntimeError::new_err(format!("cannot start {n} threads: {e}")))?,
        ),
    };
    let callback: Option<(Py<PyAny>, bool)> = match progress {
        None => None,
        Some(p) if p.hasattr("update")? => Some((p.clone().unbind(), true)),
        Some(p) if p.is_callable() => Some((p.clone().unbind(), false)),
        Some(p) => {
            return Err(PyTypeError::new_err(format!(
                "progress must be a callable progress(done, total) or have .update(n) like tqdm, \
                 not {}",
                p.get_type().name()?
            )));
        }
    };
    let counter = AtomicU64::new(0);
    let stop = AtomicBool::new(false);
    let (joined, reported) = py.detach(|| {
        std::thread::scope(|s| {
            let handle = s.spawn(|| match &pool {
                Some(p) => p.install(|| work(&counter, &stop)),
                None => work(&counter, &stop),
            });
            let mut shown = 0u64;
            let mut reported: PyResult<()> = Ok(());
            loop {
                let finished = handle.is_finished();
                let done = counter.load(Ordering::Relaxed);
                if reported.is_ok() {
                    reported = Python::attach(|py| {
                        py.check_signals()?;
                        match &callback {
                            Some((cb, is_tqdm)) if done != shown => {
                                let cb = cb.bind(py);
                                let delta = done - shown;
                                shown = done;
                                if *is_tqdm {
                                    cb.call_method1("update", (delta,)).map(|_| ())
                                } else {
                                    cb.call1((done, total)).map(|_| ())
                                }
                            }
                            _ => Ok(()),
                        }
                    });
                    if reported.is_err() {
                        stop.store(true, Ordering::Relaxed);
                    }
                }
                if finished {
                    break;
                }
                std::thread::park_timeout(PROGRESS_PERIOD);
            }
            (handle.join(), reported)
        })
    });
    let value = joined.map_err(|_| PyRuntimeError::new_err("internal error: a worker panicked"))?;
    reported?;
    Ok(value)
}

/// A Monte Carlo campaign's results: the per-run table and the statistics of stats.json.
#[pyclass(module = "sarasim", frozen)]
pub struct MonteCarlo {
    table: ResultTable,
    stats: CampaignStats,
}

#[pymethods]
impl MonteCarlo {
    /// The per-run table, the columns of the CLI's runs.csv: "index" (int64), the drawn
    /// inputs and every output as "phase.key" / "mission.key" / "req.name" (float64, NaN where
    /// runs.csv has an empty cell), "status" ("ok", "sample_error", "load_error",
    /// "sim_error") and "error" (str arrays). Rows in run-index order.
    #[getter]
    fn runs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = &self.table;
        let mut columns = vec![(
            "index".to_owned(),
            Column::Int(t.rows.iter().map(|r| r.index as i64).collect()),
        )];
        for (j, name) in t.inputs.iter().enumerate() {
            columns.push((
                name.clone(),
                Column::Float(t.rows.iter().map(|r| r.inputs[j]).collect()),
            ));
        }
        for (j, name) in t.outputs.iter().enumerate() {
            columns.push((
                name.clone(),
                Column::Float(t.rows.iter().map(|r| r.outputs[j]).collect()),
            ));
        }
        columns.push((
            "status".to_owned(),
            Column::Text(
                t.rows
                    .iter()
                    .map(|r| r.status.as_str().to_owned())
                    .collect(),
            ),
        ));
        columns.push((
            "error".to_owned(),
            Column::Text(
                t.rows
                    .iter()
                    .map(|r| r.status.message().to_owned())
                    .collect(),
            ),
        ));
        columns_to_dict(py, columns)
    }

    /// The input (drawn) column names, in runs.csv's order (list of str).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.table.inputs.clone()
    }

    /// The output column names, in runs.csv's order (list of str).
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.table.outputs.clone()
    }

    /// stats.json as a dict: "campaign" (scenario, hashes, overrides, phases, seed, runs,
    /// shard, inputs, requirements), "runs" (total, ok, failed by kind), "inputs" and
    /// "outputs" (per column: count, mean, std, min, max and percentiles p1, p5, p50, p95,
    /// p99 over the ok runs) and "requirements".
    #[getter]
    fn stats(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let value =
            serde_json::to_value(&self.stats).map_err(|e| PyValueError::new_err(e.to_string()))?;
        json_to_py(py, &value)
    }

    /// The probability of meeting each [requirements] limit over the ok runs, as in
    /// stats.json: a list of dicts with name, limit, sense ("max" or "min"), outputs,
    /// successes, trials, probability and the 95 % Wilson interval lower_95, upper_95.
    #[getter]
    fn requirements(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let value = serde_json::to_value(&self.stats.requirements)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        json_to_py(py, &value)
    }

    /// runs as a pandas DataFrame (needs pandas, an optional dependency).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        data_frame(py, self.runs(py)?)
    }

    /// The CLI's runs.csv text.
    fn runs_csv(&self) -> String {
        self.table.to_csv()
    }

    /// The CLI's stats.json text.
    fn stats_json(&self, py: Python<'_>) -> PyResult<String> {
        stats_json(&self.stats).map_err(|e| cli_error(py, e))
    }

    /// The summary `sarasim montecarlo` prints (within 100 columns): run counts, each
    /// requirement's probability, the key figures of the requirements' outputs and the mission
    /// block.
    fn stats_table(&self) -> String {
        stats_table(&self.stats)
    }

    /// Writes what `sarasim montecarlo --out DIR` writes: DIR/runs.csv, DIR/stats.json and
    /// the plots in DIR/plots/, claiming the directory as Mission.write does (force=True
    /// for a non-empty directory that is not a sarasim output). Returns the paths written
    /// (list of str).
    #[pyo3(signature = (out_dir, force=false))]
    fn write(&self, py: Python<'_>, out_dir: PathBuf, force: bool) -> PyResult<Vec<String>> {
        let written = py
            .detach(|| {
                let out = OutDir::claim(&out_dir, "montecarlo", force)?;
                out.clear_previous(&[])?;
                let w = write_campaign(
                    &out,
                    &self.table,
                    &self.stats,
                    sarasim_cli::plots::PlotFormats::Both,
                )?;
                out.finish()?;
                Ok(w)
            })
            .map_err(|e| cli_error(py, e))?;
        Ok(written.iter().map(|p| p.display().to_string()).collect())
    }

    fn __repr__(&self) -> String {
        format!(
            "<sarasim.MonteCarlo {} runs: {} ok>",
            self.stats.runs.total, self.stats.runs.ok
        )
    }
}

fn shard_arg(py: Python<'_>, shard: Option<&Bound<'_, PyAny>>) -> PyResult<Shard> {
    let Some(shard) = shard else {
        return Ok(Shard::WHOLE);
    };
    let text = if let Ok(s) = shard.cast::<PyString>() {
        s.extract::<String>()?
    } else if let Ok(t) = shard.cast::<PyTuple>() {
        let (k, m): (u64, u64) = t.extract()?;
        format!("{k}/{m}")
    } else {
        return Err(PyTypeError::new_err(
            "shard must be \"K/M\" or a tuple (K, M), 1 <= K <= M",
        ));
    };
    text.parse::<Shard>()
        .map_err(|e| input_error(py, &format!("shard: {e}"), None))
}

fn campaign_error(py: Python<'_>, e: CampaignError) -> PyErr {
    match e {
        CampaignError::Scenario(s) => scenario_error(py, &s),
        other => input_error(py, &other.to_string(), None),
    }
}

/// Runs a Monte Carlo campaign over the scenario's [[dispersions]] like `sarasim montecarlo`:
/// run i draws from a generator keyed by (seed, i) alone, so every row is the same whatever
/// threads and shard are; a failed run is a row with its status, not an exception.
///
/// runs: N, the campaign's size (indices 0..N). seed: the campaign seed. set: overrides
/// applied to every run before the draws (as in load). phases: the phases to fly (default:
/// all configured). threads: worker threads (default: all cores, or RAYON_NUM_THREADS).
/// shard: "K/M" or (K, M) to run only the K-th of M contiguous blocks of the indices.
/// progress: progress(done, total) called from the calling thread, or a tqdm-like object
/// whose .update(n) is called. The GIL is released while the runs fly.
#[pyfunction]
#[pyo3(signature = (scenario, runs, seed=0, *, set=None, phases=None, threads=None, shard=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn montecarlo(
    py: Python<'_>,
    scenario: &Scenario,
    runs: u64,
    seed: u64,
    set: Option<&Bound<'_, PyDict>>,
    phases: Option<Vec<String>>,
    threads: Option<usize>,
    shard: Option<&Bound<'_, PyAny>>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<MonteCarlo> {
    if runs == 0 || runs > MAX_RUNS {
        return Err(input_error(
            py,
            &format!("runs must be 1 to {MAX_RUNS} (got {runs})"),
            None,
        ));
    }
    let shard = shard_arg(py, shard)?;
    let source = &scenario.source;
    let spec = CampaignSpec {
        text: source.text.clone(),
        origin: source.name(),
        overrides: scenario.overrides_with(py, set)?,
        phases: phase_names(py, phases)?,
        seed,
        runs,
        // relative to the file's directory; a text's "<string>" has none: the current one
        files: scenario_files(&source.path),
    };
    let campaign = py
        .detach(|| Campaign::new(spec))
        .map_err(|e| campaign_error(py, e))?;
    let info = campaign_info(source, &campaign, shard);
    let range = campaign.shard_range(shard);
    let indices: Vec<u64> = range.collect();
    let rows = run_parallel(
        py,
        indices.len() as u64,
        threads,
        progress,
        |counter, stop| {
            let tick = |_: u64, _: u64| {
                counter.fetch_add(1, Ordering::Relaxed);
            };
            campaign.run_indices(
                &indices,
                Hooks {
                    progress: Some(&tick),
                    on_row: None,
                    stop: Some(stop),
                },
            )
        },
    )?;
    // A [[requirements.limits]] output its phase does not report (known once a run flew it).
    if let Some(row) = rows.iter().find(|r| r.status.is_ok()) {
        campaign
            .check_row(row)
            .map_err(|e| input_error(py, &e, None))?;
    }
    let table = ResultTable::from_rows(campaign.inputs(), rows);
    let stats = campaign_stats(&info, &table);
    Ok(MonteCarlo { table, stats })
}

/// A sweep's table: one row per grid point.
#[pyclass(module = "sarasim", frozen)]
pub struct Sweep {
    keys: Vec<String>,
    rows: Vec<SweepRow>,
}

#[pymethods]
impl Sweep {
    /// The varied keys, in the order given (list of str).
    #[getter]
    fn keys(&self) -> Vec<String> {
        self.keys.clone()
    }

    /// The table, the columns of the CLI's sweep.csv: each varied key (float64), every
    /// summary scalar as "phase.key" (float64, NaN for a failed point or an undefined value)
    /// and "status" ("ok" or the error, str). Rows in grid order, the last key fastest.
    #[getter]
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        columns_to_dict(py, csv_columns(&self.csv()?, &["status"])?)
    }

    /// table as a pandas DataFrame (needs pandas, an optional dependency).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        data_frame(py, self.table(py)?)
    }

    /// The CLI's sweep.csv text.
    fn to_csv(&self) -> PyResult<String> {
        self.csv()
    }

    fn __repr__(&self) -> String {
        format!(
            "<sarasim.Sweep {:?}: {} points>",
            self.keys,
            self.rows.len()
        )
    }
}

impl Sweep {
    fn csv(&self) -> PyResult<String> {
        let mut buf = Vec::new();
        write_sweep_csv(&self.keys, &self.rows, &mut buf)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        String::from_utf8(buf).map_err(|e| PyValueError::new_err(e.to_string()))
    }
}

/// One `vary=` entry as the CLI's --vary: "START:STOP:STEP" (STOP included), or a sequence of
/// values (each as in set=).
fn vary_entry(py: Python<'_>, key: &str, values: &Bound<'_, PyAny>) -> PyResult<Vary> {
    if let Ok(s) = values.cast::<PyString>() {
        return format!("{key}={}", s.extract::<String>()?)
            .parse::<Vary>()
            .map_err(|e| input_error(py, &format!("vary={{{key:?}: ...}}: {e}"), None));
    }
    let path = key
        .parse()
        .map_err(|e| input_error(py, &format!("vary={{{key:?}: ...}}: {e}"), None))?;
    let values = values
        .try_iter()
        .map_err(|_| {
            PyTypeError::new_err(format!(
                "vary[{key:?}] must be \"START:STOP:STEP\" or a sequence of values"
            ))
        })?
        .map(|v| value_text(&v?))
        .collect::<PyResult<Vec<String>>>()?;
    if values.is_empty() {
        return Err(input_error(
            py,
            &format!("vary[{key:?}] has no values"),
            None,
        ));
    }
    Ok(Vary { path, values })
}

/// Runs a grid of the scenario like `sarasim sweep`: every combination of the values of
/// vary, in parallel, one row per point in grid order (the last key fastest); a failed point
/// is a row with its status.
///
/// vary: {"separation.offset_mm": "0:60:5"} (START:STOP:STEP, STOP included) or
/// {"separation.offset_mm": [0, 20, 40]}; several keys make the product grid. set:
/// overrides at every point (vary wins). phases, threads, progress: as in montecarlo. The
/// GIL is released while the points fly.
#[pyfunction]
#[pyo3(signature = (scenario, vary, *, set=None, phases=None, threads=None, progress=None))]
pub fn sweep(
    py: Python<'_>,
    scenario: &Scenario,
    vary: &Bound<'_, PyDict>,
    set: Option<&Bound<'_, PyDict>>,
    phases: Option<Vec<String>>,
    threads: Option<usize>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<Sweep> {
    let vary: Vec<Vary> = vary
        .iter()
        .map(|(k, v)| vary_entry(py, &k.extract::<String>()?, &v))
        .collect::<PyResult<_>>()?;
    if vary.is_empty() {
        return Err(input_error(py, "vary has no key", None));
    }
    let keys: Vec<String> = vary.iter().map(|v| v.path.to_string()).collect();
    let set = scenario.overrides_with(py, set)?;
    let phases = phase_names(py, phases)?;
    let plan = py
        .detach(|| sweep_plan(&scenario.source, &set, &vary, &phases))
        .map_err(|e| cli_error(py, e))?;
    let rows = run_parallel(py, plan.len() as u64, threads, progress, |counter, _| {
        let tick = || {
            counter.fetch_add(1, Ordering::Relaxed);
        };
        plan.run(&tick)
    })?;
    Ok(Sweep { keys, rows })
}
