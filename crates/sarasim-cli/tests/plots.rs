//! The plot files the commands write: the mission's load chart as a PNG shows what its CSV
//! holds (the reproducer of a descent load spike to −5 g drawn from data whose minimum is
//! 1 g), no line escapes the plot frame into the title, `--plots` chooses the files,
//! campaigns get PNGs too, and the 3-D plots (α and β, the coning rosette on equal scales, the
//! body rates) are written for six_dof runs only while every run gets its ground track.

mod common;
use common::{SARA_MC, ok, sarasim, scratch};

use std::path::Path;

const SARA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/sara.toml");

/// Decodes a PNG file into (width, height, RGB8 pixels).
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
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

fn number(text: &str) -> Option<f64> {
    text.trim().replace('\u{2212}', "-").parse().ok()
}

/// What the loads chart's SVG says about its geometry, in PNG pixels: the plot frame
/// (left, top, right, bottom), the y pixel of a load factor (from the y tick labels), and
/// the legend box (left, top, right, bottom).
struct Geometry {
    frame: (f64, f64, f64, f64),
    y_of: Box<dyn Fn(f64) -> f64>,
    legend: Option<(f64, f64, f64, f64)>,
}

fn geometry(svg: &str, png_width: u32) -> Geometry {
    let view_width: f64 = attr(svg, "viewBox")
        .and_then(|v| v.split_whitespace().nth(2))
        .and_then(number)
        .expect("viewBox");
    let k = f64::from(png_width) / view_width;
    let lines: Vec<&str> = svg.lines().collect();
    let frame = lines
        .iter()
        .filter(|l| l.starts_with("<polyline") && attr(l, "stroke") == Some("#222222"))
        .filter_map(|l| {
            let pts: Vec<(f64, f64)> = attr(l, "points")?
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((number(x)?, number(y)?))
                })
                .collect();
            (pts.len() == 5 && pts[0] == pts[4]).then_some(pts)
        })
        .next()
        .expect("the plot frame");
    let left = frame.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    // y tick labels: right-aligned numbers left of the frame, their y at the tick.
    let ticks: Vec<(f64, f64)> = lines
        .windows(2)
        .filter(|w| w[0].starts_with("<text") && attr(w[0], "text-anchor") == Some("end"))
        .filter_map(|w| {
            let x = number(attr(w[0], "x")?)?;
            let y = number(attr(w[0], "y")?)?;
            (x < left).then_some((number(w[1])?, y))
        })
        .collect();
    assert!(ticks.len() >= 2, "y tick labels: {ticks:?}");
    let ((v0, y0), (v1, y1)) = (ticks[0], ticks[ticks.len() - 1]);
    let legend = lines
        .iter()
        .find(|l| l.starts_with("<rect") && attr(l, "stroke") == Some("#BBBBBB"))
        .map(|l| {
            let v = |n| attr(l, n).and_then(number).unwrap_or(0.0);
            let (x, y) = (v("x"), v("y"));
            (x * k, y * k, (x + v("width")) * k, (y + v("height")) * k)
        });
    let xs = frame.iter().map(|p| p.0);
    let ys = frame.iter().map(|p| p.1);
    Geometry {
        frame: (
            xs.clone().fold(f64::INFINITY, f64::min) * k,
            ys.clone().fold(f64::INFINITY, f64::min) * k,
            xs.fold(f64::NEG_INFINITY, f64::max) * k,
            ys.fold(f64::NEG_INFINITY, f64::max) * k,
        ),
        y_of: Box::new(move |v| (y0 + (v - v0) * (y1 - y0) / (v1 - v0)) * k),
        legend,
    }
}

/// Column `name` of a CSV file with a header row.
fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let j = lines
        .next()
        .and_then(|h| h.split(',').position(|c| c == name))
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .filter_map(|l| l.split(',').nth(j).and_then(number))
        .collect()
}

