//! Inputs that passed validation and then crashed, hung or ate the machine (issue 14): every
//! size and grid bounded at load time, physically impossible values rejected at their key,
//! unusual ones and keys the chosen model ignores warned about, each phase's work bounded in
//! right-hand-side evaluations, and a campaign that draws such a value finishing with that run
//! as a failed row.

use sarasim::SimError;
use sarasim::campaign::{Campaign, CampaignSpec, Hooks, RunStatus};
use sarasim::history::History;
use sarasim::mission;
use sarasim::phase::PhaseName;
use sarasim::scenario::{Override, Scenario, ScenarioError, load_str, load_str_with};

const SARA: &str = include_str!("../../../scenarios/sara.toml");

fn overrides(list: &[&str]) -> Vec<Override> {
    list.iter().map(|s| s.parse().unwrap()).collect()
}

fn load(set: &[&str]) -> Result<Scenario, ScenarioError> {
    load_str(SARA, "sara.toml", &overrides(set))
}

/// The key paths of the rejection of `set` (panics when it loads).
fn rejected_paths(set: &[&str]) -> Vec<String> {
    match load(set) {
        Ok(_) => panic!("{set:?} was accepted"),
        Err(ScenarioError::Invalid(ds)) => ds
            .iter()
            .map(|d| d.key_path.clone().unwrap_or_default())
            .collect(),
        Err(e) => panic!("{set:?}: not a value error: {e}"),
    }
}

/// Asserts that `set` is rejected with exactly one diagnostic, at `key`, located at the
/// `--set` argument, and returns its message.
fn rejected_at(set: &str, key: &str) -> String {
    let e = load(&[set]).expect_err(set);
    let ScenarioError::Invalid(ds) = &e else {
        panic!("{set}: not a value error: {e}");
    };
    assert_eq!(ds.len(), 1, "{set}: {e}");
    assert_eq!(ds[0].key_path.as_deref(), Some(key), "{set}: {e}");
    assert!(ds[0].location.is_some(), "{set}: not located: {e}");
    ds[0].message.clone()
}

/// The warnings' key paths of a scenario that loads.
fn warned_paths(set: &[&str]) -> Vec<String> {
    let s = load(set).unwrap_or_else(|e| panic!("{set:?}: {e}"));
    s.warnings
        .iter()
        .map(|d| d.key_path.clone().unwrap_or_default())
        .collect()
}

#[test]
fn history_preallocation_overflow_reproducers_are_located_input_errors() {
    // panicked with "capacity overflow" (exit 101)
    for (set, key) in [
        ("coast.output_interval_s=2e-15", "coast.output_interval_s"),
        (
            "restrainer.output_interval_s=1e-16",
            "restrainer.output_interval_s",
        ),
        (
            "separation.output_interval_s=1e-18",
            "separation.output_interval_s",
        ),
    ] {
        let m = rejected_at(set, key);
        assert!(m.contains("history rows") && m.contains("limit 1e7"), "{m}");
    }
}

#[test]
fn allocation_abort_reproducers_are_located_input_errors() {
    // aborted with "memory allocation of N bytes failed" (exit 134)
    for (set, key) in [
        ("coast.output_interval_s=1e-6", "coast.output_interval_s"),
        ("entry.output_interval_s=1e-9", "entry.output_interval_s"),
        (
            "stabilization.output_interval_s=1e-9",
            "stabilization.output_interval_s",
        ),
    ] {
        let m = rejected_at(set, key);
        assert!(m.contains("history rows"), "{m}");
    }
    let m = rejected_at("restrainer.max_duration_s=1e9", "restrainer.max_duration_s");
    assert!(m.contains("limit 1e5 s"), "{m}");
}

#[test]
fn sub_ulp_interval_reproducers_are_located_input_errors() {
    // looped forever (t0 + k dt never advanced) or grew memory without bound
    for key in [
        "coast.output_interval_s",
        "entry.output_interval_s",
        "stabilization.output_interval_s",
        "separation.output_interval_s",
    ] {
        rejected_at(&format!("{key}=1e-300"), key);
    }
}

