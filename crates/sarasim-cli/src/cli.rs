//! Command-line definitions (clap derive). Values are parsed into library types here
//! (`PhaseName`, `Override`, [`Vary`]), so a malformed argument is a usage error (exit 2)
//! before any work starts.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use sarasim::phase::PhaseName;
use sarasim::scenario::Override;

use crate::commands::aero::{AERO_LONG_ABOUT, AeroArgs};
use crate::commands::check::{CHECK_LONG_ABOUT, CheckArgs};
use crate::commands::init::{INIT_LONG_ABOUT, InitArgs};
use crate::commands::merge::{MERGE_LONG_ABOUT, MergeArgs};
use crate::commands::montecarlo::{MONTECARLO_LONG_ABOUT, MontecarloArgs};
use crate::plots::PlotFormats;
use sarasim::campaign::sweep::Vary;

const ABOUT: &str = "Flight dynamics of recoverable sub-orbital capsules (the SARA platform)";

const LONG_ABOUT: &str = "\
sarasim simulates the flight of a recoverable sub-orbital platform: separation from the booster \
by spring pushers, a restrainer cord, the coast through apogee with its microgravity, \
atmospheric entry, the stabilisation of the pitch oscillation and the descent under parachutes.

A scenario is a TOML file (see docs/scenario.md); scenarios/sara.toml holds the SARA values of \
the reference paper.

Examples:
  sarasim run scenarios/sara.toml
  sarasim run scenarios/sara.toml --phase coast --out out
  sarasim figures --out figures
  sarasim validate
  sarasim sweep scenarios/sara.toml --vary separation.offset_mm=0:60:5 --phase separation --out sweep
  sarasim montecarlo scenarios/sara-mc.toml --runs 10000 --out mc
  sarasim check scenarios/sara.toml
  sarasim init my-capsule

Exit codes: 0 success, 2 usage or input error (bad arguments, unreadable or invalid scenario), \
1 simulation failure (the message names the phase, time and state) or output failure.";

/// The `sarasim` command line.
#[derive(Debug, Parser)]
#[command(name = "sarasim", version, about = ABOUT, long_about = LONG_ABOUT)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the phases of a scenario and print their summary.
    #[command(long_about = RUN_LONG_ABOUT)]
    Run(RunArgs),
    /// Run a scenario over a grid of values of one or more keys.
    #[command(long_about = SWEEP_LONG_ABOUT)]
    Sweep(SweepArgs),
    /// Run a Monte Carlo campaign over the scenario's dispersions.
    #[command(long_about = MONTECARLO_LONG_ABOUT)]
    Montecarlo(MontecarloArgs),
    /// Join the outputs of the shards of a Monte Carlo campaign.
    #[command(long_about = MERGE_LONG_ABOUT)]
    Merge(MergeArgs),
    /// Regenerate the paper's Figures 3, 4, 6, 7, 8, 9 and 10 (SVG, PNG, CSV).
    #[command(long_about = FIGURES_LONG_ABOUT)]
    Figures(FiguresArgs),
    /// Run every validation check live and print the report.
    #[command(long_about = VALIDATE_LONG_ABOUT)]
    Validate(ValidateArgs),
    /// Check a scenario's vehicle: warnings about what it would fly, exit 2 on errors.
    #[command(long_about = CHECK_LONG_ABOUT)]
    Check(CheckArgs),
    /// Write a commented scenario to start a new capsule from.
    #[command(long_about = INIT_LONG_ABOUT)]
    Init(InitArgs),
    /// See a scenario's aerodynamics: coefficients against α and Mach, trims, static margin.
    #[command(long_about = AERO_LONG_ABOUT)]
    Aero(AeroArgs),
}

const FIGURES_LONG_ABOUT: &str = "\
Regenerate the paper's Figures 3, 4, 6, 7, 8, 9 and 10 from the bundled presets \
(scenarios/paper/fig*.toml, compiled into the binary), each as DIR/figN.svg, DIR/figN.png and \
DIR/figN.csv (the plotted points, one row each; --plots svg, png or none writes only one kind \
of image, or none). The paper's reported values are drawn in black \
and grey and labelled \"paper\"; sarasim's curves are in colour. For every figure the command \
prints how sarasim compares with the paper (docs/figures.md shows the images).

