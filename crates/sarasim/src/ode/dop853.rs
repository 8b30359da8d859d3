//! Dormand-Prince 8(5,3) with step control, 7th-order dense output and event location.
//!
//! The method is Hairer's `dop853.f` (version of 25 April 1996, small corrections 4 March 2002;
//! Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., 1993,
//! §II.5 (the Dormand-Prince 8(7) pair of Prince & Dormand 1981, "High order embedded
//! Runge-Kutta formulae", J. Comput. Appl. Math. 7, 67-75, with Hairer's modified error
//! estimator) and §II.10 (the code)). The coefficients below are the published ones of
//! `dop853.f`, digit for digit; the unit tests check the row sums (Σ_j a_ij = c_i), the
//! order conditions of the 8th-order weights, those of the embedded 5th- and 3rd-order
//! estimators and of the dense-output stages.
//!
//! Step: twelve stages k1..k12 (k12 at t + h), the solution
//! y_{n+1} = y_n + h Σ b_i k_i (i = 1, 6..12). After acceptance, f(t + h, y_{n+1}) is the
//! next step's k1 (FSAL): 12 evaluations per accepted step, 11 per rejected one.
//!
//! Error estimate (`dop853.f`, HNW I §II.10): two embedded estimates, of order 5,
//! e5 = h Σ er_i k_i, and of order 3, e3 = h (Σ b_i k_i − bhh1 k1 − bhh2 k9 − bhh3 k12);
//! with sc_i = atol + rtol·max(|y_i|, |y_new_i|), s5 = Σ (e5_i/(h sc_i))², s3 likewise,
//! err = |h| · s5 / sqrt(N · (s5 + 0.01 s3)). For small h the 5th-order term dominates,
//! err ≈ |h| sqrt(s5/N) (Hairer's norm of e5), but the 3rd-order term keeps the estimate
//! honest when the step is so long that e5 is accidentally small. Accept when err ≤ 1.
//!
//! Step-size control (`dop853.f`): fac11 = err^(1/8 − 0.2 β), with β = 0 (the code's default,
//! so it is a plain I controller; err_old is still tracked for β ≠ 0), safety 0.9,
//! fac = clamp(fac11 · err_old^(−β) / 0.9, 1/6, 1/0.333), h_new = h / fac: the step ratio stays
//! in [0.333, 6]. After a rejection h_new = h / min(1/0.333, fac11/0.9) and the next accepted
//! step may not grow. err_old is the last accepted error floored at 1e-4.
//!
//! Initial step (`hinit` of `dop853.f` with iord = 8; HNW I §II.4): with sk_i = atol +
//! rtol·|y0_i|, dnf = Σ (f0_i/sk_i)², dny = Σ (y0_i/sk_i)², h0 = 0.01 sqrt(dny/dnf) (1e-6 if
//! either sum is ≤ 1e-10), h0 ≤ h_max; one explicit Euler step gives
//! der2 = sqrt(Σ ((f1_i − f0_i)/sk_i)²) / h0, der12 = max(der2, sqrt(dnf)),
//! h1 = (0.01/der12)^(1/8) (max(1e-6, 1e-3 h0) if der12 ≤ 1e-15), h = min(100 h0, h1, h_max).
//! (The sums are not divided by N, as in the Fortran; `dopri5` uses RMS norms here.)
//!
//! Dense output (`contd8` of `dop853.f`): three more stages k14..k16 at c = 0.1, 0.2, 7/9
//! (using k13 = f(t + h, y_{n+1})) give a polynomial of degree 7 in θ = (t − t_n)/h,
//! y(θ) = r0 + θ (r1 + (1−θ) (r2 + θ (r3 + (1−θ) (r4 + θ (r5 + (1−θ) (r6 + θ r7)))))),
//! through y_n and y_{n+1} with both end slopes, of order 7 (local error O(h⁸)). The three
//! stages are evaluated only for a step whose interpolant is actually used (an event crossing
//! to locate, an output time inside the step); `Stats::rhs_evaluations` counts them.
//!
//! Failures are handled as in [`super::dopri5`]: a non-finite stage derivative (including the
//! FSAL evaluation) or error estimate rejects the step and retries with a quarter of it,
//! failing with [`OdeError::NonFiniteDerivative`] only when that would go below `h_min`. A
//! non-finite derivative at one of the three dense-output stages, after all twelve stages of
//! the step were finite, cannot be retried (the step is already handed on): it ends the
//! integration with [`OdeError::NonFiniteDerivative`] at that stage. The stiffness detection
//! of `dop853.f` is not implemented.
//!
//! Integration backwards (t_end < t0) is supported: all steps are signed internally.

// The coefficients are written with the published 30 significant digits of `dop853.f`.
#![allow(clippy::excessive_precision)]

use std::cell::{Cell, OnceCell, RefCell};

use super::dopri5::{StageFailure, eval, too_small};
use super::driver::{Start, check_input, start};
use super::{Event, EventId, OdeError, Options, Output, Solution, Stats, Termination};

// Nodes (c1 = 0, c12 = c13 = 1).
const C2: f64 = 0.526001519587677318785587544488e-01;
const C3: f64 = 0.789002279381515978178381316732e-01;
const C4: f64 = 0.118350341907227396726757197510e+00;
const C5: f64 = 0.281649658092772603273242802490e+00;
const C6: f64 = 0.333333333333333333333333333333e+00;
const C7: f64 = 0.25e+00;
const C8: f64 = 0.307692307692307692307692307692e+00;
const C9: f64 = 0.651282051282051282051282051282e+00;
const C10: f64 = 0.6e+00;
const C11: f64 = 0.857142857142857142857142857142e+00;
const C14: f64 = 0.1e+00;
const C15: f64 = 0.2e+00;
const C16: f64 = 0.777777777777777777777777777778e+00;

