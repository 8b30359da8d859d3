//! Test problems with known solutions, and what each method is in theory.

use sarasim::ode::{Method, OdeError, Options, Solution, dop853, dopri5};

/// The two adaptive methods, each with its theoretical properties.
pub const METHODS: [Profile; 2] = [
    Profile {
        method: Method::Dopri5,
        order: 5,
        dense_order: 4,
        stages_accepted: 6,
        stages_rejected: 6,
    },
    Profile {
        method: Method::Dop853,
        order: 8,
        dense_order: 7,
        stages_accepted: 12,
        stages_rejected: 11,
    },
];

/// What a method is in theory: the orders the tests measure against and the right-hand-side
/// evaluations a step costs (FSAL: the last stage of an accepted step is the next one's
/// first).
#[derive(Clone, Copy, Debug)]
pub struct Profile {
    /// The method.
    pub method: Method,
    /// Order of the propagated solution.
    pub order: u32,
    /// Order of the continuous extension (dense output).
    pub dense_order: u32,
    /// Evaluations per accepted step.
    pub stages_accepted: usize,
    /// Evaluations per rejected step.
    pub stages_rejected: usize,
}

impl Profile {
    /// Options at rtol = atol = `rtol` for this method.
    pub fn tol(&self, rtol: f64) -> Options {
        Options {
            rtol,
            atol: rtol,
            method: self.method,
            ..Options::default()
        }
    }

    /// Default options for this method.
    pub fn options(&self) -> Options {
        Options {
            method: self.method,
            ..Options::default()
        }
    }

    /// `n` equal steps of this method from (t0, y0) to t_end.
    pub fn fixed_steps<const N: usize>(
        &self,
        f: impl FnMut(f64, &[f64; N], &mut [f64; N]),
        t0: f64,
        y0: [f64; N],
        t_end: f64,
        n: usize,
    ) -> Result<Solution<N>, OdeError> {
        match self.method {
            Method::Dopri5 => dopri5::integrate_fixed_steps(f, t0, y0, t_end, n),
            Method::Dop853 => dop853::integrate_fixed_steps(f, t0, y0, t_end, n),
        }
    }

    /// One step of size `h` from (0, y0): the end state and the dense output at `ts`.
    pub fn one_step<const N: usize>(
        &self,
        f: impl FnMut(f64, &[f64; N], &mut [f64; N]),
        y0: [f64; N],
        h: f64,
        ts: &[f64],
    ) -> ([f64; N], Vec<[f64; N]>) {
        match self.method {
            Method::Dopri5 => {
                let s = dopri5::single_step(f, 0.0, y0, h).unwrap();
                (s.y, ts.iter().map(|&t| s.dense.evaluate(t)).collect())
            }
            Method::Dop853 => {
                let s = dop853::single_step(f, 0.0, y0, h).unwrap();
                (s.y, ts.iter().map(|&t| s.dense.evaluate(t)).collect())
            }
        }
    }

    /// Evaluations of an integration of `accepted` and `rejected` steps that never used the
    /// dense output: one at t0, one for the initial-step probe, the stages of each step.
    pub fn evaluations_without_dense(&self, accepted: usize, rejected: usize) -> usize {
        2 + self.stages_accepted * accepted + self.stages_rejected * rejected
    }
}

/// y'' = −y as y = [x, v]; exact x = cos t, v = −sin t from [1, 0].
pub fn oscillator(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = y[1];
    dy[1] = -y[0];
}

/// Distance from the oscillator's exact state at `t`.
pub fn oscillator_error(t: f64, y: &[f64; 2]) -> f64 {
    ((y[0] - t.cos()).powi(2) + (y[1] + t.sin()).powi(2)).sqrt()
}

/// A nonlinear planar system with a known solution (the Hopf normal form): in polar
/// coordinates r' = r (1 − r²), θ' = 1, so r(t) = (1 + (1/r0² − 1) e^(−2t))^(−1/2), θ = t.
pub fn limit_cycle(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    let q = 1.0 - y[0] * y[0] - y[1] * y[1];
    dy[0] = -y[1] + y[0] * q;
    dy[1] = y[0] + y[1] * q;
}

/// Initial radius of the limit-cycle problem (the solution spirals out towards r = 1).
const R0: f64 = 0.2;

/// The limit-cycle problem's exact state at `t`.
pub fn limit_cycle_exact(t: f64) -> [f64; 2] {
    let r = 1.0 / (1.0 + (1.0 / (R0 * R0) - 1.0) * (-2.0 * t).exp()).sqrt();
    [r * t.cos(), r * t.sin()]
}

/// Distance from the limit-cycle problem's exact state at `t`.
pub fn limit_cycle_error(t: f64, y: &[f64; 2]) -> f64 {
    let e = limit_cycle_exact(t);
    ((y[0] - e[0]).powi(2) + (y[1] - e[1]).powi(2)).sqrt()
}

/// Standard gravity, m/s².
pub const G: f64 = 9.80665;

/// Falling body y = [height, vertical velocity].
pub fn falling(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
    dy[0] = y[1];
    dy[1] = -G;
}

/// y' = 1 (so y = t): every step is exact, so a single huge step is accepted.
pub fn ramp(_t: f64, _y: &[f64; 1], dy: &mut [f64; 1]) {
    dy[0] = 1.0;
}

/// Least-squares slope of log(err) against log(h).
pub fn slope(hs: &[f64], errs: &[f64]) -> f64 {
    let n = hs.len() as f64;
    let xs: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    num / den
}
