//! The settled (quasi-steady) model of the rigid body in three dimensions: the planar body's
//! first-order slow manifold ([`super::quasi_steady`], a point-mass model) in the vertical
//! plane of the body's swing, of azimuth χ from downrange towards crossrange (the plane normal
//! to the body's y axis, as the planar body's y_B = −ĉ). The wind enters in that plane's axes
//! (along it and across it), so the manifold is the planar one turned about the vertical by χ:
//! the vertical speed as the planar one, the horizontal velocity following the 3-D wind with
//! the shear lag in both horizontal directions, the attitude at α_eq in the plane, no rotation.
//! χ is the state's at the hand-over and frozen on the manifold (the shape's
//! [`Shape::plane`]); a symmetric system's loads do not depend on it.

use super::quasi_steady::{
    QUASI_STEADY_ENTRY, QUASI_STEADY_LIMIT, Shape, into_plane, out_of_plane,
};
use super::riser::Segment;
use super::riser3d::DescentDynamics3d;
use crate::dynamics::rigid_body::math::{dot, norm};
use crate::dynamics::rigid_body::{self, LocalFrame, Mat3, Quaternion, RigidState};
use crate::gravity::EarthShape;
use crate::state::{FlightState, Motion3d, wrap_angle};

/// State length of the rigid body in three dimensions.
const N: usize = rigid_body::N;

/// The azimuth of the plane without a defined swing plane (the body's y axis vertical):
/// downrange.
const DOWNRANGE_PLANE: [f64; 2] = [0.0, 1.0];

/// (sin χ, cos χ) of the vertical plane normal to the body's y axis (`rotation` body →
/// inertial) at the local frame `frame`: −y_B's horizontal part is (−sin χ, cos χ).
fn plane_of(rotation: &Mat3, frame: &LocalFrame) -> [f64; 2] {
    let normal = [-rotation[0][1], -rotation[1][1], -rotation[2][1]];
    let (nd, nc) = (dot(normal, frame.downrange), dot(normal, frame.crossrange));
    let h = nd.hypot(nc);
    if h > 1e-9 {
        [-nd / h, nc / h]
    } else {
        DOWNRANGE_PLANE
    }
}

