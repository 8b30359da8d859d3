//! Analytic checks of the flight phases, run on the phases' public functions: the laws and
//! closed forms of the phase issues (docs/validation.md, per-phase headings). Each builds the
//! simplified setting its reference assumes (a vacuum, a flat Earth without gravity, an
//! exponential atmosphere, constant coefficients) from the presets or directly in code. The
//! phases' own test suites pin more cases; these are the headline ones, re-run live.

use std::f64::consts::PI;

use super::figures::load;
use super::{Check, Kind, row};
use crate::aero::newtonian::{CpMax, Newtonian, Profile, SphereCone};
use crate::aero::{Aerodynamics, Linear, PitchDamping, StaticModel};
use crate::atmosphere::{Atmosphere, AtmosphereModel, Exponential};
use crate::gravity::{EarthShape, G0_M_S2, Gravity};
use crate::history::HistoryMode;
use crate::mission::{self, MissionSpec, PhaseSpec};
use crate::parachute;
use crate::phase::PhaseName;
use crate::phase::entry::{DampingMode, EntryParams};
use crate::phase::separation::{self, Integrator, SeparationParams};
use crate::phase::stabilization::StabilizationParams;
use crate::state::FlightState;
use crate::wind::profile::parse_wyoming;
use crate::wind::{Wind, WindProfile};

/// Pushes the row, or an error row when the computation failed.
fn push(
    out: &mut Vec<Check>,
    id: &'static str,
    section: &'static str,
    claim: &str,
    reference: &str,
    result: Result<Check, String>,
) {
    out.push(
        result.unwrap_or_else(|e| row::error(id, Kind::Analytic, section, claim, reference, e)),
    );
}

pub(super) fn checks(out: &mut Vec<Check>) {
    separation_checks(out);
    restrainer_check(out);
    coast_check(out);
    entry_checks(out);
    stabilization_check(out);
    aero_check(out);
    descent_check(out);
    wind_drift_check(out);
}

const SEPARATION: &str = "Separation (paper §3, Fig 3)";

/// Integrator tolerances for the conservation checks (rtol 1e-12, atol 1e-14, as the phase's
/// tests): at the scenarios' 1e-9 the laws hold to a few 1e-9, the integration error.
fn tight(spec: &mut MissionSpec) {
    spec.integrator.rtol = 1e-12;
    spec.integrator.atol = 1e-14;
}

fn separation_checks(out: &mut Vec<Check>) {
    let claim = "separation (pin-stop, x0 = 35 mm): momentum, angular momentum and kinetic energy = spring work";
    let reference = "conservation laws";
    let r = (|| -> Result<Check, String> {
        let mut spec =
            load("fig3", &[("separation.offset_mm", "35".into())]).map_err(|e| e.to_string())?;
        tight(&mut spec);
        let params = spec.separation().ok_or("no [separation]")?;
        let start = params.initial.ok_or("no [separation.initial]")?;
        let model = separation::SeparationDynamics::new(&spec.context(), params, &start)
            .map_err(|e| e.to_string())?;
        let summary_only = SeparationParams {
            history: HistoryMode::None,
            ..params.clone()
        };
        let outcome = separation::simulate(
            &model,
            &summary_only,
            &start,
            Integrator::Adaptive(spec.integrator),
        )
        .map_err(|e| e.to_string())?;
        let y = &outcome.y_end;
        let (px, py) = model.bodies.momentum(y);
        let l = model.bodies.angular_momentum(y);
        let ke = model.bodies.kinetic_energy(y);
        let work = outcome.spring_energy_j;
        // Scales: the platform's momentum and J_p ω_p of the result.
        let p_scale = (2.0 * model.bodies.m_p * ke).sqrt();
        let l_scale = (2.0 * model.bodies.j_p * ke).sqrt();
        let err = (px.hypot(py) / p_scale)
            .max(l.abs() / l_scale)
            .max((ke / work - 1.0).abs());
        Ok(row::analytic(
            "separation.conservation",
            SEPARATION,
            claim,
            reference,
            format!("KE {ke:.4} J, work {work:.4} J; worst relative {err:.1e}"),
            "1e-9 relative",
            err,
            1e-9,
        ))
    })();
    push(
        out,
        "separation.conservation",
        SEPARATION,
        claim,
        reference,
        r,
    );

    let claim = "separation x0 = 0: relative velocity √(2E/μ), E = N F_max (x_m − x_m²/2x_max)";
    let reference = "energy and momentum";
    let r = (|| -> Result<Check, String> {
        let mut values = Vec::new();
        for model in ["pin_stop", "paper"] {
            let mut spec = load(
                "fig3",
                &[
                    ("separation.offset_mm", "0".into()),
                    ("separation.model", format!("\"{model}\"")),
                ],
            )
            .map_err(|e| e.to_string())?;
            tight(&mut spec);
            let p = spec.separation().ok_or("no [separation]")?;
            let b = spec.booster.as_ref().ok_or("no [booster]")?;
            let n = p.springs.len() as f64;
            let e =
                n * p.spring_force_n * (p.stroke_m - p.stroke_m.powi(2) / (2.0 * p.compression_m));
            let mu = spec.platform.mass_kg * b.mass_kg / (spec.platform.mass_kg + b.mass_kg);
            let expected = (2.0 * e / mu).sqrt();
            let r = mission::run_phase(&spec, PhaseName::Separation, None)
                .map_err(|e| e.to_string())?;
            let got = r.summary.get("relative_velocity_m_s").unwrap_or(f64::NAN);
            values.push((got, expected));
        }
        let err = values
            .iter()
            .map(|(g, e)| (g / e - 1.0).abs())
            .fold(0.0, f64::max);
        Ok(row::analytic(
            "separation.zero_offset_velocity",
            SEPARATION,
            claim,
            format!("{:.6} m/s", values[0].1),
            format!(
                "{:.6} m/s (pin_stop), {:.6} m/s (paper)",
                values[0].0, values[1].0
            ),
            "1e-9 relative",
            err,
            1e-9,
        ))
    })();
    push(
        out,
        "separation.zero_offset_velocity",
        SEPARATION,
        claim,
        reference,
        r,
    );
}

