//! Adaptive Dormand–Prince 5(4) with Hairer's dense output (see [`Dopri5`]).

use super::events::EventLocator;
use super::{DenseStep, OdeSystem, Phase, PhaseEnd, SolveError, Solver, Stats, Tolerances};

// Dormand–Prince 5(4) tableau (Dormand & Prince 1980; Hairer, Nørsett &
// Wanner, *Solving ODEs I*, Table II.5.2).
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
// Error estimate: 5th-order weights minus the embedded 4th-order ones.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's `dopri5.f`, `rcont5`), Shampine's 4th-order
// continuous extension.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step-size controller (Hairer's `dopri5.f` defaults).
/// Safety factor.
const SAFE: f64 = 0.9;
/// PI (Lund-stabilised) controller: `beta` weight of the previous error.
const BETA: f64 = 0.04;
/// Exponent of the current error, `1/5 − 0.75·beta`.
const EXPO1: f64 = 0.2 - BETA * 0.75;
/// `1/FAC_MIN`: the step may shrink at most to 0.2·h per step...
const FACC1: f64 = 1.0 / 0.2;
/// ...and grow at most to 10·h.
const FACC2: f64 = 1.0 / 10.0;
/// Floor of the remembered error, so one very accurate step does not make
/// the next growth factor explode.
const FACOLD_MIN: f64 = 1e-4;
/// Most probe evaluations of the automatic initial step.
const HINIT_PROBES: usize = 4;

/// Adaptive explicit Runge–Kutta method of Dormand and Prince, order 5 with
/// an embedded order-4 error estimate.
///
/// # Method
///
/// The classical 7-stage Dormand–Prince 5(4) pair (DOPRI5). The last stage
/// is evaluated at the new point, so it is reused as the first stage of the
/// next step (FSAL): an accepted or rejected step costs 6 right-hand-side
/// evaluations; a phase costs one more for `f(t0, y0)` and, when the
/// initial step is chosen automatically, 1 to 4 more for that choice. So
/// `rhs_evals = 1 + p + 6·(accepted + rejected)`, `p = 0` with an initial
/// step given.
///
/// # Error norm
///
/// Hairer's RMS norm of the local error estimate `e = h·Σ Eᵢ kᵢ`:
/// `err = sqrt( (1/n) Σ ( eᵢ / (atolᵢ + rtol·max(|yᵢ|, |y_newᵢ|)) )² )`.
/// `atolᵢ` is [`Tolerances::atol`] for every component unless
/// [`Dopri5::set_abs_tolerances`] gave one per component (useful when the
/// state mixes pressures in Pa with speeds in rad/s). A step is accepted
/// when `err ≤ 1`.
///
/// # Step-size control
///
/// Hairer–Wanner PI control (`dopri5.f`): `fac = err^(0.2−0.75β) /
/// err_old^β` with β = 0.04, safety 0.9, new step `h / clamp(fac/0.9, 0.1,
/// 5)`, i.e. the step changes by a factor in `[0.2, 10]`; after a rejection
/// the step may not grow. Steps are capped at [`Tolerances::h_max`]. The
/// last step of a phase is stretched up to 1 % to land exactly on `t_end`.
/// When the controller asks for a step below [`Tolerances::h_min`] (or one
/// that no longer moves `t`), the phase fails with
/// [`SolveError::StepSizeUnderflow`]; more than [`Tolerances::max_steps`]
/// attempted steps give [`SolveError::TooManySteps`].
///
/// The first step of a phase is the one set by [`Dopri5::set_initial_step`]
/// or, by default, Hairer's automatic choice (`hinit` in `dopri5.f`: from
/// the norms of `y0`, `f0` and a finite-difference estimate of `f'`, for
/// order 5), with the probe repeated (at most 4 probes) while Hairer's
/// `100·h0` cap binds, which it does whenever `y0` is near zero; the guess
/// is never below `2·h_min`. [`Dopri5::next_step`] returns the step the controller proposed
/// at the end of the previous phase, to seed the next one if wanted.
///
/// # Non-finite values
///
/// A non-finite initial state, or a non-finite `f(t0, y0)` or event value,
/// fails at once with [`SolveError::NonFinite`]. A trial step producing a
/// non-finite stage or state is rejected and the step cut to 0.2·h (a big
/// step may leave the domain of `f`); if that drives the step below `h_min`
/// the phase fails with [`SolveError::NonFinite`] rather than
/// `StepSizeUnderflow`. No accepted state is ever non-finite.
///
/// # Dense output
///
/// Each accepted step `[t0, t0 + h]` carries Hairer's continuous extension
/// (Shampine's 4th-order interpolant, `contd5`): with θ = (t − t0)/h,
/// `y(t) = r1 + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ) r5)))`, where `r1 = y0`,
/// `r2 = y1 − y0`, `r3 = h·k1 − r2`, `r4 = r2 − h·k7 − r3`, `r5 = h·Σ Dᵢ kᵢ`.
/// It is exact at both ends (it reproduces `y0`, `y1` and the slopes `k1`,
/// `k7`), so it is continuous and C¹ across steps, and costs no extra
/// right-hand-side evaluation. The observer receives it as a
/// [`DenseStep`]; evaluating outside `[t0, t1]` extrapolates the polynomial.
///
/// # Events
///
/// See the module documentation of [`crate::integrate`], section *Event
/// semantics*, and [`Dopri5::simultaneous_events`].
///
/// # Allocation
///
/// All work vectors live in the struct and are reused across steps and
/// phases (they are resized only when the dimension or the event count
/// grows). The only allocation per phase is the returned [`Phase::y`].
#[derive(Debug, Clone)]
pub struct Dopri5 {
    tol: Tolerances,
    /// Per-component absolute tolerances; empty means `tol.atol` for all.
    atol: Vec<f64>,
    initial_step: Option<f64>,
    next_step: Option<f64>,
    last_step: Option<f64>,
    work: Work,
    events: EventLocator,
}

