//! Parachute models, pure physics: canopy types and their constants, steady drag, Knacke's
//! filling time and drag-area growth, Pflanz's closed-form opening load, reefing, and the
//! added mass of the canopy air. No integrator here; the descent phase
//! ([`crate::phase::descent`]) uses these laws.
//!
//! Equations (`docs/references.md` §5; Knacke 1991 \[C1\], an open-source transcription \[C3\]):
//! - steady drag D = ½ ρ V² (C_D S)₀, terminal speed V_t = √(2 m g / (ρ Σ C_D S));
//! - nominal diameter D₀ = √(4 S₀ / π);
//! - filling time t_f = n D₀ / V_s (Knacke's canopy fill constant n, V_s the speed at line
//!   stretch), optionally scaled by (ρ₀/ρ)^e with altitude (\[C3\] uses e = 1);
//! - drag-area growth (C_D S)(t) = (C_D S)₀ (t / t_f)^j for 0 ≤ t ≤ t_f;
//! - Pflanz's opening load F = C_k q_s (C_D S)₀ with the ballistic mass ratio
//!   A = 2 m / (ρ (C_D S)₀ V_s t_f), A_lx = (j+2)/(j(j+1)) C_x^((j+1)/j) and
//!   C_k = ((j+2)/(2(j+1)))² (j(j+1)A/(j+2))^(j/(j+1)) for A < A_lx,
//!   C_k = C_x (1 + C_x^((j+1)/j)/(A(j+1)))⁻² otherwise. Derivation (D): with no gravity, a
//!   horizontal path and constant density, m dV/dt = −½ρV²(C_D S)(t) integrates to
//!   V/V_s = 1/(1 + τ^(j+1)/(A(j+1))), τ = t/t_f, so F/(q_s (C_D S)₀) = τ^j (V/V_s)². Its
//!   maximum is at u = τ^(j+1)/(A(j+1)) = j/(j+2) when that τ is reached before the drag area
//!   stops growing, and at the end of growth otherwise. \[C3\] lets the growth law run on to
//!   C_x (C_D S)₀ (over-inflation), i.e. to τ_x = C_x^(1/j); that is where C_x enters. With
//!   C_x = 1 the closed form is exactly the peak of the growth law the simulation integrates.
//! - added mass m_a = k ρ V_c with the canopy volume V_c = (4/3) π R_p² h_p (an ellipsoid of
//!   radius R_p and axial semi-axis h_p); k either RocketPy's porosity fit
//!   k = 1.068 (1 − 1.465 λ − 0.25975 λ² + 1.2626 λ³) \[C4\], or Lamb's coefficient for a
//!   spheroid moving along its axis, k = α₀/(2 − α₀) (Lamb, *Hydrodynamics* §373; k = ½ for a
//!   sphere; note that one open-source code writes α₀(2 − α₀), which gives 8/9 for a sphere).
//!
//! Units: SI (m, m², m/s, kg, N, s), angles in radians.

use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

/// Sea-level density used by the altitude scaling of the filling time, kg/m³.
pub const SEA_LEVEL_DENSITY_KG_M3: f64 = 1.225;

/// Parachute canopy types with tabulated constants (`docs/references.md` §5 table).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CanopyType {
    /// Flat circular (solid cloth).
    FlatCircular,
    /// Conical / triconical.
    Conical,
    /// Extended skirt.
    ExtendedSkirt,
    /// Ribbon (flat or conical).
    Ribbon,
    /// Ringslot.
    Ringslot,
    /// Ringsail.
    Ringsail,
    /// Disk-gap-band.
    DiskGapBand,
    /// Cross.
    Cross,
}

/// How the filling time depends on the canopy size and the speed at line stretch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FillingLaw {
    /// Knacke: t_f = n D₀ / V_s, n the canopy fill constant (dimensionless).
    FillConstant {
        /// Fill constant n.
        n: f64,
    },
    /// t_f = k D₀ / V_s^p (\[C3\]'s flat-circular law: k = 2.5, p = 0.85; SI units assumed).
    DiameterPower {
        /// Coefficient k.
        coefficient: f64,
        /// Speed exponent p.
        exponent: f64,
    },
    /// t_f = k (C_D S)₀ / V_s^p (\[C3\]'s cross law: k = 8.7, p = 0.9; SI units assumed).
    DragAreaPower {
        /// Coefficient k.
        coefficient: f64,
        /// Speed exponent p.
        exponent: f64,
    },
}

