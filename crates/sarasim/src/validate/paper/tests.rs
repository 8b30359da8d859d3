//! Unit tests of `paper`.

use super::*;
use crate::history::Summary;
use crate::state::FlightState;
use crate::validate::Status;

fn fig3_with(paper: impl Fn(f64) -> f64, pin: impl Fn(f64) -> f64) -> Fig3 {
    let x = figures::offsets_mm();
    let series = |f: &dyn Fn(f64) -> f64| x.iter().map(|&v| f(v)).collect::<Vec<_>>();
    let mut omega_p = [Vec::new(), Vec::new()];
    omega_p[PAPER_MODEL] = series(&paper);
    omega_p[PIN_STOP] = series(&pin);
    Fig3 {
        omega_b_rad_s: [vec![0.0; x.len()], vec![0.0; x.len()]],
        offsets_mm: x,
        omega_p_rad_s: omega_p,
    }
}

fn phase(summary: &[(&str, f64)], history: History) -> PhaseResult {
    let mut s = Summary::new();
    for &(k, v) in summary {
        s.set(k, v);
    }
    PhaseResult {
        phase: PhaseName::Entry,
        history,
        summary: s,
        end: FlightState::default(),
        warnings: Vec::new(),
        solver: Default::default(),
    }
}

#[test]
fn the_decrease_row_checks_every_step_past_40_mm_not_only_the_ends() {
    // Falls from 40 to 60 mm overall, but rises between 50 and 52 mm.
    let bump = |x: f64| {
        -(0.2 - x / 1000.0
            + if (51.0..=52.0).contains(&x) {
                0.05
            } else {
                0.0
            })
    };
    let f = fig3_with(bump, bump);
    let row = decrease_row(&f);
    assert!(matches!(row.status, Status::Fail(_)), "{row}");
    // A climb to a peak past 40 mm is the known reason (the peak row); falling after it.
    let peaked = |x: f64| -(0.1 - ((x - 43.0) / 100.0).powi(2));
    let row = decrease_row(&fig3_with(peaked, peaked));
    assert!(matches!(row.status, Status::NotReproducible(_)), "{row}");
    assert!(row.status.reason().contains("43 mm"), "{row}");
    let falling = |x: f64| -(0.2 - x / 1000.0);
    assert_eq!(
        decrease_row(&fig3_with(falling, falling)).status,
        Status::Pass
    );
}

#[test]
fn the_fig7_amplitude_row_needs_both_ends_of_10_to_90_deg() {
    let case = |at_50: f64, first: f64| EntryCase {
        aoa0_deg: 0.0,
        entry: phase(
            &[
                ("aoa_amplitude_end_deg", at_50),
                ("aoa_first_swing_deg", first),
            ],
            History::new(&["t_s"]),
        ),
        stabilization: None,
    };
    // Amplitudes inside 10-90° that do not match the figure's readings do not reproduce it.
    let inside = [case(17.9, 30.5), case(36.1, 59.4), case(63.2, 89.3)];
    let row = fig7_amplitude_row(&inside);
    assert!(matches!(row.status, Status::NotReproducible(_)), "{row}");
    assert!(row.status.reason().contains("17.9°"), "{row}");
    let spanning = [case(10.4, 30.0), case(40.0, 60.0), case(60.0, 88.0)];
    assert_eq!(fig7_amplitude_row(&spanning).status, Status::Pass);
}

#[test]
fn the_descent_settling_row_counts_from_the_drag_chute_deployment() {
    let mut h = History::new(&["t_s", "aoa_deg"]);
    for (t, a) in [(0.0, 10.0), (10.0, -3.0), (30.0, 0.5), (40.0, -0.3)] {
        h.push(&[t, a]);
    }
    let d = |from_start: f64| {
        phase(
            &[
                ("aoa_settling_time_s", 0.0),
                ("aoa_settling_time_from_start_s", from_start),
                ("time_main_open_s", 28.0),
            ],
            h.clone(),
        )
    };
    let row = fig10_settling_row(&d(19.0));
    assert!(matches!(row.status, Status::NotReproducible(_)), "{row}");
    assert!(row.value.contains("|α| ≤ 0.50°"), "{row}");
    assert_eq!(fig10_settling_row(&d(4.0)).status, Status::Pass);
}

#[test]
fn eq12_rows_take_the_rate_the_restrainer_rows_compute() {
    let claims = |w10: f64, w40: f64| {
        [(10, w10), (40, w40)].map(|(force_n, w)| RestrainerClaim {
            force_n,
            paper_rad_s: w,
            tether_rad_s: w,
            l_m: 0.4,
        })
    };
    let mut out = Vec::new();
    eq12_rows(&mut out, &claims(0.0529, 0.0947));
    assert!(
        out.iter()
            .all(|c| matches!(c.status, Status::NotReproducible(_))),
        "{out:?}"
    );
    assert!(out[0].value.starts_with("1.141e-4"), "{}", out[0]);
    let mut out = Vec::new();
    eq12_rows(&mut out, &claims(0.0153, 0.005));
    assert!(out.iter().all(|c| c.status == Status::Pass), "{out:?}");
}

#[test]
fn value_at_altitude_interpolates_the_first_climb_through_it() {
    let mut h = History::new(&["t_s", "altitude_m", "pitch_rate_rad_s"]);
    for (t, z, w) in [(0.0, 125e3, 0.1), (1.0, 135e3, 0.08), (2.0, 145e3, 0.04)] {
        h.push(&[t, z, w]);
    }
    let w = value_at_altitude(&h, "pitch_rate_rad_s", 140e3).unwrap();
    assert!((w - 0.06).abs() < 1e-15, "{w}");
    assert_eq!(value_at_altitude(&h, "pitch_rate_rad_s", 150e3), None);
}
