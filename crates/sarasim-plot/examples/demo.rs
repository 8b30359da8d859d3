//! Renders sample charts (SVG + PNG) to a directory, by default `target/plot-demo`:
//! a damped pitch oscillation with its envelope, a residual acceleration on a log axis with
//! the microgravity levels, a Monte Carlo histogram, a landing scatter with its dispersion
//! ellipse, and a 2 × 2 overview figure of all four.
//!
//! `cargo run -p sarasim-plot --example demo [-- OUT_DIR]`

use std::f64::consts::TAU;
use std::fs;
use std::path::PathBuf;

use sarasim_plot::{
    Bins, Chart, Colour, Ellipse, Figure, PaperShape, Series, SeriesStyle, Span, histogram,
    render_figure_png, render_figure_svg, render_png, render_svg, scatter_with_ellipse,
};

/// Angle of attack of a damped oscillation: 25° initial amplitude, 1.6 s period, 6 s decay.
fn damped_oscillation() -> Chart {
    let t: Vec<f64> = (0..=3000).map(|i| f64::from(i) * 0.01).collect();
    let amplitude = |t: f64| 25.0 * (-t / 6.0).exp();
    let aoa: Vec<(f64, f64)> = t
        .iter()
        .map(|&t| (t, amplitude(t) * (TAU * t / 1.6).cos()))
        .collect();
    let upper: Vec<(f64, f64)> = t.iter().map(|&t| (t, amplitude(t))).collect();
    let lower: Vec<(f64, f64)> = t.iter().map(|&t| (t, -amplitude(t))).collect();
    Chart::new(
        "Stabilization: angle of attack",
        "time since entry (s)",
        "angle of attack α (deg)",
    )
    .series(Series::line("α", aoa).with_colour(Colour::Blue))
    .series(
        Series::styled("envelope 25° e^(−t/6 s)", upper, SeriesStyle::Dashed)
            .with_colour(Colour::Vermillion),
    )
    .series(Series::styled("", lower, SeriesStyle::Dashed).with_colour(Colour::Vermillion))
    .vline(4.0, "drogue opens")
    .vline(22.0, "main opens")
    .paper(PaperShape::Point { x: 8.0, y: 6.6 })
    .paper(PaperShape::Range(Span::Y {
        min: -2.0,
        max: 2.0,
    }))
}

/// Residual acceleration falling through the microgravity levels, with a noisy floor.
fn residual_acceleration() -> Chart {
    let points: Vec<(f64, f64)> = (0..=2400)
        .map(|i| {
            let t = f64::from(i) * 0.25;
            let decay = 5e-3 * (-t / 40.0).exp();
            let floor = 2e-6 * (1.0 + 0.5 * (0.7 * t).sin() * (0.13 * t).cos());
            let reentry = if t > 480.0 {
                1e-6 * ((t - 480.0) / 12.0).exp()
            } else {
                0.0
            };
            (t, (decay + floor + reentry).min(2e-2))
        })
        .collect();
    Chart::new(
        "Residual acceleration",
        "mission time (s)",
        "residual acceleration (g)",
    )
    .line("|a| / g₀", points)
    .log_y()
    .y_range(1e-7, 1e-2)
    .hline(1e-4, "1e-4 g")
    .hline(1e-5, "1e-5 g")
    .band(
        Span::X {
            min: 182.0,
            max: 505.0,
        },
        "below 1e-5 g",
    )
    .vline(30.0, "restrainer released")
    .paper(PaperShape::Line(vec![(180.0, 1.2e-6), (500.0, 1.2e-6)]))
}

/// Deterministic pseudo-normal samples (sum of 12 uniforms from a small LCG).
fn samples(n: usize, seed: u64) -> Vec<f64> {
    let mut state = seed;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| (0..12).map(|_| uniform()).sum::<f64>() - 6.0)
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("target/plot-demo"));
    fs::create_dir_all(&out)?;

    let g_m: Vec<f64> = samples(5000, 7)
        .into_iter()
        .map(|z| 1.0e-5 * (0.25 * z).exp())
        .collect();
    let hist = histogram(
        "Monte Carlo: peak residual acceleration",
        "G_m (g)",
        &g_m,
        Bins::Auto,
    )?;

    let east = samples(800, 11);
    let north = samples(800, 13);
    let (s, c) = 0.5f64.sin_cos();
    let landing: Vec<(f64, f64)> = east
        .iter()
        .zip(&north)
        .map(|(&e, &n)| {
            (
                20.0 + 6.0 * e * c - 2.5 * n * s,
                -5.0 + 6.0 * e * s + 2.5 * n * c,
            )
        })
        .collect();
    let ellipse = Ellipse::new((20.0, -5.0), 3.0 * 6.0, 3.0 * 2.5, 0.5)?;
    let scatter = scatter_with_ellipse(
        "Landing points",
        "downrange (km)",
        "crossrange (km)",
        "runs",
        landing,
        &ellipse,
        "3σ ellipse",
    );

    let charts = [
        ("damped", damped_oscillation()),
        ("residual", residual_acceleration()),
        ("histogram", hist),
        ("landing", scatter),
    ];
    for (name, chart) in &charts {
        fs::write(out.join(format!("{name}.svg")), render_svg(chart)?)?;
        fs::write(
            out.join(format!("{name}.png")),
            render_png(chart, 1440, 900)?,
        )?;
    }
    let figure = charts
        .iter()
        .fold(Figure::new("Mission overview", 2), |f, (_, c)| {
            f.chart(c.clone())
        });
    fs::write(
        out.join("overview.svg"),
        render_figure_svg(&figure, 1920, 1200)?,
    )?;
    fs::write(
        out.join("overview.png"),
        render_figure_png(&figure, 1920, 1200)?,
    )?;
    println!("wrote {}", out.display());
    Ok(())
}
