//! The exo-atmospheric coast: point-mass flight of the platform from the end of separation (or
//! the restrainer) through apogee down to the entry interface, with the microgravity it gives
//! (the paper's section 5, eq 12).
//!
//! Equations (spherical non-rotating Earth, r = R_E + h, planar state of [`planar`]:
//! `[x, h, u, w, θ, ω]` = downrange arc at sea level, altitude, horizontal and vertical (up)
//! velocity, pitch of the nose axis above the local horizontal, inertial pitch rate):
//! - dx/dt = u R_E / r, dh/dt = w
//! - du/dt = −a_d u/V − u w / r
//! - dw/dt = −a_d w/V − g(h) + u² / r, with g(h) = g0 (R/r)² (inverse square)
//! - dθ/dt = ω − u / r (the local horizontal turns at u/r), dω/dt = 0 (free rotation: no
//!   torque outside the atmosphere, so the inertial rate is constant)
//!
//! Drag a_d = ρ(h) V² C_D S / (2 m) with the US76 density (or whatever atmosphere the scenario
//! chose), C_D ≈ 2 for a blunt body in free-molecular flow (`docs/references.md` §3), S the platform's
//! reference area. The flat-Earth option drops the 1/r terms. Units SI.
//!
//! Events: apogee (w = 0, recorded), 100 km crossings (recorded), the microgravity thresholds
//! 1e-4 g and 1e-5 g of [`microgravity`] (recorded, so the windows are exact), and the entry
//! interface (h = `entry_altitude_m` descending, stops).
//!
//! The model is [`Ballistic`], read through the [`FlightDynamics`] seam; its translational
//! part, [`PointMass`](crate::dynamics::point_mass::PointMass), is what separation and
//! restrainer integrate alongside their rigid-body dynamics so that their end state sits on
//! the trajectory.
//!
//! Under `[dynamics] model = "six_dof"` the model is [`BallisticRigidBody`]: the rigid body in
//! three dimensions of [`crate::dynamics::rigid_body`] (torque-free rotation of the full
//! inertia tensor, the attitude quaternion) under the same drag, in the same inertial frame as
//! the six_dof entry, which it hands its [`crate::state::Motion3d`]. The residual acceleration
//! at the experiment (`experiment_position_m`, body axes) is then the vector
//! a_d + ω̇ × r + ω × (ω × r) of [`microgravity::residual_3d`], whose magnitude drives the same
//! events and windows; the history adds [`SPATIAL_COLUMNS`].

use crate::aero::Aerodynamics;
use crate::dynamics::point_mass::Ballistic;
use crate::dynamics::rigid_body::{self, ballistic::BallisticRigidBody, platform_inertia};
use crate::dynamics::{DynamicsModel, FlightDynamics, Loads, planar};
use crate::error::{FailureState, ModelFailure, SimError};
use crate::history::{History, Summary};
use crate::ode::{self, Direction, Event, EventAction, EventId, Output, Termination};
use crate::phase::microgravity;
use crate::phase::{PhaseContext, PhaseName, PhaseResult, SolverStats};
use crate::state::{FlightState, wrapped_deg};

/// Default drag coefficient: a blunt body in free-molecular flow (`docs/references.md` §3: 2–2.1).
pub const DEFAULT_DRAG_COEFFICIENT: f64 = 2.0;
/// Default entry-interface altitude, m.
pub const DEFAULT_ENTRY_ALTITUDE_M: f64 = 100e3;
/// Default longest coast, s (a sub-orbital arc to 1000 km lasts under 1000 s).
pub const DEFAULT_MAX_DURATION_S: f64 = 7200.0;
/// Default history interval, s.
pub const DEFAULT_OUTPUT_INTERVAL_S: f64 = 1.0;
/// The altitude of the `time_above_100km_s` figure, m (fixed: the key names it).
pub const KARMAN_ALTITUDE_M: f64 = 100e3;
/// The microgravity thresholds reported, in g0.
pub const MICROGRAVITY_THRESHOLDS_G: [f64; 2] = [1e-4, 1e-5];