// 8th-order weights (b2..b5 = 0).
const B1: f64 = 5.42937341165687622380535766363e-2;
const B6: f64 = 4.45031289275240888144113950566e0;
const B7: f64 = 1.89151789931450038304281599044e0;
const B8: f64 = -5.8012039600105847814672114227e0;
const B9: f64 = 3.1116436695781989440891606237e-1;
const B10: f64 = -1.52160949662516078556178806805e-1;
const B11: f64 = 2.01365400804030348374776537501e-1;
const B12: f64 = 4.47106157277725905176885569043e-2;

// 3rd-order weights on k1, k9, k12.
const BHH1: f64 = 0.244094488188976377952755905512e+00;
const BHH2: f64 = 0.733846688281611857341361741547e+00;
const BHH3: f64 = 0.220588235294117647058823529412e-01;

// 5th-order error weights.
const ER1: f64 = 0.1312004499419488073250102996e-01;
const ER6: f64 = -0.1225156446376204440720569753e+01;
const ER7: f64 = -0.4957589496572501915214079952e+00;
const ER8: f64 = 0.1664377182454986536961530415e+01;
const ER9: f64 = -0.3503288487499736816886487290e+00;
const ER10: f64 = 0.3341791187130174790297318841e+00;
const ER11: f64 = 0.8192320648511571246570742613e-01;
const ER12: f64 = -0.2235530786388629525884427845e-01;

// Coupling coefficients of the twelve stages.
const A21: f64 = 5.26001519587677318785587544488e-2;
const A31: f64 = 1.97250569845378994544595329183e-2;
const A32: f64 = 5.91751709536136983633785987549e-2;
const A41: f64 = 2.95875854768068491816892993775e-2;
const A43: f64 = 8.87627564304205475450678981324e-2;
const A51: f64 = 2.41365134159266685502369798665e-1;
const A53: f64 = -8.84549479328286085344864962717e-1;
const A54: f64 = 9.24834003261792003115737966543e-1;
const A61: f64 = 3.7037037037037037037037037037e-2;
const A64: f64 = 1.70828608729473871279604482173e-1;
const A65: f64 = 1.25467687566822425016691814123e-1;
const A71: f64 = 3.7109375e-2;
const A74: f64 = 1.70252211019544039314978060272e-1;
const A75: f64 = 6.02165389804559606850219397283e-2;
const A76: f64 = -1.7578125e-2;
const A81: f64 = 3.70920001185047927108779319836e-2;
const A84: f64 = 1.70383925712239993810214054705e-1;
const A85: f64 = 1.07262030446373284651809199168e-1;
const A86: f64 = -1.53194377486244017527936158236e-2;
const A87: f64 = 8.27378916381402288758473766002e-3;
const A91: f64 = 6.24110958716075717114429577812e-1;
const A94: f64 = -3.36089262944694129406857109825e0;
const A95: f64 = -8.68219346841726006818189891453e-1;
const A96: f64 = 2.75920996994467083049415600797e1;
const A97: f64 = 2.01540675504778934086186788979e1;
const A98: f64 = -4.34898841810699588477366255144e1;
const A101: f64 = 4.77662536438264365890433908527e-1;
const A104: f64 = -2.48811461997166764192642586468e0;
const A105: f64 = -5.90290826836842996371446475743e-1;
const A106: f64 = 2.12300514481811942347288949897e1;
const A107: f64 = 1.52792336328824235832596922938e1;
const A108: f64 = -3.32882109689848629194453265587e1;
const A109: f64 = -2.03312017085086261358222928593e-2;
const A111: f64 = -9.3714243008598732571704021658e-1;
const A114: f64 = 5.18637242884406370830023853209e0;
const A115: f64 = 1.09143734899672957818500254654e0;
const A116: f64 = -8.14978701074692612513997267357e0;
const A117: f64 = -1.85200656599969598641566180701e1;
const A118: f64 = 2.27394870993505042818970056734e1;
const A119: f64 = 2.49360555267965238987089396762e0;
const A1110: f64 = -3.0467644718982195003823669022e0;
const A121: f64 = 2.27331014751653820792359768449e0;
const A124: f64 = -1.05344954667372501984066689879e1;
const A125: f64 = -2.00087205822486249909675718444e0;
const A126: f64 = -1.79589318631187989172765950534e1;
const A127: f64 = 2.79488845294199600508499808837e1;
const A128: f64 = -2.85899827713502369474065508674e0;
const A129: f64 = -8.87285693353062954433549289258e0;
const A1210: f64 = 1.23605671757943030647266201528e1;
const A1211: f64 = 6.43392746015763530355970484046e-1;

