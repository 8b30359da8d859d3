//! U.S. Standard Atmosphere 1976 (COESA, NASA-TM-X-74335), −5 to 1000 km geometric altitude.
//!
//! Input is the geometric altitude Z (m). Everything below follows docs/references.md §2; the
//! references there are \[A1\] (PDAS atmos76 / bigtables, Carmichael & Pietrobon) and \[A2\]
//! (poliastro `coesa76`).
//!
//! **0-86 km (the standard's layer equations).** Geopotential altitude
//! H = r₀ Z/(r₀ + Z) with r₀ = 6356.766 km. Seven layers b = 0…6 with base H_b, lapse rate
//! L_b and base molecular-scale temperature T_b:
//!
//! - T_M = T_b + L_b (H − H_b)
//! - P = P_b (T_b/T_M)^(GMR/L_b) for L_b ≠ 0, P = P_b exp(−GMR (H − H_b)/T_b) for L_b = 0,
//!   with GMR = g₀M₀/R* = 34.163195 K/km'
//! - ρ = P M₀/(R* T_M)
//! - kinetic temperature T = T_M · M/M₀; M/M₀ = 1 below 80 km and falls to 0.999579 at 86 km
//!   (the standard's Table 8, interpolated linearly in Z between its 0.5 km rows)
//! - a = √(γ R* T/M) = √(γ R T_M), γ = 1.4
//! - μ = β_S T^1.5/(T + S) (Sutherland, kinetic T), β_S = 1.458e-6 kg/(m s K^½), S = 110.4 K
//!
//! The base pressures P_b are precomputed (constants below, checked against the chain by a
//! unit test); layer 0 extends down to −5 km as in the standard.
//!
//! **86-1000 km.** Kinetic temperature from the standard's four formulas (isothermal to
//! 91 km, elliptical 91-110 km, linear 110-120 km, exponential approach to T∞ = 1000 K above
//! 120 km). Pressure and density by cubic-Hermite interpolation of ln p and ln ρ on the node
//! table of \[A1\] (option (a) of docs/references.md §2): the node values are reproduced exactly, between
//! nodes the error is ≤ 0.7 % (see docs/validation.md). The 86 km node takes the exact value of
//! the layer equations (it differs from the rounded table value by 1.2e-6 in p and 2.6e-5 in
//! ρ) so that p and ρ are continuous at 86 km.
//!
//! **Extension above 86 km (not part of the standard).** The standard tabulates sound speed
//! and viscosity only to 86 km. sarasim needs Mach and Reynolds numbers at 100 km and above,
//! so it extends them:
//! - a = √(γ p/ρ) with γ = 1.4 held constant. p/ρ = R* T/M carries the real mean molecular
//!   weight of the standard (M falls from 28.95 at 86 km to ≈ 4 at 1000 km), so this is the
//!   standard's own definition of a with only γ frozen. It equals √(γ R T_M) below 86 km and
//!   is continuous there.
//! - μ from Sutherland's law with the kinetic temperature.
//!
//! **Mean free path** (the standard's definition, valid at all altitudes):
//! λ = 1/(√2 π σ² n) with n = N_A p/(R* T), σ = 3.65e-10 m, N_A = 6.022169e26 /kmol.
//!
//! **Out of range.** Below −5 km the −5 km state is returned (clamp). Above 1000 km ln p and
//! ln ρ continue linearly with the 1000 km node slopes, T follows the standard's formula
//! (→ 1000 K), a is held at its 1000 km value; at +∞ p = ρ = 0 and λ = ∞. A NaN altitude gives
//! NaN in every field. Nothing here panics.
//!
//! Units: SI at the interface (m, Pa, kg/m³, K, m/s, Pa s); km and km' inside, because the
//! standard's constants are per km.

use super::{Atmosphere, AtmosphereState};

/// Standard gravity g₀, m/s².
pub const G0_M_S2: f64 = 9.80665;
/// Universal gas constant of the standard, R*, J/(kmol K).
pub const R_STAR_J_KMOL_K: f64 = 8314.32;
/// Sea-level mean molecular weight M₀, kg/kmol.
pub const M0_KG_KMOL: f64 = 28.9644;
/// Specific gas constant of air R = R*/M₀, J/(kg K).
pub const R_AIR_J_KG_K: f64 = R_STAR_J_KMOL_K / M0_KG_KMOL;
/// GMR = g₀M₀/R*, K per km of geopotential altitude.
pub const GMR_K_KM: f64 = G0_M_S2 * M0_KG_KMOL / R_STAR_J_KMOL_K * 1000.0;
/// Earth radius used for the geopotential altitude, r₀, km.
pub const R0_KM: f64 = 6356.766;
/// Ratio of specific heats γ.
pub const GAMMA: f64 = 1.4;
/// Sutherland constant β_S, kg/(m s K^½).
pub const SUTHERLAND_BETA: f64 = 1.458e-6;
/// Sutherland temperature S, K.
pub const SUTHERLAND_S_K: f64 = 110.4;
/// Avogadro's number of the standard, 1/kmol.
pub const AVOGADRO_1_KMOL: f64 = 6.022169e26;
/// Effective collision diameter of air molecules σ, m.
pub const COLLISION_DIAMETER_M: f64 = 3.65e-10;

