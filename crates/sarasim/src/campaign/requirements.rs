//! The requirements a campaign reports on: the limits of the scenario's `[requirements]` table
//! in config units, and the output columns that hold the values they limit.
//!
//! The verdicts themselves come from [`crate::mission::requirements::evaluate`] (the same as
//! `sarasim run`'s), one per run, and are written to `runs.csv` as `req.<name>` columns
//! (1 met, 0 violated, empty when not evaluated, e.g. when the phase that measures it did not
//! run), so that a merged or resumed campaign counts them without re-running anything:
//!
//! | requirement | value (output column) |
//! | --- | --- |
//! | `max_g_m` | `mission.max_g_m`: largest G_m (eq 12) during the coast |
//! | `max_lateral_g` | `mission.max_lateral_g`: largest lateral load factor (eq 21) of any phase |
//! | `max_aoa_at_deployment_deg` | `mission.aoa_amplitude_at_deployment_deg` |
//! | `max_splashdown_speed_m_s` | `mission.velocity_splashdown_m_s` |

use serde::Serialize;

use crate::mission::Requirements;

/// The prefix of the requirement verdict columns.
pub const COLUMN_PREFIX: &str = "req.";

/// One requirement as a campaign checks it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RequirementCheck {
    /// The `[requirements]` key (`max_g_m`), in config units.
    pub name: String,
    /// The limit, in the unit of `name` (degrees for the angle of attack).
    pub limit: f64,
    /// The output columns holding the value the limit applies to.
    pub outputs: Vec<String>,
}

impl RequirementCheck {
    /// The CSV column of the verdict, `req.<name>`.
    pub fn column(&self) -> String {
        format!("{COLUMN_PREFIX}{}", self.name)
    }
}

/// The checks of every limit that `requirements` sets, in the table's order.
pub fn checks(requirements: &Requirements) -> Vec<RequirementCheck> {
    let mut out = Vec::new();
    let mut add = |name: &str, limit: Option<f64>, outputs: &[&str]| {
        if let Some(limit) = limit {
            out.push(RequirementCheck {
                name: name.to_owned(),
                limit,
                outputs: outputs.iter().map(|s| (*s).to_owned()).collect(),
            });
        }
    };
    add("max_g_m", requirements.max_g_m, &["mission.max_g_m"]);
    add(
        "max_lateral_g",
        requirements.max_lateral_g,
        &["mission.max_lateral_g"],
    );
    add(
        "max_aoa_at_deployment_deg",
        requirements.max_aoa_at_deployment_rad.map(f64::to_degrees),
        &["mission.aoa_amplitude_at_deployment_deg"],
    );
    add(
        "max_splashdown_speed_m_s",
        requirements.max_splashdown_speed_m_s,
        &["mission.velocity_splashdown_m_s"],
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::MissionResult;
    use crate::mission::requirements::evaluate;

    #[test]
    fn every_limit_has_a_column_named_like_the_mission_evaluation() {
        let req = Requirements {
            max_g_m: Some(1e-5),
            max_lateral_g: Some(2.0),
            max_aoa_at_deployment_rad: Some(10f64.to_radians()),
            max_splashdown_speed_m_s: Some(12.0),
        };
        let c = checks(&req);
        let names: Vec<&str> = c.iter().map(|c| c.name.as_str()).collect();
        let evaluated: Vec<&str> = evaluate(&req, &MissionResult::default())
            .iter()
            .map(|v| v.name)
            .collect();
        assert_eq!(names, evaluated);
        assert_eq!(c[0].column(), "req.max_g_m");
        // Config units: the angle in degrees.
        assert!((c[2].limit - 10.0).abs() < 1e-12);
        assert!(checks(&Requirements::default()).is_empty());
    }
}
