//! # sarasim-plot
//!
//! Publication-quality charts for sarasim as SVG and PNG, with no system libraries: charts
//! are drawn as SVG by [plotters](https://docs.rs/plotters) (text measured with its ab_glyph
//! renderer and a bundled DejaVu Sans font), and a PNG is that SVG document rasterised by
//! [resvg](https://docs.rs/resvg) with the same bundled font, so the two formats show the same
//! picture and PNG pixels are the same on every machine. PNG encoding is the `png` crate's.
//!
//! The library is pure: it turns a [`Chart`] (or a multi-panel [`Figure`]) into bytes, a
//! string, or writes to an [`std::io::Write`]; it never chooses paths, prints or reads files.
//!
//! What a chart can hold: a title and axis labels (with units), linear or log10 axes,
//! line/dashed/marker/bar [`Series`] coloured from a fixed colour-blind-safe [`Colour`]
//! palette, labelled horizontal reference lines (`1e-4 g`) and vertical markers (phase
//! boundaries), shaded [`Band`]s, and reference values from the paper ([`PaperShape`]: a
//! point, an x or y range, or a line, labelled "paper"), plus a legend. Helpers build a
//! [`histogram`] of sampled outputs and a [`scatter_with_ellipse`] of landing points.
//!
//! Degenerate data never panic: non-finite points are skipped (a line breaks there), as are
//! non-positive values on a log axis; an empty chart is drawn as an empty frame marked
//! "no data"; all-equal values get a small window around the value; invalid sizes, axis
//! limits, bins or ellipses are [`PlotError`]s.
//!
//! ## Sizes
//! Charts are designed at 960 × 600; other sizes scale text and lines with
//! `√(width·height / (960·600))`, so `render_png(&chart, 1920, 1200)` looks like the SVG at
//! twice the pixel density. [`rasterise_svg`] turns any SVG document (e.g. one written by
//! [`render_svg`]) into a PNG at a chosen scale: `rasterise_svg(&render_svg(&chart)?, 2.0)`
//! is a 1920 × 1200 PNG of exactly the picture the 960 × 600 SVG shows. Rasterisation
//! anti-aliases (resvg), so no supersampled canvas is needed.
//!
//! ## Example
//! ```
//! use sarasim_plot::{Chart, PaperShape, Series, SeriesStyle, Colour, render_svg, render_png};
//!
//! let t: Vec<f64> = (0..=400).map(|i| i as f64 * 0.05).collect();
//! let aoa: Vec<(f64, f64)> = t.iter().map(|&t| (t, 20.0 * (-0.15 * t).exp() * (3.0 * t).cos())).collect();
//! let envelope: Vec<(f64, f64)> = t.iter().map(|&t| (t, 20.0 * (-0.15 * t).exp())).collect();
//!
//! let chart = Chart::new("Angle of attack", "time (s)", "angle of attack (deg)")
//!     .line("α", aoa)
//!     .series(Series::styled("envelope", envelope, SeriesStyle::Dashed).with_colour(Colour::Vermillion))
//!     .vline(12.0, "drogue opens")
//!     .paper(PaperShape::Point { x: 5.0, y: 9.4 });
//!
//! let svg = render_svg(&chart)?;
//! assert!(svg.contains("Angle of attack"));
//! let png = render_png(&chart, 480, 300)?;
//! assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
//! // The SVG document itself, rasterised at twice its size (1920 × 1200 pixels).
//! let png_of_svg = sarasim_plot::rasterise_svg(&svg, 2.0)?;
//! assert_eq!(&png_of_svg[16..24], &[0, 0, 7, 128, 0, 0, 4, 176]);
//!
//! // Residual acceleration on a log axis with the microgravity levels.
//! let g = Chart::new("Residual acceleration", "time (s)", "acceleration (g)")
//!     .line("|a|", vec![(0.0, 3e-3), (60.0, 2e-5), (120.0, 4e-6)])
//!     .log_y()
//!     .hline(1e-4, "1e-4 g")
//!     .hline(1e-5, "1e-5 g");
//! let mut file_like = Vec::new();
//! sarasim_plot::write_svg(&g, &mut file_like)?;
//! # Ok::<(), sarasim_plot::PlotError>(())
//! ```

mod axis;
mod chart;
mod ellipse;
mod figure;
mod font;
mod histogram;
mod palette;
mod raster;
mod render;

use std::io::Write;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

pub use chart::{
    Band, Chart, LegendPosition, PaperMark, PaperShape, RefLine, Scale, Series, SeriesStyle, Span,
};
pub use ellipse::{Ellipse, scatter_with_ellipse};
pub use figure::Figure;
pub use histogram::{Bins, Histogram, MAX_BINS, histogram};
pub use palette::Colour;
pub use raster::{MAX_SIDE, MIN_SIDE, rasterise_svg};

/// Size of the SVG written by [`render_svg`], pixels (width, height).
pub const DEFAULT_SIZE: (u32, u32) = (960, 600);

