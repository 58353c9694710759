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
