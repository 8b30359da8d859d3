//! The Monte Carlo runner: run i of a campaign is the scenario loaded with the user's `--set`
//! overrides plus the values drawn for run i, then the mission.
//!
//! Run i draws from [`run_rng`]`(seed, i)` alone and shares nothing with other runs, so its row
//! is the same whatever the thread count, the order in which rayon schedules the runs, and the
//! shard that runs it. Nominal values and array lengths come from the scenario's parsed TOML
//! tree with the user's overrides applied ([`Document`]). Each draw is applied as one more
//! override, so a drawn value is validated exactly like a value in the file: a drawn mass that
//! is negative makes run i a `load_error` row, not the end of the campaign.
//!
//! Loading: parsing the TOML text is most of the cost of [`load_str_with`] (≈0.2 of 0.3 ms for
//! sara-mc.toml; `campaign` bench), so a run normally skips it: the drawn values are set in a
//! clone of the parsed document, which is deserialized and converted exactly as `load_str_with`
//! does (schema, `to_spec`, `[requirements]`, `[[dispersions]]`, every check). This fast path
//! is cross-checked when the campaign is prepared: for the nominal scenario and the draws of
//! run 0 its `MissionSpec` and `[mission]` options must equal `load_str_with`'s, otherwise every run uses `load_str_with`. When
//! the fast path rejects a run (a drawn value the scenario does not allow), the run is loaded
//! again with `load_str_with` for its located, one-line error message. Either way a row depends
//! only on (scenario, overrides, seed, index).

use std::collections::BTreeMap;
use std::fmt;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use rayon::prelude::*;

use super::requirements::{RequirementCheck, checks};
use super::results::{Columns, FailureKind, RunOutputs, RunRow, RunStatus, one_line};
use super::rng::run_rng;
use super::shard::Shard;
use crate::dispersion::{Dispersion, DispersionError, expand_keys, sample};
use crate::mission::requirements::{Verdict, evaluate};
use crate::mission::summary::MissionSummary;
use crate::mission::{self, MissionOptions, MissionResult, MissionSpec, Requirements};
use crate::phase::PhaseName;
use crate::scenario::{
    Checks, Document, KeyPath, Override, Scenario, ScenarioError, ScenarioFile, Segment,
    load_str_with,
};

/// Prefix of the output columns that hold the integrator's work (`solver.entry.rhs_evaluations`).
pub const SOLVER_PREFIX: &str = "solver.";

/// Reads a file a scenario names (an aerodynamic table), by the name written in the scenario.
pub type FileReader = dyn Fn(&str) -> Result<String, String> + Send + Sync;

/// File access for the runs of a campaign: every file is read once, when the nominal scenario
/// is loaded, and the same text is handed to every run (so all runs, and the campaign's
/// identity, see one version of it).
#[derive(Clone, Default)]
pub struct Files {
    reader: Option<Arc<FileReader>>,
    cache: Arc<Mutex<BTreeMap<String, Result<String, String>>>>,
}

impl fmt::Debug for Files {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Files")
            .field("reader", &self.reader.as_ref().map(|_| "<fn>"))
            .field("read", &self.read_so_far().len())
            .finish()
    }
}

impl Files {
    /// No file access: a scenario that names a file does not load (as
    /// [`crate::scenario::load_str`]).
    pub fn none() -> Self {
        Self::default()
    }

    /// Files read by `reader` (e.g. relative to the scenario file's directory).
    pub fn new(reader: impl Fn(&str) -> Result<String, String> + Send + Sync + 'static) -> Self {
        Files {
            reader: Some(Arc::new(reader)),
            cache: Arc::default(),
        }
    }

    /// Files held in memory: `texts` maps each name a scenario may ask for (its `extends`, an
    /// aerodynamic table) to its text; any other name is an error.
    pub fn from_texts(texts: &[(&str, &str)]) -> Self {
        let texts: BTreeMap<String, String> = texts
            .iter()
            .map(|(n, t)| ((*n).to_owned(), (*t).to_owned()))
            .collect();
        Self::new(move |name: &str| {
            texts
                .get(name)
                .cloned()
                .ok_or_else(|| format!("cannot read '{name}': not among the files given"))
        })
    }

