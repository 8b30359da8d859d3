//! Histories between long steps, and the quasi-steady descent against the full model over campaign runs.

use crate::common::*;

#[test]
fn every_step_history_is_filled_between_long_steps_and_leaves_the_summary_alone() {
    // DOP853's steps span up to 1.4 s of a swing whose period is 0.8-2.2 s: the every-step
    // history gets rows from the dense output in between (at most 0.1 s and π/6 of the swing
    // apart), while the peak loads and the settling time still follow the steps, so the
    // summary equals the summary-only run's (but for the dense-output evaluations).
    let every = sara(&[]);
    let none = sara(&[("descent.history", "\"none\"")]);
    for entry in every.summary.entries() {
        let (key, value) = (entry.key.as_str(), entry.value);
        let other = none.summary.get(key).unwrap();
        assert!(
            value.to_bits() == other.to_bits() || (value.is_nan() && other.is_nan()),
            "{key}: {value} with the history, {other} without"
        );
    }
    let t = col(&every, "t_s");
    let quasi = col(&every, "quasi_steady");
    let widest = (1..t.len())
        .filter(|&i| quasi[i] == 0.0)
        .map(|i| t[i] - t[i - 1])
        .fold(0.0, f64::max);
    assert!(
        widest <= 0.1 + 1e-9,
        "rows {widest} s apart in the full model"
    );
    // so α changes between rows by at most 0.1 s × max |α̇|, with α̇ ≈ θ̇ under the canopy
    // (1 ms rows: max |α̇| 70.9°/s, max |θ̇| 71.0°/s); 10 % for the difference. Drawn from the
    // step ends alone the swing jumped by 15.1° between rows.
    let a = col(&every, "aoa_deg");
    let q: Vec<f64> = col(&every, "pitch_rate_rad_s")
        .iter()
        .map(|w| w.to_degrees())
        .collect();
    let jump = (1..a.len())
        .map(|i| (a[i] - a[i - 1]).abs())
        .fold(0.0, f64::max);
    let rate = q.iter().fold(0.0, |m: f64, w| m.max(w.abs()));
    assert!(
        jump <= 1.1 * 0.1 * rate,
        "largest α change between rows {jump}° (max pitch rate {rate}°/s)"
    );
}

const SARA_MC: &str = include_str!("../../../../scenarios/sara-mc.toml");

#[test]
fn quasi_steady_splashdown_of_campaign_run_4847_matches_the_full_model() {
    // Run 4847 of `sarasim montecarlo scenarios/sara-mc.toml --runs 20000 --seed 0` (its
    // descent draws from runs.csv, its start the stabilisation's end state from
    // stabilization.csv of the same run): a 9.1 m/s power-law wind. The slow model's last
    // step ran from 19.5 m into the ground, where the shear α u/z has no bound; its validity
    // test, sampled at the step ends, saw the still air below the ground as valid and
    // splashed down at 34.58 m/s (pitch −115°) where the full model gives 13.16 m/s.
    let draws = [
        ("platform.mass_kg", "215.3774988066882"),
        ("platform.pitch_inertia_kg_m2", "228.80232319770542"),
        ("environment.wind.reference_speed_m_s", "9.126589964334393"),
        ("environment.wind.direction_deg", "98.06805626977723"),
        ("descent.parachutes[0].cd", "0.5045450119724065"),
        ("descent.parachutes[1].cd", "0.8529838114483816"),
        (
            "descent.parachutes[1].deploy_altitude_m",
            "4752.153913590608",
        ),
    ];
    let start = FlightState {
        time_s: 446.6601408480969,
        altitude_m: 6009.826763910224,
        downrange_m: 101497.04109590354,
        crossrange_m: 0.0,
        velocity_m_s: 128.04343651883877,
        flight_path_angle_rad: (-90.6422245166901f64).to_radians(),
        pitch_rad: (-89.55084065644459f64).to_radians(),
        pitch_rate_rad_s: -0.0277718816945725,
        booster: None,
        motion_3d: None,
    };
    let splashdown = |model: &str| {
        let mut o: Vec<_> = draws
            .iter()
            .map(|(k, v)| sarasim::scenario::Override::new(k, v).unwrap())
            .collect();
        // the planar descent's slow manifold against its full model (tests/six_dof/descent.rs
        // has the 3-D one's)
        o.push(sarasim::scenario::Override::new("dynamics.model", "\"planar\"").unwrap());
        o.push(sarasim::scenario::Override::new("descent.settled_model", model).unwrap());
        o.push(sarasim::scenario::Override::new("descent.history", "\"none\"").unwrap());
        let sara = |name: &str| match name {
            "sara.toml" => Ok(include_str!("../../../../scenarios/sara.toml").to_owned()),
            _ => Err(format!("{name}: not in this test")),
        };
        let sc =
            sarasim::scenario::load_str_with(SARA_MC, "scenarios/sara-mc.toml", &o, &sara).unwrap();
        sarasim::mission::run_phase(&sc.spec, sarasim::phase::PhaseName::Descent, Some(&start))
            .expect("descent runs")
            .summary
    };
    let (quasi, full) = (splashdown("\"quasi_steady\""), splashdown("\"full\""));
    let v = |s: &sarasim::Summary| s.get("velocity_splashdown_m_s").unwrap();
    assert!(quasi.get("quasi_steady_time_s").unwrap() > 300.0);
    // the full model: 13.157 m/s (10.0 m/s down, the rest the wind's drift at the surface)
    assert!((v(&full) - 13.157).abs() < 0.01, "full model {}", v(&full));
    // both at the scenario's rtol 5e-5: 4e-5 apart; 1e-3 is the campaign test's bound
    assert!(
        (v(&quasi) / v(&full) - 1.0).abs() < 1e-3,
        "quasi-steady {} m/s, full {} m/s",
        v(&quasi),
        v(&full)
    );
}

