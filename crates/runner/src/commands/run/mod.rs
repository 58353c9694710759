//! `hmcvt run`: a design from runs to conclusion.
//!
//! 1. Simulate every run in parallel ([`parallel`]).
//! 2. Record each run's figures, or its error.
//! 3. When the runs form an orthogonal array and none failed: range
//!    analysis, ANOVA, comprehensive balance and sequence of the design's
//!    indices ([`crate::commands::analyze`]). A failed run unbalances the
//!    array: the analysis is skipped with a warning unless `--missing mean` substitutes
//!    the mean of the other runs (the classical missing-value treatment).
//! 4. Rank the runs by their weighted index ranks (every design; the only
//!    conclusion for explicit, non-orthogonal runs such as the bench
//!    schedules): each index ranks the successful runs (1 = best, ties share
//!    the mean rank), a run's score is Σ weight × rank, the lowest score wins
//!    and a tie goes to the lower run number.
//! 5. Simulate the balanced levels as a confirmation run and set it beside the
//!    additive model's prediction.
//! 6. Set this model's figures beside the study's.
//!
//! A continuous-run design is one simulation instead ([`continuous`]).

pub mod args;
pub(crate) mod confirmation;
pub mod continuous;
mod design;
pub(crate) mod figures;
pub(crate) mod noise;
pub mod parallel;
pub(crate) mod plots;
mod ranking;
pub mod sequence_match;
pub(crate) mod side_by_side;
mod traces;

pub(crate) use design::request;
pub use design::{DesignRun, Missing, RunConfig, all_failed, run_design};

use args::{RunArgs, RunFormat};

use crate::error::Failed;
use crate::input::design::{self as design_file, AnyDesign};
use crate::output;
use crate::render::html;
use crate::render::table::{self, Style};

/// `hmcvt run`: a design file (of either kind) run and reported.
pub fn command(args: &RunArgs) -> anyhow::Result<String> {
    let override_t = args
        .transmission
        .as_deref()
        .map(design_file::load_transmission)
        .transpose()?;
    let loaded = match design_file::load_any(&args.design)? {
        AnyDesign::Runs(mut l) => {
            if let Some(t) = override_t {
                l.transmission = t;
            }
            *l
        }
        AnyDesign::Continuous(mut l) => {
            if let Some(t) = override_t {
                l.transmission = t;
            }
            return continuous::command(args, &l);
        }
    };
    let cfg = RunConfig {
        jobs: args.jobs,
        trace_rate_hz: (args.trace.is_some() || args.html.is_some())
            .then_some(output::TRACE_RATE_HZ),
        missing: args.missing,
        pooling: args
            .pooling
            .map(crate::commands::analyze::args::PoolingArg::pooling),
    };
    let done = run_design(&loaded, &cfg)?;
    if let Some(dir) = &args.trace {
        traces::write_traces(dir, &loaded, &done)?;
    }
    if let Some(path) = &args.html {
        let plots = plots::plots(&loaded, &done)?;
        let page = html::run::page(&done.report, &plots);
        output::write_file(path, page.as_bytes())?;
    }
    let text = match args.format {
        RunFormat::Json => serde_json::to_string_pretty(&done.report)? + "\n",
        RunFormat::Table => table::run::render(&done.report, Style::Terminal),
        RunFormat::Markdown => table::run::render(&done.report, Style::Markdown),
        RunFormat::Csv => crate::render::export::runs_csv(&done.report)?,
    };
    let stdout = output::emit(args.out.as_deref(), text)?;
    let warnings = &done.report.warnings;
    // The status line (the last warning) is the error.
    if all_failed(&done.report)
        && let Some((status, others)) = warnings.split_last()
    {
        for w in others {
            eprintln!("warning: {w}");
        }
        return Err(Failed {
            stdout,
            messages: vec![format!("{}: {status}", loaded.origin)],
            status: 1,
        }
        .into());
    }
    // Diagnostics on stderr, whatever the format (the report keeps them too).
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok(stdout)
}
