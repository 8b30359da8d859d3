//! The paper's quantitative claims against sarasim run on the paper's own data (the presets of
//! [`super::figures`], the same runs `sarasim figures` plots). Where the paper has two readings
//! — its own equations as written and the physical model — the row is decided on the paper's
//! own equations (it is their claim) and the value names both. Values read off the paper's
//! figures are taken as ±5 % unless a row says otherwise.
//!
//! A claim outside its tolerance is `not reproducible` when the paper's data cannot give it for
//! a reason worked out in docs/validation.md (the one-line reason is in the row).

use super::figures::{self, EntryCase, Fig3, Fig6, load};
use super::{Check, Kind, row};
use crate::history::History;
use crate::mission;
use crate::phase::{PhaseName, PhaseResult, microgravity};

const SEPARATION: &str = "Separation (paper §3, Fig 3)";
const RESTRAINER: &str = "Restrainer (paper §4, Fig 4)";
const COAST: &str = "Coast and microgravity (paper §5, Fig 6)";
const ENTRY: &str = "Entry (paper §6, Fig 7)";
const STABILIZATION: &str = "Stabilisation (paper §7, Figs 8-9)";
const DESCENT: &str = "Descent (paper §8, Fig 10)";

/// Index of the paper's separation model in [`figures::SEPARATION_MODELS`].
const PAPER_MODEL: usize = 1;
const PIN_STOP: usize = 0;

fn within(value: f64, reference: f64, rel: f64) -> bool {
    (value / reference - 1.0).abs() <= rel
}

pub(super) fn checks(out: &mut Vec<Check>) {
    match figures::fig3() {
        Ok(f) => fig3_rows(out, &f),
        Err(e) => out.push(row::error(
            "paper.fig3",
            Kind::Paper,
            SEPARATION,
            "Fig 3 sweep",
            "0.114 rad/s at 30-40 mm",
            e,
        )),
    }
    state_consistency_row(out);
    let claims = restrainer_rows(out);
    eq12_rows(out, &claims);
    match figures::fig6() {
        Ok(f) => fig6_rows(out, &f),
        Err(e) => out.push(row::error(
            "paper.fig6",
            Kind::Paper,
            COAST,
            "Fig 6 sweep",
            "thresholds 0.25° and 0.9°",
            e,
        )),
    }
    apogee_row(out);
    match figures::entry_cases("fig7") {
        Ok(c) => fig7_rows(out, &c),
        Err(e) => out.push(row::error(
            "paper.fig7",
            Kind::Paper,
            ENTRY,
            "Fig 7 runs",
            "25-30 s, 10-90°",
            e,
        )),
    }
    match figures::entry_cases("fig8") {
        Ok(c) => fig8_9_rows(out, &c),
        Err(e) => out.push(row::error(
            "paper.fig8",
            Kind::Paper,
            STABILIZATION,
            "Figs 8-9 runs",
            "60 s, 10°, 5 g",
            e,
        )),
    }
    match figures::fig10() {
        Ok(d) => fig10_rows(out, &d),
        Err(e) => out.push(row::error(
            "paper.fig10",
            Kind::Paper,
            DESCENT,
            "Fig 10 run",
            "45 m/s after 27 s; 10-12 m/s",
            e,
        )),
    }
}

fn fig3_rows(out: &mut Vec<Check>, f: &Fig3) {
    let (x_paper, w_paper) = f.peak(PAPER_MODEL);
    let (x_pin, w_pin) = f.peak(PIN_STOP);
    out.push(row::paper(
        "paper.fig3.peak_rate",
        SEPARATION,
        "largest platform rate after separation (Fig 3)",
        "ω_p = 0.114 rad/s",
        format!("{w_paper:.4} rad/s (eqs 1-9); pin-stop {w_pin:.4}"),
        "±5 %",
        within(w_paper, 0.114, 0.05),
        Some(
            "the pin stop limits the springs' push; the paper's linear springs keep pushing to x_m",
        ),
    ));
    out.push(row::paper(
        "paper.fig3.peak_offset",
        SEPARATION,
        "the rate is largest for x0 = 30-40 mm (skew 1.7-2.3°)",
        "x0 = 30-40 mm",
        format!("{x_paper:.0} mm (eqs 1-9); pin-stop {x_pin:.0} mm"),
        "30-40 mm ± 1 mm (sweep step)",
        (29.0..=41.0).contains(&x_paper),
        Some(
            "eqs 1-9 with the paper's data peak at 43 mm (2 % above their 40 mm value); the \
             pin-stop model peaks at 34 mm but lower",
        ),
    ));
    out.push(decrease_row(f));
}

