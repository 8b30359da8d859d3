//! `[[dispersions]]`: the scenario keys a Monte Carlo campaign varies, and their distributions
//! (see [`crate::dispersion`] for the sampling).
//!
//! ```toml
//! [[dispersions]]
//! key = "separation.offset_mm"        # any scalar key, in its own unit
//! distribution = "normal"             # normal | truncated_normal | uniform | choice
//! sigma = 5.0
//!
//! [[dispersions]]
//! key = "separation.springs[*].force_scale"   # every element, independently
//! distribution = "truncated_normal"
//! sigma = 0.05
//! min = 0.85
//! max = 1.15
//! ```

use serde::Deserialize;

use super::load_path::KeyPath;
use super::{At, Checks};
use crate::dispersion::{Dispersion, Distribution};

/// The kind of distribution.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DistributionKind {
    /// nominal + mean_offset + σ z.
    Normal,
    /// A normal redrawn until inside [min, max].
    TruncatedNormal,
    /// Uniform in [min, max], or nominal ± half_width.
    Uniform,
    /// One of `values`, equally likely.
    Choice,
}

/// One `[[dispersions]]` entry, in the unit of the key it disperses.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DispersionConfig {
    /// Dotted key path; `[*]` (once) for every element of an array.
    pub key: String,
    /// The distribution.
    pub distribution: DistributionKind,
    /// Standard deviation (normal, truncated_normal).
    pub sigma: Option<f64>,
    /// Shift of the mean from the nominal value (normal, truncated_normal). Default 0.
    pub mean_offset: Option<f64>,
    /// Lower bound, absolute (truncated_normal, uniform).
    pub min: Option<f64>,
    /// Upper bound, absolute (truncated_normal, uniform).
    pub max: Option<f64>,
    /// Half width about the nominal value (uniform, instead of min/max).
    pub half_width: Option<f64>,
    /// The values (choice).
    pub values: Option<Vec<f64>>,
    /// Nominal value, when the scenario file does not give the key (its default is used).
    pub nominal: Option<f64>,
    /// Key of an earlier scalar normal or truncated-normal dispersion this one correlates with.
    pub correlated_with: Option<String>,
    /// Correlation coefficient with `correlated_with`, in [−1, 1].
    pub correlation: Option<f64>,
}

