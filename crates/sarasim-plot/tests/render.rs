//! End-to-end rendering tests: what the SVG says, that PNGs decode at the requested size and
//! are not blank, and that degenerate inputs give errors or empty plots instead of panics.

use sarasim_plot::{
    Bins, Chart, Colour, Ellipse, Figure, PaperShape, PlotError, Series, SeriesStyle, Span,
    histogram, render_figure_png, render_figure_svg, render_png, render_svg, render_svg_sized,
    scatter_with_ellipse, write_png,
};

fn sine(n: usize, amplitude: f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let t = i as f64 * 0.01;
            (t, amplitude * (3.0 * t).sin())
        })
        .collect()
}

/// Number of `<polyline>` elements stroked with `hex` (e.g. "#0072B2").
fn polylines_with(svg: &str, hex: &str) -> usize {
    svg.lines()
        .filter(|l| l.starts_with("<polyline") && l.contains(&format!("stroke=\"{hex}\"")))
        .count()
}

/// Decodes a PNG into (width, height, RGB8 pixels).
fn decode(png_bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut reader = decoder.read_info().expect("valid PNG header");
    let mut buf = vec![0; reader.output_buffer_size().expect("buffer size")];
    let info = reader.next_frame(&mut buf).expect("valid PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn three_series() -> Chart {
    Chart::new("Pitch response", "time (s)", "pitch rate (deg/s)")
        .series(Series::line("ω measured", sine(300, 1.0)).with_colour(Colour::Blue))
        .series(Series::line("ω model", sine(300, 0.8)).with_colour(Colour::Vermillion))
        .series(Series::line("ω linear", sine(300, 0.5)).with_colour(Colour::Green))
}

#[test]
fn svg_names_title_axes_and_legend_entries() {
    let svg = render_svg(&three_series()).unwrap();
    assert!(svg.starts_with("<svg width=\"960\" height=\"600\""));
    for text in [
        "Pitch response",
        "time (s)",
        "pitch rate (deg/s)",
        "ω measured",
        "ω model",
        "ω linear",
    ] {
        assert!(svg.contains(text), "SVG lacks {text:?}");
    }
    assert!(svg.contains("font-family=\"DejaVu Sans, sans-serif\""));
}

#[test]
fn svg_draws_each_line_series_as_one_path_plus_its_legend_sample() {
    let svg = render_svg(&three_series()).unwrap();
    for hex in ["#0072B2", "#D55E00", "#009E73"] {
        assert_eq!(
            polylines_with(&svg, hex),
            2,
            "series {hex}: plot path + legend sample"
        );
    }
    // A gap (NaN) splits a series into two paths.
    let mut gappy = sine(100, 1.0);
    gappy[50].1 = f64::NAN;
    let chart =
        Chart::new("gap", "x", "y").series(Series::line("s", gappy).with_colour(Colour::Purple));
    assert_eq!(polylines_with(&render_svg(&chart).unwrap(), "#CC79A7"), 3);
    // An unnamed series has no legend sample.
    let chart = Chart::new("", "x", "y")
        .series(Series::line("", sine(50, 1.0)).with_colour(Colour::Orange));
    assert_eq!(polylines_with(&render_svg(&chart).unwrap(), "#E69F00"), 1);
}

#[test]
fn automatic_colours_follow_the_palette_order() {
    let chart = Chart::new("", "x", "y")
        .line("a", sine(20, 1.0))
        .line("b", sine(20, 2.0));
    let svg = render_svg(&chart).unwrap();
    assert_eq!(polylines_with(&svg, "#0072B2"), 2);
    assert_eq!(polylines_with(&svg, "#D55E00"), 2);
}

#[test]
fn log_axis_places_reference_lines_one_decade_apart() {
    let chart = Chart::new("Residual acceleration", "time (s)", "acceleration (g)")
        .line(
            "|a|",
            vec![
                (0.0, 3e-3),
                (50.0, 2e-5),
                (100.0, 4e-6),
                (120.0, -1.0),
                (130.0, 0.0),
            ],
        )
        .log_y()
        .y_range(1e-7, 1e-2)
        .hline(1e-4, "1e-4 g")
        .hline(1e-5, "1e-5 g");
    let svg = render_svg(&chart).unwrap();
    for text in ["1e-4 g", "1e-5 g", "10⁻⁷", "10⁻⁴", "10⁻²"] {
        assert!(svg.contains(text), "SVG lacks {text:?}");
    }
    // The plot frame: the closed five-point path stroked with the ink colour.
    let points_of = |line: &str| -> Vec<(f64, f64)> {
        let pts = line
            .split("points=\"")
            .nth(1)
            .and_then(|p| p.split('"').next())
            .unwrap_or("");
        pts.split_whitespace()
            .filter_map(|p| {
                let (x, y) = p.split_once(',')?;
                Some((x.parse().ok()?, y.parse().ok()?))
            })
            .collect()
    };
    let frame = svg
        .lines()
        .filter(|l| l.starts_with("<polyline") && l.contains("stroke=\"#222222\""))
        .map(points_of)
        .find(|p| p.len() == 5 && p[0] == p[4])
        .expect("frame");
    let top = frame.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let bottom = frame.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let height = bottom - top;
    // Dashes of the reference lines (grey) are horizontal: collect their distinct y values.
    let mut levels: Vec<f64> = svg
        .lines()
        .filter(|l| l.starts_with("<polyline") && l.contains("stroke=\"#555555\""))
        .filter_map(|l| {
            let pts = l.split("points=\"").nth(1)?.split('"').next()?;
            let ys: Vec<i64> = pts
                .split_whitespace()
                .filter_map(|p| p.split(',').nth(1)?.parse().ok())
                .collect();
            (ys.len() == 2 && ys[0] == ys[1]).then(|| ys[0] as f64)
        })
        .collect();
    levels.sort_by(f64::total_cmp);
    levels.dedup();
    assert_eq!(
        levels.len(),
        2,
        "two horizontal reference lines: {levels:?}"
    );
    // 1e-4 is 3 of the 5 decades above the bottom, 1e-5 is 2 (1 px rounding per position).
    let decade = height / 5.0;
    assert!(
        (bottom - levels[0] - 3.0 * decade).abs() <= 2.0,
        "{levels:?} {top} {height}"
    );
    assert!(
        (bottom - levels[1] - 2.0 * decade).abs() <= 2.0,
        "{levels:?} {top} {height}"
    );
}

#[test]
fn png_has_the_requested_size_and_is_not_blank() {
    let bytes = render_png(&three_series(), 640, 400).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&bytes[12..16], b"IHDR");
    assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), 640);
    assert_eq!(u32::from_be_bytes(bytes[20..24].try_into().unwrap()), 400);
    let (w, h, pixels) = decode(&bytes);
    assert_eq!((w, h), (640, 400));
    let ink = pixels
        .chunks_exact(3)
        .filter(|p| p != &[255, 255, 255])
        .count();
    let fraction = ink as f64 / f64::from(w * h);
    assert!(
        fraction > 0.03 && fraction < 0.6,
        "non-white fraction {fraction}"
    );
    // The blue series is there, anti-aliased: pixels of its exact colour along the middle of
    // the stroke and blends with the white background at its edges.
    let channel = |p: &[u8], c: usize| i32::from(p[c]);
    let exact = pixels
        .chunks_exact(3)
        .filter(|p| {
            channel(p, 0) <= 12
                && (channel(p, 1) - 0x72).abs() <= 12
                && (channel(p, 2) - 0xB2).abs() <= 12
        })
        .count();
    let blended = pixels
        .chunks_exact(3)
        .filter(|p| channel(p, 0) > 40 && channel(p, 2) - channel(p, 0) > 30)
        .count();
    assert!(
        exact > 100 && blended > 300,
        "blue pixels: {exact} exact, {blended} blended"
    );
}

