//! Drawing a [`Chart`] onto a plotters backend (the SVG one; PNGs are that SVG rasterised).
//!
//! All sizes below are in *nominal pixels* of a 960 × 600 chart and are multiplied by a
//! `scale` so a bigger image (or the oversampled SVG canvas) keeps the same proportions.
//! Data are mapped to axis space first (log10 on log axes, see [`crate::axis`]), split into
//! runs at skipped points, clipped to the plot rectangle (Liang–Barsky) and thinned to one
//! vertex per quarter pixel, so plotters only ever sees finite, in-range coordinates.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::PlotError;
use crate::axis::{Axis, Extent, to_axis};
use crate::chart::{Chart, LegendPosition, PaperShape, Scale, SeriesStyle, Span};
use crate::font::FAMILY;
use crate::palette::Colour;

mod geometry;
mod legend;

use geometry::{Prepared, clip_polyline, prepare, thin};
use legend::{Sample, legend_entry, quietest_corner};

/// Width and height of the chart the nominal sizes are designed for.
pub(crate) const NOMINAL: (f64, f64) = (960.0, 600.0);

/// The scale factor that keeps a `width` × `height` image in the nominal proportions.
pub(crate) fn scale_for(width: u32, height: u32) -> f64 {
    (f64::from(width) * f64::from(height) / (NOMINAL.0 * NOMINAL.1)).sqrt()
}

/// A fitted [`Axis`] as a plotters coordinate: linear in axis space, our own ticks and labels.
struct AxisCoord(Axis);

impl Ranged for AxisCoord {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let t = (value - self.0.lo) / self.0.span();
        let pixel = f64::from(limit.0) + t * f64::from(limit.1 - limit.0);
        // Values are clipped to the axis before drawing; the clamp only guards the cast.
        pixel.round().clamp(-1e6, 1e6) as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.0.minor.clone()
        } else {
            self.0.major.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.0.lo..self.0.hi
    }
}

impl ValueFormatter<f64> for AxisCoord {
    fn format_ext(&self, value: &f64) -> String {
        self.0.label(*value)
    }
}

/// Colour of text, axes and the paper's marks.
const INK: RGBColor = RGBColor(0x22, 0x22, 0x22);
/// Colour of reference lines and their labels.
const REF_INK: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// Major grid lines.
const GRID: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);
/// Minor grid lines.
const GRID_MINOR: RGBColor = RGBColor(0xF0, 0xF0, 0xF0);

fn rgb(colour: Colour) -> RGBColor {
    let (r, g, b) = colour.rgb();
    RGBColor(r, g, b)
}

fn backend_error<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> PlotError {
    PlotError::Backend(e.to_string())
}

/// Pixel sizes of one chart at a given scale.
struct Metrics {
    s: f64,
}

impl Metrics {
    fn px(&self, nominal: f64) -> u32 {
        (nominal * self.s).round().max(1.0) as u32
    }
    fn pxi(&self, nominal: f64) -> i32 {
        (nominal * self.s).round() as i32
    }
    fn font(&self, nominal: f64) -> TextStyle<'static> {
        (FAMILY, nominal * self.s).into_font().color(&INK)
    }
}

