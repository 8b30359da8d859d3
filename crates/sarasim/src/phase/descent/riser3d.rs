//! The descent's model in three dimensions (`[dynamics] model = "six_dof"`): the platform is
//! the rigid body of [`crate::dynamics::rigid_body`] (13 state components: inertial position
//! and velocity, attitude quaternion, body rates; its axisymmetric aerodynamics in α_t) and
//! the risers' loads, with the canopies' added mass, in three dimensions. No crossrange point
//! mass: the crossrange is the body's own.
//!
//! Each riser is attached at the body-fixed point r_i = (−d_i, 0, −e_i) in body axes (d_i
//! behind the CG along the axis, e_i along the body normal n̂ = −z_B: the planar model's point
//! in the pitch plane). With the CG's air-relative velocity in body axes v_B (the rigid body's,
//! [`AeroState::air_velocity_body_m_s`]: the 3-D wind from any direction) and the body rate ω,
//!   v_a,i = v_B + ω × r_i,   ê_i = v_a,i / |v_a,i|,   F_i = −T_i ê_i,   M_i = r_i × F_i,
//! all in body axes (over the rotating Earth ω in v_a,i is the rate relative to the air, ω −
//! R(q)ᵀ Ω: [`RigidBodyModel::air_relative_rate_rad_s`]). Without added mass T_i = D_i = ½ ρ |v_a,i|² (C_D S)_i(t). With it the
//! attachment point's acceleration a_i = a + ω̇ × r_i + ω × (ω × r_i), with a and ω̇ from all
//! the loads (m a = F_ext − Σ T_j ê_j, I ω̇ = M_ext − Σ T_j c_j − ω × I ω, c_j = r_j × ê_j),
//! in T_i = D_i + ṁ_a,i V_a,i + m_a,i ê_i · a_i gives the linear system
//!   T_i + m_a,i Σ_j [ê_i·ê_j/m + c_i·I⁻¹c_j] T_j = D_i + ṁ_a,i V_a,i + m_a,i A_i,
//!   A_i = ê_i·F_ext/m + c_i·I⁻¹(M_ext − ω × I ω) + ê_i·(ω × (ω × r_i)),
//! F_ext the aerodynamic force and the weight, M_ext the aerodynamic moment (body axes; ê·(ω̇ ×
//! r) = ω̇·(r × ê) gives the c terms). In the pitch plane (ω = q ŷ, ê in the x-z plane) c_i is
//! along ŷ and this is the planar system of [`super`]. Tensions are clamped at 0.

use super::MAX_PARACHUTES;
use super::riser::{DescentDynamics, Eval, Motion, Segment, Spatial, solve_in_place};
use crate::aero::Aerodynamics;
use crate::dynamics::FlightDynamics;
use crate::dynamics::rigid_body::math::{add, cross, dot, mat_t_vec, mat_vec, norm, scale, sub};
use crate::dynamics::rigid_body::{
    self, AeroState, InertiaTensor, LocalFrame, Mat3, RigidBodyModel, RigidState, Vec3,
};
use crate::environment::Environment;
use crate::gravity::G0_M_S2;
use crate::state::FlightState;
use crate::vehicle::Platform;

/// State length of the rigid body in three dimensions.
const N: usize = rigid_body::N;

/// What one right-hand-side evaluation computed that a sample at the same state reuses.
#[derive(Clone, Copy, Debug)]
pub(super) struct Parts3d {
    pub(super) rotation: Mat3,
    pub(super) frame: LocalFrame,
    pub(super) aero: AeroState,
}

/// The risers' resultant in body axes.
#[derive(Clone, Copy, Debug, Default)]
struct RiserLoads {
    force_body_n: Vec3,
    moment_body_n_m: Vec3,
}

/// The descent model in three dimensions: the rigid body plus the parachutes of a segment.
pub(super) struct DescentDynamics3d<'a> {
    pub(super) body: RigidBodyModel<'a>,
    pub(super) mass_kg: f64,
    /// The planar body of the same platform: its slow manifold is the settled model's
    /// (`settled3d`).
    pub(super) manifold: DescentDynamics<'a>,
}

