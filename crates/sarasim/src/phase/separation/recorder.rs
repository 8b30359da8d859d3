//! The separation's history: its columns and the observer of a segment.

use super::{N, SeparationDynamics};
use crate::dynamics::two_body;
use crate::history::History;
use crate::state::wrapped_deg;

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

/// The observer of a segment: history rows and the smallest gap.
pub(super) struct SegmentRecorder<'m, 'a> {
    pub(super) model: &'m SeparationDynamics<'a>,
    pub(super) released: &'m [bool],
    pub(super) active: &'m [bool],
    /// Initial x of the platform and booster CGs.
    pub(super) x0: (f64, f64),
    pub(super) history: &'m mut History,
    pub(super) min_gap: &'m mut f64,
}

impl SegmentRecorder<'_, '_> {
    pub(super) fn sample(&mut self, t: f64, y: &[f64; N]) {
        let mut g_min = f64::INFINITY;
        let mut count = 0.0;
        let mut force = 0.0;
        for j in 0..self.model.spring_count() {
            let g = self.model.gap(j, y);
            if self.released[j]
                && self.model.pad_lateral_on_face(j, y).abs() <= self.model.booster_radius_m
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
            let track = self.model.track(y);
            let (p, b) = (two_body::platform(y), two_body::booster(y));
            let (u, w) = (track.horizontal_m_s, track.vertical_m_s);
            let gamma = w.atan2(u);
            let pitch = self.model.axis_angle(y) + p.attitude_rad;
            self.history.push(&[
                t,
                track.altitude_m,
                track.downrange_m,
                u.hypot(w),
                wrapped_deg(gamma),
                wrapped_deg(pitch),
                wrapped_deg(pitch - gamma),
                p.rate_rad_s,
                p.cg_m.0 - self.x0.0,
                b.cg_m.0 - self.x0.1,
                p.velocity_m_s.0,
                b.velocity_m_s.0,
                wrapped_deg(p.attitude_rad),
                wrapped_deg(b.attitude_rad),
                b.rate_rad_s,
                g_min,
                count,
                force,
            ]);
        }
    }
}