    /// The text of `name`, read at the first request.
    pub fn read(&self, name: &str) -> Result<String, String> {
        let Some(reader) = &self.reader else {
            return crate::scenario::aero::no_file_access(name);
        };
        let Ok(mut cache) = self.cache.lock() else {
            return Err(format!("cannot read '{name}': file cache poisoned"));
        };
        cache
            .entry(name.to_owned())
            .or_insert_with(|| reader(name))
            .clone()
    }

    /// Every file requested so far with its text or error, by name.
    pub fn read_so_far(&self) -> Vec<(String, Result<String, String>)> {
        self.cache
            .lock()
            .map(|c| c.iter().map(|(k, v)| (k.clone(), v.clone())).collect())
            .unwrap_or_default()
    }
}

/// What a campaign is: the scenario text and overrides, the phases, the seed and the size.
#[derive(Clone, Debug, Default)]
pub struct CampaignSpec {
    /// The scenario file's text.
    pub text: String,
    /// Its name in messages (the file path).
    pub origin: String,
    /// The user's `--set` overrides, applied to every run before the draws.
    pub overrides: Vec<Override>,
    /// The phases to run; empty: every phase the scenario configures.
    pub phases: Vec<PhaseName>,
    /// The campaign seed.
    pub seed: u64,
    /// Number of runs N (indices 0..N).
    pub runs: u64,
    /// Access to the files the scenario names (default: none).
    pub files: Files,
}

/// Why a campaign cannot start (every run would fail the same way).
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    /// The nominal scenario (with the user's overrides) does not load.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A dispersion names a key without a nominal value, or `[*]` over a non-array.
    #[error(transparent)]
    Dispersion(#[from] DispersionError),
    /// A requested phase is not configured, or none is.
    #[error("{0}")]
    Phases(String),
}

/// Optional callbacks while runs execute; both are called from worker threads.
#[derive(Clone, Copy, Default)]
pub struct Hooks<'h> {
    /// `progress(done, total)` after every finished run.
    pub progress: Option<&'h (dyn Fn(u64, u64) + Sync)>,
    /// Every finished row, in completion order (e.g. to append it to a partial file).
    pub on_row: Option<&'h (dyn Fn(&RunRow) + Sync)>,
    /// Set to true (e.g. by `on_row` when the partial file cannot be written) to stop: runs
    /// not yet started are skipped, the ones under way finish.
    pub stop: Option<&'h AtomicBool>,
}

/// A prepared campaign: the nominal scenario loaded and checked, the input keys expanded.
#[derive(Debug)]
pub struct Campaign {
    spec: CampaignSpec,
    phases: Vec<PhaseName>,
    dispersions: Vec<Dispersion>,
    document: Document,
    inputs: Vec<String>,
    integer_inputs: Vec<bool>,
    requirements: Vec<RequirementCheck>,
    limits: Requirements,
    fast_load: bool,
    /// The nominal scenario's `integrator.warn_rhs_evaluations`.
    warn_rhs_evaluations: usize,
    site: Option<super::landing::SiteInfo>,
    /// The requirement verdicts' column names, in [`Campaign::requirements`]' order.
    requirement_columns: Vec<String>,
    /// The distinct output column lists of the runs so far: runs with the same outputs share
    /// one list ([`Columns`]).
    column_lists: Mutex<Vec<Columns>>,
}

/// What one run flies: the mission specification with its draws applied, and the `[mission]`
/// options.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSetup {
    /// The SI specification.
    pub spec: MissionSpec,
    /// The `[mission]` options.
    pub options: MissionOptions,
}

impl Campaign {
    /// Loads the nominal scenario, selects the phases, expands the dispersion keys and checks
    /// that each has a nominal value.
    pub fn new(spec: CampaignSpec) -> Result<Self, CampaignError> {
        let read = |name: &str| spec.files.read(name);
        let base: Scenario = load_str_with(&spec.text, &spec.origin, &spec.overrides, &read)?;
        let document = Document::parse_with(&spec.text, &spec.origin, &spec.overrides, &read)?;
        let phases = select_phases(&base, &spec.phases)?;
        let dispersions = base.dispersions.clone();
        let inputs = expand_keys(&dispersions, &document)?;
        let integer_inputs = inputs
            .iter()
            .map(|k| {
                k.parse::<KeyPath>()
                    .ok()
                    .and_then(|p| document.get(&p).map(toml::Value::is_integer))
                    .unwrap_or(false)
            })
            .collect();
        let requirements = checks(&base.requirements);
        let mut campaign = Campaign {
            requirement_columns: requirements.iter().map(RequirementCheck::column).collect(),
            column_lists: Mutex::new(Vec::new()),
            requirements,
            limits: base.requirements.clone(),
            spec,
            phases,
            dispersions,
            document,
            inputs,
            integer_inputs,
            fast_load: false,
            warn_rhs_evaluations: base.spec.integrator.warn_rhs_evaluations,
            site: base
                .spec
                .site
                .map(|s| super::landing::SiteInfo::new(&s, &base.spec.environment)),
        };
        campaign.fast_load = campaign.fast_path_agrees(&RunSetup {
            spec: base.spec.clone(),
            options: base.mission.clone(),
        });
        Ok(campaign)
    }

