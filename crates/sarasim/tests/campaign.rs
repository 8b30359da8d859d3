//! Monte Carlo campaigns through the library: results independent of the thread count, failed
//! runs recorded as rows, drawn inputs with the requested statistics, the campaign's own
//! stats consistent with its table. Short campaigns of the separation phase keep the debug
//! build quick.

use sarasim::campaign::runner::Files;
use sarasim::campaign::stats::describe;
use sarasim::campaign::{
    Campaign, CampaignInfo, CampaignSpec, Hooks, ResultTable, RunStatus, campaign_stats,
};
use sarasim::phase::PhaseName;

const SARA_MC: &str = include_str!("../../../scenarios/sara-mc.toml");
const SARA: &str = include_str!("../../../scenarios/sara.toml");

/// scenarios/ as the campaigns see it (sara-mc.toml extends sara.toml).
fn files() -> Files {
    Files::from_texts(&[("sara.toml", SARA)])
}

fn campaign(text: &str, runs: u64, overrides: &[&str]) -> Campaign {
    Campaign::new(CampaignSpec {
        text: text.to_owned(),
        origin: "test.toml".to_owned(),
        overrides: overrides.iter().map(|o| o.parse().unwrap()).collect(),
        phases: vec![PhaseName::Separation],
        seed: 2026,
        runs,
        files: files(),
    })
    .unwrap()
}

fn csv_with_threads(c: &Campaign, threads: usize) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let rows =
        pool.install(|| c.run_shard(sarasim::campaign::shard::Shard::WHOLE, Hooks::default()));
    ResultTable::from_rows(c.inputs(), rows).to_csv()
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let c = campaign(SARA_MC, 24, &[]);
    let one = csv_with_threads(&c, 1);
    let two = csv_with_threads(&c, 2);
    assert_eq!(one, two);
    // 24 rows, all ok, and the draws really differ from run to run.
    let t = ResultTable::from_csv(&one, c.inputs().len()).unwrap();
    assert_eq!(t.rows.len(), 24);
    assert!(t.rows.iter().all(|r| r.status.is_ok()), "{one}");
    let rate = t.ok_column("separation.pitch_rate_end_rad_s").unwrap();
    assert!(rate.windows(2).all(|w| w[0].to_bits() != w[1].to_bits()));
}

#[test]
fn a_run_is_a_function_of_seed_and_index_alone() {
    let c = campaign(SARA_MC, 10, &[]);
    let all = c.run_shard(sarasim::campaign::shard::Shard::WHOLE, Hooks::default());
    // Running index 7 alone, or as part of another index list, gives the same row (compared
    // as text: NaN verdicts are not == themselves).
    let line = sarasim::campaign::results::row_lines;
    let alone = c.run_indices(&[7], Hooks::default());
    assert_eq!(line(&alone[0]), line(&all[7]));
    let mixed = c.run_indices(&[9, 7, 0], Hooks::default());
    assert_eq!(line(&mixed[1]), line(&all[7]));
    assert_eq!(line(&mixed[0]), line(&all[9]));
}

