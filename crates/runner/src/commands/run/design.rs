//! A design from runs to conclusion: simulate, record, analyse, rank,
//! confirm, and set beside the study.

use hmcvt_doe::{Goal, RangeOptions, Reduction};
use hmcvt_sim::Outcome;

pub use super::args::Missing;
use super::confirmation::confirm;
use super::figures::{commands, figures, quantity};
use super::noise;
use super::parallel::options_of;
use super::ranking::rank;
use super::side_by_side;
use crate::commands::analyze::{self, Request};
use crate::contract::SCHEMA_VERSION;
use crate::contract::analyze::AnalyzeReport;
use crate::contract::design::DesignSummary;
use crate::contract::run::{RunRecord, RunReport, RunStatus};
use crate::error::input;
use crate::input::design::Loaded;
use crate::input::responses::Responses;

/// How to run a design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunConfig {
    /// Threads (0: one per core).
    pub jobs: usize,
    /// Keep traces at this rate, Hz.
    pub trace_rate_hz: Option<f64>,
    /// Failed-run treatment.
    pub missing: Missing,
    /// The ANOVA pooling rule, instead of the design's (`--pooling`).
    pub pooling: Option<hmcvt_doe::Pooling>,
}

/// A design's report with the outcomes it was made from (for traces and plots).
pub struct DesignRun {
    /// The report.
    pub report: RunReport,
    /// Outcome of every run, in run order.
    pub outcomes: Vec<Result<Outcome, String>>,
    /// Outcome of the confirmation run.
    pub confirmation: Option<Result<Outcome, String>>,
}

/// Runs a loaded design.
pub fn run_design(loaded: &Loaded, cfg: &RunConfig) -> anyhow::Result<DesignRun> {
    let d = &loaded.design;
    let options = options_of(loaded, cfg.trace_rate_hz);
    let conditions = noise::conditions(loaded)?;
    let mut by_condition = noise::simulate(loaded, &conditions, &loaded.runs, &options, cfg.jobs)?;
    let mut warnings = Vec::new();
    let records: Vec<RunRecord> = if conditions.is_empty() {
        loaded
            .runs
            .iter()
            .zip(&by_condition[0])
            .map(|(plan, o)| record(loaded, plan, o))
            .collect()
    } else {
        loaded
            .runs
            .iter()
            .enumerate()
            .map(|(k, plan)| {
                let per: Vec<_> = by_condition.iter().map(|row| &row[k]).collect();
                noise::record(plan, &d.indices, &per, commands(plan))
            })
            .collect()
    };
    if !conditions.is_empty() {
        warnings.extend(noise::sn_mismatch(&d.indices));
        warnings.extend(noise::unreached(&records, &d.indices));
    }
    // The traces and plots show the design's own runs, or noise condition 1's.
    let outcomes = by_condition.swap_remove(0);
    let same_schedule = crate::input::design::same_schedules(&loaded.runs);
    warnings.extend(same_schedule.iter().map(|g| g.warning()));
    if let Some(w) = failed_runs(loaded, &records, cfg.missing) {
        warnings.push(w);
    }
    for (i, ix) in d.indices.iter().enumerate() {
        for r in records
            .iter()
            .filter(|r| r.status == RunStatus::Ok && r.responses[i].is_none())
        {
            warnings.push(format!(
                "run {}: index {} ({:?}) is undefined for this shift",
                r.run, ix.name, ix.quantity
            ));
        }
    }

    let analysis = analyse(loaded, &records, cfg, &mut warnings)?;
    let ranking = rank(loaded, &records);
    let (confirmation, confirmation_outcome) = match &analysis {
        Some(a) => {
            let req = request_with(
                loaded,
                Responses {
                    names: a.indices.iter().map(|ix| ix.name.clone()).collect(),
                    values: a.indices.iter().map(|ix| ix.responses.clone()).collect(),
                },
                cfg.pooling,
            );
            let (c, o) = confirm(loaded, &conditions, a, &records, &options, &req)?;
            (Some(c), Some(o))
        }
        None => (None, None),
    };
    let published = side_by_side::compare(
        loaded,
        &records,
        analysis.as_ref(),
        &ranking,
        confirmation.as_ref(),
    );
    let report = RunReport {
        schema_version: SCHEMA_VERSION,
        kind: "run".into(),
        design: DesignSummary::from(loaded),
        runs: records,
        analysis,
        ranking,
        confirmation,
        published,
        same_schedule,
        noise_conditions: conditions.iter().map(|(c, _)| c.clone()).collect(),
        warnings,
    };
    Ok(DesignRun {
        report,
        outcomes,
        confirmation: confirmation_outcome,
    })
}

/// The record of a run simulated once.
fn record(
    loaded: &Loaded,
    plan: &crate::input::design::RunPlan,
    o: &Result<Outcome, String>,
) -> RunRecord {
    let d = &loaded.design;
    let (status, error, responses, figs) = match o {
        Ok(o) => (
            RunStatus::Ok,
            None,
            d.indices
                .iter()
                .map(|ix| quantity(o, ix.quantity))
                .collect(),
            Some(figures(o)),
        ),
        Err(e) => (
            RunStatus::Failed,
            Some(e.clone()),
            vec![None; d.indices.len()],
            None,
        ),
    };
    RunRecord {
        run: plan.run,
        levels: plan.levels.clone(),
        commands: commands(plan),
        status,
        error,
        responses,
        figures: figs,
        noise: Vec::new(),
        sn: Vec::new(),
    }
}

