//! The mission summary: the figures of merit of a whole flight, gathered from the phases'
//! histories and summaries.
//!
//! - Total flight time: end of the last phase minus the first sample of the first phase, s.
//! - Microgravity windows: the coast's `time_below_1e-4_g_s` and `time_below_1e-5_g_s` (time
//!   during which the residual acceleration at the experiment, `g_residual` = rotation (eq 12)
//!   plus drag (their upper bound in the plane, their vector sum in three dimensions), is
//!   below 1e-4 g0 and 1e-5 g0; see [`crate::phase::microgravity`]).
//! - Largest rotational microgravity level G_m = l_m ω²/g0 (eq 12) during the coast (its
//!   `g_m` column, or its `g_m_rotation` summary key).
//! - Largest axial and lateral load factors and where they occur (phase, mission time): the
//!   phases' own maxima, located inside the integration steps (`max_axial_g`,
//!   `max_lateral_g` (eq 21) of the atmospheric phases with their `time_max_*_s`; the
//!   descent's `max_load_g`, parachute riser tension / weight, which counts as axial since the
//!   risers pull along the platform's axis to within its small swing under the canopy); for a
//!   phase that reports none, the magnitudes of its `axial_g`, `lateral_g` or `load_g` history
//!   columns.
//! - Drag-chute deployment: the end of the stabilisation phase (the start of the descent), its
//!   angle of attack, oscillation amplitude (`aoa_amplitude_end_deg`), speed and altitude; when
//!   the stabilisation did not run, the first sample of the descent.
//! - Splashdown: the descent's end, its speed (`velocity_splashdown_m_s`) and the downrange and
//!   crossrange distances of the end state (measured from the mission's start point).
//!
//! Undefined figures (a phase that did not run) are `None` in [`MissionSummary`] and NaN in
//! its keyed [`Summary`] form. Units SI except where a key names degrees.

use crate::history::{History, Summary};
use crate::phase::{PhaseName, PhaseResult};
use crate::state::wrap_angle;

use super::MissionResult;

/// The microgravity thresholds of the summary, in g0 (the coast reports one window each).
pub const MICROGRAVITY_LEVELS_G: [f64; 2] = [1e-4, 1e-5];

/// The largest value of a quantity over the mission and where it occurs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extremum {
    /// The value, in the unit of the quantity.
    pub value: f64,
    /// The phase in which it occurs.
    pub phase: PhaseName,
    /// Mission time at which it occurs, s.
    pub time_s: f64,
}

/// The state at drag-chute deployment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deployment {
    /// The phase whose state is used (the stabilisation's end, or the descent's start).
    pub phase: PhaseName,
    /// Mission time, s.
    pub time_s: f64,
    /// Altitude, m.
    pub altitude_m: f64,
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// Angle of attack α = θ − γ, rad (wrapped to (−π, π]).
    pub aoa_rad: f64,
    /// Amplitude of the pitch oscillation, rad (|α| when the phase reports no amplitude).
    pub aoa_amplitude_rad: f64,
}

/// The end of the descent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Splashdown {
    /// Mission time, s.
    pub time_s: f64,
    /// Speed at splashdown, m/s.
    pub speed_m_s: f64,
    /// Its vertical part, a speed (positive), m/s: the descent's
    /// `vertical_speed_splashdown_m_s` (NaN when the descent reports none).
    pub vertical_speed_m_s: f64,
    /// Its horizontal part (downrange and crossrange, the drift), m/s: the descent's
    /// `horizontal_speed_splashdown_m_s` (NaN when the descent reports none).
    pub horizontal_speed_m_s: f64,
    /// Ground distance from the mission's start point along the trajectory plane, m.
    pub downrange_m: f64,
    /// Distance normal to the trajectory plane (wind drift), m.
    pub crossrange_m: f64,
    /// Latitude and longitude of the splashdown point, deg, when the scenario places the
    /// flight (`[environment.site]`; the descent's `latitude_end_deg`, `longitude_end_deg`).
    pub latitude_longitude_deg: Option<(f64, f64)>,
}

