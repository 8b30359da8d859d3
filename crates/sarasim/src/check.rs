//! Checks of a vehicle that a valid scenario can still fail: values each fine on its own that
//! together fly nonsense (a CG outside the aerodynamic body, a Newtonian body shorter than the
//! platform, a capsule that is unstable nose first or trims base first, a parachute deployed
//! above its rating, a phase that needs an enormous number of steps). `sarasim check` prints
//! them, and `sarasim run` prints the same ones; they never stop a run.
//!
//! Two kinds, as pure functions:
//! - [`before_flight`]: from the scenario alone (geometry);
//! - [`after_flight`]: from the scenario and its nominal flight (the entry's start Mach for
//!   the static stability, each parachute's deployment state, each phase's integrator work).

use std::fmt;

use crate::aero::{AeroModel, StaticModel};
use crate::atmosphere::Atmosphere;
use crate::mission::MissionResult;
use crate::phase::PhaseName;
use crate::scenario::Scenario;

/// Right-hand-side evaluations per step of the Dormand-Prince 5(4) pair (7 stages, the last
/// reused as the next step's first), to turn a phase's evaluation count into steps.
pub const EVALUATIONS_PER_STEP: usize = 6;

/// Steps above which a phase is reported as needing too many ([`after_flight`]).
pub const MAX_STEPS: usize = 100_000;

/// Fraction of the platform's length a Newtonian body may fall short of before it is reported.
pub const BODY_LENGTH_SHORTFALL: f64 = 0.1;

/// Half-width of the central difference for dC_m/dα, rad (1°).
const SLOPE_STEP_RAD: f64 = 1.0 * std::f64::consts::PI / 180.0;

/// One warning about a vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleWarning {
    /// The scenario key it is about (`platform.cg_from_nose_m`).
    pub key_path: String,
    /// What is wrong, with the numbers, and what to do.
    pub message: String,
}

