//! Drawing the mission plots of `sarasim run scenarios/sara.toml --out DIR`: the seven charts
//! and the overview figure from the SARA mission's histories (the mission is flown once,
//! outside the timing). Cases:
//! - `mission_plots_svg`: every SVG document, one after the other;
//! - `mission_plots_png`: every SVG document rasterised to its PNG, one after the other;
//! - `mission_plots_both_parallel`: SVG and PNG of every plot on rayon's pool, as `write_plots`
//!   draws them (without the file writes);
//! - `loads_svg`, `loads_rasterise`: the loads chart's SVG, and that SVG rasterised and
//!   encoded (1920 × 1200);
//! - `overview_rasterise`: the overview figure's SVG rasterised and encoded (2400 × 2250).
//!
//! Run briefly: `cargo bench -p sarasim-cli --bench plots -- --warm-up-time 1
//! --measurement-time 5`; `SARASIM_BENCH_QUICK=1` prints the minimum and the median of 11
//! timings of each case instead.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rayon::prelude::*;
use sarasim::mission;
use sarasim_cli::plots::{
    self, CHART_PNG_SCALE, NamedPlot, OVERVIEW_PNG_SCALE, OVERVIEW_SVG_SIZE, Plot, PlotFormats,
};

/// One timed case: returns a size so the work cannot be optimised away.
type Case<'a> = Box<dyn Fn() -> usize + 'a>;

const SCENARIO: &str = include_str!("../../../scenarios/sara.toml");

fn svg_of(plot: &Plot) -> String {
    match plot {
        Plot::Chart(c) => sarasim_plot::render_svg(c),
        Plot::Figure(f) => {
            sarasim_plot::render_figure_svg(f, OVERVIEW_SVG_SIZE.0, OVERVIEW_SVG_SIZE.1)
        }
    }
    .unwrap_or_else(|e| panic!("SVG: {e}"))
}

fn scale_of(plot: &Plot) -> f64 {
    match plot {
        Plot::Chart(_) => CHART_PNG_SCALE,
        Plot::Figure(_) => OVERVIEW_PNG_SCALE,
    }
}

fn mission_plots() -> Vec<NamedPlot> {
    let spec = match sarasim::scenario::load_str(SCENARIO, "scenarios/sara.toml", &[]) {
        Ok(s) => s.spec,
        Err(e) => panic!("scenarios/sara.toml does not load: {e}"),
    };
    let result = match mission::run(&spec, &spec.configured_phases()) {
        Ok(r) => r,
        Err(e) => panic!("the SARA mission fails: {e}"),
    };
    plots::mission_plots(&result)
}

fn bench_plots(c: &mut Criterion) {
    let list = mission_plots();
    let find = |name: &str| {
        list.iter()
            .find(|p| p.name == name)
            .unwrap_or_else(|| panic!("no {name} plot"))
    };
    let loads = find("loads");
    let overview = find("overview");
    let loads_svg = svg_of(&loads.plot);
    let overview_svg = svg_of(&overview.plot);
    let svgs: Vec<(String, f64)> = list
        .iter()
        .map(|p| (svg_of(&p.plot), scale_of(&p.plot)))
        .collect();

    let cases: Vec<(&str, Case<'_>)> = vec![
        (
            "mission_plots_svg",
            Box::new(|| list.iter().map(|p| svg_of(&p.plot).len()).sum()),
        ),
        (
            "mission_plots_png",
            Box::new(|| {
                svgs.iter()
                    .map(|(svg, scale)| raster(svg, *scale))
                    .sum::<usize>()
            }),
        ),
        (
            "mission_plots_both_parallel",
            Box::new(|| {
                list.par_iter()
                    .map(|p| {
                        let r = plots::render(&p.plot, PlotFormats::Both)
                            .unwrap_or_else(|e| panic!("{}: {e}", p.name));
                        r.svg.map_or(0, |s| s.len()) + r.png.map_or(0, |b| b.len())
                    })
                    .sum()
            }),
        ),
        ("loads_svg", Box::new(|| svg_of(&loads.plot).len())),
        (
            "loads_rasterise",
            Box::new(|| raster(&loads_svg, CHART_PNG_SCALE)),
        ),
        (
            "overview_rasterise",
            Box::new(|| raster(&overview_svg, OVERVIEW_PNG_SCALE)),
        ),
    ];

    if std::env::var_os("SARASIM_BENCH_QUICK").is_some() {
        for (name, f) in &cases {
            let mut times: Vec<f64> = (0..11)
                .map(|_| {
                    let t = std::time::Instant::now();
                    black_box(f());
                    t.elapsed().as_secs_f64()
                })
                .collect();
            times.sort_by(f64::total_cmp);
            eprintln!(
                "{name:>28}: min {:>7.1} ms, median {:>7.1} ms",
                times[0] * 1e3,
                times[5] * 1e3
            );
        }
        std::process::exit(0);
    }
    let mut group = c.benchmark_group("plots");
    group.sample_size(10);
    for (name, f) in &cases {
        group.bench_function(*name, |b| b.iter(|| black_box(f())));
    }
    group.finish();
}

fn raster(svg: &str, scale: f64) -> usize {
    sarasim_plot::rasterise_svg(black_box(svg), scale)
        .unwrap_or_else(|e| panic!("PNG: {e}"))
        .len()
}

criterion_group!(benches, bench_plots);
criterion_main!(benches);
