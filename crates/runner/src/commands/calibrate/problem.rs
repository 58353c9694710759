//! The objective: a point of the parameters' unit cube → a transmission →
//! every target design simulated on it → the loss.

use hmcvt_sim::Transmission;

use super::file::{Calibration, Target};
use super::loss;
use super::measured::trace_responses;
use super::point::build;
use crate::commands::run::{self, Missing, RunConfig};
use crate::contract::calibration::Terms;
use crate::contract::run::RunReport;
use crate::contract::run::RunStatus;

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
        pooling: None,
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
                failed_runs += report
                    .runs
                    .iter()
                    .filter(|r| r.status != RunStatus::Ok)
                    .count();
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
