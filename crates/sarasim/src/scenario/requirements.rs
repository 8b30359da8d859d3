//! `[requirements]`: limits the mission is checked against (and Monte Carlo campaigns give the
//! probability of meeting).
//!
//! ```toml
//! [requirements]
//! max_splashdown_speed_m_s = 12.0          # a shorthand (four exist)
//!
//! [[requirements.limits]]
//! output = "descent.opening_load_main_n"   # any <phase>.<summary key> or mission.<key>
//! max = 50e3                               # or min = ...; in the unit the key names
//! name = "main_opening_load"               # optional (default: <output>.<max|min>)
//! ```

use serde::Deserialize;

use super::{At, Checks};
use crate::mission::requirements::mission_keys;
use crate::mission::{OutputLimit, Requirements, Sense};
use crate::phase::PhaseName;

/// The `[requirements]` table, in config units. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct RequirementsConfig {
    /// Largest rotational microgravity level G_m (eq 12) during the coast, dimensionless.
    pub max_g_m: Option<f64>,
    /// Largest lateral load factor (eq 21), g.
    pub max_lateral_g: Option<f64>,
    /// Largest angle of attack at drag-chute deployment, deg.
    pub max_aoa_at_deployment_deg: Option<f64>,
    /// Largest splashdown speed, m/s.
    pub max_splashdown_speed_m_s: Option<f64>,
    /// Bounds on any output (`[[requirements.limits]]`).
    #[serde(default)]
    pub limits: Vec<LimitConfig>,
}

/// One `[[requirements.limits]]` entry.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct LimitConfig {
    /// The output: `<phase>.<summary key>` or `mission.<key>` (docs/outputs.md).
    pub output: String,
    /// Upper bound, in the unit the output's key names.
    pub max: Option<f64>,
    /// Lower bound, in the unit the output's key names.
    pub min: Option<f64>,
    /// The requirement's name (default `<output>.max` or `<output>.min`).
    pub name: Option<String>,
}

impl RequirementsConfig {
    /// Checks the table and converts it to SI; `path` is its key path (`requirements`),
    /// `configured` the phases the scenario configures (an output of another phase is an
    /// error: no run could measure it).
    pub fn to_params(
        &self,
        path: &str,
        checks: &mut Checks,
        configured: &[PhaseName],
    ) -> Requirements {
        let mut c = checks.at(path);
        c.positive("max_g_m", self.max_g_m);
        c.positive("max_lateral_g", self.max_lateral_g);
        c.positive("max_aoa_at_deployment_deg", self.max_aoa_at_deployment_deg);
        c.positive("max_splashdown_speed_m_s", self.max_splashdown_speed_m_s);
        let mut r = Requirements {
            max_g_m: self.max_g_m,
            max_lateral_g: self.max_lateral_g,
            max_aoa_at_deployment_rad: self.max_aoa_at_deployment_deg.map(f64::to_radians),
            max_splashdown_speed_m_s: self.max_splashdown_speed_m_s,
            limits: Vec::new(),
        };
        let mut names: Vec<String> = r.outputs().into_iter().map(|(n, ..)| n).collect();
        let mission = mission_keys();
        for (i, l) in self.limits.iter().enumerate() {
            let mut c = c.at(&format!("limits[{i}]"));
            if let Some(limit) = l.to_params(&mut c, configured, &mission) {
                if names.contains(&limit.name) {
                    let name = &limit.name;
                    c.push(
                        "name",
                        format!(
                            "a requirement named `{name}` is already set; give this one another \
                             `name`"
                        ),
                    );
                }
                names.push(limit.name.clone());
                r.limits.push(limit);
            }
        }
        r
    }
}

impl LimitConfig {
    fn to_params(
        &self,
        c: &mut At<'_>,
        configured: &[PhaseName],
        mission: &[String],
    ) -> Option<OutputLimit> {
        let output_key = c.key("output");
        let ok_output = check_output(&output_key, &self.output, c.checks(), configured, mission);
        let (sense, bound) = match (self.max, self.min) {
            (Some(b), None) => (Sense::Max, b),
            (None, Some(b)) => (Sense::Min, b),
            (Some(_), Some(_)) => {
                c.push(
                    "min",
                    "set `max` or `min`, not both (two limits on one output are two entries)",
                );
                return None;
            }
            (None, None) => {
                c.push(
                    "",
                    "needs a bound: `max = ...` (an upper limit) or `min = ...` (a lower limit)",
                );
                return None;
            }
        };
        let ok_bound = c.finite(sense.as_str(), bound);
        let name = self
            .name
            .clone()
            .unwrap_or_else(|| format!("{}.{}", self.output, sense.as_str()));
        if name.is_empty() || name.contains([',', '"', '\n', '\r']) || name.trim() != name {
            c.push(
                "name",
                format!("`{name}` cannot name a requirement (its column is req.<name>): use letters, digits, `_` and `.`"),
            );
            return None;
        }
        (ok_output && ok_bound).then_some(OutputLimit {
            name,
            output: self.output.clone(),
            sense,
            bound,
        })
    }
}

/// Checks what can be known of an output before any run: `<phase>.<key>` with a phase the
/// scenario configures, or `mission.<key>` with a key of the mission block. (A phase's own keys
/// depend on its configuration and are checked after the first run.)
fn check_output(
    path: &str,
    output: &str,
    checks: &mut Checks,
    configured: &[PhaseName],
    mission: &[String],
) -> bool {
    let phases: Vec<&str> = PhaseName::ALL.iter().map(|p| p.as_str()).collect();
    let Some((head, key)) = output.split_once('.').filter(|(_, k)| !k.is_empty()) else {
        checks.push(
            path,
            format!(
                "`{output}` is not an output: write `<phase>.<summary key>` ({}) or \
                 `mission.<key>`, as the columns of runs.csv (docs/outputs.md)",
                phases.join(", ")
            ),
        );
        return false;
    };
    if head == "mission" {
        if !mission.iter().any(|k| k == key) {
            checks.push(
                path,
                format!(
                    "`{output}`: the mission block has no key `{key}`; its keys: {}",
                    mission.join(", ")
                ),
            );
            return false;
        }
        return true;
    }
    match head.parse::<PhaseName>() {
        Ok(p) if p.as_str() != head => {
            checks.push(
                path,
                format!("`{output}`: write the phase as its columns do, `{p}.{key}`"),
            );
            false
        }
        Ok(p) if !configured.contains(&p) => {
            checks.push(
                path,
                format!("`{output}`: the scenario has no [{p}] section, so no run measures it"),
            );
            false
        }
        Ok(_) => true,
        Err(_) => {
            checks.push(
                path,
                format!(
                    "`{output}`: `{head}` is neither a phase ({}) nor `mission`",
                    phases.join(", ")
                ),
            );
            false
        }
    }
}