#[test]
fn a_drawn_negative_mass_is_a_load_error_row_naming_the_key() {
    // Uniform mass in [-50, 400] kg: the loader rejects every draw <= 0, and only those.
    let text = format!(
        "{SARA}\n[[dispersions]]\nkey = \"platform.mass_kg\"\ndistribution = \"uniform\"\n\
         min = -50.0\nmax = 400.0\n"
    );
    let c = campaign(&text, 40, &[]);
    let rows = c.run_shard(sarasim::campaign::shard::Shard::WHOLE, Hooks::default());
    let mut failed = 0;
    for r in &rows {
        let mass = r.inputs[0];
        match &r.status {
            RunStatus::Ok => assert!(mass > 0.0, "run {} ok with mass {mass}", r.index),
            RunStatus::Failed { kind, message } => {
                failed += 1;
                assert!(
                    mass <= 0.0,
                    "run {} failed with mass {mass}: {message}",
                    r.index
                );
                assert_eq!(kind.as_str(), "load_error");
                assert!(message.contains("platform.mass_kg"), "{message}");
                assert!(r.outputs.is_empty());
            }
        }
    }
    // P(mass <= 0) = 50/450; 40 runs: expect 4.4, so both kinds must be there.
    assert!(failed > 0 && failed < rows.len(), "{failed} failed");
    let table = ResultTable::from_rows(c.inputs(), rows);
    let csv = table.to_csv();
    assert!(
        csv.lines().skip(1).any(|l| l.contains(",load_error,")),
        "{csv}"
    );
    // The stats count only the ok runs.
    let stats = campaign_stats(&info(&c), &table);
    assert_eq!(stats.runs.ok + failed, 40);
    assert_eq!(stats.runs.failed, vec![("load_error".to_owned(), failed)]);
    assert_eq!(stats.inputs[0].count, stats.runs.ok);
    assert!(stats.inputs[0].min.unwrap() > 0.0);
}

fn info(c: &Campaign) -> CampaignInfo {
    CampaignInfo {
        sarasim_version: "test".into(),
        scenario: "test.toml".into(),
        scenario_sha256: String::new(),
        scenario_files: vec![],
        overrides: vec![],
        phases: c.phases().iter().map(|p| p.to_string()).collect(),
        seed: c.spec().seed,
        runs: c.spec().runs,
        shard: "1/1".into(),
        inputs: c.inputs().to_vec(),
        requirements: c.requirements().iter().map(Into::into).collect(),
        site: c.site(),
    }
}

#[test]
fn drawn_inputs_have_the_requested_mean_and_sigma() {
    // sara-mc.toml: platform.mass_kg ~ N(215, 2²); every spring's force_scale ~ U(0.95, 1.05).
    let n = 400usize;
    let c = campaign(SARA_MC, n as u64, &[]);
    let rows = c.run_shard(sarasim::campaign::shard::Shard::WHOLE, Hooks::default());
    let t = ResultTable::from_rows(c.inputs(), rows);
    let mass = describe(&t.ok_column("platform.mass_kg").unwrap()).unwrap();
    assert_eq!(mass.count, n);
    // Bounds of 5 standard errors: s.e.(mean) = σ/√n, s.e.(s) ≈ σ/√(2n) for a normal.
    let nf = n as f64;
    assert!(
        (mass.mean - 215.0).abs() < 5.0 * 2.0 / nf.sqrt(),
        "{}",
        mass.mean
    );
    assert!(
        (mass.std - 2.0).abs() < 5.0 * 2.0 / (2.0 * nf).sqrt(),
        "{}",
        mass.std
    );
    // The 12 springs pooled: U(1 ± 0.05) has σ = 0.05/√3. For a uniform (excess kurtosis
    // −1.2) Var(s²) ≈ σ⁴ (2/(m−1) − 1.2/m) ≈ 0.8 σ⁴/m, so s.e.(s) ≈ σ √(0.2/m).
    let mut scales = Vec::new();
    for j in 0..12 {
        scales.extend(
            t.ok_column(&format!("separation.springs[{j}].force_scale"))
                .unwrap(),
        );
    }
    let s = describe(&scales).unwrap();
    let m = scales.len() as f64;
    let sigma = 0.05 / 3f64.sqrt();
    assert!((s.mean - 1.0).abs() < 5.0 * sigma / m.sqrt(), "{}", s.mean);
    assert!(
        (s.std - sigma).abs() < 5.0 * sigma * (0.2 / m).sqrt(),
        "{}",
        s.std
    );
    assert!(s.min >= 0.95 && s.max <= 1.05);
    // The correlated pair: sample correlation of mass and pitch inertia near 0.5
    // (s.e. ≈ (1 − ρ²)/√n = 0.0375; 5 s.e.).
    let inertia = t.ok_column("platform.pitch_inertia_kg_m2").unwrap();
    let m_col = t.ok_column("platform.mass_kg").unwrap();
    let (mx, my) = (mass.mean, inertia.iter().sum::<f64>() / nf);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (x, y) in m_col.iter().zip(&inertia) {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
        syy += (y - my) * (y - my);
    }
    let rho = sxy / (sxx * syy).sqrt();
    assert!((rho - 0.5).abs() < 5.0 * 0.75 / nf.sqrt(), "{rho}");
}

