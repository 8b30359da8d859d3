//! The environment a phase flies in: atmosphere, gravity, Earth shape and wind; and the
//! rotating WGS84 Earth ([`RotatingEarth`]).

use crate::atmosphere::AtmosphereModel;
use crate::geodesy::sphere::Site;
use crate::geodesy::{self, Ellipsoid, Geodetic, Vec3, WGS84};
use crate::gravity::{EARTH_RADIUS_M, EarthShape, Gravity, WGS84_J2};
use crate::wind::Wind;

/// Atmosphere, gravity, Earth shape and wind.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The atmosphere model.
    pub atmosphere: AtmosphereModel,
    /// The gravity model (of the planar phases; the rigid body over a [`RotatingEarth`]
    /// flies its J2 field).
    pub gravity: Gravity,
    /// Spherical or flat Earth kinematics (of the planar phases).
    pub shape: EarthShape,
    /// Radius of the Earth for the kinematics (spherical shape; under a [`RotatingEarth`]
    /// the scale of downrange and crossrange), m.
    pub earth_radius_m: f64,
    /// Wind (used by the descent; none elsewhere).
    pub wind: Wind,
    /// The rotating WGS84 Earth the rigid body flies over (`environment.earth =
    /// "wgs84_rotating"`), or none (the sphere or the flat Earth of `shape`).
    pub rotating: Option<RotatingEarth>,
}

impl Default for Environment {
    fn default() -> Self {
        Self {
            atmosphere: AtmosphereModel::Us1976(crate::atmosphere::Us1976),
            gravity: Gravity::default(),
            shape: EarthShape::Spherical,
            earth_radius_m: EARTH_RADIUS_M,
            wind: Wind::None,
            rotating: None,
        }
    }
}

/// The rotating oblate Earth in the mission's Earth-fixed frame M.
///
/// M is the Earth-fixed (ECEF) frame turned so that its X axis points from the Earth's
/// centre through the site (the start point, downrange 0 and crossrange 0, on the ellipsoid),
/// Y along the site's heading (the horizontal direction of the heading projected
/// perpendicular to X) and Z = X × Y: the spherical model's inertial frame, now fixed to the
/// Earth. The pole k̂ and the Earth's rate Ω = ω_E k̂ are constant vectors in M. Downrange and
/// crossrange are R λ and R φ of the position's spherical angles in M (λ = atan2(Y, X),
/// φ = atan2(Z, √(X² + Y²))), R the environment's Earth radius: distances along the heading
/// from the site and across it, as on the sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotatingEarth {
    /// The ellipsoid.
    pub ellipsoid: Ellipsoid,
    /// Gravitational parameter GM, m³/s².
    pub gm_m3_s2: f64,
    /// Second zonal harmonic J2 (0 turns it off).
    pub j2: f64,
    /// The Earth's rate ω_E, rad/s (0 stops it).
    pub omega_rad_s: f64,
    /// The pole's unit vector k̂ in M.
    pub pole: Vec3,
    /// Ω = ω_E k̂ in M, rad/s.
    pub omega: Vec3,
    /// The rotation ECEF → M: its rows are M's axes in ECEF.
    pub ecef_to_mission: [Vec3; 3],
}

impl RotatingEarth {
    /// WGS84 (a, f, GM, ω_E of NIMA TR8350.2) with the normal field's J2, the frame M of the
    /// `site` (latitude, longitude, heading).
    pub fn wgs84(site: &Site) -> Self {
        Self::new(
            WGS84,
            geodesy::WGS84_GM_M3_S2,
            WGS84_J2,
            geodesy::WGS84_OMEGA_RAD_S,
            site,
        )
    }

