//! Maps for recovery teams: the campaign's landing points and 1, 2, 3 σ ellipses, and a run's
//! ground track, as GeoJSON (RFC 7946) and KML 2.2 (OGC 07-147r2). Pure formatting: values in,
//! text out ([`crate::output`] writes the files).
//!
//! GeoJSON: one `FeatureCollection`; positions are `[longitude, latitude]` in decimal degrees
//! (WGS84; the points' third number, 0, is the height of a splashdown at sea level); an
//! ellipse is a `Polygon` whose one ring is closed (first position repeated) and
//! counter-clockwise, the exterior-ring orientation of RFC 7946 §3.1.6; its edges are straight
//! in longitude/latitude, so the outline is sampled at [`RING_VERTICES`] points. KML: one
//! `Document` of `Placemark`s (`Point`, `LineString`, `Polygon` with an `outerBoundaryIs`
//! `LinearRing`), `coordinates` as `lon,lat,alt` tuples separated by spaces, heights clamped to
//! the ground (KML's default `altitudeMode`). Neither cuts a geometry at the antimeridian: a
//! dispersion straddling ±180° would need it (RFC 7946 §3.1.9).

use std::fmt::Write as _;

use sarasim::campaign::landing::{LandingDispersion, LandingPoint, RING_VERTICES, SiteInfo};
use serde_json::{Value, json};

/// The campaign's landing map, GeoJSON.
pub const LANDING_GEOJSON: &str = "landing.geojson";
/// The campaign's landing map, KML.
pub const LANDING_KML: &str = "landing.kml";
/// A run's ground track, GeoJSON.
pub const TRACK_GEOJSON: &str = "track.geojson";
/// A run's ground track, KML.
pub const TRACK_KML: &str = "track.kml";

/// A coordinate rounded to 1e-7 degree (1 cm), as JSON.
fn degrees(v: f64) -> Value {
    json!((v * 1e7).round() / 1e7)
}

/// `[lon, lat]` of (latitude, longitude) in degrees.
fn position(lat: f64, lon: f64) -> Value {
    Value::Array(vec![degrees(lon), degrees(lat)])
}

fn feature(properties: Value, geometry: Value) -> Value {
    json!({"type": "Feature", "properties": properties, "geometry": geometry})
}

/// The name of an ellipse: `2σ ellipse (86.5 %)`.
fn ellipse_name(sigma: f64, probability: f64) -> String {
    format!("{sigma}σ ellipse ({:.1} %)", 100.0 * probability)
}

/// The landing map as GeoJSON text: one point per landing (`run`: its index), the mean landing
/// point and the 1, 2, 3 σ ellipses (their numbers as properties), their outlines on the Earth
/// of `site` ([`LandingDispersion::ring`]).
pub fn landing_geojson(
    points: &[LandingPoint],
    dispersion: Option<&LandingDispersion>,
    site: &SiteInfo,
) -> String {
    let mut features: Vec<Value> = Vec::new();
    if let Some(d) = dispersion {
        for e in &d.ellipses {
            let ring: Vec<Value> = d
                .ring(e, site, RING_VERTICES)
                .into_iter()
                .map(|(lat, lon)| position(lat, lon))
                .collect();
            features.push(feature(
                json!({
                    "name": ellipse_name(e.sigma, e.probability),
                    "sigma": e.sigma,
                    "probability": e.probability,
                    "semi_major_m": e.semi_major_m,
                    "semi_minor_m": e.semi_minor_m,
                    "major_axis_azimuth_deg": e.major_axis_azimuth_deg,
                }),
                json!({"type": "Polygon", "coordinates": [ring]}),
            ));
        }
        features.push(feature(
            json!({"name": "mean landing point", "count": d.count}),
            json!({"type": "Point", "coordinates": [
                degrees(d.centre_longitude_deg), degrees(d.centre_latitude_deg), 0.0]}),
        ));
    }
    for p in points {
        features.push(feature(
            json!({"name": format!("run {}", p.index), "run": p.index}),
            json!({"type": "Point", "coordinates": [
                degrees(p.longitude_deg), degrees(p.latitude_deg), 0.0]}),
        ));
    }
    let doc = json!({"type": "FeatureCollection", "features": features});
    serde_json::to_string(&doc).unwrap_or_default() + "\n"
}

