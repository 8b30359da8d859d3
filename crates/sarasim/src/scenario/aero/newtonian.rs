//! `[aero.newtonian]`: modified Newtonian flow over an axisymmetric profile (the given
//! points or a sphere-cone), tabulated in (α, M) for the run.

use serde::Deserialize;

use super::AeroContext;
use crate::aero::newtonian::{
    CpMax, Newtonian, NewtonianTable, Profile, SphereCone, uniform_alpha_deg,
};
use crate::aero::{Interpolation, MachPolicy};
use crate::scenario::At;

/// Stagnation pressure coefficient of the Newtonian model, as written in the file.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum CpMaxName {
    /// Cp_max(M) behind a normal shock (Rayleigh pitot), modified Newtonian.
    #[default]
    Modified,
    /// Cp_max = 2, classical Newtonian.
    Classical,
}

/// Largest panel count accepted for `nose_panels` and `meridian_panels`.
pub const MAX_PANELS: usize = 4096;
/// Largest number of Mach numbers accepted for a Newtonian tabulation.
pub const MAX_MACH_POINTS: usize = 1000;

/// `[aero.newtonian]`: modified Newtonian flow over an axisymmetric profile. Every key is
/// optional (the geometry is checked after reading).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct NewtonianConfig {
    /// Profile points `[[x_m, r_m], ...]` from the nose (x along the axis towards the base,
    /// r the radius); closed by flat disks at the ends that are off the axis. Exclusive with
    /// the sphere-cone keys.
    pub profile_m: Option<Vec<[f64; 2]>>,
    /// Sphere-cone: nose radius, m.
    pub nose_radius_m: Option<f64>,
    /// Sphere-cone: cone half-angle, deg (unused when the nose sphere already reaches the base
    /// radius: then the forebody is a spherical cap).
    pub cone_half_angle_deg: Option<f64>,
    /// Sphere-cone: base (maximum) radius, m.
    pub base_radius_m: Option<f64>,
    /// Sphere-cone: overall length from the nose to the flat base, m; a cylinder of the base
    /// radius fills the length beyond the forebody. Default: the forebody's own length.
    pub length_m: Option<f64>,
    /// `"modified"` (Cp_max from the Rayleigh pitot formula) or `"classical"` (Cp_max = 2).
    pub cp_max: CpMaxName,
    /// Ratio of specific heats for Cp_max(M) (default 1.4).
    pub gamma: f64,
    /// Panels along the spherical nose arc (default 32).
    pub nose_panels: usize,
    /// Panels in the meridian angle over half the body (default 36, i.e. 5°).
    pub meridian_panels: usize,
    /// Step of the tabulated α grid from 0 to 180°, deg (default 5; must divide 180).
    pub alpha_step_deg: f64,
    /// Mach numbers of the tabulation, strictly increasing (default 12 values, 0.5 to 25).
    pub mach: Vec<f64>,
    /// What a Mach number outside the tabulated range does (default `"clamp"`).
    pub mach_policy: MachPolicy,
    /// Interpolation of the tabulation in α: `"cubic_spline"` (default: C², and O(h⁴) on the
    /// smooth Newtonian coefficients), `"monotone_cubic"` (C¹) or `"linear"`.
    pub interpolation: Interpolation,
}

impl Default for NewtonianConfig {
    fn default() -> Self {
        Self {
            profile_m: None,
            nose_radius_m: None,
            cone_half_angle_deg: None,
            base_radius_m: None,
            length_m: None,
            cp_max: CpMaxName::default(),
            gamma: 1.4,
            nose_panels: 32,
            meridian_panels: 36,
            alpha_step_deg: 5.0,
            mach: vec![
                0.5, 0.8, 1.2, 1.5, 2.0, 3.0, 4.0, 5.0, 7.0, 10.0, 15.0, 25.0,
            ],
            mach_policy: MachPolicy::default(),
            interpolation: Interpolation::CubicSpline,
        }
    }
}