impl FillingLaw {
    /// Filling time at sea-level density, s, for nominal diameter `d0_m`, drag area
    /// `drag_area_m2` and speed at line stretch `speed_m_s`.
    pub fn time_s(&self, d0_m: f64, drag_area_m2: f64, speed_m_s: f64) -> f64 {
        let v = speed_m_s.max(1e-9);
        match *self {
            FillingLaw::FillConstant { n } => n * d0_m / v,
            FillingLaw::DiameterPower {
                coefficient,
                exponent,
            } => coefficient * d0_m / v.powf(exponent),
            FillingLaw::DragAreaPower {
                coefficient,
                exponent,
            } => coefficient * drag_area_m2 / v.powf(exponent),
        }
    }
}

/// Tabulated constants of a canopy type. Ranges are (low, high); the values are Knacke's
/// Tables 5-1…5-3 \[C1\] as listed in `docs/references.md` §5. The flat circular, ribbon,
/// ringslot, extended skirt and cross rows agree with an open-source transcription \[C3\];
/// the conical, ringsail and disk-gap-band rows have not been checked against a published
/// copy ([`CanopyType::has_checked_constants`]), and have no filling law or exponent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CanopyConstants {
    /// Drag coefficient C_D0 on the nominal area, range.
    pub drag_coefficient: (f64, f64),
    /// Opening-force coefficient at infinite mass C_x, range.
    pub opening_force_coefficient: (f64, f64),
    /// Oscillation amplitude, deg, range.
    pub oscillation_deg: (f64, f64),
    /// Filling law, where the table gives one.
    pub filling: Option<FillingLaw>,
    /// Inflation exponent j of the drag-area growth (t/t_f)^j, where the table gives one.
    pub inflation_exponent: Option<f64>,
}

impl CanopyConstants {
    /// The middle of the C_D0 range.
    pub fn nominal_drag_coefficient(&self) -> f64 {
        0.5 * (self.drag_coefficient.0 + self.drag_coefficient.1)
    }

    /// The middle of the C_x range.
    pub fn nominal_opening_force_coefficient(&self) -> f64 {
        0.5 * (self.opening_force_coefficient.0 + self.opening_force_coefficient.1)
    }
}

impl CanopyType {
    /// Every type, in table order.
    pub const ALL: [CanopyType; 8] = [
        CanopyType::FlatCircular,
        CanopyType::Conical,
        CanopyType::ExtendedSkirt,
        CanopyType::Ribbon,
        CanopyType::Ringslot,
        CanopyType::Ringsail,
        CanopyType::DiskGapBand,
        CanopyType::Cross,
    ];

    /// True when the type's constants agree with a published copy of Knacke's tables
    /// (`docs/references.md` §5): flat circular, extended skirt, ribbon, ringslot and cross.
    /// The scenario loader takes C_D from the type only for these; conical, ringsail and
    /// disk-gap-band need an explicit `cd`.
    pub fn has_checked_constants(self) -> bool {
        matches!(
            self,
            CanopyType::FlatCircular
                | CanopyType::ExtendedSkirt
                | CanopyType::Ribbon
                | CanopyType::Ringslot
                | CanopyType::Cross
        )
    }

