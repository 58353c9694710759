//! `hmcvt run`: a design from runs to conclusion.
//!
//! 1. Simulate every run in parallel ([`crate::execute`]).
//! 2. Record each run's figures, or its error.
//! 3. When the runs form an orthogonal array and none failed: range
//!    analysis, ANOVA, comprehensive balance and sequence of the design's
//!    indices ([`crate::analyze`]). A failed run unbalances the array: the
//!    analysis is skipped with a warning unless `--missing mean` substitutes
//!    the mean of the other runs (the classical missing-value treatment).
//! 4. Rank the runs by their weighted index ranks (every design; the only
//!    conclusion for explicit, non-orthogonal runs such as the bench
//!    schedules): each index ranks the successful runs (1 = best, ties share
//!    the mean rank), a run's score is Σ weight × rank, the lowest score wins
//!    and a tie goes to the lower run number.
//! 5. Simulate the balanced levels as a confirmation run and set it beside the
//!    additive model's prediction.
//! 6. Set this model's figures beside the study's.

use hmcvt_doe::{Goal, RangeOptions, Reduction};
use hmcvt_sim::Outcome;

use crate::analyze::{self, Request};
use crate::design::{Loaded, Quantity, RunPlan};
use crate::error::input;
use crate::execute::{options_of, simulate_all};
use crate::report::{AnalyzeReport, SCHEMA_VERSION};
use crate::responses::Responses;
use crate::run_report::*;

/// What to do with a failed run of an orthogonal array.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Missing {
    /// Leave the array unanalysed.
    #[default]
    Skip,
    /// Substitute the mean of the successful runs.
    Mean,
}

/// How to run a design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunConfig {
    /// Threads (0: one per core).
    pub jobs: usize,
    /// Keep traces at this rate, Hz.
    pub trace_rate_hz: Option<f64>,
    /// Failed-run treatment.
    pub missing: Missing,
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

/// The value of a design quantity in a simulated shift; `None` where the
/// shift does not define it (no shift time when the speed never left its band).
pub fn quantity(o: &Outcome, q: Quantity) -> Option<f64> {
    quantity_of(&o.indices, q)
}

/// The value of a design quantity in a shift's indices (simulated or
/// measured from a trace).
pub fn quantity_of(i: &hmcvt_sim::ShiftIndices, q: Quantity) -> Option<f64> {
    Some(match q {
        Quantity::SpeedDropPercent => i.speed_drop_percent,
        Quantity::LoadCoefficient => i.load_coefficient,
        Quantity::HmShaftImpact => i.hm_impact_m_s3,
        Quantity::OutputImpact => i.output_impact_m_s3,
        Quantity::ShiftTimeS => i.shift_time_s?,
        Quantity::MinOutputSpeedRpm => i.min_output_speed_rpm,
        Quantity::MaxOutputTorqueNm => i.max_output_torque_nm,
        Quantity::FrictionWorkJ => i.clutches.iter().map(|c| c.friction_work_j).sum(),
    })
}

fn figures(o: &Outcome) -> Figures {
    figures_of(&o.indices, o.e, o.settled, Some(&o.stats))
}

/// The report figures of a shift's indices (also for the range changes of a
/// continuous run).
pub fn figures_of(
    i: &hmcvt_sim::ShiftIndices,
    e: f64,
    settled: bool,
    stats: Option<&hmcvt_sim::RunStats>,
) -> Figures {
    Figures {
        e,
        stable_output_speed_rpm: i.stable_output_speed_rpm,
        stable_output_torque_nm: i.stable_output_torque_nm,
        speed_drop_percent: i.speed_drop_percent,
        load_coefficient: i.load_coefficient,
        hm_shaft_impact_m_s3: i.hm_impact_m_s3,
        hm_shaft_impact_at_s: i.hm_impact_at_s,
        output_impact_m_s3: i.output_impact_m_s3,
        output_impact_at_s: i.output_impact_at_s,
        shift_time_s: i.shift_time_s,
        min_output_speed_rpm: i.min_output_speed_rpm,
        min_output_speed_at_s: i.min_output_speed_at_s,
        max_output_torque_nm: i.max_output_torque_nm,
        max_output_torque_at_s: i.max_output_torque_at_s,
        friction_work_j: i.clutches.iter().map(|c| c.friction_work_j).sum(),
        clutches: i
            .clutches
            .iter()
            .map(|c| ClutchRef {
                name: c.name.clone(),
                friction_work_j: c.friction_work_j,
                peak_slip_power_w: c.peak_slip_power_w,
            })
            .collect(),
        settled,
        steps: stats.map(|s| s.steps),
        rhs_evals: stats.map(|s| s.rhs_evals),
    }
}