/// Checks the `[[dispersions]]` array and converts it; `path` is `dispersions`.
pub fn to_params(list: &[DispersionConfig], path: &str, checks: &mut Checks) -> Vec<Dispersion> {
    let mut out: Vec<Dispersion> = Vec::with_capacity(list.len());
    for (i, d) in list.iter().enumerate() {
        let mut c = checks.at(format!("{path}[{i}]"));
        let key = &d.key;
        let stars = key.matches("[*]").count();
        if stars > 1 {
            c.push("key", "at most one `[*]` per key");
        }
        if key.replace("[*]", "[0]").parse::<KeyPath>().is_err() {
            let msg = format!("`{key}` is not a dotted key path such as `separation.offset_mm`");
            c.push("key", msg);
        }
        if let Some(j) = list[..i].iter().position(|e| e.key.trim() == key.trim()) {
            c.push(
                "key",
                format!(
                    "`{key}` is dispersed twice (also by {path}[{j}]); one key, one distribution"
                ),
            );
        }
        c.finite("nominal", d.nominal);
        let need = |c: &mut At<'_>, k: &str, v: Option<f64>| -> f64 {
            match v {
                Some(x) => {
                    c.finite(k, x);
                    x
                }
                None => {
                    c.push(k, format!("required for distribution {:?}", d.distribution));
                    f64::NAN
                }
            }
        };
        let normal_kind = matches!(
            d.distribution,
            DistributionKind::Normal | DistributionKind::TruncatedNormal
        );
        if let Some(m) = d.mean_offset {
            c.finite("mean_offset", m);
            if !normal_kind {
                c.ignored(
                    "mean_offset",
                    "unless distribution is normal or truncated_normal",
                );
            }
        }
        let mean_offset = d.mean_offset.unwrap_or(0.0);
        let distribution = match d.distribution {
            DistributionKind::Normal => {
                let sigma = need(&mut c, "sigma", d.sigma);
                c.non_negative("sigma", sigma);
                Distribution::Normal { mean_offset, sigma }
            }
            DistributionKind::TruncatedNormal => {
                let sigma = need(&mut c, "sigma", d.sigma);
                c.positive("sigma", sigma);
                let (min, max) = (need(&mut c, "min", d.min), need(&mut c, "max", d.max));
                if min >= max {
                    c.push("max", format!("must be > min ({min}) (got {max})"));
                }
                Distribution::TruncatedNormal {
                    mean_offset,
                    sigma,
                    min,
                    max,
                }
            }
            DistributionKind::Uniform => match (d.half_width, d.min, d.max) {
                (Some(h), None, None) => {
                    c.positive("half_width", h);
                    Distribution::UniformAround { half_width: h }
                }
                (None, Some(min), Some(max)) => {
                    c.finite("min", min);
                    c.finite("max", max);
                    if min >= max {
                        c.push("max", format!("must be > min ({min}) (got {max})"));
                    }
                    Distribution::Uniform { min, max }
                }
                _ => {
                    let msg = "uniform needs either half_width, or both min and max";
                    c.push("distribution", msg);
                    Distribution::UniformAround { half_width: 0.0 }
                }
            },
            DistributionKind::Choice => {
                let values = d.values.clone().unwrap_or_default();
                if values.is_empty() {
                    c.push("values", "choice needs a non-empty list of values");
                }
                for (j, v) in values.iter().enumerate() {
                    c.finite(&format!("values[{j}]"), *v);
                }
                Distribution::Choice { values }
            }
        };
        let normal_family = |x: &Distribution| {
            matches!(
                x,
                Distribution::Normal { .. } | Distribution::TruncatedNormal { .. }
            )
        };
        let correlated_with = match (&d.correlated_with, d.correlation) {
            (None, None) => None,
            (Some(other), Some(rho)) => {
                c.in_range("correlation", rho, -1.0, 1.0);
                match out.iter().position(|e| &e.key == other) {
                    Some(j) if normal_family(&out[j].distribution) && !other.contains("[*]") => {
                        if !normal_family(&distribution) || stars > 0 {
                            c.push(
                                "correlated_with",
                                "only a scalar normal or truncated_normal dispersion can be correlated",
                            );
                        }
                        Some((j, rho))
                    }
                    _ => {
                        c.push(
                            "correlated_with",
                            format!(
                                "`{other}` must be the key of an earlier scalar normal or truncated_normal dispersion"
                            ),
                        );
                        None
                    }
                }
            }
            _ => {
                c.push("correlation", "correlated_with and correlation go together");
                None
            }
        };
        out.push(Dispersion {
            key: key.clone(),
            distribution,
            nominal: d.nominal,
            correlated_with,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use crate::scenario::load::load_str;

    const SARA: &str = include_str!("../../../../scenarios/sara.toml");

    fn with(extra: &str) -> Result<crate::scenario::load::Scenario, String> {
        load_str(&format!("{SARA}\n{extra}"), "test.toml", &[]).map_err(|e| e.to_string())
    }

    #[test]
    fn dispersions_and_requirements_load() {
        let s = with(
            "[requirements]\nmax_splashdown_speed_m_s = 12.0\n\
             [[dispersions]]\nkey = \"platform.mass_kg\"\ndistribution = \"normal\"\nsigma = 2.0\n\
             [[dispersions]]\nkey = \"platform.pitch_inertia_kg_m2\"\ndistribution = \"normal\"\n\
             sigma = 5.0\ncorrelated_with = \"platform.mass_kg\"\ncorrelation = 0.5\n",
        )
        .unwrap();
        assert_eq!(s.dispersions.len(), 2);
        assert_eq!(s.dispersions[1].correlated_with, Some((0, 0.5)));
        assert_eq!(s.requirements.max_splashdown_speed_m_s, Some(12.0));
    }

    #[test]
    fn bad_dispersions_name_the_entry_and_key() {
        let e = with(
            "[[dispersions]]\nkey = \"platform.mass_kg\"\ndistribution = \"truncated_normal\"\n\
             sigma = 1.0\nmin = 5.0\nmax = 1.0\n",
        )
        .unwrap_err();
        assert!(e.contains("dispersions[0].max"), "{e}");
        let e = with("[[dispersions]]\nkey = \"a\"\ndistribution = \"normal\"\n").unwrap_err();
        assert!(e.contains("dispersions[0].sigma"), "{e}");
        let e = with(
            "[[dispersions]]\nkey = \"a\"\ndistribution = \"normal\"\nsigma = 1.0\n\
             correlated_with = \"b\"\ncorrelation = 0.5\n",
        )
        .unwrap_err();
        assert!(e.contains("dispersions[0].correlated_with"), "{e}");
        let e = with("[requirements]\nmax_g_m = -1.0\n").unwrap_err();
        assert!(e.contains("requirements.max_g_m"), "{e}");
    }
}