// The three dense-output stages (k13 = f(t + h, y_new)).
const A141: f64 = 5.61675022830479523392909219681e-2;
const A147: f64 = 2.53500210216624811088794765333e-1;
const A148: f64 = -2.46239037470802489917441475441e-1;
const A149: f64 = -1.24191423263816360469010140626e-1;
const A1410: f64 = 1.5329179827876569731206322685e-1;
const A1411: f64 = 8.20105229563468988491666602057e-3;
const A1412: f64 = 7.56789766054569976138603589584e-3;
const A1413: f64 = -8.298e-3;
const A151: f64 = 3.18346481635021405060768473261e-2;
const A156: f64 = 2.83009096723667755288322961402e-2;
const A157: f64 = 5.35419883074385676223797384372e-2;
const A158: f64 = -5.49237485713909884646569340306e-2;
const A1511: f64 = -1.08347328697249322858509316994e-4;
const A1512: f64 = 3.82571090835658412954920192323e-4;
const A1513: f64 = -3.40465008687404560802977114492e-4;
const A1514: f64 = 1.41312443674632500278074618366e-1;
const A161: f64 = -4.28896301583791923408573538692e-1;
const A166: f64 = -4.69762141536116384314449447206e0;
const A167: f64 = 7.68342119606259904184240953878e0;
const A168: f64 = 4.06898981839711007970213554331e0;
const A169: f64 = 3.56727187455281109270669543021e-1;
const A1613: f64 = -1.39902416515901462129418009734e-3;
const A1614: f64 = 2.9475147891527723389556272149e0;
const A1615: f64 = -9.15095847217987001081870187138e0;

/// Dense-output coefficients d_{j,i} (rows j = 4..7 of `contd8`), on stages
/// 1, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16.
const D: [[f64; 12]; 4] = [
    [
        -0.84289382761090128651353491142e+01,
        0.56671495351937776962531783590e+00,
        -0.30689499459498916912797304727e+01,
        0.23846676565120698287728149680e+01,
        0.21170345824450282767155149946e+01,
        -0.87139158377797299206789907490e+00,
        0.22404374302607882758541771650e+01,
        0.63157877876946881815570249290e+00,
        -0.88990336451333310820698117400e-01,
        0.18148505520854727256656404962e+02,
        -0.91946323924783554000451984436e+01,
        -0.44360363875948939664310572000e+01,
    ],
    [
        0.10427508642579134603413151009e+02,
        0.24228349177525818288430175319e+03,
        0.16520045171727028198505394887e+03,
        -0.37454675472269020279518312152e+03,
        -0.22113666853125306036270938578e+02,
        0.77334326684722638389603898808e+01,
        -0.30674084731089398182061213626e+02,
        -0.93321305264302278729567221706e+01,
        0.15697238121770843886131091075e+02,
        -0.31139403219565177677282850411e+02,
        -0.93529243588444783865713862664e+01,
        0.35816841486394083752465898540e+02,
    ],
    [
        0.19985053242002433820987653617e+02,
        -0.38703730874935176555105901742e+03,
        -0.18917813819516756882830838328e+03,
        0.52780815920542364900561016686e+03,
        -0.11573902539959630126141871134e+02,
        0.68812326946963000169666922661e+01,
        -0.10006050966910838403183860980e+01,
        0.77771377980534432092869265740e+00,
        -0.27782057523535084065932004339e+01,
        -0.60196695231264120758267380846e+02,
        0.84320405506677161018159903784e+02,
        0.11992291136182789328035130030e+02,
    ],
    [
        -0.25693933462703749003312586129e+02,
        -0.15418974869023643374053993627e+03,
        -0.23152937917604549567536039109e+03,
        0.35763911791061412378285349910e+03,
        0.93405324183624310003907691704e+02,
        -0.37458323136451633156875139351e+02,
        0.10409964950896230045147246184e+03,
        0.29840293426660503123344363579e+02,
        -0.43533456590011143754432175058e+02,
        0.96324553959188282948394950600e+02,
        -0.39177261675615439165231486172e+02,
        -0.14972683625798562581422125276e+03,
    ],
];

/// Step control: safety factor.
pub const SAFETY: f64 = 0.9;
/// Step control: β of the stabilised (PI) controller; 0 in `dop853.f` by default.
pub const BETA: f64 = 0.0;
/// Step control: exponent of the current error, 1/8 − 0.2 β.
pub const EXPO1: f64 = 1.0 / 8.0 - 0.2 * BETA;
/// Smallest step-size ratio h_new / h (`fac1` of `dop853.f`).
pub const FAC1: f64 = 0.333;
/// Largest step-size ratio h_new / h (`fac2` of `dop853.f`).
pub const FAC2: f64 = 6.0;
/// Step reduction after a non-finite stage derivative or a non-finite error estimate.
const NON_FINITE_SHRINK: f64 = 0.25;

/// The continuous extension of one DOP853 step: y(t) for t in [t_n, t_n + h].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DenseOutput<const N: usize> {
    t_old: f64,
    h: f64,
    r: [[f64; N]; 8],
}

impl<const N: usize> DenseOutput<N> {
    /// Start of the step, s.
    pub fn t_start(&self) -> f64 {
        self.t_old
    }

    /// Signed step, s.
    pub fn step(&self) -> f64 {
        self.h
    }

    /// The interpolated state at `t` (meant for t inside the step; it extrapolates outside).
    pub fn evaluate(&self, t: f64) -> [f64; N] {
        let s = (t - self.t_old) / self.h;
        let s1 = 1.0 - s;
        let r = &self.r;
        let mut y = [0.0; N];
        for i in 0..N {
            let conpar = r[4][i] + s * (r[5][i] + s1 * (r[6][i] + s * r[7][i]));
            y[i] = r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * conpar)));
        }
        y
    }
}

/// One DOP853 step, for tests and studies: the 8th-order solution, the two embedded error
/// estimates and the dense output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResult<const N: usize> {
    /// State at t + h.
    pub y: [f64; N],
    /// The 5th-order error estimate h Σ er_i k_i.
    pub error_estimate_5: [f64; N],
    /// The 3rd-order error estimate h (Σ b_i k_i − bhh1 k1 − bhh2 k9 − bhh3 k12).
    pub error_estimate_3: [f64; N],
    /// Continuous extension over the step.
    pub dense: DenseOutput<N>,
}

