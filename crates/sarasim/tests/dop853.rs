//! Validation of the DOP853 integrator (`sarasim::ode::dop853`, selected through
//! `Options::method`) against analytic solutions: measured convergence order of the method
//! (8) and of its dense output (7) on a nonlinear problem with a known solution, long-time accuracy on the harmonic
//! oscillator, event location, the event semantics shared with DOPRI5, every error variant,
//! and the work saved against DOPRI5 at equal achieved error.

use sarasim::ode::{
    self, Direction, Event, Method, OdeError, Options, Output, Termination, dop853, dopri5,
};
use std::f64::consts::PI;

/// y'' = −y as y = [x, v]; exact x = cos t, v = −sin t from [1, 0].
fn oscillator(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = y[1];
    dy[1] = -y[0];
}

fn oscillator_error(t: f64, y: &[f64; 2]) -> f64 {
    ((y[0] - t.cos()).powi(2) + (y[1] + t.sin()).powi(2)).sqrt()
}

/// A nonlinear planar system with a known solution (the Hopf normal form): in polar
/// coordinates r' = r (1 − r²), θ' = 1, so r(t) = (1 + (1/r0² − 1) e^(−2t))^(−1/2), θ = t.
fn limit_cycle(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    let q = 1.0 - y[0] * y[0] - y[1] * y[1];
    dy[0] = -y[1] + y[0] * q;
    dy[1] = y[0] + y[1] * q;
}

/// Initial radius of the limit-cycle test (the solution spirals out towards r = 1).
const R0: f64 = 0.2;

fn limit_cycle_exact(t: f64) -> [f64; 2] {
    let r = 1.0 / (1.0 + (1.0 / (R0 * R0) - 1.0) * (-2.0 * t).exp()).sqrt();
    [r * t.cos(), r * t.sin()]
}

fn limit_cycle_error(t: f64, y: &[f64; 2]) -> f64 {
    let e = limit_cycle_exact(t);
    ((y[0] - e[0]).powi(2) + (y[1] - e[1]).powi(2)).sqrt()
}

const G: f64 = 9.80665;

/// Falling body y = [height, vertical velocity].
fn falling(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = y[1];
    dy[1] = -G;
}

/// y' = 1 (so y = t): every step is exact, so a single huge step is accepted.
fn ramp(_t: f64, _y: &[f64; 1], dy: &mut [f64; 1]) {
    dy[0] = 1.0;
}

