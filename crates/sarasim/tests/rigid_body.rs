//! The rigid body in three dimensions (`dynamics::rigid_body`) against solutions that do not
//! come from it: the torque-free symmetric top (body- and space-cone rates, conserved angular
//! momentum and energy), the asymmetric top of Jacobi's elliptic functions (the
//! intermediate-axis flip and its period, the stable axes' amplitudes), the linear epicyclic
//! theory of a spinning axisymmetric body at frozen dynamic pressure, the planar model as its
//! exact special case, and the quaternion's norm drift.

use sarasim::aero::{Aerodynamics, Linear, PitchDamping, RateConvention, StaticModel, Table};
use sarasim::atmosphere::{AtmosphereModel, Exponential, Us1976};
use sarasim::dynamics::planar::{self, PlanarModel};
use sarasim::dynamics::rigid_body::math::{cross, dot, norm, scale, sub};
use sarasim::dynamics::rigid_body::{
    self, InertiaTensor, N, Quaternion, RigidBodyModel, RigidState, Vec3,
};
use sarasim::dynamics::{FlightDynamics, Loads};
use sarasim::environment::Environment;
use sarasim::gravity::{EarthShape, Gravity};
use sarasim::ode::{self, Direction, Event, EventAction, Method, Options, Output};
use sarasim::scenario::{Override, load_str};
use sarasim::state::FlightState;
use sarasim::validate::rigid_body::{Complex, jacobi, two_modes};
use sarasim::vehicle::Platform;
use sarasim::wind::Wind;
use std::f64::consts::PI;

const SARA: &str = include_str!("../../../scenarios/sara.toml");

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

fn environment(atmosphere: AtmosphereModel, gravity: Gravity, shape: EarthShape) -> Environment {
    Environment {
        atmosphere,
        gravity,
        shape,
        earth_radius_m: 6_371_000.0,
        wind: Wind::None,
        rotating: None,
    }
}

/// No air, no gravity: torque-free motion.
fn free_space() -> Environment {
    environment(
        AtmosphereModel::Vacuum,
        Gravity::constant(0.0),
        EarthShape::Flat,
    )
}

fn linear_aero(axial: Vec<(f64, f64)>, cp_behind_cg_m: f64, l: f64, damping: f64) -> Aerodynamics {
    Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: 1.25,
            cp_behind_cg_m,
            reference_length_m: l,
            axial_vs_mach: axial,
        }),
        damping: PitchDamping::Constant(damping),
        activation_altitude_m: 100e3,
    }
}

fn tight() -> Options {
    Options {
        rtol: 1e-12,
        atol: 1e-12,
        method: Method::Dop853,
        ..Options::default()
    }
}

/// Integrates the model from `y0` over [0, t_end], calling `sample` every `dt` s.
fn fly(
    model: &RigidBodyModel<'_>,
    y0: [f64; N],
    t_end: f64,
    options: &Options,
    dt: f64,
    mut sample: impl FnMut(f64, &[f64; N]),
) -> [f64; N] {
    ode::integrate(
        |_t, y: &[f64; N], dy: &mut [f64; N]| {
            model.derivatives_with(y, &Loads::default(), dy);
        },
        0.0,
        y0,
        t_end,
        ode::no_events(),
        options,
        Output::Interval(dt),
        |t, y| sample(t, y),
    )
    .expect("integration")
    .y
}

fn state(attitude: Quaternion, rate_rad_s: Vec3) -> [f64; N] {
    RigidState {
        position_m: [0.0; 3],
        velocity_m_s: [0.0; 3],
        attitude,
        rate_rad_s,
    }
    .to_array()
}

