//! Geodesy: the WGS84 ellipsoid, geodetic ↔ Earth-fixed (ECEF) ↔ inertial coordinates, the
//! local east-north-up frame with heading and flight-path angle, and the direct problem on the
//! sphere ([`sphere`]) and on the ellipsoid ([`vincenty`]). Pure functions, SI units, radians.
//!
//! - WGS84's defining constants: a = 6 378 137 m, 1/f = 298.257 223 563,
//!   GM = 3.986 004 418 × 10¹⁴ m³/s², ω_E = 7.292 115 × 10⁻⁵ rad/s (NIMA TR8350.2, 3rd ed.,
//!   2000, table 3.1); e² = f (2 − f), b = a (1 − f).
//! - Geodetic → ECEF (TR8350.2 eq 4-14): N(φ) = a/√(1 − e² sin²φ),
//!   X = (N + h) cos φ cos λ, Y = (N + h) cos φ sin λ, Z = (N (1 − e²) + h) sin φ.
//! - ECEF → geodetic: λ = atan2(Y, X), W = √(X² + Y²); the latitude by Bowring's (1976)
//!   formula on the parametric latitude β, φ = atan2(Z + e′² b sin³β, W − e² a cos³β),
//!   iterated from β₀ = atan2(Z, (1 − f) W) with tan β = (1 − f) tan φ until φ stops changing
//!   (two passes reach rounding for every height of a flight); then
//!   h = W cos φ + Z sin φ − a √(1 − e² sin²φ), valid at the poles too and insensitive to a
//!   small error in φ.
//! - Inertial ↔ ECEF: the inertial frame is the non-rotating one that coincides with ECEF at
//!   t = 0, so r_E = R₃(ω_E t) r_I with R₃(θ) = [[cos θ, sin θ, 0], [−sin θ, cos θ, 0],
//!   [0, 0, 1]] and v_E = R₃(ω_E t) v_I − Ω × r_E (Ω = (0, 0, ω_E)).
//! - Local frame at (φ, λ): ê = (−sin λ, cos λ, 0), n̂ = (−sin φ cos λ, −sin φ sin λ, cos φ),
//!   û = (cos φ cos λ, cos φ sin λ, sin φ) in ECEF axes. A velocity (v_E, v_N, v_U) has the
//!   heading (azimuth, clockwise from north) χ = atan2(v_E, v_N) and the flight-path angle
//!   γ = atan2(v_U, √(v_E² + v_N²)), positive climbing (the paper's γ is positive below the
//!   horizon: γ_paper = −γ).

pub mod sphere;
pub mod vincenty;

/// A 3-vector in metres (ECEF or inertial axes).
pub type Vec3 = [f64; 3];

/// WGS84 semi-major axis a, m (NIMA TR8350.2 table 3.1).
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS84 inverse flattening 1/f (NIMA TR8350.2 table 3.1).
pub const WGS84_INVERSE_FLATTENING: f64 = 298.257_223_563;
/// WGS84 geocentric gravitational constant GM (with the atmosphere), m³/s² (TR8350.2 table 3.1).
pub const WGS84_GM_M3_S2: f64 = 3.986_004_418e14;
/// WGS84 angular velocity of the Earth ω_E, rad/s (TR8350.2 table 3.1).
pub const WGS84_OMEGA_RAD_S: f64 = 7.292_115e-5;

/// An ellipsoid of revolution about the Z axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipsoid {
    /// Semi-major (equatorial) axis a, m.
    pub a_m: f64,
    /// Flattening f = (a − b)/a.
    pub flattening: f64,
}

/// The WGS84 ellipsoid.
pub const WGS84: Ellipsoid = Ellipsoid {
    a_m: WGS84_A_M,
    flattening: 1.0 / WGS84_INVERSE_FLATTENING,
};

/// A geodetic position: latitude φ and longitude λ (rad), height h above the ellipsoid (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude φ, rad, in [−π/2, π/2].
    pub latitude_rad: f64,
    /// Longitude λ, rad, east positive.
    pub longitude_rad: f64,
    /// Height above the ellipsoid, m.
    pub height_m: f64,
}

impl Geodetic {
    /// A position from degrees and metres.
    pub fn from_deg(latitude_deg: f64, longitude_deg: f64, height_m: f64) -> Self {
        Self {
            latitude_rad: latitude_deg.to_radians(),
            longitude_rad: longitude_deg.to_radians(),
            height_m,
        }
    }
}

impl Ellipsoid {
    /// Semi-minor (polar) axis b = a (1 − f), m.
    pub fn b_m(&self) -> f64 {
        self.a_m * (1.0 - self.flattening)
    }

    /// First eccentricity squared e² = f (2 − f).
    pub fn e2(&self) -> f64 {
        self.flattening * (2.0 - self.flattening)
    }

