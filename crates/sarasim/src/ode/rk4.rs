//! Classical fixed-step fourth-order Runge-Kutta, for convergence studies.

use super::{Event, OdeError, Solution};

/// Integrates dy/dt = f(t, y) from `t0` to `t_end` with `n_steps` equal steps.
pub fn integrate_fixed<const N: usize, F>(
    _rhs: F,
    _t0: f64,
    _y0: [f64; N],
    _t_end: f64,
    _n_steps: usize,
    _events: &[Event<'_, N>],
) -> Result<Solution<N>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    Err(OdeError::InvalidInput("RK4 not implemented yet".into()))
}
