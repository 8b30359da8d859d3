//! Unit tests of the planar rigid body: analytic flights (vacuum parabola, straight line over
//! a sphere), the paper's eqs 13-15 and 18, lift, the α wrap and the linear fast path.

use super::*;
use crate::aero::{Linear, PitchDamping, StaticModel};
use crate::atmosphere::{AtmosphereModel, Exponential};
use crate::gravity::Gravity;
use crate::wind::Wind;
use std::f64::consts::PI;

const R_E: f64 = 6_371_000.0;

fn environment(atmosphere: AtmosphereModel, g: f64, shape: EarthShape) -> Environment {
    Environment {
        atmosphere,
        gravity: Gravity::Constant { g_m_s2: g },
        shape,
        earth_radius_m: R_E,
        wind: Wind::None,
        rotating: None,
    }
}

fn exponential() -> AtmosphereModel {
    AtmosphereModel::Exponential(Exponential::new(1.966e-3, 45e3, 1.0 / 7000.0))
}

fn platform() -> Platform {
    Platform {
        mass_kg: 215.0,
        pitch_inertia_kg_m2: 225.0,
        radius_m: 0.5,
        length_m: 1.75,
        reference_length_m: 1.75,
        reference_area_m2: PI * 0.25,
        cg_from_nose_m: 0.9,
        nose_radius_m: 0.25,
        experiment_distance_m: 0.4,
        roll_inertia_kg_m2: 26.875,
        inertia_products_kg_m2: [0.0; 3],
        cg_offset_m: [0.0; 2],
    }
}

fn linear_aero(axial: f64, damping: f64) -> Aerodynamics {
    Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: 1.25,
            cp_behind_cg_m: 0.363,
            reference_length_m: 1.75,
            axial_vs_mach: vec![(0.0, axial)],
        }),
        damping: PitchDamping::Constant(damping),
        activation_altitude_m: 100e3,
    }
}

/// Classical RK4 with a fixed step, written here so that these tests do not depend on the
/// `ode` module.
fn rk4(model: &PlanarModel<'_>, mut y: [f64; N], dt: f64, steps: usize) -> [f64; N] {
    let f = |y: &[f64; N]| {
        let mut d = [0.0; N];
        FlightDynamics::derivatives(model, y, &Loads::default(), &mut d);
        d
    };
    let add = |y: &[f64; N], k: &[f64; N], s: f64| {
        let mut o = *y;
        for i in 0..N {
            o[i] += s * k[i];
        }
        o
    };
    for _ in 0..steps {
        let k1 = f(&y);
        let k2 = f(&add(&y, &k1, dt / 2.0));
        let k3 = f(&add(&y, &k2, dt / 2.0));
        let k4 = f(&add(&y, &k3, dt));
        for i in 0..N {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    y
}

#[test]
fn flat_earth_vacuum_flight_is_a_parabola_with_constant_spin() {
    let env = environment(AtmosphereModel::Vacuum, 9.81, EarthShape::Flat);
    let p = platform();
    let aero = linear_aero(1.0, -0.1);
    let model = PlanarModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        ground_altitude_m: 0.0,
    };
    let y0 = [10.0, 125e3, 300.0, 1500.0, 1.2, 0.0153];
    let t = 200.0;
    let y = rk4(&model, y0, 0.5, 400);
    // RK4 integrates a quadratic in t exactly (to rounding).
    assert!((y[idx::X] - (10.0 + 300.0 * t)).abs() < 1e-8);
    assert!((y[idx::H] - (125e3 + 1500.0 * t - 0.5 * 9.81 * t * t)).abs() < 1e-7);
    assert!((y[idx::U] - 300.0).abs() < 1e-12);
    assert!((y[idx::W] - (1500.0 - 9.81 * t)).abs() < 1e-9);
    assert!((y[idx::THETA] - (1.2 + 0.0153 * t)).abs() < 1e-12);
    assert!((y[idx::OMEGA] - 0.0153).abs() < 1e-15);
}

#[test]
fn straight_line_in_vacuum_over_a_sphere_keeps_the_angle_of_attack() {
    // No gravity, no air: the platform flies a straight line in inertial space with a fixed
    // attitude. Over a spherical Earth the local horizontal turns by φ = atan(V t / r0), so
    // the altitude grows as √(r0² + (V t)²) − R_E, the path angle and the pitch both rise by φ
    // and the angle of attack stays fixed. This pins the sign of the u/r terms.
    let env = environment(AtmosphereModel::Vacuum, 0.0, EarthShape::Spherical);
    let p = platform();
    let aero = linear_aero(1.0, 0.0);
    let model = PlanarModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        ground_altitude_m: 0.0,
    };
    let (h0, v, alpha0) = (120e3, 2000.0, 0.7);
    let y0 = [0.0, h0, v, 0.0, alpha0, 0.0];
    let t = 300.0;
    let y = rk4(&model, y0, 0.05, 6000);
    let r0 = R_E + h0;
    let phi = (v * t / r0).atan();
    let h = (r0 * r0 + (v * t) * (v * t)).sqrt() - R_E;
    assert!((y[idx::H] - h).abs() < 1e-6 * h, "h {} vs {h}", y[idx::H]);
    assert!((y[idx::X] - R_E * phi).abs() < 1e-6 * R_E * phi);
    assert!((y[idx::THETA] - (alpha0 + phi)).abs() < 1e-9);
    let d = model.diagnostics(&y);
    assert!((d.flight_path_rad - phi).abs() < 1e-9);
    assert!((d.alpha_rad - alpha0).abs() < 1e-9);
    assert!((d.airspeed_m_s - v).abs() < 1e-6);
}

