//! The data behind the paper's Figures 3, 4, 6, 7, 8, 9 and 10, computed from the bundled
//! presets `scenarios/paper/fig*.toml` (compiled in). `sarasim figures` plots them; the paper
//! rows of [`super::run`] read the same numbers, so the figures and the report cannot disagree.
//!
//! - Fig 3: ω_p after separation (SEPAR) versus the offset x0 = 0-60 mm, both separation
//!   models.
//! - Fig 4: ω_p under the restrainer (RESTR, l_R = 10 m, F_R = 10 N) from the paper's section 4
//!   state, both restrainer models, against time and altitude.
//! - Fig 6: G_m = l_m ω_p²/g0 (eq 12) during the coast after separation without restrainer,
//!   versus α0 = arctg(x0/2R) (the paper's definition; the separation model tilts by
//!   asin(x0/2R), 0.002° different at 3.4°).
//! - Figs 7-9: ENTRY from 96 km (and STAB to 6 km) for initial angles of attack 60°, 120°, 180°.
//! - Fig 10: TRAJDIN from 6 km at 135 m/s.
//!
//! Units SI except where a field's name says otherwise.

use crate::error::SimError;
use crate::mission::{self, MissionSpec};
use crate::phase::{PhaseName, PhaseResult, microgravity};
use crate::scenario::{self, Override};

/// The presets, by figure: (name, path in the repository, TOML text).
pub const PRESETS: [(&str, &str, &str); 7] = [
    (
        "fig3",
        "scenarios/paper/fig3.toml",
        include_str!("../../../../scenarios/paper/fig3.toml"),
    ),
    (
        "fig4",
        "scenarios/paper/fig4.toml",
        include_str!("../../../../scenarios/paper/fig4.toml"),
    ),
    (
        "fig6",
        "scenarios/paper/fig6.toml",
        include_str!("../../../../scenarios/paper/fig6.toml"),
    ),
    (
        "fig7",
        "scenarios/paper/fig7.toml",
        include_str!("../../../../scenarios/paper/fig7.toml"),
    ),
    (
        "fig8",
        "scenarios/paper/fig8.toml",
        include_str!("../../../../scenarios/paper/fig8.toml"),
    ),
    (
        "fig9",
        "scenarios/paper/fig9.toml",
        include_str!("../../../../scenarios/paper/fig9.toml"),
    ),
    (
        "fig10",
        "scenarios/paper/fig10.toml",
        include_str!("../../../../scenarios/paper/fig10.toml"),
    ),
];

/// The separation models the sweeps run: the physical one and the paper's eqs 1-9.
pub const SEPARATION_MODELS: [&str; 2] = ["pin_stop", "paper"];
/// The restrainer models of Fig 4: the paper's eqs 10-11 and the physical cord.
pub const RESTRAINER_MODELS: [&str; 2] = ["paper", "tether"];
/// The initial angles of attack of Figs 7-9, deg.
pub const ENTRY_AOA_DEG: [f64; 3] = [60.0, 120.0, 180.0];
/// The offsets of the Fig 3 and Fig 6 sweeps, mm (0 to 60 in 1 mm steps).
pub fn offsets_mm() -> Vec<f64> {
    (0..=60).map(f64::from).collect()
}

/// A failure to build a figure's data: the preset did not load, or a phase failed.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The preset (with the sweep's overrides) was rejected.
    #[error("{preset}: {message}")]
    Scenario {
        /// The preset's path.
        preset: &'static str,
        /// The loader's message.
        message: String,
    },
    /// A phase failed.
    #[error("{preset}: {source}")]
    Simulation {
        /// The preset's path.
        preset: &'static str,
        /// The phase's error.
        #[source]
        source: SimError,
    },
}

