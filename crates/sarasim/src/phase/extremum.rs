//! Extrema, crossings and integrals of a quantity along an integration, located inside the
//! integrator's steps rather than read off an output grid, so that a phase's summary does not
//! depend on how often its history is sampled.
//!
//! For each accepted step [t₀, t₁] the caller knows the quantity v and its rate v̇ at both
//! ends (v̇ from the state derivative). Then:
//!
//! - [`hermite_max`]: the largest value of the cubic Hermite interpolant of (v₀, v̇₀, v₁, v̇₁)
//!   on the step, a cheap predictor (error ~ h⁴ v⁗ / 384) of where and how large the step's
//!   maximum is;
//! - [`Peak`]: the running maximum; a step whose predicted maximum comes within a margin of
//!   it is searched with [`brent_max`] on the step's dense output, so the maximum is exact to
//!   the integration's accuracy;
//! - [`SampledPeak`]: a [`Peak`] of a quantity known only at the step ends (no rate, no dense
//!   output: the descent's riser loads), refined by the polynomial through the samples around
//!   each local maximum;
//! - [`hermite_integral`]: ∫ v dt over the step by the corrected trapezoid rule
//!   h (v₀ + v₁)/2 + h² (v̇₀ − v̇₁)/12, exact for cubics;
//! - [`bisect`]: the crossing of a predicate (or the sign change of a function) inside the
//!   step.
//!
//! References: R. P. Brent, *Algorithms for Minimization without Derivatives* (1973), ch. 5
//! (`localmin`: golden section with parabolic interpolation); the corrected trapezoid rule
//! is the two-term Euler-Maclaurin formula.

/// Relative margin under the running maximum within which a step's predicted maximum is
/// searched exactly. The cubic predictor errs by about (ω h)⁴ / 384 of an oscillation's
/// amplitude: 0.26 % for ω h = 1 (six steps a period; the oscillating phases take 8-15 at
/// their tolerances), so 0.5 % misses no peak of steps up to ω h = 1.2.
pub(crate) const SEARCH_MARGIN: f64 = 0.005;

/// Largest value of the cubic Hermite interpolant of (v0, s0) at 0 and (v1, s1) at `h`
/// (`h` > 0) on [0, h], and where it is (offset from the step start).
pub(crate) fn hermite_max(v0: f64, s0: f64, v1: f64, s1: f64, h: f64) -> (f64, f64) {
    let mut best = if v1 >= v0 { (v1, h) } else { (v0, 0.0) };
    if h.is_nan() || h <= 0.0 {
        return best;
    }
    // p(x) = v0 + s0 x + c2 x² + c3 x³
    let d = (v1 - v0) / h;
    let c2 = (3.0 * d - 2.0 * s0 - s1) / h;
    let c3 = (s0 + s1 - 2.0 * d) / (h * h);
    let p = |x: f64| v0 + x * (s0 + x * (c2 + x * c3));
    // p'(x) = s0 + 2 c2 x + 3 c3 x² = 0
    let (a, b, c) = (3.0 * c3, 2.0 * c2, s0);
    let mut try_root = |x: f64| {
        if x > 0.0 && x < h && 2.0 * c2 + 6.0 * c3 * x < 0.0 {
            let v = p(x);
            if v > best.0 {
                best = (v, x);
            }
        }
    };
    if a.abs() <= 1e-300 || (a * h).abs() <= 1e-12 * b.abs() {
        if b != 0.0 {
            try_root(-c / b);
        }
    } else {
        let disc = b * b - 4.0 * a * c;
        if disc >= 0.0 {
            // the stable pair of roots
            let q = -0.5 * (b + b.signum() * disc.sqrt());
            if q != 0.0 {
                try_root(q / a);
                try_root(c / q);
            } else {
                try_root(0.0);
            }
        }
    }
    best
}

