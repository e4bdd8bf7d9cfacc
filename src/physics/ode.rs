//! Explicit Runge–Kutta integration with step-size control, dense output and
//! event location, on `nalgebra::SVector`: Dormand–Prince 5(4) ([`Dopri5`],
//! PI controller, FSAL) and Dormand–Prince 8(5,3) ([`Dop853`], Hairer's DOP853,
//! in `ode/dop853.rs`). At tight tolerances the 8th-order pair needs far fewer
//! steps: on `parachute.two_body` at rtol 1e-9, 120 steps and ~1,950
//! evaluations against DOPRI5's 810 and ~4,900.
//!
//! Sources (DOPRI5; DOP853's are in its module):
//! * J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae",
//!   J. Comp. Appl. Math. 6 (1980) 19–26 — the tableau (the 5th-order solution
//!   is propagated, local extrapolation; the last stage is the first of the next
//!   step, "FSAL").
//! * E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//!   Equations I*, 2nd ed., Springer 1993, §II.4 (starting step size, error
//!   norm), §II.6 (the 4th-order continuous extension of Shampine (1986) used by
//!   their code DOPRI5 — the coefficients `D1..D7` below), and their DOPRI5
//!   code for the PI ("Lund-stabilised") controller
//!   `h_new = h · safe · err^(−α) · err_old^β`, `α = 1/5 − 0.75 β`, `β = 0.04`,
//!   with the step ratio limited to `[0.2, 10]`.
//!   (Tableau and dense-output coefficients were checked against a public
//!   C transcription of DOPRI5, `dopri5_constants.h` of mrc-ide/dde.)
//!
//! Error norm (DOPRI5): `err = √(mean_i (e_i/sk_i)²)` with
//! `sk_i = atol + rtol · max(|y_i|, |y_new,i|)`; a step is accepted when
//! `err ≤ 1`.
//!
//! Event location (both): after each accepted step, `locate` samples an
//! event function on the dense output at the step ends and a few interior
//! points, and finds the first sign change with Brent's method
//! ([`crate::physics::roots::brent`]) on the dense output — no extra
//! right-hand-side evaluations, accuracy that of the interpolant (order 4 for
//! DOPRI5, 7 for DOP853; error comparable to the tolerance).
//!
//! Nothing allocates: the state, stages and interpolation coefficients are
//! fixed-size stack arrays. Integration runs forward in time only. Every loop
//! is bounded: `max_steps` (accepted + rejected) turns into
//! [`OdeError::StepLimit`], a step size shrinking below rounding into
//! [`OdeError::StepTooSmall`].

use crate::physics::roots::{self, RootError};
use nalgebra::SVector;

