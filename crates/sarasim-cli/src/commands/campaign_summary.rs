//! The campaign summary `sarasim montecarlo` and `sarasim merge` print: what an engineer reads
//! first, within 100 columns.
//!
//! 1. The run counts.
//! 2. The requirements: for each, the probability of meeting it with its 95 % Wilson interval,
//!    the runs that met it, and what it bounds (`mission.max_g_m <= 1e-05`).
//! 3. The key figures: mean, σ, p1, p99, min and max of the requirements' outputs and of the
//!    mission block (`mission.*`) that some ok run measured, grouped by phase; with `--all` (or
//!    in `stats.json`) every input and output.
//!
//! Numbers have four significant digits (`format_compact`), nine characters at most, so that a
//! row is a key of at most [`KEY_WIDTH`] characters and six columns of ten: 99 columns. A
//! longer key takes a line of its own, its numbers on the next.

use std::fmt::Write as _;

use sarasim::campaign::CampaignStats;
use sarasim::campaign::report::ColumnStats;

/// Width of the key column (its two-blank indent included).
pub const KEY_WIDTH: usize = 39;

/// The widest line [`stats_table`] writes (but for a requirement's description, which is wrapped
/// at this width too).
pub const MAX_WIDTH: usize = 99;

/// Which figures the summary lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Figures {
    /// The requirements' outputs and the mission block.
    Key,
    /// Every input and output.
    All,
    /// None: the run counts and the requirements only.
    None,
}