/// Preallocated stage vectors.
#[derive(Debug, Clone, Default)]
struct Work {
    y: Vec<f64>,
    y1: Vec<f64>,
    ysti: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    k5: Vec<f64>,
    k6: Vec<f64>,
    k7: Vec<f64>,
    /// Dense-output coefficients `r1..r5`, each of length `n`, back to back.
    rcont: Vec<f64>,
}

impl Work {
    fn resize(&mut self, n: usize) {
        for v in [
            &mut self.y,
            &mut self.y1,
            &mut self.ysti,
            &mut self.k1,
            &mut self.k2,
            &mut self.k3,
            &mut self.k4,
            &mut self.k5,
            &mut self.k6,
            &mut self.k7,
        ] {
            v.resize(n, 0.0);
        }
        self.rcont.resize(5 * n, 0.0);
    }
}

impl Default for Dopri5 {
    fn default() -> Self {
        Self::new(Tolerances::default())
    }
}

impl Dopri5 {
    /// A solver with these tolerances and an automatic initial step.
    pub fn new(tol: Tolerances) -> Self {
        Self {
            tol,
            atol: Vec::new(),
            initial_step: None,
            next_step: None,
            last_step: None,
            work: Work::default(),
            events: EventLocator::default(),
        }
    }

    /// The tolerances in force.
    pub fn tolerances(&self) -> &Tolerances {
        &self.tol
    }

    /// Replaces the tolerances (checked at the next
    /// [`Solver::integrate_phase`]).
    pub fn set_tolerances(&mut self, tol: Tolerances) {
        self.tol = tol;
    }

    /// Builder form of [`Dopri5::set_abs_tolerances`].
    pub fn with_abs_tolerances(mut self, atol: &[f64]) -> Self {
        self.set_abs_tolerances(Some(atol));
        self
    }

    /// One absolute tolerance per state component (its length must equal
    /// [`OdeSystem::dim`], every entry finite and `> 0`, else the next phase
    /// fails with [`SolveError::Invalid`]); `None` goes back to the scalar
    /// [`Tolerances::atol`].
    pub fn set_abs_tolerances(&mut self, atol: Option<&[f64]>) {
        self.atol.clear();
        if let Some(a) = atol {
            self.atol.extend_from_slice(a);
        }
    }

    /// Builder form of [`Dopri5::set_initial_step`].
    pub fn with_initial_step(mut self, h: f64) -> Self {
        self.initial_step = Some(h);
        self
    }

    /// The first step of every following phase (clamped to `h_max` and the
    /// phase length; must be finite and `> 0`), or `None` for Hairer's
    /// automatic choice (the default; it costs 1 to 4 right-hand-side
    /// evaluations). Typical use between phases:
    /// `solver.set_initial_step(solver.next_step())`.
    pub fn set_initial_step(&mut self, h: Option<f64>) {
        self.initial_step = h;
    }

    /// The step the controller proposed after the last accepted step of the
    /// last phase (before any cut to an event or the horizon); `None` before
    /// the first step.
    pub fn next_step(&self) -> Option<f64> {
        self.next_step
    }

    /// The size of the last accepted step of the last phase, as taken
    /// (before truncation to an event); `None` before the first step.
    pub fn last_step(&self) -> Option<f64> {
        self.last_step
    }

