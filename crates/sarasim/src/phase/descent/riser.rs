//! The descent's model: its state (the planar platform's, with the crossrange drift
//! appended), and its right-hand side: the planar platform plus the risers' loads, with the
//! canopies' added mass (the module docs of [`super`] give the equations). The drivers,
//! triggers, recorder and summary read the state only through [`DescentDynamics::motion`],
//! [`DescentDynamics::altitude_m`] and the conversions here: the layout is this file's (and the slow
//! manifold's, `quasi_steady`) alone.

use super::MAX_PARACHUTES;
use super::canopy::Active;
use crate::aero::Aerodynamics;
use crate::atmosphere::Atmosphere;
use crate::dynamics::planar::{self, AirLoads, Diagnostics, Loads, PlanarModel, idx};
use crate::environment::Environment;
use crate::gravity::{EarthShape, G0_M_S2, Gravity};
use crate::state::{FlightState, wrap_angle};
use crate::vehicle::Platform;

/// Length of the descent state: the planar body's [`planar::N`] components
/// `[x, h, u, w, θ, ω]`, then the crossrange position and velocity.
pub const STATE_LEN: usize = planar::N + 2;

/// Index of the crossrange position, m.
pub const CROSS: usize = planar::N;
/// Index of the crossrange velocity, m/s.
pub const CROSS_V: usize = planar::N + 1;

/// Where the descending platform is and how it moves at a state: what the descent's history,
/// triggers and summary read of it (the planar body's kinematics with the crossrange drift
/// the descent appends).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Motion {
    /// Altitude above the surface, m.
    pub(super) altitude_m: f64,
    /// Downrange distance along the surface, m.
    pub(super) downrange_m: f64,
    /// Crossrange distance, m.
    pub(super) crossrange_m: f64,
    /// Inertial velocity: downrange, crossrange, up, m/s.
    pub(super) velocity_m_s: [f64; 3],
    /// Pitch attitude above the local horizontal, rad.
    pub(super) pitch_rad: f64,
    /// Pitch rate, rad/s.
    pub(super) pitch_rate_rad_s: f64,
    /// The three-dimensional part (the rigid body in three dimensions; `None` in the plane).
    pub(super) spatial: Option<Spatial>,
}

/// What the rigid body in three dimensions adds to [`Motion`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Spatial {
    /// Roll and yaw body rates (p, r), rad/s.
    pub(super) roll_rate_rad_s: f64,
    pub(super) yaw_rate_rad_s: f64,
    /// The swing: the angle of the body axis (nose direction) from the local downward
    /// vertical, rad in [0, π], and the azimuth of the nose's horizontal displacement from
    /// downrange towards crossrange, rad in (−π, π] (0 where the swing is 0).
    pub(super) swing_rad: f64,
    pub(super) swing_azimuth_rad: f64,
}

impl Motion {
    /// Inertial speed (all three components), m/s.
    #[inline]
    pub(super) fn speed_m_s(&self) -> f64 {
        let [u, v, w] = self.velocity_m_s;
        (u * u + w * w + v * v).sqrt()
    }

    /// Horizontal speed (downrange and crossrange), m/s.
    #[inline]
    pub(super) fn horizontal_speed_m_s(&self) -> f64 {
        self.velocity_m_s[0].hypot(self.velocity_m_s[1])
    }

    /// Vertical velocity, positive up, m/s.
    #[inline]
    pub(super) fn vertical_velocity_m_s(&self) -> f64 {
        self.velocity_m_s[2]
    }

    /// Inertial flight-path angle above the horizontal, rad: in the pitch plane (the
    /// downrange and up components) for the planar model, above the horizontal velocity (in
    /// [−π/2, π/2], as the other phases in three dimensions) for the rigid body in three
    /// dimensions.
    #[inline]
    pub(super) fn flight_path_rad(&self) -> f64 {
        match self.spatial {
            None => self.velocity_m_s[2].atan2(self.velocity_m_s[0]),
            Some(_) => self.velocity_m_s[2].atan2(self.horizontal_speed_m_s()),
        }
    }
}

/// The planar body's part of a descent state.
#[inline]
fn body(y: &[f64; STATE_LEN]) -> [f64; planar::N] {
    let mut y6 = [0.0; planar::N];
    y6.copy_from_slice(&y[..planar::N]);
    y6
}

