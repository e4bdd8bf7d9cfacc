//! The pure mathematics of `parachute.two_body`: the full nonlinear two-body
//! Eq. (1) of "Effect of Suspension Line Elasticity on Parachute Loads",
//! integrated numerically, and the linearised damping of the post-inflation
//! load oscillation (the physics behind the Note's Eq. (4) and Fig. 3).
//!
//! # Model — Eq. (1) as written, plus two options
//!
//! `x₁` parachute, `x₂` payload (positive along the flight path), line
//! elongation `ξ = x₂ − x₁`, velocities `v₁ = ẋ₁`, `v₂ = ẋ₂`:
//!
//! * `m₁ v̇₁ = −½ ρ v₁|v₁| C_DS(t) + F + m₁ g_∥`
//! * `m₂ v̇₂ = −F + m₂ g_∥`
//! * `F = k ξ` (with the `slack` option: `F = k max(ξ, 0)`, a line that
//!   carries no compression);
//! * `C_DS(t) = C_DS_o (t/t_f)ⁿ` for `t ≤ t_f`, then `C_DS_o` (the Note's
//!   `f(t/t_f)`);
//! * `g_∥ = −g₀ sin γ` when a flight-path angle γ is given (γ > 0 climbing,
//!   −90° straight down); otherwise 0, as in the Note ("gravity has been
//!   neglected since it acts uniformly on the entire system"). Density is held
//!   at its deployment value throughout (the Note's constant ρ).
//!
//! At snatch (`t = 0`): `ξ = ξ̇ = 0`, `v₁ = v₂ = V_s = √(2 q_s/ρ)`.
//!
//! The integrated state is `y = (ξ, ξ̇, v₂, J)` with `v₁ = v₂ − ξ̇` and `J` the
//! drag impulse `∫ D dt` (for the momentum bookkeeping check). Carrying `ξ̇`
//! rather than `v₁` keeps the small relative motion free of cancellation when
//! `V_s` is large. `ξ̈ = v̇₂ − v̇₁ = D/m₁ − F (1/m₁ + 1/m₂)`.
//!
//! The normalised payload force is `E = F/(q_s C_DS_o)` (the Note's
//! Nomenclature, `E = m₂ẍ₂/(q_s C_DS_o)` with gravity left out). Its steady
//! value is `(m₂/(m₁+m₂)) q/q_s`, → 1 in the infinite-mass limit.
//!
//! Integration: [`crate::physics::ode::Dop853`] (Dormand–Prince 8(5,3), its
//! 7th-order dense output), in two segments split at `t_f` (where `C_DS` has a
//! kink), with the step limited to `T/4`; the extrema of `E` are the roots of
//! `ξ̇` located on the dense output (its sign checked at each step's ends and
//! at interior points at most `T/16` apart, the midpoint at least); with
//! `slack`, the integration restarts at every root of `ξ` (where `F` has a
//! kink).
//!
//! # The damping of the load oscillation (the Note's Eq. (4), re-derived)
//!
//! Eq. (1) combine exactly to `ξ̈ + ω² ξ = ρ v₁² C_DS/(2 m₁)` (taut line,
//! `ω² = k/m₁ + k/m₂`). The Note writes `v₁ = ξ̇/φ` with `φ = v₂/v₁ − 1` and
//! obtains its Eq. (4), `ξ̈ − (ρ C_DS_o ξ̇/(2 m₁ φ²)) ξ̇ + ω² ξ = 0`: an identity
//! whose "damping" coefficient `−ρ C_DS_o ξ̇/(2m₁φ²)` is ∝ ρ and changes sign
//! with ξ̇ (the Note's "energy is added and then dissipated"). Writing instead
//! `v₁ = v₂ − ξ̇` and expanding, `ρ v₁² C_DS_o/(2m₁) = ρ C_DS_o v₂²/(2m₁) −
//! (ρ C_DS_o v₂/m₁) ξ̇ + O(ξ̇²)`: a steady forcing (the mean drag) plus a
//! genuine viscous damping `b ξ̇` with `b = ρ C_DS_o V/m₁`, always dissipative.
//!
//! Coupling the payload's response `δv̇₂ = −k δξ/m₂` and freezing the slow
//! velocity decay, small perturbations about the decelerating state obey
//! `s³ + b s² + ω² s + b k/m₂ = 0`. Its real root `r ∈ (−b, 0)` is the slow
//! velocity mode; the complex pair `s² + P s + Q = 0` (`P = b + r`,
//! `Q = ω² + rP`) is the load oscillation, with damping ratio `ζ = P/(2√Q)`
//! and logarithmic decrement `δ = 2π (P/2)/ω_d`, `ω_d = √(Q − P²/4)`. For small
//! `b`, `ζ ≈ (b/2ω) m₂/(m₁+m₂)`; in the infinite-mass limit `ζ = ρ V C_DS_o/(2m₁ω)`.
//! At a fixed dynamic pressure `ρV = √(2 q_s ρ)`, so `ζ ∝ √ρ`: the thinner the
//! air, the less damped the oscillation — the Note's altitude effect.
//! [`linear_damping`] evaluates this about the post-inflation equilibrium:
//! `V` is the centre-of-mass velocity at full inflation
//! ([`equilibrium_velocity`]), about which the relative velocity oscillates
//! with zero mean — not the parachute's momentary velocity at `t_f`, which
//! still lags the payload's by the inflation transient's `ξ̇` and would
//! under-predict the damping (by 2–8 % on a Fig. 3-like system).
//!
//! # Measured decrement
//!
//! From the extrema `E₀, E₁, …` after full inflation (the first is the opening
//! peak): heights `hᵢ = |Eᵢ₊₁ − Eᵢ|`, summed in pairs `sᵢ = hᵢ + hᵢ₊₁` (a slow
//! linear drift of the mean load, from the decaying `q`, cancels in each pair),
//! and `δ = ln(s₀/s₂)` over the first period after the opening peak (the
//! extrema `E₀ … E₄`). When fewer extrema exist — the oscillation has merged
//! into the slow fall of the mean load, or the system is overdamped — no
//! decrement is reported.