    /// The events that ended the last phase, in ascending index order: every
    /// event whose located crossing lies within `event_tol` of the earliest
    /// one in that step. Its first entry is the [`PhaseEnd::Event`] index.
    /// Empty after a phase that ended at the horizon or failed.
    pub fn simultaneous_events(&self) -> &[usize] {
        self.events.fired()
    }

    /// The shared request check ([`Tolerances::check_request`]) and the
    /// per-component absolute tolerances.
    fn check_request(
        &self,
        sys: &dyn OdeSystem,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), SolveError> {
        self.tol
            .check_request(sys, t0, y0, t_end, self.initial_step)?;
        let n = sys.dim();
        if !self.atol.is_empty() {
            if self.atol.len() != n {
                return Err(SolveError::Invalid(format!(
                    "{} absolute tolerances for {n} components",
                    self.atol.len()
                )));
            }
            if let Some(a) = self.atol.iter().find(|a| !(a.is_finite() && **a > 0.0)) {
                return Err(SolveError::Invalid(format!(
                    "per-component atol = {a} (need finite, > 0)"
                )));
            }
        }
        Ok(())
    }

    #[inline]
    fn atol_at(&self, i: usize) -> f64 {
        if self.atol.is_empty() {
            self.tol.atol
        } else {
            self.atol[i]
        }
    }

