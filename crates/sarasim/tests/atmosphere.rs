//! Atmosphere models against independent references.
//!
//! - US76 against the reference table of docs/references.md §2 (copied into
//!   `tests/data/us1976-reference.csv`, compiled in with `include_str!`): every row, every
//!   quantity, at the tolerances stated and justified in docs/validation.md.
//! - Structural properties: continuity at every layer and segment boundary, monotonic
//!   density, the density fast path equal to the full lookup, out-of-range behaviour.
//! - The exponential model (paper eq 16): ρ* at H*, the scale height, hydrostatic balance,
//!   and the least-squares fits of docs/references.md recomputed from US76.

use sarasim::atmosphere::us1976::{self, R_AIR_J_KG_K, R_STAR_J_KMOL_K};
use sarasim::atmosphere::{Atmosphere, AtmosphereModel, AtmosphereState, Exponential, Us1976};

const REFERENCE_CSV: &str = include_str!("data/us1976-reference.csv");

/// One reference row; `None` where the standard defines no value.
struct Row {
    z_km: f64,
    /// (value, text as printed) for T, p, ρ, a, μ.
    cells: [Option<(f64, String)>; 5],
}

fn reference_rows() -> Vec<Row> {
    let mut rows = Vec::new();
    for line in REFERENCE_CSV.lines() {
        if line.starts_with('#') || line.starts_with("altitude_km") || line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), 6, "malformed reference line: {line}");
        let cell = |s: &str| -> Option<(f64, String)> {
            let s = s.trim();
            (!s.is_empty()).then(|| (s.parse().expect("reference number"), s.to_string()))
        };
        rows.push(Row {
            z_km: fields[0].parse().expect("altitude"),
            cells: [
                cell(fields[1]),
                cell(fields[2]),
                cell(fields[3]),
                cell(fields[4]),
                cell(fields[5]),
            ],
        });
    }
    rows
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

fn quantities(s: &AtmosphereState) -> [f64; 5] {
    [
        s.temperature_k,
        s.pressure_pa,
        s.density_kg_m3,
        s.sound_speed_m_s,
        s.viscosity_pa_s,
    ]
}

const NAMES: [&str; 5] = ["T", "p", "rho", "a", "mu"];

#[test]
fn reference_table_has_every_row_of_the_references() {
    let z: Vec<f64> = reference_rows().iter().map(|r| r.z_km).collect();
    let expected = [
        0.0, 1.0, 5.0, 11.0, 20.0, 32.0, 47.0, 51.0, 71.0, 86.0, 90.0, 100.0, 110.0, 120.0, 150.0,
        500.0, 1000.0,
    ];
    assert_eq!(z, expected);
}

/// Below 86 km the layer equations are exact, so the only error is the rounding of the
/// printed reference: T, p, ρ, a have 6 significant digits (half a unit ≤ 4e-6 relative),
/// hence 5e-6; μ has 5 (half a unit ≤ 3.5e-5), hence 5e-5. Both inside the required 1e-4.
#[test]
fn layer_equations_match_reference_rows_below_86km() {
    let air = Us1976::new();
    let tolerance = [5e-6, 5e-6, 5e-6, 5e-6, 5e-5];
    for row in reference_rows().iter().filter(|r| r.z_km < 86.0) {
        let got = quantities(&air.at(row.z_km * 1e3));
        for (k, cell) in row.cells.iter().enumerate() {
            let (want, _) = cell.as_ref().expect("all quantities defined below 86 km");
            let err = rel(got[k], *want);
            assert!(
                err < tolerance[k],
                "{} at {} km: {} vs {want} ({err:.1e})",
                NAMES[k],
                row.z_km,
                got[k]
            );
        }
    }
}

