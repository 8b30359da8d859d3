//! A key given twice is refused (exit 2, naming the key and pointing at the second one):
//! two `--vary` of one key in a sweep, two `--set` of one key, two `[[dispersions]]` of one
//! key. Run, each would label rows or columns with values that were not flown.

mod common;
use common::{SARA_MC, sarasim, scratch};

const SARA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/sara.toml");

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn two_vary_of_one_key_exit_2_naming_the_key() {
    // The reproducer: rows labelled 0 and 1 had flown 5 and 6.
    let o = sarasim(&[
        "sweep",
        SARA,
        "--phase",
        "separation",
        "--vary",
        "separation.offset_mm=0:1:1",
        "--vary",
        "separation.offset_mm=5:6:1",
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("`separation.offset_mm`"), "{e}");
    assert!(e.contains("given twice"), "{e}");
    assert!(e.contains("--vary argument 2"), "points at the second: {e}");
    assert!(e.contains("--vary argument 1"), "names the first: {e}");
    assert!(o.stdout.is_empty(), "no table");
}

#[test]
fn a_vary_of_a_key_also_set_exits_2() {
    let o = sarasim(&[
        "sweep",
        SARA,
        "--phase",
        "separation",
        "--set",
        "separation.offset_mm=20",
        "--vary",
        "separation.offset_mm=5:6:1",
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("--set argument 1"), "{e}");
}

#[test]
fn two_set_of_one_key_exit_2_in_run_and_montecarlo() {
    let o = sarasim(&[
        "run",
        SARA,
        "--phase",
        "separation",
        "--set",
        "platform.mass_kg=200",
        "--set",
        "separation.offset_mm=30",
        "--set",
        "platform.mass_kg=210",
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("`platform.mass_kg`"), "{e}");
    assert!(e.contains("--set argument 3"), "points at the second: {e}");
    assert!(e.contains("platform.mass_kg=200"), "quotes the first: {e}");

    let o = sarasim(&[
        "montecarlo",
        SARA_MC,
        "--runs",
        "2",
        "--phase",
        "separation",
        "--set",
        "seed_not_a_key.x=1",
        "--set",
        "seed_not_a_key.x=2",
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("given twice"), "{e}");
}

#[test]
fn a_set_of_a_dispersed_key_still_sets_its_nominal() {
    // Not a duplicate: --set moves the nominal value the draws are made about.
    let o = sarasim(&[
        "montecarlo",
        SARA_MC,
        "--runs",
        "3",
        "--phase",
        "separation",
        "--set",
        "platform.mass_kg=400",
        "--all",
    ]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.contains("3 runs: 3 ok"), "{out}");
    let mass = out
        .lines()
        .find(|l| l.starts_with("  platform.mass_kg "))
        .unwrap_or_else(|| panic!("{out}"));
    let mean: f64 = mass.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!((mean - 400.0).abs() < 20.0, "{mass}");
}

#[test]
fn two_dispersions_of_one_key_exit_2_at_the_second() {
    let dir = scratch("dup-dispersions");
    let mut text = std::fs::read_to_string(SARA).unwrap();
    text.push_str(
        "\n[[dispersions]]\nkey = \"platform.mass_kg\"\ndistribution = \"normal\"\nsigma = 1.0\n\
         \n[[dispersions]]\nkey = \"separation.offset_mm\"\ndistribution = \"normal\"\nsigma = 1.0\n\
         \n[[dispersions]]\nkey = \"platform.mass_kg\"\ndistribution = \"normal\"\nsigma = 5.0\n",
    );
    let path = dir.join("dup.toml");
    std::fs::write(&path, &text).unwrap();
    let second_line = text.lines().count() - 2;
    let o = sarasim(&[
        "montecarlo",
        &path.display().to_string(),
        "--runs",
        "2",
        "--phase",
        "separation",
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("dispersions[2].key"), "{e}");
    assert!(e.contains("also by dispersions[0]"), "{e}");
    assert!(e.contains(&format!("dup.toml:{second_line}:")), "{e}");
}

#[test]
fn a_star_key_and_one_of_its_elements_exit_2() {
    let dir = scratch("dup-star");
    let mut text = std::fs::read_to_string(SARA).unwrap();
    text.push_str(
        "\n[[dispersions]]\nkey = \"separation.springs[*].force_scale\"\ndistribution = \"normal\"\nsigma = 0.01\n\
         \n[[dispersions]]\nkey = \"separation.springs[1].force_scale\"\ndistribution = \"normal\"\nsigma = 0.01\n",
    );
    let path = dir.join("star.toml");
    std::fs::write(&path, &text).unwrap();
    let o = sarasim(&[
        "montecarlo",
        &path.display().to_string(),
        "--runs",
        "2",
        "--phase",
        "separation",
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("separation.springs[1].force_scale"), "{e}");
    assert!(e.contains("dispersed twice"), "{e}");
}