/// The attached parachutes during one integration segment (fixed size, copied into the RHS).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Segment {
    pub(super) n: usize,
    pub(super) index: [usize; MAX_PARACHUTES],
    pub(super) chutes: [Active; MAX_PARACHUTES],
    pub(super) added_mass: bool,
}

/// The intermediate results of one right-hand-side evaluation that a sample at the same
/// state can reuse.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct RhsParts {
    pub(super) pitch_sin_cos: (f64, f64),
    pub(super) wind: [f64; 2],
    pub(super) air: AirLoads,
}

/// A value computed at one (t, y), for reuse by a later call at the same point (bit-equal).
#[derive(Clone, Copy, Debug)]
pub(super) struct At<T: Copy, const N: usize> {
    pub(super) t: f64,
    pub(super) y: [f64; N],
    pub(super) value: T,
}

impl<T: Copy, const N: usize> At<T, N> {
    /// The value if it was computed at exactly (t, y).
    #[inline]
    pub(super) fn get(cell: &std::cell::Cell<Option<Self>>, t: f64, y: &[f64; N]) -> Option<T> {
        cell.get()
            .filter(|a| a.t.to_bits() == t.to_bits() && same_state(&a.y, y))
            .map(|a| a.value)
    }
}

/// Bit-equal states.
#[inline]
pub(super) fn same_state<const N: usize>(a: &[f64; N], b: &[f64; N]) -> bool {
    a.iter().zip(b).all(|(p, q)| p.to_bits() == q.to_bits())
}

/// Loads and air data at one state.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Eval {
    pub(super) d: Diagnostics,
    pub(super) density: f64,
    pub(super) loads: Loads,
    pub(super) tension: [f64; MAX_PARACHUTES],
    pub(super) drag_area_m2: f64,
    pub(super) crossrange_accel: f64,
    pub(super) load_g: f64,
    /// Total non-gravitational force on the platform (aerodynamics + risers), N.
    pub(super) force_x_n: f64,
    pub(super) force_z_n: f64,
    /// Platform aerodynamic force plus the canopies' drag vectors (no added-mass terms): the
    /// force of the system's shape, N.
    pub(super) shape_force_x_n: f64,
    pub(super) shape_force_z_n: f64,
    /// Canopy drag sum and added-mass sum, N and kg.
    pub(super) canopy_drag_n: f64,
    pub(super) added_mass_kg: f64,
    /// Sideslip β = asin(v/V) and total angle of attack α_t of the CG's air velocity in body
    /// axes, rad (the rigid body in three dimensions; 0 in the plane).
    pub(super) beta_rad: f64,
    pub(super) total_alpha_rad: f64,
}

/// The descent model: the planar platform plus the parachutes of a segment.
pub(super) struct DescentDynamics<'a> {
    pub(super) planar: PlanarModel<'a>,
    pub(super) aero_on: bool,
    pub(super) mass_kg: f64,
    pub(super) inertia_kg_m2: f64,
    /// 1/m and 1/J_p (the right-hand side multiplies).
    pub(super) inv_mass_1_kg: f64,
    pub(super) inv_inertia_1_kg_m2: f64,
}

impl<'a> DescentDynamics<'a> {
    /// The descent model of `platform` in `environment` with the aerodynamics `aero` (none
    /// when `aero_on` is false: then `aero` is a model with no force), ending at
    /// `ground_altitude_m`.
    pub(super) fn new(
        environment: &'a Environment,
        platform: &'a Platform,
        aero: &'a Aerodynamics,
        aero_on: bool,
        ground_altitude_m: f64,
    ) -> Self {
        Self {
            planar: PlanarModel {
                environment,
                platform,
                aero,
                ground_altitude_m,
            },
            aero_on,
            mass_kg: platform.mass_kg,
            inertia_kg_m2: platform.pitch_inertia_kg_m2,
            inv_mass_1_kg: 1.0 / platform.mass_kg,
            inv_inertia_1_kg_m2: 1.0 / platform.pitch_inertia_kg_m2,
        }
    }
}