/// Lowest geometric altitude of the standard, m (layer 0 extended down).
pub const MIN_ALTITUDE_M: f64 = -5000.0;
/// Highest geometric altitude of the standard, m.
pub const MAX_ALTITUDE_M: f64 = 1_000_000.0;

/// Geometric altitude of the top of the layer equations, km.
const Z_86_KM: f64 = 86.0;

/// Layer bases H_b, km'. Layer 7 (84.852 km' = 86 km geometric) is the top of the last layer.
const H_B: [f64; 8] = [0.0, 11.0, 20.0, 32.0, 47.0, 51.0, 71.0, 84.852];
/// Lapse rates L_b, K/km'.
const L_B: [f64; 7] = [-6.5, 0.0, 1.0, 2.8, 0.0, -2.8, -2.0];
/// Base molecular-scale temperatures T_b, K.
const T_B: [f64; 8] = [
    288.15, 216.65, 216.65, 228.65, 270.65, 270.65, 214.65, 186.946,
];
/// Base pressures P_b, Pa, from the chain of layer equations starting at 101325 Pa
/// (recomputed and compared by `base_pressures_follow_from_the_layer_chain`; they agree with
/// the standard's published 22632.06, 5474.889, 868.0187, 110.9063, 66.93887, 3.956420,
/// 0.3733836 Pa).
const P_B: [f64; 8] = [
    101_325.0,
    22_632.063_973_462_92,
    5_474.888_669_677_776,
    868.018_684_755_228_3,
    110.906_305_554_965_97,
    66.938_873_118_687_31,
    3.956_420_428_040_728,
    0.373_383_589_976_215_5,
];
/// GMR/L_b, the pressure exponent of each gradient layer (0 where L_b = 0, unused there).
const EXPONENT: [f64; 7] = [
    GMR_K_KM / L_B[0],
    0.0,
    GMR_K_KM / L_B[2],
    GMR_K_KM / L_B[3],
    0.0,
    GMR_K_KM / L_B[5],
    GMR_K_KM / L_B[6],
];

/// Molecular-weight ratio M/M₀ from 80 to 86 km geometric in steps of 0.5 km
/// (the standard's Table 8).
const M_RATIO: [f64; 13] = [
    1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870, 0.999829, 0.999786,
    0.999741, 0.999694, 0.999641, 0.999579,
];

/// Kinetic temperature from 86 to 91 km, K.
const T_86_91_K: f64 = 186.8673;
/// Elliptical segment 91-110 km: T = T_C + A √(1 − ((Z − 91)/a)²).
const T_C_K: f64 = 263.1905;
const ELLIPSE_A_K: f64 = -76.3232;
const ELLIPSE_A_KM: f64 = 19.9429;
/// Linear segment 110-120 km: T = 240 + 12 (Z − 110).
const T_110_K: f64 = 240.0;
const L_110_K_KM: f64 = 12.0;
/// Exponential segment above 120 km: T = T∞ − (T∞ − T₁₂₀) exp(−λ ξ).
const T_INF_K: f64 = 1000.0;
const T_120_K: f64 = 360.0;
const LAMBDA_T_1_KM: f64 = 0.01875;

/// One row of the node table above 86 km (\[A1\], docs/references.md §2).
#[derive(Clone, Copy, Debug)]
struct Node {
    /// Geometric altitude, km.
    z_km: f64,
    /// Tabulated pressure, Pa (documentation and tests; the hot path uses `ln_p`).
    #[cfg_attr(not(test), allow(dead_code))]
    p_pa: f64,
    /// Tabulated density, kg/m³ (documentation and tests; the hot path uses `ln_rho`).
    #[cfg_attr(not(test), allow(dead_code))]
    rho_kg_m3: f64,
    /// d ln p/dZ, 1/km.
    dlnp_dz_1_km: f64,
    /// d ln ρ/dZ, 1/km.
    dlnrho_dz_1_km: f64,
    /// ln p (p in Pa), precomputed.
    ln_p: f64,
    /// ln ρ (ρ in kg/m³), precomputed.
    ln_rho: f64,
}