/// The twelve stages of a step (k[0] = k1 ... k[11] = k12) and the new state.
struct RawStep<const N: usize> {
    y_new: [f64; N],
    /// Σ b_i k_i (the increment per unit step).
    bk: [f64; N],
    k: [[f64; N]; 12],
}

/// The twelve stages of a step of signed size `h` from (t, y) with f(t, y) = `k1`.
#[inline]
fn raw_step<const N: usize, F>(
    rhs: &mut F,
    t: f64,
    y: &[f64; N],
    k1: &[f64; N],
    h: f64,
    stats: &mut Stats,
) -> Result<RawStep<N>, StageFailure<N>>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let mut k = [[0.0; N]; 12];
    k[0] = *k1;
    let mut ys = [0.0; N];
    for i in 0..N {
        ys[i] = y[i] + h * A21 * k[0][i];
    }
    eval(rhs, t + C2 * h, &ys, &mut k[1], stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
    }
    eval(rhs, t + C3 * h, &ys, &mut k[2], stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A41 * k[0][i] + A43 * k[2][i]);
    }
    eval(rhs, t + C4 * h, &ys, &mut k[3], stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A51 * k[0][i] + A53 * k[2][i] + A54 * k[3][i]);
    }
    eval(rhs, t + C5 * h, &ys, &mut k[4], stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A61 * k[0][i] + A64 * k[3][i] + A65 * k[4][i]);
    }
    eval(rhs, t + C6 * h, &ys, &mut k[5], stats)?;
    for i in 0..N {
        ys[i] = y[i] + h * (A71 * k[0][i] + A74 * k[3][i] + A75 * k[4][i] + A76 * k[5][i]);
    }
    eval(rhs, t + C7 * h, &ys, &mut k[6], stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A81 * k[0][i] + A84 * k[3][i] + A85 * k[4][i] + A86 * k[5][i] + A87 * k[6][i]);
    }
    eval(rhs, t + C8 * h, &ys, &mut k[7], stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A91 * k[0][i]
                + A94 * k[3][i]
                + A95 * k[4][i]
                + A96 * k[5][i]
                + A97 * k[6][i]
                + A98 * k[7][i]);
    }
    eval(rhs, t + C9 * h, &ys, &mut k[8], stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A101 * k[0][i]
                + A104 * k[3][i]
                + A105 * k[4][i]
                + A106 * k[5][i]
                + A107 * k[6][i]
                + A108 * k[7][i]
                + A109 * k[8][i]);
    }
    eval(rhs, t + C10 * h, &ys, &mut k[9], stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A111 * k[0][i]
                + A114 * k[3][i]
                + A115 * k[4][i]
                + A116 * k[5][i]
                + A117 * k[6][i]
                + A118 * k[7][i]
                + A119 * k[8][i]
                + A1110 * k[9][i]);
    }
    eval(rhs, t + C11 * h, &ys, &mut k[10], stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A121 * k[0][i]
                + A124 * k[3][i]
                + A125 * k[4][i]
                + A126 * k[5][i]
                + A127 * k[6][i]
                + A128 * k[7][i]
                + A129 * k[8][i]
                + A1210 * k[9][i]
                + A1211 * k[10][i]);
    }
    eval(rhs, t + h, &ys, &mut k[11], stats)?;
    let mut bk = [0.0; N];
    let mut y_new = [0.0; N];
    for i in 0..N {
        bk[i] = B1 * k[0][i]
            + B6 * k[5][i]
            + B7 * k[6][i]
            + B8 * k[7][i]
            + B9 * k[8][i]
            + B10 * k[9][i]
            + B11 * k[10][i]
            + B12 * k[11][i];
        y_new[i] = y[i] + h * bk[i];
    }
    Ok(RawStep { y_new, bk, k })
}

/// Component i of the 5th-order error estimate per unit step.
#[inline]
fn err5_component<const N: usize>(k: &[[f64; N]; 12], i: usize) -> f64 {
    ER1 * k[0][i]
        + ER6 * k[5][i]
        + ER7 * k[6][i]
        + ER8 * k[7][i]
        + ER9 * k[8][i]
        + ER10 * k[9][i]
        + ER11 * k[10][i]
        + ER12 * k[11][i]
}

/// Component i of the 3rd-order error estimate per unit step.
#[inline]
fn err3_component<const N: usize>(raw: &RawStep<N>, i: usize) -> f64 {
    raw.bk[i] - BHH1 * raw.k[0][i] - BHH2 * raw.k[8][i] - BHH3 * raw.k[11][i]
}

/// The combined error norm of `dop853.f` (see the module header).
fn error_norm<const N: usize>(y: &[f64; N], raw: &RawStep<N>, h: f64, rtol: f64, atol: f64) -> f64 {
    if N == 0 {
        return 0.0;
    }
    let mut s5 = 0.0;
    let mut s3 = 0.0;
    for (i, (yi, yn)) in y.iter().zip(&raw.y_new).enumerate() {
        let sk = atol + rtol * yi.abs().max(yn.abs());
        let e3 = err3_component(raw, i) / sk;
        let e5 = err5_component(&raw.k, i) / sk;
        s3 += e3 * e3;
        s5 += e5 * e5;
    }
    let mut deno = s5 + 0.01 * s3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    h.abs() * s5 * (1.0 / (N as f64 * deno)).sqrt()
}