#[test]
fn an_interval_below_the_ulp_bound_of_a_late_mission_time_is_rejected() {
    // 5e-6 s is 2e5 rows over 1 s (within the row bound), but at t ≈ 9e5 s one ULP is
    // 1.16e-10 s and 2^16 of them 7.6e-6 s
    let set = [
        "separation.max_duration_s=1",
        "separation.output_interval_s=5e-6",
        "separation.initial.time_s=9e5",
    ];
    assert_eq!(rejected_paths(&set), ["separation.output_interval_s"]);
    let fine = [
        "separation.max_duration_s=1",
        "separation.output_interval_s=5e-6",
    ];
    load(&fine).expect("5e-6 s at t of a few seconds is fine");
    let coarser = [
        "separation.max_duration_s=1",
        "separation.output_interval_s=1e-5",
        "separation.initial.time_s=9e5",
    ];
    load(&coarser).expect("1e-5 s is above the bound at 9e5 s");
}

#[test]
fn history_capacity_is_capped_and_never_aborts() {
    let h = History::with_capacity(&["t_s", "altitude_m"], usize::MAX);
    assert!(h.is_empty());
    let h = History::with_capacity(&["t_s"], 10);
    assert!(h.is_empty());
}

#[test]
fn physically_impossible_values_are_rejected_at_their_key() {
    for (set, key) in [
        (
            "entry.initial.velocity_m_s=1e9",
            "entry.initial.velocity_m_s",
        ),
        (
            "descent.initial.velocity_m_s=1e6",
            "descent.initial.velocity_m_s",
        ),
        (
            "platform.reference_area_m2=1e-300",
            "platform.reference_area_m2",
        ),
        (
            "descent.parachutes[1].area_m2=1e-300",
            "descent.parachutes[1].area_m2",
        ),
        (
            "descent.parachutes[0].cd=1e-300",
            "descent.parachutes[0].cd",
        ),
        (
            "separation.initial.altitude_km=1500",
            "separation.initial.altitude_km",
        ),
        (
            "separation.spring_compression_mm=1e12",
            "separation.spring_compression_mm",
        ),
        (
            "environment.earth_radius_km=1e6",
            "environment.earth_radius_km",
        ),
        (
            "entry.initial.altitude_km=100000",
            "entry.initial.altitude_km",
        ),
        (
            "entry.initial_pitch_rate_rad_s=1e9",
            "entry.initial_pitch_rate_rad_s",
        ),
        (
            "aero.linear.axial_vs_mach[0][1]=-0.55",
            "aero.linear.axial_vs_mach[0][1]",
        ),
    ] {
        rejected_at(set, key);
    }
}

#[test]
fn a_spring_compression_of_1e12_mm_is_rejected_with_the_stroke_rule_untouched() {
    // the stroke rule (stroke <= compression) is only checked between sane values
    let m = rejected_at(
        "separation.spring_compression_mm=1e12",
        "separation.spring_compression_mm",
    );
    assert!(m.contains("at most 1e4"), "{m}");
}

/// A (α, M) table of a constant C_A, C_N = C_m = 0, with `c_a0` at α = 0 and `c_a45` at 45°.
fn table_csv(c_a0: f64, c_a45: f64) -> String {
    let mut s = String::from("alpha_deg,mach,c_a,c_n,c_m\n");
    for mach in [0.0, 10.0] {
        for (a, c) in [(0.0, c_a0), (45.0, c_a45), (90.0, 0.0), (180.0, -0.5)] {
            s.push_str(&format!("{a},{mach},{c},0,0\n"));
        }
    }
    s
}

fn load_with_table(csv: String) -> Result<Scenario, ScenarioError> {
    let set = overrides(&["aero.model=table", "aero.table.file=\"t.csv\""]);
    let read = move |_name: &str| -> Result<String, String> { Ok(csv.clone()) };
    load_str_with(SARA, "sara.toml", &set, &read)
}

#[test]
fn a_negative_axial_force_in_a_table_is_an_error_at_zero_incidence_and_a_warning_below_90_deg() {
    // C_A < 0 where the flow meets the base (α > 90°, here 180°) is expected: accepted
    let ok = load_with_table(table_csv(0.6, 0.4)).expect("a physical table");
    assert!(ok.warnings.is_empty(), "{:?}", ok.warnings);
    let e = load_with_table(table_csv(-0.6, 0.4)).expect_err("negative drag at α = 0");
    let ds = e.diagnostics();
    assert_eq!(ds.len(), 2, "{e}");
    assert!(
        ds.iter()
            .all(|d| d.key_path.as_deref() == Some("aero.table.file"))
    );
    assert!(ds[0].message.contains("c_a = -0.6 at alpha_deg = 0"), "{e}");
    let warned = load_with_table(table_csv(0.6, -0.1)).expect("unusual, not impossible");
    assert_eq!(warned.warnings.len(), 2, "{:?}", warned.warnings);
    assert!(warned.warnings[0].message.contains("alpha_deg = 45"));
}

