//! The descent's history rows and the running maxima of its loads.

use super::riser::{Eval, Segment};
use super::{CROSS, CROSS_V, MAX_PARACHUTES, STATE_LEN};
use crate::history::History;
use crate::phase::planar::idx;
use crate::state::wrapped_deg;

/// Samples a [`Peak`] keeps: a local maximum and up to two samples on each side.
pub(super) const PEAK_WINDOW: usize = 5;

/// Maximum of a sampled quantity (the samples are the integrator's steps), refined at each
/// local maximum by the interpolating polynomial through it and up to two samples on each
/// side (quartic inside a segment, cubic or parabola near its ends), whose maximum between the
/// neighbouring samples is found by Newton's method on p' = 0 from the vertex of the parabola
/// through the three nearest samples.
///
/// Why more than the parabola: the vertex of a parabola through three samples spaced h apart
/// errs by O(h³ |v‴|) relative to the true maximum, ≈ 2e-4 for the main's opening load with
/// Knacke inflation and added mass (a smooth peak inside the inflation, steps capped at t_f/20),
/// which made that load scatter with the tolerance. The quartic's error is O(h⁵ |v⁽⁵⁾|).
#[derive(Clone, Copy, Debug)]
pub(super) struct Peak {
    pub(super) t: [f64; PEAK_WINDOW],
    pub(super) v: [f64; PEAK_WINDOW],
    pub(super) n: usize,
    pub(super) max: f64,
    pub(super) t_max: f64,
}

impl Default for Peak {
    fn default() -> Self {
        Self {
            t: [0.0; PEAK_WINDOW],
            v: [0.0; PEAK_WINDOW],
            n: 0,
            max: f64::NEG_INFINITY,
            t_max: f64::NAN,
        }
    }
}

impl Peak {
    pub(super) fn push(&mut self, t: f64, v: f64) {
        if v > self.max {
            self.max = v;
            self.t_max = t;
        }
        if self.n == PEAK_WINDOW {
            self.t.copy_within(1.., 0);
            self.v.copy_within(1.., 0);
        } else {
            self.n += 1;
        }
        self.t[self.n - 1] = t;
        self.v[self.n - 1] = v;
        // the sample that now has two later neighbours (and at least one earlier)
        if self.n >= 4 {
            self.refine(self.n - 3);
        }
    }

    /// Refines the maximum with sample `c` of the window if it is a local maximum (it has a
    /// neighbour on each side).
    pub(super) fn refine(&mut self, c: usize) {
        let (t0, t1, t2) = (self.t[c - 1], self.t[c], self.t[c + 1]);
        let (v0, v1, v2) = (self.v[c - 1], self.v[c], self.v[c + 1]);
        if !(v1 >= v0 && v1 > v2 && t1 > t0 && t2 > t1) {
            return;
        }
        let d1 = (v1 - v0) / (t1 - t0);
        let d2 = (v2 - v1) / (t2 - t1);
        let curv = (d2 - d1) / (t2 - t0);
        if curv >= 0.0 {
            return;
        }
        // v(t) = v1 + b (t − t1) + curv (t − t1)², b from the two slopes.
        let b = d1 + curv * (t1 - t0);
        let tv = t1 - b / (2.0 * curv);
        if !(tv > t0 && tv < t2) {
            return;
        }
        let mut best = (tv, v1 + b * (tv - t1) + curv * (tv - t1) * (tv - t1));
        let lo = c.saturating_sub(2);
        let hi = (c + 2).min(self.n - 1);
        if hi - lo >= 3 {
            if let Some(q) = newton_max(&self.t[lo..=hi], &self.v[lo..=hi], tv, t0, t2) {
                best = q;
            }
        }
        if best.1 > self.max {
            self.max = best.1;
            self.t_max = best.0;
        }
    }

    /// Refines with the last sample that has a later neighbour, then forgets the samples (not
    /// the maximum): a discontinuity follows, or the integration has ended.
    pub(super) fn break_window(&mut self) {
        if self.n >= 3 {
            self.refine(self.n - 2);
        }
        self.n = 0;
    }
}

/// The maximum in (`a`, `b`) of the polynomial through the points (`ts`, `vs`) (2 to
/// [`PEAK_WINDOW`] of them, `ts` strictly increasing), by Newton's method on p' = 0 from `x0`:
/// (t, p(t)), or `None` if an iterate leaves the interval or meets p'' ≥ 0, or after 12
/// iterations without convergence.
pub(super) fn newton_max(ts: &[f64], vs: &[f64], x0: f64, a: f64, b: f64) -> Option<(f64, f64)> {
    let k = ts.len();
    // Newton's divided differences in place: p = c0 + (x − t0)(c1 + (x − t1)(c2 + …)).
    let mut c = [0.0; PEAK_WINDOW];
    c[..k].copy_from_slice(vs);
    for j in 1..k {
        for i in (j..k).rev() {
            let dt = ts[i] - ts[i - j];
            if dt <= 0.0 {
                return None;
            }
            c[i] = (c[i] - c[i - 1]) / dt;
        }
    }
    // p, p' and p'' by Horner's scheme on the Newton form
    let eval = |x: f64| {
        let (mut p, mut d1, mut d2) = (c[k - 1], 0.0, 0.0);
        for i in (0..k - 1).rev() {
            let dx = x - ts[i];
            d2 = d2 * dx + 2.0 * d1;
            d1 = d1 * dx + p;
            p = p * dx + c[i];
        }
        (p, d1, d2)
    };
    let tol = 1e-12 * (b - a).abs();
    let mut x = x0;
    for _ in 0..12 {
        let (_, d1, d2) = eval(x);
        if d2.is_nan() || d2 >= 0.0 {
            return None;
        }
        let step = d1 / d2;
        x -= step;
        if !(x > a && x < b) {
            return None;
        }
        if step.abs() <= tol {
            return Some((x, eval(x).0));
        }
    }
    None
}

