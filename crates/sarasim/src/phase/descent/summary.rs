//! The descent's summary: the main's opening, splashdown, peak loads, each parachute's
//! deployment and opening load (with the Pflanz estimate), settling and drift.

use super::canopy::ChuteRun;
use super::params::ParachuteSpec;
use super::recorder::DescentRecorder;
use super::riser::Motion;
use crate::gravity::G0_M_S2;
use crate::history::Summary;
use crate::parachute::{self, Inflation, PflanzInput};
use crate::state::FlightState;

/// What the summary is computed from: the run's end and what it recorded on the way.
pub(super) struct Outcome<'a> {
    pub(super) chutes: &'a [ParachuteSpec],
    pub(super) runs: &'a [ChuteRun],
    pub(super) rec: &'a DescentRecorder,
    /// The phase's start state and its end time and motion.
    pub(super) start: &'a FlightState,
    pub(super) t: f64,
    pub(super) end: Motion,
    pub(super) mass_kg: f64,
    /// Angle of attack at the end, and the settling angle, rad.
    pub(super) alpha_end_rad: f64,
    pub(super) settling_aoa_rad: f64,
    /// Times α entered the settled band for the last time in each full-model segment, s.
    pub(super) settle_entries: &'a [f64],
    pub(super) quasi_time_s: f64,
}

/// The descent's summary keys (docs/outputs.md lists them).
pub(super) fn summary(o: &Outcome) -> Summary {
    let (chutes, runs, rec, end, t) = (o.chutes, o.runs, o.rec, &o.end, o.t);
    let t0 = o.start.time_s;
    let main = chutes
        .iter()
        .position(|c| c.name == "main")
        .or(chutes.len().checked_sub(1));
    let mut summary = Summary::new();
    let main_run = main.map(|m| &runs[m]);
    let main_deploy_t = main_run
        .filter(|r| r.deployed())
        .map_or(f64::NAN, |r| r.active.t_deploy);
    summary.set(
        "velocity_at_main_open_m_s",
        main_run
            .filter(|r| r.deployed())
            .map_or(f64::NAN, |r| r.deploy_speed_m_s),
    );
    summary.set("time_main_open_s", main_deploy_t - t0);
    summary.set(
        "altitude_main_open_m",
        main_run.map_or(f64::NAN, |r| r.deploy_altitude_m),
    );
    summary.set("velocity_splashdown_m_s", end.speed_m_s());
    summary.set(
        "vertical_velocity_splashdown_m_s",
        end.vertical_velocity_m_s(),
    );
    summary.set(
        "vertical_speed_splashdown_m_s",
        end.vertical_velocity_m_s().abs(),
    );
    summary.set(
        "horizontal_speed_splashdown_m_s",
        end.horizontal_speed_m_s(),
    );
    summary.set("time_splashdown_s", t - t0);
    let max_load = &rec.max_load.peak;
    summary.set(
        "max_load_g",
        if max_load.max.is_finite() {
            max_load.max
        } else {
            f64::NAN
        },
    );
    summary.set("time_max_load_s", max_load.t_max - t0);
    let weight = o.mass_kg * G0_M_S2;
    for (i, (c, r)) in chutes.iter().zip(runs).enumerate() {
        let n = &c.name;
        let deployed = r.deployed();
        let nan_if = |v: f64| if deployed { v } else { f64::NAN };
        summary.set(format!("time_deploy_{n}_s"), nan_if(r.active.t_deploy - t0));
        summary.set(format!("altitude_deploy_{n}_m"), r.deploy_altitude_m);
        summary.set(format!("velocity_deploy_{n}_m_s"), r.deploy_speed_m_s);
        summary.set(
            format!("dynamic_pressure_deploy_{n}_pa"),
            r.deploy_dynamic_pressure_pa,
        );
        summary.set(format!("filling_time_{n}_s"), nan_if(r.active.fill1_s));
        let opening = &rec.peaks[i].peak;
        let peak = if deployed && opening.max.is_finite() {
            opening.max
        } else {
            f64::NAN
        };
        summary.set(format!("opening_load_{n}_n"), peak);
        summary.set(format!("opening_load_{n}_g"), peak / weight);
        let pflanz = match c.inflation {
            Inflation::Knacke { exponent, .. } if deployed && r.active.fill1_s > 0.0 => {
                parachute::pflanz(&PflanzInput {
                    mass_kg: o.mass_kg,
                    density_kg_m3: r.deploy_density_kg_m3,
                    drag_area_m2: r.active.area1_m2,
                    speed_m_s: r.deploy_speed_m_s,
                    filling_time_s: r.active.fill1_s,
                    exponent,
                    opening_force_coefficient: c.opening_force_coefficient,
                })
                .peak_force_n
            }
            _ if deployed => parachute::drag_n(
                r.deploy_density_kg_m3,
                r.deploy_speed_m_s,
                r.active.area1_m2,
            ),
            _ => f64::NAN,
        };
        summary.set(format!("pflanz_load_{n}_n"), pflanz);
        summary.set(format!("time_release_{n}_s"), r.t_release - t0);
    }
    let settled_at_end = o.alpha_end_rad.abs() < o.settling_aoa_rad;
    let settling = if !main_deploy_t.is_finite() || !settled_at_end {
        f64::NAN
    } else {
        o.settle_entries
            .iter()
            .rev()
            .find(|&&te| te >= main_deploy_t)
            .map_or(0.0, |&te| te - main_deploy_t)
    };
    summary.set("aoa_settling_time_s", settling);
    let settled_from_start = if settled_at_end {
        o.settle_entries.last().map_or(0.0, |&te| te - t0)
    } else {
        f64::NAN
    };
    summary.set("aoa_settling_time_from_start_s", settled_from_start);
    let dx = end.downrange_m - o.start.downrange_m;
    let dyc = end.crossrange_m - o.start.crossrange_m;
    summary.set("drift_m", dx.hypot(dyc));
    summary.set("drift_downrange_m", dx);
    summary.set("drift_crossrange_m", dyc);
    summary.set("quasi_steady_time_s", o.quasi_time_s);
    summary
}
