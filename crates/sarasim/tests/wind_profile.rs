//! Winds from data: the CSV and University of Wyoming sounding readers, the profile's
//! interpolation and its resolution into the trajectory's frame, the scenario key, and a
//! descent drifting with a measured sounding.

use sarasim::mission::run_phase;
use sarasim::phase::PhaseName;
use sarasim::scenario::load_str_with;
use sarasim::wind::profile::{KNOT_M_S, Level, parse_csv, parse_wyoming};
use sarasim::wind::{Wind, WindProfile};

/// The OUN (Norman, Oklahoma) sounding of 12 UTC 22 May 2011 (tests/data/wind/README.md).
const OUN: &str = include_str!("data/wind/oun-2011-05-22-12z.txt");

/// The paper's Fig 10 descent preset (6 km, drag and main parachutes).
const FIG10: &str = include_str!("../../../scenarios/paper/fig10.toml");

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn wyoming_sounding_gives_every_level_with_a_wind_in_si_components() {
    let levels = parse_wyoming(OUN).unwrap();
    // 71 rows, of which the 1000 hPa level (36 m, below the station) has no wind
    assert_eq!(levels.len(), 70);
    let first = levels[0];
    // 345 m, from 180° (a south wind) at 7 kt: blowing towards the north
    assert!(close(first.height_m, 345.0, 0.0));
    assert!(close(first.east_m_s, 0.0, 1e-12));
    assert!(close(first.north_m_s, 7.0 * KNOT_M_S, 1e-12));
    // 720 m, from 200° at 33 kt
    let l = levels
        .iter()
        .find(|l| close(l.height_m, 720.0, 0.0))
        .unwrap();
    let (s, c) = 200f64.to_radians().sin_cos();
    assert!(close(l.east_m_s, -33.0 * KNOT_M_S * s, 1e-12));
    assert!(close(l.north_m_s, -33.0 * KNOT_M_S * c, 1e-12));
    assert!(close(levels[69].height_m, 16410.0, 0.0));
    // 1 kt is exactly 1852 m per hour
    assert!(close(KNOT_M_S * 3600.0, 1852.0, 1e-12));
}

#[test]
fn wyoming_errors_name_the_line_and_column() {
    let e = parse_wyoming("no sounding here\n").unwrap_err();
    assert!(e.message.contains("PRES"), "{e}");
    // a bad number in the speed column: line 9 of the file
    let broken = OUN.replacen("    180      7  298.3", "    180     x7  298.3", 1);
    let e = parse_wyoming(&broken).unwrap_err();
    assert_eq!(
        (e.line, e.column.as_deref()),
        (Some(8), Some("SKNT")),
        "{e}"
    );
    let e = parse_wyoming(&OUN.replacen("    180      7", "    480      7", 1)).unwrap_err();
    assert_eq!(
        (e.line, e.column.as_deref()),
        (Some(8), Some("DRCT")),
        "{e}"
    );
    // the listing ends at the station information or any line that is not a row
    let with_footer = format!("{OUN}</PRE><H3>Station information and sounding indices</H3>\n");
    assert_eq!(parse_wyoming(&with_footer).unwrap().len(), 70);
}

#[test]
fn csv_reads_speed_and_direction_or_components_and_locates_errors() {
    let polar =
        parse_csv("# a west wind\nheight_m,speed_m_s,direction_deg\n0,10,270\n1000,20,180\n")
            .unwrap();
    let parts = parse_csv("north_m_s,east_m_s,height_m\n0,10,0\n20,0,1000\n").unwrap();
    for (a, b) in polar.iter().zip(&parts) {
        assert!(close(a.height_m, b.height_m, 0.0));
        assert!(close(a.east_m_s, b.east_m_s, 1e-12), "{a:?} {b:?}");
        assert!(close(a.north_m_s, b.north_m_s, 1e-12), "{a:?} {b:?}");
    }
    let cases = [
        ("height_m,speed_m_s\n0,1\n", Some(1), None, "either"),
        (
            "height_m,speed_m_s,direction_deg\n0,1,2\n10,x,3\n",
            Some(3),
            Some("speed_m_s"),
            "number",
        ),
        (
            "height_m,speed_m_s,direction_deg\n10,1,2\n10,1,3\n",
            Some(3),
            Some("height"),
            "increase",
        ),
        (
            "height_m,speed_m_s,direction_deg\n0,-1,2\n",
            Some(2),
            Some("speed_m_s"),
            "negative",
        ),
        (
            "height_m,speed_m_s,direction_deg\n0,400,2\n",
            Some(2),
            Some("wind"),
            "150",
        ),
        (
            "height_m,speed_m_s,direction_deg\n0,1\n",
            Some(2),
            None,
            "fields",
        ),
        ("height_m,gust_m_s\n", Some(1), Some("gust_m_s"), "unknown"),
        (
            "height_m,speed_m_s,direction_deg\n",
            None,
            None,
            "no levels",
        ),
    ];
    for (text, line, column, words) in cases {
        let e = parse_csv(text).unwrap_err();
        assert_eq!((e.line, e.column.as_deref()), (line, column), "{text}: {e}");
        assert!(e.message.contains(words), "{text}: {e}");
    }
}