fn commands(plan: &RunPlan) -> Vec<CommandRef> {
    plan.commands
        .iter()
        .map(|(c, t)| CommandRef {
            clutch: c.clone(),
            time_s: *t,
        })
        .collect()
}

/// Runs a loaded design.
pub fn run_design(loaded: &Loaded, cfg: &RunConfig) -> anyhow::Result<DesignRun> {
    let d = &loaded.design;
    let options = options_of(loaded, cfg.trace_rate_hz);
    let outcomes = simulate_all(loaded, &loaded.runs, &options, cfg.jobs)?;
    let mut warnings = Vec::new();
    let records: Vec<RunRecord> = loaded
        .runs
        .iter()
        .zip(&outcomes)
        .map(|(plan, o)| {
            let (status, error, responses, figs) = match o {
                Ok(o) => (
                    "ok",
                    None,
                    d.indices
                        .iter()
                        .map(|ix| quantity(o, ix.quantity))
                        .collect(),
                    Some(figures(o)),
                ),
                Err(e) => {
                    warnings.push(format!("run {} failed: {e}", plan.run));
                    ("failed", Some(e.clone()), vec![None; d.indices.len()], None)
                }
            };
            RunRecord {
                run: plan.run,
                levels: plan.levels.clone(),
                commands: commands(plan),
                status: status.into(),
                error,
                responses,
                figures: figs,
            }
        })
        .collect();
    for (i, ix) in d.indices.iter().enumerate() {
        for r in records
            .iter()
            .filter(|r| r.status == "ok" && r.responses[i].is_none())
        {
            warnings.push(format!(
                "run {}: index {} ({:?}) is undefined for this shift",
                r.run, ix.name, ix.quantity
            ));
        }
    }

    let analysis = analyse(loaded, &records, cfg.missing, &mut warnings)?;
    let ranking = rank(loaded, &records);
    let (confirmation, confirmation_outcome) = match &analysis {
        Some(a) => {
            let (c, o) = confirm(loaded, a, &records, &options)?;
            (Some(c), Some(o))
        }
        None => (None, None),
    };
    let published = crate::side_by_side::compare(
        loaded,
        &records,
        analysis.as_ref(),
        &ranking,
        confirmation.as_ref(),
    );
    let report = RunReport {
        schema_version: SCHEMA_VERSION,
        kind: "run".into(),
        design: d.clone(),
        runs: records,
        analysis,
        ranking,
        confirmation,
        published,
        warnings,
    };
    Ok(DesignRun {
        report,
        outcomes,
        confirmation: confirmation_outcome,
    })
}

fn analyse(
    loaded: &Loaded,
    records: &[RunRecord],
    missing: Missing,
    warnings: &mut Vec<String>,
) -> anyhow::Result<Option<AnalyzeReport>> {
    let d = &loaded.design;
    if !loaded.orthogonal {
        return Ok(None);
    }
    let mut values: Vec<Vec<f64>> = Vec::with_capacity(d.indices.len());
    for (i, ix) in d.indices.iter().enumerate() {
        let col: Vec<Option<f64>> = records.iter().map(|r| r.responses[i]).collect();
        let known: Vec<f64> = col.iter().flatten().copied().collect();
        if known.len() < col.len() {
            match missing {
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
                    warnings.push(format!(
                        "index {}: {} missing run values replaced by the mean of the others ({m:.4})",
                        ix.name,
                        col.len() - known.len()
                    ));
                    values.push(col.iter().map(|v| v.unwrap_or(m)).collect());
                    continue;
                }
            }
        }
        values.push(known);
    }
    let req = request(
        loaded,
        Responses {
            names: d.indices.iter().map(|i| i.name.clone()).collect(),
            values,
        },
    );
    analyze::run(&req)
        .map(Some)
        .map_err(|e| input(format!("{}: {e}", loaded.origin)))
}

