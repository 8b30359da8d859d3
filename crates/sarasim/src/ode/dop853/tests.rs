//! The tableau against its order conditions, and single steps against exact solutions.

use super::*;

/// The full tableau as (c_i, row a_i·) for stages 1..16 (stage 13 is the FSAL stage with
/// the weights b as its row).
fn tableau() -> Vec<(f64, Vec<(usize, f64)>)> {
    vec![
        (0.0, vec![]),
        (C2, vec![(1, A21)]),
        (C3, vec![(1, A31), (2, A32)]),
        (C4, vec![(1, A41), (3, A43)]),
        (C5, vec![(1, A51), (3, A53), (4, A54)]),
        (C6, vec![(1, A61), (4, A64), (5, A65)]),
        (C7, vec![(1, A71), (4, A74), (5, A75), (6, A76)]),
        (C8, vec![(1, A81), (4, A84), (5, A85), (6, A86), (7, A87)]),
        (
            C9,
            vec![(1, A91), (4, A94), (5, A95), (6, A96), (7, A97), (8, A98)],
        ),
        (
            C10,
            vec![
                (1, A101),
                (4, A104),
                (5, A105),
                (6, A106),
                (7, A107),
                (8, A108),
                (9, A109),
            ],
        ),
        (
            C11,
            vec![
                (1, A111),
                (4, A114),
                (5, A115),
                (6, A116),
                (7, A117),
                (8, A118),
                (9, A119),
                (10, A1110),
            ],
        ),
        (
            1.0,
            vec![
                (1, A121),
                (4, A124),
                (5, A125),
                (6, A126),
                (7, A127),
                (8, A128),
                (9, A129),
                (10, A1210),
                (11, A1211),
            ],
        ),
        (1.0, weights()),
        (
            C14,
            vec![
                (1, A141),
                (7, A147),
                (8, A148),
                (9, A149),
                (10, A1410),
                (11, A1411),
                (12, A1412),
                (13, A1413),
            ],
        ),
        (
            C15,
            vec![
                (1, A151),
                (6, A156),
                (7, A157),
                (8, A158),
                (11, A1511),
                (12, A1512),
                (13, A1513),
                (14, A1514),
            ],
        ),
        (
            C16,
            vec![
                (1, A161),
                (6, A166),
                (7, A167),
                (8, A168),
                (9, A169),
                (13, A1613),
                (14, A1614),
                (15, A1615),
            ],
        ),
    ]
}

fn weights() -> Vec<(usize, f64)> {
    vec![
        (1, B1),
        (6, B6),
        (7, B7),
        (8, B8),
        (9, B9),
        (10, B10),
        (11, B11),
        (12, B12),
    ]
}

#[test]
fn row_sums_equal_the_nodes() {
    for (i, (c, row)) in tableau().iter().enumerate() {
        let s: f64 = row.iter().map(|(_, a)| a).sum();
        assert!((s - c).abs() < 2e-14, "stage {}: Σa = {s}, c = {c}", i + 1);
    }
}

/// Σ_i w_i Φ_i(t) for the "bushy" quadrature trees Σ w c^(q−1) = 1/q and the trees
/// Σ w_i a_ij c_j^(q−2) = 1/(q(q−1)) and Σ w_i c_i a_ij c_j^(q−3) = 1/(q (q−2)) (q ≥ 3):
/// necessary conditions for order p, independent of the simplifying assumptions.
fn order_residuals(w: &[(usize, f64)], p: usize) -> Vec<(String, f64)> {
    let tab = tableau();
    let c = |j: usize| tab[j - 1].0;
    // (a c^m)_i for stage i.
    let ac = |i: usize, m: i32| -> f64 {
        tab[i - 1]
            .1
            .iter()
            .map(|&(j, a)| a * c(j).powi(m))
            .sum::<f64>()
    };
    let mut out = Vec::new();
    for q in 1..=p {
        let s: f64 = w.iter().map(|&(i, b)| b * c(i).powi(q as i32 - 1)).sum();
        out.push((format!("Σ w c^{}", q - 1), s - 1.0 / q as f64));
        if q >= 2 {
            let s: f64 = w.iter().map(|&(i, b)| b * ac(i, q as i32 - 2)).sum();
            out.push((format!("Σ w a c^{}", q - 2), s - 1.0 / (q * (q - 1)) as f64));
        }
        if q >= 3 {
            let s: f64 = w.iter().map(|&(i, b)| b * c(i) * ac(i, q as i32 - 3)).sum();
            out.push((
                format!("Σ w c a c^{}", q - 3),
                s - 1.0 / (q * (q - 2)) as f64,
            ));
        }
    }
    out
}

#[test]
fn eighth_order_weights_satisfy_the_order_conditions() {
    for (name, r) in order_residuals(&weights(), 8) {
        assert!(r.abs() < 1e-13, "{name}: residual {r:e}");
    }
    // ... and not those of order 9 (Σ b c^8 = 1/9 fails): the order is exactly 8.
    let s: f64 = weights()
        .iter()
        .map(|&(i, b)| b * tableau()[i - 1].0.powi(8))
        .sum();
    assert!((s - 1.0 / 9.0).abs() > 1e-6, "{s}");
}

#[test]
fn embedded_estimators_have_orders_five_and_three() {
    // er = b − b̂5: Σ er c^k = 0 for k ≤ 4 (both integrate degree 4 exactly), not for
    // k = 5 (b̂5 is of order 5, not 6).
    let er = [
        (1, ER1),
        (6, ER6),
        (7, ER7),
        (8, ER8),
        (9, ER9),
        (10, ER10),
        (11, ER11),
        (12, ER12),
    ];
    let tab = tableau();
    for k in 0..=4 {
        let s: f64 = er.iter().map(|&(i, e)| e * tab[i - 1].0.powi(k)).sum();
        assert!(s.abs() < 1e-13, "Σ er c^{k} = {s:e}");
    }
    // b̂5 = b − er is a 5th-order weight vector.
    let b5: Vec<(usize, f64)> = weights()
        .iter()
        .zip(er)
        .map(|(&(i, b), (_, e))| (i, b - e))
        .collect();
    for (name, r) in order_residuals(&b5, 5) {
        assert!(r.abs() < 1e-13, "b̂5 {name}: residual {r:e}");
    }
    // bhh on k1, k9, k12: a 3rd-order quadrature.
    let bhh = [(1, BHH1), (9, BHH2), (12, BHH3)];
    for (name, r) in order_residuals(&bhh, 3) {
        assert!(r.abs() < 1e-13, "bhh {name}: residual {r:e}");
    }
}

#[test]
fn dense_output_reproduces_a_polynomial_of_degree_seven() {
    // y' = 7 t^6: a 7th-order continuous extension is exact for a solution of degree 7.
    let step = single_step(
        |t, _y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = 7.0 * t.powi(6),
        0.0,
        [0.0],
        1.0,
    )
    .unwrap();
    assert!((step.y[0] - 1.0).abs() < 1e-14);
    for j in 0..=10 {
        let t = j as f64 / 10.0;
        let y = step.dense.evaluate(t)[0];
        assert!(
            (y - t.powi(7)).abs() < 1e-13,
            "t = {t}: {y} vs {}",
            t.powi(7)
        );
    }
}
