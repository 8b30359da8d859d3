//! The `sarasim` command-line tool as a library: argument definitions, commands, and the
//! output formats the commands share.
//!
//! The binary (`src/main.rs`) only parses the arguments and maps errors to exit codes; the
//! work happens here so that later subcommands (figures, validate, montecarlo) reuse the same
//! pieces:
//! - [`cli`]: the clap definitions (the "low" plan, as close to the command line as possible).
//! - [`input`]: reading a scenario file, hashing its bytes, loading it with `--set` overrides.
//! - [`report`]: pure formatting: summaries → JSON values, histories → CSV into any
//!   `io::Write`, sweep rows → CSV.
//! - [`table`]: the human-readable summary table.
//! - [`output`]: files: atomic writes (temp file in the same directory, then rename).
//! - [`commands`]: `run` and `sweep`.
//! - [`figures`]: the paper's figures from the bundled presets (`sarasim figures`).
//! - [`plots`]: mission histories → charts; [`mission_report`]: the mission summary,
//!   requirement checks and plot files of `run`.
//! - [`error`]: the error type and its exit codes (2 input, 1 simulation or output failure).

pub mod cli;
pub mod commands;
pub mod error;
pub mod figures;
pub mod input;
pub mod mission_report;
pub mod output;
pub mod plots;
pub mod report;
pub mod table;

pub use error::CliError;