/// Computes the dense output of an accepted step: the three extra stages (evaluated at
/// t + c h for c = 0.1, 0.2, 7/9) and the `contd8` coefficients. `k13` = f(t + h, y_new).
#[allow(clippy::too_many_arguments)]
fn dense_output<const N: usize, F>(
    rhs: &mut F,
    t: f64,
    h: f64,
    y: &[f64; N],
    raw: &RawStep<N>,
    k13: &[f64; N],
    stats: &mut Stats,
) -> Result<DenseOutput<N>, StageFailure<N>>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let k = &raw.k;
    let mut ys = [0.0; N];
    let mut k14 = [0.0; N];
    let mut k15 = [0.0; N];
    let mut k16 = [0.0; N];
    for i in 0..N {
        ys[i] = y[i]
            + h * (A141 * k[0][i]
                + A147 * k[6][i]
                + A148 * k[7][i]
                + A149 * k[8][i]
                + A1410 * k[9][i]
                + A1411 * k[10][i]
                + A1412 * k[11][i]
                + A1413 * k13[i]);
    }
    eval(rhs, t + C14 * h, &ys, &mut k14, stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A151 * k[0][i]
                + A156 * k[5][i]
                + A157 * k[6][i]
                + A158 * k[7][i]
                + A1511 * k[10][i]
                + A1512 * k[11][i]
                + A1513 * k13[i]
                + A1514 * k14[i]);
    }
    eval(rhs, t + C15 * h, &ys, &mut k15, stats)?;
    for i in 0..N {
        ys[i] = y[i]
            + h * (A161 * k[0][i]
                + A166 * k[5][i]
                + A167 * k[6][i]
                + A168 * k[7][i]
                + A169 * k[8][i]
                + A1613 * k13[i]
                + A1614 * k14[i]
                + A1615 * k15[i]);
    }
    eval(rhs, t + C16 * h, &ys, &mut k16, stats)?;
    let mut r = [[0.0; N]; 8];
    for i in 0..N {
        let ydiff = raw.y_new[i] - y[i];
        let bspl = h * k[0][i] - ydiff;
        r[0][i] = y[i];
        r[1][i] = ydiff;
        r[2][i] = bspl;
        r[3][i] = ydiff - h * k13[i] - bspl;
        let stages = [
            k[0][i], k[5][i], k[6][i], k[7][i], k[8][i], k[9][i], k[10][i], k[11][i], k13[i],
            k14[i], k15[i], k16[i],
        ];
        for (j, d) in D.iter().enumerate() {
            let mut s = 0.0;
            for (dj, kj) in d.iter().zip(stages) {
                s += dj * kj;
            }
            r[4 + j][i] = h * s;
        }
    }
    Ok(DenseOutput { t_old: t, h, r })
}

/// Starting step magnitude (`hinit` of `dop853.f`, see the module header). `dir` is ±1.
#[allow(clippy::too_many_arguments)]
fn initial_step<const N: usize, F>(
    rhs: &mut F,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    dir: f64,
    span: f64,
    options: &Options,
    stats: &mut Stats,
) -> f64
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let mut sk = [0.0; N];
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..N {
        sk[i] = options.atol + options.rtol * y0[i].abs();
        dnf += (f0[i] / sk[i]).powi(2);
        dny += (y0[i] / sk[i]).powi(2);
    }
    let mut h0: f64 = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h0 = h0.min(options.h_max).min(span);
    let mut y1 = [0.0; N];
    for i in 0..N {
        y1[i] = y0[i] + dir * h0 * f0[i];
    }
    let mut f1 = [0.0; N];
    rhs(t0 + dir * h0, &y1, &mut f1);
    stats.rhs_evaluations += 1;
    if !f1.iter().all(|v| v.is_finite()) {
        // The probe left the model's domain; the step loop shrinks from here if needed.
        return h0;
    }
    let mut der2 = 0.0;
    for i in 0..N {
        der2 += ((f1[i] - f0[i]) / sk[i]).powi(2);
    }
    let der2 = der2.sqrt() / h0;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    (100.0 * h0).min(h1).min(options.h_max).min(span)
}

/// The dense output of the current step, computed on first use (the three extra stages are
/// wasted on steps nobody interpolates in). Interior mutability because the event and
/// output machinery takes the interpolant as a `Fn`.
struct LazyDense<'s, const N: usize, F> {
    rhs: &'s RefCell<&'s mut F>,
    t: f64,
    h: f64,
    y: &'s [f64; N],
    raw: &'s RawStep<N>,
    k13: &'s [f64; N],
    cell: OnceCell<DenseOutput<N>>,
    evaluations: Cell<usize>,
    failure: Cell<Option<(f64, [f64; N])>>,
}

impl<const N: usize, F> LazyDense<'_, N, F>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    fn evaluate(&self, t: f64) -> [f64; N] {
        let dense = self.cell.get_or_init(|| {
            let mut stats = Stats::default();
            let mut rhs = self.rhs.borrow_mut();
            let d = dense_output(
                &mut *rhs, self.t, self.h, self.y, self.raw, self.k13, &mut stats,
            );
            self.evaluations.set(stats.rhs_evaluations);
            match d {
                Ok(d) => d,
                Err(fail) => {
                    self.failure.set(Some((fail.t, fail.y)));
                    // Not finite: any state interpolated from it is NaN, and the integration
                    // ends with the failure below.
                    DenseOutput {
                        t_old: self.t,
                        h: self.h,
                        r: [[f64::NAN; N]; 8],
                    }
                }
            }
        });
        dense.evaluate(t)
    }
}

