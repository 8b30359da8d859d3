//! `sarasim figures`: the paper's Figures 3, 4, 6, 7, 8, 9 and 10 regenerated from the bundled
//! presets (`scenarios/paper/fig*.toml`, data from [`sarasim::validate::figures`]), each as a
//! chart with the paper's reported values marked ("paper": a point, a band or a line) and the
//! table behind it (CSV, long format: one row per plotted point, `series` first).
//!
//! Every figure also carries a few lines comparing sarasim with the paper, printed by the
//! command and repeated in `docs/figures.md`.

use std::fmt::Write as _;

use sarasim::phase::PhaseResult;
use sarasim::validate::figures::{
    self as data, EntryCase, FigureError, RESTRAINER_MODELS, SEPARATION_MODELS,
};
use sarasim_plot::{Chart, Colour, Figure, PaperShape, Series, SeriesStyle, Span};

use crate::plots::Plot;

/// The names of the figures, in the paper's order.
pub const NAMES: [&str; 7] = ["fig3", "fig4", "fig6", "fig7", "fig8", "fig9", "fig10"];

/// The CSV behind a figure: a header and rows of numbers (the series name first).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names (with units).
    pub header: Vec<String>,
    /// Rows: the series name, then one number per remaining column.
    pub rows: Vec<(String, Vec<f64>)>,
}

impl Table {
    fn new(header: &[&str]) -> Self {
        Self {
            header: header.iter().map(|s| (*s).to_owned()).collect(),
            rows: Vec::new(),
        }
    }

    fn push(&mut self, series: &str, values: &[f64]) {
        self.rows.push((series.to_owned(), values.to_vec()));
    }

    /// The table as CSV text (numbers in the shortest form that reads back exactly; NaN as an
    /// empty cell).
    pub fn to_csv(&self) -> String {
        let mut s = self.header.join(",");
        s.push('\n');
        for (name, values) in &self.rows {
            s.push_str(&csv_cell(name));
            for v in values {
                s.push(',');
                s.push_str(&crate::report::csv_number(*v));
            }
            s.push('\n');
        }
        s
    }
}

fn csv_cell(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// One regenerated figure.
#[derive(Clone, Debug, PartialEq)]
pub struct PaperFigure {
    /// File stem (`fig3`).
    pub name: &'static str,
    /// What to draw.
    pub plot: Plot,
    /// The data behind it.
    pub table: Table,
    /// How sarasim compares with the paper, one finding per line.
    pub comparison: Vec<String>,
}

/// Builds the figure `name` (one of [`NAMES`]).
pub fn build(name: &str) -> Result<PaperFigure, FigureError> {
    match name {
        "fig3" => fig3(),
        "fig4" => fig4(),
        "fig6" => fig6(),
        "fig7" => fig7(),
        "fig8" => fig8_or_9(true),
        "fig9" => fig8_or_9(false),
        _ => fig10(),
    }
}

/// Model names as the legends show them.
fn separation_label(model: &str) -> &'static str {
    match model {
        "paper" => "paper's eqs 1-9 (model \"paper\")",
        _ => "pin-stop springs (model \"pin_stop\")",
    }
}

fn restrainer_label(model: &str) -> &'static str {
    match model {
        "paper" => "eqs 10-11 (model \"paper\")",
        _ => "tether cord (model \"tether\")",
    }
}