    /// The name used in scenarios (`flat_circular`, `ribbon`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            CanopyType::FlatCircular => "flat_circular",
            CanopyType::Conical => "conical",
            CanopyType::ExtendedSkirt => "extended_skirt",
            CanopyType::Ribbon => "ribbon",
            CanopyType::Ringslot => "ringslot",
            CanopyType::Ringsail => "ringsail",
            CanopyType::DiskGapBand => "disk_gap_band",
            CanopyType::Cross => "cross",
        }
    }

    /// Tabulated constants (`docs/references.md` §5). "–" entries of the table are `None`.
    pub fn constants(self) -> CanopyConstants {
        use FillingLaw::*;
        let c = |cd: (f64, f64),
                 cx: (f64, f64),
                 osc: (f64, f64),
                 filling: Option<FillingLaw>,
                 j: Option<f64>| CanopyConstants {
            drag_coefficient: cd,
            opening_force_coefficient: cx,
            oscillation_deg: osc,
            filling,
            inflation_exponent: j,
        };
        match self {
            // t_f ≈ 2.5 D0 / V^0.85 for low porosity [C3]; j = 6.
            CanopyType::FlatCircular => c(
                (0.75, 0.80),
                (1.7, 1.7),
                (10.0, 40.0),
                Some(DiameterPower {
                    coefficient: 2.5,
                    exponent: 0.85,
                }),
                Some(6.0),
            ),
            CanopyType::Conical => c((0.75, 0.96), (1.8, 1.8), (10.0, 30.0), None, None),
            CanopyType::ExtendedSkirt => c(
                (0.78, 0.87),
                (1.05, 1.4),
                (10.0, 15.0),
                Some(FillConstant { n: 12.0 }),
                Some(2.0),
            ),
            // n = 8 (or 0.65 λ_T[%], λ_T the total porosity).
            CanopyType::Ribbon => c(
                (0.45, 0.55),
                (1.05, 1.3),
                (0.0, 3.0),
                Some(FillConstant { n: 8.0 }),
                Some(1.0),
            ),
            CanopyType::Ringslot => c(
                (0.56, 0.65),
                (1.05, 1.05),
                (0.0, 5.0),
                Some(FillConstant { n: 14.0 }),
                Some(1.0),
            ),
            CanopyType::Ringsail => c((0.75, 0.90), (1.1, 1.1), (5.0, 10.0), None, None),
            CanopyType::DiskGapBand => c((0.52, 0.58), (1.3, 1.3), (10.0, 15.0), None, None),
            // t_f = 8.7 C_D S / V^0.9 [C3]; j = 3.
            CanopyType::Cross => c(
                (0.60, 0.85),
                (1.1, 1.2),
                (0.0, 3.0),
                Some(DragAreaPower {
                    coefficient: 8.7,
                    exponent: 0.9,
                }),
                Some(3.0),
            ),
        }
    }
}

impl fmt::Display for CanopyType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An unknown canopy type name.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown canopy type '{0}' (expected flat_circular, conical, extended_skirt, ribbon, \
     ringslot, ringsail, disk_gap_band or cross)"
)]
pub struct UnknownCanopyType(pub String);

impl FromStr for CanopyType {
    type Err = UnknownCanopyType;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        CanopyType::ALL
            .into_iter()
            .find(|t| t.as_str() == s.to_ascii_lowercase().replace('-', "_"))
            .ok_or_else(|| UnknownCanopyType(s.to_owned()))
    }
}

/// Nominal diameter D₀ = √(4 S₀/π) of a canopy of nominal area `area_m2`, m.
pub fn nominal_diameter_m(area_m2: f64) -> f64 {
    (4.0 * area_m2 / PI).sqrt()
}

/// Steady drag ½ ρ V² (C_D S), N.
pub fn drag_n(density_kg_m3: f64, speed_m_s: f64, drag_area_m2: f64) -> f64 {
    0.5 * density_kg_m3 * speed_m_s * speed_m_s * drag_area_m2
}

/// Terminal speed V_t = √(2 m g / (ρ Σ C_D S)), m/s.
pub fn terminal_velocity_m_s(
    mass_kg: f64,
    gravity_m_s2: f64,
    density_kg_m3: f64,
    total_drag_area_m2: f64,
) -> f64 {
    (2.0 * mass_kg * gravity_m_s2 / (density_kg_m3 * total_drag_area_m2)).sqrt()
}

/// How a canopy inflates after line stretch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Inflation {
    /// The full drag area acts at once.
    Instant,
    /// Knacke: (C_D S)(t) = (C_D S)₀ (t/t_f)^j with t_f from the filling law at the speed at
    /// line stretch, scaled by (ρ₀/ρ)^`density_exponent`.
    Knacke {
        /// Filling-time law.
        filling: FillingLaw,
        /// Inflation exponent j (> 0).
        exponent: f64,
        /// Exponent e of the altitude scaling (ρ₀/ρ)^e of the filling time (0: none; \[C3\]: 1).
        density_exponent: f64,
    },
}

