//! Residual acceleration in the experiment box (the paper's eq 12 and beyond).
//!
//! A point of the experiment at distance l_m from the platform's CG feels, relative to free fall:
//! - the centripetal acceleration of the pitch rotation, a_c = l_m ω² (the paper's eq 12 counts
//!   only this one: G_m = a_m / g = l_m ω_p² / g);
//! - the tangential acceleration of an angular acceleration, a_t = l_m |dω/dt|, perpendicular to
//!   a_c;
//! - the drag deceleration of the whole platform, a_d = ρ V² C_D S / (2 m).
//!
//! All are expressed as fractions of g0 = 9.80665 m/s² (the paper's "g"). The direction of the
//! experiment relative to the flight direction is not modelled, so the total is the upper bound
//! `g_residual = (√(a_c² + a_t²) + a_d) / g0` (rotation terms added as the orthogonal vectors they
//! are, drag added as if aligned with them). Gravity gradient (≈ 3 g0 l_m / R_E ≈ 2e-7 at
//! l_m = 0.4 m, `docs/references.md` §7) is below every threshold of interest and is not included.
//!
//! Pure functions, usable on any history (restrainer, coast, a mission).

use crate::gravity::G0_M_S2;

/// The paper's eq 12: G_m = l_m ω² / g0, the centripetal acceleration at `distance_m` from the
/// CG for a pitch rate `omega_rad_s`, in units of g0.
pub fn g_m(distance_m: f64, omega_rad_s: f64) -> f64 {
    distance_m * omega_rad_s * omega_rad_s / G0_M_S2
}

/// Drag deceleration ρ V² C_D S / (2 m), m/s².
pub fn drag_acceleration_m_s2(
    density_kg_m3: f64,
    speed_m_s: f64,
    drag_coefficient: f64,
    reference_area_m2: f64,
    mass_kg: f64,
) -> f64 {
    0.5 * density_kg_m3 * speed_m_s * speed_m_s * drag_coefficient * reference_area_m2 / mass_kg
}

/// The components of the residual acceleration at the experiment, in units of g0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Residual {
    /// Centripetal l_m ω² / g0 (= G_m of eq 12).
    pub centripetal_g: f64,
    /// Tangential l_m |dω/dt| / g0.
    pub tangential_g: f64,
    /// Drag deceleration / g0.
    pub drag_g: f64,
    /// The total: its upper bound √(centripetal² + tangential²) + drag from [`residual`]
    /// (directions unknown), the vector sum's magnitude from [`residual_3d`].
    pub total_g: f64,
}

/// Residual acceleration at `distance_m` from the CG for pitch rate `omega_rad_s`, angular
/// acceleration `omega_dot_rad_s2` and drag deceleration `drag_m_s2`.
pub fn residual(
    distance_m: f64,
    omega_rad_s: f64,
    omega_dot_rad_s2: f64,
    drag_m_s2: f64,
) -> Residual {
    let centripetal_g = g_m(distance_m, omega_rad_s);
    let tangential_g = distance_m * omega_dot_rad_s2.abs() / G0_M_S2;
    let drag_g = drag_m_s2.abs() / G0_M_S2;
    Residual {
        centripetal_g,
        tangential_g,
        drag_g,
        total_g: centripetal_g.hypot(tangential_g) + drag_g,
    }
}