/// What every dense-output stepper here has alike, written once: the run
/// loop, the accessors, a restart (the right-hand side re-evaluated at the
/// new point), event location on the dense output (the free
/// [`locate_sampled`] through [`LastStep`]). A stepper provides `step`,
/// `dense` and the fields `f, t, y, dy, t_old, h_old, t_end, rcont,
/// rejected_last, stats`, with `rcont[0]` the state at the step's start.
macro_rules! stepper_common {
    ($stepper:ident) => {
        impl<F, const N: usize> $stepper<F, N>
        where
            F: FnMut(f64, &$crate::physics::ode::Vector<N>) -> $crate::physics::ode::Vector<N>,
        {
            /// Integrate to `t_end`, calling `observe(self)` after every
            /// accepted step.
            pub fn run(
                &mut self,
                mut observe: impl FnMut(&Self),
            ) -> Result<(), $crate::physics::ode::OdeError> {
                while !self.is_done() {
                    self.step()?;
                    observe(self);
                }
                Ok(())
            }

            pub fn is_done(&self) -> bool {
                self.t >= self.t_end
            }
            /// Current time (end of the last accepted step).
            pub fn t(&self) -> f64 {
                self.t
            }
            /// Current state.
            pub fn y(&self) -> &$crate::physics::ode::Vector<N> {
                &self.y
            }
            /// `f(t, y)` at the current point.
            pub fn dy(&self) -> &$crate::physics::ode::Vector<N> {
                &self.dy
            }
            /// Start of the last accepted step (equals `t()` before the first).
            pub fn t_prev(&self) -> f64 {
                self.t_old
            }
            pub fn t_end(&self) -> f64 {
                self.t_end
            }
            pub fn stats(&self) -> $crate::physics::ode::Stats {
                self.stats
            }

            /// Restart from `(t, y)` (e.g. at an event, or after changing the
            /// right-hand side's branch): re-evaluates `f(t, y)`, keeps the
            /// step size proposal. `t` may not pass `t_end`.
            pub fn restart(
                &mut self,
                t: f64,
                y: $crate::physics::ode::Vector<N>,
            ) -> Result<(), $crate::physics::ode::OdeError> {
                if !(t.is_finite() && t <= self.t_end && y.iter().all(|v| v.is_finite())) {
                    return Err($crate::physics::ode::OdeError::NonFinite { t });
                }
                self.t = t;
                self.y = y;
                self.dy = (self.f)(t, &y);
                self.stats.evaluations += 1;
                if !self.dy.iter().all(|v| v.is_finite()) {
                    return Err($crate::physics::ode::OdeError::NonFinite { t });
                }
                self.t_old = t;
                self.h_old = 0.0;
                self.rcont[0] = y;
                self.rejected_last = false;
                Ok(())
            }

            /// The first root in `(t_prev, t]` of the event function
            /// `g(t, y)` on the dense output of the last step, located to
            /// `t_tol` by Brent's method, or `None` if `g` keeps its sign at
            /// the sampled points (the ends and 4 interior points). A root
            /// exactly at `t_prev` is not reported (it belongs to the
            /// previous step).
            pub fn locate(
                &self,
                g: impl FnMut(f64, &$crate::physics::ode::Vector<N>) -> f64,
                t_tol: f64,
            ) -> Result<Option<$crate::physics::ode::Event<N>>, $crate::physics::ode::OdeError>
            {
                self.locate_in(g, self.t_old, self.t, t_tol)
            }

            /// As `locate`, restricted to `(t_a, t_b]` within the last step
            /// (e.g. to find the next root after one already found).
            pub fn locate_in(
                &self,
                g: impl FnMut(f64, &$crate::physics::ode::Vector<N>) -> f64,
                t_a: f64,
                t_b: f64,
                t_tol: f64,
            ) -> Result<Option<$crate::physics::ode::Event<N>>, $crate::physics::ode::OdeError>
            {
                self.locate_sampled(g, t_a, t_b, t_tol, $crate::physics::ode::EVENT_SAMPLES)
            }

            /// As `locate_in` with `interior` sign-check samples per
            /// step-length instead of the default 4 — fewer when the caller
            /// knows roots are further apart than a step (e.g. by bounding
            /// `h_max`).
            pub fn locate_sampled(
                &self,
                g: impl FnMut(f64, &$crate::physics::ode::Vector<N>) -> f64,
                t_a: f64,
                t_b: f64,
                t_tol: f64,
                interior: usize,
            ) -> Result<Option<$crate::physics::ode::Event<N>>, $crate::physics::ode::OdeError>
            {
                $crate::physics::ode::locate_sampled(self, g, t_a, t_b, t_tol, interior)
            }
        }

        impl<F, const N: usize> $crate::physics::ode::LastStep<N> for $stepper<F, N>
        where
            F: FnMut(f64, &$crate::physics::ode::Vector<N>) -> $crate::physics::ode::Vector<N>,
        {
            fn t_old(&self) -> f64 {
                self.t_old
            }
            fn h_old(&self) -> f64 {
                self.h_old
            }
            fn t_new(&self) -> f64 {
                self.t
            }
            fn y_new(&self) -> &$crate::physics::ode::Vector<N> {
                &self.y
            }
            fn y_old(&self) -> &$crate::physics::ode::Vector<N> {
                &self.rcont[0]
            }
            fn interpolate(&self, t: f64) -> $crate::physics::ode::Vector<N> {
                self.dense(t)
            }
        }
    };
}

mod dop853;
pub use dop853::Dop853;

/// A state vector of `N` reals.
pub type Vector<const N: usize> = SVector<f64, N>;

