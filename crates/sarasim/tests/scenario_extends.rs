//! Scenarios that extend another (`extends = "base.toml"`): the merge (tables key by key,
//! arrays replaced), errors located in the file that holds the key, cycles and long chains
//! refused, paths relative to the file that names them, and scenarios/sara-mc.toml as
//! sara.toml plus its campaign.

use std::cell::RefCell;
use std::collections::BTreeMap;

use sarasim::scenario::{
    Document, Origin, Override, Scenario, ScenarioError, load_str, load_str_with,
};

const SARA: &str = include_str!("../../../scenarios/sara.toml");
const SARA_MC: &str = include_str!("../../../scenarios/sara-mc.toml");

/// Loads `text` (named `origin`) with `files` as the only files there are; also returns the
/// names the loader asked for, in order.
fn load_in(
    origin: &str,
    text: &str,
    files: &[(&str, &str)],
    set: &[&str],
) -> (Result<Scenario, ScenarioError>, Vec<String>) {
    let map: BTreeMap<&str, &str> = files.iter().copied().collect();
    let asked = RefCell::new(Vec::new());
    let read = |name: &str| {
        asked.borrow_mut().push(name.to_owned());
        map.get(name)
            .map(|t| (*t).to_owned())
            .ok_or_else(|| format!("cannot read `{name}`: no such file"))
    };
    let o: Vec<Override> = set.iter().map(|s| s.parse().unwrap()).collect();
    let r = load_str_with(text, origin, &o, &read);
    (r, asked.into_inner())
}

fn located(e: &ScenarioError) -> (String, String, usize) {
    let ds = e.diagnostics();
    assert_eq!(ds.len(), 1, "{e}");
    let loc = ds[0].location.as_ref().expect("located");
    (
        ds[0].key_path.clone().unwrap_or_default(),
        loc.label.clone(),
        loc.line,
    )
}

fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).expect("needle")]
        .matches('\n')
        .count()
        + 1
}

#[test]
fn sara_mc_is_sara_with_a_wind_its_requirements_and_dispersions() {
    let (mc, asked) = load_in(
        "scenarios/sara-mc.toml",
        SARA_MC,
        &[("sara.toml", SARA)],
        &[],
    );
    let mc = mc.expect("sara-mc.toml loads");
    assert_eq!(asked, ["sara.toml"]);
    assert_eq!(mc.extends, ["sara.toml"]);
    // sara.toml with the three keys sara-mc.toml sets itself
    let nominal = load_str(
        SARA,
        "scenarios/sara.toml",
        &[
            "name=sara-mc".parse().unwrap(),
            Override::new(
                "description",
                "\"SARA Sub-orbital (scenarios/sara.toml) with Monte Carlo dispersions and \
                 requirements\"",
            )
            .unwrap(),
            Override::new(
                "environment.wind",
                "{ model = \"power_law\", reference_speed_m_s = 5.0, reference_height_m = 10.0, \
                 top_height_m = 1000.0, direction_deg = 0.0 }",
            )
            .unwrap(),
        ],
    )
    .expect("sara.toml loads");
    assert_eq!(mc.spec, nominal.spec);
    assert_eq!(mc.mission, nominal.mission);
    let mut file = mc.file.clone();
    assert!(file.requirements.take().is_some());
    assert_eq!(file.dispersions.take().map(|d| d.len()), Some(12));
    assert_eq!(file, nominal.file);
    // the campaign's nominal values are the merged document's
    let read = |name: &str| match name {
        "sara.toml" => Ok(SARA.to_owned()),
        _ => Err(format!("{name}: no such file")),
    };
    let doc = Document::parse_with(SARA_MC, "sara-mc.toml", &[], &read).unwrap();
    assert_eq!(
        doc.number("platform.mass_kg").map(f64::to_bits),
        Some(215f64.to_bits())
    );
    assert_eq!(doc.array_len("separation.springs"), Some(12));
}