/// Parameters of the coast phase, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct CoastParams {
    /// Drag coefficient C_D on the platform's reference area.
    pub drag_coefficient: f64,
    /// Altitude of the entry interface where the coast ends (descending), m.
    pub entry_altitude_m: f64,
    /// Longest coast before the phase fails, s.
    pub max_duration_s: f64,
    /// History sampling interval, s.
    pub output_interval_s: f64,
    /// Whether the history has all its columns (default true). false: the rows, at the same
    /// times, hold only the columns that the phase's and the mission's summaries read (`t_s`,
    /// `altitude_m`, `g_m`, `g_residual`), so both summaries are the same. A campaign, which
    /// keeps only the summaries, flies so.
    pub record_history: bool,
    /// Position of the experiment in body axes from the CG, m (x along the symmetry axis to
    /// the nose; `None`: l_m = [`crate::vehicle::Platform::experiment_distance_m`] on the axis,
    /// (l_m, 0, 0)). The planar coast reads its distance from the pitch axis, √(x² + z²).
    pub experiment_position_m: Option<[f64; 3]>,
    /// Start state when the coast runs first (`[coast.initial]`).
    pub initial: Option<FlightState>,
}

impl Default for CoastParams {
    fn default() -> Self {
        Self {
            drag_coefficient: DEFAULT_DRAG_COEFFICIENT,
            entry_altitude_m: DEFAULT_ENTRY_ALTITUDE_M,
            max_duration_s: DEFAULT_MAX_DURATION_S,
            output_interval_s: DEFAULT_OUTPUT_INTERVAL_S,
            record_history: true,
            experiment_position_m: None,
            initial: None,
        }
    }
}

/// The history columns the coast's and the mission's summaries read: all the rows hold when
/// the history is not kept ([`CoastParams::record_history`]).
const SUMMARY_COLUMNS: [&str; 4] = ["t_s", "altitude_m", "g_m", "g_residual"];

/// Column names of the coast history.
pub const HISTORY_COLUMNS: [&str; 12] = [
    "t_s",
    "altitude_m",
    "downrange_m",
    "velocity_m_s",
    "flight_path_deg",
    "pitch_deg",
    "aoa_deg",
    "pitch_rate_rad_s",
    "density_kg_m3",
    "drag_g",
    "g_m",
    "g_residual",
];

/// The coast's integrator events.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum CoastEvent {
    /// The vertical velocity falls through zero (recorded).
    Apogee,
    /// The altitude falls to the entry interface (stops).
    EntryInterface,
    /// The altitude crosses [`KARMAN_ALTITUDE_M`] (recorded).
    Altitude100Km,
    /// The residual acceleration crosses the first of [`MICROGRAVITY_THRESHOLDS_G`] (recorded).
    Residual1e4G,
    /// The residual acceleration crosses the second of [`MICROGRAVITY_THRESHOLDS_G`] (recorded).
    Residual1e5G,
}

impl EventId for CoastEvent {
    fn name(self) -> &'static str {
        match self {
            Self::Apogee => "apogee",
            Self::EntryInterface => "entry_interface",
            Self::Altitude100Km => "altitude_100km",
            Self::Residual1e4G => "residual_1e-4_g",
            Self::Residual1e5G => "residual_1e-5_g",
        }
    }
}

/// The columns the coast adds when it flies in three dimensions (`[dynamics] model =
/// "six_dof"`), after [`HISTORY_COLUMNS`]: the crossrange, the sideslip β, the total angle of
/// attack α_t and the roll and yaw body rates (as the six_dof entry names them), and the
/// tangential part |ω̇ × r|/g0 of the residual at the experiment.
pub const SPATIAL_COLUMNS: [&str; 6] = [
    "crossrange_m",
    "beta_deg",
    "total_aoa_deg",
    "roll_rate_rad_s",
    "yaw_rate_rad_s",
    "g_tangential",
];

