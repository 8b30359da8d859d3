//! Checks of the rotating WGS84 Earth with J2 on the rigid body (docs/validation.md, "The
//! rotating Earth"): the non-rotating sphere as its limit, a free body seen from the turning
//! frame against its straight inertial line, the eastward deflection of a dropped body and the
//! Jacobi integral of a vacuum arc. `tests/six_dof/rotating.rs` pins the same and the mission.

use super::rigid_body::{tight, to_20_km};
use super::{Check, Kind, row};

use crate::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
use crate::atmosphere::{AtmosphereModel, Us1976};
use crate::dynamics::Loads;
use crate::dynamics::rigid_body::math::{add, cross, dot, norm, scale, sub};
use crate::dynamics::rigid_body::{InertiaTensor, N, Quaternion, RigidBodyModel, RigidState, Vec3};
use crate::environment::{Environment, RotatingEarth};
use crate::geodesy::sphere::Site;
use crate::geodesy::{Ellipsoid, WGS84_OMEGA_RAD_S};
use crate::gravity::{G0_M_S2, Gravity, j2_acceleration_m_s2, j2_potential_j_kg};
use crate::ode::{self, Output};
use crate::state::{FlightState, wrap_angle};
use crate::vehicle::Platform;

const SECTION: &str = "The rotating Earth";

/// What a check measured (as in the rigid body's checks).
pub struct Measured {
    /// The reference, as text.
    pub reference: String,
    /// The computed value, as text.
    pub value: String,
    /// The tolerance, as text.
    pub tolerance: String,
    /// The error.
    pub error: f64,
    /// The tolerance.
    pub tolerance_value: f64,
}

/// A check's computation.
type Measurement = fn() -> Result<Measured, String>;

pub(super) fn checks(out: &mut Vec<Check>) {
    let rows: [(&'static str, &str, &str, Measurement); 4] = [
        (
            "rotating.sphere_limit",
            "rigid body over the rotating-Earth equations with Ω = 0, J2 = 0 on the sphere (f = 0, a = 6371 km, GM = g0 a²) against the spherical model: entry from 80 km to 20 km",
            "the spherical model on the same start",
            sphere_limit,
        ),
        (
            "rotating.free_flight",
            "force-free body (GM = 0) seen from the Earth-fixed frame: 3 km/s from the Alcântara site for 600 s, position and attitude",
            "the inertial straight line and fixed attitude turned by −ω_E t about the pole",
            free_flight,
        ),
        (
            "rotating.eastward_drop",
            "body dropped from rest 100 m above the WGS84 equator in vacuum (J2, centrifugal, Coriolis): eastward deflection after t = √(2h/g)",
            "(1/3) ω_E g t³ cos φ (first order in ω_E; g the local effective gravity)",
            eastward_drop_row,
        ),
        (
            "rotating.jacobi",
            "Jacobi integral C = ½|v|² − ½|Ω×r|² + U_J2(r) along a 600 s vacuum arc over WGS84 (100 km, 2 km/s, 40° N)",
            "C constant",
            jacobi_integral,
        ),
    ];
    for (id, claim, reference, check) in rows {
        out.push(match check() {
            Ok(m) => row::analytic(
                id,
                SECTION,
                claim,
                m.reference,
                m.value,
                m.tolerance,
                m.error,
                m.tolerance_value,
            ),
            Err(e) => row::error(id, Kind::Analytic, SECTION, claim, reference, e),
        });
    }
}

/// The Alcântara site of the example scenario, heading north-east.
pub fn alcantara() -> Site {
    Site {
        latitude_rad: (-2.339444f64).to_radians(),
        longitude_rad: (-44.4175f64).to_radians(),
        heading_rad: 45f64.to_radians(),
    }
}

/// A vacuum environment over `earth`.
pub fn vacuum_over(earth: RotatingEarth) -> Environment {
    Environment {
        atmosphere: AtmosphereModel::Vacuum,
        rotating: Some(earth),
        ..Environment::default()
    }
}

/// The non-rotating sphere of radius `radius_m` and surface gravity `g0_m_s2` as a
/// [`RotatingEarth`] (f = 0, GM = g0 R², J2 = 0, ω = 0) at `site`.
pub fn still_sphere(radius_m: f64, g0_m_s2: f64, site: &Site) -> RotatingEarth {
    let sphere = Ellipsoid {
        a_m: radius_m,
        flattening: 0.0,
    };
    RotatingEarth::new(sphere, g0_m_s2 * radius_m * radius_m, 0.0, 0.0, site)
}

fn model<'a>(env: &'a Environment, p: &'a Platform, aero: &'a Aerodynamics) -> RigidBodyModel<'a> {
    RigidBodyModel {
        environment: env,
        platform: p,
        aero,
        inertia: InertiaTensor::new([60.0, 80.0, 90.0], [0.0; 3]).expect("a physical tensor"),
        ground_altitude_m: 0.0,
    }
}

