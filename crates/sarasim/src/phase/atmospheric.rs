//! The integration driver shared by the entry (ENTRY) and stabilisation (STAB) phases: both
//! integrate the same planar rigid-body equations ([`crate::dynamics::planar`], the paper's eqs 13-15
//! and 18 corrected) between two altitudes and differ only in settings (pitch damping on or
//! off, the analytic envelope, the end altitude).
//!
//! Along the trajectory the recorder ([`ode::Observer`]) follows every accepted step: the
//! summary's maxima, crossing times and integrals are located inside the steps on the dense
//! output (`phase::extremum`; docs/models.md, "Statistics from the steps"), so they do not
//! depend on the history's interval, and a run without history (campaigns) gives the same
//! summary. The history rows, when wanted, are sampled on the grid t0 + k·dt inside the
//! steps (no allocation in the right-hand side; the history's capacity is reserved up front).
//! Recorded quantities:
//!
//! - **Energy-based oscillation amplitude** α_a. With the dynamic pressure and Mach frozen at
//!   their current values, the pitch motion relative to the velocity conserves
//!   E = ½ J α̇² + P(α), P(α) = −q S l ∫₀^α C_m(α', M) dα'. The amplitude is the turning point:
//!   the smallest α_a ≥ |α| (on the side α is on) with P(α_a) = E, or 180° when E exceeds the
//!   potential all the way to 180° (the platform tumbles). Unlike the last peak of |α| it is
//!   defined at every sample, does not lag by half a period, and for slowly varying q it is the
//!   adiabatic amplitude the envelope formulas describe. For the linear law (C_m = −C_mα sin α)
//!   P(α) = q S l C_mα (1 − cos α) and the turning point is in closed form,
//!   sin²(α_a/2) = sin²(α/2) + J α̇² / (4 q S l C_mα); for the other models P is integrated with
//!   the trapezoid rule on 0.5° steps and the crossing solved exactly for C_m linear within the
//!   step.
//! - **Stagnation heat flux** (Sutton & Graves 1971): q̇ = k √(ρ / r_n) V³, k = 1.7415e-4
//!   kg^½/m for Earth air, r_n the nose radius; the heat load ∫ q̇ dt by the corrected
//!   trapezoid rule over the steps (Gauss-Legendre panels of the dense output on long steps).
//! - **Load factors**: axial C_A q S / (m g0) and lateral G_l = C_N q S / (m g0) (eq 21).
//! - Optionally the **analytic amplitude envelope** ([`EnvelopeForm`], `docs/references.md` §4).
//!
//! Aerodynamic tables with the `error` Mach policy are checked at every step end; the first
//! step end outside the table ends the phase with [`SimError::Model`] at that time.
//!
//! Units: SI inside; the history's angle columns are in degrees, as their names say.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::aero::{Aerodynamics, MachOutOfRange, PitchDamping, StaticModel};
use crate::dynamics::planar::{N, PlanarModel};
use crate::dynamics::{FlightDynamics, Loads};
use crate::error::SimError;
use crate::gravity::G0_M_S2;
use crate::history::History;
use crate::ode::{self, Direction, Event, EventAction, Output, Termination};
use crate::phase::extremum::{Peak, bisect, brent_max, hermite_integral, hermite_partial_integral};
use crate::phase::{PhaseContext, PhaseName};
use crate::state::{FlightState, wrapped_deg};

/// Sutton-Graves constant for Earth air, kg^½/m (q̇ in W/m² with ρ in kg/m³, r_n in m, V in m/s).
pub const SUTTON_GRAVES_EARTH: f64 = 1.7415e-4;

/// Step of the pitch-potential quadrature used by the energy amplitude, rad (0.5°).
const POTENTIAL_STEP_RAD: f64 = PI / 360.0;

/// Half-width of the central differences for the aerodynamic slopes at α = 0, rad. The
/// relative error on a sine law is δ²/6 ≈ 2e-7; a table stays within its first cell.
const SLOPE_DELTA_RAD: f64 = 1e-3;

/// Whether the pitch-damping moment acts in a phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DampingMode {
    /// The aerodynamic model's C_mq + C_mα̇ (the `[aero]` section).
    #[default]
    Aero,
    /// No damping moment: the paper's ENTRY assumption for 100-50 km (§6: "it is possible to
    /// ignore the forces and moments caused by the platform rotation").
    Off,
}