fn fig3() -> Result<PaperFigure, FigureError> {
    let d = data::fig3()?;
    let mut chart = Chart::new(
        "Fig 3: platform rotation after separation",
        "initial offset x0 (mm)",
        "platform rate |ω_p| (rad/s)",
    );
    let mut table = Table::new(&[
        "series",
        "x0_mm",
        "pitch_rate_rad_s",
        "booster_pitch_rate_rad_s",
    ]);
    let colours = [Colour::Blue, Colour::Vermillion];
    for (k, model) in SEPARATION_MODELS.iter().enumerate() {
        let label = separation_label(model);
        let pts: Vec<(f64, f64)> = d
            .offsets_mm
            .iter()
            .zip(&d.omega_p_rad_s[k])
            .map(|(&x, &w)| (x, w.abs()))
            .collect();
        for (i, &x) in d.offsets_mm.iter().enumerate() {
            table.push(model, &[x, d.omega_p_rad_s[k][i], d.omega_b_rad_s[k][i]]);
        }
        chart = chart
            .series(Series::styled(label, pts, SeriesStyle::LineMarkers).with_colour(colours[k]));
    }
    chart = chart
        .paper_labelled(
            PaperShape::Range(Span::X {
                min: 30.0,
                max: 40.0,
            }),
            "paper: maximum at x0 = 30-40 mm",
        )
        .paper_labelled(
            PaperShape::Line(vec![(30.0, 0.114), (40.0, 0.114)]),
            "paper: ω_p = 0.114 rad/s",
        );
    let mut comparison = Vec::new();
    for (k, model) in SEPARATION_MODELS.iter().enumerate() {
        let (x, w) = d.peak(k);
        comparison.push(format!(
            "{model}: largest |ω_p| = {w:.4} rad/s at x0 = {x:.0} mm (paper: 0.114 rad/s at 30-40 mm); \
             |ω_p| at 40/50/60 mm = {:.4}/{:.4}/{:.4} rad/s",
            d.omega_p_rad_s[k][40].abs(),
            d.omega_p_rad_s[k][50].abs(),
            d.omega_p_rad_s[k][60].abs()
        ));
    }
    Ok(PaperFigure {
        name: "fig3",
        plot: Plot::Chart(chart),
        table,
        comparison,
    })
}

/// (t − t0, column) points of a phase's history.
fn since_start(p: &PhaseResult, column: &str, scale: f64) -> Vec<(f64, f64)> {
    let h = &p.history;
    let (Some(t), Some(j)) = (h.column_index("t_s"), h.column_index(column)) else {
        return Vec::new();
    };
    let t0 = h.row(0).map_or(0.0, |r| r[t]);
    h.rows().map(|r| (r[t] - t0, scale * r[j])).collect()
}

/// (x column, y column) points of a phase's history.
fn xy(p: &PhaseResult, x: &str, kx: f64, y: &str, ky: f64) -> Vec<(f64, f64)> {
    let h = &p.history;
    let (Some(i), Some(j)) = (h.column_index(x), h.column_index(y)) else {
        return Vec::new();
    };
    h.rows().map(|r| (kx * r[i], ky * r[j])).collect()
}

fn fig4() -> Result<PaperFigure, FigureError> {
    let d = data::fig4()?;
    let mut vs_time = Chart::new(
        "ω_p against time",
        "time since the restrainer started (s)",
        "platform rate ω_p (rad/s)",
    );
    let mut vs_altitude = Chart::new(
        "ω_p against altitude",
        "altitude (km)",
        "platform rate ω_p (rad/s)",
    );
    let mut table = Table::new(&["series", "t_s", "altitude_km", "pitch_rate_rad_s"]);
    let colours = [Colour::Vermillion, Colour::Blue];
    let mut comparison = Vec::new();
    for (k, (model, run)) in RESTRAINER_MODELS.iter().zip(&d.runs).enumerate() {
        let label = restrainer_label(model);
        let t = since_start(run, "pitch_rate_rad_s", 1.0);
        let h = xy(run, "altitude_m", 1e-3, "pitch_rate_rad_s", 1.0);
        for (a, b) in t.iter().zip(&h) {
            table.push(model, &[a.0, b.0, a.1]);
        }
        vs_time = vs_time.series(Series::line(label, t.clone()).with_colour(colours[k]));
        vs_altitude = vs_altitude.series(Series::line(label, h).with_colour(colours[k]));
        let g = |key: &str| run.summary.get(key).unwrap_or(f64::NAN);
        let w0 = t.first().map_or(f64::NAN, |p| p.1);
        comparison.push(format!(
            "{model}: ω_p {w0:+.4} → {:+.4} rad/s (smallest |ω_p| {:.4}), cord torn {:.2} m of 10 m, \
             ends at {:.1} km after {:.1} s{} (paper: 0.114 → 0.0153 rad/s from 125 to 140 km)",
            g("pitch_rate_end_rad_s"),
            g("min_abs_pitch_rate_rad_s"),
            g("torn_length_m"),
            g("altitude_end_m") / 1e3,
            g("duration_s"),
            run.warnings
                .first()
                .map(|w| format!(" ({})", w.split(':').next().unwrap_or(w)))
                .unwrap_or_default()
        ));
    }
    vs_time = vs_time.paper(PaperShape::Point { x: 0.0, y: 0.114 });
    vs_altitude = vs_altitude
        .paper(PaperShape::Point { x: 125.0, y: 0.114 })
        .paper(PaperShape::Point {
            x: 140.0,
            y: 0.0153,
        });
    let figure = Figure::new(
        "Fig 4: platform rate under the restrainer (l_R = 10 m, F_R = 10 N)",
        1,
    )
    .chart(vs_time)
    .chart(vs_altitude);
    Ok(PaperFigure {
        name: "fig4",
        plot: Plot::Figure(figure),
        table,
        comparison,
    })
}

