//! The mission: the typed, SI specification of a flight, and the runner that chains the phases,
//! handing each one's end state to the next.
//!
//! Around the runner: [`summary`] (the mission's figures of merit), [`requirements`] (the
//! `[requirements]` limits and their evaluation) and [`booster`] (the warning when the spent
//! booster comes back near the platform, checked by [`run_with`]).

pub mod booster;
pub mod geo;
pub mod requirements;
pub mod summary;

pub use requirements::{OutputLimit, RequirementCheck, Requirements, Sense, Verdict, evaluate};
pub use summary::MissionSummary;

use crate::environment::Environment;
use crate::error::SimError;
use crate::history::HistoryMode;
use crate::ode;
use crate::phase::coast::CoastParams;
use crate::phase::descent::DescentParams;
use crate::phase::entry::EntryParams;
use crate::phase::restrainer::RestrainerParams;
use crate::phase::separation::SeparationParams;
use crate::phase::stabilization::StabilizationParams;
use crate::phase::{self, PhaseContext, PhaseName, PhaseResult};
use crate::state::FlightState;
use crate::vehicle::{Booster, Platform};

/// One phase of a mission with its parameters: the elements of [`MissionSpec::phases`].
/// Adding a phase is one variant here; the compiler then lists every match to extend.
// Built once per run, never per step: the stabilisation's start states make its variant the
// largest, and boxing it would change the public API for no measurable gain.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum PhaseSpec {
    /// Spring separation (SEPAR).
    Separation(SeparationParams),
    /// Restrainer cord (RESTR).
    Restrainer(RestrainerParams),
    /// Exo-atmospheric coast.
    Coast(CoastParams),
    /// Atmospheric entry (ENTRY).
    Entry(EntryParams),
    /// Stabilisation (STAB).
    Stabilization(StabilizationParams),
    /// Parachute descent (TRAJDIN).
    Descent(DescentParams),
}

impl PhaseSpec {
    /// Which phase.
    pub fn name(&self) -> PhaseName {
        match self {
            PhaseSpec::Separation(_) => PhaseName::Separation,
            PhaseSpec::Restrainer(_) => PhaseName::Restrainer,
            PhaseSpec::Coast(_) => PhaseName::Coast,
            PhaseSpec::Entry(_) => PhaseName::Entry,
            PhaseSpec::Stabilization(_) => PhaseName::Stabilization,
            PhaseSpec::Descent(_) => PhaseName::Descent,
        }
    }

    /// True when the phase has its own start state (`[<phase>.initial]`), so that it can run
    /// without the phase before it.
    pub fn has_initial(&self) -> bool {
        match self {
            PhaseSpec::Restrainer(p) => p.initial.is_some(),
            _ => self.initial_state().is_some(),
        }
    }

    /// The mission time of the phase's own `[<phase>.initial]` state, if it has one.
    pub fn initial_time_s(&self) -> Option<f64> {
        match self {
            PhaseSpec::Restrainer(p) => p.initial.as_ref().map(|i| i.trajectory.time_s),
            _ => self.initial_state().map(|s| s.time_s),
        }
    }

    /// The phase's own start state as a [`FlightState`] (every phase but the restrainer, whose
    /// initial state also holds the two bodies' relative motion).
    fn initial_state(&self) -> Option<&FlightState> {
        match self {
            PhaseSpec::Separation(p) => p.initial.as_ref(),
            PhaseSpec::Restrainer(_) => None,
            PhaseSpec::Coast(p) => p.initial.as_ref(),
            PhaseSpec::Entry(p) => p.initial.as_ref(),
            PhaseSpec::Stabilization(p) => p.initial.as_ref(),
            PhaseSpec::Descent(p) => p.initial.as_ref(),
        }
    }

    /// Runs the phase from `start` (the previous phase's end), or from its own initial state
    /// when `start` is `None`; neither is [`SimError::NoStartState`].
    fn run(
        &self,
        ctx: &PhaseContext<'_>,
        start: Option<&FlightState>,
    ) -> Result<PhaseResult, SimError> {
        let phase = self.name();
        fn or_initial<'s>(
            start: Option<&'s FlightState>,
            initial: Option<&'s FlightState>,
            phase: PhaseName,
        ) -> Result<&'s FlightState, SimError> {
            start.or(initial).ok_or(SimError::NoStartState { phase })
        }
        let from = |initial| or_initial(start, initial, phase);
        match self {
            PhaseSpec::Separation(p) => phase::separation::run(ctx, p, from(p.initial.as_ref())?),
            PhaseSpec::Restrainer(p) => {
                if start.is_none() && p.initial.is_none() {
                    return Err(SimError::NoStartState { phase });
                }
                phase::restrainer::run(ctx, p, start)
            }
            PhaseSpec::Coast(p) => phase::coast::run(ctx, p, from(p.initial.as_ref())?),
            PhaseSpec::Entry(p) => phase::entry::run(ctx, p, from(p.initial.as_ref())?),
            PhaseSpec::Stabilization(p) => {
                phase::stabilization::run(ctx, p, from(p.initial.as_ref())?)
            }
            PhaseSpec::Descent(p) => phase::descent::run(ctx, p, from(p.initial.as_ref())?),
        }
    }
}

