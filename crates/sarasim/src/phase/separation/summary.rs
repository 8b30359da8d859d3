//! The separation's summary.

use super::{Model, Outcome, idx};
use crate::history::Summary;
use crate::state::wrapped_deg;

/// The separation summary: the bodies' state at the end (`pitch_rate_end_rad_s` is the
/// platform's ω_p of Fig 3), the energies and the springs (`springs_touched`: how many ever pushed).
pub fn summary(model: &Model<'_>, outcome: &Outcome) -> Summary {
    let y = &outcome.y_end;
    let mut s = Summary::new();
    s.set("pitch_rate_end_rad_s", y[idx::WP]);
    s.set("booster_pitch_rate_end_rad_s", y[idx::WB]);
    s.set("v_p_m_s", y[idx::VXP]);
    s.set("v_b_m_s", y[idx::VXB]);
    s.set("relative_velocity_m_s", y[idx::VXP] - y[idx::VXB]);
    s.set("platform_tilt_end_deg", wrapped_deg(y[idx::AP]));
    s.set("booster_tilt_end_deg", wrapped_deg(y[idx::AB]));
    s.set("duration_s", outcome.t_end - outcome.t0);
    s.set("spring_energy_j", outcome.spring_energy_j);
    s.set("kinetic_energy_j", model.kinetic_energy(y));
    // every spring that pushed at some time: with release delays none is in contact at the
    // start, so the count at the start said nothing
    s.set("springs_touched", outcome.springs_touched as f64);
    s
}
