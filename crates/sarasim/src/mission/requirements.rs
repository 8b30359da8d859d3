//! Mission requirements (the scenario's optional `[requirements]` table) and their evaluation
//! against a mission's results.
//!
//! A requirement is a bound on one output: any summary key of a phase (`descent.opening_load_main_n`)
//! or of the mission block (`mission.vertical_speed_splashdown_m_s`), an upper (`max`) or lower
//! (`min`) bound in the unit the key names ([`OutputLimit`]). The four keys of the table
//! (`max_g_m`, `max_lateral_g`, `max_aoa_at_deployment_deg`, `max_splashdown_speed_m_s`) are
//! shorthands for upper bounds on `mission.max_g_m`, `mission.max_lateral_g`,
//! `mission.aoa_amplitude_at_deployment_deg` and `mission.velocity_splashdown_m_s`; for them a
//! violation also names the first instant the limit is exceeded.

use serde::{Deserialize, Serialize};

use super::MissionResult;
use super::summary::{self, Extremum, MissionSummary};
use crate::history::Summary;
use crate::phase::PhaseName;

/// Whether a bound is an upper or a lower limit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sense {
    /// The value must not exceed the bound.
    #[default]
    Max,
    /// The value must not fall below the bound.
    Min,
}

impl Sense {
    /// `max` or `min`.
    pub fn as_str(self) -> &'static str {
        match self {
            Sense::Max => "max",
            Sense::Min => "min",
        }
    }

    /// `<=` or `>=`: how the value compares with the bound when the requirement is met.
    pub fn symbol(self) -> &'static str {
        match self {
            Sense::Max => "<=",
            Sense::Min => ">=",
        }
    }

    /// True when `value` meets `bound` (a value equal to its bound meets it); false for NaN.
    pub fn holds(self, value: f64, bound: f64) -> bool {
        match self {
            Sense::Max => value <= bound,
            Sense::Min => value >= bound,
        }
    }
}

/// A bound on one output of the mission (an entry of `[[requirements.limits]]`).
#[derive(Clone, Debug, PartialEq)]
pub struct OutputLimit {
    /// The requirement's name (its campaign column is `req.<name>`).
    pub name: String,
    /// The output: `<phase>.<summary key>` or `mission.<key>`.
    pub output: String,
    /// Upper or lower bound.
    pub sense: Sense,
    /// The bound, in the unit the output's key names.
    pub bound: f64,
}

/// Limits a mission must respect. `None` means "not required".
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Requirements {
    /// Largest rotational microgravity level G_m = l_m ω²/g0 (eq 12) during the coast.
    pub max_g_m: Option<f64>,
    /// Largest lateral load factor G_l (eq 21), g.
    pub max_lateral_g: Option<f64>,
    /// Largest angle of attack (amplitude) at drag-chute deployment, rad.
    pub max_aoa_at_deployment_rad: Option<f64>,
    /// Largest splashdown speed, m/s.
    pub max_splashdown_speed_m_s: Option<f64>,
    /// Bounds on any output, in the order of the scenario's `[[requirements.limits]]`.
    pub limits: Vec<OutputLimit>,
}

impl Requirements {
    /// True when no limit is set.
    pub fn is_empty(&self) -> bool {
        self.max_g_m.is_none()
            && self.max_lateral_g.is_none()
            && self.max_aoa_at_deployment_rad.is_none()
            && self.max_splashdown_speed_m_s.is_none()
            && self.limits.is_empty()
    }

    /// Every requirement as (name, output column, sense, bound in the column's unit), in
    /// evaluation order: the shorthands that are set, then the limits.
    pub fn outputs(&self) -> Vec<(String, String, Sense, f64)> {
        let mut out = Vec::new();
        for (name, output, bound) in [
            ("max_g_m", SHORTHAND_OUTPUTS[0], self.max_g_m),
            ("max_lateral_g", SHORTHAND_OUTPUTS[1], self.max_lateral_g),
            (
                "max_aoa_at_deployment_deg",
                SHORTHAND_OUTPUTS[2],
                self.max_aoa_at_deployment_rad.map(f64::to_degrees),
            ),
            (
                "max_splashdown_speed_m_s",
                SHORTHAND_OUTPUTS[3],
                self.max_splashdown_speed_m_s,
            ),
        ] {
            if let Some(b) = bound {
                out.push((name.to_owned(), output.to_owned(), Sense::Max, b));
            }
        }
        for l in &self.limits {
            out.push((l.name.clone(), l.output.clone(), l.sense, l.bound));
        }
        out
    }
}

