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
//! - [`output`]: files: atomic writes (temp file in the same directory, then rename);
//!   [`outdir`]: an output directory owned by one run (lock, manifest, no stale files).
//! - [`commands`]: `run` and `sweep`.
//! - [`geo_export`]: landing maps and ground tracks as GeoJSON and KML.
//! - [`figures`]: the paper's figures from the bundled presets (`sarasim figures`).
//! - [`plots`]: mission histories → charts; [`mission_report`]: the mission summary,
//!   requirement checks and plot files of `run`.
//! - [`error`]: the error type and its exit codes (2 input, 1 simulation or output failure).

pub mod cli;
pub mod commands;
pub mod error;
pub mod figures;
pub mod geo_export;
pub mod input;
pub mod mission_report;
pub mod outdir;
pub mod output;
pub mod plots;
pub mod report;
pub mod table;

pub use error::CliError;

/// The version campaigns and manifests record: the package version, `+`, and 16 hex digits
/// of a SHA-256 of the model's and the CLI's source (`build.rs`), e.g. `0.1.0+3f9c0a1e5b2d4c67`.
pub fn build_version() -> &'static str {
    concat!(env!("CARGO_PKG_VERSION"), "+", env!("SARASIM_BUILD_HASH"))
}
