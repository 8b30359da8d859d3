//! US Standard Atmosphere 1976 against the reference table of docs/references.md §2 (the copy in
//! `tests/data/us1976-reference.csv`), at the tolerances of docs/validation.md ("Atmosphere
//! and gravity"), and the paper's eq 16 at its reference altitude.

use super::{Check, row};
use crate::atmosphere::{Atmosphere, Exponential, Us1976};

const SECTION: &str = "Atmosphere and gravity";
const REFERENCE_CSV: &str = include_str!("../../tests/data/us1976-reference.csv");

/// (altitude km, [T, p, ρ]) rows of the reference table.
fn rows() -> Vec<(f64, [f64; 3])> {
    REFERENCE_CSV
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("altitude_km") && !l.trim().is_empty())
        .filter_map(|l| {
            let f: Vec<f64> = l
                .split(',')
                .take(4)
                .map(|s| s.trim().parse().unwrap_or(f64::NAN))
                .collect();
            (f.len() == 4).then(|| (f[0], [f[1], f[2], f[3]]))
        })
        .collect()
}

/// Largest relative error of T, p, ρ over the rows `select` keeps, with where it occurs.
fn worst(select: impl Fn(f64) -> bool) -> (f64, f64, usize) {
    let air = Us1976::new();
    let mut worst = (0.0, f64::NAN, 0);
    for (z_km, reference) in rows().into_iter().filter(|r| select(r.0)) {
        let s = air.at(z_km * 1e3);
        let got = [s.temperature_k, s.pressure_pa, s.density_kg_m3];
        for k in 0..3 {
            let err = (got[k] / reference[k] - 1.0).abs();
            // A NaN error (a missing value) is the worst of all.
            if err.is_nan() || err > worst.0 {
                worst = (err, z_km, k);
            }
        }
    }
    worst
}

pub(super) fn checks(out: &mut Vec<Check>) {
    const NAMES: [&str; 3] = ["T", "p", "ρ"];
    type Group<'a> = (&'static str, &'a str, &'a str, f64, &'a dyn Fn(f64) -> bool);
    let groups: [Group<'_>; 3] = [
        (
            "atmosphere.us76_layers",
            "US76 below 86 km (9 rows; exact layer equations): T, p, ρ",
            "5e-6 relative",
            5e-6,
            &|z| z < 86.0,
        ),
        (
            "atmosphere.us76_nodes",
            "US76 at 86 km and the node rows 100, 150, 500, 1000 km: T, p, ρ",
            "1e-4 relative",
            1e-4,
            &|z| [86.0, 100.0, 150.0, 500.0, 1000.0].contains(&z),
        ),
        (
            "atmosphere.us76_between_nodes",
            "US76 at 90, 110, 120 km (official table, between nodes): T, p, ρ",
            "0.75 % (Hermite interpolation)",
            7.5e-3,
            &|z| [90.0, 110.0, 120.0].contains(&z),
        ),
    ];
    for (id, claim, tolerance, tol, select) in groups {
        let (err, z, k) = worst(select);
        out.push(row::analytic(
            id,
            SECTION,
            claim,
            "docs/references.md §2 table",
            format!("worst {err:.1e} ({} at {z} km)", NAMES[k]),
            tolerance,
            err,
            tol,
        ));
    }
    // Paper eq 16 at H*: ρ(H*) = ρ*; the exact-at-45-km constructor against US76.
    let exact = Exponential::exact_at_45km();
    let us = Us1976::new().density_kg_m3(45e3);
    let err = (exact.density_kg_m3(45e3) / us - 1.0).abs();
    out.push(row::analytic(
        "atmosphere.eq16_reference",
        SECTION,
        "eq 16 with ρ* = ρ_US76(45 km): ρ(H*) against US76",
        format!("{us:.5e} kg/m³"),
        format!("{:.5e} kg/m³", exact.density_kg_m3(45e3)),
        "2e-4 (ρ* printed with 4 digits)",
        err,
        2e-4,
    ));
}