    /// Prime-vertical radius of curvature N(φ) = a/√(1 − e² sin²φ), m.
    pub fn prime_vertical_radius_m(&self, latitude_rad: f64) -> f64 {
        let s = latitude_rad.sin();
        self.a_m / (1.0 - self.e2() * s * s).sqrt()
    }

    /// Meridian radius of curvature M(φ) = a (1 − e²)/(1 − e² sin²φ)^{3/2}, m.
    pub fn meridian_radius_m(&self, latitude_rad: f64) -> f64 {
        let s = latitude_rad.sin();
        let w2 = 1.0 - self.e2() * s * s;
        self.a_m * (1.0 - self.e2()) / (w2 * w2.sqrt())
    }

    /// Radius of curvature of the normal section at azimuth α (Euler's theorem):
    /// 1/ρ = cos²α/M + sin²α/N, m.
    pub fn normal_section_radius_m(&self, latitude_rad: f64, azimuth_rad: f64) -> f64 {
        let (sa, ca) = azimuth_rad.sin_cos();
        1.0 / (ca * ca / self.meridian_radius_m(latitude_rad)
            + sa * sa / self.prime_vertical_radius_m(latitude_rad))
    }

    /// Earth-fixed (ECEF) coordinates of a geodetic position, m.
    pub fn to_ecef(&self, p: Geodetic) -> Vec3 {
        let n = self.prime_vertical_radius_m(p.latitude_rad);
        let (sp, cp) = p.latitude_rad.sin_cos();
        let (sl, cl) = p.longitude_rad.sin_cos();
        [
            (n + p.height_m) * cp * cl,
            (n + p.height_m) * cp * sl,
            (n * (1.0 - self.e2()) + p.height_m) * sp,
        ]
    }

    /// The geodetic latitude's sine and cosine and the height (m) of a point at distance
    /// `w_m` from the polar axis and `z_m` along it (north positive): Bowring's formula with
    /// two fixed passes ([`Ellipsoid::to_geodetic`]'s, written with the sines and cosines of
    /// the parametric latitude instead of its angle, so without trigonometric calls), then
    /// the height from the latitude. Not defined at the Earth's centre.
    #[inline]
    pub fn latitude_height(&self, w_m: f64, z_m: f64) -> (f64, f64, f64) {
        let (a, f, e2) = (self.a_m, self.flattening, self.e2());
        let b = self.b_m();
        let ep2b = e2 / (1.0 - e2) * b;
        let e2a = e2 * a;
        // one Bowring pass from (sin β, cos β) up to a common factor: tan φ = num/den
        let pass = |sb: f64, cb: f64| {
            let l = 1.0 / (sb * sb + cb * cb).sqrt();
            let (s, c) = (sb * l, cb * l);
            (z_m + ep2b * s * s * s, w_m - e2a * c * c * c)
        };
        // tan β = z / ((1 − f) w), then tan β = (1 − f) tan φ: the second pass starts from
        // ((1 − f) num, den), which it normalises itself, so the first pass's φ is not
        let (num, den) = pass(z_m, (1.0 - f) * w_m);
        let (num, den) = pass((1.0 - f) * num, den);
        let l = 1.0 / (num * num + den * den).sqrt();
        let (sp, cp) = (num * l, den * l);
        let h = w_m * cp + z_m * sp - a * (1.0 - e2 * sp * sp).sqrt();
        (sp, cp, h)
    }

    /// The geodetic position of Earth-fixed coordinates (m): Bowring's latitude iterated to
    /// convergence (at most 8 passes; two reach rounding at flight heights), the height from
    /// the latitude (module header). On the Z axis the longitude is 0.
    pub fn to_geodetic(&self, r: Vec3) -> Geodetic {
        let (a, f, e2) = (self.a_m, self.flattening, self.e2());
        let b = self.b_m();
        let ep2 = e2 / (1.0 - e2);
        let w = r[0].hypot(r[1]);
        let z = r[2];
        let longitude_rad = if w > 0.0 { r[1].atan2(r[0]) } else { 0.0 };
        let mut beta = z.atan2((1.0 - f) * w);
        let mut phi = f64::NAN;
        for _ in 0..8 {
            let (sb, cb) = beta.sin_cos();
            let next = (z + ep2 * b * sb * sb * sb).atan2(w - e2 * a * cb * cb * cb);
            let done = (next - phi).abs() <= 1e-15;
            phi = next;
            if done {
                break;
            }
            let (sp, cp) = phi.sin_cos();
            beta = ((1.0 - f) * sp).atan2(cp);
        }
        let (sp, cp) = phi.sin_cos();
        let height_m = w * cp + z * sp - a * (1.0 - e2 * sp * sp).sqrt();
        Geodetic {
            latitude_rad: phi,
            longitude_rad,
            height_m,
        }
    }
}

