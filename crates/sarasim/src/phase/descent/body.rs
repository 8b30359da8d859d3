//! What the descent's driver reads of its model: the seam between the driver (triggers,
//! segments, settle watch, recorder, summary) and the two bodies it flies, the planar body
//! with the crossrange drift ([`DescentDynamics`], `[dynamics] model = "planar"`) and the
//! rigid body in three dimensions ([`DescentDynamics3d`], `"six_dof"`). Both carry the same
//! risers and added mass and the same slow manifold of the quasi-steady model (the rigid
//! body's in the vertical plane of its swing, `settled3d`).

use super::quasi_steady::{QUASI_STEADY_LIMIT, Shape};
use super::riser::{DescentDynamics, Eval, Motion, RhsParts, STATE_LEN, Segment};
use super::riser3d::{DescentDynamics3d, Parts3d};
use crate::dynamics::rigid_body;
use crate::state::FlightState;

/// A descent model with a state of `N` components.
pub(super) trait DescentBody<const N: usize> {
    /// What one right-hand-side evaluation computed that a sample at the same state reuses.
    type Parts: Copy;
    /// Whether the model flies in three dimensions (the history's spatial columns).
    const SPATIAL: bool;

    /// The model's state at a hand-over state.
    fn state_of(&self, s: &FlightState) -> [f64; N];
    /// The hand-over state at mission time `time_s`; the fields the model does not carry come
    /// from `template`.
    fn flight_state(&self, time_s: f64, y: &[f64; N], template: &FlightState) -> FlightState;
    /// Altitude above the surface, m.
    fn altitude_m(&self, y: &[f64; N]) -> f64;
    /// Position, velocity and attitude.
    fn motion(&self, y: &[f64; N]) -> Motion;
    /// The CG's airspeed and the angle of attack the settle watch follows, rad.
    fn air_angles(&self, y: &[f64; N]) -> (f64, f64);
    /// [`Self::air_angles`] from the parts of a right-hand side evaluated at `y`.
    fn air_angles_in(&self, y: &[f64; N], parts: &Self::Parts) -> (f64, f64);
    /// dy/dt at (t, y) with the attached canopies `seg`.
    fn derivatives(&self, t: f64, y: &[f64; N], seg: &Segment, dy: &mut [f64; N]) -> Self::Parts;
    /// Loads and air data for outputs.
    fn evaluate(&self, t: f64, y: &[f64; N], seg: &Segment) -> Eval;
    /// [`Self::evaluate`] from the parts of a right-hand side evaluated at (t, y), with the
    /// angle of attack `alpha_rad` when given.
    fn sample_eval(
        &self,
        t: f64,
        y: &[f64; N],
        seg: &Segment,
        parts: &Self::Parts,
        alpha_rad: Option<f64>,
    ) -> Eval;
    /// Whether the model has a slow manifold (the quasi-steady settled model).
    fn has_slow_manifold(&self) -> bool;
    /// The settled shape of the configuration `seg` at (t, y) (its equilibrium angle of attack
    /// is the settle watch's swing centre); `alpha0` starts the search.
    fn settled_shape(&self, t: f64, y: &[f64; N], seg: &Segment, alpha0: f64) -> Shape;
    /// The settle check of the quasi-steady switch (< 1: settled).
    fn settle_metric(&self, y: &[f64; N], angles: (f64, f64), shape: &Shape, kappa: f64) -> f64;
    /// The shape the quasi-steady model takes over with at (t, y), if its manifold is valid
    /// there.
    fn quasi_entry(&self, t: f64, y: &[f64; N], seg: &Segment, alpha0: f64) -> Option<Shape>;
    /// The planar model of the slow manifold (its expansion parameters, validity floor).
    fn slow_model(&self) -> Option<&DescentDynamics<'_>>;
    /// The slow model's state z = [x, h, y] (downrange, altitude, crossrange) at `y`.
    fn slow_state(&self, y: &[f64; N]) -> [f64; 3];
    /// The model's state on the slow manifold of `shape` at z.
    fn on_manifold(&self, z: &[f64; 3], shape: &Shape) -> [f64; N];
    /// dz/dt on the slow manifold of `shape`, taken no lower than `floor_m`.
    fn slow_derivatives(&self, z: &[f64; 3], shape: &Shape, floor_m: f64, dz: &mut [f64; 3]);
}