#[test]
fn the_extending_file_overrides_keys_and_merges_tables_at_every_depth() {
    let ext = "extends = \"sara.toml\"\nname = \"heavy\"\n[platform]\nmass_kg = 300.0\n\
               [environment]\nwind = { model = \"constant\", speed_m_s = 3.0 }\n";
    let (s, _) = load_in("heavy.toml", ext, &[("sara.toml", SARA)], &[]);
    let s = s.unwrap();
    let sara = load_str(SARA, "sara.toml", &[]).unwrap();
    assert_eq!(s.file.name.as_deref(), Some("heavy"));
    assert_eq!(s.spec.platform.mass_kg.to_bits(), 300f64.to_bits());
    // the rest of [platform] and [environment] is sara.toml's
    assert_eq!(
        s.file.platform.pitch_inertia_kg_m2.to_bits(),
        sara.file.platform.pitch_inertia_kg_m2.to_bits()
    );
    assert_eq!(
        s.file.environment.atmosphere,
        sara.file.environment.atmosphere
    );
    assert_ne!(s.file.environment.wind, sara.file.environment.wind);
    assert_eq!(s.spec.separation(), sara.spec.separation());
    assert_eq!(s.file.description, sara.file.description);
    // --set goes on top of the merged chain
    let (s, _) = load_in(
        "heavy.toml",
        ext,
        &[("sara.toml", SARA)],
        &["platform.mass_kg=310"],
    );
    assert_eq!(s.unwrap().spec.platform.mass_kg.to_bits(), 310f64.to_bits());
}

#[test]
fn an_array_of_tables_in_the_extending_file_replaces_the_bases() {
    let ext = "extends = \"sara-mc.toml\"\n[[dispersions]]\nkey = \"platform.mass_kg\"\n\
               distribution = \"normal\"\nsigma = 1.0\n";
    let files = [("sara.toml", SARA), ("sara-mc.toml", SARA_MC)];
    let (s, asked) = load_in("one.toml", ext, &files, &[]);
    let s = s.unwrap();
    assert_eq!(asked, ["sara-mc.toml", "sara.toml"]);
    assert_eq!(s.extends, ["sara-mc.toml", "sara.toml"]);
    assert_eq!(s.dispersions.len(), 1);
    // sara-mc.toml's requirements come through the chain
    assert!(s.file.requirements.is_some());
}

#[test]
fn errors_name_the_file_line_and_column_the_key_is_in() {
    // a bad value in the base
    let base = SARA.replacen("mass_kg = 215.0", "mass_kg = -215.0", 1);
    let ext = "extends = \"sara.toml\"\nname = \"x\"\n";
    let (r, _) = load_in("cases/x.toml", ext, &[("sara.toml", &base)], &[]);
    let e = r.unwrap_err();
    let (key, label, line) = located(&e);
    assert_eq!(key, "platform.mass_kg");
    assert_eq!(label, "cases/sara.toml");
    assert_eq!(line, line_of(&base, "mass_kg = -215.0"));
    assert!(e.to_string().contains("--> cases/sara.toml:"), "{e}");
    // a bad value in the extending file, after the base's
    let ext = "extends = \"sara.toml\"\n\n[platform]\nmass_kg = -1.0\n";
    let (r, _) = load_in("x.toml", ext, &[("sara.toml", SARA)], &[]);
    let e = r.unwrap_err();
    assert_eq!(located(&e), ("platform.mass_kg".into(), "x.toml".into(), 4));
    let d = &e.diagnostics()[0];
    assert_eq!(
        d.location.as_ref().unwrap().origin,
        Origin::File("x.toml".into())
    );
    // an unknown key in the base
    let base = SARA.replacen("mass_kg = 215.0", "mass_kg = 215.0\nmas_kg = 1.0", 1);
    let (r, _) = load_in(
        "x.toml",
        "extends = \"sara.toml\"\n",
        &[("sara.toml", &base)],
        &[],
    );
    let e = r.unwrap_err();
    assert!(matches!(e, ScenarioError::Schema(_)), "{e}");
    let (_, label, line) = located(&e);
    assert_eq!(
        (label.as_str(), line),
        ("sara.toml", line_of(&base, "mas_kg"))
    );
    // a syntax error in the base
    let (r, _) = load_in(
        "x.toml",
        "extends = \"b.toml\"\n",
        &[("b.toml", "a = 1\nb = [\n")],
        &[],
    );
    let e = r.unwrap_err();
    assert!(matches!(e, ScenarioError::Syntax(_)), "{e}");
    let loc = e.diagnostics()[0].location.clone().unwrap();
    assert_eq!(loc.label, "b.toml");
}