/// The figures of merit of a mission. Fields are `None` when the phase they come from did not
/// run.
#[derive(Clone, Debug, PartialEq)]
pub struct MissionSummary {
    /// Mission time of the first sample, s.
    pub start_time_s: f64,
    /// Total flight time over the phases that ran, s.
    pub flight_time_s: f64,
    /// Time below 1e-4 g0 during the coast, s.
    pub time_below_1e4_g_s: Option<f64>,
    /// Time below 1e-5 g0 during the coast, s.
    pub time_below_1e5_g_s: Option<f64>,
    /// Largest G_m (eq 12) during the coast.
    pub max_g_m: Option<Extremum>,
    /// Largest axial load factor magnitude, g.
    pub max_axial_g: Option<Extremum>,
    /// Largest lateral load factor magnitude |G_l| (eq 21), g.
    pub max_lateral_g: Option<Extremum>,
    /// State at drag-chute deployment.
    pub deployment: Option<Deployment>,
    /// Splashdown.
    pub splashdown: Option<Splashdown>,
}

/// Summary keys (value, time from the phase start) of the phases' own axial load maxima, g:
/// located inside the integration steps, so preferred to the sampled history columns.
pub const AXIAL_LOAD_KEYS: [(&str, &str); 2] = [
    ("max_axial_g", "time_max_axial_g_s"),
    ("max_load_g", "time_max_load_s"),
];
/// Summary keys of the phases' own lateral load maxima, g (see [`AXIAL_LOAD_KEYS`]).
pub const LATERAL_LOAD_KEYS: [(&str, &str); 1] = [("max_lateral_g", "time_max_lateral_g_s")];
/// History columns that count as axial load factors, g.
pub const AXIAL_LOAD_COLUMNS: [&str; 2] = ["axial_g", "load_g"];
/// History columns that count as lateral load factors, g.
pub const LATERAL_LOAD_COLUMNS: [&str; 1] = ["lateral_g"];

impl MissionSummary {
    /// Computes the summary of `result`.
    pub fn of(result: &MissionResult) -> Self {
        let start_time_s = result
            .phases
            .first()
            .map_or(f64::NAN, |p| first_time(&p.history).unwrap_or(p.end.time_s));
        let end_time_s = result.phases.last().map_or(f64::NAN, |p| p.end.time_s);
        let coast = result.phase(PhaseName::Coast);
        let coast_key = |key: &str| coast.and_then(|c| c.summary.get(key));
        let max_g_m = coast.and_then(|c| {
            column_max(c, &["g_m"]).or_else(|| {
                c.summary.get("g_m_rotation").map(|v| Extremum {
                    value: v,
                    phase: PhaseName::Coast,
                    time_s: first_time(&c.history).unwrap_or(c.end.time_s),
                })
            })
        });
        Self {
            start_time_s,
            flight_time_s: end_time_s - start_time_s,
            time_below_1e4_g_s: coast_key("time_below_1e-4_g_s"),
            time_below_1e5_g_s: coast_key("time_below_1e-5_g_s"),
            max_g_m,
            max_axial_g: mission_max(result, &AXIAL_LOAD_KEYS, &AXIAL_LOAD_COLUMNS),
            max_lateral_g: mission_max(result, &LATERAL_LOAD_KEYS, &LATERAL_LOAD_COLUMNS),
            deployment: deployment(result),
            splashdown: result.phase(PhaseName::Descent).map(|d| Splashdown {
                time_s: d.end.time_s,
                speed_m_s: d
                    .summary
                    .get("velocity_splashdown_m_s")
                    .unwrap_or(d.end.velocity_m_s),
                vertical_speed_m_s: d
                    .summary
                    .get("vertical_speed_splashdown_m_s")
                    .unwrap_or(f64::NAN),
                horizontal_speed_m_s: d
                    .summary
                    .get("horizontal_speed_splashdown_m_s")
                    .unwrap_or(f64::NAN),
                downrange_m: d.end.downrange_m,
                crossrange_m: d.end.crossrange_m,
                latitude_longitude_deg: d
                    .summary
                    .get(super::geo::LATITUDE_END_KEY)
                    .zip(d.summary.get(super::geo::LONGITUDE_END_KEY)),
            }),
        }
    }

