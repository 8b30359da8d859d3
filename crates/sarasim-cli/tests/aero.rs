//! `sarasim aero`: the survey's files and their shape, the stability table, bad input.

mod common;

use common::{ok, sarasim, scratch};

const SARA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/sara.toml");

fn csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows)
}

#[test]
fn aero_writes_every_table_and_plot_of_the_survey() {
    let dir = scratch("aero-out");
    let out = dir.join("aero");
    let o = sarasim(&[
        "aero",
        SARA,
        "--mach",
        "2,5",
        "--plots",
        "svg",
        "--out",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    let (h, rows) = csv(&out.join("coefficients_vs_alpha.csv"));
    assert_eq!(
        h,
        [
            "mach",
            "alpha_deg",
            "c_a",
            "c_n",
            "c_m",
            "c_d",
            "c_l",
            "c_mq_plus_c_madot"
        ]
    );
    // every degree in (−180°, 180°] at each Mach
    assert_eq!(rows.len(), 2 * 360);
    assert_eq!(rows[0][1], "-179.0");
    assert_eq!(rows[359][1], "180.0");
    let (h, rows) = csv(&out.join("coefficients_vs_mach.csv"));
    assert_eq!(h[..2], ["alpha_deg", "mach"]);
    assert_eq!(rows.len(), 8 * 121);
    let (h, rows) = csv(&out.join("stability.csv"));
    assert_eq!(
        h,
        [
            "mach",
            "cm_alpha_per_rad",
            "cn_alpha_per_rad",
            "static_margin_m",
            "stable_trims",
            "unstable_trims"
        ]
    );
    assert_eq!(rows.len(), 2);
    // sara.toml flies the paper's linear law: x_cp − x_cg = 0.363 m, trims at 0 (stable) and
    // 180° (unstable).
    let margin: f64 = rows[0][3].parse().unwrap();
    assert!((margin - 0.363).abs() < 1e-6, "{margin}");
    let (_, trims) = csv(&out.join("trims.csv"));
    let t: Vec<(&str, &str)> = trims
        .iter()
        .filter(|r| r[0] == "2.0")
        .map(|r| (r[1].as_str(), r[2].as_str()))
        .collect();
    assert_eq!(t, [("0.0", "1"), ("180.0", "0")]);
    for stem in ["axial", "normal", "moment", "damping"] {
        for x in ["alpha", "mach"] {
            assert!(
                out.join(format!("plots/{stem}_vs_{x}.svg")).is_file(),
                "{stem} {x}"
            );
        }
    }
    assert!(out.join("plots/trims.svg").is_file());
    assert!(out.join("plots/static_margin.svg").is_file());
    assert!(!out.join("plots/trims.png").exists(), "--plots svg");
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("static margin"), "{table}");
    assert_eq!(table.lines().count(), 2 + 2, "{table}");
}

#[test]
fn aero_rejects_a_bad_mach_and_a_scenario_without_aerodynamics() {
    let o = sarasim(&["aero", SARA, "--mach", "2,0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--mach"));
    let dir = scratch("aero-none");
    let path = dir.join("no-aero.toml");
    let text = std::fs::read_to_string(SARA).unwrap();
    // sara.toml without its [aero] tables (and the phases that need them)
    let kept: String = text
        .split("\n[")
        .filter(|section| {
            !["aero", "entry", "stabilization", "descent", "parachutes"]
                .iter()
                .any(|name| section.starts_with(name))
        })
        .collect::<Vec<_>>()
        .join("\n[");
    std::fs::write(&path, kept).unwrap();
    let o = sarasim(&["aero", path.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("no aerodynamic model"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