/// Integrates dy/dt = f(t, y) from `t0` to `t_end` with DOP853, stopping early at the first
/// [`super::EventAction::Stop`] event.
///
/// Arguments, events, output, errors, statistics and the no-allocation guarantee are those of
/// [`super::dopri5::integrate`]; only the method differs (see the module header).
/// [`Options::method`] is ignored here ([`super::integrate`] dispatches on it).
///
/// ```
/// use sarasim::ode::{Options, Output, dop853};
/// // Harmonic oscillator over one period.
/// let sol = dop853::integrate(|_t, y: &[f64; 2], dy: &mut [f64; 2]| { dy[0] = y[1]; dy[1] = -y[0]; },
///     0.0, [1.0, 0.0], 2.0 * std::f64::consts::PI, sarasim::ode::no_events(), &Options::default(), Output::None,
///     |_, _| {}).unwrap();
/// assert!((sol.y[0] - 1.0).abs() < 1e-8 && sol.y[1].abs() < 1e-8);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn integrate<const N: usize, F, O, Id: EventId>(
    rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    events: &[Event<'_, N, Id>],
    options: &Options,
    output: Output,
    observer: O,
) -> Result<Solution<N, Id>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
    O: FnMut(f64, &[f64; N]),
{
    run(
        rhs,
        t0,
        y0,
        t_end,
        events,
        options,
        output,
        super::Sampler(observer),
    )
}

/// [`integrate`] with any [`Observer`] (see [`super::integrate_observed`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn run<const N: usize, F, O, Id: EventId>(
    mut rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    events: &[Event<'_, N, Id>],
    options: &Options,
    output: Output,
    observer: O,
) -> Result<Solution<N, Id>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
    O: super::Observer<N>,
{
    let (mut tracker, mut k1, mut stats, dir, span) =
        match start(&mut rhs, t0, &y0, t_end, events, options, output, observer)? {
            Start::Done(solution) => return Ok(solution),
            Start::Run {
                tracker,
                k1,
                stats,
                dir,
                span,
            } => (tracker, k1, stats, dir, span),
        };

    let mut h = match options.h_initial {
        Some(h) => h.abs().min(options.h_max).min(span),
        None => initial_step(&mut rhs, t0, &y0, &k1, dir, span, options, &mut stats),
    };
    let mut t = t0;
    let mut y = y0;
    // err_old^(-β) of the last accepted step (err_old floored at 1e-4; 1e-4 at the start).
    let mut err_old_pow_beta: f64 = (-BETA * 1e-4f64.ln()).exp();
    let mut rejected_last = false;
    let mut steps = 0usize;

    loop {
        if steps >= options.max_steps {
            return Err(OdeError::TooManySteps {
                t,
                steps: options.max_steps,
                state: y.to_vec(),
            });
        }
        if stats.rhs_evaluations >= options.max_rhs_evaluations {
            return Err(OdeError::WorkBudgetExhausted {
                t,
                budget: options.max_rhs_evaluations,
                state: y.to_vec(),
            });
        }
        let remaining = (t_end - t).abs();
        let (h_step, last) = if remaining <= (1.01 * h).min(options.h_max) {
            (remaining, true)
        } else {
            (h, false)
        };
        // A last step dictated by t_end may be short; any other step must not underflow.
        if !last && too_small(h, t, options.h_min) {
            return Err(OdeError::StepSizeUnderflow {
                t,
                h,
                state: y.to_vec(),
            });
        }
        steps += 1;
        let hs = dir * h_step;
        let t_new = if last { t_end } else { t + hs };
        // The twelve stages, the error test and (if it passes) the FSAL evaluation.
        let mut k13 = [0.0; N];
        let attempt = raw_step(&mut rhs, t, &y, &k1, hs, &mut stats).map(|raw| {
            let err = error_norm(&y, &raw, hs, options.rtol, options.atol);
            (raw, err)
        });
        let attempt = match attempt {
            Ok((raw, err)) if err <= 1.0 => {
                eval(&mut rhs, t_new, &raw.y_new, &mut k13, &mut stats).map(|()| (raw, err))
            }
            other => other,
        };
        let (raw, err) = match attempt {
            Ok((raw, err)) if err.is_finite() => (raw, err),
            other => {
                // Non-finite derivative or error estimate: retry with a much smaller step.
                if let Err(fail) = other {
                    if too_small(NON_FINITE_SHRINK * h_step, t, options.h_min) {
                        return Err(OdeError::NonFiniteDerivative {
                            t: fail.t,
                            state: fail.y.to_vec(),
                        });
                    }
                }
                stats.rejected_steps += 1;
                rejected_last = true;
                h = NON_FINITE_SHRINK * h_step;
                continue;
            }
        };
        let ln_err = err.ln();
        let fac11 = (EXPO1 * ln_err).exp(); // err^expo1
        if err <= 1.0 {
            let fac = (fac11 * err_old_pow_beta / SAFETY).clamp(1.0 / FAC2, 1.0 / FAC1);
            err_old_pow_beta = (-BETA * ln_err.max(1e-4f64.ln())).exp();
            let mut h_new = (h_step / fac).min(options.h_max);
            if rejected_last {
                h_new = h_new.min(h_step);
            }
            rejected_last = false;
            stats.accepted_steps += 1;

            let y_new = raw.y_new;
            let rhs_cell = RefCell::new(&mut rhs);
            let lazy = LazyDense {
                rhs: &rhs_cell,
                t,
                h: hs,
                y: &y,
                raw: &raw,
                k13: &k13,
                cell: OnceCell::new(),
                evaluations: Cell::new(0),
                failure: Cell::new(None),
            };
            let stop = tracker.after_step(t, t_new, hs, &y_new, Some(&k13), |tq| lazy.evaluate(tq));
            stats.rhs_evaluations += lazy.evaluations.get();
            if let Some((tf, yf)) = lazy.failure.get() {
                return Err(OdeError::NonFiniteDerivative {
                    t: tf,
                    state: yf.to_vec(),
                });
            }
            if let Some(stop) = stop? {
                return Ok(tracker.stopped(stop, stats));
            }
            t = t_new;
            y = y_new;
            k1 = k13;
            if last {
                return Ok(tracker.ended(t, y, stats));
            }
            h = h_new;
        } else {
            stats.rejected_steps += 1;
            rejected_last = true;
            h = h_step / (1.0 / FAC1).min(fac11 / SAFETY);
        }
    }
}