    /// The summary as named scalars (unit-suffixed keys, NaN where undefined), for the
    /// writers: `flight_time_s`, `time_below_1e-4_g_s`, `time_below_1e-5_g_s`, `max_g_m`,
    /// `max_axial_g`, `mission_time_max_axial_g_s`, `max_lateral_g`,
    /// `mission_time_max_lateral_g_s` (mission times),
    /// `aoa_at_deployment_deg`, `aoa_amplitude_at_deployment_deg`,
    /// `velocity_at_deployment_m_s`, `altitude_at_deployment_m`, `velocity_splashdown_m_s`,
    /// `vertical_speed_splashdown_m_s`, `horizontal_speed_splashdown_m_s`,
    /// `downrange_splashdown_m`, `crossrange_splashdown_m` (and, for a flight with a site,
    /// `latitude_splashdown_deg`, `longitude_splashdown_deg`). The phases where the extrema occur
    /// are in the struct's fields.
    pub fn to_summary(&self) -> Summary {
        let nan = f64::NAN;
        let mut s = Summary::new();
        s.set("flight_time_s", self.flight_time_s);
        s.set(
            "time_below_1e-4_g_s",
            self.time_below_1e4_g_s.unwrap_or(nan),
        );
        s.set(
            "time_below_1e-5_g_s",
            self.time_below_1e5_g_s.unwrap_or(nan),
        );
        s.set("max_g_m", self.max_g_m.map_or(nan, |e| e.value));
        s.set("max_axial_g", self.max_axial_g.map_or(nan, |e| e.value));
        s.set(
            "mission_time_max_axial_g_s",
            self.max_axial_g.map_or(nan, |e| e.time_s),
        );
        s.set("max_lateral_g", self.max_lateral_g.map_or(nan, |e| e.value));
        s.set(
            "mission_time_max_lateral_g_s",
            self.max_lateral_g.map_or(nan, |e| e.time_s),
        );
        let d = self.deployment;
        s.set(
            "aoa_at_deployment_deg",
            d.map_or(nan, |d| d.aoa_rad.to_degrees()),
        );
        s.set(
            "aoa_amplitude_at_deployment_deg",
            d.map_or(nan, |d| d.aoa_amplitude_rad.to_degrees()),
        );
        s.set("velocity_at_deployment_m_s", d.map_or(nan, |d| d.speed_m_s));
        s.set("altitude_at_deployment_m", d.map_or(nan, |d| d.altitude_m));
        let sd = self.splashdown;
        s.set("velocity_splashdown_m_s", sd.map_or(nan, |s| s.speed_m_s));
        s.set(
            "vertical_speed_splashdown_m_s",
            sd.map_or(nan, |s| s.vertical_speed_m_s),
        );
        s.set(
            "horizontal_speed_splashdown_m_s",
            sd.map_or(nan, |s| s.horizontal_speed_m_s),
        );
        s.set("downrange_splashdown_m", sd.map_or(nan, |s| s.downrange_m));
        s.set(
            "crossrange_splashdown_m",
            sd.map_or(nan, |s| s.crossrange_m),
        );
        // only for a flight on the map, so that the keys of one without a site stay as they were
        if let Some((lat, lon)) = sd.and_then(|s| s.latitude_longitude_deg) {
            s.set("latitude_splashdown_deg", lat);
            s.set("longitude_splashdown_deg", lon);
        }
        s
    }
}

/// The first `t_s` sample of a history.
fn first_time(h: &History) -> Option<f64> {
    let j = h.column_index("t_s")?;
    h.row(0).map(|r| r[j])
}

/// The largest finite magnitude |v| of any of `columns` in one phase's history, with its time.
/// Magnitudes, because the load columns are signed (G_l with the sign of α, the axial load
/// negative when the air pushes the platform base-first), as the phases' own `max_*_g`.
pub(crate) fn column_max(phase: &PhaseResult, columns: &[&str]) -> Option<Extremum> {
    let h = &phase.history;
    let t = h.column_index("t_s")?;
    let mut best: Option<Extremum> = None;
    for name in columns {
        let Some(j) = h.column_index(name) else {
            continue;
        };
        for row in h.rows() {
            let v = row[j].abs();
            if v.is_finite() && best.is_none_or(|b| v > b.value) {
                best = Some(Extremum {
                    value: v,
                    phase: phase.phase,
                    time_s: row[t],
                });
            }
        }
    }
    best
}

/// Mission time at which a phase started: its first history row, else its end time less its
/// `duration_s` (or the descent's `time_splashdown_s`).
fn phase_start_s(phase: &PhaseResult) -> Option<f64> {
    first_time(&phase.history).or_else(|| {
        ["duration_s", "time_splashdown_s"]
            .iter()
            .find_map(|k| phase.summary.get(k))
            .map(|d| phase.end.time_s - d)
    })
}

