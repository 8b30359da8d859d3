//! Contact between the platform and the booster: a unilateral, frictionless impact with a
//! coefficient of restitution, on the planar outlines of the two bodies.
//!
//! # Outlines
//! Each body is the rectangle of its pitch-plane section, in body coordinates (a along the
//! axis, positive forward; b across): a ∈ [−aft, fore], b ∈ [−r, r]. The platform's runs from
//! its base (aft = d_p behind the CG) to its nose (fore = the CG's distance from the nose), of
//! the platform's radius; the booster's from its front face (fore = d_b ahead of its CG) to its
//! aft end (aft = length − d_b), of the booster's radius. The nose cone is drawn as a cylinder,
//! which only errs on the safe side (it can touch earlier than the real shape).
//!
//! # Detection
//! The penetration of a point q into an outline is the largest of its signed distances from
//! the outline's four side lines, s(q) = max(a − fore, −aft − a, b − r, −r − b) in that body's
//! coordinates: positive outside, zero on the outline, negative inside, and continuous. First
//! contact of two convex outlines is always a corner of one touching a side of the other, so
//! the 8 functions s(corner of one body, other body's outline) falling through zero are the
//! integrator events of a contact. The side whose distance is the largest is the one touched;
//! its outward normal n is the contact normal.
//!
//! # Impact law
//! At a contact with normal n (the touched body's outward normal) at the point q, with r_i the
//! offsets of q from each CG, the frictionless impulse P n on the touching body and −P n on the
//! touched one changes the normal relative velocity of the two material points at q,
//! v_n = (v_touching(q) − v_touched(q))·n, by P / m_eff with the effective mass
//!
//!   1/m_eff = 1/m_1 + 1/m_2 + (n × r_1)²/J_1 + (n × r_2)²/J_2,
//!
//! and Newton's law of restitution v_n⁺ = −e v_n⁻ (0 ≤ e ≤ 1) gives P = −(1 + e) m_eff v_n⁻
//! (Stronge 2000, *Impact Mechanics*, Cambridge University Press, ch. 2 and 5; for a
//! frictionless impact Newton's and Poisson's laws coincide). The impulse conserves linear and
//! angular momentum, and the kinetic energy lost is exactly ½ m_eff (1 − e²) (v_n⁻)²: none for
//! e = 1, the plastic-impact loss ½ m_eff (v_n⁻)² for e = 0. Corners touching at the same time
//! are resolved one after the other until none approaches (sequential impulses).
//!
//! Resting contact (a corner that stays on a side under a load pressing it there) is not
//! modelled: a corner that leaves an impact slower than [`RESTING_SPEED_M_S`] may sink at most
//! [`RESTING_DEPTH_M`] further before the next impact, and after [`MAX_RESTING_IMPACTS`] such
//! impacts the phase fails, naming the state.
//!
//! Units: SI, radians. The bodies' state is read and changed through [`crate::dynamics::two_body`].

use crate::dynamics::two_body::{self, Body, TwoBodies};

/// Default coefficient of restitution of a platform-booster impact (an assumption: no value is
/// published for SARA; low-speed impacts of metal structures through their joints and
/// fittings lie between about 0.3 and 0.8).
pub const DEFAULT_RESTITUTION: f64 = 0.5;
/// The corners that detect a contact sit this far inside the rim, m: two faces of the same
/// radius (the SARA joint) then meet face to face, their corners inside the other's extent,
/// instead of sliding along the line of the other's side, where the penetration stays zero.
pub const CORNER_INSET_M: f64 = 1e-3;
/// A corner within this of an outline at an event counts as touching it, m.
pub const CONTACT_TOLERANCE_M: f64 = 1e-9;
/// A corner leaving an impact slower than this may be resting on the side, m/s.
pub const RESTING_SPEED_M_S: f64 = 1e-6;
/// How much further such a corner may sink before the next impact, m.
pub const RESTING_DEPTH_M: f64 = 1e-7;
/// Most impacts of resting corners in a row before the phase fails.
pub const MAX_RESTING_IMPACTS: usize = 20;
/// Number of corner-outline pairs: 4 platform corners, 4 booster corners.
pub const PAIRS: usize = 8;
/// Approach speeds below this are round-off (a plastic impact leaves exactly zero), m/s.
pub const IMPACT_SPEED_FLOOR_M_S: f64 = 1e-12;
/// Most sequential impulses at one instant.
const MAX_PASSES: usize = 200;