impl DescentBody<STATE_LEN> for DescentDynamics<'_> {
    type Parts = RhsParts;
    const SPATIAL: bool = false;

    fn state_of(&self, s: &FlightState) -> [f64; STATE_LEN] {
        DescentDynamics::state_of(self, s)
    }
    fn flight_state(
        &self,
        time_s: f64,
        y: &[f64; STATE_LEN],
        template: &FlightState,
    ) -> FlightState {
        DescentDynamics::flight_state(self, time_s, y, template)
    }
    #[inline]
    fn altitude_m(&self, y: &[f64; STATE_LEN]) -> f64 {
        DescentDynamics::altitude_m(self, y)
    }
    #[inline]
    fn motion(&self, y: &[f64; STATE_LEN]) -> Motion {
        DescentDynamics::motion(self, y)
    }
    #[inline]
    fn air_angles(&self, y: &[f64; STATE_LEN]) -> (f64, f64) {
        DescentDynamics::air_angles(self, y)
    }
    #[inline]
    fn air_angles_in(&self, y: &[f64; STATE_LEN], parts: &RhsParts) -> (f64, f64) {
        DescentDynamics::air_angles_in(self, y, parts.wind, parts.air.airspeed_m_s)
    }
    #[inline]
    fn derivatives(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        dy: &mut [f64; STATE_LEN],
    ) -> RhsParts {
        DescentDynamics::derivatives(self, t, y, seg, dy)
    }
    fn evaluate(&self, t: f64, y: &[f64; STATE_LEN], seg: &Segment) -> Eval {
        DescentDynamics::evaluate(self, t, y, seg)
    }
    fn sample_eval(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        parts: &RhsParts,
        alpha_rad: Option<f64>,
    ) -> Eval {
        DescentDynamics::sample_eval(self, t, y, seg, parts, alpha_rad)
    }
    fn has_slow_manifold(&self) -> bool {
        true
    }
    fn settled_shape(&self, t: f64, y: &[f64; STATE_LEN], seg: &Segment, alpha0: f64) -> Shape {
        self.learn_shape(t, y, seg, alpha0)
    }
    fn settle_metric(
        &self,
        y: &[f64; STATE_LEN],
        angles: (f64, f64),
        shape: &Shape,
        kappa: f64,
    ) -> f64 {
        DescentDynamics::settle_metric(self, y, angles, shape, kappa)
    }
    fn quasi_entry(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        alpha0: f64,
    ) -> Option<Shape> {
        let shape = self.learn_shape(t, y, seg, alpha0);
        // The shape learnt here is the settle check's to O(κ): take over only if its
        // manifold is valid too (else the full model goes on; its settle event cannot
        // fire again before the state has left the manifold).
        (self.slow(self.altitude_m(y), &shape).metric < QUASI_STEADY_LIMIT).then_some(shape)
    }
    fn slow_model(&self) -> Option<&DescentDynamics<'_>> {
        Some(self)
    }
    fn slow_state(&self, y: &[f64; STATE_LEN]) -> [f64; 3] {
        DescentDynamics::slow_state(self, y)
    }
    fn on_manifold(&self, z: &[f64; 3], shape: &Shape) -> [f64; STATE_LEN] {
        self.reconstruct(z, shape)
    }
    fn slow_derivatives(&self, z: &[f64; 3], shape: &Shape, floor_m: f64, dz: &mut [f64; 3]) {
        DescentDynamics::slow_derivatives(self, z, shape, floor_m, dz);
    }
}

impl DescentBody<{ rigid_body::N }> for DescentDynamics3d<'_> {
    type Parts = Parts3d;
    const SPATIAL: bool = true;

    fn state_of(&self, s: &FlightState) -> [f64; rigid_body::N] {
        DescentDynamics3d::state_of(self, s)
    }
    fn flight_state(
        &self,
        time_s: f64,
        y: &[f64; rigid_body::N],
        template: &FlightState,
    ) -> FlightState {
        DescentDynamics3d::flight_state(self, time_s, y, template)
    }
    #[inline]
    fn altitude_m(&self, y: &[f64; rigid_body::N]) -> f64 {
        DescentDynamics3d::altitude_m(self, y)
    }
    #[inline]
    fn motion(&self, y: &[f64; rigid_body::N]) -> Motion {
        DescentDynamics3d::motion(self, y)
    }
    #[inline]
    fn air_angles(&self, y: &[f64; rigid_body::N]) -> (f64, f64) {
        DescentDynamics3d::air_angles(self, y)
    }
    #[inline]
    fn air_angles_in(&self, _y: &[f64; rigid_body::N], parts: &Parts3d) -> (f64, f64) {
        DescentDynamics3d::air_angles_of(&parts.aero)
    }
    #[inline]
    fn derivatives(
        &self,
        t: f64,
        y: &[f64; rigid_body::N],
        seg: &Segment,
        dy: &mut [f64; rigid_body::N],
    ) -> Parts3d {
        DescentDynamics3d::derivatives(self, t, y, seg, dy)
    }
    fn evaluate(&self, t: f64, y: &[f64; rigid_body::N], seg: &Segment) -> Eval {
        DescentDynamics3d::evaluate(self, t, y, seg)
    }
    fn sample_eval(
        &self,
        t: f64,
        y: &[f64; rigid_body::N],
        seg: &Segment,
        parts: &Parts3d,
        _alpha_rad: Option<f64>,
    ) -> Eval {
        DescentDynamics3d::sample_eval(self, t, y, seg, parts)
    }
    fn has_slow_manifold(&self) -> bool {
        true
    }
    fn settled_shape(&self, t: f64, y: &[f64; rigid_body::N], seg: &Segment, alpha0: f64) -> Shape {
        DescentDynamics3d::settled_shape(self, t, y, seg, alpha0)
    }
    fn settle_metric(
        &self,
        y: &[f64; rigid_body::N],
        angles: (f64, f64),
        shape: &Shape,
        kappa: f64,
    ) -> f64 {
        DescentDynamics3d::settle_metric(self, y, angles, shape, kappa)
    }
    fn quasi_entry(
        &self,
        t: f64,
        y: &[f64; rigid_body::N],
        seg: &Segment,
        alpha0: f64,
    ) -> Option<Shape> {
        DescentDynamics3d::quasi_entry(self, t, y, seg, alpha0)
    }
    fn slow_model(&self) -> Option<&DescentDynamics<'_>> {
        Some(&self.manifold)
    }
    fn slow_state(&self, y: &[f64; rigid_body::N]) -> [f64; 3] {
        DescentDynamics3d::slow_state(self, y)
    }
    fn on_manifold(&self, z: &[f64; 3], shape: &Shape) -> [f64; rigid_body::N] {
        DescentDynamics3d::on_manifold(self, z, shape)
    }
    fn slow_derivatives(&self, z: &[f64; 3], shape: &Shape, floor_m: f64, dz: &mut [f64; 3]) {
        DescentDynamics3d::slow_derivatives(self, z, shape, floor_m, dz);
    }
}
