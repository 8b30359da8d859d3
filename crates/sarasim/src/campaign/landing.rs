//! The campaign's landing points on the map and their dispersion ellipses at 1, 2 and 3 σ.
//!
//! **Points.** Each ok run's landing point is the run's own geodetic splashdown
//! (`mission.latitude_splashdown_deg`, `mission.longitude_splashdown_deg`, which every flight
//! with a site records: [`crate::mission::geo`]); only a row without them (a table written
//! before they existed) is mapped from its ground coordinates (`mission.downrange_splashdown_m`,
//! `mission.crossrange_splashdown_m`) through the campaign's site, as the runs do: onto the
//! sphere ([`crate::geodesy::sphere`]), or over the WGS84 ellipsoid at height 0
//! ([`RotatingEarth::position_m`]).
//!
//! **Dispersion on the sphere** ([`LandingEarth::Spherical`]). The centre is the mapped mean of
//! the ground coordinates; each point is projected onto the tangent plane there (east
//! E = R p·ê, north N = R p·n̂: the orthographic projection, whose distortion over a
//! dispersion of d is of order (d/R)², 1e-4 relative at 60 km).
//!
//! **Dispersion on the ellipsoid** ([`LandingEarth::Wgs84`], a campaign over
//! `environment.earth = "wgs84_rotating"`). Each point r (ECEF, height 0) is taken to the
//! local (E, N, U) about the centre c through ECEF, (E, N, U) = Rᵀ(φ_c, λ_c)(r − r_c)
//! ([`crate::geodesy::local_enu`]): the orthographic projection onto the ellipsoid's tangent
//! plane at c. The centre is the point of the ellipsoid whose mean (E, N) offset is zero: the
//! offsets are linear in r, so it is the foot of the normal through the points' mean ECEF
//! position (via [`crate::geodesy::Ellipsoid::to_geodetic`], height dropped); one pass moving c
//! by the remaining mean offset removes the rounding. Against the azimuthal-equidistant offsets
//! (geodesic distance s at its azimuth) the projection shortens a distance s by about
//! s³/(6ρ²), ρ the normal section's radius of curvature: covariances within (d/a)² relative
//! (1.5e-6 at d = 7.8 km; measured 2.6e-7 on points placed by Vincenty's direct problem at
//! 60° N), where the sphere's mapping of the same runs' ground coordinates is off by
//! |R/ρ − 1| in distance (2.8e-3 of the larger variance there for R = 6371 km).
//!
//! **Ellipse.** The sample covariance Σ = [[σ_EE, σ_EN], [σ_EN, σ_NN]] (n − 1) of (E, N) gives
//! the k-σ ellipse: semi-axes k √λ with λ₁,₂ = (σ_EE + σ_NN)/2 ± √(((σ_EE − σ_NN)/2)² + σ_EN²),
//! the major axis at θ = ½ atan2(2σ_EN, σ_EE − σ_NN) from east, i.e. at the azimuth 90° − θ from
//! north. For a bivariate normal the k-σ ellipse holds the probability 1 − exp(−k²/2)
//! (Abramowitz & Stegun 26.3.21): 39.3 %, 86.5 %, 98.9 % at k = 1, 2, 3 — not the
//! 68/95/99.7 % of one dimension.
//!
//! An ellipse's outline ([`LandingDispersion::ring`]) is sampled at n points counter-clockwise
//! seen from above (east → north) in the tangent plane at the centre, taken back onto the
//! Earth along the centre's normal (the inverse of the projection above: on the sphere the
//! inverse orthographic projection; on the ellipsoid the point r_c + E ê + N n̂ + t û with t
//! the root of the ellipsoid's equation nearest 0, then its latitude and longitude by
//! [`crate::geodesy::Ellipsoid::to_geodetic`], its height, ~1e-9 m, dropped), and closed (the
//! first point repeated): the exterior ring GeoJSON (RFC 7946 §3.1.6) wants. So every vertex's
//! (E, N) about the centre is on its ellipse to rounding (5e-13 relative in the Mahalanobis
//! distance, a 3σ outline of 200 km included), where projecting along each vertex's own normal
//! would be off by about d²/(2R²).

use serde::{Deserialize, Serialize};

use super::results::ResultTable;
use crate::environment::{Environment, RotatingEarth};
use crate::geodesy::sphere::{Site, TrajectoryFrame, latitude_longitude, unit_vector};
use crate::geodesy::{Ellipsoid, Geodetic, Vec3, WGS84, dot, enu_axes, local_enu};

/// The landing-point ground columns of a campaign table (downrange, crossrange, m).
pub const LANDING_COLUMNS: [&str; 2] = [
    "mission.downrange_splashdown_m",
    "mission.crossrange_splashdown_m",
];

/// The runs' own geodetic landing-point columns (latitude, longitude, deg), in the table of
/// every campaign with a site.
pub const GEODETIC_LANDING_COLUMNS: [&str; 2] = [
    "mission.latitude_splashdown_deg",
    "mission.longitude_splashdown_deg",
];

/// The multiples of σ of the reported ellipses.
pub const SIGMAS: [f64; 3] = [1.0, 2.0, 3.0];

/// Vertices of an ellipse's outline in the exported maps (before closing it).
pub const RING_VERTICES: usize = 72;