/// The pitch-plane outline of a body about its CG, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outline {
    /// Distance from the CG forward to the front end.
    pub fore_m: f64,
    /// Distance from the CG back to the aft end.
    pub aft_m: f64,
    /// Half-width (radius).
    pub radius_m: f64,
}

impl Outline {
    /// The corners in body coordinates: fore-upper, fore-lower, aft-upper, aft-lower, each
    /// [`CORNER_INSET_M`] inside the rim.
    pub fn corners(&self) -> [(f64, f64); 4] {
        let r = self.radius_m - CORNER_INSET_M;
        [
            (self.fore_m, r),
            (self.fore_m, -r),
            (-self.aft_m, r),
            (-self.aft_m, -r),
        ]
    }

    /// Distance of the farthest corner from the CG, m.
    pub fn bounding_radius_m(&self) -> f64 {
        self.fore_m.max(self.aft_m).hypot(self.radius_m)
    }
}

/// One impact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    /// Which pair (0-3: a platform corner on the booster; 4-7: a booster corner on the platform).
    pub pair: usize,
    /// Normal approach speed before the impulse, −v_n⁻ (positive), m/s.
    pub speed_m_s: f64,
    /// The impulse P, N s.
    pub impulse_n_s: f64,
    /// Effective mass m_eff, kg.
    pub effective_mass_kg: f64,
    /// Kinetic energy lost, ½ m_eff (1 − e²) (v_n⁻)², J.
    pub energy_loss_j: f64,
}

/// The contact model of two bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Masses and inertias.
    pub bodies: TwoBodies,
    /// Platform outline.
    pub platform: Outline,
    /// Booster outline.
    pub booster: Outline,
    /// Coefficient of restitution e.
    pub restitution: f64,
}

/// A body's pose with the sine and cosine of its attitude, taken once for all the corners and
/// sides that use them.
struct Pose {
    body: Body,
    sin_cos: (f64, f64),
}

impl Pose {
    #[inline]
    fn new(body: Body) -> Self {
        Self {
            sin_cos: body.attitude_rad.sin_cos(),
            body,
        }
    }

    /// The frame offset of the body point (a, b) from the CG: [`two_body::rotate`]'s
    /// expression with the attitude's sine and cosine given.
    #[inline]
    fn offset(&self, a: f64, b: f64) -> (f64, f64) {
        let (s, c) = self.sin_cos;
        (a * c + b * s, -a * s + b * c)
    }

    /// The body coordinates of the frame point q: the inverse of [`Pose::offset`] about the CG.
    #[inline]
    fn unrot(&self, q: (f64, f64)) -> (f64, f64) {
        let (x, y) = (q.0 - self.body.cg_m.0, q.1 - self.body.cg_m.1);
        let (s, c) = self.sin_cos;
        (x * c - y * s, x * s + y * c)
    }
}

/// The signed distances of the body point (a, b) from the four side lines of `outline`.
#[inline]
fn side_distances((a, b): (f64, f64), outline: &Outline) -> [f64; 4] {
    [
        a - outline.fore_m,
        -outline.aft_m - a,
        b - outline.radius_m,
        -outline.radius_m - b,
    ]
}

/// The signed distances of the frame point q from the four side lines of `outline` at `pose`,
/// each with the side's outward normal (frame components).
fn sides(q: (f64, f64), outline: &Outline, pose: &Pose) -> [(f64, (f64, f64)); 4] {
    let d = side_distances(pose.unrot(q), outline);
    let (s, c) = pose.sin_cos;
    // rotate(·, ·, α) of the body axes: a → (cos α, −sin α), b → (sin α, cos α)
    let ea = (c, -s);
    let eb = (s, c);
    [
        (d[0], ea),
        (d[1], (-ea.0, -ea.1)),
        (d[2], eb),
        (d[3], (-eb.0, -eb.1)),
    ]
}