#[test]
fn unusual_values_load_with_a_warning_naming_the_key() {
    assert_eq!(
        warned_paths(&["entry.initial_pitch_rate_rad_s=20"]),
        ["entry.initial_pitch_rate_rad_s"]
    );
    assert_eq!(
        warned_paths(&["environment.earth_radius_km=3390"]),
        ["environment.earth_radius_km"]
    );
    assert_eq!(
        warned_paths(&["descent.initial.velocity_m_s=600"]),
        ["descent.initial.velocity_m_s"]
    );
    assert_eq!(
        warned_paths(&["entry.initial.velocity_m_s=9000"]),
        ["entry.initial.velocity_m_s"]
    );
}

#[test]
fn keys_the_chosen_model_ignores_are_validated_and_warned() {
    // NaN was accepted where the model does not read the key
    assert_eq!(
        rejected_paths(&["descent.output_interval_s=nan"]),
        ["descent.output_interval_s"]
    );
    assert_eq!(
        rejected_paths(&["descent.parachutes[0].fill_constant=nan"]),
        ["descent.parachutes[0].fill_constant"]
    );
    assert_eq!(
        rejected_paths(&["descent.parachutes[0].inflation_exponent=inf"]),
        ["descent.parachutes[0].inflation_exponent"]
    );
    // a sane value the model ignores is a warning naming it
    assert_eq!(
        warned_paths(&["separation.initial.pitch_rate_rad_s=0.1"]),
        ["separation.initial.pitch_rate_rad_s"]
    );
    assert_eq!(
        warned_paths(&["descent.parachutes[0].fill_constant=4"]),
        ["descent.parachutes[0].fill_constant"]
    );
    assert_eq!(
        warned_paths(&["descent.output_interval_s=0.5"]),
        ["descent.output_interval_s"]
    );
    let s = load(&["separation.initial.pitch_rate_rad_s=0.1"]).unwrap();
    assert!(
        s.warnings[0].message.contains("ignored"),
        "{:?}",
        s.warnings
    );
    assert!(s.warnings[0].location.is_some());
}

#[test]
fn a_nan_mean_offset_of_a_dispersion_is_rejected() {
    let text = format!(
        "{SARA}\n[[dispersions]]\nkey = \"separation.offset_mm\"\ndistribution = \"normal\"\n\
         sigma = 1.0\nmean_offset = nan\n"
    );
    let e = load_str(&text, "s.toml", &[]).expect_err("nan mean_offset");
    let ds = e.diagnostics();
    assert_eq!(ds.len(), 1, "{e}");
    assert_eq!(
        ds[0].key_path.as_deref(),
        Some("dispersions[0].mean_offset")
    );
}

#[test]
fn the_offset_rule_is_an_input_error_with_the_default_joint_radius() {
    // sara.toml's platform radius is 0.5 m: x0 must be in [0, 1000 mm]; this was a
    // simulation failure (exit 1) when joint_radius_m was not given
    let m = rejected_at("separation.offset_mm=1000.5", "separation.offset_mm");
    assert!(m.contains("2R = 1000 mm"), "{m}");
    load(&["separation.offset_mm=1000"]).expect("x0 = 2R is allowed");
}

