//! `hmcvt run` on a continuous-run design: one simulation through the
//! ranges, its report, and the trace, plot and page asked for.

use hmcvt_sim::SimOptions;

use super::args::{RunArgs, RunFormat};
use super::figures::figures_of;
use crate::contract::SCHEMA_VERSION;
use crate::contract::continuous::{ContinuousReport, EnergyRef, RangeChangeRef, SolverRef};
use crate::contract::run::RunStatus;
use crate::input::design::continuous::LoadedContinuous;
use crate::output;
use crate::render::table::{self, Style};
use crate::render::{csv, html, svg};

/// A finished continuous run: report and simulator outcome.
pub struct ContinuousDone {
    /// The report.
    pub report: ContinuousReport,
    /// The outcome (with its trace), or the error.
    pub outcome: Result<hmcvt_sim::ContinuousOutcome, String>,
}

/// Simulates a continuous design.
pub fn run(loaded: &LoadedContinuous) -> ContinuousDone {
    let options = SimOptions {
        trace_rate_hz: Some(loaded.design.trace_rate_hz),
        ..SimOptions::for_transmission(&loaded.transmission)
    };
    let outcome = hmcvt_sim::simulate_continuous(&loaded.transmission, &loaded.run(), &options)
        .map_err(|e| e.to_string());
    let solver = outcome.as_ref().ok().map(|o| SolverRef {
        steps: o.stats.steps,
        rejected: o.stats.rejected,
        rhs_evals: o.stats.rhs_evals,
        phases: o.stats.phases,
    });
    let (status, error, range_changes, energy) = match &outcome {
        Ok(o) => (
            RunStatus::Ok,
            None,
            o.shifts
                .iter()
                .map(|s| RangeChangeRef {
                    shift: s.shift.clone(),
                    at_s: s.at_s,
                    figures: figures_of(&s.indices, s.e, true, None),
                })
                .collect(),
            Some(EnergyRef {
                engine_work_j: o.energy.engine_work_j,
                load_work_j: o.energy.load_work_j,
                friction_work_j: o.energy.friction_work_j,
                leakage_loss_j: o.energy.leakage_loss_j,
                relative_residual: o.energy.relative_residual(),
            }),
        ),
        Err(e) => (RunStatus::Failed, Some(e.clone()), Vec::new(), None),
    };
    ContinuousDone {
        report: ContinuousReport {
            schema_version: SCHEMA_VERSION,
            kind: "continuous".into(),
            design: crate::contract::design::ContinuousSummary::from(loaded),
            status,
            error,
            range_changes,
            energy,
            solver,
        },
        outcome,
    }
}

/// `hmcvt run` on a continuous design: the report, and the trace, plot and
/// page asked for.
pub(super) fn command(args: &RunArgs, loaded: &LoadedContinuous) -> anyhow::Result<String> {
    let done = run(loaded);
    if let Some(dir) = &args.trace
        && let Ok(o) = &done.outcome
    {
        if let Some(t) = &o.trace {
            output::write_file(&dir.join("continuous.csv"), csv::trace_csv(t).as_bytes())?;
        }
        let svg = svg::continuous_svg(&loaded.design.title, o)?;
        output::write_file(&dir.join("continuous.svg"), svg.as_bytes())?;
    }
    if let Some(path) = &args.html {
        let plot = match &done.outcome {
            Ok(o) => Some(html::run::Plot {
                caption: "The whole continuous run against time (s): shaft speeds (r/min), output torque (N·m) and the displacement ratio e (–); the vertical lines mark the range changes.".into(),
                alt: format!("Time plot of the continuous run {}", loaded.design.title),
                svg: svg::continuous_svg(&loaded.design.title, o)?,
            }),
            Err(_) => None,
        };
        let page = html::continuous::page(&done.report, plot.as_ref());
        output::write_file(path, page.as_bytes())?;
    }
    let text = match args.format {
        RunFormat::Json => serde_json::to_string_pretty(&done.report)? + "\n",
        RunFormat::Table => table::continuous::render(&done.report, Style::Terminal),
        RunFormat::Markdown => table::continuous::render(&done.report, Style::Markdown),
        RunFormat::Csv => {
            return Err(crate::error::input(format!(
                "--format csv: a continuous run has no runs table ({}); use --format json, or --trace for its samples",
                loaded.origin
            )));
        }
    };
    output::emit(args.out.as_deref(), text)
}
