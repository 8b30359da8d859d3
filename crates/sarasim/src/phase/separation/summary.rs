//! The separation's summary.

use super::{Outcome, SeparationDynamics};
use crate::dynamics::two_body;
use crate::history::Summary;
use crate::state::wrapped_deg;

/// The separation summary: the bodies' state at the end (`pitch_rate_end_rad_s` is the
/// platform's ω_p of Fig 3), the energies and the springs (`springs_touched`: how many ever pushed).
pub fn summary(model: &SeparationDynamics<'_>, outcome: &Outcome) -> Summary {
    let y = &outcome.y_end;
    let (p, b) = (two_body::platform(y), two_body::booster(y));
    let mut s = Summary::new();
    s.set("pitch_rate_end_rad_s", p.rate_rad_s);
    s.set("booster_pitch_rate_end_rad_s", b.rate_rad_s);
    s.set("v_p_m_s", p.velocity_m_s.0);
    s.set("v_b_m_s", b.velocity_m_s.0);
    s.set("relative_velocity_m_s", model.relative_velocity(y));
    s.set("platform_tilt_end_deg", wrapped_deg(p.attitude_rad));
    s.set("booster_tilt_end_deg", wrapped_deg(b.attitude_rad));
    s.set("duration_s", outcome.t_end - outcome.t0);
    s.set("spring_energy_j", outcome.spring_energy_j);
    s.set("kinetic_energy_j", model.bodies.kinetic_energy(y));
    // every spring that pushed at some time: with release delays none is in contact at the
    // start, so the count at the start said nothing
    s.set("springs_touched", outcome.springs_touched as f64);
    s
}
