//! What `montecarlo` and `merge` both write: `runs.csv`, `stats.json`, with the cargo feature
//! `parquet` also `runs.parquet` (`campaign_parquet`), the plots, and the statistics
//! table they print.
//!
//! Plots (`DIR/plots/`, SVG and PNG or as `--plots` says, drawn in parallel), each drawn only
//! when its columns are in the table:
//! - `hist_<column>`: histograms of the main outputs (pitch rate after separation, G_m,
//!   apogee, lateral and axial loads, angle of attack at deployment, splashdown speed and
//!   downrange) and of every other output a requirement bounds, each with its 1st and 99th
//!   percentiles and every requirement on it (the limit, and the probability of meeting it
//!   with its 95 % Wilson interval) marked; none for a constant column; a six_dof campaign
//!   adds the coning amplitude at the entry's end, the time below 1e-5 g at the experiment
//!   and the roll rate after separation;
//! - `landing`: the splashdown points (downrange, crossrange from the start, km)
//!   with their 95 % dispersion ellipse from the sample covariance (k = √χ²₂(0.95) = 2.4477),
//!   its centre, semi-axes and orientation written in the legend; for a campaign with a site,
//!   on the map instead (latitude against longitude, deg) with the 1, 2, 3 σ ellipses;
//! - `g_m_vs_offset`: G_m of the coast against the drawn separation offset.

use std::io::Write as _;
use std::path::PathBuf;

use sarasim::campaign::report::RequirementStats;
use sarasim::campaign::stats::percentile_sorted;
use sarasim::campaign::{CampaignStats, ResultTable};
use sarasim::mission::requirements::Sense;
use sarasim_plot::{Bins, Chart, Ellipse, Series, SeriesStyle, histogram, scatter_with_ellipse};

pub use super::campaign_summary::stats_table;
use crate::error::CliError;
use crate::outdir::OutDir;
use crate::plots::{self, NamedPlot, Plot, PlotFormats};

/// The results file.
pub const RUNS_CSV: &str = "runs.csv";
/// The statistics file.
pub const STATS_JSON: &str = "stats.json";

/// How many data files [`write_campaign`] writes before the plots: `runs.csv`, `stats.json`
/// and, with the feature `parquet`, `runs.parquet`.
pub const DATA_FILES: usize = if cfg!(feature = "parquet") { 3 } else { 2 };

/// Writes `DIR/runs.csv`, `DIR/stats.json`, with the feature `parquet` `DIR/runs.parquet`, for
/// a campaign with a site the landing maps ([`write_maps`]), and the plots in `formats`;
/// returns the paths written (the [`DATA_FILES`] data files first).
pub fn write_campaign(
    out: &OutDir,
    table: &ResultTable,
    stats: &CampaignStats,
    formats: PlotFormats,
) -> Result<Vec<PathBuf>, CliError> {
    // row by row: at a million runs the text is gigabytes
    let runs = out.write(RUNS_CSV, |w| {
        let mut w = std::io::BufWriter::with_capacity(1 << 16, w);
        table.write_csv(&mut w)?;
        w.flush()
    })?;
    let json = stats_json(stats)?;
    let stats_path = out.write(STATS_JSON, |w| w.write_all(json.as_bytes()))?;
    let mut written = vec![runs, stats_path];
    #[cfg(feature = "parquet")]
    {
        use super::campaign_parquet::{RUNS_PARQUET, to_parquet};
        let bytes = to_parquet(table).map_err(|e| {
            CliError::Output(format!(
                "cannot encode `{}`: {e}",
                out.dir().join(RUNS_PARQUET).display()
            ))
        })?;
        written.push(out.write(RUNS_PARQUET, |w| w.write_all(&bytes))?);
    }
    written.extend(write_maps(out, table, stats)?);
    written.extend(write_plots(out, table, stats, formats)?);
    Ok(written)
}

/// For a campaign with a site, writes the landing map as `DIR/landing.geojson` and
/// `DIR/landing.kml` (every landing point, the mean one, the 1, 2, 3 σ ellipses); returns the
/// paths written (none without a site).
pub fn write_maps(
    out: &OutDir,
    table: &ResultTable,
    stats: &CampaignStats,
) -> Result<Vec<PathBuf>, CliError> {
    use crate::geo_export::{LANDING_GEOJSON, LANDING_KML, landing_geojson, landing_kml};
    let Some(site) = &stats.campaign.site else {
        return Ok(Vec::new());
    };
    let points = sarasim::campaign::landing::landing_points(site, table);
    let landing = stats.landing.as_ref();
    let geojson = landing_geojson(&points, landing, site);
    let title = format!("sarasim: landing points of {}", stats.campaign.scenario);
    let kml = landing_kml(&title, &points, landing, site);
    Ok(vec![
        out.write(LANDING_GEOJSON, |w| w.write_all(geojson.as_bytes()))?,
        out.write(LANDING_KML, |w| w.write_all(kml.as_bytes()))?,
    ])
}