/// The steps of the Fig 3 sweep past 40 mm over which |ω_p| of model `k` does not fall:
/// (from, to) offsets in mm and the relative rise.
fn rises_past_40_mm(f: &Fig3, k: usize) -> Vec<(f64, f64, f64)> {
    let w = &f.omega_p_rad_s[k];
    f.offsets_mm
        .windows(2)
        .zip(w.windows(2))
        .filter(|(x, _)| x[0] >= 40.0)
        .filter(|(_, w)| w[1].abs() > w[0].abs())
        .map(|(x, w)| (x[0], x[1], w[1].abs() / w[0].abs() - 1.0))
        .collect()
}

/// |ω_p| of model `k` at the sweep point `x_mm` (the sweep's offsets are whole millimetres).
fn abs_rate_at(f: &Fig3, k: usize, x_mm: f64) -> f64 {
    f.offsets_mm
        .iter()
        .position(|&o| (o - x_mm).abs() < 1e-9)
        .map_or(f64::NAN, |i| f.omega_p_rad_s[k][i].abs())
}

/// "For x0 > 40 mm the platform rotation decreases" (section 3): |ω_p| must fall over every
/// step of the sweep from 40 to 60 mm, not only between its ends.
fn decrease_row(f: &Fig3) -> Check {
    let describe = |k: usize| -> String {
        let w = |x: f64| abs_rate_at(f, k, x);
        let rises = rises_past_40_mm(f, k);
        let rise_text = match (rises.first(), rises.last()) {
            (Some(&(a, _, _)), Some(&(_, b, _))) => {
                let worst = rises.iter().map(|r| r.2).fold(0.0, f64::max);
                format!(
                    "rising over {a:.0}-{b:.0} mm (up to +{:.1} % a step)",
                    worst * 100.0
                )
            }
            _ => "falling at every step".to_owned(),
        };
        // The offset from which the springs give no rotation at all (to the sweep's end).
        let zero_from = f
            .offsets_mm
            .iter()
            .zip(&f.omega_p_rad_s[k])
            .rev()
            .take_while(|&(&x, w)| x >= 40.0 && *w == 0.0)
            .last()
            .map(|(x, _)| format!(", 0 from {x:.0} mm"))
            .unwrap_or_default();
        format!("{:.4} → {:.4}, {rise_text}{zero_from}", w(40.0), w(60.0))
    };
    let rises = rises_past_40_mm(f, PAPER_MODEL);
    let (x_peak, w_peak) = f.peak(PAPER_MODEL);
    let w40 = abs_rate_at(f, PAPER_MODEL, 40.0);
    // A rise past 40 mm is explained when it is the climb to the peak of the row above.
    let reason = (x_peak > 40.0 && rises.iter().all(|r| r.1 <= x_peak)).then(|| {
        format!(
            "eqs 1-9 with the paper's data rise by {:.1} % from 40 mm to their peak at \
             {x_peak:.0} mm (the row above) before they fall",
            (w_peak / w40 - 1.0) * 100.0
        )
    });
    row::paper(
        "paper.fig3.decrease",
        SEPARATION,
        "the rate decreases for x0 > 40 mm",
        "|ω_p| falls at every step from 40 to 60 mm",
        format!(
            "|ω_p| 40 → 60 mm, rad/s: {} (eqs 1-9); {} (pin-stop)",
            describe(PAPER_MODEL),
            describe(PIN_STOP)
        ),
        "every 1 mm step of the sweep",
        rises.is_empty(),
        reason.as_deref(),
    )
}

/// The paper's RESTR initial conditions (section 4) as one separated state: equal and
/// opposite momenta (no external force during the separation).
fn state_consistency_row(out: &mut Vec<Check>) {
    let (m_p, m_b, v_p, v_b) = (215.0, 178.5, 0.3, 0.32);
    let (p_p, p_b) = (m_p * v_p, m_b * v_b);
    out.push(row::paper(
        "paper.sec4.momentum_balance",
        RESTRAINER,
        "SEPAR's output (section 4: v_p = 0.3, v_b = 0.32 m/s) is a separated state: m_p v_p = m_b v_b",
        format!("{p_p:.1} = {p_b:.1} kg m/s"),
        format!("{:.1} % apart", (p_p / p_b - 1.0) * 100.0),
        "1 %",
        within(p_p, p_b, 0.01),
        Some("the paper's list is not one state: its momenta differ by 13 % (its angular momenta by 3 %)"),
    ));
}