#[test]
fn without_lift_and_curvature_the_model_is_the_papers_eqs_13_15_18_corrected() {
    // The linear law with C_A0 = C_Nα has C_L = (C_Nα − C_A0) sin α cos α = 0 and
    // C_D = C_Nα at every α, so the translational equations must be exactly eq 13 and the
    // corrected eq 15, and the pitch equation eq 18 (second order, damping on the rate).
    let env = environment(exponential(), 9.81, EarthShape::Flat);
    let p = platform();
    let cd = 1.25;
    let damping = -0.1;
    let aero = linear_aero(cd, damping);
    let model = PlanarModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        ground_altitude_m: 0.0,
    };
    let s = p.reference_area_m2;
    let l = p.reference_length_m;
    let c_m_alpha = 1.25 * 0.363 / 1.75;
    for (h, v, gamma_deg, alpha_deg, omega) in [
        (60e3, 2200.0, -75.0, 10.0, 0.2),
        (40e3, 1500.0, -80.0, 120.0, -1.0),
        (30e3, 900.0, -30.0, -170.0, 3.0),
        (20e3, 400.0, -88.0, 179.9, 0.0153),
    ] {
        let gamma = f64::to_radians(gamma_deg);
        let alpha = f64::to_radians(alpha_deg);
        let y = [
            0.0,
            h,
            v * gamma.cos(),
            v * gamma.sin(),
            gamma + alpha,
            omega,
        ];
        let mut dy = [0.0; N];
        FlightDynamics::derivatives(&model, &y, &Loads::default(), &mut dy);
        let (u, w) = (y[idx::U], y[idx::W]);
        let v_dot = (u * dy[idx::U] + w * dy[idx::W]) / v;
        let gamma_dot = (u * dy[idx::W] - w * dy[idx::U]) / (v * v);
        let q = 0.5 * env.atmosphere.density_kg_m3(h) * v * v;
        let theta_p = -gamma; // the paper's path angle, positive below the horizontal
        let m = p.mass_kg;
        // eq 13: m dV/dt = m g sin θ − C_D S q
        let eq13 = (m * 9.81 * theta_p.sin() - cd * s * q) / m;
        assert!((v_dot - eq13).abs() < 1e-12 * eq13.abs().max(1.0), "eq 13");
        // eq 15 corrected: dθ/dt = +g cos θ / V
        let eq15 = 9.81 * theta_p.cos() / v;
        assert!(
            (-gamma_dot - eq15).abs() < 1e-12 * eq15.abs().max(1e-3),
            "eq 15"
        );
        // eq 18: J d²α/dt² = [C_m(α) + (dC_m/dΩ) Ω] q S l, Ω = ω l / V (eq 19)
        let eq18 = (-c_m_alpha * alpha.sin() + damping * omega * l / v) * q * s * l
            / p.pitch_inertia_kg_m2;
        assert!(
            (dy[idx::OMEGA] - eq18).abs() < 1e-12 * eq18.abs().max(1e-6),
            "eq 18"
        );
        assert!((dy[idx::THETA] - omega).abs() < 1e-15);
    }
}