/// What a campaign wrote, for its closing note: the data and map files by name, the plots
/// counted (`wrote DIR/runs.csv, DIR/stats.json and 12 plots in DIR/plots`).
pub fn written_note(dir: &std::path::Path, written: &[PathBuf]) -> String {
    let plots = dir.join("plots");
    let (in_plots, files): (Vec<&PathBuf>, Vec<&PathBuf>) =
        written.iter().partition(|p| p.starts_with(&plots));
    let names: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    let mut note = format!("wrote {}", names.join(", "));
    if !in_plots.is_empty() {
        let _ = std::fmt::Write::write_fmt(
            &mut note,
            format_args!(" and {} plots in {}", in_plots.len(), plots.display()),
        );
    }
    note
}

/// `stats.json`'s text (pretty JSON and a final newline).
pub fn stats_json(stats: &CampaignStats) -> Result<String, CliError> {
    serde_json::to_string_pretty(stats)
        .map(|s| s + "\n")
        .map_err(|e| CliError::Output(format!("cannot format the statistics: {e}")))
}

/// The main outputs, histogrammed when present: (column, axis label).
const HISTOGRAMS: [(&str, &str); 8] = [
    (
        "separation.pitch_rate_end_rad_s",
        "platform pitch rate after separation (rad/s)",
    ),
    (
        "mission.max_g_m",
        "largest G_m = l_m ω²/g0 during the coast (g)",
    ),
    ("coast.apogee_m", "apogee (m)"),
    ("mission.max_lateral_g", "largest lateral load factor (g)"),
    ("mission.max_axial_g", "largest axial load factor (g)"),
    (
        "mission.aoa_amplitude_at_deployment_deg",
        "angle-of-attack amplitude at drag-chute deployment (deg)",
    ),
    ("mission.velocity_splashdown_m_s", "splashdown speed (m/s)"),
    ("mission.downrange_splashdown_m", "landing downrange (m)"),
];

/// The outputs of a six_dof campaign (one whose table has the separation's 3-D columns),
/// histogrammed besides [`HISTOGRAMS`] (where, under six_dof, the amplitude is the total angle
/// of attack α_t's and the lateral load the total |C_N(α_t)| q S/(m g0)): the coning amplitude
/// at the entry's end, the microgravity window at the experiment and the spin after separation.
const SIX_DOF_HISTOGRAMS: [(&str, &str); 3] = [
    (
        "entry.aoa_amplitude_end_deg",
        "coning (total angle of attack) amplitude at the entry's end (deg)",
    ),
    (
        "mission.time_below_1e-5_g_s",
        "coast time below 1e-5 g at the experiment (s)",
    ),
    (
        "separation.roll_rate_end_rad_s",
        "platform roll rate after separation (rad/s)",
    ),
];

/// The column that marks a six_dof campaign: the separation in three dimensions writes it.
const SIX_DOF_MARKER: &str = "separation.roll_rate_end_rad_s";

/// χ²(2 dof) 95 % quantile, square-rooted: the 95 % ellipse of a bivariate normal.
const K_95_2D: f64 = 2.447_746_830_680_816;

fn finite_pairs(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .collect()
}

/// A mean point and a 2 × 2 covariance matrix.
type MeanCovariance = ((f64, f64), [[f64; 2]; 2]);

/// Sample mean and covariance (n − 1) of points.
fn covariance(points: &[(f64, f64)]) -> Option<MeanCovariance> {
    if points.len() < 2 {
        return None;
    }
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let (mut xx, mut xy, mut yy) = (0.0, 0.0, 0.0);
    for (x, y) in points {
        xx += (x - mx) * (x - mx);
        xy += (x - mx) * (y - my);
        yy += (y - my) * (y - my);
    }
    let d = n - 1.0;
    Some(((mx, my), [[xx / d, xy / d], [xy / d, yy / d]]))
}

