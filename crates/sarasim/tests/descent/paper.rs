//! The paper's case (§8, Fig 10) from scenarios/sara.toml, the settling time, opening-load convergence, the quasi-steady descent, the validation numbers.

use crate::common::*;

#[test]
fn paper_fig10_drag_chute_gives_about_45_m_s_after_27_s_with_the_platform_drag() {
    // §8: "During 27 s the platform with the drag parachute decelerates to a velocity of
    // 45 m/s." The paper's two digits: within 3 % of 45 m/s and 10 % of 27 s. It needs the
    // platform's own drag: the drag chute alone (C_D S = 2.2 m²) has a terminal speed of
    // 50 m/s at 4.5 km, the platform's C_A0 S adds ≈0.43 m² (docs/references.md §1: 45.8 m/s).
    let r = sara(&[]);
    let v = r.summary.get("velocity_at_main_open_m_s").unwrap();
    let t = r.summary.get("time_main_open_s").unwrap();
    assert!(
        (v / 45.0 - 1.0).abs() < 0.03,
        "V at the main opening {v} m/s"
    );
    assert!((t / 27.0 - 1.0).abs() < 0.10, "main opens after {t} s");
    let bare = sara(&[("descent.platform_aero", "false")]);
    let v_bare = bare.summary.get("velocity_at_main_open_m_s").unwrap();
    assert!(v_bare > 49.0, "without the platform's drag: {v_bare} m/s");
}

#[test]
fn paper_fig10_main_parachute_gives_10_to_12_m_s() {
    // §8: "the system velocity is reduced up to 10-12 m/s", with either inflation model.
    for inflation in ["\"instant\"", "\"knacke\""] {
        let r = sara(&[
            ("descent.parachutes[0].inflation", inflation),
            ("descent.parachutes[1].inflation", inflation),
        ]);
        let v = r.summary.get("velocity_splashdown_m_s").unwrap();
        assert!((10.0..=12.0).contains(&v), "{inflation}: {v} m/s");
        // Knacke openings are softer than the instant ones.
        if inflation.contains("knacke") {
            assert!(r.summary.get("opening_load_main_g").unwrap() < 6.0);
        } else {
            assert!(r.summary.get("opening_load_main_g").unwrap() > 10.0);
        }
    }
}

#[test]
fn settling_time_is_the_last_entry_into_the_settled_band() {
    // The summary's settling time is located only for the last entry of |α| into the 2° band
    // (the crossings before it are bracketed, not searched). Check it against an independent
    // reading: the 1 ms history of the same run (the rows interpolate the same steps, whose
    // sequence does not depend on the output) has its last downward crossing of 2° there. The
    // rows are linearly interpolated, which errs by ≈ (Δt²/8)|α''/α'| ≈ 1e-6 s here; 1e-5 s.
    // Under the scenario's DOP853 at 5e-5 the last exit (a 2.11° peak, 0.23 s above 2°) lies
    // inside one long step (ω h = 2.7) whose ends are both in the band: only the excursion check
    // inside steps finds it (without it the summary said 17.97 s against the rows' 18.995 s;
    // with the trigonometric predictor replaced by the ends' values, 17.97 s too). DOPRI5 at
    // 1e-5 runs the cubic predictor of short steps. Two more bands: 1.5° (another peak is the
    // last exit), and 4° with both risers 5 cm off the axis (a trimmed swing about α_eq ≠ 0,
    // which the predictor's offset term follows; it settles under the main).
    for (extra, settle_deg) in [
        (vec![], 2.0),
        (
            vec![
                ("integrator.method", "\"dopri5\""),
                ("descent.rtol", "1e-5"),
                ("descent.atol", "1e-5"),
            ],
            2.0,
        ),
        (vec![("descent.settling_aoa_deg", "1.5")], 1.5),
        (
            vec![
                ("descent.settling_aoa_deg", "4.0"),
                ("descent.parachutes[0].attachment_lateral_m", "0.05"),
                ("descent.parachutes[1].attachment_lateral_m", "0.05"),
            ],
            4.0,
        ),
    ] {
        let mut sets = vec![
            ("descent.history", "\"interval\""),
            ("descent.output_interval_s", "0.001"),
        ];
        sets.extend(extra.iter().copied());
        let r = sara(&sets);
        let t_settle = r.summary.get("aoa_settling_time_from_start_s").unwrap();
        let t = col(&r, "t_phase_s");
        let a = col(&r, "aoa_deg");
        let mut last_entry = f64::NAN;
        for i in 1..t.len() {
            let (a0, a1) = (a[i - 1].abs() - settle_deg, a[i].abs() - settle_deg);
            if a0 > 0.0 && a1 <= 0.0 {
                last_entry = t[i - 1] + (t[i] - t[i - 1]) * a0 / (a0 - a1);
            }
        }
        // The band is entered several times while the swing decays through it: the last counts.
        let entries = (1..t.len())
            .filter(|&i| a[i - 1].abs() > settle_deg && a[i].abs() <= settle_deg)
            .count();
        assert!(entries > 3, "{extra:?}: {entries} entries into the band");
        assert!(
            (t_settle - last_entry).abs() < 1e-5,
            "{extra:?}: settling at {t_settle} s, the 1 ms rows enter the band last at \
             {last_entry} s"
        );
    }
}

