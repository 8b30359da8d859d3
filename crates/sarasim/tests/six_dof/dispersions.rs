//! The 3-D dispersion inputs: the CG's lateral offset from the axis (`platform.cg_offset_m`:
//! the trim angle of attack it gives at frozen dynamic pressure, against the static-moment
//! balance) and the stack's roll rate at release (`separation.roll_rate_rad_s`: angular
//! momentum conserved with it, the spin carried into the coast); both refused under the planar
//! model.

use crate::common::*;
use sarasim::aero::{Aerodynamics, Linear, PitchDamping, RateConvention, StaticModel};
use sarasim::atmosphere::{AtmosphereModel, Exponential};
use sarasim::dynamics::rigid_body::{InertiaTensor, N, RigidBodyModel};
use sarasim::dynamics::{FlightDynamics, Loads, two_body_3d};
use sarasim::environment::Environment;
use sarasim::gravity::{EarthShape, Gravity};
use sarasim::ode::{self, Method, Options, Output};
use sarasim::phase::separation::{self, Integrator, SeparationDynamics3d};
use sarasim::vehicle::Platform;
use sarasim::wind::Wind;

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The root in (0, π/2) of g(α) = C_m(α) l + d C_A(α) by bisection on the model's
/// coefficients: the static-moment balance about a CG a distance d off the axis, the axial
/// force's arm d balancing the moment about the axis point (the normal force, on the axis
/// through that point, has no arm there).
fn trim_alpha(aero: &Aerodynamics, l: f64, d: f64, mach: f64) -> f64 {
    let g = |a: f64| {
        let c = aero.coefficients(a, mach);
        c.moment * l + d * c.axial
    };
    let (mut lo, mut hi) = (1e-9, 1.5);
    assert!(g(lo) > 0.0 && g(hi) < 0.0, "a stable trim in (0, 1.5) rad");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// At frozen dynamic pressure (a 1e9 kg body in level flight through a constant density,
/// no gravity: the speed and path do not change) a CG off the axis by d along body z (or y)
/// trims the body where C_m(α_t) l + d C_A(α_t) = 0, the crossflow in the plane of the
/// offset: the damped oscillation from α = 0 settles there.
#[test]
fn a_cg_off_the_axis_trims_the_body_where_the_static_moments_balance() {
    let (l, s, v, rho) = (1.75, std::f64::consts::PI * 0.25, 300.0, 0.05);
    let env = Environment {
        atmosphere: AtmosphereModel::Exponential(
            Exponential::new(rho, 0.0, 0.0).with_temperature_k(288.15),
        ),
        gravity: Gravity::constant(0.0),
        shape: EarthShape::Flat,
        earth_radius_m: sarasim::gravity::EARTH_RADIUS_M,
        wind: Wind::None,
        rotating: None,
    };
    let (cn_alpha, cm_alpha, c_a) = (1.25, -0.26, 1.3);
    let aero = Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: cn_alpha,
            cp_behind_cg_m: -cm_alpha * l / cn_alpha,
            reference_length_m: l,
            axial_vs_mach: vec![(0.0, c_a)],
        }),
        damping: PitchDamping::constant(-30.0, RateConvention::Nasa),
        activation_altitude_m: 100e3,
    };
    let options = Options {
        rtol: 1e-11,
        atol: 1e-11,
        method: Method::Dop853,
        ..Options::default()
    };
    for (offset, d) in [
        ([0.0, 0.02], 0.02),
        ([-0.03, 0.0], 0.03),
        ([0.0, -0.01], 0.01),
    ] {
        let platform = Platform {
            mass_kg: 1e9,
            reference_length_m: l,
            reference_area_m2: s,
            cg_offset_m: offset,
            ..Platform::sara()
        };
        let model = RigidBodyModel {
            environment: &env,
            platform: &platform,
            aero: &aero,
            inertia: InertiaTensor::axisymmetric(26.875, 225.0).unwrap(),
            ground_altitude_m: 0.0,
        };
        let y0 = model.state_of(&FlightState {
            altitude_m: 10e3,
            velocity_m_s: v,
            ..FlightState::default()
        });
        let sol = ode::integrate(
            |_t, y: &[f64; N], dy: &mut [f64; N]| model.derivatives(y, &Loads::default(), dy),
            0.0,
            y0,
            60.0,
            ode::no_events(),
            &options,
            Output::None,
            |_, _| {},
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let a = model.aero_state_at(&sol.y);
        let expected = trim_alpha(&aero, l, d, a.mach);
        let got = a.total_alpha_rad;
        // the crossflow (v, w) points along the offset (y_c, z_c): φ_a = atan2(y_c, z_c)
        let roll_expected = offset[0].atan2(offset[1]);
        let d_roll = (a.aero_roll_rad() - roll_expected).sin().abs();
        let rate = norm([sol.y[10], sol.y[11], sol.y[12]]);
        eprintln!(
            "offset {offset:?} m: α_t {:.6}° (balance {:.6}°, relative {:.1e}), φ_a {:.3}°, \
             |ω| {rate:.1e} rad/s, Mach {:.3}",
            got.to_degrees(),
            expected.to_degrees(),
            (got - expected).abs() / expected,
            a.aero_roll_rad().to_degrees(),
            a.mach
        );
        assert!(expected > 0.5f64.to_radians(), "a visible trim: {expected}");
        assert!(
            (got - expected).abs() < 1e-8 * expected,
            "{offset:?}: α_t {got} vs {expected}"
        );
        assert!(d_roll < 1e-9, "{offset:?}: φ_a {}", a.aero_roll_rad());
        assert!(rate < 1e-8, "settled: |ω| {rate}");
    }
}

