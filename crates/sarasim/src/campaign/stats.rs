//! Sample statistics of campaign outputs: mean, standard deviation, extremes, percentiles, and
//! the Wilson score interval for the probability of meeting a requirement.

use serde::Serialize;

/// Percentile levels reported for every output, in percent.
pub const PERCENTILES: [f64; 5] = [1.0, 5.0, 50.0, 95.0, 99.0];

/// Statistics of one output over the runs where it is finite.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputStats {
    /// Number of finite samples.
    pub count: usize,
    /// Sample mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1 denominator; 0 for one sample).
    pub std: f64,
    /// Smallest sample.
    pub min: f64,
    /// Largest sample.
    pub max: f64,
    /// Percentiles at [`PERCENTILES`] (linear interpolation between order statistics,
    /// Hyndman & Fan type 7, the default of R and NumPy).
    pub percentiles: [f64; 5],
}

/// Statistics of the finite values of `samples` (NaN and infinities are skipped; `None` when no
/// finite value is left).
///
/// The mean and variance use Welford's one-pass update, stable for large offsets.
pub fn describe(samples: &[f64]) -> Option<OutputStats> {
    let mut v: Vec<f64> = samples.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let (mut mean, mut m2) = (0.0, 0.0);
    for (k, &x) in v.iter().enumerate() {
        let d = x - mean;
        mean += d / (k as f64 + 1.0);
        m2 += d * (x - mean);
    }
    let n = v.len();
    let std = if n > 1 {
        (m2 / (n as f64 - 1.0)).sqrt()
    } else {
        0.0
    };
    let mut percentiles = [0.0; 5];
    for (p, out) in PERCENTILES.iter().zip(percentiles.iter_mut()) {
        *out = percentile_sorted(&v, *p);
    }
    Some(OutputStats {
        count: n,
        mean,
        std,
        min: v[0],
        max: v[n - 1],
        percentiles,
    })
}

/// Percentile `p` (0-100) of sorted, finite `v` by linear interpolation (type 7):
/// h = (n − 1) p/100, x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋+1 − x_⌊h⌋).
pub fn percentile_sorted(v: &[f64], p: f64) -> f64 {
    match v.len() {
        0 => f64::NAN,
        1 => v[0],
        n => {
            let h = (n as f64 - 1.0) * (p / 100.0).clamp(0.0, 1.0);
            let lo = h.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            v[lo] + (h - lo as f64) * (v[hi] - v[lo])
        }
    }
}

/// A proportion with its 95 % Wilson score interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Proportion {
    /// Successes.
    pub successes: usize,
    /// Trials.
    pub trials: usize,
    /// Point estimate successes / trials.
    pub estimate: f64,
    /// Lower bound of the 95 % interval.
    pub lower: f64,
    /// Upper bound of the 95 % interval.
    pub upper: f64,
}

/// The 97.5 % standard normal quantile, for two-sided 95 % intervals.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// Wilson score interval (Wilson 1927) for `successes` out of `trials` at z = [`Z_95`]:
/// centre (p̂ + z²/2n)/(1 + z²/n), half-width z √(p̂(1−p̂)/n + z²/4n²)/(1 + z²/n).
/// Unlike the normal approximation it stays inside [0, 1] and is sensible at p̂ = 0 or 1.
/// With no trials the interval is the whole of [0, 1] and the estimate NaN.
pub fn wilson(successes: usize, trials: usize) -> Proportion {
    if trials == 0 {
        return Proportion {
            successes,
            trials,
            estimate: f64::NAN,
            lower: 0.0,
            upper: 1.0,
        };
    }
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = Z_95 * Z_95;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = Z_95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    Proportion {
        successes,
        trials,
        estimate: p,
        lower: (centre - half).max(0.0),
        upper: (centre + half).min(1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn describe_matches_hand_computed_moments() {
        let s = describe(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0, f64::NAN]).unwrap();
        assert_eq!(s.count, 8);
        assert!((s.mean - 5.0).abs() < 1e-15);
        // sum of squared deviations = 32, n − 1 = 7
        assert!((s.std - (32.0f64 / 7.0).sqrt()).abs() < 1e-14);
        assert!((s.min - 2.0).abs() < 1e-15 && (s.max - 9.0).abs() < 1e-15);
        // type 7 median of 8 values: mean of the 4th and 5th
        assert!((s.percentiles[2] - 4.5).abs() < 1e-15);
    }

    #[test]
    fn percentiles_match_numpy_type7() {
        // numpy.percentile(np.arange(1, 11), [1, 5, 50, 95, 99]) = 1.09, 1.45, 5.5, 9.55, 9.91
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        let want = [1.09, 1.45, 5.5, 9.55, 9.91];
        for (p, w) in PERCENTILES.iter().zip(want) {
            assert!((percentile_sorted(&v, *p) - w).abs() < 1e-12, "p{p}");
        }
    }

    #[test]
    fn wilson_interval_matches_published_example() {
        // Newcombe (1998), Stat. Med. 17:857, Table I: 81/263 → 0.2553 to 0.3662 (Wilson).
        let w = wilson(81, 263);
        assert!((w.lower - 0.2553).abs() < 5e-5, "{}", w.lower);
        assert!((w.upper - 0.3662).abs() < 5e-5, "{}", w.upper);
        // all successes: upper bound 1, lower bound n/(n + z²)
        let w = wilson(20, 20);
        assert!((w.upper - 1.0).abs() < 1e-12);
        assert!((w.lower - 20.0 / (20.0 + Z_95 * Z_95)).abs() < 1e-12);
        assert!(wilson(0, 0).estimate.is_nan());
    }

    #[test]
    fn describe_of_nothing_finite_is_none() {
        assert!(describe(&[]).is_none());
        assert!(describe(&[f64::NAN, f64::INFINITY]).is_none());
    }
}