#[test]
fn knacke_opening_load_with_added_mass_converges_with_the_tolerance() {
    // With added mass the riser load peaks at the end of the filling time, where the ṁ_a V
    // term drops to 0 and the load jumps down. The peak is that end point's left limit; a
    // parabola through samples on both sides of the jump once extrapolated it to 10-56 g
    // depending on the tolerance. Now the peak is a state at the stage end, which carries the
    // integration's global error: 10 × rtol between rtol 1e-5 and 1e-10.
    let case = |tol: &str| {
        let r = sara(&[
            ("descent.parachutes[0].inflation", "\"knacke\""),
            ("descent.parachutes[1].inflation", "\"knacke\""),
            ("descent.added_mass", "\"rocketpy\""),
            ("descent.rtol", tol),
            ("descent.atol", tol),
        ]);
        (
            r.summary.get("max_load_g").unwrap(),
            r.summary.get("opening_load_drag_g").unwrap(),
        )
    };
    let (load_ref, drag_ref) = case("1e-10");
    let (load, drag) = case("1e-5");
    assert!(
        (load / load_ref - 1.0).abs() < 1e-4,
        "max load {load} g vs {load_ref} g"
    );
    assert!(
        (drag / drag_ref - 1.0).abs() < 1e-4,
        "drag chute {drag} g vs {drag_ref} g"
    );
}

#[test]
fn knacke_opening_load_of_the_main_inside_its_inflation_converges_with_the_tolerance() {
    // The main's riser load (Knacke, added mass) peaks inside the inflation, between step
    // samples 0.09 s apart (capped at t_f/20). The vertex of a parabola through three samples
    // errs by O(h³) there: 1.9e-4 at rtol 1e-6 and 2.1e-4 at the scenario's 5e-5 against a
    // 1e-10 run (samples 0.03 s apart). The quartic through five samples, maximised by Newton's
    // method, errs by O(h⁵): ≤ 9e-6 at every tolerance from 1e-4 to 1e-8. 2e-5.
    let main = |tol: &str| {
        sara(&[
            ("descent.parachutes[0].inflation", "\"knacke\""),
            ("descent.parachutes[1].inflation", "\"knacke\""),
            ("descent.added_mass", "\"rocketpy\""),
            ("descent.history", "\"none\""),
            ("descent.rtol", tol),
            ("descent.atol", tol),
        ])
        .summary
        .get("opening_load_main_g")
        .unwrap()
    };
    let reference = main("1e-10");
    for tol in ["5e-5", "1e-6"] {
        let load = main(tol);
        assert!(
            (load / reference - 1.0).abs() < 2e-5,
            "rtol {tol}: main opening load {load} g vs {reference} g"
        );
    }
}

