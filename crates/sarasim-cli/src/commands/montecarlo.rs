//! `sarasim montecarlo SCENARIO --runs N [--seed S] [--set KEY=VALUE]... [--phase NAME]...
//! [--shard K/M|slurm] [--out DIR]`: a Monte Carlo campaign over the scenario's
//! `[[dispersions]]`, in parallel, reproducible run by run, shardable, resumable.
//!
//! Resume: with `--out DIR`, every finished run is appended to `DIR/runs.partial.jsonl` (one
//! JSON line per run, numbers as exact decimal strings; flushed every 64 runs or every
//! second). Its first line records the campaign (scenario hash, overrides, phases, seed, N,
//! shard). Started again with the same arguments, the command keeps the complete lines of
//! that file (a line cut short by the interruption is dropped), runs only the missing
//! indices, and writes the same `runs.csv` and `stats.json` as an uninterrupted run; the
//! partial file is removed at the end. A partial file of another campaign is an error.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use clap::Args;
use sarasim::campaign::report::{FileHash, RequirementInfo};
use sarasim::campaign::results::{PartialLines, PartialReader};
use sarasim::campaign::runner::Files;
use sarasim::campaign::shard::Shard;
use sarasim::campaign::{
    Campaign, CampaignError, CampaignInfo, CampaignSpec, Hooks, ResultTable, RunRow, campaign_stats,
};
use sarasim::phase::PhaseName;
use sarasim::scenario::Override;

use crate::commands::campaign_output::{stats_json, write_campaign, written_note};
use crate::commands::campaign_progress::{Interrupt, Progress, resume_command};
use crate::commands::campaign_summary::{Figures, summary_text};
use crate::commands::print_stdout;
use crate::error::CliError;
use crate::input::{ScenarioSource, sha256_hex};
use crate::outdir::OutDir;
use crate::plots::PlotFormats;

/// The partial results file of an interrupted campaign.
pub const PARTIAL: &str = "runs.partial.jsonl";

/// Rows buffered before the partial file is flushed.
const FLUSH_ROWS: usize = 64;
/// Longest time between flushes of the partial file.
const FLUSH_INTERVAL: Duration = Duration::from_secs(1);

/// Most runs one campaign may have.
pub const MAX_RUNS: u64 = 100_000_000;

pub(crate) const MONTECARLO_LONG_ABOUT: &str = concat!(
    "\
Run a Monte Carlo campaign: N flights of the scenario, each with the values of its \
[[dispersions]] drawn afresh (docs/scenario.md), in parallel.

Run i draws from a random generator keyed by (seed, i) alone, so its row is the same whatever \
the number of threads and however the runs are split into shards. A failed run (a drawn value \
the scenario rejects, a phase that fails) is a row with its status, not the end of the campaign.

With --out DIR it writes DIR/runs.csv (one row per run: index, drawn inputs, every summary \
scalar as phase.key, the mission's end state, requirement verdicts req.<name>, status, error), \
DIR/stats.json (mean, std, min, max, percentiles 1/5/50/95/99 of every input and output, and \
for each [requirements] limit the probability of meeting it with a 95 % Wilson interval, over \
the ok runs) and plots in DIR/plots/ (histograms of the main outputs, the landing points with \
their 95 % ellipse, G_m against the separation offset; SVG and PNG, or as --plots says). \
For a scenario with [environment.site] (latitude_deg, longitude_deg, heading_deg) it also \
writes DIR/landing.geojson and DIR/landing.kml (the landing points, their mean and the 1, 2, \
3 σ ellipses, for GIS and Google Earth), stats.json gets the ellipses (centre latitude and \
longitude, semi-axes in m, azimuth of the major axis) and they are printed after the \
requirements.

It prints, within 100 columns: the run counts, each requirement's probability with its 95 % \
interval, then the key figures (mean, σ, p1, p99, min, max) of the requirements' outputs and of \
the mission block; --all lists every input and output, --json prints stats.json's document, \
--quiet only the counts and the requirements. Progress goes to stderr: a bar on a terminal, a \
line every --progress-every seconds otherwise (a batch log). Ctrl-C stops the runs, keeps the \
finished ones in DIR/runs.partial.jsonl and prints the command that resumes (exit code 130).

--replay I flies run I alone with its drawn values and writes into --out DIR what `sarasim run` \
writes (every phase's history, mission.csv, summary.json with the draws as --set overrides, \
plots); its summary values are row I of runs.csv: the worst case of a campaign, seen whole.

",
    parquet_help!(),
    "

An interrupted campaign resumes: run the same command again and only the runs not yet written \
(DIR/runs.partial.jsonl) are run.

--shard K/M runs only the K-th of M contiguous blocks of the indices; `sarasim merge` joins the \
shards' directories into the result of one run. --shard slurm takes K and M from a Slurm job \
array (SLURM_ARRAY_TASK_ID, _MIN, _STEP, _COUNT). Threads: RAYON_NUM_THREADS (default: all \
cores). See docs/cluster.md.

Examples:
  sarasim montecarlo scenarios/sara-mc.toml --runs 10000 --out mc
  sarasim montecarlo scenarios/sara-mc.toml --runs 1000 --phase separation --phase restrainer --phase coast
  sarasim montecarlo scenarios/sara-mc.toml --runs 10000 --shard 2/3 --out mc/shard2
  sarasim montecarlo scenarios/sara-mc.toml --runs 500 --seed 7 --set platform.mass_kg=220 --out mc7
  sarasim montecarlo scenarios/sara-mc.toml --runs 200 --plots none --out mc-data
  sarasim montecarlo scenarios/sara-mc.toml --runs 200 --replay 7 --out mc-run7"
);

/// `--shard`: a fixed K/M, or `slurm` for the job array's task.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShardArg {
    /// `K/M`.
    Fixed(Shard),
    /// From SLURM_ARRAY_TASK_* variables.
    Slurm,
}

impl FromStr for ShardArg {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.eq_ignore_ascii_case("slurm") {
            return Ok(ShardArg::Slurm);
        }
        s.parse::<Shard>()
            .map(ShardArg::Fixed)
            .map_err(|e| format!("{e} (or `slurm` for a Slurm job array task)"))
    }
}