/// The node table. `ln_p`/`ln_rho` are the natural logs of `p_pa`/`rho_kg_m3` (checked by
/// `log_columns_match_the_node_values`), except at 86 km where they are the logs of the
/// exact layer-equation values p = 0.373380 Pa and ρ = 6.95782e-6 kg/m³ (continuity).
#[rustfmt::skip]
const NODES: [Node; 25] = [
    Node { z_km: 86.0, p_pa: 3.7338e-01, rho_kg_m3: 6.9580e-06, dlnp_dz_1_km: -0.174061, dlnrho_dz_1_km: -0.172421, ln_p: -0.985_157_374_280_852_5, ln_rho: -11.875_643_807_606_9 },
    Node { z_km: 93.0, p_pa: 1.0801e-01, rho_kg_m3: 1.9992e-06, dlnp_dz_1_km: -0.177924, dlnrho_dz_1_km: -0.182258, ln_p: -2.225_531_463_551_754_5, ln_rho: -13.122_763_457_425_668 },
    Node { z_km: 100.0, p_pa: 3.2012e-02, rho_kg_m3: 5.6044e-07, dlnp_dz_1_km: -0.167029, dlnrho_dz_1_km: -0.17809, ln_p: -3.441_644_446_477_337_5, ln_rho: -14.394_543_647_443_381 },
    Node { z_km: 107.0, p_pa: 1.0752e-02, rho_kg_m3: 1.6427e-07, dlnp_dz_1_km: -0.142755, dlnrho_dz_1_km: -0.176372, ln_p: -4.532_663_495_201_343, ln_rho: -15.621_754_421_393_304 },
    Node { z_km: 114.0, p_pa: 4.4474e-03, rho_kg_m3: 4.9747e-08, dlnp_dz_1_km: -0.107859, dlnrho_dz_1_km: -0.154322, ln_p: -5.415_435_623_218_943, ln_rho: -16.816_315_676_667_557 },
    Node { z_km: 121.0, p_pa: 2.3401e-03, rho_kg_m3: 1.9772e-08, dlnp_dz_1_km: -0.079322, dlnrho_dz_1_km: -0.11375, ln_p: -6.057_561_615_482_908, ln_rho: -17.738_999_041_501_7 },
    Node { z_km: 128.0, p_pa: 1.4182e-03, rho_kg_m3: 9.7167e-09, dlnp_dz_1_km: -0.064664, dlnrho_dz_1_km: -0.090582, ln_p: -6.558_366_817_094_377, ln_rho: -18.449_419_782_292_17 },
    Node { z_km: 135.0, p_pa: 9.3569e-04, rho_kg_m3: 5.4647e-09, dlnp_dz_1_km: -0.054879, dlnrho_dz_1_km: -0.075033, ln_p: -6.974_226_332_925_579, ln_rho: -19.024_956_611_609_678 },
    Node { z_km: 142.0, p_pa: 6.5294e-04, rho_kg_m3: 3.3577e-09, dlnp_dz_1_km: -0.04826, dlnrho_dz_1_km: -0.064679, ln_p: -7.334_025_316_523_49, ln_rho: -19.512_009_621_174_215 },
    Node { z_km: 150.0, p_pa: 4.5422e-04, rho_kg_m3: 2.0752e-09, dlnp_dz_1_km: -0.042767, dlnrho_dz_1_km: -0.056067, ln_p: -7.696_928_895_796_827, ln_rho: -19.993_208_302_366_37 },
    Node { z_km: 160.0, p_pa: 3.0394e-04, rho_kg_m3: 1.2336e-09, dlnp_dz_1_km: -0.037854, dlnrho_dz_1_km: -0.048461, ln_p: -8.098_680_244_458_816, ln_rho: -20.513_329_113_119_482 },
    Node { z_km: 170.0, p_pa: 2.1210e-04, rho_kg_m3: 7.8155e-10, dlnp_dz_1_km: -0.03427, dlnrho_dz_1_km: -0.043042, ln_p: -8.458_452_696_393_637, ln_rho: -20.969_741_988_587_067 },
    Node { z_km: 180.0, p_pa: 1.5272e-04, rho_kg_m3: 5.1940e-10, dlnp_dz_1_km: -0.031543, dlnrho_dz_1_km: -0.038869, ln_p: -8.786_904_378_546_781, ln_rho: -21.378_346_816_699_9 },
    Node { z_km: 190.0, p_pa: 1.1265e-04, rho_kg_m3: 3.5807e-10, dlnp_dz_1_km: -0.029384, dlnrho_dz_1_km: -0.035648, ln_p: -9.091_224_891_086_021, ln_rho: -21.750_292_617_915_232 },
    Node { z_km: 200.0, p_pa: 8.4736e-05, rho_kg_m3: 2.5407e-10, dlnp_dz_1_km: -0.027632, dlnrho_dz_1_km: -0.033063, ln_p: -9.375_970_017_089_786, ln_rho: -22.093_411_296_326_93 },
    Node { z_km: 220.0, p_pa: 5.0150e-05, rho_kg_m3: 1.3671e-10, dlnp_dz_1_km: -0.02498, dlnrho_dz_1_km: -0.029164, ln_p: -9.900_492_043_556_33, ln_rho: -22.713_159_221_984_647 },
    Node { z_km: 260.0, p_pa: 1.9894e-05, rho_kg_m3: 4.7420e-11, dlnp_dz_1_km: -0.021559, dlnrho_dz_1_km: -0.02422, ln_p: -10.825_092_379_234_052, ln_rho: -23.771_977_035_291_29 },
    Node { z_km: 300.0, p_pa: 8.7704e-06, rho_kg_m3: 1.9159e-11, dlnp_dz_1_km: -0.019557, dlnrho_dz_1_km: -0.021336, ln_p: -11.644_128_142_586_08, ln_rho: -24.678_248_536_814_692 },
    Node { z_km: 400.0, p_pa: 1.4518e-06, rho_kg_m3: 2.8028e-12, dlnp_dz_1_km: -0.016735, dlnrho_dz_1_km: -0.017686, ln_p: -13.442_706_392_095_67, ln_rho: -26.600_402_198_414_308 },
    Node { z_km: 500.0, p_pa: 3.0235e-07, rho_kg_m3: 5.2148e-13, dlnp_dz_1_km: -0.01453, dlnrho_dz_1_km: -0.016035, ln_p: -15.011_680_550_227_188, ln_rho: -28.282_105_472_116_108 },
    Node { z_km: 600.0, p_pa: 8.2130e-08, rho_kg_m3: 1.1367e-13, dlnp_dz_1_km: -0.011314, dlnrho_dz_1_km: -0.014327, ln_p: -16.314_962_479_194_31, ln_rho: -29.805_476_881_212_066 },
    Node { z_km: 700.0, p_pa: 3.1908e-08, rho_kg_m3: 3.0699e-14, dlnp_dz_1_km: -0.007677, dlnrho_dz_1_km: -0.011631, ln_p: -17.260_409_074_897_527, ln_rho: -31.114_546_314_137_957 },
    Node { z_km: 800.0, p_pa: 1.7036e-08, rho_kg_m3: 1.1358e-14, dlnp_dz_1_km: -0.005169, dlnrho_dz_1_km: -0.008248, ln_p: -17.887_937_084_885_444, ln_rho: -32.108_854_053_455_445 },
    Node { z_km: 900.0, p_pa: 1.0873e-08, rho_kg_m3: 5.7587e-15, dlnp_dz_1_km: -0.003944, dlnrho_dz_1_km: -0.00558, ln_p: -18.336_983_184_930_798, ln_rho: -32.788_064_640_120_155 },
    Node { z_km: 1000.0, p_pa: 7.5138e-09, rho_kg_m3: 3.5611e-15, dlnp_dz_1_km: -0.003612, dlnrho_dz_1_km: -0.004227, ln_p: -18.706_524_507_130_506, ln_rho: -33.268_706_909_009_9 },
];