const RESTRAINER: &str = "Restrainer (paper §4, Fig 4)";

fn restrainer_check(out: &mut Vec<Check>) {
    let claim =
        "restrainer (eqs 10-11) from the paper's §4 state: torn length when the cord stops tearing";
    let reference = "constant force: v_rel0²/(2a), a = F_R (1/m_p + 1/m_b)";
    let r = (|| -> Result<Check, String> {
        let spec =
            load("fig4", &[("restrainer.model", "\"paper\"".into())]).map_err(|e| e.to_string())?;
        let b = spec.booster.as_ref().ok_or("no [booster]")?;
        let p = spec.restrainer().ok_or("no [restrainer]")?;
        let force = p.force_n;
        let a = force * (1.0 / spec.platform.mass_kg + 1.0 / b.mass_kg);
        let r =
            mission::run_phase(&spec, PhaseName::Restrainer, None).map_err(|e| e.to_string())?;
        // The paper's §4 velocities: v_p = 0.3 m/s forward, v_b = 0.32 m/s aft.
        let v_rel0 = 0.3 + 0.32;
        let expected = v_rel0 * v_rel0 / (2.0 * a);
        let got = r.summary.get("torn_length_m").unwrap_or(f64::NAN);
        Ok(row::analytic(
            "restrainer.constant_force",
            RESTRAINER,
            claim,
            format!("{expected:.6} m"),
            format!("{got:.6} m"),
            "1e-9 relative",
            (got / expected - 1.0).abs(),
            1e-9,
        ))
    })();
    push(
        out,
        "restrainer.constant_force",
        RESTRAINER,
        claim,
        reference,
        r,
    );
}

const COAST: &str = "Coast and microgravity (paper §5, Fig 6)";

fn coast_check(out: &mut Vec<Check>) {
    let claim = "coast in vacuum, 125 km at 1544.5 m/s straight up: apogee";
    let reference = "energy: v²/2 = g0 R_E² (1/(R_E+h0) − 1/(R_E+h_a))";
    let r = (|| -> Result<Check, String> {
        let mut spec = load("fig6", &[]).map_err(|e| e.to_string())?;
        spec.environment.atmosphere = AtmosphereModel::Vacuum;
        spec.integrator.rtol = 1e-12;
        spec.integrator.atol = 1e-9;
        let (h0, v0) = (125e3, 1544.5);
        let start = FlightState {
            altitude_m: h0,
            velocity_m_s: v0,
            flight_path_angle_rad: PI / 2.0,
            pitch_rad: PI / 2.0,
            ..FlightState::default()
        };
        let r =
            mission::run_phase(&spec, PhaseName::Coast, Some(&start)).map_err(|e| e.to_string())?;
        let (g0, rg) = match spec.environment.gravity {
            Gravity::InverseSquare { g0_m_s2, radius_m } => (g0_m_s2, radius_m),
            _ => return Err("the preset's gravity is not inverse-square".into()),
        };
        // g(h) = g0 (R_g/(R_g + h))², altitudes over the same sphere as the coast's.
        let inv = 1.0 / (rg + h0) - v0 * v0 / (2.0 * g0 * rg * rg);
        let expected = 1.0 / inv - rg;
        let got = r.summary.get("apogee_m").unwrap_or(f64::NAN);
        Ok(row::analytic(
            "coast.vacuum_apogee",
            COAST,
            claim,
            format!("{:.3} m", expected),
            format!("{:.3} m", got),
            "1e-3 m",
            (got - expected).abs(),
            1e-3,
        ))
    })();
    push(out, "coast.vacuum_apogee", COAST, claim, reference, r);
}