DIR belongs to one run (a lock, and a manifest of the files written, as for `sarasim run`): \
figures an earlier run wrote there and this one does not are removed. A non-empty directory \
that is not a sarasim output is refused unless --force.

Examples:
  sarasim figures
  sarasim figures --only fig3 --only fig10 --out figs
  sarasim figures --only fig10 --plots png --out figs";

const VALIDATE_LONG_ABOUT: &str = "\
Run every validation check live: the analytic checks of the models (conservation laws, closed \
forms, reference tables) and every quantitative claim of the paper, each with the paper's (or \
the reference's) value, sarasim's value, the tolerance and a status: pass, fail, or not \
reproducible (a paper claim that the paper's own data cannot give, with the reason). \
docs/validation.md explains every row.

Exit codes: 0 when every analytic check passes (paper claims never fail the command), 1 when \
an analytic check fails.

Examples:
  sarasim validate
  sarasim validate --json";

/// Arguments of `sarasim figures`.
#[derive(Debug, Args)]
pub struct FiguresArgs {
    /// Directory for the figure files (created if missing).
    #[arg(long, value_name = "DIR", default_value = "figures")]
    pub out: PathBuf,
    /// Write into DIR even when it is not empty and holds no sarasim output (no
    /// DIR/.sarasim-manifest.json); the files already there are left alone.
    #[arg(long)]
    pub force: bool,
    /// Only this figure (repeatable): fig3, fig4, fig6, fig7, fig8, fig9, fig10.
    #[arg(long, value_name = "NAME")]
    pub only: Vec<String>,
    /// Which image files to write beside each CSV: svg, png, both or none.
    #[arg(long, value_name = "KIND", value_enum, default_value_t = PlotFormats::Both)]
    pub plots: PlotFormats,
}

/// Arguments of `sarasim validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Print the report as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

const RUN_LONG_ABOUT: &str = "\
Run the phases of a scenario and print their summary.

Without --phase, every phase the scenario configures runs, in flight order (separation, \
restrainer, coast, entry, stabilization, descent), each starting from the state the previous \
one ended in. With --phase, only the named phases run (still in flight order); a phase whose \
predecessor did not run starts from its own [<phase>.initial] state.

With --out DIR, sarasim writes DIR/summary.json (one object per phase, keyed by phase name, \
with its scalar results; NaN is null; a starts object, where each phase started; and a \
provenance object: sarasim version, scenario path and SHA-256, overrides) and DIR/<phase>.csv (the time history; \
column names carry units: t_s, altitude_m, ...; angles in degrees wrapped to (-180, 180], \
rates in rad/s), and DIR/mission.csv (the whole flight in one table: t_s, phase, t_phase_s, \
altitude_m, downrange_m, velocity_m_s, flight_path_deg, pitch_deg, aoa_deg, \
pitch_rate_rad_s). With [environment.site] (latitude_deg, longitude_deg, heading_deg) every \
history adds latitude_deg and longitude_deg, the summary the splashdown's \
(latitude_splashdown_deg, longitude_splashdown_deg, also printed), and DIR/track.geojson and \
DIR/track.kml hold the ground track. Every column and summary key is explained in docs/outputs.md; in a phase's \
summary, times count from the phase's start except mission_time_start_s and \
mission_time_end_s. Files are replaced atomically. It also writes the mission plots (altitude, \
speed, angle of attack, pitch rate, loads, residual acceleration, descent speed and an overview) \
as DIR/plots/<name>.svg and .png (--plots svg, png or none writes only one kind or none; \
the PNG is the SVG rasterised at twice its size, drawn in parallel). The summary adds the mission's figures (flight time, \
microgravity windows, largest loads and where they occur, deployment and splashdown) and the \
scenario's [requirements], each met or violated in a named phase.

DIR belongs to one run at a time: a second sarasim writing there is refused (exit 2) while the \
first runs, and the files an earlier run listed in DIR/.sarasim-manifest.json are replaced or \
removed, so nothing stale stays beside the new summary (a run whose first phase fails leaves \
only a summary.json naming the failure). A non-empty directory that is not a sarasim output \
is refused unless --force.

