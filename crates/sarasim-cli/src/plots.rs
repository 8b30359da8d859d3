//! Mission plots: the phases' history columns turned into [`sarasim_plot`] charts, written by
//! `sarasim run --out DIR` into `DIR/plots/` as SVG and PNG (`--plots` chooses).
//!
//! One chart per quantity, against mission time, one series per phase (so the phase is read
//! from the colour as well as from the dashed vertical markers at the phase boundaries):
//! - `altitude`: `altitude_m` (km);
//! - `speed`: `velocity_m_s` on a log axis (1.5 km/s at separation to 10 m/s under the main);
//! - `aoa`: `aoa_deg` of entry, stabilisation and descent, with the energy amplitude
//!   `aoa_amplitude_deg` (±, dashed) and the analytic envelope `envelope_aoa_deg` (±, dotted);
//! - `pitch_rate`: `pitch_rate_rad_s` of every phase;
//! - `loads`: `axial_g` and `lateral_g` (eq 21) of the atmospheric phases and the descent's
//!   parachute load `load_g`, from the entry to [`OPENING_MARGIN_S`] after the last parachute
//!   deployment (at least [`DESCENT_WINDOW_S`] into the descent);
//! - `residual_acceleration`: `g_residual` and the rotational part `g_m` (eq 12) of the
//!   restrainer and the coast on a log axis, with the 1e-4 g and 1e-5 g lines, the axis
//!   stopping at [`RESIDUAL_FLOOR_G`] when the data reach below it;
//! - `descent_speed`: the descent's speed and sink rate against time since the descent began,
//!   with the parachute deployments (`time_deploy_<name>_s`) marked;
//! - `riser_tension`: each parachute's `tension_<name>_n` (kN) against time since the descent
//!   began, its opening peak (`opening_load_<name>_n`) marked and labelled;
//! - `descent_altitude`: the descent's speed and sink rate against altitude, the deployment
//!   altitudes marked;
//! - `trajectory`: altitude against downrange through every phase;
//! - `ground_track`: crossrange against downrange through every phase that has both (the
//!   descent, and the entry and stabilisation under six_dof), the splashdown marked;
//! - `aoa_beta`, `rosette`, `body_rates` (six_dof runs only, from the entry's and the
//!   stabilisation's 3-D columns): α and β against time, the coning rosette β against α on
//!   equal scales with its start and end marked, and the body rates p, q, r
//!   (the `flight3d` module);
//! - `overview`: a 2 × 3 figure of altitude, speed, angle of attack, loads, residual
//!   acceleration and descent speed.
//!
//! A chart whose columns no phase produced is left out. The chart builders are pure (no file
//! I/O); [`render`] turns a plot into SVG text and PNG bytes (the SVG rasterised), and
//! [`write_all`] draws a list of plots in parallel and writes their files.

use sarasim::History;
use sarasim::mission::MissionResult;
use sarasim::phase::{PhaseName, PhaseResult};
use sarasim_plot::{Chart, Colour, Figure, PlotError, Series, SeriesStyle};

use crate::error::CliError;
use crate::outdir::OutDir;
use crate::output::write_atomic;

mod flight3d;
pub use flight3d::{
    MIN_CROSSRANGE_SPAN_KM, aoa_beta, body_rates, ground_track, rosette, trajectory,
};

/// PNG pixels per SVG pixel of a single chart: its 960 × 600 SVG is rasterised at
/// 1920 × 1200.
pub const CHART_PNG_SCALE: f64 = 2.0;
/// SVG size of the overview figure, pixels.
pub const OVERVIEW_SVG_SIZE: (u32, u32) = (1600, 1500);
/// PNG pixels per SVG pixel of the overview figure (2400 × 2250).
pub const OVERVIEW_PNG_SCALE: f64 = 1.5;