    /// True when the fast load gives `load_str_with`'s spec for the nominal scenario and for the
    /// draws of run 0.
    fn fast_path_agrees(&self, nominal: &RunSetup) -> bool {
        if self.fast_spec(&[]).as_ref() != Some(nominal) {
            return false;
        }
        let Ok(draws) = sample(
            &self.dispersions,
            &self.document,
            &mut run_rng(self.spec.seed, 0),
        ) else {
            return true;
        };
        let fast = self.fast_spec(&draws);
        let slow = self
            .overrides_with(&draws)
            .ok()
            .and_then(|o| self.load(&o).ok());
        match (fast, slow) {
            (Some(f), Some(s)) => f == setup_of(s),
            (None, None) => true,
            _ => false,
        }
    }

    /// [`load_str_with`] with the campaign's text, origin and files.
    fn load(&self, overrides: &[Override]) -> Result<Scenario, ScenarioError> {
        let read = |name: &str| self.spec.files.read(name);
        load_str_with(&self.spec.text, &self.spec.origin, overrides, &read)
    }

    /// One warning per phase whose median work over the ok runs (`stats.solver`, the
    /// `solver.<phase>.rhs_evaluations` columns) exceeds the nominal scenario's
    /// `integrator.warn_rhs_evaluations`: the campaign's runs are each that much dearer.
    pub fn work_warnings(&self, stats: &super::report::CampaignStats) -> Vec<String> {
        let warn = self.warn_rhs_evaluations as f64;
        stats
            .solver
            .iter()
            .filter_map(|c| {
                let median = c.p50?;
                let phase = c
                    .name
                    .strip_prefix(SOLVER_PREFIX)?
                    .strip_suffix(".rhs_evaluations")?;
                (median > warn).then(|| {
                    format!(
                        "{phase} took a median {median} right-hand-side evaluations per run \
                         (more than integrator.warn_rhs_evaluations = {warn}); `sarasim run` \
                         of the nominal scenario names the usual causes"
                    )
                })
            })
            .collect()
    }

    /// Where the nominal scenario's flights start, when it places them on the map.
    pub fn site(&self) -> Option<super::landing::SiteInfo> {
        self.site
    }

    /// The files the scenario named, with their text (or why they could not be read).
    pub fn files_read(&self) -> Vec<(String, Result<String, String>)> {
        self.spec.files.read_so_far()
    }

    /// True when runs load through the parsed document rather than [`load_str_with`].
    pub fn uses_fast_load(&self) -> bool {
        self.fast_load
    }

    /// The user's overrides followed by the drawn values as overrides. A user override of a
    /// dispersed key set its nominal value (already in the document the draw was made from)
    /// and is dropped, so that the loader sees every key once.
    fn overrides_with(&self, draws: &[(String, f64)]) -> Result<Vec<Override>, String> {
        let mut drawn = Vec::with_capacity(draws.len());
        for (j, (key, value)) in draws.iter().enumerate() {
            let text = toml_number(*value, self.integer_inputs.get(j).copied().unwrap_or(false));
            drawn.push(Override::new(key, &text).map_err(|e| e.to_string())?);
        }
        let mut overrides: Vec<Override> = self
            .spec
            .overrides
            .iter()
            .filter(|o| !drawn.iter().any(|d| d.path == o.path))
            .cloned()
            .collect();
        overrides.extend(drawn);
        Ok(overrides)
    }

