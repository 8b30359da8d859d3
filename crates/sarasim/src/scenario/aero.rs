//! `[aero]`: the platform's aerodynamics in the scenario file.
//!
//! ```toml
//! [aero]
//! model = "linear"               # "linear" | "table" | "newtonian"
//! activation_altitude_km = 100
//!
//! [aero.linear]                  # the paper's eq 17
//! normal_slope_per_rad = 1.25
//! cp_behind_cg_m = 0.363
//! axial_vs_mach = [[0.0, 0.55], [0.6, 0.55], [1.2, 0.95], [5.0, 0.62]]
//!
//! [aero.table]
//! file = "sara_aero.csv"         # alpha_deg,mach,c_a,c_n,c_m; relative to the scenario file
//! mach_policy = "clamp"          # or "error"
//!
//! [aero.newtonian]               # modified Newtonian over a sphere-cone (or profile_m)
//! nose_radius_m = 0.25
//! cone_half_angle_deg = 10
//! base_radius_m = 0.5
//!
//! [aero.damping]
//! value = -0.1                   # C_mq + C_mα̇, negative = damped
//! convention = "paper"           # Ω = ω l/V; "nasa" for ω l/(2V) (halved on input)
//! ```
//!
//! Only the sub-table of the selected `model` is read; the others may stay in the file (so
//! `--set aero.model=newtonian` switches models). The library never reads files: the table
//! model's `file` (and a damping `table`) are handed to a `read_file` callback that the
//! scenario loader supplies ([`AeroConfig::to_params_with`]), resolving the path relative to the
//! scenario file. The reference area, length and CG come from `[platform]` through
//! [`AeroContext`], so coefficients and the moment equation use the same reference values.

use serde::Deserialize;

use super::Checks;
use crate::aero::newtonian::{
    CpMax, Newtonian, NewtonianTable, Profile, SphereCone, uniform_alpha_deg,
};
use crate::aero::{
    Aerodynamics, DampingTable, Linear, MachPolicy, PitchDamping, RateConvention, StaticModel,
    Table,
};
use crate::vehicle::Platform;

/// Which static model `[aero]` selects.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum AeroModelName {
    /// The paper's linear law (eq 17), `[aero.linear]`.
    #[default]
    Linear,
    /// A CSV table in (α, M), `[aero.table]`.
    Table,
    /// Modified Newtonian flow, `[aero.newtonian]`.
    Newtonian,
}

/// Out-of-range policy in Mach, as written in the file.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum MachPolicyName {
    /// Clamp to the nearest edge of the table.
    #[default]
    Clamp,
    /// Stop the phase with an error.
    Error,
}

impl From<MachPolicyName> for MachPolicy {
    fn from(p: MachPolicyName) -> Self {
        match p {
            MachPolicyName::Clamp => MachPolicy::Clamp,
            MachPolicyName::Error => MachPolicy::Error,
        }
    }
}

/// Rate convention of a pitch-damping value, as written in the file.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum ConventionName {
    /// Ω = ω l / V (the paper's eq 19).
    #[default]
    Paper,
    /// q̂ = ω l / (2V) (NASA databases); halved on input.
    Nasa,
}

impl From<ConventionName> for RateConvention {
    fn from(c: ConventionName) -> Self {
        match c {
            ConventionName::Paper => RateConvention::Paper,
            ConventionName::Nasa => RateConvention::Nasa,
        }
    }
}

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

fn default_activation_altitude_km() -> f64 {
    100.0
}
fn default_normal_slope() -> f64 {
    1.25
}
fn default_cp_behind_cg() -> f64 {
    0.363
}
/// Default C_A0(M): the values of `scenarios/sara.toml` (see its comments and docs/models.md).
fn default_axial_vs_mach() -> Vec<[f64; 2]> {
    vec![
        [0.0, 0.55],
        [0.6, 0.55],
        [1.0, 0.85],
        [1.2, 0.95],
        [2.0, 0.75],
        [5.0, 0.62],
        [10.0, 0.6],
    ]
}
fn default_gamma() -> f64 {
    1.4
}
fn default_nose_panels() -> usize {
    32
}
fn default_meridian_panels() -> usize {
    36
}
fn default_alpha_step_deg() -> f64 {
    5.0
}
fn default_newtonian_mach() -> Vec<f64> {
    vec![
        0.5, 0.8, 1.2, 1.5, 2.0, 3.0, 4.0, 5.0, 7.0, 10.0, 15.0, 25.0,
    ]
}

