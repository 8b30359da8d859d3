//! The separation's summary.

use super::{N3, Outcome, SeparationDynamics, SeparationDynamics3d};
use crate::dynamics::two_body;
use crate::dynamics::two_body_3d;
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

/// The separation summary in three dimensions: the planar keys (the pitch rates as the body
/// rates q, velocities along the separation axis, tilts in the e₁-e₃ plane;
/// `spring_energy_j` the springs' integrated work), and the platform's roll and yaw body
/// rates, the booster's roll rate and the platform's crossrange velocity at the end.
pub fn summary_3d(model: &SeparationDynamics3d<'_>, outcome: &Outcome<N3>) -> Summary {
    let y = &outcome.y_end;
    let (p, b) = (two_body_3d::platform(y), two_body_3d::booster(y));
    let mut s = Summary::new();
    s.set("pitch_rate_end_rad_s", p.rate_body_rad_s[1]);
    s.set("booster_pitch_rate_end_rad_s", b.rate_body_rad_s[1]);
    s.set("v_p_m_s", p.velocity_m_s[0]);
    s.set("v_b_m_s", b.velocity_m_s[0]);
    s.set("relative_velocity_m_s", model.relative_velocity(y));
    s.set(
        "platform_tilt_end_deg",
        wrapped_deg(p.pitch_from_axis_rad()),
    );
    s.set("booster_tilt_end_deg", wrapped_deg(b.pitch_from_axis_rad()));
    s.set("duration_s", outcome.t_end - outcome.t0);
    s.set("spring_energy_j", model.work_j(y));
    s.set("kinetic_energy_j", model.bodies.kinetic_energy(y));
    s.set("springs_touched", outcome.springs_touched as f64);
    s.set("roll_rate_end_rad_s", p.rate_body_rad_s[0]);
    s.set("yaw_rate_end_rad_s", p.rate_body_rad_s[2]);
    s.set("booster_roll_rate_end_rad_s", b.rate_body_rad_s[0]);
    s.set("crossrange_velocity_end_m_s", model.crossrange(y).1);
    s
}