#[test]
fn bundled_scenarios_load_without_warnings() {
    for (name, text) in [
        ("sara.toml", SARA),
        (
            "sara-2015.toml",
            include_str!("../../../scenarios/sara-2015.toml"),
        ),
        (
            "sara-mc.toml",
            include_str!("../../../scenarios/sara-mc.toml"),
        ),
        (
            "paper/fig3.toml",
            include_str!("../../../scenarios/paper/fig3.toml"),
        ),
        (
            "paper/fig4.toml",
            include_str!("../../../scenarios/paper/fig4.toml"),
        ),
        (
            "paper/fig6.toml",
            include_str!("../../../scenarios/paper/fig6.toml"),
        ),
        (
            "paper/fig7.toml",
            include_str!("../../../scenarios/paper/fig7.toml"),
        ),
        (
            "paper/fig8.toml",
            include_str!("../../../scenarios/paper/fig8.toml"),
        ),
        (
            "paper/fig9.toml",
            include_str!("../../../scenarios/paper/fig9.toml"),
        ),
        (
            "paper/fig10.toml",
            include_str!("../../../scenarios/paper/fig10.toml"),
        ),
    ] {
        // sara-mc.toml extends sara.toml
        let read = |file: &str| match file {
            "sara.toml" => Ok(SARA.to_owned()),
            _ => Err(format!("{file}: not in this test")),
        };
        let s = sarasim::scenario::load_str_with(text, name, &[], &read)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(s.warnings.is_empty(), "{name}: {:?}", s.warnings);
    }
}

#[test]
fn an_exhausted_work_budget_names_the_phase_the_time_and_the_likely_cause() {
    let s = load(&["integrator.max_rhs_evaluations=500"]).unwrap();
    let e = mission::run_phase(&s.spec, PhaseName::Entry, None).expect_err("budget of 500");
    let SimError::WorkBudget {
        phase,
        time_s,
        budget,
        ..
    } = &e
    else {
        panic!("not a work-budget error: {e}");
    };
    assert_eq!(*phase, PhaseName::Entry);
    assert_eq!(*budget, 500);
    let start = s.spec.entry().unwrap().initial.unwrap().time_s;
    assert!(*time_s > start, "{e}");
    let m = e.to_string();
    assert!(m.starts_with("entry phase: work budget of 500"), "{m}");
    assert!(m.contains("entry.initial_pitch_rate_rad_s"), "{m}");
    // the default budget is ample for the nominal phase
    let s = load(&[]).unwrap();
    mission::run_phase(&s.spec, PhaseName::Entry, None).expect("nominal entry");
}

#[test]
fn a_phase_in_pieces_shares_one_budget() {
    // the separation integrates segment by segment (one per contact change): the budget
    // bounds their sum, so a budget below the nominal total fails in a later segment
    let s = load(&[]).unwrap();
    let r = mission::run_phase(&s.spec, PhaseName::Separation, None).unwrap();
    let used = r.solver.rhs_evaluations;
    let half = used / 2;
    let s = load(&[&format!("integrator.max_rhs_evaluations={half}")]).unwrap();
    let e = mission::run_phase(&s.spec, PhaseName::Separation, None).expect_err("half budget");
    assert!(
        matches!(
            e,
            SimError::WorkBudget {
                phase: PhaseName::Separation,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn a_campaign_that_draws_an_unbounded_grid_finishes_with_that_run_failed() {
    // 1e-18 s panicked (capacity overflow) and 2e-15 s likewise; now each is a load error of
    // its run, naming the key, and the other runs fly
    let text = format!(
        "{SARA}\n[[dispersions]]\nkey = \"separation.output_interval_s\"\n\
         distribution = \"choice\"\nvalues = [1e-3, 1e-18, 2e-15]\nnominal = 1e-3\n"
    );
    let c = Campaign::new(CampaignSpec {
        text,
        origin: "mc.toml".to_owned(),
        phases: vec![PhaseName::Separation],
        seed: 14,
        runs: 12,
        ..Default::default()
    })
    .unwrap();
    let rows = c.run_shard(sarasim::campaign::shard::Shard::WHOLE, Hooks::default());
    assert_eq!(rows.len(), 12);
    let (mut ok, mut failed) = (0, 0);
    for r in &rows {
        match &r.status {
            RunStatus::Ok => {
                ok += 1;
                assert_eq!(r.inputs[0].to_bits(), 1e-3f64.to_bits());
            }
            RunStatus::Failed { kind, message } => {
                failed += 1;
                assert_eq!(kind.as_str(), "load_error", "{message}");
                assert!(
                    message.contains("separation.output_interval_s"),
                    "{message}"
                );
                assert!(r.inputs[0] < 1e-14);
            }
        }
    }
    assert!(ok > 0 && failed > 0, "ok {ok}, failed {failed}");
}