/// Integrates `model` from `y0` over [0, t_end] (tight tolerances), calling `sample` every `dt`.
pub fn fly(
    model: &RigidBodyModel<'_>,
    y0: [f64; N],
    t_end: f64,
    dt: f64,
    mut sample: impl FnMut(f64, &[f64; N]),
) -> Result<[f64; N], String> {
    ode::integrate(
        |_t, y: &[f64; N], dy: &mut [f64; N]| {
            model.derivatives_with(y, &Loads::default(), dy);
        },
        0.0,
        y0,
        t_end,
        ode::no_events(),
        &tight(),
        Output::Interval(dt),
        |t, y| sample(t, y),
    )
    .map(|s| s.y)
    .map_err(|e| e.to_string())
}

/// `v` turned by `angle_rad` about the unit vector `n` (Rodrigues).
pub fn rotate(v: Vec3, n: Vec3, angle_rad: f64) -> Vec3 {
    let (s, c) = angle_rad.sin_cos();
    add(
        add(scale(v, c), scale(cross(n, v), s)),
        scale(n, dot(n, v) * (1.0 - c)),
    )
}

fn sphere_limit() -> Result<Measured, String> {
    let spherical = Environment {
        atmosphere: AtmosphereModel::Us1976(Us1976),
        gravity: Gravity::default(),
        ..Environment::default()
    };
    let rotating = Environment {
        rotating: Some(still_sphere(
            spherical.earth_radius_m,
            G0_M_S2,
            &alcantara(),
        )),
        ..spherical.clone()
    };
    let p = Platform::sara();
    let aero = Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: 1.25,
            cp_behind_cg_m: 0.363,
            reference_length_m: 1.75,
            axial_vs_mach: vec![(0.0, 0.55), (1.0, 0.85), (2.0, 0.75), (10.0, 0.6)],
        }),
        damping: PitchDamping::Constant(-0.1),
        activation_altitude_m: 100e3,
    };
    let start = FlightState {
        altitude_m: 80e3,
        downrange_m: 1.5e5,
        crossrange_m: -2e4,
        velocity_m_s: 2300.0,
        flight_path_angle_rad: -75f64.to_radians(),
        pitch_rad: -70f64.to_radians(),
        pitch_rate_rad_s: 0.05,
        ..FlightState::default()
    };
    let (ts, ss, as_) = to_20_km(&model(&spherical, &p, &aero), &start)?;
    let (tr, sr, ar) = to_20_km(&model(&rotating, &p, &aero), &start)?;
    let err = [
        rel(tr, ts),
        rel(sr.downrange_m, ss.downrange_m),
        rel(sr.crossrange_m, ss.crossrange_m),
        rel(sr.velocity_m_s, ss.velocity_m_s),
        rel(sr.flight_path_angle_rad, ss.flight_path_angle_rad),
        wrap_angle(sr.pitch_rad - ss.pitch_rad).abs(),
        (ar - as_).abs(),
        (sr.pitch_rate_rad_s - ss.pitch_rate_rad_s).abs(),
    ]
    .into_iter()
    .fold(0.0, f64::max);
    Ok(Measured {
        reference: format!(
            "spherical: t = {ts:.6} s, V = {:.6} m/s, α = {:.6}°",
            ss.velocity_m_s,
            as_.to_degrees()
        ),
        value: format!(
            "t = {tr:.6} s, V = {:.6} m/s, α = {:.6}°; worst difference {err:.1e}",
            sr.velocity_m_s,
            ar.to_degrees()
        ),
        tolerance: "1e-9 (relative; rad, rad/s for α, pitch, pitch rate)".into(),
        error: err,
        tolerance_value: 1e-9,
    })
}

