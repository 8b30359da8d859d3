//! The booster-proximity warning: does the spent booster come back near the platform after the
//! phases that track it (separation, restrainer) hand over to the coast?
//!
//! Model. Separation and the restrainer carry the booster's state in
//! [`FlightState::booster`](crate::state::FlightState): the axial opening s between the two
//! bodies (0 at the joint before separation) and its rate ṡ. After the last tracking phase both
//! bodies fly free in the same gravity field, so their relative motion is a straight line,
//! s(t) = s₀ + ṡ t. Neglected: the lateral relative drift (it only adds distance, so the
//! axial-only estimate is conservative), the gravity gradient across the gap
//! (≈ 3 g₀ s/R_E ≈ 5e-5 m/s² at 10 m, a few dm over a 400 s coast — below the resolution of a
//! warning) and the differential drag above the entry interface (which pulls the lighter,
//! draggier booster back along the track, opening the gap).
//!
//! The warning fires when the gap is closing (ṡ < 0) and reaches the configured distance d
//! within the horizon (the duration of the phase that follows, or for ever when none ran):
//! t_d = (s₀ − d)/(−ṡ), 0 if the gap is already below d. An opening gap never warns, even if
//! it is still below d when the tracking ends (the booster is leaving).

use crate::state::BoosterState;

/// Default warning distance, m: about one platform length (the paper's l = 1.75 m), the scale
/// at which a returning booster could touch the platform.
pub const DEFAULT_BOOSTER_WARNING_DISTANCE_M: f64 = 2.0;

/// When the booster comes back within the warning distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Approach {
    /// Time after the end of the tracking phase when the gap reaches the warning distance, s.
    pub time_after_s: f64,
    /// Time after the end of the tracking phase when the gap would close (contact), s.
    pub contact_after_s: f64,
    /// Gap at the end of the tracking phase, m.
    pub gap_m: f64,
    /// Closing speed, m/s (positive).
    pub closing_speed_m_s: f64,
}

/// The approach of the booster within `distance_m` of the platform during the `horizon_s`
/// after the state `booster` (straight-line relative motion), if any.
pub fn approach(booster: &BoosterState, distance_m: f64, horizon_s: f64) -> Option<Approach> {
    let s0 = booster.separation_distance_m;
    let rate = booster.separation_rate_m_s;
    if !(rate < 0.0 && s0.is_finite() && distance_m.is_finite()) {
        return None;
    }
    let closing = -rate;
    let time_after_s = ((s0 - distance_m) / closing).max(0.0);
    if time_after_s > horizon_s {
        return None;
    }
    Some(Approach {
        time_after_s,
        contact_after_s: (s0 / closing).max(0.0),
        gap_m: s0,
        closing_speed_m_s: closing,
    })
}

/// The warning text for an approach after the phase `after` ended.
pub fn warning(a: &Approach, distance_m: f64, after: &str) -> String {
    let gap = a.gap_m;
    let v = a.closing_speed_m_s;
    if gap <= 0.0 {
        format!(
            "the booster is level with or ahead of the platform's base along the separation \
             axis at the end of the {after} (axial gap {gap:.3} m) and still closing at {v:.4} \
             m/s: the coast does not model the booster"
        )
    } else if a.time_after_s <= 0.0 {
        format!(
            "the booster is within {distance_m} m of the platform at the end of the {after} \
             (gap {gap:.3} m) and closing at {v:.4} m/s: contact after {:.1} s if nothing \
             intervenes (straight-line relative motion)",
            a.contact_after_s
        )
    } else {
        format!(
            "the booster comes back within {distance_m} m of the platform {:.1} s after the end \
             of the {after} (gap {gap:.3} m closing at {v:.4} m/s; contact after {:.1} s if \
             nothing intervenes; straight-line relative motion)",
            a.time_after_s, a.contact_after_s
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn booster(gap: f64, rate: f64) -> BoosterState {
        BoosterState {
            separation_distance_m: gap,
            separation_rate_m_s: rate,
            ..BoosterState::default()
        }
    }

    #[test]
    fn closing_booster_reaches_the_warning_distance_at_the_straight_line_time() {
        // 10 m gap closing at 0.05 m/s: at 2 m after 160 s, contact after 200 s.
        let a = approach(&booster(10.0, -0.05), 2.0, 400.0).unwrap();
        assert!((a.time_after_s - 160.0).abs() < 1e-9);
        assert!((a.contact_after_s - 200.0).abs() < 1e-9);
        // Beyond the horizon: no warning.
        assert!(approach(&booster(10.0, -0.05), 2.0, 150.0).is_none());
        // Infinite horizon: it comes back eventually.
        assert!(approach(&booster(10.0, -1e-4), 2.0, f64::INFINITY).is_some());
    }

    #[test]
    fn opening_booster_never_warns_and_a_close_closing_one_warns_at_once() {
        assert!(approach(&booster(0.5, 0.3), 2.0, f64::INFINITY).is_none());
        assert!(approach(&booster(10.0, 0.0), 2.0, f64::INFINITY).is_none());
        let a = approach(&booster(1.0, -0.1), 2.0, 1.0).unwrap();
        assert!(a.time_after_s.abs() < 1e-15);
        assert!(warning(&a, 2.0, "restrainer").contains("within 2 m"));
        let overlap = approach(&booster(-0.4, -0.06), 2.0, 1.0).unwrap();
        assert!(warning(&overlap, 2.0, "restrainer").contains("level with or ahead"));
        let later = approach(&booster(10.0, -0.05), 2.0, 400.0).unwrap();
        assert!(warning(&later, 2.0, "restrainer").contains("160.0 s after"));
    }
}
