//! Requirement verdicts of one campaign run, from its summary scalars.
//!
//! Each limit of the scenario's `[requirements]` table is compared with the largest of the
//! output columns (`phase.key`) that measure it:
//!
//! | requirement | output columns | met when |
//! | --- | --- | --- |
//! | `max_g_m` | `coast.g_m_rotation` (eq 12, l_m ω²/g0) | value ≤ limit |
//! | `max_lateral_g` | `entry.max_lateral_g`, `stabilization.max_lateral_g` (eq 21) | largest ≤ limit |
//! | `max_aoa_at_deployment_deg` | `stabilization.aoa_amplitude_end_deg` (amplitude at drag-chute deployment) | value ≤ limit |
//! | `max_splashdown_speed_m_s` | `descent.velocity_splashdown_m_s` | value ≤ limit |
//!
//! A verdict is undetermined (no trial) when none of its columns is present and finite, e.g.
//! when the phase that measures it was not run. Verdicts are a function of the row's output
//! columns alone, so a merged or resumed campaign recomputes nothing and `runs.csv` carries
//! them as `req.<name>` columns (1 met, 0 not met, empty undetermined).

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
    /// The output columns compared with the limit; the largest present one counts.
    pub outputs: Vec<String>,
}

impl RequirementCheck {
    /// The CSV column of the verdict, `req.<name>`.
    pub fn column(&self) -> String {
        format!("{COLUMN_PREFIX}{}", self.name)
    }

    /// The verdict from a lookup of output columns: `Some(true)` when the largest finite
    /// measured value is at most the limit, `None` when nothing is measured.
    pub fn verdict(&self, output: impl Fn(&str) -> Option<f64>) -> Option<bool> {
        let worst = self
            .outputs
            .iter()
            .filter_map(|c| output(c))
            .filter(|v| v.is_finite())
            .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
        worst.map(|w| w <= self.limit)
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
    add("max_g_m", requirements.max_g_m, &["coast.g_m_rotation"]);
    add(
        "max_lateral_g",
        requirements.max_lateral_g,
        &["entry.max_lateral_g", "stabilization.max_lateral_g"],
    );
    add(
        "max_aoa_at_deployment_deg",
        requirements.max_aoa_at_deployment_rad.map(f64::to_degrees),
        &["stabilization.aoa_amplitude_end_deg"],
    );
    add(
        "max_splashdown_speed_m_s",
        requirements.max_splashdown_speed_m_s,
        &["descent.velocity_splashdown_m_s"],
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdict_takes_the_worst_measured_value_and_skips_unmeasured() {
        let req = Requirements {
            max_lateral_g: Some(2.0),
            max_splashdown_speed_m_s: Some(12.0),
            ..Requirements::default()
        };
        let c = checks(&req);
        assert_eq!(c.len(), 2);
        assert_eq!(c[0].column(), "req.max_lateral_g");
        let outputs = |entry: f64, stab: f64| {
            move |k: &str| match k {
                "entry.max_lateral_g" => Some(entry),
                "stabilization.max_lateral_g" => Some(stab),
                _ => None,
            }
        };
        assert_eq!(c[0].verdict(outputs(1.0, 1.5)), Some(true));
        assert_eq!(c[0].verdict(outputs(1.0, 2.5)), Some(false));
        assert_eq!(
            c[0].verdict(outputs(f64::NAN, 2.0)),
            Some(true),
            "limit inclusive"
        );
        assert_eq!(c[1].verdict(outputs(1.0, 1.0)), None, "no descent column");
    }
}