/// The analysis request of a design over `responses` (one column per design
/// index): the design's array, columns, goals, weights and level times, K
/// exact, the default reduction, no pooling.
pub fn request(loaded: &Loaded, responses: Responses) -> Request {
    let d = &loaded.design;
    Request {
        array: loaded.array.clone(),
        columns: loaded.columns.clone(),
        responses,
        goals: d.indices.iter().map(|i| i.goal.into()).collect(),
        weights: d.indices.iter().map(|i| i.weight).collect(),
        level_times: Some(d.factors.iter().map(|f| f.level_times_s.clone()).collect()),
        options: RangeOptions {
            goal: Goal::SmallerIsBetter,
            round_k: None,
            reduction: Reduction::HalfOfLargest,
        },
        pooling: hmcvt_doe::Pooling::None,
        published: None,
    }
}

fn rank(loaded: &Loaded, records: &[RunRecord]) -> Ranking {
    let d = &loaded.design;
    let mut score: Vec<Option<f64>> = records
        .iter()
        .map(|r| (r.status == "ok").then_some(0.0))
        .collect();
    for (i, ix) in d.indices.iter().enumerate() {
        let goal: Goal = ix.goal.into();
        let badness = |v: f64| match goal {
            Goal::SmallerIsBetter => v,
            Goal::LargerIsBetter => -v,
            Goal::NominalIsBest { target } => (v - target).abs(),
        };
        let vals: Vec<(usize, f64)> = records
            .iter()
            .enumerate()
            .filter_map(|(k, r)| r.responses[i].map(|v| (k, badness(v))))
            .collect();
        for &(k, v) in &vals {
            // Mean rank of the runs tied with this one, 1-based.
            let below = vals.iter().filter(|(_, w)| *w < v).count();
            let equal = vals.iter().filter(|(_, w)| *w == v).count();
            let rank = below as f64 + (equal as f64 + 1.0) / 2.0;
            if let Some(s) = score[k].as_mut() {
                *s += ix.weight * rank;
            }
        }
        // A run without this index cannot be ranked fairly.
        for (k, r) in records.iter().enumerate() {
            if r.responses[i].is_none() {
                score[k] = None;
            }
        }
    }
    let best_run = score
        .iter()
        .enumerate()
        .filter_map(|(k, s)| s.map(|s| (k, s)))
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        .map(|(k, _)| records[k].run);
    Ranking { score, best_run }
}

fn confirm(
    loaded: &Loaded,
    a: &AnalyzeReport,
    records: &[RunRecord],
    options: &hmcvt_sim::SimOptions,
) -> anyhow::Result<(Confirmation, Result<Outcome, String>)> {
    let d = &loaded.design;
    let levels: Vec<usize> = a.balance.choices.iter().map(|c| c.level).collect();
    let plan = loaded.plan_at(records.len() + 1, &levels)?;
    let outcome = simulate_all(loaded, std::slice::from_ref(&plan), options, 1)?
        .pop()
        .unwrap_or_else(|| Err("no outcome".into()));
    let indices = d
        .indices
        .iter()
        .zip(&a.indices)
        .enumerate()
        .map(|(i, (spec, ix))| {
            // Additive model over the factors; blank columns are noise.
            let predicted = ix.mean
                + ix.columns
                    .iter()
                    .filter(|c| c.role == "factor")
                    .zip(&levels)
                    .map(|(c, &l)| c.k[l - 1] - ix.mean)
                    .sum::<f64>();
            let goal: Goal = spec.goal.into();
            let best_of_runs = records
                .iter()
                .filter_map(|r| r.responses[i])
                .reduce(|x, y| match goal {
                    Goal::SmallerIsBetter => x.min(y),
                    Goal::LargerIsBetter => x.max(y),
                    Goal::NominalIsBest { target } => {
                        if (x - target).abs() <= (y - target).abs() {
                            x
                        } else {
                            y
                        }
                    }
                });
            PredictedSimulated {
                name: spec.name.clone(),
                predicted,
                simulated: outcome
                    .as_ref()
                    .ok()
                    .and_then(|o| quantity(o, spec.quantity)),
                best_of_runs,
            }
        })
        .collect();
    let c = Confirmation {
        levels: a.balance.notation.clone(),
        sequence: a.sequence.notation.clone(),
        commands: commands(&plan),
        indices,
        error: outcome.as_ref().err().cloned(),
        figures: outcome.as_ref().ok().map(figures),
    };
    Ok((c, outcome))
}
