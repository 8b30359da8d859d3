//! `[separation]`: the separation section of the scenario file (the paper's SEPAR, section 3).
//!
//! Lengths of the spring system in mm, delays in ms, as the key names say; converted to SI in
//! [`SeparationConfig::to_params`]. Defaults are the paper's SARA values.

use std::f64::consts::PI;

use serde::Deserialize;

use super::platform::MAX_VEHICLE_LENGTH_M;
use super::state::InitialStateConfig;
use super::{At, Checks, mag};
use crate::history::HistoryMode;
use crate::phase::separation::{
    DEFAULT_COMPRESSION_M, DEFAULT_MAX_DURATION_S, DEFAULT_OUTPUT_INTERVAL_S, DEFAULT_SPRING_COUNT,
    DEFAULT_SPRING_FORCE_N, DEFAULT_STROKE_M, SeparationModel, SeparationParams, SpringParams,
};

/// Largest spring count accepted.
pub const MAX_SPRINGS: usize = 1000;

/// One entry of `separation.springs`.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(default, deny_unknown_fields)]
pub struct SpringConfig {
    /// Factor on the spring force (default 1, or `force_scales[j]`).
    pub force_scale: Option<f64>,
    /// Release delay after the start, ms (default 0, or `release_delays_ms[j]`).
    pub release_delay_ms: Option<f64>,
    /// Tilt of the spring's axis towards the joint circle's tangent, degrees (default 0, or
    /// `tilts_deg[j]`; six_dof only).
    pub tilt_deg: Option<f64>,
}

/// Largest spring axis tilt accepted, degrees (a small misalignment).
pub const MAX_TILT_DEG: f64 = 10.0;

/// The `[separation]` table, in config units. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct SeparationConfig {
    /// `"pin_stop"` (default) or `"paper"`.
    pub model: SeparationModel,
    /// Initial offset x0 of the far edge, mm (Fig 3's abscissa); α0 = asin(x0 / 2R).
    pub offset_mm: f64,
    /// Azimuth of the skew's hinge on the joint circle, degrees from spring 1 towards the
    /// body's +y axis (default 0: the pitch plane; six_dof only).
    pub skew_azimuth_deg: f64,
    /// Roll rate of the stack (platform and booster together, about the common axis) at
    /// release, rad/s (default 0; six_dof only).
    pub roll_rate_rad_s: f64,
    /// Number of springs N.
    pub spring_count: usize,
    /// Maximum spring force F_max, N.
    pub spring_force_n: f64,
    /// Maximum spring compression x_max, mm.
    pub spring_compression_mm: f64,
    /// Pin stroke x_m, mm.
    pub stroke_mm: f64,
    /// Radius R of the joint circle, m (default: the platform's radius).
    pub joint_radius_m: Option<f64>,
    /// Distance from the platform's CG back to its base plane, m (default: platform
    /// `length_m − cg_from_nose_m`). Pin-stop model only.
    pub platform_cg_to_joint_m: Option<f64>,
    /// Distance from the booster's CG forward to its front face, m (default: the booster's
    /// `cg_from_front_m`). Pin-stop only.
    pub booster_cg_to_joint_m: Option<f64>,
    /// Per-spring force scales, whole-array form (length N).
    pub force_scales: Option<Vec<f64>>,
    /// Per-spring release delays, ms, whole-array form (length N).
    pub release_delays_ms: Option<Vec<f64>>,
    /// Per-spring axis tilts, degrees, whole-array form (length N; six_dof only).
    pub tilts_deg: Option<Vec<f64>>,
    /// Per-spring settings, one table per spring (length N).
    pub springs: Option<Vec<SpringConfig>>,
    /// Longest separation before the phase fails, s.
    pub max_duration_s: f64,
    /// History sampling interval, s.
    pub output_interval_s: f64,
    /// The stack's trajectory state when separation runs first.
    pub initial: Option<InitialStateConfig>,
}