/// Where the paper's Fig 4 claim is read: the end of the climb "from 125 to 140 km".
const RESTRAINER_END_ALTITUDE_M: f64 = 140e3;

/// The value of `column` where the platform first climbs through `altitude_m`, linearly
/// interpolated between history rows; `None` if the history never gets there.
fn value_at_altitude(h: &History, column: &str, altitude_m: f64) -> Option<f64> {
    let (i, j) = (h.column_index("altitude_m")?, h.column_index(column)?);
    let mut prev: Option<&[f64]> = None;
    for r in h.rows() {
        if r[i] >= altitude_m {
            return Some(match prev {
                Some(p) if r[i] > p[i] => {
                    p[j] + (r[j] - p[j]) * (altitude_m - p[i]) / (r[i] - p[i])
                }
                _ => r[j],
            });
        }
        prev = Some(r);
    }
    None
}

/// One restrainer claim's runs, read at 140 km.
struct RestrainerClaim {
    /// F_R, N; one of the two the rows run, 10 N or 40 N.
    force_n: u32,
    /// |ω_p| of eqs 10-11 at 140 km, rad/s.
    paper_rad_s: f64,
    /// |ω_p| of the tether at 140 km, rad/s (NaN if the run never got there).
    tether_rad_s: f64,
    l_m: f64,
}

/// The energy and pendulum facts of eqs 10-11 from the preset's section 4 state: why the cord
/// cannot tear through and why |ω_p| swings instead of decaying.
fn restrainer_reason(spec: &mission::MissionSpec) -> Option<String> {
    let r = spec.restrainer()?;
    let rel = &r.initial.as_ref()?.relative;
    let (m_p, m_b) = (spec.platform.mass_kg, spec.booster.as_ref()?.mass_kg);
    let mu = m_p * m_b / (m_p + m_b);
    let v_rel = rel.v_p_m_s - rel.v_b_m_s;
    let kinetic_j = 0.5 * mu * v_rel * v_rel;
    let work_j = r.force_n * r.tear_length_m;
    // ½ J ω² + F_R l_R (1 − cos α) is conserved by eq 11: |ω_p| is largest at α = 0.
    let omega_max = (rel.omega_p_rad_s.powi(2)
        + 2.0 * work_j / spec.platform.pitch_inertia_kg_m2 * (1.0 - rel.alpha_p_rad.cos()))
    .sqrt();
    (work_j > kinetic_j).then(|| {
        format!(
            "the cord cannot tear through: F_R l_R = {work_j:.0} J exceeds the {kinetic_j:.1} J \
             of relative motion, and eq 11 is a pendulum (|ω_p| swings between 0 and \
             {omega_max:.3} rad/s), so the rate left is wherever the swing is when the cord stops"
        )
    })
}