/// Which plot files a command writes (`--plots`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum PlotFormats {
    /// Only `<name>.svg`.
    Svg,
    /// Only `<name>.png`.
    Png,
    /// Both `<name>.svg` and `<name>.png`.
    #[default]
    Both,
    /// No plots.
    None,
}

impl PlotFormats {
    /// Whether SVG files are written.
    pub fn svg(self) -> bool {
        matches!(self, Self::Svg | Self::Both)
    }

    /// Whether PNG files are written.
    pub fn png(self) -> bool {
        matches!(self, Self::Png | Self::Both)
    }

    /// Whether any plot file is written.
    pub fn any(self) -> bool {
        self != Self::None
    }

    /// What the files are called in messages: "SVG", "PNG", "SVG and PNG" (empty for none).
    pub fn describe(self) -> &'static str {
        match self {
            Self::Svg => "SVG",
            Self::Png => "PNG",
            Self::Both => "SVG and PNG",
            Self::None => "",
        }
    }
}

/// A plot to write: a single chart or a multi-panel figure.
#[derive(Clone, Debug, PartialEq)]
pub enum Plot {
    /// One chart.
    Chart(Chart),
    /// Several charts in a grid.
    Figure(Figure),
}

/// A named plot; the files are `<name>.svg` and `<name>.png`.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedPlot {
    /// File stem.
    pub name: String,
    /// What to draw.
    pub plot: Plot,
}

/// The files of one plot: the SVG text and the PNG bytes, each when asked for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rendered {
    /// The SVG document.
    pub svg: Option<String>,
    /// The PNG image: the SVG document rasterised ([`CHART_PNG_SCALE`],
    /// [`OVERVIEW_PNG_SCALE`]).
    pub png: Option<Vec<u8>>,
}

/// Draws a plot in the formats asked for. The PNG is the SVG document itself rasterised, so
/// the two files show the same picture.
pub fn render(plot: &Plot, formats: PlotFormats) -> Result<Rendered, PlotError> {
    if !formats.any() {
        return Ok(Rendered::default());
    }
    let (svg, scale) = match plot {
        Plot::Chart(c) => (sarasim_plot::render_svg(c)?, CHART_PNG_SCALE),
        Plot::Figure(f) => (
            sarasim_plot::render_figure_svg(f, OVERVIEW_SVG_SIZE.0, OVERVIEW_SVG_SIZE.1)?,
            OVERVIEW_PNG_SCALE,
        ),
    };
    let png = if formats.png() {
        Some(sarasim_plot::rasterise_svg(&svg, scale)?)
    } else {
        None
    };
    Ok(Rendered {
        svg: formats.svg().then_some(svg),
        png,
    })
}

/// Draws `plots` in parallel and writes `DIR/<sub>/<name>.svg` and/or `.png` for each; returns
/// the paths written, in the order of `plots` (SVG before PNG). Every name is recorded in the
/// directory's manifest first (one update, in this order), then the files are drawn and
/// written atomically on rayon's pool.
pub fn write_all(
    out: &OutDir,
    sub: &str,
    plots: &[NamedPlot],
    formats: PlotFormats,
) -> Result<Vec<std::path::PathBuf>, CliError> {
    use rayon::prelude::*;

    if plots.is_empty() || !formats.any() {
        return Ok(Vec::new());
    }
    let kinds: Vec<&str> = [(formats.svg(), "svg"), (formats.png(), "png")]
        .into_iter()
        .filter_map(|(wanted, ext)| wanted.then_some(ext))
        .collect();
    let names: Vec<String> = plots
        .iter()
        .flat_map(|p| {
            kinds
                .iter()
                .map(move |ext| format!("{sub}/{}.{ext}", p.name))
        })
        .collect();
    let paths = out.record_all(&names)?;
    plots
        .par_iter()
        .zip(paths.par_chunks(kinds.len()))
        .try_for_each(|(p, paths)| -> Result<(), CliError> {
            let files = render(&p.plot, formats)
                .map_err(|e| CliError::Output(format!("cannot draw the {} plot: {e}", p.name)))?;
            let bytes = [files.svg.map(String::into_bytes), files.png];
            for (path, data) in paths.iter().zip(bytes.into_iter().flatten()) {
                write_atomic(path, |w| w.write_all(&data))?;
            }
            Ok(())
        })?;
    Ok(paths)
}

