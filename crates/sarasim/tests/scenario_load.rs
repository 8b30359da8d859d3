//! The scenario loader against the bundled SARA scenario: the paper's values arrive in SI, and
//! every kind of rejection (wrong type, unknown key, bad value, bad `--set`) names the key path
//! and the line and column (or the `--set` argument) it comes from.

use sarasim::scenario::{Diagnostic, Origin, Override, ScenarioError, load_str};

const SARA: &str = include_str!("../../../scenarios/sara.toml");

fn overrides(list: &[&str]) -> Vec<Override> {
    list.iter().map(|s| s.parse().unwrap()).collect()
}

fn load_err(text: &str, set: &[&str]) -> ScenarioError {
    match load_str(text, "sara.toml", &overrides(set)) {
        Ok(_) => panic!("expected a rejection"),
        Err(e) => e,
    }
}

/// The only diagnostic of `e`, with its path, line and column.
fn single(e: &ScenarioError) -> (&Diagnostic, String, usize, usize) {
    let ds = e.diagnostics();
    assert_eq!(ds.len(), 1, "{e}");
    let loc = ds[0].location.as_ref().expect("located");
    (
        &ds[0],
        ds[0].key_path.clone().unwrap_or_default(),
        loc.line,
        loc.column,
    )
}

/// Line (1-based) and column of the first occurrence of `needle` in `text`.
fn line_col(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).expect("needle in text");
    let line = text[..at].matches('\n').count() + 1;
    let col = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

#[test]
fn sara_scenario_loads_with_the_papers_values_in_si() {
    let s = load_str(SARA, "sara.toml", &[]).expect("sara.toml loads");
    let p = &s.spec.platform;
    assert!((p.mass_kg - 215.0).abs() < 1e-12);
    assert!((p.pitch_inertia_kg_m2 - 225.0).abs() < 1e-12);
    assert!((p.radius_m - 0.5).abs() < 1e-12);
    assert!((p.reference_length_m - 1.75).abs() < 1e-12);
    assert!((p.reference_area_m2 - std::f64::consts::PI * 0.25).abs() < 1e-12);
    assert!((p.experiment_distance_m - 0.4).abs() < 1e-12);
    let b = s.spec.booster.as_ref().expect("booster");
    assert!((b.mass_kg - 178.5).abs() < 1e-12);
    assert!((b.pitch_inertia_kg_m2 - 51.75).abs() < 1e-12);
    assert!((s.spec.environment.earth_radius_m - 6.371e6).abs() < 1e-6);
    assert!(s.overrides.is_empty());
}

#[test]
fn wrong_type_names_key_and_line() {
    let text = SARA.replacen("mass_kg = 215.0", "mass_kg = \"heavy\"", 1);
    let e = load_err(&text, &[]);
    assert!(matches!(e, ScenarioError::Schema(_)));
    let (d, path, line, col) = single(&e);
    assert_eq!(path, "platform.mass_kg");
    assert_eq!((line, col), line_col(&text, "\"heavy\""));
    assert!(d.message.contains("expected f64"), "{}", d.message);
    let shown = e.to_string();
    assert!(
        shown.contains(&format!("sara.toml:{line}:{col}")),
        "{shown}"
    );
    assert!(shown.contains("mass_kg = \"heavy\""), "{shown}");
}

#[test]
fn unknown_key_names_key_and_line() {
    let text = SARA.replacen("length_m = 1.75", "lenght_m = 1.75", 1);
    let e = load_err(&text, &[]);
    let (d, path, line, col) = single(&e);
    assert_eq!(path, "platform.lenght_m");
    assert_eq!((line, col), line_col(&text, "lenght_m"));
    assert!(d.message.contains("unknown field"), "{}", d.message);
}

#[test]
fn integrator_method_is_selected_by_name_and_unknown_names_are_rejected() {
    use sarasim::ode::Method;
    let auto = "method = \"auto\"";
    assert!(SARA.contains(auto), "sara.toml names the default method");
    let without = SARA.replacen(auto, "", 1);
    for text in [SARA, without.as_str()] {
        let s = load_str(text, "sara.toml", &[]).expect("sara.toml loads");
        // "auto" (the default): DOP853 for the stabilization and descent phases, DOPRI5 for
        // the others
        assert_eq!(
            s.spec.integrator.method,
            Method::Dopri5,
            "auto: the shared method"
        );
        let stab = s.spec.stabilization().expect("stabilization");
        assert_eq!(
            stab.integrator_method,
            Some(Method::Dop853),
            "auto: stabilization"
        );
        let descent = s.spec.descent().expect("descent");
        assert_eq!(
            descent.integrator_method,
            Some(Method::Dop853),
            "auto: descent"
        );
    }
    for (name, method) in [("dop853", Method::Dop853), ("dopri5", Method::Dopri5)] {
        let text = SARA.replacen(auto, &format!("method = \"{name}\""), 1);
        let s = load_str(&text, "sara.toml", &[]).expect("loads");
        assert_eq!(s.spec.integrator.method, method);
        let stab = s.spec.stabilization().expect("stabilization");
        assert_eq!(
            stab.integrator_method, None,
            "a named method applies to every phase"
        );
        let descent = s.spec.descent().expect("descent");
        assert_eq!(descent.integrator_method, None, "and to the descent");
        let set = format!("integrator.method=\"{name}\"");
        let s = load_str(SARA, "sara.toml", &overrides(&[&set])).expect("--set loads");
        assert_eq!(s.spec.integrator.method, method);
        assert_eq!(
            s.spec.stabilization().and_then(|p| p.integrator_method),
            None
        );
    }
    let text = SARA.replacen(auto, "method = \"rk45\"", 1);
    let e = load_err(&text, &[]);
    let (d, path, line, col) = single(&e);
    assert_eq!(path, "integrator.method");
    assert_eq!((line, col), line_col(&text, "\"rk45\""));
    assert!(
        d.message.contains("rk45") && d.message.contains("dop853"),
        "{}",
        d.message
    );
}