use crate::physics::constants::STANDARD_GRAVITY;
use crate::physics::ode::{Dop853, OdeError, Options, Stats, Vector};
use crate::physics::roots::{self, Tolerance};
use std::f64::consts::{PI, TAU};

/// Largest number of oscillation periods integrated after full inflation.
pub const MAX_CYCLES: f64 = 2000.0;
/// Step attempts allowed (a generous bound for `MAX_CYCLES` at rtol 1e-13).
pub const MAX_STEPS: usize = 2_000_000;
/// Extrema heights below this (in units of E) are not used for the decrement:
/// they are too close to the integration error.
pub const HEIGHT_FLOOR: f64 = 1e-6;
/// Periods over which the decrement is measured (the first cycle after the
/// opening peak: a fixed window, so the measure varies smoothly across a
/// sweep).
const DECREMENT_PERIODS: usize = 1;
/// Extrema kept after full inflation (2m + 3 for m periods).
const KEPT: usize = 2 * DECREMENT_PERIODS + 3;

/// Physical inputs, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Air density ρ [kg/m³] (constant).
    pub rho: f64,
    /// Snatch velocity V_s [m/s] (q_s = ρ V_s²/2).
    pub v_s: f64,
    /// Parachute mass m₁ [kg].
    pub m1: f64,
    /// Payload mass m₂ [kg].
    pub m2: f64,
    /// Line spring constant k [N/m].
    pub k: f64,
    /// Drag area at full inflation C_DS_o [m²].
    pub cds: f64,
    /// Filling time t_f [s].
    pub t_f: f64,
    /// Drag-area exponent n.
    pub n: f64,
    /// End of the integration [s] (> t_f).
    pub t_end: f64,
    /// Flight-path angle γ [rad]; `None`: gravity neglected.
    pub gamma: Option<f64>,
    /// Line carries no compression.
    pub slack: bool,
    /// Relative tolerance of the integration.
    pub rtol: f64,
    /// Points of the force history (0 for none).
    pub samples: usize,
}

impl Params {
    pub fn q_s(&self) -> f64 {
        0.5 * self.rho * self.v_s * self.v_s
    }
    pub fn omega(&self) -> f64 {
        (self.k / self.m1 + self.k / self.m2).sqrt()
    }
    pub fn period(&self) -> f64 {
        TAU / self.omega()
    }
}

/// The linearised damping of the load oscillation (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    /// Damping ratio ζ of the oscillatory pair.
    pub zeta: f64,
    /// Logarithmic decrement 2πσ/ω_d per period; `None` when ζ ≥ 1.
    pub log_decrement: Option<f64>,
    /// Damped angular frequency ω_d; `None` when ζ ≥ 1.
    pub omega_d: Option<f64>,
}

/// Why a case could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TwoBodyError {
    #[error("invalid parameter: {0}")]
    Invalid(String),
    #[error("integration failed: {0}")]
    Ode(#[from] OdeError),
}

/// The result of one integration.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Peak of E over [0, t_end].
    pub e_max: f64,
    /// Time of the peak [s].
    pub t_max: f64,
    /// Measured logarithmic decrement after full inflation (module docs).
    pub log_decrement: Option<f64>,
    /// Periods it was measured over (1), 0 if not measured.
    pub decrement_periods: usize,
    /// Linearised damping about the post-inflation equilibrium
    /// ([`equilibrium_velocity`] at full inflation).
    pub damping: Damping,
    /// Payload and parachute velocity at t_end [m/s].
    pub v2_end: f64,
    pub v1_end: f64,
    /// Drag impulse ∫ D dt over [0, t_end] [N s].
    pub impulse: f64,
    /// E at t_end.
    pub e_end: f64,
    /// Whether the line went slack after full inflation (slack option).
    pub went_slack: bool,
    /// Local extrema of E after full inflation, up to t_end (a load
    /// oscillation that has died out into the slow drift leaves none).
    pub extrema_after_tf: usize,
    /// (t/t_f, E) on a uniform grid of `samples` points over [0, t_end].
    pub history: Vec<(f64, f64)>,
    /// Step counters summed over all segments (accepted and rejected steps,
    /// right-hand-side evaluations).
    pub stats: Stats,
}

