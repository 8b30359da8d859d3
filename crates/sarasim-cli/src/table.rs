//! The human-readable summary table printed by `sarasim run`.

use std::fmt::Write as _;

use sarasim::mission::{MissionResult, StartSource};
use sarasim::phase::PhaseName;

/// A value with about six significant digits; exponent notation outside [1e-3, 1e7); `-` for
/// NaN (a quantity that is undefined for this run).
pub fn format_value(v: f64) -> String {
    if v.is_nan() {
        return "-".to_owned();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.to_owned();
    }
    let a = v.abs();
    if a == 0.0 {
        return "0".to_owned();
    }
    if !(1e-3..1e7).contains(&a) {
        return format!("{v:.5e}");
    }
    let digits = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// One block per phase: a header with its mission-time span, sample count and where it started
/// (from `starts`: its own `[<phase>.initial]` or the end of the phase before it), then
/// `key  value` lines aligned (every time among them counts from the phase's start, but
/// `mission_time_start_s` and `mission_time_end_s`), then its warnings.
pub fn summary_table(result: &MissionResult, starts: &[(PhaseName, StartSource)]) -> String {
    let width = result
        .phases
        .iter()
        .flat_map(|r| r.summary.entries().iter().map(|e| e.key.len()))
        .max()
        .unwrap_or(0);
    let mut s = String::new();
    for (i, r) in result.phases.iter().enumerate() {
        if i > 0 {
            s.push('\n');
        }
        let t = r.history.column_index("t_s");
        let span = match (t, r.history.row(0), r.history.last()) {
            (Some(j), Some(first), Some(last)) => format!(
                "mission t = {} .. {} s, {} samples",
                format_value(first[j]),
                format_value(last[j]),
                r.history.len()
            ),
            _ => format!("{} samples", r.history.len()),
        };
        let from = match starts.iter().find(|(p, _)| *p == r.phase).map(|(_, s)| s) {
            Some(StartSource::Initial) => format!(", from [{}.initial]", r.phase),
            Some(StartSource::Previous(p)) => format!(", from the end of {p}"),
            None => String::new(),
        };
        let _ = writeln!(s, "{} ({span}{from})", r.phase);
        for e in r.summary.entries() {
            let _ = writeln!(s, "  {:<width$}  {:>14}", e.key, format_value(e.value));
        }
        for w in &r.warnings {
            let _ = writeln!(s, "  warning: {w}");
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_keep_six_significant_digits() {
        assert_eq!(format_value(250123.456), "250123");
        assert_eq!(format_value(0.114), "0.114");
        assert_eq!(format_value(1544.5), "1544.5");
        assert_eq!(format_value(9.5e-6), "9.50000e-6");
        assert_eq!(format_value(f64::NAN), "-");
        assert_eq!(format_value(-12.0), "-12");
    }
}
