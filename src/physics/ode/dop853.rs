//! Dormand–Prince 8(5,3) with its 7th-order dense output: Hairer's DOP853.
//!
//! Sources:
//! * P. J. Prince, J. R. Dormand, "High order embedded Runge–Kutta formulae",
//!   J. Comp. Appl. Math. 7 (1981) 67–75 — the 12-stage 8th-order method.
//! * E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//!   Equations I*, 2nd ed., Springer 1993: §II.5 (the method, Table 5.4 and
//!   "DOP853"), §II.6 (its dense output of order 7, three extra stages), §II.10
//!   (the error estimate built from two embedded formulae of orders 5 and 3),
//!   §II.4 (starting step) — and their Fortran code `dop853.f` (version of
//!   19 October 2004), from which the coefficients below are taken digit for
//!   digit (names `A..`, `B..`, `BHH..`, `ER..`, `D..`, `C..` as there), and
//!   checked against SciPy 1.17's transcription
//!   (`scipy/integrate/_ivp/dop853_coefficients.py`). The tests check the
//!   quadrature and row-sum conditions of the tableau, the order of the
//!   solution and of the dense output.
//!
//! Error norm (Hairer et al. §II.10, `dop853.f`): with
//! `sk_i = atol + rtol · max(|y_i|, |y_new,i|)`, the 5th-order estimate
//! `e5 = h Σ ER_j k_j` and the 3rd-order one `e3 = h (Σ B_j k_j − BHH1 k₁ −
//! BHH2 k₉ − BHH3 k₁₂)`,
//! `err = ‖e5‖² / √(‖e5‖² + 0.01 ‖e3‖²)` (RMS norms over `sk`): an estimate
//! that behaves like `h⁸` for small `h` and stays reliable for large ones.
//! A step is accepted when `err ≤ 1`.
//!
//! Step-size control (`dop853.f`): `h_new = h / fac`,
//! `fac = clamp(err^(1/8 − 0.2 β) / err_old^β / 0.9, 1/6, 1/0.333)`, with
//! `β = 0` by default (the code's recommendation for DOP853; `β > 0` is the
//! Lund-stabilised PI controller of Gustafsson, Hairer et al. §IV.2), and no
//! increase right after a rejection.
//!
//! Costs: 12 stages per step, the last evaluated at `t + h` on a point other
//! than the new state, so 11 evaluations per attempt plus one for `f(t+h,
//! y_new)` (the next step's first stage) on acceptance, plus 3 for the dense
//! output (computed on every accepted step).

// The coefficients keep the digits of dop853.f, rounded by the compiler.
#![allow(clippy::excessive_precision)]

use super::{OdeError, Options, Stats, Vector, check_options, initial_step, scale};

// Nodes.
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

// Weights of the 8th-order solution.
const B1: f64 = 5.42937341165687622380535766363e-2;
const B6: f64 = 4.45031289275240888144113950566e0;
const B7: f64 = 1.89151789931450038304281599044e0;
const B8: f64 = -5.8012039600105847814672114227e0;
const B9: f64 = 3.1116436695781989440891606237e-1;
const B10: f64 = -1.52160949662516078556178806805e-1;
const B11: f64 = 2.01365400804030348374776537501e-1;
const B12: f64 = 4.47106157277725905176885569043e-2;

// The 3rd-order embedded formula (Σ B k − BHH·k).
const BHH1: f64 = 0.244094488188976377952755905512e+00;
const BHH2: f64 = 0.733846688281611857341361741547e+00;
const BHH3: f64 = 0.220588235294117647058823529412e-01;

// The 5th-order error estimate.
const ER1: f64 = 0.1312004499419488073250102996e-01;
const ER6: f64 = -0.1225156446376204440720569753e+01;
const ER7: f64 = -0.4957589496572501915214079952e+00;
const ER8: f64 = 0.1664377182454986536961530415e+01;
const ER9: f64 = -0.3503288487499736816886487290e+00;
const ER10: f64 = 0.3341791187130174790297318841e+00;
const ER11: f64 = 0.8192320648511571246570742613e-01;
const ER12: f64 = -0.2235530786388629525884427845e-01;

// Runge–Kutta matrix (row i: stage i; missing entries are zero).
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

// The three extra stages of the dense output (stage 13 is f(t+h, y_new)).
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

