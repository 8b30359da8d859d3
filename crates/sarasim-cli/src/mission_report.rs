//! The mission-level part of `sarasim run`'s output: the mission summary
//! ([`sarasim::mission::MissionSummary`]) and the requirement checks
//! ([`sarasim::mission::evaluate`]) as a table block and as JSON, and the plots written under
//! `DIR/plots/`.
//!
//! JSON (added to `summary.json` and `--json` next to the phases):
//! - `"mission"`: the summary's scalars (unit-suffixed keys, NaN as `null`) plus
//!   `phase_max_axial_g`, `phase_max_lateral_g` and `phase_deployment` (phase names, `null`
//!   when undefined);
//! - `"requirements"`: one object per limit the scenario sets: `name`, `output` (the column it
//!   bounds), `sense` (`max`, `min`), `limit`, `value`, `unit` (the shorthands'; the angle in
//!   degrees, as its key says; empty for a `[[requirements.limits]]` entry, whose output names
//!   its unit), `verdict` (`met`, `violated`, `not evaluated`), `phase`, `time_s`.

use std::fmt::Write as _;
use std::path::PathBuf;

use sarasim::mission::{MissionResult, MissionSummary, RequirementCheck};
use serde_json::{Map, Value, json};

use crate::error::CliError;
use crate::outdir::OutDir;
use crate::plots::{self, PlotFormats};
use crate::report::{number, summary_object};
use crate::table::format_value;

/// The mission summary as a JSON object.
pub fn mission_json(summary: &MissionSummary) -> Value {
    let mut m: Map<String, Value> = summary_object(&summary.to_summary());
    let phase = |p: Option<sarasim::phase::PhaseName>| p.map_or(Value::Null, |p| p.as_str().into());
    m.insert(
        "phase_max_axial_g".into(),
        phase(summary.max_axial_g.map(|e| e.phase)),
    );
    m.insert(
        "phase_max_lateral_g".into(),
        phase(summary.max_lateral_g.map(|e| e.phase)),
    );
    m.insert(
        "phase_deployment".into(),
        phase(summary.deployment.map(|d| d.phase)),
    );
    Value::Object(m)
}

/// Limit and value of a check in the unit its key names (degrees for the angle).
fn display_units(c: &RequirementCheck) -> (f64, f64, &'static str) {
    if c.unit == "rad" {
        (c.limit.to_degrees(), c.value.to_degrees(), "deg")
    } else {
        (c.limit, c.value, c.unit)
    }
}

/// The requirement checks as a JSON array.
pub fn requirements_json(checks: &[RequirementCheck]) -> Value {
    Value::Array(
        checks
            .iter()
            .map(|c| {
                let (limit, value, unit) = display_units(c);
                json!({
                    "name": c.name,
                    "output": c.output,
                    "sense": c.sense.as_str(),
                    "limit": number(limit),
                    "value": number(value),
                    "unit": unit,
                    "verdict": c.verdict.as_str(),
                    "phase": c.phase.map(|p| p.as_str()),
                    "time_s": number(c.time_s),
                })
            })
            .collect(),
    )
}

/// Adds `"mission"` and `"requirements"` to a `summary.json` document (before its provenance
/// when it is an object).
pub fn extend_summary_json(doc: &mut Value, summary: &MissionSummary, checks: &[RequirementCheck]) {
    if let Value::Object(map) = doc {
        let provenance = map.remove("provenance");
        map.insert("mission".into(), mission_json(summary));
        map.insert("requirements".into(), requirements_json(checks));
        if let Some(p) = provenance {
            map.insert("provenance".into(), p);
        }
    }
}

