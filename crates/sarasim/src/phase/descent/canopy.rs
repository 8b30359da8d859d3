//! The state of each parachute during a run: its inflation schedule and its status.

use crate::parachute::{self, growth_fraction};

/// The inflation schedule of an attached parachute, everything the right-hand side needs.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Active {
    /// Attachment along b̂ (negative behind the CG) and n̂, m.
    pub(super) r_axial_m: f64,
    pub(super) r_normal_m: f64,
    /// Full drag area (C_D S)₀ and first-stage drag area (reefed or full), m².
    pub(super) area0_m2: f64,
    pub(super) area1_m2: f64,
    /// Line stretch time, first-stage filling time, exponent.
    pub(super) t_deploy: f64,
    pub(super) fill1_s: f64,
    pub(super) exponent: f64,
    /// Reefing cut time (∞ without reefing) and second-stage filling time.
    pub(super) t_cut: f64,
    pub(super) fill2_s: f64,
    /// k V_c of the added mass (× ρ gives kg), 0 without.
    pub(super) added_volume_m3: f64,
    /// This segment integrates an inflation stage up to its end: the stage's law
    /// (t/t_f)^j is continued past t_f instead of clamped, so the right-hand side is smooth
    /// up to and across the segment's end. The end point then has the stage's left limit
    /// (with added mass the riser load jumps there, the ṁ_a V term falling to 0), and the
    /// step that overshoots the end before the event stops it sees no kink.
    pub(super) inflating: bool,
}

impl Active {
    /// Drag area (m²) and its rate (m²/s) at time t.
    /// The riser attachment's offset from the CG in the plane, (r_x, r_z) m, for the pitch
    /// (cos θ, sin θ) = (`ct`, `st`), and the air velocity there (v_x, v_z) m/s with its
    /// square, for the platform velocity (`u`, `w`), pitch rate `om` and the wind.
    #[inline]
    pub(super) fn riser_air(
        &self,
        ct: f64,
        st: f64,
        u: f64,
        w: f64,
        om: f64,
        wind: [f64; 2],
    ) -> (f64, f64, f64, f64, f64) {
        let rx = self.r_axial_m * ct - self.r_normal_m * st;
        let rz = self.r_axial_m * st + self.r_normal_m * ct;
        let vax = u - om * rz - wind[0];
        let vaz = w + om * rx;
        (rx, rz, vax, vaz, vax * vax + vaz * vaz)
    }

    #[inline]
    pub(super) fn area(&self, t: f64) -> (f64, f64) {
        if t < self.t_cut {
            let (f, r) = self.stage(t - self.t_deploy, self.fill1_s);
            (self.area1_m2 * f, self.area1_m2 * r)
        } else {
            let da = self.area0_m2 - self.area1_m2;
            let (f, r) = self.stage(t - self.t_cut, self.fill2_s);
            (self.area1_m2 + da * f, da * r)
        }
    }

    /// Growth fraction and its rate (1/s) `since` s into a stage of filling time `fill`:
    /// [`growth_fraction`] and [`parachute::growth_rate_1_s`], continued past the stage end
    /// when [`Self::inflating`].
    #[inline]
    pub(super) fn stage(&self, since: f64, fill: f64) -> (f64, f64) {
        if fill <= 0.0 {
            // instant inflation: what growth_fraction and growth_rate_1_s return
            return (1.0, 0.0);
        }
        if self.inflating && since >= fill {
            let tau = since / fill;
            let j = self.exponent;
            (tau.powf(j), j * tau.powf(j - 1.0) / fill)
        } else {
            (
                growth_fraction(since, fill, self.exponent),
                parachute::growth_rate_1_s(since, fill, self.exponent),
            )
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Status {
    Stowed,
    Attached,
    Released,
}

/// Per-run bookkeeping of one parachute.
#[derive(Clone, Copy, Debug)]
pub(super) struct ChuteRun {
    pub(super) status: Status,
    pub(super) active: Active,
    /// Absolute time at which an "after" condition of the deploy / release trigger holds.
    pub(super) deploy_after_at: Option<f64>,
    pub(super) release_after_at: Option<f64>,
    /// End of the last inflation stage (NaN until known) and whether it was passed.
    pub(super) t_full_open: f64,
    pub(super) full_open_done: bool,
    /// Reefing cut processed.
    pub(super) cut_done: bool,
    pub(super) t_release: f64,
    pub(super) deploy_speed_m_s: f64,
    pub(super) deploy_altitude_m: f64,
    pub(super) deploy_density_kg_m3: f64,
}