/// The fixed colour of each phase, so that every chart uses the same one.
pub fn phase_colour(phase: PhaseName) -> Colour {
    match phase {
        PhaseName::Separation => Colour::Purple,
        PhaseName::Restrainer => Colour::Orange,
        PhaseName::Coast => Colour::SkyBlue,
        PhaseName::Entry => Colour::Vermillion,
        PhaseName::Stabilization => Colour::Blue,
        PhaseName::Descent => Colour::Green,
    }
}

/// Points (t_s, scale · column) of one phase's history; empty when the column is absent.
fn points(h: &History, column: &str, scale: f64) -> Vec<(f64, f64)> {
    let (Some(t), Some(j)) = (h.column_index("t_s"), h.column_index(column)) else {
        return Vec::new();
    };
    h.rows().map(|r| (r[t], scale * r[j])).collect()
}

/// The first of `columns` the phase has, as points scaled by the paired factor.
fn first_column(p: &PhaseResult, columns: &[(&str, f64)]) -> Vec<(f64, f64)> {
    columns
        .iter()
        .find(|(c, _)| p.history.column_index(c).is_some())
        .map_or_else(Vec::new, |(c, k)| points(&p.history, c, *k))
}

/// The x extent of a chart: its fixed range, else its series'.
fn x_extent(chart: &Chart) -> Option<(f64, f64)> {
    if let Some(range) = chart.x_range {
        return Some(range);
    }
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in &chart.series {
        for &(x, y) in &s.points {
            if x.is_finite() && y.is_finite() {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// Adds a dashed marker at the start of every phase after the first that falls inside the
/// chart's time range (markers outside would widen the axis).
fn mark_phases(mut chart: Chart, result: &MissionResult) -> Chart {
    let Some((lo, hi)) = x_extent(&chart) else {
        return chart;
    };
    for p in result.phases.iter().skip(1) {
        let Some(t0) = points(&p.history, "t_s", 1.0).first().map(|x| x.0) else {
            continue;
        };
        if t0 > lo && t0 < hi {
            chart = chart.vline(t0, p.phase.as_str());
        }
    }
    chart
}

/// One series per phase of `columns` (the first one each phase has), coloured by phase.
fn per_phase(
    mut chart: Chart,
    result: &MissionResult,
    columns: &[(&str, f64)],
    suffix: &str,
    style: SeriesStyle,
) -> Chart {
    for p in &result.phases {
        let pts = first_column(p, columns);
        if pts.is_empty() {
            continue;
        }
        chart = chart.series(
            Series::styled(format!("{}{suffix}", p.phase), pts, style)
                .with_colour(phase_colour(p.phase)),
        );
    }
    chart
}

/// Altitude (km) against mission time.
pub fn altitude(result: &MissionResult) -> Chart {
    let c = Chart::new("Altitude", "mission time (s)", "altitude (km)");
    let c = per_phase(c, result, &[("altitude_m", 1e-3)], "", SeriesStyle::Line);
    mark_phases(c, result)
}

/// Speed (m/s, log axis) against mission time.
pub fn speed(result: &MissionResult) -> Chart {
    let c = Chart::new("Speed", "mission time (s)", "speed (m/s)").log_y();
    let c = per_phase(c, result, &[("velocity_m_s", 1.0)], "", SeriesStyle::Line);
    mark_phases(c, result)
}

/// Seconds of the descent shown on the angle-of-attack and load charts: the deployments and
/// the settling under the canopies, not the long steady descent that follows.
pub const DESCENT_WINDOW_S: f64 = 60.0;

/// The atmospheric flight window: from the start of the entry (else the first atmospheric
/// phase) to [`OPENING_MARGIN_S`] after the last parachute deployment, at least
/// [`DESCENT_WINDOW_S`] into the descent (so every opening is inside it). `None` when the
/// descent did not run or the window would show everything anyway.
fn atmospheric_window(result: &MissionResult) -> Option<(f64, f64)> {
    let start = |p: PhaseName| {
        result
            .phase(p)
            .and_then(|r| points(&r.history, "t_s", 1.0).first().map(|x| x.0))
    };
    let descent = start(PhaseName::Descent)?;
    let from = start(PhaseName::Entry)
        .or_else(|| start(PhaseName::Stabilization))
        .unwrap_or(descent);
    let end = result.phases.last().map_or(f64::NAN, |p| p.end.time_s);
    // every opening inside the window: the last deployment plus its own margin
    let last_deploy = result.phase(PhaseName::Descent).map_or(0.0, |d| {
        deployments(d).iter().map(|(_, t)| *t).fold(0.0, f64::max)
    });
    let to = descent + DESCENT_WINDOW_S.max(last_deploy + OPENING_MARGIN_S);
    (to < end && to > from).then_some((from, to))
}

/// Time kept after the last parachute deployment in the loads window, s.
pub const OPENING_MARGIN_S: f64 = 30.0;

/// The parachutes' deployment times since the descent began (`time_deploy_<name>_s`), by
/// name, in the summary's order.
fn deployments(descent: &PhaseResult) -> Vec<(String, f64)> {
    descent
        .summary
        .entries()
        .iter()
        .filter_map(|e| {
            let name = e.key.strip_prefix("time_deploy_")?.strip_suffix("_s")?;
            e.value.is_finite().then(|| (name.to_owned(), e.value))
        })
        .collect()
}

/// Angle of attack with its amplitude envelope (and the analytic one where computed).
pub fn angle_of_attack(result: &MissionResult) -> Chart {
    let mut c = Chart::new(
        "Angle of attack",
        "mission time (s)",
        "angle of attack (deg)",
    );
    if let Some((a, b)) = atmospheric_window(result) {
        c = c.x_range(a, b);
    }
    c = per_phase(c, result, &[("aoa_deg", 1.0)], "", SeriesStyle::Line);
    let mut amplitude_named = false;
    let mut envelope_named = false;
    for p in &result.phases {
        for (column, style, colour, label, named) in [
            (
                "aoa_amplitude_deg",
                SeriesStyle::Dashed,
                Colour::Black,
                "amplitude (energy)",
                &mut amplitude_named,
            ),
            (
                "envelope_aoa_deg",
                SeriesStyle::Dashed,
                Colour::Grey,
                "envelope (analytic)",
                &mut envelope_named,
            ),
        ] {
            let upper = points(&p.history, column, 1.0);
            if upper.is_empty() {
                continue;
            }
            let lower: Vec<(f64, f64)> = upper.iter().map(|&(t, a)| (t, -a)).collect();
            let name = if *named { "" } else { label };
            *named = true;
            c = c
                .series(Series::styled(name, upper, style).with_colour(colour))
                .series(Series::styled("", lower, style).with_colour(colour));
        }
    }
    mark_phases(c, result)
}

/// Pitch rate (rad/s) against mission time.
pub fn pitch_rate(result: &MissionResult) -> Chart {
    let c = Chart::new("Pitch rate", "mission time (s)", "pitch rate (rad/s)");
    let c = per_phase(
        c,
        result,
        &[("pitch_rate_rad_s", 1.0)],
        "",
        SeriesStyle::Line,
    );
    mark_phases(c, result)
}

/// Axial and lateral load factors (g) and the parachute load.
pub fn loads(result: &MissionResult) -> Chart {
    let mut c = Chart::new("Load factors", "mission time (s)", "load factor (g)");
    if let Some((a, b)) = atmospheric_window(result) {
        c = c.x_range(a, b);
    }
    let c = per_phase(
        c,
        result,
        &[("axial_g", 1.0), ("load_g", 1.0)],
        " axial",
        SeriesStyle::Line,
    );
    let c = per_phase(
        c,
        result,
        &[("lateral_g", 1.0)],
        " lateral",
        SeriesStyle::Dashed,
    );
    mark_phases(c, result)
}

/// Residual acceleration at the experiment (g, log axis) with the microgravity levels.
pub fn residual_acceleration(result: &MissionResult) -> Chart {
    let c = Chart::new(
        "Residual acceleration at the experiment",
        "mission time (s)",
        "acceleration (g)",
    )
    .log_y();
    let c = per_phase(c, result, &[("g_residual", 1.0)], "", SeriesStyle::Line);
    let c = per_phase(
        c,
        result,
        &[("g_m", 1.0)],
        " rotation G_m",
        SeriesStyle::Dashed,
    )
    .hline(1e-4, "1e-4 g")
    .hline(1e-5, "1e-5 g");
    mark_phases(floor_log_axis(c, RESIDUAL_FLOOR_G), result)
}

/// The lowest residual acceleration the log axis shows, g. The rotational part G_m = ω² l_m
/// touches zero wherever a rate changes sign (the restrainer's ω_p does, reaching ~1e-36 g);
/// drawn to there, the 1e-4 g and 1e-5 g levels would share the top few percent of the panel.
/// Four decades below the finer level keep every window readable; lower values leave the
/// panel at its bottom edge.
pub const RESIDUAL_FLOOR_G: f64 = 1e-9;

/// Fixes a log y axis to [`floor`, the data's top decade] when the data reach below `floor`;
/// otherwise the axis is fitted to the data as usual.
fn floor_log_axis(chart: Chart, floor: f64) -> Chart {
    let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
    let values = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .chain(chart.hlines.iter().map(|l| l.value));
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        min = min.min(v);
        max = max.max(v);
    }
    if min >= floor || max <= floor {
        return chart;
    }
    let top = 10f64.powf(max.log10().ceil().max(floor.log10() + 1.0));
    chart.y_range(floor, top)
}

/// The descent's speed and sink rate against time since the descent began, with the
/// parachute deployments marked.
pub fn descent_speed(result: &MissionResult) -> Chart {
    let mut c = Chart::new(
        "Descent under parachutes",
        "time since descent start (s)",
        "speed (m/s)",
    );
    let Some(d) = result.phase(PhaseName::Descent) else {
        return c;
    };
    let h = &d.history;
    let t0 = points(h, "t_s", 1.0).first().map_or(0.0, |p| p.0);
    let shift = |pts: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        pts.into_iter().map(|(t, v)| (t - t0, v)).collect()
    };
    c = c.series(
        Series::line("speed", shift(points(h, "velocity_m_s", 1.0))).with_colour(Colour::Green),
    );
    let sink = shift(points(h, "vertical_velocity_m_s", -1.0));
    if !sink.is_empty() {
        c = c.series(
            Series::styled("sink rate", sink, SeriesStyle::Dashed).with_colour(Colour::Blue),
        );
    }
    for (name, t) in deployments(d) {
        c = c.vline(t, format!("{name} deploys"));
    }
    c
}

/// Each parachute's riser tension (kN) against time since the descent began, with its
/// opening peak marked and labelled.
pub fn riser_tension(result: &MissionResult) -> Chart {
    let mut c = Chart::new(
        "Riser tension per parachute",
        "time since descent start (s)",
        "riser tension (kN)",
    );
    let Some(d) = result.phase(PhaseName::Descent) else {
        return c;
    };
    let h = &d.history;
    let t0 = points(h, "t_s", 1.0).first().map_or(0.0, |p| p.0);
    let mut k = 0;
    for (name, _) in deployments(d) {
        let pts: Vec<(f64, f64)> = points(h, &format!("tension_{name}_n"), 1e-3)
            .into_iter()
            .map(|(t, v)| (t - t0, v))
            .collect();
        let Some(&peak) = pts
            .iter()
            .filter(|p| p.1.is_finite())
            .max_by(|a, b| a.1.total_cmp(&b.1))
        else {
            continue;
        };
        let colour = Colour::nth(k);
        k += 1;
        // the summary's peak is located between the samples; the marker sits at it
        let opening_kn = d
            .summary
            .get(&format!("opening_load_{name}_n"))
            .map_or(peak.1, |v| v * 1e-3);
        c = c
            .series(Series::line(name.clone(), pts).with_colour(colour))
            .series(
                Series::styled(
                    format!("{name} opening peak {opening_kn:.1} kN at {:.1} s", peak.0),
                    vec![(peak.0, opening_kn)],
                    SeriesStyle::Markers,
                )
                .with_colour(colour),
            );
    }
    c
}

/// The descent's speed and sink rate against altitude (km, upwards), with the deployment
/// altitudes marked.
pub fn descent_altitude(result: &MissionResult) -> Chart {
    let mut c = Chart::new("Descent against altitude", "speed (m/s)", "altitude (km)");
    let Some(d) = result.phase(PhaseName::Descent) else {
        return c;
    };
    let h = &d.history;
    let against_altitude = |column: &str, scale: f64| -> Vec<(f64, f64)> {
        let (Some(a), Some(j)) = (h.column_index("altitude_m"), h.column_index(column)) else {
            return Vec::new();
        };
        h.rows().map(|r| (scale * r[j], r[a] / 1000.0)).collect()
    };
    c = c.series(
        Series::line("speed", against_altitude("velocity_m_s", 1.0)).with_colour(Colour::Green),
    );
    let sink = against_altitude("vertical_velocity_m_s", -1.0);
    if !sink.is_empty() {
        c = c.series(
            Series::styled("sink rate", sink, SeriesStyle::Dashed).with_colour(Colour::Blue),
        );
    }
    for (name, _) in deployments(d) {
        if let Some(a) = d.summary.get(&format!("altitude_deploy_{name}_m")) {
            c = c.hline(a / 1000.0, format!("{name} deploys"));
        }
    }
    c
}

/// Every mission plot that has data, with its file stem.
pub fn mission_plots(result: &MissionResult) -> Vec<NamedPlot> {
    let charts: [(&'static str, Chart); 14] = [
        ("altitude", altitude(result)),
        ("speed", speed(result)),
        ("aoa", angle_of_attack(result)),
        ("pitch_rate", pitch_rate(result)),
        ("loads", loads(result)),
        ("residual_acceleration", residual_acceleration(result)),
        ("descent_speed", descent_speed(result)),
        ("riser_tension", riser_tension(result)),
        ("descent_altitude", descent_altitude(result)),
        ("trajectory", trajectory(result)),
        ("ground_track", ground_track(result)),
        ("aoa_beta", aoa_beta(result)),
        ("rosette", rosette(result)),
        ("body_rates", body_rates(result)),
    ];
    let has_data = |c: &Chart| c.series.iter().any(|s| !s.points.is_empty());
    let mut overview = Figure::new("Mission overview", 2);
    for (name, c) in &charts {
        if matches!(
            *name,
            "altitude" | "speed" | "aoa" | "loads" | "residual_acceleration" | "descent_speed"
        ) && has_data(c)
        {
            overview = overview.chart(c.clone());
        }
    }
    let mut out: Vec<NamedPlot> = charts
        .into_iter()
        .filter(|(_, c)| has_data(c))
        .map(|(name, c)| NamedPlot {
            name: name.to_owned(),
            plot: Plot::Chart(c),
        })
        .collect();
    if !overview.charts.is_empty() {
        out.push(NamedPlot {
            name: "overview".to_owned(),
            plot: Plot::Figure(overview),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use sarasim::{FlightState, Summary};

    fn phase(name: PhaseName, columns: &[&str], t: &[f64]) -> PhaseResult {
        let mut all = vec!["t_s"];
        all.extend_from_slice(columns);
        let mut h = History::new(&all);
        for &ti in t {
            let mut row = vec![ti];
            row.extend(columns.iter().map(|_| 1.0 + ti));
            h.push(&row);
        }
        PhaseResult {
            phase: name,
            history: h,
            summary: Summary::new(),
            end: FlightState::default(),
            warnings: Vec::new(),
            solver: Default::default(),
        }
    }

    fn mission() -> MissionResult {
        let mut descent = phase(
            PhaseName::Descent,
            &[
                "altitude_m",
                "velocity_m_s",
                "vertical_velocity_m_s",
                "load_g",
                "aoa_deg",
            ],
            &[500.0, 510.0, 900.0],
        );
        descent.summary.set("time_deploy_drogue_s", 0.0);
        descent.summary.set("time_deploy_main_s", 27.0);
        descent.summary.set("time_deploy_spare_s", f64::NAN);
        MissionResult {
            phases: vec![
                phase(
                    PhaseName::Coast,
                    &["altitude_m", "velocity_m_s", "g_residual", "g_m"],
                    &[0.0, 400.0],
                ),
                phase(
                    PhaseName::Entry,
                    &[
                        "altitude_m",
                        "velocity_m_s",
                        "aoa_deg",
                        "aoa_amplitude_deg",
                        "axial_g",
                        "lateral_g",
                    ],
                    &[400.0, 450.0],
                ),
                descent,
            ],
        }
    }

    #[test]
    fn charts_have_one_series_per_phase_and_markers_at_inner_boundaries() {
        let m = mission();
        let a = altitude(&m);
        assert_eq!(a.series.len(), 3);
        assert_eq!(a.series[1].colour, Some(phase_colour(PhaseName::Entry)));
        // km
        assert!((a.series[0].points[0].1 - 1e-3).abs() < 1e-15);
        let marks: Vec<f64> = a.vlines.iter().map(|v| v.value).collect();
        assert_eq!(marks, [400.0, 500.0]);
        // The entry's AoA chart spans 400-900 s: only the descent boundary is inside.
        let aoa = angle_of_attack(&m);
        assert_eq!(aoa.vlines.len(), 1);
        assert!(aoa.series.iter().any(|s| s.name == "amplitude (energy)"));
        let g = residual_acceleration(&m);
        assert_eq!(g.hlines.len(), 2);
        assert_eq!(g.y_range, None, "the data stay above the floor: fitted");
        assert!(
            g.vlines.is_empty(),
            "only the coast has residual acceleration"
        );
    }

    #[test]
    fn residual_axis_stops_at_its_floor_when_a_rate_crosses_zero() {
        let chart = Chart::new("g", "t", "g")
            .log_y()
            .series(Series::line(
                "coast",
                vec![(0.0, 3e-4), (1.0, 1e-36), (2.0, 2e-6)],
            ))
            .hline(1e-5, "1e-5 g");
        let (lo, hi) = floor_log_axis(chart, RESIDUAL_FLOOR_G)
            .y_range
            .expect("fixed at the floor");
        assert!((lo / RESIDUAL_FLOOR_G - 1.0).abs() < 1e-12);
        assert!(
            (hi / 1e-3 - 1.0).abs() < 1e-12,
            "the top decade of 3e-4: {hi}"
        );
    }

    #[test]
    fn descent_chart_marks_deployed_parachutes_relative_to_the_descent_start() {
        let d = descent_speed(&mission());
        let marks: Vec<(f64, &str)> = d
            .vlines
            .iter()
            .map(|v| (v.value, v.label.as_str()))
            .collect();
        assert_eq!(marks, [(0.0, "drogue deploys"), (27.0, "main deploys")]);
        assert!((d.series[0].points[1].0 - 10.0).abs() < 1e-12);
        // Sink rate is the negated vertical velocity.
        assert!(d.series[1].points[0].1 < 0.0);
    }

    #[test]
    fn plots_without_data_are_left_out_and_everything_renders() {
        let m = mission();
        let plots = mission_plots(&m);
        let names: Vec<&str> = plots.iter().map(|p| p.name.as_str()).collect();
        assert!(!names.contains(&"pitch_rate"), "{names:?}");
        assert!(names.contains(&"overview"));
        let both = render(&plots[0].plot, PlotFormats::Both).unwrap();
        assert!(both.svg.as_deref().unwrap().contains("Altitude"));
        assert_eq!(&both.png.as_deref().unwrap()[..4], b"\x89PNG");
        let svg_only = render(&plots[0].plot, PlotFormats::Svg).unwrap();
        assert_eq!((svg_only.svg, svg_only.png), (both.svg, None));
        let png_only = render(&plots[0].plot, PlotFormats::Png).unwrap();
        assert_eq!((png_only.svg, png_only.png), (None, both.png));
        assert_eq!(
            render(&plots[0].plot, PlotFormats::None).unwrap(),
            Rendered::default()
        );
        assert!(mission_plots(&MissionResult::default()).is_empty());
    }

    #[test]
    fn the_loads_window_reaches_past_a_late_main_opening() {
        let mut m = mission();
        m.phases[2].end.time_s = 900.0;
        // main at 27 s: the 60 s window (500 → 560 s) holds it
        assert_eq!(loads(&m).x_range, Some((400.0, 560.0)));
        // a main that opens 300 s into the descent is inside too, with its margin
        m.phases[2].summary.set("time_deploy_main_s", 300.0);
        assert_eq!(
            loads(&m).x_range,
            Some((400.0, 500.0 + 300.0 + OPENING_MARGIN_S))
        );
        // past the end of the flight: the whole flight is shown
        m.phases[2].summary.set("time_deploy_main_s", 390.0);
        assert_eq!(loads(&m).x_range, None);
    }

    #[test]
    fn riser_tension_has_a_line_and_a_labelled_opening_peak_per_parachute() {
        let mut m = mission();
        let mut d = phase(
            PhaseName::Descent,
            &["altitude_m", "tension_drogue_n", "tension_main_n"],
            &[500.0, 510.0, 520.0],
        );
        d.summary.set("time_deploy_drogue_s", 0.0);
        d.summary.set("time_deploy_main_s", 15.0);
        d.summary.set("opening_load_main_n", 25_000.0);
        m.phases[2] = d;
        let c = riser_tension(&m);
        let names: Vec<&str> = c.series.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names.len(), 4, "{names:?}");
        assert_eq!(names[0], "drogue");
        assert_eq!(names[2], "main");
        // kN against time since the descent began; the main's marker at the summary's peak,
        // at the time of the largest sample (the rows are 1 + t: the last one)
        assert_eq!(c.series[2].points[1], (10.0, 0.511));
        assert_eq!(c.series[3].points, [(20.0, 25.0)]);
        assert!(names[3].contains("25.0 kN at 20.0 s"), "{}", names[3]);
        // without the summary's value the marker sits on the largest sample
        assert_eq!(c.series[1].points, [(20.0, 0.521)]);
    }

    #[test]
    fn descent_altitude_puts_altitude_up_and_marks_the_deployment_altitudes() {
        let mut m = mission();
        m.phases[2].summary.set("altitude_deploy_main_m", 4500.0);
        let c = descent_altitude(&m);
        // (speed, altitude km): both columns are 1 + t in the test history
        assert_eq!(c.series[0].points[0], (501.0, 0.501));
        assert_eq!(
            c.series[1].points[0],
            (-501.0, 0.501),
            "sink rate = −vertical velocity"
        );
        let marks: Vec<(f64, &str)> = c
            .hlines
            .iter()
            .map(|h| (h.value, h.label.as_str()))
            .collect();
        assert_eq!(marks, [(4.5, "main deploys")]);
    }
}