const ENTRY: &str = "Entry (paper §6, Fig 7)";
const RHO_STAR: f64 = 1.966e-3;
const H_STAR_M: f64 = 45e3;
const SCALE_HEIGHT_M: f64 = 7000.0;

fn density(h: f64) -> f64 {
    RHO_STAR * (-(h - H_STAR_M) / SCALE_HEIGHT_M).exp()
}

/// The SARA platform in the setting of Allen-Eggers and Tobak-Allen: flat Earth, no gravity,
/// exponential atmosphere (ρ* = 1.966e-3 kg/m³ at 45 km, H_s = 7 km), linear aerodynamics
/// (C_Nα = 1.25, x_cp − x_cg = 0.363 m) with a constant C_A0.
fn ideal_spec(mass_kg: f64, axial: f64, damping: f64) -> Result<MissionSpec, String> {
    let mut spec = load("fig7", &[]).map_err(|e| e.to_string())?;
    spec.environment.atmosphere =
        AtmosphereModel::Exponential(Exponential::new(RHO_STAR, H_STAR_M, 1.0 / SCALE_HEIGHT_M));
    spec.environment.gravity = Gravity::Constant { g_m_s2: 0.0 };
    spec.environment.shape = EarthShape::Flat;
    spec.platform.mass_kg = mass_kg;
    spec.integrator.rtol = 1e-10;
    spec.integrator.atol = 1e-10;
    spec.aero = Some(Aerodynamics {
        model: StaticModel::Linear(Linear {
            normal_slope_per_rad: 1.25,
            cp_behind_cg_m: 0.363,
            reference_length_m: spec.platform.reference_length_m,
            axial_vs_mach: vec![(0.0, axial)],
        }),
        damping: if damping == 0.0 {
            PitchDamping::None
        } else {
            PitchDamping::Constant(damping)
        },
        activation_altitude_m: 300e3,
    });
    spec.remove_phase(PhaseName::Entry);
    spec.remove_phase(PhaseName::Stabilization);
    Ok(spec)
}

fn state(h: f64, v: f64, path_deg: f64, aoa_deg: f64) -> FlightState {
    let gamma = path_deg.to_radians();
    FlightState {
        altitude_m: h,
        velocity_m_s: v,
        flight_path_angle_rad: gamma,
        pitch_rad: gamma + aoa_deg.to_radians(),
        ..FlightState::default()
    }
}