#[test]
fn unknown_section_is_rejected() {
    let text = format!("{SARA}\n[landing]\nx = 1\n");
    let e = load_err(&text, &[]);
    let (_, path, line, _) = single(&e);
    assert_eq!(path, "landing");
    assert_eq!(line, line_col(&text, "[landing]").0);
}

#[test]
fn missing_required_key_names_the_key_and_its_table() {
    let text = SARA.replacen("pitch_inertia_kg_m2 = 225.0", "", 1);
    let e = load_err(&text, &[]);
    let (_, path, line, _) = single(&e);
    assert_eq!(path, "platform.pitch_inertia_kg_m2");
    assert_eq!(line, line_col(&text, "[platform]").0);
}

#[test]
fn negative_mass_names_key_and_line() {
    let text = SARA.replacen("mass_kg = 178.5", "mass_kg = -178.5", 1);
    let e = load_err(&text, &[]);
    assert!(matches!(e, ScenarioError::Invalid(_)));
    let (d, path, line, col) = single(&e);
    assert_eq!(path, "booster.mass_kg");
    assert_eq!((line, col), line_col(&text, "-178.5"));
    assert!(d.message.contains("> 0"), "{}", d.message);
}

#[test]
fn nan_infinity_and_absurd_magnitudes_are_rejected() {
    for (bad, rule) in [("nan", "finite"), ("inf", "finite"), ("2.15e9", "absurd")] {
        let text = SARA.replacen("mass_kg = 215.0", &format!("mass_kg = {bad}"), 1);
        let e = load_err(&text, &[]);
        let (d, path, line, _) = single(&e);
        assert_eq!(path, "platform.mass_kg");
        assert_eq!(line, line_col(&text, bad).0);
        assert!(d.message.contains(rule), "{bad}: {}", d.message);
    }
}

#[test]
fn several_invalid_values_are_all_reported() {
    let text = SARA
        .replacen("mass_kg = 215.0", "mass_kg = -1", 1)
        .replacen("radius_m = 0.5 ", "radius_m = 0.0 ", 1)
        .replacen("rtol = 1e-9", "rtol = 0", 1);
    let e = load_err(&text, &[]);
    let paths: Vec<_> = e
        .diagnostics()
        .iter()
        .map(|d| d.key_path.clone().unwrap())
        .collect();
    assert_eq!(
        paths,
        ["platform.mass_kg", "platform.radius_m", "integrator.rtol"]
    );
    assert!(e.diagnostics().iter().all(|d| d.location.is_some()));
    assert!(e.to_string().starts_with("scenario has 3 invalid values"));
    let brief = e.brief();
    assert!(
        !brief.contains('\n') && brief.starts_with("`platform.mass_kg`: must be > 0"),
        "{brief}"
    );
}

#[test]
fn duplicate_key_is_a_syntax_error_at_its_line() {
    let text = SARA.replacen("mass_kg = 215.0", "mass_kg = 215.0\nmass_kg = 216.0", 1);
    let e = load_err(&text, &[]);
    assert!(matches!(e, ScenarioError::Syntax(_)));
    let (d, _, line, _) = single(&e);
    assert_eq!(line, line_col(&text, "mass_kg = 216.0").0);
    assert!(
        d.message.contains("duplicate key `mass_kg`"),
        "{}",
        d.message
    );
}

#[test]
fn integers_are_accepted_where_floats_are_expected() {
    let text = SARA.replacen("mass_kg = 215.0", "mass_kg = 215", 1);
    let s = load_str(&text, "sara.toml", &[]).unwrap();
    assert!((s.spec.platform.mass_kg - 215.0).abs() < 1e-12);
}

