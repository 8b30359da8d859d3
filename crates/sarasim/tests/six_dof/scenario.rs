//! The `[dynamics]` key and the platform's inertia through the loader.

use crate::common::*;

fn load(sets: &[&str]) -> Result<Scenario, sarasim::scenario::ScenarioError> {
    let text = include_str!("../../../../scenarios/sara.toml");
    let overrides: Vec<Override> = sets
        .iter()
        .map(|s| s.parse().unwrap_or_else(|e| panic!("{s}: {e}")))
        .collect();
    sarasim::scenario::load_str(text, "scenarios/sara.toml", &overrides)
}

#[test]
fn the_dynamics_model_defaults_to_planar_and_six_dof_warns_of_the_planar_paper_models() {
    // without a [dynamics] table a scenario flies planar; sara.toml chooses six_dof
    assert_eq!(DynamicsModel::default(), DynamicsModel::Planar);
    assert_eq!(sara(&[]).spec.dynamics, DynamicsModel::SixDof);
    let planar = sara(&["dynamics.model=planar"]);
    assert_eq!(planar.spec.dynamics, DynamicsModel::Planar);
    assert!(
        !planar
            .warnings
            .iter()
            .any(|w| w.key_path.as_deref() == Some("dynamics.model"))
    );
    // every phase of the bundled scenario flies in three dimensions: no warning
    let six = sara(&["dynamics.model=six_dof"]);
    assert_eq!(six.spec.dynamics, DynamicsModel::SixDof);
    assert!(
        !six.warnings
            .iter()
            .any(|w| w.key_path.as_deref() == Some("dynamics.model")),
        "{:?}",
        six.warnings
    );
    let paper = sara(&["dynamics.model=six_dof", "restrainer.model=paper"]);
    let w = paper
        .warnings
        .iter()
        .find(|w| w.key_path.as_deref() == Some("dynamics.model"))
        .unwrap();
    // the pin-stop separation, the tether restrainer, the coast, entry, stabilisation and
    // descent fly in three dimensions, the separation's and the restrainer's paper models
    // planar
    assert!(
        w.message.contains(
            "flies the separation (pin-stop), restrainer (tether), coast, entry, \
             stabilization and descent in three dimensions; restrainer (model = \"paper\") have"
        ),
        "{}",
        w.message
    );
    let paper = sara(&["dynamics.model=six_dof", "separation.model=paper"]);
    let w = paper
        .warnings
        .iter()
        .find(|w| w.key_path.as_deref() == Some("dynamics.model"))
        .unwrap();
    assert!(
        w.message.contains("separation (model = \"paper\")"),
        "{}",
        w.message
    );
    // the roll inertia's default: ½ m R² (215 kg, R = 0.5 m)
    assert!((six.spec.platform.roll_inertia_kg_m2 - 26.875).abs() < 1e-12);
    assert!(
        six.spec
            .platform
            .inertia_products_kg_m2
            .iter()
            .all(|v| v.abs() < 1e-300)
    );
}

#[test]
fn a_bad_model_and_an_impossible_inertia_are_located_errors() {
    let e = load(&["dynamics.model=sixdof"])
        .err()
        .unwrap_or_else(|| panic!("an unknown model is an error"));
    let text = e.to_string();
    assert!(
        text.contains("six_dof") && text.contains("planar"),
        "{text}"
    );
    assert!(
        e.diagnostics()
            .iter()
            .any(|d| d.key_path.as_deref() == Some("dynamics.model")),
        "{e:?}"
    );
    // I_xx > I_yy + I_zz is no mass distribution's: an error under six_dof only
    let impossible = ["platform.roll_inertia_kg_m2=500", "dynamics.model=six_dof"];
    let e = load(&impossible)
        .err()
        .unwrap_or_else(|| panic!("an impossible tensor is an error under six_dof"));
    assert!(
        e.diagnostics()
            .iter()
            .any(|d| d.key_path.as_deref() == Some("platform.roll_inertia_kg_m2")),
        "{e:?}"
    );
    assert!(
        load(&[impossible[0], "dynamics.model=planar"]).is_ok(),
        "planar does not read the roll inertia"
    );
    let e = load(&["platform.roll_inertia_kg_m2=-1"])
        .err()
        .unwrap_or_else(|| panic!("a negative inertia is an error"));
    assert!(e.to_string().contains("roll_inertia_kg_m2"), "{e}");
}

