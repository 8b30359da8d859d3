//! The SARA scenario through entry and stabilisation: chaining, error policies, convergence, summaries independent of the output, located maxima, capture.

use crate::common::*;

#[test]
fn sara_scenario_chains_entry_into_stabilization_from_96_to_6_km() {
    // The bundled scenario, loaded as the CLI loads it: entry ends at the 50 km event and
    // stabilisation starts from exactly that state and ends at 6 km.
    let text = include_str!("../../../../scenarios/sara.toml");
    let scenario = sarasim::scenario::load_str(text, "scenarios/sara.toml", &[])
        .unwrap_or_else(|e| panic!("sara.toml loads: {e}"));
    use sarasim::phase::PhaseName;
    let r = sarasim::mission::run(
        &scenario.spec,
        &[PhaseName::Entry, PhaseName::Stabilization],
    )
    .unwrap_or_else(|e| panic!("entry + stabilization run: {e}"));
    let (Some(e), Some(s)) = (r.phase(PhaseName::Entry), r.phase(PhaseName::Stabilization)) else {
        panic!("both phases ran");
    };
    assert!((e.end.altitude_m - 50e3).abs() < 1e-3);
    assert!((s.end.altitude_m - 6e3).abs() < 1e-3);
    let last_entry = e.history.last().map(|r| r.to_vec()).unwrap_or_default();
    let first_stab = s.history.row(0).map(|r| r.to_vec()).unwrap_or_default();
    // same time, altitude, speed and angle of attack at the boundary
    for col in ["t_s", "altitude_m", "velocity_m_s", "aoa_deg"] {
        let i = e.history.column_index(col).unwrap_or(usize::MAX);
        let j = s.history.column_index(col).unwrap_or(usize::MAX);
        assert!((last_entry[i] - first_stab[j]).abs() < 1e-9, "{col} jumps");
    }
    assert!(e.warnings.is_empty() && s.warnings.is_empty());
}

#[test]
fn leaving_an_error_policy_mach_table_ends_the_phase_with_an_error() {
    use sarasim::aero::{AeroCoefficients, MachPolicy, Table};
    // a table valid for Mach 2-10 only: the ballistic fall slows below Mach 2 before 5 km
    let c = |a: f64, n: f64, m: f64| AeroCoefficients {
        axial: a,
        normal: n,
        moment: m,
    };
    let values = [
        c(1.0, 0.0, 0.0),
        c(0.0, 1.2, -0.2),
        c(-1.0, 0.0, 0.0),
        c(1.0, 0.0, 0.0),
        c(0.0, 1.2, -0.2),
        c(-1.0, 0.0, 0.0),
    ];
    let table = Table::new(
        vec![0.0, 90.0, 180.0],
        vec![2.0, 10.0],
        &values,
        MachPolicy::Error,
    )
    .unwrap_or_else(|e| panic!("valid table: {e:?}"));
    let mut spec = spec(215.0, 1.0, 0.0);
    if let Some(a) = spec.aero.as_mut() {
        a.model = StaticModel::Table(table);
    }
    spec.set_phase(PhaseSpec::Entry(EntryParams {
        initial: Some(state(80e3, 2300.0, -75.0, 0.0, 0.0)),
        end_altitude_m: 5e3,
        ..EntryParams::default()
    }));
    match sarasim::mission::run_phase(&spec, sarasim::phase::PhaseName::Entry, None) {
        Err(sarasim::SimError::Model {
            reason: sarasim::error::ModelFailure::MachOutOfRange { mach, min, max },
            ..
        }) => {
            assert!(!(min..=max).contains(&mach), "{mach} in [{min}, {max}]");
        }
        other => panic!("expected a Mach range error, got {other:?}"),
    }
}