/// The output columns the four shorthand keys bound (`max_g_m`, `max_lateral_g`,
/// `max_aoa_at_deployment_deg`, `max_splashdown_speed_m_s`, in that order).
pub const SHORTHAND_OUTPUTS: [&str; 4] = [
    "mission.max_g_m",
    "mission.max_lateral_g",
    "mission.aoa_amplitude_at_deployment_deg",
    "mission.velocity_splashdown_m_s",
];

/// The keys of the mission block ([`MissionSummary::to_summary`]), in order: what a
/// `mission.<key>` output may name.
pub fn mission_keys() -> Vec<String> {
    MissionSummary::of(&MissionResult::default())
        .to_summary()
        .entries()
        .iter()
        .map(|e| e.key.clone())
        .collect()
}

/// The value of `output` (`<phase>.<key>` or `mission.<key>`) in `result`, whose mission
/// block is `mission`; `None` when the phase did not run or has no such key.
pub fn output_value(result: &MissionResult, mission: &Summary, output: &str) -> Option<f64> {
    let (head, key) = output.split_once('.')?;
    if head == "mission" {
        return mission.get(key);
    }
    let phase: PhaseName = head.parse().ok()?;
    result.phase(phase)?.summary.get(key)
}

/// Checks that every limit names a key its phase reports, for the phases of `result` that ran
/// (a phase's summary keys are known only once it has run: they depend on its configuration,
/// e.g. the parachutes' names). The error names each unknown output and the keys its phase
/// has.
pub fn check_outputs(requirements: &Requirements, result: &MissionResult) -> Result<(), String> {
    check_outputs_with(requirements, |phase| {
        result
            .phase(phase)
            .map(|p| p.summary.entries().iter().map(|e| e.key.clone()).collect())
    })
}

/// [`check_outputs`] with the summary keys of each phase that ran given by `phase_keys`
/// (`None`: the phase did not run, its limits are not checked).
pub fn check_outputs_with(
    requirements: &Requirements,
    phase_keys: impl Fn(PhaseName) -> Option<Vec<String>>,
) -> Result<(), String> {
    let mut problems = Vec::new();
    for (i, l) in requirements.limits.iter().enumerate() {
        let Some((head, key)) = l.output.split_once('.') else {
            continue;
        };
        let Ok(phase) = head.parse::<PhaseName>() else {
            continue;
        };
        let Some(keys) = phase_keys(phase) else {
            continue;
        };
        if !keys.iter().any(|k| k == key) {
            problems.push(format!(
                "requirements.limits[{i}].output: `{}` is not an output: the {phase} has no \
                 summary key `{key}`; its keys: {}",
                l.output,
                keys.join(", ")
            ));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("\n"))
    }
}

/// The verdict on one limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The mission respects the limit.
    Met,
    /// The mission exceeds the limit.
    Violated,
    /// The phase the limit concerns did not run (or produced no value).
    NotEvaluated,
}

impl Verdict {
    /// `met`, `violated` or `not evaluated`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Met => "met",
            Verdict::Violated => "violated",
            Verdict::NotEvaluated => "not evaluated",
        }
    }
}

/// One requirement evaluated against a mission.
#[derive(Clone, Debug, PartialEq)]
pub struct RequirementCheck {
    /// The key of the `[requirements]` table (`max_g_m`, `max_lateral_g`,
    /// `max_aoa_at_deployment_deg`, `max_splashdown_speed_m_s`) or the limit's name.
    pub name: String,
    /// What is limited, in words (for a limit: its output).
    pub description: String,
    /// The output it bounds (`mission.max_g_m`, `descent.opening_load_main_n`).
    pub output: String,
    /// Unit of `limit` and `value` for a shorthand (SI: `rad` for the angle); empty for a
    /// limit, whose output's key names its unit.
    pub unit: &'static str,
    /// Upper or lower bound.
    pub sense: Sense,
    /// The limit (SI for a shorthand; the output's unit for a limit).
    pub limit: f64,
    /// The mission's value, SI (NaN when not evaluated). For the load and G_m limits the
    /// largest value of the mission; for the others the value at the event.
    pub value: f64,
    /// The verdict.
    pub verdict: Verdict,
    /// The phase where the limit is met or violated: for a violated shorthand maximum the
    /// first phase (and `time_s` the first instant) where the limit is exceeded; otherwise the
    /// phase of the value (for a limit on a phase's output `time_s` is that phase's end; on a
    /// `mission.*` output `None` and NaN). `None` when not evaluated.
    pub phase: Option<PhaseName>,
    /// Mission time of that instant, s (NaN when not evaluated).
    pub time_s: f64,
}