impl Inflation {
    /// Filling time for a canopy of nominal diameter `d0_m` and drag area `drag_area_m2`
    /// opening at speed `speed_m_s` in air of density `density_kg_m3`, s (0 for instant).
    pub fn filling_time_s(
        &self,
        d0_m: f64,
        drag_area_m2: f64,
        speed_m_s: f64,
        density_kg_m3: f64,
    ) -> f64 {
        match *self {
            Inflation::Instant => 0.0,
            Inflation::Knacke {
                filling,
                density_exponent,
                ..
            } => {
                let t = filling.time_s(d0_m, drag_area_m2, speed_m_s);
                if density_exponent == 0.0 {
                    t
                } else {
                    t * (SEA_LEVEL_DENSITY_KG_M3 / density_kg_m3.max(1e-12)).powf(density_exponent)
                }
            }
        }
    }

    /// Inflation exponent j (0 for instant).
    pub fn exponent(&self) -> f64 {
        match *self {
            Inflation::Instant => 0.0,
            Inflation::Knacke { exponent, .. } => exponent,
        }
    }
}

/// Drag-area fraction (t/t_f)^j, clamped to [0, 1] (1 for t ≥ t_f or t_f ≤ 0).
pub fn growth_fraction(time_since_stretch_s: f64, filling_time_s: f64, exponent: f64) -> f64 {
    if filling_time_s <= 0.0 || time_since_stretch_s >= filling_time_s {
        1.0
    } else if time_since_stretch_s <= 0.0 {
        0.0
    } else {
        (time_since_stretch_s / filling_time_s).powf(exponent)
    }
}

/// d/dt of [`growth_fraction`], 1/s.
pub fn growth_rate_1_s(time_since_stretch_s: f64, filling_time_s: f64, exponent: f64) -> f64 {
    if filling_time_s <= 0.0
        || time_since_stretch_s >= filling_time_s
        || time_since_stretch_s <= 0.0
    {
        0.0
    } else {
        let tau = time_since_stretch_s / filling_time_s;
        exponent * tau.powf(exponent - 1.0) / filling_time_s
    }
}

/// Inputs of Pflanz's opening-load method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PflanzInput {
    /// Suspended mass m, kg.
    pub mass_kg: f64,
    /// Air density ρ (constant during the opening), kg/m³.
    pub density_kg_m3: f64,
    /// Steady drag area (C_D S)₀, m².
    pub drag_area_m2: f64,
    /// Speed at line stretch V_s, m/s.
    pub speed_m_s: f64,
    /// Filling time t_f, s.
    pub filling_time_s: f64,
    /// Inflation exponent j (> 0).
    pub exponent: f64,
    /// Opening-force coefficient at infinite mass C_x (≥ 1; 1 means no over-inflation).
    pub opening_force_coefficient: f64,
}

/// Pflanz's closed-form opening load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PflanzResult {
    /// Ballistic mass ratio A = 2 m / (ρ (C_D S)₀ V_s t_f).
    pub mass_ratio: f64,
    /// Limiting mass ratio A_lx = (j+2)/(j(j+1)) C_x^((j+1)/j).
    pub limit_mass_ratio: f64,
    /// Opening-load factor C_k = F_peak / (q_s (C_D S)₀).
    pub load_factor: f64,
    /// Peak force F_peak, N.
    pub peak_force_n: f64,
    /// Time of the peak after line stretch, s.
    pub peak_time_s: f64,
    /// Speed at the peak, m/s.
    pub peak_speed_m_s: f64,
}