/// A histogram of one output with what a reader checks it against: the 1st and 99th
/// percentiles, and each requirement on the column with its limit and the probability of
/// meeting it (with the 95 % Wilson interval). `None` for a column without two distinct
/// finite values (a constant has no spread to draw; the statistics table shows it).
fn output_histogram(
    name: &str,
    label: &str,
    values: &[f64],
    requirements: &[RequirementStats],
) -> Option<Chart> {
    let mut finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    finite.sort_by(f64::total_cmp);
    let (first, last) = (*finite.first()?, *finite.last()?);
    if last <= first {
        return None;
    }
    let mut chart = histogram(name, label, &finite, Bins::Auto).ok()?;
    let (p1, p99) = (
        percentile_sorted(&finite, 1.0),
        percentile_sorted(&finite, 99.0),
    );
    chart = chart
        .vline(p1, format!("p1 {}", short(p1)))
        .vline(p99, format!("p99 {}", short(p99)));
    // the probabilities in the title (horizontal, readable), the limits as short marks
    let mut verdicts = Vec::new();
    for r in requirements
        .iter()
        .filter(|r| r.outputs.iter().any(|o| o == name))
    {
        let p = r.probability.map_or("no trials".to_owned(), |p| {
            format!("P = {p:.3} [{:.3}, {:.3}]", r.lower_95, r.upper_95)
        });
        let bound = if r.sense == Sense::Max { "≤" } else { "≥" };
        verdicts.push(format!("{} {bound} {}: {p}", r.name, short(r.limit)));
        chart = chart.vline(r.limit, format!("{} {}", r.name, short(r.limit)));
    }
    if !verdicts.is_empty() {
        chart.title = format!("{name}: {}", verdicts.join("; "));
    }
    Some(chart)
}

/// A number for a plot label: four significant digits.
fn short(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        format!("{v:.3e}")
    } else {
        format!("{}", (v * 1e4).round() / 1e4)
    }
}

/// The campaign plots that the table's columns allow.
pub fn campaign_plots(table: &ResultTable, stats: &CampaignStats) -> Vec<NamedPlot> {
    let mut out = Vec::new();
    let mut add = |name: String, chart: Chart| {
        out.push(NamedPlot {
            name,
            plot: Plot::Chart(chart),
        });
    };
    let col = |name: &str| table.ok_column(name);
    // the main outputs, then every other output a requirement bounds
    let six_dof = table.ok_column(SIX_DOF_MARKER).is_some();
    let mut columns: Vec<(String, String)> = HISTOGRAMS
        .iter()
        .chain(SIX_DOF_HISTOGRAMS.iter().filter(|_| six_dof))
        .map(|(n, l)| ((*n).to_owned(), (*l).to_owned()))
        .collect();
    for r in &stats.requirements {
        for o in &r.outputs {
            if !columns.iter().any(|(n, _)| n == o) {
                columns.push((o.clone(), o.clone()));
            }
        }
    }
    for (name, label) in &columns {
        let Some(chart) = col(name)
            .and_then(|values| output_histogram(name, label, &values, &stats.requirements))
        else {
            continue;
        };
        add(format!("hist_{}", name.replace('.', "_")), chart);
    }
    if let (Some(site), Some(l)) = (&stats.campaign.site, &stats.landing) {
        add("landing".to_owned(), landing_map(site, l, table));
    } else if let (Some(x), Some(y)) = (
        col("mission.downrange_splashdown_m"),
        col("mission.crossrange_splashdown_m"),
    ) {
        let km: Vec<(f64, f64)> = finite_pairs(&x, &y)
            .into_iter()
            .map(|(a, b)| (a / 1000.0, b / 1000.0))
            .collect();
        if let Some(e) =
            covariance(&km).and_then(|(m, c)| Ellipse::from_covariance(m, c, K_95_2D).ok())
        {
            // the ellipse's numbers in its legend entry: what a recovery team radios
            let name = format!(
                "95 % ellipse: centre ({}, {}) km, semi-axes {} × {} km, axis at {:.1}° from downrange",
                short(e.centre.0),
                short(e.centre.1),
                short(e.semi_axis_a),
                short(e.semi_axis_b),
                sarasim::state::wrapped_deg(e.orientation_rad)
            );
            let chart = scatter_with_ellipse(
                "Landing points",
                "downrange (km)",
                "crossrange (km)",
                "runs",
                km,
                &e,
                name,
            );
            add("landing".to_owned(), chart);
        }
    }
    if let (Some(x), Some(y)) = (col("separation.offset_mm"), col("mission.max_g_m")) {
        let pts = finite_pairs(&x, &y);
        if !pts.is_empty() {
            let chart = Chart::new(
                "Microgravity against separation offset",
                "separation offset x0 (mm)",
                "G_m (g)",
            )
            .series(Series::styled("runs", pts, SeriesStyle::Markers))
            .hline(1e-5, "1e-5 g");
            add("g_m_vs_offset".to_owned(), chart);
        }
    }
    out
}