impl Default for SeparationConfig {
    fn default() -> Self {
        Self {
            model: SeparationModel::default(),
            offset_mm: 0.0,
            skew_azimuth_deg: 0.0,
            roll_rate_rad_s: 0.0,
            spring_count: DEFAULT_SPRING_COUNT,
            spring_force_n: DEFAULT_SPRING_FORCE_N,
            spring_compression_mm: DEFAULT_COMPRESSION_M * 1e3,
            stroke_mm: DEFAULT_STROKE_M * 1e3,
            joint_radius_m: None,
            platform_cg_to_joint_m: None,
            booster_cg_to_joint_m: None,
            force_scales: None,
            release_delays_ms: None,
            tilts_deg: None,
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
        let mut c = checks.at(path);
        let n = self.spring_count;
        if n == 0 || n > MAX_SPRINGS {
            c.push(
                "spring_count",
                format!("must be in [1, {MAX_SPRINGS}] (got {n})"),
            );
        }
        // the paper's springs push with 410 N each
        let force = mag(1e6, 1e4, "a separation spring's force in N");
        c.positive_within("spring_force_n", self.spring_force_n, force);
        let (compression, stroke) = (self.spring_compression_mm, self.stroke_mm);
        let what = "a separation spring's compression in mm";
        let compression_ok =
            c.positive_within("spring_compression_mm", compression, mag(1e4, 500.0, what));
        if c.positive_within("stroke_mm", stroke, mag(1e4, 500.0, "a pin stroke in mm"))
            && compression_ok
            && stroke > compression
        {
            c.push(
                "stroke_mm",
                format!(
                    "the stroke must not exceed the spring compression spring_compression_mm = {compression} \
                     (got {stroke}): beyond it the spring would pull"
                ),
            );
        }
        let joint = mag(MAX_VEHICLE_LENGTH_M, 10.0, "a joint radius in m");
        c.positive_within("joint_radius_m", self.joint_radius_m, joint);
        c.non_negative("offset_mm", self.offset_mm);
        c.in_range("skew_azimuth_deg", self.skew_azimuth_deg, -360.0, 360.0);
        // 10 rev/s is no spin-stabilised platform's (spin-up motors give a few rev/s at most)
        c.in_range(
            "roll_rate_rad_s",
            self.roll_rate_rad_s,
            -20.0 * PI,
            20.0 * PI,
        );
        if let Some(r) = self.joint_radius_m {
            if r > 0.0 && self.offset_mm > 2e3 * r {
                let msg = format!(
                    "must be at most the joint diameter 2R = {} mm (got {})",
                    2e3 * r,
                    self.offset_mm
                );
                c.push("offset_mm", msg);
            }
        }
        let distance = mag(MAX_VEHICLE_LENGTH_M, 20.0, "a distance on the vehicle in m");
        c.finite_within(
            "platform_cg_to_joint_m",
            self.platform_cg_to_joint_m,
            distance,
        );
        c.finite_within(
            "booster_cg_to_joint_m",
            self.booster_cg_to_joint_m,
            distance,
        );
        if self.model == SeparationModel::Paper {
            if self.platform_cg_to_joint_m.is_some() {
                c.ignored("platform_cg_to_joint_m", "with model = \"paper\"");
            }
            if self.booster_cg_to_joint_m.is_some_and(|d| d != 0.0) {
                c.ignored("booster_cg_to_joint_m", "with model = \"paper\"");
            }
        }
        if self
            .initial
            .as_ref()
            .is_some_and(|i| i.pitch_rate_rad_s != 0.0)
        {
            c.ignored(
                "initial.pitch_rate_rad_s",
                "by separation: the mated stack starts with the bodies' relative state of \
                 the spring model, not a pitch rate",
            );
        }
        c.phase_grid(self.max_duration_s, self.output_interval_s);
        let springs = self.springs(&mut c);
        SeparationParams {
            model: self.model,
            offset_m: self.offset_mm * 1e-3,
            skew_azimuth_rad: if self.skew_azimuth_deg.is_finite() {
                self.skew_azimuth_deg.to_radians()
            } else {
                0.0
            },
            roll_rate_rad_s: if self.roll_rate_rad_s.is_finite() {
                self.roll_rate_rad_s
            } else {
                0.0
            },
            springs,
            spring_force_n: self.spring_force_n,
            compression_m: self.spring_compression_mm * 1e-3,
            stroke_m: self.stroke_mm * 1e-3,
            joint_radius_m: self.joint_radius_m,
            platform_cg_to_joint_m: self.platform_cg_to_joint_m,
            booster_cg_to_joint_m: self.booster_cg_to_joint_m,
            max_duration_s: self.max_duration_s,
            history: HistoryMode::Interval(self.output_interval_s),
            initial: self
                .initial
                .as_ref()
                .map(|i| i.to_state(&c.key("initial"), c.checks())),
            // resolved from the coast by MissionSpec::resolve_shared_inputs
            ..SeparationParams::default()
        }
    }

    /// The per-spring force scales, release delays and tilts, from the table form `springs[j]`
    /// or the whole-array forms `force_scales[j]`, `release_delays_ms[j]`, `tilts_deg[j]`
    /// (both for one spring is an error).
    fn springs(&self, c: &mut At<'_>) -> Vec<SpringParams> {
        let n = self.spring_count;
        let n_ok = (1..=MAX_SPRINGS).contains(&n);
        for (key, len) in [
            ("force_scales", self.force_scales.as_ref().map(Vec::len)),
            (
                "release_delays_ms",
                self.release_delays_ms.as_ref().map(Vec::len),
            ),
            ("tilts_deg", self.tilts_deg.as_ref().map(Vec::len)),
            ("springs", self.springs.as_ref().map(Vec::len)),
        ] {
            if let Some(len) = len.filter(|len| n_ok && *len != n) {
                c.push(
                    key,
                    format!("must have spring_count = {n} entries (got {len})"),
                );
            }
        }
        let mut springs = vec![SpringParams::default(); if n_ok { n } else { 0 }];
        let at = |v: &Option<Vec<f64>>, j: usize| v.as_ref().and_then(|v| v.get(j).copied());
        for (j, spring) in springs.iter_mut().enumerate() {
            let entry = self.springs.as_ref().and_then(|s| s.get(j));
            let scale = pick(
                c,
                (
                    entry.and_then(|e| e.force_scale),
                    format!("springs[{j}].force_scale"),
                ),
                (at(&self.force_scales, j), format!("force_scales[{j}]")),
            );
            if let Some((s, key)) = scale {
                if c.non_negative_within(&key, s, mag(100.0, 2.0, "a spring force factor")) {
                    spring.force_scale = s;
                }
            }
            let delay = pick(
                c,
                (
                    entry.and_then(|e| e.release_delay_ms),
                    format!("springs[{j}].release_delay_ms"),
                ),
                (
                    at(&self.release_delays_ms, j),
                    format!("release_delays_ms[{j}]"),
                ),
            );
            if let Some((d, key)) = delay {
                if c.non_negative_within(&key, d, mag(1e6, 1e3, "a spring release delay in ms")) {
                    spring.release_delay_s = d * 1e-3;
                }
            }
            let tilt = pick(
                c,
                (
                    entry.and_then(|e| e.tilt_deg),
                    format!("springs[{j}].tilt_deg"),
                ),
                (at(&self.tilts_deg, j), format!("tilts_deg[{j}]")),
            );
            if let Some((d, key)) = tilt {
                if c.in_range(&key, d, -MAX_TILT_DEG, MAX_TILT_DEG) {
                    spring.tilt_rad = d.to_radians();
                }
            }
        }
        if !springs.is_empty() && springs.iter().all(|s| s.force_scale <= 0.0) {
            c.push(
                "springs",
                "every spring has force_scale 0: nothing would push",
            );
        }
        springs
    }
}

/// The per-spring value from the table form or the whole-array form, with the key it came
/// from (relative to the section); both given is an error.
fn pick(
    c: &mut At<'_>,
    (table, table_key): (Option<f64>, String),
    (array, array_key): (Option<f64>, String),
) -> Option<(f64, String)> {
    match (table, array) {
        (Some(_), Some(_)) => {
            let msg = format!("also given as {}: give one or the other", c.key(&array_key));
            c.push(&table_key, msg);
            None
        }
        (Some(v), None) => Some((v, table_key)),
        (None, Some(v)) => Some((v, array_key)),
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
    fn the_three_dimensional_keys_convert_and_name_their_bad_values() {
        let mut c = Checks::new();
        let p = parse(
            "spring_count = 3\nskew_azimuth_deg = 45\ntilts_deg = [1.0, 0.0, -2.0]\n\
             springs = [{}, {tilt_deg = 0.5}, {}]",
        )
        .to_params("separation", &mut c);
        let issues: Vec<_> = c.issues().iter().map(|i| i.path.as_str()).collect();
        assert_eq!(
            issues,
            ["separation.springs[1].tilt_deg"],
            "both forms for spring 2"
        );
        assert!((p.skew_azimuth_rad - 45f64.to_radians()).abs() < 1e-15);
        assert!((p.springs[0].tilt_rad - 1f64.to_radians()).abs() < 1e-15);
        assert!((p.springs[2].tilt_rad + 2f64.to_radians()).abs() < 1e-15);

        let mut c = Checks::new();
        parse("spring_count = 2\nskew_azimuth_deg = 400\nsprings = [{tilt_deg = 30}, {}]")
            .to_params("separation", &mut c);
        let paths: Vec<_> = c.issues().iter().map(|i| i.path.as_str()).collect();
        assert_eq!(
            paths,
            [
                "separation.skew_azimuth_deg",
                "separation.springs[0].tilt_deg"
            ]
        );
        let mut c = Checks::new();
        parse("spring_count = 2\ntilts_deg = [1.0]").to_params("separation", &mut c);
        assert_eq!(c.issues()[0].path, "separation.tilts_deg");
    }

    #[test]
    fn unknown_keys_are_rejected() {
        assert!(toml::from_str::<SeparationConfig>("offset = 3").is_err());
        assert!(toml::from_str::<SeparationConfig>("springs = [{scale = 1}]").is_err());
    }
}
