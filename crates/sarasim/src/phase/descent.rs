//! The descent under drag and main parachutes to splashdown (the paper's TRAJDIN, §8, Fig 10).
//!
//! Model. The platform is the planar rigid body of the atmospheric phases
//! ([`crate::phase::planar`], state `[x, h, u, w, θ, ω]`, the paper's eqs 13-15 and 18 with the
//! typos corrected) with its own aerodynamics (drag included), plus the parachutes, plus a
//! crossrange point-mass drift `[y, v]` (state components 6 and 7).
//!
//! Riser model (massless canopy, quasi-static riser): the canopy of parachute i trails the
//! attachment point r_i of its riser on the platform, r_i = −d_i b̂ + e_i n̂ (d_i behind the CG
//! along the axis, e_i along the body normal). Its force acts at r_i along the air-relative
//! velocity of the attachment point,
//!   v_a,i = v_cg + ω × r_i − w(h),   ê_i = v_a,i / |v_a,i|,
//!   F_i = −T_i ê_i,   T_i = ½ ρ |v_a,i|² (C_D S)_i(t),   M_i = r_i × F_i,
//! so the platform's pitch under the canopy, its pendulum motion and its damping (ω × r tilts
//! the relative wind at the attachment) come out of the dynamics.
//!
//! Added mass (optional, Ludtke/Heinrich form): the canopy air m_a = k ρ V_c (C_D S/(C_D S)₀)^{3/2}
//! moves with the attachment point along ê; the riser then carries
//! T_i = D_i + ṁ_a,i |v_a,i| + m_a,i (ê_i · a_att,i), and with the rigid-body acceleration of the
//! attachment point written in terms of all tensions this is the linear system
//! T_i + m_a,i Σ_j [ê_i·ê_j/m + c_i c_j/J] T_j = D_i + ṁ_a,i V_a,i + m_a,i A_i,
//! c_i = (r_i × ê_i)_y, A_i = ê_i·F_ext/m + c_i M_ext/J − ω² ê_i·r_i (F_ext, M_ext the platform's
//! aerodynamic loads and weight). Tensions are clamped at 0 (a riser cannot push).
//!
//! Crossrange (documented approximation): a point mass driven by the same drag law,
//! (m + Σ m_a) dv/dt = −(D_platform + Σ D_i) (v − w_y)/V_a, V_a the in-plane airspeed; the
//! crossrange slip is not fed back into the in-plane loads (it is small once v follows w_y).
//!
//! Inflation ([`crate::parachute`]): instant, or Knacke's (C_D S)₀ (t/t_f)^j with
//! t_f = n D₀/V_s at line stretch; an optional reefed stage holds (C_D S)_r until the cutter
//! time and then inflates to (C_D S)₀ with the filling time at the cutter speed.
//!
//! Triggers: each parachute deploys at the first of its conditions (altitude falls to, time
//! after the phase start, another parachute's deploy/open/release plus a delay, airspeed falls
//! to, dynamic pressure falls to) and is released the same way. Every trigger, the end of each
//! inflation stage, the reefing cut and the ground are integrator events with `Stop`: the
//! configuration changes between integrations, never inside a step.
//!
//! Quasi-steady model ([`SettledModel::QuasiSteady`], default): once the system has settled
//! under fully open canopies (velocities within κ V of the slow manifold, |ω| V/g and
//! |α − α_eq| below κ), the first-order slow manifold is integrated instead of the stiff
//! rigid body: V = V_t (1 + ε), V_t = √(2 m g/(ρ A)), ε = (m + m_a)/m · V_t² (d ln V_t/dh)/(2g),
//! the relative wind turned from the vertical by the wind-shear acceleration, θ = γ_a + α_eq
//! (α_eq from the moment balance by Newton's method). Any trigger, or an expansion parameter
//! above 1e-2, hands back to the full model; under a power-law wind the parameter has no bound
//! at the surface (the shear α u/z), so the model stops at the height where it reaches 1e-2,
//! found before it starts, and the full model flies the surface layer. docs/models.md
//! (Descent) has the derivations.
//!
//! Units SI, angles in radians; history columns and summary keys carry their units.

use crate::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
use crate::atmosphere::Atmosphere;
use crate::error::SimError;
use crate::gravity::{EarthShape, G0_M_S2, Gravity};
use crate::history::{History, Summary};
use crate::mission::MissionSpec;
use crate::ode::{self, Direction, Event, EventAction, Output, Termination, sign};
use crate::parachute::{self, AddedMass, Inflation, PflanzInput, Reefing, growth_fraction};
use crate::phase::planar::{self, AirLoads, Diagnostics, Loads, PlanarModel, idx};
use crate::phase::{PhaseName, PhaseResult, SolverStats, extremum};
use crate::state::{FlightState, wrap_angle, wrapped_deg};
use std::cell::Cell;

/// Most parachutes a descent can carry (fixed-size arrays keep the right-hand side free of
/// heap allocation).
pub const MAX_PARACHUTES: usize = 8;

/// Length of the descent state: the planar six plus crossrange position and velocity.
pub const STATE_LEN: usize = planar::N + 2;

/// Index of the crossrange position, m.
pub const CROSS: usize = planar::N;
/// Index of the crossrange velocity, m/s.
pub const CROSS_V: usize = planar::N + 1;

/// Whether the platform's own aerodynamics acts during the descent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PlatformAero {
    /// The mission's aerodynamics (drag, normal force, moment, damping).
    #[default]
    On,
    /// None: the parachutes alone.
    Off,
}

/// How the descent is integrated once the system has settled under fully open canopies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SettledModel {
    /// The first-order slow manifold (quasi-steady terminal descent with the wind-shear lag)
    /// while its expansion parameters stay below 1e-2; the full model otherwise. Same physics
    /// to O(1e-4) or better, far fewer steps (the settled rigid system is stiff for an explicit
    /// integrator).
    #[default]
    QuasiSteady,
    /// The rigid-body model all the way down.
    Full,
}

/// History sampling.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum HistoryMode {
    /// A row after every accepted step and at every event.
    #[default]
    EveryStep,
    /// A row every given interval (s) from each segment start, and at every event.
    Interval(f64),
    /// No history, summary only.
    None,
}

/// Events of a parachute another trigger can follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChuteEvent {
    /// Deployment (line stretch, start of inflation).
    Deploy,
    /// End of inflation.
    FullOpen,
    /// Release.
    Release,
}

/// "After an event of another parachute, plus a delay".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AfterEvent {
    /// Index of the other parachute.
    pub parachute: usize,
    /// Which of its events.
    pub event: ChuteEvent,
    /// Delay after it, s.
    pub delay_s: f64,
}

/// A deployment or release trigger: fires at the first of its conditions that holds
/// ("whichever first"). All `None` means never.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Trigger {
    /// When the altitude falls to this, m.
    pub altitude_m: Option<f64>,
    /// At this time after the phase start, s.
    pub time_s: Option<f64>,
    /// After another parachute's event.
    pub after: Option<AfterEvent>,
    /// When the airspeed falls to this, m/s.
    pub speed_m_s: Option<f64>,
    /// When the dynamic pressure falls to this, Pa.
    pub dynamic_pressure_pa: Option<f64>,
}

impl Trigger {
    /// A trigger that never fires.
    pub fn never() -> Self {
        Self::default()
    }

    /// True when no condition is set.
    pub fn is_never(&self) -> bool {
        self.altitude_m.is_none()
            && self.time_s.is_none()
            && self.after.is_none()
            && self.speed_m_s.is_none()
            && self.dynamic_pressure_pa.is_none()
    }
}

/// Where the riser is attached on the platform.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Attachment {
    /// Distance behind the CG along the axis, m; `None`: at the base
    /// (platform length − CG distance from the nose).
    pub behind_cg_m: Option<f64>,
    /// Offset along the body normal n̂ (the nose axis turned +90°), m.
    pub lateral_m: f64,
}

/// One parachute of the descent, SI.
#[derive(Clone, Debug, PartialEq)]
pub struct ParachuteSpec {
    /// Name (summary keys, history columns).
    pub name: String,
    /// Steady drag area (C_D S)₀, m².
    pub drag_area_m2: f64,
    /// Nominal diameter D₀, m (filling time, default canopy radius).
    pub nominal_diameter_m: f64,
    /// Inflation model.
    pub inflation: Inflation,
    /// Opening-force coefficient C_x for the Pflanz estimate in the summary.
    pub opening_force_coefficient: f64,
    /// Reefed first stage, if any.
    pub reefing: Option<Reefing>,
    /// Added mass of the canopy air.
    pub added_mass: AddedMass,
    /// Riser attachment.
    pub attachment: Attachment,
    /// Deployment trigger.
    pub deploy: Trigger,
    /// Release trigger.
    pub release: Trigger,
}

/// Parameters of the descent phase, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct DescentParams {
    /// Start state when the phase runs first.
    pub initial: Option<FlightState>,
    /// The parachutes (at most [`MAX_PARACHUTES`]).
    pub parachutes: Vec<ParachuteSpec>,
    /// Ground (sea) altitude where the phase ends, m.
    pub ground_altitude_m: f64,
    /// Platform aerodynamics on or off.
    pub platform_aero: PlatformAero,
    /// |α| below which the platform counts as settled, rad.
    pub settling_aoa_rad: f64,
    /// Longest descent before the run fails, s.
    pub max_duration_s: f64,
    /// Relative tolerance override.
    pub rtol: Option<f64>,
    /// Absolute tolerance override.
    pub atol: Option<f64>,
    /// Largest step, s.
    pub max_step_s: Option<f64>,
    /// History sampling.
    pub history: HistoryMode,
    /// Model once settled.
    pub settled_model: SettledModel,
    /// Integration method instead of the mission's shared one, except while a canopy inflates
    /// (steps capped at t_f/20: DOPRI5 there). `[integrator] method = "auto"` gives DOP853
    /// ([`crate::scenario::platform::IntegratorConfig::descent_method`]); `None` uses the
    /// shared method throughout.
    pub integrator_method: Option<ode::Method>,
}

impl Default for DescentParams {
    fn default() -> Self {
        Self {
            initial: None,
            parachutes: Vec::new(),
            ground_altitude_m: 0.0,
            platform_aero: PlatformAero::On,
            settling_aoa_rad: 2f64.to_radians(),
            max_duration_s: 3600.0,
            rtol: None,
            atol: None,
            max_step_s: None,
            history: HistoryMode::EveryStep,
            settled_model: SettledModel::QuasiSteady,
            integrator_method: None,
        }
    }
}

/// The inflation schedule of an attached parachute, everything the right-hand side needs.
#[derive(Clone, Copy, Debug, Default)]
struct Active {
    /// Attachment along b̂ (negative behind the CG) and n̂, m.
    r_axial_m: f64,
    r_normal_m: f64,
    /// Full drag area (C_D S)₀ and first-stage drag area (reefed or full), m².
    area0_m2: f64,
    area1_m2: f64,
    /// Line stretch time, first-stage filling time, exponent.
    t_deploy: f64,
    fill1_s: f64,
    exponent: f64,
    /// Reefing cut time (∞ without reefing) and second-stage filling time.
    t_cut: f64,
    fill2_s: f64,
    /// k V_c of the added mass (× ρ gives kg), 0 without.
    added_volume_m3: f64,
    /// This segment integrates an inflation stage up to its end: the stage's law
    /// (t/t_f)^j is continued past t_f instead of clamped, so the right-hand side is smooth
    /// up to and across the segment's end. The end point then has the stage's left limit
    /// (with added mass the riser load jumps there, the ṁ_a V term falling to 0), and the
    /// step that overshoots the end before the event stops it sees no kink.
    inflating: bool,
}

impl Active {
    /// Drag area (m²) and its rate (m²/s) at time t.
    /// The riser attachment's offset from the CG in the plane, (r_x, r_z) m, for the pitch
    /// (cos θ, sin θ) = (`ct`, `st`), and the air velocity there (v_x, v_z) m/s with its
    /// square, for the platform velocity (`u`, `w`), pitch rate `om` and the wind.
    #[inline]
    fn riser_air(
        &self,
        ct: f64,
        st: f64,
        u: f64,
        w: f64,
        om: f64,
        wind: [f64; 2],
    ) -> (f64, f64, f64, f64, f64) {
        let rx = self.r_axial_m * ct - self.r_normal_m * st;
        let rz = self.r_axial_m * st + self.r_normal_m * ct;
        let vax = u - om * rz - wind[0];
        let vaz = w + om * rx;
        (rx, rz, vax, vaz, vax * vax + vaz * vaz)
    }

