//! Every error variant, reported with its time and state, and the dispatch of
//! `Options::method`.

use sarasim::ode::{
    self, Direction, Event, Method, OdeError, Options, Output, dop853, dopri5, rk4,
};

use crate::common::*;

#[test]
fn step_size_underflow_is_reported_with_time_and_state() {
    // y' = y², y(0) = 1 blows up at t = 1: the numerical blow-up time is the exact one up to
    // the global error at the default tolerance (measured: DOPRI5 short of 1 by 9.4e-11,
    // DOP853 past it by 1.4e-10).
    for m in &METHODS {
        let err = ode::integrate(
            |_t, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = y[0] * y[0],
            0.0,
            [1.0],
            2.0,
            ode::no_events(),
            &m.options(),
            Output::None,
            |_, _| {},
        )
        .unwrap_err();
        match err {
            OdeError::StepSizeUnderflow { t, h, state } => {
                assert!((t - 1.0).abs() < 1e-6, "{:?}: t = {t}", m.method);
                assert!(h < 1e-12);
                assert!(state[0] > 1e3, "{state:?}");
            }
            other => panic!("{:?}: {other:?}", m.method),
        }
    }
}

#[test]
fn too_many_steps_is_reported_with_time_and_state() {
    for m in &METHODS {
        let options = Options {
            max_steps: 10,
            ..m.options()
        };
        let err = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            1000.0,
            ode::no_events(),
            &options,
            Output::None,
            |_, _| {},
        )
        .unwrap_err();
        match err {
            OdeError::TooManySteps { t, steps, state } => {
                assert_eq!(steps, 10);
                assert!(t > 0.0 && t < 1000.0);
                assert!(
                    oscillator_error(t, &[state[0], state[1]]) < 1e-6,
                    "{:?}",
                    m.method
                );
            }
            other => panic!("{:?}: {other:?}", m.method),
        }
    }
}

#[test]
fn non_finite_derivative_is_retried_then_reported_with_time_and_state() {
    // The model is undefined beyond y = 1.5 (reached at t = 1.5): the integrator closes in
    // on the boundary and then fails there.
    let rhs = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
        dy[0] = if y[0] > 1.5 { f64::NAN } else { 1.0 };
    };
    let at_boundary = |e: &OdeError| {
        matches!(e, OdeError::NonFiniteDerivative { t, state }
            if (t - 1.5).abs() < 1e-9 && state[0] > 1.5 && state[0] < 1.5 + 1e-9)
    };
    for m in &METHODS {
        let run = |options: &Options, events: &[Event<'_, 1>]| {
            ode::integrate(
                rhs,
                0.0,
                [0.0],
                3.0,
                events,
                options,
                Output::None,
                |_, _| {},
            )
        };
        let err = run(&m.options(), ode::no_events()).unwrap_err();
        assert!(at_boundary(&err), "{:?}: {err:?}", m.method);
        // With h_min = 0 the retries end at the resolution of t, still as NonFiniteDerivative.
        let options = Options {
            h_min: 0.0,
            ..m.options()
        };
        let err = run(&options, ode::no_events()).unwrap_err();
        assert!(
            matches!(err, OdeError::NonFiniteDerivative { t, .. } if (t - 1.5).abs() < 1e-9),
            "{:?}: {err:?}",
            m.method
        );
        // Stopping at an event before the boundary never fails.
        let at_14 = |_t: f64, y: &[f64; 1]| y[0] - 1.4;
        let events = [Event::stop("y=1.4", &at_14, Direction::Rising)];
        let sol = run(&m.options(), &events).unwrap();
        assert!((sol.t - 1.4).abs() < 1e-9, "{:?}", m.method);
        // NaN at the start fails at once.
        let nan = |_t: f64, _y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = f64::NAN;
        let err = ode::integrate(
            nan,
            2.0,
            [0.5],
            3.0,
            ode::no_events(),
            &m.options(),
            Output::None,
            |_, _| {},
        )
        .unwrap_err();
        assert_eq!(
            err,
            OdeError::NonFiniteDerivative {
                t: 2.0,
                state: vec![0.5]
            },
            "{:?}",
            m.method
        );
    }
    let err = rk4::integrate_fixed(rhs, 0.0, [0.0], 3.0, 2, ode::no_events()).unwrap_err();
    assert!(
        matches!(err, OdeError::NonFiniteDerivative { .. }),
        "{err:?}"
    );
}