    /// The spec of the document with `draws` set, converted by [`ScenarioFile::convert`] as
    /// [`load_str_with`] converts; `None` when anything is rejected.
    fn fast_spec(&self, draws: &[(String, f64)]) -> Option<RunSetup> {
        let mut table = self.document.table().clone();
        for (j, (key, value)) in draws.iter().enumerate() {
            let integer = self.integer_inputs.get(j).copied().unwrap_or(false);
            let v = if integer && value.fract() == 0.0 && value.abs() < 9.0e15 {
                toml::Value::Integer(*value as i64)
            } else {
                toml::Value::Float(*value)
            };
            set_value(&mut table, &key.parse().ok()?, v)?;
        }
        let file: ScenarioFile = toml::Value::Table(table).try_into().ok()?;
        let mut checks = Checks::new();
        let read = |name: &str| self.spec.files.read(name);
        let converted = file.convert(&mut checks, &read);
        let (spec, options) = (converted.spec, converted.mission);
        checks.finish(RunSetup { spec, options }).ok()
    }

    /// The campaign's definition.
    pub fn spec(&self) -> &CampaignSpec {
        &self.spec
    }

    /// The phases every run flies, in flight order.
    pub fn phases(&self) -> &[PhaseName] {
        &self.phases
    }

    /// The input columns: the expanded dispersion keys, in draw order.
    pub fn inputs(&self) -> &[String] {
        &self.inputs
    }

    /// The dispersions.
    pub fn dispersions(&self) -> &[Dispersion] {
        &self.dispersions
    }

    /// The requirement checks of the scenario's `[requirements]`.
    pub fn requirements(&self) -> &[RequirementCheck] {
        &self.requirements
    }

    /// Checks that every `[[requirements.limits]]` output is a column of `row`, for the phases
    /// that ran in it: an unknown summary key is known only once a run has flown the phase
    /// (its keys depend on the configuration). The error names the unknown outputs and the
    /// keys of their phases.
    pub fn check_row(&self, row: &RunRow) -> Result<(), String> {
        super::requirements::check_row_outputs(&self.limits, &row.outputs)
    }

    /// The run indices shard `shard` owns.
    pub fn shard_range(&self, shard: Shard) -> Range<u64> {
        shard.range(self.spec.runs)
    }

