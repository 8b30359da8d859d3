//! Integrator checks: DOPRI5 on the harmonic oscillator against its exact solution, and event
//! location against the exact crossing time (docs/validation.md, "Integrator").

use super::{Check, Kind, row};
use crate::ode::{self, Direction, Event, EventAction, EventId, Output};

const SECTION: &str = "Integrator";

/// The event-location check's one event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum EngineEvent {
    /// x falls through zero.
    XZero,
}

impl EventId for EngineEvent {
    fn name(self) -> &'static str {
        match self {
            Self::XZero => "x_zero",
        }
    }
}

/// x'' = −x from (1, 0): x = cos t, v = −sin t.
pub(super) fn checks(out: &mut Vec<Check>) {
    let rhs = |_t: f64, y: &[f64; 2], dy: &mut [f64; 2]| {
        dy[0] = y[1];
        dy[1] = -y[0];
    };
    let options = ode::Options {
        rtol: 1e-10,
        atol: 1e-12,
        ..ode::Options::default()
    };
    let t_end = 20.0 * std::f64::consts::PI;
    let claim = "DOPRI5, harmonic oscillator over 10 periods (rtol 1e-10): global error";
    match ode::integrate(
        rhs,
        0.0,
        [1.0, 0.0],
        t_end,
        ode::no_events(),
        &options,
        Output::None,
        |_, _| {},
    ) {
        Ok(sol) => {
            let err = (sol.y[0] - t_end.cos()).hypot(sol.y[1] + t_end.sin());
            // Global error of a 5th-order method at rtol 1e-10 over 20π: measured 2e-9 (the
            // accumulation over ~300 steps); 1e-8 leaves a factor 5.
            out.push(row::analytic(
                "engine.harmonic_oscillator",
                SECTION,
                claim,
                "x = cos t exactly",
                format!("|error| = {err:.2e}"),
                "1e-8",
                err,
                1e-8,
            ));
        }
        Err(e) => out.push(row::error(
            "engine.harmonic_oscillator",
            Kind::Analytic,
            SECTION,
            claim,
            "x = cos t exactly",
            e,
        )),
    }
    let x = |_t: f64, y: &[f64; 2]| y[0];
    let events = [Event {
        name: EngineEvent::XZero,
        function: &x,
        direction: Direction::Falling,
        action: EventAction::Stop,
    }];
    let claim = "DOPRI5 event location: first zero of cos t";
    match ode::integrate(
        rhs,
        0.0,
        [1.0, 0.0],
        10.0,
        &events,
        &options,
        Output::None,
        |_, _| {},
    ) {
        Ok(sol) => {
            let err = (sol.t - std::f64::consts::FRAC_PI_2).abs();
            out.push(row::analytic(
                "engine.event_location",
                SECTION,
                claim,
                "t = π/2 = 1.5707963268 s",
                format!("t = {:.10} s", sol.t),
                "1e-9 s",
                err,
                1e-9,
            ));
        }
        Err(e) => out.push(row::error(
            "engine.event_location",
            Kind::Analytic,
            SECTION,
            claim,
            "t = π/2",
            e,
        )),
    }
}
