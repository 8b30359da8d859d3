//! The direct geodesic problem on the ellipsoid by Vincenty's (1975) series: from a point at
//! latitude φ₁ with the azimuth α₁ (clockwise from north), the point a distance s along the
//! geodesic and the azimuth there.
//!
//! On the reduced latitude U (tan U = (1 − f) tan φ), with u² = cos²α (a² − b²)/b²
//! (sin α = cos U₁ sin α₁ the azimuth at the equator):
//! - A = 1 + u²/16384 (4096 + u² (−768 + u² (320 − 175 u²))),
//!   B = u²/1024 (256 + u² (−128 + u² (74 − 47 u²)));
//! - σ₁ = atan2(tan U₁, cos α₁); σ from σ = s/(b A) + Δσ, iterated, with 2σ_m = 2σ₁ + σ and
//!   Δσ = B sin σ (cos 2σ_m + B/4 [cos σ (2 cos² 2σ_m − 1)
//!   − B/6 cos 2σ_m (4 sin²σ − 3)(4 cos² 2σ_m − 3)]);
//! - φ₂ = atan2(sin U₁ cos σ + cos U₁ sin σ cos α₁, (1 − f) √(sin²α + t²)),
//!   t = sin U₁ sin σ − cos U₁ cos σ cos α₁;
//! - λ = atan2(sin σ sin α₁, cos U₁ cos σ − sin U₁ sin σ cos α₁),
//!   C = f/16 cos²α (4 + f (4 − 3 cos²α)),
//!   L = λ − (1 − C) f sin α (σ + C sin σ (cos 2σ_m + C cos σ (2 cos² 2σ_m − 1))),
//!   λ₂ = λ₁ + L; α₂ = atan2(sin α, −t).
//!
//! The series are truncated at u⁸: a few tenths of a millimetre over 10 000 km on WGS84
//! (Vincenty 1975; tested against Karney's (2013) exact solution, `tests`). The direct problem
//! always converges (it is the inverse one that can fail near antipodes).
//!
//! T. Vincenty, "Direct and inverse solutions of geodesics on the ellipsoid with application
//! of nested equations", Survey Review 23 (176), 88-93, 1975.

use super::Ellipsoid;

/// The end of a geodesic: latitude, longitude (rad; the longitude in (−π, π]) and the forward
/// azimuth there (rad, clockwise from north).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeodesicEnd {
    /// Latitude φ₂, rad.
    pub latitude_rad: f64,
    /// Longitude λ₂, rad, in (−π, π].
    pub longitude_rad: f64,
    /// Forward azimuth α₂ at the end, rad, clockwise from north.
    pub azimuth_rad: f64,
}