fn entry_checks(out: &mut Vec<Check>) {
    let claim = "ballistic entry (α = 0, C_D = 1, 120 → 5 km at 2300 m/s, 75°): V(h)";
    let reference = "Allen-Eggers: V/V1 = exp(−(ρ − ρ1) H_s / (2 B sinγ))";
    let mut peak: Option<(f64, f64)> = None;
    let r = (|| -> Result<Check, String> {
        let (m, cd, v1, path) = (215.0, 1.0, 2300.0, -75.0_f64);
        let mut spec = ideal_spec(m, cd, 0.0)?;
        spec.set_phase(PhaseSpec::Entry(EntryParams {
            initial: Some(state(120e3, v1, path, 0.0)),
            end_altitude_m: 5e3,
            ..EntryParams::default()
        }));
        let r = mission::run_phase(&spec, PhaseName::Entry, None).map_err(|e| e.to_string())?;
        let b = m / (cd * spec.platform.reference_area_m2);
        let sin_path = (-path).to_radians().sin();
        let rho1 = density(120e3);
        let alt = r.history.column("altitude_m").ok_or("no altitude column")?;
        let vel = r
            .history
            .column("velocity_m_s")
            .ok_or("no velocity column")?;
        let worst = alt.iter().zip(&vel).fold(0.0_f64, |w, (z, v)| {
            let exact = v1 * (-(density(*z) - rho1) * SCALE_HEIGHT_M / (2.0 * b * sin_path)).exp();
            w.max((v / exact - 1.0).abs())
        });
        let v_e = v1 * (rho1 * SCALE_HEIGHT_M / (2.0 * b * sin_path)).exp();
        let a_max = v_e * v_e * sin_path / (2.0 * std::f64::consts::E * SCALE_HEIGHT_M) / G0_M_S2;
        peak = Some((r.summary.get("max_axial_g").unwrap_or(f64::NAN), a_max));
        Ok(row::analytic(
            "entry.allen_eggers_velocity",
            ENTRY,
            claim,
            reference,
            format!(
                "worst relative error {worst:.1e} over {} samples",
                alt.len()
            ),
            "1e-6 relative",
            worst,
            1e-6,
        ))
    })();
    push(
        out,
        "entry.allen_eggers_velocity",
        ENTRY,
        claim,
        reference,
        r,
    );
    let claim = "ballistic entry: peak deceleration";
    let reference = "Allen-Eggers: a_max = V_E² sinγ / (2 e H_s)";
    match peak {
        Some((got, want)) => out.push(row::analytic(
            "entry.allen_eggers_peak",
            ENTRY,
            claim,
            format!("{want:.6} g"),
            format!("{got:.6} g"),
            "1e-7 relative (maximum located inside the steps)",
            (got / want - 1.0).abs(),
            1e-7,
        )),
        None => out.push(row::error(
            "entry.allen_eggers_peak",
            Kind::Analytic,
            ENTRY,
            claim,
            reference,
            "the ballistic entry did not run",
        )),
    }

    let claim =
        "pitch oscillation at frozen dynamic pressure (level flight, 40 km, 1 km/s, 0.5°): period";
    let reference = "2π / √(C_mα q S l / J)";
    let r = (|| -> Result<Check, String> {
        let mut spec = ideal_spec(1e9, 1.0, 0.0)?;
        let (h0, v0) = (40e3, 1000.0);
        spec.set_phase(PhaseSpec::Entry(EntryParams {
            initial: Some(state(h0, v0, 0.0, 0.5)),
            end_altitude_m: 0.0,
            max_duration_s: 60.0,
            damping: DampingMode::Off,
            ..EntryParams::default()
        }));
        let r = mission::run_phase(&spec, PhaseName::Entry, None).map_err(|e| e.to_string())?;
        let t = r.history.column("t_s").ok_or("no t_s")?;
        let a = r.history.column("aoa_deg").ok_or("no aoa_deg")?;
        let zeros: Vec<f64> = (1..t.len())
            .filter(|&i| (a[i - 1] <= 0.0) != (a[i] <= 0.0))
            .map(|i| t[i - 1] + a[i - 1] / (a[i - 1] - a[i]) * (t[i] - t[i - 1]))
            .collect();
        if zeros.len() < 3 {
            return Err("too few oscillations".into());
        }
        let period = 2.0 * (zeros[zeros.len() - 1] - zeros[0]) / (zeros.len() - 1) as f64;
        let p = &spec.platform;
        let q = 0.5 * density(h0) * v0 * v0;
        let c_m_alpha = 1.25 * 0.363 / p.reference_length_m;
        let omega = (c_m_alpha * q * p.reference_area_m2 * p.reference_length_m
            / p.pitch_inertia_kg_m2)
            .sqrt();
        let expected = 2.0 * PI / omega;
        Ok(row::analytic(
            "entry.pitch_frequency",
            ENTRY,
            claim,
            format!("{expected:.6} s"),
            format!("{period:.6} s"),
            "1e-4 relative (sine law at 0.5°: 5e-6)",
            (period / expected - 1.0).abs(),
            1e-4,
        ))
    })();
    push(out, "entry.pitch_frequency", ENTRY, claim, reference, r);
}

const STABILIZATION: &str = "Stabilisation (paper §7, Figs 8-9)";