/// The Newtonian model's body profile: the given points, or the sphere-cone of the geometry
/// keys (exactly one of the two).
fn newtonian_profile(cfg: &NewtonianConfig, c: &mut At<'_>) -> Option<Profile> {
    let sphere_cone_keys = [
        cfg.nose_radius_m,
        cfg.cone_half_angle_deg,
        cfg.base_radius_m,
        cfg.length_m,
    ];
    match (&cfg.profile_m, sphere_cone_keys.iter().any(Option::is_some)) {
        (Some(_), true) => {
            c.push(
                "profile_m",
                "give either profile_m or the sphere-cone keys (nose_radius_m, \
                 cone_half_angle_deg, base_radius_m, length_m), not both",
            );
            None
        }
        (None, false) => {
            c.push(
                "",
                "needs a geometry: profile_m = [[x_m, r_m], ...] or nose_radius_m, \
                 cone_half_angle_deg, base_radius_m (and optionally length_m)",
            );
            None
        }
        (Some(points), false) => {
            let pts: Vec<(f64, f64)> = points.iter().map(|[x, r]| (*x, *r)).collect();
            Profile::from_points(&pts)
                .map_err(|e| c.push("profile_m", e))
                .ok()
        }
        (None, true) => {
            let given = |c: &mut At<'_>, key: &str, v: Option<f64>| {
                if v.is_none() {
                    c.push(key, "missing (sphere-cone geometry)");
                }
                v
            };
            let rn = given(c, "nose_radius_m", cfg.nose_radius_m)
                .filter(|v| c.positive("nose_radius_m", *v));
            let rb = given(c, "base_radius_m", cfg.base_radius_m)
                .filter(|v| c.positive("base_radius_m", *v));
            let delta = given(c, "cone_half_angle_deg", cfg.cone_half_angle_deg)
                .filter(|d| c.in_range("cone_half_angle_deg", *d, 0.0, 90.0));
            let length_ok = c.positive("length_m", cfg.length_m);
            let (Some(rn), Some(rb), Some(d), true) = (rn, rb, delta, length_ok) else {
                return None;
            };
            if !(1..=MAX_PANELS).contains(&cfg.nose_panels) {
                return None; // reported by newtonian_params
            }
            let g = SphereCone {
                nose_radius_m: rn,
                cone_half_angle_rad: d.to_radians(),
                base_radius_m: rb,
                length_m: cfg.length_m,
            };
            Profile::sphere_cone(&g, cfg.nose_panels)
                .map_err(|e| c.push("", e))
                .ok()
        }
    }
}

pub(super) fn newtonian_params(
    cfg: &NewtonianConfig,
    c: &mut At<'_>,
    ctx: &AeroContext,
) -> Option<NewtonianTable> {
    let mut ok = true;
    let profile = newtonian_profile(cfg, c);
    let cp_max = match cfg.cp_max {
        CpMaxName::Classical => CpMax::Classical,
        CpMaxName::Modified => {
            ok &= c.in_range("gamma", cfg.gamma, 1.0 + 1e-6, 5.0 / 3.0);
            CpMax::Modified { gamma: cfg.gamma }
        }
    };
    // Upper bounds keep a typo from allocating or computing for minutes.
    for (key, n) in [
        ("nose_panels", cfg.nose_panels),
        ("meridian_panels", cfg.meridian_panels),
    ] {
        if !(1..=MAX_PANELS).contains(&n) {
            c.push(key, format!("must be in [1, {MAX_PANELS}] (got {n})"));
            ok = false;
        }
    }
    let step = cfg.alpha_step_deg;
    let alpha = if c.in_range("alpha_step_deg", step, 0.1, 180.0) {
        let a = uniform_alpha_deg(step);
        if a.is_none() {
            c.push("alpha_step_deg", format!("must divide 180 (got {step})"));
        }
        a
    } else {
        None
    };
    ok &= alpha.is_some();
    let mach = &cfg.mach;
    if mach.len() > MAX_MACH_POINTS {
        let msg = format!(
            "at most {MAX_MACH_POINTS} Mach numbers (got {})",
            mach.len()
        );
        c.push("mach", msg);
        ok = false;
    }
    if mach.is_empty() {
        c.push("mach", "needs at least one Mach number");
        ok = false;
    }
    for (i, m) in mach.iter().enumerate() {
        ok &= c.non_negative(&format!("mach[{i}]"), *m);
        if i > 0 && *m <= mach[i - 1] {
            let msg = format!("must increase strictly (got {m} after {})", mach[i - 1]);
            c.push(&format!("mach[{i}]"), msg);
            ok = false;
        }
    }
    let cg = match ctx.cg_from_nose_m {
        Some(cg) => {
            // A non-finite CG is reported by `[platform]`.
            ok &= cg.is_finite();
            cg
        }
        None => {
            c.push(
                "",
                "needs the platform's CG (cg_from_nose_m): the loader must call \
                 AeroConfig::to_params_with with the platform's AeroContext",
            );
            ok = false;
            0.0
        }
    };
    let profile = profile?;
    if !ok {
        return None;
    }
    let model = Newtonian {
        profile,
        cp_max,
        reference_area_m2: ctx.reference_area_m2,
        reference_length_m: ctx.reference_length_m,
        cg_from_nose_m: cg,
        meridian_panels: cfg.meridian_panels,
    };
    let alpha = alpha?;
    NewtonianTable::new(model, &alpha, mach, cfg.mach_policy)
        .map(|mut n| {
            n.table = n.table.with_interpolation(cfg.interpolation);
            n
        })
        .map_err(|e| c.push("", format!("tabulation failed: {e}")))
        .ok()
}