impl<'a> DescentDynamics3d<'a> {
    /// The model of `platform` (inertia tensor `inertia`) in `environment` with the
    /// aerodynamics `aero` (none when `aero_on` is false: then `aero` is a model with no
    /// force), ending at `ground_altitude_m`.
    pub(super) fn new(
        environment: &'a Environment,
        platform: &'a Platform,
        aero: &'a Aerodynamics,
        aero_on: bool,
        inertia: InertiaTensor,
        ground_altitude_m: f64,
    ) -> Self {
        Self {
            body: RigidBodyModel {
                environment,
                platform,
                aero,
                inertia,
                ground_altitude_m,
            },
            mass_kg: platform.mass_kg,
            manifold: DescentDynamics::new(environment, platform, aero, aero_on, ground_altitude_m),
        }
    }
}

impl DescentDynamics3d<'_> {
    /// The state of a hand-over state (its [`crate::state::Motion3d`] when it has one, else
    /// the planar attitude: no roll, no yaw).
    pub(super) fn state_of(&self, s: &FlightState) -> [f64; N] {
        self.body.state_of(s)
    }

    /// The hand-over state at `time_s` (no booster).
    pub(super) fn flight_state(
        &self,
        time_s: f64,
        y: &[f64; N],
        template: &FlightState,
    ) -> FlightState {
        FlightState {
            booster: None,
            ..self.body.flight_state(time_s, y, template)
        }
    }

    /// Altitude above the surface, m.
    #[inline]
    pub(super) fn altitude_m(&self, y: &[f64; N]) -> f64 {
        self.body
            .local_frame(RigidState::of(y).position_m)
            .altitude_m
    }

    /// Position, velocity (downrange, crossrange, up), attitude and rates at `y`.
    pub(super) fn motion(&self, y: &[f64; N]) -> Motion {
        let s = RigidState::of(y);
        let frame = self.body.local_frame(s.position_m);
        let (downrange_m, crossrange_m) = self.body.surface_position_m(s.position_m);
        let r = s.attitude.normalized().rotation_matrix();
        let x_b = [r[0][0], r[1][0], r[2][0]];
        let (xd, xc, xu) = (
            dot(x_b, frame.downrange),
            dot(x_b, frame.crossrange),
            dot(x_b, frame.up),
        );
        let v = s.velocity_m_s;
        let horizontal = xd.hypot(xc);
        Motion {
            altitude_m: frame.altitude_m,
            downrange_m,
            crossrange_m,
            velocity_m_s: [
                dot(v, frame.downrange),
                dot(v, frame.crossrange),
                dot(v, frame.up),
            ],
            pitch_rad: xu.atan2(xd),
            pitch_rate_rad_s: s.rate_rad_s[1],
            spatial: Some(Spatial {
                roll_rate_rad_s: s.rate_rad_s[0],
                yaw_rate_rad_s: s.rate_rad_s[2],
                swing_rad: horizontal.atan2(-xu),
                swing_azimuth_rad: if horizontal > 0.0 { xc.atan2(xd) } else { 0.0 },
            }),
        }
    }

    /// The CG's airspeed and the angle of attack the settle watch follows: the total angle of
    /// attack α_t with the sign of the body-normal component w (atan2(w, u) in the pitch
    /// plane, the planar model's α).
    pub(super) fn air_angles_of(aero: &AeroState) -> (f64, f64) {
        let w = aero.air_velocity_body_m_s[2];
        (aero.airspeed_m_s, aero.total_alpha_rad.copysign(w))
    }

    /// [`Self::air_angles_of`] at `y`.
    pub(super) fn air_angles(&self, y: &[f64; N]) -> (f64, f64) {
        Self::air_angles_of(&self.parts(y).aero)
    }

    /// The rotation matrix, local frame and aerodynamic state at `y`.
    #[inline]
    fn parts(&self, y: &[f64; N]) -> Parts3d {
        let s = RigidState::of(y);
        let rotation = s.attitude.normalized().rotation_matrix();
        let frame = self.body.local_frame(s.position_m);
        let aero = self.body.aero_state(y, &rotation, &frame);
        Parts3d {
            rotation,
            frame,
            aero,
        }
    }

    /// dy/dt at (t, y): the rigid body under its aerodynamics and the risers' loads.
    pub(super) fn derivatives(
        &self,
        t: f64,
        y: &[f64; N],
        seg: &Segment,
        dy: &mut [f64; N],
    ) -> Parts3d {
        let p = self.parts(y);
        let (r, _) = self.risers::<false>(t, y, seg, &p);
        let force = add(p.aero.force_body_n, r.force_body_n);
        let moment = add(p.aero.moment_body_n_m, r.moment_body_n_m);
        self.body
            .derivatives_under(y, mat_vec(&p.rotation, force), moment, dy);
        p
    }

    /// Loads and air data at (t, y), for outputs.
    pub(super) fn evaluate(&self, t: f64, y: &[f64; N], seg: &Segment) -> Eval {
        self.sample_eval(t, y, seg, &self.parts(y))
    }

    /// [`Self::evaluate`] from the parts of a right-hand side evaluated at (t, y).
    pub(super) fn sample_eval(&self, t: f64, y: &[f64; N], seg: &Segment, p: &Parts3d) -> Eval {
        let (r, mut e) = self.risers::<true>(t, y, seg, p);
        let a = &p.aero;
        let total = add(a.force_body_n, r.force_body_n);
        e.load_g = norm(total) / (self.mass_kg * G0_M_S2);
        let vb = a.air_velocity_body_m_s;
        let v = a.airspeed_m_s;
        e.d.airspeed_m_s = v;
        e.d.alpha_rad = vb[2].atan2(vb[0]);
        e.beta_rad = if v > 0.0 {
            (vb[1] / v).clamp(-1.0, 1.0).asin()
        } else {
            0.0
        };
        e.total_alpha_rad = a.total_alpha_rad;
        e
    }

    /// The risers' loads in body axes at (t, y) (module doc), and with `FULL` the output
    /// fields of [`Eval`] (tensions, drag area, canopy drag and added mass sums, density).
    #[inline(always)]
    fn risers<const FULL: bool>(
        &self,
        t: f64,
        y: &[f64; N],
        seg: &Segment,
        p: &Parts3d,
    ) -> (RiserLoads, Eval) {
        let mut e = Eval::default();
        let mut out = RiserLoads::default();
        let n = seg.n;
        if n == 0 {
            return (out, e);
        }
        let density = p.aero.density_kg_m3;
        if FULL {
            e.density = density;
        }
        let s = RigidState::of(y);
        let w = s.rate_rad_s;
        // the attachment points move through the air at the body's rate relative to it
        let w_air = self.body.air_relative_rate_rad_s(w, &p.rotation);
        let vb = p.aero.air_velocity_body_m_s;
        let m = self.mass_kg;
        let inertia = &self.body.inertia;
        let mut e_hat = [[0.0; 3]; MAX_PARACHUTES];
        let mut c = [[0.0; 3]; MAX_PARACHUTES];
        let mut ma = [0.0; MAX_PARACHUTES];
        let mut b = [0.0; MAX_PARACHUTES];
        let (mut drag_sum, mut ma_sum) = (0.0, 0.0);
        // The external loads' part of the attachment accelerations (with added mass only).
        let mut ext: Option<(Vec3, Vec3)> = None;
        for k in 0..n {
            let ch = &seg.chutes[k];
            let r = [ch.r_axial_m, 0.0, -ch.r_normal_m];
            let va = add(vb, cross(w_air, r));
            let va2 = dot(va, va);
            let (area, area_rate) = ch.area(t);
            if FULL {
                e.drag_area_m2 += area;
            }
            if va2 <= 1e-18 {
                continue;
            }
            let v_mag = va2.sqrt();
            e_hat[k] = scale(va, 1.0 / v_mag);
            c[k] = cross(r, e_hat[k]);
            let drag = 0.5 * density * va2 * area;
            drag_sum += drag;
            b[k] = drag;
            if ch.added_volume_m3 > 0.0 && ch.area0_m2 > 0.0 {
                let f = area / ch.area0_m2;
                let full = ch.added_volume_m3 * density;
                ma[k] = full * f * f.sqrt();
                let ma_rate = full * 1.5 * f.sqrt() * area_rate / ch.area0_m2;
                ma_sum += ma[k];
                let (f_ext, w_dot_ext) = *ext.get_or_insert_with(|| {
                    // the fields' force in body axes: the weight −m g û, and over the
                    // rotating Earth m (g_J2 − 2 Ω × v − Ω × (Ω × r)), the attachment points'
                    // accelerations being relative to the Earth-fixed air
                    let field = match self.body.rotating_field_m_s2(&s) {
                        Some(a) => scale(a, m),
                        None => {
                            let g = self.body.environment.gravity.accel_m_s2(p.frame.altitude_m);
                            scale(p.frame.up, -m * g)
                        }
                    };
                    let weight = mat_t_vec(&p.rotation, field);
                    let gyro = cross(w, inertia.apply(w));
                    (
                        add(p.aero.force_body_n, weight),
                        inertia.solve(sub(p.aero.moment_body_n_m, gyro)),
                    )
                });
                let a_ext = dot(e_hat[k], f_ext) / m
                    + dot(c[k], w_dot_ext)
                    + dot(e_hat[k], cross(w, cross(w, r)));
                b[k] += ma_rate * v_mag + ma[k] * a_ext;
            }
        }
        let mut tension = b;
        if ma_sum > 0.0 {
            // (I + diag(m_a) K) T = b, K_ij = ê_i·ê_j/m + c_i·I⁻¹c_j
            let mut inv_c = [[0.0; 3]; MAX_PARACHUTES];
            for k in 0..n {
                inv_c[k] = inertia.solve(c[k]);
            }
            let mut a = [[0.0; MAX_PARACHUTES]; MAX_PARACHUTES];
            for i in 0..n {
                for j in 0..n {
                    let kij = dot(e_hat[i], e_hat[j]) / m + dot(c[i], inv_c[j]);
                    a[i][j] = ma[i] * kij + if i == j { 1.0 } else { 0.0 };
                }
            }
            solve_in_place(&mut a, &mut tension, n);
        }
        for k in 0..n {
            let t_k = tension[k].max(0.0);
            if FULL {
                e.tension[k] = t_k;
            }
            out.force_body_n = sub(out.force_body_n, scale(e_hat[k], t_k));
            out.moment_body_n_m = sub(out.moment_body_n_m, scale(c[k], t_k));
        }
        if FULL {
            e.canopy_drag_n = drag_sum;
            e.added_mass_kg = ma_sum;
        }
        (out, e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::rigid_body::{Quaternion, platform_inertia};
    use crate::phase::descent::canopy::Active;

    /// sara.toml with `sets` applied.
    fn sara(sets: &[&str]) -> crate::scenario::Scenario {
        let overrides: Vec<crate::scenario::Override> =
            sets.iter().filter_map(|s| s.parse().ok()).collect();
        assert_eq!(overrides.len(), sets.len(), "{sets:?}");
        match crate::scenario::load_str(
            include_str!("../../../../../scenarios/sara.toml"),
            "scenarios/sara.toml",
            &overrides,
        ) {
            Ok(s) => s,
            Err(e) => panic!("{e}"),
        }
    }

    /// The tensions of the 3-D added-mass system satisfy its definition: with the rates the
    /// right-hand side gives (dv/dt, dω/dt from all the loads), each riser carries
    /// T_i = D_i + ṁ_a,i V_a,i + m_a,i ê_i · a_i, a_i = a + ω̇ × r_i + ω × (ω × r_i) the
    /// attachment point's acceleration, at tumbling states off the pitch plane (all three
    /// rates, sideslip, a crosswind, products of inertia), two canopies, one inflating.
    #[test]
    fn added_mass_tensions_satisfy_the_attachment_point_equations_in_three_dimensions() {
        added_mass_tensions_satisfy_the_attachment_point_equations(false);
    }

    /// The same over the rotating WGS84 Earth at Alcântara: the attachment points accelerate
    /// under J2 gravity, Coriolis and centrifugal terms (a weight −g û alone misses them by
    /// ~3e-3 g).
    #[test]
    fn added_mass_tensions_satisfy_the_attachment_point_equations_over_the_rotating_earth() {
        added_mass_tensions_satisfy_the_attachment_point_equations(true);
    }

    fn added_mass_tensions_satisfy_the_attachment_point_equations(rotating: bool) {
        let wind = "environment.wind={ model = \"power_law\", reference_speed_m_s = 9, reference_height_m = 10, direction_deg = 70 }";
        let mut spec = sara(&[wind, "platform.inertia_products_kg_m2=[1.5, -2.0, 0.8]"]).spec;
        if rotating {
            let site = crate::validate::rotating::alcantara();
            spec.environment.rotating = Some(crate::environment::RotatingEarth::wgs84(&site));
        }
        let p = &spec.platform;
        let aero = spec
            .aero
            .clone()
            .unwrap_or_else(|| panic!("sara has [aero]"));
        let inertia = platform_inertia(p).unwrap_or_else(|e| panic!("{e}"));
        let model = DescentDynamics3d::new(&spec.environment, p, &aero, true, inertia, 0.0);
        let mut seg = Segment {
            n: 2,
            added_mass: true,
            ..Segment::default()
        };
        seg.chutes[0] = Active {
            r_axial_m: -0.9,
            r_normal_m: 0.05,
            area0_m2: 2.2,
            area1_m2: 2.2,
            t_cut: f64::INFINITY,
            added_volume_m3: 1.2,
            ..Active::default()
        };
        seg.chutes[1] = Active {
            r_axial_m: -1.0,
            r_normal_m: -0.02,
            area0_m2: 32.0,
            area1_m2: 32.0,
            fill1_s: 2.0,
            exponent: 2.0,
            t_cut: f64::INFINITY,
            added_volume_m3: 60.0,
            ..Active::default()
        };
        let mut checked = 0;
        for i in 0..40 {
            let k = i as f64;
            let h = 200.0 + 120.0 * k;
            // the start point's radius (over WGS84 the equatorial radius: Alcântara is 2.3°
            // south)
            let re = match &spec.environment.rotating {
                Some(earth) => earth.ellipsoid.a_m,
                None => spec.environment.earth_radius_m,
            };
            let (sl, cl) = (1e-4 * k).sin_cos();
            let q = Quaternion::from_axis_angle(
                [0.3 + 0.1 * (k).sin(), -0.7, 0.2 * (1.3 * k).cos()],
                0.4 + 0.05 * k,
            )
            .normalized()
            .to_array();
            let y = [
                (re + h) * cl,
                (re + h) * sl,
                30.0 * k,
                -12.0 - 1.5 * k,
                4.0 * (0.7 * k).sin(),
                3.0 * (0.4 * k).cos(),
                q[0],
                q[1],
                q[2],
                q[3],
                0.3 * (0.9 * k).sin(),
                0.5 * (1.1 * k).cos(),
                -0.4 * (0.6 * k).sin(),
            ];
            let t = 0.05 * k;
            let mut dy = [0.0; N];
            let parts = model.derivatives(t, &y, &seg, &mut dy);
            let (_, e) = model.risers::<true>(t, &y, &seg, &parts);
            if e.tension[..2].iter().any(|&tk| tk <= 0.0) {
                continue; // clamped: the equations hold only for taut risers
            }
            checked += 1;
            let s = RigidState::of(&y);
            let w = s.rate_rad_s;
            let a_b = mat_t_vec(&parts.rotation, [dy[3], dy[4], dy[5]]);
            let w_dot = [dy[10], dy[11], dy[12]];
            let rho = parts.aero.density_kg_m3;
            // the attachments move through the air at the rate relative to it (ω itself over
            // the non-rotating Earth)
            let w_air = model.body.air_relative_rate_rad_s(w, &parts.rotation);
            for (j, ch) in seg.chutes[..2].iter().enumerate() {
                let r = [ch.r_axial_m, 0.0, -ch.r_normal_m];
                let va = add(parts.aero.air_velocity_body_m_s, cross(w_air, r));
                let v = norm(va);
                let e_hat = scale(va, 1.0 / v);
                let (area, rate) = ch.area(t);
                let f = area / ch.area0_m2;
                let ma = ch.added_volume_m3 * rho * f * f.sqrt();
                let ma_rate = ch.added_volume_m3 * rho * 1.5 * f.sqrt() * rate / ch.area0_m2;
                let a_att = add(add(a_b, cross(w_dot, r)), cross(w, cross(w, r)));
                let expected = 0.5 * rho * v * v * area + ma_rate * v + ma * dot(e_hat, a_att);
                let got = e.tension[j];
                assert!(
                    (got - expected).abs() <= 1e-10 * expected.abs().max(1.0),
                    "state {i}, riser {j}: T = {got} against {expected}"
                );
            }
        }
        assert!(checked >= 20, "only {checked} states with taut risers");
    }
}
