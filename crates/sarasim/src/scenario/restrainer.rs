//! `[restrainer]`: the restrainer section of the scenario file (the paper's RESTR, section 4).

use serde::Deserialize;

use super::state::InitialStateConfig;
use super::{Checks, bounds};
use crate::phase::restrainer::{
    DEFAULT_FORCE_N, DEFAULT_MAX_DURATION_S, DEFAULT_OUTPUT_INTERVAL_S, DEFAULT_STIFFNESS_N_M,
    DEFAULT_TEAR_LENGTH_M, RelativeInitial, RestrainerInitial, RestrainerModel, RestrainerParams,
};

/// `restrainer.model`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum RestrainerModelKind {
    /// Eqs 10-11 as written.
    Paper,
    /// The physical cord.
    #[default]
    Tether,
}

/// `[restrainer.initial]`: the platform's trajectory state (the keys of every
/// `[<phase>.initial]` table) plus the relative state of platform and booster in the
/// separation frame (the paper's section 4 list).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RestrainerInitialConfig {
    /// Mission time at the start, s.
    #[serde(default)]
    pub time_s: f64,
    /// Geometric altitude, km.
    pub altitude_km: f64,
    /// Downrange distance, km.
    #[serde(default)]
    pub downrange_km: f64,
    /// The platform's speed, m/s.
    pub velocity_m_s: f64,
    /// Flight-path angle above the local horizontal, deg.
    pub flight_path_deg: f64,
    /// Pitch of the platform's nose axis above the local horizontal, deg (default:
    /// flight path + `aoa_deg`).
    #[serde(default)]
    pub pitch_deg: Option<f64>,
    /// Angle of attack, deg, used when `pitch_deg` is absent.
    #[serde(default)]
    pub aoa_deg: f64,
    /// Platform pitch rate ω_p(0), rad/s (the paper: 0.114).
    #[serde(default)]
    pub omega_p_rad_s: f64,
    /// Booster pitch rate ω_b(0), rad/s, same sense as ω_p (the paper's 0.48 is in its
    /// mirrored booster convention: −0.48 here).
    #[serde(default)]
    pub omega_b_rad_s: f64,
    /// Platform velocity along the separation axis dx_p/dt(0), m/s (the paper: 0.3).
    #[serde(default)]
    pub v_p_m_s: f64,
    /// Booster velocity along the axis dx_b/dt(0), m/s, negative aft (the paper's 0.32 aft:
    /// −0.32).
    #[serde(default)]
    pub v_b_m_s: f64,
    /// Platform attitude from the separation axis α_p(0), rad (the paper: 0.038).
    #[serde(default)]
    pub alpha_p_rad: f64,
    /// Booster attitude α_b(0), rad, same sense (the paper's 0.018: −0.018).
    #[serde(default)]
    pub alpha_b_rad: f64,
    /// Platform displacement along the axis since mated x_p(0), mm (the paper: 12).
    #[serde(default)]
    pub x_p_mm: f64,
    /// Booster displacement x_b(0), mm, negative aft (the paper's 13 aft: −13).
    #[serde(default)]
    pub x_b_mm: f64,
    /// Axial CG distance when mated, m (default: such that the cord's ends A and B coincide).
    #[serde(default)]
    pub mated_cg_distance_m: Option<f64>,
}

/// The `[restrainer]` table, in config units.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RestrainerConfig {
    /// `"tether"` (default) or `"paper"`.
    #[serde(default)]
    pub model: RestrainerModelKind,
    /// Tearing force F_R, N.
    #[serde(default = "default_force")]
    pub force_n: f64,
    /// Tear length l_R, m.
    #[serde(default = "default_tear_length")]
    pub tear_length_m: f64,
    /// Tether: elastic stiffness, N/m.
    #[serde(default = "default_stiffness")]
    pub stiffness_n_m: f64,
    /// Tether: free length before tearing, m (default: |AB| at the start).
    #[serde(default)]
    pub free_length_m: Option<f64>,
    /// Tether: A on the platform, [along the axis, across] from its CG, m (default: base centre).
    #[serde(default)]
    pub platform_attachment_m: Option<[f64; 2]>,
    /// Tether: B on the booster, [along the axis, across] from its CG, m (default: front-face
    /// centre).
    #[serde(default)]
    pub booster_attachment_m: Option<[f64; 2]>,
    /// Tether: coefficient of restitution of a platform-booster impact, in [0, 1].
    #[serde(default = "default_restitution")]
    pub restitution: f64,
    /// Longest phase, s.
    #[serde(default = "default_max_duration")]
    pub max_duration_s: f64,
    /// History sampling interval, s.
    #[serde(default = "default_output_interval")]
    pub output_interval_s: f64,
    /// The start state when the restrainer runs first.
    #[serde(default)]
    pub initial: Option<RestrainerInitialConfig>,
}