fn dop(rtol: f64) -> Options {
    Options {
        rtol,
        atol: rtol,
        method: Method::Dop853,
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
fn fixed_step_global_error_on_a_nonlinear_problem_converges_with_order_eight() {
    // The limit-cycle problem over [0, 3] with n equal steps: halving h must divide the global
    // error by 2^8 = 256. Measured ratios 244 and 252 (errors 1.9e-9, 7.7e-12, 3.1e-14; with
    // 64 steps the error reaches round-off). Band: 2^7.7 .. 2^8.3.
    let t_end = 3.0;
    let ns = [8usize, 16, 32];
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| {
            let sol =
                dop853::integrate_fixed_steps(limit_cycle, 0.0, limit_cycle_exact(0.0), t_end, n)
                    .unwrap();
            assert_eq!(sol.stats.rhs_evaluations, 1 + 12 * n);
            limit_cycle_error(sol.t, &sol.y)
        })
        .collect();
    let ratios: Vec<f64> = errs.windows(2).map(|w| w[0] / w[1]).collect();
    for r in &ratios {
        assert!(
            *r > 208.0 && *r < 315.0,
            "ratios {ratios:?}, errors {errs:?}"
        );
    }
}

#[test]
fn dense_output_local_error_is_order_eight_in_h() {
    // One step from the exact state of the limit-cycle problem: the worst interpolation error
    // over the step scales as h^8 (a 7th-order continuous extension), the end point as h^9.
    // Measured: dense ratios 260, 268, 263 per halving (slope 8.05).
    let hs = [0.8, 0.4, 0.2, 0.1];
    let y0 = limit_cycle_exact(0.0);
    let mut dense_errs = Vec::new();
    let mut end_errs = Vec::new();
    for &h in &hs {
        let step = dop853::single_step(limit_cycle, 0.0, y0, h).unwrap();
        let mut worst: f64 = 0.0;
        for j in 1..20 {
            let t = h * j as f64 / 20.0;
            worst = worst.max(limit_cycle_error(t, &step.dense.evaluate(t)));
        }
        dense_errs.push(worst);
        end_errs.push(limit_cycle_error(h, &step.y));
        // The interpolant reproduces the step's end points.
        let a = step.dense.evaluate(0.0);
        let b = step.dense.evaluate(h);
        for i in 0..2 {
            assert!((a[i] - y0[i]).abs() < 1e-15);
            assert!((b[i] - step.y[i]).abs() < 1e-15);
        }
    }
    let p_dense = slope(&hs, &dense_errs);
    let p_end = slope(&hs, &end_errs);
    assert!(
        (p_dense - 8.0).abs() < 0.3,
        "dense {p_dense} {dense_errs:?}"
    );
    assert!((p_end - 9.0).abs() < 0.4, "end {p_end} {end_errs:?}");
}

#[test]
fn oscillator_over_100_periods_keeps_energy_and_phase() {
    // rtol = atol = 1e-10 over 100 periods: energy (x² + v²)/2 = 1/2 and the phase
    // atan2(−v, x) = t must hold to a small multiple of the tolerance per period.
    let t_end = 200.0 * PI;
    let mut worst_energy: f64 = 0.0;
    let sol = ode::integrate(
        oscillator,
        0.0,
        [1.0, 0.0],
        t_end,
        ode::no_events(),
        &dop(1e-10),
        Output::EveryStep,
        |_, y| worst_energy = worst_energy.max((0.5 * (y[0] * y[0] + y[1] * y[1]) - 0.5).abs()),
    )
    .unwrap();
    assert_eq!(sol.t.to_bits(), t_end.to_bits());
    let phase = (-sol.y[1]).atan2(sol.y[0]); // t_end ≡ 0 mod 2π
    let err = oscillator_error(sol.t, &sol.y);
    // Measured: energy 1.3e-9, phase 1.05e-8 rad, state 1.06e-8 (1764 steps, each with a
    // local error near the tolerance, accumulating mostly as phase).
    assert!(worst_energy < 1e-8, "energy drift {worst_energy:e}");
    assert!(phase.abs() < 2e-8, "phase error {phase:e} rad");
    assert!(err < 2e-8, "state error {err:e}");
    // Not suspiciously exact either: the error is that of a real integration.
    assert!(err > 1e-12, "state error {err:e}");
    // The Output::EveryStep run never needed the interpolant: no dense-output evaluations.
    let s = sol.stats;
    assert_eq!(
        s.rhs_evaluations,
        2 + 12 * s.accepted_steps + 11 * s.rejected_steps
    );
}

#[test]
fn global_error_decreases_with_tolerance() {
    let t_end = 20.0 * PI;
    for rtol in [1e-6, 1e-8, 1e-10, 1e-12] {
        let sol = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            t_end,
            ode::no_events(),
            &dop(rtol),
            Output::None,
            |_, _| {},
        )
        .unwrap();
        let e = oscillator_error(sol.t, &sol.y);
        assert!(e < 100.0 * rtol, "err {e} at rtol {rtol}");
    }
}

