//! The integration driver shared by the entry (ENTRY) and stabilisation (STAB) phases: both
//! integrate the same rigid-body equations between two altitudes and differ only in settings
//! (pitch damping on or off, the analytic envelope, the end altitude). The equations are the
//! scenario's choice ([`PhaseContext::dynamics`]): the planar rigid body
//! ([`crate::dynamics::planar`], the paper's eqs 13-15 and 18 corrected) or the rigid body in
//! three dimensions ([`crate::dynamics::rigid_body`]); the driver, its recorder and its events
//! are generic over the model ([`FlightDynamics`]) and read the state only through it.
//!
//! Along the trajectory the recorder ([`ode::Observer`]) follows every accepted step: the
//! summary's maxima, crossing times and integrals are located inside the steps on the dense
//! output (`phase::extremum`; docs/models.md, "Statistics from the steps"), so they do not
//! depend on the history's interval, and a run without history (campaigns) gives the same
//! summary. The history rows, when wanted, are sampled on the grid t0 + k·dt inside the
//! steps (no allocation in the right-hand side; the history's capacity is reserved up front).
//! Recorded quantities:
//!
//! - **Energy-based oscillation amplitude** α_a. With the dynamic pressure and Mach frozen at
//!   their current values, the pitch motion relative to the velocity conserves
//!   E = ½ J α̇² + P(α), P(α) = −q S l ∫₀^α C_m(α', M) dα'. The amplitude is the turning point:
//!   the smallest α_a ≥ |α| (on the side α is on) with P(α_a) = E, or 180° when E exceeds the
//!   potential all the way to 180° (the platform tumbles). Unlike the last peak of |α| it is
//!   defined at every sample, does not lag by half a period, and for slowly varying q it is the
//!   adiabatic amplitude the envelope formulas describe. For the linear law (C_m = −C_mα sin α)
//!   P(α) = q S l C_mα (1 − cos α) and the turning point is in closed form,
//!   sin²(α_a/2) = sin²(α/2) + J α̇² / (4 q S l C_mα); for the other models P is integrated with
//!   the trapezoid rule on 0.5° steps and the crossing solved exactly for C_m linear within the
//!   step.
//! - **Stagnation heat flux** (Sutton & Graves 1971): q̇ = k √(ρ / r_n) V³, k = 1.7415e-4
//!   kg^½/m for Earth air, r_n the nose radius; the heat load ∫ q̇ dt by the corrected
//!   trapezoid rule over the steps (Gauss-Legendre panels of the dense output on long steps).
//! - **Load factors**: axial C_A q S / (m g0) and lateral G_l = C_N q S / (m g0) (eq 21).
//! - In three dimensions (the history columns after the planar ones: crossrange, β, α_t, the roll,
//!   yaw and coning rates, the total lateral load): the energy amplitude is measured in the total
//!   angle of attack α_t with the body's transverse rate relative to the air velocity
//!   ([`crate::dynamics::Oscillation`]; the planar amplitude in the planar limit, otherwise an
//!   upper bound of α_t: the spherical pendulum's energy without its angular momentum about
//!   the velocity); the summary's `max_lateral_g` is the total lateral load's maximum.
//! - Optionally the **analytic amplitude envelope** ([`EnvelopeForm`], `docs/references.md` §4).
//!
//! Aerodynamic tables with the `error` Mach policy are checked at every step end; the first
//! step end outside the table ends the phase with [`SimError::Model`] at that time.
//!
//! Units: SI inside; the history's angle columns are in degrees, as their names say.
//!
//! Layout: `amplitude` (the energy-based amplitude and the aerodynamic slopes), `recorder`
//! (the observer of the steps: statistics and history rows); the settings, the history's
//! columns and `fly` here.

mod amplitude;
mod recorder;
#[cfg(test)]
mod tests;

use recorder::Recorder;

use crate::aero::{Aerodynamics, PitchDamping};
use crate::dynamics::planar::PlanarModel;
use crate::dynamics::rigid_body::{RigidBodyModel, platform_inertia};
use crate::dynamics::{DynamicsModel, FlightDynamics, Loads};
use crate::error::{FailureState, ModelFailure, SimError};
use crate::history::{History, HistoryMode};
use crate::ode::{self, Direction, Event, EventAction, EventId, Output, Termination};
use crate::phase::{PhaseContext, PhaseName};
use crate::state::FlightState;

/// Sutton-Graves constant for Earth air, kg^½/m (q̇ in W/m² with ρ in kg/m³, r_n in m, V in m/s).
pub const SUTTON_GRAVES_EARTH: f64 = 1.7415e-4;