    /// Runs one index. Never fails: a failure is the row's status.
    pub fn run_one(&self, index: u64) -> RunRow {
        // as for the flight below: a panic while drawing or loading is this run's failure
        let loaded =
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.draw_and_load(index)))
                .unwrap_or_else(|payload| {
                    Err(self.failed(
                        index,
                        Vec::new(),
                        FailureKind::Load,
                        format!("internal error (panic): {}", panic_text(payload.as_ref())),
                    ))
                });
        let (inputs, mut setup) = match loaded {
            Ok(x) => x,
            Err(row) => return row,
        };
        // a campaign keeps the summaries only
        setup.spec.summaries_only();
        // A panic inside a phase (a bug, never expected) becomes this run's status instead of
        // ending the campaign.
        let flown = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            mission::run_with(&setup.spec, &self.phases, &setup.options).map_err(|e| e.to_string())
        }))
        .unwrap_or_else(|payload| {
            Err(format!(
                "internal error (panic): {}",
                panic_text(payload.as_ref())
            ))
        });
        match flown {
            Ok(result) => RunRow {
                index,
                inputs,
                outputs: self.outputs(&result),
                status: RunStatus::Ok,
            },
            Err(e) => self.failed(index, inputs, FailureKind::Simulation, e),
        }
    }

    /// What run `index` flies (its draws applied), or the failed row when the draw or the load
    /// fails. For reproducing one run in isolation: [`Campaign::run_one`] flies it with
    /// [`MissionSpec::summaries_only`](crate::mission::MissionSpec::summaries_only), which gives
    /// the same summaries without the histories.
    pub fn run_setup(&self, index: u64) -> Result<RunSetup, RunRow> {
        self.draw_and_load(index).map(|(_, setup)| setup)
    }

    /// The overrides that make [`load_str_with`] load run `index`: the user's followed by the
    /// drawn values (a user override of a dispersed key is left out: it set the nominal value
    /// the draw was made about). Loading the scenario text with them and flying the campaign's
    /// phases is run `index` (the same spec as the campaign's: this is the path the campaign
    /// falls back to). The failed row when the draw fails.
    pub fn run_overrides(&self, index: u64) -> Result<Vec<Override>, RunRow> {
        let mut rng = run_rng(self.spec.seed, index);
        let draws = sample(&self.dispersions, &self.document, &mut rng)
            .map_err(|e| self.failed(index, Vec::new(), FailureKind::Sample, e.to_string()))?;
        let inputs: Vec<f64> = draws.iter().map(|(_, v)| *v).collect();
        self.overrides_with(&draws)
            .map_err(|e| self.failed(index, inputs, FailureKind::Sample, e))
    }

    /// Draws run `index`'s values and loads the scenario with them.
    fn draw_and_load(&self, index: u64) -> Result<(Vec<f64>, RunSetup), RunRow> {
        let mut rng = run_rng(self.spec.seed, index);
        let draws = sample(&self.dispersions, &self.document, &mut rng)
            .map_err(|e| self.failed(index, Vec::new(), FailureKind::Sample, e.to_string()))?;
        let inputs: Vec<f64> = draws.iter().map(|(_, v)| *v).collect();
        if self.fast_load {
            if let Some(setup) = self.fast_spec(&draws) {
                return Ok((inputs, setup));
            }
        }
        let overrides = match self.overrides_with(&draws) {
            Ok(o) => o,
            Err(e) => return Err(self.failed(index, inputs, FailureKind::Sample, e)),
        };
        match self.load(&overrides) {
            Ok(s) => Ok((inputs, setup_of(s))),
            Err(e) => Err(self.failed(index, inputs, FailureKind::Load, scenario_message(&e))),
        }
    }

    /// Runs `indices` in parallel (rayon's current pool) and returns their rows in the order
    /// of `indices`; once `hooks.stop` is set, the indices not yet started are left out.
    pub fn run_indices(&self, indices: &[u64], hooks: Hooks<'_>) -> Vec<RunRow> {
        let total = indices.len() as u64;
        let done = AtomicU64::new(0);
        let stopped = || hooks.stop.is_some_and(|s| s.load(Ordering::Relaxed));
        indices
            .par_iter()
            .filter_map(|&i| {
                if stopped() {
                    return None;
                }
                let row = self.run_one(i);
                if let Some(f) = hooks.on_row {
                    f(&row);
                }
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(f) = hooks.progress {
                    f(d, total);
                }
                Some(row)
            })
            .collect()
    }

    /// Runs every index of `shard`, in parallel, rows in index order.
    pub fn run_shard(&self, shard: Shard, hooks: Hooks<'_>) -> Vec<RunRow> {
        let indices: Vec<u64> = self.shard_range(shard).collect();
        self.run_indices(&indices, hooks)
    }

    fn failed(&self, index: u64, inputs: Vec<f64>, kind: FailureKind, message: String) -> RunRow {
        let mut inputs = inputs;
        inputs.resize(self.inputs.len(), f64::NAN);
        RunRow {
            index,
            inputs,
            outputs: RunOutputs::default(),
            status: RunStatus::Failed {
                kind,
                message: one_line(&message),
            },
        }
    }

    /// Every summary scalar as `phase.key`, the mission summary
    /// ([`MissionSummary::to_summary`]) as `mission.key`, and the requirement verdicts of
    /// [`evaluate`] as `req.<name>` (1 met, 0 violated, NaN not evaluated), then the
    /// integrator's work as `solver.phase.key` (solver diagnostics, apart from the physics).
    /// The names are matched against the column lists of earlier runs without being built:
    /// a run whose outputs another run already had shares that run's list.
    fn outputs(&self, result: &MissionResult) -> RunOutputs {
        let mission = MissionSummary::of(result).to_summary();
        let n = result.phases.iter().map(|p| p.summary.len()).sum::<usize>()
            + mission.len()
            + self.requirements.len()
            + result.phases.len();
        // each name as the concatenation of three parts
        let mut names: Vec<[&str; 3]> = Vec::with_capacity(n);
        let mut values: Vec<f64> = Vec::with_capacity(n);
        for p in &result.phases {
            for e in p.summary.entries() {
                names.push([p.phase.as_str(), ".", &e.key]);
                values.push(e.value);
            }
        }
        for e in mission.entries() {
            names.push(["mission.", &e.key, ""]);
            values.push(e.value);
        }
        let verdicts = evaluate(&self.limits, result);
        for (c, column) in self.requirements.iter().zip(&self.requirement_columns) {
            let v = match verdicts
                .iter()
                .find(|v| v.name == c.name)
                .map(|v| v.verdict)
            {
                Some(Verdict::Met) => 1.0,
                Some(Verdict::Violated) => 0.0,
                Some(Verdict::NotEvaluated) | None => f64::NAN,
            };
            names.push([column, "", ""]);
            values.push(v);
        }
        for p in &result.phases {
            names.push([SOLVER_PREFIX, p.phase.as_str(), ".rhs_evaluations"]);
            values.push(p.solver.rhs_evaluations as f64);
        }
        let columns = self.column_list(&names);
        RunOutputs::new(columns, values).unwrap_or_default()
    }

    /// The shared column list whose names are `names` (each the concatenation of its parts),
    /// added to the campaign's lists when no earlier run had it.
    fn column_list(&self, names: &[[&str; 3]]) -> Columns {
        let matches = |list: &Columns| {
            list.len() == names.len()
                && list.iter().zip(names).all(|(have, parts)| {
                    let mut rest = have.as_str();
                    for p in parts {
                        match rest.strip_prefix(p) {
                            Some(r) => rest = r,
                            None => return false,
                        }
                    }
                    rest.is_empty()
                })
        };
        // a poisoned lock (a panic while another run held it) only loses the sharing
        let mut lists = match self.column_lists.lock() {
            Ok(l) => l,
            Err(poisoned) => poisoned.into_inner(),
        };
        if let Some(list) = lists.iter().find(|l| matches(l)) {
            return Arc::clone(list);
        }
        let list: Columns = names.iter().map(|p| p.concat()).collect();
        lists.push(Arc::clone(&list));
        list
    }
}