/// The planar-configuration state at `altitude_m`, moving at `speed_m_s` along the path
/// angle `flight_path_rad`, pitched at `pitch_rad`, pitching at `pitch_rate_rad_s`.
fn planar_start(
    model: &RigidBodyModel<'_>,
    altitude_m: f64,
    downrange_m: f64,
    speed_m_s: f64,
    flight_path_rad: f64,
    pitch_rad: f64,
    pitch_rate_rad_s: f64,
) -> [f64; N] {
    model.state_of(&FlightState {
        altitude_m,
        downrange_m,
        velocity_m_s: speed_m_s,
        flight_path_angle_rad: flight_path_rad,
        pitch_rad,
        pitch_rate_rad_s,
        ..FlightState::default()
    })
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The unwrapped angle of `(x, y)` continued from `previous`.
fn unwrap(previous: f64, x: f64, y: f64) -> f64 {
    let a = y.atan2(x);
    previous + sarasim::state::wrap_angle(a - previous)
}

#[test]
fn torque_free_symmetric_top_cones_at_the_body_and_space_cone_rates_conserving_h_and_t() {
    // Landau & Lifshitz §33: I = diag(I_a, I_t, I_t), ω = (ω_a, ω_t cos λt, ω_t sin λt) with
    // λ = (I_a − I_t) ω_a / I_t; the axis turns about H at Ω_p = |H| / I_t, at the constant
    // nutation angle atan(I_t ω_t / (I_a ω_a)).
    let env = free_space();
    let p = Platform::sara();
    let aero = Aerodynamics::default();
    let (ia, it, wa, wt) = (40.0, 60.0, 2.0, 0.5);
    let model = RigidBodyModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        inertia: InertiaTensor::axisymmetric(ia, it).unwrap(),
        ground_altitude_m: 0.0,
    };
    let q0 = Quaternion::from_axis_angle([0.6, 0.0, 0.8], 0.7);
    let y0 = state(q0, [wa, wt, 0.0]);
    let h0 = model.angular_momentum_inertial(&y0);
    let t0 = model.rotational_energy_j(&y0);
    let h_hat = scale(h0, 1.0 / norm(h0));
    // a fixed basis of the plane normal to H
    let e1 = {
        let c = cross(h_hat, [1.0, 0.0, 0.0]);
        scale(c, 1.0 / norm(c))
    };
    let e2 = cross(h_hat, e1);
    let nutation = (it * wt / (ia * wa)).atan();
    let (mut worst_h, mut worst_t, mut worst_nutation) = (0.0f64, 0.0f64, 0.0f64);
    let axis0 = model.axis_inertial(&y0);
    let space_phase0 = dot(axis0, e2).atan2(dot(axis0, e1));
    let (mut body_phase, mut space_phase) = (0.0, space_phase0);
    let t_end = 1000.0;
    let y = fly(&model, y0, t_end, &tight(), 0.05, |_t, y| {
        let h = model.angular_momentum_inertial(y);
        worst_h = worst_h.max(norm(sub(h, h0)) / norm(h0));
        worst_t = worst_t.max(rel(model.rotational_energy_j(y), t0));
        let w = RigidState::of(y).rate_rad_s;
        body_phase = unwrap(body_phase, w[1], w[2]);
        let axis = model.axis_inertial(y);
        worst_nutation = worst_nutation.max((dot(axis, h_hat).acos() - nutation).abs());
        space_phase = unwrap(space_phase, dot(axis, e1), dot(axis, e2));
    });
    let space_phase = space_phase - space_phase0;
    let lambda = (ia - it) * wa / it;
    let omega_p = norm(h0) / it;
    let body_rate = body_phase / t_end;
    let space_rate = space_phase / t_end;
    assert!(worst_h < 1e-9, "|ΔH|/|H| = {worst_h:e}");
    assert!(worst_t < 1e-9, "ΔT/T = {worst_t:e}");
    assert!(
        worst_nutation < 1e-9,
        "nutation angle drifts by {worst_nutation:e} rad"
    );
    assert!(rel(body_rate, lambda) < 1e-9, "λ = {body_rate} vs {lambda}");
    assert!(
        rel(space_rate, omega_p) < 1e-9,
        "Ω_p = {space_rate} vs {omega_p}"
    );
    // the spin is constant
    assert!((RigidState::of(&y).rate_rad_s[0] - wa).abs() < 1e-12);
    assert!((lambda + 2.0 / 3.0).abs() < 1e-15 && (omega_p - 1.424_001).abs() < 1e-6);
}

