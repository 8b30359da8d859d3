//! Validation of the ODE integrators (`sarasim::ode`) against analytic solutions: accuracy
//! versus tolerance, measured convergence orders, dense output order, event location,
//! direction filters, output schedule and every error variant.

use sarasim::ode::{self, Direction, Event, OdeError, Options, Output, Termination, dopri5, rk4};
use std::f64::consts::PI;

/// y'' = −y as y = [x, v]; exact x = cos t, v = −sin t from [1, 0].
fn oscillator(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = y[1];
    dy[1] = -y[0];
}

fn oscillator_error(t: f64, y: &[f64; 2]) -> f64 {
    ((y[0] - t.cos()).powi(2) + (y[1] + t.sin()).powi(2)).sqrt()
}

const G: f64 = 9.80665;

/// Falling body y = [height, vertical velocity].
fn falling(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = y[1];
    dy[1] = -G;
}

/// y' = 1 (so y = t): every DOPRI5 step is exact, so a single huge step is accepted.
fn ramp(_t: f64, _y: &[f64; 1], dy: &mut [f64; 1]) {
    dy[0] = 1.0;
}

fn tol(rtol: f64) -> Options {
    Options {
        rtol,
        atol: rtol,
        ..Options::default()
    }
}

/// Least-squares slope of log(err) against log(h).
fn slope(hs: &[f64], errs: &[f64]) -> f64 {
    let n = hs.len() as f64;
    let xs: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    num / den
}

#[test]
fn oscillator_global_error_decreases_with_tolerance() {
    // Ten periods. The global error must fall in proportion to the tolerance and stay within
    // a modest factor of it.
    let t_end = 20.0 * PI;
    let mut errs = Vec::new();
    let rtols = [1e-4, 1e-6, 1e-8, 1e-10, 1e-12];
    for &rtol in &rtols {
        let sol = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            t_end,
            ode::no_events(),
            &tol(rtol),
            Output::None,
            |_, _| {},
        )
        .unwrap();
        assert_eq!(sol.t.to_bits(), t_end.to_bits(), "t_end hit exactly");
        let e = oscillator_error(sol.t, &sol.y);
        errs.push(e);
    }
    for (w, r) in errs.windows(2).zip(rtols.windows(2)) {
        // DOPRI5 is tolerance-proportional here: 100x tighter tolerance, ~100x smaller
        // error (measured 124, 106, 102, 101); the roundoff floor (~1e-14) is not reached.
        assert!(w[1] < w[0] / 50.0, "errors {errs:?} for rtol {r:?}");
    }
    for (&e, &rtol) in errs.iter().zip(&rtols) {
        // Measured 19-26 rtol over ten periods.
        assert!(e < 100.0 * rtol && e > rtol, "err {e} at rtol {rtol}");
    }
}

#[test]
fn dopri5_fixed_step_convergence_order_is_five() {
    let t_end = 2.0 * PI;
    let ns = [16usize, 32, 64, 128];
    let hs: Vec<f64> = ns.iter().map(|&n| t_end / n as f64).collect();
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| {
            let sol = dopri5::integrate_fixed_steps(oscillator, 0.0, [1.0, 0.0], t_end, n).unwrap();
            oscillator_error(sol.t, &sol.y)
        })
        .collect();
    let p = slope(&hs, &errs);
    assert!((p - 5.0).abs() < 0.3, "order {p}, errors {errs:?}");
}

#[test]
fn dopri5_order_through_integrate_with_forced_steps() {
    // The adaptive integrator with huge tolerances and h_max = h takes exactly the fixed
    // steps: same order.
    let t_end = 2.0 * PI;
    let ns = [16usize, 32, 64, 128];
    let hs: Vec<f64> = ns.iter().map(|&n| t_end / n as f64).collect();
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let options = Options {
                rtol: 1e6,
                atol: 1e6,
                h_initial: Some(h),
                h_max: h,
                ..Options::default()
            };
            let sol = ode::integrate(
                oscillator,
                0.0,
                [1.0, 0.0],
                t_end,
                ode::no_events(),
                &options,
                Output::None,
                |_, _| {},
            )
            .unwrap();
            oscillator_error(sol.t, &sol.y)
        })
        .collect();
    let p = slope(&hs, &errs);
    assert!((p - 5.0).abs() < 0.3, "order {p}, errors {errs:?}");
}

