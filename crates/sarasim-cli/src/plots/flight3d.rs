//! The flight path over the ground and the attitude in three dimensions:
//! - `trajectory`: altitude against downrange through every phase;
//! - `ground_track`: crossrange against downrange (km) through every phase whose history has
//!   both columns (the six_dof separation, entry and stabilisation, and the descent in either
//!   model), the splashdown point marked; for a flight with a site, latitude against
//!   longitude (deg) through every phase instead;
//! - `aoa_beta`: α (`aoa_deg`) and β (`beta_deg`) against mission time;
//! - `rosette`: the coning "rosette", β against α on equal axis scales, its start and end
//!   marked;
//! - `body_rates`: the body rates p, q, r (`roll_rate_rad_s`, `pitch_rate_rad_s`,
//!   `yaw_rate_rad_s`) against mission time.
//!
//! The last three are drawn from the phases whose history has the 3-D columns (`beta_deg`,
//! `roll_rate_rad_s`: entry and stabilisation under `dynamics.model = "six_dof"`, and
//! `roll_rate_rad_s` also the separation's); a planar
//! run has none of them, so it gets none of these charts.

use sarasim::mission::MissionResult;
use sarasim::mission::geo::{
    LATITUDE_COLUMN, LATITUDE_END_KEY, LONGITUDE_COLUMN, LONGITUDE_END_KEY,
};
use sarasim::phase::{PhaseName, PhaseResult};
use sarasim_plot::{Chart, Colour, Series, SeriesStyle};

use super::{mark_phases, phase_colour, points};

/// Smallest crossrange span the ground track's y axis shows, km: a track that stays in the
/// trajectory plane up to round-off (crossrange ~1e-12 m) is drawn as the straight line it
/// is, not as magnified noise.
pub const MIN_CROSSRANGE_SPAN_KM: f64 = 0.1;

/// Points (x, y) of two columns of one phase's history, each divided by `divisor` (1000 for
/// metres to km); empty when either is absent.
fn pairs(p: &PhaseResult, x: &str, y: &str, divisor: f64) -> Vec<(f64, f64)> {
    let h = &p.history;
    let (Some(i), Some(j)) = (h.column_index(x), h.column_index(y)) else {
        return Vec::new();
    };
    h.rows().map(|r| (r[i] / divisor, r[j] / divisor)).collect()
}

/// The phases whose history has `column`.
fn with_column<'a>(
    result: &'a MissionResult,
    column: &'a str,
) -> impl Iterator<Item = &'a PhaseResult> + 'a {
    result
        .phases
        .iter()
        .filter(move |p| p.history.column_index(column).is_some())
}

/// Altitude against downrange (km) through every phase, coloured by phase.
pub fn trajectory(result: &MissionResult) -> Chart {
    let mut c = Chart::new("Trajectory", "downrange (km)", "altitude (km)");
    for p in &result.phases {
        let h = &p.history;
        let (Some(x), Some(a)) = (h.column_index("downrange_m"), h.column_index("altitude_m"))
        else {
            continue;
        };
        let pts: Vec<(f64, f64)> = h.rows().map(|r| (r[x] / 1000.0, r[a] / 1000.0)).collect();
        c = c.series(Series::line(p.phase.as_str(), pts).with_colour(phase_colour(p.phase)));
    }
    c
}

/// Crossrange against downrange (km) through every phase with both columns, coloured by
/// phase, with the splashdown point (the descent's end state) marked. The y axis spans at
/// least [`MIN_CROSSRANGE_SPAN_KM`] about the track. A flight with a site (histories with
/// `latitude_deg`) is drawn on the map instead: latitude against longitude, deg.
pub fn ground_track(result: &MissionResult) -> Chart {
    if with_column(result, LATITUDE_COLUMN).next().is_some() {
        return ground_track_on_the_map(result);
    }
    let mut c = Chart::new("Ground track", "downrange (km)", "crossrange (km)");
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in with_column(result, "crossrange_m") {
        let pts = pairs(p, "downrange_m", "crossrange_m", 1000.0);
        if pts.is_empty() {
            continue;
        }
        for &(_, y) in pts.iter().filter(|q| q.1.is_finite()) {
            lo = lo.min(y);
            hi = hi.max(y);
        }
        c = c.series(Series::line(p.phase.as_str(), pts).with_colour(phase_colour(p.phase)));
    }
    if c.series.is_empty() {
        return c;
    }
    if let Some(d) = result.phase(PhaseName::Descent) {
        let (x, y) = (d.end.downrange_m / 1000.0, d.end.crossrange_m / 1000.0);
        if x.is_finite() && y.is_finite() {
            lo = lo.min(y);
            hi = hi.max(y);
            c = c.series(
                Series::styled(
                    format!("splashdown ({x:.2} km, {y:.3} km)"),
                    vec![(x, y)],
                    SeriesStyle::Markers,
                )
                .with_colour(Colour::Black),
            );
        }
    }
    if lo <= hi && hi - lo < MIN_CROSSRANGE_SPAN_KM {
        let mid = 0.5 * (lo + hi);
        c = c.y_range(
            mid - 0.5 * MIN_CROSSRANGE_SPAN_KM,
            mid + 0.5 * MIN_CROSSRANGE_SPAN_KM,
        );
    }
    c
}