#[test]
fn lift_turns_the_path_by_cl_q_s_over_m_v() {
    let env = environment(exponential(), 9.81, EarthShape::Flat);
    let p = platform();
    let aero = linear_aero(0.6, 0.0);
    let model = PlanarModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        ground_altitude_m: 0.0,
    };
    let (h, v, gamma, alpha) = (35e3, 1800.0, -1.2_f64, 0.4_f64);
    let y = [0.0, h, v * gamma.cos(), v * gamma.sin(), gamma + alpha, 0.0];
    let mut dy = [0.0; N];
    FlightDynamics::derivatives(&model, &y, &Loads::default(), &mut dy);
    let gamma_dot = (y[idx::U] * dy[idx::W] - y[idx::W] * dy[idx::U]) / (v * v);
    let q = 0.5 * env.atmosphere.density_kg_m3(h) * v * v;
    let c = aero.coefficients(alpha, 0.0);
    let expected =
        c.lift(alpha) * q * p.reference_area_m2 / (p.mass_kg * v) - 9.81 * gamma.cos() / v;
    assert!((gamma_dot - expected).abs() < 1e-12 * expected.abs());
    let v_dot = (y[idx::U] * dy[idx::U] + y[idx::W] * dy[idx::W]) / v;
    let expected_v = -c.drag(alpha) * q * p.reference_area_m2 / p.mass_kg - 9.81 * gamma.sin();
    assert!((v_dot - expected_v).abs() < 1e-12 * expected_v.abs());
    // the α̇ helper agrees with θ̇ − γ̇
    let a_dot = model.angle_of_attack_rate_rad_s(&y, &dy);
    assert!((a_dot - (dy[idx::THETA] - gamma_dot)).abs() < 1e-15);
    // the rates from the diagnostics, extra loads included
    let loads = Loads::pitch_plane(10.0, -20.0, 3.0);
    let mut a = [0.0; N];
    model.rates_from_diagnostics(&y, &model.diagnostics(&y), loads, &mut a);
    // the dynamics seam gives the same numbers: air data and rates from one evaluation
    // bit for bit, the closed-form rates with the loads to rounding, the conversions
    let mut c = [0.0; N];
    let air = FlightDynamics::air_data_and_derivatives(&model, &y, &loads, &mut c);
    assert_eq!(a.map(f64::to_bits), c.map(f64::to_bits));
    let d = model.diagnostics(&y);
    assert_eq!(air, AirData::from_diagnostics(y[idx::H], &d));
    assert_eq!(FlightDynamics::air_data(&model, &y), air);
    assert_eq!(air.beta_rad.to_bits(), 0.0f64.to_bits());
    FlightDynamics::derivatives(&model, &y, &loads, &mut c);
    for (x, z) in a.iter().zip(&c) {
        assert!((x - z).abs() <= 1e-12 * x.abs().max(1.0), "{x} vs {z}");
    }
    let k = FlightDynamics::kinematics(&model, &y);
    assert_eq!(
        k.altitude_m.to_bits(),
        FlightDynamics::altitude_m(&model, &y).to_bits()
    );
    let s = FlightDynamics::flight_state(&model, 3.0, &y, &FlightState::default());
    assert!((s.velocity_m_s - k.speed_m_s).abs() < 1e-12 * k.speed_m_s);
    let back = FlightDynamics::state_of(&model, &s);
    for (x, z) in y.iter().zip(&back) {
        assert!((x - z).abs() <= 1e-12 * x.abs().max(1.0), "{x} vs {z}");
    }
}