impl DescentDynamics<'_> {
    /// The descent state of a hand-over [`FlightState`]: the planar body's
    /// ([`planar::to_state`]) with the start's crossrange and no crossrange velocity.
    pub(super) fn state_of(&self, s: &FlightState) -> [f64; STATE_LEN] {
        let mut y = [0.0; STATE_LEN];
        y[..planar::N].copy_from_slice(&planar::to_state(s));
        y[CROSS] = s.crossrange_m;
        y[CROSS_V] = 0.0;
        y
    }

    /// The hand-over state at mission time `time_s` (the crossrange kept, no booster); the
    /// fields the model does not carry come from `template`.
    pub(super) fn flight_state(
        &self,
        time_s: f64,
        y: &[f64; STATE_LEN],
        template: &FlightState,
    ) -> FlightState {
        FlightState {
            crossrange_m: y[CROSS],
            booster: None,
            ..planar::from_state(time_s, &body(y), template)
        }
    }

    /// Altitude above the surface at `y`, m.
    #[inline]
    pub(super) fn altitude_m(&self, y: &[f64; STATE_LEN]) -> f64 {
        y[idx::H]
    }

    /// Position, velocity and attitude at `y`.
    #[inline]
    pub(super) fn motion(&self, y: &[f64; STATE_LEN]) -> Motion {
        Motion {
            altitude_m: y[idx::H],
            downrange_m: y[idx::X],
            crossrange_m: y[CROSS],
            velocity_m_s: [y[idx::U], y[CROSS_V], y[idx::W]],
            pitch_rad: y[idx::THETA],
            pitch_rate_rad_s: y[idx::OMEGA],
            spatial: None,
        }
    }

    /// Loads, air data and the platform's full diagnostics (angles included) at one state:
    /// for outputs and summaries.
    pub(super) fn evaluate(&self, t: f64, y: &[f64; STATE_LEN], seg: &Segment) -> Eval {
        let y6 = body(y);
        let sc = y[idx::THETA].sin_cos();
        let d = self.planar.diagnostics_given_pitch(&y6, sc);
        let wind = self.planar.wind_m_s(y[idx::H]);
        let mut e = self.loads::<true>(t, y, seg, sc, &AirLoads::from(&d), wind);
        e.d = d;
        e
    }

    /// Loads and air data at one state from the platform's air loads `air`, with
    /// (sin θ, cos θ) = `pitch_sin_cos` and the wind `wind` at the state's altitude. `Eval::d` is left at its default. With `FULL` false
    /// (the right-hand side) only `loads` and `crossrange_accel` are filled: the output-only
    /// fields (load factor, tensions, shape force, drag area) are skipped.
    #[inline(always)]
    pub(super) fn loads<const FULL: bool>(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        pitch_sin_cos: (f64, f64),
        air: &AirLoads,
        wind: [f64; 2],
    ) -> Eval {
        let h = y[idx::H];
        let env = self.planar.environment;
        let density = if self.aero_on && air.density_kg_m3 > 0.0 {
            air.density_kg_m3
        } else if seg.n > 0 {
            env.atmosphere.density_kg_m3(h)
        } else {
            0.0
        };
        let (st, ct) = pitch_sin_cos;
        let (u, w, om) = (y[idx::U], y[idx::W], y[idx::OMEGA]);
        let m = self.mass_kg;
        let jp = self.inertia_kg_m2;
        // Platform aerodynamic force in the local frame.
        let fxa = -air.axial_force_n * ct - air.normal_force_n * st;
        let fza = -air.axial_force_n * st + air.normal_force_n * ct;

        let mut e = Eval {
            density,
            ..Eval::default()
        };
        let n = seg.n;
        if !seg.added_mass {
            // Without added mass each riser carries its canopy's drag D = ½ ρ V_a² (C_D S)
            // along −ê = −v_a/V_a: the force −½ ρ (C_D S) V_a v_a needs no division.
            let (mut fx, mut fz, mut mom) = (0.0, 0.0, 0.0);
            let mut drag_sum = 0.0;
            for k in 0..n {
                let c = &seg.chutes[k];
                let (rx, rz, vax, vaz, va2) = c.riser_air(ct, st, u, w, om, wind);
                let (area, _) = c.area(t);
                if FULL {
                    e.drag_area_m2 += area;
                }
                if va2 <= 1e-18 {
                    continue;
                }
                let half_rho_area = 0.5 * density * area;
                let f = half_rho_area * va2.sqrt();
                let drag = half_rho_area * va2;
                drag_sum += drag;
                if FULL {
                    e.tension[k] = drag;
                }
                fx -= f * vax;
                fz -= f * vaz;
                mom -= f * (rx * vaz - rz * vax);
            }
            e.loads = Loads::pitch_plane(fx, fz, mom);
            e.crossrange_accel = self.crossrange_accel(y, air, fxa, fza, wind, drag_sum, 0.0);
            if FULL {
                self.fill_outputs(&mut e, fxa, fza, fxa + fx, fza + fz, drag_sum, 0.0);
            }
            return e;
        }
        let mut ex = [0.0; MAX_PARACHUTES];
        let mut ez = [0.0; MAX_PARACHUTES];
        let mut cc = [0.0; MAX_PARACHUTES];
        let mut rhs_b = [0.0; MAX_PARACHUTES];
        let mut ma = [0.0; MAX_PARACHUTES];
        let mut drag_sum = 0.0;
        let mut ma_sum = 0.0;
        let (mut sfx, mut sfz) = (fxa, fza);
        for k in 0..n {
            let c = &seg.chutes[k];
            let (rx, rz, vax, vaz, va2) = c.riser_air(ct, st, u, w, om, wind);
            let (area, area_rate) = c.area(t);
            if FULL {
                e.drag_area_m2 += area;
            }
            if va2 <= 1e-18 {
                continue;
            }
            let va = va2.sqrt();
            ex[k] = vax / va;
            ez[k] = vaz / va;
            cc[k] = rx * ez[k] - rz * ex[k];
            let drag = 0.5 * density * va2 * area;
            drag_sum += drag;
            if FULL {
                sfx -= drag * ex[k];
                sfz -= drag * ez[k];
            }
            rhs_b[k] = drag;
            if c.added_volume_m3 > 0.0 && c.area0_m2 > 0.0 {
                let f = area / c.area0_m2;
                let full = c.added_volume_m3 * density;
                ma[k] = full * f * f.sqrt();
                let ma_rate = full * 1.5 * f.sqrt() * area_rate / c.area0_m2;
                ma_sum += ma[k];
                let a_ext = (ex[k] * fxa + ez[k] * (fza - m * env.gravity.accel_m_s2(h))) / m
                    + cc[k] * air.moment_n_m / jp
                    - om * om * (ex[k] * rx + ez[k] * rz);
                rhs_b[k] += ma_rate * va + ma[k] * a_ext;
            }
        }
        let mut tension = rhs_b;
        if n == 1 && ma_sum > 0.0 {
            // One riser: (1 + m_a K₁₁) T = b, the elimination below for n = 1 (same
            // operations) without the 8×8 matrix.
            let k11 = (ex[0] * ex[0] + ez[0] * ez[0]) / m + cc[0] * cc[0] / jp;
            let piv = ma[0] * k11 + 1.0;
            tension[0] = if piv.abs() < 1e-300 {
                0.0
            } else {
                tension[0] / piv
            };
        } else if seg.added_mass && ma_sum > 0.0 {
            // (I + diag(m_a) K) T = b, K_ij = ê_i·ê_j/m + c_i c_j/J; Gaussian elimination with
            // partial pivoting on the n×n stack matrix.
            let mut a = [[0.0; MAX_PARACHUTES]; MAX_PARACHUTES];
            for i in 0..n {
                for j in 0..n {
                    let kij = (ex[i] * ex[j] + ez[i] * ez[j]) / m + cc[i] * cc[j] / jp;
                    a[i][j] = ma[i] * kij + if i == j { 1.0 } else { 0.0 };
                }
            }
            solve_in_place(&mut a, &mut tension, n);
        }
        let (mut fx, mut fz, mut mom) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let t_k = tension[k].max(0.0);
            if FULL {
                e.tension[k] = t_k;
            }
            fx -= t_k * ex[k];
            fz -= t_k * ez[k];
            mom -= t_k * cc[k];
        }
        e.loads = Loads::pitch_plane(fx, fz, mom);
        e.crossrange_accel = self.crossrange_accel(y, air, fxa, fza, wind, drag_sum, ma_sum);
        if FULL {
            self.fill_outputs(&mut e, fxa, fza, sfx, sfz, drag_sum, ma_sum);
        }
        e
    }

    /// The crossrange acceleration −(D_platform + Σ D_i)(v − w_y)/(V_a (m + Σ m_a)), with
    /// the platform drag −F_aero · v̂_a (no trigonometry needed).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn crossrange_accel(
        &self,
        y: &[f64; STATE_LEN],
        air: &AirLoads,
        fxa: f64,
        fza: f64,
        wind: [f64; 2],
        drag_sum: f64,
        ma_sum: f64,
    ) -> f64 {
        let va = air.airspeed_m_s;
        if va <= 1e-9 {
            return 0.0;
        }
        let inv_va = 1.0 / va;
        let platform_drag = -(fxa * (y[idx::U] - wind[0]) + fza * y[idx::W]) * inv_va;
        let inv_mass = if ma_sum == 0.0 {
            self.inv_mass_1_kg
        } else {
            1.0 / (self.mass_kg + ma_sum)
        };
        -(platform_drag + drag_sum) * (y[CROSS_V] - wind[1]) * inv_va * inv_mass
    }

    /// The output-only fields of [`Eval`]: load factor, total and shape forces, sums.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn fill_outputs(
        &self,
        e: &mut Eval,
        fxa: f64,
        fza: f64,
        shape_x: f64,
        shape_z: f64,
        drag_sum: f64,
        ma_sum: f64,
    ) {
        let (tx, tz) = (fxa + e.loads.force_n[0], fza + e.loads.force_n[2]);
        e.load_g = (tx * tx + tz * tz).sqrt() / (self.mass_kg * G0_M_S2);
        e.force_x_n = tx;
        e.force_z_n = tz;
        e.shape_force_x_n = shape_x;
        e.shape_force_z_n = shape_z;
        e.canopy_drag_n = drag_sum;
        e.added_mass_kg = ma_sum;
    }

    /// dy/dt at (t, y); returns the platform's air loads it used (for [`Self::sample_eval`]).
    pub(super) fn derivatives(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        dy: &mut [f64; STATE_LEN],
    ) -> RhsParts {
        let y6 = body(y);
        let sc = y[idx::THETA].sin_cos();
        let wind = self.planar.wind_m_s(y[idx::H]);
        let air = self.planar.air_loads(&y6, sc, wind);
        let e = self.loads::<false>(t, y, seg, sc, &air, wind);
        self.rates(y, sc, &air, e.loads, dy);
        dy[CROSS] = y[CROSS_V];
        dy[CROSS_V] = e.crossrange_accel;
        RhsParts {
            pitch_sin_cos: sc,
            wind,
            air,
        }
    }

    /// The planar rates of [`PlanarModel::rates_from_air_loads`] (the module's equations)
    /// with 1/m, 1/J_p and one 1/r: multiplications instead of its five divisions (equal to
    /// rounding).
    #[inline(always)]
    pub(super) fn rates(
        &self,
        y: &[f64; STATE_LEN],
        pitch_sin_cos: (f64, f64),
        air: &AirLoads,
        loads: Loads,
        dy: &mut [f64; STATE_LEN],
    ) {
        let env = self.planar.environment;
        let (st, ct) = pitch_sin_cos;
        let fx = -air.axial_force_n * ct - air.normal_force_n * st + loads.force_n[0];
        let fz = -air.axial_force_n * st + air.normal_force_n * ct + loads.force_n[2];
        let h = y[idx::H];
        let (u, w) = (y[idx::U], y[idx::W]);
        let (x_rate, curv, g) = match env.shape {
            EarthShape::Spherical => {
                let re = env.earth_radius_m;
                let inv_r = 1.0 / (re + h);
                let g = match env.gravity {
                    Gravity::InverseSquare { g0_m_s2, radius_m }
                        if radius_m.to_bits() == re.to_bits() =>
                    {
                        let q = re * inv_r;
                        g0_m_s2 * q * q
                    }
                    gravity => gravity.accel_m_s2(h),
                };
                (u * re * inv_r, inv_r, g)
            }
            EarthShape::Flat => (u, 0.0, env.gravity.accel_m_s2(h)),
        };
        dy[idx::X] = x_rate;
        dy[idx::H] = w;
        dy[idx::U] = fx * self.inv_mass_1_kg - u * w * curv;
        dy[idx::W] = fz * self.inv_mass_1_kg - g + u * u * curv;
        dy[idx::THETA] = y[idx::OMEGA] + u * curv;
        dy[idx::OMEGA] = (air.moment_n_m + loads.moment_n_m[1]) * self.inv_inertia_1_kg_m2;
    }

    /// What [`DescentRecorder::sample`] reads of [`Self::evaluate`] (loads, tensions, load factor,
    /// drag area, airspeed; the angle of attack from `alpha_rad` when given), from the parts
    /// of a right-hand-side evaluation at the same (t, y): the same numbers bit for bit
    /// (`air_loads` gives the loads of the diagnostics exactly), without the sin_cos, the
    /// air data, the aerodynamics and the atan2 a second time.
    pub(super) fn sample_eval(
        &self,
        t: f64,
        y: &[f64; STATE_LEN],
        seg: &Segment,
        parts: &RhsParts,
        alpha_rad: Option<f64>,
    ) -> Eval {
        let mut e = self.loads::<true>(t, y, seg, parts.pitch_sin_cos, &parts.air, parts.wind);
        e.d.airspeed_m_s = parts.air.airspeed_m_s;
        e.d.alpha_rad = alpha_rad.unwrap_or(f64::NAN);
        e
    }

    /// [`Self::air_angles`] with the wind at the state's altitude and the airspeed given (from
    /// a right-hand-side evaluation at the same state: the same numbers bit for bit).
    #[inline]
    pub(super) fn air_angles_in(
        &self,
        y: &[f64; STATE_LEN],
        wind: [f64; 2],
        airspeed: f64,
    ) -> (f64, f64) {
        let ua = y[idx::U] - wind[0];
        let alpha = wrap_angle(y[idx::THETA] - y[idx::W].atan2(ua));
        (airspeed, alpha)
    }

    /// Air-relative speed and angle of attack of the CG, without the aerodynamics.
    pub(super) fn air_angles(&self, y: &[f64; STATE_LEN]) -> (f64, f64) {
        let h = y[idx::H];
        let wind = self
            .planar
            .environment
            .wind
            .velocity_m_s(h - self.planar.ground_altitude_m);
        let ua = y[idx::U] - wind[0];
        let wa = y[idx::W];
        let alpha = wrap_angle(y[idx::THETA] - wa.atan2(ua));
        ((ua * ua + wa * wa).sqrt(), alpha)
    }
}