fn stabilization_check(out: &mut Vec<Check>) {
    let claim =
        "damped oscillation from 45 km (5°, 2300 m/s, 75°, C_mq = −0.1) to 20 km: amplitude";
    let reference = "Tobak-Allen envelope (corrected eq 20)";
    let r = (|| -> Result<Check, String> {
        let (m, cd, damping) = (215.0, 1.0, -0.1);
        let mut spec = ideal_spec(m, cd, damping)?;
        let (h1, v1, path) = (45e3, 2300.0, -75.0_f64);
        spec.set_phase(PhaseSpec::Stabilization(StabilizationParams {
            initial: Some(state(h1, v1, path, 5.0)),
            end_altitude_m: 20e3,
            ..StabilizationParams::default()
        }));
        let r =
            mission::run_phase(&spec, PhaseName::Stabilization, None).map_err(|e| e.to_string())?;
        let alt = r.history.column("altitude_m").ok_or("no altitude")?;
        let amp = r
            .history
            .column("aoa_amplitude_deg")
            .ok_or("no amplitude")?;
        let p = &spec.platform;
        let (s, l, j) = (
            p.reference_area_m2,
            p.reference_length_m,
            p.pitch_inertia_kg_m2,
        );
        let sin_path = (-path).to_radians().sin();
        let beta = 1.0 / SCALE_HEIGHT_M;
        // C_Lα − C_D − (m l²/J)(C_mq + C_mα̇), C_Lα = C_Nα − C_A.
        let xi = (1.25 - cd) - cd - m * l * l / j * damping;
        let rho1 = density(h1);
        let a1 = *amp.first().ok_or("empty history")?;
        let worst = alt.iter().zip(&amp).fold(0.0_f64, |w, (z, a)| {
            let rho = density(*z);
            let closed = a1
                * (rho1 / rho).powf(0.25)
                * (-s * (rho - rho1) / (4.0 * m * beta * sin_path) * xi).exp();
            w.max((a / closed - 1.0).abs())
        });
        Ok(row::analytic(
            "stabilization.tobak_allen",
            STABILIZATION,
            claim,
            reference,
            format!(
                "worst relative difference {worst:.4} (amplitude {a1:.2}° → {:.2}°)",
                amp.last().copied().unwrap_or(f64::NAN)
            ),
            "2 % (WKB, the slowly varying frequency)",
            worst,
            0.02,
        ))
    })();
    push(
        out,
        "stabilization.tobak_allen",
        STABILIZATION,
        claim,
        reference,
        r,
    );
}

const AERO: &str = "Aerodynamics";

fn aero_check(out: &mut Vec<Check>) {
    let claim =
        "modified Newtonian panel integration, sphere-cone 60°, r_n/r_b = 0.5, α = 0, M∞: C_D";
    let reference = "(Cp_max/2)[(1 − sin⁴δ)(r_n/r_b)² + 2 sin²δ (1 − (r_n/r_b)² cos²δ)]";
    let r = (|| -> Result<Check, String> {
        let (delta, ratio, rb) = (60f64.to_radians(), 0.5, 0.5);
        let g = SphereCone {
            nose_radius_m: ratio * rb,
            cone_half_angle_rad: delta,
            base_radius_m: rb,
            length_m: None,
        };
        let cp = CpMax::default();
        let model = Newtonian {
            profile: Profile::sphere_cone(&g, 64)?,
            cp_max: cp,
            reference_area_m2: PI * rb * rb,
            reference_length_m: 1.0,
            cg_from_nose_m: 0.5,
            meridian_panels: 36,
        };
        let kmax = cp.at(f64::INFINITY);
        let got = model.unit_coefficients(0.0).axial * kmax;
        let (sd, cd) = delta.sin_cos();
        let want = kmax / 2.0
            * ((1.0 - sd.powi(4)) * ratio * ratio
                + 2.0 * sd * sd * (1.0 - ratio * ratio * cd * cd));
        Ok(row::analytic(
            "aero.newtonian_sphere_cone",
            AERO,
            claim,
            format!("{want:.5}"),
            format!("{got:.5}"),
            "1e-3 relative",
            (got / want - 1.0).abs(),
            1e-3,
        ))
    })();
    push(out, "aero.newtonian_sphere_cone", AERO, claim, reference, r);
}

const DESCENT: &str = "Descent (paper §8, Fig 10)";

