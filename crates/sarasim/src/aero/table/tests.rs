//! Unit tests of `table`.

use super::*;
use std::f64::consts::PI;

/// Piecewise-bilinear data: bilinear in every cell of a grid that has a node at α = 90°.
fn tent(alpha_deg: f64) -> f64 {
    if alpha_deg <= 90.0 {
        alpha_deg / 90.0
    } else {
        (180.0 - alpha_deg) / 90.0
    }
}
fn exact(alpha_deg: f64, mach: f64) -> AeroCoefficients {
    AeroCoefficients {
        axial: 1.0 + 0.01 * alpha_deg + 0.2 * mach - 0.003 * alpha_deg * mach,
        normal: tent(alpha_deg) * (1.0 + 0.1 * mach),
        moment: -0.5 * tent(alpha_deg) * (2.0 - 0.05 * mach),
    }
}
const ALPHAS: [f64; 8] = [0.0, 10.0, 30.0, 45.0, 90.0, 120.0, 150.0, 180.0];
const MACHS: [f64; 4] = [0.5, 1.0, 3.0, 10.0];

fn csv_text() -> String {
    let mut s = String::from("# test table\nmach, alpha_deg, c_m, c_a, c_n\n");
    // Rows in a scrambled order: the parser must not care.
    for a in ALPHAS.iter().rev() {
        for m in MACHS {
            let c = exact(*a, m);
            s.push_str(&format!("{m},{a},{},{},{}\n", c.moment, c.axial, c.normal));
        }
    }
    s
}

fn close(a: AeroCoefficients, b: AeroCoefficients, tol: f64) -> bool {
    (a.axial - b.axial).abs() <= tol
        && (a.normal - b.normal).abs() <= tol
        && (a.moment - b.moment).abs() <= tol
}

#[test]
fn bilinear_interpolation_is_exact_on_bilinear_data() {
    let t = Table::from_csv_str(&csv_text()).unwrap();
    for k in 0..200 {
        let a = 180.0 * ((k as f64 * 0.618_034) % 1.0);
        let m = 0.5 + 9.5 * ((k as f64 * 0.414_214) % 1.0);
        let got = t.coefficients(a.to_radians(), m);
        assert!(close(got, exact(a, m), 1e-12), "a={a} m={m}: {got:?}");
    }
    // At the nodes too.
    for a in ALPHAS {
        for m in MACHS {
            assert!(close(t.coefficients(a.to_radians(), m), exact(a, m), 1e-12));
        }
    }
}

#[test]
fn negative_alpha_mirrors_odd_coefficients() {
    let t = Table::from_csv_str(&csv_text()).unwrap();
    for a_deg in [3.0_f64, 37.0, 90.0, 133.0, 179.0] {
        let p = t.coefficients(a_deg.to_radians(), 2.0);
        let n = t.coefficients(-a_deg.to_radians(), 2.0);
        assert!((p.axial - n.axial).abs() < 1e-12);
        assert!((p.normal + n.normal).abs() < 1e-12);
        assert!((p.moment + n.moment).abs() < 1e-12);
        // Wrapping: α + 2π is α; 360° − α is −α.
        let w = t.coefficients(a_deg.to_radians() + 2.0 * PI, 2.0);
        assert!(close(w, p, 1e-12));
        let r = t.coefficients((360.0 - a_deg).to_radians(), 2.0);
        assert!(close(r, n, 1e-12));
    }
    // Continuity through ±180°.
    let a = t.coefficients(PI - 1e-9, 2.0);
    let b = t.coefficients(-PI + 1e-9, 2.0);
    assert!(close(a, b, 1e-8));
}

#[test]
fn mach_outside_grid_clamps_or_errors_per_policy() {
    let t = Table::from_csv_str(&csv_text()).unwrap();
    let a = 0.3;
    assert!(close(t.coefficients(a, 0.1), t.coefficients(a, 0.5), 0.0));
    assert!(close(t.coefficients(a, 40.0), t.coefficients(a, 10.0), 0.0));
    assert!(t.try_coefficients(a, 0.1).is_ok());
    let strict = t.clone().with_mach_policy(MachPolicy::Error);
    let e = strict.try_coefficients(a, 0.1).unwrap_err();
    assert!((e.min - 0.5).abs() < 1e-15 && (e.max - 10.0).abs() < 1e-15);
    assert!(e.to_string().contains("outside"));
    assert!(strict.try_coefficients(a, 12.0).is_err());
    assert!(strict.try_coefficients(a, f64::NAN).is_err());
    assert!(strict.try_coefficients(a, 10.0).is_ok());
    // The AeroModel impl still clamps.
    assert!(close(
        strict.coefficients(a, 0.1),
        t.coefficients(a, 0.5),
        0.0
    ));
}

