//! Event location: stop and record events, direction filters, several roots in one step, an
//! event zero at the start, the stop state from the dense output, retaking a step.

use std::f64::consts::PI;

use sarasim::ode::{self, Direction, Event, Method, Options, Output, Termination, rk4};

use crate::common::*;

#[test]
fn falling_body_impact_time_matches_sqrt_2h_over_g() {
    let h0 = 1000.0;
    let ground = |_t: f64, y: &[f64; 2]| y[0];
    let events = [Event::stop("ground", &ground, Direction::Falling)];
    let expected = (2.0 * h0 / G).sqrt();
    for m in &METHODS {
        // Default step selection, many short steps (the root inside a later step), and a
        // loose event tolerance.
        for (h_max, event_tolerance_s) in [(f64::INFINITY, 1e-10), (0.7, 1e-10), (0.7, 1e-4)] {
            let options = Options {
                h_max,
                event_tolerance_s,
                ..m.options()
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
            // The solution is quadratic, so both interpolants are exact: the time error is
            // the root finder's.
            assert!(
                (sol.t - expected).abs() <= event_tolerance_s,
                "{:?}: {} vs {expected} (tolerance {event_tolerance_s})",
                m.method,
                sol.t
            );
            let height_bound = event_tolerance_s * G * expected + 1e-9;
            assert!(
                sol.y[0].abs() < height_bound,
                "height at impact {}",
                sol.y[0]
            );
            assert!((sol.y[1] + G * sol.t).abs() < 1e-8);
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
            &m.options(),
            Output::Interval(1.0),
            |t, _| times.push(t),
        )
        .unwrap();
        assert_eq!(times.len(), 16, "{:?}: {times:?}", m.method);
        for (k, t) in times[..15].iter().enumerate() {
            assert!((t - k as f64).abs() < 1e-12);
        }
        assert_eq!(times[15].to_bits(), sol.t.to_bits());
    }
    // RK4, too.
    let sol = rk4::integrate_fixed(falling, 0.0, [h0, 0.0], 100.0, 37, &events).unwrap();
    assert!(
        (sol.t - expected).abs() < 1e-9,
        "rk4 {} vs {expected}",
        sol.t
    );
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
    for m in &METHODS {
        let options = Options {
            h_initial: Some(10.0),
            ..m.options()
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
        assert_eq!(
            sol.stats.accepted_steps, 1,
            "{:?}: both roots in one step",
            m.method
        );
        assert_eq!(
            sol.termination,
            Termination::Event {
                index: 1,
                name: "early"
            }
        );
        assert!((sol.t - 0.3).abs() < 1e-10 && (sol.y[0] - 0.3).abs() < 1e-10);
        assert_eq!(sol.events.len(), 1, "the later stop never fires");
    }

    // A curved solution, both roots in the single step [0, 1.5] (forced by h_initial and
    // loose tolerances), the earlier one listed second.
    let at_half = |_t: f64, y: &[f64; 2]| y[0] - 0.5; // cos t = 0.5 at π/3
    let at_03 = |_t: f64, y: &[f64; 2]| y[0] - 0.3; // cos t = 0.3 at acos(0.3)
    let events = [
        Event::stop("x=0.3", &at_03, Direction::Falling),
        Event::stop("x=0.5", &at_half, Direction::Falling),
    ];
    let one_step_stop = Termination::Event {
        index: 1,
        name: "x=0.5",
    };
    for m in &METHODS {
        let options = Options {
            h_initial: Some(1.5),
            ..m.tol(1e-3)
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
        assert_eq!(sol.stats.accepted_steps, 1, "{:?}: one step", m.method);
        assert_eq!(sol.termination, one_step_stop, "{:?}", m.method);
        // The root is that of the interpolant of a step accepted at rtol 1e-3. Measured
        // errors: DOP853 1.2e-5, DOPRI5 5.6e-4.
        assert!((sol.t - PI / 3.0).abs() < 1e-3, "{:?}: {}", m.method, sol.t);
    }
    // RK4 taking a single step over both roots.
    let sol = rk4::integrate_fixed(oscillator, 0.0, [1.0, 0.0], 1.5, 1, &events).unwrap();
    assert_eq!(sol.termination, one_step_stop);
    // One RK4 step of 1.5 is crude: the root is of the interpolant, within its error.
    assert!((sol.t - PI / 3.0).abs() < 2e-2, "{}", sol.t);
}

#[test]
fn direction_filters_follow_the_direction_of_integration() {
    // x = cos t falls through 0 at π/2 and rises through 0 at 3π/2.
    let x = |_t: f64, y: &[f64; 2]| y[0];
    for (direction, expected) in [
        (Direction::Rising, 1.5 * PI),
        (Direction::Falling, 0.5 * PI),
        (Direction::Both, 0.5 * PI),
    ] {
        let events = [Event::stop("x=0", &x, direction)];
        for m in &METHODS {
            let sol = ode::integrate(
                oscillator,
                0.0,
                [1.0, 0.0],
                10.0,
                &events,
                &m.tol(1e-10),
                Output::None,
                |_, _| {},
            )
            .unwrap();
            assert!(
                (sol.t - expected).abs() < 1e-8,
                "{:?} {direction:?}: {} vs {expected}",
                m.method,
                sol.t
            );
        }
        let rk = rk4::integrate_fixed(oscillator, 0.0, [1.0, 0.0], 10.0, 1000, &events).unwrap();
        assert!(
            (rk.t - expected).abs() < 1e-8,
            "rk4 {direction:?}: {}",
            rk.t
        );
    }
    // Backwards from 3, x = cos t goes from −0.99 up through 0 at π/2 (rising, in the order
    // of integration), then down through 0 at −π/2 (falling).
    let t0: f64 = 3.0;
    let y0 = [t0.cos(), -t0.sin()];
    for (direction, expected) in [
        (Direction::Both, PI / 2.0),
        (Direction::Rising, PI / 2.0),
        (Direction::Falling, -PI / 2.0),
    ] {
        let events = [Event::stop("x=0", &x, direction)];
        for m in &METHODS {
            let sol = ode::integrate(
                oscillator,
                t0,
                y0,
                -2.0,
                &events,
                &m.tol(1e-10),
                Output::None,
                |_, _| {},
            )
            .unwrap();
            assert!(
                (sol.t - expected).abs() < 1e-8,
                "{:?} backwards {direction:?}: {}",
                m.method,
                sol.t
            );
        }
    }
}

#[test]
fn record_events_are_recorded_at_the_right_times() {
    // Zeros of cos t at π/2 + kπ; rising ones only at 3π/2 + 2kπ. The event times come from
    // the interpolant, which is not exact here.
    let x = |_t: f64, y: &[f64; 2]| y[0];
    let events = [
        Event::record("zero", &x, Direction::Both),
        Event::record("rising zero", &x, Direction::Rising),
    ];
    let t_end = 10.0 * PI;
    for m in &METHODS {
        let mut observed = Vec::new();
        let sol = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            t_end,
            &events,
            &m.tol(1e-11),
            Output::None,
            |t, _| observed.push(t),
        )
        .unwrap();
        assert_eq!(sol.termination, Termination::EndTime);
        assert!(observed.is_empty(), "Output::None calls no observer");
        let times = |index: usize| -> Vec<f64> {
            sol.events
                .iter()
                .filter(|e| e.index == index)
                .map(|e| e.t)
                .collect()
        };
        let (zeros, rising) = (times(0), times(1));
        assert_eq!(zeros.len(), 10, "{:?}", m.method);
        assert_eq!(rising.len(), 5, "{:?}", m.method);
        for (k, t) in zeros.iter().enumerate() {
            assert!(
                (t - (0.5 + k as f64) * PI).abs() < 1e-9,
                "{:?} {k}: {t}",
                m.method
            );
        }
        for (k, t) in rising.iter().enumerate() {
            assert!(
                (t - (1.5 + 2.0 * k as f64) * PI).abs() < 1e-9,
                "{:?} {k}: {t}",
                m.method
            );
        }
        for hit in &sol.events {
            assert!(hit.y[0].abs() < 1e-9 && (hit.y[1].abs() - 1.0).abs() < 1e-9);
        }
        for w in sol.events.windows(2) {
            assert!(w[1].t >= w[0].t, "time order");
        }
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
    for m in &METHODS {
        let options = Options {
            h_initial: Some(10.0),
            ..m.options()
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
        assert_eq!(sol.stats.accepted_steps, 1, "{:?}", m.method);
        let names: Vec<&str> = sol.events.iter().map(|e| e.name).collect();
        assert_eq!(names, ["b", "a", "stop"], "{:?}", m.method);
        for (hit, t) in sol.events.iter().zip([0.2, 0.4, 0.6]) {
            assert!((hit.t - t).abs() < 1e-10);
        }
        assert!((sol.t - 0.6).abs() < 1e-10);
        assert_eq!(observed.len(), 4, "t0, three events; {observed:?}");
    }
}

#[test]
fn event_exactly_zero_at_start_does_not_fire_there() {
    // sin t starts at 0: the first crossing is at π.
    let x = |_t: f64, y: &[f64; 2]| y[0];
    let events = [Event::stop("x=0", &x, Direction::Both)];
    let sine = [0.0, 1.0];
    for m in &METHODS {
        let run = |t_end: f64| {
            ode::integrate(
                oscillator,
                0.0,
                sine,
                t_end,
                &events,
                &m.tol(1e-10),
                Output::None,
                |_, _| {},
            )
            .unwrap()
        };
        let sol = run(10.0);
        assert!((sol.t - PI).abs() < 1e-8, "{:?}: {}", m.method, sol.t);
        let sol = run(3.0);
        assert_eq!(sol.termination, Termination::EndTime, "{:?}", m.method);
        assert!(sol.events.is_empty());
    }
}

#[test]
fn stop_event_state_comes_from_dense_output_and_stats_count_the_step() {
    // Harmonic oscillator stopped at x = 0 (t = π/2): state (0, -1).
    let x = |_t: f64, y: &[f64; 2]| y[0];
    let events = [Event::stop("x=0", &x, Direction::Falling)];
    for m in &METHODS {
        let sol = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            10.0,
            &events,
            &m.tol(1e-12),
            Output::None,
            |_, _| {},
        )
        .unwrap();
        assert!((sol.t - PI / 2.0).abs() < 1e-10, "{:?}", m.method);
        assert!(sol.y[0].abs() < 1e-10 && (sol.y[1] + 1.0).abs() < 1e-10);
        let s = sol.stats;
        assert!(s.accepted_steps > 0);
        // Every step's stages; DOP853 adds its three dense-output stages for the one step
        // whose interpolant located the root (DOPRI5's interpolant needs none).
        let dense = match m.method {
            Method::Dopri5 => 0,
            Method::Dop853 => 3,
        };
        assert_eq!(
            s.rhs_evaluations,
            m.evaluations_without_dense(s.accepted_steps, s.rejected_steps) + dense,
            "{:?}: {s:?}",
            m.method
        );
    }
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
    for m in &METHODS {
        let method = m.method;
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
            &m.tol(1e-7),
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
