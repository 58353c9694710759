//! The objective: a point of the parameters' unit cube → a transmission →
//! every target design simulated on it → the loss.

use hmcvt_sim::Transmission;
use serde_json::Value;

use super::file::{Calibration, Target};
use super::loss::{self, Terms};
use super::params::Resolved;
use crate::run::{self, Missing, RunConfig};
use crate::run_report::RunReport;

/// The transmission at `u` (one coordinate per parameter, folded into the
/// unit interval), checked; the error is the simulator's.
pub fn build(base: &Value, params: &[Resolved], u: &[f64]) -> Result<Transmission, String> {
    let mut v = base.clone();
    for (p, &x) in params.iter().zip(u) {
        p.apply(&mut v, p.spec.value(x));
    }
    let t: Transmission = serde_json::from_value(v).map_err(|e| e.to_string())?;
    t.validate().map_err(|e| e.to_string())?;
    Ok(t)
}

/// The parameter values at `u`.
pub fn values(params: &[Resolved], u: &[f64]) -> Vec<f64> {
    params
        .iter()
        .zip(u)
        .map(|(p, &x)| p.spec.value(x))
        .collect()
}

/// The responses of measured traces (one per run, in run order) under the
/// measuring definitions of `t`: the simulator's index code on each trace,
/// from the run's first command, n̄ and T̄ the mean of the last samples.
/// The error names the run.
pub fn trace_responses(
    loaded: &crate::design::Loaded,
    traces: &[crate::indices_csv::MeasuredTrace],
    t: &Transmission,
) -> Result<crate::responses::Responses, (usize, String)> {
    let fd = &t.load.final_drive;
    let span = hmcvt_sim::SimOptions::for_transmission(t).impact_span_s;
    let d = &loaded.design;
    let mut values = vec![Vec::with_capacity(traces.len()); d.indices.len()];
    for (plan, tr) in loaded.runs.iter().zip(traces) {
        let from = plan
            .commands
            .iter()
            .map(|c| c.1)
            .fold(f64::INFINITY, f64::min);
        let o = crate::indices_trace::MeasureOptions {
            from_s: from.is_finite().then_some(from),
            stable_speed_rpm: None,
            stable_torque_nm: None,
            stable_samples: crate::indices_cmd::STABLE_SAMPLES,
            ground_m_per_rad: fd.wheel_radius_m / fd.axle_ratio,
            impact_span_s: span,
        };
        let m = crate::indices_trace::measure(tr, &o).map_err(|(_, e)| (plan.run, e))?;
        for (k, ix) in d.indices.iter().enumerate() {
            let v = crate::run::quantity_of(&m.indices, ix.quantity).ok_or_else(|| {
                (
                    plan.run,
                    format!("index {} is undefined for this trace", ix.name),
                )
            })?;
            values[k].push(v);
        }
    }
    Ok(crate::responses::Responses {
        names: d.indices.iter().map(|i| i.name.clone()).collect(),
        values,
    })
}

/// One design simulated on `t`, one thread (the caller parallelises).
pub fn run_target(target: &Target, t: &Transmission) -> anyhow::Result<RunReport> {
    let mut loaded = target.loaded.clone();
    loaded.transmission = t.clone();
    if let Some(traces) = &target.traces {
        // Measured with this candidate's definitions (span, final drive).
        loaded.published_responses = Some(
            trace_responses(&loaded, traces, t)
                .map_err(|(run, e)| anyhow::anyhow!("trace of run {run}: {e}"))?,
        );
    }
    let cfg = RunConfig {
        jobs: 1,
        trace_rate_hz: None,
        missing: Missing::Skip,
    };
    Ok(run::run_design(&loaded, &cfg)?.report)
}

/// The loss at one point, with its parts.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Total loss.
    pub loss: f64,
    /// Terms per target, in file order.
    pub terms: Vec<Terms>,
    /// Failed runs over all targets.
    pub failed_runs: usize,
    /// Why the transmission itself was invalid, if it was.
    pub invalid: Option<String>,
}

/// The loss of `targets` on the transmission at `u`.
pub fn evaluate(cal: &Calibration, targets: &[Target], u: &[f64]) -> Evaluation {
    let w = &cal.file.loss;
    let t = match build(&cal.base_json, &cal.parameters, u) {
        Ok(t) => t,
        Err(e) => {
            let terms = vec![Terms::worst(); targets.len()];
            let loss = targets
                .iter()
                .zip(&terms)
                .map(|(tg, tm)| tg.weight * tm.total(w))
                .sum();
            let failed_runs = targets.iter().map(|t| t.loaded.runs.len()).sum();
            return Evaluation {
                loss,
                terms,
                failed_runs,
                invalid: Some(e),
            };
        }
    };
    let mut terms = Vec::with_capacity(targets.len());
    let mut failed_runs = 0;
    for tg in targets {
        match run_target(tg, &t) {
            Ok(report) => {
                failed_runs += report.runs.iter().filter(|r| r.status != "ok").count();
                terms.push(loss::terms(&tg.loaded, &report));
            }
            Err(_) => {
                failed_runs += tg.loaded.runs.len();
                terms.push(Terms::worst());
            }
        }
    }
    let loss = targets
        .iter()
        .zip(&terms)
        .map(|(tg, tm)| tg.weight * tm.total(w))
        .sum();
    Evaluation {
        loss,
        terms,
        failed_runs,
        invalid: None,
    }
}