/// The figure of the Earth a campaign's landing points and ellipses are measured on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LandingEarth {
    /// The sphere of [`SiteInfo::earth_radius_m`] (`environment.earth = "spherical"` or
    /// `"flat"`, mapped as the sphere), and every campaign recorded before the field existed.
    #[default]
    Spherical,
    /// The WGS84 ellipsoid (`environment.earth = "wgs84_rotating"`).
    Wgs84,
}

impl LandingEarth {
    /// True for the sphere (not written into `stats.json`, so that the identity of a campaign
    /// on the sphere reads as before).
    pub fn is_spherical(&self) -> bool {
        *self == LandingEarth::Spherical
    }
}

/// Where a campaign's flights start, as recorded in its identity (degrees, so that
/// `stats.json` reads as a user wrote the scenario), and the Earth they land on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SiteInfo {
    /// Latitude of the start point, deg.
    pub latitude_deg: f64,
    /// Longitude of the start point, deg east.
    pub longitude_deg: f64,
    /// Azimuth of the trajectory plane, clockwise from north, deg.
    pub heading_deg: f64,
    /// Radius of the sphere the ground coordinates are measured on (over the ellipsoid, their
    /// scale: [`RotatingEarth::position_m`]), m.
    pub earth_radius_m: f64,
    /// The Earth of the landing points and ellipses; absent (the sphere) in a campaign
    /// recorded before it existed, and not written for the sphere.
    #[serde(default, skip_serializing_if = "LandingEarth::is_spherical")]
    pub earth: LandingEarth,
}

impl SiteInfo {
    /// The record of `site` for flights in `environment`: its Earth radius, and WGS84 when it
    /// flies the rotating Earth (the scenario's `wgs84_rotating`, whose ellipsoid is WGS84).
    pub fn new(site: &Site, environment: &Environment) -> Self {
        Self {
            latitude_deg: site.latitude_rad.to_degrees(),
            longitude_deg: site.longitude_rad.to_degrees(),
            heading_deg: site.heading_rad.to_degrees(),
            earth_radius_m: environment.earth_radius_m,
            earth: if environment.rotating.is_some() {
                LandingEarth::Wgs84
            } else {
                LandingEarth::Spherical
            },
        }
    }

    /// The site (radians).
    pub fn site(&self) -> Site {
        Site {
            latitude_rad: self.latitude_deg.to_radians(),
            longitude_rad: self.longitude_deg.to_radians(),
            heading_rad: self.heading_deg.to_radians(),
        }
    }

    /// The trajectory frame of the site on the sphere.
    pub fn frame(&self) -> TrajectoryFrame {
        TrajectoryFrame::new(&self.site(), self.earth_radius_m)
    }

    /// How this campaign's ground coordinates map onto the Earth (for the rows without their
    /// geodetic columns).
    fn ground_map(&self) -> GroundMap {
        match self.earth {
            LandingEarth::Spherical => GroundMap::Sphere(self.frame()),
            LandingEarth::Wgs84 => {
                GroundMap::Ellipsoid(RotatingEarth::wgs84(&self.site()), self.earth_radius_m)
            }
        }
    }
}

/// The map of (downrange, crossrange) to latitude and longitude the runs use.
enum GroundMap {
    Sphere(TrajectoryFrame),
    Ellipsoid(RotatingEarth, f64),
}

impl GroundMap {
    /// Latitude and longitude (deg) of the ground point (m) at sea level.
    fn latitude_longitude_deg(&self, downrange_m: f64, crossrange_m: f64) -> (f64, f64) {
        match self {
            GroundMap::Sphere(frame) => {
                crate::mission::geo::latitude_longitude_deg(frame, downrange_m, crossrange_m)
            }
            GroundMap::Ellipsoid(earth, radius_m) => {
                crate::mission::geo::geodetic_deg(earth, downrange_m, crossrange_m, 0.0, *radius_m)
            }
        }
    }
}

/// One k-σ landing ellipse.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LandingEllipse {
    /// k, the multiple of σ.
    pub sigma: f64,
    /// The probability inside it for a bivariate normal, 1 − exp(−k²/2).
    pub probability: f64,
    /// Semi-major axis k √λ₁, m.
    pub semi_major_m: f64,
    /// Semi-minor axis k √λ₂, m.
    pub semi_minor_m: f64,
    /// Azimuth of the major axis, clockwise from north, deg, in (−180, 180] (the axis is a
    /// line: this and its opposite describe it; the value reported is in [0, 180)).
    pub major_axis_azimuth_deg: f64,
}

/// The landing points' dispersion: centre and ellipses (the `landing` block of `stats.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LandingDispersion {
    /// Landing points used (ok runs with both coordinates finite).
    pub count: usize,
    /// Latitude of the mean landing point, deg.
    pub centre_latitude_deg: f64,
    /// Longitude of the mean landing point, deg east, in (−180, 180].
    pub centre_longitude_deg: f64,
    /// The 1, 2 and 3 σ ellipses.
    pub ellipses: Vec<LandingEllipse>,
    /// Sample covariance of (east, north) about the centre, m²: [σ_EE, σ_EN, σ_NN].
    pub covariance_m2: [f64; 3],
}

/// One run's landing point on the map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LandingPoint {
    /// The run index.
    pub index: u64,
    /// Latitude, deg.
    pub latitude_deg: f64,
    /// Longitude, deg east, in (−180, 180].
    pub longitude_deg: f64,
}