#[test]
fn set_changes_a_value_and_creates_missing_tables() {
    let s = load_str(
        SARA,
        "sara.toml",
        &overrides(&[
            "platform.mass_kg=290",
            "environment.atmosphere=exponential",
            "environment.wind={ model = \"constant\", speed_m_s = 5, direction_deg = 90 }",
        ]),
    )
    .unwrap();
    assert!((s.spec.platform.mass_kg - 290.0).abs() < 1e-12);
    assert!(matches!(
        s.spec.environment.atmosphere,
        sarasim::atmosphere::AtmosphereModel::Exponential(_)
    ));
    let w = s.spec.environment.wind.velocity_m_s(1000.0);
    assert!(w[0].abs() < 1e-9 && (w[1] - 5.0).abs() < 1e-9);
    // A model-specific key inside a shorthand string is an error that says so.
    let e = load_err(SARA, &["environment.atmosphere.model=exponential"]);
    assert!(e.to_string().contains("is a string, not a table"), "{e}");
    // A table absent from the file is created on the way.
    let minimal = "[platform]\nmass_kg = 1\npitch_inertia_kg_m2 = 1\nradius_m = 1\nlength_m = 1\n";
    let s = load_str(
        minimal,
        "minimal.toml",
        &overrides(&["booster.mass_kg=100", "booster.pitch_inertia_kg_m2=20"]),
    )
    .unwrap();
    let b = s.spec.booster.unwrap();
    assert!((b.mass_kg - 100.0).abs() < 1e-12);
    assert!(
        (b.radius_m - 1.0).abs() < 1e-12,
        "defaults to the platform radius"
    );
}

#[test]
fn a_booster_outline_without_a_default_is_an_error_only_where_a_phase_uses_it() {
    // J_b/m_b = 0.2 m² < R²/4 = 0.25 m²: no solid cylinder has this inertia, so the length has
    // no default; the separation's springs and the restrainer's contact need the outline
    let sara_flat = SARA.replace("length_m = 1.65\n", "");
    // (planar: the 3-D separation's booster roll inertia, ½ m R² = 50 kg m² by default, is
    // no mass distribution's beside this pitch inertia; that check is not this test's)
    let flat = [
        "booster.mass_kg=100",
        "booster.pitch_inertia_kg_m2=20",
        "booster.radius_m=1",
        "dynamics.model=planar",
    ];
    let e = load_err(&sara_flat, &flat);
    assert!(
        e.to_string().contains("booster.length_m") && e.to_string().contains("no solid cylinder"),
        "{e}"
    );
    let s = load_str(
        &sara_flat,
        "sara.toml",
        &overrides(&[flat[0], flat[1], flat[2], flat[3], "booster.length_m=3"]),
    )
    .unwrap();
    assert!((s.spec.booster.unwrap().length_m - 3.0).abs() < 1e-15);
}

#[test]
fn set_with_bad_value_points_at_the_argument() {
    let e = load_err(SARA, &["platform.radius_m=1", "platform.mass_kg=-5"]);
    let (d, path, line, col) = single(&e);
    assert_eq!(path, "platform.mass_kg");
    let loc = d.location.as_ref().unwrap();
    assert_eq!(loc.origin, Origin::Override(1));
    assert_eq!((line, col), (1, "platform.mass_kg=".len() + 1));
    assert!(e.to_string().contains("--set platform.mass_kg=-5"), "{e}");

    let e = load_err(SARA, &["platform.mass_kg=heavy"]);
    assert!(matches!(e, ScenarioError::Schema(_)));
    let (d, path, _, _) = single(&e);
    assert_eq!(path, "platform.mass_kg");
    assert_eq!(d.location.as_ref().unwrap().origin, Origin::Override(0));

    let e = load_err(SARA, &["platform.mass_kg=[1,"]);
    assert!(matches!(e, ScenarioError::Override(_)));
    assert_eq!(single(&e).1, "platform.mass_kg");
}

#[test]
fn set_with_bad_path_names_the_path() {
    let e = load_err(SARA, &["platform.mas_kg=5"]);
    let (d, path, _, col) = single(&e);
    assert_eq!(path, "platform.mas_kg");
    assert_eq!(col, 1);
    assert_eq!(d.location.as_ref().unwrap().origin, Origin::Override(0));
    assert!(
        d.message.contains("unknown field `mas_kg`"),
        "{}",
        d.message
    );

    let e = load_err(SARA, &["nosuch.section.key=1"]);
    assert_eq!(single(&e).1, "nosuch");

    let e = load_err(SARA, &["platform.mass_kg.sub=1"]);
    assert!(matches!(e, ScenarioError::Override(_)));
    assert!(e.to_string().contains("is a float, not a table"), "{e}");

    assert!("platform..mass_kg=1".parse::<Override>().is_err());
    assert!("platform.mass_kg".parse::<Override>().is_err());
}

#[test]
fn model_specific_keys_are_checked_against_the_model() {
    let e = load_err(SARA, &["environment.wind=power_law"]);
    let paths: Vec<_> = e
        .diagnostics()
        .iter()
        .map(|d| d.key_path.clone().unwrap())
        .collect();
    assert_eq!(
        paths,
        [
            "environment.wind.reference_speed_m_s",
            "environment.wind.reference_height_m"
        ]
    );
    let e = load_err(SARA, &["environment.atmosphere={ scale_height_km = 7 }"]);
    assert_eq!(single(&e).1, "environment.atmosphere.scale_height_km");
}