/// Step-size convergence of the stabilization phase at the tolerance scenarios/sara.toml uses
/// for it (rtol = atol = 1e-8, DOP853 under `method = "auto"`): from the same entry end state,
/// every summary scalar is within 1e-5 relative, or 1e-5 in its own unit (deg, s, g, m/s) for
/// values below 1 such as the phase of the oscillation at 6 km (aoa_end_deg ≈ −0.11° while the
/// amplitude is 0.6°), of an rtol 1e-11 run. Measured worst: 2.2e-6° on aoa_end_deg;
/// docs/validation.md, Stabilisation.
#[test]
fn stabilization_at_the_scenario_tolerance_is_converged() {
    use sarasim::mission;
    use sarasim::phase::PhaseName;
    let text = include_str!("../../../../scenarios/sara.toml");
    let spec = |sets: &[&str]| {
        let overrides: Vec<sarasim::scenario::Override> =
            sets.iter().map(|s| s.parse().expect("override")).collect();
        sarasim::scenario::load_str(text, "sara.toml", &overrides)
            .expect("sara.toml loads")
            .spec
    };
    let nominal = spec(&[]);
    let stab = nominal.stabilization().expect("stabilization");
    assert_eq!(
        (stab.rtol, stab.atol),
        (Some(1e-8), Some(1e-8)),
        "the scenario's choice"
    );
    let entry = mission::run_phase(&nominal, PhaseName::Entry, None).expect("entry");
    let run = |s: &MissionSpec| {
        mission::run_phase(s, PhaseName::Stabilization, Some(&entry.end)).expect("stabilization")
    };
    let coarse = run(&nominal);
    let fine = run(&spec(&[
        "stabilization.rtol=1e-11",
        "stabilization.atol=1e-11",
    ]));
    let (n_coarse, n_fine) = (
        coarse.solver.rhs_evaluations as f64,
        fine.solver.rhs_evaluations as f64,
    );
    assert!(
        n_fine > 1.5 * n_coarse,
        "{n_fine} vs {n_coarse}: the runs differ in steps"
    );
    let mut checked = 0;
    for e in coarse.summary.entries() {
        let reference = fine.summary.get(&e.key).expect("same keys");
        if reference.is_nan() {
            assert!(e.value.is_nan(), "{}", e.key);
            continue;
        }
        let err = (e.value - reference).abs();
        assert!(
            err <= 1e-5 * reference.abs().max(1.0),
            "{}: {} vs {reference}",
            e.key,
            e.value
        );
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} scalars compared");
}

/// The bundled scenario's entry + stabilization with `sets`, as the CLI loads it.
fn sara_entry_and_stabilization(sets: &[&str]) -> sarasim::mission::MissionResult {
    use sarasim::phase::PhaseName;
    let text = include_str!("../../../../scenarios/sara.toml");
    let overrides: Vec<sarasim::scenario::Override> =
        sets.iter().map(|s| s.parse().expect("override")).collect();
    let spec = sarasim::scenario::load_str(text, "sara.toml", &overrides)
        .expect("sara.toml loads")
        .spec;
    sarasim::mission::run(&spec, &[PhaseName::Entry, PhaseName::Stabilization])
        .expect("entry + stabilization run")
}

/// The summaries are located inside the integration steps: the same, bit for bit, whatever
/// the history's interval and without any history (as campaigns run).
#[test]
fn summaries_do_not_depend_on_the_output_interval_or_the_history() {
    let reference = sara_entry_and_stabilization(&[]);
    let coarse = sara_entry_and_stabilization(&[
        "entry.output_interval_s=0.7",
        "stabilization.output_interval_s=1.3",
    ]);
    let mut without = reference.clone();
    let mut spec = {
        let text = include_str!("../../../../scenarios/sara.toml");
        sarasim::scenario::load_str(text, "sara.toml", &[])
            .expect("loads")
            .spec
    };
    use sarasim::history::HistoryMode;
    use sarasim::phase::PhaseName;
    let mut every_step = reference.clone();
    let mut spec_steps = spec.clone();
    spec_steps.entry_mut().expect("entry").history = HistoryMode::EveryStep;
    spec_steps.stabilization_mut().expect("stab").history = HistoryMode::EveryStep;
    every_step.phases =
        sarasim::mission::run(&spec_steps, &[PhaseName::Entry, PhaseName::Stabilization])
            .expect("runs")
            .phases;
    spec.summaries_only();
    without.phases = sarasim::mission::run(&spec, &[PhaseName::Entry, PhaseName::Stabilization])
        .expect("runs")
        .phases;
    for (label, other) in [
        ("0.7 / 1.3 s rows", &coarse),
        ("no history", &without),
        ("a row every step", &every_step),
    ] {
        for (a, b) in reference.phases.iter().zip(&other.phases) {
            for e in a.summary.entries() {
                let v = b.summary.get(&e.key).expect("same keys");
                assert!(
                    v.to_bits() == e.value.to_bits(),
                    "{label}: {}.{} {v} vs {}",
                    a.phase,
                    e.key,
                    e.value
                );
            }
        }
    }
    assert!(without.phases.iter().all(|p| p.history.is_empty()));
    assert!(coarse.phases[1].history.len() < 100);
    // a row at the start, at every step end (one per accepted step) and none twice
    for (p, steps) in every_step.phases.iter().zip(&reference.phases) {
        let t = column(&p.history, "t_s");
        assert!(
            t.windows(2).all(|w| w[0] < w[1]),
            "{}: times not increasing",
            p.phase
        );
        let bits = |x: Option<&f64>| x.map(|v| v.to_bits());
        assert_eq!(
            bits(t.first()),
            bits(steps.history.rows().next().map(|r| &r[0]))
        );
        assert_eq!(bits(t.last()), bits(steps.history.last().map(|r| &r[0])));
        assert!(t.len() > 10, "{}: {} rows", p.phase, t.len());
    }
}