#[test]
fn user_overrides_move_the_nominal_of_a_dispersed_key() {
    // --set platform.mass_kg=300: the draws centre on 300, not on the file's 215.
    let c = campaign(SARA_MC, 30, &["platform.mass_kg=300"]);
    let rows = c.run_indices(&(0..30).collect::<Vec<_>>(), Hooks::default());
    let j = c
        .inputs()
        .iter()
        .position(|k| k == "platform.mass_kg")
        .unwrap();
    let mean = rows.iter().map(|r| r.inputs[j]).sum::<f64>() / 30.0;
    assert!((mean - 300.0).abs() < 5.0 * 2.0 / 30f64.sqrt(), "{mean}");
}

#[test]
fn progress_and_row_hooks_see_every_run() {
    use std::sync::atomic::{AtomicU64, Ordering};
    let c = campaign(SARA, 9, &[]);
    let calls = AtomicU64::new(0);
    let last = AtomicU64::new(0);
    let rows_seen = std::sync::Mutex::new(Vec::new());
    let progress = |done: u64, total: u64| {
        assert_eq!(total, 9);
        calls.fetch_add(1, Ordering::Relaxed);
        last.fetch_max(done, Ordering::Relaxed);
    };
    let on_row = |r: &sarasim::campaign::RunRow| rows_seen.lock().unwrap().push(r.index);
    let rows = c.run_shard(
        sarasim::campaign::shard::Shard::WHOLE,
        Hooks {
            progress: Some(&progress),
            on_row: Some(&on_row),
            stop: None,
        },
    );
    assert_eq!(calls.load(Ordering::Relaxed), 9);
    assert_eq!(last.load(Ordering::Relaxed), 9);
    let mut seen = rows_seen.into_inner().unwrap();
    seen.sort_unstable();
    assert_eq!(seen, (0..9).collect::<Vec<_>>());
    // No dispersions: nine identical flights.
    let bits = |r: &sarasim::campaign::RunRow| -> Vec<(String, u64)> {
        r.outputs
            .iter()
            .map(|(k, v)| (k.to_owned(), v.to_bits()))
            .collect()
    };
    assert!(rows.windows(2).all(|w| bits(&w[0]) == bits(&w[1])));
    // and they share one list of column names
    assert!(
        rows.windows(2)
            .all(|w| std::sync::Arc::ptr_eq(w[0].outputs.columns(), w[1].outputs.columns()))
    );
}

#[test]
fn campaign_level_mistakes_are_errors_not_rows() {
    let bad_key = format!(
        "{SARA}\n[[dispersions]]\nkey = \"platform.not_a_key\"\ndistribution = \"normal\"\nsigma = 1.0\n"
    );
    let e = Campaign::new(CampaignSpec {
        text: bad_key,
        origin: "t.toml".into(),
        overrides: vec![],
        phases: vec![],
        seed: 0,
        runs: 1,
        files: files(),
    })
    .unwrap_err();
    assert!(e.to_string().contains("platform.not_a_key"), "{e}");
    let not_array = format!(
        "{SARA}\n[[dispersions]]\nkey = \"platform.mass_kg[*]\"\ndistribution = \"normal\"\nsigma = 1.0\n"
    );
    let e = Campaign::new(CampaignSpec {
        text: not_array,
        origin: "t.toml".into(),
        overrides: vec![],
        phases: vec![],
        seed: 0,
        runs: 1,
        files: files(),
    })
    .unwrap_err();
    assert!(e.to_string().contains("not an array"), "{e}");
}