fn fig6() -> Result<PaperFigure, FigureError> {
    let d = data::fig6()?;
    let mut chart = Chart::new(
        "Fig 6: microgravity load during the coast (no restrainer)",
        "initial offset angle α0 = arctg(x0/2R) (deg)",
        "G_m = l_m ω_p² / g (l_m = 0.4 m)",
    )
    .log_y()
    // x0 = 0 gives G_m ≈ 0 (round-off, ~1e-35): keep the axis on the decades that matter.
    .y_range(1e-7, 2e-3)
    .hline(1e-4, "1e-4")
    .hline(1e-5, "1e-5");
    let mut table = Table::new(&["series", "x0_mm", "alpha0_deg", "g_m"]);
    let colours = [Colour::Blue, Colour::Vermillion];
    let mut comparison = Vec::new();
    for (k, model) in SEPARATION_MODELS.iter().enumerate() {
        let pts: Vec<(f64, f64)> = d
            .alpha0_deg
            .iter()
            .copied()
            .zip(d.g_m[k].iter().copied())
            .collect();
        for (i, &x) in d.offsets_mm.iter().enumerate() {
            table.push(model, &[x, d.alpha0_deg[i], d.g_m[k][i]]);
        }
        chart = chart.series(
            Series::styled(separation_label(model), pts, SeriesStyle::LineMarkers)
                .with_colour(colours[k]),
        );
        comparison.push(format!(
            "{model}: G_m reaches 1e-5 at α0 = {:.2}° (paper 0.25°) and 1e-4 at {:.2}° (paper 0.9°); \
             G_m at α0 ≈ 2° = {:.2e} (paper > 0.4e-3)",
            d.threshold_deg(k, 1e-5),
            d.threshold_deg(k, 1e-4),
            d.at_deg(k, 2.0)
        ));
    }
    chart = chart
        .paper(PaperShape::Point { x: 0.25, y: 1e-5 })
        .paper(PaperShape::Point { x: 0.9, y: 1e-4 })
        .paper(PaperShape::Point { x: 2.0, y: 4e-4 });
    Ok(PaperFigure {
        name: "fig6",
        plot: Plot::Chart(chart),
        table,
        comparison,
    })
}

/// Points with a break (NaN) where an angle wraps from +180° to −180° (or back).
fn break_wraps(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(points.len());
    for p in points {
        if let Some(&(_, prev)) = out.last() {
            let prev: f64 = prev;
            if prev.is_finite() && (p.1 - prev).abs() > 180.0 {
                out.push((p.0, f64::NAN));
            }
        }
        out.push(p);
    }
    out
}

const CASE_COLOURS: [Colour; 3] = [Colour::Blue, Colour::Vermillion, Colour::Green];

fn case_label(c: &EntryCase) -> String {
    format!("α0 = {:.0}°", c.aoa0_deg)
}

fn fig7() -> Result<PaperFigure, FigureError> {
    let cases = data::entry_cases("fig7")?;
    let mut chart = Chart::new(
        "Fig 7: angle of attack from 96 km to 50 km (ENTRY)",
        "time since 96 km (s)",
        "angle of attack α (deg)",
    )
    .y_range(-180.0, 180.0);
    let mut table = Table::new(&["series", "t_s", "aoa_deg", "aoa_amplitude_deg"]);
    let mut comparison = Vec::new();
    for (c, colour) in cases.iter().zip(CASE_COLOURS) {
        let aoa = since_start(&c.entry, "aoa_deg", 1.0);
        let amp = since_start(&c.entry, "aoa_amplitude_deg", 1.0);
        let name = case_label(c);
        for (a, b) in aoa
            .iter()
            .zip(amp.iter().chain(std::iter::repeat(&(0.0, f64::NAN))))
        {
            table.push(&name, &[a.0, a.1, b.1]);
        }
        chart = chart.series(Series::line(name.clone(), break_wraps(aoa)).with_colour(colour));
        let g = |k: &str| c.entry.summary.get(k).unwrap_or(f64::NAN);
        comparison.push(format!(
            "α0 = {:.0}°: first α = 0 after {:.1} s, last tumbling at {:.1} s; amplitude at 50 km \
             {:.1}° (paper: oscillation within 25-30 s, amplitude 10-90°)",
            c.aoa0_deg,
            g("time_first_aoa_zero_s"),
            g("time_capture_s"),
            g("aoa_amplitude_end_deg"),
        ));
    }
    chart = chart
        .paper_labelled(
            PaperShape::Range(Span::X {
                min: 25.0,
                max: 30.0,
            }),
            "paper: oscillation by 25-30 s",
        )
        .paper_labelled(
            PaperShape::Range(Span::Y {
                min: 10.0,
                max: 90.0,
            }),
            "paper: amplitude 10-90°",
        );
    Ok(PaperFigure {
        name: "fig7",
        plot: Plot::Chart(chart),
        table,
        comparison,
    })
}

