//! The CLI's error type and its exit codes.

use std::fmt;

/// What went wrong, classified by exit code.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: unreadable or invalid scenario, bad `--set`/`--vary`, a phase the scenario
    /// does not configure. Exit code 2 (clap's usage errors are 2 as well).
    Input(String),
    /// A phase failed (the message says phase, time and state). Exit code 1.
    Simulation(String),
    /// Results could not be written. Exit code 1.
    Output(String),
    /// Stopped by Ctrl-C (SIGINT) before the end; the message says what was kept and how to
    /// go on. Exit code 130 (128 + SIGINT, as a shell reports a process ended by it).
    Interrupted(String),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Simulation(_) | CliError::Output(_) => 1,
            CliError::Interrupted(_) => 130,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(m) | CliError::Output(m) | CliError::Interrupted(m) => f.write_str(m),
            CliError::Simulation(m) => write!(f, "simulation failed: {m}"),
        }
    }
}

impl std::error::Error for CliError {}

impl From<sarasim::scenario::ScenarioError> for CliError {
    fn from(e: sarasim::scenario::ScenarioError) -> Self {
        CliError::Input(e.to_string())
    }
}

impl From<sarasim::SimError> for CliError {
    /// A phase without a start state is an input error (exit 2); every other failure is a
    /// simulation failure (exit 1).
    fn from(e: sarasim::SimError) -> Self {
        match e {
            sarasim::SimError::NoStartState { .. } => CliError::Input(e.to_string()),
            e => CliError::Simulation(e.to_string()),
        }
    }
}