    #[inline]
    fn area(&self, t: f64) -> (f64, f64) {
        if t < self.t_cut {
            let (f, r) = self.stage(t - self.t_deploy, self.fill1_s);
            (self.area1_m2 * f, self.area1_m2 * r)
        } else {
            let da = self.area0_m2 - self.area1_m2;
            let (f, r) = self.stage(t - self.t_cut, self.fill2_s);
            (self.area1_m2 + da * f, da * r)
        }
    }

    /// Growth fraction and its rate (1/s) `since` s into a stage of filling time `fill`:
    /// [`growth_fraction`] and [`parachute::growth_rate_1_s`], continued past the stage end
    /// when [`Self::inflating`].
    #[inline]
    fn stage(&self, since: f64, fill: f64) -> (f64, f64) {
        if fill <= 0.0 {
            // instant inflation: what growth_fraction and growth_rate_1_s return
            return (1.0, 0.0);
        }
        if self.inflating && since >= fill {
            let tau = since / fill;
            let j = self.exponent;
            (tau.powf(j), j * tau.powf(j - 1.0) / fill)
        } else {
            (
                growth_fraction(since, fill, self.exponent),
                parachute::growth_rate_1_s(since, fill, self.exponent),
            )
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Status {
    Stowed,
    Attached,
    Released,
}

/// Per-run bookkeeping of one parachute.
#[derive(Clone, Copy, Debug)]
struct ChuteRun {
    status: Status,
    active: Active,
    /// Absolute time at which an "after" condition of the deploy / release trigger holds.
    deploy_after_at: Option<f64>,
    release_after_at: Option<f64>,
    /// End of the last inflation stage (NaN until known) and whether it was passed.
    t_full_open: f64,
    full_open_done: bool,
    /// Reefing cut processed.
    cut_done: bool,
    t_release: f64,
    deploy_speed_m_s: f64,
    deploy_altitude_m: f64,
    deploy_density_kg_m3: f64,
}

/// Samples a [`Peak`] keeps: a local maximum and up to two samples on each side.
const PEAK_WINDOW: usize = 5;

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
struct Peak {
    t: [f64; PEAK_WINDOW],
    v: [f64; PEAK_WINDOW],
    n: usize,
    max: f64,
    t_max: f64,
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
    fn push(&mut self, t: f64, v: f64) {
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
        if best.1 > self.max {
            self.max = best.1;
            self.t_max = best.0;
        }
    }

    /// Refines with the last sample that has a later neighbour, then forgets the samples (not
    /// the maximum): a discontinuity follows, or the integration has ended.
    fn break_window(&mut self) {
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

/// The attached parachutes during one integration segment (fixed size, copied into the RHS).
#[derive(Clone, Copy, Debug, Default)]
struct Segment {
    n: usize,
    index: [usize; MAX_PARACHUTES],
    chutes: [Active; MAX_PARACHUTES],
    added_mass: bool,
}

/// The intermediate results of one right-hand-side evaluation that a sample at the same
/// state can reuse.
#[derive(Clone, Copy, Debug, Default)]
struct RhsParts {
    pitch_sin_cos: (f64, f64),
    wind: [f64; 2],
    air: AirLoads,
}

/// A value computed at one (t, y), for reuse by a later call at the same point (bit-equal).
#[derive(Clone, Copy, Debug)]
struct At<T: Copy> {
    t: f64,
    y: [f64; STATE_LEN],
    value: T,
}

impl<T: Copy> At<T> {
    /// The value if it was computed at exactly (t, y).
    #[inline]
    fn get(cell: &std::cell::Cell<Option<Self>>, t: f64, y: &[f64; STATE_LEN]) -> Option<T> {
        cell.get()
            .filter(|a| a.t.to_bits() == t.to_bits() && same_state(&a.y, y))
            .map(|a| a.value)
    }
}

/// Moves the entries of `items` whose `active` flag is set to the front, in their order, and
/// returns their number.
fn keep_active<T>(items: &mut [T], active: &[bool]) -> usize {
    let mut k = 0;
    for (i, &on) in active.iter().enumerate().take(items.len()) {
        if on {
            items[k..=i].rotate_right(1);
            k += 1;
        }
    }
    k
}

/// Bit-equal states.
#[inline]
fn same_state(a: &[f64; STATE_LEN], b: &[f64; STATE_LEN]) -> bool {
    a.iter().zip(b).all(|(p, q)| p.to_bits() == q.to_bits())
}

/// Loads and air data at one state.
#[derive(Clone, Copy, Debug, Default)]
struct Eval {
    d: Diagnostics,
    density: f64,
    loads: Loads,
    tension: [f64; MAX_PARACHUTES],
    drag_area_m2: f64,
    crossrange_accel: f64,
    load_g: f64,
    /// Total non-gravitational force on the platform (aerodynamics + risers), N.
    force_x_n: f64,
    force_z_n: f64,
    /// Platform aerodynamic force plus the canopies' drag vectors (no added-mass terms): the
    /// force of the system's shape, N.
    shape_force_x_n: f64,
    shape_force_z_n: f64,
    /// Canopy drag sum and added-mass sum, N and kg.
    canopy_drag_n: f64,
    added_mass_kg: f64,
}

/// The descent model: the planar platform plus the parachutes of a segment.
struct Model<'a> {
    planar: PlanarModel<'a>,
    aero_on: bool,
    mass_kg: f64,
    inertia_kg_m2: f64,
    /// 1/m and 1/J_p (the right-hand side multiplies).
    inv_mass_1_kg: f64,
    inv_inertia_1_kg_m2: f64,
}

impl Model<'_> {
    /// Loads, air data and the platform's full diagnostics (angles included) at one state:
    /// for outputs and summaries.
    fn evaluate(&self, t: f64, y: &[f64; STATE_LEN], seg: &Segment) -> Eval {
        let mut y6 = [0.0; planar::N];
        y6.copy_from_slice(&y[..planar::N]);
        let sc = y[idx::THETA].sin_cos();
        let d = self.planar.diagnostics_sc(&y6, sc);
        let wind = self.planar.wind_m_s(y[idx::H]);
        let mut e = self.loads::<true>(t, y, seg, sc, &AirLoads::from(&d), wind);
        e.d = d;
        e
    }

    /// Loads and air data at one state from the platform's air loads `air`, with
    /// (sin θ, cos θ) = `pitch_sin_cos` and the wind `wind` at the state's altitude. `Eval::d` is left at its default. With `FULL` false
    /// (the right-hand side) only `loads` and `crossrange_accel` are filled: the output-only
    /// fields (load factor, tensions, shape force, drag area) are skipped.
    #[inline(always)]
    fn loads<const FULL: bool>(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        pitch_sin_cos: (f64, f64),
        air: &AirLoads,
        wind: [f64; 2],
    ) -> Eval {
        let h = y[idx::H];
        let env = self.planar.environment;
        let density = if self.aero_on && air.density_kg_m3 > 0.0 {
            air.density_kg_m3
        } else if seg.n > 0 {
            env.atmosphere.density_kg_m3(h)
        } else {
            0.0
        };
        let (st, ct) = pitch_sin_cos;
        let (u, w, om) = (y[idx::U], y[idx::W], y[idx::OMEGA]);
        let m = self.mass_kg;
        let jp = self.inertia_kg_m2;
        // Platform aerodynamic force in the local frame.
        let fxa = -air.axial_force_n * ct - air.normal_force_n * st;
        let fza = -air.axial_force_n * st + air.normal_force_n * ct;

        let mut e = Eval {
            density,
            ..Eval::default()
        };
        let n = seg.n;
        if !seg.added_mass {
            // Without added mass each riser carries its canopy's drag D = ½ ρ V_a² (C_D S)
            // along −ê = −v_a/V_a: the force −½ ρ (C_D S) V_a v_a needs no division.
            let (mut fx, mut fz, mut mom) = (0.0, 0.0, 0.0);
            let mut drag_sum = 0.0;
            for k in 0..n {
                let c = &seg.chutes[k];
                let (rx, rz, vax, vaz, va2) = c.riser_air(ct, st, u, w, om, wind);
                let (area, _) = c.area(t);
                if FULL {
                    e.drag_area_m2 += area;
                }
                if va2 <= 1e-18 {
                    continue;
                }
                let half_rho_area = 0.5 * density * area;
                let f = half_rho_area * va2.sqrt();
                let drag = half_rho_area * va2;
                drag_sum += drag;
                if FULL {
                    e.tension[k] = drag;
                }
                fx -= f * vax;
                fz -= f * vaz;
                mom -= f * (rx * vaz - rz * vax);
            }
            e.loads = Loads {
                force_x_n: fx,
                force_z_n: fz,
                moment_n_m: mom,
            };
            e.crossrange_accel = self.crossrange_accel(y, air, fxa, fza, wind, drag_sum, 0.0);
            if FULL {
                self.fill_outputs(&mut e, fxa, fza, fxa + fx, fza + fz, drag_sum, 0.0);
            }
            return e;
        }
        let mut ex = [0.0; MAX_PARACHUTES];
        let mut ez = [0.0; MAX_PARACHUTES];
        let mut cc = [0.0; MAX_PARACHUTES];
        let mut rhs_b = [0.0; MAX_PARACHUTES];
        let mut ma = [0.0; MAX_PARACHUTES];
        let mut drag_sum = 0.0;
        let mut ma_sum = 0.0;
        let (mut sfx, mut sfz) = (fxa, fza);
        for k in 0..n {
            let c = &seg.chutes[k];
            let (rx, rz, vax, vaz, va2) = c.riser_air(ct, st, u, w, om, wind);
            let (area, area_rate) = c.area(t);
            if FULL {
                e.drag_area_m2 += area;
            }
            if va2 <= 1e-18 {
                continue;
            }
            let va = va2.sqrt();
            ex[k] = vax / va;
            ez[k] = vaz / va;
            cc[k] = rx * ez[k] - rz * ex[k];
            let drag = 0.5 * density * va2 * area;
            drag_sum += drag;
            if FULL {
                sfx -= drag * ex[k];
                sfz -= drag * ez[k];
            }
            rhs_b[k] = drag;
            if c.added_volume_m3 > 0.0 && c.area0_m2 > 0.0 {
                let f = area / c.area0_m2;
                let full = c.added_volume_m3 * density;
                ma[k] = full * f * f.sqrt();
                let ma_rate = full * 1.5 * f.sqrt() * area_rate / c.area0_m2;
                ma_sum += ma[k];
                let a_ext = (ex[k] * fxa + ez[k] * (fza - m * env.gravity.accel_m_s2(h))) / m
                    + cc[k] * air.moment_n_m / jp
                    - om * om * (ex[k] * rx + ez[k] * rz);
                rhs_b[k] += ma_rate * va + ma[k] * a_ext;
            }
        }
        let mut tension = rhs_b;
        if n == 1 && ma_sum > 0.0 {
            // One riser: (1 + m_a K₁₁) T = b, the elimination below for n = 1 (same
            // operations) without the 8×8 matrix.
            let k11 = (ex[0] * ex[0] + ez[0] * ez[0]) / m + cc[0] * cc[0] / jp;
            let piv = ma[0] * k11 + 1.0;
            tension[0] = if piv.abs() < 1e-300 {
                0.0
            } else {
                tension[0] / piv
            };
        } else if seg.added_mass && ma_sum > 0.0 {
            // (I + diag(m_a) K) T = b, K_ij = ê_i·ê_j/m + c_i c_j/J; Gaussian elimination with
            // partial pivoting on the n×n stack matrix.
            let mut a = [[0.0; MAX_PARACHUTES]; MAX_PARACHUTES];
            for i in 0..n {
                for j in 0..n {
                    let kij = (ex[i] * ex[j] + ez[i] * ez[j]) / m + cc[i] * cc[j] / jp;
                    a[i][j] = ma[i] * kij + if i == j { 1.0 } else { 0.0 };
                }
            }
            solve_in_place(&mut a, &mut tension, n);
        }
        let (mut fx, mut fz, mut mom) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let t_k = tension[k].max(0.0);
            if FULL {
                e.tension[k] = t_k;
            }
            fx -= t_k * ex[k];
            fz -= t_k * ez[k];
            mom -= t_k * cc[k];
        }
        e.loads = Loads {
            force_x_n: fx,
            force_z_n: fz,
            moment_n_m: mom,
        };
        e.crossrange_accel = self.crossrange_accel(y, air, fxa, fza, wind, drag_sum, ma_sum);
        if FULL {
            self.fill_outputs(&mut e, fxa, fza, sfx, sfz, drag_sum, ma_sum);
        }
        e
    }

    /// The crossrange acceleration −(D_platform + Σ D_i)(v − w_y)/(V_a (m + Σ m_a)), with
    /// the platform drag −F_aero · v̂_a (no trigonometry needed).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn crossrange_accel(
        &self,
        y: &[f64; STATE_LEN],
        air: &AirLoads,
        fxa: f64,
        fza: f64,
        wind: [f64; 2],
        drag_sum: f64,
        ma_sum: f64,
    ) -> f64 {
        let va = air.airspeed_m_s;
        if va <= 1e-9 {
            return 0.0;
        }
        let inv_va = 1.0 / va;
        let platform_drag = -(fxa * (y[idx::U] - wind[0]) + fza * y[idx::W]) * inv_va;
        let inv_mass = if ma_sum == 0.0 {
            self.inv_mass_1_kg
        } else {
            1.0 / (self.mass_kg + ma_sum)
        };
        -(platform_drag + drag_sum) * (y[CROSS_V] - wind[1]) * inv_va * inv_mass
    }

    /// The output-only fields of [`Eval`]: load factor, total and shape forces, sums.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn fill_outputs(
        &self,
        e: &mut Eval,
        fxa: f64,
        fza: f64,
        shape_x: f64,
        shape_z: f64,
        drag_sum: f64,
        ma_sum: f64,
    ) {
        let (tx, tz) = (fxa + e.loads.force_x_n, fza + e.loads.force_z_n);
        e.load_g = (tx * tx + tz * tz).sqrt() / (self.mass_kg * G0_M_S2);
        e.force_x_n = tx;
        e.force_z_n = tz;
        e.shape_force_x_n = shape_x;
        e.shape_force_z_n = shape_z;
        e.canopy_drag_n = drag_sum;
        e.added_mass_kg = ma_sum;
    }

