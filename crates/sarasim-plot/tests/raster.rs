//! The PNG against the SVG it is rasterised from, on data that can break a bitmap path: a
//! one-sample spike, a series that leaves the axis range, a series entirely outside it. The
//! SVG's own geometry (its polylines and the plot frame, parsed from the document) is the
//! reference: every pixel of a series' colour must lie on that series' SVG path, the spike
//! must be drawn, and nothing may be drawn outside the plot frame.

use sarasim_plot::{
    Chart, Colour, LegendPosition, Series, rasterise_svg, render_png, render_svg, render_svg_sized,
};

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

/// The value of attribute `name` in one SVG element's text.
fn attr<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = element.find(&key)? + key.len();
    let len = element[start..].find('"')?;
    Some(&element[start..start + len])
}

/// A `<polyline>` of the SVG: stroke colour, stroke width and vertices (document units).
struct Polyline {
    stroke: String,
    width: f64,
    points: Vec<(f64, f64)>,
}

/// The polylines of an SVG written by the crate (one element per line) and the document's
/// width in its own units (the viewBox).
fn polylines(svg: &str) -> (f64, Vec<Polyline>) {
    let view_box = attr(svg, "viewBox").expect("viewBox");
    let view_width: f64 = view_box.split_whitespace().nth(2).unwrap().parse().unwrap();
    let lines = svg
        .lines()
        .filter(|l| l.starts_with("<polyline"))
        .map(|l| Polyline {
            stroke: attr(l, "stroke").unwrap_or("").to_owned(),
            width: attr(l, "stroke-width").map_or(1.0, |w| w.parse().unwrap()),
            points: attr(l, "points")
                .unwrap_or("")
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect(),
        })
        .collect();
    (view_width, lines)
}

/// The plot frame (the closed five-vertex ink polyline) as (left, top, right, bottom).
fn frame(lines: &[Polyline]) -> (f64, f64, f64, f64) {
    let f = lines
        .iter()
        .find(|l| l.stroke == "#222222" && l.points.len() == 5 && l.points[0] == l.points[4])
        .expect("the plot frame");
    let xs = f.points.iter().map(|p| p.0);
    let ys = f.points.iter().map(|p| p.1);
    (
        xs.clone().fold(f64::INFINITY, f64::min),
        ys.clone().fold(f64::INFINITY, f64::min),
        xs.fold(f64::NEG_INFINITY, f64::max),
        ys.fold(f64::NEG_INFINITY, f64::max),
    )
}

/// Distance from `p` to the segment a–b.
fn distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (qx, qy) = (a.0 + t * dx, a.1 + t * dy);
    ((p.0 - qx).powi(2) + (p.1 - qy).powi(2)).sqrt()
}

/// Pixel centres (PNG pixels) whose colour `is_colour` accepts.
fn pixels_where(
    (w, _h, px): &(u32, u32, Vec<u8>),
    is_colour: impl Fn(i32, i32, i32) -> bool,
) -> Vec<(f64, f64)> {
    px.chunks_exact(3)
        .enumerate()
        .filter(|(_, p)| is_colour(i32::from(p[0]), i32::from(p[1]), i32::from(p[2])))
        .map(|(i, _)| {
            let i = i as u32;
            (f64::from(i % w) + 0.5, f64::from(i / w) + 0.5)
        })
        .collect()
}

// Colour tests that accept the series colour blended with white or grey down to ~35 %
// coverage and reject every other colour of the chart (ink, grid, the other series).
fn vermillion(r: i32, g: i32, b: i32) -> bool {
    r - b > 60 && r - g > 40
}
fn blue(r: i32, g: i32, b: i32) -> bool {
    b - r > 60 && b - g > 20
}
fn green(r: i32, g: i32, b: i32) -> bool {
    g - r > 50 && g - b > 15
}

fn spiky_chart() -> Chart {
    // 2001 samples over 0..10, flat at 0 but for one sample at 1.5.
    let spike: Vec<(f64, f64)> = (0..=2000)
        .map(|i| {
            let x = f64::from(i) * 0.005;
            (x, if i == 1000 { 1.5 } else { 0.0 })
        })
        .collect();
    // Leaves the y range (−1, 2) above and below, several times.
    let wild: Vec<(f64, f64)> = (0..=2000)
        .map(|i| {
            let x = f64::from(i) * 0.005;
            (x, 6.0 * (2.0 * x).sin())
        })
        .collect();
    // Entirely above the range.
    let outside = vec![(0.0, 5.0), (5.0, 7.0), (10.0, 5.0)];
    Chart::new("Spiky data", "x (-)", "y (-)")
        .x_range(0.0, 10.0)
        .y_range(-1.0, 2.0)
        .series(Series::line("spike", spike).with_colour(Colour::Vermillion))
        .series(Series::line("wild", wild).with_colour(Colour::Blue))
        .series(Series::line("outside", outside).with_colour(Colour::Green))
        .legend(LegendPosition::Hidden)
}

