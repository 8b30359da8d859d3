//! The mission layer against the bundled SARA scenario: the `[mission]` and `[requirements]`
//! tables load into SI options and limits, with the loader's key-path errors.

use sarasim::mission::MissionOptions;
use sarasim::mission::booster::DEFAULT_BOOSTER_WARNING_DISTANCE_M;
use sarasim::scenario::{Override, load_str};

const SARA: &str = include_str!("../../../scenarios/sara.toml");

fn set(list: &[&str]) -> Vec<Override> {
    list.iter().map(|s| s.parse().unwrap()).collect()
}

#[test]
fn mission_table_sets_the_booster_warning_distance() {
    let s = load_str(
        SARA,
        "sara.toml",
        &set(&["mission.booster_warning_distance_m=5"]),
    )
    .expect("loads");
    assert_eq!(
        s.mission,
        MissionOptions {
            booster_warning_distance_m: 5.0
        }
    );
    let text = SARA.replace("[mission]", "[mission_unused]");
    let s = load_str(&text, "sara.toml", &[]);
    // Without the table the default applies (the renamed table is an unknown key).
    assert!(s.is_err());
    let plain = load_str(
        "[platform]\nmass_kg = 215.0\npitch_inertia_kg_m2 = 225.0\nradius_m = 0.5\nlength_m = 1.75\n",
        "min.toml",
        &[],
    )
    .expect("minimal scenario");
    assert!(
        (plain.mission.booster_warning_distance_m - DEFAULT_BOOSTER_WARNING_DISTANCE_M).abs()
            < 1e-15
    );
}

#[test]
fn negative_warning_distance_is_rejected_with_its_key_path() {
    let err = load_str(
        SARA,
        "sara.toml",
        &set(&["mission.booster_warning_distance_m=-1"]),
    )
    .expect_err("rejected");
    let text = err.to_string();
    assert!(
        text.contains("mission.booster_warning_distance_m"),
        "{text}"
    );
}

#[test]
fn requirements_set_on_the_command_line_arrive_in_si() {
    let s = load_str(
        SARA,
        "sara.toml",
        &set(&[
            "requirements.max_g_m=1e-5",
            "requirements.max_aoa_at_deployment_deg=10",
            "requirements.max_splashdown_speed_m_s=12",
        ]),
    )
    .expect("loads");
    let r = &s.requirements;
    assert_eq!(r.max_g_m, Some(1e-5));
    let aoa = r.max_aoa_at_deployment_rad.expect("aoa limit");
    assert!((aoa - 10f64.to_radians()).abs() < 1e-15);
    assert_eq!(r.max_splashdown_speed_m_s, Some(12.0));
}

#[test]
fn start_sources_follow_the_chain_and_find_a_missing_start_before_running() {
    use sarasim::mission::{StartSource, start_sources};
    use sarasim::phase::PhaseName::*;
    let spec = load_str(SARA, "sara.toml", &[]).unwrap().spec;
    assert_eq!(
        start_sources(&spec, &[Descent, Coast, Entry]).unwrap(),
        vec![
            (Coast, StartSource::Initial),
            (Entry, StartSource::Previous(Coast)),
            (Descent, StartSource::Initial),
        ]
    );
    let mut bare = spec.clone();
    bare.coast_mut().unwrap().initial = None;
    assert!(matches!(
        start_sources(&bare, &[Coast]),
        Err(sarasim::SimError::NoStartState { phase: Coast })
    ));
    assert!(start_sources(&bare, &[Restrainer, Coast]).is_ok());
}

/// The columns every phase's history has, under the same names (mission.csv's).
const COMMON: [&str; 8] = [
    "t_s",
    "altitude_m",
    "downrange_m",
    "velocity_m_s",
    "flight_path_deg",
    "pitch_deg",
    "aoa_deg",
    "pitch_rate_rad_s",
];

fn nominal_mission() -> sarasim::mission::MissionResult {
    let s = load_str(SARA, "sara.toml", &[]).unwrap();
    let phases = s.spec.configured_phases();
    sarasim::mission::run_with(&s.spec, &phases, &s.mission).unwrap()
}

