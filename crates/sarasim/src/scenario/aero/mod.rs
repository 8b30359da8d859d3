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
//! interpolation = "monotone_cubic"  # in α; or "linear"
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

use super::{At, Checks};
use crate::aero::{
    Aerodynamics, DampingTable, Interpolation, Linear, MachPolicy, PitchDamping, RateConvention,
    StaticModel, Table,
};
use crate::vehicle::Platform;

mod newtonian;

use newtonian::newtonian_params;
pub use newtonian::{CpMaxName, MAX_MACH_POINTS, MAX_PANELS, NewtonianConfig};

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

/// `[aero.linear]`: the paper's eq 17. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct LinearConfig {
    /// C_Nα = dC_y/dα, 1/rad (default 1.25, the paper's).
    pub normal_slope_per_rad: f64,
    /// x_cp − x_cg, m (default 0.363, the paper's; positive = statically stable).
    pub cp_behind_cg_m: f64,
    /// C_A0 versus Mach as `[[mach, c_a0], ...]`, Mach strictly increasing; linear
    /// interpolation, clamped at the ends.
    pub axial_vs_mach: Vec<[f64; 2]>,
}

impl Default for LinearConfig {
    fn default() -> Self {
        Self {
            normal_slope_per_rad: 1.25,
            cp_behind_cg_m: 0.363,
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
    pub mach_policy: MachPolicy,
    /// Interpolation in α: `"monotone_cubic"` (default, C¹, no overshoot), `"cubic_spline"`
    /// (C²) or `"linear"`.
    #[serde(default = "default_interpolation")]
    pub interpolation: Interpolation,
}

/// The scenario's interpolation of CSV tables in α: the monotone cubic, C¹ and free of
/// overshoot whatever the data, which the integrator's error control needs on an oscillating
/// flight (`aero::table`'s docs).
pub fn default_interpolation() -> Interpolation {
    Interpolation::MonotoneCubic
}

/// `[aero.damping]`: C_mq + C_mα̇, a constant or a CSV table.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(default, deny_unknown_fields)]
pub struct DampingConfig {
    /// Constant C_mq + C_mα̇ (negative = damped). Exclusive with `table`.
    pub value: Option<f64>,
    /// CSV file (`alpha_deg,mach,c_mq`), relative to the scenario file. Exclusive with `value`.
    pub table: Option<String>,
    /// Rate convention of the value(s): `"paper"` (Ω = ω l/V, default) or `"nasa"`
    /// (ω l/(2V), halved on input).
    pub convention: RateConvention,
    /// Mach policy of a damping table (default `"clamp"`).
    pub mach_policy: MachPolicy,
    /// Interpolation of a damping table in α: `"monotone_cubic"` (default), `"cubic_spline"`
    /// or `"linear"`.
    #[serde(default = "default_interpolation")]
    pub interpolation: Interpolation,
}

/// The `[aero]` table, in config units. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct AeroConfig {
    /// The static model (default `"linear"`).
    pub model: AeroModelName,
    /// Aerodynamics acts below this altitude, km (default 100).
    pub activation_altitude_km: f64,
    /// Parameters of the linear model (defaults: the paper's values).
    pub linear: Option<LinearConfig>,
    /// Parameters of the table model.
    pub table: Option<TableConfig>,
    /// Parameters of the Newtonian model.
    pub newtonian: Option<NewtonianConfig>,
    /// Pitch damping (default none).
    pub damping: Option<DampingConfig>,
}

impl Default for AeroConfig {
    fn default() -> Self {
        Self {
            model: AeroModelName::default(),
            activation_altitude_km: 100.0,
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

/// The loader's file hook: `read_file(name)` is the text of the file the scenario names, or
/// why it cannot be read.
type ReadFile<'a> = &'a dyn Fn(&str) -> Result<String, String>;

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
        read_file: ReadFile<'_>,
    ) -> Aerodynamics {
        let mut c = checks.at(path);
        let mut out = Aerodynamics::default();
        if c.non_negative("activation_altitude_km", self.activation_altitude_km) {
            out.activation_altitude_m = self.activation_altitude_km * 1e3;
        }
        // Bad reference geometry is reported by `[platform]`; do not report it twice.
        let usable = |v: f64| v.is_finite() && v > 0.0;
        if !(usable(ctx.reference_area_m2) && usable(ctx.reference_length_m)) {
            return out;
        }
        match (self.model, &self.table, &self.newtonian) {
            (AeroModelName::Linear, ..) => {
                let cfg = self.linear.clone().unwrap_or_default();
                if let Some(m) = linear_params(&cfg, &mut c.at("linear"), ctx) {
                    out.model = StaticModel::Linear(m);
                }
            }
            (AeroModelName::Table, None, _) => c.push(
                "table",
                "missing: model = \"table\" needs an [aero.table] section with `file`",
            ),
            (AeroModelName::Table, Some(cfg), _) => {
                if let Some(text) = read(&mut c, "table.file", &cfg.file, read_file) {
                    match Table::from_csv_str(&text) {
                        Ok(t) => {
                            check_axial_force(&t, &mut c, "table.file", &cfg.file);
                            out.model = StaticModel::Table(
                                t.with_mach_policy(cfg.mach_policy)
                                    .with_interpolation(cfg.interpolation),
                            )
                        }
                        Err(e) => c.push("table.file", format!("{}: {e}", cfg.file)),
                    }
                }
            }
            (AeroModelName::Newtonian, _, None) => c.push(
                "newtonian",
                "missing: model = \"newtonian\" needs an [aero.newtonian] section",
            ),
            (AeroModelName::Newtonian, _, Some(cfg)) => {
                if let Some(n) = newtonian_params(cfg, &mut c.at("newtonian"), ctx) {
                    out.model = StaticModel::Newtonian(n);
                }
            }
        }
        if let Some(d) = &self.damping {
            out.damping = damping_params(d, &mut c.at("damping"), read_file);
        }
        out
    }
}

/// A table's C_A where the flow meets the front of the capsule: at α = 0 the axial force of a
/// passive body is a drag (C_A < 0 there is an error); below 90° a negative C_A is a warning.
/// Beyond 90° the flow meets the base and a negative C_A (towards the nose) is expected.
fn check_axial_force(t: &Table, c: &mut At<'_>, key: &str, file: &str) {
    let alpha = t.grid().alpha_deg();
    for (j, mach) in t.grid().mach().iter().enumerate() {
        for (i, a) in alpha.iter().enumerate() {
            let c_a = t.node(i, j).axial;
            if c_a >= 0.0 || *a >= 90.0 {
                continue;
            }
            let at = format!("{file}: c_a = {c_a} at alpha_deg = {a}, mach = {mach}");
            if a.abs() < 1e-9 {
                c.push(
                    key,
                    format!(
                        "{at} cannot be a passive capsule's: at zero incidence the axial force \
                         is a drag, c_a > 0"
                    ),
                );
            } else {
                c.warn(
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

/// The text of `file` through the loader's hook, or an issue at `key`.
fn read(c: &mut At<'_>, key: &str, file: &str, read_file: ReadFile<'_>) -> Option<String> {
    read_file(file).map_err(|e| c.push(key, e)).ok()
}

fn linear_params(cfg: &LinearConfig, c: &mut At<'_>, ctx: &AeroContext) -> Option<Linear> {
    let mut ok = c.finite("normal_slope_per_rad", cfg.normal_slope_per_rad);
    ok &= c.finite("cp_behind_cg_m", cfg.cp_behind_cg_m);
    let table = &cfg.axial_vs_mach;
    if table.is_empty() {
        c.push("axial_vs_mach", "needs at least one [mach, c_a0] pair");
        ok = false;
    }
    for (i, [m, c_a0]) in table.iter().enumerate() {
        let (mach_key, c_a0_key) = (
            format!("axial_vs_mach[{i}][0]"),
            format!("axial_vs_mach[{i}][1]"),
        );
        ok &= c.non_negative(&mach_key, *m);
        if c.finite(&c_a0_key, *c_a0) && *c_a0 < 0.0 {
            c.push(
                &c_a0_key,
                format!(
                    "C_A0 = {c_a0} cannot be a passive capsule's: at zero incidence the axial force \
                     is a drag, C_A0 > 0"
                ),
            );
            ok = false;
        }
        ok &= c_a0.is_finite();
        if i > 0 && *m <= table[i - 1][0] {
            let msg = format!(
                "Mach must increase strictly (got {m} after {})",
                table[i - 1][0]
            );
            c.push(&mach_key, msg);
            ok = false;
        }
    }
    ok.then(|| Linear {
        normal_slope_per_rad: cfg.normal_slope_per_rad,
        cp_behind_cg_m: cfg.cp_behind_cg_m,
        reference_length_m: ctx.reference_length_m,
        axial_vs_mach: table.iter().map(|[m, c]| (*m, *c)).collect(),
    })
}

fn damping_params(d: &DampingConfig, c: &mut At<'_>, read_file: ReadFile<'_>) -> PitchDamping {
    match (d.value, &d.table) {
        (Some(_), Some(_)) => {
            c.push("", "give either `value` or `table`, not both");
            PitchDamping::None
        }
        (None, None) => {
            c.push("", "needs `value` (a constant) or `table` (a CSV file)");
            PitchDamping::None
        }
        (Some(v), None) if c.finite("value", v) => PitchDamping::constant(v, d.convention),
        (Some(_), None) => PitchDamping::None,
        (None, Some(file)) => match read(c, "table", file, read_file) {
            None => PitchDamping::None,
            Some(text) => match DampingTable::from_csv_str(&text, d.convention) {
                Ok(t) => PitchDamping::Table(
                    t.with_mach_policy(d.mach_policy)
                        .with_interpolation(d.interpolation),
                ),
                Err(e) => {
                    c.push("table", format!("{file}: {e}"));
                    PitchDamping::None
                }
            },
        },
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
        let file: toml::Table = toml::from_str(include_str!("../../../../../scenarios/sara.toml"))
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
