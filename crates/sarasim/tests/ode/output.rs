//! The output schedule: interval output from the dense output, every step, backwards,
//! zero-length and shorter-than-h_min spans.

use sarasim::ode::{self, Method, Options, Output, rk4};

use crate::common::*;

#[test]
fn interval_output_from_the_dense_output_matches_the_exact_solution() {
    // Steps longer than the output interval (DOPRI5 at rtol 1e-6: ~0.26 s; DOP853 at 1e-8:
    // ~0.7 s), output every 0.1 s: nearly every output point comes from the interpolant and
    // must be about as accurate as the step points. DOP853's interpolant has a local error
    // O(h^8), one power of h below its step's: with its long steps it is of the size of the
    // accumulated error (measured 3.5e-8 at output points against 1.6e-8 at step points),
    // not far below it as for DOPRI5's short steps.
    let (dt, t_end) = (0.1, 10.05);
    for m in &METHODS {
        let (rtol, max_steps, max_ratio) = match m.method {
            Method::Dopri5 => (1e-6, 50, 1.5),
            Method::Dop853 => (1e-8, 20, 4.0),
        };
        let mut times = Vec::new();
        let mut worst_dense: f64 = 0.0;
        let sol = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            t_end,
            ode::no_events(),
            &m.tol(rtol),
            Output::Interval(dt),
            |t, y| {
                times.push(t);
                worst_dense = worst_dense.max(oscillator_error(t, y));
            },
        )
        .unwrap();
        let mut worst_step: f64 = 0.0;
        ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            t_end,
            ode::no_events(),
            &m.tol(rtol),
            Output::EveryStep,
            |t, y| worst_step = worst_step.max(oscillator_error(t, y)),
        )
        .unwrap();
        // 0, 0.1, ..., 10.0, then the end 10.05.
        assert_eq!(times.len(), 102, "{:?}: {times:?}", m.method);
        for (k, &t) in times[..101].iter().enumerate() {
            assert!((t - k as f64 * dt).abs() < 1e-12, "{:?}: {k} {t}", m.method);
        }
        assert_eq!(times[101].to_bits(), t_end.to_bits());
        assert!(
            sol.stats.accepted_steps < max_steps,
            "{:?}: steps {} should be longer than the output interval",
            m.method,
            sol.stats.accepted_steps
        );
        assert!(
            worst_dense < max_ratio * worst_step,
            "{:?}: dense output error {worst_dense:e} vs step-point error {worst_step:e}",
            m.method
        );
        if m.method == Method::Dop853 {
            // Each step with an output point inside it costs three more evaluations (all but
            // the last, which ends on the last output time).
            let s = sol.stats;
            let extra =
                s.rhs_evaluations - m.evaluations_without_dense(s.accepted_steps, s.rejected_steps);
            assert_eq!(extra % 3, 0, "{s:?}");
            assert!(
                extra / 3 + 1 >= s.accepted_steps && extra / 3 <= s.accepted_steps,
                "{s:?}"
            );
        }
    }
}

#[test]
fn every_step_output_is_monotone_without_duplicates() {
    for m in &METHODS {
        let mut times = Vec::new();
        let options = Options {
            h_max: 0.3,
            ..m.tol(1e-8)
        };
        let sol = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            5.0,
            ode::no_events(),
            &options,
            Output::EveryStep,
            |t, _| times.push(t),
        )
        .unwrap();
        assert_eq!(times.len(), sol.stats.accepted_steps + 1, "{:?}", m.method);
        assert_eq!(times[0].to_bits(), 0f64.to_bits());
        assert_eq!(times.last().unwrap().to_bits(), 5f64.to_bits());
        for w in times.windows(2) {
            assert!(
                w[1] > w[0] && w[1] - w[0] <= 0.3 + 1e-15,
                "{:?}: {w:?}",
                m.method
            );
        }
    }
}

#[test]
fn backward_integration_returns_to_the_start() {
    let t0: f64 = 3.0;
    let y0 = [t0.cos(), -t0.sin()];
    for m in &METHODS {
        let mut times = Vec::new();
        let sol = ode::integrate(
            oscillator,
            t0,
            y0,
            -2.0,
            ode::no_events(),
            &m.tol(1e-10),
            Output::Interval(0.5),
            |t, _| times.push(t),
        )
        .unwrap();
        assert_eq!(sol.t.to_bits(), (-2f64).to_bits());
        assert!(oscillator_error(sol.t, &sol.y) < 1e-8, "{:?}", m.method);
        assert_eq!(times.len(), 11);
        assert!(times.windows(2).all(|w| w[1] < w[0]));
    }
    let rk = rk4::integrate_fixed(oscillator, t0, y0, -2.0, 500, ode::no_events()).unwrap();
    assert!(oscillator_error(rk.t, &rk.y) < 1e-7);
}

#[test]
fn zero_length_integration_returns_immediately() {
    for m in &METHODS {
        let mut calls = 0;
        let sol = ode::integrate(
            oscillator,
            1.0,
            [1.0, 2.0],
            1.0,
            ode::no_events(),
            &m.options(),
            Output::EveryStep,
            |_, _| calls += 1,
        )
        .unwrap();
        assert_eq!(calls, 1, "{:?}", m.method);
        assert_eq!(sol.y.map(f64::to_bits), [1f64.to_bits(), 2f64.to_bits()]);
        assert_eq!(sol.stats.rhs_evaluations, 0);
    }
}

#[test]
fn span_shorter_than_h_min_is_integrated_not_an_underflow() {
    for m in &METHODS {
        let sol = ode::integrate(
            oscillator,
            1.0,
            [1.0, 0.0],
            1.0 + 1e-13,
            ode::no_events(),
            &m.options(),
            Output::None,
            |_, _| {},
        )
        .unwrap();
        assert_eq!(
            sol.t.to_bits(),
            (1.0 + 1e-13f64).to_bits(),
            "{:?}",
            m.method
        );
        assert_eq!(sol.stats.accepted_steps, 1);
    }
}