/// Latitude against longitude (deg) through every phase with the columns, the splashdown
/// (the descent's end point) marked and named in degrees.
fn ground_track_on_the_map(result: &MissionResult) -> Chart {
    let mut c = Chart::new("Ground track", "longitude (deg)", "latitude (deg)");
    for p in with_column(result, LATITUDE_COLUMN) {
        let pts = pairs(p, LONGITUDE_COLUMN, LATITUDE_COLUMN, 1.0);
        if !pts.is_empty() {
            c = c.series(Series::line(p.phase.as_str(), pts).with_colour(phase_colour(p.phase)));
        }
    }
    let end = result.phase(PhaseName::Descent).and_then(|d| {
        d.summary
            .get(LATITUDE_END_KEY)
            .zip(d.summary.get(LONGITUDE_END_KEY))
    });
    if let Some((lat, lon)) = end {
        let name = crate::mission_report::lat_lon_words(lat, lon);
        c = c.series(
            Series::styled(
                format!("splashdown ({name})"),
                vec![(lon, lat)],
                SeriesStyle::Markers,
            )
            .with_colour(Colour::Black),
        );
    }
    c
}

/// α and β (deg) against mission time, coloured by phase (α solid, β dashed), over the
/// phases with a `beta_deg` column.
pub fn aoa_beta(result: &MissionResult) -> Chart {
    let mut c = Chart::new(
        "Angle of attack α and sideslip β",
        "mission time (s)",
        "angle (deg)",
    );
    for p in with_column(result, "beta_deg") {
        for (column, symbol, style) in [
            ("aoa_deg", "α", SeriesStyle::Line),
            ("beta_deg", "β", SeriesStyle::Dashed),
        ] {
            let pts = points(&p.history, column, 1.0);
            if !pts.is_empty() {
                c = c.series(
                    Series::styled(format!("{} {symbol}", p.phase), pts, style)
                        .with_colour(phase_colour(p.phase)),
                );
            }
        }
    }
    mark_phases(c, result)
}

/// The coning rosette: β against α (deg, equal axis scales) through the phases with a
/// `beta_deg` column, coloured by phase, the first and last points marked. The line breaks
/// where α wraps across ±180° (a jump of more than 180° between samples).
pub fn rosette(result: &MissionResult) -> Chart {
    let mut c = Chart::new(
        "Coning rosette",
        "angle of attack α (deg)",
        "sideslip β (deg)",
    )
    .equal_aspect();
    let mut first: Option<(f64, f64, f64)> = None;
    let mut last: Option<(f64, f64, f64)> = None;
    for p in with_column(result, "beta_deg") {
        let t = points(&p.history, "t_s", 1.0);
        let ab = pairs(p, "aoa_deg", "beta_deg", 1.0);
        let mut pts: Vec<(f64, f64)> = Vec::with_capacity(ab.len());
        for (&(a, b), &(t, _)) in ab.iter().zip(&t) {
            if pts.last().is_some_and(|&(a0, _)| (a - a0).abs() > 180.0) {
                pts.push((f64::NAN, f64::NAN));
            }
            pts.push((a, b));
            if a.is_finite() && b.is_finite() {
                first = first.or(Some((t, a, b)));
                last = Some((t, a, b));
            }
        }
        if !pts.is_empty() {
            c = c.series(Series::line(p.phase.as_str(), pts).with_colour(phase_colour(p.phase)));
        }
    }
    for (end, colour, which) in [(first, Colour::Black, "start"), (last, Colour::Grey, "end")] {
        if let Some((t, a, b)) = end {
            c = c.series(
                Series::styled(
                    format!("{which} (t = {t:.1} s)"),
                    vec![(a, b)],
                    SeriesStyle::Markers,
                )
                .with_colour(colour),
            );
        }
    }
    c
}