/// The rotation R₃(θ) about Z applied to `v`: (cos θ x + sin θ y, −sin θ x + cos θ y, z).
fn rotate_z(theta_rad: f64, v: Vec3) -> Vec3 {
    let (s, c) = theta_rad.sin_cos();
    [c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]]
}

/// Earth-fixed position of an inertial position at time `t_s` after the epoch at which the
/// frames coincide, for an Earth turning at `omega_rad_s` about Z: r_E = R₃(ω t) r_I.
pub fn inertial_to_ecef(r_inertial: Vec3, t_s: f64, omega_rad_s: f64) -> Vec3 {
    rotate_z(omega_rad_s * t_s, r_inertial)
}

/// Inertial position of an Earth-fixed one (the inverse of [`inertial_to_ecef`]).
pub fn ecef_to_inertial(r_ecef: Vec3, t_s: f64, omega_rad_s: f64) -> Vec3 {
    rotate_z(-omega_rad_s * t_s, r_ecef)
}

/// Earth-relative velocity in ECEF axes from an inertial position and velocity:
/// v_E = R₃(ω t) v_I − Ω × r_E.
pub fn inertial_to_ecef_velocity(
    r_inertial: Vec3,
    v_inertial: Vec3,
    t_s: f64,
    omega_rad_s: f64,
) -> Vec3 {
    let r = inertial_to_ecef(r_inertial, t_s, omega_rad_s);
    let v = inertial_to_ecef(v_inertial, t_s, omega_rad_s);
    // Ω × r = (−ω y, ω x, 0)
    [v[0] + omega_rad_s * r[1], v[1] - omega_rad_s * r[0], v[2]]
}

/// The local east, north and up unit vectors at geodetic latitude and longitude (rad), ECEF
/// axes: the rows of the ECEF → ENU rotation.
pub fn enu_axes(latitude_rad: f64, longitude_rad: f64) -> [Vec3; 3] {
    let (sp, cp) = latitude_rad.sin_cos();
    let (sl, cl) = longitude_rad.sin_cos();
    [
        [-sl, cl, 0.0],
        [-sp * cl, -sp * sl, cp],
        [cp * cl, cp * sl, sp],
    ]
}

/// Dot product.
pub(crate) fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The components (east, north, up) of an ECEF vector at the geodetic latitude and longitude.
pub fn ecef_to_enu_vector(latitude_rad: f64, longitude_rad: f64, v: Vec3) -> Vec3 {
    let [e, n, u] = enu_axes(latitude_rad, longitude_rad);
    [dot(e, v), dot(n, v), dot(u, v)]
}

/// The ECEF vector of (east, north, up) components at the geodetic latitude and longitude.
pub fn enu_to_ecef_vector(latitude_rad: f64, longitude_rad: f64, enu: Vec3) -> Vec3 {
    let [e, n, u] = enu_axes(latitude_rad, longitude_rad);
    [
        enu[0] * e[0] + enu[1] * n[0] + enu[2] * u[0],
        enu[0] * e[1] + enu[1] * n[1] + enu[2] * u[1],
        enu[0] * e[2] + enu[1] * n[2] + enu[2] * u[2],
    ]
}

/// The local (east, north, up) coordinates of the Earth-fixed point `r` relative to the
/// geodetic `origin` on `ellipsoid`, m.
pub fn local_enu(ellipsoid: &Ellipsoid, origin: Geodetic, r: Vec3) -> Vec3 {
    let o = ellipsoid.to_ecef(origin);
    let d = [r[0] - o[0], r[1] - o[1], r[2] - o[2]];
    ecef_to_enu_vector(origin.latitude_rad, origin.longitude_rad, d)
}

/// Heading χ (azimuth of the horizontal velocity, clockwise from north, rad, in (−π, π]) and
/// flight-path angle γ (rad, positive climbing) of a velocity given as (east, north, up).
pub fn heading_and_flight_path(v_enu: Vec3) -> (f64, f64) {
    let horizontal = v_enu[0].hypot(v_enu[1]);
    (v_enu[0].atan2(v_enu[1]), v_enu[2].atan2(horizontal))
}

/// The (east, north, up) velocity of speed `speed_m_s` at heading χ and flight-path angle γ
/// (rad): V (cos γ sin χ, cos γ cos χ, sin γ).
pub fn velocity_enu(speed_m_s: f64, heading_rad: f64, flight_path_rad: f64) -> Vec3 {
    let (sc, cc) = heading_rad.sin_cos();
    let (sg, cg) = flight_path_rad.sin_cos();
    [speed_m_s * cg * sc, speed_m_s * cg * cc, speed_m_s * sg]
}

#[cfg(test)]
mod tests;