impl DescentDynamics3d<'_> {
    /// The slow model's state z = [x, h, y] (downrange, altitude, crossrange) at `y`.
    pub(super) fn slow_state(&self, y: &[f64; N]) -> [f64; 3] {
        let s = RigidState::of(y);
        let (downrange, crossrange) = self.body.surface_position_m(s.position_m);
        [downrange, self.altitude_m(y), crossrange]
    }

    /// The settled shape at (t, y) (the planar body's at the state's position and airspeed),
    /// in the state's plane.
    pub(super) fn settled_shape(&self, t: f64, y: &[f64; N], seg: &Segment, alpha0: f64) -> Shape {
        let z = self.slow_state(y);
        let speed = self.air_angles(y).0;
        let s = RigidState::of(y);
        let rotation = s.attitude.normalized().rotation_matrix();
        let frame = self.body.local_frame(s.position_m);
        Shape {
            plane: Some(plane_of(&rotation, &frame)),
            ..self
                .manifold
                .learn_shape_at_position(t, &z, seg, speed, alpha0)
        }
    }

    /// The shape the settled model takes over with at (t, y), if its manifold is valid there
    /// (as the planar body's).
    pub(super) fn quasi_entry(
        &self,
        t: f64,
        y: &[f64; N],
        seg: &Segment,
        alpha0: f64,
    ) -> Option<Shape> {
        let shape = self.settled_shape(t, y, seg, alpha0);
        (self.manifold.slow(self.altitude_m(y), &shape).metric < QUASI_STEADY_LIMIT)
            .then_some(shape)
    }

    /// How far `y` is from settled on the manifold of `shape` in the state's plane, in units
    /// of `kappa` (< 1: settled), as the planar body's: the body rate (all three components:
    /// the manifold does not rotate) |ω| V/g and |α_t − α_eq| (α_t signed as the settle
    /// watch's), then the velocity's components along the plane, across it and up against
    /// the manifold's; and the expansion parameter in units of [`QUASI_STEADY_ENTRY`].
    pub(super) fn settle_metric(
        &self,
        y: &[f64; N],
        angles: (f64, f64),
        shape: &Shape,
        kappa: f64,
    ) -> f64 {
        let (v, alpha) = angles;
        let v = v.max(1e-9);
        let s = RigidState::of(y);
        let frame = self.body.local_frame(s.position_m);
        let env = self.body.environment;
        let g = env.gravity.accel_m_s2(frame.altitude_m);
        let rate = norm(s.rate_rad_s);
        let attitude = (rate * v / g).max(wrap_angle(alpha - shape.alpha_rad).abs());
        if attitude > kappa {
            return attitude / kappa;
        }
        let rotation = s.attitude.normalized().rotation_matrix();
        let plane = plane_of(&rotation, &frame);
        let shape = Shape {
            plane: Some(plane),
            ..*shape
        };
        let m = self.manifold.slow(frame.altitude_m, &shape);
        let vel = s.velocity_m_s;
        let [ua, va] = into_plane(
            plane,
            [dot(vel, frame.downrange), dot(vel, frame.crossrange)],
        );
        let dv = (ua - m.u)
            .abs()
            .max((dot(vel, frame.up) - m.w).abs())
            .max((va - m.v).abs());
        ((dv / v).max(attitude) / kappa).max(m.metric.min(1.0) / QUASI_STEADY_ENTRY)
    }

    /// The 13-state on the slow manifold of `shape` at z = [x, h, y]: the manifold's velocity
    /// turned out of its plane, the body's axis at θ = γ_a + α_eq in the plane, y_B normal to
    /// it, no rotation.
    pub(super) fn on_manifold(&self, z: &[f64; 3], shape: &Shape) -> [f64; N] {
        let plane = shape.plane.unwrap_or(DOWNRANGE_PLANE);
        let m = self.manifold.slow(z[1], shape);
        let [vd, vc] = out_of_plane(plane, [m.u, m.v]);
        let [sx, cx] = plane;
        let (st, ct) = m.theta.sin_cos();
        // body axes in the local-horizontal axes (downrange, crossrange, up)
        let x_b = [ct * cx, ct * sx, st];
        let y_b = [sx, -cx, 0.0];
        let z_b = [st * cx, st * sx, -ct];
        let local = [
            [x_b[0], y_b[0], z_b[0]],
            [x_b[1], y_b[1], z_b[1]],
            [x_b[2], y_b[2], z_b[2]],
        ];
        let s = FlightState {
            altitude_m: z[1],
            downrange_m: z[0],
            crossrange_m: z[2],
            velocity_m_s: vd.hypot(m.w),
            flight_path_angle_rad: m.w.atan2(vd),
            motion_3d: Some(Motion3d {
                attitude_local: Quaternion::from_rotation_matrix(&local).to_array(),
                body_rate_rad_s: [0.0; 3],
                crossrange_velocity_m_s: vc,
                booster: None,
            }),
            ..FlightState::default()
        };
        self.state_of(&s)
    }

    /// dz/dt of the settled model, z = [x, h, y], the manifold taken no lower than `floor_m`
    /// (as the planar body's): on a sphere the surface distances' rates of the rigid body's
    /// longitude and latitude.
    pub(super) fn slow_derivatives(
        &self,
        z: &[f64; 3],
        shape: &Shape,
        floor_m: f64,
        dz: &mut [f64; 3],
    ) {
        let plane = shape.plane.unwrap_or(DOWNRANGE_PLANE);
        let m = self.manifold.slow(z[1].max(floor_m), shape);
        let [vd, vc] = out_of_plane(plane, [m.u, m.v]);
        let env = self.body.environment;
        match env.shape {
            EarthShape::Spherical => {
                let re = env.earth_radius_m;
                let r = re + z[1];
                dz[0] = vd * re / (r * (z[2] / re).cos());
                dz[2] = vc * re / r;
            }
            EarthShape::Flat => {
                dz[0] = vd;
                dz[2] = vc;
            }
        }
        dz[1] = m.w;
    }
}