fn failure<const N: usize>(f: StageFailure<N>) -> OdeError {
    OdeError::NonFiniteDerivative {
        t: f.t,
        state: f.y.to_vec(),
    }
}

/// Takes one DOP853 step of signed size `h` from (t, y) without error control: the
/// 8th-order solution, the two error estimates and the dense output (16 evaluations). For
/// tests and studies.
pub fn single_step<const N: usize, F>(
    mut rhs: F,
    t: f64,
    y: [f64; N],
    h: f64,
) -> Result<StepResult<N>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let mut stats = Stats::default();
    let mut k1 = [0.0; N];
    eval(&mut rhs, t, &y, &mut k1, &mut stats).map_err(failure)?;
    let raw = raw_step(&mut rhs, t, &y, &k1, h, &mut stats).map_err(failure)?;
    let mut k13 = [0.0; N];
    eval(&mut rhs, t + h, &raw.y_new, &mut k13, &mut stats).map_err(failure)?;
    let dense = dense_output(&mut rhs, t, h, &y, &raw, &k13, &mut stats).map_err(failure)?;
    let mut e5 = [0.0; N];
    let mut e3 = [0.0; N];
    for i in 0..N {
        e5[i] = h * err5_component(&raw.k, i);
        e3[i] = h * err3_component(&raw, i);
    }
    Ok(StepResult {
        y: raw.y_new,
        error_estimate_5: e5,
        error_estimate_3: e3,
        dense,
    })
}

