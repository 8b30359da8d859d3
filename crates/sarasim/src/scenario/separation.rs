//! `[separation]`: the separation section of the scenario file (the paper's SEPAR, section 3).
//!
//! Lengths of the spring system in mm, delays in ms, as the key names say; converted to SI in
//! [`SeparationConfig::to_params`]. Defaults are the paper's SARA values.

use serde::Deserialize;

use super::state::InitialStateConfig;
use super::{Checks, bounds};
use crate::phase::separation::{
    DEFAULT_COMPRESSION_M, DEFAULT_MAX_DURATION_S, DEFAULT_OUTPUT_INTERVAL_S, DEFAULT_SPRING_COUNT,
    DEFAULT_SPRING_FORCE_N, DEFAULT_STROKE_M, SeparationModel, SeparationParams, SpringParams,
};

/// Largest spring count accepted.
pub const MAX_SPRINGS: usize = 1000;

/// `separation.model`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum SeparationModelKind {
    /// The physical model (exact geometry, pin stops, one-sided contact, re-contact).
    #[default]
    PinStop,
    /// The paper's model (linear springs throughout, ends at relative displacement x_m).
    Paper,
}

/// One entry of `separation.springs`.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct SpringConfig {
    /// Factor on the spring force (default 1, or `force_scales[j]`).
    #[serde(default)]
    pub force_scale: Option<f64>,
    /// Release delay after the start, ms (default 0, or `release_delays_ms[j]`).
    #[serde(default)]
    pub release_delay_ms: Option<f64>,
}

/// The `[separation]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SeparationConfig {
    /// `"pin_stop"` (default) or `"paper"`.
    #[serde(default)]
    pub model: SeparationModelKind,
    /// Initial offset x0 of the far edge, mm (Fig 3's abscissa); α0 = asin(x0 / 2R).
    #[serde(default)]
    pub offset_mm: f64,
    /// Number of springs N.
    #[serde(default = "default_spring_count")]
    pub spring_count: usize,
    /// Maximum spring force F_max, N.
    #[serde(default = "default_spring_force")]
    pub spring_force_n: f64,
    /// Maximum spring compression x_max, mm.
    #[serde(default = "default_compression_mm")]
    pub spring_compression_mm: f64,
    /// Pin stroke x_m, mm.
    #[serde(default = "default_stroke_mm")]
    pub stroke_mm: f64,
    /// Radius R of the joint circle, m (default: the platform's radius).
    #[serde(default)]
    pub joint_radius_m: Option<f64>,
    /// Distance from the platform's CG back to its base plane, m (default: platform
    /// `length_m − cg_from_nose_m`). Pin-stop model only.
    #[serde(default)]
    pub platform_cg_to_joint_m: Option<f64>,
    /// Distance from the booster's CG forward to its front face, m (default: the booster's
    /// `cg_from_front_m`). Pin-stop only.
    #[serde(default)]
    pub booster_cg_to_joint_m: Option<f64>,
    /// Per-spring force scales, whole-array form (length N).
    #[serde(default)]
    pub force_scales: Option<Vec<f64>>,
    /// Per-spring release delays, ms, whole-array form (length N).
    #[serde(default)]
    pub release_delays_ms: Option<Vec<f64>>,
    /// Per-spring settings, one table per spring (length N).
    #[serde(default)]
    pub springs: Option<Vec<SpringConfig>>,
    /// Longest separation before the phase fails, s.
    #[serde(default = "default_max_duration")]
    pub max_duration_s: f64,
    /// History sampling interval, s.
    #[serde(default = "default_output_interval")]
    pub output_interval_s: f64,
    /// The stack's trajectory state when separation runs first.
    #[serde(default)]
    pub initial: Option<InitialStateConfig>,
}