/// The landing points of the ok runs of `table`, in run order: each run's own geodetic
/// splashdown where the table has it, else its ground coordinates mapped through `site`
/// (module header); runs with neither finite are left out.
pub fn landing_points(site: &SiteInfo, table: &ResultTable) -> Vec<LandingPoint> {
    let col = |name: &str| table.outputs.iter().position(|c| c == name);
    let geodetic = col(GEODETIC_LANDING_COLUMNS[0]).zip(col(GEODETIC_LANDING_COLUMNS[1]));
    let ground = col(LANDING_COLUMNS[0]).zip(col(LANDING_COLUMNS[1]));
    let map = site.ground_map();
    let pair = |r: &super::results::TableRow, (i, j): (usize, usize)| {
        Some((*r.outputs.get(i)?, *r.outputs.get(j)?))
            .filter(|(a, b)| a.is_finite() && b.is_finite())
    };
    table
        .rows
        .iter()
        .filter(|r| r.status.is_ok())
        .filter_map(|r| {
            let (latitude_deg, longitude_deg) = match geodetic.and_then(|c| pair(r, c)) {
                Some(p) => p,
                None => {
                    let (x, y) = ground.and_then(|c| pair(r, c))?;
                    map.latitude_longitude_deg(x, y)
                }
            };
            Some(LandingPoint {
                index: r.index,
                latitude_deg,
                longitude_deg,
            })
        })
        .collect()
}

/// (run index, downrange, crossrange) of the ok runs with a finite splashdown.
fn ground_points(table: &ResultTable) -> Vec<(u64, f64, f64)> {
    let col = |name: &str| table.outputs.iter().position(|c| c == name);
    let (Some(x), Some(y)) = (col(LANDING_COLUMNS[0]), col(LANDING_COLUMNS[1])) else {
        return Vec::new();
    };
    table
        .rows
        .iter()
        .filter(|r| r.status.is_ok())
        .map(|r| (r.index, r.outputs[x], r.outputs[y]))
        .filter(|(_, a, b)| a.is_finite() && b.is_finite())
        .collect()
}

/// The dispersion of the landing points of `table` for flights from `site`, on its Earth
/// (module header); `None` with fewer than three points.
pub fn landing_dispersion(site: &SiteInfo, table: &ResultTable) -> Option<LandingDispersion> {
    match site.earth {
        LandingEarth::Spherical => sphere_dispersion(site, table),
        LandingEarth::Wgs84 => {
            let points: Vec<(f64, f64)> = landing_points(site, table)
                .iter()
                .map(|p| (p.latitude_deg, p.longitude_deg))
                .collect();
            ellipsoid_dispersion(&WGS84, &points)
        }
    }
}

/// On the sphere: the centre the mapped mean of the ground coordinates, the offsets the
/// orthographic projection onto the sphere's tangent plane there.
fn sphere_dispersion(site: &SiteInfo, table: &ResultTable) -> Option<LandingDispersion> {
    let points: Vec<(f64, f64)> = ground_points(table)
        .into_iter()
        .map(|(_, x, y)| (x, y))
        .collect();
    if points.len() < 3 {
        return None;
    }
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let frame = site.frame();
    let (clat, clon) = frame.latitude_longitude(mx, my);
    let [e, nn, _] = enu_axes(clat, clon);
    let r = site.earth_radius_m;
    let enu: Vec<(f64, f64)> = points
        .iter()
        .map(|&(x, y)| {
            let (lat, lon) = frame.latitude_longitude(x, y);
            let p = unit_vector(lat, lon);
            (r * dot(p, e), r * dot(p, nn))
        })
        .collect();
    Some(dispersion_of_offsets(
        clat.to_degrees(),
        clon.to_degrees(),
        &enu,
    ))
}

/// The dispersion of geodetic landing points (latitude, longitude, deg; at height 0) on
/// `ellipsoid` (module header): the centre the point whose mean local (east, north) offset is
/// zero, the offsets through ECEF; `None` with fewer than three points.
pub fn ellipsoid_dispersion(
    ellipsoid: &Ellipsoid,
    points_deg: &[(f64, f64)],
) -> Option<LandingDispersion> {
    if points_deg.len() < 3 {
        return None;
    }
    let ecef: Vec<Vec3> = points_deg
        .iter()
        .map(|&(lat, lon)| ellipsoid.to_ecef(Geodetic::from_deg(lat, lon, 0.0)))
        .collect();
    // the mean position, summed about the first point (metres, not 6e6 m, in the sum)
    let n = ecef.len() as f64;
    let r0 = ecef[0];
    let mut d = [0.0; 3];
    for r in &ecef {
        for k in 0..3 {
            d[k] += r[k] - r0[k];
        }
    }
    let mean = [r0[0] + d[0] / n, r0[1] + d[1] / n, r0[2] + d[2] / n];
    let mut centre = Geodetic {
        height_m: 0.0,
        ..ellipsoid.to_geodetic(mean)
    };
    let offsets = |c: Geodetic| -> Vec<(f64, f64)> {
        ecef.iter()
            .map(|&r| {
                let [e, nn, _] = local_enu(ellipsoid, c, r);
                (e, nn)
            })
            .collect()
    };
    // the foot of the normal through the mean has zero mean (E, N) but for rounding: one pass
    // moves the centre by what is left
    let first = offsets(centre);
    let me = first.iter().map(|p| p.0).sum::<f64>() / n;
    let mn = first.iter().map(|p| p.1).sum::<f64>() / n;
    centre = tangent_point_on_ellipsoid(ellipsoid, centre, me, mn);
    let enu = offsets(centre);
    Some(dispersion_of_offsets(
        centre.latitude_rad.to_degrees(),
        crate::state::wrapped_deg(centre.longitude_rad),
        &enu,
    ))
}