/// Everything that can go wrong when drawing.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// An image side is outside [`MIN_SIDE`]..=[`MAX_SIDE`].
    #[error(
        "image size {width}x{height} is invalid: each side must be {MIN_SIDE} to {MAX_SIDE} pixels"
    )]
    InvalidSize {
        /// Requested width, pixels.
        width: u32,
        /// Requested height, pixels.
        height: u32,
    },
    /// Fixed axis limits that cannot be drawn.
    #[error("invalid {axis} axis range ({min}, {max}): {reason}")]
    InvalidRange {
        /// "x" or "y".
        axis: &'static str,
        /// Requested minimum.
        min: f64,
        /// Requested maximum.
        max: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// A helper was given no usable data.
    #[error("no data: {0}")]
    NoData(String),
    /// Invalid histogram bins.
    #[error("invalid histogram bins: {0}")]
    InvalidBins(String),
    /// A rasterisation scale that is not a positive finite number.
    #[error("invalid rasterisation scale {0}: it must be a positive finite number")]
    InvalidScale(f64),
    /// An SVG document that could not be parsed for rasterisation.
    #[error("cannot read the SVG document: {0}")]
    Svg(String),
    /// Invalid ellipse parameters.
    #[error("invalid ellipse: {0}")]
    InvalidEllipse(String),
    /// A figure without panels.
    #[error("a figure needs at least one chart")]
    EmptyFigure,
    /// The drawing backend failed (plotters' own error, as text).
    #[error("drawing failed: {0}")]
    Backend(String),
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Png(String),
    /// Writing the output failed.
    #[error("writing the image failed: {0}")]
    Io(#[from] std::io::Error),
}

/// Renders a chart as an SVG document of [`DEFAULT_SIZE`].
pub fn render_svg(chart: &Chart) -> Result<String, PlotError> {
    render_svg_sized(chart, DEFAULT_SIZE.0, DEFAULT_SIZE.1)
}

/// Renders a chart as an SVG document of the given size (pixels).
pub fn render_svg_sized(chart: &Chart, width: u32, height: u32) -> Result<String, PlotError> {
    svg(width, height, |root, k| {
        render::draw_chart(root, chart, render::scale_for(width, height) * k)
    })
}

/// Renders a chart as a PNG image of `width` × `height` pixels: the chart laid out at that
/// size ([`render_svg_sized`]) and rasterised.
pub fn render_png(chart: &Chart, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    raster::rasterise_at(&render_svg_sized(chart, width, height)?, width, height)
}

/// Writes [`render_svg`]'s output to `out`.
pub fn write_svg(chart: &Chart, mut out: impl Write) -> Result<(), PlotError> {
    out.write_all(render_svg(chart)?.as_bytes())?;
    Ok(())
}

/// Writes [`render_png`]'s output to `out`.
pub fn write_png(
    chart: &Chart,
    width: u32,
    height: u32,
    mut out: impl Write,
) -> Result<(), PlotError> {
    out.write_all(&render_png(chart, width, height)?)?;
    Ok(())
}

/// Renders a multi-panel figure as an SVG document of the given size (pixels).
pub fn render_figure_svg(figure: &Figure, width: u32, height: u32) -> Result<String, PlotError> {
    svg(width, height, |root, k| {
        draw_figure(root, figure, width, height, k)
    })
}

/// Renders a multi-panel figure as a PNG image of the given size (pixels): the figure laid
/// out at that size ([`render_figure_svg`]) and rasterised.
pub fn render_figure_png(figure: &Figure, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    raster::rasterise_at(&render_figure_svg(figure, width, height)?, width, height)
}

/// Integer pixel coordinates are all plotters' SVG backend writes, so documents are drawn on
/// a canvas this many times larger and declared at the requested size (the `viewBox` keeps the
/// large canvas): coordinates are then exact to a quarter of a displayed pixel.
const SVG_OVERSAMPLE: u32 = 4;

/// Draws on an in-memory SVG document; `draw` receives the canvas and its oversampling.
fn svg<F>(width: u32, height: u32, draw: F) -> Result<String, PlotError>
where
    F: FnOnce(&DrawingArea<SVGBackend<'_>, Shift>, f64) -> Result<(), PlotError>,
{
    raster::check_size(width, height)?;
    font::ensure_registered()?;
    let k = SVG_OVERSAMPLE;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width * k, height * k)).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| PlotError::Backend(e.to_string()))?;
        draw(&root, f64::from(k))?;
        root.present()
            .map_err(|e| PlotError::Backend(e.to_string()))?;
    }
    let canvas = format!(r#"<svg width="{}" height="{}""#, width * k, height * k);
    let declared = format!(r#"<svg width="{width}" height="{height}""#);
    match out.strip_prefix(&canvas) {
        Some(rest) => Ok(format!("{declared}{rest}")),
        None => Err(PlotError::Backend(
            "unexpected SVG header from plotters".into(),
        )),
    }
}

/// Draws a figure's panels in their grid. `k` is the oversampling of the SVG canvas.
fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
    width: u32,
    height: u32,
    k: f64,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    if figure.charts.is_empty() {
        return Err(PlotError::EmptyFigure);
    }
    root.fill(&WHITE)
        .map_err(|e| PlotError::Backend(e.to_string()))?;
    let (rows, columns) = figure.grid();
    let overall = render::scale_for(width, height) / (rows.max(columns) as f64).sqrt();
    let area = if figure.title.is_empty() {
        root.clone()
    } else {
        let size = 22.0 * overall.max(0.7) * k;
        let title_height = (size * 1.8).round() as u32;
        let (top, rest) = root.split_vertically(title_height);
        let font = (font::FAMILY, size)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        let (w, _) = top.dim_in_pixel();
        top.draw(&Text::new(
            figure.title.clone(),
            ((w / 2) as i32, (title_height / 2) as i32),
            font,
        ))
        .map_err(|e| PlotError::Backend(e.to_string()))?;
        rest
    };
    for (panel, chart) in area
        .split_evenly((rows, columns))
        .iter()
        .zip(&figure.charts)
    {
        let (w, h) = panel.dim_in_pixel();
        let nominal = render::scale_for(w, h) / k;
        render::draw_chart(panel, chart, nominal.max(0.7) * k)?;
    }
    Ok(())
}