/// U.S. Standard Atmosphere 1976, −5 to 1000 km (see the module documentation).
///
/// A unit struct: all tables are compile-time constants, so construction is free.
///
/// ```
/// use sarasim::atmosphere::{Atmosphere, Us1976};
/// let air = Us1976::new().at(11_000.0);
/// assert!((air.temperature_k - 216.774).abs() < 1e-3); // H = 10.981 km', not 11
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Us1976;

impl Us1976 {
    /// The standard atmosphere (no parameters).
    pub const fn new() -> Self {
        Us1976
    }
}

/// Geopotential altitude H = r₀ Z/(r₀ + Z) for a geometric altitude Z, both in m.
pub fn geopotential_altitude_m(altitude_m: f64) -> f64 {
    let r0_m = R0_KM * 1000.0;
    r0_m * altitude_m / (r0_m + altitude_m)
}

/// Sutherland's law μ = β_S T^1.5/(T + S), Pa s.
#[inline]
pub fn sutherland_viscosity_pa_s(temperature_k: f64) -> f64 {
    SUTHERLAND_BETA * temperature_k * temperature_k.sqrt() / (temperature_k + SUTHERLAND_S_K)
}

/// Mean free path λ = R* T/(√2 π σ² N_A p), m (the standard's definition).
#[inline]
pub fn mean_free_path_m(pressure_pa: f64, temperature_k: f64) -> f64 {
    const K: f64 = std::f64::consts::SQRT_2
        * std::f64::consts::PI
        * COLLISION_DIAMETER_M
        * COLLISION_DIAMETER_M
        * AVOGADRO_1_KMOL;
    R_STAR_J_KMOL_K * temperature_k / (K * pressure_pa)
}

/// Layer index b (0…6) for a geopotential altitude in km' (branch-free count).
#[inline]
fn layer_index(h_km: f64) -> usize {
    (h_km >= H_B[1]) as usize
        + (h_km >= H_B[2]) as usize
        + (h_km >= H_B[3]) as usize
        + (h_km >= H_B[4]) as usize
        + (h_km >= H_B[5]) as usize
        + (h_km >= H_B[6]) as usize
}

/// Molecular-scale temperature T_M (K) and pressure (Pa) for a geometric altitude in km within
/// [−5, 86]: from the pressure table below 84.75 km' ([`PressureTable`], within 1e-13 of the
/// layer equations), from the layer equations themselves above.
#[inline]
fn lower_tm_p(z_km: f64) -> (f64, f64) {
    let h_km = R0_KM * z_km / (R0_KM + z_km);
    let x = (h_km - TABLE_H0_KM) * CELLS_PER_KM;
    if x >= 0.0 && x < TABLE_CELLS as f64 {
        let i = x as usize;
        let u = x - i as f64;
        let c = &pressure_table().0[i];
        let p = c[0] + u * (c[1] + u * (c[2] + u * (c[3] + u * (c[4] + u * c[5]))));
        (c[6] + u * c[7], p)
    } else {
        layer_tm_p(h_km)
    }
}

