//! The flight on the map: every phase's history and end point in latitude and longitude,
//! computed here, once per run, from the ground coordinates (downrange, crossrange) and the
//! site ([`crate::geodesy::sphere`]: the spherical model's coordinates are the trajectory's
//! own spherical coordinates, attached to the site and its heading, on the sphere of the
//! environment's Earth radius).
//!
//! A history gets the columns [`LATITUDE_COLUMN`] and [`LONGITUDE_COLUMN`] (deg, the
//! longitude wrapped to (−180, 180]); a phase without a `crossrange_m` column flies in the
//! trajectory plane at its end state's crossrange (the planar phases). Each phase's summary
//! gets its end point as [`LATITUDE_END_KEY`] and [`LONGITUDE_END_KEY`].

use crate::geodesy::sphere::{Site, TrajectoryFrame};
use crate::phase::PhaseResult;

/// The latitude column of a history, deg.
pub const LATITUDE_COLUMN: &str = "latitude_deg";
/// The longitude column of a history, deg east.
pub const LONGITUDE_COLUMN: &str = "longitude_deg";
/// A phase's summary key of its end point's latitude, deg.
pub const LATITUDE_END_KEY: &str = "latitude_end_deg";
/// A phase's summary key of its end point's longitude, deg east.
pub const LONGITUDE_END_KEY: &str = "longitude_end_deg";

/// Latitude and longitude (deg) of the ground point (downrange, crossrange) (m) in `frame`.
pub fn latitude_longitude_deg(
    frame: &TrajectoryFrame,
    downrange_m: f64,
    crossrange_m: f64,
) -> (f64, f64) {
    let (lat, lon) = frame.latitude_longitude(downrange_m, crossrange_m);
    (lat.to_degrees(), lon.to_degrees())
}

/// Adds the latitude and longitude of `r`'s history rows and end point, for a flight that
/// starts at `site` over a sphere of radius `radius_m`.
pub fn locate(r: &mut PhaseResult, site: &Site, radius_m: f64) {
    let frame = TrajectoryFrame::new(site, radius_m);
    let h = &mut r.history;
    if let Some(x) = h.column_index("downrange_m") {
        let y = h.column_index("crossrange_m");
        let y_end = r.end.crossrange_m;
        h.add_columns([LATITUDE_COLUMN, LONGITUDE_COLUMN], |row| {
            let (lat, lon) = latitude_longitude_deg(&frame, row[x], y.map_or(y_end, |j| row[j]));
            [lat, lon]
        });
    }
    let (lat, lon) = latitude_longitude_deg(&frame, r.end.downrange_m, r.end.crossrange_m);
    r.summary.set(LATITUDE_END_KEY, lat);
    r.summary.set(LONGITUDE_END_KEY, lon);
}
