//! The state of each parachute during a run: its inflation schedule and its status, and the
//! attached canopies of a segment.

use super::params::ParachuteSpec;
use super::riser::Segment;
use super::triggers::EPS_TIME_S;
use crate::parachute::{self, AddedMass, growth_fraction};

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

/// Where a parachute is in its life.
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
    /// Dynamic pressure of the airspeed at deployment (line stretch), Pa.
    pub(super) deploy_dynamic_pressure_pa: f64,
}

impl ChuteRun {
    /// A stowed parachute `c` on a platform whose base is `base_behind_cg_m` behind the CG.
    pub(super) fn stowed(c: &ParachuteSpec, base_behind_cg_m: f64) -> Self {
        Self {
            status: Status::Stowed,
            active: Active {
                r_axial_m: -c.attachment.behind_cg_m.unwrap_or(base_behind_cg_m),
                r_normal_m: c.attachment.lateral_m,
                area0_m2: c.drag_area_m2,
                area1_m2: c.reefing.map_or(c.drag_area_m2, |r| r.drag_area_m2),
                exponent: c.inflation.exponent(),
                t_cut: f64::INFINITY,
                added_volume_m3: match c.added_mass {
                    AddedMass::None => 0.0,
                    AddedMass::Coefficient {
                        coefficient,
                        volume_m3,
                    } => coefficient * volume_m3,
                },
                ..Active::default()
            },
            deploy_after_at: None,
            release_after_at: None,
            t_full_open: f64::NAN,
            full_open_done: false,
            cut_done: false,
            t_release: f64::NAN,
            deploy_speed_m_s: f64::NAN,
            deploy_altitude_m: f64::NAN,
            deploy_density_kg_m3: f64::NAN,
            deploy_dynamic_pressure_pa: f64::NAN,
        }
    }

    /// Whether the parachute has been deployed (attached or released).
    pub(super) fn deployed(&self) -> bool {
        self.status != Status::Stowed
    }
}

/// The attached canopies of a segment starting at `t`, and what their inflation asks of the
/// integrator.
#[derive(Clone, Copy, Debug)]
pub(super) struct Attached {
    pub(super) seg: Segment,
    /// The earliest end of an inflation stage or reefing cut after `t` (∞ when none), s.
    pub(super) next_stage_s: f64,
    /// The step cap: `h_max`, or t_f/20 of an inflating stage, s.
    pub(super) h_max: f64,
    /// A canopy is inflating.
    pub(super) any_inflating: bool,
    /// Every attached canopy is fully open.
    pub(super) all_open: bool,
}

impl Attached {
    /// The attached canopies of `runs` at `t`, with the step cap `h_max` of the integrator.
    pub(super) fn at(runs: &[ChuteRun], t: f64, h_max: f64) -> Self {
        let mut out = Self {
            seg: Segment::default(),
            next_stage_s: f64::INFINITY,
            h_max,
            any_inflating: false,
            all_open: true,
        };
        let tol_t = EPS_TIME_S * t.abs().max(1.0);
        for (i, r) in runs.iter().enumerate() {
            if r.status != Status::Attached {
                continue;
            }
            let a = &r.active;
            for tk in [a.t_deploy + a.fill1_s, a.t_cut, r.t_full_open] {
                if tk.is_finite() && tk > t + tol_t {
                    out.next_stage_s = out.next_stage_s.min(tk);
                }
            }
            // Resolve the opening: at least ~20 steps over an inflation stage.
            let stage_end = if t < a.t_cut {
                a.t_deploy + a.fill1_s
            } else {
                r.t_full_open
            };
            let fill = if t < a.t_cut { a.fill1_s } else { a.fill2_s };
            let inflating = fill > 0.0 && stage_end > t + tol_t;
            if inflating {
                out.h_max = out.h_max.min(fill / 20.0);
                out.any_inflating = true;
            }
            out.all_open &= r.full_open_done;
            let seg = &mut out.seg;
            seg.index[seg.n] = i;
            seg.chutes[seg.n] = Active { inflating, ..*a };
            seg.added_mass |= a.added_volume_m3 > 0.0;
            seg.n += 1;
        }
        out
    }
}