/// `[aero.linear]`: the paper's eq 17.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LinearConfig {
    /// C_Nα = dC_y/dα, 1/rad (default 1.25, the paper's).
    #[serde(default = "default_normal_slope")]
    pub normal_slope_per_rad: f64,
    /// x_cp − x_cg, m (default 0.363, the paper's; positive = statically stable).
    #[serde(default = "default_cp_behind_cg")]
    pub cp_behind_cg_m: f64,
    /// C_A0 versus Mach as `[[mach, c_a0], ...]`, Mach strictly increasing; linear
    /// interpolation, clamped at the ends.
    #[serde(default = "default_axial_vs_mach")]
    pub axial_vs_mach: Vec<[f64; 2]>,
}

impl Default for LinearConfig {
    fn default() -> Self {
        Self {
            normal_slope_per_rad: default_normal_slope(),
            cp_behind_cg_m: default_cp_behind_cg(),
            axial_vs_mach: default_axial_vs_mach(),
        }
    }
}

/// `[aero.table]`: C_A, C_N, C_m from a CSV file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TableConfig {
    /// Path of the CSV file (`alpha_deg,mach,c_a,c_n,c_m`), relative to the scenario file.
    pub file: String,
    /// What a Mach number outside the table does (default `"clamp"`).
    #[serde(default)]
    pub mach_policy: MachPolicyName,
}

/// `[aero.newtonian]`: modified Newtonian flow over an axisymmetric profile.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NewtonianConfig {
    /// Profile points `[[x_m, r_m], ...]` from the nose (x along the axis towards the base,
    /// r the radius); closed by flat disks at the ends that are off the axis. Exclusive with
    /// the sphere-cone keys.
    #[serde(default)]
    pub profile_m: Option<Vec<[f64; 2]>>,
    /// Sphere-cone: nose radius, m.
    #[serde(default)]
    pub nose_radius_m: Option<f64>,
    /// Sphere-cone: cone half-angle, deg (unused when the nose sphere already reaches the base
    /// radius: then the forebody is a spherical cap).
    #[serde(default)]
    pub cone_half_angle_deg: Option<f64>,
    /// Sphere-cone: base (maximum) radius, m.
    #[serde(default)]
    pub base_radius_m: Option<f64>,
    /// Sphere-cone: overall length from the nose to the flat base, m; a cylinder of the base
    /// radius fills the length beyond the forebody. Default: the forebody's own length.
    #[serde(default)]
    pub length_m: Option<f64>,
    /// `"modified"` (Cp_max from the Rayleigh pitot formula) or `"classical"` (Cp_max = 2).
    #[serde(default)]
    pub cp_max: CpMaxName,
    /// Ratio of specific heats for Cp_max(M) (default 1.4).
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// Panels along the spherical nose arc (default 32).
    #[serde(default = "default_nose_panels")]
    pub nose_panels: usize,
    /// Panels in the meridian angle over half the body (default 36, i.e. 5°).
    #[serde(default = "default_meridian_panels")]
    pub meridian_panels: usize,
    /// Step of the tabulated α grid from 0 to 180°, deg (default 5; must divide 180).
    #[serde(default = "default_alpha_step_deg")]
    pub alpha_step_deg: f64,
    /// Mach numbers of the tabulation, strictly increasing (default 12 values, 0.5 to 25).
    #[serde(default = "default_newtonian_mach")]
    pub mach: Vec<f64>,
    /// What a Mach number outside the tabulated range does (default `"clamp"`).
    #[serde(default)]
    pub mach_policy: MachPolicyName,
}

/// `[aero.damping]`: C_mq + C_mα̇, a constant or a CSV table.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DampingConfig {
    /// Constant C_mq + C_mα̇ (negative = damped). Exclusive with `table`.
    #[serde(default)]
    pub value: Option<f64>,
    /// CSV file (`alpha_deg,mach,c_mq`), relative to the scenario file. Exclusive with `value`.
    #[serde(default)]
    pub table: Option<String>,
    /// Rate convention of the value(s): `"paper"` (Ω = ω l/V, default) or `"nasa"`
    /// (ω l/(2V), halved on input).
    #[serde(default)]
    pub convention: ConventionName,
    /// Mach policy of a damping table (default `"clamp"`).
    #[serde(default)]
    pub mach_policy: MachPolicyName,
}