fn restrainer_rows(out: &mut Vec<Check>) -> Vec<RestrainerClaim> {
    let run = |model: &str, force: u32| -> Result<(mission::MissionSpec, PhaseResult), String> {
        let spec = load(
            "fig4",
            &[
                ("restrainer.model", format!("\"{model}\"")),
                ("restrainer.force_n", format!("{force}.0")),
            ],
        )
        .map_err(|e| e.to_string())?;
        let r =
            mission::run_phase(&spec, PhaseName::Restrainer, None).map_err(|e| e.to_string())?;
        Ok((spec, r))
    };
    let mut claims = Vec::new();
    for (id, claim, force, target) in [
        (
            "paper.fig4.restrainer_10n",
            "restrainer F_R = 10 N, l_R = 10 m: ω_p 0.114 → 0.0153 rad/s from 125 to 140 km (Fig 4)",
            10,
            0.0153,
        ),
        (
            "paper.sec5.restrainer_40n",
            "restrainer F_R = 40 N: ω_p ≈ 0.005 rad/s (section 5)",
            40,
            0.005,
        ),
    ] {
        match (run("paper", force), run("tether", force)) {
            (Ok((spec, p)), Ok((_, t))) => {
                let g = |r: &PhaseResult, k: &str| r.summary.get(k).unwrap_or(f64::NAN);
                let alt_end = g(&p, "altitude_end_m");
                // Past the point where the cord stops the rate is constant (no torque in vacuum).
                let w =
                    value_at_altitude(&p.history, "pitch_rate_rad_s", RESTRAINER_END_ALTITUDE_M)
                        .unwrap_or_else(|| g(&p, "pitch_rate_end_rad_s"))
                        .abs();
                let w_t =
                    value_at_altitude(&t.history, "pitch_rate_rad_s", RESTRAINER_END_ALTITUDE_M)
                        .map_or(f64::NAN, f64::abs);
                let tear_length = spec.restrainer().map_or(f64::NAN, |r| r.tear_length_m);
                let tether_end = if g(&t, "torn_length_m") < tear_length {
                    format!("not released after {:.0} s", g(&t, "duration_s"))
                } else {
                    format!("released at {:.1} km", g(&t, "altitude_end_m") / 1e3)
                };
                let paper_text = if alt_end < RESTRAINER_END_ALTITUDE_M {
                    format!(
                        "{w:.4} rad/s at 140 km (constant once the cord stops tearing at \
                         {:.1} km)",
                        alt_end / 1e3
                    )
                } else {
                    format!("{w:.4} rad/s at 140 km")
                };
                let reason = restrainer_reason(&spec);
                out.push(row::paper(
                    id,
                    RESTRAINER,
                    claim,
                    format!("{target} rad/s"),
                    format!(
                        "eqs 10-11: {paper_text}; tether: {w_t:.4} rad/s at 140 km ({tether_end})"
                    ),
                    "±10 %",
                    within(w, target, 0.1),
                    reason.as_deref(),
                ));
                claims.push(RestrainerClaim {
                    force_n: force,
                    paper_rad_s: w,
                    tether_rad_s: w_t,
                    l_m: spec.platform.experiment_distance_m,
                });
            }
            (Err(e), _) | (_, Err(e)) => out.push(row::error(
                id,
                Kind::Paper,
                RESTRAINER,
                claim,
                format!("{target} rad/s"),
                e,
            )),
        }
    }
    claims
}

/// Eq 12 on the rates the restrainer rows compute (the chain eqs 10-11 → eq 12), not on the
/// paper's own rates: those only check the arithmetic, which the value also shows.
fn eq12_rows(out: &mut Vec<Check>, claims: &[RestrainerClaim]) {
    for (id, claim, force, omega, target) in [
        (
            "paper.sec5.g_m_restrained",
            "with the restrainer G_m = 1e-5 (for ω_p = 0.0153 rad/s; eq 12, l_m = 0.4 m)",
            10,
            0.0153,
            1e-5,
        ),
        (
            "paper.sec5.g_m_40n",
            "with F_R = 40 N (ω_p ≈ 0.005 rad/s) G_m ≈ 1e-6 (eq 12)",
            40,
            0.005,
            1e-6,
        ),
    ] {
        let Some(c) = claims.iter().find(|c| c.force_n == force) else {
            out.push(row::error(
                id,
                Kind::Paper,
                COAST,
                claim,
                format!("{target:.0e}"),
                "the restrainer run failed (row above)",
            ));
            continue;
        };
        let g = microgravity::g_m(c.l_m, c.paper_rad_s);
        let reason = format!(
            "eqs 10-11 leave {:.4} rad/s at 140 km, not {omega} (the restrainer row above); \
             eq 12 itself holds: {omega} rad/s gives {:.2e}",
            c.paper_rad_s,
            microgravity::g_m(c.l_m, omega)
        );
        out.push(row::paper(
            id,
            COAST,
            claim,
            format!("{target:.0e}"),
            format!(
                "{g:.3e} from the eqs 10-11 rate {:.4} rad/s; tether {:.3e} ({:.4} rad/s); the \
                 paper's {omega} rad/s: {:.3e}",
                c.paper_rad_s,
                microgravity::g_m(c.l_m, c.tether_rad_s),
                c.tether_rad_s,
                microgravity::g_m(c.l_m, omega)
            ),
            "±10 % (a round number)",
            within(g, target, 0.1),
            Some(&reason),
        ));
    }
}

