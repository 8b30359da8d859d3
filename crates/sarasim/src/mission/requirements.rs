//! Mission requirements (the scenario's optional `[requirements]` table) and their evaluation
//! against a mission's results.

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
}

impl Requirements {
    /// True when no limit is set.
    pub fn is_empty(&self) -> bool {
        self.max_g_m.is_none()
            && self.max_lateral_g.is_none()
            && self.max_aoa_at_deployment_rad.is_none()
            && self.max_splashdown_speed_m_s.is_none()
    }
}

use super::MissionResult;
use super::summary::{self, Extremum, MissionSummary};
use crate::phase::PhaseName;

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
    /// `max_aoa_at_deployment_deg`, `max_splashdown_speed_m_s`).
    pub name: &'static str,
    /// What is limited, in words.
    pub description: &'static str,
    /// Unit of `limit` and `value` (SI: `rad` for the angle).
    pub unit: &'static str,
    /// The limit, SI.
    pub limit: f64,
    /// The mission's value, SI (NaN when not evaluated). For the load and G_m limits the
    /// largest value of the mission; for the others the value at the event.
    pub value: f64,
    /// The verdict.
    pub verdict: Verdict,
    /// The phase where the limit is met or violated: for a violated maximum the first phase
    /// (and `time_s` the first instant) where the limit is exceeded; otherwise the phase of the
    /// value. `None` when not evaluated.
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
/// deployment (the end of the stabilisation; see [`MissionSummary`]) and the splashdown speed.
/// A value equal to its limit meets it.
pub fn evaluate(requirements: &Requirements, result: &MissionResult) -> Vec<RequirementCheck> {
    let s = MissionSummary::of(result);
    let mut out = Vec::new();
    let check = |name, description, unit, limit: f64, at: Option<Extremum>| {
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
            name,
            description,
            unit,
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
            "speed at splashdown",
            "m/s",
            limit,
            at,
        ));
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
}