#[test]
fn rk4_convergence_order_is_four() {
    let t_end = 2.0 * PI;
    let ns = [16usize, 32, 64, 128];
    let hs: Vec<f64> = ns.iter().map(|&n| t_end / n as f64).collect();
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| {
            let sol = rk4::integrate_fixed(oscillator, 0.0, [1.0, 0.0], t_end, n, ode::no_events())
                .unwrap();
            assert_eq!(sol.t.to_bits(), t_end.to_bits());
            oscillator_error(sol.t, &sol.y)
        })
        .collect();
    let p = slope(&hs, &errs);
    assert!((p - 4.0).abs() < 0.3, "order {p}, errors {errs:?}");
}

#[test]
fn dense_output_local_error_is_order_five_in_h() {
    // One step from the exact state; the worst interpolation error over the step scales as
    // h^5 (a 4th-order continuous extension), while the end point scales as h^6.
    let hs = [0.4, 0.2, 0.1, 0.05];
    let mut dense_errs = Vec::new();
    let mut end_errs = Vec::new();
    for &h in &hs {
        let step = dopri5::single_step(oscillator, 0.0, [1.0, 0.0], h).unwrap();
        let mut worst: f64 = 0.0;
        for j in 1..20 {
            let t = h * j as f64 / 20.0;
            worst = worst.max(oscillator_error(t, &step.dense.evaluate(t)));
        }
        dense_errs.push(worst);
        end_errs.push(oscillator_error(h, &step.y));
        // The interpolant reproduces the step's end points.
        let y1 = step.dense.evaluate(h);
        assert!((y1[0] - step.y[0]).abs() < 1e-15 && (y1[1] - step.y[1]).abs() < 1e-15);
    }
    let p_dense = slope(&hs, &dense_errs);
    let p_end = slope(&hs, &end_errs);
    assert!(
        (p_dense - 5.0).abs() < 0.3,
        "dense {p_dense} {dense_errs:?}"
    );
    assert!((p_end - 6.0).abs() < 0.3, "end {p_end} {end_errs:?}");
}

#[test]
fn interval_output_matches_exact_solution() {
    // At rtol 1e-6 the steps (~0.26 s) are longer than the output interval, so most output
    // points come from the dense output; they must be as accurate as the step points.
    let dt = 0.1;
    let t_end = 10.05;
    let mut times = Vec::new();
    let mut worst_dense: f64 = 0.0;
    let sol = ode::integrate(
        oscillator,
        0.0,
        [1.0, 0.0],
        t_end,
        ode::no_events(),
        &tol(1e-6),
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
        &tol(1e-6),
        Output::EveryStep,
        |t, y| worst_step = worst_step.max(oscillator_error(t, y)),
    )
    .unwrap();
    // 0, 0.1, ..., 10.0, then the end 10.05.
    assert_eq!(times.len(), 102, "{times:?}");
    for (k, &t) in times[..101].iter().enumerate() {
        assert!((t - k as f64 * dt).abs() < 1e-12, "{k} {t}");
    }
    assert_eq!(times[101].to_bits(), t_end.to_bits());
    assert!(
        sol.stats.accepted_steps < 50,
        "steps {} should be longer than the output interval",
        sol.stats.accepted_steps
    );
    assert!(
        worst_dense < 1.5 * worst_step,
        "dense output error {worst_dense:e} vs step-point error {worst_step:e}"
    );
}

