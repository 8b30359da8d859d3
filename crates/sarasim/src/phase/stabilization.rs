//! STAB: stabilisation of the pitch oscillation in the lower atmosphere, 50 km to the
//! parachute deployment altitude (6 km) (paper §7, eqs 18-21, Figs 8-9).
//!
//! The same planar equations as [`super::entry`] (one driver, [`super::atmospheric`]), now
//! with the pitch-damping moment of eqs 18-19, q S l (C_mq + C_mα̇) ω l / V (the paper's
//! |dm_z/dΩ| = 0.1; a damping moment needs the signed value −0.1). Along the trajectory the
//! phase writes, next to the numerical (energy-based) amplitude `aoa_amplitude_deg`, the
//! analytic envelope `envelope_aoa_deg` of eq 20 as corrected in `docs/references.md` §4
//! ([`EnvelopeForm::TobakAllen`] by default, [`EnvelopeForm::Allen`], or the paper's printed
//! reading [`EnvelopeForm::Paper`]), the Sutton-Graves heat flux and the lateral load factor
//! G_l = C_N q S / (m g0) (eq 21).
//!
//! Summary: `settling_time_s` is the time from the phase start (50 km) after which the
//! amplitude stays below [`StabilizationParams::settling_threshold_rad`] (10°); NaN when it
//! ends above. `lateral_g_at_max_q` is |C_N(α_a)| q S/(m g0) at the maximum dynamic pressure,
//! α_a the amplitude there: the lateral load the oscillation reaches at max q, the quantity of
//! the paper's "G_l > 5 g" (the instantaneous G_l at that instant depends on the phase of the
//! oscillation).
//!
//! With `[dynamics] model = "six_dof"` the driver flies the rigid body in three dimensions
//! (as the entry does), the summary's `max_lateral_g` being the total lateral load's maximum.
//!
//! Units: SI, radians; the summary keys name theirs.

use crate::atmosphere::AtmosphereModel;
use crate::error::{FailureState, ModelFailure, SimError};
use crate::history::{HistoryMode, Summary};
use crate::ode;
use crate::phase::atmospheric::{self, EnvelopeParams, FlightSettings, SUTTON_GRAVES_EARTH};
use crate::phase::{PhaseContext, PhaseName, PhaseResult, SolverStats};
use crate::state::FlightState;

pub use crate::phase::atmospheric::{DampingMode, EnvelopeForm};

/// Scale height used by the [`EnvelopeForm::Allen`] and [`EnvelopeForm::Paper`] envelopes
/// when neither the scenario nor an exponential atmosphere gives one, m: the least-squares fit
/// of the US76 density over 0-100 km (`docs/references.md` §2: 6.96 km).
pub const DEFAULT_SCALE_HEIGHT_M: f64 = 7.0e3;

/// The analytic envelope as configured; unset entry values are taken from the entry phase's
/// configured initial state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnvelopeSettings {
    /// Which envelope.
    pub form: EnvelopeForm,
    /// Scale height H_s = 1/β of the exponential atmosphere the formula assumes, m. Default:
    /// the environment's exponential atmosphere, else [`DEFAULT_SCALE_HEIGHT_M`].
    pub scale_height_m: Option<f64>,
    /// Entry-interface pitch rate θ̇_E (the paper's ω_p), rad/s. Default: the entry phase's
    /// initial pitch rate.
    pub entry_rate_rad_s: Option<f64>,
    /// Entry-interface speed V_E, m/s ([`EnvelopeForm::Allen`]). Default: the entry phase's
    /// initial state.
    pub entry_velocity_m_s: Option<f64>,
    /// Entry-interface flight-path angle above the horizontal (negative), rad
    /// ([`EnvelopeForm::Allen`]). Default: the entry phase's initial state.
    pub entry_flight_path_rad: Option<f64>,
}

/// Parameters of the stabilization phase, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilizationParams {
    /// Start state when stabilisation runs first (`[stabilization.initial]`).
    pub initial: Option<FlightState>,
    /// The phase ends when the altitude falls through this value, m (default 6 km, the
    /// parachute deployment).
    pub end_altitude_m: f64,
    /// Pitch damping on (default) or off.
    pub damping: DampingMode,
    /// The analytic envelope written next to the numerical amplitude.
    pub envelope: EnvelopeSettings,
    /// Amplitude the oscillation must stay below to count as settled, rad (default 10°).
    pub settling_threshold_rad: f64,
    /// History rows (default every 0.02 s; [`HistoryMode::None`]: the summary only, as in
    /// campaigns; the summary does not depend on it).
    pub history: HistoryMode,
    /// Longest phase duration before it stops with a warning, s (default 3600 s).
    pub max_duration_s: f64,
    /// Sutton-Graves constant k, kg^½/m (default 1.7415e-4, Earth).
    pub sutton_graves_k: f64,
    /// Integration method for this phase instead of the mission's `integrator.method`
    /// (default `None`: the mission's). Scenarios set DOP853 here under
    /// `[integrator] method = "auto"`.
    pub integrator_method: Option<ode::Method>,
    /// Relative tolerance for this phase instead of the mission's (default `None`).
    pub rtol: Option<f64>,
    /// Absolute tolerance for this phase instead of the mission's (default `None`).
    pub atol: Option<f64>,
    /// The entry's configured interface state (`[entry.initial]` with the entry's overrides),
    /// the envelope's default inputs: set by the scenario from the entry section.
    pub entry_interface: Option<FlightState>,
}

