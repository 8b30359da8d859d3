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
use crate::phase::{PhaseName, PhaseResult, microgravity, restrainer};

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
    restrainer_rows(out);
    eq12_rows(out);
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
    let decreasing = (0..2).all(|k| f.omega_p_rad_s[k][60].abs() < f.omega_p_rad_s[k][40].abs());
    out.push(row::paper(
        "paper.fig3.decrease",
        SEPARATION,
        "the rate decreases for x0 > 40 mm",
        "decreasing",
        format!(
            "|ω_p| 40 → 60 mm: {:.4} → {:.4} (eqs 1-9), {:.4} → {:.4} (pin-stop) rad/s",
            f.omega_p_rad_s[PAPER_MODEL][40].abs(),
            f.omega_p_rad_s[PAPER_MODEL][60].abs(),
            f.omega_p_rad_s[PIN_STOP][40].abs(),
            f.omega_p_rad_s[PIN_STOP][60].abs()
        ),
        "qualitative",
        decreasing,
        None,
    ));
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

fn restrainer_rows(out: &mut Vec<Check>) {
    let run = |model: &str, force: f64| -> Result<PhaseResult, String> {
        let spec = load(
            "fig4",
            &[
                ("restrainer.model", format!("\"{model}\"")),
                ("restrainer.force_n", format!("{force}")),
            ],
        )
        .map_err(|e| e.to_string())?;
        restrainer::run(&spec, None).map_err(|e| e.to_string())
    };
    let reason = "the cord cannot tear through: F_R l_R exceeds the 18.7 J of relative motion, \
                  and eq 11 is a pendulum (|ω_p| swings between 0 and 0.117 rad/s)";
    for (id, claim, force, target) in [
        (
            "paper.fig4.restrainer_10n",
            "restrainer F_R = 10 N, l_R = 10 m: ω_p 0.114 → 0.0153 rad/s from 125 to 140 km (Fig 4)",
            10.0,
            0.0153,
        ),
        (
            "paper.sec5.restrainer_40n",
            "restrainer F_R = 40 N: ω_p ≈ 0.005 rad/s (section 5)",
            40.0,
            0.005,
        ),
    ] {
        match (run("paper", force), run("tether", force)) {
            (Ok(p), Ok(t)) => {
                let g = |r: &PhaseResult, k: &str| r.summary.get(k).unwrap_or(f64::NAN);
                let w = g(&p, "pitch_rate_end_rad_s").abs();
                let alt = g(&p, "altitude_end_m") / 1e3;
                out.push(row::paper(
                    id,
                    RESTRAINER,
                    claim,
                    format!("{target} rad/s"),
                    format!(
                        "eqs 10-11: {w:.4} rad/s when the cord stops at {alt:.1} km; tether: {:.4} \
                         rad/s after {:.0} s, not released",
                        g(&t, "pitch_rate_end_rad_s").abs(),
                        g(&t, "duration_s")
                    ),
                    "±10 %",
                    within(w, target, 0.1) && alt <= 141.0,
                    Some(reason),
                ));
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
}

fn eq12_rows(out: &mut Vec<Check>) {
    let l_m = 0.4;
    for (id, claim, omega, target) in [
        (
            "paper.sec5.g_m_restrained",
            "with the restrainer G_m = 1e-5 for ω_p = 0.0153 rad/s (eq 12, l_m = 0.4 m)",
            0.0153,
            1e-5,
        ),
        (
            "paper.sec5.g_m_40n",
            "F_R = 40 N: ω_p ≈ 0.005 rad/s gives G_m ≈ 1e-6 (eq 12)",
            0.005,
            1e-6,
        ),
    ] {
        let g = microgravity::g_m(l_m, omega);
        out.push(row::paper(
            id,
            COAST,
            claim,
            format!("{target:.0e}"),
            format!("{g:.3e}"),
            "±10 % (a round number)",
            within(g, target, 0.1),
            None,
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
    let claim = "separation at 125 km, 1544.5 m/s, 80° (the 1999 design) reaches about 250 km";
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
            out.push(row::paper(
                "paper.sec2.apogee",
                COAST,
                claim,
                "≈ 250 km",
                format!("{:.2} km", apogee / 1e3),
                "±2 %",
                within(apogee, 250e3, 0.02),
                None,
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
    let amplitude = summary_values(cases, |c| {
        c.entry
            .summary
            .get("aoa_amplitude_end_deg")
            .unwrap_or(f64::NAN)
    });
    let ok = amplitude.iter().all(|a| (10.0..=90.0).contains(a));
    out.push(row::paper(
        "paper.fig7.amplitude",
        ENTRY,
        "the oscillation amplitude is 10-90°, depending on the initial angle of attack (Fig 7)",
        "10-90°",
        format!("at 50 km: {}", list(&amplitude, 1, "°")),
        "inside 10-90°",
        ok,
        None,
    ));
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
    out.push(row::paper(
        "paper.sec2.velocity_6km",
        STABILIZATION,
        "at 6 km the platform flies at about 120-140 m/s (section 2)",
        "120-140 m/s",
        list(&v6, 1, " m/s"),
        "inside 120-140 m/s",
        v6.iter().all(|v| (120.0..=140.0).contains(v)),
        None,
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
    let after_main = g("aoa_settling_time_s");
    out.push(row::paper(
        "paper.sec8.stabilisation",
        DESCENT,
        "the platform-parachute system stabilises within 5 s (section 8)",
        "≤ 5 s",
        format!(
            "{after_main:.1} s after the main opens; {:.1} s from the drag-chute deployment (|α| < 2°)",
            g("aoa_settling_time_from_start_s")
        ),
        "≤ 5 s (after the main opens)",
        after_main.is_finite() && after_main <= 5.0,
        None,
    ));
}