#[test]
fn requirement_verdicts_follow_the_mission_values_and_feed_the_stats() {
    // Six full SARA missions (separation to splashdown) with every dispersion of sara-mc.toml.
    let c = Campaign::new(CampaignSpec {
        text: SARA_MC.to_owned(),
        origin: "sara-mc.toml".to_owned(),
        seed: 3,
        runs: 6,
        files: files(),
        ..Default::default()
    })
    .unwrap();
    assert_eq!(c.phases().len(), 6);
    let rows = c.run_shard(sarasim::campaign::shard::Shard::WHOLE, Hooks::default());
    let t = ResultTable::from_rows(c.inputs(), rows);
    assert!(t.rows.iter().all(|r| r.status.is_ok()));
    let stats = campaign_stats(&info(&c), &t);
    assert_eq!(stats.requirements.len(), 4);
    // the integrator's work is a solver diagnostic: its own columns and stats block, never
    // among the physical outputs
    assert!(
        stats
            .outputs
            .iter()
            .all(|o| !o.name.contains("rhs_evaluations")),
        "a solver count among the outputs"
    );
    let solver: Vec<&str> = stats.solver.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(solver.len(), 6, "{solver:?}");
    assert!(
        solver.contains(&"solver.entry.rhs_evaluations"),
        "{solver:?}"
    );
    assert!(stats.solver.iter().all(|o| o.min.unwrap() > 0.0));
    for (req, s) in c.requirements().iter().zip(&stats.requirements) {
        let values = t.ok_column(&req.outputs[0]).unwrap();
        let verdicts = t.ok_column(&req.column()).unwrap();
        let mut met = 0;
        for (v, ok) in values.iter().zip(&verdicts) {
            assert!(v.is_finite(), "{}", req.name);
            // The limit is inclusive; verdicts are 1 or 0.
            let expected = if *v <= req.limit { 1.0 } else { 0.0 };
            assert!(
                (ok - expected).abs() < 1e-12,
                "{}: {v} vs {}",
                req.name,
                req.limit
            );
            met += usize::from(*v <= req.limit);
        }
        assert_eq!((s.successes, s.trials), (met, 6), "{}", req.name);
    }
}

#[test]
fn a_campaign_row_is_the_full_run_of_its_draw() {
    // Campaigns fly without the histories (MissionSpec::summaries_only); every output must be
    // that of the same draw flown with them, as `sarasim run` flies it.
    let c = Campaign::new(CampaignSpec {
        text: SARA_MC.to_owned(),
        origin: "sara-mc.toml".to_owned(),
        seed: 11,
        runs: 2,
        files: files(),
        ..Default::default()
    })
    .unwrap();
    let row = c.run_one(1);
    assert!(row.status.is_ok());
    let setup = c.run_setup(1).unwrap_or_else(|_| panic!("run 1 loads"));
    let full = sarasim::mission::run_with(&setup.spec, c.phases(), &setup.options).unwrap();
    assert!(full.phases.iter().all(|p| !p.history.is_empty()));
    let mut expected: Vec<(String, f64)> = Vec::new();
    for p in &full.phases {
        for e in p.summary.entries() {
            expected.push((format!("{}.{}", p.phase, e.key), e.value));
        }
    }
    for e in sarasim::mission::MissionSummary::of(&full)
        .to_summary()
        .entries()
    {
        expected.push((format!("mission.{}", e.key), e.value));
    }
    assert!(expected.len() > 100);
    for (key, value) in expected {
        let got = row
            .outputs
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v)
            .unwrap_or_else(|| panic!("{key} missing from the row"));
        assert_eq!(got.to_bits(), value.to_bits(), "{key}: {got} vs {value}");
    }
}