/// The `[aero]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AeroConfig {
    /// The static model (default `"linear"`).
    #[serde(default)]
    pub model: AeroModelName,
    /// Aerodynamics acts below this altitude, km (default 100).
    #[serde(default = "default_activation_altitude_km")]
    pub activation_altitude_km: f64,
    /// Parameters of the linear model (defaults: the paper's values).
    #[serde(default)]
    pub linear: Option<LinearConfig>,
    /// Parameters of the table model.
    #[serde(default)]
    pub table: Option<TableConfig>,
    /// Parameters of the Newtonian model.
    #[serde(default)]
    pub newtonian: Option<NewtonianConfig>,
    /// Pitch damping (default none).
    #[serde(default)]
    pub damping: Option<DampingConfig>,
}

impl Default for AeroConfig {
    fn default() -> Self {
        Self {
            model: AeroModelName::default(),
            activation_altitude_km: default_activation_altitude_km(),
            linear: None,
            table: None,
            newtonian: None,
            damping: None,
        }
    }
}

/// What the aero section needs from the rest of the scenario: the platform's reference
/// geometry (the moment equation uses the same S and l) and its CG.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AeroContext {
    /// Reference area S, m².
    pub reference_area_m2: f64,
    /// Reference length l, m.
    pub reference_length_m: f64,
    /// CG distance from the nose, m; the Newtonian model needs it.
    pub cg_from_nose_m: Option<f64>,
}

impl AeroContext {
    /// The platform's reference area, length and CG.
    pub fn from_platform(p: &Platform) -> Self {
        Self {
            reference_area_m2: p.reference_area_m2,
            reference_length_m: p.reference_length_m,
            cg_from_nose_m: Some(p.cg_from_nose_m),
        }
    }

    /// The paper's reference values (S = π 0.5² m², l = 1.75 m) and no CG (the paper gives
    /// none), for [`AeroConfig::to_params`].
    pub fn paper() -> Self {
        Self {
            reference_area_m2: std::f64::consts::PI * 0.25,
            reference_length_m: 1.75,
            cg_from_nose_m: None,
        }
    }
}

/// A `read_file` callback that refuses: for callers that cannot read files.
pub fn no_file_access(path: &str) -> Result<String, String> {
    Err(format!(
        "cannot read '{path}': file access needs the scenario loader (AeroConfig::to_params_with)"
    ))
}

impl AeroConfig {
    /// Checks and converts with the paper's reference geometry ([`AeroContext::paper`]) and no
    /// file access: enough for the linear model. Scenario loaders call
    /// [`AeroConfig::to_params_with`].
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> Aerodynamics {
        self.to_params_with(path, checks, &AeroContext::paper(), &no_file_access)
    }