#[test]
fn every_step_output_is_monotone_without_duplicates() {
    let mut times = Vec::new();
    let options = Options {
        h_max: 0.3,
        ..tol(1e-8)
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
    assert_eq!(times.len(), sol.stats.accepted_steps + 1);
    assert_eq!(times[0].to_bits(), 0f64.to_bits());
    assert_eq!(times.last().unwrap().to_bits(), 5f64.to_bits());
    for w in times.windows(2) {
        assert!(w[1] > w[0] && w[1] - w[0] <= 0.3 + 1e-15, "{w:?}");
    }
}

#[test]
fn falling_body_impact_time_matches_sqrt_2h_over_g() {
    let h0 = 1000.0;
    let ground = |_t: f64, y: &[f64; 2]| y[0];
    let events = [Event::stop("ground", &ground, Direction::Falling)];
    let expected = (2.0 * h0 / G).sqrt();
    // Default step selection, and with many short steps so the root is inside a later step.
    for h_max in [f64::INFINITY, 0.7] {
        let options = Options {
            h_max,
            ..Options::default()
        };
        let mut last_t = f64::NAN;
        let sol = ode::integrate(
            falling,
            0.0,
            [h0, 0.0],
            100.0,
            &events,
            &options,
            Output::EveryStep,
            |t, _| last_t = t,
        )
        .unwrap();
        assert_eq!(
            sol.termination,
            Termination::Event {
                index: 0,
                name: "ground"
            }
        );
        assert!((sol.t - expected).abs() < 1e-9, "{} vs {expected}", sol.t);
        assert!(sol.y[0].abs() < 1e-6, "height at impact {}", sol.y[0]);
        assert!((sol.y[1] + G * expected).abs() < 1e-8);
        assert_eq!(last_t.to_bits(), sol.t.to_bits(), "observer saw the impact");
        assert_eq!(sol.events.len(), 1);
        assert_eq!(sol.events[0].t.to_bits(), sol.t.to_bits());
    }
    // Interval output stops at the impact: 0, 1, ..., 14 s, then the impact (14.28 s).
    let mut times = Vec::new();
    let sol = ode::integrate(
        falling,
        0.0,
        [h0, 0.0],
        100.0,
        &events,
        &Options::default(),
        Output::Interval(1.0),
        |t, _| times.push(t),
    )
    .unwrap();
    assert_eq!(times.len(), 16, "{times:?}");
    for (k, t) in times[..15].iter().enumerate() {
        assert!((t - k as f64).abs() < 1e-12);
    }
    assert_eq!(times[15].to_bits(), sol.t.to_bits());
    // RK4, too.
    let sol = rk4::integrate_fixed(falling, 0.0, [h0, 0.0], 100.0, 37, &events).unwrap();
    assert!(
        (sol.t - expected).abs() < 1e-9,
        "rk4 {} vs {expected}",
        sol.t
    );
}

#[test]
fn earlier_of_two_events_in_one_step_is_reported() {
    // y = t in one exact step from 0 to 1; the event listed second has the earlier root.
    let late = |_t: f64, y: &[f64; 1]| y[0] - 0.7;
    let early = |_t: f64, y: &[f64; 1]| y[0] - 0.3;
    let events = [
        Event::stop("late", &late, Direction::Both),
        Event::stop("early", &early, Direction::Both),
    ];
    let options = Options {
        h_initial: Some(10.0),
        ..Options::default()
    };
    let sol = ode::integrate(
        ramp,
        0.0,
        [0.0],
        1.0,
        &events,
        &options,
        Output::None,
        |_, _| {},
    )
    .unwrap();
    assert_eq!(sol.stats.accepted_steps, 1, "both roots in one step");
    assert_eq!(
        sol.termination,
        Termination::Event {
            index: 1,
            name: "early"
        }
    );
    assert!((sol.t - 0.3).abs() < 1e-10);
    assert!((sol.y[0] - 0.3).abs() < 1e-10);

    // The same with a curved solution and RK4 taking a single step over both roots.
    let at_half = |_t: f64, y: &[f64; 2]| y[0] - 0.5; // cos t = 0.5 at π/3
    let at_03 = |_t: f64, y: &[f64; 2]| y[0] - 0.3; // cos t = 0.3 at acos(0.3)
    let events = [
        Event::stop("x=0.3", &at_03, Direction::Falling),
        Event::stop("x=0.5", &at_half, Direction::Falling),
    ];
    let sol = rk4::integrate_fixed(oscillator, 0.0, [1.0, 0.0], 1.5, 1, &events).unwrap();
    assert_eq!(
        sol.termination,
        Termination::Event {
            index: 1,
            name: "x=0.5"
        }
    );
    // One RK4 step of 1.5 is crude: the root is of the interpolant, within its error.
    assert!((sol.t - PI / 3.0).abs() < 2e-2, "{}", sol.t);
}

#[test]
fn direction_filter_ignores_the_wrong_crossing() {
    // x = cos t falls through 0 at π/2 and rises through 0 at 3π/2.
    let x = |_t: f64, y: &[f64; 2]| y[0];
    for (direction, expected) in [
        (Direction::Rising, 1.5 * PI),
        (Direction::Falling, 0.5 * PI),
        (Direction::Both, 0.5 * PI),
    ] {
        let events = [Event::stop("x=0", &x, direction)];
        let sol = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            10.0,
            &events,
            &tol(1e-10),
            Output::None,
            |_, _| {},
        )
        .unwrap();
        assert!(
            (sol.t - expected).abs() < 1e-8,
            "{direction:?}: {} vs {expected}",
            sol.t
        );
        let rk = rk4::integrate_fixed(oscillator, 0.0, [1.0, 0.0], 10.0, 1000, &events).unwrap();
        assert!(
            (rk.t - expected).abs() < 1e-8,
            "rk4 {direction:?}: {}",
            rk.t
        );
    }
}