/// Which analytic amplitude envelope the stabilisation phase writes next to the numerical one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EnvelopeForm {
    /// No envelope column.
    None,
    /// Tobak & Allen (1958), corrected eq 20 in ratio form, anchored at the energy amplitude
    /// α₁ at the phase start and evaluated along the computed trajectory in its WKB form
    /// α_env = α₁ √(ω₁/ω) exp(−½ ∫ c dt), ω² = |C_mα| q S l / J,
    /// c = q S C_Lα / (m V) − q S l² (C_mq + C_mα̇) / (J V). On a straight path in an
    /// exponential atmosphere with constant coefficients this is exactly
    /// α₁ (ρ₁/ρ)^¼ exp{−S(ρ − ρ₁)/(4 m β sinγ) [C_Lα − C_D − (m l²/J)(C_mq + C_mα̇)]}.
    #[default]
    TobakAllen,
    /// Allen's capture solution from the entry rate θ̇_E (the corrected eq 20, `docs/references.md`
    /// §4): α_env = (θ̇_E/V_E) [2π² J / (β² sin²γ_E |C_mα| ρ S l)]^¼
    /// exp{−S ρ/(4 m β sinγ_E) [C_Lα − C_D − (m l²/J)(C_mq + C_mα̇)]}, with the entry-interface
    /// speed V_E and path angle γ_E, evaluated at the local density.
    Allen,
    /// The paper's eq 20 as printed (parentheses repaired): the constant 4 instead of 2π²,
    /// the local speed V₀ and local path angle θ instead of the entry values, the normal-force
    /// slope dC_y/dα instead of the lift slope C_Lα. Reproduces the paper's STAB reading.
    Paper,
}

/// Inputs of the analytic envelope, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnvelopeParams {
    /// Which form.
    pub form: EnvelopeForm,
    /// Atmosphere parameter β = 1/H_s of eq 16 (the paper's γ), 1/m; [`EnvelopeForm::Allen`]
    /// and [`EnvelopeForm::Paper`] only.
    pub inverse_scale_height_1_m: f64,
    /// Pitch rate at the entry interface θ̇_E (the paper's ω_p), rad/s.
    pub entry_rate_rad_s: f64,
    /// Speed at the entry interface V_E, m/s ([`EnvelopeForm::Allen`]).
    pub entry_velocity_m_s: f64,
    /// sin of the path angle below the horizontal at the entry interface
    /// ([`EnvelopeForm::Allen`]).
    pub entry_sin_path: f64,
}

/// Settings of one run of the shared driver.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FlightSettings {
    /// The phase being run (for errors and messages).
    pub phase: PhaseName,
    /// The phase ends when the altitude falls through this value, m.
    pub end_altitude_m: f64,
    /// Pitch damping on or off.
    pub damping: DampingMode,
    /// History sampling interval, s; `None`: no history (the statistics do not depend on it).
    pub output_interval_s: Option<f64>,
    /// The phase stops (with a warning) after this long, s.
    pub max_duration_s: f64,
    /// Sutton-Graves constant, kg^½/m.
    pub sutton_graves_k: f64,
    /// The analytic envelope, if any.
    pub envelope: EnvelopeParams,
    /// Amplitude below which the oscillation counts as settled, rad.
    pub settling_threshold_rad: f64,
    /// Tolerance on the times of crossings (α through zero, the amplitude through 180° or
    /// the settling threshold), s: the integrator's event tolerance.
    pub crossing_tolerance_s: f64,
    /// Integration method instead of the mission's (`None`: the mission's).
    pub integrator_method: Option<crate::ode::Method>,
    /// Relative tolerance instead of the mission's (`None`: the mission's).
    pub rtol: Option<f64>,
    /// Absolute tolerance instead of the mission's (`None`: the mission's).
    pub atol: Option<f64>,
}

