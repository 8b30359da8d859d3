//! The recorder of the entry/stabilisation driver: an [`ode::Observer`] that follows every
//! accepted step and locates the summary's maxima, crossings and integrals inside it, and
//! samples the history rows on their grid.

use std::f64::consts::{FRAC_PI_2, PI};

use super::amplitude::{energy_amplitude_rad, slopes};
use super::{
    COLUMNS, EnvelopeForm, FlightSettings, FlightStats, SPATIAL_COLUMNS,
    sutton_graves_heat_flux_w_m2,
};
use crate::aero::{Aerodynamics, MachOutOfRange};
use crate::dynamics::{FlightDynamics, Loads};
use crate::gravity::G0_M_S2;
use crate::history::{History, HistoryMode};
use crate::ode::{self};
use crate::phase::extremum::{
    Peak, RATE_STEP_FRACTION, bisect, brent_max, hermite_integral, hermite_partial_integral,
};
use crate::state::wrapped_deg;
use crate::vehicle::Platform;

/// Length of a history row: the planar columns, the envelope, the 3-D columns.
const ROW_LEN: usize = COLUMNS.len() + 1 + SPATIAL_COLUMNS.len();

/// Everything the statistics and the history need at one instant.
#[derive(Clone, Copy, Debug, Default)]
struct Point {
    t: f64,
    altitude_m: f64,
    alpha: f64,
    /// dα/dt (NaN when not evaluated, as the amplitude), rad/s.
    alpha_rate: f64,
    /// Energy amplitude (NaN when not evaluated: the rate points of [`Recorder::rates`]).
    amplitude: f64,
    /// Dynamic pressure while the aerodynamics acts (0 above the activation altitude), Pa.
    q: f64,
    dynamic_pressure_pa: f64,
    axial_g: f64,
    /// The lateral load whose maximum the summary reports: G_l in the pitch plane, the total
    /// lateral load in three dimensions.
    lateral_g: f64,
    /// The lateral load of the `lateral_g` column (G_l; its body x-z component in 3-D).
    lateral_plane_g: f64,
    /// Sideslip β, total angle of attack α_t, rad; the total lateral load.
    beta: f64,
    total_alpha: f64,
    total_lateral_g: f64,
    /// Coning rate, rad/s (NaN when not evaluated, as the amplitude).
    coning_rate: f64,
    heat_flux: f64,
    /// Tobak-Allen damping rate c (0 unless that envelope is on), 1/s.
    c: f64,
    mach: f64,
    density: f64,
    airspeed: f64,
    flight_path: f64,
    aero_on: bool,
}

/// Time rates of the smooth quantities of a [`Point`] (per second), for the in-step searches
/// and integrals of [`super::extremum`].
#[derive(Clone, Copy, Debug, Default)]
struct Rates {
    q: f64,
    axial_g: f64,
    lateral_g: f64,
    heat_flux: f64,
    c: f64,
}

/// A step end: the point and its rates.
#[derive(Clone, Copy, Debug, Default)]
struct Node {
    p: Point,
    r: Rates,
}

/// A quantity and its rate, read off a [`Point`] and its [`Rates`].
type Tracked = (fn(&Point) -> f64, fn(&Rates) -> f64);

/// The maxima the recorder locates inside the steps: (value, rate) of +G_l, −G_l, +axial g,
/// −axial g (the magnitudes are the larger of each pair), q, q̇.
const TRACKED: [Tracked; 6] = [
    (|p| p.lateral_g, |r| r.lateral_g),
    (|p| -p.lateral_g, |r| -r.lateral_g),
    (|p| p.axial_g, |r| r.axial_g),
    (|p| -p.axial_g, |r| -r.axial_g),
    (|p| p.q, |r| r.q),
    (|p| p.heat_flux, |r| r.heat_flux),
];
/// Index of the dynamic pressure in [`TRACKED`].
const Q_PEAK: usize = 4;
/// Index of the heat flux in [`TRACKED`].
const HEAT_PEAK: usize = 5;

