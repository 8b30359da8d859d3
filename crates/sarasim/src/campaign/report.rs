//! The campaign's identity and statistics document (`stats.json`).
//!
//! [`CampaignInfo`] says which campaign a table belongs to (scenario hash, overrides, phases,
//! seed, N, input keys, requirement limits) so that shards of different campaigns are not
//! merged. [`campaign_stats`] is a pure function of that identity and the [`ResultTable`]: over
//! the rows with status ok, [`describe`] of every input and output, and for each requirement the
//! fraction of runs meeting it with its 95 % Wilson interval, and for a campaign with a site
//! the landing ellipses ([`super::landing`]). A merged or resumed table thus
//! yields the same document, byte for byte, as one uninterrupted run.

use serde::{Deserialize, Serialize};

use super::landing::{LandingDispersion, SiteInfo, landing_dispersion};
use super::requirements::RequirementCheck;
use super::results::{ResultTable, RunStatus};
use super::stats::{describe, wilson};
use crate::mission::Sense;

/// Which campaign a result belongs to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CampaignInfo {
    /// The sarasim version that ran it.
    pub sarasim_version: String,
    /// The scenario file as named on the command line.
    pub scenario: String,
    /// SHA-256 of the scenario file's bytes, hex.
    pub scenario_sha256: String,
    /// The files the scenario names (aerodynamic tables) with the SHA-256 of their text.
    #[serde(default)]
    pub scenario_files: Vec<FileHash>,
    /// The `--set` overrides, as given.
    pub overrides: Vec<String>,
    /// The phases run.
    pub phases: Vec<String>,
    /// The campaign seed.
    pub seed: u64,
    /// Number of runs N of the whole campaign.
    pub runs: u64,
    /// The shard, `K/M` (`1/1` for the whole campaign or a merge of all shards).
    pub shard: String,
    /// The input columns (expanded dispersion keys).
    pub inputs: Vec<String>,
    /// The requirement checks.
    pub requirements: Vec<RequirementInfo>,
    /// Where the flights start (`[environment.site]` with latitude and longitude); absent
    /// for a campaign off the map.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub site: Option<SiteInfo>,
}

/// A file a scenario names, as recorded in the campaign identity.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileHash {
    /// The name as written in the scenario.
    pub name: String,
    /// SHA-256 of its text, hex (empty when it could not be read).
    pub sha256: String,
}

/// A requirement check as recorded in the campaign identity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RequirementInfo {
    /// The `[requirements]` key.
    pub name: String,
    /// Its limit (config units).
    pub limit: f64,
    /// Upper (`max`) or lower (`min`) bound.
    #[serde(default)]
    pub sense: Sense,
    /// The output columns compared with it.
    pub outputs: Vec<String>,
}

impl From<&RequirementCheck> for RequirementInfo {
    fn from(c: &RequirementCheck) -> Self {
        RequirementInfo {
            name: c.name.clone(),
            limit: c.limit,
            sense: c.sense,
            outputs: c.outputs.clone(),
        }
    }
}

impl CampaignInfo {
    /// True when `other` is a shard of the same campaign (everything but `shard` equal).
    pub fn same_campaign(&self, other: &CampaignInfo) -> bool {
        let mut o = other.clone();
        o.shard.clone_from(&self.shard);
        // The scenario may have been named differently on different machines; the hash counts.
        o.scenario.clone_from(&self.scenario);
        *self == o
    }

    /// What differs from `other`, for an error message.
    pub fn differences(&self, other: &CampaignInfo) -> Vec<String> {
        let mut d = Vec::new();
        let mut cmp = |name: &str, a: String, b: String| {
            if a != b {
                d.push(format!("{name}: {a} vs {b}"));
            }
        };
        cmp(
            "sarasim version",
            self.sarasim_version.clone(),
            other.sarasim_version.clone(),
        );
        cmp(
            "scenario sha256",
            self.scenario_sha256.clone(),
            other.scenario_sha256.clone(),
        );
        cmp(
            "scenario files",
            format!("{:?}", self.scenario_files),
            format!("{:?}", other.scenario_files),
        );
        cmp(
            "overrides",
            self.overrides.join(" "),
            other.overrides.join(" "),
        );
        cmp("phases", self.phases.join(","), other.phases.join(","));
        cmp("seed", self.seed.to_string(), other.seed.to_string());
        cmp("runs", self.runs.to_string(), other.runs.to_string());
        cmp("inputs", self.inputs.join(","), other.inputs.join(","));
        cmp(
            "requirements",
            format!("{:?}", self.requirements),
            format!("{:?}", other.requirements),
        );
        cmp(
            "site",
            format!("{:?}", self.site),
            format!("{:?}", other.site),
        );
        d
    }
}

/// Statistics of one column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ColumnStats {
    /// The column.
    pub name: String,
    /// Finite samples among the ok runs.
    pub count: usize,
    /// Mean (null without samples).
    pub mean: Option<f64>,
    /// Standard deviation, n − 1.
    pub std: Option<f64>,
    /// Smallest value.
    pub min: Option<f64>,
    /// Largest value.
    pub max: Option<f64>,
    /// 1st percentile.
    pub p1: Option<f64>,
    /// 5th percentile.
    pub p5: Option<f64>,
    /// Median.
    pub p50: Option<f64>,
    /// 95th percentile.
    pub p95: Option<f64>,
    /// 99th percentile.
    pub p99: Option<f64>,
}