/// Runs the coast phase from `start` (the previous phase's end state, or `[coast.initial]`),
/// with the scenario's equations ([`PhaseContext::dynamics`]): the planar [`Ballistic`], or
/// the rigid body in three dimensions [`BallisticRigidBody`] (torque-free rotation of the
/// full inertia tensor, the same drag), which hands over its [`crate::state::Motion3d`].
pub fn run(
    ctx: &PhaseContext<'_>,
    params: &CoastParams,
    start: &FlightState,
) -> Result<PhaseResult, SimError> {
    match ctx.dynamics {
        DynamicsModel::Planar => {
            let model = Ballistic::platform(ctx.environment, ctx.platform, params.drag_coefficient);
            // the distance from the pitch axis (y) of the experiment: l_m on the body axis
            let l_m = params
                .experiment_position_m
                .map_or(ctx.platform.experiment_distance_m, |r| r[0].hypot(r[2]));
            let residual = |y: &[f64; planar::N]| {
                let drag = model.drag_m_s2(y);
                // Free rotation: dω/dt = 0, so the tangential term vanishes.
                microgravity::residual(l_m, model.kinematics(y).pitch_rate_rad_s, 0.0, drag)
            };
            let g_rotation = microgravity::g_m(l_m, start.pitch_rate_rad_s);
            let rotation = Rotation {
                g_m: g_rotation,
                warning: format!(
                    "the pitch rate alone gives G_m = {g_rotation:.2e} at l_m = {l_m} m (eq 12), \
                     above 1e-5 g for the whole coast"
                ),
            };
            fly(ctx, params, start, model, residual, rotation)
        }
        DynamicsModel::SixDof => {
            let inertia = platform_inertia(ctx.platform).map_err(|e| SimError::Model {
                phase: PhaseName::Coast,
                time_s: start.time_s,
                reason: ModelFailure::InvalidInertia { why: e.message() },
                state: FailureState::flight(*start),
            })?;
            // the rigid body's aerodynamics are not read in the coast (its force is the drag)
            let no_aero = Aerodynamics::default();
            let model = BallisticRigidBody::platform(
                ctx.environment,
                ctx.platform,
                ctx.aero.unwrap_or(&no_aero),
                inertia,
                params.drag_coefficient,
            );
            let position = params.experiment_position_m.unwrap_or([
                ctx.platform.experiment_distance_m,
                0.0,
                0.0,
            ]);
            let residual = |y: &[f64; rigid_body::N]| {
                microgravity::residual_3d(
                    position,
                    model.rate_rad_s(y),
                    model.angular_acceleration_rad_s2(y),
                    model.drag_body_m_s2(y),
                )
            };
            let y0 = model.state_of(start);
            let w0 = model.rate_rad_s(&y0);
            let g_rotation =
                microgravity::residual_3d(position, w0, [0.0; 3], [0.0; 3]).centripetal_g;
            let rotation = Rotation {
                g_m: g_rotation,
                warning: format!(
                    "the body rates at the coast's start {w0:?} rad/s give a centripetal \
                     {g_rotation:.2e} g at the experiment {position:?} m, above 1e-5 g"
                ),
            };
            fly(ctx, params, start, model, residual, rotation)
        }
    }
}

/// The residual of the start's rotation alone (the summary's `g_m_rotation`) and the warning
/// when it is above 1e-5 g.
struct Rotation {
    g_m: f64,
    warning: String,
}

