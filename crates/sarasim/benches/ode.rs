//! Integrator throughput on the harmonic oscillator y'' = −y: DOPRI5 and DOP853 over 1000
//! periods at rtol = atol = 1e-9 (with and without a never-firing event and per-step output;
//! DOP853 also with interval output, which needs its dense output in every step), and
//! fixed-step RK4. Criterion reports elements (= accepted steps) per second.

// `criterion_group!` generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sarasim::ode::{self, Direction, Event, EventAction, Method, Options, Output, rk4};
use std::hint::black_box;

fn oscillator(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = y[1];
    dy[1] = -y[0];
}

const T_END: f64 = 2000.0 * std::f64::consts::PI;

fn options(method: Method) -> Options {
    Options {
        rtol: 1e-9,
        atol: 1e-9,
        method,
        ..Options::default()
    }
}

fn dopri5(c: &mut Criterion) {
    adaptive(c, Method::Dopri5, "dopri5_oscillator_1000_periods_rtol1e-9");
}

fn dop853(c: &mut Criterion) {
    adaptive(c, Method::Dop853, "dop853_oscillator_1000_periods_rtol1e-9");
}

fn adaptive(c: &mut Criterion, method: Method, group_name: &str) {
    let far = |_t: f64, y: &[f64; 2]| y[0] - 10.0;
    let events = [Event {
        name: "never",
        function: &far,
        direction: Direction::Both,
        action: EventAction::Stop,
    }];
    let mut group = c.benchmark_group(group_name);
    for (label, evs, output) in [
        ("plain", &events[..0], Output::None),
        ("event_every_step_output", &events[..], Output::EveryStep),
        ("interval_output_0.5", &events[..0], Output::Interval(0.5)),
    ] {
        let steps = ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            T_END,
            evs,
            &options(method),
            output,
            |_, _| {},
        )
        .map(|s| s.stats.accepted_steps)
        .unwrap_or(1);
        group.throughput(Throughput::Elements(steps as u64));
        group.bench_function(label, |b| {
            b.iter(|| {
                let mut acc = 0.0;
                let sol = ode::integrate(
                    oscillator,
                    0.0,
                    black_box([1.0, 0.0]),
                    T_END,
                    evs,
                    &options(method),
                    output,
                    |t, _| acc += t,
                );
                black_box((sol.map(|s| s.y[0]).ok(), acc))
            })
        });
    }
    group.finish();
}

fn rk4_fixed(c: &mut Criterion) {
    let n = 100_000;
    let mut group = c.benchmark_group("rk4_oscillator_1000_periods");
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function("100k_steps", |b| {
        b.iter(|| {
            let sol = rk4::integrate_fixed(
                oscillator,
                0.0,
                black_box([1.0, 0.0]),
                T_END,
                n,
                ode::no_events(),
            );
            black_box(sol.map(|s| s.y[0]).ok())
        })
    });
    group.finish();
}

criterion_group!(benches, dopri5, dop853, rk4_fixed);
criterion_main!(benches);