fn default_force() -> f64 {
    DEFAULT_FORCE_N
}
fn default_tear_length() -> f64 {
    DEFAULT_TEAR_LENGTH_M
}
fn default_stiffness() -> f64 {
    DEFAULT_STIFFNESS_N_M
}
fn default_restitution() -> f64 {
    crate::phase::contact::DEFAULT_RESTITUTION
}
fn default_max_duration() -> f64 {
    DEFAULT_MAX_DURATION_S
}
fn default_output_interval() -> f64 {
    DEFAULT_OUTPUT_INTERVAL_S
}

impl Default for RestrainerConfig {
    fn default() -> Self {
        Self {
            model: RestrainerModelKind::default(),
            force_n: DEFAULT_FORCE_N,
            tear_length_m: DEFAULT_TEAR_LENGTH_M,
            stiffness_n_m: DEFAULT_STIFFNESS_N_M,
            free_length_m: None,
            platform_attachment_m: None,
            booster_attachment_m: None,
            restitution: default_restitution(),
            max_duration_s: DEFAULT_MAX_DURATION_S,
            output_interval_s: DEFAULT_OUTPUT_INTERVAL_S,
            initial: None,
        }
    }
}

impl RestrainerInitialConfig {
    /// Checks and converts to SI; `path` is this table's key path.
    pub fn to_initial(&self, path: &str, checks: &mut Checks) -> RestrainerInitial {
        let trajectory = InitialStateConfig {
            time_s: self.time_s,
            altitude_km: self.altitude_km,
            downrange_km: self.downrange_km,
            velocity_m_s: self.velocity_m_s,
            flight_path_deg: self.flight_path_deg,
            pitch_deg: self.pitch_deg,
            aoa_deg: self.aoa_deg,
            pitch_rate_rad_s: self.omega_p_rad_s,
        }
        .to_state(path, checks);
        let p = |k: &str| format!("{path}.{k}");
        // (limit, plausible, what): the relative motion after separation is slow (the paper:
        // 0.3 m/s, 0.48 rad/s, 12 mm)
        let rate = (
            bounds::MAX_RATE_RAD_S,
            bounds::PLAUSIBLE_RATE_RAD_S,
            "a pitch rate in rad/s",
        );
        let speed = (1e3, 10.0, "a relative speed of platform and booster in m/s");
        let offset = (1e5, 1e4, "a displacement since mating in mm");
        for (k, v, (max, plausible, what)) in [
            ("omega_b_rad_s", self.omega_b_rad_s, rate),
            ("v_p_m_s", self.v_p_m_s, speed),
            ("v_b_m_s", self.v_b_m_s, speed),
            ("x_p_mm", self.x_p_mm, offset),
            ("x_b_mm", self.x_b_mm, offset),
        ] {
            if checks.finite(&p(k), v) {
                bounds::magnitude(checks, &p(k), v, max, plausible, what);
            }
        }
        for (k, v) in [
            ("alpha_p_rad", self.alpha_p_rad),
            ("alpha_b_rad", self.alpha_b_rad),
        ] {
            checks.in_range(&p(k), v, -std::f64::consts::PI, std::f64::consts::PI);
        }
        if let Some(d) = self.mated_cg_distance_m {
            checks.finite(&p("mated_cg_distance_m"), d);
        }
        RestrainerInitial {
            trajectory,
            relative: RelativeInitial {
                x_p_m: self.x_p_mm * 1e-3,
                x_b_m: self.x_b_mm * 1e-3,
                v_p_m_s: self.v_p_m_s,
                v_b_m_s: self.v_b_m_s,
                alpha_p_rad: self.alpha_p_rad,
                alpha_b_rad: self.alpha_b_rad,
                omega_p_rad_s: self.omega_p_rad_s,
                omega_b_rad_s: self.omega_b_rad_s,
                mated_cg_distance_m: self.mated_cg_distance_m,
            },
        }
    }
}