/// The pitfall of docs/references.md: 11 km geometric is 10.981 km' geopotential, still in layer 0.
#[test]
fn eleven_km_geometric_is_below_the_tropopause() {
    let air = Us1976::new();
    assert!((us1976::geopotential_altitude_m(11_000.0) - 10_981.0).abs() < 0.5);
    assert!((air.at(11_000.0).temperature_k - 216.774).abs() < 1e-3);
    // The tropopause is at 11 km' = 11.019 km geometric.
    let z_tropopause_m: f64 = 6_356_766.0 * 11_000.0 / (6_356_766.0 - 11_000.0);
    assert!((z_tropopause_m - 11_019.07).abs() < 0.01);
    assert!((air.at(z_tropopause_m).temperature_k - 216.65).abs() < 1e-9);
}

/// 86 km: T (kinetic, with M/M₀ = 0.999579), p, ρ and a to 1e-4.
///
/// μ: the reference row (1.2533e-5) is Sutherland's law evaluated with the molecular-scale
/// temperature T_M = 186.946 K; sarasim evaluates it, as the standard's formula says, with the
/// kinetic temperature T = 186.867 K. The two differ by (3/2 − T/(T+S))·(T_M − T)/T = 3.66e-4.
/// The test pins exactly that offset (to 5e-5, the rounding of the printed 1.2533e-5)
/// instead of widening a tolerance.
#[test]
fn layer_equations_match_reference_row_at_86km() {
    let air = Us1976::new();
    let rows = reference_rows();
    let row = rows
        .iter()
        .find(|r| (r.z_km - 86.0).abs() < 1e-9)
        .expect("86 km row");
    let got = quantities(&air.at(86_000.0));
    for k in 0..4 {
        let (want, _) = row.cells[k].as_ref().expect("defined at 86 km");
        assert!(
            rel(got[k], *want) < 1e-4,
            "{} at 86 km: {} vs {want}",
            NAMES[k],
            got[k]
        );
    }
    assert!((air.at(86_000.0).temperature_k - 186.8673).abs() < 2e-4);
    let (mu_ref, _) = row.cells[4].as_ref().expect("mu at 86 km");
    let t = 186.8673;
    let t_m = 186.946;
    let s = 110.4;
    let predicted = (1.5 - t / (t + s)) * (t_m - t) / t;
    assert!((1.0 - got[4] / mu_ref - predicted).abs() < 5e-5);
    // And the row itself is Sutherland(T_M) to its printed precision.
    assert!(rel(us1976::sutherland_viscosity_pa_s(t_m), *mu_ref) < 5e-5);
}

/// Rows that are node-table values (100, 150, 500, 1000 km): to 1e-4. The 500 km row
/// prints p = 3.0236e-7 and ρ = 5.215e-13 where the node has 3.0235e-7 and 5.2148e-13
/// (3.3e-5 and 3.8e-5 apart, rounding), hence 1e-4 rather than tighter.
#[test]
fn node_rows_above_86km_match_to_1e_4() {
    let air = Us1976::new();
    for row in reference_rows()
        .iter()
        .filter(|r| [100.0, 150.0, 500.0, 1000.0].contains(&r.z_km))
    {
        let got = quantities(&air.at(row.z_km * 1e3));
        for k in 0..3 {
            let (want, _) = row.cells[k].as_ref().expect("T, p, rho defined");
            assert!(
                rel(got[k], *want) < 1e-4,
                "{} at {} km: {} vs {want}",
                NAMES[k],
                row.z_km,
                got[k]
            );
        }
        assert!(row.cells[3].is_none() && row.cells[4].is_none());
    }
}

/// Rows of the official table between nodes (90, 110, 120 km): T from the standard's formula
/// to 1e-4; p and ρ within the cubic-Hermite interpolation error, which docs/references.md bounds by
/// 0.7 % (measured here: 0.70 % for ρ at 90 km, 0.64 % for p at 110 km). Tolerance 0.75 %.
#[test]
fn hermite_rows_between_nodes_match_within_interpolation_error() {
    let air = Us1976::new();
    let mut worst: f64 = 0.0;
    for row in reference_rows()
        .iter()
        .filter(|r| [90.0, 110.0, 120.0].contains(&r.z_km))
    {
        let got = quantities(&air.at(row.z_km * 1e3));
        let (t, _) = row.cells[0].as_ref().expect("T");
        assert!(rel(got[0], *t) < 1e-4, "T at {} km: {}", row.z_km, got[0]);
        for k in 1..3 {
            let (want, _) = row.cells[k].as_ref().expect("p, rho");
            let err = rel(got[k], *want);
            worst = worst.max(err);
            assert!(
                err < 7.5e-3,
                "{} at {} km: {} vs {want}",
                NAMES[k],
                row.z_km,
                got[k]
            );
        }
    }
    // The bound is not vacuous: the interpolation error really is of that size.
    assert!(worst > 5e-3, "worst Hermite error {worst:.2e}");
}

