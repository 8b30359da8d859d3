//! Requirements on any output (`[[requirements.limits]]`): what the loader accepts and where it
//! points when it does not, and the descent's recovery outputs they are written against (the
//! splashdown speed's vertical and horizontal parts, the dynamic pressure at line stretch).

use sarasim::mission::{self, Sense, Verdict, evaluate};
use sarasim::phase::PhaseName;
use sarasim::scenario::{ScenarioError, load_str};

const SARA: &str = include_str!("../../../scenarios/sara.toml");

/// sara.toml with `tail` appended.
fn with(tail: &str) -> String {
    format!("{SARA}\n{tail}\n")
}

fn load_err(text: &str) -> ScenarioError {
    match load_str(text, "sara.toml", &[]) {
        Ok(_) => panic!("expected a rejection"),
        Err(e) => e,
    }
}

/// The only diagnostic's key path, its line, and its message.
fn single(text: &str) -> (String, usize, String) {
    let e = load_err(text);
    let ds = e.diagnostics();
    assert_eq!(ds.len(), 1, "{e}");
    let line = ds[0].location.as_ref().expect("located").line;
    (
        ds[0].key_path.clone().unwrap_or_default(),
        line,
        ds[0].message.clone(),
    )
}

fn line_of(text: &str, needle: &str) -> usize {
    let at = text.rfind(needle).expect("needle in text");
    text[..at].matches('\n').count() + 1
}

#[test]
fn limits_load_with_their_output_sense_bound_and_name() {
    let text = with(
        "[requirements]\nmax_splashdown_speed_m_s = 12.0\n\n\
         [[requirements.limits]]\noutput = \"descent.opening_load_main_n\"\nmax = 50e3\n\n\
         [[requirements.limits]]\noutput = \"mission.vertical_speed_splashdown_m_s\"\nmin = 2.0\n\
         name = \"not_too_slow\"\n",
    );
    let s = load_str(&text, "sara.toml", &[]).expect("loads");
    let r = &s.requirements;
    assert_eq!(r.max_splashdown_speed_m_s, Some(12.0));
    assert_eq!(r.limits.len(), 2);
    assert_eq!(r.limits[0].output, "descent.opening_load_main_n");
    assert_eq!(r.limits[0].name, "descent.opening_load_main_n.max");
    assert_eq!(r.limits[0].sense, Sense::Max);
    assert!((r.limits[0].bound - 50e3).abs() < 1e-9);
    assert_eq!(r.limits[1].name, "not_too_slow");
    assert_eq!(r.limits[1].sense, Sense::Min);
    let names: Vec<String> = r.outputs().into_iter().map(|(n, ..)| n).collect();
    assert_eq!(
        names,
        [
            "max_splashdown_speed_m_s",
            "descent.opening_load_main_n.max",
            "not_too_slow"
        ]
    );
}

#[test]
fn an_unknown_mission_key_is_located_and_the_message_lists_the_keys() {
    let text =
        with("[[requirements.limits]]\noutput = \"mission.vertical_splashdown_m_s\"\nmax = 8.0\n");
    let (path, line, message) = single(&text);
    assert_eq!(path, "requirements.limits[0].output");
    assert_eq!(line, line_of(&text, "output ="));
    assert!(
        message.contains("no key `vertical_splashdown_m_s`"),
        "{message}"
    );
    assert!(
        message.contains("vertical_speed_splashdown_m_s"),
        "{message}"
    );
}

#[test]
fn an_output_that_is_not_phase_dot_key_is_located() {
    for (output, says) in [
        ("velocity_splashdown_m_s", "<phase>.<summary key>"),
        ("landing.velocity_m_s", "neither a phase"),
        ("trajdin.drift_m", "`descent.drift_m`"),
        ("descent.", "<phase>.<summary key>"),
    ] {
        let text = with(&format!(
            "[[requirements.limits]]\noutput = \"{output}\"\nmax = 8.0\n"
        ));
        let (path, line, message) = single(&text);
        assert_eq!(path, "requirements.limits[0].output", "{output}");
        assert_eq!(line, line_of(&text, "output ="), "{output}");
        assert!(message.contains(says), "{output}: {message}");
    }
}