/// Relative size of the corrected trapezoid's correction h (v̇₀ − v̇₁)/12 / v̄ above which a
/// step's integrals are taken by Gauss-Legendre on its dense output instead of the Hermite
/// cubic. For an exponential v = e^{λt} the correction is (hλ)²/12 and the cubic's error about
/// (hλ)⁴/720 = correction²/5: at most 2e-7 of the step's integral below this threshold
/// (typical of the oscillating phases, whose steps are short against the heating's time
/// scale); long steps in thin air exceed it.
const HERMITE_QUADRATURE_LIMIT: f64 = 1e-3;

/// Gauss-Legendre 3-point rule on [0, 1]: (node, weight); exact to degree 5.
const GAUSS_3: [(f64, f64); 3] = [
    (0.112_701_665_379_258_31, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

/// The panels of the Gauss-Legendre rule for a step (`None`: the Hermite cubic is accurate):
/// m panels of width h/m with h λ / m ≤ ½, λ ≈ √(12 × correction) the quantity's rate of
/// change per unit time, so each panel errs by ~ (½)⁶ / 2e6 ≈ 1e-8 of its integral.
fn quadrature_panels(n0: &Node, n1: &Node, h: f64) -> Option<usize> {
    let worst = [
        (
            n0.p.heat_flux,
            n0.r.heat_flux,
            n1.p.heat_flux,
            n1.r.heat_flux,
        ),
        (n0.p.c, n0.r.c, n1.p.c, n1.r.c),
    ]
    .iter()
    .map(|&(v0, s0, v1, s1)| {
        let mean = 0.5 * (v0 + v1).abs();
        let correction = h * (s0 - s1).abs() / 12.0;
        if mean > 0.0 && correction.is_finite() {
            correction / mean
        } else {
            0.0
        }
    })
    .fold(0.0, f64::max);
    (worst > HERMITE_QUADRATURE_LIMIT)
        .then(|| ((12.0 * worst).sqrt() / 0.5).ceil().max(1.0) as usize)
}

/// Abscissa tolerance of the searches for maxima, as a fraction of the step: a peak value is
/// then exact to ~ (ω h × this)² / 2, 5e-9 for steps of a sixth of a period (ω h = 1).
const SEARCH_TOLERANCE_FRACTION: f64 = 1e-4;

/// Accumulates the statistics step by step ([`ode::Observer::step`]: extrema, crossings and
/// integrals located inside the steps, independent of the output interval) and records one
/// history row per output instant ([`ode::Observer::sample`]) when a history is wanted.
pub(super) struct Recorder<'a, M, const N: usize> {
    ev: Evaluator<'a, M, N>,
    t0: f64,
    history: History,
    row: [f64; ROW_LEN],
    stats: FlightStats,
    /// The last step end (the start point before the first step).
    last: Node,
    /// Index of the next history grid time t0 + k·dt.
    next_k: u64,
    /// Signed load extrema: +G_l, −G_l, +axial, −axial; dynamic pressure; heat flux.
    peaks: [Peak; TRACKED.len()],
    /// The maximum of q before the current step.
    max_q_before: f64,
    /// Tobak-Allen anchor: (α₁, ω₁) at the start.
    anchor: Option<(f64, f64)>,
    /// ∫ c dt up to the last step end (Tobak-Allen form).
    damping_integral: f64,
    /// ∫ q̇ dt up to the last step end, J/m².
    heat_load: f64,
    /// Time the amplitude last fell below the settling threshold (NaN while above).
    settled_at: f64,
    ever_above: bool,
    /// The first swing is being measured (between the first two zero crossings).
    swing: bool,
    swing_peak: Peak,
    /// The first step end at which a table with the `error` Mach policy was left.
    pub(super) mach_error: Option<(f64, MachOutOfRange, [f64; N])>,
}

/// How much of a [`Point`] to evaluate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Level {
    /// Everything: the state derivative, α̇, the energy amplitude (step ends, rows).
    Full,
    /// The smooth quantities and the integrands (rates, quadrature nodes).
    Rates,
    /// The loads, q, q̇ and α only (the in-step searches; c is 0).
    Search,
}