impl RestrainerConfig {
    /// Checks the table and converts it to SI parameters; `path` is its key path (`restrainer`).
    pub fn to_params(&self, path: &str, checks: &mut Checks) -> RestrainerParams {
        let p = |k: &str| format!("{path}.{k}");
        if checks.positive(&p("force_n"), self.force_n) {
            bounds::magnitude(
                checks,
                &p("force_n"),
                self.force_n,
                1e6,
                1e4,
                "a restrainer cord's tearing force in N",
            );
        }
        if checks.positive(&p("tear_length_m"), self.tear_length_m) {
            bounds::magnitude(
                checks,
                &p("tear_length_m"),
                self.tear_length_m,
                1e4,
                100.0,
                "a restrainer cord's tear length in m",
            );
        }
        if checks.positive(&p("stiffness_n_m"), self.stiffness_n_m) {
            bounds::magnitude(
                checks,
                &p("stiffness_n_m"),
                self.stiffness_n_m,
                1e10,
                1e8,
                "a cord's stiffness in N/m",
            );
        }
        if let Some(l) = self.free_length_m {
            checks.non_negative(&p("free_length_m"), l);
        }
        for (k, a) in [
            ("platform_attachment_m", self.platform_attachment_m),
            ("booster_attachment_m", self.booster_attachment_m),
        ] {
            if let Some([x, y]) = a {
                checks.finite(&format!("{}[0]", p(k)), x);
                checks.finite(&format!("{}[1]", p(k)), y);
            }
        }
        checks.in_range(&p("restitution"), self.restitution, 0.0, 1.0);
        let duration_ok = checks.positive(&p("max_duration_s"), self.max_duration_s);
        let interval_ok = checks.positive(&p("output_interval_s"), self.output_interval_s);
        bounds::check_grid(
            checks,
            path,
            (duration_ok, self.max_duration_s),
            (interval_ok, self.output_interval_s),
            true,
        );
        RestrainerParams {
            model: match self.model {
                RestrainerModelKind::Paper => RestrainerModel::Paper,
                RestrainerModelKind::Tether => RestrainerModel::Tether,
            },
            force_n: self.force_n,
            tear_length_m: self.tear_length_m,
            stiffness_n_m: self.stiffness_n_m,
            free_length_m: self.free_length_m,
            platform_attachment_m: self.platform_attachment_m,
            booster_attachment_m: self.booster_attachment_m,
            restitution: self.restitution,
            max_duration_s: self.max_duration_s,
            output_interval_s: self.output_interval_s,
            initial: self
                .initial
                .as_ref()
                .map(|i| i.to_initial(&p("initial"), checks)),
            // resolved from the other sections by MissionSpec::resolve_shared_inputs
            ..RestrainerParams::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_initial_state_converts_to_si() {
        let c: RestrainerConfig = toml::from_str(
            "model = \"paper\"\n[initial]\naltitude_km = 125\nvelocity_m_s = 1544.5\n\
             flight_path_deg = 80\nomega_p_rad_s = 0.114\nomega_b_rad_s = -0.48\n\
             v_p_m_s = 0.3\nv_b_m_s = -0.32\nalpha_p_rad = 0.038\nalpha_b_rad = -0.018\n\
             x_p_mm = 12\nx_b_mm = -13",
        )
        .unwrap();
        let mut checks = Checks::new();
        let p = c.to_params("restrainer", &mut checks);
        assert!(checks.is_ok(), "{:?}", checks.issues());
        let init = p.initial.unwrap();
        assert!((init.trajectory.altitude_m - 125e3).abs() < 1e-9);
        assert!((init.trajectory.pitch_rate_rad_s - 0.114).abs() < 1e-15);
        assert!((init.relative.x_b_m + 0.013).abs() < 1e-15);
        assert_eq!(p.model, RestrainerModel::Paper);
        assert!((p.force_n - 10.0).abs() < 1e-15 && (p.tear_length_m - 10.0).abs() < 1e-15);
    }

    #[test]
    fn bad_values_name_their_keys() {
        let c: RestrainerConfig =
            toml::from_str("force_n = 0\nbooster_attachment_m = [1.0, nan]").unwrap();
        let mut checks = Checks::new();
        c.to_params("restrainer", &mut checks);
        let paths: Vec<_> = checks.issues().iter().map(|i| i.path.as_str()).collect();
        assert_eq!(
            paths,
            ["restrainer.force_n", "restrainer.booster_attachment_m[1]"]
        );
        assert!(toml::from_str::<RestrainerConfig>("tear_length = 3").is_err());
    }
}
