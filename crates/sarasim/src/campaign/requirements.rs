//! The requirements a campaign reports on: the limits of the scenario's `[requirements]` table
//! in config units, and the output columns that hold the values they limit.
//!
//! The verdicts themselves come from [`crate::mission::requirements::evaluate`] (the same as
//! `sarasim run`'s), one per run, and are written to `runs.csv` as `req.<name>` columns
//! (1 met, 0 violated, empty when not evaluated, e.g. when the phase that measures it did not
//! run), so that a merged or resumed campaign counts them without re-running anything:
//!
//! Each requirement bounds one output column (`mission.*` or `phase.key`): the four shorthand
//! keys of `[requirements]` bound `mission.max_g_m`, `mission.max_lateral_g`,
//! `mission.aoa_amplitude_at_deployment_deg` and `mission.velocity_splashdown_m_s` from above;
//! `[[requirements.limits]]` bound any output from above or below
//! ([`crate::mission::requirements`]).

use serde::Serialize;

use super::results::RunOutputs;
use crate::mission::requirements::check_outputs_with;
use crate::mission::{Requirements, Sense};
use crate::phase::PhaseName;

/// The prefix of the requirement verdict columns.
pub const COLUMN_PREFIX: &str = "req.";

/// One requirement as a campaign checks it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RequirementCheck {
    /// The `[requirements]` key (`max_g_m`) or the limit's name.
    pub name: String,
    /// The limit, in the unit of the output column (degrees for the angle of attack).
    pub limit: f64,
    /// Upper or lower bound.
    pub sense: Sense,
    /// The output columns holding the value the limit applies to.
    pub outputs: Vec<String>,
}

impl RequirementCheck {
    /// The CSV column of the verdict, `req.<name>`.
    pub fn column(&self) -> String {
        format!("{COLUMN_PREFIX}{}", self.name)
    }
}

/// The checks of every limit that `requirements` sets, in evaluation order.
pub fn checks(requirements: &Requirements) -> Vec<RequirementCheck> {
    requirements
        .outputs()
        .into_iter()
        .map(|(name, output, sense, limit)| RequirementCheck {
            name,
            limit,
            sense,
            outputs: vec![output],
        })
        .collect()
}

/// Checks that every limit of `requirements` names an output column of `row`'s phases, for
/// the phases that ran in it (a row with no output of a phase does not tell).
pub fn check_row_outputs(requirements: &Requirements, outputs: &RunOutputs) -> Result<(), String> {
    check_outputs_with(requirements, |phase: PhaseName| {
        let prefix = format!("{phase}.");
        let keys: Vec<String> = outputs
            .iter()
            .filter_map(|(k, _)| k.strip_prefix(&prefix).map(str::to_owned))
            .collect();
        (!keys.is_empty()).then_some(keys)
    })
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
            limits: Vec::new(),
        };
        let c = checks(&req);
        let names: Vec<&str> = c.iter().map(|c| c.name.as_str()).collect();
        let evaluated: Vec<String> = evaluate(&req, &MissionResult::default())
            .into_iter()
            .map(|v| v.name)
            .collect();
        assert_eq!(names, evaluated);
        assert_eq!(c[0].column(), "req.max_g_m");
        // Config units: the angle in degrees.
        assert!((c[2].limit - 10.0).abs() < 1e-12);
        assert!(checks(&Requirements::default()).is_empty());
    }

    #[test]
    fn a_row_without_the_limited_key_of_a_phase_that_ran_is_an_error_naming_its_keys() {
        let req = Requirements {
            limits: vec![crate::mission::OutputLimit {
                name: "x".into(),
                output: "descent.opening_load_mian_n".into(),
                sense: Sense::Max,
                bound: 1.0,
            }],
            ..Requirements::default()
        };
        let pairs = [
            ("descent.opening_load_main_n".to_owned(), 2.0),
            ("mission.max_g_m".to_owned(), 1e-6),
        ];
        let row = RunOutputs::from_pairs(pairs.clone());
        let e = check_row_outputs(&req, &row).unwrap_err();
        assert!(e.contains("requirements.limits[0].output"), "{e}");
        assert!(e.contains("`opening_load_mian_n`"), "{e}");
        assert!(e.contains("its keys: opening_load_main_n"), "{e}");
        // A row where the descent did not run (a failed run, or --phase) does not tell.
        let without_descent = RunOutputs::from_pairs(pairs[1..].to_vec());
        assert!(check_row_outputs(&req, &without_descent).is_ok());
    }
}