#[test]
fn quasi_steady_and_full_descents_agree_over_a_dispersed_campaign() {
    // 2000 descents of sara.toml's parachutes from its [descent.initial] under a 1/7
    // power-law wind of 0-25 m/s at 10 m from any direction (held above 1 km), with the
    // campaign's parachute, mass and main-altitude dispersions: quasi-steady and full agree on
    // the splashdown speed to 2e-4 in every run (at rtol 1e-7, where the integration error is
    // far below it: 2e-4 is twice the O(limit²) = 1e-4 the first-order manifold neglects at
    // its validity limit; worst 4.2e-5 over 3000 runs), on the time to 0.01 s (worst 3 ms) and
    // on the drift to 1e-4 + 1 m (worst 0.25 m). Before the validity floor, run 1071 splashed
    // down at 41.1 m/s instead of 14.3 (the slow model's step across the ground). At this
    // tolerance the system settles into the quasi-steady model in about 92 % of the runs (in
    // winds above about 19 m/s at 10 m it stays on the full model: the settle test's
    // κ = 1e-5 is not met before the validity floor).
    use sarasim::campaign::{Campaign, CampaignSpec, Hooks, ResultTable};
    let text = SARA.replace(
        "wind = \"none\"",
        "wind = { model = \"power_law\", reference_speed_m_s = 5.0, reference_height_m = 10.0, \
         top_height_m = 1000.0, direction_deg = 0.0 }",
    ) + r#"
[[dispersions]]
key = "environment.wind.reference_speed_m_s"
distribution = "uniform"
min = 0.0
max = 25.0

[[dispersions]]
key = "environment.wind.direction_deg"
distribution = "uniform"
min = -180.0
max = 180.0

[[dispersions]]
key = "platform.mass_kg"
distribution = "normal"
sigma = 2.0

[[dispersions]]
key = "descent.parachutes[0].cd"
distribution = "normal"
sigma = 0.0275

[[dispersions]]
key = "descent.parachutes[1].cd"
distribution = "normal"
sigma = 0.04

[[dispersions]]
key = "descent.parachutes[1].deploy_altitude_m"
distribution = "normal"
sigma = 100.0
"#;
    assert!(text.contains("power_law"));
    let runs = 2000;
    let table = |model: &str| {
        let c = Campaign::new(CampaignSpec {
            text: text.clone(),
            origin: "descent-campaign.toml".to_owned(),
            overrides: [
                "dynamics.model=\"planar\"".to_owned(),
                format!("descent.settled_model=\"{model}\""),
                "descent.history=\"none\"".to_owned(),
                "descent.rtol=1e-7".to_owned(),
                "descent.atol=1e-7".to_owned(),
            ]
            .iter()
            .map(|o| o.parse().unwrap())
            .collect(),
            phases: vec![sarasim::phase::PhaseName::Descent],
            seed: 0,
            runs,
            ..Default::default()
        })
        .unwrap();
        let rows = c.run_shard(sarasim::campaign::shard::Shard::WHOLE, Hooks::default());
        ResultTable::from_rows(c.inputs(), rows)
    };
    let (quasi, full) = (table("quasi_steady"), table("full"));
    let column = |t: &ResultTable, k: &str| t.ok_column(&format!("descent.{k}")).unwrap();
    let (vq, vf) = (
        column(&quasi, "velocity_splashdown_m_s"),
        column(&full, "velocity_splashdown_m_s"),
    );
    assert_eq!((vq.len(), vf.len()), (runs as usize, runs as usize));
    let (tq, tf) = (
        column(&quasi, "time_splashdown_s"),
        column(&full, "time_splashdown_s"),
    );
    let (dq, df) = (column(&quasi, "drift_m"), column(&full, "drift_m"));
    let slow = column(&quasi, "quasi_steady_time_s");
    let settled = slow.iter().filter(|&&t| t > 250.0).count();
    assert!(
        settled * 5 > vq.len() * 4,
        "{settled} runs under the quasi-steady model"
    );
    for i in 0..vq.len() {
        assert!(
            (vq[i] / vf[i] - 1.0).abs() < 2e-4,
            "run {i}: splashdown at {} m/s quasi-steady, {} m/s full",
            vq[i],
            vf[i]
        );
        assert!(
            (tq[i] - tf[i]).abs() < 0.01,
            "run {i}: {} s vs {} s",
            tq[i],
            tf[i]
        );
        assert!(
            (dq[i] - df[i]).abs() < 1e-4 * df[i] + 1.0,
            "run {i}: drift {} m vs {} m",
            dq[i],
            df[i]
        );
    }
}