/// `v` with four significant digits in at most nine characters: fixed notation for
/// 1e-3 ≤ |v| < 1e5 (`12.35`, `-0.001234`, `98765`), else `1.235e-5`; NaN as `-`.
pub fn format_compact(v: f64) -> String {
    if v.is_nan() {
        return "-".to_owned();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.to_owned();
    }
    let a = v.abs();
    if a == 0.0 {
        return "0".to_owned();
    }
    let fixed = |digits: usize| {
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    };
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = fixed(digits);
        // Rounding may carry into a fifth integer digit (99999.5 → "100000"): exponent form.
        if s.trim_start_matches('-')
            .split('.')
            .next()
            .map_or(0, str::len)
            <= 5
        {
            return s;
        }
    }
    // "1.235e-5": the mantissa without trailing zeros ("1.200e3" → "1.2e3"); three digits
    // when four do not fit ("-4.57e-12").
    let exp = |digits: usize| {
        let e = format!("{v:.digits$e}");
        match e.split_once('e') {
            Some((m, x)) if m.contains('.') => {
                format!("{}e{x}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => e,
        }
    };
    let e = exp(3);
    if e.len() <= 9 { e } else { exp(2) }
}

/// The summary of `stats` (run counts, requirements, then the `figures`).
pub fn summary_text(stats: &CampaignStats, figures: Figures) -> String {
    let mut s = String::new();
    let r = &stats.runs;
    let failed: usize = r.failed.iter().map(|(_, n)| n).sum();
    let _ = write!(s, "{} runs: {} ok, {failed} failed", r.total, r.ok);
    if failed > 0 {
        let parts: Vec<String> = r.failed.iter().map(|(k, n)| format!("{n} {k}")).collect();
        let _ = write!(s, " ({})", parts.join(", "));
    }
    let _ = writeln!(s, " (seed {})", stats.campaign.seed);
    if !stats.requirements.is_empty() {
        s.push_str(
            "\nrequirements: probability of meeting [95 % Wilson interval], runs met/evaluated\n",
        );
        let counts_width = stats
            .requirements
            .iter()
            .map(|q| format!("{}/{}", q.successes, q.trials).len())
            .max()
            .unwrap_or(0);
        for q in &stats.requirements {
            let output = q.outputs.join(", ");
            let bound = format!(
                "{output} {} {}",
                match q.sense {
                    sarasim::mission::Sense::Max => "<=",
                    sarasim::mission::Sense::Min => ">=",
                },
                q.limit
            );
            let default_name = format!("{output}.{}", q.sense.as_str());
            let what = if q.name == default_name {
                bound
            } else {
                format!("{}: {bound}", q.name)
            };
            let figures = if q.trials == 0 {
                // as wide as "p [lo, hi] k/n"
                format!("{:<w$}", "not evaluated", w = 24 + counts_width)
            } else {
                let p = q
                    .probability
                    .map_or_else(|| "-".to_owned(), |p| format!("{p:.4}"));
                let counts = format!("{}/{}", q.successes, q.trials);
                format!(
                    "{p} [{:.4}, {:.4}] {counts:>counts_width$}",
                    q.lower_95, q.upper_95
                )
            };
            let line = format!("  {figures}  {what}");
            if line.chars().count() <= MAX_WIDTH {
                let _ = writeln!(s, "{line}");
            } else {
                let _ = writeln!(s, "  {figures}\n      {what}");
            }
        }
    }
    if let Some(l) = &stats.landing {
        landing_text(&mut s, l);
    }
    let columns: Vec<&ColumnStats> = match figures {
        Figures::None => Vec::new(),
        Figures::All => stats.inputs.iter().chain(&stats.outputs).collect(),
        Figures::Key => {
            let mut names: Vec<&str> = Vec::new();
            for q in &stats.requirements {
                for o in &q.outputs {
                    if !names.contains(&o.as_str()) {
                        names.push(o);
                    }
                }
            }
            let mut cols: Vec<&ColumnStats> = names
                .iter()
                .filter_map(|n| stats.outputs.iter().find(|c| c.name == *n && c.count > 0))
                .collect();
            for c in &stats.outputs {
                if c.name.starts_with("mission.")
                    && c.count > 0
                    && !names.contains(&c.name.as_str())
                {
                    cols.push(c);
                }
            }
            // Grouped by phase in flight order (the requirements' outputs first within each).
            let rank = |c: &ColumnStats| {
                stats
                    .outputs
                    .iter()
                    .position(|o| o.name.split('.').next() == c.name.split('.').next())
                    .unwrap_or(usize::MAX)
            };
            cols.sort_by_key(|c| rank(c));
            cols
        }
    };
    if !columns.is_empty() {
        let _ = writeln!(
            s,
            "\n{:<KEY_WIDTH$}{:>10}{:>10}{:>10}{:>10}{:>10}{:>10}",
            match figures {
                Figures::All => "every input and output",
                _ => "key figures (--all: every output)",
            },
            "mean",
            "σ",
            "p1",
            "p99",
            "min",
            "max"
        );
        let mut group = "";
        for c in columns {
            let is_input = stats.inputs.iter().any(|i| std::ptr::eq(i, c));
            let (head, key) = if is_input {
                ("inputs", c.name.as_str())
            } else {
                c.name.split_once('.').unwrap_or(("", c.name.as_str()))
            };
            if head != group {
                let _ = writeln!(s, "{head}");
                group = head;
            }
            let f = |v: Option<f64>| v.map_or_else(|| "-".to_owned(), format_compact);
            let numbers = format!(
                "{:>10}{:>10}{:>10}{:>10}{:>10}{:>10}",
                f(c.mean),
                f(c.std),
                f(c.p1),
                f(c.p99),
                f(c.min),
                f(c.max)
            );
            let label = format!("  {key}");
            if label.chars().count() < KEY_WIDTH {
                let _ = writeln!(s, "{label:<KEY_WIDTH$}{numbers}");
            } else {
                let _ = writeln!(s, "{label}\n{:<KEY_WIDTH$}{numbers}", "");
            }
        }
    }
    s
}

/// The landing block: the mean landing point and the 1, 2, 3 σ ellipses (semi-axes, the
/// major axis's azimuth from north, the bivariate-normal probability inside).
fn landing_text(s: &mut String, l: &sarasim::campaign::landing::LandingDispersion) {
    let _ = writeln!(
        s,
        "\nlanding: {} points, mean at {} ({:.6}, {:.6})",
        l.count,
        crate::mission_report::lat_lon_words(l.centre_latitude_deg, l.centre_longitude_deg),
        l.centre_latitude_deg,
        l.centre_longitude_deg
    );
    for e in &l.ellipses {
        let _ = writeln!(
            s,
            "  {}σ ellipse ({:.1} %): semi-axes {:.0} × {:.0} m, major axis at {:.1}° from north",
            e.sigma,
            100.0 * e.probability,
            e.semi_major_m,
            e.semi_minor_m,
            e.major_axis_azimuth_deg
        );
    }
}

/// The summary `sarasim montecarlo` prints by default: counts, requirements, key figures.
pub fn stats_table(stats: &CampaignStats) -> String {
    summary_text(stats, Figures::Key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compact_numbers_have_four_significant_digits_in_nine_characters() {
        let cases = [
            (12.3456, "12.35"),
            (-0.001_234_5, "-0.001234"),
            (98_765.4, "98765"),
            (99_999.7, "1e5"),
            (123_456.0, "1.235e5"),
            (1.2e-5, "1.2e-5"),
            (-4.5678e-12, "-4.57e-12"),
            (0.0, "0"),
            (1.0, "1"),
            (f64::NAN, "-"),
        ];
        for (v, want) in cases {
            assert_eq!(format_compact(v), want, "{v}");
        }
        for v in [-9.999_99e-100, -123_456_789.0, -0.001_000_01, -99_999.4] {
            assert!(format_compact(v).len() <= 9, "{v}: {}", format_compact(v));
        }
    }

    use sarasim::campaign::report::{CampaignInfo, RequirementStats, RunCounts};
    use sarasim::mission::Sense;

    fn column(name: &str, values: [f64; 6]) -> ColumnStats {
        let [mean, std, p1, p99, min, max] = values;
        ColumnStats {
            name: name.to_owned(),
            count: 1000,
            mean: Some(mean),
            std: Some(std),
            min: Some(min),
            max: Some(max),
            p1: Some(p1),
            p5: Some(p1),
            p50: Some(mean),
            p95: Some(p99),
            p99: Some(p99),
        }
    }

    fn requirement(
        name: &str,
        output: &str,
        sense: Sense,
        limit: f64,
        k: usize,
    ) -> RequirementStats {
        let w = sarasim::campaign::stats::wilson(k, 998);
        RequirementStats {
            name: name.to_owned(),
            limit,
            sense,
            outputs: vec![output.to_owned()],
            successes: k,
            trials: 998,
            probability: Some(w.estimate),
            lower_95: w.lower,
            upper_95: w.upper,
        }
    }

    /// A campaign of 1000 runs, 2 of them failed, with a shorthand, a named limit with a long
    /// description, and a lower bound.
    fn stats() -> CampaignStats {
        CampaignStats {
            campaign: CampaignInfo {
                sarasim_version: "0.1.0".into(),
                scenario: "capsule-mc.toml".into(),
                scenario_sha256: String::new(),
                scenario_files: vec![],
                overrides: vec![],
                phases: vec!["descent".into()],
                seed: 7,
                runs: 1000,
                shard: "1/1".into(),
                inputs: vec!["descent.parachutes[1].cd".into()],
                requirements: vec![],
                site: None,
            },
            runs: RunCounts {
                total: 1000,
                ok: 998,
                failed: vec![("sim_error".into(), 2)],
            },
            inputs: vec![column(
                "descent.parachutes[1].cd",
                [0.8, 0.04, 0.71, 0.89, 0.68, 0.93],
            )],
            outputs: vec![
                column(
                    "descent.opening_load_main_n",
                    [43_512.3, 2_104.77, 38_990.0, 48_877.1, 37_001.0, 51_230.9],
                ),
                column(
                    "descent.dynamic_pressure_deploy_drogue_pa",
                    [2_841.0, 95.3, 2_611.2, 3_060.0, 2_590.0, 3_101.7],
                ),
                column(
                    "descent.time_splashdown_s",
                    [412.5, 9.1, 391.0, 433.3, 388.8, 440.2],
                ),
                column(
                    "mission.max_g_m",
                    [1.234e-5, 3.1e-6, 6.7e-6, 2.1e-5, 6.2e-6, 2.2e-5],
                ),
                column(
                    "mission.vertical_speed_splashdown_m_s",
                    [7.61, 0.21, 7.12, 8.09, 7.02, 8.2],
                ),
                column(
                    "mission.crossrange_splashdown_m",
                    [-1_053.0, 2_583.0, -5_704.0, 4_027.0, -5_714.0, 4_113.0],
                ),
            ],
            requirements: vec![
                requirement("max_g_m", "mission.max_g_m", Sense::Max, 1e-5, 180),
                requirement(
                    "descent.opening_load_main_n.max",
                    "descent.opening_load_main_n",
                    Sense::Max,
                    50e3,
                    994,
                ),
                requirement(
                    "vertical_splashdown_speed_of_the_capsule",
                    "mission.vertical_speed_splashdown_m_s",
                    Sense::Max,
                    8.0,
                    985,
                ),
                requirement(
                    "descent.dynamic_pressure_deploy_drogue_pa.min",
                    "descent.dynamic_pressure_deploy_drogue_pa",
                    Sense::Min,
                    2500.0,
                    998,
                ),
            ],
            solver: vec![column(
                "solver.descent.rhs_evaluations",
                [1e3, 10.0, 980.0, 1020.0, 975.0, 1030.0],
            )],
            landing: None,
        }
    }

    #[test]
    fn the_compact_summary_is_this_text() {
        // Wilson's interval of 180/998 at z = 1.96, by hand: centre (p + z²/2n)/(1 + z²/n)
        // = 0.18159, half-width z √(p(1 − p)/n + z²/4n²)/(1 + z²/n) = 0.02384.
        let want = "\
1000 runs: 998 ok, 2 failed (2 sim_error) (seed 7)

requirements: probability of meeting [95 % Wilson interval], runs met/evaluated
  0.1804 [0.1577, 0.2054] 180/998  max_g_m: mission.max_g_m <= 0.00001
  0.9960 [0.9897, 0.9984] 994/998  descent.opening_load_main_n <= 50000
  0.9870 [0.9778, 0.9924] 985/998
      vertical_splashdown_speed_of_the_capsule: mission.vertical_speed_splashdown_m_s <= 8
  1.0000 [0.9962, 1.0000] 998/998  descent.dynamic_pressure_deploy_drogue_pa >= 2500

key figures (--all: every output)            mean         σ        p1       p99       min       max
descent
  opening_load_main_n                       43512      2105     38990     48877     37001     51231
  dynamic_pressure_deploy_drogue_pa          2841      95.3      2611      3060      2590      3102
mission
  max_g_m                                1.234e-5    3.1e-6    6.7e-6    2.1e-5    6.2e-6    2.2e-5
  vertical_speed_splashdown_m_s              7.61      0.21      7.12      8.09      7.02       8.2
  crossrange_splashdown_m                   -1053      2583     -5704      4027     -5714      4113
";
        let got = stats_table(&stats());
        assert_eq!(got, want, "\n{got}");
        assert!(got.lines().all(|l| l.chars().count() <= MAX_WIDTH));
    }

    #[test]
    fn every_figure_and_only_the_counts_and_requirements() {
        let all = summary_text(&stats(), Figures::All);
        assert!(all.contains("inputs\n  descent.parachutes[1].cd "), "{all}");
        assert!(all.contains("  time_splashdown_s "), "{all}");
        // A key too long for its column takes a line of its own, the numbers the next.
        let s = stats();
        let mut long = s.clone();
        long.outputs[0].name = format!("descent.{}", "x".repeat(40));
        let text = summary_text(&long, Figures::All);
        assert!(
            text.contains(&format!("  {}\n{:39}     43512", "x".repeat(40), "")),
            "{text}"
        );
        // A requirement no ok run measured: said so, and its output has no key-figure row.
        let mut unmeasured = s.clone();
        unmeasured.requirements[0].trials = 0;
        unmeasured.requirements[0].successes = 0;
        unmeasured.outputs[3].count = 0;
        let text = stats_table(&unmeasured);
        assert!(
            text.contains(
                "  not evaluated                    max_g_m: mission.max_g_m <= 0.00001\n"
            ),
            "{text}"
        );
        assert!(!text.contains("  max_g_m "), "{text}");
        let none = summary_text(&s, Figures::None);
        assert!(
            none.ends_with("descent.dynamic_pressure_deploy_drogue_pa >= 2500\n"),
            "{none}"
        );
        assert!(!none.contains("key figures"));
    }
}