#[test]
fn profile_interpolates_linearly_and_holds_beyond_its_ends() {
    let levels = [
        Level {
            height_m: 100.0,
            east_m_s: 0.0,
            north_m_s: 2.0,
        },
        Level {
            height_m: 1100.0,
            east_m_s: 0.0,
            north_m_s: 12.0,
        },
        Level {
            height_m: 2100.0,
            east_m_s: 0.0,
            north_m_s: 2.0,
        },
    ];
    // heading north: north is downrange
    let p = WindProfile::new(&levels, 0.0, 1.0, 0.0);
    for (h, u) in [
        (0.0, 2.0),
        (100.0, 2.0),
        (600.0, 7.0),
        (1100.0, 12.0),
        (1850.0, 4.5),
        (9e3, 2.0),
    ] {
        let v = p.velocity_m_s(h);
        assert!(
            close(v[0], u, 1e-12) && close(v[1], 0.0, 1e-12),
            "{h} m: {v:?}"
        );
    }
    // the shear is the segment's slope (the one above at a level), none where the wind is held
    assert!(close(p.shear(600.0)[0], 0.01, 1e-15));
    assert!(close(p.shear(1100.0)[0], -0.01, 1e-15));
    assert!(
        p.shear(50.0)
            .iter()
            .chain(&p.shear(2100.0))
            .all(|s| s.abs() < 1e-300)
    );
    assert_eq!(p.next_kink_below_m(1100.0), Some(100.0));
    assert_eq!(p.next_kink_below_m(1100.5), Some(1100.0));
    assert_eq!(p.next_kink_below_m(100.0), None);
    // the enum's shear and kinks are the profile's
    let w = Wind::Profile(std::sync::Arc::new(p));
    assert_eq!(w.shear(600.0), Some(([0.01, 0.0], [0.0; 2])));
    assert_eq!(w.next_kink_below_m(3e3), Some(2100.0));
}

#[test]
fn profile_resolves_winds_against_the_heading_with_scale_and_rotation() {
    // a west wind (from 270°, towards the east) at 10 m/s
    let west = [Level::from_direction(0.0, 10.0, 270.0)];
    let east = 90f64.to_radians();
    // heading east: all downrange
    let v = WindProfile::new(&west, east, 1.0, 0.0).velocity_m_s(0.0);
    assert!(close(v[0], 10.0, 1e-12) && close(v[1], 0.0, 1e-12), "{v:?}");
    // heading north: the wind blows to the right of the track, crossrange (to the left) −10
    let v = WindProfile::new(&west, 0.0, 1.0, 0.0).velocity_m_s(0.0);
    assert!(
        close(v[0], 0.0, 1e-12) && close(v[1], -10.0, 1e-12),
        "{v:?}"
    );
    // turned 90° clockwise, towards the south; scaled by 1.5; heading east: crossrange is north
    let v = WindProfile::new(&west, east, 1.5, 90f64.to_radians()).velocity_m_s(0.0);
    assert!(
        close(v[0], 0.0, 1e-12) && close(v[1], -15.0, 1e-12),
        "{v:?}"
    );
}