/// Whether the pitch-damping moment acts in a phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DampingMode {
    /// The aerodynamic model's C_mq + C_mα̇ (the `[aero]` section).
    #[default]
    Aero,
    /// No damping moment: the paper's ENTRY assumption for 100-50 km (§6: "it is possible to
    /// ignore the forces and moments caused by the platform rotation").
    Off,
}

/// Which analytic amplitude envelope the stabilisation phase writes next to the numerical one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EnvelopeForm {
    /// No envelope column.
    None,
    /// Tobak & Allen (1958), corrected eq 20 in ratio form, anchored at the energy amplitude
    /// α₁ at the phase start and evaluated along the computed trajectory in its WKB form
    /// α_env = α₁ √(ω₁/ω) exp(−½ ∫ c dt), ω² = |C_mα| q S l / J,
    /// c = q S C_Lα / (m V) − q S l² (C_mq + C_mα̇) / (J V). On a straight path in an
    /// exponential atmosphere with constant coefficients this is exactly
    /// α₁ (ρ₁/ρ)^¼ exp{−S(ρ − ρ₁)/(4 m β sinγ) [C_Lα − C_D − (m l²/J)(C_mq + C_mα̇)]}.
    #[default]
    TobakAllen,
    /// Allen's capture solution from the entry rate θ̇_E (the corrected eq 20, `docs/references.md`
    /// §4): α_env = (θ̇_E/V_E) [2π² J / (β² sin²γ_E |C_mα| ρ S l)]^¼
    /// exp{−S ρ/(4 m β sinγ_E) [C_Lα − C_D − (m l²/J)(C_mq + C_mα̇)]}, with the entry-interface
    /// speed V_E and path angle γ_E, evaluated at the local density.
    Allen,
    /// The paper's eq 20 as printed (parentheses repaired): the constant 4 instead of 2π²,
    /// the local speed V₀ and local path angle θ instead of the entry values, the normal-force
    /// slope dC_y/dα instead of the lift slope C_Lα. Reproduces the paper's STAB reading.
    Paper,
}

/// Inputs of the analytic envelope, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnvelopeParams {
    /// Which form.
    pub form: EnvelopeForm,
    /// Atmosphere parameter β = 1/H_s of eq 16 (the paper's γ), 1/m; [`EnvelopeForm::Allen`]
    /// and [`EnvelopeForm::Paper`] only.
    pub inverse_scale_height_1_m: f64,
    /// Pitch rate at the entry interface θ̇_E (the paper's ω_p), rad/s.
    pub entry_rate_rad_s: f64,
    /// Speed at the entry interface V_E, m/s ([`EnvelopeForm::Allen`]).
    pub entry_velocity_m_s: f64,
    /// sin of the path angle below the horizontal at the entry interface
    /// ([`EnvelopeForm::Allen`]).
    pub entry_sin_path: f64,
}

/// Settings of one run of the shared driver.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FlightSettings {
    /// The phase being run (for errors and messages).
    pub phase: PhaseName,
    /// The phase ends when the altitude falls through this value, m.
    pub end_altitude_m: f64,
    /// Pitch damping on or off.
    pub damping: DampingMode,
    /// History rows (the statistics do not depend on them).
    pub history: HistoryMode,
    /// The phase stops (with a warning) after this long, s.
    pub max_duration_s: f64,
    /// Sutton-Graves constant, kg^½/m.
    pub sutton_graves_k: f64,
    /// The analytic envelope, if any.
    pub envelope: EnvelopeParams,
    /// Amplitude below which the oscillation counts as settled, rad.
    pub settling_threshold_rad: f64,
    /// Tolerance on the times of crossings (α through zero, the amplitude through 180° or
    /// the settling threshold), s: the integrator's event tolerance.
    pub crossing_tolerance_s: f64,
    /// Integration method instead of the mission's (`None`: the mission's).
    pub integrator_method: Option<crate::ode::Method>,
    /// Relative tolerance instead of the mission's (`None`: the mission's).
    pub rtol: Option<f64>,
    /// Absolute tolerance instead of the mission's (`None`: the mission's).
    pub atol: Option<f64>,
}

