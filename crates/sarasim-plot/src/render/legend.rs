//! The legend: where it goes (the plot corner with the fewest data under it) and how each
//! entry's sample is drawn.

use plotters::chart::{SeriesAnno, SeriesLabelPosition};
use plotters::prelude::*;

use super::geometry::Prepared;
use super::{INK, Metrics, outline};
use crate::axis::{Axis, to_axis};
use crate::chart::{Chart, SeriesStyle};

/// The plot corner whose legend-sized box covers the fewest data (series vertices and points
/// sampled along their segments, the paper's marks, reference-line labels); ties go to
/// upper right, upper left, lower right, lower left in that order. `fraction` is the box
/// size as a fraction of the plot width and height.
pub(super) fn quietest_corner(
    chart: &Chart,
    series: &[Prepared],
    paper: &[Prepared],
    x: &Axis,
    y: &Axis,
    fraction: (f64, f64),
) -> SeriesLabelPosition {
    // Corner boxes in normalised plot coordinates (0..1 on both axes, y up).
    let (fw, fh) = fraction;
    let corners = [
        (
            SeriesLabelPosition::UpperRight,
            (1.0 - fw, 1.0),
            (1.0 - fh, 1.0),
        ),
        (SeriesLabelPosition::UpperLeft, (0.0, fw), (1.0 - fh, 1.0)),
        (SeriesLabelPosition::LowerRight, (1.0 - fw, 1.0), (0.0, fh)),
        (SeriesLabelPosition::LowerLeft, (0.0, fw), (0.0, fh)),
    ];
    let mut counts = [0usize; 4];
    let mut count = |px: f64, py: f64, weight: usize| {
        let (u, v) = ((px - x.lo) / x.span(), (py - y.lo) / y.span());
        for (i, (_, cu, cv)) in corners.iter().enumerate() {
            if u >= cu.0 && u <= cu.1 && v >= cv.0 && v <= cv.1 {
                counts[i] += weight;
            }
        }
    };
    for run in series.iter().chain(paper).flat_map(|p| &p.runs) {
        if let [only] = run.as_slice() {
            count(only.0, only.1, 1);
        }
        for pair in run.windows(2) {
            for k in 0..8 {
                let t = f64::from(k) / 8.0;
                let p = (
                    pair[0].0 + t * (pair[1].0 - pair[0].0),
                    pair[0].1 + t * (pair[1].1 - pair[0].1),
                );
                count(p.0, p.1, 1);
            }
        }
    }
    // Labels of reference lines sit at the right end (horizontal) or the top (vertical).
    let heavy = 1000;
    for h in &chart.hlines {
        if let Some(v) = to_axis(chart.y_scale, h.value) {
            count(x.hi - 0.02 * x.span(), v, heavy);
        }
    }
    for vline in &chart.vlines {
        if let Some(v) = to_axis(chart.x_scale, vline.value) {
            count(v, y.hi - 0.02 * y.span(), heavy);
        }
    }
    let best = (0..4).min_by_key(|&i| counts[i]).unwrap_or(0);
    corners[best].0.clone()
}

/// What a legend entry shows.
#[derive(Clone, Copy)]
pub(super) enum Sample {
    /// A data series of the given style and colour.
    Series(SeriesStyle, RGBColor),
    /// A shaded band.
    Band(RGBColor),
    /// A reported point (black diamond).
    PaperPoint,
    /// A reported line (black dotted).
    PaperLine,
    /// A reported range (grey box).
    PaperRange,
}

/// Attaches a legend entry to an (empty) series.
pub(super) fn legend_entry<'a, DB: DrawingBackend + 'a>(
    anno: &mut SeriesAnno<'a, DB>,
    sample: Sample,
    m: &Metrics,
    label: String,
) {
    let w = m.px(2.0);
    let len = m.pxi(26.0);
    let r = m.px(3.2);
    let half = m.pxi(7.0);
    let dash = m.pxi(7.0);
    let gap = m.pxi(5.0);
    let dot = m.pxi(3.0);
    let diamond = m.pxi(6.0);
    let thin_w = m.px(1.0);
    let anno = anno.label(label);
    match sample {
        Sample::Series(SeriesStyle::Line, colour) => {
            anno.legend(move |(x, y)| {
                PathElement::new([(x, y), (x + len, y)], colour.stroke_width(w))
            });
        }
        Sample::Series(SeriesStyle::Dashed, colour) => {
            anno.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new([(0, 0), (dash, 0)], colour.stroke_width(w))
                    + PathElement::new(
                        [(dash + gap, 0), (2 * dash + gap, 0)],
                        colour.stroke_width(w),
                    )
            });
        }
        Sample::Series(SeriesStyle::LineMarkers, colour) => {
            anno.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new([(0, 0), (len, 0)], colour.stroke_width(w))
                    + Circle::new((len / 2, 0), r, colour.filled())
            });
        }
        Sample::Series(SeriesStyle::Markers, colour) => {
            anno.legend(move |(x, y)| Circle::new((x + len / 2, y), r, colour.mix(0.8).filled()));
        }
        Sample::Series(SeriesStyle::Bars, colour) => {
            anno.legend(move |(x, y)| {
                Rectangle::new(
                    [
                        (x + len / 2 - half, y - half),
                        (x + len / 2 + half, y + half),
                    ],
                    colour.mix(0.85).filled(),
                )
            });
        }
        Sample::Band(colour) => {
            anno.legend(move |(x, y)| {
                Rectangle::new(
                    [(x, y - half), (x + len, y + half)],
                    colour.mix(0.3).filled(),
                )
            });
        }
        Sample::PaperRange => {
            anno.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + Rectangle::new([(0, -half), (len, half)], INK.mix(0.10).filled())
                    + outline((0, -half), (len, half), INK.mix(0.45).stroke_width(thin_w))
            });
        }
        Sample::PaperPoint => {
            anno.legend(move |(x, y)| {
                let cx = x + len / 2;
                Polygon::new(
                    vec![
                        (cx, y - diamond),
                        (cx + diamond, y),
                        (cx, y + diamond),
                        (cx - diamond, y),
                    ],
                    INK.filled(),
                )
            });
        }
        Sample::PaperLine => {
            anno.legend(move |(x, y)| {
                let seg = |k: i32| {
                    PathElement::new(
                        [(2 * k * dot, 0), ((2 * k + 1) * dot, 0)],
                        INK.stroke_width(w),
                    )
                };
                EmptyElement::at((x, y)) + seg(0) + seg(1) + seg(2) + seg(3)
            });
        }
    }
}