fn default_spring_count() -> usize {
    DEFAULT_SPRING_COUNT
}
fn default_spring_force() -> f64 {
    DEFAULT_SPRING_FORCE_N
}
fn default_compression_mm() -> f64 {
    DEFAULT_COMPRESSION_M * 1e3
}
fn default_stroke_mm() -> f64 {
    DEFAULT_STROKE_M * 1e3
}
fn default_max_duration() -> f64 {
    DEFAULT_MAX_DURATION_S
}
fn default_output_interval() -> f64 {
    DEFAULT_OUTPUT_INTERVAL_S
}

impl Default for SeparationConfig {
    fn default() -> Self {
        Self {
            model: SeparationModelKind::default(),
            offset_mm: 0.0,
            spring_count: DEFAULT_SPRING_COUNT,
            spring_force_n: DEFAULT_SPRING_FORCE_N,
            spring_compression_mm: default_compression_mm(),
            stroke_mm: default_stroke_mm(),
            joint_radius_m: None,
            platform_cg_to_joint_m: None,
            booster_cg_to_joint_m: None,
            force_scales: None,
            release_delays_ms: None,
            springs: None,
            max_duration_s: DEFAULT_MAX_DURATION_S,
            output_interval_s: DEFAULT_OUTPUT_INTERVAL_S,
            initial: None,
        }
    }
}

impl SeparationConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`separation`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> SeparationParams {
        let p = |k: &str| format!("{path}.{k}");
        let n = self.spring_count;
        if n == 0 || n > MAX_SPRINGS {
            checks.push(
                p("spring_count"),
                format!("must be in [1, {MAX_SPRINGS}] (got {n})"),
            );
        }
        if checks.positive(&p("spring_force_n"), self.spring_force_n) {
            // the paper's springs push with 410 N each
            bounds::magnitude(
                checks,
                &p("spring_force_n"),
                self.spring_force_n,
                1e6,
                1e4,
                "a separation spring's force in N",
            );
        }
        let compression_ok = checks
            .positive(&p("spring_compression_mm"), self.spring_compression_mm)
            && bounds::magnitude(
                checks,
                &p("spring_compression_mm"),
                self.spring_compression_mm,
                1e4,
                500.0,
                "a separation spring's compression in mm",
            );
        if checks.positive(&p("stroke_mm"), self.stroke_mm)
            && bounds::magnitude(
                checks,
                &p("stroke_mm"),
                self.stroke_mm,
                1e4,
                500.0,
                "a pin stroke in mm",
            )
            && compression_ok
            && self.stroke_mm > self.spring_compression_mm
        {
            checks.push(
                p("stroke_mm"),
                format!(
                    "the stroke must not exceed the spring compression spring_compression_mm = {} \
                     (got {}): beyond it the spring would pull",
                    self.spring_compression_mm, self.stroke_mm
                ),
            );
        }
        if let Some(r) = self.joint_radius_m {
            if checks.positive(&p("joint_radius_m"), r) {
                bounds::magnitude(
                    checks,
                    &p("joint_radius_m"),
                    r,
                    super::platform::MAX_VEHICLE_LENGTH_M,
                    10.0,
                    "a joint radius in m",
                );
            }
        }
        checks.non_negative(&p("offset_mm"), self.offset_mm);
        if let Some(r) = self.joint_radius_m {
            if r > 0.0 && self.offset_mm > 2e3 * r {
                checks.push(
                    p("offset_mm"),
                    format!(
                        "must be at most the joint diameter 2R = {} mm (got {})",
                        2e3 * r,
                        self.offset_mm
                    ),
                );
            }
        }
        if let Some(d) = self.platform_cg_to_joint_m {
            if checks.finite(&p("platform_cg_to_joint_m"), d) {
                bounds::magnitude(
                    checks,
                    &p("platform_cg_to_joint_m"),
                    d,
                    super::platform::MAX_VEHICLE_LENGTH_M,
                    20.0,
                    "a distance on the vehicle in m",
                );
            }
        }
        if let Some(d) = self.booster_cg_to_joint_m {
            if checks.finite(&p("booster_cg_to_joint_m"), d) {
                bounds::magnitude(
                    checks,
                    &p("booster_cg_to_joint_m"),
                    d,
                    super::platform::MAX_VEHICLE_LENGTH_M,
                    20.0,
                    "a distance on the vehicle in m",
                );
            }
        }
        if self.model == SeparationModelKind::Paper {
            if self.platform_cg_to_joint_m.is_some() {
                checks.ignored(&p("platform_cg_to_joint_m"), "with model = \"paper\"");
            }
            if self.booster_cg_to_joint_m.is_some_and(|d| d != 0.0) {
                checks.ignored(&p("booster_cg_to_joint_m"), "with model = \"paper\"");
            }
        }
        if let Some(init) = &self.initial {
            if init.pitch_rate_rad_s != 0.0 {
                checks.ignored(
                    &p("initial.pitch_rate_rad_s"),
                    "by separation: the mated stack starts with the bodies' relative state of \
                     the spring model, not a pitch rate",
                );
            }
        }
        let duration_ok = checks.positive(&p("max_duration_s"), self.max_duration_s);
        let interval_ok = checks.positive(&p("output_interval_s"), self.output_interval_s);
        bounds::check_grid(
            checks,
            path,
            (duration_ok, self.max_duration_s),
            (interval_ok, self.output_interval_s),
            true,
        );