fn fig6_rows(out: &mut Vec<Check>, f: &Fig6) {
    for (id, claim, level, target) in [
        (
            "paper.fig6.threshold_1e-5",
            "without restrainer, G_m < 1e-5 needs α0 < 0.25° (Fig 6)",
            1e-5,
            0.25,
        ),
        (
            "paper.fig6.threshold_1e-4",
            "without restrainer, G_m < 1e-4 needs α0 < 0.9° (Fig 6)",
            1e-4,
            0.9,
        ),
    ] {
        let a = f.threshold_deg(PAPER_MODEL, level);
        out.push(row::paper(
            id,
            COAST,
            claim,
            format!("α0 = {target}°"),
            format!(
                "{a:.2}° (eqs 1-9); pin-stop {:.2}°",
                f.threshold_deg(PIN_STOP, level)
            ),
            "±5 % (read off the figure)",
            within(a, target, 0.05),
            Some(
                "at small skews ω_p ∝ α0, so G_m ∝ α0² and the 1e-5 and 1e-4 thresholds must be \
                 √10 apart: the paper's 0.9° implies 0.28°, not 0.25° (most likely a reading of \
                 its log-scale figure)",
            ),
        ));
    }
    let g = f.at_deg(PAPER_MODEL, 2.0);
    out.push(row::paper(
        "paper.fig6.two_degrees",
        COAST,
        "α0 ≈ 2° gives G_m > 0.4e-3 (Fig 6)",
        "> 4e-4",
        format!(
            "{g:.2e} (eqs 1-9); pin-stop {:.2e}",
            f.at_deg(PIN_STOP, 2.0)
        ),
        "lower bound",
        g > 4e-4,
        None,
    ));
}

fn apogee_row(out: &mut Vec<Check>) {
    let claim =
        "separation at 125 km, 1544.5 m/s, 80° (the presets' 1999 design) reaches about 250 km";
    let r = load("fig6", &[])
        .map_err(|e| e.to_string())
        .and_then(|spec| {
            mission::run(&spec, &[PhaseName::Separation, PhaseName::Coast])
                .map_err(|e| e.to_string())
        });
    match r {
        Ok(r) => {
            let apogee = r
                .phase(PhaseName::Coast)
                .and_then(|c| c.summary.get("apogee_m"))
                .unwrap_or(f64::NAN);
            out.push(row::not_a_claim(
                "paper.sec2.apogee",
                COAST,
                claim,
                "none (the paper gives neither an apogee nor a separation speed)",
                format!("{:.2} km", apogee / 1e3),
                "the presets' 1544.5 m/s was chosen so that this separation reaches 250 km, so \
                 the apogee restates an input; the coast itself is checked by the analytic \
                 vacuum-apogee row",
            ));
        }
        Err(e) => out.push(row::error(
            "paper.sec2.apogee",
            Kind::Paper,
            COAST,
            claim,
            "≈ 250 km",
            e,
        )),
    }
}

fn summary_values(cases: &[EntryCase], f: impl Fn(&EntryCase) -> f64) -> Vec<f64> {
    cases.iter().map(f).collect()
}