/// What is wrong with `png` as a picture of the SVG document `svg`: for the spike and the
/// clipped series, pixels of the series' colour off its SVG path (farther than half the stroke
/// plus the pixel's own half-diagonal of anti-aliasing) or outside the plot frame (beyond half
/// the stroke, where a clipped path ends on the frame line); and any pixel of the series
/// that lies entirely outside the axis range.
fn disagreements(svg: &str, png: &(u32, u32, Vec<u8>)) -> Vec<String> {
    let (view_width, lines) = polylines(svg);
    let k = f64::from(png.0) / view_width;
    let (left, top, right, bottom) = {
        let f = frame(&lines);
        (f.0 * k, f.1 * k, f.2 * k, f.3 * k)
    };
    let mut problems = Vec::new();
    for (hex, is_colour, name) in [
        ("#D55E00", vermillion as fn(i32, i32, i32) -> bool, "spike"),
        ("#0072B2", blue, "wild"),
    ] {
        let (width, segments) = path_of(&lines, hex, k);
        let ink = pixels_where(png, is_colour);
        let reach = 0.5 * width + 0.75;
        let stray: Vec<_> = ink
            .iter()
            .filter(|&&p| segments.iter().all(|&(a, b)| distance(p, a, b) > reach))
            .collect();
        if !stray.is_empty() {
            problems.push(format!(
                "{name}: {} pixels off the SVG path, e.g. {:?}",
                stray.len(),
                &stray[..stray.len().min(5)]
            ));
        }
        let overhang = 0.5 * width + 1.0;
        let outside = ink
            .iter()
            .filter(|p| {
                p.0 < left - overhang
                    || p.0 > right + overhang
                    || p.1 < top - overhang
                    || p.1 > bottom + overhang
            })
            .count();
        if outside > 0 {
            problems.push(format!("{name}: {outside} pixels outside the frame"));
        }
    }
    let green_ink = pixels_where(png, green).len();
    if green_ink > 0 {
        problems.push(format!("outside: {green_ink} pixels drawn"));
    }
    problems
}

/// A straight piece of a path, from one vertex to the next.
type Segment = ((f64, f64), (f64, f64));

/// Stroke width and segments (PNG pixels) of the polylines stroked with `hex`.
fn path_of(lines: &[Polyline], hex: &str, k: f64) -> (f64, Vec<Segment>) {
    let mine: Vec<&Polyline> = lines.iter().filter(|l| l.stroke == hex).collect();
    let width = mine.first().map_or(0.0, |l| l.width * k);
    let segments = mine
        .iter()
        .flat_map(|l| {
            l.points
                .windows(2)
                .map(|s| ((s[0].0 * k, s[0].1 * k), (s[1].0 * k, s[1].1 * k)))
                .collect::<Vec<_>>()
        })
        .collect();
    (width, segments)
}

#[test]
fn png_ink_lies_on_the_svg_paths_and_inside_the_plot_frame() {
    let svg = render_svg(&spiky_chart()).unwrap();
    let png = decode(&rasterise_svg(&svg, 2.0).unwrap());
    assert_eq!((png.0, png.1), (1920, 1200));
    let problems = disagreements(&svg, &png);
    assert!(problems.is_empty(), "{problems:#?}");

    let (view_width, lines) = polylines(&svg);
    let k = f64::from(png.0) / view_width;
    let (_, top, _, bottom) = frame(&lines);
    let (top, bottom) = (top * k, bottom * k);
    for (hex, is_colour) in [
        ("#D55E00", vermillion as fn(i32, i32, i32) -> bool),
        ("#0072B2", blue),
    ] {
        assert!(!path_of(&lines, hex, k).1.is_empty(), "{hex}: no SVG path");
        let ink = pixels_where(&png, is_colour).len();
        assert!(ink > 1000, "{hex}: only {ink} pixels drawn");
    }

    // The one-sample spike is drawn up to its top: the pixel two rows below the apex of the
    // SVG path, in the apex's column, is fully the series colour.
    let (_, segments) = path_of(&lines, "#D55E00", k);
    let apex = segments
        .iter()
        .flat_map(|&(a, b)| [a, b])
        .min_by(|p, q| p.1.total_cmp(&q.1))
        .unwrap();
    let zero_row = segments
        .iter()
        .map(|s| s.0.1)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(zero_row - apex.1 > 100.0, "the SVG has the spike");
    let (x, y) = (apex.0 as u32, apex.1 as u32 + 2);
    let i = ((y * png.0 + x) * 3) as usize;
    let p = &png.2[i..i + 3];
    assert!(
        (i32::from(p[0]) - 0xD5).abs() < 40 && i32::from(p[2]) < 60,
        "pixel {p:?} below the spike's apex at ({x}, {y})"
    );

    // The clipped series reaches the top and bottom of the frame (it leaves the range there);
    // the series entirely outside the range has no path at all.
    let wild = pixels_where(&png, blue);
    assert!(wild.iter().any(|p| (p.1 - top).abs() < 3.0));
    assert!(wild.iter().any(|p| (p.1 - bottom).abs() < 3.0));
    assert!(path_of(&lines, "#009E73", k).1.is_empty());
}