/// The point of `ellipsoid` (height 0) whose local (east, north) offset about `centre` is
/// (`east_m`, `north_m`): r_c + E ê + N n̂ moved along the centre's normal û onto the
/// ellipsoid (x² + y²)/a² + z²/b² = 1, the root t of A t² + B t + C = 0 nearest 0 taken in the
/// cancellation-free form t = −2C/(B + √(B² − 4AC)); then its geodetic latitude and longitude.
pub fn tangent_point_on_ellipsoid(
    ellipsoid: &Ellipsoid,
    centre: Geodetic,
    east_m: f64,
    north_m: f64,
) -> Geodetic {
    let c = ellipsoid.to_ecef(Geodetic {
        height_m: 0.0,
        ..centre
    });
    let [e, n, u] = enu_axes(centre.latitude_rad, centre.longitude_rad);
    let p: Vec3 = std::array::from_fn(|k| c[k] + east_m * e[k] + north_m * n[k]);
    let (a2, b2) = (ellipsoid.a_m.powi(2), ellipsoid.b_m().powi(2));
    let qa = (u[0] * u[0] + u[1] * u[1]) / a2 + u[2] * u[2] / b2;
    let qb = 2.0 * ((p[0] * u[0] + p[1] * u[1]) / a2 + p[2] * u[2] / b2);
    let qc = (p[0] * p[0] + p[1] * p[1]) / a2 + p[2] * p[2] / b2 - 1.0;
    let t = -2.0 * qc / (qb + (qb * qb - 4.0 * qa * qc).max(0.0).sqrt());
    let q: Vec3 = std::array::from_fn(|k| p[k] + t * u[k]);
    Geodetic {
        height_m: 0.0,
        ..ellipsoid.to_geodetic(q)
    }
}

/// The centre, covariance and k σ ellipses of the (east, north) offsets `enu` (m) of at
/// least two points about the centre at (`centre_latitude_deg`, `centre_longitude_deg`).
fn dispersion_of_offsets(
    centre_latitude_deg: f64,
    centre_longitude_deg: f64,
    enu: &[(f64, f64)],
) -> LandingDispersion {
    let n = enu.len() as f64;
    let me = enu.iter().map(|p| p.0).sum::<f64>() / n;
    let mn = enu.iter().map(|p| p.1).sum::<f64>() / n;
    let (mut see, mut sen, mut snn) = (0.0, 0.0, 0.0);
    for (pe, pn) in enu {
        see += (pe - me) * (pe - me);
        sen += (pe - me) * (pn - mn);
        snn += (pn - mn) * (pn - mn);
    }
    let d = n - 1.0;
    let (see, sen, snn) = (see / d, sen / d, snn / d);
    let mid = 0.5 * (see + snn);
    let rad = (0.5 * (see - snn)).hypot(sen);
    let (l1, l2) = (mid + rad, (mid - rad).max(0.0));
    let theta = 0.5 * (2.0 * sen).atan2(see - snn);
    let azimuth = crate::state::wrapped_deg(std::f64::consts::FRAC_PI_2 - theta);
    let ellipses = SIGMAS
        .iter()
        .map(|&k| LandingEllipse {
            sigma: k,
            probability: 1.0 - (-0.5 * k * k).exp(),
            semi_major_m: k * l1.sqrt(),
            semi_minor_m: k * l2.sqrt(),
            major_axis_azimuth_deg: azimuth,
        })
        .collect();
    LandingDispersion {
        count: enu.len(),
        centre_latitude_deg,
        centre_longitude_deg,
        ellipses,
        covariance_m2: [see, sen, snn],
    }
}

impl LandingDispersion {
    /// The (east, north) offsets (m) about the centre of the outline of `ellipse` (one of
    /// [`LandingDispersion::ellipses`]): `vertices` (at least 3) points counter-clockwise
    /// seen from above, k(√λ₁ cos t â + √λ₂ sin t b̂), b̂ a quarter turn counter-clockwise from
    /// the major axis â; not closed.
    pub fn ring_offsets(ellipse: &LandingEllipse, vertices: usize) -> Vec<(f64, f64)> {
        // the major axis's unit vector (east, north) and the minor's, a quarter turn
        // counter-clockwise from it
        let (s, co) = ellipse.major_axis_azimuth_deg.to_radians().sin_cos();
        let major = (s, co);
        let minor = (-co, s);
        let count = vertices.max(3);
        (0..count)
            .map(|j| {
                let t = std::f64::consts::TAU * j as f64 / count as f64;
                let (a, b) = (
                    ellipse.semi_major_m * t.cos(),
                    ellipse.semi_minor_m * t.sin(),
                );
                (a * major.0 + b * minor.0, a * major.1 + b * minor.1)
            })
            .collect()
    }

