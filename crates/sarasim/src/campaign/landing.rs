//! The campaign's landing points on the map and their dispersion ellipses at 1, 2 and 3 σ.
//!
//! Each ok run's splashdown (`mission.downrange_splashdown_m`, `mission.crossrange_splashdown_m`)
//! is mapped through the campaign's site onto the sphere ([`crate::geodesy::sphere`]). The
//! centre is the mapped mean of the ground coordinates; each point is projected onto the
//! tangent plane there (east E = R p·ê, north N = R p·n̂: the orthographic projection, whose
//! distortion over a dispersion of d is of order (d/R)², 1e-4 relative at 60 km), and the
//! sample covariance Σ = [[σ_EE, σ_EN], [σ_EN, σ_NN]] (n − 1) of (E, N) gives the k-σ ellipse:
//! semi-axes k √λ with λ₁,₂ = (σ_EE + σ_NN)/2 ± √(((σ_EE − σ_NN)/2)² + σ_EN²), the major axis
//! at θ = ½ atan2(2σ_EN, σ_EE − σ_NN) from east, i.e. at the azimuth 90° − θ from north. For a
//! bivariate normal the k-σ ellipse holds the probability 1 − exp(−k²/2) (Abramowitz & Stegun
//! 26.3.21): 39.3 %, 86.5 %, 98.9 % at k = 1, 2, 3 — not the 68/95/99.7 % of one dimension.
//!
//! An ellipse's outline ([`LandingDispersion::ring`]) is sampled at n points counter-clockwise
//! seen from above (east → north), projected back from the tangent plane onto the sphere, and
//! closed (the first point repeated): the exterior ring GeoJSON (RFC 7946 §3.1.6) wants.

use serde::{Deserialize, Serialize};

use super::results::ResultTable;
use crate::geodesy::sphere::{Site, TrajectoryFrame, latitude_longitude, unit_vector};
use crate::geodesy::{dot, enu_axes};

/// The landing-point columns of a campaign table.
pub const LANDING_COLUMNS: [&str; 2] = [
    "mission.downrange_splashdown_m",
    "mission.crossrange_splashdown_m",
];

/// The multiples of σ of the reported ellipses.
pub const SIGMAS: [f64; 3] = [1.0, 2.0, 3.0];

/// Vertices of an ellipse's outline in the exported maps (before closing it).
pub const RING_VERTICES: usize = 72;

/// Where a campaign's flights start, as recorded in its identity (degrees, so that
/// `stats.json` reads as a user wrote the scenario).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SiteInfo {
    /// Latitude of the start point, deg.
    pub latitude_deg: f64,
    /// Longitude of the start point, deg east.
    pub longitude_deg: f64,
    /// Azimuth of the trajectory plane, clockwise from north, deg.
    pub heading_deg: f64,
    /// Radius of the sphere the ground coordinates are measured on, m.
    pub earth_radius_m: f64,
}

impl SiteInfo {
    /// The record of `site` on the sphere of radius `earth_radius_m`.
    pub fn new(site: &Site, earth_radius_m: f64) -> Self {
        Self {
            latitude_deg: site.latitude_rad.to_degrees(),
            longitude_deg: site.longitude_rad.to_degrees(),
            heading_deg: site.heading_rad.to_degrees(),
            earth_radius_m,
        }
    }

    /// The trajectory frame of the site.
    pub fn frame(&self) -> TrajectoryFrame {
        let site = Site {
            latitude_rad: self.latitude_deg.to_radians(),
            longitude_rad: self.longitude_deg.to_radians(),
            heading_rad: self.heading_deg.to_radians(),
        };
        TrajectoryFrame::new(&site, self.earth_radius_m)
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

/// The landing points of the ok runs of `table` with a finite splashdown, mapped through
/// `site`, in run order.
pub fn landing_points(site: &SiteInfo, table: &ResultTable) -> Vec<LandingPoint> {
    let frame = site.frame();
    ground_points(table)
        .into_iter()
        .map(|(index, x, y)| {
            let (lat, lon) = frame.latitude_longitude(x, y);
            LandingPoint {
                index,
                latitude_deg: lat.to_degrees(),
                longitude_deg: lon.to_degrees(),
            }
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

/// The dispersion of the landing points of `table` for flights from `site`; `None` with fewer
/// than three points.
pub fn landing_dispersion(site: &SiteInfo, table: &ResultTable) -> Option<LandingDispersion> {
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
    let me = enu.iter().map(|p| p.0).sum::<f64>() / n;
    let mn = enu.iter().map(|p| p.1).sum::<f64>() / n;
    let (mut see, mut sen, mut snn) = (0.0, 0.0, 0.0);
    for (pe, pn) in &enu {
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
    Some(LandingDispersion {
        count: points.len(),
        centre_latitude_deg: clat.to_degrees(),
        centre_longitude_deg: clon.to_degrees(),
        ellipses,
        covariance_m2: [see, sen, snn],
    })
}

impl LandingDispersion {
    /// The outline of `ellipse` (one of [`LandingDispersion::ellipses`]) on a sphere of radius
    /// `radius_m`: `vertices` points (latitude, longitude, deg) counter-clockwise seen from
    /// above, then the first again (module header).
    pub fn ring(
        &self,
        ellipse: &LandingEllipse,
        radius_m: f64,
        vertices: usize,
    ) -> Vec<(f64, f64)> {
        let (clat, clon) = (
            self.centre_latitude_deg.to_radians(),
            self.centre_longitude_deg.to_radians(),
        );
        let c = unit_vector(clat, clon);
        let [e, n, _] = enu_axes(clat, clon);
        // the major axis's unit vector (east, north) and the minor's, a quarter turn
        // counter-clockwise from it
        let (s, co) = ellipse.major_axis_azimuth_deg.to_radians().sin_cos();
        let major = (s, co);
        let minor = (-co, s);
        let mut ring: Vec<(f64, f64)> = (0..vertices.max(3))
            .map(|j| {
                let t = std::f64::consts::TAU * j as f64 / vertices.max(3) as f64;
                let (a, b) = (
                    ellipse.semi_major_m * t.cos(),
                    ellipse.semi_minor_m * t.sin(),
                );
                let pe = (a * major.0 + b * minor.0) / radius_m;
                let pn = (a * major.1 + b * minor.1) / radius_m;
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
            .collect();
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
            let ring = l.ring(el, s.earth_radius_m, RING_VERTICES);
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
}