/// A CG off the axis or a roll rate at release under the planar model is an input error naming
/// the key and `six_dof`; a CG outside the body one naming `radius_m`; an explicit `[0, 0]`
/// loads the default platform.
#[test]
fn the_cg_offset_is_checked_and_refused_under_the_planar_model() {
    let planar = sarasim::scenario::load_str(
        include_str!("../../../../scenarios/sara.toml"),
        "scenarios/sara.toml",
        &[
            "dynamics.model=planar".parse().unwrap(),
            "platform.cg_offset_m=[0, 0.01]".parse().unwrap(),
        ],
    );
    let e = planar
        .expect_err("a CG off the axis under planar")
        .to_string();
    assert!(
        e.contains("platform.cg_offset_m") && e.contains("six_dof"),
        "{e}"
    );
    let outside = sarasim::scenario::load_str(
        include_str!("../../../../scenarios/sara.toml"),
        "scenarios/sara.toml",
        &[
            "dynamics.model=\"six_dof\"".parse().unwrap(),
            "platform.cg_offset_m=[0.4, 0.4]".parse().unwrap(),
        ],
    );
    let e = outside.expect_err("a CG outside the body").to_string();
    assert!(
        e.contains("platform.cg_offset_m") && e.contains("radius_m"),
        "{e}"
    );
    let zero = sara(&["dynamics.model=\"six_dof\"", "platform.cg_offset_m=[0, 0]"]);
    let default = sara(&["dynamics.model=\"six_dof\""]);
    assert_eq!(zero.spec, default.spec);
    let spin = sarasim::scenario::load_str(
        include_str!("../../../../scenarios/sara.toml"),
        "scenarios/sara.toml",
        &[
            "dynamics.model=planar".parse().unwrap(),
            "separation.roll_rate_rad_s=1.5".parse().unwrap(),
        ],
    );
    let e = spin.expect_err("a roll rate under planar").to_string();
    assert!(
        e.contains("separation.roll_rate_rad_s") && e.contains("six_dof"),
        "{e}"
    );
}

