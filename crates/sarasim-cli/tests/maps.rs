//! The landing maps and ground tracks for recovery teams: `sarasim montecarlo` and
//! `sarasim run` of a scenario with a site write GeoJSON that the GeoJSON project's schema
//! accepts (tests/data/geojson) and that follows RFC 7946's rules the schema cannot state
//! (closed, counter-clockwise rings; longitude first), and KML with the KML 2.2 structure.

mod common;
use common::{SARA_MC, ok, sarasim, scratch};

use serde_json::Value;
use std::path::Path;

const ALCANTARA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenarios/sara-alcantara.toml"
);
const SCHEMA: &str = include_str!("data/geojson/FeatureCollection.json");
const KML_NS: &str = "http://www.opengis.net/kml/2.2";

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&read(p)).unwrap()
}

/// Asserts that `doc` is a valid GeoJSON FeatureCollection by the schema.
fn assert_schema_valid(doc: &Value) {
    let schema: Value = serde_json::from_str(SCHEMA).unwrap();
    let validator = jsonschema::validator_for(&schema).unwrap();
    let errors: Vec<String> = validator.iter_errors(doc).map(|e| e.to_string()).collect();
    assert!(errors.is_empty(), "{errors:?}");
}

/// Twice the signed area of a ring in (longitude, latitude): positive counter-clockwise.
fn signed_area2(ring: &[(f64, f64)]) -> f64 {
    ring.windows(2)
        .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
        .sum()
}

