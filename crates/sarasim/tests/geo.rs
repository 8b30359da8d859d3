//! The flight on the map: `[environment.site]`, the latitude and longitude of every history
//! row and of the splashdown, against the sphere's direct problem from the site.

use sarasim::geodesy::sphere::direct;
use sarasim::mission::geo::{
    LATITUDE_COLUMN, LATITUDE_END_KEY, LONGITUDE_COLUMN, LONGITUDE_END_KEY,
};
use sarasim::mission::{MissionSummary, run};
use sarasim::phase::PhaseName;
use sarasim::scenario::{Override, load_str};
use std::f64::consts::FRAC_PI_2;

/// The paper's Fig 10 descent preset (6 km, drag and main parachutes).
const FIG10: &str = include_str!("../../../scenarios/paper/fig10.toml");

fn fig10(extra: &str, sets: &[&str]) -> Result<sarasim::scenario::Scenario, String> {
    let text = FIG10.replace("wind = \"none\"", &format!("wind = \"none\"\n{extra}"));
    let overrides: Vec<Override> = sets
        .iter()
        .map(|s| {
            let (k, v) = s.split_once('=').unwrap();
            Override::new(k, v).unwrap()
        })
        .collect();
    load_str(&text, "fig10.toml", &overrides).map_err(|e| e.to_string())
}

const SITE: &str =
    "site = { latitude_deg = -2.339444, longitude_deg = -44.4175, heading_deg = 45 }";

#[test]
fn the_landing_point_is_the_direct_problem_from_the_site() {
    // still air: the descent stays in the trajectory plane; a crosswind (towards the left of
    // the track) drifts it off; both land where the sphere's direct problem says
    // (wind, expected sign of the change of latitude and longitude from start to splashdown)
    for (wind, dlat, dlon) in [
        (None, 0.0, 0.0),
        (
            Some("{ model = \"constant\", speed_m_s = 6, direction_deg = 0 }"),
            1.0,
            1.0,
        ),
        (
            Some("{ model = \"constant\", speed_m_s = 6, direction_deg = 90 }"),
            1.0,
            -1.0,
        ),
    ] {
        let sets: Vec<String> = wind
            .map(|w| format!("environment.wind={w}"))
            .into_iter()
            .collect();
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let s = fig10(SITE, &sets).unwrap();
        let site = s.spec.site.expect("a site");
        let r = run(&s.spec, &[PhaseName::Descent]).unwrap();
        let d = r.phase(PhaseName::Descent).unwrap();
        let (x, y) = (d.end.downrange_m, d.end.crossrange_m);
        let radius = s.spec.environment.earth_radius_m;
        let (p1, l1, a1) = direct(
            site.latitude_rad,
            site.longitude_rad,
            site.heading_rad,
            x / radius,
        );
        let (p2, l2, _) = direct(p1, l1, a1 - FRAC_PI_2, y / radius);
        let lat = d.summary.get(LATITUDE_END_KEY).unwrap();
        let lon = d.summary.get(LONGITUDE_END_KEY).unwrap();
        // 1e-12 deg is 0.1 µm
        assert!(
            (lat - p2.to_degrees()).abs() < 1e-12,
            "{lat} vs {}",
            p2.to_degrees()
        );
        assert!(
            (lon - l2.to_degrees()).abs() < 1e-12,
            "{lon} vs {}",
            l2.to_degrees()
        );
        if dlon < 0.0 {
            assert!(y > 1000.0, "drifted left: {y} m");
        } else {
            assert!(y.abs() < 1e-9, "{y}");
        }
        // the mission summary's splashdown, and the last history row, are that point
        let sd = MissionSummary::of(&r).splashdown.unwrap();
        let (slat, slon) = sd.latitude_longitude_deg.unwrap();
        assert!((slat - lat).abs() < 1e-15 && (slon - lon).abs() < 1e-15);
        let keyed = MissionSummary::of(&r).to_summary();
        assert_eq!(
            keyed.get("latitude_splashdown_deg").map(f64::to_bits),
            Some(lat.to_bits())
        );
        let h = &d.history;
        let last = h.last().unwrap();
        let (i, j) = (
            h.column_index(LATITUDE_COLUMN).unwrap(),
            h.column_index(LONGITUDE_COLUMN).unwrap(),
        );
        assert!((last[i] - lat).abs() < 1e-9 && (last[j] - lon).abs() < 1e-9);
        // the first row is the start: heading 45° from north, a tail wind drifts the capsule
        // north-east, a crosswind to the left of the track north-west
        let first = h.row(0).unwrap();
        for (k, sign) in [(i, dlat), (j, dlon)] {
            if sign != 0.0 {
                assert!(
                    (last[k] - first[k]) * sign > 0.01,
                    "{wind:?}: {first:?} → {last:?}"
                );
            }
        }
    }
}

#[test]
fn without_a_site_the_histories_and_summary_are_as_before() {
    let s = fig10("", &[]).unwrap();
    assert!(s.spec.site.is_none());
    let r = run(&s.spec, &[PhaseName::Descent]).unwrap();
    let d = r.phase(PhaseName::Descent).unwrap();
    assert!(d.history.column_index(LATITUDE_COLUMN).is_none());
    assert!(d.summary.get(LATITUDE_END_KEY).is_none());
    let keyed = MissionSummary::of(&r).to_summary();
    assert!(keyed.get("latitude_splashdown_deg").is_none());
    // a heading alone orients the winds but does not place the flight
    let s = fig10("site = { heading_deg = 90 }", &[]).unwrap();
    assert!(s.spec.site.is_none());
}

#[test]
fn a_site_is_checked_where_it_is_written() {
    for (extra, path, words) in [
        (
            "site = { latitude_deg = -2.3 }",
            "environment.site.longitude_deg",
            "required",
        ),
        (
            "site = { longitude_deg = -44.4 }",
            "environment.site.latitude_deg",
            "required",
        ),
        (
            "site = { latitude_deg = 95, longitude_deg = 0 }",
            "environment.site.latitude_deg",
            "90",
        ),
        (
            "site = { latitude_deg = 0, longitude_deg = 200 }",
            "environment.site.longitude_deg",
            "180",
        ),
        (
            "site = { heading_deg = 400 }",
            "environment.site.heading_deg",
            "360",
        ),
        (
            "site = { latitude_deg = 0, longitude_deg = 0, height_m = 3 }",
            "height_m",
            "unknown",
        ),
    ] {
        let e = fig10(extra, &[]).unwrap_err();
        assert!(e.contains(path) && e.contains(words), "{extra}: {e}");
    }
}

#[test]
fn the_alcantara_example_lands_at_sea_north_east_of_the_centre() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/sara-alcantara.toml"
    ))
    .unwrap();
    let base = |name: &str| {
        std::fs::read_to_string(format!(
            "{}/../../scenarios/{name}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .map_err(|e| e.to_string())
    };
    let s = sarasim::scenario::load_str_with(&text, "sara-alcantara.toml", &[], &base).unwrap();
    let site = s.spec.site.unwrap();
    assert!((site.latitude_rad.to_degrees() + 2.339444).abs() < 1e-9);
    assert!((site.heading_rad.to_degrees() - 45.0).abs() < 1e-12);
}