#[test]
fn dop853_needs_fewer_evaluations_than_dopri5_for_the_same_error() {
    // Work-precision on the oscillator over ten periods: for each DOP853 run, the DOPRI5
    // evaluations needed for the same achieved error are interpolated (log-log) on DOPRI5's
    // own measured curve.
    let t_end = 20.0 * PI;
    let run = |method: Method, rtol: f64| {
        let options = Options {
            rtol,
            atol: rtol,
            method,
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
        (
            oscillator_error(sol.t, &sol.y),
            sol.stats.rhs_evaluations as f64,
        )
    };
    let dopri: Vec<(f64, f64)> = (4..=26)
        .map(|k| run(Method::Dopri5, 10f64.powf(-k as f64 / 2.0)))
        .collect();
    let dopri_work_at = |err: f64| -> Option<f64> {
        dopri.windows(2).find_map(|w| {
            let ((e0, n0), (e1, n1)) = (w[0], w[1]);
            ((e0 - err) * (e1 - err) <= 0.0).then(|| {
                let f = (err.ln() - e0.ln()) / (e1.ln() - e0.ln());
                (n0.ln() + f * (n1.ln() - n0.ln())).exp()
            })
        })
    };
    let mut compared = 0;
    for rtol in [1e-7, 1e-9, 1e-11] {
        let (err, n853) = run(Method::Dop853, rtol);
        let Some(n5) = dopri_work_at(err) else {
            panic!("DOPRI5 curve does not reach error {err:e}: {dopri:?}");
        };
        // Measured: 0.34, 0.24, 0.17 of DOPRI5's evaluations (errors 1e-6, 1e-8, 1e-10).
        assert!(
            n853 < 0.5 * n5,
            "rtol {rtol}: DOP853 {n853} evaluations vs DOPRI5 {n5:.0} for error {err:e}"
        );
        compared += 1;
    }
    assert_eq!(compared, 3);
}

#[test]
fn interval_output_from_the_dense_output_matches_the_exact_solution() {
    // Steps of ~1 s at rtol 1e-8, output every 0.1 s: nearly every output point comes from
    // the 7th-order interpolant and must be as accurate as the step points.
    let mut worst_dense: f64 = 0.0;
    let mut worst_steps: f64 = 0.0;
    let mut count = 0;
    let sol = ode::integrate(
        oscillator,
        0.0,
        [1.0, 0.0],
        10.05,
        ode::no_events(),
        &dop(1e-8),
        Output::Interval(0.1),
        |t, y| {
            count += 1;
            worst_dense = worst_dense.max(oscillator_error(t, y));
        },
    )
    .unwrap();
    ode::integrate(
        oscillator,
        0.0,
        [1.0, 0.0],
        10.05,
        ode::no_events(),
        &dop(1e-8),
        Output::EveryStep,
        |t, y| worst_steps = worst_steps.max(oscillator_error(t, y)),
    )
    .unwrap();
    assert_eq!(count, 102, "0, 0.1, ..., 10.0 and the end 10.05");
    assert!(sol.stats.accepted_steps < 20, "{:?}", sol.stats);
    // The interpolant's local error is O(h^8), one power of h below the step's: with steps
    // of ~0.7 s it is of the size of the accumulated error, not far below it as for DOPRI5's
    // short steps. Measured: 3.5e-8 at output points against 1.6e-8 at step points.
    assert!(
        worst_dense < 4.0 * worst_steps,
        "dense {worst_dense:e} vs steps {worst_steps:e}"
    );
    assert!(worst_dense < 1e-7, "dense {worst_dense:e}");
    // Each step with an output point inside it costs three more evaluations (all but the
    // last, which ends on the last output time).
    let s = sol.stats;
    let extra = s.rhs_evaluations - (2 + 12 * s.accepted_steps + 11 * s.rejected_steps);
    assert_eq!(extra % 3, 0, "{s:?}");
    assert!(
        extra / 3 + 1 >= s.accepted_steps && extra / 3 <= s.accepted_steps,
        "{s:?}"
    );
}

#[test]
fn falling_body_impact_time_matches_sqrt_2h_over_g() {
    let h0 = 1000.0;
    let ground = |_t: f64, y: &[f64; 2]| y[0];
    let events = [Event::stop("ground", &ground, Direction::Falling)];
    let expected = (2.0 * h0 / G).sqrt();
    for (h_max, event_tolerance_s) in [(f64::INFINITY, 1e-10), (0.7, 1e-10), (0.7, 1e-4)] {
        let options = Options {
            h_max,
            event_tolerance_s,
            method: Method::Dop853,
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
        // The solution is quadratic, so the interpolant is exact: the time error is Brent's.
        assert!(
            (sol.t - expected).abs() <= event_tolerance_s,
            "{} vs {expected} (tolerance {event_tolerance_s})",
            sol.t
        );
        let height_bound = event_tolerance_s * G * expected + 1e-9;
        assert!(
            sol.y[0].abs() < height_bound,
            "height at impact {}",
            sol.y[0]
        );
        assert_eq!(last_t.to_bits(), sol.t.to_bits(), "observer saw the impact");
        assert_eq!(sol.events.len(), 1);
    }
}

#[test]
fn recorded_zero_crossings_of_cos_are_at_half_multiples_of_pi() {
    // Here the interpolant is not exact: event times come from the 7th-order dense output.
    let x = |_t: f64, y: &[f64; 2]| y[0];
    let events = [
        Event::record("zero", &x, Direction::Both),
        Event::record("rising zero", &x, Direction::Rising),
    ];
    let sol = ode::integrate(
        oscillator,
        0.0,
        [1.0, 0.0],
        10.0 * PI,
        &events,
        &dop(1e-11),
        Output::None,
        |_, _| {},
    )
    .unwrap();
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
    for w in sol.events.windows(2) {
        assert!(w[1].t >= w[0].t, "time order");
    }
}

#[test]
fn earlier_of_two_stop_events_in_one_step_is_reported() {
    // y = t in one exact step from 0 to 1; the event listed second has the earlier root.
    let late = |_t: f64, y: &[f64; 1]| y[0] - 0.7;
    let early = |_t: f64, y: &[f64; 1]| y[0] - 0.3;
    let events = [
        Event::stop("late", &late, Direction::Both),
        Event::stop("early", &early, Direction::Both),
    ];
    let options = Options {
        h_initial: Some(10.0),
        ..dop(1e-9)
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
    assert!((sol.t - 0.3).abs() < 1e-10 && (sol.y[0] - 0.3).abs() < 1e-10);
    assert_eq!(sol.events.len(), 1, "the later stop never fires");

    // A curved solution, both roots in the single step [0, 1.5] (forced by h_initial and
    // loose tolerances), the earlier one listed second; same answer as DOPRI5.
    let at_half = |_t: f64, y: &[f64; 2]| y[0] - 0.5; // cos t = 0.5 at π/3
    let at_03 = |_t: f64, y: &[f64; 2]| y[0] - 0.3; // cos t = 0.3 at acos(0.3)
    let events = [
        Event::stop("x=0.3", &at_03, Direction::Falling),
        Event::stop("x=0.5", &at_half, Direction::Falling),
    ];
    for method in [Method::Dop853, Method::Dopri5] {
        let options = Options {
            rtol: 1e-3,
            atol: 1e-3,
            h_initial: Some(1.5),
            method,
            ..Options::default()
        };
        let sol = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            1.5,
            &events,
            &options,
            Output::None,
            |_, _| {},
        )
        .unwrap();
        assert_eq!(sol.stats.accepted_steps, 1, "{method:?}: one step");
        assert_eq!(
            sol.termination,
            Termination::Event {
                index: 1,
                name: "x=0.5"
            },
            "{method:?}"
        );
        // The root is that of the interpolant of a step accepted at rtol 1e-3. Measured
        // errors: DOP853 1.2e-5, DOPRI5 5.6e-4.
        assert!((sol.t - PI / 3.0).abs() < 1e-3, "{method:?}: {}", sol.t);
    }
}

#[test]
fn backward_integration_and_direction_filters_work() {
    let t0: f64 = 3.0;
    let y0 = [t0.cos(), -t0.sin()];
    let mut times = Vec::new();
    let sol = ode::integrate(
        oscillator,
        t0,
        y0,
        -2.0,
        ode::no_events(),
        &dop(1e-10),
        Output::Interval(0.5),
        |t, _| times.push(t),
    )
    .unwrap();
    assert_eq!(sol.t.to_bits(), (-2f64).to_bits());
    assert!(oscillator_error(sol.t, &sol.y) < 1e-9);
    assert_eq!(times.len(), 11);
    assert!(times.windows(2).all(|w| w[1] < w[0]));
    // Directions are in integration order: backwards from 3, x = cos t goes from −0.99 up
    // through 0 at π/2 (rising), then down through 0 at −π/2 (falling).
    let x = |_t: f64, y: &[f64; 2]| y[0];
    for (direction, expected) in [
        (Direction::Both, PI / 2.0),
        (Direction::Rising, PI / 2.0),
        (Direction::Falling, -PI / 2.0),
    ] {
        let events = [Event::stop("x=0", &x, direction)];
        let sol = ode::integrate(
            oscillator,
            t0,
            y0,
            -2.0,
            &events,
            &dop(1e-10),
            Output::None,
            |_, _| {},
        )
        .unwrap();
        assert!((sol.t - expected).abs() < 1e-9, "{direction:?}: {}", sol.t);
    }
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
        &dop(1e-9),
        Output::None,
        |_, _| {},
    )
    .unwrap_err();
    match err {
        OdeError::StepSizeUnderflow { t, h, state } => {
            // The numerical blow-up time is the exact one up to the global error.
            assert!((t - 1.0).abs() < 1e-6, "t = {t}");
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
        ..dop(1e-9)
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
            assert!(oscillator_error(t, &[state[0], state[1]]) < 1e-7);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_finite_derivative_is_retried_then_reported_with_time_and_state() {
    // The model is undefined beyond y = 1.5 (reached at t = 1.5).
    let rhs = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
        dy[0] = if y[0] > 1.5 { f64::NAN } else { 1.0 };
    };
    let err = ode::integrate(
        rhs,
        0.0,
        [0.0],
        3.0,
        ode::no_events(),
        &dop(1e-9),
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
    // Stopping at an event before the boundary never fails.
    let at_one = |_t: f64, y: &[f64; 1]| y[0] - 1.4;
    let events = [Event::stop("y=1.4", &at_one, Direction::Rising)];
    let sol = ode::integrate(
        rhs,
        0.0,
        [0.0],
        3.0,
        &events,
        &dop(1e-9),
        Output::None,
        |_, _| {},
    )
    .unwrap();
    assert!((sol.t - 1.4).abs() < 1e-9);
    // NaN at the start fails at once.
    let nan = |_t: f64, _y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = f64::NAN;
    let err = ode::integrate(
        nan,
        2.0,
        [0.5],
        3.0,
        ode::no_events(),
        &dop(1e-9),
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
    let d = dop(1e-9);
    let cases = [
        run(f64::NAN, [1.0, 0.0], 1.0, d, Output::None),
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
            Options { h_max: 0.0, ..d },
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
    let err = dop853::integrate_fixed_steps(oscillator, 0.0, [1.0, 0.0], 1.0, 0).unwrap_err();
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