    /// Checks the table and converts it to SI parameters; `path` is its key path (`aero`).
    ///
    /// `ctx` carries the platform's reference geometry and CG; `read_file(p)` returns the text
    /// of the file named `p` in the scenario (the loader resolves `p` relative to the scenario
    /// file) or a message saying why it cannot. Every rejected value, unreadable file or bad
    /// table is recorded in `checks` under its key path; the returned value is then a
    /// placeholder.
    pub fn to_params_with(
        &self,
        path: &str,
        checks: &mut Checks,
        ctx: &AeroContext,
        read_file: &dyn Fn(&str) -> Result<String, String>,
    ) -> Aerodynamics {
        let mut out = Aerodynamics::default();
        if checks.non_negative(
            &format!("{path}.activation_altitude_km"),
            self.activation_altitude_km,
        ) {
            out.activation_altitude_m = self.activation_altitude_km * 1e3;
        }
        // Bad reference geometry is reported by `[platform]`; do not report it twice.
        let usable = |v: f64| v.is_finite() && v > 0.0;
        if !(usable(ctx.reference_area_m2) && usable(ctx.reference_length_m)) {
            return out;
        }
        match self.model {
            AeroModelName::Linear => {
                let cfg = self.linear.clone().unwrap_or_default();
                if let Some(m) = linear_params(&cfg, &format!("{path}.linear"), checks, ctx) {
                    out.model = StaticModel::Linear(m);
                }
            }
            AeroModelName::Table => match &self.table {
                None => checks.push(
                    format!("{path}.table"),
                    "missing: model = \"table\" needs an [aero.table] section with `file`",
                ),
                Some(cfg) => {
                    let p = format!("{path}.table.file");
                    if let Some(text) = read(&p, &cfg.file, checks, read_file) {
                        match Table::from_csv_str(&text) {
                            Ok(t) => {
                                check_axial_force(&t, &p, &cfg.file, checks);
                                out.model =
                                    StaticModel::Table(t.with_mach_policy(cfg.mach_policy.into()))
                            }
                            Err(e) => checks.push(p, format!("{}: {e}", cfg.file)),
                        }
                    }
                }
            },
            AeroModelName::Newtonian => match &self.newtonian {
                None => checks.push(
                    format!("{path}.newtonian"),
                    "missing: model = \"newtonian\" needs an [aero.newtonian] section",
                ),
                Some(cfg) => {
                    if let Some(n) =
                        newtonian_params(cfg, &format!("{path}.newtonian"), checks, ctx)
                    {
                        out.model = StaticModel::Newtonian(n);
                    }
                }
            },
        }
        if let Some(d) = &self.damping {
            out.damping = damping_params(d, &format!("{path}.damping"), checks, read_file);
        }
        out
    }
}

/// A table's C_A where the flow meets the front of the capsule: at α = 0 the axial force of a
/// passive body is a drag (C_A < 0 there is an error); below 90° a negative C_A is a warning.
/// Beyond 90° the flow meets the base and a negative C_A (towards the nose) is expected.
fn check_axial_force(t: &Table, key: &str, file: &str, checks: &mut Checks) {
    let alpha = t.grid().alpha_deg();
    for (j, mach) in t.grid().mach().iter().enumerate() {
        for (i, a) in alpha.iter().enumerate() {
            let c_a = t.node(i, j).axial;
            if c_a >= 0.0 || *a >= 90.0 {
                continue;
            }
            let at = format!("{file}: c_a = {c_a} at alpha_deg = {a}, mach = {mach}");
            if a.abs() < 1e-9 {
                checks.push(
                    key,
                    format!(
                        "{at} cannot be a passive capsule's: at zero incidence the axial force \
                         is a drag, c_a > 0"
                    ),
                );
            } else {
                checks.warn(
                    key,
                    format!(
                        "{at} is unusual: with the flow on the front of the capsule its axial \
                         force is a drag, c_a > 0"
                    ),
                );
            }
        }
    }
}

fn read(
    key: &str,
    file: &str,
    checks: &mut Checks,
    read_file: &dyn Fn(&str) -> Result<String, String>,
) -> Option<String> {
    match read_file(file) {
        Ok(t) => Some(t),
        Err(e) => {
            checks.push(key, e);
            None
        }
    }
}

fn linear_params(
    cfg: &LinearConfig,
    path: &str,
    checks: &mut Checks,
    ctx: &AeroContext,
) -> Option<Linear> {
    let mut ok = checks.finite(
        &format!("{path}.normal_slope_per_rad"),
        cfg.normal_slope_per_rad,
    );
    ok &= checks.finite(&format!("{path}.cp_behind_cg_m"), cfg.cp_behind_cg_m);
    if cfg.axial_vs_mach.is_empty() {
        checks.push(
            format!("{path}.axial_vs_mach"),
            "needs at least one [mach, c_a0] pair",
        );
        ok = false;
    }
    for (i, [m, c]) in cfg.axial_vs_mach.iter().enumerate() {
        let p = format!("{path}.axial_vs_mach[{i}]");
        ok &= checks.non_negative(&format!("{p}[0]"), *m);
        if checks.finite(&format!("{p}[1]"), *c) && *c < 0.0 {
            checks.push(
                format!("{p}[1]"),
                format!(
                    "C_A0 = {c} cannot be a passive capsule's: at zero incidence the axial force \
                     is a drag, C_A0 > 0"
                ),
            );
            ok = false;
        }
        ok &= c.is_finite();
        if i > 0 && *m <= cfg.axial_vs_mach[i - 1][0] {
            checks.push(
                format!("{p}[0]"),
                format!(
                    "Mach must increase strictly (got {m} after {})",
                    cfg.axial_vs_mach[i - 1][0]
                ),
            );
            ok = false;
        }
    }
    ok.then(|| Linear {
        normal_slope_per_rad: cfg.normal_slope_per_rad,
        cp_behind_cg_m: cfg.cp_behind_cg_m,
        reference_length_m: ctx.reference_length_m,
        axial_vs_mach: cfg.axial_vs_mach.iter().map(|[m, c]| (*m, *c)).collect(),
    })
}