fn fig8_or_9(amplitude: bool) -> Result<PaperFigure, FigureError> {
    let name = if amplitude { "fig8" } else { "fig9" };
    let cases = data::entry_cases(name)?;
    let mut chart = if amplitude {
        Chart::new(
            "Fig 8: oscillation amplitude from 50 km to 6 km (STAB)",
            "time since 50 km (s)",
            "angle-of-attack amplitude (deg)",
        )
        .log_y()
    } else {
        Chart::new(
            "Fig 9: lateral load factor from 50 km to 6 km (eq 21)",
            "time since 50 km (s)",
            "lateral load factor G_l (g)",
        )
    };
    let mut table = if amplitude {
        Table::new(&[
            "series",
            "t_s",
            "aoa_amplitude_deg",
            "envelope_aoa_deg",
            "altitude_km",
        ])
    } else {
        Table::new(&["series", "t_s", "lateral_g", "altitude_km"])
    };
    let mut comparison = Vec::new();
    let mut end_t: f64 = 0.0;
    for (c, colour) in cases.iter().zip(CASE_COLOURS) {
        let Some(s) = &c.stabilization else {
            continue;
        };
        let label = case_label(c);
        let alt = since_start(s, "altitude_m", 1e-3);
        end_t = end_t.max(alt.last().map_or(0.0, |p| p.0));
        let g = |k: &str| s.summary.get(k).unwrap_or(f64::NAN);
        if amplitude {
            let amp = since_start(s, "aoa_amplitude_deg", 1.0);
            let env = since_start(s, "envelope_aoa_deg", 1.0);
            for (i, a) in amp.iter().enumerate() {
                let e = env.get(i).map_or(f64::NAN, |p| p.1);
                table.push(&label, &[a.0, a.1, e, alt.get(i).map_or(f64::NAN, |p| p.1)]);
            }
            chart = chart.series(Series::line(label.clone(), amp).with_colour(colour));
            if !env.is_empty() {
                chart = chart.series(
                    Series::styled(
                        format!("{label}, envelope (Tobak-Allen)"),
                        env,
                        SeriesStyle::Dashed,
                    )
                    .with_colour(colour),
                );
            }
            comparison.push(format!(
                "α0 = {:.0}°: amplitude {:.1}° at 50 km → {:.2}° at 6 km (analytic envelope \
                 {:.2}°), below 10° after {:.1} s (paper: within 60 s, ≤ 10° at deployment)",
                c.aoa0_deg,
                g("aoa_amplitude_start_deg"),
                g("aoa_amplitude_end_deg"),
                g("envelope_aoa_amplitude_end_deg"),
                g("settling_time_s"),
            ));
        } else {
            let lat = since_start(s, "lateral_g", 1.0);
            for (i, a) in lat.iter().enumerate() {
                table.push(&label, &[a.0, a.1, alt.get(i).map_or(f64::NAN, |p| p.1)]);
            }
            chart = chart.series(Series::line(label.clone(), lat).with_colour(colour));
            comparison.push(format!(
                "α0 = {:.0}°: largest |G_l| = {:.2} g; at the largest dynamic pressure ({:.1} kPa at \
                 {:.1} km) the amplitude is {:.1}° and G_l of that amplitude {:.2} g (paper: G_l > 5 g)",
                c.aoa0_deg,
                g("max_lateral_g"),
                g("max_dynamic_pressure_pa") / 1e3,
                g("altitude_max_dynamic_pressure_m") / 1e3,
                g("aoa_amplitude_at_max_q_deg"),
                g("lateral_g_at_max_q"),
            ));
        }
    }
    chart = if amplitude {
        chart
            .paper_labelled(
                PaperShape::Range(Span::X {
                    min: 0.0,
                    max: 60.0,
                }),
                "paper: stabilised within 60 s",
            )
            .paper_labelled(
                PaperShape::Line(vec![(0.0, 10.0), (end_t.max(60.0), 10.0)]),
                "paper: ≤ 10° at deployment",
            )
    } else {
        chart
            .paper_labelled(
                PaperShape::Line(vec![(0.0, 5.0), (end_t.max(1.0), 5.0)]),
                "paper: G_l > 5 g",
            )
            .paper_labelled(
                PaperShape::Line(vec![(0.0, -5.0), (end_t.max(1.0), -5.0)]),
                "paper: G_l > 5 g",
            )
    };
    Ok(PaperFigure {
        name: if amplitude { "fig8" } else { "fig9" },
        plot: Plot::Chart(chart),
        table,
        comparison,
    })
}