/// Times where body rate component `k` crosses zero, and the largest |ω_j| reached.
fn crossings(i: [f64; 3], w0: [f64; 3], k: usize, t_end: f64) -> (Vec<f64>, [f64; 3]) {
    let env = free_space();
    let p = Platform::sara();
    let aero = Aerodynamics::default();
    let model = RigidBodyModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        inertia: InertiaTensor::new(i, [0.0; 3]).unwrap(),
        ground_altitude_m: 0.0,
    };
    let g = move |_t: f64, y: &[f64; N]| y[rigid_body::idx::RATE + k];
    let events = [Event {
        name: "zero",
        function: &g,
        direction: Direction::Both,
        action: EventAction::Record,
    }];
    let mut peak = [0.0f64; 3];
    let sol = ode::integrate(
        |_t, y: &[f64; N], dy: &mut [f64; N]| {
            model.derivatives_with(y, &Loads::default(), dy);
        },
        0.0,
        state(Quaternion::IDENTITY, w0),
        t_end,
        &events,
        &Options {
            event_tolerance_s: 1e-12,
            ..tight()
        },
        Output::Interval(1e-3),
        |_t, y| {
            let w = RigidState::of(y).rate_rad_s;
            for j in 0..3 {
                peak[j] = peak[j].max(w[j].abs());
            }
        },
    )
    .unwrap();
    (sol.events.iter().map(|e| e.t).collect(), peak)
}

#[test]
fn intermediate_axis_flips_with_the_elliptic_half_period_and_the_other_axes_are_stable() {
    let i = [1.0, 2.0, 3.0];
    let eps = 1e-2;
    // about the intermediate axis: ω2 reverses every half period of sn (Dzhanibekov)
    let w0 = [eps, 1.0, eps];
    let (period, amp) = jacobi(i, w0);
    let (t, peak) = crossings(i, w0, 1, 120.0);
    assert!(t.len() >= 5, "{} flips", t.len());
    for pair in t.windows(2) {
        let interval = pair[1] - pair[0];
        assert!(
            rel(interval, period / 2.0) < 1e-8,
            "flip interval {interval} s vs T/2 = {} s",
            period / 2.0
        );
    }
    // the flip is whole: ω2 goes from +1 to −1
    assert!(rel(peak[1], amp[1]) < 1e-6 && peak[1] > 0.99);
    assert!(
        (period / 2.0 - 19.552_867).abs() < 1e-6,
        "T/2 = {}",
        period / 2.0
    );
    // about the smallest and the largest axes: the other components oscillate within the
    // elliptic amplitudes (O(ε)), with the same kind of period, and the spin stays
    for (w0, spin, other) in [([1.0, eps, eps], 0, 1), ([eps, eps, 1.0], 2, 1)] {
        let (period, amp) = jacobi(i, w0);
        let (t, peak) = crossings(i, w0, other, 60.0);
        for j in 0..3 {
            assert!(
                peak[j] <= amp[j] * (1.0 + 1e-9),
                "|ω{j}| {} > {}",
                peak[j],
                amp[j]
            );
            assert!(
                peak[j] >= amp[j] * (1.0 - 1e-6),
                "|ω{j}| {} < {}",
                peak[j],
                amp[j]
            );
        }
        assert!(amp[other] < 3.0 * eps && amp[spin] > 0.99);
        for pair in t.windows(2) {
            assert!(rel(pair[1] - pair[0], period / 2.0) < 1e-8);
        }
    }
}

