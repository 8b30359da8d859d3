//! The quasi-steady model: the first-order slow manifold of the settled system.

use super::riser::{CROSS, CROSS_V, DescentDynamics, STATE_LEN, Segment};
use crate::atmosphere::Atmosphere;
use crate::dynamics::planar::idx;
use crate::state::wrap_angle;

/// Settling tolerance κ for the switch to the quasi-steady model: velocities within κ V of the
/// slow manifold, |ω| V/g and |α − α_eq| below κ. κ = 100 rtol clamped to these bounds: the
/// integrator's own noise is ~rtol, and what the switch drops (the rest of a decaying
/// transient) stays below the integration error's effect on the outputs.
pub(super) const SETTLE_TOLERANCE_MIN: f64 = 1e-5;
pub(super) const SETTLE_TOLERANCE_MAX: f64 = 1e-3;
/// Validity bound of the first-order quasi-steady model: the expansion parameters (the
/// density-gradient correction ε and the wind-shear tilt) must stay below this; the neglected
/// terms are of its square (≤ 1e-4).
pub(super) const QUASI_STEADY_LIMIT: f64 = 1e-2;
/// The quasi-steady model takes over only where the expansion parameters are below this
/// (half [`QUASI_STEADY_LIMIT`]): a margin, so that it never starts where it would hand back
/// at once, nor switch to and fro where a parameter hovers at the limit.
pub(super) const QUASI_STEADY_ENTRY: f64 = 0.5 * QUASI_STEADY_LIMIT;
/// Longest step of the quasi-steady model, s (200-300 m of descent). Its right-hand side is a
/// function of the altitude alone, but longer steps were accepted with errors far above the
/// tolerance: at rtol 1e-7, 40 s steps put a 17 m/s-wind descent 0.025 s late at 1 km (the
/// step error estimate is not to be trusted over many cells of the atmosphere's piecewise
/// interpolation); capped at 20 s it agrees with rtol 1e-9 to 2 µs. Cheap: about 20 steps of
/// a right-hand side without the rigid body.
pub(super) const QUASI_MAX_STEP_S: f64 = 20.0;
/// Largest spacing of history rows on the slow manifold (`history = "every_step"`), s.
pub(super) const QUASI_HISTORY_SPACING_S: f64 = 2.0;

/// The settled system's shape, learned from the full state when the quasi-steady model takes
/// over and frozen while it runs.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Shape {
    /// |F| / q: aerodynamic plus canopy force per dynamic pressure, m².
    pub(super) force_area_m2: f64,
    /// Angle from the direction of −F to the air-relative velocity (0 for a symmetric
    /// system), rad.
    pub(super) psi_rad: f64,
    /// Angle of attack, rad.
    pub(super) alpha_rad: f64,
    /// Σ k V_c of the attached canopies (× ρ: their added mass), m³.
    pub(super) added_volume_m3: f64,
    /// The vertical plane the manifold lies in, (sin χ, cos χ) of its azimuth χ from
    /// downrange towards crossrange, for the rigid body in three dimensions (the plane of its
    /// swing); `None` for the planar body (χ = 0: the wind's components as they are).
    pub(super) plane: Option<[f64; 2]>,
}

/// The first-order slow manifold at one altitude.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Slow {
    pub(super) u: f64,
    pub(super) w: f64,
    pub(super) v: f64,
    pub(super) theta: f64,
    /// Largest expansion parameter (see [`QUASI_STEADY_LIMIT`]).
    pub(super) metric: f64,
}

/// The horizontal vector `v` (downrange, crossrange) in the axes of the vertical plane
/// `plane` = (sin χ, cos χ): along it and across it.
#[inline]
pub(super) fn into_plane(plane: [f64; 2], v: [f64; 2]) -> [f64; 2] {
    let [s, c] = plane;
    [c * v[0] + s * v[1], c * v[1] - s * v[0]]
}