/// The Fig 10 descent with `wind` as its `[environment] wind`, the files in `files`.
fn descent(wind: &str, files: &[(&str, &str)]) -> sarasim::phase::PhaseResult {
    let text = FIG10.replace("wind = \"none\"", &format!("wind = {wind}"));
    let read = |name: &str| {
        files
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| (*t).to_owned())
            .ok_or_else(|| format!("no file {name}"))
    };
    let s = load_str_with(&text, "fig10.toml", &[], &read).unwrap();
    run_phase(&s.spec, PhaseName::Descent, None).unwrap()
}

#[test]
fn a_uniform_profile_flies_as_the_constant_wind() {
    // 5 m/s towards the east at every height; heading north, that is crossrange −5
    let csv = "height_m,east_m_s,north_m_s\n0,5,0\n20000,5,0\n";
    let profile = descent(
        r#"{ model = "profile", file = "w.csv" }
site = { heading_deg = 0 }"#,
        &[("w.csv", csv)],
    );
    let constant = descent(
        r#"{ model = "constant", speed_m_s = 5, direction_deg = -90 }"#,
        &[],
    );
    for key in ["drift_m", "drift_crossrange_m", "velocity_splashdown_m_s"] {
        let (a, b) = (
            profile.summary.get(key).unwrap(),
            constant.summary.get(key).unwrap(),
        );
        assert!((a - b).abs() <= 1e-6 * b.abs(), "{key}: {a} vs {b}");
    }
    assert!(
        profile.end.crossrange_m < -1000.0,
        "{}",
        profile.end.crossrange_m
    );
}

/// Under the main parachute the capsule drifts with the air, one response time behind it: a
/// body held up by its drag (D = m g at the sink rate V) answers a change of the wind with the
/// time constant τ = V/g (the lateral drag per unit relative speed is m g/V), so its horizontal
/// velocity is the wind it met τ earlier, V τ = V²/g higher. Its ground track is then
/// ∫ u(h(t) + V²/g) dt (measured: 1.6 m apart over 5.5 km; without the lag, ∫ u(h(t)) dt,
/// 26 m). The measured sounding turns from a south wind near the ground to a west-south-west
/// jet aloft, so both components change along the way. The comparison starts 10 s after the
/// main opens: before that the capsule is still picking up the wind (from the start at 6 km,
/// which has no horizontal speed, the whole track falls 57 m short of ∫ u dt).
#[test]
fn a_descent_drifts_with_the_measured_sounding() {
    let r = descent(
        r#"{ model = "profile", file = "oun.txt", format = "wyoming" }
site = { heading_deg = 45 }"#,
        &[("oun.txt", OUN)],
    );
    let levels = parse_wyoming(OUN).unwrap();
    let profile = WindProfile::new(&levels, 45f64.to_radians(), 1.0, 0.0);
    let h = &r.history;
    let col = |name: &str| h.column(name).unwrap();
    let (t, z, x, y) = (
        col("t_s"),
        col("altitude_m"),
        col("downrange_m"),
        col("crossrange_m"),
    );
    // from 10 s after the main opens (a few response times) to splashdown
    let main_open = r.summary.get("time_main_open_s").unwrap();
    let phase_time = col("t_phase_s");
    let vz = col("vertical_velocity_m_s");
    let k0 = phase_time
        .iter()
        .position(|&s| s >= main_open + 10.0)
        .unwrap();
    let mut drift = [0.0; 2];
    for k in k0 + 1..t.len() {
        let lag = |j: usize| vz[j] * vz[j] / 9.80665;
        let (a, b) = (
            profile.velocity_m_s(z[k - 1] + lag(k - 1)),
            profile.velocity_m_s(z[k] + lag(k)),
        );
        for i in 0..2 {
            drift[i] += 0.5 * (a[i] + b[i]) * (t[k] - t[k - 1]);
        }
    }
    let n = t.len() - 1;
    let track = [x[n] - x[k0], y[n] - y[k0]];
    let length = track[0].hypot(track[1]);
    assert!(length > 3000.0, "{track:?}");
    let miss = (track[0] - drift[0]).hypot(track[1] - drift[1]);
    assert!(
        miss < 1e-3 * length,
        "track {track:?} against ∫u dt {drift:?}: {miss} m off"
    );
}