#[test]
fn png_output_is_deterministic() {
    let chart = three_series();
    let mut first = Vec::new();
    write_png(&chart, 320, 200, &mut first).unwrap();
    assert_eq!(first, render_png(&chart, 320, 200).unwrap());
}

#[test]
fn degenerate_inputs_give_empty_plots_not_panics() {
    let nan = vec![
        (f64::NAN, 1.0),
        (1.0, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NAN),
    ];
    let cases = [
        Chart::default(),
        Chart::new("empty", "x", "y").line("none", vec![]),
        Chart::new("nan", "x", "y").line("nan", nan.clone()),
        Chart::new("flat", "x", "y").line("flat", vec![(1.0, 5.0), (2.0, 5.0), (3.0, 5.0)]),
        Chart::new("point", "x", "y").line("one", vec![(2.0, 2.0)]),
        Chart::new("same x", "x", "y").line("v", vec![(2.0, 1.0), (2.0, 3.0)]),
        Chart::new("log", "x", "y")
            .log_y()
            .line("neg", vec![(0.0, -1.0), (1.0, 0.0)]),
        Chart::new("loglog", "x", "y")
            .log_x()
            .log_y()
            .line("l", vec![(0.0, 1.0), (10.0, 100.0)]),
        Chart::new("huge", "x", "y").line("h", vec![(0.0, 1e300), (1.0, -1e300)]),
        Chart::new("tiny", "x", "y").line("t", vec![(0.0, 1e-300), (1.0, 2e-300)]),
        Chart::new("bars", "x", "y").series(Series::styled(
            "b",
            vec![(1.0, 3.0)],
            SeriesStyle::Bars,
        )),
        Chart::new("outside", "x", "y")
            .x_range(0.0, 1.0)
            .line("o", vec![(5.0, 5.0), (6.0, 6.0)]),
        Chart::new("overlays", "x", "y")
            .hline(f64::NAN, "nan")
            .vline(f64::INFINITY, "inf")
            .band(
                Span::X {
                    min: f64::NAN,
                    max: 1.0,
                },
                "band",
            )
            .paper(PaperShape::Line(vec![]))
            .paper(PaperShape::Point {
                x: f64::NAN,
                y: 0.0,
            }),
        Chart::new("log overlays", "x", "y")
            .log_y()
            .line("a", vec![(0.0, 1e-3), (1.0, 1e-5)])
            .hline(-1.0, "negative")
            .band(
                Span::Y {
                    min: 0.0,
                    max: 1e-4,
                },
                "from zero",
            ),
    ];
    for chart in &cases {
        let svg = render_svg(chart).unwrap_or_else(|e| panic!("{}: {e}", chart.title));
        assert!(
            svg.ends_with("</svg>\n") || svg.ends_with("</svg>"),
            "{}",
            chart.title
        );
        render_png(chart, 200, 120).unwrap_or_else(|e| panic!("{}: {e}", chart.title));
    }
    assert!(render_svg(&cases[2]).unwrap().contains("no data"));
    assert!(!render_svg(&cases[3]).unwrap().contains("no data"));
}

