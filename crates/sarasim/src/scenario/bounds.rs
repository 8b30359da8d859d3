//! Bounds on the sizes and grids a scenario asks for, checked when it is loaded so that no run
//! allocates, loops or samples without limit (listed in docs/scenario.md, "Bounds").
//!
//! - Every phase lasts at most [`MAX_PHASE_DURATION_S`] (`max_duration_s`).
//! - Every sampled history has at most [`MAX_ROWS_PER_PHASE`] rows: `max_duration_s /
//!   output_interval_s` must not exceed it.
//! - Every output interval is at least [`MIN_INTERVAL_ULPS`] units in the last place of the
//!   latest mission time the phase can reach (the largest `initial.time_s` of the scenario
//!   plus the `max_duration_s` of every configured phase up to and including this one):
//!   below that, `t0 + k dt` stops advancing or advances unevenly in floating point.
//! - Mission times (`initial.time_s`) are at most [`MAX_START_TIME_S`].
//!
//! The work of a phase is bounded at run time by `integrator.max_rhs_evaluations`.

use super::Checks;
use super::check::{Magnitude, mag};
use crate::mission::{MissionSpec, PhaseSpec};
use crate::phase::PhaseName;

/// Most rows of one phase's sampled history (`max_duration_s / output_interval_s`).
pub const MAX_ROWS_PER_PHASE: f64 = 1e7;

/// Longest `max_duration_s` of any phase, s (about 28 h; a sub-orbital flight lasts minutes).
pub const MAX_PHASE_DURATION_S: f64 = 1e5;

/// Smallest output interval, in units in the last place (ULP) of the latest mission time the
/// phase can reach: 2¹⁶, so that successive samples are distinct and evenly spaced to 2·10⁻⁵.
pub const MIN_INTERVAL_ULPS: f64 = 65_536.0;

/// Latest mission time a phase may start at (`initial.time_s`), s (about 11.6 days).
pub const MAX_START_TIME_S: f64 = 1e6;

/// Fastest speed a state may have, m/s: Earth's escape speed at the surface (a faster capsule
/// would not come back; the scenario is an input error).
pub const MAX_SPEED_M_S: f64 = 11_200.0;

/// Fastest plausible speed, m/s: about the circular orbital speed (a sub-orbital capsule is
/// slower; faster is a warning).
pub const PLAUSIBLE_SPEED_M_S: f64 = 8_000.0;

/// Largest pitch rate a state may have, rad/s (16 turns a second would break any capsule).
pub const MAX_RATE_RAD_S: f64 = 100.0;

/// Largest plausible pitch rate, rad/s (SARA's rates are 0.01-0.5 rad/s; faster is a warning).
pub const PLAUSIBLE_RATE_RAD_S: f64 = 10.0;

/// Highest altitude of a state or an end condition, km: the top of the US 1976 atmosphere.
pub const MAX_ALTITUDE_KM: f64 = 1000.0;

/// Highest plausible altitude, km (above a sub-orbital apogee; higher is a warning).
pub const PLAUSIBLE_ALTITUDE_KM: f64 = 500.0;

/// A sub-orbital capsule's speed, m/s ([`MAX_SPEED_M_S`], [`PLAUSIBLE_SPEED_M_S`]).
pub const SPEED: Magnitude = mag(
    MAX_SPEED_M_S,
    PLAUSIBLE_SPEED_M_S,
    "a sub-orbital capsule's speed in m/s",
);

/// A capsule's pitch rate, rad/s ([`MAX_RATE_RAD_S`], [`PLAUSIBLE_RATE_RAD_S`]).
pub const PITCH_RATE: Magnitude = mag(
    MAX_RATE_RAD_S,
    PLAUSIBLE_RATE_RAD_S,
    "a capsule's pitch rate in rad/s",
);

/// An angle written in degrees (two turns at most; more than one is a warning).
pub const ANGLE_DEG: Magnitude = mag(720.0, 360.0, "an angle in deg");

/// The unit in the last place of `x` (> 0, finite), s.
fn ulp(x: f64) -> f64 {
    let x = x.abs();
    f64::from_bits(x.to_bits() + 1) - x
}

/// Checks every phase's output interval against [`MIN_INTERVAL_ULPS`] ULPs of the latest
/// mission time the phase can reach (the scenario's latest `initial.time_s` plus the
/// durations of the configured phases up to this one). Run after the sections were converted.
pub fn check_time_grids(spec: &MissionSpec, checks: &mut Checks) {
    let mut latest_start: f64 = 0.0;
    let mut grids: Vec<(PhaseName, f64, Option<f64>)> = Vec::new();
    for phase in &spec.phases {
        let (start_s, duration_s, interval_s) = match phase {
            PhaseSpec::Separation(p) => (
                p.initial.map_or(0.0, |s| s.time_s),
                p.max_duration_s,
                p.history.interval_s(),
            ),
            PhaseSpec::Restrainer(p) => (
                p.initial.as_ref().map_or(0.0, |s| s.trajectory.time_s),
                p.max_duration_s,
                Some(p.output_interval_s),
            ),
            PhaseSpec::Coast(p) => (
                p.initial.map_or(0.0, |s| s.time_s),
                p.max_duration_s,
                Some(p.output_interval_s),
            ),
            PhaseSpec::Entry(p) => (
                p.initial.map_or(0.0, |s| s.time_s),
                p.max_duration_s,
                p.history.interval_s(),
            ),
            PhaseSpec::Stabilization(p) => (
                p.initial.map_or(0.0, |s| s.time_s),
                p.max_duration_s,
                p.history.interval_s(),
            ),
            PhaseSpec::Descent(p) => (
                p.initial.map_or(0.0, |s| s.time_s),
                p.max_duration_s,
                p.history.interval_s(),
            ),
        };
        latest_start = latest_start.max(start_s);
        grids.push((phase.name(), duration_s, interval_s));
    }
    if !latest_start.is_finite() {
        return;
    }
    let mut elapsed = latest_start;
    for (phase, duration, interval) in grids {
        if !(duration.is_finite() && duration > 0.0) {
            continue;
        }
        elapsed += duration;
        // an interval the row bound rejects is reported there, not twice
        let Some(dt) = interval
            .filter(|dt| dt.is_finite() && *dt > 0.0 && duration / dt <= MAX_ROWS_PER_PHASE)
        else {
            continue;
        };
        let min = MIN_INTERVAL_ULPS * ulp(elapsed.max(1.0));
        if dt < min {
            checks.push(
                format!("{phase}.output_interval_s"),
                format!(
                    "{dt:e} s is too fine for mission times up to {elapsed} s: successive \
                     samples would not be distinct in floating point (at least {min:.3e} s, \
                     {MIN_INTERVAL_ULPS} units in the last place)"
                ),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ulp_of_one_is_machine_epsilon() {
        assert_eq!(ulp(1.0).to_bits(), f64::EPSILON.to_bits());
        assert_eq!(ulp(1024.0).to_bits(), (1024.0 * f64::EPSILON).to_bits());
    }
}