/// The largest of a phase's own maxima named by `keys` (value key, time key, the time from the
/// phase start), or when it reports none, of the magnitudes of its history `columns`.
pub(crate) fn phase_max(
    phase: &PhaseResult,
    keys: &[(&str, &str)],
    columns: &[&str],
) -> Option<Extremum> {
    let start = phase_start_s(phase);
    let own = keys
        .iter()
        .filter_map(|(value_key, time_key)| {
            let value = phase.summary.get(value_key)?;
            let time = phase.summary.get(time_key)?;
            (value.is_finite() && time.is_finite()).then_some(Extremum {
                value,
                phase: phase.phase,
                time_s: start? + time,
            })
        })
        .fold(None, |best: Option<Extremum>, e| {
            if best.is_none_or(|b| e.value > b.value) {
                Some(e)
            } else {
                best
            }
        });
    own.or_else(|| column_max(phase, columns))
}

/// The largest value over every phase: each phase's own maximum (`keys`) or its history's
/// (`columns`), see [`phase_max`].
fn mission_max(
    result: &MissionResult,
    keys: &[(&str, &str)],
    columns: &[&str],
) -> Option<Extremum> {
    result
        .phases
        .iter()
        .filter_map(|p| phase_max(p, keys, columns))
        .fold(None, |best: Option<Extremum>, e| {
            if best.is_none_or(|b| e.value > b.value) {
                Some(e)
            } else {
                best
            }
        })
}

/// The first sample (phase, time, magnitude) where the magnitude of any of `columns` exceeds `limit`.
pub(crate) fn first_exceedance(
    result: &MissionResult,
    columns: &[&str],
    limit: f64,
) -> Option<Extremum> {
    result
        .phases
        .iter()
        .find_map(|p| first_exceedance_in(p, columns, limit))
}

/// The first sample of one phase where the magnitude of any of `columns` exceeds `limit`
/// (magnitudes, as in [`column_max`]); the value reported is that magnitude.
pub(crate) fn first_exceedance_in(
    phase: &PhaseResult,
    columns: &[&str],
    limit: f64,
) -> Option<Extremum> {
    let h = &phase.history;
    let t = h.column_index("t_s")?;
    let idx: Vec<usize> = columns.iter().filter_map(|c| h.column_index(c)).collect();
    h.rows().find_map(|row| {
        idx.iter()
            .find(|&&j| row[j].abs() > limit)
            .map(|&j| Extremum {
                value: row[j].abs(),
                phase: phase.phase,
                time_s: row[t],
            })
    })
}