/// T_M (K) and pressure (Pa) from the standard's layer equations at a geopotential altitude
/// in km' within [−5, 84.852] (the exact formulas; two transcendental calls).
#[inline]
fn layer_tm_p(h_km: f64) -> (f64, f64) {
    let b = layer_index(h_km);
    let dh = h_km - H_B[b];
    let tb = T_B[b];
    if L_B[b] == 0.0 {
        (tb, P_B[b] * (-GMR_K_KM * dh / tb).exp())
    } else {
        let tm = tb + L_B[b] * dh;
        // (T_b/T_M)^(GMR/L_b) as exp(GMR/L_b · ln(T_b/T_M)): the same number to a few ulp,
        // about a fifth cheaper than powf
        (tm, P_B[b] * (EXPONENT[b] * (tb / tm).ln()).exp())
    }
}

/// Bottom of the pressure table, km' (below the standard's −5 km = −5.004 km').
const TABLE_H0_KM: f64 = -5.25;
/// Cells per km' of the pressure table (cells of 0.25 km', so every layer base from 0 to
/// 71 km' is a cell edge and no cell straddles a change of lapse rate).
const CELLS_PER_KM: f64 = 4.0;
/// Cells from −5.25 to 84.75 km' (the last layer base, 84.852 km', is not a cell edge; above
/// 84.75 km' the layer equations are used).
const TABLE_CELLS: usize = 360;

/// The lower atmosphere's pressure as one quintic polynomial per 0.25 km' cell of geopotential
/// altitude: the quintic Hermite interpolant of P, dP/dH = −GMR P/T_M and
/// d²P/dH² = GMR (GMR + L_b) P/T_M² at both cell ends (hydrostatic equilibrium), in monomial
/// form in u = (H − H_i)/ΔH, plus T_M = t₀ + t₁ u (exact: T_M is linear within a layer).
///
/// Why: the layer equations cost a logarithm and an exponential per call, a fifth of a
/// right-hand-side evaluation of the atmospheric phases. The interpolation error of a quintic
/// Hermite step is ΔH⁶ max|P⁽⁶⁾|/46080 ≈ (ΔH/H_s)⁶/46080 ≈ 1e-13 relative for the smallest
/// scale height H_s ≈ 5.5 km; `pressure_table_matches_the_layer_equations` checks 1e-12 on a
/// dense grid, far below the standard's own 5-6 significant digits and any integrator
/// tolerance.
struct PressureTable([[f64; 8]; TABLE_CELLS]);

fn pressure_table() -> &'static PressureTable {
    static TABLE: std::sync::LazyLock<Box<PressureTable>> =
        std::sync::LazyLock::new(|| Box::new(build_pressure_table()));
    &TABLE
}

fn build_pressure_table() -> PressureTable {
    let dh = 1.0 / CELLS_PER_KM;
    // P, ΔH·dP/dH, ΔH²·d²P/dH² at H within layer b (the cell's layer, also at its top edge)
    let ends = |h: f64, b: usize| {
        let tm = T_B[b] + L_B[b] * (h - H_B[b]);
        let p = if L_B[b] == 0.0 {
            P_B[b] * (-GMR_K_KM * (h - H_B[b]) / T_B[b]).exp()
        } else {
            P_B[b] * (T_B[b] / tm).powf(EXPONENT[b])
        };
        let d1 = -GMR_K_KM * p / tm;
        let d2 = GMR_K_KM * (GMR_K_KM + L_B[b]) * p / (tm * tm);
        (tm, p, dh * d1, dh * dh * d2)
    };
    let mut cells = [[0.0; 8]; TABLE_CELLS];
    for (i, cell) in cells.iter_mut().enumerate() {
        let h0 = TABLE_H0_KM + i as f64 * dh;
        let b = layer_index(h0);
        let (t0, f0, d0, s0) = ends(h0, b);
        let (t1, f1, d1, s1) = ends(h0 + dh, b);
        let (a0, a1, a2) = (f0, d0, 0.5 * s0);
        let big_a = f1 - a0 - a1 - a2;
        let big_b = d1 - a1 - 2.0 * a2;
        let big_c = s1 - 2.0 * a2;
        *cell = [
            a0,
            a1,
            a2,
            10.0 * big_a - 4.0 * big_b + 0.5 * big_c,
            -15.0 * big_a + 7.0 * big_b - big_c,
            6.0 * big_a - 3.0 * big_b + 0.5 * big_c,
            t0,
            t1 - t0,
        ];
    }
    PressureTable(cells)
}

/// M/M₀ at a geometric altitude in km (1 below 80 km, Table 8 linearly interpolated to 86).
#[inline]
fn molecular_weight_ratio(z_km: f64) -> f64 {
    if z_km <= 80.0 {
        return 1.0;
    }
    let x = ((z_km - 80.0) * 2.0).min(12.0);
    let i = (x as usize).min(11);
    let t = x - i as f64;
    M_RATIO[i] + t * (M_RATIO[i + 1] - M_RATIO[i])
}