/// Integrates with `n_steps` equal DOP853 steps and no error control or events: for measuring
/// the method's convergence order. `t_end` is hit exactly.
pub fn integrate_fixed_steps<const N: usize, F>(
    mut rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    n_steps: usize,
) -> Result<Solution<N>, OdeError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    check_input(t0, &y0, t_end, 1.0, Output::None)?;
    if n_steps == 0 {
        return Err(OdeError::InvalidInput("n_steps must be at least 1".into()));
    }
    let mut stats = Stats::default();
    let h = (t_end - t0) / n_steps as f64;
    let mut y = y0;
    let mut t = t0;
    let mut k1 = [0.0; N];
    eval(&mut rhs, t0, &y0, &mut k1, &mut stats).map_err(failure)?;
    for step in 1..=n_steps {
        let raw = raw_step(&mut rhs, t, &y, &k1, h, &mut stats).map_err(failure)?;
        t = if step == n_steps {
            t_end
        } else {
            t0 + step as f64 * h
        };
        y = raw.y_new;
        eval(&mut rhs, t, &y, &mut k1, &mut stats).map_err(failure)?;
        stats.accepted_steps += 1;
    }
    Ok(Solution {
        t,
        y,
        termination: Termination::EndTime,
        events: Vec::new(),
        stats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The full tableau as (c_i, row a_i·) for stages 1..16 (stage 13 is the FSAL stage with
    /// the weights b as its row).
    fn tableau() -> Vec<(f64, Vec<(usize, f64)>)> {
        vec![
            (0.0, vec![]),
            (C2, vec![(1, A21)]),
            (C3, vec![(1, A31), (2, A32)]),
            (C4, vec![(1, A41), (3, A43)]),
            (C5, vec![(1, A51), (3, A53), (4, A54)]),
            (C6, vec![(1, A61), (4, A64), (5, A65)]),
            (C7, vec![(1, A71), (4, A74), (5, A75), (6, A76)]),
            (C8, vec![(1, A81), (4, A84), (5, A85), (6, A86), (7, A87)]),
            (
                C9,
                vec![(1, A91), (4, A94), (5, A95), (6, A96), (7, A97), (8, A98)],
            ),
            (
                C10,
                vec![
                    (1, A101),
                    (4, A104),
                    (5, A105),
                    (6, A106),
                    (7, A107),
                    (8, A108),
                    (9, A109),
                ],
            ),
            (
                C11,
                vec![
                    (1, A111),
                    (4, A114),
                    (5, A115),
                    (6, A116),
                    (7, A117),
                    (8, A118),
                    (9, A119),
                    (10, A1110),
                ],
            ),
            (
                1.0,
                vec![
                    (1, A121),
                    (4, A124),
                    (5, A125),
                    (6, A126),
                    (7, A127),
                    (8, A128),
                    (9, A129),
                    (10, A1210),
                    (11, A1211),
                ],
            ),
            (1.0, weights()),
            (
                C14,
                vec![
                    (1, A141),
                    (7, A147),
                    (8, A148),
                    (9, A149),
                    (10, A1410),
                    (11, A1411),
                    (12, A1412),
                    (13, A1413),
                ],
            ),
            (
                C15,
                vec![
                    (1, A151),
                    (6, A156),
                    (7, A157),
                    (8, A158),
                    (11, A1511),
                    (12, A1512),
                    (13, A1513),
                    (14, A1514),
                ],
            ),
            (
                C16,
                vec![
                    (1, A161),
                    (6, A166),
                    (7, A167),
                    (8, A168),
                    (9, A169),
                    (13, A1613),
                    (14, A1614),
                    (15, A1615),
                ],
            ),
        ]
    }

    fn weights() -> Vec<(usize, f64)> {
        vec![
            (1, B1),
            (6, B6),
            (7, B7),
            (8, B8),
            (9, B9),
            (10, B10),
            (11, B11),
            (12, B12),
        ]
    }

    #[test]
    fn row_sums_equal_the_nodes() {
        for (i, (c, row)) in tableau().iter().enumerate() {
            let s: f64 = row.iter().map(|(_, a)| a).sum();
            assert!((s - c).abs() < 2e-14, "stage {}: Σa = {s}, c = {c}", i + 1);
        }
    }

    /// Σ_i w_i Φ_i(t) for the "bushy" quadrature trees Σ w c^(q−1) = 1/q and the trees
    /// Σ w_i a_ij c_j^(q−2) = 1/(q(q−1)) and Σ w_i c_i a_ij c_j^(q−3) = 1/(q (q−2)) (q ≥ 3):
    /// necessary conditions for order p, independent of the simplifying assumptions.
    fn order_residuals(w: &[(usize, f64)], p: usize) -> Vec<(String, f64)> {
        let tab = tableau();
        let c = |j: usize| tab[j - 1].0;
        // (a c^m)_i for stage i.
        let ac = |i: usize, m: i32| -> f64 {
            tab[i - 1]
                .1
                .iter()
                .map(|&(j, a)| a * c(j).powi(m))
                .sum::<f64>()
        };
        let mut out = Vec::new();
        for q in 1..=p {
            let s: f64 = w.iter().map(|&(i, b)| b * c(i).powi(q as i32 - 1)).sum();
            out.push((format!("Σ w c^{}", q - 1), s - 1.0 / q as f64));
            if q >= 2 {
                let s: f64 = w.iter().map(|&(i, b)| b * ac(i, q as i32 - 2)).sum();
                out.push((format!("Σ w a c^{}", q - 2), s - 1.0 / (q * (q - 1)) as f64));
            }
            if q >= 3 {
                let s: f64 = w.iter().map(|&(i, b)| b * c(i) * ac(i, q as i32 - 3)).sum();
                out.push((
                    format!("Σ w c a c^{}", q - 3),
                    s - 1.0 / (q * (q - 2)) as f64,
                ));
            }
        }
        out
    }

    #[test]
    fn eighth_order_weights_satisfy_the_order_conditions() {
        for (name, r) in order_residuals(&weights(), 8) {
            assert!(r.abs() < 1e-13, "{name}: residual {r:e}");
        }
        // ... and not those of order 9 (Σ b c^8 = 1/9 fails): the order is exactly 8.
        let s: f64 = weights()
            .iter()
            .map(|&(i, b)| b * tableau()[i - 1].0.powi(8))
            .sum();
        assert!((s - 1.0 / 9.0).abs() > 1e-6, "{s}");
    }

    #[test]
    fn embedded_estimators_have_orders_five_and_three() {
        // er = b − b̂5: Σ er c^k = 0 for k ≤ 4 (both integrate degree 4 exactly), not for
        // k = 5 (b̂5 is of order 5, not 6).
        let er = [
            (1, ER1),
            (6, ER6),
            (7, ER7),
            (8, ER8),
            (9, ER9),
            (10, ER10),
            (11, ER11),
            (12, ER12),
        ];
        let tab = tableau();
        for k in 0..=4 {
            let s: f64 = er.iter().map(|&(i, e)| e * tab[i - 1].0.powi(k)).sum();
            assert!(s.abs() < 1e-13, "Σ er c^{k} = {s:e}");
        }
        // b̂5 = b − er is a 5th-order weight vector.
        let b5: Vec<(usize, f64)> = weights()
            .iter()
            .zip(er)
            .map(|(&(i, b), (_, e))| (i, b - e))
            .collect();
        for (name, r) in order_residuals(&b5, 5) {
            assert!(r.abs() < 1e-13, "b̂5 {name}: residual {r:e}");
        }
        // bhh on k1, k9, k12: a 3rd-order quadrature.
        let bhh = [(1, BHH1), (9, BHH2), (12, BHH3)];
        for (name, r) in order_residuals(&bhh, 3) {
            assert!(r.abs() < 1e-13, "bhh {name}: residual {r:e}");
        }
    }

    #[test]
    fn dense_output_reproduces_a_polynomial_of_degree_seven() {
        // y' = 7 t^6: a 7th-order continuous extension is exact for a solution of degree 7.
        let step = single_step(
            |t, _y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = 7.0 * t.powi(6),
            0.0,
            [0.0],
            1.0,
        )
        .unwrap();
        assert!((step.y[0] - 1.0).abs() < 1e-14);
        for j in 0..=10 {
            let t = j as f64 / 10.0;
            let y = step.dense.evaluate(t)[0];
            assert!(
                (y - t.powi(7)).abs() < 1e-13,
                "t = {t}: {y} vs {}",
                t.powi(7)
            );
        }
    }
}
