//! Validation of the ODE integrators (`sarasim::ode`) against analytic solutions: one suite
//! over both adaptive methods (DOPRI5 and DOP853, selected through `Options::method`), each
//! test run for each method with that method's theoretical orders and cost per step, plus the
//! fixed-step RK4 where it shares the semantics.
//!
//! - [`order`]: measured convergence orders of the steps and of the dense output, accuracy
//!   against tolerance, long-time accuracy, the work saved by DOP853 at equal error.
//! - [`output`]: the output schedule (intervals from the dense output, every step, backwards,
//!   zero-length and shorter-than-h_min spans).
//! - [`events`]: event location, stop and record events, direction filters, several roots in
//!   one step, the stop state, retaking a step.
//! - [`errors`]: every error variant, reported with its time and state, and the dispatch of
//!   `Options::method`.

mod common;
mod errors;
mod events;
mod order;
mod output;
