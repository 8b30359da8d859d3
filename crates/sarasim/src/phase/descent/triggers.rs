//! Deployment and release triggers: the conditions checked at an event.

use super::params::Trigger;

/// Tolerances of the trigger checks at an event: a condition counts as met this close.
pub(super) const EPS_TIME_S: f64 = 1e-9;
pub(super) const EPS_ALTITUDE_M: f64 = 1e-3;
pub(super) const EPS_SPEED_M_S: f64 = 1e-6;
pub(super) const EPS_Q_REL: f64 = 1e-9;

/// The conditions a trigger can be checked against.
#[derive(Clone, Copy, Debug)]
pub(super) struct Now {
    pub(super) t: f64,
    pub(super) phase_t: f64,
    pub(super) altitude_m: f64,
    pub(super) airspeed_m_s: f64,
    pub(super) dynamic_pressure_pa: f64,
}

pub(super) fn due(tr: &Trigger, after_at: Option<f64>, now: &Now) -> bool {
    let tol_t = EPS_TIME_S * now.t.abs().max(1.0);
    tr.time_s.is_some_and(|ts| now.phase_t >= ts - tol_t)
        || after_at.is_some_and(|ta| now.t >= ta - tol_t)
        || tr
            .altitude_m
            .is_some_and(|h| now.altitude_m <= h + EPS_ALTITUDE_M)
        || tr
            .speed_m_s
            .is_some_and(|v| now.airspeed_m_s <= v + EPS_SPEED_M_S)
        || tr
            .dynamic_pressure_pa
            .is_some_and(|q| now.dynamic_pressure_pa <= q * (1.0 + EPS_Q_REL))
}

/// Moves the entries of `items` whose `active` flag is set to the front, in their order, and
/// returns their number.
pub(super) fn keep_active<T>(items: &mut [T], active: &[bool]) -> usize {
    let mut k = 0;
    for (i, &on) in active.iter().enumerate().take(items.len()) {
        if on {
            items[k..=i].rotate_right(1);
            k += 1;
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keep_active_moves_the_active_entries_to_the_front_in_order() {
        let mut v = ["a", "b", "c", "d", "e"];
        assert_eq!(keep_active(&mut v, &[false, true, false, true, true]), 3);
        assert_eq!(&v[..3], &["b", "d", "e"]);
        let mut w = [1, 2, 3];
        assert_eq!(keep_active(&mut w, &[true, true, true]), 3);
        assert_eq!(w, [1, 2, 3]);
        assert_eq!(keep_active(&mut w, &[false, false, false]), 0);
    }
}