/// The mission block of the summary table: the figures of merit with the phase and time where
/// they occur, then the requirements.
pub fn mission_table(summary: &MissionSummary, checks: &[RequirementCheck]) -> String {
    let mut s = String::new();
    let at = |phase: sarasim::phase::PhaseName, t: f64| {
        format!("  ({phase}, mission t = {} s)", format_value(t))
    };
    let mut line = |key: &str, value: f64, note: String| {
        let _ = writeln!(s, "  {key:<32}  {:>14}{note}", format_value(value));
    };
    line("flight_time_s", summary.flight_time_s, String::new());
    line(
        "time_below_1e-4_g_s",
        summary.time_below_1e4_g_s.unwrap_or(f64::NAN),
        String::new(),
    );
    line(
        "time_below_1e-5_g_s",
        summary.time_below_1e5_g_s.unwrap_or(f64::NAN),
        String::new(),
    );
    for (key, e) in [
        ("max_g_m", summary.max_g_m),
        ("max_axial_g", summary.max_axial_g),
        ("max_lateral_g", summary.max_lateral_g),
    ] {
        match e {
            Some(e) => line(key, e.value, at(e.phase, e.time_s)),
            None => line(key, f64::NAN, String::new()),
        }
    }
    match summary.deployment {
        Some(d) => {
            let note = at(d.phase, d.time_s);
            line(
                "aoa_at_deployment_deg",
                d.aoa_rad.to_degrees(),
                note.clone(),
            );
            line(
                "aoa_amplitude_at_deployment_deg",
                d.aoa_amplitude_rad.to_degrees(),
                String::new(),
            );
            line("velocity_at_deployment_m_s", d.speed_m_s, String::new());
            line("altitude_at_deployment_m", d.altitude_m, String::new());
        }
        None => line("aoa_at_deployment_deg", f64::NAN, String::new()),
    }
    match summary.splashdown {
        Some(sd) => {
            line("velocity_splashdown_m_s", sd.speed_m_s, String::new());
            line(
                "vertical_speed_splashdown_m_s",
                sd.vertical_speed_m_s,
                String::new(),
            );
            line(
                "horizontal_speed_splashdown_m_s",
                sd.horizontal_speed_m_s,
                String::new(),
            );
            line("downrange_splashdown_m", sd.downrange_m, String::new());
            line("crossrange_splashdown_m", sd.crossrange_m, String::new());
            if let Some((lat, lon)) = sd.latitude_longitude_deg {
                line("latitude_splashdown_deg", lat, String::new());
                // to the micro-degree (0.1 m) in words: what a recovery team reads out
                line(
                    "longitude_splashdown_deg",
                    lon,
                    format!("  ({})", lat_lon_words(lat, lon)),
                );
            }
        }
        None => line("velocity_splashdown_m_s", f64::NAN, String::new()),
    }
    let mut out = format!("mission\n{s}");
    if !checks.is_empty() {
        out.push_str("\nrequirements\n");
        for c in checks {
            let (limit, value, unit) = display_units(c);
            let unit = if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            };
            let place = c
                .phase
                .map(|p| format!(" in {p} at mission t = {} s", format_value(c.time_s)))
                .unwrap_or_default();
            let _ = writeln!(
                out,
                "  {:<28} {:<13} {} {}{unit}, value {}{unit}{place}",
                c.name,
                c.verdict.as_str(),
                match c.sense {
                    sarasim::mission::Sense::Max => "limit",
                    sarasim::mission::Sense::Min => "lower limit",
                },
                format_value(limit),
                format_value(value),
            );
        }
    }
    out
}

/// Writes every mission plot as `DIR/plots/<name>.svg` and/or `.png` (as `formats` says),
/// drawn in parallel; returns the paths.
pub fn write_plots(
    out: &OutDir,
    result: &MissionResult,
    formats: PlotFormats,
) -> Result<Vec<PathBuf>, CliError> {
    plots::write_all(out, "plots", &plots::mission_plots(result), formats)
}

/// Latitude and longitude as `1.664793° S, 43.742726° W` (six decimals of a degree, 0.1 m).
pub fn lat_lon_words(latitude_deg: f64, longitude_deg: f64) -> String {
    let ns = if latitude_deg < 0.0 { 'S' } else { 'N' };
    let ew = if longitude_deg < 0.0 { 'W' } else { 'E' };
    format!(
        "{:.6}° {ns}, {:.6}° {ew}",
        latitude_deg.abs(),
        longitude_deg.abs()
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use sarasim::mission::{Requirements, evaluate};

    #[test]
    fn empty_mission_has_undefined_figures_and_no_requirement_lines() {
        let r = MissionResult::default();
        let s = MissionSummary::of(&r);
        let checks = evaluate(&Requirements::default(), &r);
        let text = mission_table(&s, &checks);
        assert!(text.starts_with("mission\n"));
        assert!(!text.contains("requirements"));
        let mut doc = json!({"provenance": {}});
        extend_summary_json(&mut doc, &s, &checks);
        assert!(doc["mission"]["flight_time_s"].is_null());
        let keys: Vec<_> = doc.as_object().unwrap().keys().cloned().collect();
        assert_eq!(keys, ["mission", "requirements", "provenance"]);
    }

    #[test]
    fn not_evaluated_requirement_is_listed_in_degrees() {
        let r = MissionResult::default();
        let req = Requirements {
            max_aoa_at_deployment_rad: Some(10f64.to_radians()),
            ..Requirements::default()
        };
        let checks = evaluate(&req, &r);
        let v = requirements_json(&checks);
        assert_eq!(v[0]["unit"], "deg");
        assert!((v[0]["limit"].as_f64().unwrap() - 10.0).abs() < 1e-12);
        assert_eq!(v[0]["verdict"], "not evaluated");
        assert!(mission_table(&MissionSummary::of(&r), &checks).contains("not evaluated"));
    }
}
