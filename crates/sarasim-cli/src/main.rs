//! `sarasim`: command-line front end of the sarasim flight-dynamics toolkit. Thin: parse the
//! arguments, run the command, print the error once and exit with its code (0 success,
//! 2 usage or input error, 1 simulation or output failure).

use std::process::ExitCode;

use clap::Parser;
use sarasim_cli::cli::{Cli, Command};
use sarasim_cli::commands;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => commands::run::run(&args),
        Command::Sweep(args) => commands::sweep::sweep(&args),
        Command::Montecarlo(args) => commands::montecarlo::montecarlo(&args),
        Command::Merge(args) => commands::merge::merge(&args),
        Command::Figures(args) => commands::figures::figures(&args),
        Command::Validate(args) => commands::validate::validate(&args),
        Command::Check(args) => commands::check::check(&args),
        Command::Init(args) => commands::init::init(&args),
        Command::Aero(args) => commands::aero::aero(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