#[test]
fn invalid_requests_are_errors() {
    let chart = three_series();
    assert!(matches!(
        render_png(&chart, 0, 100),
        Err(PlotError::InvalidSize { .. })
    ));
    assert!(matches!(
        render_png(&chart, 100, 100_000),
        Err(PlotError::InvalidSize { .. })
    ));
    assert!(matches!(
        render_svg_sized(&chart, 5, 5),
        Err(PlotError::InvalidSize { .. })
    ));
    let reversed = three_series().x_range(2.0, 1.0);
    assert!(matches!(
        render_svg(&reversed),
        Err(PlotError::InvalidRange { axis: "x", .. })
    ));
    let log_from_zero = three_series().log_y().y_range(0.0, 1.0);
    assert!(matches!(
        render_svg(&log_from_zero),
        Err(PlotError::InvalidRange { axis: "y", .. })
    ));
    let empty = Figure::new("nothing", 2);
    assert!(matches!(
        render_figure_svg(&empty, 800, 600),
        Err(PlotError::EmptyFigure)
    ));
    assert!(matches!(
        render_figure_png(&empty, 800, 600),
        Err(PlotError::EmptyFigure)
    ));
}

#[test]
fn figure_holds_every_panel() {
    let figure = Figure::new("Mission overview", 2)
        .chart(Chart::new("Altitude", "time (s)", "altitude (km)").line("h", sine(50, 100.0)))
        .chart(Chart::new("Speed", "time (s)", "speed (m/s)").line("v", sine(50, 3.0)))
        .chart(Chart::new("Loads", "time (s)", "load factor (g)").line("n", sine(50, 9.0)));
    assert_eq!(figure.grid(), (2, 2));
    let svg = render_figure_svg(&figure, 1200, 800).unwrap();
    for title in [
        "Mission overview",
        "Altitude",
        "Speed",
        "Loads",
        "altitude (km)",
    ] {
        assert!(svg.contains(title), "figure lacks {title:?}");
    }
    let (w, h, pixels) = decode(&render_figure_png(&figure, 1200, 800).unwrap());
    assert_eq!((w, h), (1200, 800));
    // The empty fourth cell stays white: the lower part of the right half has no ink (the
    // title pushes the grid down, so stay clear of the upper panel's axis labels).
    let ink_in = |x0: u32, y0: u32| {
        (y0..y0 + 2 * h / 5)
            .flat_map(|y| (x0..x0 + w / 2).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let i = ((y * w + x) * 3) as usize;
                pixels[i..i + 3] != [255, 255, 255]
            })
            .count()
    };
    assert!(ink_in(0, 0) > 1000);
    assert_eq!(ink_in(w / 2, 3 * h / 5), 0);
}