/// The pitfall of docs/references.md: the PyPI package `ussa1976` 0.3.4 deviates from the official
/// values by ≈ +1 % (120 km), +2.5 % (150 km) and +6.7 % (500 km) in ρ. Those numbers are
/// not the standard, and this implementation must not agree with them.
#[test]
fn ussa1976_pypi_deviations_are_not_the_standard() {
    let air = Us1976::new();
    for (z_km, official, deviation) in [(150.0, 2.0752e-9, 0.025), (500.0, 5.215e-13, 0.067)] {
        let rho = air.density_kg_m3(z_km * 1e3);
        assert!(rel(rho, official) < 1e-4);
        assert!(rel(rho, official * (1.0 + deviation)) > 0.02);
    }
}

/// The node table, the temperature formulas and the equation of state together imply the
/// mean molecular weight M = ρ R* T/p. It must match the standard's tabulated M (Table I,
/// 4 digits): 28.40 at 100 km, 21.30 at 200 km, 3.94 at 1000 km, and 28.9522 = 0.999579 M₀
/// at 86 km. An independent consistency check of the three inputs above 86 km.
#[test]
fn implied_molecular_weight_matches_the_standard_above_86km() {
    let air = Us1976::new();
    for (z_km, m_published, tol) in [
        (86.0, 28.9644 * 0.999579, 1e-5),
        (100.0, 28.40, 2e-4),
        (200.0, 21.30, 2e-4),
        (1000.0, 3.94, 2e-3),
    ] {
        let s = air.at(z_km * 1e3);
        let m = s.density_kg_m3 * R_STAR_J_KMOL_K * s.temperature_k / s.pressure_pa;
        assert!(
            rel(m, m_published) < tol,
            "M at {z_km} km: {m} vs {m_published}"
        );
    }
}

fn layer_base_geometric_m(h_km: f64) -> f64 {
    let r0 = 6_356_766.0;
    r0 * h_km * 1e3 / (r0 - h_km * 1e3)
}

/// T, p, ρ, a, μ and λ are continuous across every layer base (the layer chain) and across
/// 86 km (layer equations → node table): over ±10 µm the natural change is ≤ 3e-9, a jump
/// in a base pressure or temperature would show far above the 1e-8 tolerance. Exception:
/// at 86 km the kinetic temperature (and with it μ and λ) steps by 5e-7 relative, because
/// the standard rounds T_M·0.999579 = 186.86720 K to 186.8673 K; tolerance 1e-6 there.
#[test]
fn properties_are_continuous_at_layer_boundaries_and_at_86km() {
    let air = Us1976::new();
    let mut joints: Vec<f64> = [11.0, 20.0, 32.0, 47.0, 51.0, 71.0]
        .iter()
        .map(|&h| layer_base_geometric_m(h))
        .collect();
    joints.push(86_000.0);
    for z in joints {
        let below = air.at(z - 1e-5);
        let above = air.at(z + 1e-5);
        let (b, a) = (quantities(&below), quantities(&above));
        let t_tol = if (z - 86_000.0).abs() < 1e-6 {
            1e-6
        } else {
            1e-8
        };
        let tol = [t_tol, 1e-8, 1e-8, 1e-8, t_tol];
        for k in 0..5 {
            assert!(
                rel(b[k], a[k]) < tol[k],
                "{} jumps at {z} m: {} vs {}",
                NAMES[k],
                b[k],
                a[k]
            );
        }
        assert!(rel(below.mean_free_path_m, above.mean_free_path_m) < t_tol);
    }
}

