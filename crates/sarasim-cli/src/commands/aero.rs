//! `sarasim aero SCENARIO [--mach M,...] [--set KEY=VALUE]... [--out DIR]`: the scenario's
//! aerodynamic model seen rather than flown ([`sarasim::aero::survey`]): coefficients against
//! α at several Mach numbers and against Mach at several α, the trim angles and the static
//! margin per Mach, as CSV and plots, or the stability table on stdout.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use sarasim::aero::Aerodynamics;
use sarasim::aero::survey::{self, Stability, SurveyPoint};
use sarasim::scenario::Override;
use sarasim_plot::{Chart, Colour, Series, SeriesStyle};

use crate::commands::print_stdout;
use crate::error::CliError;
use crate::input::ScenarioSource;
use crate::outdir::OutDir;
use crate::plots::{self, NamedPlot, Plot, PlotFormats};
use crate::report::csv_number;

/// The `--help` text of `sarasim aero`.
pub const AERO_LONG_ABOUT: &str = "\
See a scenario's aerodynamics ([aero]: the linear law, a table or the Newtonian body) without \
flying it. For each Mach number of --mach (default 0.5, 0.9, 1.2, 2, 3, 5, 10, 20) it prints \
the static stability at α = 0 (dC_m/dα, dC_N/dα and the static margin x_cp − x_cg = \
−(dC_m/dα)/(dC_N/dα)·l in metres, positive when stable) and every trim angle (C_m = 0; \
stable where dC_m/dα < 0). Tables clamp Mach numbers outside their grid.