/// Position error (m) and attitude error (rad) of the free body after `t_end`, and the
/// distance it flew (m), the inertial rate of its body zero.
pub fn free_flight_errors(earth: RotatingEarth, t_end: f64) -> Result<(f64, f64, f64), String> {
    let env = vacuum_over(earth);
    let p = Platform::sara();
    let aero = Aerodynamics::default();
    let m = model(&env, &p, &aero);
    let r0 = earth.position_m(0.0, 0.0, 100e3, env.earth_radius_m);
    let frame = m.local_frame(r0);
    let v0 = add(
        scale(frame.downrange, 3000.0 * 0.8),
        scale(frame.up, 3000.0 * 0.6),
    );
    let q0 = Quaternion::from_axis_angle([0.36, 0.48, 0.8], 0.7);
    let y0 = RigidState {
        position_m: r0,
        velocity_m_s: v0,
        attitude: q0,
        rate_rad_s: [0.0; 3],
    }
    .to_array();
    let y = fly(&m, y0, t_end, t_end, |_, _| {})?;
    let s = RigidState::of(&y);
    // inertial: r_I(t) = r0 + (v0 + Ω × r0) t; seen from M turned by −ω t about the pole
    let v_inertial = add(v0, cross(earth.omega, r0));
    let angle = -earth.omega_rad_s * t_end;
    let r_want = rotate(add(r0, scale(v_inertial, t_end)), earth.pole, angle);
    let q_want = Quaternion::from_axis_angle(earth.pole, angle) * q0;
    let dr = norm(sub(s.position_m, r_want));
    let dq = s.attitude.normalized().angle_to(q_want);
    Ok((dr, dq, norm(v_inertial) * t_end))
}

fn free_flight() -> Result<Measured, String> {
    let earth = RotatingEarth {
        gm_m3_s2: 0.0,
        ..RotatingEarth::wgs84(&alcantara())
    };
    let (dr, dq, travelled) = free_flight_errors(earth, 600.0)?;
    let err = (dr / travelled).max(dq);
    Ok(Measured {
        reference: format!(
            "straight line of {:.0} km turned by −ω_E t = −{:.4}°",
            travelled / 1e3,
            (WGS84_OMEGA_RAD_S * 600.0).to_degrees()
        ),
        value: format!("position off by {dr:.1e} m, attitude by {dq:.1e} rad"),
        tolerance: "1e-9 (of the distance flown; rad)".into(),
        error: err,
        tolerance_value: 1e-9,
    })
}

/// The eastward deflection (m) of a body dropped from rest `height_m` above the site
/// `(latitude, 0)` on WGS84 after t = √(2h/g), and the first-order reference (1/3) ω g t³ cos φ
/// with g the effective gravity's magnitude at the start; the deflection is measured along
/// east made perpendicular to that gravity (the plumb line), at the time t.
pub fn eastward_drop(latitude_rad: f64, height_m: f64) -> Result<(f64, f64, f64), String> {
    let site = Site {
        latitude_rad,
        longitude_rad: 0.0,
        heading_rad: std::f64::consts::FRAC_PI_2,
    };
    let earth = RotatingEarth::wgs84(&site);
    let env = vacuum_over(earth);
    let p = Platform::sara();
    let aero = Aerodynamics::default();
    let m = model(&env, &p, &aero);
    let r0 = earth.position_m(0.0, 0.0, height_m, env.earth_radius_m);
    let g = add(
        j2_acceleration_m_s2(
            r0,
            earth.pole,
            earth.gm_m3_s2,
            earth.ellipsoid.a_m,
            earth.j2,
        ),
        scale(cross(earth.omega, cross(earth.omega, r0)), -1.0),
    );
    let g_mag = norm(g);
    let plumb = scale(g, -1.0 / g_mag);
    let east = cross(earth.pole, plumb);
    let east = scale(east, 1.0 / norm(east));
    let t = (2.0 * height_m / g_mag).sqrt();
    let y0 = RigidState {
        position_m: r0,
        velocity_m_s: [0.0; 3],
        attitude: Quaternion::IDENTITY,
        rate_rad_s: earth.omega,
    }
    .to_array();
    let y = fly(&m, y0, t, t, |_, _| {})?;
    let deflection = dot(sub(RigidState::of(&y).position_m, r0), east);
    let reference = earth.omega_rad_s * g_mag * t.powi(3) * latitude_rad.cos() / 3.0;
    Ok((deflection, reference, t))
}

