//! Proves that the integrators allocate nothing per step: a counting global allocator (one per
//! test binary, hence this separate file) counts allocations made on the test's own thread
//! while long integrations run, after a warm-up call.

use sarasim::ode::{self, Direction, Event, EventAction, Method, Options, Output, rk4};

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

fn oscillator(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = y[1];
    dy[1] = -y[0];
}

#[test]
fn long_integrations_allocate_nothing() {
    let t_end = 2000.0 * std::f64::consts::PI; // 1000 periods
    let options = Options {
        rtol: 1e-9,
        atol: 1e-9,
        ..Options::default()
    };
    // Events that never fire still run detection after every step.
    let far = |_t: f64, y: &[f64; 2]| y[0] - 10.0;
    let events = [
        Event {
            name: "never (stop)",
            function: &far,
            direction: Direction::Both,
            action: EventAction::Stop,
        },
        Event {
            name: "never (record)",
            function: &far,
            direction: Direction::Rising,
            action: EventAction::Record,
        },
    ];
    let mut sink = 0.0;
    let outputs = [Output::None, Output::EveryStep, Output::Interval(0.5)];
    let run = |method: Method, output: Output, events: &[Event<'_, 2>], sink: &mut f64| {
        ode::integrate(
            oscillator,
            0.0,
            [1.0, 0.0],
            t_end,
            events,
            &Options { method, ..options },
            output,
            |t, y| *sink += t + y[0],
        )
        .map(|s| s.stats.accepted_steps)
    };
    // Warm-up (any lazy runtime initialisation happens here).
    let _ = run(Method::Dopri5, Output::None, &events, &mut sink);
    // DOP853 takes fewer, longer steps (about 3000 here); Interval(0.5) makes it compute its
    // dense output in nearly every step.
    for (method, min_steps) in [(Method::Dopri5, 10_000), (Method::Dop853, 2_000)] {
        for output in outputs {
            for evs in [&events[..0], &events[..]] {
                let before = allocations();
                let steps = run(method, output, evs, &mut sink);
                let after = allocations();
                let steps = steps.unwrap();
                assert!(steps > min_steps, "a long integration: {steps} steps");
                assert_eq!(
                    after - before,
                    0,
                    "{method:?}, {output:?} with {} events: {} allocations in {steps} steps",
                    evs.len(),
                    after - before
                );
            }
        }
    }
    let before = allocations();
    let sol = rk4::integrate_fixed(oscillator, 0.0, [1.0, 0.0], t_end, 50_000, &events);
    let after = allocations();
    assert!(sol.is_ok());
    assert_eq!(after - before, 0, "rk4: {} allocations", after - before);
    assert!(sink.is_finite());

    // The counter does count: a recorded event allocates the events Vec.
    let zero = |_t: f64, y: &[f64; 2]| y[0];
    let recording = [Event {
        name: "zero",
        function: &zero,
        direction: Direction::Both,
        action: EventAction::Record,
    }];
    let before = allocations();
    let sol = run(Method::Dop853, Output::None, &recording, &mut sink);
    let after = allocations();
    assert!(sol.is_ok());
    assert!(
        after > before,
        "the counting allocator saw the events Vec grow"
    );
}