/// The kinetic temperature formulas join at 91, 110 and 120 km (the standard's constants are
/// rounded: the 110 km joint is off by 2.7e-4 K = 1.1e-6), and T joins 186.8673 K at 86 km
/// (the 0.999579 M/M₀ rounding: 5e-7).
#[test]
fn kinetic_temperature_is_continuous_at_the_segment_joints() {
    let air = Us1976::new();
    for z in [86_000.0, 91_000.0, 110_000.0, 120_000.0] {
        let b = air.at(z - 1e-3).temperature_k;
        let a = air.at(z + 1e-3).temperature_k;
        assert!(rel(b, a) < 2e-6, "T jumps at {z} m: {b} vs {a}");
    }
}

/// Hermite interpolation is C¹: values and slopes of ln ρ are continuous at every node.
#[test]
fn density_is_smooth_at_the_nodes() {
    let air = Us1976::new();
    let nodes_km = [
        93.0, 100.0, 107.0, 114.0, 121.0, 128.0, 135.0, 142.0, 150.0, 160.0, 170.0, 180.0, 190.0,
        200.0, 220.0, 260.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0, 900.0, 1000.0,
    ];
    let ln_rho = |z_m: f64| air.density_kg_m3(z_m).ln();
    for z_km in nodes_km {
        let z = z_km * 1e3;
        let h = 1.0; // m
        let left = (ln_rho(z) - ln_rho(z - h)) / h;
        let right = (ln_rho(z + h) - ln_rho(z)) / h;
        assert!(
            (left - right).abs() < 1e-3 * left.abs(),
            "slope jumps at {z_km} km"
        );
    }
}

/// A dense sweep: density (and pressure) strictly decrease from −5 to 1200 km.
#[test]
fn density_decreases_monotonically_from_minus_5_to_1200km() {
    let air = Us1976::new();
    let mut prev = air.at(-5_000.0);
    let mut z = -5_000.0;
    while z < 1_200_000.0 {
        z += 10.0;
        let s = air.at(z);
        assert!(
            s.density_kg_m3 < prev.density_kg_m3,
            "rho not decreasing at {z} m"
        );
        assert!(
            s.pressure_pa < prev.pressure_pa,
            "p not decreasing at {z} m"
        );
        assert!(s.density_kg_m3 > 0.0 && s.temperature_k > 0.0 && s.sound_speed_m_s > 0.0);
        prev = s;
    }
}

/// The fast density path is bit-identical to the full lookup everywhere.
#[test]
fn density_fast_path_equals_full_lookup() {
    let air = Us1976::new();
    let model = AtmosphereModel::Us1976(Us1976::new());
    let mut z = -6_000.0;
    while z < 1_100_000.0 {
        let full = air.at(z).density_kg_m3;
        assert_eq!(air.density_kg_m3(z).to_bits(), full.to_bits(), "at {z} m");
        assert_eq!(model.density_kg_m3(z).to_bits(), full.to_bits());
        z += 137.0;
    }
}

/// Mean free path: the standard's sea-level value 6.6328e-8 m (Table I) to 1e-4, and
/// λ ∝ T/p (kinetic theory at fixed σ) at every reference altitude.
#[test]
fn mean_free_path_matches_the_standard() {
    let air = Us1976::new();
    let sea = air.at(0.0);
    assert!(
        rel(sea.mean_free_path_m, 6.6328e-8) < 1e-4,
        "{}",
        sea.mean_free_path_m
    );
    for z_km in [11.0, 47.0, 86.0, 100.0, 120.0, 500.0] {
        let s = air.at(z_km * 1e3);
        let scaled = sea.mean_free_path_m
            * (s.temperature_k / sea.temperature_k)
            * (sea.pressure_pa / s.pressure_pa);
        assert!(rel(s.mean_free_path_m, scaled) < 1e-12, "{z_km} km");
    }
    // Order of magnitude at 100 km (≈ 0.14 m): the Knudsen number of a 1 m capsule is ≈ 0.1.
    let l100 = air.at(100_000.0).mean_free_path_m;
    assert!(l100 > 0.13 && l100 < 0.15, "{l100}");
}

