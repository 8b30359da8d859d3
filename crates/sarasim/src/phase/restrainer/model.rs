//! The restrainer dynamics with its parameters resolved: the cord's geometry, regimes and
//! loads on the two bodies of [`crate::dynamics::two_body`], and the set-up of the initial state.

use super::{RestrainerModel, RestrainerParams};
use crate::dynamics::point_mass::PointMass;
use crate::dynamics::two_body::{self, Body, HandOver, Track, TwoBodies, torque};
use crate::error::{FailureState, ModelFailure, SimError};
use crate::phase::contact::{Contact, Outline};
use crate::phase::{PhaseContext, PhaseName};
use crate::state::FlightState;

/// Number of state components: the two bodies' [`two_body::N`](crate::dynamics::two_body::N) ([`two_body::idx`](crate::dynamics::two_body::idx) layout),
/// the torn length, 4 for the platform's trajectory.
pub const N: usize = two_body::N + 5;

/// Index of the state components beyond the rigid-body ones.
pub mod idx {
    /// Torn length l_t, m.
    pub const TORN: usize = 12;
    /// Platform trajectory: downrange, m.
    pub const TX: usize = 13;
    /// Platform trajectory: altitude, m.
    pub const TH: usize = 14;
    /// Platform trajectory: horizontal velocity, m/s.
    pub const TU: usize = 15;
    /// Platform trajectory: vertical velocity, m/s.
    pub const TW: usize = 16;
}

/// State of the cord.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Regime {
    /// No tension.
    Slack,
    /// Tension k e.
    Elastic,
    /// Tension F_R, the cord tears.
    Tearing,
    /// Torn through (l_t = l_R): no cord any more; the bodies fly free until out of reach.
    Released,
}

/// The restrainer dynamics with its parameters resolved.
#[derive(Clone, Copy, Debug)]
pub struct RestrainerDynamics<'a> {
    /// Which model.
    pub kind: RestrainerModel,
    /// The two bodies' masses and pitch inertias.
    pub bodies: TwoBodies,
    /// F_R, N.
    pub force_n: f64,
    /// l_R, m.
    pub tear_length_m: f64,
    /// k, N/m.
    pub stiffness_n_m: f64,
    /// L_0, m.
    pub free_length_m: f64,
    /// A in platform body coordinates, m.
    pub attach_p: (f64, f64),
    /// B in booster body coordinates, m.
    pub attach_b: (f64, f64),
    /// Platform trajectory.
    pub trajectory: PointMass<'a>,
    /// Angle of x above the local horizontal at the start, rad.
    pub beta0: f64,
    /// Downrange at the start, m.
    pub x0_downrange_m: f64,
    /// Contact between the bodies (tether model).
    pub contact: Contact,
}

/// CordLoads of the cord on the bodies.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CordLoads {
    /// Force on the platform (the booster gets the opposite), frame components, N.
    pub force_p: (f64, f64),
    /// Torque on the platform, N m.
    pub torque_p: f64,
    /// Torque on the booster, N m.
    pub torque_b: f64,
    /// Cord tension (paper model: F_R), N.
    pub tension_n: f64,
    /// Rate of the torn length, m/s.
    pub torn_rate_m_s: f64,
}

impl<'a> RestrainerDynamics<'a> {
    /// Points A, B (inertial), their offsets from the CGs, |AB| and the unit vector A → B.
    #[allow(clippy::type_complexity)]
    fn cord(&self, y: &[f64; N]) -> ((f64, f64), (f64, f64), f64, (f64, f64)) {
        let (p, b) = (two_body::platform(y), two_body::booster(y));
        let ra = p.offset(self.attach_p.0, self.attach_p.1);
        let rb = b.offset(self.attach_b.0, self.attach_b.1);
        let d = (
            b.cg_m.0 + rb.0 - p.cg_m.0 - ra.0,
            b.cg_m.1 + rb.1 - p.cg_m.1 - ra.1,
        );
        // a plain root: cord lengths are far from overflow, and hypot costs several times more
        let l = (d.0 * d.0 + d.1 * d.1).sqrt();
        let n = if l > 0.0 {
            (d.0 / l, d.1 / l)
        } else {
            (-1.0, 0.0)
        };
        (ra, rb, l, n)
    }

    /// |AB|, m.
    pub fn cord_distance(&self, y: &[f64; N]) -> f64 {
        self.cord(y).2
    }