fn eastward_drop_row() -> Result<Measured, String> {
    let (got, want, t) = eastward_drop(0.0, 100.0)?;
    let err = rel(got, want);
    Ok(Measured {
        reference: format!("{:.6} mm after {t:.4} s", want * 1e3),
        value: format!("{:.6} mm (relative difference {err:.1e})", got * 1e3),
        tolerance: "1e-4 relative (g's change over the drop, 3e-5; terms of order ω_E t)".into(),
        error: err,
        tolerance_value: 1e-4,
    })
}

/// The largest change of the Jacobi integral along a vacuum arc over WGS84 (J/kg), and the
/// range of ½|v|² + U along it (J/kg): the arc from 100 km at 2 km/s heading east-north-east
/// at 40° N, climbing at 30°, for `t_end`.
pub fn jacobi_drift(t_end: f64) -> Result<(f64, f64), String> {
    let site = Site {
        latitude_rad: 40f64.to_radians(),
        longitude_rad: 10f64.to_radians(),
        heading_rad: 70f64.to_radians(),
    };
    let earth = RotatingEarth::wgs84(&site);
    let env = vacuum_over(earth);
    let p = Platform::sara();
    let aero = Aerodynamics::default();
    let m = model(&env, &p, &aero);
    let r0 = earth.position_m(0.0, 0.0, 100e3, env.earth_radius_m);
    let f = m.local_frame(r0);
    let v0 = add(
        scale(f.downrange, 2000.0 * 0.866),
        scale(f.up, 2000.0 * 0.5),
    );
    let c = |y: &[f64; N]| {
        let s = RigidState::of(y);
        let w = cross(earth.omega, s.position_m);
        let u = j2_potential_j_kg(
            s.position_m,
            earth.pole,
            earth.gm_m3_s2,
            earth.ellipsoid.a_m,
            earth.j2,
        );
        let e = 0.5 * dot(s.velocity_m_s, s.velocity_m_s) + u;
        (e - 0.5 * dot(w, w), e)
    };
    let y0 = RigidState {
        position_m: r0,
        velocity_m_s: v0,
        attitude: Quaternion::IDENTITY,
        rate_rad_s: [0.0; 3],
    }
    .to_array();
    let (c0, e0) = c(&y0);
    let (mut worst, mut lo, mut hi) = (0.0f64, e0, e0);
    fly(&m, y0, t_end, 1.0, |_, y| {
        let (cy, ey) = c(y);
        worst = worst.max((cy - c0).abs());
        lo = lo.min(ey);
        hi = hi.max(ey);
    })?;
    Ok((worst, hi - lo))
}

fn jacobi_integral() -> Result<Measured, String> {
    let (drift, range) = jacobi_drift(600.0)?;
    let err = drift / range;
    Ok(Measured {
        reference: format!("ΔC = 0 (½|v|² + U varies by {range:.3e} J/kg)"),
        value: format!("|ΔC| ≤ {drift:.2e} J/kg ({err:.1e} of that range)"),
        tolerance: "1e-9 of the range of ½|v|² + U".into(),
        error: err,
        tolerance_value: 1e-9,
    })
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