/// Solves A x = b in place (x returned in `b`) for the leading n×n block.
pub(super) fn solve_in_place(
    a: &mut [[f64; MAX_PARACHUTES]; MAX_PARACHUTES],
    b: &mut [f64; MAX_PARACHUTES],
    n: usize,
) {
    for col in 0..n {
        let mut p = col;
        for r in col + 1..n {
            if a[r][col].abs() > a[p][col].abs() {
                p = r;
            }
        }
        a.swap(col, p);
        b.swap(col, p);
        let piv = a[col][col];
        if piv.abs() < 1e-300 {
            continue;
        }
        let pivot_row = a[col];
        for r in col + 1..n {
            let f = a[r][col] / piv;
            for (x, p) in a[r][col..n].iter_mut().zip(&pivot_row[col..n]) {
                *x -= f * p;
            }
            b[r] -= f * b[col];
        }
    }
    for col in (0..n).rev() {
        let mut s = b[col];
        for c in col + 1..n {
            s -= a[col][c] * b[c];
        }
        let piv = a[col][col];
        b[col] = if piv.abs() < 1e-300 { 0.0 } else { s / piv };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::phase::descent::PlatformAero;

    /// sara.toml with `sets` applied (the loaded scenario: its spec and diagnostics).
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

    /// The right-hand side's multiplications by 1/m, 1/J, 1/r and its division-free riser
    /// force −½ ρ (C_D S) V_a v_a against the planar model's equations
    /// ([`PlanarModel::rates_from_diagnostics`] with the diagnostics) and riser forces −T ê,
    /// T = ½ ρ V_a² (C_D S), ê = v_a / V_a, at states across the descent envelope.
    #[test]
    fn right_hand_side_matches_the_planar_equations_with_riser_drag_to_rounding() {
        let wind = "environment.wind={ model = \"power_law\", reference_speed_m_s = 8, reference_height_m = 10, direction_deg = 30 }";
        let cases: [&[&str]; 4] = [
            &[],
            &["environment.earth=\"flat\"", wind],
            &[wind, "environment.gravity=\"constant\""],
            &["descent.platform_aero=false"],
        ];
        for sets in cases {
            let spec = sara(sets).spec;
            let aero_on = spec.descent().map(|d| d.platform_aero) == Some(PlatformAero::On);
            let no_aero = super::super::no_aerodynamics();
            let aero = if aero_on {
                spec.aero.as_ref().unwrap_or(&no_aero)
            } else {
                &no_aero
            };
            let p = &spec.platform;
            let model = DescentDynamics::new(&spec.environment, p, aero, aero_on, 0.0);
            let mut seg = Segment {
                n: 2,
                ..Segment::default()
            };
            seg.chutes[0] = Active {
                r_axial_m: -0.9,
                r_normal_m: 0.05,
                area0_m2: 2.2,
                area1_m2: 2.2,
                t_cut: f64::INFINITY,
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
                ..Active::default()
            };
            for i in 0..60 {
                let k = i as f64;
                let y = [
                    10.0 * k,
                    50.0 + 110.0 * k,
                    12.0 * (0.7 * k).sin(),
                    -12.0 - 2.0 * k,
                    -1.35 - 0.01 * k,
                    0.4 * (1.3 * k).cos(),
                    3.0 * k,
                    4.0 * (0.3 * k).sin(),
                ];
                let t = 0.05 * k;
                let mut dy = [0.0; STATE_LEN];
                model.derivatives(t, &y, &seg, &mut dy);

                let mut y6 = [0.0; planar::N];
                y6.copy_from_slice(&y[..planar::N]);
                let d = model.planar.diagnostics(&y6);
                let rho = if aero_on {
                    d.density_kg_m3
                } else {
                    spec.environment.atmosphere.density_kg_m3(y[idx::H])
                };
                let w = model.planar.wind_m_s(y[idx::H]);
                let (st, ct) = y[idx::THETA].sin_cos();
                let (mut loads, mut drag_sum) = (Loads::default(), 0.0);
                for c in &seg.chutes[..seg.n] {
                    let rx = c.r_axial_m * ct - c.r_normal_m * st;
                    let rz = c.r_axial_m * st + c.r_normal_m * ct;
                    let vax = y[idx::U] - y[idx::OMEGA] * rz - w[0];
                    let vaz = y[idx::W] + y[idx::OMEGA] * rx;
                    let va = vax.hypot(vaz);
                    let (ex, ez) = (vax / va, vaz / va);
                    let tension = 0.5 * rho * va * va * c.area(t).0;
                    drag_sum += tension;
                    loads.force_n[0] -= tension * ex;
                    loads.force_n[2] -= tension * ez;
                    loads.moment_n_m[1] -= tension * (rx * ez - rz * ex);
                }
                let mut d6 = [0.0; planar::N];
                model.planar.rates_from_diagnostics(&y6, &d, loads, &mut d6);
                let (ct_a, st_a) = (d.alpha_rad.cos(), d.alpha_rad.sin());
                // platform drag along the relative wind from its axial and normal forces
                let platform_drag = d.axial_force_n * ct_a + d.normal_force_n * st_a;
                let cross = -(platform_drag + drag_sum) * (y[CROSS_V] - w[1])
                    / (d.airspeed_m_s * p.mass_kg);
                let reference = [d6[0], d6[1], d6[2], d6[3], d6[4], d6[5], y[CROSS_V], cross];
                // rates scale: the largest acceleration term, so that a difference of
                // cancelling terms is judged against their size
                let scale = 1.0 + loads.force_n[0].abs().max(loads.force_n[2].abs()) / p.mass_kg;
                for (j, (a, b)) in dy.iter().zip(&reference).enumerate() {
                    let tol = 1e-12 * (b.abs() + if j >= 2 { scale } else { 0.0 });
                    assert!(
                        (a - b).abs() <= tol,
                        "{sets:?} state {i} component {j}: {a} vs {b} ({:e})",
                        (a - b).abs()
                    );
                }
            }
        }
    }
}