/// Loads the preset `name` with `overrides` (`key`, `value` pairs).
pub fn load(name: &str, overrides: &[(&str, String)]) -> Result<MissionSpec, FigureError> {
    let (_, path, text) =
        PRESETS
            .iter()
            .find(|p| p.0 == name)
            .copied()
            .unwrap_or(("?", "scenarios/paper/?", ""));
    let ov = overrides
        .iter()
        .map(|(k, v)| Override::new(k, v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| FigureError::Scenario {
            preset: path,
            message: e.to_string(),
        })?;
    scenario::load_str(text, path, &ov)
        .map(|s| s.spec)
        .map_err(|e| FigureError::Scenario {
            preset: path,
            message: e.to_string(),
        })
}

fn sim(preset: &'static str) -> impl Fn(SimError) -> FigureError {
    move |source| FigureError::Simulation { preset, source }
}

/// Fig 3: ω_p (signed, positive nose-up) after separation for each offset, per model.
#[derive(Clone, Debug, PartialEq)]
pub struct Fig3 {
    /// Offsets x0, mm.
    pub offsets_mm: Vec<f64>,
    /// ω_p per model of [`SEPARATION_MODELS`], rad/s, one per offset.
    pub omega_p_rad_s: [Vec<f64>; 2],
    /// ω_b per model, rad/s.
    pub omega_b_rad_s: [Vec<f64>; 2],
}

impl Fig3 {
    /// The largest |ω_p| of model `k` and the offset where it occurs (mm).
    pub fn peak(&self, k: usize) -> (f64, f64) {
        self.offsets_mm.iter().zip(&self.omega_p_rad_s[k]).fold(
            (f64::NAN, 0.0),
            |best, (&x, &w)| {
                if best.0.is_nan() || w.abs() > best.1 {
                    (x, w.abs())
                } else {
                    best
                }
            },
        )
    }
}

/// Runs the Fig 3 sweep.
pub fn fig3() -> Result<Fig3, FigureError> {
    let offsets = offsets_mm();
    let mut omega_p = [Vec::new(), Vec::new()];
    let mut omega_b = [Vec::new(), Vec::new()];
    for (k, model) in SEPARATION_MODELS.iter().enumerate() {
        for &x0 in &offsets {
            let spec = load(
                "fig3",
                &[
                    ("separation.model", format!("\"{model}\"")),
                    ("separation.offset_mm", format!("{x0}")),
                ],
            )?;
            let r = mission::run_phase(&spec, PhaseName::Separation, None)
                .map_err(sim("scenarios/paper/fig3.toml"))?;
            omega_p[k].push(r.summary.get("pitch_rate_end_rad_s").unwrap_or(f64::NAN));
            omega_b[k].push(
                r.summary
                    .get("booster_pitch_rate_end_rad_s")
                    .unwrap_or(f64::NAN),
            );
        }
    }
    Ok(Fig3 {
        offsets_mm: offsets,
        omega_p_rad_s: omega_p,
        omega_b_rad_s: omega_b,
    })
}

/// Fig 4: one restrainer run per model of [`RESTRAINER_MODELS`].
#[derive(Clone, Debug, PartialEq)]
pub struct Fig4 {
    /// The runs, in [`RESTRAINER_MODELS`] order.
    pub runs: Vec<PhaseResult>,
}

/// Runs Fig 4.
pub fn fig4() -> Result<Fig4, FigureError> {
    let mut runs = Vec::new();
    for model in RESTRAINER_MODELS {
        let spec = load("fig4", &[("restrainer.model", format!("\"{model}\""))])?;
        runs.push(
            mission::run_phase(&spec, PhaseName::Restrainer, None)
                .map_err(sim("scenarios/paper/fig4.toml"))?,
        );
    }
    Ok(Fig4 { runs })
}

/// Fig 6: G_m during the coast for each offset, per separation model.
#[derive(Clone, Debug, PartialEq)]
pub struct Fig6 {
    /// Offsets x0, mm.
    pub offsets_mm: Vec<f64>,
    /// α0 = arctg(x0/2R), deg.
    pub alpha0_deg: Vec<f64>,
    /// G_m (the coast's `g_m_rotation`) per model of [`SEPARATION_MODELS`].
    pub g_m: [Vec<f64>; 2],
}

impl Fig6 {
    /// The smallest α0 (deg) at which G_m of model `k` reaches `level`, interpolated linearly
    /// in (α0, log G_m) between the sweep points; NaN if it never does.
    pub fn threshold_deg(&self, k: usize, level: f64) -> f64 {
        let g = &self.g_m[k];
        for i in 1..g.len() {
            if g[i] >= level && g[i - 1] < level {
                let (a0, a1) = (self.alpha0_deg[i - 1], self.alpha0_deg[i]);
                if g[i - 1] <= 0.0 {
                    // From zero rotation: G_m ∝ α0² near 0 (ω ∝ α0).
                    return a1 * (level / g[i]).sqrt();
                }
                let (l0, l1) = (g[i - 1].ln(), g[i].ln());
                return a0 + (a1 - a0) * (level.ln() - l0) / (l1 - l0);
            }
        }
        f64::NAN
    }

    /// G_m of model `k` at the sweep point nearest to α0 = `alpha0_deg`.
    pub fn at_deg(&self, k: usize, alpha0_deg: f64) -> f64 {
        self.alpha0_deg
            .iter()
            .zip(&self.g_m[k])
            .min_by(|a, b| {
                (a.0 - alpha0_deg)
                    .abs()
                    .total_cmp(&(b.0 - alpha0_deg).abs())
            })
            .map_or(f64::NAN, |p| *p.1)
    }
}

/// Runs the Fig 6 sweep (separation → coast).
pub fn fig6() -> Result<Fig6, FigureError> {
    let offsets = offsets_mm();
    let mut g_m = [Vec::new(), Vec::new()];
    let mut radius = 0.5;
    for (k, model) in SEPARATION_MODELS.iter().enumerate() {
        for &x0 in &offsets {
            let spec = load(
                "fig6",
                &[
                    ("separation.model", format!("\"{model}\"")),
                    ("separation.offset_mm", format!("{x0}")),
                ],
            )?;
            radius = spec.platform.radius_m;
            let r = mission::run(&spec, &[PhaseName::Separation, PhaseName::Coast])
                .map_err(sim("scenarios/paper/fig6.toml"))?;
            let coast = r.phase(PhaseName::Coast);
            let value = coast
                .and_then(|c| c.summary.get("g_m_rotation"))
                .unwrap_or_else(|| {
                    // Not expected: the coast reports it. Eq 12 from the separation's rate.
                    let w = r
                        .phase(PhaseName::Separation)
                        .and_then(|s| s.summary.get("pitch_rate_end_rad_s"))
                        .unwrap_or(f64::NAN);
                    microgravity::g_m(spec.platform.experiment_distance_m, w)
                });
            g_m[k].push(value);
        }
    }
    Ok(Fig6 {
        alpha0_deg: offsets
            .iter()
            .map(|x| (x * 1e-3 / (2.0 * radius)).atan().to_degrees())
            .collect(),
        offsets_mm: offsets,
        g_m,
    })
}

/// One ENTRY (→ STAB) case of Figs 7-9.
#[derive(Clone, Debug, PartialEq)]
pub struct EntryCase {
    /// Initial angle of attack, deg.
    pub aoa0_deg: f64,
    /// The entry phase, 96 → 50 km.
    pub entry: PhaseResult,
    /// The stabilisation phase, 50 → 6 km (Figs 8, 9).
    pub stabilization: Option<PhaseResult>,
}

/// Runs the preset `name` (`fig7`: entry only; `fig8`, `fig9`: entry → stabilisation) for the
/// initial angles of attack of [`ENTRY_AOA_DEG`].
pub fn entry_cases(name: &'static str) -> Result<Vec<EntryCase>, FigureError> {
    let path = PRESETS
        .iter()
        .find(|p| p.0 == name)
        .map_or("scenarios/paper/?", |p| p.1);
    let mut out = Vec::new();
    for aoa in ENTRY_AOA_DEG {
        let spec = load(name, &[("entry.initial_aoa_deg", format!("{aoa}"))])?;
        let phases = spec.configured_phases();
        let r = mission::run(&spec, &phases).map_err(sim(path))?;
        let Some(entry) = r.phase(PhaseName::Entry).cloned() else {
            return Err(FigureError::Scenario {
                preset: path,
                message: "the preset has no [entry] section".into(),
            });
        };
        out.push(EntryCase {
            aoa0_deg: aoa,
            entry,
            stabilization: r.phase(PhaseName::Stabilization).cloned(),
        });
    }
    Ok(out)
}

/// Runs Fig 10: the descent from 6 km.
pub fn fig10() -> Result<PhaseResult, FigureError> {
    let spec = load("fig10", &[])?;
    mission::run_phase(&spec, PhaseName::Descent, None).map_err(sim("scenarios/paper/fig10.toml"))
}

/// The first time (s from the start of `phase`'s history) at which `column` falls to
/// `level` or below, linearly interpolated; NaN if it never does.
pub fn time_to_fall_to(phase: &PhaseResult, column: &str, level: f64) -> f64 {
    let h = &phase.history;
    let (Some(t), Some(j)) = (h.column_index("t_s"), h.column_index(column)) else {
        return f64::NAN;
    };
    let t0 = h.row(0).map_or(f64::NAN, |r| r[t]);
    let mut prev: Option<(f64, f64)> = None;
    for row in h.rows() {
        let (ti, v) = (row[t], row[j]);
        if v <= level {
            return match prev {
                // vp > level >= v, so vp − v > 0.
                Some((tp, vp)) if vp > level => tp + (ti - tp) * (vp - level) / (vp - v) - t0,
                _ => ti - t0,
            };
        }
        prev = Some((ti, v));
    }
    f64::NAN
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_loads() {
        for (name, path, _) in PRESETS {
            let spec = load(name, &[]).unwrap_or_else(|e| panic!("{path}: {e}"));
            assert!(!spec.configured_phases().is_empty(), "{path}");
        }
    }

    #[test]
    fn threshold_interpolates_in_log_and_from_zero_rotation() {
        let f = Fig6 {
            offsets_mm: vec![0.0, 1.0, 2.0],
            alpha0_deg: vec![0.0, 1.0, 2.0],
            g_m: [vec![0.0, 1e-6, 1e-4], vec![0.0, 4e-6, 4e-6]],
        };
        // log-linear between 1e-6 and 1e-4: 1e-5 halfway.
        assert!((f.threshold_deg(0, 1e-5) - 1.5).abs() < 1e-12);
        // Between 0 and 4e-6, G_m ∝ α²: 1e-6 at α = 0.5.
        assert!((f.threshold_deg(1, 1e-6) - 0.5).abs() < 1e-12);
        assert!(f.threshold_deg(1, 1e-4).is_nan());
        assert!((f.at_deg(0, 1.9) - 1e-4).abs() < 1e-18);
    }
}