impl ShardArg {
    /// The shard, reading the Slurm variables through `env` for [`ShardArg::Slurm`]:
    /// K = (SLURM_ARRAY_TASK_ID − MIN)/STEP + 1, M = SLURM_ARRAY_TASK_COUNT.
    pub fn resolve(self, env: impl Fn(&str) -> Option<String>) -> Result<Shard, CliError> {
        match self {
            ShardArg::Fixed(s) => Ok(s),
            ShardArg::Slurm => {
                let var = |name: &str, default: Option<u64>| -> Result<u64, CliError> {
                    match env(name) {
                        Some(v) => v.trim().parse().map_err(|_| {
                            CliError::Input(format!("--shard slurm: {name}=`{v}` is not a number"))
                        }),
                        None => default.ok_or_else(|| {
                            CliError::Input(format!(
                                "--shard slurm: {name} is not set (not inside a Slurm job array?)"
                            ))
                        }),
                    }
                };
                let id = var("SLURM_ARRAY_TASK_ID", None)?;
                let count = var("SLURM_ARRAY_TASK_COUNT", None)?;
                let min = var("SLURM_ARRAY_TASK_MIN", Some(0))?;
                let step = var("SLURM_ARRAY_TASK_STEP", Some(1))?.max(1);
                let k = id.checked_sub(min).map(|d| d / step + 1);
                match k {
                    Some(index) if index >= 1 && index <= count => Ok(Shard { index, count }),
                    _ => Err(CliError::Input(format!(
                        "--shard slurm: task {id} (min {min}, step {step}) is not one of \
                         {count} tasks"
                    ))),
                }
            }
        }
    }
}