impl RequirementCheck {
    /// True when the limit is met (false when violated or not evaluated).
    pub fn met(&self) -> bool {
        self.verdict == Verdict::Met
    }
}

/// Evaluates every limit `requirements` sets against `result`, in the order of the
/// `[requirements]` table: G_m during the coast (its `g_m` column, eq 12), the lateral load
/// factor (every phase's `lateral_g`, eq 21), the oscillation amplitude at drag-chute
/// deployment (the end of the stabilisation; see [`MissionSummary`]) and the splashdown speed;
/// then each of `requirements.limits` against its output's value ([`output_value`]). A value
/// equal to its limit meets it; a missing or NaN value is not evaluated.
pub fn evaluate(requirements: &Requirements, result: &MissionResult) -> Vec<RequirementCheck> {
    let s = MissionSummary::of(result);
    let mut out = Vec::new();
    let check =
        |name: &str, output: &str, description: &str, unit, limit: f64, at: Option<Extremum>| {
            let (value, phase, time_s) = at.map_or((f64::NAN, None, f64::NAN), |e| {
                (e.value, Some(e.phase), e.time_s)
            });
            let verdict = if !value.is_finite() {
                Verdict::NotEvaluated
            } else if value <= limit {
                Verdict::Met
            } else {
                Verdict::Violated
            };
            RequirementCheck {
                name: name.to_owned(),
                description: description.to_owned(),
                output: output.to_owned(),
                unit,
                sense: Sense::Max,
                limit,
                value,
                verdict,
                phase: if verdict == Verdict::NotEvaluated {
                    None
                } else {
                    phase
                },
                time_s: if verdict == Verdict::NotEvaluated {
                    f64::NAN
                } else {
                    time_s
                },
            }
        };
    if let Some(limit) = requirements.max_g_m {
        let mut c = check(
            "max_g_m",
            SHORTHAND_OUTPUTS[0],
            "largest rotational microgravity level G_m (eq 12) during the coast",
            "",
            limit,
            s.max_g_m,
        );
        if c.verdict == Verdict::Violated {
            if let Some(e) = result
                .phase(PhaseName::Coast)
                .and_then(|p| summary::first_exceedance_in(p, &["g_m"], limit))
            {
                c.time_s = e.time_s;
            }
        }
        out.push(c);
    }
    if let Some(limit) = requirements.max_lateral_g {
        let mut c = check(
            "max_lateral_g",
            SHORTHAND_OUTPUTS[1],
            "largest lateral load factor G_l (eq 21)",
            "g",
            limit,
            s.max_lateral_g,
        );
        if c.verdict == Verdict::Violated {
            if let Some(e) =
                summary::first_exceedance(result, &summary::LATERAL_LOAD_COLUMNS, limit)
            {
                c.phase = Some(e.phase);
                c.time_s = e.time_s;
            }
        }
        out.push(c);
    }
    if let Some(limit) = requirements.max_aoa_at_deployment_rad {
        let at = s.deployment.map(|d| Extremum {
            value: d.aoa_amplitude_rad,
            phase: d.phase,
            time_s: d.time_s,
        });
        out.push(check(
            "max_aoa_at_deployment_deg",
            SHORTHAND_OUTPUTS[2],
            "angle-of-attack amplitude at drag-chute deployment",
            "rad",
            limit,
            at,
        ));
    }
    if let Some(limit) = requirements.max_splashdown_speed_m_s {
        let at = s.splashdown.map(|sd| Extremum {
            value: sd.speed_m_s,
            phase: PhaseName::Descent,
            time_s: sd.time_s,
        });
        out.push(check(
            "max_splashdown_speed_m_s",
            SHORTHAND_OUTPUTS[3],
            "speed at splashdown",
            "m/s",
            limit,
            at,
        ));
    }
    if !requirements.limits.is_empty() {
        let mission = s.to_summary();
        for l in &requirements.limits {
            let value = output_value(result, &mission, &l.output).unwrap_or(f64::NAN);
            let verdict = if value.is_nan() {
                Verdict::NotEvaluated
            } else if l.sense.holds(value, l.bound) {
                Verdict::Met
            } else {
                Verdict::Violated
            };
            let phase = l
                .output
                .split_once('.')
                .and_then(|(head, _)| head.parse::<PhaseName>().ok())
                .filter(|_| verdict != Verdict::NotEvaluated);
            let time_s = phase
                .and_then(|p| result.phase(p))
                .map_or(f64::NAN, |p| p.end.time_s);
            out.push(RequirementCheck {
                name: l.name.clone(),
                description: l.output.clone(),
                output: l.output.clone(),
                unit: "",
                sense: l.sense,
                limit: l.bound,
                value,
                verdict,
                phase,
                time_s,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::summary::tests::synthetic_mission;

    fn all(g_m: f64, lateral: f64, aoa_deg: f64, splash: f64) -> Requirements {
        Requirements {
            max_g_m: Some(g_m),
            max_lateral_g: Some(lateral),
            max_aoa_at_deployment_rad: Some(aoa_deg.to_radians()),
            max_splashdown_speed_m_s: Some(splash),
            limits: Vec::new(),
        }
    }

    #[test]
    fn limits_above_the_mission_values_are_met_where_the_value_occurs() {
        // Synthetic mission: G_m 9.5e-6, lateral 6 g in the stabilisation, amplitude 8° at
        // deployment, splashdown 10.5 m/s.
        let checks = evaluate(&all(1e-5, 7.0, 10.0, 12.0), &synthetic_mission());
        assert_eq!(checks.len(), 4);
        assert!(checks.iter().all(RequirementCheck::met), "{checks:#?}");
        assert_eq!(checks[0].phase, Some(PhaseName::Coast));
        assert_eq!(checks[1].phase, Some(PhaseName::Stabilization));
        assert!((checks[1].time_s - 560.0).abs() < 1e-9);
        assert_eq!(checks[2].phase, Some(PhaseName::Stabilization));
        assert!((checks[2].value.to_degrees() - 8.0).abs() < 1e-9);
        assert_eq!(checks[3].phase, Some(PhaseName::Descent));
        assert!((checks[3].value - 10.5).abs() < 1e-12);
    }

    #[test]
    fn violated_limits_name_the_first_phase_that_exceeds_them() {
        let checks = evaluate(&all(1e-6, 1.5, 5.0, 10.0), &synthetic_mission());
        assert!(
            checks.iter().all(|c| c.verdict == Verdict::Violated),
            "{checks:#?}"
        );
        // The entry's lateral load (2 g peak) crosses 1.5 g before the stabilisation's 6 g.
        assert_eq!(checks[1].phase, Some(PhaseName::Entry));
        assert!(checks[1].time_s < 500.0);
        assert!(
            (checks[1].value - 6.0).abs() < 1e-12,
            "value is the mission maximum"
        );
    }

    #[test]
    fn a_value_equal_to_its_limit_meets_it_and_absent_phases_are_not_evaluated() {
        let r = Requirements {
            max_splashdown_speed_m_s: Some(10.5),
            ..Requirements::default()
        };
        let checks = evaluate(&r, &synthetic_mission());
        assert_eq!(checks.len(), 1);
        assert_eq!(checks[0].verdict, Verdict::Met);
        let mut m = synthetic_mission();
        m.phases.retain(|p| p.phase == PhaseName::Separation);
        let checks = evaluate(&all(1e-5, 7.0, 10.0, 12.0), &m);
        assert!(
            checks
                .iter()
                .all(|c| c.verdict == Verdict::NotEvaluated && c.phase.is_none()),
            "{checks:#?}"
        );
        assert!(evaluate(&Requirements::default(), &m).is_empty());
    }

    fn limit(output: &str, sense: Sense, bound: f64) -> OutputLimit {
        OutputLimit {
            name: format!("{output}.{}", sense.as_str()),
            output: output.to_owned(),
            sense,
            bound,
        }
    }

    #[test]
    fn a_limit_on_any_output_compares_its_value_with_the_bound_in_its_sense() {
        // Synthetic mission: splashdown 10.5 m/s (descent summary and mission block),
        // lateral 6 g in the stabilisation.
        let m = synthetic_mission();
        let r = Requirements {
            limits: vec![
                limit("descent.velocity_splashdown_m_s", Sense::Max, 11.0),
                limit("descent.velocity_splashdown_m_s", Sense::Max, 10.0),
                limit("descent.velocity_splashdown_m_s", Sense::Min, 10.5),
                limit("descent.velocity_splashdown_m_s", Sense::Min, 10.6),
                limit("mission.max_lateral_g", Sense::Max, 5.0),
                limit("mission.velocity_splashdown_m_s", Sense::Max, 10.5),
            ],
            ..Requirements::default()
        };
        let checks = evaluate(&r, &m);
        let verdicts: Vec<Verdict> = checks.iter().map(|c| c.verdict).collect();
        assert_eq!(
            verdicts,
            [
                Verdict::Met,
                Verdict::Violated,
                Verdict::Met, // equal to a lower bound meets it
                Verdict::Violated,
                Verdict::Violated,
                Verdict::Met,
            ]
        );
        assert!((checks[0].value - 10.5).abs() < 1e-12);
        assert_eq!(checks[0].name, "descent.velocity_splashdown_m_s.max");
        assert_eq!(checks[0].phase, Some(PhaseName::Descent));
        let descent_end = m.phase(PhaseName::Descent).unwrap().end.time_s;
        assert!((checks[0].time_s - descent_end).abs() < 1e-12);
        assert_eq!(checks[2].sense, Sense::Min);
        // A mission output: the value of the mission block, no phase.
        assert!((checks[4].value - 6.0).abs() < 1e-12);
        assert_eq!(checks[4].phase, None);
        // The same verdict as the shorthand on the same output.
        let short = Requirements {
            max_splashdown_speed_m_s: Some(10.5),
            ..Requirements::default()
        };
        assert_eq!(evaluate(&short, &m)[0].verdict, checks[5].verdict);
    }

    #[test]
    fn a_limit_on_a_phase_that_did_not_run_is_not_evaluated() {
        let mut m = synthetic_mission();
        m.phases.retain(|p| p.phase != PhaseName::Descent);
        let r = Requirements {
            limits: vec![
                limit("descent.velocity_splashdown_m_s", Sense::Max, 11.0),
                limit("mission.velocity_splashdown_m_s", Sense::Min, 1.0),
            ],
            ..Requirements::default()
        };
        let checks = evaluate(&r, &m);
        assert!(
            checks
                .iter()
                .all(|c| c.verdict == Verdict::NotEvaluated && c.phase.is_none()),
            "{checks:#?}"
        );
        assert!(
            check_outputs(&r, &m).is_ok(),
            "the descent did not run: unknown, not wrong"
        );
    }

    #[test]
    fn a_limit_on_a_key_its_phase_does_not_report_names_the_keys_it_has() {
        let m = synthetic_mission();
        let r = Requirements {
            limits: vec![limit("descent.velocity_splashdwn_m_s", Sense::Max, 11.0)],
            ..Requirements::default()
        };
        let e = check_outputs(&r, &m).unwrap_err();
        assert!(e.starts_with("requirements.limits[0].output"), "{e}");
        assert!(e.contains("velocity_splashdown_m_s"), "{e}");
        let ok = Requirements {
            limits: vec![limit("descent.velocity_splashdown_m_s", Sense::Max, 11.0)],
            ..Requirements::default()
        };
        assert!(check_outputs(&ok, &m).is_ok());
    }

    #[test]
    fn the_shorthands_bound_their_mission_outputs_from_above() {
        let r = all(1e-5, 7.0, 10.0, 12.0);
        let outputs = r.outputs();
        assert_eq!(outputs.len(), 4);
        for ((name, output, sense, _), want) in outputs.iter().zip(SHORTHAND_OUTPUTS) {
            assert_eq!(output, want, "{name}");
            assert_eq!(*sense, Sense::Max);
            let key = want.strip_prefix("mission.").unwrap();
            assert!(mission_keys().iter().any(|k| k == key), "{key}");
        }
        // The angle in the unit of its output column, degrees.
        assert!((outputs[2].3 - 10.0).abs() < 1e-12);
        let checks = evaluate(&r, &synthetic_mission());
        let outs: Vec<&str> = checks.iter().map(|c| c.output.as_str()).collect();
        assert_eq!(outs, SHORTHAND_OUTPUTS);
    }
}