/// Everything a mission needs, in SI units: built from a scenario file by
/// [`crate::scenario`], or directly in code.
#[derive(Clone, Debug, PartialEq)]
pub struct MissionSpec {
    /// Atmosphere, gravity, Earth shape, wind.
    pub environment: Environment,
    /// Where the flight starts on the Earth and the heading of its trajectory plane
    /// (`[environment.site]` with latitude and longitude): with one, every history gets
    /// `latitude_deg` and `longitude_deg` ([`geo`]) and the summary the splashdown's.
    pub site: Option<crate::geodesy::sphere::Site>,
    /// The equations of motion of the phases that offer a choice (`[dynamics] model`).
    pub dynamics: crate::dynamics::DynamicsModel,
    /// The platform.
    pub platform: Platform,
    /// The booster (needed by separation and restrainer).
    pub booster: Option<Booster>,
    /// Integrator settings shared by every phase.
    pub integrator: ode::Options,
    /// The platform's aerodynamics (entry, stabilisation, descent).
    pub aero: Option<crate::aero::Aerodynamics>,
    /// The configured phases, in flight order, at most one of each (keep them so with
    /// [`MissionSpec::set_phase`]).
    pub phases: Vec<PhaseSpec>,
}

/// The accessors of one phase's parameters in [`MissionSpec::phases`].
macro_rules! phase_accessors {
    ($($variant:ident, $params:ty, $get:ident, $get_mut:ident;)*) => {
        $(
            #[doc = concat!("The `", stringify!($get), "` phase's parameters, if configured.")]
            pub fn $get(&self) -> Option<&$params> {
                self.phases.iter().find_map(|p| match p {
                    PhaseSpec::$variant(x) => Some(x),
                    _ => None,
                })
            }

            #[doc = concat!("The `", stringify!($get), "` phase's parameters, mutable.")]
            pub fn $get_mut(&mut self) -> Option<&mut $params> {
                self.phases.iter_mut().find_map(|p| match p {
                    PhaseSpec::$variant(x) => Some(x),
                    _ => None,
                })
            }
        )*
    };
}

