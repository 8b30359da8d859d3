//! Deployment and release triggers: the conditions checked when a segment ends, their firing
//! in cascades, the levels a segment waits for, and the one list of events both models
//! integrate with.

use super::canopy::{ChuteRun, Status};
use super::params::{AfterEvent, ChuteEvent, ParachuteSpec, Trigger};
use super::riser::Motion;
use crate::atmosphere::{Atmosphere, AtmosphereModel};
use crate::ode::{Direction, Event, EventId};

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
    pub(super) density_kg_m3: f64,
    pub(super) dynamic_pressure_pa: f64,
}

impl Now {
    /// The conditions at time `t` (`t0` the phase start) and altitude `altitude_m`, with the
    /// airspeed and the air density there.
    pub(super) fn new(t: f64, t0: f64, altitude_m: f64, airspeed: f64, density: f64) -> Self {
        Self {
            t,
            phase_t: t - t0,
            altitude_m,
            airspeed_m_s: airspeed,
            density_kg_m3: density,
            dynamic_pressure_pa: 0.5 * density * airspeed * airspeed,
        }
    }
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

/// What [`fire_due`] did.
#[derive(Clone, Copy, Debug)]
pub(super) struct Fired {
    /// The loads jump (a canopy appears at its full or reefed area, or goes away): the next
    /// segment's first sample is a new one.
    pub(super) jump: bool,
    /// A deploy, release, reefing cut or end of inflation happened.
    pub(super) changed: bool,
}

/// Fires every trigger that holds `now` (the platform moving as `motion`), in cascades: a deploy may release
/// another chute. An "after" condition starts counting its delay when its event fires.
pub(super) fn fire_due(
    chutes: &[ParachuteSpec],
    runs: &mut [ChuteRun],
    now: &Now,
    motion: &Motion,
) -> Fired {
    let t = now.t;
    let (airspeed, rho_now) = (now.airspeed_m_s, now.density_kg_m3);
    let mut jump = false;
    let mut configuration_changed = false;
    loop {
        let mut fired: Option<(usize, ChuteEvent)> = None;
        let mut changed = false;
        for i in 0..chutes.len() {
            let r = &runs[i];
            let c = &chutes[i];
            let tol_t = EPS_TIME_S * t.abs().max(1.0);
            match r.status {
                Status::Stowed if due(&c.deploy, r.deploy_after_at, now) => {
                    let fill1 = c.inflation.filling_time_s(
                        c.nominal_diameter_m,
                        runs[i].active.area1_m2,
                        airspeed,
                        rho_now,
                    );
                    let r = &mut runs[i];
                    r.status = Status::Attached;
                    r.active.t_deploy = t;
                    r.active.fill1_s = fill1;
                    r.active.t_cut = c
                        .reefing
                        .map_or(f64::INFINITY, |rf| t + rf.cutter_time_s.max(fill1));
                    r.deploy_speed_m_s = motion.speed_m_s();
                    r.deploy_altitude_m = motion.altitude_m;
                    r.deploy_density_kg_m3 = rho_now;
                    r.deploy_dynamic_pressure_pa = now.dynamic_pressure_pa;
                    if c.reefing.is_none() {
                        r.t_full_open = t + fill1;
                    }
                    jump |= fill1 <= 0.0 || c.reefing.is_some();
                    fired = Some((i, ChuteEvent::Deploy));
                }
                Status::Attached if due(&c.release, r.release_after_at, now) => {
                    let r = &mut runs[i];
                    r.status = Status::Released;
                    r.t_release = t;
                    jump = true;
                    fired = Some((i, ChuteEvent::Release));
                }
                Status::Attached if !r.cut_done && t >= r.active.t_cut - tol_t => {
                    let fill2 = c.inflation.filling_time_s(
                        c.nominal_diameter_m,
                        c.drag_area_m2,
                        airspeed,
                        rho_now,
                    );
                    let r = &mut runs[i];
                    r.cut_done = true;
                    r.active.t_cut = t;
                    r.active.fill2_s = fill2;
                    r.t_full_open = t + fill2;
                    jump |= fill2 <= 0.0;
                    changed = true;
                }
                Status::Attached
                    if !r.full_open_done
                        && r.t_full_open.is_finite()
                        && t >= r.t_full_open - tol_t =>
                {
                    runs[i].full_open_done = true;
                    fired = Some((i, ChuteEvent::FullOpen));
                }
                _ => {}
            }
            if fired.is_some() || changed {
                break;
            }
        }
        configuration_changed |= fired.is_some() || changed;
        let Some((src, ev)) = fired else {
            if changed {
                continue;
            }
            break;
        };
        for (j, c) in chutes.iter().enumerate() {
            let follows = |a: &Option<AfterEvent>| {
                a.filter(|a| a.parachute == src && a.event == ev)
                    .map(|a| t + a.delay_s)
            };
            if runs[j].deploy_after_at.is_none() {
                runs[j].deploy_after_at = follows(&c.deploy.after);
            }
            if runs[j].release_after_at.is_none() {
                runs[j].release_after_at = follows(&c.release.after);
            }
        }
    }
    Fired {
        jump,
        changed: configuration_changed,
    }
}

/// The trigger levels a segment waits for: the earliest scheduled time (∞ when none), and the
/// highest altitude, airspeed and dynamic pressure a trigger waits to fall to (−∞ when none).
#[derive(Clone, Copy, Debug)]
pub(super) struct Levels {
    pub(super) time_s: f64,
    pub(super) altitude_m: f64,
    pub(super) speed_m_s: f64,
    pub(super) dynamic_pressure_pa: f64,
}

impl Levels {
    /// The levels of the stowed chutes' deploy triggers and the attached chutes' release
    /// triggers (`t0` the phase start).
    pub(super) fn pending(chutes: &[ParachuteSpec], runs: &[ChuteRun], t0: f64) -> Self {
        let mut levels = Self {
            time_s: f64::INFINITY,
            altitude_m: f64::NEG_INFINITY,
            speed_m_s: f64::NEG_INFINITY,
            dynamic_pressure_pa: f64::NEG_INFINITY,
        };
        for (c, r) in chutes.iter().zip(runs) {
            match r.status {
                Status::Stowed => levels.add(&c.deploy, r.deploy_after_at, t0),
                Status::Attached => levels.add(&c.release, r.release_after_at, t0),
                Status::Released => {}
            }
        }
        levels
    }