/// Draws `chart` filling `area`, with sizes multiplied by `scale`.
pub(crate) fn draw_chart<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, Shift>,
    chart: &Chart,
    scale: f64,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let m = Metrics { s: scale };
    let (xs, ys) = (chart.x_scale, chart.y_scale);

    // Data and overlays in axis space, and their extent.
    let mut extent = (Extent::empty(), Extent::empty());
    let series: Vec<Prepared> = chart
        .series
        .iter()
        .map(|s| prepare(&s.points, xs, ys, &mut extent))
        .collect();
    let has_data = series.iter().any(|p| !p.runs.is_empty());
    let mut overlay_extent = extent;
    for h in &chart.hlines {
        if let Some(v) = to_axis(ys, h.value) {
            overlay_extent.1.add(v);
        }
    }
    for v in &chart.vlines {
        if let Some(v) = to_axis(xs, v.value) {
            overlay_extent.0.add(v);
        }
    }
    let spans = chart
        .bands
        .iter()
        .map(|b| b.span)
        .chain(chart.paper.iter().filter_map(|p| match p.shape {
            PaperShape::Range(span) => Some(span),
            _ => None,
        }));
    for span in spans {
        match span {
            Span::X { min, max } => {
                for v in [min, max].into_iter().filter_map(|v| to_axis(xs, v)) {
                    overlay_extent.0.add(v);
                }
            }
            Span::Y { min, max } => {
                for v in [min, max].into_iter().filter_map(|v| to_axis(ys, v)) {
                    overlay_extent.1.add(v);
                }
            }
        }
    }
    let paper_runs: Vec<Prepared> = chart
        .paper
        .iter()
        .map(|p| match &p.shape {
            PaperShape::Point { x, y } => prepare(&[(*x, *y)], xs, ys, &mut overlay_extent),
            PaperShape::Line(points) => prepare(points, xs, ys, &mut overlay_extent),
            PaperShape::Range(_) => Prepared { runs: Vec::new() },
        })
        .collect();
    // A chart whose only data are bars grows from zero.
    let bars_only = chart.series.iter().all(|s| s.style == SeriesStyle::Bars) && has_data;
    if bars_only && ys == Scale::Linear {
        overlay_extent.1.add(0.0);
    }

    let (width, height) = area.dim_in_pixel();
    let markers = chart.series.iter().any(|s| {
        matches!(
            s.style,
            SeriesStyle::Markers | SeriesStyle::LineMarkers | SeriesStyle::Bars
        )
    });
    let x_target = ((f64::from(width) / m.s) / 110.0).round().clamp(3.0, 10.0) as usize;
    let y_target = ((f64::from(height) / m.s) / 70.0).round().clamp(3.0, 10.0) as usize;
    let mut x_axis = Axis::fit("x", xs, overlay_extent.0, chart.x_range, markers, x_target)?;
    let mut y_axis = Axis::fit("y", ys, overlay_extent.1, chart.y_range, true, y_target)?;

    // Layout: label areas sized from the text they hold.
    let tick_font = m.font(13.0);
    let desc_font = m.font(15.0);
    let title_font = m.font(19.0);
    let text_width = |text: &str, font: &TextStyle| -> u32 {
        area.estimate_text_size(text, font)
            .map(|(w, _)| w)
            .unwrap_or(0)
    };
    let tick_gap = m.px(5.0);
    let y_tick_width = |axis: &Axis| {
        axis.major
            .iter()
            .map(|&v| text_width(&axis.label(v), &tick_font))
            .max()
            .unwrap_or(0)
    };
    let desc_height = m.px(15.0 * 1.2);
    let y_area = |axis: &Axis| {
        y_tick_width(axis)
            + 2 * tick_gap
            + if chart.y_label.is_empty() {
                0
            } else {
                desc_height + m.px(8.0)
            }
    };
    let x_area = m.px(13.0 * 1.2)
        + 2 * tick_gap
        + if chart.x_label.is_empty() {
            0
        } else {
            desc_height + m.px(6.0)
        };
    let margin = m.px(14.0);
    let right_margin = m.px(24.0);

    if chart.equal_aspect && xs == Scale::Linear && ys == Scale::Linear {
        // The plot area plotters lays out: the margins, the caption (its text height and
        // min(height/2, 5) px of padding above and below it), the label areas; the y one
        // sized for the widened axis's tick labels, so widen until that width settles.
        let caption = if chart.title.is_empty() {
            0
        } else {
            let h = area
                .estimate_text_size(&chart.title, &title_font)
                .map_or(0, |(_, h)| h);
            h + 2 * (h / 2).min(5)
        };
        let plot_h = f64::from(height.saturating_sub(x_area + caption + 2 * margin).max(1));
        let widen = |axis: &Axis, per_px: f64, pixels: f64, target| {
            let centre = 0.5 * (axis.lo + axis.hi);
            let half = 0.5 * per_px * pixels;
            Axis::with_limits(axis.scale, centre - half, centre + half, target)
        };
        let (x_fit, y_fit) = (x_axis.clone(), y_axis.clone());
        let mut label_w = y_area(&y_fit);
        for _ in 0..4 {
            let plot_w = f64::from(width.saturating_sub(label_w + margin + right_margin).max(1));
            let per_px = (x_fit.span() / plot_w).max(y_fit.span() / plot_h);
            x_axis = widen(&x_fit, per_px, plot_w, x_target);
            y_axis = widen(&y_fit, per_px, plot_h, y_target);
            let settled = y_area(&y_axis);
            if settled == label_w {
                break;
            }
            label_w = settled;
        }
    }

    let mut builder = ChartBuilder::on(area);
    builder
        .margin_top(margin)
        .margin_bottom(margin)
        .margin_left(margin)
        .margin_right(right_margin)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area(&y_axis));
    if !chart.title.is_empty() {
        builder.caption(&chart.title, title_font.clone());
    }
    let mut ctx = builder
        .build_cartesian_2d(AxisCoord(x_axis.clone()), AxisCoord(y_axis.clone()))
        .map_err(backend_error)?;

    ctx.configure_mesh()
        .bold_line_style(GRID.stroke_width(m.px(1.0)))
        .light_line_style(GRID_MINOR.stroke_width(m.px(1.0)))
        .axis_style(INK.stroke_width(m.px(1.2)))
        .set_all_tick_mark_size(m.px(5.0))
        .label_style(tick_font.clone())
        .axis_desc_style(desc_font.clone())
        .x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .draw()
        .map_err(backend_error)?;

    let xr = (x_axis.lo, x_axis.hi);
    let yr = (y_axis.lo, y_axis.hi);
    let (plot_w, plot_h) = ctx.plotting_area().dim_in_pixel();
    let quarter_px = (
        0.25 * x_axis.span() / f64::from(plot_w.max(1)),
        0.25 * y_axis.span() / f64::from(plot_h.max(1)),
    );
    // Legend entries, registered after drawing so they are listed series first, then bands,
    // then the paper's marks; one entry per distinct label.
    let mut legend: Vec<(String, Sample)> = Vec::new();
    let mut add_legend = |label: &str, sample: Sample| {
        if !label.is_empty() && !legend.iter().any(|(l, _)| l == label) {
            legend.push((label.to_string(), sample));
        }
    };

    // Bands beneath everything else.
    for band in &chart.bands {
        let colour = rgb(band.colour.unwrap_or(Colour::Grey));
        if let Some(rect) = span_rect(band.span, xs, ys, xr, yr) {
            ctx.draw_series(std::iter::once(Rectangle::new(
                [rect.0, rect.1],
                colour.mix(0.16).filled(),
            )))
            .map_err(backend_error)?;
        }
    }
    for mark in &chart.paper {
        if let PaperShape::Range(span) = mark.shape {
            if let Some(rect) = span_rect(span, xs, ys, xr, yr) {
                ctx.draw_series(std::iter::once(Rectangle::new(
                    [rect.0, rect.1],
                    INK.mix(0.10).filled(),
                )))
                .map_err(backend_error)?;
                ctx.draw_series(std::iter::once(outline(
                    rect.0,
                    rect.1,
                    INK.mix(0.45).stroke_width(m.px(1.0)),
                )))
                .map_err(backend_error)?;
            }
        }
    }

    // Reference lines, their labels on a translucent white box so curves do not hide them.
    let ref_font = m.font(12.0).color(&REF_INK);
    let label_box = |text: &str| -> (i32, i32) {
        let (w, h) = area.estimate_text_size(text, &ref_font).unwrap_or((0, 0));
        (w as i32, h as i32)
    };
    let pad = m.pxi(2.0);
    for h in &chart.hlines {
        let Some(v) = to_axis(ys, h.value) else {
            continue;
        };
        if v < yr.0 || v > yr.1 {
            continue;
        }
        ctx.draw_series(DashedLineSeries::new(
            [(xr.0, v), (xr.1, v)],
            m.pxi(6.0),
            m.pxi(4.0),
            REF_INK.stroke_width(m.px(1.3)),
        ))
        .map_err(backend_error)?;
        if !h.label.is_empty() {
            let (w, th) = label_box(&h.label);
            // Right-aligned, just above the line.
            let (x1, y1) = (-m.pxi(6.0), -m.pxi(4.0));
            let font = ref_font.clone().pos(Pos::new(HPos::Right, VPos::Bottom));
            ctx.draw_series(std::iter::once(
                EmptyElement::at((xr.1, v))
                    + Rectangle::new(
                        [(x1 - w - pad, y1 - th - pad), (x1 + pad, y1 + pad)],
                        WHITE.mix(0.8).filled(),
                    )
                    + Text::new(h.label.clone(), (x1, y1), font),
            ))
            .map_err(backend_error)?;
        }
    }
    for vline in &chart.vlines {
        let Some(v) = to_axis(xs, vline.value) else {
            continue;
        };
        if v < xr.0 || v > xr.1 {
            continue;
        }
        ctx.draw_series(DashedLineSeries::new(
            [(v, yr.0), (v, yr.1)],
            m.pxi(3.0),
            m.pxi(3.0),
            REF_INK.stroke_width(m.px(1.1)),
        ))
        .map_err(backend_error)?;
        if !vline.label.is_empty() {
            let (w, th) = label_box(&vline.label);
            // Rotated to read upwards, right of the line, its end near the top.
            let (x0, y0) = (m.pxi(3.0), m.pxi(6.0));
            let font = ref_font
                .clone()
                .transform(FontTransform::Rotate270)
                .pos(Pos::new(HPos::Right, VPos::Top));
            ctx.draw_series(std::iter::once(
                EmptyElement::at((v, yr.1))
                    + Rectangle::new(
                        [(x0 - pad, y0 - pad), (x0 + th + pad, y0 + w + pad)],
                        WHITE.mix(0.8).filled(),
                    )
                    + Text::new(vline.label.clone(), (x0, y0), font),
            ))
            .map_err(backend_error)?;
        }
    }

    // Series.
    let mut auto_colour = 0;
    let line_w = m.px(2.0);
    let radius = m.px(3.2);
    for (spec, prepared) in chart.series.iter().zip(&series) {
        let colour = rgb(spec.colour.unwrap_or_else(|| {
            auto_colour += 1;
            Colour::nth(auto_colour - 1)
        }));
        if matches!(
            spec.style,
            SeriesStyle::Line | SeriesStyle::Dashed | SeriesStyle::LineMarkers
        ) {
            for run in &prepared.runs {
                for piece in clip_polyline(run, xr, yr) {
                    let piece = thin(piece, quarter_px);
                    let style = colour.stroke_width(line_w);
                    if spec.style == SeriesStyle::Dashed {
                        ctx.draw_series(DashedLineSeries::new(piece, m.pxi(7.0), m.pxi(5.0), style))
                    } else {
                        ctx.draw_series(LineSeries::new(piece, style))
                    }
                    .map_err(backend_error)?;
                }
            }
        }
        match spec.style {
            SeriesStyle::LineMarkers | SeriesStyle::Markers => {
                let fill = if spec.style == SeriesStyle::Markers {
                    colour.mix(0.8).filled()
                } else {
                    colour.filled()
                };
                ctx.draw_series(
                    inside(&prepared.runs, xr, yr).map(|p| Circle::new(p, radius, fill)),
                )
                .map_err(backend_error)?;
            }
            SeriesStyle::Bars => {
                let bars = bar_rects(&prepared.runs, xr, yr);
                let edge = WHITE.stroke_width(m.px(1.0));
                ctx.draw_series(
                    bars.iter()
                        .map(|&(a, b)| Rectangle::new([a, b], colour.mix(0.85).filled())),
                )
                .map_err(backend_error)?;
                ctx.draw_series(bars.iter().map(|&(a, b)| outline(a, b, edge)))
                    .map_err(backend_error)?;
            }
            SeriesStyle::Line | SeriesStyle::Dashed => {}
        }
        add_legend(&spec.name, Sample::Series(spec.style, colour));
    }
    for band in &chart.bands {
        add_legend(
            &band.label,
            Sample::Band(rgb(band.colour.unwrap_or(Colour::Grey))),
        );
    }

    // The paper's points and lines on top.
    let size = m.pxi(6.0);
    for (mark, prepared) in chart.paper.iter().zip(&paper_runs) {
        match mark.shape {
            PaperShape::Point { .. } => {
                ctx.draw_series(inside(&prepared.runs, xr, yr).map(|p| {
                    EmptyElement::at(p)
                        + Polygon::new(
                            vec![(0, -size), (size, 0), (0, size), (-size, 0)],
                            INK.filled(),
                        )
                }))
                .map_err(backend_error)?;
                add_legend(&mark.label, Sample::PaperPoint);
            }
            PaperShape::Line(_) => {
                for run in &prepared.runs {
                    for piece in clip_polyline(run, xr, yr) {
                        ctx.draw_series(DashedLineSeries::new(
                            thin(piece, quarter_px),
                            m.pxi(3.0),
                            m.pxi(3.0),
                            INK.stroke_width(line_w),
                        ))
                        .map_err(backend_error)?;
                    }
                }
                add_legend(&mark.label, Sample::PaperLine);
            }
            PaperShape::Range(_) => add_legend(&mark.label, Sample::PaperRange),
        }
    }

    // Frame around the plot.
    ctx.draw_series(std::iter::once(outline(
        (xr.0, yr.0),
        (xr.1, yr.1),
        INK.stroke_width(m.px(1.2)),
    )))
    .map_err(backend_error)?;

    // Common power of ten of linear tick labels, at the end of its axis.
    let power_font = m.font(12.0);
    if let Some(text) = x_axis.multiplier() {
        let font = power_font.clone().pos(Pos::new(HPos::Right, VPos::Top));
        ctx.draw_series(std::iter::once(
            EmptyElement::at((xr.1, yr.0))
                + Text::new(text, (0, m.pxi(13.0 * 1.2) + 2 * tick_gap as i32), font),
        ))
        .map_err(backend_error)?;
    }
    if let Some(text) = y_axis.multiplier() {
        let font = power_font.clone().pos(Pos::new(HPos::Left, VPos::Bottom));
        ctx.draw_series(std::iter::once(
            EmptyElement::at((xr.0, yr.1)) + Text::new(text, (0, -m.pxi(4.0)), font),
        ))
        .map_err(backend_error)?;
    }

    if !has_data && chart.paper.is_empty() && chart.bands.is_empty() {
        let font = m
            .font(16.0)
            .color(&REF_INK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        ctx.draw_series(std::iter::once(Text::new(
            "no data",
            (0.5 * (xr.0 + xr.1), 0.5 * (yr.0 + yr.1)),
            font,
        )))
        .map_err(backend_error)?;
    }

    let position = match chart.legend {
        LegendPosition::Auto if !legend.is_empty() => {
            // Legend box size (pixels), as plotters lays it out: rows of text plus margins.
            let label_font = m.font(13.0);
            let text_w = legend
                .iter()
                .map(|(l, _)| text_width(l, &label_font))
                .max()
                .unwrap_or(0);
            let box_w = f64::from(text_w) + 54.0 * m.s;
            let box_h = legend.len() as f64 * 20.0 * m.s + 14.0 * m.s;
            let fraction = (
                (box_w / f64::from(plot_w.max(1))).min(1.0),
                (box_h / f64::from(plot_h.max(1))).min(1.0),
            );
            Some(quietest_corner(
                chart,
                &series,
                &paper_runs,
                &x_axis,
                &y_axis,
                fraction,
            ))
        }
        LegendPosition::Auto => None,
        LegendPosition::UpperRight => Some(SeriesLabelPosition::UpperRight),
        LegendPosition::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
        LegendPosition::LowerRight => Some(SeriesLabelPosition::LowerRight),
        LegendPosition::LowerLeft => Some(SeriesLabelPosition::LowerLeft),
        LegendPosition::Hidden => None,
    };
    if let (Some(position), false) = (position, legend.is_empty()) {
        for (label, sample) in legend {
            let anno = ctx
                .draw_series(std::iter::empty::<Circle<(f64, f64), u32>>())
                .map_err(backend_error)?;
            legend_entry(anno, sample, &m, label);
        }
        ctx.configure_series_labels()
            .position(position)
            .margin(m.px(10.0))
            .legend_area_size(m.px(34.0))
            .label_font(m.font(13.0))
            .background_style(WHITE.mix(0.88))
            .border_style(RGBColor(0xBB, 0xBB, 0xBB).stroke_width(m.px(1.0)))
            .draw()
            .map_err(backend_error)?;
    }
    Ok(())
}