/// Largest |v| on [0, h] of the trigonometric Hermite interpolant of (v0, s0) at 0 and
/// (v1, s1) at `h` (`h` > 0) for the angular frequency `w` (rad/s), and where it is (offset
/// from the step start):
///   v(τ) = c + a cos wτ + b sin wτ + d τ,
/// the four coefficients from the four end conditions. It is exact for a sinusoid of
/// frequency w about a drifting mean, so unlike [`hermite_max`] its error does not grow with
/// the phase w h of a step over an oscillation: it comes from the swing's departure from that
/// form (damping, the change of w). The 2×2 system for (a, b) has determinant
/// w (2 − 2 cos wh − wh sin wh) ≈ w (wh)⁴/12: well conditioned from w h ≈ 1 up to just below
/// 2π, where a full period makes (a, b) undetermined. Outside (0, 2π), or for a non-finite
/// input, it returns the larger end value.
///
/// With a cos x + b sin x = R cos(x − δ), v' = −R w sin(wτ − δ) + d vanishes where
/// sin(wτ − δ) = d/(R w) = σ: maxima at wτ − δ = asin σ + 2πk, where
/// v = c + d τ + R √(1 − σ²), and minima at π − asin σ + 2πk, where v = c + d τ − R √(1 − σ²).
pub(crate) fn trig_hermite_abs_max(
    v0: f64,
    s0: f64,
    v1: f64,
    s1: f64,
    h: f64,
    w: f64,
) -> (f64, f64) {
    let mut best = if v1.abs() >= v0.abs() {
        (v1.abs(), h)
    } else {
        (v0.abs(), 0.0)
    };
    let phase = w * h;
    if !(h > 0.0 && phase > 0.0 && phase < 2.0 * std::f64::consts::PI) {
        return best;
    }
    let (sn, cs) = phase.sin_cos();
    // c = v0 − a, d = s0 − w b, and
    //   a (cos wh − 1) + b (sin wh − wh) = v1 − v0 − s0 h,
    //   −a w sin wh + b w (cos wh − 1) = s1 − s0.
    let (m11, m12) = (cs - 1.0, sn - phase);
    let (m21, m22) = (-w * sn, w * (cs - 1.0));
    let (r1, r2) = (v1 - v0 - s0 * h, s1 - s0);
    let det = m11 * m22 - m12 * m21;
    if !det.is_finite() || det.abs() <= 1e-300 {
        return best;
    }
    let a = (r1 * m22 - m12 * r2) / det;
    let b = (m11 * r2 - r1 * m21) / det;
    let c = v0 - a;
    let d = s0 - w * b;
    let r = a.hypot(b);
    let sigma = d / (r * w);
    if !(r > 0.0 && sigma.abs() <= 1.0) {
        return best;
    }
    let delta = b.atan2(a);
    let asin = sigma.asin();
    let top = r * (1.0 - sigma * sigma).sqrt();
    let tau = std::f64::consts::TAU;
    for (x0, offset) in [
        (delta + asin, top),
        (delta + std::f64::consts::PI - asin, -top),
    ] {
        // the stationary points x0 + 2πk inside (0, w h): w h < 2π leaves at most two
        let k_first = (-x0 / tau).ceil();
        for k in [k_first, k_first + 1.0] {
            let t = (x0 + k * tau) / w;
            if t > 0.0 && t < h {
                let vt = (c + d * t + offset).abs();
                if vt > best.0 {
                    best = (vt, t);
                }
            }
        }
    }
    best
}

/// ∫₀ʰ v dt of the cubic Hermite interpolant: h (v0 + v1)/2 + h² (s0 − s1)/12.
pub(crate) fn hermite_integral(v0: f64, s0: f64, v1: f64, s1: f64, h: f64) -> f64 {
    0.5 * h * (v0 + v1) + h * h * (s0 - s1) / 12.0
}

/// ∫₀ˣ v dt of the cubic Hermite interpolant of (v0, s0) at 0 and (v1, s1) at `h`, for x in
/// [0, h] (at x = h, [`hermite_integral`] up to rounding).
pub(crate) fn hermite_partial_integral(v0: f64, s0: f64, v1: f64, s1: f64, h: f64, x: f64) -> f64 {
    if h.is_nan() || h <= 0.0 {
        return 0.0;
    }
    let d = (v1 - v0) / h;
    let c2 = (3.0 * d - 2.0 * s0 - s1) / h;
    let c3 = (s0 + s1 - 2.0 * d) / (h * h);
    x * (v0 + x * (0.5 * s0 + x * (c2 / 3.0 + 0.25 * c3 * x)))
}