/// Evaluates [`Point`]s and [`Node`]s of the flight of a model of `N` state components.
struct Evaluator<'a, M, const N: usize> {
    model: M,
    platform: &'a Platform,
    aero: &'a Aerodynamics,
    settings: &'a FlightSettings,
    nose_radius_m: f64,
    with_envelope: bool,
}

impl<M: FlightDynamics<N>, const N: usize> Evaluator<'_, M, N> {
    /// The point at (t, y) and the state derivative there, to `level`: the amplitude, α̇ and
    /// the derivative (zeros otherwise) only at [`Level::Full`], the Tobak-Allen c not at
    /// [`Level::Search`].
    fn point(&self, t: f64, y: &[f64; N], level: Level) -> (Point, [f64; N]) {
        let full = level == Level::Full;
        let model = &self.model;
        let p = self.platform;
        let aero = self.aero;
        // the state derivative (for α̇, the amplitude and the rates) of full points only
        let mut dy = [0.0; N];
        let (d, rates) = if full {
            let (d, alpha_rate, o) = model.air_data_and_oscillation(y, &Loads::default(), &mut dy);
            (d, Some((alpha_rate, o)))
        } else {
            (model.air_data(y), None)
        };
        let aero_on = d.altitude_m <= aero.activation_altitude_m;
        let q = if aero_on { d.dynamic_pressure_pa } else { 0.0 };
        let s_ref = p.reference_area_m2;
        let l = p.reference_length_m;
        let j = p.pitch_inertia_kg_m2;
        let (alpha_rate, amplitude, coning_rate) = if let Some((alpha_rate, o)) = rates {
            let a = energy_amplitude_rad(aero, o.angle_rad, o.rate_rad_s, q * s_ref * l, d.mach, j);
            (alpha_rate, a, o.coning_rate_rad_s)
        } else {
            (f64::NAN, f64::NAN, f64::NAN)
        };
        let v = d.airspeed_m_s;
        let heat_flux = if self.nose_radius_m > 0.0 {
            sutton_graves_heat_flux_w_m2(
                self.settings.sutton_graves_k,
                d.density_kg_m3,
                self.nose_radius_m,
                v,
            )
        } else {
            f64::NAN
        };
        let c = if level != Level::Search
            && self.with_envelope
            && self.settings.envelope.form == EnvelopeForm::TobakAllen
            && aero_on
            && v > 0.0
        {
            let sl = slopes(aero, d.mach);
            let damping = aero.damping.value(0.0, d.mach);
            q * s_ref / (p.mass_kg * v) * sl.lift - q * s_ref * l * l * damping / (j * v)
        } else {
            0.0
        };
        let point = Point {
            t,
            altitude_m: d.altitude_m,
            alpha: d.alpha_rad,
            alpha_rate,
            amplitude,
            q,
            dynamic_pressure_pa: d.dynamic_pressure_pa,
            axial_g: d.axial_load_g,
            lateral_g: if M::SPATIAL {
                d.total_lateral_load_g
            } else {
                d.lateral_load_g
            },
            lateral_plane_g: d.lateral_load_g,
            beta: d.beta_rad,
            total_alpha: d.total_alpha_rad,
            total_lateral_g: d.total_lateral_load_g,
            coning_rate,
            heat_flux,
            c,
            mach: d.mach,
            density: d.density_kg_m3,
            airspeed: v,
            flight_path: d.flight_path_rad,
            aero_on,
        };
        (point, dy)
    }

    /// The step-end node at (t, y): the point and its rates over a time scale `h` (the step).
    fn node(&self, t: f64, y: &[f64; N], h: f64) -> Node {
        let (p, dy) = self.point(t, y, Level::Full);
        Node {
            p,
            r: self.rates(&p, y, &dy, h),
        }
    }

    /// Forward differences along ẏ (see [`RATE_STEP_FRACTION`]).
    fn rates(&self, p: &Point, y: &[f64; N], dy: &[f64; N], h: f64) -> Rates {
        let eps = RATE_STEP_FRACTION * h.abs().max(1e-9);
        let mut ye = *y;
        for (a, b) in ye.iter_mut().zip(dy) {
            *a += eps * b;
        }
        let (pe, _) = self.point(p.t + eps, &ye, Level::Rates);
        let rate = |a: f64, b: f64| (b - a) / eps;
        Rates {
            q: rate(p.q, pe.q),
            axial_g: rate(p.axial_g, pe.axial_g),
            lateral_g: rate(p.lateral_g, pe.lateral_g),
            heat_flux: rate(p.heat_flux, pe.heat_flux),
            c: rate(p.c, pe.c),
        }
    }
}