#[test]
fn profile_keys_are_checked_where_they_are_written() {
    let text = FIG10.replace(
        "wind = \"none\"",
        r#"wind = { model = "profile", file = "w.csv", scale = 20 }"#,
    );
    let read = |_: &str| Ok("height_m,speed_m_s,direction_deg\n0,1,0\n10,1,x\n".to_owned());
    let e = load_str_with(&text, "fig10.toml", &[], &read)
        .unwrap_err()
        .to_string();
    assert!(e.contains("environment.wind.scale"), "{e}");
    assert!(e.contains("w.csv: line 3, column `direction_deg`"), "{e}");
    let text = FIG10.replace(
        "wind = \"none\"",
        r#"wind = { model = "constant", speed_m_s = 3, file = "w.csv" }"#,
    );
    let e = load_str_with(&text, "fig10.toml", &[], &read)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("environment.wind.file") && e.contains("\"profile\" only"),
        "{e}"
    );
    let text = FIG10.replace("wind = \"none\"", r#"wind = { model = "profile" }"#);
    let e = load_str_with(&text, "fig10.toml", &[], &read)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("environment.wind.file") && e.contains("required"),
        "{e}"
    );
    // the azimuth's old name says where it went, with the value to write there
    let text = FIG10.replace(
        "wind = \"none\"",
        r#"wind = { model = "profile", file = "w.csv", downrange_azimuth_deg = 30 }"#,
    );
    let e = load_str_with(&text, "fig10.toml", &[], &read)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("environment.wind.downrange_azimuth_deg")
            && e.contains("[environment.site] heading_deg = 30"),
        "{e}"
    );
}

/// An ensemble of profiles: `files` with the `member` that flies, drawn per run by a `choice`
/// dispersion from the run's keyed RNG. Each run's landing point is the one its member gives
/// when flown alone.
#[test]
fn a_campaign_draws_one_profile_per_run_from_an_ensemble() {
    use sarasim::campaign::runner::Files;
    use sarasim::campaign::{Campaign, CampaignSpec, Hooks, ResultTable};
    let calm = "height_m,speed_m_s,direction_deg\n0,0,0\n";
    let east = "height_m,east_m_s,north_m_s\n0,6,0\n10000,12,0\n";
    let texts = [("calm.csv", calm), ("east.csv", east)];
    let ensemble = |member: i64| {
        format!(r#"{{ model = "profile", files = ["calm.csv", "east.csv"], member = {member} }}"#)
    };
    let text = FIG10.replace("wind = \"none\"", &format!("wind = {}", ensemble(0)))
        + "\n[[dispersions]]\nkey = \"environment.wind.member\"\ndistribution = \"choice\"\nvalues = [0, 1]\n";
    let files = Files::from_texts(&texts);
    let c = Campaign::new(CampaignSpec {
        text,
        origin: "fig10.toml".to_owned(),
        overrides: vec![],
        phases: vec![],
        seed: 7,
        runs: 12,
        files,
    })
    .unwrap();
    let rows = c.run_indices(&(0..12).collect::<Vec<_>>(), Hooks::default());
    let table = ResultTable::from_rows(c.inputs(), rows);
    assert_eq!(table.inputs, ["environment.wind.member"]);
    let alone = |member: i64| {
        descent(&ensemble(member), &texts)
            .summary
            .get("drift_crossrange_m")
            .unwrap()
    };
    let expected = [alone(0), alone(1)];
    assert!(expected[1].abs() > 1000.0, "{expected:?}");
    let column = table
        .outputs
        .iter()
        .position(|n| n == "descent.drift_crossrange_m")
        .unwrap();
    let mut seen = [false; 2];
    for row in &table.rows {
        assert!(row.status.is_ok(), "{:?}", row.status);
        let member = row.inputs[0] as usize;
        seen[member] = true;
        let got = row.outputs[column];
        assert!(
            (got - expected[member]).abs() <= 1e-9 * expected[member].abs().max(1.0),
            "run {}: {got} vs {}",
            row.index,
            expected[member]
        );
    }
    assert!(seen[0] && seen[1], "12 draws of two members give both");
    // an index outside the ensemble is a located error
    let bad = FIG10.replace("wind = \"none\"", &format!("wind = {}", ensemble(2)));
    let read = |_: &str| Ok(calm.to_owned());
    let e = load_str_with(&bad, "fig10.toml", &[], &read)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("environment.wind.member") && e.contains("0 to 1"),
        "{e}"
    );
}