/// What is wrong with the loads chart written into `dir`: descent ink (the green of the
/// descent series) below the pixel row of the descent's smallest load factor in the
/// chart's window (from descent.csv), beyond half the stroke and a pixel of anti-aliasing;
/// or a series colour above the plot frame (in the title).
fn loads_chart_problems(dir: &Path) -> Vec<String> {
    let svg = std::fs::read_to_string(dir.join("plots/loads.svg")).expect("loads.svg");
    let (w, h, px) = decode(&dir.join("plots/loads.png"));
    let g = geometry(&svg, w);
    let csv = std::fs::read_to_string(dir.join("descent.csv")).expect("descent.csv");
    let (t, load) = (column(&csv, "t_s"), column(&csv, "load_g"));
    // The chart shows the first 60 s of the descent.
    let window_end = t[0] + 60.0;
    let min_load = t
        .iter()
        .zip(&load)
        .filter(|(t, _)| **t <= window_end)
        .map(|(_, l)| *l)
        .fold(f64::INFINITY, f64::min);
    assert!(
        min_load > 0.9,
        "the descent's load stays near 1 g: {min_load}"
    );
    // Stroke 2 nominal px at 2 PNG px per SVG px: half of it is 2 PNG px.
    let lowest_allowed = (g.y_of)(min_load) + 2.0 + 1.5;
    let (left, top, right, bottom) = g.frame;
    let in_legend = |x: f64, y: f64| {
        g.legend
            .is_some_and(|(l, t, r, b)| x >= l && x <= r && y >= t && y <= b)
    };
    let mut below = Vec::new();
    let mut in_title = 0;
    for y in 0..h {
        for x in 0..w {
            let i = ((y * w + x) * 3) as usize;
            let (r, gr, b) = (i32::from(px[i]), i32::from(px[i + 1]), i32::from(px[i + 2]));
            let (fx, fy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let green = gr - r > 50 && gr - b > 15;
            if green
                && fx > left
                && fx < right
                && fy > lowest_allowed
                && fy < bottom
                && !in_legend(fx, fy)
            {
                below.push((x, y));
            }
            let coloured = r.max(gr).max(b) - r.min(gr).min(b) > 60;
            if coloured && fy < top - 3.0 {
                in_title += 1;
            }
        }
    }
    let mut problems = Vec::new();
    if !below.is_empty() {
        problems.push(format!(
            "{} descent pixels below the {min_load:.4} g row ({lowest_allowed:.1} px), e.g. {:?}",
            below.len(),
            &below[..below.len().min(5)]
        ));
    }
    if in_title > 0 {
        problems.push(format!("{in_title} coloured pixels above the plot frame"));
    }
    problems
}

#[test]
fn loads_png_shows_no_descent_load_below_the_csv_minimum() {
    let dir = scratch("plots-loads");
    let out = dir.display().to_string();
    ok(&sarasim(&["run", SARA, "--out", &out]));
    let problems = loads_chart_problems(&dir);
    assert!(problems.is_empty(), "{problems:#?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The plot files under `dir/plots`, sorted.
fn plot_files(dir: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir.join("plots")) else {
        return Vec::new();
    };
    let mut names: Vec<String> = entries
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn plots_flag_chooses_svg_png_both_or_none() {
    let dir = scratch("plots-flag");
    for (kind, svg, png) in [
        ("svg", true, false),
        ("png", false, true),
        ("none", false, false),
    ] {
        let d = dir.join(kind);
        let out = d.display().to_string();
        let o = sarasim(&["run", SARA, "--out", &out, "--plots", kind]);
        ok(&o);
        let files = plot_files(&d);
        assert_eq!(
            files.iter().any(|f| f.ends_with(".svg")),
            svg,
            "{kind}: {files:?}"
        );
        assert_eq!(
            files.iter().any(|f| f.ends_with(".png")),
            png,
            "{kind}: {files:?}"
        );
        if kind != "none" {
            assert!(files.contains(&format!("loads.{kind}")), "{files:?}");
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert!(
                stderr.contains(&format!("plot files ({})", kind.to_uppercase())),
                "{stderr}"
            );
        }
        // The summary and the histories are written whatever --plots says.
        assert!(d.join("summary.json").is_file() && d.join("descent.csv").is_file());
    }
    let bad = sarasim(&["run", SARA, "--plots", "jpeg"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("svg, png, both, none"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_with_fewer_plot_kinds_leaves_none_of_the_earlier_runs_plots() {
    // One directory: every plot, then SVG only, then none. Each run removes what the one
    // before wrote and it does not write again, and its manifest lists only its own files.
    let dir = scratch("plots-stale");
    let out = dir.display().to_string();
    let manifest = || std::fs::read_to_string(dir.join(".sarasim-manifest.json")).unwrap();
    ok(&sarasim(&["run", SARA, "--out", &out]));
    let all = plot_files(&dir);
    assert!(all.contains(&"loads.png".to_owned()) && all.contains(&"loads.svg".to_owned()));
    assert!(manifest().contains("plots/loads.png"));
    ok(&sarasim(&["run", SARA, "--out", &out, "--plots", "svg"]));
    let svg = plot_files(&dir);
    assert!(svg.iter().all(|f| f.ends_with(".svg")), "{svg:?}");
    assert_eq!(svg.len() * 2, all.len(), "{svg:?} after {all:?}");
    assert!(manifest().contains("plots/loads.svg") && !manifest().contains(".png"));
    ok(&sarasim(&["run", SARA, "--out", &out, "--plots", "none"]));
    assert_eq!(plot_files(&dir), Vec::<String>::new());
    assert!(!manifest().contains("plots/"), "{}", manifest());
    assert!(dir.join("summary.json").is_file() && dir.join("mission.csv").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn campaigns_write_png_plots_and_merge_honours_plots() {
    let dir = scratch("plots-mc");
    let whole = dir.join("whole");
    let out = whole.display().to_string();
    let run = |extra: &[&str], out: &str| {
        let mut args = vec![
            "montecarlo",
            SARA_MC,
            "--runs",
            "12",
            "--phase",
            "separation",
            "--out",
            out,
        ];
        args.extend_from_slice(extra);
        ok(&sarasim(&args));
    };
    run(&[], &out);
    let files = plot_files(&whole);
    let hist = "hist_separation_pitch_rate_end_rad_s";
    for ext in ["svg", "png"] {
        assert!(files.contains(&format!("{hist}.{ext}")), "{files:?}");
    }
    let (w, h, px) = decode(&whole.join(format!("plots/{hist}.png")));
    assert_eq!((w, h), (1920, 1200));
    // The bars are drawn (the histogram's blue), not only the frame.
    let bars = px
        .chunks_exact(3)
        .filter(|p| i32::from(p[2]) - i32::from(p[0]) > 100)
        .count();
    assert!(bars > 20_000, "{bars} bar pixels");

    let none = dir.join("none");
    run(&["--plots", "none"], &none.display().to_string());
    assert!(plot_files(&none).is_empty());
    assert!(none.join("runs.csv").is_file() && none.join("stats.json").is_file());

    let merged = dir.join("merged");
    ok(&sarasim(&[
        "merge",
        &out,
        "--out",
        &merged.display().to_string(),
        "--plots",
        "png",
    ]));
    let files = plot_files(&merged);
    assert!(files.contains(&format!("{hist}.png")), "{files:?}");
    assert!(!files.iter().any(|f| f.ends_with(".svg")), "{files:?}");
    // Byte-identical to the campaign's own PNG: rendering is deterministic.
    assert_eq!(
        std::fs::read(merged.join(format!("plots/{hist}.png"))).unwrap(),
        std::fs::read(whole.join(format!("plots/{hist}.png"))).unwrap()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Tick labels of one axis: (value, position in SVG units).
type Ticks = Vec<(f64, f64)>;

/// The numeric tick labels of an SVG chart: (value, x) of the x axis (centred labels) and
/// (value, y) of the y axis (right-aligned labels).
fn ticks(svg: &str) -> (Ticks, Ticks) {
    let lines: Vec<&str> = svg.lines().collect();
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for w in lines.windows(2).filter(|w| w[0].starts_with("<text")) {
        let (Some(value), Some(px), Some(py)) = (
            number(w[1]),
            attr(w[0], "x").and_then(number),
            attr(w[0], "y").and_then(number),
        ) else {
            continue;
        };
        match attr(w[0], "text-anchor") {
            Some("middle") => x.push((value, px)),
            Some("end") => y.push((value, py)),
            _ => {}
        }
    }
    (x, y)
}

/// SVG units per axis unit between the first and the last tick.
fn units_per_value(ticks: &[(f64, f64)]) -> f64 {
    assert!(ticks.len() >= 3, "ticks: {ticks:?}");
    let ((v0, p0), (v1, p1)) = (ticks[0], ticks[ticks.len() - 1]);
    ((p1 - p0) / (v1 - v0)).abs()
}

const THREE_D_PLOTS: [&str; 3] = ["aoa_beta", "rosette", "body_rates"];

#[test]
fn six_dof_runs_get_the_3d_plots_and_every_run_a_ground_track() {
    let dir = scratch("plots-3d");
    let six = dir.join("six_dof");
    // products of inertia couple the axes: the entry cones instead of nodding in one plane
    ok(&sarasim(&[
        "run",
        SARA,
        "--set",
        "dynamics.model=six_dof",
        "--set",
        "platform.inertia_products_kg_m2=[0.5, 1.0, 0.3]",
        "--out",
        &six.display().to_string(),
        "--plots",
        "svg",
    ]));
    let files = plot_files(&six);
    for name in THREE_D_PLOTS
        .iter()
        .chain(&["ground_track", "aoa", "loads"])
    {
        assert!(files.contains(&format!("{name}.svg")), "{name}: {files:?}");
    }
    let rosette = std::fs::read_to_string(six.join("plots/rosette.svg")).unwrap();
    // one line per 3-D phase in its colour (plus its legend sample), start and end marked
    for (phase, colour) in [("entry", "#D55E00"), ("stabilization", "#0072B2")] {
        assert!(
            rosette.contains(&format!("\n{phase}\n")),
            "{phase} in the legend"
        );
        let longest = rosette
            .lines()
            .filter(|l| l.starts_with("<polyline") && attr(l, "stroke") == Some(colour))
            .filter_map(|l| attr(l, "points"))
            .map(|p| p.split_whitespace().count())
            .max();
        assert!(longest > Some(100), "{phase}: {longest:?} points");
    }
    assert!(rosette.contains("start (t = ") && rosette.contains("end (t = "));
    // β against α on equal scales: as many SVG units per degree on both axes
    let (x, y) = ticks(&rosette);
    let (kx, ky) = (units_per_value(&x), units_per_value(&y));
    assert!((kx / ky - 1.0).abs() < 2e-3, "{kx} vs {ky} per degree");
    let track = std::fs::read_to_string(six.join("plots/ground_track.svg")).unwrap();
    for entry in [
        "\nentry\n",
        "\nstabilization\n",
        "\ndescent\n",
        "\nsplashdown (",
    ] {
        assert!(track.contains(entry), "{entry:?} in the ground track");
    }

    let planar = dir.join("planar");
    ok(&sarasim(&[
        "run",
        SARA,
        "--set",
        "dynamics.model=planar",
        "--out",
        &planar.display().to_string(),
        "--plots",
        "svg",
    ]));
    let files = plot_files(&planar);
    for name in THREE_D_PLOTS {
        assert!(!files.contains(&format!("{name}.svg")), "{name}: {files:?}");
    }
    let track = std::fs::read_to_string(planar.join("plots/ground_track.svg")).unwrap();
    // the planar entry and stabilisation have no crossrange: the descent's drift only
    assert!(track.contains("\ndescent\n") && track.contains("\nsplashdown ("));
    assert!(
        !track.contains("\nentry\n"),
        "planar entry in the ground track"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
