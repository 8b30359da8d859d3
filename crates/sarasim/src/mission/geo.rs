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
//!
//! Over the rotating WGS84 Earth ([`crate::environment::RotatingEarth`]) the ground
//! coordinates and the altitude (the height above the ellipsoid, column `altitude_m`) give
//! the position in the Earth-fixed mission frame ([`RotatingEarth::position_m`]), and its
//! geodetic latitude and longitude are the outputs (not the sphere's mapping).

use crate::environment::{Environment, RotatingEarth};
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
/// starts at `site` in `environment` (the sphere of its Earth radius, or its rotating Earth).
pub fn locate(r: &mut PhaseResult, site: &Site, environment: &Environment) {
    let radius_m = environment.earth_radius_m;
    if let Some(earth) = &environment.rotating {
        return locate_on_ellipsoid(r, earth, radius_m);
    }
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

/// Geodetic latitude and longitude (deg) of the point at `downrange_m`, `crossrange_m` and
/// height `altitude_m` over `earth` (`radius_m` the scale of the ground coordinates).
pub fn geodetic_deg(
    earth: &RotatingEarth,
    downrange_m: f64,
    crossrange_m: f64,
    altitude_m: f64,
    radius_m: f64,
) -> (f64, f64) {
    let g = earth.geodetic(earth.position_m(downrange_m, crossrange_m, altitude_m, radius_m));
    (g.latitude_rad.to_degrees(), g.longitude_rad.to_degrees())
}

fn locate_on_ellipsoid(r: &mut PhaseResult, earth: &RotatingEarth, radius_m: f64) {
    let h = &mut r.history;
    if let (Some(x), Some(z)) = (h.column_index("downrange_m"), h.column_index("altitude_m")) {
        let y = h.column_index("crossrange_m");
        let y_end = r.end.crossrange_m;
        h.add_columns([LATITUDE_COLUMN, LONGITUDE_COLUMN], |row| {
            let (lat, lon) =
                geodetic_deg(earth, row[x], y.map_or(y_end, |j| row[j]), row[z], radius_m);
            [lat, lon]
        });
    }
    let e = &r.end;
    let (lat, lon) = geodetic_deg(earth, e.downrange_m, e.crossrange_m, e.altitude_m, radius_m);
    r.summary.set(LATITUDE_END_KEY, lat);
    r.summary.set(LONGITUDE_END_KEY, lon);
}