        let n_ok = (1..=MAX_SPRINGS).contains(&n);
        let len_check = |checks: &mut Checks, key: &str, len: usize| {
            if n_ok && len != n {
                checks.push(
                    p(key),
                    format!("must have spring_count = {n} entries (got {len})"),
                );
            }
        };
        if let Some(v) = &self.force_scales {
            len_check(checks, "force_scales", v.len());
        }
        if let Some(v) = &self.release_delays_ms {
            len_check(checks, "release_delays_ms", v.len());
        }
        if let Some(v) = &self.springs {
            len_check(checks, "springs", v.len());
        }
        let count = if n_ok { n } else { 0 };
        let mut springs = vec![SpringParams::default(); count];
        for (j, spring) in springs.iter_mut().enumerate() {
            let entry = self.springs.as_ref().and_then(|s| s.get(j));
            let scale = pick(
                checks,
                entry.and_then(|e| e.force_scale),
                self.force_scales.as_ref().and_then(|v| v.get(j).copied()),
                &format!("{path}.springs[{j}].force_scale"),
                &format!("{path}.force_scales[{j}]"),
            );
            if let Some((s, key)) = scale {
                if checks.non_negative(&key, s)
                    && bounds::magnitude(checks, &key, s, 100.0, 2.0, "a spring force factor")
                {
                    spring.force_scale = s;
                }
            }
            let delay = pick(
                checks,
                entry.and_then(|e| e.release_delay_ms),
                self.release_delays_ms
                    .as_ref()
                    .and_then(|v| v.get(j).copied()),
                &format!("{path}.springs[{j}].release_delay_ms"),
                &format!("{path}.release_delays_ms[{j}]"),
            );
            if let Some((d, key)) = delay {
                if checks.non_negative(&key, d)
                    && bounds::magnitude(checks, &key, d, 1e6, 1e3, "a spring release delay in ms")
                {
                    spring.release_delay_s = d * 1e-3;
                }
            }
        }
        if !springs.is_empty() && springs.iter().all(|s| s.force_scale <= 0.0) {
            checks.push(
                p("springs"),
                "every spring has force_scale 0: nothing would push",
            );
        }
        SeparationParams {
            model: match self.model {
                SeparationModelKind::PinStop => SeparationModel::PinStop,
                SeparationModelKind::Paper => SeparationModel::Paper,
            },
            offset_m: self.offset_mm * 1e-3,
            springs,
            spring_force_n: self.spring_force_n,
            compression_m: self.spring_compression_mm * 1e-3,
            stroke_m: self.stroke_mm * 1e-3,
            joint_radius_m: self.joint_radius_m,
            platform_cg_to_joint_m: self.platform_cg_to_joint_m,
            booster_cg_to_joint_m: self.booster_cg_to_joint_m,
            max_duration_s: self.max_duration_s,
            output_interval_s: self.output_interval_s,
            initial: self
                .initial
                .as_ref()
                .map(|i| i.to_state(&p("initial"), checks)),
            // resolved from the coast by MissionSpec::resolve_shared_inputs
            ..SeparationParams::default()
        }
    }
}