#[test]
fn csv_round_trip_preserves_the_table() {
    let t = Table::from_csv_str(&csv_text()).unwrap();
    let mut out = Vec::new();
    t.write_csv(&mut out, &["made by a test".into()]).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert!(text.starts_with("# made by a test\nalpha_deg,mach,c_a,c_n,c_m\n"));
    let back = Table::from_reader(text.as_bytes()).unwrap();
    assert_eq!(back, t);
}

#[test]
fn single_mach_table_is_constant_in_mach() {
    let text = "alpha_deg,mach,c_a,c_n,c_m\n0,2,1.0,0,0\n90,2,0.5,1.0,-0.2\n180,2,-1,0,0\n";
    let t = Table::from_csv_str(text).unwrap();
    let c = t.coefficients(45f64.to_radians(), 7.0);
    assert!(close(
        c,
        AeroCoefficients {
            axial: 0.75,
            normal: 0.5,
            moment: -0.1
        },
        1e-12
    ));
}

fn err(text: &str) -> TableError {
    Table::from_csv_str(text).unwrap_err()
}

#[test]
fn bad_tables_are_rejected_naming_line_and_column() {
    let h = "alpha_deg,mach,c_a,c_n,c_m\n";
    let e = err(&format!("{h}0,1,1,0,0\n90,1,x,1,0\n180,1,1,0,0\n"));
    assert_eq!((e.line, e.column.as_deref()), (Some(3), Some("c_a")));
    assert!(
        e.to_string()
            .starts_with("line 3, column `c_a`: not a number")
    );
    let e = err(&format!("{h}0,1,1,0,0\n90,1,1,NaN,0\n180,1,1,0,0\n"));
    assert_eq!((e.line, e.column.as_deref()), (Some(3), Some("c_n")));
    let e = err(&format!("{h}0,1,1,0,0\n190,1,1,0,0\n"));
    assert_eq!((e.line, e.column.as_deref()), (Some(3), Some("alpha_deg")));
    let e = err(&format!("{h}0,1,1,0,0\n180,-1,1,0,0\n"));
    assert_eq!((e.line, e.column.as_deref()), (Some(3), Some("mach")));
    let e = err(&format!("{h}0,1,1,0\n"));
    assert_eq!(e.line, Some(2));
    let e = err("alpha_deg,mach,c_a,c_n,c_x\n");
    assert_eq!((e.line, e.column.as_deref()), (Some(1), Some("c_x")));
    let e = err("alpha_deg,mach,c_a,c_n\n");
    assert_eq!(e.column.as_deref(), Some("c_m"));
    let e = err("alpha_deg,mach,c_a,c_n,c_n,c_m\n");
    assert!(e.message.contains("twice"));
    // Duplicate and missing nodes.
    let e = err(&format!("{h}0,1,1,0,0\n180,1,1,0,0\n# c\n0,1,2,0,0\n"));
    assert_eq!(e.line, Some(5));
    assert!(e.message.contains("duplicates line 2"));
    let e = err(&format!("{h}0,1,1,0,0\n180,1,1,0,0\n0,2,1,0,0\n"));
    assert!(e.message.contains("alpha_deg = 180, mach = 2"));
    // Grid not covering 0..180.
    let e = err(&format!("{h}0,1,1,0,0\n90,1,1,0,0\n"));
    assert!(e.message.contains("0 to 180"));
    // Near-duplicate grid values.
    let e = err(&format!(
        "{h}0,1,1,0,0\n90,1,1,1,0\n90.0000000001,1,1,1,0\n180,1,1,0,0\n"
    ));
    assert_eq!(e.column.as_deref(), Some("alpha_deg"));
    // Normal force at the axis.
    let e = err(&format!("{h}0,1,1,0.1,0\n180,1,1,0,0\n"));
    assert_eq!((e.line, e.column.as_deref()), (Some(2), Some("c_n")));
    assert!(err("# only a comment\n").message.contains("no header"));
}

#[test]
fn programmatic_grid_must_be_monotonic() {
    let z = AeroCoefficients::default();
    let e = Table::new(
        vec![0.0, 90.0, 45.0, 180.0],
        vec![1.0],
        &[z; 4],
        MachPolicy::Clamp,
    )
    .unwrap_err();
    assert_eq!(e.column.as_deref(), Some("alpha_deg"));
    assert!(e.message.contains("strictly increasing"));
    let e = Table::new(vec![0.0, 180.0], vec![2.0, 1.0], &[z; 4], MachPolicy::Clamp).unwrap_err();
    assert_eq!(e.column.as_deref(), Some("mach"));
    let e = Table::new(vec![0.0, 180.0], vec![1.0], &[z; 3], MachPolicy::Clamp).unwrap_err();
    assert!(e.message.contains("expected 2"));
}

