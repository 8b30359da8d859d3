//! The sphere: the direct and inverse problems along great circles, and the map of the
//! spherical model's ground coordinates (downrange, crossrange) onto latitude and longitude
//! through a start site ([`Site`]).
//!
//! A point of the unit sphere at latitude φ and longitude λ is
//! p = (cos φ cos λ, cos φ sin λ, sin φ); its east and north unit vectors are those of
//! [`super::enu_axes`]. Going the angle δ = s/R from p₁ at azimuth α₁ (clockwise from north)
//! along the great circle gives p₂ = cos δ p₁ + sin δ t₁ with t₁ = sin α₁ ê₁ + cos α₁ n̂₁, i.e.
//! sin φ₂ = sin φ₁ cos δ + cos φ₁ sin δ cos α₁ and
//! λ₂ = λ₁ + atan2(sin α₁ sin δ cos φ₁, cos δ − sin φ₁ sin φ₂) (the navigator's formulas,
//! e.g. Williams' Aviation Formulary).
//!
//! The spherical model ([`crate::dynamics::rigid_body`]) measures downrange as R λ_t and
//! crossrange as R φ_t in the trajectory's own spherical coordinates: λ_t the angle along the
//! great circle of the trajectory plane from the start point, φ_t the angle off it towards
//! the crossrange direction ĉ = û × d̂ (to the left of the track). With the start at the site
//! (unit vector X̂ = p_site, Ŷ = sin ψ ê + cos ψ n̂ the heading ψ's direction there,
//! Ẑ = X̂ × Ŷ) a ground point is p = cos φ_t (cos λ_t X̂ + sin λ_t Ŷ) + sin φ_t Ẑ: the
//! direct problem from the site along the heading for the downrange distance, then a quarter
//! turn to the left and the direct problem again for the crossrange distance.

use super::{Vec3, dot, enu_axes};
use crate::state::wrap_angle;

/// The unit vector of latitude φ and longitude λ (rad).
pub fn unit_vector(latitude_rad: f64, longitude_rad: f64) -> Vec3 {
    let (sp, cp) = latitude_rad.sin_cos();
    let (sl, cl) = longitude_rad.sin_cos();
    [cp * cl, cp * sl, sp]
}