/// The coast with the model `model`, whose residual acceleration at the experiment is
/// `residual`.
fn fly<M: FlightDynamics<N> + Copy, const N: usize>(
    ctx: &PhaseContext<'_>,
    params: &CoastParams,
    start: &FlightState,
    model: M,
    residual: impl Fn(&[f64; N]) -> microgravity::Residual,
    rotation: Rotation,
) -> Result<PhaseResult, SimError> {
    let phase = PhaseName::Coast;
    let start = *start;
    let rhs = |_t: f64, y: &[f64; N], dy: &mut [f64; N]| {
        model.derivatives(y, &Loads::default(), dy);
    };
    let h_entry = params.entry_altitude_m;
    let apogee = |_t: f64, y: &[f64; N]| model.climb_rate_m_s(y);
    let entry = |_t: f64, y: &[f64; N]| model.altitude_m(y) - h_entry;
    let karman = |_t: f64, y: &[f64; N]| model.altitude_m(y) - KARMAN_ALTITUDE_M;
    let mg4 = |_t: f64, y: &[f64; N]| residual(y).total_g - MICROGRAVITY_THRESHOLDS_G[0];
    let mg5 = |_t: f64, y: &[f64; N]| residual(y).total_g - MICROGRAVITY_THRESHOLDS_G[1];
    let events = [
        Event {
            name: CoastEvent::Apogee,
            function: &apogee,
            direction: Direction::Falling,
            action: EventAction::Record,
        },
        Event {
            name: CoastEvent::EntryInterface,
            function: &entry,
            direction: Direction::Falling,
            action: EventAction::Stop,
        },
        Event {
            name: CoastEvent::Altitude100Km,
            function: &karman,
            direction: Direction::Both,
            action: EventAction::Record,
        },
        Event {
            name: CoastEvent::Residual1e4G,
            function: &mg4,
            direction: Direction::Both,
            action: EventAction::Record,
        },
        Event {
            name: CoastEvent::Residual1e5G,
            function: &mg5,
            direction: Direction::Both,
            action: EventAction::Record,
        },
    ];
    let mut warnings = Vec::new();
    let y0 = model.state_of(&start);
    let t0 = start.time_s;
    let rows = (params.max_duration_s.min(2000.0) / params.output_interval_s) as usize;
    let mut columns: Vec<&str> = HISTORY_COLUMNS.to_vec();
    if M::SPATIAL {
        columns.extend(SPATIAL_COLUMNS);
    }
    let width = columns.len();
    let record = params.record_history;
    let mut history = if record {
        History::with_capacity(&columns, rows)
    } else {
        History::with_capacity(&SUMMARY_COLUMNS, rows)
    };
    let observer = |t: f64, y: &[f64; N]| {
        let r = residual(y);
        let k = model.kinematics(y);
        if !record {
            history.push(&[t, k.altitude_m, r.centripetal_g, r.total_g]);
            return;
        }
        let air = model.air_data(y);
        let mut row = [0.0; HISTORY_COLUMNS.len() + SPATIAL_COLUMNS.len()];
        row[..HISTORY_COLUMNS.len()].copy_from_slice(&[
            t,
            k.altitude_m,
            k.downrange_m,
            k.speed_m_s,
            wrapped_deg(k.flight_path_rad),
            wrapped_deg(k.pitch_rad),
            wrapped_deg(k.pitch_rad - k.flight_path_rad),
            k.pitch_rate_rad_s,
            air.density_kg_m3,
            r.drag_g,
            r.centripetal_g,
            r.total_g,
        ]);
        if M::SPATIAL {
            row[HISTORY_COLUMNS.len()..].copy_from_slice(&[
                k.crossrange_m,
                wrapped_deg(air.beta_rad),
                air.total_alpha_rad.to_degrees(),
                k.roll_rate_rad_s,
                k.yaw_rate_rad_s,
                r.tangential_g,
            ]);
        }
        history.push(&row[..width]);
    };
    let sol = if model.altitude_m(&y0) <= h_entry && model.climb_rate_m_s(&y0) <= 0.0 {
        warnings.push(format!(
            "the coast starts at or below the entry interface ({:.1} km) while descending: \
             nothing to integrate",
            h_entry / 1e3
        ));
        ode::integrate(
            rhs,
            t0,
            y0,
            t0,
            &[],
            ctx.integrator,
            Output::EveryStep,
            observer,
        )
    } else {
        ode::integrate(
            rhs,
            t0,
            y0,
            t0 + params.max_duration_s,
            &events,
            ctx.integrator,
            Output::Interval(params.output_interval_s),
            observer,
        )
    }
    .map_err(|source| SimError::Integration { phase, source })?;
    if matches!(sol.termination, Termination::EndTime) && sol.t > t0 {
        return Err(SimError::Model {
            phase,
            time_s: sol.t,
            reason: ModelFailure::NoEntryInterface {
                entry_altitude_m: h_entry,
                max_duration_s: params.max_duration_s,
            },
            state: FailureState::flight(model.flight_state(sol.t, &sol.y, &start)),
        });
    }
    // the six_dof hand-over: its Motion3d (the quaternion renormalised), from the state as
    // integrated
    let end = model.flight_state(sol.t, &sol.y, &start);
    let apogee_hit = sol.events.iter().find(|e| e.name == CoastEvent::Apogee);
    let (apogee_m, time_to_apogee_s) = match apogee_hit {
        Some(e) => (model.altitude_m(&e.y), e.t - t0),
        None => {
            warnings.push(
                "no apogee during the coast (it started descending): apogee figures are NaN"
                    .to_owned(),
            );
            (f64::NAN, f64::NAN)
        }
    };
    // the entry speed and path angle: in three dimensions of the whole velocity (the
    // hand-over's planar fields are its projection on the vertical downrange plane)
    let (entry_velocity_m_s, entry_flight_path_rad) = if M::SPATIAL {
        let k = model.kinematics(&sol.y);
        (k.speed_m_s, k.flight_path_rad)
    } else {
        (end.velocity_m_s, end.flight_path_angle_rad)
    };
    let column = |name: &str| history.column(name).unwrap_or_default();
    let t = column("t_s");
    let g_total = column("g_residual");
    let mut summary = Summary::new();
    summary.set("apogee_m", apogee_m);
    summary.set("time_to_apogee_s", time_to_apogee_s);
    summary.set(
        "time_above_100km_s",
        microgravity::time_above(&t, &column("altitude_m"), KARMAN_ALTITUDE_M),
    );
    summary.set("entry_velocity_m_s", entry_velocity_m_s);
    summary.set("entry_flight_path_deg", entry_flight_path_rad.to_degrees());
    summary.set("g_m_rotation", rotation.g_m);
    summary.set(
        "g_residual_max",
        g_total.iter().copied().fold(f64::NAN, f64::max),
    );
    summary.set(
        "time_below_1e-4_g_s",
        microgravity::time_below(&t, &g_total, MICROGRAVITY_THRESHOLDS_G[0]),
    );
    summary.set(
        "time_below_1e-5_g_s",
        microgravity::time_below(&t, &g_total, MICROGRAVITY_THRESHOLDS_G[1]),
    );
    if rotation.g_m >= MICROGRAVITY_THRESHOLDS_G[1] {
        warnings.push(rotation.warning);
    }
    Ok(PhaseResult {
        phase,
        history,
        summary,
        end: FlightState {
            booster: None,
            ..end
        },
        warnings,
        solver: SolverStats {
            rhs_evaluations: sol.stats.rhs_evaluations,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::AtmosphereModel;
    use crate::environment::Environment;
    use crate::gravity::EarthShape;
    use crate::gravity::{EARTH_RADIUS_M, G0_M_S2, Gravity};
    use crate::vehicle::Platform;

    /// A vacuum coast's context: the SARA platform over a spherical Earth, tight tolerances.
    struct Vacuum {
        environment: Environment,
        platform: Platform,
        integrator: ode::Options,
    }

    impl Vacuum {
        fn new() -> Self {
            Self {
                environment: Environment {
                    atmosphere: AtmosphereModel::Vacuum,
                    ..Environment::default()
                },
                platform: Platform::sara(),
                integrator: ode::Options {
                    rtol: 1e-12,
                    atol: 1e-9,
                    ..ode::Options::default()
                },
            }
        }

        fn run(&self, start: &FlightState) -> Result<PhaseResult, SimError> {
            let ctx = PhaseContext {
                dynamics: crate::dynamics::DynamicsModel::Planar,
                environment: &self.environment,
                platform: &self.platform,
                booster: None,
                aero: None,
                integrator: &self.integrator,
            };
            run(&ctx, &CoastParams::default(), start)
        }
    }

    fn state(h_m: f64, v: f64, gamma_deg: f64, rate: f64) -> FlightState {
        FlightState {
            altitude_m: h_m,
            velocity_m_s: v,
            flight_path_angle_rad: gamma_deg.to_radians(),
            pitch_rad: gamma_deg.to_radians(),
            pitch_rate_rad_s: rate,
            ..FlightState::default()
        }
    }

    /// Vertical launch in vacuum over a spherical Earth: v²/2 = g0 R_E² (1/(R_E+h0) − 1/(R_E+h_a)).
    #[test]
    fn vacuum_vertical_apogee_matches_energy_solution() {
        let (h0, v0) = (125e3, 1544.5);
        let r = Vacuum::new().run(&state(h0, v0, 90.0, 0.0)).unwrap();
        let mu = G0_M_S2 * EARTH_RADIUS_M * EARTH_RADIUS_M;
        let r_a = 1.0 / (1.0 / (EARTH_RADIUS_M + h0) - v0 * v0 / (2.0 * mu));
        let h_a = r_a - EARTH_RADIUS_M;
        let apogee = r.summary.get("apogee_m").unwrap();
        assert!((apogee - h_a).abs() < 1e-3, "apogee {apogee} vs {h_a}");
        // Symmetric arc: entry speed from energy at 100 km.
        let v_e = (v0 * v0
            + 2.0 * mu * (1.0 / (EARTH_RADIUS_M + 100e3) - 1.0 / (EARTH_RADIUS_M + h0)))
            .sqrt();
        let v_end = r.summary.get("entry_velocity_m_s").unwrap();
        assert!((v_end - v_e).abs() < 1e-5, "{v_end} vs {v_e}");
    }

    /// SARA reference (125 km, 1544.5 m/s, 80°) in vacuum: apogee from energy and angular
    /// momentum conservation (the conic), and the rate carried unchanged.
    #[test]
    fn vacuum_inclined_apogee_matches_conic() {
        let (h0, v0, g0deg) = (125e3, 1544.5, 80.0_f64);
        let r = Vacuum::new().run(&state(h0, v0, g0deg, 0.0153)).unwrap();
        let mu = G0_M_S2 * EARTH_RADIUS_M * EARTH_RADIUS_M;
        let r0 = EARTH_RADIUS_M + h0;
        let energy = 0.5 * v0 * v0 - mu / r0;
        let hang = r0 * v0 * g0deg.to_radians().cos();
        // At apogee v = hang/r: hang²/(2 r²) − mu/r = energy → quadratic in 1/r.
        let (a, b, c) = (0.5 * hang * hang, -mu, -energy);
        // The smaller root in 1/r is the apogee (the larger, the perigee).
        let inv_r = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
        let h_a = 1.0 / inv_r - EARTH_RADIUS_M;
        let apogee = r.summary.get("apogee_m").unwrap();
        assert!((apogee - h_a).abs() < 1e-3, "apogee {apogee} vs {h_a}");
        assert!((r.end.pitch_rate_rad_s - 0.0153).abs() < 1e-15);
        // The paper's SARA apogee is "about 250 km".
        assert!((240e3..260e3).contains(&apogee), "{apogee}");
        // No drag: the residual is the rotation alone, constant, so every threshold window is
        // all or nothing.
        let g = r.summary.get("g_m_rotation").unwrap();
        assert!((g - 0.4 * 0.0153f64.powi(2) / G0_M_S2).abs() < 1e-18);
        let duration = r.end.time_s;
        assert!((r.summary.get("time_below_1e-5_g_s").unwrap() - duration).abs() < 1e-9);
        assert!(r.summary.get("time_below_1e-4_g_s").unwrap() > 0.0);
    }

    /// Free rotation keeps the attitude fixed in inertial space, while the local horizontal
    /// under the platform turns nose-down by the downrange angle Δx / R_E (the geometry of a
    /// fixed direction seen from a moving point on a circle): the pitch above the horizon
    /// is θ0 + ω t + Δx / R_E. Over SARA's 80° arc (Δx ≈ 83 km) the horizon turns 0.75°; the
    /// opposite sign would put the attitude 1.5° off at the entry interface.
    #[test]
    fn free_rotation_keeps_the_inertial_attitude_as_the_horizon_turns() {
        for rate in [0.0, 0.0153] {
            let start = state(125e3, 1544.5, 80.0, rate);
            let r = Vacuum::new().run(&start).unwrap();
            let turn = (r.end.downrange_m - start.downrange_m) / EARTH_RADIUS_M;
            assert!(turn > 0.01, "the arc turns the horizon by {turn} rad");
            let expected = start.pitch_rad + rate * (r.end.time_s - start.time_s) + turn;
            assert!(
                (r.end.pitch_rad - expected).abs() < 1e-9,
                "rate {rate}: pitch {} vs {expected}",
                r.end.pitch_rad
            );
        }
    }

    /// With a constant gravity on a flat Earth the coast is the textbook parabola.
    #[test]
    fn flat_earth_constant_gravity_is_a_parabola() {
        let mut flat = Vacuum::new();
        flat.environment.shape = EarthShape::Flat;
        flat.environment.gravity = Gravity::Constant { g_m_s2: 9.8 };
        let (h0, v0, gam) = (125e3, 1500.0, 60.0_f64.to_radians());
        let r = flat.run(&state(h0, v0, gam.to_degrees(), 0.01)).unwrap();
        let w0 = v0 * gam.sin();
        let apogee = h0 + w0 * w0 / (2.0 * 9.8);
        assert!((r.summary.get("apogee_m").unwrap() - apogee).abs() < 1e-6);
        assert!((r.summary.get("time_to_apogee_s").unwrap() - w0 / 9.8).abs() < 1e-8);
        // Pitch integrates the constant rate (no horizon turn on a flat Earth).
        let t = r.end.time_s;
        assert!((r.end.pitch_rad - (gam + 0.01 * t)).abs() < 1e-8);
    }
}