// Dormand–Prince 5(4) tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error estimate coefficients b − b̂.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Shampine 1986, as in Hairer's DOPRI5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step-size controller (Hairer's DOPRI5 defaults).
const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;

/// Interior samples per step when looking for sign changes of an event
/// function (catches two roots within one step unless they are closer than
/// a fifth of the step).
const EVENT_SAMPLES: usize = 4;

/// Integration options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance (> 0).
    pub rtol: f64,
    /// Absolute tolerance (≥ 0; `rtol` and `atol` may not both vanish).
    pub atol: f64,
    /// First step; `None` picks one (Hairer et al. §II.4).
    pub h_init: Option<f64>,
    /// Largest step (> 0; `f64::INFINITY` for none).
    pub h_max: f64,
    /// Most step attempts (accepted + rejected) before [`OdeError::StepLimit`].
    pub max_steps: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rtol: 1e-6,
            atol: 1e-9,
            h_init: None,
            h_max: f64::INFINITY,
            max_steps: 100_000,
        }
    }
}

/// Why an integration stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdeError {
    #[error("step limit of {steps} reached at t = {t} (before t_end = {t_end})")]
    StepLimit { steps: usize, t: f64, t_end: f64 },
    #[error("step size {h:e} too small at t = {t} (stiff or singular problem?)")]
    StepTooSmall { t: f64, h: f64 },
    #[error("the right-hand side is not finite near t = {t}")]
    NonFinite { t: f64 },
    #[error("invalid integration options: {0}")]
    InvalidOptions(&'static str),
    #[error("event location failed: {0}")]
    Event(RootError),
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub accepted: usize,
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// A located event: the first root of the event function in the last step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event<const N: usize> {
    pub t: f64,
    pub y: Vector<N>,
}

/// The Dormand–Prince 5(4) stepper. Drive it with [`Dopri5::step`] until
/// [`Dopri5::is_done`]; between steps, [`Dopri5::dense`] interpolates within the
/// last step and [`Dopri5::locate`] finds events there.
pub struct Dopri5<F, const N: usize>
where
    F: FnMut(f64, &Vector<N>) -> Vector<N>,
{
    f: F,
    opts: Options,
    t: f64,
    y: Vector<N>,
    /// f(t, y) — the FSAL stage.
    dy: Vector<N>,
    t_end: f64,
    /// Proposed next step.
    h: f64,
    /// Start and length of the last accepted step.
    t_old: f64,
    h_old: f64,
    /// Dense-output coefficients of the last accepted step.
    rcont: [Vector<N>; 5],
    fac_old: f64,
    rejected_last: bool,
    stats: Stats,
}

fn check_options(o: &Options) -> Result<(), OdeError> {
    if !(o.rtol.is_finite() && o.rtol >= 0.0 && o.atol.is_finite() && o.atol >= 0.0) {
        return Err(OdeError::InvalidOptions(
            "rtol and atol must be finite and >= 0",
        ));
    }
    if o.rtol == 0.0 && o.atol == 0.0 {
        return Err(OdeError::InvalidOptions(
            "rtol and atol may not both be zero",
        ));
    }
    if o.rtol > 0.0 && o.rtol < 1e-14 {
        return Err(OdeError::InvalidOptions(
            "rtol below 1e-14 is beneath double-precision rounding",
        ));
    }
    if o.h_max.is_nan() || o.h_max <= 0.0 {
        return Err(OdeError::InvalidOptions("h_max must be > 0"));
    }
    if let Some(h) = o.h_init
        && !(h.is_finite() && h > 0.0)
    {
        return Err(OdeError::InvalidOptions("h_init must be finite and > 0"));
    }
    Ok(())
}

/// The error scale `sk_i = atol + rtol · max(|a_i|, |b_i|)`.
fn scale<const N: usize>(o: &Options, a: &Vector<N>, b: &Vector<N>, i: usize) -> f64 {
    o.atol + o.rtol * a[i].abs().max(b[i].abs())
}

