//! The chart description: plain data that says *what* to draw, never *how* or *where*.
//!
//! A [`Chart`] is a title, two axis labels (with units), an axis scale per axis, one or more
//! [`Series`] and any number of overlays: horizontal reference lines ([`Chart::hline`]),
//! vertical markers ([`Chart::vline`]), shaded bands ([`Chart::band`]) and reference values
//! from the literature ([`Chart::paper`], labelled "paper" by default). Every field is public,
//! and the builder methods exist so a caller can describe a chart in a few lines.
//!
//! Values are in whatever units the axis labels say; the crate does no unit conversion.
//! Non-finite values are skipped when drawing, as are non-positive values on a log axis.

use crate::palette::Colour;

/// How an axis maps values to positions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    /// Linear axis.
    #[default]
    Linear,
    /// Base-10 logarithmic axis (e.g. residual acceleration from 1e-7 to 1e-2 g). Points with a
    /// non-positive value on this axis are skipped.
    Log10,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    /// A solid polyline through the points (gaps where a point is skipped).
    #[default]
    Line,
    /// A dashed polyline (envelopes, secondary quantities).
    Dashed,
    /// A filled circle at each point, no line (scatter plots).
    Markers,
    /// A solid polyline with a marker at each point.
    LineMarkers,
    /// Vertical bars from the bottom of the plot to each point, centred on the point's x, as
    /// wide as the smallest spacing between consecutive x values (histograms; see
    /// [`crate::Histogram`]).
    Bars,
}

/// One data series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry. An empty name keeps the series out of the legend (e.g. the lower half of
    /// an envelope whose upper half is already listed).
    pub name: String,
    /// The data, in axis units. Non-finite points are skipped (a line breaks there).
    pub points: Vec<(f64, f64)>,
    /// How to draw it.
    pub style: SeriesStyle,
    /// Colour; `None` takes the next colour of the palette in series order.
    pub colour: Option<Colour>,
}

impl Series {
    /// A solid line series with an automatic colour.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::styled(name, points, SeriesStyle::Line)
    }

    /// A series drawn with the given style and an automatic colour.
    pub fn styled(name: impl Into<String>, points: Vec<(f64, f64)>, style: SeriesStyle) -> Self {
        Self {
            name: name.into(),
            points,
            style,
            colour: None,
        }
    }

    /// A line series built from two columns (e.g. `t_s` and `altitude_m` of a history).
    /// Extra values of the longer column are ignored.
    pub fn from_columns(name: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        Self::line(name, x.iter().copied().zip(y.iter().copied()).collect())
    }

    /// The same series with a fixed colour.
    pub fn with_colour(mut self, colour: Colour) -> Self {
        self.colour = Some(colour);
        self
    }

    /// The same series with another style.
    pub fn with_style(mut self, style: SeriesStyle) -> Self {
        self.style = style;
        self
    }
}

/// A labelled straight line across the plot: horizontal (a reference level such as
/// "1e-4 g") or vertical (a phase boundary, "main opens").
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    /// Position on the axis the line is perpendicular to, in axis units.
    pub value: f64,
    /// Text written next to the line (may be empty).
    pub label: String,
}

/// Which axis a band or range spans.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Span {
    /// A range of x values, shaded over the whole height of the plot.
    X {
        /// Lower end of the range, x-axis units.
        min: f64,
        /// Upper end of the range, x-axis units.
        max: f64,
    },
    /// A range of y values, shaded over the whole width of the plot.
    Y {
        /// Lower end of the range, y-axis units.
        min: f64,
        /// Upper end of the range, y-axis units.
        max: f64,
    },
}

/// A shaded band with a legend entry (e.g. a microgravity window).
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// The range shaded.
    pub span: Span,
    /// Legend entry (empty: none).
    pub label: String,
    /// Colour; `None` uses the palette's grey.
    pub colour: Option<Colour>,
}

/// The shape of a reference value taken from a publication.
#[derive(Debug, Clone, PartialEq)]
pub enum PaperShape {
    /// A single reported value (x, y), drawn as a black diamond.
    Point {
        /// x value, axis units.
        x: f64,
        /// y value, axis units.
        y: f64,
    },
    /// A reported range, drawn as a hatched-grey band.
    Range(Span),
    /// A reported curve or digitised line, drawn black and dotted.
    Line(Vec<(f64, f64)>),
}