/// The state at drag-chute deployment: the stabilisation's end, else the descent's start.
fn deployment(result: &MissionResult) -> Option<Deployment> {
    if let Some(s) = result.phase(PhaseName::Stabilization) {
        let aoa = s.end.angle_of_attack_rad();
        let amplitude = s
            .summary
            .get("aoa_amplitude_end_deg")
            .filter(|v| v.is_finite())
            .map_or(aoa.abs(), f64::to_radians);
        return Some(Deployment {
            phase: PhaseName::Stabilization,
            time_s: s.end.time_s,
            altitude_m: s.end.altitude_m,
            speed_m_s: s.end.velocity_m_s,
            aoa_rad: aoa,
            aoa_amplitude_rad: amplitude,
        });
    }
    let d = result.phase(PhaseName::Descent)?;
    let h = &d.history;
    let row = h.row(0)?;
    let get = |name: &str| h.column_index(name).map(|j| row[j]);
    let aoa = get("aoa_deg").map_or(f64::NAN, |a| wrap_angle(a.to_radians()));
    Some(Deployment {
        phase: PhaseName::Descent,
        time_s: get("t_s").unwrap_or(f64::NAN),
        altitude_m: get("altitude_m").unwrap_or(f64::NAN),
        speed_m_s: get("velocity_m_s").unwrap_or(f64::NAN),
        aoa_rad: aoa,
        aoa_amplitude_rad: aoa.abs(),
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::history::History;
    use crate::state::FlightState;

    /// A synthetic phase: `columns` sampled at `t` by `f(column, t)`.
    pub(crate) fn phase(
        name: PhaseName,
        columns: &[&str],
        t: &[f64],
        f: impl Fn(&str, f64) -> f64,
    ) -> PhaseResult {
        let mut all = vec!["t_s"];
        all.extend_from_slice(columns);
        let mut h = History::new(&all);
        for &ti in t {
            let row: Vec<f64> = all
                .iter()
                .map(|c| if *c == "t_s" { ti } else { f(c, ti) })
                .collect();
            h.push(&row);
        }
        PhaseResult {
            phase: name,
            history: h,
            summary: Summary::new(),
            end: FlightState {
                time_s: *t.last().unwrap_or(&0.0),
                ..FlightState::default()
            },
            warnings: Vec::new(),
            solver: Default::default(),
        }
    }

    fn times(a: f64, b: f64, n: usize) -> Vec<f64> {
        (0..=n).map(|i| a + (b - a) * i as f64 / n as f64).collect()
    }

    /// A mission with every phase, built from simple closed-form signals whose extrema are
    /// known: entry axial load peaks at 12 g at t = 500 s, the stabilisation's lateral load at
    /// 6 g at t = 560 s, the descent's parachute load at 4 g at t = 620 s.
    pub(crate) fn synthetic_mission() -> MissionResult {
        let sep = phase(
            PhaseName::Separation,
            &["pitch_rate_rad_s"],
            &[0.0, 0.5],
            |_, _| 0.1,
        );
        let mut coast = phase(
            PhaseName::Coast,
            &["altitude_m", "g_m", "g_residual"],
            &times(0.5, 450.0, 100),
            |c, _| match c {
                "g_m" => 9.5e-6,
                "g_residual" => 2e-5,
                _ => 2e5,
            },
        );
        coast.summary.set("time_below_1e-4_g_s", 400.0);
        coast.summary.set("time_below_1e-5_g_s", 0.0);
        coast.summary.set("g_m_rotation", 9.5e-6);
        let bump = |t: f64, t0: f64, peak: f64| peak * (-(t - t0).powi(2) / 50.0).exp();
        let entry = phase(
            PhaseName::Entry,
            &["axial_g", "lateral_g"],
            &times(450.0, 520.0, 70),
            |c, t| match c {
                "axial_g" => bump(t, 500.0, 12.0),
                _ => bump(t, 500.0, 2.0),
            },
        );
        let mut stab = phase(
            PhaseName::Stabilization,
            &["axial_g", "lateral_g"],
            &times(520.0, 600.0, 80),
            |c, t| match c {
                "axial_g" => bump(t, 520.0, 8.0),
                _ => bump(t, 560.0, 6.0),
            },
        );
        stab.end = FlightState {
            time_s: 600.0,
            altitude_m: 6000.0,
            velocity_m_s: 135.0,
            flight_path_angle_rad: -90f64.to_radians(),
            pitch_rad: -85f64.to_radians(),
            downrange_m: 1.0e5,
            ..FlightState::default()
        };
        stab.summary.set("aoa_amplitude_end_deg", 8.0);
        let mut descent = phase(
            PhaseName::Descent,
            &["load_g", "aoa_deg", "velocity_m_s", "altitude_m"],
            &times(600.0, 1000.0, 400),
            |c, t| match c {
                "load_g" => bump(t, 620.0, 4.0),
                "aoa_deg" => 5.0,
                "velocity_m_s" => 135.0,
                _ => 6000.0,
            },
        );
        descent.summary.set("velocity_splashdown_m_s", 10.5);
        descent.end = FlightState {
            time_s: 1000.0,
            downrange_m: 1.02e5,
            crossrange_m: 1500.0,
            velocity_m_s: 10.4,
            ..FlightState::default()
        };
        MissionResult {
            phases: vec![sep, coast, entry, stab, descent],
        }
    }

    #[test]
    fn summary_finds_extrema_with_their_phase_and_time() {
        let s = MissionSummary::of(&synthetic_mission());
        assert!((s.flight_time_s - 1000.0).abs() < 1e-12);
        let axial = s.max_axial_g.unwrap();
        assert_eq!(axial.phase, PhaseName::Entry);
        assert!((axial.value - 12.0).abs() < 1e-12 && (axial.time_s - 500.0).abs() < 1e-9);
        let lateral = s.max_lateral_g.unwrap();
        assert_eq!(lateral.phase, PhaseName::Stabilization);
        assert!((lateral.value - 6.0).abs() < 1e-12 && (lateral.time_s - 560.0).abs() < 1e-9);
        assert_eq!(s.time_below_1e4_g_s, Some(400.0));
        assert_eq!(s.time_below_1e5_g_s, Some(0.0));
        let g_m = s.max_g_m.unwrap();
        assert_eq!(g_m.phase, PhaseName::Coast);
        assert!((g_m.value - 9.5e-6).abs() < 1e-18);
    }

    #[test]
    fn load_extrema_are_magnitudes_so_a_negative_peak_counts() {
        // G_l has the sign of α: an oscillation whose negative swing is the larger one
        let mut m = synthetic_mission();
        let swing = |t: f64| 7.0 * ((t - 520.0) * 0.7).sin() - 0.5;
        m.phases[3] = phase(
            PhaseName::Stabilization,
            &["axial_g", "lateral_g"],
            &times(520.0, 600.0, 800),
            |c, t| match c {
                "axial_g" => -3.0,
                _ => swing(t),
            },
        );
        let s = MissionSummary::of(&m);
        let lateral = s.max_lateral_g.unwrap();
        assert_eq!(lateral.phase, PhaseName::Stabilization);
        let sampled_max = times(520.0, 600.0, 800)
            .into_iter()
            .map(|t| swing(t).abs())
            .fold(0.0, f64::max);
        assert!(sampled_max > 7.4, "the negative swing reaches 7.5 g");
        assert!(
            (lateral.value - sampled_max).abs() < 1e-12,
            "{}",
            lateral.value
        );
        assert!(swing(lateral.time_s) < 0.0, "the peak is a negative swing");
    }

    #[test]
    fn deployment_is_the_stabilization_end_and_splashdown_the_descent_end() {
        let s = MissionSummary::of(&synthetic_mission());
        let d = s.deployment.unwrap();
        assert_eq!(d.phase, PhaseName::Stabilization);
        // α = θ − γ = −85° − (−90°) = 5°.
        assert!((d.aoa_rad.to_degrees() - 5.0).abs() < 1e-9);
        assert!((d.aoa_amplitude_rad.to_degrees() - 8.0).abs() < 1e-9);
        assert!((d.speed_m_s - 135.0).abs() < 1e-12);
        let sd = s.splashdown.unwrap();
        assert!((sd.speed_m_s - 10.5).abs() < 1e-12);
        assert!((sd.downrange_m - 1.02e5).abs() < 1e-9);
        let keyed = s.to_summary();
        assert_eq!(keyed.get("velocity_splashdown_m_s"), Some(10.5));
        assert_eq!(keyed.get("max_axial_g"), Some(12.0));
    }

    #[test]
    fn deployment_falls_back_to_the_descent_start_and_missing_phases_are_undefined() {
        let mut m = synthetic_mission();
        m.phases.retain(|p| p.phase == PhaseName::Descent);
        let s = MissionSummary::of(&m);
        let d = s.deployment.unwrap();
        assert_eq!(d.phase, PhaseName::Descent);
        assert!((d.aoa_rad.to_degrees() - 5.0).abs() < 1e-9);
        assert!((s.flight_time_s - 400.0).abs() < 1e-9);
        assert_eq!(s.time_below_1e4_g_s, None);
        assert_eq!(s.max_g_m, None);
        assert!(s.to_summary().get("max_g_m").is_some_and(f64::is_nan));
        // Only the descent's parachute load remains as an axial load.
        assert_eq!(s.max_axial_g.unwrap().phase, PhaseName::Descent);
        assert_eq!(s.max_lateral_g, None);
        let empty = MissionSummary::of(&MissionResult::default());
        assert!(empty.flight_time_s.is_nan() && empty.deployment.is_none());
    }

    #[test]
    fn first_exceedance_reports_the_first_phase_over_the_limit() {
        let m = synthetic_mission();
        // Lateral load exceeds 1.5 g first in the entry (2 g peak at 500 s).
        let e = first_exceedance(&m, &LATERAL_LOAD_COLUMNS, 1.5).unwrap();
        assert_eq!(e.phase, PhaseName::Entry);
        assert!(e.time_s < 500.0 && e.value > 1.5);
        assert!(first_exceedance(&m, &LATERAL_LOAD_COLUMNS, 6.5).is_none());
    }
}