/// Scalar results of one run, SI (angles in rad, times from the phase start unless named
/// otherwise).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct FlightStats {
    pub duration_s: f64,
    pub amplitude_start_rad: f64,
    pub amplitude_end_rad: f64,
    pub envelope_end_rad: f64,
    pub aoa_end_rad: f64,
    pub mach_end: f64,
    pub velocity_end_m_s: f64,
    pub max_axial_g: f64,
    pub time_max_axial_g_s: f64,
    pub max_lateral_g: f64,
    pub time_max_lateral_g_s: f64,
    pub max_dynamic_pressure_pa: f64,
    pub time_max_dynamic_pressure_s: f64,
    pub altitude_max_dynamic_pressure_m: f64,
    pub amplitude_at_max_q_rad: f64,
    pub lateral_g_at_max_q: f64,
    pub max_heat_flux_w_m2: f64,
    pub heat_load_j_m2: f64,
    /// First time α crosses zero nose-forward (cos α > 0), NaN if never.
    pub time_first_aoa_zero_s: f64,
    /// Largest |α| between the first and the second nose-forward zero crossings (the first
    /// swing of the oscillation), NaN if α never crosses zero.
    pub first_swing_rad: f64,
    /// Right-hand-side evaluations of the integration.
    pub rhs_evaluations: usize,
    /// Last time the platform was tumbling (amplitude 180°): 0 if it never tumbled, NaN if
    /// it was still tumbling at the phase end (never captured).
    pub time_capture_s: f64,
    /// Time after which the amplitude stays below the threshold; NaN if it ends above.
    pub settling_time_s: f64,
}

/// What the driver hands back to the phase.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Flight {
    pub history: History,
    pub end: FlightState,
    pub stats: FlightStats,
    pub warnings: Vec<String>,
}

/// History columns written by both phases; the envelope column is appended when requested.
pub(crate) const COLUMNS: [&str; 16] = [
    "t_s",
    "altitude_m",
    "downrange_m",
    "velocity_m_s",
    "flight_path_deg",
    "pitch_deg",
    "aoa_deg",
    "aoa_amplitude_deg",
    "pitch_rate_rad_s",
    "mach",
    "dynamic_pressure_pa",
    "axial_g",
    "lateral_g",
    "heat_flux_w_m2",
    "heat_load_j_m2",
    "density_kg_m3",
];

/// The columns a flight in three dimensions adds (after the envelope column, if any): the
/// crossrange, the sideslip β = asin(v/V), the total angle of attack α_t, the roll and yaw
/// body rates, the coning rate ([`crate::dynamics::Oscillation`]) and the total lateral load
/// |C_N(α_t)| q S/(m g0).
pub(crate) const SPATIAL_COLUMNS: [&str; 7] = [
    "crossrange_m",
    "beta_deg",
    "total_aoa_deg",
    "roll_rate_rad_s",
    "yaw_rate_rad_s",
    "coning_rate_rad_s",
    "total_lateral_g",
];

/// Name of the envelope column.
pub(crate) const ENVELOPE_COLUMN: &str = "envelope_aoa_deg";

/// Sutton-Graves stagnation-point convective heat flux q̇ = k √(ρ / r_n) V³, W/m².
pub fn sutton_graves_heat_flux_w_m2(
    k: f64,
    density_kg_m3: f64,
    nose_radius_m: f64,
    speed_m_s: f64,
) -> f64 {
    k * (density_kg_m3 / nose_radius_m).sqrt() * speed_m_s.powi(3)
}

/// The entry/stabilisation driver's integrator event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum AtmosphericEvent {
    /// The altitude falls through the phase's end altitude (stops).
    EndAltitude,
}

impl EventId for AtmosphericEvent {
    fn name(self) -> &'static str {
        match self {
            Self::EndAltitude => "end_altitude",
        }
    }
}

/// Integrates the scenario's equations of motion ([`PhaseContext::dynamics`]) from `start`
/// until the altitude falls through `settings.end_altitude_m` (or `max_duration_s` passes),
/// recording the history.
pub(crate) fn fly(
    ctx: &PhaseContext<'_>,
    settings: &FlightSettings,
    start: &FlightState,
) -> Result<Flight, SimError> {
    let phase = settings.phase;
    let model_error = |reason| SimError::Model {
        phase,
        time_s: start.time_s,
        reason,
        state: FailureState::flight(*start),
    };
    let Some(aero) = ctx.aero else {
        return Err(model_error(ModelFailure::NoAerodynamics));
    };
    if start.altitude_m <= settings.end_altitude_m {
        return Err(model_error(ModelFailure::StartBelowEnd {
            start_altitude_m: start.altitude_m,
            end_altitude_m: settings.end_altitude_m,
        }));
    }
    // one clone per run, so that the damping can be switched off without touching the spec
    let aero_used = match settings.damping {
        DampingMode::Aero => aero.clone(),
        DampingMode::Off => Aerodynamics {
            damping: PitchDamping::None,
            ..aero.clone()
        },
    };
    match ctx.dynamics {
        DynamicsModel::Planar => {
            let model = PlanarModel {
                environment: ctx.environment,
                platform: ctx.platform,
                aero: &aero_used,
                ground_altitude_m: 0.0,
            };
            fly_model(ctx, settings, start, model, &aero_used)
        }
        DynamicsModel::SixDof => {
            let inertia = platform_inertia(ctx.platform)
                .map_err(|e| model_error(ModelFailure::InvalidInertia { why: e.message() }))?;
            let model = RigidBodyModel {
                environment: ctx.environment,
                platform: ctx.platform,
                aero: &aero_used,
                inertia,
                ground_altitude_m: 0.0,
            };
            fly_model(ctx, settings, start, model, &aero_used)
        }
    }
}

