//! Measured convergence orders, accuracy against tolerance, long-time accuracy and work.

use std::f64::consts::PI;

use sarasim::ode::{self, Method, Options, Output, rk4};

use crate::common::*;

#[test]
fn fixed_step_global_error_on_a_nonlinear_problem_converges_with_the_method_order() {
    // The limit-cycle problem over [0, 3] with n equal steps: the observed order
    // log2(e(h) / e(h/2)) tends to p (5 for DOPRI5, 8 for DOP853) as h shrinks, before
    // round-off. Measured: DOPRI5 approaches from above (5.68 at 16 → 32 steps, then 5.49,
    // 5.31, 5.06 from 64 to 512 steps; 1024 steps reach round-off); DOP853 7.93, 7.98 (errors
    // 1.9e-9, 7.7e-12, 3.1e-14; 64 steps reach round-off).
    let t_end = 3.0;
    for (m, ns) in METHODS
        .iter()
        .zip([&[64usize, 128, 256, 512][..], &[8, 16, 32]])
    {
        let errs: Vec<f64> = ns
            .iter()
            .map(|&n| {
                let sol = m
                    .fixed_steps(limit_cycle, 0.0, limit_cycle_exact(0.0), t_end, n)
                    .unwrap();
                assert_eq!(sol.stats.rhs_evaluations, 1 + m.stages_accepted * n);
                limit_cycle_error(sol.t, &sol.y)
            })
            .collect();
        let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        let p = f64::from(m.order);
        let last = orders[orders.len() - 1];
        assert!(
            (last - p).abs() < 0.3,
            "{:?}: observed orders {orders:?}, errors {errs:?}",
            m.method
        );
        // ... and each halving comes closer to p (not a lucky last pair).
        for w in orders.windows(2) {
            assert!(
                (w[1] - p).abs() <= (w[0] - p).abs() + 0.05,
                "{:?}: observed orders {orders:?}",
                m.method
            );
        }
    }
}