// Dense-output coefficients (the 5th to 8th coefficient vectors of CONTD8).
const D41: f64 = -0.84289382761090128651353491142e+01;
const D46: f64 = 0.56671495351937776962531783590e+00;
const D47: f64 = -0.30689499459498916912797304727e+01;
const D48: f64 = 0.23846676565120698287728149680e+01;
const D49: f64 = 0.21170345824450282767155149946e+01;
const D410: f64 = -0.87139158377797299206789907490e+00;
const D411: f64 = 0.22404374302607882758541771650e+01;
const D412: f64 = 0.63157877876946881815570249290e+00;
const D413: f64 = -0.88990336451333310820698117400e-01;
const D414: f64 = 0.18148505520854727256656404962e+02;
const D415: f64 = -0.91946323924783554000451984436e+01;
const D416: f64 = -0.44360363875948939664310572000e+01;
const D51: f64 = 0.10427508642579134603413151009e+02;
const D56: f64 = 0.24228349177525818288430175319e+03;
const D57: f64 = 0.16520045171727028198505394887e+03;
const D58: f64 = -0.37454675472269020279518312152e+03;
const D59: f64 = -0.22113666853125306036270938578e+02;
const D510: f64 = 0.77334326684722638389603898808e+01;
const D511: f64 = -0.30674084731089398182061213626e+02;
const D512: f64 = -0.93321305264302278729567221706e+01;
const D513: f64 = 0.15697238121770843886131091075e+02;
const D514: f64 = -0.31139403219565177677282850411e+02;
const D515: f64 = -0.93529243588444783865713862664e+01;
const D516: f64 = 0.35816841486394083752465898540e+02;
const D61: f64 = 0.19985053242002433820987653617e+02;
const D66: f64 = -0.38703730874935176555105901742e+03;
const D67: f64 = -0.18917813819516756882830838328e+03;
const D68: f64 = 0.52780815920542364900561016686e+03;
const D69: f64 = -0.11573902539959630126141871134e+02;
const D610: f64 = 0.68812326946963000169666922661e+01;
const D611: f64 = -0.10006050966910838403183860980e+01;
const D612: f64 = 0.77771377980534432092869265740e+00;
const D613: f64 = -0.27782057523535084065932004339e+01;
const D614: f64 = -0.60196695231264120758267380846e+02;
const D615: f64 = 0.84320405506677161018159903784e+02;
const D616: f64 = 0.11992291136182789328035130030e+02;
const D71: f64 = -0.25693933462703749003312586129e+02;
const D76: f64 = -0.15418974869023643374053993627e+03;
const D77: f64 = -0.23152937917604549567536039109e+03;
const D78: f64 = 0.35763911791061412378285349910e+03;
const D79: f64 = 0.93405324183624310003907691704e+02;
const D710: f64 = -0.37458323136451633156875139351e+02;
const D711: f64 = 0.10409964950896230045147246184e+03;
const D712: f64 = 0.29840293426660503123344363579e+02;
const D713: f64 = -0.43533456590011143754432175058e+02;
const D714: f64 = 0.96324553959188282948394950600e+02;
const D715: f64 = -0.39177261675615439165231486172e+02;
const D716: f64 = -0.14972683625798562581422125276e+03;

// Step-size control (dop853.f defaults: SAFE, FAC1, FAC2, BETA).
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.333;
const FAC_MAX: f64 = 6.0;

/// `x^(1/8)` as three square roots (each correctly rounded: cheaper than
/// `powf` and as accurate as the controller needs).
fn eighth_root(x: f64) -> f64 {
    x.sqrt().sqrt().sqrt()
}

/// `Σ_j a_j k_j`, component by component: the additions of the written-out
/// vector sum `k₁a₁ + k₂a₂ + …`, in the same order (the same result to the
/// bit).
#[inline(always)]
fn sum<const N: usize, const M: usize>(terms: [(&Vector<N>, f64); M]) -> Vector<N> {
    let mut out = Vector::<N>::zeros();
    for i in 0..N {
        let mut acc = terms[0].0[i] * terms[0].1;
        for (k, a) in &terms[1..] {
            acc += k[i] * a;
        }
        out[i] = acc;
    }
    out
}

/// The Dormand–Prince 8(5,3) stepper (Hairer's DOP853). The same interface
/// as [`super::Dopri5`]: drive it with [`Dop853::step`] until
/// [`Dop853::is_done`]; between steps [`Dop853::dense`] interpolates within
/// the last step (7th order) and [`Dop853::locate`] finds events there.
pub struct Dop853<F, const N: usize>
where
    F: FnMut(f64, &Vector<N>) -> Vector<N>,
{
    f: F,
    opts: Options,
    t: f64,
    y: Vector<N>,
    /// f(t, y): the first stage of the next step.
    dy: Vector<N>,
    t_end: f64,
    /// Proposed next step.
    h: f64,
    /// Start and length of the last accepted step.
    t_old: f64,
    h_old: f64,
    /// Dense-output coefficients of the last accepted step (CONT of
    /// `dop853.f`): `y(t_old + θh) = r₀ + θ(r₁ + θ'(r₂ + θ(r₃ + θ'(r₄ +
    /// θ(r₅ + θ'(r₆ + θ r₇))))))`, `θ' = 1 − θ`.
    rcont: [Vector<N>; 8],
    rejected_last: bool,
    stats: Stats,
}