#[test]
fn record_events_are_recorded_at_the_right_times() {
    // Zeros of cos t at π/2 + kπ; rising ones only at 3π/2 + 2kπ.
    let x = |_t: f64, y: &[f64; 2]| y[0];
    let events = [
        Event::record("zero", &x, Direction::Both),
        Event::record("rising zero", &x, Direction::Rising),
    ];
    let t_end = 10.0 * PI;
    let mut observed = Vec::new();
    let sol = ode::integrate(
        oscillator,
        0.0,
        [1.0, 0.0],
        t_end,
        &events,
        &tol(1e-11),
        Output::None,
        |t, _| observed.push(t),
    )
    .unwrap();
    assert_eq!(sol.termination, Termination::EndTime);
    assert!(observed.is_empty(), "Output::None calls no observer");
    let zeros: Vec<f64> = sol
        .events
        .iter()
        .filter(|e| e.index == 0)
        .map(|e| e.t)
        .collect();
    let rising: Vec<f64> = sol
        .events
        .iter()
        .filter(|e| e.index == 1)
        .map(|e| e.t)
        .collect();
    assert_eq!(zeros.len(), 10);
    assert_eq!(rising.len(), 5);
    for (k, t) in zeros.iter().enumerate() {
        assert!((t - (0.5 + k as f64) * PI).abs() < 1e-9, "{k}: {t}");
    }
    for (k, t) in rising.iter().enumerate() {
        assert!((t - (1.5 + 2.0 * k as f64) * PI).abs() < 1e-9, "{k}: {t}");
    }
    for hit in &sol.events {
        assert!(hit.y[0].abs() < 1e-9 && (hit.y[1].abs() - 1.0).abs() < 1e-9);
    }
    for w in sol.events.windows(2) {
        assert!(w[1].t >= w[0].t, "time order");
    }
}