#[test]
fn spinning_body_at_frozen_dynamic_pressure_has_the_epicyclic_frequencies_and_damping() {
    // Linear theory (McCoy, Modern Exterior Ballistics, ch. 9; Murphy, BRL 1216): the complex
    // angle of attack ξ = ((v + i w)/V) e^{i p t} in the non-rolling frame obeys
    // ξ̈ + (a − c − iν) ξ̇ − (b + a c + iν a) ξ = 0 with a = q̄ S C_Nα/(m V),
    // b = q̄ S l C_mα / I_t, c = q̄ S l² C_mq/(2 V I_t) (C_mq per q l/(2V)), ν = I_a p / I_t.
    // Its modes turn at ω_F,S = ½ [ν ± √(ν² − 4b)] (McCoy's (P ± √(P² − 4M))/2 in time) and
    // decay at λ_F,S = −½ [(a − c) ∓ ν (a + c)/√(ν² − 4b)]. Frozen q̄: no gravity, C_A = 0,
    // constant density, flat Earth.
    let (m, l, s, ia, it, rho, v) = (290.0, 1.0, PI / 4.0, 30.0, 60.0, 0.4, 200.0);
    let (cn_alpha, cm_alpha) = (1.25, -0.45);
    let env = environment(
        AtmosphereModel::Exponential(Exponential::new(rho, 0.0, 0.0).with_temperature_k(288.15)),
        Gravity::constant(0.0),
        EarthShape::Flat,
    );
    let platform = Platform {
        mass_kg: m,
        reference_length_m: l,
        reference_area_m2: s,
        ..Platform::sara()
    };
    for (c_mq_nasa, spin) in [(-0.5, 0.0), (-0.5, 0.5), (-0.5, 3.0), (0.0, 3.0)] {
        let aero = Aerodynamics {
            model: StaticModel::Linear(Linear {
                normal_slope_per_rad: cn_alpha,
                cp_behind_cg_m: -cm_alpha * l / cn_alpha,
                reference_length_m: l,
                axial_vs_mach: vec![(0.0, 0.0)],
            }),
            damping: PitchDamping::constant(c_mq_nasa, RateConvention::Nasa),
            activation_altitude_m: 100e3,
        };
        let model = RigidBodyModel {
            environment: &env,
            platform: &platform,
            aero: &aero,
            inertia: InertiaTensor::axisymmetric(ia, it).unwrap(),
            ground_altitude_m: 0.0,
        };
        let alpha0 = 0.2f64.to_radians();
        let mut y0 = planar_start(&model, 0.0, 0.0, v, 0.0, alpha0, 0.0);
        y0[rigid_body::idx::RATE] = spin;
        let dt = 0.01;
        let mut xi = Vec::new();
        fly(&model, y0, 20.0, &tight(), dt, |t, y| {
            let a = model.aero_state_at(y);
            let [_, bv, bw] = a.air_velocity_body_m_s;
            let (sp, cp) = (spin * t).sin_cos();
            let z = Complex(bv / a.airspeed_m_s, bw / a.airspeed_m_s).times(Complex(cp, sp));
            xi.push(z);
        });
        let q = 0.5 * rho * v * v;
        let a = q * s * cn_alpha / (m * v);
        let b = q * s * l * cm_alpha / it;
        let c = q * s * l * l * c_mq_nasa / (2.0 * v * it);
        let nu = ia * spin / it;
        let root = (nu * nu - 4.0 * b).sqrt();
        let freq = [0.5 * (nu + root), 0.5 * (nu - root)];
        let decay = [
            -0.5 * ((a - c) - nu * (a + c) / root),
            -0.5 * ((a - c) + nu * (a + c) / root),
        ];
        let mut fit = two_modes(&xi, dt);
        fit.sort_by(|x, y| y.1.total_cmp(&x.1));
        for k in 0..2 {
            assert!(
                rel(fit[k].1, freq[k]) < 1e-3,
                "p = {spin}: mode {k} turns at {} rad/s, theory {}",
                fit[k].1,
                freq[k]
            );
            assert!(
                (fit[k].0 - decay[k]).abs() < 1e-3 * decay[k].abs().max(a),
                "p = {spin}, C_mq = {c_mq_nasa}: mode {k} decays at {} 1/s, theory {}",
                fit[k].0,
                decay[k]
            );
        }
    }
}

fn entry_platform_and_aero() -> (Platform, Aerodynamics) {
    (
        Platform::sara(),
        linear_aero(
            vec![(0.0, 0.55), (1.0, 0.85), (2.0, 0.75), (10.0, 0.6)],
            0.363,
            1.75,
            -0.1,
        ),
    )
}