    fn add(&mut self, tr: &Trigger, after_at: Option<f64>, t0: f64) {
        if let Some(ts) = tr.time_s {
            self.time_s = self.time_s.min(t0 + ts);
        }
        if let Some(ta) = after_at {
            self.time_s = self.time_s.min(ta);
        }
        if let Some(h) = tr.altitude_m {
            self.altitude_m = self.altitude_m.max(h);
        }
        if let Some(v) = tr.speed_m_s {
            self.speed_m_s = self.speed_m_s.max(v);
        }
        if let Some(q) = tr.dynamic_pressure_pa {
            self.dynamic_pressure_pa = self.dynamic_pressure_pa.max(q);
        }
    }
}

/// The trigger events' functions over the state `z` of either model (the full state or the
/// slow manifold's [x, h, y]), given how to read its altitude and airspeed.
pub(super) struct TriggerFunctions<'a, const N: usize> {
    pub(super) levels: Levels,
    pub(super) ground_m: f64,
    pub(super) atmosphere: &'a AtmosphereModel,
    pub(super) altitude: &'a dyn Fn(&[f64; N]) -> f64,
    pub(super) airspeed: &'a dyn Fn(&[f64; N]) -> f64,
}

/// The descent's integrator events.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum DescentEvent {
    /// The ground altitude is reached.
    Ground,
    /// A trigger's time, or the end of an inflation stage or of the reefing.
    ScheduledTime,
    /// The altitude falls to a trigger's.
    TriggerAltitude,
    /// The airspeed falls to a trigger's.
    TriggerSpeed,
    /// The dynamic pressure falls to a trigger's.
    TriggerDynamicPressure,
    /// The full model has settled on the slow manifold.
    QuasiSteady,
    /// The slow manifold's expansion parameter reaches its limit.
    QuasiSteadyInvalid,
    /// The slow manifold's validity floor above a singular wind layer.
    QuasiSteadyFloor,
    /// The wind profile's top.
    WindTop,
}

impl EventId for DescentEvent {
    fn name(self) -> &'static str {
        match self {
            Self::Ground => "ground",
            Self::ScheduledTime => "scheduled_time",
            Self::TriggerAltitude => "trigger_altitude",
            Self::TriggerSpeed => "trigger_speed",
            Self::TriggerDynamicPressure => "trigger_dynamic_pressure",
            Self::QuasiSteady => "quasi_steady",
            Self::QuasiSteadyInvalid => "quasi_steady_invalid",
            Self::QuasiSteadyFloor => "quasi_steady_floor",
            Self::WindTop => "wind_top",
        }
    }
}

/// The events every segment has, in the order the integrator checks them (simultaneous roots
/// are taken in this order), with their directions.
const TRIGGER_EVENTS: [(DescentEvent, Direction); 5] = [
    (DescentEvent::Ground, Direction::Falling),
    (DescentEvent::ScheduledTime, Direction::Rising),
    (DescentEvent::TriggerAltitude, Direction::Falling),
    (DescentEvent::TriggerSpeed, Direction::Falling),
    (DescentEvent::TriggerDynamicPressure, Direction::Falling),
];