#[test]
fn records_in_one_step_are_ordered_and_a_later_stop_still_stops() {
    let a = |_t: f64, y: &[f64; 1]| y[0] - 0.4;
    let b = |_t: f64, y: &[f64; 1]| y[0] - 0.2;
    let stop = |_t: f64, y: &[f64; 1]| y[0] - 0.6;
    let after = |_t: f64, y: &[f64; 1]| y[0] - 0.8;
    let events = [
        Event::record("a", &a, Direction::Rising),
        Event::stop("stop", &stop, Direction::Rising),
        Event::record("after", &after, Direction::Rising),
        Event::record("b", &b, Direction::Rising),
    ];
    let options = Options {
        h_initial: Some(10.0),
        ..Options::default()
    };
    let mut observed = Vec::new();
    let sol = ode::integrate(
        ramp,
        0.0,
        [0.0],
        1.0,
        &events,
        &options,
        Output::EveryStep,
        |t, _| observed.push(t),
    )
    .unwrap();
    assert_eq!(sol.stats.accepted_steps, 1);
    let names: Vec<&str> = sol.events.iter().map(|e| e.name).collect();
    assert_eq!(names, ["b", "a", "stop"]);
    for (hit, t) in sol.events.iter().zip([0.2, 0.4, 0.6]) {
        assert!((hit.t - t).abs() < 1e-10);
    }
    assert!((sol.t - 0.6).abs() < 1e-10);
    assert_eq!(observed.len(), 4, "t0, three events; {observed:?}");
}

#[test]
fn event_exactly_zero_at_start_does_not_fire_there() {
    // sin t starts at 0: the first crossing is at π.
    let x = |_t: f64, y: &[f64; 2]| y[0];
    let events = [Event::stop("x=0", &x, Direction::Both)];
    let sine = [0.0, 1.0];
    let sol = ode::integrate(
        oscillator,
        0.0,
        sine,
        10.0,
        &events,
        &tol(1e-10),
        Output::None,
        |_, _| {},
    )
    .unwrap();
    assert!((sol.t - PI).abs() < 1e-8, "{}", sol.t);
    let sol = ode::integrate(
        oscillator,
        0.0,
        sine,
        3.0,
        &events,
        &tol(1e-10),
        Output::None,
        |_, _| {},
    )
    .unwrap();
    assert_eq!(sol.termination, Termination::EndTime);
    assert!(sol.events.is_empty());
}

#[test]
fn backward_integration_returns_to_the_start() {
    let t0: f64 = 3.0;
    let y0 = [t0.cos(), -t0.sin()];
    let mut times = Vec::new();
    let sol = ode::integrate(
        oscillator,
        t0,
        y0,
        -2.0,
        ode::no_events(),
        &tol(1e-10),
        Output::Interval(0.5),
        |t, _| times.push(t),
    )
    .unwrap();
    assert_eq!(sol.t.to_bits(), (-2f64).to_bits());
    assert!(oscillator_error(sol.t, &sol.y) < 1e-8);
    assert_eq!(times.len(), 11);
    assert!(times.windows(2).all(|w| w[1] < w[0]));
    // Events work backwards too: cos t = 0 at -π/2 going backwards from 3.
    let x = |_t: f64, y: &[f64; 2]| y[0];
    let events = [Event::stop("x=0", &x, Direction::Both)];
    let sol = ode::integrate(
        oscillator,
        t0,
        y0,
        -2.0,
        &events,
        &tol(1e-10),
        Output::None,
        |_, _| {},
    )
    .unwrap();
    assert!((sol.t - PI / 2.0).abs() < 1e-8, "{}", sol.t);
    let rk = rk4::integrate_fixed(oscillator, t0, y0, -2.0, 500, ode::no_events()).unwrap();
    assert!(oscillator_error(rk.t, &rk.y) < 1e-7);
}