#[test]
fn axis_locates_cells_on_uniform_and_irregular_grids() {
    let u = Axis::new((0..=36).map(|k| 5.0 * k as f64).collect()).unwrap();
    assert!(u.uniform.is_some());
    let g = Axis::new(vec![0.0, 1.0, 3.0, 7.0]).unwrap();
    assert!(g.uniform.is_none());
    for k in 0..=1800 {
        let x = k as f64 * 0.1;
        let (i, t) = u.locate(x);
        assert!((u.points()[i] + t * 5.0 - x).abs() < 1e-9 && (0.0..=1.0).contains(&t));
    }
    assert_eq!(g.locate(2.0), (1, 0.5));
    assert_eq!(g.locate(-1.0), (0, 0.0));
    assert_eq!(g.locate(9.0), (2, 1.0));
    let (i, t) = g.locate(3.0);
    let p = g.points();
    assert!((p[i] + t * (p[i + 1] - p[i]) - 3.0).abs() < 1e-15);
}

/// A table of smooth coefficients with the body's symmetry on a uniform α grid of `step_deg`:
/// C_A = 1 + 0.3 cos α (even), C_N = 0.8 sin 2α (odd), C_m = −0.2 sin α (odd), at two Mach
/// numbers (the second scaled by 1.5).
fn smooth_table(step_deg: f64, interpolation: Interpolation) -> Table {
    let n = (180.0 / step_deg).round() as usize;
    let alphas: Vec<f64> = (0..=n).map(|k| 180.0 * k as f64 / n as f64).collect();
    let machs = vec![1.0, 5.0];
    let mut values = Vec::new();
    for (j, _) in machs.iter().enumerate() {
        let k = if j == 0 { 1.0 } else { 1.5 };
        for a in &alphas {
            values.push(smooth(a.to_radians(), k));
        }
    }
    Table::new(alphas, machs, &values, MachPolicy::Clamp)
        .unwrap()
        .with_interpolation(interpolation)
}

fn smooth(alpha_rad: f64, k: f64) -> AeroCoefficients {
    AeroCoefficients {
        axial: k * (1.0 + 0.3 * alpha_rad.cos()),
        normal: k * 0.8 * (2.0 * alpha_rad).sin(),
        moment: -k * 0.2 * alpha_rad.sin(),
    }
}