    /// An Earth of the given ellipsoid, GM (m³/s²), J2 and rate (rad/s), M attached to `site`.
    pub fn new(
        ellipsoid: Ellipsoid,
        gm_m3_s2: f64,
        j2: f64,
        omega_rad_s: f64,
        site: &Site,
    ) -> Self {
        let p0 = ellipsoid.to_ecef(Geodetic {
            latitude_rad: site.latitude_rad,
            longitude_rad: site.longitude_rad,
            height_m: 0.0,
        });
        let x = unit(p0);
        let [e, n, _] = geodesy::enu_axes(site.latitude_rad, site.longitude_rad);
        let (sh, ch) = site.heading_rad.sin_cos();
        let t = [
            sh * e[0] + ch * n[0],
            sh * e[1] + ch * n[1],
            sh * e[2] + ch * n[2],
        ];
        let tx = geodesy::dot(t, x);
        let y = unit([t[0] - tx * x[0], t[1] - tx * x[1], t[2] - tx * x[2]]);
        let z = [
            x[1] * y[2] - x[2] * y[1],
            x[2] * y[0] - x[0] * y[2],
            x[0] * y[1] - x[1] * y[0],
        ];
        let pole = [x[2], y[2], z[2]];
        Self {
            ellipsoid,
            gm_m3_s2,
            j2,
            omega_rad_s,
            pole,
            omega: [
                omega_rad_s * pole[0],
                omega_rad_s * pole[1],
                omega_rad_s * pole[2],
            ],
            ecef_to_mission: [x, y, z],
        }
    }

    /// ECEF coordinates of a position in M.
    pub fn to_ecef(&self, r: Vec3) -> Vec3 {
        let [x, y, z] = self.ecef_to_mission;
        [
            x[0] * r[0] + y[0] * r[1] + z[0] * r[2],
            x[1] * r[0] + y[1] * r[1] + z[1] * r[2],
            x[2] * r[0] + y[2] * r[1] + z[2] * r[2],
        ]
    }

    /// M coordinates of an ECEF position.
    pub fn from_ecef(&self, r: Vec3) -> Vec3 {
        let [x, y, z] = self.ecef_to_mission;
        [geodesy::dot(x, r), geodesy::dot(y, r), geodesy::dot(z, r)]
    }

    /// The geodetic latitude's sine and cosine, the height above the ellipsoid (m) and the
    /// unit vector from the polar axis towards `r` (M axes) of a position in M
    /// ([`Ellipsoid::latitude_height`]). The ellipsoid's normal there is
    /// cos φ ρ̂ + sin φ k̂.
    #[inline]
    pub fn latitude_height(&self, r: Vec3) -> (f64, f64, f64, Vec3) {
        let k = self.pole;
        let z = r[0] * k[0] + r[1] * k[1] + r[2] * k[2];
        let rho = [r[0] - z * k[0], r[1] - z * k[1], r[2] - z * k[2]];
        let w = (rho[0] * rho[0] + rho[1] * rho[1] + rho[2] * rho[2]).sqrt();
        let rho_hat = if w > 0.0 {
            [rho[0] / w, rho[1] / w, rho[2] / w]
        } else {
            // on the axis: any direction perpendicular to the pole
            unit([k[1] - k[2], k[2] - k[0], k[0] - k[1]])
        };
        let (sp, cp, h) = self.ellipsoid.latitude_height(w, z);
        (sp, cp, h, rho_hat)
    }

    /// The geodetic position of a position in M ([`Ellipsoid::latitude_height`] on its ECEF
    /// coordinates; the longitude atan2(Y, X), 0 on the axis).
    pub fn geodetic(&self, r: Vec3) -> Geodetic {
        let e = self.to_ecef(r);
        let w = (e[0] * e[0] + e[1] * e[1]).sqrt();
        let (sp, cp, height_m) = self.ellipsoid.latitude_height(w, e[2]);
        Geodetic {
            latitude_rad: sp.atan2(cp),
            longitude_rad: if w > 0.0 { e[1].atan2(e[0]) } else { 0.0 },
            height_m,
        }
    }