/// Arguments of `sarasim montecarlo`.
// The field docs are `--help` text (clap prints them as written), not Markdown for rustdoc.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Debug, Args)]
pub struct MontecarloArgs {
    /// The scenario file (TOML), with its [[dispersions]] and [requirements].
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// Number of runs N of the whole campaign (indices 0..N).
    #[arg(long, value_name = "N")]
    pub runs: u64,
    /// The campaign seed: run i draws from a generator keyed by (seed, i).
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Override a scenario key in every run (repeatable), before the draws.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<Override>,
    /// A phase to run (repeatable). Default: every configured phase.
    #[arg(long = "phase", value_name = "NAME")]
    pub phases: Vec<PhaseName>,
    /// Run only shard K of M (1-based), or `slurm` to take it from the job array task.
    #[arg(long, value_name = "K/M")]
    pub shard: Option<ShardArg>,
    /// Write runs.csv, stats.json and plots/ into DIR (created if missing); resume from
    /// DIR/runs.partial.jsonl if an earlier run of this campaign was interrupted.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write into DIR even when it is not empty and holds no sarasim output (no
    /// DIR/.sarasim-manifest.json); the files already there are left alone.
    #[arg(long)]
    pub force: bool,
    /// Which plot files to write with --out: svg, png, both or none.
    #[arg(long, value_name = "KIND", value_enum, default_value_t = PlotFormats::Both)]
    pub plots: PlotFormats,
    /// Print the statistics of every input and output, not only the key figures (the
    /// requirements' outputs and the mission block).
    #[arg(long, conflicts_with_all = ["json", "quiet"])]
    pub all: bool,
    /// Print stats.json's document instead of the summary.
    #[arg(long, conflicts_with = "quiet")]
    pub json: bool,
    /// Print only the run counts and the requirements; no progress, no notes on stderr.
    #[arg(long)]
    pub quiet: bool,
    /// Seconds between two progress lines when stderr is not a terminal (a batch log).
    #[arg(long, value_name = "SECONDS", default_value_t = 5.0)]
    pub progress_every: f64,
    /// Fly run I alone, with its drawn values, as `sarasim run` would: full histories,
    /// summary.json and plots in --out DIR (required). Its summary values are row I of the
    /// campaign's runs.csv.
    #[arg(long, value_name = "I", requires = "out", conflicts_with_all = ["shard", "all", "quiet"])]
    pub replay: Option<u64>,
}

/// The campaign's identity record.
pub fn campaign_info(source: &ScenarioSource, campaign: &Campaign, shard: Shard) -> CampaignInfo {
    let spec = campaign.spec();
    CampaignInfo {
        sarasim_version: crate::build_version().to_owned(),
        // The file name only: the same campaign started as `./s.toml` or `/abs/s.toml` (or
        // on another machine) is one campaign; the SHA-256 identifies the content.
        scenario: source
            .path
            .file_name()
            .map_or_else(|| source.name(), |n| n.to_string_lossy().into_owned()),
        scenario_sha256: source.sha256.clone(),
        scenario_files: campaign
            .files_read()
            .into_iter()
            .map(|(name, text)| FileHash {
                name,
                sha256: text.map(|t| sha256_hex(t.as_bytes())).unwrap_or_default(),
            })
            .collect(),
        overrides: spec.overrides.iter().map(|o| o.raw.clone()).collect(),
        phases: campaign.phases().iter().map(|p| p.to_string()).collect(),
        seed: spec.seed,
        runs: spec.runs,
        shard: shard.to_string(),
        inputs: campaign.inputs().to_vec(),
        requirements: campaign
            .requirements()
            .iter()
            .map(RequirementInfo::from)
            .collect(),
        site: campaign.site(),
    }
}

fn campaign_error(e: CampaignError) -> CliError {
    CliError::Input(e.to_string())
}

/// The appending side of the partial file, shared by the worker threads. A write error is
/// kept and raises `stop`, so that the campaign ends at once instead of computing runs it
/// could not keep.
struct PartialWriter<'s, W: Write> {
    w: BufWriter<W>,
    lines: PartialLines,
    line: String,
    pending: usize,
    last_flush: Instant,
    error: Option<std::io::Error>,
    stop: &'s AtomicBool,
}

impl<'s, W: Write> PartialWriter<'s, W> {
    fn new(w: W, stop: &'s AtomicBool) -> Self {
        PartialWriter {
            w: BufWriter::new(w),
            lines: PartialLines::default(),
            line: String::new(),
            pending: 0,
            last_flush: Instant::now(),
            error: None,
            stop,
        }
    }

    fn push(&mut self, row: &RunRow) {
        if self.error.is_some() {
            return;
        }
        self.line.clear();
        self.lines.push_row(row, &mut self.line);
        let r = self.w.write_all(self.line.as_bytes()).and_then(|()| {
            self.pending += 1;
            if self.pending >= FLUSH_ROWS || self.last_flush.elapsed() >= FLUSH_INTERVAL {
                self.pending = 0;
                self.last_flush = Instant::now();
                self.w.flush()
            } else {
                Ok(())
            }
        });
        if let Err(e) = r {
            self.error = Some(e);
            self.stop.store(true, Ordering::Relaxed);
        }
    }

    /// Flushes what is buffered; the first error met, if any.
    fn close(mut self) -> Result<(), std::io::Error> {
        let flushed = self.w.flush();
        match self.error.take() {
            Some(e) => Err(e),
            None => flushed,
        }
    }
}