#[test]
fn non_finite_event_function_is_an_error() {
    let bad = |t: f64, _y: &[f64; 2]| if t > 1.0 { f64::NAN } else { 1.0 };
    let events = [Event::stop("bad", &bad, Direction::Both)];
    for m in &METHODS {
        let err = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            5.0,
            &events,
            &m.options(),
            Output::None,
            |_, _| {},
        )
        .unwrap_err();
        assert!(
            matches!(err, OdeError::NonFiniteEvent { name: "bad", t, .. } if t > 1.0),
            "{:?}: {err:?}",
            m.method
        );
    }
}

#[test]
fn invalid_input_is_rejected_not_panicked() {
    let run = |t0: f64, y0: [f64; 2], t_end: f64, options: Options, output: Output| {
        ode::integrate(
            oscillator,
            t0,
            y0,
            t_end,
            ode::no_events(),
            &options,
            output,
            |_, _| {},
        )
    };
    for m in &METHODS {
        let d = m.options();
        let cases = [
            run(f64::NAN, [1.0, 0.0], 1.0, d, Output::None),
            run(0.0, [1.0, 0.0], f64::INFINITY, d, Output::None),
            run(0.0, [f64::NAN, 0.0], 1.0, d, Output::None),
            run(
                0.0,
                [1.0, 0.0],
                1.0,
                Options { rtol: 0.0, ..d },
                Output::None,
            ),
            run(
                0.0,
                [1.0, 0.0],
                1.0,
                Options { atol: -1.0, ..d },
                Output::None,
            ),
            run(
                0.0,
                [1.0, 0.0],
                1.0,
                Options { h_max: 0.0, ..d },
                Output::None,
            ),
            run(
                0.0,
                [1.0, 0.0],
                1.0,
                Options {
                    h_initial: Some(f64::NAN),
                    ..d
                },
                Output::None,
            ),
            run(
                0.0,
                [1.0, 0.0],
                1.0,
                Options {
                    event_tolerance_s: 0.0,
                    ..d
                },
                Output::None,
            ),
            run(0.0, [1.0, 0.0], 1.0, d, Output::Interval(0.0)),
        ];
        for (i, c) in cases.iter().enumerate() {
            assert!(
                matches!(c, Err(OdeError::InvalidInput(_))),
                "{:?} case {i}: {c:?}",
                m.method
            );
        }
        let err = m
            .fixed_steps(oscillator, 0.0, [1.0, 0.0], 1.0, 0)
            .unwrap_err();
        assert!(matches!(err, OdeError::InvalidInput(_)), "{:?}", m.method);
    }
    let err =
        rk4::integrate_fixed(oscillator, 0.0, [1.0, 0.0], 1.0, 0, ode::no_events()).unwrap_err();
    assert!(matches!(err, OdeError::InvalidInput(_)));
}

#[test]
fn method_selection_dispatches_to_the_chosen_integrator() {
    let run = |method: Method| {
        ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            10.0,
            ode::no_events(),
            &Options {
                method,
                ..Options::default()
            },
            Output::None,
            |_, _| {},
        )
        .unwrap()
    };
    let a = run(Method::Dopri5);
    let b = run(Method::Dop853);
    let direct_a = dopri5::integrate(
        oscillator,
        0.0,
        [1.0, 0.0],
        10.0,
        ode::no_events(),
        &Options::default(),
        Output::None,
        |_, _| {},
    )
    .unwrap();
    let direct_b = dop853::integrate(
        oscillator,
        0.0,
        [1.0, 0.0],
        10.0,
        ode::no_events(),
        &Options::default(),
        Output::None,
        |_, _| {},
    )
    .unwrap();
    assert_eq!(a, direct_a);
    assert_eq!(b, direct_b);
    assert_ne!(a.stats, b.stats);
    assert_eq!(Options::default().method, Method::Dopri5);
}