With --out DIR it writes, as well: DIR/coefficients_vs_alpha.csv (C_A, C_N, C_m, C_D, C_L \
and the pitch damping C_mq + C_mα̇ in the paper's convention, every degree of α from −179° to \
180° at each Mach), DIR/coefficients_vs_mach.csv (the same against Mach, 0.1 to the largest \
--mach, at α = 0, 5, 10, 20, 45, 90, 135 and 180°), DIR/stability.csv (one row per Mach), \
DIR/trims.csv (one row per trim) and plots in DIR/plots/ (--plots chooses SVG, PNG, both or \
none). DIR belongs to one run, as for `sarasim run`.

Examples:
  sarasim aero scenarios/sara.toml
  sarasim aero scenarios/sara.toml --set aero.model=newtonian --mach 2,5,10 --out aero-newtonian";

/// Mach numbers surveyed when `--mach` is not given.
pub const DEFAULT_MACH: [f64; 8] = [0.5, 0.9, 1.2, 2.0, 3.0, 5.0, 10.0, 20.0];
/// Angles of attack of the coefficients-against-Mach survey, deg.
pub const ALPHA_VS_MACH_DEG: [f64; 8] = [0.0, 5.0, 10.0, 20.0, 45.0, 90.0, 135.0, 180.0];
/// Mach points of the coefficients-against-Mach survey (log-spaced from 0.1).
pub const MACH_POINTS: usize = 121;
/// Most Mach numbers `--mach` may list.
pub const MAX_MACH_VALUES: usize = 64;

/// Arguments of `sarasim aero`.
#[derive(Debug, Args)]
pub struct AeroArgs {
    /// The scenario file (TOML); its [aero] section is surveyed.
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// Mach numbers to survey, comma separated (each > 0).
    #[arg(long, value_name = "M,...", value_delimiter = ',')]
    pub mach: Vec<f64>,
    /// Override a scenario key (repeatable), as for `sarasim run`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<Override>,
    /// Write the CSV tables and plots into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Which plot files to write with --out.
    #[arg(long, value_enum, default_value_t = PlotFormats::Both)]
    pub plots: PlotFormats,
    /// Use a non-empty --out directory that is not a sarasim output.
    #[arg(long)]
    pub force: bool,
}

/// Surveys the scenario's aerodynamics; prints the stability table, and writes the tables and
/// plots with `--out`.
pub fn aero(args: &AeroArgs) -> Result<(), CliError> {
    let machs = mach_list(&args.mach)?;
    let source = ScenarioSource::read(&args.scenario)?;
    let scenario = source.load_and_warn(&args.set)?;
    let Some(aero) = scenario.spec.aero.as_ref() else {
        return Err(CliError::Input(format!(
            "{} has no aerodynamic model to survey (add an [aero] section)",
            source.name()
        )));
    };
    let length = scenario.spec.platform.reference_length_m;
    let stability: Vec<Stability> = machs
        .iter()
        .map(|&m| survey::stability(aero, length, m))
        .collect();
    if let Some(dir) = &args.out {
        let out = OutDir::claim(dir, "aero", args.force)?;
        out.clear_previous(&[])?;
        let vs_alpha = alpha_survey(aero, &machs);
        let vs_mach = mach_survey(aero, &machs);
        out.write("coefficients_vs_alpha.csv", |w| {
            w.write_all(points_csv(&vs_alpha, "mach").as_bytes())
        })?;
        out.write("coefficients_vs_mach.csv", |w| {
            w.write_all(points_csv(&vs_mach, "alpha_deg").as_bytes())
        })?;
        out.write("stability.csv", |w| {
            w.write_all(stability_csv(&stability).as_bytes())
        })?;
        out.write("trims.csv", |w| {
            w.write_all(trims_csv(&stability).as_bytes())
        })?;
        plots::write_all(
            &out,
            "plots",
            &charts(&vs_alpha, &vs_mach, &stability),
            args.plots,
        )?;
        out.finish()?;
        eprintln!(
            "wrote {}/coefficients_vs_alpha.csv, coefficients_vs_mach.csv, stability.csv, \
             trims.csv{}",
            dir.display(),
            if args.plots.any() { " and plots/" } else { "" }
        );
    }
    print_stdout(&stability_table(&source.name(), &stability))
}

/// The Mach numbers to survey: `--mach` (checked) or [`DEFAULT_MACH`].
fn mach_list(given: &[f64]) -> Result<Vec<f64>, CliError> {
    if given.is_empty() {
        return Ok(DEFAULT_MACH.to_vec());
    }
    if given.len() > MAX_MACH_VALUES {
        return Err(CliError::Input(format!(
            "--mach lists {} values (at most {MAX_MACH_VALUES})",
            given.len()
        )));
    }
    if let Some(m) = given.iter().find(|m| !(m.is_finite() && **m > 0.0)) {
        return Err(CliError::Input(format!(
            "--mach: every Mach number must be finite and > 0 (got {m})"
        )));
    }
    let mut v = given.to_vec();
    v.sort_by(f64::total_cmp);
    v.dedup();
    Ok(v)
}

/// Every degree of α in (−180°, 180°] at each Mach number, grouped by Mach.
fn alpha_survey(aero: &Aerodynamics, machs: &[f64]) -> Vec<SurveyPoint> {
    machs
        .iter()
        .flat_map(|&m| (-179..=180).map(move |d| survey::point(aero, f64::from(d).to_radians(), m)))
        .collect()
}

/// The Mach points of the coefficients-against-Mach survey: log-spaced from 0.1 to the
/// largest surveyed Mach number (at least 1).
fn mach_axis(machs: &[f64]) -> Vec<f64> {
    let top = machs.iter().copied().fold(1.0, f64::max);
    let (lo, hi) = (0.1f64.ln(), top.ln());
    (0..MACH_POINTS)
        .map(|i| (lo + (hi - lo) * i as f64 / (MACH_POINTS - 1) as f64).exp())
        .collect()
}

/// The coefficients against Mach at each α of [`ALPHA_VS_MACH_DEG`], grouped by α.
fn mach_survey(aero: &Aerodynamics, machs: &[f64]) -> Vec<SurveyPoint> {
    let axis = mach_axis(machs);
    ALPHA_VS_MACH_DEG
        .iter()
        .flat_map(|&d| {
            axis.iter()
                .map(move |&m| survey::point(aero, d.to_radians(), m))
        })
        .collect()
}

/// The survey points as CSV, the grouping column (`mach` or `alpha_deg`) first.
fn points_csv(points: &[SurveyPoint], group: &str) -> String {
    let other = if group == "mach" { "alpha_deg" } else { "mach" };
    let mut s = format!("{group},{other},c_a,c_n,c_m,c_d,c_l,c_mq_plus_c_madot\n");
    for p in points {
        let alpha_deg = sarasim::state::wrapped_deg(p.alpha_rad);
        let (g, o) = if group == "mach" {
            (p.mach, alpha_deg)
        } else {
            (alpha_deg, p.mach)
        };
        let c = p.coefficients;
        let cells = [
            g,
            o,
            c.axial,
            c.normal,
            c.moment,
            p.drag(),
            p.lift(),
            p.pitch_damping,
        ];
        let row: Vec<String> = cells.into_iter().map(csv_number).collect();
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

/// One row per Mach number.
fn stability_csv(stability: &[Stability]) -> String {
    let mut s = String::from(
        "mach,cm_alpha_per_rad,cn_alpha_per_rad,static_margin_m,stable_trims,unstable_trims\n",
    );
    for st in stability {
        let stable = st.trims.iter().filter(|t| t.stable()).count();
        let _ = writeln!(
            s,
            "{},{},{},{},{stable},{}",
            csv_number(st.mach),
            csv_number(st.moment_slope_per_rad),
            csv_number(st.normal_slope_per_rad),
            st.static_margin_m.map_or(String::new(), csv_number),
            st.trims.len() - stable
        );
    }
    s
}

/// One row per trim angle.
fn trims_csv(stability: &[Stability]) -> String {
    let mut s = String::from("mach,trim_alpha_deg,stable,cm_alpha_per_rad\n");
    for st in stability {
        for t in &st.trims {
            let _ = writeln!(
                s,
                "{},{},{},{}",
                csv_number(st.mach),
                csv_number(sarasim::state::wrapped_deg(t.alpha_rad)),
                u8::from(t.stable()),
                csv_number(t.moment_slope_per_rad)
            );
        }
    }
    s
}

/// The stability table printed on stdout.
fn stability_table(name: &str, stability: &[Stability]) -> String {
    let mut s = format!(
        "{name}: static stability at α = 0 and trim angles (C_m = 0; * stable)\n\
         {:>6}  {:>13}  {:>13}  {:>15}  trims (deg)\n",
        "Mach", "dCm/dα (1/rad)", "dCn/dα (1/rad)", "static margin m"
    );
    for st in stability {
        let trims: Vec<String> = st
            .trims
            .iter()
            .map(|t| {
                format!(
                    "{:.1}{}",
                    sarasim::state::wrapped_deg(t.alpha_rad),
                    if t.stable() { "*" } else { "" }
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "{:>6}  {:>14.4}  {:>14.4}  {:>15}  {}",
            format!("{}", st.mach),
            st.moment_slope_per_rad,
            st.normal_slope_per_rad,
            st.static_margin_m
                .map_or("–".to_owned(), |m| format!("{m:.4}")),
            if trims.is_empty() {
                "none".to_owned()
            } else {
                trims.join(", ")
            }
        );
    }
    s
}

/// One series per group of `points` (consecutive points with the same `key`).
fn grouped(
    points: &[SurveyPoint],
    key: impl Fn(&SurveyPoint) -> f64,
    x: impl Fn(&SurveyPoint) -> f64,
    y: impl Fn(&SurveyPoint) -> f64,
    label: impl Fn(f64) -> String,
) -> Vec<Series> {
    let mut out: Vec<Series> = Vec::new();
    let mut start = 0;
    for i in 1..=points.len() {
        if i == points.len() || key(&points[i]).to_bits() != key(&points[start]).to_bits() {
            let k = key(&points[start]);
            let pts = points[start..i].iter().map(|p| (x(p), y(p))).collect();
            out.push(Series::line(label(k), pts).with_colour(Colour::nth(out.len())));
            start = i;
        }
    }
    out
}

/// The plots: each coefficient against α (one line per Mach) and against Mach (one line per
/// α), and the trims and static margin against Mach.
fn charts(
    vs_alpha: &[SurveyPoint],
    vs_mach: &[SurveyPoint],
    stability: &[Stability],
) -> Vec<NamedPlot> {
    type Pick = fn(&SurveyPoint) -> f64;
    let quantities: [(&str, &str, Pick); 4] = [
        ("axial", "axial force coefficient C_A", |p| {
            p.coefficients.axial
        }),
        ("normal", "normal force coefficient C_N", |p| {
            p.coefficients.normal
        }),
        ("moment", "pitching moment coefficient C_m", |p| {
            p.coefficients.moment
        }),
        (
            "damping",
            "pitch damping C_mq + C_mα̇ (Ω = ω l / V)",
            |p| p.pitch_damping,
        ),
    ];
    let alpha_deg = |p: &SurveyPoint| sarasim::state::wrapped_deg(p.alpha_rad);
    let mut out = Vec::new();
    for (stem, label, pick) in quantities {
        let mut c = Chart::new(format!("{label} against α"), "angle of attack (deg)", label)
            .x_range(-180.0, 180.0);
        for s in grouped(
            vs_alpha,
            |p| p.mach,
            alpha_deg,
            pick,
            |m| format!("Mach {m}"),
        ) {
            c = c.series(s);
        }
        if stem == "moment" {
            c = c.hline(0.0, "trim (C_m = 0)");
        }
        out.push(NamedPlot {
            name: format!("{stem}_vs_alpha"),
            plot: Plot::Chart(c),
        });
        let mut c = Chart::new(format!("{label} against Mach"), "Mach number", label).log_x();
        for s in grouped(
            vs_mach,
            alpha_deg,
            |p| p.mach,
            pick,
            |a| format!("α = {a}°"),
        ) {
            c = c.series(s);
        }
        out.push(NamedPlot {
            name: format!("{stem}_vs_mach"),
            plot: Plot::Chart(c),
        });
    }
    let trim_points = |stable: bool| -> Vec<(f64, f64)> {
        stability
            .iter()
            .flat_map(|s| {
                s.trims
                    .iter()
                    .filter(move |t| t.stable() == stable)
                    .map(move |t| (s.mach, sarasim::state::wrapped_deg(t.alpha_rad)))
            })
            .collect()
    };
    let trims = Chart::new("Trim angles", "Mach number", "trim angle of attack (deg)")
        .log_x()
        .y_range(-180.0, 180.0)
        .series(
            Series::styled("stable", trim_points(true), SeriesStyle::Markers)
                .with_colour(Colour::Blue),
        )
        .series(
            Series::styled("unstable", trim_points(false), SeriesStyle::Markers)
                .with_colour(Colour::Vermillion),
        );
    out.push(NamedPlot {
        name: "trims".to_owned(),
        plot: Plot::Chart(trims),
    });
    let margin: Vec<(f64, f64)> = stability
        .iter()
        .filter_map(|s| s.static_margin_m.map(|m| (s.mach, m)))
        .collect();
    let margin = Chart::new(
        "Static margin at α = 0 (x_cp − x_cg; positive is stable)",
        "Mach number",
        "static margin (m)",
    )
    .log_x()
    .series(Series::styled(
        "static margin",
        margin,
        SeriesStyle::LineMarkers,
    ))
    .hline(0.0, "neutral");
    out.push(NamedPlot {
        name: "static_margin".to_owned(),
        plot: Plot::Chart(margin),
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mach_lists_are_checked_sorted_and_deduplicated() {
        assert_eq!(mach_list(&[]).unwrap(), DEFAULT_MACH.to_vec());
        assert_eq!(mach_list(&[5.0, 2.0, 5.0]).unwrap(), vec![2.0, 5.0]);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(mach_list(&[2.0, bad]).is_err(), "{bad}");
        }
        assert!(mach_list(&vec![1.0; MAX_MACH_VALUES + 1]).is_err());
    }

    #[test]
    fn the_mach_axis_runs_from_a_tenth_to_the_largest_mach_log_spaced() {
        let axis = mach_axis(&[2.0, 20.0]);
        assert_eq!(axis.len(), MACH_POINTS);
        assert!((axis[0] - 0.1).abs() < 1e-12 && (axis[MACH_POINTS - 1] - 20.0).abs() < 1e-9);
        let r = axis[1] / axis[0];
        assert!(axis.windows(2).all(|w| (w[1] / w[0] - r).abs() < 1e-9));
    }
}
