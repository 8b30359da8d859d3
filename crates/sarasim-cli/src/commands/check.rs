//! `sarasim check SCENARIO [--set KEY=VALUE]...`: load the scenario, fly its nominal mission and
//! print what looks wrong with the vehicle ([`sarasim::check`]), without writing anything.

use std::path::PathBuf;

use clap::Args;
use sarasim::check::{after_flight, before_flight};
use sarasim::scenario::Override;

use crate::commands::{print_stdout, select_phases};
use crate::error::CliError;
use crate::input::{ScenarioSource, print_warnings};

/// The `--help` text of `sarasim check`.
pub const CHECK_LONG_ABOUT: &str = "\
Check a scenario for a vehicle that would fly nonsense without an error: load it (every \
rejected value is an error, exit 2), print the loader's warnings (values outside their \
plausible range, keys the chosen model ignores), then the vehicle's: the CG outside the \
aerodynamic body, a Newtonian body shorter than the platform; and, from its nominal flight (every \
configured phase, nothing written): static instability nose first or a stable trim base first at \
the entry's start Mach, a parachute deployed above its rated max_deploy_q_pa or \
max_deploy_mach, a phase whose integrator needs more than 100 000 steps. `sarasim run` prints \
the same warnings (the flight's after the flight). docs/scenario.md, \"Checking a vehicle\", \
lists them.

Exit codes: 0 when the scenario loads and flies (warnings or not), 2 when it does not load, 1 \
when its nominal flight fails (the message names the phase).

Examples:
  sarasim check scenarios/sara.toml
  sarasim check scenarios/sara.toml --set aero.model=newtonian";

/// Arguments of `sarasim check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The scenario file (TOML).
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// Override a scenario key (repeatable), as for `sarasim run`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<Override>,
}

/// Loads, checks and flies the scenario; prints every warning on stderr and a one-line verdict
/// on stdout.
pub fn check(args: &CheckArgs) -> Result<(), CliError> {
    let source = ScenarioSource::read(&args.scenario)?;
    let scenario = source.load(&args.set)?;
    print_warnings(&scenario);
    let mut vehicle = before_flight(&scenario);
    let phases = select_phases(&scenario.spec, &[])?;
    let (result, failure) =
        sarasim::mission::run_partial(&scenario.spec, &phases, &scenario.mission);
    vehicle.extend(after_flight(&scenario, &result));
    for w in &vehicle {
        eprintln!("warning: {w}");
    }
    if let Some(e) = failure {
        return Err(CliError::Simulation(format!(
            "the nominal flight failed: {e}"
        )));
    }
    let n = scenario.warnings.len() + vehicle.len();
    print_stdout(&format!(
        "{}: {} ({} phases flown)\n",
        source.name(),
        match n {
            0 => "no warnings".to_owned(),
            1 => "1 warning".to_owned(),
            n => format!("{n} warnings"),
        },
        result.phases.len()
    ))
}