/// Hairer et al. §II.4, "starting step size" (their code's `HINIT`), for a
/// method of order `order`: `h₀ = 0.01 ‖y₀‖/‖f₀‖`, one Euler step to estimate
/// the second derivative, `h₁ = (0.01/max(‖f₀‖, ‖y''‖))^(1/order)`, and
/// `h = min(100 h₀, h₁, h_max)` (norms as in the error test, RMS over the
/// components). One evaluation of `f`, which the caller counts.
fn initial_step<const N: usize>(
    f: &mut impl FnMut(f64, &Vector<N>) -> Vector<N>,
    t: f64,
    y: &Vector<N>,
    dy: &Vector<N>,
    t_end: f64,
    opts: &Options,
    order: i32,
) -> f64 {
    let n = N.max(1) as f64;
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..N {
        let sk = scale(opts, y, y, i);
        dnf += (dy[i] / sk).powi(2);
        dny += (y[i] / sk).powi(2);
    }
    dnf /= n;
    dny /= n;
    let span = (t_end - t).max(f64::MIN_POSITIVE);
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6 * span.min(1.0)
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(opts.h_max).min(span);
    let y1 = y + dy * h;
    let f1 = f(t + h, &y1);
    let mut der2 = 0.0;
    for i in 0..N {
        let sk = scale(opts, y, y, i);
        der2 += ((f1[i] - dy[i]) / sk).powi(2);
    }
    let der2 = (der2 / n).sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if !der12.is_finite() {
        h
    } else if der12 <= 1e-15 {
        (1e-6f64).max(h * 1e-3)
    } else {
        (0.01 / der12).powf(1.0 / order as f64)
    };
    (100.0 * h).min(h1).min(opts.h_max).min(span)
}

/// The last accepted step of a stepper with dense output, for event location.
trait LastStep<const N: usize> {
    /// Start of the step and its length (0 before the first step).
    fn t_old(&self) -> f64;
    fn h_old(&self) -> f64;
    /// End of the step and the state there.
    fn t_new(&self) -> f64;
    fn y_new(&self) -> &Vector<N>;
    /// The state at the start of the step.
    fn y_old(&self) -> &Vector<N>;
    /// The continuous extension within the step.
    fn interpolate(&self, t: f64) -> Vector<N>;
}

/// The first root in `(t_a, t_b]` (within the last step) of `g(t, y)` on the
/// dense output: `g` is sampled at `interior` evenly spaced interior points
/// of a whole step (fewer in a shorter interval) and at the ends, and the
/// first sign change is refined by Brent's method to `t_tol`.
fn locate_sampled<const N: usize>(
    s: &impl LastStep<N>,
    mut g: impl FnMut(f64, &Vector<N>) -> f64,
    t_a: f64,
    t_b: f64,
    t_tol: f64,
    interior: usize,
) -> Result<Option<Event<N>>, OdeError> {
    let (t_a, t_b) = (t_a.max(s.t_old()), t_b.min(s.t_new()));
    if s.h_old() == 0.0 || t_b <= t_a {
        return Ok(None);
    }
    let at = |x: f64| {
        if x == s.t_new() {
            *s.y_new()
        } else if x == s.t_old() {
            *s.y_old()
        } else {
            s.interpolate(x)
        }
    };
    // Samples spaced like `interior` interior points of a whole step.
    let pieces =
        (((t_b - t_a) / s.h_old() * (interior + 1) as f64).ceil() as usize).clamp(1, interior + 1);
    let mut ta = t_a;
    let mut ga = g(ta, &at(ta));
    for j in 1..=pieces {
        let tb = if j == pieces {
            t_b
        } else {
            t_a + (t_b - t_a) * j as f64 / pieces as f64
        };
        let yb = at(tb);
        let gb = g(tb, &yb);
        if gb == 0.0 && ga != 0.0 {
            return Ok(Some(Event { t: tb, y: yb }));
        }
        if ga * gb < 0.0 {
            let root = roots::brent(
                |x| g(x, &s.interpolate(x)),
                ta,
                tb,
                roots::Tolerance {
                    abs: t_tol,
                    rel: 4.0 * f64::EPSILON,
                    max_iterations: 200,
                },
            )
            .map_err(OdeError::Event)?;
            return Ok(Some(Event {
                t: root,
                y: s.interpolate(root),
            }));
        }
        (ta, ga) = (tb, gb);
    }
    Ok(None)
}

