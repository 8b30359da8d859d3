//! The descent's history rows and the running maxima of its loads.

use super::MAX_PARACHUTES;
use super::params::ParachuteSpec;
use super::riser::{Eval, Motion, Segment};
use crate::history::History;
use crate::history::HistoryMode;
use crate::phase::extremum::SampledPeak;
use crate::state::wrapped_deg;

/// History columns before the per-parachute tensions.
const BASE_COLUMNS: [&str; 17] = [
    "t_s",
    "t_phase_s",
    "altitude_m",
    "downrange_m",
    "crossrange_m",
    "velocity_m_s",
    "vertical_velocity_m_s",
    "airspeed_m_s",
    "flight_path_deg",
    "aoa_deg",
    "pitch_deg",
    "pitch_rate_rad_s",
    "dynamic_pressure_pa",
    "load_g",
    "drag_area_m2",
    "drift_m",
    "quasi_steady",
];

/// The columns the descent adds when it flies in three dimensions (`[dynamics] model =
/// "six_dof"`), after the tensions: the sideslip β, the total angle of attack α_t and the roll
/// and yaw body rates (as the other phases in three dimensions name them), and the swing: the
/// body axis's angle from the downward vertical and its azimuth from downrange towards
/// crossrange.
pub(super) const SPATIAL_COLUMNS: [&str; 6] = [
    "beta_deg",
    "total_aoa_deg",
    "roll_rate_rad_s",
    "yaw_rate_rad_s",
    "swing_deg",
    "swing_azimuth_deg",
];

/// History rows and running maxima.
pub(super) struct DescentRecorder {
    pub(super) record: bool,
    pub(super) history: History,
    pub(super) ncols: usize,
    pub(super) max_load: SampledPeak,
    pub(super) peaks: [SampledPeak; MAX_PARACHUTES],
    pub(super) t0: f64,
    pub(super) x0: f64,
    pub(super) y0: f64,
}

impl DescentRecorder {
    /// A recorder for the parachutes `chutes` with the sampling `mode` (room for the rows of
    /// up to `max_duration_s`, at most 2000 s, at an interval), from the start state's time
    /// `t0` and position (`x0`, `y0`) (downrange, crossrange), with the [`SPATIAL_COLUMNS`]
    /// when `spatial`.
    pub(super) fn new(
        chutes: &[ParachuteSpec],
        mode: HistoryMode,
        max_duration_s: f64,
        t0: f64,
        (x0, y0): (f64, f64),
        spatial: bool,
    ) -> Self {
        let mut columns: Vec<String> = BASE_COLUMNS.iter().map(|s| s.to_string()).collect();
        for c in chutes {
            columns.push(format!("tension_{}_n", c.name));
        }
        if spatial {
            columns.extend(SPATIAL_COLUMNS.iter().map(|s| s.to_string()));
        }
        let record = mode != HistoryMode::None;
        let expected_rows = if record {
            match mode {
                HistoryMode::Interval(dt) if dt > 0.0 => {
                    ((max_duration_s.min(2000.0) / dt) as usize).saturating_add(64)
                }
                _ => 1024,
            }
        } else {
            0
        };
        Self {
            record,
            ncols: columns.len(),
            history: History::with_capacity(&columns, expected_rows),
            max_load: SampledPeak::default(),
            peaks: [SampledPeak::default(); MAX_PARACHUTES],
            t0,
            x0,
            y0,
        }
    }

    /// Forgets the samples of the peak windows (keeping the maxima): a discontinuity of the
    /// loads follows, or the integration has ended.
    pub(super) fn break_windows(&mut self) {
        self.max_load.break_window();
        for p in self.peaks.iter_mut() {
            p.break_window();
        }
    }

    /// One history row (when recording) and, unless `fill` (a row filled in from the dense
    /// output between step ends), one sample of the peak loads: the peaks follow the steps
    /// only, so the summary does not depend on the history mode.
    pub(super) fn sample(
        &mut self,
        ts: f64,
        m: &Motion,
        e: &Eval,
        seg: &Segment,
        quasi: bool,
        fill: bool,
    ) {
        if !fill {
            self.max_load.push(ts, e.load_g);
            for k in 0..seg.n {
                self.peaks[seg.index[k]].push(ts, e.tension[k]);
            }
        }
        if !self.record {
            return;
        }
        let mut row = [0.0; BASE_COLUMNS.len() + MAX_PARACHUTES + SPATIAL_COLUMNS.len()];
        let dx = m.downrange_m - self.x0;
        let dyc = m.crossrange_m - self.y0;
        let va = e.d.airspeed_m_s;
        row[0] = ts;
        row[1] = ts - self.t0;
        row[2] = m.altitude_m;
        row[3] = m.downrange_m;
        row[4] = m.crossrange_m;
        row[5] = m.speed_m_s();
        row[6] = m.vertical_velocity_m_s();
        row[7] = va;
        row[8] = wrapped_deg(m.flight_path_rad());
        row[9] = wrapped_deg(e.d.alpha_rad);
        row[10] = wrapped_deg(m.pitch_rad);
        row[11] = m.pitch_rate_rad_s;
        row[12] = 0.5 * e.density * va * va;
        row[13] = e.load_g;
        row[14] = e.drag_area_m2;
        row[15] = (dx * dx + dyc * dyc).sqrt();
        row[16] = if quasi { 1.0 } else { 0.0 };
        for k in 0..seg.n {
            row[BASE_COLUMNS.len() + seg.index[k]] = e.tension[k];
        }
        if let Some(s) = &m.spatial {
            let at = self.ncols - SPATIAL_COLUMNS.len();
            row[at] = wrapped_deg(e.beta_rad);
            row[at + 1] = e.total_alpha_rad.to_degrees();
            row[at + 2] = s.roll_rate_rad_s;
            row[at + 3] = s.yaw_rate_rad_s;
            row[at + 4] = s.swing_rad.to_degrees();
            row[at + 5] = wrapped_deg(s.swing_azimuth_rad);
        }
        self.history.push(&row[..self.ncols]);
    }
}
