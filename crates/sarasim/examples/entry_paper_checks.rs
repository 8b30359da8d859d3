//! The paper's §6-7 claims (Figs 7-9) computed from `scenarios/sara.toml`, for the three
//! initial angles of attack the paper runs (60°, 120°, 180°), printed as the Markdown tables of
//! `docs/validation.md` (Entry and Stabilisation headings).
//!
//! Run: `cargo run --release -p sarasim --example entry_paper_checks`.
//!
//! Besides the scenario as written (the paper's assumptions: no damping in ENTRY, damping
//! −0.1 in STAB), it runs two variants that show how much the conclusions depend on choices
//! the paper leaves open: ENTRY with the damping on, and a flat Earth with constant gravity.

use sarasim::aero::{PitchDamping, StaticModel};
use sarasim::mission::{self, MissionSpec};
use sarasim::phase::PhaseName;
use sarasim::scenario::{self, Override};

const SCENARIO: &str = include_str!("../../../scenarios/sara.toml");

/// Loads the scenario with `overrides` (`key=value` pairs).
fn load(overrides: &[(&str, &str)]) -> Result<MissionSpec, String> {
    let ov = overrides
        .iter()
        .map(|(k, v)| Override::new(k, v).map_err(|e| e.to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    scenario::load_str(SCENARIO, "scenarios/sara.toml", &ov)
        .map(|s| s.spec)
        .map_err(|e| e.to_string())
}

fn fmt(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.digits$}"),
        _ => "—".to_owned(),
    }
}

fn run_case(title: &str, extra: &[(&str, &str)]) -> Result<(), String> {
    println!("\n### {title}\n");
    println!(
        "| α₀ | first α = 0 (s from 96 km) | first swing (°) | last tumbling (s) | amplitude at 50 km (°) | \
         settling < 10° (s from 50 km) | amplitude at 6 km (°) | envelope at 6 km (°) | \
         max G_l (g) | G_l of the amplitude at max q (g) | amplitude at max q (°) | \
         max q (kPa) at (km) | max axial (g) | V at 6 km (m/s) | Mach at 6 km | \
         max q̇ (kW/m²) | heat load (MJ/m²) |"
    );
    println!("|{}", "---|".repeat(17));
    for aoa in ["60", "120", "180"] {
        let mut ov: Vec<(&str, &str)> = vec![("entry.initial_aoa_deg", aoa)];
        ov.extend_from_slice(extra);
        let spec = load(&ov)?;
        let r = mission::run(&spec, &[PhaseName::Entry, PhaseName::Stabilization])
            .map_err(|e| e.to_string())?;
        let (Some(e), Some(s)) = (r.phase(PhaseName::Entry), r.phase(PhaseName::Stabilization))
        else {
            return Err("a phase did not run".into());
        };
        let ge = |k: &str| e.summary.get(k);
        let gs = |k: &str| s.summary.get(k);
        let heat =
            ge("heat_load_j_m2").unwrap_or(f64::NAN) + gs("heat_load_j_m2").unwrap_or(f64::NAN);
        let flux = ge("max_heat_flux_w_m2")
            .unwrap_or(f64::NAN)
            .max(gs("max_heat_flux_w_m2").unwrap_or(f64::NAN));
        let axial = ge("max_axial_g")
            .unwrap_or(f64::NAN)
            .max(gs("max_axial_g").unwrap_or(f64::NAN));
        println!(
            "| {aoa}° | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} at {} | {} | {} | {} | {} | {} |",
            fmt(ge("time_first_aoa_zero_s"), 1),
            fmt(ge("aoa_first_swing_deg"), 1),
            fmt(ge("time_capture_s"), 1),
            fmt(ge("aoa_amplitude_end_deg"), 1),
            fmt(gs("settling_time_s"), 1),
            fmt(gs("aoa_amplitude_end_deg"), 2),
            fmt(gs("envelope_aoa_amplitude_end_deg"), 2),
            fmt(gs("max_lateral_g"), 2),
            fmt(gs("lateral_g_at_max_q"), 2),
            fmt(gs("aoa_amplitude_at_max_q_deg"), 1),
            fmt(gs("max_dynamic_pressure_pa").map(|q| q / 1e3), 1),
            fmt(gs("altitude_max_dynamic_pressure_m").map(|h| h / 1e3), 1),
            fmt(Some(axial), 1),
            fmt(gs("velocity_end_m_s"), 1),
            fmt(gs("mach_end"), 3),
            fmt(Some(flux / 1e3), 0),
            fmt(Some(heat / 1e6), 2),
        );
        for w in e.warnings.iter().chain(&s.warnings) {
            println!("warning: {w}");
        }
    }
    Ok(())
}

fn main() -> Result<(), String> {
    let spec = load(&[])?;
    println!("## Assumptions (from scenarios/sara.toml)\n");
    let p = &spec.platform;
    println!(
        "- platform: m = {} kg, J = {} kg m², S = {:.4} m², l = {} m, nose radius {} m",
        p.mass_kg,
        p.pitch_inertia_kg_m2,
        p.reference_area_m2,
        p.reference_length_m,
        p.nose_radius_m
    );
    if let Some(a) = &spec.aero {
        match &a.model {
            StaticModel::Linear(l) => println!(
                "- aero: linear (eq 17), C_Nα = {} /rad, x_cp − x_cg = {} m, C_mα = {:.4} /rad, \
                 C_A0(M) = {:?}",
                l.normal_slope_per_rad,
                l.cp_behind_cg_m,
                l.moment_slope_per_rad(),
                l.axial_vs_mach
            ),
            #[allow(unreachable_patterns)] // the table and Newtonian models land with `aero`
            other => println!("- aero: {other:?}"),
        }
        match &a.damping {
            PitchDamping::Constant(c) => println!("- damping C_mq + C_mα̇ = {c} (Ω = ω l/V)"),
            other => println!("- damping: {other:?}"),
        }
        println!(
            "- aerodynamics on below {} km",
            a.activation_altitude_m / 1e3
        );
    }
    if let Some(e) = spec.entry() {
        println!(
            "- entry: damping {:?}, start {}",
            e.damping,
            e.initial.map(|s| s.to_string()).unwrap_or_default()
        );
    }
    println!(
        "- environment: {:?} atmosphere, {:?} gravity, {:?} Earth",
        spec.environment.atmosphere, spec.environment.gravity, spec.environment.shape
    );

    run_case("The scenario as written (paper's assumptions)", &[])?;
    run_case(
        "Variant: ENTRY with the damping on",
        &[("entry.pitch_damping", "aero")],
    )?;
    run_case(
        "Variant: flat Earth, constant gravity (the paper's eqs 13-15)",
        &[
            ("environment.earth", "flat"),
            ("environment.gravity", "constant"),
        ],
    )?;
    run_case(
        "Variant: the paper's eq 20 as printed for the envelope column",
        &[("stabilization.envelope.form", "paper")],
    )?;
    Ok(())
}
