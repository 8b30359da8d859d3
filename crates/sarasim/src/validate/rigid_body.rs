//! Analytic checks of the rigid body in three dimensions (docs/validation.md, "The rigid body
//! in three dimensions"): the free symmetric and asymmetric tops, the epicyclic modes at
//! frozen dynamic pressure, the planar model as its pitch-plane limit and the quaternion's
//! norm. `tests/rigid_body.rs` pins more cases.

use std::f64::consts::PI;

use super::{Check, Kind, row};

use crate::aero::{Aerodynamics, Linear, PitchDamping, RateConvention, StaticModel};
use crate::atmosphere::{AtmosphereModel, Exponential, Us1976};
use crate::dynamics::planar::PlanarModel;
use crate::dynamics::rigid_body::math::{cross, dot, norm, scale, sub};
use crate::dynamics::rigid_body::{
    InertiaTensor, N, Quaternion, RigidBodyModel, RigidState, Vec3, idx,
};
use crate::dynamics::{FlightDynamics, Loads};
use crate::environment::Environment;
use crate::gravity::{EarthShape, Gravity};
use crate::ode::{self, Direction, Event, EventAction, Method, Options, Output};
use crate::state::{FlightState, wrap_angle};
use crate::vehicle::Platform;
use crate::wind::Wind;

const SECTION: &str = "The rigid body in three dimensions";