/// The outline of the rectangle with corners `a` and `b` as a closed path (plotters' SVG
/// backend ignores the stroke width of rectangles, not of paths).
fn outline<T: Copy>(a: (T, T), b: (T, T), style: ShapeStyle) -> PathElement<(T, T)> {
    PathElement::new(vec![a, (b.0, a.1), b, (a.0, b.1), a], style)
}

/// Points of the runs inside the plot rectangle.
fn inside<'a>(
    runs: &'a [Vec<(f64, f64)>],
    x: (f64, f64),
    y: (f64, f64),
) -> impl Iterator<Item = (f64, f64)> + 'a {
    runs.iter()
        .flatten()
        .copied()
        .filter(move |p| p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1)
}

/// Bars centred on each point, as wide as the smallest x spacing, from the plot bottom (or
/// zero when it is in range) up to the point, clipped to the plot rectangle.
fn bar_rects(
    runs: &[Vec<(f64, f64)>],
    x: (f64, f64),
    y: (f64, f64),
) -> Vec<((f64, f64), (f64, f64))> {
    let mut points: Vec<(f64, f64)> = runs.iter().flatten().copied().collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let spacing = points
        .windows(2)
        .map(|w| w[1].0 - w[0].0)
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    let half = if spacing.is_finite() {
        0.5 * spacing
    } else {
        0.05 * (x.1 - x.0)
    };
    let base = if y.0 <= 0.0 && y.1 >= 0.0 { 0.0 } else { y.0 };
    points
        .iter()
        .filter_map(|&(cx, h)| {
            let (x0, x1) = ((cx - half).max(x.0), (cx + half).min(x.1));
            let (y0, y1) = (base.min(h).max(y.0), base.max(h).min(y.1));
            (x0 < x1 && y0 < y1).then_some(((x0, y0), (x1, y1)))
        })
        .collect()
}

/// The rectangle (axis space) a span covers, clipped to the plot; `None` if outside.
fn span_rect(
    span: Span,
    xs: Scale,
    ys: Scale,
    x: (f64, f64),
    y: (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let clamp = |scale: Scale, a: f64, b: f64, r: (f64, f64)| -> Option<(f64, f64)> {
        // On a log axis a non-positive lower end means "from the bottom".
        let lo = to_axis(scale, a.min(b)).unwrap_or(r.0).max(r.0);
        let hi = to_axis(scale, a.max(b))?.min(r.1);
        (lo < hi).then_some((lo, hi))
    };
    match span {
        Span::X { min, max } => {
            let (lo, hi) = clamp(xs, min, max, x)?;
            Some(((lo, y.0), (hi, y.1)))
        }
        Span::Y { min, max } => {
            let (lo, hi) = clamp(ys, min, max, y)?;
            Some(((x.0, lo), (x.1, hi)))
        }
    }
}

#[cfg(test)]
mod tests;