#[test]
fn cycles_long_chains_missing_files_and_non_strings_are_refused() {
    let (r, _) = load_in(
        "a.toml",
        "extends = \"b.toml\"\n",
        &[("b.toml", "# b\nextends = \"a.toml\"\n"), ("a.toml", "x")],
        &[],
    );
    let e = r.unwrap_err();
    let (key, label, line) = located(&e);
    assert_eq!(
        (key.as_str(), label.as_str(), line),
        ("extends", "b.toml", 2)
    );
    assert!(
        e.to_string().contains("cycle: a.toml -> b.toml -> a.toml"),
        "{e}"
    );

    // f0 -> f1 -> ... -> f9: ten files, more than the bound
    let texts: Vec<(String, String)> = (1..10)
        .map(|i| {
            (
                format!("f{i}.toml"),
                format!("extends = \"f{}.toml\"\n", i + 1),
            )
        })
        .collect();
    let files: Vec<(&str, &str)> = texts
        .iter()
        .map(|(n, t)| (n.as_str(), t.as_str()))
        .collect();
    let (r, asked) = load_in("f0.toml", "extends = \"f1.toml\"\n", &files, &[]);
    let e = r.unwrap_err();
    assert!(e.to_string().contains("at most 8 files"), "{e}");
    assert_eq!(asked.len(), 7);

    let (r, _) = load_in("a.toml", "\nextends = \"gone.toml\"\n", &[], &[]);
    let e = r.unwrap_err();
    assert_eq!(located(&e), ("extends".into(), "a.toml".into(), 2));
    assert!(
        e.to_string()
            .contains("cannot read the scenario this file extends"),
        "{e}"
    );

    let (r, _) = load_in("a.toml", "extends = 3\n", &[], &[]);
    let e = r.unwrap_err();
    assert!(matches!(e, ScenarioError::Schema(_)), "{e}");
    assert!(e.to_string().contains("must be a string"), "{e}");

    // the loader without file access says so
    let e = load_str(SARA_MC, "sara-mc.toml", &[]).unwrap_err();
    assert!(e.to_string().contains("cannot read the scenario"), "{e}");
}

#[test]
fn paths_are_relative_to_the_file_that_names_them() {
    // cases/sub/x.toml extends ../base/b.toml, which extends sara.toml (next to it) and names
    // a damping table next to itself
    let base = SARA.replacen("value = -0.1\n", "table = \"damping.csv\"\n", 1);
    let b = format!(
        "extends = \"../sara.toml\"\n{}",
        "[aero.damping]\ntable = \"damping.csv\"\n"
    );
    let files = [
        ("../base/b.toml", b.as_str()),
        ("../sara.toml", base.as_str()),
    ];
    let (r, asked) = load_in(
        "cases/sub/x.toml",
        "extends = \"../base/b.toml\"\n",
        &files,
        &[],
    );
    assert_eq!(
        asked,
        ["../base/b.toml", "../sara.toml", "../base/damping.csv"]
    );
    let e = r.unwrap_err();
    let (key, label, _) = located(&e);
    assert_eq!(key, "aero.damping.table");
    assert_eq!(label, "cases/base/b.toml");
}