pub(super) fn checks(out: &mut Vec<Check>) {
    let rows: [(&'static str, &str, &str, Measurement); 6] = [
        (
            "rigid_body.symmetric_top",
            "torque-free symmetric top (I_a = 40, I_t = 60 kg m², ω = (2, 0.5, 0) rad/s, 1000 s): body-cone and space-cone rates, H and T",
            "λ = (I_a − I_t) ω_a/I_t, Ω_p = |H|/I_t; H, T conserved",
            symmetric_top,
        ),
        (
            "rigid_body.intermediate_axis",
            "asymmetric top I = (1, 2, 3) kg m² spun about the intermediate axis (ω0 = (0.01, 1, 0.01) rad/s): interval between flips",
            "T/2 = 2K(k²)/rate (Jacobi's solution)",
            intermediate_axis,
        ),
        (
            "rigid_body.stable_axes",
            "the same top spun about axes 1 and 3: largest transverse rates",
            "the elliptic solution's amplitudes",
            stable_axes,
        ),
        (
            "rigid_body.epicyclic",
            "spinning body at frozen dynamic pressure (p = 3 rad/s, C_mα = −0.45, C_mq = −0.5): the two modes' frequencies and damping rates",
            "½[ν ± √(ν² − 4b)], −½[(a − c) ∓ ν(a + c)/√(ν² − 4b)] (linear theory)",
            epicyclic,
        ),
        (
            "rigid_body.planar_limit",
            "rigid body in the pitch plane against the planar model: entry from 80 km (2300 m/s, 75°, 5° off, 0.05 rad/s) to 20 km",
            "PlanarModel on the same start",
            planar_limit,
        ),
        (
            "rigid_body.quaternion_norm",
            "quaternion norm, not renormalised: I = (100, 120, 150) kg m² tumbling at 2 rad/s for 1000 s at rtol 1e-9",
            "below rtol × ∫|ω| dt",
            quaternion_norm,
        ),
    ];
    push_rows(out, SECTION, rows);
}

/// A check's computation.
pub(super) type Measurement = fn() -> Result<Measured, String>;

/// What a check measured: the reference and computed values as text, the error and the
/// tolerance it is held to.
pub(super) struct Measured {
    pub(super) reference: String,
    pub(super) value: String,
    pub(super) tolerance: String,
    pub(super) error: f64,
    pub(super) tolerance_value: f64,
}

/// Runs each check of `rows` (id, claim, reference, computation) and pushes its analytic row
/// in `section`, or the row of its error.
pub(super) fn push_rows<const K: usize>(
    out: &mut Vec<Check>,
    section: &'static str,
    rows: [(&'static str, &str, &str, Measurement); K],
) {
    for (id, claim, reference, check) in rows {
        out.push(match check() {
            Ok(m) => row::analytic(
                id,
                section,
                claim,
                m.reference,
                m.value,
                m.tolerance,
                m.error,
                m.tolerance_value,
            ),
            Err(e) => row::error(id, Kind::Analytic, section, claim, reference, e),
        });
    }
}

/// A [`Measured`] from the reference, the value, the tolerance's text, the error and the
/// tolerance.
fn measured(
    reference: impl Into<String>,
    value: impl Into<String>,
    tolerance: impl Into<String>,
    error: f64,
    tolerance_value: f64,
) -> Measured {
    Measured {
        reference: reference.into(),
        value: value.into(),
        tolerance: tolerance.into(),
        error,
        tolerance_value,
    }
}

fn free_space() -> Environment {
    Environment {
        atmosphere: AtmosphereModel::Vacuum,
        gravity: Gravity::constant(0.0),
        shape: EarthShape::Flat,
        earth_radius_m: crate::gravity::EARTH_RADIUS_M,
        wind: Wind::None,
        rotating: None,
    }
}

pub(super) fn tight() -> Options {
    Options {
        rtol: 1e-12,
        atol: 1e-12,
        method: Method::Dop853,
        ..Options::default()
    }
}

fn start(attitude: Quaternion, rate_rad_s: Vec3) -> [f64; N] {
    RigidState {
        position_m: [0.0; 3],
        velocity_m_s: [0.0; 3],
        attitude,
        rate_rad_s,
    }
    .to_array()
}

/// Integrates `model` from `y0` over [0, t_end] with `events`, calling `sample` every `dt`.
fn fly(
    model: &RigidBodyModel<'_>,
    y0: [f64; N],
    t_end: f64,
    options: &Options,
    dt: f64,
    events: &[Event<'_, N>],
    mut sample: impl FnMut(f64, &[f64; N]),
) -> Result<ode::Solution<N>, String> {
    ode::integrate(
        |_t, y: &[f64; N], dy: &mut [f64; N]| {
            model.derivatives_with(y, &Loads::default(), dy);
        },
        0.0,
        y0,
        t_end,
        events,
        options,
        Output::Interval(dt),
        |t, y| sample(t, y),
    )
    .map_err(|e| e.to_string())
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn unwrap(previous: f64, x: f64, y: f64) -> f64 {
    previous + wrap_angle(y.atan2(x) - previous)
}

fn symmetric_top() -> Result<Measured, String> {
    let env = free_space();
    let p = Platform::sara();
    let aero = Aerodynamics::default();
    let (ia, it, wa, wt) = (40.0, 60.0, 2.0, 0.5);
    let model = RigidBodyModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        inertia: InertiaTensor::axisymmetric(ia, it).map_err(|e| e.to_string())?,
        ground_altitude_m: 0.0,
    };
    let y0 = start(
        Quaternion::from_axis_angle([0.6, 0.0, 0.8], 0.7),
        [wa, wt, 0.0],
    );
    let h0 = model.angular_momentum_inertial(&y0);
    let t0 = model.rotational_energy_j(&y0);
    let h_hat = scale(h0, 1.0 / norm(h0));
    let e1 = {
        let c = cross(h_hat, [1.0, 0.0, 0.0]);
        scale(c, 1.0 / norm(c))
    };
    let e2 = cross(h_hat, e1);
    let axis0 = model.axis_inertial(&y0);
    let space0 = dot(axis0, e2).atan2(dot(axis0, e1));
    let (mut body, mut space, mut worst_h, mut worst_t) = (0.0, space0, 0.0f64, 0.0f64);
    let t_end = 1000.0;
    fly(
        &model,
        y0,
        t_end,
        &tight(),
        0.05,
        ode::no_events(),
        |_, y| {
            worst_h = worst_h.max(norm(sub(model.angular_momentum_inertial(y), h0)) / norm(h0));
            worst_t = worst_t.max(rel(model.rotational_energy_j(y), t0));
            let w = RigidState::of(y).rate_rad_s;
            body = unwrap(body, w[1], w[2]);
            let axis = model.axis_inertial(y);
            space = unwrap(space, dot(axis, e1), dot(axis, e2));
        },
    )?;
    let (lambda, omega_p) = ((ia - it) * wa / it, norm(h0) / it);
    let (body_rate, space_rate) = (body / t_end, (space - space0) / t_end);
    let err = rel(body_rate, lambda)
        .max(rel(space_rate, omega_p))
        .max(worst_h)
        .max(worst_t);
    Ok(measured(
        format!("λ = {lambda:.6} rad/s, Ω_p = {omega_p:.6} rad/s; H, T conserved"),
        format!(
            "λ = {body_rate:.6} rad/s, Ω_p = {space_rate:.6} rad/s; |ΔH|/|H| {worst_h:.1e}, \
             ΔT/T {worst_t:.1e}; worst relative {err:.1e}"
        ),
        "1e-9 relative",
        err,
        1e-9,
    ))
}

/// The complete elliptic integral of the first kind K(m), m = k², by the arithmetic-geometric
/// mean: K = π / (2 AGM(1, √(1 − m))) (Abramowitz & Stegun 17.6).
pub fn elliptic_k(m: f64) -> f64 {
    let (mut a, mut b) = (1.0, (1.0 - m).sqrt());
    // quadratic convergence: 30 steps are far more than double precision needs
    for _ in 0..30 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    PI / (2.0 * a)
}

/// The period of ω and the amplitudes of its components in Jacobi's solution of the free
/// asymmetric top I1 < I2 < I3 from the start `w0` (Landau & Lifshitz §37; indices 1 and 3
/// swapped for M² < 2 E I2).
pub fn jacobi(i: [f64; 3], w0: [f64; 3]) -> (f64, [f64; 3]) {
    let e = 0.5 * (0..3).map(|k| i[k] * w0[k] * w0[k]).sum::<f64>();
    let m2 = (0..3).map(|k| (i[k] * w0[k]).powi(2)).sum::<f64>();
    let (a, b, c) = if m2 > 2.0 * e * i[1] {
        (0, 1, 2)
    } else {
        (2, 1, 0)
    };
    let (i1, i2, i3) = (i[a], i[b], i[c]);
    let rate = ((i3 - i2) * (m2 - 2.0 * e * i1) / (i1 * i2 * i3)).sqrt();
    let k2 = (i2 - i1) * (2.0 * e * i3 - m2) / ((i3 - i2) * (m2 - 2.0 * e * i1));
    let mut amp = [0.0; 3];
    amp[a] = ((2.0 * e * i3 - m2) / (i1 * (i3 - i1))).sqrt();
    amp[b] = ((2.0 * e * i3 - m2) / (i2 * (i3 - i2))).sqrt();
    amp[c] = ((m2 - 2.0 * e * i1) / (i3 * (i3 - i1))).sqrt();
    (4.0 * elliptic_k(k2) / rate, amp)
}

/// The zero crossings of body rate `k` and the largest |ω_j| over [0, t_end].
fn top(i: [f64; 3], w0: [f64; 3], k: usize, t_end: f64) -> Result<(Vec<f64>, [f64; 3]), String> {
    let env = free_space();
    let p = Platform::sara();
    let aero = Aerodynamics::default();
    let model = RigidBodyModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        inertia: InertiaTensor::new(i, [0.0; 3]).map_err(|e| e.to_string())?,
        ground_altitude_m: 0.0,
    };
    let g = move |_t: f64, y: &[f64; N]| y[idx::RATE + k];
    let events = [Event {
        name: "zero",
        function: &g,
        direction: Direction::Both,
        action: EventAction::Record,
    }];
    let mut peak = [0.0f64; 3];
    let options = Options {
        event_tolerance_s: 1e-12,
        ..tight()
    };
    let sol = fly(
        &model,
        start(Quaternion::IDENTITY, w0),
        t_end,
        &options,
        1e-3,
        &events,
        |_, y| {
            let w = RigidState::of(y).rate_rad_s;
            for j in 0..3 {
                peak[j] = peak[j].max(w[j].abs());
            }
        },
    )?;
    Ok((sol.events.iter().map(|e| e.t).collect(), peak))
}

fn intermediate_axis() -> Result<Measured, String> {
    let (i, w0) = ([1.0, 2.0, 3.0], [0.01, 1.0, 0.01]);
    let (period, _) = jacobi(i, w0);
    let (t, peak) = top(i, w0, 1, 120.0)?;
    if t.len() < 3 || peak[1] < 0.99 {
        return Err(format!("{} flips, largest |ω2| {:.3}", t.len(), peak[1]));
    }
    let (mut worst, mut err) = (0.0, 0.0f64);
    for pair in t.windows(2) {
        let e = rel(pair[1] - pair[0], period / 2.0);
        if e >= err {
            (err, worst) = (e, pair[1] - pair[0]);
        }
    }
    Ok(measured(
        format!("T/2 = {:.6} s", period / 2.0),
        format!("{} flips, worst interval {worst:.6} s", t.len() - 1),
        "1e-8 relative",
        err,
        1e-8,
    ))
}

fn stable_axes() -> Result<Measured, String> {
    let i = [1.0, 2.0, 3.0];
    let mut err = 0.0f64;
    let mut values = Vec::new();
    for (w0, other, name) in [
        ([1.0, 0.01, 0.01], 2, "axis 1: |ω3|"),
        ([0.01, 0.01, 1.0], 0, "axis 3: |ω1|"),
    ] {
        let (_, amp) = jacobi(i, w0);
        let (_, peak) = top(i, w0, other, 60.0)?;
        for j in 0..3 {
            err = err.max(rel(peak[j], amp[j]));
        }
        values.push(format!(
            "{name} ≤ {:.6} rad/s ({:.6})",
            peak[other], amp[other]
        ));
    }
    Ok(measured(
        "the elliptic solution's amplitudes",
        format!("{}; worst relative {err:.1e}", values.join(", ")),
        "1e-6 relative",
        err,
        1e-6,
    ))
}

/// Minimal complex arithmetic for the modal fit: (real, imaginary).
#[derive(Clone, Copy, Debug)]
pub struct Complex(pub f64, pub f64);

impl Complex {
    /// a + b.
    pub fn plus(self, o: Self) -> Self {
        Self(self.0 + o.0, self.1 + o.1)
    }
    /// a − b.
    pub fn minus(self, o: Self) -> Self {
        Self(self.0 - o.0, self.1 - o.1)
    }
    /// a · b.
    pub fn times(self, o: Self) -> Self {
        Self(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    /// The conjugate.
    pub fn conj(self) -> Self {
        Self(self.0, -self.1)
    }
    /// a / b.
    pub fn over(self, o: Self) -> Self {
        let d = o.0 * o.0 + o.1 * o.1;
        let n = self.times(o.conj());
        Self(n.0 / d, n.1 / d)
    }
    /// The principal square root.
    pub fn sqrt(self) -> Self {
        let (r, a) = (self.0.hypot(self.1).sqrt(), 0.5 * self.1.atan2(self.0));
        Self(r * a.cos(), r * a.sin())
    }
    /// The principal logarithm.
    pub fn ln(self) -> Self {
        Self(self.0.hypot(self.1).ln(), self.1.atan2(self.0))
    }
}

/// Prony's method for two modes: the exponents s of ξ_k ≈ K_F e^{s_F t_k} + K_S e^{s_S t_k}
/// sampled every `dt`, from the least-squares recurrence ξ_{k+2} = c1 ξ_{k+1} + c0 ξ_k.
pub fn two_modes(xi: &[Complex], dt: f64) -> [Complex; 2] {
    let zero = Complex(0.0, 0.0);
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (zero, zero, zero, zero, zero);
    for w in xi.windows(3) {
        let (x0, x1, x2) = (w[0], w[1], w[2]);
        a11 = a11.plus(x1.conj().times(x1));
        a12 = a12.plus(x1.conj().times(x0));
        a22 = a22.plus(x0.conj().times(x0));
        b1 = b1.plus(x1.conj().times(x2));
        b2 = b2.plus(x0.conj().times(x2));
    }
    let a21 = a12.conj();
    let det = a11.times(a22).minus(a12.times(a21));
    let c1 = b1.times(a22).minus(a12.times(b2)).over(det);
    let c0 = a11.times(b2).minus(a21.times(b1)).over(det);
    let disc = c1.times(c1).plus(Complex(4.0 * c0.0, 4.0 * c0.1)).sqrt();
    let mode = |z: Complex| {
        let s = Complex(0.5 * z.0, 0.5 * z.1).ln();
        Complex(s.0 / dt, s.1 / dt)
    };
    [mode(c1.plus(disc)), mode(c1.minus(disc))]
}

fn epicyclic() -> Result<Measured, String> {
    let (m, l, s, ia, it, rho, v) = (290.0, 1.0, PI / 4.0, 30.0, 60.0, 0.4, 200.0);
    let (cn_alpha, cm_alpha, c_mq, spin) = (1.25, -0.45, -0.5, 3.0);
    let env = Environment {
        atmosphere: AtmosphereModel::Exponential(
            Exponential::new(rho, 0.0, 0.0).with_temperature_k(288.15),
        ),
        ..free_space()
    };
    let platform = Platform {
        mass_kg: m,
        reference_length_m: l,
        reference_area_m2: s,
        ..Platform::sara()
    };
    let aero = Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: cn_alpha,
            cp_behind_cg_m: -cm_alpha * l / cn_alpha,
            reference_length_m: l,
            axial_vs_mach: vec![(0.0, 0.0)],
        }),
        damping: PitchDamping::constant(c_mq, RateConvention::Nasa),
        activation_altitude_m: 100e3,
    };
    let model = RigidBodyModel {
        environment: &env,
        platform: &platform,
        aero: &aero,
        inertia: InertiaTensor::axisymmetric(ia, it).map_err(|e| e.to_string())?,
        ground_altitude_m: 0.0,
    };
    let mut y0 = model.state_of(&FlightState {
        velocity_m_s: v,
        pitch_rad: 0.2f64.to_radians(),
        ..FlightState::default()
    });
    y0[idx::RATE] = spin;
    let dt = 0.01;
    let mut xi = Vec::with_capacity(2001);
    fly(&model, y0, 20.0, &tight(), dt, ode::no_events(), |t, y| {
        let a = model.aero_state_at(y);
        let [_, bv, bw] = a.air_velocity_body_m_s;
        let (sp, cp) = (spin * t).sin_cos();
        xi.push(Complex(bv / a.airspeed_m_s, bw / a.airspeed_m_s).times(Complex(cp, sp)));
    })?;
    let q = 0.5 * rho * v * v;
    let a = q * s * cn_alpha / (m * v);
    let b = q * s * l * cm_alpha / it;
    let c = q * s * l * l * c_mq / (2.0 * v * it);
    let nu = ia * spin / it;
    let root = (nu * nu - 4.0 * b).sqrt();
    let freq = [0.5 * (nu + root), 0.5 * (nu - root)];
    let decay = [
        -0.5 * ((a - c) - nu * (a + c) / root),
        -0.5 * ((a - c) + nu * (a + c) / root),
    ];
    let mut fit = two_modes(&xi, dt);
    fit.sort_by(|x, y| y.1.total_cmp(&x.1));
    let err = (0..2)
        .map(|k| rel(fit[k].1, freq[k]).max(rel(fit[k].0, decay[k])))
        .fold(0.0, f64::max);
    Ok(measured(
        format!(
            "ω = {:.4}, {:.4} rad/s; λ = {:.5}, {:.5} 1/s",
            freq[0], freq[1], decay[0], decay[1]
        ),
        format!(
            "ω = {:.4}, {:.4} rad/s; λ = {:.5}, {:.5} 1/s; worst relative {err:.1e}",
            fit[0].1, fit[1].1, fit[0].0, fit[1].0
        ),
        "1e-3 relative (linear theory at α0 = 0.2°)",
        err,
        1e-3,
    ))
}

/// Flies `model` from `start` down to 20 km: the time, the hand-over state and α there.
pub(super) fn to_20_km<const M: usize>(
    model: &impl FlightDynamics<M>,
    start: &FlightState,
) -> Result<(f64, FlightState, f64), String> {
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
    .map_err(|e| e.to_string())?;
    let alpha = model.air_data(&sol.y).alpha_rad;
    Ok((sol.t, model.flight_state(sol.t, &sol.y, start), alpha))
}

fn planar_limit() -> Result<Measured, String> {
    let env = Environment {
        atmosphere: AtmosphereModel::Us1976(Us1976),
        gravity: Gravity::default(),
        shape: EarthShape::Spherical,
        earth_radius_m: crate::gravity::EARTH_RADIUS_M,
        wind: Wind::None,
        rotating: None,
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
        inertia: InertiaTensor::axisymmetric(60.0, p.pitch_inertia_kg_m2)
            .map_err(|e| e.to_string())?,
        ground_altitude_m: 0.0,
    };
    let start = FlightState {
        altitude_m: 80e3,
        velocity_m_s: 2300.0,
        flight_path_angle_rad: -75f64.to_radians(),
        pitch_rad: -70f64.to_radians(),
        pitch_rate_rad_s: 0.05,
        ..FlightState::default()
    };
    let (tp, sp, ap) = to_20_km(&planar, &start)?;
    let (tr, sr, ar) = to_20_km(&rigid, &start)?;
    // relative on the values that stay away from zero, absolute (rad, rad/s) on the angles
    // and rates that oscillate through it
    let err = [
        rel(tr, tp),
        rel(sr.downrange_m, sp.downrange_m),
        rel(sr.velocity_m_s, sp.velocity_m_s),
        rel(sr.flight_path_angle_rad, sp.flight_path_angle_rad),
        wrap_angle(sr.pitch_rad - sp.pitch_rad).abs(),
        (ar - ap).abs(),
        (sr.pitch_rate_rad_s - sp.pitch_rate_rad_s).abs(),
    ]
    .into_iter()
    .fold(0.0, f64::max);
    Ok(measured(
        format!(
            "planar: t = {tp:.6} s, V = {:.6} m/s, α = {:.6}°",
            sp.velocity_m_s,
            ap.to_degrees()
        ),
        format!(
            "t = {tr:.6} s, V = {:.6} m/s, α = {:.6}°; worst difference {err:.1e}",
            sr.velocity_m_s,
            ar.to_degrees()
        ),
        "1e-9 (relative; rad, rad/s for α, pitch, pitch rate)",
        err,
        1e-9,
    ))
}

fn quaternion_norm() -> Result<Measured, String> {
    let env = free_space();
    let p = Platform::sara();
    let aero = Aerodynamics::default();
    let model = RigidBodyModel {
        environment: &env,
        platform: &p,
        aero: &aero,
        inertia: InertiaTensor::new([100.0, 120.0, 150.0], [0.0; 3]).map_err(|e| e.to_string())?,
        ground_altitude_m: 0.0,
    };
    let options = Options::default();
    let (mut worst, mut turned, mut last_t) = (0.0f64, 0.0, 0.0);
    let y0 = start(Quaternion::IDENTITY, [0.3, 2.0, 0.01]);
    fly(
        &model,
        y0,
        1000.0,
        &options,
        0.01,
        ode::no_events(),
        |t, y| {
            let s = RigidState::of(y);
            worst = worst.max((s.attitude.norm() - 1.0).abs());
            turned += norm(s.rate_rad_s) * (t - last_t);
            last_t = t;
        },
    )?;
    let bound = options.rtol * turned;
    Ok(measured(
        format!("||q| − 1| < {bound:.1e} ({turned:.0} rad turned)"),
        format!("||q| − 1| ≤ {worst:.1e}"),
        format!("{bound:.1e}"),
        worst,
        bound,
    ))
}
