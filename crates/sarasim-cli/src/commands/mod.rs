//! The subcommands, and what they share: choosing the phases to run and printing to standard
//! output without panicking when the reader goes away (`sarasim run ... | head`).

/// The `--help` sentence on `DIR/runs.parquet`, which depends on the cargo feature `parquet`
/// (a macro, so that `concat!` can splice it into the help texts).
#[cfg(feature = "parquet")]
macro_rules! parquet_help {
    () => {
        "This build has the cargo feature `parquet`: DIR/runs.parquet holds the same table as \
         typed Parquet (index INT64, every input and output DOUBLE with NULL for an empty CSV \
         cell, status and error UTF-8 strings)."
    };
}
/// The `--help` sentence on `DIR/runs.parquet`, which depends on the cargo feature `parquet`.
#[cfg(not(feature = "parquet"))]
macro_rules! parquet_help {
    () => {
        "DIR/runs.parquet (the same table as typed Parquet) is written as well by a sarasim \
         built with the cargo feature `parquet` (cargo install --path crates/sarasim-cli \
         --features parquet; docs/cluster.md). This build does not write it."
    };
}

pub mod aero;
pub mod campaign_output;
#[cfg(feature = "parquet")]
pub mod campaign_parquet;
pub mod campaign_progress;
pub mod campaign_summary;
pub mod check;
pub mod figures;
pub mod init;
pub mod merge;
pub mod montecarlo;
pub mod run;
pub mod sweep;
pub mod validate;

use std::io::{self, Write};

use sarasim::mission::{MissionSpec, StartSource};
use sarasim::phase::PhaseName;

use crate::error::CliError;

/// How each selected phase starts ([`sarasim::mission::start_sources`]); a phase that has no
/// start state is an input error (exit 2) that names the table to add and the phases to run.
pub fn phase_starts(
    spec: &MissionSpec,
    phases: &[PhaseName],
) -> Result<Vec<(PhaseName, StartSource)>, CliError> {
    sarasim::mission::start_sources(spec, phases).map_err(|e| match e {
        sarasim::SimError::NoStartState { phase } => no_start_state(spec, phase),
        other => CliError::from(other),
    })
}

/// The input error of a phase that cannot start: the key to add, or the phases to run with it.
pub fn no_start_state(spec: &MissionSpec, phase: PhaseName) -> CliError {
    // the shortest run that reaches `phase`: back to the nearest phase with its own start
    let configured = spec.configured_phases();
    let mut chain = vec![phase];
    for p in configured.iter().rev().filter(|p| **p < phase) {
        chain.push(*p);
        if spec.has_initial(*p) {
            break;
        }
    }
    chain.reverse();
    let option: Vec<String> = chain.iter().map(|p| format!("--phase {p}")).collect();
    CliError::Input(format!(
        "{phase} phase: no start state: the phase before it does not run and the scenario has \
         no `{phase}.initial` table. Add `[{phase}.initial]` (altitude_km, velocity_m_s, \
         flight_path_deg, ...; docs/scenario.md), or run the phases before it too ({}, or no \
         --phase for the whole flight)",
        option.join(" ")
    ))
}

/// The phases to run: the requested ones in flight order (duplicates dropped), or every phase
/// the scenario configures. Asking for a phase the scenario has no section for, or one that
/// has no start state ([`phase_starts`]), is an input error.
pub fn select_phases(
    spec: &MissionSpec,
    requested: &[PhaseName],
) -> Result<Vec<PhaseName>, CliError> {
    if requested.is_empty() {
        let all = spec.configured_phases();
        if all.is_empty() {
            return Err(CliError::Input(
                "the scenario configures no phase (add a [separation], [coast], ... section)"
                    .to_owned(),
            ));
        }
        return Ok(all);
    }
    let mut phases = requested.to_vec();
    phases.sort();
    phases.dedup();
    let missing: Vec<String> = phases
        .iter()
        .filter(|p| !spec.has_phase(**p))
        .map(|p| format!("[{p}]"))
        .collect();
    if !missing.is_empty() {
        return Err(CliError::Input(format!(
            "the scenario has no {} section, so that phase cannot run (configured: {})",
            missing.join(", "),
            spec.configured_phases()
                .iter()
                .map(|p| p.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    phase_starts(spec, &phases)?;
    Ok(phases)
}

/// Writes `text` to standard output; a closed pipe is not an error.
pub fn print_stdout(text: &str) -> Result<(), CliError> {
    let mut out = io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::Output(format!(
            "cannot write to standard output: {e}"
        ))),
    }
}