fn fig10() -> Result<PaperFigure, FigureError> {
    let d = data::fig10()?;
    let speed = since_start(&d, "velocity_m_s", 1.0);
    let alt = since_start(&d, "altitude_m", 1e-3);
    let mut table = Table::new(&["series", "t_s", "velocity_m_s", "altitude_km"]);
    for (i, p) in speed.iter().enumerate() {
        table.push("descent", &[p.0, p.1, alt.get(i).map_or(f64::NAN, |a| a.1)]);
    }
    let g = |k: &str| d.summary.get(k).unwrap_or(f64::NAN);
    let mut chart = Chart::new(
        "Fig 10: descent with drag and main parachutes from 6 km (TRAJDIN)",
        "time since 6 km (s)",
        "speed (m/s)",
    )
    .series(Series::line("platform speed", speed).with_colour(Colour::Green));
    let t_main = g("time_main_open_s");
    if t_main.is_finite() {
        chart = chart.vline(t_main, "main deploys (4.5 km)");
    }
    chart = chart
        .paper_labelled(
            PaperShape::Point { x: 27.0, y: 45.0 },
            "paper: 45 m/s after 27 s",
        )
        .paper_labelled(
            PaperShape::Range(Span::Y {
                min: 10.0,
                max: 12.0,
            }),
            "paper: 10-12 m/s under the main",
        );
    let t45 = data::time_to_fall_to(&d, "velocity_m_s", 45.0);
    let comparison = vec![format!(
        "speed {:.1} m/s when the main deploys at 4.5 km after {:.1} s (45 m/s first reached \
         after {:.1} s); splashdown at {:.2} m/s after {:.0} s (paper: 45 m/s after 27 s, then \
         10-12 m/s)",
        g("velocity_at_main_open_m_s"),
        t_main,
        t45,
        g("velocity_splashdown_m_s"),
        g("time_splashdown_s"),
    )];
    Ok(PaperFigure {
        name: "fig10",
        plot: Plot::Chart(chart),
        table,
        comparison,
    })
}

/// The comparison lines of `figures` as a Markdown list (for `docs/figures.md`).
pub fn comparison_markdown(figures: &[PaperFigure]) -> String {
    let mut s = String::new();
    for f in figures {
        let _ = writeln!(s, "{}:", f.name);
        for line in &f.comparison {
            let _ = writeln!(s, "- {line}");
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_csv_quotes_names_and_blanks_nan() {
        let mut t = Table::new(&["series", "x_mm", "y"]);
        t.push("a, b", &[1.0, f64::NAN]);
        assert_eq!(t.to_csv(), "series,x_mm,y\n\"a, b\",1.0,\n");
    }

    #[test]
    fn wraps_break_the_line() {
        let p = break_wraps(vec![(0.0, 170.0), (1.0, -175.0), (2.0, -160.0)]);
        assert_eq!(p.len(), 4);
        assert!(p[1].1.is_nan());
    }

    #[test]
    fn fig3_marks_the_paper_values_and_has_both_models() {
        let f = build("fig3").expect("fig3");
        let Plot::Chart(c) = &f.plot else {
            panic!("a chart")
        };
        assert_eq!(c.series.len(), 2);
        assert!(c.paper.iter().all(|p| p.label.starts_with("paper")));
        assert_eq!(f.table.rows.len(), 2 * 61);
        assert_eq!(f.comparison.len(), 2);
    }
}