    /// d|AB|/dt, m/s.
    pub fn cord_rate(&self, y: &[f64; N]) -> f64 {
        let (ra, rb, _, n) = self.cord(y);
        let va = two_body::platform(y).point_velocity(ra);
        let vb = two_body::booster(y).point_velocity(rb);
        (vb.0 - va.0) * n.0 + (vb.1 - va.1) * n.1
    }

    /// Extension e = |AB| − (L_0 + l_t), m.
    pub fn extension(&self, y: &[f64; N]) -> f64 {
        self.cord_distance(y) - (self.free_length_m + y[idx::TORN])
    }

    /// Relative velocity along x (platform minus booster), m/s.
    pub fn relative_velocity(y: &[f64; N]) -> f64 {
        two_body::cg_rate(y).0
    }

    /// Torn length l_t, m.
    pub fn torn_length_m(&self, y: &[f64; N]) -> f64 {
        y[idx::TORN]
    }

    /// The platform's trajectory in `y`.
    pub fn track(&self, y: &[f64; N]) -> Track {
        Track::of(&y[idx::TX..])
    }

    /// Distance of the bodies' CGs, m.
    pub fn cg_distance(&self, y: &[f64; N]) -> f64 {
        let d = two_body::cg_offset(y);
        (d.0.powi(2) + d.1.powi(2)).sqrt()
    }

    /// The hand-over state at (t, y): `mated_cg_distance_m` is the CG distance at which the
    /// separation distance is zero.
    pub fn flight_state(
        &self,
        t: f64,
        y: &[f64; N],
        crossrange_m: f64,
        mated_cg_distance_m: f64,
    ) -> FlightState {
        two_body::flight_state(
            y,
            &HandOver {
                time_s: t,
                track: self.track(y),
                crossrange_m,
                axis_angle_rad: self.axis_angle(y),
                separation_distance_m: two_body::cg_offset(y).0 - mated_cg_distance_m,
                separation_rate_m_s: Self::relative_velocity(y),
                axial_offset_m: 0.0,
            },
        )
    }

    /// The cord's loads in `regime` (paper model: `Tearing` means the cord acts).
    pub fn loads(&self, regime: Regime, y: &[f64; N]) -> CordLoads {
        match self.kind {
            RestrainerModel::Paper => {
                if regime != Regime::Tearing {
                    return CordLoads::default();
                }
                CordLoads {
                    force_p: (-self.force_n, 0.0),
                    torque_p: -self.force_n
                        * self.tear_length_m
                        * two_body::platform(y).attitude_rad.sin(),
                    torque_b: 0.0,
                    tension_n: self.force_n,
                    torn_rate_m_s: Self::relative_velocity(y),
                }
            }
            // a slack cord pulls on nothing: skip its geometry (the loads are all zero)
            RestrainerModel::Tether if matches!(regime, Regime::Slack | Regime::Released) => {
                CordLoads::default()
            }
            RestrainerModel::Tether => {
                let (ra, rb, l, n) = self.cord(y);
                let tension = match regime {
                    Regime::Slack | Regime::Released => 0.0,
                    Regime::Elastic => self.stiffness_n_m * (l - self.free_length_m - y[idx::TORN]),
                    Regime::Tearing => self.force_n,
                };
                let fp = (tension * n.0, tension * n.1);
                CordLoads {
                    force_p: fp,
                    torque_p: torque(fp, ra),
                    torque_b: torque((-fp.0, -fp.1), rb),
                    tension_n: tension,
                    torn_rate_m_s: if regime == Regime::Tearing {
                        self.cord_rate(y)
                    } else {
                        0.0
                    },
                }
            }
        }
    }

    /// Angle of x above the local horizontal, rad.
    pub fn axis_angle(&self, y: &[f64; N]) -> f64 {
        self.beta0
            + (self.trajectory.horizon_turn_rad(y[idx::TX])
                - self.trajectory.horizon_turn_rad(self.x0_downrange_m))
    }

    /// dy/dt in `regime`.
    pub fn derivatives(&self, regime: Regime, y: &[f64; N], dy: &mut [f64; N]) {
        let l = self.loads(regime, y);
        self.bodies
            .rigid_derivatives(y, l.force_p, l.torque_p, l.torque_b, dy);
        dy[idx::TORN] = l.torn_rate_m_s;
        let extra = self
            .bodies
            .platform_accel_local(l.force_p, self.axis_angle(y));
        self.trajectory
            .derivatives(&y[idx::TX..], extra, &mut dy[idx::TX..]);
    }
}