/// Maximum of `f` on [a, b] by Brent's `localmin` (golden section and parabolic steps),
/// started at `x0` in [a, b], to an abscissa tolerance `tol` (> 0). Returns (x, f(x)), the
/// best point evaluated (the end points are the caller's to compare).
pub(crate) fn brent_max(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    x0: f64,
    tol: f64,
) -> (f64, f64) {
    const CGOLD: f64 = 0.381_966_011_250_105_1; // (3 − √5)/2
    let (mut a, mut b) = if a <= b { (a, b) } else { (b, a) };
    let mut x = x0.clamp(a, b);
    // minimise g = −f
    let mut fx = -f(x);
    let (mut w, mut v) = (x, x);
    let (mut fw, mut fv) = (fx, fx);
    let mut d: f64 = 0.0;
    let mut e: f64 = 0.0;
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        let tol1 = tol + 1e-12 * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - m).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // parabola through x, w, v
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let e_old = e;
            if p.abs() < (0.5 * q * e_old).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = if x < m { tol1 } else { -tol1 };
                }
                golden = false;
            }
        }
        if golden {
            e = if x < m { b - x } else { a - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else if d > 0.0 {
            x + tol1
        } else {
            x - tol1
        };
        let fu = -f(u);
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w.to_bits() == x.to_bits() {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu <= fv || v.to_bits() == x.to_bits() || v.to_bits() == w.to_bits() {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, -fx)
}

/// The point in [a, b] where `inside` turns from true (at a) to false (at b), by bisection to
/// `tol`: the last time found inside. The caller has checked the two ends.
pub(crate) fn bisect(mut inside: impl FnMut(f64) -> bool, a: f64, b: f64, tol: f64) -> f64 {
    let (mut lo, mut hi) = (a, b);
    for _ in 0..200 {
        if (hi - lo).abs() <= tol {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if inside(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Fraction of a step by which the rates of located quantities are taken as forward
/// differences along the state derivative: v̇ ≈ [v(y + ε ẏ) − v(y)] / ε, ε = this × h.
/// Truncation ε v̈/2 and rounding 1e-16 v/ε both stay near 1e-8 of v̇ for a step of a tenth of
/// an oscillation period.
pub(crate) const RATE_STEP_FRACTION: f64 = 1e-6;

/// A running maximum of a quantity located inside the steps (see the module docs).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Peak {
    /// The largest value so far (−∞ before the first).
    pub max: f64,
    /// Where, s.
    pub t_max: f64,
}

impl Default for Peak {
    fn default() -> Self {
        Self {
            max: f64::NEG_INFINITY,
            t_max: f64::NAN,
        }
    }
}

impl Peak {
    /// Takes a single value (the first point).
    pub(crate) fn point(&mut self, t: f64, v: f64) {
        if v > self.max {
            self.max = v;
            self.t_max = t;
        }
    }

    /// Takes a step from (t0, v0, s0) to (t1, v1, s1); when its predicted maximum comes
    /// within [`SEARCH_MARGIN`] of the running maximum, searches it with `value(t)` (the
    /// quantity on the step's dense output) to the abscissa tolerance `tol`. Returns whether
    /// the maximum moved.
    pub(crate) fn step(
        &mut self,
        (t0, v0, s0): (f64, f64, f64),
        (t1, v1, s1): (f64, f64, f64),
        tol: f64,
        value: impl FnMut(f64) -> f64,
    ) -> bool {
        let before = self.max;
        self.point(t1, v1);
        let h = t1 - t0;
        let (pred, x) = hermite_max(v0, s0, v1, s1, h);
        let interior = x > 0.0 && x < h;
        if interior && pred >= self.max - SEARCH_MARGIN * self.max.abs() {
            let (tx, vx) = brent_max(value, t0, t1, t0 + x, tol);
            self.point(tx, vx);
        }
        self.max > before
    }
}

/// Samples a [`SampledPeak`] keeps: a local maximum and up to two samples on each side.
const PEAK_WINDOW: usize = 5;

/// A [`Peak`] of a quantity known only at samples (the integrator's steps, no rate): refined at
/// each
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
pub(crate) struct SampledPeak {
    /// The maximum so far.
    pub peak: Peak,
    /// The window of the latest samples: times, values, how many.
    t: [f64; PEAK_WINDOW],
    v: [f64; PEAK_WINDOW],
    n: usize,
}

impl Default for SampledPeak {
    fn default() -> Self {
        Self {
            peak: Peak::default(),
            t: [0.0; PEAK_WINDOW],
            v: [0.0; PEAK_WINDOW],
            n: 0,
        }
    }
}

impl SampledPeak {
    /// Takes the sample `v` at `t` (after the window's last).
    pub(crate) fn push(&mut self, t: f64, v: f64) {
        self.peak.point(t, v);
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
    fn refine(&mut self, c: usize) {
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
        self.peak.point(best.0, best.1);
    }

    /// Refines with the last sample that has a later neighbour, then forgets the samples (not
    /// the maximum): a discontinuity follows, or the integration has ended.
    pub(crate) fn break_window(&mut self) {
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
fn newton_max(ts: &[f64], vs: &[f64], x0: f64, a: f64, b: f64) -> Option<(f64, f64)> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_max_is_exact_for_a_cubic_with_an_interior_maximum() {
        // v = −(x − 0.3)² (x + 1) on [0, 1]: v' = −(x − 0.3)(3x + 1.7); max at 0.3 (v = 0)
        let v = |x: f64| -(x - 0.3) * (x - 0.3) * (x + 1.0);
        let s = |x: f64| -(x - 0.3) * (3.0 * x + 1.7);
        let (m, x) = hermite_max(v(0.0), s(0.0), v(1.0), s(1.0), 1.0);
        assert!((x - 0.3).abs() < 1e-12, "{x}");
        assert!(m.abs() < 1e-14, "{m}");
        // a monotone step: the larger end
        let (m, x) = hermite_max(0.0, 1.0, 1.0, 1.0, 1.0);
        assert_eq!((m, x), (1.0, 1.0));
    }

    #[test]
    fn trig_hermite_abs_max_is_exact_for_a_sinusoid_about_a_drifting_mean() {
        // v = 0.3 + 2 cos(3τ − 0.4) − 0.1 τ over steps up to w h = 6 (almost a period); its
        // largest |v| is a maximum (v ≈ 2.3) or, once a minimum (v ≈ −1.7) is the only
        // stationary point inside, that minimum
        let w = 3.0;
        let v = |t: f64| 0.3 + 2.0 * (w * t - 0.4).cos() - 0.1 * t;
        let s = |t: f64| -2.0 * w * (w * t - 0.4).sin() - 0.1;
        for &(t0, h) in &[
            (0.0, 0.4),
            (0.0, 1.0),
            (0.0, 1.5),
            (0.0, 2.0),
            (0.6, 1.0),
            (0.9, 0.6),
        ] {
            let (m, x) = trig_hermite_abs_max(v(t0), s(t0), v(t0 + h), s(t0 + h), h, w);
            // the true largest |v| on [t0, t0 + h], on a fine grid refined by Newton on v' = 0
            let grid = (0..=20_000).map(|i| t0 + h * i as f64 / 20_000.0);
            let (_, mut t) = grid
                .map(|t| (v(t).abs(), t))
                .fold((f64::MIN, 0.0), |b, p| if p.0 > b.0 { p } else { b });
            if t > t0 && t < t0 + h {
                for _ in 0..5 {
                    t -= s(t) / (-2.0 * w * w * (w * t - 0.4).cos());
                }
            }
            assert!(
                (m - v(t).abs()).abs() < 1e-13,
                "[{t0}, +{h}]: {m} vs {}",
                v(t)
            );
            assert!(
                (x - (t - t0)).abs() < 1e-9,
                "[{t0}, +{h}]: at {x} vs {}",
                t - t0
            );
        }
        // v falls from τ = 0.2 to 0.6 without a stationary point: the larger |end|
        let (m, x) = trig_hermite_abs_max(v(0.2), s(0.2), v(0.6), s(0.6), 0.4, w);
        assert_eq!((m, x), (v(0.2).abs(), 0.0));
        // outside (0, 2π) of phase: the larger |end|
        assert_eq!(
            trig_hermite_abs_max(1.0, 0.0, -2.0, 0.0, 3.0, 3.0),
            (2.0, 3.0)
        );
    }

    #[test]
    fn hermite_integral_is_exact_for_cubics() {
        let v = |x: f64| 2.0 - x + 3.0 * x * x - 0.5 * x * x * x;
        let s = |x: f64| -1.0 + 6.0 * x - 1.5 * x * x;
        let h: f64 = 0.7;
        let exact = 2.0 * h - h * h / 2.0 + h.powi(3) - 0.125 * h.powi(4);
        assert!((hermite_integral(v(0.0), s(0.0), v(h), s(h), h) - exact).abs() < 1e-14);
        let x: f64 = 0.3;
        let part = 2.0 * x - x * x / 2.0 + x.powi(3) - 0.125 * x.powi(4);
        let got = hermite_partial_integral(v(0.0), s(0.0), v(h), s(h), h, x);
        assert!((got - part).abs() < 1e-14, "{got} vs {part}");
    }

    #[test]
    fn brent_max_finds_the_peak_of_a_sine_to_tolerance() {
        let mut calls = 0;
        let (x, v) = brent_max(
            |t| {
                calls += 1;
                (3.0 * t).sin()
            },
            0.2,
            0.9,
            0.3,
            1e-9,
        );
        let x_true = std::f64::consts::FRAC_PI_2 / 3.0;
        assert!((x - x_true).abs() < 1e-7, "{x}");
        assert!((v - 1.0).abs() < 1e-14);
        assert!(calls < 30, "{calls} evaluations");
    }

    #[test]
    fn peak_of_a_fast_sine_is_found_between_coarse_steps() {
        // sin(ω t) sampled at steps of ω h = 1 (about six a period): the step ends miss the
        // crest by up to 1 − cos(½) = 12 %, the searched peak is exact
        let w = 8.7;
        let h = 1.0 / w;
        let mut p = Peak::default();
        let mut t = 0.05;
        p.point(t, (w * t).sin());
        while t < 2.0 {
            let t1 = t + h;
            p.step(
                (t, (w * t).sin(), w * (w * t).cos()),
                (t1, (w * t1).sin(), w * (w * t1).cos()),
                1e-9,
                |s| (w * s).sin(),
            );
            t = t1;
        }
        assert!((p.max - 1.0).abs() < 1e-12, "{}", p.max);
        let phase = (w * p.t_max - std::f64::consts::FRAC_PI_2) / std::f64::consts::TAU;
        assert!((phase - phase.round()).abs() < 1e-7, "{}", p.t_max);
    }

    #[test]
    fn bisect_finds_the_last_inside_time() {
        let t = bisect(|t| t < 0.3141, 0.0, 1.0, 1e-12);
        assert!((t - 0.3141).abs() < 1e-11);
    }

    #[test]
    fn peak_of_samples_is_exact_for_a_quartic_and_refined_at_the_window_end() {
        // v = 5 − (t − 1.23)² − 0.3 (t − 1.23)³ + 0.2 (t − 1.23)⁴: maximum 5 at t = 1.23, a
        // quartic the five-sample fit reproduces exactly whatever the (uneven) sample times
        let v = |t: f64| {
            let x = t - 1.23;
            5.0 - x * x - 0.3 * x * x * x + 0.2 * x * x * x * x
        };
        let times = [0.5, 0.81, 1.1, 1.3, 1.62, 1.9, 2.3];
        let mut p = SampledPeak::default();
        for &t in &times {
            p.push(t, v(t));
        }
        assert!((p.peak.max - 5.0).abs() < 1e-13, "{}", p.peak.max);
        assert!((p.peak.t_max - 1.23).abs() < 1e-7, "{}", p.peak.t_max);
        // the same maximum at the last sample but one of a window: refined when the window
        // breaks, from the four samples around it (a cubic: close, not exact)
        let mut p = SampledPeak::default();
        for &t in &times[..5] {
            p.push(t, v(t));
        }
        assert!(p.peak.max < 4.999, "not refined yet: {}", p.peak.max);
        p.break_window();
        assert!((p.peak.max - 5.0).abs() < 1e-3, "{}", p.peak.max);
        assert!(p.peak.max > v(1.3), "{}", p.peak.max);
    }
}
