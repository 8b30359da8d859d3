//! Checks of the rotating WGS84 Earth with J2 on the rigid body (docs/validation.md, "The
//! rotating Earth"): the non-rotating sphere as its limit, a free body seen from the turning
//! frame against its straight inertial line, the eastward deflection of a dropped body and the
//! Jacobi integral of a vacuum arc. `tests/six_dof/rotating.rs` pins the same and the mission.

use super::Check;
use super::rigid_body::{Measured, Measurement, push_rows, tight, to_20_km};

use crate::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
use crate::atmosphere::{AtmosphereModel, Us1976};
use crate::dynamics::rigid_body::math::{add, cross, dot, mat_t_vec, norm, scale, sub};
use crate::dynamics::rigid_body::{InertiaTensor, N, Quaternion, RigidBodyModel, RigidState, Vec3};
use crate::dynamics::{FlightDynamics, Loads};
use crate::environment::{Environment, RotatingEarth};
use crate::geodesy::sphere::Site;
use crate::geodesy::{Ellipsoid, WGS84_OMEGA_RAD_S};
use crate::gravity::{G0_M_S2, Gravity, j2_acceleration_m_s2, j2_potential_j_kg};
use crate::mission;
use crate::ode::{self, Output};
use crate::phase::PhaseName;
use crate::state::{FlightState, wrap_angle};
use crate::vehicle::Platform;

const SECTION: &str = "The rotating Earth";