    /// dy/dt at (t, y); returns the platform's air loads it used (for [`Self::sample_eval`]).
    fn derivatives(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        dy: &mut [f64; STATE_LEN],
    ) -> RhsParts {
        let mut y6 = [0.0; planar::N];
        y6.copy_from_slice(&y[..planar::N]);
        let sc = y[idx::THETA].sin_cos();
        let wind = self.planar.wind_m_s(y[idx::H]);
        let air = self.planar.air_loads_in(&y6, sc, wind);
        let e = self.loads::<false>(t, y, seg, sc, &air, wind);
        self.rates(y, sc, &air, e.loads, dy);
        dy[CROSS] = y[CROSS_V];
        dy[CROSS_V] = e.crossrange_accel;
        RhsParts {
            pitch_sin_cos: sc,
            wind,
            air,
        }
    }

    /// The planar rates of [`PlanarModel::derivatives_from_loads`] (the module's equations)
    /// with 1/m, 1/J_p and one 1/r: multiplications instead of its five divisions (equal to
    /// rounding).
    #[inline(always)]
    fn rates(
        &self,
        y: &[f64; STATE_LEN],
        pitch_sin_cos: (f64, f64),
        air: &AirLoads,
        loads: Loads,
        dy: &mut [f64; STATE_LEN],
    ) {
        let env = self.planar.environment;
        let (st, ct) = pitch_sin_cos;
        let fx = -air.axial_force_n * ct - air.normal_force_n * st + loads.force_x_n;
        let fz = -air.axial_force_n * st + air.normal_force_n * ct + loads.force_z_n;
        let h = y[idx::H];
        let (u, w) = (y[idx::U], y[idx::W]);
        let (x_rate, curv, g) = match env.shape {
            EarthShape::Spherical => {
                let re = env.earth_radius_m;
                let inv_r = 1.0 / (re + h);
                let g = match env.gravity {
                    Gravity::InverseSquare { g0_m_s2, radius_m }
                        if radius_m.to_bits() == re.to_bits() =>
                    {
                        let q = re * inv_r;
                        g0_m_s2 * q * q
                    }
                    gravity => gravity.accel_m_s2(h),
                };
                (u * re * inv_r, inv_r, g)
            }
            EarthShape::Flat => (u, 0.0, env.gravity.accel_m_s2(h)),
        };
        dy[idx::X] = x_rate;
        dy[idx::H] = w;
        dy[idx::U] = fx * self.inv_mass_1_kg - u * w * curv;
        dy[idx::W] = fz * self.inv_mass_1_kg - g + u * u * curv;
        dy[idx::THETA] = y[idx::OMEGA] + u * curv;
        dy[idx::OMEGA] = (air.moment_n_m + loads.moment_n_m) * self.inv_inertia_1_kg_m2;
    }

    /// What [`Recorder::sample`] reads of [`Self::evaluate`] (loads, tensions, load factor,
    /// drag area, airspeed; the angle of attack from `alpha_rad` when given), from the parts
    /// of a right-hand-side evaluation at the same (t, y): the same numbers bit for bit
    /// (`air_loads_in` gives the loads of the diagnostics exactly), without the sin_cos, the
    /// air data, the aerodynamics and the atan2 a second time.
    fn sample_eval(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        parts: &RhsParts,
        alpha_rad: Option<f64>,
    ) -> Eval {
        let mut e = self.loads::<true>(t, y, seg, parts.pitch_sin_cos, &parts.air, parts.wind);
        e.d.airspeed_m_s = parts.air.airspeed_m_s;
        e.d.alpha_rad = alpha_rad.unwrap_or(f64::NAN);
        e
    }

    /// [`Self::air_angles`] with the wind at the state's altitude and the airspeed given (from
    /// a right-hand-side evaluation at the same state: the same numbers bit for bit).
    #[inline]
    fn air_angles_in(&self, y: &[f64; STATE_LEN], wind: [f64; 2], airspeed: f64) -> (f64, f64) {
        let ua = y[idx::U] - wind[0];
        let alpha = wrap_angle(y[idx::THETA] - y[idx::W].atan2(ua));
        (airspeed, alpha)
    }

    /// Air-relative speed and angle of attack of the CG, without the aerodynamics.
    fn air_angles(&self, y: &[f64; STATE_LEN]) -> (f64, f64) {
        let h = y[idx::H];
        let wind = self
            .planar
            .environment
            .wind
            .velocity_m_s(h - self.planar.ground_altitude_m);
        let ua = y[idx::U] - wind[0];
        let wa = y[idx::W];
        let alpha = wrap_angle(y[idx::THETA] - wa.atan2(ua));
        ((ua * ua + wa * wa).sqrt(), alpha)
    }
}

/// Solves A x = b in place (x returned in `b`) for the leading n×n block.
fn solve_in_place(
    a: &mut [[f64; MAX_PARACHUTES]; MAX_PARACHUTES],
    b: &mut [f64; MAX_PARACHUTES],
    n: usize,
) {
    for col in 0..n {
        let mut p = col;
        for r in col + 1..n {
            if a[r][col].abs() > a[p][col].abs() {
                p = r;
            }
        }
        a.swap(col, p);
        b.swap(col, p);
        let piv = a[col][col];
        if piv.abs() < 1e-300 {
            continue;
        }
        let pivot_row = a[col];
        for r in col + 1..n {
            let f = a[r][col] / piv;
            for (x, p) in a[r][col..n].iter_mut().zip(&pivot_row[col..n]) {
                *x -= f * p;
            }
            b[r] -= f * b[col];
        }
    }
    for col in (0..n).rev() {
        let mut s = b[col];
        for c in col + 1..n {
            s -= a[col][c] * b[c];
        }
        let piv = a[col][col];
        b[col] = if piv.abs() < 1e-300 { 0.0 } else { s / piv };
    }
}

/// Tolerances of the trigger checks at an event: a condition counts as met this close.
const EPS_TIME_S: f64 = 1e-9;
const EPS_ALTITUDE_M: f64 = 1e-3;
const EPS_SPEED_M_S: f64 = 1e-6;
const EPS_Q_REL: f64 = 1e-9;

/// Settling tolerance κ for the switch to the quasi-steady model: velocities within κ V of the
/// slow manifold, |ω| V/g and |α − α_eq| below κ. κ = 100 rtol clamped to these bounds: the
/// integrator's own noise is ~rtol, and what the switch drops (the rest of a decaying
/// transient) stays below the integration error's effect on the outputs.
const SETTLE_TOLERANCE_MIN: f64 = 1e-5;
const SETTLE_TOLERANCE_MAX: f64 = 1e-3;
/// Validity bound of the first-order quasi-steady model: the expansion parameters (the
/// density-gradient correction ε and the wind-shear tilt) must stay below this; the neglected
/// terms are of its square (≤ 1e-4).
const QUASI_STEADY_LIMIT: f64 = 1e-2;
/// The quasi-steady model takes over only where the expansion parameters are below this
/// (half [`QUASI_STEADY_LIMIT`]): a margin, so that it never starts where it would hand back
/// at once, nor switch to and fro where a parameter hovers at the limit.
const QUASI_STEADY_ENTRY: f64 = 0.5 * QUASI_STEADY_LIMIT;
/// Longest step of the quasi-steady model, s (200-300 m of descent). Its right-hand side is a
/// function of the altitude alone, but longer steps were accepted with errors far above the
/// tolerance: at rtol 1e-7, 40 s steps put a 17 m/s-wind descent 0.025 s late at 1 km (the
/// step error estimate is not to be trusted over many cells of the atmosphere's piecewise
/// interpolation); capped at 20 s it agrees with rtol 1e-9 to 2 µs. Cheap: about 20 steps of
/// a right-hand side without the rigid body.
const QUASI_MAX_STEP_S: f64 = 20.0;
/// Largest spacing of history rows on the slow manifold (`history = "every_step"`), s.
const QUASI_HISTORY_SPACING_S: f64 = 2.0;

/// The conditions a trigger can be checked against.
#[derive(Clone, Copy, Debug)]
struct Now {
    t: f64,
    phase_t: f64,
    altitude_m: f64,
    airspeed_m_s: f64,
    dynamic_pressure_pa: f64,
}

fn due(tr: &Trigger, after_at: Option<f64>, now: &Now) -> bool {
    let tol_t = EPS_TIME_S * now.t.abs().max(1.0);
    tr.time_s.is_some_and(|ts| now.phase_t >= ts - tol_t)
        || after_at.is_some_and(|ta| now.t >= ta - tol_t)
        || tr
            .altitude_m
            .is_some_and(|h| now.altitude_m <= h + EPS_ALTITUDE_M)
        || tr
            .speed_m_s
            .is_some_and(|v| now.airspeed_m_s <= v + EPS_SPEED_M_S)
        || tr
            .dynamic_pressure_pa
            .is_some_and(|q| now.dynamic_pressure_pa <= q * (1.0 + EPS_Q_REL))
}

/// The settled system's shape, learned from the full state when the quasi-steady model takes
/// over and frozen while it runs.
#[derive(Clone, Copy, Debug, Default)]
struct Shape {
    /// |F| / q: aerodynamic plus canopy force per dynamic pressure, m².
    force_area_m2: f64,
    /// Angle from the direction of −F to the air-relative velocity (0 for a symmetric
    /// system), rad.
    psi_rad: f64,
    /// Angle of attack, rad.
    alpha_rad: f64,
    /// Σ k V_c of the attached canopies (× ρ: their added mass), m³.
    added_volume_m3: f64,
}

/// The first-order slow manifold at one altitude.
#[derive(Clone, Copy, Debug, Default)]
struct Slow {
    u: f64,
    w: f64,
    v: f64,
    theta: f64,
    /// Largest expansion parameter (see [`QUASI_STEADY_LIMIT`]).
    metric: f64,
}