impl<'a, M: FlightDynamics<N>, const N: usize> Recorder<'a, M, N> {
    /// A recorder of `model`'s flight (the platform `platform` with aerodynamics `aero`)
    /// with `settings` from time `t0` into `history` (its columns and capacity set), the heat
    /// flux at the nose radius `nose_radius_m`, the envelope column when `with_envelope`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new(
        model: M,
        platform: &'a Platform,
        aero: &'a Aerodynamics,
        settings: &'a FlightSettings,
        nose_radius_m: f64,
        with_envelope: bool,
        t0: f64,
        history: History,
    ) -> Self {
        Self {
            ev: Evaluator {
                model,
                platform,
                aero,
                settings,
                nose_radius_m,
                with_envelope,
            },
            t0,
            history,
            row: [0.0; ROW_LEN],
            stats: FlightStats::default(),
            last: Node::default(),
            next_k: 1,
            peaks: [Peak::default(); TRACKED.len()],
            max_q_before: f64::NEG_INFINITY,
            anchor: None,
            damping_integral: 0.0,
            heat_load: 0.0,
            settled_at: f64::NAN,
            ever_above: false,
            swing: false,
            swing_peak: Peak::default(),
            mach_error: None,
        }
    }
}

impl<M: FlightDynamics<N>, const N: usize> Recorder<'_, M, N> {
    /// The analytic envelope at a point, with ∫ c dt up to it.
    fn envelope(&mut self, pt: &Point, damping_integral: f64) -> f64 {
        if !self.ev.with_envelope || !pt.aero_on || pt.airspeed <= 0.0 {
            return f64::NAN;
        }
        let p = self.ev.platform;
        let aero = self.ev.aero;
        let s_ref = p.reference_area_m2;
        let l = p.reference_length_m;
        let j = p.pitch_inertia_kg_m2;
        let m = p.mass_kg;
        let sl = slopes(aero, pt.mach);
        let damping = aero.damping.value(0.0, pt.mach);
        let c_m_alpha = -sl.moment;
        let rho = pt.density;
        let env = &self.ev.settings.envelope;
        match env.form {
            EnvelopeForm::None => f64::NAN,
            EnvelopeForm::TobakAllen => {
                let omega = (c_m_alpha * pt.q * s_ref * l / j).sqrt();
                let (a1, w1) = *self.anchor.get_or_insert((pt.amplitude, omega));
                a1 * (w1 / omega).sqrt() * (-0.5 * damping_integral).exp()
            }
            EnvelopeForm::Allen => {
                let beta = env.inverse_scale_height_1_m;
                let sg = env.entry_sin_path;
                let xi = sl.lift - sl.drag - m * l * l / j * damping;
                env.entry_rate_rad_s / env.entry_velocity_m_s
                    * (2.0 * PI * PI * j / (beta * beta * sg * sg * c_m_alpha * rho * s_ref * l))
                        .powf(0.25)
                    * (-(s_ref * rho) / (4.0 * m * beta * sg) * xi).exp()
            }
            EnvelopeForm::Paper => {
                let beta = env.inverse_scale_height_1_m;
                let sg = (-pt.flight_path).sin();
                let xi = sl.normal - sl.drag - m * l * l / j * damping;
                env.entry_rate_rad_s / pt.airspeed
                    * (4.0 * j / (beta * beta * sg * sg * c_m_alpha * rho * s_ref * l)).powf(0.25)
                    * (-(s_ref * rho) / (4.0 * m * beta * sg) * xi).exp()
            }
        }
    }

    /// Starts the statistics at the phase's first point.
    pub(super) fn begin(&mut self, t: f64, y: &[f64; N], h_scale: f64) {
        let n = self.ev.node(t, y, h_scale);
        self.check_mach(&n.p, y);
        let st = &mut self.stats;
        st.amplitude_start_rad = n.p.amplitude;
        st.time_first_aoa_zero_s = f64::NAN;
        st.first_swing_rad = f64::NAN;
        self.ever_above = n.p.amplitude >= self.ev.settings.settling_threshold_rad;
        self.settled_at = if self.ever_above { f64::NAN } else { t };
        st.time_capture_s = if n.p.amplitude < PI { 0.0 } else { f64::NAN };
        for (peak, (value, _)) in self.peaks.iter_mut().zip(TRACKED) {
            peak.point(t, value(&n.p));
        }
        // fixes the Tobak-Allen anchor at the start
        let _ = self.envelope(&n.p, 0.0);
        self.last = n;
        if self.ev.settings.history.records() {
            self.row(t, y, &n.p, 0.0, 0.0);
        }
    }

    fn check_mach(&mut self, p: &Point, y: &[f64; N]) {
        if p.aero_on && self.mach_error.is_none() {
            if let Err(e) = self.ev.aero.check_mach(p.mach) {
                self.mach_error = Some((p.t, e, *y));
            }
        }
    }

    /// One accepted step (see the module docs): the new node, the integrals, the in-step
    /// extrema and crossings.
    fn step(&mut self, s: &ode::Step<'_, N>) {
        let (t0, t1) = (s.t_old, s.t_new);
        let h = t1 - t0;
        if h.is_nan() || h <= 0.0 {
            return;
        }
        let n1 = self.ev.node(t1, s.y_new, h);
        self.check_mach(&n1.p, s.y_new);
        let n0 = self.last;
        let (p0, p1, r0, r1) = (n0.p, n1.p, n0.r, n1.r);
        let tol = SEARCH_TOLERANCE_FRACTION * h;
        let panels = quadrature_panels(&n0, &n1, h);
        let (heat_step, damping_step) = if panels.is_none() {
            (
                hermite_integral(p0.heat_flux, r0.heat_flux, p1.heat_flux, r1.heat_flux, h),
                hermite_integral(p0.c, r0.c, p1.c, r1.c, h),
            )
        } else {
            self.integrals_to(s, &n0, &n1, h, h, panels)
        };
        let (heat_before, damping_before) = (self.heat_load, self.damping_integral);
        self.heat_load += heat_step;
        self.damping_integral += damping_step;

        // extrema, searched on the dense output when they may beat the running maximum
        let ev = &self.ev;
        let at = |t: f64| ev.point(t, &s.at(t), Level::Search).0;
        let mut peaks = self.peaks;
        for (peak, (value, rate)) in peaks.iter_mut().zip(TRACKED) {
            if value(&p1).is_finite() {
                peak.step(
                    (t0, value(&p0), rate(&r0)),
                    (t1, value(&p1), rate(&r1)),
                    tol,
                    |t| value(&at(t)),
                );
            }
        }
        self.peaks = peaks;
        // the state at the maximum of q: its altitude, amplitude and the lateral load there
        let max_q = self.peaks[Q_PEAK];
        let q_moved = max_q.max > self.max_q_before;
        self.max_q_before = max_q.max;
        if q_moved {
            let tq = max_q.t_max;
            let yq = if tq.to_bits() == t1.to_bits() {
                *s.y_new
            } else {
                s.at(tq)
            };
            let pq = if tq.to_bits() == t1.to_bits() {
                p1
            } else {
                self.ev.point(tq, &yq, Level::Full).0
            };
            let st = &mut self.stats;
            st.time_max_dynamic_pressure_s = tq - self.t0;
            st.altitude_max_dynamic_pressure_m = pq.altitude_m;
            st.amplitude_at_max_q_rad = pq.amplitude;
            let side = if pq.alpha < 0.0 { -1.0 } else { 1.0 };
            let p = self.ev.platform;
            let c_n = self
                .ev
                .aero
                .coefficients(side * pq.amplitude, pq.mach)
                .normal;
            st.lateral_g_at_max_q =
                (c_n * pq.q * p.reference_area_m2 / (p.mass_kg * G0_M_S2)).abs();
        }

        // nose-forward zero crossings of α (|α| < π/2 ⇔ cos α > 0 for α in (−π, π]) and the
        // first swing between the first two
        let crossed = p0.alpha.abs() < FRAC_PI_2
            && p1.alpha.abs() < FRAC_PI_2
            && (p0.alpha <= 0.0) != (p1.alpha <= 0.0);
        let alpha_at = |t: f64| ev.point(t, &s.at(t), Level::Search).0.alpha;
        let root_tol = self.ev.settings.crossing_tolerance_s;
        let zero = if crossed {
            ode::brent(alpha_at, t0, t1, p0.alpha, p1.alpha, root_tol)
        } else {
            f64::NAN
        };
        // |α| over the swing (continuous through ±180°), rate sign(α) α̇
        let swing_at = |t: f64| alpha_at(t).abs();
        let abs_rate = |p: &Point| p.alpha.signum() * p.alpha_rate;
        if self.swing {
            if crossed {
                // the swing ends inside this step
                let (tx, vx) = brent_max(swing_at, t0, zero, 0.5 * (t0 + zero), tol);
                self.swing_peak.point(tx, vx);
                self.swing = false;
            } else {
                self.swing_peak.step(
                    (t0, p0.alpha.abs(), abs_rate(&p0)),
                    (t1, p1.alpha.abs(), abs_rate(&p1)),
                    tol,
                    swing_at,
                );
            }
            self.stats.first_swing_rad = self.swing_peak.max;
        } else if crossed && self.stats.time_first_aoa_zero_s.is_nan() {
            self.stats.time_first_aoa_zero_s = zero - self.t0;
            self.swing = true;
            let mut peak = Peak::default();
            peak.point(zero, 0.0);
            peak.point(t1, p1.alpha.abs());
            let (tx, vx) = brent_max(swing_at, zero, t1, 0.5 * (zero + t1), tol);
            peak.point(tx, vx);
            self.swing_peak = peak;
            self.stats.first_swing_rad = peak.max;
        }

        // capture: the last time the amplitude was 180° (the platform tumbling)
        let amp_at = |t: f64| ev.point(t, &s.at(t), Level::Full).0.amplitude;
        if p0.amplitude >= PI && p1.amplitude < PI {
            self.stats.time_capture_s = bisect(|t| amp_at(t) >= PI, t0, t1, root_tol) - self.t0;
        } else if p1.amplitude >= PI {
            // tumbling (again) at the step end: not captured unless it falls below 180° later
            self.stats.time_capture_s = f64::NAN;
        }
        // settling: the last downward crossing of the threshold by the amplitude
        let thr = self.ev.settings.settling_threshold_rad;
        if p1.amplitude >= thr {
            self.ever_above = true;
            self.settled_at = f64::NAN;
        } else if p0.amplitude >= thr {
            let above = |t: f64| amp_at(t) - thr;
            self.settled_at = ode::brent(
                above,
                t0,
                t1,
                p0.amplitude - thr,
                p1.amplitude - thr,
                root_tol,
            );
        }

        let st = &mut self.stats;
        st.amplitude_end_rad = p1.amplitude;
        st.aoa_end_rad = p1.alpha;
        st.mach_end = p1.mach;
        st.velocity_end_m_s = self.ev.model.kinematics(s.y_new).speed_m_s;

        // the history rows of the grid times in (t0, t1]: the integrals of the step's cubic up
        // to each row, or on a long (Gauss-Legendre) step the trapezoid rule from row to row
        // (error (Δt/τ)²/12 for rows Δt apart and a time scale τ), anchored at the step start
        if self.ev.settings.history == HistoryMode::EveryStep {
            let (heat, damping) = (self.heat_load, self.damping_integral);
            self.row(t1, s.y_new, &p1, heat, damping);
        }
        if let Some(dt) = self.ev.settings.history.interval_s() {
            let mut chain = (t0, p0.heat_flux, p0.c, heat_before, damping_before);
            loop {
                let tk = self.t0 + self.next_k as f64 * dt;
                if tk > t1 {
                    break;
                }
                self.next_k += 1;
                if tk <= t0 {
                    continue;
                }
                let (yk, pk, heat, damping) = if tk.to_bits() == t1.to_bits() {
                    (*s.y_new, p1, self.heat_load, self.damping_integral)
                } else {
                    let yk = s.at(tk);
                    let (pk, _) = self.ev.point(tk, &yk, Level::Full);
                    let (heat, damping) = if panels.is_some() {
                        let (ta, fa, ca, qa, da) = chain;
                        let w = 0.5 * (tk - ta);
                        (qa + w * (fa + pk.heat_flux), da + w * (ca + pk.c))
                    } else {
                        let (hx, dx) = self.integrals_to(s, &n0, &n1, h, tk - t0, None);
                        (heat_before + hx, damping_before + dx)
                    };
                    chain = (tk, pk.heat_flux, pk.c, heat, damping);
                    (yk, pk, heat, damping)
                };
                self.row(tk, &yk, &pk, heat, damping);
            }
        }
        self.last = n1;
    }

    /// ∫ q̇ dt and ∫ c dt over [t0, t0 + x] of the step: the Hermite cubic's, or with
    /// `panels` = Some(m) the 3-point Gauss-Legendre rule on m panels of the dense output.
    fn integrals_to(
        &self,
        s: &ode::Step<'_, N>,
        n0: &Node,
        n1: &Node,
        h: f64,
        x: f64,
        panels: Option<usize>,
    ) -> (f64, f64) {
        let (p0, p1, r0, r1) = (n0.p, n1.p, n0.r, n1.r);
        match panels {
            None => (
                hermite_partial_integral(
                    p0.heat_flux,
                    r0.heat_flux,
                    p1.heat_flux,
                    r1.heat_flux,
                    h,
                    x,
                ),
                hermite_partial_integral(p0.c, r0.c, p1.c, r1.c, h, x),
            ),
            Some(m) => {
                let w = x / m as f64;
                let (mut heat, mut damping) = (0.0, 0.0);
                for k in 0..m {
                    let a = p0.t + k as f64 * w;
                    for (node, weight) in GAUSS_3 {
                        let t = a + node * w;
                        let (p, _) = self.ev.point(t, &s.at(t), Level::Rates);
                        heat += weight * w * p.heat_flux;
                        damping += weight * w * p.c;
                    }
                }
                (heat, damping)
            }
        }
    }

    /// One history row at `t` (state `y`, point `pt`) with the integrals up to it.
    fn row(&mut self, t: f64, y: &[f64; N], pt: &Point, heat_load: f64, damping_integral: f64) {
        let pt = *pt;
        let envelope = self.envelope(&pt, damping_integral);
        let r = &mut self.row;
        r[0] = t;
        let k = self.ev.model.kinematics(y);
        r[1] = k.altitude_m;
        r[2] = k.downrange_m;
        r[3] = k.speed_m_s;
        // the inertial path angle: the air-relative one when there is no wind there
        let gamma = if FlightDynamics::wind_m_s(&self.ev.model, y)[0] == 0.0 {
            pt.flight_path
        } else {
            k.flight_path_rad
        };
        r[4] = wrapped_deg(gamma);
        r[5] = wrapped_deg(k.pitch_rad);
        r[6] = wrapped_deg(pt.alpha);
        r[7] = pt.amplitude.to_degrees();
        r[8] = k.pitch_rate_rad_s;
        r[9] = pt.mach;
        r[10] = pt.dynamic_pressure_pa;
        r[11] = pt.axial_g;
        r[12] = pt.lateral_plane_g;
        r[13] = pt.heat_flux;
        r[14] = heat_load;
        r[15] = pt.density;
        r[16] = envelope.to_degrees();
        let mut n = if self.ev.with_envelope {
            COLUMNS.len() + 1
        } else {
            COLUMNS.len()
        };
        if M::SPATIAL {
            // the 3-D columns, in the order of SPATIAL_COLUMNS
            let spatial = [
                k.crossrange_m,
                wrapped_deg(pt.beta),
                pt.total_alpha.to_degrees(),
                k.roll_rate_rad_s,
                k.yaw_rate_rad_s,
                pt.coning_rate,
                pt.total_lateral_g,
            ];
            r[n..n + SPATIAL_COLUMNS.len()].copy_from_slice(&spatial);
            n += SPATIAL_COLUMNS.len();
        }
        self.history.push(&r[..n]);
    }

    pub(super) fn finish(mut self, t_end: f64, y_end: &[f64; N]) -> (History, FlightStats) {
        let end = self.last.p;
        // the end row, unless the grid put one there
        let t_col = self.history.column_index("t_s");
        let last_t = self
            .history
            .len()
            .checked_sub(1)
            .and_then(|i| self.history.row(i))
            .zip(t_col)
            .map(|(r, j)| r[j]);
        if self.ev.settings.history.records() && last_t != Some(end.t) {
            let (heat, damping) = (self.heat_load, self.damping_integral);
            self.row(end.t, y_end, &end, heat, damping);
        }
        let envelope_end = self.envelope(&end, self.damping_integral);
        let st = &mut self.stats;
        st.duration_s = t_end - self.t0;
        st.heat_load_j_m2 = self.heat_load;
        st.envelope_end_rad = envelope_end;
        // magnitudes: the larger of the maxima of +G and −G
        let larger = |a: Peak, b: Peak| if a.max >= b.max { a } else { b };
        let lateral = larger(self.peaks[0], self.peaks[1]);
        let axial = larger(self.peaks[2], self.peaks[3]);
        st.max_lateral_g = lateral.max;
        st.time_max_lateral_g_s = lateral.t_max - self.t0;
        st.max_axial_g = axial.max;
        st.time_max_axial_g_s = axial.t_max - self.t0;
        st.max_dynamic_pressure_pa = self.peaks[Q_PEAK].max;
        st.max_heat_flux_w_m2 = if self.ev.nose_radius_m.is_nan() || self.ev.nose_radius_m <= 0.0 {
            f64::NAN
        } else {
            self.peaks[HEAT_PEAK].max
        };
        st.settling_time_s = if st.amplitude_end_rad >= self.ev.settings.settling_threshold_rad {
            f64::NAN
        } else if !self.ever_above {
            0.0
        } else {
            self.settled_at - self.t0
        };
        (self.history, self.stats)
    }
}

impl<M: FlightDynamics<N>, const N: usize> ode::Observer<N> for Recorder<'_, M, N> {
    const STEPS: bool = true;

    /// Not called: the recorder samples its history grid itself, inside the steps.
    fn sample(&mut self, _t: f64, _y: &[f64; N]) {}

    fn step(&mut self, step: &ode::Step<'_, N>) {
        Recorder::step(self, step);
    }
}