#[test]
fn the_sara_scenario_flies_entry_stabilization_and_descent_in_six_dof() {
    // six_dof entry and stabilisation hand their 3-D part on to the descent in three
    // dimensions, which ends with its own
    let scenario = sara(&["dynamics.model=six_dof"]);
    let phases = [
        PhaseName::Entry,
        PhaseName::Stabilization,
        PhaseName::Descent,
    ];
    let r = mission::run(&scenario.spec, &phases).unwrap_or_else(|e| panic!("{e}"));
    let entry = r
        .phase(PhaseName::Entry)
        .unwrap_or_else(|| panic!("entry ran"));
    let stab = r
        .phase(PhaseName::Stabilization)
        .unwrap_or_else(|| panic!("stab ran"));
    let descent = r
        .phase(PhaseName::Descent)
        .unwrap_or_else(|| panic!("descent ran"));
    assert!(entry.end.motion_3d.is_some() && stab.end.motion_3d.is_some());
    assert!(descent.end.motion_3d.is_some());
    assert!(entry.history.column_index("beta_deg").is_some());
    assert!(descent.history.column_index("swing_deg").is_some());
    assert!(descent.end.altitude_m.abs() < 1.0);
    // the boundary: the stabilisation starts where the entry ended
    let last = entry
        .history
        .last()
        .map(<[f64]>::to_vec)
        .unwrap_or_default();
    let first = stab.history.row(0).map(<[f64]>::to_vec).unwrap_or_default();
    for col in [
        "t_s",
        "altitude_m",
        "total_aoa_deg",
        "beta_deg",
        "yaw_rate_rad_s",
    ] {
        let i = entry.history.column_index(col).unwrap_or(usize::MAX);
        let j = stab.history.column_index(col).unwrap_or(usize::MAX);
        assert!(
            (last[i] - first[j]).abs() < 1e-9,
            "{col} jumps: {} vs {}",
            last[i],
            first[j]
        );
    }
    // and the descent where the stabilisation ended: its 3-D attitude, rates and crossrange
    let last = stab.history.last().map(<[f64]>::to_vec).unwrap_or_default();
    let first = descent
        .history
        .row(0)
        .map(<[f64]>::to_vec)
        .unwrap_or_default();
    for col in [
        "t_s",
        "altitude_m",
        "crossrange_m",
        "aoa_deg",
        "total_aoa_deg",
        "beta_deg",
        "pitch_rate_rad_s",
        "roll_rate_rad_s",
        "yaw_rate_rad_s",
    ] {
        let i = stab.history.column_index(col).unwrap_or(usize::MAX);
        let j = descent.history.column_index(col).unwrap_or(usize::MAX);
        assert!(
            (last[i] - first[j]).abs() < 1e-9,
            "{col} jumps into the descent: {} vs {}",
            last[i],
            first[j]
        );
    }
}

#[test]
fn an_entry_attitude_override_starts_from_the_planar_configuration() {
    // initial_aoa_deg / initial_pitch_rate_rad_s set a planar attitude: the incoming 3-D part
    // no longer describes the start and is dropped; without an override it is kept
    let spec = sara(&["dynamics.model=six_dof"]).spec;
    let stab = mission::run(&spec, &[PhaseName::Entry]).unwrap_or_else(|e| panic!("{e}"));
    let end = stab.phases[0].end;
    assert!(end.motion_3d.is_some());
    let mut params = spec
        .entry()
        .cloned()
        .unwrap_or_else(|| panic!("sara has [entry]"));
    assert_eq!(params.apply_overrides(&end).motion_3d, end.motion_3d);
    params.initial_aoa_rad = Some(0.1);
    let s = params.apply_overrides(&end);
    assert!(s.motion_3d.is_none());
    assert!((s.angle_of_attack_rad() - 0.1).abs() < 1e-12);
    params.initial_aoa_rad = None;
    params.initial_pitch_rate_rad_s = Some(0.2);
    assert!(params.apply_overrides(&end).motion_3d.is_none());
}

/// The separation's 3-D keys: the booster's roll inertia (default ½ m_b R²) is checked as a
/// tensor under six_dof, and the skew azimuth and tilts are ignored, with a warning at their
/// keys, by the planar separation.
#[test]
fn the_separations_three_dimensional_keys_are_checked_and_warned_of() {
    let six = sara(&["dynamics.model=six_dof"]);
    let b = six.spec.booster.unwrap();
    assert!((b.roll_inertia_kg_m2 - 0.5 * b.mass_kg * b.radius_m * b.radius_m).abs() < 1e-12);
    // roll > 2 × pitch: no mass distribution has it
    let e = load(&["dynamics.model=six_dof", "booster.roll_inertia_kg_m2=200"])
        .err()
        .unwrap_or_else(|| panic!("an impossible booster tensor is an error"));
    assert!(
        e.diagnostics()
            .iter()
            .any(|d| d.key_path.as_deref() == Some("booster.roll_inertia_kg_m2")),
        "{e:?}"
    );
    // planar: the same value is not used, so not an error
    assert!(load(&["booster.roll_inertia_kg_m2=200", "dynamics.model=planar"]).is_ok());
    let planar = sara(&[
        "dynamics.model=planar",
        "separation.skew_azimuth_deg=30",
        "separation.tilts_deg=[1,0,0,0,0,0,0,0,0,0,0,0]",
    ]);
    for key in ["separation.skew_azimuth_deg", "separation.tilts_deg"] {
        assert!(
            planar
                .warnings
                .iter()
                .any(|w| w.key_path.as_deref() == Some(key) && w.message.contains("ignored")),
            "{key}: {:?}",
            planar.warnings
        );
    }
}