/// A value reported by a reference publication, drawn in black/grey so it stands apart from
/// the palette colours of computed series.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperMark {
    /// What was reported.
    pub shape: PaperShape,
    /// Legend entry; marks sharing a label share one legend entry. Default "paper".
    pub label: String,
}

/// Where the legend goes, inside the plot area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// The corner that hides the least data (the default).
    #[default]
    Auto,
    /// Upper right corner.
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Lower right corner.
    LowerRight,
    /// Lower left corner.
    LowerLeft,
    /// No legend.
    Hidden,
}

/// A complete description of one chart. Build it with [`Chart::new`] and the builder methods,
/// or fill the public fields directly.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chart {
    /// Title drawn above the plot (may be empty).
    pub title: String,
    /// x-axis label, with units, e.g. `"time (s)"`.
    pub x_label: String,
    /// y-axis label, with units, e.g. `"altitude (km)"`.
    pub y_label: String,
    /// x-axis scale.
    pub x_scale: Scale,
    /// y-axis scale.
    pub y_scale: Scale,
    /// Fixed x-axis limits `(min, max)`; `None` fits the data. Data outside is clipped.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y-axis limits `(min, max)`; `None` fits the data. Data outside is clipped.
    pub y_range: Option<(f64, f64)>,
    /// The data series, drawn in order (later on top).
    pub series: Vec<Series>,
    /// Horizontal reference lines with labels.
    pub hlines: Vec<RefLine>,
    /// Vertical markers with labels.
    pub vlines: Vec<RefLine>,
    /// Shaded bands (drawn beneath the series).
    pub bands: Vec<Band>,
    /// Reference values from a publication.
    pub paper: Vec<PaperMark>,
    /// Legend placement.
    pub legend: LegendPosition,
    /// Same number of pixels per unit on both axes (maps, landing scatters). The longer axis
    /// range is kept and the other widened. Only honoured when both axes are linear.
    pub equal_aspect: bool,
}

impl Chart {
    /// An empty chart with a title and axis labels; linear axes fitted to the data.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }

    /// Adds a series.
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Adds a solid line series.
    pub fn line(self, name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        self.series(Series::line(name, points))
    }

    /// Uses a base-10 logarithmic y axis.
    pub fn log_y(mut self) -> Self {
        self.y_scale = Scale::Log10;
        self
    }

    /// Uses a base-10 logarithmic x axis.
    pub fn log_x(mut self) -> Self {
        self.x_scale = Scale::Log10;
        self
    }

    /// Fixes the x-axis limits.
    pub fn x_range(mut self, min: f64, max: f64) -> Self {
        self.x_range = Some((min, max));
        self
    }

    /// Fixes the y-axis limits.
    pub fn y_range(mut self, min: f64, max: f64) -> Self {
        self.y_range = Some((min, max));
        self
    }

    /// Adds a horizontal reference line at `y` with a label (e.g. `1e-4`, `"1e-4 g"`).
    pub fn hline(mut self, y: f64, label: impl Into<String>) -> Self {
        self.hlines.push(RefLine {
            value: y,
            label: label.into(),
        });
        self
    }

    /// Adds a vertical marker at `x` with a label (e.g. a phase boundary).
    pub fn vline(mut self, x: f64, label: impl Into<String>) -> Self {
        self.vlines.push(RefLine {
            value: x,
            label: label.into(),
        });
        self
    }

    /// Adds a shaded band with a legend entry.
    pub fn band(mut self, span: Span, label: impl Into<String>) -> Self {
        self.bands.push(Band {
            span,
            label: label.into(),
            colour: None,
        });
        self
    }

    /// Adds a reference value labelled "paper".
    pub fn paper(self, shape: PaperShape) -> Self {
        self.paper_labelled(shape, "paper")
    }

    /// Adds a reference value with its own legend label (e.g. `"paper, Fig. 7"`).
    pub fn paper_labelled(mut self, shape: PaperShape, label: impl Into<String>) -> Self {
        self.paper.push(PaperMark {
            shape,
            label: label.into(),
        });
        self
    }

    /// Places (or hides) the legend.
    pub fn legend(mut self, position: LegendPosition) -> Self {
        self.legend = position;
        self
    }

    /// Requests equal pixels per unit on both axes.
    pub fn equal_aspect(mut self) -> Self {
        self.equal_aspect = true;
        self
    }
}