#[test]
fn every_angle_of_every_phase_is_wrapped_to_the_half_open_interval() {
    // descent.csv began at pitch_deg = -450.06 and jumped to -90 when the quasi-steady model
    // took over: every `_deg` output is in (-180, 180].
    let m = nominal_mission();
    assert_eq!(m.phases.len(), 6);
    for r in &m.phases {
        for (j, c) in r.history.columns().iter().enumerate() {
            if !c.ends_with("_deg") {
                continue;
            }
            for row in r.history.rows() {
                let a = row[j];
                assert!(a > -180.0 && a <= 180.0, "{}: {c} = {a}", r.phase);
            }
        }
        for e in r.summary.entries() {
            if e.key.ends_with("_deg") && e.value.is_finite() {
                assert!(
                    e.value > -180.0 && e.value <= 180.0,
                    "{}: {} = {}",
                    r.phase,
                    e.key,
                    e.value
                );
            }
        }
    }
    let d = m.phase(sarasim::phase::PhaseName::Descent).unwrap();
    let pitch = d.history.column("pitch_deg").unwrap();
    // nose down at the drogue's deployment (α ≈ 0.5° on a path ≈ 89.5° below the horizon),
    // wrapped to (−180°, 180°], not a multiple of 360° away (e.g. −450)
    let stab = m.phase(sarasim::phase::PhaseName::Stabilization).unwrap();
    let stab_pitch = stab.history.column("pitch_deg").unwrap();
    assert_eq!(pitch[0].to_bits(), stab_pitch.last().unwrap().to_bits());
    assert!((pitch[0] + 90.0).abs() < 2.0, "{}", pitch[0]);
}

#[test]
fn one_quantity_has_one_name_and_joins_up_across_phase_boundaries() {
    // Pitch rate was omega_p_rad_s, then pitch_rate_rad_s, then pitch_rate_deg_s; attitude
    // alpha_p_rad, then pitch_deg. Every phase now has the common columns, in the same units,
    // so each phase's first row continues the previous phase's last row.
    let m = nominal_mission();
    for r in &m.phases {
        for c in COMMON {
            assert!(r.history.column_index(c).is_some(), "{}: no {c}", r.phase);
        }
        for c in r.history.columns() {
            assert!(
                !c.ends_with("_deg_s") && !c.ends_with("_rad"),
                "{}: {c}",
                r.phase
            );
        }
    }
    for w in m.phases.windows(2) {
        let (a, b) = (w[0].history.last().unwrap(), w[1].history.row(0).unwrap());
        for c in COMMON {
            let (x, y) = (
                a[w[0].history.column_index(c).unwrap()],
                b[w[1].history.column_index(c).unwrap()],
            );
            // one quantity, one unit: the hand-over state is the same state (to the last
            // digits of the phases' own conversions)
            let tol = 1e-9 * x.abs().max(1.0);
            assert!(
                (x - y).abs() <= tol,
                "{c}: {} ends at {x}, {} starts at {y}",
                w[0].phase,
                w[1].phase
            );
        }
        let end = w[0].summary.get("mission_time_end_s").unwrap();
        let start = w[1].summary.get("mission_time_start_s").unwrap();
        // the same f64: the end state's time is the next phase's start time
        assert_eq!(
            end.to_bits(),
            start.to_bits(),
            "{} -> {}: {end} vs {start}",
            w[0].phase,
            w[1].phase
        );
    }
}

/// `sarasim run scenarios/sara.toml` is a physically valid flight: the restrainer's cord is torn
/// through (its booster end on the booster's front face, so the tension turns the booster
/// too), the bodies never touch, the coast's G_m from the pitch rate stays below the paper's
/// 1e-5 for a useful window, and no phase warns (neither a cord that is never released, nor
/// the booster overlapping the platform, nor G_m above 1e-5 for the whole coast).
#[test]
fn nominal_sara_mission_is_a_valid_flight_without_warnings() {
    use sarasim::mission;
    use sarasim::phase::PhaseName;
    let spec = load_str(SARA, "sara.toml", &[]).expect("loads").spec;
    let b = spec.booster.as_ref().unwrap();
    assert!((b.cg_from_front_m - b.length_m / 2.0).abs() < 1e-15 && b.cg_from_front_m > 0.5);
    let m = mission::run(&spec, &PhaseName::ALL).expect("flies");
    for p in &m.phases {
        assert!(p.warnings.is_empty(), "{}: {:?}", p.phase, p.warnings);
    }
    let r = m.phase(PhaseName::Restrainer).unwrap();
    assert_eq!(r.summary.get("impacts"), Some(0.0));
    assert!(r.summary.get("release_time_s").is_some_and(|t| t > 0.0));
    let sep = m.phase(PhaseName::Separation).unwrap();
    // The cord's pull on the booster's front face changes its rate (at its CG it could not).
    let w_b0 = sep.summary.get("booster_pitch_rate_end_rad_s").unwrap();
    let w_b1 = r.end.booster.unwrap().pitch_rate_rad_s;
    assert!((w_b1 - w_b0).abs() > 0.01, "{w_b0} -> {w_b1}");
    let coast = m.phase(PhaseName::Coast).unwrap();
    let g_m = coast.summary.get("g_m_rotation").unwrap();
    assert!(g_m < 1e-5, "{g_m}");
    assert!(coast.summary.get("time_below_1e-5_g_s").unwrap() > 250.0);
    assert!(m.phase(PhaseName::Descent).is_some());
}
