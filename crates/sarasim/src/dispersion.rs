//! Dispersions: which scenario keys a Monte Carlo campaign varies, and how.
//!
//! A dispersion names a scalar scenario key by its dotted path (`separation.offset_mm`,
//! `separation.springs[3].force_scale`) or a whole array with `[*]`
//! (`separation.springs[*].release_delay_ms`: every element drawn independently), in the key's
//! own config unit, and a distribution about the key's nominal value (the value in the scenario
//! file, or an explicit `nominal`).
//!
//! Distributions:
//! - normal: nominal + mean_offset + σ z, z ~ N(0, 1);
//! - truncated normal: the same, redrawn until inside [min, max] (absolute bounds);
//! - uniform: in [min, max] (absolute) or nominal ± half_width;
//! - choice: one of a fixed list of values, equally likely.
//!
//! Correlated pairs: a normal or truncated-normal dispersion may name an earlier scalar
//! normal-family dispersion and a correlation ρ; its standard normal is
//! z = ρ z_ref + √(1 − ρ²) ε (a Gaussian copula, exact for untruncated normals).
//!
//! Sampling is a pure function of the generator, so run i's draws depend on (seed, i) alone.

use rand::Rng;
use rand_distr::StandardNormal;

/// A distribution, in the unit of the key it applies to.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    /// nominal + mean_offset + σ z.
    Normal {
        /// Shift of the mean from the nominal value.
        mean_offset: f64,
        /// Standard deviation.
        sigma: f64,
    },
    /// Normal redrawn until inside [min, max].
    TruncatedNormal {
        /// Shift of the mean from the nominal value.
        mean_offset: f64,
        /// Standard deviation of the parent normal.
        sigma: f64,
        /// Lower bound (absolute).
        min: f64,
        /// Upper bound (absolute).
        max: f64,
    },
    /// Uniform in [min, max] (absolute).
    Uniform {
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// Uniform in nominal ± half_width.
    UniformAround {
        /// Half width.
        half_width: f64,
    },
    /// One of the values, equally likely.
    Choice {
        /// The values.
        values: Vec<f64>,
    },
}

/// One dispersed key.
#[derive(Clone, Debug, PartialEq)]
pub struct Dispersion {
    /// Dotted key path; `[*]` once for "every element of this array, independently".
    pub key: String,
    /// The distribution.
    pub distribution: Distribution,
    /// Nominal value when the scenario file does not give the key.
    pub nominal: Option<f64>,
    /// Correlation with an earlier scalar dispersion: (its index in the list, ρ).
    pub correlated_with: Option<(usize, f64)>,
}

/// Why a draw could not be made.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DispersionError {
    /// The key has no nominal value in the scenario and none was given.
    #[error("dispersions: key '{0}' has no value in the scenario; give `nominal`")]
    NoNominal(String),
    /// A `[*]` key names something that is not an array in the scenario.
    #[error("dispersions: '{0}' is not an array in the scenario")]
    NotAnArray(String),
    /// Two dispersions reach one key (e.g. `a[*].x` and `a[1].x`).
    #[error(
        "dispersions: '{0}' is dispersed twice (a `[*]` key and an element of it?); one key, one distribution"
    )]
    Twice(String),
    /// The truncation interval is practically never hit.
    #[error(
        "dispersions: '{0}': truncated normal rejected 10000 draws; check min/max against the mean and sigma"
    )]
    Truncation(String),
}

/// What the sampler needs to know of the scenario: nominal values and array lengths, by path.
pub trait NominalSource {
    /// The scalar at `path`, in config units, if the scenario gives it.
    fn nominal(&self, path: &str) -> Option<f64>;
    /// The length of the array at `path`, if it is one.
    fn array_len(&self, path: &str) -> Option<usize>;
}

/// Draws one value for every (expanded) dispersed key, in list order (and index order within a
/// `[*]` key). Returns (path, value) pairs to apply as overrides.
pub fn sample<R: Rng + ?Sized>(
    dispersions: &[Dispersion],
    source: &dyn NominalSource,
    rng: &mut R,
) -> Result<Vec<(String, f64)>, DispersionError> {
    let mut out = Vec::new();
    // Standard normal of each scalar dispersion, for correlated partners.
    let mut z_of: Vec<Option<f64>> = vec![None; dispersions.len()];
    for (i, d) in dispersions.iter().enumerate() {
        let keys = expand(&d.key, source)?;
        let scalar = keys.len() == 1 && !d.key.contains("[*]");
        for key in keys {
            let nominal = source
                .nominal(&key)
                .or(d.nominal)
                .ok_or_else(|| DispersionError::NoNominal(key.clone()))?;
            let correlated = d
                .correlated_with
                .filter(|_| scalar)
                .and_then(|(j, rho)| z_of.get(j).copied().flatten().map(|z| (z, rho)));
            let normal = |rng: &mut R| -> f64 {
                let e: f64 = rng.sample(StandardNormal);
                match correlated {
                    Some((zr, rho)) => rho * zr + (1.0 - rho * rho).max(0.0).sqrt() * e,
                    None => e,
                }
            };
            let value = match &d.distribution {
                Distribution::Normal { mean_offset, sigma } => {
                    let z = normal(rng);
                    if scalar {
                        z_of[i] = Some(z);
                    }
                    nominal + mean_offset + sigma * z
                }
                Distribution::TruncatedNormal {
                    mean_offset,
                    sigma,
                    min,
                    max,
                } => {
                    let mut got = None;
                    for _ in 0..10_000 {
                        let z = normal(rng);
                        let x = nominal + mean_offset + sigma * z;
                        if x >= *min && x <= *max {
                            if scalar {
                                z_of[i] = Some(z);
                            }
                            got = Some(x);
                            break;
                        }
                    }
                    got.ok_or_else(|| DispersionError::Truncation(key.clone()))?
                }
                Distribution::Uniform { min, max } => min + (max - min) * rng.random::<f64>(),
                Distribution::UniformAround { half_width } => {
                    nominal + half_width * (2.0 * rng.random::<f64>() - 1.0)
                }
                Distribution::Choice { values } => {
                    if values.is_empty() {
                        nominal
                    } else {
                        values[rng.random_range(0..values.len())]
                    }
                }
            };
            out.push((key, value));
        }
    }
    Ok(out)
}

/// The keys [`sample`] draws, in its order: every dispersion's key, `[*]` keys expanded to one
/// key per array element. Fails as [`sample`] would on a `[*]` over a non-array, or on a key
/// with no nominal value (neither in the scenario nor given). Run-independent: the input
/// columns of a campaign.
pub fn expand_keys(
    dispersions: &[Dispersion],
    source: &dyn NominalSource,
) -> Result<Vec<String>, DispersionError> {
    let mut keys = Vec::new();
    for d in dispersions {
        for key in expand(&d.key, source)? {
            if source.nominal(&key).or(d.nominal).is_none() {
                return Err(DispersionError::NoNominal(key));
            }
            if keys.contains(&key) {
                return Err(DispersionError::Twice(key));
            }
            keys.push(key);
        }
    }
    Ok(keys)
}

/// Expands a `prefix[*]suffix` key into one key per array element.
fn expand(key: &str, source: &dyn NominalSource) -> Result<Vec<String>, DispersionError> {
    match key.split_once("[*]") {
        None => Ok(vec![key.to_owned()]),
        Some((prefix, suffix)) => {
            let n = source
                .array_len(prefix)
                .ok_or_else(|| DispersionError::NotAnArray(prefix.to_owned()))?;
            Ok((0..n).map(|i| format!("{prefix}[{i}]{suffix}")).collect())
        }
    }
}