pub(super) fn checks(out: &mut Vec<Check>) {
    let rows: [(&'static str, &str, &str, Measurement); 6] = [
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
        (
            "rotating.coriolis_projectile",
            "vacuum projectile over WGS84 (J2, centrifugal) from 45° N, 300 m/s at 45° elevation towards the east, 40 s: half the difference of the positions flown with +ω_E and −ω_E",
            "−Ω×v₀ t² − (1/3) Ω×g t³ and its gravity-gradient term (first order in ω_E)",
            coriolis_projectile_row,
        ),
        (
            "rotating.descent_symmetry",
            "sara.toml's no-wind descent (six_dof, the full model, 6 km to the ground under the drag and main parachutes) from 45° N heading north, with +ω_E, 0 and −ω_E: landings symmetric about the heading plane, offset across it by Coriolis",
            "first-order drift of a point mass under drag along the computed fall: dv/dt = −2(Ω×v)·ẑ − (D/mV) v + G_zz z",
            descent_coriolis_row,
        ),
    ];
    push_rows(out, SECTION, rows);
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

/// The effective gravity g_J2(r) − Ω × (Ω × r) of `earth` at `r` (M axes), m/s²: what a body
/// at rest in the Earth-fixed frame accelerates with.
pub fn effective_gravity_m_s2(earth: &RotatingEarth, r: Vec3) -> Vec3 {
    add(
        j2_acceleration_m_s2(r, earth.pole, earth.gm_m3_s2, earth.ellipsoid.a_m, earth.j2),
        scale(cross(earth.omega, cross(earth.omega, r)), -1.0),
    )
}

/// G v, the effective gravity's gradient G at `r` applied to `v` (m/s² per m of `v`), by
/// central differences over ±10 m along `v`: the truncation (10 m/|r|)² and the rounding
/// ε |g|/(20 m |G|) are both below 1e-11 of G.
fn gravity_gradient(earth: &RotatingEarth, r: Vec3, v: Vec3) -> Vec3 {
    let h = 10.0 / norm(v);
    let a = effective_gravity_m_s2(earth, add(r, scale(v, h)));
    let b = effective_gravity_m_s2(earth, sub(r, scale(v, h)));
    scale(sub(a, b), 0.5 / h)
}

/// `earth` turning at `omega_rad_s` about its pole instead (Ω = ω k̂; 0 stops it, a negative
/// rate turns it the other way), everything else kept.
pub fn spinning(earth: RotatingEarth, omega_rad_s: f64) -> RotatingEarth {
    RotatingEarth {
        omega_rad_s,
        omega: scale(earth.pole, omega_rad_s),
        ..earth
    }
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
    let g = effective_gravity_m_s2(&earth, r0);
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

/// The odd part in Ω of a vacuum projectile's flight over WGS84 (J2, centrifugal, Coriolis)
/// against the closed form of first order in Ω and its gravity-gradient term; every vector
/// in the launch point's (east, north, up) axes, m.
#[derive(Clone, Copy, Debug)]
pub struct ProjectileDrift {
    /// δ = (r₊ − r₋)/2 at t: half the difference of the positions flown with the Earth
    /// turning at +ω_E and at −ω_E (the centrifugal term, even in Ω, cancels).
    pub simulated_m: Vec3,
    /// δ₀ = −Ω × v₀ t² − (1/3) Ω × g t³ (g the effective gravity at the launch point).
    pub first_order_m: Vec3,
    /// δ₁ = −[G(Ω × v₀) + Ω × (G v₀)] t⁴/12 − [G(Ω × g) + Ω × (G g)] t⁵/60, G the effective
    /// gravity's gradient at the launch point.
    pub gradient_m: Vec3,
    /// The bound on what δ₀ + δ₁ leaves out, relative to |δ₀|: (ω t)² (third order in Ω) +
    /// (‖G‖ t²)² (second order in G) + 3 (|x|/|r₀|) |δ₁|/|δ₀| (G's change along the
    /// displacement x).
    pub neglected: f64,
    /// The flight time t, s.
    pub time_s: f64,
}

/// [`ProjectileDrift`] of a projectile launched from the ground at `latitude_rad` (longitude
/// 0) at `speed_m_s` and `elevation_rad` above the horizon towards the azimuth `azimuth_rad`
/// (from north towards east), after `t_s`.
///
/// In the Earth-fixed frame r̈ = g_e(r) − 2 Ω × ṙ, g_e = g_J2 − Ω × (Ω × r). Flown with +Ω
/// and −Ω from the same start, the half-difference δ is odd in Ω and the half-sum even, so
/// δ̈ = G δ − 2 Ω × ṙ_even + O(Ω³). With ṙ_even = v₀ + g t + G(v₀ t²/2 + g t³/6) + O(G²)
/// (the linearised field g_e(r₀ + x) = g + G x), two integrations from δ = δ̇ = 0 give δ₀
/// (Taylor, Classical Mechanics, §9.8) and δ₁.
pub fn coriolis_projectile(
    latitude_rad: f64,
    speed_m_s: f64,
    elevation_rad: f64,
    azimuth_rad: f64,
    t_s: f64,
) -> Result<ProjectileDrift, String> {
    let site = Site {
        latitude_rad,
        longitude_rad: 0.0,
        heading_rad: azimuth_rad,
    };
    let earth = RotatingEarth::wgs84(&site);
    // the start point, its up, the launch velocity and the end point
    let flown = |earth: RotatingEarth| -> Result<[Vec3; 4], String> {
        let env = vacuum_over(earth);
        let p = Platform::sara();
        let aero = Aerodynamics::default();
        let m = model(&env, &p, &aero);
        let r0 = earth.position_m(0.0, 0.0, 0.0, env.earth_radius_m);
        let f = m.local_frame(r0);
        let (se, ce) = elevation_rad.sin_cos();
        let v0 = add(
            scale(f.downrange, speed_m_s * ce),
            scale(f.up, speed_m_s * se),
        );
        let y0 = RigidState {
            position_m: r0,
            velocity_m_s: v0,
            attitude: Quaternion::IDENTITY,
            rate_rad_s: [0.0; 3],
        }
        .to_array();
        let y = fly(&m, y0, t_s, t_s, |_, _| {})?;
        Ok([r0, f.up, v0, RigidState::of(&y).position_m])
    };
    let omega = earth.omega_rad_s;
    let [r0, up, v0, r_plus] = flown(earth)?;
    let [.., r_minus] = flown(spinning(earth, -omega))?;
    let delta = scale(sub(r_plus, r_minus), 0.5);
    let w = earth.omega;
    let g = effective_gravity_m_s2(&earth, r0);
    let gradient = |v: Vec3| gravity_gradient(&earth, r0, v);
    let t = t_s;
    let first = add(
        scale(cross(w, v0), -t * t),
        scale(cross(w, g), -t.powi(3) / 3.0),
    );
    let second = add(
        scale(
            add(gradient(cross(w, v0)), cross(w, gradient(v0))),
            -t.powi(4) / 12.0,
        ),
        scale(
            add(gradient(cross(w, g)), cross(w, gradient(g))),
            -t.powi(5) / 60.0,
        ),
    );
    let g_norm = 2.0 * earth.gm_m3_s2 / norm(r0).powi(3);
    let neglected = (omega * t).powi(2)
        + (g_norm * t * t).powi(2)
        + 3.0 * norm(sub(r_plus, r0)) / norm(r0) * norm(second) / norm(first);
    // (east, north, up) at the launch point: east = k̂ × û made unit, north = û × east
    let east = cross(earth.pole, up);
    let east = scale(east, 1.0 / norm(east));
    let north = cross(up, east);
    let enu = |v: Vec3| [dot(v, east), dot(v, north), dot(v, up)];
    Ok(ProjectileDrift {
        simulated_m: enu(delta),
        first_order_m: enu(first),
        gradient_m: enu(second),
        neglected,
        time_s: t,
    })
}

/// The Coriolis row: 300 m/s at 45° elevation towards the east from 45° N, 40 s (the shell
/// lands after 43 s).
fn coriolis_projectile_row() -> Result<Measured, String> {
    let d = coriolis_projectile(
        45f64.to_radians(),
        300.0,
        45f64.to_radians(),
        90f64.to_radians(),
        40.0,
    )?;
    let first = norm(d.first_order_m);
    let off_first = norm(sub(d.simulated_m, d.first_order_m)) / first;
    let err = norm(sub(sub(d.simulated_m, d.first_order_m), d.gradient_m)) / first;
    let tol = d.neglected + INTEGRATION;
    let enu = |v: Vec3| format!("({:.4}, {:.4}, {:.4}) m", v[0], v[1], v[2]);
    Ok(Measured {
        reference: format!(
            "δ₀ = {} (E, N, U), + gradient term δ₁ = {}",
            enu(d.first_order_m),
            enu(d.gradient_m)
        ),
        value: format!(
            "{}: {off_first:.2e} of |δ₀| from δ₀, {err:.1e} from δ₀ + δ₁",
            enu(d.simulated_m)
        ),
        tolerance: format!(
            "{tol:.1e} of |δ₀| (neglected: (ω t)², (‖G‖t²)², G's change along the path; + {INTEGRATION:.0e} integration)"
        ),
        error: err,
        tolerance_value: tol,
    })
}

/// The integration's share of a Coriolis tolerance, relative to the deflection: the
/// positions (6.4e6 m from the centre) at rtol 1e-12 carry ~1e-5 m, 1e-7 of a 25 m
/// deflection.
const INTEGRATION: f64 = 1e-6;

/// The no-wind descent of sara.toml (six_dof, from its `[descent.initial]`: 6 km, 135 m/s
/// straight down at α = 10°, at rest relative to the Earth, the drag parachute, the main at
/// 4.5 km, the full model to the ground) over the rotating WGS84 Earth from a site heading
/// north, flown with the Earth turning at +ω_E, 0 and −ω_E. Distances across the heading plane (the site's meridian
/// plane) are the landing point's Z in the frame M, positive west.
#[derive(Clone, Copy, Debug)]
pub struct DescentDrift {
    /// The landing crossrange (R φ of the frame M, positive west) with +ω_E, 0 and −ω_E, m.
    pub crossrange_m: [f64; 3],
    /// The landing point's distance from the heading plane (Z in M, positive west) with
    /// +ω_E, 0 and −ω_E, m.
    pub across_m: [f64; 3],
    /// The landing downrange with +ω_E, 0 and −ω_E, m.
    pub downrange_m: [f64; 3],
    /// The distance from the heading plane predicted to first order in Ω along the +ω_E
    /// fall ([`descent_coriolis`]), m.
    pub predicted_m: f64,
    /// The same with every other history row (0.02 s): the quadrature's error is below the
    /// difference from [`Self::predicted_m`] (second order), m.
    pub predicted_coarse_m: f64,
    /// The part of [`Self::predicted_m`] driven by the horizontal velocity (2 ω sin φ v_n), m.
    pub horizontal_term_m: f64,
    /// The part of [`Self::predicted_m`] from gravity's tilt across the plane, m.
    pub tilt_term_m: f64,
    /// The bound on what the point mass leaves out, m: the canopies pull at the risers'
    /// attachment d behind the CG, whose velocity across the plane differs from the CG's by
    /// d dβ/dt while the body's lean β across the plane changes, so the CG's landing point
    /// moves by at most d max|β| (β ≈ v_z/V, its largest value along the fall).
    pub lean_bound_m: f64,
    /// The terminal-speed formula's drift −∫ 2 ω cos φ w²/g dt along the fall (as a
    /// distance west), m.
    pub terminal_formula_m: f64,
    /// The descent's duration with +ω_E, s.
    pub time_s: f64,
}

/// [`DescentDrift`] from a site at `latitude_deg` (longitude 0).
///
/// The prediction is the first-order perturbation in Ω of a point mass whose air force
/// −D(V) V̂ is along its velocity, along the computed fall. With the fall in the meridian
/// plane and ẑ the plane's normal (west), the Coriolis acceleration −2 Ω × v has the part
/// f = −2 (Ω × v)·ẑ across it (eastward 2 ω (w cos φ + v_n sin φ), w the descent rate, v_n
/// the northward speed); a velocity v_z ẑ across the plane, perpendicular to V, turns the
/// force by −(D/V) v_z ẑ (its size changes to second order); and the effective gravity at a
/// distance Z from the plane has the part G_zz Z across it (G_zz = ∂g_z/∂z, the tilt of the
/// plumb line). So
///   dv_z/dt = f − λ(t) v_z + G_zz Z,   dZ/dt = v_z,   λ = D/(m V) (= g/w at terminal speed).
/// λ is the phase's `load_g` g₀/airspeed from the history rows (every 0.01 s); over each step
/// f is its exact mean, −2 (Ω × Δr)·ẑ/Δt from the positions of the rows' ends, λ the mean
/// of its ends, integrated exactly (exponentials). At terminal speed the steady state is
/// v_z = −2 ω cos φ w²/g, the terminal-speed formula.
pub fn descent_coriolis(latitude_deg: f64) -> Result<DescentDrift, String> {
    let latitude = latitude_deg.to_string();
    let spec = super::phases3d::sara(&[
        ("dynamics.model", "\"six_dof\""),
        ("environment.earth", "\"wgs84_rotating\""),
        ("environment.site.latitude_deg", &latitude),
        ("environment.site.longitude_deg", "0"),
        ("environment.site.heading_deg", "0"),
        ("descent.settled_model", "\"full\""),
        ("descent.rtol", "1e-10"),
        ("descent.atol", "1e-10"),
        ("descent.history", "\"interval\""),
        ("descent.output_interval_s", "0.01"),
    ])?;
    let earth = spec
        .environment
        .rotating
        .ok_or("sara.toml over wgs84_rotating has no rotating Earth")?;
    let radius = spec.environment.earth_radius_m;
    let omega = earth.omega_rad_s;
    let descent = spec.descent().ok_or("sara.toml has no [descent]")?;
    let initial = descent
        .initial
        .ok_or("sara.toml has no [descent.initial]")?;
    // the risers' attachments behind the CG (at the base unless given)
    let base = spec.platform.length_m - spec.platform.cg_from_nose_m;
    let arm = descent
        .parachutes
        .iter()
        .map(|c| c.attachment.behind_cg_m.unwrap_or(base))
        .fold(0.0, f64::max);
    let run = |w: f64| {
        let mut s = spec.clone();
        let turning = spinning(earth, w);
        s.environment.rotating = Some(turning);
        // the start at rest relative to the Earth (its inertial rate R(q)ᵀ Ω), through the
        // rigid body's own conversions
        let (p, aero) = (Platform::sara(), Aerodynamics::default());
        let m = model(&s.environment, &p, &aero);
        let mut y = m.state_of(&initial);
        let q = RigidState::of(&y).attitude.normalized();
        y[10..13].copy_from_slice(&mat_t_vec(&q.rotation_matrix(), turning.omega));
        let start = m.flight_state(initial.time_s, &y, &initial);
        mission::run_phase(&s, PhaseName::Descent, Some(&start)).map_err(|e| e.to_string())
    };
    let flights = [run(omega)?, run(0.0)?, run(-omega)?];
    let h = &flights[0].history;
    let col = |name| super::phases3d::column(h, name);
    let (t, alt, x, y) = (
        col("t_s")?,
        col("altitude_m")?,
        col("downrange_m")?,
        col("crossrange_m")?,
    );
    let (load, speed) = (col("load_g")?, col("airspeed_m_s")?);
    if t.len() < 2 {
        return Err("the descent's history has fewer than two rows".into());
    }
    let r: Vec<Vec3> = (0..t.len())
        .map(|k| earth.position_m(x[k], y[k], alt[k], radius))
        .collect();
    let lambda: Vec<f64> = load
        .iter()
        .zip(&speed)
        .map(|(n, v)| n * G0_M_S2 / v)
        .collect();
    let site = earth.position_m(0.0, 0.0, 0.0, radius);
    let up = {
        let env = vacuum_over(earth);
        let (p, aero) = (Platform::sara(), Aerodynamics::default());
        model(&env, &p, &aero).local_frame(site).up
    };
    let g_zz = gravity_gradient(&earth, site, [0.0, 0.0, 1.0])[2];
    // the weights of the vertical and horizontal parts of the Coriolis forcing and of the tilt
    let drift = |stride: usize, vertical: f64, horizontal: f64, tilt: f64| {
        let (mut v, mut z, mut lean) = (0.0, 0.0, 0.0f64);
        let rows: Vec<usize> = (0..t.len()).step_by(stride).chain([t.len() - 1]).collect();
        for k in rows.windows(2) {
            let (a, b) = (k[0], k[1]);
            let dt = t[b] - t[a];
            if dt <= 0.0 {
                continue;
            }
            let l = 0.5 * (lambda[a] + lambda[b]);
            let step = sub(r[b], r[a]);
            let rise = scale(up, dot(step, up));
            let coriolis = |d: Vec3| -2.0 * cross(earth.omega, d)[2] / dt;
            let force = vertical * coriolis(rise)
                + horizontal * coriolis(sub(step, rise))
                + tilt * g_zz * z;
            // ∫₀^dt e^(−l s) ds and ∫₀^dt (1 − e^(−l s))/l ds
            let ld = l * dt;
            let (e1, e2) = if ld < 1e-4 {
                (dt * (1.0 - ld / 2.0), dt * dt * (0.5 - ld / 6.0))
            } else {
                (-(-ld).exp_m1() / l, (ld + (-ld).exp_m1()) / (l * l))
            };
            z += v * e1 + force * e2;
            v = v * (-ld).exp() + force * e1;
            lean = lean.max((v / speed[b]).abs());
        }
        (z, lean)
    };
    let g = norm(effective_gravity_m_s2(&earth, site));
    let cos_lat = latitude_deg.to_radians().cos();
    let terminal: f64 = t
        .windows(2)
        .zip(alt.windows(2))
        .filter(|(t, _)| t[1] > t[0])
        .map(|(t, h)| 2.0 * omega * cos_lat * (h[0] - h[1]).powi(2) / ((t[1] - t[0]) * g))
        .sum();
    let end = |i: usize| &flights[i].end;
    let across = |i: usize| {
        let e = end(i);
        earth.position_m(e.downrange_m, e.crossrange_m, e.altitude_m, radius)[2]
    };
    let (full, lean) = drift(1, 1.0, 1.0, 1.0);
    Ok(DescentDrift {
        crossrange_m: [0, 1, 2].map(|i| end(i).crossrange_m),
        across_m: [0, 1, 2].map(across),
        downrange_m: [0, 1, 2].map(|i| end(i).downrange_m),
        predicted_m: full,
        predicted_coarse_m: drift(2, 1.0, 1.0, 1.0).0,
        horizontal_term_m: full - drift(1, 1.0, 0.0, 1.0).0,
        tilt_term_m: full - drift(1, 1.0, 1.0, 0.0).0,
        lean_bound_m: arm * lean,
        terminal_formula_m: -terminal,
        time_s: t[t.len() - 1] - t[0],
    })
}

/// The descent row: sara.toml's no-wind descent from 45° N heading north.
fn descent_coriolis_row() -> Result<Measured, String> {
    let d = descent_coriolis(45.0)?;
    let [plus, still, minus] = d.crossrange_m;
    // the mirror symmetry about the heading plane: −ω_E's flight is +ω_E's mirrored, and
    // without rotation the flight stays in the plane; both to rounding
    let asymmetry = (0.5 * (plus + minus)).abs().max(still.abs());
    if asymmetry.is_nan() || asymmetry > SYMMETRY_M {
        return Err(format!(
            "landings not symmetric about the heading plane: crossrange {plus} m (+ω_E), {still} m (0), {minus} m (−ω_E)"
        ));
    }
    let z = 0.5 * (d.across_m[0] - d.across_m[2]);
    let err = rel(z, d.predicted_m);
    let quadrature = (d.predicted_m - d.predicted_coarse_m).abs();
    let tol = (d.lean_bound_m + quadrature) / d.predicted_m.abs();
    if !tol.is_finite() {
        return Err(format!("no finite tolerance from the fall: {tol}"));
    }
    Ok(Measured {
        reference: format!(
            "{:.4} mm east of the plane (the terminal-speed formula: {:.1} mm); crossrange 0 with Ω = 0, opposite with ±ω_E",
            -d.predicted_m * 1e3,
            -d.terminal_formula_m * 1e3
        ),
        value: format!(
            "{:.4} mm ({err:.1e}); crossrange {plus:.4} m and {minus:.4} m (sum {:.0e} m), {:.0e} m with Ω = 0",
            -z * 1e3,
            plus + minus,
            still.abs()
        ),
        tolerance: format!(
            "{tol:.1e} (the lean of the body across the plane times its riser arm, {:.3} mm; the quadrature, {:.3} mm)",
            d.lean_bound_m * 1e3,
            quadrature * 1e3
        ),
        error: err,
        tolerance_value: tol,
    })
}

/// The largest landing crossrange the mirror symmetry allows, m: the runs' rounding (the
/// frame's pole is in the heading plane to 1e-17).
const SYMMETRY_M: f64 = 1e-9;