/// The extension above 86 km: a = √(γ p/ρ) equals √(γ R T_M) below 86 km (so it is the
/// standard's definition there), and above 86 km lies between the value for sea-level
/// composition √(γ R T) and the value for the lighter real mixture (M < M₀ raises a).
#[test]
fn sound_speed_extension_above_86km_is_consistent() {
    let air = Us1976::new();
    for z_km in [0.0, 20.0, 50.0, 80.0, 86.0] {
        let s = air.at(z_km * 1e3);
        assert!(
            rel(
                s.sound_speed_m_s,
                (1.4 * s.pressure_pa / s.density_kg_m3).sqrt()
            ) < 1e-12
        );
    }
    for z_km in [90.0, 100.0, 120.0, 150.0, 300.0, 1000.0] {
        let s = air.at(z_km * 1e3);
        let sea_composition = (1.4 * R_AIR_J_KG_K * s.temperature_k).sqrt();
        assert!(s.sound_speed_m_s.is_finite());
        // Above 100 km M < M₀, so a exceeds the sea-level-composition value.
        if z_km >= 100.0 {
            assert!(s.sound_speed_m_s > sea_composition, "{z_km} km");
        } else {
            assert!(rel(s.sound_speed_m_s, sea_composition) < 1e-2, "{z_km} km");
        }
        assert!(
            rel(
                s.viscosity_pa_s,
                us1976::sutherland_viscosity_pa_s(s.temperature_k)
            ) < 1e-15
        );
    }
}

#[test]
fn nan_altitude_gives_nan_everywhere() {
    for model in [
        AtmosphereModel::Us1976(Us1976::new()),
        AtmosphereModel::Exponential(Exponential::paper_fit_20_80km()),
    ] {
        let s = model.at(f64::NAN);
        for q in quantities(&s) {
            assert!(q.is_nan());
        }
        assert!(s.mean_free_path_m.is_nan());
        assert!(model.density_kg_m3(f64::NAN).is_nan());
    }
}

/// Below −5 km the −5 km state (clamp); −5 km itself is layer 0 extended:
/// H = −5.0039 km', T = 288.15 + 6.5·5.0039 = 320.676 K.
#[test]
fn below_minus_5km_is_clamped_to_minus_5km() {
    let air = Us1976::new();
    let bottom = air.at(-5_000.0);
    assert!((bottom.temperature_k - 320.676).abs() < 1e-3);
    assert_eq!(air.at(-7_000.0), bottom);
    assert_eq!(air.at(f64::NEG_INFINITY), bottom);
    assert_eq!(
        air.density_kg_m3(-1e9).to_bits(),
        bottom.density_kg_m3.to_bits()
    );
}

/// Above 1000 km: ln p and ln ρ continue with the 1000 km slopes, T → 1000 K, a is held;
/// +∞ gives zero density and pressure and an infinite mean free path, never NaN.
#[test]
fn above_1000km_extrapolates_with_the_last_node_slopes() {
    let air = Us1976::new();
    let top = air.at(1_000_000.0);
    let above = air.at(1_100_000.0);
    assert!(
        rel(
            above.density_kg_m3,
            top.density_kg_m3 * (-0.004227f64 * 100.0).exp()
        ) < 1e-12
    );
    assert!(
        rel(
            above.pressure_pa,
            top.pressure_pa * (-0.003612f64 * 100.0).exp()
        ) < 1e-12
    );
    assert!((above.temperature_k - 1000.0).abs() < 1e-3);
    assert!(rel(above.sound_speed_m_s, top.sound_speed_m_s) < 1e-12);
    let inf = air.at(f64::INFINITY);
    assert_eq!(inf.density_kg_m3.to_bits(), 0.0f64.to_bits());
    assert_eq!(inf.pressure_pa.to_bits(), 0.0f64.to_bits());
    assert!(inf.mean_free_path_m.is_infinite());
    assert!(inf.temperature_k.is_finite() && inf.sound_speed_m_s.is_finite());
    assert!(inf.viscosity_pa_s.is_finite());
}