/// [`fly`] with the model `model` (of the platform with aerodynamics `aero`).
fn fly_model<M: FlightDynamics<N> + Copy, const N: usize>(
    ctx: &PhaseContext<'_>,
    settings: &FlightSettings,
    start: &FlightState,
    model: M,
    aero: &Aerodynamics,
) -> Result<Flight, SimError> {
    let phase = settings.phase;
    let mut warnings = Vec::new();
    let nose_radius_m = ctx.platform.nose_radius_m;
    if nose_radius_m.is_nan() || nose_radius_m <= 0.0 {
        warnings.push(format!(
            "platform nose radius is {nose_radius_m} m: the heat flux is not computed"
        ));
    }
    let with_envelope = settings.envelope.form != EnvelopeForm::None;
    let mut columns: Vec<&str> = COLUMNS.to_vec();
    if with_envelope {
        columns.push(ENVELOPE_COLUMN);
    }
    if M::SPATIAL {
        columns.extend(SPATIAL_COLUMNS);
    }
    // capacity: twice the time to fall at the start's sink rate, plus two minutes of slow
    // subsonic fall, bounded by the maximum duration
    let sink = (-start.velocity_m_s * start.flight_path_angle_rad.sin()).max(100.0);
    let expected_s = (2.0 * (start.altitude_m - settings.end_altitude_m) / sink + 120.0)
        .min(settings.max_duration_s);
    let rows = settings
        .history
        .interval_s()
        .map_or(0, |dt| ((expected_s / dt) as usize).saturating_add(16));
    let mut recorder = Recorder::new(
        model,
        ctx.platform,
        aero,
        settings,
        nose_radius_m,
        with_envelope,
        start.time_s,
        History::with_capacity(&columns, rows),
    );

    let end_altitude = settings.end_altitude_m;
    let altitude_event = move |_t: f64, y: &[f64; N]| model.altitude_m(y) - end_altitude;
    let events = [Event {
        name: AtmosphericEvent::EndAltitude,
        function: &altitude_event,
        direction: Direction::Falling,
        action: EventAction::Stop,
    }];
    let y0 = model.state_of(start);
    let t0 = start.time_s;
    let mut options = *ctx.integrator;
    if let Some(method) = settings.integrator_method {
        options.method = method;
    }
    if let Some(r) = settings.rtol {
        options.rtol = r;
    }
    if let Some(a) = settings.atol {
        options.atol = a;
    }
    // the rates at the start are taken over a millisecond (no step is known yet)
    recorder.begin(t0, &y0, 1e-3);
    let solution = ode::integrate_observed(
        |_t, y, dy| FlightDynamics::derivatives(&model, y, &Loads::default(), dy),
        t0,
        y0,
        t0 + settings.max_duration_s,
        &events,
        &options,
        Output::None,
        &mut recorder,
    )
    .map_err(|source| SimError::Integration { phase, source })?;
    if solution.termination == Termination::EndTime {
        warnings.push(format!(
            "the {phase} phase stopped after {} s at {:.1} m, above its end altitude {:.1} m",
            settings.max_duration_s,
            model.altitude_m(&solution.y),
            end_altitude
        ));
    }
    if let Some((t, e, y)) = recorder.mach_error {
        return Err(SimError::Model {
            phase,
            time_s: t,
            reason: e.into(),
            state: FailureState::flight(model.flight_state(t, &y, start)),
        });
    }
    let end = model.flight_state(solution.t, &solution.y, start);
    let (history, mut stats) = recorder.finish(solution.t, &solution.y);
    stats.rhs_evaluations = solution.stats.rhs_evaluations;
    Ok(Flight {
        history,
        end,
        stats,
        warnings,
    })
}
