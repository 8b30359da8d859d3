//! `[restrainer]`: the restrainer section of the scenario file (the paper's RESTR, section 4).

use serde::Deserialize;

use super::bounds::{MAX_RATE_RAD_S, PLAUSIBLE_RATE_RAD_S};
use super::state::InitialStateConfig;
use super::{Checks, mag};
use crate::phase::contact::DEFAULT_RESTITUTION;
use crate::phase::restrainer::{
    DEFAULT_FORCE_N, DEFAULT_MAX_DURATION_S, DEFAULT_OUTPUT_INTERVAL_S, DEFAULT_STIFFNESS_N_M,
    DEFAULT_TEAR_LENGTH_M, RelativeInitial, RestrainerInitial, RestrainerModel, RestrainerParams,
};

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
    pub mated_cg_distance_m: Option<f64>,
}

/// The `[restrainer]` table, in config units. Every key is optional.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RestrainerConfig {
    /// `"tether"` (default) or `"paper"`.
    pub model: RestrainerModel,
    /// Tearing force F_R, N.
    pub force_n: f64,
    /// Tear length l_R, m.
    pub tear_length_m: f64,
    /// Tether: elastic stiffness, N/m.
    pub stiffness_n_m: f64,
    /// Tether: free length before tearing, m (default: |AB| at the start).
    pub free_length_m: Option<f64>,
    /// Tether: A on the platform, [along the axis, across] from its CG, m (default: base centre).
    pub platform_attachment_m: Option<[f64; 2]>,
    /// Tether: B on the booster, [along the axis, across] from its CG, m (default: front-face
    /// centre).
    pub booster_attachment_m: Option<[f64; 2]>,
    /// Tether: coefficient of restitution of a platform-booster impact, in [0, 1].
    pub restitution: f64,
    /// Longest phase, s.
    pub max_duration_s: f64,
    /// History sampling interval, s.
    pub output_interval_s: f64,
    /// The start state when the restrainer runs first.
    pub initial: Option<RestrainerInitialConfig>,
}

impl Default for RestrainerConfig {
    fn default() -> Self {
        Self {
            model: RestrainerModel::default(),
            force_n: DEFAULT_FORCE_N,
            tear_length_m: DEFAULT_TEAR_LENGTH_M,
            stiffness_n_m: DEFAULT_STIFFNESS_N_M,
            free_length_m: None,
            platform_attachment_m: None,
            booster_attachment_m: None,
            restitution: DEFAULT_RESTITUTION,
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
        let mut c = checks.at(path);
        // the relative motion after separation is slow (the paper: 0.3 m/s, 0.48 rad/s, 12 mm)
        let rate = mag(
            MAX_RATE_RAD_S,
            PLAUSIBLE_RATE_RAD_S,
            "a pitch rate in rad/s",
        );
        let speed = mag(1e3, 10.0, "a relative speed of platform and booster in m/s");
        let offset = mag(1e5, 1e4, "a displacement since mating in mm");
        c.finite_within("omega_b_rad_s", self.omega_b_rad_s, rate);
        c.finite_within("v_p_m_s", self.v_p_m_s, speed);
        c.finite_within("v_b_m_s", self.v_b_m_s, speed);
        c.finite_within("x_p_mm", self.x_p_mm, offset);
        c.finite_within("x_b_mm", self.x_b_mm, offset);
        let pi = std::f64::consts::PI;
        c.in_range("alpha_p_rad", self.alpha_p_rad, -pi, pi);
        c.in_range("alpha_b_rad", self.alpha_b_rad, -pi, pi);
        c.finite("mated_cg_distance_m", self.mated_cg_distance_m);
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
        let mut c = checks.at(path);
        let force = mag(1e6, 1e4, "a restrainer cord's tearing force in N");
        c.positive_within("force_n", self.force_n, force);
        let tear = mag(1e4, 100.0, "a restrainer cord's tear length in m");
        c.positive_within("tear_length_m", self.tear_length_m, tear);
        let stiffness = mag(1e10, 1e8, "a cord's stiffness in N/m");
        c.positive_within("stiffness_n_m", self.stiffness_n_m, stiffness);
        c.non_negative("free_length_m", self.free_length_m);
        for (k, a) in [
            ("platform_attachment_m", self.platform_attachment_m),
            ("booster_attachment_m", self.booster_attachment_m),
        ] {
            if let Some([x, y]) = a {
                c.finite(&format!("{k}[0]"), x);
                c.finite(&format!("{k}[1]"), y);
            }
        }
        c.in_range("restitution", self.restitution, 0.0, 1.0);
        c.phase_grid(self.max_duration_s, self.output_interval_s);
        RestrainerParams {
            model: self.model,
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
                .map(|i| i.to_initial(&c.key("initial"), c.checks())),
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