fn pair(v: &Value) -> (f64, f64) {
    (v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

#[test]
fn a_campaign_with_a_site_writes_landing_maps_that_load_in_a_gis() {
    let dir = scratch("maps-mc");
    let out = dir.display().to_string();
    ok(&sarasim(&[
        "montecarlo",
        ALCANTARA,
        "--runs",
        "12",
        "--seed",
        "5",
        "--plots",
        "none",
        "--out",
        &out,
    ]));
    let stats = json(&dir.join("stats.json"));
    let landing = &stats["landing"];
    let centre = (
        landing["centre_longitude_deg"].as_f64().unwrap(),
        landing["centre_latitude_deg"].as_f64().unwrap(),
    );
    let doc = json(&dir.join("landing.geojson"));
    assert_schema_valid(&doc);
    // the schema is not a formality: a feature without its type fails it
    let mut broken = doc.clone();
    broken["features"][0]
        .as_object_mut()
        .unwrap()
        .remove("type");
    let schema: Value = serde_json::from_str(SCHEMA).unwrap();
    assert!(
        !jsonschema::validator_for(&schema)
            .unwrap()
            .is_valid(&broken)
    );

    let features = doc["features"].as_array().unwrap();
    let kind = |f: &Value| f["geometry"]["type"].as_str().unwrap().to_owned();
    let polygons: Vec<&Value> = features.iter().filter(|f| kind(f) == "Polygon").collect();
    let points: Vec<&Value> = features.iter().filter(|f| kind(f) == "Point").collect();
    assert_eq!(polygons.len(), 3, "1, 2, 3 σ");
    assert_eq!(points.len(), 12 + 1, "every landing and the mean");
    let mut areas = Vec::new();
    for (k, p) in polygons.iter().enumerate() {
        assert_eq!(p["properties"]["sigma"].as_f64(), Some(k as f64 + 1.0));
        let rings = p["geometry"]["coordinates"].as_array().unwrap();
        assert_eq!(rings.len(), 1, "one exterior ring, no holes");
        let ring: Vec<(f64, f64)> = rings[0].as_array().unwrap().iter().map(pair).collect();
        assert!(ring.len() >= 4);
        assert_eq!(ring.first(), ring.last(), "closed");
        let a = signed_area2(&ring);
        assert!(a > 0.0, "counter-clockwise (RFC 7946 §3.1.6): {a}");
        areas.push(a);
        // longitude first: the ring surrounds the centre given as (lon, lat)
        let (lo, hi) = ring
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p.0), h.max(p.0)));
        assert!(lo < centre.0 && centre.0 < hi, "{lo} {} {hi}", centre.0);
    }
    // the k-σ ellipse's area grows as k²
    assert!((areas[2] / areas[0] - 9.0).abs() < 1e-3 * 9.0, "{areas:?}");
    let mean = points
        .iter()
        .find(|p| p["properties"]["name"] == "mean landing point")
        .unwrap();
    let c = pair(&mean["geometry"]["coordinates"]);
    assert!((c.0 - centre.0).abs() < 1e-7 && (c.1 - centre.1).abs() < 1e-7);

    let kml = read(&dir.join("landing.kml"));
    let xml = roxmltree::Document::parse(&kml).unwrap();
    let root = xml.root_element();
    assert_eq!(root.tag_name().name(), "kml");
    assert_eq!(root.tag_name().namespace(), Some(KML_NS));
    let document: Vec<_> = root.children().filter(|n| n.is_element()).collect();
    assert_eq!(document.len(), 1);
    assert_eq!(document[0].tag_name().name(), "Document");
    let named = |name: &'static str| {
        xml.descendants()
            .filter(move |n| n.has_tag_name((KML_NS, name)))
    };
    assert_eq!(named("Placemark").count(), 3 + 12 + 1);
    for ring in named("LinearRing") {
        assert_eq!(ring.parent().unwrap().tag_name().name(), "outerBoundaryIs");
        assert_eq!(
            ring.parent().unwrap().parent().unwrap().tag_name().name(),
            "Polygon"
        );
        let text = ring
            .children()
            .find(|n| n.has_tag_name((KML_NS, "coordinates")))
            .unwrap()
            .text()
            .unwrap();
        let tuples: Vec<(f64, f64)> = text
            .split_whitespace()
            .map(|t| {
                // lon,lat,alt with no spaces inside a tuple
                let v: Vec<f64> = t.split(',').map(|x| x.parse().unwrap()).collect();
                assert_eq!(v.len(), 3, "{t}");
                (v[0], v[1])
            })
            .collect();
        assert!(tuples.len() >= 4 && tuples.first() == tuples.last());
        assert!(signed_area2(&tuples) > 0.0);
    }
    for p in named("Point") {
        let text = p
            .children()
            .find(|n| n.has_tag_name((KML_NS, "coordinates")))
            .unwrap()
            .text()
            .unwrap();
        assert_eq!(text.split(',').count(), 3, "{text}");
    }
    // the ellipses are on stdout too
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_with_a_site_writes_its_ground_track_and_one_without_writes_no_maps() {
    let dir = scratch("maps-run");
    let out = dir.join("run").display().to_string();
    let o = sarasim(&["run", ALCANTARA, "--plots", "none", "--out", &out]);
    ok(&o);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("latitude_splashdown_deg") && stdout.contains("° S,"),
        "{stdout}"
    );
    let summary = json(&dir.join("run/summary.json"));
    let lat = summary["mission"]["latitude_splashdown_deg"]
        .as_f64()
        .unwrap();
    let lon = summary["mission"]["longitude_splashdown_deg"]
        .as_f64()
        .unwrap();
    let doc = json(&dir.join("run/track.geojson"));
    assert_schema_valid(&doc);
    let line = doc["features"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["geometry"]["type"] == "LineString")
        .unwrap();
    let coords = line["geometry"]["coordinates"].as_array().unwrap();
    let end = pair(coords.last().unwrap());
    assert!(
        (end.0 - lon).abs() < 1e-7 && (end.1 - lat).abs() < 1e-7,
        "{end:?} vs {lon} {lat}"
    );
    let kml = read(&dir.join("run/track.kml"));
    let xml = roxmltree::Document::parse(&kml).unwrap();
    assert_eq!(
        xml.descendants()
            .filter(|n| n.has_tag_name((KML_NS, "LineString")))
            .count(),
        1
    );

    // no site: no map files
    let out = dir.join("mc").display().to_string();
    ok(&sarasim(&[
        "montecarlo",
        SARA_MC,
        "--runs",
        "3",
        "--phase",
        "separation",
        "--plots",
        "none",
        "--out",
        &out,
    ]));
    for f in ["landing.geojson", "landing.kml"] {
        assert!(!dir.join("mc").join(f).exists(), "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn over_the_rotating_earth_the_map_shows_the_runs_own_landing_points() {
    let rotating = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/sara-alcantara-rotating.toml"
    );
    let dir = scratch("maps-mc-rotating");
    let out = dir.display().to_string();
    ok(&sarasim(&[
        "montecarlo",
        rotating,
        "--runs",
        "8",
        "--seed",
        "5",
        "--plots",
        "none",
        "--out",
        &out,
    ]));
    let stats = json(&dir.join("stats.json"));
    assert_eq!(stats["campaign"]["site"]["earth"], "wgs84");
    // each run's splashdown as runs.csv has it (the run's summary) and as the map has it
    let csv = read(&dir.join("runs.csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let (i, j, k) = (
        col("index"),
        col("mission.latitude_splashdown_deg"),
        col("mission.longitude_splashdown_deg"),
    );
    let runs: Vec<(u64, f64, f64)> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[i].parse().unwrap(),
                f[j].parse().unwrap(),
                f[k].parse().unwrap(),
            )
        })
        .collect();
    assert_eq!(runs.len(), 8);
    let doc = json(&dir.join("landing.geojson"));
    assert_schema_valid(&doc);
    let mapped: Vec<&Value> = doc["features"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["properties"]["run"].is_u64())
        .collect();
    assert_eq!(mapped.len(), runs.len());
    for (f, (index, lat, lon)) in mapped.iter().zip(&runs) {
        assert_eq!(f["properties"]["run"].as_u64(), Some(*index));
        let (x, y) = pair(&f["geometry"]["coordinates"]);
        // the files round to 1e-7° (1 cm)
        assert!(
            (x - lon).abs() <= 0.51e-7 && (y - lat).abs() <= 0.51e-7,
            "run {index}: ({y}, {x}) on the map, ({lat}, {lon}) in runs.csv"
        );
    }
}