/// History columns before the per-parachute tensions.
pub(super) const BASE_COLUMNS: [&str; 17] = [
    "t_s",
    "t_phase_s",
    "altitude_m",
    "downrange_m",
    "crossrange_m",
    "velocity_m_s",
    "vertical_velocity_m_s",
    "airspeed_m_s",
    "flight_path_deg",
    "aoa_deg",
    "pitch_deg",
    "pitch_rate_rad_s",
    "dynamic_pressure_pa",
    "load_g",
    "drag_area_m2",
    "drift_m",
    "quasi_steady",
];

/// History rows and running maxima.
pub(super) struct Recorder {
    pub(super) record: bool,
    pub(super) history: History,
    pub(super) ncols: usize,
    pub(super) max_load: Peak,
    pub(super) peaks: [Peak; MAX_PARACHUTES],
    pub(super) t0: f64,
    pub(super) x0: f64,
    pub(super) y0: f64,
}

impl Recorder {
    pub(super) fn break_windows(&mut self) {
        self.max_load.break_window();
        for p in self.peaks.iter_mut() {
            p.break_window();
        }
    }

    /// One history row (when recording) and, unless `fill` (a row filled in from the dense
    /// output between step ends), one sample of the peak loads: the peaks follow the steps
    /// only, so the summary does not depend on the history mode.
    pub(super) fn sample(
        &mut self,
        ts: f64,
        ys: &[f64; STATE_LEN],
        e: &Eval,
        seg: &Segment,
        quasi: bool,
        fill: bool,
    ) {
        if !fill {
            self.max_load.push(ts, e.load_g);
            for k in 0..seg.n {
                self.peaks[seg.index[k]].push(ts, e.tension[k]);
            }
        }
        if !self.record {
            return;
        }
        let mut row = [0.0; BASE_COLUMNS.len() + MAX_PARACHUTES];
        let (u, w, v) = (ys[idx::U], ys[idx::W], ys[CROSS_V]);
        let dx = ys[idx::X] - self.x0;
        let dyc = ys[CROSS] - self.y0;
        let va = e.d.airspeed_m_s;
        row[0] = ts;
        row[1] = ts - self.t0;
        row[2] = ys[idx::H];
        row[3] = ys[idx::X];
        row[4] = ys[CROSS];
        row[5] = (u * u + w * w + v * v).sqrt();
        row[6] = w;
        row[7] = va;
        row[8] = wrapped_deg(w.atan2(u));
        row[9] = wrapped_deg(e.d.alpha_rad);
        row[10] = wrapped_deg(ys[idx::THETA]);
        row[11] = ys[idx::OMEGA];
        row[12] = 0.5 * e.density * va * va;
        row[13] = e.load_g;
        row[14] = e.drag_area_m2;
        row[15] = (dx * dx + dyc * dyc).sqrt();
        row[16] = if quasi { 1.0 } else { 0.0 };
        for k in 0..seg.n {
            row[BASE_COLUMNS.len() + seg.index[k]] = e.tension[k];
        }
        self.history.push(&row[..self.ncols]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_of_samples_is_exact_for_a_quartic_and_refined_at_the_window_end() {
        // v = 5 − (t − 1.23)² − 0.3 (t − 1.23)³ + 0.2 (t − 1.23)⁴: maximum 5 at t = 1.23, a
        // quartic the five-sample fit reproduces exactly whatever the (uneven) sample times
        let v = |t: f64| {
            let x = t - 1.23;
            5.0 - x * x - 0.3 * x * x * x + 0.2 * x * x * x * x
        };
        let times = [0.5, 0.81, 1.1, 1.3, 1.62, 1.9, 2.3];
        let mut p = Peak::default();
        for &t in &times {
            p.push(t, v(t));
        }
        assert!((p.max - 5.0).abs() < 1e-13, "{}", p.max);
        assert!((p.t_max - 1.23).abs() < 1e-7, "{}", p.t_max);
        // the same maximum at the last sample but one of a window: refined when the window
        // breaks, from the four samples around it (a cubic: close, not exact)
        let mut p = Peak::default();
        for &t in &times[..5] {
            p.push(t, v(t));
        }
        assert!(p.max < 4.999, "not refined yet: {}", p.max);
        p.break_window();
        assert!((p.max - 5.0).abs() < 1e-3, "{}", p.max);
        assert!(p.max > v(1.3), "{}", p.max);
    }
}