    /// The position in M at `downrange_m` and `crossrange_m` (R λ and R φ, `radius_m` = R)
    /// and height `height_m` above the ellipsoid: on the ray of those angles, at the distance
    /// from the centre whose height is `height_m` (Newton on the height from the ellipsoid's
    /// radius on the ray plus the height; the height's derivative along the ray is the cosine
    /// of the angle between the ray and the normal, > 0.99999, so three passes reach
    /// rounding).
    pub fn position_m(
        &self,
        downrange_m: f64,
        crossrange_m: f64,
        height_m: f64,
        radius_m: f64,
    ) -> Vec3 {
        let (sl, cl) = (downrange_m / radius_m).sin_cos();
        let (sp, cp) = (crossrange_m / radius_m).sin_cos();
        let u = [cp * cl, cp * sl, sp];
        // the ellipsoid's radius on the ray (geocentric latitude ψ, sin ψ = u · k̂) plus the
        // height: off by h (1 − cos δ), δ ≤ 0.2° the normal's tilt from the ray
        let (a, b) = (self.ellipsoid.a_m, self.ellipsoid.b_m());
        let s_psi = u[0] * self.pole[0] + u[1] * self.pole[1] + u[2] * self.pole[2];
        let c2 = 1.0 - s_psi * s_psi;
        let mut s = a * b / (b * b * c2 + a * a * s_psi * s_psi).sqrt() + height_m;
        for _ in 0..3 {
            let (_, _, h, _) = self.latitude_height([s * u[0], s * u[1], s * u[2]]);
            s += height_m - h;
        }
        [s * u[0], s * u[1], s * u[2]]
    }
}

fn unit(v: Vec3) -> Vec3 {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn site(lat_deg: f64, lon_deg: f64, heading_deg: f64) -> Site {
        Site {
            latitude_rad: lat_deg.to_radians(),
            longitude_rad: lon_deg.to_radians(),
            heading_rad: heading_deg.to_radians(),
        }
    }

    #[test]
    fn the_frame_is_orthonormal_and_the_pole_is_the_ecef_z_axis() {
        let e = RotatingEarth::wgs84(&site(-2.3, -44.4, 45.0));
        let [x, y, z] = e.ecef_to_mission;
        for (a, b, want) in [
            (x, x, 1.0),
            (y, y, 1.0),
            (z, z, 1.0),
            (x, y, 0.0),
            (y, z, 0.0),
            (x, z, 0.0),
        ] {
            assert!((geodesy::dot(a, b) - want).abs() < 1e-15);
        }
        let k = e.to_ecef(e.pole);
        assert!(k[0].abs() < 1e-15 && k[1].abs() < 1e-15 && (k[2] - 1.0).abs() < 1e-15);
        // the heading: Y's azimuth at the site, within the geocentric/geodetic tilt (≤ 0.2°)
        let [east, north, _] = geodesy::enu_axes(-2.3f64.to_radians(), -44.4f64.to_radians());
        let az = geodesy::dot(y, east)
            .atan2(geodesy::dot(y, north))
            .to_degrees();
        assert!((az - 45.0).abs() < 0.2, "{az}");
    }

    #[test]
    fn positions_from_ground_coordinates_have_the_asked_height_and_round_trip() {
        let s = site(40.0, 10.0, 120.0);
        let e = RotatingEarth::wgs84(&s);
        for (d, c, h) in [(0.0, 0.0, 0.0), (250e3, -40e3, 120e3), (-1e6, 3e5, 5.0)] {
            let r = e.position_m(d, c, h, EARTH_RADIUS_M);
            let g = e.geodetic(r);
            assert!((g.height_m - h).abs() < 1e-8, "{} vs {h}", g.height_m);
            let full = e.ellipsoid.to_geodetic(e.to_ecef(r));
            assert!((full.height_m - h).abs() < 1e-8, "{} vs {h}", full.height_m);
            assert!((full.latitude_rad - g.latitude_rad).abs() < 1e-14);
            assert!((full.longitude_rad - g.longitude_rad).abs() < 1e-15);
            let (_, _, fast, _) = e.latitude_height(r);
            assert!((fast - g.height_m).abs() < 1e-8);
            let lambda = r[1].atan2(r[0]) * EARTH_RADIUS_M;
            let phi = r[2].atan2(r[0].hypot(r[1])) * EARTH_RADIUS_M;
            assert!((lambda - d).abs() < 1e-8 && (phi - c).abs() < 1e-8);
        }
        // the start point is the site
        let g = e.geodetic(e.position_m(0.0, 0.0, 0.0, EARTH_RADIUS_M));
        assert!((g.latitude_rad - s.latitude_rad).abs() < 1e-14);
        assert!((g.longitude_rad - s.longitude_rad).abs() < 1e-14);
        assert!(g.height_m.abs() < 1e-8);
    }
}