fn list(values: &[f64], digits: usize, unit: &str) -> String {
    values
        .iter()
        .zip(figures::ENTRY_AOA_DEG)
        .map(|(v, a)| format!("{v:.digits$}{unit} ({a:.0}°)"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn fig7_rows(out: &mut Vec<Check>, cases: &[EntryCase]) {
    let first_zero = summary_values(cases, |c| {
        c.entry
            .summary
            .get("time_first_aoa_zero_s")
            .unwrap_or(f64::NAN)
    });
    let ok = first_zero.iter().all(|t| t.is_finite() && *t <= 30.0);
    out.push(row::paper(
        "paper.fig7.capture_time",
        ENTRY,
        "from 96 km the rotation becomes an oscillation within 25-30 s at most (Fig 7)",
        "≤ 25-30 s",
        format!("first α = 0 after {}", list(&first_zero, 1, " s")),
        "≤ 30 s",
        ok,
        None,
    ));
    out.push(fig7_amplitude_row(cases));
}

/// "The oscillation amplitude has values from 10° up to 90°" (section 6, Fig 7): the smallest
/// amplitude over the figure's span (the amplitudes at 50 km) and the largest (the first swings)
/// must reach the two ends, each within ±10 % (round numbers of the text).
fn fig7_amplitude_row(cases: &[EntryCase]) -> Check {
    let get = |k: &'static str| {
        summary_values(cases, move |c| c.entry.summary.get(k).unwrap_or(f64::NAN))
    };
    let at_50 = get("aoa_amplitude_end_deg");
    let first = get("aoa_first_swing_deg");
    let smallest = at_50.iter().chain(&first).copied().fold(f64::NAN, f64::min);
    let largest = at_50.iter().chain(&first).copied().fold(f64::NAN, f64::max);
    let low_ok = within(smallest, 10.0, 0.1);
    let high_ok = within(largest, 90.0, 0.1);
    let all_finite = at_50.iter().chain(&first).all(|a| a.is_finite());
    let missed = match (low_ok, high_ok) {
        (false, false) => format!("neither end: {smallest:.1}° to {largest:.1}°"),
        (false, true) => format!("no case comes below {smallest:.1}° by 50 km"),
        _ => format!("no case swings beyond {largest:.1}°"),
    };
    let reason = format!(
        "{missed}; the amplitudes are set by C_m(α) at large angles, which the paper does not \
         give (Krasnov's method); the presets extend eq 17 as C_m ∝ sin α"
    );
    row::paper(
        "paper.fig7.amplitude",
        ENTRY,
        "the oscillation amplitude is 10-90°, depending on the initial angle of attack (Fig 7)",
        "from 10° up to 90°",
        format!(
            "first swing {}; at 50 km {}",
            list(&first, 1, "°"),
            list(&at_50, 1, "°")
        ),
        "smallest 10° ± 10 %, largest 90° ± 10 %",
        all_finite && low_ok && high_ok,
        all_finite.then_some(reason.as_str()),
    )
}

fn fig8_9_rows(out: &mut Vec<Check>, cases: &[EntryCase]) {
    let stab = |k: &'static str| {
        move |c: &EntryCase| {
            c.stabilization
                .as_ref()
                .and_then(|s| s.summary.get(k))
                .unwrap_or(f64::NAN)
        }
    };
    let settling = summary_values(cases, stab("settling_time_s"));
    out.push(row::paper(
        "paper.fig8.settling",
        STABILIZATION,
        "with |dm_z/dΩ| = 0.1 the stabilisation takes at most 60 s (Fig 8; amplitude below 10°)",
        "≤ 60 s",
        list(&settling, 1, " s"),
        "≤ 60 s",
        settling.iter().all(|t| t.is_finite() && *t <= 60.0),
        None,
    ));
    let aoa = summary_values(cases, stab("aoa_amplitude_end_deg"));
    out.push(row::paper(
        "paper.sec7.aoa_at_deployment",
        STABILIZATION,
        "at parachute deployment (6 km) the angle of attack is at most 10° (section 7)",
        "≤ 10°",
        format!("amplitude {}", list(&aoa, 2, "°")),
        "≤ 10°",
        aoa.iter().all(|a| a.is_finite() && *a <= 10.0),
        None,
    ));
    let lateral = summary_values(cases, stab("max_lateral_g"));
    let largest = lateral.iter().copied().fold(f64::NAN, f64::max);
    out.push(row::paper(
        "paper.fig9.lateral_load",
        STABILIZATION,
        "large angles of attack at the maximum dynamic pressure give G_l > 5 g (Fig 9, eq 21)",
        "> 5 g",
        format!("largest |G_l| {}", list(&lateral, 2, " g")),
        "largest case > 5 g",
        largest > 5.0,
        None,
    ));
    let v6 = summary_values(cases, stab("velocity_end_m_s"));
    // The speed at 6 km is the subsonic terminal speed, set by the platform's subsonic C_A0,
    // which the paper does not give: the presets' value was chosen from this very claim.
    let c_a0 = load("fig8", &[])
        .ok()
        .and_then(|spec| spec.aero)
        .map_or(f64::NAN, |a| a.coefficients(0.0, 0.3).drag(0.0));
    let inside = v6.iter().all(|v| (120.0..=140.0).contains(v));
    out.push(row::paper(
        "paper.sec2.velocity_6km",
        STABILIZATION,
        "at 6 km the platform flies at about 120-140 m/s (section 2)",
        "120-140 m/s",
        format!(
            "{} (inside: {}), with the presets' subsonic C_A0 = {c_a0:.2}",
            list(&v6, 1, " m/s"),
            if inside { "yes" } else { "no" }
        ),
        "inside 120-140 m/s",
        false,
        Some(
            "the paper gives no subsonic drag for the platform: the presets' C_A0 was chosen so \
             that the speed at 6 km lands in 120-140 m/s, so the value restates that input",
        ),
    ));
}

/// The value of `column` at `t` seconds after the start of the history, linearly interpolated.
fn value_at(h: &History, column: &str, t: f64) -> f64 {
    let (Some(i), Some(j)) = (h.column_index("t_s"), h.column_index(column)) else {
        return f64::NAN;
    };
    let t0 = h.row(0).map_or(f64::NAN, |r| r[i]);
    let mut prev: Option<&[f64]> = None;
    for r in h.rows() {
        if r[i] - t0 >= t {
            return match prev {
                Some(p) if r[i] > p[i] => p[j] + (r[j] - p[j]) * (t0 + t - p[i]) / (r[i] - p[i]),
                _ => r[j],
            };
        }
        prev = Some(r);
    }
    f64::NAN
}

fn fig10_rows(out: &mut Vec<Check>, d: &PhaseResult) {
    let g = |k: &str| d.summary.get(k).unwrap_or(f64::NAN);
    let v27 = value_at(&d.history, "velocity_m_s", 27.0);
    out.push(row::paper(
        "paper.fig10.drag_chute",
        DESCENT,
        "with the drag parachute the platform slows to 45 m/s in 27 s (Fig 10)",
        "45 m/s at 27 s",
        format!(
            "{v27:.1} m/s at 27 s; {:.1} m/s when the main deploys at 4.5 km after {:.1} s",
            g("velocity_at_main_open_m_s"),
            g("time_main_open_s")
        ),
        "±5 %",
        within(v27, 45.0, 0.05),
        None,
    ));
    let v = g("velocity_splashdown_m_s");
    out.push(row::paper(
        "paper.fig10.main_chute",
        DESCENT,
        "after the main parachute opens at 4.5 km the speed falls to 10-12 m/s (Fig 10)",
        "10-12 m/s",
        format!("{v:.2} m/s at splashdown"),
        "inside 10-12 m/s",
        (10.0..=12.0).contains(&v),
        None,
    ));
    out.push(fig10_settling_row(d));
}

/// "The time of the system stabilization is not more than 5 s" (section 8), which the paper
/// ties to the small angle of attack at the drag chute's deployment: counted from there. After
/// the main opens |α| stays inside the band, so a time counted from the main is 0 whatever the
/// model; the value shows it, with the largest |α| after the main.
fn fig10_settling_row(d: &PhaseResult) -> Check {
    let g = |k: &str| d.summary.get(k).unwrap_or(f64::NAN);
    let from_start = g("aoa_settling_time_from_start_s");
    let t_main = g("time_main_open_s");
    let h = &d.history;
    let max_after_main = match (h.column_index("t_s"), h.column_index("aoa_deg")) {
        (Some(i), Some(j)) => {
            let t0 = h.row(0).map_or(f64::NAN, |r| r[i]);
            h.rows()
                .filter(|r| r[i] - t0 >= t_main)
                .map(|r| r[j].abs())
                .fold(f64::NAN, f64::max)
        }
        _ => f64::NAN,
    };
    let reason = format!(
        "from α0 = 10° at the drag chute's deployment |α| enters the 2° band for good after \
         {from_start:.1} s: the swing's damping grows with the riser attachment's distance behind \
         the CG, which the paper does not give (nor the riser or the canopy's dynamics)"
    );
    row::paper(
        "paper.sec8.stabilisation",
        DESCENT,
        "the platform-parachute system stabilises within 5 s (section 8)",
        "≤ 5 s",
        format!(
            "{from_start:.1} s from the drag chute's deployment (|α| < 2°); after the main opens \
             |α| ≤ {max_after_main:.2}° (so {:.1} s counted from there, by construction)",
            g("aoa_settling_time_s")
        ),
        "≤ 5 s (from the drag chute's deployment at α0 = 10°)",
        from_start.is_finite() && from_start <= 5.0,
        from_start.is_finite().then_some(reason.as_str()),
    )
}

#[cfg(test)]
mod tests;