/// The landing points of a campaign with a site on the map, latitude against longitude (deg),
/// with the mean point and the 1, 2, 3 σ ellipses drawn as their outlines.
fn landing_map(
    site: &sarasim::campaign::landing::SiteInfo,
    l: &sarasim::campaign::landing::LandingDispersion,
    table: &ResultTable,
) -> Chart {
    let points: Vec<(f64, f64)> = sarasim::campaign::landing::landing_points(site, table)
        .iter()
        .map(|p| (p.longitude_deg, p.latitude_deg))
        .collect();
    let mut c = Chart::new("Landing points", "longitude (deg)", "latitude (deg)")
        .series(Series::styled("runs", points, SeriesStyle::Markers));
    for e in &l.ellipses {
        let ring: Vec<(f64, f64)> = l
            .ring(e, site, sarasim::campaign::landing::RING_VERTICES)
            .into_iter()
            .map(|(lat, lon)| (lon, lat))
            .collect();
        c = c.series(Series::line(
            format!(
                "{}σ ({:.1} %): {} × {} km, axis {:.1}° from north",
                e.sigma,
                100.0 * e.probability,
                short(e.semi_major_m / 1000.0),
                short(e.semi_minor_m / 1000.0),
                e.major_axis_azimuth_deg
            ),
            ring,
        ));
    }
    c.series(Series::styled(
        format!(
            "mean ({})",
            crate::mission_report::lat_lon_words(l.centre_latitude_deg, l.centre_longitude_deg)
        ),
        vec![(l.centre_longitude_deg, l.centre_latitude_deg)],
        SeriesStyle::Markers,
    ))
}

/// Draws the plots that the table's columns allow into `DIR/plots/`, in `formats`.
pub fn write_plots(
    out: &OutDir,
    table: &ResultTable,
    stats: &CampaignStats,
    formats: PlotFormats,
) -> Result<Vec<PathBuf>, CliError> {
    plots::write_all(out, "plots", &campaign_plots(table, stats), formats)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_covariance_matches_hand_computation() {
        let (m, c) = covariance(&[(0.0, 0.0), (2.0, 2.0), (4.0, 1.0)]).unwrap();
        assert!((m.0 - 2.0).abs() < 1e-15 && (m.1 - 1.0).abs() < 1e-15);
        // deviations x: -2, 0, 2; y: -1, 1, 0 → xx = 8/2, xy = 2/2, yy = 2/2
        assert!((c[0][0] - 4.0).abs() < 1e-15);
        assert!((c[0][1] - 1.0).abs() < 1e-15 && (c[1][0] - 1.0).abs() < 1e-15);
        assert!((c[1][1] - 1.0).abs() < 1e-15);
        assert!(covariance(&[(1.0, 1.0)]).is_none());
    }

    #[test]
    fn k_95_is_the_chi2_quantile() {
        // P(χ²₂ ≤ k²) = 1 − exp(−k²/2) = 0.95
        assert!((1.0 - (-K_95_2D * K_95_2D / 2.0).exp() - 0.95).abs() < 1e-12);
    }

    fn requirement(name: &str, output: &str, limit: f64) -> RequirementStats {
        RequirementStats {
            name: name.to_owned(),
            limit,
            sense: Sense::Max,
            outputs: vec![output.to_owned()],
            successes: 9,
            trials: 10,
            probability: Some(0.9),
            lower_95: 0.596,
            upper_95: 0.982,
        }
    }

    #[test]
    fn a_histogram_marks_p1_p99_and_each_requirement_with_its_probability() {
        let values: Vec<f64> = (0..=100).map(f64::from).collect();
        let reqs = [
            requirement("max_load", "mission.max_axial_g", 90.0),
            requirement("other", "mission.max_lateral_g", 1.0),
        ];
        let c = output_histogram("mission.max_axial_g", "axial (g)", &values, &reqs).unwrap();
        let marks: Vec<(f64, &str)> = c
            .vlines
            .iter()
            .map(|v| (v.value, v.label.as_str()))
            .collect();
        assert_eq!(
            marks,
            [(1.0, "p1 1"), (99.0, "p99 99"), (90.0, "max_load 90")]
        );
        assert_eq!(
            c.title,
            "mission.max_axial_g: max_load ≤ 90: P = 0.900 [0.596, 0.982]"
        );
    }

    #[test]
    fn a_constant_or_empty_column_gets_no_histogram() {
        assert!(output_histogram("x", "x", &[3.0, 3.0, f64::NAN], &[]).is_none());
        assert!(output_histogram("x", "x", &[f64::NAN], &[]).is_none());
        assert!(output_histogram("x", "x", &[], &[]).is_none());
    }
}
