//! Dormand-Prince 5(4) with PI step control, dense output and event location.

use super::{Event, OdeError, Options, Output, Solution};

/// Integrates dy/dt = f(t, y) from `t0` to `t_end` (which may be below `t0`: integration runs
/// backwards), stopping early at the first [`super::EventAction::Stop`] event.
///
/// `observer(t, y)` is called as `output` says. `t_end` is hit exactly.
pub fn integrate<const N: usize, F, O>(
    _rhs: F,
    _t0: f64,
    _y0: [f64; N],
    _t_end: f64,
    _events: &[Event<'_, N>],
    _options: &Options,
    _output: Output,
    _observer: O,
) -> Result<Solution<N>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
    O: FnMut(f64, &[f64; N]),
{
    Err(OdeError::InvalidInput("DOPRI5 not implemented yet".into()))
}