#[test]
fn the_comparison_finds_ink_that_the_svg_does_not_have() {
    // The check above must be able to fail: a picture of a different document (the spike
    // drawn 40 px lower and a stroke escaping the frame into the title) is caught.
    let svg = render_svg(&spiky_chart()).unwrap();
    let moved: String = svg
        .lines()
        .map(|l| {
            if l.starts_with("<polyline") && l.contains("#D55E00") {
                let points = attr(l, "points").unwrap();
                let shifted: Vec<String> = points
                    .split_whitespace()
                    .map(|p| {
                        let (x, y) = p.split_once(',').unwrap();
                        format!("{x},{}", y.parse::<f64>().unwrap() + 80.0)
                    })
                    .collect();
                l.replace(points, &shifted.join(" "))
            } else {
                l.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        .replace(
            "</svg>",
            r##"<polyline fill="none" stroke="#0072B2" stroke-width="8" points="1000,20 1400,20"/></svg>"##,
        );
    let png = decode(&rasterise_svg(&moved, 2.0).unwrap());
    let problems = disagreements(&svg, &png);
    assert!(
        problems
            .iter()
            .any(|p| p.starts_with("spike: ") && p.contains("off the SVG path"))
    );
    assert!(
        problems
            .iter()
            .any(|p| p.starts_with("wild: ") && p.contains("outside the frame"))
    );
}

#[test]
fn png_is_the_svg_document_at_the_requested_size() {
    let chart = spiky_chart();
    let svg = render_svg(&chart).unwrap();
    for (scale, size) in [(1.0, (960, 600)), (2.0, (1920, 1200)), (0.5, (480, 300))] {
        let (w, h, _) = decode(&rasterise_svg(&svg, scale).unwrap());
        assert_eq!((w, h), size, "scale {scale}");
    }
    // render_png lays the chart out at the PNG's size and rasterises that document.
    let sized = render_svg_sized(&chart, 640, 400).unwrap();
    assert_eq!(
        render_png(&chart, 640, 400).unwrap(),
        rasterise_svg(&sized, 1.0).unwrap()
    );
}

#[test]
fn png_text_is_drawn_with_the_bundled_font() {
    // A chart with nothing but a title: the title's SVG anchor is the top centre of its line,
    // so the title's glyphs darken pixels just below it. Without a font, text would be
    // skipped and the band would stay white.
    let chart = Chart::new("Residual acceleration at the experiment", "", "");
    let svg = render_svg(&chart).unwrap();
    let title = svg
        .lines()
        .find(|l| l.starts_with("<text") && svg_text_is(l, &svg, "Residual acceleration"))
        .expect("title element");
    let k = 0.5; // document units (4 per SVG pixel) to PNG pixels at scale 2
    let x: f64 = attr(title, "x").unwrap().parse().unwrap();
    let y: f64 = attr(title, "y").unwrap().parse().unwrap();
    let size: f64 = attr(title, "font-size").unwrap().parse().unwrap();
    let png = decode(&rasterise_svg(&svg, 2.0).unwrap());
    let dark = pixels_where(&png, |r, g, b| r < 120 && g < 120 && b < 120);
    let in_title = dark
        .iter()
        .filter(|p| (p.0 - x * k).abs() < 400.0 && p.1 > y * k && p.1 < (y + 1.5 * size) * k)
        .count();
    assert!(in_title > 500, "{in_title} dark pixels in the title line");
}

/// Whether the `<text>` element that starts on `line` holds `text` (the content is on the
/// following line of the document).
fn svg_text_is(line: &str, svg: &str, text: &str) -> bool {
    svg.split(line)
        .nth(1)
        .and_then(|rest| rest.lines().nth(1))
        .is_some_and(|content| content.contains(text))
}