/// Linearised damping of the load oscillation about a state of parachute
/// velocity `v1` (module docs: the cubic `s³ + b s² + ω² s + b k/m₂`).
///
/// For `b ≫ ω` (a canopy whose drag pins it to the air) the oscillatory pair
/// tends to `s² + (ω²/b) s + k/m₂`: the payload bouncing on the line at
/// `√(k/m₂)`, lightly damped again — the linearisation covers that too.
pub fn linear_damping(rho: f64, cds: f64, v1: f64, m1: f64, m2: f64, k: f64) -> Damping {
    let b = rho * cds * v1.abs() / m1;
    let w2 = k / m1 + k / m2;
    let c = b * k / m2;
    // A real root in [−L, 0]: p(0) = c ≥ 0 and, with L beyond Cauchy's bound
    // 1 + max(b, ω², c) on every root's modulus, p(−L) < 0. Deflating by it
    // leaves the quadratic s² + P s + Q: a complex pair (the oscillation), or
    // two more real roots (overdamped, ζ ≥ 1) — whichever real root was found.
    let p = |s: f64| ((s + b) * s + w2) * s + c;
    let lim = 1.0 + b.max(w2).max(c);
    let r = if c > 0.0 {
        roots::brent(
            p,
            -lim,
            0.0,
            Tolerance {
                abs: 0.0,
                rel: 4.0 * f64::EPSILON,
                max_iterations: 200,
            },
        )
        .unwrap_or(0.0)
    } else {
        0.0
    };
    let big_p = b + r;
    let big_q = w2 + r * big_p;
    let zeta = big_p / (2.0 * big_q.sqrt());
    let disc = big_q - 0.25 * big_p * big_p;
    if zeta < 1.0 && disc > 0.0 {
        let wd = disc.sqrt();
        Damping {
            zeta,
            log_decrement: Some(PI * big_p / wd),
            omega_d: Some(wd),
        }
    } else {
        Damping {
            zeta,
            log_decrement: None,
            omega_d: None,
        }
    }
}

/// The velocity the post-inflation oscillation settles about: the centre of
/// mass velocity `V = (m₁v₁ + m₂v₂)/(m₁ + m₂)` at full inflation.
///
/// The line force is internal, so it leaves `V` unchanged; only the drag
/// (slowly, at `D/(m₁+m₂)`) decelerates it. About the decelerating
/// equilibrium both bodies move at `V` and the relative velocity `ξ̇`
/// oscillates about zero: `v₁ = V − ξ̇ m₂/(m₁+m₂)`, `v₂ = V + ξ̇ m₁/(m₁+m₂)`.
/// Linearising the drag `½ρC_DS_o v₁²` about `v₁ = V` (not about the
/// parachute's instantaneous velocity at `t_f`, which lags `V` by the
/// momentary `ξ̇`) gives the damping of [`linear_damping`]. For `m₂ ≫ m₁`,
/// `V` is the payload's velocity.
pub fn equilibrium_velocity(m1: f64, m2: f64, v1: f64, v2: f64) -> f64 {
    (m1 * v1 + m2 * v2) / (m1 + m2)
}

fn check(p: &Params) -> Result<(), TwoBodyError> {
    let pos = [
        ("rho", p.rho),
        ("V_s", p.v_s),
        ("m1", p.m1),
        ("m2", p.m2),
        ("k", p.k),
        ("CdS", p.cds),
        ("t_f", p.t_f),
        ("n", p.n),
    ];
    for (name, v) in pos {
        if !(v.is_finite() && v > 0.0) {
            return Err(TwoBodyError::Invalid(format!(
                "`{name}` must be finite and > 0 (got {v})"
            )));
        }
    }
    if !(p.t_end.is_finite() && p.t_end > p.t_f) {
        return Err(TwoBodyError::Invalid(format!(
            "t_end = {} s must exceed t_f = {} s",
            p.t_end, p.t_f
        )));
    }
    let cycles = (p.t_end - p.t_f) / p.period();
    if cycles > MAX_CYCLES {
        return Err(TwoBodyError::Invalid(format!(
            "t_end covers {cycles:.0} oscillation periods after full inflation; at most {MAX_CYCLES} are integrated (shorten t_end_tf)"
        )));
    }
    if let Some(g) = p.gamma
        && !(g.is_finite() && g.abs() <= 0.5 * PI + 1e-12)
    {
        return Err(TwoBodyError::Invalid(format!(
            "flight-path angle {g} rad must lie in [-90°, 90°]"
        )));
    }
    Ok(())
}

/// Keeps the first extrema after full inflation, the running maximum and
/// the force history, without allocating per step.
struct Tracker {
    t_f: f64,
    kept: [f64; KEPT],
    n_kept: usize,
    n_after: usize,
    e_max: f64,
    t_max: f64,
    history: Vec<(f64, f64)>,
    samples: usize,
    t_end: f64,
    next_sample: usize,
    went_slack: bool,
}