/// The penetration among four sides: the first of the largest side distances, and that
/// side's normal.
fn penetration(all: &[(f64, (f64, f64)); 4]) -> (f64, (f64, f64)) {
    let mut best = all[0];
    for s in &all[1..] {
        if s.0 > best.0 {
            best = *s;
        }
    }
    best
}

/// n × r in the frame's sense (the torque of a unit force n at r): n_x r_y − n_y r_x.
#[inline]
fn cross(n: (f64, f64), r: (f64, f64)) -> f64 {
    n.0 * r.1 - n.1 * r.0
}

/// Geometry of one pair at `y`: (penetration, normal, contact point, touching body is the
/// platform).
struct PairState {
    depth: f64,
    normal: (f64, f64),
    point: (f64, f64),
    platform_touches: bool,
    sides: [(f64, (f64, f64)); 4],
}

impl Contact {
    /// Both bodies' poses at `y`, each with its attitude's sine and cosine.
    fn poses(y: &[f64]) -> (Pose, Pose) {
        (
            Pose::new(two_body::platform(y)),
            Pose::new(two_body::booster(y)),
        )
    }

    /// Pair `k`'s touching corner in the frame, with the outline and pose it may enter.
    #[inline]
    fn corner<'p>(
        &self,
        k: usize,
        p: &'p Pose,
        b: &'p Pose,
    ) -> ((f64, f64), &Outline, &'p Pose, bool) {
        let platform_touches = k < 4;
        let (own, own_pose, other, other_pose) = if platform_touches {
            (&self.platform, p, &self.booster, b)
        } else {
            (&self.booster, b, &self.platform, p)
        };
        let (ca, cb) = own.corners()[k % 4];
        let r = own_pose.offset(ca, cb);
        let cg = own_pose.body.cg_m;
        (
            (cg.0 + r.0, cg.1 + r.1),
            other,
            other_pose,
            platform_touches,
        )
    }

    fn pair(&self, k: usize, y: &[f64]) -> PairState {
        let (p, b) = Self::poses(y);
        let (point, other, other_pose, platform_touches) = self.corner(k, &p, &b);
        let sides = sides(point, other, other_pose);
        let (depth, normal) = penetration(&sides);
        PairState {
            depth,
            normal,
            point,
            platform_touches,
            sides,
        }
    }

    /// Pair `k`'s penetration with the poses given: [`penetration`]'s value without the
    /// normals.
    #[inline]
    fn depth_at(&self, k: usize, p: &Pose, b: &Pose) -> f64 {
        let (point, other, other_pose, _) = self.corner(k, p, b);
        let d = side_distances(other_pose.unrot(point), other);
        let mut best = d[0];
        for v in &d[1..] {
            if *v > best {
                best = *v;
            }
        }
        best
    }

    /// Penetration of pair `k` (positive: apart), m: the event function of a contact.
    pub fn depth(&self, k: usize, y: &[f64]) -> f64 {
        let (p, b) = Self::poses(y);
        self.depth_at(k, &p, &b)
    }

    /// The smallest penetration over all pairs, m (negative: the outlines overlap).
    pub fn min_depth(&self, y: &[f64]) -> f64 {
        let (p, b) = Self::poses(y);
        (0..PAIRS)
            .map(|k| self.depth_at(k, &p, &b))
            .fold(f64::INFINITY, f64::min)
    }

    /// Normal relative velocity of pair `k` (positive: separating), m/s, and its effective
    /// mass, kg.
    pub fn normal_velocity(&self, k: usize, y: &[f64]) -> (f64, f64) {
        let s = self.pair(k, y);
        self.normal_velocity_along(&s, s.normal, y)
    }

    /// The contact normal of a touching pair: the nearest side's, or at a corner of the other
    /// outline (two sides within [`CONTACT_TOLERANCE_M`] of each other) the one the point
    /// approaches fastest through.
    fn contact_normal(&self, s: &PairState, y: &[f64]) -> (f64, f64) {
        let mut best = (s.normal, self.normal_velocity_along(s, s.normal, y).0);
        for (d, n) in &s.sides {
            if *d >= s.depth - CONTACT_TOLERANCE_M {
                let v = self.normal_velocity_along(s, *n, y).0;
                if v < best.1 {
                    best = (*n, v);
                }
            }
        }
        best.0
    }

    fn normal_velocity_along(&self, s: &PairState, normal: (f64, f64), y: &[f64]) -> (f64, f64) {
        let (p, b) = (two_body::platform(y), two_body::booster(y));
        let rp = (s.point.0 - p.cg_m.0, s.point.1 - p.cg_m.1);
        let rb = (s.point.0 - b.cg_m.0, s.point.1 - b.cg_m.1);
        let (vp, vb) = (p.point_velocity(rp), b.point_velocity(rb));
        let rel = (vp.0 - vb.0, vp.1 - vb.1);
        let sign = if s.platform_touches { 1.0 } else { -1.0 };
        let vn = sign * (rel.0 * normal.0 + rel.1 * normal.1);
        let tb = &self.bodies;
        let inv = 1.0 / tb.m_p
            + 1.0 / tb.m_b
            + cross(normal, rp).powi(2) / tb.j_p
            + cross(normal, rb).powi(2) / tb.j_b;
        (vn, 1.0 / inv)
    }

    /// Applies the impulse of pair `k` to the velocities in `y` if it approaches; returns the
    /// impact.
    pub fn impulse(&self, k: usize, y: &mut [f64]) -> Option<Impact> {
        let s = self.pair(k, y);
        let normal = self.contact_normal(&s, y);
        let (vn, m_eff) = self.normal_velocity_along(&s, normal, y);
        if vn >= -IMPACT_SPEED_FLOOR_M_S {
            return None;
        }
        let e = self.restitution;
        let impulse = -(1.0 + e) * m_eff * vn;
        // The impulse on the platform: along n when the platform touches, against it otherwise.
        let sign = if s.platform_touches { 1.0 } else { -1.0 };
        let f = (sign * impulse * normal.0, sign * impulse * normal.1);
        let (cp, cb) = (two_body::platform(y).cg_m, two_body::booster(y).cg_m);
        let rp = (s.point.0 - cp.0, s.point.1 - cp.1);
        let rb = (s.point.0 - cb.0, s.point.1 - cb.1);
        self.bodies.apply_impulse(y, f, rp, rb);
        Some(Impact {
            pair: k,
            speed_m_s: -vn,
            impulse_n_s: impulse,
            effective_mass_kg: m_eff,
            energy_loss_j: 0.5 * m_eff * (1.0 - e * e) * vn * vn,
        })
    }

    /// Resolves every touching pair (penetration below [`CONTACT_TOLERANCE_M`]) that
    /// approaches, one after the other, until none does; returns the impacts.
    pub fn resolve(&self, y: &mut [f64]) -> Vec<Impact> {
        let mut impacts = Vec::new();
        for _ in 0..MAX_PASSES {
            let mut any = false;
            for k in 0..PAIRS {
                if self.depth(k, y) <= CONTACT_TOLERANCE_M {
                    if let Some(i) = self.impulse(k, y) {
                        impacts.push(i);
                        any = true;
                    }
                }
            }
            if !any {
                break;
            }
        }
        impacts
    }

    /// Distance of the CGs less the bodies' bounding radii: beyond zero no corner can reach the
    /// other body, m.
    pub fn clearance(&self, y: &[f64]) -> f64 {
        let d = two_body::cg_offset(y);
        d.0.hypot(d.1) - self.platform.bounding_radius_m() - self.booster.bounding_radius_m()
    }

    /// Rate of the CG distance, m/s.
    pub fn distance_rate(y: &[f64]) -> f64 {
        let d = two_body::cg_offset(y);
        let v = two_body::cg_rate(y);
        let l = d.0.hypot(d.1);
        if l > 0.0 {
            (d.0 * v.0 + d.1 * v.1) / l
        } else {
            0.0
        }
    }

    /// Whether the bodies can never touch again in free flight: beyond reach and opening (the
    /// CG distance of two free bodies is √(quadratic in t), increasing for ever once increasing).
    pub fn out_of_reach(&self, y: &[f64]) -> bool {
        self.clearance(y) >= 0.0 && Self::distance_rate(y) >= 0.0
    }
}