/// Scalar results of one run, SI (angles in rad, times from the phase start unless named
/// otherwise).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct FlightStats {
    pub duration_s: f64,
    pub amplitude_start_rad: f64,
    pub amplitude_end_rad: f64,
    pub envelope_end_rad: f64,
    pub aoa_end_rad: f64,
    pub mach_end: f64,
    pub velocity_end_m_s: f64,
    pub max_axial_g: f64,
    pub time_max_axial_g_s: f64,
    pub max_lateral_g: f64,
    pub time_max_lateral_g_s: f64,
    pub max_dynamic_pressure_pa: f64,
    pub time_max_dynamic_pressure_s: f64,
    pub altitude_max_dynamic_pressure_m: f64,
    pub amplitude_at_max_q_rad: f64,
    pub lateral_g_at_max_q: f64,
    pub max_heat_flux_w_m2: f64,
    pub heat_load_j_m2: f64,
    /// First time α crosses zero nose-forward (cos α > 0), NaN if never.
    pub time_first_aoa_zero_s: f64,
    /// Largest |α| between the first and the second nose-forward zero crossings (the first
    /// swing of the oscillation), NaN if α never crosses zero.
    pub first_swing_rad: f64,
    /// Right-hand-side evaluations of the integration.
    pub rhs_evaluations: usize,
    /// Last time the platform was tumbling (amplitude 180°): 0 if it never tumbled, NaN if
    /// it was still tumbling at the phase end (never captured).
    pub time_capture_s: f64,
    /// Time after which the amplitude stays below the threshold; NaN if it ends above.
    pub settling_time_s: f64,
}

/// What the driver hands back to the phase.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Flight {
    pub history: History,
    pub end: FlightState,
    pub stats: FlightStats,
    pub warnings: Vec<String>,
}

/// History columns written by both phases; the envelope column is appended when requested.
pub(crate) const COLUMNS: [&str; 16] = [
    "t_s",
    "altitude_m",
    "downrange_m",
    "velocity_m_s",
    "flight_path_deg",
    "pitch_deg",
    "aoa_deg",
    "aoa_amplitude_deg",
    "pitch_rate_rad_s",
    "mach",
    "dynamic_pressure_pa",
    "axial_g",
    "lateral_g",
    "heat_flux_w_m2",
    "heat_load_j_m2",
    "density_kg_m3",
];

/// Name of the envelope column.
pub(crate) const ENVELOPE_COLUMN: &str = "envelope_aoa_deg";

/// Sutton-Graves stagnation-point convective heat flux q̇ = k √(ρ / r_n) V³, W/m².
pub fn sutton_graves_heat_flux_w_m2(
    k: f64,
    density_kg_m3: f64,
    nose_radius_m: f64,
    speed_m_s: f64,
) -> f64 {
    k * (density_kg_m3 / nose_radius_m).sqrt() * speed_m_s.powi(3)
}

/// Aerodynamic slopes at α = 0 and Mach `mach`: in closed form for the linear law
/// (C_mα, C_Nα, C_Nα − C_A0(M), C_A0(M)), by central differences of ±1e-3 rad otherwise.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Slopes {
    /// dC_m/dα (negative when statically stable), 1/rad.
    pub moment: f64,
    /// dC_N/dα, 1/rad.
    pub normal: f64,
    /// dC_L/dα = C_Nα − C_A0, 1/rad.
    pub lift: f64,
    /// C_D at α = 0.
    pub drag: f64,
}

pub(crate) fn slopes(aero: &Aerodynamics, mach: f64) -> Slopes {
    if let StaticModel::Linear(l) = &aero.model {
        // the derivatives of C_A0 cos α, C_N α sin α, −C_mα sin α at 0 (the central
        // differences would give them times sin(δ)/δ = 1 − 1.7e-7, with six trigonometric calls
        // per output sample)
        let c_a0 = l.axial_zero_alpha(mach);
        return Slopes {
            moment: -l.moment_slope_per_rad(),
            normal: l.normal_slope_per_rad,
            lift: l.normal_slope_per_rad - c_a0,
            drag: c_a0,
        };
    }
    let d = SLOPE_DELTA_RAD;
    let p = aero.coefficients(d, mach);
    let m = aero.coefficients(-d, mach);
    let z = aero.coefficients(0.0, mach);
    Slopes {
        moment: (p.moment - m.moment) / (2.0 * d),
        normal: (p.normal - m.normal) / (2.0 * d),
        lift: (p.lift(d) - m.lift(-d)) / (2.0 * d),
        drag: z.drag(0.0),
    }
}