#[test]
fn in_the_pitch_plane_the_rigid_body_has_the_planar_models_derivatives_for_every_aero_model() {
    let table = Table::from_csv_str(
        "alpha_deg,mach,c_a,c_n,c_m\n0,0,0.6,0,0\n90,0,0.2,1.1,-0.3\n180,0,-0.5,0,0\n\
         0,5,0.9,0,0\n90,5,0.3,1.4,-0.35\n180,5,-0.6,0,0\n",
    )
    .unwrap();
    let (p, linear) = entry_platform_and_aero();
    let tabulated = Aerodynamics {
        model: StaticModel::Table(table),
        ..linear.clone()
    };
    // the bundled scenario's modified Newtonian switch (with its forward CG)
    let overrides: Vec<Override> = ["aero.model=newtonian", "platform.cg_from_nose_m=0.2"]
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    let newtonian = load_str(SARA, "sara.toml", &overrides)
        .unwrap()
        .spec
        .aero
        .unwrap();
    assert!(matches!(newtonian.model, StaticModel::Newtonian(_)));
    for shape in [EarthShape::Spherical, EarthShape::Flat] {
        let env = environment(AtmosphereModel::Us1976(Us1976), Gravity::default(), shape);
        for aero in [&linear, &tabulated, &newtonian] {
            let planar = PlanarModel {
                environment: &env,
                platform: &p,
                aero,
                ground_altitude_m: 0.0,
            };
            let rigid = RigidBodyModel {
                environment: &env,
                platform: &p,
                aero,
                inertia: InertiaTensor::axisymmetric(60.0, p.pitch_inertia_kg_m2).unwrap(),
                ground_altitude_m: 0.0,
            };
            for k in 0..100 {
                let f = k as f64;
                let start = FlightState {
                    altitude_m: 1000.0 + 700.0 * f,
                    downrange_m: 3000.0 * f,
                    velocity_m_s: 50.0 + 30.0 * f,
                    flight_path_angle_rad: -1.4 * (0.37 * f).cos(),
                    pitch_rad: 4.0 * (0.73 * f).sin(),
                    pitch_rate_rad_s: (0.29 * f).cos(),
                    ..FlightState::default()
                };
                let loads = Loads::pitch_plane(30.0 * (0.1 * f).sin(), -20.0, 3.0);
                let yp = planar.state_of(&start);
                let yr = rigid.state_of(&start);
                let mut dp = [0.0; planar::N];
                let mut dr = [0.0; N];
                let ap = planar.air_data_and_derivatives(&yp, &loads, &mut dp);
                let ar = rigid.air_data_and_derivatives(&yr, &loads, &mut dr);
                let s = RigidState::of(&yr);
                let frame = rigid.local_frame(s.position_m);
                let acc = [dr[3], dr[4], dr[5]];
                // to rounding on the size of the terms summed (g ≈ 10 m/s², u²/r, the
                // aerodynamic acceleration), not of their sum
                let close = |x: f64, y: f64, what: &str| {
                    assert!(
                        (x - y).abs() <= 1e-12 * y.abs().max(10.0),
                        "{shape:?} state {k}: {what} {x} vs {y}"
                    );
                };
                // planar du/dt and dw/dt are the inertial acceleration along d̂ and û less the
                // turning of the local frame (u w / r, −u² / r), zero on the flat Earth
                let (u, w) = (yp[planar::idx::U], yp[planar::idx::W]);
                let curv = match shape {
                    EarthShape::Spherical => 1.0 / (6_371_000.0 + start.altitude_m),
                    EarthShape::Flat => 0.0,
                };
                close(
                    dot(acc, frame.downrange) - u * w * curv,
                    dp[planar::idx::U],
                    "du/dt",
                );
                close(
                    dot(acc, frame.up) + u * u * curv,
                    dp[planar::idx::W],
                    "dw/dt",
                );
                assert!(dot(acc, frame.crossrange).abs() < 1e-12, "out of plane");
                close(dr[11], dp[planar::idx::OMEGA], "dω/dt");
                assert!(dr[10].abs() < 1e-15 && dr[12].abs() < 1e-12);
                close(ar.alpha_rad, ap.alpha_rad, "α");
                close(ar.beta_rad, 0.0, "β");
                close(ar.airspeed_m_s, ap.airspeed_m_s, "V");
                close(ar.mach, ap.mach, "Mach");
                close(ar.axial_load_g, ap.axial_load_g, "axial load");
                close(
                    ar.lateral_load_g.abs(),
                    ap.lateral_load_g.abs(),
                    "lateral load",
                );
                if ap.flight_path_rad.abs() <= PI / 2.0 {
                    close(ar.flight_path_rad, ap.flight_path_rad, "γ");
                }
                close(
                    rigid.angle_of_attack_rate_rad_s(&yr, &dr),
                    planar.angle_of_attack_rate_rad_s(&yp, &dp),
                    "dα/dt",
                );
                // the hand-over state round-trips (pitch wrapped)
                let back = rigid.flight_state(0.0, &yr, &start);
                close(back.altitude_m, start.altitude_m, "altitude");
                close(back.downrange_m, start.downrange_m, "downrange");
                close(
                    sarasim::state::wrap_angle(back.pitch_rad - start.pitch_rad),
                    0.0,
                    "pitch",
                );
            }
        }
    }
}