    /// The outline of `ellipse` (one of [`LandingDispersion::ellipses`]) on the Earth of
    /// `site` (the sphere of its radius, or WGS84): `vertices` points (latitude, longitude,
    /// deg) counter-clockwise seen from above, then the first again (module header).
    pub fn ring(
        &self,
        ellipse: &LandingEllipse,
        site: &SiteInfo,
        vertices: usize,
    ) -> Vec<(f64, f64)> {
        let offsets = Self::ring_offsets(ellipse, vertices);
        let (clat, clon) = (
            self.centre_latitude_deg.to_radians(),
            self.centre_longitude_deg.to_radians(),
        );
        let mut ring: Vec<(f64, f64)> = match site.earth {
            LandingEarth::Spherical => {
                let radius_m = site.earth_radius_m;
                let c = unit_vector(clat, clon);
                let [e, n, _] = enu_axes(clat, clon);
                offsets
                    .iter()
                    .map(|&(oe, on)| {
                        let (pe, pn) = (oe / radius_m, on / radius_m);
                        // back from the tangent plane: the inverse orthographic projection
                        let up = (1.0 - pe * pe - pn * pn).max(0.0).sqrt();
                        let p = [
                            up * c[0] + pe * e[0] + pn * n[0],
                            up * c[1] + pe * e[1] + pn * n[1],
                            up * c[2] + pe * e[2] + pn * n[2],
                        ];
                        let (lat, lon) = latitude_longitude(p);
                        (lat.to_degrees(), lon.to_degrees())
                    })
                    .collect()
            }
            LandingEarth::Wgs84 => {
                let centre = Geodetic {
                    latitude_rad: clat,
                    longitude_rad: clon,
                    height_m: 0.0,
                };
                offsets
                    .iter()
                    .map(|&(oe, on)| {
                        let g = tangent_point_on_ellipsoid(&WGS84, centre, oe, on);
                        (
                            g.latitude_rad.to_degrees(),
                            crate::state::wrapped_deg(g.longitude_rad),
                        )
                    })
                    .collect()
            }
        };
        ring.push(ring[0]);
        ring
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table of landing points (downrange, crossrange), m, on a correlated grid.
    fn table(points: &[(f64, f64)]) -> ResultTable {
        let mut csv = String::from(
            "index,mission.downrange_splashdown_m,mission.crossrange_splashdown_m,status,error\n",
        );
        for (i, (x, y)) in points.iter().enumerate() {
            csv.push_str(&format!("{i},{x},{y},ok,\n"));
        }
        csv.push_str("99999,,,sim_error,failed\n");
        ResultTable::from_csv(&csv, 0).unwrap()
    }

    fn site(heading_deg: f64) -> SiteInfo {
        SiteInfo {
            latitude_deg: -2.339444,
            longitude_deg: -44.4175,
            heading_deg,
            earth_radius_m: 6_371_000.0,
            earth: LandingEarth::Spherical,
        }
    }

    /// Deterministic scattered points: 4 km σ downrange, 1.5 km crossrange, correlated.
    fn scatter() -> Vec<(f64, f64)> {
        (0..400)
            .map(|i| {
                let (u, v) = (
                    (f64::from(i) * 0.618_034).fract() - 0.5,
                    (f64::from(i) * 0.414_214).fract() - 0.5,
                );
                (100e3 + 13_856.0 * u, 5_196.0 * v + 2_000.0 * u)
            })
            .collect()
    }

    #[test]
    fn the_ellipse_is_the_ground_covariance_turned_by_the_heading() {
        let pts = scatter();
        for heading in [0.0, 45.0, 90.0, -120.0] {
            let l = landing_dispersion(&site(heading), &table(&pts)).unwrap();
            assert_eq!(l.count, pts.len());
            // the same covariance from the ground coordinates directly: downrange along the
            // heading ψ, crossrange to its left, (E, N) = x (sin ψ, cos ψ) + y (−cos ψ, sin ψ)
            let (s, c) = f64::to_radians(heading).sin_cos();
            let n = pts.len() as f64;
            let en: Vec<(f64, f64)> = pts
                .iter()
                .map(|(x, y)| (x * s - y * c, x * c + y * s))
                .collect();
            let me = en.iter().map(|p| p.0).sum::<f64>() / n;
            let mn = en.iter().map(|p| p.1).sum::<f64>() / n;
            let cov = |f: &dyn Fn(&(f64, f64)) -> f64| en.iter().map(f).sum::<f64>() / (n - 1.0);
            let want = [
                cov(&|p| (p.0 - me) * (p.0 - me)),
                cov(&|p| (p.0 - me) * (p.1 - mn)),
                cov(&|p| (p.1 - mn) * (p.1 - mn)),
            ];
            // the plane and the sphere 100 km out agree to (d/R)² and the meridians'
            // convergence over the spread, a few 1e-3 of σ² here
            let scale = want[0].max(want[2]);
            for (got, w) in l.covariance_m2.iter().zip(want) {
                assert!(
                    (got - w).abs() < 5e-3 * scale,
                    "ψ {heading}: {:?} vs {want:?}",
                    l.covariance_m2
                );
            }
            // the semi-axes are k √λ of that covariance, the probabilities 1 − exp(−k²/2)
            let tr = 0.5 * (want[0] + want[2]);
            let rad = (0.5 * (want[0] - want[2])).hypot(want[1]);
            for e in &l.ellipses {
                assert!((e.semi_major_m / (e.sigma * (tr + rad).sqrt()) - 1.0).abs() < 5e-3);
                assert!((e.semi_minor_m / (e.sigma * (tr - rad).sqrt()) - 1.0).abs() < 5e-3);
                assert!(e.major_axis_azimuth_deg > -180.0 && e.major_axis_azimuth_deg <= 180.0);
            }
            assert!((l.ellipses[1].probability - 0.864_664_716_763_387_3).abs() < 1e-15);
        }
        // heading north, the dispersion's long axis is the downrange one, tipped by the
        // correlation with crossrange (crossrange grows to the west, against east)
        let l = landing_dispersion(&site(0.0), &table(&pts)).unwrap();
        let az = l.ellipses[0].major_axis_azimuth_deg;
        assert!(!(10.0..=170.0).contains(&az), "{az}");
    }

    #[test]
    fn every_ring_vertex_lies_on_its_ellipse_counter_clockwise() {
        let pts = scatter();
        let s = site(45.0);
        let l = landing_dispersion(&s, &table(&pts)).unwrap();
        let [see, sen, snn] = l.covariance_m2;
        let det = see * snn - sen * sen;
        let (clat, clon) = (
            l.centre_latitude_deg.to_radians(),
            l.centre_longitude_deg.to_radians(),
        );
        let [e, n, _] = enu_axes(clat, clon);
        for el in &l.ellipses {
            let ring = l.ring(el, &s, RING_VERTICES);
            assert_eq!(ring.len(), RING_VERTICES + 1);
            assert_eq!(ring[0], ring[RING_VERTICES], "closed");
            let mut area2 = 0.0;
            let enu: Vec<(f64, f64)> = ring
                .iter()
                .map(|(lat, lon)| {
                    let p = unit_vector(lat.to_radians(), lon.to_radians());
                    (s.earth_radius_m * dot(p, e), s.earth_radius_m * dot(p, n))
                })
                .collect();
            for w in enu.windows(2) {
                let (x, y) = w[0];
                // the Mahalanobis distance xᵀ Σ⁻¹ x of the vertex is k²
                let m = (snn * x * x - 2.0 * sen * x * y + see * y * y) / det;
                assert!((m.sqrt() - el.sigma).abs() < 1e-9, "{m}");
                area2 += w[0].0 * w[1].1 - w[1].0 * w[0].1;
            }
            // positive signed area (east → north): counter-clockwise; π a b
            let area = 0.5 * area2;
            let exact = std::f64::consts::PI * el.semi_major_m * el.semi_minor_m;
            assert!(
                area > 0.0 && (area / exact - 1.0).abs() < 2e-3,
                "{area} vs {exact}"
            );
        }
    }

    #[test]
    fn too_few_landings_have_no_ellipse() {
        assert!(landing_dispersion(&site(0.0), &table(&[(1.0, 2.0), (3.0, 4.0)])).is_none());
        assert!(landing_dispersion(&site(0.0), &table(&[])).is_none());
    }

    /// A table with both the ground and the geodetic landing columns.
    fn geodetic_table(rows: &[(f64, f64, f64, f64)]) -> ResultTable {
        let mut csv = format!(
            "index,{},{},{},{},status,error\n",
            LANDING_COLUMNS[0],
            LANDING_COLUMNS[1],
            GEODETIC_LANDING_COLUMNS[0],
            GEODETIC_LANDING_COLUMNS[1]
        );
        let cell = |v: f64| {
            if v.is_finite() {
                v.to_string()
            } else {
                String::new()
            }
        };
        for (i, (x, y, lat, lon)) in rows.iter().enumerate() {
            let [x, y, lat, lon] = [*x, *y, *lat, *lon].map(cell);
            csv.push_str(&format!("{i},{x},{y},{lat},{lon},ok,\n"));
        }
        ResultTable::from_csv(&csv, 0).unwrap()
    }

    /// The site at 60° N, 10° E heading 30°, over WGS84.
    fn north_site() -> SiteInfo {
        SiteInfo {
            latitude_deg: 60.0,
            longitude_deg: 10.0,
            heading_deg: 30.0,
            earth_radius_m: 6_371_000.0,
            earth: LandingEarth::Wgs84,
        }
    }

    /// Landing points placed by Vincenty's direct problem at the known (east, north) offsets
    /// of [`scatter`] (made centred, 4 km σ along 30°, 1.5 km across) about the site of
    /// [`north_site`], with the ground coordinates a run over the rotating Earth would record
    /// for them (R λ, R φ of the position's angles in the mission frame). Returns the table
    /// and the offsets.
    fn vincenty_points() -> (ResultTable, Vec<(f64, f64)>) {
        let s = north_site();
        let earth = RotatingEarth::wgs84(&s.site());
        let (sh, ch) = f64::to_radians(s.heading_deg).sin_cos();
        let pts = scatter();
        let n = pts.len() as f64;
        let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
        let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
        let offsets: Vec<(f64, f64)> = pts
            .iter()
            // centred, so that the centre is the site and its axes those of the offsets
            .map(|(x, y)| (x - mx, y - my))
            // downrange along the heading, crossrange to its left: (E, N)
            .map(|(x, y)| (x * sh - y * ch, x * ch + y * sh))
            .collect();
        let rows: Vec<(f64, f64, f64, f64)> = offsets
            .iter()
            .map(|&(e, n)| {
                let g = WGS84.direct(
                    s.latitude_deg.to_radians(),
                    s.longitude_deg.to_radians(),
                    e.atan2(n),
                    e.hypot(n),
                );
                let r = earth.from_ecef(WGS84.to_ecef(Geodetic {
                    latitude_rad: g.latitude_rad,
                    longitude_rad: g.longitude_rad,
                    height_m: 0.0,
                }));
                let radius = s.earth_radius_m;
                (
                    radius * r[1].atan2(r[0]),
                    radius * r[2].atan2(r[0].hypot(r[1])),
                    g.latitude_rad.to_degrees(),
                    g.longitude_rad.to_degrees(),
                )
            })
            .collect();
        (geodetic_table(&rows), offsets)
    }

    /// [σ_EE, σ_EN, σ_NN] (n − 1) of offsets.
    fn covariance(en: &[(f64, f64)]) -> [f64; 3] {
        let n = en.len() as f64;
        let me = en.iter().map(|p| p.0).sum::<f64>() / n;
        let mn = en.iter().map(|p| p.1).sum::<f64>() / n;
        let cov = |f: &dyn Fn(&(f64, f64)) -> f64| en.iter().map(f).sum::<f64>() / (n - 1.0);
        [
            cov(&|p| (p.0 - me) * (p.0 - me)),
            cov(&|p| (p.0 - me) * (p.1 - mn)),
            cov(&|p| (p.1 - mn) * (p.1 - mn)),
        ]
    }

    /// The largest error of a covariance relative to the larger variance.
    fn relative_error(got: [f64; 3], want: [f64; 3]) -> f64 {
        let scale = want[0].max(want[2]);
        got.iter()
            .zip(want)
            .map(|(g, w)| (g - w).abs() / scale)
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_points_are_the_runs_own_geodetic_columns() {
        let (t, _) = vincenty_points();
        let lat = t.ok_column(GEODETIC_LANDING_COLUMNS[0]).unwrap();
        let lon = t.ok_column(GEODETIC_LANDING_COLUMNS[1]).unwrap();
        for s in [
            north_site(),
            SiteInfo {
                earth: LandingEarth::Spherical,
                ..north_site()
            },
        ] {
            let p = landing_points(&s, &t);
            assert_eq!(p.len(), lat.len());
            for (k, p) in p.iter().enumerate() {
                assert_eq!(p.index, k as u64);
                assert_eq!(p.latitude_deg.to_bits(), lat[k].to_bits());
                assert_eq!(p.longitude_deg.to_bits(), lon[k].to_bits());
            }
        }
    }

    #[test]
    fn without_the_geodetic_columns_the_ground_coordinates_map_as_the_runs_do() {
        let x = [95e3, 100e3, 104e3];
        let y = [-2e3, 0.0, 3e3];
        let pts: Vec<(f64, f64)> = x.iter().copied().zip(y).collect();
        let t = table(&pts);
        // over the ellipsoid: the rotating Earth's position at height 0, as mission::geo
        let s = north_site();
        let earth = RotatingEarth::wgs84(&s.site());
        for (p, (x, y)) in landing_points(&s, &t).iter().zip(&pts) {
            let want = crate::mission::geo::geodetic_deg(&earth, *x, *y, 0.0, s.earth_radius_m);
            assert_eq!((p.latitude_deg, p.longitude_deg), want);
        }
        // on the sphere: the sphere's mapping
        let s = site(45.0);
        for (p, (x, y)) in landing_points(&s, &t).iter().zip(&pts) {
            let (lat, lon) = s.frame().latitude_longitude(*x, *y);
            assert_eq!(
                (p.latitude_deg, p.longitude_deg),
                (lat.to_degrees(), lon.to_degrees())
            );
        }
    }

    #[test]
    fn the_ellipsoid_dispersion_recovers_vincenty_placed_offsets_at_60_north() {
        let (t, offsets) = vincenty_points();
        let want = covariance(&offsets);
        // the largest distance from the centre, and the bound (d/a)² on the projection's
        // distortion of the covariance
        let d = offsets.iter().map(|p| p.0.hypot(p.1)).fold(0.0, f64::max);
        let bound = (d / WGS84.a_m).powi(2);
        assert!(d > 7e3 && bound < 2e-6, "{d} m, {bound}");
        let l = landing_dispersion(&north_site(), &t).unwrap();
        assert_eq!(l.count, offsets.len());
        let err = relative_error(l.covariance_m2, want);
        assert!(err < bound, "{:?} vs {want:?}: {err:e}", l.covariance_m2);
        let tr = 0.5 * (want[0] + want[2]);
        let rad = (0.5 * (want[0] - want[2])).hypot(want[1]);
        for e in &l.ellipses {
            assert!((e.semi_major_m / (e.sigma * (tr + rad).sqrt()) - 1.0).abs() < bound);
            assert!((e.semi_minor_m / (e.sigma * (tr - rad).sqrt()) - 1.0).abs() < bound);
        }
        // the major axis along the downrange heading, 30° (tipped by the correlation)
        let az = l.ellipses[0].major_axis_azimuth_deg;
        assert!((az - 30.0).abs() < 10.0, "{az}");
        // the centre: the site (the offsets are centred; 1e-9° is 0.1 mm), and the points'
        // mean local (east, north) offset about it zero
        assert!(
            (l.centre_latitude_deg - 60.0).abs() < 1e-9,
            "{}",
            l.centre_latitude_deg
        );
        assert!(
            (l.centre_longitude_deg - 10.0).abs() < 1e-9,
            "{}",
            l.centre_longitude_deg
        );
        let centre = Geodetic::from_deg(l.centre_latitude_deg, l.centre_longitude_deg, 0.0);
        let n = offsets.len() as f64;
        let (mut me, mut mn) = (0.0, 0.0);
        for p in landing_points(&north_site(), &t) {
            let r = WGS84.to_ecef(Geodetic::from_deg(p.latitude_deg, p.longitude_deg, 0.0));
            let [e, nn, _] = local_enu(&WGS84, centre, r);
            me += e / n;
            mn += nn / n;
        }
        assert!(me.abs() < 1e-6 && mn.abs() < 1e-6, "{me} {mn} m");
        // (measured: 2.6e-7 of the larger variance against the bound 1.5e-6, the centre 2e-11°
        // from the site.) The sphere's mapping of the same runs' ground coordinates (the
        // campaign before it knew the Earth) is off by far more: R = 6371 km against the
        // ellipsoid's radii of curvature at 60° N (M = 6383.5 km, N = 6394.2 km), 2.8e-3 of the
        // larger variance
        let sphere = SiteInfo {
            earth: LandingEarth::Spherical,
            ..north_site()
        };
        let ls = landing_dispersion(&sphere, &t).unwrap();
        let sphere_err = relative_error(ls.covariance_m2, want);
        assert!(sphere_err > 1e3 * bound, "{sphere_err:e} vs {bound:e}");
    }

    /// Mahalanobis distance √(xᵀ Σ⁻¹ x) and the signed area (m²) of a ring's offsets.
    fn check_ring(l: &LandingDispersion, el: &LandingEllipse, enu: &[(f64, f64)], tol: f64) {
        let [see, sen, snn] = l.covariance_m2;
        let det = see * snn - sen * sen;
        let mut area2 = 0.0;
        for w in enu.windows(2) {
            let (x, y) = w[0];
            let m = ((snn * x * x - 2.0 * sen * x * y + see * y * y) / det).sqrt();
            assert!((m / el.sigma - 1.0).abs() < tol, "{m} vs {}", el.sigma);
            area2 += w[0].0 * w[1].1 - w[1].0 * w[0].1;
        }
        let area = 0.5 * area2;
        let exact = std::f64::consts::PI * el.semi_major_m * el.semi_minor_m;
        assert!(
            area > 0.0 && (area / exact - 1.0).abs() < 2e-3,
            "{area} vs {exact}"
        );
    }

    #[test]
    fn every_ellipsoid_ring_vertex_lies_on_its_ellipse() {
        let (t, _) = vincenty_points();
        // and a dispersion twenty times wider (3σ 200 km), where the vertices' own normals
        // would be off by d²/2R² ≈ 5e-4
        let col = |name: &str| t.outputs.iter().position(|c| c == name).unwrap();
        let (i, j) = (
            col(GEODETIC_LANDING_COLUMNS[0]),
            col(GEODETIC_LANDING_COLUMNS[1]),
        );
        let wide: Vec<(f64, f64, f64, f64)> = t
            .rows
            .iter()
            .map(|r| {
                let (lat, lon) = (r.outputs[i], r.outputs[j]);
                (
                    f64::NAN,
                    f64::NAN,
                    60.0 + 20.0 * (lat - 60.0),
                    10.0 + 20.0 * (lon - 10.0),
                )
            })
            .collect();
        let s = north_site();
        for t in [t, geodetic_table(&wide)] {
            let l = landing_dispersion(&s, &t).unwrap();
            let centre = Geodetic::from_deg(l.centre_latitude_deg, l.centre_longitude_deg, 0.0);
            for el in &l.ellipses {
                let ring = l.ring(el, &s, RING_VERTICES);
                assert_eq!(ring.len(), RING_VERTICES + 1);
                assert_eq!(ring[0], ring[RING_VERTICES], "closed");
                let enu: Vec<(f64, f64)> = ring
                    .iter()
                    .map(|&(lat, lon)| {
                        let r = WGS84.to_ecef(Geodetic::from_deg(lat, lon, 0.0));
                        let [e, n, _] = local_enu(&WGS84, centre, r);
                        (e, n)
                    })
                    .collect();
                check_ring(&l, el, &enu, 1e-6);
            }
        }
    }

    #[test]
    fn a_site_recorded_without_an_earth_reads_as_the_sphere() {
        // a stats.json / partial file's site before the field existed
        let old = r#"{"latitude_deg":-2.339444,"longitude_deg":-44.4175,"heading_deg":45.0,
                      "earth_radius_m":6371000.0}"#;
        let s: SiteInfo = serde_json::from_str(old).unwrap();
        assert_eq!(s, site(45.0));
        assert_eq!(s.earth, LandingEarth::Spherical);
        // the sphere's record is written as before (so the identities of old and new shards
        // on the sphere are equal); WGS84's says so and reads back
        let json = serde_json::to_string(&s).unwrap();
        assert!(!json.contains("earth\""), "{json}");
        let w = north_site();
        let json = serde_json::to_string(&w).unwrap();
        assert!(json.contains(r#""earth":"wgs84""#), "{json}");
        assert_eq!(serde_json::from_str::<SiteInfo>(&json).unwrap(), w);
        assert!(serde_json::from_str::<SiteInfo>(&json.replace("wgs84", "oblate")).is_err());
    }
}