fn newtonian_params(
    cfg: &NewtonianConfig,
    path: &str,
    checks: &mut Checks,
    ctx: &AeroContext,
) -> Option<NewtonianTable> {
    let mut ok = true;
    let sphere_cone_keys = [
        cfg.nose_radius_m.is_some(),
        cfg.cone_half_angle_deg.is_some(),
        cfg.base_radius_m.is_some(),
        cfg.length_m.is_some(),
    ];
    let profile = match (&cfg.profile_m, sphere_cone_keys.iter().any(|k| *k)) {
        (Some(_), true) => {
            checks.push(
                format!("{path}.profile_m"),
                "give either profile_m or the sphere-cone keys (nose_radius_m, \
                 cone_half_angle_deg, base_radius_m, length_m), not both",
            );
            None
        }
        (None, false) => {
            checks.push(
                path,
                "needs a geometry: profile_m = [[x_m, r_m], ...] or nose_radius_m, \
                 cone_half_angle_deg, base_radius_m (and optionally length_m)",
            );
            None
        }
        (Some(points), false) => {
            let pts: Vec<(f64, f64)> = points.iter().map(|[x, r]| (*x, *r)).collect();
            match Profile::from_points(&pts) {
                Ok(p) => Some(p),
                Err(e) => {
                    checks.push(format!("{path}.profile_m"), e);
                    None
                }
            }
        }
        (None, true) => {
            let mut get = |key: &str, v: Option<f64>| -> Option<f64> {
                match v {
                    None => {
                        checks.push(format!("{path}.{key}"), "missing (sphere-cone geometry)");
                        None
                    }
                    Some(v) => checks.positive(&format!("{path}.{key}"), v).then_some(v),
                }
            };
            let rn = get("nose_radius_m", cfg.nose_radius_m);
            let rb = get("base_radius_m", cfg.base_radius_m);
            let delta = match cfg.cone_half_angle_deg {
                None => {
                    checks.push(
                        format!("{path}.cone_half_angle_deg"),
                        "missing (sphere-cone geometry)",
                    );
                    None
                }
                Some(d) => checks
                    .in_range(&format!("{path}.cone_half_angle_deg"), d, 0.0, 90.0)
                    .then_some(d),
            };
            let length_ok = cfg
                .length_m
                .is_none_or(|l| checks.positive(&format!("{path}.length_m"), l));
            match (rn, rb, delta, length_ok) {
                (Some(rn), Some(rb), Some(d), true) => {
                    if !(1..=MAX_PANELS).contains(&cfg.nose_panels) {
                        None // reported below
                    } else {
                        let g = SphereCone {
                            nose_radius_m: rn,
                            cone_half_angle_rad: d.to_radians(),
                            base_radius_m: rb,
                            length_m: cfg.length_m,
                        };
                        match Profile::sphere_cone(&g, cfg.nose_panels) {
                            Ok(p) => Some(p),
                            Err(e) => {
                                checks.push(path, e);
                                None
                            }
                        }
                    }
                }
                _ => None,
            }
        }
    };
    let cp_max = match cfg.cp_max {
        CpMaxName::Classical => CpMax::Classical,
        CpMaxName::Modified => {
            ok &= checks.in_range(&format!("{path}.gamma"), cfg.gamma, 1.0 + 1e-6, 5.0 / 3.0);
            CpMax::Modified { gamma: cfg.gamma }
        }
    };
    // Upper bounds keep a typo from allocating or computing for minutes.
    for (key, n) in [
        ("nose_panels", cfg.nose_panels),
        ("meridian_panels", cfg.meridian_panels),
    ] {
        if !(1..=MAX_PANELS).contains(&n) {
            checks.push(
                format!("{path}.{key}"),
                format!("must be in [1, {MAX_PANELS}] (got {n})"),
            );
            ok = false;
        }
    }
    let step = cfg.alpha_step_deg;
    let alpha = if checks.in_range(&format!("{path}.alpha_step_deg"), step, 0.1, 180.0) {
        let a = uniform_alpha_deg(step);
        if a.is_none() {
            checks.push(
                format!("{path}.alpha_step_deg"),
                format!("must divide 180 (got {step})"),
            );
            ok = false;
        }
        a
    } else {
        ok = false;
        None
    };
    if cfg.mach.len() > MAX_MACH_POINTS {
        checks.push(
            format!("{path}.mach"),
            format!(
                "at most {MAX_MACH_POINTS} Mach numbers (got {})",
                cfg.mach.len()
            ),
        );
        ok = false;
    }
    if cfg.mach.is_empty() {
        checks.push(format!("{path}.mach"), "needs at least one Mach number");
        ok = false;
    }
    for (i, m) in cfg.mach.iter().enumerate() {
        ok &= checks.non_negative(&format!("{path}.mach[{i}]"), *m);
        if i > 0 && *m <= cfg.mach[i - 1] {
            checks.push(
                format!("{path}.mach[{i}]"),
                format!("must increase strictly (got {m} after {})", cfg.mach[i - 1]),
            );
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
            checks.push(
                path,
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
    match NewtonianTable::new(model, &alpha, &cfg.mach, cfg.mach_policy.into()) {
        Ok(t) => Some(t),
        Err(e) => {
            checks.push(path, format!("tabulation failed: {e}"));
            None
        }
    }
}

fn damping_params(
    d: &DampingConfig,
    path: &str,
    checks: &mut Checks,
    read_file: &dyn Fn(&str) -> Result<String, String>,
) -> PitchDamping {
    let conv: RateConvention = d.convention.into();
    match (d.value, &d.table) {
        (Some(_), Some(_)) => {
            checks.push(path, "give either `value` or `table`, not both");
            PitchDamping::None
        }
        (None, None) => {
            checks.push(path, "needs `value` (a constant) or `table` (a CSV file)");
            PitchDamping::None
        }
        (Some(v), None) => {
            if checks.finite(&format!("{path}.value"), v) {
                PitchDamping::constant(v, conv)
            } else {
                PitchDamping::None
            }
        }
        (None, Some(file)) => {
            let p = format!("{path}.table");
            match read(&p, file, checks, read_file) {
                None => PitchDamping::None,
                Some(text) => match DampingTable::from_csv_str(&text, conv) {
                    Ok(t) => PitchDamping::Table(t.with_mach_policy(d.mach_policy.into())),
                    Err(e) => {
                        checks.push(p, format!("{file}: {e}"));
                        PitchDamping::None
                    }
                },
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> AeroConfig {
        toml::from_str(text).unwrap()
    }

    fn files(name: &str) -> Result<String, String> {
        match name {
            "aero.csv" => Ok(
                "alpha_deg,mach,c_a,c_n,c_m\n0,1,0.5,0,0\n90,1,0.2,1.0,-0.3\n\
                              180,1,-0.4,0,0\n0,5,0.9,0,0\n90,5,0.3,1.5,-0.4\n180,5,-1,0,0\n"
                    .into(),
            ),
            "bad.csv" => Ok("alpha_deg,mach,c_a,c_n,c_m\n0,1,0.5,0,0\n180,1,oops,0,0\n".into()),
            "damp.csv" => Ok("alpha_deg,mach,c_mq\n0,1,-0.2\n180,1,-0.2\n".into()),
            _ => Err(format!("no such file '{name}'")),
        }
    }

    fn convert(cfg: &AeroConfig) -> Result<Aerodynamics, Vec<crate::scenario::Issue>> {
        let mut c = Checks::new();
        let ctx = AeroContext {
            cg_from_nose_m: Some(0.9),
            ..AeroContext::paper()
        };
        let a = cfg.to_params_with("aero", &mut c, &ctx, &files);
        c.finish(a)
    }

    #[test]
    fn linear_section_with_paper_values_converts_to_si() {
        let cfg = parse(
            "model = \"linear\"\nactivation_altitude_km = 95\n[linear]\n\
             normal_slope_per_rad = 1.25\ncp_behind_cg_m = 0.363\n\
             axial_vs_mach = [[0, 0.55], [2, 0.9]]\n[damping]\nvalue = -0.1\n",
        );
        let a = convert(&cfg).unwrap();
        assert!((a.activation_altitude_m - 95e3).abs() < 1e-9);
        let StaticModel::Linear(l) = &a.model else {
            panic!("not linear")
        };
        assert!((l.reference_length_m - 1.75).abs() < 1e-15);
        assert_eq!(l.axial_vs_mach, vec![(0.0, 0.55), (2.0, 0.9)]);
        assert_eq!(a.damping, PitchDamping::Constant(-0.1));
        // An empty [aero] is the linear model with the documented defaults.
        let d = convert(&parse("")).unwrap();
        assert!((d.activation_altitude_m - 100e3).abs() < 1e-9);
        let StaticModel::Linear(l) = &d.model else {
            panic!("not linear")
        };
        assert!((l.normal_slope_per_rad - 1.25).abs() < 1e-15);
        assert_eq!(d.damping, PitchDamping::None);
    }

    #[test]
    fn nasa_damping_is_halved_on_input() {
        let cfg = parse("[damping]\nvalue = -0.2\nconvention = \"nasa\"\n");
        assert_eq!(convert(&cfg).unwrap().damping, PitchDamping::Constant(-0.1));
        let cfg = parse("[damping]\ntable = \"damp.csv\"\nconvention = \"nasa\"\n");
        let a = convert(&cfg).unwrap();
        assert!((a.damping.value(0.3, 1.0) + 0.1).abs() < 1e-15);
    }

    #[test]
    fn table_model_reads_through_the_loader_callback() {
        let cfg =
            parse("model = \"table\"\n[table]\nfile = \"aero.csv\"\nmach_policy = \"error\"\n");
        let a = convert(&cfg).unwrap();
        assert!((a.coefficients(std::f64::consts::FRAC_PI_2, 1.0).normal - 1.0).abs() < 1e-12);
        assert!(a.check_mach(6.0).is_err());
        assert!(a.check_mach(3.0).is_ok());
    }

    #[test]
    fn bad_values_name_their_key_path() {
        let paths = |text: &str| -> Vec<String> {
            convert(&parse(text))
                .unwrap_err()
                .into_iter()
                .map(|i| i.path)
                .collect()
        };
        assert_eq!(
            paths("activation_altitude_km = -1"),
            ["aero.activation_altitude_km"]
        );
        assert_eq!(
            paths("[linear]\naxial_vs_mach = [[0, 0.5], [0, 0.6]]"),
            ["aero.linear.axial_vs_mach[1][0]"]
        );
        assert_eq!(paths("model = \"table\""), ["aero.table"]);
        assert_eq!(
            paths("model = \"table\"\n[table]\nfile = \"nope.csv\""),
            ["aero.table.file"]
        );
        let e = convert(&parse("model = \"table\"\n[table]\nfile = \"bad.csv\"")).unwrap_err();
        assert_eq!(e[0].path, "aero.table.file");
        assert!(
            e[0].message.contains("bad.csv: line 3, column `c_a`"),
            "{}",
            e[0].message
        );
        assert_eq!(paths("[damping]\nconvention = \"nasa\""), ["aero.damping"]);
        assert_eq!(
            paths("[damping]\nvalue = 1\ntable = \"damp.csv\""),
            ["aero.damping"]
        );
        assert_eq!(paths("model = \"newtonian\""), ["aero.newtonian"]);
        let nt = "model = \"newtonian\"\n[newtonian]\nnose_radius_m = 0.3\n\
                  cone_half_angle_deg = 20\nbase_radius_m = 0.5\n";
        assert!(convert(&parse(nt)).is_ok());
        assert_eq!(
            paths(&format!(
                "{nt}alpha_step_deg = 7\nmeridian_panels = 0\nmach = [2, 1]"
            )),
            [
                "aero.newtonian.meridian_panels",
                "aero.newtonian.alpha_step_deg",
                "aero.newtonian.mach[1]"
            ]
        );
        assert_eq!(
            paths(&format!("{nt}length_m = 0.2")),
            ["aero.newtonian"] // shorter than the forebody
        );
        assert_eq!(
            paths(&format!("{nt}profile_m = [[0, 0], [1, 0.5]]")),
            ["aero.newtonian.profile_m"]
        );
        assert_eq!(
            paths("model = \"newtonian\"\n[newtonian]\nprofile_m = [[0, 0], [1, -0.5]]"),
            ["aero.newtonian.profile_m"]
        );
        let cg_missing = parse(nt).to_params("aero", &mut Checks::new());
        assert!(matches!(cg_missing.model, StaticModel::Linear(_)));
        assert!(toml::from_str::<AeroConfig>("model = \"cfd\"").is_err());
        assert!(toml::from_str::<AeroConfig>("[linear]\nslope = 1").is_err());
        assert!(toml::from_str::<AeroConfig>("[damping]\nvalue = 1\nconvention = \"x\"").is_err());
    }

    #[test]
    fn to_params_without_loader_handles_the_linear_model_only() {
        let mut c = Checks::new();
        let a = parse("").to_params("aero", &mut c);
        assert!(c.is_ok());
        assert!(a.coefficients(0.1, 0.5).normal > 0.0);
        let mut c = Checks::new();
        parse("model = \"table\"\n[table]\nfile = \"aero.csv\"").to_params("aero", &mut c);
        assert_eq!(c.issues()[0].path, "aero.table.file");
    }

    /// The `[aero]` section of `scenarios/sara.toml`, as the loader would hand it over.
    fn sara_section() -> AeroConfig {
        let file: toml::Table = toml::from_str(include_str!("../../../../scenarios/sara.toml"))
            .expect("sara.toml parses as TOML");
        file["aero"]
            .clone()
            .try_into()
            .expect("[aero] matches AeroConfig")
    }

    #[test]
    fn sara_scenario_c_a0_gives_the_papers_speed_at_6_km() {
        // Terminal speed at 6 km (US76 ρ = 0.66011 kg/m³, a = 316.45 m/s) for the paper's
        // 215 kg on S = π 0.5² m²: the paper's 120-140 m/s (section 2) pins subsonic C_A0.
        let a = convert(&sara_section()).unwrap();
        let (m, g, rho, s) = (215.0, 9.80665, 0.66011, std::f64::consts::PI * 0.25);
        let mut v: f64 = 130.0;
        for _ in 0..50 {
            let cd = a.coefficients(0.0, v / 316.45).axial;
            v = (2.0 * m * g / (rho * s * cd)).sqrt();
        }
        assert!((120.0..=140.0).contains(&v), "{v}");
        assert_eq!(a.damping, PitchDamping::Constant(-0.1));
        assert!((a.activation_altitude_m - 100e3).abs() < 1e-9);
        // The same table is the built-in default of [aero.linear].
        assert_eq!(
            sara_section().linear.unwrap().axial_vs_mach,
            default_axial_vs_mach()
        );
    }

    #[test]
    fn sara_newtonian_geometry_has_the_slope_and_drag_its_comments_claim() {
        use crate::aero::AeroModel;
        let mut cfg = sara_section();
        cfg.model = AeroModelName::Newtonian;
        let a = convert(&cfg).unwrap();
        let StaticModel::Newtonian(n) = &a.model else {
            panic!("not newtonian")
        };
        let h = 1e-3;
        let c0 = n.model.coefficients(0.0, 7.0);
        let c1 = n.model.coefficients(h, 7.0);
        assert!((c0.axial - 0.56).abs() < 0.01, "C_A0 {}", c0.axial);
        assert!(
            (c1.normal / h - 1.26).abs() < 0.01,
            "C_Nα {}",
            c1.normal / h
        );
        // Centre of pressure from the nose: x_cg − C_m l / C_N (CG at 0.9 m here).
        let xcp: f64 = 0.9 - c1.moment * 1.75 / c1.normal;
        assert!((xcp - 0.56).abs() < 0.01, "x_cp {xcp}");
        // The table the run uses agrees with the model between nodes to a few percent.
        let (t, d) = (a.coefficients(0.3, 7.0), n.model.coefficients(0.3, 7.0));
        assert!((t.normal - d.normal).abs() < 0.02 * d.normal.abs());
    }
}