impl MissionSpec {
    /// The parts of the spec a phase reads besides its own parameters.
    pub fn context(&self) -> PhaseContext<'_> {
        PhaseContext {
            environment: &self.environment,
            dynamics: self.dynamics,
            platform: &self.platform,
            booster: self.booster.as_ref(),
            aero: self.aero.as_ref(),
            integrator: &self.integrator,
        }
    }

    phase_accessors! {
        Separation, SeparationParams, separation, separation_mut;
        Restrainer, RestrainerParams, restrainer, restrainer_mut;
        Coast, CoastParams, coast, coast_mut;
        Entry, EntryParams, entry, entry_mut;
        Stabilization, StabilizationParams, stabilization, stabilization_mut;
        Descent, DescentParams, descent, descent_mut;
    }

    /// The spec of `phase`, if configured.
    pub fn phase(&self, phase: PhaseName) -> Option<&PhaseSpec> {
        self.phases.iter().find(|p| p.name() == phase)
    }

    /// Configures a phase: replaces the one of the same name, or inserts it in flight order;
    /// then [`MissionSpec::resolve_shared_inputs`] again, as the phases changed.
    pub fn set_phase(&mut self, spec: PhaseSpec) {
        let name = spec.name();
        match self.phases.iter().position(|p| p.name() >= name) {
            Some(i) if self.phases[i].name() == name => self.phases[i] = spec,
            Some(i) => self.phases.insert(i, spec),
            None => self.phases.push(spec),
        }
        self.resolve_shared_inputs();
    }

    /// Removes `phase` from the mission (no effect when it is not configured); then
    /// [`MissionSpec::resolve_shared_inputs`] again.
    pub fn remove_phase(&mut self, phase: PhaseName) {
        self.phases.retain(|p| p.name() != phase);
        self.resolve_shared_inputs();
    }

    /// Resolves what a phase needs of the others into its own parameters, once (the scenario
    /// calls it when it builds the spec; code that builds or edits a spec by hand calls it
    /// after): the separation's joint geometry into the restrainer's, the coast's drag
    /// coefficient into the separation's and the restrainer's trajectory, the entry's
    /// interface state into the stabilisation's envelope inputs. [`MissionSpec::set_phase`] and
    /// [`MissionSpec::remove_phase`] call it; after editing a phase through its `_mut`
    /// accessor, call it again.
    pub fn resolve_shared_inputs(&mut self) {
        let joint = self
            .separation()
            .map(|s| (s.platform_cg_to_joint_m, s.booster_cg_to_joint_m));
        let drag = self
            .coast()
            .map_or(phase::coast::DEFAULT_DRAG_COEFFICIENT, |c| {
                c.drag_coefficient
            });
        let interface = self.entry().and_then(|e| e.interface_state());
        if let Some(s) = self.separation_mut() {
            s.trajectory_drag_coefficient = drag;
        }
        if let Some(r) = self.restrainer_mut() {
            (r.platform_cg_to_joint_m, r.booster_cg_to_joint_m) = joint.unwrap_or((None, None));
            r.trajectory_drag_coefficient = drag;
        }
        if let Some(st) = self.stabilization_mut() {
            st.entry_interface = interface;
        }
    }

    /// Switches off the history sampling of the phases whose summaries do not read it (entry,
    /// stabilisation: every summary value is located inside the integration steps; descent with
    /// `history = "every_step"`: its statistics follow every step with or without rows; the
    /// restrainer: only its first row, the phase's start; the coast: its rows with only the
    /// columns the summaries read).
    /// Campaigns, which keep only the summaries, run this way: the results are the same, the
    /// work and memory less.
    pub fn summaries_only(&mut self) {
        if let Some(r) = self.restrainer_mut() {
            r.record_history = false;
        }
        if let Some(c) = self.coast_mut() {
            c.record_history = false;
        }
        if let Some(e) = self.entry_mut() {
            e.history = HistoryMode::None;
        }
        if let Some(s) = self.stabilization_mut() {
            s.history = HistoryMode::None;
        }
        // the descent's statistics follow every step with "every_step" rows or none, but
        // its rows with "interval": that mode is left as it is
        if let Some(d) = self.descent_mut() {
            if d.history == HistoryMode::EveryStep {
                d.history = HistoryMode::None;
            }
        }
    }

    /// True when the scenario configures `phase`.
    pub fn has_phase(&self, phase: PhaseName) -> bool {
        self.phase(phase).is_some()
    }

    /// True when the scenario gives `phase` its own start state (`[<phase>.initial]`), so that
    /// it can run without the phase before it.
    pub fn has_initial(&self, phase: PhaseName) -> bool {
        self.phase(phase).is_some_and(PhaseSpec::has_initial)
    }

    /// The mission time of `phase`'s own `[<phase>.initial]` state, if it has one.
    pub fn initial_time_s(&self, phase: PhaseName) -> Option<f64> {
        self.phase(phase)?.initial_time_s()
    }

    /// The configured phases, in flight order.
    pub fn configured_phases(&self) -> Vec<PhaseName> {
        self.phases.iter().map(PhaseSpec::name).collect()
    }
}

/// The summary key of a phase's start, as a mission time (s), set by [`run_with`].
pub const MISSION_TIME_START: &str = "mission_time_start_s";
/// The summary key of a phase's end, as a mission time (s), set by [`run_with`].
pub const MISSION_TIME_END: &str = "mission_time_end_s";

/// Where a phase of a run starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StartSource {
    /// From the end state of this phase, which runs just before it (the previous phase the
    /// scenario configures).
    Previous(PhaseName),
    /// From the scenario's own `[<phase>.initial]` state.
    Initial,
}

impl std::fmt::Display for StartSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StartSource::Previous(p) => write!(f, "the end of {p}"),
            StartSource::Initial => f.write_str("initial"),
        }
    }
}