/// The load and pressure maxima are the peaks between the step ends: no sample of a 1 ms
/// history exceeds them, and the largest sample is short of them by at most the sampling
/// bias of a sine crest, 1 − cos(ω Δt / 2) ≈ (ω Δt)²/8 = 1e-5 for ω = 9 rad/s (the pitch
/// oscillation at maximum q), Δt = 1 ms. The summaries are those of the scenario's own 20 ms
/// history, which sampled maxima were up to 4e-3 low.
#[test]
fn load_maxima_are_located_between_the_samples() {
    let nominal = sara_entry_and_stabilization(&[]);
    let r = sara_entry_and_stabilization(&[
        "entry.output_interval_s=0.001",
        "stabilization.output_interval_s=0.001",
    ]);
    for (p, n) in r.phases.iter().zip(&nominal.phases) {
        let h = &p.history;
        for (key, col) in [
            ("max_lateral_g", "lateral_g"),
            ("max_axial_g", "axial_g"),
            ("max_dynamic_pressure_pa", "dynamic_pressure_pa"),
            ("max_heat_flux_w_m2", "heat_flux_w_m2"),
        ] {
            let exact = n.summary.get(key).expect("key");
            let sampled = column(h, col).iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(
                sampled <= exact * (1.0 + 1e-12),
                "{}.{key}: a sample {sampled} above the peak {exact}",
                p.phase
            );
            assert!(
                sampled >= exact * (1.0 - 2e-5),
                "{}.{key}: {exact} vs samples up to {sampled}",
                p.phase
            );
        }
        // the time of the lateral maximum is a sample's to within one interval
        let t0 = column(h, "t_s")[0];
        let lat = column(h, "lateral_g");
        let t = column(h, "t_s");
        let i = (0..lat.len())
            .max_by(|&a, &b| lat[a].abs().total_cmp(&lat[b].abs()))
            .expect("rows");
        let t_max = p.summary.get("time_max_lateral_g_s").expect("key") + t0;
        assert!(
            (t[i] - t_max).abs() <= 1e-3,
            "{}: {} vs {t_max}",
            p.phase,
            t[i]
        );
    }
}

#[test]
fn a_platform_that_tumbles_through_the_whole_entry_is_never_captured() {
    // 1 rad/s at 96 km, entry ended at 90 km: the rotation's energy is thirty times the
    // restoring moment's barrier there, so the platform tumbles to the end. time_capture_s
    // was 0 ("never tumbled"); it is NaN (never captured) with captured = 0.
    let text = include_str!("../../../../scenarios/sara.toml");
    let entry = |sets: &[(&str, &str)]| {
        let o: Vec<_> = sets
            .iter()
            .map(|(k, v)| sarasim::scenario::Override::new(k, v).unwrap())
            .collect();
        let sc = sarasim::scenario::load_str(text, "scenarios/sara.toml", &o).unwrap();
        let r = sarasim::mission::run(&sc.spec, &[sarasim::phase::PhaseName::Entry]).unwrap();
        r.phase(sarasim::phase::PhaseName::Entry)
            .unwrap()
            .summary
            .clone()
    };
    let tumbling = entry(&[
        ("entry.end_altitude_km", "90"),
        ("entry.initial.pitch_rate_rad_s", "1.0"),
    ]);
    assert_eq!(tumbling.get("aoa_amplitude_end_deg"), Some(180.0));
    assert!(tumbling.get("time_capture_s").unwrap().is_nan());
    assert_eq!(tumbling.get("captured"), Some(0.0));
    // the bundled entry (120°, 0.0153 rad/s) oscillates by the end: captured
    let nominal = entry(&[]);
    assert!(nominal.get("time_capture_s").unwrap().is_finite());
    assert_eq!(nominal.get("captured"), Some(1.0));
}