/// The per-spring value from the table form or the whole-array form, with the key it came
/// from; both given is an error.
fn pick(
    checks: &mut Checks,
    table: Option<f64>,
    array: Option<f64>,
    table_key: &str,
    array_key: &str,
) -> Option<(f64, String)> {
    match (table, array) {
        (Some(_), Some(_)) => {
            checks.push(
                table_key,
                format!("also given as {array_key}: give one or the other"),
            );
            None
        }
        (Some(v), None) => Some((v, table_key.to_owned())),
        (None, Some(v)) => Some((v, array_key.to_owned())),
        (None, None) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> SeparationConfig {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn defaults_are_the_papers_values_in_si() {
        let mut c = Checks::new();
        let p = parse("").to_params("separation", &mut c);
        assert!(c.is_ok(), "{:?}", c.issues());
        assert_eq!(p.springs.len(), 12);
        assert!((p.spring_force_n - 410.0).abs() < 1e-12);
        assert!((p.compression_m - 0.027).abs() < 1e-15);
        assert!((p.stroke_m - 0.025).abs() < 1e-15);
        assert_eq!(p.model, SeparationModel::PinStop);
    }

    #[test]
    fn per_spring_and_whole_array_forms_combine_and_conflicts_are_named() {
        let mut c = Checks::new();
        let p = parse(
            "spring_count = 3\noffset_mm = 35\nforce_scales = [1.0, 0.9, 1.1]\n\
             springs = [{}, {release_delay_ms = 2.0}, {}]\nmodel = \"paper\"",
        )
        .to_params("separation", &mut c);
        assert!(c.is_ok(), "{:?}", c.issues());
        assert!((p.springs[1].force_scale - 0.9).abs() < 1e-15);
        assert!((p.springs[1].release_delay_s - 2e-3).abs() < 1e-15);
        assert!((p.offset_m - 0.035).abs() < 1e-15);
        assert_eq!(p.model, SeparationModel::Paper);

        let mut c = Checks::new();
        parse("spring_count = 2\nforce_scales = [1.0, 1.0]\nsprings = [{force_scale = -1}, {}]")
            .to_params("separation", &mut c);
        let issues = c.issues();
        assert_eq!(issues.len(), 1, "{issues:?}");
        assert_eq!(issues[0].path, "separation.springs[0].force_scale");

        let mut c = Checks::new();
        parse("spring_count = 2\nsprings = [{force_scale = -1}, {}]")
            .to_params("separation", &mut c);
        assert_eq!(c.issues()[0].path, "separation.springs[0].force_scale");
    }

    #[test]
    fn bad_values_name_their_keys() {
        let mut c = Checks::new();
        parse("stroke_mm = 30\nrelease_delays_ms = [0.0]\nspring_force_n = -1")
            .to_params("separation", &mut c);
        let paths: Vec<_> = c.issues().iter().map(|i| i.path.as_str()).collect();
        assert!(paths.contains(&"separation.stroke_mm"), "{paths:?}");
        assert!(paths.contains(&"separation.release_delays_ms"), "{paths:?}");
        assert!(paths.contains(&"separation.spring_force_n"), "{paths:?}");
    }

    #[test]
    fn unknown_keys_are_rejected() {
        assert!(toml::from_str::<SeparationConfig>("offset = 3").is_err());
        assert!(toml::from_str::<SeparationConfig>("springs = [{scale = 1}]").is_err());
    }
}