/// Kinetic temperature above 86 km (Z in km), K. Valid for any Z ≥ 86, including +∞.
#[inline]
fn upper_temperature_k(z_km: f64) -> f64 {
    if z_km < 91.0 {
        T_86_91_K
    } else if z_km < 110.0 {
        let u = (z_km - 91.0) / ELLIPSE_A_KM;
        T_C_K + ELLIPSE_A_K * (1.0 - u * u).max(0.0).sqrt()
    } else if z_km < 120.0 {
        T_110_K + L_110_K_KM * (z_km - 110.0)
    } else {
        // ξ = (Z − 120)(r₀ + 120)/(r₀ + Z), written so that Z = +∞ gives a finite ξ.
        let r = R0_KM + 120.0;
        let xi = r * (1.0 - r / (R0_KM + z_km));
        T_INF_K - (T_INF_K - T_120_K) * (-LAMBDA_T_1_KM * xi).exp()
    }
}

/// Index i of the node interval [Z_i, Z_i+1] holding z_km (86 ≤ z_km ≤ 1000), branch-free.
#[inline]
fn node_interval(z_km: f64) -> usize {
    let mut i = 0;
    for node in &NODES[1..NODES.len() - 1] {
        i += (z_km >= node.z_km) as usize;
    }
    i
}

/// The cubic-Hermite step of \[A1\] on [a, b]: values fa, fb and slopes da, db at the ends.
#[inline]
fn hermite(a: f64, b: f64, fa: f64, fb: f64, da: f64, db: f64, u: f64) -> f64 {
    let h = b - a;
    let d = (fb - fa) / h;
    let t = (u - a) / h;
    let p = 1.0 - t;
    p * fa + t * fb - p * t * h * (p * (d - da) - t * (d - db))
}

/// ln p and ln ρ above 86 km (Z in km), interpolated or, above 1000 km, extrapolated.
#[inline]
fn upper_ln_p_rho(z_km: f64) -> (f64, f64) {
    let last = &NODES[NODES.len() - 1];
    if z_km > last.z_km {
        let dz = z_km - last.z_km;
        return (
            last.ln_p + last.dlnp_dz_1_km * dz,
            last.ln_rho + last.dlnrho_dz_1_km * dz,
        );
    }
    let i = node_interval(z_km);
    let (a, b) = (&NODES[i], &NODES[i + 1]);
    (
        hermite(
            a.z_km,
            b.z_km,
            a.ln_p,
            b.ln_p,
            a.dlnp_dz_1_km,
            b.dlnp_dz_1_km,
            z_km,
        ),
        hermite(
            a.z_km,
            b.z_km,
            a.ln_rho,
            b.ln_rho,
            a.dlnrho_dz_1_km,
            b.dlnrho_dz_1_km,
            z_km,
        ),
    )
}

/// ln ρ only above 86 km (the density fast path).
#[inline]
fn upper_ln_rho(z_km: f64) -> f64 {
    let last = &NODES[NODES.len() - 1];
    if z_km > last.z_km {
        return last.ln_rho + last.dlnrho_dz_1_km * (z_km - last.z_km);
    }
    let i = node_interval(z_km);
    let (a, b) = (&NODES[i], &NODES[i + 1]);
    hermite(
        a.z_km,
        b.z_km,
        a.ln_rho,
        b.ln_rho,
        a.dlnrho_dz_1_km,
        b.dlnrho_dz_1_km,
        z_km,
    )
}

/// Sound speed held above 1000 km: √(γ p/ρ) at the 1000 km node, m/s.
fn sound_speed_above_1000km_m_s() -> f64 {
    sound_speed_squared_above_1000km_m2_s2().sqrt()
}

/// The square of [`sound_speed_above_1000km_m_s`], γ p/ρ at the 1000 km node, m²/s².
fn sound_speed_squared_above_1000km_m2_s2() -> f64 {
    let last = &NODES[NODES.len() - 1];
    GAMMA * (last.ln_p - last.ln_rho).exp()
}

/// Clamp the geometric altitude to the bottom of the standard and convert to km.
/// NaN stays NaN (f64::max would turn NaN into the bound).
#[inline]
fn clamped_km(altitude_m: f64) -> f64 {
    if altitude_m < MIN_ALTITUDE_M {
        MIN_ALTITUDE_M * 1e-3
    } else {
        altitude_m * 1e-3
    }
}

impl Atmosphere for Us1976 {
    fn at(&self, altitude_m: f64) -> AtmosphereState {
        if altitude_m.is_nan() {
            return AtmosphereState::nan();
        }
        let z_km = clamped_km(altitude_m);
        let (rho, p, t, a) = if z_km <= Z_86_KM {
            let (tm, p) = lower_tm_p(z_km);
            let rho = p / (R_AIR_J_KG_K * tm);
            let t = tm * molecular_weight_ratio(z_km);
            (rho, p, t, (GAMMA * R_AIR_J_KG_K * tm).sqrt())
        } else {
            let (ln_p, ln_rho) = upper_ln_p_rho(z_km);
            let (p, rho) = (ln_p.exp(), ln_rho.exp());
            let t = upper_temperature_k(z_km);
            let a = if z_km <= NODES[NODES.len() - 1].z_km {
                (GAMMA * (ln_p - ln_rho).exp()).sqrt()
            } else {
                sound_speed_above_1000km_m_s()
            };
            (rho, p, t, a)
        };
        AtmosphereState {
            density_kg_m3: rho,
            pressure_pa: p,
            temperature_k: t,
            sound_speed_m_s: a,
            viscosity_pa_s: sutherland_viscosity_pa_s(t),
            mean_free_path_m: mean_free_path_m(p, t),
        }
    }

