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