/// Pflanz's closed form (`docs/references.md` §5; derivation in the module header). Assumes a
/// horizontal deployment without gravity, constant density and a point mass.
pub fn pflanz(input: &PflanzInput) -> PflanzResult {
    let j = input.exponent;
    let cx = input.opening_force_coefficient;
    let q_s = 0.5 * input.density_kg_m3 * input.speed_m_s * input.speed_m_s;
    let a = 2.0 * input.mass_kg
        / (input.density_kg_m3 * input.drag_area_m2 * input.speed_m_s * input.filling_time_s);
    let cx_pow = cx.powf((j + 1.0) / j);
    let a_lx = (j + 2.0) / (j * (j + 1.0)) * cx_pow;
    let (c_k, tau) = if a < a_lx {
        let base = j * (j + 1.0) * a / (j + 2.0);
        let ck = ((j + 2.0) / (2.0 * (j + 1.0))).powi(2) * base.powf(j / (j + 1.0));
        (ck, base.powf(1.0 / (j + 1.0)))
    } else {
        let ck = cx * (1.0 + cx_pow / (a * (j + 1.0))).powi(-2);
        (ck, cx.powf(1.0 / j))
    };
    let speed_ratio = 1.0 / (1.0 + tau.powf(j + 1.0) / (a * (j + 1.0)));
    PflanzResult {
        mass_ratio: a,
        limit_mass_ratio: a_lx,
        load_factor: c_k,
        peak_force_n: c_k * q_s * input.drag_area_m2,
        peak_time_s: tau * input.filling_time_s,
        peak_speed_m_s: speed_ratio * input.speed_m_s,
    }
}

/// A reefed first stage: the canopy opens to a reduced drag area, held until a line cutter
/// fires, then inflates to its full drag area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reefing {
    /// Reefed drag area (C_D S)_r, m² (rough rule (C_D S)_r/(C_D S)₀ ~ τ² for a reefing ratio
    /// τ = D_r/D₀ ≲ 0.3; use Knacke's curves).
    pub drag_area_m2: f64,
    /// Cutter time after line stretch, s.
    pub cutter_time_s: f64,
}

/// RocketPy's added-mass coefficient versus porosity λ,
/// k = 1.068 (1 − 1.465 λ − 0.25975 λ² + 1.2626 λ³) \[C4\]. It includes the air inside the
/// cup, which is why it exceeds Lamb's ½ of a sphere at λ = 0.
pub fn rocketpy_added_mass_coefficient(porosity: f64) -> f64 {
    let l = porosity;
    1.068 * (1.0 - 1.465 * l - 0.25975 * l * l + 1.2626 * l * l * l)
}

/// Lamb's added-mass coefficient k = α₀/(2 − α₀) of a spheroid moving along its symmetry
/// axis, with axial semi-axis `axial_m` and equatorial radius `radial_m` (Lamb,
/// *Hydrodynamics* §373). Added mass = k ρ (4/3) π radial² axial. k = ½ for a sphere; → 0 for
/// a long needle; k V → (8/3) radial³ for a flat disk.
///
/// α₀: prolate (e² = 1 − radial²/axial²): 2(1−e²)/e³ (½ ln((1+e)/(1−e)) − e);
/// oblate (e² = 1 − axial²/radial²): (2/e²)(1 − √(1−e²) asin(e)/e).
pub fn lamb_axial_coefficient(axial_m: f64, radial_m: f64) -> f64 {
    let alpha0 = lamb_alpha0(axial_m, radial_m);
    alpha0 / (2.0 - alpha0)
}

/// Lamb's α₀ for a spheroid moving along its axis (see [`lamb_axial_coefficient`]).
fn lamb_alpha0(axial_m: f64, radial_m: f64) -> f64 {
    let r = radial_m / axial_m;
    if (r - 1.0).abs() < 1e-4 {
        // Series about the sphere (both branches agree): α₀ ≈ 2/3 + (8/15)(r − 1), error
        // O((r − 1)²) < 1e-7 here; avoids the 0/0 of the closed forms at e → 0.
        return 2.0 / 3.0 + 8.0 / 15.0 * (r - 1.0);
    }
    if r < 1.0 {
        let e2 = 1.0 - r * r;
        let e = e2.sqrt();
        2.0 * (1.0 - e2) / (e2 * e) * (0.5 * ((1.0 + e) / (1.0 - e)).ln() - e)
    } else {
        let e2 = 1.0 - 1.0 / (r * r);
        let e = e2.sqrt();
        2.0 / e2 * (1.0 - (1.0 - e2).sqrt() * e.asin() / e)
    }
}

/// Volume of the canopy's air ellipsoid (4/3) π R_p² h_p, m³.
pub fn canopy_volume_m3(radius_m: f64, height_m: f64) -> f64 {
    4.0 / 3.0 * PI * radius_m * radius_m * height_m
}