fn descent_check(out: &mut Vec<Check>) {
    let claim = "descent under the main parachute (Fig 10 preset): splashdown speed";
    let reference = "terminal velocity √(2 m g / (ρ Σ C_D S)) at sea level";
    let r = (|| -> Result<Check, String> {
        let spec = load("fig10", &[]).map_err(|e| e.to_string())?;
        let r = mission::run_phase(&spec, PhaseName::Descent, None).map_err(|e| e.to_string())?;
        let d = spec.descent().ok_or("no [descent]")?;
        let main = d
            .parachutes
            .iter()
            .find(|p| p.name == "main")
            .ok_or("no parachute named main")?;
        let c_a0 = match spec.aero.as_ref().map(|a| &a.model) {
            Some(StaticModel::Linear(l)) => l.axial_zero_alpha(0.0),
            _ => 0.0,
        };
        let cds = main.drag_area_m2 + c_a0 * spec.platform.reference_area_m2;
        let h = d.ground_altitude_m;
        let rho = spec.environment.atmosphere.density_kg_m3(h);
        let g = spec.environment.gravity.accel_m_s2(h);
        let want = parachute::terminal_velocity_m_s(spec.platform.mass_kg, g, rho, cds);
        let got = r.summary.get("velocity_splashdown_m_s").unwrap_or(f64::NAN);
        Ok(row::analytic(
            "descent.terminal_velocity",
            DESCENT,
            claim,
            format!("{want:.4} m/s (Σ C_D S = {cds:.3} m²)"),
            format!("{got:.4} m/s"),
            "1e-3 relative (quasi-steady lag ≈ 3e-4)",
            (got / want - 1.0).abs(),
            1e-3,
        ))
    })();
    push(
        out,
        "descent.terminal_velocity",
        DESCENT,
        claim,
        reference,
        r,
    );
}

/// The radiosonde sounding of station 72357 (OUN, Norman, Oklahoma), 12 UTC 22 May 2011, in
/// the University of Wyoming's listing (scenarios/winds/README.md).
const OUN_SOUNDING: &str = include_str!("../../../../scenarios/winds/oun-2011-05-22-12z.txt");

/// Under the main parachute the capsule drifts with the wind one canopy response time
/// τ = V/g behind it (a body held up by its drag answers a change of the wind with τ = V/g),
/// so its ground track is ∫ u(h(t) + V²/g) dt.
fn wind_drift_check(out: &mut Vec<Check>) {
    let claim = "descent under the main parachute through a measured sounding (OUN 2011-05-22 12Z, track 45° from north): ground track";
    let reference = "the wind one response time V/g above: ∫ u(h + V²/g) dt";
    let r = (|| -> Result<Check, String> {
        let mut spec = load("fig10", &[]).map_err(|e| e.to_string())?;
        let levels = parse_wyoming(OUN_SOUNDING).map_err(|e| e.to_string())?;
        let profile = WindProfile::new(&levels, 45f64.to_radians(), 1.0, 0.0);
        spec.environment.wind = Wind::Profile(std::sync::Arc::new(profile.clone()));
        let r = mission::run_phase(&spec, PhaseName::Descent, None).map_err(|e| e.to_string())?;
        let col = |name: &str| r.history.column(name).ok_or(format!("no column {name}"));
        let (t, z, vz) = (
            col("t_s")?,
            col("altitude_m")?,
            col("vertical_velocity_m_s")?,
        );
        let (x, y, phase_t) = (col("downrange_m")?, col("crossrange_m")?, col("t_phase_s")?);
        // from 10 s (a few response times) after the main opens to splashdown
        let main_open = r
            .summary
            .get("time_main_open_s")
            .ok_or("no time_main_open_s")?;
        let k0 = phase_t
            .iter()
            .position(|&s| s >= main_open + 10.0)
            .ok_or("no history after the main opened")?;
        let g = spec.environment.gravity.accel_m_s2(0.0);
        let wind = |k: usize| profile.velocity_m_s(z[k] + vz[k] * vz[k] / g);
        let mut drift = [0.0; 2];
        for k in k0 + 1..t.len() {
            let (a, b) = (wind(k - 1), wind(k));
            for i in 0..2 {
                drift[i] += 0.5 * (a[i] + b[i]) * (t[k] - t[k - 1]);
            }
        }
        let n = t.len() - 1;
        let track = [x[n] - x[k0], y[n] - y[k0]];
        let length = track[0].hypot(track[1]);
        let miss = (track[0] - drift[0]).hypot(track[1] - drift[1]);
        Ok(row::analytic(
            "descent.wind_drift",
            DESCENT,
            claim,
            format!("{:.1} m downrange, {:.1} m crossrange", drift[0], drift[1]),
            format!(
                "{:.1} m, {:.1} m; {miss:.1} m apart over {length:.0} m",
                track[0], track[1]
            ),
            "1e-3 of the track",
            miss / length,
            1e-3,
        ))
    })();
    push(out, "descent.wind_drift", DESCENT, claim, reference, r);
}
