//! Settings of a run: solver tolerances, sampling, stopping.

use crate::integrate::Tolerances;
use crate::transmission::Transmission;
use serde::{Deserialize, Serialize};

/// Step-size control (see [`crate::integrate::Tolerances`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSettings {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (state in rad/s, bar, N·m, kJ).
    pub atol: f64,
    /// Largest step, s.
    pub h_max_s: f64,
    /// Smallest step, s.
    pub h_min_s: f64,
    /// Most steps per phase.
    pub max_steps: usize,
    /// Event location tolerance, s.
    pub event_tol_s: f64,
    /// The run's work budget (steps and events); no wall clock, so a run
    /// that fails on it fails the same way on every machine.
    #[serde(default)]
    pub budget: Budget,
}

/// The work budget of one run: the whole run, and a stop rule per
/// simulated second after a grace allowance. The reference shifts take
/// 150–230 steps and 1.4–3.3 events per simulated second (F2(N) → F3(P):
/// 400 steps, 9 events in 2.69 s); a run that needs a thousand times that
/// is stiff or chattering beyond what the model is for and ends with
/// [`crate::SimError::Budget`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Budget {
    /// Most steps (accepted and rejected) of the whole run.
    pub max_steps: usize,
    /// Most phases ended by an event in the whole run.
    pub max_events: usize,
    /// Steps allowed before the per-second rule applies.
    pub grace_steps: usize,
    /// Most steps per simulated second beyond the grace.
    pub steps_per_s: f64,
    /// Events allowed before the per-second rule applies.
    pub grace_events: usize,
    /// Most events per simulated second beyond the grace.
    pub events_per_s: f64,
}

impl Default for Budget {
    fn default() -> Self {
        Self {
            max_steps: 5_000_000,
            max_events: 200_000,
            grace_steps: 20_000,
            steps_per_s: 200_000.0,
            grace_events: 2_000,
            events_per_s: 20_000.0,
        }
    }
}

impl Budget {
    /// `Some(what)` when `steps` and `events` after `elapsed_s` simulated
    /// seconds exceed the budget.
    pub fn exceeded(&self, steps: usize, events: usize, elapsed_s: f64) -> Option<String> {
        let rate = |grace: usize, per_s: f64| grace as f64 + per_s * elapsed_s.max(0.0);
        if steps > self.max_steps {
            Some(format!(
                "{steps} steps, the most of a run is {}",
                self.max_steps
            ))
        } else if events > self.max_events {
            Some(format!(
                "{events} events, the most of a run is {}",
                self.max_events
            ))
        } else if steps as f64 > rate(self.grace_steps, self.steps_per_s) {
            Some(format!(
                "{steps} steps in {elapsed_s:.6} simulated s (at most {} + {} per simulated s): the solution is too stiff",
                self.grace_steps, self.steps_per_s
            ))
        } else if events as f64 > rate(self.grace_events, self.events_per_s) {
            Some(format!(
                "{events} events in {elapsed_s:.6} simulated s (at most {} + {} per simulated s): the clutches chatter",
                self.grace_events, self.events_per_s
            ))
        } else {
            None
        }
    }
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-6,
            h_max_s: 0.01,
            h_min_s: 1e-12,
            max_steps: 200_000,
            event_tol_s: 1e-10,
            budget: Budget::default(),
        }
    }
}

impl SolverSettings {
    /// As the integrator's tolerances.
    pub fn tolerances(&self) -> Tolerances {
        Tolerances {
            rtol: self.rtol,
            atol: self.atol,
            h_max: self.h_max_s,
            h_min: self.h_min_s,
            max_steps: self.max_steps,
            event_tol: self.event_tol_s,
        }
    }

    /// Every tolerance divided by `factor` (for convergence checks).
    pub fn tightened(&self, factor: f64) -> Self {
        Self {
            rtol: self.rtol / factor,
            atol: self.atol / factor,
            ..*self
        }
    }
}

/// How a run is sampled and when it stops.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimOptions {
    /// Solver settings.
    pub solver: SolverSettings,
    /// Index sampling rate, Hz.
    pub sample_rate_hz: f64,
    /// Span of the impact (jerk) difference, s: 40 ms by default, `1/ω_n`
    /// of a 4 Hz first driveline mode the rigid model does not resolve
    /// (see [`crate::indices`]).
    pub impact_span_s: f64,
    /// Band of the shift-time criterion (0.01 = 99 % of stable speed).
    pub shift_band: f64,
    /// The run starts this long before the first command, s.
    pub lead_s: f64,
    /// It ends at the latest this long after the last command, s.
    pub horizon_s: f64,
    /// It ends earlier once settled: to-range reached, pressures still, the
    /// output within this relative band of n̄ ...
    pub settle_band: f64,
    /// ... for this long, s.
    pub settle_dwell_s: f64,
    /// Keep a trace at this rate, Hz (`None`: no trace).
    pub trace_rate_hz: Option<f64>,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            solver: SolverSettings::default(),
            sample_rate_hz: 1000.0,
            impact_span_s: 0.04,
            shift_band: 0.01,
            lead_s: 0.2,
            horizon_s: 4.0,
            settle_band: 0.002,
            settle_dwell_s: 0.3,
            trace_rate_hz: None,
        }
    }
}

impl SimOptions {
    /// The defaults with the measuring definitions `t` carries
    /// ([`crate::transmission::Measurement`]) applied.
    pub fn for_transmission(t: &Transmission) -> Self {
        let mut o = Self::default();
        if let Some(span) = t.measurement.as_ref().and_then(|m| m.impact_span_s) {
            o.impact_span_s = span;
        }
        o
    }
}