/// Added mass of the canopy air.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AddedMass {
    /// Not modelled.
    None,
    /// m_a = k ρ V_c at full inflation, V_c the canopy's air volume; during inflation
    /// m_a scales with the drag-area fraction to the power 3/2 (volume ∝ radius³).
    Coefficient {
        /// Coefficient k.
        coefficient: f64,
        /// Canopy air volume V_c at full inflation, m³.
        volume_m3: f64,
    },
}

impl AddedMass {
    /// Added mass at full inflation in air of density `density_kg_m3`, kg.
    pub fn full_kg(&self, density_kg_m3: f64) -> f64 {
        match *self {
            AddedMass::None => 0.0,
            AddedMass::Coefficient {
                coefficient,
                volume_m3,
            } => coefficient * density_kg_m3 * volume_m3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    /// Brute-force maximum of τ^j (V/V_s)² over τ ∈ [0, τ_end] for the Pflanz motion.
    fn brute_force_peak(a: f64, j: f64, tau_end: f64) -> (f64, f64) {
        let n = 200_000;
        let mut best = (0.0, 0.0);
        for i in 0..=n {
            let tau = tau_end * i as f64 / n as f64;
            let v = 1.0 / (1.0 + tau.powf(j + 1.0) / (a * (j + 1.0)));
            let f = tau.powf(j) * v * v;
            if f > best.0 {
                best = (f, tau);
            }
        }
        best
    }

    #[test]
    fn pflanz_closed_form_is_the_peak_of_the_analytic_opening() {
        for &j in &[1.0, 2.0, 6.0] {
            for &cx in &[1.0, 1.3, 1.7] {
                for &a in &[0.05, 0.3, 1.0, 3.0, 30.0] {
                    // Choose physical inputs giving this A.
                    let (rho, cds, vs) = (0.8, 40.0, 50.0);
                    let tf = 2.0;
                    let m = a * rho * cds * vs * tf / 2.0;
                    let r = pflanz(&PflanzInput {
                        mass_kg: m,
                        density_kg_m3: rho,
                        drag_area_m2: cds,
                        speed_m_s: vs,
                        filling_time_s: tf,
                        exponent: j,
                        opening_force_coefficient: cx,
                    });
                    assert!(close(r.mass_ratio, a, 1e-12));
                    let (f, tau) = brute_force_peak(a, j, cx.powf(1.0 / j));
                    assert!(
                        close(r.load_factor, f, 1e-6),
                        "j {j} cx {cx} A {a}: {} vs {f}",
                        r.load_factor
                    );
                    assert!((r.peak_time_s / tf - tau).abs() < 1e-4);
                    let q = 0.5 * rho * vs * vs;
                    assert!(close(r.peak_force_n, r.load_factor * q * cds, 1e-14));
                }
            }
        }
    }

    #[test]
    fn pflanz_infinite_mass_gives_the_opening_force_coefficient() {
        let r = pflanz(&PflanzInput {
            mass_kg: 1e12,
            density_kg_m3: 1.0,
            drag_area_m2: 10.0,
            speed_m_s: 50.0,
            filling_time_s: 1.0,
            exponent: 2.0,
            opening_force_coefficient: 1.4,
        });
        assert!(close(r.load_factor, 1.4, 1e-6));
        assert!(close(r.peak_speed_m_s, 50.0, 1e-6));
    }

    #[test]
    fn lamb_sphere_added_mass_coefficient_is_one_half() {
        assert!((lamb_axial_coefficient(1.0, 1.0) - 0.5).abs() < 1e-12);
        // Both closed-form branches approach ½ continuously.
        assert!((lamb_axial_coefficient(1.0, 1.001) - 0.5).abs() < 1e-3);
        assert!((lamb_axial_coefficient(1.0, 0.999) - 0.5).abs() < 1e-3);
        assert!(
            (lamb_axial_coefficient(1.0, 1.0 + 2e-4) - lamb_axial_coefficient(1.0, 1.0 + 5e-5))
                .abs()
                < 1e-4
        );
        // The pitfall: α₀ (2 − α₀) would give 8/9.
        let a0 = lamb_alpha0(1.0, 1.0);
        assert!((a0 * (2.0 - a0) - 8.0 / 9.0).abs() < 1e-12);
    }

    #[test]
    fn lamb_prolate_spheroids_match_lambs_table() {
        // Lamb, Hydrodynamics §373 table of k1 for prolate spheroids (a/b, k1).
        for &(ratio, k1) in &[(1.50, 0.305), (2.00, 0.209), (2.99, 0.122), (3.99, 0.082)] {
            let k = lamb_axial_coefficient(ratio, 1.0);
            assert!((k - k1).abs() < 1.5e-3, "a/b = {ratio}: {k} vs {k1}");
        }
        assert!(lamb_axial_coefficient(1000.0, 1.0) < 1e-4);
    }

    #[test]
    fn lamb_thin_disk_added_mass_is_eight_thirds_radius_cubed() {
        let b = 2.0;
        let a = 1e-6;
        let ma = lamb_axial_coefficient(a, b) * canopy_volume_m3(b, a);
        assert!(close(ma, 8.0 / 3.0 * b * b * b, 1e-4), "{ma}");
    }

    #[test]
    fn rocketpy_coefficient_at_zero_porosity() {
        assert!((rocketpy_added_mass_coefficient(0.0) - 1.068).abs() < 1e-15);
        assert!(rocketpy_added_mass_coefficient(0.2) < 1.068);
    }

    #[test]
    fn knacke_filling_time_and_growth() {
        let ribbon = CanopyType::Ribbon.constants();
        let inf = Inflation::Knacke {
            filling: ribbon.filling.unwrap(),
            exponent: ribbon.inflation_exponent.unwrap(),
            density_exponent: 0.0,
        };
        let d0 = nominal_diameter_m(4.0);
        assert!(close(d0, 2.256758, 1e-6));
        assert!(close(
            inf.filling_time_s(d0, 2.2, 135.0, 0.66),
            8.0 * d0 / 135.0,
            1e-14
        ));
        let scaled = Inflation::Knacke {
            filling: FillingLaw::FillConstant { n: 8.0 },
            exponent: 1.0,
            density_exponent: 1.0,
        };
        assert!(close(
            scaled.filling_time_s(d0, 2.2, 135.0, 0.6125),
            2.0 * 8.0 * d0 / 135.0,
            1e-14
        ));
        assert!(close(growth_fraction(0.5, 2.0, 2.0), 0.0625, 1e-14));
        assert!((growth_fraction(3.0, 2.0, 2.0) - 1.0).abs() < 1e-15);
        assert!(growth_fraction(-1.0, 2.0, 2.0).abs() < 1e-15);
        // d/dt by central difference.
        let (t, tf, j) = (0.7, 2.0, 6.0);
        let h = 1e-6;
        let fd = (growth_fraction(t + h, tf, j) - growth_fraction(t - h, tf, j)) / (2.0 * h);
        assert!(close(growth_rate_1_s(t, tf, j), fd, 1e-6));
    }

    #[test]
    fn terminal_velocity_of_the_papers_drag_chute() {
        // docs/references.md §1: 215 kg, C_D S = 0.55·4 + 0.5·0.785, ρ(4.5 km) = 0.77704 → 45.8 m/s.
        let v = terminal_velocity_m_s(215.0, 9.80665, 0.77704, 0.55 * 4.0 + 0.5 * 0.785);
        assert!((v - 45.8).abs() < 0.05, "{v}");
        let d = drag_n(0.77704, v, 0.55 * 4.0 + 0.5 * 0.785);
        assert!(close(d, 215.0 * 9.80665, 1e-12));
    }

    #[test]
    fn canopy_names_round_trip() {
        for t in CanopyType::ALL {
            assert_eq!(t.as_str().parse::<CanopyType>(), Ok(t));
            let c = t.constants();
            assert!(c.drag_coefficient.0 <= c.drag_coefficient.1);
            assert!(c.nominal_opening_force_coefficient() >= 1.0);
        }
        assert!("Disk-Gap-Band".parse::<CanopyType>().is_ok());
        assert!("balloon".parse::<CanopyType>().is_err());
    }
}