Examples:
  sarasim run scenarios/sara.toml
  sarasim run scenarios/sara.toml --phase coast --json
  sarasim run scenarios/sara.toml --phase separ --set separation.offset_mm=35 --out out
  sarasim run scenarios/sara.toml --out out --plots svg
  sarasim run scenarios/sara.toml --set 'environment.wind={ model = \"constant\", speed_m_s = 5 }'";

const SWEEP_LONG_ABOUT: &str = "\
Run a scenario over a grid of values of one or more keys and tabulate every summary scalar.

Each --vary KEY=START:STOP:STEP gives the values START, START+STEP, ... up to STOP (included \
when the steps land on it). With several --vary the grid is their Cartesian product; the last \
--vary changes fastest. Every point is validated like the scenario file; the points run in \
parallel and the rows come out in grid order.

The table (DIR/sweep.csv with --out, else standard output) has the varied keys first, then \
every summary scalar as `phase.key`, then a `status` column: `ok`, or the error of a point \
that failed (a failed point is a row, not the end of the sweep). A key may be given once: two \
--vary, or a --set and a --vary, of one key are refused.

With --out, DIR belongs to one run (a lock, and a manifest of the files written, as for \
`sarasim run`; --force to write into a non-empty directory that is not a sarasim output).

Examples:
  sarasim sweep scenarios/sara.toml --vary separation.offset_mm=0:60:5 --phase separation --out sweep
  sarasim sweep scenarios/sara.toml --vary separation.offset_mm=0:60:10 --vary platform.mass_kg=200:300:50";

/// Arguments of `sarasim run`.
// The field docs are `--help` text (clap prints them as written), not Markdown for rustdoc.
#[allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The scenario file (TOML).
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// A phase to run (repeatable): separation, restrainer, coast, entry, stabilization,
    /// descent, or the paper's program names separ, restr, stab, trajdin. Default: every
    /// phase the scenario configures.
    #[arg(long = "phase", value_name = "NAME")]
    pub phases: Vec<PhaseName>,
    /// Override a scenario key (repeatable), e.g. separation.offset_mm=35 or
    /// descent.parachutes[1].cd=0.8. VALUE is a TOML value; a bare word is a string.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<Override>,
    /// Write summary.json, one <phase>.csv per phase and mission.csv into DIR (created if
    /// missing).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write into DIR even when it is not empty and holds no sarasim output (no
    /// DIR/.sarasim-manifest.json); the files already there are left alone.
    #[arg(long)]
    pub force: bool,
    /// Print the summary as JSON on standard output instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Which plot files to write with --out: svg, png, both or none.
    #[arg(long, value_name = "KIND", value_enum, default_value_t = PlotFormats::Both)]
    pub plots: PlotFormats,
}

/// Arguments of `sarasim sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The scenario file (TOML).
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// A key and its values, KEY=START:STOP:STEP (repeatable; the grid is the product).
    #[arg(long = "vary", value_name = "KEY=START:STOP:STEP", required = true)]
    pub vary: Vec<Vary>,
    /// Override a scenario key at every point (repeatable; not a key that is also varied).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<Override>,
    /// A phase to run at every point (repeatable). Default: every configured phase.
    #[arg(long = "phase", value_name = "NAME")]
    pub phases: Vec<PhaseName>,
    /// Write DIR/sweep.csv (created if missing) instead of printing the table.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write into DIR even when it is not empty and holds no sarasim output (no
    /// DIR/.sarasim-manifest.json); the files already there are left alone.
    #[arg(long)]
    pub force: bool,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn clap_definition_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn phase_aliases_and_overrides_parse() {
        let cli = Cli::try_parse_from([
            "sarasim", "run", "s.toml", "--phase", "separ", "--phase", "coast", "--set", "a.b=1",
        ])
        .unwrap();
        let Command::Run(r) = cli.command else {
            panic!("run")
        };
        assert_eq!(r.phases, [PhaseName::Separation, PhaseName::Coast]);
        assert_eq!(r.set[0].path.to_string(), "a.b");
        assert!(Cli::try_parse_from(["sarasim", "run", "s.toml", "--phase", "landing"]).is_err());
        assert!(Cli::try_parse_from(["sarasim", "run", "s.toml", "--set", "nokey"]).is_err());
        assert!(Cli::try_parse_from(["sarasim", "sweep", "s.toml"]).is_err());
    }
}
