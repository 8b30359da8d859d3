//! The separation's history: its columns and the observer of a segment.

use super::SpringJoint;
use crate::history::History;

/// Column names of the separation history.
///
/// The first eight are the platform's trajectory and attitude under the names every phase uses
/// (angles wrapped to (−180°, 180°]); `platform_tilt_deg` and `booster_tilt_deg` are the
/// bodies' angles α_p, α_b from the stack's axis before separation (eqs 1-9).
pub const HISTORY_COLUMNS: [&str; 18] = [
    "t_s",
    "altitude_m",
    "downrange_m",
    "velocity_m_s",
    "flight_path_deg",
    "pitch_deg",
    "aoa_deg",
    "pitch_rate_rad_s",
    "x_p_m",
    "x_b_m",
    "v_p_m_s",
    "v_b_m_s",
    "platform_tilt_deg",
    "booster_tilt_deg",
    "booster_pitch_rate_rad_s",
    "gap_min_m",
    "springs_in_contact",
    "spring_force_n",
];

/// Most history columns of a separation model.
const MAX_COLUMNS: usize = 32;

/// The observer of a segment: history rows and the smallest gap.
pub(super) struct SegmentRecorder<'m, D> {
    pub(super) model: &'m D,
    pub(super) released: &'m [bool],
    pub(super) active: &'m [bool],
    /// Initial axial positions of the platform and booster CGs.
    pub(super) x0: (f64, f64),
    pub(super) history: &'m mut History,
    pub(super) min_gap: &'m mut f64,
}

impl<D> SegmentRecorder<'_, D> {
    pub(super) fn sample<const M: usize>(&mut self, t: f64, y: &[f64; M])
    where
        D: SpringJoint<M>,
    {
        let mut g_min = f64::INFINITY;
        let mut count = 0.0;
        let mut force = 0.0;
        for j in 0..self.model.spring_count() {
            let g = self.model.gap(j, y);
            if self.released[j]
                && self.model.pad_lateral_on_face(j, y).abs() <= self.model.booster_face_radius_m()
            {
                g_min = g_min.min(g);
            }
            if self.active[j] {
                count += 1.0;
                force += self.model.spring_force(j, g);
            }
        }
        *self.min_gap = self.min_gap.min(g_min);
        if self.history.last().is_none_or(|r| r[0] < t) {
            let mut row = [0.0; MAX_COLUMNS];
            let row = &mut row[..self.model.columns().len()];
            self.model
                .history_row(t, y, self.x0, g_min, count, force, row);
            self.history.push(row);
        }
    }
}