/// Sets up the model and the initial state.
pub fn setup<'a>(
    ctx: &PhaseContext<'a>,
    params: &RestrainerParams,
    start: Option<&FlightState>,
) -> Result<(RestrainerDynamics<'a>, [f64; N], FlightState, f64), SimError> {
    let phase = PhaseName::Restrainer;
    let booster = ctx.booster.ok_or(SimError::Model {
        phase,
        time_s: start.map_or(0.0, |s| s.time_s),
        reason: ModelFailure::NoBooster,
        state: FailureState::None,
    })?;
    let p = ctx.platform;
    let d_p = params
        .platform_cg_to_joint_m
        .unwrap_or(p.length_m - p.cg_from_nose_m);
    let d_b = params
        .booster_cg_to_joint_m
        .unwrap_or(booster.cg_from_front_m);
    let attach_p = params.platform_attachment_m.unwrap_or([-d_p, 0.0]);
    let attach_b = params.booster_attachment_m.unwrap_or([d_b, 0.0]);
    let mut y = [0.0; N];
    let (trajectory, alpha_p, mated);
    match (start, params.initial.as_ref()) {
        (Some(s), _) => {
            let b = s.booster.ok_or(SimError::Model {
                phase,
                time_s: s.time_s,
                reason: ModelFailure::NoBoosterInStart,
                state: FailureState::flight(*s),
            })?;
            // the frame moves with the platform: its CG at the offset, at rest
            let platform = Body {
                cg_m: (b.cg_offset_axial_m, b.cg_offset_lateral_m),
                velocity_m_s: (0.0, 0.0),
                attitude_rad: b.platform_pitch_rad,
                rate_rad_s: s.pitch_rate_rad_s,
            };
            let booster = Body {
                cg_m: (0.0, 0.0),
                velocity_m_s: (-b.cg_rate_axial_m_s, -b.cg_rate_lateral_m_s),
                attitude_rad: b.pitch_rad,
                rate_rad_s: b.pitch_rate_rad_s,
            };
            two_body::set_bodies(&mut y, &platform, &booster);
            trajectory = *s;
            alpha_p = b.platform_pitch_rad;
            mated = b.cg_offset_axial_m - b.separation_distance_m;
        }
        (None, Some(init)) => {
            let r = init.relative;
            mated = r.mated_cg_distance_m.unwrap_or(d_p + d_b);
            let platform = Body {
                cg_m: (mated + r.x_p_m, 0.0),
                velocity_m_s: (r.v_p_m_s, 0.0),
                attitude_rad: r.alpha_p_rad,
                rate_rad_s: r.omega_p_rad_s,
            };
            let booster = Body {
                cg_m: (r.x_b_m, 0.0),
                velocity_m_s: (r.v_b_m_s, 0.0),
                attitude_rad: r.alpha_b_rad,
                rate_rad_s: r.omega_b_rad_s,
            };
            two_body::set_bodies(&mut y, &platform, &booster);
            trajectory = init.trajectory;
            alpha_p = r.alpha_p_rad;
        }
        (None, None) => return Err(SimError::NoStartState { phase }),
    }
    let traj = crate::dynamics::planar::to_state(&trajectory);
    y[idx::TX..].copy_from_slice(&traj[..4]);
    let bodies = TwoBodies {
        m_p: p.mass_kg,
        m_b: booster.mass_kg,
        j_p: p.pitch_inertia_kg_m2,
        j_b: booster.pitch_inertia_kg_m2,
    };
    let mut model = RestrainerDynamics {
        kind: params.model,
        bodies,
        force_n: params.force_n,
        tear_length_m: params.tear_length_m,
        stiffness_n_m: params.stiffness_n_m,
        free_length_m: 0.0,
        attach_p: (attach_p[0], attach_p[1]),
        attach_b: (attach_b[0], attach_b[1]),
        trajectory: PointMass::platform(
            ctx.environment,
            ctx.platform,
            params.trajectory_drag_coefficient,
        ),
        beta0: trajectory.pitch_rad - alpha_p,
        x0_downrange_m: trajectory.downrange_m,
        contact: Contact {
            bodies,
            platform: Outline {
                fore_m: p.cg_from_nose_m,
                aft_m: d_p,
                radius_m: p.radius_m,
            },
            booster: Outline {
                fore_m: d_b,
                aft_m: (booster.length_m - d_b).max(0.0),
                radius_m: booster.radius_m,
            },
            restitution: params.restitution,
        },
    };
    model.free_length_m = params
        .free_length_m
        .unwrap_or_else(|| model.cord_distance(&y));
    Ok((model, y, trajectory, mated))
}