/// The message of a caught panic.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown".to_owned())
}

/// The run setup of a loaded scenario.
fn setup_of(s: Scenario) -> RunSetup {
    RunSetup {
        spec: s.spec,
        options: s.mission,
    }
}

/// The phases to run: the requested ones (flight order, no duplicates), or every configured
/// phase.
fn select_phases(
    base: &Scenario,
    requested: &[PhaseName],
) -> Result<Vec<PhaseName>, CampaignError> {
    if requested.is_empty() {
        let all = base.spec.configured_phases();
        if all.is_empty() {
            return Err(CampaignError::Phases(
                "the scenario configures no phase".to_owned(),
            ));
        }
        return Ok(all);
    }
    let mut phases = requested.to_vec();
    phases.sort();
    phases.dedup();
    if let Some(p) = phases.iter().find(|p| !base.spec.has_phase(**p)) {
        return Err(CampaignError::Phases(format!(
            "the scenario has no [{p}] section, so that phase cannot run"
        )));
    }
    crate::mission::start_sources(&base.spec, &phases).map_err(|e| {
        CampaignError::Phases(format!(
            "{e}: every run would fail; add the phases before it to the --phase list"
        ))
    })?;
    Ok(phases)
}

/// Sets `path` in `table` to `value`, creating missing tables (as `--set` does); `None` when
/// the path runs through something that is not a table or an existing array element.
fn set_value(table: &mut toml::Table, path: &KeyPath, value: toml::Value) -> Option<()> {
    let segs = path.segments();
    let Some((Segment::Key(first), rest)) = segs.split_first() else {
        return None;
    };
    if rest.is_empty() {
        table.insert(first.clone(), value);
        return Some(());
    }
    if !table.contains_key(first) {
        if !matches!(rest.first(), Some(Segment::Key(_))) {
            return None;
        }
        table.insert(first.clone(), toml::Value::Table(toml::Table::new()));
    }
    let mut slot = table.get_mut(first)?;
    for (i, seg) in rest.iter().enumerate() {
        let last = i + 1 == rest.len();
        slot = match (slot, seg) {
            (toml::Value::Table(t), Segment::Key(k)) => {
                if last {
                    t.insert(k.clone(), value);
                    return Some(());
                }
                if !t.contains_key(k) {
                    if !matches!(rest.get(i + 1), Some(Segment::Key(_))) {
                        return None;
                    }
                    t.insert(k.clone(), toml::Value::Table(toml::Table::new()));
                }
                t.get_mut(k)?
            }
            (toml::Value::Array(a), Segment::Index(n)) => {
                let e = a.get_mut(*n)?;
                if last {
                    *e = value;
                    return Some(());
                }
                e
            }
            _ => return None,
        };
    }
    None
}