/// The entry-like planar-limit flight: from 80 km at 2300 m/s, 75° down, 5° off the path,
/// pitching at 0.05 rad/s, to 20 km.
fn fly_to_20_km<const M: usize>(
    model: &impl FlightDynamics<M>,
    start: &FlightState,
) -> (f64, FlightState, f64) {
    let ground = |_t: f64, y: &[f64; M]| model.altitude_m(y) - 20e3;
    let events = [Event {
        name: "20 km",
        function: &ground,
        direction: Direction::Falling,
        action: EventAction::Stop,
    }];
    let sol = ode::integrate(
        |_t, y: &[f64; M], dy: &mut [f64; M]| model.derivatives(y, &Loads::default(), dy),
        0.0,
        model.state_of(start),
        200.0,
        &events,
        &Options {
            event_tolerance_s: 1e-12,
            ..tight()
        },
        Output::None,
        |_, _| {},
    )
    .unwrap();
    let alpha = model.air_data(&sol.y).alpha_rad;
    (sol.t, model.flight_state(sol.t, &sol.y, start), alpha)
}

#[test]
fn entry_in_the_pitch_plane_flies_as_the_planar_model_to_the_integrator_tolerance() {
    let (p, aero) = entry_platform_and_aero();
    let start = FlightState {
        altitude_m: 80e3,
        velocity_m_s: 2300.0,
        flight_path_angle_rad: -75f64.to_radians(),
        pitch_rad: -70f64.to_radians(),
        pitch_rate_rad_s: 0.05,
        ..FlightState::default()
    };
    for shape in [EarthShape::Spherical, EarthShape::Flat] {
        let env = environment(AtmosphereModel::Us1976(Us1976), Gravity::default(), shape);
        let planar = PlanarModel {
            environment: &env,
            platform: &p,
            aero: &aero,
            ground_altitude_m: 0.0,
        };
        let rigid = RigidBodyModel {
            environment: &env,
            platform: &p,
            aero: &aero,
            inertia: InertiaTensor::axisymmetric(60.0, p.pitch_inertia_kg_m2).unwrap(),
            ground_altitude_m: 0.0,
        };
        let (tp, sp, ap) = fly_to_20_km(&planar, &start);
        let (tr, sr, ar) = fly_to_20_km(&rigid, &start);
        let pairs = [
            ("time to 20 km", tr, tp),
            ("downrange", sr.downrange_m, sp.downrange_m),
            ("speed", sr.velocity_m_s, sp.velocity_m_s),
            (
                "flight path",
                sr.flight_path_angle_rad,
                sp.flight_path_angle_rad,
            ),
        ];
        for (what, r, q) in pairs {
            assert!(
                rel(r, q) < 1e-9,
                "{shape:?}: {what} {r} vs {q} ({:e})",
                rel(r, q)
            );
        }
        // angles and rates that pass through zero: absolute, against the oscillation's size
        let angles = [
            (
                "pitch",
                sarasim::state::wrap_angle(sr.pitch_rad - sp.pitch_rad),
                1.0,
            ),
            ("angle of attack", ar - ap, 1.0),
            ("pitch rate", sr.pitch_rate_rad_s - sp.pitch_rate_rad_s, 1.0),
        ];
        for (what, d, scale) in angles {
            assert!(d.abs() < 1e-9 * scale, "{shape:?}: {what} differs by {d:e}");
        }
        assert!(
            (sr.crossrange_m).abs() < 1e-6,
            "crossrange {}",
            sr.crossrange_m
        );
    }
}

