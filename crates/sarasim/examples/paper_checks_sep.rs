//! The paper's claims of sections 3-5 (Figs 3, 4 and 6) against sarasim, from the bundled
//! `scenarios/sara.toml`: prints the numbers of `docs/validation.md` (separation, restrainer,
//! coast and microgravity).
//!
//! Run: `cargo run --release -p sarasim --example paper_checks_sep`

use sarasim::mission::{self, MissionSpec};
use sarasim::phase::{PhaseName, microgravity};
use sarasim::scenario::{Override, load_str};

const SARA: &str = include_str!("../../../scenarios/sara.toml");

fn load(overrides: &[(&str, String)]) -> MissionSpec {
    let o: Vec<Override> = overrides
        .iter()
        .map(|(k, v)| Override::new(k, v).expect("override syntax"))
        .collect();
    match load_str(SARA, "scenarios/sara.toml", &o) {
        Ok(s) => s.spec,
        Err(e) => panic!("scenario: {e}"),
    }
}

fn sep_spec(model: &str, offset_mm: f64) -> MissionSpec {
    load(&[
        ("separation.model", format!("\"{model}\"")),
        ("separation.offset_mm", format!("{offset_mm}")),
    ])
}

/// (ω_p, ω_b, v_rel, α_p, α_b, duration, springs in contact) at the end of the separation.
fn separate(model: &str, offset_mm: f64) -> [f64; 7] {
    let spec = sep_spec(model, offset_mm);
    let r = sarasim::mission::run_phase(&spec, sarasim::phase::PhaseName::Separation, None)
        .expect("separation");
    let g = |k: &str| r.summary.get(k).unwrap_or(f64::NAN);
    [
        g("pitch_rate_end_rad_s"),
        g("booster_pitch_rate_end_rad_s"),
        g("relative_velocity_m_s"),
        g("platform_tilt_end_deg").to_radians(),
        g("booster_tilt_end_deg").to_radians(),
        g("duration_s"),
        g("springs_touched"),
    ]
}

