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
//! Loading the scenario again per run costs some tens of microseconds, a few percent of a full
//! mission (measured by the `campaign` bench), so the loader is reused as it is.

use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use super::dispersion::{Dispersion, DispersionError, expand_keys, sample};
use super::requirements::{RequirementCheck, checks};
use super::results::{FailureKind, RunRow, RunStatus, one_line};
use super::rng::run_rng;
use super::shard::Shard;
use crate::mission::{self, MissionResult};
use crate::phase::PhaseName;
use crate::scenario::{Document, KeyPath, Override, Scenario, ScenarioError, load_str};

/// What a campaign is: the scenario text and overrides, the phases, the seed and the size.
#[derive(Clone, Debug)]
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
}

impl Campaign {
    /// Loads the nominal scenario, selects the phases, expands the dispersion keys and checks
    /// that each has a nominal value.
    pub fn new(spec: CampaignSpec) -> Result<Self, CampaignError> {
        let base: Scenario = load_str(&spec.text, &spec.origin, &spec.overrides)?;
        let document = Document::parse(&spec.text, &spec.origin, &spec.overrides)?;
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
        Ok(Campaign {
            requirements: checks(&base.requirements),
            spec,
            phases,
            dispersions,
            document,
            inputs,
            integer_inputs,
        })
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

    /// The run indices shard `shard` owns.
    pub fn shard_range(&self, shard: Shard) -> Range<u64> {
        shard.range(self.spec.runs)
    }

    /// Runs one index. Never fails: a failure is the row's status.
    pub fn run_one(&self, index: u64) -> RunRow {
        let mut rng = run_rng(self.spec.seed, index);
        let draws = match sample(&self.dispersions, &self.document, &mut rng) {
            Ok(d) => d,
            Err(e) => return self.failed(index, Vec::new(), FailureKind::Sample, e.to_string()),
        };
        let inputs: Vec<f64> = draws.iter().map(|(_, v)| *v).collect();
        let mut overrides = self.spec.overrides.clone();
        overrides.reserve(draws.len());
        for (j, (key, value)) in draws.iter().enumerate() {
            let text = toml_number(*value, self.integer_inputs.get(j).copied().unwrap_or(false));
            match Override::new(key, &text) {
                Ok(o) => overrides.push(o),
                Err(e) => return self.failed(index, inputs, FailureKind::Sample, e.to_string()),
            }
        }
        let scenario = match load_str(&self.spec.text, &self.spec.origin, &overrides) {
            Ok(s) => s,
            Err(e) => return self.failed(index, inputs, FailureKind::Load, scenario_message(&e)),
        };
        match mission::run(&scenario.spec, &self.phases) {
            Ok(result) => RunRow {
                index,
                inputs,
                outputs: self.outputs(&result),
                status: RunStatus::Ok,
            },
            Err(e) => self.failed(index, inputs, FailureKind::Simulation, e.to_string()),
        }
    }

    /// Runs `indices` in parallel (rayon's current pool) and returns their rows in the order
    /// of `indices`.
    pub fn run_indices(&self, indices: &[u64], hooks: Hooks<'_>) -> Vec<RunRow> {
        let total = indices.len() as u64;
        let done = AtomicU64::new(0);
        indices
            .par_iter()
            .map(|&i| {
                let row = self.run_one(i);
                if let Some(f) = hooks.on_row {
                    f(&row);
                }
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(f) = hooks.progress {
                    f(d, total);
                }
                row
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
            outputs: Vec::new(),
            status: RunStatus::Failed {
                kind,
                message: one_line(&message),
            },
        }
    }

    /// Every summary scalar as `phase.key`, the end state of the last phase as `mission.end_*`,
    /// and the requirement verdicts as `req.<name>`.
    fn outputs(&self, result: &MissionResult) -> Vec<(String, f64)> {
        let mut out: Vec<(String, f64)> =
            Vec::with_capacity(result.phases.iter().map(|p| p.summary.len()).sum::<usize>() + 8);
        for p in &result.phases {
            for e in p.summary.entries() {
                out.push((format!("{}.{}", p.phase, e.key), e.value));
            }
        }
        if let Some(last) = result.phases.last() {
            let end = &last.end;
            out.push(("mission.end_time_s".to_owned(), end.time_s));
            out.push(("mission.end_altitude_m".to_owned(), end.altitude_m));
            out.push(("mission.end_downrange_m".to_owned(), end.downrange_m));
            out.push(("mission.end_crossrange_m".to_owned(), end.crossrange_m));
            out.push(("mission.end_velocity_m_s".to_owned(), end.velocity_m_s));
        }
        for c in &self.requirements {
            let verdict = c.verdict(|k| out.iter().find(|(n, _)| n == k).map(|(_, v)| *v));
            let v = match verdict {
                Some(true) => 1.0,
                Some(false) => 0.0,
                None => f64::NAN,
            };
            out.push((c.column(), v));
        }
        out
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
    Ok(phases)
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