/// A drawn value as a TOML literal that parses back to the same f64: an integer when the key
/// holds an integer in the scenario and the value is integral, else a float (`{:?}` always
/// writes a decimal point or an exponent).
fn toml_number(v: f64, integer: bool) -> String {
    if v.is_nan() {
        "nan".to_owned()
    } else if integer && v.fract() == 0.0 && v.abs() < 9.0e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

/// A scenario error on one line: every diagnostic as "`key`: message".
fn scenario_message(e: &ScenarioError) -> String {
    let parts: Vec<String> = e
        .diagnostics()
        .iter()
        .map(|d| match &d.key_path {
            Some(k) if !k.is_empty() => format!("`{k}`: {}", d.message),
            _ => d.message.clone(),
        })
        .collect();
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::campaign::results::ResultTable;

    const SARA_MC: &str = include_str!("../../../../scenarios/sara-mc.toml");
    const SARA: &str = include_str!("../../../../scenarios/sara.toml");

    fn csv(c: &Campaign, runs: u64) -> String {
        let rows = c.run_indices(&(0..runs).collect::<Vec<_>>(), Hooks::default());
        ResultTable::from_rows(c.inputs(), rows).to_csv()
    }

    #[test]
    fn fast_load_gives_the_rows_of_the_full_loader() {
        // Every dispersion of sara-mc.toml, plus a booster mass that is sometimes negative (a
        // load error: its message must be load_str's in both paths).
        let text = format!(
            "{SARA_MC}\n[[dispersions]]\nkey = \"booster.mass_kg\"\ndistribution = \"uniform\"\n\
             min = -40.0\nmax = 300.0\n"
        );
        let mut c = Campaign::new(CampaignSpec {
            text,
            origin: "sara-mc.toml".into(),
            overrides: vec!["separation.stroke_mm=24".parse().unwrap()],
            phases: vec![PhaseName::Separation],
            seed: 5,
            runs: 30,
            files: Files::from_texts(&[("sara.toml", SARA)]),
        })
        .unwrap();
        assert!(c.uses_fast_load());
        let fast_specs: Vec<_> = (0..30).map(|i| c.run_setup(i).ok()).collect();
        let fast = csv(&c, 30);
        c.fast_load = false;
        let slow = csv(&c, 30);
        assert_eq!(fast, slow);
        let slow_specs: Vec<_> = (0..30).map(|i| c.run_setup(i).ok()).collect();
        assert!(fast_specs == slow_specs, "the specs differ");
        assert!(fast.contains(",load_error,"), "{fast}");
        assert!(fast.contains(",ok,"), "{fast}");
    }

    #[test]
    fn set_value_follows_override_semantics() {
        let mut t: toml::Table = toml::from_str("[a]\ns = [{ f = 1.0 }, { f = 2.0 }]\n").unwrap();
        let set = |t: &mut toml::Table, p: &str| {
            set_value(t, &p.parse().unwrap(), toml::Value::Float(9.0))
        };
        assert!(set(&mut t, "a.s[1].f").is_some());
        assert!(set(&mut t, "b.c.d").is_some(), "missing tables are created");
        assert!(set(&mut t, "a.s[2].f").is_none(), "no element 2");
        assert!(set(&mut t, "x[0]").is_none(), "no array x");
        assert!(set(&mut t, "a.s[0].f.g").is_none(), "f is a number");
        assert_eq!(t["a"]["s"][1]["f"].as_float(), Some(9.0));
        assert_eq!(t["b"]["c"]["d"].as_float(), Some(9.0));
    }

    #[test]
    fn drawn_values_are_written_as_exact_toml_literals() {
        for v in [0.1 + 0.2, 1.0, -3.5e-12, 1e300, 215.000_000_1] {
            let t = toml_number(v, false);
            let parsed: toml::Value = toml::from_str::<toml::Table>(&format!("x = {t}"))
                .unwrap()
                .remove("x")
                .unwrap();
            assert_eq!(
                parsed.as_float().map(f64::to_bits),
                Some(v.to_bits()),
                "{t}"
            );
        }
        assert_eq!(toml_number(12.0, true), "12");
        assert_eq!(toml_number(12.5, true), "12.5");
    }
}
