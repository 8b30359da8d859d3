//! The `[aero]` section of the bundled SARA scenario through the real loader (the default linear
//! law with the paper's values, and the Newtonian switch documented in `scenarios/sara.toml`,
//! `--set aero.model=newtonian --set platform.cg_from_nose_m=0.2`), and proof that coefficient
//! lookups allocate nothing: a counting global allocator counts allocations made on the test's
//! own thread.

use sarasim::aero::{AeroModel, PitchDamping, StaticModel};
use sarasim::scenario::{Override, load_str};

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

const SARA: &str = include_str!("../../../scenarios/sara.toml");

fn load(set: &[&str]) -> Result<sarasim::scenario::Scenario, String> {
    let o: Vec<Override> = set.iter().map(|s| s.parse().expect("override")).collect();
    load_str(SARA, "sara.toml", &o).map_err(|e| e.to_string())
}

#[test]
fn sara_aero_is_the_papers_linear_law_with_damping() {
    let s = load(&[]).unwrap();
    let a = s.spec.aero.expect("[aero] present");
    let StaticModel::Linear(l) = &a.model else {
        panic!("linear expected")
    };
    // C_mα = C_Nα (x_cp − x_cg)/l with the platform's l = 1.75 m.
    assert!((l.moment_slope_per_rad() - 1.25 * 0.363 / 1.75).abs() < 1e-12);
    assert_eq!(a.damping, PitchDamping::Constant(-0.1));
    assert!((a.activation_altitude_m - 100e3).abs() < 1e-9);
}

#[test]
fn newtonian_switch_with_forward_cg_reproduces_the_papers_slope_and_margin() {
    let s = load(&["aero.model=newtonian", "platform.cg_from_nose_m=0.2"]).unwrap();
    let a = s.spec.aero.expect("[aero] present");
    let StaticModel::Newtonian(n) = &a.model else {
        panic!("newtonian expected")
    };
    let h = 1e-3;
    let c = n.model.coefficients(h, 7.0);
    let margin = -c.moment * 1.75 / c.normal;
    assert!((c.normal / h - 1.25).abs() < 0.02, "C_Nα {}", c.normal / h);
    assert!((margin - 0.363).abs() < 0.01, "x_cp - x_cg {margin}");
    // With the default CG (length/2) the same shape is statically unstable, as the file warns.
    let s = load(&["aero.model=newtonian"]).unwrap();
    let a = s.spec.aero.expect("[aero] present");
    assert!(a.coefficients(0.05, 7.0).moment > 0.0);
}

#[test]
fn table_model_without_a_file_reader_is_a_located_error() {
    let e = load(&["aero.model=table", "aero.table.file=sara_aero.csv"]).unwrap_err();
    assert!(e.contains("aero.table.file"), "{e}");
}

#[test]
fn coefficient_and_damping_lookups_allocate_nothing() {
    let linear = load(&[]).unwrap().spec.aero.expect("[aero]");
    let newtonian = load(&["aero.model=newtonian", "platform.cg_from_nose_m=0.2"])
        .unwrap()
        .spec
        .aero
        .expect("[aero]");
    for aero in [&linear, &newtonian] {
        let before = allocations();
        let mut sum = 0.0;
        for k in 0..20_000 {
            let a = -7.0 + 14.0 * (k as f64 / 20_000.0); // beyond ±π too
            let m = 30.0 * ((k as f64 * 0.618_034) % 1.0);
            let c = aero.coefficients(a, m);
            sum += c.axial + c.normal + c.moment + aero.damping.value(a, m);
            sum += f64::from(u8::from(aero.check_mach(m).is_ok()));
        }
        assert_eq!(allocations(), before, "lookups allocated");
        assert!(sum.is_finite());
    }
    // The counter does see allocations on this thread.
    let before = allocations();
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(allocations() > before && v.len() == 16);
}

/// The Newtonian SARA shape (forward CG) flown through the whole mission with `set`.
fn newtonian_mission(set: &[&str]) -> sarasim::mission::MissionResult {
    let mut all = vec!["aero.model=newtonian", "platform.cg_from_nose_m=0.2"];
    all.extend_from_slice(set);
    let spec = load(&all).unwrap().spec;
    sarasim::mission::run(&spec, &spec.configured_phases()).expect("flies")
}

#[test]
fn a_smooth_table_cuts_the_work_and_the_error_and_a_costly_phase_warns() {
    use sarasim::phase::PhaseName::Stabilization;
    let stab = |r: &sarasim::mission::MissionResult| {
        let p = r.phase(Stabilization).expect("stabilization ran").clone();
        (
            p.solver.rhs_evaluations,
            p.summary.get("max_lateral_g").unwrap(),
            p.warnings,
        )
    };
    let warn = "integrator.warn_rhs_evaluations=30000";
    let (n_linear, g_linear, w_linear) = stab(&newtonian_mission(&[
        "aero.newtonian.interpolation=linear",
        warn,
    ]));
    let (n_spline, g_spline, w_spline) = stab(&newtonian_mission(&[warn]));
    // the reference: the spline on a 1° grid (converged to ~4e-6 relative in this value)
    let (_, g_fine, _) = stab(&newtonian_mission(&["aero.newtonian.alpha_step_deg=1"]));
    // The linear form's slope kinks collapse the steps: 41 328 evaluations against 13 272.
    assert!(n_linear > 2 * n_spline, "{n_linear} vs {n_spline}");
    assert!(
        (g_spline - g_fine).abs() < 0.1 * (g_linear - g_fine).abs(),
        "max lateral load: spline {g_spline}, linear {g_linear}, 1° grid {g_fine}"
    );
    let said = |w: &[String]| w.iter().any(|m| m.contains("right-hand-side evaluations"));
    assert!(said(&w_linear), "{w_linear:?}");
    assert!(
        w_linear.iter().any(|m| m.contains("interpolated linearly")),
        "{w_linear:?}"
    );
    assert!(!said(&w_spline), "{w_spline:?}");
}