impl fmt::Display for VehicleWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}`: {}", self.key_path, self.message)
    }
}

fn warning(key_path: impl Into<String>, message: impl Into<String>) -> VehicleWarning {
    VehicleWarning {
        key_path: key_path.into(),
        message: message.into(),
    }
}

/// The length of the aerodynamic body (the Newtonian profile's, else the platform's) and the
/// CG's distance from its nose, m.
fn body_and_cg(scenario: &Scenario) -> (f64, f64, &'static str) {
    let platform = &scenario.spec.platform;
    match scenario.spec.aero.as_ref().map(|a| &a.model) {
        Some(StaticModel::Newtonian(n)) => {
            let length = n
                .model
                .profile
                .points()
                .iter()
                .map(|p| p.0)
                .fold(0.0, f64::max);
            (length, n.model.cg_from_nose_m, "the Newtonian body")
        }
        _ => (
            platform.length_m,
            platform.cg_from_nose_m,
            "the platform (platform.length_m)",
        ),
    }
}

/// Warnings from the scenario alone: the CG outside the aerodynamic body; a Newtonian body
/// shorter than the platform by more than [`BODY_LENGTH_SHORTFALL`].
pub fn before_flight(scenario: &Scenario) -> Vec<VehicleWarning> {
    let mut out = Vec::new();
    let (body, cg, what) = body_and_cg(scenario);
    if scenario.spec.aero.is_some() && (cg < 0.0 || cg > body) {
        out.push(warning(
            "platform.cg_from_nose_m",
            format!(
                "the CG is {cg} m from the nose, outside {what}, which runs from 0 to {body:.3} \
                 m: the aerodynamic moments about it are not the vehicle's; give the CG's \
                 position (platform.cg_from_nose_m, default length_m / 2) or the whole body"
            ),
        ));
    }
    let platform_length = scenario.spec.platform.length_m;
    if matches!(
        scenario.spec.aero.as_ref().map(|a| &a.model),
        Some(StaticModel::Newtonian(_))
    ) && body < (1.0 - BODY_LENGTH_SHORTFALL) * platform_length
    {
        out.push(warning(
            "aero.newtonian",
            format!(
                "the Newtonian body is {body:.3} m long, the platform {platform_length} m \
                 (platform.length_m): the flow over the rest of the body is left out, which \
                 moves the centre of pressure forward; describe the whole profile (length_m, \
                 or the last point of `profile`)"
            ),
        ));
    }
    out
}

/// dC_m/dα at `alpha_rad` and `mach` (central difference), 1/rad.
fn moment_slope(model: &StaticModel, alpha_rad: f64, mach: f64) -> f64 {
    let cm = |a: f64| model.coefficients(a, mach).moment;
    (cm(alpha_rad + SLOPE_STEP_RAD) - cm(alpha_rad - SLOPE_STEP_RAD)) / (2.0 * SLOPE_STEP_RAD)
}

/// The Mach number at the first sample of `phase`'s history, if it ran and records it.
fn start_mach(result: &MissionResult, phase: PhaseName) -> Option<f64> {
    let r = result.phases.iter().find(|r| r.phase == phase)?;
    let i = r.history.column_index("mach")?;
    r.history.row(0).map(|row| row[i]).filter(|m| m.is_finite())
}

/// Warnings from the scenario and its nominal flight `result`:
/// - static stability at the entry's start Mach: dC_m/dα > 0 at α = 0 (unstable nose first),
///   or dC_m/dα < 0 at α = 180° with C_m ≈ 0 there (a stable trim base first);
/// - each parachute deployed above its `max_deploy_q_pa` or `max_deploy_mach` (q = ½ρV² and
///   M = V/a from the deployment altitude and speed of the descent summary);
/// - a phase whose integrator took more than [`MAX_STEPS`] steps (its right-hand-side
///   evaluations over [`EVALUATIONS_PER_STEP`]).
pub fn after_flight(scenario: &Scenario, result: &MissionResult) -> Vec<VehicleWarning> {
    let mut out = Vec::new();
    if let (Some(aero), Some(mach)) = (&scenario.spec.aero, start_mach(result, PhaseName::Entry)) {
        let front = moment_slope(&aero.model, 0.0, mach);
        if front > 0.0 {
            out.push(warning(
                "aero",
                format!(
                    "statically unstable nose first at the start of entry (Mach {mach:.2}): \
                     dC_m/dα = {front:.3} /rad > 0 at α = 0, so the capsule turns round; move \
                     the CG forward (platform.cg_from_nose_m) or check the model"
                ),
            ));
        }
        let back = moment_slope(&aero.model, std::f64::consts::PI, mach);
        let cm_back = aero.model.coefficients(std::f64::consts::PI, mach).moment;
        if back < 0.0 && cm_back.abs() < 1e-3 {
            out.push(warning(
                "aero",
                format!(
                    "a stable trim at α = 180° at the start of entry (Mach {mach:.2}): dC_m/dα \
                     = {back:.3} /rad there, so the capsule can fly base first; check the CG \
                     (platform.cg_from_nose_m) and the body"
                ),
            ));
        }
    }
    if let (Some(descent), Some(r)) = (
        scenario.file.descent.as_ref(),
        result.phases.iter().find(|r| r.phase == PhaseName::Descent),
    ) {
        let atmosphere = &scenario.spec.environment.atmosphere;
        for (i, p) in descent.parachutes.iter().enumerate() {
            let (Some(h), Some(v)) = (
                r.summary.get(&format!("altitude_deploy_{}_m", p.name)),
                r.summary.get(&format!("velocity_deploy_{}_m_s", p.name)),
            ) else {
                continue;
            };
            let air = atmosphere.at(h);
            let q = 0.5 * air.density_kg_m3 * v * v;
            let mach = v / air.sound_speed_m_s;
            let key = |k: &str| format!("descent.parachutes[{i}].{k}");
            if let Some(max) = p.max_deploy_q_pa
                && q > max
            {
                out.push(warning(
                    key("max_deploy_q_pa"),
                    format!(
                        "`{}` deploys at q = {q:.0} Pa ({v:.1} m/s at {h:.0} m), above its \
                         rated {max} Pa",
                        p.name
                    ),
                ));
            }
            if let Some(max) = p.max_deploy_mach
                && mach > max
            {
                out.push(warning(
                    key("max_deploy_mach"),
                    format!(
                        "`{}` deploys at Mach {mach:.2} ({v:.1} m/s at {h:.0} m), above its \
                         rated Mach {max}",
                        p.name
                    ),
                ));
            }
        }
    }
    for r in &result.phases {
        let steps = r.solver.rhs_evaluations / EVALUATIONS_PER_STEP;
        if steps > MAX_STEPS {
            out.push(warning(
                "integrator",
                format!(
                    "{} took about {steps} steps ({} right-hand-side evaluations), more than \
                     {MAX_STEPS}: a tight tolerance (integrator.rtol), a small h_max_s or the \
                     kinks of a coarse table slow it down",
                    r.phase, r.solver.rhs_evaluations
                ),
            ));
        }
    }
    out
}