#[test]
fn zero_length_integration_returns_immediately() {
    let mut calls = 0;
    let sol = ode::integrate(
        oscillator,
        1.0,
        [1.0, 2.0],
        1.0,
        ode::no_events(),
        &Options::default(),
        Output::EveryStep,
        |_, _| calls += 1,
    )
    .unwrap();
    assert_eq!(calls, 1);
    assert_eq!(sol.y.map(f64::to_bits), [1f64.to_bits(), 2f64.to_bits()]);
    assert_eq!(sol.stats.rhs_evaluations, 0);
}

#[test]
fn span_shorter_than_h_min_is_integrated_not_an_underflow() {
    let sol = ode::integrate(
        oscillator,
        1.0,
        [1.0, 0.0],
        1.0 + 1e-13,
        ode::no_events(),
        &Options::default(),
        Output::None,
        |_, _| {},
    )
    .unwrap();
    assert_eq!(sol.t.to_bits(), (1.0 + 1e-13f64).to_bits());
    assert_eq!(sol.stats.accepted_steps, 1);
}

#[test]
fn step_size_underflow_is_reported_with_time_and_state() {
    // y' = y², y(0) = 1 blows up at t = 1.
    let err = ode::integrate(
        |_t, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = y[0] * y[0],
        0.0,
        [1.0],
        2.0,
        ode::no_events(),
        &Options::default(),
        Output::None,
        |_, _| {},
    )
    .unwrap_err();
    match err {
        OdeError::StepSizeUnderflow { t, h, state } => {
            assert!(t > 0.999 && t < 1.0, "t = {t}");
            assert!(h < 1e-12);
            assert!(state[0] > 1e3, "{state:?}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn too_many_steps_is_reported_with_time_and_state() {
    let options = Options {
        max_steps: 10,
        ..Options::default()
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
            assert!(oscillator_error(t, &[state[0], state[1]]) < 1e-6);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_finite_derivative_is_reported_with_time_and_state() {
    // The model is undefined beyond y = 1.5 (reached at t = 1.5): the integrator closes in
    // on the boundary and then fails there.
    let rhs = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
        dy[0] = if y[0] > 1.5 { f64::NAN } else { 1.0 };
    };
    let err = ode::integrate(
        rhs,
        0.0,
        [0.0],
        3.0,
        ode::no_events(),
        &Options::default(),
        Output::None,
        |_, _| {},
    )
    .unwrap_err();
    match err {
        OdeError::NonFiniteDerivative { t, state } => {
            assert!((t - 1.5).abs() < 1e-9, "t = {t}");
            assert!(state[0] > 1.5 && state[0] < 1.5 + 1e-9, "{state:?}");
        }
        other => panic!("{other:?}"),
    }
    // With h_min = 0 the retries end at the resolution of t, still as NonFiniteDerivative.
    let options = Options {
        h_min: 0.0,
        ..Options::default()
    };
    let err = ode::integrate(
        rhs,
        0.0,
        [0.0],
        3.0,
        ode::no_events(),
        &options,
        Output::None,
        |_, _| {},
    )
    .unwrap_err();
    assert!(
        matches!(err, OdeError::NonFiniteDerivative { t, .. } if (t - 1.5).abs() < 1e-9),
        "{err:?}"
    );
    // NaN at the start fails at once, for both integrators.
    let nan = |_t: f64, _y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = f64::NAN;
    let err = ode::integrate(
        nan,
        2.0,
        [0.5],
        3.0,
        ode::no_events(),
        &Options::default(),
        Output::None,
        |_, _| {},
    )
    .unwrap_err();
    assert_eq!(
        err,
        OdeError::NonFiniteDerivative {
            t: 2.0,
            state: vec![0.5]
        }
    );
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
    let err = ode::integrate(
        oscillator,
        0.0,
        [1.0, 0.0],
        5.0,
        &events,
        &Options::default(),
        Output::None,
        |_, _| {},
    )
    .unwrap_err();
    assert!(
        matches!(err, OdeError::NonFiniteEvent { name: "bad", t, .. } if t > 1.0),
        "{err:?}"
    );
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
    let d = Options::default();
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
            "case {i}: {c:?}"
        );
    }
    let err =
        rk4::integrate_fixed(oscillator, 0.0, [1.0, 0.0], 1.0, 0, ode::no_events()).unwrap_err();
    assert!(matches!(err, OdeError::InvalidInput(_)));
}

#[test]
fn stop_event_state_comes_from_dense_output_and_stats_count_the_step() {
    // Harmonic oscillator stopped at x = 0 (t = π/2): state (0, -1).
    let x = |_t: f64, y: &[f64; 2]| y[0];
    let events = [Event::stop("x=0", &x, Direction::Falling)];
    let sol = ode::integrate(
        oscillator,
        0.0,
        [1.0, 0.0],
        10.0,
        &events,
        &tol(1e-12),
        Output::None,
        |_, _| {},
    )
    .unwrap();
    assert!((sol.t - PI / 2.0).abs() < 1e-10);
    assert!(sol.y[0].abs() < 1e-10 && (sol.y[1] + 1.0).abs() < 1e-10);
    assert!(sol.stats.accepted_steps > 0);
    assert_eq!(
        sol.stats.rhs_evaluations,
        // 1 at t0, 1 for the initial-step probe, 6 per step taken.
        2 + 6 * (sol.stats.accepted_steps + sol.stats.rejected_steps)
    );
}

#[test]
fn retake_step_rebuilds_each_steps_dense_output_bit_for_bit_and_steps_carry_their_end_derivative() {
    // A step taken again from its start state with `Step::h` gives the interpolant the
    // integration used (what lets an observer bracket crossings and locate only the one it
    // needs afterwards). The right-hand side depends on t, so the stage times matter too.
    fn forced(t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        dy[0] = y[1];
        dy[1] = -y[0] - 0.1 * y[1] + (0.7 * t).sin();
    }
    /// Start time and state, h, an interior time and the state there.
    type Seen = (f64, [f64; 2], f64, f64, [f64; 2]);
    struct Steps {
        y_prev: [f64; 2],
        seen: Vec<Seen>,
    }
    impl ode::Observer<2> for Steps {
        const STEPS: bool = true;
        fn sample(&mut self, _t: f64, _y: &[f64; 2]) {}
        fn step(&mut self, s: &ode::Step<'_, 2>) {
            // The step-end derivative is f at the step's end (no Stop cuts these steps).
            let f = s.f_new.expect("DOPRI5 and DOP853 have the FSAL stage");
            let mut f_end = [0.0; 2];
            forced(s.t_new, s.y_new, &mut f_end);
            for i in 0..2 {
                assert!((f[i] - f_end[i]).abs() <= 1e-12 * f_end[i].abs().max(1.0));
            }
            let tm = s.t_old + 0.37 * (s.t_new - s.t_old);
            self.seen.push((s.t_old, self.y_prev, s.h, tm, s.at(tm)));
            self.y_prev = *s.y_new;
        }
    }
    for method in [ode::Method::Dopri5, ode::Method::Dop853] {
        let options = Options {
            rtol: 1e-7,
            atol: 1e-7,
            method,
            ..Options::default()
        };
        let mut obs = Steps {
            y_prev: [1.0, 0.0],
            seen: Vec::new(),
        };
        ode::integrate_observed(
            forced,
            0.0,
            [1.0, 0.0],
            20.0,
            ode::no_events(),
            &options,
            Output::None,
            &mut obs,
        )
        .expect("integrates");
        assert!(obs.seen.len() > 20, "{method:?}: {} steps", obs.seen.len());
        for &(t_old, y_old, h, tm, y_mid) in &obs.seen {
            let dense = ode::retake_step(forced, t_old, y_old, h, method).expect("retakes");
            let y = dense.evaluate(tm);
            assert!(
                y[0].to_bits() == y_mid[0].to_bits() && y[1].to_bits() == y_mid[1].to_bits(),
                "{method:?}: step from {t_old} s: {y:?} vs {y_mid:?}"
            );
        }
    }
}