#[test]
fn forced_steps_through_integrate_have_the_method_order() {
    // The adaptive integrator with huge tolerances and h_max = h takes exactly the fixed
    // steps: the same order on the oscillator over one period. Measured slopes 5.02, 8.02.
    let t_end = 2.0 * PI;
    for (m, ns) in METHODS
        .iter()
        .zip([&[16usize, 32, 64, 128][..], &[8, 16, 32]])
    {
        let hs: Vec<f64> = ns.iter().map(|&n| t_end / n as f64).collect();
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| {
                let options = Options {
                    rtol: 1e6,
                    atol: 1e6,
                    h_initial: Some(h),
                    h_max: h,
                    method: m.method,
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
        assert!(
            (p - f64::from(m.order)).abs() < 0.3,
            "{:?}: order {p}, errors {errs:?}",
            m.method
        );
    }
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
fn dense_output_local_error_is_one_order_above_the_interpolant() {
    // One step from the exact state of the limit-cycle problem: the worst interpolation error
    // over the step scales as h^(q+1) for an interpolant of order q (4 for DOPRI5, 7 for
    // DOP853), the end point as h^(p+1). Measured: DOPRI5 dense 4.88, end 6.03; DOP853 dense
    // 8.05, end 9.19.
    let y0 = limit_cycle_exact(0.0);
    for (m, hs) in METHODS
        .iter()
        .zip([[0.2, 0.1, 0.05, 0.025], [0.8, 0.4, 0.2, 0.1]])
    {
        let mut dense_errs = Vec::new();
        let mut end_errs = Vec::new();
        for &h in &hs {
            let ts: Vec<f64> = (0..=20).map(|j| h * f64::from(j) / 20.0).collect();
            let (y_end, dense) = m.one_step(limit_cycle, y0, h, &ts);
            let worst = ts[1..20]
                .iter()
                .zip(&dense[1..20])
                .map(|(&t, y)| limit_cycle_error(t, y))
                .fold(0.0, f64::max);
            dense_errs.push(worst);
            end_errs.push(limit_cycle_error(h, &y_end));
            // The interpolant reproduces the step's end points.
            for i in 0..2 {
                assert!((dense[0][i] - y0[i]).abs() < 1e-15, "{:?}", m.method);
                assert!((dense[20][i] - y_end[i]).abs() < 1e-15, "{:?}", m.method);
            }
        }
        let p_dense = slope(&hs, &dense_errs);
        let p_end = slope(&hs, &end_errs);
        assert!(
            (p_dense - f64::from(m.dense_order + 1)).abs() < 0.3,
            "{:?}: dense {p_dense} {dense_errs:?}",
            m.method
        );
        assert!(
            (p_end - f64::from(m.order + 1)).abs() < 0.4,
            "{:?}: end {p_end} {end_errs:?}",
            m.method
        );
    }
}

#[test]
fn global_error_decreases_with_tolerance() {
    // Ten periods of the oscillator. Both methods are tolerance-proportional here: 100x
    // tighter tolerance, ~100x smaller error (measured DOPRI5 124, 106, 102, 101 with errors
    // 19-26 rtol; DOP853 100, 99, 100, 101 with errors 10.3-10.5 rtol); the roundoff floor
    // (~1e-14) is not reached.
    let t_end = 20.0 * PI;
    let rtols = [1e-4, 1e-6, 1e-8, 1e-10, 1e-12];
    for m in &METHODS {
        let errs: Vec<f64> = rtols
            .iter()
            .map(|&rtol| {
                let sol = ode::integrate(
                    oscillator,
                    0.0,
                    [1.0, 0.0],
                    t_end,
                    ode::no_events(),
                    &m.tol(rtol),
                    Output::None,
                    |_, _| {},
                )
                .unwrap();
                assert_eq!(sol.t.to_bits(), t_end.to_bits(), "t_end hit exactly");
                oscillator_error(sol.t, &sol.y)
            })
            .collect();
        let ratios: Vec<f64> = errs.windows(2).map(|w| w[0] / w[1]).collect();
        for (r, w) in ratios.iter().zip(rtols.windows(2)) {
            assert!(*r > 50.0, "{:?}: errors {errs:?} for rtol {w:?}", m.method);
        }
        for (&e, &rtol) in errs.iter().zip(&rtols) {
            assert!(
                e < 100.0 * rtol && e > rtol,
                "{:?}: err {e} at rtol {rtol}",
                m.method
            );
        }
    }
}

#[test]
fn oscillator_over_100_periods_keeps_energy_and_phase() {
    // rtol = atol = 1e-10 over 100 periods: energy (x² + v²)/2 = 1/2 and the phase
    // atan2(−v, x) = t hold to a small multiple of the tolerance per period. Measured:
    // DOP853 energy 1.3e-9, phase 1.05e-8 rad, state 1.06e-8 (1764 steps, each with a local
    // error near the tolerance, accumulating mostly as phase); DOPRI5 energy 1.9e-8, phase
    // 1.4e-9 rad, state 1.9e-8 (15 503 steps: its error accumulates as amplitude).
    let t_end = 200.0 * PI;
    for m in &METHODS {
        let mut worst_energy: f64 = 0.0;
        let sol = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            t_end,
            ode::no_events(),
            &m.tol(1e-10),
            Output::EveryStep,
            |_, y| {
                worst_energy = worst_energy.max((0.5 * (y[0] * y[0] + y[1] * y[1]) - 0.5).abs());
            },
        )
        .unwrap();
        assert_eq!(sol.t.to_bits(), t_end.to_bits());
        let phase = (-sol.y[1]).atan2(sol.y[0]); // t_end ≡ 0 mod 2π
        let err = oscillator_error(sol.t, &sol.y);
        let (energy_bound, state_bound) = match m.method {
            Method::Dopri5 => (4e-8, 4e-8),
            Method::Dop853 => (1e-8, 2e-8),
        };
        assert!(
            worst_energy < energy_bound,
            "{:?}: energy drift {worst_energy:e}",
            m.method
        );
        assert!(
            phase.abs() < state_bound,
            "{:?}: phase error {phase:e} rad",
            m.method
        );
        assert!(err < state_bound, "{:?}: state error {err:e}", m.method);
        // Not suspiciously exact either: the error is that of a real integration.
        assert!(err > 1e-12, "{:?}: state error {err:e}", m.method);
        // The Output::EveryStep run never needed the interpolant: no dense-output evaluations.
        let s = sol.stats;
        assert_eq!(
            s.rhs_evaluations,
            m.evaluations_without_dense(s.accepted_steps, s.rejected_steps),
            "{:?}",
            m.method
        );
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