#[test]
fn quasi_steady_descent_matches_the_full_model() {
    // The slow-manifold model replaces the settled rigid body; it must give the same
    // splashdown (speed 1e-5, time 1e-5, drift 2e-4 + 1 cm) for still air and a power-law wind
    // with shear, symmetric and with a lateral riser offset (a gliding, trimmed system).
    let winds = [
        Wind::None,
        Wind::power_law(5.0, 10.0, 1.0 / 7.0, 0.5, f64::INFINITY),
    ];
    for wind in winds {
        for lateral in [0.0, 0.1] {
            let s = spec(
                AtmosphereModel::Us1976(Us1976),
                Gravity::default(),
                EarthShape::Spherical,
                wind.clone(),
            );
            let run_with = |m: SettledModel| {
                let mut ch = paper_chutes();
                for c in ch.iter_mut() {
                    c.attachment.lateral_m = lateral;
                }
                let mut p = params(state(6000.0, 135.0, -90.0, 10.0), ch);
                p.rtol = Some(1e-8);
                p.atol = Some(1e-8);
                p.settled_model = m;
                p.history = HistoryMode::None;
                run_descent(s.clone(), p).summary
            };
            let (full, quasi) = (
                run_with(SettledModel::Full),
                run_with(SettledModel::QuasiSteady),
            );
            assert!(quasi.get("quasi_steady_time_s").unwrap() > 300.0);
            assert!(full.get("quasi_steady_time_s").unwrap().abs() < 1e-12);
            let get = |s: &sarasim::Summary, k: &str| s.get(k).unwrap();
            for (k, rel, abs) in [
                ("velocity_splashdown_m_s", 1e-5, 0.0),
                ("time_splashdown_s", 1e-5, 0.0),
                ("drift_downrange_m", 2e-4, 0.01),
                ("drift_crossrange_m", 2e-4, 0.01),
            ] {
                let (a, b) = (get(&full, k), get(&quasi, k));
                assert!(
                    (a - b).abs() <= rel * a.abs() + abs,
                    "{wind:?} lateral {lateral}: {k} full {a} quasi {b}"
                );
            }
        }
    }
}