impl<F, const N: usize> Dop853<F, N>
where
    F: FnMut(f64, &Vector<N>) -> Vector<N>,
{
    /// Start at `(t0, y0)`, to integrate up to `t_end > t0`.
    pub fn new(
        mut f: F,
        t0: f64,
        y0: Vector<N>,
        t_end: f64,
        opts: Options,
    ) -> Result<Self, OdeError> {
        check_options(&opts)?;
        if !(t0.is_finite() && t_end.is_finite() && t_end >= t0) {
            return Err(OdeError::InvalidOptions(
                "need finite t0 <= t_end (forward integration only)",
            ));
        }
        if !y0.iter().all(|v| v.is_finite()) {
            return Err(OdeError::NonFinite { t: t0 });
        }
        let dy = f(t0, &y0);
        if !dy.iter().all(|v| v.is_finite()) {
            return Err(OdeError::NonFinite { t: t0 });
        }
        let mut rcont = [Vector::zeros(); 8];
        rcont[0] = y0;
        let mut s = Dop853 {
            f,
            opts,
            t: t0,
            y: y0,
            dy,
            t_end,
            h: 0.0,
            t_old: t0,
            h_old: 0.0,
            rcont,
            rejected_last: false,
            stats: Stats {
                evaluations: 1,
                ..Stats::default()
            },
        };
        s.h = match opts.h_init {
            Some(h) => h.min(opts.h_max),
            None => {
                s.stats.evaluations += 1;
                initial_step(&mut s.f, t0, &y0, &dy, t_end, &opts, 8)
            }
        };
        Ok(s)
    }

    /// Advance by one accepted step (rejected attempts are retried inside,
    /// bounded by `max_steps`). Does nothing once `t == t_end`.
    pub fn step(&mut self) -> Result<(), OdeError> {
        if self.is_done() {
            return Ok(());
        }
        loop {
            if self.stats.accepted + self.stats.rejected >= self.opts.max_steps {
                return Err(OdeError::StepLimit {
                    steps: self.opts.max_steps,
                    t: self.t,
                    t_end: self.t_end,
                });
            }
            let mut h = self.h.min(self.opts.h_max);
            if 0.1 * h.abs() <= self.t.abs() * f64::EPSILON || h <= 0.0 || !h.is_finite() {
                return Err(OdeError::StepTooSmall { t: self.t, h });
            }
            // Land on t_end exactly (and avoid a sliver of a last step).
            let last = self.t + 1.01 * h >= self.t_end;
            if last {
                h = self.t_end - self.t;
            }
            let (t, y, k1) = (self.t, self.y, self.dy);
            let f = &mut self.f;
            let k2 = f(t + C2 * h, &(y + k1 * (h * A21)));
            let k3 = f(t + C3 * h, &(y + sum([(&k1, A31), (&k2, A32)]) * h));
            let k4 = f(t + C4 * h, &(y + sum([(&k1, A41), (&k3, A43)]) * h));
            let k5 = f(
                t + C5 * h,
                &(y + sum([(&k1, A51), (&k3, A53), (&k4, A54)]) * h),
            );
            let k6 = f(
                t + C6 * h,
                &(y + sum([(&k1, A61), (&k4, A64), (&k5, A65)]) * h),
            );
            let k7 = f(
                t + C7 * h,
                &(y + sum([(&k1, A71), (&k4, A74), (&k5, A75), (&k6, A76)]) * h),
            );
            let k8 = f(
                t + C8 * h,
                &(y + sum([(&k1, A81), (&k4, A84), (&k5, A85), (&k6, A86), (&k7, A87)]) * h),
            );
            let k9 = f(
                t + C9 * h,
                &(y + sum([
                    (&k1, A91),
                    (&k4, A94),
                    (&k5, A95),
                    (&k6, A96),
                    (&k7, A97),
                    (&k8, A98),
                ]) * h),
            );
            let k10 = f(
                t + C10 * h,
                &(y + sum([
                    (&k1, A101),
                    (&k4, A104),
                    (&k5, A105),
                    (&k6, A106),
                    (&k7, A107),
                    (&k8, A108),
                    (&k9, A109),
                ]) * h),
            );
            let k11 = f(
                t + C11 * h,
                &(y + sum([
                    (&k1, A111),
                    (&k4, A114),
                    (&k5, A115),
                    (&k6, A116),
                    (&k7, A117),
                    (&k8, A118),
                    (&k9, A119),
                    (&k10, A1110),
                ]) * h),
            );
            let t_new = if last { self.t_end } else { t + h };
            let k12 = f(
                t_new,
                &(y + sum([
                    (&k1, A121),
                    (&k4, A124),
                    (&k5, A125),
                    (&k6, A126),
                    (&k7, A127),
                    (&k8, A128),
                    (&k9, A129),
                    (&k10, A1210),
                    (&k11, A1211),
                ]) * h),
            );
            self.stats.evaluations += 11;
            let bk = sum([
                (&k1, B1),
                (&k6, B6),
                (&k7, B7),
                (&k8, B8),
                (&k9, B9),
                (&k10, B10),
                (&k11, B11),
                (&k12, B12),
            ]);
            let y_new = y + bk * h;
            let e3 = bk - k1 * BHH1 - k9 * BHH2 - k12 * BHH3;
            let e5 = sum([
                (&k1, ER1),
                (&k6, ER6),
                (&k7, ER7),
                (&k8, ER8),
                (&k9, ER9),
                (&k10, ER10),
                (&k11, ER11),
                (&k12, ER12),
            ]);
            let (mut err5, mut err3) = (0.0, 0.0);
            for i in 0..N {
                let sk = scale(&self.opts, &y, &y_new, i);
                err5 += (e5[i] / sk).powi(2);
                err3 += (e3[i] / sk).powi(2);
            }
            let deno = err5 + 0.01 * err3;
            let deno = if deno <= 0.0 { 1.0 } else { deno };
            let err = h.abs() * err5 * (1.0 / (N.max(1) as f64 * deno)).sqrt();
            if !err.is_finite() || !y_new.iter().all(|v| v.is_finite()) {
                // Treat as a failed step: shrink hard and retry (a genuine
                // singularity ends in StepTooSmall or StepLimit).
                if !y.iter().all(|v| v.is_finite()) {
                    return Err(OdeError::NonFinite { t });
                }
                self.stats.rejected += 1;
                self.h = h * FAC_MIN;
                self.rejected_last = true;
                continue;
            }
            let fac11 = eighth_root(err);
            // h_new = h / fac, the step ratio within [FAC_MIN, FAC_MAX].
            let fac = (fac11 / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            if err <= 1.0 {
                let mut h_new = h / fac;
                if self.rejected_last {
                    h_new = h_new.min(h);
                }
                self.rejected_last = false;
                self.stats.accepted += 1;
                let k13 = f(t_new, &y_new);
                // Dense output: the three extra stages and CONT (dop853.f).
                let k14 = f(
                    t + C14 * h,
                    &(y + sum([
                        (&k1, A141),
                        (&k7, A147),
                        (&k8, A148),
                        (&k9, A149),
                        (&k10, A1410),
                        (&k11, A1411),
                        (&k12, A1412),
                        (&k13, A1413),
                    ]) * h),
                );
                let k15 = f(
                    t + C15 * h,
                    &(y + sum([
                        (&k1, A151),
                        (&k6, A156),
                        (&k7, A157),
                        (&k8, A158),
                        (&k11, A1511),
                        (&k12, A1512),
                        (&k13, A1513),
                        (&k14, A1514),
                    ]) * h),
                );
                let k16 = f(
                    t + C16 * h,
                    &(y + sum([
                        (&k1, A161),
                        (&k6, A166),
                        (&k7, A167),
                        (&k8, A168),
                        (&k9, A169),
                        (&k13, A1613),
                        (&k14, A1614),
                        (&k15, A1615),
                    ]) * h),
                );
                self.stats.evaluations += 4;
                let ydiff = y_new - y;
                let bspl = k1 * h - ydiff;
                self.rcont = [
                    y,
                    ydiff,
                    bspl,
                    ydiff - k13 * h - bspl,
                    sum([
                        (&k1, D41),
                        (&k6, D46),
                        (&k7, D47),
                        (&k8, D48),
                        (&k9, D49),
                        (&k10, D410),
                        (&k11, D411),
                        (&k12, D412),
                        (&k13, D413),
                        (&k14, D414),
                        (&k15, D415),
                        (&k16, D416),
                    ]) * h,
                    sum([
                        (&k1, D51),
                        (&k6, D56),
                        (&k7, D57),
                        (&k8, D58),
                        (&k9, D59),
                        (&k10, D510),
                        (&k11, D511),
                        (&k12, D512),
                        (&k13, D513),
                        (&k14, D514),
                        (&k15, D515),
                        (&k16, D516),
                    ]) * h,
                    sum([
                        (&k1, D61),
                        (&k6, D66),
                        (&k7, D67),
                        (&k8, D68),
                        (&k9, D69),
                        (&k10, D610),
                        (&k11, D611),
                        (&k12, D612),
                        (&k13, D613),
                        (&k14, D614),
                        (&k15, D615),
                        (&k16, D616),
                    ]) * h,
                    sum([
                        (&k1, D71),
                        (&k6, D76),
                        (&k7, D77),
                        (&k8, D78),
                        (&k9, D79),
                        (&k10, D710),
                        (&k11, D711),
                        (&k12, D712),
                        (&k13, D713),
                        (&k14, D714),
                        (&k15, D715),
                        (&k16, D716),
                    ]) * h,
                ];
                self.t_old = t;
                self.h_old = t_new - t;
                self.t = t_new;
                self.y = y_new;
                self.dy = k13;
                self.h = h_new;
                if !k13.iter().all(|v| v.is_finite()) {
                    return Err(OdeError::NonFinite { t: t_new });
                }
                return Ok(());
            }
            self.stats.rejected += 1;
            self.h = h / (1.0 / FAC_MIN).min(fac11 / SAFETY);
            self.rejected_last = true;
        }
    }

    /// The dense-output solution at `t` within the last accepted step
    /// `[t_prev, t]` (7th-order continuous extension, `CONTD8` of
    /// `dop853.f`; values outside the step are extrapolated and not
    /// accurate).
    pub fn dense(&self, t: f64) -> Vector<N> {
        if self.h_old == 0.0 {
            return self.y;
        }
        let s = (t - self.t_old) / self.h_old;
        let s1 = 1.0 - s;
        let [r0, r1, r2, r3, r4, r5, r6, r7] = &self.rcont;
        let conpar = r4 + (r5 + (r6 + r7 * s) * s1) * s;
        r0 + (r1 + (r2 + (r3 + conpar * s1) * s) * s1) * s
    }
}

stepper_common!(Dop853);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::ode::{Dopri5, Options};
    use std::f64::consts::TAU;

    /// A stage: its number, node and row of (stage, coefficient).
    type Row = (usize, f64, Vec<(usize, f64)>);

    /// The stages of the extended tableau, each with its node and its row of
    /// the Runge–Kutta matrix. Stage 13 is the new point itself (`c = 1`,
    /// row = the weights B).
    fn rows() -> Vec<Row> {
        vec![
            (2, C2, vec![(1, A21)]),
            (3, C3, vec![(1, A31), (2, A32)]),
            (4, C4, vec![(1, A41), (3, A43)]),
            (5, C5, vec![(1, A51), (3, A53), (4, A54)]),
            (6, C6, vec![(1, A61), (4, A64), (5, A65)]),
            (7, C7, vec![(1, A71), (4, A74), (5, A75), (6, A76)]),
            (
                8,
                C8,
                vec![(1, A81), (4, A84), (5, A85), (6, A86), (7, A87)],
            ),
            (
                9,
                C9,
                vec![(1, A91), (4, A94), (5, A95), (6, A96), (7, A97), (8, A98)],
            ),
            (
                10,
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
                11,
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
                12,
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
            (13, 1.0, weights()),
            (
                14,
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
                15,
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
                16,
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

    fn node(i: usize) -> f64 {
        if i == 1 {
            0.0
        } else {
            rows().iter().find(|r| r.0 == i).unwrap().1
        }
    }

    /// Σ_j w_j c_j^(k−1).
    fn moment(w: &[(usize, f64)], k: i32) -> f64 {
        w.iter().map(|&(j, b)| b * node(j).powi(k - 1)).sum()
    }

    /// The tableau's necessary conditions (Hairer et al. §II.2: the row sums
    /// and the quadrature conditions of the order): every stage's row sums
    /// to its node, `Σ b_j c_j^(k−1) = 1/k` for k = 1…8 (and not for 9); the
    /// 5th-order estimator's weights ER (= b − b̂) have vanishing moments for
    /// k = 1…5 but not 6; the 3rd-order formula BHH integrates c^(k−1)
    /// exactly for k = 1…3 but not 4. A coefficient mistyped in any digit that
    /// matters in double precision breaks one of these (they hold to ~1e-15).
    #[test]
    fn tableau_conditions() {
        for (i, c, row) in rows() {
            let sum: f64 = row.iter().map(|r| r.1).sum();
            assert!((sum - c).abs() < 1e-14, "stage {i}: row sum {sum} vs c {c}");
        }
        let b = weights();
        for k in 1..=8 {
            let m = moment(&b, k);
            assert!((m - 1.0 / k as f64).abs() < 1e-14, "b, k = {k}: {m}");
        }
        assert!((moment(&b, 9) - 1.0 / 9.0).abs() > 1e-6);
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
        for k in 1..=5 {
            assert!(moment(&er, k).abs() < 1e-14, "ER, k = {k}");
        }
        assert!(moment(&er, 6).abs() > 1e-6);
        let bhh = [(1, BHH1), (9, BHH2), (12, BHH3)];
        for k in 1..=3 {
            let m = moment(&bhh, k);
            assert!((m - 1.0 / k as f64).abs() < 1e-14, "BHH, k = {k}: {m}");
        }
        assert!((moment(&bhh, 4) - 0.25).abs() > 1e-6);
    }

    fn oscillator(_: f64, y: &Vector<2>) -> Vector<2> {
        Vector::<2>::new(y[1], -y[0])
    }

    /// Fixed steps `h` (h_init = h_max = h, tolerances so loose no step is
    /// rejected) over [0, 10] of y'' = −y from (1, 0): the largest error of
    /// the solution at the step ends, and of the dense output at every
    /// step's midpoint and quarter points, against (cos t, −sin t).
    fn fixed_step_errors(h: f64, eighth: bool) -> (f64, f64) {
        let opts = Options {
            rtol: 1.0,
            atol: 1.0,
            h_init: Some(h),
            h_max: h,
            max_steps: 1_000_000,
        };
        let exact = |t: f64| Vector::<2>::new(t.cos(), -t.sin());
        let (mut end, mut dense) = (0.0f64, 0.0f64);
        let mut check = |t: f64, t_prev: f64, y: &Vector<2>, at: &dyn Fn(f64) -> Vector<2>| {
            end = end.max((y - exact(t)).norm());
            for q in [0.25, 0.5, 0.75] {
                let tq = t_prev + q * (t - t_prev);
                dense = dense.max((at(tq) - exact(tq)).norm());
            }
        };
        let y0 = Vector::<2>::new(1.0, 0.0);
        if eighth {
            let mut s = Dop853::new(oscillator, 0.0, y0, 10.0, opts).unwrap();
            s.run(|s| check(s.t(), s.t_prev(), s.y(), &|t| s.dense(t)))
                .unwrap();
            assert_eq!(s.stats().rejected, 0);
            assert!(s.stats().accepted >= (10.0 / h) as usize);
        } else {
            let mut s = Dopri5::new(oscillator, 0.0, y0, 10.0, opts).unwrap();
            s.run(|s| check(s.t(), s.t_prev(), s.y(), &|t| s.dense(t)))
                .unwrap();
            assert_eq!(s.stats().rejected, 0);
        }
        (end, dense)
    }

    /// log₂ of the error ratio between successive halvings of the step.
    fn orders(errs: &[f64]) -> Vec<f64> {
        errs.windows(2).map(|e| (e[0] / e[1]).log2()).collect()
    }

    const STEPS: [f64; 3] = [1.0, 0.5, 0.25];

    /// The order of the method and of its dense output, error against step
    /// size on the harmonic oscillator (exact solution known): halving the
    /// step divides the global error by 2⁸ (observed order in [7.5, 8.6];
    /// errors from ~6e-7 down to ~1e-11, well above the ~1e-14 that rounding
    /// leaves after these 10–40 steps). The 7th-order continuous extension has
    /// local error O(h⁸), so the dense output's error falls at the same rate.
    #[test]
    fn order_eight_on_the_harmonic_oscillator() {
        let (ends, denses): (Vec<f64>, Vec<f64>) =
            STEPS.iter().map(|&h| fixed_step_errors(h, true)).unzip();
        eprintln!("DOP853 errors at h {STEPS:?}: ends {ends:?}, dense {denses:?}");
        for p in orders(&ends) {
            assert!((7.5..=8.6).contains(&p), "order {p}, errors {ends:?}");
        }
        for p in orders(&denses) {
            assert!(
                (7.5..=8.6).contains(&p),
                "dense order {p}, errors {denses:?}"
            );
        }
    }

    /// The negative case of the order test: Dormand–Prince 5(4) on the same
    /// fixed steps shows order ≈ 5 (4 for its dense output), outside the
    /// band — the test tells the orders apart.
    #[test]
    fn order_test_rejects_a_fifth_order_method() {
        let (ends, denses): (Vec<f64>, Vec<f64>) =
            STEPS.iter().map(|&h| fixed_step_errors(h, false)).unzip();
        eprintln!("DOPRI5 errors at h {STEPS:?}: ends {ends:?}, dense {denses:?}");
        for p in orders(&ends).into_iter().chain(orders(&denses)) {
            assert!(!(7.5..=8.6).contains(&p) && p < 6.0, "order {p}");
        }
    }

    fn opts(tol: f64) -> Options {
        Options {
            rtol: tol,
            atol: tol,
            max_steps: 1_000_000,
            ..Options::default()
        }
    }

    const TOLS: [f64; 4] = [1e-5, 1e-7, 1e-9, 1e-11];

    /// Log-log slope of error against tolerance between successive tolerances.
    fn slopes(errs: &[f64]) -> Vec<f64> {
        TOLS.windows(2)
            .zip(errs.windows(2))
            .map(|(t, e)| (e[1] / e[0]).ln() / (t[1] / t[0]).ln())
            .collect()
    }

    /// y'' = −y over 100 periods from (1, 0), adaptive: the global error
    /// shrinks with the tolerance (slope in [0.7, 1.3] per two decades: with
    /// error-per-step control an order-8 method gives ∝ tol^(7/8) plus the
    /// controller's discreteness) and stays within 1000·tol after the ~10³
    /// steps of 100 periods.
    #[test]
    fn harmonic_oscillator_100_periods() {
        let t_end = 100.0 * TAU;
        let mut errs = Vec::new();
        for tol in TOLS {
            let mut s = Dop853::new(
                oscillator,
                0.0,
                Vector::<2>::new(1.0, 0.0),
                t_end,
                opts(tol),
            )
            .unwrap();
            s.run(|_| {}).unwrap();
            let y = s.y();
            let err = ((y[0] - t_end.cos()).powi(2) + (y[1] + t_end.sin()).powi(2)).sqrt();
            assert!(err < 1000.0 * tol, "tol {tol}: err {err}");
            errs.push(err);
        }
        eprintln!("errors at tol {TOLS:?}: {errs:?}");
        for s in slopes(&errs) {
            assert!((0.7..=1.3).contains(&s), "slope {s}, errors {errs:?}");
        }
    }

    /// The restricted three-body problem's Arenstorf orbit (Hairer et al.
    /// §II.0, Eq. (0.1), the book's test of DOP853 in §II.10): periodic with
    /// period T = 17.0652165601579625588917206249, so y(T) = y(0). Its close
    /// approaches to the "Earth" amplify errors strongly, so the bound is
    /// loose (≤ 1e4·tol on the positions), but the return error must fall
    /// with the tolerance, by ≥ 10× over each two decades.
    #[test]
    fn arenstorf_orbit_closes() {
        const MU: f64 = 0.012277471;
        const T: f64 = 17.065_216_560_157_962_558_891_720_624_9;
        let f = |_: f64, y: &Vector<4>| {
            let mu1 = 1.0 - MU;
            let d1 = ((y[0] + MU).powi(2) + y[1].powi(2)).powf(1.5);
            let d2 = ((y[0] - mu1).powi(2) + y[1].powi(2)).powf(1.5);
            Vector::<4>::new(
                y[2],
                y[3],
                y[0] + 2.0 * y[3] - mu1 * (y[0] + MU) / d1 - MU * (y[0] - mu1) / d2,
                y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - MU * y[1] / d2,
            )
        };
        let y0 = Vector::<4>::new(0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24);
        let mut prev = f64::INFINITY;
        for tol in [1e-7, 1e-9, 1e-11] {
            let mut s = Dop853::new(f, 0.0, y0, T, opts(tol)).unwrap();
            s.run(|_| {}).unwrap();
            let err = ((s.y()[0] - y0[0]).powi(2) + (s.y()[1] - y0[1]).powi(2)).sqrt();
            eprintln!("tol {tol}: position error {err:e}, {:?}", s.stats());
            assert!(err < 1e4 * tol, "tol {tol}: err {err}");
            assert!(err < prev / 10.0, "tol {tol}: {err} after {prev}");
            prev = err;
        }
    }

    /// y'' + ω₀² y = F cos Ωt from rest (exact solution known): the dense
    /// output at every step's midpoint within 100·tol of the amplitude, and
    /// the evaluation count: 11 per attempted step, 4 more per accepted one
    /// (the next step's first stage and the dense output's three), 1 at the
    /// start and 1 for the starting-step estimate.
    #[test]
    fn forced_oscillator_dense_output_and_counts() {
        let (w0, w, f0) = (2.0f64, 0.7f64, 1.5f64);
        let exact = |t: f64| f0 * ((w * t).cos() - (w0 * t).cos()) / (w0 * w0 - w * w);
        let amp = 2.0 * f0 / (w0 * w0 - w * w);
        for tol in TOLS {
            let mut s = Dop853::new(
                |t, y: &Vector<2>| Vector::<2>::new(y[1], -w0 * w0 * y[0] + f0 * (w * t).cos()),
                0.0,
                Vector::<2>::zeros(),
                60.0,
                opts(tol),
            )
            .unwrap();
            let mut dense_err = 0.0f64;
            s.run(|s| {
                let tm = 0.5 * (s.t_prev() + s.t());
                dense_err = dense_err.max((s.dense(tm)[0] - exact(tm)).abs());
            })
            .unwrap();
            assert!(
                dense_err < 100.0 * tol * amp,
                "tol {tol}: dense {dense_err}"
            );
            let err = (s.y()[0] - exact(60.0)).abs();
            assert!(err < 100.0 * tol * amp, "tol {tol}: err {err}");
            let st = s.stats();
            assert_eq!(
                st.evaluations,
                11 * (st.accepted + st.rejected) + 4 * st.accepted + 2
            );
            // The dense output reproduces the step's ends.
            assert_eq!(s.dense(s.t()), *s.y());
            assert!((s.dense(s.t_prev()) - s.rcont[0]).norm() == 0.0);
        }
    }

    /// The starting step for a zero derivative is Hairer's h₁ = max(1e-6,
    /// 1e-3 h₀) = 1e-6 (h₀ = 1e-6 for a span ≥ 1), as for DOPRI5.
    #[test]
    fn starting_step_for_a_zero_derivative_is_one_micro_unit() {
        let mut s = Dop853::new(
            |_, _: &Vector<1>| Vector::<1>::zeros(),
            0.0,
            Vector::<1>::new(1.0),
            10.0,
            opts(1e-8),
        )
        .unwrap();
        s.step().unwrap();
        assert!((s.t() - 1e-6).abs() < 1e-18, "first step to t = {}", s.t());
    }

    /// A restart re-evaluates f once at the new point, counts it, and
    /// continues from the given state: y' = −y restarted at t ≈ 1 from
    /// 2e^(−t) ends at y(3) = 2e⁻³.
    #[test]
    fn restart_counts_its_evaluation_and_continues_from_the_new_state() {
        let calls = std::cell::Cell::new(0usize);
        let mut s = Dop853::new(
            |_, y: &Vector<1>| {
                calls.set(calls.get() + 1);
                -y
            },
            0.0,
            Vector::<1>::new(1.0),
            3.0,
            opts(1e-10),
        )
        .unwrap();
        while s.t() < 1.0 {
            s.step().unwrap();
        }
        let before = s.stats().evaluations;
        assert_eq!(before, calls.get());
        let t = s.t();
        s.restart(t, Vector::<1>::new(2.0 * (-t).exp())).unwrap();
        assert_eq!(s.stats().evaluations, before + 1);
        assert_eq!(s.t_prev(), t);
        assert!(s.locate(|_, y| y[0] - 1.0, 1e-12).unwrap().is_none());
        s.run(|_| {}).unwrap();
        assert_eq!(s.stats().evaluations, calls.get());
        assert!((s.y()[0] - 2.0 * (-3.0f64).exp()).abs() < 1e-9);
    }

    /// Zeros of sin t located on the dense output: every multiple of π in
    /// (0, 20], each to ≤ 1e-9 at tol 1e-10 (the solution's own phase error
    /// after ~3 periods, ~1e-10, dominates the interpolant's); and with one
    /// interior sample per step, the same roots.
    #[test]
    fn event_location_on_dense_output() {
        for interior in [EVENT_SAMPLES_DEFAULT, 1] {
            let mut s = Dop853::new(
                oscillator,
                0.0,
                Vector::<2>::new(0.0, 1.0),
                20.0,
                opts(1e-10),
            )
            .unwrap();
            let mut found = Vec::new();
            while !s.is_done() {
                s.step().unwrap();
                let mut ta = s.t_prev();
                while let Some(e) = s
                    .locate_sampled(|_, y| y[0], ta, s.t(), 1e-14, interior)
                    .unwrap()
                {
                    found.push(e.t);
                    ta = e.t + 1e-12;
                }
            }
            assert_eq!(found.len(), 6, "{found:?}");
            for (k, t) in found.iter().enumerate() {
                let exact = (k + 1) as f64 * std::f64::consts::PI;
                assert!((t - exact).abs() < 1e-9, "{t} vs {exact}");
            }
        }
    }

    const EVENT_SAMPLES_DEFAULT: usize = crate::physics::ode::EVENT_SAMPLES;

    #[test]
    fn limits_are_typed_errors() {
        let e = Dop853::new(
            oscillator,
            0.0,
            Vector::<2>::new(1.0, 0.0),
            1e6,
            Options {
                max_steps: 50,
                ..Options::default()
            },
        )
        .unwrap()
        .run(|_| {})
        .unwrap_err();
        assert!(matches!(e, OdeError::StepLimit { steps: 50, .. }), "{e}");
        // Blow-up at t = 1 of y' = y², y(0) = 1: never a hang.
        let e = Dop853::new(
            |_, y: &Vector<1>| Vector::<1>::new(y[0] * y[0]),
            0.0,
            Vector::<1>::new(1.0),
            2.0,
            opts(1e-8),
        )
        .unwrap()
        .run(|_| {})
        .unwrap_err();
        assert!(
            matches!(
                e,
                OdeError::StepTooSmall { .. }
                    | OdeError::NonFinite { .. }
                    | OdeError::StepLimit { .. }
            ),
            "{e}"
        );
        let bad = Options {
            rtol: 0.0,
            atol: 0.0,
            ..Options::default()
        };
        let one = Vector::<1>::new(1.0);
        assert!(matches!(
            Dop853::new(|_, y: &Vector<1>| *y, 0.0, one, 1.0, bad),
            Err(OdeError::InvalidOptions(_))
        ));
        assert!(matches!(
            Dop853::new(|_, y: &Vector<1>| *y, 1.0, one, 0.0, opts(1e-6)),
            Err(OdeError::InvalidOptions(_))
        ));
        assert!(matches!(
            Dop853::new(
                |_, _: &Vector<1>| Vector::<1>::new(f64::NAN),
                0.0,
                one,
                1.0,
                opts(1e-6)
            ),
            Err(OdeError::NonFinite { .. })
        ));
    }
}