/// With the stack spinning at release (and a skew out of the pitch plane, tilted springs)
/// momentum and angular momentum about the common CG keep their start values and the kinetic
/// energy gained is the springs' work, to 1e-9; the platform keeps its spin through the
/// restrainer into the coast, where (torque-free, axisymmetric) the roll rate is constant.
#[test]
fn a_roll_rate_at_release_is_conserved_and_carried_into_the_coast() {
    let p0 = 1.5;
    let rate = format!("separation.roll_rate_rad_s={p0}");
    let scenario = sara(&[
        "dynamics.model=\"six_dof\"",
        "integrator.rtol=1e-12",
        "integrator.atol=1e-14",
        "separation.offset_mm=20",
        "separation.skew_azimuth_deg=60",
        "separation.tilts_deg=[1,0,0,-1,0,0,1,0,0,0,0,0]",
        &rate,
    ]);
    let spec = &scenario.spec;
    let params = spec.separation().unwrap();
    let start = params.initial.expect("sara.toml has [separation.initial]");
    let model = SeparationDynamics3d::new(&spec.context(), params, &start).unwrap();
    let out = separation::simulate(
        &model,
        params,
        &start,
        Integrator::Adaptive(spec.integrator),
    )
    .unwrap();
    let (y0, y) = (&out.y0, &out.y_end);
    let b = &model.bodies;
    let (h0, h1) = (b.angular_momentum(y0), b.angular_momentum(y));
    let (p0v, p1v) = (b.momentum(y0), b.momentum(y));
    let dh = norm([h1[0] - h0[0], h1[1] - h0[1], h1[2] - h0[2]]) / norm(h0);
    let p_scale = b.m_p * norm(two_body_3d::platform(y).velocity_m_s);
    let dp = norm([p1v[0] - p0v[0], p1v[1] - p0v[1], p1v[2] - p0v[2]]) / p_scale;
    let (k0, k1) = (b.kinetic_energy(y0), b.kinetic_energy(y));
    let work = model.work_j(y);
    let de = (k1 - k0 - work).abs() / work;
    // the start spins: H₀ = (I_p,xx + I_b,xx) p₀ along the axis, to the skew's tilt
    let spin_h =
        (spec.platform.roll_inertia_kg_m2 + spec.booster.as_ref().unwrap().roll_inertia_kg_m2) * p0;
    eprintln!(
        "spinning separation: |H₀| {:.4} (stack I_xx p₀ {spin_h:.4}), |ΔH|/|H₀| {dh:.1e}, \
         |ΔP| {dp:.1e}, |ΔKE − W|/W {de:.1e}",
        norm(h0)
    );
    assert!((norm(h0) - spin_h).abs() < 0.02 * spin_h, "{h0:?}");
    assert!(dh < 1e-9 && dp < 1e-9 && de < 1e-9, "{dh:e} {dp:e} {de:e}");
    let platform_roll = two_body_3d::platform(y).rate_body_rad_s[0];
    assert!((platform_roll - p0).abs() < 0.01 * p0, "{platform_roll}");

    let r = mission::run(
        spec,
        &[
            PhaseName::Separation,
            PhaseName::Restrainer,
            PhaseName::Coast,
        ],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let coast = &r.phases[2];
    let roll = column(&coast.history, "roll_rate_rad_s");
    let end = r.phases[1].summary.get("roll_rate_end_rad_s").unwrap();
    assert!((roll[0] - end).abs() < 1e-12, "{} vs {end}", roll[0]);
    assert!(
        (roll[0] - p0).abs() < 0.02 * p0,
        "the spin carried: {}",
        roll[0]
    );
    let drift = roll.iter().fold(0.0f64, |m, p| m.max((p - roll[0]).abs()));
    eprintln!(
        "coast roll rate {:.6} rad/s, constant to {drift:.1e}",
        roll[0]
    );
    assert!(drift < 1e-9, "roll rate drifts by {drift:e}");
}

/// Springs released late (every one 1 ms after the start, the skew in the pitch plane) push as
/// the planar ones do: the pads near the hinge, which the skew carries a fraction of a
/// millimetre beyond the booster face's rim, still touch it (they never did before the rim
/// allowance: one spring of seven pushed, at half the relative velocity).
#[test]
fn springs_released_late_push_as_in_the_planar_separation() {
    let mut sets = vec![
        "integrator.rtol=1e-13".to_string(),
        "integrator.atol=1e-13".to_string(),
    ];
    sets.extend((0..12).map(|j| format!("separation.springs[{j}].release_delay_ms=1")));
    let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
    let spec = sara(&sets).spec;
    let planar = fly(&spec, DynamicsModel::Planar, &[PhaseName::Separation]);
    let six = fly(&spec, DynamicsModel::SixDof, &[PhaseName::Separation]);
    let (p, s) = (&planar[0].summary, &six[0].summary);
    for key in [
        "relative_velocity_m_s",
        "springs_touched",
        "spring_energy_j",
    ] {
        let (a, b) = (p.get(key).unwrap(), s.get(key).unwrap());
        eprintln!("{key}: planar {a}, six_dof {b}");
        assert!(relative(a, b, 1e-12) < 1e-8, "{key}: {a} vs {b}");
    }
}