impl<const N: usize> TriggerFunctions<'_, N> {
    /// The value of [`TRIGGER_EVENTS`]`[k]` at (t, z): a root is the event.
    fn value(&self, k: usize, t: f64, z: &[f64; N]) -> f64 {
        let l = &self.levels;
        match k {
            0 => (self.altitude)(z) - self.ground_m,
            1 if l.time_s.is_finite() => t - l.time_s,
            1 => -1.0,
            2 if l.altitude_m.is_finite() => (self.altitude)(z) - l.altitude_m,
            3 if l.speed_m_s.is_finite() => (self.airspeed)(z) - l.speed_m_s,
            4 if l.dynamic_pressure_pa.is_finite() => {
                let v = (self.airspeed)(z);
                0.5 * self.atmosphere.density_kg_m3((self.altitude)(z)) * v * v
                    - l.dynamic_pressure_pa
            }
            _ => 1.0,
        }
    }

    /// Whether [`TRIGGER_EVENTS`]`[k]` can fire (something is pending at its level).
    fn pending(&self, k: usize) -> bool {
        let l = &self.levels;
        match k {
            1 => l.time_s.is_finite(),
            2 => l.altitude_m.is_finite(),
            3 => l.speed_m_s.is_finite(),
            4 => l.dynamic_pressure_pa.is_finite(),
            _ => true,
        }
    }

    /// The event functions of [`TRIGGER_EVENTS`], in its order.
    pub(super) fn functions(&self) -> [impl Fn(f64, &[f64; N]) -> f64 + '_; 5] {
        [0, 1, 2, 3, 4].map(|k| move |t: f64, z: &[f64; N]| self.value(k, t, z))
    }

    /// A segment's events: [`TRIGGER_EVENTS`] with `functions` ([`Self::functions`]), then the
    /// model's own `switches` with whether each can fire. Events that cannot fire (nothing
    /// pending) are left out, the order kept: they are constants, and leaving them out saves
    /// their evaluation after every step.
    pub(super) fn events<'f, F, const K: usize>(
        &self,
        functions: &'f [F; 5],
        switches: [(Event<'f, N, DescentEvent>, bool); K],
    ) -> Vec<Event<'f, N, DescentEvent>>
    where
        F: Fn(f64, &[f64; N]) -> f64,
    {
        let mut events = Vec::with_capacity(5 + K);
        for (k, ((name, direction), f)) in TRIGGER_EVENTS.iter().zip(functions).enumerate() {
            if self.pending(k) {
                events.push(Event::stop(*name, f, *direction));
            }
        }
        events.extend(
            switches
                .into_iter()
                .filter(|(_, can_fire)| *can_fire)
                .map(|(e, _)| e),
        );
        events
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_events_keep_their_order_and_leave_out_what_cannot_fire() {
        let atmosphere = AtmosphereModel::Us1976(crate::atmosphere::Us1976);
        let altitude = |z: &[f64; 2]| z[0];
        let airspeed = |z: &[f64; 2]| z[1];
        let triggers = TriggerFunctions {
            levels: Levels {
                time_s: 30.0,
                altitude_m: f64::NEG_INFINITY,
                speed_m_s: 50.0,
                dynamic_pressure_pa: f64::NEG_INFINITY,
            },
            ground_m: 10.0,
            atmosphere: &atmosphere,
            altitude: &altitude,
            airspeed: &airspeed,
        };
        let fns = triggers.functions();
        let one = |_t: f64, _z: &[f64; 2]| 1.0;
        let events = triggers.events(
            &fns,
            [
                (
                    Event::stop(DescentEvent::WindTop, &one, Direction::Rising),
                    true,
                ),
                (
                    Event::stop(DescentEvent::QuasiSteady, &one, Direction::Rising),
                    false,
                ),
            ],
        );
        let names: Vec<_> = events.iter().map(|e| e.name).collect();
        assert_eq!(
            names,
            [
                DescentEvent::Ground,
                DescentEvent::ScheduledTime,
                DescentEvent::TriggerSpeed,
                DescentEvent::WindTop
            ]
        );
        // each function's root is its level
        let z = [1000.0, 60.0];
        assert_eq!((events[0].function)(0.0, &z).to_bits(), 990f64.to_bits());
        assert_eq!((events[1].function)(12.0, &z).to_bits(), (-18f64).to_bits());
        assert_eq!((events[2].function)(0.0, &z).to_bits(), 10f64.to_bits());
        // the dynamic pressure ½ ρ(h) V² against its level
        let q_level = 0.5 * atmosphere.density_kg_m3(1000.0) * 60.0 * 60.0 - 100.0;
        let with_q = TriggerFunctions {
            levels: Levels {
                dynamic_pressure_pa: 100.0,
                ..triggers.levels
            },
            ..triggers
        };
        assert_eq!(with_q.value(4, 0.0, &z).to_bits(), q_level.to_bits());
        assert!(with_q.pending(4) && !with_q.pending(2));
    }
}
