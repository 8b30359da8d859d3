//! ENTRY: atmospheric entry from the entry interface (about 100 km) to 50 km (paper §6,
//! eqs 13-17, Fig 7).
//!
//! The platform arrives from the coast with the pitch rate the restrainer left it
//! (0.0153 rad/s in the paper) and an arbitrary attitude; the paper runs initial angles of
//! attack of 60°, 120° and 180°. As the dynamic pressure builds up, the slow rotation turns
//! into a pitch oscillation about α = 0 whose amplitude depends on the attitude at entry.
//!
//! Equations: the planar rigid-body model of [`crate::dynamics::planar`] (the paper's eqs 13-15 with
//! its typos corrected, eq 14 second order, plus lift and a spherical Earth unless the
//! environment says flat), integrated by the shared driver of [`super::atmospheric`], which
//! also records the energy-based amplitude, the loads and the Sutton-Graves heat flux.
//! The paper ignores the damping moment between 100 and 50 km; [`DampingMode::Off`] reproduces
//! that, [`DampingMode::Aero`] (the default) keeps the `[aero]` damping.
//!
//! Start: the previous phase's end state (the coast's entry interface) or
//! [`EntryParams::initial`]; [`EntryParams::initial_aoa_rad`] then overrides the angle of attack
//! (the pitch is set to γ + α₀) and [`EntryParams::initial_pitch_rate_rad_s`] the pitch rate.
//! End: the altitude falls through [`EntryParams::end_altitude_m`] (event located to
//! the integrator's event tolerance).
//!
//! With `[dynamics] model = "six_dof"` the same driver flies the rigid body in three
//! dimensions ([`crate::dynamics::rigid_body`]) from the incoming state's 3-D part, or from
//! its planar configuration when it has none (the planar coast's end), and hands its 3-D
//! part on; an angle-of-attack or pitch-rate override starts from the planar configuration.
//!
//! Units: SI, radians; the summary keys name theirs.

use crate::error::SimError;
use crate::history::{HistoryMode, Summary};
use crate::phase::atmospheric::{
    self, EnvelopeForm, EnvelopeParams, FlightSettings, SUTTON_GRAVES_EARTH,
};
use crate::phase::{PhaseContext, PhaseName, PhaseResult, SolverStats};
use crate::state::FlightState;

pub use crate::phase::atmospheric::DampingMode;

/// Parameters of the entry phase, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct EntryParams {
    /// Start state when entry runs first (`[entry.initial]`).
    pub initial: Option<FlightState>,
    /// Angle of attack at the start, overriding the incoming state's, rad.
    pub initial_aoa_rad: Option<f64>,
    /// Pitch rate at the start, overriding the incoming state's, rad/s.
    pub initial_pitch_rate_rad_s: Option<f64>,
    /// The phase ends when the altitude falls through this value, m (default 50 km).
    pub end_altitude_m: f64,
    /// Pitch damping on (the `[aero]` model's) or off (the paper's ENTRY assumption).
    pub damping: DampingMode,
    /// History rows (default every 0.02 s, about 40 samples per oscillation period at the
    /// maximum dynamic pressure of the SARA entry; [`HistoryMode::None`]: the summary only, as
    /// in campaigns; the summary does not depend on it).
    pub history: HistoryMode,
    /// Longest phase duration before it stops with a warning, s (default 3600 s).
    pub max_duration_s: f64,
    /// Sutton-Graves constant k, kg^½/m (default 1.7415e-4, Earth).
    pub sutton_graves_k: f64,
}

impl Default for EntryParams {
    fn default() -> Self {
        Self {
            initial: None,
            initial_aoa_rad: None,
            initial_pitch_rate_rad_s: None,
            end_altitude_m: 50e3,
            damping: DampingMode::Aero,
            history: HistoryMode::Interval(0.02),
            max_duration_s: 3600.0,
            sutton_graves_k: SUTTON_GRAVES_EARTH,
        }
    }
}

impl EntryParams {
    /// `state` with this phase's angle-of-attack and pitch-rate overrides applied.
    pub fn apply_overrides(&self, state: &FlightState) -> FlightState {
        let mut s = *state;
        if let Some(a) = self.initial_aoa_rad {
            s.pitch_rad = s.flight_path_angle_rad + a;
        }
        if let Some(w) = self.initial_pitch_rate_rad_s {
            s.pitch_rate_rad_s = w;
        }
        if self.initial_aoa_rad.is_some() || self.initial_pitch_rate_rad_s.is_some() {
            // an override sets a planar attitude: the incoming 3-D part no longer describes it
            s.motion_3d = None;
        }
        s
    }

    /// The configured entry-interface state (`[entry.initial]` with the overrides), if any.
    pub fn interface_state(&self) -> Option<FlightState> {
        self.initial.as_ref().map(|s| self.apply_overrides(s))
    }
}

/// Runs the entry phase from `start` (the previous phase's end state, or `[entry.initial]`),
/// with the entry's own overrides of the attitude applied.
pub fn run(
    ctx: &PhaseContext<'_>,
    params: &EntryParams,
    start: &FlightState,
) -> Result<PhaseResult, SimError> {
    let phase = PhaseName::Entry;
    let start_state = params.apply_overrides(start);
    let settings = FlightSettings {
        phase,
        end_altitude_m: params.end_altitude_m,
        damping: params.damping,
        history: params.history,
        max_duration_s: params.max_duration_s,
        sutton_graves_k: params.sutton_graves_k,
        envelope: EnvelopeParams {
            form: EnvelopeForm::None,
            ..EnvelopeParams::default()
        },
        settling_threshold_rad: 10f64.to_radians(),
        crossing_tolerance_s: ctx.integrator.event_tolerance_s,
        integrator_method: None,
        rtol: None,
        atol: None,
    };
    let flight = atmospheric::fly(ctx, &settings, &start_state)?;
    let st = &flight.stats;
    let mut summary = Summary::new();
    summary.set(
        "aoa_start_deg",
        start_state.angle_of_attack_rad().to_degrees(),
    );
    summary.set(
        "aoa_amplitude_start_deg",
        st.amplitude_start_rad.to_degrees(),
    );
    summary.set("aoa_end_deg", st.aoa_end_rad.to_degrees());
    summary.set("aoa_amplitude_end_deg", st.amplitude_end_rad.to_degrees());
    summary.set("time_first_aoa_zero_s", st.time_first_aoa_zero_s);
    summary.set("aoa_first_swing_deg", st.first_swing_rad.to_degrees());
    summary.set("time_capture_s", st.time_capture_s);
    // 1 when the rotation was captured into an oscillation (or never was a tumble), 0 when
    // the platform still tumbles at the end (then time_capture_s is NaN: null, an empty cell)
    summary.set(
        "captured",
        if st.time_capture_s.is_nan() { 0.0 } else { 1.0 },
    );
    summary.set("max_axial_g", st.max_axial_g);
    summary.set("time_max_axial_g_s", st.time_max_axial_g_s);
    summary.set("max_lateral_g", st.max_lateral_g);
    summary.set("time_max_lateral_g_s", st.time_max_lateral_g_s);
    summary.set("max_dynamic_pressure_pa", st.max_dynamic_pressure_pa);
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