/// What [`run_with_partial`] ran: the rows, the error writing the partial file, and the
/// error of a requirement on an output the runs do not have.
struct Ran {
    rows: Vec<RunRow>,
    write_error: Option<std::io::Error>,
    requirement_error: Option<String>,
}

/// Runs `todo`, appending every finished row to `partial` when given; a write error there
/// stops the campaign (runs under way finish, no new one starts) and is returned with the
/// rows that were computed. The first ok row is checked against the requirements' outputs
/// ([`Campaign::check_row`]; `checked` when an earlier row already was): an unknown output
/// stops the campaign too.
fn run_with_partial<W: Write + Send>(
    campaign: &Campaign,
    todo: &[u64],
    partial: Option<W>,
    progress: &(dyn Fn(u64, u64) + Sync),
    checked: bool,
    stop: &AtomicBool,
) -> Ran {
    let writer = partial.map(|w| Mutex::new(PartialWriter::new(w, stop)));
    let checked = AtomicBool::new(checked);
    let requirement_error: Mutex<Option<String>> = Mutex::new(None);
    let on_row = |row: &RunRow| {
        if row.status.is_ok()
            && !checked.swap(true, Ordering::Relaxed)
            && let Err(e) = campaign.check_row(row)
        {
            if let Ok(mut slot) = requirement_error.lock() {
                *slot = Some(e);
            }
            stop.store(true, Ordering::Relaxed);
        }
        if let Some(w) = &writer
            && let Ok(mut w) = w.lock()
        {
            w.push(row);
        }
    };
    let rows = campaign.run_indices(
        todo,
        Hooks {
            progress: Some(progress),
            on_row: Some(&on_row),
            stop: Some(stop),
        },
    );
    let write_error = writer.and_then(|w| match w.into_inner() {
        Ok(w) => w.close().err(),
        Err(_) => Some(std::io::Error::other("partial file writer poisoned")),
    });
    Ran {
        rows,
        write_error,
        requirement_error: requirement_error.into_inner().ok().flatten(),
    }
}

/// Reads the complete rows of an earlier, interrupted run of the same campaign from `path`
/// (rows of this shard only, first occurrence of each index). `Ok(None)` when there is no
/// partial file.
pub fn read_partial(
    path: &Path,
    info: &CampaignInfo,
    range: &std::ops::Range<u64>,
) -> Result<Option<Vec<RunRow>>, CliError> {
    let file = match File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => {
            return Err(CliError::Output(format!(
                "cannot read `{}`: {e}",
                path.display()
            )));
        }
    };
    // Read line by line (at a million runs the file is gigabytes); only complete lines count:
    // whatever follows the last line break is dropped.
    let mut reader = BufReader::with_capacity(1 << 16, file);
    let mut line: Vec<u8> = Vec::new();
    let read_error =
        |e: std::io::Error| CliError::Output(format!("cannot read `{}`: {e}", path.display()));
    let mut next_line = |line: &mut Vec<u8>| -> Result<bool, CliError> {
        line.clear();
        let n = reader.read_until(b'\n', line).map_err(read_error)?;
        Ok(n > 0 && line.last() == Some(&b'\n'))
    };
    #[derive(serde::Deserialize)]
    struct Header {
        campaign: CampaignInfo,
    }
    if !next_line(&mut line)? {
        if line.is_empty() {
            // Interrupted before even the header was written.
            return Ok(Some(Vec::new()));
        }
        return Err(not_partial(path));
    }
    let Ok(header) = serde_json::from_slice::<Header>(&line) else {
        return Err(not_partial(path));
    };
    if header.campaign.shard != info.shard || !header.campaign.same_campaign(info) {
        let mut diff = info.differences(&header.campaign);
        if header.campaign.shard != info.shard {
            diff.push(format!(
                "shard: {} vs {}",
                info.shard, header.campaign.shard
            ));
        }
        return Err(CliError::Input(format!(
            "`{}` holds runs of a different campaign ({}); remove it or choose another --out",
            path.display(),
            diff.join("; ")
        )));
    }
    let mut seen = std::collections::HashSet::new();
    let mut lines = PartialReader::default();
    let mut rows = Vec::new();
    while next_line(&mut line)? {
        let Ok(text) = std::str::from_utf8(&line) else {
            continue;
        };
        if let Some(r) = lines.read_line(text.trim_end_matches('\n'))
            && range.contains(&r.index)
            && r.inputs.len() == info.inputs.len()
            && seen.insert(r.index)
        {
            rows.push(r);
        }
    }
    Ok(Some(rows))
}