/// The numbers of docs/validation.md (Descent), printed as markdown:
/// `cargo test -p sarasim --test descent -- --ignored --nocapture validation_numbers`.
#[test]
#[ignore = "prints the validation tables"]
fn validation_numbers() {
    let g = |r: &PhaseResult, k: &str| r.summary.get(k).unwrap();
    let knacke = [
        ("descent.parachutes[0].inflation", "\"knacke\""),
        ("descent.parachutes[1].inflation", "\"knacke\""),
    ];
    let cases: Vec<(&str, Vec<(&str, &str)>)> = vec![
        ("sara.toml (instant, platform aero)", vec![]),
        ("no platform aero", vec![("descent.platform_aero", "false")]),
        ("Knacke inflation", knacke.to_vec()),
        (
            "added mass (rocketpy, λ = 0)",
            vec![("descent.added_mass", "\"rocketpy\"")],
        ),
    ];
    println!(
        "| case | V at main, m/s | t main, s | V splash, m/s | t splash, s | max load, g | main opening load, g | Pflanz main, g | settling from start, s | after main, s | RHS evals |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, o) in &cases {
        let r = sara(o);
        println!(
            "| {name} | {:.2} | {:.2} | {:.3} | {:.1} | {:.2} | {:.2} | {:.2} | {:.1} | {:.1} | {} |",
            g(&r, "velocity_at_main_open_m_s"),
            g(&r, "time_main_open_s"),
            g(&r, "velocity_splashdown_m_s"),
            g(&r, "time_splashdown_s"),
            g(&r, "max_load_g"),
            g(&r, "opening_load_main_g"),
            g(&r, "pflanz_load_main_n") / (215.0 * G),
            g(&r, "aoa_settling_time_from_start_s"),
            g(&r, "aoa_settling_time_s"),
            r.solver.rhs_evaluations,
        );
    }
    let sc = sarasim::scenario::load_str(SARA, "sara", &[]).unwrap();
    let c_a0_s = match &sc.spec.aero.as_ref().unwrap().model {
        StaticModel::Linear(l) => l.axial_zero_alpha(0.1) * sc.spec.platform.reference_area_m2,
        _ => f64::NAN,
    };
    let rho45 = Us1976.density_kg_m3(4500.0);
    let g45 = Gravity::default().accel_m_s2(4500.0);
    println!(
        "\nTerminal speeds: drag chute alone at 4.5 km {:.2} m/s, with the platform's C_A0 S = {:.3} m² {:.2} m/s; main at sea level {:.2} m/s (with C_A0 S {:.2} m/s).",
        parachute::terminal_velocity_m_s(215.0, g45, rho45, 2.2),
        c_a0_s,
        parachute::terminal_velocity_m_s(215.0, g45, rho45, 2.2 + c_a0_s),
        parachute::terminal_velocity_m_s(215.0, G, 1.225, 32.0),
        parachute::terminal_velocity_m_s(215.0, G, 1.225, 32.0 + c_a0_s),
    );
    println!(
        "\nSettling (|α| < 2° for good) from α0 = 10° under the drag chute vs the riser attachment distance behind the CG:"
    );
    println!("| attachment behind CG, m | settling from start, s |");
    println!("|---|---|");
    for d in ["0.875", "1.55", "3.0", "5.0", "10.0"] {
        let r = sara(&[
            ("descent.parachutes[0].attachment_behind_cg_m", d),
            ("descent.parachutes[1].attachment_behind_cg_m", d),
        ]);
        println!("| {d} | {:.1} |", g(&r, "aoa_settling_time_from_start_s"));
    }
    println!("\nTolerance study (errors relative to rtol = atol = 1e-10, full model):");
    let r0 = sara(&[
        ("descent.rtol", "1e-10"),
        ("descent.atol", "1e-10"),
        ("descent.settled_model", "\"full\""),
    ]);
    println!(
        "| rtol = atol | model | RHS evals | V main | V splash | t splash | max load | drift |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (tol, m) in [
        ("1e-10", "\"full\""),
        ("1e-6", "\"full\""),
        ("1e-4", "\"quasi_steady\""),
        ("1e-5", "\"quasi_steady\""),
        ("1e-6", "\"quasi_steady\""),
        ("1e-8", "\"quasi_steady\""),
    ] {
        let r = sara(&[
            ("descent.rtol", tol),
            ("descent.atol", tol),
            ("descent.settled_model", m),
        ]);
        let e = |k: &str| (g(&r, k) - g(&r0, k)) / g(&r0, k).abs();
        println!(
            "| {tol} | {} | {} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} |",
            m.trim_matches('"'),
            r.solver.rhs_evaluations,
            e("velocity_at_main_open_m_s"),
            e("velocity_splashdown_m_s"),
            e("time_splashdown_s"),
            e("max_load_g"),
            e("drift_m"),
        );
    }
    println!("\nQuasi-steady against full (rtol 1e-8, sara.toml):");
    println!("| wind | lateral offset, m | ΔV splash | Δt splash, s | Δ drift, m | drift, m |");
    println!("|---|---|---|---|---|---|");
    for (wname, wind) in [
        ("none", vec![]),
        (
            "power law 5 m/s",
            vec![(
                "environment.wind",
                "{ model = \"power_law\", reference_speed_m_s = 5.0, reference_height_m = 10.0, \
                 exponent = 0.142857142857, direction_deg = 28.6479 }",
            )],
        ),
    ] {
        for lateral in ["0.0", "0.1"] {
            let mut base = wind.clone();
            base.extend([
                ("descent.rtol", "1e-8"),
                ("descent.atol", "1e-8"),
                ("descent.parachutes[0].attachment_lateral_m", lateral),
                ("descent.parachutes[1].attachment_lateral_m", lateral),
            ]);
            let mut f = base.clone();
            f.push(("descent.settled_model", "\"full\""));
            let (rf, rq) = (sara(&f), sara(&base));
            let dd = (g(&rf, "drift_downrange_m") - g(&rq, "drift_downrange_m"))
                .hypot(g(&rf, "drift_crossrange_m") - g(&rq, "drift_crossrange_m"));
            println!(
                "| {wname} | {lateral} | {:.1e} | {:.1e} | {:.3} | {:.1} |",
                g(&rq, "velocity_splashdown_m_s") / g(&rf, "velocity_splashdown_m_s") - 1.0,
                g(&rq, "time_splashdown_s") - g(&rf, "time_splashdown_s"),
                dd,
                g(&rf, "drift_m"),
            );
        }
    }
}
