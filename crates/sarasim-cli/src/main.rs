//! `sarasim`: command-line front end of the sarasim flight-dynamics toolkit.

fn main() -> std::process::ExitCode {
    std::process::ExitCode::SUCCESS
}