#[test]
fn rolling_an_axisymmetric_body_about_its_axis_leaves_the_inertial_loads_unchanged() {
    // Axisymmetry in α_t and φ_a: the aerodynamic force and moment depend only on the axis,
    // the air velocity and the transverse rate, not on where y_B and z_B point.
    let env = environment(
        AtmosphereModel::Us1976(Us1976),
        Gravity::default(),
        EarthShape::Spherical,
    );
    let (p, aero) = entry_platform_and_aero();
    let model = RigidBodyModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        inertia: InertiaTensor::axisymmetric(60.0, 225.0).unwrap(),
        ground_altitude_m: 0.0,
    };
    let mut y = planar_start(&model, 30e3, 1e4, 900.0, -1.0, -0.6, 0.3);
    // a sideslip and a yaw rate: tilt the attitude about the local up axis, add r
    let s = RigidState::of(&y);
    let frame = model.local_frame(s.position_m);
    let tilted = Quaternion::from_axis_angle(frame.up, 0.4) * s.attitude;
    y[6..10].copy_from_slice(&tilted.to_array());
    y[12] = -0.2;
    let loads_inertial = |y: &[f64; N]| {
        let mut dy = [0.0; N];
        let a = model.derivatives_with(y, &Loads::default(), &mut dy);
        let r = RigidState::of(y).attitude.rotation_matrix();
        let to_i = |v: Vec3| sarasim::dynamics::rigid_body::math::mat_vec(&r, v);
        (to_i(a.force_body_n), to_i(a.moment_body_n_m), a)
    };
    let (f0, m0, a0) = loads_inertial(&y);
    assert!(a0.aero_roll_rad().abs() > 0.1, "a sideslipped state");
    // the normal force lies in the plane of the axis and the air velocity
    let s = RigidState::of(&y);
    let plane_normal = cross(model.axis_inertial(&y), s.velocity_m_s);
    assert!(dot(f0, plane_normal).abs() < 1e-9 * norm(f0) * norm(plane_normal));
    for roll in [0.3, 1.7, -2.9, PI] {
        let q = s.attitude * Quaternion::from_axis_angle([1.0, 0.0, 0.0], roll);
        let mut yr = y;
        yr[6..10].copy_from_slice(&q.to_array());
        // the same inertial rate in the rolled axes: ω' = R_xᵀ ω
        let (sr, cr) = roll.sin_cos();
        let w = s.rate_rad_s;
        yr[10..13].copy_from_slice(&[w[0], cr * w[1] + sr * w[2], -sr * w[1] + cr * w[2]]);
        let (f, m, a) = loads_inertial(&yr);
        assert!(norm(sub(f, f0)) < 1e-10 * norm(f0), "roll {roll}: force");
        assert!(norm(sub(m, m0)) < 1e-10 * norm(m0), "roll {roll}: moment");
        assert!((a.total_alpha_rad - a0.total_alpha_rad).abs() < 1e-12);
    }
}

#[test]
fn products_of_inertia_give_the_motion_of_the_principal_body_seen_in_rotated_axes() {
    // I = Q D Qᵀ with D = diag(100, 120, 150): the body rate in these axes is Q ω_D(t), H and
    // T are those of the principal body.
    let q_rot = Quaternion::from_axis_angle([0.48, 0.6, 0.64], 0.5);
    let rq = q_rot.rotation_matrix();
    let d = [100.0, 120.0, 150.0];
    let mut full = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            full[i][j] = (0..3).map(|k| rq[i][k] * d[k] * rq[j][k]).sum();
        }
    }
    let tensor = InertiaTensor::new(
        [full[0][0], full[1][1], full[2][2]],
        [-full[0][1], -full[0][2], -full[1][2]],
    )
    .unwrap();
    let env = free_space();
    let p = Platform::sara();
    let aero = Aerodynamics::default();
    let principal = RigidBodyModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        inertia: InertiaTensor::new(d, [0.0; 3]).unwrap(),
        ground_altitude_m: 0.0,
    };
    let rotated = RigidBodyModel {
        inertia: tensor,
        ..principal
    };
    let w_d = [0.3, 2.0, 0.01];
    let w_full = sarasim::dynamics::rigid_body::math::mat_vec(&rq, w_d);
    // the rotated body's axes are the principal axes turned by Q: attitude q ⊗ Q*
    let y_d = fly(
        &principal,
        state(Quaternion::IDENTITY, w_d),
        100.0,
        &tight(),
        1.0,
        |_, _| {},
    );
    let y_f = fly(
        &rotated,
        state(q_rot.conjugate(), w_full),
        100.0,
        &tight(),
        1.0,
        |_, _| {},
    );
    let expected =
        sarasim::dynamics::rigid_body::math::mat_vec(&rq, RigidState::of(&y_d).rate_rad_s);
    let got = RigidState::of(&y_f).rate_rad_s;
    assert!(norm(sub(got, expected)) < 1e-8, "{got:?} vs {expected:?}");
    let h_d = principal.angular_momentum_inertial(&y_d);
    let h_f = rotated.angular_momentum_inertial(&y_f);
    assert!(norm(sub(h_d, h_f)) < 1e-9 * norm(h_d));
}

