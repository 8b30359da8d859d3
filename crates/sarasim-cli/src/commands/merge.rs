//! `sarasim merge DIR... --out DIR`: joins the output directories of the shards of one
//! campaign into the `runs.csv`, `stats.json` and plots of the whole campaign, byte-identical
//! to the files of one run over all indices.
//!
//! Each DIR must hold the `runs.csv` and `stats.json` that `sarasim montecarlo --shard K/M
//! --out DIR` wrote. The shards must belong to one campaign (same sarasim version, scenario
//! SHA-256, overrides, phases, seed, N, dispersed keys and requirements) and together hold
//! every run index 0..N exactly once; anything else is an error naming what differs or which
//! runs are missing.

use std::fs;
use std::path::PathBuf;

use clap::Args;
use sarasim::campaign::{CampaignInfo, ResultTable, campaign_stats};

use crate::commands::campaign_output::{
    DATA_FILES, RUNS_CSV, STATS_JSON, stats_table, write_campaign,
};
use crate::commands::print_stdout;
use crate::error::CliError;
use crate::outdir::OutDir;
use crate::plots::PlotFormats;

pub(crate) const MERGE_LONG_ABOUT: &str = concat!(
    "\
Join the output directories of the shards of one Monte Carlo campaign (sarasim montecarlo \
--shard K/M --out DIR) into runs.csv, stats.json and plots of the whole campaign: the same \
files, byte for byte, as one run over all indices.

",
    parquet_help!(),
    "

The shards must come from the same campaign (scenario SHA-256, --set overrides, phases, seed, \
--runs, sarasim version) and hold every run exactly once; otherwise merge fails and says what \
differs or which runs are missing. The directories may be given in any order, and give the \
same files in every order.

DIR belongs to one run (a lock, and a manifest of the files written, as for `sarasim run`); a \
non-empty directory that is not a sarasim output is refused unless --force.

Examples (two shards, then their merge; the glob does the same):
  sarasim montecarlo scenarios/sara-mc.toml --runs 1000 --shard 1/2 --out mc/shard_1
  sarasim montecarlo scenarios/sara-mc.toml --runs 1000 --shard 2/2 --out mc/shard_2
  sarasim merge mc/shard_1 mc/shard_2 --out mc/all
  sarasim merge mc/shard_* --out mc/all
  sarasim merge mc/shard_1 mc/shard_2 --out mc/all --plots svg"
);

/// Arguments of `sarasim merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' output directories.
    #[arg(value_name = "DIR", required = true)]
    pub dirs: Vec<PathBuf>,
    /// Where to write the merged runs.csv, stats.json and plots.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Write into DIR even when it is not empty and holds no sarasim output (no
    /// DIR/.sarasim-manifest.json); the files already there are left alone.
    #[arg(long)]
    pub force: bool,
    /// Which plot files to write: svg, png, both or none.
    #[arg(long, value_name = "KIND", value_enum, default_value_t = PlotFormats::Both)]
    pub plots: PlotFormats,
}

fn read(path: &std::path::Path) -> Result<String, CliError> {
    fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("cannot read `{}`: {e}", path.display())))
}

/// Reads, checks and merges the shards, writes the result and prints its statistics.
pub fn merge(args: &MergeArgs) -> Result<(), CliError> {
    #[derive(serde::Deserialize)]
    struct Doc {
        campaign: CampaignInfo,
    }
    // Taken first, so that a second merge into DIR is refused before any work.
    let out = OutDir::claim(&args.out, "merge", args.force)?;
    let mut infos: Vec<(PathBuf, CampaignInfo)> = Vec::new();
    let mut tables = Vec::new();
    for dir in &args.dirs {
        let stats_path = dir.join(STATS_JSON);
        let doc: Doc = serde_json::from_str(&read(&stats_path)?).map_err(|e| {
            CliError::Input(format!(
                "`{}` is not a campaign's stats.json: {e}",
                stats_path.display()
            ))
        })?;
        let runs_path = dir.join(RUNS_CSV);
        let table = ResultTable::from_csv(&read(&runs_path)?, doc.campaign.inputs.len())
            .map_err(|e| CliError::Input(format!("`{}`: {e}", runs_path.display())))?;
        if table.inputs != doc.campaign.inputs {
            return Err(CliError::Input(format!(
                "`{}` does not have the input columns its stats.json lists",
                runs_path.display()
            )));
        }
        infos.push((dir.clone(), doc.campaign));
        tables.push(table);
    }
    let (first_dir, first) = &infos[0];
    for (dir, info) in &infos[1..] {
        if !first.same_campaign(info) {
            return Err(CliError::Input(format!(
                "`{}` and `{}` are not shards of the same campaign: {}",
                first_dir.display(),
                dir.display(),
                first.differences(info).join("; ")
            )));
        }
    }
    let table = ResultTable::merge(tables, first.runs)
        .map_err(|e| CliError::Input(format!("cannot merge: {e}")))?;
    let mut info = first.clone();
    info.shard = "1/1".to_owned();
    // Shards may name the scenario file differently; the document must not depend on the
    // order the directories were given in.
    if let Some(name) = infos.iter().map(|(_, i)| &i.scenario).min() {
        info.scenario.clone_from(name);
    }
    let stats = campaign_stats(&info, &table);
    out.clear_previous(&[])?;
    let written = write_campaign(&out, &table, &stats, args.plots)?;
    out.finish()?;
    eprintln!(
        "merged {} shard(s), {} runs: wrote {}",
        args.dirs.len(),
        table.rows.len(),
        written
            .iter()
            .take(DATA_FILES)
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    print_stdout(&stats_table(&stats))
}