fn not_partial(path: &Path) -> CliError {
    CliError::Input(format!(
        "`{}` is not a partial campaign file; remove it to start afresh",
        path.display()
    ))
}

fn header_line(info: &CampaignInfo) -> Result<String, CliError> {
    serde_json::to_string(&serde_json::json!({ "campaign": info }))
        .map(|s| s + "\n")
        .map_err(|e| CliError::Output(format!("cannot format the campaign record: {e}")))
}

/// Files the scenario names, read relative to its directory (as `sarasim run` does).
pub fn scenario_files(scenario: &Path) -> Files {
    let dir = scenario.parent().map(Path::to_path_buf).unwrap_or_default();
    Files::new(move |name: &str| crate::input::read_text_bounded(&dir.join(name), "file"))
}

/// Runs the campaign (or its shard), writes the files and prints the statistics.
pub fn montecarlo(args: &MontecarloArgs) -> Result<(), CliError> {
    if args.runs == 0 || args.runs > MAX_RUNS {
        return Err(CliError::Input(format!(
            "--runs must be 1 to {MAX_RUNS} (got {})",
            args.runs
        )));
    }
    if !(args.progress_every.is_finite() && args.progress_every >= 0.0) {
        return Err(CliError::Input(format!(
            "--progress-every must be a number of seconds >= 0 (got {})",
            args.progress_every
        )));
    }
    let shard = match args.shard {
        Some(s) => s.resolve(|k| std::env::var(k).ok())?,
        None => Shard::WHOLE,
    };
    let source = ScenarioSource::read(&args.scenario)?;
    if !args.quiet {
        source.warn(&args.set);
    }
    let campaign = Campaign::new(CampaignSpec {
        text: source.text.clone(),
        origin: source.name(),
        overrides: args.set.clone(),
        phases: args.phases.clone(),
        seed: args.seed,
        runs: args.runs,
        files: scenario_files(&source.path),
    })
    .map_err(campaign_error)?;
    if let Some(index) = args.replay {
        return replay(args, &campaign, index);
    }
    if campaign.dispersions().is_empty() {
        eprintln!(
            "warning: `{}` has no [[dispersions]]: every run of the campaign flies the same \
             nominal scenario (docs/scenario.md, \"Dispersions\")",
            source.name()
        );
    }
    let info = campaign_info(&source, &campaign, shard);
    let range = campaign.shard_range(shard);
    let note = |text: &str| {
        if !args.quiet {
            eprintln!("{text}");
        }
    };

    // Resume from, and then append to, the partial file.
    let mut done: Vec<RunRow> = Vec::new();
    let mut partial: Option<File> = None;
    let out = match &args.out {
        Some(dir) => Some(OutDir::claim(dir, "montecarlo", args.force)?),
        None => None,
    };
    let partial_path = out.as_ref().map(|o| o.dir().join(PARTIAL));
    if let (Some(out), Some(path)) = (&out, &partial_path) {
        // The partial file of the same campaign is continued (checked before anything goes);
        // everything else an earlier run wrote here is removed.
        let resumed = read_partial(path, &info, &range)?;
        out.clear_previous(&[PARTIAL])?;
        if let Some(rows) = resumed {
            done = rows;
            note(&format!(
                "resuming: {} of {} runs of this campaign{} already done ({})",
                done.len(),
                range.end - range.start,
                if shard == Shard::WHOLE {
                    String::new()
                } else {
                    format!(" (shard {shard})")
                },
                path.display()
            ));
        }
        let header = header_line(&info)?;
        out.write(PARTIAL, |w| {
            w.write_all(header.as_bytes())?;
            let mut lines = PartialLines::default();
            let mut text = String::new();
            for r in &done {
                text.clear();
                lines.push_row(r, &mut text);
                w.write_all(text.as_bytes())?;
            }
            Ok(())
        })?;
        let file = OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| CliError::Output(format!("cannot append to `{}`: {e}", path.display())))?;
        partial = Some(file);
    }
    // A resumed campaign checks its requirements' outputs on the rows it already has.
    let first_ok = done.iter().find(|r| r.status.is_ok());
    if let Some(row) = first_ok {
        campaign.check_row(row).map_err(CliError::Input)?;
    }
    let have: std::collections::HashSet<u64> = done.iter().map(|r| r.index).collect();
    let todo: Vec<u64> = range.clone().filter(|i| !have.contains(i)).collect();

    let progress = Progress::new(
        range.end - range.start,
        done.len() as u64,
        args.progress_every,
        args.quiet,
    );
    let tick = |_: u64, _: u64| progress.tick();
    let stop = std::sync::Arc::new(AtomicBool::new(false));
    let interrupt = Interrupt::register(&stop);
    let started = Instant::now();
    let ran = run_with_partial(&campaign, &todo, partial, &tick, first_ok.is_some(), &stop);
    drop(interrupt);
    let elapsed = started.elapsed().as_secs_f64();
    progress.finish();
    let partial_text = partial_path
        .as_ref()
        .map_or_else(String::new, |p| p.display().to_string());
    if let Some(e) = ran.write_error {
        return Err(CliError::Output(format!(
            "cannot write `{partial_text}`: {e}\nthe campaign stopped after {} of its {} runs; \
             the runs written before the error stay in `{partial_text}`: free space and run the \
             same command again to resume",
            done.len() + ran.rows.len(),
            range.end - range.start
        )));
    }
    if let Some(e) = ran.requirement_error {
        // The scenario must change, so these runs could not be resumed: nothing is kept.
        if let Some(out) = &out {
            out.remove(PARTIAL)?;
        }
        return Err(CliError::Input(e));
    }
    let fresh = ran.rows;
    let n_fresh = fresh.len();
    let total_done = done.len() + n_fresh;
    if total_done < todo.len() + done.len() {
        // Only Ctrl-C stops the runs short otherwise.
        let total = range.end - range.start;
        return Err(CliError::Interrupted(match &out {
            Some(_) => format!(
                "interrupted: {total_done} of {total} runs done, kept in `{partial_text}`; \
                 to resume, run the same command again:\n  {}",
                resume_command()
            ),
            None => format!(
                "interrupted: {total_done} of {total} runs done, none kept (no --out); with \
                 --out DIR a campaign keeps every finished run and resumes (docs/cluster.md)"
            ),
        }));
    }
    done.extend(fresh);
    let table = ResultTable::from_rows(campaign.inputs(), done);
    let stats = campaign_stats(&info, &table);
    for w in campaign.work_warnings(&stats) {
        eprintln!("warning: {w}");
    }
    if n_fresh > 0 {
        note(&format!(
            "{n_fresh} runs in {elapsed:.2} s ({:.0} runs/s, {} threads)",
            n_fresh as f64 / elapsed.max(1e-9),
            rayon::current_num_threads()
        ));
    }
    if let Some(out) = &out {
        let dir = out.dir();
        let written = write_campaign(out, &table, &stats, args.plots)?;
        out.remove(PARTIAL)?;
        out.finish()?;
        note(&written_note(dir, &written));
    }
    let failed = stats.runs.total - stats.runs.ok;
    if failed > 0 {
        note(&format!(
            "{failed} of {} runs failed (see the status and error columns)",
            stats.runs.total
        ));
    }
    if args.json {
        print_stdout(&stats_json(&stats)?)
    } else {
        let figures = if args.quiet {
            Figures::None
        } else if args.all {
            Figures::All
        } else {
            Figures::Key
        };
        print_stdout(&summary_text(&stats, figures))
    }
}