impl Default for StabilizationParams {
    fn default() -> Self {
        Self {
            initial: None,
            end_altitude_m: 6e3,
            damping: DampingMode::Aero,
            envelope: EnvelopeSettings::default(),
            settling_threshold_rad: 10f64.to_radians(),
            history: HistoryMode::Interval(0.02),
            max_duration_s: 3600.0,
            sutton_graves_k: SUTTON_GRAVES_EARTH,
            integrator_method: None,
            rtol: None,
            atol: None,
            entry_interface: None,
        }
    }
}

/// Resolves the envelope inputs: explicit values, else the environment and the entry phase's
/// configured interface state ([`StabilizationParams::entry_interface`]).
fn resolve_envelope(
    ctx: &PhaseContext<'_>,
    params: &StabilizationParams,
) -> Result<EnvelopeParams, ModelFailure> {
    let settings = &params.envelope;
    let mut p = EnvelopeParams {
        form: settings.form,
        ..EnvelopeParams::default()
    };
    if !matches!(settings.form, EnvelopeForm::Allen | EnvelopeForm::Paper) {
        return Ok(p);
    }
    p.inverse_scale_height_1_m = match (settings.scale_height_m, &ctx.environment.atmosphere) {
        (Some(h), _) => 1.0 / h,
        (None, AtmosphereModel::Exponential(e)) => e.inverse_scale_height_1_m,
        (None, _) => 1.0 / DEFAULT_SCALE_HEIGHT_M,
    };
    let interface = params.entry_interface;
    let form = match settings.form {
        EnvelopeForm::Allen => "Allen",
        _ => "Paper",
    };
    let missing = |key| ModelFailure::EnvelopeInputMissing { form, key };
    p.entry_rate_rad_s = settings
        .entry_rate_rad_s
        .or(interface.map(|s| s.pitch_rate_rad_s))
        .ok_or_else(|| missing("entry_rate_rad_s"))?;
    if settings.form == EnvelopeForm::Allen {
        p.entry_velocity_m_s = settings
            .entry_velocity_m_s
            .or(interface.map(|s| s.velocity_m_s))
            .ok_or_else(|| missing("entry_velocity_m_s"))?;
        let gamma = settings
            .entry_flight_path_rad
            .or(interface.map(|s| s.flight_path_angle_rad))
            .ok_or_else(|| missing("entry_flight_path_deg"))?;
        p.entry_sin_path = (-gamma).sin();
    }
    Ok(p)
}

/// Runs the stabilization phase from `start` (the previous phase's end state, or
/// `[stabilization.initial]`).
pub fn run(
    ctx: &PhaseContext<'_>,
    params: &StabilizationParams,
    start: &FlightState,
) -> Result<PhaseResult, SimError> {
    let phase = PhaseName::Stabilization;
    let start_state = *start;
    let envelope = resolve_envelope(ctx, params).map_err(|reason| SimError::Model {
        phase,
        time_s: start_state.time_s,
        reason,
        state: FailureState::flight(start_state),
    })?;
    let settings = FlightSettings {
        phase,
        end_altitude_m: params.end_altitude_m,
        damping: params.damping,
        history: params.history,
        max_duration_s: params.max_duration_s,
        sutton_graves_k: params.sutton_graves_k,
        envelope,
        settling_threshold_rad: params.settling_threshold_rad,
        crossing_tolerance_s: ctx.integrator.event_tolerance_s,
        integrator_method: params.integrator_method,
        rtol: params.rtol,
        atol: params.atol,
    };
    let flight = atmospheric::fly(ctx, &settings, &start_state)?;
    let st = &flight.stats;
    let mut summary = Summary::new();
    summary.set(
        "aoa_amplitude_start_deg",
        st.amplitude_start_rad.to_degrees(),
    );
    summary.set("aoa_amplitude_end_deg", st.amplitude_end_rad.to_degrees());
    // The Tobak-Allen envelope is a bound on |α|, an amplitude like aoa_amplitude_end_deg:
    // 180° means tumbling, so the formula's values above it are reported as 180°.
    summary.set(
        "envelope_aoa_amplitude_end_deg",
        st.envelope_end_rad.min(std::f64::consts::PI).to_degrees(),
    );
    summary.set("aoa_end_deg", st.aoa_end_rad.to_degrees());
    summary.set("settling_time_s", st.settling_time_s);
    summary.set("max_lateral_g", st.max_lateral_g);
    summary.set("time_max_lateral_g_s", st.time_max_lateral_g_s);
    summary.set("lateral_g_at_max_q", st.lateral_g_at_max_q);
    summary.set(
        "aoa_amplitude_at_max_q_deg",
        st.amplitude_at_max_q_rad.to_degrees(),
    );
    summary.set("max_axial_g", st.max_axial_g);
    summary.set("time_max_axial_g_s", st.time_max_axial_g_s);
    summary.set("max_dynamic_pressure_pa", st.max_dynamic_pressure_pa);
    summary.set(
        "altitude_max_dynamic_pressure_m",
        st.altitude_max_dynamic_pressure_m,
    );
    summary.set(
        "time_max_dynamic_pressure_s",
        st.time_max_dynamic_pressure_s,
    );
    summary.set("velocity_end_m_s", st.velocity_end_m_s);
    summary.set("mach_end", st.mach_end);
    summary.set("duration_s", st.duration_s);
    summary.set("max_heat_flux_w_m2", st.max_heat_flux_w_m2);
    summary.set("heat_load_j_m2", st.heat_load_j_m2);
    Ok(PhaseResult {
        phase,
        history: flight.history,
        summary,
        end: flight.end,
        warnings: flight.warnings,
        solver: SolverStats {
            rhs_evaluations: st.rhs_evaluations,
        },
    })
}