/// Largest error of the table against [`smooth`] over α in (−200°, 200°) at Mach 1.
fn worst_error(t: &Table) -> f64 {
    (0..4001)
        .map(|k| (-200.0 + 400.0 * k as f64 / 4000.0).to_radians())
        .map(|a| {
            let (got, want) = (t.coefficients(a, 1.0), smooth(a, 1.0));
            (got.axial - want.axial)
                .abs()
                .max((got.normal - want.normal).abs())
                .max((got.moment - want.moment).abs())
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_cubics_converge_at_their_orders_and_beat_linear() {
    // Observed order of the largest error from a 10° to a 5° grid to a 2.5° grid: linear 2,
    // the spline 4; the monotone cubic, limited to second order at the extrema (its slopes
    // are set to 0 there), between; each form more accurate than the one before.
    let order = |i: Interpolation| {
        let e: Vec<f64> = [10.0, 5.0, 2.5]
            .iter()
            .map(|s| worst_error(&smooth_table(*s, i)))
            .collect();
        ((e[0] / e[1]).log2(), (e[1] / e[2]).log2(), e[2])
    };
    let (l1, l2, linear) = order(Interpolation::Linear);
    let (m1, m2, monotone) = order(Interpolation::MonotoneCubic);
    let (s1, s2, spline) = order(Interpolation::CubicSpline);
    assert!(
        (l1 - 2.0).abs() < 0.1 && (l2 - 2.0).abs() < 0.1,
        "{l1} {l2}"
    );
    assert!(
        (s1 - 4.0).abs() < 0.2 && (s2 - 4.0).abs() < 0.2,
        "{s1} {s2}"
    );
    assert!(m1 > 1.9 && m2 > 1.9, "{m1} {m2}");
    assert!(
        spline < monotone && monotone < linear,
        "{spline} {monotone} {linear}"
    );
}

/// dC/dα by central differences of half-width `h` (rad) at `alpha_rad`, Mach 1.
fn slope(t: &Table, alpha_rad: f64, h: f64) -> [f64; 3] {
    let (p, m) = (
        t.coefficients(alpha_rad + h, 1.0),
        t.coefficients(alpha_rad - h, 1.0),
    );
    [
        (p.axial - m.axial) / (2.0 * h),
        (p.normal - m.normal) / (2.0 * h),
        (p.moment - m.moment) / (2.0 * h),
    ]
}

#[test]
fn the_cubics_have_continuous_slopes_at_the_nodes_and_across_the_fold() {
    // One-sided slopes just left and right of each node (and of 0° and ±180°, where the
    // folded table meets its mirror image): equal for the cubics, a jump for linear.
    let h = 1e-7;
    let jump = |t: &Table, node_deg: f64| {
        let a = node_deg.to_radians();
        let (l, r) = (slope(t, a - 2.0 * h, h), slope(t, a + 2.0 * h, h));
        (0..3).map(|q| (l[q] - r[q]).abs()).fold(0.0, f64::max)
    };
    let nodes = [-180.0, -20.0, -5.0, 0.0, 5.0, 45.0, 90.0, 175.0, 180.0];
    for i in [Interpolation::MonotoneCubic, Interpolation::CubicSpline] {
        let t = smooth_table(5.0, i);
        for n in nodes {
            assert!(jump(&t, n) < 1e-5, "{i:?} at {n}°: {}", jump(&t, n));
        }
    }
    let linear = smooth_table(5.0, Interpolation::Linear);
    assert!(jump(&linear, 45.0) > 1e-2, "{}", jump(&linear, 45.0));
}

#[test]
fn the_spline_has_a_continuous_curvature_and_the_monotone_cubic_no_overshoot() {
    let h = 1e-4;
    let curvature_jump = |t: &Table, node_deg: f64| {
        let curvature = |a: f64| {
            let (p, c, m) = (
                t.coefficients(a + h, 1.0),
                t.coefficients(a, 1.0),
                t.coefficients(a - h, 1.0),
            );
            (p.normal - 2.0 * c.normal + m.normal) / (h * h)
        };
        let a = node_deg.to_radians();
        (curvature(a - 2.0 * h) - curvature(a + 2.0 * h)).abs()
    };
    // Across a node the smooth curvature changes by |f'''| × 4h ≤ 6.4 × 4e-4 = 2.6e-3.
    let spline = smooth_table(5.0, Interpolation::CubicSpline);
    for n in [0.0, 5.0, 45.0, 180.0] {
        let j = curvature_jump(&spline, n);
        assert!(j < 3e-3, "at {n}°: {j}");
    }
    let monotone = smooth_table(5.0, Interpolation::MonotoneCubic);
    let j = curvature_jump(&monotone, 20.0);
    assert!(j > 3e-2, "the C¹ cubic's curvature jumps at its nodes: {j}");
    // A step in C_N between 40° and 45°: the monotone cubic stays within each cell's end
    // values; the spline rings, as every C² interpolant of a step must.
    let alphas: Vec<f64> = (0..=36).map(|k| 5.0 * k as f64).collect();
    let values: Vec<AeroCoefficients> = alphas
        .iter()
        .map(|a| AeroCoefficients {
            axial: 1.0,
            normal: if *a >= 45.0 && *a <= 135.0 { 1.0 } else { 0.0 },
            moment: 0.0,
        })
        .collect();
    let table = |i| {
        Table::new(alphas.clone(), vec![2.0], &values, MachPolicy::Clamp)
            .unwrap()
            .with_interpolation(i)
    };
    let range = |t: &Table| {
        (0..=1800)
            .map(|k| t.coefficients((0.1 * k as f64).to_radians(), 2.0).normal)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    };
    let (lo, hi) = range(&table(Interpolation::MonotoneCubic));
    assert!(lo >= -1e-15 && hi <= 1.0 + 1e-15, "{lo} {hi}");
    let (lo, hi) = range(&table(Interpolation::CubicSpline));
    assert!(lo < -0.01 && hi > 1.01, "{lo} {hi}");
}

#[test]
fn the_cubics_reproduce_data_linear_in_alpha_and_the_nodes() {
    // C_A linear in α: every cubic cell whose neighbours are linear too is exact (the even
    // symmetry flattens the slope at the two end nodes only).
    let t = Table::from_csv_str(&csv_text())
        .unwrap()
        .with_interpolation(Interpolation::MonotoneCubic);
    for k in 0..100 {
        let a = 10.0 + 110.0 * k as f64 / 99.0;
        let got = t.coefficients(a.to_radians(), 3.0).axial;
        let want = exact(a, 3.0).axial;
        assert!((got - want).abs() < 1e-12, "{a}: {got} vs {want}");
    }
    for i in [Interpolation::MonotoneCubic, Interpolation::CubicSpline] {
        let t = Table::from_csv_str(&csv_text())
            .unwrap()
            .with_interpolation(i);
        for a in ALPHAS {
            for m in MACHS {
                assert!(close(t.coefficients(a.to_radians(), m), exact(a, m), 1e-12));
            }
        }
    }
}