#[test]
fn angle_of_attack_wraps_through_plus_minus_180_deg() {
    let env = environment(exponential(), 9.81, EarthShape::Flat);
    let p = platform();
    let aero = linear_aero(0.6, 0.0);
    let model = PlanarModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        ground_altitude_m: 0.0,
    };
    let gamma = -1.3_f64;
    let base = [
        0.0,
        40e3,
        1500.0 * gamma.cos(),
        1500.0 * gamma.sin(),
        0.0,
        0.0,
    ];
    let moment = |theta: f64| {
        let mut y = base;
        y[idx::THETA] = theta;
        let d = model.diagnostics(&y);
        (d.alpha_rad, d.aero_moment_n_m, d.normal_force_n)
    };
    let mut previous: Option<(f64, f64)> = None;
    let n = 4000;
    for i in 0..=n {
        let raw = -3.0 * PI + 6.0 * PI * i as f64 / n as f64;
        let (alpha, m, f_n) = moment(gamma + raw);
        assert!(alpha > -PI && alpha <= PI, "α = {alpha} outside (−π, π]");
        assert!((alpha.sin() - raw.sin()).abs() < 1e-9 && (alpha.cos() - raw.cos()).abs() < 1e-9);
        if let Some((m0, f0)) = previous {
            // moment and normal force are continuous functions of the attitude, also
            // where α jumps from +π to −π
            assert!(
                (m - m0).abs() < 0.01 * 4000.0_f64.max(m.abs()),
                "moment jump at {raw}"
            );
            assert!(
                (f_n - f0).abs() < 0.01 * 4000.0_f64.max(f_n.abs()),
                "force jump at {raw}"
            );
        }
        previous = Some((m, f_n));
    }
    // just either side of base-first flight, the static moment pushes away from α = 180°
    let (a1, m1, _) = moment(gamma + PI - 0.01);
    let (a2, m2, _) = moment(gamma + PI + 0.01);
    assert!(a1 > 0.0 && a2 < 0.0);
    assert!(m1 < 0.0 && m2 > 0.0);
    assert!((m1 + m2).abs() < 1e-9 * m1.abs());
}

#[test]
fn linear_fast_path_equals_the_general_equations() {
    // derivatives() takes the closed-form path for the linear law; diagnostics() +
    // derivatives_from() are the general equations with α from atan2
    use crate::atmosphere::Us1976;
    for atmosphere in [exponential(), AtmosphereModel::Us1976(Us1976)] {
        let env = environment(atmosphere, 9.81, EarthShape::Spherical);
        let p = platform();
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
        let model = PlanarModel {
            environment: &env,
            platform: &p,
            aero: &aero,
            ground_altitude_m: 0.0,
        };
        for k in 0..200 {
            let f = k as f64;
            let y = [
                10.0 * f,
                500.0 * f + 100.0,
                300.0 * (0.37 * f).sin(),
                -1500.0 * (0.11 * f).cos().abs() - 1.0,
                (0.73 * f).sin() * 4.0,
                (0.29 * f).cos(),
            ];
            let mut fast = [0.0; N];
            FlightDynamics::derivatives(&model, &y, &Loads::default(), &mut fast);
            let d = model.diagnostics(&y);
            let mut general = [0.0; N];
            model.rates_from_diagnostics(&y, &d, Loads::default(), &mut general);
            for i in 0..N {
                assert!(
                    (fast[i] - general[i]).abs() < 1e-12 * (general[i].abs() + 1.0),
                    "state {k} component {i}: {} vs {}",
                    fast[i],
                    general[i]
                );
            }
        }
    }
}