#[test]
fn histogram_chart_draws_one_bar_per_nonempty_bin() {
    let values: Vec<f64> = (0..100).map(|i| f64::from(i % 10)).collect();
    let chart = histogram("Spread", "value (-)", &values, Bins::Count(5)).unwrap();
    let svg = render_svg(&chart).unwrap();
    let bars = svg
        .lines()
        .filter(|l| l.starts_with("<rect") && l.contains("fill=\"#0072B2\""))
        .count();
    assert_eq!(bars, 5);
    assert!(svg.contains("runs"));
}

#[test]
fn landing_scatter_draws_points_ellipse_and_legend() {
    let points: Vec<(f64, f64)> = (0..40)
        .map(|i| (f64::from(i).cos(), 0.5 * f64::from(i).sin()))
        .collect();
    let ellipse = Ellipse::from_covariance((0.0, 0.0), [[0.5, 0.0], [0.0, 0.125]], 3.0).unwrap();
    let chart = scatter_with_ellipse(
        "Landing",
        "east (km)",
        "north (km)",
        "runs",
        points,
        &ellipse,
        "3σ ellipse",
    );
    assert!(chart.equal_aspect);
    let svg = render_svg(&chart).unwrap();
    assert!(svg.contains("3σ ellipse") && svg.contains("runs"));
    assert_eq!(
        polylines_with(&svg, "#D55E00"),
        2,
        "ellipse path + legend sample"
    );
    assert!(svg.matches("<circle").count() >= 40);
}

/// SVG units per data unit along each axis, from the first and last numeric tick labels:
/// centred labels are the x axis's, right-aligned ones the y axis's.
fn units_per_value(svg: &str) -> (f64, f64) {
    let attr = |l: &str, name: &str| -> Option<f64> {
        let key = format!(" {name}=\"");
        let rest = &l[l.find(&key)? + key.len()..];
        rest[..rest.find('"')?].parse().ok()
    };
    let (mut x, mut y) = (Vec::new(), Vec::new());
    let lines: Vec<&str> = svg.lines().collect();
    for w in lines.windows(2).filter(|w| w[0].starts_with("<text")) {
        let Ok(v) = w[1].trim().replace('\u{2212}', "-").parse::<f64>() else {
            continue;
        };
        if w[0].contains("text-anchor=\"middle\"") {
            x.extend(attr(w[0], "x").map(|p| (v, p)));
        } else if w[0].contains("text-anchor=\"end\"") {
            y.extend(attr(w[0], "y").map(|p| (v, p)));
        }
    }
    let k = |t: &[(f64, f64)]| {
        assert!(t.len() >= 3, "ticks {t:?}");
        let ((v0, p0), (v1, p1)) = (t[0], t[t.len() - 1]);
        ((p1 - p0) / (v1 - v0)).abs()
    };
    (k(&x), k(&y))
}

#[test]
fn equal_aspect_gives_both_axes_the_same_scale_with_a_title() {
    // wide and tall data, with and without a title, tick labels of different widths
    for (title, pts) in [
        ("Rosette", vec![(-100.0, -20.0), (170.0, 30.0)]),
        ("Rosette", vec![(-1.0, -80.0), (2.0, 95.0)]),
        ("", vec![(0.0, -1234.5), (50.0, 10.0)]),
    ] {
        let chart = Chart::new(title, "α (deg)", "β (deg)")
            .line("path", pts.clone())
            .equal_aspect();
        let (kx, ky) = units_per_value(&render_svg(&chart).unwrap());
        assert!(
            (kx / ky - 1.0).abs() < 2e-3,
            "{title:?} {pts:?}: {kx} vs {ky} per unit"
        );
    }
}