    /// Initial step guess from `f0 = k1` at `(t, y)`; uses `y1` and `k2` as
    /// scratch. Returns the step and the rhs evaluations spent (1 to
    /// [`HINIT_PROBES`]).
    ///
    /// Hairer's `hinit` (order 5): `h0 = 0.01·‖y‖/‖f‖`, a probe Euler step of
    /// `h0` estimates `‖f'‖`, and `h = min(100·h0, (0.01/max(‖f'‖, ‖f‖))^(1/5))`.
    /// The `100·h0` cap keeps the finite-difference estimate trustworthy,
    /// but `h0` is tiny whenever `y` is near zero (a slip or a pressure
    /// right after a switch), which would make the controller climb ×10 per
    /// step for many steps. So while the cap binds, the probe is repeated
    /// from the capped step (each probe one rhs evaluation).
    fn initial_step_guess(&mut self, sys: &dyn OdeSystem, t: f64, span: f64) -> (f64, usize) {
        let rtol = self.tol.rtol;
        let h_max = self.tol.h_max.min(span);
        let n = self.work.y.len();
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..n {
            let sk = self.atol_at(i) + rtol * self.work.y[i].abs();
            dnf += (self.work.k1[i] / sk).powi(2);
            dny += (self.work.y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(h_max);
        let mut evals = 0;
        while evals < HINIT_PROBES {
            evals += 1;
            let w = &mut self.work;
            for i in 0..n {
                w.y1[i] = w.y[i] + h * w.k1[i];
            }
            sys.rhs(t + h, &w.y1, &mut w.k2);
            let mut der2 = 0.0;
            for i in 0..n {
                let sk = self.atol_at(i) + rtol * self.work.y[i].abs();
                der2 += ((self.work.k2[i] - self.work.k1[i]) / sk).powi(2);
            }
            // `f64::max` drops a NaN operand: a non-finite probe falls back to
            // the first-derivative estimate; the first step then finds out.
            let der12 = (der2.sqrt() / h).max(dnf.sqrt());
            let h1 = if der12 <= 1e-15 {
                (h * 1e-3).max(1e-6)
            } else {
                (0.01 / der12).powf(0.2)
            };
            let capped = 100.0 * h < h1;
            h = (100.0 * h).min(h1).min(h_max);
            if !capped || h >= h_max {
                break;
            }
        }
        // Never start below the underflow limit: let the controller, not the
        // heuristic, decide that the problem needs smaller steps.
        let floor = (2.0 * self.tol.h_min).min(h_max);
        let h = if h.is_finite() {
            h.max(floor)
        } else {
            h_max.min(1e-6).max(floor)
        };
        (h, evals)
    }

    /// One trial step of size `h` from `(t, y)` with `k1 = f(t, y)`: fills
    /// `y1`, `k2..k7` and returns the error norm (non-finite if any stage or
    /// the new state is).
    fn trial_step(&mut self, sys: &dyn OdeSystem, t: f64, h: f64) -> f64 {
        let rtol = self.tol.rtol;
        let scalar_atol = self.tol.atol;
        let Work {
            y,
            y1,
            ysti,
            k1,
            k2,
            k3,
            k4,
            k5,
            k6,
            k7,
            ..
        } = &mut self.work;
        let n = y.len();
        // Re-slice everything to `n` so the loops below compile without
        // bounds checks.
        let (y, y1, ysti) = (&y[..n], &mut y1[..n], &mut ysti[..n]);
        let (k1, k2, k3, k4) = (&k1[..n], &mut k2[..n], &mut k3[..n], &mut k4[..n]);
        let (k5, k6, k7) = (&mut k5[..n], &mut k6[..n], &mut k7[..n]);
        let atol_vec = &self.atol[..if self.atol.is_empty() { 0 } else { n }];
        for i in 0..n {
            y1[i] = y[i] + h * (A21 * k1[i]);
        }
        sys.rhs(t + C2 * h, y1, k2);
        for i in 0..n {
            y1[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        sys.rhs(t + C3 * h, y1, k3);
        for i in 0..n {
            y1[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        sys.rhs(t + C4 * h, y1, k4);
        for i in 0..n {
            y1[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        sys.rhs(t + C5 * h, y1, k5);
        for i in 0..n {
            ysti[i] =
                y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        sys.rhs(t + h, ysti, k6);
        for i in 0..n {
            y1[i] =
                y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        sys.rhs(t + h, y1, k7);
        // The scaled errors `e/sk` first (independent, so the divisions run
        // side by side; `ysti` is free after stage 6), then their squares
        // summed in component order.
        let q = ysti;
        if atol_vec.is_empty() {
            for i in 0..n {
                let e = h
                    * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
                let sk = scalar_atol + rtol * y[i].abs().max(y1[i].abs());
                q[i] = e / sk;
            }
        } else {
            for i in 0..n {
                let e = h
                    * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
                let sk = atol_vec[i] + rtol * y[i].abs().max(y1[i].abs());
                q[i] = e / sk;
            }
        }
        let mut err = 0.0;
        for &qi in q.iter() {
            err += qi.powi(2);
        }
        // `e` being finite does not imply `y1` is (overflow into y1 with a
        // finite slope), so check the state too.
        let finite = y1.iter().all(|v| v.is_finite());
        if finite {
            (err / n as f64).sqrt()
        } else {
            f64::NAN
        }
    }

    /// Dense-output coefficients of the accepted step `(t, y) → y1`.
    fn build_dense(&mut self, h: f64) {
        let Work {
            y,
            y1,
            k1,
            k3,
            k4,
            k5,
            k6,
            k7,
            rcont,
            ..
        } = &mut self.work;
        let n = y.len();
        let (r1, rest) = rcont.split_at_mut(n);
        let (r2, rest) = rest.split_at_mut(n);
        let (r3, rest) = rest.split_at_mut(n);
        let (r4, r5) = rest.split_at_mut(n);
        for i in 0..n {
            let ydiff = y1[i] - y[i];
            let bspl = h * k1[i] - ydiff;
            r1[i] = y[i];
            r2[i] = ydiff;
            r3[i] = bspl;
            r4[i] = ydiff - h * k7[i] - bspl;
            r5[i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
    }
}

/// The dense output of one accepted step, possibly truncated at `t1`.
pub(crate) struct DenseView<'a> {
    /// Where the interpolant starts (θ = 0).
    told: f64,
    /// Full step size (θ = 1 at `told + h`).
    h: f64,
    /// Reported end, `≤ told + h`.
    t1: f64,
    rcont: &'a [f64],
}

impl DenseView<'_> {
    /// The same polynomial, reported as ending at `t1`.
    pub(crate) fn truncated(&self, t1: f64) -> Self {
        DenseView {
            told: self.told,
            h: self.h,
            t1,
            rcont: self.rcont,
        }
    }
}

impl DenseStep for DenseView<'_> {
    fn t0(&self) -> f64 {
        self.told
    }

    fn t1(&self) -> f64 {
        self.t1
    }

    fn eval(&self, t: f64, out: &mut [f64]) {
        self.eval_range(t, 0, out);
    }

    fn eval_range(&self, t: f64, first: usize, out: &mut [f64]) {
        let n = self.rcont.len() / 5;
        let first = first.min(n);
        let end = (first + out.len()).min(n);
        let part = |k: usize| &self.rcont[k * n + first..k * n + end];
        let (r1, r2, r3, r4, r5) = (part(0), part(1), part(2), part(3), part(4));
        let theta = if self.h > 0.0 {
            (t - self.told) / self.h
        } else {
            0.0
        };
        let theta1 = 1.0 - theta;
        // `zip` rather than indexing: a wrong-length `out` is filled as far
        // as it goes instead of panicking.
        for (o, ((((a, b), c), d), e)) in out
            .iter_mut()
            .zip(r1.iter().zip(r2).zip(r3).zip(r4).zip(r5))
        {
            *o = a + theta * (b + theta1 * (c + theta * (d + theta1 * e)));
        }
    }
}

impl Solver for Dopri5 {
    fn next_step(&self) -> Option<f64> {
        Dopri5::next_step(self)
    }

    fn set_initial_step(&mut self, h: Option<f64>) {
        Dopri5::set_initial_step(self, h);
    }

    fn simultaneous_events(&self) -> &[usize] {
        Dopri5::simultaneous_events(self)
    }

    fn integrate_phase(
        &mut self,
        sys: &dyn OdeSystem,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        observer: &mut dyn FnMut(&dyn DenseStep),
    ) -> Result<Phase, SolveError> {
        self.events.clear_fired();
        self.check_request(sys, t0, y0, t_end)?;
        let n = y0.len();
        let mut stats = Stats::default();
        if y0.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite { t: t0 });
        }
        if t_end == t0 {
            return Ok(Phase {
                t: t0,
                y: y0.to_vec(),
                end: PhaseEnd::Horizon,
                stats,
            });
        }
        self.work.resize(n);
        self.work.y.copy_from_slice(y0);
        sys.rhs(t0, &self.work.y, &mut self.work.k1);
        stats.rhs_evals += 1;
        if self.work.k1.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite { t: t0 });
        }
        self.events.start(sys, t0, &self.work.y)?;

        let tol = self.tol;
        let span = t_end - t0;
        let mut h = match self.initial_step {
            Some(h) => h,
            None => {
                let (h, evals) = self.initial_step_guess(sys, t0, span);
                stats.rhs_evals += evals;
                h
            }
        };
        h = h.min(tol.h_max);

        let mut t = t0;
        let mut facold = FACOLD_MIN;
        // `facold^β`, recomputed only when `facold` changes.
        let mut facold_beta = facold.powf(BETA);
        let mut rejected_last = false;
        let mut nonfinite_last = false;
        loop {
            if stats.accepted + stats.rejected >= tol.max_steps {
                return Err(SolveError::TooManySteps {
                    t,
                    max_steps: tol.max_steps,
                });
            }
            if h < tol.h_min || t + h == t {
                return Err(if nonfinite_last {
                    SolveError::NonFinite { t }
                } else {
                    SolveError::StepSizeUnderflow { t, h }
                });
            }
            // Stretch the step by up to 1 % rather than leave a sliver.
            let last = t + 1.01 * h >= t_end;
            if last {
                h = t_end - t;
            }
            let err = self.trial_step(sys, t, h);
            stats.rhs_evals += 6;
            if !err.is_finite() {
                stats.rejected += 1;
                rejected_last = true;
                nonfinite_last = true;
                h /= FACC1;
                continue;
            }
            nonfinite_last = false;
            let fac11 = err.powf(EXPO1);
            if err > 1.0 {
                stats.rejected += 1;
                rejected_last = true;
                h /= FACC1.min(fac11 / SAFE);
                continue;
            }

            // Accepted.
            stats.accepted += 1;
            let fac = (fac11 / facold_beta / SAFE).clamp(FACC2, FACC1);
            facold = err.max(FACOLD_MIN);
            facold_beta = facold.powf(BETA);
            let mut h_new = (h / fac).min(tol.h_max);
            if rejected_last {
                h_new = h_new.min(h);
            }
            rejected_last = false;
            self.last_step = Some(h);
            self.next_step = Some(h_new);
            self.build_dense(h);
            let t1 = if last { t_end } else { t + h };
            let view = DenseView {
                told: t,
                h,
                t1,
                rcont: &self.work.rcont,
            };
            if let Some((index, t_ev)) =
                self.events
                    .after_step(sys, &view, &self.work.y1, tol.event_tol)?
            {
                let mut y = vec![0.0; n];
                view.eval(t_ev, &mut y);
                if t_ev > t {
                    observer(&view.truncated(t_ev));
                }
                return Ok(Phase {
                    t: t_ev,
                    y,
                    end: PhaseEnd::Event { index },
                    stats,
                });
            }
            observer(&view);
            if last {
                return Ok(Phase {
                    t: t_end,
                    y: self.work.y1.clone(),
                    end: PhaseEnd::Horizon,
                    stats,
                });
            }
            // FSAL: the last stage is f(t1, y1).
            let w = &mut self.work;
            std::mem::swap(&mut w.k1, &mut w.k7);
            std::mem::swap(&mut w.y, &mut w.y1);
            t = t1;
            h = h_new;
        }
    }
}