impl Ellipsoid {
    /// The direct geodesic problem (module doc): from (`latitude_rad`, `longitude_rad`) at
    /// `azimuth_rad` along `distance_m`.
    pub fn direct(
        &self,
        latitude_rad: f64,
        longitude_rad: f64,
        azimuth_rad: f64,
        distance_m: f64,
    ) -> GeodesicEnd {
        let (a, f) = (self.a_m, self.flattening);
        let b = self.b_m();
        let (sa1, ca1) = azimuth_rad.sin_cos();
        let tan_u1 = (1.0 - f) * latitude_rad.tan();
        let cu1 = 1.0 / (1.0 + tan_u1 * tan_u1).sqrt();
        let su1 = tan_u1 * cu1;
        let sigma1 = tan_u1.atan2(ca1);
        let sin_alpha = cu1 * sa1;
        let cos2_alpha = 1.0 - sin_alpha * sin_alpha;
        let u2 = cos2_alpha * (a * a - b * b) / (b * b);
        let big_a = 1.0 + u2 / 16384.0 * (4096.0 + u2 * (-768.0 + u2 * (320.0 - 175.0 * u2)));
        let big_b = u2 / 1024.0 * (256.0 + u2 * (-128.0 + u2 * (74.0 - 47.0 * u2)));
        let first = distance_m / (b * big_a);
        let mut sigma = first;
        for _ in 0..100 {
            let c2sm = (2.0 * sigma1 + sigma).cos();
            let (s_sigma, c_sigma) = sigma.sin_cos();
            let d_sigma = big_b
                * s_sigma
                * (c2sm
                    + big_b / 4.0
                        * (c_sigma * (2.0 * c2sm * c2sm - 1.0)
                            - big_b / 6.0
                                * c2sm
                                * (4.0 * s_sigma * s_sigma - 3.0)
                                * (4.0 * c2sm * c2sm - 3.0)));
            let next = first + d_sigma;
            let done = (next - sigma).abs() < 1e-15;
            sigma = next;
            if done {
                break;
            }
        }
        let c2sm = (2.0 * sigma1 + sigma).cos();
        let (s_sigma, c_sigma) = sigma.sin_cos();
        let t = su1 * s_sigma - cu1 * c_sigma * ca1;
        let latitude = (su1 * c_sigma + cu1 * s_sigma * ca1)
            .atan2((1.0 - f) * (sin_alpha * sin_alpha + t * t).sqrt());
        let lambda = (s_sigma * sa1).atan2(cu1 * c_sigma - su1 * s_sigma * ca1);
        let c = f / 16.0 * cos2_alpha * (4.0 + f * (4.0 - 3.0 * cos2_alpha));
        let l = lambda
            - (1.0 - c)
                * f
                * sin_alpha
                * (sigma + c * s_sigma * (c2sm + c * c_sigma * (2.0 * c2sm * c2sm - 1.0)));
        GeodesicEnd {
            latitude_rad: latitude,
            longitude_rad: crate::state::wrap_angle(longitude_rad + l),
            azimuth_rad: sin_alpha.atan2(-t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::WGS84;

    fn direct_deg(lat: f64, lon: f64, azimuth: f64, s: f64) -> (f64, f64, f64) {
        let e = WGS84.direct(lat.to_radians(), lon.to_radians(), azimuth.to_radians(), s);
        (
            e.latitude_rad.to_degrees(),
            e.longitude_rad.to_degrees(),
            e.azimuth_rad.to_degrees(),
        )
    }

    #[test]
    fn karneys_worked_direct_example_on_wgs84() {
        // C. F. F. Karney, "Algorithms for geodesics", J. Geodesy 87, 43-55 (2013), table 2
        // (the direct problem solved step by step, GeographicLib's exact series): φ1 = 40°,
        // α1 = 30°, s12 = 10 000 km → φ2 = 41.79331020506°, λ12 = 137.84490004377°,
        // α2 = 149.09016931807°. Vincenty's series, truncated at u⁸, is within 1e-9° here.
        let (lat, lon, az) = direct_deg(40.0, 0.0, 30.0, 10e6);
        assert!((lat - 41.793_310_205_06).abs() < 1e-9, "{lat}");
        assert!((lon - 137.844_900_043_77).abs() < 1e-9, "{lon}");
        assert!((az - 149.090_169_318_07).abs() < 1e-9, "{az}");
    }

    #[test]
    fn along_the_equator_and_a_meridian() {
        // along the equator the geodesic is the equator: λ2 = s/a exactly, α stays 90°
        let s = 1_000_000.0;
        let (lat, lon, az) = direct_deg(0.0, 10.0, 90.0, s);
        assert!(lat.abs() < 1e-12 && (az - 90.0).abs() < 1e-12);
        assert!(
            (lon - 10.0 - (s / WGS84.a_m).to_degrees()).abs() < 1e-12,
            "{lon}"
        );
        // due north from the equator: the meridian arc ∫ M(φ) dφ (Simpson, 2000 panels)
        let m = |p: f64| WGS84.meridian_radius_m(p);
        let target = 60f64.to_radians();
        let n = 2000;
        let h = target / n as f64;
        let arc = (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * m(i as f64 * h)
            })
            .sum::<f64>()
            * h
            / 3.0;
        let (lat, lon, az) = direct_deg(0.0, 0.0, 0.0, arc);
        assert!(
            (lat - 60.0).abs() < 1e-10 && lon.abs() < 1e-12 && az.abs() < 1e-12,
            "{lat}"
        );
    }
}