/// Latitude and longitude (rad, the longitude wrapped to (−π, π]) of a non-zero vector.
pub fn latitude_longitude(p: Vec3) -> (f64, f64) {
    let w = p[0].hypot(p[1]);
    let lon = if w > 0.0 { p[1].atan2(p[0]) } else { 0.0 };
    (p[2].atan2(w), wrap_angle(lon))
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn combine(a: f64, u: Vec3, b: f64, v: Vec3) -> Vec3 {
    [
        a * u[0] + b * v[0],
        a * u[1] + b * v[1],
        a * u[2] + b * v[2],
    ]
}

/// The unit tangent at latitude φ, longitude λ pointing along azimuth α (rad).
fn tangent(latitude_rad: f64, longitude_rad: f64, azimuth_rad: f64) -> Vec3 {
    let [e, n, _] = enu_axes(latitude_rad, longitude_rad);
    let (sa, ca) = azimuth_rad.sin_cos();
    combine(sa, e, ca, n)
}

/// The azimuth (rad, clockwise from north, in (−π, π]) of the tangent `t` at the point `p`
/// of the unit sphere.
fn azimuth_at(p: Vec3, t: Vec3) -> f64 {
    let (lat, lon) = latitude_longitude(p);
    let [e, n, _] = enu_axes(lat, lon);
    dot(t, e).atan2(dot(t, n))
}

/// The direct problem on the sphere: from (φ₁, λ₁) along azimuth α₁ (rad) for the central
/// angle δ = s/R (rad). Returns (φ₂, λ₂, α₂): the end point (longitude wrapped to (−π, π])
/// and the azimuth of the great circle there (the forward azimuth, in (−π, π]).
pub fn direct(
    latitude_rad: f64,
    longitude_rad: f64,
    azimuth_rad: f64,
    angle_rad: f64,
) -> (f64, f64, f64) {
    let p1 = unit_vector(latitude_rad, longitude_rad);
    let t1 = tangent(latitude_rad, longitude_rad, azimuth_rad);
    let (sd, cd) = angle_rad.sin_cos();
    let p2 = combine(cd, p1, sd, t1);
    let t2 = combine(-sd, p1, cd, t1);
    let (lat, lon) = latitude_longitude(p2);
    (lat, lon, azimuth_at(p2, t2))
}

/// The inverse problem on the sphere: the central angle δ (rad, in [0, π]) between two
/// points and the initial azimuth α₁ (rad, in (−π, π]) from the first towards the second.
pub fn inverse(lat1_rad: f64, lon1_rad: f64, lat2_rad: f64, lon2_rad: f64) -> (f64, f64) {
    let p1 = unit_vector(lat1_rad, lon1_rad);
    let p2 = unit_vector(lat2_rad, lon2_rad);
    let c = cross(p1, p2);
    let angle = dot(c, c).sqrt().atan2(dot(p1, p2));
    // the direction from p1 towards p2 in p1's tangent plane: p2 minus its part along p1
    let d = combine(1.0, p2, -dot(p1, p2), p1);
    let [e, n, _] = enu_axes(lat1_rad, lon1_rad);
    (angle, dot(d, e).atan2(dot(d, n)))
}

/// Where a flight starts on the Earth: the start point's latitude and longitude and the
/// heading (azimuth, clockwise from north) of the trajectory plane there, rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    /// Latitude of the start point (downrange 0, crossrange 0), rad.
    pub latitude_rad: f64,
    /// Longitude of the start point, rad, east positive.
    pub longitude_rad: f64,
    /// Azimuth of the downrange direction at the start point, clockwise from north, rad.
    pub heading_rad: f64,
}

/// The trajectory's spherical coordinates attached to a [`Site`] on a sphere of radius R:
/// maps (downrange, crossrange) to latitude and longitude and back (module header).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrajectoryFrame {
    x: Vec3,
    y: Vec3,
    z: Vec3,
    radius_m: f64,
}

impl TrajectoryFrame {
    /// The frame of `site` on the sphere of radius `radius_m`.
    pub fn new(site: &Site, radius_m: f64) -> Self {
        let x = unit_vector(site.latitude_rad, site.longitude_rad);
        let y = tangent(site.latitude_rad, site.longitude_rad, site.heading_rad);
        Self {
            x,
            y,
            z: cross(x, y),
            radius_m,
        }
    }

    /// Latitude and longitude (rad; the longitude in (−π, π]) of the ground point at
    /// `downrange_m` and `crossrange_m` (the spherical model's R λ_t and R φ_t).
    pub fn latitude_longitude(&self, downrange_m: f64, crossrange_m: f64) -> (f64, f64) {
        let (sl, cl) = (downrange_m / self.radius_m).sin_cos();
        let (sp, cp) = (crossrange_m / self.radius_m).sin_cos();
        let in_plane = combine(cl, self.x, sl, self.y);
        latitude_longitude(combine(cp, in_plane, sp, self.z))
    }

    /// The ground coordinates (downrange, crossrange), m, of latitude and longitude (rad):
    /// the inverse of [`TrajectoryFrame::latitude_longitude`] (downrange within ±π R).
    pub fn ground_m(&self, latitude_rad: f64, longitude_rad: f64) -> (f64, f64) {
        let p = unit_vector(latitude_rad, longitude_rad);
        let (px, py, pz) = (dot(p, self.x), dot(p, self.y), dot(p, self.z));
        (
            self.radius_m * py.atan2(px),
            self.radius_m * pz.atan2(px.hypot(py)),
        )
    }
}