/// The body rates p (roll), q (pitch) and r (yaw), rad/s, against mission time over the
/// phases with a `roll_rate_rad_s` column; coloured by axis, the phase boundaries marked.
pub fn body_rates(result: &MissionResult) -> Chart {
    let mut c = Chart::new("Body rates", "mission time (s)", "body rate (rad/s)");
    let axes = [
        ("roll_rate_rad_s", "roll p", Colour::Blue),
        ("pitch_rate_rad_s", "pitch q", Colour::Vermillion),
        ("yaw_rate_rad_s", "yaw r", Colour::Green),
    ];
    let mut named = [false; 3];
    for p in with_column(result, "roll_rate_rad_s") {
        for ((column, label, colour), named) in axes.iter().zip(&mut named) {
            let pts = points(&p.history, column, 1.0);
            if pts.is_empty() {
                continue;
            }
            let name = if *named { "" } else { label };
            *named = true;
            c = c.series(Series::line(name, pts).with_colour(*colour));
        }
    }
    mark_phases(c, result)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sarasim::History;
    use sarasim::{FlightState, Summary};

    /// A phase whose history has `columns` after `t_s`, each row given.
    fn phase(name: PhaseName, columns: &[&str], rows: &[&[f64]]) -> PhaseResult {
        let mut all = vec!["t_s"];
        all.extend_from_slice(columns);
        let mut h = History::new(&all);
        for r in rows {
            h.push(r);
        }
        PhaseResult {
            phase: name,
            history: h,
            summary: Summary::new(),
            end: FlightState::default(),
            warnings: Vec::new(),
            solver: Default::default(),
        }
    }

    const THREE_D: [&str; 6] = [
        "aoa_deg",
        "beta_deg",
        "roll_rate_rad_s",
        "pitch_rate_rad_s",
        "yaw_rate_rad_s",
        "crossrange_m",
    ];

    /// A planar coast, a 3-D entry and stabilisation, a descent with a crossrange drift.
    fn mission() -> MissionResult {
        let mut coast = phase(
            PhaseName::Coast,
            &["downrange_m", "aoa_deg", "pitch_rate_rad_s"],
            &[&[0.0, 0.0, 5.0, 0.1], &[10.0, 1000.0, 6.0, 0.1]],
        );
        coast.end.time_s = 10.0;
        let mut cols = vec!["downrange_m"];
        cols.extend_from_slice(&THREE_D);
        let entry = phase(
            PhaseName::Entry,
            &cols,
            &[
                &[10.0, 1000.0, 170.0, 5.0, 0.1, 0.2, 0.3, 0.0],
                &[11.0, 1100.0, -170.0, 4.0, 0.1, 0.2, 0.3, 10.0],
                &[12.0, 1200.0, -150.0, 3.0, 0.1, 0.2, 0.3, 20.0],
            ],
        );
        let stab = phase(
            PhaseName::Stabilization,
            &cols,
            &[
                &[12.0, 1200.0, -150.0, 3.0, 0.4, 0.5, 0.6, 20.0],
                &[20.0, 2000.0, 1.0, -2.0, 0.4, 0.5, 0.6, 30.0],
            ],
        );
        let mut descent = phase(
            PhaseName::Descent,
            &["downrange_m", "crossrange_m", "aoa_deg"],
            &[&[20.0, 2000.0, 30.0, 0.0], &[90.0, 2500.0, 530.0, 0.0]],
        );
        descent.end.downrange_m = 2500.0;
        descent.end.crossrange_m = 530.0;
        MissionResult {
            phases: vec![coast, entry, stab, descent],
        }
    }

    /// The same mission flown planar: no 3-D columns in the entry and stabilisation.
    fn planar() -> MissionResult {
        let mut m = mission();
        for p in &mut m.phases[1..3] {
            let mut h = History::new(&["t_s", "downrange_m", "aoa_deg", "pitch_rate_rad_s"]);
            for r in p.history.rows() {
                h.push(&[r[0], r[1], r[2], r[5]]);
            }
            p.history = h;
        }
        m
    }

    fn names(c: &Chart) -> Vec<&str> {
        c.series.iter().map(|s| s.name.as_str()).collect()
    }

    #[test]
    fn the_3d_charts_come_from_the_phases_with_the_3d_columns_only() {
        let m = mission();
        let ab = aoa_beta(&m);
        assert_eq!(
            names(&ab),
            ["entry α", "entry β", "stabilization α", "stabilization β"]
        );
        assert_eq!(ab.series[3].points[1], (20.0, -2.0));
        assert_eq!(ab.series[1].colour, Some(phase_colour(PhaseName::Entry)));
        // the coast and the descent are outside: one marker, at the stabilisation's start
        let marks: Vec<f64> = ab.vlines.iter().map(|v| v.value).collect();
        assert_eq!(marks, [12.0]);

        let r = body_rates(&m);
        assert_eq!(names(&r), ["roll p", "pitch q", "yaw r", "", "", ""]);
        assert_eq!(r.series[4].points[0], (12.0, 0.5));
        assert_eq!(r.series[4].colour, Some(Colour::Vermillion));

        let p = planar();
        for c in [aoa_beta(&p), rosette(&p), body_rates(&p)] {
            assert!(c.series.is_empty(), "{}: {:?}", c.title, names(&c));
        }
    }

    #[test]
    fn the_rosette_is_beta_against_alpha_on_equal_scales_broken_at_the_wrap() {
        let c = rosette(&mission());
        assert!(c.equal_aspect);
        assert_eq!(
            names(&c),
            [
                "entry",
                "stabilization",
                "start (t = 10.0 s)",
                "end (t = 20.0 s)"
            ]
        );
        // 170° → −170° is a wrap: a gap, not a line across the chart; −170° → −150° is not
        let e = &c.series[0].points;
        assert_eq!(e.len(), 4);
        assert_eq!(
            (e[0], e[2], e[3]),
            ((170.0, 5.0), (-170.0, 4.0), (-150.0, 3.0))
        );
        assert!(e[1].0.is_nan() && e[1].1.is_nan());
        assert_eq!(c.series[2].points, [(170.0, 5.0)]);
        assert_eq!(c.series[3].points, [(1.0, -2.0)]);
        assert_eq!(c.series[2].style, SeriesStyle::Markers);
    }

    #[test]
    fn the_ground_track_has_every_phase_with_both_columns_and_the_splashdown() {
        let c = ground_track(&mission());
        assert_eq!(
            names(&c),
            [
                "entry",
                "stabilization",
                "descent",
                "splashdown (2.50 km, 0.530 km)"
            ]
        );
        assert_eq!(c.series[2].points[1], (2.5, 0.53));
        assert_eq!(c.series[3].points, [(2.5, 0.53)]);
        assert_eq!(c.y_range, None, "the drift spans more than the minimum");
        // planar: only the descent models a crossrange
        let p = ground_track(&planar());
        assert_eq!(names(&p), ["descent", "splashdown (2.50 km, 0.530 km)"]);
    }

    #[test]
    fn a_ground_track_in_the_plane_gets_the_minimum_crossrange_span() {
        let mut m = planar();
        let d = &mut m.phases[3];
        d.end.crossrange_m = 1e-12;
        let mut h = History::new(&["t_s", "downrange_m", "crossrange_m"]);
        h.push(&[20.0, 2000.0, 0.0]);
        h.push(&[90.0, 2500.0, 1e-12]);
        d.history = h;
        let (lo, hi) = ground_track(&m).y_range.expect("a fixed span");
        assert!((hi - lo - MIN_CROSSRANGE_SPAN_KM).abs() < 1e-15);
        assert!((lo + hi).abs() < 1e-14, "centred on the track: {lo} {hi}");
        // no phase with both columns: no chart, not a lone splashdown marker
        m.phases.truncate(3);
        assert!(ground_track(&m).series.is_empty());
    }

    #[test]
    fn the_trajectory_has_one_series_per_phase_with_a_downrange() {
        let m = MissionResult {
            phases: vec![
                phase(
                    PhaseName::Coast,
                    &["altitude_m", "downrange_m"],
                    &[&[0.0, 1.0, 1.0], &[10.0, 11.0, 11.0]],
                ),
                phase(PhaseName::Entry, &["altitude_m"], &[&[10.0, 11.0]]),
                phase(
                    PhaseName::Descent,
                    &["altitude_m", "downrange_m"],
                    &[&[20.0, 21.0, 21.0], &[30.0, 31.0, 31.0]],
                ),
            ],
        };
        let c = trajectory(&m);
        assert_eq!(names(&c), ["coast", "descent"]);
        assert_eq!(c.series[1].points[1], (0.031, 0.031));
    }
}