// ----- exponential model (paper eq 16) -----

#[test]
fn exponential_equals_reference_density_at_reference_altitude() {
    for m in [
        Exponential::paper_fit_20_80km(),
        Exponential::paper_fit_0_100km(),
        Exponential::exact_at_45km(),
    ] {
        assert!(rel(m.density_kg_m3(45_000.0), m.reference_density_kg_m3) < 1e-15);
    }
    let exact = Exponential::exact_at_45km();
    assert!(
        rel(
            exact.density_kg_m3(45_000.0),
            Us1976::new().density_kg_m3(45_000.0)
        ) < 2e-4
    );
}

#[test]
fn exponential_falls_by_e_over_one_scale_height() {
    let m = Exponential::paper_fit_20_80km();
    assert!((m.scale_height_m() - 7_310.0).abs() < 1.0);
    let h0 = 60_000.0;
    let ratio = m.density_kg_m3(h0 + m.scale_height_m()) / m.density_kg_m3(h0);
    assert!(rel(ratio, (-1.0f64).exp()) < 1e-12);
    assert!((Exponential::paper_fit_0_100km().scale_height_m() - 6_960.0).abs() < 5.0);
}

/// The default temperature makes the isothermal atmosphere hydrostatic: dp/dH = −ρ g₀.
/// For the 20-80 km fit that temperature is 249.7 K and a = 316.8 m/s.
#[test]
fn exponential_isothermal_atmosphere_is_hydrostatic() {
    let m = Exponential::paper_fit_20_80km();
    assert!((m.temperature_k - 249.7).abs() < 0.1);
    for h in [20_000.0, 45_000.0, 80_000.0] {
        let dh = 1.0;
        let dpdh = (m.at(h + dh).pressure_pa - m.at(h - dh).pressure_pa) / (2.0 * dh);
        assert!(rel(dpdh, -m.density_kg_m3(h) * 9.80665) < 1e-7);
    }
    let a = m.at(50_000.0).sound_speed_m_s;
    assert!((a - (1.4 * R_AIR_J_KG_K * m.temperature_k).sqrt()).abs() < 1e-12);
    assert!((a - 316.8).abs() < 0.1);
    let warm = m.clone().with_temperature_k(250.0);
    assert!((warm.at(50_000.0).temperature_k - 250.0).abs() < 1e-12);
    assert_eq!(
        warm.density_kg_m3(50_000.0).to_bits(),
        m.density_kg_m3(50_000.0).to_bits()
    );
}

/// Least squares of ln ρ_US76 against H on a 1 km grid reproduce the constants that
/// docs/references.md lists, to one unit of the last digit it prints (ρ* 1e-5 kg/m³, γ 1e-4 /km;
/// the 0-100 km fit includes 86-100 km, where the result depends on the interpolation
/// between nodes: 0.14365 /km here).
#[test]
fn exponential_fits_are_least_squares_fits_of_us1976() {
    let air = Us1976::new();
    for (lo, hi, fit) in [
        (20, 80, Exponential::paper_fit_20_80km()),
        (0, 100, Exponential::paper_fit_0_100km()),
    ] {
        let xs: Vec<f64> = (lo..=hi).map(|k| k as f64).collect();
        let ys: Vec<f64> = xs.iter().map(|z| air.density_kg_m3(z * 1e3).ln()).collect();
        let n = xs.len() as f64;
        let mx = xs.iter().sum::<f64>() / n;
        let my = ys.iter().sum::<f64>() / n;
        let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
        let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
        let slope_1_km = sxy / sxx;
        let rho45 = (my + slope_1_km * (45.0 - mx)).exp();
        let gamma_1_km = fit.inverse_scale_height_1_m * 1e3;
        assert!(
            (-slope_1_km - gamma_1_km).abs() < 1e-4,
            "{lo}-{hi}: γ = {}",
            -slope_1_km
        );
        assert!(
            (rho45 - fit.reference_density_kg_m3).abs() < 1e-5,
            "{lo}-{hi}: ρ* = {rho45}"
        );
    }
}