#[test]
fn a_limit_needs_exactly_one_finite_bound_and_a_name_of_its_own() {
    let base = "[[requirements.limits]]\noutput = \"descent.drift_m\"\n";
    let (path, _, message) = single(&with(&format!("{base}max = 1.0\nmin = 0.5\n")));
    assert_eq!(path, "requirements.limits[0].min");
    assert!(message.contains("not both"), "{message}");
    let (path, _, message) = single(&with(base));
    assert_eq!(path, "requirements.limits[0]");
    assert!(message.contains("`max = ...`"), "{message}");
    let (path, _, _) = single(&with(&format!("{base}max = nan\n")));
    assert_eq!(path, "requirements.limits[0].max");
    let (path, _, message) = single(&with(&format!(
        "[requirements]\nmax_g_m = 1e-5\n\n{base}max = 1.0\nname = \"max_g_m\"\n"
    )));
    assert_eq!(path, "requirements.limits[0].name");
    assert!(message.contains("already set"), "{message}");
    let (path, _, message) = single(&with(&format!("{base}max = 1.0\nkey = \"x\"\n")));
    assert!(path.starts_with("requirements.limits"), "{path}");
    assert!(message.contains("key"), "{message}");
}

/// US Standard Atmosphere 1976 densities (NOAA-S/T 76-1562, Table I, geometric altitude).
const RHO_6000_M: f64 = 0.660_11;
const RHO_4500_M: f64 = 0.777_04;

#[test]
fn dynamic_pressure_at_line_stretch_is_half_rho_v_squared_of_the_standard_atmosphere() {
    // The descent alone, from its initial state (6 km, 135 m/s, still air): the drag chute
    // stretches its lines at the start, the main at H_p = 4.5 km.
    let s = load_str(SARA, "sara.toml", &[]).unwrap();
    let r = mission::run(&s.spec, &[PhaseName::Descent]).unwrap();
    let d = &r.phase(PhaseName::Descent).unwrap().summary;
    let get = |k: &str| d.get(k).unwrap_or_else(|| panic!("{k}"));
    let q_drag = get("dynamic_pressure_deploy_drag_pa");
    let want = 0.5 * RHO_6000_M * 135.0 * 135.0;
    assert!((q_drag / want - 1.0).abs() < 1e-4, "{q_drag} vs {want}");
    assert!((get("altitude_deploy_main_m") - 4500.0).abs() < 0.01);
    let v = get("velocity_deploy_main_m_s");
    let q_main = get("dynamic_pressure_deploy_main_pa");
    let want = 0.5 * RHO_4500_M * v * v;
    assert!((q_main / want - 1.0).abs() < 1e-4, "{q_main} vs {want}");
}

#[test]
fn splashdown_speed_splits_into_a_vertical_part_and_the_wind_drift() {
    // In a constant 5 m/s wind the capsule under its main drifts with the air: at splashdown
    // its horizontal speed is the wind's, its vertical speed the magnitude of the vertical
    // velocity, and the two make up the speed.
    let text = SARA.replacen(
        "wind = \"none\"",
        "wind = { model = \"constant\", speed_m_s = 5.0, direction_deg = 30.0 }",
        1,
    );
    let s = load_str(&text, "sara.toml", &[]).unwrap();
    let r = mission::run(&s.spec, &[PhaseName::Descent]).unwrap();
    let d = &r.phase(PhaseName::Descent).unwrap().summary;
    let get = |k: &str| d.get(k).unwrap_or_else(|| panic!("{k}"));
    let v = get("velocity_splashdown_m_s");
    let vertical = get("vertical_speed_splashdown_m_s");
    let horizontal = get("horizontal_speed_splashdown_m_s");
    assert!((vertical + get("vertical_velocity_splashdown_m_s")).abs() < 1e-12);
    assert!(vertical > 0.0);
    assert!((vertical.hypot(horizontal) / v - 1.0).abs() < 1e-12);
    assert!((horizontal - 5.0).abs() < 0.05, "{horizontal}");
    // The mission block carries the same values.
    let m = mission::MissionSummary::of(&r).to_summary();
    assert_eq!(
        m.get("vertical_speed_splashdown_m_s").map(f64::to_bits),
        Some(vertical.to_bits())
    );
    assert_eq!(
        m.get("horizontal_speed_splashdown_m_s").map(f64::to_bits),
        Some(horizontal.to_bits())
    );
    // A requirement on them: vertical within 8 m/s (violated: SARA lands at about 10 m/s), drift
    // speed at least 4 m/s (met).
    let text = format!(
        "{text}\n[[requirements.limits]]\noutput = \"mission.vertical_speed_splashdown_m_s\"\n\
         max = 8.0\n\n[[requirements.limits]]\noutput = \"descent.horizontal_speed_splashdown_m_s\"\n\
         min = 4.0\n"
    );
    let s = load_str(&text, "sara.toml", &[]).unwrap();
    let checks = evaluate(&s.requirements, &r);
    let verdicts: Vec<Verdict> = checks.iter().map(|c| c.verdict).collect();
    assert_eq!(verdicts, [Verdict::Violated, Verdict::Met], "{checks:#?}");
}