/// `&`, `<`, `>`, `"` escaped for XML text.
fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `lon,lat,0` tuples separated by spaces, 1e-7 degree (1 cm).
fn kml_coordinates(points: impl IntoIterator<Item = (f64, f64)>) -> String {
    let mut s = String::new();
    for (k, (lat, lon)) in points.into_iter().enumerate() {
        if k > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{:.7},{:.7},0", lon, lat);
    }
    s
}

fn kml_document(title: &str, body: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n<name>{}</name>\n{body}</Document>\n</kml>\n",
        xml_escape(title)
    )
}

fn kml_point(name: &str, lat: f64, lon: f64) -> String {
    format!(
        "<Placemark><name>{}</name><Point><coordinates>{}</coordinates></Point></Placemark>\n",
        xml_escape(name),
        kml_coordinates([(lat, lon)])
    )
}

/// The landing map as KML text (the same content as [`landing_geojson`]; the landing points
/// in a folder).
pub fn landing_kml(
    title: &str,
    points: &[LandingPoint],
    dispersion: Option<&LandingDispersion>,
    site: &SiteInfo,
) -> String {
    let mut body = String::new();
    if let Some(d) = dispersion {
        for e in &d.ellipses {
            let ring = d.ring(e, site, RING_VERTICES);
            let _ = writeln!(
                body,
                "<Placemark><name>{}</name><description>semi-axes {:.0} m × {:.0} m, major axis at \
                 {:.1}° from north</description><Polygon><outerBoundaryIs><LinearRing>\
                 <coordinates>{}</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>",
                xml_escape(&ellipse_name(e.sigma, e.probability)),
                e.semi_major_m,
                e.semi_minor_m,
                e.major_axis_azimuth_deg,
                kml_coordinates(ring)
            );
        }
        body.push_str(&kml_point(
            "mean landing point",
            d.centre_latitude_deg,
            d.centre_longitude_deg,
        ));
    }
    body.push_str("<Folder>\n<name>landing points</name>\n");
    for p in points {
        body.push_str(&kml_point(
            &format!("run {}", p.index),
            p.latitude_deg,
            p.longitude_deg,
        ));
    }
    body.push_str("</Folder>\n");
    kml_document(title, &body)
}

/// A run's ground track (latitude, longitude, deg, in flight order) and its last point (the
/// splashdown when the descent ran) as GeoJSON text.
pub fn track_geojson(track: &[(f64, f64)]) -> String {
    let mut features = Vec::new();
    if track.len() >= 2 {
        let line: Vec<Value> = track.iter().map(|&(lat, lon)| position(lat, lon)).collect();
        features.push(feature(
            json!({"name": "ground track"}),
            json!({"type": "LineString", "coordinates": line}),
        ));
    }
    if let Some(&(lat, lon)) = track.last() {
        features.push(feature(
            json!({"name": "end of flight"}),
            json!({"type": "Point", "coordinates": [degrees(lon), degrees(lat), 0.0]}),
        ));
    }
    let doc = json!({"type": "FeatureCollection", "features": features});
    serde_json::to_string(&doc).unwrap_or_default() + "\n"
}

/// [`track_geojson`] as KML text.
pub fn track_kml(title: &str, track: &[(f64, f64)]) -> String {
    let mut body = String::new();
    if track.len() >= 2 {
        let _ = writeln!(
            body,
            "<Placemark><name>ground track</name><LineString><tessellate>1</tessellate>\
             <coordinates>{}</coordinates></LineString></Placemark>",
            kml_coordinates(track.iter().copied())
        );
    }
    if let Some(&(lat, lon)) = track.last() {
        body.push_str(&kml_point("end of flight", lat, lon));
    }
    kml_document(title, &body)
}

/// The ground track of a run with a site: every phase's `latitude_deg`, `longitude_deg`
/// rows in flight order, a point repeated at a phase boundary dropped; empty without a site.
pub fn ground_track(result: &sarasim::mission::MissionResult) -> Vec<(f64, f64)> {
    use sarasim::mission::geo::{LATITUDE_COLUMN, LONGITUDE_COLUMN};
    let mut track: Vec<(f64, f64)> = Vec::new();
    for r in &result.phases {
        let h = &r.history;
        let (Some(i), Some(j)) = (
            h.column_index(LATITUDE_COLUMN),
            h.column_index(LONGITUDE_COLUMN),
        ) else {
            continue;
        };
        for row in h.rows() {
            let p = (row[i], row[j]);
            if p.0.is_finite() && p.1.is_finite() && track.last() != Some(&p) {
                track.push(p);
            }
        }
    }
    track
}