/// How each of `phases` (sorted into flight order, duplicates dropped) starts in a run of
/// exactly those phases, by the rule of [`run_with`]: from the end of the previous configured
/// phase when that one runs too, else from the phase's own `[<phase>.initial]`. A phase that
/// has neither is [`SimError::NoStartState`], found before anything runs.
pub fn start_sources(
    spec: &MissionSpec,
    phases: &[PhaseName],
) -> Result<Vec<(PhaseName, StartSource)>, SimError> {
    let mut order: Vec<PhaseName> = phases.to_vec();
    order.sort();
    order.dedup();
    let configured = spec.configured_phases();
    let mut out = Vec::with_capacity(order.len());
    for phase in order.iter().copied() {
        let previous = configured.iter().rev().find(|p| **p < phase).copied();
        let source = match previous {
            Some(p) if order.contains(&p) => StartSource::Previous(p),
            _ if spec.has_initial(phase) => StartSource::Initial,
            // an unconfigured phase fails as such when it runs
            _ if !spec.has_phase(phase) => StartSource::Initial,
            _ => return Err(SimError::NoStartState { phase }),
        };
        out.push((phase, source));
    }
    Ok(out)
}

/// Runs one phase. A phase that uses up its work budget
/// ([`ode::Options::max_rhs_evaluations`]) fails with [`SimError::WorkBudget`], which names
/// the time reached and the likely cause; one that takes more than
/// [`ode::Options::warn_rhs_evaluations`] finishes with a warning saying so.
pub fn run_phase(
    spec: &MissionSpec,
    phase: PhaseName,
    start: Option<&FlightState>,
) -> Result<PhaseResult, SimError> {
    let result = run_phase_unmapped(spec, phase, start).map(|mut r| {
        let used = r.solver.rhs_evaluations;
        let warn = spec.integrator.warn_rhs_evaluations;
        if used > warn {
            r.warnings.push(work_warning(phase, used, warn, spec));
        }
        r
    });
    result.map_err(|e| match e {
        SimError::Integration {
            phase,
            source: ode::OdeError::WorkBudgetExhausted { t, state, .. },
        } => SimError::WorkBudget {
            phase,
            time_s: t,
            budget: spec.integrator.max_rhs_evaluations,
            hint: work_budget_hint(phase),
            state: format!("{state:?}"),
        },
        other => other,
    })
}

/// The warning of a phase that took `used` right-hand-side evaluations, more than `warn`:
/// the usual causes, with the keys to check.
fn work_warning(phase: PhaseName, used: usize, warn: usize, spec: &MissionSpec) -> String {
    let table = spec.aero.as_ref().is_some_and(|a| a.has_linear_table())
        && matches!(
            phase,
            PhaseName::Entry | PhaseName::Stabilization | PhaseName::Descent
        );
    let cause = if table {
        "an aerodynamic table interpolated linearly in angle of attack (a slope kink at every \
         node, crossed twice per pitch cycle: set aero.table.interpolation, \
         aero.newtonian.interpolation or aero.damping.interpolation to \"monotone_cubic\" or \
         \"cubic_spline\"), "
    } else {
        ""
    };
    format!(
        "{phase} took {used} right-hand-side evaluations (more than \
         integrator.warn_rhs_evaluations = {warn}), which every run of a campaign pays; usual \
         causes: {cause}tolerances tighter than the results need (integrator.rtol, \
         {phase}.rtol), or a motion much faster than a capsule's"
    )
}

/// What most likely made `phase` use up its work budget, naming the keys to check.
fn work_budget_hint(phase: PhaseName) -> String {
    let rate = match phase {
        PhaseName::Entry => format!("{phase}.initial_pitch_rate_rad_s, {phase}.initial"),
        PhaseName::Restrainer => format!("{phase}.initial.omega_p_rad_s, {phase}.initial"),
        _ => format!("{phase}.initial"),
    };
    format!(
        "a motion far faster than a capsule's, e.g. a huge pitch rate or speed ({rate}), \
         tolerances too tight for it (integrator.rtol, integrator.atol), or a very long \
         {phase}.max_duration_s; raise integrator.max_rhs_evaluations only for a run meant to be \
         this long"
    )
}

fn run_phase_unmapped(
    spec: &MissionSpec,
    phase: PhaseName,
    start: Option<&FlightState>,
) -> Result<PhaseResult, SimError> {
    spec.phase(phase)
        .ok_or(SimError::NotConfigured { phase })?
        .run(&spec.context(), start)
}

/// The results of the phases that ran, in flight order.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct MissionResult {
    /// One result per phase that ran.
    pub phases: Vec<PhaseResult>,
}

impl MissionResult {
    /// The result of `phase`, if it ran.
    pub fn phase(&self, phase: PhaseName) -> Option<&PhaseResult> {
        self.phases.iter().find(|p| p.phase == phase)
    }
}

