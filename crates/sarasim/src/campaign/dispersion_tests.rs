//! Tests of the dispersions' sampling ([`crate::dispersion`]) drawn with the campaigns' keyed
//! generator and checked with their statistics: here, above both, so that the plain-data
//! layer below the scenario knows nothing of the campaigns.

use crate::campaign::rng::run_rng;
use crate::campaign::stats::describe;
use crate::dispersion::*;

struct Fixed;
impl NominalSource for Fixed {
    fn nominal(&self, path: &str) -> Option<f64> {
        match path {
            "a" => Some(10.0),
            "b" => Some(0.0),
            p if p.starts_with("s[") => Some(1.0),
            _ => None,
        }
    }
    fn array_len(&self, path: &str) -> Option<usize> {
        (path == "s").then_some(3)
    }
}

fn draws(ds: &[Dispersion], n: u64) -> Vec<Vec<(String, f64)>> {
    (0..n)
        .map(|i| sample(ds, &Fixed, &mut run_rng(1, i)).unwrap())
        .collect()
}

#[test]
fn normal_sample_mean_and_sigma_within_statistical_bounds() {
    let ds = [Dispersion {
        key: "a".into(),
        distribution: Distribution::Normal {
            mean_offset: 1.0,
            sigma: 2.0,
        },
        nominal: None,
        correlated_with: None,
    }];
    let n = 20_000;
    let x: Vec<f64> = draws(&ds, n).iter().map(|r| r[0].1).collect();
    let s = describe(&x).unwrap();
    // Mean: standard error σ/√n = 0.0141; 5 standard errors. Sample σ: s.e. ≈ σ/√(2n).
    assert!(
        (s.mean - 11.0).abs() < 5.0 * 2.0 / (n as f64).sqrt(),
        "{}",
        s.mean
    );
    assert!(
        (s.std - 2.0).abs() < 5.0 * 2.0 / (2.0 * n as f64).sqrt(),
        "{}",
        s.std
    );
}

#[test]
fn star_keys_expand_per_element_and_truncation_holds() {
    let ds = [Dispersion {
        key: "s[*].f".into(),
        distribution: Distribution::TruncatedNormal {
            mean_offset: 0.0,
            sigma: 0.05,
            min: 0.95,
            max: 1.05,
        },
        nominal: Some(1.0),
        correlated_with: None,
    }];
    for run in draws(&ds, 200) {
        assert_eq!(run.len(), 3);
        assert_eq!(run[2].0, "s[2].f");
        assert!(run.iter().all(|(_, v)| (0.95..=1.05).contains(v)));
    }
}

#[test]
fn correlated_pair_has_the_requested_correlation() {
    let ds = [
        Dispersion {
            key: "a".into(),
            distribution: Distribution::Normal {
                mean_offset: 0.0,
                sigma: 1.0,
            },
            nominal: None,
            correlated_with: None,
        },
        Dispersion {
            key: "b".into(),
            distribution: Distribution::Normal {
                mean_offset: 0.0,
                sigma: 3.0,
            },
            nominal: None,
            correlated_with: Some((0, 0.8)),
        },
    ];
    let n = 20_000;
    let runs = draws(&ds, n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for r in &runs {
        let (x, y) = (r[0].1 - 10.0, r[1].1);
        sxy += x * y;
        sxx += x * x;
        syy += y * y;
    }
    let rho = sxy / (sxx * syy).sqrt();
    // s.e. of r ≈ (1 − ρ²)/√n = 0.0025
    assert!((rho - 0.8).abs() < 0.015, "{rho}");
}

#[test]
fn missing_nominal_is_an_error_naming_the_key() {
    let ds = [Dispersion {
        key: "zz".into(),
        distribution: Distribution::UniformAround { half_width: 1.0 },
        nominal: None,
        correlated_with: None,
    }];
    let e = sample(&ds, &Fixed, &mut run_rng(0, 0)).unwrap_err();
    assert!(e.to_string().contains("zz"));
}