    /// Density and sound speed without the temperature formulas above 86 km, the viscosity and
    /// the mean free path. Bit-identical to the fields of `at(z)`.
    #[inline]
    fn density_and_sound_speed(&self, altitude_m: f64) -> (f64, f64) {
        if altitude_m.is_nan() {
            return (f64::NAN, f64::NAN);
        }
        let z_km = clamped_km(altitude_m);
        if z_km <= Z_86_KM {
            let (tm, p) = lower_tm_p(z_km);
            (p / (R_AIR_J_KG_K * tm), (GAMMA * R_AIR_J_KG_K * tm).sqrt())
        } else {
            let (ln_p, ln_rho) = upper_ln_p_rho(z_km);
            let a = if z_km <= NODES[NODES.len() - 1].z_km {
                (GAMMA * (ln_p - ln_rho).exp()).sqrt()
            } else {
                sound_speed_above_1000km_m_s()
            };
            (ln_rho.exp(), a)
        }
    }

    /// Density and the square of the sound speed: the radicands of
    /// [`Atmosphere::density_and_sound_speed`], so the square root of the second is its sound
    /// speed bit for bit.
    #[inline]
    fn density_and_sound_speed_squared(&self, altitude_m: f64) -> (f64, f64) {
        if altitude_m.is_nan() {
            return (f64::NAN, f64::NAN);
        }
        let z_km = clamped_km(altitude_m);
        if z_km <= Z_86_KM {
            let (tm, p) = lower_tm_p(z_km);
            (p / (R_AIR_J_KG_K * tm), GAMMA * R_AIR_J_KG_K * tm)
        } else {
            let (ln_p, ln_rho) = upper_ln_p_rho(z_km);
            let a2 = if z_km <= NODES[NODES.len() - 1].z_km {
                GAMMA * (ln_p - ln_rho).exp()
            } else {
                sound_speed_squared_above_1000km_m2_s2()
            };
            (ln_rho.exp(), a2)
        }
    }