fn analyse(
    loaded: &Loaded,
    records: &[RunRecord],
    cfg: &RunConfig,
    warnings: &mut Vec<String>,
) -> anyhow::Result<Option<AnalyzeReport>> {
    let missing = cfg.missing;
    let d = &loaded.design;
    let failed = records
        .iter()
        .filter(|r| r.status == RunStatus::Failed)
        .count();
    if !loaded.orthogonal || failed == records.len() {
        return Ok(None);
    }
    let mut values: Vec<Vec<f64>> = Vec::with_capacity(d.indices.len());
    for (i, ix) in d.indices.iter().enumerate() {
        let col: Vec<Option<f64>> = records.iter().map(|r| r.responses[i]).collect();
        let known: Vec<f64> = col.iter().flatten().copied().collect();
        if known.len() < col.len() {
            match missing {
                // Failed runs alone: the status line of `failed_runs` says it.
                Missing::Skip if col.len() - known.len() == failed => return Ok(None),
                Missing::Skip => {
                    warnings.push(format!(
                        "index {}: {} of {} runs have no value, so the array is unbalanced and is not analysed (--missing mean substitutes the mean of the other runs)",
                        ix.name,
                        col.len() - known.len(),
                        col.len()
                    ));
                    return Ok(None);
                }
                Missing::Mean if known.is_empty() => {
                    warnings.push(format!(
                        "index {}: no run has a value; not analysed",
                        ix.name
                    ));
                    return Ok(None);
                }
                Missing::Mean => {
                    let m = known.iter().sum::<f64>() / known.len() as f64;
                    let missing_runs = col.len() - known.len();
                    warnings.push(if d.noise.is_some() {
                        format!(
                            "index {}: {missing_runs} missing run values replaced, under each noise condition, by the mean of the other runs under it",
                            ix.name
                        )
                    } else {
                        format!(
                            "index {}: {missing_runs} missing run values replaced by the mean of the others ({m:.4})",
                            ix.name
                        )
                    });
                    values.push(col.iter().map(|v| v.unwrap_or(m)).collect());
                    continue;
                }
            }
        }
        values.push(known);
    }
    let mut req = request_with(
        loaded,
        Responses {
            names: d.indices.iter().map(|i| i.name.clone()).collect(),
            values,
        },
        cfg.pooling,
    );
    if d.noise.is_some() {
        // The replicates: each run under every noise condition; the index's
        // values are their per-run means.
        req.replicates = Vec::with_capacity(d.indices.len());
        for (i, ix) in d.indices.iter().enumerate() {
            let Some(table) = noise::tables(records, i, missing) else {
                return Ok(None);
            };
            req.responses.values[i] = table
                .iter()
                .map(|v| v.iter().sum::<f64>() / v.len() as f64)
                .collect();
            req.replicates.push(Some(analyze::Replicated {
                sn: ix.sn_kind(),
                values: table,
            }));
        }
    }
    analyze::run(&req)
        .map(Some)
        .map_err(|e| input(format!("{}: {e}", loaded.origin)))
}

/// The status line of a design with failed runs: how many of which runs,
/// and what becomes of the analysis (`None` when every run succeeded). The
/// runs' own errors are in their records.
fn failed_runs(loaded: &Loaded, records: &[RunRecord], missing: Missing) -> Option<String> {
    let failed: Vec<String> = records
        .iter()
        .filter(|r| r.status == RunStatus::Failed)
        .map(|r| r.run.to_string())
        .collect();
    let n = records.len();
    if failed.is_empty() {
        return None;
    }
    if failed.len() == n {
        return Some(format!(
            "all {n} runs failed, so nothing is analysed or ranked (each run's error is in the report)"
        ));
    }
    let what = match (loaded.orthogonal, missing) {
        (false, _) => "they are not ranked",
        (true, Missing::Skip) => {
            "the array is unbalanced and not analysed; --missing mean substitutes the mean of the other runs"
        }
        (true, Missing::Mean) => "each index's mean of the other runs stands in for them",
    };
    Some(format!(
        "{} of {n} runs failed (run{} {}): {what}",
        failed.len(),
        if failed.len() == 1 { "" } else { "s" },
        failed.join(", ")
    ))
}

/// Whether every run of the report failed.
pub fn all_failed(r: &RunReport) -> bool {
    r.runs.iter().all(|x| x.status == RunStatus::Failed)
}

/// The analysis request of a design over `responses` (one column per design
/// index): the design's array, columns, goals, weights and level times, K
/// exact, the default reduction, the design's pooling rule (default none).
pub fn request(loaded: &Loaded, responses: Responses) -> Request {
    request_with(loaded, responses, None)
}

/// [`request`] with `pooling` instead of the design's rule, when given.
fn request_with(
    loaded: &Loaded,
    responses: Responses,
    pooling: Option<hmcvt_doe::Pooling>,
) -> Request {
    let d = &loaded.design;
    Request {
        array: loaded.array.clone(),
        columns: loaded.columns.clone(),
        responses,
        goals: d.indices.iter().map(|i| i.goal).collect(),
        weights: d.indices.iter().map(|i| i.weight).collect(),
        sources: analyze::Sources::design(d.pooling, pooling),
        level_times: Some(d.factors.iter().map(|f| f.level_times_s.clone()).collect()),
        options: RangeOptions {
            goal: Goal::SmallerIsBetter,
            round_k: None,
            reduction: Reduction::HalfOfLargest,
        },
        pooling: pooling.or(d.pooling).unwrap_or_default(),
        published: None,
        interactions: loaded.interactions.clone(),
        replicates: Vec::new(),
        confirmations: Vec::new(),
    }
}