impl Tracker {
    fn extremum(&mut self, t: f64, e: f64) {
        if e > self.e_max {
            self.e_max = e;
            self.t_max = t;
        }
        if t > self.t_f {
            self.n_after += 1;
        }
        if t > self.t_f && self.n_kept < KEPT {
            self.kept[self.n_kept] = e;
            self.n_kept += 1;
        }
    }
    fn sample_time(&self, i: usize) -> f64 {
        self.t_end * i as f64 / (self.samples - 1) as f64
    }
    /// Record history samples in `(.., t_hi]` from `value(t)`.
    fn sample_until(&mut self, t_hi: f64, mut value: impl FnMut(f64) -> f64) {
        while self.next_sample < self.samples {
            let ts = self.sample_time(self.next_sample);
            if ts > t_hi {
                break;
            }
            self.history.push((ts / self.t_f, value(ts)));
            self.next_sample += 1;
        }
    }
    fn decrement(&self) -> (Option<f64>, usize) {
        if self.went_slack {
            return (None, 0);
        }
        let e = &self.kept[..self.n_kept];
        let height = |i: usize| (e[i + 1] - e[i]).abs();
        // s_i = h_i + h_(i+1) needs extrema i..=i+2; s_(2m) needs 2m + 3 of them.
        let m = DECREMENT_PERIODS;
        if e.len() >= 2 * m + 3 {
            let s0 = height(0) + height(1);
            let sm = height(2 * m) + height(2 * m + 1);
            if height(2 * m).min(height(2 * m + 1)) > HEIGHT_FLOOR {
                return (Some((s0 / sm).ln() / m as f64), m);
            }
        }
        (None, 0)
    }
}

/// The absolute tolerance of the integration: rtol times the steady
/// elongation q_s CdS/k (the smallest natural scale: ξ̇ ~ ωξ, v ~ V_s and
/// J ~ q_s CdS t are larger), so components passing through zero (ξ̇ at every
/// extremum) are controlled relative to the load, not to their momentary
/// value.
pub fn atol(p: &Params) -> f64 {
    p.rtol * (p.q_s() * p.cds / p.k).min(p.v_s)
}

/// The largest step, a quarter of the natural period (extrema of E are
/// about half a period apart). It bounds the sign checks per step for the
/// extrema (see [`SIGN_CHECKS_PER_PERIOD`]) and lets the tolerance set the
/// step: at an eighth of the period, Dormand–Prince 8(5,3) would run at the
/// cap for every rtol ≥ 1e-7 (the same answers at 1e-5 and 1e-7).
pub fn h_max(p: &Params) -> f64 {
    p.period() / 4.0
}

/// The sign of ξ̇ is checked on the dense output at points at most T/16
/// apart (at each step's ends and midpoint at least), so two extrema of E
/// closer than that within one step — a near-grazing pair where the
/// oscillation has merged into the drift — are the only ones that can be
/// missed. (The oscillation's own extrema are ~T/2 apart.)
pub const SIGN_CHECKS_PER_PERIOD: f64 = 16.0;

/// Interior sign checks in a step of length `h`: the fewest that leave no
/// gap wider than `T/SIGN_CHECKS_PER_PERIOD`, and at least the midpoint
/// (1 for h ≤ T/8, 3 at the largest step T/4).
fn interior_sign_checks(h: f64, period: f64) -> usize {
    ((h * SIGN_CHECKS_PER_PERIOD / period).ceil() as usize).max(2) - 1
}