/// The energy-based amplitude (see the module docs) at angle of attack `alpha_rad`, rate
/// `alpha_rate_rad_s`, with q S l = `qsl` (N m; 0 without aerodynamics), Mach `mach`,
/// pitch inertia `inertia`. Returns a value in [|α|, π].
pub(crate) fn energy_amplitude_rad(
    aero: &Aerodynamics,
    alpha_rad: f64,
    alpha_rate_rad_s: f64,
    qsl: f64,
    mach: f64,
    inertia: f64,
) -> f64 {
    let a0 = alpha_rad.abs().min(PI);
    let kinetic = 0.5 * inertia * alpha_rate_rad_s * alpha_rate_rad_s;
    if qsl.is_nan() || qsl <= 0.0 {
        return if kinetic > 0.0 { PI } else { a0 };
    }
    if let StaticModel::Linear(linear) = &aero.model {
        let c_m_alpha = linear.moment_slope_per_rad();
        if c_m_alpha > 0.0 {
            return linear_turning_point_rad(a0, kinetic / (qsl * c_m_alpha));
        }
    }
    let side = if alpha_rad < 0.0 { -1.0 } else { 1.0 };
    quadrature_turning_point_rad(aero, a0, side, kinetic / qsl, mach)
}

/// The turning point for any static model: P/(q S l) by the trapezoid rule on 0.5° steps from
/// 0 to `a0` = |α|, then marched up on the side `side` (±1) until it reaches
/// `energy_ratio` = E_k/(q S l) plus P(a0)/(q S l), the crossing solved exactly for C_m linear
/// within the step; π if it never does.
fn quadrature_turning_point_rad(
    aero: &Aerodynamics,
    a0: f64,
    side: f64,
    energy_ratio: f64,
    mach: f64,
) -> f64 {
    // restoring coefficient along the side: positive potential slope −side·C_m(side·β)
    let slope = |b: f64| -side * aero.coefficients(side * b, mach).moment;
    // potential P(a0)/qsl by the trapezoid rule on n equal sub-steps
    let n = (a0 / POTENTIAL_STEP_RAD).ceil().max(1.0) as usize;
    let h0 = a0 / n as f64;
    let mut p = 0.0;
    let mut s_prev = slope(0.0);
    for k in 1..=n {
        let s = slope(h0 * k as f64);
        p += 0.5 * h0 * (s_prev + s);
        s_prev = s;
    }
    let energy = energy_ratio + p;
    // march up from a0 until the potential reaches the energy
    let mut b = a0;
    while b < PI {
        let h = POTENTIAL_STEP_RAD.min(PI - b);
        let s_next = slope(b + h);
        let rise = 0.5 * h * (s_prev + s_next);
        if p + rise >= energy {
            // rise(x) = s_prev x + (s_next − s_prev) x² / (2h) = energy − p on [0, h]
            let c = energy - p;
            let a = (s_next - s_prev) / (2.0 * h);
            let disc = s_prev * s_prev + 4.0 * a * c;
            let x = if disc >= 0.0 && s_prev + disc.sqrt() > 0.0 {
                2.0 * c / (s_prev + disc.sqrt())
            } else {
                h * c / rise
            };
            return (b + x.clamp(0.0, h)).min(PI);
        }
        p += rise;
        s_prev = s_next;
        b += h;
    }
    PI
}

/// The turning point of the sine pendulum of the linear law (C_m = −C_mα sin α, C_mα > 0),
/// whose potential is P(α) = q S l C_mα (1 − cos α) = 2 q S l C_mα sin²(α/2) in closed form:
/// sin²(α_a/2) = sin²(α/2) + E_k / (2 q S l C_mα), with `energy_ratio` = E_k / (q S l C_mα)
/// and `a0` = |α| in [0, π]; π when the right-hand side reaches 1 (the platform tumbles).
/// The half-angle form keeps full relative precision at small angles.
fn linear_turning_point_rad(a0: f64, energy_ratio: f64) -> f64 {
    let s = (0.5 * a0).sin();
    let s2 = s * s + 0.5 * energy_ratio;
    if s2 >= 1.0 || s2.is_nan() {
        PI
    } else {
        (2.0 * s2.sqrt().asin()).clamp(a0, PI)
    }
}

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
    lateral_g: f64,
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

/// Fraction of a step by which the rates are taken as forward differences along the state
/// derivative: v̇ ≈ [v(y + ε ẏ) − v(y)] / ε, ε = this × h. Truncation ε v̈/2 and rounding
/// 1e-16 v/ε both stay near 1e-8 of v̇ for a step of a tenth of an oscillation period.
const RATE_STEP_FRACTION: f64 = 1e-6;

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
struct Recorder<'a> {
    ev: Evaluator<'a>,
    t0: f64,
    history: History,
    row: [f64; COLUMNS.len() + 1],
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
    mach_error: Option<(f64, MachOutOfRange, [f64; N])>,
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