/// The offset x0 (mm) at which |ω_p| reaches `omega` (bisection on [lo, hi], |ω_p| increasing).
fn offset_for_rate(model: &str, omega: f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if separate(model, mid)[0].abs() < omega {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn alpha0_deg(offset_mm: f64) -> f64 {
    (offset_mm * 1e-3 / (2.0 * 0.5)).asin().to_degrees()
}

fn main() {
    let l_m = load(&[]).platform.experiment_distance_m;
    println!("## Fig 3: platform rate after separation vs offset x0 (no restrainer)\n");
    println!(
        "| x0 mm | α0 deg | pin_stop ω_p rad/s | pin_stop ω_b | pin_stop v_rel m/s | pin_stop springs | paper ω_p rad/s | paper ω_b | paper v_rel m/s | paper α_p rad |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut best = [(0.0, 0.0); 2];
    for i in 0..=30 {
        let x0 = 2.0 * i as f64;
        let a = separate("pin_stop", x0);
        let b = separate("paper", x0);
        for (k, v) in [a[0], b[0]].iter().enumerate() {
            if v.abs() > best[k].1 {
                best[k] = (x0, v.abs());
            }
        }
        println!(
            "| {x0:.0} | {:.2} | {:+.4} | {:+.4} | {:.4} | {:.0} | {:+.4} | {:+.4} | {:.4} | {:+.4} |",
            alpha0_deg(x0),
            a[0],
            a[1],
            a[2],
            a[6],
            b[0],
            b[1],
            b[2],
            b[3]
        );
    }
    for (k, model) in ["pin_stop", "paper"].iter().enumerate() {
        // Refine the maximum on a 0.25 mm grid around the 2 mm one.
        let (x_best, _) = best[k];
        let mut fine = (x_best, 0.0);
        let mut x = (x_best - 2.0).max(0.0);
        while x <= (x_best + 2.0).min(60.0) + 1e-9 {
            let w = separate(model, x)[0].abs();
            if w > fine.1 {
                fine = (x, w);
            }
            x += 0.25;
        }
        println!(
            "\n{model}: max |ω_p| = {:.4} rad/s at x0 = {:.2} mm (α0 = {:.2}°); |ω_p| at 40/50/60 mm: {:.4} / {:.4} / {:.4}",
            fine.1,
            fine.0,
            alpha0_deg(fine.0),
            separate(model, 40.0)[0].abs(),
            separate(model, 50.0)[0].abs(),
            separate(model, 60.0)[0].abs()
        );
    }
    let p40 = separate("paper", 40.0);
    println!(
        "paper model at x0 = 40 mm: ω_p {:+.4}, ω_b {:+.4}, α_p {:+.4}, α_b {:+.4}, v_rel {:.4}, duration {:.4} s",
        p40[0], p40[1], p40[3], p40[4], p40[2], p40[5]
    );
    let s0 = separate("pin_stop", 0.0);
    println!(
        "x0 = 0: v_rel {:.4} m/s, duration {:.4} s (both models)",
        s0[2], s0[5]
    );

    println!("\n## Fig 4: restrainer (l_R = 10 m)\n");
    println!(
        "| start | restrainer | F_R N | ω_p start | ω_p end | min |ω_p| | torn m | duration s | altitude end km | end |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (start, sep_model, x0) in [
        ("paper §4 initial", "", 0.0),
        ("pin_stop, x0 = 35 mm", "pin_stop", 35.0),
        ("paper SEPAR, x0 = 40 mm", "paper", 40.0),
    ] {
        for model in ["paper", "tether"] {
            for f in [10.0, 40.0] {
                let mut o = vec![
                    ("restrainer.model", format!("\"{model}\"")),
                    ("restrainer.force_n", format!("{f}")),
                ];
                if !sep_model.is_empty() {
                    o.push(("separation.model", format!("\"{sep_model}\"")));
                    o.push(("separation.offset_mm", format!("{x0}")));
                }
                let spec = load(&o);
                let (w0, r) = if sep_model.is_empty() {
                    let r = sarasim::mission::run_phase(
                        &spec,
                        sarasim::phase::PhaseName::Restrainer,
                        None,
                    )
                    .expect("restrainer");
                    (0.114, r)
                } else {
                    let s = sarasim::mission::run_phase(
                        &spec,
                        sarasim::phase::PhaseName::Separation,
                        None,
                    )
                    .expect("separation");
                    let r = sarasim::mission::run_phase(
                        &spec,
                        sarasim::phase::PhaseName::Restrainer,
                        Some(&s.end),
                    )
                    .expect("restrainer");
                    (s.end.pitch_rate_rad_s, r)
                };
                let g = |k: &str| r.summary.get(k).unwrap_or(f64::NAN);
                let end = if r.warnings.iter().any(|w| w.contains("stopped tearing")) {
                    "stall"
                } else if r.warnings.iter().any(|w| w.contains("not released")) {
                    "not released"
                } else {
                    "released"
                };
                println!(
                    "| {start} | {model} | {f:.0} | {w0:+.4} | {:+.4} | {:.4} | {:.3} | {:.2} | {:.1} | {end} |",
                    g("pitch_rate_end_rad_s"),
                    g("min_abs_pitch_rate_rad_s"),
                    g("torn_length_m"),
                    g("duration_s"),
                    g("altitude_end_m") / 1e3
                );
            }
        }
    }
    // Energy available to tear the cord.
    let spec = load(&[]);
    let (m_p, m_b) = (
        spec.platform.mass_kg,
        spec.booster.as_ref().map_or(f64::NAN, |b| b.mass_kg),
    );
    let mu = m_p * m_b / (m_p + m_b);
    println!(
        "\nrelative kinetic energy ½ μ v_rel²: paper §4 initial (v_rel 0.62) {:.1} J; pin_stop x0 = 35 mm {:.1} J; paper SEPAR x0 = 40 mm {:.1} J; tearing needs F_R l_R = 100 J (10 N) / 400 J (40 N)",
        0.5 * mu * 0.62f64.powi(2),
        0.5 * mu * separate("pin_stop", 35.0)[2].powi(2),
        0.5 * mu * p40[2].powi(2)
    );

    println!("\n## Fig 6: microgravity G_m = l_m ω_p² / g (eq 12), l_m = {l_m} m\n");
    let w5 = (1e-5 * 9.80665 / l_m).sqrt();
    let w4 = (1e-4 * 9.80665 / l_m).sqrt();
    println!("rate for G_m = 1e-5: {w5:.5} rad/s; for 1e-4: {w4:.5} rad/s");
    for model in ["pin_stop", "paper"] {
        let x5 = offset_for_rate(model, w5, 0.0, 20.0);
        let x4 = offset_for_rate(model, w4, 0.0, 30.0);
        let x2 = 2.0 * 0.5 * 2f64.to_radians().sin() * 1e3;
        let w2 = separate(model, x2)[0];
        println!(
            "{model}: G_m < 1e-5 needs α0 < {:.3}° (x0 < {x5:.2} mm); G_m < 1e-4 needs α0 < {:.3}° (x0 < {x4:.2} mm); α0 = 2° (x0 = {x2:.2} mm): ω_p = {w2:+.4}, G_m = {:.2e}",
            alpha0_deg(x5),
            alpha0_deg(x4),
            microgravity::g_m(l_m, w2)
        );
    }
    println!(
        "eq 12 with the paper's restrained rates: ω = 0.0153 → G_m = {:.2e}; ω = 0.005 → {:.2e}",
        microgravity::g_m(l_m, 0.0153),
        microgravity::g_m(l_m, 0.005)
    );

    println!("\n## Coast (sara.toml chain)\n");
    for (label, with_restrainer, o) in [
        ("separation → restrainer → coast", true, vec![]),
        ("separation → coast (no restrainer)", false, vec![]),
        (
            "separation → coast, x0 = 0",
            false,
            vec![("separation.offset_mm", "0".to_owned())],
        ),
    ] {
        let mut spec = load(&o);
        let mut phases = vec![PhaseName::Separation, PhaseName::Coast];
        if with_restrainer {
            phases.insert(1, PhaseName::Restrainer);
        } else {
            spec.remove_phase(PhaseName::Restrainer);
        }
        let m = mission::run(&spec, &phases).expect("mission");
        let c = m.phase(PhaseName::Coast).expect("coast ran");
        let g = |k: &str| c.summary.get(k).unwrap_or(f64::NAN);
        println!(
            "{label}: apogee {:.2} km at {:.1} s, above 100 km {:.1} s, entry {:.1} m/s at {:.2}°, G_m rotation {:.2e}, residual max {:.2e}, below 1e-4 g {:.1} s, below 1e-5 g {:.1} s",
            g("apogee_m") / 1e3,
            g("time_to_apogee_s"),
            g("time_above_100km_s"),
            g("entry_velocity_m_s"),
            g("entry_flight_path_deg"),
            g("g_m_rotation"),
            g("g_residual_max"),
            g("time_below_1e-4_g_s"),
            g("time_below_1e-5_g_s")
        );
    }
    let mut vac = load(&[]);
    vac.environment.atmosphere = sarasim::atmosphere::AtmosphereModel::Vacuum;
    let c = sarasim::mission::run_phase(
        &vac,
        sarasim::phase::PhaseName::Coast,
        spec_initial(&vac).as_ref(),
    )
    .expect("coast");
    println!(
        "vacuum coast from [separation.initial]: apogee {:.2} km",
        c.summary.get("apogee_m").unwrap_or(f64::NAN) / 1e3
    );
}

/// The separation's configured start state.
fn spec_initial(spec: &MissionSpec) -> Option<sarasim::state::FlightState> {
    spec.separation().and_then(|s| s.initial)
}