impl ColumnStats {
    fn of(name: &str, values: &[f64]) -> Self {
        let s = describe(values);
        // percentiles are at stats::PERCENTILES = 1, 5, 50, 95, 99
        let p = |i: usize| s.as_ref().map(|s| s.percentiles[i]);
        ColumnStats {
            name: name.to_owned(),
            count: s.as_ref().map_or(0, |s| s.count),
            mean: s.as_ref().map(|s| s.mean),
            std: s.as_ref().map(|s| s.std),
            min: s.as_ref().map(|s| s.min),
            max: s.as_ref().map(|s| s.max),
            p1: p(0),
            p5: p(1),
            p50: p(2),
            p95: p(3),
            p99: p(4),
        }
    }
}

/// The probability of meeting one requirement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RequirementStats {
    /// The `[requirements]` key.
    pub name: String,
    /// The limit (config units).
    pub limit: f64,
    /// Upper (`max`) or lower (`min`) bound.
    #[serde(default)]
    pub sense: Sense,
    /// The output columns compared with it.
    pub outputs: Vec<String>,
    /// Ok runs that met it.
    pub successes: usize,
    /// Ok runs where it could be evaluated.
    pub trials: usize,
    /// successes / trials (null without trials).
    pub probability: Option<f64>,
    /// Lower bound of the 95 % Wilson interval.
    pub lower_95: f64,
    /// Upper bound of the 95 % Wilson interval.
    pub upper_95: f64,
}

/// Run counts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunCounts {
    /// Rows in the table.
    pub total: usize,
    /// Rows with status ok.
    pub ok: usize,
    /// Failed rows by status (`sample_error`, `load_error`, `sim_error`).
    pub failed: Vec<(String, usize)>,
}

/// The `stats.json` document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CampaignStats {
    /// Which campaign.
    pub campaign: CampaignInfo,
    /// How many runs ended how.
    pub runs: RunCounts,
    /// Statistics of the drawn inputs over the ok runs.
    pub inputs: Vec<ColumnStats>,
    /// Statistics of every output column (but the verdicts and the solver's work) over the
    /// ok runs.
    pub outputs: Vec<ColumnStats>,
    /// Statistics of the integrator's work (`solver.phase.rhs_evaluations`) over the ok runs:
    /// numerical diagnostics, kept apart from the physical outputs.
    #[serde(default)]
    pub solver: Vec<ColumnStats>,
    /// Probability of meeting each requirement.
    pub requirements: Vec<RequirementStats>,
    /// The landing points' centre and 1, 2, 3 σ ellipses on the map, for a campaign with a
    /// site (and at least three landings).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landing: Option<LandingDispersion>,
}

/// The statistics of `table`, a result of the campaign `info`.
pub fn campaign_stats(info: &CampaignInfo, table: &ResultTable) -> CampaignStats {
    let ok = table.rows.iter().filter(|r| r.status.is_ok()).count();
    let mut failed: Vec<(String, usize)> = Vec::new();
    for r in &table.rows {
        if let RunStatus::Failed { kind, .. } = &r.status {
            match failed.iter_mut().find(|(k, _)| k == kind.as_str()) {
                Some((_, n)) => *n += 1,
                None => failed.push((kind.as_str().to_owned(), 1)),
            }
        }
    }
    failed.sort();
    let column = |name: &str| table.ok_column(name).unwrap_or_default();
    let inputs = table
        .inputs
        .iter()
        .map(|c| ColumnStats::of(c, &column(c)))
        .collect();
    let outputs = table
        .outputs
        .iter()
        .filter(|c| {
            !c.starts_with(super::requirements::COLUMN_PREFIX)
                && !c.starts_with(super::runner::SOLVER_PREFIX)
        })
        .map(|c| ColumnStats::of(c, &column(c)))
        .collect();
    let solver = table
        .outputs
        .iter()
        .filter(|c| c.starts_with(super::runner::SOLVER_PREFIX))
        .map(|c| ColumnStats::of(c, &column(c)))
        .collect();
    let requirements = info
        .requirements
        .iter()
        .map(|r| {
            let verdicts = column(&format!("{}{}", super::requirements::COLUMN_PREFIX, r.name));
            let trials = verdicts.iter().filter(|v| !v.is_nan()).count();
            let successes = verdicts.iter().filter(|v| **v > 0.5).count();
            let w = wilson(successes, trials);
            RequirementStats {
                name: r.name.clone(),
                limit: r.limit,
                sense: r.sense,
                outputs: r.outputs.clone(),
                successes,
                trials,
                probability: (trials > 0).then_some(w.estimate),
                lower_95: w.lower,
                upper_95: w.upper,
            }
        })
        .collect();
    CampaignStats {
        campaign: info.clone(),
        runs: RunCounts {
            total: table.rows.len(),
            ok,
            failed,
        },
        inputs,
        outputs,
        solver,
        requirements,
        landing: info
            .site
            .as_ref()
            .and_then(|site| landing_dispersion(site, table)),
    }
}