/// Evaluates [`Point`]s and [`Node`]s of the flight.
struct Evaluator<'a> {
    model: PlanarModel<'a>,
    settings: &'a FlightSettings,
    nose_radius_m: f64,
    with_envelope: bool,
}

impl Evaluator<'_> {
    /// The point at (t, y) and the state derivative there, to `level`: the amplitude, α̇ and
    /// the derivative (zeros otherwise) only at [`Level::Full`], the Tobak-Allen c not at
    /// [`Level::Search`].
    fn point(&self, t: f64, y: &[f64; N], level: Level) -> (Point, [f64; N]) {
        let full = level == Level::Full;
        let model = &self.model;
        let p = model.platform;
        let aero = model.aero;
        // the state derivative (for α̇, the amplitude and the rates) of full points only
        let mut dy = [0.0; N];
        let d = if full {
            model.air_data_and_derivatives(y, &Loads::default(), &mut dy)
        } else {
            model.air_data(y)
        };
        let aero_on = d.altitude_m <= aero.activation_altitude_m;
        let q = if aero_on { d.dynamic_pressure_pa } else { 0.0 };
        let s_ref = p.reference_area_m2;
        let l = p.reference_length_m;
        let j = p.pitch_inertia_kg_m2;
        let (alpha_rate, amplitude) = if full {
            let alpha_rate = model.angle_of_attack_rate_rad_s(y, &dy);
            let a = energy_amplitude_rad(aero, d.alpha_rad, alpha_rate, q * s_ref * l, d.mach, j);
            (alpha_rate, a)
        } else {
            (f64::NAN, f64::NAN)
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
            lateral_g: d.lateral_load_g,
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

impl Recorder<'_> {
    /// The analytic envelope at a point, with ∫ c dt up to it.
    fn envelope(&mut self, pt: &Point, damping_integral: f64) -> f64 {
        if !self.ev.with_envelope || !pt.aero_on || pt.airspeed <= 0.0 {
            return f64::NAN;
        }
        let p = self.ev.model.platform;
        let aero = self.ev.model.aero;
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
    fn begin(&mut self, t: f64, y: &[f64; N], h_scale: f64) {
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
        if self.ev.settings.output_interval_s.is_some() {
            self.row(t, y, &n.p, 0.0, 0.0);
        }
    }

    fn check_mach(&mut self, p: &Point, y: &[f64; N]) {
        if p.aero_on && self.mach_error.is_none() {
            if let Err(e) = self.ev.model.aero.check_mach(p.mach) {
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
            let p = self.ev.model.platform;
            let c_n = self
                .ev
                .model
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
        if let Some(dt) = self.ev.settings.output_interval_s {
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
        r[12] = pt.lateral_g;
        r[13] = pt.heat_flux;
        r[14] = heat_load;
        r[15] = pt.density;
        r[16] = envelope.to_degrees();
        let n = if self.ev.with_envelope {
            COLUMNS.len() + 1
        } else {
            COLUMNS.len()
        };
        self.history.push(&r[..n]);
    }

    fn finish(mut self, t_end: f64, y_end: &[f64; N]) -> (History, FlightStats) {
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
        if self.ev.settings.output_interval_s.is_some() && last_t != Some(end.t) {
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

impl ode::Observer<N> for Recorder<'_> {
    const STEPS: bool = true;

    /// Not called: the recorder samples its history grid itself, inside the steps.
    fn sample(&mut self, _t: f64, _y: &[f64; N]) {}

    fn step(&mut self, step: &ode::Step<'_, N>) {
        Recorder::step(self, step);
    }
}

/// Integrates the planar equations from `start` until the altitude falls through
/// `settings.end_altitude_m` (or `max_duration_s` passes), recording the history.
pub(crate) fn fly(
    ctx: &PhaseContext<'_>,
    settings: &FlightSettings,
    start: &FlightState,
) -> Result<Flight, SimError> {
    let phase = settings.phase;
    let model_error = |message: String| SimError::Model {
        phase,
        time_s: start.time_s,
        message,
        state: start.to_string(),
    };
    let Some(aero) = ctx.aero else {
        return Err(model_error(format!(
            "the {phase} phase needs the platform's aerodynamics: add an [aero] section"
        )));
    };
    if start.altitude_m <= settings.end_altitude_m {
        return Err(model_error(format!(
            "the start altitude {:.1} m is not above the end altitude {:.1} m",
            start.altitude_m, settings.end_altitude_m
        )));
    }
    let mut warnings = Vec::new();
    // one clone per run, so that the damping can be switched off without touching the spec
    let aero_used = match settings.damping {
        DampingMode::Aero => aero.clone(),
        DampingMode::Off => Aerodynamics {
            damping: PitchDamping::None,
            ..aero.clone()
        },
    };
    let model = PlanarModel {
        environment: ctx.environment,
        platform: ctx.platform,
        aero: &aero_used,
        ground_altitude_m: 0.0,
    };
    let nose_radius_m = ctx.platform.nose_radius_m;
    if nose_radius_m.is_nan() || nose_radius_m <= 0.0 {
        warnings.push(format!(
            "platform nose radius is {nose_radius_m} m: the heat flux is not computed"
        ));
    }
    let with_envelope = settings.envelope.form != EnvelopeForm::None;
    let mut columns: Vec<&str> = COLUMNS.to_vec();
    if with_envelope {
        columns.push(ENVELOPE_COLUMN);
    }
    // capacity: twice the time to fall at the start's sink rate, plus two minutes of slow
    // subsonic fall, bounded by the maximum duration
    let sink = (-start.velocity_m_s * start.flight_path_angle_rad.sin()).max(100.0);
    let expected_s = (2.0 * (start.altitude_m - settings.end_altitude_m) / sink + 120.0)
        .min(settings.max_duration_s);
    let rows = settings
        .output_interval_s
        .map_or(0, |dt| ((expected_s / dt) as usize).saturating_add(16));
    let mut recorder = Recorder {
        ev: Evaluator {
            model,
            settings,
            nose_radius_m,
            with_envelope,
        },
        t0: start.time_s,
        history: History::with_capacity(&columns, rows),
        row: [0.0; COLUMNS.len() + 1],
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
    };

    let end_altitude = settings.end_altitude_m;
    let altitude_event = move |_t: f64, y: &[f64; N]| model.altitude_m(y) - end_altitude;
    let events = [Event {
        name: "end_altitude",
        function: &altitude_event,
        direction: Direction::Falling,
        action: EventAction::Stop,
    }];
    let y0 = model.state_of(start);
    let t0 = start.time_s;
    let mut options = *ctx.integrator;
    if let Some(method) = settings.integrator_method {
        options.method = method;
    }
    if let Some(r) = settings.rtol {
        options.rtol = r;
    }
    if let Some(a) = settings.atol {
        options.atol = a;
    }
    // the rates at the start are taken over a millisecond (no step is known yet)
    recorder.begin(t0, &y0, 1e-3);
    let solution = ode::integrate_observed(
        |_t, y, dy| FlightDynamics::derivatives(&model, y, &Loads::default(), dy),
        t0,
        y0,
        t0 + settings.max_duration_s,
        &events,
        &options,
        Output::None,
        &mut recorder,
    )
    .map_err(|source| SimError::Integration { phase, source })?;
    if solution.termination == Termination::EndTime {
        warnings.push(format!(
            "the {phase} phase stopped after {} s at {:.1} m, above its end altitude {:.1} m",
            settings.max_duration_s,
            model.altitude_m(&solution.y),
            end_altitude
        ));
    }
    if let Some((t, e, y)) = recorder.mach_error {
        return Err(SimError::Model {
            phase,
            time_s: t,
            message: e.to_string(),
            state: model.flight_state(t, &y, start).to_string(),
        });
    }
    let end = model.flight_state(solution.t, &solution.y, start);
    let (history, mut stats) = recorder.finish(solution.t, &solution.y);
    stats.rhs_evaluations = solution.stats.rhs_evaluations;
    Ok(Flight {
        history,
        end,
        stats,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::Linear;

    fn linear() -> Aerodynamics {
        Aerodynamics {
            model: StaticModel::Linear(Linear {
                normal_slope_per_rad: 1.25,
                cp_behind_cg_m: 0.363,
                reference_length_m: 1.75,
                axial_vs_mach: vec![(0.0, 0.6)],
            }),
            damping: PitchDamping::None,
            activation_altitude_m: 100e3,
        }
    }

    #[test]
    fn energy_amplitude_is_the_turning_point_of_the_sine_pendulum() {
        // C_m = −C_mα sin α: P(α) = q S l C_mα (1 − cos α), so the turning point solves
        // 1 − cos α_a = 1 − cos α + J α̇² / (2 q S l C_mα).
        let aero = linear();
        let c_m_alpha = 1.25 * 0.363 / 1.75;
        let (qsl, j) = (5000.0, 225.0);
        for (alpha_deg, rate) in [
            (0.0, 0.3),
            (3.0, 0.0),
            (-20.0, 1.0),
            (45.0, -2.0),
            (120.0, 0.5),
            (-170.0, 0.1),
        ] {
            let alpha = f64::to_radians(alpha_deg);
            let a = energy_amplitude_rad(&aero, alpha, rate, qsl, 0.0, j);
            let cos_a = alpha.cos() - j * rate * rate / (2.0 * qsl * c_m_alpha);
            let expected = if cos_a <= -1.0 { PI } else { cos_a.acos() };
            assert!(
                (a - expected).abs() < 1e-12 * expected.max(1e-2),
                "α {alpha_deg}°, α̇ {rate}: {a} vs {expected}"
            );
            // the general quadrature (used by the table and Newtonian models) on the same law
            let side = if alpha < 0.0 { -1.0 } else { 1.0 };
            let energy_ratio = 0.5 * j * rate * rate / qsl;
            let a = quadrature_turning_point_rad(&aero, alpha.abs(), side, energy_ratio, 0.0);
            assert!(
                (a - expected).abs() < 1e-5 * expected.max(1e-2),
                "quadrature, α {alpha_deg}°, α̇ {rate}: {a} vs {expected}"
            );
        }
        // energy above the potential at 180°: tumbling
        let a = energy_amplitude_rad(&aero, 0.0, 10.0, qsl, 0.0, j);
        assert!((a - PI).abs() < 1e-15);
        // no air: any rate tumbles, no rate stays put
        assert!((energy_amplitude_rad(&aero, 0.5, 0.01, 0.0, 0.0, j) - PI).abs() < 1e-15);
        assert!((energy_amplitude_rad(&aero, 0.5, 0.0, 0.0, 0.0, j) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn small_amplitude_from_energy_matches_the_harmonic_oscillator() {
        // amplitude √(α² + α̇²/ω²), ω² = C_mα q S l / J, to second order in α
        let aero = linear();
        let c_m_alpha = 1.25 * 0.363 / 1.75;
        let (qsl, j): (f64, f64) = (2.0e4, 225.0);
        let w = (c_m_alpha * qsl / j).sqrt();
        let (alpha, rate) = (0.01, 0.02);
        let a = energy_amplitude_rad(&aero, alpha, rate, qsl, 0.0, j);
        let expected = (alpha * alpha + rate * rate / (w * w)).sqrt();
        assert!((a / expected - 1.0).abs() < 1e-4, "{a} vs {expected}");
    }

    #[test]
    fn sutton_graves_heat_flux_scales_as_sqrt_rho_over_rn_times_v_cubed() {
        // k = 1.7415e-4, ρ = 1e-4 kg/m³, r_n = 1 m, V = 7000 m/s:
        // 1.7415e-4 · 0.01 · 3.43e11 = 5.973345e5 W/m²
        let q = sutton_graves_heat_flux_w_m2(SUTTON_GRAVES_EARTH, 1e-4, 1.0, 7000.0);
        assert!((q - 5.973345e5).abs() < 1e-6 * q);
        let q2 = sutton_graves_heat_flux_w_m2(SUTTON_GRAVES_EARTH, 4e-4, 4.0, 14000.0);
        assert!((q2 / q - 8.0).abs() < 1e-12);
    }

    #[test]
    fn slopes_of_the_linear_law() {
        let s = slopes(&linear(), 0.0);
        let c_m_alpha = 1.25 * 0.363 / 1.75;
        assert!((s.moment + c_m_alpha).abs() < 1e-6);
        assert!((s.normal - 1.25).abs() < 1e-6);
        assert!((s.lift - (1.25 - 0.6)).abs() < 1e-6);
        assert!((s.drag - 0.6).abs() < 1e-12);
    }
}