#[test]
fn quaternion_norm_drifts_less_than_the_tolerance_times_the_angle_turned_and_never_enters_the_physics()
 {
    // An asymmetric body tumbling at 2 rad/s for 1000 s (about 2000 rad turned), without
    // renormalising: the exact flow keeps |q|, so ||q| − 1| is the integrator's error only,
    // bounded by rtol × ∫|ω| dt at the phases' default tolerances (DOPRI5, 1e-9) and at tight
    // ones (DOP853, 1e-12).
    let env = free_space();
    let p = Platform::sara();
    let aero = Aerodynamics::default();
    let model = RigidBodyModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        inertia: InertiaTensor::new([100.0, 120.0, 150.0], [0.0; 3]).unwrap(),
        ground_altitude_m: 0.0,
    };
    for options in [Options::default(), tight()] {
        let (mut worst, mut turned, mut last_t) = (0.0f64, 0.0, 0.0);
        fly(
            &model,
            state(Quaternion::IDENTITY, [0.3, 2.0, 0.01]),
            1000.0,
            &options,
            0.01,
            |t, y| {
                let s = RigidState::of(y);
                worst = worst.max((s.attitude.norm() - 1.0).abs());
                turned += norm(s.rate_rad_s) * (t - last_t);
                last_t = t;
            },
        );
        let bound = options.rtol * turned;
        eprintln!(
            "rtol {:e}: ||q| − 1| up to {worst:e} over {turned:.0} rad (bound {bound:e})",
            options.rtol
        );
        assert!(
            worst < bound,
            "||q| − 1| reached {worst:e}, bound {bound:e}"
        );
    }
    // scaling q scales dq/dt and changes nothing else
    let env = environment(
        AtmosphereModel::Us1976(Us1976),
        Gravity::default(),
        EarthShape::Spherical,
    );
    let (p, aero) = entry_platform_and_aero();
    let model = RigidBodyModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        inertia: InertiaTensor::new([60.0, 225.0, 230.0], [1.0, -2.0, 0.5]).unwrap(),
        ground_altitude_m: 0.0,
    };
    let y = planar_start(&model, 30e3, 0.0, 900.0, -1.0, -0.6, 0.3);
    let mut scaled = y;
    for c in &mut scaled[6..10] {
        *c *= 1.001;
    }
    let (mut a, mut b) = ([0.0; N], [0.0; N]);
    model.derivatives_with(&y, &Loads::default(), &mut a);
    model.derivatives_with(&scaled, &Loads::default(), &mut b);
    for i in 0..N {
        let k = if (6..10).contains(&i) { 1.001 } else { 1.0 };
        assert!(
            (b[i] - k * a[i]).abs() <= 1e-12 * a[i].abs().max(1e-9),
            "component {i}"
        );
    }
}

#[test]
fn derivative_evaluations_allocate_nothing() {
    let env = environment(
        AtmosphereModel::Us1976(Us1976),
        Gravity::default(),
        EarthShape::Spherical,
    );
    let (p, aero) = entry_platform_and_aero();
    let model = RigidBodyModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        inertia: InertiaTensor::axisymmetric(60.0, 225.0).unwrap(),
        ground_altitude_m: 0.0,
    };
    let y = planar_start(&model, 30e3, 0.0, 900.0, -1.0, -0.6, 0.3);
    let mut dy = [0.0; N];
    let mut sink = 0.0;
    model.derivatives(&y, &Loads::default(), &mut dy);
    let before = allocations();
    for k in 0..10_000 {
        let mut z = y;
        z[12] = 1e-4 * k as f64;
        let a = model.air_data_and_derivatives(&z, &Loads::default(), &mut dy);
        sink += dy[11] + a.alpha_rad + model.kinematics(&z).pitch_rad;
    }
    let after = allocations();
    assert_eq!(after - before, 0, "{} allocations", after - before);
    assert!(sink.is_finite());
}