/// The residual acceleration in three dimensions at the point `position_m` of the body (body
/// axes, from the CG, m) of a body turning at `omega_rad_s` with angular acceleration
/// `omega_dot_rad_s2` (body axes) under the non-gravitational specific force `drag_m_s2`
/// (body axes, m/s²): the specific force there, relative to free fall,
/// a = a_d + ω̇ × r + ω × (ω × r), in units of g0. `total_g` is |a|/g0 (the directions are
/// known, so the sum is the vector's, not [`residual`]'s upper bound); `centripetal_g` is
/// |ω × (ω × r)|/g0 = |ω|² ρ/g0, ρ the distance of r from the rotation axis (eq 12 for the
/// pitch rate alone and r on the axis), `tangential_g` |ω̇ × r|/g0 and `drag_g` |a_d|/g0.
pub fn residual_3d(
    position_m: [f64; 3],
    omega_rad_s: [f64; 3],
    omega_dot_rad_s2: [f64; 3],
    drag_m_s2: [f64; 3],
) -> Residual {
    let norm = |a: [f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let centripetal = cross(omega_rad_s, cross(omega_rad_s, position_m));
    let tangential = cross(omega_dot_rad_s2, position_m);
    let total: [f64; 3] = std::array::from_fn(|i| drag_m_s2[i] + tangential[i] + centripetal[i]);
    Residual {
        centripetal_g: norm(centripetal) / G0_M_S2,
        tangential_g: norm(tangential) / G0_M_S2,
        drag_g: norm(drag_m_s2) / G0_M_S2,
        total_g: norm(total) / G0_M_S2,
    }
}

/// a × b.
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Total time during which the sampled signal `g` (at times `t`, increasing) is below
/// `threshold`, with the signal taken as linear between samples (so a crossing between two
/// samples is placed by linear interpolation; a history that carries the crossing instants as
/// samples, as the coast's does, is exact). Returns 0 for fewer than two samples; extra samples
/// in the longer slice are ignored.
pub fn time_below(t: &[f64], g: &[f64], threshold: f64) -> f64 {
    time_where(t, g, |v| v - threshold, true)
}

/// Total time during which the sampled signal `v` (at times `t`) is above `threshold`, linear
/// between samples as in [`time_below`].
pub fn time_above(t: &[f64], v: &[f64], threshold: f64) -> f64 {
    time_where(t, v, |x| x - threshold, false)
}

/// Time during which f(v) < 0 (`below`) or f(v) > 0 (not `below`), linear between samples.
fn time_where(t: &[f64], v: &[f64], f: impl Fn(f64) -> f64, below: bool) -> f64 {
    let n = t.len().min(v.len());
    let sign = if below { -1.0 } else { 1.0 };
    let mut total = 0.0;
    for i in 1..n {
        let (t0, t1) = (t[i - 1], t[i]);
        let dt = t1 - t0;
        if dt <= 0.0 {
            continue;
        }
        // s > 0 where the condition holds.
        let s0 = sign * f(v[i - 1]);
        let s1 = sign * f(v[i]);
        if s0 > 0.0 && s1 > 0.0 {
            total += dt;
        } else if s0 > 0.0 || s1 > 0.0 {
            // One crossing inside: the fraction of the interval on the positive side.
            let frac = if s0 > 0.0 {
                s0 / (s0 - s1)
            } else {
                s1 / (s1 - s0)
            };
            total += dt * frac.clamp(0.0, 1.0);
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/references.md §7 test values: ω = 0.0153 rad/s, l_m = 0.4 m → 9.5e-6; ω = 0.114 → 5.3e-4.
    #[test]
    fn g_m_matches_the_reference_test_values() {
        let restrained = g_m(0.4, 0.0153);
        assert!((restrained - 9.5e-6).abs() < 0.05e-6, "{restrained}");
        let free = g_m(0.4, 0.114);
        assert!((free - 5.3e-4).abs() < 0.05e-4, "{free}");
        // Exact value of eq 12 with g0 = 9.80665.
        assert!((restrained - 0.4 * 0.0153_f64.powi(2) / 9.80665).abs() < 1e-18);
    }

    /// docs/references.md §7 drag budget: V = 2.2 km/s, C_D = 2, S = 0.785 m², m = 290 kg gives
    /// 1.3e-4 g at 110 km (ρ = 9.708e-8 kg/m³, the US76 table value).
    #[test]
    fn drag_deceleration_matches_the_reference_budget() {
        let a = drag_acceleration_m_s2(9.708e-8, 2200.0, 2.0, 0.785, 290.0);
        let g = a / G0_M_S2;
        assert!((g - 1.3e-4).abs() < 0.05e-4, "{g}");
    }

    #[test]
    fn residual_adds_rotation_terms_orthogonally_and_drag_on_top() {
        let r = residual(0.5, 0.1, -0.02, 9.80665e-5);
        let c = 0.5 * 0.01 / G0_M_S2;
        let t = 0.5 * 0.02 / G0_M_S2;
        assert!((r.centripetal_g - c).abs() < 1e-18);
        assert!((r.tangential_g - t).abs() < 1e-18);
        assert!((r.drag_g - 1e-5).abs() < 1e-18);
        assert!((r.total_g - ((c * c + t * t).sqrt() + 1e-5)).abs() < 1e-17);
    }

    /// A pure spin ω about body z and a point at (x, y, z): the centripetal acceleration is
    /// ω² ρ toward the axis, ρ = √(x² + y²), whatever z; with the drag along −x the total is
    /// the vector sum.
    #[test]
    fn residual_3d_is_the_centripetal_omega_squared_rho_of_a_pure_spin() {
        let (w, p) = (0.3, [0.2, -0.15, 0.7]);
        let r = residual_3d(p, [0.0, 0.0, w], [0.0; 3], [0.0; 3]);
        let rho = 0.2f64.hypot(0.15);
        assert!((r.centripetal_g - w * w * rho / G0_M_S2).abs() < 1e-16);
        assert!((r.total_g - r.centripetal_g).abs() < 1e-16);
        assert!(r.tangential_g.abs() < 1e-300 && r.drag_g.abs() < 1e-300);
        // drag −d x̂ adds to the centripetal −ω² (x, y, 0)
        let d = 1e-3;
        let r = residual_3d(p, [0.0, 0.0, w], [0.0; 3], [-d, 0.0, 0.0]);
        let (cx, cy) = (-w * w * p[0], -w * w * p[1]);
        let expected = (cx - d).hypot(cy) / G0_M_S2;
        assert!((r.total_g - expected).abs() < 1e-16);
        // the planar limit: pitch rate q about y, r on the axis: eq 12, and the tangential
        // term of an angular acceleration along y
        let r = residual_3d(
            [0.4, 0.0, 0.0],
            [0.0, 0.0153, 0.0],
            [0.0, 0.02, 0.0],
            [0.0; 3],
        );
        let planar = residual(0.4, 0.0153, 0.02, 0.0);
        assert!((r.centripetal_g - g_m(0.4, 0.0153)).abs() < 1e-20);
        assert!((r.tangential_g - planar.tangential_g).abs() < 1e-20);
        assert!((r.total_g - planar.total_g).abs() < 1e-18);
    }

    #[test]
    fn time_below_interpolates_crossings_linearly() {
        // v = |t - 5| sampled at integers: below 2 for t in (3, 7): 4 s.
        let t: Vec<f64> = (0..=10).map(f64::from).collect();
        let v: Vec<f64> = t.iter().map(|x| (x - 5.0).abs()).collect();
        assert!((time_below(&t, &v, 2.0) - 4.0).abs() < 1e-12);
        // Crossing inside an interval: below 2.5 for t in (2.5, 7.5): 5 s.
        assert!((time_below(&t, &v, 2.5) - 5.0).abs() < 1e-12);
        assert!((time_above(&t, &v, 2.5) - 5.0).abs() < 1e-12);
        assert!(time_below(&t[..1], &v[..1], 2.0).abs() < 1e-300);
    }
}