/// `--replay I`: run I of the campaign, flown alone with its drawn values as `sarasim run`
/// with the user's `--set` and the draws as `--set` flies it.
fn replay(args: &MontecarloArgs, campaign: &Campaign, index: u64) -> Result<(), CliError> {
    if index >= args.runs {
        return Err(CliError::Input(format!(
            "--replay {index}: the campaign's runs are 0 to {} (--runs {})",
            args.runs - 1,
            args.runs
        )));
    }
    let set = campaign.run_overrides(index).map_err(|row| {
        CliError::Input(format!(
            "--replay {index}: run {index} of this campaign does not fly ({}: {})",
            row.status.as_str(),
            row.status.message()
        ))
    })?;
    if !args.json {
        let shown: Vec<String> = set.iter().map(|o| format!("--set '{}'", o.raw)).collect();
        eprintln!(
            "replaying run {index} (seed {}): sarasim run {} {}",
            args.seed,
            args.scenario.display(),
            shown.join(" ")
        );
    }
    crate::commands::run::run(&crate::cli::RunArgs {
        scenario: args.scenario.clone(),
        phases: args.phases.clone(),
        set,
        out: args.out.clone(),
        force: args.force,
        json: args.json,
        plots: args.plots,
    })
}

#[cfg(test)]
mod tests;