    /// Density only: the layer equations or one Hermite step, no temperature formulas,
    /// viscosity or sound speed. Bit-identical to `at(z).density_kg_m3`.
    #[inline]
    fn density_kg_m3(&self, altitude_m: f64) -> f64 {
        let z_km = clamped_km(altitude_m);
        if z_km <= Z_86_KM {
            let (tm, p) = lower_tm_p(z_km);
            p / (R_AIR_J_KG_K * tm)
        } else if z_km > Z_86_KM {
            upper_ln_rho(z_km).exp()
        } else {
            f64::NAN
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    #[test]
    fn base_pressures_follow_from_the_layer_chain() {
        let mut p = 101_325.0;
        for b in 0..7 {
            assert!(rel(P_B[b], p) < 1e-13, "layer {b}: {} vs {p}", P_B[b]);
            let dh = H_B[b + 1] - H_B[b];
            let t_top = T_B[b] + L_B[b] * dh;
            assert!((t_top - T_B[b + 1]).abs() < 1e-9, "T_b chain at layer {b}");
            p = if L_B[b] == 0.0 {
                p * (-GMR_K_KM * dh / T_B[b]).exp()
            } else {
                p * (T_B[b] / t_top).powf(GMR_K_KM / L_B[b])
            };
        }
        assert!(rel(P_B[7], p) < 1e-13);
        // The standard's published base pressures (5 to 7 digits).
        let published = [
            101_325.0, 22_632.06, 5_474.889, 868.0187, 110.9063, 66.93887, 3.956420, 0.3733836,
        ];
        for (b, &pb) in published.iter().enumerate() {
            assert!(rel(P_B[b], pb) < 2e-7, "layer {b}");
        }
    }

    #[test]
    fn gmr_and_gas_constant_match_the_standard() {
        assert!((GMR_K_KM - 34.163195).abs() < 1e-6);
        assert!((R_AIR_J_KG_K - 287.0531).abs() < 1e-4);
    }

    #[test]
    fn log_columns_match_the_node_values() {
        for node in &NODES[1..] {
            assert!((node.ln_p - node.p_pa.ln()).abs() < 1e-14, "{}", node.z_km);
            assert!(
                (node.ln_rho - node.rho_kg_m3.ln()).abs() < 1e-14,
                "{}",
                node.z_km
            );
        }
        // 86 km: the exact layer-equation values, within the table's rounding.
        let (tm, p) = lower_tm_p(86.0);
        let rho = p / (R_AIR_J_KG_K * tm);
        assert!((NODES[0].ln_p - p.ln()).abs() < 1e-12);
        assert!((NODES[0].ln_rho - rho.ln()).abs() < 1e-12);
        assert!(rel(NODES[0].ln_p.exp(), NODES[0].p_pa) < 2e-6);
        assert!(rel(NODES[0].ln_rho.exp(), NODES[0].rho_kg_m3) < 3e-5);
    }

    #[test]
    fn node_table_is_ordered_and_hermite_hits_the_nodes() {
        for w in NODES.windows(2) {
            assert!(w[1].z_km > w[0].z_km);
            assert!(w[1].ln_p < w[0].ln_p && w[1].ln_rho < w[0].ln_rho);
        }
        for node in &NODES {
            let (lp, lr) = upper_ln_p_rho(node.z_km);
            assert!((lp - node.ln_p).abs() < 1e-12, "{}", node.z_km);
            assert!((lr - node.ln_rho).abs() < 1e-12, "{}", node.z_km);
        }
    }

    #[test]
    fn hermite_step_reproduces_a_cubic_exactly() {
        // f(u) = u³ − 2u² + 3: the Hermite step on [1, 4] must be exact for any cubic.
        let f = |u: f64| u * u * u - 2.0 * u * u + 3.0;
        let df = |u: f64| 3.0 * u * u - 4.0 * u;
        for k in 0..=30 {
            let u = 1.0 + 3.0 * k as f64 / 30.0;
            let h = hermite(1.0, 4.0, f(1.0), f(4.0), df(1.0), df(4.0), u);
            assert!((h - f(u)).abs() < 1e-12, "u = {u}");
        }
    }

    #[test]
    fn molecular_weight_ratio_follows_table_8() {
        assert!((molecular_weight_ratio(79.0) - 1.0).abs() < 1e-15);
        assert!((molecular_weight_ratio(80.0) - 1.0).abs() < 1e-15);
        assert!((molecular_weight_ratio(83.0) - 0.999870).abs() < 1e-12);
        assert!((molecular_weight_ratio(85.25) - 0.5 * (0.999694 + 0.999641)).abs() < 1e-12);
        assert!((molecular_weight_ratio(86.0) - 0.999579).abs() < 1e-12);
    }

    #[test]
    fn layer_index_picks_the_right_layer() {
        assert_eq!(layer_index(-4.0), 0);
        assert_eq!(layer_index(10.999), 0);
        assert_eq!(layer_index(11.0), 1);
        assert_eq!(layer_index(50.0), 4);
        assert_eq!(layer_index(84.9), 6);
    }

    #[test]
    fn pressure_table_matches_the_layer_equations() {
        // dense grid over −5..86 km geometric, including every cell edge's neighbourhood
        let mut worst_p: f64 = 0.0;
        let mut worst_t: f64 = 0.0;
        let mut z = -5.0;
        while z <= 86.0 {
            let (tm, p) = lower_tm_p(z);
            let h = R0_KM * z / (R0_KM + z);
            let (tm_x, p_x) = layer_tm_p(h);
            worst_p = worst_p.max(rel(p, p_x));
            worst_t = worst_t.max(rel(tm, tm_x));
            z += 0.000_731;
        }
        assert!(
            worst_p < 1e-12,
            "pressure: worst relative error {worst_p:e}"
        );
        assert!(worst_t < 1e-14, "T_M: worst relative error {worst_t:e}");
        // the table is continuous across its cell edges to the same accuracy
        for i in 1..TABLE_CELLS {
            let h = TABLE_H0_KM + i as f64 / CELLS_PER_KM;
            let c0 = &pressure_table().0[i - 1];
            let c1 = &pressure_table().0[i];
            let top: f64 = c0[..6].iter().sum();
            assert!(rel(top, c1[0]) < 1e-13, "cell edge at {h} km'");
        }
    }

    #[test]
    fn air_data_fast_path_is_bit_identical_to_the_full_state() {
        let atm = Us1976::new();
        let mut z = -6000.0;
        while z < 1.2e6 {
            let full = atm.at(z);
            let (rho, a) = atm.density_and_sound_speed(z);
            assert_eq!(rho.to_bits(), full.density_kg_m3.to_bits(), "ρ at {z} m");
            assert_eq!(a.to_bits(), full.sound_speed_m_s.to_bits(), "a at {z} m");
            z += 733.7;
        }
        let (rho, a) = atm.density_and_sound_speed(f64::NAN);
        assert!(rho.is_nan() && a.is_nan());
    }

    #[test]
    fn squared_sound_speed_path_roots_to_the_sound_speed_bit_for_bit() {
        use crate::atmosphere::{AtmosphereModel, Exponential};
        let models = [
            AtmosphereModel::Us1976(Us1976::new()),
            AtmosphereModel::Exponential(Exponential::paper_fit_20_80km()),
            AtmosphereModel::Vacuum,
        ];
        for atm in &models {
            let mut z = -6000.0;
            while z < 1.2e6 {
                let (rho, a) = atm.density_and_sound_speed(z);
                let (rho2, a2) = atm.density_and_sound_speed_squared(z);
                assert_eq!(rho.to_bits(), rho2.to_bits(), "ρ at {z} m ({atm:?})");
                assert_eq!(a.to_bits(), a2.sqrt().to_bits(), "a at {z} m ({atm:?})");
                z += 97.3;
            }
        }
        let (rho, a2) = Us1976::new().density_and_sound_speed_squared(f64::NAN);
        assert!(rho.is_nan() && a2.is_nan());
    }
}