/// Mission-level options (the scenario's `[mission]` table, read as written: every key is
/// optional, in SI).
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MissionOptions {
    /// Warn when the booster comes back within this distance of the platform, m.
    pub booster_warning_distance_m: f64,
}

impl Default for MissionOptions {
    fn default() -> Self {
        Self {
            booster_warning_distance_m: booster::DEFAULT_BOOSTER_WARNING_DISTANCE_M,
        }
    }
}

/// Runs `phases` (sorted into flight order, duplicates dropped) with the default
/// [`MissionOptions`]; see [`run_with`].
pub fn run(spec: &MissionSpec, phases: &[PhaseName]) -> Result<MissionResult, SimError> {
    run_with(spec, phases, &MissionOptions::default())
}

/// Runs `phases` (sorted into flight order, duplicates dropped). A phase starts from the end
/// state of the phase before it when that one ran and is the previous phase the scenario
/// configures (so a scenario without a restrainer chains separation → coast); otherwise it
/// starts from its own initial state.
///
/// Every time in a phase's summary counts from that phase's start, except the two this
/// function appends to each: `mission_time_start_s` and `mission_time_end_s`, the mission
/// times at which the phase started and ended (so an event's mission time is
/// `mission_time_start_s` plus its phase time).
///
/// When a phase that tracks the booster (its end state carries [`FlightState::booster`]) hands
/// over to one that does not, the booster's straight-line relative motion is checked over the
/// next phase's duration ([`booster::approach`]); a return within
/// `options.booster_warning_distance_m` is a warning of that next phase (or of the tracking
/// phase, over an unlimited horizon, when it is the last to run).
pub fn run_with(
    spec: &MissionSpec,
    phases: &[PhaseName],
    options: &MissionOptions,
) -> Result<MissionResult, SimError> {
    let (result, failure) = run_partial(spec, phases, options);
    match failure {
        Some(e) => Err(e),
        None => Ok(result),
    }
}

/// [`run_with`], keeping what finished when a phase fails: the results of the phases that
/// completed before the failing one, and the failure (`None` when every phase ran). The CLI
/// writes the completed phases' outputs before it reports the failure.
pub fn run_partial(
    spec: &MissionSpec,
    phases: &[PhaseName],
    options: &MissionOptions,
) -> (MissionResult, Option<SimError>) {
    let mut order: Vec<PhaseName> = phases.to_vec();
    order.sort();
    order.dedup();
    let configured = spec.configured_phases();
    let mut result = MissionResult::default();
    for phase in order {
        let previous_configured = configured.iter().rev().find(|p| **p < phase).copied();
        let start = result
            .phases
            .last()
            .filter(|r| Some(r.phase) == previous_configured)
            .map(|r| r.end);
        let mut r = match run_phase(spec, phase, start.as_ref()) {
            Ok(r) => r,
            Err(e) => return (result, Some(e)),
        };
        let t_start = start
            .as_ref()
            .map(|s| s.time_s)
            .or_else(|| spec.initial_time_s(phase))
            .unwrap_or(f64::NAN);
        r.summary.set(MISSION_TIME_START, t_start);
        r.summary.set(MISSION_TIME_END, r.end.time_s);
        if let Some(site) = &spec.site {
            geo::locate(&mut r, site, &spec.environment);
        }
        if let Some(from) = start.as_ref() {
            if let (Some(b), None) = (from.booster.as_ref(), r.end.booster.as_ref()) {
                let horizon = r.end.time_s - from.time_s;
                warn_booster(&mut r, b, options, horizon, previous_configured);
            }
        }
        result.phases.push(r);
    }
    if let Some(last) = result.phases.last_mut() {
        if let Some(b) = last.end.booster {
            let after = Some(last.phase);
            warn_booster(last, &b, options, f64::INFINITY, after);
        }
    }
    (result, None)
}

/// Adds the booster-proximity warning to `r` when the booster, as it was at the end of the
/// phase `after`, comes back within the warning distance during `horizon_s`.
fn warn_booster(
    r: &mut PhaseResult,
    b: &crate::state::BoosterState,
    options: &MissionOptions,
    horizon_s: f64,
    after: Option<PhaseName>,
) {
    let d = options.booster_warning_distance_m;
    if let Some(a) = booster::approach(b, d, horizon_s) {
        let after = after.map_or("previous phase", PhaseName::as_str);
        r.warnings.push(booster::warning(&a, d, after));
    }
}