impl Model<'_> {
    /// The state with the air-relative velocity straight down at `speed`, attitude α and no
    /// rotation, at the position of `y`.
    fn hanging_state(&self, y: &[f64; STATE_LEN], speed: f64, alpha: f64) -> [f64; STATE_LEN] {
        let wind = self
            .planar
            .environment
            .wind
            .velocity_m_s(y[idx::H] - self.planar.ground_altitude_m);
        let gamma = -std::f64::consts::FRAC_PI_2;
        [
            y[idx::X],
            y[idx::H],
            wind[0],
            -speed,
            gamma + alpha,
            0.0,
            y[CROSS],
            wind[1],
        ]
    }

    /// Equilibrium angle of attack of the hanging system (total moment zero without
    /// rotation), by Newton's method from `alpha0`: 0 for a symmetric system.
    fn equilibrium_alpha(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        speed: f64,
        alpha0: f64,
    ) -> f64 {
        let moment = |a: f64| {
            let e = self.evaluate(t, &self.hanging_state(y, speed, a), seg);
            e.d.aero_moment_n_m + e.loads.moment_n_m
        };
        let mut a = alpha0;
        for _ in 0..8 {
            let m0 = moment(a);
            let da = 1e-6;
            let slope = (moment(a + da) - m0) / da;
            if slope == 0.0 || !slope.is_finite() {
                break;
            }
            let step = m0 / slope;
            a -= step.clamp(-0.2, 0.2);
            if step.abs() < 1e-12 {
                break;
            }
        }
        a
    }

    /// The shape of the settled system at the state `y` (angle of attack from the moment
    /// balance, force area and direction from the shape force there).
    fn learn_shape(&self, t: f64, y: &[f64; STATE_LEN], seg: &Segment, alpha0: f64) -> Shape {
        let speed = self.air_angles(y).0.max(1e-6);
        let alpha = self.equilibrium_alpha(t, y, seg, speed, alpha0);
        let e = self.evaluate(t, &self.hanging_state(y, speed, alpha), seg);
        let q = 0.5 * e.density * speed * speed;
        let f = e.shape_force_x_n.hypot(e.shape_force_z_n);
        let neg_f = (-e.shape_force_z_n).atan2(-e.shape_force_x_n);
        Shape {
            force_area_m2: if q > 0.0 { f / q } else { 0.0 },
            psi_rad: wrap_angle(e.d.flight_path_rad - neg_f),
            alpha_rad: alpha,
            added_volume_m3: seg.chutes[..seg.n].iter().map(|c| c.added_volume_m3).sum(),
        }
    }

    /// The slow manifold at altitude `h` for `shape` (docs/models.md, Descent: quasi-steady
    /// model): air-relative speed V = V_t (1 + ε), V_t = √(2 m g/(ρ A)),
    /// ε = (m + m_a)/m · V_t² (d ln V_t/dh)/(2g); the force tilts from the vertical by the slow
    /// horizontal acceleration a = (dw/dh) ḣ; crossrange v = w_y − (m + m_a) a_y V / D.
    fn slow(&self, h: f64, shape: &Shape) -> Slow {
        let env = self.planar.environment;
        let ground = self.planar.ground_altitude_m;
        let m = self.mass_kg;
        let rho = env.atmosphere.density_kg_m3(h);
        let (rho_p, rho_m) = (
            env.atmosphere.density_kg_m3(h + 1.0),
            env.atmosphere.density_kg_m3(h - 1.0),
        );
        let g = env.gravity.accel_m_s2(h);
        let (g_p, g_m) = (
            env.gravity.accel_m_s2(h + 1.0),
            env.gravity.accel_m_s2(h - 1.0),
        );
        if rho <= 0.0 || shape.force_area_m2 <= 0.0 {
            return Slow {
                metric: f64::INFINITY,
                ..Slow::default()
            };
        }
        let m_eff = m + shape.added_volume_m3 * rho;
        let vt = (2.0 * m * g / (rho * shape.force_area_m2)).sqrt();
        let dln_vt = 0.25 * ((g_p / g_m).ln() - (rho_p / rho_m).ln());
        let eps = m_eff / m * vt * vt * dln_vt / (2.0 * g);
        let v = vt * (1.0 + eps);
        let w0 = env.wind.velocity_m_s(h - ground);
        // The profile's own derivatives. Where it has no finite shear (a power law at and
        // below the ground: α u/z grows without bound as z → 0⁺) the manifold does not exist:
        // the metric is infinite there, so a long slow step that reaches the ground cannot
        // skip the singular layer above it (the wind's 0 below the ground is not still air).
        let (singular, ([dwx, dwy], [d2wx, d2wy])) = match env.wind.shear(h - ground) {
            Some(s) => (false, s),
            None => (true, ([0.0; 2], [0.0; 2])),
        };
        // First pass: ḣ ≈ −V cos ψ-ish; the slow horizontal accelerations.
        let w_est = -v;
        let (ax, ay) = (dwx * w_est, dwy * w_est);
        let gamma = (-g).atan2(-ax) + shape.psi_rad;
        let (sg, cg) = gamma.sin_cos();
        let drag = m * g * shape.psi_rad.cos();
        let dv = if drag > 0.0 {
            -m_eff * ay * v / drag
        } else {
            0.0
        };
        let second = |d1: f64, d2: f64| {
            if d1 != 0.0 {
                v * v * d2.abs() / (g * d1.abs())
            } else {
                0.0
            }
        };
        let metric = if singular {
            f64::INFINITY
        } else {
            eps.abs()
                .max(ax.abs() / g * (1.0 + second(dwx, d2wx)))
                .max(ay.abs() / g * (m_eff / m) * (1.0 + second(dwy, d2wy)))
        };
        Slow {
            u: w0[0] + v * cg,
            w: v * sg,
            v: w0[1] + dv,
            theta: gamma + shape.alpha_rad,
            metric,
        }
    }

    /// The full state on the slow manifold at z = [x, h, y].
    fn reconstruct(&self, z: &[f64; 3], shape: &Shape) -> [f64; STATE_LEN] {
        let s = self.slow(z[1], shape);
        [z[0], z[1], s.u, s.w, s.theta, 0.0, z[2], s.v]
    }

    /// How far the full state is from settled on the slow manifold of `shape`, in units of
    /// the settling tolerance `kappa` (< 1: settled): velocities, rotation and angle of attack;
    /// and the manifold's expansion parameter in units of [`QUASI_STEADY_ENTRY`].
    /// `angles` = [`Self::air_angles`] at `y`.
    fn settle_metric(
        &self,
        y: &[f64; STATE_LEN],
        angles: (f64, f64),
        shape: &Shape,
        kappa: f64,
    ) -> f64 {
        let (v, alpha) = angles;
        let v = v.max(1e-9);
        let g = self.planar.environment.gravity.accel_m_s2(y[idx::H]);
        let attitude = (y[idx::OMEGA].abs() * v / g).max(wrap_angle(alpha - shape.alpha_rad).abs());
        if attitude > kappa {
            // Still swinging: skip the (costlier) slow-manifold velocities.
            return attitude / kappa;
        }
        let s = self.slow(y[idx::H], shape);
        let dv = (y[idx::U] - s.u)
            .abs()
            .max((y[idx::W] - s.w).abs())
            .max((y[CROSS_V] - s.v).abs());
        // Settled, and on a manifold valid with a margin: never switch where the model
        // would hand back at once (capped: the event function must stay finite).
        ((dv / v).max(attitude) / kappa).max(s.metric.min(1.0) / QUASI_STEADY_ENTRY)
    }

    /// The altitude below which the first-order manifold of `shape` is invalid under a wind
    /// profile with a singular layer at the ground (a power law: its shear α u/z has no bound
    /// as z → 0⁺, so the expansion parameter reaches [`QUASI_STEADY_LIMIT`] at some height):
    /// the highest such altitude below `h_valid` (where the manifold is valid), by bisection
    /// to 1 µm; the parameter falls with height below the profile's top, as α u/z and
    /// V² (1 − α)/(g z) do. −∞ for a profile without one (the model may run to the ground).
    fn validity_floor(&self, shape: &Shape, h_valid: f64) -> f64 {
        let ground = self.planar.ground_altitude_m;
        if self.planar.environment.wind.shear(0.0).is_some() {
            return f64::NEG_INFINITY;
        }
        // invalid at lo (the ground: no finite shear), valid at hi
        let (mut lo, mut hi) = (ground, h_valid);
        for _ in 0..100 {
            if hi - lo <= 1e-6 {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if self.slow(mid, shape).metric >= QUASI_STEADY_LIMIT {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    }

    /// dz/dt of the quasi-steady model, z = [x, h, y], with the manifold taken no lower than
    /// `floor_m` ([`Self::validity_floor`]): the stages of a long step that probe below the
    /// floor see the rates there, a continuous continuation, instead of the manifold's
    /// blow-up and the profile's jump to still air below the ground, so the step that ends
    /// the model at the floor is as accurate as any other.
    fn slow_derivatives(&self, z: &[f64; 3], shape: &Shape, floor_m: f64, dz: &mut [f64; 3]) {
        let s = self.slow(z[1].max(floor_m), shape);
        let env = self.planar.environment;
        dz[0] = match env.shape {
            crate::gravity::EarthShape::Spherical => {
                s.u * env.earth_radius_m / (env.earth_radius_m + z[1])
            }
            crate::gravity::EarthShape::Flat => s.u,
        };
        dz[1] = s.w;
        dz[2] = s.v;
    }
}

/// History columns before the per-parachute tensions.
const BASE_COLUMNS: [&str; 17] = [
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
struct Recorder {
    record: bool,
    history: History,
    ncols: usize,
    max_load: Peak,
    peaks: [Peak; MAX_PARACHUTES],
    t0: f64,
    x0: f64,
    y0: f64,
}

impl Recorder {
    fn break_windows(&mut self) {
        self.max_load.break_window();
        for p in self.peaks.iter_mut() {
            p.break_window();
        }
    }

    /// One history row (when recording) and, unless `fill` (a row filled in from the dense
    /// output between step ends), one sample of the peak loads: the peaks follow the steps
    /// only, so the summary does not depend on the history mode.
    fn sample(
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

/// A falling crossing of g = α² − α_s² bracketed inside one accepted step, to be located later.
#[derive(Clone, Copy, Debug)]
struct Crossing {
    /// The step: its start, start state and signed size ([`ode::Step::h`]), to take it again.
    t_old: f64,
    y_old: [f64; STATE_LEN],
    h: f64,
    /// The bracket [t_lo, t_end] with g(t_lo) ≥ 0 > g(t_end) (or g(t_end) = 0): the step's
    /// start, or the top of an excursion above the band inside the step; the step's end (a
    /// `Stop` root may cut it).
    t_lo: f64,
    g_lo: f64,
    t_end: f64,
    y_end: [f64; STATE_LEN],
    g_end: f64,
}

/// Largest phase advance ω h of the swing over one step for which the predictor below is
/// trusted, and the one assumed until the segment's first two crossings of α through the
/// swing's centre give the swing's ω = π / half-period. DOPRI5 at rtol 1e-5 takes
/// ω h ≤ 0.92 on the paper's swing under the drag chute; the scenario's DOP853 at 5e-5 takes
/// up to 3.8, which [`TRIG_MAX_PHASE`] covers.
const PREDICTOR_MAX_PHASE: f64 = 1.8;

/// Relative margin under the settling angle within which a trusted step is searched for an
/// excursion out of the band. The cubic Hermite predictor of α errs by about (ω h)⁴/384 of the
/// swing's amplitude, 2.7 % at [`PREDICTOR_MAX_PHASE`], plus the rate's forward difference
/// (≈ 1e-6 relative): 5 % covers both.
const EXCURSION_MARGIN: f64 = 0.05;

/// Largest phase advance ω h for which the trigonometric predictor
/// ([`extremum::trig_hermite_abs_max`]) is trusted on steps longer than [`PREDICTOR_MAX_PHASE`];
/// longer steps are searched. Its 2×2 system degenerates at 2π (a full period per step).
const TRIG_MAX_PHASE: f64 = 4.5;

/// The trigonometric predictor is fitted with ω raised by this fraction. Its error on the
/// paper's swing (DOP853 at 5e-5, ω h up to 3.8, against the maximum on 100 dense samples a
/// step) is −1.4 % to +3.1 % of the peak with the measured ω; a larger ω only makes it
/// over-predict (0 to +6 % at +10 %) while a smaller one under-predicts (−4.8 % at −30 %).
/// The half-period that gives ω is the previous one, and the swing slows as the speed falls.
const TRIG_OMEGA_BIAS: f64 = 0.1;

/// Relative margin under the settling angle within which a step that the trigonometric
/// predictor covers is searched: with [`TRIG_OMEGA_BIAS`] it covers a measured ω up to
/// about 25 % above the true one (−3.5 % at a factor 0.85).
const TRIG_MARGIN: f64 = 0.05;

/// A settled angle of attack below this (rad) is a symmetric system's 0 left by Newton's
/// iteration ([`Model::equilibrium_alpha`] stops at steps of 1e-12 rad).
const SWING_CENTER_ZERO_RAD: f64 = 1e-9;

/// Largest time between history rows in the full model with `history = "every_step"`, s: a
/// step longer than this gets rows in between from its dense output (DOP853 steps span up to
/// 1.4 s of the swing under the drag chute, whose period falls to 0.8 s at 135 m/s). These
/// rows are for the history only: the peak loads and the settling time follow the steps.
const FILL_SPACING_S: f64 = 0.1;
/// Most rows filled in between the ends of one step (a bound on the work and memory of a
/// step whatever the swing's measured frequency).
const MAX_FILL_ROWS: f64 = 10_000.0;

/// Largest phase of the swing between history rows once its ω is measured (π/6: twelve rows
/// a period).
const FILL_PHASE: f64 = std::f64::consts::PI / 6.0;

/// Forward-difference step for α̇ along the state derivative, as a fraction of the step.
const RATE_STEP_FRACTION: f64 = 1e-6;

/// Margin on the sampling bound that decides which steps are examined at all. Between two
/// samples of a swing of amplitude A taken ω h apart (ω h ≤ π) the larger |α| is at least
/// A cos(ω h / 2), so a step whose ends are both below α_s cos(ω h / 2) cannot reach α_s. The
/// bound is lowered by 10 % for the change of ω since it was measured and the swing's
/// departure from a sinusoid.
const EXAMINE_MARGIN: f64 = 0.1;

/// Abscissa tolerance of the excursion search, as a fraction of the step. An excursion of
/// δ rad above α_s lasts ≈ 2 √(2 δ / |α̈|): 1.6 ms for δ = 1e-7 rad on the paper's swing,
/// against a tolerance of about 1 µs.
const SEARCH_TOL_FRACTION: f64 = 1e-6;

/// The observer of a full-model segment: the history samples, and the falling crossings of
/// |α| = α_s (entering the settled band) for the settling time, which needs only the last one.
///
/// - At step ends the crossings are bracketed with the sign rules of the integrator's events
///   (`ode` driver: the last non-zero sign; an exact zero counts as reaching the other side).
/// - A step whose ends are both inside the band may still leave it and come back in between,
///   unseen at its ends (a swing whose amplitude is just above α_s, long steps). A step is
///   examined when |α| at an end reaches α_s cos(ω h / 2) less [`EXAMINE_MARGIN`] (ω from the
///   last half-period of α about the swing's centre; [`PREDICTOR_MAX_PHASE`] assumed for ω h
///   until the segment's first two crossings of it). An examined step up to that phase gets a
///   cubic Hermite predictor of α (values and rates at the ends; α̇ by a forward difference
///   along the step-end derivatives, computed only then), which flags whether |α| may come
///   within [`EXCURSION_MARGIN`] of α_s; a step from there up to [`TRIG_MAX_PHASE`] gets the
///   trigonometric predictor ([`extremum::trig_hermite_abs_max`], ω raised by
///   [`TRIG_OMEGA_BIAS`], margin [`TRIG_MARGIN`]); a longer one, or one without a derivative
///   at an end (the segment's start, a step cut by a `Stop` root), is flagged. A flagged
///   step's maximum of g is searched on the dense output, and one above 0 brackets a crossing
///   from there to the step's end.
/// - With an every-step history it also fills rows in between step ends from the dense
///   output ([`FILL_SPACING_S`], [`FILL_PHASE`]), for the history only.
/// - The last crossing is located after the segment ([`Self::locate_last`]) by the driver's
///   Brent search on the step taken again ([`ode::retake_step`], the same interpolant): for a
///   crossing seen at step ends, the root an `EventAction::Record` event would give (bit for
///   bit, except in a step cut by a `Stop` root, where the bracket ends at that root: the
///   same root to the event tolerance), without a root search at every half-swing.
struct SettleWatch<S, A> {
    sample: S,
    /// α at a state, and α_s² and α_s.
    alpha: A,
    settle2: f64,
    settle: f64,
    /// At the last step end: α, the state derivative (none at the segment start and after a
    /// step the integrator gave none for), g, the last non-zero sign of g, the state and the
    /// step size that led there.
    alpha_prev: f64,
    f_prev: Option<[f64; STATE_LEN]>,
    h_prev: f64,
    /// α̇ at the last step end if it was computed (for the next step), and the one the
    /// current step computes at its end.
    rate_prev: Option<f64>,
    rate_next: Option<f64>,
    g_prev: f64,
    sign_prev: i8,
    y_prev: [f64; STATE_LEN],
    last: Option<Crossing>,
    /// The last crossing of α through [`Self::center`] (linear between step ends) and the
    /// swing's angular frequency π / (time between the last two), rad/s.
    zero_prev: Option<f64>,
    omega: Option<f64>,
    /// Fill the history in between step ends ([`FILL_SPACING_S`], [`FILL_PHASE`]).
    fill_rows: bool,
    /// The swing's centre, rad: the settled angle of attack of the segment's configuration
    /// (0 for a symmetric system). ω is measured from the crossings of α through it, so a
    /// trimmed swing that never crosses zero has its ω too.
    center: f64,
}

impl<S, A> SettleWatch<S, A>
where
    A: Fn(&[f64; STATE_LEN]) -> f64,
{
    fn new(
        sample: S,
        alpha: A,
        settle: f64,
        y0: &[f64; STATE_LEN],
        fill_rows: bool,
        center: f64,
    ) -> Self {
        let a0 = alpha(y0);
        let settle2 = settle * settle;
        let g0 = a0 * a0 - settle2;
        Self {
            sample,
            alpha,
            settle2,
            settle,
            alpha_prev: a0,
            f_prev: None,
            h_prev: 0.0,
            rate_prev: None,
            rate_next: None,
            g_prev: g0,
            sign_prev: sign(g0),
            y_prev: *y0,
            last: None,
            zero_prev: None,
            omega: None,
            fill_rows,
            center,
        }
    }

    fn g(&self, y: &[f64; STATE_LEN]) -> f64 {
        let a = (self.alpha)(y);
        a * a - self.settle2
    }

    /// The time of the segment's last crossing, located on the dense output of its step
    /// (taken again with `method` and `rhs`) by the integrator's Brent search to `tol`.
    fn locate_last<F>(
        &self,
        rhs: F,
        method: ode::Method,
        tol: f64,
    ) -> Result<Option<f64>, ode::OdeError>
    where
        F: FnMut(f64, &[f64; STATE_LEN], &mut [f64; STATE_LEN]),
    {
        let Some(c) = self.last else {
            return Ok(None);
        };
        if sign(c.g_end) == 0 {
            return Ok(Some(c.t_end));
        }
        if c.g_lo == 0.0 {
            return Ok(Some(c.t_lo));
        }
        let dense = ode::retake_step(rhs, c.t_old, c.y_old, c.h, method)?;
        let at = |t: f64| {
            if t.to_bits() == c.t_end.to_bits() {
                c.y_end
            } else {
                dense.evaluate(t)
            }
        };
        Ok(Some(ode::brent(
            |t| self.g(&at(t)),
            c.t_lo,
            c.t_end,
            c.g_lo,
            c.g_end,
            tol,
        )))
    }

    /// dα/dt at `y` (where α = `a`) by a forward difference along dy/dt = `f`, with a step
    /// of [`RATE_STEP_FRACTION`] × `h`.
    fn rate(&self, y: &[f64; STATE_LEN], a: f64, f: &[f64; STATE_LEN], h: f64) -> f64 {
        let eps = RATE_STEP_FRACTION * h.abs();
        let mut yp = *y;
        for (yi, fi) in yp.iter_mut().zip(f) {
            *yi += eps * fi;
        }
        ((self.alpha)(&yp) - a) / eps
    }

    /// Whether |α| may come within the margin of α_s inside `step` (ends both inside the
    /// band, α = `a1` at its end), and where the predicted extreme is (offset from the step
    /// start).
    fn may_leave(&mut self, step: &ode::Step<'_, STATE_LEN>, a1: f64, dt: f64) -> (bool, f64) {
        let a0 = self.alpha_prev;
        let phase = self.omega.map_or(PREDICTOR_MAX_PHASE, |w| w * dt);
        let reach = (0.5 * phase.min(std::f64::consts::PI)).cos() * (1.0 - EXAMINE_MARGIN);
        if a0.abs().max(a1.abs()) < reach * self.settle {
            return (false, 0.0);
        }
        if phase > TRIG_MAX_PHASE {
            return (true, 0.5 * dt);
        }
        let (Some(f0), Some(f1)) = (self.f_prev.as_ref(), step.f_new) else {
            return (true, 0.5 * dt);
        };
        let r0 = match self.rate_prev {
            Some(r) => r,
            None => self.rate(&self.y_prev, a0, f0, self.h_prev),
        };
        let r1 = self.rate(step.y_new, a1, f1, step.h);
        self.rate_next = Some(r1);
        let ((peak, at), margin) = match self.omega {
            Some(w) if phase > PREDICTOR_MAX_PHASE => {
                let w = w * (1.0 + TRIG_OMEGA_BIAS);
                (
                    extremum::trig_hermite_abs_max(a0, r0, a1, r1, dt, w),
                    TRIG_MARGIN,
                )
            }
            _ => {
                let up = extremum::hermite_max(a0, r0, a1, r1, dt);
                let down = extremum::hermite_max(-a0, -r0, -a1, -r1, dt);
                (if up.0 >= down.0 { up } else { down }, EXCURSION_MARGIN)
            }
        };
        (peak > self.settle * (1.0 - margin), at)
    }
}

impl<S, A> ode::Observer<STATE_LEN> for SettleWatch<S, A>
where
    S: FnMut(f64, &[f64; STATE_LEN], bool),
    A: Fn(&[f64; STATE_LEN]) -> f64,
{
    const STEPS: bool = true;

    #[inline]
    fn sample(&mut self, t: f64, y: &[f64; STATE_LEN]) {
        (self.sample)(t, y, false)
    }

    fn step(&mut self, step: &ode::Step<'_, STATE_LEN>) {
        let a = (self.alpha)(step.y_new);
        let g = a * a - self.settle2;
        let s_new = sign(g);
        let sp = self.sign_prev;
        let y_old = self.y_prev;
        let crossing = |t_lo: f64, g_lo: f64| Crossing {
            t_old: step.t_old,
            y_old,
            h: step.h,
            t_lo,
            g_lo,
            t_end: step.t_new,
            y_end: *step.y_new,
            g_end: g,
        };
        if sp > 0 && s_new != sp {
            self.last = Some(crossing(step.t_old, self.g_prev));
        } else if sp < 0 && s_new < 0 {
            let dt = step.t_new - step.t_old;
            let (suspect, at) = self.may_leave(step, a, dt);
            if suspect && dt > 0.0 {
                let (t_top, g_top) = extremum::brent_max(
                    |t| self.g(&step.at(t)),
                    step.t_old,
                    step.t_new,
                    step.t_old + at,
                    SEARCH_TOL_FRACTION * dt,
                );
                if g_top > 0.0 {
                    self.last = Some(crossing(t_top, g_top));
                }
            }
        }
        let (a0, a1) = (self.alpha_prev - self.center, a - self.center);
        if a0 * a1 < 0.0 {
            let t_zero = step.t_old + (step.t_new - step.t_old) * a0 / (a0 - a1);
            if let Some(tz) = self.zero_prev.filter(|&tz| t_zero > tz) {
                self.omega = Some(std::f64::consts::PI / (t_zero - tz));
            }
            self.zero_prev = Some(t_zero);
        }
        self.alpha_prev = a;
        self.rate_prev = self.rate_next.take();
        self.f_prev = step.f_new.copied();
        self.h_prev = step.h;
        self.g_prev = g;
        self.sign_prev = if s_new != 0 { s_new } else { -sp };
        self.y_prev = *step.y_new;
        if self.fill_rows {
            // rows at most FILL_SPACING_S and FILL_PHASE of the swing apart, from the dense
            // output, before the driver's row at the step end
            let dt = step.t_new - step.t_old;
            let spacing = self
                .omega
                .map_or(FILL_SPACING_S, |w| FILL_SPACING_S.min(FILL_PHASE / w));
            let rows = (dt / spacing).ceil();
            if rows > 1.0 && rows.is_finite() {
                // at most MAX_FILL_ROWS rows per step, whatever the measured swing
                let m = rows.min(MAX_FILL_ROWS) as usize;
                for k in 1..m {
                    let tk = step.t_old + dt * k as f64 / m as f64;
                    (self.sample)(tk, &step.at(tk), true);
                }
            }
        }
    }
}

/// Which model integrates the current segment.
#[derive(Clone, Copy, Debug)]
enum Mode {
    Full,
    QuasiSteady(Shape),
}

/// Runs the descent phase from `start` (the previous phase's end state), or from the initial
/// state of its own parameters when `start` is `None`. Ends when the altitude reaches the
/// ground altitude.
pub fn run(spec: &MissionSpec, start: Option<&FlightState>) -> Result<PhaseResult, SimError> {
    let phase = PhaseName::Descent;
    let params = spec
        .descent
        .as_ref()
        .ok_or(SimError::NotConfigured { phase })?;
    let start = start
        .copied()
        .or(params.initial)
        .ok_or(SimError::NoStartState { phase })?;
    let model_error = |time_s: f64, message: String, state: &FlightState| SimError::Model {
        phase,
        time_s,
        message,
        state: state.to_string(),
    };
    if params.parachutes.len() > MAX_PARACHUTES {
        return Err(model_error(
            start.time_s,
            format!("at most {MAX_PARACHUTES} parachutes"),
            &start,
        ));
    }
    if start.altitude_m <= params.ground_altitude_m {
        return Err(model_error(
            start.time_s,
            format!(
                "start altitude {} m is not above the ground altitude {} m",
                start.altitude_m, params.ground_altitude_m
            ),
            &start,
        ));
    }
    let mut warnings = Vec::new();

    // The platform's aerodynamics, or none (activation altitude −∞ switches it off).
    let no_aero = Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: 0.0,
            cp_behind_cg_m: 0.0,
            reference_length_m: 1.0,
            axial_vs_mach: vec![(0.0, 0.0)],
        }),
        damping: PitchDamping::None,
        activation_altitude_m: f64::NEG_INFINITY,
    };
    let aero_on = params.platform_aero == PlatformAero::On && spec.aero.is_some();
    if params.platform_aero == PlatformAero::On && spec.aero.is_none() {
        warnings.push(
            "descent: the scenario has no [aero]; the platform has no aerodynamics".to_string(),
        );
    }
    let aero = if aero_on {
        spec.aero.as_ref().unwrap_or(&no_aero)
    } else {
        &no_aero
    };
    let platform = &spec.platform;
    let model = Model {
        planar: PlanarModel {
            environment: &spec.environment,
            platform,
            aero,
            ground_altitude_m: params.ground_altitude_m,
        },
        aero_on,
        mass_kg: platform.mass_kg,
        inertia_kg_m2: platform.pitch_inertia_kg_m2,
        inv_mass_1_kg: 1.0 / platform.mass_kg,
        inv_inertia_1_kg_m2: 1.0 / platform.pitch_inertia_kg_m2,
    };

    let chutes = &params.parachutes;
    let nc = chutes.len();
    let main = chutes
        .iter()
        .position(|c| c.name == "main")
        .or(nc.checked_sub(1));
    let base_behind = (platform.length_m - platform.cg_from_nose_m).max(0.0);
    let mut runs: Vec<ChuteRun> = chutes
        .iter()
        .map(|c| ChuteRun {
            status: Status::Stowed,
            active: Active {
                r_axial_m: -c.attachment.behind_cg_m.unwrap_or(base_behind),
                r_normal_m: c.attachment.lateral_m,
                area0_m2: c.drag_area_m2,
                area1_m2: c.reefing.map_or(c.drag_area_m2, |r| r.drag_area_m2),
                exponent: c.inflation.exponent(),
                t_cut: f64::INFINITY,
                added_volume_m3: match c.added_mass {
                    AddedMass::None => 0.0,
                    AddedMass::Coefficient {
                        coefficient,
                        volume_m3,
                    } => coefficient * volume_m3,
                },
                ..Active::default()
            },
            deploy_after_at: None,
            release_after_at: None,
            t_full_open: f64::NAN,
            full_open_done: false,
            cut_done: false,
            t_release: f64::NAN,
            deploy_speed_m_s: f64::NAN,
            deploy_altitude_m: f64::NAN,
            deploy_density_kg_m3: f64::NAN,
        })
        .collect();

    // Integrator settings.
    let mut options = spec.integrator;
    if let Some(r) = params.rtol {
        options.rtol = r;
    }
    if let Some(a) = params.atol {
        options.atol = a;
    }
    if let Some(h) = params.max_step_s {
        options.h_max = options.h_max.min(h);
    }

    let t0 = start.time_s;
    let t_end = t0 + params.max_duration_s;
    let (sg, cg) = start.flight_path_angle_rad.sin_cos();
    let mut y = [
        start.downrange_m,
        start.altitude_m,
        start.velocity_m_s * cg,
        start.velocity_m_s * sg,
        start.pitch_rad,
        start.pitch_rate_rad_s,
        start.crossrange_m,
        0.0,
    ];
    let mut t = t0;

    // History.
    let mut columns: Vec<String> = BASE_COLUMNS.iter().map(|s| s.to_string()).collect();
    for c in chutes {
        columns.push(format!("tension_{}_n", c.name));
    }
    let record = params.history != HistoryMode::None;
    let expected_rows = if record {
        match params.history {
            HistoryMode::Interval(dt) if dt > 0.0 => {
                ((params.max_duration_s.min(2000.0) / dt) as usize).saturating_add(64)
            }
            _ => 1024,
        }
    } else {
        0
    };
    let mut rec = Recorder {
        record,
        ncols: columns.len(),
        history: History::with_capacity(&columns, expected_rows),
        max_load: Peak::default(),
        peaks: [Peak::default(); MAX_PARACHUTES],
        t0,
        x0: start.downrange_m,
        y0: start.crossrange_m,
    };
    let ground = params.ground_altitude_m;
    let mut stats = ode::Stats::default();
    let mut settle_entries: Vec<f64> = Vec::new();
    let mut segments = 0usize;
    let mut mode = Mode::Full;
    let mut quasi_time_s = 0.0;
    let kappa = (100.0 * options.rtol).clamp(SETTLE_TOLERANCE_MIN, SETTLE_TOLERANCE_MAX);

    loop {
        // Fire every trigger that holds now, in cascades (a deploy may release another chute).
        let (airspeed, _) = model.air_angles(&y);
        let rho_now = spec.environment.atmosphere.density_kg_m3(y[idx::H]);
        let now = Now {
            t,
            phase_t: t - t0,
            altitude_m: y[idx::H],
            airspeed_m_s: airspeed,
            dynamic_pressure_pa: 0.5 * rho_now * airspeed * airspeed,
        };
        let mut discontinuity = segments == 0;
        let mut configuration_changed = false;
        loop {
            let mut fired: Option<(usize, ChuteEvent)> = None;
            let mut changed = false;
            for i in 0..nc {
                let r = &runs[i];
                let c = &chutes[i];
                let tol_t = EPS_TIME_S * t.abs().max(1.0);
                match r.status {
                    Status::Stowed if due(&c.deploy, r.deploy_after_at, &now) => {
                        let fill1 = c.inflation.filling_time_s(
                            c.nominal_diameter_m,
                            runs[i].active.area1_m2,
                            airspeed,
                            rho_now,
                        );
                        let r = &mut runs[i];
                        r.status = Status::Attached;
                        r.active.t_deploy = t;
                        r.active.fill1_s = fill1;
                        r.active.t_cut = c
                            .reefing
                            .map_or(f64::INFINITY, |rf| t + rf.cutter_time_s.max(fill1));
                        r.deploy_speed_m_s =
                            (y[idx::U].powi(2) + y[idx::W].powi(2) + y[CROSS_V].powi(2)).sqrt();
                        r.deploy_altitude_m = y[idx::H];
                        r.deploy_density_kg_m3 = rho_now;
                        if c.reefing.is_none() {
                            r.t_full_open = t + fill1;
                        }
                        discontinuity |= fill1 <= 0.0 || c.reefing.is_some();
                        fired = Some((i, ChuteEvent::Deploy));
                    }
                    Status::Attached if due(&c.release, r.release_after_at, &now) => {
                        let r = &mut runs[i];
                        r.status = Status::Released;
                        r.t_release = t;
                        discontinuity = true;
                        fired = Some((i, ChuteEvent::Release));
                    }
                    Status::Attached if !r.cut_done && t >= r.active.t_cut - tol_t => {
                        let fill2 = c.inflation.filling_time_s(
                            c.nominal_diameter_m,
                            c.drag_area_m2,
                            airspeed,
                            rho_now,
                        );
                        let r = &mut runs[i];
                        r.cut_done = true;
                        r.active.t_cut = t;
                        r.active.fill2_s = fill2;
                        r.t_full_open = t + fill2;
                        discontinuity |= fill2 <= 0.0;
                        changed = true;
                    }
                    Status::Attached
                        if !r.full_open_done
                            && r.t_full_open.is_finite()
                            && t >= r.t_full_open - tol_t =>
                    {
                        runs[i].full_open_done = true;
                        fired = Some((i, ChuteEvent::FullOpen));
                    }
                    _ => {}
                }
                if fired.is_some() || changed {
                    break;
                }
            }
            configuration_changed |= fired.is_some() || changed;
            let Some((src, ev)) = fired else {
                if changed {
                    continue;
                }
                break;
            };
            for (j, c) in chutes.iter().enumerate() {
                let follows = |a: &Option<AfterEvent>| {
                    a.filter(|a| a.parachute == src && a.event == ev)
                        .map(|a| t + a.delay_s)
                };
                if runs[j].deploy_after_at.is_none() {
                    runs[j].deploy_after_at = follows(&c.deploy.after);
                }
                if runs[j].release_after_at.is_none() {
                    runs[j].release_after_at = follows(&c.release.after);
                }
            }
        }
        if configuration_changed {
            // A new configuration is integrated by the full model.
            mode = Mode::Full;
        }
        // Every segment boundary is a kink or a jump of the loads: no parabola across it.
        rec.break_windows();

        // This segment's configuration and events.
        let mut seg = Segment::default();
        let mut t_next = f64::INFINITY;
        let mut alt_next = f64::NEG_INFINITY;
        let mut speed_next = f64::NEG_INFINITY;
        let mut q_next = f64::NEG_INFINITY;
        let mut h_max = options.h_max;
        let mut any_inflating = false;
        let mut all_open = true;
        let tol_t = EPS_TIME_S * t.abs().max(1.0);
        let mut pending = |tr: &Trigger, after_at: Option<f64>, t_next: &mut f64| {
            if let Some(ts) = tr.time_s {
                *t_next = t_next.min(t0 + ts);
            }
            if let Some(ta) = after_at {
                *t_next = t_next.min(ta);
            }
            if let Some(h) = tr.altitude_m {
                alt_next = alt_next.max(h);
            }
            if let Some(v) = tr.speed_m_s {
                speed_next = speed_next.max(v);
            }
            if let Some(q) = tr.dynamic_pressure_pa {
                q_next = q_next.max(q);
            }
        };
        for (i, r) in runs.iter().enumerate() {
            match r.status {
                Status::Stowed => pending(&chutes[i].deploy, r.deploy_after_at, &mut t_next),
                Status::Attached => {
                    pending(&chutes[i].release, r.release_after_at, &mut t_next);
                    let a = &r.active;
                    for tk in [a.t_deploy + a.fill1_s, a.t_cut, r.t_full_open] {
                        if tk.is_finite() && tk > t + tol_t {
                            t_next = t_next.min(tk);
                        }
                    }
                    // Resolve the opening: at least ~20 steps over an inflation stage.
                    let stage_end = if t < a.t_cut {
                        a.t_deploy + a.fill1_s
                    } else {
                        r.t_full_open
                    };
                    let fill = if t < a.t_cut { a.fill1_s } else { a.fill2_s };
                    let inflating = fill > 0.0 && stage_end > t + tol_t;
                    if inflating {
                        h_max = h_max.min(fill / 20.0);
                        any_inflating = true;
                    }
                    all_open &= r.full_open_done;
                    seg.index[seg.n] = i;
                    seg.chutes[seg.n] = Active { inflating, ..*a };
                    seg.added_mass |= a.added_volume_m3 > 0.0;
                    seg.n += 1;
                }
                Status::Released => {}
            }
        }
        let t_next = if t_next > t + tol_t {
            t_next
        } else {
            f64::INFINITY
        };
        let may_settle = params.settled_model == SettledModel::QuasiSteady && seg.n > 0 && all_open;
        if !may_settle {
            mode = Mode::Full;
        }
        // The settled shape of this configuration (force area, equilibrium α), for the settle
        // check; recomputed at the switch altitude when the quasi-steady model takes over.
        let seg_shape = if may_settle && matches!(mode, Mode::Full) {
            let alpha0 = model.air_angles(&y).1;
            Some(model.learn_shape(t, &y, &seg, alpha0))
        } else {
            None
        };
        // The centre of the swing for the settle watch's ω: the settled angle of attack of a
        // configuration with every canopy open (a symmetric system's is 0 to Newton's
        // tolerance, taken as 0), else 0.
        let swing_center = if seg.n > 0 && all_open && matches!(mode, Mode::Full) {
            let a_eq = match &seg_shape {
                Some(shape) => shape.alpha_rad,
                None => {
                    let alpha0 = model.air_angles(&y).1;
                    model.learn_shape(t, &y, &seg, alpha0).alpha_rad
                }
            };
            if a_eq.abs() < SWING_CENTER_ZERO_RAD {
                0.0
            } else {
                a_eq
            }
        } else {
            0.0
        };
        let mut seg_options = options.with_evaluations_used(stats.rhs_evaluations);
        seg_options.h_max = h_max;
        if let Some(m) = params.integrator_method {
            // An inflation stage's steps are capped at t_f/20 (for the opening load's
            // maximum), where the higher order buys nothing and DOP853 costs twice DOPRI5.
            seg_options.method = if any_inflating {
                ode::Method::Dopri5
            } else {
                m
            };
        }
        let output = match params.history {
            HistoryMode::Interval(dt) => Output::Interval(dt),
            _ => Output::EveryStep,
        };
        let model_ref = &model;
        let seg_ref = &seg;
        // The air angles at the latest state asked for (the settle and quasi-steady events
        // and the history sample all want them at each step end), and the parts of the
        // latest right-hand-side evaluation (DOPRI5 evaluates its last stage at the step end
        // point: the step-end sample reuses it).
        let last_angles: Cell<Option<At<(f64, f64)>>> = Cell::new(None);
        let last_rhs: Cell<Option<At<RhsParts>>> = Cell::new(None);
        let air_angles = |y: &[f64; STATE_LEN]| {
            // keyed on the state alone (t = 0): the angles do not depend on time
            At::get(&last_angles, 0.0, y).unwrap_or_else(|| {
                // At a step end the last right-hand side was evaluated at this state (FSAL):
                // its wind and airspeed are the ones air_angles would compute.
                let value = match last_rhs.get().filter(|a| same_state(&a.y, y)) {
                    Some(a) => model_ref.air_angles_in(y, a.value.wind, a.value.air.airspeed_m_s),
                    None => model_ref.air_angles(y),
                };
                last_angles.set(Some(At {
                    t: 0.0,
                    y: *y,
                    value,
                }));
                value
            })
        };

        // Trigger events shared by both models, as functions of the full state.
        let time_fn = |t: f64| {
            if t_next.is_finite() { t - t_next } else { -1.0 }
        };
        let alt_fn = |h: f64| {
            if alt_next.is_finite() {
                h - alt_next
            } else {
                1.0
            }
        };
        let speed_fn = |y: &[f64; STATE_LEN]| {
            if speed_next.is_finite() {
                air_angles(y).0 - speed_next
            } else {
                1.0
            }
        };
        let q_fn = |y: &[f64; STATE_LEN]| {
            if q_next.is_finite() {
                let v = air_angles(y).0;
                0.5 * spec.environment.atmosphere.density_kg_m3(y[idx::H]) * v * v - q_next
            } else {
                1.0
            }
        };

        // Which of a model's six events (ground, the four triggers, its model switch) can fire.
        let with_triggers = |switch: bool| {
            [
                true,
                t_next.is_finite(),
                alt_next.is_finite(),
                speed_next.is_finite(),
                q_next.is_finite(),
                switch,
            ]
        };
        let termination;
        match mode {
            Mode::Full => {
                let ground_fn = |_t: f64, y: &[f64; STATE_LEN]| y[idx::H] - ground;
                let time_ev = |t: f64, _y: &[f64; STATE_LEN]| time_fn(t);
                let alt_ev = |_t: f64, y: &[f64; STATE_LEN]| alt_fn(y[idx::H]);
                let speed_ev = |_t: f64, y: &[f64; STATE_LEN]| speed_fn(y);
                let q_ev = |_t: f64, y: &[f64; STATE_LEN]| q_fn(y);
                let alpha_of = |y: &[f64; STATE_LEN]| air_angles(y).1;
                let quasi_fn = |_t: f64, y: &[f64; STATE_LEN]| match &seg_shape {
                    Some(shape) => model_ref.settle_metric(y, air_angles(y), shape, kappa) - 1.0,
                    None => 1.0,
                };
                let mut events = [
                    Event {
                        name: "ground",
                        function: &ground_fn,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "scheduled_time",
                        function: &time_ev,
                        direction: Direction::Rising,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_altitude",
                        function: &alt_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_speed",
                        function: &speed_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_dynamic_pressure",
                        function: &q_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "quasi_steady",
                        function: &quasi_fn,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                ];
                let mut first = true;
                let rhs = |t: f64, y: &[f64; STATE_LEN], dy: &mut [f64; STATE_LEN]| {
                    let value = model_ref.derivatives(t, y, seg_ref, dy);
                    last_rhs.set(Some(At { t, y: *y, value }));
                };
                let observer = |ts: f64, ys: &[f64; STATE_LEN], fill: bool| {
                    // The first sample of a segment repeats the last of the previous one
                    // unless the configuration jumped there.
                    if !fill && std::mem::take(&mut first) && !discontinuity {
                        return;
                    }
                    let e = match At::get(&last_rhs, ts, ys) {
                        Some(parts) => {
                            let alpha = record.then(|| air_angles(ys).1);
                            model_ref.sample_eval(ts, ys, seg_ref, &parts, alpha)
                        }
                        None => model_ref.evaluate(ts, ys, seg_ref),
                    };
                    rec.sample(ts, ys, &e, seg_ref, false, fill);
                };
                // Events with nothing pending are constants that can never fire: drop them
                // (order kept, so simultaneous roots are handled as before) and save their
                // evaluation after every step.
                let active = with_triggers(seg_shape.is_some());
                let n_events = keep_active(&mut events, &active);
                let events = &events[..n_events];
                let fill_rows = record && matches!(output, Output::EveryStep);
                let mut watch = SettleWatch::new(
                    observer,
                    alpha_of,
                    params.settling_aoa_rad,
                    &y,
                    fill_rows,
                    swing_center,
                );
                let sol = ode::integrate_observed(
                    rhs,
                    t,
                    y,
                    t_end,
                    events,
                    &seg_options,
                    output,
                    &mut watch,
                )
                .map_err(|source| SimError::Integration { phase, source })?;
                add_stats(&mut stats, &sol.stats);
                let retake = |t: f64, y: &[f64; STATE_LEN], dy: &mut [f64; STATE_LEN]| {
                    stats.rhs_evaluations += 1;
                    model_ref.derivatives(t, y, seg_ref, dy);
                };
                let located = watch
                    .locate_last(retake, seg_options.method, seg_options.event_tolerance_s)
                    .map_err(|source| SimError::Integration { phase, source })?;
                settle_entries.extend(located);
                t = sol.t;
                y = sol.y;
                termination = sol.termination;
                if let Termination::Event {
                    name: "quasi_steady",
                    ..
                } = termination
                {
                    let alpha0 = seg_shape.map_or(0.0, |s| s.alpha_rad);
                    let shape = model.learn_shape(t, &y, &seg, alpha0);
                    // The shape learnt here is the settle check's to O(κ): take over only if
                    // its manifold is valid too (else the full model goes on; its settle
                    // event cannot fire again before the state has left the manifold).
                    if model.slow(y[idx::H], &shape).metric < QUASI_STEADY_LIMIT {
                        mode = Mode::QuasiSteady(shape);
                    }
                }
            }
            Mode::QuasiSteady(shape) => {
                let z0 = [y[idx::X], y[idx::H], y[CROSS]];
                let full = |z: &[f64; 3]| model_ref.reconstruct(z, &shape);
                let ground_fn = |_t: f64, z: &[f64; 3]| z[1] - ground;
                let time_ev = |t: f64, _z: &[f64; 3]| time_fn(t);
                let alt_ev = |_t: f64, z: &[f64; 3]| alt_fn(z[1]);
                let speed_ev = |_t: f64, z: &[f64; 3]| {
                    if speed_next.is_finite() {
                        speed_fn(&full(z))
                    } else {
                        1.0
                    }
                };
                let q_ev = |_t: f64, z: &[f64; 3]| {
                    if q_next.is_finite() {
                        q_fn(&full(z))
                    } else {
                        1.0
                    }
                };
                // Capped at 1 (every metric above it is as invalid): the metric is infinite
                // where the manifold does not exist and an event function must stay finite.
                let valid_fn = |_t: f64, z: &[f64; 3]| {
                    model_ref.slow(z[1], &shape).metric.min(1.0) - QUASI_STEADY_LIMIT
                };
                // The manifold's validity floor, and the wind profile's top (a kink of the
                // wind, where the shear lag jumps) between it and here: no step crosses
                // either (the model stops at the floor, and goes on from the top).
                let floor = model_ref.validity_floor(&shape, y[idx::H]);
                let wind_top = spec
                    .environment
                    .wind
                    .top_height_m()
                    .map(|z_top| ground + z_top)
                    .filter(|&h| h < y[idx::H] - EPS_ALTITUDE_M && h > floor);
                let floor_fn = |_t: f64, z: &[f64; 3]| z[1] - floor;
                let top_fn = |_t: f64, z: &[f64; 3]| wind_top.map_or(1.0, |h| z[1] - h);
                let mut events = [
                    Event {
                        name: "ground",
                        function: &ground_fn,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "scheduled_time",
                        function: &time_ev,
                        direction: Direction::Rising,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_altitude",
                        function: &alt_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_speed",
                        function: &speed_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "trigger_dynamic_pressure",
                        function: &q_ev,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "quasi_steady_invalid",
                        function: &valid_fn,
                        direction: Direction::Rising,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "quasi_steady_floor",
                        function: &floor_fn,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                    Event {
                        name: "wind_top",
                        function: &top_fn,
                        direction: Direction::Falling,
                        action: EventAction::Stop,
                    },
                ];
                let mut first = true;
                let rhs = |_t: f64, z: &[f64; 3], dz: &mut [f64; 3]| {
                    model_ref.slow_derivatives(z, &shape, floor, dz);
                };
                let observer = |ts: f64, zs: &[f64; 3]| {
                    if std::mem::take(&mut first) {
                        return;
                    }
                    let ys = full(zs);
                    let e = model_ref.evaluate(ts, &ys, seg_ref);
                    rec.sample(ts, &ys, &e, seg_ref, true, false);
                };
                let t_start = t;
                // The slow manifold's steps are tens of seconds long: a recorded history gets
                // a row at least every QUASI_HISTORY_SPACING_S there.
                let output = match output {
                    Output::EveryStep if record => Output::Interval(QUASI_HISTORY_SPACING_S),
                    o => o,
                };
                let [a0, a1, a2, a3, a4, a5] = with_triggers(true);
                let active = [
                    a0,
                    a1,
                    a2,
                    a3,
                    a4,
                    a5,
                    floor.is_finite(),
                    wind_top.is_some(),
                ];
                let n_events = keep_active(&mut events, &active);
                let events = &events[..n_events];
                let mut slow_options = seg_options;
                slow_options.h_max = slow_options.h_max.min(QUASI_MAX_STEP_S);
                let sol =
                    ode::integrate(rhs, t, z0, t_end, events, &slow_options, output, observer)
                        .map_err(|source| SimError::Integration { phase, source })?;
                add_stats(&mut stats, &sol.stats);
                t = sol.t;
                y = full(&sol.y);
                quasi_time_s += t - t_start;
                termination = sol.termination;
                // The model goes on below the wind's top with the same shape; whatever else
                // stopped it, the full model takes over (a trigger changes the configuration,
                // the manifold's validity ends, the ground ends the phase).
                mode = match termination {
                    Termination::Event {
                        name: "wind_top", ..
                    } => Mode::QuasiSteady(shape),
                    _ => Mode::Full,
                };
            }
        }
        segments += 1;
        match termination {
            Termination::Event { name: "ground", .. } => break,
            Termination::Event { .. } => {}
            Termination::EndTime => {
                let s = planar_end_state(t, &y, &start);
                return Err(model_error(
                    t,
                    format!(
                        "no splashdown within max_duration_s = {} s",
                        params.max_duration_s
                    ),
                    &s,
                ));
            }
        }
        if segments > 64 + 8 * nc {
            let s = planar_end_state(t, &y, &start);
            return Err(model_error(
                t,
                "too many configuration changes (trigger loop?)".into(),
                &s,
            ));
        }
    }
    // The last segment's samples: its last local maximum is refined only now.
    rec.break_windows();

    // Summary.
    let end = planar_end_state(t, &y, &start);
    let mut summary = Summary::new();
    let speed = |y: &[f64; STATE_LEN]| {
        (y[idx::U] * y[idx::U] + y[idx::W] * y[idx::W] + y[CROSS_V] * y[CROSS_V]).sqrt()
    };
    let main_run = main.map(|m| &runs[m]);
    let main_deploy_t = main_run
        .filter(|r| r.status != Status::Stowed)
        .map_or(f64::NAN, |r| r.active.t_deploy);
    summary.set(
        "velocity_at_main_open_m_s",
        main_run
            .filter(|r| r.status != Status::Stowed)
            .map_or(f64::NAN, |r| r.deploy_speed_m_s),
    );
    summary.set("time_main_open_s", main_deploy_t - t0);
    summary.set(
        "altitude_main_open_m",
        main_run.map_or(f64::NAN, |r| r.deploy_altitude_m),
    );
    summary.set("velocity_splashdown_m_s", speed(&y));
    summary.set("vertical_velocity_splashdown_m_s", y[idx::W]);
    summary.set("time_splashdown_s", t - t0);
    summary.set(
        "max_load_g",
        if rec.max_load.max.is_finite() {
            rec.max_load.max
        } else {
            f64::NAN
        },
    );
    summary.set("time_max_load_s", rec.max_load.t_max - t0);
    let weight = platform.mass_kg * G0_M_S2;
    for (i, (c, r)) in chutes.iter().zip(&runs).enumerate() {
        let n = &c.name;
        let deployed = r.status != Status::Stowed;
        let nan_if = |v: f64| if deployed { v } else { f64::NAN };
        summary.set(format!("time_deploy_{n}_s"), nan_if(r.active.t_deploy - t0));
        summary.set(format!("altitude_deploy_{n}_m"), r.deploy_altitude_m);
        summary.set(format!("velocity_deploy_{n}_m_s"), r.deploy_speed_m_s);
        summary.set(format!("filling_time_{n}_s"), nan_if(r.active.fill1_s));
        let peak = if deployed && rec.peaks[i].max.is_finite() {
            rec.peaks[i].max
        } else {
            f64::NAN
        };
        summary.set(format!("opening_load_{n}_n"), peak);
        summary.set(format!("opening_load_{n}_g"), peak / weight);
        let pflanz = match c.inflation {
            Inflation::Knacke { exponent, .. } if deployed && r.active.fill1_s > 0.0 => {
                parachute::pflanz(&PflanzInput {
                    mass_kg: platform.mass_kg,
                    density_kg_m3: r.deploy_density_kg_m3,
                    drag_area_m2: r.active.area1_m2,
                    speed_m_s: r.deploy_speed_m_s,
                    filling_time_s: r.active.fill1_s,
                    exponent,
                    opening_force_coefficient: c.opening_force_coefficient,
                })
                .peak_force_n
            }
            _ if deployed => parachute::drag_n(
                r.deploy_density_kg_m3,
                r.deploy_speed_m_s,
                r.active.area1_m2,
            ),
            _ => f64::NAN,
        };
        summary.set(format!("pflanz_load_{n}_n"), pflanz);
        summary.set(format!("time_release_{n}_s"), r.t_release - t0);
    }
    let (_, alpha_end) = model.air_angles(&y);
    let settled_at_end = alpha_end.abs() < params.settling_aoa_rad;
    let settling = if !main_deploy_t.is_finite() || !settled_at_end {
        f64::NAN
    } else {
        settle_entries
            .iter()
            .rev()
            .find(|&&te| te >= main_deploy_t)
            .map_or(0.0, |&te| te - main_deploy_t)
    };
    summary.set("aoa_settling_time_s", settling);
    let settled_from_start = if settled_at_end {
        settle_entries.last().map_or(0.0, |&te| te - t0)
    } else {
        f64::NAN
    };
    summary.set("aoa_settling_time_from_start_s", settled_from_start);
    let dx = y[idx::X] - start.downrange_m;
    let dyc = y[CROSS] - start.crossrange_m;
    summary.set("drift_m", dx.hypot(dyc));
    summary.set("drift_downrange_m", dx);
    summary.set("drift_crossrange_m", dyc);
    summary.set("quasi_steady_time_s", quasi_time_s);

    Ok(PhaseResult {
        phase,
        history: rec.history,
        summary,
        end,
        warnings,
        solver: SolverStats {
            rhs_evaluations: stats.rhs_evaluations,
        },
    })
}

fn add_stats(total: &mut ode::Stats, s: &ode::Stats) {
    total.rhs_evaluations += s.rhs_evaluations;
    total.accepted_steps += s.accepted_steps;
    total.rejected_steps += s.rejected_steps;
}

fn planar_end_state(t: f64, y: &[f64; STATE_LEN], start: &FlightState) -> FlightState {
    let mut y6 = [0.0; planar::N];
    y6.copy_from_slice(&y[..planar::N]);
    FlightState {
        crossrange_m: y[CROSS],
        booster: None,
        ..planar::from_state(t, &y6, start)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(sets: &[&str]) -> MissionSpec {
        let overrides: Vec<crate::scenario::Override> =
            sets.iter().filter_map(|s| s.parse().ok()).collect();
        assert_eq!(overrides.len(), sets.len(), "{sets:?}");
        match crate::scenario::load_str(
            include_str!("../../../../scenarios/sara.toml"),
            "scenarios/sara.toml",
            &overrides,
        ) {
            Ok(s) => s.spec,
            Err(e) => panic!("{e}"),
        }
    }

    /// The right-hand side's multiplications by 1/m, 1/J, 1/r and its division-free riser
    /// force −½ ρ (C_D S) V_a v_a against the planar model's equations
    /// ([`PlanarModel::derivatives_from`] with the diagnostics) and riser forces −T ê,
    /// T = ½ ρ V_a² (C_D S), ê = v_a / V_a, at states across the descent envelope.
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

    #[test]
    fn keep_active_moves_the_active_entries_to_the_front_in_order() {
        let mut v = ["a", "b", "c", "d", "e"];
        assert_eq!(keep_active(&mut v, &[false, true, false, true, true]), 3);
        assert_eq!(&v[..3], &["b", "d", "e"]);
        let mut w = [1, 2, 3];
        assert_eq!(keep_active(&mut w, &[true, true, true]), 3);
        assert_eq!(w, [1, 2, 3]);
        assert_eq!(keep_active(&mut w, &[false, false, false]), 0);
    }

    #[test]
    fn right_hand_side_matches_the_planar_equations_with_riser_drag_to_rounding() {
        let wind = "environment.wind={ model = \"power_law\", reference_speed_m_s = 8, reference_height_m = 10, direction_deg = 30 }";
        let cases: [&[&str]; 4] = [
            &[],
            &["environment.earth_shape=\"flat\"", wind],
            &[wind, "environment.gravity=\"constant\""],
            &["descent.platform_aero=false"],
        ];
        for sets in cases {
            let spec = spec(sets);
            let aero_on = spec.descent.as_ref().map(|d| d.platform_aero) == Some(PlatformAero::On);
            let no_aero = Aerodynamics {
                model: StaticModel::Linear(Linear {
                    normal_slope_per_rad: 0.0,
                    cp_behind_cg_m: 0.0,
                    reference_length_m: 1.0,
                    axial_vs_mach: vec![(0.0, 0.0)],
                }),
                damping: PitchDamping::None,
                activation_altitude_m: f64::NEG_INFINITY,
            };
            let aero = if aero_on {
                spec.aero.as_ref().unwrap_or(&no_aero)
            } else {
                &no_aero
            };
            let p = &spec.platform;
            let model = Model {
                planar: PlanarModel {
                    environment: &spec.environment,
                    platform: p,
                    aero,
                    ground_altitude_m: 0.0,
                },
                aero_on,
                mass_kg: p.mass_kg,
                inertia_kg_m2: p.pitch_inertia_kg_m2,
                inv_mass_1_kg: 1.0 / p.mass_kg,
                inv_inertia_1_kg_m2: 1.0 / p.pitch_inertia_kg_m2,
            };
            let mut seg = Segment {
                n: 2,
                ..Segment::default()
            };
            seg.chutes[0] = Active {
                r_axial_m: -0.9,
                r_normal_m: 0.05,
                area0_m2: 2.2,
                area1_m2: 2.2,
                t_cut: f64::INFINITY,
                ..Active::default()
            };
            seg.chutes[1] = Active {
                r_axial_m: -1.0,
                r_normal_m: -0.02,
                area0_m2: 32.0,
                area1_m2: 32.0,
                fill1_s: 2.0,
                exponent: 2.0,
                t_cut: f64::INFINITY,
                ..Active::default()
            };
            for i in 0..60 {
                let k = i as f64;
                let y = [
                    10.0 * k,
                    50.0 + 110.0 * k,
                    12.0 * (0.7 * k).sin(),
                    -12.0 - 2.0 * k,
                    -1.35 - 0.01 * k,
                    0.4 * (1.3 * k).cos(),
                    3.0 * k,
                    4.0 * (0.3 * k).sin(),
                ];
                let t = 0.05 * k;
                let mut dy = [0.0; STATE_LEN];
                model.derivatives(t, &y, &seg, &mut dy);

                let mut y6 = [0.0; planar::N];
                y6.copy_from_slice(&y[..planar::N]);
                let d = model.planar.diagnostics(&y6);
                let rho = if aero_on {
                    d.density_kg_m3
                } else {
                    spec.environment.atmosphere.density_kg_m3(y[idx::H])
                };
                let w = model.planar.wind_m_s(y[idx::H]);
                let (st, ct) = y[idx::THETA].sin_cos();
                let (mut loads, mut drag_sum) = (Loads::default(), 0.0);
                for c in &seg.chutes[..seg.n] {
                    let rx = c.r_axial_m * ct - c.r_normal_m * st;
                    let rz = c.r_axial_m * st + c.r_normal_m * ct;
                    let vax = y[idx::U] - y[idx::OMEGA] * rz - w[0];
                    let vaz = y[idx::W] + y[idx::OMEGA] * rx;
                    let va = vax.hypot(vaz);
                    let (ex, ez) = (vax / va, vaz / va);
                    let tension = 0.5 * rho * va * va * c.area(t).0;
                    drag_sum += tension;
                    loads.force_x_n -= tension * ex;
                    loads.force_z_n -= tension * ez;
                    loads.moment_n_m -= tension * (rx * ez - rz * ex);
                }
                let mut d6 = [0.0; planar::N];
                model.planar.derivatives_from(&y6, &d, loads, &mut d6);
                let (ct_a, st_a) = (d.alpha_rad.cos(), d.alpha_rad.sin());
                // platform drag along the relative wind from its axial and normal forces
                let platform_drag = d.axial_force_n * ct_a + d.normal_force_n * st_a;
                let cross = -(platform_drag + drag_sum) * (y[CROSS_V] - w[1])
                    / (d.airspeed_m_s * p.mass_kg);
                let reference = [d6[0], d6[1], d6[2], d6[3], d6[4], d6[5], y[CROSS_V], cross];
                // rates scale: the largest acceleration term, so that a difference of
                // cancelling terms is judged against their size
                let scale = 1.0 + loads.force_x_n.abs().max(loads.force_z_n.abs()) / p.mass_kg;
                for (j, (a, b)) in dy.iter().zip(&reference).enumerate() {
                    let tol = 1e-12 * (b.abs() + if j >= 2 { scale } else { 0.0 });
                    assert!(
                        (a - b).abs() <= tol,
                        "{sets:?} state {i} component {j}: {a} vs {b} ({:e})",
                        (a - b).abs()
                    );
                }
            }
        }
    }
}