/// Integrate Eq. (1) for one case.
pub fn solve(p: &Params) -> Result<Solution, TwoBodyError> {
    check(p)?;
    let q_s = p.q_s();
    let norm = 1.0 / (q_s * p.cds);
    let g_par = p.gamma.map_or(0.0, |g| -STANDARD_GRAVITY * g.sin());
    let (inv_m1, inv_m2) = (1.0 / p.m1, 1.0 / p.m2);
    let half_rho_cds = 0.5 * p.rho * p.cds;
    let period = p.period();
    // The drag-area growth (t/t_f)ⁿ, evaluated at every stage during
    // inflation: for a whole n (the Note's n = 1, 2, 3) by repeated
    // multiplication (`powi`, within a few ulps of `powf` and far cheaper).
    let whole_n = (p.n.fract() == 0.0 && p.n <= 16.0).then_some(p.n as i32);
    let growth = move |x: f64| match whole_n {
        Some(k) => x.powi(k),
        None => x.powf(p.n),
    };
    let force = move |xi: f64| if p.slack { p.k * xi.max(0.0) } else { p.k * xi };
    let rhs = move |t: f64, y: &Vector<4>| {
        let f = if t < p.t_f { growth(t / p.t_f) } else { 1.0 };
        let v1 = y[2] - y[1];
        let drag = half_rho_cds * f * v1 * v1.abs();
        let fl = force(y[0]);
        Vector::<4>::new(
            y[1],
            drag * inv_m1 - fl * (inv_m1 + inv_m2),
            -fl * inv_m2 + g_par,
            drag,
        )
    };
    let opts = Options {
        rtol: p.rtol,
        atol: atol(p),
        h_init: None,
        h_max: h_max(p),
        max_steps: MAX_STEPS,
    };
    let samples = p.samples.max(2);
    let mut tr = Tracker {
        t_f: p.t_f,
        kept: [0.0; KEPT],
        n_kept: 0,
        n_after: 0,
        e_max: 0.0,
        t_max: 0.0,
        history: Vec::with_capacity(samples),
        samples,
        t_end: p.t_end,
        next_sample: 0,
        went_slack: false,
    };
    let e_of = |y: &Vector<4>| force(y[0]) * norm;
    let mut y = Vector::<4>::new(0.0, 0.0, p.v_s, 0.0);
    let mut stats = Stats::default();
    let mut damping = None;
    let t_tol = 1e-12 * p.t_end;
    let mut last_restart = f64::NEG_INFINITY;
    for (t0, t1) in [(0.0, p.t_f), (p.t_f, p.t_end)] {
        let mut s = Dop853::new(rhs, t0, y, t1, opts)?;
        if t0 == 0.0 {
            tr.sample_until(0.0, |_| 0.0);
        }
        while !s.is_done() {
            s.step()?;
            // With a slack line, stop at the first root of ξ in this step.
            let mut t_hi = s.t();
            let mut restart = None;
            // A root within a few t_tol of the last restart is that same
            // root again (ξ restarts at ≈ 0 with either sign): skip it, or
            // the integration would restart there forever.
            if p.slack
                && let Some(ev) = s.locate_in(
                    |_, y| y[0],
                    s.t_prev().max(last_restart + 4.0 * t_tol),
                    s.t(),
                    t_tol,
                )?
                && ev.t < s.t()
            {
                t_hi = ev.t;
                restart = Some(ev);
                if ev.t > p.t_f {
                    tr.went_slack = true;
                }
            }
            // Extrema of E: roots of ξ̇ in (t_prev, t_hi].
            // Resume just past each root found (Brent brackets it to t_tol, so
            // the sign there is not reliable); at most 8 per step, never a hang
            // (h ≤ T/4 while extrema of an oscillation are ~T/2 apart).
            let interior = interior_sign_checks(s.t() - s.t_prev(), period);
            let mut ta = s.t_prev();
            for _ in 0..8 {
                let Some(ev) = s.locate_sampled(|_, y| y[1], ta, t_hi, t_tol, interior)? else {
                    break;
                };
                tr.extremum(ev.t, e_of(&ev.y));
                ta = ev.t + 4.0 * t_tol;
            }
            tr.sample_until(t_hi, |t| e_of(&s.dense(t)));
            if let Some(ev) = restart {
                s.restart(ev.t, ev.y)?;
                last_restart = ev.t;
            }
        }
        let st = s.stats();
        stats.accepted += st.accepted;
        stats.rejected += st.rejected;
        stats.evaluations += st.evaluations;
        y = *s.y();
        if damping.is_none() {
            let v = equilibrium_velocity(p.m1, p.m2, y[2] - y[1], y[2]);
            damping = Some(linear_damping(p.rho, p.cds, v, p.m1, p.m2, p.k));
        }
    }
    let e_end = e_of(&y);
    if e_end > tr.e_max {
        tr.e_max = e_end;
        tr.t_max = p.t_end;
    }
    tr.sample_until(f64::INFINITY, |_| e_end);
    let (log_decrement, decrement_periods) = tr.decrement();
    let mut history = tr.history;
    if p.samples == 0 {
        history.clear();
    }
    Ok(Solution {
        e_max: tr.e_max,
        t_max: tr.t_max,
        log_decrement,
        decrement_periods,
        damping: damping.expect("two segments ran"),
        v2_end: y[2],
        v1_end: y[2] - y[1],
        impulse: y[3],
        e_end,
        went_slack: tr.went_slack,
        extrema_after_tf: tr.n_after,
        history,
        stats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::atmosphere;

    /// The bundled Fig. 3 system (inputs/parachute_fig3.csv), SI.
    fn fig3(alt_ft: f64) -> Params {
        let rho = atmosphere::density(alt_ft * 0.3048).unwrap();
        let q = 40.0 * 4.448_221_615_260_5 / 0.3048f64.powi(2);
        let mut p = Params {
            rho,
            v_s: (2.0 * q / rho).sqrt(),
            m1: 4.0 * 0.453_592_37,
            m2: 1000.0 * 0.453_592_37,
            k: 500.0 * 4.448_221_615_260_5 / 0.3048,
            cds: 10.0 * 0.3048f64.powi(2),
            t_f: 0.1,
            n: 2.0,
            t_end: 0.0,
            gamma: None,
            slack: false,
            rtol: 1e-9,
            samples: 0,
        };
        p.t_end = p.t_f + 8.0 * p.period();
        p
    }

    /// (a) Infinite-mass, constant-velocity limit: with m₂ = 10¹² m₁ and
    /// V_s = 10⁹ m/s (ρ = 2q/V² tiny), the relative velocity ξ̇/V_s ~ 1e-8
    /// and the payload's deceleration is negligible, so Eq. (1) reduces to
    /// Eq. (2) with the error of the reduction ≲ 1e-8. E·(m₁+m₂)/m₂ must then
    /// match `parachute.linear`'s closed form (and its general real-n path) at
    /// every history sample to ≤ 1e-6 (the required bound; integration at
    /// rtol 1e-12 contributes ~1e-10).
    #[test]
    fn a_infinite_mass_limit_matches_linear_closed_form() {
        use crate::solvers::parachute::linear::model as linear_model;
        for (n, t_f) in [(1.0, 0.05), (2.0, 0.05), (3.0, 0.2), (2.5, 0.013)] {
            let q: f64 = 1000.0;
            let v_s: f64 = 1e9;
            let mut p = Params {
                rho: 2.0 * q / (v_s * v_s),
                v_s,
                m1: 1.0,
                m2: 1e12,
                k: 1e4,
                cds: 1.0,
                t_f,
                n,
                t_end: 0.0,
                gamma: None,
                slack: false,
                rtol: 1e-12,
                samples: 601,
            };
            p.t_end = t_f + 4.0 * p.period();
            let s = solve(&p).unwrap();
            let w = p.omega();
            let share = p.m2 / (p.m1 + p.m2);
            let mut worst = 0.0f64;
            for &(x, e) in &s.history {
                let lin = linear_model::state(n, w * x * t_f, w * t_f).unwrap().e;
                worst = worst.max((e / share - lin).abs());
            }
            assert!(worst <= 1e-6, "n = {n}: worst |E - E_linear| = {worst:e}");
            let m = linear_model::amplification(n, t_f / p.period()).unwrap().m;
            assert!(
                (s.e_max / share - m).abs() <= 1e-6,
                "n = {n}: {} vs {m}",
                s.e_max
            );
        }
    }

    /// (b) Momentum bookkeeping (no gravity): the drag impulse ∫D dt (carried
    /// in the state) equals the momentum lost, m₁ΔV₁ + m₂ΔV₂. Both sides are
    /// integrated quantities; the line force cancels between the bodies, so
    /// any sign or mass slip in Eq. (1) breaks it. The RK update preserves
    /// this linear invariant exactly, so the bound is rounding (≤ 1e-10
    /// relative). Independently, the payload's momentum loss m₂ΔV₂ equals the
    /// line-force impulse q_s C_DS_o ∫E dt, the latter by Simpson's rule over
    /// the dense-output force history (2001 points, ~220 per period: Simpson's
    /// error there is ~1e-9 relative; bound 1e-6).
    #[test]
    fn b_momentum_bookkeeping() {
        for alt in [0.0, 30_480.0] {
            let mut p = fig3(alt / 0.3048);
            p.samples = 2001;
            let s = solve(&p).unwrap();
            let lost = p.m1 * (p.v_s - s.v1_end) + p.m2 * (p.v_s - s.v2_end);
            assert!(
                (lost - s.impulse).abs() <= 1e-10 * s.impulse,
                "{lost} vs {}",
                s.impulse
            );
            let h = p.t_end / 2000.0;
            let mut sum = 0.0;
            for (i, (_, e)) in s.history.iter().enumerate() {
                let w = if i == 0 || i == 2000 {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                sum += w * e;
            }
            let line_impulse = sum * h / 3.0 * p.q_s() * p.cds;
            let payload = p.m2 * (p.v_s - s.v2_end);
            assert!(
                (line_impulse - payload).abs() <= 1e-6 * payload,
                "{line_impulse} vs {payload}"
            );
        }
    }

    /// (c) Convergence: E_max, t_max, the measured decrement and V_end at
    /// rtol 1e-5 … 1e-11 approach the rtol 1e-13 values, each within
    /// 1000·rtol (the global-error constant of the ODE tests is ~10–200), and
    /// the E_max error shrinks by ≥ 10× over every two decades.
    #[test]
    fn c_converges_as_tolerance_tightens() {
        for alt_ft in [0.0, 100_000.0] {
            let mut p = fig3(alt_ft);
            p.rtol = 1e-13;
            let r = solve(&p).unwrap();
            let mut prev = f64::INFINITY;
            for tol in [1e-5, 1e-7, 1e-9, 1e-11] {
                p.rtol = tol;
                let s = solve(&p).unwrap();
                let de = (s.e_max - r.e_max).abs();
                assert!(
                    de <= 1e3 * tol,
                    "alt {alt_ft}, tol {tol}: E_max off by {de:e}"
                );
                assert!((s.t_max - r.t_max).abs() <= 1e3 * tol * p.t_end);
                let dd = (s.log_decrement.unwrap() - r.log_decrement.unwrap()).abs();
                assert!(
                    dd <= 1e3 * tol,
                    "alt {alt_ft}, tol {tol}: decrement off by {dd:e}"
                );
                assert!((s.v2_end - r.v2_end).abs() <= 1e3 * tol * p.v_s);
                if tol < 1e-5 {
                    assert!(
                        de <= prev / 10.0 || de < 1e-12,
                        "tol {tol}: {de:e} after {prev:e}"
                    );
                }
                prev = de;
            }
        }
    }

    /// (d) Where damping is light (ζ ≤ 0.06: the Fig. 3 system from
    /// 80,000 ft up) the measured decrement matches the linearised one within
    /// 3 % (the residual is the amplitude-dependent ξ̇² term and the slow
    /// decay of V within the measuring window; both shrink with ζ). A
    /// heavier-damped case (sea level, ζ ≈ 0.26) is reported for contrast
    /// with a looser 15 % bound.
    #[test]
    fn d_measured_decrement_matches_linearisation() {
        for alt_ft in [80_000.0, 100_000.0, 120_000.0, 150_000.0] {
            let s = solve(&fig3(alt_ft)).unwrap();
            assert!(s.damping.zeta <= 0.06, "{alt_ft}: ζ = {}", s.damping.zeta);
            let (m, l) = (s.log_decrement.unwrap(), s.damping.log_decrement.unwrap());
            assert!(
                (m / l - 1.0).abs() <= 0.03,
                "{alt_ft} ft: measured {m}, linear {l}"
            );
            assert_eq!(s.decrement_periods, 1);
        }
        let s = solve(&fig3(0.0)).unwrap();
        let (m, l) = (s.log_decrement.unwrap(), s.damping.log_decrement.unwrap());
        assert!(
            (m / l - 1.0).abs() <= 0.15,
            "sea level: measured {m}, linear {l}"
        );
    }

    /// The issue-tracker's Fig. 3-like system (m₁ 16 kg, m₂ 1e6 kg, C_DS_o
    /// 10 m², q 2000 Pa, k 15,791 N/m, t_f 0.2 s, n 2) at `alt_ft`.
    fn fig3_like(alt_ft: f64) -> Params {
        let rho = atmosphere::density(alt_ft * 0.3048).unwrap();
        let mut p = Params {
            rho,
            v_s: (2.0 * 2000.0 / rho).sqrt(),
            m1: 16.0,
            m2: 1e6,
            k: 15_791.0,
            cds: 10.0,
            t_f: 0.2,
            n: 2.0,
            t_end: 0.0,
            gamma: None,
            slack: false,
            rtol: 1e-10,
            samples: 0,
        };
        p.t_end = p.t_f + 8.0 * p.period();
        p
    }

    /// Linearised about the post-inflation equilibrium, the decrement agrees
    /// with the measured one within 0.5 % where damping is light (≥ 50,000 ft
    /// on the Fig. 3-like system, ζ ≤ 0.27). The residual is the quadratic
    /// drag term `½ρC_DS_o ξ̇²/m₁`, symmetric in ξ̇ and so second order in
    /// ξ̇/V (≲ 0.1 % at 50,000 ft), and the slow velocity decay within the
    /// window (D/(m₁+m₂) ≈ 0.02 m/s², negligible). Linearising about the
    /// parachute's momentary velocity at t_f instead misses by 2–8 %, so the
    /// bound tells the two states apart.
    #[test]
    fn decrement_linearised_about_equilibrium_within_half_percent() {
        for alt_ft in [50_000.0, 60_000.0, 80_000.0, 100_000.0, 120_000.0] {
            let p = fig3_like(alt_ft);
            let s = solve(&p).unwrap();
            let (m, l) = (s.log_decrement.unwrap(), s.damping.log_decrement.unwrap());
            assert!(
                (l / m - 1.0).abs() <= 0.005,
                "{alt_ft} ft: measured {m}, linearised {l}"
            );
        }
    }

    /// ζ → C_DS_o √(qρ/2)/(m₁ω) = ρ V C_DS_o/(2m₁ω) for m₂ ≫ m₁ (V the
    /// payload's speed): the small-b expansion of the cubic, relative
    /// correction O(b/ω)² + m₁/m₂; at 100,000 ft b/ω ≈ 0.17 gives ≲ 1.5 %;
    /// at 150,000 ft (b/ω ≈ 0.04) ≲ 0.1 %.
    #[test]
    fn zeta_tends_to_infinite_mass_limit() {
        for (alt_ft, tol) in [(100_000.0, 0.015), (150_000.0, 1e-3)] {
            let p = fig3_like(alt_ft);
            let s = solve(&p).unwrap();
            let limit = p.cds * (2000.0 * p.rho / 2.0).sqrt() / (p.m1 * p.omega());
            assert!(
                (s.damping.zeta / limit - 1.0).abs() <= tol,
                "{alt_ft} ft: ζ {} vs {limit}",
                s.damping.zeta
            );
        }
    }

    /// The negative case of the check above: linearised about the
    /// parachute's momentary velocity at t_f, the decrement falls short of
    /// the measured one by more than 2 % at 50,000 and 100,000 ft (7.6 % and
    /// 2.4 %), far outside the 0.5 % bound.
    #[test]
    fn momentary_velocity_linearisation_misses() {
        for alt_ft in [50_000.0, 100_000.0] {
            let p = fig3_like(alt_ft);
            let measured = solve(&p).unwrap().log_decrement.unwrap();
            let mut at_tf = p;
            at_tf.t_end = p.t_f * (1.0 + 1e-9);
            let v1 = solve(&at_tf).unwrap().v1_end;
            let momentary = linear_damping(p.rho, p.cds, v1, p.m1, p.m2, p.k)
                .log_decrement
                .unwrap();
            assert!(
                momentary / measured < 0.98,
                "{alt_ft} ft: {momentary} vs {measured}"
            );
        }
    }

    /// The cubic's damping ratio against the small-b expansion
    /// ζ ≈ (b/2ω) m₂/(m₁+m₂) (derived in the module docs): relative
    /// difference O(b/ω), here ≤ 1e-3 for b/ω ≤ 1e-3; and ζ ∝ √ρ at fixed q.
    #[test]
    fn linear_damping_small_b_and_density_scaling() {
        let (m1, m2, k): (f64, f64, f64) = (2.0, 50.0, 8000.0);
        let w = (k / m1 + k / m2).sqrt();
        let v1 = 1e-3 * w * m1 / (1.2 * 1.5);
        let d = linear_damping(1.2, 1.5, v1, m1, m2, k);
        let approx = 1.2 * 1.5 * v1 / m1 / (2.0 * w) * m2 / (m1 + m2);
        assert!(
            (d.zeta / approx - 1.0).abs() < 1e-3,
            "{} vs {approx}",
            d.zeta
        );
        // At fixed q, ρV = √(2qρ): quartering ρ halves b.
        let q = 2000.0;
        let z = |rho: f64| linear_damping(rho, 1.0, (2.0 * q / rho).sqrt(), 2.0, 1e9, 7000.0).zeta;
        assert!(
            (z(1.0) / z(0.25) - 2.0).abs() < 1e-2,
            "{} {}",
            z(1.0),
            z(0.25)
        );
        // Drag-pinned canopy, b ≫ ω: the pair tends to s² + (ω²/b)s + k/m₂
        // (relative corrections O(ω²/b²) ≈ 1e-3 here; bound 2 %).
        let (m1, m2, k): (f64, f64, f64) = (2.0, 500.0, 7000.0);
        let (rho, cds, v1): (f64, f64, f64) = (1.225, 50.0, 60.0);
        let b = rho * cds * v1 / m1;
        let w2 = k / m1 + k / m2;
        let wp: f64 = (k / m2).sqrt();
        let d = linear_damping(rho, cds, v1, m1, m2, k);
        let zeta_pinned = w2 / b / (2.0 * wp);
        assert!(
            (d.zeta / zeta_pinned - 1.0).abs() < 0.02,
            "{} vs {zeta_pinned}",
            d.zeta
        );
        assert!((d.omega_d.unwrap() / wp - 1.0).abs() < 0.05);
        // Overdamped: between the two regimes, for a heavy payload
        // (m₂ = 100 m₁, ω ≈ 10, b = 30 ≈ 3ω: the cubic's discriminant is > 0).
        let d = linear_damping(1.0, 1.0, 30.0, 1.0, 100.0, 100.0);
        assert!(d.zeta >= 1.0 && d.log_decrement.is_none(), "{d:?}");
    }

    /// The Fig. 3 behaviour with the bundled system: the opening load is
    /// amplified and the post-inflation oscillation is damped less the
    /// higher the deployment (measured decrement strictly decreasing over
    /// 0–150,000 ft).
    #[test]
    fn damping_decreases_with_altitude() {
        let mut prev = f64::INFINITY;
        for i in 0..=15 {
            let s = solve(&fig3(i as f64 * 10_000.0)).unwrap();
            assert!(s.e_max > 1.0);
            let d = s.log_decrement.unwrap();
            assert!(d < prev, "{} ft: {d} after {prev}", i * 10_000);
            prev = d;
        }
    }

    /// The sign of ξ̇ is checked at most T/16 apart whatever the step: one
    /// interior check (the midpoint) up to T/8, three at the T/4 cap — not
    /// the single midpoint, which leaves gaps of T/8.
    #[test]
    fn sign_checks_keep_gaps_within_a_sixteenth_period() {
        let t = 0.1;
        assert_eq!(interior_sign_checks(t / 100.0, t), 1);
        assert_eq!(interior_sign_checks(t / 8.0, t), 1);
        assert_eq!(interior_sign_checks(0.15 * t, t), 2);
        assert_eq!(
            interior_sign_checks(h_max(&fig3(0.0)), fig3(0.0).period()),
            3
        );
        for h in [0.01, 0.07, 0.13, 0.19, 0.25] {
            let gap = h / (interior_sign_checks(h * t, t) + 1) as f64;
            assert!(gap <= 1.0 / 16.0 + 1e-15, "step {h} T: gap {gap} T");
        }
    }

    /// Near-grazing extrema survive a loose tolerance: a heavily damped Fig. 3
    /// variant (15,789 ft, m₂ = 3,153 lb; the oscillation merges into the
    /// drift, leaving pairs of extrema closer than T/8) has the same 11
    /// extrema after full inflation at rtol 1e-5, where steps reach the T/4
    /// cap, as at rtol 1e-11. (With only a midpoint check per step it counted
    /// 9 at rtol 1e-5.)
    #[test]
    fn near_grazing_extrema_found_at_loose_tolerance() {
        let mut p = fig3(150_000.0 * 2.0 / 19.0);
        p.m2 = 10f64.powf(1.0 + 3.0 * 18.0 / 19.0) * 0.453_592_37;
        p.t_end = p.t_f + 8.0 * p.period();
        let counts: Vec<usize> = [1e-5, 1e-11]
            .iter()
            .map(|&tol| {
                p.rtol = tol;
                solve(&p).unwrap().extrema_after_tf
            })
            .collect();
        assert_eq!(counts, [11, 11]);
    }

    #[test]
    fn bad_parameters_are_errors() {
        let mut p = fig3(0.0);
        p.t_end = p.t_f;
        assert!(matches!(solve(&p), Err(TwoBodyError::Invalid(_))));
        let mut p = fig3(0.0);
        p.m1 = -1.0;
        assert!(matches!(solve(&p), Err(TwoBodyError::Invalid(_))));
        let mut p = fig3(0.0);
        p.gamma = Some(2.0);
        assert!(matches!(solve(&p), Err(TwoBodyError::Invalid(_))));
        let mut p = fig3(0.0);
        p.t_end = 1e6;
        assert!(matches!(solve(&p), Err(TwoBodyError::Invalid(_))));
    }
}