impl<F, const N: usize> Dopri5<F, N>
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
        let mut s = Dopri5 {
            f,
            opts,
            t: t0,
            y: y0,
            dy,
            t_end,
            h: 0.0,
            t_old: t0,
            h_old: 0.0,
            rcont: [
                y0,
                Vector::zeros(),
                Vector::zeros(),
                Vector::zeros(),
                Vector::zeros(),
            ],
            fac_old: 1e-4,
            rejected_last: false,
            stats: Stats {
                evaluations: 1,
                ..Stats::default()
            },
        };
        s.h = match opts.h_init {
            Some(h) => h.min(opts.h_max),
            None => s.initial_step(),
        };
        Ok(s)
    }

    fn scale(&self, a: &Vector<N>, b: &Vector<N>, i: usize) -> f64 {
        scale(&self.opts, a, b, i)
    }

    fn initial_step(&mut self) -> f64 {
        let h = initial_step(
            &mut self.f,
            self.t,
            &self.y,
            &self.dy,
            self.t_end,
            &self.opts,
            5,
        );
        self.stats.evaluations += 1;
        h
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
            let k3 = f(t + C3 * h, &(y + (k1 * A31 + k2 * A32) * h));
            let k4 = f(t + C4 * h, &(y + (k1 * A41 + k2 * A42 + k3 * A43) * h));
            let k5 = f(
                t + C5 * h,
                &(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
            );
            let t_new = if last { self.t_end } else { t + h };
            let k6 = f(
                t_new,
                &(y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
            );
            let y_new = y + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * h;
            let k7 = f(t_new, &y_new);
            self.stats.evaluations += 6;
            let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
            let mut err = 0.0;
            for i in 0..N {
                err += (e[i] / self.scale(&y, &y_new, i)).powi(2);
            }
            let err = (err / N.max(1) as f64).sqrt();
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
            let fac11 = err.powf(EXPO1);
            // PI controller: h_new = h / fac.
            let fac =
                (fac11 / self.fac_old.powf(BETA) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            if err <= 1.0 {
                self.fac_old = err.max(1e-4);
                let mut h_new = h / fac;
                if self.rejected_last {
                    h_new = h_new.min(h);
                }
                self.rejected_last = false;
                self.stats.accepted += 1;
                // Dense output coefficients.
                let ydiff = y_new - y;
                let bspl = k1 * h - ydiff;
                self.rcont = [
                    y,
                    ydiff,
                    bspl,
                    ydiff - k7 * h - bspl,
                    (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h,
                ];
                self.t_old = t;
                self.h_old = t_new - t;
                self.t = t_new;
                self.y = y_new;
                self.dy = k7;
                self.h = h_new;
                return Ok(());
            }
            self.stats.rejected += 1;
            self.h = h / (1.0 / FAC_MIN).min(fac11 / SAFETY);
            self.rejected_last = true;
        }
    }

    /// The dense-output solution at `t` within the last accepted step
    /// `[t_prev, t]` (4th-order continuous extension; values outside the step
    /// are extrapolated and not accurate).
    pub fn dense(&self, t: f64) -> Vector<N> {
        if self.h_old == 0.0 {
            return self.y;
        }
        let theta = (t - self.t_old) / self.h_old;
        let theta1 = 1.0 - theta;
        let [r1, r2, r3, r4, r5] = &self.rcont;
        r1 + (r2 + (r3 + (r4 + r5 * theta1) * theta) * theta1) * theta
    }
}

stepper_common!(Dopri5);

/// Integrate `y' = f(t, y)` from `(t0, y0)` to `t_end`; the final state and
/// the counters.
pub fn solve<const N: usize>(
    f: impl FnMut(f64, &Vector<N>) -> Vector<N>,
    t0: f64,
    y0: Vector<N>,
    t_end: f64,
    opts: Options,
) -> Result<(Vector<N>, Stats), OdeError> {
    let mut s = Dopri5::new(f, t0, y0, t_end, opts)?;
    s.run(|_| {})?;
    Ok((*s.y(), s.stats()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn opts(tol: f64) -> Options {
        Options {
            rtol: tol,
            atol: tol,
            max_steps: 1_000_000,
            ..Options::default()
        }
    }

    /// Log-log slope of error against tolerance between successive tolerances.
    fn slopes(tols: &[f64], errs: &[f64]) -> Vec<f64> {
        tols.windows(2)
            .zip(errs.windows(2))
            .map(|(t, e)| (e[1] / e[0]).ln() / (t[1] / t[0]).ln())
            .collect()
    }

    const TOLS: [f64; 4] = [1e-5, 1e-7, 1e-9, 1e-11];

    /// y'' = −y over 100 periods from (1, 0): exact (cos t, −sin t).
    /// With local extrapolation and error-per-step control, the global error
    /// of a 5th-order method is proportional to the tolerance (h ∝ tol^{1/5},
    /// local error ∝ h⁶, number of steps ∝ 1/h). Checked: slope in
    /// [0.75, 1.35] between decades (allowing the controller's discreteness),
    /// and the error within 1000·tol after 100 periods (error accumulates
    /// over ~10⁴ steps, linearly in time for a conservative oscillator).
    #[test]
    fn harmonic_oscillator_100_periods() {
        let t_end = 100.0 * TAU;
        let mut errs = Vec::new();
        for tol in TOLS {
            let (y, _) = solve(
                |_, y: &Vector<2>| Vector::<2>::new(y[1], -y[0]),
                0.0,
                Vector::<2>::new(1.0, 0.0),
                t_end,
                opts(tol),
            )
            .unwrap();
            let err = ((y[0] - t_end.cos()).powi(2) + (y[1] + t_end.sin()).powi(2)).sqrt();
            assert!(err < 1000.0 * tol, "tol {tol}: err {err}");
            errs.push(err);
        }
        eprintln!("errors at tol {TOLS:?}: {errs:?}");
        for s in slopes(&TOLS, &errs) {
            assert!((0.75..=1.35).contains(&s), "slope {s}, errors {errs:?}");
        }
    }

    /// y' = −λ y for three rates at once (a vector system), over [0, 10]:
    /// relative error of each component ≤ 100·tol and scaling with tol.
    #[test]
    fn exponential_decay() {
        let lam = Vector::<3>::new(0.5, 1.0, 3.0);
        let mut errs = Vec::new();
        for tol in TOLS {
            let (y, _) = solve(
                |_, y: &Vector<3>| -y.component_mul(&lam),
                0.0,
                Vector::<3>::repeat(1.0),
                10.0,
                Options {
                    rtol: tol,
                    atol: 1e-30,
                    ..Options::default()
                },
            )
            .unwrap();
            let mut worst = 0.0f64;
            for i in 0..3 {
                let exact = (-lam[i] * 10.0).exp();
                worst = worst.max((y[i] - exact).abs() / exact);
            }
            assert!(worst < 100.0 * tol, "tol {tol}: rel err {worst}");
            errs.push(worst);
        }
        eprintln!("errors at tol {TOLS:?}: {errs:?}");
        for s in slopes(&TOLS, &errs) {
            assert!((0.7..=1.4).contains(&s), "slope {s}, errors {errs:?}");
        }
    }

    /// y'' + ω₀² y = F cos Ωt from rest: y = F (cos Ωt − cos ω₀t)/(ω₀² − Ω²).
    /// Also checks the dense output at every step's midpoint against the exact
    /// solution (4th-order interpolant: error ≤ 1000·tol relative to the
    /// amplitude) and the FSAL count: 6 evaluations per attempted step,
    /// plus 1 at the start and 1 for the starting-step estimate.
    #[test]
    fn forced_oscillator_and_dense_output() {
        let (w0, w, f0) = (2.0f64, 0.7f64, 1.5f64);
        let exact = |t: f64| f0 * ((w * t).cos() - (w0 * t).cos()) / (w0 * w0 - w * w);
        let amp = 2.0 * f0 / (w0 * w0 - w * w);
        let mut errs = Vec::new();
        for tol in TOLS {
            let mut s = Dopri5::new(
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
                dense_err < 1000.0 * tol * amp,
                "tol {tol}: dense {dense_err}"
            );
            let err = (s.y()[0] - exact(60.0)).abs();
            assert!(err < 200.0 * tol * amp, "tol {tol}: err {err}");
            errs.push(err);
            let st = s.stats();
            assert_eq!(st.evaluations, 6 * (st.accepted + st.rejected) + 2);
        }
        eprintln!("errors at tol {TOLS:?}: {errs:?}");
        for s in slopes(&TOLS, &errs) {
            assert!((0.7..=1.4).contains(&s), "slope {s}, errors {errs:?}");
        }
    }

    /// Hairer et al. §II.4's starting step for a zero derivative: h₀ = 1e-6
    /// (span ≥ 1), then h₁ = max(1e-6, 1e-3 h₀), so the first step is 1e-6,
    /// not a guess from ‖y‖/‖f‖ = ∞.
    #[test]
    fn starting_step_for_a_zero_derivative_is_one_micro_unit() {
        let mut s = Dopri5::new(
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

    /// A restart re-evaluates the right-hand side once at the new point (the
    /// FSAL stage), counts it, and continues from the given state: after a
    /// restart of y' = −y at t = 1 from y = 2e⁻¹, y(3) = 2e⁻³.
    #[test]
    fn restart_counts_its_evaluation_and_continues_from_the_new_state() {
        let calls = std::cell::Cell::new(0usize);
        let mut s = Dopri5::new(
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
        assert_eq!(s.stats().evaluations, calls.get());
        s.run(|_| {}).unwrap();
        assert!((s.y()[0] - 2.0 * (-3.0f64).exp()).abs() < 1e-8);
    }

    /// Zeros of sin t (y = (sin t, cos t)) located on the dense output:
    /// every multiple of π in (0, 20], each to ≤ 1e-9 at tol 1e-10 (the
    /// interpolant's error is of the order of the tolerance).
    #[test]
    fn event_location_on_dense_output() {
        let mut s = Dopri5::new(
            |_, y: &Vector<2>| Vector::<2>::new(y[1], -y[0]),
            0.0,
            Vector::<2>::new(0.0, 1.0),
            20.0,
            opts(1e-10),
        )
        .unwrap();
        let mut found = Vec::new();
        while !s.is_done() {
            s.step().unwrap();
            if let Some(e) = s.locate(|_, y| y[0], 1e-14).unwrap() {
                found.push(e.t);
            }
        }
        assert_eq!(found.len(), 6, "{found:?}");
        for (k, t) in found.iter().enumerate() {
            let exact = (k + 1) as f64 * std::f64::consts::PI;
            assert!((t - exact).abs() < 1e-9, "{t} vs {exact}");
        }
    }

    #[test]
    fn limits_are_typed_errors() {
        let e = solve(
            |_, y: &Vector<2>| Vector::<2>::new(y[1], -y[0]),
            0.0,
            Vector::<2>::new(1.0, 0.0),
            1e6,
            Options {
                max_steps: 50,
                ..Options::default()
            },
        )
        .unwrap_err();
        assert!(matches!(e, OdeError::StepLimit { steps: 50, .. }), "{e}");
        // Blow-up at t = 1 of y' = y², y(0) = 1: never a hang.
        let e = solve(
            |_, y: &Vector<1>| Vector::<1>::new(y[0] * y[0]),
            0.0,
            Vector::<1>::new(1.0),
            2.0,
            opts(1e-8),
        )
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
        assert!(matches!(
            solve(|_, y: &Vector<1>| *y, 0.0, Vector::<1>::new(1.0), 1.0, bad),
            Err(OdeError::InvalidOptions(_))
        ));
        assert!(matches!(
            solve(
                |_, y: &Vector<1>| *y,
                1.0,
                Vector::<1>::new(1.0),
                0.0,
                opts(1e-6)
            ),
            Err(OdeError::InvalidOptions(_))
        ));
        assert!(matches!(
            solve(
                |_, _: &Vector<1>| Vector::<1>::new(f64::NAN),
                0.0,
                Vector::<1>::new(1.0),
                1.0,
                opts(1e-6)
            ),
            Err(OdeError::NonFinite { .. })
        ));
    }
}