/// The vector `v` (along the plane `plane`, across it) back in downrange and crossrange.
#[inline]
pub(super) fn out_of_plane(plane: [f64; 2], v: [f64; 2]) -> [f64; 2] {
    let [s, c] = plane;
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

impl DescentDynamics<'_> {
    /// The state with the air-relative velocity straight down at `speed`, attitude α and no
    /// rotation, at the position of `y`.
    pub(super) fn hanging_state(
        &self,
        y: &[f64; STATE_LEN],
        speed: f64,
        alpha: f64,
    ) -> [f64; STATE_LEN] {
        let wind = self
            .planar
            .environment
            .wind
            .velocity_m_s(y[idx::H] - self.planar.ground_altitude_m);
        let gamma = -std::f64::consts::FRAC_PI_2;
        [
            y[idx::X],
            y[idx::H],
            wind[0],
            -speed,
            gamma + alpha,
            0.0,
            y[CROSS],
            wind[1],
        ]
    }

    /// Equilibrium angle of attack of the hanging system (total moment zero without
    /// rotation), by Newton's method from `alpha0`: 0 for a symmetric system.
    pub(super) fn equilibrium_alpha(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        speed: f64,
        alpha0: f64,
    ) -> f64 {
        let moment = |a: f64| {
            let e = self.evaluate(t, &self.hanging_state(y, speed, a), seg);
            e.d.aero_moment_n_m + e.loads.moment_n_m[1]
        };
        let mut a = alpha0;
        for _ in 0..8 {
            let m0 = moment(a);
            let da = 1e-6;
            let slope = (moment(a + da) - m0) / da;
            if slope == 0.0 || !slope.is_finite() {
                break;
            }
            let step = m0 / slope;
            a -= step.clamp(-0.2, 0.2);
            if step.abs() < 1e-12 {
                break;
            }
        }
        a
    }

    /// The shape of the settled system at the state `y` (angle of attack from the moment
    /// balance, force area and direction from the shape force there).
    pub(super) fn learn_shape(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        alpha0: f64,
    ) -> Shape {
        self.learn_shape_at(t, y, seg, self.air_angles(y).0, alpha0)
    }

    /// [`Self::learn_shape`] at the slow model's position z = [x, h, y] and the airspeed
    /// `speed`.
    pub(super) fn learn_shape_at_position(
        &self,
        t: f64,
        z: &[f64; 3],
        seg: &Segment,
        speed: f64,
        alpha0: f64,
    ) -> Shape {
        let mut y = [0.0; STATE_LEN];
        y[idx::X] = z[0];
        y[idx::H] = z[1];
        y[CROSS] = z[2];
        self.learn_shape_at(t, &y, seg, speed, alpha0)
    }

    /// [`Self::learn_shape`] at the airspeed `speed` (the shape depends on the state only
    /// through its position and airspeed).
    pub(super) fn learn_shape_at(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        speed: f64,
        alpha0: f64,
    ) -> Shape {
        let speed = speed.max(1e-6);
        let alpha = self.equilibrium_alpha(t, y, seg, speed, alpha0);
        let e = self.evaluate(t, &self.hanging_state(y, speed, alpha), seg);
        let q = 0.5 * e.density * speed * speed;
        let f = e.shape_force_x_n.hypot(e.shape_force_z_n);
        let neg_f = (-e.shape_force_z_n).atan2(-e.shape_force_x_n);
        Shape {
            force_area_m2: if q > 0.0 { f / q } else { 0.0 },
            psi_rad: wrap_angle(e.d.flight_path_rad - neg_f),
            alpha_rad: alpha,
            added_volume_m3: seg.chutes[..seg.n].iter().map(|c| c.added_volume_m3).sum(),
            plane: None,
        }
    }

    /// The slow manifold at altitude `h` for `shape` (docs/models.md, Descent: quasi-steady
    /// model): air-relative speed V = V_t (1 + ε), V_t = √(2 m g/(ρ A)),
    /// ε = (m + m_a)/m · V_t² (d ln V_t/dh)/(2g); the force tilts from the vertical by the slow
    /// horizontal acceleration a = (dw/dh) ḣ; crossrange v = w_y − (m + m_a) a_y V / D. With a
    /// plane ([`Shape::plane`]) the wind is taken in its axes, and u, v are the velocity
    /// along and across it.
    pub(super) fn slow(&self, h: f64, shape: &Shape) -> Slow {
        let env = self.planar.environment;
        let ground = self.planar.ground_altitude_m;
        let m = self.mass_kg;
        let rho = env.atmosphere.density_kg_m3(h);
        let (rho_p, rho_m) = (
            env.atmosphere.density_kg_m3(h + 1.0),
            env.atmosphere.density_kg_m3(h - 1.0),
        );
        let g = env.gravity.accel_m_s2(h);
        let (g_p, g_m) = (
            env.gravity.accel_m_s2(h + 1.0),
            env.gravity.accel_m_s2(h - 1.0),
        );
        if rho <= 0.0 || shape.force_area_m2 <= 0.0 {
            return Slow {
                metric: f64::INFINITY,
                ..Slow::default()
            };
        }
        let m_eff = m + shape.added_volume_m3 * rho;
        let vt = (2.0 * m * g / (rho * shape.force_area_m2)).sqrt();
        let dln_vt = 0.25 * ((g_p / g_m).ln() - (rho_p / rho_m).ln());
        let eps = m_eff / m * vt * vt * dln_vt / (2.0 * g);
        let v = vt * (1.0 + eps);
        let w0 = env.wind.velocity_m_s(h - ground);
        // The profile's own derivatives. Where it has no finite shear (a power law at and
        // below the ground: α u/z grows without bound as z → 0⁺) the manifold does not exist:
        // the metric is infinite there, so a long slow step that reaches the ground cannot
        // skip the singular layer above it (the wind's 0 below the ground is not still air).
        let (singular, ([dwx, dwy], [d2wx, d2wy])) = match env.wind.shear(h - ground) {
            Some(s) => (false, s),
            None => (true, ([0.0; 2], [0.0; 2])),
        };
        // In the plane of azimuth χ: the wind's components along it and across it.
        let (w0, [dwx, dwy], [d2wx, d2wy]) = match shape.plane {
            Some(p) => (
                into_plane(p, w0),
                into_plane(p, [dwx, dwy]),
                into_plane(p, [d2wx, d2wy]),
            ),
            None => (w0, [dwx, dwy], [d2wx, d2wy]),
        };
        // First pass: ḣ ≈ −V cos ψ-ish; the slow horizontal accelerations.
        let w_est = -v;
        let (ax, ay) = (dwx * w_est, dwy * w_est);
        let gamma = (-g).atan2(-ax) + shape.psi_rad;
        let (sg, cg) = gamma.sin_cos();
        let drag = m * g * shape.psi_rad.cos();
        let dv = if drag > 0.0 {
            -m_eff * ay * v / drag
        } else {
            0.0
        };
        let second = |d1: f64, d2: f64| {
            if d1 != 0.0 {
                v * v * d2.abs() / (g * d1.abs())
            } else {
                0.0
            }
        };
        let metric = if singular {
            f64::INFINITY
        } else {
            eps.abs()
                .max(ax.abs() / g * (1.0 + second(dwx, d2wx)))
                .max(ay.abs() / g * (m_eff / m) * (1.0 + second(dwy, d2wy)))
        };
        Slow {
            u: w0[0] + v * cg,
            w: v * sg,
            v: w0[1] + dv,
            theta: gamma + shape.alpha_rad,
            metric,
        }
    }

    /// The full state on the slow manifold at z = [x, h, y].
    pub(super) fn reconstruct(&self, z: &[f64; 3], shape: &Shape) -> [f64; STATE_LEN] {
        // z = [x, h, y]: downrange, altitude, crossrange
        let s = self.slow(z[1], shape);
        [z[0], z[1], s.u, s.w, s.theta, 0.0, z[2], s.v]
    }

    /// The slow model's state z = [x, h, y] (downrange, altitude, crossrange) at the full
    /// state `y`.
    pub(super) fn slow_state(&self, y: &[f64; STATE_LEN]) -> [f64; 3] {
        [y[idx::X], y[idx::H], y[CROSS]]
    }

    /// Altitude of the slow model's state `z`, m.
    #[inline]
    pub(super) fn slow_altitude_m(&self, z: &[f64; 3]) -> f64 {
        z[1]
    }

    /// How far the full state is from settled on the slow manifold of `shape`, in units of
    /// the settling tolerance `kappa` (< 1: settled): velocities, rotation and angle of attack;
    /// and the manifold's expansion parameter in units of [`QUASI_STEADY_ENTRY`].
    /// `angles` = [`Self::air_angles`] at `y`.
    pub(super) fn settle_metric(
        &self,
        y: &[f64; STATE_LEN],
        angles: (f64, f64),
        shape: &Shape,
        kappa: f64,
    ) -> f64 {
        let (v, alpha) = angles;
        let v = v.max(1e-9);
        let g = self.planar.environment.gravity.accel_m_s2(y[idx::H]);
        let attitude = (y[idx::OMEGA].abs() * v / g).max(wrap_angle(alpha - shape.alpha_rad).abs());
        if attitude > kappa {
            // Still swinging: skip the (costlier) slow-manifold velocities.
            return attitude / kappa;
        }
        let s = self.slow(y[idx::H], shape);
        let dv = (y[idx::U] - s.u)
            .abs()
            .max((y[idx::W] - s.w).abs())
            .max((y[CROSS_V] - s.v).abs());
        // Settled, and on a manifold valid with a margin: never switch where the model
        // would hand back at once (capped: the event function must stay finite).
        ((dv / v).max(attitude) / kappa).max(s.metric.min(1.0) / QUASI_STEADY_ENTRY)
    }

    /// The altitude below which the first-order manifold of `shape` is invalid under a wind
    /// profile with a singular layer at the ground (a power law: its shear α u/z has no bound
    /// as z → 0⁺, so the expansion parameter reaches [`QUASI_STEADY_LIMIT`] at some height):
    /// the highest such altitude below `h_valid` (where the manifold is valid), by bisection
    /// to 1 µm; the parameter falls with height below the profile's top, as α u/z and
    /// V² (1 − α)/(g z) do. −∞ for a profile without one (the model may run to the ground).
    pub(super) fn validity_floor(&self, shape: &Shape, h_valid: f64) -> f64 {
        let ground = self.planar.ground_altitude_m;
        if self.planar.environment.wind.shear(0.0).is_some() {
            return f64::NEG_INFINITY;
        }
        // invalid at lo (the ground: no finite shear), valid at hi
        let (mut lo, mut hi) = (ground, h_valid);
        for _ in 0..100 {
            if hi - lo <= 1e-6 {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if self.slow(mid, shape).metric >= QUASI_STEADY_LIMIT {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    }

    /// dz/dt of the quasi-steady model, z = [x, h, y], with the manifold taken no lower than
    /// `floor_m` ([`Self::validity_floor`]): the stages of a long step that probe below the
    /// floor see the rates there, a continuous continuation, instead of the manifold's
    /// blow-up and the profile's jump to still air below the ground, so the step that ends
    /// the model at the floor is as accurate as any other.
    pub(super) fn slow_derivatives(
        &self,
        z: &[f64; 3],
        shape: &Shape,
        floor_m: f64,
        dz: &mut [f64; 3],
    ) {
        let s = self.slow(z[1].max(floor_m), shape);
        let env = self.planar.environment;
        dz[0] = match env.shape {
            crate::gravity::EarthShape::Spherical => {
                s.u * env.earth_radius_m / (env.earth_radius_m + z[1])
            }
            crate::gravity::EarthShape::Flat => s.u,
        };
        dz[1] = s.w;
        dz[2] = s.v;
    }
}
